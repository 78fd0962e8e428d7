"""Suite of notebook 08 (real motion capture and inverse kinematics in 3D).

Rotations from BVH channels are compared as matrices; the Jacobian column by
column; one damped-least-squares step as quaternions up to sign (``q`` and
``-q`` are one rotation); two-bone IK by the two new joint positions; the floor
by the corrected points. Named edge cases first (the notebook's example, gimbal
lock, position channels mixed in, a straight chain, targets out of reach, a
pole on the line, points on a tilted floor), then seeded random cases. Each
misconception is a wrong variant that fails on some public case.
"""

from __future__ import annotations

import numpy as np

import artanim_ref as ref
from artanim_ref import ik3d
from autograder.exercise import Case, Exercise, Misconception, prediction
from autograder.student.compare import allclose, each, same_quaternion_rotation
from autograder.student.formatting import angle
from autograder.suites._vary import Vary

ASSIGNMENT = "08_motion_capture_ik"

ZXY = ["Zrotation", "Xrotation", "Yrotation"]
ZYX = ["Zrotation", "Yrotation", "Xrotation"]
ROOT6 = ["Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"]
ORDERS = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"]
BONES = np.array([[0.0, 0.3, 0.0], [0.0, 0.25, 0.0], [0.0, 0.2, 0.0]])


def _random_quats(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _rot(axis, deg):
    return ref.rot_axis(axis, np.radians(deg))


# --------------------------------------------------------------------------- channel_rotation


def _deg3(values) -> str:
    return ", ".join(f"{x:.3g}°" for x in np.atleast_1d(values))


def _channel_cases(rng):
    v = Vary(rng)
    clip = v.uniform(np.array([30.0, -50.0, 70.0]), -180, 180, 3)
    yield Case(f"the clip's ZYX order, ({_deg3(clip)})", (ZYX, clip))
    v = Vary(rng)
    letter = v.choice("Z", "XYZ")
    turn = v.uniform(90.0, -180, 180)
    yield Case(f"one channel: {letter}rotation {turn:.3g}°", ([f"{letter}rotation"], np.array([turn])))
    v = Vary(rng)
    xyz = v.uniform(np.array([10.0, 20.0, 30.0]), -180, 180, 3)
    yield Case(f"XYZ order, ({_deg3(xyz)})", (["Xrotation", "Yrotation", "Zrotation"], xyz))
    v = Vary(rng)
    yield Case("root with position channels first",
               (ROOT6, np.concatenate([v.uniform(np.array([12.0, 93.5, -4.0]), -100, 100, 3),
                                       v.uniform(np.array([15.0, -25.0, 40.0]), -180, 180, 3)])))
    v = Vary(rng)
    yield Case("position channels between rotations", (["Yrotation", "Xposition", "Xrotation"],
                                                        np.array([v.uniform(60.0, -180, 180), v.uniform(5.0, -50, 50),
                                                                  v.uniform(30.0, -180, 180)])))
    v = Vary(rng)
    lock = 90.0 * v.sign()
    yield Case(v.name("gimbal lock of ZXY: X = 90°", f"gimbal lock of ZXY: X = {lock:+.0f}°"),
               (ZXY, np.array([v.uniform(40.0, -180, 180), lock, v.uniform(-25.0, -180, 180)])))
    v = Vary(rng)
    if v.public:
        yield Case("all zero", (ZXY, np.zeros(3)))
    else:   # zeros are zeros: beside random angles in a batch of 2, so the input is new
        order = ORDERS[int(rng.integers(len(ORDERS)))]
        frames = np.array([np.zeros(3), rng.uniform(-180, 180, size=3)])[:: int(v.sign())]
        yield Case(f"all zero ({order}), beside a random frame (a batch of 2)", ([f"{a}rotation" for a in order],
                                                                                  frames))
    yield Case("a batch of 4 frames", (["Yrotation", "Zrotation", "Xrotation"], rng.uniform(-180, 180, size=(4, 3))))
    for k in range(4):
        order = ORDERS[int(rng.integers(len(ORDERS)))]
        yield Case(f"random {k + 1} ({order})", ([f"{a}rotation" for a in order], rng.uniform(-180, 180, size=3)))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("a batch of 3 frames (ZXY)", (ZXY, rng.uniform(-180, 180, size=(3, 3))))


def _channel_variant(channels, degrees, mistake):
    values = np.asarray(degrees, dtype=float)
    picks = [(c[0].lower(), i) for i, c in enumerate(channels) if c.endswith("rotation")]
    if mistake == "always x, y, z":
        picks = sorted(picks)
    R = np.broadcast_to(np.eye(3), values.shape[:-1] + (3, 3)).copy()
    for axis, i in picks:
        a = values[..., i] if mistake == "degrees used as radians" else np.radians(values[..., i])
        Ri = ref.rot_axis(axis, a)
        R = Ri @ R if mistake == "order reversed" else R @ Ri
    return R


def _ch(mistake):
    return lambda channels, degrees: _channel_variant(channels, degrees, mistake)


CHANNEL_ROTATION = Exercise(
    name="channel_rotation",
    hint=r"""Intrinsic turns compose left to right: $R = R_{c_1}(a_1)\,R_{c_2}(a_2)\,R_{c_3}(a_3)$, each
$R_c$ = `ref.rot_axis(c, np.radians(a))`, skipping the position channels.""",
    points=2,
    oracle=ref.channel_rotation,
    cases=_channel_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("order reversed", "Multiply in the order the channels are listed, R = R_c1 @ R_c2 @ R_c3: "
                      "the first listed turn is the outermost factor (intrinsic, moving axes). The reversed "
                      "product is the extrinsic reading.", _ch("order reversed")),
        Misconception("always x, y, z", "Files differ in their channel order: 'Zrotation Xrotation Yrotation' "
                      "is Rz @ Rx @ Ry, not Rx @ Ry @ Rz. Read the order from the channel list.",
                      _ch("always x, y, z")),
        Misconception("degrees used as radians", "BVH stores degrees; convert with np.radians before "
                      "building the matrices.", _ch("degrees used as radians")),
    ),
)


# --------------------------------------------------------------------------- positional_jacobian


def _moved(v, axes, pivots, end):
    """A Jacobian case as it is (public seed), or turned and moved as a whole: every column turns with it."""
    axes, pivots, end = (np.asarray(x, dtype=float) for x in (axes, pivots, end))
    if v.public:
        return axes, pivots, end
    G, shift = v.rotation(), v.uniform(np.zeros(3), -2, 2, 3)
    return axes @ G.T, pivots @ G.T + shift, end @ G.T + shift


def _jacobian_cases(rng):
    v = Vary(rng)
    yield Case(v.name("turn about z at the origin, point on +x", "turn about an axis through the pivot, point ⟂ to it"),
               _moved(v, np.array([[0.0, 0.0, 1.0]]), np.zeros((1, 3)), np.array([1.0, 0.0, 0.0])))
    v = Vary(rng)
    yield Case(v.name("three world axes at one pivot", "three perpendicular axes at one pivot"),
               _moved(v, np.eye(3), np.tile([0.5, 0.0, 0.0], (3, 1)), np.array([0.5, 1.0, 0.0])))
    v = Vary(rng)
    yield Case("pivot away from the origin", _moved(v, np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
                                                    np.array([[0.0, 2.0, 0.0], [1.0, 1.0, 1.0]]),
                                                    np.array([1.0, 2.0, 3.0])))
    v = Vary(rng)
    yield Case("point on the axis: zero column", _moved(v, np.array([[0.0, 1.0, 0.0]]), np.array([[0.0, 0.0, 0.0]]),
                                                        np.array([0.0, 2.0, 0.0]) * v.scale(0.5, 2.0)))
    v = Vary(rng)
    yield Case(v.name("planar chain (axes all z)", "planar chain (all axes parallel)"),
               _moved(v, np.tile([0.0, 0.0, 1.0], (3, 1)),
                      np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.8, 0.4, 0.0]]), np.array([1.0, 0.6, 0.0])))
    for k in range(4):
        m = int(rng.integers(2, 7))
        axes = rng.normal(size=(m, 3))
        axes /= np.linalg.norm(axes, axis=-1, keepdims=True)
        yield Case(f"random {k + 1} ({m} DOFs)", (axes, rng.normal(size=(m, 3)), rng.normal(size=3)))
    # batches of poses, (..., m, 3) with (..., 3): one of 2 poses, and one with as many poses as DOFs, where
    # end - pivots without a new axis on end broadcasts without an error and pairs poses with DOFs
    for poses, m in ((2, 3), (4, 4)):
        axes = rng.normal(size=(poses, m, 3))
        axes /= np.linalg.norm(axes, axis=-1, keepdims=True)
        yield Case(f"a batch of {poses} poses, {m} DOFs each", (axes, rng.normal(size=(poses, m, 3)),
                                                                rng.normal(size=(poses, 3))))


def _jacobian_variant(axes, pivots, end, mistake):
    w, p, e = (np.asarray(x, dtype=float) for x in (axes, pivots, end))
    if mistake == "cross product reversed":
        cols = np.cross(e[..., None, :] - p, w)
    elif mistake == "lever from the base":
        cols = np.cross(w, e[..., None, :] - p[..., :1, :])
    elif mistake == "no new axis":
        cols = np.cross(w, e - p)
    else:   # "lever from the origin"
        cols = np.cross(w, np.broadcast_to(e[..., None, :], p.shape))
    return np.swapaxes(cols, -1, -2)


def _jac(mistake):
    return lambda axes, pivots, end: _jacobian_variant(axes, pivots, end, mistake)


POSITIONAL_JACOBIAN = Exercise(
    name="positional_jacobian",
    hint=r"""A rigid turn with angular velocity $\boldsymbol\omega$ about a point $\mathbf p_k$ moves $\mathbf p$
with velocity $\boldsymbol\omega \times (\mathbf p - \mathbf p_k)$: column $k$ is
`np.cross(axes[k], end - pivots[k])`. It vanishes when $\mathbf p$ is on the axis.""",
    points=2,
    oracle=ref.positional_jacobian,
    cases=_jacobian_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("cross product reversed", "The point moves along ω × (p − p_k) (right-hand rule about ω); "
                      "(p − p_k) × ω points the opposite way.", _jac("cross product reversed")),
        Misconception("lever from the base", "Each DOF turns about its own pivot: the lever of column k is "
                      "p − p_k, not p − p_0.", _jac("lever from the base")),
        Misconception("lever from the origin", "The axis passes through the joint, not through the world "
                      "origin: use p − p_k, not p.", _jac("lever from the origin")),
        Misconception("end − pivots without a new axis", "end has one point per pose, (..., 3), and pivots one per "
                      "DOF, (..., m, 3): end[..., None, :] − pivots gives every DOF its lever. Without the new axis "
                      "numpy pairs the poses with the DOFs (or raises when their numbers differ).",
                      _jac("no new axis")),
    ),
)


# --------------------------------------------------------------------------- dls_step


def _dls_cases(rng):
    rest = np.tile([1.0, 0.0, 0.0, 0.0], (3, 1))

    def bent(v):
        """The notebook's bent chain (public seed), or another bend."""
        if v.public:
            return ref.axis_angle_to_quat([[1, 0, 0], [0, 0, 1], [1, 0, 1]], [0.4, -0.6, 0.5])
        return ref.axis_angle_to_quat(rng.normal(size=(3, 3)), rng.uniform(0.2, 0.8, size=3))

    def near(v, target):
        return np.asarray(target, dtype=float) + (0.0 if v.public else rng.normal(scale=0.05, size=3))

    v = Vary(rng)
    yield Case("bent chain, nearby target, no limits", (bent(v), BONES, near(v, [0.1, 0.6, 0.2])))
    v = Vary(rng)
    yield Case("straight chain (singular J), damping 0.1", (rest, BONES, near(v, [0.2, 0.6, 0.1])))
    v = Vary(rng)
    yield Case("target far away: the error is clamped", (bent(v), BONES, near(v, [3.0, -1.0, 2.0]) * v.sign()))
    v = Vary(rng)
    yield Case("cone limit 20° bites", (bent(v), BONES, near(v, [0.5, 0.2, 0.3])), {"max_swing": np.radians(20.0)})
    v = Vary(rng)
    yield Case("cone 30° and twist ±10°", (bent(v), BONES, near(v, [-0.3, 0.4, 0.3])),
               {"max_swing": np.radians(30.0), "twist_range": np.radians([-10.0, 10.0])})
    v = Vary(rng)
    yield Case("strong damping 0.5", (bent(v), BONES, near(v, [0.1, 0.6, 0.2])), {"damping": 0.5})
    for k in range(4):
        q = _random_quats(rng, 3)
        target = rng.normal(size=3) * 0.5
        kw = {"max_swing": float(rng.uniform(0.3, 1.2))} if k % 2 else {}
        yield Case(f"random {k + 1}", (q, BONES, target), kw)


def _dls_variant(quats, bones, target, damping=0.1, max_swing=None, twist_range=None, mistake=""):
    q = ref.quat_normalize(np.asarray(quats, dtype=float))
    bones = np.asarray(bones, dtype=float)
    P, world = ref.ball_chain_fk(q, bones)
    e = np.asarray(target, dtype=float) - P[-1]
    if mistake != "error not clamped":
        e = e * min(1.0, ik3d.MAX_STEP_3D * np.linalg.norm(bones, axis=-1).sum() / max(np.linalg.norm(e), 1e-300))
    J = ref.ball_chain_jacobian(q, bones)
    mu = damping if mistake == "lambda" else damping**2
    dw = (J.T @ np.linalg.solve(J @ J.T + mu * np.eye(3), e)).reshape(-1, 3)
    out = []
    for i in range(len(bones)):
        half = dw[i] if mistake == "full angle in the exponential" else 0.5 * dw[i]
        r = ref.quat_exp(half)
        if mistake == "turn in the joint's own frame":
            out.append(ref.quat_mul(q[i], r))
        else:
            parent = world[i - 1] if i else np.array([1.0, 0, 0, 0])
            out.append(ref.quat_mul(ref.quat_conj(parent), ref.quat_mul(r, world[i])))
    out = ref.quat_normalize(np.array(out))
    if mistake != "limits ignored" and (max_swing is not None or twist_range is not None):
        swing = np.pi if max_swing is None else max_swing
        twist = (-np.pi, np.pi) if twist_range is None else twist_range
        out = ref.clamp_joint(out, bones, swing, twist)
    return out


def _dls(mistake):
    return lambda *args, **kw: _dls_variant(*args, **kw, mistake=mistake)


DLS_STEP = Exercise(
    name="dls_step",
    hint=r"""The new world rotation is $r \otimes Q_i$ with $r$ = `ref.quat_exp(dw[i] / 2)`, so
$q_i' = Q_{i-1}^* \otimes r \otimes Q_i$ ($Q_{-1} = 1$). Then
`ref.clamp_joint(q_new, bones, max_swing, twist_range)`, the cone about each bone's own direction
(use $\pi$ and $(-\pi, \pi)$ for a missing limit).""",
    # "You may use ref.ball_chain_fk, ref.ball_chain_jacobian, ..., ref.quat_exp and ref.clamp_joint";
    # ref.ball_chain_jacobian is built on ref.positional_jacobian, which must then work too
    allowed_reference=("ball_chain_fk", "ball_chain_jacobian", "positional_jacobian", "quat_exp",
                       "clamp_joint"),
    points=3,
    oracle=ref.dls_step,
    cases=_dls_cases,
    compare=same_quaternion_rotation(atol=1e-8, answer={"kind": "step", "start": 0}),
    misconceptions=(
        Misconception("limits ignored", "Apply the joint limits inside the step: after turning every joint, "
                      "clamp it with ref.clamp_joint(q, bones, max_swing, twist_range) (cone about the bone).",
                      _dls("limits ignored")),
        Misconception("turn in the joint's own frame", "Δω_i is a rotation vector in world axes: the new local "
                      "rotation is Q_{i-1}* ⊗ exp(Δω_i / 2) ⊗ Q_i, not q_i ⊗ exp(Δω_i / 2).",
                      _dls("turn in the joint's own frame")),
        Misconception("full angle in the exponential", "ref.quat_exp(v) turns by 2|v|: a turn by the rotation "
                      "vector Δω is quat_exp(Δω / 2).", _dls("full angle in the exponential")),
        Misconception("error not clamped", "Shorten the error to at most MAX_STEP_3D (20 %) of the chain's "
                      "length before solving: far targets otherwise give huge, wrong steps.",
                      _dls("error not clamped")),
        Misconception("λ instead of λ²", "The penalty is λ²|Δω|², so the matrix is J Jᵀ + λ² I: with λ I the "
                      "damping is 1/λ times too strong (10 times for λ = 0.1) and every step too short.",
                      _dls("lambda")),
    ),
)


# --------------------------------------------------------------------------- predict_euler_lock_step

PREDICT_EULER_LOCK_STEP = prediction(
    "predict_euler_lock_step", "b", choices=["a", "b", "c", "d"],
    wrong={"a": f"Damped least squares finds the best step among the moves its Jacobian has. At Y = {angle(np.pi / 2)} "
                "two Euler axes coincide (ik3d.euler_dof_axes), so no change of the three angles turns the bone "
                "about the missing direction: the step gives it the weight σ²/(σ² + λ²), almost 0 when σ ≪ λ.",
           "c": "The Euler step is not shortened, but it can only move the tip along the directions its Jacobian "
                "has, and near the lock the goal's direction is (almost) not one of them.",
           "d": "Only the Euler parametrisation loses a direction. The quaternion joint turns by a rotation vector "
                "about the three world axes, a Jacobian of full rank at every orientation."},
    hint="Which world axes can each joint turn about? For the Euler joint print "
         "`ik3d.euler_dof_axes(start, \"zyx\")`: are two rows (almost) equal? The quaternion joint turns about the "
         "world's x, y and z. A damped step takes a direction whose singular value is σ with the factor "
         "σ²/(σ² + λ²).")


# --------------------------------------------------------------------------- two_bone_ik


def _two_bone_cases(rng):
    def moved(v, *points):
        """A limb as it is (public seed), or turned, moved and scaled as a whole: the answer moves with it."""
        points = [np.asarray(p, dtype=float) for p in points]
        if v.public:
            return tuple(points)
        G, shift, k = v.rotation(), v.uniform(np.zeros(3), -2, 2, 3), v.scale(0.5, 2.0)
        return tuple(k * p @ G.T + shift for p in points)

    v = Vary(rng)
    yield Case(v.name("arm along x, target at √2, pole above: right angle",
                      "straight arm of two equal bones, target √2 bones away, pole to one side: right angle"),
               moved(v, np.zeros(3), [1.0, 0, 0], [2.0, 0, 0], [np.sqrt(2), 0, 0], [0.0, 5.0, 0.0]))
    v = Vary(rng)
    yield Case(v.name("leg: hip, knee, ankle; pole in front", "leg: hip, knee, ankle; pole in front, turned"),
               moved(v, [0.0, 90.0, 0.0], [0.0, 48.0, 3.0], [0.0, 8.0, 0.0], [5.0, 15.0, 10.0], [0.0, 50.0, 40.0]))
    v = Vary(rng)
    yield Case("target out of reach: stretched", moved(v, np.zeros(3), [1.0, 0, 0], [1.0, 0.5, 0], [0.0, 10.0, 0.0],
                                                       [1.0, 0.0, 0.0]))
    v = Vary(rng)
    yield Case("target too close: folded", moved(v, np.zeros(3), [1.0, 0, 0], [1.0, 0.5, 0], [0.0, 0.1, 0.0],
                                                 [1.0, 0.0, 0.0]))
    v = Vary(rng)
    yield Case("unequal bones, pole behind", moved(v, np.zeros(3), [0.0, -0.6, 0.0], [0.0, -0.6, 0.3], [0.2, -0.5, 0.2],
                                                   [0.0, 0.0, -1.0]))
    v = Vary(rng)
    yield Case("batch of 3 targets", moved(v, np.zeros(3), [1.0, 0, 0], [2.0, 0, 0],
                                           [[1.0, 1.0, 0.0], [0.0, 1.5, 0.5], [-1.2, 0.0, 0.3]], [0.0, 0.0, 3.0]))
    v = Vary(rng)
    yield Case("pole away from the limb's plane", moved(v, np.zeros(3), [0.6, 0.3, 0.0], [1.2, 0.0, 0.0],
                                                        [1.0, 0.2, 0.1], [0.2, 0.0, 2.0]))
    for k in range(4):
        r, m, t = rng.normal(size=(3, 3))
        l1, l2 = np.linalg.norm(m - r), np.linalg.norm(t - m)
        d = rng.uniform(abs(l1 - l2) + 0.05, l1 + l2 - 0.05) if k < 3 else l1 + l2 + 1.0
        u = rng.normal(size=3)
        yield Case(f"random {k + 1}", (r, m, t, r + d * u / np.linalg.norm(u), rng.normal(size=3) * 3))


def _two_bone_variant(root, mid, tip, target, pole, mistake):
    r, m, t, g, p = (np.asarray(x, dtype=float) for x in (root, mid, tip, target, pole))
    l1, l2 = np.linalg.norm(m - r), np.linalg.norm(t - m)
    v = g - r
    dist = np.linalg.norm(v, axis=-1, keepdims=True)
    u = v / dist
    d = dist if mistake == "no clipping" else np.clip(dist, abs(l1 - l2), l1 + l2)
    s = (m - r if mistake == "pole ignored" else p - r) + 0.0 * u
    w = s if mistake == "pole not projected" else s - np.sum(s * u, axis=-1, keepdims=True) * u
    w = w / np.linalg.norm(w, axis=-1, keepdims=True)
    if mistake == "angle at the wrong joint":
        c = (l2 * l2 + d * d - l1 * l1) / (2 * l2 * d)
    else:
        c = (l1 * l1 + d * d - l2 * l2) / (2 * l1 * d)
    c = np.clip(c, -1.0, 1.0)
    sn = np.sqrt(1 - c * c)
    if mistake == "away from the pole":
        sn = -sn
    return r + l1 * (c * u + sn * w), r + d * u


def _tb(mistake):
    def wrong(*args):
        with np.errstate(invalid="ignore", divide="ignore"):   # "pole ignored" breaks down on a straight limb
            return _two_bone_variant(*args, mistake=mistake)

    return wrong


TWO_BONE_IK = Exercise(
    name="two_bone_ik",
    hint=r"""$d = \operatorname{clip}(|\mathbf g - \mathbf r|, |l_1 - l_2|, l_1 + l_2)$,
tip $= \mathbf r + d\,\hat{\mathbf u}$;
$\hat{\mathbf w}$ = normalized $\mathbf s - (\mathbf s\cdot\hat{\mathbf u})\hat{\mathbf u}$ with
$\mathbf s = \text{pole} - \mathbf r$; $\cos\alpha = (l_1^2 + d^2 - l_2^2)/(2 l_1 d)$ and
mid $= \mathbf r + l_1(\cos\alpha\,\hat{\mathbf u} + \sin\alpha\,\hat{\mathbf w})$.""",
    points=3,
    oracle=ref.two_bone_ik,
    cases=_two_bone_cases,
    compare=each(allclose(atol=1e-9), allclose(atol=1e-9), names=("the new middle joint", "the new tip")),
    misconceptions=(
        Misconception("angle at the wrong joint", "α is the angle at the root between the target direction and "
                      "the upper bone: cos α = (l1² + d² − l2²) / (2 l1 d), the side opposite α being l2.",
                      _tb("angle at the wrong joint")),
        Misconception("pole not projected", "Only the part of (pole − root) perpendicular to the target direction "
                      "says where the elbow goes: subtract its component along û before normalizing.",
                      _tb("pole not projected")),
        Misconception("away from the pole", "The middle joint goes to the pole's side: + sin α ŵ with ŵ pointing "
                      "towards the pole.", _tb("away from the pole")),
        Misconception("pole ignored (the elbow stays in the limb's plane)", "The new elbow goes towards the pole: "
                      "ŵ is the part of (pole − root) perpendicular to the target direction û. Bending in the plane "
                      "of the current limb (mid − root) ignores the pole, and breaks down when the limb is straight "
                      "along the target.", _tb("pole ignored")),
        Misconception("no clipping", "Clip d to [|l1 − l2|, l1 + l2] first: out of reach, the limb stretches "
                      "towards the target and the tip stops at r + d û; putting it on the target anyway "
                      "stretches the lower bone.", _tb("no clipping")),
    ),
)


PREDICT_POLE_VECTOR = prediction(
    "predict_pole_vector", "a", choices=["a", "b", "c"],
    wrong={"b": "The tip goes to r + d û, with d the clipped distance and û the direction to the target: neither "
                "depends on the pole. The pole only picks the point of the elbow's circle about the line "
                "root–target.",
           "c": "Out of reach the limb is straight and the elbow's circle shrinks to a point: that is where the "
                "pole does not matter. Within reach it picks where on the circle the elbow goes."},
    hint="Look at your two_bone_ik: which of its results uses the pole? Where can the elbow be when the tip is "
         "fixed?")


# --------------------------------------------------------------------------- floor_constraint


def _floor_cases(rng):
    def points(v, public, below):
        """``public``, or as many random points, the first ``below`` of them under the floor y = 0."""
        public = np.asarray(public, dtype=float)
        if v.public:
            return public
        out = rng.normal(size=public.shape)
        out[:, 1] = np.abs(out[:, 1]) + 0.1
        out[:below, 1] *= -1
        return out

    v = Vary(rng)
    yield Case("one point below, one above (floor y = 0)", (points(v, [[0.0, -0.5, 2.0], [1.0, 3.0, 0.0]], 1),))
    v = Vary(rng)
    on = points(v, [[1.0, 0.0, 1.0], [-2.0, 0.0, 5.0]], 0)
    on[:, 1] = 0.0
    yield Case("points exactly on the floor stay", (on,))
    v = Vary(rng)
    up = v.direction([0.0, 3.0, 0.0])
    height = v.uniform(2.0, 0.5, 3.0)
    unit = up / 3.0
    x = (np.array([[0.0, 1.0, 0.0], [0.0, 2.5, 1.0]]) if v.public
         else np.array([rng.normal(size=3), rng.normal(size=3)]) * 0.3 + np.outer([height - 1.0, height + 0.5], unit))
    yield Case(v.name("floor at height 2 with a normal of length 3", f"floor at height {height:.3g} with a normal of "
                                                                     "length 3"), (x, up, height))
    v = Vary(rng)
    tilt = v.direction([1.0, 1.0, 0.0])
    tilted = v.uniform(np.array([[0.0, 0.0, 0.0], [1.0, -1.0, 0.5], [0.0, 2.0, 0.0]]), -2, 2, (3, 3))
    yield Case("tilted floor", (tilted, tilt, v.uniform(0.5, -1, 1)))
    v = Vary(rng)
    yield Case("z-up floor", (v.uniform(np.array([[0.3, 0.2, -0.1], [0.0, 0.0, 0.4]]), -1, 1, (2, 3)),
                              np.array([0.0, 0.0, 1.0]), v.uniform(0.0, -0.5, 0.5)))
    for k in range(4):
        n = rng.normal(size=3)
        yield Case(f"random {k + 1}", (rng.normal(size=(6, 3)), n, float(rng.normal())))


def _floor_variant(points, normal=(0.0, 1.0, 0.0), height=0.0, mistake=""):
    x = np.asarray(points, dtype=float)
    n = np.asarray(normal, dtype=float)
    nh = n / np.linalg.norm(n)
    if mistake == "every point onto the floor":
        return x + (height - x @ nh)[..., None] * nh
    if mistake == "normal not normalized":
        return x + np.maximum(0.0, height - x @ n)[..., None] * n
    if mistake == "height ignored":
        return x + np.maximum(0.0, -(x @ nh))[..., None] * nh
    if mistake == "only the y coordinate":
        out = x.copy()
        out[..., 1] = np.maximum(out[..., 1], height)
        return out
    return x - np.maximum(0.0, height - x @ nh)[..., None] * nh   # "pushed the wrong way"


def _fl(mistake):
    return lambda *args: _floor_variant(*args, mistake=mistake)


FLOOR_CONSTRAINT = Exercise(
    name="floor_constraint",
    hint=r"""With $\hat{\mathbf n} = \mathbf n/|\mathbf n|$, the depth below the floor is
$\max(0, h - \hat{\mathbf n}\cdot\mathbf x)$, and $\mathbf x' = \mathbf x + \text{depth}\;\hat{\mathbf n}$.""",
    points=2,
    oracle=ref.floor_constraint,
    cases=_floor_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("every point onto the floor", "The floor is an inequality, n̂·x ≥ h: points above it stay "
                      "where they are; only those below move.", _fl("every point onto the floor")),
        Misconception("normal not normalized", "Normalize the normal first: the depth below the floor is "
                      "h − n̂·x with |n̂| = 1, and the point moves by that depth along n̂.",
                      _fl("normal not normalized")),
        Misconception("only the y coordinate", "The floor's normal need not be y: move along n̂, not by "
                      "clipping the y coordinate.", _fl("only the y coordinate")),
        Misconception("pushed the wrong way", "A point below the floor moves up, along +n̂, by the depth "
                      "max(0, h − n̂·x).", _fl("pushed the wrong way")),
        Misconception("floor height ignored", "The floor is n̂·x = h, not n̂·x = 0: a point is below it when "
                      "n̂·x < h, and its depth is h − n̂·x.", _fl("height ignored")),
    ),
)


EXERCISES = [CHANNEL_ROTATION, POSITIONAL_JACOBIAN, DLS_STEP, PREDICT_EULER_LOCK_STEP, TWO_BONE_IK,
             PREDICT_POLE_VECTOR, FLOOR_CONSTRAINT]
