"""Elemental rotations about the coordinate axes.

For an angle :math:`a` (radians, right-handed, active, column vectors)

.. math::

    R_x(a) = \\begin{pmatrix} 1 & 0 & 0 \\\\ 0 & \\cos a & -\\sin a \\\\ 0 & \\sin a & \\cos a \\end{pmatrix},
    \\quad
    R_y(a) = \\begin{pmatrix} \\cos a & 0 & \\sin a \\\\ 0 & 1 & 0 \\\\ -\\sin a & 0 & \\cos a \\end{pmatrix},
    \\quad
    R_z(a) = \\begin{pmatrix} \\cos a & -\\sin a & 0 \\\\ \\sin a & \\cos a & 0 \\\\ 0 & 0 & 1 \\end{pmatrix}.
"""

from __future__ import annotations

import numpy as np

from artanim_ref._validate import as_float_array

AXES = "xyz"


def rot_axis(axis: str, angle) -> np.ndarray:
    """Rotation matrices about a coordinate axis.

    Parameters
    ----------
    axis : {"x", "y", "z"}
        The axis.
    angle : array_like, shape (...)
        Angles in radians.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np
    >>> np.allclose(rot_axis("y", 0.3), rot_y(0.3))
    True
    >>> np.allclose(rot_axis("z", 0.3) @ rot_axis("z", -0.3), np.eye(3))
    True
    """
    if axis not in ("x", "y", "z"):
        raise ValueError(f"axis must be 'x', 'y' or 'z', got {axis!r}")
    a = as_float_array(angle, "angle", ())
    c, s = np.cos(a), np.sin(a)
    i = AXES.index(axis)
    j, k = (i + 1) % 3, (i + 2) % 3
    R = np.zeros(a.shape + (3, 3))
    R[..., i, i] = 1.0
    R[..., j, j] = c
    R[..., k, k] = c
    R[..., j, k] = -s
    R[..., k, j] = s
    return R


def rot_x(a) -> np.ndarray:
    """Rotation by ``a`` radians about x, shape ``(..., 3, 3)``.

    Examples
    --------
    >>> import numpy as np
    >>> np.round(rot_x(np.pi / 2) @ [0, 1, 0], 12) + 0.0     # y turns into z
    array([0., 0., 1.])
    """
    return rot_axis("x", a)


def rot_y(a) -> np.ndarray:
    """Rotation by ``a`` radians about y, shape ``(..., 3, 3)``.

    Examples
    --------
    >>> import numpy as np
    >>> np.round(rot_y(np.pi / 2) @ [0, 0, 1], 12) + 0.0     # z turns into x
    array([1., 0., 0.])
    """
    return rot_axis("y", a)


def rot_z(a) -> np.ndarray:
    """Rotation by ``a`` radians about z, shape ``(..., 3, 3)``.

    Examples
    --------
    >>> import numpy as np
    >>> np.round(rot_z(np.pi / 2) @ [1, 0, 0], 12) + 0.0     # x turns into y
    array([0., 1., 0.])
    >>> rot_z([0.0, 0.1, 0.2]).shape                         # broadcasts over angles
    (3, 3, 3)
    """
    return rot_axis("z", a)
