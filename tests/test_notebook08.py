"""Notebook 08 says what its suite and data do: the mistakes table names every misconception exactly."""

from __future__ import annotations

import re
from pathlib import Path

import nbformat

from autograder.suites import get_suite

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "solutions" / "08_motion_capture_ik.ipynb"


def _mistakes_table() -> list[tuple[str, str]]:
    nb = nbformat.read(NOTEBOOK, as_version=4)
    cell = next(c for c in nb.cells if c.cell_type == "markdown" and "## 9. Common mistakes" in c.source)
    rows = re.findall(r"^\| ([^|`]+?) \| `([^`]+)` \|", cell.source, flags=re.MULTILINE)  # mistake, exercise
    assert rows, "no rows found in the common mistakes table"
    return rows


def test_mistakes_table_lists_every_misconception_by_its_exact_name():
    suite = get_suite("08_motion_capture_ik")
    expected = [(m.name, ex.name) for ex in suite.exercises for m in ex.misconceptions]
    assert _mistakes_table() == expected


def test_notebook_reads_the_shipped_clip_and_the_clip_is_documented():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    source = "\n".join(c.source for c in nb.cells)
    assert "mocapbank_kneel.bvh" in source
    readme = (ROOT / "artanim_ref" / "data" / "README.md").read_text()
    assert "mocapbank_kneel.bvh" in readme and "MIT" in readme
    assert "data/" in (ROOT / "README.md").read_text()
