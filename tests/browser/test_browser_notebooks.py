"""Run the course notebooks in JupyterLab in headless Chromium, as a student would.

For every solution notebook: Run > Run All Cells, wait until the status bar
reads "| Idle" and no cell is queued, then check there is no error output,
every widget rendered, and the sliders of each widget (the sliders shown by
one cell) redraw its figure; every slider is moved at least once, and the
latency from a slider move to the redrawn figure is measured per widget. For every student notebook
(``notebooks/``, made by ``python -m autograder release``): Run All goes to
the end and each check cell says "not implemented yet". And for every
assignment's class handout (``python -m autograder handout``), in a kernel
that sees that handout only: its own notebook runs to the end, each check
says "not implemented yet", and each demo that needs a withheld function
says which one to write first.

The fixture notebooks in ``fixtures/`` run too, so the machinery is tested
even before the course notebooks exist.
"""

from __future__ import annotations

import statistics
import time
import warnings
from pathlib import Path

import nbformat
import pytest
from lab_page import NotebookPage

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[2]
FIXTURES = Path(__file__).parent / "fixtures"

#: Slider moves per widget (the sliders of one output cell, in turn) for the latency median.
MOVES_PER_WIDGET = 10


def _notebooks(folder: str, fixture: str) -> list[pytest.param]:
    """``(path in the server, path in the repo)`` for ``folder/*.ipynb`` plus one fixture notebook."""
    found = [(f"{folder}/{p.name}", p) for p in sorted((REPO / folder).glob("*.ipynb"))]
    found.append((f"fixtures/{fixture}", FIXTURES / fixture))
    return [pytest.param(served, source, id=served) for served, source in found]


SOLUTIONS = _notebooks("solutions", "widgets_fixture.ipynb")
STUDENT_NOTEBOOKS = _notebooks("notebooks", "student_fixture.ipynb")


def _screenshot_name(served: str) -> str:
    return served.replace("/", "__").removesuffix(".ipynb") + ".png"


def _save_screenshot(notebook: NotebookPage, path: Path) -> None:
    """Save a screenshot (in parts if long); a failure here must not hide the test's own failure."""
    for stale in path.parent.glob(f"{path.stem}_part*.png"):
        stale.unlink()
    try:
        notebook.screenshot(str(path))
    except Exception as exc:  # the page may be gone after an earlier failure
        warnings.warn(f"no screenshot {path.name}: {exc}", stacklevel=2)


def _run_all_and_check(notebook: NotebookPage, url: str) -> None:
    """Open, Run All, and fail on error outputs or on cells that did not run."""
    notebook.open(url)
    notebook.run_all()
    problems = notebook.output_problems()
    assert not problems, "error output after Run All:\n" + "\n".join(map(str, problems))
    unrun = notebook.unrun_code_cells()
    assert not unrun, f"Run All halted: code cells {unrun} (0-based, code cells only) have no execution count"


def _measure_widget(notebook: NotebookPage, sliders: list[dict], moves: int) -> dict:
    """Move the sliders of one widget (one output cell) in turn, at least ``moves`` times in all.

    Every slider is moved at least once. Returns the latencies of the moves that changed a
    figure, the canvases changed, and the labels of sliders that changed none.
    """
    latencies: list[float] = []
    changed: set[int] = set()
    responsive: set[int] = set()
    notes: list[str] = []
    for n in range(max(moves, len(sliders))):
        slider = sliders[n % len(sliders)]
        move = notebook.move_slider(slider["index"])
        if move.value_before == move.value_after:
            notes.append(f"{slider['label']!r}: the arrow keys did not change its value ({move.value_before})")
        elif move.changed_canvases:
            responsive.add(slider["index"])
            changed.update(move.changed_canvases)
            if move.latency_ms is not None:
                latencies.append(move.latency_ms)
    silent = [f"{s['label']!r} (slider #{s['index']} of the notebook)" for s in sliders if s["index"] not in responsive]
    if silent:
        notes.append(f"changed no figure: {silent}")
    return {"latencies": latencies, "canvases": sorted(changed), "silent": silent, "notes": notes}


def _widget_name(sliders: list[dict]) -> str:
    labels = [s["label"] or f"slider {s['index']}" for s in sliders]
    name = labels[0] if len(labels) == 1 else f"{labels[0]} +{len(labels) - 1} sliders"
    return f"cell {sliders[0]['cell']}: {name}"


@pytest.mark.parametrize(("served", "source"), SOLUTIONS)
def test_solution_notebook_runs_and_widgets_respond(served, source, notebook_page, lab, screenshots_dir, latency_rows):
    """Run All without errors; every widget renders; each widget's sliders redraw a figure (timed)."""
    notebook = notebook_page
    try:
        _run_all_and_check(notebook, lab.lab_url(served))

        counts = _counts_when_drawn(notebook)
        assert counts["figures"] == counts["drawn_canvases"], (
            f"{counts['figures']} ipympl figures but only {counts['drawn_canvases']} drew an image: {counts}"
        )
        sliders = [s for s in notebook.sliders() if s["enabled"] and s["visible"]]
        assert sliders, f"no enabled, visible slider in {served}; every course notebook has one ({counts})"

        widgets: dict[int, list[dict]] = {}
        for slider in sliders:
            widgets.setdefault(slider["cell"], []).append(slider)
        dead = []
        for group in widgets.values():
            result = _measure_widget(notebook, group, MOVES_PER_WIDGET)
            latencies = result["latencies"]
            latency_rows.append({
                "notebook": served, "widget": _widget_name(group), "sliders": [s["label"] for s in group],
                "median_ms": round(statistics.median(latencies), 1) if latencies else None,
                "moves": len(latencies), "samples_ms": [round(t, 1) for t in latencies],
                "canvases": result["canvases"], "notes": result["notes"],
            })  # fmt: skip
            if not latencies:
                dead.append(_widget_name(group))
            elif result["silent"]:
                warnings.warn(f"{served}, {_widget_name(group)}: {result['notes']}", stacklevel=1)
        assert not dead, f"widgets whose sliders changed no figure once the kernel was idle: {dead}"
        problems = notebook.output_problems()
        assert not problems, "error output after moving the sliders:\n" + "\n".join(map(str, problems))
    finally:
        _save_screenshot(notebook, screenshots_dir / _screenshot_name(served))


def _counts_when_drawn(notebook: NotebookPage, timeout_s: float = 60.0, nudge_after_s: float = 10.0) -> dict:
    """Widget counts, polled until every ipympl figure has drawn or ``timeout_s`` passes.

    A figure's first image is requested by the page once its view exists, so on a
    loaded machine it can arrive after the kernel went idle; a figure still blank after
    ``nudge_after_s`` is scrolled into view and resized, as a reader scrolling to it would.
    """
    start = time.monotonic()
    nudged = False
    while True:
        counts = notebook.widget_counts()
        waited = time.monotonic() - start
        if counts["figures"] == counts["drawn_canvases"] or waited > timeout_s:
            return counts
        if not nudged and waited > nudge_after_s:
            notebook.reveal_undrawn_figures()
            nudged = True
        time.sleep(0.25)


def _output_text_when_shown(notebook: NotebookPage, cell: int, expected: str, timeout_s: float = 15.0) -> str:
    """The cell's output text, polled until it contains ``expected`` or ``timeout_s`` passes.

    On a loaded machine the output area can be filled a moment after the kernel
    reports idle; a missing text is only a failure once it stays missing.
    """
    deadline = time.monotonic() + timeout_s
    while True:
        text = notebook.cell_output_text(cell)
        if expected in text or time.monotonic() > deadline:
            return text
        time.sleep(0.2)


def _check_cells(source: Path) -> list[int]:
    """Indices (among all cells) of the graded check cells of a notebook file."""
    nb = nbformat.read(source, as_version=4)
    return [
        i
        for i, cell in enumerate(nb.cells)
        if cell.cell_type == "code" and cell.metadata.get("nbgrader", {}).get("grade") and "check(" in cell.source
    ]


@pytest.mark.parametrize(("served", "source"), STUDENT_NOTEBOOKS)
def test_student_notebook_runs_to_the_end(served, source, notebook_page, lab, screenshots_dir):
    """The untouched student notebook runs all cells; each check says "not implemented yet" ("not answered yet")."""
    notebook = notebook_page
    try:
        _run_all_and_check(notebook, lab.lab_url(served))
        checks = _check_cells(source)
        assert checks, f"no check cell (nbgrader grade=true, source with check(...)) in {served}"
        # an exercise says "not implemented yet", a prediction (check(predict_...)) "not answered yet"
        cells = nbformat.read(source, as_version=4).cells
        expected = {i: "not answered yet" if "check(predict_" in cells[i].source else "not implemented yet"
                    for i in checks}
        silent = {i: _output_text_when_shown(notebook, i, expected[i]) for i in checks}
        silent = {i: text for i, text in silent.items() if expected[i] not in text}
        assert not silent, "check cells that do not say 'not implemented yet' / 'not answered yet':\n" + "\n".join(
            f"cell {i}: {text.strip()[:300]!r}" for i, text in silent.items()
        )
    finally:
        _save_screenshot(notebook, screenshots_dir / _screenshot_name(served))


HANDOUTS = [pytest.param(a, id=f"handout {a}") for a in sorted(p.stem for p in (REPO / "solutions").glob("*.ipynb"))]


@pytest.mark.parametrize("assignment", HANDOUTS)
def test_handout_notebook_runs_to_the_end(assignment, notebook_page, lab, screenshots_dir):
    """In the handout: Run All to the end, checks unwritten, withheld demos say what to write first."""
    from autograder.handout import withheld_functions

    served = f"handouts/{assignment}/notebooks/{assignment}.ipynb"
    source = lab.root / served
    notebook = notebook_page
    try:
        _run_all_and_check(notebook, lab.lab_url(served))
        cells = nbformat.read(source, as_version=4).cells
        withheld = set(withheld_functions(assignment))
        expected = {}
        for i in _check_cells(source):
            expected[i] = "not answered yet" if "check(predict_" in cells[i].source else "not implemented yet"
        for i, cell in enumerate(cells):
            first = cell.source.split("\n", 1)[0] if cell.cell_type == "code" else ""
            if first.startswith("%%needs") and set(first.split()[1:]) & withheld:
                expected[i] = "This cell uses"
        assert any(text == "This cell uses" for text in expected.values()), "no withheld demo: nothing tested"
        shown = {i: _output_text_when_shown(notebook, i, text) for i, text in expected.items()}
        wrong = {i: text for i, text in shown.items() if expected[i] not in text}
        assert not wrong, "cells that do not say what they should:\n" + "\n".join(
            f"cell {i} (expected {expected[i]!r}): {text.strip()[:300]!r}" for i, text in wrong.items())
    finally:
        _save_screenshot(notebook, screenshots_dir / _screenshot_name(served))
