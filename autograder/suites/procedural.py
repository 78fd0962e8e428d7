"""Suite of notebook 06 (procedural animation: the clock and the walking bug).

Each exercise starts with a case that exposes the common mistakes (a time
such as 3:25:40 where every hand is off its 12 o'clock position, a bent
leg, a phase inside a swing), then named edge cases (12:00, the hours on the
quarter, hands that coincide, negative and very large times, straight and
folded legs, the switch between stance and swing, batches), then seeded
random cases. Clock angles are compared as rotations about z, so angles that
differ by whole turns are equal.
"""

from __future__ import annotations

import numpy as np

from artanim_ref.procedural import (
    BUG_HIPS,
    BUG_KNEE_SIGN,
    BUG_LEG_LENGTHS,
    BUG_REST_YAW,
    bug_leg_angles,
    bug_leg_points,
    clock_angles,
    clock_hand_tips,
    draw_bug,
)
from artanim_ref.rotations import rot_z
from artanim_ref.skeleton import MatrixStack
from artanim_ref.transforms import make_transform, transform_points, translation
from autograder.exercise import Case, Exercise, Misconception, prediction
from autograder.student.compare import allclose, each, same_rotation_via
from autograder.suites._vary import Vary

ASSIGNMENT = "06_procedural"

TAU = 2 * np.pi
HOUR, MINUTE = 3600.0, 60.0

CLOCKWISE_HINT = ("Clock hands turn clockwise, which is a negative angle about z (the axis towards the viewer "
                  "in a right-handed frame): θs = -2π s/60, θm = -2π m/60, θh = -2π h/12.")
HOURS_ONLY_HINT = ("The hour hand moves between the hours: use the fractional h = m/60 = s/3600, not the "
                   "whole hour, or the hand jumps once an hour.")
MINUTES_ONLY_HINT = "The minute hand moves between the minutes: use m = s/60 as it is, not the whole minute."
DEGREES_HINT = ("Angles are in radians everywhere in the API (glRotatef takes degrees, rot_z takes radians): "
                "do not convert with np.degrees or np.radians.")


def _time(h=0.0, m=0.0, s=0.0):
    return float(h * HOUR + m * MINUTE + s)


def _clock_text(seconds: float) -> str:
    """``h:mm:ss`` of a clock reading (12-hour dial, 12 for 0)."""
    s = float(seconds) % (12 * HOUR)
    h, rest = divmod(s, HOUR)
    m, sec = divmod(rest, MINUTE)
    whole = abs(sec - round(sec)) < 1e-9
    return f"{int(h) or 12}:{int(m):02d}:" + (f"{int(round(sec)):02d}" if whole else f"{sec:05.2f}")


def _clock_times(rng):
    def later(v):
        """0 (public seed), or a random whole number of half-days: the same clock reading, another input."""
        return 0 if v.public else int(rng.integers(1, 61))

    def days(k: int) -> str:
        return "" if not k else f", {k} half-days later"

    v = Vary(rng)
    t = _time(3, 25, 40) if v.public else _time(rng.integers(1, 12), rng.integers(1, 60), rng.integers(1, 60))
    yield Case(v.name("3:25:40", f"{_clock_text(t)}: every hand off the hour marks"), (t,))
    v = Vary(rng)
    k = later(v)
    yield Case(v.name("12:00:00 (s = 0): every hand up", f"12:00:00 after {k} half-days (s = {k * 12 * HOUR:g}): "
                                                        "every hand up"), (k * 12 * HOUR,))
    v = Vary(rng)
    hour, k = v.choice(3, [1, 2, 4, 5, 7, 8, 10, 11]), later(v)
    yield Case(v.name("3:00: minute hand up, hour hand right", f"{hour}:00: minute hand up, hour hand on the {hour}"
                                                              f"{days(k)}"), (_time(hour) + k * 12 * HOUR,))
    v = Vary(rng)
    k = later(v)
    yield Case(f"6:00{days(k)}", (_time(6) + k * 12 * HOUR,))
    v = Vary(rng)
    t = _time(9, 45, 20) if v.public else float(rng.uniform(0, 12 * HOUR))
    yield Case(_clock_text(t), (t,))
    v = Vary(rng)
    hour, k = v.choice(2, [1, 3, 4, 5, 7, 8, 9, 10, 11]), later(v)
    yield Case(f"{hour}:30: hour hand half-way between {hour} and {hour % 12 + 1}{days(k)}",
               (_time(hour, 30) + k * 12 * HOUR,))
    v = Vary(rng)
    meeting, k = v.choice(1, list(range(1, 11))), later(v)
    yield Case(f"{_clock_text(meeting * 12 * HOUR / 11)}: minute and hour hands coincide{days(k)}",
               (meeting * 12 * HOUR / 11 + k * 12 * HOUR,))
    v = Vary(rng)
    t = 12.5 if v.public else float(np.round(rng.uniform(0, HOUR), 2))
    yield Case(v.name("fractional seconds 0:00:12.5", f"fractional seconds {_clock_text(t)}"), (t,))
    v = Vary(rng)
    start = 0.0 if v.public else float(rng.uniform(0, 12 * HOUR))
    yield Case(v.name("12 hours later (s = 43200)", f"12 hours after {_clock_text(start)}"), (start + 12 * HOUR,))
    v = Vary(rng)
    before = 30.0 if v.public else float(np.round(rng.uniform(1, HOUR), 1))
    yield Case(v.name("before noon: s = -30 (11:59:30)", f"before noon: s = {-before:g} ({_clock_text(-before)})"),
               (-before,))
    v = Vary(rng)
    week = 7 * 24 * HOUR + 17.0 if v.public else float(rng.integers(8, 31) * 24 * HOUR + rng.uniform(0, 24 * HOUR))
    yield Case(v.name("a week of seconds", f"{int(week // (24 * HOUR))} days of seconds"), (week,))
    yield Case("batch of times, shape (2, 3)", (rng.uniform(0, 12 * HOUR, size=(2, 3)),))
    for k in range(4):
        yield Case(f"random time {k + 1}", (float(rng.uniform(0, 12 * HOUR)),))


# --------------------------------------------------------------------------- clock_angles


def _angles_wrong(seconds, whole_minutes=False, whole_hours=False):
    s = np.asarray(seconds, dtype=float)
    m = s / 60.0
    h = m / 60.0
    if whole_minutes:
        m = np.floor(m)
    if whole_hours:
        h = np.floor(h)
    return -TAU * np.stack([s / 60.0, m / 60.0, h / 12.0], axis=-1)


CLOCK_ANGLES = Exercise(
    name="clock_angles",
    hint=("A hand that turns once per period T, clockwise, from 12 o'clock at s = 0 has θ = −2π s / T: "
          "T = 60 s, 3600 s and 43200 s. With m = s/60 and h = m/60 (fractional): "
          "θs = −2π s/60, θm = −2π m/60, θh = −2π h/12."),
    points=2,
    oracle=clock_angles,
    cases=_clock_times,
    compare=same_rotation_via("planar_rotation", atol=1e-9),
    misconceptions=(
        Misconception("counterclockwise", CLOCKWISE_HINT, lambda s: -clock_angles(s)),
        Misconception("hour hand from whole hours", HOURS_ONLY_HINT, lambda s: _angles_wrong(s, whole_hours=True)),
        Misconception("minute hand from whole minutes", MINUTES_ONLY_HINT,
                      lambda s: _angles_wrong(s, whole_minutes=True)),
        Misconception("degrees for radians", DEGREES_HINT, lambda s: np.degrees(clock_angles(s))),
    ),
)


# --------------------------------------------------------------------------- clock_hand_tips


def _tips_cases(rng):
    for case in _clock_times(rng):
        v = Vary(rng)
        lengths = v.uniform([0.9, 0.75, 0.5], 0.2, 1.2, 3)
        yield Case(case.name, (case.args[0], lengths))
        if case.name.startswith("3:00") or (not v.public and ":00: minute hand up" in case.name):
            yield Case("3:00 with unit hands" if v.public else f"{case.name.split(':')[0]}:00 with unit hands",
                       (case.args[0], [1.0, 1.0, 1.0]))
            yield Case(v.name("3:00, lengths (1, 2, 3)", f"{case.name.split(':')[0]}:00, lengths (1, 2, 3)"),
                       (case.args[0], [1.0, 2.0, 3.0]))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("batch of 3 times", (rng.uniform(0, 12 * HOUR, size=3), rng.uniform(0.2, 1.2, size=3)))


def _tips_from(theta, lengths, start):
    lengths = np.asarray(lengths, dtype=float)
    R = rot_z(theta)
    return lengths[..., None] * (R[..., :2, 0] if start == "x" else R[..., :2, 1])


CLOCK_HAND_TIPS = Exercise(
    name="clock_hand_tips",
    allowed_reference=("clock_angles",),
    points=2,
    oracle=clock_hand_tips,
    cases=_tips_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("hands start at 3 o'clock", "12 o'clock is +y: turn the hand (0, ℓ, 0) by R_z(θ); "
                      "(ℓ cos θ, ℓ sin θ) starts the hands at 3 o'clock (+x).",
                      lambda s, lengths: _tips_from(clock_angles(s), lengths, "x")),
        Misconception("counterclockwise", "Your hands turn counterclockwise: the tip is R_z(θ) @ (0, ℓ, 0) with "
                      "the clockwise (negative) θ of clock_angles. A positive angle turns them the other way, and so "
                      "does the hand multiplied from the left, (0, ℓ, 0) @ R_z(θ), which is R_z(θ)ᵀ v, the turn by -θ.",
                      lambda s, lengths: _tips_from(-clock_angles(s), lengths, "y")),
        Misconception("hour hand from whole hours", HOURS_ONLY_HINT,
                      lambda s, lengths: _tips_from(_angles_wrong(s, whole_hours=True), lengths, "y")),
        Misconception("x and y swapped", "The tip is ℓ (-sin θ, cos θ): x first, then y.",
                      lambda s, lengths: clock_hand_tips(s, lengths)[..., ::-1]),
    ),
)


# --------------------------------------------------------------------------- bug_leg_points


DEG = np.pi / 180


def _leg_cases(rng):
    def lengths(v):
        return v.uniform([0.4, 0.45], 0.2, 1.0, 2)

    v = Vary(rng)
    t1, t2 = v.angle(60 * DEG, 0.3, 2.8), v.angle(-45 * DEG, -2.8, -0.3)
    yield Case(f"bent leg θ1 = {np.degrees(t1):.3g}°, θ2 = {np.degrees(t2):.3g}°", (t1, t2, lengths(v)))
    v = Vary(rng)
    yield Case("straight along x", (0.0, 0.0, lengths(v)))
    v = Vary(rng)
    yield Case("θ1 = 90°, θ2 = 90°", (np.pi / 2, np.pi / 2, v.uniform([1.0, 2.0], 0.2, 2.0, 2)))
    v = Vary(rng)
    yield Case("knee only: θ2 = 90°", (0.0, np.pi / 2, v.uniform([1.0, 1.0], 0.2, 2.0, 2)))
    v = Vary(rng)
    yield Case("folded back: θ2 = 180°", (v.angle(30 * DEG), np.pi, v.uniform([1.0, 1.0], 0.2, 2.0, 2)))
    v = Vary(rng)
    sign = v.sign()
    yield Case("tiny angles 1e-9" if sign > 0 else "tiny angles -1e-9", (1e-9 * sign, -1e-9 * sign, lengths(v)))
    yield Case("batch of 5 poses", (rng.uniform(-np.pi, np.pi, size=5), rng.uniform(-np.pi, np.pi, size=5),
                                    [0.3, 0.6]))
    v = Vary(rng)
    yield Case("one θ1, several θ2 (broadcast)", (v.angle(0.5), v.uniform(np.linspace(-1, 1, 4), -np.pi, np.pi, 4),
                                                  lengths(v)))
    for k in range(4):
        yield Case(f"random {k + 1}", (float(rng.uniform(-np.pi, np.pi)), float(rng.uniform(-np.pi, np.pi)),
                                       rng.uniform(0.1, 1.0, size=2)))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("batch of 3 poses", (rng.uniform(-np.pi, np.pi, size=3), rng.uniform(-np.pi, np.pi, size=3),
                                    rng.uniform(0.1, 1.0, size=2)))


def _leg_absolute(theta1, theta2, lengths):
    """Each segment at its own angle: the second one forgets the first one's rotation."""
    t1, t2 = np.broadcast_arrays(np.asarray(theta1, dtype=float), np.asarray(theta2, dtype=float))
    L1, L2 = np.asarray(lengths, dtype=float)
    knee = L1 * np.stack([np.cos(t1), np.sin(t1), np.zeros_like(t1)], -1)
    foot = knee + L2 * np.stack([np.cos(t2), np.sin(t2), np.zeros_like(t2)], -1)
    return np.stack([np.zeros_like(knee), knee, foot], axis=-2)


def _leg_rotate_before_translate(theta1, theta2, lengths):
    """rotate(θ2) before translate(L1): the knee turns about the hip."""
    t1, t2 = np.broadcast_arrays(np.asarray(theta1, dtype=float), np.asarray(theta2, dtype=float))
    L1, L2 = np.asarray(lengths, dtype=float)
    t = t1 + t2
    knee = L1 * np.stack([np.cos(t1), np.sin(t1), np.zeros_like(t1)], -1)
    foot = (L1 + L2) * np.stack([np.cos(t), np.sin(t), np.zeros_like(t)], -1)
    return np.stack([np.zeros_like(knee), knee, foot], axis=-2)


def _leg_premultiplied(theta1, theta2, lengths):
    """The stack multiplied on the wrong side, M ← X·M: the calls apply in reverse, R(θ2) T(L1) R(θ1)."""
    t1, t2 = np.broadcast_arrays(np.asarray(theta1, dtype=float), np.asarray(theta2, dtype=float))
    L1, L2 = np.asarray(lengths, dtype=float)
    R1, R2 = make_transform(rot_z(t1)), make_transform(rot_z(t2))
    knee = translation([L1, 0.0, 0.0]) @ R1
    return np.stack([np.zeros(t1.shape + (3,)), transform_points(knee, [0.0, 0.0, 0.0]),
                     transform_points(R2 @ knee, [L2, 0.0, 0.0])], axis=-2)


def _leg_without_pops(theta1, theta2, lengths):
    """draw_bug_leg for each pose of the batch on one stack, never popped: each starts at the last one's foot."""
    t1, t2 = np.broadcast_arrays(np.asarray(theta1, dtype=float), np.asarray(theta2, dtype=float))
    L1, L2 = np.asarray(lengths, dtype=float)
    M = np.eye(4)
    points = np.zeros(t1.shape + (3, 3))
    for index in np.ndindex(t1.shape):
        M = M @ make_transform(rot_z(t1[index]))
        points[index + (0,)] = M[:3, 3]
        M = M @ translation([L1, 0.0, 0.0])
        points[index + (1,)] = M[:3, 3]
        M = M @ make_transform(rot_z(t2[index]))
        points[index + (2,)] = transform_points(M, [L2, 0.0, 0.0])
    return points


LEG_POINTS = {"kind": "points", "names": ["hip", "knee", "foot"], "batch": "pose", "inputs": ["theta1", "theta2"]}
"""bug_leg_points's answer, ``(..., 3, 3)``: the hip, knee and foot of each pose of the batch."""

BUG_LEG_POINTS = Exercise(
    name="bug_leg_points",
    points=3,
    oracle=bug_leg_points,
    cases=_leg_cases,
    compare=allclose(atol=1e-9, answer=LEG_POINTS),
    misconceptions=(
        Misconception("forgot the first segment's rotation", "The stack keeps rotate(θ1) when it draws the "
                      "second segment: the foot's direction is θ1 + θ2, not θ2.", _leg_absolute),
        Misconception("rotated before translating", "In draw_bug_leg, translate(L1, 0, 0) comes before "
                      "rotate(θ2): the knee must first move to the end of segment 1, then turn.",
                      _leg_rotate_before_translate),
        Misconception("matrix stack multiplied on the wrong side (M ← X·M)",
                      "Each call multiplies the current matrix on the right, M ← M·X, so the first call is the "
                      "outermost: foot = R(θ1) T(L1) R(θ2) (L2, 0, 0). With M ← X·M the calls act in reverse order "
                      "and the knee stays at (L1, 0, 0) whatever θ1.", _leg_premultiplied),
        Misconception("degrees for radians", DEGREES_HINT,
                      lambda t1, t2, lengths: bug_leg_points(np.degrees(t1), np.degrees(t2), lengths)),
        Misconception("no pop between legs", "Each pose of the batch is a leg of its own, drawn from the hip: "
                      "push before it and pop after it (draw_bug_leg's glPushMatrix and glPopMatrix), or every leg "
                      "starts where the last one's foot ended.", _leg_without_pops),
    ),
)


# --------------------------------------------------------------------------- bug_leg_angles


def _gait_cases(rng):
    def gait(v):
        """The default gait (public seed), or random gait parameters: the same phase, another walk."""
        if v.public:
            return {}
        return {"amplitude": float(rng.uniform(0.1, 0.6)), "knee": float(rng.uniform(0, 1)),
                "lift": float(rng.uniform(0.1, 1))}

    phases = [("φ = 100° (first tripod in stance)", 100 * DEG), ("φ = 0: first tripod starts its stance", 0.0),
              ("φ = 90°: mid-stance, legs at rest direction", np.pi / 2), ("φ = 180°: the tripods switch", np.pi),
              ("φ = 270°: mid-swing of the first tripod", 3 * np.pi / 2), ("just before a full cycle", TAU - 1e-9),
              ("negative phase -100°", -100 * DEG), ("ten cycles later", 20 * np.pi + 1.0)]
    for name, phase in phases:
        v = Vary(rng)
        kwargs = gait(v)
        yield Case(v.name(name, f"{name}, another gait"), (phase,), kwargs)
    v = Vary(rng)
    yield Case("other gait parameters", (v.angle(2.0, 0.0, TAU),),
               {"amplitude": v.uniform(0.5, 0.1, 0.6), "knee": v.uniform(0.3, 0.0, 1.0),
                "lift": v.uniform(0.8, 0.1, 1)})
    v = Vary(rng)
    yield Case("no knee and no lift", (v.angle(4.0, 0.0, TAU),), {"amplitude": v.uniform(0.2, 0.1, 0.6), "knee": 0.0,
                                                                  "lift": 0.0})
    yield Case("batch of phases, shape (2, 4)", (rng.uniform(0, TAU, size=(2, 4)),))
    for k in range(4):
        yield Case(f"random {k + 1}", (float(rng.uniform(-TAU, 2 * TAU)),),
                   {"amplitude": float(rng.uniform(0.1, 0.6)), "knee": float(rng.uniform(0, 1)),
                    "lift": float(rng.uniform(0, 1))})
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("batch of 6 phases", (rng.uniform(0, TAU, size=6),))


def _gait(phase, offsets, side, amplitude=0.35, knee=0.6, lift=0.5):
    phi = np.asarray(phase, dtype=float)
    u = np.mod(phi[..., None] + np.asarray(offsets), TAU) / TAU
    stance = u < 0.5
    v = np.clip(2 * u - 1, 0, 1)
    psi = np.where(stance, amplitude * (1 - 4 * u), -amplitude * np.cos(np.pi * v))
    fold = np.where(stance, 0.0, lift * np.sin(np.pi * v))
    return np.stack([BUG_REST_YAW - np.asarray(side) * psi, BUG_KNEE_SIGN * (knee + fold)], axis=-1)


_TRIPOD = [0, np.pi, 0, np.pi, 0, np.pi]
_MIRROR = [1, 1, 1, -1, -1, -1]

BUG_LEG_ANGLES = Exercise(
    name="bug_leg_angles",
    hint=("u = ((φ + δ) mod 2π) / 2π with δ = 0 for legs (0, 4, 2) and π for (3, 1, 5). Stance (u < ½): "
          "ψ = A (1 − 4u), f = 0. Swing (u ≥ ½): v = 2u − 1, ψ = −A cos(π v), f = F sin(π v). "
          "Then θ1 = γ − σ ψ and θ2 = k (κ + f), with γ, σ, k = BUG_REST_YAW, BUG_SIDE, BUG_KNEE_SIGN."),
    points=3,
    oracle=bug_leg_angles,
    cases=_gait_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("all legs in phase", "In a tripod gait the legs (3, 1, 5) run half a cycle (π) behind "
                      "(0, 4, 2), so three legs are always on the ground.",
                      lambda p, **k: _gait(p, np.zeros(6), _MIRROR, **k)),
        Misconception("left and right sides as the tripods", "A tripod is front and rear of one side with the "
                      "middle of the other: (0, 4, 2) and (3, 1, 5), not the three left and the three right legs.",
                      lambda p, **k: _gait(p, [0, 0, 0, np.pi, np.pi, np.pi], _MIRROR, **k)),
        Misconception("right legs not mirrored", "About +z a positive turn moves a left foot back but a right "
                      "foot forward: θ1 = γ - σ ψ with σ = -1 on the right.",
                      lambda p, **k: _gait(p, _TRIPOD, np.ones(6), **k)),
        Misconception("phase in degrees", DEGREES_HINT, lambda p, **k: bug_leg_angles(np.radians(p), **k)),
    ),
)


# --------------------------------------------------------------------------- draw_bug


def _bug_cases(rng):
    v = Vary(rng)
    phase = v.angle(100 * DEG, 0.0, TAU)
    body = v.uniform(np.array([0.3, -0.1, 0.0]), -2, 2, 3)
    yield Case(f"walk phase {np.degrees(phase):.3g}°, body at ({', '.join(f'{c:.2g}' for c in body)})",
               (bug_leg_angles(phase), body))
    v = Vary(rng)
    yield Case(v.name("all legs straight, body at the origin", "all legs straight, body moved"),
               (np.zeros((6, 2)), v.uniform(np.zeros(3), -2, 2, 3)))
    v = Vary(rng)
    lifted = v.uniform(0.2, 0.05, 1.0)
    yield Case(f"rest pose, body lifted to z = {lifted:.3g}", (bug_leg_angles(np.pi / 2, amplitude=0.0, lift=0.0),
                                                               np.array([0.0, 0.0, lifted])))
    v = Vary(rng)
    yield Case("knees only: θ1 = 0, θ2 = 90°", (np.tile([0.0, np.pi / 2], (6, 1)),
                                                v.uniform(np.array([-1.0, 2.0, 0.0]), -2, 2, 3)))
    for k in range(3):
        yield Case(f"random {k + 1}", (rng.uniform(-np.pi, np.pi, size=(6, 2)), rng.uniform(-2, 2, size=3)))


def _bug_variant(leg_angles, position, mistake, stack=None):
    """draw_bug with one of the usual slips; the stack calls in the same order otherwise."""
    stack = MatrixStack() if stack is None else stack
    L1, L2 = BUG_LEG_LENGTHS
    legs = np.zeros((6, 3, 3))
    stack.push()
    if mistake != "no body translation":
        stack.translate(position)
    body = stack.point([0.0, 0.0, 0.0])
    for i, (theta1, theta2) in enumerate(np.asarray(leg_angles, dtype=float)):
        stack.push()
        stack.translate(BUG_HIPS[i])
        stack.push()
        stack.rotate("z", theta1)
        legs[i, 0] = stack.point([0.0, 0.0, 0.0])
        if mistake == "rotate first":
            stack.rotate("z", theta2)
            stack.translate([L1, 0.0, 0.0])
            legs[i, 1] = stack.point([0.0, 0.0, 0.0])
        else:
            stack.translate([L1, 0.0, 0.0])
            legs[i, 1] = stack.point([0.0, 0.0, 0.0])
            stack.rotate("z", theta2)
        legs[i, 2] = stack.point([L2, 0.0, 0.0])
        stack.pop()
        if mistake != "no pop":
            stack.pop()
    return body, legs


def bug_without_pops(leg_angles, position, stack=None):
    """draw_bug without the pop after each leg (for the notebook's figure and the misconception)."""
    return _bug_variant(leg_angles, position, "no pop", stack)


DRAW_BUG = Exercise(
    name="draw_bug",
    points=3,
    oracle=draw_bug,
    cases=_bug_cases,
    compare=each(allclose(atol=1e-9), allclose(atol=1e-9, answer={"kind": "points", "names": ["hip", "knee", "foot"],
                                                                 "batch": "leg"}),
                 names=("the body", "the legs")),
    hint=("Follow the pseudo-code call by call: stack.push(); stack.translate(position); body = stack.point(0); "
          "for each leg: stack.push(); stack.translate(BUG_HIPS[i]); then draw_bug_leg as push, rotate('z', θ1), "
          "record the hip, translate([L1, 0, 0]), record the knee, rotate('z', θ2), record the point (L2, 0, 0), "
          "pop; then pop the leg's push; finally pop the body's push."),
    misconceptions=(
        Misconception("popmatrix forgotten", "Every push needs its pop: without the pop after each leg, the next "
                      "leg starts from this leg's hip frame and the hip offsets add up.", bug_without_pops),
        Misconception("body translation missing", "translate(position) comes first, before the body and the legs "
                      "are drawn: every point moves with the body.",
                      lambda a, p: _bug_variant(a, p, "no body translation")),
        Misconception("rotated before translating", "In draw_bug_leg, translate(L1, 0, 0) comes before "
                      "rotate(θ2): the frame first moves to the knee, then turns.",
                      lambda a, p: _bug_variant(a, p, "rotate first")),
    ),
)


PREDICT_HANDS_MEET = prediction(
    "predict_hands_meet", 11, tolerance=0.0,
    wrong={12: "The minute hand gains one turn on the hour hand every 12/11 h, not every hour: "
               "in 12 hours it gains 11 turns, so they meet 11 times (12:00 counted once).",
           24: "Count only the meetings within 12 hours, 12:00 once: the minute hand gains 11 turns on the hour hand."},
    hint="How many turns does the minute hand make in 12 hours, and how many the hour hand? "
         "Each turn gained is one meeting.")


EXERCISES = [CLOCK_ANGLES, PREDICT_HANDS_MEET, CLOCK_HAND_TIPS, BUG_LEG_POINTS, DRAW_BUG, BUG_LEG_ANGLES]
