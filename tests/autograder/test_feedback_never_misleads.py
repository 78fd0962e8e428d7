"""Feedback on mistakes as students write them: caught, then either the mistake's own hint or where the
answer goes wrong, and never a hint that names a mistake the student did not make.

The functions are in ``student_mistakes.py`` (whole student functions, none of them a suite's wrong
variant). Each is checked as the student sees it (``check()`` on the stored public cases) and as the
grader judges it (the cases of a graded seed, where the named cases are varied).
"""

from dataclasses import dataclass

import pytest
import student_mistakes as sm

from autograder import check
from autograder.store import judge_function
from autograder.student.judge import most_telling_first
from autograder.suites import get_suite

GRADED_SEED = 977


@dataclass(frozen=True)
class Mistake:
    """A student's function, its exercise, and what its feedback must say.

    ``hint`` is the misconception that must be named (``None``: no hint at all);
    ``says`` are texts the first failing case must show (its detail, or the
    check's table); ``first_not`` is a word the first failing case's name must
    not contain (the case shown must not be a rounding-sized one).
    """

    assignment: str
    exercise: str
    student: object
    hint: str | None = None
    says: tuple[str, ...] = ()
    first_not: str | None = None

    @property
    def id(self) -> str:
        return self.student.__name__


MISTAKES = [
    # -- item 1: seen with a misleading hint before; now the hint that explains the answer, or none
    Mistake("02_euler_angles", "is_gimbal_locked", sm.is_gimbal_locked_exact,
            says=("returned False (not locked) where True (locked) is expected",)),
    Mistake("03_quaternions", "quat_to_matrix", sm.quat_to_matrix_one_pair_swapped, says=("row 0",)),
    Mistake("06_procedural", "clock_hand_tips", sm.clock_hand_tips_row_vector, hint="counterclockwise",
            says=("(0, ℓ, 0) @ R_z(θ)",)),
    Mistake("07_closed_chains_ik", "arm_angle_on_wheel", sm.arm_angle_on_wheel_reversed,
            hint="bar reversed (pivot − pin)"),
    Mistake("08_motion_capture_ik", "floor_constraint", sm.floor_constraint_ignoring_height,
            hint="floor height ignored"),
    # -- item 2: the most telling case first, not a rounding-sized difference at a tiny angle
    Mistake("03_quaternions", "matrix_to_quat", sm.matrix_to_quat_sign_slip,
            says=("1 of 4 components differs: y: expected",), first_not="tiny"),
    Mistake("04_keyframes", "quat_exp", sm.quat_exp_sin_times_v, hint="direction not normalized", first_not="tiny"),
    # -- item 3: in the exercise's own terms
    Mistake("06_procedural", "bug_leg_points", sm.bug_leg_points_no_pop_between_legs, hint="no pop between legs",
            says=("in pose [1] (theta1 = ", "the hip (point 0) is the first point that differs")),
    # -- item 4: not caught before
    Mistake("02_euler_angles", "matrix_to_euler", sm.matrix_to_euler_unclipped_arcsin, hint="arcsin not clipped",
            says=("entry [1] is nan",)),
    Mistake("03_quaternions", "quat_conj", sm.quat_conj_in_place, says=("changed its argument `q` in place",)),
    Mistake("08_motion_capture_ik", "positional_jacobian", sm.positional_jacobian_no_new_axis,
            hint="end − pivots without a new axis"),
    # -- item 4: no help before
    Mistake("01_hierarchies", "leg_sensor_position", sm.leg_sensor_position_no_sensor_offset,
            hint="sensor offset ignored"),
    Mistake("01_hierarchies", "leg_sensor_position", sm.leg_sensor_position_no_hip_translation,
            hint="hip translation missing"),
    Mistake("04_keyframes", "slerp_keys", sm.slerp_keys_global_t, hint="global t instead of the segment's own s"),
    Mistake("05_joint_constraints", "clamp_twist", sm.clamp_twist_clipping_a_component,
            hint="twist component clipped"),
    Mistake("06_procedural", "draw_bug", sm.draw_bug_without_pops, hint="popmatrix forgotten",
            says=("legs differ; in leg [1], the hip (point 0) is the first point that differs",)),
    Mistake("07_closed_chains_ik", "ccd_ik", sm.ccd_ik_arccos_turn, hint="turn angle from arccos (sign lost)",
            says=("its first sweep (iterations=1)", "the sweep itself differs", "your sweep is Δθ =")),
    Mistake("07_closed_chains_ik", "dls_ik", sm.dls_ik_jacobian_transpose, hint="Jacobian-transpose step (Jᵀe)",
            says=("your step is Δθ =",)),
    Mistake("08_motion_capture_ik", "dls_step", sm.dls_step_lambda_not_squared, hint="λ instead of λ²",
            says=("your step turns it by",)),
    Mistake("08_motion_capture_ik", "two_bone_ik", sm.two_bone_ik_ignoring_the_pole,
            hint="pole ignored (the elbow stays in the limb's plane)"),
    Mistake("01_hierarchies", "planar_fk", sm.planar_fk_accumulating_degrees, hint="angles converted to degrees"),
    # -- item 4: vague before
    Mistake("02_euler_angles", "euler_rate_jacobian", sm.euler_rate_jacobian_world_axes,
            hint="world axes for every column"),
    Mistake("04_keyframes", "interpolate_keys", sm.interpolate_keys_extrapolating,
            hint="no clamping outside the key range"),
    Mistake("07_closed_chains_ik", "close_chain", sm.close_chain_world_anchor, hint="anchor in world coordinates"),
]


def _as(mistake: Mistake):
    """The student's function under the exercise's name, as it is defined in their notebook."""
    student = mistake.student

    def renamed(*args, **kwargs):
        return student(*args, **kwargs)

    renamed.__name__ = renamed.__qualname__ = mistake.exercise
    return renamed


@pytest.mark.parametrize("mistake", MISTAKES, ids=[m.id for m in MISTAKES])
def test_check_catches_it_and_says_the_right_thing(mistake, capsys):
    result = check(_as(mistake), mistake.assignment)
    text = result.text()
    capsys.readouterr()
    assert result.status == "failed", f"{mistake.id} is not caught: {text}"
    failure = result.failure
    named = failure.misconception.name if failure.misconception else None
    assert named == mistake.hint, f"{mistake.id}: expected hint {mistake.hint!r}, got {named!r}\n{text}"
    if mistake.hint is None:
        assert "  hint " not in text
    for said in mistake.says:
        assert said in text, f"{mistake.id}: the table does not say {said!r}\n{text}"
    if mistake.first_not:
        assert mistake.first_not not in failure.case.name, f"{mistake.id}: shown first: {failure.case.name!r}"


@pytest.mark.parametrize("mistake", MISTAKES, ids=[m.id for m in MISTAKES])
def test_the_grader_says_the_same_with_its_own_cases(mistake):
    exercise = get_suite(mistake.assignment).exercise(mistake.exercise)
    results = judge_function(exercise, mistake.student, GRADED_SEED)
    failing = most_telling_first(results)
    assert failing, f"{mistake.id} passes every case of seed {GRADED_SEED}"
    named = {r.misconception.name for r in failing if r.misconception}
    assert named == ({mistake.hint} if mistake.hint else set()), f"{mistake.id}: named {named}"
    if mistake.first_not:
        assert mistake.first_not not in failing[0].case.name


def test_the_sandboxed_grader_sees_an_argument_changed_in_place(tmp_path):
    """End to end, in a sandboxed kernel: quat_conj negates the caller's array itself (its answers are right);
    the kernel reports the changed argument and the grader fails the cases, saying so."""
    import nbformat
    from build_fixtures import SOLUTIONS, plain, student

    from autograder.grade import grade_submission

    cells = [plain(n) for n in SOLUTIONS if n != "quat_conj"]
    cells.append("def quat_conj(q):\n    q[..., 1:] *= -1\n    return q")
    path = tmp_path / "dana.ipynb"
    nbformat.write(student(cells), path)
    result = grade_submission(path, "dana", get_suite("fixture_quaternions"), seed=7)
    conj = next(e for e in result["exercises"] if e["id"] == "quat_conj")
    assert conj["status"] == "failed" and conj["score"] == 0.0, conj
    assert "changed its argument `q` in place" in conj["feedback"]
    assert all("hint" not in case for case in conj["cases"]) and conj["flags"] == []
