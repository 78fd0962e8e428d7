"""The course's own notebooks: each solution scores full marks and each released
notebook scores 0 with no errors, graded by the real grader (slow: ~10 s each)."""

import json
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from autograder.release import release_notebook
from autograder.suites import all_suites

REPO = Path(__file__).resolve().parents[2]
GRADED = sorted(p for p in (REPO / "solutions").glob("*.ipynb") if p.stem in all_suites())

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = tmp_path_factory.mktemp("course")
    out = {}
    for path in GRADED:
        subs = root / path.stem
        nb = nbformat.read(path, as_version=4)
        for student, version in (("solution", nb), ("released", release_notebook(nb))):
            (subs / student).mkdir(parents=True)
            nbformat.write(version, subs / student / path.name)
        subprocess.run([sys.executable, "-m", "autograder", "grade", str(subs), "--assignment",
                        path.stem, "--out", str(root / f"out-{path.stem}"), "--jobs", "2",
                        "--quiet"], check=True, timeout=600)
        out[path.stem] = {s: json.loads((root / f"out-{path.stem}" / s / "result.json").read_text())
                          for s in ("solution", "released")}
    return out


def problems(result) -> list[str]:
    """What the submission's feedback reports as problems: errors, and cell problems not due to the seal."""
    return result["errors"] + [c["message"] for c in result["cells"] if c["status"] != "sealed"]


@pytest.mark.parametrize("stem", [p.stem for p in GRADED])
def test_solution_scores_full_marks(graded, stem):
    result = graded[stem]["solution"]
    REPO / "solutions" / f"{stem}.ipynb"
    failing = [(e["id"], e["status"], e["feedback"]) for e in result["exercises"] if e["status"] != "passed"]
    assert result["score"] == result["max_score"] and not failing, failing
    assert problems(result) == []


@pytest.mark.parametrize("stem", [p.stem for p in GRADED])
def test_released_notebook_scores_zero_without_errors(graded, stem):
    result = graded[stem]["released"]
    REPO / "solutions" / f"{stem}.ipynb"
    assert result["score"] == 0
    unexpected = problems(result)
    assert unexpected == [], "cells of the released notebook raise: " + "; ".join(unexpected)
