"""Inverse kinematics in 3D: the positional Jacobian, ball-joint chains under joint limits, two-bone IK, the floor.

A **ball-joint chain** has ``n`` joints, each a quaternion ``quats[i]`` (its
rotation relative to the previous joint's frame) and a bone ``bones[i]`` (the
offset of the next joint, in joint ``i``'s frame). The base sits at ``base``
with the world's orientation:

.. math::

    Q_i = q_0 \\otimes q_1 \\otimes \\cdots \\otimes q_i, \\qquad
    \\mathbf{p}_0 = \\mathbf{b}, \\qquad \\mathbf{p}_{i+1} = \\mathbf{p}_i + Q_i\\, \\mathbf{l}_i,

and the end effector is :math:`\\mathbf{p}_n`. A small turn :math:`\\delta\\boldsymbol\\omega_i`
(a rotation vector in world axes) of joint :math:`i` moves the end by
:math:`\\delta\\boldsymbol\\omega_i \\times (\\mathbf{p}_n - \\mathbf{p}_i)`, so each
rotational DOF about a world axis :math:`\\boldsymbol\\omega` at pivot :math:`\\mathbf{p}_i`
contributes the Jacobian column

.. math:: J_{:,k} = \\boldsymbol\\omega_k \\times (\\mathbf{p} - \\mathbf{p}_k)

(:func:`positional_jacobian`); a ball joint has three, about the world's x, y, z.
Because the joint's state is a quaternion and its step a rotation vector, no
combination of angles is singular at the joint itself (unlike Euler angles at
gimbal lock): the only singular poses are those of the chain (a straight arm).

Joint limits are notebook 05's: a cone of half-angle ``max_swing[i]`` about the
bone's own direction ``bones[i]`` and a twist range about it, applied with
:func:`artanim_ref.clamp_joint` after every update, inside the loop.
"""

from __future__ import annotations

import numpy as np

from artanim_ref._validate import as_float_array, as_quat
from artanim_ref.joint_limits import clamp_joint
from artanim_ref.quaternion import matrix_to_quat, quat_conj, quat_exp, quat_mul, quat_normalize, quat_to_matrix

__all__ = [
    "apply_two_bone_ik",
    "ball_chain_fk",
    "ball_chain_jacobian",
    "ccd_ik_3d",
    "dls_ik_3d",
    "dls_solve",
    "dls_step",
    "euler_dls_step",
    "euler_dof_axes",
    "fit_floor",
    "floor_constraint",
    "foot_contacts",
    "gradient_ik_3d",
    "plant_targets",
    "positional_jacobian",
    "rotation_between",
    "two_bone_ik",
]

MAX_STEP_3D = 0.2
""":func:`dls_step` aims each step at most this fraction of the chain's length away (the error is clamped)."""

HALVINGS = 12
""":func:`dls_ik_3d` halves a step that does not bring the end closer at most this many times."""

_IDENTITY = np.array([1.0, 0.0, 0.0, 0.0])


def _vec(x, name):
    return as_float_array(x, name, (3,))


def _dot(a, b):
    return np.einsum("...i,...i->...", a, b)


def _unit(v, eps=1e-300):
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.maximum(n, eps), n[..., 0]


# --------------------------------------------------------------------------- Jacobian


def positional_jacobian(axes, pivots, end) -> np.ndarray:
    """Jacobian of a point with respect to rotations about given world axes through given pivots.

    A rotation by :math:`\\delta\\theta_k` about the unit axis :math:`\\boldsymbol\\omega_k`
    through :math:`\\mathbf{p}_k` moves a point :math:`\\mathbf{p}` it carries by
    :math:`\\delta\\theta_k\\, \\boldsymbol\\omega_k \\times (\\mathbf{p} - \\mathbf{p}_k)`, so

    .. math:: J_{:,k} = \\frac{\\partial \\mathbf{p}}{\\partial \\theta_k}
              = \\boldsymbol\\omega_k \\times (\\mathbf{p} - \\mathbf{p}_k).

    In the plane (:math:`\\boldsymbol\\omega = \\hat{\\mathbf z}`) this is notebook 07's
    :func:`~artanim_ref.planar_jacobian`.

    Parameters
    ----------
    axes : array_like, shape (..., m, 3)
        World rotation axes of the ``m`` DOFs (unit vectors; not normalized here,
        so a scaled axis scales its column).
    pivots : array_like, shape (..., m, 3)
        A point on each axis (the joint's world position).
    end : array_like, shape (..., 3)
        The point whose motion is wanted (the end effector).

    Returns
    -------
    ndarray, shape (..., 3, m)
        Column ``k`` belongs to DOF ``k``.

    Examples
    --------
    >>> import numpy as np
    >>> positional_jacobian([[0, 0, 1]], [[0, 0, 0]], [1, 0, 0])   # turning about z moves +x along +y
    array([[0.],
           [1.],
           [0.]])
    """
    axes = _vec(axes, "axes")
    pivots = _vec(pivots, "pivots")
    end = _vec(end, "end")
    if axes.ndim < 2 or pivots.ndim < 2:
        raise ValueError("axes and pivots need shape (..., m, 3): one row per DOF")
    if axes.shape[-2] != pivots.shape[-2]:
        raise ValueError(f"axes has {axes.shape[-2]} DOFs but pivots has {pivots.shape[-2]}")
    cols = np.cross(axes, end[..., None, :] - pivots)
    return np.swapaxes(cols, -1, -2)


def dls_solve(J, e, damping: float) -> np.ndarray:
    """The damped least-squares step :math:`J^\\top (J J^\\top + \\lambda^2 I)^{-1} \\mathbf{e}`.

    It minimises :math:`|J\\Delta - \\mathbf e|^2 + \\lambda^2 |\\Delta|^2`.

    Parameters
    ----------
    J : array_like, shape (..., k, m)
    e : array_like, shape (..., k)
    damping : float
        :math:`\\lambda \\ge 0`.

    Returns
    -------
    ndarray, shape (..., m)

    Examples
    --------
    >>> dls_solve([[1.0, 0.0], [0.0, 0.0]], [1.0, 1.0], 0.0 + 1e-9)   # the missing direction gets nothing
    array([1., 0.])
    """
    J = np.asarray(J, dtype=float)
    e = np.asarray(e, dtype=float)
    lam = float(as_float_array(damping, "damping", ()))
    if lam < 0:
        raise ValueError(f"damping must be >= 0, got {lam}")
    A = J @ np.swapaxes(J, -1, -2) + lam * lam * np.eye(J.shape[-2])
    try:
        y = np.linalg.solve(A, e[..., None])
    except np.linalg.LinAlgError:
        raise ValueError("J J^T is singular (a straight chain or a locked joint): use damping > 0") from None
    return (np.swapaxes(J, -1, -2) @ y)[..., 0]


def euler_dof_axes(angles, seq: str) -> np.ndarray:
    """World axes of the three turns of intrinsic Euler angles, one per row, shape ``(..., 3, 3)``.

    For :math:`R = R_{a_1}(\\theta_1) R_{a_2}(\\theta_2) R_{a_3}(\\theta_3)`, changing
    :math:`\\theta_k` turns about :math:`R_{a_1}\\cdots R_{a_{k-1}}\\,\\hat{\\mathbf e}_{a_k}`
    (the axis after the earlier turns). These are the columns an Euler-angle
    joint contributes to a Jacobian (:func:`positional_jacobian`). At gimbal
    lock two of them coincide, and no change of the angles turns about the
    third direction.

    Examples
    --------
    >>> import numpy as np
    >>> A = euler_dof_axes([0.3, np.pi / 2, -0.2], "zxy")      # X = 90°: the 1st and 3rd axes coincide
    >>> bool(np.allclose(A[0], A[2]))
    True
    """
    from artanim_ref.rotations import rot_axis

    angles = as_float_array(angles, "angles", (3,))
    if not isinstance(seq, str) or len(seq) != 3 or any(c not in "xyz" for c in seq):
        raise ValueError(f"seq must be three axis letters such as 'zxy', got {seq!r}")
    R = np.broadcast_to(np.eye(3), angles.shape[:-1] + (3, 3))
    rows = []
    for k, axis in enumerate(seq):
        rows.append(R[..., :, "xyz".index(axis)])
        R = R @ rot_axis(axis, angles[..., k])
    return np.stack(rows, axis=-2)


def euler_dls_step(angles, seq: str, bone, target, damping: float = 0.1) -> np.ndarray:
    """One damped-least-squares step of a single joint driven by its three intrinsic Euler angles.

    The joint sits at the origin and carries the bone :math:`\\mathbf l`; its tip is
    :math:`\\mathbf p = R(\\boldsymbol\\theta)\\,\\mathbf l` with
    :math:`R` = :func:`artanim_ref.euler_to_matrix` ``(angles, seq)``. The Jacobian's
    columns are :math:`\\mathbf a_k \\times \\mathbf p` with the axes
    :math:`\\mathbf a_k` of :func:`euler_dof_axes`, and

    .. math:: \\Delta\\boldsymbol\\theta = J^\\top (J J^\\top + \\lambda^2 I_3)^{-1}\\,(\\mathbf t - \\mathbf p).

    The error is not shortened (unlike :func:`dls_step`): this is the plain step
    whose behaviour near gimbal lock notebook 08 compares with the quaternion
    joint's. At the lock two axes coincide, :math:`J` loses a direction, and the
    step gives that direction a weight :math:`\\sigma^2 / (\\sigma^2 + \\lambda^2) \\approx 0`.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Radians, ``angles[..., k]`` about axis ``seq[k]`` (intrinsic).
    seq : str
        Three axis letters, e.g. ``"zxy"``.
    bone : array_like, shape (3,)
        The bone in the joint's rest frame.
    target : array_like, shape (..., 3)
    damping : float
        :math:`\\lambda \\ge 0`, a length.

    Returns
    -------
    ndarray, shape (..., 3)
        The new angles :math:`\\boldsymbol\\theta + \\Delta\\boldsymbol\\theta`.

    Examples
    --------
    >>> import numpy as np
    >>> a = euler_dls_step([0.0, 0.0, 0.0], "zxy", [1.0, 0.0, 0.0], [1.0, 0.01, 0.0], damping=1e-4)
    >>> np.round(a, 6) + 0.0        # 0.01 along y on an arm of 1 along x: 0.01 rad about z
    array([0.01, 0.  , 0.  ])
    """
    from artanim_ref.euler import euler_to_matrix

    angles = as_float_array(angles, "angles", (3,))
    bone = _vec(bone, "bone")
    if bone.shape != (3,):
        raise ValueError(f"bone must be one vector of shape (3,), got {bone.shape}")
    target = _vec(target, "target")
    tip = euler_to_matrix(angles, seq) @ bone
    axes = euler_dof_axes(angles, seq)
    J = positional_jacobian(axes, np.zeros_like(axes), tip)
    return angles + dls_solve(J, target - tip, damping)


# --------------------------------------------------------------------------- ball-joint chains


def _chain(quats, bones, base):
    quats = quat_normalize(as_quat(quats, "quats"))
    bones = _vec(bones, "bones")
    if bones.ndim != 2 or bones.shape[0] == 0:
        raise ValueError(f"bones must have shape (n, 3), one bone per joint; got {bones.shape}")
    if quats.ndim < 2 or quats.shape[-2] != bones.shape[0]:
        raise ValueError(f"quats must have shape (..., {bones.shape[0]}, 4), one per bone; got {quats.shape}")
    if np.any(np.linalg.norm(bones, axis=-1) <= 0):
        raise ValueError("every bone needs a length > 0")
    base = np.zeros(3) if base is None else _vec(base, "base")
    return quats, bones, base


def ball_chain_fk(quats, bones, base=None) -> tuple[np.ndarray, np.ndarray]:
    """Joint positions and world orientations of a ball-joint chain.

    .. math:: Q_i = Q_{i-1} \\otimes q_i, \\qquad \\mathbf{p}_{i+1} = \\mathbf{p}_i + Q_i\\,\\mathbf{l}_i

    Parameters
    ----------
    quats : array_like, shape (..., n, 4)
        Local joint rotations (normalized here).
    bones : array_like, shape (n, 3)
        Bone ``i`` in joint ``i``'s frame.
    base : array_like, shape (..., 3), optional
        Position of joint 0 (the origin by default).

    Returns
    -------
    positions : ndarray, shape (..., n + 1, 3)
        Joint ``i`` at ``positions[..., i]``; the end effector last.
    world : ndarray, shape (..., n, 4)
        World orientations :math:`Q_i`.

    Examples
    --------
    >>> import numpy as np
    >>> q = [[np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)], [1, 0, 0, 0]]   # 90° about z, then nothing
    >>> P, _ = ball_chain_fk(q, [[1, 0, 0], [1, 0, 0]])
    >>> np.round(P, 12) + 0.0
    array([[0., 0., 0.],
           [0., 1., 0.],
           [0., 2., 0.]])
    """
    quats, bones, base = _chain(quats, bones, base)
    P, R = _chain_matrices(quats, bones, base)
    return P, matrix_to_quat(R)


def _chain_matrices(quats, bones, base):
    """Joint positions ``(..., n + 1, 3)`` and world rotation matrices ``(..., n, 3, 3)`` of a checked chain."""
    n = bones.shape[0]
    lead = np.broadcast_shapes(quats.shape[:-2], base.shape[:-1])
    local = np.broadcast_to(quat_to_matrix(quats), lead + (n, 3, 3))
    R = np.empty(lead + (n, 3, 3))
    P = np.empty(lead + (n + 1, 3))
    P[..., 0, :] = base
    Rw = np.broadcast_to(np.eye(3), lead + (3, 3))
    for i in range(n):
        Rw = Rw @ local[..., i, :, :]
        R[..., i, :, :] = Rw
        P[..., i + 1, :] = P[..., i, :] + Rw @ bones[i]
    return P, R


def ball_chain_jacobian(quats, bones, base=None) -> np.ndarray:
    """Jacobian of the end effector for world-axis turns of every ball joint, shape ``(..., 3, 3n)``.

    Columns ``3i, 3i+1, 3i+2`` are turns of joint ``i`` about world x, y, z:
    :math:`\\hat{\\mathbf e}_k \\times (\\mathbf{p}_n - \\mathbf{p}_i)` (:func:`positional_jacobian`).

    Examples
    --------
    >>> import numpy as np
    >>> J = ball_chain_jacobian(np.tile([1.0, 0, 0, 0], (2, 1)), [[1, 0, 0], [1, 0, 0]])   # straight along x
    >>> np.round(J, 12) + 0.0        # about x: nothing moves; about y: -z; about z: +y, times the lever arm
    array([[ 0.,  0.,  0.,  0.,  0.,  0.],
           [ 0.,  0.,  2.,  0.,  0.,  1.],
           [ 0., -2.,  0.,  0., -1.,  0.]])
    """
    P, _ = _chain_matrices(*_chain(quats, bones, base))
    n = P.shape[-2] - 1
    axes = np.broadcast_to(np.tile(np.eye(3), (n, 1)), P.shape[:-2] + (3 * n, 3))
    pivots = np.repeat(P[..., :-1, :], 3, axis=-2)
    return positional_jacobian(axes, pivots, P[..., -1, :])


def _limits(bones, max_swing, twist_range):
    n = bones.shape[0]
    if max_swing is None and twist_range is None:
        return None
    swing = np.full(n, np.pi) if max_swing is None else np.broadcast_to(
        as_float_array(max_swing, "max_swing", ()), (n,))
    twist = np.tile([-np.pi, np.pi], (n, 1)) if twist_range is None else np.broadcast_to(
        as_float_array(twist_range, "twist_range", (2,)), (n, 2))
    return swing, twist


def _clamp(quats, bones, limits):
    if limits is None:
        return quats
    swing, twist = limits
    return clamp_joint(quats, bones, swing, twist)


def _turn_joint(quats, world, i, rotvec):
    """Joint ``i`` turned by the world rotation vector ``rotvec``: :math:`q_i' = Q_{i-1}^* \\otimes r \\otimes Q_i`."""
    r = quat_exp(0.5 * rotvec)
    parent = world[..., i - 1, :] if i > 0 else np.broadcast_to(_IDENTITY, world.shape[:-2] + (4,))
    return quat_normalize(quat_mul(quat_conj(parent), quat_mul(r, world[..., i, :])))


def _solver_inputs(quats, bones, target, base, iterations, tol):
    quats, bones, base = _chain(quats, bones, base)
    target = _vec(target, "target")
    if isinstance(iterations, bool) or not isinstance(iterations, (int, np.integer)) or iterations < 0:
        raise ValueError(f"iterations must be a whole number >= 0, got {iterations!r}")
    tol = float(as_float_array(tol, "tol", ()))
    if tol < 0:
        raise ValueError(f"tol must be >= 0, got {tol}")
    lead = np.broadcast_shapes(quats.shape[:-2], target.shape[:-1])
    quats = np.broadcast_to(quats, lead + quats.shape[-2:]).copy()
    return quats, bones, np.broadcast_to(target, lead + (3,)), base, int(iterations), tol


def dls_step(quats, bones, target, damping: float = 0.1, max_swing=None, twist_range=None,
             base=None, scale: float = 1.0) -> np.ndarray:
    """One damped-least-squares step of a ball-joint chain towards ``target``, then the joint limits.

    With :math:`\\mathbf{e} = \\mathbf{t} - \\mathbf{p}_n` shortened to at most
    :data:`MAX_STEP_3D` times the chain's length and :math:`J` = :func:`ball_chain_jacobian`,

    .. math::

        \\Delta\\boldsymbol\\omega = J^\\top (J J^\\top + \\lambda^2 I_3)^{-1}\\, \\mathbf{e},

        q_i \\leftarrow \\operatorname{clamp}\\bigl(Q_{i-1}^* \\otimes \\exp(\\Delta\\boldsymbol\\omega_i / 2)
        \\otimes Q_i\\bigr),

    every joint turned by its rotation vector :math:`\\Delta\\boldsymbol\\omega_i` (world
    axes, about its own position), then limited by :func:`artanim_ref.clamp_joint`
    with the cone about its bone's direction ``bones[i]``.

    Parameters
    ----------
    quats : array_like, shape (..., n, 4)
    bones : array_like, shape (n, 3)
    target : array_like, shape (..., 3)
    damping : float
        :math:`\\lambda \\ge 0`, a length.
    max_swing : float or array_like, shape (n,), optional
        Cone half-angles in radians (no cone when omitted).
    twist_range : array_like, shape (2,) or (n, 2), optional
        Twist limits about each bone, radians (none when omitted).
    base : array_like, shape (3,), optional
    scale : float
        Multiplies the step (:func:`dls_ik_3d` halves it when a full step overshoots).

    Returns
    -------
    ndarray, shape (..., n, 4)
        The new unit quaternions, within the limits.

    Examples
    --------
    >>> import numpy as np
    >>> q = dls_step([[1.0, 0, 0, 0]], [[1, 0, 0]], [1.0, 0.01, 0.0], damping=1e-9)
    >>> round(float(2 * np.arctan2(q[0, 3], q[0, 0])), 9)   # λ ≈ 0: 0.01 along y, arm 1: 0.01 rad about z
    0.01
    >>> bones = [[0, 1, 0]] * 3
    >>> rest = np.tile([1.0, 0, 0, 0], (3, 1))
    >>> miss = lambda q: np.linalg.norm(ball_chain_fk(q, bones)[0][-1] - [1.0, 1.5, 0.5])
    >>> bool(miss(dls_step(rest, bones, [1.0, 1.5, 0.5])) < miss(rest))   # one step: closer
    True
    """
    quats, bones, target, base, _, _ = _solver_inputs(quats, bones, target, base, 0, 0.0)
    lam = float(as_float_array(damping, "damping", ()))
    if lam < 0:
        raise ValueError(f"damping must be >= 0, got {lam}")
    limits = _limits(bones, max_swing, twist_range)
    P, world = ball_chain_fk(quats, bones, base)
    e = target - P[..., -1, :]
    max_step = MAX_STEP_3D * float(np.linalg.norm(bones, axis=-1).sum())
    e = e * np.minimum(1.0, max_step / np.maximum(np.linalg.norm(e, axis=-1, keepdims=True), 1e-300))
    J = ball_chain_jacobian(quats, bones, base)
    dw = scale * dls_solve(J, e, lam).reshape(e.shape[:-1] + (bones.shape[0], 3))
    out = np.stack([_turn_joint(quats, world, i, dw[..., i, :]) for i in range(bones.shape[0])], axis=-2)
    return _clamp(out, bones, limits)


def dls_ik_3d(quats, bones, target, damping: float = 0.1, iterations: int = 200, tol: float = 1e-6,
              max_swing=None, twist_range=None, base=None) -> np.ndarray:
    """Damped least squares on a ball-joint chain, joint limits applied after every step.

    Repeats :func:`dls_step` until the end effector is within ``tol`` of the
    target (for every chain of a batch) or after ``iterations`` steps. A step
    is kept only if it brings the end closer to the target; otherwise it is
    halved (up to :data:`HALVINGS` times). Near a stretched chain the damped
    step along the almost singular direction is large and would jump back and
    forth between two poses for ever; with the halving the distance can only
    decrease, so a target out of reach ends with the chain stretched towards
    it and the solver settles there.

    Parameters
    ----------
    quats, bones, target, damping, max_swing, twist_range, base
        As for :func:`dls_step`.
    iterations : int
    tol : float

    Returns
    -------
    ndarray, shape (..., n, 4)

    Examples
    --------
    >>> import numpy as np
    >>> bones = [[0, 1, 0]] * 3
    >>> q = dls_ik_3d(np.tile([1.0, 0, 0, 0], (3, 1)), bones, [1.0, 1.5, 0.5])
    >>> bool(np.linalg.norm(ball_chain_fk(q, bones)[0][-1] - [1.0, 1.5, 0.5]) < 1e-6)
    True
    """
    quats, bones, target, base, iterations, tol = _solver_inputs(quats, bones, target, base, iterations, tol)
    quats = _clamp(quats, bones, _limits(bones, max_swing, twist_range))   # a start outside the limits is not kept

    def miss(q):
        return np.linalg.norm(target - _chain_matrices(quat_normalize(q), bones, base)[0][..., -1, :], axis=-1)

    now = miss(quats)
    for _ in range(iterations):
        if np.all(now <= tol):
            break
        pending = now > tol
        for k in range(HALVINGS + 1):
            trial = dls_step(quats, bones, target, damping, max_swing, twist_range, base, scale=0.5**k)
            after = miss(trial)
            take = pending & (after < now)
            quats = np.where(take[..., None, None], trial, quats)
            now = np.where(take, after, now)
            pending &= ~take
            if not np.any(pending):
                break
        if np.any(pending & (now > tol)) and np.all(pending | (now <= tol)):
            break   # no step brings any unfinished chain closer: settled
    return quats


def gradient_ik_3d(quats, bones, target, iterations: int = 200, tol: float = 1e-6, max_swing=None,
                   twist_range=None, base=None) -> np.ndarray:
    """Projected gradient descent on a ball-joint chain: a step down the gradient, then the joint limits.

    The distance to be made small is :math:`f = \\tfrac12|\\mathbf e|^2`,
    :math:`\\mathbf e = \\mathbf t - \\mathbf p_n`. For turns of the joints by world
    rotation vectors its gradient is :math:`-J^\\top \\mathbf e` (:func:`ball_chain_jacobian`),
    so each iteration turns the joints by

    .. math::

        \\Delta\\boldsymbol\\omega = \\alpha\\, J^\\top \\mathbf e, \\qquad
        \\alpha = \\frac{\\mathbf e \\cdot J J^\\top \\mathbf e}{|J J^\\top \\mathbf e|^2}

    (the Jacobian-transpose step with the length that best reduces the
    linearised error, Buss 2004), then limits every joint with
    :func:`artanim_ref.clamp_joint`, the projection back onto the allowed
    set. As in :func:`dls_ik_3d`, ``e`` is shortened to :data:`MAX_STEP_3D` times
    the chain's length and a step is kept only if it brings the end closer,
    else halved. Unlike a damped least-squares step, whose clamped remainder
    can be nothing while the pose is not the best the limits allow, a short
    gradient step followed by the projection stops only where no allowed
    direction brings the end closer: at a (local) optimum of the constrained
    problem. It gets there slowly, which is why it is not the default solver.

    Parameters
    ----------
    quats, bones, target, max_swing, twist_range, base
        As for :func:`dls_step`.
    iterations : int
    tol : float

    Returns
    -------
    ndarray, shape (..., n, 4)

    References
    ----------
    S. R. Buss, "Introduction to inverse kinematics with Jacobian transpose,
    pseudoinverse and damped least squares methods", 2004.

    Examples
    --------
    >>> import numpy as np
    >>> bones = [[0, 1, 0]] * 2
    >>> q = gradient_ik_3d(np.tile([1.0, 0, 0, 0], (2, 1)), bones, [0.0, 0.0, 2.0], max_swing=np.radians(30))
    >>> tip = ball_chain_fk(q, bones)[0][-1]
    >>> round(float(np.degrees(np.arctan2(tip[2], tip[1]))), 4)  # both joints on their rims: 30° + 30° from +y
    45.0
    """
    quats, bones, target, base, iterations, tol = _solver_inputs(quats, bones, target, base, iterations, tol)
    limits = _limits(bones, max_swing, twist_range)
    quats = _clamp(quats, bones, limits)
    n = bones.shape[0]
    max_step = MAX_STEP_3D * float(np.linalg.norm(bones, axis=-1).sum())

    def miss(q):
        return np.linalg.norm(target - _chain_matrices(quat_normalize(q), bones, base)[0][..., -1, :], axis=-1)

    now = miss(quats)
    for _ in range(iterations):
        if np.all(now <= tol):
            break
        P, world = ball_chain_fk(quats, bones, base)
        e = target - P[..., -1, :]
        e = e * np.minimum(1.0, max_step / np.maximum(np.linalg.norm(e, axis=-1, keepdims=True), 1e-300))
        J = ball_chain_jacobian(quats, bones, base)
        g = np.einsum("...ki,...k->...i", J, e)
        Jg = np.einsum("...ki,...i->...k", J, g)
        alpha = _dot(e, Jg) / np.maximum(_dot(Jg, Jg), 1e-300)
        step = (alpha[..., None] * g).reshape(e.shape[:-1] + (n, 3))
        pending = now > tol
        for k in range(HALVINGS + 1):
            trial = np.stack([_turn_joint(quats, world, i, 0.5**k * step[..., i, :]) for i in range(n)], axis=-2)
            trial = _clamp(trial, bones, limits)
            after = miss(trial)
            take = pending & (after < now)
            quats = np.where(take[..., None, None], trial, quats)
            now = np.where(take, after, now)
            pending &= ~take
            if not np.any(pending):
                break
        if np.any(pending & (now > tol)) and np.all(pending | (now <= tol)):
            break   # no step brings any unfinished chain closer: settled
    return quats


def rotation_between(u, v) -> np.ndarray:
    """The shortest-arc rotation taking the direction of ``u`` to that of ``v``.

    .. math:: q = \\operatorname{normalize}\\bigl(1 + \\hat{\\mathbf u}\\cdot\\hat{\\mathbf v},\\;
              \\hat{\\mathbf u} \\times \\hat{\\mathbf v}\\bigr)

    a turn by :math:`\\angle(\\mathbf u, \\mathbf v)` about :math:`\\mathbf u \\times \\mathbf v`;
    for opposite directions, a half turn about an axis perpendicular to ``u``.

    Parameters
    ----------
    u, v : array_like, shape (..., 3)
        Non-zero vectors.

    Returns
    -------
    ndarray, shape (..., 4)

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref import quat_rotate
    >>> np.round(quat_rotate(rotation_between([1, 0, 0], [0, 2, 0]), [1, 0, 0]), 12) + 0.0
    array([0., 1., 0.])
    """
    u, nu = _unit(_vec(u, "u"))
    v, nv = _unit(_vec(v, "v"))
    if np.any(nu == 0) or np.any(nv == 0):
        raise ValueError("rotation_between needs non-zero vectors")
    u, v = np.broadcast_arrays(u, v)
    w = 1.0 + _dot(u, v)
    axis = np.cross(u, v)
    opposite = w < 1e-12
    if np.any(opposite):   # any axis perpendicular to u: cross with the coordinate axis least aligned with it
        helper = np.eye(3)[np.argmin(np.abs(u), axis=-1)]
        perp, _ = _unit(np.cross(u, helper))
        axis = np.where(opposite[..., None], perp, axis)
        w = np.where(opposite, 0.0, w)
    return quat_normalize(np.concatenate([w[..., None], axis], axis=-1))


def ccd_ik_3d(quats, bones, target, iterations: int = 100, tol: float = 1e-6, max_swing=None,
              twist_range=None, base=None) -> np.ndarray:
    """Cyclic coordinate descent on a ball-joint chain, joint limits applied after every turn.

    One iteration sweeps from the last joint to the first. Joint :math:`i`
    turns by :func:`rotation_between` :math:`(\\mathbf{p}_n - \\mathbf{p}_i,\\; \\mathbf{t} - \\mathbf{p}_i)`
    (world axes, about :math:`\\mathbf{p}_i`), then is limited by
    :func:`artanim_ref.clamp_joint`; positions are recomputed after every turn.

    Parameters
    ----------
    quats, bones, target, max_swing, twist_range, base
        As for :func:`dls_step`.
    iterations : int
    tol : float

    Returns
    -------
    ndarray, shape (..., n, 4)

    Examples
    --------
    >>> import numpy as np
    >>> np.round(ccd_ik_3d([[1.0, 0, 0, 0]], [[1, 0, 0]], [0, 3, 0], iterations=1), 6)   # one bone: 90° about z
    array([[0.707107, 0.      , 0.      , 0.707107]])
    >>> bones = [[0, 1, 0]] * 3
    >>> q = ccd_ik_3d(np.tile([1.0, 0, 0, 0], (3, 1)), bones, [1.0, 1.5, 0.5])
    >>> bool(np.linalg.norm(ball_chain_fk(q, bones)[0][-1] - [1.0, 1.5, 0.5]) < 1e-6)
    True
    """
    quats, bones, target, base, iterations, tol = _solver_inputs(quats, bones, target, base, iterations, tol)
    limits = _limits(bones, max_swing, twist_range)
    quats = _clamp(quats, bones, limits)
    n = bones.shape[0]
    for _ in range(iterations):
        if np.all(np.linalg.norm(target - ball_chain_fk(quats, bones, base)[0][..., -1, :], axis=-1) <= tol):
            break
        for i in range(n - 1, -1, -1):
            P, world = ball_chain_fk(quats, bones, base)
            a, b = P[..., -1, :] - P[..., i, :], target - P[..., i, :]
            ok = (np.linalg.norm(a, axis=-1) > 1e-12) & (np.linalg.norm(b, axis=-1) > 1e-12)
            if not np.any(ok):
                continue
            r = rotation_between(np.where(ok[..., None], a, 1.0), np.where(ok[..., None], b, 1.0))
            parent = world[..., i - 1, :] if i > 0 else np.broadcast_to(_IDENTITY, world.shape[:-2] + (4,))
            qi = quat_normalize(quat_mul(quat_conj(parent), quat_mul(r, world[..., i, :])))
            qi = np.where(ok[..., None], qi, quats[..., i, :])
            if limits is not None:
                qi = clamp_joint(qi, bones[i], limits[0][i], limits[1][i])
            quats[..., i, :] = qi
    return quats


# --------------------------------------------------------------------------- two-bone IK


def two_bone_ik(root, mid, tip, target, pole) -> tuple[np.ndarray, np.ndarray]:
    """Closed-form IK of a two-bone limb (shoulder–elbow–wrist, hip–knee–ankle) with a pole vector.

    The bone lengths :math:`l_1 = |\\mathbf m - \\mathbf r|`, :math:`l_2 = |\\mathbf t_0 - \\mathbf m|`
    are kept. The new tip lies on the line from the root to the target at the
    reachable distance :math:`d = \\operatorname{clip}(|\\mathbf g - \\mathbf r|, |l_1 - l_2|, l_1 + l_2)`;
    the new middle joint lies in the plane through the root, the target and
    the pole, on the pole's side, where the law of cosines puts it:

    .. math::

        \\hat{\\mathbf u} = \\frac{\\mathbf g - \\mathbf r}{|\\mathbf g - \\mathbf r|}, \\quad
        \\hat{\\mathbf w} = \\frac{\\mathbf s - (\\mathbf s\\cdot\\hat{\\mathbf u})\\hat{\\mathbf u}}
                                 {|\\cdots|},\\; \\mathbf s = \\mathbf{pole} - \\mathbf r, \\quad
        \\cos\\alpha = \\frac{l_1^2 + d^2 - l_2^2}{2 l_1 d},

        \\mathbf m' = \\mathbf r + l_1(\\cos\\alpha\\,\\hat{\\mathbf u} + \\sin\\alpha\\,\\hat{\\mathbf w}),
        \\qquad \\mathbf t' = \\mathbf r + d\\,\\hat{\\mathbf u}.

    A target out of reach gives the limb stretched towards it; one too close,
    folded. If the pole lies on the line root–target, the current middle
    joint's side is used; if the target is on the root, the current tip's direction.

    Parameters
    ----------
    root, mid, tip : array_like, shape (..., 3)
        Current joint positions (they give the bone lengths).
    target : array_like, shape (..., 3)
        Where the tip should go.
    pole : array_like, shape (..., 3)
        A point the middle joint (knee, elbow) should point towards.

    Returns
    -------
    mid, tip : ndarray, shape (..., 3)
        New positions of the middle joint and the tip.

    Examples
    --------
    >>> import numpy as np
    >>> m, t = two_bone_ik([0, 0, 0], [1, 0, 0], [2, 0, 0], target=[np.sqrt(2), 0, 0], pole=[0, 5, 0])
    >>> np.round(m, 6) + 0.0                  # a right angle at the elbow, on the pole's side
    array([0.707107, 0.707107, 0.      ])
    >>> np.round(t, 6) + 0.0
    array([1.414214, 0.      , 0.      ])
    """
    r, m, t = _vec(root, "root"), _vec(mid, "mid"), _vec(tip, "tip")
    g, pole = _vec(target, "target"), _vec(pole, "pole")
    l1 = np.linalg.norm(m - r, axis=-1)
    l2 = np.linalg.norm(t - m, axis=-1)
    if np.any(l1 <= 0) or np.any(l2 <= 0):
        raise ValueError("both bones need a length > 0 (root, mid and tip must be distinct)")
    u, dist = _unit(g - r)
    fallback, _ = _unit(t - r)
    u = np.where((dist <= 1e-12 * (l1 + l2))[..., None], fallback, u)
    d = np.clip(dist, np.abs(l1 - l2), l1 + l2)
    s = pole - r
    w, wn = _unit(s - _dot(s, u)[..., None] * u)
    side = m - r
    w_mid, _ = _unit(side - _dot(side, u)[..., None] * u)
    w = np.where((wn <= 1e-12 * (l1 + l2))[..., None], w_mid, w)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos_a = np.clip((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d), -1.0, 1.0)
    cos_a = np.where(d > 0, cos_a, 1.0)
    sin_a = np.sqrt(1.0 - cos_a * cos_a)
    new_mid = r + l1[..., None] * (cos_a[..., None] * u + sin_a[..., None] * w)
    new_tip = r + d[..., None] * u
    return new_mid, new_tip


def _subtree(parents, joint) -> np.ndarray:
    inside = np.zeros(len(parents), dtype=bool)
    inside[joint] = True
    for j in range(joint + 1, len(parents)):
        inside[j] = parents[j] >= 0 and inside[parents[j]]
    return np.flatnonzero(inside)


def _rotate_about(world, joints, R, pivot):
    """Rigidly turn the frames ``joints`` of ``world`` (F, J, 4, 4) by ``R`` (F, 3, 3) about ``pivot`` (F, 3)."""
    W = world[:, joints]
    W[..., :3, :3] = R[:, None] @ W[..., :3, :3]
    W[..., :3, 3] = np.einsum("fij,fkj->fki", R, W[..., :3, 3] - pivot[:, None]) + pivot[:, None]
    world[:, joints] = W


def apply_two_bone_ik(skeleton, world, upper, lower, end, target, pole, keep_end_orientation: bool = True,
                      solver=None, end_rotation=None):
    """Pose a limb of a skeleton with :func:`two_bone_ik`, keeping every bone rigid.

    The subtree of ``upper`` turns about it by the shortest rotation taking the
    old upper bone to the new one, then the subtree of ``lower`` turns about the
    new middle joint to put the end on the new tip. Only the local rotations
    of ``upper`` and ``lower`` change (and of ``end``, with
    ``keep_end_orientation``, so that a hand or foot keeps its world
    orientation, or with ``end_rotation``, so that it takes a given one).

    Parameters
    ----------
    skeleton : Skeleton
    world : array_like, shape (F, J, 4, 4)
        World transforms (e.g. a whole clip's).
    upper, lower, end : int or str
        The three joints of the limb (hip, knee, ankle); ``lower``'s parent is
        ``upper`` and ``end``'s parent is ``lower``.
    target, pole : array_like, shape (F, 3)
    keep_end_orientation : bool
        Turn the end's subtree back to its world orientation before the solve
        (else it turns with the lower bone).
    solver : callable, optional
        ``solver(root, mid, tip, target, pole) -> (mid, tip)``; :func:`two_bone_ik` by default.
    end_rotation : array_like, shape (F, 3, 3) or (3, 3), optional
        The end's world rotation after the solve (a hand laid flat on a hip);
        its subtree turns rigidly about the end to take it. Given, it replaces
        ``keep_end_orientation``.

    Returns
    -------
    ndarray, shape (F, J, 4, 4)
        The new world transforms.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref import Skeleton, forward_kinematics
    >>> leg = Skeleton(["hip", "knee", "ankle", "toe"], [-1, 0, 1, 2],
    ...                [[0, 0, 0], [0, -1, 0], [0, -1, 0], [0, 0, 0.3]], ["x", "x", "x", ""])
    >>> world = forward_kinematics(leg, np.zeros((1, 3)))          # one frame, the leg straight down
    >>> posed = apply_two_bone_ik(leg, world, "hip", "knee", "ankle", target=[0, -np.sqrt(2), 0], pole=[0, -1, 5])
    >>> np.round(posed[0, :, :3, 3], 6) + 0.0       # a right angle at the knee, towards the pole; the toe follows
    array([[ 0.      ,  0.      ,  0.      ],
           [ 0.      , -0.707107,  0.707107],
           [ 0.      , -1.414214,  0.      ],
           [ 0.      , -1.414214,  0.3     ]])
    >>> np.round(np.linalg.norm(np.diff(posed[0, :, :3, 3], axis=0), axis=-1), 12)   # bone lengths unchanged
    array([1. , 1. , 0.3])
    >>> bool(np.allclose(posed[0, 2, :3, :3], world[0, 2, :3, :3]))   # the foot keeps its world orientation
    True
    """
    a, b, c = skeleton.index(upper), skeleton.index(lower), skeleton.index(end)
    if skeleton.parents[b] != a or skeleton.parents[c] != b:
        raise ValueError(f"{skeleton.names[a]} -> {skeleton.names[b]} -> {skeleton.names[c]} is not a chain "
                         "of parent and child")
    world = np.array(world, dtype=float)
    if world.ndim != 4 or world.shape[1:] != (skeleton.n_joints, 4, 4):
        raise ValueError(f"world must have shape (frames, {skeleton.n_joints}, 4, 4); got {world.shape}")
    F = world.shape[0]
    target = np.broadcast_to(_vec(target, "target"), (F, 3))
    pole = np.broadcast_to(_vec(pole, "pole"), (F, 3))
    P = world[..., :3, 3]
    captured_end = world[:, c, :3, :3].copy()
    new_mid, new_tip = (solver or two_bone_ik)(P[:, a], P[:, b], P[:, c], target, pole)
    new_mid, new_tip = np.asarray(new_mid, dtype=float), np.asarray(new_tip, dtype=float)
    R1 = quat_to_matrix(rotation_between(P[:, b] - P[:, a], new_mid - P[:, a]))
    _rotate_about(world, _subtree(skeleton.parents, a), R1, P[:, a].copy())
    P = world[..., :3, 3]
    R2 = quat_to_matrix(rotation_between(P[:, c] - P[:, b], new_tip - P[:, b]))
    _rotate_about(world, _subtree(skeleton.parents, b), R2, P[:, b].copy())
    if end_rotation is not None:
        wanted = np.broadcast_to(np.asarray(end_rotation, dtype=float), (F, 3, 3))
        if not np.allclose(wanted @ np.swapaxes(wanted, -1, -2), np.eye(3), atol=1e-9):
            raise ValueError("end_rotation must hold rotation matrices (orthonormal, shape (F, 3, 3))")
    elif keep_end_orientation:
        wanted = captured_end
    if end_rotation is not None or keep_end_orientation:
        R3 = wanted @ np.swapaxes(world[:, c, :3, :3], -1, -2)
        _rotate_about(world, _subtree(skeleton.parents, c), R3, world[:, c, :3, 3].copy())
    return world


# --------------------------------------------------------------------------- the floor


def floor_constraint(points, normal=(0.0, 1.0, 0.0), height: float = 0.0) -> np.ndarray:
    """Points kept on or above a floor: those below are moved straight up onto it.

    The floor is the plane :math:`\\hat{\\mathbf n}\\cdot\\mathbf x = h` with
    :math:`\\hat{\\mathbf n} = \\mathbf n / |\\mathbf n|` pointing up; the allowed side is
    :math:`\\hat{\\mathbf n}\\cdot\\mathbf x \\ge h` (an inequality: points above stay put).
    A point below is projected onto the plane along the normal, the closest
    allowed point:

    .. math::

        \\mathbf x' = \\mathbf x + \\max\\bigl(0,\\; h - \\hat{\\mathbf n}\\cdot\\mathbf x\\bigr)
        \\,\\hat{\\mathbf n}.

    Parameters
    ----------
    points : array_like, shape (..., 3)
    normal : array_like, shape (..., 3)
        Up direction of the floor, non-zero (normalized here).
    height : float or array_like, shape (...)
        Height :math:`h` of the floor along :math:`\\hat{\\mathbf n}`.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> floor_constraint([[0.0, -0.5, 2.0], [1.0, 3.0, 0.0]])
    array([[0., 0., 2.],
           [1., 3., 0.]])
    """
    x = _vec(points, "points")
    n, norm = _unit(_vec(normal, "normal"))
    if np.any(norm == 0):
        raise ValueError("the floor's normal must be a non-zero vector")
    h = as_float_array(height, "height", ())
    depth = np.maximum(0.0, h - _dot(n, x))
    return x + depth[..., None] * n


def fit_floor(points) -> tuple[np.ndarray, float]:
    """The plane that best fits points resting on a floor: unit normal and height.

    Total least squares: the plane through the points' mean whose normal is
    the direction of least spread (the right singular vector of the
    smallest singular value of the centred points), oriented upwards
    (positive ``y``). The floor is then :math:`\\hat{\\mathbf n}\\cdot\\mathbf x = h`, as
    in :func:`floor_constraint`.

    Parameters
    ----------
    points : array_like, shape (N, 3)
        At least three points not on one line (e.g. a foot's positions on
        the frames where it rests).

    Returns
    -------
    normal : ndarray, shape (3,)
        Unit normal with ``normal[1] > 0``.
    height : float
        :math:`h = \\hat{\\mathbf n}\\cdot\\bar{\\mathbf x}`.

    Examples
    --------
    >>> import numpy as np
    >>> x, z = np.meshgrid([0.0, 1.0, 2.0], [0.0, 1.0])
    >>> pts = np.stack([x.ravel(), 0.5 + 0.1 * z.ravel(), z.ravel()], axis=-1)   # y rises 0.1 per unit of z
    >>> n, h = fit_floor(pts)
    >>> np.round(n * np.sqrt(1.01), 12) + 0.0, round(float(h * np.sqrt(1.01)), 12)   # n ∝ (0, 1, -0.1)
    (array([ 0. ,  1. , -0.1]), 0.5)
    """
    X = _vec(points, "points")
    if X.ndim != 2 or X.shape[0] < 3:
        raise ValueError(f"points must have shape (N, 3) with N >= 3; got {X.shape}")
    mean = X.mean(axis=0)
    _, sigma, vt = np.linalg.svd(X - mean, full_matrices=False)
    if sigma[1] <= 1e-12 * max(sigma[0], 1e-300):
        raise ValueError("the points lie on one line (or one point): they do not fix a plane")
    n = vt[-1] * (1.0 if vt[-1][1] >= 0 else -1.0)
    return n, float(n @ mean)


def foot_contacts(positions, frame_time: float, floor: float = 0.0, height_tol: float = 2.0,
                  speed_tol: float = 15.0, up: int = 1, normal=None, min_frames: int = 1) -> np.ndarray:
    """Frames on which a foot is planted: low and slow.

    A frame is a contact when the point is less than ``height_tol`` above the
    floor and moves slower than ``speed_tol`` (central differences); runs of
    contact frames shorter than ``min_frames`` are dropped (a captured foot's
    jitter makes such slivers as it lifts).

    Parameters
    ----------
    positions : array_like, shape (F, 3)
        The foot point (toe or ankle) on every frame.
    frame_time : float
        Seconds per frame.
    floor, height_tol : float
        In the clip's units. The height of a point is ``x[up] - floor``, or
        :math:`\\hat{\\mathbf n}\\cdot\\mathbf x - \\text{floor}` with a ``normal``.
    speed_tol : float
        Units per second.
    up : int
        The vertical axis (1 for y), for a horizontal floor.
    normal : array_like, shape (3,), optional
        The floor's normal (normalized here), for a tilted floor
        (:func:`fit_floor`); it replaces ``up``.
    min_frames : int
        The shortest run of frames kept as a contact.

    Returns
    -------
    ndarray of bool, shape (F,)

    Examples
    --------
    >>> import numpy as np
    >>> toe = np.zeros((6, 3))
    >>> toe[:, 1] = [0, 0, 0, 0, 3, 6]                    # on the floor, then lifted 3 units a frame
    >>> foot_contacts(toe, frame_time=1 / 30)             # frame 3 is low but already moving at 45 units/s
    array([ True,  True,  True, False, False, False])
    >>> foot_contacts(toe, frame_time=1 / 30, min_frames=4)   # three frames are too short a contact
    array([False, False, False, False, False, False])
    """
    P = _vec(positions, "positions")
    if P.ndim != 2:
        raise ValueError(f"positions must have shape (frames, 3); got {P.shape}")
    if not frame_time > 0:
        raise ValueError("frame_time must be positive")
    speed = np.linalg.norm(np.gradient(P, frame_time, axis=0), axis=-1) if len(P) > 1 else np.zeros(len(P))
    if normal is None:
        height = P[:, up]
    else:
        n, norm = _unit(_vec(normal, "normal"))
        if n.shape != (3,) or norm == 0:
            raise ValueError("normal must be one non-zero vector of shape (3,)")
        height = P @ n
    if isinstance(min_frames, bool) or not isinstance(min_frames, (int, np.integer)) or min_frames < 1:
        raise ValueError(f"min_frames must be a whole number >= 1, got {min_frames!r}")
    c = (height - floor < height_tol) & (speed < speed_tol)
    edges = np.diff(np.concatenate([[0], c.astype(int), [0]]))
    for a, b in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True):
        if b - a < min_frames:
            c[a:b] = False
    return c


def plant_targets(positions, contacts, blend: int = 0) -> np.ndarray:
    """Where a foot should be: held where each contact began, free elsewhere, blended back after a contact.

    During every run of consecutive contact frames the target stays at the
    position of the run's first frame, so a planted foot does not slide;
    outside contacts it is the captured position. When a contact ends the
    held target is, in general, away from the captured foot (by however far
    the capture slid during the contact); with ``blend = B > 0`` that offset
    fades out over the next ``B`` frames instead of vanishing in one:

    .. math::

        \\mathbf t_{e+k} = \\mathbf p_{e+k} + w_k\\,(\\mathbf t_e - \\mathbf p_e), \\qquad
        w_k = 1 - s\\!\\left(\\tfrac{k}{B + 1}\\right),\\; s(u) = 3u^2 - 2u^3,

    for :math:`k = 1 \\dots B` after the last contact frame :math:`e` (smoothstep
    weights; cut short where the next contact begins).

    Parameters
    ----------
    positions : array_like, shape (F, 3)
    contacts : array_like of bool, shape (F,)
    blend : int
        Frames over which the offset of a contact's end fades out (0: snap back).

    Returns
    -------
    ndarray, shape (F, 3)

    Examples
    --------
    >>> import numpy as np
    >>> sliding = np.zeros((5, 3))
    >>> sliding[:, 0] = [0, 1, 2, 3, 4]
    >>> plant_targets(sliding, [False, True, True, False, True])[:, 0]   # held at frame 1 while planted
    array([0., 1., 1., 3., 4.])
    >>> walk = np.zeros((8, 3))
    >>> walk[:, 0] = [0, 1, 2, 3, 4, 5, 6, 7]
    >>> plant_targets(walk, [True, True, True, False, False, False, False, False], blend=3)[:, 0]
    array([0.    , 0.    , 0.    , 1.3125, 3.    , 4.6875, 6.    , 7.    ])
    """
    P = _vec(positions, "positions")
    c = np.asarray(contacts, dtype=bool)
    if P.ndim != 2 or c.shape != P.shape[:1]:
        raise ValueError(f"contacts must have shape ({P.shape[0]},), one flag per frame")
    if isinstance(blend, bool) or not isinstance(blend, (int, np.integer)) or blend < 0:
        raise ValueError(f"blend must be a whole number of frames >= 0, got {blend!r}")
    start = np.arange(len(c))
    begins = c & ~np.concatenate([[False], c[:-1]])
    first = np.maximum.accumulate(np.where(begins, start, 0))
    out = np.where(c[:, None], P[first], P)
    ends = np.flatnonzero(c & ~np.concatenate([c[1:], [False]]))
    for e in ends:
        offset = out[e] - P[e]
        for k in range(1, int(blend) + 1):
            f = e + k
            if f >= len(c) or c[f]:
                break
            u = k / (blend + 1)
            out[f] = P[f] + (1.0 - (3 * u * u - 2 * u ** 3)) * offset
    return out
