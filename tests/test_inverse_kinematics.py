"""Inverse kinematics: every answer is checked by forward kinematics, finite differences or hand geometry."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import artanim_ref as ref
from artanim_ref.skeleton import joint_positions, reroot
from artanim_ref.skeletons import leg, planar_arm, planar_fk

RNG = np.random.default_rng(7)


def tip(lengths, angles):
    return planar_fk(lengths, angles)[..., -1, :]


def cross2(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


# --------------------------------------------------------------------------- reach


def test_reach_annulus_two_links_and_dominant_link():
    assert ref.reach_annulus([1.0, 0.4]) == pytest.approx((0.6, 1.4))
    assert ref.reach_annulus([0.5, 0.4, 0.3]) == pytest.approx((0.0, 1.2))
    assert ref.reach_annulus([2.0, 0.5, 0.5]) == pytest.approx((1.0, 3.0))


def test_is_reachable_broadcasts():
    t = np.array([[0.5, 0.0], [1.0, 0.0], [1.5, 0.0], [0.0, 0.59]])
    np.testing.assert_array_equal(ref.is_reachable([1.0, 0.4], t), [False, True, False, False])


# --------------------------------------------------------------------------- two_link_ik


@pytest.mark.parametrize("elbow", ["up", "down"])
def test_two_link_reaches_random_reachable_targets(elbow):
    l1, l2 = 0.7, 0.45
    r = RNG.uniform(abs(l1 - l2) + 1e-3, l1 + l2 - 1e-3, size=200)
    phi = RNG.uniform(-np.pi, np.pi, size=200)
    t = np.stack([r * np.cos(phi), r * np.sin(phi)], -1)
    a = ref.two_link_ik(l1, l2, t, elbow)
    assert a.shape == (200, 2)
    np.testing.assert_allclose(tip([l1, l2], a), t, atol=1e-12)
    assert np.all(a[:, 1] < 0) if elbow == "up" else np.all(a[:, 1] > 0)


def test_two_link_hand_derived_right_angle():
    # l1 = l2 = 1, target (1, 1): the elbow is at (1, 0) or (0, 1)
    np.testing.assert_allclose(ref.two_link_ik(1, 1, [1, 1], "down"), [0, np.pi / 2], atol=1e-15)
    np.testing.assert_allclose(ref.two_link_ik(1, 1, [1, 1], "up"), [np.pi / 2, -np.pi / 2], atol=1e-15)


def test_the_two_elbows_are_mirror_images_about_the_target_line():
    t = np.array([0.3, 0.8])
    up = planar_fk([0.6, 0.5], ref.two_link_ik(0.6, 0.5, t, "up"))[1]
    down = planar_fk([0.6, 0.5], ref.two_link_ik(0.6, 0.5, t, "down"))[1]
    u = t / np.linalg.norm(t)
    mirror = 2 * (down @ u) * u - down
    np.testing.assert_allclose(up, mirror, atol=1e-12)
    assert cross2(t, up) > 0 > cross2(t, down)       # "up" is left of base -> target


def test_two_link_boundaries_stretched_folded_base():
    np.testing.assert_allclose(ref.two_link_ik(1, 0.5, [0, 1.5]), [np.pi / 2, 0], atol=1e-7)
    folded = ref.two_link_ik(1, 0.5, [-0.5, 0])            # |t| = l1 - l2: elbow at (-1, 0)
    np.testing.assert_allclose(np.abs(folded), [np.pi, np.pi], atol=1e-7)
    np.testing.assert_allclose(tip([1, 0.5], folded), [-0.5, 0], atol=1e-12)
    np.testing.assert_allclose(ref.two_link_ik(1, 1, [0, 0], "down"), [0, np.pi], atol=1e-15)
    np.testing.assert_allclose(ref.two_link_ik(1, 1, [0, 0], "up"), [0, -np.pi], atol=1e-15)
    np.testing.assert_allclose(tip([1, 1], ref.two_link_ik(1, 1, [0, 0])), [0, 0], atol=1e-15)


def test_two_link_unreachable_points_at_the_target():
    far = ref.two_link_ik(1.0, 0.5, [3.0, 4.0])
    np.testing.assert_allclose(far[1], 0, atol=1e-15)
    np.testing.assert_allclose(tip([1.0, 0.5], far), 1.5 * np.array([0.6, 0.8]), atol=1e-12)
    near = ref.two_link_ik(1.0, 0.5, [0.0, 0.2])
    np.testing.assert_allclose(np.abs(near[1]), np.pi, atol=1e-12)
    np.testing.assert_allclose(tip([1.0, 0.5], near), [0, 0.5], atol=1e-12)


def test_two_link_broadcasts_lengths_and_targets():
    l1 = np.array([1.0, 2.0, 1.5])
    t = np.array([[1.2, 0.3]])
    a = ref.two_link_ik(l1, 1.0, t)
    assert a.shape == (3, 2)
    for k in range(3):
        np.testing.assert_allclose(tip([l1[k], 1.0], a[k]), t[0], atol=1e-12)


@pytest.mark.parametrize("args, match", [
    ((0.0, 1.0, [1, 0]), "l1"),
    ((1.0, -1.0, [1, 0]), "l2"),
    ((1.0, 1.0, [1, 0, 0]), "target"),
    ((1.0, 1.0, [np.nan, 0]), "NaN"),
])
def test_two_link_bad_input(args, match):
    with pytest.raises(ValueError, match=match):
        ref.two_link_ik(*args)


def test_two_link_bad_elbow():
    with pytest.raises(ValueError, match="elbow"):
        ref.two_link_ik(1, 1, [1, 0], "left")


# --------------------------------------------------------------------------- Jacobian


def test_jacobian_matches_central_differences_of_planar_fk():
    L = RNG.uniform(0.1, 1.0, size=5)
    a = RNG.uniform(-np.pi, np.pi, size=(4, 5))
    J = ref.planar_jacobian(L, a)
    assert J.shape == (4, 2, 5)
    h = 1e-6
    for i in range(5):
        d = np.zeros(5)
        d[i] = h
        fd = (tip(L, a + d) - tip(L, a - d)) / (2 * h)
        np.testing.assert_allclose(J[..., :, i], fd, atol=1e-8)


def test_jacobian_of_straight_arm_is_rank_one_and_hand_derived():
    J = ref.planar_jacobian([0.5, 0.4, 0.3], np.zeros(3))
    np.testing.assert_allclose(J, [[0, 0, 0], [1.2, 0.7, 0.3]], atol=1e-15)
    assert np.linalg.matrix_rank(J) == 1


def test_jacobian_bad_angles_shape():
    with pytest.raises(ValueError, match="angles"):
        ref.planar_jacobian([1.0, 1.0], [0.0, 0.0, 0.0])


# --------------------------------------------------------------------------- iterative IK


@pytest.mark.parametrize("solver", [ref.ccd_ik, ref.dls_ik])
def test_iterative_solvers_reach_reachable_targets(solver):
    L = np.array([0.5, 0.4, 0.3, 0.2])
    for _ in range(20):
        r, phi = RNG.uniform(0.2, 1.2), RNG.uniform(-np.pi, np.pi)
        t = r * np.array([np.cos(phi), np.sin(phi)])
        a = solver(L, RNG.uniform(-1, 1, size=4), t, iterations=300, tol=1e-8)
        assert np.linalg.norm(tip(L, a) - t) < 1e-7


@pytest.mark.parametrize("solver", [ref.ccd_ik, ref.dls_ik])
def test_iterative_solvers_broadcast_over_targets(solver):
    L = [0.5, 0.4, 0.3]
    t = np.array([[0.6, 0.5], [-0.3, 0.7], [0.2, -0.9]])
    a = solver(L, [0.1, 0.2, 0.3], t, iterations=300, tol=1e-8)
    assert a.shape == (3, 3)
    np.testing.assert_allclose(tip(L, a), t, atol=1e-7)


def _random_chain_and_direction(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 6))
    lengths = rng.uniform(0.2, 0.6, size=n)
    phi = rng.uniform(-np.pi, np.pi)
    return rng, lengths, phi, np.array([np.cos(phi), np.sin(phi)])


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_dls_unreachable_targets_end_stretched_towards_the_target(seed):
    # the best reachable point of a target beyond the reach is the arm stretched along the base-target line:
    # every link's direction Θ_k must be the target's direction
    rng, lengths, phi, direction = _random_chain_and_direction(seed)
    target = rng.uniform(1.02, 3.0) * lengths.sum() * direction
    a = ref.dls_ik(lengths, rng.uniform(-1, 1, size=lengths.size), target, iterations=300)
    off = np.abs(np.angle(np.exp(1j * (np.cumsum(a) - phi))))
    assert off.max() <= 1e-6, f"links off the target's direction by up to {off.max():.3g} rad"


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_dls_reachable_targets_end_within_the_tolerance(seed):
    rng, lengths, _, direction = _random_chain_and_direction(seed)
    r_min, r_max = ref.reach_annulus(lengths)
    target = rng.uniform(r_min + 0.05 * r_max, 0.95 * r_max) * direction
    a = ref.dls_ik(lengths, rng.uniform(-1, 1, size=lengths.size), target, iterations=300, tol=1e-8)
    assert np.linalg.norm(tip(lengths, a) - target) <= 1e-8


def test_dls_settles_on_the_issue_example():
    # lengths (0.5, 0.4, 0.3), target (1.5, 1.0): the textbook step still jumps after 1000 iterations
    L, t = [0.5, 0.4, 0.3], np.array([1.5, 1.0])
    a = ref.dls_ik(L, [0.1, 0.1, 0.1], t, iterations=1000)
    b = ref.dls_ik(L, a, t, iterations=1)
    assert np.abs(np.angle(np.exp(1j * (b - a)))).max() < 1e-12
    np.testing.assert_allclose(tip(L, a), 1.2 * t / np.linalg.norm(t), atol=1e-12)
    textbook = ref.dls_ik(L, [0.1, 0.1, 0.1], t, iterations=1000, settle=False)
    jump = ref.dls_ik(L, textbook, t, iterations=1, settle=False) - textbook
    assert np.abs(np.angle(np.exp(1j * jump))).max() > 0.1


def test_ccd_unreachable_target_stretches_towards_it():
    L = [0.5, 0.4, 0.3]
    t = np.array([3.0, 4.0])
    a = ref.ccd_ik(L, [0.3, 0.2, 0.1], t, iterations=500)
    np.testing.assert_allclose(tip(L, a), 1.2 * t / 5, atol=1e-3)


def test_one_ccd_sweep_puts_the_tip_on_the_base_ray():
    # after the last turn (joint 0) the tip lies on the ray from the base through the target
    L, t = [0.5, 0.4, 0.3], np.array([0.2, 0.7])
    p = tip(L, ref.ccd_ik(L, [0.4, 0.4, 0.4], t, iterations=1, tol=0))
    assert abs(cross2(p, t)) < 1e-12 and p @ t > 0


def test_straight_arm_towards_target_on_its_line_stalls_the_jacobian_but_not_ccd():
    # the singularity: every column of J is perpendicular to the error, so DLS never moves;
    # CCD sees the target behind the last joint (atan2 gives pi) and folds it
    L, t = [0.5, 0.4, 0.3], np.array([0.6, 0.0])
    np.testing.assert_allclose(ref.dls_ik(L, np.zeros(3), t), 0, atol=1e-15)
    np.testing.assert_allclose(tip(L, ref.ccd_ik(L, np.zeros(3), t)), t, atol=1e-12)


def test_undamped_step_at_straight_arm_is_reported():
    with pytest.raises(ValueError, match="singular"):
        ref.dls_ik([0.5, 0.4, 0.3], np.zeros(3), [1.0, 0.3], damping=0.0, settle=False)


def test_error_damping_keeps_the_undamped_step_finite_at_a_straight_arm():
    a = ref.dls_ik([0.5, 0.4, 0.3], np.zeros(3), [1.0, 0.3], damping=0.0, iterations=200, tol=1e-9)
    assert np.linalg.norm(tip([0.5, 0.4, 0.3], a) - [1.0, 0.3]) <= 1e-9


def test_zero_iterations_returns_the_start_and_tol_stops_early():
    a0 = np.array([0.1, 0.2, 0.3])
    np.testing.assert_array_equal(ref.ccd_ik([1, 1, 1], a0, [1, 1], iterations=0), a0)
    t = tip([1, 1, 1], a0)
    np.testing.assert_array_equal(ref.dls_ik([1, 1, 1], a0, t), a0)


@pytest.mark.parametrize("kwargs, match", [
    ({"iterations": -1}, "iterations"), ({"iterations": 2.5}, "iterations"), ({"tol": -1.0}, "tol"),
])
def test_iterative_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ref.ccd_ik([1, 1], [0, 0], [1, 1], **kwargs)


def test_dls_bad_damping():
    with pytest.raises(ValueError, match="damping"):
        ref.dls_ik([1, 1], [0, 0], [1, 1], damping=-0.1)


# --------------------------------------------------------------------------- closed chains


def test_closure_error_is_anchor_minus_tip():
    L = [0.5, 0.4, 0.3]
    a = np.array([0.3, -0.2, 0.5])
    anchor = np.array([0.1, 0.2])
    np.testing.assert_allclose(ref.closure_error(L, a, anchor), anchor - tip(L, a))


def test_close_chain_keeps_the_first_joints_and_closes_the_loop():
    L = [0.5, 0.45, 0.4]
    lean = np.linspace(-0.4, 0.4, 9)
    angles = np.stack([np.pi / 2 + lean, np.zeros(9), np.zeros(9)], -1)
    anchor = np.array([0.2, 0.0])
    closed = ref.close_chain(L, angles, anchor, "down")
    np.testing.assert_allclose(closed[:, 0], angles[:, 0])
    np.testing.assert_allclose(ref.closure_error(L, closed, anchor), 0, atol=1e-12)
    # the elbow of the last two links stays on one side of the shoulder -> anchor line
    P = planar_fk(L, closed)
    side = cross2(anchor - P[:, 1], P[:, 2] - P[:, 1])
    assert np.all(side < 0)


def test_close_chain_needs_two_links():
    with pytest.raises(ValueError, match="two links"):
        ref.close_chain([1.0], [0.0], [1.0, 0.0])


# --------------------------------------------------------------------------- wheel


def test_wheel_pin_hand_cases_and_broadcasting():
    np.testing.assert_allclose(ref.wheel_pin([1, 2], 0.5, 0), [1.5, 2], atol=1e-15)
    np.testing.assert_allclose(ref.wheel_pin([1, 2], 0.5, np.pi / 2), [1, 2.5], atol=1e-15)
    phi = np.linspace(0, 2 * np.pi, 13)
    w = ref.wheel_pin([1, 2], 0.5, phi)
    assert w.shape == (13, 2)
    np.testing.assert_allclose(np.linalg.norm(w - [1, 2], axis=-1), 0.5)


def test_arm_angle_on_wheel_hand_cases():
    # pivot at the origin, wheel of radius 1 centred at (2, 0)
    np.testing.assert_allclose(ref.arm_angle_on_wheel([0, 0], [2, 0], 1, 0), 0, atol=1e-15)
    np.testing.assert_allclose(ref.arm_angle_on_wheel([0, 0], [2, 0], 1, np.pi / 2), np.arctan2(1, 2))
    # pin to the left of the pivot: atan would be off by pi
    np.testing.assert_allclose(ref.arm_angle_on_wheel([0, 0], [-2, 0], 1, np.pi / 2), np.pi - np.arctan(0.5))
    np.testing.assert_allclose(ref.arm_angle_on_wheel([0, 0], [-2, 0], 1, np.pi), np.pi)


def test_arm_on_wheel_points_at_the_pin_for_every_phase():
    phi = np.linspace(-np.pi, np.pi, 50)
    pivot, c = np.array([-0.5, 0.3]), np.array([0.4, -0.1])
    alpha = ref.arm_angle_on_wheel(pivot, c, 0.3, phi)
    w = ref.wheel_pin(c, 0.3, phi)
    d = w - pivot
    np.testing.assert_allclose(np.linalg.norm(d, axis=-1)[:, None] * np.stack([np.cos(alpha), np.sin(alpha)], -1),
                               d, atol=1e-12)


def test_two_link_arm_follows_the_pin_where_reachable():
    l1, l2, base, c, r = 0.6, 0.5, np.array([0.0, 0.0]), np.array([0.8, 0.0]), 0.4
    phi = np.linspace(-np.pi, np.pi, 73)
    w = ref.wheel_pin(c, r, phi)
    ok = ref.is_reachable([l1, l2], w - base)
    # hand-derived: reachable iff |w| <= 1.1, i.e. 0.8^2 + 0.4^2 + 0.64 cos(phi) <= 1.21 -> cos(phi) <= 0.640625
    np.testing.assert_array_equal(ok, np.cos(phi) <= 0.640625 + 1e-12)
    a = ref.two_link_ik(l1, l2, w - base)
    np.testing.assert_allclose(tip([l1, l2], a[ok]), w[ok], atol=1e-12)


def test_arm_on_wheel_pin_at_pivot_is_an_error():
    with pytest.raises(ValueError, match="pivot"):
        ref.arm_angle_on_wheel([1.0, 0.0], [0, 0], 1.0, 0.0)


def test_wheel_bad_radius():
    with pytest.raises(ValueError, match="radius"):
        ref.wheel_pin([0, 0], 0.0, 0.0)


# --------------------------------------------------------------------------- re-rooting (notebook 01's tool)


def test_rerooted_arm_keeps_its_tip_planted():
    arm = planar_arm([0.5, 0.4, 0.3])
    planted = reroot(arm, "tip")
    rest_tip = joint_positions(arm, arm.zero_pose())[-1]
    for a in RNG.uniform(-1, 1, size=(5, arm.n_dofs)):
        P = joint_positions(planted, a)
        np.testing.assert_allclose(P[0], rest_tip)
    assert reroot(leg(), "foot").names[0] == "foot"
