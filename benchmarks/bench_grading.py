"""Grading speed: N copies of a solution notebook with --jobs 1 and --jobs 2.

    python benchmarks/bench_grading.py [--copies 8] [--notebook PATH --assignment NAME]

Without ``--notebook`` it grades the autograder's fixture assignment (its
solution notebook from tests/autograder/fixtures). Prints seconds per notebook
for each job count and the speed-up.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FIXTURE = ROOT / "tests" / "autograder" / "fixtures" / "fixture_quaternions.nbjson"
FIXTURE_SUITES = ROOT / "tests" / "autograder" / "fixture_suites"


def run(copies: int, notebook: Path, assignment: str, jobs: int, work: Path) -> float:
    subs = work / f"subs-{jobs}"
    for i in range(copies):
        (subs / f"student{i:02d}").mkdir(parents=True, exist_ok=True)
        shutil.copy(notebook, subs / f"student{i:02d}" / f"{assignment}.ipynb")
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "autograder", "grade", str(subs), "--assignment",
                    assignment, "--out", str(work / f"out-{jobs}"), "--jobs", str(jobs),
                    "--seed", "1", "--force", "--quiet"], check=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--copies", type=int, default=8)
    parser.add_argument("--notebook", type=Path)
    parser.add_argument("--assignment")
    args = parser.parse_args()
    if args.notebook is None:
        notebook, assignment = FIXTURE, "fixture_quaternions"
        os.environ["ARTANIM_SUITE_PATH"] = str(FIXTURE_SUITES)
    else:
        notebook, assignment = args.notebook, args.assignment or args.notebook.stem
    print(f"grading {args.copies} copies of {notebook.name} ({assignment}) on {os.cpu_count()} CPUs")
    with tempfile.TemporaryDirectory() as tmp:
        times = {jobs: run(args.copies, notebook, assignment, jobs, Path(tmp)) for jobs in (1, 2)}
    for jobs, seconds in times.items():
        print(f"--jobs {jobs}: {seconds:6.1f} s total, {seconds / args.copies:5.2f} s per notebook")
    print(f"speed-up with 2 jobs: {times[1] / times[2]:.2f}x")


if __name__ == "__main__":
    main()
