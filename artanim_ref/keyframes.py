"""Key-frame interpolation: splines through keyed values and keyed orientations.

Every channel (one joint angle, one root coordinate, one joint's orientation)
has its own key times: the animator keys a joint where it matters, and the
system fills in the frames in between (*in-betweening*).

Scalar and vector channels use cubic Hermite segments,

.. math::

    p(s) = h_{00}(s)\\,p_0 + h_{10}(s)\\,m_0 + h_{01}(s)\\,p_1 + h_{11}(s)\\,m_1,
    \\qquad s \\in [0, 1],

with Catmull-Rom tangents (:func:`catmull_rom_tangents`), or Bezier curves
(:func:`bezier`, de Casteljau). Orientation channels use piecewise slerp
(:func:`slerp_keys`), spherical Bezier curves (:func:`slerp_bezier`) or
Shoemake's spherical cubic (:func:`squad_keys`).

Key times are strictly increasing; a time before the first key holds the
first value and a time after the last key holds the last one (clamping).

References
----------
K. Shoemake, "Animating rotation with quaternion curves", SIGGRAPH 1985 (slerp, spherical Bezier curves).
K. Shoemake, "Quaternion calculus and fast animation", SIGGRAPH 1987 course notes (squad).
"""

from __future__ import annotations

import numpy as np

from artanim_ref._validate import as_float_array, as_unit_quat
from artanim_ref.interpolation import slerp
from artanim_ref.quaternion import axis_angle_to_quat, quat_inv, quat_log, quat_mul

__all__ = [
    "INTERPOLATION_METHODS",
    "align_hemispheres",
    "angular_velocity",
    "bezier",
    "catmull_rom_tangents",
    "hermite",
    "hermite_basis",
    "hermite_to_bezier",
    "interpolate_keys",
    "key_segments",
    "slerp_bezier",
    "slerp_keys",
    "squad",
    "squad_intermediates",
    "squad_keys",
]

INTERPOLATION_METHODS = ("step", "linear", "catmull_rom")
"""Methods of :func:`interpolate_keys`."""


# --------------------------------------------------------------------------- one segment


def hermite_basis(s) -> np.ndarray:
    """The four cubic Hermite basis functions at ``s``.

    .. math::

        h_{00} = 2s^3 - 3s^2 + 1,\\quad h_{10} = s^3 - 2s^2 + s,\\quad
        h_{01} = -2s^3 + 3s^2,\\quad h_{11} = s^3 - s^2

    :math:`h_{00}, h_{01}` weigh the end points, :math:`h_{10}, h_{11}` the
    tangents.

    Parameters
    ----------
    s : array_like, shape (...)
        Local parameter, 0 at the segment's start and 1 at its end.

    Returns
    -------
    ndarray, shape (..., 4)
        ``(h00, h10, h01, h11)``.

    Examples
    --------
    >>> import numpy as np
    >>> hermite_basis(0.0), hermite_basis(1.0)           # only h00 at s = 0, only h01 at s = 1
    (array([1., 0., 0., 0.]), array([0., 0., 1., 0.]))
    >>> hermite_basis(0.5)                               # (1/2, 1/8, 1/2, -1/8)
    array([ 0.5  ,  0.125,  0.5  , -0.125])
    """
    s = as_float_array(s, "s", ())
    s2, s3 = s * s, s * s * s
    return np.stack([2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2], axis=-1)


def hermite(p0, m0, p1, m1, s) -> np.ndarray:
    """Cubic Hermite segment from ``p0`` (tangent ``m0``) to ``p1`` (tangent ``m1``).

    .. math:: p(s) = h_{00}(s)\\,p_0 + h_{10}(s)\\,m_0 + h_{01}(s)\\,p_1 + h_{11}(s)\\,m_1

    (basis in :func:`hermite_basis`), so :math:`p(0) = p_0`, :math:`p(1) = p_1`,
    :math:`p'(0) = m_0`, :math:`p'(1) = m_1`. The tangents are derivatives with
    respect to ``s``: a tangent per unit *time* ``v`` over a segment lasting
    ``h`` enters as ``m = h v``.

    Parameters
    ----------
    p0, m0, p1, m1 : array_like, shape (...)
        End values and end tangents; all arguments broadcast together (give
        ``s`` a trailing axis of length 1 for vector-valued points).
    s : array_like, shape (...)
        Local parameter in [0, 1] (other values extrapolate the cubic).

    Returns
    -------
    ndarray, broadcast shape of the arguments

    Examples
    --------
    >>> import numpy as np
    >>> s = np.linspace(0, 1, 5)
    >>> np.allclose(hermite(0.0, 1.0, 1.0, 1.0, s), s)   # unit tangents between 0 and 1: the line p = s
    True
    >>> hermite(2.0, 0.0, 5.0, 0.0, [0.0, 1.0])          # it starts and ends on the keys
    array([2., 5.])
    """
    p0, m0, p1, m1 = (as_float_array(a, n, ()) for a, n in ((p0, "p0"), (m0, "m0"), (p1, "p1"), (m1, "m1")))
    s = as_float_array(s, "s", ())
    h = hermite_basis(s)
    return h[..., 0] * p0 + h[..., 1] * m0 + h[..., 2] * p1 + h[..., 3] * m1


def hermite_to_bezier(p0, m0, p1, m1) -> np.ndarray:
    """Control points of the cubic Bezier curve equal to a Hermite segment.

    .. math:: b_0 = p_0,\\quad b_1 = p_0 + m_0/3,\\quad b_2 = p_1 - m_1/3,\\quad b_3 = p_1

    Parameters
    ----------
    p0, m0, p1, m1 : array_like, shape (...)
        As in :func:`hermite` (tangents per unit ``s``).

    Returns
    -------
    ndarray, shape (4, ...)
        Control points, first axis, ready for :func:`bezier`.

    Examples
    --------
    >>> import numpy as np
    >>> hermite_to_bezier(0.0, 3.0, 1.0, 3.0)            # b1 = p0 + m0/3, b2 = p1 - m1/3
    array([0., 1., 0., 1.])
    >>> s = np.linspace(0, 1, 7)
    >>> np.allclose(bezier(hermite_to_bezier(0.0, 2.0, 1.0, -1.0), s), hermite(0.0, 2.0, 1.0, -1.0, s))
    True
    """
    p0, m0, p1, m1 = np.broadcast_arrays(
        *(as_float_array(a, n, ()) for a, n in ((p0, "p0"), (m0, "m0"), (p1, "p1"), (m1, "m1"))))
    return np.stack([p0, p0 + m0 / 3.0, p1 - m1 / 3.0, p1])


def bezier(control_points, s) -> np.ndarray:
    """Bezier curve of degree ``n`` by de Casteljau's algorithm.

    Repeated linear interpolation of neighbouring control points,
    :math:`b_i^{(r)} = (1 - s)\\,b_i^{(r-1)} + s\\,b_{i+1}^{(r-1)}`, until one
    point is left; it equals :math:`\\sum_i \\binom{n}{i} s^i (1-s)^{n-i}\\,b_i`.

    Parameters
    ----------
    control_points : array_like, shape (n + 1, *D)
        The control points ``b_0 ... b_n`` (scalars, ``D = ()``, or points of
        shape ``D``, e.g. ``(2,)`` or ``(3,)``), along the first axis.
    s : array_like, shape S
        Curve parameters in [0, 1].

    Returns
    -------
    ndarray, shape S + D

    Examples
    --------
    >>> import numpy as np
    >>> bezier([0.0, 1.0, 0.0], 0.5)                     # quadratic: (0 + 2·1 + 0) / 4
    array(0.5)
    >>> bezier([[0.0, 0.0], [1.0, 2.0]], 0.25)           # degree 1 is the straight line
    array([0.25, 0.5 ])
    """
    b = as_float_array(control_points, "control_points", ())
    if b.ndim == 0 or b.shape[0] < 1:
        raise ValueError(f"control_points must have at least one point along the first axis; got shape {b.shape}")
    s = as_float_array(s, "s", ())
    point_shape = b.shape[1:]
    s = s.reshape(s.shape + (1,) * len(point_shape))
    points = [b[i] for i in range(b.shape[0])]
    while len(points) > 1:
        points = [(1.0 - s) * a + s * c for a, c in zip(points[:-1], points[1:], strict=True)]
    return np.broadcast_to(points[0], s.shape[: s.ndim - len(point_shape)] + point_shape).copy()


# --------------------------------------------------------------------------- key channels


def _key_times(times, n_min: int = 1) -> np.ndarray:
    times = as_float_array(times, "times", ())
    if times.ndim != 1 or times.size < n_min:
        raise ValueError(f"times must be a 1-D array of at least {n_min} key time(s); got shape {times.shape}")
    if np.any(np.diff(times) <= 0):
        raise ValueError("times must be strictly increasing (one key per time)")
    return times


def _key_values(values, n_keys: int, name: str = "values", tail: tuple[int, ...] = ()) -> np.ndarray:
    values = as_float_array(values, name, tail)
    if values.ndim < 1 + len(tail) or values.shape[0] != n_keys:
        raise ValueError(f"{name} must have one entry per key time ({n_keys}) along its first axis; "
                         f"got shape {values.shape}")
    return values


def key_segments(times, t) -> tuple[np.ndarray, np.ndarray]:
    """Which key segment each time falls in, and the local parameter there.

    .. math:: s = \\frac{t - t_k}{t_{k+1} - t_k}, \\qquad t_k \\le t < t_{k+1},

    with ``t`` clamped to ``[t_0, t_{K-1}]`` first (the last key belongs to
    the last segment, at ``s = 1``).

    Parameters
    ----------
    times : array_like, shape (K,)
        Strictly increasing key times, ``K >= 2``.
    t : array_like, shape (...)
        Query times.

    Returns
    -------
    k : ndarray of int, shape (...)
        Segment index in ``0 .. K-2``.
    s : ndarray, shape (...)
        Local parameter in [0, 1].

    Examples
    --------
    >>> import numpy as np
    >>> k, s = key_segments([0.0, 1.0, 3.0], [0.5, 2.0, 3.0, 9.0])
    >>> k, s                                             # the last key and later times: segment 1, s = 1
    (array([0, 1, 1, 1]), array([0.5, 0.5, 1. , 1. ]))
    """
    times = _key_times(times, 2)
    t = np.clip(as_float_array(t, "t", ()), times[0], times[-1])
    k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.size - 2)
    s = (t - times[k]) / (times[k + 1] - times[k])
    return k, s


def catmull_rom_tangents(times, values) -> np.ndarray:
    """Catmull-Rom tangents (per unit time) at non-uniformly spaced keys.

    .. math::

        v_k = \\frac{p_{k+1} - p_{k-1}}{t_{k+1} - t_{k-1}} \\;(0 < k < K-1),\\qquad
        v_0 = \\frac{p_1 - p_0}{t_1 - t_0},\\qquad
        v_{K-1} = \\frac{p_{K-1} - p_{K-2}}{t_{K-1} - t_{K-2}}

    A Hermite segment from key ``k`` to ``k + 1`` uses ``m = (t_{k+1} - t_k) v``.

    Parameters
    ----------
    times : array_like, shape (K,)
        Strictly increasing key times, ``K >= 2``.
    values : array_like, shape (K, *D)
        Keyed values.

    Returns
    -------
    ndarray, shape (K, *D)

    Examples
    --------
    >>> import numpy as np
    >>> catmull_rom_tangents([0.0, 1.0, 3.0], [0.0, 2.0, 6.0])   # collinear keys: the line's slope, 2
    array([2., 2., 2.])
    """
    times = _key_times(times, 2)
    p = _key_values(values, times.size)
    dt = times.reshape((-1,) + (1,) * (p.ndim - 1))
    v = np.empty_like(p)
    v[1:-1] = (p[2:] - p[:-2]) / (dt[2:] - dt[:-2])
    v[0] = (p[1] - p[0]) / (dt[1] - dt[0])
    v[-1] = (p[-1] - p[-2]) / (dt[-1] - dt[-2])
    return v


def interpolate_keys(times, values, t, method: str = "linear") -> np.ndarray:
    """Value of one keyed channel at times ``t``.

    With segment ``k`` and local parameter ``s`` from :func:`key_segments`
    (``t`` clamped to the key range):

    * ``"step"``: :math:`p_k` (hold the last key; :math:`p_{K-1}` from the last key on);
    * ``"linear"``: :math:`(1 - s)\\,p_k + s\\,p_{k+1}`;
    * ``"catmull_rom"``: :func:`hermite` with :math:`m_k = h_k v_k`,
      :math:`m_{k+1} = h_k v_{k+1}`, :math:`h_k = t_{k+1} - t_k` and ``v`` from
      :func:`catmull_rom_tangents`. The curve passes through every key with a
      continuous first derivative; it may overshoot the keyed values.

    Parameters
    ----------
    times : array_like, shape (K,)
        Strictly increasing key times of this channel.
    values : array_like, shape (K, *D)
        Keyed values (``D = ()`` for one angle).
    t : array_like, shape S
        Query times.
    method : {"step", "linear", "catmull_rom"}

    Returns
    -------
    ndarray, shape S + D

    Examples
    --------
    >>> import numpy as np
    >>> times, values = [0.0, 1.0, 3.0], [0.0, 10.0, 0.0]
    >>> interpolate_keys(times, values, [0.5, 2.0])
    array([5., 5.])
    >>> interpolate_keys(times, values, [0.5, 2.0], "step")
    array([ 0., 10.])
    >>> interpolate_keys(times, values, times, "catmull_rom")   # every method passes through the keys
    array([ 0., 10.,  0.])
    """
    if method not in INTERPOLATION_METHODS:
        raise ValueError(f"method must be one of {INTERPOLATION_METHODS}; got {method!r}")
    times = _key_times(times, 1)
    p = _key_values(values, times.size)
    t = as_float_array(t, "t", ())
    point_shape = p.shape[1:]
    if times.size == 1:
        return np.broadcast_to(p[0], t.shape + point_shape).copy()
    k, s = key_segments(times, t)
    s = s.reshape(s.shape + (1,) * len(point_shape))
    if method == "step":
        return np.where(s >= 1.0, p[k + 1], p[k])
    if method == "linear":
        return (1.0 - s) * p[k] + s * p[k + 1]
    v = catmull_rom_tangents(times, p)
    h = (times[k + 1] - times[k]).reshape(s.shape)
    return hermite(p[k], h * v[k], p[k + 1], h * v[k + 1], s)


# --------------------------------------------------------------------------- orientation channels


def align_hemispheres(quats) -> np.ndarray:
    """Flip signs so that each key quaternion is on the previous one's hemisphere.

    :math:`q_k \\leftarrow -q_k` whenever :math:`q_{k-1} \\cdot q_k < 0` (after the
    previous flips). The rotations are unchanged; interpolating between
    neighbours then takes the short way.

    Parameters
    ----------
    quats : array_like, shape (K, 4)
        Unit quaternions.

    Returns
    -------
    ndarray, shape (K, 4)

    Examples
    --------
    >>> import numpy as np
    >>> keys = np.array([[1.0, 0, 0, 0], [-0.8, 0.6, 0, 0], [0.6, -0.8, 0, 0]])
    >>> aligned = align_hemispheres(keys)
    >>> np.sum(aligned[1:] * aligned[:-1], axis=-1)     # each key on the previous one's hemisphere
    array([0.8 , 0.96])
    >>> np.array_equal(aligned, keys * [[1], [-1], [1]])   # only the second key flips
    True
    """
    q = as_unit_quat(quats, "quats")
    if q.ndim != 2:
        raise ValueError(f"quats must be a (K, 4) array of key quaternions; got shape {q.shape}")
    dots = np.einsum("ki,ki->k", q[:-1], q[1:])
    signs = np.concatenate([[1.0], np.cumprod(np.where(dots < 0, -1.0, 1.0))])
    return q * signs[:, None]


def _key_quats(times, quats, n_min: int = 1):
    times = _key_times(times, n_min)
    q = _key_values(quats, times.size, "quats", (4,))
    if q.ndim != 2:
        raise ValueError(f"quats must be a (K, 4) array of key quaternions; got shape {q.shape}")
    return times, align_hemispheres(q)


def slerp_keys(times, quats, t) -> np.ndarray:
    """Piecewise slerp through key orientations.

    .. math:: q(t) = \\mathrm{slerp}(q_k, q_{k+1}, s),\\qquad s = \\frac{t - t_k}{t_{k+1} - t_k}

    each segment along the short arc (neighbouring keys are brought to one
    hemisphere first), ``t`` clamped to the key range. The rotation is
    continuous, but the angular velocity jumps at every key.

    Parameters
    ----------
    times : array_like, shape (K,)
        Strictly increasing key times.
    quats : array_like, shape (K, 4)
        Unit key quaternions.
    t : array_like, shape (...)
        Query times.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat
    >>> keys = axis_angle_to_quat([0, 0, 1], [0.0, 1.0, 3.0])
    >>> np.allclose(slerp_keys([0.0, 1.0, 2.0], keys, 1.5), axis_angle_to_quat([0, 0, 1], 2.0))
    True
    """
    times, q = _key_quats(times, quats)
    t = as_float_array(t, "t", ())
    if times.size == 1:
        return np.broadcast_to(q[0], t.shape + (4,)).copy()
    k, s = key_segments(times, t)
    return slerp(q[k], q[k + 1], s)


def slerp_bezier(control_quats, s) -> np.ndarray:
    """Spherical Bezier curve: de Casteljau's algorithm with slerp in place of lerp (Shoemake 1985).

    .. math::

        b_i^{(r)} = \\mathrm{slerp}\\big(b_i^{(r-1)},\\, b_{i+1}^{(r-1)},\\, s\\big),
        \\qquad b_i^{(0)} = b_i,

    until one quaternion :math:`b_0^{(n)}(s)` is left: :func:`bezier` on the
    sphere. The control quaternions are first brought to one hemisphere
    (:func:`align_hemispheres`); the slerps inside the construction then follow
    their arcs as given (``short_way=False``), for the reason given in
    :func:`squad`. The curve starts at :math:`b_0`, ends at :math:`b_n`, and its
    tangent at :math:`b_0` points along the arc towards :math:`b_1`.

    Parameters
    ----------
    control_quats : array_like, shape (n + 1, 4)
        Unit control quaternions ``b_0 ... b_n`` along the first axis.
    s : array_like, shape S
        Curve parameters in [0, 1].

    Returns
    -------
    ndarray, shape S + (4,)

    Examples
    --------
    About one axis the curve turns by the Bezier curve of the angles,
    here :math:`\\tfrac14 \\cdot 0 + \\tfrac12 \\cdot 1 + \\tfrac14 \\cdot 2 = 1` rad at ``s = 0.5``:

    >>> import numpy as np
    >>> import artanim_ref as ref
    >>> b = ref.axis_angle_to_quat([0.0, 0.0, 1.0], np.array([0.0, 1.0, 2.0]))
    >>> q = ref.slerp_bezier(b, 0.5)
    >>> round(float(2 * np.arctan2(q[3], q[0])), 12)
    1.0
    """
    b = as_unit_quat(control_quats, "control_quats")
    if b.ndim != 2 or b.shape[0] < 1:
        raise ValueError(f"control_quats must be an (n + 1, 4) array of control quaternions; got shape {b.shape}")
    b = align_hemispheres(b)
    s = as_float_array(s, "s", ())
    points = [np.broadcast_to(b[i], s.shape + (4,)) for i in range(b.shape[0])]
    while len(points) > 1:
        points = [slerp(a, c, s, short_way=False) for a, c in zip(points[:-1], points[1:], strict=True)]
    return np.array(points[0], dtype=float)


def squad(q0, q1, s0, s1, h) -> np.ndarray:
    """Shoemake's spherical quadrangle interpolation of one segment.

    .. math::

        \\mathrm{squad}(q_0, q_1, s_0, s_1, h) =
        \\mathrm{slerp}\\big(\\mathrm{slerp}(q_0, q_1, h),\\;
        \\mathrm{slerp}(s_0, s_1, h),\\; 2h(1 - h)\\big)

    the spherical analogue of a cubic Bezier segment with inner control
    points ``s0`` and ``s1`` (:func:`squad_intermediates`). ``h = 0`` gives
    ``q0`` and ``h = 1`` gives ``q1``. The three slerps follow the arcs *as
    given* (``short_way=False``, Shoemake 1987): signs are chosen once, on the
    keys, before the intermediates are computed (:func:`squad_keys`). A slerp
    that picked the short way inside the construction would flip the outer
    slerp's end point to its antipode when the inner results cross
    hemispheres, a 180° jump in the middle of the segment.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Unit quaternions at the segment's ends.
    s0, s1 : array_like, shape (..., 4)
        Unit intermediate quaternions.
    h : array_like, shape (...)
        Local parameter in [0, 1].

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat
    >>> from artanim_ref.interpolation import slerp
    >>> q0, q1 = axis_angle_to_quat([0, 0, 1], 0.0), axis_angle_to_quat([1, 0, 0], 1.0)
    >>> np.allclose(squad(q0, q1, q0, q1, [0.0, 1.0]), [q0, q1])   # h = 0 and h = 1 give the keys
    True
    >>> np.allclose(squad(q0, q1, q0, q1, 0.3), slerp(q0, q1, 0.3))   # intermediates = keys: slerp
    True
    """
    h = as_float_array(h, "h", ())
    return slerp(slerp(q0, q1, h, short_way=False), slerp(s0, s1, h, short_way=False), 2.0 * h * (1.0 - h),
                 short_way=False)


def squad_intermediates(times, quats) -> tuple[np.ndarray, np.ndarray]:
    """Intermediate quaternions that make :func:`squad_keys` C1 at the keys.

    With :math:`L^{+}_k = \\log(q_k^{-1} q_{k+1})`, :math:`L^{-}_k = \\log(q_k^{-1} q_{k-1})`
    and the Catmull-Rom rate :math:`w_k = (L^{+}_k - L^{-}_k) / (t_{k+1} - t_{k-1})`
    (body frame, :math:`w_0 = L^{+}_0/(t_1 - t_0)`, :math:`w_{K-1} = -L^{-}_{K-1}/(t_{K-1} - t_{K-2})`),

    .. math::

        a_k = q_k \\exp\\!\\Big(\\frac{h_k w_k - L^{+}_k}{2}\\Big),\\qquad
        b_k = q_k \\exp\\!\\Big(\\frac{-h_{k-1} w_k - L^{-}_k}{2}\\Big),

    where :math:`h_k = t_{k+1} - t_k`. Segment ``k`` is
    ``squad(q_k, q_{k+1}, a_k, b_{k+1}, s)``. For evenly spaced keys
    :math:`a_k = b_k = q_k \\exp(-(L^{+}_k + L^{-}_k)/4)`, Shoemake's formula;
    for uneven spacing the two differ so that the angular *velocity* (per unit
    time) is continuous at the keys, not only its direction.

    Parameters
    ----------
    times : array_like, shape (K,)
        Strictly increasing key times, ``K >= 2``.
    quats : array_like, shape (K, 4)
        Unit key quaternions (brought to one hemisphere first).

    Returns
    -------
    a, b : ndarray, shape (K, 4)
        Outgoing (``a``) and incoming (``b``) intermediates; ``a[-1]`` and
        ``b[0]`` are unused and equal the keys.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat
    >>> keys = axis_angle_to_quat([0, 0, 1], [0.0, 0.5, 1.0])   # constant speed
    >>> a, b = squad_intermediates([0.0, 1.0, 2.0], keys)
    >>> np.allclose(a, keys), np.allclose(b, keys)      # no bend to make: the intermediates are the keys
    (True, True)
    """
    times, q = _key_quats(times, quats, 2)
    qi = quat_inv(q)
    forward = quat_log(quat_mul(qi[:-1], q[1:]))      # L+_k, k = 0..K-2
    backward = quat_log(quat_mul(qi[1:], q[:-1]))     # L-_k, k = 1..K-1
    zero = np.zeros((1, 3))
    L_plus = np.concatenate([forward, zero])
    L_minus = np.concatenate([zero, backward])
    w = np.empty((times.size, 3))
    w[1:-1] = (L_plus[1:-1] - L_minus[1:-1]) / (times[2:] - times[:-2])[:, None]
    w[0] = L_plus[0] / (times[1] - times[0])
    w[-1] = -L_minus[-1] / (times[-1] - times[-2])
    h = np.diff(times)[:, None]
    a_log = np.concatenate([(h * w[:-1] - L_plus[:-1]) / 2.0, zero])
    b_log = np.concatenate([zero, (-h * w[1:] - L_minus[1:]) / 2.0])
    return _times_exp(q, a_log), _times_exp(q, b_log)


def _times_exp(q, v) -> np.ndarray:
    """``q ⊗ exp(0, v)``, with ``exp(0, v)`` built as the rotation by ``2|v|`` about ``v``.

    Not through ``quat_exp``: notebook 04, whose squad demos call this, seals
    ``quat_exp`` (one of its exercises) while it is graded.
    """
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    axis = np.where(length > 0, v / np.where(length > 0, length, 1.0), np.array([1.0, 0.0, 0.0]))
    return quat_mul(q, axis_angle_to_quat(axis, 2.0 * length[..., 0]))


def squad_keys(times, quats, t, segment=None) -> np.ndarray:
    """Smooth spherical spline through key orientations (Shoemake's squad).

    Segment ``k`` is :func:`squad` ``(q_k, q_{k+1}, a_k, b_{k+1}, s)`` with the
    intermediates of :func:`squad_intermediates` and the local parameter
    ``s`` of :func:`key_segments` (``t`` clamped to the key range). It passes
    through every key, and its angular velocity is continuous there.

    Parameters
    ----------
    times : array_like, shape (K,)
        Strictly increasing key times.
    quats : array_like, shape (K, 4)
        Unit key quaternions.
    t : array_like, shape (...)
        Query times.
    segment : callable, optional
        The one-segment function, called as ``segment(q0, q1, s0, s1, h)``
        with arrays of shape ``(..., 4)`` and ``(...)``; default :func:`squad`
        (a notebook passes the student's own squad here).

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat, quat_normalize
    >>> keys = quat_normalize([[1.0, 0, 0, 0], [0.9, 0.3, 0, 0], [0.8, 0.3, 0.4, 0], [0.7, 0, 0.5, 0.3]])
    >>> times = [0.0, 1.0, 2.5, 3.0]
    >>> np.allclose(squad_keys(times, keys, times), keys)   # it passes through every key
    True
    >>> line = axis_angle_to_quat([0, 0, 1], [0.0, 0.4, 0.8])
    >>> np.allclose(squad_keys([0.0, 1.0, 2.0], line, 0.5), axis_angle_to_quat([0, 0, 1], 0.2))   # one axis, even speed
    True
    """
    times, q = _key_quats(times, quats)
    t = as_float_array(t, "t", ())
    if times.size == 1:
        return np.broadcast_to(q[0], t.shape + (4,)).copy()
    a, b = squad_intermediates(times, q)
    k, s = key_segments(times, t)
    return np.asarray((squad if segment is None else segment)(q[k], q[k + 1], a[k], b[k + 1], s), dtype=float)


def angular_velocity(times, quats) -> tuple[np.ndarray, np.ndarray]:
    """World-frame angular velocity of a sampled orientation track, by finite differences.

    .. math:: \\omega_{k+1/2} = \\frac{2 \\log(q_{k+1} q_k^{-1})}{t_{k+1} - t_k}

    (short way: the relative rotation is taken with a non-negative scalar part).

    Parameters
    ----------
    times : array_like, shape (N,)
        Strictly increasing sample times.
    quats : array_like, shape (N, 4)
        Unit quaternions sampled at ``times``.

    Returns
    -------
    t_mid : ndarray, shape (N - 1,)
        Midpoints of the sample intervals.
    omega : ndarray, shape (N - 1, 3)
        Angular velocity (radians per unit time) on each interval.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import axis_angle_to_quat
    >>> t = np.linspace(0.0, 1.0, 5)
    >>> t_mid, omega = angular_velocity(t, axis_angle_to_quat([0, 1, 0], 2.0 * t))
    >>> t_mid
    array([0.125, 0.375, 0.625, 0.875])
    >>> np.allclose(omega, [0.0, 2.0, 0.0])              # 2 rad per unit time about y
    True
    """
    times = _key_times(times, 2)
    q = _key_values(quats, times.size, "quats", (4,))
    q = as_unit_quat(q, "quats")
    rel = quat_mul(q[1:], quat_inv(q[:-1]))
    rel = np.where(rel[:, :1] < 0, -rel, rel)
    omega = 2.0 * quat_log(rel) / np.diff(times)[:, None]
    return 0.5 * (times[1:] + times[:-1]), omega
