"""Suite of notebook 01 (hierarchies and forward kinematics).

Every argument is a plain array, number, string or list, so the cases cross
to the student's kernel without any custom type. Each exercise starts with a
pose that exposes the common mistakes (the case ``student_or_reference``
tries), then named edge cases (zero angles, straight and folded arms, a
root-only skeleton, deep chains, gimbal lock, batches), then seeded random
cases. Each misconception is a wrong variant that differs from the reference
on at least one case, so a student who makes it is told which one it is.
"""

from __future__ import annotations

import numpy as np

from artanim_ref.rotations import rot_axis
from artanim_ref.skeleton import (
    bone_length_violation,
    count_dofs,
    joint_positions,
    joint_rotation,
    world_transforms,
)
from artanim_ref.skeletons import LEG_OFFSETS, LEG_SENSOR, humanoid, leg, leg_sensor_position, planar_fk
from autograder.exercise import Case, Exercise, Misconception, prediction
from autograder.hints import DEGREES_HINT
from autograder.student.compare import allclose, each
from autograder.suites._vary import Vary

ASSIGNMENT = "01_hierarchies"

DEG = np.pi / 180

ORDER_HINT = ("You multiplied in the wrong order: a child's world transform is parent @ local "
              "(W_j = W_parent @ L_j), not local @ parent.")
PARENT_HINT = ("Each joint must carry its parent's transform: W_j = W_parent @ L_j, composed all the way "
               "from the root, not just its own local transform.")
RT_HINT = ("A joint's local transform is T(offset) @ R(angles): read left to right, the frame moves to the "
           "offset, then turns (on points: rotated first, then translated). With R @ T the joint's own rotation "
           "swings its offset from the parent.")
RT_NAME = "R·T instead of T·R"
PREVIOUS_HINT = ("Chain each joint to its parent, W_j = W[parents[j]] @ L_j, not to the joint listed before it "
                 "(W[j - 1]): in a tree the previous joint is often a sibling or a cousin.")


# --------------------------------------------------------------------------- generic wrong kinematics


def _rigid(R, t):
    T = np.zeros(np.broadcast_shapes(R.shape[:-2], t.shape[:-1]) + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = t
    T[..., 3, 3] = 1.0
    return T


def _chain_world(parents, local, mode):
    """World transforms composed with a mistake: ``"local@parent"``, ``"no parent"``, ``"parent local"``
    or ``"previous"`` (chained to joint ``j - 1``).

    Any other ``mode`` composes correctly (the mistake is then in ``local``).
    """
    local = np.asarray(local, dtype=float)
    world = np.empty_like(local)
    for j, p in enumerate(parents):
        L = local[..., j, :, :]
        if p < 0 or mode == "no parent":
            world[..., j, :, :] = L
        elif mode == "local@parent":
            world[..., j, :, :] = L @ world[..., p, :, :]
        elif mode == "parent local":
            world[..., j, :, :] = local[..., p, :, :] @ L
        elif mode == "previous":
            world[..., j, :, :] = world[..., j - 1, :, :] @ L
        else:
            world[..., j, :, :] = world[..., p, :, :] @ L
    return world


def _random_rigid(rng, shape):
    q = rng.normal(size=shape + (4,))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = np.moveaxis(q, -1, 0)
    R = np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)
    return _rigid(R, rng.normal(size=shape + (3,)))


def _random_parents(rng, J):
    return [-1] + [int(rng.integers(0, j)) for j in range(1, J)]


# --------------------------------------------------------------------------- planar_fk


def _degrees(angles) -> str:
    return ", ".join(f"{np.degrees(a):.3g}°" for a in np.atleast_1d(angles))


def _planar_cases(rng):
    v = Vary(rng)
    bent = v.uniform(np.array([30, 45, -60]) * DEG, -2.5, 2.5, 3)
    yield Case(f"bent 3-link arm ({_degrees(bent)})", (v.uniform([0.5, 0.4, 0.3], 0.2, 1.0, 3), bent))
    v = Vary(rng)
    yield Case("zero angles: straight along x", (v.uniform([0.5, 0.4, 0.3], 0.2, 1.0, 3), np.zeros(3)))
    v = Vary(rng)
    yield Case("one link at 90°", ([2.0 * v.scale()], np.array([np.pi / 2])))
    v = Vary(rng)
    yield Case("2 links, 90° then -90°", (v.uniform([1.0, 1.0], 0.3, 1.5, 2), np.array([np.pi / 2, -np.pi / 2])))
    v = Vary(rng)
    length = v.scale()
    yield Case("folded at 180°: tip back at the base", ([length, length], np.array([v.angle(0.0), np.pi])))
    v = Vary(rng)
    sign = v.sign()
    yield Case(f"tiny angles {'-' if sign < 0 else ''}1e-9",
               (v.uniform([1.0, 1.0, 1.0], 0.3, 1.5, 3), np.full(3, 1e-9) * sign))
    v = Vary(rng)
    yield Case(v.name("deep chain: 40 links of 0.05", "deep chain: 40 short links"),
               (np.full(40, 0.05) * v.scale(), v.uniform(np.full(40, 9 * DEG), 0.0, 0.3, 40)))
    yield Case("batch of 4 poses", ([0.5, 0.4, 0.3], rng.uniform(-np.pi, np.pi, size=(4, 3))))
    for k in range(5):
        n = int(rng.integers(1, 7))
        yield Case(f"random {k + 1} ({n} links)", (rng.uniform(0.1, 1.0, size=n), rng.uniform(-np.pi, np.pi, size=n)))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("batch of 3 poses of 3 links", (rng.uniform(0.1, 1.0, size=3), rng.uniform(-np.pi, np.pi, size=(3, 3))))


def _planar_absolute(lengths, angles):
    """Each link points at its own angle: the parents' rotations are forgotten."""
    lengths = np.asarray(lengths, dtype=float)
    angles = np.asarray(angles, dtype=float)
    steps = lengths[..., None] * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    zero = np.zeros(angles.shape[:-1] + (1, 2))
    return np.concatenate([zero, np.cumsum(steps, axis=-2)], axis=-2)


PLANAR_FK = Exercise(
    name="planar_fk",
    points=2,
    oracle=planar_fk,
    cases=_planar_cases,
    compare=allclose(atol=1e-9),
    hint=(r"Each joint carries its parent's rotation, so link $i$ points at the sum of the angles so far: "
          r"$\mathbf{p}_0 = \mathbf{0}$, $\mathbf{p}_{i+1} = \mathbf{p}_i + l_i(\cos\Theta_i, \sin\Theta_i)$ with "
          r"$\Theta_i = \theta_0 + \dots + \theta_i$ (`np.cumsum` along the last axis)."),
    misconceptions=(
        Misconception("forgot the parent's rotation", "Joint angles are relative: link i points at "
                      "θ_0 + ... + θ_i, because every joint carries its parent's rotation.", _planar_absolute),
        Misconception("degrees for radians", DEGREES_HINT, lambda l, a: planar_fk(l, np.radians(a))),
        Misconception("angles converted to degrees", "np.cos and np.sin take radians, and the angles already are "
                      "radians: after np.degrees, 0.5 rad becomes 28.6, which cos reads as 28.6 rad. Sum the angles "
                      "as they are.", lambda l, a: planar_fk(l, np.degrees(a))),
    ),
)


# --------------------------------------------------------------------------- joint_rotation


def _beside_random(v, angles, rng) -> np.ndarray:
    """``angles`` as they are (public seed), or in a batch of 2 beside random angles: a joint with one axis
    and a fixed angle has too few inputs to vary on its own."""
    angles = np.asarray(angles, dtype=float)
    if v.public:
        return angles
    return np.array([angles, rng.uniform(-np.pi, np.pi, size=angles.shape)])[:: int(v.sign())]


def _rotation_cases(rng):
    v = Vary(rng)
    shoulder = v.uniform(np.array([30, -50, 70]) * DEG, -np.pi, np.pi, 3)
    yield Case(f"shoulder xyz ({_degrees(shoulder)})", ("xyz", shoulder))
    yield Case("fixed joint: no DOFs", ("", np.zeros(0)))
    v = Vary(rng)
    axis = v.choice("x", "xyz")
    yield Case(v.name("knee x, zero angle", f"knee {axis}, zero angle (beside a random angle)"),
               (axis, _beside_random(v, np.zeros(1), rng)))
    v = Vary(rng)
    axis = v.choice("x", "xyz")
    yield Case(v.name("knee x, 90°", f"knee {axis}, 90° (beside a random angle)"),
               (axis, _beside_random(v, np.array([np.pi / 2]), rng)))
    v = Vary(rng)
    wrist = v.choice("xz", ["xy", "xz", "yx", "yz", "zx", "zy"])
    yield Case(v.name("wrist xz (90°, 90°)", f"wrist {wrist} (90°, 90°, beside random angles)"),
               (wrist, _beside_random(v, np.array([np.pi / 2, np.pi / 2]), rng)))
    v = Vary(rng)
    yield Case(v.name("gimbal lock xyz (0, 90°, 0)", "gimbal lock xyz (a, 90°, c)"),
               ("xyz", np.array([v.angle(0.3), np.pi / 2, v.angle(-0.4)])))
    v = Vary(rng)
    proper = v.choice("xyx", ["xyx", "xzx", "yxy", "yzy", "zxz", "zyz"])
    yield Case(f"repeated axis {proper}", (proper, v.uniform(np.array([0.5, -1.0, 1.5]), -np.pi, np.pi, 3)))
    v = Vary(rng)
    pair = v.choice("zy", ["xy", "xz", "yx", "yz", "zx", "zy"])
    yield Case(v.name("near 180°", f"near 180° ({pair})"), (pair, np.array([np.pi - 1e-7, v.angle(0.2)])))
    yield Case("batch of 5 wrists yz", ("yz", rng.uniform(-np.pi, np.pi, size=(5, 2))))
    for k in range(5):
        n = int(rng.integers(1, 4))
        axes = "".join(rng.choice(list("xyz"), size=1))
        while len(axes) < n:
            axes += rng.choice([c for c in "xyz" if c != axes[-1]])
        yield Case(f"random {k + 1} ({axes})", (axes, rng.uniform(-np.pi, np.pi, size=n)))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("batch of 3 shoulders xyz", ("xyz", rng.uniform(-np.pi, np.pi, size=(3, 3))))


def _rotation_reversed(dofs, angles):
    angles = np.asarray(angles, dtype=float)
    R = np.broadcast_to(np.eye(3), angles.shape[:-1] + (3, 3)).copy()
    for i, axis in enumerate(dofs):
        R = rot_axis(axis, angles[..., i]) @ R
    return R


JOINT_ROTATION = Exercise(
    name="joint_rotation",
    points=2,
    oracle=joint_rotation,
    cases=_rotation_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("reversed product order", "The joint's rotation is R_a1(θ1) @ R_a2(θ2) @ ... in the "
                      "order of the letters (intrinsic, moving axes), not the reverse.", _rotation_reversed),
        Misconception("transposed", "Build each factor as rot_x/rot_y/rot_z does (column vectors, "
                      "active rotations); you returned the transpose (the inverse rotation).",
                      lambda d, a: np.swapaxes(joint_rotation(d, a), -1, -2)),
        Misconception("degrees for radians", DEGREES_HINT, lambda d, a: joint_rotation(d, np.radians(a))),
    ),
)


# --------------------------------------------------------------------------- world_transforms


def _world_cases(rng):
    yield Case("random 5-joint tree", ([-1, 0, 1, 1, 3], _random_rigid(rng, (5,))))
    yield Case("root only", ([-1], _random_rigid(rng, (1,))))
    v = Vary(rng)
    tree = [-1, 0, 1, 0] if v.public else _random_parents(rng, int(rng.integers(5, 12)))
    yield Case("identity locals", (tree, np.broadcast_to(np.eye(4), (len(tree), 4, 4)).copy()))
    v = Vary(rng)
    steps = v.uniform(np.eye(3), -1.0, 1.0, (3, 3))
    yield Case("pure translations along a chain", ([-1, 0, 1], _rigid(np.broadcast_to(np.eye(3), (3, 3, 3)), steps)))
    h = humanoid()
    yield Case("humanoid tree, batch of 3 frames", (h.parents.tolist(), _random_rigid(rng, (3, h.n_joints))))
    yield Case("deep chain: 40 joints", (list(range(-1, 39)), _random_rigid(rng, (40,))))
    for k in range(5):
        J = int(rng.integers(2, 12))
        yield Case(f"random tree {k + 1} ({J} joints)", (_random_parents(rng, J), _random_rigid(rng, (J,))))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("4-joint tree, batch of 4 frames", ([-1, 0, 0, 2], _random_rigid(rng, (4, 4))))


WORLD_TRANSFORMS = Exercise(
    name="world_transforms",
    points=3,
    oracle=world_transforms,
    cases=_world_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("local @ parent", ORDER_HINT, lambda p, L: _chain_world(p, L, "local@parent")),
        Misconception("forgot the parent's transform", PARENT_HINT, lambda p, L: _chain_world(p, L, "no parent")),
        Misconception("parent's local instead of its world transform", "Multiply by the parent's *world* "
                      "transform (already composed up to the root), not by its local one.",
                      lambda p, L: _chain_world(p, L, "parent local")),
        Misconception("previous joint instead of the parent (W[j-1])", PREVIOUS_HINT,
                      lambda p, L: _chain_world(p, L, "previous")),
    ),
)


# --------------------------------------------------------------------------- leg_sensor_position


def _leg_cases(rng):
    v = Vary(rng)
    bent = v.uniform(np.array([10, -20, 15, -30, 25, 10, 60, -20, 15]) * DEG, -1.2, 1.2, 9)
    hip = v.uniform(np.array([0.1, 1.0, -0.2]), -1.5, 1.5, 3)
    yield Case(f"bent leg, hip at ({', '.join(f'{c:.2g}' for c in hip)})", (hip, bent, LEG_OFFSETS, LEG_SENSOR))
    v = Vary(rng)
    yield Case(v.name("zero angles", "zero angles, hip moved"), (v.uniform(np.zeros(3), -1.5, 1.5, 3), np.zeros(9),
                                                              LEG_OFFSETS, LEG_SENSOR))
    v = Vary(rng)
    yield Case("hip translation only", (v.uniform(np.array([1.0, 2.0, 3.0]), -3, 3, 3), np.zeros(9), LEG_OFFSETS,
                                        LEG_SENSOR))
    v = Vary(rng)
    knee = np.zeros(9)
    knee[6] = np.pi / 2
    yield Case(v.name("knee 90°", "knee 90°, hip moved"), (v.uniform(np.zeros(3), -1.5, 1.5, 3), knee, LEG_OFFSETS,
                                                          LEG_SENSOR))
    v = Vary(rng)
    knee180 = np.zeros(9)
    knee180[6] = np.pi
    yield Case(v.name("knee folded 180°", "knee folded 180°, hip moved"), (v.uniform(np.zeros(3), -1.5, 1.5, 3),
                                                                          knee180, LEG_OFFSETS, LEG_SENSOR))
    v = Vary(rng)
    lock = np.zeros(9)
    lock[:3] = [v.angle(0.4), np.pi / 2, v.angle(-0.3)]
    yield Case("hip at gimbal lock (φh = 90°)", (np.zeros(3), lock, LEG_OFFSETS, LEG_SENSOR))
    v = Vary(rng)
    yield Case("sensor at the ankle (v_s = 0)", (v.uniform(np.zeros(3), -1.5, 1.5, 3),
                                                 v.uniform(bent if v.public else np.zeros(9), -1.2, 1.2, 9),
                                                 LEG_OFFSETS, np.zeros(3)))
    yield Case("batch of 4 poses", (rng.normal(size=(4, 3)), rng.uniform(-np.pi, np.pi, size=(4, 9)),
                                    LEG_OFFSETS, LEG_SENSOR))
    for k in range(5):
        yield Case(f"random {k + 1}", (rng.normal(size=3), rng.uniform(-np.pi, np.pi, size=9),
                                       rng.normal(scale=0.4, size=(3, 3)), rng.normal(scale=0.2, size=3)))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("batch of 3 poses", (rng.normal(size=(3, 3)), rng.uniform(-np.pi, np.pi, size=(3, 9)), LEG_OFFSETS,
                                    LEG_SENSOR))


_LEG_DOFS = ("xyz", "xyz", "x", "xz")


def _leg_factors(hip, angles, offsets, seqs=_LEG_DOFS):
    """The slide's factors [T(h), R_h, T_t, R_t, T_c, R_c, T_f, R_f] as 4x4 arrays."""
    hip, angles, offsets = (np.asarray(x, dtype=float) for x in (hip, angles, offsets))
    lead = np.broadcast_shapes(hip.shape[:-1], angles.shape[:-1])
    eye = np.broadcast_to(np.eye(3), lead + (3, 3))
    zero = np.zeros(lead + (3,))
    starts = (0, 3, 6, 7)
    factors = [_rigid(eye, np.broadcast_to(hip, lead + (3,)))]
    for j, seq in enumerate(seqs):
        a = np.broadcast_to(angles[..., starts[j]:starts[j] + len(seq)], lead + (len(seq),))
        if j > 0:
            factors.append(_rigid(eye, np.broadcast_to(offsets[j - 1], lead + (3,))))
        factors.append(_rigid(joint_rotation(seq, a), zero))
    return factors


def _apply(factors, sensor):
    M = factors[0]
    for F in factors[1:]:
        M = M @ F
    s = np.asarray(sensor, dtype=float)
    return np.einsum("...ij,...j->...i", M[..., :3, :3], s) + M[..., :3, 3]


def _leg_reversed(hip, angles, offsets, sensor):
    return _apply(_leg_factors(hip, angles, offsets)[::-1], sensor)


def _leg_r_then_t(hip, angles, offsets, sensor):
    f = _leg_factors(hip, angles, offsets)
    return _apply([f[0], f[1], f[3], f[2], f[5], f[4], f[7], f[6]], sensor)


def _leg_no_hip_rotation(hip, angles, offsets, sensor):
    f = _leg_factors(hip, angles, offsets)
    return _apply([f[0]] + f[2:], sensor)


def _leg_hip_reversed(hip, angles, offsets, sensor):
    f = _leg_factors(hip, angles, offsets)
    a = np.asarray(angles, dtype=float)[..., [2, 1, 0]]
    f[1] = _rigid(joint_rotation("zyx", a), np.zeros(a.shape[:-1] + (3,)))
    return _apply(f, sensor)


def _leg_zyx(hip, angles, offsets, sensor):
    return _apply(_leg_factors(hip, angles, offsets, ("zyx", "zyx", "x", "zx")), sensor)


LEG_SENSOR_POSITION = Exercise(
    name="leg_sensor_position",
    points=3,
    oracle=leg_sensor_position,
    cases=_leg_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("reversed product order", "Compose from the hip down to the foot: "
                      "v_w = T(h) R_h T_t R_t T_c R_c T_f R_f v_s, and the factor nearest v_s acts first.",
                      _leg_reversed),
        Misconception(RT_NAME, RT_HINT, _leg_r_then_t),
        Misconception("forgot the hip's rotation", "The hip's R(θh, φh, σh) turns the whole leg: "
                      "it sits between T(x_h, y_h, z_h) and the thigh's TR.", _leg_no_hip_rotation),
        Misconception("hip's rotation in reversed order (Rz Ry Rx)", "The hip's R(θh, φh, σh) is "
                      "Rx(θh) @ Ry(φh) @ Rz(σh), in the order of its axis letters, like every other joint; "
                      "Rz(σh) @ Ry(φh) @ Rx(θh) is the extrinsic reading.", _leg_hip_reversed),
        Misconception("axes in reversed order", "R(θ, φ, σ) is Rx(θ) @ Ry(φ) @ Rz(σ) (and the foot's "
                      "Rx(θf) @ Rz(φf)), in the order of the axis letters.", _leg_zyx),
        Misconception("degrees for radians", DEGREES_HINT,
                      lambda h, a, o, s: leg_sensor_position(h, np.radians(a), o, s)),
        Misconception("sensor offset ignored", "That is where the foot joint is: the sensor sits at v_s in the "
                      "foot's frame, so apply the whole product to v_s (the last factor acts on it first), not "
                      "just read the translation column.",
                      lambda h, a, o, s: leg_sensor_position(h, a, o, np.zeros(3))),
        Misconception("hip translation missing", "The leg hangs from the hip at (x_h, y_h, z_h): the product starts "
                      "with T(x_h, y_h, z_h), before the hip's rotation.",
                      lambda h, a, o, s: leg_sensor_position(np.zeros(3), a, o, s)),
    ),
)


# --------------------------------------------------------------------------- bone_length_violation


def _bone_cases(rng):
    arm = [-1, 0, 1, 1]
    offsets = np.array([[0.0, 0, 0], [1.0, 0, 0], [0, 0.5, 0], [0, 0, 2.0]])
    stretched = np.array([[0.0, 0, 0], [0, 2.0, 0], [0, 2.0, 0.25], [3.0, 2.0, 0]])
    v = Vary(rng)   # lengths do not change when the whole pose turns and moves
    yield Case("stretched, shrunk and moved bones", (v.turned(stretched) + v.uniform(np.array([0.5, -1, 2]), -3, 3, 3),
                                                     arm, offsets))
    rest = np.array([[0.0, 0, 0], [1.0, 0, 0], [1.0, 0.5, 0], [1.0, 0, 2.0]])
    v = Vary(rng)
    R = rot_axis("y", 0.7) @ rot_axis("x", -0.4) if v.public else v.rotation()
    yield Case("rest pose, turned and moved: no violation", (rest @ R.T + v.uniform(np.array([1, 2, 3]), -3, 3, 3),
                                                             arm, offsets))
    v = Vary(rng)
    yield Case("root only", (v.uniform(np.array([[1.0, 2.0, 3.0]]), -3, 3, (1, 3)), [-1], np.zeros((1, 3))))
    v = Vary(rng)
    knee = np.zeros(9)
    knee[6] = v.angle(np.pi / 2, 0.8, 2.8)
    p01 = joint_positions(leg(), np.stack([np.zeros(9), knee]), [0, 1, 0])
    yield Case("average of two leg poses (bones shrink)", (v.turned(p01.mean(axis=0)), leg().parents.tolist(),
                                                           leg().offsets))
    yield Case("batch of 3 noisy poses", (stretched + rng.normal(scale=0.1, size=(3, 4, 3)), arm, offsets))
    for k in range(5):
        J = int(rng.integers(2, 9))
        yield Case(f"random {k + 1} ({J} joints)", (rng.normal(size=(J, 3)), _random_parents(rng, J),
                                                    rng.normal(size=(J, 3))))
    # a batch as long as another axis of the answer: a misplaced axis broadcasts there without an error
    yield Case("batch of 3 poses of 3 joints", (rng.normal(size=(3, 3, 3)), [-1, 0, 1], rng.normal(size=(3, 3))))


def _bones_squared(positions, parents, offsets):
    P, o = np.asarray(positions, dtype=float), np.asarray(offsets, dtype=float)
    out = np.zeros(P.shape[:-1])
    p = np.asarray(parents)[1:]
    out[..., 1:] = np.sum((P[..., 1:, :] - P[..., p, :]) ** 2, -1) - np.sum(o[1:] ** 2, -1)
    return out


def _bones_from_root(positions, parents, offsets):
    P, o = np.asarray(positions, dtype=float), np.asarray(offsets, dtype=float)
    out = np.linalg.norm(P - P[..., :1, :], axis=-1) - np.linalg.norm(o, axis=-1)
    out[..., 0] = 0.0
    return out


BONE_LENGTH_VIOLATION = Exercise(
    name="bone_length_violation",
    points=2,
    oracle=bone_length_violation,
    cases=_bone_cases,
    compare=allclose(atol=1e-9),
    misconceptions=(
        Misconception("squared lengths", "Compare lengths, not squared lengths: "
                      "‖p_j - p_parent‖ - ‖o_j‖.", _bones_squared),
        Misconception("measured from the root", "A bone joins a joint to its parent, not to the root: "
                      "use positions[parents[j]].", _bones_from_root),
        Misconception("unsigned", "Keep the sign: positive when a bone is longer than at rest, negative "
                      "when shorter.", lambda p, q, o: np.abs(bone_length_violation(p, q, o))),
    ),
)


# --------------------------------------------------------------------------- count_dofs


def _letters(rng, count: int) -> str:
    """``count`` different axis letters in a random order."""
    return "".join(rng.permutation(list("xyz"))[:count])


def _count_cases(rng):
    v = Vary(rng)
    dofs = list(leg().dofs) if v.public else [_letters(rng, len(d)) for d in leg().dofs]
    yield Case(v.name("the slides' leg", "a leg like the slides' (3, 3, 1 and 2 DOFs)"), (dofs,))
    yield Case("root only, 3 rotations", (["xyz"],))
    yield Case("root only, fixed and not translating", ([""], False))
    v = Vary(rng)
    hinges = int(rng.integers(3, 7)) if not v.public else 3
    arm = ["z", "z", "z", ""] if v.public else [str(rng.choice(list("xyz"))) for _ in range(hinges)] + [""]
    yield Case(v.name("planar arm (no root translation)", f"planar arm of {len(arm) - 1} hinges (no root translation)"),
               (arm, False))
    v = Vary(rng)
    body = list(humanoid().dofs) if v.public else [_letters(rng, len(d)) for d in humanoid().dofs]
    yield Case(v.name("humanoid", "a humanoid's joints, axes reordered"), (body,))
    for k in range(4):
        J = int(rng.integers(1, 15))
        dofs = [str(rng.choice(["", "x", "y", "z", "xz", "yz", "xy", "xyz", "zxy"])) for _ in range(J)]
        yield Case(f"random {k + 1} ({J} joints)", (dofs, bool(rng.integers(0, 2))))


def _count_positions_only(dofs, root_translation=True):
    h, _, _ = count_dofs(dofs, root_translation)
    return h, 3 * len(dofs), 3 * len(dofs) - h


def _count_no_root_translation(dofs, root_translation=True):
    h, e, c = count_dofs(dofs, root_translation)
    return (h - 3, e, c + 3) if root_translation else (h, e, c)


def _count_positional_only(dofs, root_translation=True):
    h, e, _ = count_dofs(dofs, root_translation)
    return h, e, 3 * (len(dofs) - 1)


_exact = allclose(atol=0, rtol=0)

COUNT_DOFS = Exercise(
    name="count_dofs",
    points=1,
    oracle=count_dofs,
    cases=_count_cases,
    compare=each(_exact, _exact, _exact, names=("hierarchy", "explicit", "constraints")),
    hint=(r"With $J$ joints and $|d_j|$ letters in `dofs[j]`: `hierarchy` $= \sum_j |d_j|$ (+3 if the root "
          r"translates); `explicit` $= 6J$; `constraints` $= 3(J-1) + \sum_j (3 - |d_j|)$ (+3 if the root is "
          r"pinned). Check: `hierarchy == explicit - constraints`."),
    misconceptions=(
        Misconception("bones as points", "A free bone is a rigid body: 3 numbers for its position and 3 for "
                      "its orientation, so 6 per bone.", _count_positions_only),
        Misconception("forgot the root translation", "When the root can move, the hierarchy has 3 more "
                      "numbers: the root translation (x_h, y_h, z_h).", _count_no_root_translation),
        Misconception("only positional constraints", "Besides pinning each joint to its parent (3 each), a "
                      "joint with k < 3 DOFs forbids 3 - k rotations.", _count_positional_only),
    ),
)


PREDICT_LEG_CONSTRAINTS = prediction(
    "predict_leg_constraints", 12, tolerance=0,
    wrong={
        9: "Pinning each of the 3 child bones to its parent gives 9 equations; a joint with k < 3 DOFs also "
           "forbids 3 - k rotations (the knee 2, the ankle 1).",
        24: "24 is what the explicit form stores (6 numbers per bone); the constraints are what it stores "
            "beyond the leg's DOFs.",
        15: "The hip is free to move here: its translation is 3 DOFs, not 3 constraints.",
    },
    hint="Count the numbers the explicit form stores (6 per bone), then subtract the leg's DOFs.",
)


EXERCISES = [PREDICT_LEG_CONSTRAINTS, COUNT_DOFS, BONE_LENGTH_VIOLATION, PLANAR_FK, JOINT_ROTATION, WORLD_TRANSFORMS,
             LEG_SENSOR_POSITION]
