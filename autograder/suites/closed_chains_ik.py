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
from autograder.suites._steps import with_first_steps
from autograder.suites._vary import Vary

ASSIGNMENT = "07_closed_chains_ik"

DEG = np.pi / 180
LENGTHS = [0.5, 0.4, 0.3]

ATAN_HINT = ("Use np.arctan2(y, x), not np.arctan(y / x): atan loses the quadrant, so every target "
             "with x < 0 comes out pointing the opposite way.")


def _cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _pt(p) -> str:
    return "(" + ", ".join(f"{c:.2g}" for c in np.asarray(p, dtype=float)) + ")"


def _turn2(points, angle):
    """2D points ``(..., 2)`` turned about the origin by ``angle``."""
    c, s = np.cos(angle), np.sin(angle)
    return np.asarray(points, dtype=float) @ np.array([[c, -s], [s, c]]).T


# --------------------------------------------------------------------------- two_link_ik


def _two_link_cases(rng):
    def scaled(v, l1, l2, target, small_turn=0.25):
        """The same arm and target, scaled and turned a little about the base (keeping its quadrant)."""
        k, turn = v.scale(0.6, 1.6), v.angle(0.0, -small_turn, small_turn)
        return k * l1, k * l2, _turn2(np.asarray(target, dtype=float) * k, turn)

    v = Vary(rng)
    l1, l2, t = scaled(v, 0.7, 0.5, [-0.6, 0.7])
    yield Case(f"target {_pt(t)}, behind the base (x < 0), elbow up", (l1, l2, t, "up"))
    yield Case("same target, elbow down", (l1, l2, t, "down"))
    v = Vary(rng)
    k = v.scale(0.5, 2.0)
    yield Case(v.name("l1 = l2 = 1, target (1, 1), elbow down: right angle",
                      f"l1 = l2 = {k:.3g}, target ({k:.3g}, {k:.3g}), elbow down: right angle"),
               (k, k, np.array([k, k]), "down"))
    yield Case(v.name("l1 = l2 = 1, target (1, 1), elbow up",
                      f"l1 = l2 = {k:.3g}, target ({k:.3g}, {k:.3g}), elbow up"),
               (k, k, np.array([k, k]), "up"))
    v = Vary(rng)
    yield Case("target below and behind the base", scaled(v, 0.6, 0.5, [-0.4, -0.8]) + ("down",))
    v = Vary(rng)
    l1, l2 = v.uniform(1.0, 0.3, 1.5), v.uniform(0.5, 0.3, 1.5)
    yield Case("fully stretched: |t| = l1 + l2", (l1, l2, (l1 + l2) * _turn2([0.0, 1.0], v.angle(0.0)), "up"))
    v = Vary(rng)
    yield Case("out of reach: stretch towards the target", (1.0, 0.5, v.uniform(np.array([3.0, 4.0]), -5, 5, 2)
                                                            * (1.0 if v.public else 2.0), "up"))
    v = Vary(rng)
    l1, l2 = v.uniform(1.0, 0.8, 1.5), v.uniform(0.5, 0.2, 0.6)
    close = v.uniform(0.3, 0.05, 0.9) * (l1 - l2) / (0.5 if v.public else 1.0)
    yield Case("too close (|t| < l1 - l2): folded towards it",
               (l1, l2, close * _turn2([0.0, 1.0], v.angle(0.0)), "down"))
    v = Vary(rng)
    l1, l2, targets = scaled(v, 0.7, 0.5, np.array([[0.8, 0.2], [-0.3, 0.9], [0.1, -1.0]]), small_turn=np.pi)
    yield Case("batch of 3 targets", (l1, l2, targets, "up"))
    for k in range(5):
        l1, l2 = rng.uniform(0.3, 1.0, size=2)
        r = rng.uniform(abs(l1 - l2) + 0.05, l1 + l2 - 0.05)
        phi = rng.uniform(-np.pi, np.pi)
        yield Case(f"random {k + 1}", (l1, l2, r * np.array([np.cos(phi), np.sin(phi)]),
                                       "up" if k % 2 else "down"))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("batch of 2 targets", (0.7, 0.5, rng.uniform(-0.8, 0.8, size=(2, 2)), "down"))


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
    def body(v):
        """The notebook's body (public seed), or one with other proportions."""
        return list(BODY) if v.public else [float(x) for x in np.array(BODY) * rng.uniform(0.7, 1.4, size=3)]

    v = Vary(rng)
    lengths = body(v)
    hip = np.array([0.16, 0.0]) * (1.0 if v.public else lengths[0] / BODY[0])
    lean = v.angle(0.0, -0.3, 0.3)
    yield Case(v.name("torso upright, hand on the hip (the notebook's body), elbow down",
                      "torso upright, hand on the hip (another body), elbow down"),
               (lengths, np.array([np.pi / 2 + lean, 0.0, 0.0]), hip, "down"))
    v = Vary(rng)
    lean = v.uniform(0.4, 0.2, 0.6) * v.sign()
    yield Case(f"torso leaning by {lean:.2g} rad, elbow up", (body(v), np.array([np.pi / 2 + lean, v.angle(0.3),
                                                                                 v.angle(-0.2)]), hip, "up"))
    v = Vary(rng)
    sway = v.uniform(0.4, 0.2, 0.6)
    frames = np.c_[np.pi / 2 + np.linspace(-sway, sway, 4), np.zeros((4, 2))]
    yield Case("batch of 4 frames (angles (4, 3))", (body(v), frames, hip, "down"))
    v = Vary(rng)
    k = v.scale(0.7, 1.4)
    yield Case("4 links: the first two move, the last two close the loop",
               ([float(k * x) for x in (0.4, 0.3, 0.35, 0.3)], np.array([v.angle(1.2), v.angle(-0.5), 0.0, 0.0]),
                k * _turn2([0.5, 0.2], v.angle(0.0, -0.3, 0.3)), "up"))
    v = Vary(rng)
    k = v.scale(0.7, 1.4)
    yield Case("2 links: the whole chain is solved",
               ([float(k * x) for x in (0.6, 0.5)], v.uniform(np.array([0.3, 0.3]), -np.pi, np.pi, 2),
                k * _turn2([-0.4, 0.7], v.angle(0.0, -0.5, 0.5)), "down"))
    v = Vary(rng)
    lengths = body(v)
    yield Case("anchor out of the last two links' reach: stretched towards it",
               (lengths, np.array([np.pi / 2, 0.0, 0.0]),
                np.array([1.5, 0.0]) * (1.0 if v.public else rng.uniform(1.0, 1.3)), "up"))
    for k in range(3):
        n = int(rng.integers(3, 6))
        L = rng.uniform(0.2, 0.6, size=n)
        a = rng.uniform(-np.pi, np.pi, size=n)
        P = ref.planar_fk(L, a)
        r = rng.uniform(abs(L[-2] - L[-1]) + 0.05, L[-2] + L[-1] - 0.05)
        phi = rng.uniform(-np.pi, np.pi)
        yield Case(f"random {k + 1} ({n} links)", (L, a, P[n - 2] + r * np.array([np.cos(phi), np.sin(phi)]),
                                                   "up" if k % 2 else "down"))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    L = rng.uniform(0.3, 0.6, size=3)
    a = rng.uniform(-np.pi, np.pi, size=(3, 3))
    yield Case("batch of 3 frames of 3 links", (L, a, ref.planar_fk(L, a[0])[1] + np.array([L[1], 0.0]), "up"))


def _close_variant(lengths, angles, anchor, elbow="up", mistake=""):
    L = np.asarray(lengths, dtype=float)
    a = np.array(angles, dtype=float)
    n = L.size
    P = ref.planar_fk(L, a)
    frame = a[..., : n - 2].sum(axis=-1)
    d = np.asarray(anchor, dtype=float) - (0.0 if mistake in ("from the base", "world") else P[..., n - 2, :])
    turn = {"not turned": 0.0, "world": 0.0, "turned the wrong way": frame}.get(mistake, -frame)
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
        Misconception("anchor in world coordinates", "two_link_ik solves an arm whose base is at the origin and whose "
                      "angles are measured from +x; the last two links start at p_{n−2} and hang from the direction "
                      "of link n − 3. Give it the anchor as seen from there: R(−Θ) (a − p_{n−2}).", _cls("world")),
    ),
)


# --------------------------------------------------------------------------- planar_jacobian


def _jacobian_cases(rng):
    v = Vary(rng)
    bent = v.uniform(np.array([30, 45, -60]) * DEG, -2.5, 2.5, 3)
    yield Case(f"bent 3-link arm ({', '.join(f'{np.degrees(a):.3g}°' for a in bent)})",
               (v.uniform(LENGTHS, 0.2, 1.0, 3), bent))
    v = Vary(rng)
    yield Case("straight arm: rank 1", (v.uniform(LENGTHS, 0.2, 1.0, 3), np.array([v.angle(0.0), 0.0, 0.0])))
    v = Vary(rng)
    yield Case("one link at 90°", ([2.0 * v.scale()], np.array([np.pi / 2])))
    v = Vary(rng)
    yield Case("folded 2-link arm", (v.uniform([1.0, 1.0], 0.3, 1.5, 2), np.array([v.angle(0.3), np.pi])))
    yield Case("batch of 4 poses", (LENGTHS, rng.uniform(-np.pi, np.pi, size=(4, 3))))
    for k in range(4):
        n = int(rng.integers(2, 7))
        yield Case(f"random {k + 1} ({n} links)", (rng.uniform(0.1, 1.0, size=n), rng.uniform(-np.pi, np.pi, size=n)))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("batch of 2 poses of 2 links", (rng.uniform(0.1, 1.0, size=2), rng.uniform(-np.pi, np.pi, size=(2, 2))))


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
    def moved(v, pivot, center, radius, phase):
        """The same linkage moved and scaled (its left and right, above and below keep)."""
        shift, k = v.uniform(np.zeros(2), -2, 2, 2), v.scale(0.5, 2.0)
        return (shift + k * np.asarray(pivot, dtype=float), shift + k * np.asarray(center, dtype=float), k * radius,
                phase)

    v = Vary(rng)
    phase = v.angle(60 * DEG, 0.3, 1.3)
    yield Case(f"wheel to the left of the pivot, φ = {np.degrees(phase):.3g}°", moved(v, [0.0, 0.0], [-1.0, 0.2], 0.5,
                                                                                     phase))
    v = Vary(rng)
    yield Case("pin straight right of the pivot, φ = 0", moved(v, [0.0, 0.0], [2.0, 0.0], 1.0, 0.0))
    v = Vary(rng)
    yield Case("φ = 90°", moved(v, [0.0, 0.0], [2.0, 0.0], 1.0, np.pi / 2))
    v = Vary(rng)
    yield Case("pin straight below the pivot", moved(v, [0.0, 1.0], [0.0, -1.0], 0.5, np.pi / 2))
    v = Vary(rng)
    yield Case("pin behind the pivot, φ = 180°", moved(v, [0.0, 0.0], [-2.0, 0.0], 1.0, np.pi))
    v = Vary(rng)
    yield Case("a full turn of phases", moved(v, [-0.5, 0.3], [0.4, -0.1], 0.3, np.linspace(-np.pi, np.pi, 13)))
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
    if mistake == "reversed":
        return np.arctan2(-d[..., 1], -d[..., 0])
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
        Misconception("bar reversed (pivot − pin)", "The bar points from its pivot to the pin: d = w − p. With "
                      "p − w every angle is off by 180°.", _whl("reversed")),
    ),
)


# --------------------------------------------------------------------------- ccd_ik


def _varied_problem(v, lengths, angles, target):
    """An IK problem as it is (public seed), or turned a little about the base and scaled: the start's first
    angle turns with the target, so the target stays in front, behind or out of reach."""
    if v.public:
        return lengths, np.array(angles, dtype=float), np.array(target, dtype=float)
    k, turn = v.scale(0.7, 1.4), v.angle(0.0, -0.3, 0.3)
    angles = np.array(angles, dtype=float)
    angles[0] += turn
    return [float(k * x) for x in lengths], angles, k * _turn2(target, turn)


def _iterative_cases(rng, extra=(), unreachable=True):
    """Cases of both iterative solvers; ``extra`` come after the named ones (varied by :func:`_varied_problem`)."""
    varied = _varied_problem
    v = Vary(rng)
    L, a, t = varied(v, LENGTHS, [0.1, 0.2, 0.3], [0.6, 0.5])
    yield Case(f"3 links, target {_pt(t)}", (L, a, t))
    v = Vary(rng)
    yield Case("target behind the base", varied(v, LENGTHS, [0.1, 0.2, 0.3], [-0.5, -0.6]))
    v = Vary(rng)
    yield Case("from a straight arm", varied(v, LENGTHS, np.zeros(3), [0.3, 0.8]))
    v = Vary(rng)
    yield Case("target near the base", varied(v, LENGTHS, [0.4, 0.4, 0.4], [0.1, 0.05]))
    if unreachable:   # DLS near a stretched arm depends on rounding: only CCD is graded there
        v = Vary(rng)
        yield Case("target out of reach", varied(v, LENGTHS, [0.3, 0.2, 0.1], [-3.0, 4.0]))
    v = Vary(rng)
    L, a, t = varied(v, [0.4, 0.35, 0.3, 0.25, 0.2], np.full(5, 0.2), [-0.4, 0.9])
    yield Case(f"5 links, target {_pt(t)}", (L, a, t))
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
            elif mistake == "arccos":
                nu, nv = np.linalg.norm(u), np.linalg.norm(v)
                step = 0.0 if nu < 1e-12 or nv < 1e-12 else np.arccos(np.clip(u @ v / (nu * nv), -1.0, 1.0))
            else:
                step = np.degrees(np.arctan2(_cross(u, v), u @ v))
            a[i] += step
    return a


def _ccd(mistake):
    return lambda *args, **kw: _ccd_variant(*args, **kw, mistake=mistake)


STEP = {"kind": "step", "start": 1, "count": "iterations"}
"""The iterative solvers' answer: angles reached from the start angles (argument 1), ``iterations`` steps."""


def _ccd_cases(rng):
    v = Vary(rng)
    start = v.uniform(np.array([0.4, 0.4, 0.4]), -1, 1, 3)
    yield from with_first_steps(_iterative_cases(rng, extra=(
        Case("one sweep only (iterations=1): the tip after it",
             (LENGTHS, start, v.uniform(np.array([0.2, 0.7]), -0.7, 0.7, 2)), {"iterations": 1, "tol": 0.0}),
    )), count=3, unit="sweep")


CCD_IK = Exercise(
    name="ccd_ik",
    points=3,
    oracle=ref.ccd_ik,
    cases=_ccd_cases,
    compare=reaches_target(atol=1e-4, answer={**STEP, "unit": "sweep"}),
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
        Misconception("turn angle from arccos (sign lost)", "arccos(â · b̂) is the size of the turn, never its "
                      "direction: every joint turns counter-clockwise, also where the target is clockwise. Take the "
                      "signed angle atan2(a × b, a · b) (a × b = a_x b_y − a_y b_x).", _ccd("arccos")),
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
    transpose = mistake == "transpose"
    for _ in range(iterations):
        e = t - ref.planar_fk(L, a)[-1]
        if np.linalg.norm(e) <= tol:
            break
        if mistake != "no clamp":
            e = e * min(1.0, ref.inverse_kinematics.MAX_STEP * L.sum() / np.linalg.norm(e))
        if mistake == "error reversed":
            e = -e
        J = ref.planar_jacobian(L, a)
        a = a + (J.T @ e if transpose else J.T @ np.linalg.solve(J @ J.T + mu * np.eye(2), e))
    return a


def _dls(mistake):
    return lambda *args, **kw: _dls_variant(*args, **kw, mistake=mistake)


def _dls_cases(rng):
    v = Vary(rng)
    far = v.uniform(np.array([-0.8, -0.6]), -0.9, -0.6, 2)
    strong = _varied_problem(Vary(rng), LENGTHS, [0.1, 0.2, 0.3], [0.2, 0.9])
    v3 = Vary(rng)
    straight = _varied_problem(v3, LENGTHS, np.full(3, 1e-3), [1.15, 0.1])
    yield from with_first_steps(_iterative_cases(rng, unreachable=False, extra=(
        Case("strong damping 0.3", strong, {"damping": 0.3}),
        Case(f"3 steps from a nearly straight arm to {_pt(straight[2]) if not v3.public else '(1.15, 0.1)'}: "
             "the tip after them", straight, {"iterations": 3, "tol": 0.0}),
        Case(v.name("2 steps towards a far target (-0.8, -0.6): the error is clamped",
                    f"2 steps towards a far target {_pt(far)}: the error is clamped"),
             (LENGTHS, np.array([0.1, 0.2, 0.3]), far), {"iterations": 2, "tol": 0.0}),
    )), count=3)


DLS_IK = Exercise(
    name="dls_ik",
    allowed_reference=("planar_jacobian",),
    points=2,
    oracle=textbook_dls_ik,
    cases=_dls_cases,
    compare=reaches_target(atol=1e-4, answer=STEP),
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
        Misconception("Jacobian-transpose step (Jᵀe)", "Δθ = Jᵀ e is the Jacobian-transpose method: it points "
                      "downhill but its length is not the least-squares one. The damped step solves "
                      "(J Jᵀ + λ² I) y = e first: Δθ = Jᵀ · np.linalg.solve(J Jᵀ + λ² I, e).", _dls("transpose")),
    ),
)


PREDICT_DLS_UNREACHABLE = prediction(
    "predict_dls_unreachable", "b", choices=["a", "b", "c"],
    wrong={"a": "The target is out of reach, so the error never vanishes; near a straight arm the textbook step "
                "|e|/(2λ) is large. Run the next cell.",
           "c": "The damping λ = 0.01 > 0 keeps J Jᵀ + λ²I invertible: solve never fails."},
    hint="What is the error at the best pose? What is the step's size when the arm is almost straight?")


EXERCISES = [ARM_ANGLE_ON_WHEEL, TWO_LINK_IK, CLOSE_CHAIN, PLANAR_JACOBIAN, CCD_IK, DLS_IK, PREDICT_DLS_UNREACHABLE]
