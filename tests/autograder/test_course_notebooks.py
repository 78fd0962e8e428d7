"""The course's own notebooks: each solution scores full marks and each released
notebook scores 0 with no errors, graded by the real grader (slow: ~10 s each)."""

import ast
import json
import re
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


def _stored_names(source: str) -> set[str]:
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return set()
    names = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)}
    return names | {n.name for n in ast.walk(tree)
                    if isinstance(n, (ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef))}


def unexpected_errors(result, path: Path, released: bool) -> list[str]:
    """The cell errors not caused by the seal.

    A demo cell that calls a reference function sealed while this assignment is graded raises
    SealedReferenceError; a later cell that then misses a name only such a cell defines raises
    NameError. Both may happen when graded (the grade does not change); anything else may not.
    """
    nb = nbformat.read(path, as_version=4)
    if released:
        nb = release_notebook(nb)
    sources = [c.source if c.cell_type == "code" else "" for c in nb.cells]
    sealed = f" is sealed while {result['assignment']} is graded"
    lost: set[str] = set()
    unexpected = []
    for cell in sorted(result["cells"], key=lambda c: c["cell"]):
        message = cell["message"]
        missing = re.search(r"raised NameError: name '(\w+)' is not defined", message)
        if ("raised SealedReferenceError: artanim_ref." in message and message.endswith(sealed)) or (
                missing and missing.group(1) in lost):
            lost |= _stored_names(sources[cell["cell"]])
        else:
            unexpected.append(message)
    return unexpected + [e for e in result["errors"] if not e.startswith("cell ")]


@pytest.mark.parametrize("stem", [p.stem for p in GRADED])
def test_solution_scores_full_marks(graded, stem):
    result = graded[stem]["solution"]
    path = REPO / "solutions" / f"{stem}.ipynb"
    failing = [(e["id"], e["status"], e["feedback"]) for e in result["exercises"] if e["status"] != "passed"]
    assert result["score"] == result["max_score"] and not failing, failing
    assert unexpected_errors(result, path, released=False) == []


@pytest.mark.parametrize("stem", [p.stem for p in GRADED])
def test_released_notebook_scores_zero_without_errors(graded, stem):
    result = graded[stem]["released"]
    path = REPO / "solutions" / f"{stem}.ipynb"
    assert result["score"] == 0
    unexpected = unexpected_errors(result, path, released=True)
    assert unexpected == [], "cells of the released notebook raise: " + "; ".join(unexpected)
