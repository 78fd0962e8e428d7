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
    """Pure translation :math:`T(\\mathbf{t})`, shape ``(..., 4, 4)``."""
    return make_transform(t=t)


def as_transform(T, name: str = "T") -> np.ndarray:
    """``T`` checked to be rigid transforms ``(..., 4, 4)``; ValueError otherwise."""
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
    """
    if not Ts:
        raise ValueError("transform_compose needs at least one transform")
    out = as_transform(Ts[0], "Ts[0]")
    for i, T in enumerate(Ts[1:], start=1):
        out = out @ as_transform(T, f"Ts[{i}]")
    return out


def transform_inv(T) -> np.ndarray:
    """Inverse of a rigid transform, :math:`(R^T, -R^T\\mathbf{t})`, shape ``(..., 4, 4)``."""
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
    """
    T = as_transform(T)
    p = as_vec3(p, "p")
    return np.einsum("...ij,...j->...i", T[..., :3, :3], p) + T[..., :3, 3]
