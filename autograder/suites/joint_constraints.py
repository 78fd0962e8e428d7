"""Suite of notebook 05 (joint constraints: cone and twist limits).

``quat_to_axis_angle`` (reading the whole rotation's angle back, exact at
tiny angles) opens the angle readings; its cases are the identity, w = 0,
w < 0, a non-unit q, angles of 1e-9 and 1e-7 rad, one near 180° and seeded
random unit quaternions, compared as rotations (any equivalent axis and
angle), with the digits of a tiny angle checked.

Cases of the swing and twist exercises: identity, pure twists and pure swings, w = 0 (half turns), a bone
turned backwards (swing 180°), tiny angles, twists near ±180°, negative w
(``-q`` for ``q``), non-unit quaternions and bone axes other than x, then
seeded random ``swing ⊗ twist`` rotations. Angles are compared element-wise
(with +π and -π the same half turn); clamped rotations up to sign.
"""

from __future__ import annotations

import numpy as np

import artanim_ref as ref
from autograder.exercise import Case, Exercise, Misconception, prediction
from autograder.hints import DEGREES_HINT, XYZW_HINT
from autograder.student.compare import same_angle, same_axis_angle, same_quaternion_rotation
from autograder.student.formatting import angle
from autograder.suites._vary import Vary
from autograder.suites._xyzw import read_xyzw

ASSIGNMENT = "05_joint_constraints"

X, Y, Z = np.eye(3)
E = ref.IDENTITY.copy()


def _aa(axis, angle) -> np.ndarray:
    return ref.axis_angle_to_quat(np.asarray(axis, dtype=float), angle)


def _swing_twist_quat(swing_axis, swing, twist_axis, twist) -> np.ndarray:
    return ref.quat_mul(_aa(swing_axis, swing), _aa(twist_axis, twist))


def _random_joint(rng, swing_max=np.pi - 0.1):
    """(q, axis): a random bone axis and q = swing ⊗ twist about it."""
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    perp = np.cross(axis, rng.normal(size=3))
    q = _swing_twist_quat(perp, rng.uniform(0, swing_max), axis, rng.uniform(-3.0, 3.0))
    return q * rng.choice([-1.0, 1.0]) * rng.uniform(0.5, 2.0), axis


def _turned(v: Vary, q, axis):
    """``(q, axis)`` seen from a frame turned by a random rotation (nothing for the public seed).

    r ⊗ q ⊗ r* about G·axis has the same swing and twist as q about axis, so a named case (a pure twist, a
    bone turned backwards) stays itself with another bone direction.
    """
    r = v.quaternion()
    q = np.asarray(q, dtype=float)
    if v.public:
        return q, axis
    G = ref.quat_to_matrix(r)
    if not np.any(q[..., 1:]):   # a real quaternion (the identity) turns into itself: keep it exact
        return q.copy(), G @ np.asarray(axis, dtype=float)
    return ref.quat_mul(ref.quat_mul(r, q), ref.quat_conj(r)), G @ np.asarray(axis, dtype=float)


# --------------------------------------------------------------------------- wrong variants shared by exercises


def _twist_no_wrap(q, axis):
    """2 atan2(v·a, w) on q as given: outside (-π, π] when w < 0."""
    q = ref.quat_normalize(q)
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return 2.0 * np.arctan2(q[1:] @ a, q[0])


def _twist_about_x(q, axis):
    return ref.twist_angle(q, X)


AXIS_HINT = "Use the component of v along the given axis, v·a, not always q_x: the bone is not always along x."
ORDER_HINT = ("The convention is q = swing ⊗ twist (the twist is applied first): the swing is q ⊗ twist*, "
              "and the limited rotation is swing' ⊗ twist' in that order. twist ⊗ swing moves the bone "
              "(the swing's axis is turned by the twist).")
TWICE_HINT = ("The limits are already in radians: np.radians(limit) converts them again, and a limit "
              f"of {angle(np.pi / 4)} becomes {angle(np.radians(np.pi / 4))}. Convert only values typed in degrees.")
SIGN_HINT = ("q and -q are the same rotation: with w < 0, 2·atan2(v·a, w) lands outside (-π, π]; "
             "flip q to w >= 0 first (or wrap the angle).")


# --------------------------------------------------------------------------- twist_angle


def _angle_cases(rng):
    named = [
        ("swing 40° about z, then twist 60° about x", "swing 40°, then twist 60° about the bone",
         _swing_twist_quat(Z, 0.7, X, np.pi / 3), X),
        ("identity", "identity", E, X),
        ("pure twist -100° about x", "pure twist -100° about the bone", _aa(X, -100 * np.pi / 180), X),
        ("pure swing 90° about y", "pure swing 90° (about an axis ⟂ the bone)", _aa(Y, np.pi / 2), X),
        ("twist 180° about x (w = 0)", "twist 180° about the bone (w = 0)", np.array([0.0, 1.0, 0.0, 0.0]), X),
        ("twist 179° about x", "twist 179° about the bone", _aa(X, np.radians(179)), X),
        ("tiny twist 1e-7 with a swing", None, _swing_twist_quat(Y, 0.5, X, 1e-7), X),
        ("tiny swing 1e-9 rad about z, twist 40°", "tiny swing 1e-9 rad, twist 40°",
         _swing_twist_quat(Z, 1e-9, X, np.radians(40)), X),
        ("-q (w < 0): twist 50°, swing 30°", None, -_swing_twist_quat(Z, np.pi / 6, X, np.radians(50)), X),
        ("bone along y: swing 45° about x, twist -70° about y", "another bone: swing 45°, twist -70°",
         _swing_twist_quat(X, np.pi / 4, Y, np.radians(-70)), Y),
        ("bone along z, non-unit q", "another bone, non-unit q", 3.0 * _swing_twist_quat([1, 1, 0], 1.0, Z, 2.0), Z),
        ("oblique axis (1, 1, 1), not normalized", "oblique axis, not normalized",
         _swing_twist_quat([1, -1, 0], 0.8, [1, 1, 1], -1.2), np.array([2.0, 2.0, 2.0])),
    ]
    for public, varied, q, axis in named:
        v = Vary(rng)
        yield Case(v.name(public, varied), _turned(v, q, axis))
    for k in range(6):
        q, axis = _random_joint(rng)
        yield Case(f"random {k + 1}", (q, axis))


def _twist_degrees(q, axis):
    return np.degrees(ref.twist_angle(q, axis))


def _twist_half(q, axis):
    return 0.5 * ref.twist_angle(q, axis)


def _twist_total_angle(q, axis):
    return ref.quat_to_axis_angle(q)[1]


TWIST_ANGLE = Exercise(
    name="twist_angle",
    points=2,
    oracle=ref.twist_angle,
    cases=_angle_cases,
    compare=same_angle(atol=1e-9),
    hint=("θt = 2·atan2(q_axis, q_w) with q_axis = v·â: atan2 needs no division, so a half twist (q_w = 0) reads "
          "±180°. Flip q to q_w ≥ 0 first (-q is the same rotation): then θt/2 is in [-π/2, π/2] and θt in "
          "[-π, π]. A swing of 180° gives atan2(0, 0): return 0 there."),
    misconceptions=(
        Misconception("twist about x instead of the given axis", AXIS_HINT, _twist_about_x),
        Misconception("sign of q (no wrap for w < 0)", SIGN_HINT, _twist_no_wrap),
        Misconception("degrees", DEGREES_HINT, _twist_degrees),
        Misconception("half angle", "tan(θ/2) = (v·a)/w gives θ/2: double it.", _twist_half),
        Misconception("total rotation angle", "The twist is only the part of q about the axis "
                      "(tan(θ/2) = v·a / w), not the whole rotation angle of q.", _twist_total_angle),
    ),
)


# --------------------------------------------------------------------------- quat_to_axis_angle


def _unit(rng) -> np.ndarray:
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)



def _q2aa_cases(rng):
    named = [
        ("identity (any axis, angle 0)", None, E),
        ("90° about z", "90° about some axis", _aa([0, 0, 1], np.pi / 2)),
        ("180° about x (w = 0)", "180° about some axis (w = 0)", _aa([1, 0, 0], np.pi)),
        ("w < 0 (the same rotation as -q)", None, -_aa([0, 1, 0], 2.0)),
        ("non-unit q (|q| = 2)", None, 2.0 * _aa([1, 1, 1], 1.0)),
        ("tiny angle 1e-9", None, _aa([0, 0, 1], 1e-9)),
        ("small angle 1e-7 (arccos keeps 2 digits)", None, _aa([1, 2, 2], 1e-7)),
        ("near 180°", None, _aa([1, -2, 0.5], np.pi - 1e-6)),
    ]
    for public, varied, q in named:
        v = Vary(rng)
        if not v.public and public.startswith("identity"):
            q = E * v.scale(0.5, 2.0)   # any real quaternion is the identity
            varied = "identity (any axis, angle 0), |q| ≠ 1"
        yield Case(v.name(public, varied), (_turned(v, q, X)[0],))
    for k in range(5):
        yield Case(f"random {k + 1}", (_unit(rng),))


def _q2aa_half_angle(q):
    axis, angle = ref.quat_to_axis_angle(q)
    return axis, angle / 2


def _q2aa_degrees(q):
    axis, angle = ref.quat_to_axis_angle(q)
    return axis, np.degrees(angle)


def _q2aa_not_normalized(q):
    q = np.asarray(q, dtype=float)
    axis, _ = ref.quat_to_axis_angle(q)
    return axis, 2.0 * np.arccos(np.clip(q[..., 0], -1.0, 1.0))


def _q2aa_arccos(q):
    axis, _ = ref.quat_to_axis_angle(q)
    q = ref.quat_canonical(ref.quat_normalize(q))
    return axis, 2.0 * np.arccos(np.clip(q[..., 0], -1.0, 1.0))


def _q2aa_xyzw(q):
    return ref.quat_to_axis_angle(read_xyzw(q))


QUAT_TO_AXIS_ANGLE = Exercise(
    name="quat_to_axis_angle",
    points=2,
    hint=r"""$w = \cos\frac\theta2$ and $|\mathbf v| = \sin\frac\theta2$ both hold, so
$\theta = 2\,\mathrm{atan2}(|\mathbf v|, w)$ and $\mathbf r = \mathbf v / |\mathbf v|$. `2·arccos(w)` is the same
in exact arithmetic, but arccos is flat at $w = 1$: for $\theta = 10^{-9}$, $\cos\frac\theta2$ rounds to exactly 1
and the angle comes back as 0.""",
    oracle=ref.quat_to_axis_angle,
    cases=_q2aa_cases,
    compare=same_axis_angle(atol=1e-7),
    misconceptions=(
        Misconception("half angle returned", "w = cos(θ/2): the rotation angle is twice the angle you get "
                      "from w.", _q2aa_half_angle),
        Misconception("degrees for radians", "Return the angle in radians.", _q2aa_degrees),
        Misconception("angle by 2·arccos(w)", "arccos is flat at w = 1: cos(θ/2) rounds to 1 for tiny θ and "
                      "the angle loses its digits. Use θ = 2·atan2(|v|, w), accurate at every angle.",
                      _q2aa_arccos),
        Misconception("not normalized", "Normalize q first: w = cos(θ/2) holds only for |q| = 1.",
                      _q2aa_not_normalized),
        Misconception("xyzw order", XYZW_HINT, _q2aa_xyzw),
    ),
)


# --------------------------------------------------------------------------- swing_angle


def _swing_fixed_x(q, axis):
    """The slide's cone formula read literally: (1 - cos θ)/2 = q_y² + q_z², whatever the axis."""
    q = ref.quat_normalize(q)
    return np.arccos(np.clip(1.0 - 2.0 * (q[2] ** 2 + q[3] ** 2), -1.0, 1.0))


def _swing_arccos(q, axis):
    """arccos of the slide's formula, for the right axis: cos θs = 1 - 2|v⊥|² loses θs² in rounding."""
    q = ref.quat_normalize(q)
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    perp2 = q[1:] @ q[1:] - (q[1:] @ a) ** 2
    return np.arccos(np.clip(1.0 - 2.0 * perp2, -1.0, 1.0))


def _swing_atan2_w(q, axis):
    """Exercise 1's atan2 with |v⊥| for |v| but w kept: right only without a twist (w also holds cos(θt/2))."""
    q = ref.quat_normalize(q)
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    perp = q[1:] - (q[1:] @ a) * a
    return 2.0 * np.arctan2(np.linalg.norm(perp), q[0])


def _swing_degrees(q, axis):
    return np.degrees(ref.swing_angle(q, axis))


def _swing_total_angle(q, axis):
    return ref.quat_to_axis_angle(q)[1]


def _swing_half(q, axis):
    return 0.5 * ref.swing_angle(q, axis)


SWING_ANGLE = Exercise(
    name="swing_angle",
    points=2,
    oracle=ref.swing_angle,
    cases=_angle_cases,
    compare=same_angle(atol=1e-8, rtol_small=1e-6),
    hint=("Split v into its parts along and across the bone: v·a and v⊥ = v - (v·a) a. With |q| = 1, "
          "sin(θs/2) = |v⊥| and cos(θs/2) = sqrt(w² + (v·a)²), so θs = 2·atan2(|v⊥|, sqrt(w² + (v·a)²)). "
          "np.arccos(1 - 2|v⊥|²) is the same angle on paper, but 1 - 2|v⊥|² rounds away a tiny swing."),
    misconceptions=(
        Misconception("arccos of the slide's formula",
                      "arccos(1 - 2|v⊥|²) loses the digits of a small swing: for a swing of 1e-9 rad, "
                      "1 - 2|v⊥|² rounds to exactly 1 and arccos gives 0. Read the angle as exercise 1 did, with atan2 "
                      "of its half-angle sine |v⊥| and cosine (which part of q is that?).", _swing_arccos),
        Misconception("2·atan2(|v⊥|, w)", "With a twist, w = cos(θs/2)·cos(θt/2) is not the swing's cosine: "
                      "it also holds the twist. Find the part of q that equals cos(θs/2) whatever the twist "
                      "(write w and v·a with θs and θt).", _swing_atan2_w),
        Misconception("q_y² + q_z² for every axis", "The slide's formula is for a bone along x; for the axis a "
                      "use |v|² - (v·a)², the part of v perpendicular to a.", _swing_fixed_x),
        Misconception("total rotation angle", "The swing angle leaves out the twist: it is the angle between "
                      "the bone a and the rotated bone R a.", _swing_total_angle),
        Misconception("degrees", DEGREES_HINT, _swing_degrees),
        Misconception("half angle", "q holds half angles: sin²(θ/2) = |v⊥|², so θ is twice the angle you got.",
                      _swing_half),
    ),
)


# --------------------------------------------------------------------------- clamp_cone


def _cone_cases(rng):
    named = [
        ("swing 80° about z, twist 30°, cone 45°", "swing 80°, twist 30°, cone 45°",
         _swing_twist_quat(Z, np.radians(80), X, np.pi / 6), X, np.pi / 4),
        ("identity", None, E, X, np.pi / 4),
        ("inside the cone (unchanged)", None, _swing_twist_quat(Y, 0.3, X, 1.0), X, 0.5),
        ("pure twist 120° (no swing)", None, _aa(X, np.radians(120)), X, 0.2),
        ("bone turned backwards (swing 180° about y)", "bone turned backwards (swing 180°)",
         np.array([0.0, 0.0, 1.0, 0.0]), X, np.pi / 3),
        ("cone of 0° (only twists allowed)", None, _swing_twist_quat([0, 1, 1], 1.0, X, -0.7), X, 0.0),
        ("-q (w < 0), twist 150°", None, -_swing_twist_quat(Z, 2.0, X, np.radians(150)), X, 1.0),
        ("bone along y", "another bone", _swing_twist_quat([1, 0, 1], 1.4, Y, 0.9), Y, 0.6),
        ("non-unit q, oblique axis", None, 2.5 * _swing_twist_quat([1, -1, 0], 2.2, [1, 1, 1], 0.4),
         np.array([1.0, 1.0, 1.0]), 1.0),
        ("just outside: swing 0.5 + 1e-6, cone 0.5", None, _swing_twist_quat(Z, 0.5 + 1e-6, X, 0.3), X, 0.5),
    ]
    for public, varied, q, axis, limit in named:
        v = Vary(rng)
        yield Case(v.name(public, varied), _turned(v, q, axis) + (limit,))
    for k in range(6):
        q, axis = _random_joint(rng)
        yield Case(f"random {k + 1}", (q, axis, float(rng.uniform(0.1, 2.0))))


def _cone_scaled_components(q, axis, max_swing):
    """Shrink the swing's vector part so that |v| = sin(max/2), keep w, renormalize."""
    swing, twist = ref.swing_twist(q, axis)
    if ref.swing_angle(q, axis) <= max_swing:
        return ref.quat_normalize(q)
    s = swing.copy()
    s[1:] *= np.sin(max_swing / 2) / np.linalg.norm(s[1:])
    return ref.quat_mul(ref.quat_normalize(s), twist)


def _cone_degrees(q, axis, max_swing):
    return ref.clamp_cone(q, axis, np.radians(max_swing))


def _cone_twist_first(q, axis, max_swing):
    """The limited swing put back on the wrong side: t ⊗ s' instead of s' ⊗ t."""
    q = ref.quat_normalize(q)
    swing, twist = ref.swing_twist(q, axis)
    swing_axis, swing_angle = ref.quat_to_axis_angle(swing)
    if swing_angle <= max_swing:
        return q
    return ref.quat_mul(twist, ref.axis_angle_to_quat(swing_axis, max_swing))


def _cone_drops_twist(q, axis, max_swing):
    return ref.swing_twist(ref.clamp_cone(q, axis, max_swing), axis)[0]


def _cone_about_x(q, axis, max_swing):
    return ref.clamp_cone(q, X, max_swing)


CLAMP_CONE = Exercise(
    name="clamp_cone",
    points=3,
    oracle=ref.clamp_cone,
    cases=_cone_cases,
    compare=same_quaternion_rotation(atol=1e-8),
    # "You may use ref.quat_to_axis_angle (or your exercise 1), ref.swing_twist, ref.axis_angle_to_quat and
    # ref.quat_mul": quat_to_axis_angle is then graded in the second kernel, where it is sealed too
    allowed_reference=("quat_to_axis_angle", "swing_twist", "axis_angle_to_quat", "quat_mul"),
    hint=("(s, t) = ref.swing_twist(q, axis); (n, θs) = ref.quat_to_axis_angle(s). If θs > max_swing, "
          "s' = (cos(max_swing/2), sin(max_swing/2) n), which is ref.axis_angle_to_quat(n, max_swing), "
          "and the result is s' ⊗ t = ref.quat_mul(s', t); otherwise q itself."),
    misconceptions=(
        Misconception("swing and twist in the wrong order (t ⊗ s)", ORDER_HINT, _cone_twist_first),
        Misconception("scaled components", "Scaling the quaternion's components does not set its angle: "
                      "rebuild the swing from its axis and the limited angle.", _cone_scaled_components),
        Misconception("limit converted to radians twice", TWICE_HINT, _cone_degrees),
        Misconception("twist dropped", "Keep the twist: return swing' ⊗ twist, not the limited swing alone.",
                      _cone_drops_twist),
        Misconception("cone about x instead of the given axis", "Decompose about the given bone axis.",
                      _cone_about_x),
    ),
)


# --------------------------------------------------------------------------- clamp_twist


def _twist_cases(rng):
    named = [
        ("swing 40° about z, twist 90°, range ±30°", "swing 40°, twist 90°, range ±30°",
         _swing_twist_quat(Z, np.radians(40), X, np.pi / 2), X, -np.pi / 6, np.pi / 6),
        ("identity", None, E, X, -0.5, 0.5),
        ("inside the range (unchanged)", None, _swing_twist_quat(Y, 0.8, X, 0.2), X, -0.5, 0.5),
        ("below the range", None, _swing_twist_quat(Y, 0.8, X, -1.4), X, -0.5, 0.5),
        ("twist 180° (w = 0), range [-90°, 45°]", None, np.array([0.0, 1.0, 0.0, 0.0]), X, -np.pi / 2, np.pi / 4),
        ("-q (w < 0): twist 50°, range [0°, 60°]", None, -_swing_twist_quat(Z, 2.0, X, np.radians(50)), X, 0.0,
         np.pi / 3),
        ("-q (w < 0): twist 170°, range ±90°", None, -_swing_twist_quat(Y, 0.6, X, np.radians(170)), X, -np.pi / 2,
         np.pi / 2),
        ("twist -170°, range [-30°, 90°]: 90° is the nearer limit (100° away, -30° is 140°)", None,
         _swing_twist_quat(Z, 0.4, X, np.radians(-170)), X, np.radians(-30), np.radians(90)),
        ("no twist allowed (range [0, 0])", None, _swing_twist_quat([0, 1, 1], 1.1, X, 0.9), X, 0.0, 0.0),
        ("bone along z, non-unit q", "another bone, non-unit q", 2.0 * _swing_twist_quat([1, 1, 0], 1.0, Z, 2.0), Z,
         -1.0, 1.0),
        ("oblique axis, not normalized", None, _swing_twist_quat([1, -1, 0], 0.8, [1, 1, 1], -1.5),
         np.array([3.0, 3.0, 3.0]), -1.0, 0.0),
    ]
    for public, varied, q, axis, lo, hi in named:
        v = Vary(rng)
        yield Case(v.name(public, varied), _turned(v, q, axis) + (lo, hi))
    for k in range(6):
        q, axis = _random_joint(rng)
        lo = float(rng.uniform(-2.5, 0.0))
        yield Case(f"random {k + 1}", (q, axis, lo, float(lo + rng.uniform(0.0, 2.5))))


def _nearer_limit(theta, lo, hi):
    """theta inside [lo, hi], else the limit reached by the smaller turn (the circle, not the number line)."""
    if lo <= theta <= hi:
        return theta
    gap = lambda limit: abs(np.angle(np.exp(1j * (theta - limit))))   # noqa: E731
    return hi if gap(hi) < gap(lo) else lo


def _twist_clipped_on_the_line(q, axis, lo, hi):
    """np.clip of the twist in (-π, π]: -170° in [-30°, 90°] goes to -30°, 140° away instead of 100°."""
    q = ref.quat_normalize(q)
    swing, _ = ref.swing_twist(q, axis)
    return ref.quat_mul(swing, ref.axis_angle_to_quat(axis, np.clip(ref.twist_angle(q, axis), lo, hi)))


def _twist_order_swapped(q, axis, lo, hi):
    """q read as twist ⊗ swing: the swing is taken as t* q and put back after the new twist."""
    q = ref.quat_normalize(q)
    _, twist = ref.swing_twist(q, axis)
    swing_right = ref.quat_mul(ref.quat_conj(twist), q)
    limited = ref.axis_angle_to_quat(axis, _nearer_limit(ref.twist_angle(q, axis), lo, hi))
    return ref.quat_mul(limited, swing_right)


def _twist_recombined_twist_first(q, axis, lo, hi):
    """The right swing and limited twist, multiplied in the wrong order: t' ⊗ s."""
    q = ref.quat_normalize(q)
    theta = ref.twist_angle(q, axis)
    limited = _nearer_limit(theta, lo, hi)
    if limited == theta:
        return q
    swing, _ = ref.swing_twist(q, axis)
    return ref.quat_mul(ref.axis_angle_to_quat(axis, limited), swing)


def _twist_clip_unwrapped(q, axis, lo, hi):
    q = ref.quat_normalize(q)
    swing, _ = ref.swing_twist(q, axis)
    return ref.quat_mul(swing, ref.axis_angle_to_quat(axis, _nearer_limit(_twist_no_wrap(q, axis), lo, hi)))


def _twist_scaled_components(q, axis, lo, hi):
    """Set the twist's axis component to sin(limit/2), keep its w, renormalize."""
    q = ref.quat_normalize(q)
    theta = ref.twist_angle(q, axis)
    if lo <= theta <= hi:
        return q
    swing, twist = ref.swing_twist(q, axis)
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    limit = _nearer_limit(theta, lo, hi)
    t = np.concatenate([[abs(twist[0])], np.sin(limit / 2) * a])
    return ref.quat_mul(swing, ref.quat_normalize(t))


def _twist_component_clipped(q, axis, lo, hi):
    """The twist's component along the axis clipped to [sin(lo/2), sin(hi/2)], its w kept, renormalized."""
    q = ref.quat_normalize(q)
    swing, twist = ref.swing_twist(q, axis)
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    twist = -twist if twist[0] < 0 else twist
    clipped = np.concatenate([[twist[0]], np.clip(twist[1:] @ a, np.sin(lo / 2), np.sin(hi / 2)) * a])
    return ref.quat_mul(swing, clipped / np.linalg.norm(clipped))


def _twist_clamp_degrees(q, axis, lo, hi):
    return ref.clamp_twist(q, axis, np.radians(lo), np.radians(hi))


def _twist_clamp_about_x(q, axis, lo, hi):
    return ref.clamp_twist(q, X, lo, hi)


CLAMP_TWIST = Exercise(
    name="clamp_twist",
    allowed_reference=("twist_angle", "swing_twist", "axis_angle_to_quat", "quat_mul"),
    points=3,
    hint=("Work with the angle, not with q's components: θt = ref.twist_angle(q, axis). Inside [lo, hi] return q. "
          "Outside, take the limit that the smaller turn reaches (compare |angle(e^{i(θt − limit)})| for lo and hi: "
          "on the circle, −170° is nearer to 90° than to −30°), then (s, t) = ref.swing_twist(q, axis) and return "
          "s ⊗ ref.axis_angle_to_quat(axis, limit) = ref.quat_mul(s, ...)."),
    oracle=ref.clamp_twist,
    cases=_twist_cases,
    compare=same_quaternion_rotation(atol=1e-8),
    misconceptions=(
        Misconception("swing and twist in the wrong order (t ⊗ s)", ORDER_HINT, _twist_recombined_twist_first),
        Misconception("q decomposed as twist ⊗ swing", "The convention is q = swing ⊗ twist: the swing is "
                      "q ⊗ twist*, not twist* ⊗ q, and the result is swing ⊗ twist'.", _twist_order_swapped),
        Misconception("sign of q (no wrap for w < 0)", SIGN_HINT, _twist_clip_unwrapped),
        Misconception("scaled components", "Setting the twist's component to sin(limit/2) does not give the "
                      "limit angle: rebuild the twist from the clipped angle.", _twist_scaled_components),
        Misconception("clipped on the number line, not to the nearer limit",
                      "A twist outside the range goes to the limit it is nearer to on the circle: with the range "
                      f"[{angle(np.radians(-30))}, {angle(np.radians(90))}], a twist of {angle(np.radians(-170))} "
                      f"is {angle(np.radians(100))} from the upper limit (through ±180°) but {angle(np.radians(140))} "
                      "from the lower one; np.clip picks the lower one.", _twist_clipped_on_the_line),
        Misconception("limit converted to radians twice", TWICE_HINT, _twist_clamp_degrees),
        Misconception("twist about x instead of the given axis", AXIS_HINT, _twist_clamp_about_x),
        Misconception("twist component clipped", "Clipping the twist quaternion's component v·a to "
                      "[sin(lo/2), sin(hi/2)] and renormalizing does not give the limit angle (w is kept, so the "
                      "angle lands short of it), and it picks the limit on the number line. Clip the twist angle "
                      "itself (to the nearer limit on the circle) and rebuild the twist from it.",
                      _twist_component_clipped),
    ),
)


PREDICT_CATMULL_OVERSHOOT = prediction(
    "predict_catmull_overshoot", "b", choices=["a", "b", "c"],
    wrong={"a": "Catmull-Rom passes through the keys, but not between their values: it leaves the "
                f"{angle(np.radians(140))} key rising and arrives at the {angle(np.radians(150))} key falling "
                "(its tangent there points towards the next key), so in between it goes over the top.",
           "c": f"Near t = 0 the curve rises from {angle(np.radians(10))} towards {angle(np.radians(40))}; look where "
                "the keys climb steeply, then turn back."},
    hint=("The Catmull-Rom tangent at key k is (p_{k+1} − p_{k−1}) / 2 per time unit. With which slope does the curve "
          "leave the third key, and with which does it arrive at the fourth?"))

PREDICT_CONE_READING = prediction(
    "predict_cone_reading", "b", choices=["a", "b", "c"],
    wrong={"a": "With the whole rotation angle, (1 − cos θ)/2 = sin²(θ/2) = q_x² + q_y² + q_z²: off by q_x², "
                "which is not zero once q twists.",
           "c": "The twist about x leaves the bone where it is, but q_y² + q_z² measures how far the bone moves."},
    hint="For a bone along x, cos θ = x · R x = R_00 = 1 − 2(q_y² + q_z²). Which angle is the one between x and R x?")

PREDICT_SWING_OF_HALF_Q = prediction(
    "predict_swing_of_half_q", 90.0, tolerance=0.5,
    wrong={120.0: f"{angle(2 * np.pi / 3)} is the angle of the whole rotation, 2·arccos(w): the swing leaves the "
                  "twist out.",
           60.0: "(1 − cos θs)/2 = q_y² + q_z² = 0.5 gives cos θs = 0."},
    hint="Use the cone formula: (1 − cos θs)/2 = q_y² + q_z² for a bone along x.")


EXERCISES = [  # in notebook order
    PREDICT_CATMULL_OVERSHOOT,
    PREDICT_SWING_OF_HALF_Q,
    PREDICT_CONE_READING,
    QUAT_TO_AXIS_ANGLE,
    SWING_ANGLE,
    TWIST_ANGLE,
    CLAMP_CONE,
    CLAMP_TWIST,
]
