"""Grading a batch: find the submissions, grade each (in parallel), write every file.

For each student ``DIR/<student>/`` gets ``result.json``, ``feedback.md``,
``feedback.html`` and Gradescope's ``results.json``; ``DIR/gradebook.csv``
collects everyone. Every file is written atomically, and a student whose
``result.json`` exists is skipped unless ``force``.
"""

from __future__ import annotations

import json
import os
import re
import secrets
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from autograder import feedback
from autograder.files import write_atomic, write_json
from autograder.gradebook import write_gradebook
from autograder.gradescope import results_json
from autograder.sandbox import Limits
from autograder.similarity import write_similarity_report
from autograder.suites import get_suite


class GraderError(Exception):
    """The grader itself cannot run (bad arguments, unknown assignment, no output folder)."""


@dataclass
class Submission:
    student: str
    notebooks: list[Path]


def _safe_name(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9._@-]", "_", name).strip(".") or "student"


def find_submissions(paths: list[Path]) -> list[Submission]:
    """Students and their notebooks.

    A folder with subfolders: one student per subfolder. A folder without
    subfolders: that folder is one student. A notebook file: its parent
    folder is the student.
    """
    by_student: dict[str, list[Path]] = {}
    for path in paths:
        if path.is_dir():
            subdirs = sorted(p for p in path.iterdir() if p.is_dir() and not p.name.startswith("."))
            folders = subdirs or [path]
            for folder in folders:
                found = sorted(p for p in folder.rglob("*.ipynb")
                               if ".ipynb_checkpoints" not in p.parts)
                by_student.setdefault(_safe_name(folder.name), []).extend(found)
        elif path.is_file():
            by_student.setdefault(_safe_name(path.resolve().parent.name), []).append(path)
        else:
            raise GraderError(f"{path} does not exist")
    return [Submission(s, nbs) for s, nbs in sorted(by_student.items())]


def choose_notebook(sub: Submission, assignment: str) -> tuple[Path | None, list[str]]:
    """The notebook to grade, and a note when there were several."""
    if not sub.notebooks:
        return None, []
    if len(sub.notebooks) == 1:
        return sub.notebooks[0], []
    named = [p for p in sub.notebooks if p.stem == assignment] or \
            [p for p in sub.notebooks if assignment in p.stem]
    chosen = named[0] if named else max(sub.notebooks, key=lambda p: p.stat().st_mtime)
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


def _grade_one(sub: Submission, assignment: str, out_dir: Path, seed: int, limits: Limits) -> dict:
    from autograder.grade import grade_submission

    suite = get_suite(assignment)
    path, notes = choose_notebook(sub, assignment)
    try:
        result = grade_submission(path, sub.student, suite, seed, limits, notes)
    except Exception as exc:  # a grader bug must not cost the other students their grade
        result = {"student": sub.student, "assignment": assignment, "score": 0.0,
                  "max_score": suite.max_score, "seed": seed, "isolation": None,
                  "errors": [f"internal grader error ({type(exc).__name__}: {exc}); "
                             "please report it"],
                  "exercises": [{"id": e.name, "score": 0.0, "max_score": float(e.points),
                                 "status": "error", "feedback": "not graded (grader error)",
                                 "flags": []} for e in suite.exercises]}
    write_student(out_dir, result)
    return {"student": sub.student, "score": result["score"], "max_score": result["max_score"]}


def _already_done(out_dir: Path, student: str, assignment: str) -> bool:
    try:
        return json.loads((out_dir / student / "result.json").read_text())["assignment"] == assignment
    except (OSError, ValueError, KeyError, TypeError):
        return False


def grade_batch(paths: list[Path], assignment: str, out_dir: Path, jobs: int = 1,
                seed: int | None = None, cell_timeout: float = 60.0, force: bool = False,
                progress: bool = False) -> str:
    """Grade every submission; returns a one-line summary."""
    try:
        suite = get_suite(assignment)
    except KeyError as exc:
        raise GraderError(exc.args[0]) from exc
    if jobs < 1:
        raise GraderError("--jobs must be at least 1")
    submissions = find_submissions(paths)
    if not submissions:
        raise GraderError("no submissions found")
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        if os.geteuid() == 0:
            os.chmod(out_dir, 0o700)  # sandboxed kernels run as another uid
    except OSError as exc:
        raise GraderError(f"cannot create {out_dir}: {exc}") from exc
    seed = secrets.randbelow(2**31) if seed is None else seed
    hide = [str(out_dir.resolve())] + [str(p.resolve() if p.is_dir() else p.resolve().parent)
                                       for p in paths]
    limits = Limits(cell_timeout=cell_timeout, hide=tuple(dict.fromkeys(hide)))
    todo = [s for s in submissions if force or not _already_done(out_dir, s.student, assignment)]
    started = time.monotonic()
    done, failed = [], []
    if jobs == 1 or len(todo) <= 1:
        for sub in todo:
            try:
                done.append(_grade_one(sub, assignment, out_dir, seed, limits))
            except Exception as exc:
                failed.append(f"{sub.student}: {type(exc).__name__}: {exc}")
                continue
            if progress:
                print(f"  {done[-1]['student']}: {done[-1]['score']:g}/{done[-1]['max_score']:g}")
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            futures = [pool.submit(_grade_one, s, assignment, out_dir, seed, limits) for s in todo]
            for sub, future in zip(todo, futures, strict=True):
                try:
                    done.append(future.result())
                except Exception as exc:
                    failed.append(f"{sub.student}: {type(exc).__name__}: {exc}")
                    continue
                if progress:
                    print(f"  {done[-1]['student']}: {done[-1]['score']:g}/{done[-1]['max_score']:g}")
    write_gradebook(out_dir, [e.name for e in suite.exercises], assignment)
    write_similarity_report(out_dir, {s.student: choose_notebook(s, assignment)[0] for s in submissions},
                            assignment)
    if failed:
        raise GraderError("could not write the results of: " + "; ".join(failed))
    elapsed = time.monotonic() - started
    skipped = len(submissions) - len(todo)
    return (f"graded {len(done)} submission(s) of {assignment} in {elapsed:.1f} s"
            + (f", kept {skipped} already graded (use --force to redo)" if skipped else "")
            + f"; seed {seed}; results in {out_dir}")
