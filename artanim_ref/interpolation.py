"""Interpolation of rotations on the unit quaternion sphere.

References
----------
K. Shoemake, "Animating rotation with quaternion curves", SIGGRAPH 1985.
"""

from __future__ import annotations

import numpy as np

from artanim_ref._blocks import blockwise
from artanim_ref._validate import as_float_array, as_unit_quat
from artanim_ref.euler import euler_to_quat, quat_to_euler


def _shortest(q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """``q1`` or ``-q1``, whichever is on ``q0``'s hemisphere (same rotation)."""
    dot = np.einsum("...i,...i->...", q0, q1)
    return np.where((dot < 0)[..., None], -q1, q1)


@blockwise((4,), (4,), ())
def slerp(q0, q1, t, short_way: bool = True) -> np.ndarray:
    """Spherical linear interpolation along the shortest arc (or along the arc as given).

    .. math::

        \\mathrm{slerp}(q_0, q_1, t) =
        \\frac{\\sin((1-t)\\Omega)}{\\sin\\Omega} q_0 + \\frac{\\sin(t\\Omega)}{\\sin\\Omega} q_1,

    where :math:`\\Omega` is the angle between :math:`q_0` and :math:`q_1` on
    :math:`S^3`, after :math:`q_1` is replaced by :math:`-q_1` when
    :math:`q_0 \\cdot q_1 < 0` (the same rotation, reached the short way).
    The rotation turns at constant angular speed about a fixed axis. The
    weights are evaluated as :math:`(1-t)\\,\\mathrm{sinc}((1-t)\\Omega)/\\mathrm{sinc}\\,\\Omega`
    and :math:`t\\,\\mathrm{sinc}(t\\Omega)/\\mathrm{sinc}\\,\\Omega`, so equal or
    nearly equal inputs need no special case, and :math:`\\Omega` is
    :math:`2\\,\\mathrm{atan2}(|q_1 - q_0|, |q_1 + q_0|)`, accurate for tiny arcs.

    With ``short_way=False`` no sign is changed and the path is the great arc
    from ``q0`` to ``q1`` as given (up to 360° of rotation). A construction
    built from slerps, such as :func:`~artanim_ref.keyframes.squad`, needs
    this: a sign choice inside it would jump to the antipode mid-segment.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Unit quaternions.
    t : array_like, shape (...)
        Interpolation parameters; 0 gives ``q0`` exactly and 1 gives ``q1``
        (or ``-q1`` when that is the short way) exactly. Broadcasts with the
        leading dimensions of ``q0`` and ``q1``.
    short_way : bool
        Replace ``q1`` by ``-q1`` when that is closer to ``q0`` (default). With
        ``False``, interpolate along the arc to ``q1`` itself; ``q0`` and ``q1``
        must then not be antipodal.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat, quat_angle
    >>> q0, q1 = axis_angle_to_quat([0, 0, 1], 0.0), axis_angle_to_quat([0, 0, 1], 1.2)
    >>> np.allclose(slerp(q0, q1, 0.25), axis_angle_to_quat([0, 0, 1], 0.3))   # constant speed
    True
    >>> np.allclose(slerp(q0, -q1, 0.25), slerp(q0, q1, 0.25))   # short arc whatever the sign
    True
    >>> slerp(q0, q1, np.linspace(0, 1, 5)).shape
    (5, 4)
    >>> import artanim_ref as ref
    >>> q1 = -ref.axis_angle_to_quat([0.0, 0.0, 1.0], np.pi / 3)       # 60° about z, stored with w < 0
    >>> round(float(np.degrees(ref.quat_angle(ref.IDENTITY, ref.slerp(ref.IDENTITY, q1, 0.5)))), 9)
    30.0
    >>> round(float(np.degrees(ref.quat_angle(ref.IDENTITY, ref.slerp(ref.IDENTITY, q1, 0.5, short_way=False)))), 9)
    150.0
    """
    q0 = as_unit_quat(q0, "q0")
    q1 = as_unit_quat(q1, "q1")
    if short_way:
        q1 = _shortest(q0, q1)
    t = as_float_array(t, "t", ())[..., None]
    omega = 2.0 * np.arctan2(
        np.linalg.norm(q1 - q0, axis=-1), np.linalg.norm(q1 + q0, axis=-1)
    )[..., None]
    if not short_way and np.any(np.pi - omega < 1e-12):
        raise ValueError("slerp(short_way=False): q0 and q1 are antipodal (q1 = -q0), so no single arc joins them")
    sinc_omega = np.sinc(omega / np.pi)
    w0 = (1.0 - t) * np.sinc((1.0 - t) * omega / np.pi) / sinc_omega
    w1 = t * np.sinc(t * omega / np.pi) / sinc_omega
    return w0 * q0 + w1 * q1


def nlerp(q0, q1, t) -> np.ndarray:
    """Normalized linear interpolation along the shortest arc.

    :math:`\\mathrm{normalize}((1-t)\\,q_0 + t\\,q_1)`: the same path as
    :func:`slerp` but not at constant speed (fastest in the middle).

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Unit quaternions.
    t : array_like, shape (...)

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat
    >>> q0, q1 = axis_angle_to_quat([0, 0, 1], 0.0), axis_angle_to_quat([0, 0, 1], 1.2)
    >>> np.allclose(nlerp(q0, q1, 0.5), slerp(q0, q1, 0.5))   # the halfway points agree
    True
    >>> np.allclose(nlerp(q0, q1, 0.25), slerp(q0, q1, 0.25))  # elsewhere nlerp is not constant speed
    False
    """
    q0 = as_unit_quat(q0, "q0")
    q1 = _shortest(q0, as_unit_quat(q1, "q1"))
    t = as_float_array(t, "t", ())[..., None]
    q = (1.0 - t) * q0 + t * q1
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def euler_lerp(q0, q1, t, seq: str = "xyz", extrinsic: bool = False) -> np.ndarray:
    """Interpolate the Euler angles of two rotations linearly, as keyframed angle channels do.

    .. math:: q(t) = \\mathrm{euler\\_to\\_quat}((1 - t)\\,e_0 + t\\,e_1),
              \\quad e_i = \\mathrm{quat\\_to\\_euler}(q_i)

    Fine for most joints; for tumbling bodies the path can be far longer than
    the geodesic that :func:`slerp` follows.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Non-zero quaternions.
    t : array_like, shape (...)
        Interpolation parameters.
    seq : str
        Euler sequence of the angle channels.
    extrinsic : bool
        Fixed-axis angles instead of moving-axis ones.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat
    >>> q0, q1 = axis_angle_to_quat([1, 0, 0], 0.2), axis_angle_to_quat([1, 0, 0], 1.0)
    >>> np.allclose(euler_lerp(q0, q1, 0.5), axis_angle_to_quat([1, 0, 0], 0.6))  # one axis: like slerp
    True
    """
    e0 = quat_to_euler(q0, seq, extrinsic)
    e1 = quat_to_euler(q1, seq, extrinsic)
    t = as_float_array(t, "t", ())[..., None]
    return euler_to_quat((1.0 - t) * e0 + t * e1, seq, extrinsic)
