"""Homogeneous rigid transforms against hand-built matrices."""

import numpy as np
import pytest
from rotation_helpers import assert_close, random_unit_quats, scipy_rot

import artanim_ref as ref


def hand_transform(R, t):
    T = np.zeros(np.broadcast_shapes(np.shape(R)[:-2], np.shape(t)[:-1]) + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = t
    T[..., 3, 3] = 1.0
    return T


@pytest.fixture
def Rt(rng):
    R = scipy_rot(random_unit_quats(rng, 20)).as_matrix()
    t = rng.normal(size=(20, 3)) * 5
    return R, t


def test_make_transform_layout(Rt):
    R, t = Rt
    np.testing.assert_array_equal(ref.make_transform(R, t), hand_transform(R, t))


def test_make_transform_defaults():
    np.testing.assert_array_equal(ref.make_transform(), np.eye(4))
    np.testing.assert_array_equal(ref.make_transform(t=[1.0, 2, 3])[:3, 3], [1.0, 2, 3])
    np.testing.assert_array_equal(ref.make_transform(R=ref.rot_z(0.5))[:3, 3], 0.0)


def test_translation():
    T = ref.translation([1.0, -2.0, 3.0])
    expected = np.eye(4)
    expected[:3, 3] = [1.0, -2.0, 3.0]
    np.testing.assert_array_equal(T, expected)


def test_transform_points_is_R_p_plus_t(Rt, rng):
    R, t = Rt
    p = rng.normal(size=(20, 3))
    out = ref.transform_points(ref.make_transform(R, t), p)
    assert_close(out, np.einsum("nij,nj->ni", R, p) + t, atol=1e-13)
    homogeneous = np.concatenate([p, np.ones((20, 1))], axis=-1)
    assert_close(out, np.einsum("nij,nj->ni", hand_transform(R, t), homogeneous)[:, :3], atol=1e-13)


def test_transform_points_hand_case():
    # Rotate 90° about z, then move by (1, 0, 0): x -> y -> (1, 1, 0).
    T = ref.make_transform(ref.rot_z(np.pi / 2), [1.0, 0, 0])
    assert_close(ref.transform_points(T, [1.0, 0, 0]), [1.0, 1.0, 0.0], atol=1e-15)


def test_transform_compose_applies_the_last_first(Rt, rng):
    R, t = Rt
    A = ref.make_transform(R[:10], t[:10])
    B = ref.make_transform(R[10:], t[10:])
    p = rng.normal(size=(10, 3))
    AB = ref.transform_compose(A, B)
    assert_close(AB, np.einsum("nij,njk->nik", A, B), atol=1e-13)
    assert_close(ref.transform_points(AB, p), ref.transform_points(A, ref.transform_points(B, p)), atol=1e-13)


def test_transform_compose_hand_order():
    # translate then rotate is not rotate then translate
    Tt, Tr = ref.translation([1.0, 0, 0]), ref.make_transform(ref.rot_z(np.pi / 2))
    assert_close(ref.transform_points(ref.transform_compose(Tr, Tt), [0.0, 0, 0]), [0.0, 1.0, 0.0], atol=1e-15)
    assert_close(ref.transform_points(ref.transform_compose(Tt, Tr), [0.0, 0, 0]), [1.0, 0.0, 0.0], atol=1e-15)


def test_transform_compose_many_and_one(Rt):
    R, t = Rt
    Ts = [ref.make_transform(R[i], t[i]) for i in range(4)]
    assert_close(ref.transform_compose(*Ts), Ts[0] @ Ts[1] @ Ts[2] @ Ts[3], atol=1e-12)
    np.testing.assert_array_equal(ref.transform_compose(Ts[0]), Ts[0])


def test_transform_inv_is_hand_inverse(Rt):
    R, t = Rt
    T = ref.make_transform(R, t)
    Rinv = np.swapaxes(R, -1, -2)
    expected = hand_transform(Rinv, -np.einsum("nij,nj->ni", Rinv, t))
    assert_close(ref.transform_inv(T), expected, atol=1e-14)
    assert_close(ref.transform_inv(T) @ T, np.broadcast_to(np.eye(4), T.shape), atol=1e-13)
    assert_close(T @ ref.transform_inv(T), np.broadcast_to(np.eye(4), T.shape), atol=1e-13)
    assert_close(ref.transform_inv(T), np.linalg.inv(T), atol=1e-13)


def test_transforms_broadcast(rng):
    R = scipy_rot(random_unit_quats(rng, 5)).as_matrix().reshape(5, 1, 3, 3)
    t = rng.normal(size=(1, 6, 3))
    T = ref.make_transform(R, t)
    assert T.shape == (5, 6, 4, 4)
    p = rng.normal(size=(6, 3))
    assert ref.transform_points(T, p).shape == (5, 6, 3)
    assert ref.transform_points(T[0, 0], rng.normal(size=(7, 3))).shape == (7, 3)
    assert ref.transform_compose(T[:, :1], T[:1, :]).shape == (5, 6, 4, 4)
    assert ref.transform_inv(T).shape == (5, 6, 4, 4)


def test_as_transform_rejects_non_rigid():
    T = np.eye(4)
    T[3, 0] = 0.5
    with pytest.raises(ValueError, match="last row"):
        ref.transform_inv(T)
    S = np.diag([2.0, 1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match="not a rotation matrix"):
        ref.transform_points(S, [0.0, 0, 0])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 4, 4\)"):
        ref.transform_inv(np.eye(3))


def test_transform_compose_needs_an_argument():
    with pytest.raises(ValueError, match="at least one"):
        ref.transform_compose()
