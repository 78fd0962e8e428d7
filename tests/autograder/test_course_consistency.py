"""The course notebooks, their suites and the reference package agree with each other."""

import ast
from pathlib import Path

import nbformat
import pytest

import artanim_ref
from autograder.suites import all_suites

REPO = Path(__file__).resolve().parents[2]
SOLUTIONS = sorted((REPO / "solutions").glob("*.ipynb"))
COURSE_NAMES = {"01_hierarchies", "02_euler_angles", "03_quaternions", "04_keyframes",
                "05_joint_constraints", "06_procedural", "07_closed_chains_ik",
                "08_motion_capture_ik"}


def _cells_by_grade_id(nb) -> dict:
    return {c.metadata.get("nbgrader", {}).get("grade_id"): c for c in nb.cells
            if c.metadata.get("nbgrader", {}).get("grade_id")}


@pytest.mark.parametrize("path", SOLUTIONS, ids=[p.stem for p in SOLUTIONS])
def test_notebook_is_a_course_notebook_with_a_suite(path):
    assert path.stem in COURSE_NAMES, f"{path.name} is not one of the course's notebook names"
    assert path.stem in all_suites(), f"no suite in autograder/suites has ASSIGNMENT = {path.stem!r}"
    assert (REPO / "notebooks" / path.name).exists(), f"notebooks/{path.name} is missing: run make release"


@pytest.mark.parametrize("path", SOLUTIONS, ids=[p.stem for p in SOLUTIONS])
def test_every_exercise_has_its_cells_metadata_points_and_oracle(path):
    nb = nbformat.read(path, as_version=4)
    cells = _cells_by_grade_id(nb)
    for exercise in all_suites()[path.stem].exercises:
        name = exercise.name
        if exercise.kind == "function":
            assert getattr(artanim_ref, name, None) is not None, f"artanim_ref has no {name} (its oracle)"
        else:
            assert name.startswith("predict_"), f"prediction {name!r} should be called predict_<topic>"
        solution = cells.get(name)
        assert solution is not None, f"no cell with grade_id {name!r}"
        meta = solution.metadata["nbgrader"]
        assert meta["solution"] is True and meta["grade"] is False
        defined = [n.name for n in ast.walk(ast.parse(solution.source)) if isinstance(n, ast.FunctionDef)]
        assert name in defined, f"the {name!r} cell does not define {name}()"
        assert "### BEGIN SOLUTION" in solution.source and "### END SOLUTION" in solution.source
        check = cells.get(f"check_{name}")
        assert check is not None, f"no check cell with grade_id 'check_{name}'"
        assert check.source.strip() == f"check({name})"
        meta = check.metadata["nbgrader"]
        assert meta["grade"] is True and meta["locked"] is True
        assert meta["points"] == exercise.points, (
            f"{name}: notebook says {meta['points']} points, suite {exercise.points}")
