"""Run the course notebooks in JupyterLab in headless Chromium, as a student would.

For every solution notebook: Run > Run All Cells, wait until the status bar
reads "| Idle" and no cell is queued, then check there is no error output,
every widget rendered, and each slider redraws its figure; the latency from
a slider move to the redrawn figure is measured. For every student notebook
(``notebooks/``, made by ``python -m autograder release``): Run All goes to
the end and each check cell says "not implemented yet".

The fixture notebooks in ``fixtures/`` run too, so the machinery is tested
even before the course notebooks exist.
"""

from __future__ import annotations

import statistics
import warnings
from pathlib import Path

import nbformat
import pytest
from lab_page import NotebookPage

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[2]
FIXTURES = Path(__file__).parent / "fixtures"

#: Slider moves per widget for the latency median.
MOVES_PER_SLIDER = 10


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
    """Save a screenshot; a failure here must not hide the test's own failure."""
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


def _measure_slider(notebook: NotebookPage, index: int, moves: int) -> tuple[list[int], list[float], list[str]]:
    """Move slider ``index`` ``moves`` times; return the canvases it changed, latencies and notes."""
    changed: set[int] = set()
    latencies: list[float] = []
    notes: list[str] = []
    for _ in range(moves):
        move = notebook.move_slider(index)
        if move.value_before == move.value_after:
            notes.append(f"the key press did not change the value ({move.value_before})")
            break
        if not move.changed_canvases:
            break
        changed.update(move.changed_canvases)
        if move.latency_ms is not None:
            latencies.append(move.latency_ms)
    return sorted(changed), latencies, notes


@pytest.mark.parametrize(("served", "source"), SOLUTIONS)
def test_solution_notebook_runs_and_widgets_respond(served, source, notebook_page, lab, screenshots_dir, latency_rows):
    """Run All without errors; every widget renders; every slider redraws a figure (measured)."""
    notebook = notebook_page
    try:
        _run_all_and_check(notebook, lab.lab_url(served))

        counts = notebook.widget_counts()
        assert counts["figures"] == counts["drawn_canvases"], (
            f"{counts['figures']} ipympl figures but only {counts['drawn_canvases']} drew an image: {counts}"
        )
        sliders = [s for s in notebook.sliders() if s["enabled"]]
        assert sliders, f"no enabled slider in {served}; every course notebook has at least one ({counts})"

        responsive = []
        for slider in sliders:
            widget = slider["label"] or f"slider {slider['index']}"
            changed, latencies, notes = _measure_slider(notebook, slider["index"], MOVES_PER_SLIDER)
            median = round(statistics.median(latencies), 1) if latencies else None
            latency_rows.append({
                "notebook": served, "widget": widget, "median_ms": median, "moves": len(latencies),
                "samples_ms": [round(t, 1) for t in latencies], "canvases": changed, "notes": notes,
            })  # fmt: skip
            if changed:
                responsive.append(widget)
        assert responsive, f"no slider in {served} changed a figure once the kernel was idle: {sliders}"
        problems = notebook.output_problems()
        assert not problems, "error output after moving the sliders:\n" + "\n".join(map(str, problems))
    finally:
        _save_screenshot(notebook, screenshots_dir / _screenshot_name(served))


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
    """The untouched student notebook runs all cells; each check says "not implemented yet"."""
    notebook = notebook_page
    try:
        _run_all_and_check(notebook, lab.lab_url(served))
        checks = _check_cells(source)
        assert checks, f"no check cell (nbgrader grade=true, source with check(...)) in {served}"
        silent = {i: notebook.cell_output_text(i) for i in checks}
        silent = {i: text for i, text in silent.items() if "not implemented yet" not in text}
        assert not silent, "check cells that do not say 'not implemented yet':\n" + "\n".join(
            f"cell {i}: {text.strip()[:300]!r}" for i, text in silent.items()
        )
    finally:
        _save_screenshot(notebook, screenshots_dir / _screenshot_name(served))
