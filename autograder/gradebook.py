"""gradebook.csv: one row per student (student, score, max_score, one column per exercise).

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


def write_gradebook(out_dir: Path, exercise_ids: list[str], assignment: str) -> Path:
    """Collect every ``out_dir/*/result.json`` of ``assignment`` into ``gradebook.csv``."""
    results = []
    for path in sorted(out_dir.glob("*/result.json")):
        try:
            result = json.loads(path.read_text())
        except (OSError, ValueError, RecursionError):
            continue
        if isinstance(result, dict) and result.get("assignment") == assignment:
            results.append(result)
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerows(rows(results, exercise_ids))
    target = out_dir / "gradebook.csv"
    write_atomic(target, buffer.getvalue())
    return target
