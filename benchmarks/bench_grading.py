"""Grading speed: N copies of a solution notebook with --jobs 1 and --jobs 2, against a baseline.

    python benchmarks/bench_grading.py [--copies 8] [--baseline REF] [--rounds 2]
                                       [--notebook PATH --assignment NAME]

Without ``--notebook`` it grades the autograder's fixture assignment (its
solution notebook from tests/autograder/fixtures). With ``--baseline REF``
(a git commit, e.g. the one before a change) the grader of that commit is
extracted to a temporary folder and timed in the same run, alternating with
the current one, round by round; the ratio current / baseline is printed per
job count (best of the rounds, since the machine may be shared).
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


def run(copies: int, notebook: Path, assignment: str, jobs: int, work: Path,
        code: Path | None) -> float:
    """Seconds to grade ``copies`` notebooks with the grader in ``code`` (None: this checkout)."""
    subs = work / f"subs-{jobs}"
    for i in range(copies):
        (subs / f"student{i:02d}").mkdir(parents=True, exist_ok=True)
        shutil.copy(notebook, subs / f"student{i:02d}" / f"{assignment}.ipynb")
    env = dict(os.environ)
    if code is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(code), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "autograder", "grade", str(subs), "--assignment",
                    assignment, "--out", str(work / f"out-{jobs}"), "--jobs", str(jobs),
                    "--seed", "1", "--force", "--quiet"], check=True, env=env, cwd=work)
    return time.perf_counter() - start


def extract(ref: str, target: Path) -> Path:
    """The ``autograder`` and ``artanim_ref`` packages of commit ``ref``, in ``target``."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", ref, "autograder", "artanim_ref"],
                             check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(target)], input=archive, check=True)
    return target


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--copies", type=int, default=8)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--baseline", help="git commit whose grader is timed as the baseline")
    parser.add_argument("--notebook", type=Path)
    parser.add_argument("--assignment")
    args = parser.parse_args()
    if args.notebook is None:
        notebook, assignment = FIXTURE, "fixture_quaternions"
        os.environ["ARTANIM_SUITE_PATH"] = str(FIXTURE_SUITES)
    else:
        notebook, assignment = args.notebook.resolve(), args.assignment or args.notebook.stem
    print(f"grading {args.copies} copies of {notebook.name} ({assignment}) on {os.cpu_count()} CPUs,"
          f" best of {args.rounds} round(s)")
    with tempfile.TemporaryDirectory() as tmp:
        graders: dict[str, Path | None] = {"current": None}
        if args.baseline:
            (Path(tmp) / "baseline").mkdir()
            graders = {f"baseline {args.baseline}": extract(args.baseline, Path(tmp) / "baseline"),
                       "current": None}
        best: dict[tuple[str, int], float] = {}
        for _ in range(args.rounds):
            for name, code in graders.items():
                for jobs in (1, 2):
                    work = Path(tmp) / f"{name.split()[0]}-{jobs}"
                    seconds = run(args.copies, notebook, assignment, jobs, work, code)
                    key = (name, jobs)
                    best[key] = min(best.get(key, float("inf")), seconds)
    for (name, jobs), seconds in best.items():
        print(f"{name:>20} --jobs {jobs}: {seconds:6.1f} s total, "
              f"{seconds / args.copies:5.2f} s per notebook")
    for name in graders:
        print(f"{name:>20} speed-up with 2 jobs: {best[(name, 1)] / best[(name, 2)]:.2f}x")
    if args.baseline:
        base = f"baseline {args.baseline}"
        for jobs in (1, 2):
            print(f"current / {base}, --jobs {jobs}: "
                  f"{best[('current', jobs)] / best[(base, jobs)]:.2f}x per notebook")


if __name__ == "__main__":
    main()
