"""Notebook 08 says what its suite and data do: the mistakes table names every misconception exactly, the
prediction comes before its answer, and no cell is a wall."""

from __future__ import annotations

import re
from pathlib import Path

import nbformat

from autograder.suites import get_suite

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "solutions" / "08_motion_capture_ik.ipynb"


def _mistakes_table() -> list[tuple[str, str]]:
    """The rows of section 9's tables: its heading cell and the Markdown cells after it, up to the next code cell."""
    nb = nbformat.read(NOTEBOOK, as_version=4)
    start = next(i for i, c in enumerate(nb.cells) if c.cell_type == "markdown" and "## 9. Common mistakes" in c.source)
    rows = []
    for cell in nb.cells[start:]:
        if cell.cell_type != "markdown" or (cell is not nb.cells[start] and cell.source.lstrip().startswith("#")):
            break
        rows += re.findall(r"^\| ([^|`]+?) \| `([^`]+)` \|", cell.source, flags=re.MULTILINE)  # mistake, exercise
    assert rows, "no rows found in the common mistakes table"
    return rows


def test_mistakes_table_lists_every_misconception_by_its_exact_name():
    suite = get_suite("08_motion_capture_ik")
    expected = [(m.name, ex.name) for ex in suite.exercises if ex.kind == "function" for m in ex.misconceptions]
    assert _mistakes_table() == expected


TRUTH_CELLS = {"predict_euler_lock_step": "euler_once = ik3d.euler_dls_step",
               "predict_pole_vector": "arm_ik = student_or_reference(two_bone_ik)"}


def test_each_prediction_is_asked_with_its_choices_before_the_cell_that_computes_its_answer():
    suite = get_suite("08_motion_capture_ik")
    predictions = [ex for ex in suite.exercises if ex.kind == "prediction"]
    assert sorted(ex.name for ex in predictions) == sorted(TRUTH_CELLS)
    source = [c.source for c in nbformat.read(NOTEBOOK, as_version=4).cells]
    for ex in predictions:
        check_cell = source.index(f"check({ex.name})")
        question = next(i for i, s in enumerate(source) if f"Answer in `{ex.name}`" in s)
        truth = next(i for i, s in enumerate(source) if TRUTH_CELLS[ex.name] in s)
        assert question < check_cell < truth
        for choice, _ in ((m.name.split("'")[1], m) for m in ex.misconceptions):
            assert f"\n{choice}) " in source[question], f"{ex.name}: choice {choice} is not in the question"
        assert f"\n{ex.oracle()}) " in source[question]


def test_every_cell_a_student_reads_is_short():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    for i, cell in enumerate(nb.cells):
        lines = len(cell.source.splitlines())
        if cell.cell_type == "markdown":
            assert lines <= 25, f"markdown cell {i} has {lines} lines"
        elif "### BEGIN SOLUTION" not in cell.source:
            assert lines <= 15, f"code cell {i} has {lines} lines"


def test_notebook_reads_the_shipped_clip_and_the_clip_is_documented():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    source = "\n".join(c.source for c in nb.cells)
    assert "mocapbank_kneel.bvh" in source
    readme = (ROOT / "artanim_ref" / "data" / "README.md").read_text()
    assert "mocapbank_kneel.bvh" in readme and "MIT" in readme
    assert "data/" in (ROOT / "README.md").read_text()
