"""slerp (and nlerp): shortest path, exact ends, stability for close inputs, constant speed, scipy agreement."""

import numpy as np
import pytest
from rotation_helpers import (
    assert_close,
    hamilton,
    random_axes,
    random_unit_quats,
    scipy_quat,
    scipy_rot,
)
from scipy.spatial.transform import Rotation, Slerp

import artanim_ref as ref
from artanim_ref.testing import assert_same_rotation

T = np.linspace(0.0, 1.0, 11)


def _pairs(rng, n=50):
    return random_unit_quats(rng, n), random_unit_quats(rng, n)


def test_slerp_agrees_with_scipy(rng):
    q0, q1 = _pairs(rng, 30)
    for a, b in zip(q0, q1, strict=True):
        expected = scipy_quat(Slerp([0.0, 1.0], scipy_rot(np.stack([a, b])))(T))
        assert_same_rotation(ref.slerp(a, b, T), expected, atol=1e-14 * 10)


def test_slerp_agrees_with_the_exp_log_formula(rng):
    """slerp(q0, q1, t) = q0 exp(t log(q0* q1')), q1' the sign of q1 on q0's hemisphere."""
    q0, q1 = _pairs(rng, 100)
    t = rng.uniform(0, 1, 100)
    rel = scipy_rot(q0).inv() * scipy_rot(q1)
    expected = scipy_quat(scipy_rot(q0) * Rotation.from_rotvec(rel.as_rotvec() * t[:, None]))
    assert_same_rotation(ref.slerp(q0, q1, t), expected, atol=1e-14 * 10)


def test_slerp_is_exact_at_the_ends(rng):
    q0, q1 = _pairs(rng, 200)
    np.testing.assert_array_equal(ref.slerp(q0, q1, 0.0), q0)
    end = ref.slerp(q0, q1, 1.0)
    same_sign = np.all(end == q1, axis=-1)
    opposite = np.all(end == -q1, axis=-1)
    assert np.all(same_sign | opposite), "slerp(q0, q1, 1) is not exactly ±q1"
    # The sign is the short-way one.
    assert np.all(np.where(np.sum(q0 * q1, axis=-1) >= 0, same_sign, opposite))


def test_slerp_takes_the_short_way(rng):
    q0, q1 = _pairs(rng, 200)
    q1 = np.where((np.sum(q0 * q1, axis=-1) > 0)[:, None], -q1, q1)  # every q1 in the far hemisphere
    path = ref.slerp(q0[:, None], q1[:, None], T[None, :])
    assert_close(path, ref.slerp(q0[:, None], -q1[:, None], T[None, :]), atol=1e-15 * 4, what="paths")
    # In quaternion space the path stays within 90° of q0 ...
    assert np.all(np.sum(path * q0[:, None], axis=-1) >= -1e-15)
    # ... and as a rotation it turns by t times the relative angle (<= 180°), never the long way round.
    total = ref.quat_angle(q0, q1)
    assert_close(ref.quat_angle(q0[:, None], path), total[:, None] * T[None, :], atol=1e-13, what="angles")


def test_slerp_antipodal_hand_case():
    """From 1 to -k (= the rotation k, 180° about z): the short way passes cos45 + sin45 k, not -k side."""
    q0, q1 = np.array([1.0, 0, 0, 0]), np.array([-np.sqrt(0.5), 0, 0, -np.sqrt(0.5)])  # 90° about z, negated
    mid = ref.slerp(q0, q1, 0.5)
    assert_close(mid, [np.cos(np.pi / 8), 0, 0, np.sin(np.pi / 8)], atol=1e-15)


def test_slerp_constant_angular_speed(rng):
    q0, q1 = _pairs(rng, 50)
    t = np.linspace(0, 1, 21)
    path = ref.slerp(q0[:, None], q1[:, None], t)
    steps = ref.quat_angle(path[:, :-1], path[:, 1:])
    total = ref.quat_angle(q0, q1)
    assert_close(steps, np.broadcast_to(total[:, None] / 20, steps.shape), atol=1e-13, what="step angles")


def test_slerp_keeps_a_fixed_axis(rng):
    q0, q1 = _pairs(rng, 20)
    path = ref.slerp(q0[:, None], q1[:, None], T[1:])
    rel = hamilton(q0[:, None] * [1, -1, -1, -1], path)  # q0* slerp(t): rotations about one axis
    axis = rel[..., 1:] / np.linalg.norm(rel[..., 1:], axis=-1, keepdims=True)
    assert_close(np.abs(np.sum(axis * axis[:, -1:], axis=-1)), 1.0, atol=1e-12, what="axes")


def test_slerp_equal_inputs(rng):
    q = random_unit_quats(rng, 20)
    out = ref.slerp(q[:, None], q[:, None], T)
    assert np.all(np.isfinite(out))
    assert_close(out, np.broadcast_to(q[:, None], out.shape), atol=1e-15 * 2)
    out = ref.slerp(q[:, None], -q[:, None], T)  # same rotation, opposite sign
    assert np.all(np.isfinite(out))
    assert_close(out, np.broadcast_to(q[:, None], out.shape), atol=1e-15 * 2)


@pytest.mark.parametrize("gap", [1e-6, 1e-10, 1e-15, 1e-300])
def test_slerp_nearly_equal_inputs(rng, gap):
    q0 = random_unit_quats(rng, 20)
    axes = random_axes(rng, 20)
    q1 = hamilton(q0, ref.axis_angle_to_quat(axes, gap))
    q1 /= np.linalg.norm(q1, axis=-1, keepdims=True)
    out = ref.slerp(q0[:, None], q1[:, None], T)
    assert np.all(np.isfinite(out))
    assert_close(np.linalg.norm(out, axis=-1), 1.0, atol=1e-15 * 4, what="norms")
    expected = (1 - T)[:, None] * q0[:, None] + T[:, None] * q1[:, None]  # slerp is linear to O(gap^2)
    assert_close(out, expected, atol=1e-15 * 4 + gap**2)


def test_slerp_t_broadcasting(rng):
    q0, q1 = random_unit_quats(rng, 2)
    assert ref.slerp(q0, q1, np.linspace(0, 1, 7)).shape == (7, 4)
    assert ref.slerp(q0, q1, 0.3).shape == (4,)
    a = random_unit_quats(rng, 5).reshape(5, 1, 4)
    b = random_unit_quats(rng, 5).reshape(5, 1, 4)
    t = np.linspace(0, 1, 6).reshape(1, 6)
    out = ref.slerp(a, b, t)
    assert out.shape == (5, 6, 4)
    for i in range(5):
        assert_close(out[i], ref.slerp(a[i, 0], b[i, 0], t[0]), atol=0)


def test_slerp_quaternion_broadcasting(rng):
    a = random_unit_quats(rng, 5).reshape(5, 1, 4)
    b = random_unit_quats(rng, 6).reshape(1, 6, 4)
    out = ref.slerp(a, b, 0.25)
    assert out.shape == (5, 6, 4)
    for i in range(5):
        for j in range(6):
            assert_close(out[i, j], ref.slerp(a[i, 0], b[0, j], 0.25), atol=0)


def test_slerp_output_is_unit(rng):
    q0, q1 = _pairs(rng, 100)
    out = ref.slerp(q0, q1, rng.uniform(0, 1, 100))
    assert_close(np.linalg.norm(out, axis=-1), 1.0, atol=1e-15 * 4)


# --- nlerp -----------------------------------------------------------------


def test_nlerp_ends_short_way_and_same_path(rng):
    q0, q1 = _pairs(rng, 50)
    assert_close(ref.nlerp(q0, q1, 0.0), q0, atol=1e-15)
    assert_same_rotation(ref.nlerp(q0, q1, 1.0), q1, atol=1e-15)
    mid_n = ref.nlerp(q0, q1, 0.5)
    assert_close(mid_n, ref.slerp(q0, q1, 0.5), atol=1e-14)  # the midpoint of both is the arc's midpoint
    assert_close(np.linalg.norm(ref.nlerp(q0, q1, 0.3), axis=-1), 1.0, atol=1e-15)
    assert np.all(np.sum(ref.nlerp(q0, q1, 0.7) * q0, axis=-1) >= 0)


def test_nlerp_is_not_constant_speed(rng):
    q0 = np.array([1.0, 0, 0, 0])
    q1 = ref.axis_angle_to_quat([0, 0, 1], 3.0)
    path = ref.nlerp(q0, q1, np.linspace(0, 1, 11))
    steps = ref.quat_angle(path[:-1], path[1:])
    assert steps.max() - steps.min() > 1e-2


def test_slerp_as_given_follows_the_long_arc_and_refuses_antipodes():
    # q1 on the far hemisphere: the arc as given turns through 360° - 60° about the same axis
    q0 = ref.IDENTITY
    q1 = -ref.axis_angle_to_quat([0, 0, 1], np.radians(60.0))
    t = np.linspace(0, 1, 7)
    path = ref.slerp(q0, q1, t, short_way=False)
    expected = ref.axis_angle_to_quat([0, 0, 1], -np.radians(360.0 - 60.0) * t)    # ends at -q(60°) = q(-300°)
    np.testing.assert_allclose(path, expected, atol=1e-12)
    np.testing.assert_allclose(ref.slerp(q0, q1, t), ref.axis_angle_to_quat([0, 0, 1], np.radians(60.0) * t),
                               atol=1e-12)
    with pytest.raises(ValueError, match="antipodal"):
        ref.slerp(q0, -q0, 0.5, short_way=False)
