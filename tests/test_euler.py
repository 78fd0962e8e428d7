"""Tests for artanim_ref.euler: 12 sequences x intrinsic/extrinsic, both ways.

Oracles: products of the elemental matrices, scipy.spatial.transform.Rotation
(upper-case sequence = intrinsic, lower-case = extrinsic, scalar_first=True),
and round trips measured as the Frobenius norm of the matrix difference.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from artanim_ref.euler import (
    EULER_SEQUENCES,
    PROPER_EULER_SEQUENCES,
    TAIT_BRYAN_SEQUENCES,
    euler_to_matrix,
    euler_to_quat,
    matrix_to_euler,
    parse_sequence,
    quat_to_euler,
)
from artanim_ref.quaternion import quat_mul, quat_to_matrix
from artanim_ref.rotations import rot_axis

TOL = 1e-12
CONVENTIONS = [(seq, ext) for seq in EULER_SEQUENCES for ext in (False, True)]
CONVENTION_IDS = [f"{seq}-{'extrinsic' if ext else 'intrinsic'}" for seq, ext in CONVENTIONS]
OFFSETS = [0.0, 1e-12, -1e-12, 1e-9, -1e-9, 1e-7, -1e-7, 1e-5, -1e-5]

conventions = pytest.mark.parametrize(("seq", "extrinsic"), CONVENTIONS, ids=CONVENTION_IDS)
ignore_scipy_lock_warning = pytest.mark.filterwarnings("ignore:Gimbal lock detected")


def scipy_seq(seq, extrinsic):
    return seq if extrinsic else seq.upper()


def frobenius(A, B):
    return np.linalg.norm(np.asarray(A) - np.asarray(B), axis=(-2, -1))


def random_angles(n, seed):
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, (n, 3))


def random_matrices(n, seed):
    return Rotation.random(n, rng=seed).as_matrix()


def lock_middles(seq):
    """Middle angles at which ``seq`` is in gimbal lock."""
    return (np.pi / 2, -np.pi / 2) if seq in TAIT_BRYAN_SEQUENCES else (0.0, np.pi)


def exact_elemental(axis, cos, sin):
    """Elemental rotation matrix with exactly the given cos and sin (e.g. 0 and 1)."""
    i = "xyz".index(axis)
    u, w = (i + 1) % 3, (i + 2) % 3
    R = np.zeros((3, 3))
    R[i, i] = 1.0
    R[u, u] = R[w, w] = cos
    R[u, w], R[w, u] = -sin, sin
    return R


def assert_same_rotation(A, B, tol=TOL):
    err = frobenius(A, B)
    assert np.all(err <= tol), f"largest Frobenius difference {err.max():.3e} > {tol:.0e}"


# --- sequences -------------------------------------------------------------


def test_the_twelve_sequences():
    expected = {"".join(s) for s in itertools.product("xyz", repeat=3) if s[0] != s[1] and s[1] != s[2]}
    assert set(EULER_SEQUENCES) == expected and len(EULER_SEQUENCES) == 12
    assert all(len(set(s)) == 3 for s in TAIT_BRYAN_SEQUENCES)
    assert all(s[0] == s[2] for s in PROPER_EULER_SEQUENCES)
    assert parse_sequence("zxy") == (2, 0, 1)


# --- angles to rotations ---------------------------------------------------


@conventions
def test_euler_to_matrix_is_the_product_of_elemental_rotations(seq, extrinsic):
    a = random_angles(50, 1)
    Ri, Rj, Rk = (rot_axis(seq[n], a[:, n]) for n in range(3))
    expected = Rk @ Rj @ Ri if extrinsic else Ri @ Rj @ Rk
    np.testing.assert_allclose(euler_to_matrix(a, seq, extrinsic=extrinsic), expected, rtol=0, atol=1e-15)


def test_euler_to_matrix_hand_cases():
    a, b, c = 0.1, 0.2, 0.3
    Rx, Ry, Rz = rot_axis("x", a), rot_axis("y", b), rot_axis("z", c)
    np.testing.assert_allclose(euler_to_matrix([a, b, c], "xyz"), Rx @ Ry @ Rz, atol=1e-15)
    np.testing.assert_allclose(euler_to_matrix([a, b, c], "xyz", extrinsic=True), Rz @ Ry @ Rx, atol=1e-15)
    # 90° about z, then (moving) 90° about the new x: e_x -> e_y, e_y -> e_z, e_z -> e_x.
    R = euler_to_matrix([np.pi / 2, np.pi / 2, 0.0], "zxz")
    np.testing.assert_allclose(R, [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=1e-15)


@conventions
def test_euler_to_matrix_matches_scipy(seq, extrinsic):
    a = random_angles(200, 2)
    expected = Rotation.from_euler(scipy_seq(seq, extrinsic), a).as_matrix()
    np.testing.assert_allclose(euler_to_matrix(a, seq, extrinsic=extrinsic), expected, rtol=0, atol=1e-14)


@conventions
def test_euler_to_quat_matches_scipy_up_to_sign(seq, extrinsic):
    a = random_angles(200, 3)
    q = euler_to_quat(a, seq, extrinsic=extrinsic)
    expected = Rotation.from_euler(scipy_seq(seq, extrinsic), a).as_quat(scalar_first=True)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-15)
    sign = np.sign(np.sum(q * expected, axis=-1, keepdims=True))
    np.testing.assert_allclose(q, sign * expected, rtol=0, atol=1e-14)


@conventions
def test_euler_to_quat_and_euler_to_matrix_agree(seq, extrinsic):
    a = random_angles(200, 4)
    assert_same_rotation(
        quat_to_matrix(euler_to_quat(a, seq, extrinsic=extrinsic)), euler_to_matrix(a, seq, extrinsic=extrinsic)
    )


@pytest.mark.parametrize("seq", EULER_SEQUENCES)
def test_intrinsic_is_extrinsic_reversed(seq):
    a = random_angles(20, 5)
    R = euler_to_matrix(a, seq)
    np.testing.assert_allclose(euler_to_matrix(a[:, ::-1], seq[::-1], extrinsic=True), R, atol=1e-15)
    np.testing.assert_allclose(
        matrix_to_euler(R, seq[::-1], extrinsic=True)[:, ::-1], matrix_to_euler(R, seq), atol=1e-15
    )


# --- rotations to angles ---------------------------------------------------


@conventions
def test_matrix_to_euler_round_trip_random(seq, extrinsic):
    R = random_matrices(500, 6)
    angles = matrix_to_euler(R, seq, extrinsic=extrinsic)
    assert_same_rotation(euler_to_matrix(angles, seq, extrinsic=extrinsic), R)


@conventions
@pytest.mark.parametrize("offset", OFFSETS)
def test_round_trip_at_and_near_gimbal_lock(seq, extrinsic, offset):
    a = random_angles(100, 7)
    for middle in lock_middles(seq):
        a[:, 1] = middle + offset
        R = euler_to_matrix(a, seq, extrinsic=extrinsic)
        angles = matrix_to_euler(R, seq, extrinsic=extrinsic)
        assert_same_rotation(euler_to_matrix(angles, seq, extrinsic=extrinsic), R)
        q = euler_to_quat(a, seq, extrinsic=extrinsic)
        angles_q = quat_to_euler(q, seq, extrinsic=extrinsic)
        assert_same_rotation(euler_to_matrix(angles_q, seq, extrinsic=extrinsic), R)


@conventions
def test_round_trip_on_exactly_locked_matrices(seq, extrinsic):
    """Middle rotation with exact cos/sin (0, ±1), so the matrix is locked up to one rounding."""
    a = random_angles(50, 8)
    first, last = (seq[2], seq[0]) if extrinsic else (seq[0], seq[2])
    middle_cs = [(0.0, 1.0), (0.0, -1.0)] if seq in TAIT_BRYAN_SEQUENCES else [(1.0, 0.0), (-1.0, 0.0)]
    for cos, sin in middle_cs:
        # The product is written in matrix order: intrinsic R_i R_j R_k, extrinsic R_k R_j R_i.
        outer_left, outer_right = (a[:, 2], a[:, 0]) if extrinsic else (a[:, 0], a[:, 2])
        R = rot_axis(first, outer_left) @ exact_elemental(seq[1], cos, sin) @ rot_axis(last, outer_right)
        angles = matrix_to_euler(R, seq, extrinsic=extrinsic)
        assert_same_rotation(euler_to_matrix(angles, seq, extrinsic=extrinsic), R)


def exactly_locked_quats(seq, extrinsic, n, seed):
    """Quaternions whose Bernardes-Viollet components are exactly degenerate for ``seq``.

    One outer angle is 0 and the middle elemental quaternion has exact
    components (any norm is a valid rotation): ``(1, ±e_j)`` for ±90° about
    ``e_j`` (Tait-Bryan), ``(0, e_j)`` for 180° (proper Euler). Proper Euler at
    middle angle 0 is a single rotation about the outer axis.
    """
    t = np.random.default_rng(seed).uniform(-np.pi, np.pi, n)
    j = "xyz".index(seq[1])
    e_j = np.eye(4)[1 + j]
    outer_axis = seq[2] if not extrinsic else seq[0]  # the one whose angle we keep
    outer = np.zeros((n, 4))
    outer[:, 0] = np.cos(t / 2)
    outer[:, 1 + "xyz".index(outer_axis)] = np.sin(t / 2)
    if seq in TAIT_BRYAN_SEQUENCES:
        middles = [np.eye(4)[0] + e_j, np.eye(4)[0] - e_j]
    else:
        middles = [np.eye(4)[0], e_j]
    # Intrinsic i j k: q = q_i q_j q_k, keep q_k; extrinsic i j k: q = q_k q_j q_i, keep q_i.
    return [quat_mul(m, outer) for m in middles]


@conventions
def test_exact_lock_sets_third_angle_to_zero(seq, extrinsic):
    for q in exactly_locked_quats(seq, extrinsic, 50, 9):
        angles = quat_to_euler(q, seq, extrinsic=extrinsic)
        assert np.all(angles[:, 2] == 0.0), "at exact gimbal lock the third angle is 0"
        middle = angles[:, 1]
        assert np.all(np.min([np.abs(middle - m) for m in lock_middles(seq)], axis=0) <= 1e-15)
        assert_same_rotation(euler_to_matrix(angles, seq, extrinsic=extrinsic), quat_to_matrix(q))


@conventions
def test_no_snapping_just_off_lock(seq, extrinsic):
    """1e-9 from lock the third angle is the true one, not snapped to 0."""
    a = random_angles(50, 10)
    a[:, 1] = lock_middles(seq)[0] + 1e-9
    angles = matrix_to_euler(euler_to_matrix(a, seq, extrinsic=extrinsic), seq, extrinsic=extrinsic)
    assert np.all(angles[:, 2] != 0.0)


@ignore_scipy_lock_warning
@conventions
def test_more_accurate_than_scipy_near_lock(seq, extrinsic, record_property):
    """scipy snaps the third angle to 0 within 1e-7 of lock and loses ~1e-9; we keep 1e-12."""
    a = random_angles(200, 11)
    a[:, 1] = lock_middles(seq)[0] + 1e-9
    R = euler_to_matrix(a, seq, extrinsic=extrinsic)
    ours = frobenius(euler_to_matrix(matrix_to_euler(R, seq, extrinsic=extrinsic), seq, extrinsic=extrinsic), R)
    s = scipy_seq(seq, extrinsic)
    theirs = frobenius(Rotation.from_euler(s, Rotation.from_matrix(R).as_euler(s)).as_matrix(), R)
    record_property("scipy_max_frobenius_error", float(theirs.max()))
    record_property("our_max_frobenius_error", float(ours.max()))
    assert ours.max() <= TOL, f"ours {ours.max():.2e}, scipy {theirs.max():.2e}"


@conventions
def test_quat_to_euler_agrees_with_matrix_to_euler(seq, extrinsic):
    rng = np.random.default_rng(12)
    q = rng.normal(size=(300, 4)) * rng.uniform(0.1, 10.0, (300, 1))  # any non-zero norm
    R = Rotation.from_quat(q, scalar_first=True).as_matrix()
    from_q = quat_to_euler(q, seq, extrinsic=extrinsic)
    from_R = matrix_to_euler(R, seq, extrinsic=extrinsic)
    assert_same_rotation(euler_to_matrix(from_q, seq, extrinsic=extrinsic), R)
    assert_same_rotation(euler_to_matrix(from_R, seq, extrinsic=extrinsic), R)
    # Same angles too (away from the ±π seam of the outer angles), and for -q.
    wrapped = np.angle(np.exp(1j * (from_q - from_R)))
    np.testing.assert_allclose(wrapped, 0.0, atol=1e-10)
    np.testing.assert_allclose(np.angle(np.exp(1j * (quat_to_euler(-q, seq, extrinsic) - from_q))), 0.0, atol=1e-12)


@ignore_scipy_lock_warning
@conventions
def test_angle_ranges(seq, extrinsic):
    a = random_angles(100, 13)
    lock_cases = []
    for middle, offset in itertools.product(lock_middles(seq), OFFSETS):
        b = a.copy()
        b[:, 1] = middle + offset
        lock_cases.append(b)
    R = np.concatenate([random_matrices(1000, 14), euler_to_matrix(np.concatenate(lock_cases), seq, extrinsic)])
    angles = matrix_to_euler(R, seq, extrinsic=extrinsic)
    outer = angles[:, [0, 2]]
    assert np.all((outer > -np.pi) & (outer <= np.pi))
    lo, hi = (-np.pi / 2, np.pi / 2) if seq in TAIT_BRYAN_SEQUENCES else (0.0, np.pi)
    assert np.all((angles[:, 1] >= lo) & (angles[:, 1] <= hi))


@conventions
def test_angles_equal_scipys_away_from_lock(seq, extrinsic):
    R = random_matrices(1000, 15)
    s = scipy_seq(seq, extrinsic)
    expected = Rotation.from_matrix(R).as_euler(s)
    away = np.min([np.abs(expected[:, 1] - m) for m in lock_middles(seq)], axis=0) > 1e-3
    assert away.sum() > 900
    np.testing.assert_allclose(matrix_to_euler(R[away], seq, extrinsic=extrinsic), expected[away], rtol=0, atol=1e-10)


# --- properties ------------------------------------------------------------

unit_quats = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 1e-3)
angle = st.floats(-2 * np.pi, 2 * np.pi)


@settings(max_examples=200, deadline=None)
@given(q=unit_quats, seq=st.sampled_from(EULER_SEQUENCES), extrinsic=st.booleans())
def test_property_matrix_round_trip(q, seq, extrinsic):
    R = Rotation.from_quat(q, scalar_first=True).as_matrix()
    assert_same_rotation(euler_to_matrix(matrix_to_euler(R, seq, extrinsic), seq, extrinsic), R)


@settings(max_examples=200, deadline=None)
@given(
    a0=angle,
    a2=angle,
    offset=st.sampled_from(OFFSETS) | st.floats(-1e-6, 1e-6),
    lock=st.integers(0, 1),
    seq=st.sampled_from(EULER_SEQUENCES),
    extrinsic=st.booleans(),
)
def test_property_round_trip_near_lock(a0, a2, offset, lock, seq, extrinsic):
    angles = [a0, lock_middles(seq)[lock] + offset, a2]
    R = euler_to_matrix(angles, seq, extrinsic)
    assert_same_rotation(euler_to_matrix(matrix_to_euler(R, seq, extrinsic), seq, extrinsic), R)
    q = euler_to_quat(angles, seq, extrinsic)
    assert_same_rotation(euler_to_matrix(quat_to_euler(q, seq, extrinsic), seq, extrinsic), R)


# --- shapes ----------------------------------------------------------------


def test_broadcasting_over_leading_dimensions():
    a = random_angles(5 * 6, 16).reshape(5, 6, 3)
    R = euler_to_matrix(a, "zyx")
    assert R.shape == (5, 6, 3, 3)
    assert euler_to_matrix(a[:, :1], "zyx").shape == (5, 1, 3, 3)
    assert euler_to_matrix([0.1, 0.2, 0.3], "zyx").shape == (3, 3)
    assert euler_to_matrix(np.zeros((0, 3)), "zyx").shape == (0, 3, 3)
    np.testing.assert_allclose(R[2, 3], euler_to_matrix(a[2, 3], "zyx"), atol=0)
    q = euler_to_quat(a, "zxz", extrinsic=True)
    assert q.shape == (5, 6, 4)
    np.testing.assert_allclose(q[4, 1], euler_to_quat(a[4, 1], "zxz", extrinsic=True), atol=0)
    back = matrix_to_euler(R, "zyx")
    assert back.shape == (5, 6, 3)
    np.testing.assert_allclose(back[1, 5], matrix_to_euler(R[1, 5], "zyx"), atol=0)
    assert quat_to_euler(q[:, :1], "zxz", extrinsic=True).shape == (5, 1, 3)
    assert quat_to_euler([1.0, 0.0, 0.0, 0.0], "xyz").shape == (3,)


# --- bad input -------------------------------------------------------------

ALL_FUNCTIONS = [
    (euler_to_matrix, np.zeros(3)),
    (euler_to_quat, np.zeros(3)),
    (matrix_to_euler, np.eye(3)),
    (quat_to_euler, np.array([1.0, 0.0, 0.0, 0.0])),
]
function_and_input = pytest.mark.parametrize(("fn", "x"), ALL_FUNCTIONS, ids=[fn.__name__ for fn, _ in ALL_FUNCTIONS])


@function_and_input
@pytest.mark.parametrize(
    ("seq", "message"),
    [
        ("XYZ", r"lower case.*valid sequences: xyz"),
        ("xxy", r"same axis.*consecutive axes must differ"),
        ("xyy", r"same axis"),
        ("xy", r"exactly 3 letters"),
        ("xyzx", r"exactly 3 letters"),
        ("abc", r"only the letters 'x', 'y', 'z'"),
        ("", r"exactly 3 letters"),
        (123, r"must be a string"),
    ],
)
def test_invalid_sequence(fn, x, seq, message):
    with pytest.raises(ValueError, match=message):
        fn(x, seq)


@pytest.mark.parametrize(
    ("fn", "x", "message"),
    [
        (euler_to_matrix, np.zeros(2), r"angles must be an array of shape \(\.\.\., 3\)"),
        (euler_to_quat, np.zeros((4, 4)), r"angles must be an array of shape \(\.\.\., 3\)"),
        (euler_to_matrix, [0.1, np.nan, 0.2], r"NaN or inf"),
        (euler_to_quat, [0.1, np.inf, 0.2], r"NaN or inf"),
        (euler_to_matrix, "abc", r"numeric"),
        (matrix_to_euler, np.eye(4), r"shape \(\.\.\., 3, 3\)"),
        (matrix_to_euler, 2 * np.eye(3), r"not a rotation matrix"),
        (matrix_to_euler, -np.eye(3), r"not a rotation matrix.*determinant"),
        (matrix_to_euler, np.full((3, 3), np.nan), r"NaN or inf"),
        (quat_to_euler, np.zeros(4), r"zero quaternion"),
        (quat_to_euler, np.zeros(3), r"shape \(\.\.\., 4\)"),
        (quat_to_euler, [1.0, 0.0, np.nan, 0.0], r"NaN or inf"),
    ],
)
def test_invalid_arrays(fn, x, message):
    with pytest.raises(ValueError, match=message):
        fn(x, "xyz")


@conventions
def test_other_euler_angles_is_the_same_rotation_and_a_different_triple(seq, extrinsic):
    from artanim_ref.euler import other_euler_angles

    angles = random_angles(50, 7)
    other = other_euler_angles(angles, seq)
    scipy_name = scipy_seq(seq, extrinsic)
    same = Rotation.from_euler(scipy_name, angles) * Rotation.from_euler(scipy_name, other).inv()
    np.testing.assert_allclose(same.magnitude(), 0.0, atol=1e-12)
    assert np.all(np.abs(other) <= np.pi) and np.all(np.abs(other - angles).max(axis=-1) > 1.0)


def test_other_euler_angles_of_the_tumbling_end_pose():
    from artanim_ref.euler import other_euler_angles

    # 150° about (1, 1, 1): the xyz triple (-126.2°, 65.6°, -126.2°) and its partner, derived by hand
    angles = np.radians([-126.2, 65.6, -126.2])
    np.testing.assert_allclose(np.degrees(other_euler_angles(angles, "xyz")), [53.8, 114.4, 53.8], atol=1e-9)
    np.testing.assert_allclose(np.degrees(other_euler_angles(np.radians([10.0, 40.0, -30.0]), "zxz")),
                               [-170.0, -40.0, 150.0], atol=1e-9)
