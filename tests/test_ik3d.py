"""3D IK: Jacobians against finite differences of FK, solvers judged by FK, limits by notebook 05's angles."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import artanim_ref as ref
from artanim_ref import ik3d

RNG = np.random.default_rng(11)
BONES = np.array([[0.0, 0.3, 0.0], [0.0, 0.25, 0.0], [0.0, 0.2, 0.0], [0.0, 0.1, 0.0]])
CLIP = ref.SAMPLE_CAPTURE


def random_quats(shape):
    return Rotation.random(int(np.prod(shape)), random_state=RNG).as_quat(scalar_first=True).reshape(shape + (4,))


def end(q, bones=BONES, base=None):
    return ik3d.ball_chain_fk(q, bones, base)[0][..., -1, :]


# --------------------------------------------------------------------------- FK and Jacobians


def test_ball_chain_fk_matches_scipy_composition():
    q = random_quats((4,))
    P, world = ik3d.ball_chain_fk(q, BONES, base=[1.0, 2.0, 3.0])
    R = Rotation.from_quat(q, scalar_first=True)
    acc, p = Rotation.identity(), np.array([1.0, 2.0, 3.0])
    for i in range(4):
        acc = acc * R[i]                      # scipy: a * b applies b first, as Q_{i-1} ⊗ q_i
        p = p + acc.apply(BONES[i])
        np.testing.assert_allclose(P[i + 1], p, atol=1e-14)
        np.testing.assert_allclose(ref.quat_to_matrix(world[i]), acc.as_matrix(), atol=1e-14)


def test_positional_jacobian_columns_against_finite_differences_of_a_rotation():
    axes = Rotation.random(5, random_state=RNG).apply([1.0, 0.0, 0.0])
    pivots = RNG.normal(size=(5, 3))
    p = RNG.normal(size=3)
    J = ik3d.positional_jacobian(axes, pivots, p)
    h = 1e-6
    for k in range(5):
        turn = lambda a, k=k: Rotation.from_rotvec(a * axes[k]).apply(p - pivots[k]) + pivots[k]  # noqa: E731
        np.testing.assert_allclose(J[:, k], (turn(h) - turn(-h)) / (2 * h), atol=1e-8)


def test_planar_case_is_notebook_07s_jacobian():
    lengths, angles = np.array([0.5, 0.4, 0.3]), np.array([0.3, -0.8, 1.1])
    P = np.pad(ref.planar_fk(lengths, angles), ((0, 0), (0, 1)))
    J = ik3d.positional_jacobian(np.tile([0.0, 0.0, 1.0], (3, 1)), P[:-1], P[-1])
    np.testing.assert_allclose(J[:2], ref.planar_jacobian(lengths, angles), atol=1e-14)
    np.testing.assert_allclose(J[2], 0.0)


def test_ball_chain_jacobian_against_finite_differences_of_fk():
    q = random_quats((4,))
    J = ik3d.ball_chain_jacobian(q, BONES)
    _, world = ik3d.ball_chain_fk(q, BONES)
    h = 1e-6
    for col in range(12):
        i, k = divmod(col, 3)
        def moved(s, i=i, k=k):
            w = np.zeros(3)
            w[k] = s
            qq = q.copy()
            qq[i] = ik3d._turn_joint(q, world, i, w)
            return end(qq)
        np.testing.assert_allclose(J[:, col], (moved(h) - moved(-h)) / (2 * h), atol=1e-8)


def test_jacobian_rejects_mismatched_dofs():
    with pytest.raises(ValueError, match="DOFs"):
        ik3d.positional_jacobian(np.zeros((2, 3)), np.zeros((3, 3)), np.zeros(3))


# --------------------------------------------------------------------------- solvers


@pytest.mark.parametrize("solver", [ik3d.dls_ik_3d, ik3d.ccd_ik_3d])
def test_solvers_reach_reachable_targets(solver):
    for _ in range(5):
        goal = end(random_quats((4,)))
        q = solver(np.tile([1.0, 0, 0, 0], (4, 1)), BONES, goal, iterations=300)
        assert np.linalg.norm(end(q) - goal) < 1e-5


@pytest.mark.parametrize("solver", [ik3d.dls_ik_3d, ik3d.ccd_ik_3d])
def test_unreachable_target_settles_stretched_towards_it(solver):
    goal = np.array([2.0, 1.0, -1.0])
    q = solver(random_quats((4,)), BONES, goal, iterations=400)
    P, _ = ik3d.ball_chain_fk(q, BONES)
    direction = goal / np.linalg.norm(goal)
    np.testing.assert_allclose(np.linalg.norm(P[-1]), np.linalg.norm(BONES, axis=1).sum(), rtol=1e-4)
    np.testing.assert_allclose(P[-1] / np.linalg.norm(P[-1]), direction, atol=1e-3)
    more = solver(q, BONES, goal, iterations=5)                 # settled: more iterations hardly move it
    assert np.abs(end(more) - P[-1]).max() < 1e-4


def test_plain_dls_steps_alternate_near_a_stretched_chain_and_the_solver_does_not():
    """Full damped steps out of reach jump between two poses; dls_ik_3d's halving settles."""
    q = ik3d.dls_ik_3d(Rotation.random(4, random_state=3).as_quat(scalar_first=True), BONES, [2.0, 1, -1],
                       iterations=300)
    a = ik3d.dls_step(q, BONES, [2.0, 1, -1])
    b = ik3d.dls_step(a, BONES, [2.0, 1, -1])
    assert np.linalg.norm(end(b) - end(q)) < 1e-3 * np.linalg.norm(end(a) - end(q)) or \
        np.linalg.norm(end(a) - end(q)) < 1e-6
    settled = ik3d.dls_ik_3d(q, BONES, [2.0, 1, -1], iterations=20)
    assert np.linalg.norm(end(settled) - end(q)) < 1e-4


@pytest.mark.parametrize("solver", [ik3d.dls_ik_3d, ik3d.ccd_ik_3d])
def test_limits_hold_inside_the_loop(solver):
    max_swing, twist = np.radians(35.0), np.radians([-20.0, 20.0])
    goal = np.array([0.5, 0.1, 0.2])
    q = solver(np.tile([1.0, 0, 0, 0], (4, 1)), BONES, goal, iterations=200, max_swing=max_swing, twist_range=twist)
    swing = ref.swing_angle(q, BONES)
    tw = ref.twist_angle(q, BONES)
    assert np.all(swing <= max_swing + 1e-9)
    assert np.all((tw >= twist[0] - 1e-9) & (tw <= twist[1] + 1e-9))
    free = solver(np.tile([1.0, 0, 0, 0], (4, 1)), BONES, goal, iterations=200)
    assert np.any(ref.swing_angle(free, BONES) > max_swing + 0.05)   # the limits did something


def test_dls_step_without_limits_is_the_damped_least_squares_formula():
    q = random_quats((4,))
    goal = end(q) + np.array([1.0, -2.0, 1.5]) * 1e-5
    J = ik3d.ball_chain_jacobian(q, BONES)
    e = goal - end(q)
    dw = J.T @ np.linalg.solve(J @ J.T + 0.1**2 * np.eye(3), e)
    new = ik3d.dls_step(q, BONES, goal, damping=0.1)
    np.testing.assert_allclose(end(new) - end(q), J @ dw, atol=1e-8)   # first order


def test_dls_step_batches():
    q = random_quats((3, 4))
    goals = RNG.normal(size=(3, 3)) * 0.4
    batch = ik3d.dls_step(q, BONES, goals)
    for k in range(3):
        np.testing.assert_allclose(batch[k], ik3d.dls_step(q[k], BONES, goals[k]), atol=1e-14)


# --------------------------------------------------------------------------- rotation_between


def test_rotation_between_including_opposite_and_equal_directions():
    for u, v in [(RNG.normal(size=3), RNG.normal(size=3)), ([1, 0, 0], [-2, 0, 0]), ([0, 1, 0], [0, 3, 0]),
                 ([0, 0, 1], [0, 0, -1])]:
        q = ik3d.rotation_between(u, v)
        got = ref.quat_rotate(q, np.asarray(u, float) / np.linalg.norm(u))
        np.testing.assert_allclose(got, np.asarray(v, float) / np.linalg.norm(v), atol=1e-12)
    with pytest.raises(ValueError, match="non-zero"):
        ik3d.rotation_between([0, 0, 0], [1, 0, 0])


# --------------------------------------------------------------------------- two-bone IK


def test_two_bone_ik_reaches_keeps_lengths_and_follows_the_pole():
    for _ in range(20):
        r, m, t = RNG.normal(size=(3, 3))
        l1, l2 = np.linalg.norm(m - r), np.linalg.norm(t - m)
        goal = r + RNG.uniform(abs(l1 - l2) + 1e-3, l1 + l2 - 1e-3) * Rotation.random(random_state=RNG).apply([1, 0, 0])
        pole = RNG.normal(size=3) * 3
        m2, t2 = ik3d.two_bone_ik(r, m, t, goal, pole)
        np.testing.assert_allclose(t2, goal, atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(m2 - r), l1, rtol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(t2 - m2), l2, rtol=1e-12)
        normal = np.cross(goal - r, pole - r)
        assert abs(np.dot(m2 - r, normal)) < 1e-9 * np.linalg.norm(normal)          # in the pole's plane
        u = (goal - r) / np.linalg.norm(goal - r)
        side = lambda x, u=u, r=r: (x - r) - np.dot(x - r, u) * u  # noqa: E731
        assert np.dot(side(m2), side(pole)) > 0                                      # on the pole's side


def test_two_bone_ik_out_of_reach_and_too_close():
    r, m, t = np.zeros(3), np.array([1.0, 0, 0]), np.array([1.0, 0.5, 0])
    m2, t2 = ik3d.two_bone_ik(r, m, t, [0, 10.0, 0], [1, 0, 0])
    np.testing.assert_allclose(t2, [0, 1.5, 0], atol=1e-12)
    np.testing.assert_allclose(m2, [0, 1.0, 0], atol=1e-12)
    m2, t2 = ik3d.two_bone_ik(r, m, t, [0, 0.1, 0], [1, 0, 0])
    np.testing.assert_allclose(t2, [0, 0.5, 0], atol=1e-12)                 # folded: d = l1 - l2
    np.testing.assert_allclose(m2, [0, 1.0, 0], atol=1e-12)


def test_two_bone_ik_pole_on_the_line_keeps_the_current_side():
    r, m, t = np.zeros(3), np.array([0.5, 0.5, 0]), np.array([1.0, 0, 0])
    m2, _ = ik3d.two_bone_ik(r, m, t, [1.2, 0, 0], [3.0, 0, 0])
    assert m2[1] > 0 and abs(m2[2]) < 1e-12


def test_apply_two_bone_ik_on_the_clip_keeps_bones_rigid_and_is_a_hierarchy():
    clip = ref.read_bvh(CLIP).scaled(ref.CMU_UNIT_CM)
    sk = clip.skeleton
    W = clip.world_transforms()
    hip = W[:, sk.index("Hips")]
    goal = (hip @ [16.0, 2.0, 0.0, 1.0])[:, :3]
    pole = W[:, sk.index("LeftForeArm"), :3, 3] + 10 * (hip[:, :3, :3] @ [1.0, 0, -1.0])
    new = ik3d.apply_two_bone_ik(sk, W, "LeftArm", "LeftForeArm", "LeftHand", goal, pole)
    P = new[..., :3, 3]
    assert np.abs(P[:, sk.index("LeftHand")] - goal).max() < 1e-9
    local_new = np.linalg.inv(new[:, sk.parents[1:]]) @ new[:, 1:]
    local_old = np.linalg.inv(W[:, sk.parents[1:]]) @ W[:, 1:]
    np.testing.assert_allclose(local_new[..., :3, 3], local_old[..., :3, 3], atol=1e-9)   # offsets unchanged
    changed = np.abs(local_new[..., :3, :3] - local_old[..., :3, :3]).max(axis=(0, 2, 3)) > 1e-9
    names = [sk.names[j + 1] for j in np.flatnonzero(changed)]
    assert names == ["LeftArm", "LeftForeArm", "LeftHand"]
    np.testing.assert_allclose(new[:, sk.index("LeftHand"), :3, :3], W[:, sk.index("LeftHand"), :3, :3],
                               atol=1e-9)                                         # hand keeps its orientation


# --------------------------------------------------------------------------- the floor


def test_floor_constraint_is_an_inequality_and_a_projection():
    pts = np.array([[0.0, -0.5, 2.0], [1.0, 3.0, 0.0], [0.0, 0.0, 0.0]])
    np.testing.assert_allclose(ik3d.floor_constraint(pts), [[0, 0, 2], [1, 3, 0], [0, 0, 0]])
    n = np.array([0.0, 2.0, 2.0])                          # tilted, not unit
    out = ik3d.floor_constraint(RNG.normal(size=(50, 3)), n, 0.3)
    nh = n / np.linalg.norm(n)
    assert np.all(out @ nh >= 0.3 - 1e-12)
    with pytest.raises(ValueError, match="non-zero"):
        ik3d.floor_constraint(pts, [0, 0, 0])


def test_plant_targets_hold_the_first_contact_position():
    P = np.arange(24, dtype=float).reshape(8, 3)
    c = np.array([0, 1, 1, 1, 0, 0, 1, 1], dtype=bool)
    T = ik3d.plant_targets(P, c)
    np.testing.assert_array_equal(T[[1, 2, 3]], np.tile(P[1], (3, 1)))
    np.testing.assert_array_equal(T[[6, 7]], np.tile(P[6], (2, 1)))
    np.testing.assert_array_equal(T[[0, 4, 5]], P[[0, 4, 5]])


def test_foot_contacts_low_and_slow():
    t = np.arange(30) / 30
    P = np.stack([np.where(t < 0.5, 0.0, 100 * (t - 0.5)), np.where(t < 0.5, 1.0, 10.0), 0 * t], axis=-1)
    c = ik3d.foot_contacts(P, 1 / 30)
    assert c[:14].all() and not c[16:].any()


def test_plant_targets_blend_the_offset_out_after_a_contact_with_smoothstep_weights():
    """By hand: held at x = 1 from frame 1 to 3, the captured toe at x = f; the offset at the end is 1 - 3 = -2."""
    P = np.zeros((9, 3))
    P[:, 0] = np.arange(9.0)
    c = np.array([0, 1, 1, 1, 0, 0, 0, 0, 0], dtype=bool)
    T = ik3d.plant_targets(P, c, blend=3)
    w = [1 - (3 * u**2 - 2 * u**3) for u in (0.25, 0.5, 0.75)]                  # 0.84375, 0.5, 0.15625
    np.testing.assert_allclose(T[:, 0], [0, 1, 1, 1, 4 - 2 * w[0], 5 - 2 * w[1], 6 - 2 * w[2], 7, 8])
    np.testing.assert_array_equal(ik3d.plant_targets(P, c, blend=0), ik3d.plant_targets(P, c))
    cut = ik3d.plant_targets(P, np.array([0, 1, 1, 1, 0, 1, 1, 0, 0], dtype=bool), blend=3)
    np.testing.assert_allclose(cut[[4, 5, 6], 0], [4 - 2 * w[0], 5, 5])       # the next contact takes over
    with pytest.raises(ValueError, match="blend"):
        ik3d.plant_targets(P, c, blend=-1)


def test_blending_makes_the_largest_per_frame_jump_at_a_contact_end_smaller():
    P = np.zeros((40, 3))
    P[:, 0] = np.linspace(0, 10, 40)                                           # a foot sliding forward
    c = np.arange(40) < 20
    jump = {b: np.abs(np.diff(ik3d.plant_targets(P, c, blend=b)[:, 0])).max() for b in (0, 10)}
    assert jump[0] > 5 and jump[10] < 0.3 * jump[0]


def test_foot_contacts_on_a_tilted_floor_and_without_slivers():
    n = np.array([0.0, 1.0, -0.1])                    # the floor y = 0.1 z (height 0), a normal of length 1.005
    still = np.tile([0.0, 1.0, 5.0], (6, 1))          # at rest at z = 5, y = 1: 0.5 above the floor along y,
    along_normal = 0.5 / np.linalg.norm(n)            # 0.4975 along the unit normal
    assert along_normal == pytest.approx(0.4975, abs=1e-4)
    assert ik3d.foot_contacts(still, 0.1, height_tol=0.6, normal=n).all()
    assert not ik3d.foot_contacts(still, 0.1, height_tol=0.49, normal=n).any()
    assert not ik3d.foot_contacts(still, 0.1, height_tol=0.6).any()          # y = 1 is above a horizontal tolerance
    toe = np.zeros((12, 3))                            # low from frame 2 to 4 and from frame 7 on; moving until 7
    toe[:, 1] = [5, 5, 0, 0, 0, 5, 5, 0, 0, 0, 0, 0]
    toe[:, 0] = [0, 9, 18, 18, 18, 27, 36, 45, 45, 45, 45, 45]
    # speeds (central differences, x and y): frames 2, 4 and 7 move at sqrt(4.5² + 2.5²) = 5.1 > 5
    expected = np.array([0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 1, 1], dtype=bool)
    np.testing.assert_array_equal(ik3d.foot_contacts(toe, 1.0, height_tol=1.0, speed_tol=5.0), expected)
    expected[3] = False                                # a contact of one frame is shorter than 4
    np.testing.assert_array_equal(ik3d.foot_contacts(toe, 1.0, height_tol=1.0, speed_tol=5.0, min_frames=4), expected)
    with pytest.raises(ValueError, match="min_frames"):
        ik3d.foot_contacts(toe, 1.0, min_frames=0)


def test_fit_floor_recovers_a_tilted_plane_as_numpy_lstsq_does():
    rng = np.random.default_rng(4)
    xz = rng.uniform(-100, 100, size=(60, 2))
    y = 3.0 + 0.02 * xz[:, 0] - 0.015 * xz[:, 1]                     # exactly on a plane
    n, h = ik3d.fit_floor(np.column_stack([xz[:, 0], y, xz[:, 1]]))
    (a, b, c), *_ = np.linalg.lstsq(np.column_stack([xz, np.ones(60)]), y, rcond=None)   # y = a x + b z + c
    expected = np.array([-a, 1.0, -b]) / np.linalg.norm([-a, 1.0, -b])
    np.testing.assert_allclose(n, expected, atol=1e-12)
    assert h == pytest.approx(c / np.linalg.norm([-a, 1.0, -b]), abs=1e-9)
    with pytest.raises(ValueError, match="one line"):
        ik3d.fit_floor(np.outer(np.arange(5.0), [1.0, 2.0, 3.0]))


def test_apply_two_bone_ik_gives_the_end_the_rotation_asked_for():
    """The leg of the docstring: the foot turned 90° about x carries the toe (0, 0, 0.3) to (0, -0.3, 0)."""
    leg = ref.Skeleton(["hip", "knee", "ankle", "toe"], [-1, 0, 1, 2],
                       [[0, 0, 0], [0, -1, 0], [0, -1, 0], [0, 0, 0.3]], ["x", "x", "x", ""])
    world = ref.forward_kinematics(leg, np.zeros((1, 3)))
    R = ref.rot_x(np.pi / 2)
    posed = ik3d.apply_two_bone_ik(leg, world, "hip", "knee", "ankle", [0, -np.sqrt(2), 0], [0, -1, 5],
                                   end_rotation=R[None])
    np.testing.assert_allclose(posed[0, 2, :3, :3], R, atol=1e-12)
    np.testing.assert_allclose(posed[0, 3, :3, 3], [0, -np.sqrt(2) - 0.3, 0], atol=1e-12)
    np.testing.assert_allclose(posed[0, 1, :3, 3], [0, -np.sqrt(0.5), np.sqrt(0.5)], atol=1e-12)
    with pytest.raises(ValueError, match="rotation"):
        ik3d.apply_two_bone_ik(leg, world, "hip", "knee", "ankle", [0, -1.4, 0], [0, -1, 5], end_rotation=2 * R)


# --------------------------------------------------------------------------- Euler axes and the damped solve


@pytest.mark.parametrize("seq", ["zxy", "xyz", "zyz"])
def test_euler_dof_axes_are_the_angular_velocity_of_each_angle(seq):
    a = RNG.uniform(-2, 2, size=3)
    A = ik3d.euler_dof_axes(a, seq)
    h = 1e-6
    for k in range(3):
        dk = np.zeros(3)
        dk[k] = h
        dR = (ref.euler_to_matrix(a + dk, seq) - ref.euler_to_matrix(a - dk, seq)) / (2 * h)
        W = dR @ ref.euler_to_matrix(a, seq).T                 # skew matrix of the world angular velocity
        np.testing.assert_allclose([W[2, 1], W[0, 2], W[1, 0]], A[k], atol=1e-8)


def test_euler_axes_are_singular_exactly_at_gimbal_lock():
    sv = np.linalg.svd(ik3d.euler_dof_axes([[0.3, np.pi / 2, 1.0], [0.3, 0.4, 1.0]], "zxy"), compute_uv=False)
    assert sv[0, -1] < 1e-12 and sv[1, -1] > 0.5


def test_dls_solve_is_the_regularised_least_squares_minimiser():
    J = RNG.normal(size=(3, 7))
    e = RNG.normal(size=3)
    lam = 0.3
    stacked = np.vstack([J, lam * np.eye(7)])
    best = np.linalg.lstsq(stacked, np.concatenate([e, np.zeros(7)]), rcond=None)[0]
    np.testing.assert_allclose(ik3d.dls_solve(J, e, lam), best, atol=1e-12)
    with pytest.raises(ValueError, match="damping"):
        ik3d.dls_solve(J, e, -1.0)


@pytest.mark.parametrize("solver", [ik3d.dls_ik_3d, ik3d.ccd_ik_3d])
def test_a_start_outside_the_limits_is_brought_inside_even_when_no_step_helps(solver):
    q = ref.axis_angle_to_quat([1.0, 0.0, 0.0], np.full(4, 0.6))        # 34° swings
    goal = end(q)                                                       # already on the target
    out = solver(q, BONES, goal, iterations=10, max_swing=np.radians(10.0))
    assert np.all(ref.swing_angle(out, BONES) <= np.radians(10.0) + 1e-9)


@pytest.mark.parametrize("seq", ["zxy", "xyz", "yzx"])
def test_euler_dls_step_minimises_the_damped_error_of_scipys_euler_tip(seq):
    a = RNG.uniform(-1.2, 1.2, size=3)
    bone, target, lam = np.array([0.2, 0.9, -0.1]), RNG.normal(size=3), 0.2
    tip = lambda x: Rotation.from_euler(seq.upper(), x).apply(bone)  # noqa: E731  (upper case: intrinsic)
    h = 1e-6
    J = np.stack([(tip(a + h * np.eye(3)[k]) - tip(a - h * np.eye(3)[k])) / (2 * h) for k in range(3)], axis=1)
    stacked = np.vstack([J, lam * np.eye(3)])                # min |J d - e|² + λ²|d|²
    best = np.linalg.lstsq(stacked, np.concatenate([target - tip(a), np.zeros(3)]), rcond=None)[0]
    np.testing.assert_allclose(ik3d.euler_dls_step(a, seq, bone, target, lam) - a, best, atol=1e-7)


def test_euler_dls_step_hardly_moves_the_tip_about_the_missing_direction_at_gimbal_lock():
    start = np.array([0.3, np.pi / 2 - 1e-3, -0.2])
    bone = np.array([0.0, 1.0, 0.0])
    tip = ref.euler_to_matrix(start, "zxy") @ bone
    axes = ik3d.euler_dof_axes(start, "zxy")
    missing = np.cross(axes[0], axes[1])
    missing /= np.linalg.norm(missing)
    goal = Rotation.from_rotvec(0.5 * missing).apply(tip)
    after = ref.euler_to_matrix(ik3d.euler_dls_step(start, "zxy", bone, goal, 0.05), "zxy") @ bone
    assert np.linalg.norm(after - tip) < 1e-3 * np.linalg.norm(goal - tip)
    with pytest.raises(ValueError, match="bone"):
        ik3d.euler_dls_step(start, "zxy", [[0.0, 1.0, 0.0]], goal)
    with pytest.raises(ValueError, match="seq"):
        ik3d.euler_dls_step(start, "zxw", bone, goal)


# --------------------------------------------------------------------------- the constrained optimum (notebook 08)

CHAIN = np.array([[0, 0.3, 0], [0, 0.25, 0], [0, 0.2, 0], [0, 0.15, 0]])
CONE = np.radians(35)


def _slsqp(objective, starts=20, seed=0):
    """The best of several SLSQP runs over the joints' rotation vectors, each joint's swing at most CONE.

    The swing is computed here independently of the package: the angle between a bone and its turned self.
    """
    from scipy.optimize import minimize
    from scipy.spatial.transform import Rotation

    unit = CHAIN / np.linalg.norm(CHAIN, axis=1, keepdims=True)

    def tip(x):
        R = Rotation.from_rotvec(x.reshape(4, 3)).as_matrix()
        world, p = np.eye(3), np.zeros(3)
        for Ri, bone in zip(R, CHAIN, strict=True):
            world = world @ Ri
            p = p + world @ bone
        return p

    def swings(x):
        R = Rotation.from_rotvec(x.reshape(4, 3)).as_matrix()
        return np.arccos(np.clip(np.einsum("ij,ijk,ik->i", unit, R, unit), -1.0, 1.0))

    rng = np.random.default_rng(seed)
    best = np.inf
    for _ in range(starts):
        r = minimize(lambda x: objective(tip(x)), rng.normal(scale=0.3, size=12), method="SLSQP",
                     constraints=[{"type": "ineq", "fun": lambda x: CONE - swings(x)}],
                     options={"maxiter": 500, "ftol": 1e-15})
        if r.success and np.all(swings(r.x) <= CONE + 1e-7):
            best = min(best, float(np.sqrt(objective(tip(r.x)))))
    return best


def _miss(q, target):
    return float(np.linalg.norm(target - ik3d.ball_chain_fk(q, CHAIN)[0][-1]))


@pytest.mark.parametrize("target", [[0.35, 0.5, 0.2], [-0.2, 0.45, -0.3], [0.5, 0.1, 0.1]])
def test_projected_gradient_reaches_the_constrained_optimum_of_scipys_slsqp(target):
    target = np.array(target)
    rest = np.tile([1.0, 0, 0, 0], (4, 1))
    q = ik3d.gradient_ik_3d(rest, CHAIN, target, max_swing=CONE, iterations=400)
    assert np.all(ref.swing_angle(q, CHAIN) <= CONE + 1e-9)
    optimum = _slsqp(lambda p: np.sum((target - p) ** 2))
    assert _miss(q, target) == pytest.approx(optimum, abs=1e-6)


def test_clamped_dls_stalls_short_of_the_constrained_optimum_on_notebook_08s_target():
    """The notebook's claim: clamping after each free DLS step is a heuristic that stalls (0.141 vs 0.0735)."""
    target = np.array([0.35, 0.5, 0.2])
    rest = np.tile([1.0, 0, 0, 0], (4, 1))
    optimum = _slsqp(lambda p: np.sum((target - p) ** 2))
    dls = _miss(ik3d.dls_ik_3d(rest, CHAIN, target, iterations=2000, max_swing=CONE), target)
    assert optimum == pytest.approx(0.0735, abs=1e-4) and dls == pytest.approx(0.141, abs=1e-3)


def test_curled_in_one_plane_is_the_closest_the_tip_comes_to_the_base_within_the_cones():
    """Notebook 08: every joint at 35° in one plane leaves the tip 0.716 from the base, and no pose does better."""
    curled = np.tile(ref.axis_angle_to_quat([0.0, 0.0, 1.0], CONE), (4, 1))
    closest = np.linalg.norm(ik3d.ball_chain_fk(curled, CHAIN)[0][-1])
    assert closest == pytest.approx(_slsqp(lambda p: np.sum(p**2), starts=30), abs=1e-6)
    assert closest > np.linalg.norm([0.35, 0.5, 0.2])          # so the target is out of the cones' reach
