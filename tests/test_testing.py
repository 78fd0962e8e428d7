"""The public assertion helpers accept exactly what they should and say why they fail."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from artanim_ref.testing import assert_same_euler_rotation, assert_same_rotation, assert_same_transform


def _scipy_quats(n, seed=7):
    return Rotation.random(n, random_state=seed).as_quat(scalar_first=True)


def test_same_rotation_accepts_each_quaternion_with_its_own_sign():
    q = _scipy_quats(6)
    signs = np.array([1, -1, 1, -1, -1, 1])[:, None]
    assert_same_rotation(q * signs, q, atol=0)


def test_same_rotation_rejects_another_rotation_and_names_the_worst_case():
    q = _scipy_quats(5)
    wrong = q.copy()
    wrong[3] = Rotation.from_quat(q[3], scalar_first=True).inv().as_quat(scalar_first=True)
    with pytest.raises(AssertionError, match=r"at index \(3,\); 1 of 5 differ") as err:
        assert_same_rotation(wrong, q)
    assert f"actual   [{wrong[3, 0]:.6f}" in str(err.value) and f"{q[3, 1]:.6f}" in str(err.value)


def test_same_rotation_tolerance_is_absolute():
    q = np.array([1.0, 0.0, 0.0, 0.0])
    assert_same_rotation(q + [0, 1e-7, 0, 0], q, atol=2e-7)
    with pytest.raises(AssertionError, match="differ by up to 1e-07"):
        assert_same_rotation(q + [0, 1e-7, 0, 0], q, atol=5e-8)


@pytest.mark.parametrize("bad, message", [
    ([1.0, 0.0, 0.0], r"shape \(\.\.\., 4\); got shape \(3,\)"),
    ([np.nan, 0.0, 0.0, 1.0], "NaN or inf"),
    (np.ones((2, 4)), "do not broadcast"),
])
def test_same_rotation_bad_input_is_a_value_error(bad, message):
    with pytest.raises(ValueError, match=message):
        assert_same_rotation(bad, np.ones((3, 4)))


def _transform(R, t):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def test_same_transform_reports_rotation_and_translation_separately():
    R = Rotation.from_rotvec([0.0, 0.0, 0.3]).as_matrix()
    T = _transform(R, [1.0, 2.0, 3.0])
    assert_same_transform(T.copy(), T, atol=0)
    with pytest.raises(AssertionError, match="rotation part by 0, translation part by 0.5$|translation part by 0.5\n"):
        assert_same_transform(_transform(R, [1.0, 2.5, 3.0]), T)
    with pytest.raises(AssertionError, match="bottom row by 1"):
        bad = T.copy()
        bad[3, 0] = 1.0
        assert_same_transform(bad, T)
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 4, 4\)"):
        assert_same_transform(np.eye(3), T)


def test_same_euler_rotation_accepts_any_valid_answer_at_gimbal_lock_and_only_those():
    # Intrinsic xyz at b = 90°: R = Rx(a + c) Ry(90°), so only a + c matters (scipy as the oracle).
    for a, c in [(0.5, 0.0), (0.1, 0.4), (-1.0, 1.5)]:
        R = Rotation.from_euler("XYZ", [a, np.pi / 2, c]).as_matrix()
        assert np.allclose(R, Rotation.from_euler("XYZ", [0.5, np.pi / 2, 0.0]).as_matrix())
        assert_same_euler_rotation([a, np.pi / 2, c], [0.5, np.pi / 2, 0.0], "xyz")
    with pytest.raises(AssertionError, match="xyz, intrinsic"):
        assert_same_euler_rotation([0.5, np.pi / 2, 0.1], [0.5, np.pi / 2, 0.0], "xyz")
    assert_same_euler_rotation([0.3, 0.2, 0.1 + 2 * np.pi], [0.3, 0.2, 0.1], "zyx", extrinsic=True)
    with pytest.raises(ValueError):
        assert_same_euler_rotation([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], "xxz")
