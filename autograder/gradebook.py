"""gradebook.csv: one row per student (student, score, max_score, one column per exercise);
students.csv: where each student's files are (the folder named after the student, made safe).

Text cells that a spreadsheet would read as a formula (starting with ``=``,
``+``, ``-``, ``@``, a tab or a carriage return) are neutralised as OWASP
recommends: prefixed with a single quote. A submission the grader failed to
grade has ``not graded`` in its score cells, never a silent 0.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

from autograder.files import write_atomic

FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")
NOT_GRADED = "not graded"


def neutralise(cell):
    """A CSV cell that no spreadsheet evaluates as a formula.

    Examples
    --------
    >>> neutralise("=HYPERLINK(\\"http://x\\")"), neutralise("ann"), neutralise(-1.5)
    ('\\'=HYPERLINK("http://x")', 'ann', -1.5)
    """
    if isinstance(cell, str) and cell.startswith(FORMULA_STARTS):
        return "'" + cell
    return cell


def rows(results: list[dict], exercise_ids: list[str]) -> list[list]:
    table = [["student", "score", "max_score", *exercise_ids]]
    for result in sorted(results, key=lambda r: str(r["student"])):
        if result.get("graded", True) is False:
            row = [result["student"], NOT_GRADED, result["max_score"],
                   *[NOT_GRADED] * len(exercise_ids)]
        else:
            scores = {e["id"]: e["score"] for e in result["exercises"]}
            row = [result["student"], result["score"], result["max_score"],
                   *[scores.get(i, 0.0) for i in exercise_ids]]
        table.append([neutralise(cell) for cell in row])
    return table


def _results(out_dir: Path, assignment: str) -> list[tuple[str, dict]]:
    """``(folder, result)`` of every ``out_dir/*/result.json`` of ``assignment``."""
    results = []
    for path in sorted(out_dir.glob("*/result.json")):
        try:
            result = json.loads(path.read_text(encoding="utf-8", errors="replace"))
        except (OSError, ValueError, RecursionError):
            continue
        if isinstance(result, dict) and result.get("assignment") == assignment:
            results.append((path.parent.name, result))
    return results


def _write_csv(target: Path, table: list[list]) -> Path:
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerows(table)
    write_atomic(target, buffer.getvalue())
    return target


def write_gradebook(out_dir: Path, exercise_ids: list[str], assignment: str) -> Path:
    """Collect every ``out_dir/*/result.json`` of ``assignment`` into ``gradebook.csv``."""
    return _write_csv(out_dir / "gradebook.csv",
                      rows([result for _, result in _results(out_dir, assignment)], exercise_ids))


def write_students(out_dir: Path, assignment: str) -> Path:
    """``students.csv``: for each student of ``assignment`` in ``out_dir``, the folder of their files and
    the notebook graded (sorted by student)."""
    table = [["student", "folder", "notebook"]]
    for folder, result in sorted(_results(out_dir, assignment), key=lambda r: str(r[1]["student"])):
        table.append([neutralise(cell) for cell in (result["student"], folder, result.get("notebook") or "")])
    return _write_csv(out_dir / "students.csv", table)
