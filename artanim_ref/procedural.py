"""Procedural animation: transformation parameters as functions of other variables.

Two models from the slides, each driven by a single parameter.

**The clock.** Every hand follows from one number, the time ``s`` in seconds
since 12:00:00. With :math:`m = s/60` minutes and :math:`h = m/60` hours (both
fractional, so no hand jumps), the hands turn by

.. math::

    \\theta_s = -\\frac{2\\pi s}{60}, \\qquad
    \\theta_m = -\\frac{2\\pi m}{60}, \\qquad
    \\theta_h = -\\frac{2\\pi h}{12}

about :math:`z` (the axis pointing out of the face, towards the viewer), each
measured from 12 o'clock (:math:`+y`). The minus sign makes the hands turn
clockwise: in a right-handed frame a positive angle about :math:`z` is
counterclockwise. The slide's formulas have the right magnitudes but no sign
and no reference direction.

**The walking bug** (slide "Models as Code: draw-a-bug"). Six planar legs,
each the slide's ``draw_bug_leg``: a two-segment chain that turns about
:math:`z` by :math:`\\theta_1`, runs :math:`L_1` along its :math:`x`, turns by
:math:`\\theta_2` and runs :math:`L_2`. One walk-phase angle :math:`\\phi`
drives all six through a tripod gait. The body frame has :math:`x` forward,
:math:`y` to the left and :math:`z` up, so the figures are a top view.

Legs are numbered ``0, 1, 2`` = left front, middle, rear and ``3, 4, 5`` =
right front, middle, rear. The tripods are ``(0, 4, 2)`` (left front, right
middle, left rear) and ``(3, 1, 5)``; the second runs half a cycle behind the
first, so three legs are always on the ground.
"""

from __future__ import annotations

import numpy as np

from artanim_ref._validate import as_float_array, as_vec3
from artanim_ref.rotations import rot_z
from artanim_ref.skeleton import MatrixStack
from artanim_ref.transforms import make_transform, transform_points, translation

__all__ = [
    "BUG_HIPS",
    "BUG_KNEE_SIGN",
    "BUG_LEG_LENGTHS",
    "BUG_LEG_NAMES",
    "BUG_REST_YAW",
    "BUG_SIDE",
    "BUG_TRIPODS",
    "CLOCK_HAND_LENGTHS",
    "bug_leg_angles",
    "bug_leg_phase",
    "bug_leg_points",
    "bug_pose",
    "bug_stance",
    "clock_angles",
    "clock_hand_tips",
    "clock_seconds",
    "draw_bug",
]

TAU = 2.0 * np.pi

CLOCK_HAND_LENGTHS = np.array([0.9, 0.75, 0.5])
"""Lengths of the second, minute and hour hands (the dial has radius 1)."""

BUG_LEG_NAMES = ("left front", "left middle", "left rear", "right front", "right middle", "right rear")
"""Names of the six legs, in leg order."""

BUG_SIDE = np.array([1.0, 1.0, 1.0, -1.0, -1.0, -1.0])
"""+1 for a left leg (+y side), -1 for a right leg."""

BUG_HIPS = np.array([[0.45, 0.15, 0.0], [0.0, 0.2, 0.0], [-0.45, 0.15, 0.0],
                     [0.45, -0.15, 0.0], [0.0, -0.2, 0.0], [-0.45, -0.15, 0.0]])
"""Where each leg attaches, in the body frame (x forward, y left, z up), shape (6, 3)."""

BUG_REST_YAW = np.radians([60.0, 90.0, 120.0, -60.0, -90.0, -120.0])
"""Direction of each leg's first segment at mid-stride, radians about z from the body's +x."""

BUG_KNEE_SIGN = np.array([-1.0, 1.0, 1.0, 1.0, -1.0, -1.0])
"""Which way each knee bends about +z: the front feet point forwards, the others backwards."""

BUG_LEG_LENGTHS = np.array([0.4, 0.45])
"""Lengths ``(L1, L2)`` of the two leg segments."""

BUG_TRIPODS = ((0, 4, 2), (3, 1, 5))
"""The two tripods: legs on the ground together."""

_TRIPOD_OFFSET = np.array([0.0, np.pi, 0.0, np.pi, 0.0, np.pi])  # leg i's phase lag


# --------------------------------------------------------------------------- the clock


def clock_seconds(hours=0.0, minutes=0.0, seconds=0.0) -> np.ndarray:
    """The clock's one parameter from a time of day: :math:`s = 3600\\,h + 60\\,m + s`.

    Parameters
    ----------
    hours, minutes, seconds : array_like, shape (...)
        Broadcast together; any real values (``minutes=90`` is 1:30).

    Returns
    -------
    ndarray, shape (...)
        Seconds since 12:00:00.

    Examples
    --------
    >>> clock_seconds(hours=1, minutes=30, seconds=15)   # 3600 + 1800 + 15
    np.float64(5415.0)
    """
    h = as_float_array(hours, "hours", ())
    m = as_float_array(minutes, "minutes", ())
    s = as_float_array(seconds, "seconds", ())
    return 3600.0 * h + 60.0 * m + s


def clock_angles(seconds) -> np.ndarray:
    """Angles of the second, minute and hour hands at time ``seconds``.

    .. math::

        m = \\frac{s}{60},\\quad h = \\frac{m}{60},\\qquad
        (\\theta_s, \\theta_m, \\theta_h) = -2\\pi\\left(\\frac{s}{60}, \\frac{m}{60}, \\frac{h}{12}\\right)

    Each angle turns its hand about :math:`z` from 12 o'clock (:math:`+y`); the
    angles are negative because the hands go clockwise. They are not wrapped to
    :math:`[0, 2\\pi)`: they grow steadily with time, which keeps them smooth.

    Parameters
    ----------
    seconds : array_like, shape (...)
        Time since 12:00:00 in seconds (fractional and negative values allowed).

    Returns
    -------
    ndarray, shape (..., 3)
        ``(θ_second, θ_minute, θ_hour)`` in radians.

    Raises
    ------
    ValueError
        If ``seconds`` is not numeric or contains NaN or inf.

    Examples
    --------
    >>> import numpy as np
    >>> theta = clock_angles(3 * 3600)            # 3:00:00
    >>> np.round(np.degrees(theta), 9).tolist()   # three full turns of the minute hand
    [-64800.0, -1080.0, -90.0]
    """
    s = as_float_array(seconds, "seconds", ())
    m = s / 60.0
    h = m / 60.0
    return -TAU * np.stack([s / 60.0, m / 60.0, h / 12.0], axis=-1)


def clock_hand_tips(seconds, lengths=CLOCK_HAND_LENGTHS) -> np.ndarray:
    """Tips of the three hands in the plane of the dial (centre at the origin).

    .. math:: \\mathbf{p}_k = \\big(R_z(\\theta_k)\\,(0, \\ell_k, 0)^T\\big)_{x,y}
              = \\ell_k\\,(-\\sin\\theta_k,\\ \\cos\\theta_k)

    with :math:`\\theta_k` from :func:`clock_angles`: each hand points along
    :math:`+y` (12 o'clock) at rest and is turned about :math:`z`.

    Parameters
    ----------
    seconds : array_like, shape (...)
        Time since 12:00:00 in seconds.
    lengths : array_like, shape (..., 3), optional
        Lengths of the second, minute and hour hands; broadcast with ``seconds``.

    Returns
    -------
    ndarray, shape (..., 3, 2)
        ``[..., k, :]`` is the ``(x, y)`` tip of hand ``k`` (second, minute, hour).

    Examples
    --------
    >>> import numpy as np
    >>> np.round(clock_hand_tips(3 * 3600, [1.0, 1.0, 1.0]), 12) + 0.0   # 3:00
    array([[0., 1.],
           [0., 1.],
           [1., 0.]])
    """
    theta = clock_angles(seconds)
    lengths = as_float_array(lengths, "lengths", (3,))
    up = np.zeros(np.broadcast_shapes(theta.shape, lengths.shape) + (3,))
    up[..., 1] = lengths
    return (rot_z(theta) @ up[..., None])[..., :2, 0]


# --------------------------------------------------------------------------- the bug's gait


def bug_leg_phase(phase) -> np.ndarray:
    """Where each leg is in its own step cycle, as a fraction :math:`u \\in [0, 1)`.

    .. math:: u_i = \\frac{(\\phi + \\delta_i) \\bmod 2\\pi}{2\\pi}, \\qquad
              \\delta_i = 0 \\text{ for the tripod } (0, 4, 2),\\ \\pi \\text{ for } (3, 1, 5)

    :math:`u < 1/2` is stance (foot on the ground), :math:`u \\ge 1/2` swing.

    Parameters
    ----------
    phase : array_like, shape (...)
        Walk-phase angle :math:`\\phi` in radians; one cycle is :math:`2\\pi`.

    Returns
    -------
    ndarray, shape (..., 6)

    Examples
    --------
    >>> import numpy as np
    >>> bug_leg_phase(0.0)                               # tripod (0, 4, 2) starts its stance, (3, 1, 5) its swing
    array([0. , 0.5, 0. , 0.5, 0. , 0.5])
    """
    phi = as_float_array(phase, "phase", ())
    return np.mod(phi[..., None] + _TRIPOD_OFFSET, TAU) / TAU


def bug_stance(phase) -> np.ndarray:
    """Which legs are on the ground at walk phase ``phase``.

    Parameters
    ----------
    phase : array_like, shape (...)
        Walk-phase angle in radians.

    Returns
    -------
    ndarray of bool, shape (..., 6)
        True for the legs in stance: one whole tripod at every phase.

    Examples
    --------
    >>> import numpy as np
    >>> bug_stance(0.0)
    array([ True, False,  True, False,  True, False])
    >>> bool(np.all(bug_stance(np.pi) == ~bug_stance(0.0)))   # half a cycle later the tripods swap
    True
    """
    return bug_leg_phase(phase) < 0.5


def bug_leg_angles(phase, amplitude: float = 0.35, knee: float = 0.6, lift: float = 0.5) -> np.ndarray:
    """The six legs' ``(θ1, θ2)`` for ``draw_bug_leg`` at walk phase ``phase``: a tripod gait.

    Each leg swings its first segment forward and back by :math:`\\psi_i`
    (positive = foot forward) around its rest direction :math:`\\gamma_i`
    (:data:`BUG_REST_YAW`), and bends its knee by :math:`\\kappa` plus a fold
    :math:`f_i` that lifts the foot towards the body while it is in the air.
    With :math:`u_i` from :func:`bug_leg_phase`, :math:`\\sigma_i = \\pm 1`
    the side (:data:`BUG_SIDE`, +1 left) and :math:`k_i = \\pm 1` the knee's
    direction (:data:`BUG_KNEE_SIGN`):

    .. math::

        \\text{stance } (u < \\tfrac12):\\ \\psi = A\\,(1 - 4u),\\ f = 0; \\qquad
        \\text{swing } (u \\ge \\tfrac12):\\ v = 2u - 1,\\ \\psi = -A\\cos(\\pi v),\\ f = F \\sin(\\pi v)

    .. math::

        \\theta_{1,i} = \\gamma_i - \\sigma_i\\,\\psi_i, \\qquad \\theta_{2,i} = k_i\\,(\\kappa + f_i)

    The sign :math:`\\sigma_i` mirrors the right legs: about :math:`+z`, a
    positive turn moves a left foot backwards but a right foot forwards.
    During stance the foot sweeps backwards at a constant rate (it pushes the
    body on); during swing it returns forwards, folded.

    Parameters
    ----------
    phase : array_like, shape (...)
        Walk-phase angle :math:`\\phi` in radians.
    amplitude : float
        :math:`A`, half the hip swing, radians.
    knee : float
        :math:`\\kappa`, the knee bend on the ground, radians.
    lift : float
        :math:`F`, the extra knee fold at mid-swing, radians.

    Returns
    -------
    ndarray, shape (..., 6, 2)
        ``[..., i, :]`` is ``(θ1, θ2)`` of leg ``i``, radians.

    Raises
    ------
    ValueError
        If ``phase`` or a parameter is not finite.

    Examples
    --------
    >>> import numpy as np
    >>> angles = bug_leg_angles(np.linspace(0, 2 * np.pi, 9))
    >>> angles.shape                                     # (θ1, θ2) of each leg
    (9, 6, 2)
    >>> np.allclose(angles[0], angles[-1])               # one cycle is 2π
    True
    """
    for name, value in (("amplitude", amplitude), ("knee", knee), ("lift", lift)):
        as_float_array(value, name, ())
        if np.ndim(value) != 0:
            raise ValueError(f"{name} must be a single number (radians), got shape {np.shape(value)}")
    u = bug_leg_phase(phase)
    stance = u < 0.5
    v = np.clip(2.0 * u - 1.0, 0.0, 1.0)
    psi = np.where(stance, amplitude * (1.0 - 4.0 * u), -amplitude * np.cos(np.pi * v))
    fold = np.where(stance, 0.0, lift * np.sin(np.pi * v))
    theta1 = BUG_REST_YAW - BUG_SIDE * psi
    theta2 = BUG_KNEE_SIGN * (knee + fold)
    return np.stack([theta1, theta2], axis=-1)


# --------------------------------------------------------------------------- the bug's geometry


def bug_leg_points(theta1, theta2, lengths=BUG_LEG_LENGTHS) -> np.ndarray:
    """The slide's ``draw_bug_leg`` as a two-segment chain: hip, knee and foot.

    ``glRotatef(θ1, 0, 0, 1)``, segment 1, ``glTranslatef(L1, 0, 0)``,
    ``glRotatef(θ2, 0, 0, 1)``, segment 2 compose to

    .. math::

        M_\\text{knee} = R_z(\\theta_1)\\,T(L_1, 0, 0), \\qquad
        \\mathbf{p}_\\text{foot} = M_\\text{knee}\\,R_z(\\theta_2)\\,(L_2, 0, 0, 1)^T,

    the same as :func:`~artanim_ref.forward_kinematics` of a skeleton with
    offsets ``(0, 0, 0), (L1, 0, 0), (L2, 0, 0)`` and DOFs ``"z", "z", ""``.
    Angles are in radians (``glRotatef`` takes degrees).

    Parameters
    ----------
    theta1, theta2 : array_like, shape (...)
        Hip and knee angles about :math:`z`, radians; broadcast together.
    lengths : array_like, shape (2,)
        ``(L1, L2)``.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Hip (the origin), knee and foot, in the leg's frame (``z = 0``).

    Examples
    --------
    >>> import numpy as np
    >>> np.round(bug_leg_points(np.pi / 2, -np.pi / 2, [1.0, 2.0]), 12) + 0.0
    array([[0., 0., 0.],
           [0., 1., 0.],
           [2., 1., 0.]])
    """
    t1 = as_float_array(theta1, "theta1", ())
    t2 = as_float_array(theta2, "theta2", ())
    lengths = as_float_array(lengths, "lengths", (2,))
    if lengths.shape != (2,):
        raise ValueError(f"lengths must be the two segment lengths (L1, L2), got shape {lengths.shape}")
    t1, t2 = np.broadcast_arrays(t1, t2)
    knee = make_transform(rot_z(t1)) @ translation([lengths[0], 0.0, 0.0])
    foot = knee @ make_transform(rot_z(t2))
    origin = np.zeros(3)
    return np.stack([np.zeros(t1.shape + (3,)),
                     transform_points(knee, origin),
                     transform_points(foot, [lengths[1], 0.0, 0.0])], axis=-2)


def _draw_bug(stack: MatrixStack, position, leg_angles, lengths) -> tuple[np.ndarray, np.ndarray]:
    """One frame of the slide's ``draw_bug`` on ``stack``; returns (body, legs (6, 3, 3))."""
    legs = np.empty((6, 3, 3))
    stack.push()
    stack.translate(position)
    body = stack.point([0.0, 0.0, 0.0])  # draw bug body
    for i, (theta1, theta2) in enumerate(leg_angles):
        stack.push()
        stack.translate(BUG_HIPS[i])  # leg position relative to the body
        # draw_bug_leg(theta1, theta2):
        stack.push()
        stack.rotate("z", theta1)
        legs[i, 0] = stack.point([0.0, 0.0, 0.0])
        stack.translate([lengths[0], 0.0, 0.0])
        legs[i, 1] = stack.point([0.0, 0.0, 0.0])
        stack.rotate("z", theta2)
        legs[i, 2] = stack.point([lengths[1], 0.0, 0.0])
        stack.pop()
        stack.pop()
    stack.pop()
    return body, legs


def draw_bug(leg_angles, position=(0.0, 0.0, 0.0), stack=None) -> tuple[np.ndarray, np.ndarray]:
    """The slides' ``draw_bug`` / ``draw_bug_leg``, line by line, on a matrix stack.

    ``push``; ``translate(position)``; the body at the origin; then for each
    leg ``i``: ``push``, ``translate(BUG_HIPS[i])``, and ``draw_bug_leg``
    (``push``, ``rotate(z, θ1)``, segment 1, ``translate(L1, 0, 0)``,
    ``rotate(z, θ2)``, segment 2, ``pop``), ``pop``; finally ``pop``.
    "Drawing" a point records where the current matrix puts it. Every push
    is popped, so the stack ends as it began. Each call multiplies on the
    right (:class:`~artanim_ref.skeleton.MatrixStack`), so the foot is at

    .. math::

        T(\\mathbf{x})\\,T(\\mathbf{h}_i)\\,R_z(\\theta_1)\\,T(L_1, 0, 0)\\,R_z(\\theta_2)\\,(L_2, 0, 0, 1)^\\top .

    Parameters
    ----------
    leg_angles : array_like, shape (6, 2)
        ``(θ1, θ2)`` of each leg, radians (e.g. :func:`bug_leg_angles`).
    position : array_like, shape (3,)
        The body's position ``(xpos, ypos, zpos)``.
    stack : MatrixStack, optional
        The stack to draw on (a new one by default); its top is the bug's parent frame.

    Returns
    -------
    body : ndarray, shape (3,)
    legs : ndarray, shape (6, 3, 3)
        ``legs[i, k]``: leg ``i``'s hip (k = 0), knee (1) and foot (2).

    Examples
    --------
    >>> import numpy as np
    >>> body, legs = draw_bug(np.zeros((6, 2)), [1.0, 0.0, 0.0])
    >>> np.round(legs[0], 6)                     # leg 0, straight along +x from its hip
    array([[1.45, 0.15, 0.  ],
           [1.85, 0.15, 0.  ],
           [2.3 , 0.15, 0.  ]])
    """
    leg_angles = as_float_array(leg_angles, "leg_angles", (6, 2))
    if leg_angles.shape != (6, 2):
        raise ValueError(f"leg_angles must be (θ1, θ2) for each of the 6 legs, shape (6, 2), got {leg_angles.shape}")
    position = as_vec3(position, "position")
    if position.shape != (3,):
        raise ValueError(f"position must be one point (3,), got shape {position.shape}")
    return _draw_bug(MatrixStack() if stack is None else stack, position, leg_angles, BUG_LEG_LENGTHS)


def bug_pose(phase, position=(0.0, 0.0, 0.0), angles=None, lengths=BUG_LEG_LENGTHS, **gait):
    """World positions of the bug's body and legs: the slide's ``draw_bug``.

    Walks a :class:`~artanim_ref.MatrixStack` exactly as the slide's code::

        push; translate(position); body
        for each leg i:
            push; translate(BUG_HIPS[i])
            push; rotate_z(θ1); hip; translate(L1, 0, 0); knee; rotate_z(θ2); foot = (L2, 0, 0); pop
            pop
        pop

    so leg :math:`i`'s foot is at
    :math:`T(\\mathbf{x})\\,T(\\mathbf{h}_i)\\,R_z(\\theta_1)\\,T(L_1)\\,R_z(\\theta_2)\\,(L_2, 0, 0)^T`.

    Parameters
    ----------
    phase : array_like, shape (...)
        Walk-phase angle, radians.
    position : array_like, shape (..., 3)
        Body position ``(xpos, ypos, zpos)``; broadcast with ``phase``.
    angles : array_like, shape (..., 6, 2), optional
        The legs' ``(θ1, θ2)``; by default :func:`bug_leg_angles` ``(phase, **gait)``.
    lengths : array_like, shape (2,)
        Segment lengths ``(L1, L2)``.
    **gait
        ``amplitude``, ``knee``, ``lift`` for :func:`bug_leg_angles`.

    Returns
    -------
    body : ndarray, shape (..., 3)
        The body's origin in the world.
    legs : ndarray, shape (..., 6, 3, 3)
        ``legs[..., i, k]`` is leg ``i``'s hip (k = 0), knee (1) and foot (2).

    Examples
    --------
    >>> import numpy as np
    >>> body, legs = bug_pose(0.0, position=[1.0, 2.0, 0.0])
    >>> body, legs.shape
    (array([1., 2., 0.]), (6, 3, 3))
    >>> np.allclose(np.linalg.norm(legs[:, 1] - legs[:, 0], axis=-1), 0.4)   # hip to knee is L1
    True
    """
    phi = as_float_array(phase, "phase", ())
    position = as_vec3(position, "position")
    lengths = as_float_array(lengths, "lengths", (2,))
    if lengths.shape != (2,):
        raise ValueError(f"lengths must be the two segment lengths (L1, L2), got shape {lengths.shape}")
    leg_angles = bug_leg_angles(phi, **gait) if angles is None else as_float_array(angles, "angles", (6, 2))
    lead = np.broadcast_shapes(phi.shape, position.shape[:-1], leg_angles.shape[:-2])
    position = np.broadcast_to(position, lead + (3,)).reshape(-1, 3)
    leg_angles = np.broadcast_to(leg_angles, lead + (6, 2)).reshape(-1, 6, 2)
    bodies = np.empty((position.shape[0], 3))
    legs = np.empty((position.shape[0], 6, 3, 3))
    stack = MatrixStack()
    for n in range(position.shape[0]):
        bodies[n], legs[n] = _draw_bug(stack, position[n], leg_angles[n], lengths)
    return bodies.reshape(lead + (3,)), legs.reshape(lead + (6, 3, 3))
