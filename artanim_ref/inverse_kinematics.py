"""Inverse kinematics of planar chains, closed loops, and the slides' wheel.

Forward kinematics maps joint angles to positions (:func:`~artanim_ref.planar_fk`);
inverse kinematics (IK) goes back: *which angles put the tip on the target?*

* :func:`two_link_ik` answers it in closed form for two links (law of cosines,
  two elbow solutions, none outside the reachable annulus);
* :func:`planar_jacobian`, :func:`ccd_ik` and :func:`dls_ik` answer it
  iteratively for any number of links;
* :func:`closure_error` and :func:`close_chain` keep a loop closed (a hand kept
  on the hip): the last two links are re-solved every frame;
* :func:`wheel_pin` and :func:`arm_angle_on_wheel` are the slides' "hard
  example", an arm that follows a pin on a turning wheel.

Planar chains follow :func:`~artanim_ref.planar_fk`: the base at the origin,
``angles[..., i]`` relative to link ``i - 1``, link ``i`` pointing at the
cumulative angle :math:`\\Theta_i = \\theta_0 + \\dots + \\theta_i` (radians,
counter-clockwise positive). Points are ``(..., 2)``.
"""

from __future__ import annotations

import numpy as np

from artanim_ref._validate import as_float_array
from artanim_ref.skeletons import planar_fk

__all__ = [
    "arm_angle_on_wheel",
    "ccd_ik",
    "close_chain",
    "closure_error",
    "dls_ik",
    "is_reachable",
    "planar_jacobian",
    "reach_annulus",
    "two_link_ik",
    "wheel_pin",
]

ELBOWS = ("up", "down")
"""``two_link_ik``'s two solutions: elbow to the left (``"up"``) or right (``"down"``) of base→target."""


def _lengths(lengths, name: str = "lengths") -> np.ndarray:
    lengths = as_float_array(lengths, name, ())
    if lengths.ndim != 1 or lengths.size == 0:
        raise ValueError(f"{name} must be a 1-D list of at least one link length, got shape {lengths.shape}")
    if np.any(lengths <= 0):
        raise ValueError(f"{name} must be positive (a link has a length > 0), got {lengths.tolist()}")
    return lengths


def _length(x, name: str) -> np.ndarray:
    x = as_float_array(x, name, ())
    if np.any(x <= 0):
        raise ValueError(f"{name} must be a positive length, got {x.tolist()}")
    return x


def _chain_angles(lengths: np.ndarray, angles) -> np.ndarray:
    return as_float_array(angles, "angles", (lengths.size,))


def _point(p, name: str) -> np.ndarray:
    return as_float_array(p, name, (2,))


def _perp(v: np.ndarray) -> np.ndarray:
    """``v`` turned by +90°: :math:`\\hat{z} \\times v = (-v_y, v_x)`."""
    return np.stack([-v[..., 1], v[..., 0]], axis=-1)


def _wrap(a: np.ndarray) -> np.ndarray:
    """Angles wrapped to :math:`(-\\pi, \\pi]`."""
    return np.pi - np.mod(np.pi - a, 2 * np.pi)


# --------------------------------------------------------------------------- reach


def reach_annulus(lengths) -> tuple[float, float]:
    """Inner and outer radius of the region a planar chain's tip can reach.

    .. math::

        r_{\\max} = \\sum_i l_i, \\qquad r_{\\min} = \\max\\bigl(0,\\; 2 \\max_i l_i - \\textstyle\\sum_i l_i\\bigr)

    (the longest link folded back against all the others). For two links,
    :math:`r_{\\min} = |l_1 - l_2|`.

    Parameters
    ----------
    lengths : array_like, shape (n,)

    Returns
    -------
    (float, float)

    Examples
    --------
    >>> reach_annulus([1.0, 0.5]), reach_annulus([1.0, 3.0])   # (|l1 - l2|, l1 + l2) for two links
    ((0.5, 1.5), (2.0, 4.0))
    """
    lengths = _lengths(lengths)
    total = float(lengths.sum())
    return max(0.0, 2.0 * float(lengths.max()) - total), total


def is_reachable(lengths, target, tol: float = 1e-12) -> np.ndarray:
    """Whether the tip can reach ``target``: :math:`r_{\\min} \\le |\\mathbf{t}| \\le r_{\\max}`.

    Parameters
    ----------
    lengths : array_like, shape (n,)
    target : array_like, shape (..., 2)
        Relative to the base.
    tol : float
        Slack on both radii (rounding).

    Returns
    -------
    ndarray of bool, shape (...)

    Examples
    --------
    >>> import numpy as np
    >>> is_reachable([1.0, 0.5], [[1.0, 0.0], [0.2, 0.0], [0.0, 1.5], [2.0, 0.0]])
    array([ True, False,  True, False])
    """
    r_min, r_max = reach_annulus(lengths)
    d = np.linalg.norm(_point(target, "target"), axis=-1)
    return (d >= r_min - tol) & (d <= r_max + tol)


# --------------------------------------------------------------------------- analytic two-link IK


def two_link_ik(l1, l2, target, elbow: str = "up") -> np.ndarray:
    """Angles ``(θ1, θ2)`` that put a two-link arm's tip on ``target``.

    With :math:`d = |\\mathbf{t}|`, the law of cosines in the triangle
    base–elbow–tip gives the elbow angle, and the shoulder angle is the
    direction of the target minus the angle the bent arm makes with it:

    .. math::

        \\cos\\theta_2 = \\frac{d^2 - l_1^2 - l_2^2}{2 l_1 l_2}, \\qquad
        \\theta_1 = \\operatorname{atan2}(t_y, t_x)
                  - \\operatorname{atan2}(l_2 \\sin\\theta_2,\\; l_1 + l_2 \\cos\\theta_2).

    ``elbow="up"`` takes :math:`\\theta_2 \\le 0` (elbow to the left of the
    line from the base to the target, above it when the target is to the
    right), ``"down"`` takes :math:`\\theta_2 \\ge 0`.

    Unreachable targets (outside :func:`reach_annulus`) have no solution:
    :math:`\\cos\\theta_2` is clipped to :math:`[-1, 1]`, so the arm points at
    the target, fully stretched (too far) or folded (too close); check with
    :func:`is_reachable`. A target at the base points the first link along +x,
    folded (:math:`\\theta_2 = \\pm\\pi`).

    Parameters
    ----------
    l1, l2 : float or array_like, shape (...)
        Link lengths, positive.
    target : array_like, shape (..., 2)
        Relative to the base.
    elbow : {"up", "down"}

    Returns
    -------
    ndarray, shape (..., 2)
        ``(θ1, θ2)`` in radians, :math:`\\theta_1 \\in (-\\pi, \\pi]`.

    Examples
    --------
    >>> import numpy as np
    >>> np.round(np.degrees(two_link_ik(1.0, 1.0, [1.0, 1.0], "down")), 6)
    array([ 0., 90.])
    """
    l1, l2 = _length(l1, "l1"), _length(l2, "l2")
    t = _point(target, "target")
    if elbow not in ELBOWS:
        raise ValueError(f"elbow must be 'up' or 'down', got {elbow!r}")
    d2 = np.einsum("...i,...i->...", t, t)
    c2 = np.clip((d2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2), -1.0, 1.0)
    theta2 = np.arccos(c2) * (1.0 if elbow == "down" else -1.0)
    sy, sx = l2 * np.sin(theta2), l1 + l2 * np.cos(theta2)   # the bent arm's tip in link 1's frame
    bend = np.where(np.hypot(sx, sy) <= 1e-12 * (l1 + l2), 0.0, np.arctan2(sy, sx))   # tip on the base: 0
    theta1 = np.arctan2(t[..., 1], t[..., 0]) - bend
    theta1, theta2 = np.broadcast_arrays(_wrap(theta1), theta2)
    return np.stack([theta1, theta2], axis=-1)


# --------------------------------------------------------------------------- Jacobian and iterative IK


def planar_jacobian(lengths, angles) -> np.ndarray:
    """Jacobian of a planar chain's tip position with respect to its joint angles.

    Turning joint :math:`i` swings everything beyond it about :math:`\\mathbf{p}_i`,
    so column :math:`i` is the tip's velocity for a unit rate of :math:`\\theta_i`:

    .. math::

        J_{:, i} = \\frac{\\partial \\mathbf{p}_{\\mathrm{tip}}}{\\partial \\theta_i}
                 = \\hat{z} \\times (\\mathbf{p}_{\\mathrm{tip}} - \\mathbf{p}_i)
                 = \\sum_{k \\ge i} l_k \\begin{pmatrix} -\\sin\\Theta_k \\\\ \\cos\\Theta_k \\end{pmatrix}.

    Parameters
    ----------
    lengths : array_like, shape (n,)
    angles : array_like, shape (..., n)

    Returns
    -------
    ndarray, shape (..., 2, n)
        Column ``i`` belongs to joint ``i`` (base first).

    Examples
    --------
    >>> import numpy as np
    >>> J = planar_jacobian([1.0, 1.0], [0.0, np.pi / 2])    # arm along x, forearm along y
    >>> np.round(J, 12) + 0.0                                # column i: z × (tip - joint i)
    array([[-1., -1.],
           [ 1.,  0.]])
    """
    lengths = _lengths(lengths)
    angles = _chain_angles(lengths, angles)
    P = planar_fk(lengths, angles)                       # (..., n + 1, 2)
    arms = P[..., -1:, :] - P[..., :-1, :]               # tip - p_i, (..., n, 2)
    return np.swapaxes(_perp(arms), -1, -2)


def _iterative_inputs(lengths, angles, target, iterations, tol):
    lengths = _lengths(lengths)
    angles = _chain_angles(lengths, angles)
    target = _point(target, "target")
    if isinstance(iterations, bool) or not isinstance(iterations, (int, np.integer)) or iterations < 0:
        raise ValueError(f"iterations must be a whole number >= 0, got {iterations!r}")
    tol = float(as_float_array(tol, "tol", ()))
    if tol < 0:
        raise ValueError(f"tol must be >= 0, got {tol}")
    shape = np.broadcast_shapes(angles.shape[:-1], target.shape[:-1])
    angles = np.broadcast_to(angles, shape + (lengths.size,)).copy()
    target = np.broadcast_to(target, shape + (2,))
    return lengths, angles, target, int(iterations), tol


def _tip_error(lengths, angles, target) -> np.ndarray:
    return target - planar_fk(lengths, angles)[..., -1, :]


def ccd_ik(lengths, angles, target, iterations: int = 100, tol: float = 1e-6) -> np.ndarray:
    """Cyclic coordinate descent: turn one joint at a time to aim the tip at the target.

    One iteration is a sweep from the last joint to the first. Joint :math:`i`
    turns by the signed angle from :math:`\\mathbf{a} = \\mathbf{p}_{\\mathrm{tip}} - \\mathbf{p}_i`
    to :math:`\\mathbf{b} = \\mathbf{t} - \\mathbf{p}_i`, after which the tip lies on
    the ray from :math:`\\mathbf{p}_i` through the target:

    .. math::

        \\Delta\\theta_i = \\operatorname{atan2}(\\mathbf{a} \\times \\mathbf{b},\\; \\mathbf{a} \\cdot \\mathbf{b}),
        \\qquad \\mathbf{a} \\times \\mathbf{b} = a_x b_y - a_y b_x .

    Joint positions are recomputed after every turn. The sweeps stop once
    :math:`|\\mathbf{t} - \\mathbf{p}_{\\mathrm{tip}}| \\le` ``tol`` (for every
    pose of a batch) or after ``iterations`` sweeps. An unreachable target
    ends with the arm stretched towards it (or folded, if too close).

    Parameters
    ----------
    lengths : array_like, shape (n,)
    angles : array_like, shape (..., n)
        Initial pose, radians.
    target : array_like, shape (..., 2)
    iterations : int
        Largest number of sweeps.
    tol : float
        Distance at which the tip counts as arrived.

    Returns
    -------
    ndarray, shape (..., n)
        Final angles, each wrapped to :math:`(-\\pi, \\pi]`.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.skeletons import planar_fk
    >>> lengths, target = [1.0, 1.0, 0.5], np.array([1.2, 0.8])
    >>> angles = ccd_ik(lengths, [0.1, 0.1, 0.1], target, iterations=500, tol=1e-9)
    >>> bool(np.linalg.norm(planar_fk(lengths, angles)[-1] - target) < 1e-6)   # the tip reaches the target
    True
    """
    lengths, angles, target, iterations, tol = _iterative_inputs(lengths, angles, target, iterations, tol)
    n = lengths.size
    for _ in range(iterations):
        if np.all(np.linalg.norm(_tip_error(lengths, angles, target), axis=-1) <= tol):
            break
        for i in range(n - 1, -1, -1):
            P = planar_fk(lengths, angles)
            a = P[..., -1, :] - P[..., i, :]
            b = target - P[..., i, :]
            cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
            angles[..., i] = _wrap(angles[..., i] + np.arctan2(cross, np.einsum("...i,...i->...", a, b)))
    return angles


MAX_STEP = 0.2
"""``dls_ik`` aims each step at most this fraction of the chain's length away (the error is clamped)."""


def dls_ik(lengths, angles, target, damping: float = 0.05, iterations: int = 100,
           tol: float = 1e-6, *, settle: bool = True) -> np.ndarray:
    """Damped least squares (Levenberg–Marquardt) steps towards the target.

    With the tip error :math:`\\mathbf{e} = \\mathbf{t} - \\mathbf{p}_{\\mathrm{tip}}(\\boldsymbol\\theta)`
    and :math:`J` = :func:`planar_jacobian`, each iteration takes

    .. math::

        \\Delta\\boldsymbol\\theta = J^\\top \\left(J J^\\top + \\mu I\\right)^{-1} \\mathbf{e},
        \\qquad \\mu = \\lambda^2 + \\tfrac12 |\\mathbf{e}| \\textstyle\\sum_i l_i ,

    the step minimising
    :math:`|J \\Delta\\boldsymbol\\theta - \\mathbf{e}|^2 + \\mu |\\Delta\\boldsymbol\\theta|^2`.
    With :math:`\\mu = 0` this is the pseudo-inverse step, which blows up
    near a singular pose (a straight or folded arm, where :math:`J J^\\top`
    has rank 1); the damping keeps steps bounded there, at the cost of
    slower convergence. Far from the target the linearisation is poor, so
    :math:`\\mathbf{e}` is first shortened to at most :data:`MAX_STEP` times
    the chain's length.

    The term :math:`\\tfrac12|\\mathbf{e}|\\sum_i l_i` is damping that grows with
    the error, the form :math:`\\mu_k \\propto |F(x_k)|` of Levenberg–Marquardt
    for which Fan & Yuan (2005) prove local quadratic convergence on
    zero-residual problems (here: a reachable target); near such a target
    :math:`|\\mathbf{e}| \\to 0` and the step becomes the textbook one. Where the
    error cannot vanish their theorem says nothing; what the term does there
    is what notebook 07 shows by computation. Near a straight arm a bend
    :math:`\\delta` pulls the tip in by at most :math:`\\tfrac12 \\delta^2 \\sum_i l_i`,
    a curvature the linearisation leaves out; with the textbook step
    (``settle=False``, :math:`\\mu = \\lambda^2`) an unreachable target then makes
    the arm bend and unbend by up to :math:`|\\mathbf{e}|/(2\\lambda)` radians per
    iteration for ever. With the term, in the notebook's runs and in
    ``tests/test_inverse_kinematics.py``, no bend overshoots and the arm
    settles stretched towards the target.

    Parameters
    ----------
    lengths : array_like, shape (n,)
    angles : array_like, shape (..., n)
        Initial pose, radians.
    target : array_like, shape (..., 2)
    damping : float
        :math:`\\lambda \\ge 0`, in units of length.
    iterations : int
    tol : float
        Stop once every tip is within ``tol`` of its target.
    settle : bool
        Add :math:`\\tfrac12|\\mathbf{e}|\\sum_i l_i` to :math:`\\lambda^2` (default);
        ``False`` takes the textbook step, :math:`\\mu = \\lambda^2`.

    Returns
    -------
    ndarray, shape (..., n)
        Final angles, each wrapped to :math:`(-\\pi, \\pi]`.

    Raises
    ------
    ValueError
        With ``damping=0`` and ``settle=False`` at a pose where :math:`J J^\\top`
        is singular.

    References
    ----------
    S. R. Buss, "Introduction to inverse kinematics with Jacobian transpose,
    pseudoinverse and damped least squares methods", 2004.
    J. Fan and Y. Yuan, "On the quadratic convergence of the Levenberg-Marquardt
    method without nonsingularity assumption", Computing 74, 2005.

    Examples
    --------
    >>> import numpy as np
    >>> L = [0.5, 0.4, 0.3]
    >>> a = dls_ik(L, [0.1, 0.2, 0.3], [0.6, 0.5], tol=1e-9)
    >>> bool(np.linalg.norm(planar_fk(L, a)[-1] - [0.6, 0.5]) < 1e-9)
    True
    >>> far = dls_ik(L, [0.1, 0.2, 0.3], [3.0, 4.0], iterations=300)   # out of reach: stretched towards it
    >>> np.round(np.degrees(np.cumsum(far)), 6)
    array([53.130102, 53.130102, 53.130102])
    """
    lengths, angles, target, iterations, tol = _iterative_inputs(lengths, angles, target, iterations, tol)
    lam = float(as_float_array(damping, "damping", ()))
    if lam < 0:
        raise ValueError(f"damping must be >= 0, got {lam}")
    reach = float(lengths.sum())
    max_step = MAX_STEP * reach
    for _ in range(iterations):
        e = _tip_error(lengths, angles, target)
        norm = np.linalg.norm(e, axis=-1, keepdims=True)
        if np.all(norm <= tol):
            break
        scale = np.minimum(1.0, max_step / np.maximum(norm, 1e-300))
        e, norm = e * scale, norm * scale
        mu = lam * lam + (0.5 * reach * norm[..., None] if settle else 0.0)          # (..., 1, 1)
        J = planar_jacobian(lengths, angles)
        A = J @ np.swapaxes(J, -1, -2) + mu * np.eye(2)
        try:
            y = np.linalg.solve(A, e[..., None])
        except np.linalg.LinAlgError:
            raise ValueError("J J^T is singular (a straight or folded arm): use damping > 0") from None
        angles = _wrap(angles + (np.swapaxes(J, -1, -2) @ y)[..., 0])
    return angles


# --------------------------------------------------------------------------- closed chains


def closure_error(lengths, angles, anchor) -> np.ndarray:
    """How far a chain's tip is from the point it must stay on: :math:`\\mathbf{a} - \\mathbf{p}_{\\mathrm{tip}}`.

    A closed chain (a hand kept on the hip) is a tree plus one extra
    constraint, :math:`\\mathbf{p}_{\\mathrm{tip}}(\\boldsymbol\\theta) = \\mathbf{a}`;
    forward kinematics alone does not keep it, this vector measures by how much.

    Parameters
    ----------
    lengths : array_like, shape (n,)
    angles : array_like, shape (..., n)
    anchor : array_like, shape (..., 2)

    Returns
    -------
    ndarray, shape (..., 2)

    Examples
    --------
    >>> import numpy as np
    >>> np.round(closure_error([1.0, 1.0], [0.0, 0.0], [2.0, 0.5]), 12) + 0.0   # the tip is at (2, 0)
    array([0. , 0.5])
    """
    lengths = _lengths(lengths)
    return _tip_error(lengths, _chain_angles(lengths, angles), _point(anchor, "anchor"))


def close_chain(lengths, angles, anchor, elbow: str = "up") -> np.ndarray:
    """Re-solve a chain's last two joints so that its tip is on ``anchor`` (closes the loop).

    The first :math:`n - 2` angles stay as given (they are the "other joints"
    that move); joint :math:`n - 2` sits at :math:`\\mathbf{p}_{n-2}` with frame
    angle :math:`\\Theta_{n-3}`, and :func:`two_link_ik` solves the last two
    links for the anchor seen in that frame,
    :math:`R(-\\Theta_{n-3})(\\mathbf{a} - \\mathbf{p}_{n-2})`.

    Parameters
    ----------
    lengths : array_like, shape (n,), n >= 2
    angles : array_like, shape (..., n)
    anchor : array_like, shape (..., 2)
    elbow : {"up", "down"}

    Returns
    -------
    ndarray, shape (..., n)
        The angles with the last two replaced (stretched towards the anchor if
        it is out of the two links' reach).

    Examples
    --------
    >>> import numpy as np
    >>> lengths, anchor = [1.0, 1.0, 1.0], [1.5, 1.0]
    >>> angles = close_chain(lengths, [0.3, 0.0, 0.0], anchor)
    >>> float(angles[0])                                    # the first joint is kept
    0.3
    >>> np.allclose(closure_error(lengths, angles, anchor), 0.0)
    True
    """
    lengths = _lengths(lengths)
    if lengths.size < 2:
        raise ValueError("close_chain needs at least two links (the last two are solved)")
    angles = _chain_angles(lengths, angles)
    anchor = _point(anchor, "anchor")
    n = lengths.size
    P = planar_fk(lengths, angles)
    base = P[..., n - 2, :]
    frame = angles[..., : n - 2].sum(axis=-1)
    d = anchor - base
    c, s = np.cos(frame), np.sin(frame)
    local = np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)
    last = two_link_ik(lengths[n - 2], lengths[n - 1], local, elbow)
    shape = np.broadcast_shapes(angles.shape[:-1], last.shape[:-1])
    out = np.broadcast_to(angles, shape + (n,)).copy()
    out[..., n - 2 :] = last
    return out


# --------------------------------------------------------------------------- the slides' hard example


def wheel_pin(center, radius, phase) -> np.ndarray:
    """Position of a pin on the rim of a wheel turned by ``phase``.

    .. math::

        \\mathbf{w}(\\varphi) = \\mathbf{c} + r \\begin{pmatrix} \\cos\\varphi \\\\ \\sin\\varphi \\end{pmatrix}

    Parameters
    ----------
    center : array_like, shape (..., 2)
    radius : float or array_like, shape (...)
        Positive.
    phase : float or array_like, shape (...)
        :math:`\\varphi`, radians, counter-clockwise from +x.

    Returns
    -------
    ndarray, shape (..., 2)

    Examples
    --------
    >>> import numpy as np
    >>> np.round(wheel_pin([1.0, 2.0], 0.5, np.pi / 2), 12)   # a quarter turn: straight above the centre
    array([1. , 2.5])
    """
    center = _point(center, "center")
    radius = _length(radius, "radius")
    phase = as_float_array(phase, "phase", ())
    return center + radius[..., None] * np.stack([np.cos(phase), np.sin(phase)], axis=-1)


def arm_angle_on_wheel(pivot, center, radius, phase) -> np.ndarray:
    """The angle of an arm pivoted at ``pivot`` whose tip (a slot) follows the wheel's pin.

    The arm must point from its pivot at the pin :math:`\\mathbf{w}(\\varphi)`
    (:func:`wheel_pin`), so

    .. math::

        \\alpha(\\varphi) = \\operatorname{atan2}\\bigl(w_y - p_y,\\; w_x - p_x\\bigr)
        = \\operatorname{atan2}\\bigl(c_y + r\\sin\\varphi - p_y,\\; c_x + r\\cos\\varphi - p_x\\bigr).

    ``atan2`` keeps the quadrant (``atan`` of the ratio is off by π whenever
    the pin is to the left of the pivot). The distance :math:`|\\mathbf{w} - \\mathbf{p}|`
    changes as the wheel turns, so a rigid bar needs a slot, and a two-link
    arm needs :func:`two_link_ik` for the pin.

    Parameters
    ----------
    pivot, center : array_like, shape (..., 2)
    radius : float or array_like, shape (...)
    phase : float or array_like, shape (...)

    Returns
    -------
    ndarray, shape (...)
        Radians in :math:`(-\\pi, \\pi]`.

    Raises
    ------
    ValueError
        If the pin passes through the pivot (the direction is undefined).

    Examples
    --------
    >>> import numpy as np
    >>> pivot, center = [-2.0, 0.0], [0.0, 0.0]
    >>> np.round(np.degrees(arm_angle_on_wheel(pivot, center, 1.0, [0.0, np.pi])), 9)   # pin at (1, 0), then (-1, 0)
    array([0., 0.])
    >>> np.round(np.degrees(arm_angle_on_wheel(pivot, center, 2.0, np.pi / 2)), 9)       # pin at (0, 2): 45°
    np.float64(45.0)
    """
    pivot = _point(pivot, "pivot")
    v = wheel_pin(center, radius, phase) - pivot
    if np.any(np.linalg.norm(v, axis=-1) < 1e-12):
        raise ValueError("the pin is on the pivot: the arm's direction is undefined there")
    return np.arctan2(v[..., 1], v[..., 0])
