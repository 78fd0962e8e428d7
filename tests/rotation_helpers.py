"""Hypothesis strategies, random samplers and oracles shared by the rotation tests.

Every oracle here is independent of ``artanim_ref``: scipy's ``Rotation``
(always with ``scalar_first=True``) or plain numpy. Rotations are compared with
the public helpers of :mod:`artanim_ref.testing` (``assert_same_rotation`` for
quaternions up to sign), which tests/test_testing.py checks against scipy.
"""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

COORDINATE_AXES = np.eye(3)


# --- hypothesis strategies -------------------------------------------------

# Subnormal components are left to explicit tests; here they would only test underflow.
_component = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False, allow_subnormal=False)


def _raw_quaternions():
    return st.tuples(_component, _component, _component, _component).map(np.array).filter(
        lambda q: np.linalg.norm(q) > 0.1
    )


def unit_quaternions():
    """Unit quaternions ``(4,)``, scalar first, with either sign of ``w``."""
    return _raw_quaternions().map(lambda q: q / np.linalg.norm(q))


def quaternions(min_norm: float = 0.1, max_norm: float = 10.0):
    """Non-zero quaternions ``(4,)`` of norm in ``[min_norm, max_norm]`` (not unit in general)."""
    return st.tuples(unit_quaternions(), st.floats(min_norm, max_norm)).map(lambda pair: pair[0] * pair[1])


def axes():
    """Unit 3-vectors."""
    return (
        st.tuples(_component, _component, _component)
        .map(np.array)
        .filter(lambda v: np.linalg.norm(v) > 0.1)
        .map(lambda v: v / np.linalg.norm(v))
    )


def vectors(max_abs: float = 10.0):
    """3-vectors with components in ``[-max_abs, max_abs]``."""
    c = st.floats(-max_abs, max_abs, allow_nan=False, allow_infinity=False)
    return st.tuples(c, c, c).map(np.array)


def angles(max_abs: float = 2 * np.pi):
    """Angles in radians in ``[-max_abs, max_abs]``."""
    return st.floats(-max_abs, max_abs, allow_nan=False, allow_infinity=False)


# --- random samplers ------------------------------------------------------


def random_unit_quats(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` uniformly distributed unit quaternions ``(n, 4)``, both signs of ``w``."""
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def random_quats(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` quaternions ``(n, 4)`` with norms spread over ``[0.2, 5]``."""
    return random_unit_quats(rng, n) * rng.uniform(0.2, 5.0, size=(n, 1))


def random_axes(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` unit 3-vectors ``(n, 3)``."""
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


# --- oracles and assertions -------------------------------------------------


def scipy_rot(q) -> Rotation:
    """scipy ``Rotation`` of scalar-first quaternions."""
    return Rotation.from_quat(np.asarray(q), scalar_first=True)


def scipy_quat(r: Rotation) -> np.ndarray:
    """Scalar-first quaternions of a scipy ``Rotation``."""
    return r.as_quat(scalar_first=True)


def hamilton(p, q) -> np.ndarray:
    """Hamilton product from its vector form, written independently of the code under test."""
    p, q = np.asarray(p, float), np.asarray(q, float)
    pw, pv = p[..., 0], p[..., 1:]
    qw, qv = q[..., 0], q[..., 1:]
    w = pw * qw - np.sum(pv * qv, axis=-1)
    v = pw[..., None] * qv + qw[..., None] * pv + np.cross(pv, qv)
    return np.concatenate([w[..., None], v], axis=-1)


def assert_close(actual, expected, atol: float = 1e-12, what: str = "values"):
    """``np.testing.assert_allclose`` with an absolute tolerance only and a named quantity."""
    np.testing.assert_allclose(actual, expected, rtol=0, atol=atol, err_msg=f"{what} differ")


def rotation_matrix_error(A, B) -> np.ndarray:
    """Frobenius norm of ``A - B`` per matrix."""
    return np.linalg.norm(np.asarray(A) - np.asarray(B), axis=(-2, -1))
