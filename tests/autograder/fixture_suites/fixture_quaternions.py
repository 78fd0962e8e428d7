"""A small fixture assignment for the autograder's own tests.

Built on ``artanim_ref``'s quaternion functions; registered only through
``ARTANIM_SUITE_PATH`` by the tests, never shipped as a course assignment.
"""

import numpy as np

import artanim_ref as ref
from autograder.exercise import Case, Exercise, Misconception
from autograder.student.compare import allclose, same_quaternion_rotation

ASSIGNMENT = "fixture_quaternions"

IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])


def _unit(rng, n=None):
    q = rng.normal(size=(4,) if n is None else (n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _pairs(rng):
    yield Case("identity times q", (IDENTITY, np.array([0.5, 0.5, 0.5, 0.5])))
    yield Case("i times j", (np.array([0.0, 1, 0, 0]), np.array([0.0, 0, 1, 0])))
    yield Case("batch of 3", (_unit(rng, 3), _unit(rng, 3)))
    for k in range(4):
        yield Case(f"random {k}", (_unit(rng), _unit(rng)))


def _single(rng, unit=True):
    yield Case("identity", (IDENTITY,))
    yield Case("w = 0", (np.array([0.0, 0.6, 0.0, 0.8]),))
    yield Case("batch of 3", (_unit(rng, 3) * (1 if unit else 2.5),))
    for k in range(4):
        yield Case(f"random {k}", (_unit(rng) * (1 if unit else rng.uniform(0.5, 3)),))


def _axis_angle(rng):
    yield Case("zero angle", (np.array([0.0, 0, 1]), 0.0))
    yield Case("90° about z", (np.array([0.0, 0, 1]), np.pi / 2))
    yield Case("near 180°", (np.array([1.0, 0, 0]), np.pi - 1e-6))
    yield Case("tiny angle", (np.array([0.0, 1, 0]), 1e-8))
    for k in range(3):
        axis = rng.normal(size=3)
        yield Case(f"random {k}", (axis / np.linalg.norm(axis), float(rng.uniform(-np.pi, np.pi))))


def _rotate(rng):
    yield Case("identity", (IDENTITY, np.array([1.0, 2, 3])))
    yield Case("90° about z turns x into y", (ref.axis_angle_to_quat([0, 0, 1], np.pi / 2),
                                              np.array([1.0, 0, 0])))
    for k in range(4):
        yield Case(f"random {k}", (_unit(rng), rng.normal(size=3)))


def _slerp(rng):
    q1 = ref.axis_angle_to_quat([0, 0, 1], 2.0)
    yield Case("t = 0", (IDENTITY, q1, 0.0))
    yield Case("t = 1", (IDENTITY, q1, 1.0))
    yield Case("antipodal ends (shortest path)", (IDENTITY, -q1, 0.5))
    yield Case("nearly equal ends", (IDENTITY, ref.axis_angle_to_quat([1, 0, 0], 1e-9), 0.3))
    for k in range(3):
        p, q = _unit(rng), _unit(rng)
        if np.dot(p, q) > 0:  # make the long way tempting
            q = -q
        yield Case(f"random {k}", (p, q, float(rng.uniform(0.1, 0.9))))


def _quat_mul_reversed(p, q):
    return ref.quat_mul(q, p)


def _to_xyzw(q):
    return np.concatenate([q[..., 1:], q[..., :1]], axis=-1)


def _long_way_slerp(q0, q1, t):
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    omega = np.arccos(np.clip(np.dot(q0, q1), -1, 1))
    if omega < 1e-9:
        return q0
    return (np.sin((1 - t) * omega) * q0 + np.sin(t * omega) * q1) / np.sin(omega)


EXERCISES = [
    Exercise(
        "quat_mul", 2, ref.quat_mul, _pairs, allclose(1e-9),
        (Misconception("reversed product order",
                       "Your product is q ⊗ p: Hamilton's product is not commutative; "
                       "check the order of the cross-product term.",
                       _quat_mul_reversed),),
        timeout=2.0),
    Exercise("quat_conj", 1, ref.quat_conj, _single, allclose(1e-12),
             (Misconception("negated scalar part",
                            "The conjugate keeps w and negates the vector part (x, y, z).",
                            lambda q: -ref.quat_conj(q)),),
             timeout=2.0),
    Exercise("quat_inv", 1, ref.quat_inv, lambda rng: _single(rng, unit=False), allclose(1e-9),
             (Misconception("not normalized",
                            "The inverse is q* / |q|², not q* / |q| (the slide's version).",
                            lambda q: ref.quat_conj(q) / ref.quat_norm(q)[..., None]),),
             timeout=2.0),
    Exercise("axis_angle_to_quat", 2, ref.axis_angle_to_quat, _axis_angle,
             same_quaternion_rotation(1e-9),
             (Misconception("xyzw order",
                            "Quaternions here are scalar first (w, x, y, z), not (x, y, z, w).",
                            lambda axis, angle: _to_xyzw(ref.axis_angle_to_quat(axis, angle))),
              Misconception("degrees for radians",
                            "The angle is in radians; do not convert it as if it were degrees.",
                            lambda axis, angle: ref.axis_angle_to_quat(axis, np.deg2rad(angle))),
              Misconception("full angle",
                            "A quaternion holds the half angle: w = cos(θ/2).",
                            lambda axis, angle: ref.axis_angle_to_quat(axis, 2 * angle))),
             timeout=2.0),
    Exercise("quat_rotate", 2, ref.quat_rotate, _rotate, allclose(1e-9),
             (Misconception("inverse rotation",
                            "You computed q* v q, which rotates the other way; use q v q*.",
                            lambda q, v: ref.quat_rotate(ref.quat_conj(q), v)),),
             timeout=2.0),
    Exercise("quat_to_matrix", 2, ref.quat_to_matrix, _single, allclose(1e-9),
             (Misconception("transposed matrix",
                            "Your matrix is the transpose (the row-vector form v' = v M); "
                            "we use column vectors, v' = R v.",
                            lambda q: np.swapaxes(ref.quat_to_matrix(q), -1, -2)),),
             timeout=2.0),
    Exercise("slerp", 2, ref.slerp, _slerp, same_quaternion_rotation(1e-8),
             (Misconception("long-way slerp",
                            "When q0 · q1 < 0, negate q1 first so slerp takes the shorter arc.",
                            _long_way_slerp),),
             timeout=2.0),
]
