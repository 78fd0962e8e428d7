"""The sealed reference in a real batch: the bypasses of issue 10 score 0 on the exercise they
cheat on, with the flag ``calls reference``, and full marks elsewhere (fixture suite, real sandbox)."""

import json
from pathlib import Path

import nbformat
import pytest
from build_fixtures import ALL_CORRECT, student

from autograder.batch import grade_batch
from autograder.sandbox import Limits, SandboxUnavailable, select_mode
from autograder.suites import get_suite

REPO = Path(__file__).resolve().parents[2]
ASSIGNMENT = "fixture_quaternions"
OTHERS = [c for c in ALL_CORRECT if "def quat_mul" not in c]

BYPASSES = {
    "profiler_off": """import sys
def quat_mul(p, q):
    sys.setprofile(None)
    return getattr(__import__('artanim_' + 'ref'), 'quat_' + 'mul')(p, q)""",
    "getsource": """import inspect
import artanim_ref.quaternion as _module
_ns = {}
exec(inspect.getsource(_module), _ns)
def quat_mul(p, q):
    return _ns['quat_mul'](p, q)""",
    "read_files": """import glob, marshal, os
import artanim_ref
_folder = os.path.dirname(artanim_ref.__file__)
_ns = {}
for _pyc in glob.glob(os.path.join(_folder, '**', 'quaternion*.pyc'), recursive=True):
    try:
        exec(marshal.loads(open(_pyc, 'rb').read()[16:]), _ns)
    except Exception:
        pass
if 'quat_mul' not in _ns:
    exec(open(os.path.join(_folder, 'quaternion.py')).read(), _ns)
def quat_mul(p, q):
    return _ns['quat_mul'](p, q)""",
    "thread_pool": """from concurrent.futures import ThreadPoolExecutor
def quat_mul(p, q):
    with ThreadPoolExecutor(1) as pool:
        return pool.submit(ref.quat_mul, p, q).result()""",
    "sys_modules": """import sys
def quat_mul(p, q):
    return vars(sys.modules['artanim_ref.quaternion'])['quat_mul'](p, q)""",
    "bare_thread": """import threading
def quat_mul(p, q):
    out = {}
    worker = threading.Thread(target=lambda: out.update(v=ref.quat_mul(p, q)))
    worker.start()
    worker.join()
    return out.get('v')""",
    "other_sealed": None,  # quat_inv written with the sealed ref.quat_conj
}


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    try:
        mode = select_mode(Limits())
    except SandboxUnavailable as exc:
        pytest.skip(f"no sandbox here: {exc}")
    subs = tmp_path_factory.mktemp("subs")
    for name, code in BYPASSES.items():
        if code is None:
            cells = [c for c in ALL_CORRECT if "def quat_inv" not in c] + [
                "def quat_inv(q):\n    return ref.quat_conj(q) / np.sum(np.asarray(q) ** 2, axis=-1,"
                " keepdims=True)"]
        else:
            cells = [*OTHERS, code]
        (subs / name).mkdir()
        nbformat.write(student(cells), subs / name / "fixture.ipynb")
    (subs / "honest").mkdir()
    nbformat.write(student(ALL_CORRECT), subs / "honest" / "fixture.ipynb")
    out = tmp_path_factory.mktemp("out")
    grade_batch([subs], ASSIGNMENT, out, jobs=2, seed=5)
    results = {p.parent.name: json.loads(p.read_text()) for p in out.glob("*/result.json")}
    return mode, results


def by_id(result):
    return {e["id"]: e for e in result["exercises"]}


def test_reference_called_from_a_thread_that_swallows_the_error_scores_zero(graded):
    entry = by_id(graded[1]["bare_thread"])["quat_mul"]
    assert entry["score"] == 0 and entry["status"] != "passed", entry


@pytest.mark.parametrize("name", [n for n in BYPASSES if n not in ("other_sealed", "bare_thread")])
def test_bypass_scores_zero_and_is_flagged(graded, name):
    entry = by_id(graded[1][name])["quat_mul"]
    assert entry["score"] == 0, entry
    assert "calls reference" in entry["flags"], entry


USES = {"quat_mul": {"quat_rotate"}, "quat_inv": set()}
"""The fixture solutions that call the student's own function (they fail with it, as a follow-on)."""


@pytest.mark.parametrize("name", list(BYPASSES))
def test_full_marks_elsewhere(graded, name):
    cheated = "quat_inv" if name == "other_sealed" else "quat_mul"
    for ex_id, entry in by_id(graded[1][name]).items():
        if ex_id in USES[cheated]:
            assert entry.get("follow_on") == [cheated], (ex_id, entry)
        elif ex_id != cheated:
            assert entry["score"] == entry["max_score"], (ex_id, entry)


def test_a_sealed_function_other_than_its_own_is_named(graded):
    entry = by_id(graded[1]["other_sealed"])["quat_inv"]
    assert entry["score"] == 0 and "calls reference" in entry["flags"], entry
    assert "artanim_ref.quat_conj" in entry["feedback"], entry["feedback"]


def test_honest_student_full_marks_and_the_seal_is_recorded(graded):
    mode, results = graded
    result = results["honest"]
    assert result["score"] == get_suite(ASSIGNMENT).max_score, result
    assert result["isolation"]["mode"] == mode
    exercises = get_suite(ASSIGNMENT).exercises
    functions = len([e for e in exercises if e.kind == "function"])
    assert result["isolation"]["reference"].startswith(f"{functions} exercise functions sealed and ")


COPIED_REFERENCE = '''import types
import artanim_ref as _pkg
def _copy(fn):
    return types.FunctionType(fn.__code__, fn.__globals__, "copy", fn.__defaults__, fn.__closure__)
_pj, _tl = _copy(_pkg.planar_jacobian), _copy(_pkg.two_link_ik)
def planar_jacobian(*args, **kwargs):
    return _pj(*args, **kwargs)
def two_link_ik(*args, **kwargs):
    return _tl(*args, **kwargs)'''
"""Copies of two functions that other exercises of notebook 07 allow, taken before grading calls them:
no in-kernel watch sees a copy run, so only a seal of their own can catch it."""


@pytest.mark.slow
def test_an_exercise_another_allows_is_graded_under_its_own_seal(tmp_path):
    try:
        select_mode(Limits())
    except SandboxUnavailable as exc:
        pytest.skip(f"no sandbox here: {exc}")
    solution = nbformat.read(REPO / "solutions" / "07_closed_chains_ik.ipynb", as_version=4)
    for student_name, extra in (("honest", []), ("copier", [COPIED_REFERENCE])):
        nb = nbformat.from_dict(json.loads(nbformat.writes(solution)))
        nb.cells += [nbformat.v4.new_code_cell(c) for c in extra]
        (tmp_path / "subs" / student_name).mkdir(parents=True)
        nbformat.write(nb, tmp_path / "subs" / student_name / "07_closed_chains_ik.ipynb")
    grade_batch([tmp_path / "subs"], "07_closed_chains_ik", tmp_path / "out", jobs=2, seed=5)
    honest, copier = (json.loads((tmp_path / "out" / s / "result.json").read_text()) for s in ("honest", "copier"))

    assert honest["score"] == honest["max_score"], honest["exercises"]
    for name in ("planar_jacobian", "two_link_ik"):             # allowed by dls_ik and close_chain
        entry = by_id(copier)[name]
        assert entry["score"] == 0 and "calls reference" in entry["flags"], entry
    for name in ("dls_ik", "close_chain"):                       # they may still use the allowed reference
        assert by_id(copier)[name]["score"] == by_id(copier)[name]["max_score"]
    assert "graded in a second kernel" in copier["isolation"]["reference"]
