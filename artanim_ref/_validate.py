"""Input checks shared by every public function.

Each helper converts its argument to a float array and raises ``ValueError``
with a message that names the argument, the shape it expected and what it got.
"""

from __future__ import annotations

import numpy as np

UNIT_TOLERANCE = 1e-6
"""How far ``|q|`` may be from 1 where a unit quaternion is required."""

ORTHOGONALITY_TOLERANCE = 1e-6
"""Largest ``|R^T R - I|`` entry accepted for a rotation matrix."""


def as_float_array(x, name: str, tail: tuple[int, ...]) -> np.ndarray:
    """``x`` as a float array whose trailing dimensions are ``tail``, all finite.

    Parameters
    ----------
    x : array_like
        The argument.
    name : str
        Its name in the calling function, used in error messages.
    tail : tuple of int
        Required trailing shape, e.g. ``(4,)`` for quaternions, ``(3, 3)``
        for rotation matrices, ``()`` for scalars.

    Raises
    ------
    ValueError
        If ``x`` is not numeric, has the wrong trailing shape, or contains
        NaN or inf.
    """
    try:
        raw = np.asarray(x)
    except (TypeError, ValueError):  # ragged nested lists
        raise ValueError(f"{name} must be a numeric array, got {type(x).__name__} of uneven length") from None
    if raw.dtype.kind not in "biuf":
        raise ValueError(f"{name} must be numeric, got {type(x).__name__} of {raw.dtype.name} values")
    arr = raw.astype(float, copy=False)
    k = len(tail)
    if arr.ndim < k or arr.shape[arr.ndim - k :] != tail:
        what = "a scalar or array" if k == 0 else f"an array of shape (..., {', '.join(map(str, tail))})"
        raise ValueError(f"{name} must be {what}; got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains NaN or inf")
    return arr


def as_quat(q, name: str = "q", nonzero: bool = True) -> np.ndarray:
    """``q`` as a quaternion array ``(..., 4)``, scalar first; zero rejected if ``nonzero``."""
    q = as_float_array(q, name, (4,))
    if nonzero:
        norm2 = np.einsum("...i,...i->...", q, q)
        if np.any(norm2 < np.finfo(float).tiny):
            raise ValueError(f"{name} contains a zero quaternion, which represents no rotation")
    return q


def as_unit_quat(q, name: str = "q") -> np.ndarray:
    """``q`` as quaternions ``(..., 4)`` that must have norm 1 (within ``UNIT_TOLERANCE``)."""
    q = as_quat(q, name)
    norm = np.sqrt(np.einsum("...i,...i->...", q, q))
    bad = np.abs(norm - 1.0) > UNIT_TOLERANCE
    if np.any(bad):
        example = float(np.asarray(norm)[bad].flat[0])
        raise ValueError(
            f"{name} must be a unit quaternion (|{name}| = {example:.6g}); "
            "call quat_normalize first"
        )
    return q


def as_vec3(v, name: str = "v") -> np.ndarray:
    """``v`` as an array of 3-vectors ``(..., 3)``."""
    return as_float_array(v, name, (3,))


def as_rotation_matrix(R, name: str = "R") -> np.ndarray:
    """``R`` as rotation matrices ``(..., 3, 3)``: orthogonal and with det = +1.

    Raises
    ------
    ValueError
        If a matrix is far from orthogonal (an entry of ``R^T R - I`` above
        ``ORTHOGONALITY_TOLERANCE``) or has determinant <= 0 (a reflection).
    """
    R = as_float_array(R, name, (3, 3))
    c = [[R[..., i, j] for i in range(3)] for j in range(3)]  # c[j]: column j
    for a in range(3):  # the 6 distinct entries of R^T R - I, written out (faster than einsum)
        for b in range(a, 3):
            g = c[a][0] * c[b][0] + c[a][1] * c[b][1] + c[a][2] * c[b][2]
            if np.any(np.abs(g - (a == b)) > ORTHOGONALITY_TOLERANCE):
                raise ValueError(f"{name} is not a rotation matrix: R^T R is not the identity")
    cross = [c[0][1] * c[1][2] - c[0][2] * c[1][1],
             c[0][2] * c[1][0] - c[0][0] * c[1][2],
             c[0][0] * c[1][1] - c[0][1] * c[1][0]]
    det = cross[0] * c[2][0] + cross[1] * c[2][1] + cross[2] * c[2][2]
    if np.any(det <= 0):
        raise ValueError(f"{name} is not a rotation matrix: its determinant is not +1 (a reflection)")
    return R


def as_axis(axis, name: str = "axis") -> np.ndarray:
    """``axis`` as unit 3-vectors ``(..., 3)``; a zero vector is rejected."""
    axis = as_vec3(axis, name)
    norm = np.linalg.norm(axis, axis=-1, keepdims=True)
    if np.any(norm < 1e-12):
        raise ValueError(f"{name} contains a zero vector, which has no direction")
    return axis / norm
