"""Time ``check(fn)`` on every solution function of the course, as a student's notebook calls it.

    python benchmarks/bench_check.py                    # this checkout
    python benchmarks/bench_check.py --baseline 8e7f47f # and a commit, in a temporary worktree, for the ratio

Each solution notebook's imports and definitions run (no demo cell), then every exercise's ``check(fn)`` runs
``--repeat`` times; the table prints the median per exercise (ms) and, per notebook and over the course, the
median of those. Since stored cases, ``check()`` no longer computes the reference's answers or the misconceptions'
on every call (and never imports a suite); the baseline is the code before that (8e7f47f).
"""

from __future__ import annotations

import argparse
import ast
import contextlib
import io
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def _definitions(path: Path) -> list[str]:
    nb = json.loads(path.read_text(encoding="utf-8"))
    keep = []
    for cell in nb["cells"]:
        if cell["cell_type"] != "code":
            continue
        source = "".join(cell["source"]) if isinstance(cell["source"], list) else cell["source"]
        lines = [line for line in source.splitlines() if not line.lstrip().startswith("%")]
        try:
            tree = ast.parse("\n".join(lines))
        except SyntaxError:
            continue
        keep += [ast.unparse(n) for n in tree.body if isinstance(n, (ast.Import, ast.ImportFrom, ast.FunctionDef))
                 and not (isinstance(n, ast.ImportFrom) and (n.module or "").startswith("autograder.suites"))]
    return keep


def measure(root: Path, repeat: int) -> dict[str, dict[str, float]]:
    """``{notebook: {exercise: median ms}}`` of ``check`` for the checkout at ``root`` (run in this process)."""
    import matplotlib

    matplotlib.use("Agg")
    sys.path.insert(0, str(root))
    from autograder import check

    times: dict[str, dict[str, float]] = {}
    for path in sorted((root / "solutions").glob("*.ipynb")):
        namespace: dict = {"__name__": "__main__"}
        for source in _definitions(path):
            exec(compile(source, str(path), "exec"), namespace)
        graded = [c["source"] for c in json.loads(path.read_text())["cells"]
                  if c["cell_type"] == "code" and "".join(c["source"]).strip().startswith("check(")]
        names = [("".join(s).strip()[len("check("):].split(")")[0]) for s in graded]
        times[path.stem] = {}
        for name in names:
            fn = namespace.get(name)
            if fn is None:
                continue
            samples = []
            for _ in range(repeat):
                start = time.perf_counter()
                with contextlib.redirect_stdout(io.StringIO()):
                    check(fn)
                samples.append((time.perf_counter() - start) * 1000)
            times[path.stem][name] = statistics.median(samples)
    return times


def _in_subprocess(root: Path, repeat: int) -> dict:
    code = (f"import json, sys; sys.path.insert(0, {str(REPO / 'benchmarks')!r}); import bench_check; "
            f"print('@@' + json.dumps(bench_check.measure(__import__('pathlib').Path({str(root)!r}), {repeat})))")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=str(root), timeout=3600)
    if run.returncode != 0:
        raise RuntimeError(run.stderr[-2000:])
    return json.loads(run.stdout.split("@@", 1)[1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--baseline", help="a commit to compare with (checked out in a temporary worktree)")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    now = _in_subprocess(REPO, args.repeat)
    before = None
    if args.baseline:
        with tempfile.TemporaryDirectory() as tmp:
            worktree = Path(tmp) / "baseline"
            subprocess.run(["git", "-C", str(REPO), "worktree", "add", "--detach", str(worktree), args.baseline],
                           check=True, capture_output=True)
            try:
                before = _in_subprocess(worktree, args.repeat)
            finally:
                subprocess.run(["git", "-C", str(REPO), "worktree", "remove", "--force", str(worktree)],
                               capture_output=True)
    print(f"check(fn) on the course's solution functions, median of {args.repeat} calls (ms)")
    header = f"{'notebook':22s} {'exercise':26s} {'now':>9s}"
    if before:
        header += f" {args.baseline:>10s} {'ratio':>7s}"
    print(header)
    all_now, all_before = [], []
    for notebook, exercises in now.items():
        for name, ms in exercises.items():
            old = (before or {}).get(notebook, {}).get(name)
            all_now.append(ms)
            line = f"{notebook:22s} {name:26s} {ms:9.2f}"
            if old is not None:
                all_before.append(old)
                line += f" {old:10.2f} {old / ms:6.1f}x"
            print(line)
    print(f"\nmedian over {len(all_now)} exercises: {statistics.median(all_now):.2f} ms now"
          + (f", {statistics.median(all_before):.2f} ms at {args.baseline} "
             f"({statistics.median(all_before) / statistics.median(all_now):.1f}x)" if all_before else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
