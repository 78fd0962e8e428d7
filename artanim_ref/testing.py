"""Assertions for your own tests: is it the same rotation, the same transform?

Rotations have more than one representation, so ``np.testing.assert_allclose``
on the numbers is often the wrong test: ``q`` and ``-q`` are the same rotation,
and at gimbal lock infinitely many Euler angles give one rotation. These
helpers compare what the numbers *mean*, and when they fail the message says
by how much, where, and shows the worst case.

Each raises ``AssertionError`` when the values differ by more than ``atol``
(absolute, in the units of the compared numbers) and ``ValueError`` when the
inputs are not what the helper compares (wrong shape, NaN or inf).

Examples
--------
>>> import numpy as np
>>> import artanim_ref as ref
>>> from artanim_ref.testing import assert_same_rotation
>>> q = ref.axis_angle_to_quat([0, 0, 1], 0.5)
>>> assert_same_rotation(-q, q)                 # passes: the same rotation
"""

from __future__ import annotations

import numpy as np

from artanim_ref.euler import euler_to_matrix

__all__ = ["assert_same_euler_rotation", "assert_same_rotation", "assert_same_transform"]


def _as_finite(x, name: str, tail: tuple[int, ...]) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.shape[a.ndim - len(tail):] != tail or a.ndim < len(tail):
        wanted = "(..., " + ", ".join(map(str, tail)) + ")"
        raise ValueError(f"{name} must be an array of shape {wanted}; got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} contains NaN or inf")
    return a


def _broadcast(actual: np.ndarray, expected: np.ndarray, tail: int) -> tuple[np.ndarray, np.ndarray]:
    try:
        return np.broadcast_arrays(actual, expected)
    except ValueError:
        raise ValueError(
            f"actual {actual.shape[:actual.ndim - tail]} and expected {expected.shape[:expected.ndim - tail]} "
            "have leading shapes that do not broadcast"
        ) from None


def _where(flat_index: int, leading: tuple[int, ...]) -> str:
    return f" at index {tuple(int(i) for i in np.unravel_index(flat_index, leading))}" if leading else ""


def assert_same_rotation(actual, expected, atol: float = 1e-12) -> None:
    r"""Assert that quaternions represent the same rotations, whatever their signs.

    Passes when, for every quaternion,

    .. math:: \min(\lVert a - e \rVert_\infty,\; \lVert a + e \rVert_\infty) \le \mathrm{atol},

    each quaternion taking its own sign. The norms are compared as they are
    (normalize first to compare non-unit quaternions as rotations only).

    Parameters
    ----------
    actual, expected : array_like, shape (..., 4)
        Scalar-first quaternions; leading dimensions broadcast.
    atol : float
        Largest allowed component difference.

    Raises
    ------
    AssertionError
        With the largest difference, where it is, and both quaternions there.
    ValueError
        If either is not a finite ``(..., 4)`` array, or they do not broadcast.

    Examples
    --------
    >>> import numpy as np
    >>> import artanim_ref as ref
    >>> q = ref.axis_angle_to_quat([1, 0, 0], 2.0)
    >>> assert_same_rotation(ref.matrix_to_quat(ref.quat_to_matrix(q)), q)   # w >= 0 back, either sign is fine
    >>> assert_same_rotation(ref.quat_conj(q), q)      # the inverse: off by 2 cos(1) = 1.081 at best
    Traceback (most recent call last):
        ...
    AssertionError: quaternions differ by up to 1.081 (> atol 1e-12) even up to sign
    actual   [ 0.540302 -0.841471 -0.       -0.      ]
    expected [0.540302 0.841471 0.       0.      ]
    """
    a = _as_finite(actual, "actual", (4,))
    e = _as_finite(expected, "expected", (4,))
    a, e = _broadcast(a, e, 1)
    distance = np.minimum(np.abs(a - e).max(axis=-1), np.abs(a + e).max(axis=-1))
    if np.all(distance <= atol):
        return
    worst = int(np.argmax(distance))
    with np.printoptions(precision=6, suppress=True):
        raise AssertionError(
            f"quaternions differ by up to {distance.max():.4g} (> atol {atol:g}) even up to sign"
            f"{_where(worst, distance.shape)}"
            + (f"; {int(np.sum(distance > atol))} of {distance.size} differ" if distance.size > 1 else "")
            + f"\nactual   {a.reshape(-1, 4)[worst]}\nexpected {e.reshape(-1, 4)[worst]}"
        )


def assert_same_transform(actual, expected, atol: float = 1e-12) -> None:
    """Assert that homogeneous transforms are equal, rotation and translation alike.

    Parameters
    ----------
    actual, expected : array_like, shape (..., 4, 4)
        Transforms ``[[R, t], [0, 1]]``; leading dimensions broadcast.
    atol : float
        Largest allowed entry difference.

    Raises
    ------
    AssertionError
        With the largest rotation and translation differences, where they
        are, and both transforms there.
    ValueError
        If either is not a finite ``(..., 4, 4)`` array, or they do not broadcast.

    Examples
    --------
    >>> import numpy as np
    >>> import artanim_ref as ref
    >>> T = ref.make_transform(ref.rot_z(0.3), [1.0, 2.0, 3.0])
    >>> assert_same_transform(ref.transform_inv(ref.transform_inv(T)), T)
    >>> assert_same_transform(ref.translation([1.0, 2.0, 3.0]) @ ref.make_transform(ref.rot_z(0.3)), T)
    >>> assert_same_transform(ref.make_transform(ref.rot_z(0.3)) @ ref.translation([1.0, 2.0, 3.0]), T)
    Traceback (most recent call last):
        ...
    AssertionError: transforms differ by up to 0.6357 (> atol 1e-12): rotation part by 0, translation part by 0.6357
    actual
    [[ 0.955336 -0.29552   0.        0.364296]
     [ 0.29552   0.955336  0.        2.206193]
     [ 0.        0.        1.        3.      ]
     [ 0.        0.        0.        1.      ]]
    expected
    [[ 0.955336 -0.29552   0.        1.      ]
     [ 0.29552   0.955336  0.        2.      ]
     [ 0.        0.        1.        3.      ]
     [ 0.        0.        0.        1.      ]]
    """
    a = _as_finite(actual, "actual", (4, 4))
    e = _as_finite(expected, "expected", (4, 4))
    a, e = _broadcast(a, e, 2)
    diff = np.abs(a - e)
    distance = diff.max(axis=(-2, -1))
    if np.all(distance <= atol):
        return
    worst = int(np.argmax(distance))
    d = diff.reshape(-1, 4, 4)[worst]
    with np.printoptions(precision=6, suppress=True):
        raise AssertionError(
            f"transforms differ by up to {distance.max():.4g} (> atol {atol:g}){_where(worst, distance.shape)}: "
            f"rotation part by {d[:3, :3].max():.4g}, translation part by {d[:3, 3].max():.4g}"
            + (f", bottom row by {d[3].max():.4g}" if d[3].max() > atol else "")
            + f"\nactual\n{a.reshape(-1, 4, 4)[worst]}\nexpected\n{e.reshape(-1, 4, 4)[worst]}"
        )


def assert_same_euler_rotation(actual, expected, seq: str, extrinsic: bool = False, atol: float = 1e-12) -> None:
    """Assert that Euler angles give the same rotations, compared through their matrices.

    At gimbal lock (and for angles that differ by 2π) different angles give
    one rotation; comparing ``euler_to_matrix`` of both is the test that
    accepts every valid answer and only those.

    Parameters
    ----------
    actual, expected : array_like, shape (..., 3)
        Euler angles in radians; leading dimensions broadcast.
    seq : str
        Their sequence, e.g. ``"xyz"``.
    extrinsic : bool
        Fixed-axis angles instead of moving-axis ones.
    atol : float
        Largest allowed difference of a rotation-matrix entry.

    Raises
    ------
    AssertionError
        With the largest matrix difference, where it is, and both triples of
        angles (in radians and degrees) there.
    ValueError
        If either is not a finite ``(..., 3)`` array, they do not broadcast,
        or ``seq`` is not an Euler sequence.

    Examples
    --------
    >>> import numpy as np
    >>> import artanim_ref as ref
    >>> locked = np.array([0.4, np.pi / 2, 0.1])                  # gimbal lock: only 0.4 + 0.1 matters
    >>> assert_same_euler_rotation([0.5, np.pi / 2, 0.0], locked, "xyz")
    >>> assert_same_euler_rotation(ref.matrix_to_euler(ref.euler_to_matrix(locked, "xyz"), "xyz"), locked, "xyz")
    >>> assert_same_euler_rotation([0.1, np.pi / 2, 0.4], locked, "xyz")   # the same sum: the same rotation
    >>> assert_same_euler_rotation([0.4, np.pi / 2, -0.1], locked, "xyz", atol=1e-9)   # sum 0.3: sin 0.5 - sin 0.3
    Traceback (most recent call last):
        ...
    AssertionError: Euler angles (xyz, intrinsic) give rotations whose matrices differ by up to 0.1839 (> atol 1e-09)
    actual   [ 0.4     1.5708 -0.1   ] rad = [22.9183 90.     -5.7296] deg
    expected [0.4    1.5708 0.1   ] rad = [22.9183 90.      5.7296] deg
    """
    a = _as_finite(actual, "actual", (3,))
    e = _as_finite(expected, "expected", (3,))
    a, e = _broadcast(a, e, 1)
    distance = np.abs(euler_to_matrix(a, seq, extrinsic) - euler_to_matrix(e, seq, extrinsic)).max(axis=(-2, -1))
    if np.all(distance <= atol):
        return
    worst = int(np.argmax(distance))
    wa, we = a.reshape(-1, 3)[worst], e.reshape(-1, 3)[worst]
    kind = "extrinsic" if extrinsic else "intrinsic"
    with np.printoptions(precision=4, suppress=True):
        raise AssertionError(
            f"Euler angles ({seq}, {kind}) give rotations whose matrices differ by up to {distance.max():.4g} "
            f"(> atol {atol:g}){_where(worst, distance.shape)}"
            f"\nactual   {wa} rad = {np.degrees(wa)} deg\nexpected {we} rad = {np.degrees(we)} deg"
        )
