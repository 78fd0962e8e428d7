"""Grading a batch: find the submissions, grade each (in parallel), write every file.

For each student ``DIR/<student>/`` gets ``result.json``, ``feedback.md``,
``feedback.html`` and Gradescope's ``results.json``; ``DIR/gradebook.csv``
collects everyone. Every file is written atomically, and a student whose
``result.json`` exists is skipped unless ``force``.
"""

from __future__ import annotations

import ctypes
import hashlib
import json
import os
import re
import secrets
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
from autograder.gradebook import write_gradebook
from autograder.gradescope import results_json
from autograder.kernel_env import grading_kernels
from autograder.sandbox import Limits, SandboxUnavailable, select_mode, sweep_stale_folders
from autograder.similarity import write_similarity_report
from autograder.suites import get_suite


class GraderError(Exception):
    """The grader itself cannot run (bad arguments, unknown assignment, no output folder)."""


RESERVED_NAMES = frozenset({"gradebook.csv", "student"})
"""Names of files the grader writes in the output folder (never a student's folder)."""


@dataclass
class Submission:
    student: str
    notebooks: list[Path]
    notes: list[str] = field(default_factory=list)
    """Problems found while collecting the files (refused files, renamed folder)."""


def _safe_name(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9._@-]", "_", name).strip(".") or "student"


def _short_hash(raw: str) -> str:
    return hashlib.sha256(raw.encode("utf-8", "surrogateescape")).hexdigest()[:8]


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
    graded (the student's result says so). Folder names are cleaned to
    ``[A-Za-z0-9._@-]``; names that collide after cleaning, or that are
    reserved for the grader's own files, get a short hash of the raw name
    appended (e.g. ``zo_-1a2b3c4d``), and the result says so.
    """
    raw: dict[str, tuple[list[Path], list[str]]] = {}
    for path in paths:
        if path.is_symlink():
            raise GraderError(f"{path} is a symbolic link; give the real folder")
        if path.is_dir():
            subdirs = sorted(p for p in path.iterdir() if not p.name.startswith(".")
                             and not p.is_symlink() and p.is_dir())
            for folder in subdirs or [path]:
                notes: list[str] = []
                found = _notebooks_in(folder, notes)
                entry = raw.setdefault(folder.name, ([], []))
                entry[0].extend(found)
                entry[1].extend(notes)
            for link in sorted(p for p in path.iterdir() if p.is_symlink()):
                entry = raw.setdefault(link.name, ([], []))
                entry[1].append(f"{link.name} is a symbolic link; it was not graded")
        elif path.is_file():
            entry = raw.setdefault(path.resolve().parent.name, ([], []))
            entry[0].append(path)
        else:
            raise GraderError(f"{path} does not exist")
    by_clean: dict[str, list[str]] = {}
    for name in raw:
        by_clean.setdefault(_safe_name(name), []).append(name)
    submissions = []
    for clean, names in by_clean.items():
        for name in names:
            student, notes = clean, list(raw[name][1])
            if len(names) > 1 or clean.lower() in RESERVED_NAMES:
                student = f"{clean}-{_short_hash(name)}"
                why = ("is reserved for the grader's own files" if clean.lower() in RESERVED_NAMES
                       else f"collides with {', '.join(repr(n) for n in names if n != name)} "
                            "once cleaned")
                notes.append(f"folder {name!r} {why}; its results are in {student}/")
            submissions.append(Submission(student, raw[name][0], notes))
    return sorted(submissions, key=lambda s: s.student)


def choose_notebook(sub: Submission, assignment: str) -> tuple[Path | None, list[str]]:
    """The notebook to grade, and a note when there were several."""
    if not sub.notebooks:
        return None, []
    if len(sub.notebooks) == 1:
        return sub.notebooks[0], []
    named = [p for p in sub.notebooks if p.stem == assignment] or \
            [p for p in sub.notebooks if assignment in p.stem]
    chosen = named[0] if named else max(sub.notebooks, key=lambda p: os.lstat(p).st_mtime)
    others = ", ".join(p.name for p in sub.notebooks if p != chosen)
    return chosen, [f"several notebooks were handed in; graded {chosen.name} (not {others})"]


def _student_folder(out_dir: Path, student: str) -> Path:
    """``out_dir/student`` as a real folder (a file or symlink planted there is removed)."""
    folder = out_dir / student
    if folder.is_symlink() or (folder.exists() and not folder.is_dir()):
        folder.unlink()
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def write_student(out_dir: Path, result: dict) -> None:
    folder = _student_folder(out_dir, result["student"])
    write_atomic(folder / "feedback.md", feedback.markdown(result))
    write_atomic(folder / "feedback.html", feedback.to_html(result))
    write_json(folder / "results.json", results_json(result))
    write_json(folder / "result.json", result)  # last: its presence means "done"


def _grade_one(sub: Submission, assignment: str, out_dir: Path, seed: int, limits: Limits,
               reference: str = "", kernels: dict | None = None) -> dict:
    from autograder.grade import grade_submission, not_graded_result

    suite = get_suite(assignment)
    path, notes = choose_notebook(sub, assignment)
    try:
        result = grade_submission(path, sub.student, suite, seed, limits, sub.notes + notes, **(kernels or {}))
        if reference and result.get("isolation") is not None:
            result["isolation"]["reference"] = reference
    except Exception as exc:  # a grader bug must not cost the other students their grade
        result = not_graded_result(sub.student, suite, seed,
                                   f"not graded (grader error: {type(exc).__name__}: {exc}); "
                                   "please report it", sub.notes + notes, path)
    write_student(out_dir, result)
    return {"student": sub.student, "score": result["score"], "max_score": result["max_score"],
            "graded": result.get("graded", True)}


def _write_not_graded(sub: Submission, assignment: str, out_dir: Path, seed: int,
                      why: str) -> dict:
    from autograder.grade import not_graded_result

    result = not_graded_result(sub.student, get_suite(assignment), seed,
                               f"not graded (grader error): {why}", sub.notes)
    write_student(out_dir, result)
    return {"student": sub.student, "score": 0.0, "max_score": result["max_score"],
            "graded": False}


def _die_with_parent() -> None:
    """Worker initializer: a worker (and so its kernels) never outlives the grader."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _already_done(out_dir: Path, student: str, assignment: str) -> bool:
    try:
        return json.loads((out_dir / student / "result.json").read_text())["assignment"] == assignment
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


def grade_batch(paths: list[Path], assignment: str, out_dir: Path, jobs: int = 1,
                seed: int | None = None, cell_timeout: float = 60.0, force: bool = False,
                progress: bool = False, submission_timeout: float = 1800.0,
                unsafe_trusted_no_sandbox: bool = False, overlays=(),
                single_student_uid: bool = False) -> str:
    """Grade every submission; returns a one-line summary.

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
    limits = Limits(cell_timeout=cell_timeout, submission_timeout=submission_timeout,
                    unsafe_trusted_no_sandbox=unsafe_trusted_no_sandbox,
                    single_student_uid=single_student_uid)
    try:
        mode = select_mode(limits)
    except SandboxUnavailable as exc:
        raise GraderError(str(exc)) from exc
    try:
        kernel, allowing_kernel, reference = grading_kernels(assignment)
    except RuntimeError as exc:  # a runtime package of the kernel is not installed here
        raise GraderError(str(exc)) from exc
    kernels = {"kernel": {**kernel, "overlays": list(overlays)},
               "allowing_kernel": None if allowing_kernel is None else {**allowing_kernel, "overlays": list(overlays)}}
    submissions = find_submissions(paths)
    if not submissions:
        raise GraderError("no submissions found")
    check_folders(paths, out_dir)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        os.chmod(out_dir, 0o700)
    except OSError as exc:
        raise GraderError(f"cannot create {out_dir}: {exc}") from exc
    seed = secrets.randbelow(2**31) if seed is None else seed
    sweep_stale_folders()
    todo = [s for s in submissions if force or not _already_done(out_dir, s.student, assignment)]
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
    try:
        write_similarity_report(out_dir, {s.student: choose_notebook(s, assignment)[0] for s in submissions},
                                assignment)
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
            + f"; kernels: {mode}; seed {seed}; results in {out_dir}")
