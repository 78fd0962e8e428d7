"""Swing-twist decomposition of a rotation about a given axis.

:math:`q = s \\otimes t`: the twist :math:`t` turns about the axis
:math:`\\hat{\\mathbf{a}}`, and the swing :math:`s` about an axis perpendicular to
it. With :math:`q = (w, \\mathbf{v})`, the twist is the normalized projection
:math:`t = (w, (\\mathbf{v}\\cdot\\hat{\\mathbf{a}})\\hat{\\mathbf{a}}) / |\\cdot|`
and :math:`s = q\\,t^{*}`. When that projection is zero (a half turn about an
axis perpendicular to :math:`\\hat{\\mathbf{a}}`) the twist is the identity.

References
----------
P. Dobrowolski, "Swing-twist decomposition in Clifford algebra", 2015.
"""

from __future__ import annotations

import numpy as np

from artanim_ref._validate import as_axis
from artanim_ref.quaternion import quat_conj, quat_mul, quat_normalize


def swing_twist(q, axis) -> tuple[np.ndarray, np.ndarray]:
    """Split rotations into swing and twist, ``q = swing ⊗ twist``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions (normalized here).
    axis : array_like, shape (..., 3)
        Twist axes (normalized here); broadcast with ``q``'s leading dimensions.

    Returns
    -------
    swing : ndarray, shape (..., 4)
        Unit quaternions whose rotation axis is perpendicular to ``axis``.
    twist : ndarray, shape (..., 4)
        Unit quaternions whose rotation axis is ``axis`` (or the identity).

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat, quat_mul, quat_to_axis_angle
    >>> q = quat_mul(axis_angle_to_quat([1, 0, 0], 0.5), axis_angle_to_quat([0, 0, 1], 0.8))
    >>> swing, twist = swing_twist(q, [0, 0, 1])
    >>> np.allclose(twist, axis_angle_to_quat([0, 0, 1], 0.8)), np.allclose(swing, axis_angle_to_quat([1, 0, 0], 0.5))
    (True, True)
    >>> np.allclose(quat_mul(swing, twist), q)
    True
    """
    q = quat_normalize(q)
    a = as_axis(axis)
    along = np.einsum("...i,...i->...", q[..., 1:], a)[..., None] * a
    w = np.broadcast_to(q[..., :1], along.shape[:-1] + (1,))
    proj = np.concatenate([w, along], axis=-1)
    norm = np.linalg.norm(proj, axis=-1, keepdims=True)
    degenerate = norm < 1e-12
    twist = np.where(degenerate, np.array([1.0, 0.0, 0.0, 0.0]), proj / np.where(degenerate, 1.0, norm))
    swing = quat_mul(q, quat_conj(twist))
    return swing, twist
