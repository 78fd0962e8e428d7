"""The student side (``autograder.student``) stands alone: it imports nothing of the grader, and ``check()``
works from the stored cases without any suite, reference oracle or misconception running."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from autograder.store import course_suites, exercise_data, stale_cases, write_cases
from autograder.student.case import PUBLIC_SEED
from autograder.student.stored import BUILT_IN, read_assignment

STUDENT = Path(__file__).resolve().parents[2] / "autograder" / "student"
THIRD_PARTY_ALLOWED = {"numpy", "IPython", "artanim_ref"}


def _imports(path: Path) -> list[tuple[int, str]]:
    found = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            found.append((node.lineno, node.module or ""))
        elif isinstance(node, ast.ImportFrom):
            found.append((node.lineno, "." * node.level + (node.module or "")))
    return found


def _bad_imports(paths) -> list[str]:
    """Imports of the grader side, relative imports, and third-party packages a student's kernel lacks."""
    stdlib = set(sys.stdlib_module_names)
    bad = []
    for path in paths:
        for line, module in _imports(path):
            top = module.split(".")[0]
            student = module == "autograder.student" or module.startswith("autograder.student.")
            if module.startswith("."):
                bad.append(f"{path.name}:{line}: relative import {module}")
            elif top == "autograder" and not student:
                bad.append(f"{path.name}:{line}: imports the grader side ({module})")
            elif top not in stdlib and top != "autograder" and top not in THIRD_PARTY_ALLOWED:
                bad.append(f"{path.name}:{line}: imports {module}")
    return bad


def test_student_modules_import_only_the_student_side_numpy_ipython_and_the_reference():
    bad = _bad_imports(sorted(STUDENT.rglob("*.py")))
    assert not bad, "\n".join(bad)


def test_the_direction_check_catches_a_lazy_grader_import_and_a_foreign_package(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("import scipy\n\ndef f():\n    from autograder.suites import get_suite\n    return get_suite\n")
    assert _bad_imports([bad]) == ["bad.py:1: imports scipy", "bad.py:4: imports the grader side (autograder.suites)"]


CHECK_WITHOUT_GRADER = r"""
import importlib.abc, sys

class NoGrader(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name.startswith("autograder.") and not name.startswith("autograder.student"):
            raise ImportError(f"the grader side ({name}) is not here")
        if name.split(".")[0] in ("scipy", "nbformat", "nbclient", "jupyter_client"):
            raise ImportError(f"{name} is not here")
        return None

sys.meta_path.insert(0, NoGrader())
import numpy as np
from autograder import check

def quat_conj(q):
    q = np.asarray(q, dtype=float)
    return q * np.array([1.0, -1.0, -1.0, -1.0])

def quat_mul(p, q):  # the product in the reversed order, written by hand
    p, q = np.broadcast_arrays(np.asarray(q, float), np.asarray(p, float))
    pw, pv, qw, qv = p[..., :1], p[..., 1:], q[..., :1], q[..., 1:]
    return np.concatenate([pw * qw - np.sum(pv * qv, -1, keepdims=True),
                           pw * qv + qw * pv + np.cross(pv, qv)], -1)

def quat_inv(q):
    import artanim_ref
    return artanim_ref.quat_inv(q)

print(check(quat_conj).status, "|", check(quat_mul).failure.misconception.name, "|", check(quat_inv).status)
print(sorted(m for m in sys.modules if m.startswith("autograder")))
"""


def test_check_runs_with_the_grader_side_unimportable():
    run = subprocess.run([sys.executable, "-c", CHECK_WITHOUT_GRADER], capture_output=True, text=True,
                         timeout=120, env={"PATH": "/usr/bin:/bin", "MPLBACKEND": "Agg"})
    assert run.returncode == 0, run.stderr
    lines = run.stdout.strip().splitlines()
    # the misconception is named from its stored answers (no suite could run), the reference call is seen
    assert lines[-2] == "passed | reversed product order | calls reference"
    modules = eval(lines[-1])  # noqa: S307 - our own subprocess's printout
    assert all(m == "autograder" or m.startswith("autograder.student") for m in modules), modules


def test_stored_cases_match_the_suites_and_a_changed_answer_is_caught(tmp_path):
    suite = next(s for s in course_suites() if s.assignment == "03_quaternions")
    write_cases(tmp_path, [suite])
    assert stale_cases(tmp_path, [suite]) == []
    path = tmp_path / "03_quaternions.json"
    lines = path.read_text().split("\n")
    # last bits of a float are noise across numpy versions: not stale
    data = json.loads(path.read_text())
    case = data["exercises"][0]["cases"][0]
    assert read_assignment(path)[1][0].cases[0].case.name == case["name"]
    # change one expected answer by a visible amount: stale
    first = exercise_data(suite.exercises[0], suite, PUBLIC_SEED)
    moved = first.cases[0].expected.value + 1e-3
    from autograder.student import codec
    data["exercises"][0]["cases"][0]["expected"] = {"value": codec.encode(moved)}
    path.write_text(json.dumps(data))
    stale = stale_cases(tmp_path, [suite])
    assert len(stale) == 1 and "axis_angle_to_quat case '90° about z' expected: values differ" in stale[0]
    nudged = first.cases[0].expected.value * (1 + 1e-13)
    data["exercises"][0]["cases"][0]["expected"] = {"value": codec.encode(nudged)}
    path.write_text(json.dumps(data))
    assert stale_cases(tmp_path, [suite]) == []
    assert lines  # the file is line-oriented: one line per case



def _logistic(x, steps=400):
    """The logistic map at r = 3.9, chaotic, but in basic arithmetic, which every CPU rounds alike."""
    x = np.asarray(x, float)
    for _ in range(steps):
        x = 3.9 * x * (1 - x)
    return x


def _standard_map(x, steps=100):
    """A chaotic map through ``np.sin``, whose last bit depends on the CPU's SIMD kernel."""
    x = np.asarray(x, float)
    for _ in range(steps):
        x = x + 2 * np.sin(3 * x)
    return x


def test_a_wrong_answer_that_is_float_noise_is_marked_and_no_sign_of_a_changed_suite(tmp_path):
    """A diverging wrong variant (ccd_ik with degrees) gives other values on another CPU: stored as noise, not
    compared; a wrong answer that a nudge of one ulp leaves alone is stored, and still counts when it changes."""
    from autograder.store import wrong_answer_of
    from autograder.student.case import Case
    from autograder.student.compare import allclose

    case = Case("x", (np.array([0.2, 0.3]),))
    assert wrong_answer_of(_standard_map, case, allclose()).noise
    assert not wrong_answer_of(_logistic, case, allclose()).noise
    assert not wrong_answer_of(np.sin, case, allclose()).noise
    assert wrong_answer_of(lambda x: 1 / 0, case, allclose()).error.startswith("ZeroDivisionError")

    suite = next(s for s in course_suites() if s.assignment == "07_closed_chains_ik")
    stored = {e.name: e for e in read_assignment(BUILT_IN / "07_closed_chains_ik.json")[1]}["ccd_ik"]
    degrees = next(i for i, m in enumerate(stored.misconceptions) if m.name == "degrees for radians")
    multi = [c for c in stored.cases if "iterations=1" not in c.case.name]
    assert multi and all(c.wrong_answer(degrees).noise for c in multi)
    one_sweep = [c for c in stored.cases if "iterations=1" in c.case.name]
    assert one_sweep and not any(c.wrong_answer(degrees).noise for c in one_sweep)  # these name the mistake
    assert suite.exercise("ccd_ik").misconceptions[degrees].name == "degrees for radians"
    # an unclipped arcsin at an exact lock breaks down on every CPU: kept, it names the mistake
    euler = {e.name: e for e in read_assignment(BUILT_IN / "02_euler_angles.json")[1]}["matrix_to_euler"]
    unclipped = next(i for i, m in enumerate(euler.misconceptions) if m.name == "arcsin not clipped")
    lock = [c for c in euler.cases if "rounds to ±(1 + 2e-16)" in c.case.name]
    assert lock and all(np.isnan(c.wrong_answer(unclipped).value).any() for c in lock)

    suite = next(s for s in course_suites() if s.assignment == "03_quaternions")
    write_cases(tmp_path, [suite])
    path = tmp_path / "03_quaternions.json"
    data = json.loads(path.read_text())
    quat_mul = next(e for e in data["exercises"] if e["name"] == "quat_mul")
    wrong = quat_mul["cases"][1]["wrong"][0]
    from autograder.student import codec
    wrong["value"] = codec.encode(codec.decode(wrong["value"]) + 1e-3)
    path.write_text(json.dumps(data))
    stale = stale_cases(tmp_path, [suite])
    assert len(stale) == 1 and "wrong answer 0: values differ" in stale[0], stale

def test_every_course_exercise_is_stored_with_a_rebuildable_comparator():
    for suite in course_suites():
        _, stored = read_assignment(BUILT_IN / f"{suite.assignment}.json")
        assert [e.name for e in stored] == [e.name for e in suite.exercises]
        for ex, data in zip(suite.exercises, stored, strict=True):
            assert data.compare.spec == ex.compare.spec, ex.name
            assert len(data.cases) == len(ex.make_cases(PUBLIC_SEED))
            for case in data.cases:
                assert len(case.wrong) == len(ex.misconceptions)


@pytest.mark.parametrize("suite", course_suites(), ids=lambda s: s.assignment)
def test_stored_answers_are_the_oracles_answers(suite):
    # independent of the file format: decode every stored expected answer and compare it with a fresh call
    from autograder.student.judge import call_with

    _, stored = read_assignment(BUILT_IN / f"{suite.assignment}.json")
    for ex, data in zip(suite.exercises, stored, strict=True):
        for stored_case in data.cases:
            if ex.kind == "prediction":
                assert stored_case.expected.value == ex.oracle()
                continue
            fresh = call_with(ex.oracle, stored_case.case)
            ok = ex.compare(fresh, stored_case.expected.value, stored_case.case).ok
            assert ok, (ex.name, stored_case.case.name)
