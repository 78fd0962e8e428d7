"""Joint limits: swing (cone) and twist limits on quaternions, box limits on Euler angles.

A joint's local rotation ``q`` is split about the bone axis :math:`\\hat{\\mathbf{a}}`
into ``q = swing ⊗ twist`` (:func:`artanim_ref.swing_twist`). The **swing** tilts
the bone; its angle is the angle between :math:`\\hat{\\mathbf{a}}` and the rotated
bone :math:`R\\hat{\\mathbf{a}}` (the twist leaves :math:`\\hat{\\mathbf{a}}` alone):

.. math:: \\cos\\theta_s = \\hat{\\mathbf{a}}\\cdot R\\,\\hat{\\mathbf{a}}
          = 1 - 2\\left(|\\mathbf{v}|^2 - (\\mathbf{v}\\cdot\\hat{\\mathbf{a}})^2\\right),

with :math:`q = (w, \\mathbf{v})`. For :math:`\\hat{\\mathbf{a}} = \\hat{\\mathbf{x}}` this is
the slide's cone formula :math:`(1 - \\cos\\theta_s)/2 = q_y^2 + q_z^2`. The **twist**
turns the bone about its own axis by

.. math:: \\tan(\\theta_t / 2) = \\frac{\\mathbf{v}\\cdot\\hat{\\mathbf{a}}}{w},

the slide's twist formula, with :math:`\\theta_t` taken in :math:`(-\\pi, \\pi]`. Both hold
for the full ``q``, not only for its swing or twist part.

A cone limit keeps :math:`\\theta_s \\le` ``max_swing`` by shortening the swing
about its own axis; a twist limit takes :math:`\\theta_t` to ``[lo, hi]`` (to the
limit nearer on the circle). Both
act on angles, never on the quaternion's components.
"""

from __future__ import annotations

import numpy as np

from artanim_ref._validate import as_axis, as_float_array, as_quat
from artanim_ref.quaternion import axis_angle_to_quat, quat_mul, quat_normalize, quat_to_axis_angle
from artanim_ref.swing_twist import swing_twist

__all__ = [
    "swing_angle",
    "twist_angle",
    "cone_limit_violation",
    "clamp_cone",
    "clamp_twist",
    "clamp_joint",
    "clamp_euler",
]


def _wrap_pi(angle):
    """Angles wrapped into ``(-π, π]``."""
    wrapped = np.pi - np.mod(np.pi - angle, 2.0 * np.pi)
    return wrapped


def _max_swing(max_swing):
    m = as_float_array(max_swing, "max_swing", ())
    if np.any((m < 0) | (m > np.pi)):
        raise ValueError("max_swing must be an angle in radians between 0 and π (the cone's half-angle)")
    return m


def _twist_bounds(lo, hi):
    lo = as_float_array(lo, "lo", ())
    hi = as_float_array(hi, "hi", ())
    if np.any(lo > hi):
        raise ValueError("the twist range needs lo <= hi (radians)")
    if np.any((lo < -np.pi) | (hi > np.pi)):
        raise ValueError("the twist limits must lie in [-π, π] radians")
    return lo, hi


def _inputs(q, axis):
    q = quat_normalize(as_quat(q))
    axis = as_axis(axis)
    return q, axis


def swing_angle(q, axis) -> np.ndarray:
    """Swing angle: how far the rotation tilts the bone ``axis`` away from itself.

    .. math:: \\theta_s = \\angle(\\hat{\\mathbf{a}}, R\\hat{\\mathbf{a}})
              = 2\\,\\mathrm{atan2}\\left(|\\mathbf{v}_\\perp|,
              \\sqrt{w^2 + (\\mathbf{v}\\cdot\\hat{\\mathbf{a}})^2}\\right),
              \\quad \\mathbf{v}_\\perp = \\mathbf{v} - (\\mathbf{v}\\cdot\\hat{\\mathbf{a}})\\hat{\\mathbf{a}},

    the rotation angle of the swing part of ``q = swing ⊗ twist``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions (normalized here).
    axis : array_like, shape (..., 3)
        Bone (twist) axes in the joint's frame; normalized here.

    Returns
    -------
    ndarray, shape (...)
        Angles in ``[0, π]`` radians; the same for ``q`` and ``-q``.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat, quat_mul
    >>> q = quat_mul(axis_angle_to_quat([0, 0, 1], 0.5), axis_angle_to_quat([1, 0, 0], 1.2))   # twist, then swing
    >>> np.round(swing_angle(q, [1, 0, 0]), 12)          # the bone x tilts by the swing only
    np.float64(0.5)
    """
    q, axis = _inputs(q, axis)
    swing, _ = swing_twist(q, axis)
    return quat_to_axis_angle(swing)[1]


def twist_angle(q, axis) -> np.ndarray:
    """Signed twist angle about ``axis``: :math:`\\tan(\\theta_t/2) = (\\mathbf{v}\\cdot\\hat{\\mathbf{a}})/w`.

    The angle of the twist part of ``q = swing ⊗ twist`` (right-hand rule
    about ``axis``), computed as :math:`2\\,\\mathrm{atan2}(\\mathbf{v}\\cdot\\hat{\\mathbf{a}}, w)`
    wrapped into :math:`(-\\pi, \\pi]`, so that ``q`` and ``-q`` give the same angle.
    When the swing is a half turn (``w = v·a = 0``) the twist is undefined; 0 is returned.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions (normalized here).
    axis : array_like, shape (..., 3)
        Twist axes; normalized here.

    Returns
    -------
    ndarray, shape (...)
        Angles in ``(-π, π]`` radians.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat, quat_mul
    >>> q = quat_mul(axis_angle_to_quat([0, 0, 1], 0.5), axis_angle_to_quat([1, 0, 0], -1.2))
    >>> np.round(twist_angle(q, [1, 0, 0]), 12)
    np.float64(-1.2)
    >>> np.round(twist_angle(-q, [1, 0, 0]), 12)         # the same for -q
    np.float64(-1.2)
    """
    q, axis = _inputs(q, axis)
    _, twist = swing_twist(q, axis)
    along = np.einsum("...i,...i->...", twist[..., 1:], np.broadcast_to(axis, twist[..., 1:].shape))
    return _wrap_pi(2.0 * np.arctan2(along, twist[..., 0]))


def cone_limit_violation(q, axis, max_swing) -> np.ndarray:
    """How far the swing goes past the cone: :math:`\\max(\\theta_s - \\theta_{max}, 0)`.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    axis : array_like, shape (..., 3)
        Bone axes.
    max_swing : array_like, shape (...)
        Cone half-angles in ``[0, π]`` radians.

    Returns
    -------
    ndarray, shape (...)
        Radians; 0 inside the cone.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat
    >>> q = axis_angle_to_quat([0, 1, 0], np.radians([30.0, 70.0]))   # swings of 30° and 70°
    >>> np.round(np.degrees(cone_limit_violation(q, [1, 0, 0], np.radians(45.0))), 9)
    array([ 0., 25.])
    """
    max_swing = _max_swing(max_swing)
    return np.maximum(swing_angle(q, axis) - max_swing, 0.0)


def _limit_swing(swing, max_swing):
    """Swings shortened to at most ``max_swing`` about their own axes."""
    swing_axis, angle = quat_to_axis_angle(swing)
    return np.where((angle > max_swing)[..., None], axis_angle_to_quat(swing_axis, np.minimum(angle, max_swing)),
                    swing)


def clamp_cone(q, axis, max_swing) -> np.ndarray:
    """Limit the swing to a cone of half-angle ``max_swing`` about ``axis``, keeping the twist.

    With ``q = s ⊗ t``, returns :math:`s' \\otimes t` where :math:`s'` turns about the
    same axis as :math:`s` by :math:`\\min(\\theta_s, \\theta_{max})`: the bone moves back
    to the cone's rim along the great circle it left by. Rotations inside the cone
    come back unchanged (normalized).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions.
    axis : array_like, shape (..., 3)
        Bone axes (the cone's axis).
    max_swing : array_like, shape (...)
        Cone half-angles in ``[0, π]`` radians.

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternions with ``swing_angle <= max_swing`` and the same twist angle.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat
    >>> q = axis_angle_to_quat([0, 1, 0], np.radians(70.0))
    >>> np.allclose(clamp_cone(q, [1, 0, 0], np.radians(45.0)), axis_angle_to_quat([0, 1, 0], np.radians(45.0)))
    True
    >>> inside = axis_angle_to_quat([0, 1, 0], np.radians(30.0))
    >>> np.allclose(clamp_cone(inside, [1, 0, 0], np.radians(45.0)), inside)   # inside the cone: unchanged
    True
    """
    q, axis = _inputs(q, axis)
    max_swing = _max_swing(max_swing)
    swing, twist = swing_twist(q, axis)
    limited = quat_mul(_limit_swing(swing, max_swing), twist)
    inside = quat_to_axis_angle(swing)[1] <= max_swing
    return np.where(inside[..., None], q, limited)


def _nearer_limit(theta, lo, hi):
    """``theta`` inside ``[lo, hi]``, else whichever limit is nearer on the circle (ties: ``np.clip``'s)."""
    d_lo = np.abs(_wrap_pi(theta - lo))
    d_hi = np.abs(_wrap_pi(theta - hi))
    outside = np.where(d_hi < d_lo, hi, np.where(d_lo < d_hi, lo, np.clip(theta, lo, hi)))
    return np.where((theta >= lo) & (theta <= hi), theta, outside)


def clamp_twist(q, axis, lo, hi) -> np.ndarray:
    """Limit the twist about ``axis`` to ``[lo, hi]``, keeping the swing.

    With ``q = s ⊗ t``, returns :math:`s \\otimes t'` where :math:`t'` turns about
    ``axis`` by :math:`\\theta'`: the twist :math:`\\theta_t` itself (from
    :func:`twist_angle`) when it lies in ``[lo, hi]``, else the limit **nearer on
    the circle**, the one reached by the smaller turn. A twist is an angle
    on a circle: with the range :math:`[-30°, 90°]`, a twist of :math:`-170°` is
    :math:`100°` past :math:`90°` (through :math:`\\pm 180°`) but :math:`140°` short of
    :math:`-30°`, so it goes to :math:`90°`; clipping the number in
    :math:`(-\\pi, \\pi]` would pick :math:`-30°`. Rotations within the range come
    back unchanged (normalized).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions.
    axis : array_like, shape (..., 3)
        Twist axes.
    lo, hi : array_like, shape (...)
        Twist limits in radians, ``-π <= lo <= hi <= π``.

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternions with ``lo <= twist_angle <= hi`` and the same swing.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref import axis_angle_to_quat, twist_angle
    >>> q = axis_angle_to_quat([1.0, 0.0, 0.0], np.radians(-170))
    >>> c = clamp_twist(q, [1.0, 0.0, 0.0], np.radians(-30), np.radians(90))
    >>> round(float(np.degrees(twist_angle(c, [1.0, 0.0, 0.0]))), 6)
    90.0
    >>> from artanim_ref.quaternion import axis_angle_to_quat, quat_mul
    >>> swing = axis_angle_to_quat([0, 0, 1], 0.4)
    >>> q = quat_mul(swing, axis_angle_to_quat([1, 0, 0], 2.0))
    >>> clamped = clamp_twist(q, [1, 0, 0], -1.0, 1.0)
    >>> np.round(twist_angle(clamped, [1, 0, 0]), 12), np.round(swing_angle(clamped, [1, 0, 0]), 12)
    (np.float64(1.0), np.float64(0.4))
    """
    q, axis = _inputs(q, axis)
    lo, hi = _twist_bounds(lo, hi)
    swing, _ = swing_twist(q, axis)
    theta = twist_angle(q, axis)
    limited_angle = _nearer_limit(theta, lo, hi)
    limited = quat_mul(swing, axis_angle_to_quat(axis, limited_angle))
    return np.where((limited_angle == theta)[..., None], q, limited)


def clamp_joint(q, axis, max_swing, twist_range) -> np.ndarray:
    """Swing-twist joint limits: a cone for the swing and a range for the twist.

    With ``q = s ⊗ t``, returns :math:`s' \\otimes t'`, :math:`s'` as in
    :func:`clamp_cone` and :math:`t'` as in :func:`clamp_twist`. The two limits are
    independent: ``clamp_joint(q, a, m, (lo, hi)) == clamp_twist(clamp_cone(q, a, m), a, lo, hi)``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
    axis : array_like, shape (..., 3)
        Bone axes.
    max_swing : array_like, shape (...)
        Cone half-angles in ``[0, π]`` radians.
    twist_range : array_like, shape (..., 2)
        ``(lo, hi)`` twist limits in radians, ``-π <= lo <= hi <= π``.

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternions within both limits.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat, quat_mul
    >>> q = quat_mul(axis_angle_to_quat([0, 0, 1], 1.0), axis_angle_to_quat([1, 0, 0], -2.0))
    >>> c = clamp_joint(q, [1, 0, 0], 0.5, (-1.5, 1.5))
    >>> np.round(swing_angle(c, [1, 0, 0]), 12), np.round(twist_angle(c, [1, 0, 0]), 12)
    (np.float64(0.5), np.float64(-1.5))
    """
    bounds = as_float_array(twist_range, "twist_range", (2,))
    return clamp_twist(clamp_cone(q, axis, max_swing), axis, bounds[..., 0], bounds[..., 1])


def clamp_euler(angles, lo, hi) -> np.ndarray:
    """Box limits on Euler angles: each angle clipped to its own range.

    .. math:: \\alpha_i' = \\min(\\max(\\alpha_i, lo_i), hi_i)

    Easy and what the sliders of a rig do, but the box's shape depends on the
    sequence and is not a natural region of rotations near gimbal lock.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Euler angles in radians (any sequence).
    lo, hi : array_like, shape (..., 3)
        Lower and upper limits per angle, ``lo <= hi``.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np
    >>> clamp_euler([0.5, -2.0, 3.0], [-1.0, -1.0, -1.0], [1.0, 1.0, 1.0])
    array([ 0.5, -1. ,  1. ])
    """
    angles = as_float_array(angles, "angles", (3,))
    lo = as_float_array(lo, "lo", (3,))
    hi = as_float_array(hi, "hi", (3,))
    if np.any(lo > hi):
        raise ValueError("each Euler-angle limit needs lo <= hi")
    return np.clip(angles, lo, hi)
