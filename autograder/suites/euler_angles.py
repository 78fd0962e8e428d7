"""Suite of notebook 02 (Euler angles and gimbal lock).

Every exercise has named edge cases first (identity, the slides' object at
XYZ(0, ±90°, 0), exact gimbal lock of both families, 1e-9 from lock, angles
near ±π, all 12 sequences intrinsic and extrinsic), then seeded random cases.
Angles extracted from a matrix are compared *as rotations*
(:func:`same_rotation_via`): at gimbal lock many angle triples are right.
Each misconception's wrong variant differs from the reference on at least one
case, so a student who makes that mistake is told which one it is.
"""

from __future__ import annotations

import numpy as np

from artanim_ref.euler import EULER_SEQUENCES, euler_to_matrix, euler_to_quat, matrix_to_euler
from artanim_ref.euler_rates import euler_rate_jacobian, gimbal_lock_angles, is_gimbal_locked
from artanim_ref.quaternion import quat_to_matrix
from artanim_ref.rotations import rot_axis
from autograder.exercise import Case, Exercise, Misconception, prediction
from autograder.student.compare import allclose, same_rotation_via
from autograder.student.formatting import angle
from autograder.suites._vary import Vary

ASSIGNMENT = "02_euler_angles"

DEG = np.pi / 180.0


def _extrinsic(case: Case) -> bool:
    if "extrinsic" in case.kwargs:
        return bool(case.kwargs["extrinsic"])
    return bool(case.args[2]) if len(case.args) > 2 else False


def _angles(rng) -> np.ndarray:
    return rng.uniform(-np.pi, np.pi, size=3)


def _rotation(rng) -> np.ndarray:
    return quat_to_matrix(rng.normal(size=4))


def _lock(seq) -> float:
    """The positive lock angle of ``seq`` (π/2 or π)."""
    return float(gimbal_lock_angles(seq)[1])


TAIT_BRYAN = [seq for seq in EULER_SEQUENCES if seq[0] != seq[2]]
PROPER = [seq for seq in EULER_SEQUENCES if seq[0] == seq[2]]


def _deg(a) -> str:
    return f"{np.degrees(a):.3g}°"


def _edge_angle_cases(rng):
    """Angle triples shared by the exercises that take angles (varied with the seed, see ``_vary``)."""
    v = Vary(rng)
    if v.public:
        yield Case("identity", (np.zeros(3), "xyz"))
    else:   # R_i(a) R_j(0) R_i(-a) is the identity for every a
        seq, a = v.choice("zxz", PROPER), v.angle()
        yield Case(f"identity: {seq}({_deg(a)}, 0, {_deg(-a)})", (np.array([a, 0.0, -a]), seq))
    v = Vary(rng)
    general = v.uniform(np.array([30.0, 45.0, 60.0]) * DEG, -1.4, 1.4, 3)
    yield Case(f"XYZ({', '.join(_deg(a) for a in general)})", (general, "xyz"))
    v = Vary(rng)
    yield Case(v.name("slides' object XYZ(0, +90°, 0): gimbal lock", "XYZ(a, +90°, c): gimbal lock"),
               (np.array([v.angle(0.0), 90 * DEG, v.angle(0.0)]), "xyz"))
    v = Vary(rng)
    yield Case(v.name("slides' object XYZ(0, -90°, 0): gimbal lock", "XYZ(a, -90°, c): gimbal lock"),
               (np.array([v.angle(0.0), -90 * DEG, v.angle(0.0)]), "xyz"))
    v = Vary(rng)
    yield Case(v.name("XYZ(0, 90°, 0), extrinsic", "XYZ(a, 90°, c), extrinsic"),
               (np.array([v.angle(0.0), 90 * DEG, v.angle(0.0)]), "xyz"), {"extrinsic": True})
    v = Vary(rng)
    seq = v.choice("zxz", PROPER)
    yield Case(f"{seq} at lock (middle 0)", (np.array([v.angle(0.7), 0.0, v.angle(-0.4)]), seq))
    v = Vary(rng)
    seq = v.choice("yzy", PROPER)
    yield Case(f"{seq} at lock (middle π)", (np.array([v.angle(-1.2), np.pi, v.angle(0.5)]), seq))
    v = Vary(rng)
    seq = v.choice("zyx", TAIT_BRYAN)
    yield Case(v.name("1e-9 from lock", f"1e-9 from lock ({seq})"),
               (np.array([v.angle(0.3), v.sign() * (90 * DEG - 1e-9), v.angle(-0.8)]), seq))
    v = Vary(rng)
    seq = v.choice("yxz", TAIT_BRYAN)
    near = np.array([np.pi - v.uniform(1e-7, 1e-8, 1e-6), -np.pi + v.uniform(1e-7, 1e-8, 1e-6), 179.9 * DEG])
    yield Case(v.name("angles near ±π", f"angles near ±π ({seq})"), (near * v.sign(), seq))
    for seq in EULER_SEQUENCES:
        yield Case(f"{seq} intrinsic", (_angles(rng), seq))
    for seq in EULER_SEQUENCES:
        yield Case(f"{seq} extrinsic", (_angles(rng), seq), {"extrinsic": True})


# --------------------------------------------------------------------------- euler_to_matrix


def _e2m_cases(rng):
    yield from _edge_angle_cases(rng)
    for k in range(4):
        seq = EULER_SEQUENCES[rng.integers(12)]
        yield Case(f"random {k + 1} ({seq})", (_angles(rng), seq), {"extrinsic": bool(rng.integers(2))})
    yield Case("a batch of 4 poses, shape (4, 3)", (rng.uniform(-np.pi, np.pi, size=(4, 3)), "zyx"))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("a batch of 3 poses, shape (3, 3)", (rng.uniform(-np.pi, np.pi, size=(3, 3)), "xzy"))


def _e2m_swapped(angles, seq, extrinsic=False):
    return euler_to_matrix(angles, seq, not extrinsic)


def _e2m_transposed(angles, seq, extrinsic=False):
    return np.swapaxes(euler_to_matrix(angles, seq, extrinsic), -1, -2)


def _e2m_degrees(angles, seq, extrinsic=False):
    return euler_to_matrix(np.radians(angles), seq, extrinsic)


def _e2m_angles_reversed(angles, seq, extrinsic=False):
    return euler_to_matrix(np.asarray(angles)[..., ::-1], seq, extrinsic)


EULER_TO_MATRIX = Exercise(
    name="euler_to_matrix",
    points=3,
    oracle=euler_to_matrix,
    cases=_e2m_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception(
            "reversed multiplication order (intrinsic vs extrinsic swapped)",
            "The product is in the wrong order: intrinsic ijk is R_i(a0) @ R_j(a1) @ R_k(a2) (moving axes), "
            "extrinsic ijk is R_k(a2) @ R_j(a1) @ R_i(a0) (fixed axes).",
            _e2m_swapped,
        ),
        Misconception(
            "transposed matrix",
            "Your matrix is the transpose of the rotation: with column vectors (v' = R @ v) "
            "R_z(a) has -sin(a) in row 0, column 1.",
            _e2m_transposed,
        ),
        Misconception(
            "degrees for radians",
            "The angles are already in radians: do not convert them with np.radians / np.deg2rad.",
            _e2m_degrees,
        ),
        Misconception(
            "angles in the wrong order",
            "angles[..., n] turns about the axis seq[n]; you paired the angles with the axes in reverse order.",
            _e2m_angles_reversed,
        ),
    ),
)


# --------------------------------------------------------------------------- matrix_to_euler


def _rounded_past_one(rng, seq: str):
    """A gimbal-lock matrix built from a quaternion whose sin(middle) entry rounds to beyond ±1 (by 2e-16):
    ``np.arcsin`` of it is NaN. About one random lock pose in eight is so."""
    i, j = "xyz".index(seq[0]), "xyz".index(seq[1])
    k = 3 - i - j
    while True:
        angles = np.array([rng.uniform(-np.pi, np.pi), rng.choice([-1.0, 1.0]) * np.pi / 2, rng.uniform(-np.pi, np.pi)])
        R = quat_to_matrix(euler_to_quat(angles, seq))
        if abs(R[i, k]) > 1.0:
            return R


def _m2e_cases(rng):
    for case in _edge_angle_cases(rng):
        angles, seq = case.args
        R = euler_to_matrix(angles, seq, _extrinsic(case))
        if case.name == "identity" or not case.name.startswith("identity"):
            yield Case(case.name, (R, seq), dict(case.kwargs))
        else:   # one identity matrix only: beside a random rotation, so the input is new
            pair = [np.eye(3), _rotation(rng)][:: int(rng.choice([-1, 1]))]
            yield Case(f"identity, beside a random rotation (a batch of 2), {seq}", (np.array(pair), seq))
    v = Vary(rng)
    seq = v.choice("xzy", TAIT_BRYAN)
    yield Case(v.name("exact lock, xzy at -90°, from a rotation", f"exact lock, {seq} at -90°, from a rotation"),
               (euler_to_matrix([v.angle(1.0), -90 * DEG, v.angle(2.0)], seq), seq))
    v = Vary(rng)
    axis = v.perpendicular([1.0, 0.0, 0.0], [0.0, 0.0, 1.0])
    yield Case(v.name("180° about x, zyz", "180° about an axis ⟂ z, zyz (lock: middle π)"),
               (2.0 * np.outer(axis, axis) - np.eye(3), "zyz"))
    search = np.random.default_rng(2) if v.public else rng   # the public cases stay put
    first = v.choice("xyz", TAIT_BRYAN)
    for seq in (first, v.choice("zyx", [s for s in TAIT_BRYAN if s != first])):
        yield Case(f"lock pose from a quaternion, {seq}: sin(middle) rounds to ±(1 + 2e-16)",
                   (_rounded_past_one(search, seq), seq))
    for k in range(4):
        seq = EULER_SEQUENCES[rng.integers(12)]
        yield Case(f"random rotation {k + 1} ({seq})", (_rotation(rng), seq), {"extrinsic": bool(rng.integers(2))})
    yield Case("a batch of 3 rotations, shape (3, 3, 3)",
               (np.stack([_rotation(rng) for _ in range(3)]), "xzx"))


def _m2e_unclipped_arcsin(R, seq, extrinsic=False):
    """The textbook formulas with the Tait-Bryan middle angle read as arcsin(ε R_ik), not clipped."""
    R = np.asarray(R, dtype=float)
    if extrinsic:
        return _m2e_unclipped_arcsin(R, seq[::-1])[..., ::-1]
    if seq[0] == seq[2]:
        return matrix_to_euler(R, seq)
    i, j = "xyz".index(seq[0]), "xyz".index(seq[1])
    k = 3 - i - j
    eps = 1.0 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0
    with np.errstate(invalid="ignore"):
        a1 = np.arcsin(eps * R[..., i, k])
    locked = np.abs(np.cos(a1)) < 1e-9
    a0 = np.where(locked, np.arctan2(eps * R[..., k, j], R[..., j, j]), np.arctan2(-eps * R[..., j, k], R[..., k, k]))
    a2 = np.where(locked, 0.0, np.arctan2(-eps * R[..., i, j], R[..., i, i]))
    return np.stack([a0, a1, a2], axis=-1)


def _m2e_swapped(R, seq, extrinsic=False):
    return matrix_to_euler(R, seq, not extrinsic)


def _m2e_transposed(R, seq, extrinsic=False):
    return matrix_to_euler(np.swapaxes(np.asarray(R, dtype=float), -1, -2), seq, extrinsic)


def _m2e_degrees(R, seq, extrinsic=False):
    return np.degrees(matrix_to_euler(R, seq, extrinsic))


def _m2e_angles_reversed(R, seq, extrinsic=False):
    return matrix_to_euler(R, seq, extrinsic)[..., ::-1]


MATRIX_TO_EULER = Exercise(
    name="matrix_to_euler",
    points=3,
    oracle=matrix_to_euler,
    cases=_m2e_cases,
    compare=same_rotation_via("euler_matrix", atol=1e-6),
    hint=(r"Intrinsic Tait-Bryan $ijk$, parity $\epsilon = +1$ for `xyz`, `yzx`, `zxy` and $-1$ otherwise: "
          r"$a_1 = \operatorname{atan2}(\epsilon R_{ik}, \sqrt{R_{ii}^2 + R_{ij}^2})$, "
          r"$a_0 = \operatorname{atan2}(-\epsilon R_{jk}, R_{kk})$, "
          r"$a_2 = \operatorname{atan2}(-\epsilon R_{ij}, R_{ii})$; "
          r"at lock ($\cos a_1 \approx 0$) set $a_2 = 0$, $a_0 = \operatorname{atan2}(\epsilon R_{kj}, R_{jj})$. "
          r"Proper Euler $iji$ with $k$ the third axis and $\epsilon$ the parity of $(i, j, k)$: "
          r"$a_1 = \operatorname{atan2}(\sqrt{R_{ij}^2 + R_{ik}^2}, R_{ii})$, "
          r"$a_0 = \operatorname{atan2}(R_{ji}, -\epsilon R_{ki})$, "
          r"$a_2 = \operatorname{atan2}(R_{ij}, \epsilon R_{ik})$, same rule at lock. Extrinsic $ijk$ is the intrinsic "
          r"reversed sequence with the angles reversed."),
    misconceptions=(
        Misconception(
            "intrinsic vs extrinsic swapped",
            "Your angles build the rotation with the other convention: intrinsic ijk is "
            "R_i(a0) @ R_j(a1) @ R_k(a2), extrinsic ijk is R_k(a2) @ R_j(a1) @ R_i(a0).",
            _m2e_swapped,
        ),
        Misconception(
            "transposed matrix",
            "You read the angles off R transposed (the inverse rotation): with column vectors the "
            "entries of R_z(a) are R[1, 0] = +sin(a), R[0, 1] = -sin(a).",
            _m2e_transposed,
        ),
        Misconception(
            "degrees for radians",
            "Return radians, not degrees (np.arctan2 already gives radians).",
            _m2e_degrees,
        ),
        Misconception(
            "angles in the wrong order",
            "Return the angles in the order of seq: angles[..., n] turns about seq[n].",
            _m2e_angles_reversed,
        ),
        Misconception(
            "arcsin not clipped",
            "At gimbal lock the entry that holds sin(a1) can round to 1 + 2e-16, and np.arcsin of it is NaN: "
            "clip it, np.arcsin(np.clip(x, -1, 1)), or read a1 with np.arctan2 of that entry and the hypotenuse "
            "of the other two.",
            _m2e_unclipped_arcsin,
        ),
    ),
)


# --------------------------------------------------------------------------- euler_rate_jacobian


def _jac_cases(rng):
    yield from _edge_angle_cases(rng)
    for k in range(3):
        seq = EULER_SEQUENCES[rng.integers(12)]
        yield Case(f"random {k + 1} ({seq})", (_angles(rng), seq), {"extrinsic": bool(rng.integers(2))})
    yield Case("a batch of 4 poses, shape (4, 3)", (rng.uniform(-np.pi, np.pi, size=(4, 3)), "yzy"))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("a batch of 3 poses, shape (3, 3)", (rng.uniform(-np.pi, np.pi, size=(3, 3)), "zxy"))


def _jac_body(angles, seq, extrinsic=False):
    return euler_rate_jacobian(angles, seq, extrinsic, frame="body")


def _jac_columns_reversed(angles, seq, extrinsic=False):
    return euler_rate_jacobian(angles, seq, extrinsic)[..., ::-1]


def _jac_products_reversed(angles, seq, extrinsic=False):
    """The two-factor column with its factors swapped: R_j(a1) R_i(a0) e_k (intrinsic), R_j(a1) R_k(a2) e_i."""
    a = np.asarray(angles, dtype=float)
    J = np.array(euler_rate_jacobian(a, seq, extrinsic))
    i, j, k = seq
    if extrinsic:
        J[..., :, 0] = (rot_axis(j, a[..., 1]) @ rot_axis(k, a[..., 2]))[..., :, "xyz".index(i)]
    else:
        J[..., :, 2] = (rot_axis(j, a[..., 1]) @ rot_axis(i, a[..., 0]))[..., :, "xyz".index(k)]
    return J


def _jac_swapped(angles, seq, extrinsic=False):
    return euler_rate_jacobian(angles, seq, not extrinsic)


def _jac_transposed(angles, seq, extrinsic=False):
    return np.swapaxes(euler_rate_jacobian(angles, seq, extrinsic), -1, -2)


def _jac_world_axes(angles, seq, extrinsic=False):
    a = np.asarray(angles, dtype=float)
    return np.stack([np.broadcast_to(np.eye(3)["xyz".index(letter)], a.shape) for letter in seq], axis=-1)


def _jac_degrees(angles, seq, extrinsic=False):
    return euler_rate_jacobian(np.radians(angles), seq, extrinsic)


EULER_RATE_JACOBIAN = Exercise(
    name="euler_rate_jacobian",
    points=3,
    oracle=euler_rate_jacobian,
    cases=_jac_cases,
    compare=allclose(atol=1e-9),
    hint=(r"Intrinsic $ijk$: $J = [\,e_i,\; R_i(a_0)e_j,\; R_i(a_0)R_j(a_1)e_k\,]$. Extrinsic $ijk$ (the last axis "
          r"fixed): $J = [\,R_k(a_2)R_j(a_1)e_i,\; R_k(a_2)e_j,\; e_k\,]$. Column $n$ of a rotation matrix $M$ is "
          r"$M e_n$: `M[..., :, n]`."),
    misconceptions=(
        Misconception(
            "body frame instead of world frame",
            "Your ω is in the body frame (R^T ω): express each turning axis in world coordinates, "
            "e.g. the middle axis of intrinsic ijk is R_i(a0) @ e_j.",
            _jac_body,
        ),
        Misconception(
            "intrinsic vs extrinsic swapped",
            "For intrinsic ijk the first axis e_i is fixed in the world; for extrinsic ijk the last axis e_k is.",
            _jac_swapped,
        ),
        Misconception(
            "column products in the wrong order (R_j R_i e_k)",
            "The third axis of intrinsic ijk has been moved by the first turn and then the second, as seen from "
            "the world: R_i(a0) @ R_j(a1) @ e_k, the outer turn on the left (extrinsic: R_k(a2) @ R_j(a1) @ e_i).",
            _jac_products_reversed,
        ),
        Misconception(
            "columns in the wrong order (reversed)",
            "Column n of J is the axis of angle n (seq[n]); your columns are in reverse order.",
            _jac_columns_reversed,
        ),
        Misconception(
            "transposed matrix",
            "J maps angle rates to ω, so its columns (not its rows) are the three turning axes.",
            _jac_transposed,
        ),
        Misconception(
            "degrees for radians",
            "The angles are already in radians: do not convert them with np.radians / np.deg2rad.",
            _jac_degrees,
        ),
        Misconception(
            "world axes for every column",
            "Only one axis stays where it is (e_i for intrinsic ijk): the second turns about e_j after the first "
            "turn has moved it, R_i(a0) @ e_j, and the third after two turns, R_i(a0) @ R_j(a1) @ e_k.",
            _jac_world_axes,
        ),
    ),
)


# --------------------------------------------------------------------------- gimbal_lock_angles


def _lock_cases(rng):
    order = list(EULER_SEQUENCES)
    yield Case("xyz (the slides' sequence)", ("xyz",))
    yield Case("zxz (a proper Euler sequence)", ("zxz",))
    for k in rng.permutation(len(order)):
        yield Case(order[k], (order[k],))


def _lock_families_swapped(seq):
    return gimbal_lock_angles("xyx" if seq[0] != seq[2] else "xyz")


def _lock_degrees(seq):
    return np.degrees(gimbal_lock_angles(seq))


GIMBAL_LOCK_ANGLES = Exercise(
    name="gimbal_lock_angles",
    points=1,
    oracle=gimbal_lock_angles,
    cases=_lock_cases,
    compare=allclose(atol=1e-12),
    hint=(r"$\det J = e_i \cdot \big(R_i e_j \times R_i R_j(a_1) e_k\big)$, and $R_i$ leaves $e_i$ alone and "
          r"preserves dot and cross products, so $\det J = e_i \cdot \big(e_j \times R_j(a_1) e_k\big)$: "
          r"only $a_1$ matters. Tait-Bryan ($k \ne i$): $R_j(a_1)e_k = \cos a_1\, e_k \pm \sin a_1\, e_i$, "
          r"so $\det J = \pm\cos a_1$, zero at $\pm\pi/2$. Proper Euler ($k = i$): $\det J = \pm\sin a_1$, "
          r"zero at $0$ and $\pi$."),
    misconceptions=(
        Misconception(
            "Tait-Bryan and proper Euler swapped",
            "Three different axes (Tait-Bryan) lock at ±π/2; a repeated first axis (proper Euler) locks at 0 and π.",
            _lock_families_swapped,
        ),
        Misconception("degrees for radians", "Return radians: π/2, not 90.", _lock_degrees),
    ),
)


# --------------------------------------------------------------------------- is_gimbal_locked


def _locked_cases(rng):
    v = Vary(rng)
    seq = v.choice("xyz", TAIT_BRYAN)
    yield Case(v.name("identity, xyz (not locked)", f"middle angle 0, {seq} (not locked)"),
               (np.array([v.angle(0.0), 0.0, v.angle(0.0)]), seq))
    v = Vary(rng)
    seq = v.choice("zxz", PROPER)
    yield Case(v.name("identity, zxz (locked: middle 0)", f"middle angle 0, {seq} (locked)"),
               (np.array([v.angle(0.0), 0.0, v.angle(0.0)]), seq))
    v = Vary(rng)
    yield Case(v.name("slides' object XYZ(0, 90°, 0)", "XYZ(a, 90°, c)"),
               (np.array([v.angle(0.0), 90 * DEG, v.angle(0.0)]), "xyz"))
    v = Vary(rng)
    yield Case(v.name("XYZ(0, -90°, 0)", "XYZ(a, -90°, c)"), (np.array([v.angle(0.0), -90 * DEG, v.angle(0.0)]), "xyz"))
    for gap, tol, name in ((1e-9, None, "1e-9 from lock (locked within tol 1e-6)"),
                           (1e-3, None, "1e-3 from lock, tol 1e-6 (not locked)"),
                           (1e-3, 1e-2, "1e-3 from lock, tol 1e-2 (locked)")):
        v = Vary(rng)
        seq = v.choice("yxz", TAIT_BRYAN)
        middle = v.sign() * (90 * DEG + v.sign() * gap)
        yield Case(v.name(name, f"{name}, {seq}"), (np.array([v.angle(0.2), middle, v.angle(0.1)]), seq),
                   {} if tol is None else {"tol": tol})
    v = Vary(rng)
    turns = v.choice(1, [-2, -1, 1, 2, 3])
    sign = v.sign()
    yield Case(v.name("middle angle 90° + 360°", f"middle angle {sign * 90:+.0f}° {'+' if turns > 0 else '-'} "
                                                 f"{abs(turns) * 360}°"),
               (np.array([v.angle(0.0), 450 * DEG if v.public else sign * 90 * DEG + turns * 2 * np.pi, v.angle(0.0)]),
                v.choice("zxy", TAIT_BRYAN)))
    v = Vary(rng)
    seq = v.choice("xzx", PROPER)
    yield Case(v.name("middle angle -π (proper Euler, locked)", f"middle angle -π ({seq}, proper Euler, locked)"),
               (np.array([v.angle(1.0), -np.pi, v.angle(2.0)]), seq))
    v = Vary(rng)
    seq = v.choice("zyx", TAIT_BRYAN)
    yield Case(v.name("middle angle near π, Tait-Bryan (not locked)", f"middle angle near ±π, {seq} (not locked)"),
               (np.array([v.angle(1.0), v.sign() * (np.pi - 1e-7), v.angle(2.0)]), seq))
    for seq in EULER_SEQUENCES:
        middle = _lock(seq) * rng.choice([-1.0, 1.0]) + rng.choice([0.0, 0.0, 0.3, -2e-7])
        yield Case(f"{seq}, middle {np.degrees(middle):.4f}°", (np.array([_angles(rng)[0], middle, 0.4]), seq))
    batch = rng.uniform(-np.pi, np.pi, size=(6, 3))
    batch[::2, 1] = 90 * DEG
    yield Case("a batch of 6 poses, shape (6, 3)", (batch, "xzy"))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    triple = rng.uniform(-np.pi, np.pi, size=(3, 3))
    triple[1, 1] = -90 * DEG
    yield Case("a batch of 3 poses, shape (3, 3)", (triple, "yzx"))


def _locked_no_wrap(angles, seq, tol=1e-6):
    a = np.asarray(angles, dtype=float)[..., 1]
    locks = gimbal_lock_angles(seq)
    return np.asarray(np.min(np.abs(a[..., None] - locks), axis=-1) <= tol)


def _locked_positive_only(angles, seq, tol=1e-6):
    a = np.asarray(angles, dtype=float)[..., 1]
    return np.asarray(np.abs(np.remainder(a - _lock(seq) + np.pi, 2 * np.pi) - np.pi) <= tol)


def _locked_tait_bryan_test(angles, seq, tol=1e-6):
    middle = np.asarray(angles, dtype=float)[..., 1]
    return np.asarray(np.arcsin(np.minimum(np.abs(np.cos(middle)), 1.0)) <= tol)


def _locked_families_swapped(angles, seq, tol=1e-6):
    return is_gimbal_locked(angles, "xyx" if seq[0] != seq[2] else "xyz", tol)


IS_GIMBAL_LOCKED = Exercise(
    name="is_gimbal_locked",
    points=2,
    oracle=is_gimbal_locked,
    cases=_locked_cases,
    compare=allclose(atol=0.0, rtol=0.0, answer={"kind": "boolean", "true": "locked", "false": "not locked",
                                                  "inputs": ["angles"]}),
    hint=(r"The distance from $a_1$ to the nearest lock angle, modulo $2\pi$, is $\arcsin|\cos a_1|$ "
          r"(Tait-Bryan) or $\arcsin|\sin a_1|$ (proper Euler): no wrapping by hand needed."),
    misconceptions=(
        Misconception(
            "Tait-Bryan test for a proper Euler sequence",
            "A proper Euler sequence (first axis repeated, e.g. zxz) locks when its middle angle is 0 or π "
            "(sin a1 = 0), not at ±π/2: test the family of seq first.",
            _locked_tait_bryan_test,
        ),
        Misconception(
            "only one of the two lock angles",
            "Each sequence locks at two middle angles (±π/2, or 0 and π): check both.",
            _locked_positive_only,
        ),
        Misconception(
            "angles compared without wrapping",
            "Angles are periodic: π/2 + 2π is the same lock as π/2; compare angles modulo 2π.",
            _locked_no_wrap,
        ),
        Misconception(
            "Tait-Bryan and proper Euler swapped",
            "Three different axes lock at ±π/2; a repeated first axis locks at 0 and π.",
            _locked_families_swapped,
        ),
    ),
)


PREDICT_LOST_DIRECTION = prediction(
    "predict_lost_direction", "c", choices=["a", "b", "c", "d"],
    wrong={
        "a": "World x is the slides' answer for their fixed-axes XYZ (our extrinsic xyz). In intrinsic xyz the "
             "first turn, θ, is about world x itself, so that direction is always reachable.",
        "b": "φ turns about the middle axis, world y here (θ = 0 has not moved it): that direction is reachable.",
        "d": f"At φ = {angle(np.pi / 2)} two of the three turning axes coincide, so J has rank 2 and one "
             "direction is lost.",
    },
    hint=f"Write the three columns of J at (0, {angle(np.pi / 2)}, 0): the axis θ turns about, then φ's, then "
         "σ's. Which direction is perpendicular to all three?",
)


EXERCISES = [EULER_TO_MATRIX, EULER_RATE_JACOBIAN, GIMBAL_LOCK_ANGLES, PREDICT_LOST_DIRECTION, IS_GIMBAL_LOCKED,
             MATRIX_TO_EULER]
