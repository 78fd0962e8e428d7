"""Quaternion algebra and quaternion rotations.

A quaternion is an array of shape ``(..., 4)``, scalar first,
:math:`q = (w, x, y, z) = (w, \\mathbf{v})`, with Hamilton's product

.. math::

    (w_1, \\mathbf{v}_1)(w_2, \\mathbf{v}_2) =
    (w_1 w_2 - \\mathbf{v}_1 \\cdot \\mathbf{v}_2,\\;
     w_1 \\mathbf{v}_2 + w_2 \\mathbf{v}_1 + \\mathbf{v}_1 \\times \\mathbf{v}_2).

A unit quaternion :math:`q = (\\cos\\frac{\\theta}{2}, \\sin\\frac{\\theta}{2}\\,\\mathbf{r})`
rotates a vector by :math:`\\theta` about the unit axis :math:`\\mathbf{r}`:
:math:`p' = q\\,p\\,q^{-1}`. Since :math:`q` and :math:`-q` give the same
rotation (the double cover of SO(3) by S^3), rotation-valued results are
compared up to sign.

Functions that read a quaternion *as a rotation* (``quat_rotate``,
``quat_to_matrix``, ``quat_to_axis_angle``, ``quat_angle``) accept any non-zero
quaternion, because :math:`q\\,p\\,q^{-1}` does not depend on :math:`|q|`.
Algebra (``quat_mul``, ``quat_conj``, ``quat_inv``) never renormalizes.
``quat_log`` and ``slerp`` work on the unit sphere and require unit input.

References
----------
K. Shoemake, "Animating rotation with quaternion curves", SIGGRAPH 1985.
K. Shoemake, "Quaternions" (tutorial), 1994.
S. W. Shepperd, "Quaternion from rotation matrix", J. Guidance and Control, 1978.
"""

from __future__ import annotations

import numpy as np

from artanim_ref._blocks import blockwise
from artanim_ref._validate import (
    as_axis,
    as_float_array,
    as_quat,
    as_rotation_matrix,
    as_unit_quat,
    as_vec3,
)

IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])
"""The identity rotation as a quaternion."""


def _dot(a, b):
    return np.einsum("...i,...i->...", a, b)


@blockwise((4,), (4,))
def quat_mul(p, q) -> np.ndarray:
    """Hamilton product :math:`p \\otimes q`; as rotations, ``q`` acts first.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions (any norm); leading dimensions broadcast.

    Returns
    -------
    ndarray, shape (..., 4)
        :math:`(w_p w_q - \\mathbf{v}_p\\cdot\\mathbf{v}_q,\\;
        w_p\\mathbf{v}_q + w_q\\mathbf{v}_p + \\mathbf{v}_p\\times\\mathbf{v}_q)`.
        Not renormalized.

    Examples
    --------
    >>> i, j = np.array([0., 1, 0, 0]), np.array([0., 0, 1, 0])
    >>> quat_mul(i, j)        # i j = k
    array([0., 0., 0., 1.])
    """
    p = as_quat(p, "p", nonzero=False)
    q = as_quat(q, "q", nonzero=False)
    pw, px, py, pz = np.moveaxis(p, -1, 0)
    qw, qx, qy, qz = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ],
        axis=-1,
    )


def quat_conj(q) -> np.ndarray:
    """Conjugate :math:`q^* = (w, -\\mathbf{v})`, shape ``(..., 4)``.

    Examples
    --------
    >>> import numpy as np
    >>> q = np.array([1.0, 2.0, 3.0, 4.0])
    >>> quat_conj(q)
    array([ 1., -2., -3., -4.])
    >>> quat_mul(q, quat_conj(q))                      # q q* = |q|² = 30
    array([30.,  0.,  0.,  0.])
    """
    q = as_quat(q, nonzero=False)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def quat_norm(q) -> np.ndarray:
    """Norm :math:`|q| = \\sqrt{w^2 + \\mathbf{v}\\cdot\\mathbf{v}}`, shape ``(...)``.

    Examples
    --------
    >>> import numpy as np
    >>> quat_norm([1.0, 2.0, 2.0, 4.0])                # sqrt(1 + 4 + 4 + 16)
    np.float64(5.0)
    """
    q = as_quat(q, nonzero=False)
    return np.sqrt(_dot(q, q))


def quat_normalize(q) -> np.ndarray:
    """Unit quaternion :math:`q / |q|`, shape ``(..., 4)``; zero is rejected.

    Examples
    --------
    >>> import numpy as np
    >>> quat_normalize([0.0, 3.0, 0.0, 4.0])
    array([0. , 0.6, 0. , 0.8])
    """
    q = as_quat(q)
    return q / np.sqrt(_dot(q, q))[..., None]


def quat_inv(q) -> np.ndarray:
    """Inverse :math:`q^{-1} = q^* / |q|^2`, so that :math:`q^{-1} q = 1`.

    The slide "Quaternion Inverse" divides by :math:`|q|`; that is only right
    for unit quaternions (where the inverse is the conjugate).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np
    >>> q = np.array([1.0, 1.0, 1.0, 1.0])             # |q|² = 4
    >>> quat_inv(q)
    array([ 0.25, -0.25, -0.25, -0.25])
    >>> quat_mul(quat_inv(q), q)
    array([1., 0., 0., 0.])
    """
    q = as_quat(q)
    return quat_conj(q) / _dot(q, q)[..., None]


def quat_canonical(q) -> np.ndarray:
    """The representative of ``±q`` with ``w > 0``.

    When ``w == 0`` the first non-zero of ``x, y, z`` is made positive, so
    ``q`` and ``-q`` always map to the same array.

    Parameters
    ----------
    q : array_like, shape (..., 4)

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np
    >>> quat_canonical([-0.6, 0.0, 0.8, 0.0]) + 0.0    # w < 0: flipped
    array([ 0.6,  0. , -0.8,  0. ])
    >>> quat_canonical([0.0, -1.0, 0.0, 0.0]) + 0.0    # w = 0: first non-zero made positive
    array([0., 1., 0., 0.])
    """
    q = as_quat(q, nonzero=False)
    nonzero = q != 0
    first = np.argmax(nonzero, axis=-1)
    lead = np.take_along_axis(q, first[..., None], axis=-1)
    return np.where(lead < 0, -q, q)


def axis_angle_to_quat(axis, angle) -> np.ndarray:
    """Unit quaternion of a rotation by ``angle`` about ``axis``.

    .. math:: q = (\\cos\\tfrac{\\theta}{2},\\; \\sin\\tfrac{\\theta}{2}\\,\\hat{\\mathbf{r}})

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axes, normalized here; a zero axis is rejected.
    angle : array_like, shape (...)
        Angles in radians (right-hand rule). Broadcasts with ``axis[..., 0]``.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np
    >>> q = axis_angle_to_quat([0, 0, 2], np.pi)       # 180° about z; the axis is normalized
    >>> np.round(q, 12) + 0.0                          # (cos 90°, sin 90° · z)
    array([0., 0., 0., 1.])
    """
    axis = as_axis(axis)
    half = 0.5 * as_float_array(angle, "angle", ())
    vec = np.sin(half)[..., None] * axis
    w = np.broadcast_to(np.cos(half), vec.shape[:-1])
    return np.concatenate([w[..., None], vec], axis=-1)


def quat_to_axis_angle(q) -> tuple[np.ndarray, np.ndarray]:
    """Axis and angle of the rotation ``q`` represents.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions (any norm).

    Returns
    -------
    axis : ndarray, shape (..., 3)
        Unit axes; ``(1, 0, 0)`` for the identity, where every axis is valid.
    angle : ndarray, shape (...)
        Angles in ``[0, π]``, computed as :math:`2\\,\\mathrm{atan2}(|\\mathbf{v}|, |w|)`,
        accurate for tiny angles and near 180°.

    Examples
    --------
    >>> import numpy as np
    >>> axis, angle = quat_to_axis_angle([np.cos(0.3), 0.0, np.sin(0.3), 0.0])
    >>> axis, np.round(angle, 12)                      # 0.6 rad about y
    (array([0., 1., 0.]), np.float64(0.6))
    >>> quat_to_axis_angle([1.0, 0.0, 0.0, 0.0])[1]   # the identity turns by 0
    np.float64(0.0)
    """
    q = quat_canonical(quat_normalize(q))
    v = q[..., 1:]
    s = np.linalg.norm(v, axis=-1)
    angle = 2.0 * np.arctan2(s, q[..., 0])
    safe = np.where(s > 0, s, 1.0)[..., None]
    axis = np.where((s > 0)[..., None], v / safe, np.array([1.0, 0.0, 0.0]))
    return axis, angle


@blockwise((4,), (3,))
def quat_rotate(q, v) -> np.ndarray:
    """Rotate vectors: :math:`v' = q\\,v\\,q^{-1}` for the pure quaternion :math:`(0, v)`.

    With :math:`q = (w, \\mathbf{u})` normalized, this expands to

    .. math::

        v' = (w^2 - \\mathbf{u}\\cdot\\mathbf{u})\\,v + 2(\\mathbf{u}\\cdot v)\\,\\mathbf{u}
             + 2w\\,(\\mathbf{u}\\times v),

    evaluated as :math:`v + 2w\\,(\\mathbf{u}\\times v) + 2\\,\\mathbf{u}\\times(\\mathbf{u}\\times v)`.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions; their norm does not matter.
    v : array_like, shape (..., 3)
        Vectors; leading dimensions broadcast with ``q``'s.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np
    >>> q = axis_angle_to_quat([1, 0, 0], np.pi / 2)  # 90° about x
    >>> np.round(quat_rotate(q, [0, 1, 0]), 12) + 0.0  # y turns into z
    array([0., 0., 1.])
    >>> np.allclose(quat_rotate(2 * q, [0, 1, 0]), quat_rotate(q, [0, 1, 0]))   # |q| does not matter
    True
    """
    q = as_quat(q)
    v = as_vec3(v)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    vx, vy, vz = v[..., 0], v[..., 1], v[..., 2]
    s = 2.0 / (w * w + x * x + y * y + z * z)
    # t = 2 (u x v) / |q|^2, then v' = v + w t + u x t, written out per component
    tx, ty, tz = s * (y * vz - z * vy), s * (z * vx - x * vz), s * (x * vy - y * vx)
    out = np.empty(np.broadcast_shapes(q.shape[:-1], v.shape[:-1]) + (3,))
    out[..., 0] = vx + w * tx + (y * tz - z * ty)
    out[..., 1] = vy + w * ty + (z * tx - x * tz)
    out[..., 2] = vz + w * tz + (x * ty - y * tx)
    return out


@blockwise((4,))
def quat_to_matrix(q) -> np.ndarray:
    """Rotation matrix of ``q`` for column vectors: ``quat_to_matrix(q) @ v == quat_rotate(q, v)``.

    For a unit quaternion :math:`(w, x, y, z)`

    .. math::

        R = \\begin{pmatrix}
        1 - 2(y^2 + z^2) & 2(xy - wz) & 2(xz + wy) \\\\
        2(xy + wz) & 1 - 2(x^2 + z^2) & 2(yz - wx) \\\\
        2(xz - wy) & 2(yz + wx) & 1 - 2(x^2 + y^2)
        \\end{pmatrix}.

    The slide "Matrix Form" shows the transpose of this matrix: the form for
    row vectors, :math:`v' = v M`. For non-unit :math:`q` the factor 2 becomes
    :math:`2/|q|^2`, which gives the rotation :math:`q\\,v\\,q^{-1}`.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np
    >>> q = axis_angle_to_quat([0, 0, 1], np.pi / 2)
    >>> np.round(quat_to_matrix(q), 12) + 0.0          # columns are the images of x, y, z
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    q = as_float_array(q, "q", (4,))
    w, x, y, z = np.ascontiguousarray(np.moveaxis(q, -1, 0))  # contiguous components: faster
    n2 = w * w + x * x + y * y + z * z
    if np.any(n2 < np.finfo(float).tiny):
        raise ValueError("q contains a zero quaternion, which represents no rotation")
    s = 2.0 / n2
    x2, y2, z2 = x * s, y * s, z * s
    xx, yy, zz = x * x2, y * y2, z * z2
    xy, xz, yz = x * y2, x * z2, y * z2
    wx, wy, wz = w * x2, w * y2, w * z2
    R = np.empty((3, 3) + n2.shape)
    R[0, 0] = 1.0 - (yy + zz)
    R[0, 1] = xy - wz
    R[0, 2] = xz + wy
    R[1, 0] = xy + wz
    R[1, 1] = 1.0 - (xx + zz)
    R[1, 2] = yz - wx
    R[2, 0] = xz - wy
    R[2, 1] = yz + wx
    R[2, 2] = 1.0 - (xx + yy)
    return np.ascontiguousarray(np.moveaxis(R, (0, 1), (-2, -1)))


@blockwise((3, 3))
def matrix_to_quat(R) -> np.ndarray:
    """Unit quaternion of a rotation matrix, with ``w >= 0``.

    Shepperd's method: of :math:`4w^2 = 1 + \\mathrm{tr} R` and
    :math:`4x^2 = 1 + 2R_{00} - \\mathrm{tr} R` (and likewise for y, z), the
    largest is taken as the pivot, so no square root of a small number is
    needed and the result stays accurate near 180°. No ``arccos`` of the
    trace is taken.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices (orthogonal, det = +1).

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np
    >>> R = np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]])   # 180° about x
    >>> np.round(matrix_to_quat(R), 12) + 0.0
    array([0., 1., 0., 0.])
    >>> q = quat_normalize([-0.5, 0.1, 0.7, -0.2])
    >>> np.allclose(matrix_to_quat(quat_to_matrix(q)), -q)    # the w >= 0 one of ±q
    True
    """
    R = as_rotation_matrix(R)
    r00, r01, r02 = R[..., 0, 0], R[..., 0, 1], R[..., 0, 2]
    r10, r11, r12 = R[..., 1, 0], R[..., 1, 1], R[..., 1, 2]
    r20, r21, r22 = R[..., 2, 0], R[..., 2, 1], R[..., 2, 2]
    trace = r00 + r11 + r22
    pivot = np.argmax(np.stack([trace, r00, r11, r22], axis=-1), axis=-1)
    s21, d21 = r21 + r12, r21 - r12
    s02, d02 = r02 + r20, r02 - r20
    s10, d10 = r10 + r01, r10 - r01
    # Row k is 4 q_k q: the quaternion scaled by 4 times its k-th component.
    # Taking the row whose k-th component is largest avoids dividing by a
    # small number; normalization below removes the scale.
    rows = (
        (1.0 + trace, d21, d02, d10),
        (d21, 1.0 + r00 - r11 - r22, s10, s02),
        (d02, s10, 1.0 - r00 + r11 - r22, s21),
        (d10, s02, s21, 1.0 - r00 - r11 + r22),
    )
    chosen = [pivot == k for k in (1, 2, 3)]
    out = np.empty(R.shape[:-2] + (4,))
    for comp in range(4):
        out[..., comp] = np.select(chosen, [rows[k][comp] for k in (1, 2, 3)], rows[0][comp])
    out /= np.sqrt(_dot(out, out))[..., None]
    return np.where(out[..., :1] < 0, -out, out)


def quat_exp(v) -> np.ndarray:
    """Exponential of the pure quaternion :math:`(0, \\mathbf{v})`.

    .. math:: \\exp(0, \\mathbf{v}) = (\\cos|\\mathbf{v}|,\\; \\sin|\\mathbf{v}|\\,\\hat{\\mathbf{v}})

    It is the unit quaternion of a rotation by :math:`2|\\mathbf{v}|` about
    :math:`\\hat{\\mathbf{v}}`. Computed with ``sinc`` so that tiny ``v`` is exact.

    Parameters
    ----------
    v : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np
    >>> q = quat_exp([0.0, 0.0, np.pi / 4])            # (cos |v|, sin |v| v/|v|)
    >>> np.allclose(q, axis_angle_to_quat([0, 0, 1], np.pi / 2))
    True
    >>> quat_exp([0.0, 0.0, 0.0])
    array([1., 0., 0., 0.])
    """
    v = as_vec3(v)
    theta = np.linalg.norm(v, axis=-1)
    sinc = np.sinc(theta / np.pi)[..., None]  # sin(θ)/θ, equal to 1 at θ = 0
    return np.concatenate([np.cos(theta)[..., None], sinc * v], axis=-1)


def quat_log(q) -> np.ndarray:
    """Logarithm of a unit quaternion, the inverse of :func:`quat_exp`.

    For :math:`q = (\\cos\\phi, \\sin\\phi\\,\\hat{\\mathbf{n}})` with
    :math:`\\phi \\in [0, \\pi]`, :math:`\\log q = \\phi\\,\\hat{\\mathbf{n}}`.
    ``q`` and ``-q`` have different logarithms (``φ`` and ``π - φ``).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Unit quaternions.

    Returns
    -------
    ndarray, shape (..., 3)
        The vector part of the logarithm (its scalar part is 0).

    Examples
    --------
    >>> import numpy as np
    >>> q = axis_angle_to_quat([0, 1, 0], 1.0)
    >>> np.round(quat_log(q), 12) + 0.0                # half the rotation vector
    array([0. , 0.5, 0. ])
    >>> np.allclose(quat_exp(quat_log(q)), q)
    True
    """
    q = as_unit_quat(q)
    v = q[..., 1:]
    s = np.hypot(np.hypot(v[..., 0], v[..., 1]), v[..., 2])  # no underflow for tiny v
    phi = np.arctan2(s, q[..., 0])
    has_axis = (s > 0)[..., None]
    # log(-1) has length π about any axis; x is chosen.
    axis = np.where(has_axis, v / np.where(has_axis, s[..., None], 1.0), np.array([1.0, 0.0, 0.0]))
    return phi[..., None] * axis


@blockwise((4,), (4,))
def quat_angle(p, q) -> np.ndarray:
    """Geodesic angle between the rotations ``p`` and ``q``, in ``[0, π]``.

    The angle of the relative rotation :math:`p^{-1} q`, computed as
    :math:`2\\,\\mathrm{atan2}(|\\mathbf{v}|, |w|)` of :math:`p^* q`, so it is the
    same for ``q`` and ``-q`` and accurate for tiny angles.

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Non-zero quaternions; leading dimensions broadcast.

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> import numpy as np
    >>> p = axis_angle_to_quat([0, 0, 1], 0.2)
    >>> q = axis_angle_to_quat([0, 0, 1], 0.9)
    >>> np.round(quat_angle(p, q), 12)                 # same axis: the angles subtract
    np.float64(0.7)
    >>> np.round(quat_angle(q, -q), 12)                # q and -q are the same rotation
    np.float64(0.0)
    """
    p, q = as_quat(p, "p"), as_quat(q, "q")
    r = quat_mul(quat_conj(p), q)  # the norm does not change the angle below
    return 2.0 * np.arctan2(np.linalg.norm(r[..., 1:], axis=-1), np.abs(r[..., 0]))
