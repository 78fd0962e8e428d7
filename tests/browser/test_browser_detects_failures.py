"""The browser checks can fail: broken notebooks, written into the server's copy, are caught.

Each notebook here is built for one failure the course tests must see: an
exception, a widget that does not render, a slider whose figure never
changes, and a slow redraw that must not be judged on an in-between state.
"""

from __future__ import annotations

from pathlib import Path

import nbformat
import pytest

pytestmark = pytest.mark.browser

HEADER = "%matplotlib widget\nimport time\nimport ipywidgets as widgets\nimport matplotlib.pyplot as plt"

FIGURE_AND_SLIDER = """
with plt.ioff():
    fig, ax = plt.subplots(figsize=(3, 3))
(line,) = ax.plot([0, 1], [0, 0])
ax.set_ylim(-10, 10)
slider = widgets.IntSlider(value=0, min=0, max=9, description='y')


def update(change):
{body}


slider.observe(update, names='value')
widgets.VBox([slider, fig.canvas])
"""


def _write(lab, name: str, *sources: str) -> str:
    """Write a notebook with these code cells into the server's folder; return its served path."""
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}
    nb.cells = [nbformat.v4.new_code_cell(source) for source in sources]
    folder = lab.root / "selftest"
    folder.mkdir(exist_ok=True)
    nbformat.write(nb, folder / name)
    return f"selftest/{name}"


def _slider_figure(body: str) -> str:
    return FIGURE_AND_SLIDER.format(body="\n".join("    " + line for line in body.strip().splitlines()))


def test_an_exception_is_reported_and_run_all_halts(lab, notebook_page):
    served = _write(lab, "raises.ipynb", "print('before')", "raise ValueError('the quaternion has zero norm')", "1")
    notebook_page.open(lab.lab_url(served))
    notebook_page.run_all()
    problems = notebook_page.output_problems()
    assert [(p.cell, p.kind) for p in problems] == [(1, "exception")], problems
    assert "zero norm" in problems[0].text
    assert notebook_page.unrun_code_cells() == [2]


def test_stderr_warning_is_not_an_error(lab, notebook_page):
    served = _write(lab, "warns.ipynb", "import warnings\nwarnings.warn('angles look like degrees')")
    notebook_page.open(lab.lab_url(served))
    notebook_page.run_all()
    assert notebook_page.output_problems() == []
    assert notebook_page.unrun_code_cells() == []


def test_a_widget_that_cannot_render_is_reported(lab, notebook_page):
    ghost = (
        "from ipywidgets import DOMWidget\n"
        "from traitlets import Unicode\n\n\n"
        "class Ghost(DOMWidget):\n"
        "    _model_module = Unicode('artanim-no-such-module').tag(sync=True)\n"
        "    _model_module_version = Unicode('1.0.0').tag(sync=True)\n"
        "    _model_name = Unicode('GhostModel').tag(sync=True)\n"
        "    _view_module = Unicode('artanim-no-such-module').tag(sync=True)\n"
        "    _view_module_version = Unicode('1.0.0').tag(sync=True)\n"
        "    _view_name = Unicode('GhostView').tag(sync=True)\n\n\n"
        "Ghost()"
    )
    served = _write(lab, "ghost_widget.ipynb", ghost)
    notebook_page.open(lab.lab_url(served))
    notebook_page.run_all()
    kinds = {p.kind for p in notebook_page.output_problems()}
    assert kinds & {"widget error", "widget not rendered"}, notebook_page.output_problems()


def test_a_slider_that_does_not_redraw_changes_no_canvas(lab, notebook_page):
    # Changing the line would redraw it (pyplot redraws stale figures in interactive mode),
    # so this callback only stores the value, like a callback that updates the wrong object.
    body = "global last_value\nlast_value = change['new']"
    served = _write(lab, "no_redraw.ipynb", HEADER, _slider_figure(body))
    notebook_page.open(lab.lab_url(served))
    notebook_page.run_all()
    assert notebook_page.widget_counts()["drawn_canvases"] == 1
    move = notebook_page.move_slider(0)
    assert move.value_after != move.value_before
    assert move.changed_canvases == []
    assert move.latency_ms is None


def test_a_slow_redraw_is_waited_for_and_timed(lab, notebook_page):
    """The kernel is busy 0.6 s before the figure changes: the change is seen, and timed after it."""
    body = "time.sleep(0.6)\nline.set_ydata([change['new']] * 2)\nfig.canvas.draw_idle()"
    served = _write(lab, "slow_redraw.ipynb", HEADER, _slider_figure(body))
    notebook_page.open(lab.lab_url(served))
    notebook_page.run_all()
    move = notebook_page.move_slider(0)
    assert move.changed_canvases == [0]
    assert move.latency_ms is not None and move.latency_ms >= 600.0, move


def test_the_server_uses_its_private_settings_and_a_copy_of_the_course(lab):
    """No news pop-up, every cell in the DOM, and the served folder is not the repository."""

    def schema_default(plugin: str, key: str):
        return lab.api_get(f"/lab/api/settings/{plugin}")["schema"]["properties"][key]["default"]

    assert schema_default("@jupyterlab/apputils-extension:notification", "fetchNews") == "false"
    assert schema_default("@jupyterlab/notebook-extension:tracker", "windowingMode") == "none"
    repo = Path(__file__).resolve().parents[2]
    assert repo not in lab.root.resolve().parents and lab.root.resolve() != repo
