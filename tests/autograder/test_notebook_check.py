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
    def quat_mul(p, q):  # q ⊗ p, written out (batched, as the exercise asks)
        (w1, x1, y1, z1) = np.moveaxis(np.asarray(q, float), -1, 0)
        (w2, x2, y2, z2) = np.moveaxis(np.asarray(p, float), -1, 0)
        return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                         w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], axis=-1)

    result = check(quat_mul)
    out = capsys.readouterr().out
    assert result.status == "failed"
    assert result.failure.misconception.name == "reversed product order"
    assert "expected" in out and "received" in out and "not commutative" in out


def test_a_second_mistake_the_hint_does_not_explain_silences_it(capsys):
    # the same reversed product, not batched: on the (4, 4) case it unpacks rows as components, an answer the
    # reversed product does not give, so naming that mistake would not explain everything the student sees
    def quat_mul(p, q):
        (w1, x1, y1, z1), (w2, x2, y2, z2) = np.asarray(q, float), np.asarray(p, float)
        return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                         w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])

    result = check(quat_mul)
    capsys.readouterr()
    assert result.status == "failed" and result.failure.misconception is None
    assert "differ" in result.failure.detail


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


# --------------------------------------------------------------------------- hints and predictions

PREDICTION_SUITE = '''
from autograder.exercise import prediction

ASSIGNMENT = "99_predictions"
EXERCISES = [
    prediction("predict_lost_axis", "z", choices=["x", "y", "z"],
               wrong={"x": "x is the first axis, and it never moves."}, hint="Look at the middle rotation."),
    prediction("predict_jump_degrees", 180.0, tolerance=1.0),
]
'''


def _prediction_suite(tmp_path, monkeypatch, edition="course"):
    from autograder.store import write_cases
    from autograder.student.stored import CASES_PATH_ENV
    from autograder.suites import SUITE_PATH_ENV, get_suite
    (tmp_path / "predictions_suite.py").write_text(PREDICTION_SUITE)
    monkeypatch.setenv(SUITE_PATH_ENV, str(tmp_path / "predictions_suite.py"))
    write_cases(tmp_path / "cases", [get_suite("99_predictions")], edition)
    monkeypatch.setenv(CASES_PATH_ENV, str(tmp_path / "cases"))


def test_unanswered_prediction_says_not_answered_yet(tmp_path, monkeypatch, capsys):
    _prediction_suite(tmp_path, monkeypatch)

    def predict_lost_axis():
        raise NotImplementedError("predict_lost_axis: write your solution here")

    assert check(predict_lost_axis).status == "not answered"
    assert "predict_lost_axis: not answered yet" in capsys.readouterr().out


def test_prediction_is_graded_without_printing_the_right_answer(tmp_path, monkeypatch, capsys):
    _prediction_suite(tmp_path, monkeypatch)

    def predict_lost_axis():
        return "y"

    result = check(predict_lost_axis)
    text = result.text()
    assert result.status == "not right" and not result
    assert "'y'" in text and "'z'" not in text and "expected" not in text
    assert "hint(predict_lost_axis)" in text

    def predict_lost_axis():  # noqa: F811 - the student answers again
        return " Z"

    assert check(predict_lost_axis).status == "right"


def test_a_named_wrong_prediction_gets_its_explanation(tmp_path, monkeypatch):
    _prediction_suite(tmp_path, monkeypatch)

    def predict_lost_axis():
        return "x"

    assert "never moves" in check(predict_lost_axis).text()


def test_numeric_prediction_within_tolerance(tmp_path, monkeypatch):
    _prediction_suite(tmp_path, monkeypatch)

    def predict_jump_degrees():
        return 179.5

    assert check(predict_jump_degrees).status == "right"

    def predict_jump_degrees():  # noqa: F811
        return "a lot"

    assert "answer with a number" in check(predict_jump_degrees).text()


def test_prediction_choices_must_contain_the_answer():
    import pytest

    from autograder.exercise import prediction
    with pytest.raises(ValueError, match="not one of its choices"):
        prediction("predict_x", "w", choices=["x", "y"])


def test_hint_shows_the_exercise_hint(tmp_path, monkeypatch, capsys):
    from autograder import hint
    _prediction_suite(tmp_path, monkeypatch)
    hint("predict_lost_axis")
    assert "Look at the middle rotation." in capsys.readouterr().out
    hint("predict_jump_degrees")
    assert "has no hint" in capsys.readouterr().out


# --------------------------------------------------------------------------- from_notebook

def _notebook(path, *sources):
    import nbformat
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(s) for s in sources]
    nbformat.write(nb, path)


def test_from_notebook_uses_the_students_passing_function_and_runs_no_demo(tmp_path, capsys):
    from autograder import from_notebook
    marker = tmp_path / "demo_ran"
    _notebook(tmp_path / "03_quaternions.ipynb",
              "%matplotlib widget\nimport numpy as np\nimport artanim_ref as ref",
              "def _helper(p, q):\n    return ref.quat_mul(q, p)\n\n"
              "def quat_mul(p, q):\n    return _helper(q, p)  # a student's detour, still right",
              f"open({str(marker)!r}, 'w').write('x')\nraise RuntimeError('a demo cell')")
    fn = from_notebook("03_quaternions", "quat_mul", folder=tmp_path)
    assert fn is not ref.quat_mul and fn.__name__ == "quat_mul"
    assert np.allclose(fn(np.eye(4)[1], np.eye(4)[2]), np.eye(4)[3])
    assert not marker.exists()
    assert capsys.readouterr().out == ""


def test_from_notebook_falls_back_with_a_note(tmp_path, capsys):
    from autograder import from_notebook
    assert from_notebook("03_quaternions", "quat_mul", folder=tmp_path) is ref.quat_mul
    assert "03_quaternions.ipynb is not here: this demo uses artanim_ref.quat_mul" in capsys.readouterr().out
    _notebook(tmp_path / "03_quaternions.ipynb",
              "import artanim_ref as ref\ndef quat_mul(p, q):\n    return ref.quat_mul(q, p)",
              "def broken(:\n    pass")
    assert from_notebook("03_quaternions", "quat_mul", folder=tmp_path) is ref.quat_mul
    out = capsys.readouterr().out
    assert "Your quat_mul (from 03_quaternions.ipynb) does not pass check(quat_mul)" in out
    _notebook(tmp_path / "03_quaternions.ipynb", "x = 1")
    assert from_notebook("03_quaternions", "quat_mul", folder=tmp_path) is ref.quat_mul
    assert "defines no quat_mul" in capsys.readouterr().out
