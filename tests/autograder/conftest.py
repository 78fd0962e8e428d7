"""Shared setup: register the fixture assignments for the autograder tests only.

``ARTANIM_SUITE_PATH`` names the fixture suites, and ``ARTANIM_CASES_PATH``
their stored cases (written once per session), while this folder is collected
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


@pytest.fixture(scope="session")
def fixture_cases(tmp_path_factory) -> Path:
    """The stored cases of the fixture suites, for ``check()`` on fixture exercises."""
    from autograder.store import write_cases
    from autograder.suites import all_suites

    folder = tmp_path_factory.mktemp("fixture-cases")
    write_cases(folder, [s for s in all_suites().values() if s.source.startswith(str(FIXTURE_SUITES))])
    return folder


@pytest.fixture(autouse=True, scope="module")
def fixture_suites_registered(fixture_cases):
    from autograder.student.stored import CASES_PATH_ENV

    before = os.environ.get(CASES_PATH_ENV)
    os.environ[SUITE_PATH_ENV] = str(FIXTURE_SUITES)
    os.environ[CASES_PATH_ENV] = str(fixture_cases)
    yield
    _restore()
    if before is None:
        os.environ.pop(CASES_PATH_ENV, None)
    else:
        os.environ[CASES_PATH_ENV] = before
