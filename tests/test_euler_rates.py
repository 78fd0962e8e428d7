"""Tests of artanim_ref.euler_rates against oracles built on scipy's Rotation.

The angular velocity oracle differentiates scipy's rotation matrices by
central differences: world frame ``[ω]× = dR/dt R^T``, body frame
``[ω_b]× = R^T dR/dt``, ``ω`` read off the skew-symmetric part.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from artanim_ref.euler_rates import (
    distance_to_gimbal_lock,
    euler_rate_jacobian,
    gimbal_lock_angles,
    is_gimbal_locked,
    unreachable_axis,
)

TAIT_BRYAN = ["xyz", "xzy", "yxz", "yzx", "zxy", "zyx"]
PROPER = ["xyx", "xzx", "yxy", "yzy", "zxz", "zyz"]
SEQUENCES = TAIT_BRYAN + PROPER
BOTH = [(seq, ext) for seq in SEQUENCES for ext in (False, True)]


def scipy_matrix(angles, seq, extrinsic):
    """Rotation matrix; scipy spells intrinsic sequences in upper case."""
    return Rotation.from_euler(seq if extrinsic else seq.upper(), angles).as_matrix()


def vee(S):
    """The vector of the skew-symmetric part of S."""
    A = 0.5 * (S - S.T)
    return np.array([A[2, 1], A[0, 2], A[1, 0]])


def finite_difference_jacobian(angles, seq, extrinsic, frame="world", h=1e-5):
    R = scipy_matrix(angles, seq, extrinsic)
    columns = []
    for n in range(3):
        step = np.zeros(3)
        step[n] = h
        dR = (scipy_matrix(angles + step, seq, extrinsic) - scipy_matrix(angles - step, seq, extrinsic)) / (2 * h)
        columns.append(vee(dR @ R.T) if frame == "world" else vee(R.T @ dR))
    return np.stack(columns, axis=-1)


def random_angles(rng, n):
    return rng.uniform(-np.pi, np.pi, size=(n, 3))


@pytest.mark.parametrize("seq, extrinsic", BOTH)
@pytest.mark.parametrize("frame", ["world", "body"])
def test_jacobian_matches_finite_differences(seq, extrinsic, frame, rng):
    for angles in random_angles(rng, 5):
        expected = finite_difference_jacobian(angles, seq, extrinsic, frame)
        got = euler_rate_jacobian(angles, seq, extrinsic=extrinsic, frame=frame)
        np.testing.assert_allclose(got, expected, atol=1e-8)


@pytest.mark.parametrize("seq, extrinsic", BOTH)
def test_body_frame_is_world_frame_seen_from_the_body(seq, extrinsic, rng):
    angles = random_angles(rng, 4)
    R = scipy_matrix(angles, seq, extrinsic)
    world = euler_rate_jacobian(angles, seq, extrinsic)
    body = euler_rate_jacobian(angles, seq, extrinsic, frame="body")
    np.testing.assert_allclose(body, np.swapaxes(R, -1, -2) @ world, atol=1e-12)


@pytest.mark.parametrize("seq, extrinsic", BOTH)
def test_jacobian_broadcasts(seq, extrinsic, rng):
    angles = rng.uniform(-np.pi, np.pi, size=(2, 3, 3))
    J = euler_rate_jacobian(angles, seq, extrinsic)
    assert J.shape == (2, 3, 3, 3)
    for idx in np.ndindex(2, 3):
        np.testing.assert_array_equal(J[idx], euler_rate_jacobian(angles[idx], seq, extrinsic))


def test_slide_object_columns():
    # XYZ(0, 90°, 0), intrinsic: theta (x) and sigma (moving z) both turn about world x.
    J = euler_rate_jacobian([0.0, np.pi / 2, 0.0], "xyz")
    np.testing.assert_allclose(J[:, 0], [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(J[:, 2], [1, 0, 0], atol=1e-15)
    # Extrinsic (fixed-axes) xyz, the slides' row-vector reading: both turn about world z.
    J = euler_rate_jacobian([0.0, np.pi / 2, 0.0], "xyz", extrinsic=True)
    np.testing.assert_allclose(np.abs(J[:, 0]), [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(J[:, 2], [0, 0, 1], atol=1e-15)


@pytest.mark.parametrize("seq", SEQUENCES)
def test_lock_angles_are_where_first_and_third_angle_do_the_same(seq, rng):
    """Independent definition of a singularity: a 1-parameter family of angles, one rotation."""
    locks = gimbal_lock_angles(seq)
    assert locks.shape == (2,)
    outer = rng.uniform(-np.pi, np.pi, size=2)
    t = 0.7

    def collapses(middle):
        base = scipy_matrix([outer[0], middle, outer[1]], seq, False)
        return any(
            np.allclose(scipy_matrix([outer[0] + t, middle, outer[1] + s * t], seq, False), base, atol=1e-12)
            for s in (1, -1)
        )

    for middle in locks:
        assert collapses(middle)
        assert collapses(middle + 2 * np.pi)
        assert not collapses(middle + 0.3)
    assert not collapses(0.5 * (locks[0] + locks[1]))


def test_lock_angles_by_family():
    for seq in TAIT_BRYAN:
        np.testing.assert_array_equal(gimbal_lock_angles(seq), [-np.pi / 2, np.pi / 2])
    for seq in PROPER:
        np.testing.assert_array_equal(gimbal_lock_angles(seq), [0.0, np.pi])


@pytest.mark.parametrize("seq, extrinsic", BOTH)
def test_rank_two_exactly_at_lock(seq, extrinsic, rng):
    for middle in gimbal_lock_angles(seq):
        for outer in rng.uniform(-np.pi, np.pi, size=(3, 2)):
            angles = np.array([outer[0], middle, outer[1]])
            for frame in ("world", "body"):
                J = euler_rate_jacobian(angles, seq, extrinsic, frame=frame)
                assert np.linalg.matrix_rank(J) == 2
                s = np.linalg.svd(J, compute_uv=False)
                assert s[-1] < 1e-15 and s[1] > 0.5


@pytest.mark.parametrize("seq, extrinsic", BOTH)
def test_rank_three_elsewhere(seq, extrinsic, rng):
    angles = random_angles(rng, 200)
    angles = angles[distance_to_gimbal_lock(angles, seq) > 1e-3]
    for frame in ("world", "body"):
        J = euler_rate_jacobian(angles, seq, extrinsic, frame=frame)
        assert np.all(np.linalg.matrix_rank(J) == 3)
    # |det J| is the distance to the lock measured as |cos a1| or |sin a1|
    middle = angles[:, 1]
    expected = np.abs(np.sin(middle)) if seq[0] == seq[2] else np.abs(np.cos(middle))
    np.testing.assert_allclose(np.abs(np.linalg.det(J)), expected, atol=1e-12)
    # 1e-9 from lock is still rank 3, with the small singular value of that size
    near = np.array([0.4, gimbal_lock_angles(seq)[1] - 1e-9, -0.2])
    s = np.linalg.svd(euler_rate_jacobian(near, seq, extrinsic), compute_uv=False)
    assert np.linalg.matrix_rank(euler_rate_jacobian(near, seq, extrinsic)) == 3
    assert 0.3e-9 < s[-1] < 1e-9


@pytest.mark.parametrize("seq, extrinsic", BOTH)
def test_unreachable_axis_is_left_null_vector_at_lock(seq, extrinsic, rng):
    for middle in gimbal_lock_angles(seq):
        outer = rng.uniform(-np.pi, np.pi, size=2)
        angles = np.array([outer[0], middle, outer[1]])
        n = unreachable_axis(angles, seq, extrinsic)
        np.testing.assert_allclose(np.linalg.norm(n), 1.0)
        J = finite_difference_jacobian(angles, seq, extrinsic)
        np.testing.assert_allclose(n @ J, 0.0, atol=1e-8)


def test_unreachable_axis_of_the_slide_object():
    for middle in (np.pi / 2, -np.pi / 2):
        # fixed axes (the slides' convention): no rotation about world x
        n = unreachable_axis([0.0, middle, 0.0], "xyz", extrinsic=True)
        np.testing.assert_allclose(np.abs(n), [1, 0, 0], atol=1e-15)
        # moving axes: no rotation about world z, which is the object's own x axis
        n = unreachable_axis([0.0, middle, 0.0], "xyz")
        np.testing.assert_allclose(np.abs(n), [0, 0, 1], atol=1e-15)
        R = scipy_matrix([0.0, middle, 0.0], "xyz", False)
        np.testing.assert_allclose(np.abs(R[:, 0]), [0, 0, 1], atol=1e-15)


@pytest.mark.parametrize("seq", SEQUENCES)
def test_distance_and_is_locked(seq, rng):
    locks = gimbal_lock_angles(seq)
    middle = rng.uniform(-3 * np.pi, 3 * np.pi, size=500)
    angles = np.stack([np.zeros_like(middle), middle, np.ones_like(middle)], axis=-1)
    shifts = middle[:, None] - locks[None, :]
    expected = np.abs((shifts + np.pi) % (2 * np.pi) - np.pi).min(axis=1)
    np.testing.assert_allclose(distance_to_gimbal_lock(angles, seq), expected, atol=1e-7)

    at = np.array([0.2, locks[1], 0.3])
    assert is_gimbal_locked(at, seq)
    assert is_gimbal_locked(at + [0, 2 * np.pi, 0], seq)
    assert is_gimbal_locked(at + [0, 1e-9, 0], seq)
    assert not is_gimbal_locked(at + [0, 1e-9, 0], seq, tol=1e-10)
    assert not is_gimbal_locked(at + [0, 1e-3, 0], seq)
    assert is_gimbal_locked(at + [0, 1e-3, 0], seq, tol=2e-3)
    assert is_gimbal_locked(np.stack([at, at + [0, 0.5, 0]]), seq).tolist() == [True, False]


@pytest.mark.parametrize(
    "call",
    [
        lambda: euler_rate_jacobian([0.0, 0.0], "xyz"),
        lambda: euler_rate_jacobian([0.0, np.nan, 0.0], "xyz"),
        lambda: euler_rate_jacobian([0.0, 0.0, 0.0], "xxy"),
        lambda: euler_rate_jacobian([0.0, 0.0, 0.0], "XYZ"),
        lambda: euler_rate_jacobian([0.0, 0.0, 0.0], "xyz", frame="space"),
        lambda: euler_rate_jacobian([0.0, 0.0, 0.0], "xyz", extrinsic="yes"),
        lambda: gimbal_lock_angles("xy"),
        lambda: gimbal_lock_angles(3),
        lambda: is_gimbal_locked([0.0, 0.0, 0.0], "xyz", tol=-1.0),
        lambda: is_gimbal_locked([0.0, 0.0, 0.0], "abc"),
        lambda: unreachable_axis([[0.0, 0.0, 0.0, 0.0]], "xyz"),
    ],
)
def test_bad_input_raises_value_error(call):
    with pytest.raises(ValueError):
        call()
