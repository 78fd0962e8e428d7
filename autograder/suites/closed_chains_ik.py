"""Suite of notebook 07 (closed chains and inverse kinematics).

IK answers are judged by where they put the arm, not by the angles: the two
link answers by every joint position (so ``θ`` and ``θ + 2π`` are equal), the
iterative solvers by the tip they reach (any correct sweep may take another
path, but it must get at least as close to the target as the reference).
Named edge cases come first (the notebook's example, both elbows, stretched,
folded, targets behind the base, a straight start), then seeded random cases.
Each misconception is a wrong variant that fails on some public case.
"""

from __future__ import annotations

import numpy as np

import artanim_ref as ref
from autograder.exercise import Case, Exercise, Misconception, prediction
from autograder.hints import DEGREES_HINT
from autograder.student.compare import allclose, reaches_target, same_angle_on_circle, same_points_via

ASSIGNMENT = "07_closed_chains_ik"

DEG = np.pi / 180
LENGTHS = [0.5, 0.4, 0.3]

ATAN_HINT = ("Use np.arctan2(y, x), not np.arctan(y / x): atan loses the quadrant, so every target "
             "with x < 0 comes out pointing the opposite way.")


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


# --------------------------------------------------------------------------- two_link_ik


def _two_link_cases(rng):
    yield Case("target (-0.6, 0.7), behind the base (x < 0), elbow up", (0.7, 0.5, np.array([-0.6, 0.7]), "up"))
    yield Case("same target, elbow down", (0.7, 0.5, np.array([-0.6, 0.7]), "down"))
    yield Case("l1 = l2 = 1, target (1, 1), elbow down: right angle", (1.0, 1.0, np.array([1.0, 1.0]), "down"))
    yield Case("l1 = l2 = 1, target (1, 1), elbow up", (1.0, 1.0, np.array([1.0, 1.0]), "up"))
    yield Case("target below and behind the base", (0.6, 0.5, np.array([-0.4, -0.8]), "down"))
    yield Case("fully stretched: |t| = l1 + l2", (1.0, 0.5, np.array([0.0, 1.5]), "up"))
    yield Case("out of reach: stretch towards the target", (1.0, 0.5, np.array([3.0, 4.0]), "up"))
    yield Case("too close (|t| < l1 - l2): folded towards it", (1.0, 0.5, np.array([0.0, 0.3]), "down"))
    yield Case("batch of 3 targets", (0.7, 0.5, np.array([[0.8, 0.2], [-0.3, 0.9], [0.1, -1.0]]), "up"))
    for k in range(5):
        l1, l2 = rng.uniform(0.3, 1.0, size=2)
        r = rng.uniform(abs(l1 - l2) + 0.05, l1 + l2 - 0.05)
        phi = rng.uniform(-np.pi, np.pi)
        yield Case(f"random {k + 1}", (l1, l2, r * np.array([np.cos(phi), np.sin(phi)]),
                                       "up" if k % 2 else "down"))


def _two_link_variant(l1, l2, target, elbow, mistake):
    t = np.asarray(target, dtype=float)
    d2 = (t ** 2).sum(-1)
    c = (d2 - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    if mistake == "interior angle":
        c = -c
    theta2 = np.arccos(np.clip(c, -1, 1)) * (1.0 if elbow == "down" else -1.0)
    if mistake == "elbows swapped":
        theta2 = -theta2
    with np.errstate(divide="ignore", invalid="ignore"):
        aim = (np.arctan(t[..., 1] / t[..., 0]) if mistake == "atan"
               else np.arctan2(t[..., 1], t[..., 0]))
    theta1 = aim - np.arctan2(l2 * np.sin(theta2), l1 + l2 * np.cos(theta2))
    out = np.stack(np.broadcast_arrays(theta1, theta2), -1)
    return np.degrees(out) if mistake == "degrees" else out


TWO_LINK_IK = Exercise(
    name="two_link_ik",
    points=3,
    oracle=ref.two_link_ik,
    cases=_two_link_cases,
    compare=same_points_via("planar_arm", lengths=[0, 1], atol=1e-9),
    hint=("cos θ2 = (d² − l1² − l2²) / (2 l1 l2), clipped to [−1, 1], θ2 = ∓arccos (up: θ2 ≤ 0); then "
          "θ1 = atan2(t_y, t_x) − atan2(l2 sin θ2, l1 + l2 cos θ2)."),
    misconceptions=(
        Misconception("atan instead of atan2", ATAN_HINT, lambda a, b, t, e: _two_link_variant(a, b, t, e, "atan")),
        Misconception("law of cosines for the interior angle",
                      "The law of cosines gives the triangle's interior angle at the elbow, "
                      "cos γ = (l1² + l2² − d²) / (2 l1 l2); the joint angle is θ2 = π − γ, "
                      "so cos θ2 = (d² − l1² − l2²) / (2 l1 l2).",
                      lambda a, b, t, e: _two_link_variant(a, b, t, e, "interior angle")),
        Misconception("elbows swapped", "Elbow 'up' (left of the line base → target) has θ2 ≤ 0; "
                      "'down' has θ2 ≥ 0.", lambda a, b, t, e: _two_link_variant(a, b, t, e, "elbows swapped")),
        Misconception("degrees for radians", DEGREES_HINT, lambda a, b, t, e: _two_link_variant(a, b, t, e, "degrees")),
    ),
)


# --------------------------------------------------------------------------- close_chain


BODY = [0.5, 0.33, 0.3]


def _close_cases(rng):
    hip = np.array([0.16, 0.0])
    yield Case("torso upright, hand on the hip (the notebook's body), elbow down",
               (BODY, np.array([np.pi / 2, 0.0, 0.0]), hip, "down"))
    yield Case("torso leaning by 0.4 rad, elbow up", (BODY, np.array([np.pi / 2 + 0.4, 0.3, -0.2]), hip, "up"))
    frames = np.c_[np.pi / 2 + np.linspace(-0.4, 0.4, 4), np.zeros((4, 2))]
    yield Case("batch of 4 frames (angles (4, 3))", (BODY, frames, hip, "down"))
    yield Case("4 links: the first two move, the last two close the loop",
               ([0.4, 0.3, 0.35, 0.3], np.array([1.2, -0.5, 0.0, 0.0]), np.array([0.5, 0.2]), "up"))
    yield Case("2 links: the whole chain is solved", ([0.6, 0.5], np.array([0.3, 0.3]), np.array([-0.4, 0.7]), "down"))
    yield Case("anchor out of the last two links' reach: stretched towards it",
               (BODY, np.array([np.pi / 2, 0.0, 0.0]), np.array([1.5, 0.0]), "up"))
    for k in range(3):
        n = int(rng.integers(3, 6))
        L = rng.uniform(0.2, 0.6, size=n)
        a = rng.uniform(-np.pi, np.pi, size=n)
        P = ref.planar_fk(L, a)
        r = rng.uniform(abs(L[-2] - L[-1]) + 0.05, L[-2] + L[-1] - 0.05)
        phi = rng.uniform(-np.pi, np.pi)
        yield Case(f"random {k + 1} ({n} links)", (L, a, P[n - 2] + r * np.array([np.cos(phi), np.sin(phi)]),
                                                   "up" if k % 2 else "down"))


def _close_variant(lengths, angles, anchor, elbow="up", mistake=""):
    L = np.asarray(lengths, dtype=float)
    a = np.array(angles, dtype=float)
    n = L.size
    P = ref.planar_fk(L, a)
    frame = a[..., : n - 2].sum(axis=-1)
    d = np.asarray(anchor, dtype=float) - (0.0 if mistake == "from the base" else P[..., n - 2, :])
    turn = {"not turned": 0.0, "turned the wrong way": frame}.get(mistake, -frame)
    c, s = np.cos(turn), np.sin(turn)
    local = np.stack([c * d[..., 0] - s * d[..., 1], s * d[..., 0] + c * d[..., 1]], axis=-1)
    out = np.broadcast_to(a, np.broadcast_shapes(a.shape, local.shape[:-1] + (n,))).copy()
    out[..., n - 2:] = ref.two_link_ik(L[n - 2], L[n - 1], local, elbow)
    return out


def _cls(mistake):
    return lambda *args, **kw: _close_variant(*args, **kw, mistake=mistake)


CLOSE_CHAIN = Exercise(
    name="close_chain",
    # the notebook re-solves the last two links "with two_link_ik"; its solution calls the reference
    allowed_reference=("two_link_ik",),
    points=3,
    oracle=ref.close_chain,
    cases=_close_cases,
    compare=same_points_via("planar_arm", lengths=0, atol=1e-9),
    hint=("The sub-problem starts at joint n − 2, at p_{n−2} = planar_fk(lengths, angles)[..., n − 2, :]. Its θ is "
          "measured from the direction of link n − 3, Θ = θ_0 + … + θ_{n−3} (0 for two links). So solve "
          "two_link_ik(l_{n−2}, l_{n−1}, R(−Θ) (a − p_{n−2}), elbow) and put the two angles at the end."),
    misconceptions=(
        Misconception("anchor not turned into the joint's frame",
                      "two_link_ik measures θ from its first link's parent direction, the direction of link n − 3 "
                      "at angle Θ = θ_0 + … + θ_{n−3}: turn a − p_{n−2} by −Θ first.", _cls("not turned")),
        Misconception("anchor turned the wrong way", "Into the joint's frame is a turn by −Θ (the inverse of the "
                      "frame's rotation), not +Θ.", _cls("turned the wrong way")),
        Misconception("anchor taken from the base", "The last two links start at joint n − 2, not at the base: "
                      "subtract p_{n−2} from the anchor.", _cls("from the base")),
    ),
)


# --------------------------------------------------------------------------- planar_jacobian


def _jacobian_cases(rng):
    yield Case("bent 3-link arm (30°, 45°, -60°)", (LENGTHS, np.array([30, 45, -60]) * DEG))
    yield Case("straight arm: rank 1", (LENGTHS, np.zeros(3)))
    yield Case("one link at 90°", ([2.0], np.array([np.pi / 2])))
    yield Case("folded 2-link arm", ([1.0, 1.0], np.array([0.3, np.pi])))
    yield Case("batch of 4 poses", (LENGTHS, rng.uniform(-np.pi, np.pi, size=(4, 3))))
    for k in range(4):
        n = int(rng.integers(2, 7))
        yield Case(f"random {k + 1} ({n} links)", (rng.uniform(0.1, 1.0, size=n), rng.uniform(-np.pi, np.pi, size=n)))


def _jacobian_variant(lengths, angles, mistake):
    L = np.asarray(lengths, dtype=float)
    a = np.asarray(angles, dtype=float)
    theta = a if mistake == "relative angles" else np.cumsum(a, axis=-1)
    cols = L * np.stack([-np.sin(theta), np.cos(theta)], axis=-2)          # (..., 2, n): link k alone
    if mistake != "own link only":
        cols = np.flip(np.cumsum(np.flip(cols, -1), axis=-1), -1)          # sum over k >= i
    if mistake == "columns reversed":
        cols = np.flip(cols, -1)
    if mistake == "turned the wrong way":
        cols = -cols
    return cols


def _jac(mistake):
    return lambda lengths, angles: _jacobian_variant(lengths, angles, mistake)


PLANAR_JACOBIAN = Exercise(
    name="planar_jacobian",
    points=2,
    oracle=ref.planar_jacobian,
    cases=_jacobian_cases,
    compare=allclose(atol=1e-9),
    hint=("Turning joint i by δ swings the tip about p_i: the tip moves by δ · ẑ × (p_tip − p_i), and "
          "ẑ × (x, y) = (−y, x). So column i is (−(p_tip − p_i)_y, (p_tip − p_i)_x) "
          "= Σ_{k ≥ i} l_k (−sin Θ_k, cos Θ_k), "
          "with Θ_k = θ_0 + … + θ_k."),
    misconceptions=(
        Misconception("relative angles", "Link k points at the cumulative angle Θ_k = θ_0 + … + θ_k, "
                      "not at its own θ_k.", _jac("relative angles")),
        Misconception("own link only", "Turning joint i moves every link beyond it: column i is "
                      "ẑ × (p_tip − p_i), a sum over links k ≥ i, not link i alone.", _jac("own link only")),
        Misconception("columns reversed", "Column i belongs to joint i, base first: the base joint's column "
                      "is the longest lever (tip − base).", _jac("columns reversed")),
        Misconception("turned the wrong way", "A counter-clockwise turn moves the tip along ẑ × r = (−r_y, r_x), "
                      "not (r_y, −r_x).", _jac("turned the wrong way")),
    ),
)


# --------------------------------------------------------------------------- arm_angle_on_wheel


def _wheel_cases(rng):
    yield Case("wheel to the left of the pivot, φ = 60°", (np.array([0.0, 0.0]), np.array([-1.0, 0.2]), 0.5, 60 * DEG))
    yield Case("pin straight right of the pivot, φ = 0", (np.array([0.0, 0.0]), np.array([2.0, 0.0]), 1.0, 0.0))
    yield Case("φ = 90°", (np.array([0.0, 0.0]), np.array([2.0, 0.0]), 1.0, np.pi / 2))
    yield Case("pin straight below the pivot", (np.array([0.0, 1.0]), np.array([0.0, -1.0]), 0.5, np.pi / 2))
    yield Case("pin behind the pivot, φ = 180°", (np.array([0.0, 0.0]), np.array([-2.0, 0.0]), 1.0, np.pi))
    yield Case("a full turn of phases", (np.array([-0.5, 0.3]), np.array([0.4, -0.1]), 0.3,
                                         np.linspace(-np.pi, np.pi, 13)))
    for k in range(4):
        c = rng.uniform(-1, 1, size=2)
        pivot = c + rng.uniform(0.8, 1.5) * np.array([np.cos(a := rng.uniform(-np.pi, np.pi)), np.sin(a)])
        yield Case(f"random {k + 1}", (pivot, c, float(rng.uniform(0.2, 0.6)), float(rng.uniform(-np.pi, np.pi))))


def _wheel_variant(pivot, center, radius, phase, mistake):
    w = ref.wheel_pin(center, radius, phase)
    d = w - np.asarray(pivot, dtype=float)
    if mistake == "atan":
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.arctan(d[..., 1] / d[..., 0])
    if mistake == "from the centre":
        return np.asarray(phase, dtype=float) + 0.0
    if mistake == "swapped":
        return np.arctan2(d[..., 0], d[..., 1])
    return np.degrees(np.arctan2(d[..., 1], d[..., 0]))


def _whl(mistake):
    return lambda p, c, r, phi: _wheel_variant(p, c, r, phi, mistake)


ARM_ANGLE_ON_WHEEL = Exercise(
    name="arm_angle_on_wheel",
    points=2,
    oracle=ref.arm_angle_on_wheel,
    cases=_wheel_cases,
    compare=same_angle_on_circle(atol=1e-9),
    hint=("The bar points from the pivot p at the pin w = c + r (cos φ, sin φ): "
          "α = atan2(w_y − p_y, w_x − p_x). atan2 (not atan of the ratio) keeps the quadrant."),
    misconceptions=(
        Misconception("atan instead of atan2", ATAN_HINT, _whl("atan")),
        Misconception("angle seen from the wheel's centre", "The arm turns about its pivot: aim from the pivot "
                      "at the pin, atan2(w_y − p_y, w_x − p_x); φ is the angle seen from the wheel's centre.",
                      _whl("from the centre")),
        Misconception("atan2 arguments swapped", "np.arctan2 takes (y, x), in that order.", _whl("swapped")),
        Misconception("degrees for radians", DEGREES_HINT, _whl("degrees")),
    ),
)


# --------------------------------------------------------------------------- ccd_ik


def _iterative_cases(rng, extra=(), unreachable=True):
    """Cases of both iterative solvers; ``extra`` come after the named ones."""
    yield Case("3 links, target (0.6, 0.5)", (LENGTHS, np.array([0.1, 0.2, 0.3]), np.array([0.6, 0.5])))
    yield Case("target behind the base", (LENGTHS, np.array([0.1, 0.2, 0.3]), np.array([-0.5, -0.6])))
    yield Case("from a straight arm", (LENGTHS, np.zeros(3), np.array([0.3, 0.8])))
    yield Case("target near the base", (LENGTHS, np.array([0.4, 0.4, 0.4]), np.array([0.1, 0.05])))
    if unreachable:   # DLS near a stretched arm depends on rounding: only CCD is graded there
        yield Case("target out of reach", (LENGTHS, np.array([0.3, 0.2, 0.1]), np.array([-3.0, 4.0])))
    yield Case("5 links, target (-0.4, 0.9)", ([0.4, 0.35, 0.3, 0.25, 0.2], np.full(5, 0.2),
                                               np.array([-0.4, 0.9])))
    yield from extra
    for k in range(4):
        n = int(rng.integers(2, 6))
        L = rng.uniform(0.2, 0.6, size=n)
        r_min, r_max = ref.reach_annulus(L)
        r, phi = rng.uniform(r_min + 0.05, 0.9 * r_max), rng.uniform(-np.pi, np.pi)
        yield Case(f"random {k + 1} ({n} links)", (L, rng.uniform(-1, 1, size=n), r * np.array([np.cos(phi),
                                                                                             np.sin(phi)])))


def _ccd_variant(lengths, angles, target, iterations=100, tol=1e-6, mistake=""):
    L = np.asarray(lengths, dtype=float)
    a = np.array(angles, dtype=float)
    t = np.asarray(target, dtype=float)
    for _ in range(iterations):
        if np.linalg.norm(ref.planar_fk(L, a)[-1] - t) <= tol:
            break
        for i in range(L.size - 1, -1, -1):
            if mistake != "stale positions" or i == L.size - 1:
                P = ref.planar_fk(L, a)
            u, v = P[-1] - P[i], t - P[i]
            if mistake == "atan":
                with np.errstate(divide="ignore", invalid="ignore"):
                    step = np.arctan(_cross(u, v) / (u @ v))
                step = 0.0 if not np.isfinite(step) else step
            elif mistake == "cross order":
                step = np.arctan2(_cross(v, u), u @ v)
            elif mistake == "stale positions":
                step = np.arctan2(_cross(u, v), u @ v)
            else:
                step = np.degrees(np.arctan2(_cross(u, v), u @ v))
            a[i] += step
    return a


def _ccd(mistake):
    return lambda *args, **kw: _ccd_variant(*args, **kw, mistake=mistake)


def _ccd_cases(rng):
    yield from _iterative_cases(rng, extra=(
        Case("one sweep only (iterations=1): the tip after it",
             (LENGTHS, np.array([0.4, 0.4, 0.4]), np.array([0.2, 0.7])), {"iterations": 1, "tol": 0.0}),
    ))


CCD_IK = Exercise(
    name="ccd_ik",
    points=3,
    oracle=ref.ccd_ik,
    cases=_ccd_cases,
    compare=reaches_target(atol=1e-4),
    misconceptions=(
        Misconception("atan instead of atan2", "Turn each joint by atan2(a × b, a · b): atan of the ratio "
                      "cannot turn more than 90°, and it is happy with the tip pointing away from the target.",
                      _ccd("atan")),
        Misconception("cross product order", "The turn from a = tip − p_i to b = target − p_i is "
                      "atan2(a_x b_y − a_y b_x, a · b); with b × a every joint turns away from the target.",
                      _ccd("cross order")),
        Misconception("joint positions not recomputed after each turn",
                      "After joint i turns, every joint beyond it and the tip have moved: recompute the positions "
                      "(planar_fk) before turning joint i − 1, or each turn aims with a stale tip.",
                      _ccd("stale positions")),
        Misconception("degrees for radians", DEGREES_HINT, _ccd("degrees")),
    ),
)


# --------------------------------------------------------------------------- dls_ik


def textbook_dls_ik(lengths, angles, target, damping=0.05, iterations=100, tol=1e-6):
    """The exercise's step, μ = λ² (``ref.dls_ik`` with ``settle=False``)."""
    return ref.dls_ik(lengths, angles, target, damping, iterations, tol, settle=False)


textbook_dls_ik.__name__ = textbook_dls_ik.__qualname__ = "dls_ik"


def _dls_variant(lengths, angles, target, damping=0.05, iterations=100, tol=1e-6, mistake=""):
    L = np.asarray(lengths, dtype=float)
    a = np.array(angles, dtype=float)
    t = np.asarray(target, dtype=float)
    mu = {"no damping": 0.0, "lambda": damping}.get(mistake, damping ** 2)
    for _ in range(iterations):
        e = t - ref.planar_fk(L, a)[-1]
        if np.linalg.norm(e) <= tol:
            break
        if mistake != "no clamp":
            e = e * min(1.0, ref.inverse_kinematics.MAX_STEP * L.sum() / np.linalg.norm(e))
        if mistake == "error reversed":
            e = -e
        J = ref.planar_jacobian(L, a)
        a = a + J.T @ np.linalg.solve(J @ J.T + mu * np.eye(2), e)
    return a


def _dls(mistake):
    return lambda *args, **kw: _dls_variant(*args, **kw, mistake=mistake)


def _dls_cases(rng):
    yield from _iterative_cases(rng, unreachable=False, extra=(
        Case("strong damping 0.3", (LENGTHS, np.array([0.1, 0.2, 0.3]), np.array([0.2, 0.9])), {"damping": 0.3}),
        Case("3 steps from a nearly straight arm to (1.15, 0.1): the tip after them",
             (LENGTHS, np.full(3, 1e-3), np.array([1.15, 0.1])), {"iterations": 3, "tol": 0.0}),
        Case("2 steps towards a far target (-0.8, -0.6): the error is clamped",
             (LENGTHS, np.array([0.1, 0.2, 0.3]), np.array([-0.8, -0.6])), {"iterations": 2, "tol": 0.0}),
    ))


DLS_IK = Exercise(
    name="dls_ik",
    allowed_reference=("planar_jacobian",),
    points=2,
    oracle=textbook_dls_ik,
    cases=_dls_cases,
    compare=reaches_target(atol=1e-4),
    hint=("Set the gradient of |J Δθ − e|² + λ²|Δθ|² to zero: (JᵀJ + λ²I) Δθ = Jᵀe. The identity "
          "(JᵀJ + λ²I)⁻¹Jᵀ = Jᵀ(JJᵀ + λ²I)⁻¹ turns it into a 2×2 system: "
          "Δθ = Jᵀ · np.linalg.solve(J Jᵀ + λ² I, e). Shorten e first: e ← e · min(1, 0.2 Σl / |e|)."),
    misconceptions=(
        Misconception("error reversed", "The error is e = target − tip; with tip − target every step "
                      "walks away from the target.", _dls("error reversed")),
        Misconception("no damping", "Without λ²I the step is J⁺e: near a straight arm JJᵀ is almost singular and "
                      "the step huge (at a straight arm np.linalg.solve raises LinAlgError). Add λ² I to J Jᵀ.",
                      _dls("no damping")),
        Misconception("λ instead of λ²", "The penalty is λ²|Δθ|², so the matrix is J Jᵀ + λ² I: with λ I the "
                      "damping is 20 times too strong for λ = 0.05.", _dls("lambda")),
        Misconception("error not clamped", "Shorten the error before the step, e ← e · min(1, 0.2 Σl / |e|): the "
                      "linearisation only holds for small moves, and a far target asks for a huge one.",
                      _dls("no clamp")),
    ),
)


PREDICT_DLS_UNREACHABLE = prediction(
    "predict_dls_unreachable", "b", choices=["a", "b", "c"],
    wrong={"a": "The target is out of reach, so the error never vanishes; near a straight arm the textbook step "
                "|e|/(2λ) is large. Run the next cell.",
           "c": "The damping λ = 0.01 > 0 keeps J Jᵀ + λ²I invertible: solve never fails."},
    hint="What is the error at the best pose? What is the step's size when the arm is almost straight?")


EXERCISES = [ARM_ANGLE_ON_WHEEL, TWO_LINK_IK, CLOSE_CHAIN, PLANAR_JACOBIAN, CCD_IK, DLS_IK, PREDICT_DLS_UNREACHABLE]
