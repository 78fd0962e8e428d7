"""Grading a batch: find the submissions, grade each (in parallel), write every file.

For each student ``DIR/<student>/`` gets ``result.json``, ``feedback.md``,
``feedback.html`` and Gradescope's ``results.json``; ``DIR/gradebook.csv``
collects everyone. Every file is written atomically, and a student whose
``result.json`` exists is skipped unless ``force``.
"""

from __future__ import annotations

import ctypes
import json
import os
import signal
import stat
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path

from autograder import feedback
from autograder.files import write_atomic, write_json
from autograder.gradebook import write_gradebook, write_students
from autograder.gradescope import results_json
from autograder.kernel_env import grading_kernels
from autograder.names import FALLBACK, assign_folders, folder_name, student_name
from autograder.sandbox import Limits, SandboxUnavailable, select_mode, sweep_stale_folders
from autograder.seed import SecretError, Seed, class_seed
from autograder.similarity import write_similarity_report
from autograder.suites import get_suite


class GraderError(Exception):
    """The grader itself cannot run (bad arguments, unknown assignment, no output folder)."""


RESERVED_NAMES = frozenset({"gradebook.csv", "similarity.csv", "similarity.html", "students.csv", FALLBACK})
"""Names of files the grader writes in the output folder (never a student's folder), in lower case."""


@dataclass
class Submission:
    student: str
    """The student: the submission folder's name (NFC), as result.json and the gradebook show it."""
    notebooks: list[Path]
    notes: list[str] = field(default_factory=list)
    """Remarks for the instructor found while collecting the files (a renamed folder)."""
    folder: str = ""
    """The name of the student's output folder (safe characters only); derived from the student's when empty."""
    problems: list[str] = field(default_factory=list)
    """Problems of the submission found while collecting the files (a notebook that is a symbolic link)."""

    def __post_init__(self):
        self.folder = self.folder or folder_name(self.student)


def _notebooks_in(folder: Path, notes: list[str]) -> list[Path]:
    """Regular ``*.ipynb`` files under ``folder``, never following a symbolic link."""
    found = []
    for top, dirs, files in os.walk(folder, followlinks=False):
        dirs[:] = sorted(d for d in dirs if d != ".ipynb_checkpoints" and not d.startswith(".")
                         and not os.path.islink(os.path.join(top, d)))
        for name in sorted(files):
            if not name.endswith(".ipynb"):
                continue
            path = Path(top) / name
            st = os.lstat(path)
            if stat.S_ISREG(st.st_mode):
                found.append(path)
            else:
                kind = "a symbolic link" if stat.S_ISLNK(st.st_mode) else "not a regular file"
                notes.append(f"{path.relative_to(folder)} was not graded: it is {kind} "
                             "(hand in the notebook file itself)")
    return found


def find_submissions(paths: list[Path]) -> list[Submission]:
    """Students and their notebooks.

    A folder with subfolders: one student per subfolder. A folder without
    subfolders: that folder is one student. A notebook file: its parent
    folder is the student. Symbolic links, FIFOs and devices are never
    graded (the student's result says so). The student is the folder's
    name (:func:`autograder.names.student_name`); the output folder is a
    safe name derived from it (:func:`autograder.names.assign_folders`: a
    changed name that clashes with another, or with the grader's own files,
    gets a short hash appended, and the result says so).
    """
    raw: dict[str, tuple[list[Path], list[str]]] = {}  # student -> (notebooks, problems)
    for path in paths:
        if path.is_symlink():
            raise GraderError(f"{path} is a symbolic link; give the real folder")
        if path.is_dir():
            subdirs = sorted(p for p in path.iterdir() if not p.name.startswith(".")
                             and not p.is_symlink() and p.is_dir())
            for folder in subdirs or [path]:
                notes: list[str] = []
                found = _notebooks_in(folder, notes)
                entry = raw.setdefault(student_name(folder.name), ([], []))
                entry[0].extend(found)
                entry[1].extend(notes)
            for link in sorted(p for p in path.iterdir() if p.is_symlink()):
                entry = raw.setdefault(student_name(link.name), ([], []))
                entry[1].append(f"{student_name(link.name)} is a symbolic link; it was not graded")
        elif path.is_file():
            entry = raw.setdefault(student_name(path.resolve().parent.name), ([], []))
            entry[0].append(path)
        else:
            raise GraderError(f"{path} does not exist")
    folders = assign_folders(list(raw), RESERVED_NAMES)
    submissions = []
    for student, (notebooks, problems) in raw.items():
        folder, why = folders[student]
        notes = [f"the results of {student!r} are in the folder {folder}/: {why}"] if why else []
        submissions.append(Submission(student, notebooks, notes, folder, list(problems)))
    return sorted(submissions, key=lambda s: s.folder)


def choose_notebook(sub: Submission, assignment: str) -> tuple[Path | None, list[str]]:
    """The notebook to grade, and a note for the instructor when there were several.

    The one named after the assignment (``03_quaternions.ipynb``), else one
    whose name contains it, else the most recently changed one. The student's
    feedback names the file graded (``result.json``'s ``notebook``).
    """
    if not sub.notebooks:
        return None, []
    if len(sub.notebooks) == 1:
        return sub.notebooks[0], []
    named = [p for p in sub.notebooks if p.stem == assignment] or \
            [p for p in sub.notebooks if assignment in p.stem]
    chosen = named[0] if named else max(sub.notebooks, key=lambda p: os.lstat(p).st_mtime)
    others = ", ".join(p.name for p in sub.notebooks if p != chosen)
    how = "named after the assignment" if named else "the most recently changed"
    return chosen, [f"graded {chosen.name} ({how}) of the {len(sub.notebooks)} notebooks handed in; "
                    f"not graded: {others}"]


def _student_folder(out_dir: Path, folder: str) -> Path:
    """``out_dir/folder`` as a real folder (a file or symlink planted there is removed)."""
    path = out_dir / folder
    if path.is_symlink() or (path.exists() and not path.is_dir()):
        path.unlink()
    path.mkdir(parents=True, exist_ok=True)
    return path


def write_student(out_dir: Path, result: dict) -> None:
    """Write one student's files into ``out_dir/<result["folder"]>/`` (``result.json`` last)."""
    folder = _student_folder(out_dir, result.get("folder") or folder_name(result["student"]))
    write_atomic(folder / "feedback.md", feedback.markdown(result))
    write_atomic(folder / "feedback.html", feedback.to_html(result))
    write_json(folder / "results.json", results_json(result))
    write_json(folder / "result.json", result)  # last: its presence means "done"


def _batch_fields(result: dict, sub: Submission, seed: Seed) -> dict:
    """``result`` with the fields only the batch knows: the output folder and where the seed came from."""
    head = {"student": result["student"], "folder": sub.folder}
    rest = {k: v for k, v in result.items() if k not in head}
    rest["seed_origin"] = seed.origin
    return {**head, **rest}


def _grade_one(sub: Submission, assignment: str, out_dir: Path, seed: Seed, limits: Limits,
               reference: str = "", kernels: dict | None = None) -> dict:
    from autograder.grade import grade_submission, not_graded_result

    suite = get_suite(assignment)
    path, notes = choose_notebook(sub, assignment)
    try:
        result = grade_submission(path, sub.student, suite, seed.value, limits, sub.notes + notes,
                                  problems=sub.problems, **(kernels or {}))
        if reference and result.get("isolation") is not None:
            result["isolation"]["reference"] = reference
    except Exception as exc:  # a grader bug must not cost the other students their grade
        result = not_graded_result(sub.student, suite, seed.value,
                                   f"not graded (grader error: {type(exc).__name__}: {exc}); "
                                   "please report it", sub.problems, path, notes=sub.notes + notes)
    result = _batch_fields(result, sub, seed)
    write_student(out_dir, result)
    return {"student": sub.student, "score": result["score"], "max_score": result["max_score"],
            "graded": result.get("graded", True)}


def _write_not_graded(sub: Submission, assignment: str, out_dir: Path, seed: Seed,
                      why: str) -> dict:
    from autograder.grade import not_graded_result

    result = not_graded_result(sub.student, get_suite(assignment), seed.value,
                               f"not graded (grader error): {why}", sub.problems, notes=sub.notes)
    write_student(out_dir, _batch_fields(result, sub, seed))
    return {"student": sub.student, "score": 0.0, "max_score": result["max_score"],
            "graded": False}


def _results_of(out_dir: Path, submissions: list[Submission], assignment: str) -> dict[str, dict]:
    """Student -> the result.json of ``assignment`` in ``out_dir`` (students without one are left out)."""
    results = {}
    for sub in submissions:
        try:
            result = json.loads((out_dir / sub.folder / "result.json").read_text(encoding="utf-8"))
        except (OSError, ValueError, RecursionError):
            continue
        if isinstance(result, dict) and result.get("assignment") == assignment:
            results[sub.student] = result
    return results


def _die_with_parent() -> None:
    """Worker initializer: a worker (and so its kernels) never outlives the grader."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _already_done(out_dir: Path, sub: Submission, assignment: str) -> bool:
    try:
        done = json.loads((out_dir / sub.folder / "result.json").read_text())
        return done["assignment"] == assignment and done["student"] == sub.student
    except (OSError, ValueError, KeyError, TypeError):
        return False


def _inside(path: Path, folder: Path) -> bool:
    return path == folder or folder in path.parents


def check_folders(paths: list[Path], out_dir: Path) -> None:
    """Refuse an output folder inside a submissions folder (or the other way round)."""
    out = out_dir.resolve()
    for path in paths:
        root = path.resolve() if path.is_dir() else path.resolve().parent
        if _inside(out, root):
            raise GraderError(f"--out {out_dir} is inside the submissions folder {path}: a student "
                              "could plant results there; choose an output folder outside it")
        if _inside(root, out):
            raise GraderError(f"the submissions {path} are inside the output folder {out_dir}; "
                              "choose an output folder outside them")


def _results_in(out_dir: Path) -> dict[str, int]:
    """The assignments whose results ``out_dir`` holds, with how many students each."""
    found: dict[str, int] = {}
    for path in out_dir.glob("*/result.json"):
        try:
            assignment = json.loads(path.read_text(encoding="utf-8", errors="replace")).get("assignment")
        except (OSError, ValueError, AttributeError, RecursionError):
            continue
        if isinstance(assignment, str):
            found[assignment] = found.get(assignment, 0) + 1
    return found


def check_output_folder(out_dir: Path, assignment: str) -> None:
    """Refuse an output folder that holds the results of another assignment.

    Its gradebook and similarity report would be replaced, and students of
    both would share folders: each assignment gets its own output folder.
    """
    if not out_dir.is_dir():
        return
    others = {a: n for a, n in _results_in(out_dir).items() if a != assignment}
    if others:
        held = ", ".join(f"{a} ({n} student{'s' if n > 1 else ''})" for a, n in sorted(others.items()))
        raise GraderError(f"--out {out_dir} holds the results of {held}; grading {assignment} there would "
                          f"replace that gradebook: give each assignment its own output folder, e.g. "
                          f"--out {out_dir.with_name(f'{out_dir.name}-{assignment}')}")


def grade_batch(paths: list[Path], assignment: str, out_dir: Path, jobs: int = 1,
                seed: int | None = None, cell_timeout: float = 60.0, force: bool = False,
                progress: bool = False, submission_timeout: float = 1800.0,
                unsafe_trusted_no_sandbox: bool = False, overlays=(),
                single_student_uid: bool = False, secret_file: str | None = None) -> str:
    """Grade every submission; returns a one-line summary.

    ``seed`` overrides the class seed (:func:`autograder.seed.class_seed`,
    from the assignment and the course secret in ``secret_file`` or where
    :mod:`autograder.seed` looks for it). An ``out_dir`` that holds another
    assignment's results is refused (:func:`check_output_folder`).
    ``submission_timeout`` is the wall-clock deadline of one submission;
    ``overlays`` are read-only ``(host_path, path_in_kernel)`` mounts given to
    every kernel. Without ``unsafe_trusted_no_sandbox`` the batch is refused
    (:class:`GraderError`) when the kernels cannot be isolated here.
    ``single_student_uid`` allows the ``single-student-uid`` mode where no
    namespace mode can run (one student per container, as on Gradescope).
    """
    try:
        suite = get_suite(assignment)
    except KeyError as exc:
        raise GraderError(exc.args[0]) from exc
    if jobs < 1:
        raise GraderError("--jobs must be at least 1")
    if not submission_timeout > 0:
        raise GraderError("--submission-timeout must be positive")
    try:
        chosen_seed = class_seed(assignment, seed, secret_file)
    except SecretError as exc:
        raise GraderError(str(exc)) from exc
    limits = Limits(cell_timeout=cell_timeout, submission_timeout=submission_timeout,
                    unsafe_trusted_no_sandbox=unsafe_trusted_no_sandbox,
                    single_student_uid=single_student_uid)
    try:
        mode = select_mode(limits)  # refuses, with what to do, where no kernel can be isolated
    except SandboxUnavailable as exc:
        raise GraderError(str(exc)) from exc
    try:
        kernel, allowing_kernel, reference = grading_kernels(assignment)
    except RuntimeError as exc:  # a runtime package of the kernel is not installed here
        raise GraderError(str(exc)) from exc
    kernels = {"kernel": {**kernel, "overlays": list(overlays)},
               "allowing_kernel": None if allowing_kernel is None else {**allowing_kernel,
                                                                        "overlays": list(overlays)}}
    submissions = find_submissions(paths)
    if not submissions:
        raise GraderError("no submissions found")
    check_folders(paths, out_dir)
    check_output_folder(out_dir, assignment)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        os.chmod(out_dir, 0o700)
    except OSError as exc:
        raise GraderError(f"cannot create {out_dir}: {exc}") from exc
    seed = chosen_seed
    sweep_stale_folders()
    todo = [s for s in submissions if force or not _already_done(out_dir, s, assignment)]
    started = time.monotonic()
    done, failed = [], []

    def report(row):
        done.append(row)
        if progress:
            shown = f"{row['score']:g}/{row['max_score']:g}" if row["graded"] else "not graded"
            print(f"  {row['student']}: {shown}")

    if jobs == 1 or len(todo) <= 1:
        for sub in todo:
            try:
                report(_grade_one(sub, assignment, out_dir, seed, limits, reference, kernels))
            except Exception as exc:
                failed.append(f"{sub.student}: {type(exc).__name__}: {exc}")
    else:
        pending = list(todo)
        while pending:
            broken = []
            with ProcessPoolExecutor(max_workers=jobs, initializer=_die_with_parent) as pool:
                futures = [pool.submit(_grade_one, s, assignment, out_dir, seed, limits, reference, kernels)
                           for s in pending]
                for sub, future in zip(pending, futures, strict=True):
                    try:
                        report(future.result())
                    except BrokenProcessPool:
                        broken.append(sub)
                    except Exception as exc:
                        failed.append(f"{sub.student}: {type(exc).__name__}: {exc}")
            if len(broken) == len(pending):
                # no progress: grade each alone, so one that breaks its worker costs only itself
                for sub in broken:
                    with ProcessPoolExecutor(max_workers=1, initializer=_die_with_parent) as alone:
                        try:
                            report(alone.submit(_grade_one, sub, assignment, out_dir, seed,
                                                limits, reference, kernels).result())
                        except Exception as exc:
                            report(_write_not_graded(sub, assignment, out_dir, seed,
                                                     f"the grading process died ({exc})"))
                broken = []
            pending = broken
    write_gradebook(out_dir, [e.name for e in suite.exercises], assignment)
    write_students(out_dir, assignment)
    try:
        write_similarity_report(out_dir, _results_of(out_dir, submissions, assignment), assignment)
    except ModuleNotFoundError as exc:
        print(f"similarity report skipped: {exc.name} is not installed (pip install 'artanim[grade]')",
              file=sys.stderr)
    if failed:
        raise GraderError("could not write the results of: " + "; ".join(failed))
    elapsed = time.monotonic() - started
    skipped = len(submissions) - len(todo)
    not_graded = [row["student"] for row in done if not row["graded"]]
    return (f"graded {len(done) - len(not_graded)} submission(s) of {assignment} in {elapsed:.1f} s"
            + (f", NOT graded because of a grader error: {', '.join(not_graded)}"
               if not_graded else "")
            + (f", kept {skipped} already graded (use --force to redo)" if skipped else "")
            + f"; kernels: {mode}; seed {seed.value}, the {seed.origin}; results in {out_dir}")
