"""Skeletons, forward kinematics, the matrix stack and the built-in skeletons.

Oracles: scipy's Rotation for joint rotations, hand-derived poses, explicit
per-frame recursion, and invariants (bone lengths, batching, re-rooting at rest).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from artanim_ref import skeletons
from artanim_ref.skeleton import (
    MatrixStack,
    Skeleton,
    bone_length_violation,
    count_dofs,
    forward_kinematics,
    joint_positions,
    joint_rotation,
    local_transforms,
    reroot,
    sensor_position,
    world_transforms,
)

RNG = np.random.default_rng(1234)


def _rigid(rng, shape=()):
    R = Rotation.random(int(np.prod(shape)) or 1, random_state=rng).as_matrix().reshape(shape + (3, 3))
    T = np.zeros(shape + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = rng.normal(size=shape + (3,))
    T[..., 3, 3] = 1
    return T


# --- Skeleton validation and round trip ------------------------------------

def test_properties_and_slices():
    s = Skeleton(["a", "b", "c", "d"], [-1, 0, 1, 1], np.zeros((4, 3)), ["xyz", "", "x", "xz"])
    assert (s.n_joints, s.n_dofs) == (4, 6)
    assert s.dof_slices == (slice(0, 3), slice(3, 3), slice(3, 4), slice(4, 6))
    assert s.children("b") == [2, 3]
    assert [lv.tolist() for lv in s.levels] == [[0], [1], [2, 3]]


@pytest.mark.parametrize("kwargs, message", [
    (dict(parents=[0, 0]), "parent -1"),
    (dict(parents=[-1, 1]), "parents\\[1\\]"),
    (dict(parents=[-1, -1]), "parents\\[1\\]"),
    (dict(parents=[-1]), "2 joints"),
    (dict(offsets=np.zeros((2, 2))), "offsets"),
    (dict(offsets=[[0, 0, 0], [np.nan, 0, 0]]), "NaN"),
    (dict(dofs=["xx", ""]), "twice in a row"),
    (dict(dofs=["xw", ""]), "'w'"),
    (dict(dofs=["xyzx", ""]), "more than 3"),
    (dict(dofs=["x"]), "2 axis strings"),
    (dict(names=["a", "a"]), "unique"),
])
def test_invalid_skeletons_raise(kwargs, message):
    args = dict(names=["a", "b"], parents=[-1, 0], offsets=np.zeros((2, 3)), dofs=["x", ""])
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        Skeleton(**args)


def test_repeated_letter_allowed_when_not_consecutive():
    Skeleton(["a"], [-1], [[0, 0, 0]], ["xyx"])


def test_dict_round_trip_through_json():
    s = skeletons.humanoid()
    d = json.loads(json.dumps(s.to_dict()))
    assert Skeleton.from_dict(d) == s
    with pytest.raises(ValueError, match="missing"):
        Skeleton.from_dict({"names": ["a"]})


def test_unknown_joint_name():
    with pytest.raises(ValueError, match="no joint named"):
        skeletons.leg().index("elbow")


# --- joint rotations --------------------------------------------------------

@pytest.mark.parametrize("dofs", ["x", "y", "z", "xz", "yz", "zx", "xyz", "zyx", "xyx", "yzy"])
def test_joint_rotation_is_intrinsic_product(dofs):
    a = RNG.uniform(-np.pi, np.pi, size=(5, len(dofs)))
    expected = Rotation.from_euler(dofs.upper(), a).as_matrix()  # uppercase = intrinsic
    np.testing.assert_allclose(joint_rotation(dofs, a), expected, atol=1e-12)


def test_joint_rotation_fixed_is_identity():
    np.testing.assert_array_equal(joint_rotation("", np.zeros((2, 0))), np.broadcast_to(np.eye(3), (2, 3, 3)))


def test_three_dof_matches_euler_to_matrix():
    ref = pytest.importorskip("artanim_ref")
    if not hasattr(ref, "euler_to_matrix"):
        pytest.skip("euler_to_matrix not available yet")
    a = RNG.uniform(-3, 3, size=(4, 3))
    np.testing.assert_allclose(joint_rotation("zxy", a), ref.euler_to_matrix(a, "zxy"), atol=1e-12)


# --- forward kinematics -----------------------------------------------------

def _fk_recursive(skel, angles, root_translation=None):
    """Independent oracle: one frame, recursion from the root, scipy rotations."""
    W = [None] * skel.n_joints
    for j in range(skel.n_joints):
        L = np.eye(4)
        L[:3, 3] = skel.offsets[j]
        if j == 0 and root_translation is not None:
            L[:3, 3] += root_translation
        if skel.dofs[j]:
            L[:3, :3] = Rotation.from_euler(skel.dofs[j].upper(), angles[skel.dof_slices[j]]).as_matrix()
        W[j] = L if j == 0 else W[skel.parents[j]] @ L
    return np.array(W)


def test_two_link_arm_by_hand():
    arm = skeletons.planar_arm([1.0, 1.0])
    P = joint_positions(arm, [np.pi / 2, -np.pi / 2])
    np.testing.assert_allclose(P, [[0, 0, 0], [0, 1, 0], [1, 1, 0]], atol=1e-12)
    folded = joint_positions(arm, [0.0, np.pi])
    np.testing.assert_allclose(folded[-1], [0, 0, 0], atol=1e-12)


def test_leg_knee_bend_by_hand():
    leg = skeletons.leg()
    a = np.zeros(9)
    a[6] = np.pi / 2   # knee flexes about x: the shin, along -y, turns to -z
    P = joint_positions(leg, a, root_translation=[0, 1, 0])
    knee = np.array([0.09, 1 - 0.06 - 0.42, 0])
    np.testing.assert_allclose(P[2], knee, atol=1e-12)
    np.testing.assert_allclose(P[3], knee + [0, 0, -0.41], atol=1e-12)


@pytest.mark.parametrize("make", [skeletons.humanoid, skeletons.leg, lambda: skeletons.planar_arm([1, 2, 3])])
def test_fk_matches_recursion(make):
    skel = make()
    a = RNG.uniform(-np.pi, np.pi, size=(6, skel.n_dofs))
    t = RNG.normal(size=(6, 3))
    W = forward_kinematics(skel, a, t)
    for f in range(6):
        np.testing.assert_allclose(W[f], _fk_recursive(skel, a[f], t[f]), atol=1e-12)


def test_fk_batches_over_leading_dims_and_broadcasts_root():
    skel = skeletons.humanoid()
    a = RNG.uniform(-3, 3, size=(2, 3, skel.n_dofs))
    t = RNG.normal(size=(3,))
    W = forward_kinematics(skel, a, t)
    assert W.shape == (2, 3, skel.n_joints, 4, 4)
    np.testing.assert_allclose(W[1, 2], _fk_recursive(skel, a[1, 2], t), atol=1e-12)
    W2 = forward_kinematics(skel, a[0, 0], RNG.normal(size=(4, 3)))
    assert W2.shape == (4, skel.n_joints, 4, 4)


def test_root_only_skeleton():
    s = Skeleton(["root"], [-1], [[1, 2, 3]], ["z"])
    W = forward_kinematics(s, [[np.pi / 2]])
    np.testing.assert_allclose(W[0, 0, :3, 3], [1, 2, 3])
    np.testing.assert_allclose(W[0, 0, :3, :3], Rotation.from_euler("z", np.pi / 2).as_matrix(), atol=1e-12)


def test_bones_keep_their_lengths():
    skel = skeletons.humanoid()
    P = joint_positions(skel, RNG.uniform(-3, 3, size=(20, skel.n_dofs)), RNG.normal(size=(20, 3)))
    lengths = np.linalg.norm(P[:, 1:] - P[:, skel.parents[1:]], axis=-1)
    np.testing.assert_allclose(lengths, np.broadcast_to(np.linalg.norm(skel.offsets[1:], axis=-1), lengths.shape))
    np.testing.assert_allclose(bone_length_violation(P, skel.parents, skel.offsets), 0, atol=1e-12)


def test_bad_angles_shape():
    with pytest.raises(ValueError, match="angles"):
        forward_kinematics(skeletons.leg(), np.zeros(8))


def test_world_transforms_matches_loop_on_random_trees():
    for J in (1, 2, 7, 30):
        parents = [-1] + [int(RNG.integers(0, j)) for j in range(1, J)]
        L = _rigid(RNG, (3, J))
        W = world_transforms(parents, L)
        for f in range(3):
            expect = []
            for j in range(J):
                expect.append(L[f, j] if j == 0 else expect[parents[j]] @ L[f, j])
            np.testing.assert_allclose(W[f], np.array(expect), atol=1e-12)


def test_world_transforms_of_local_transforms_is_fk():
    skel = skeletons.humanoid()
    a = RNG.uniform(-3, 3, size=(4, skel.n_dofs))
    np.testing.assert_allclose(world_transforms(skel.parents, local_transforms(skel, a)),
                               forward_kinematics(skel, a), atol=1e-12)


def test_world_transforms_rejects_bad_input():
    with pytest.raises(ValueError, match="one transform per joint"):
        world_transforms([-1, 0], np.broadcast_to(np.eye(4), (3, 4, 4)))
    with pytest.raises(ValueError, match="parents"):
        world_transforms([-1, 2, 0], np.broadcast_to(np.eye(4), (3, 4, 4)))


def test_sensor_position_is_the_slides_product():
    """v_w = T(h) R(h) TR(t) TR(c) TR(f) v_s, written out with scipy rotations."""
    a = RNG.uniform(-2, 2, size=9)
    hip = RNG.normal(size=3)
    o = skeletons.LEG_OFFSETS

    def T(t):
        M = np.eye(4)
        M[:3, 3] = t
        return M

    def R(seq, ang):
        M = np.eye(4)
        M[:3, :3] = Rotation.from_euler(seq, ang).as_matrix()
        return M

    M = T(hip) @ R("XYZ", a[0:3]) @ T(o[0]) @ R("XYZ", a[3:6]) @ T(o[1]) @ R("X", a[6:7]) @ T(o[2]) @ R("XZ", a[7:9])
    expected = (M @ np.append(skeletons.LEG_SENSOR, 1))[:3]
    got = skeletons.leg_sensor_position(hip, a, o, skeletons.LEG_SENSOR)
    np.testing.assert_allclose(got, expected, atol=1e-12)
    np.testing.assert_allclose(sensor_position(skeletons.leg(), a, "foot", skeletons.LEG_SENSOR, hip), expected,
                               atol=1e-12)


def test_planar_fk_cumulative_angles():
    lengths = np.array([0.5, 0.4, 0.3, 0.2])
    a = RNG.uniform(-3, 3, size=(5, 4))
    cum = np.cumsum(a, axis=-1)
    steps = lengths * np.stack([np.cos(cum), np.sin(cum)], axis=-1).transpose(0, 2, 1)
    expected = np.concatenate([np.zeros((5, 1, 2)), np.cumsum(steps.transpose(0, 2, 1), axis=1)], axis=1)
    np.testing.assert_allclose(skeletons.planar_fk(lengths, a), expected, atol=1e-12)


# --- the matrix stack -------------------------------------------------------

def test_matrix_stack_draws_the_humanoid_like_fk():
    skel = skeletons.humanoid()
    a = RNG.uniform(-3, 3, size=skel.n_dofs)
    stack = MatrixStack()
    found = {}

    def draw(j):
        with stack.pushed():
            stack.translate(skel.offsets[j])
            for axis, angle in zip(skel.dofs[j], a[skel.dof_slices[j]], strict=True):
                stack.rotate(axis, angle)
            found[j] = stack.top
            for c in skel.children(j):
                draw(c)

    draw(0)
    assert len(stack) == 1
    np.testing.assert_allclose(np.array([found[j] for j in range(skel.n_joints)]),
                               forward_kinematics(skel, a), atol=1e-12)


def test_matrix_stack_pop_and_axis_vector():
    s = MatrixStack()
    with pytest.raises(ValueError, match="matching push"):
        s.pop()
    s.rotate([0, 0, 2.0], np.pi / 2)
    np.testing.assert_allclose(s.point([1, 0, 0]), [0, 1, 0], atol=1e-12)


# --- representations --------------------------------------------------------

def test_count_dofs():
    assert count_dofs(["xyz"]) == (6, 6, 0)
    assert count_dofs(["xyz"], root_translation=False) == (3, 6, 3)
    h, e, c = count_dofs(skeletons.humanoid().dofs)
    assert (h, e, c) == (3 + 36, 6 * 21, 6 * 21 - 39)
    assert count_dofs(["z", "z", ""]) == (5, 18, 13)


def test_bone_length_violation_signed():
    parents = [-1, 0]
    offsets = [[0, 0, 0], [1, 0, 0]]
    e = bone_length_violation([[[0, 0, 0], [0, 2, 0]], [[0, 0, 0], [0.5, 0, 0]]], parents, offsets)
    np.testing.assert_allclose(e, [[0, 1], [0, -0.5]])


def test_interpolating_positions_breaks_bones():
    arm = skeletons.planar_arm([1.0, 1.0])
    p0, p1 = joint_positions(arm, [0.0, 0.0]), joint_positions(arm, [np.pi, 0.0])
    mid = 0.5 * (p0 + p1)
    assert bone_length_violation(mid, arm.parents, arm.offsets)[1] == pytest.approx(-1.0)


# --- re-rooting -------------------------------------------------------------

def test_reroot_keeps_rest_pose_and_plants_the_new_root():
    skel = skeletons.humanoid()
    new = reroot(skel, "l_toe")
    assert new.names[0] == "l_toe" and sorted(new.names) == sorted(skel.names)
    rest_old = joint_positions(skel, skel.zero_pose())
    rest_new = joint_positions(new, new.zero_pose())
    for i, name in enumerate(new.names):
        np.testing.assert_allclose(rest_new[i], rest_old[skel.index(name)], atol=1e-12)
    a = RNG.uniform(-1, 1, size=(5, new.n_dofs))
    P = joint_positions(new, a)
    np.testing.assert_allclose(P[:, 0], np.broadcast_to(rest_old[skel.index("l_toe")], (5, 3)))
    assert np.abs(bone_length_violation(P, new.parents, new.offsets)).max() < 1e-12


def test_humanoid_shape():
    h = skeletons.humanoid()
    P = joint_positions(h, h.zero_pose())
    assert 19 <= h.n_joints <= 22
    assert P[:, 1].min() > -1e-9 and 1.5 < P[:, 1].max() < 1.9       # stands on y = 0, y up
    assert P[h.index("l_hand"), 0] > 0 > P[h.index("r_hand"), 0]  # +x is the left
    assert P[h.index("l_toe"), 2] > P[h.index("l_ankle"), 2]       # faces +z


def test_signed_bend_of_a_planar_arm_is_the_relative_angle():
    from artanim_ref.skeleton import signed_bend
    from artanim_ref.skeletons import planar_arm

    arm = planar_arm([1.0, 0.5, 0.25])
    angles = np.radians([[10.0, 30.0, -50.0], [0.0, -170.0, 0.0], [90.0, 0.0, 0.0]])
    bends = signed_bend(arm, angles, (0, 1, 2), axis=(0, 0, 2))
    np.testing.assert_allclose(np.degrees(bends), [30.0, -170.0, 0.0], atol=1e-9)
    with pytest.raises(ValueError, match="3 joints"):
        signed_bend(arm, angles, (0, 1))
    with pytest.raises(ValueError, match="non-zero"):
        signed_bend(arm, angles, (0, 1, 2), axis=(0, 0, 0))


def test_rerooted_knee_bends_the_other_way_for_the_same_angle():
    from artanim_ref.skeleton import reroot, signed_bend
    from artanim_ref.skeletons import leg

    # rooted at the hip, Rx(120°) turns the shin (along -y) to (0, 0.5, -0.87): +120° about x
    rooted = leg()
    planted = reroot(rooted, "foot")
    knee = ("thigh", "calf", "foot")

    def pose(skel, degrees):
        a = np.zeros(skel.n_dofs)
        a[skel.dof_slices[skel.index("calf")].start] = np.radians(degrees)
        return a

    assert np.degrees(signed_bend(rooted, pose(rooted, 120), knee)) == pytest.approx(120.0)
    assert np.degrees(signed_bend(planted, pose(planted, 120), knee)) == pytest.approx(-120.0)
    assert np.degrees(signed_bend(planted, pose(planted, -120), knee)) == pytest.approx(120.0)
