"""Joint limits against independent oracles.

Oracles: scipy's Rotation (rotation vectors, matrices), hand-derived cases
(pure twist, pure swing, half turns), and properties (results within the
limits, unchanged inside them, swing ⊗ twist rebuilt, the bone's direction).
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import artanim_ref as ref

X, Y, Z = np.eye(3)


def scipy_quat(rotvec):
    """(w, x, y, z) of a rotation vector, from scipy's (x, y, z, w)."""
    x, y, z, w = Rotation.from_rotvec(rotvec).as_quat().T
    return np.stack([w, x, y, z], axis=-1)


def scipy_matrix(q):
    q = np.asarray(q)
    return Rotation.from_quat(np.roll(q, -1, axis=-1)).as_matrix()


def random_axes(rng, n):
    a = rng.normal(size=(n, 3))
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def perpendicular(axes, rng):
    """Unit vectors perpendicular to each axis."""
    p = np.cross(axes, rng.normal(size=axes.shape))
    return p / np.linalg.norm(p, axis=-1, keepdims=True)


def bone_angle(q, axis):
    """Angle between the bone axis and the rotated bone, from scipy's matrix."""
    bone = np.einsum("...ij,...j->...i", scipy_matrix(q), axis)
    return np.arccos(np.clip(np.einsum("...i,...i->...", bone, axis), -1, 1))


def built(rng, n, swing_max=np.pi, twist_max=np.pi):
    """q = swing ⊗ twist with known swing and twist angles (scipy rotation vectors)."""
    axes = random_axes(rng, n)
    perp = perpendicular(axes, rng)
    s_angle = rng.uniform(0, swing_max, n)
    t_angle = rng.uniform(-twist_max, twist_max, n)
    swing = scipy_quat(perp * s_angle[:, None])
    twist = scipy_quat(axes * t_angle[:, None])
    return ref.quat_mul(swing, twist), axes, s_angle, t_angle


def same_rotation(p, q, atol=1e-9):
    d = np.minimum(np.abs(p - q).max(axis=-1), np.abs(p + q).max(axis=-1))
    return np.all(d < atol)


# --------------------------------------------------------------------------- angles


def test_pure_twist_has_no_swing_and_its_signed_angle():
    for angle in [0.0, 0.3, -1.2, 3.0, -3.0]:
        q = scipy_quat(X * angle)
        assert ref.swing_angle(q, X) == pytest.approx(0.0, abs=1e-12)
        assert ref.twist_angle(q, X) == pytest.approx(angle)


def test_pure_swing_has_no_twist_and_its_angle():
    for axis in [Y, Z, (Y + Z) / np.sqrt(2)]:
        for angle in [0.2, 1.5, 3.1]:
            q = scipy_quat(axis * angle)
            assert ref.twist_angle(q, X) == pytest.approx(0.0, abs=1e-12)
            assert ref.swing_angle(q, X) == pytest.approx(angle)


def test_half_turns():
    # twist of 180° about x: +π (the interval is (-π, π]), from q and -q alike
    q = np.array([0.0, 1.0, 0.0, 0.0])
    assert ref.twist_angle(q, X) == pytest.approx(np.pi)
    assert ref.twist_angle(-q, X) == pytest.approx(np.pi)
    # swing of 180° about y: bone reversed, twist undefined, reported as 0
    q = np.array([0.0, 0.0, 1.0, 0.0])
    assert ref.swing_angle(q, X) == pytest.approx(np.pi)
    assert ref.twist_angle(q, X) == 0.0


def test_angles_of_built_rotations_match_scipy():
    rng = np.random.default_rng(1)
    q, axes, s_angle, t_angle = built(rng, 200, swing_max=3.0)
    np.testing.assert_allclose(ref.swing_angle(q, axes), s_angle, atol=1e-9)
    np.testing.assert_allclose(ref.twist_angle(q, axes), t_angle, atol=1e-9)
    np.testing.assert_allclose(ref.swing_angle(q, axes), bone_angle(q, axes), atol=1e-6)
    # q and -q are the same rotation, with the same angles
    np.testing.assert_allclose(ref.twist_angle(-q, axes), t_angle, atol=1e-9)
    np.testing.assert_allclose(ref.swing_angle(-q, axes), s_angle, atol=1e-9)


def test_slide_formulas_hold_for_the_full_quaternion():
    rng = np.random.default_rng(2)
    n = 100
    axes = np.tile(X, (n, 1))
    s_angle, t_angle = rng.uniform(0, 3.0, n), rng.uniform(-3.0, 3.0, n)
    q = ref.quat_mul(scipy_quat(perpendicular(axes, rng) * s_angle[:, None]), scipy_quat(axes * t_angle[:, None]))
    # cone: (1 - cos θs)/2 = qy² + qz²; twist: tan(θt/2) = qx/qw
    np.testing.assert_allclose((1 - np.cos(s_angle)) / 2, q[:, 2] ** 2 + q[:, 3] ** 2, atol=1e-12)
    np.testing.assert_allclose(np.tan(t_angle / 2), q[:, 1] / q[:, 0], rtol=1e-8)


def test_twist_does_not_depend_on_the_normalization():
    q = 3.0 * scipy_quat(np.array([0.4, -0.2, 0.9]))
    assert ref.twist_angle(q, [2, 0, 0]) == pytest.approx(ref.twist_angle(q / 3, X))


# --------------------------------------------------------------------------- clamping


def test_clamp_cone_limits_swing_and_keeps_twist():
    rng = np.random.default_rng(3)
    q, axes, s_angle, t_angle = built(rng, 200, swing_max=3.1, twist_max=3.1)
    limit = rng.uniform(0.1, 2.0, 200)
    c = ref.clamp_cone(q, axes, limit)
    np.testing.assert_allclose(bone_angle(c, axes), np.minimum(s_angle, limit), atol=1e-6)
    np.testing.assert_allclose(ref.twist_angle(c, axes), t_angle, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(c, axis=-1), 1.0)


def test_clamp_cone_moves_the_bone_along_its_great_circle():
    # bone x swung 100° about z towards y, cone 30°: the bone ends at 30° in the xy-plane
    q = scipy_quat(Z * np.radians(100))
    c = ref.clamp_cone(q, X, np.radians(30))
    bone = scipy_matrix(c) @ X
    np.testing.assert_allclose(bone, [np.cos(np.radians(30)), np.sin(np.radians(30)), 0], atol=1e-12)


def test_clamp_inside_returns_the_input():
    rng = np.random.default_rng(4)
    q, axes, _, _ = built(rng, 50, swing_max=0.5, twist_max=0.5)
    q = -q  # the sign is kept too
    np.testing.assert_allclose(ref.clamp_cone(q, axes, 0.6), q, atol=1e-15)
    np.testing.assert_allclose(ref.clamp_twist(q, axes, -0.6, 0.6), q, atol=1e-15)
    np.testing.assert_allclose(ref.clamp_joint(q, axes, 0.6, [-0.6, 0.6]), q, atol=1e-15)


def test_clamp_twist_limits_twist_and_keeps_swing():
    rng = np.random.default_rng(5)
    q, axes, s_angle, t_angle = built(rng, 200, swing_max=3.0, twist_max=3.1)
    lo, hi = -0.4, 1.1
    c = ref.clamp_twist(q, axes, lo, hi)
    np.testing.assert_allclose(ref.twist_angle(c, axes), nearer_limit_by_scipy(t_angle, axes, lo, hi), atol=1e-9)
    np.testing.assert_allclose(ref.swing_angle(c, axes), s_angle, atol=1e-9)
    # the swing quaternion itself is kept: the bone points the same way
    np.testing.assert_allclose(np.einsum("nij,nj->ni", scipy_matrix(c), axes),
                               np.einsum("nij,nj->ni", scipy_matrix(q), axes), atol=1e-9)


def nearer_limit_by_scipy(t_angle, axes, lo, hi):
    """Inside [lo, hi] the twist itself, else the limit whose twist rotation is the smaller turn away (scipy)."""
    turn = [(Rotation.from_rotvec(axes * limit) * Rotation.from_rotvec(axes * t_angle[:, None]).inv()).magnitude()
            for limit in (lo, hi)]
    return np.where((t_angle >= lo) & (t_angle <= hi), t_angle, np.where(turn[0] < turn[1], lo, hi))


def test_clamp_twist_goes_to_the_nearer_limit_on_the_circle():
    # twist -170° with range [-30°, 90°]: 90° is 100° away (through ±180°), -30° is 140° away
    deg = np.pi / 180
    q = ref.quat_mul(scipy_quat(Z * 0.4), scipy_quat(X * (-170 * deg)))
    c = ref.clamp_twist(q, X, -30 * deg, 90 * deg)
    assert abs(ref.twist_angle(c, X) - 90 * deg) < 1e-12
    assert same_rotation(c, ref.quat_mul(scipy_quat(Z * 0.4), scipy_quat(X * (90 * deg))))
    # and -100° in the same range is nearer -30° (70°) than 90° (170°)
    q = scipy_quat(X * (-100 * deg))
    assert abs(ref.twist_angle(ref.clamp_twist(q, X, -30 * deg, 90 * deg), X) + 30 * deg) < 1e-12


def test_clamp_twist_hand_case():
    q = scipy_quat(Y * 0.5)
    q = ref.quat_mul(q, scipy_quat(X * 2.0))
    expected = ref.quat_mul(scipy_quat(Y * 0.5), scipy_quat(X * 1.0))
    assert same_rotation(ref.clamp_twist(q, X, -1.0, 1.0), expected)


def test_clamp_joint_is_cone_then_twist_and_both_hold():
    rng = np.random.default_rng(6)
    q, axes, s_angle, t_angle = built(rng, 100, swing_max=3.0, twist_max=3.0)
    c = ref.clamp_joint(q, axes, 0.8, [-0.5, 0.7])
    assert np.all(ref.swing_angle(c, axes) <= 0.8 + 1e-9)
    np.testing.assert_allclose(ref.twist_angle(c, axes), np.clip(t_angle, -0.5, 0.7), atol=1e-9)
    two_steps = ref.clamp_twist(ref.clamp_cone(q, axes, 0.8), axes, -0.5, 0.7)
    assert same_rotation(c, two_steps)
    # swing ⊗ twist rebuilds the result, the twist about the given axis
    swing, twist = ref.swing_twist(c, axes)
    assert same_rotation(ref.quat_mul(swing, twist), c)
    np.testing.assert_allclose(np.abs(np.einsum("...i,...i->...", swing[:, 1:], axes)), 0, atol=1e-12)


def test_broadcasting():
    rng = np.random.default_rng(7)
    q, _, _, _ = built(rng, 6)
    q = q.reshape(2, 3, 4)
    axes = random_axes(rng, 3)  # broadcasts over the first dimension
    assert ref.swing_angle(q, axes).shape == (2, 3)
    assert ref.twist_angle(q, X).shape == (2, 3)
    assert ref.clamp_cone(q, X, np.array([0.1, 0.2, 0.3])).shape == (2, 3, 4)
    assert ref.clamp_twist(q, axes, -0.1, np.array([0.1, 0.2, 0.3])).shape == (2, 3, 4)
    assert ref.clamp_joint(q, X, 0.5, np.array([[-0.1, 0.1]] * 3)).shape == (2, 3, 4)
    assert ref.cone_limit_violation(q, X, 0.5).shape == (2, 3)
    each = np.stack([ref.clamp_cone(q[i, j], axes[j], 0.4) for i in range(2) for j in range(3)]).reshape(2, 3, 4)
    np.testing.assert_allclose(ref.clamp_cone(q, axes, 0.4), each, atol=1e-14)


def test_cone_limit_violation():
    q = scipy_quat(Z * 1.0)
    assert ref.cone_limit_violation(q, X, 0.3) == pytest.approx(0.7)
    assert ref.cone_limit_violation(q, X, 1.2) == 0.0


def test_clamp_euler_is_a_box():
    angles = np.array([[0.5, -2.0, 3.0], [0.0, 0.1, -0.2]])
    lo, hi = np.array([-1.0, -1.0, -1.0]), np.array([1.0, 0.0, 2.0])
    np.testing.assert_array_equal(ref.clamp_euler(angles, lo, hi), [[0.5, -1.0, 2.0], [0.0, 0.0, -0.2]])


@pytest.mark.parametrize("call", [
    lambda: ref.swing_angle([0, 0, 0, 0], X),
    lambda: ref.twist_angle([1, 0, 0], X),
    lambda: ref.twist_angle([1, 0, 0, 0], [0, 0, 0]),
    lambda: ref.twist_angle([1, 0, np.nan, 0], X),
    lambda: ref.clamp_cone([1, 0, 0, 0], X, -0.1),
    lambda: ref.clamp_cone([1, 0, 0, 0], X, 4.0),
    lambda: ref.clamp_twist([1, 0, 0, 0], X, 0.5, -0.5),
    lambda: ref.clamp_twist([1, 0, 0, 0], X, -4.0, 0.5),
    lambda: ref.clamp_joint([1, 0, 0, 0], X, 0.5, [0.1]),
    lambda: ref.clamp_euler([0, 0, 0], [1, 1, 1], [0, 0, 0]),
    lambda: ref.clamp_euler([0, 0], [0, 0, 0], [1, 1, 1]),
])
def test_bad_input_raises(call):
    with pytest.raises(ValueError):
        call()
