"""The sealed reference: a copy of artanim_ref in which an assignment's exercises are placeholders,
imported in a separate Python with PYTHONPATH pointing at it (as a grading kernel would)."""

import ast
import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

import artanim_ref
from autograder import seal
from autograder.seal import (
    allowed_exercises,
    forbidden_names,
    seal_plan,
    sealed_call,
    sealed_cells,
    sealed_names,
    sealed_overlays,
    write_sealed_reference,
)
from autograder.student.reference_use import code_fingerprint, reference_function
from autograder.suites import Suite, all_suites, get_suite

ASSIGNMENTS = sorted(all_suites())
COURSE = [a for a in ASSIGNMENTS if a[:2].isdigit()]


def in_sealed_kernel(folder: Path, code: str) -> dict:
    """Run ``code`` (which sets ``out``) in a fresh Python that sees only the sealed copy."""
    script = "import json\nout = {}\n" + code + "\nprint(json.dumps(out))\n"
    env = {"PYTHONPATH": str(folder), "PYTHONDONTWRITEBYTECODE": "1"}
    done = subprocess.run([sys.executable, "-c", script], cwd=folder, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module", params=COURSE)
def sealed(request, tmp_path_factory):
    folder = tmp_path_factory.mktemp(f"sealed_{request.param}")
    write_sealed_reference(request.param, folder)
    return request.param, folder


def test_every_sealed_name_raises_by_every_route(sealed):
    assignment, folder = sealed
    # prediction exercises (e.g. predict_leg_constraints) have no reference function to seal
    names = [n for n in sealed_names(get_suite(assignment)) if hasattr(artanim_ref, n)]
    assert names
    out = in_sealed_kernel(folder, f"""
import importlib, inspect, sys
import artanim_ref
names = {names!r}
for name in names:
    fn = getattr(artanim_ref, name)
    routes = [fn, sys.modules["artanim_ref"].__dict__[name], getattr(importlib.import_module(fn.__module__), name),
              vars(sys.modules[fn.__module__])[name], getattr(fn, "__wrapped__", fn)]
    for route in routes:
        try:
            route()
        except Exception as exc:
            out.setdefault(name, []).append(type(exc).__name__ + ": " + str(exc))
    out[name + " source"] = inspect.getsource(fn)
""")
    for name in names:
        message = f"SealedReferenceError: artanim_ref.{name} is sealed while {assignment} is graded"
        assert out[name] == [message] * 5, out[name]
        # what inspect finds is the placeholder, which holds nothing of the function
        assert "SealedReferenceError(_REASONS[name])" in out[name + " source"]


def _codes(code):
    yield code
    for const in code.co_consts:
        if hasattr(const, "co_code"):
            yield from _codes(const)


def test_no_file_of_the_copy_holds_a_sealed_implementation(sealed):
    # the sealed functions' code (as compiled, whatever its name) appears in no file of the copy
    assignment, folder = sealed
    plan = seal_plan(get_suite(assignment))
    assert not list((folder / "artanim_ref").rglob("*.pyc"))
    in_copy = {code_fingerprint(c) for p in (folder / "artanim_ref").rglob("*.py")
               for c in _codes(compile(p.read_text(), str(p), "exec"))}
    real = {code_fingerprint(c) for p in Path(artanim_ref.__file__).parent.rglob("*.py")
            for c in _codes(compile(p.read_text(), str(p), "exec"))}
    for name in plan["stubs"]:
        fingerprint = code_fingerprint(compile_like_the_package(name))
        assert fingerprint in real  # the comparison can see it
        assert fingerprint not in in_copy, f"the code of {name} is still in the sealed copy"
    defined = {n.name for p in (folder / "artanim_ref").rglob("*.py") for n in ast.parse(p.read_text()).body
               if hasattr(n, "name")}
    assert not set(plan["removed"]) & defined


def compile_like_the_package(name):
    """The code object of artanim_ref.<name> as compiling its file gives it."""
    fn = reference_function(name)
    path = fn.__code__.co_filename
    module = compile(Path(path).read_text(), path, "exec")
    line = fn.__code__.co_firstlineno
    return next(c for c in _codes(module) if c.co_name == fn.__name__ and c.co_firstlineno == line)


def test_what_is_not_sealed_still_works(sealed):
    assignment, folder = sealed
    suite = get_suite(assignment)
    allowed = sorted({n for e in suite.exercises for n in e.allowed_reference})
    other = "euler_to_matrix" if assignment != "02_euler_angles" else "quat_mul"
    out = in_sealed_kernel(folder, f"""
import numpy as np, artanim_ref as ref
out["other"] = ref.{other}(*{_args(other)!r}).tolist()
out["allowed"] = sorted(n for n in {allowed!r} if callable(getattr(ref, n)))
import artanim_ref.viz
""")
    real = getattr(artanim_ref, other)(*_args(other))
    assert out["other"] == real.tolist()
    assert out["allowed"] == allowed


def _args(name):
    return {"euler_to_matrix": ([0.1, 0.2, 0.3], "xyz"), "quat_mul": ([1.0, 2, 3, 4], [0.5, -1, 2, 0])}[name]


def test_allowed_functions_give_the_real_results(tmp_path):
    write_sealed_reference("04_keyframes", tmp_path)
    out = in_sealed_kernel(tmp_path, """
import artanim_ref as ref
out["slerp"] = ref.slerp([1.0, 0, 0, 0], [0.0, 0, 0, 1], 0.3).tolist()
out["hermite"] = ref.hermite(0.0, 1.0, 2.0, 0.0, 0.25).tolist()
""")
    assert out["slerp"] == artanim_ref.slerp([1.0, 0, 0, 0], [0.0, 0, 0, 1], 0.3).tolist()
    assert out["hermite"] == artanim_ref.hermite(0.0, 1.0, 2.0, 0.0, 0.25).tolist()


def test_private_helper_used_only_by_sealed_functions_is_removed():
    # _limit_swing is used by clamp_cone only, _twist_bounds by clamp_twist only (sealed in 05)
    assert {"_limit_swing", "_twist_bounds"} <= set(seal_plan(get_suite("05_joint_constraints"))["removed"])
    # quaternion.py's _dot serves unsealed functions too: it stays
    assert "_dot" not in seal_plan(get_suite("03_quaternions"))["removed"]


def test_an_allowed_function_that_needs_a_sealed_one_is_refused():
    suite = get_suite("03_quaternions")
    # quat_angle uses quat_mul and quat_conj internally, both sealed in 03
    exercises = tuple(replace(e, allowed_reference=("quat_angle",)) if e.name == "slerp" else e
                      for e in suite.exercises)
    with pytest.raises(ValueError, match="quat_angle is allowed but uses the sealed"):
        seal_plan(Suite(suite.assignment, exercises, suite.source))


def test_allowed_by_one_exercise_is_not_sealed_but_still_forbidden_to_itself():
    suite = get_suite("04_keyframes")
    assert "hermite" not in sealed_names(suite)  # interpolate_keys may use ref.hermite
    assert "hermite" in forbidden_names(suite.exercise("hermite"), suite)
    assert "hermite" not in forbidden_names(suite.exercise("interpolate_keys"), suite)


def test_the_strict_seal_seals_the_allowed_exercises_too(tmp_path):
    # each course suite whose exercises allow one another: the strict copy seals every exercise
    for assignment in ("04_keyframes", "05_joint_constraints", "06_procedural", "07_closed_chains_ik",
                       "08_motion_capture_ik"):
        suite = get_suite(assignment)
        allowed = allowed_exercises(suite)
        assert allowed and not set(allowed) & set(sealed_names(suite)), assignment
        assert set(allowed) <= set(seal_plan(suite, strict=True)["stubs"]), assignment
    write_sealed_reference("07_closed_chains_ik", tmp_path, strict=True)
    out = in_sealed_kernel(tmp_path, """
import artanim_ref as ref
for name in ("planar_jacobian", "two_link_ik", "dls_ik"):
    try:
        getattr(ref, name)()
    except Exception as exc:
        out[name] = type(exc).__name__
out["slerp still works"] = bool(ref.slerp([1.0, 0, 0, 0], [0.0, 0, 0, 1], 0.5)[0] > 0.7)
""")
    assert out == {"planar_jacobian": "SealedReferenceError", "two_link_ik": "SealedReferenceError",
                   "dls_ik": "SealedReferenceError", "slerp still works": True}


def test_the_strict_copy_is_cached_apart_from_the_ordinary_one(tmp_path):
    [(ordinary, _)] = sealed_overlays("07_closed_chains_ik", cache=tmp_path)
    [(strict, _)] = sealed_overlays("07_closed_chains_ik", cache=tmp_path, strict=True)
    assert ordinary != strict
    assert "planar_jacobian is sealed" not in (ordinary / "_sealed.py").read_text()
    assert "planar_jacobian is sealed" in (strict / "_sealed.py").read_text()
    assert "def planar_jacobian" in (ordinary / "inverse_kinematics.py").read_text()
    assert "def planar_jacobian" not in (strict / "inverse_kinematics.py").read_text()


def test_sealed_overlays_is_cached_and_readable(tmp_path):
    first = sealed_overlays("03_quaternions", cache=tmp_path)
    second = sealed_overlays("03_quaternions", cache=tmp_path)
    assert first == second
    [(host, in_kernel)] = first
    assert in_kernel == Path(artanim_ref.__file__).parent
    assert (host / "_sealed.py").is_file() and (host / "__init__.py").stat().st_mode & 0o777 == 0o644
    assert len(list(tmp_path.iterdir())) == 1


def test_a_changed_sealer_writes_a_new_sealed_copy(tmp_path, monkeypatch):
    [(first, _)] = sealed_overlays("03_quaternions", cache=tmp_path / "cache")
    changed = tmp_path / "seal.py"
    changed.write_bytes(Path(seal.__file__).read_bytes() + b"\n# a fix to the sealer\n")
    monkeypatch.setattr(seal, "__file__", str(changed))
    [(second, _)] = sealed_overlays("03_quaternions", cache=tmp_path / "cache")
    assert second != first and (second / "_sealed.py").is_file()


def test_the_sealed_copy_lists_its_sealed_functions(sealed):
    assignment, folder = sealed
    out = in_sealed_kernel(folder, "from artanim_ref._sealed import SEALED\nout['sealed'] = sorted(SEALED)")
    assert out["sealed"] == sorted(seal_plan(get_suite(assignment))["stubs"])


def test_cells_that_fail_only_because_of_the_seal():
    sealed_message = "raised SealedReferenceError: artanim_ref.slerp is sealed while 03_quaternions is graded"
    problems = {3: ("error", f"cell 3 {sealed_message}"),
                4: ("error", "cell 4 raised NameError: name 'path' is not defined"),    # path only cell 3 binds
                5: ("error", "cell 5 raised NameError: name 'oops' is not defined"),    # the student's own typo
                6: ("error", "cell 6 raised SealedReferenceError: artanim_ref.slerp is sealed while "
                             "04_keyframes is graded"),                                  # another assignment
                7: ("timeout", f"cell 7 {sealed_message}"),
                8: ("error", "cell 8 raised ZeroDivisionError: division by zero")}
    sources = {3: "path = ref.slerp(q0, q1, ts)", 4: "plot(path)", 5: "oops", 6: "x = 1", 7: "", 8: "1 / 0"}
    assert sealed_cells(problems, sources, "03_quaternions") == {3: "slerp", 4: ""}


def test_sealed_call_finds_the_error_in_call_records():
    records = [{"status": "ok", "value": 1},
               {"status": "error", "error": "SealedReferenceError: artanim_ref.quat_mul is sealed while "
                                            "03_quaternions is graded"}]
    assert sealed_call(records).startswith("SealedReferenceError: artanim_ref.quat_mul")
    assert sealed_call(records[:1]) is None


def test_demos_run_on_the_students_function_while_sealed(tmp_path):
    write_sealed_reference("03_quaternions", tmp_path)
    out = in_sealed_kernel(tmp_path, """
import numpy as np
from autograder import student_or_reference

def quat_conj(q):
    return np.asarray(q, dtype=float) * [1.0, -1.0, -1.0, -1.0]

def quat_mul(p, q):
    raise NotImplementedError("Exercise: write quat_mul")

out["conj is the student's"] = student_or_reference(quat_conj) is quat_conj
mul = student_or_reference(quat_mul)
out["unwritten mul is the student's"] = mul is quat_mul
try:
    mul([1.0, 0, 0, 0], [1.0, 0, 0, 0])
except Exception as exc:
    out["mul raises"] = type(exc).__name__
""")
    assert out == {"conj is the student's": True, "unwritten mul is the student's": False,
                   "mul raises": "SealedReferenceError"}


def test_a_public_function_that_uses_a_sealed_one_fails_in_the_sealed_kernel(tmp_path):
    """What check() calls "needs a sealed one" (forbidden_names) really fails when graded."""
    write_sealed_reference("03_quaternions", tmp_path)
    suite = get_suite("03_quaternions")
    users = [n for n in forbidden_names(suite.exercise("slerp"), suite) if n not in sealed_names(suite)]
    assert {"quat_angle", "matrix_to_euler"} <= set(users)
    out = in_sealed_kernel(tmp_path, """
import numpy as np
import artanim_ref as ref
try:
    ref.quat_angle(ref.IDENTITY, ref.IDENTITY)
except Exception as exc:
    out["quat_angle"] = type(exc).__name__
try:
    ref.matrix_to_euler(np.eye(3), "xyz")
except Exception as exc:
    out["matrix_to_euler"] = type(exc).__name__
out["quat_normalize"] = ref.quat_normalize([2.0, 0, 0, 0]).tolist()
""")
    assert out == {"quat_angle": "SealedReferenceError", "matrix_to_euler": "SealedReferenceError",
                   "quat_normalize": [1.0, 0.0, 0.0, 0.0]}


def test_a_name_a_sealed_needs_cell_defines_is_followed_through_its_magic_line():
    # the demo cell starts with %%needs; what it binds (an assignment, an import) is lost with it
    problems = {4: ("error", "cell 4 raised SealedReferenceError: artanim_ref.quat_rotate is sealed while "
                             "03_quaternions is graded"),
                5: ("error", "cell 5 raised NameError: name 'pv' is not defined"),
                6: ("error", "cell 6 raised NameError: name 'suite' is not defined")}
    sources = {4: "%%needs quat_rotate\npv = ref.quat_rotate(q, v)\nfrom autograder.suites import x as suite",
               5: "print(pv)", 6: "suite.X"}
    assert sealed_cells(problems, sources, "03_quaternions") == {4: "quat_rotate", 5: "", 6: ""}
    unavailable = {4: ("error", "cell 4 raised SealedReferenceError: artanim_ref.quat_log is not available while "
                                "03_quaternions is graded (its axis and angle give quat_rotate)")}
    assert sealed_cells(unavailable, {4: "x = ref.quat_log(q)"}, "03_quaternions") == {4: "quat_log"}
