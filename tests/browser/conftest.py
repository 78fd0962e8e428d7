"""Fixtures for the browser tests: one JupyterLab server and one Chromium per session.

Outside CI the tests are skipped, with the reason, when Chromium or
Playwright is missing; with ``CI`` set, a missing browser is a failure.
Screenshots and ``latency.json`` go to ``tests/screenshots/`` and stay there
after the run.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from lab_page import MONITOR_JS, NotebookPage
from lab_server import copy_course, start_lab, stop_lab

REPO = Path(__file__).resolve().parents[2]
FIXTURES = Path(__file__).parent / "fixtures"
SCREENSHOTS = REPO / "tests" / "screenshots"

CHROMIUM = os.environ.get("ARTANIM_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
VIEWPORT = {"width": 1300, "height": 900}

# The fixture notebooks are opened in the browser, not collected by nbval.
collect_ignore_glob = ["fixtures/*"]

#: One row per slider: filled by the tests, printed and saved at the end of the session.
LATENCY_ROWS: list[dict] = []


def in_ci() -> bool:
    """True when the environment variable CI is set to anything but an empty/false value."""
    return os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")


def _missing_browser(reason: str) -> None:
    if in_ci():
        pytest.fail(f"browser tests must run in CI, but {reason}", pytrace=False)
    pytest.skip(f"browser tests skipped: {reason} (set CI=true to make this a failure)")


@pytest.fixture(scope="session")
def sync_api():
    """The Playwright sync API module, or a skip (a failure in CI) when it is not installed."""
    try:
        from playwright import sync_api
    except ImportError:
        _missing_browser("the Python package playwright is not installed")
    return sync_api


@pytest.fixture(scope="session")
def chromium_path() -> str:
    """Path of the system Chromium, or a skip (a failure in CI) when it is missing."""
    if not (os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)):
        _missing_browser(f"{CHROMIUM} not found (install it with `apt-get install -y chromium`)")
    return CHROMIUM


HANDOUT_KERNEL_PREFIX = "handout-"


def add_handouts(base: Path, root: Path) -> list[str]:
    """Build every assignment's class handout into ``root/handouts/`` with a kernel of its own.

    Each handout's notebooks name the kernel ``handout-<assignment>``, whose spec (in the server's private
    data folder) runs this Python with ``-S`` and ``PYTHONPATH=<handout>:<site-packages>``: it imports
    ``artanim_ref`` and ``autograder`` from that handout only, as a student's kernel would.
    """
    import sys
    import sysconfig

    import nbformat

    from autograder.handout import build_handout
    from autograder.store import course_suites

    served = []
    for suite in course_suites():
        folder = root / "handouts" / suite.assignment
        build_handout(suite.assignment, folder, REPO)
        name = HANDOUT_KERNEL_PREFIX + suite.assignment.replace("_", "-")
        spec = base / "data" / "kernels" / name
        spec.mkdir(parents=True, exist_ok=True)
        (spec / "kernel.json").write_text(json.dumps({
            "argv": [sys.executable, "-S", "-m", "ipykernel_launcher", "-f", "{connection_file}"],
            "display_name": f"handout {suite.assignment}", "language": "python",
            "env": {"PYTHONPATH": os.pathsep.join([str(folder), sysconfig.get_paths()["purelib"]])}}))
        for path in (folder / "notebooks").glob("*.ipynb"):
            nb = nbformat.read(path, as_version=4)
            nb.metadata["kernelspec"] = {"name": name, "display_name": f"handout {suite.assignment}",
                                         "language": "python"}
            nbformat.write(nb, path)
        served.append(suite.assignment)
    return served


@pytest.fixture(scope="session")
def lab(tmp_path_factory, chromium_path):
    """A JupyterLab server running on a temporary copy of the course and its handouts; stopped at the end."""
    base = tmp_path_factory.mktemp("jupyterlab")
    root = base / "course"
    copy_course(REPO, root, sorted(FIXTURES.glob("*.ipynb")))
    add_handouts(base, root)
    server = start_lab(base, root)
    try:
        yield server
    finally:
        stop_lab(server)


@pytest.fixture(scope="session")
def browser(sync_api, chromium_path):
    """One headless Chromium for the whole session."""
    with sync_api.sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=chromium_path, headless=True, args=CHROMIUM_ARGS)
        try:
            yield chromium
        finally:
            chromium.close()


@pytest.fixture
def notebook_page(browser, lab):
    """A fresh browser context with the page monitor; its kernels are shut down afterwards."""
    context = browser.new_context(viewport=VIEWPORT)
    context.add_init_script(MONITOR_JS)
    quiet_ms = float(os.environ.get("ARTANIM_BROWSER_QUIET_MS", "400"))
    try:
        yield NotebookPage(context.new_page(), quiet_ms=quiet_ms)
    finally:
        context.close()
        lab.shutdown_kernels()


@pytest.fixture(scope="session")
def screenshots_dir() -> Path:
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    return SCREENSHOTS


@pytest.fixture(scope="session")
def latency_rows(screenshots_dir):
    """Collects slider latencies; writes ``tests/screenshots/latency.json`` at the end."""
    yield LATENCY_ROWS
    (screenshots_dir / "latency.json").write_text(json.dumps(LATENCY_ROWS, indent=1) + "\n")


def pytest_terminal_summary(terminalreporter):
    if not LATENCY_ROWS:
        return
    goal = 150.0
    terminalreporter.section("slider → figure latency (median over moves; goal < 150 ms)")
    width_nb = max(len("notebook"), *(len(r["notebook"]) for r in LATENCY_ROWS))
    width_w = max(len("widget"), *(len(r["widget"]) for r in LATENCY_ROWS))
    terminalreporter.write_line(f"{'notebook':<{width_nb}}  {'widget':<{width_w}}  {'median ms':>9}  moves")
    for row in LATENCY_ROWS:
        median = "no figure" if row["median_ms"] is None else f"{row['median_ms']:.0f}"
        flag = "" if row["median_ms"] is None or row["median_ms"] < goal else "  over goal"
        terminalreporter.write_line(
            f"{row['notebook']:<{width_nb}}  {row['widget']:<{width_w}}  {median:>9}  {row['moves']:>5}{flag}"
        )
    terminalreporter.write_line(f"(also in {SCREENSHOTS.relative_to(REPO) / 'latency.json'})")
