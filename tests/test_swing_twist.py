"""swing_twist: q = swing ⊗ twist, twist about the given axis, swing about an axis perpendicular to it."""

import numpy as np
import pytest
from rotation_helpers import (
    COORDINATE_AXES,
    assert_close,
    hamilton,
    random_axes,
    random_quats,
    random_unit_quats,
)

import artanim_ref as ref
from artanim_ref.testing import assert_same_rotation


def _perpendicular(axis, rng):
    """A random unit vector perpendicular to each axis."""
    v = np.cross(axis, rng.normal(size=axis.shape))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _check_decomposition(q, axis, swing, twist, atol=1e-13):
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    axis = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    assert_same_rotation(hamilton(swing, twist), q, atol=atol)
    assert_close(np.linalg.norm(swing, axis=-1), 1.0, atol=1e-14, what="|swing|")
    assert_close(np.linalg.norm(twist, axis=-1), 1.0, atol=1e-14, what="|twist|")
    # twist's vector part is parallel to the axis; swing's is perpendicular to it.
    assert_close(np.cross(twist[..., 1:], axis), 0.0, atol=atol, what="twist x axis")
    assert_close(np.sum(swing[..., 1:] * axis, axis=-1), 0.0, atol=atol, what="swing . axis")


def test_swing_twist_random(rng):
    q, axis = random_quats(rng, 300), random_axes(rng, 300) * rng.uniform(0.5, 3, (300, 1))
    swing, twist = ref.swing_twist(q, axis)
    _check_decomposition(q, axis, swing, twist)


def test_swing_twist_recovers_its_factors(rng):
    axis = random_axes(rng, 100)
    twist = ref.axis_angle_to_quat(axis, rng.uniform(-np.pi, np.pi, 100))
    swing = ref.axis_angle_to_quat(_perpendicular(axis, rng), rng.uniform(-np.pi * 0.99, np.pi * 0.99, 100))
    s, t = ref.swing_twist(hamilton(swing, twist), axis)
    assert_same_rotation(t, twist, atol=1e-12)
    assert_same_rotation(s, swing, atol=1e-12)


def test_swing_twist_hand_case_about_z():
    # q = Rx(0.4) ⊗ Rz(1.1): the twist about z is Rz(1.1), the swing Rx(0.4).
    sx = np.array([np.cos(0.2), np.sin(0.2), 0, 0])
    tz = np.array([np.cos(0.55), 0, 0, np.sin(0.55)])
    s, t = ref.swing_twist(hamilton(sx, tz), [0.0, 0.0, 1.0])
    assert_same_rotation(t, tz, atol=1e-15 * 4)
    assert_same_rotation(s, sx, atol=1e-15 * 4)


def test_pure_twist_has_identity_swing(rng):
    axis = random_axes(rng, 20)
    q = ref.axis_angle_to_quat(axis, rng.uniform(-3, 3, 20))
    s, t = ref.swing_twist(q, axis)
    assert_same_rotation(s, np.broadcast_to([1.0, 0, 0, 0], s.shape), atol=1e-15 * 4)
    assert_same_rotation(t, q, atol=1e-15 * 4)


def test_pure_swing_has_identity_twist(rng):
    axis = random_axes(rng, 20)
    q = ref.axis_angle_to_quat(_perpendicular(axis, rng), rng.uniform(-3, 3, 20))
    s, t = ref.swing_twist(q, axis)
    assert_same_rotation(t, np.broadcast_to([1.0, 0, 0, 0], t.shape), atol=1e-14)
    assert_same_rotation(s, q, atol=1e-14)


@pytest.mark.parametrize("axis", COORDINATE_AXES, ids="xyz")
def test_half_turn_perpendicular_to_axis_is_all_swing(axis):
    """180° about an axis perpendicular to the twist axis: the twist is undefined; the identity is used."""
    other = np.roll(axis, 1)
    q = np.concatenate([[0.0], other])
    s, t = ref.swing_twist(q, axis)
    assert np.all(np.isfinite(s)) and np.all(np.isfinite(t))
    np.testing.assert_array_equal(t, [1.0, 0, 0, 0])
    assert_same_rotation(s, q, atol=0)


def test_half_turn_about_the_axis_is_all_twist():
    q = np.array([0.0, 0.0, 0.0, 1.0])
    s, t = ref.swing_twist(q, [0.0, 0.0, 2.0])
    assert_same_rotation(t, q, atol=0)
    assert_same_rotation(s, [1.0, 0, 0, 0], atol=0)


def test_swing_twist_broadcasts(rng):
    q = random_unit_quats(rng, 5).reshape(5, 1, 4)
    axis = random_axes(rng, 6).reshape(1, 6, 3)
    s, t = ref.swing_twist(q, axis)
    assert s.shape == t.shape == (5, 6, 4)
    _check_decomposition(np.broadcast_to(q, (5, 6, 4)), np.broadcast_to(axis, (5, 6, 3)), s, t)
    s, t = ref.swing_twist(q[:, 0], [0.0, 1.0, 0.0])
    assert s.shape == t.shape == (5, 4)


def test_swing_twist_rejects_zero_axis():
    with pytest.raises(ValueError, match="zero vector"):
        ref.swing_twist([1.0, 0, 0, 0], [0.0, 0.0, 0.0])
