"""Homogeneous rigid transforms, shape ``(..., 4, 4)``.

.. math::

    T = \\begin{pmatrix} R & \\mathbf{t} \\\\ \\mathbf{0}^T & 1 \\end{pmatrix},
    \\qquad T\\,\\begin{pmatrix}\\mathbf{p}\\\\1\\end{pmatrix} =
    \\begin{pmatrix} R\\mathbf{p} + \\mathbf{t} \\\\ 1 \\end{pmatrix}.

``A @ B`` applies ``B`` first. Points are ``(..., 3)``.
"""

from __future__ import annotations

import numpy as np

from artanim_ref._validate import as_float_array, as_rotation_matrix, as_vec3


def make_transform(R=None, t=None) -> np.ndarray:
    """Transform with rotation ``R`` and translation ``t``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3), optional
        Rotation matrices; identity when omitted.
    t : array_like, shape (..., 3), optional
        Translations; zero when omitted. Leading dimensions broadcast with ``R``'s.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import numpy as np
    >>> T = make_transform(t=[1.0, 2.0, 3.0])          # no rotation: a pure translation
    >>> T[:3, 3], np.array_equal(T[:3, :3], np.eye(3))
    (array([1., 2., 3.]), True)
    """
    R = np.eye(3) if R is None else as_rotation_matrix(R)
    t = np.zeros(3) if t is None else as_vec3(t, "t")
    lead = np.broadcast_shapes(R.shape[:-2], t.shape[:-1])
    T = np.zeros(lead + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = t
    T[..., 3, 3] = 1.0
    return T


def translation(t) -> np.ndarray:
    """Pure translation :math:`T(\\mathbf{t})`, shape ``(..., 4, 4)``.

    Examples
    --------
    >>> import numpy as np
    >>> transform_points(translation([1.0, 0.0, 0.0]), [0.0, 2.0, 0.0])
    array([1., 2., 0.])
    """
    return make_transform(t=t)


def as_transform(T, name: str = "T") -> np.ndarray:
    """``T`` checked to be rigid transforms ``(..., 4, 4)``; ValueError otherwise.

    Examples
    --------
    >>> import numpy as np
    >>> as_transform(np.eye(4)).shape
    (4, 4)
    >>> as_transform(np.eye(3))
    Traceback (most recent call last):
        ...
    ValueError: T must be an array of shape (..., 4, 4); got shape (3, 3)
    """
    T = as_float_array(T, name, (4, 4))
    if np.any(np.abs(T[..., 3, :] - np.array([0.0, 0.0, 0.0, 1.0])) > 1e-12):
        raise ValueError(f"{name} is not a rigid transform: its last row must be (0, 0, 0, 1)")
    as_rotation_matrix(T[..., :3, :3], f"the rotation part of {name}")
    return T


def transform_compose(*Ts) -> np.ndarray:
    """Product :math:`T_1 T_2 \\cdots T_n`; the last one is applied first.

    Parameters
    ----------
    *Ts : array_like, shape (..., 4, 4)
        At least one transform; leading dimensions broadcast.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.rotations import rot_z
    >>> A = translation([1.0, 0.0, 0.0])
    >>> B = make_transform(rot_z(np.pi / 2))
    >>> np.round(transform_points(transform_compose(A, B), [1.0, 0, 0]), 12) + 0.0   # B (turn) first, then A
    array([1., 1., 0.])
    >>> np.allclose(transform_compose(A, B), A @ B)
    True
    """
    if not Ts:
        raise ValueError("transform_compose needs at least one transform")
    out = as_transform(Ts[0], "Ts[0]")
    for i, T in enumerate(Ts[1:], start=1):
        out = out @ as_transform(T, f"Ts[{i}]")
    return out


def transform_inv(T) -> np.ndarray:
    """Inverse of a rigid transform, :math:`(R^T, -R^T\\mathbf{t})`, shape ``(..., 4, 4)``.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.rotations import rot_x
    >>> T = make_transform(rot_x(0.7), [1.0, -2.0, 0.5])
    >>> np.allclose(transform_inv(T) @ T, np.eye(4))
    True
    >>> np.allclose(transform_inv(T)[:3, :3], rot_x(0.7).T)   # the rotation part is transposed
    True
    """
    T = as_transform(T)
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    out = np.zeros_like(T)
    out[..., :3, :3] = Rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", Rt, T[..., :3, 3])
    out[..., 3, 3] = 1.0
    return out


def transform_points(T, p) -> np.ndarray:
    """Apply transforms to points: :math:`R\\mathbf{p} + \\mathbf{t}`.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
    p : array_like, shape (..., 3)
        Leading dimensions broadcast with ``T``'s.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.rotations import rot_z
    >>> T = make_transform(rot_z(np.pi / 2), [0.0, 0.0, 1.0])
    >>> np.round(transform_points(T, [[1.0, 0, 0], [0, 1.0, 0]]), 12) + 0.0   # R p + t
    array([[ 0.,  1.,  1.],
           [-1.,  0.,  1.]])
    """
    T = as_transform(T)
    p = as_vec3(p, "p")
    return np.einsum("...ij,...j->...i", T[..., :3, :3], p) + T[..., :3, 3]
