"""Shared setup: register the fixture assignments for the autograder tests only.

``ARTANIM_SUITE_PATH`` names the fixture suites while this folder is collected
(some modules list the registered suites at import) and while its tests run,
but not in between or afterwards: the notebook and browser tests of the same
session start kernels and JupyterLab, which would inherit it and see
assignments that are not the course's.
"""

import os
from pathlib import Path

import pytest

HERE = Path(__file__).parent
FIXTURE_SUITES = HERE / "fixture_suites"
FIXTURES = HERE / "fixtures"
REPO = HERE.parents[1]
SUITE_PATH_ENV = "ARTANIM_SUITE_PATH"
_BEFORE = os.environ.get(SUITE_PATH_ENV)


def _restore() -> None:
    if _BEFORE is None:
        os.environ.pop(SUITE_PATH_ENV, None)
    else:
        os.environ[SUITE_PATH_ENV] = _BEFORE


os.environ[SUITE_PATH_ENV] = str(FIXTURE_SUITES)


def pytest_collection_finish(session):
    _restore()


@pytest.fixture(autouse=True, scope="module")
def fixture_suites_registered():
    os.environ[SUITE_PATH_ENV] = str(FIXTURE_SUITES)
    yield
    _restore()
