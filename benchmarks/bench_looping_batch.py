"""A class with one infinite loop: N copies of the 05 solution, one of them with a `while True` cell.

    python benchmarks/bench_looping_batch.py [--copies 40] [--jobs 2] [--baseline REF] [--timeout 60]

Times ``python -m autograder grade`` on the batch (and on the looping notebook alone) with this
checkout's grader and, with ``--baseline REF`` (a git commit), with that commit's grader extracted to a
temporary folder, alternately in the same run. Notebook 05 has exercises that another exercise allows,
so its notebooks run twice (the strict seal's second kernel): a grader that runs the loop in both
kernels spends twice ``--timeout`` on that notebook. Prints the seconds, and current / baseline.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ASSIGNMENT = "05_joint_constraints"
LOOP = "while True:\n    pass"


def looping(notebook: dict) -> dict:
    """The notebook with a looping cell after its first code cell."""
    looped = json.loads(json.dumps(notebook))
    first = next(i for i, c in enumerate(looped["cells"]) if c["cell_type"] == "code")
    looped["cells"].insert(first + 1, {"cell_type": "code", "id": "looping-cell", "metadata": {},
                                       "execution_count": None, "outputs": [], "source": LOOP})
    return looped


def make_batch(folder: Path, copies: int) -> Path:
    notebook = json.loads((ROOT / "solutions" / f"{ASSIGNMENT}.ipynb").read_text())
    for i in range(copies):
        student = folder / f"student{i:02d}"
        student.mkdir(parents=True)
        text = looping(notebook) if i == 0 else notebook
        (student / f"{ASSIGNMENT}.ipynb").write_text(json.dumps(text))
    return folder


def grade(subs: Path, out: Path, jobs: int, timeout: float, code: Path | None) -> float:
    env = dict(os.environ)
    if code is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(code), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "autograder", "grade", str(subs), "--assignment", ASSIGNMENT,
                    "--out", str(out), "--jobs", str(jobs), "--seed", "1", "--timeout", f"{timeout:g}",
                    "--quiet"], check=True, env=env, cwd=out.parent)
    return time.perf_counter() - start


def extract(ref: str, target: Path) -> Path:
    """The ``autograder`` and ``artanim_ref`` packages of commit ``ref``, in ``target``."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", ref, "autograder", "artanim_ref"],
                             check=True, capture_output=True).stdout
    target.mkdir(parents=True)
    subprocess.run(["tar", "-x", "-C", str(target)], input=archive, check=True)
    return target


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--copies", type=int, default=40)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--timeout", type=float, default=60.0, help="the cell limit (the grader's default)")
    parser.add_argument("--baseline", help="git commit whose grader is timed as the baseline")
    args = parser.parse_args()
    print(f"grading {args.copies} copies of the {ASSIGNMENT} solution, one with `while True` (cell limit "
          f"{args.timeout:g} s), --jobs {args.jobs}, on {os.cpu_count()} CPUs")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        batch = make_batch(tmp / "batch", args.copies)
        alone = tmp / "alone"
        (alone / "student00").mkdir(parents=True)
        shutil.copy(batch / "student00" / f"{ASSIGNMENT}.ipynb", alone / "student00")
        graders: dict[str, Path | None] = {"current": None}
        if args.baseline:
            graders = {f"baseline {args.baseline}": extract(args.baseline, tmp / "baseline"), "current": None}
        figures = {}
        for name, code in graders.items():
            tag = name.split()[0]
            figures[(name, "loop")] = grade(alone, tmp / f"out-{tag}-alone", 1, args.timeout, code)
            figures[(name, "batch")] = grade(batch, tmp / f"out-{tag}-batch", args.jobs, args.timeout, code)
    for (name, what), seconds in figures.items():
        label = "the looping notebook alone" if what == "loop" else f"the batch of {args.copies}"
        print(f"{name:>20}: {label:>28}: {seconds:7.1f} s")
    if args.baseline:
        base = f"baseline {args.baseline}"
        for what in ("loop", "batch"):
            print(f"current / {base} ({what}): {figures[('current', what)] / figures[(base, what)]:.2f}x")


if __name__ == "__main__":
    main()
