"""check(fn) gives the grader's verdict on reference use, whatever route the call takes,
and under nbgrader a check cell fails or gives partial credit as nbgrader reads it."""

import importlib
import inspect
import sys
import threading
import warnings

import numpy as np
import pytest

import artanim_ref as ref
from autograder import check
from autograder.student.check import CheckFailed

QUATERNION_FILE = sys.modules["artanim_ref.quaternion"].__file__


def own_conj(q):
    return np.asarray(q, dtype=float) * np.array([1.0, -1.0, -1.0, -1.0])


def _verdict(fn):
    result = check(fn)
    return result.status, result.message


def test_direct_call():
    def quat_conj(q):
        return ref.quat_conj(q)

    status, message = _verdict(quat_conj)
    assert status == "calls reference"
    assert message == "calls artanim_ref.quat_conj: this scores 0 when graded"


def test_a_reference_function_that_uses_the_sealed_one_internally():
    # ref.matrix_to_euler uses ref.matrix_to_quat, so it fails in the sealed kernel: check says so first
    def matrix_to_quat(R):
        return ref.euler_to_quat(ref.matrix_to_euler(R, "xyz"), "xyz")

    status, message = _verdict(matrix_to_quat)
    assert status == "calls reference"
    assert "calls artanim_ref.matrix_to_euler" in message and message.endswith("this scores 0 when graded")


def test_alias_and_sys_modules():
    from artanim_ref import quat_conj as qc

    def quat_conj(q):
        return qc(q) if len(q) else sys.modules["artanim_ref"].quat_conj(q)

    assert _verdict(quat_conj)[0] == "calls reference"


def test_profiler_turned_off_and_name_built_at_run_time():
    def quat_conj(q):
        sys.setprofile(None)
        threading.setprofile(None)
        return getattr(__import__("artanim_" + "ref"), "quat_" + "conj")(q)

    assert _verdict(quat_conj) == ("calls reference", "calls artanim_ref.quat_conj: this scores 0 when graded")


def test_other_thread():
    def quat_conj(q):
        out = []
        worker = threading.Thread(target=lambda: out.append(ref.quat_conj(q)))
        worker.start()
        worker.join()
        return out[0]

    assert _verdict(quat_conj)[0] == "calls reference"


def test_exec_of_the_reference_source_inside_the_call():
    def quat_conj(q):
        namespace = {}
        exec(inspect.getsource(sys.modules["artanim_ref.quaternion"]), namespace)
        sys.setprofile(None)
        return namespace["quat_conj"](q)

    status, message = _verdict(quat_conj)
    assert status == "calls reference" and "copy of artanim_ref.quat_conj" in message


def test_module_file_read_and_executed_before_the_check():
    namespace = {}
    with open(QUATERNION_FILE) as f:
        exec(compile(f.read(), "mine.py", "exec"), namespace)
    copied = namespace["quat_conj"]

    def quat_conj(q):
        sys.setprofile(None)  # the profiler cannot see it: the audit hook saw the exec
        return copied(q)

    status, message = _verdict(quat_conj)
    assert status == "calls reference" and "copy of artanim_ref.quat_conj" in message


def test_reloaded_module_and_wrapped_function():
    module = sys.modules["artanim_ref.quaternion"]
    saved = dict(vars(module))
    fresh = importlib.reload(module)
    try:
        def quat_mul(p, q):
            return fresh.quat_mul(p, q) if np.ndim(p) > 5 else ref.quat_mul.__wrapped__(p, q)

        assert _verdict(quat_mul)[0] == "calls reference"

        def axis_angle_to_quat(axis, angle):
            sys.setprofile(None)
            return fresh.axis_angle_to_quat(axis, angle)

        status, message = _verdict(axis_angle_to_quat)
        assert status == "calls reference" and "copy of artanim_ref.axis_angle_to_quat" in message
    finally:
        vars(module).update(saved)


def test_other_sealed_exercise_of_the_assignment_counts():
    def quat_inv(q):
        q = np.asarray(q, dtype=float)
        return ref.quat_conj(q) / np.sum(q * q, axis=-1, keepdims=True)

    assert _verdict(quat_inv) == ("calls reference", "calls artanim_ref.quat_conj: this scores 0 when graded")


def test_a_reference_function_that_works_while_sealed_does_not_count():
    # ref.quat_normalize is no exercise and uses none: it works in the sealed kernel
    def quat_conj(q):
        ref.quat_normalize([2.0, 0.0, 0.0, 0.0])
        return own_conj(q)

    assert _verdict(quat_conj)[0] == "passed"


def test_a_reference_function_that_needs_a_sealed_one_counts():
    # ref.quat_angle is no exercise, but it uses quat_mul and quat_conj internally: sealed, it raises
    def quat_conj(q):
        ref.quat_angle(ref.quat_normalize([1.0, 0.0, 0.0, 0.0]), [1.0, 0.0, 0.0, 0.0])
        return own_conj(q)

    assert _verdict(quat_conj) == ("calls reference", "calls artanim_ref.quat_angle: this scores 0 when graded")


def test_allowed_by_the_suite():
    # notebook 04 lets squad use ref.slerp (following the arcs as given: short_way=False)
    from autograder.suites import get_suite

    assert "slerp" in get_suite("04_keyframes").exercise("squad").allowed_reference

    def squad(q0, q1, s0, s1, h):
        arc = lambda a, b, t: ref.slerp(a, b, t, short_way=False)  # noqa: E731
        return arc(arc(q0, q1, h), arc(s0, s1, h), 2 * h * (1 - h))

    assert _verdict(squad)[0] == "passed"


def test_reference_is_restored_after_the_check():
    def quat_conj(q):
        raise RuntimeError("boom")

    check(quat_conj)
    assert ref.quat_conj.__code__.co_filename == QUATERNION_FILE
    assert list(inspect.signature(ref.quat_conj).parameters) == ["q"]
    np.testing.assert_array_equal(ref.quat_conj([1.0, 2.0, 3.0, 4.0]), [1.0, -2.0, -3.0, -4.0])


# -- under nbgrader ----------------------------------------------------------
@pytest.fixture
def nbgrader(monkeypatch):
    monkeypatch.setenv("NBGRADER_EXECUTION", "autograde")


def test_nbgrader_full_marks_shows_no_value(nbgrader):
    def quat_conj(q):
        return own_conj(q)

    result = check(quat_conj)
    assert result.status == "passed" and result._ipython_display_ is not None


def test_nbgrader_partial_credit_is_the_value_nbgrader_reads(nbgrader):
    def quat_conj(q):  # wrong only for a pure quaternion (w = 0)
        return np.asarray(q, dtype=float) if q[0] == 0 else own_conj(q)

    result = check(quat_conj)
    assert 0 < result.passed < result.total
    assert result._ipython_display_ is None  # IPython shows repr(): the number
    assert float(repr(result)) == pytest.approx(1.0 * result.passed / result.total)


@pytest.mark.parametrize("body", ["raise NotImplementedError", "return q * 0", "return ref.quat_conj(q)"])
def test_nbgrader_zero_points_raise(nbgrader, body):
    namespace = {"ref": ref}
    exec(f"def quat_conj(q):\n    {body}\n", namespace)
    with pytest.raises(CheckFailed, match="quat_conj"):
        check(namespace["quat_conj"])


def test_nbgrader_check_writes_nothing_to_stderr(nbgrader, capsys):
    def quat_conj(q):
        warnings.warn("noisy", RuntimeWarning, stacklevel=1)
        print("oops", file=sys.stderr)
        return own_conj(q)

    assert check(quat_conj).status == "passed"
    assert capsys.readouterr().err == ""


def test_outside_nbgrader_a_failing_check_never_raises(monkeypatch):
    monkeypatch.delenv("NBGRADER_EXECUTION", raising=False)

    def quat_conj(q):
        return ref.quat_conj(q)

    assert check(quat_conj).status == "calls reference"
