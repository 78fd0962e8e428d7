"""Quaternion algebra and conversions, checked against scipy, identities and hand-derived cases."""

import numpy as np
import pytest
from rotation_helpers import (
    COORDINATE_AXES,
    assert_close,
    hamilton,
    random_axes,
    random_quats,
    random_unit_quats,
    scipy_quat,
    scipy_rot,
)
from scipy.spatial.transform import Rotation

import artanim_ref as ref
from artanim_ref.testing import assert_same_rotation

ONE, I, J, K = np.eye(4)

# --- Hamilton product -------------------------------------------------------


@pytest.mark.parametrize(
    ("p", "q", "expected"),
    [
        (I, J, K),
        (J, K, I),
        (K, I, J),
        (J, I, -K),
        (K, J, -I),
        (I, K, -J),
        (I, I, -ONE),
        (J, J, -ONE),
        (K, K, -ONE),
    ],
    ids=["ij=k", "jk=i", "ki=j", "ji=-k", "kj=-i", "ik=-j", "ii=-1", "jj=-1", "kk=-1"],
)
def test_quat_mul_unit_imaginary_table(p, q, expected):
    np.testing.assert_array_equal(ref.quat_mul(p, q), expected)


def test_quat_mul_ijk_is_minus_one():
    np.testing.assert_array_equal(ref.quat_mul(ref.quat_mul(I, J), K), -ONE)


def test_quat_mul_identity_is_neutral(rng):
    q = random_quats(rng, 20)
    np.testing.assert_array_equal(ref.quat_mul(ONE, q), q)
    np.testing.assert_array_equal(ref.quat_mul(q, ONE), q)


def test_quat_mul_matches_hand_expanded_hamilton_for_non_unit_input(rng):
    p, q = random_quats(rng, 200), random_quats(rng, 200)
    assert_close(ref.quat_mul(p, q), hamilton(p, q), atol=1e-12 * 25, what="p ⊗ q")


def test_quat_mul_is_scipy_composition_q_first(rng):
    p, q = random_unit_quats(rng, 200), random_unit_quats(rng, 200)
    expected = scipy_quat(scipy_rot(p) * scipy_rot(q))  # scipy: r1 * r2 applies r2 first
    assert_same_rotation(ref.quat_mul(p, q), expected, atol=1e-14 * 10)


def test_quat_mul_does_not_renormalize(rng):
    p, q = random_quats(rng, 100), random_quats(rng, 100)
    norm = np.linalg.norm(ref.quat_mul(p, q), axis=-1)
    np.testing.assert_allclose(norm, np.linalg.norm(p, axis=-1) * np.linalg.norm(q, axis=-1), rtol=1e-13)
    assert np.all(np.abs(norm - 1) > 1e-3), "some products were renormalized"


def test_quat_mul_broadcasts(rng):
    p = random_quats(rng, 5).reshape(5, 1, 4)
    q = random_quats(rng, 6).reshape(1, 6, 4)
    out = ref.quat_mul(p, q)
    assert out.shape == (5, 6, 4)
    assert_close(out, hamilton(np.broadcast_to(p, (5, 6, 4)), np.broadcast_to(q, (5, 6, 4))), atol=1e-12 * 25)


# --- conjugate, norm, inverse, normalize ---------------------------------------


def test_quat_conj_negates_vector_part(rng):
    q = random_quats(rng, 10)
    np.testing.assert_array_equal(ref.quat_conj(q), q * [1, -1, -1, -1])


def test_quat_conj_reverses_products(rng):
    p, q = random_quats(rng, 50), random_quats(rng, 50)
    assert_close(
        ref.quat_conj(ref.quat_mul(p, q)), ref.quat_mul(ref.quat_conj(q), ref.quat_conj(p)), atol=1e-12 * 25
    )


def test_quat_norm_and_normalize(rng):
    q = random_quats(rng, 50)
    np.testing.assert_allclose(ref.quat_norm(q), np.linalg.norm(q, axis=-1), rtol=1e-15)
    u = ref.quat_normalize(q)
    np.testing.assert_allclose(np.linalg.norm(u, axis=-1), 1.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(u * np.linalg.norm(q, axis=-1, keepdims=True), q, rtol=1e-14)
    assert ref.quat_norm(q).shape == (50,)


def test_quat_norm_of_zero_is_zero():
    assert ref.quat_norm([0.0, 0.0, 0.0, 0.0]) == 0.0


def test_quat_inv_is_two_sided_inverse_for_non_unit_q(rng):
    q = random_quats(rng, 100)
    q_inv = ref.quat_inv(q)
    assert_close(ref.quat_mul(q, q_inv), np.broadcast_to(ONE, q.shape), atol=1e-14 * 10, what="q q^-1")
    assert_close(ref.quat_mul(q_inv, q), np.broadcast_to(ONE, q.shape), atol=1e-14 * 10, what="q^-1 q")


def test_quat_inv_hand_case():
    # q = 2 + 0i: |q|^2 = 4, q^-1 = 1/2; q = (1, 1, 0, 0): q^-1 = (1, -1, 0, 0) / 2.
    np.testing.assert_allclose(ref.quat_inv([2.0, 0, 0, 0]), [0.5, 0, 0, 0], rtol=0, atol=1e-16)
    np.testing.assert_allclose(ref.quat_inv([1.0, 1, 0, 0]), [0.5, -0.5, 0, 0], rtol=0, atol=1e-16)


def test_quat_inv_is_not_the_slide_formula(rng):
    """The slide 'Quaternion Inverse' divides by |q|; for |q| != 1 that is not an inverse."""
    q = random_quats(rng, 20)
    q = q[np.abs(np.linalg.norm(q, axis=-1) - 1) > 0.1]
    slide = ref.quat_conj(q) / np.linalg.norm(q, axis=-1, keepdims=True)
    assert np.all(np.abs(ref.quat_inv(q) - slide).max(axis=-1) > 1e-3)


def test_quat_inv_of_unit_is_conjugate(rng):
    q = random_unit_quats(rng, 20)
    assert_close(ref.quat_inv(q), ref.quat_conj(q), atol=1e-15)


# --- canonical form ------------------------------------------------------------


W_ZERO_CASES = [
    [0.0, 1.0, 0.0, 0.0],
    [0.0, -1.0, 0.0, 0.0],
    [0.0, 0.0, -1.0, 0.0],
    [0.0, 0.0, 0.0, -1.0],
    [0.0, 0.0, 0.6, -0.8],
    [0.0, -0.6, 0.8, 0.0],
    [0.0, 0.0, -0.0, 1.0],
    [-0.0, 0.5, -0.5, 0.5**0.5],
]


@pytest.mark.parametrize("q", W_ZERO_CASES)
def test_quat_canonical_w_zero_is_sign_invariant(q):
    q = np.array(q)
    a, b = ref.quat_canonical(q), ref.quat_canonical(-q)
    np.testing.assert_array_equal(a, b)
    assert_same_rotation(a, q, atol=0)
    first = a[np.flatnonzero(a)[0]]
    assert first > 0


def test_quat_canonical_is_sign_invariant_and_has_positive_w(rng):
    q = random_quats(rng, 200)
    a, b = ref.quat_canonical(q), ref.quat_canonical(-q)
    np.testing.assert_array_equal(a, b)
    assert np.all(a[:, 0] > 0)
    assert_same_rotation(a, q, atol=0)


def test_quat_canonical_does_not_normalize():
    np.testing.assert_array_equal(ref.quat_canonical([-2.0, 0, 0, 0]), [2.0, 0, 0, 0])


# --- quaternion <-> matrix ---------------------------------------------------


def test_quat_to_matrix_matches_scipy(rng):
    q = random_unit_quats(rng, 300)
    assert_close(ref.quat_to_matrix(q), scipy_rot(q).as_matrix(), atol=1e-14 * 10, what="R(q)")


def test_quat_to_matrix_of_non_unit_q_is_the_rotation(rng):
    q = random_quats(rng, 100)
    assert_close(ref.quat_to_matrix(q), scipy_rot(q).as_matrix(), atol=1e-14 * 10, what="R(q)")


def test_quat_to_matrix_90_about_z_maps_x_to_y():
    q = np.array([np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)])
    assert_close(ref.quat_to_matrix(q) @ [1.0, 0, 0], [0.0, 1, 0], atol=1e-15)
    assert_close(ref.quat_to_matrix(q), [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-15)


def test_quat_to_matrix_is_column_vector_form_not_the_slide_transpose(rng):
    """quat_to_matrix(q) @ v equals q v q*; the slide's matrix (its transpose) would rotate the other way."""
    q, v = random_unit_quats(rng, 50), rng.normal(size=(50, 3))
    R = ref.quat_to_matrix(q)
    pure = np.concatenate([np.zeros((50, 1)), v], axis=-1)
    qvq = hamilton(hamilton(q, pure), q * [1, -1, -1, -1])[:, 1:]
    assert_close(np.einsum("nij,nj->ni", R, v), qvq, atol=1e-13)
    assert np.all(np.abs(np.einsum("nji,nj->ni", R, v) - qvq).max(axis=-1) > 1e-6)


@pytest.mark.parametrize("q", [ONE, I, J, K, [0.0, 0.6, 0.0, -0.8]], ids=["1", "i", "j", "k", "w=0"])
def test_quat_to_matrix_edge_cases(q):
    assert_close(ref.quat_to_matrix(q), scipy_rot(q).as_matrix(), atol=1e-15)


def test_matrix_to_quat_matches_scipy_and_has_w_nonnegative(rng):
    q = random_unit_quats(rng, 500)
    R = scipy_rot(q).as_matrix()
    out = ref.matrix_to_quat(R)
    assert np.all(out[:, 0] >= 0)
    assert_same_rotation(out, q, atol=1e-14 * 10)
    assert_close(np.linalg.norm(out, axis=-1), 1.0, atol=1e-15)


def _near_half_turn_cases():
    rng = np.random.default_rng(7)
    axes = np.concatenate([COORDINATE_AXES, -COORDINATE_AXES, random_axes(rng, 30)])
    return axes


@pytest.mark.parametrize("gap", [0.0, 1e-12, 1e-9, 1e-6], ids=["180", "180-1e-12", "180-1e-9", "180-1e-6"])
def test_matrix_to_quat_accurate_at_and_near_180_degrees(gap):
    axes = _near_half_turn_cases()
    r = Rotation.from_rotvec(axes * (np.pi - gap))
    out = ref.matrix_to_quat(r.as_matrix())
    assert np.all(out[:, 0] >= 0)
    assert_same_rotation(out, scipy_quat(r), atol=1e-12)
    # The rotation's axis (not only the quaternion up to sign) is recovered.
    angle = 2 * np.arctan2(np.linalg.norm(out[:, 1:], axis=-1), out[:, 0])
    assert_close(angle, np.pi - gap, atol=1e-12, what="angles")


def test_matrix_to_quat_exact_half_turns_about_coordinate_axes():
    for axis, expected in zip(range(3), (I, J, K), strict=True):
        R = -np.eye(3)
        R[axis, axis] = 1.0
        assert_same_rotation(ref.matrix_to_quat(R), expected, atol=0)


def test_matrix_to_quat_near_identity_and_tiny_angles(rng):
    axes = random_axes(rng, 20)
    for angle in (0.0, 1e-12, 1e-8, 1e-4):
        r = Rotation.from_rotvec(axes * angle)
        assert_same_rotation(ref.matrix_to_quat(r.as_matrix()), scipy_quat(r), atol=1e-15 * 4)


def test_matrix_roundtrip(rng):
    q = random_unit_quats(rng, 200)
    R = ref.quat_to_matrix(q)
    assert_close(ref.quat_to_matrix(ref.matrix_to_quat(R)), R, atol=1e-14 * 10, what="R")


def test_matrix_to_quat_broadcasts(rng):
    R = scipy_rot(random_unit_quats(rng, 30)).as_matrix().reshape(5, 6, 3, 3)
    assert ref.matrix_to_quat(R).shape == (5, 6, 4)
    assert ref.quat_to_matrix(ref.matrix_to_quat(R)).shape == (5, 6, 3, 3)


# --- rotating vectors ----------------------------------------------------------


def test_quat_rotate_90_about_z_maps_x_to_y():
    q = ref.axis_angle_to_quat([0, 0, 1], np.pi / 2)
    assert_close(ref.quat_rotate(q, [1.0, 0, 0]), [0.0, 1, 0], atol=1e-15)
    assert_close(ref.quat_rotate(q, [0.0, 1, 0]), [-1.0, 0, 0], atol=1e-15)
    assert_close(ref.quat_rotate(q, [0.0, 0, 1]), [0.0, 0, 1], atol=1e-15)


def test_quat_rotate_matches_matrix_and_scipy(rng):
    q, v = random_unit_quats(rng, 300), rng.normal(size=(300, 3)) * 3
    expected = scipy_rot(q).apply(v)
    assert_close(ref.quat_rotate(q, v), expected, atol=1e-13, what="rotated vectors")
    assert_close(ref.quat_rotate(q, v), np.einsum("nij,nj->ni", ref.quat_to_matrix(q), v), atol=1e-13)


def test_quat_rotate_ignores_the_norm_of_q(rng):
    q, v = random_quats(rng, 100), rng.normal(size=(100, 3))
    assert_close(ref.quat_rotate(q, v), scipy_rot(q).apply(v), atol=1e-13)
    assert_close(ref.quat_rotate(-q, v), ref.quat_rotate(q, v), atol=1e-13)


def test_quat_rotate_broadcasts(rng):
    q = random_unit_quats(rng, 5).reshape(5, 1, 4)
    v = rng.normal(size=(1, 6, 3))
    out = ref.quat_rotate(q, v)
    assert out.shape == (5, 6, 3)
    expected = np.einsum("aij,bj->abi", scipy_rot(q[:, 0]).as_matrix(), v[0])
    assert_close(out, expected, atol=1e-13)
    assert ref.quat_rotate(q[0, 0], v[0]).shape == (6, 3)


# --- axis-angle --------------------------------------------------------------


def test_axis_angle_to_quat_matches_scipy_rotvec(rng):
    axes, angles = random_axes(rng, 200), rng.uniform(-2 * np.pi, 2 * np.pi, 200)
    expected = scipy_quat(Rotation.from_rotvec(axes * angles[:, None]))
    assert_same_rotation(ref.axis_angle_to_quat(axes, angles), expected, atol=1e-15 * 4)


def test_axis_angle_to_quat_normalizes_axis_and_is_half_angle_form():
    q = ref.axis_angle_to_quat([0.0, 0.0, 5.0], np.pi / 3)
    assert_close(q, [np.cos(np.pi / 6), 0, 0, np.sin(np.pi / 6)], atol=1e-16)


def test_axis_angle_to_quat_broadcasts(rng):
    axis = random_axes(rng, 5).reshape(5, 1, 3)
    angle = rng.uniform(-3, 3, size=(1, 6))
    out = ref.axis_angle_to_quat(axis, angle)
    assert out.shape == (5, 6, 4)
    expected = scipy_quat(Rotation.from_rotvec((axis * angle[..., None]).reshape(-1, 3))).reshape(5, 6, 4)
    assert_same_rotation(out, expected, atol=1e-15 * 4)
    assert ref.axis_angle_to_quat([1.0, 0, 0], np.zeros(7)).shape == (7, 4)


def test_quat_to_axis_angle_matches_scipy(rng):
    q = random_quats(rng, 300)
    axis, angle = ref.quat_to_axis_angle(q)
    assert axis.shape == (300, 3) and angle.shape == (300,)
    assert np.all((angle >= 0) & (angle <= np.pi))
    assert_close(angle, scipy_rot(q).magnitude(), atol=1e-14 * 4, what="angles")
    assert_close(axis * angle[:, None], scipy_rot(q).as_rotvec(), atol=1e-13, what="rotation vectors")
    assert_close(np.linalg.norm(axis, axis=-1), 1.0, atol=1e-15)


def test_quat_to_axis_angle_same_for_q_and_minus_q(rng):
    q = random_quats(rng, 100)
    a1, t1 = ref.quat_to_axis_angle(q)
    a2, t2 = ref.quat_to_axis_angle(-q)
    np.testing.assert_array_equal(t1, t2)
    np.testing.assert_array_equal(a1, a2)


def test_quat_to_axis_angle_identity_convention():
    axis, angle = ref.quat_to_axis_angle(ONE)
    assert angle == 0.0
    np.testing.assert_array_equal(axis, [1.0, 0.0, 0.0])
    axis, angle = ref.quat_to_axis_angle(-ONE * 3)
    assert angle == 0.0
    np.testing.assert_array_equal(axis, [1.0, 0.0, 0.0])


@pytest.mark.parametrize("angle", [1e-15, 1e-12, 1e-8, 1e-4])
def test_quat_to_axis_angle_tiny_angles(rng, angle):
    axes = random_axes(rng, 20)
    q = ref.axis_angle_to_quat(axes, angle)
    axis, out = ref.quat_to_axis_angle(q)
    np.testing.assert_allclose(out, angle, rtol=1e-12)
    assert_close(axis, axes, atol=1e-12, what="axes")


@pytest.mark.parametrize("angle", [np.pi, np.pi - 1e-12, np.pi - 1e-9])
def test_quat_to_axis_angle_near_half_turn(rng, angle):
    axes = random_axes(rng, 20)
    axis, out = ref.quat_to_axis_angle(ref.axis_angle_to_quat(axes, angle))
    assert np.all(out <= np.pi)
    assert_close(out, angle, atol=1e-15 * 8, what="angles")
    # At exactly 180° the axis is defined only up to sign.
    assert_close(np.abs(np.sum(axis * axes, axis=-1)), 1.0, atol=1e-15 * 8)


def test_axis_angle_roundtrip_for_angles_in_0_pi(rng):
    axes, angles = random_axes(rng, 100), rng.uniform(0, np.pi, 100)
    axis, angle = ref.quat_to_axis_angle(ref.axis_angle_to_quat(axes, angles))
    assert_close(angle, angles, atol=1e-14)
    assert_close(axis, axes, atol=1e-13)


# --- exponential and logarithm ----------------------------------------------


def test_quat_exp_of_half_rotvec_matches_scipy(rng):
    rotvec = random_axes(rng, 200) * rng.uniform(0, 2 * np.pi, (200, 1))
    expected = scipy_quat(Rotation.from_rotvec(rotvec))
    assert_same_rotation(ref.quat_exp(rotvec / 2), expected, atol=1e-15 * 4)


def test_quat_exp_hand_cases():
    np.testing.assert_array_equal(ref.quat_exp([0.0, 0.0, 0.0]), ONE)
    assert_close(ref.quat_exp([0.0, 0.0, np.pi / 2]), K, atol=1e-16)  # exp(k π/2) = k
    assert_close(ref.quat_exp([np.pi, 0.0, 0.0]), -ONE, atol=1e-15)  # exp(i π) = -1


@pytest.mark.parametrize("size", [1e-300, 1e-15, 1e-10, 1e-6])
def test_quat_exp_tiny_vectors(rng, size):
    v = random_axes(rng, 10) * size
    q = ref.quat_exp(v)
    assert np.all(np.isfinite(q))
    np.testing.assert_allclose(q[:, 1:], v, rtol=1e-12)
    assert_close(q[:, 0], np.cos(size), atol=1e-16)


def test_quat_log_is_half_rotvec_for_canonical_q(rng):
    q = ref.quat_canonical(random_unit_quats(rng, 300))
    assert_close(ref.quat_log(q), scipy_rot(q).as_rotvec() / 2, atol=1e-14 * 4, what="log q")


def test_quat_log_of_minus_q(rng):
    """log(-q) has angle π - φ along the same direction."""
    q = ref.quat_canonical(random_unit_quats(rng, 50))
    a, b = ref.quat_log(q), ref.quat_log(-q)
    na, nb = np.linalg.norm(a, axis=-1), np.linalg.norm(b, axis=-1)
    assert_close(na + nb, np.pi, atol=1e-14)
    assert_close(np.sum(a * b, axis=-1), -na * nb, atol=1e-13)


def test_quat_log_hand_cases():
    np.testing.assert_array_equal(ref.quat_log(ONE), [0.0, 0.0, 0.0])
    assert_close(ref.quat_log(K), [0.0, 0.0, np.pi / 2], atol=1e-16)
    assert_close(ref.quat_log(-K), [0.0, 0.0, -np.pi / 2], atol=1e-16)
    assert_close(ref.quat_log([np.cos(3.0), 0.0, np.sin(3.0), 0.0]), [0.0, 3.0, 0.0], atol=1e-15)


@pytest.mark.parametrize("q", [-ONE, ref.quat_mul(I, I), -ONE * (1 + 1e-12)], ids=["-1", "i*i", "-1(1+1e-12)"])
def test_quat_log_of_minus_one_has_length_pi(q):
    log = ref.quat_log(q)
    assert_close(np.linalg.norm(log), np.pi, atol=1e-15 * 4, what="|log(-1)|")
    assert_close(ref.quat_exp(log), -ONE, atol=1e-15, what="exp(log(-1))")


@pytest.mark.parametrize("tiny", [1e-160, 1e-200, 5e-324])
def test_quat_log_near_minus_one_with_underflowing_vector_part(tiny):
    q = np.array([-1.0, tiny, 0.0, 0.0])
    assert_close(ref.quat_log(q), [np.pi, 0.0, 0.0], atol=1e-15 * 4, what="log q")
    # Near +1 the same tiny vector part is its own logarithm.
    np.testing.assert_allclose(ref.quat_log(-q), [-tiny, 0.0, 0.0], rtol=1e-12)


@pytest.mark.parametrize("angle", [1e-15, 1e-12, 1e-6])
def test_quat_log_tiny_angles(rng, angle):
    axes = random_axes(rng, 10)
    q = ref.axis_angle_to_quat(axes, angle)
    np.testing.assert_allclose(ref.quat_log(q), axes * angle / 2, rtol=1e-12, atol=1e-300)


def test_exp_log_roundtrip(rng):
    q = random_unit_quats(rng, 200)
    assert_close(ref.quat_exp(ref.quat_log(q)), q, atol=1e-15 * 4, what="exp(log q)")
    v = random_axes(rng, 200) * rng.uniform(0, np.pi * 0.999, (200, 1))
    assert_close(ref.quat_log(ref.quat_exp(v)), v, atol=1e-12, what="log(exp v)")


def test_exp_log_broadcast(rng):
    v = rng.normal(size=(5, 6, 3))
    assert ref.quat_exp(v).shape == (5, 6, 4)
    assert ref.quat_log(ref.quat_exp(v)).shape == (5, 6, 3)


# --- geodesic angle ------------------------------------------------------------


def test_quat_angle_matches_scipy_relative_magnitude(rng):
    p, q = random_quats(rng, 300), random_quats(rng, 300)
    expected = (scipy_rot(p).inv() * scipy_rot(q)).magnitude()
    assert_close(ref.quat_angle(p, q), expected, atol=1e-14 * 4, what="angles")


def test_quat_angle_is_sign_and_order_invariant(rng):
    p, q = random_unit_quats(rng, 100), random_unit_quats(rng, 100)
    a = ref.quat_angle(p, q)
    assert np.all((a >= 0) & (a <= np.pi))
    np.testing.assert_array_equal(ref.quat_angle(p, -q), a)
    np.testing.assert_array_equal(ref.quat_angle(-p, q), a)
    assert_close(ref.quat_angle(q, p), a, atol=1e-15 * 4)


def test_quat_angle_hand_cases():
    assert ref.quat_angle(ONE, ONE) == 0.0
    assert ref.quat_angle(ONE, -ONE) == 0.0
    assert_close(ref.quat_angle(ONE, K), np.pi, atol=1e-15)
    assert_close(ref.quat_angle(ref.axis_angle_to_quat([0, 0, 1], 0.3), ref.axis_angle_to_quat([0, 0, 1], -0.4)), 0.7)


@pytest.mark.parametrize("angle", [1e-15, 1e-12, 1e-9])
def test_quat_angle_tiny(rng, angle):
    p = random_unit_quats(rng, 20)
    r = ref.axis_angle_to_quat(random_axes(rng, 20), angle)
    np.testing.assert_allclose(ref.quat_angle(ONE, r), angle, rtol=1e-12)
    # Rounding in the product p r limits the absolute accuracy to a few ulps of 1.
    np.testing.assert_allclose(ref.quat_angle(p, ref.quat_mul(p, r)), angle, rtol=1e-3, atol=1e-15)


def test_quat_angle_broadcasts(rng):
    p = random_unit_quats(rng, 5).reshape(5, 1, 4)
    q = random_unit_quats(rng, 6).reshape(1, 6, 4)
    out = ref.quat_angle(p, q)
    assert out.shape == (5, 6)
    expected = np.array([[(scipy_rot(a).inv() * scipy_rot(b)).magnitude() for b in q[0]] for a in p[:, 0]])
    assert_close(out, expected, atol=1e-14 * 4)


# --- large batches -----------------------------------------------------------

LARGE = 40_000  # more than any cache-sized block an implementation might process at a time


def _in_small_batches(fn, *arrays, size=1000):
    return np.concatenate([fn(*(a[i : i + size] for a in arrays)) for i in range(0, len(arrays[0]), size)])


@pytest.mark.parametrize(
    ("fn", "kinds"),
    [
        (ref.quat_mul, "qq"),
        (ref.quat_rotate, "qv"),
        (ref.quat_to_matrix, "q"),
        (ref.matrix_to_quat, "R"),
        (ref.quat_angle, "qq"),
        (ref.slerp, "qqt"),
    ],
    ids=lambda x: getattr(x, "__name__", x),
)
def test_large_batches_equal_small_batches(rng, fn, kinds):
    make = {
        "q": lambda: random_quats(rng, LARGE),
        "v": lambda: rng.normal(size=(LARGE, 3)),
        "R": lambda: scipy_rot(random_unit_quats(rng, LARGE)).as_matrix(),
        "t": lambda: rng.uniform(0, 1, LARGE),
    }
    if fn is ref.slerp:
        make["q"] = lambda: random_unit_quats(rng, LARGE)
    args = [make[k]() for k in kinds]
    whole = fn(*args)
    np.testing.assert_array_equal(whole, _in_small_batches(fn, *args))
    assert whole.shape[0] == LARGE


def test_large_batch_matrices_match_scipy(rng):
    q = random_quats(rng, LARGE).reshape(8, LARGE // 8, 4)
    R = ref.quat_to_matrix(q)
    assert R.shape == (8, LARGE // 8, 3, 3)
    assert_close(R.reshape(-1, 3, 3), scipy_rot(q.reshape(-1, 4)).as_matrix(), atol=1e-14 * 10)
    assert_same_rotation(ref.matrix_to_quat(R).reshape(-1, 4), ref.quat_normalize(q).reshape(-1, 4), 1e-14 * 10)
