"""Suite of notebook 04 (key-frame interpolation).

Named edge cases first (end points s = 0 and 1, zero tangents, one-segment
channels, unevenly spaced keys, times outside the key range, sign-flipped
neighbouring keys, identity and near-180° key steps), then seeded random
cases. Scalar and vector answers are compared element-wise, orientations up
to sign (:func:`same_quaternion_rotation`). Each misconception's wrong variant
differs from the reference on at least one public case.
"""

from __future__ import annotations

import numpy as np

import artanim_ref as ref
from autograder.exercise import Case, Exercise, Misconception, prediction
from autograder.hints import XYZW_HINT
from autograder.student.compare import allclose, same_quaternion_rotation
from autograder.suites._vary import Vary, axis_text
from autograder.suites._xyzw import write_xyzw

ASSIGNMENT = "04_keyframes"


def _unit(rng, n=None) -> np.ndarray:
    q = rng.normal(size=(4,) if n is None else (n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _aa(axis, angle) -> np.ndarray:
    return ref.axis_angle_to_quat(np.asarray(axis, dtype=float), angle)


def _uneven_times(rng, n) -> np.ndarray:
    return np.round(np.cumsum(rng.uniform(0.3, 2.0, size=n)), 3)


def _turned(r, q) -> np.ndarray:
    """Key quaternions ``(..., 4)`` seen from a frame turned by ``r``: r ⊗ q ⊗ r*. Angles between keys, their
    signs and hemispheres keep, so a named case turned so is the same case about other axes."""
    q = np.asarray(q, dtype=float)
    if np.array_equal(r, ref.IDENTITY):
        return q.copy()     # the public seed's teaching input, bit for bit
    r = np.broadcast_to(r, q.shape)
    return ref.quat_mul(ref.quat_mul(r, q), ref.quat_conj(r))


def _retimed(v, times, t):
    """Key times and sample times shifted and stretched together (the same keys, another clock)."""
    shift, stretch = v.uniform(0.0, -5.0, 5.0), v.scale(0.5, 3.0)
    return shift + stretch * np.asarray(times, dtype=float), shift + stretch * np.asarray(t, dtype=float)



# --------------------------------------------------------------------------- hermite


def _hermite_cases(rng):
    s = np.linspace(0.0, 1.0, 9)
    v = Vary(rng)
    p0 = v.uniform(0.0, -1.0, 1.0)
    yield Case("rising segment, 9 samples", (p0, v.uniform(1.0, 0.5, 3.0), p0 + v.uniform(2.0, 0.5, 3.0),
                                              v.uniform(-3.0, -4.0, -1.0), s))
    v = Vary(rng)
    yield Case("s = 0 gives p0", tuple(float(x) for x in v.uniform(np.array([1.5, 4.0, -2.0, 0.5]), -4, 4, 4)) + (0.0,))
    v = Vary(rng)
    yield Case("s = 1 gives p1", tuple(float(x) for x in v.uniform(np.array([1.5, 4.0, -2.0, 0.5]), -4, 4, 4)) + (1.0,))
    v = Vary(rng)
    yield Case("zero tangents (ease in, ease out)", (v.uniform(0.0, -2, 2), 0.0, v.uniform(1.0, -2, 2), 0.0, s))
    v = Vary(rng)
    p = v.uniform(0.5, -2, 2)
    yield Case("equal ends, tangents only", (p, v.uniform(2.0, -3, 3), p, v.uniform(2.0, -3, 3), s))
    v = Vary(rng)
    points = v.uniform(np.array([[0.0, 1.0, 2.0], [1.0, 0.0, -1.0], [2.0, -1.0, 0.5], [0.0, 3.0, 1.0]]), -3, 3, (4, 3))
    yield Case("3D points, s of shape (5, 1)", tuple(points) + (np.linspace(0, 1, 5)[:, None],))
    for k in range(4):
        p0, m0, p1, m1 = rng.normal(size=4) * [1.0, 3.0, 1.0, 3.0]
        yield Case(f"random {k + 1}", (p0, m0, p1, m1, rng.uniform(0, 1, size=7)))


def _hermite_swapped(p0, m0, p1, m1, s):
    return ref.hermite(p0, p1, m0, m1, s)


def _hermite_h11_sign(p0, m0, p1, m1, s):
    return ref.hermite(p0, m0, p1, -np.asarray(m1, dtype=float), s)


def _hermite_no_tangents(p0, m0, p1, m1, s):
    return ref.hermite(p0, 0.0 * np.asarray(m0, dtype=float), p1, 0.0 * np.asarray(m1, dtype=float), s)


HERMITE = Exercise(
    name="hermite",
    points=2,
    hint=r"""Write $h(s) = a + bs + cs^2 + ds^3$ and impose the four end conditions. The solutions:

$$h_{00} = 2s^3 - 3s^2 + 1,\quad h_{10} = s^3 - 2s^2 + s,\quad h_{01} = -2s^3 + 3s^2,\quad h_{11} = s^3 - s^2 .$$""",
    oracle=ref.hermite,
    cases=_hermite_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("basis functions swapped", "h01 = -2s³ + 3s² weighs p1 and h10 = s³ - 2s² + s weighs m0; "
                      "you swapped them (check p(1) = p1).", _hermite_swapped),
        Misconception("sign of h11", "h11 = s³ - s² (negative on (0, 1)): with it, p'(1) = m1.", _hermite_h11_sign),
        Misconception("tangents ignored", "The tangent terms h10·m0 + h11·m1 are missing; only the end points "
                      "are blended.", _hermite_no_tangents),
    ),
)


# --------------------------------------------------------------------------- bezier


def _bezier_cases(rng):
    s = np.linspace(0.0, 1.0, 7)
    # the 2-D case with two values of s comes before the other point cases: a missing trailing axis on s
    # broadcasts there without an error, so the feedback can name the mistake
    v = Vary(rng)
    yield Case("cubic, one angle channel", (v.uniform(np.array([0.0, 1.0, 3.0, 2.0]), -3, 3, 4), s))
    v = Vary(rng)
    yield Case("s = 0 and s = 1 only, 2D points", (v.uniform(np.array([[1.0, 2.0], [0.0, 5.0], [-1.0, 3.0]]), -5, 5,
                                                             (3, 2)), np.array([0.0, 1.0])))
    v = Vary(rng)
    yield Case("cubic, 2D control points", (v.uniform(np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 2.0], [4.0, 0.0]]), -4, 4,
                                                      (4, 2)), s))
    v = Vary(rng)
    yield Case("degree 1 (a line)", (v.uniform(np.array([[0.0, 1.0, 2.0], [2.0, -1.0, 0.0]]), -3, 3, (2, 3)), s))
    v = Vary(rng)
    yield Case("quadratic, one scalar s", (v.uniform(np.array([0.0, 2.0, 0.0]), -3, 3, 3), v.uniform(0.5, 0.1, 0.9)))
    yield Case("degree 5, 3D", (rng.normal(size=(6, 3)), s))
    for k in range(3):
        yield Case(f"random cubic {k + 1}", (rng.normal(size=(4, 2)), rng.uniform(0, 1, size=5)))


def _bezier_no_binomials(control_points, s):
    b = np.asarray(control_points, dtype=float)
    s = np.asarray(s, dtype=float)
    n = b.shape[0] - 1
    s = s.reshape(s.shape + (1,) * (b.ndim - 1))
    return sum(s**i * (1 - s) ** (n - i) * b[i] for i in range(n + 1))


def _bezier_reversed(control_points, s):
    return ref.bezier(control_points, 1.0 - np.asarray(s, dtype=float))


def _bezier_no_trailing_axis(control_points, s):
    b = np.asarray(control_points, dtype=float)
    s = np.asarray(s, dtype=float)            # not reshaped to S + (1,) * len(D): broadcasts against D instead
    points = [b[i] for i in range(b.shape[0])]
    while len(points) > 1:
        points = [(1 - s) * a + s * c for a, c in zip(points[:-1], points[1:], strict=True)]
    return points[0]


def _bezier_polyline(control_points, s):
    b = np.asarray(control_points, dtype=float)
    return ref.interpolate_keys(np.linspace(0.0, 1.0, b.shape[0]), b, s, "linear")


BEZIER = Exercise(
    name="bezier",
    points=1,
    oracle=ref.bezier,
    cases=_bezier_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("binomial coefficients missing", "Each Bernstein weight is C(n, i) sᶦ (1-s)ⁿ⁻ᶦ; "
                      "de Casteljau's repeated lerps include the C(n, i) for you.", _bezier_no_binomials),
        Misconception("control points reversed", "b0 is the curve at s = 0: repeated lerps use "
                      "(1 - s)·b_i + s·b_(i+1).", _bezier_reversed),
        Misconception("s without a trailing axis for the point dimensions", "For points of shape D, give s one "
                      "trailing axis per point dimension, s.reshape(s.shape + (1,) * len(D)), so that (1 - s)·b_i "
                      "pairs every s with a whole point. Without it numpy broadcasts s against the coordinates: "
                      "'operands could not be broadcast together', or, when len(s) equals the point dimension, "
                      "silently mixed coordinates.", _bezier_no_trailing_axis),
        Misconception("polyline through the control points", "A Bezier curve passes through b0 and bn only; "
                      "the inner control points pull the curve, it does not visit them.", _bezier_polyline),
    ),
)


# --------------------------------------------------------------------------- interpolate_keys


def _keys_cases(rng):
    v = Vary(rng)
    times = np.array([0.0, 1.0, 3.0, 3.5, 6.0]) if v.public else np.round(np.cumsum(rng.uniform(0.3, 3.0, size=5)), 3)
    angles = v.uniform(np.array([0.0, 1.2, -0.4, 0.3, 1.0]), -1.5, 1.5, 5)
    t = np.linspace(times[0] - 1.0, times[-1] + 1.0, 33)
    yield Case("Catmull-Rom, uneven keys, t beyond both ends", (times, angles, t, "catmull_rom"))
    yield Case("linear, uneven keys, t beyond both ends", (times, angles, t, "linear"))
    yield Case("step, uneven keys", (times, angles, t, "step"))
    yield Case("Catmull-Rom at the keys themselves", (times, angles, times, "catmull_rom"))
    v = Vary(rng)
    gap = v.choice(10.0, [5.0, 8.0, 12.0, 15.0, 24.0])
    start = v.uniform(0.0, -20.0, 20.0)
    yield Case(v.name("Catmull-Rom, keys 10 frames apart", f"Catmull-Rom, keys {gap:g} frames apart"),
               (start + gap * np.arange(4.0), v.uniform(np.array([0.0, 0.8, 0.2, 1.0]), -1, 1, 4),
                start + np.arange(0.0, 3 * gap + 1.0, gap / 4), "catmull_rom"))
    v = Vary(rng)
    keys, samples = _retimed(v, np.array([2.0, 4.0]), np.linspace(1.0, 5.0, 9))
    yield Case("two keys (one segment)", (keys, v.uniform(np.array([1.0, -1.0]), -2, 2, 2), samples, "catmull_rom"))
    v = Vary(rng)
    keys, samples = _retimed(v, np.array([1.0]), np.array([0.0, 1.0, 2.0]))
    yield Case("one key (constant)", (keys, np.array([v.uniform(0.7, -2, 2)]), samples, "linear"))
    v = Vary(rng)
    keys, samples = _retimed(v, np.array([0.0, 0.5, 2.0, 2.5]), np.linspace(0.0, 2.5, 11))
    channels = v.uniform(np.array([[0.0, 1.0, 0.0], [0.5, 0.0, 1.0], [1.0, -1.0, 0.0], [0.0, 0.0, 0.5]]), -1, 1, (4, 3))
    yield Case("3 channels keyed together, Catmull-Rom", (keys, channels, samples, "catmull_rom"))
    v = Vary(rng)
    keys, samples = _retimed(v, np.array([0.0, 2.0]), np.array(0.5))
    yield Case("default method (linear), scalar t", (keys, v.uniform(np.array([0.0, 1.0]), -2, 2, 2),
                                                     0.5 if v.public else float(samples)))
    for k in range(4):
        n = int(rng.integers(3, 7))
        times = _uneven_times(rng, n)
        method = ("catmull_rom", "linear", "catmull_rom", "step")[k]
        t = rng.uniform(times[0] - 1, times[-1] + 1, size=12)
        yield Case(f"random {method} {k + 1}", (times, rng.normal(size=n), t, method))


def _keys_unscaled_tangents(times, values, t, method="linear"):
    if method != "catmull_rom" or len(np.atleast_1d(times)) < 2:
        return ref.interpolate_keys(times, values, t, method)
    times, p = np.asarray(times, dtype=float), np.asarray(values, dtype=float)
    k, s = ref.key_segments(times, t)
    s = s.reshape(s.shape + (1,) * (p.ndim - 1))
    v = ref.catmull_rom_tangents(times, p)
    return ref.hermite(p[k], v[k], p[k + 1], v[k + 1], s)


def _keys_no_clamp(times, values, t, method="linear"):
    times, p = np.asarray(times, dtype=float), np.asarray(values, dtype=float)
    if times.size < 2 or method == "step":
        return ref.interpolate_keys(times, values, t, method)
    t = np.asarray(t, dtype=float)
    k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.size - 2)
    s = ((t - times[k]) / (times[k + 1] - times[k])).reshape(t.shape + (1,) * (p.ndim - 1))
    if method == "linear":
        return (1 - s) * p[k] + s * p[k + 1]
    v = ref.catmull_rom_tangents(times, p)
    h = (times[k + 1] - times[k]).reshape(s.shape)
    return ref.hermite(p[k], h * v[k], p[k + 1], h * v[k + 1], s)


def _keys_unnormalized_parameter(times, values, t, method="linear"):
    times, p = np.asarray(times, dtype=float), np.asarray(values, dtype=float)
    if times.size < 2 or method == "step":
        return ref.interpolate_keys(times, values, t, method)
    k, s = ref.key_segments(times, t)
    s = (s * (times[k + 1] - times[k])).reshape(s.shape + (1,) * (p.ndim - 1))  # t - t_k, not divided
    if method == "linear":
        return (1 - s) * p[k] + s * p[k + 1]
    v = ref.catmull_rom_tangents(times, p)
    h = (times[k + 1] - times[k]).reshape(s.shape)
    return ref.hermite(p[k], h * v[k], p[k + 1], h * v[k + 1], s)


def _keys_even_spacing(times, values, t, method="linear"):
    times = np.asarray(times, dtype=float)
    even = np.linspace(times[0], times[-1], times.size)
    return ref.interpolate_keys(even, values, t, method)


def _keys_nearest_step(times, values, t, method="linear"):
    if method != "step" or len(np.atleast_1d(times)) < 2:
        return ref.interpolate_keys(times, values, t, method)
    p = np.asarray(values, dtype=float)
    k, s = ref.key_segments(times, t)
    s = s.reshape(s.shape + (1,) * (p.ndim - 1))
    return np.where(s >= 0.5, p[k + 1], p[k])


INTERPOLATE_KEYS = Exercise(
    name="interpolate_keys",
    allowed_reference=("catmull_rom_tangents", "hermite"),
    points=3,
    oracle=ref.interpolate_keys,
    cases=_keys_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("Hermite tangents not scaled by the interval length", "Catmull-Rom tangents are per unit "
                      "time; a segment of length h = t_(k+1) - t_k needs m = h·v in the Hermite formula.",
                      _keys_unscaled_tangents),
        Misconception("no clamping outside the key range", "Before the first key hold the first value, after "
                      "the last key hold the last one; do not extrapolate the end segments.", _keys_no_clamp),
        Misconception("local parameter not normalized", "Use s = (t - t_k)/(t_(k+1) - t_k), which runs from 0 "
                      "to 1 over every segment, not t - t_k.", _keys_unnormalized_parameter),
        Misconception("keys assumed evenly spaced", "Each channel has its own key times; find the segment with "
                      "the actual times, not with evenly spaced ones.", _keys_even_spacing),
        Misconception("step jumps halfway (nearest key)", "A step channel holds key k until key k + 1 is reached; "
                      "it does not switch at the midpoint.", _keys_nearest_step),
    ),
)


# --------------------------------------------------------------------------- slerp_keys


def _tumble_keys():
    """Keys of a tumbling body, with the second and fourth stored with a negative scalar part."""
    q = np.array([ref.IDENTITY, _aa([1, 0, 0], 2.0), _aa([1, 1, 0], 2.6), _aa([0, 1, 1], 1.0), _aa([0, 0, 1], 3.0)])
    q = ref.align_hemispheres(q)
    q[[1, 3]] *= -1.0
    return q


def _slerp_keys_cases(rng):
    v = Vary(rng)
    times, t = _retimed(v, np.array([0.0, 0.5, 2.0, 2.5, 4.0]), np.linspace(-0.5, 4.5, 21))
    yield Case("tumbling body, sign-flipped keys, uneven times", (times, _turned(v.quaternion(), _tumble_keys()), t))
    v = Vary(rng)
    axis = v.direction([0.0, 0.0, 1.0])
    keys, samples = _retimed(v, np.arange(4.0), np.linspace(0, 3, 13))
    yield Case(v.name("quarter turns about z, keys 1 s apart",
                      f"quarter turns about {axis_text(axis)}, evenly spaced keys"),
               (keys, np.array([_aa(axis, a) for a in (0, 1.57, 3.14, 4.71)]), samples))
    v = Vary(rng)
    keys, samples = _retimed(v, np.array([0.0, 1.0]), np.linspace(0, 1, 5))
    yield Case("identity keys", (keys, np.array([ref.IDENTITY, ref.IDENTITY]), samples))
    v = Vary(rng)
    near_half_turn = np.array([ref.IDENTITY, _aa(v.direction([0.0, 1.0, 0.0]), np.pi - 1e-3)])
    keys, samples = _retimed(v, np.array([0.0, 2.0]), np.linspace(0, 2, 9))
    yield Case("near-180° step between keys", (keys, _turned(v.quaternion(), near_half_turn), samples))
    v = Vary(rng)
    keys, samples = _retimed(v, np.array([3.0]), np.array([0.0, 3.0, 5.0]))
    yield Case("one key", (keys, _aa(v.direction([1.0, 2.0, 3.0]), v.angle(0.7))[None], samples))
    v = Vary(rng)
    times, _ = _retimed(v, np.array([0.0, 0.5, 2.0, 2.5, 4.0]), 0.0)
    at = v.choice(2, [1, 2, 3])
    yield Case("scalar t at a key", (times, _turned(v.quaternion(), _tumble_keys()),
                                     2.0 if v.public else float(times[at])))
    for k in range(3):
        n = int(rng.integers(3, 6))
        times = _uneven_times(rng, n)
        yield Case(f"random {k + 1}", (times, _unit(rng, n), rng.uniform(times[0] - 0.5, times[-1] + 0.5, size=10)))


def _raw_slerp(q0, q1, s):
    dot = np.clip(np.sum(q0 * q1, axis=-1), -1.0, 1.0)
    omega = np.arccos(dot)[..., None]
    s = s[..., None]
    with np.errstate(invalid="ignore", divide="ignore"):
        out = (np.sin((1 - s) * omega) * q0 + np.sin(s * omega) * q1) / np.sin(omega)
    return np.where(np.abs(np.sin(omega)) < 1e-12, q0, out)


def _slerp_keys_long_way(times, quats, t):
    q = np.asarray(quats, dtype=float)
    if q.shape[0] < 2:
        return ref.slerp_keys(times, quats, t)
    k, s = ref.key_segments(times, t)
    return _raw_slerp(q[k], q[k + 1], s)


def _slerp_keys_no_clamp(times, quats, t):
    times, q = np.asarray(times, dtype=float), ref.align_hemispheres(quats)
    if times.size < 2:
        return ref.slerp_keys(times, quats, t)
    t = np.asarray(t, dtype=float)
    k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.size - 2)
    s = (t - times[k]) / (times[k + 1] - times[k])
    rel = ref.quat_log(ref.quat_mul(ref.quat_inv(q[k]), q[k + 1]))
    return ref.quat_mul(q[k], ref.quat_exp(s[..., None] * rel))


def _slerp_keys_global_t(times, quats, t):
    times, q = np.asarray(times, dtype=float), ref.align_hemispheres(quats)
    if times.size < 2:
        return ref.slerp_keys(times, quats, t)
    t = np.clip(np.asarray(t, dtype=float), times[0], times[-1])
    k, _ = ref.key_segments(times, t)
    return ref.slerp(q[k], q[k + 1], (t - times[0]) / (times[-1] - times[0]))


def _slerp_keys_even_spacing(times, quats, t):
    times = np.asarray(times, dtype=float)
    return ref.slerp_keys(np.linspace(times[0], times[-1], times.size), quats, t)


def _slerp_keys_nlerp(times, quats, t):
    q = ref.align_hemispheres(quats)
    if q.shape[0] < 2:
        return ref.slerp_keys(times, quats, t)
    k, s = ref.key_segments(times, t)
    return ref.nlerp(q[k], q[k + 1], s)


SLERP_KEYS = Exercise(
    name="slerp_keys",
    allowed_reference=("slerp",),
    points=2,
    oracle=ref.slerp_keys,
    cases=_slerp_keys_cases,
    compare=same_quaternion_rotation(atol=1e-8),
    misconceptions=(
        Misconception("long-way slerp between keys (no hemisphere check)", "When q_k · q_(k+1) < 0 use -q_(k+1) "
                      "(the same rotation) so that the segment takes the short way.", _slerp_keys_long_way),
        Misconception("no clamping outside the key range", "Before the first key hold the first orientation, "
                      "after the last key the last one.", _slerp_keys_no_clamp),
        Misconception("keys assumed evenly spaced", "Find the segment from the actual key times, then "
                      "s = (t - t_k)/(t_(k+1) - t_k).", _slerp_keys_even_spacing),
        Misconception("nlerp instead of slerp", "Normalized lerp follows the same arc but not at constant speed; "
                      "use slerp within each segment.", _slerp_keys_nlerp),
        Misconception("global t instead of the segment's own s", "Each segment's slerp runs from 0 at its first key "
                      "to 1 at its second: s = (t - t_k)/(t_(k+1) - t_k). A parameter measured over all the keys "
                      "makes every segment jump at its start and stop short of its end.", _slerp_keys_global_t),
    ),
)


# --------------------------------------------------------------------------- slerp_bezier


def _slerp_bezier_cases(rng):
    s = np.linspace(0.0, 1.0, 9)
    cubic = ref.align_hemispheres(np.array([ref.IDENTITY, _aa([1, 0, 0], 0.8), _aa([1, 1, 0], 1.4),
                                            _aa([0, 1, 1], 1.0)]))
    v = Vary(rng)
    yield Case("cubic, 9 samples", (_turned(v.quaternion(), cubic), s))
    v = Vary(rng)
    yield Case("s = 0 and s = 1", (_turned(v.quaternion(), cubic), np.array([0.0, 1.0])))
    v = Vary(rng)
    yield Case("degree 1 (= slerp)", (_turned(v.quaternion(), cubic[:2]), s))
    v = Vary(rng)
    axis = v.direction([0.0, 0.0, 1.0])
    yield Case(v.name("quadratic about one axis", f"quadratic about one axis, {axis_text(axis)}"),
               (np.array([_aa(axis, a) for a in (0.0, 1.0, 0.5)]), s))
    flipped = cubic * np.array([1.0, -1.0, 1.0, -1.0])[:, None]
    v = Vary(rng)
    yield Case("control points stored with w < 0 (same rotations)", (_turned(v.quaternion(), flipped), s))
    v = Vary(rng)
    yield Case("control points 150° apart", (_turned(v.quaternion(), _stepped_keys(150, 0)[:4]), s))
    v = Vary(rng)
    yield Case("control points 150° apart, two stored with w < 0",
               (_turned(v.quaternion(), _stepped_keys(150, 0)[:4] * np.array([1.0, 1.0, -1.0, -1.0])[:, None]), s))
    v = Vary(rng)
    yield Case("scalar s", (_turned(v.quaternion(), cubic), v.uniform(0.3, 0.05, 0.95)))
    v = Vary(rng)
    yield Case("s of shape (2, 3)", (_turned(v.quaternion(), cubic),
                                     v.uniform(np.array([[0.1, 0.2, 0.3], [0.6, 0.8, 0.9]]), 0, 1, (2, 3))))
    for k in range(3):
        q = ref.align_hemispheres(np.array([ref.slerp(ref.IDENTITY, p, 0.6) for p in _unit(rng, 4)]))
        yield Case(f"random cubic {k + 1}", (q, rng.uniform(0, 1, size=6)))


def _de_casteljau(control_quats, s, blend):
    b = np.asarray(control_quats, dtype=float)
    s = np.asarray(s, dtype=float)
    points = [np.broadcast_to(b[i], s.shape + (4,)) for i in range(b.shape[0])]
    while len(points) > 1:
        points = [blend(a, c, s) for a, c in zip(points[:-1], points[1:], strict=True)]
    return points[0]


def _slerp_bezier_not_aligned(control_quats, s):
    return _de_casteljau(control_quats, s, lambda a, c, u: ref.slerp(a, c, u, short_way=False))


def _slerp_bezier_nlerp(control_quats, s):
    q = ref.bezier(ref.align_hemispheres(control_quats), s)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _slerp_bezier_reversed(control_quats, s):
    return ref.slerp_bezier(control_quats, 1.0 - np.asarray(s, dtype=float))


SLERP_BEZIER = Exercise(
    name="slerp_bezier",
    points=2,
    oracle=ref.slerp_bezier,
    cases=_slerp_bezier_cases,
    compare=same_quaternion_rotation(atol=1e-8),
    hint=r"""Your `bezier`, with two changes: bring the control quaternions to one hemisphere first
(`ref.align_hemispheres`), then replace every lerp $(1-s)\,a + s\,c$ by `ref.slerp(a, c, s, short_way=False)`.
`ref.slerp` broadcasts `s` against the quaternions' leading axes, so no trailing axis is needed.""",
    misconceptions=(
        Misconception("control points not brought to one hemisphere", "q and -q are the same rotation but not "
                      "the same control point: a control point stored with w < 0 pulls the curve the long way "
                      "round. Align the control quaternions (ref.align_hemispheres) before de Casteljau.",
                      _slerp_bezier_not_aligned),
        Misconception("Euclidean Bezier, normalized", "Bezier of the 4-vectors followed by normalization is "
                      "a different curve (not at the spherical de Casteljau speed): use slerp at every level.",
                      _slerp_bezier_nlerp),
        Misconception("control points reversed", "b0 is the curve at s = 0: every level is slerp(b_i, b_(i+1), s).",
                      _slerp_bezier_reversed),
    ),
)


# --------------------------------------------------------------------------- quat_exp


def _exp_cases(rng):
    yield Case("zero vector (identity)", (np.zeros(3),))   # the one input that cannot vary (no batches here)
    v = Vary(rng)
    yield Case("tiny vector", (v.direction(np.array([1e-9, 0.0, 2e-9])),))
    v = Vary(rng)
    yield Case("|v| = π/2 (w = 0)", (v.direction(np.array([0.0, 0.0, np.pi / 2])),))
    v = Vary(rng)
    yield Case("|v| = π (q = -1)", (v.direction(np.array([np.pi, 0.0, 0.0])),))
    for k in range(5):
        yield Case(f"random {k + 1}", (rng.normal(size=3),))


def _exp_half(v):
    v = np.asarray(v, dtype=float)
    return ref.quat_exp(v / 2)


def _exp_not_normalized(v):
    v = np.asarray(v, dtype=float)
    theta = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.concatenate([np.cos(theta), np.sin(theta) * v], axis=-1)


def _exp_xyzw(v):
    return write_xyzw(ref.quat_exp(v))


QUAT_EXP = Exercise(
    name="quat_exp",
    points=1,
    hint=r"""Write $\mathbf v = \tfrac{\theta}{2}\hat{\mathbf r}$ with $\hat{\mathbf r} = \mathbf v/|\mathbf v|$ and
$\theta = 2|\mathbf v|$: $\exp(0, \tfrac{\theta}{2}\hat{\mathbf r})$ is the axis-angle quaternion of notebook 03, so

$$\exp(0, \mathbf{v}) = \left(\cos|\mathbf{v}|,\; \sin|\mathbf{v}|\,\frac{\mathbf{v}}{|\mathbf{v}|}\right),
\qquad \exp(0, \mathbf 0) = (1, 0, 0, 0).$$

`np.sinc(x / np.pi)` is $\sin x / x$ and equals 1 at $x = 0$: no special case needed.""",
    oracle=ref.quat_exp,
    cases=_exp_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("half angle", "exp(0, v) = (cos|v|, sin|v| v/|v|): no halving here (it rotates by 2|v|).",
                      _exp_half),
        Misconception("direction not normalized", "Multiply sin|v| by the unit vector v/|v|, not by v.",
                      _exp_not_normalized),
        Misconception("xyzw order", XYZW_HINT, _exp_xyzw),
    ),
)


# --------------------------------------------------------------------------- squad


def _stepped_keys(step_degrees, seed) -> np.ndarray:
    """Five keys on one hemisphere, each ``step_degrees`` from the previous one about a seeded random axis."""
    axes = np.random.default_rng(seed).normal(size=(4, 3))
    keys = [ref.IDENTITY]
    for axis in axes:
        keys.append(ref.quat_mul(_aa(axis, np.radians(step_degrees)), keys[-1]))
    return ref.align_hemispheres(np.array(keys))


# (step between keys, seed of the axes) where segment 1's inner slerps end on opposite hemispheres
_FAR_KEYS = ((100, 5), (120, 4), (150, 0), (170, 0))


def _squad_cases(rng):
    times = np.arange(4.0)
    keys = ref.align_hemispheres(np.array([ref.IDENTITY, _aa([1, 0, 0], 1.2), _aa([1, 1, 0], 2.0),
                                           _aa([0, 1, 1], 1.5)]))
    a, b = ref.squad_intermediates(times, keys)
    h = np.linspace(0, 1, 9)
    v = Vary(rng)
    r = v.quaternion()
    yield Case("middle segment of a tumble", tuple(_turned(r, x) for x in (keys[1], keys[2], a[1], b[2])) + (h,))
    v = Vary(rng)
    r = v.quaternion()
    yield Case("h = 0 and h = 1",
               tuple(_turned(r, x) for x in (keys[0], keys[1], a[0], b[1])) + (np.array([0.0, 1.0]),))
    v = Vary(rng)
    r = v.quaternion()
    arc = (keys[1], keys[2], ref.slerp(keys[1], keys[2], 1 / 3), ref.slerp(keys[1], keys[2], 2 / 3))
    yield Case("control points on the arc (= slerp)", tuple(_turned(r, x) for x in arc) + (h,))
    v = Vary(rng)
    yield Case("identity everywhere", (ref.IDENTITY, ref.IDENTITY, ref.IDENTITY, ref.IDENTITY,
                                       v.uniform(0.3, 0.05, 0.95)))
    for step, seed in _FAR_KEYS:
        far = _stepped_keys(step, seed)
        a, b = ref.squad_intermediates(np.arange(5.0), far)
        v = Vary(rng)
        r = v.quaternion()
        yield Case(f"keys {step}° apart, segment 1 (inner slerps on opposite hemispheres)",
                   tuple(_turned(r, x) for x in (far[1], far[2], a[1], b[2])) + (np.linspace(0, 1, 21),))
    far = _stepped_keys(150, 0)
    a, b = ref.squad_intermediates(np.arange(5.0), far)
    v = Vary(rng)
    r = v.quaternion()
    yield Case("batched: all four segments at once, keys 150° apart",
               tuple(_turned(r, x) for x in (far[:-1], far[1:], a[:-1], b[1:])) + (np.array([0.2, 0.4, 0.6, 0.8]),))
    for k in range(3):
        q = ref.align_hemispheres(np.array([ref.slerp(ref.IDENTITY, p, 0.5) for p in _unit(rng, 4)]))
        a, b = ref.squad_intermediates(np.arange(4.0), q)
        yield Case(f"random {k + 1}", (q[1], q[2], a[1], b[2], rng.uniform(0, 1, size=6)))


def _squad_weight_h(q0, q1, s0, s1, h):
    return ref.slerp(ref.slerp(q0, q1, h), ref.slerp(s0, s1, h), h)


def _squad_weight_no_2(q0, q1, s0, s1, h):
    h = np.asarray(h, dtype=float)
    return ref.slerp(ref.slerp(q0, q1, h), ref.slerp(s0, s1, h), h * (1 - h))


def _squad_flipping_slerps(q0, q1, s0, s1, h):
    h = np.asarray(h, dtype=float)
    return ref.slerp(ref.slerp(q0, q1, h), ref.slerp(s0, s1, h), 2 * h * (1 - h))


def _squad_pairing(q0, q1, s0, s1, h):
    h = np.asarray(h, dtype=float)
    return ref.slerp(ref.slerp(q0, s0, h, short_way=False), ref.slerp(q1, s1, h, short_way=False),
                     2 * h * (1 - h), short_way=False)


def _squad_swapped(q0, q1, s0, s1, h):
    return ref.squad(q0, q1, s1, s0, h)


SQUAD_HINT = r"""The quadratic with $w(0) = w(1) = 0$ is $w = c\,h(1-h)$, and $w'(0) = c = 2$:

$$\mathrm{squad}(q_0, q_1, s_0, s_1, h) = \mathrm{slerp}\big(\mathrm{slerp}(q_0, q_1, h),\;
\mathrm{slerp}(s_0, s_1, h),\; 2h(1-h)\big),$$

every slerp with `short_way=False` (Shoemake 1987)."""

SQUAD = Exercise(
    name="squad",
    allowed_reference=("slerp",),
    points=1,
    hint=SQUAD_HINT,
    oracle=ref.squad,
    cases=_squad_cases,
    compare=same_quaternion_rotation(atol=1e-8),
    misconceptions=(
        Misconception("outer weight h instead of 2h(1 - h)", "The outer slerp's weight 2h(1 - h) is 0 at both "
                      "ends, so the curve starts at q0 and ends at q1.", _squad_weight_h),
        Misconception("outer weight h(1 - h)", "The outer weight is 2h(1 - h); without the 2 the tangents at the "
                      "keys are wrong and the spline is not C1.", _squad_weight_no_2),
        Misconception("intermediates swapped", "s0 belongs to q0 and s1 to q1: the inner slerp is "
                      "slerp(s0, s1, h).", _squad_swapped),
        Misconception("flipping slerp inside squad", "A slerp that takes the short way flips its end point "
                      "to the antipode whenever the two inner results land on opposite hemispheres: the "
                      "curve jumps by 180° in mid-segment. Inside squad every slerp follows its arc as given "
                      "(ref.slerp(..., short_way=False)); only the keys are brought to one hemisphere, before "
                      "the intermediates are computed.", _squad_flipping_slerps),
        Misconception("wrong pairing (slerp(q0, s0, h), slerp(q1, s1, h))", "The inner slerps pair the ends "
                      "with each other and the intermediates with each other: slerp(q0, q1, h) and "
                      "slerp(s0, s1, h); your pairing ends at s0, not at q1.", _squad_pairing),
    ),
)


PREDICT_SQUAD_JUMP = prediction(
    "predict_squad_jump", "b", points=1, choices=["a", "b", "c"],
    wrong={"a": "Each inner slerp is smooth on its own, but a short-way slerp changes the sign of its end point "
                "when the dot product changes sign. What happens to the outer slerp at that moment?",
           "c": "At the keys the outer weight 2h(1 - h) is 0, so neighbouring segments meet exactly at the key. "
                "Look inside the segment, where the two inner results can cross hemispheres."},
    hint="Follow the dot product of the two inner results, slerp(q0, q1, h) and slerp(s0, s1, h), along the "
         "segment: keys 150° apart are 75° apart on the sphere, and the intermediates lie beyond them.")

EXERCISES = [  # in notebook order
    BEZIER,
    HERMITE,
    INTERPOLATE_KEYS,
    SLERP_KEYS,
    SLERP_BEZIER,
    QUAT_EXP,
    SQUAD,
    PREDICT_SQUAD_JUMP,
]
