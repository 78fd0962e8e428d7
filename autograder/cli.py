"""Command line: ``python -m autograder`` or ``artanim-grade``.

Subcommands::

    release [--check]            notebooks/ from solutions/, stored cases from the suites
    secret [--secret-file FILE]  create the course secret the class seeds are derived from
    grade SUBMISSIONS... --assignment NAME --out DIR [--jobs N] [--seed S] [--secret-file FILE]
          [--timeout SECONDS] [--submission-timeout SECONDS] [--force] [--single-student-uid]
          [--unsafe-trusted-no-sandbox]
    cases ASSIGNMENT --out DIR [--seed S] [--secret-file FILE]
                                 the stored cases of the class seed, for nbgrader (ARTANIM_CASES_PATH)
    handout ASSIGNMENT --out DIR [--force]
    gradescope --assignment NAME -o autograder.zip [--secret-file FILE] [--gradescope-timeout SECONDS]
    lock [--check]               the versions the Gradescope bundle installs (gradescope-constraints.txt)

Exit status 0 means every submission got a result (whatever its score);
2 means the grader itself could not run.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from autograder.suites import SUITE_PATH_ENV

EXIT_OK = 0
EXIT_STALE = 1
EXIT_GRADER_ERROR = 2


def _project_root() -> Path:
    cwd = Path.cwd()
    if (cwd / "solutions").is_dir():
        return cwd
    return Path(__file__).resolve().parents[1]


def _release(args) -> int:
    from autograder.release import release
    from autograder.store import course_suites, stale_cases, write_cases
    from autograder.student.stored import BUILT_IN

    root = _project_root()
    solutions = Path(args.solutions) if args.solutions else root / "solutions"
    notebooks = Path(args.notebooks) if args.notebooks else root / "notebooks"
    cases = Path(args.cases) if args.cases else BUILT_IN
    if not solutions.is_dir():
        print(f"error: no solutions folder at {solutions}", file=sys.stderr)
        return EXIT_GRADER_ERROR
    try:
        report = release(solutions, notebooks, check=args.check)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_GRADER_ERROR
    if args.check:
        stale = report.stale + stale_cases(cases)
        if stale:
            print("notebooks/ or the stored cases are out of date; run `python -m autograder release`:")
            for line in stale:
                print(f"  {line}")
            return EXIT_STALE
        print("notebooks/ and the stored cases are up to date")
        return EXIT_OK
    for path in report.written:
        print(f"wrote {path}")
    if not report.written:
        print("notebooks/ was already up to date")
    stale = stale_cases(cases)
    if stale:
        for path in write_cases(cases, course_suites()):
            print(f"wrote {path}")
        for line in stale:
            if line.endswith(": no suite for it"):
                Path(line.split(": ")[0]).unlink()
                print(f"removed {line.split(': ')[0]} (no suite for it)")
    else:
        print("the stored cases were already up to date")
    return EXIT_OK


def _grade(args) -> int:
    from autograder.batch import GraderError, grade_batch
    from autograder.seed import SecretError, class_seed

    if args.seed is None:
        try:
            _warn_without_secret(class_seed(args.assignment, None, args.secret_file).origin)
        except SecretError:
            pass  # grade_batch says why
    try:
        summary = grade_batch(
            [Path(p) for p in args.submissions], args.assignment, Path(args.out),
            jobs=args.jobs, seed=args.seed, cell_timeout=args.timeout, force=args.force,
            progress=not args.quiet, submission_timeout=args.submission_timeout,
            unsafe_trusted_no_sandbox=args.unsafe_trusted_no_sandbox,
            single_student_uid=args.single_student_uid, secret_file=args.secret_file)
    except GraderError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_GRADER_ERROR
    if not args.quiet:
        print(summary)
    return EXIT_OK


def _secret(args) -> int:
    from autograder.seed import SecretError, create_secret

    try:
        path = create_secret(args.secret_file)
    except (SecretError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_GRADER_ERROR
    print(f"wrote a new course secret to {path} (readable by you only). Every grade of the class is derived "
          "from it: give a copy to everyone who grades, keep it out of what students receive, and keep it "
          "for as long as a grade may have to be reproduced")
    return EXIT_OK


def _warn_without_secret(origin: str) -> None:
    from autograder.seed import ORIGIN_NAME_ONLY, SECRET_FILE_ENV, secret_path

    if origin == ORIGIN_NAME_ONLY:
        print(f"warning: no course secret at {secret_path()} (nor in ${SECRET_FILE_ENV}): the seed is derived "
              "from the assignment's name alone, so anyone can compute the graded cases; create a secret with "
              "`python -m autograder secret`", file=sys.stderr)


def _suite_and_seed(assignment: str, seed: int | None, secret_file):
    """``(suite, class seed)`` of an assignment, the missing secret warned about; ``None`` after an error printed."""
    from autograder.seed import SecretError, class_seed
    from autograder.suites import get_suite

    try:
        suite = get_suite(assignment)
        found = class_seed(assignment, seed, secret_file)
    except KeyError as exc:
        print(f"error: {exc.args[0]}", file=sys.stderr)
        return None
    except SecretError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return None
    _warn_without_secret(found.origin)
    return suite, found


def _cases(args) -> int:
    from autograder.store import write_cases

    found = _suite_and_seed(args.assignment, args.seed, args.secret_file)
    if found is None:
        return EXIT_GRADER_ERROR
    suite, seed = found
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        print(f"error: {out} is not a folder", file=sys.stderr)
        return EXIT_GRADER_ERROR
    (path,) = write_cases(out, [suite], seed=seed.value)
    print(f"wrote {path}: the cases of seed {seed.value}, the {seed.origin}. They hold the answers: keep the "
          f"folder out of students' reach, and name it in ARTANIM_CASES_PATH for nbgrader's autograde run")
    return EXIT_OK


def _handout(args) -> int:
    from autograder.handout import HandoutError, build_handout

    try:
        report = build_handout(args.assignment, Path(args.out), _project_root(), force=args.force)
    except HandoutError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_GRADER_ERROR
    print(f"wrote the class handout of {report.assignment} to {report.folder} "
          f"({report.bytes / 2**20:.1f} MiB, {report.seconds:.1f} s): notebooks {', '.join(report.notebooks)}; "
          f"{len(report.withheld)} reference functions withheld")
    return EXIT_OK


def _gradescope(args) -> int:
    from autograder.gradescope import GRADESCOPE_TIMEOUT, build_bundle

    found = _suite_and_seed(args.assignment, None, args.secret_file)
    if found is None:
        return EXIT_GRADER_ERROR
    _, seed = found

    try:
        path = build_bundle(args.assignment, Path(args.output), _project_root(), secret_file=args.secret_file,
                            limit=args.gradescope_timeout or GRADESCOPE_TIMEOUT)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_GRADER_ERROR
    print(f"wrote {path} (every submission graded with seed {seed.value}, the {seed.origin})")
    return EXIT_OK


def _lock(args) -> int:
    from autograder.lock import LOCK, LockError, compute, render, stale

    try:
        problems = stale()
        if args.check:
            if problems:
                print(f"{LOCK} does not pin this environment; run `python -m autograder lock`:")
                for line in problems:
                    print(f"  {line}")
                return EXIT_STALE
            print(f"{LOCK} pins this environment's versions")
            return EXIT_OK
        text = render(compute())
    except LockError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_GRADER_ERROR
    LOCK.write_text(text)
    print(f"wrote {LOCK} ({sum(1 for line in text.splitlines() if '==' in line)} pins)")
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="artanim-grade", description=__doc__.split("\n")[0])
    parser.add_argument("--suite-path", action="append", default=[],
                        help="extra suite file or folder (repeatable; for testing suites)")
    sub = parser.add_subparsers(dest="command", required=True)

    rel = sub.add_parser("release", help="build notebooks/ from solutions/, and the stored cases from the suites")
    rel.add_argument("--check", action="store_true", help="only report stale notebooks or stored cases (exit 1)")
    rel.add_argument("--solutions", help="source folder (default: solutions/)")
    rel.add_argument("--notebooks", help="output folder (default: notebooks/)")
    rel.add_argument("--cases", help="folder of the stored cases (default: autograder/student/cases/)")
    rel.set_defaults(run=_release)

    gr = sub.add_parser("grade", help="grade submissions")
    gr.add_argument("submissions", nargs="+",
                    help="a folder with one subfolder per student, or notebook files")
    gr.add_argument("--assignment", required=True, help="e.g. 03_quaternions")
    gr.add_argument("--out", required=True, help="output folder")
    gr.add_argument("--jobs", type=int, default=1, help="submissions graded in parallel")
    gr.add_argument("--seed", type=int, default=None,
                    help="seed of the random cases (default: the class seed, derived from the assignment and "
                         "the course secret, the same for every submission and every grader of the class)")
    gr.add_argument("--secret-file", help="the course secret (default: $ARTANIM_COURSE_SECRET_FILE, else "
                                          "~/.config/artanim/course-secret)")
    gr.add_argument("--timeout", type=float, default=60.0, help="time limit of one cell, seconds")
    gr.add_argument("--submission-timeout", type=float, default=1800.0,
                    help="wall-clock deadline of one whole submission, seconds (default 1800)")
    gr.add_argument("--unsafe-trusted-no-sandbox", action="store_true",
                    help="DANGER: if the kernels cannot be isolated here (no bubblewrap, no user "
                         "namespaces), run them anyway as your own user with resource limits "
                         "only. The students' code can then read, change and delete whatever "
                         "you can. Only for notebooks you trust")
    gr.add_argument("--single-student-uid", action="store_true",
                    help="where bubblewrap cannot create namespaces (an unprivileged container), "
                         "let root run the kernel as an unprivileged uid without capabilities and "
                         "without namespaces: no network or mount isolation, so only for one "
                         "student per container (Gradescope); the real reference must be root-only")
    gr.add_argument("--force", action="store_true", help="re-grade students already graded")
    gr.add_argument("--quiet", action="store_true", help="print nothing on success")
    gr.set_defaults(run=_grade)

    se = sub.add_parser("secret", help="create the course secret that the class seeds are derived from")
    se.add_argument("--secret-file", help="where to write it (default: $ARTANIM_COURSE_SECRET_FILE, else "
                                          "~/.config/artanim/course-secret); an existing one is never replaced")
    se.set_defaults(run=_secret)

    ca = sub.add_parser("cases", help="write the stored cases of the class seed (for nbgrader's autograde run)")
    ca.add_argument("assignment", help="e.g. 03_quaternions")
    ca.add_argument("--out", required=True, help="folder to write <assignment>.json into")
    ca.add_argument("--seed", type=int, default=None, help="another seed than the class seed")
    ca.add_argument("--secret-file", help="the course secret (as for grade)")
    ca.set_defaults(run=_cases)

    ho = sub.add_parser("handout", help="write the class handout of an assignment (no answers in it)")
    ho.add_argument("assignment", help="e.g. 04_keyframes: its notebook and the earlier ones are handed out")
    ho.add_argument("--out", required=True, help="a new or empty folder (or, with --force, an earlier handout)")
    ho.add_argument("--force", action="store_true",
                    help="replace the files of an earlier handout in --out (other files, such as .git, are kept)")
    ho.set_defaults(run=_handout)

    gs = sub.add_parser("gradescope", help="build a Gradescope autograder bundle")
    gs.add_argument("--assignment", required=True)
    gs.add_argument("-o", "--output", default="autograder.zip")
    gs.add_argument("--secret-file", help="the course secret, copied into the bundle (as for grade)")
    gs.add_argument("--gradescope-timeout", type=float, default=None,
                    help="the assignment's autograder timeout on Gradescope, seconds (default 600, Gradescope's "
                         "own default): grading stops 60 s before it, and a results.json is always written")
    gs.set_defaults(run=_gradescope)

    lo = sub.add_parser("lock", help="write the versions the Gradescope bundle installs (from this environment)")
    lo.add_argument("--check", action="store_true", help="only say whether the file pins this environment (exit 1)")
    lo.set_defaults(run=_lock)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.suite_path:
        import os

        paths = [p for p in os.environ.get(SUITE_PATH_ENV, "").split(os.pathsep) if p]
        os.environ[SUITE_PATH_ENV] = os.pathsep.join(paths + [str(Path(p).resolve()) for p in args.suite_path])
    return args.run(args)
