"""Mistakes as students write them: whole functions with one slip each, none taken from a suite.

Each function has the exercise's name and signature and is written the way a
student of that notebook would write it (numpy, and only the ``artanim_ref``
functions the notebook lets that exercise use), with the one mistake its
docstring names. ``test_feedback_never_misleads.py`` checks what the
feedback says about each of them.
"""

import numpy as np

import artanim_ref as ref

# --------------------------------------------------------------------------- 01_hierarchies


def leg_sensor_position_no_sensor_offset(hip_position, angles, offsets, sensor):
    """The foot joint's position: the sensor's own offset v_s is never applied."""
    a = np.asarray(angles, dtype=float)
    o = np.asarray(offsets, dtype=float)
    T, R = ref.translation, ref.make_transform
    M = (T(hip_position) @ R(ref.rot_x(a[..., 0]) @ ref.rot_y(a[..., 1]) @ ref.rot_z(a[..., 2]))
         @ T(o[0]) @ R(ref.rot_x(a[..., 3]) @ ref.rot_y(a[..., 4]) @ ref.rot_z(a[..., 5]))
         @ T(o[1]) @ R(ref.rot_x(a[..., 6]))
         @ T(o[2]) @ R(ref.rot_x(a[..., 7]) @ ref.rot_z(a[..., 8])))
    return M[..., :3, 3]


def leg_sensor_position_no_hip_translation(hip_position, angles, offsets, sensor):
    """T(x_h, y_h, z_h) left out: the leg hangs from the origin."""
    a = np.asarray(angles, dtype=float)
    o = np.asarray(offsets, dtype=float)
    T, R = ref.translation, ref.make_transform
    M = (R(ref.rot_x(a[..., 0]) @ ref.rot_y(a[..., 1]) @ ref.rot_z(a[..., 2]))
         @ T(o[0]) @ R(ref.rot_x(a[..., 3]) @ ref.rot_y(a[..., 4]) @ ref.rot_z(a[..., 5]))
         @ T(o[1]) @ R(ref.rot_x(a[..., 6]))
         @ T(o[2]) @ R(ref.rot_x(a[..., 7]) @ ref.rot_z(a[..., 8])))
    return ref.transform_points(M, sensor)


def planar_fk_accumulating_degrees(lengths, angles):
    """The angles turned into degrees before they are summed, then fed to cos and sin."""
    lengths = np.asarray(lengths, dtype=float)
    total = np.cumsum(np.degrees(np.asarray(angles, dtype=float)), axis=-1)
    steps = lengths[:, None] * np.stack([np.cos(total), np.sin(total)], axis=-1)
    base = np.zeros(total.shape[:-1] + (1, 2))
    return np.concatenate([base, np.cumsum(steps, axis=-2)], axis=-2)


# --------------------------------------------------------------------------- 02_euler_angles


def is_gimbal_locked_exact(angles, seq, tol=1e-6):
    """The middle angle compared with the lock angles by ==: no tolerance at all."""
    middle = np.asarray(angles, dtype=float)[..., 1]
    if seq[0] == seq[2]:
        return np.asarray(np.sin(middle) == 0)
    return np.asarray(np.cos(middle) == 0)


def matrix_to_euler_unclipped_arcsin(R, seq, extrinsic=False):
    """The middle angle read with arcsin of one entry, not clipped: |R[i, k]| can round to 1 + 2e-16."""
    R = np.asarray(R, dtype=float)
    if extrinsic:
        return matrix_to_euler_unclipped_arcsin(R, seq[::-1])[..., ::-1]
    i, j = "xyz".index(seq[0]), "xyz".index(seq[1])
    k = 3 - i - j
    eps = 1.0 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0
    if seq[0] != seq[2]:
        a1 = np.arcsin(eps * R[..., i, k])
        locked = np.abs(np.cos(a1)) < 1e-9
        a0 = np.arctan2(-eps * R[..., j, k], R[..., k, k])
        a2 = np.arctan2(-eps * R[..., i, j], R[..., i, i])
    else:
        a1 = np.arccos(np.clip(R[..., i, i], -1.0, 1.0))
        locked = np.abs(np.sin(a1)) < 1e-9
        a0 = np.arctan2(R[..., j, i], -eps * R[..., k, i])
        a2 = np.arctan2(R[..., i, j], eps * R[..., i, k])
    a0 = np.where(locked, np.arctan2(eps * R[..., k, j], R[..., j, j]), a0)
    a2 = np.where(locked, 0.0, a2)
    return np.stack([a0, a1, a2], axis=-1)


def euler_rate_jacobian_world_axes(angles, seq, extrinsic=False):
    """Every column the world axis of its letter: the turns the axes make are forgotten."""
    angles = np.asarray(angles, dtype=float)
    columns = [np.broadcast_to(np.eye(3)["xyz".index(letter)], angles.shape) for letter in seq]
    return np.stack(columns, axis=-1)


# --------------------------------------------------------------------------- 03_quaternions


def quat_conj_in_place(q):
    """Negates the vector part of the caller's array itself."""
    q[..., 1:] *= -1
    return q


def quat_to_matrix_one_pair_swapped(q):
    """Unit-quaternion matrix with the signs of the (0, 1) / (1, 0) pair exchanged: 2xy + 2wz above the diagonal."""
    q = np.asarray(q, dtype=float)
    w, x, y, z = np.moveaxis(q / np.linalg.norm(q, axis=-1, keepdims=True), -1, 0)
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def matrix_to_quat_sign_slip(R):
    """Shepperd's method with one sign slip: y from R[2, 0] - R[0, 2] instead of R[0, 2] - R[2, 0]."""
    R = np.asarray(R, dtype=float)
    out = []
    for M in R.reshape(-1, 3, 3):
        t = np.trace(M)
        if t > max(M[0, 0], M[1, 1], M[2, 2]):
            w = 0.5 * np.sqrt(1 + t)
            q = [w, (M[2, 1] - M[1, 2]) / (4 * w), (M[2, 0] - M[0, 2]) / (4 * w), (M[1, 0] - M[0, 1]) / (4 * w)]
        elif M[0, 0] >= M[1, 1] and M[0, 0] >= M[2, 2]:
            x = 0.5 * np.sqrt(1 + 2 * M[0, 0] - t)
            q = [(M[2, 1] - M[1, 2]) / (4 * x), x, (M[0, 1] + M[1, 0]) / (4 * x), (M[0, 2] + M[2, 0]) / (4 * x)]
        elif M[1, 1] >= M[2, 2]:
            y = 0.5 * np.sqrt(1 + 2 * M[1, 1] - t)
            q = [(M[2, 0] - M[0, 2]) / (4 * y), (M[0, 1] + M[1, 0]) / (4 * y), y, (M[1, 2] + M[2, 1]) / (4 * y)]
        else:
            z = 0.5 * np.sqrt(1 + 2 * M[2, 2] - t)
            q = [(M[1, 0] - M[0, 1]) / (4 * z), (M[0, 2] + M[2, 0]) / (4 * z), (M[1, 2] + M[2, 1]) / (4 * z), z]
        out.append(q)
    return np.array(out).reshape(R.shape[:-2] + (4,))


# --------------------------------------------------------------------------- 04_keyframes


def quat_exp_sin_times_v(v):
    """sin|v| multiplies v itself, not the unit direction v/|v|."""
    v = np.asarray(v, dtype=float)
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.concatenate([np.cos(n), np.sin(n) * v], axis=-1)


def interpolate_keys_extrapolating(times, values, t, method="linear"):
    """t is not clamped to the keys: past the last key (and before the first) the end segments go on."""
    times = np.asarray(times, dtype=float)
    p = np.asarray(values, dtype=float)
    t = np.asarray(t, dtype=float)
    tail = (1,) * (p.ndim - 1)
    if times.size == 1:
        return np.broadcast_to(p[0], t.shape + p.shape[1:]).copy()
    k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.size - 2)
    h = times[k + 1] - times[k]
    s = ((t - times[k]) / h).reshape(t.shape + tail)
    if method == "step":
        return np.where(s >= 1.0, p[k + 1], p[k])
    if method == "linear":
        return (1 - s) * p[k] + s * p[k + 1]
    v = ref.catmull_rom_tangents(times, p)
    h = h.reshape(s.shape)
    return ref.hermite(p[k], h * v[k], p[k + 1], h * v[k + 1], s)


def slerp_keys_global_t(times, quats, t):
    """The segment is found, but slerp gets the global t (normalised over all keys), not the segment's own s."""
    times = np.asarray(times, dtype=float)
    q = np.array(quats, dtype=float)
    t = np.asarray(t, dtype=float)
    if times.size == 1:
        return np.broadcast_to(q[0], t.shape + (4,)).copy()
    for i in range(1, len(q)):
        if np.dot(q[i - 1], q[i]) < 0:
            q[i] = -q[i]
    t = np.clip(t, times[0], times[-1])
    k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.size - 2)
    u = (t - times[0]) / (times[-1] - times[0])
    return ref.slerp(q[k], q[k + 1], u)


# --------------------------------------------------------------------------- 05_joint_constraints


def clamp_twist_clipping_a_component(q, axis, lo, hi):
    """The twist quaternion's axis component clipped to [sin(lo/2), sin(hi/2)], then renormalised."""
    q = ref.quat_normalize(q)
    swing, twist = ref.swing_twist(q, axis)
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    if twist[0] < 0:
        twist = -twist
    along = np.clip(twist[1:] @ a, np.sin(lo / 2), np.sin(hi / 2))
    clipped = np.concatenate([[twist[0]], along * a])
    return ref.quat_mul(swing, clipped / np.linalg.norm(clipped))


# --------------------------------------------------------------------------- 06_procedural


def clock_hand_tips_row_vector(seconds, lengths):
    """The hand (0, ℓ, 0) multiplied from the left, v @ R: that is Rᵀ v, the turn by -θ."""
    theta = ref.clock_angles(seconds)
    up = np.zeros(theta.shape + (3,))
    up[..., 1] = lengths
    return (up[..., None, :] @ ref.rot_z(theta))[..., 0, :2]


def bug_leg_points_no_pop_between_legs(theta1, theta2, lengths):
    """draw_bug_leg on one matrix stack, leg after leg, without the pop: each leg starts at the last foot."""
    t1, t2 = np.broadcast_arrays(np.asarray(theta1, dtype=float), np.asarray(theta2, dtype=float))
    L1, L2 = lengths
    stack = ref.MatrixStack()
    points = np.zeros(t1.shape + (3, 3))
    for index in np.ndindex(t1.shape):
        stack.push()
        stack.rotate("z", t1[index])
        points[index + (0,)] = stack.point([0.0, 0.0, 0.0])
        stack.translate([L1, 0.0, 0.0])
        points[index + (1,)] = stack.point([0.0, 0.0, 0.0])
        stack.rotate("z", t2[index])
        points[index + (2,)] = stack.point([L2, 0.0, 0.0])
    return points


def draw_bug_without_pops(leg_angles, position, stack=None):
    """No pop after each leg: the next leg starts from this leg's hip frame."""
    stack = ref.MatrixStack() if stack is None else stack
    L1, L2 = ref.BUG_LEG_LENGTHS
    legs = np.zeros((6, 3, 3))
    stack.push()
    stack.translate(position)
    body = stack.point([0, 0, 0])
    for i, (theta1, theta2) in enumerate(leg_angles):
        stack.push()
        stack.translate(ref.BUG_HIPS[i])
        stack.push()
        stack.rotate("z", theta1)
        legs[i, 0] = stack.point([0, 0, 0])
        stack.translate([L1, 0, 0])
        legs[i, 1] = stack.point([0, 0, 0])
        stack.rotate("z", theta2)
        legs[i, 2] = stack.point([L2, 0, 0])
        stack.pop()
    stack.pop()
    return body, legs


# --------------------------------------------------------------------------- 07_closed_chains_ik


def arm_angle_on_wheel_reversed(pivot, center, radius, phase):
    """atan2 of pivot − pin: the bar's direction reversed."""
    d = np.asarray(pivot, dtype=float) - ref.wheel_pin(center, radius, phase)
    return np.arctan2(d[..., 1], d[..., 0])


def close_chain_world_anchor(lengths, angles, anchor, elbow="up"):
    """The anchor handed to two_link_ik in world coordinates: neither moved to joint n − 2 nor turned."""
    angles = np.asarray(angles, dtype=float)
    n = len(lengths)
    out = angles.copy()
    out[..., n - 2:] = ref.two_link_ik(lengths[n - 2], lengths[n - 1], np.asarray(anchor, dtype=float), elbow)
    return out


def ccd_ik_arccos_turn(lengths, angles, target, iterations=100, tol=1e-6):
    """Each joint turned by arccos(â · b̂): the angle is right, its sign is lost."""
    angles = np.array(angles, dtype=float)
    target = np.asarray(target, dtype=float)
    for _ in range(iterations):
        if np.linalg.norm(target - ref.planar_fk(lengths, angles)[-1]) <= tol:
            break
        for i in reversed(range(len(angles))):
            P = ref.planar_fk(lengths, angles)
            a, b = P[-1] - P[i], target - P[i]
            na, nb = np.linalg.norm(a), np.linalg.norm(b)
            if na < 1e-12 or nb < 1e-12:
                continue
            angles[i] += np.arccos(np.clip(a @ b / (na * nb), -1.0, 1.0))
    return angles


def dls_ik_jacobian_transpose(lengths, angles, target, damping=0.05, iterations=100, tol=1e-6):
    """The step Δθ = Jᵀ e (the Jacobian-transpose method), not the damped least-squares one."""
    lengths = np.asarray(lengths, dtype=float)
    angles = np.array(angles, dtype=float)
    target = np.asarray(target, dtype=float)
    for _ in range(iterations):
        e = target - ref.planar_fk(lengths, angles)[-1]
        norm = np.linalg.norm(e)
        if norm <= tol:
            break
        e = e * min(1.0, 0.2 * lengths.sum() / norm)
        J = ref.planar_jacobian(lengths, angles)
        angles = angles + J.T @ e
    return angles


# --------------------------------------------------------------------------- 08_motion_capture_ik


def positional_jacobian_no_new_axis(axes, pivots, end):
    """end − pivots without end[..., None, :]: right for one pose, wrong or raising for a batch."""
    axes, pivots, end = (np.asarray(x, dtype=float) for x in (axes, pivots, end))
    return np.swapaxes(np.cross(axes, end - pivots), -1, -2)


def dls_step_lambda_not_squared(quats, bones, target, damping=0.1, max_swing=None, twist_range=None):
    """J Jᵀ + λ I in the solve: λ where λ² belongs."""
    quats = ref.quat_normalize(np.asarray(quats, dtype=float))
    bones = np.asarray(bones, dtype=float)
    P, Q = ref.ball_chain_fk(quats, bones)
    e = np.asarray(target, dtype=float) - P[-1]
    longest = 0.2 * np.linalg.norm(bones, axis=-1).sum()
    e = e * min(1.0, longest / max(np.linalg.norm(e), 1e-300))
    J = ref.ball_chain_jacobian(quats, bones)
    dw = (J.T @ np.linalg.solve(J @ J.T + damping * np.eye(3), e)).reshape(-1, 3)
    new = []
    for i in range(len(bones)):
        parent = Q[i - 1] if i > 0 else np.array([1.0, 0.0, 0.0, 0.0])
        turned = ref.quat_mul(ref.quat_exp(dw[i] / 2), Q[i])
        new.append(ref.quat_mul(ref.quat_conj(parent), turned))
    new = ref.quat_normalize(np.array(new))
    if max_swing is not None or twist_range is not None:
        swing = np.pi if max_swing is None else max_swing
        twist = (-np.pi, np.pi) if twist_range is None else twist_range
        new = ref.clamp_joint(new, bones, swing, twist)
    return new


def two_bone_ik_ignoring_the_pole(root, mid, tip, target, pole):
    """The elbow kept in the plane of the current limb (root, mid, target): the pole is never read."""
    r, m, t, g = (np.asarray(x, dtype=float) for x in (root, mid, tip, target))
    l1, l2 = np.linalg.norm(m - r, axis=-1), np.linalg.norm(t - m, axis=-1)
    dist = np.linalg.norm(g - r, axis=-1)
    u = (g - r) / dist[..., None]
    d = np.clip(dist, np.abs(l1 - l2), l1 + l2)
    s = m - r
    w = s - np.sum(s * u, axis=-1, keepdims=True) * u
    w = w / np.linalg.norm(w, axis=-1, keepdims=True)
    cos_a = np.clip((l1**2 + d**2 - l2**2) / (2 * l1 * d), -1.0, 1.0)
    sin_a = np.sqrt(1.0 - cos_a**2)
    new_mid = r + l1[..., None] * (cos_a[..., None] * u + sin_a[..., None] * w)
    return new_mid, r + d[..., None] * u


def floor_constraint_ignoring_height(points, normal=(0.0, 1.0, 0.0), height=0.0):
    """The unit normal is right, but the floor is taken through the origin: n·x < 0 is moved to n·x = 0."""
    x = np.asarray(points, dtype=float)
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    depth = np.maximum(0.0, -(x @ n))
    return x + depth[..., None] * n
