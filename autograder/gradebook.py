"""gradebook.csv: one row per student (student, score, max_score, one column per exercise)."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

from autograder.files import write_atomic


def rows(results: list[dict], exercise_ids: list[str]) -> list[list]:
    table = [["student", "score", "max_score", *exercise_ids]]
    for result in sorted(results, key=lambda r: r["student"]):
        scores = {e["id"]: e["score"] for e in result["exercises"]}
        table.append([result["student"], result["score"], result["max_score"],
                      *[scores.get(i, 0.0) for i in exercise_ids]])
    return table


def write_gradebook(out_dir: Path, exercise_ids: list[str], assignment: str) -> Path:
    """Collect every ``out_dir/*/result.json`` of ``assignment`` into ``gradebook.csv``."""
    results = []
    for path in sorted(out_dir.glob("*/result.json")):
        try:
            result = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        if result.get("assignment") == assignment:
            results.append(result)
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerows(rows(results, exercise_ids))
    target = out_dir / "gradebook.csv"
    write_atomic(target, buffer.getvalue())
    return target
