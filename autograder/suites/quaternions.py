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
from autograder.exercise import Case, Exercise, Misconception, prediction
from autograder.hints import XYZW_HINT
from autograder.student.compare import allclose, same_quaternion_rotation
from autograder.suites._vary import Vary, axis_text
from autograder.suites._xyzw import read_xyzw, write_xyzw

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


def _turned(r, q) -> np.ndarray:
    """``q`` (``(..., 4)``) seen from a frame turned by the unit quaternion ``r``: r ⊗ q ⊗ r*.

    Norms, angles, w and products keep (r p r* ⊗ r q r* = r (p q) r*), so a named
    case turned so is the same case about other axes.
    """
    q = np.asarray(q, dtype=float)
    if np.array_equal(r, ref.IDENTITY):
        return q.copy()     # the public seed's teaching input, bit for bit
    r = np.broadcast_to(r, q.shape)
    return ref.quat_mul(ref.quat_mul(r, q), ref.quat_conj(r))


def _pure(v) -> np.ndarray:
    return np.concatenate([[0.0], np.asarray(v, dtype=float)])


# --------------------------------------------------------------------------- quat_mul


def _mul_cases(rng):
    yield Case("identity ⊗ q", (E, _nonunit(rng)))
    yield Case("q ⊗ identity", (_nonunit(rng), E))
    v = Vary(rng)
    r = v.quaternion()
    yield Case(v.name("i ⊗ j = k", "u ⊗ v = u × v (perpendicular pure unit quaternions)"),
               (_turned(r, I), _turned(r, J)))
    v = Vary(rng)
    r = v.quaternion()
    yield Case(v.name("j ⊗ i = -k", "v ⊗ u = -(u × v) (perpendicular pure unit quaternions)"),
               (_turned(r, J), _turned(r, I)))
    v = Vary(rng)
    yield Case("pure quaternions (w = 0)", (_pure(v.uniform([1.0, 2.0, -1.0], -2, 2, 3)),
                                            _pure(v.uniform([-0.5, 0.3, 2.0], -2, 2, 3))))
    v = Vary(rng)
    axis = v.direction([1.0, 2.0, 3.0])
    yield Case("same axis (these commute)", (_aa(axis, v.angle(0.4)), _aa(axis, v.angle(-1.3))))
    v = Vary(rng)
    yield Case("non-unit inputs", (v.uniform(np.array([2.0, 0.0, 1.0, 0.0]), -2, 2, 4),
                                   v.uniform(np.array([0.5, 1.0, 0.0, -1.0]), -2, 2, 4)))
    v = Vary(rng)
    r = v.quaternion()
    yield Case("batched: (3, 4) times (3, 4)", (_turned(r, np.array([E, I, J])), _turned(r, np.array([J, J, I]))))
    for k in range(6):
        yield Case(f"random {k + 1}", (_nonunit(rng), _nonunit(rng)))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("batched: (4, 4) times (4, 4)", (np.stack([_nonunit(rng) for _ in range(4)]),
                                                 np.stack([_nonunit(rng) for _ in range(4)])))


def _mul_reversed(p, q):
    return ref.quat_mul(q, p)


def _mul_xyzw(p, q):
    return write_xyzw(ref.quat_mul(read_xyzw(p), read_xyzw(q)))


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
    v = Vary(rng)
    yield Case(v.name("identity", "a real quaternion (w, 0, 0, 0)"), (v.scale(0.3, 3.0) * v.sign() * E,))
    v = Vary(rng)
    yield Case("pure quaternion (w = 0)", (_pure(v.uniform([1.0, -2.0, 3.0], -3, 3, 3)),))
    v = Vary(rng)
    yield Case("non-unit", (v.uniform(np.array([2.0, 1.0, 0.0, -1.0]), -3, 3, 4),))
    v = Vary(rng)
    yield Case("batched: shape (2, 4)", (v.uniform(np.array([[1.0, 2.0, 3.0, 4.0], [0.0, -1.0, 0.5, 2.0]]), -3, 3,
                                                   (2, 4)),))
    for k in range(4):
        yield Case(f"random {k + 1}", (_nonunit(rng),))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("batched: shape (4, 4)", (np.stack([_nonunit(rng) for _ in range(4)]),))


def _conj_negated_scalar(q):
    q = np.asarray(q, dtype=float)
    return q * np.array([-1.0, 1.0, 1.0, 1.0])


def _conj_xyzw(q):
    return write_xyzw(ref.quat_conj(read_xyzw(q)))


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
    v = Vary(rng)
    yield Case(v.name("identity", "a real quaternion (w, 0, 0, 0)"), (v.scale(0.3, 3.0) * v.sign() * E,))
    v = Vary(rng)
    yield Case("unit quaternion (inverse = conjugate)", (_aa(v.direction([0.0, 1.0, 1.0]), v.angle(1.2)),))
    v = Vary(rng)
    yield Case("pure unit quaternion (w = 0)", (_pure(v.direction([0.6, 0.0, 0.8])),))
    v = Vary(rng)
    two = 2.0 * _turned(v.quaternion(), E) if v.public else 2.0 * _unit(rng)
    yield Case("|q| = 2", (two,))
    v = Vary(rng)
    half = _pure(0.5 * v.direction([0.6, 0.8, 0.0]))
    yield Case("|q| = 0.5, w = 0", (half,))
    v = Vary(rng)
    yield Case("non-unit rotation", (3.0 * _aa(v.direction([1.0, -1.0, 2.0]), v.angle(2.5)),))
    yield Case("batched: shape (2, 4), |q| = 2 and 0.5", (np.array([two, half]),))
    for k in range(5):
        yield Case(f"random non-unit {k + 1}", (_nonunit(rng),))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("batched: shape (4, 4)", (np.stack([_nonunit(rng) for _ in range(4)]),))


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
    v = Vary(rng)
    axis = v.direction([0.0, 0.0, 1.0])
    yield Case(f"90° about {axis_text(axis)}", (axis, np.pi / 2))
    v = Vary(rng)
    yield Case("zero angle (identity)", (v.direction([0.0, 0.0, 1.0]), 0.0))
    v = Vary(rng)
    axis = v.direction([1.0, 0.0, 0.0])
    yield Case(f"180° about {axis_text(axis)} (w = 0)", (axis, np.pi))
    v = Vary(rng)
    sign = v.sign()
    yield Case("tiny angle 1e-8" if sign > 0 else "tiny angle -1e-8", (v.direction([0.0, 1.0, 0.0]), 1e-8 * sign))
    v = Vary(rng)
    yield Case("near 180°", (v.direction(np.array([1.0, 1.0, 0.0]) / np.sqrt(2)), np.pi - 1e-6))
    v = Vary(rng)
    yield Case("negative angle", (v.direction([0.0, 0.0, 1.0]), v.angle(-np.pi / 3, -np.pi, -0.1)))
    v = Vary(rng)
    axis = v.direction([0.0, 0.0, 3.0]) * v.scale(0.6, 1.5)
    yield Case(v.name("non-unit axis (0, 0, 3)", f"non-unit axis (|axis| = {np.linalg.norm(axis):.3g})"),
               (axis, v.angle(1.0)))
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
    return write_xyzw(ref.axis_angle_to_quat(axis, angle))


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


# --------------------------------------------------------------------------- quat_rotate


def _rotate_cases(rng):
    v = Vary(rng)
    yield Case("identity", (E, v.uniform(np.array([1.0, 2.0, 3.0]), -3, 3, 3)))
    v = Vary(rng)
    axis = v.direction([0.0, 0.0, 1.0])
    u = v.perpendicular([1.0, 0.0, 0.0], axis)
    yield Case(v.name("90° about z turns x into y", "90° about a turns u ⟂ a into a × u"), (_aa(axis, np.pi / 2), u))
    v = Vary(rng)
    axis = v.direction([1.0, 0.0, 0.0])
    yield Case(f"180° about {axis_text(axis)} (w = 0)",
               (_aa(axis, np.pi), v.uniform(np.array([0.3, 1.0, -2.0]), -2, 2, 3)))
    v = Vary(rng)
    axis = v.direction([1.0, 1.0, 0.0])
    yield Case("vector along the axis stays", (_aa(axis, v.angle(1.0)), 2.0 * v.scale() * axis))
    yield Case("zero vector", (_unit(rng), np.zeros(3)))
    v = Vary(rng)
    yield Case("tiny angle", (_aa(v.direction([0.0, 0.0, 1.0]), 1e-8), v.direction([1.0, 0.0, 0.0])))
    v = Vary(rng)
    axis = v.direction([0.0, 1.0, 0.0])
    yield Case("non-unit q (|q| = 3)", (3.0 * _aa(axis, v.angle(np.pi / 2)), v.perpendicular([1.0, 0.0, 0.0], axis)))
    v = Vary(rng)
    yield Case("-q rotates like q", (-_aa(v.direction([1.0, 2.0, 3.0]), v.angle(2.0, 0.5, 3.0)),
                                     v.uniform(np.array([1.0, -1.0, 0.5]), -2, 2, 3)))
    for k in range(4):
        yield Case(f"random {k + 1}", (_unit(rng), rng.normal(size=3)))
    for k in range(2):
        yield Case(f"random non-unit {k + 1}", (_nonunit(rng), rng.normal(size=3)))


def _rotate_inverse(q, v):
    return ref.quat_rotate(ref.quat_conj(q), v)


def _rotate_xyzw(q, v):
    return ref.quat_rotate(read_xyzw(q), v)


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
    v = Vary(rng)
    yield Case(v.name("identity", "a real quaternion (w, 0, 0, 0): the identity"), (v.scale(0.3, 3.0) * v.sign() * E,))
    v = Vary(rng)
    axis = v.direction([0.0, 0.0, 1.0])
    yield Case(f"90° about {axis_text(axis)}", (_aa(axis, np.pi / 2),))
    v = Vary(rng)
    axis = v.direction([1.0, 0.0, 0.0])
    yield Case(f"180° about {axis_text(axis)} (w = 0)", (_aa(axis, np.pi),))
    v = Vary(rng)
    yield Case("tiny angle", (_aa(v.direction([1.0, 2.0, 3.0]), 1e-8),))
    v = Vary(rng)
    yield Case("non-unit q (|q| = 2)", (2.0 * _aa(v.direction([1.0, 0.0, 1.0]), v.angle(1.0)),))
    for k in range(4):
        yield Case(f"random {k + 1}", (_unit(rng),))
    for k in range(2):
        yield Case(f"random non-unit {k + 1}", (_nonunit(rng),))


def _to_matrix_transposed(q):
    return np.swapaxes(ref.quat_to_matrix(q), -1, -2)


def _to_matrix_xyzw(q):
    return ref.quat_to_matrix(read_xyzw(q))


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
    yield Case("identity", (np.eye(3),))     # the one input that cannot vary (and batches are not asked for)
    v = Vary(rng)
    axis = v.direction([0.0, 0.0, 1.0])
    quarter = ref.rot_z(np.pi / 2) if v.public else ref.quat_to_matrix(_aa(axis, np.pi / 2))
    yield Case(f"90° about {axis_text(axis)}", (quarter,))
    v = Vary(rng)
    axis = v.direction([1.0, 0.0, 0.0])
    yield Case(f"180° about {axis_text(axis)} (trace = -1)", (ref.quat_to_matrix(_aa(axis, np.pi)),))
    v = Vary(rng)
    axis = v.direction([1.0, 1.0, 0.0])
    yield Case(v.name("180° about (1, 1, 0)/√2", f"180° about {axis_text(axis)}"),
               (ref.quat_to_matrix(_aa(axis, np.pi)),))
    v = Vary(rng)
    yield Case("near 180°", (ref.quat_to_matrix(_aa(v.direction([0.2, -1, 0.4]), np.pi - 1e-7)),))
    v = Vary(rng)
    yield Case("tiny angle", (ref.quat_to_matrix(_aa(v.direction([1.0, 2.0, 3.0]), 1e-8)),))
    for k in range(6):
        yield Case(f"random {k + 1}", (ref.quat_to_matrix(_unit(rng)),))


def _from_matrix_transposed(R):
    return ref.matrix_to_quat(np.swapaxes(R, -1, -2))


def _from_matrix_xyzw(R):
    return write_xyzw(ref.matrix_to_quat(R))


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


# --------------------------------------------------------------------------- slerp


def _slerp_cases(rng):
    # First case: the one student_or_reference tries, so it must catch most mistakes.
    v = Vary(rng)
    q0 = v.quaternion()
    axis = v.direction([0.0, 0.0, 1.0])
    t = v.uniform(0.3, 0.15, 0.45)
    yield Case(v.name("identity to 90° about z, t = 0.3",
                      f"q0 to a 90° turn of it about {axis_text(axis)}, t = {t:.3g}"),
               (q0, ref.quat_mul(_aa(axis, np.pi / 2), q0), t))
    v = Vary(rng)
    r = v.quaternion()
    a, b = _turned(r, _aa([0, 0, 1], 0.2)), _turned(r, _aa([1, 1, 0], 1.7))
    yield Case("t = 0 gives q0", (a, b, 0.0))
    yield Case("t = 1 gives q1", (a, b, 1.0))
    v = Vary(rng)
    r = v.quaternion()
    b2 = _turned(r, _aa([1, 1, 0], 1.7))
    yield Case("equal inputs", (b2, b2.copy(), v.uniform(0.3, 0.1, 0.9)))
    v = Vary(rng)
    nudge = v.uniform(np.array([1.0, -1.0, 2.0, 0.5]), -2, 2, 4)
    b3 = _turned(v.quaternion(), _aa([1, 1, 0], 1.7))
    yield Case("nearly equal inputs", (b3, ref.quat_normalize(b3 + 1e-10 * nudge), 0.5))
    v = Vary(rng)
    a4 = _turned(v.quaternion(), _aa([0, 0, 1], 0.2))
    yield Case("antipodal: q1 = -q0 (the same rotation)", (a4, -a4, v.uniform(0.4, 0.1, 0.9)))
    v = Vary(rng)
    r = v.quaternion()
    yield Case("q0 · q1 < 0: go the short way", (_turned(r, _aa([0, 0, 1], 0.2)), -_turned(r, _aa([1, 1, 0], 1.7)),
                                                 v.uniform(0.3, 0.15, 0.45)))
    v = Vary(rng)
    r = v.quaternion()
    yield Case("q0 · q1 < 0, t = 0.8", (_turned(r, _aa([1, 0, 0], 0.5)), -_turned(r, _aa([0, 1, 0], 2.5)), 0.8))
    v = Vary(rng)
    q0 = v.quaternion()
    yield Case("rotations almost 180° apart", (q0, ref.quat_mul(_aa(v.direction([0.0, 1.0, 1.0]), np.pi - 1e-3), q0),
                                               0.25))
    for k in range(8):
        q0, q1 = _unit(rng), _unit(rng)
        yield Case(f"random {k + 1}", (q0, q1, float(rng.uniform(0.05, 0.95))))


def _slerp_long_way(q0, q1, t):
    """The textbook slerp without the hemisphere check (nearly equal inputs fall back to normalized lerp)."""
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    dot = np.dot(q0, q1)
    if dot > 0.9995:
        return ref.quat_normalize((1 - t) * q0 + t * q1)
    omega = np.arccos(np.clip(dot, -1.0, 1.0))
    with np.errstate(invalid="ignore", divide="ignore"):  # undefined for antipodal inputs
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
    QUAT_MUL,
    QUAT_CONJ,
    PREDICT_SLIDE_INVERSE,
    QUAT_INV,
    QUAT_ROTATE,
    QUAT_TO_MATRIX,
    PREDICT_SLIDE_MATRIX,
    SLERP,
    MATRIX_TO_QUAT,
]
