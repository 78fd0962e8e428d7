"""Procedural animation: the clock and the walking bug, against hand-derived cases and identities."""

from __future__ import annotations

import numpy as np
import pytest

import artanim_ref as ref
from artanim_ref.procedural import BUG_HIPS, BUG_LEG_LENGTHS, BUG_SIDE, BUG_TRIPODS

TAU = 2 * np.pi
UP, RIGHT, DOWN, LEFT = [0.0, 1.0], [1.0, 0.0], [0.0, -1.0], [-1.0, 0.0]


def _directions(seconds):
    """Unit directions of the three hands, (..., 3, 2)."""
    return ref.clock_hand_tips(seconds, [1.0, 1.0, 1.0])


def _same_angle(a, b, atol=1e-9):
    d = np.mod(np.asarray(a) - np.asarray(b) + np.pi, TAU) - np.pi
    return np.all(np.abs(d) <= atol)


# --------------------------------------------------------------------------- the clock


@pytest.mark.parametrize("h, m, s, second, minute, hour", [
    (0, 0, 0, UP, UP, UP),                                  # 12:00
    (3, 0, 0, UP, UP, RIGHT),                               # 3:00
    (6, 0, 0, UP, UP, DOWN),                                # 6:00
    (9, 0, 0, UP, UP, LEFT),                                # 9:00
    (0, 15, 0, UP, RIGHT, None),                            # 12:15
    (0, 30, 0, UP, DOWN, None),                             # 12:30
    (0, 0, 45, LEFT, None, None),                           # 12:00:45
    (12, 0, 0, UP, UP, UP),                                 # noon again
])
def test_hands_at_hand_read_times(h, m, s, second, minute, hour):
    d = _directions(ref.clock_seconds(h, m, s))
    np.testing.assert_allclose(d[0], second, atol=1e-12)
    if minute is not None:
        np.testing.assert_allclose(d[1], minute, atol=1e-12)
    if hour is not None:
        np.testing.assert_allclose(d[2], hour, atol=1e-12)


def test_hands_turn_clockwise():
    # A quarter of a turn after 12:00 each hand points right (+x), not left.
    for k, quarter in enumerate([15.0, 15 * 60.0, 3 * 3600.0]):
        np.testing.assert_allclose(_directions(quarter)[k], RIGHT, atol=1e-12)
    # Angles decrease with time: a clockwise turn is negative about +z (right-handed).
    assert np.all(np.diff(ref.clock_angles(np.linspace(0, 100, 11)), axis=0) < 0)


def test_hour_hand_moves_between_hours():
    # At 2:30 the hour hand is half-way between 2 and 3 (75° clockwise from 12), it does not jump.
    d = _directions(ref.clock_seconds(2, 30))[2]
    np.testing.assert_allclose(d, [np.sin(np.radians(75)), np.cos(np.radians(75))], atol=1e-12)


def test_minute_and_hour_hands_coincide_at_12_and_about_1_05_27():
    # They meet every 12/11 hours: 1:05:27.27..., by solving θm = θh + 2πk for k = 1.
    meet = 12 * 3600 / 11
    assert abs(meet - ref.clock_seconds(1, 5, 27.2727)) < 1e-3
    for s in (0.0, meet, 2 * meet):
        a = ref.clock_angles(s)
        assert _same_angle(a[1], a[2])
    a = ref.clock_angles(meet - 60)
    assert not _same_angle(a[1], a[2], atol=1e-3)


def test_turn_ratios():
    s = np.array([0.0, 43200.0])
    turns = -np.diff(ref.clock_angles(s), axis=0)[0] / TAU   # turns in 12 hours
    np.testing.assert_allclose(turns, [720.0, 12.0, 1.0])    # minute hand 12 turns per hour-hand turn


def test_clock_broadcasts_over_times_and_lengths():
    s = np.random.default_rng(0).uniform(-1e5, 1e5, size=(4, 5))
    A = ref.clock_angles(s)
    assert A.shape == (4, 5, 3)
    np.testing.assert_allclose(A[2, 3], ref.clock_angles(s[2, 3]))
    lengths = np.array([[1.0, 2.0, 3.0], [0.5, 0.5, 0.5]])
    P = ref.clock_hand_tips(s[:, :1], lengths)
    assert P.shape == (4, 2, 3, 2)
    np.testing.assert_allclose(np.linalg.norm(P, axis=-1), np.broadcast_to(lengths, (4, 2, 3)))
    tips = ref.clock_hand_tips(s)
    np.testing.assert_allclose(np.linalg.norm(tips, axis=-1), np.broadcast_to(ref.CLOCK_HAND_LENGTHS, (4, 5, 3)))


def test_tips_are_rot_z_of_up():
    s = 12345.6
    R = ref.rot_z(ref.clock_angles(s))
    np.testing.assert_allclose(ref.clock_hand_tips(s, [1, 1, 1]), R[:, :2, 1], atol=1e-12)


@pytest.mark.parametrize("bad", [np.nan, np.inf, "noon", [1, [2, 3]]])
def test_clock_rejects_bad_times(bad):
    with pytest.raises(ValueError):
        ref.clock_angles(bad)


def test_clock_rejects_bad_lengths():
    with pytest.raises(ValueError):
        ref.clock_hand_tips(0.0, [1.0, 2.0])


# --------------------------------------------------------------------------- the gait


def test_one_tripod_on_the_ground_at_every_phase():
    phase = np.linspace(-TAU, 2 * TAU, 997)
    stance = ref.bug_stance(phase)
    a, b = (list(t) for t in BUG_TRIPODS)
    assert np.all(stance[:, a] == stance[:, [a[0]]])          # a tripod moves together
    assert np.all(stance[:, b] == ~stance[:, [a[0]]])         # and the other is in the air
    assert np.all(stance.sum(axis=-1) == 3)


def test_tripods_contain_both_sides_and_alternate_along_each_side():
    for tripod in BUG_TRIPODS:
        assert sorted(BUG_SIDE[list(tripod)]) in ([-1, 1, 1], [-1, -1, 1])
    s = ref.bug_stance(0.3)
    assert s[0] != s[1] != s[2] and s[3] != s[4] != s[5] and s[0] != s[3]


def test_gait_is_periodic_and_the_tripods_are_mirror_images_half_a_cycle_apart():
    phi = np.random.default_rng(1).uniform(-10, 10, size=50)
    A = ref.bug_leg_angles(phi)
    np.testing.assert_allclose(ref.bug_leg_angles(phi + TAU), A, atol=1e-9)
    # Right leg i + 3 at φ + π is the mirror image (θ -> -θ about z) of left leg i at φ.
    np.testing.assert_allclose(ref.bug_leg_angles(phi + np.pi)[:, 3:], -A[:, :3], atol=1e-9)
    _, legs = ref.bug_pose(phi)
    _, legs_half = ref.bug_pose(phi + np.pi)
    mirror = np.array([1.0, -1.0, 1.0])
    np.testing.assert_allclose(legs_half[:, 3:], legs[:, :3] * mirror, atol=1e-9)


def test_stance_feet_sweep_backwards_and_swing_feet_are_folded():
    phi = np.linspace(0, TAU, 721)
    _, legs = ref.bug_pose(phi)
    vx = np.gradient(legs[:, :, 2, 0], phi, axis=0)      # body-frame foot speed along x (body fixed at 0)
    u = ref.bug_leg_phase(phi)
    inside_stance = (u > 0.01) & (u < 0.49)
    assert np.all(vx[inside_stance] < 0)
    # Mid-stance (u = 1/4) and mid-swing (u = 3/4) both have ψ = 0; in the air the foot is tucked in.
    _, mid = ref.bug_pose(np.array([np.pi / 2, 3 * np.pi / 2]))
    reach = np.linalg.norm(mid[:, :, 2] - mid[:, :, 0], axis=-1)
    a = list(BUG_TRIPODS[0])
    assert np.all(reach[1, a] < reach[0, a] - 0.01)


def test_angles_are_continuous_over_the_cycle():
    phi = np.linspace(0, 2 * TAU, 4001)
    A = ref.bug_leg_angles(phi)
    assert np.abs(np.diff(A, axis=0)).max() < 0.01


def test_mid_stance_is_the_rest_direction():
    # u = 1/4: ψ = 0 and no fold, so θ1 = rest yaw and θ2 = ±knee.
    A = ref.bug_leg_angles(np.pi / 2, knee=0.4)
    np.testing.assert_allclose(A[[0, 4, 2], 0], ref.BUG_REST_YAW[[0, 4, 2]], atol=1e-12)
    np.testing.assert_allclose(np.abs(A[[0, 4, 2], 1]), 0.4, atol=1e-12)


def test_gait_rejects_bad_input():
    with pytest.raises(ValueError):
        ref.bug_leg_angles(np.nan)
    with pytest.raises(ValueError):
        ref.bug_leg_angles(0.0, amplitude=[0.1, 0.2])
    with pytest.raises(ValueError):
        ref.bug_pose(0.0, position=[1.0, 2.0])


# --------------------------------------------------------------------------- the geometry


def _leg_skeleton(lengths):
    return ref.Skeleton(["hip", "knee", "foot"], [-1, 0, 1],
                        [[0, 0, 0], [lengths[0], 0, 0], [lengths[1], 0, 0]], ["z", "z", ""])


def test_leg_points_hand_cases():
    np.testing.assert_allclose(ref.bug_leg_points(0.0, 0.0, [1.0, 2.0]), [[0, 0, 0], [1, 0, 0], [3, 0, 0]])
    np.testing.assert_allclose(ref.bug_leg_points(np.pi / 2, np.pi / 2, [1.0, 2.0]),
                               [[0, 0, 0], [0, 1, 0], [-2, 1, 0]], atol=1e-12)
    np.testing.assert_allclose(ref.bug_leg_points(0.0, np.pi, [1.0, 1.0])[2], [0, 0, 0], atol=1e-12)


def test_leg_points_equal_forward_kinematics_and_broadcast():
    rng = np.random.default_rng(2)
    t1, t2 = rng.uniform(-np.pi, np.pi, size=(2, 7, 3))
    lengths = [0.3, 0.8]
    P = ref.bug_leg_points(t1, t2, lengths)
    assert P.shape == (7, 3, 3, 3)
    fk = ref.joint_positions(_leg_skeleton(lengths), np.stack([t1, t2], axis=-1))
    np.testing.assert_allclose(P, fk, atol=1e-12)
    assert ref.bug_leg_points(t1[:, :1], 0.2, lengths).shape == (7, 1, 3, 3)


def test_leg_points_reject_bad_input():
    with pytest.raises(ValueError):
        ref.bug_leg_points(0.0, 0.0, [1.0, 2.0, 3.0])
    with pytest.raises(ValueError):
        ref.bug_leg_points([0.0, 1.0], [0.0, 1.0, 2.0])
    with pytest.raises(ValueError):
        ref.bug_leg_points(np.inf, 0.0)


def test_bug_pose_is_translate_hip_then_the_leg_chain():
    rng = np.random.default_rng(3)
    phi = rng.uniform(-5, 5, size=4)
    pos = rng.normal(size=(4, 3))
    body, legs = ref.bug_pose(phi, pos)
    np.testing.assert_allclose(body, pos)
    A = ref.bug_leg_angles(phi)
    for i in range(6):
        skel = ref.Skeleton(["hip", "knee", "foot"], [-1, 0, 1],
                            [BUG_HIPS[i], [BUG_LEG_LENGTHS[0], 0, 0], [BUG_LEG_LENGTHS[1], 0, 0]], ["z", "z", ""])
        np.testing.assert_allclose(legs[:, i], ref.joint_positions(skel, A[:, i], pos), atol=1e-12)


def test_bug_pose_leaves_segment_lengths_and_the_stack_alone():
    body, legs = ref.bug_pose(np.linspace(0, TAU, 9), [0.0, 0.0, 0.5])
    np.testing.assert_allclose(np.linalg.norm(np.diff(legs, axis=-2), axis=-1),
                               np.broadcast_to(BUG_LEG_LENGTHS, (9, 6, 2)), atol=1e-12)
    np.testing.assert_allclose(legs[..., 2], 0.5)               # planar legs at the body's height
    assert body.shape == (9, 3) and legs.shape == (9, 6, 3, 3)


def test_bug_pose_takes_given_angles_and_broadcasts():
    A = np.zeros((6, 2))
    _, legs = ref.bug_pose(np.zeros((2, 3)), [1.0, 0.0, 0.0], angles=A)
    assert legs.shape == (2, 3, 6, 3, 3)
    np.testing.assert_allclose(legs[1, 2, :, 2], BUG_HIPS + [1.0 + BUG_LEG_LENGTHS.sum(), 0, 0])


def test_draw_bug_is_bug_pose_and_pops_every_push():
    from artanim_ref.skeleton import MatrixStack
    stack = MatrixStack()
    angles = ref.bug_leg_angles(1.3)
    body, legs = ref.draw_bug(angles, [0.3, -0.1, 0.2], stack)
    ref_body, ref_legs = ref.bug_pose(1.3, [0.3, -0.1, 0.2])
    assert len(stack) == 1
    np.testing.assert_allclose(body, ref_body, atol=1e-15)
    np.testing.assert_allclose(legs, ref_legs, atol=1e-15)


def test_draw_bug_hand_case_and_bad_input():
    # leg 3 (right front, hip (0.45, -0.15)) turned 90° at the hip and 90° at the knee: knee straight up from
    # the hip, foot to the left of the knee
    angles = np.zeros((6, 2))
    angles[3] = [np.pi / 2, np.pi / 2]
    _, legs = ref.draw_bug(angles, [0.0, 0.0, 0.0])
    np.testing.assert_allclose(legs[3], [[0.45, -0.15, 0], [0.45, 0.25, 0], [0.0, 0.25, 0]], atol=1e-12)
    with pytest.raises(ValueError, match="leg_angles"):
        ref.draw_bug(np.zeros((5, 2)), [0, 0, 0])
