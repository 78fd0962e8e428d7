"""A failing case says where the answer differs: the entries, the joint, the row or column.

Each test plays a student's mistake on a hand-built case whose right answer is
worked out by hand (not taken from the engine), then reads the detail that
``check()`` and the grader's feedback both show (:func:`autograder.student.judge.judge`).
"""

import numpy as np
import pytest

import artanim_ref as ref
from autograder.exercise import Case, Exercise
from autograder.store import judge_one
from autograder.student.compare import allclose, each, same_points_via, same_quaternion_rotation, same_rotation_via
from autograder.suites import find_exercise


def _exercise(name, compare, oracle):
    return Exercise(name=name, points=1, oracle=oracle, cases=lambda rng: [], compare=compare)


def _detail(exercise, case, received):
    result = judge_one(exercise, case, received)
    assert result.outcome == "failed"
    return result.detail


def test_differing_entries_are_listed_with_the_time_they_belong_to():
    # one linear segment from (t=0, 0) to (t=2, 1): 0, 0.25, 0.5, 0.75, 1, then held at 1
    exercise = find_exercise("interpolate_keys", "04_keyframes")
    t = np.array([0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0])
    case = Case("one segment", (np.array([0.0, 2.0]), np.array([0.0, 1.0]), t, "linear"))
    extrapolated = np.array([0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5])   # forgot to hold the last key
    detail = _detail(exercise, case, extrapolated)
    assert "2 of 7 entries differ" in detail
    assert "[5] (t = 2.5): expected 1, received 1.25" in detail
    assert "[6] (t = 3): expected 1, received 1.5" in detail


def test_only_the_first_few_entries_are_listed_with_the_count():
    exercise = _exercise("f", allclose(atol=1e-9), lambda x: np.zeros(10))
    detail = _detail(exercise, Case("ten", (np.zeros(1),)), np.arange(10.0))
    assert "9 of 10 entries differ" in detail
    assert "[1]: expected 0, received 1; [2]: expected 0, received 2; [3]: expected 0, received 3; …" in detail
    assert "[4]" not in detail


def test_values_that_round_alike_show_their_difference():
    exercise = _exercise("f", allclose(atol=1e-9), lambda x: np.array([1.0, 2.0, 3.0, 4.0, 5.0]))
    detail = _detail(exercise, Case("c", (np.zeros(1),)), np.array([1.0, 2.0, 3.0 + 2e-6, 4.0, 5.0]))
    assert "[2]: expected 3, received 3 (they differ by 2e-06)" in detail


def _translations(offsets):
    local = np.broadcast_to(np.eye(4), (len(offsets), 4, 4)).copy()
    local[:, :3, 3] = offsets
    return local


def test_a_skeleton_valued_answer_names_the_first_joint_that_differs():
    # tree: 0 root, 1 and 2 children of 0, 3 child of 2; pure translations, so world
    # positions are sums of offsets along the path to the root.
    exercise = find_exercise("world_transforms", "01_hierarchies")
    parents = [-1, 0, 0, 2]
    offsets = np.array([[0.0, 0, 0], [1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])
    local = _translations(offsets)
    chained_to_previous = local.copy()   # W_j = W_(j-1) @ L_j: joint 2 hangs off joint 1
    for j in range(1, 4):
        chained_to_previous[j] = chained_to_previous[j - 1] @ local[j]
    detail = _detail(exercise, Case("tree", (parents, local)), chained_to_previous)
    assert "joint 2 (parent 0) is the first that differs (2 of 4 joints differ)" in detail
    assert "its position (column 3) expected [0, 1, 0], received [1, 1, 0]" in detail


def test_a_skeleton_argument_gives_the_joints_their_names():
    skeleton = ref.Skeleton(["pelvis", "l_hip", "l_knee", "l_ankle"], [-1, 0, 1, 2],
                            [[0, 0, 0], [0.1, 0, 0], [0, -0.4, 0], [0, -0.4, 0]], ["xyz", "xyz", "x", "xz"])
    exercise = _exercise("joint_positions", allclose(atol=1e-9), ref.joint_positions)
    rest = np.zeros(skeleton.n_dofs)
    # at rest the joints sit at the summed offsets: knee (0.1, -0.4, 0), ankle (0.1, -0.8, 0)
    received = np.array([[0, 0, 0], [0.1, 0, 0], [0.1, -0.4, 0.5], [0.1, -0.8, 0.5]])
    detail = _detail(exercise, Case("rest", (skeleton, rest)), received)
    assert "joint 2 `l_knee` (parent 1 `l_hip`) is the first that differs (2 of 4 joints differ)" in detail
    assert "expected [0.1, -0.4, 0], received [0.1, -0.4, 0.5]" in detail


def test_a_batched_skeleton_answer_names_the_pose():
    exercise = find_exercise("bone_length_violation", "01_hierarchies")
    offsets = np.array([[0.0, 0, 0], [1.0, 0, 0], [0, 1.0, 0]])
    positions = np.stack([np.array([[0.0, 0, 0], [1.0, 0, 0], [0, 1.0, 0]]),      # rest: no violation
                          np.array([[0.0, 0, 0], [2.0, 0, 0], [0, 1.0, 0]])])     # bone 1 stretched by 1
    received = np.array([[0.0, 0, 0], [0.0, 0, 1.0]])                             # bone 2 blamed instead
    detail = _detail(exercise, Case("batch", (positions, [-1, 0, 0], offsets)), received)
    assert "in pose [1] of the batch, joint 1 (parent 0) is the first that differs (2 of 3 joints differ)" in detail
    assert "expected 1, received 0" in detail


def test_a_transposed_matrix_names_its_first_differing_row():
    exercise = find_exercise("euler_to_matrix", "02_euler_angles")
    quarter_turn_z = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
    detail = _detail(exercise, Case("z 90°", (np.array([0.0, 0.0, np.pi / 2]), "xyz")), quarter_turn_z.T)
    assert "row 0 is the first that differs (rows 0, 1 differ): expected [0, -1, 0], received [0, 1, 0]" in detail


def test_a_single_wrong_entry_of_a_matrix_is_named_by_row_and_column():
    exercise = find_exercise("euler_to_matrix", "02_euler_angles")
    received = np.eye(3)
    received[1, 2] = 0.1
    detail = _detail(exercise, Case("identity", (np.zeros(3), "xyz")), received)
    assert "only entry [1, 2] (row 1, column 2) differs: expected 0, received 0.1" in detail


def test_a_batch_of_matrices_names_the_matrix_first():
    exercise = _exercise("rotations", allclose(atol=1e-9), lambda a: np.stack([np.eye(3)] * 3))
    received = np.stack([np.eye(3)] * 3)
    received[2, :, 1] = [1.0, 1.0, 1.0]
    detail = _detail(exercise, Case("batch", (np.zeros(3),)), received)
    assert "1 of 3 matrices differs; in matrix [2], column 1 is the first that differs" in detail


def test_a_jacobian_names_the_column_of_the_joint():
    # two unit links, straight along x: tip (2, 0); turning joint 0 moves the tip by (0, 2) per
    # radian, joint 1 by (0, 1). A student who forgot that joint 1 moves only the last link:
    exercise = find_exercise("planar_jacobian", "07_closed_chains_ik")
    received = np.array([[0.0, 0.0], [2.0, 2.0]])
    detail = _detail(exercise, Case("straight", ([1.0, 1.0], np.zeros(2))), received)
    assert "column 1 (joint 1) is the first that differs: expected [0, 1], received [0, 2]" in detail


def test_an_euler_rate_jacobian_names_the_angle_and_its_axis():
    # intrinsic xyz at zero angles: the three columns are the world x, y and z axes
    exercise = find_exercise("euler_rate_jacobian", "02_euler_angles")
    received = np.eye(3)[:, [0, 1, 1]]
    detail = _detail(exercise, Case("zero", (np.zeros(3), "xyz")), received)
    assert "column 2 (angle 2, axis z) is the first that differs: expected [0, 0, 1], received [0, 1, 0]" in detail


def test_quaternions_are_listed_per_quaternion_and_a_sign_flip_is_not_a_difference():
    exercise = _exercise("keys", same_quaternion_rotation(1e-9), lambda times, quats, t: np.tile(quats[:1], (3, 1)))
    identity = np.array([1.0, 0, 0, 0])
    case = Case("c", (np.array([0.0, 1.0]), np.stack([identity, identity]), np.array([0.0, 0.5, 1.0])))
    received = np.stack([identity, -identity, np.array([0.0, 1, 0, 0])])
    detail = _detail(exercise, case, received)
    assert "1 of 3 quaternions differs: [2] (t = 1): expected [1, 0, 0, 0], received [0, 1, 0, 0]" in detail


def test_ik_angles_compared_by_joint_positions_say_so():
    # two unit links: angles (0, 0) reach (2, 0); (0, π/2) put the tip at (1, 1)
    compare = same_points_via(lambda a, case: ref.planar_fk([1.0, 1.0], a), atol=1e-9)
    exercise = _exercise("two_link", compare, lambda target: np.zeros(2))
    detail = _detail(exercise, Case("c", (np.array([2.0, 0.0]),)), np.array([0.0, np.pi / 2]))
    assert detail.startswith("joint positions differ by up to 1")
    assert "1 of 3 joints differs: joint 2: expected [2, 0], received [1, 1]" in detail


def test_a_rotation_compared_through_matrices_gives_the_angle_between_them():
    exercise = _exercise("angles", same_rotation_via(lambda a, case: ref.euler_to_matrix(a, "xyz")),
                         lambda R: np.zeros(3))
    detail = _detail(exercise, Case("c", (np.eye(3),)), np.array([0.0, 0.0, np.radians(25)]))
    assert "your answer's rotation is 25° (0.436 rad) away from the expected one" in detail


def test_a_tuple_answer_says_which_element_and_where():
    exact = allclose(atol=0, rtol=0)
    exercise = _exercise("pair", each(exact, exact), lambda x: (np.zeros(6), 1))
    detail = _detail(exercise, Case("c", (np.zeros(1),)), (np.array([0, 0, 0, 0, 0, 7.0]), 1))
    assert detail == "element 0: largest difference 7; 1 of 6 entries differs: [5]: expected 0, received 7"


@pytest.mark.parametrize("received", ["a string", np.zeros(3), np.full((2, 2), np.nan)])
def test_answers_that_cannot_be_compared_keep_their_plain_message(received):
    exercise = _exercise("f", allclose(), lambda x: np.eye(2))
    detail = _detail(exercise, Case("c", (np.zeros(1),)), received)
    assert "differ:" not in detail and detail


def test_check_prints_the_differences(capsys):
    from autograder import check

    def interpolate_keys(times, values, t, method="linear"):
        return np.interp(t, times, values)   # linear whatever the method: wrong between keys for Catmull-Rom

    result = check(interpolate_keys)
    out = capsys.readouterr().out
    assert result.status == "failed"
    assert "entries differ" in out and "(t = " in out


def test_the_suites_ik_and_angle_messages_speak_with_one_voice():
    # two_link_ik is judged by joint positions: two unit links, target (2, 0), the arm straight
    two_link = find_exercise("two_link_ik", "07_closed_chains_ik")
    detail = _detail(two_link, Case("straight", (1.0, 1.0, np.array([2.0, 0.0]), "up")), np.array([0.0, np.pi / 2]))
    assert detail.startswith("joint positions differ by up to 1")
    assert "joint 2: expected [2, 0], received [1, 1]" in detail
    # angles in messages: degrees first, radians in parentheses
    wheel = find_exercise("arm_angle_on_wheel", "07_closed_chains_ik")
    pin_right = Case("pin to the right", (np.zeros(2), np.array([2.0, 0.0]), 1.0, 0.0))   # pin (3, 0): angle 0
    assert "the angles differ by up to 30° (0.524 rad)" in _detail(wheel, pin_right, np.radians(30))
    twist = find_exercise("twist_angle", "05_joint_constraints")
    about_z = Case("40° about z", (ref.axis_angle_to_quat([0, 0, 1], np.radians(40)), np.array([0.0, 0, 1])))
    assert "differs by 10° (0.175 rad)" in _detail(twist, about_z, np.radians(30))


def test_an_argument_that_only_happens_to_have_the_answers_shape_labels_nothing():
    # three joints and a 3D target: the target's three coordinates are not one value per joint
    def dls_step(quats, bones, target):
        return quats

    exercise = _exercise("dls_step", same_quaternion_rotation(1e-9), dls_step)
    quats = np.tile([1.0, 0, 0, 0], (3, 1))
    case = Case("c", (quats, np.eye(3), np.array([0.1, 0.6, 0.2])))
    received = np.tile([0.0, 1.0, 0, 0], (3, 1))
    detail = _detail(exercise, case, received)
    assert "target =" not in detail and "[0]" in detail


# -- answers of a declared kind: booleans, points of a chain, steps of a solver ----------------------------


def test_a_boolean_answer_is_told_in_words_with_the_input_it_came_from():
    # xyz locks at a middle angle of ±90°: the second pose is locked, the student said it is not
    exercise = find_exercise("is_gimbal_locked", "02_euler_angles")
    angles = np.array([[0.3, 0.2, 0.1], [0.0, np.pi / 2, 0.0]])
    detail = _detail(exercise, Case("two poses", (angles, "xyz")), np.array([False, False]))
    assert detail.startswith("1 of 2 answers is wrong")
    assert "[1] (angles = [0, 1.571, 0]): False (not locked) where True (locked) is expected" in detail
    assert "largest difference" not in detail
    one = _detail(exercise, Case("one pose", (np.array([0.0, np.pi / 2, 0.0]), "xyz")), np.array(False))
    assert one == "returned False (not locked) where True (locked) is expected"


def test_points_of_a_chain_are_named_by_the_pose_and_the_point():
    # a leg of unit segments: θ1 = 0, θ2 = 90° has its knee at (1, 0) and its foot at (1, 1)
    exercise = find_exercise("bug_leg_points", "06_procedural")
    theta1, theta2 = np.array([0.0, 0.0]), np.array([0.0, np.pi / 2])
    right = np.array([[[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 0, 0], [1, 0, 0], [1, 1, 0]]], dtype=float)
    received = right.copy()
    received[1, 2] = [2, 1, 0]                      # the second pose's foot turned about the hip, not the knee
    detail = _detail(exercise, Case("two poses", (theta1, theta2, [1.0, 1.0])), received)
    assert ("1 of 2 poses differs; in pose [1] (theta1 = 0, theta2 = 1.571), the foot (point 2) is the first "
            "point that differs (1 of 3 points): expected [1, 1, 0], received [2, 1, 0]") in detail
    assert "matrices" not in detail and "column" not in detail


def test_one_quaternion_says_which_components_differ_up_to_its_sign():
    exercise = find_exercise("axis_angle_to_quat", "03_quaternions")
    half = np.sqrt(0.5)
    case = Case("90° about z", (np.array([0.0, 0.0, 1.0]), np.pi / 2))      # (cos 45°, 0, 0, sin 45°)
    detail = _detail(exercise, case, np.array([-half, 0.0, 0.0, half]))    # -q of (w, 0, 0, -z)
    assert "1 of 4 components differs (your answer negated, -q being the same rotation): z: expected 0.7071, " \
           "received -0.7071" in detail


def test_a_wrong_step_of_a_solver_on_rotations_is_told_as_the_turn_it_makes():
    # one joint at rest; the right step turns it by 20° about z, the student's does not turn it at all
    step = same_quaternion_rotation(1e-9, answer={"kind": "step", "start": 0})
    exercise = _exercise("step", step, lambda quats, target: quats)
    rest = np.array([[1.0, 0.0, 0.0, 0.0]])
    turned = np.array([[np.cos(np.radians(10)), 0.0, 0.0, np.sin(np.radians(10))]])
    result = judge_one(exercise, Case("c", (rest, np.zeros(3))), rest)
    exercise_right = _exercise("step", step, lambda quats, target: turned)
    detail = judge_one(exercise_right, Case("c", (rest, np.zeros(3))), rest).detail
    assert result.passed
    assert "joint 0: your step does not turn it; the reference's step turns it by 20° (0.349 rad) about [0, 0, 1]" \
        in detail


def test_a_solver_whose_first_step_is_right_is_told_that_the_later_steps_differ():
    # damped least squares with the right step, stopped after 2 iterations whatever the tolerance says
    from autograder.store import judge_function

    def dls_ik(lengths, angles, target, damping=0.05, iterations=100, tol=1e-6):
        lengths, angles, target = (np.array(x, dtype=float) for x in (lengths, angles, target))
        for _ in range(min(iterations, 2)):
            e = target - ref.planar_fk(lengths, angles)[-1]
            if np.linalg.norm(e) <= tol:
                break
            e = e * min(1.0, 0.2 * lengths.sum() / np.linalg.norm(e))
            J = ref.planar_jacobian(lengths, angles)
            angles = angles + J.T @ np.linalg.solve(J @ J.T + damping**2 * np.eye(2), e)
        return angles

    results = judge_function(find_exercise("dls_ik", "07_closed_chains_ik"), dls_ik)
    firsts = [r for r in results if "its first step" in r.case.name]
    assert firsts and all(r.passed for r in firsts)
    first_case = next(r for r in results if r.case.name == firsts[0].case.name.split(": its first step")[0])
    assert not first_case.passed
    assert f"its first step from the same start is right (case {firsts[0].case.name!r})" in first_case.detail
    assert "the steps after it or when they stop (iterations, tol) differ" in first_case.detail
