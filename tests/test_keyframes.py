"""Key-frame interpolation against independent oracles.

scipy's CubicHermiteSpline (Hermite, Catmull-Rom), scipy's Slerp (piecewise
slerp), Bernstein polynomials (Bezier), and interpolation properties: keys are
hit exactly, splines are C1 (finite differences), squad's angular velocity is
continuous at the keys, every quaternion has unit norm.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicHermiteSpline
from scipy.spatial.transform import Rotation, Slerp
from scipy.special import comb

import artanim_ref as ref

RNG = np.random.default_rng(4)


def _random_quats(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _to_scipy(q):
    return Rotation.from_quat(np.roll(q, -1, axis=-1))


def _from_scipy(r):
    return np.roll(r.as_quat(), 1, axis=-1)


def _same_rotation(p, q, atol=1e-9):
    return np.allclose(np.abs(np.sum(p * q, axis=-1)), 1.0, atol=atol)


def _uneven_times(rng, n):
    return np.cumsum(rng.uniform(0.2, 2.5, size=n)) - 1.0


# --------------------------------------------------------------------------- Hermite and Bezier


def test_hermite_matches_scipy_on_one_segment():
    p0, m0, p1, m1 = 0.3, -2.0, 1.7, 0.5
    s = np.linspace(0, 1, 41)
    spline = CubicHermiteSpline([0.0, 1.0], [p0, p1], [m0, m1])
    np.testing.assert_allclose(ref.hermite(p0, m0, p1, m1, s), spline(s), atol=1e-12)


def test_hermite_end_values_and_tangents():
    p0, m0, p1, m1 = RNG.normal(size=4)
    assert ref.hermite(p0, m0, p1, m1, 0.0) == pytest.approx(p0)
    assert ref.hermite(p0, m0, p1, m1, 1.0) == pytest.approx(p1)
    eps = 1e-6
    d0 = (ref.hermite(p0, m0, p1, m1, eps) - ref.hermite(p0, m0, p1, m1, -eps)) / (2 * eps)
    d1 = (ref.hermite(p0, m0, p1, m1, 1 + eps) - ref.hermite(p0, m0, p1, m1, 1 - eps)) / (2 * eps)
    assert d0 == pytest.approx(m0, abs=1e-6)
    assert d1 == pytest.approx(m1, abs=1e-6)


def test_hermite_basis_partition_of_unity_for_positions():
    h = ref.hermite_basis(np.linspace(0, 1, 11))
    np.testing.assert_allclose(h[:, 0] + h[:, 2], 1.0, atol=1e-12)


def test_hermite_broadcasts_vector_points():
    p0, m0, p1, m1 = RNG.normal(size=(4, 3))
    s = np.linspace(0, 1, 5)[:, None]
    out = ref.hermite(p0, m0, p1, m1, s)
    assert out.shape == (5, 3)
    for d in range(3):
        spline = CubicHermiteSpline([0.0, 1.0], [p0[d], p1[d]], [m0[d], m1[d]])
        np.testing.assert_allclose(out[:, d], spline(s[:, 0]), atol=1e-12)


@pytest.mark.parametrize("degree", [1, 2, 3, 5])
def test_bezier_equals_bernstein_form(degree):
    b = RNG.normal(size=(degree + 1, 2))
    s = np.linspace(0, 1, 23)
    bernstein = sum(comb(degree, i) * s[:, None] ** i * (1 - s[:, None]) ** (degree - i) * b[i]
                    for i in range(degree + 1))
    np.testing.assert_allclose(ref.bezier(b, s), bernstein, atol=1e-12)


def test_bezier_scalar_channel_and_shapes():
    b = np.array([0.0, 1.0, 3.0, 2.0])
    assert ref.bezier(b, 0.5).shape == ()
    assert ref.bezier(b, np.zeros((2, 3))).shape == (2, 3)
    assert ref.bezier(b, 0.0) == 0.0 and ref.bezier(b, 1.0) == 2.0


def test_hermite_to_bezier_is_the_same_curve():
    p0, m0, p1, m1 = RNG.normal(size=4)
    s = np.linspace(0, 1, 17)
    np.testing.assert_allclose(ref.bezier(ref.hermite_to_bezier(p0, m0, p1, m1), s),
                               ref.hermite(p0, m0, p1, m1, s), atol=1e-12)


# --------------------------------------------------------------------------- keyed channels


def _central_tangents(times, values):
    """Catmull-Rom tangents written from the definition, one key at a time."""
    v = []
    for k in range(len(times)):
        lo, hi = max(k - 1, 0), min(k + 1, len(times) - 1)
        v.append((values[hi] - values[lo]) / (times[hi] - times[lo]))
    return np.array(v)


def test_catmull_rom_tangents_definition_non_uniform():
    times = _uneven_times(RNG, 7)
    values = RNG.normal(size=7)
    np.testing.assert_allclose(ref.catmull_rom_tangents(times, values), _central_tangents(times, values))


def test_catmull_rom_interpolation_matches_scipy_non_uniform():
    times = _uneven_times(RNG, 6)
    values = RNG.normal(size=6)
    spline = CubicHermiteSpline(times, values, _central_tangents(times, values))
    t = np.linspace(times[0], times[-1], 301)
    np.testing.assert_allclose(ref.interpolate_keys(times, values, t, "catmull_rom"), spline(t), atol=1e-10)


def test_linear_matches_numpy_interp_and_clamps():
    times = _uneven_times(RNG, 5)
    values = RNG.normal(size=5)
    t = np.linspace(times[0] - 3, times[-1] + 3, 200)
    np.testing.assert_allclose(ref.interpolate_keys(times, values, t, "linear"), np.interp(t, times, values),
                               atol=1e-12)


def test_step_holds_the_previous_key():
    times = np.array([0.0, 1.0, 3.0])
    values = np.array([5.0, -1.0, 2.0])
    t = np.array([-1.0, 0.0, 0.5, 1.0, 2.9, 3.0, 10.0])
    np.testing.assert_array_equal(ref.interpolate_keys(times, values, t, "step"), [5, 5, 5, -1, -1, 2, 2])


@pytest.mark.parametrize("method", ["step", "linear", "catmull_rom"])
def test_every_method_hits_the_keys(method):
    times = _uneven_times(RNG, 6)
    values = RNG.normal(size=(6, 2))
    np.testing.assert_allclose(ref.interpolate_keys(times, values, times, method), values, atol=1e-12)


@pytest.mark.parametrize("method", ["linear", "catmull_rom"])
def test_clamped_outside_the_key_range(method):
    times = np.array([1.0, 2.0, 4.0])
    values = np.array([0.0, 3.0, -1.0])
    out = ref.interpolate_keys(times, values, np.array([-5.0, 0.99, 4.01, 9.0]), method)
    np.testing.assert_allclose(out, [0.0, 0.0, -1.0, -1.0])


def test_catmull_rom_is_c1_at_interior_keys():
    times = _uneven_times(RNG, 6)
    values = RNG.normal(size=6)
    eps = 1e-6
    for tk in times[1:-1]:
        left = (ref.interpolate_keys(times, values, tk, "catmull_rom")
                - ref.interpolate_keys(times, values, tk - eps, "catmull_rom")) / eps
        right = (ref.interpolate_keys(times, values, tk + eps, "catmull_rom")
                 - ref.interpolate_keys(times, values, tk, "catmull_rom")) / eps
        assert left == pytest.approx(right, abs=1e-4)


def test_linear_is_not_c1():
    times, values = np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0, 0.0])
    eps = 1e-6
    left = (ref.interpolate_keys(times, values, 1.0) - ref.interpolate_keys(times, values, 1 - eps)) / eps
    right = (ref.interpolate_keys(times, values, 1 + eps) - ref.interpolate_keys(times, values, 1.0)) / eps
    assert left == pytest.approx(1.0) and right == pytest.approx(-1.0)


def test_single_key_is_constant():
    out = ref.interpolate_keys([2.0], [[1.0, 2.0]], np.array([0.0, 5.0]), "catmull_rom")
    np.testing.assert_array_equal(out, [[1.0, 2.0], [1.0, 2.0]])


def test_key_segments_local_parameter():
    k, s = ref.key_segments([0.0, 2.0, 3.0], np.array([-1.0, 0.0, 1.0, 2.0, 2.5, 3.0, 4.0]))
    np.testing.assert_array_equal(k, [0, 0, 0, 1, 1, 1, 1])
    np.testing.assert_allclose(s, [0, 0, 0.5, 0, 0.5, 1, 1])


@pytest.mark.parametrize("bad", [
    dict(times=[0.0, 0.0, 1.0], values=[1.0, 2.0, 3.0]),
    dict(times=[1.0, 0.0], values=[1.0, 2.0]),
    dict(times=[0.0, 1.0], values=[1.0, 2.0, 3.0]),
    dict(times=[[0.0, 1.0]], values=[1.0, 2.0]),
    dict(times=[0.0, 1.0], values=[1.0, np.nan]),
    dict(times=[], values=[]),
])
def test_bad_keys_raise(bad):
    with pytest.raises(ValueError):
        ref.interpolate_keys(bad["times"], bad["values"], 0.5, "catmull_rom")


def test_unknown_method_raises():
    with pytest.raises(ValueError, match="method"):
        ref.interpolate_keys([0, 1], [0, 1], 0.5, "cubic")


def test_bezier_bad_input_raises():
    with pytest.raises(ValueError):
        ref.bezier(3.0, 0.5)
    with pytest.raises(ValueError):
        ref.bezier([0.0, 1.0], np.nan)


# --------------------------------------------------------------------------- orientation channels


def test_slerp_keys_matches_scipy_slerp():
    times = _uneven_times(RNG, 6)
    quats = _random_quats(RNG, 6)
    t = np.linspace(times[0], times[-1], 257)
    expected = _from_scipy(Slerp(times, _to_scipy(quats))(t))
    assert _same_rotation(ref.slerp_keys(times, quats, t), expected)


def test_slerp_keys_takes_the_short_way_with_sign_flipped_keys():
    times = np.array([0.0, 1.0, 2.0])
    quats = np.array([ref.axis_angle_to_quat([0, 0, 1], a) for a in (0.0, 0.5, 1.0)])
    quats[1] *= -1
    mid = ref.slerp_keys(times, quats, 0.5)
    assert _same_rotation(mid, ref.axis_angle_to_quat([0, 0, 1], 0.25))


def test_slerp_keys_hits_keys_unit_norm_and_clamps():
    times = _uneven_times(RNG, 5)
    quats = _random_quats(RNG, 5)
    assert _same_rotation(ref.slerp_keys(times, quats, times), quats)
    t = np.linspace(times[0] - 1, times[-1] + 1, 99)
    np.testing.assert_allclose(np.linalg.norm(ref.slerp_keys(times, quats, t), axis=-1), 1.0, atol=1e-12)
    assert _same_rotation(ref.slerp_keys(times, quats, times[-1] + 5), quats[-1])


def test_squad_end_points_and_reduces_to_slerp():
    q0, q1 = _random_quats(RNG, 2)
    q1 = q1 if q0 @ q1 >= 0 else -q1
    assert _same_rotation(ref.squad(q0, q1, q0, q1, 0.0), q0)
    assert _same_rotation(ref.squad(q0, q1, q0, q1, 1.0), q1)
    h = np.linspace(0, 1, 11)
    # inner control points on the q0-q1 arc: the middle of the curve is the middle of that arc
    assert _same_rotation(ref.squad(q0, q1, ref.slerp(q0, q1, 1 / 3), ref.slerp(q0, q1, 2 / 3), 0.5),
                          ref.slerp(q0, q1, 0.5))
    assert np.allclose(np.linalg.norm(ref.squad(q0, q1, q0, q1, h), axis=-1), 1.0)


def _body_rate(times, quats, t_eval, eps=1e-6, f=ref.squad_keys):
    """One-sided finite-difference angular velocities (world frame) on both sides of t_eval."""
    q = f(times, quats, np.array([t_eval - eps, t_eval, t_eval + eps]))
    left = 2 * ref.quat_log(ref.quat_canonical(ref.quat_mul(q[1], ref.quat_inv(q[0])))) / eps
    right = 2 * ref.quat_log(ref.quat_canonical(ref.quat_mul(q[2], ref.quat_inv(q[1])))) / eps
    return left, right


@pytest.mark.parametrize("uneven", [False, True])
def test_squad_keys_angular_velocity_continuous_at_keys(uneven):
    rng = np.random.default_rng(11)
    times = _uneven_times(rng, 6) if uneven else np.arange(6.0)
    quats = ref.align_hemispheres(_random_quats(rng, 6))
    # keep neighbouring keys within 120° so that every log is far from π
    quats = np.array([ref.slerp(quats[0], q, 0.3) for q in quats])
    for tk in times[1:-1]:
        left, right = _body_rate(times, quats, tk)
        np.testing.assert_allclose(left, right, atol=2e-4)


def test_slerp_keys_angular_velocity_jumps_at_keys():
    times = np.arange(3.0)
    quats = np.array([ref.IDENTITY, ref.axis_angle_to_quat([1, 0, 0], 1.0),
                      ref.axis_angle_to_quat([0, 1, 0], 1.0)])
    left, right = _body_rate(times, quats, 1.0, f=ref.slerp_keys)
    assert np.linalg.norm(left - right) > 0.5


def test_squad_keys_hits_keys_and_uniform_intermediates_are_shoemakes():
    rng = np.random.default_rng(5)
    times = np.arange(5.0) * 0.7
    quats = ref.align_hemispheres(_random_quats(rng, 5))
    assert _same_rotation(ref.squad_keys(times, quats, times), quats)
    a, b = ref.squad_intermediates(times, quats)
    for k in range(1, 4):
        qi = ref.quat_inv(quats[k])
        s = ref.quat_mul(quats[k], ref.quat_exp(-(ref.quat_log(ref.quat_mul(qi, quats[k + 1]))
                                                  + ref.quat_log(ref.quat_mul(qi, quats[k - 1]))) / 4))
        assert _same_rotation(a[k], s) and _same_rotation(b[k], s)
    t = np.linspace(-1, 4, 77)
    np.testing.assert_allclose(np.linalg.norm(ref.squad_keys(times, quats, t), axis=-1), 1.0, atol=1e-12)


def test_squad_keys_of_two_keys_is_slerp():
    q = _random_quats(np.random.default_rng(2), 2)
    t = np.linspace(0, 2, 9)
    assert _same_rotation(ref.squad_keys([0.0, 2.0], q, t), ref.slerp(q[0], q[1], t / 2))


def test_squad_keys_works_while_notebook_04_is_graded(tmp_path):
    # 04 seals its exercises quat_exp and squad in the student's kernel; its squad demos call squad_keys there
    # with the student's squad
    import json
    import subprocess
    import sys

    from autograder.seal import write_sealed_reference

    write_sealed_reference("04_keyframes", tmp_path)
    times, keys = [0.0, 1.0, 2.5, 3.0], [[1.0, 0, 0, 0], [0.8, 0.6, 0, 0], [0.0, 0.6, 0.8, 0], [0.6, 0, 0, 0.8]]
    code = f"""import json, numpy as np, artanim_ref as ref
try:
    ref.quat_exp([0.0, 0.0, 0.0])
    sealed = False
except Exception:
    sealed = True
def segment(q0, q1, s0, s1, h):   # a student's squad (ref.squad is sealed too)
    return ref.slerp(ref.slerp(q0, q1, h, short_way=False), ref.slerp(s0, s1, h, short_way=False),
                     2 * h * (1 - h), short_way=False)
q = ref.squad_keys({times}, np.array({keys}), np.linspace(0, 3, 13), segment=segment)
print(json.dumps({{"sealed": sealed, "q": q.tolist()}}))"""
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env={"PYTHONPATH": str(tmp_path)},
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    out = json.loads(done.stdout)
    assert out["sealed"]
    np.testing.assert_allclose(out["q"], ref.squad_keys(times, np.array(keys), np.linspace(0, 3, 13)), atol=1e-14)


def test_align_hemispheres_keeps_rotations_and_makes_dots_positive():
    q = _random_quats(RNG, 8)
    a = ref.align_hemispheres(q)
    assert _same_rotation(a, q)
    assert np.all(np.sum(a[1:] * a[:-1], axis=-1) >= 0)


def test_angular_velocity_of_constant_spin():
    times = np.linspace(0, 2, 21)
    quats = ref.axis_angle_to_quat(np.array([0.0, 0.6, 0.8]), 1.5 * times)
    t_mid, omega = ref.angular_velocity(times, quats)
    np.testing.assert_allclose(t_mid, 0.5 * (times[1:] + times[:-1]))
    np.testing.assert_allclose(omega, np.tile([0.0, 0.9, 1.2], (20, 1)), atol=1e-12)


def test_quaternion_channels_reject_bad_input():
    with pytest.raises(ValueError):
        ref.slerp_keys([0.0, 1.0], [[2.0, 0, 0, 0], [1.0, 0, 0, 0]], 0.5)
    with pytest.raises(ValueError):
        ref.squad_keys([0.0, 1.0], [[1.0, 0, 0]] * 2, 0.5)
    with pytest.raises(ValueError):
        ref.slerp_keys([0.0, 1.0, 2.0], _random_quats(RNG, 2), 0.5)


# --------------------------------------------------------------------------- squad never flips inside a segment


def _keys_with_steps(rng, n, step):
    """n key quaternions, each `step` radians from the previous one about a random axis."""
    keys = [ref.IDENTITY]
    for _ in range(n - 1):
        keys.append(ref.quat_mul(ref.axis_angle_to_quat(rng.normal(size=3), step), keys[-1]))
    return np.array(keys)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), step_deg=st.floats(10.0, 170.0), uneven=st.booleans())
def test_squad_keys_never_jumps_for_keys_up_to_170_degrees_apart(seed, step_deg, uneven):
    # Shoemake 1987: only the keys are brought to one hemisphere; the slerps inside the construction must not
    # take the short way, or the outer slerp flips to the antipode halfway through a segment (a 180° jump).
    rng = np.random.default_rng(seed)
    keys = _keys_with_steps(rng, 5, np.radians(step_deg))
    keys[rng.uniform(size=5) < 0.5] *= -1.0           # any stored signs
    times = _uneven_times(rng, 5) if uneven else np.arange(5.0)
    t = np.arange(times[0], times[-1], 1e-3)
    q = ref.squad_keys(times, keys, t)
    largest_step = np.degrees(ref.quat_angle(q[:-1], q[1:])).max()
    # A segment of duration d turns by at most step_deg; squad's speed peaks below twice its mean, so a
    # sample 1e-3 later is at most 2 step_deg 1e-3 / d away (the flip of the report is a jump of 10° or more).
    bound = max(1.0, 2.0 * step_deg * 1e-3 / np.diff(times).min())
    assert largest_step < bound, f"squad jumps by {largest_step:.1f}° between samples 1e-3 apart (bound {bound:.2f}°)"


def test_squad_keys_with_120_degree_steps_is_continuous():
    # the case of the report: keys 120° apart, jumps at t = 1.5 and t = 2.5 before the fix
    keys = _keys_with_steps(np.random.default_rng(0), 5, np.radians(120.0))
    t = np.arange(0.0, 4.0, 1e-3)
    q = ref.squad_keys(np.arange(5.0), keys, t)
    assert np.degrees(ref.quat_angle(q[:-1], q[1:])).max() < 1.0


def test_squad_inner_slerps_follow_the_arc_as_given():
    # s0 on the far hemisphere of q0: squad must still start at q0 along the direct arc, which equals
    # q0 (q0* s0)^t with the log taken of the unflipped product (an independent construction by exp/log)
    q0 = ref.IDENTITY
    q1 = ref.axis_angle_to_quat([0, 0, 1], 1.0)
    s0 = -ref.axis_angle_to_quat([1, 0, 0], 0.4)        # q0 · s0 < 0
    s1 = ref.axis_angle_to_quat([0, 1, 0], 0.3)

    def arc(p, q, u):
        rel = ref.quat_mul(ref.quat_conj(p), q)
        angle = np.arccos(np.clip(rel[..., :1], -1, 1))
        axis = rel[..., 1:] / np.linalg.norm(rel[..., 1:], axis=-1, keepdims=True)
        u = np.asarray(u)[..., None]
        return ref.quat_mul(p, np.concatenate([np.cos(u * angle), np.sin(u * angle) * axis], axis=-1))

    h = np.linspace(0.05, 0.95, 7)
    expected = arc(arc(q0, q1, h), arc(s0, s1, h), 2 * h * (1 - h))
    np.testing.assert_allclose(ref.squad(q0, q1, s0, s1, h), expected, atol=1e-12)


# --------------------------------------------------------------------------- spherical Bezier (slerp de Casteljau)


@pytest.mark.parametrize("degree", [1, 2, 3, 5])
def test_slerp_bezier_about_one_axis_is_the_bezier_of_the_angles(degree):
    # rotations about one fixed axis compose by adding angles, so on that great circle slerp is lerp of the
    # angle, and the spherical curve is the rotation by the scalar Bezier (Bernstein form) of the key angles
    rng = np.random.default_rng(degree)
    axis = rng.normal(size=3)
    angles = np.cumsum(rng.uniform(-3.0, 3.0, size=degree + 1))   # neighbours less than 180° apart
    s = np.linspace(0, 1, 13)
    bernstein = sum(comb(degree, i) * s**i * (1 - s) ** (degree - i) * angles[i] for i in range(degree + 1))
    got = ref.slerp_bezier(ref.axis_angle_to_quat(axis, angles), s)
    assert _same_rotation(got, ref.axis_angle_to_quat(axis, bernstein))


def test_slerp_bezier_of_two_points_is_scipy_slerp_and_signs_do_not_matter():
    q = _random_quats(np.random.default_rng(9), 4)
    s = np.linspace(0, 1, 9)
    expected = _from_scipy(Slerp([0.0, 1.0], _to_scipy(q[:2]))(s))
    assert _same_rotation(ref.slerp_bezier(q[:2], s), expected)
    flipped = q * np.array([1.0, -1.0, 1.0, -1.0])[:, None]
    assert _same_rotation(ref.slerp_bezier(flipped, s), ref.slerp_bezier(q, s))


def test_slerp_bezier_ends_at_the_end_points_with_unit_norm_and_shape():
    q = _random_quats(np.random.default_rng(10), 4)
    q = ref.align_hemispheres(q)
    assert np.allclose(ref.slerp_bezier(q, 0.0), q[0]) and np.allclose(ref.slerp_bezier(q, 1.0), q[-1])
    s = np.random.default_rng(1).uniform(size=(3, 5))
    out = ref.slerp_bezier(q, s)
    assert out.shape == (3, 5, 4)
    np.testing.assert_allclose(np.linalg.norm(out, axis=-1), 1.0, atol=1e-12)


def test_slerp_bezier_starts_towards_the_second_control_point():
    # the tangent at s = 0 lies along the arc from b0 to b1 (as for a Euclidean Bezier curve)
    q = ref.align_hemispheres(_random_quats(np.random.default_rng(12), 4))
    eps = 1e-6
    start = ref.quat_log(ref.quat_mul(ref.quat_inv(q[0]), ref.slerp_bezier(q, eps)))
    towards = ref.quat_log(ref.quat_mul(ref.quat_inv(q[0]), q[1]))
    cos = start @ towards / (np.linalg.norm(start) * np.linalg.norm(towards))
    assert cos > 1 - 1e-6


def test_slerp_bezier_bad_input_raises():
    with pytest.raises(ValueError):
        ref.slerp_bezier(np.zeros((3, 4)), 0.5)
    with pytest.raises(ValueError):
        ref.slerp_bezier(ref.IDENTITY, 0.5)
