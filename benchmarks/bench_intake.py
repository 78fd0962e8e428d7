"""Memory and time of reading a submitted notebook, per MiB of file: what sets the intake cap.

    python benchmarks/bench_intake.py

Builds notebooks of 1, 4, 16 and 32 MiB in the shapes that cost the most to parse (many small outputs; one
huge output string; many cells of code), reads each with ``autograder.intake.read_code_cells`` (a child
process under limits) and prints the child's peak resident memory (``ru_maxrss`` of the children) and wall
time, and the peak per MiB of notebook. Baseline: reading in the grader's own process with ``json`` and
``nbformat`` as before (8e7f47f's ``load_notebook``), measured the same way in a child.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from autograder.intake import MAX_NOTEBOOK_BYTES, MEMORY_PER_MIB, PARSE_MEMORY_BYTES  # noqa: E402


def _notebook(mib: int, shape: str) -> str:
    target = mib * 2**20
    cells = []
    if shape == "many outputs":
        out = {"output_type": "stream", "name": "stdout", "text": ["0.1 0.2 0.3\n"] * 8}
        one = {"cell_type": "code", "metadata": {}, "execution_count": 1, "source": "print(x)", "outputs": [out] * 8}
        size = len(json.dumps(one))
        cells = [one] * max(1, target // size)
    elif shape == "one huge output":
        cells = [{"cell_type": "code", "metadata": {}, "execution_count": 1, "source": "x",
                  "outputs": [{"output_type": "execute_result", "execution_count": 1, "metadata": {},
                               "data": {"text/plain": "y" * target}}]}]
    else:  # many code cells
        one = {"cell_type": "code", "metadata": {}, "execution_count": None, "outputs": [],
               "source": ["def f(q):\n", "    return q * 2\n"] * 20}
        cells = [one] * max(1, target // len(json.dumps(one)))
    return json.dumps({"nbformat": 4, "nbformat_minor": 5, "metadata": {}, "cells": cells})


def _peak_in_child(code: str, path: Path) -> tuple[float, float, str]:
    start = time.perf_counter()
    run = subprocess.run([sys.executable, "-c", code, str(path)], capture_output=True, text=True, cwd=str(REPO))
    elapsed = time.perf_counter() - start
    lines = run.stdout.strip().splitlines()
    peak = float(lines[-1]) if run.returncode == 0 and lines else float("nan")
    return peak, elapsed, "" if run.returncode == 0 else run.stderr.strip().splitlines()[-1][:80]


NOW = """import resource, sys
from pathlib import Path
from autograder.intake import read_code_cells
cells = read_code_cells(Path(sys.argv[1]))
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024)"""

BEFORE = """import json, resource, sys
import nbformat
raw = open(sys.argv[1], "rb").read()
nb = nbformat.reads(json.dumps(json.loads(raw.decode())), as_version=4)
cells = [(i, c.source) for i, c in enumerate(nb.cells) if c.cell_type == "code"]
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)"""


def main() -> int:
    print(f"limit of the parsing child: {PARSE_MEMORY_BYTES >> 20} MiB; intake cap {MAX_NOTEBOOK_BYTES >> 20} MiB; "
          f"assumed {MEMORY_PER_MIB >> 20} MiB per MiB")
    print(f"{'shape':18s} {'MiB':>4s} {'now peak MiB':>13s} {'per MiB':>8s} {'s':>6s}   "
          f"{'before (in the grader) peak MiB':>32s} {'per MiB':>8s} {'s':>6s}")
    worst = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for shape in ("many outputs", "one huge output", "many code cells"):
            peaks = {}
            for mib in (1, 4, 16, 31):
                path = Path(tmp) / f"{shape}-{mib}.ipynb"
                path.write_text(_notebook(mib, shape))
                size = path.stat().st_size / 2**20
                now, t_now, err = _peak_in_child(NOW, path)
                before, t_before, err_b = _peak_in_child(BEFORE, path)
                peaks[size] = now
                print(f"{shape:18s} {size:4.0f} {now / 2**20:13.0f} {now / 2**20 / size:8.1f} {t_now:6.2f}   "
                      f"{before / 2**20:32.0f} {before / 2**20 / size:8.1f} {t_before:6.2f} {err or err_b}")
                path.unlink()
            read = sorted((size, peak) for size, peak in peaks.items() if peak == peak)
            if len(read) >= 2:
                (s0, p0), (s1, p1) = read[0], read[-1]
                marginal = (p1 - p0) / 2**20 / (s1 - s0)
                base = p0 / 2**20 - marginal * s0
                worst = max(worst, marginal)
                print(f"{'':18s} each more MiB costs {marginal:.1f} MiB (fixed part {base:.0f} MiB)")
    need = 32 + worst * MAX_NOTEBOOK_BYTES / 2**20
    print(f"\nworst cost per MiB of notebook: {worst:.1f} MiB (MEMORY_PER_MIB assumes {MEMORY_PER_MIB >> 20}); "
          f"a {MAX_NOTEBOOK_BYTES >> 20} MiB notebook needs about {need:.0f} MiB of the child's "
          f"{PARSE_MEMORY_BYTES >> 20} MiB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
