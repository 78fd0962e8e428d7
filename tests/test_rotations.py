"""Elemental rotations rot_x, rot_y, rot_z against scipy and hand-derived cases."""

import numpy as np
import pytest
from rotation_helpers import assert_close, scipy_rot
from scipy.spatial.transform import Rotation

import artanim_ref as ref

ROT = {"x": ref.rot_x, "y": ref.rot_y, "z": ref.rot_z}
E = np.eye(3)


@pytest.mark.parametrize("axis", "xyz")
def test_rot_matches_scipy(rng, axis):
    a = rng.uniform(-2 * np.pi, 2 * np.pi, 100)
    assert_close(ROT[axis](a), Rotation.from_euler(axis, a[:, None]).as_matrix(), atol=1e-15 * 4, what=f"rot_{axis}")


@pytest.mark.parametrize(
    ("axis", "source", "target"),
    [("z", 0, 1), ("z", 1, 0), ("x", 1, 2), ("x", 2, 1), ("y", 2, 0), ("y", 0, 2)],
    ids=["z:x->y", "z:y->-x", "x:y->z", "x:z->-y", "y:z->x", "y:x->-z"],
)
def test_quarter_turns_are_right_handed(axis, source, target):
    """A quarter turn about each axis moves the next axis in the cycle x -> y -> z -> x onto the one after."""
    out = ROT[axis](np.pi / 2) @ E[source]
    sign = 1.0 if (source + 1) % 3 == target else -1.0
    assert_close(out, sign * E[target], atol=1e-15)


@pytest.mark.parametrize("axis", "xyz")
def test_rot_leaves_its_axis_fixed_and_is_a_rotation(rng, axis):
    a = rng.uniform(-4, 4, 50)
    R = ROT[axis](a)
    assert_close(R @ E["xyz".index(axis)], np.broadcast_to(E["xyz".index(axis)], (50, 3)), atol=0)
    assert_close(np.swapaxes(R, -1, -2) @ R, np.broadcast_to(E, R.shape), atol=1e-15 * 4)
    assert_close(np.linalg.det(R), 1.0, atol=1e-14)


@pytest.mark.parametrize("axis", "xyz")
def test_rot_agrees_with_axis_angle_quaternion(rng, axis):
    a = rng.uniform(-4, 4, 50)
    q = ref.axis_angle_to_quat(E["xyz".index(axis)], a)
    assert_close(ROT[axis](a), scipy_rot(q).as_matrix(), atol=1e-15 * 4)


@pytest.mark.parametrize("axis", "xyz")
def test_rot_shapes(axis):
    assert ROT[axis](0.3).shape == (3, 3)
    assert ROT[axis](np.zeros((5, 6))).shape == (5, 6, 3, 3)
    assert ROT[axis]([0.1, 0.2]).shape == (2, 3, 3)
    np.testing.assert_array_equal(ROT[axis](0.0), E)


def test_rot_angles_are_radians():
    assert_close(ref.rot_z(np.pi) @ [1.0, 0, 0], [-1.0, 0, 0], atol=1e-15)
    assert_close(ref.rot_z(90.0), Rotation.from_euler("z", 90.0).as_matrix(), atol=1e-15)


def test_rot_axis_is_the_general_form():
    for axis in "xyz":
        np.testing.assert_array_equal(ref.rot_axis(axis, 0.7), ROT[axis](0.7))


def test_rot_axis_rejects_unknown_axis():
    with pytest.raises(ValueError, match="axis must be 'x', 'y' or 'z'"):
        ref.rot_axis("w", 0.1)
    with pytest.raises(ValueError, match="axis must be"):
        ref.rot_axis("X", 0.1)
