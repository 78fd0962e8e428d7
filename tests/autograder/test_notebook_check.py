"""check() and student_or_reference() as a student's notebook uses them."""

import numpy as np

import artanim_ref as ref
from autograder import check, student_or_reference


def test_reference_passes_its_cases_but_is_reported_as_the_reference():
    result = check(ref.quat_mul)
    assert result.passed == result.total > 0
    assert result.status == "calls reference" and not result


def test_independent_solution_passes():
    def quat_conj(q):
        return np.asarray(q, dtype=float) * np.array([1.0, -1.0, -1.0, -1.0])

    result = check(quat_conj)
    assert result.status == "passed" and result.points == result.max_points == 1


def test_wrong_function_shows_first_failure_and_hint(capsys):
    def quat_mul(p, q):  # q ⊗ p, written out
        (w1, x1, y1, z1), (w2, x2, y2, z2) = np.asarray(q, float), np.asarray(p, float)
        return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                         w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])

    result = check(quat_mul)
    out = capsys.readouterr().out
    assert result.status == "failed"
    assert result.failure.misconception.name == "reversed product order"
    assert "expected" in out and "received" in out and "not commutative" in out


def test_not_implemented_says_so_and_does_not_raise(capsys):
    def slerp(q0, q1, t):
        raise NotImplementedError("slerp: write your solution here")

    result = check(slerp)
    assert result.status == "not implemented"
    assert "slerp: not implemented yet" in capsys.readouterr().out


def test_other_exceptions_are_shown_not_raised():
    def quat_conj(q):
        return 1 / 0

    result = check(quat_conj)
    assert result.status == "failed" and "ZeroDivisionError" in result.failure.detail


def test_unknown_exercise_is_reported():
    def not_an_exercise(x):
        return x

    assert check(not_an_exercise).status == "unknown"


def test_grading_kernel_skips_checks(monkeypatch):
    monkeypatch.setenv("ARTANIM_GRADING", "1")
    assert check(ref.quat_mul).status == "skipped"


def test_student_or_reference(capsys):
    def slerp(q0, q1, t):
        raise NotImplementedError

    assert student_or_reference(slerp) is ref.slerp
    assert "Your slerp is not written yet: this demo uses artanim_ref.slerp" in capsys.readouterr().out

    def quat_conj(q):
        q = np.asarray(q, float)
        return np.concatenate([q[..., :1], -q[..., 1:]], axis=-1)

    assert student_or_reference(quat_conj) is quat_conj


def test_import_autograder_is_light():
    import subprocess
    import sys

    code = "import autograder, sys; print(any(m.startswith(('nbclient', 'jupyter_client')) for m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_student_or_reference_needs_every_public_case_not_just_the_first(capsys):
    def slerp(q0, q1, t):  # right except on the short-way cases (q0 · q1 < 0)
        omega = np.arccos(np.clip(np.dot(q0, q1), -1, 1))
        if omega < 1e-9:
            return np.asarray(q0, float)
        return (np.sin((1 - t) * omega) * np.asarray(q0) + np.sin(t * omega) * np.asarray(q1)) / np.sin(omega)

    assert student_or_reference(slerp) is ref.slerp
    assert "does not pass check(slerp) yet" in capsys.readouterr().out
