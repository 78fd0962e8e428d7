"""Mistakes written the way a student writes them (not the suites' own wrong variants) are named by the
checks of notebooks 01 and 02, on the first case the student sees fail."""

import numpy as np
import pytest

from artanim_ref.rotations import rot_x, rot_y, rot_z
from artanim_ref.transforms import make_transform, transform_points, translation
from autograder.exercise import PUBLIC_SEED
from autograder.store import judge_one
from autograder.student.judge import call_with
from autograder.suites import euler_angles, hierarchies


def world_transforms_previous_joint(parents, local):
    local = np.asarray(local, dtype=float)
    world = np.empty_like(local)
    for j, p in enumerate(parents):
        world[..., j, :, :] = local[..., j, :, :] if p < 0 else world[..., j - 1, :, :] @ local[..., j, :, :]
    return world


def leg_sensor_position_hip_zyx(hip_position, angles, offsets, sensor):
    a, o = np.asarray(angles, dtype=float), np.asarray(offsets, dtype=float)
    T, R = translation, make_transform
    M = (T(hip_position) @ R(rot_z(a[..., 2]) @ rot_y(a[..., 1]) @ rot_x(a[..., 0]))
         @ T(o[0]) @ R(rot_x(a[..., 3]) @ rot_y(a[..., 4]) @ rot_z(a[..., 5]))
         @ T(o[1]) @ R(rot_x(a[..., 6]))
         @ T(o[2]) @ R(rot_x(a[..., 7]) @ rot_z(a[..., 8])))
    return transform_points(M, sensor)


def _rot(letter, angle):
    return {"x": rot_x, "y": rot_y, "z": rot_z}[letter](angle)


def euler_rate_jacobian_swapped_products(angles, seq, extrinsic=False):
    a = np.asarray(angles, dtype=float)
    e = {letter: np.broadcast_to(np.eye(3)[n], a.shape) for n, letter in enumerate("xyz")}
    i, j, k = seq
    if extrinsic:
        cols = [np.einsum("...ab,...b->...a", _rot(j, a[..., 1]) @ _rot(k, a[..., 2]), e[i]),
                np.einsum("...ab,...b->...a", _rot(k, a[..., 2]), e[j]), e[k]]
    else:
        cols = [e[i], np.einsum("...ab,...b->...a", _rot(i, a[..., 0]), e[j]),
                np.einsum("...ab,...b->...a", _rot(j, a[..., 1]) @ _rot(i, a[..., 0]), e[k])]
    return np.stack(cols, axis=-1)


def is_gimbal_locked_cos_only(angles, seq, tol=1e-6):
    middle = np.asarray(angles, dtype=float)[..., 1]
    return np.asarray(np.abs(np.abs(np.remainder(middle, 2 * np.pi) - np.pi) - np.pi / 2) <= tol)


MISTAKES = [
    (hierarchies.WORLD_TRANSFORMS, world_transforms_previous_joint, "previous joint instead of the parent (W[j-1])"),
    (hierarchies.LEG_SENSOR_POSITION, leg_sensor_position_hip_zyx, "hip's rotation in reversed order (Rz Ry Rx)"),
    (euler_angles.EULER_RATE_JACOBIAN, euler_rate_jacobian_swapped_products,
     "column products in the wrong order (R_j R_i e_k)"),
    (euler_angles.IS_GIMBAL_LOCKED, is_gimbal_locked_cos_only, "Tait-Bryan test for a proper Euler sequence"),
]


@pytest.mark.parametrize("exercise, student, expected", MISTAKES, ids=[m[2] for m in MISTAKES])
def test_first_failure_names_the_mistake(exercise, student, expected):
    results = [judge_one(exercise, case, call_with(student, case)) for case in exercise.make_cases(PUBLIC_SEED)]
    failures = [r for r in results if not r.passed]
    assert failures, f"{exercise.name}: the mistake passes every case"
    assert failures[0].misconception is not None, f"first failure ({failures[0].case.name}) is not diagnosed"
    assert failures[0].misconception.name == expected
