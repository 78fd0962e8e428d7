"""Property tests (hypothesis) for the identities the rotation core must satisfy."""

import numpy as np
from hypothesis import assume, given
from hypothesis import strategies as st
from rotation_helpers import (
    angles,
    assert_close,
    axes,
    hamilton,
    quaternions,
    unit_quaternions,
    vectors,
)

import artanim_ref as ref
from artanim_ref.testing import assert_same_rotation

ONE = np.array([1.0, 0.0, 0.0, 0.0])
EPS = np.finfo(float).eps


@given(quaternions())
def test_q_and_minus_q_are_the_same_rotation(q):
    assert_close(ref.quat_to_matrix(-q), ref.quat_to_matrix(q), atol=8 * EPS, what="R(-q) vs R(q)")


@given(quaternions(), quaternions())
def test_matrix_of_a_product_is_the_product_of_matrices(q1, q2):
    expected = ref.quat_to_matrix(q1) @ ref.quat_to_matrix(q2)
    assert_close(ref.quat_to_matrix(ref.quat_mul(q1, q2)), expected, atol=32 * EPS, what="R(q1 q2) vs R(q1) R(q2)")


@given(quaternions(), quaternions())
def test_quat_mul_is_hamilton(p, q):
    assert_close(ref.quat_mul(p, q), hamilton(p, q), atol=8 * EPS * 100, what="p ⊗ q")


@given(quaternions(), quaternions(), quaternions())
def test_quat_mul_is_associative(a, b, c):
    left = ref.quat_mul(ref.quat_mul(a, b), c)
    right = ref.quat_mul(a, ref.quat_mul(b, c))
    assert_close(left, right, atol=32 * EPS * 1000, what="(ab)c vs a(bc)")


@given(quaternions(min_norm=0.01, max_norm=100))
def test_inverse_of_non_unit_quaternion(q):
    for product in (ref.quat_mul(q, ref.quat_inv(q)), ref.quat_mul(ref.quat_inv(q), q)):
        assert_close(product, ONE, atol=16 * EPS, what="q q^-1")


@given(unit_quaternions())
def test_exp_of_log_is_identity(q):
    assert_close(ref.quat_exp(ref.quat_log(q)), q, atol=8 * EPS, what="exp(log q)")


@given(vectors(max_abs=1.8))
def test_log_of_exp_is_identity_below_half_turn(v):
    assume(np.linalg.norm(v) < np.pi * (1 - 1e-6))
    assert_close(ref.quat_log(ref.quat_exp(v)), v, atol=32 * EPS, what="log(exp v)")


@given(quaternions(), quaternions())
def test_conjugate_of_product_reverses_the_order(p, q):
    assert_close(
        ref.quat_conj(ref.quat_mul(p, q)),
        ref.quat_mul(ref.quat_conj(q), ref.quat_conj(p)),
        atol=8 * EPS * 100,
        what="(p q)* vs q* p*",
    )


@given(quaternions(), quaternions())
def test_norm_of_product_is_product_of_norms(p, q):
    np.testing.assert_allclose(ref.quat_norm(ref.quat_mul(p, q)), ref.quat_norm(p) * ref.quat_norm(q), rtol=8 * EPS)


@given(unit_quaternions(), unit_quaternions(), st.integers(2, 12))
def test_slerp_has_constant_angular_speed(q0, q1, n):
    t = np.linspace(0.0, 1.0, n + 1)
    path = ref.slerp(q0, q1, t)
    total = ref.quat_angle(q0, q1)
    steps = ref.quat_angle(path[:-1], path[1:])
    assert_close(steps, np.full(n, total / n), atol=1e-13, what="step angles")
    assert_close(ref.quat_angle(q0, path), total * t, atol=1e-13, what="angles travelled")


@given(unit_quaternions(), unit_quaternions(), st.floats(0.0, 1.0))
def test_slerp_stays_in_q0s_hemisphere_and_is_unit(q0, q1, t):
    s = ref.slerp(q0, q1, t)
    assert np.dot(s, q0) >= -8 * EPS
    assert_close(np.linalg.norm(s), 1.0, atol=8 * EPS)
    assert_close(ref.slerp(q0, -q1, t), s, atol=8 * EPS)


@given(quaternions(), axes().map(lambda a: a * 2.5))
def test_swing_twist_recomposes_with_twist_about_the_axis(q, axis):
    swing, twist = ref.swing_twist(q, axis)
    a = axis / np.linalg.norm(axis)
    assert_same_rotation(ref.quat_mul(swing, twist), q / np.linalg.norm(q), atol=16 * EPS)
    assert_close(np.cross(twist[1:], a), 0.0, atol=16 * EPS, what="twist axis x axis")
    # Where the twist is undefined (|(w, v.a)| < 1e-12) the identity is used, which leaves up to 1e-12 here.
    assert_close(np.dot(swing[1:], a), 0.0, atol=1e-12, what="swing axis . axis")


@given(quaternions(), vectors())
def test_quat_rotate_is_matrix_times_vector_and_keeps_length(q, v):
    out = ref.quat_rotate(q, v)
    assert_close(out, ref.quat_to_matrix(q) @ v, atol=16 * EPS * 10, what="q v q^-1 vs R v")
    assert_close(np.linalg.norm(out), np.linalg.norm(v), atol=16 * EPS * 10, what="lengths")


@given(quaternions())
def test_matrix_roundtrip_recovers_q_up_to_sign(q):
    out = ref.matrix_to_quat(ref.quat_to_matrix(q))
    assert out[0] >= 0
    assert_same_rotation(out, q / np.linalg.norm(q), atol=16 * EPS)


@given(axes(), angles())
def test_axis_angle_roundtrip(axis, angle):
    out_axis, out_angle = ref.quat_to_axis_angle(ref.axis_angle_to_quat(axis, angle))
    assert 0 <= out_angle <= np.pi
    expected = ref.axis_angle_to_quat(axis, angle)
    assert_same_rotation(ref.axis_angle_to_quat(out_axis, out_angle), expected, atol=16 * EPS)


@given(quaternions(), quaternions())
def test_quat_angle_is_a_metric(p, q):
    a = ref.quat_angle(p, q)
    assert 0 <= a <= np.pi
    assert_close(ref.quat_angle(q, p), a, atol=8 * EPS)
    assert_close(ref.quat_angle(p, -q), a, atol=0)


@given(quaternions())
def test_quat_canonical_is_sign_invariant(q):
    np.testing.assert_array_equal(ref.quat_canonical(q), ref.quat_canonical(-q))
