"""Suite of notebook 03 (quaternion algebra).

Every exercise has its named edge cases first (identity, w = 0, tiny angles,
near 180°, antipodal and long-way slerp, non-unit inputs), then seeded random
cases. Rotation-valued answers are compared up to sign
(:func:`same_quaternion_rotation`); algebraic ones (product, conjugate,
inverse of non-unit quaternions, rotated vectors, matrices) element-wise.
Each misconception's wrong variant differs from the reference on at least one
case, so a student who makes that mistake is told which one it is.
"""

from __future__ import annotations

import numpy as np

import artanim_ref as ref
from autograder.compare import allclose, same_quaternion_rotation
from autograder.exercise import Case, Comparison, Exercise, Misconception, prediction
from autograder.hints import XYZW_HINT

ASSIGNMENT = "03_quaternions"

I, J, K = np.eye(4)[1], np.eye(4)[2], np.eye(4)[3]
E = ref.IDENTITY.copy()


# --------------------------------------------------------------------------- random inputs


def _unit(rng) -> np.ndarray:
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def _nonunit(rng) -> np.ndarray:
    return _unit(rng) * rng.uniform(0.3, 3.0)


def _aa(axis, angle) -> np.ndarray:
    return ref.axis_angle_to_quat(np.asarray(axis, dtype=float), angle)


# --------------------------------------------------------------------------- misreadings shared by several exercises


def _read_xyzw(q):
    """The quaternion a student means when reading a (w, x, y, z) array as (x, y, z, w)."""
    return np.roll(np.asarray(q, dtype=float), 1, axis=-1)


def _write_xyzw(q):
    """A (w, x, y, z) quaternion written out in (x, y, z, w) order."""
    return np.roll(np.asarray(q, dtype=float), -1, axis=-1)




# --------------------------------------------------------------------------- quat_mul


def _mul_cases(rng):
    yield Case("identity ⊗ q", (E, _nonunit(rng)))
    yield Case("q ⊗ identity", (_nonunit(rng), E))
    yield Case("i ⊗ j = k", (I, J))
    yield Case("j ⊗ i = -k", (J, I))
    yield Case("pure quaternions (w = 0)", (np.array([0.0, 1.0, 2.0, -1.0]), np.array([0.0, -0.5, 0.3, 2.0])))
    yield Case("same axis (these commute)", (_aa([1, 2, 3], 0.4), _aa([1, 2, 3], -1.3)))
    yield Case("non-unit inputs", (np.array([2.0, 0.0, 1.0, 0.0]), np.array([0.5, 1.0, 0.0, -1.0])))
    yield Case("batched: (3, 4) times (3, 4)", (np.array([E, I, J]), np.array([J, J, I])))
    for k in range(6):
        yield Case(f"random {k + 1}", (_nonunit(rng), _nonunit(rng)))


def _mul_reversed(p, q):
    return ref.quat_mul(q, p)


def _mul_xyzw(p, q):
    return _write_xyzw(ref.quat_mul(_read_xyzw(p), _read_xyzw(q)))


QUAT_MUL = Exercise(
    name="quat_mul",
    points=2,
    oracle=ref.quat_mul,
    cases=_mul_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("reversed product order", "You computed q ⊗ p: the product is not commutative, "
                      "and the cross-product term is v_p × v_q, in that order.", _mul_reversed),
        Misconception("xyzw order", XYZW_HINT, _mul_xyzw),
    ),
)


# --------------------------------------------------------------------------- quat_conj


def _conj_cases(rng):
    yield Case("identity", (E,))
    yield Case("pure quaternion (w = 0)", (np.array([0.0, 1.0, -2.0, 3.0]),))
    yield Case("non-unit", (np.array([2.0, 1.0, 0.0, -1.0]),))
    yield Case("batched: shape (2, 4)", (np.array([[1.0, 2.0, 3.0, 4.0], [0.0, -1.0, 0.5, 2.0]]),))
    for k in range(4):
        yield Case(f"random {k + 1}", (_nonunit(rng),))


def _conj_negated_scalar(q):
    q = np.asarray(q, dtype=float)
    return q * np.array([-1.0, 1.0, 1.0, 1.0])


def _conj_xyzw(q):
    return _write_xyzw(ref.quat_conj(_read_xyzw(q)))


def _conj_normalized(q):
    return ref.quat_conj(q) / ref.quat_norm(q)


QUAT_CONJ = Exercise(
    name="quat_conj",
    points=1,
    oracle=ref.quat_conj,
    cases=_conj_cases,
    compare=allclose(atol=1e-12),
    misconceptions=(
        Misconception("negated scalar part", "The conjugate keeps w and negates the vector part: (w, -v).",
                      _conj_negated_scalar),
        Misconception("xyzw order", XYZW_HINT, _conj_xyzw),
        Misconception("normalized", "The conjugate does not change the norm; do not divide by |q|.",
                      _conj_normalized),
    ),
)


# --------------------------------------------------------------------------- quat_inv


def _inv_cases(rng):
    yield Case("identity", (E,))
    yield Case("unit quaternion (inverse = conjugate)", (_aa([0, 1, 1], 1.2),))
    yield Case("pure unit quaternion (w = 0)", (np.array([0.0, 0.6, 0.0, 0.8]),))
    yield Case("|q| = 2", (np.array([2.0, 0.0, 0.0, 0.0]),))
    yield Case("|q| = 0.5, w = 0", (np.array([0.0, 0.3, 0.4, 0.0]),))
    yield Case("non-unit rotation", (3.0 * _aa([1, -1, 2], 2.5),))
    yield Case("batched: shape (2, 4), |q| = 2 and 0.5", (np.array([[2.0, 0.0, 0.0, 0.0], [0.0, 0.3, 0.4, 0.0]]),))
    for k in range(5):
        yield Case(f"random non-unit {k + 1}", (_nonunit(rng),))


def _inv_slide(q):
    return ref.quat_conj(q) / ref.quat_norm(q)[..., None]


def _inv_conj_only(q):
    return ref.quat_conj(q)


def _inv_no_conj(q):
    q = np.asarray(q, dtype=float)
    return q / np.sum(q * q, axis=-1, keepdims=True)


QUAT_INV = Exercise(
    name="quat_inv",
    points=1,
    oracle=ref.quat_inv,
    cases=_inv_cases,
    compare=allclose(atol=1e-12),
    misconceptions=(
        Misconception("the slide's inverse (divided by the norm, not its square)",
                      "The slide's q*/|q| is wrong: q* q = |q|², so the inverse is q*/|q|² (check q⁻¹ ⊗ q = 1).",
                      _inv_slide),
        Misconception("conjugate only (not normalized)", "q* is the inverse only when |q| = 1; "
                      "divide by |q|² for other quaternions.", _inv_conj_only),
        Misconception("not conjugated", "Negate the vector part: the inverse is (w, -v)/|q|².", _inv_no_conj),
    ),
)


# --------------------------------------------------------------------------- axis_angle_to_quat


def _aa_cases(rng):
    # First case: the one student_or_reference tries, so it must catch most mistakes.
    yield Case("90° about z", (np.array([0.0, 0.0, 1.0]), np.pi / 2))
    yield Case("zero angle (identity)", (np.array([0.0, 0.0, 1.0]), 0.0))
    yield Case("180° about x (w = 0)", (np.array([1.0, 0.0, 0.0]), np.pi))
    yield Case("tiny angle 1e-8", (np.array([0.0, 1.0, 0.0]), 1e-8))
    yield Case("near 180°", (np.array([1.0, 1.0, 0.0]) / np.sqrt(2), np.pi - 1e-6))
    yield Case("negative angle", (np.array([0.0, 0.0, 1.0]), -np.pi / 3))
    yield Case("non-unit axis (0, 0, 3)", (np.array([0.0, 0.0, 3.0]), 1.0))
    for k in range(6):
        yield Case(f"random {k + 1}", (rng.normal(size=3) * rng.uniform(0.5, 2.0), float(rng.uniform(-np.pi, np.pi))))


def _aa_degrees(axis, angle):
    return ref.axis_angle_to_quat(axis, np.radians(angle))


def _aa_full_angle(axis, angle):
    return ref.axis_angle_to_quat(axis, 2.0 * np.asarray(angle))


def _aa_axis_not_normalized(axis, angle):
    half = 0.5 * np.asarray(angle, dtype=float)
    return np.concatenate([np.cos(half)[..., None], np.sin(half)[..., None] * np.asarray(axis, dtype=float)], -1)


def _aa_xyzw(axis, angle):
    return _write_xyzw(ref.axis_angle_to_quat(axis, angle))


AXIS_ANGLE_TO_QUAT = Exercise(
    name="axis_angle_to_quat",
    points=1,
    oracle=ref.axis_angle_to_quat,
    cases=_aa_cases,
    compare=same_quaternion_rotation(atol=1e-9),
    misconceptions=(
        Misconception("degrees for radians", "The angle is already in radians; do not convert it.", _aa_degrees),
        Misconception("full angle instead of half", "q = (cos(θ/2), sin(θ/2) r): use half the angle.",
                      _aa_full_angle),
        Misconception("axis not normalized", "Normalize the axis first: only a unit axis gives |q| = 1.",
                      _aa_axis_not_normalized),
        Misconception("xyzw order", XYZW_HINT, _aa_xyzw),
    ),
)


# --------------------------------------------------------------------------- quat_to_axis_angle


def same_axis_angle(atol: float = 1e-7):
    """``(axis, angle)`` answers compared by the rotation they describe; the axis must be a unit vector.

    Any equivalent answer passes: ``(-axis, -angle)``, ``angle + 2π``, or any
    axis when the angle is 0.
    """
    same = same_quaternion_rotation(atol)

    def compare(expected, received, case: Case) -> Comparison:
        if not isinstance(received, (tuple, list)) or len(received) != 2:
            return Comparison(False, "expected a tuple (axis, angle)")
        try:
            axis = np.asarray(received[0], dtype=float)
            angle = np.asarray(received[1], dtype=float)
        except (TypeError, ValueError):
            return Comparison(False, "axis and angle must be numbers")
        want_axis, want_angle = np.shape(expected[0]), np.shape(expected[1])
        if axis.shape != want_axis or angle.shape != want_angle:
            return Comparison(False, f"expected an axis of shape {want_axis} and an angle of shape {want_angle}, "
                                     f"got shapes {axis.shape} and {angle.shape}")
        if not (np.all(np.isfinite(axis)) and np.all(np.isfinite(angle))):
            return Comparison(False, "the answer contains NaN or inf")
        norm = np.linalg.norm(axis, axis=-1)
        if np.any(np.abs(norm - 1.0) > 1e-6):
            return Comparison(False, f"the axis must be a unit vector (|axis| = {np.max(norm):.6g})")
        verdict = same(ref.axis_angle_to_quat(*expected), ref.axis_angle_to_quat(axis, angle), case)
        tiny = np.abs(np.asarray(expected[1], dtype=float)) < 1e-4
        if verdict.ok and np.any(tiny):
            reduced = np.abs((angle + np.pi) % (2 * np.pi) - np.pi)   # angle + 2πk and -angle are equivalent
            want = np.abs(np.asarray(expected[1], dtype=float))
            if np.any(tiny & (np.abs(reduced - want) > 1e-6 * want + 1e-300)):
                return Comparison(False, f"the angle of a tiny rotation lost its digits: expected "
                                         f"{np.max(want):.6e} rad, received {np.max(reduced):.6e} rad")
        if verdict.ok:
            return verdict
        return Comparison(False, f"axis and angle describe a different rotation: {verdict.detail}")

    return compare


def _q2aa_cases(rng):
    yield Case("identity (any axis, angle 0)", (E,))
    yield Case("90° about z", (_aa([0, 0, 1], np.pi / 2),))
    yield Case("180° about x (w = 0)", (_aa([1, 0, 0], np.pi),))
    yield Case("w < 0 (the same rotation as -q)", (-_aa([0, 1, 0], 2.0),))
    yield Case("non-unit q (|q| = 2)", (2.0 * _aa([1, 1, 1], 1.0),))
    yield Case("tiny angle 1e-9", (_aa([0, 0, 1], 1e-9),))
    yield Case("small angle 1e-7 (arccos keeps 2 digits)", (_aa([1, 2, 2], 1e-7),))
    yield Case("near 180°", (_aa([1, -2, 0.5], np.pi - 1e-6),))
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
    return ref.quat_to_axis_angle(_read_xyzw(q))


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


# --------------------------------------------------------------------------- quat_rotate


def _rotate_cases(rng):
    yield Case("identity", (E, np.array([1.0, 2.0, 3.0])))
    yield Case("90° about z turns x into y", (_aa([0, 0, 1], np.pi / 2), np.array([1.0, 0.0, 0.0])))
    yield Case("180° about x (w = 0)", (_aa([1, 0, 0], np.pi), np.array([0.3, 1.0, -2.0])))
    yield Case("vector along the axis stays", (_aa([1, 1, 0], 1.0), np.array([2.0, 2.0, 0.0])))
    yield Case("zero vector", (_unit(rng), np.zeros(3)))
    yield Case("tiny angle", (_aa([0, 0, 1], 1e-8), np.array([1.0, 0.0, 0.0])))
    yield Case("non-unit q (|q| = 3)", (3.0 * _aa([0, 1, 0], np.pi / 2), np.array([1.0, 0.0, 0.0])))
    yield Case("-q rotates like q", (-_aa([1, 2, 3], 2.0), np.array([1.0, -1.0, 0.5])))
    for k in range(4):
        yield Case(f"random {k + 1}", (_unit(rng), rng.normal(size=3)))
    for k in range(2):
        yield Case(f"random non-unit {k + 1}", (_nonunit(rng), rng.normal(size=3)))


def _rotate_inverse(q, v):
    return ref.quat_rotate(ref.quat_conj(q), v)


def _rotate_xyzw(q, v):
    return ref.quat_rotate(_read_xyzw(q), v)


def _rotate_not_normalized(q, v):
    return ref.quat_norm(q)[..., None] ** 2 * ref.quat_rotate(q, v)


QUAT_ROTATE = Exercise(
    name="quat_rotate",
    points=2,
    oracle=ref.quat_rotate,
    cases=_rotate_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("inverse rotation (q⁻¹ p q)", "You rotated the wrong way: the rotation is q p q⁻¹, "
                      "with q on the left.", _rotate_inverse),
        Misconception("xyzw order", XYZW_HINT, _rotate_xyzw),
        Misconception("not normalized", "q p q* and the vector formula assume |q| = 1: normalize q first "
                      "(or use q⁻¹ = q*/|q|²).", _rotate_not_normalized),
    ),
)


# --------------------------------------------------------------------------- quat_to_matrix


def _to_matrix_cases(rng):
    yield Case("identity", (E,))
    yield Case("90° about z", (_aa([0, 0, 1], np.pi / 2),))
    yield Case("180° about x (w = 0)", (_aa([1, 0, 0], np.pi),))
    yield Case("tiny angle", (_aa([1, 2, 3], 1e-8),))
    yield Case("non-unit q (|q| = 2)", (2.0 * _aa([1, 0, 1], 1.0),))
    for k in range(4):
        yield Case(f"random {k + 1}", (_unit(rng),))
    for k in range(2):
        yield Case(f"random non-unit {k + 1}", (_nonunit(rng),))


def _to_matrix_transposed(q):
    return np.swapaxes(ref.quat_to_matrix(q), -1, -2)


def _to_matrix_xyzw(q):
    return ref.quat_to_matrix(_read_xyzw(q))


def _to_matrix_not_normalized(q):
    # The unit-quaternion formula applied to raw q: every non-identity term scales by |q|².
    n2 = ref.quat_norm(q)[..., None, None] ** 2
    return np.eye(3) + n2 * (ref.quat_to_matrix(q) - np.eye(3))


QUAT_TO_MATRIX = Exercise(
    name="quat_to_matrix",
    hint=r"""For a unit $q = (w, x, y, z)$ and column vectors,

$$R = \begin{pmatrix}
1 - 2y^2 - 2z^2 & 2xy - 2wz & 2xz + 2wy \\
2xy + 2wz & 1 - 2x^2 - 2z^2 & 2yz - 2wx \\
2xz - 2wy & 2yz + 2wx & 1 - 2x^2 - 2y^2
\end{pmatrix}.$$""",
    points=2,
    oracle=ref.quat_to_matrix,
    cases=_to_matrix_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("transposed matrix (the slide's row-vector form)", "That is the slide's matrix, for row "
                      "vectors v' = v M; for column vectors v' = R v use its transpose.", _to_matrix_transposed),
        Misconception("xyzw order", XYZW_HINT, _to_matrix_xyzw),
        Misconception("not normalized", "The formula with 2's holds for |q| = 1: normalize q first.",
                      _to_matrix_not_normalized),
    ),
)


# --------------------------------------------------------------------------- matrix_to_quat


def _from_matrix_cases(rng):
    yield Case("identity", (np.eye(3),))
    yield Case("90° about z", (ref.rot_z(np.pi / 2),))
    yield Case("180° about x (trace = -1)", (ref.rot_x(np.pi),))
    yield Case("180° about (1, 1, 0)/√2", (ref.quat_to_matrix(_aa([1, 1, 0], np.pi)),))
    yield Case("near 180°", (ref.quat_to_matrix(_aa([0.2, -1, 0.4], np.pi - 1e-7)),))
    yield Case("tiny angle", (ref.quat_to_matrix(_aa([1, 2, 3], 1e-8)),))
    for k in range(6):
        yield Case(f"random {k + 1}", (ref.quat_to_matrix(_unit(rng)),))


def _from_matrix_transposed(R):
    return ref.matrix_to_quat(np.swapaxes(R, -1, -2))


def _from_matrix_xyzw(R):
    return _write_xyzw(ref.matrix_to_quat(R))


MATRIX_TO_QUAT = Exercise(
    name="matrix_to_quat",
    hint=r"""Shepperd's method. From $R$: $4w^2 = 1 + \mathrm{tr}R$, $4x^2 = 1 + 2R_{00} - \mathrm{tr}R$ (likewise
$y, z$), $4wx = R_{21} - R_{12}$, $4wy = R_{02} - R_{20}$, $4wz = R_{10} - R_{01}$, $4xy = R_{01} + R_{10}$,
$4xz = R_{02} + R_{20}$, $4yz = R_{12} + R_{21}$. Find the largest of $w^2, x^2, y^2, z^2$ (compare
$\mathrm{tr}R, R_{00}, R_{11}, R_{22}$), take its square root, and divide the three products that contain it by
it: no small number is ever divided by.""",
    points=3,
    oracle=ref.matrix_to_quat,
    cases=_from_matrix_cases,
    compare=same_quaternion_rotation(atol=1e-9),
    misconceptions=(
        Misconception("transposed matrix", "You read R as the slide's row-vector matrix: x comes from "
                      "R[2,1] - R[1,2], not R[1,2] - R[2,1].", _from_matrix_transposed),
        Misconception("xyzw order", XYZW_HINT, _from_matrix_xyzw),
    ),
)


# --------------------------------------------------------------------------- quat_exp


def _exp_cases(rng):
    yield Case("zero vector (identity)", (np.zeros(3),))
    yield Case("tiny vector", (np.array([1e-9, 0.0, 2e-9]),))
    yield Case("|v| = π/2 (w = 0)", (np.array([0.0, 0.0, np.pi / 2]),))
    yield Case("|v| = π (q = -1)", (np.array([np.pi, 0.0, 0.0]),))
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
    return _write_xyzw(ref.quat_exp(v))


QUAT_EXP = Exercise(
    name="quat_exp",
    points=1,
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


# --------------------------------------------------------------------------- slerp


def _slerp_cases(rng):
    a, b = _aa([0, 0, 1], 0.2), _aa([1, 1, 0], 1.7)
    # First case: the one student_or_reference tries, so it must catch most mistakes.
    yield Case("identity to 90° about z, t = 0.3", (E, _aa([0, 0, 1], np.pi / 2), 0.3))
    yield Case("t = 0 gives q0", (a, b, 0.0))
    yield Case("t = 1 gives q1", (a, b, 1.0))
    yield Case("equal inputs", (b, b.copy(), 0.3))
    yield Case("nearly equal inputs", (b, ref.quat_normalize(b + 1e-10 * np.array([1.0, -1.0, 2.0, 0.5])), 0.5))
    yield Case("antipodal: q1 = -q0 (the same rotation)", (a, -a, 0.4))
    yield Case("q0 · q1 < 0: go the short way", (a, -b, 0.3))
    yield Case("q0 · q1 < 0, t = 0.8", (_aa([1, 0, 0], 0.5), -_aa([0, 1, 0], 2.5), 0.8))
    yield Case("rotations almost 180° apart", (E, _aa([0, 1, 1], np.pi - 1e-3), 0.25))
    for k in range(8):
        q0, q1 = _unit(rng), _unit(rng)
        yield Case(f"random {k + 1}", (q0, q1, float(rng.uniform(0.05, 0.95))))


def _slerp_long_way(q0, q1, t):
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    omega = np.arccos(np.clip(np.dot(q0, q1), -1.0, 1.0))
    with np.errstate(invalid="ignore", divide="ignore"):  # undefined for equal or antipodal inputs
        return (np.sin((1 - t) * omega) * q0 + np.sin(t * omega) * q1) / np.sin(omega)


def _slerp_lerp(q0, q1, t):
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    q1 = np.where(np.dot(q0, q1) < 0, -q1, q1)
    return (1 - t) * q0 + t * q1


def _slerp_reversed_t(q0, q1, t):
    return ref.slerp(q0, q1, 1.0 - np.asarray(t))


SLERP = Exercise(
    name="slerp",
    points=3,
    oracle=ref.slerp,
    cases=_slerp_cases,
    compare=same_quaternion_rotation(atol=1e-7),
    misconceptions=(
        Misconception("long-way slerp (no hemisphere check)", "When q0 · q1 < 0, replace q1 by -q1 (the same "
                      "rotation) so that the interpolation takes the short way.", _slerp_long_way),
        Misconception("nlerp instead of slerp", "Normalized lerp follows the same arc but not at constant "
                      "speed: use the sin((1-t)Ω)/sin Ω weights.", ref.nlerp),
        Misconception("lerp without normalization", "(1-t) q0 + t q1 is not a unit quaternion: use the "
                      "slerp weights.", _slerp_lerp),
        Misconception("t reversed", "t = 0 must give q0 and t = 1 must give q1.", _slerp_reversed_t),
    ),
)


PREDICT_SLIDE_INVERSE = prediction(
    "predict_slide_inverse", 2.5, points=1, tolerance=0.01,
    wrong={1.0: "That is what a true inverse gives. The slide divides q* by |q|, and q* q = |q|²: what is left?",
           6.25: "q* q = |q|² = 6.25, but the slide divides by |q| once."},
    hint="q* ⊗ q = (|q|², 0, 0, 0). Divide that by what the slide divides by.")

PREDICT_SLIDE_MATRIX = prediction(
    "predict_slide_matrix", "b", points=1, choices=["a", "b", "c", "d"],
    wrong={"a": "That is what R does. Compare M's entry (1, 0) with R's: 2xy - 2wz against 2xy + 2wz.",
           "c": "A 90° turn about z moves e_x; only the sign of the result is in question.",
           "d": "-e_x would be a half turn; this is a quarter turn."},
    hint="Write out M e_x, the first column of M, for w = z = 1/√2, x = y = 0.")

EXERCISES = [  # in notebook order
    AXIS_ANGLE_TO_QUAT,
    QUAT_TO_AXIS_ANGLE,
    QUAT_MUL,
    QUAT_CONJ,
    PREDICT_SLIDE_INVERSE,
    QUAT_INV,
    QUAT_ROTATE,
    QUAT_TO_MATRIX,
    PREDICT_SLIDE_MATRIX,
    QUAT_EXP,
    SLERP,
    MATRIX_TO_QUAT,
]
