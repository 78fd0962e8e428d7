"""Shared setup: register the fixture assignments for every autograder test."""

import os
from pathlib import Path

HERE = Path(__file__).parent
FIXTURE_SUITES = HERE / "fixture_suites"
FIXTURES = HERE / "fixtures"
REPO = HERE.parents[1]

os.environ["ARTANIM_SUITE_PATH"] = str(FIXTURE_SUITES)
