"""euler_lerp: linear interpolation of Euler-angle channels, checked against scipy."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import artanim_ref as ref


@pytest.mark.parametrize("seq", ["xyz", "zyx", "zxz"])
@pytest.mark.parametrize("extrinsic", [False, True])
def test_euler_lerp_matches_scipy_rotation_of_interpolated_angles(seq, extrinsic):
    rng = np.random.default_rng(3)
    q0, q1 = ref.quat_normalize(rng.normal(size=(2, 5, 4)))
    t = np.linspace(0, 1, 7)[:, None]
    scipy_seq = seq if extrinsic else seq.upper()
    e0 = Rotation.from_quat(q0, scalar_first=True).as_euler(scipy_seq)
    e1 = Rotation.from_quat(q1, scalar_first=True).as_euler(scipy_seq)
    want = Rotation.from_euler(scipy_seq, ((1 - t)[..., None] * e0 + t[..., None] * e1).reshape(-1, 3))
    got = ref.euler_lerp(q0, q1, t, seq, extrinsic).reshape(-1, 4)
    np.testing.assert_allclose(ref.quat_angle(got, want.as_quat(scalar_first=True)), 0, atol=1e-9)


def test_euler_lerp_ends_are_the_key_rotations_and_differs_from_slerp_for_a_tumble():
    q0 = ref.IDENTITY
    q1 = ref.axis_angle_to_quat([1.0, 1.0, 1.0], np.radians(150.0))
    ends = ref.euler_lerp(q0, q1, [0.0, 1.0])
    np.testing.assert_allclose(ref.quat_angle(ends, np.stack([q0, q1])), 0, atol=1e-12)
    middle = ref.quat_angle(ref.euler_lerp(q0, q1, 0.5), ref.slerp(q0, q1, 0.5))
    assert middle > np.radians(10), "a tumbling body's Euler path should leave the geodesic"
