"""Comparators: how a received answer is judged against the reference.

Each factory returns ``compare(expected, received, case) -> Comparison``.
Comparators never raise on a bad answer (wrong type, wrong shape, NaN): they
say what is wrong in ``Comparison.detail``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from autograder.exercise import Case, Comparator, Comparison


def _as_float_array(received, expected_shape) -> tuple[np.ndarray | None, str]:
    try:
        arr = np.asarray(received, dtype=float)
    except (TypeError, ValueError):
        return None, f"expected an array of shape {expected_shape}, got {type(received).__name__}"
    if arr.shape != tuple(expected_shape):
        return None, f"expected shape {tuple(expected_shape)}, got shape {arr.shape}"
    if not np.all(np.isfinite(arr)):
        return None, "the answer contains NaN or inf"
    return arr, ""


def allclose(atol: float = 1e-9, rtol: float = 1e-9) -> Comparator:
    """Element-wise closeness, ``|r - e| <= atol + rtol |e|``, with equal shapes."""

    def compare(expected, received, case: Case) -> Comparison:
        exp = np.asarray(expected, dtype=float)
        arr, why = _as_float_array(received, exp.shape)
        if arr is None:
            return Comparison(False, why)
        err = np.abs(arr - exp)
        ok = bool(np.all(err <= atol + rtol * np.abs(exp)))
        return Comparison(ok, "" if ok else f"largest difference {err.max():.3g}")

    return compare


def same_quaternion_rotation(atol: float = 1e-9) -> Comparator:
    """Quaternions ``(..., 4)`` compared as rotations: ``q`` and ``-q`` are equal."""

    def compare(expected, received, case: Case) -> Comparison:
        exp = np.asarray(expected, dtype=float)
        arr, why = _as_float_array(received, exp.shape)
        if arr is None:
            return Comparison(False, why)
        err = np.minimum(np.abs(arr - exp).max(axis=-1), np.abs(arr + exp).max(axis=-1))
        ok = bool(np.all(err <= atol))
        return Comparison(ok, "" if ok else f"largest difference (up to sign) {err.max():.3g}")

    return compare


def same_rotation_via(to_matrix: Callable, atol: float = 1e-9) -> Comparator:
    """Compare answers by the rotation matrices ``to_matrix(answer, case)`` they give.

    Use for representations with several valid answers, e.g. Euler angles at
    gimbal lock: ``same_rotation_via(lambda a, c: euler_to_matrix(a, c.args[1]))``.
    """

    def compare(expected, received, case: Case) -> Comparison:
        exp = np.asarray(expected, dtype=float)
        arr, why = _as_float_array(received, exp.shape)
        if arr is None:
            return Comparison(False, why)
        err = np.abs(to_matrix(arr, case) - to_matrix(exp, case)).max()
        ok = bool(err <= atol)
        return Comparison(ok, "" if ok else f"the rotations differ by up to {err:.3g}")

    return compare


def each(*parts: Comparator) -> Comparator:
    """Compare a tuple answer element by element, one comparator per element."""

    def compare(expected, received, case: Case) -> Comparison:
        if not isinstance(received, (tuple, list)) or len(received) != len(parts):
            return Comparison(False, f"expected a tuple of {len(parts)} values")
        for i, (part, exp, rec) in enumerate(zip(parts, expected, received, strict=True)):
            result = part(exp, rec, case)
            if not result.ok:
                return Comparison(False, f"element {i}: {result.detail}")
        return Comparison(True)

    return compare
