"""Notebook 08 says what its suite and data do: the mistakes table names every misconception exactly, the
prediction comes before its answer, and no cell is a wall."""

from __future__ import annotations

import re
from pathlib import Path

import nbformat
import pytest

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
        # a demo's first line `%%needs two_bone_ik` names what it runs on; it is not text to read
        lines = len([line for line in cell.source.splitlines() if not line.startswith("%%needs")])
        if cell.cell_type == "markdown":
            assert lines <= 25, f"markdown cell {i} has {lines} lines"
        elif "### BEGIN SOLUTION" not in cell.source:
            assert lines <= 15, f"code cell {i} has {lines} lines"


def test_notebook_reads_the_shipped_clip_and_the_clip_is_documented():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    source = "\n".join(c.source for c in nb.cells)
    assert "cmu_02_01_walk.bvh" in source and "ref.SAMPLE_CAPTURE" in source
    assert "obtained from mocap.cs.cmu.edu" in source            # CMU's acknowledgement, where the data is used
    readme = (ROOT / "artanim_ref" / "data" / "README.md").read_text()
    assert "cmu_02_01_walk.bvh" in readme and "Terms of the data" in readme
    assert "data/" in (ROOT / "README.md").read_text()


# --------------------------------------------------------------------------- every quoted number is printed


def test_the_number_finder_sees_quoted_numbers_and_only_them():
    from notebook_numbers import quoted_numbers, shown

    text = "DLS stops at 0.141, CCD at 0.0735 with 35° cones and 4 cm; $x = 0.5$, `0.2`, notebook 05, 3 joints."
    assert quoted_numbers(text) == ["0.141", "0.0735", "35", "4"]
    assert shown("0.0735", [7.35158e-02]) and shown("35", [35.0]) and shown("13", [12.99])
    assert not shown("0.141", [0.1404]) and not shown("0.716", [0.7149]) and not shown("4", [4.6])


@pytest.fixture(scope="module")
def executed_08():
    """Notebook 08 run from top to bottom in its own folder (so it finds notebook 01), outputs kept."""
    from nbclient import NotebookClient

    nb = nbformat.read(NOTEBOOK, as_version=4)
    NotebookClient(nb, timeout=300, kernel_name="python3",
                   resources={"metadata": {"path": str(NOTEBOOK.parent)}}).execute()
    return nb


def test_every_number_the_text_quotes_is_printed_by_a_cell_next_to_it(executed_08):
    from notebook_numbers import unbacked_numbers

    missing = unbacked_numbers(executed_08)
    assert not missing, "numbers in the text that no nearby cell prints: " + ", ".join(
        f"cell {i}: {n}" for i, n in missing)


def test_the_summary_quotes_only_numbers_its_own_cell_prints(executed_08):
    from notebook_numbers import quoted_numbers

    summary = next(i for i, c in enumerate(executed_08.cells) if c.cell_type == "markdown"
                   and c.source.startswith("- A **BVH** file"))
    assert executed_08.cells[summary - 1].cell_type == "code" and quoted_numbers(executed_08.cells[summary].source)
