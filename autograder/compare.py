"""Comparators: how a received answer is judged against the reference.

Each factory returns ``compare(expected, received, case) -> Comparison``.
Comparators never raise on a bad answer (wrong type, wrong shape, NaN): they
say what is wrong in ``Comparison.detail``.

The comparators made here also say *where* a wrong answer differs: each
carries a ``mismatch`` function (the arrays as compared and which entries
differ) that :func:`explain` turns into words (the first differing joint,
row, column or entries, see :func:`autograder.formatting.differences`).
:func:`autograder.judge.judge` adds that to the detail of every failure, so
``check()`` and the grader's feedback show the same.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from autograder.exercise import Case, Comparator, Comparison
from autograder.formatting import angle, differences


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


def _attach(compare, mismatch):
    compare.mismatch = mismatch
    return compare


def explain(comparator: Comparator, expected, received, case: Case, *, columns: str | None = None,
            arg_names=None) -> str:
    """Where ``received`` differs from ``expected``, as ``comparator`` judges them.

    ``""`` when the comparator does not say (a suite's own comparator), when
    the answer could not be compared at all (its detail says why), or when the
    answer is a single value already shown in full. ``columns="joint"`` labels
    the columns of a Jacobian.

    Examples
    --------
    >>> compare = allclose(atol=1e-9)
    >>> explain(compare, np.eye(2), np.array([[1.0, 0.0], [0.5, 1.0]]), Case("c"))
    'only entry [1, 0] (row 1, column 0) differs: expected 0, received 0.5'
    """
    mismatch = getattr(comparator, "mismatch", None)
    if mismatch is None:
        return ""
    try:
        found = mismatch(expected, received, case, columns, arg_names)
        if found is None or isinstance(found, str):
            return found or ""
        exp, rec, bad = found
        return differences(exp, rec, bad, case, columns=columns, arg_names=arg_names)
    except Exception:  # explaining must never cost the student the verdict itself
        return ""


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

    def mismatch(expected, received, case, columns=None, arg_names=None):
        exp = np.asarray(expected, dtype=float)
        arr, _ = _as_float_array(received, exp.shape)
        if arr is None:
            return None
        return exp, arr, np.abs(arr - exp) > atol + rtol * np.abs(exp)

    return _attach(compare, mismatch)


def same_quaternion_rotation(atol: float = 1e-9) -> Comparator:
    """Quaternions ``(..., 4)`` compared as rotations: ``q`` and ``-q`` are equal."""

    def _errors(exp, arr):
        return np.minimum(np.abs(arr - exp).max(axis=-1), np.abs(arr + exp).max(axis=-1))

    def compare(expected, received, case: Case) -> Comparison:
        exp = np.asarray(expected, dtype=float)
        arr, why = _as_float_array(received, exp.shape)
        if arr is None:
            return Comparison(False, why)
        err = _errors(exp, arr)
        ok = bool(np.all(err <= atol))
        return Comparison(ok, "" if ok else f"largest difference (up to sign) {err.max():.3g}")

    def mismatch(expected, received, case, columns=None, arg_names=None):
        exp = np.asarray(expected, dtype=float)
        arr, _ = _as_float_array(received, exp.shape)
        if arr is None:
            return None
        return exp, arr, _errors(exp, arr) > atol

    return _attach(compare, mismatch)


def _rotation_angle(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray | None:
    """Angle of ``Ra^T Rb`` for rotation matrices ``(..., 3, 3)``; ``None`` if they are not rotations."""
    if Ra.shape[-2:] != (3, 3) or Rb.shape != Ra.shape:
        return None
    eye = np.eye(3)
    for R in (Ra, Rb):
        if np.abs(np.swapaxes(R, -1, -2) @ R - eye).max() > 1e-6:
            return None
    cos = (np.trace(np.swapaxes(Ra, -1, -2) @ Rb, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.arccos(np.clip(cos, -1.0, 1.0))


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
        Mr, Me = np.asarray(to_matrix(arr, case)), np.asarray(to_matrix(exp, case))
        err = np.abs(Mr - Me).max()
        ok = bool(err <= atol)
        if ok:
            return Comparison(True)
        turn = _rotation_angle(Me, Mr)
        if turn is None:
            return Comparison(False, f"the rotations differ by up to {err:.3g}")
        return Comparison(False, f"your answer's rotation is {angle(turn.max())} away from the expected one")

    def mismatch(expected, received, case, columns=None, arg_names=None):
        exp = np.asarray(expected, dtype=float)
        arr, _ = _as_float_array(received, exp.shape)
        if arr is None:
            return None
        Mr, Me = np.asarray(to_matrix(arr, case)), np.asarray(to_matrix(exp, case))
        bad = (np.abs(Mr - Me) > atol).any(axis=(-1, -2))
        if bad.shape != exp.shape[: bad.ndim]:
            return None
        return exp, arr, bad

    return _attach(compare, mismatch)


def same_points_via(to_points: Callable, atol: float = 1e-9, what: str = "joint positions") -> Comparator:
    """Compare answers by the points ``to_points(answer, case)`` they give, e.g. IK angles by joint positions.

    Several answers can be right (``θ`` and ``θ + 2π`` put the arm in the same
    place), so the answers are judged by the points, ``(..., P, d)``, and a
    wrong answer is explained by the points: "joint positions differ by up
    to 0.3: point 2 expected …, received …".
    """

    def _points(expected, received, case):
        exp = np.asarray(expected, dtype=float)
        arr, why = _as_float_array(received, exp.shape)
        if arr is None:
            return None, None, why
        return np.asarray(to_points(exp, case), dtype=float), np.asarray(to_points(arr, case), dtype=float), ""

    def compare(expected, received, case: Case) -> Comparison:
        Pe, Pr, why = _points(expected, received, case)
        if Pe is None:
            return Comparison(False, why)
        err = np.abs(Pr - Pe).max()
        ok = bool(err <= atol)
        return Comparison(ok, "" if ok else f"{what} differ by up to {err:.3g} (answers are compared by "
                                            f"the {what} they give)")

    def mismatch(expected, received, case, columns=None, arg_names=None):
        Pe, Pr, _ = _points(expected, received, case)
        if Pe is None:
            return None
        bad = (np.abs(Pr - Pe) > atol).any(axis=-1)
        return differences(Pe, Pr, bad, None, unit="joint" if what == "joint positions" else None)

    return _attach(compare, mismatch)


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

    def mismatch(expected, received, case, columns=None, arg_names=None):
        if not isinstance(received, (tuple, list)) or len(received) != len(parts):
            return None
        for part, exp, rec in zip(parts, expected, received, strict=True):
            if not part(exp, rec, case).ok:
                return explain(part, exp, rec, case, columns=columns, arg_names=arg_names)
        return None

    return _attach(compare, mismatch)
