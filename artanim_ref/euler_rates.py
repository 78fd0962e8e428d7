"""Euler-angle rates, angular velocity, and where each sequence locks.

For Euler angles :math:`a = (a_0, a_1, a_2)` the angular velocity of the
rotation :math:`R(a)` is linear in the angle rates :math:`\\dot a`:

.. math::

    \\omega = J(a)\\,\\dot a, \\qquad [\\omega]_\\times = \\dot R\\,R^T,

with :math:`\\omega` in the **world** (fixed) frame. Column :math:`n` of
:math:`J` is the world direction of the axis that angle :math:`a_n` turns
about at the current pose. For the intrinsic sequence :math:`ijk`,
:math:`R = R_i(a_0)\\,R_j(a_1)\\,R_k(a_2)` and

.. math::

    J = \\big[\\, e_i,\\;\\; R_i(a_0)\\,e_j,\\;\\; R_i(a_0) R_j(a_1)\\,e_k \\,\\big];

for the extrinsic sequence :math:`ijk`, :math:`R = R_k(a_2)\\,R_j(a_1)\\,R_i(a_0)` and

.. math::

    J = \\big[\\, R_k(a_2) R_j(a_1)\\,e_i,\\;\\; R_k(a_2)\\,e_j,\\;\\; e_k \\,\\big].

The body-frame angular velocity is :math:`\\omega_b = R^T \\omega`, so its
matrix is :math:`R^T J`.

The first and second columns are always perpendicular, and
:math:`\\det J = \\pm\\cos a_1` for the 6 Tait-Bryan sequences (three different
axes) and :math:`\\pm\\sin a_1` for the 6 proper Euler sequences (first axis
repeated). :math:`J` therefore drops to rank 2 exactly when the middle angle
is :math:`\\pm\\pi/2` (Tait-Bryan) or :math:`0, \\pi` (proper Euler): the first
and third axes align, both angles turn the body about the same axis, and the
rotation about the direction perpendicular to the first two axes
(:func:`unreachable_axis`) cannot be produced by any angle rates. This is
**gimbal lock**; every sequence has it.
"""

from __future__ import annotations

import numpy as np

from artanim_ref._validate import as_float_array
from artanim_ref.euler import parse_sequence
from artanim_ref.rotations import rot_axis

AXES = "xyz"


def _axis_columns(angles, seq, extrinsic):
    """World directions of the three turning axes, one per angle, each ``(..., 3)``."""
    axes = parse_sequence(seq)
    angles = as_float_array(angles, "angles", (3,))
    if not isinstance(extrinsic, (bool, np.bool_)):
        raise ValueError(f"extrinsic must be True or False, got {extrinsic!r}")
    if extrinsic:
        # extrinsic ijk with (a0, a1, a2) is intrinsic kji with (a2, a1, a0)
        axes, angles = axes[::-1], angles[..., ::-1]
    first = rot_axis(AXES[axes[0]], angles[..., 0])
    first_two = first @ rot_axis(AXES[axes[1]], angles[..., 1])
    columns = [
        np.broadcast_to(np.eye(3)[axes[0]], angles.shape).copy(),
        first[..., :, axes[1]],
        first_two[..., :, axes[2]],
    ]
    if extrinsic:
        columns = columns[::-1]
    return columns, angles, axes


def euler_rate_jacobian(angles, seq, extrinsic=False, frame="world") -> np.ndarray:
    """Matrix from Euler-angle rates to angular velocity, :math:`\\omega = J(a)\\,\\dot a`.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Euler angles in radians; ``angles[..., n]`` turns about ``seq[n]``.
    seq : str
        One of the 12 sequences, e.g. ``"xyz"`` or ``"zxz"``.
    extrinsic : bool, default False
        Angles about the fixed axes instead of the moving ones.
    frame : {"world", "body"}, default "world"
        Frame of :math:`\\omega`. ``"world"``: :math:`[\\omega]_\\times = \\dot R R^T`
        (the fixed frame). ``"body"``: :math:`[\\omega_b]_\\times = R^T \\dot R`,
        i.e. :math:`\\omega_b = R^T \\omega` (the rotating body's own frame).

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Column ``n`` is the axis (a unit vector in ``frame``) that angle ``n``
        turns about. Its rank is 2 at gimbal lock and 3 everywhere else.

    Raises
    ------
    ValueError
        If ``angles`` is not ``(..., 3)`` or not finite, ``seq`` is not one of
        the 12 sequences, or ``frame`` is unknown.

    Examples
    --------
    >>> J = euler_rate_jacobian([0.0, np.pi / 2, 0.0], "xyz")    # locked
    >>> np.round(J, 12)          # the first and third columns are both world x
    array([[1., 0., 1.],
           [0., 1., 0.],
           [0., 0., 0.]])
    """
    if frame not in ("world", "body"):
        raise ValueError(f"frame must be 'world' or 'body', got {frame!r}")
    columns, angles, axes = _axis_columns(angles, seq, extrinsic)
    J = np.stack(columns, axis=-1)
    if frame == "body":
        R = rot_axis(AXES[axes[0]], angles[..., 0])
        R = R @ rot_axis(AXES[axes[1]], angles[..., 1]) @ rot_axis(AXES[axes[2]], angles[..., 2])
        J = np.swapaxes(R, -1, -2) @ J
    return J


def gimbal_lock_angles(seq) -> np.ndarray:
    """Values of the middle angle at which the sequence ``seq`` is in gimbal lock.

    The lock depends only on the middle angle :math:`a_1`, and is the same for
    the intrinsic and the extrinsic reading of ``seq``: the first and third
    axes align when :math:`\\cos a_1 = 0` (Tait-Bryan, three different axes)
    or :math:`\\sin a_1 = 0` (proper Euler, first axis repeated).

    Parameters
    ----------
    seq : str
        One of the 12 sequences.

    Returns
    -------
    ndarray, shape (2,)
        ``[-π/2, π/2]`` for a Tait-Bryan sequence, ``[0, π]`` for a proper
        Euler sequence (every other lock angle differs from one of them by a
        multiple of 2π).

    Raises
    ------
    ValueError
        If ``seq`` is not one of the 12 sequences.

    Examples
    --------
    >>> import numpy as np
    >>> np.degrees(gimbal_lock_angles("xyz")), np.degrees(gimbal_lock_angles("zxz"))
    (array([-90.,  90.]), array([  0., 180.]))
    """
    i, _, k = parse_sequence(seq)
    if i == k:
        return np.array([0.0, np.pi])
    return np.array([-0.5 * np.pi, 0.5 * np.pi])


def distance_to_gimbal_lock(angles, seq) -> np.ndarray:
    """Angle (radians) between the middle angle and the nearest lock angle.

    :math:`\\arcsin|\\cos a_1|` for a Tait-Bryan sequence and
    :math:`\\arcsin|\\sin a_1|` for a proper Euler sequence, which equals
    :math:`|a_1 - a_\\text{lock}|` up to multiples of 2π and lies in ``[0, π/2]``.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Euler angles in radians (intrinsic or extrinsic: the result is the same).
    seq : str
        One of the 12 sequences.

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> import numpy as np
    >>> np.round(np.degrees(distance_to_gimbal_lock(np.radians([10.0, 60.0, 5.0]), "xyz")), 9)
    np.float64(30.0)
    >>> np.round(np.degrees(distance_to_gimbal_lock(np.radians([10.0, 30.0, 5.0]), "zxz")), 9)
    np.float64(30.0)
    """
    i, _, k = parse_sequence(seq)
    middle = as_float_array(angles, "angles", (3,))[..., 1]
    off = np.abs(np.sin(middle)) if i == k else np.abs(np.cos(middle))
    return np.arcsin(np.minimum(off, 1.0))


def is_gimbal_locked(angles, seq, tol=1e-6) -> np.ndarray:
    """Whether the middle angle is within ``tol`` radians of a lock angle.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Euler angles in radians.
    seq : str
        One of the 12 sequences.
    tol : float, default 1e-6
        Largest distance, in radians, still counted as locked; must be >= 0.

    Returns
    -------
    ndarray of bool, shape (...)

    Examples
    --------
    >>> is_gimbal_locked([0.3, np.pi / 2, -1.0], "xyz")
    array(True)
    >>> is_gimbal_locked([0.3, np.pi / 2, -1.0], "zxz")
    array(False)
    """
    tol = float(as_float_array(tol, "tol", ()))
    if tol < 0:
        raise ValueError(f"tol must be >= 0, got {tol}")
    return np.asarray(distance_to_gimbal_lock(angles, seq) <= tol)


def unreachable_axis(angles, seq, extrinsic=False) -> np.ndarray:
    """World direction that no angle rate turns about when the sequence is locked.

    The unit vector perpendicular to the outer (fixed-to-the-world) axis and
    the middle axis of the gimbal: the left null vector of
    :func:`euler_rate_jacobian` at gimbal lock. Away from lock it is still
    defined, and only the third axis (the inner one) has a component along it,
    :math:`\\pm\\cos a_1` (Tait-Bryan) or :math:`\\pm\\sin a_1` (proper Euler).

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Euler angles in radians.
    seq : str
        One of the 12 sequences.
    extrinsic : bool, default False
        Angles about the fixed axes instead of the moving ones.

    Returns
    -------
    ndarray, shape (..., 3)
        Unit vectors in the world frame.

    Examples
    --------
    >>> np.round(unreachable_axis([0.0, np.pi / 2, 0.0], "xyz"), 12)   # world z
    array([0., 0., 1.])
    >>> np.round(unreachable_axis([0.0, np.pi / 2, 0.0], "xyz", extrinsic=True), 12) + 0.0  # world -x
    array([-1.,  0.,  0.])
    """
    columns, _, _ = _axis_columns(angles, seq, extrinsic)
    outer, middle = (columns[2], columns[1]) if extrinsic else (columns[0], columns[1])
    n = np.cross(outer, middle)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)
