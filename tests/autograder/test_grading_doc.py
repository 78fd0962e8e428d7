"""docs/grading.md and the grader's real output agree.

The field lists are read from the page's tables (each follows a
``<!-- schema: NAME -->`` marker) and compared with what grading a fixture
submission writes: every field written is documented, and every documented
field is written. The submission is built so that every exercise status, and
every optional field, occurs.
"""

import ast
import csv
import json
import re
import subprocess
import sys
import types
from pathlib import Path

import nbformat
import pytest

from autograder.store import judge_one
from autograder.suites import _from_module, get_suite

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
PAGE = REPO / "docs" / "grading.md"
ASSIGNMENT = "fixture_quaternions"



def _function_of(path: Path, name: str) -> str:
    source = path.read_text()
    node = next(n for n in ast.parse(source).body if isinstance(n, ast.FunctionDef) and n.name == name)
    return ast.get_source_segment(source, node)


STUDENT_CELLS = [
    "import numpy as np",
    # quat_mul with its factors swapped: the misconception "reversed product order"
    "def quat_mul(p, q):\n"
    "    q, p = np.asarray(p, float), np.asarray(q, float)\n"
    "    w = p[..., :1] * q[..., :1] - np.sum(p[..., 1:] * q[..., 1:], axis=-1, keepdims=True)\n"
    "    v = p[..., :1] * q[..., 1:] + q[..., :1] * p[..., 1:] + np.cross(p[..., 1:], q[..., 1:])\n"
    "    return np.concatenate([w, v], axis=-1)",
    "def quat_conj(q):\n    raise ValueError('not sure about the signs')",   # error
    "def quat_inv(q):\n    while True:\n        pass",                           # timeout, then not_run
    "import artanim_ref\n\ndef quat_rotate(q, v):\n    return artanim_ref.quat_rotate(q, v)",   # calls reference
    "1 / 0",                                                                    # a cell that raises
    "demo = artanim_ref.quat_mul([1.0, 0, 0, 0], [0, 1.0, 0, 0])",              # a demo of a sealed function
    "def axis_angle_to_quat(axis, angle):\n    return quat_conj(np.array([1.0, 0, 0, 0]))",  # follow_on
    _function_of(HERE / "fixtures" / "similarity" / "lena.py", "slerp"),    # the reference retyped: passed,
]   # quat_to_matrix is not written: missing                                 # and "copied from reference"


def documented(name: str) -> list[str]:
    """The first-column names of the table that follows ``<!-- schema: name -->``."""
    text = PAGE.read_text()
    marker = f"<!-- schema: {name} -->"
    assert marker in text, f"docs/grading.md lost its {name!r} table"
    rows = []
    for line in text.split(marker, 1)[1].lstrip("\n").splitlines():
        if not line.startswith("|"):
            break
        first = line.split("|")[1].strip()
        match = re.fullmatch(r"`([^`]+)`", first)
        if match:
            rows.append(match.group(1))
    assert rows, f"the {name!r} table of docs/grading.md has no rows"
    return rows


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = tmp_path_factory.mktemp("doc")
    student = root / "submissions" / "dana"
    student.mkdir(parents=True)
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in STUDENT_CELLS])
    nbformat.write(nb, student / "dana.ipynb")
    out = root / "out"
    run = subprocess.run([sys.executable, "-m", "autograder", "grade", str(root / "submissions"),
                          "--assignment", ASSIGNMENT, "--out", str(out), "--seed", "7", "--timeout", "4"],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    return {"result": json.loads((out / "dana" / "result.json").read_text()),
            "gradescope": json.loads((out / "dana" / "results.json").read_text()),
            "gradebook": list(csv.reader((out / "gradebook.csv").open()))}


def _same(what: str, written, listed) -> None:
    written, listed = set(written), set(listed)
    assert not written - listed, f"{what}: the grader writes {sorted(written - listed)}, not in docs/grading.md"
    assert not listed - written, f"{what}: docs/grading.md lists {sorted(listed - written)}, not written"


def test_top_level_fields(graded):
    _same("result.json", graded["result"], documented("result"))


def test_exercise_fields(graded):
    written = set().union(*(e.keys() for e in graded["result"]["exercises"]))
    _same("exercises[]", written, documented("exercises[]"))


def test_case_fields(graded):
    cases = [c for e in graded["result"]["exercises"] for c in e["cases"]]
    _same("exercises[].cases[]", set().union(*(c.keys() for c in cases)), documented("exercises[].cases[]"))


def test_cell_fields(graded):
    cells = graded["result"]["cells"]
    assert cells, "the fixture's failing cell was not reported"
    _same("cells[]", set().union(*(c.keys() for c in cells)), documented("cells[]"))


def test_isolation_fields(graded):
    isolation = graded["result"]["isolation"]
    _same("isolation", isolation, documented("isolation"))
    _same("isolation.limits", isolation["limits"], documented("isolation.limits"))


def test_every_status_documented_and_seen(graded):
    _same("exercise statuses", {e["status"] for e in graded["result"]["exercises"]}, documented("status"))


def test_case_outcomes_and_cell_statuses_are_documented(graded):
    outcomes = {c["outcome"] for e in graded["result"]["exercises"] for c in e["cases"]}
    assert {"failed", "error", "timeout", "not_run"} <= outcomes
    assert outcomes <= set(documented("outcome")), outcomes - set(documented("outcome"))
    cell_statuses = {c["status"] for c in graded["result"]["cells"]}
    assert {"error", "sealed"} <= cell_statuses <= set(documented("cell status")), cell_statuses


def test_flags_are_documented(graded):
    fixed = set(documented("flag"))
    misconceptions = {m.name for e in get_suite(ASSIGNMENT).exercises for m in e.misconceptions}
    flags = {f for e in graded["result"]["exercises"] for f in e["flags"]}
    assert "calls reference" in flags and "reversed product order" in flags
    assert flags <= fixed | misconceptions, f"undocumented flags {sorted(flags - fixed - misconceptions)}"


def test_gradebook_columns(graded):
    header = graded["gradebook"][0]
    ids = [e.name for e in get_suite(ASSIGNMENT).exercises]
    assert header == [*documented("gradebook"), *ids]
    assert graded["gradebook"][1][:2] == ["dana", str(graded["result"]["score"])]


def test_gradescope_fields(graded):
    results = graded["gradescope"]
    _same("Gradescope results.json", results, documented("gradescope"))
    _same("Gradescope tests[]", set().union(*(t.keys() for t in results["tests"])),
          documented("gradescope tests[]"))
    assert results["extra_data"] == {"assignment": ASSIGNMENT, "isolation": graded["result"]["isolation"]}
    assert results["output_format"] == "md"
    assert results["execution_time"] == round(graded["result"]["duration_seconds"])
    assert [t["status"] for t in results["tests"]].count("passed") == 1   # only slerp passed


def test_the_suite_example_is_a_working_suite():
    code = PAGE.read_text().split("## How a suite is written", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    module = types.ModuleType("example_suite")
    exec(compile(code, "docs/grading.md", "exec"), module.__dict__)
    suite = _from_module(module, "docs/grading.md")
    (exercise,) = suite.exercises
    assert suite.assignment == "09_my_topic" and exercise.name == "rot_y" and suite.max_score == 2
    cases = exercise.make_cases(7)
    assert [c.name for c in cases[:2]] == ["zero", "quarter turn"]
    import numpy as np

    for case in cases:
        assert judge_one(exercise, case, exercise.oracle(*case.args)).passed
    transposed = judge_one(exercise, cases[1], np.swapaxes(exercise.oracle(*cases[1].args), -1, -2))
    assert not transposed.passed and transposed.misconception.name == "transposed matrix"
