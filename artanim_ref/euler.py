"""Euler angles: the 12 axis sequences, intrinsic and extrinsic, both ways.

Euler angles are arrays of shape ``(..., 3)``; ``seq`` is a string of three
axis letters from ``x, y, z`` with no two consecutive letters equal, and
``angles[..., n]`` turns about the axis ``seq[n]``. There are 12 sequences:

* 6 **Tait-Bryan** sequences, three different axes: ``xyz xzy yxz yzx zxy zyx``;
* 6 **proper Euler** sequences, first axis repeated last: ``xyx xzx yxy yzy zxz zyz``.

**Intrinsic** (the default) turns about the moving axes, each rotation about an
axis of the frame the previous ones produced, so the matrices multiply in
reading order:

.. math::

    R_{\\text{intrinsic } ijk}(a_0, a_1, a_2) = R_i(a_0)\\,R_j(a_1)\\,R_k(a_2).

**Extrinsic** (``extrinsic=True``) turns about the fixed axes, so the first
rotation is applied first and multiplies from the right:

.. math::

    R_{\\text{extrinsic } ijk}(a_0, a_1, a_2) = R_k(a_2)\\,R_j(a_1)\\,R_i(a_0).

Hence an intrinsic sequence with angles ``a`` equals the extrinsic *reversed*
sequence with *reversed* angles: intrinsic ``"xyz"`` with ``(a0, a1, a2)`` is
extrinsic ``"zyx"`` with ``(a2, a1, a0)``.

Extraction (matrix or quaternion to angles) follows Bernardes and Viollet: one
formula for all 12 sequences, read off the quaternion with ``atan2``, so it is
accurate everywhere, including arbitrarily close to gimbal lock (the middle
angle at ±π/2 for Tait-Bryan, 0 or π for proper Euler). Returned angles lie in

* first and third: ``(-π, π]``;
* middle: ``[-π/2, π/2]`` for Tait-Bryan, ``[0, π]`` for proper Euler.

At gimbal lock only the sum (or difference) of the first and third angles is
determined. When the rotation is *exactly* locked, the third angle is set to 0
and the first carries the whole turn; no tolerance band is used, so a rotation
a hair away from lock gets its own, exact, angles.

References
----------
E. Bernardes and S. Viollet, "Quaternion to Euler angles conversion: A direct,
general and computationally efficient method", PLoS ONE 17(11): e0276302, 2022.
https://doi.org/10.1371/journal.pone.0276302
"""

from __future__ import annotations

import numpy as np

from artanim_ref._blocks import blockwise
from artanim_ref._validate import as_float_array, as_quat
from artanim_ref.quaternion import axis_angle_to_quat, matrix_to_quat, quat_mul

AXIS_INDEX = {"x": 0, "y": 1, "z": 2}

TAIT_BRYAN_SEQUENCES = ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx")
"""The 6 sequences with three different axes."""

PROPER_EULER_SEQUENCES = ("xyx", "xzx", "yxy", "yzy", "zxz", "zyz")
"""The 6 sequences whose first axis is repeated last."""

EULER_SEQUENCES = TAIT_BRYAN_SEQUENCES + PROPER_EULER_SEQUENCES
"""All 12 valid Euler sequences."""


def parse_sequence(seq) -> tuple[int, int, int]:
    """Axis indices (0 = x, 1 = y, 2 = z) of an Euler sequence.

    Parameters
    ----------
    seq : str
        Three lower-case letters from ``x, y, z``, no two consecutive equal.

    Returns
    -------
    tuple of int
        ``(i, j, k)`` with ``seq == "xyz"[i] + "xyz"[j] + "xyz"[k]``.

    Raises
    ------
    ValueError
        If ``seq`` is not one of :data:`EULER_SEQUENCES`, with the reason.
    """
    valid = ", ".join(EULER_SEQUENCES)
    if not isinstance(seq, str):
        raise ValueError(f"seq must be a string such as 'xyz', got {type(seq).__name__}; valid sequences: {valid}")
    if len(seq) != 3:
        raise ValueError(f"seq must have exactly 3 letters, got {seq!r} ({len(seq)}); valid sequences: {valid}")
    if any(letter not in AXIS_INDEX for letter in seq):
        hint = " (use lower case)" if seq.lower() in EULER_SEQUENCES else ""
        raise ValueError(f"seq must use only the letters 'x', 'y', 'z'{hint}, got {seq!r}; valid sequences: {valid}")
    if seq[0] == seq[1] or seq[1] == seq[2]:
        raise ValueError(
            f"seq {seq!r} turns twice in a row about the same axis, so it cannot describe every "
            f"rotation; consecutive axes must differ. Valid sequences: {valid}"
        )
    return AXIS_INDEX[seq[0]], AXIS_INDEX[seq[1]], AXIS_INDEX[seq[2]]


def _intrinsic_order(angles, seq, extrinsic):
    """Axes and angles of the intrinsic sequence equal to ``(seq, extrinsic)``."""
    axes = parse_sequence(seq)
    angles = as_float_array(angles, "angles", (3,))
    if extrinsic:
        return axes[::-1], angles[..., ::-1]
    return axes, angles


def _rotate_columns(M, axis, c, s):
    """``M @ R_axis(θ)`` with ``c = cos θ``, ``s = sin θ``, for ``M`` a 3x3 list of entries.

    Right-multiplying by an elemental rotation mixes only the two columns
    ``u, w`` orthogonal to the axis: ``col_u' = c col_u + s col_w`` and
    ``col_w' = c col_w - s col_u``. Entries that are exactly 0 are ``None``
    and are skipped, so no work is spent on them.
    """
    u, w = (axis + 1) % 3, (axis + 2) % 3

    def combine(p, x, q, y):  # p * x + q * y
        if x is None:
            return None if y is None else q * y
        return p * x if y is None else p * x + q * y

    for row in M:
        row[u], row[w] = combine(c, row[u], s, row[w]), combine(c, row[w], -s, row[u])
    return M


@blockwise((3,))
def euler_to_matrix(angles, seq, extrinsic=False) -> np.ndarray:
    """Rotation matrices from Euler angles.

    .. math::

        \\text{intrinsic } ijk:\\; R = R_i(a_0)\\,R_j(a_1)\\,R_k(a_2), \\qquad
        \\text{extrinsic } ijk:\\; R = R_k(a_2)\\,R_j(a_1)\\,R_i(a_0),

    with :math:`R_x, R_y, R_z` the elemental rotations of
    :mod:`artanim_ref.rotations`. The product is evaluated column by column
    from the sines and cosines, without building the three matrices.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Angles in radians; ``angles[..., n]`` turns about ``seq[n]``.
    seq : str
        One of :data:`EULER_SEQUENCES`, e.g. ``"xyz"`` or ``"zxz"``.
    extrinsic : bool, default False
        Turn about the fixed axes instead of the moving ones.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> from artanim_ref.rotations import rot_x, rot_y, rot_z
    >>> a = [0.1, 0.2, 0.3]
    >>> np.allclose(euler_to_matrix(a, "xyz"), rot_x(0.1) @ rot_y(0.2) @ rot_z(0.3))
    True
    >>> np.allclose(euler_to_matrix(a, "xyz", extrinsic=True), rot_z(0.3) @ rot_y(0.2) @ rot_x(0.1))
    True
    """
    (i, j, k), a = _intrinsic_order(angles, seq, extrinsic)
    c, s = np.cos(a), np.sin(a)
    c0, c1, c2 = np.moveaxis(c, -1, 0)
    s0, s1, s2 = np.moveaxis(s, -1, 0)

    M = [[1.0 if r == col else None for col in range(3)] for r in range(3)]
    for axis, cn, sn in ((i, c0, s0), (j, c1, s1), (k, c2, s2)):
        _rotate_columns(M, axis, cn, sn)

    R = np.empty(a.shape[:-1] + (3, 3))
    for r in range(3):
        for col in range(3):
            R[..., r, col] = 0.0 if M[r][col] is None else M[r][col]
    return R


def euler_to_quat(angles, seq, extrinsic=False) -> np.ndarray:
    """Unit quaternions from Euler angles, as products of elemental quaternions.

    With :math:`q_i(a) = (\\cos\\frac{a}{2}, \\sin\\frac{a}{2}\\,\\mathbf{e}_i)`,

    .. math::

        \\text{intrinsic } ijk:\\; q = q_i(a_0) \\otimes q_j(a_1) \\otimes q_k(a_2), \\qquad
        \\text{extrinsic } ijk:\\; q = q_k(a_2) \\otimes q_j(a_1) \\otimes q_i(a_0),

    so ``quat_to_matrix(euler_to_quat(a, seq)) == euler_to_matrix(a, seq)``.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Angles in radians; ``angles[..., n]`` turns about ``seq[n]``.
    seq : str
        One of :data:`EULER_SEQUENCES`.
    extrinsic : bool, default False
        Turn about the fixed axes instead of the moving ones.

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternions, scalar first. The sign is whatever the product
        gives (``q`` and ``-q`` are the same rotation).

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.quaternion import quat_to_matrix
    >>> a = np.array([0.3, -0.5, 1.2])
    >>> np.allclose(quat_to_matrix(euler_to_quat(a, "xyz")), euler_to_matrix(a, "xyz"))
    True
    >>> np.round(euler_to_quat([0.0, 0.0, np.pi], "xyz"), 12) + 0.0   # 180° about z
    array([0., 0., 0., 1.])
    """
    axes, a = _intrinsic_order(angles, seq, extrinsic)
    basis = np.eye(3)
    q0, q1, q2 = (axis_angle_to_quat(basis[axes[n]], a[..., n]) for n in range(3))
    return quat_mul(quat_mul(q0, q1), q2)


def _wrap(angle):
    """``angle`` in ``(-2π, 2π]`` shifted into ``(-π, π]`` (exact when already inside)."""
    return np.where(angle > np.pi, angle - 2 * np.pi, np.where(angle <= -np.pi, angle + 2 * np.pi, angle))


def quat_to_euler(q, seq, extrinsic=False) -> np.ndarray:
    """Euler angles of the rotations ``q`` represents (Bernardes and Viollet, 2022).

    For the extrinsic sequence :math:`ijk` (an intrinsic one is handled as the
    extrinsic reversed sequence, then its angles are reversed), with
    :math:`q = (q_0, q_1, q_2, q_3)` and :math:`\\epsilon = \\pm 1` the parity of
    the permutation :math:`(i, j, k)` (for proper Euler sequences :math:`k`
    is replaced by the third axis), the method forms

    .. math::

        (a, b, c, d) =
        \\begin{cases}
        (q_0,\\; q_i,\\; q_j,\\; \\epsilon q_k) & \\text{proper Euler} \\\\
        (q_0 - q_j,\\; q_i + \\epsilon q_k,\\; q_j + q_0,\\; \\epsilon q_k - q_i) & \\text{Tait-Bryan}
        \\end{cases}

    which for a proper Euler sequence equals
    :math:`(\\cos\\frac{\\theta_2}{2}\\cos\\theta_+,\\; \\cos\\frac{\\theta_2}{2}\\sin\\theta_+,\\;
    \\sin\\frac{\\theta_2}{2}\\cos\\theta_-,\\; \\sin\\frac{\\theta_2}{2}\\sin\\theta_-)`
    up to scale, with :math:`\\theta_\\pm = (\\theta_3 \\pm \\theta_1)/2`. Then

    .. math::

        \\theta_2 = 2\\,\\mathrm{atan2}(\\sqrt{c^2+d^2}, \\sqrt{a^2+b^2}),\\quad
        \\theta_+ = \\mathrm{atan2}(b, a),\\quad \\theta_- = \\mathrm{atan2}(d, c),\\quad
        \\theta_1 = \\theta_+ - \\theta_-,\\quad \\theta_3 = \\theta_+ + \\theta_-,

    and for a Tait-Bryan sequence :math:`\\theta_3 \\leftarrow \\epsilon\\theta_3`,
    :math:`\\theta_2 \\leftarrow \\theta_2 - \\pi/2` (the Tait-Bryan case is a
    proper Euler one seen through a 90° change of basis).

    Every quantity is an ``atan2``, so nothing is lost near gimbal lock: when
    :math:`c, d` (or :math:`a, b`) are tiny, :math:`\\theta_-` (or
    :math:`\\theta_+`) is less precise, but the rotation depends on it only
    through a factor of the same tiny size. Only when :math:`c = d = 0` (or
    :math:`a = b = 0`) exactly is the third angle set to 0.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Non-zero quaternions, scalar first; their norm does not matter.
    seq : str
        One of :data:`EULER_SEQUENCES`.
    extrinsic : bool, default False
        Angles about the fixed axes instead of the moving ones.

    Returns
    -------
    ndarray, shape (..., 3)
        First and third angles in ``(-π, π]``; the middle one in
        ``[-π/2, π/2]`` (Tait-Bryan) or ``[0, π]`` (proper Euler). At exact
        gimbal lock the third angle is 0. Satisfies
        ``euler_to_quat(quat_to_euler(q, seq), seq) == ±q / |q|``.

    References
    ----------
    E. Bernardes and S. Viollet, PLoS ONE 17(11): e0276302, 2022.

    Examples
    --------
    >>> import numpy as np
    >>> a = np.array([0.3, -0.5, 1.2])
    >>> np.allclose(quat_to_euler(euler_to_quat(a, "zyx"), "zyx"), a)   # away from gimbal lock
    True
    >>> np.allclose(quat_to_euler(-euler_to_quat(a, "zyx"), "zyx"), a)  # -q: the same angles
    True
    """
    i, j, k = parse_sequence(seq)
    q = as_quat(q)
    if not extrinsic:
        i, k = k, i
    proper = i == k
    if proper:
        k = 3 - i - j
    sign = (i - j) * (j - k) * (k - i) // 2  # +1 for an even permutation of (0, 1, 2), -1 for odd

    w, qi, qj, qk = q[..., 0], q[..., 1 + i], q[..., 1 + j], sign * q[..., 1 + k]
    if proper:
        a, b, c, d = w, qi, qj, qk
    else:
        a, b, c, d = w - qj, qi + qk, qj + w, qk - qi

    hypot_ab, hypot_cd = np.hypot(a, b), np.hypot(c, d)
    middle = 2.0 * np.arctan2(hypot_cd, hypot_ab)
    half_sum = np.arctan2(b, a)
    half_diff = np.arctan2(d, c)
    third_sign = 1 if proper else sign
    first = half_sum - half_diff
    third = third_sign * (half_sum + half_diff)
    if not proper:
        middle = middle - 0.5 * np.pi

    # Exact gimbal lock: only θ+ (middle angle 0) or θ- (middle angle π) is
    # defined. The third angle *as returned* becomes 0; for an intrinsic
    # sequence that is the extrinsic first angle, because of the reversal.
    lock_zero, lock_pi = hypot_cd == 0, hypot_ab == 0
    locked = lock_zero | lock_pi
    if np.any(locked):
        turn = np.where(lock_zero, 2.0 * half_sum, 2.0 * half_diff)
        if extrinsic:
            first = np.where(locked, np.where(lock_zero, turn, -turn), first)
            third = np.where(locked, 0.0, third)
        else:
            first = np.where(locked, 0.0, first)
            third = np.where(locked, third_sign * turn, third)

    angles = np.stack([_wrap(first), middle, _wrap(third)], axis=-1)
    return angles if extrinsic else angles[..., ::-1]


@blockwise((3, 3))
def matrix_to_euler(R, seq, extrinsic=False) -> np.ndarray:
    """Euler angles of rotation matrices: ``euler_to_matrix(matrix_to_euler(R, seq), seq) == R``.

    ``R`` is converted to a quaternion with :func:`artanim_ref.matrix_to_quat`
    (accurate at every angle) and the angles are read off it with the method of
    Bernardes and Viollet (see :func:`quat_to_euler` for the formulas). The
    result reproduces ``R`` to about 1e-15 for every sequence, including at and
    arbitrarily near gimbal lock.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices (orthogonal, det = +1).
    seq : str
        One of :data:`EULER_SEQUENCES`.
    extrinsic : bool, default False
        Angles about the fixed axes instead of the moving ones.

    Returns
    -------
    ndarray, shape (..., 3)
        First and third angles in ``(-π, π]``; the middle one in
        ``[-π/2, π/2]`` (Tait-Bryan) or ``[0, π]`` (proper Euler). At exact
        gimbal lock only the sum or the difference of the outer angles is
        defined; the third angle is returned as 0.

    Examples
    --------
    >>> R = euler_to_matrix([0.3, np.pi / 2, 0.2], "xyz")      # gimbal lock
    >>> a = matrix_to_euler(R, "xyz")
    >>> np.allclose(euler_to_matrix(a, "xyz"), R, atol=1e-14)
    True
    """
    parse_sequence(seq)
    return quat_to_euler(matrix_to_quat(R), seq, extrinsic)


def other_euler_angles(angles, seq) -> np.ndarray:
    """The second Euler triple of the same rotation.

    Away from gimbal lock every rotation has exactly two Euler triples (up to
    multiples of 2π) in each sequence. Turning the first and third angles by π
    and reflecting the middle one gives the other:

    .. math::

        (a_0, a_1, a_2) \\mapsto
        \\begin{cases}
        (a_0 + \\pi,\\; \\pi - a_1,\\; a_2 + \\pi) & \\text{Tait-Bryan} \\\\
        (a_0 + \\pi,\\; -a_1,\\; a_2 + \\pi) & \\text{proper Euler}
        \\end{cases}

    The rule is symmetric in the first and third angles, so it holds for
    intrinsic and extrinsic angles alike. Interpolating the angles gives
    different paths from the two triples: per-angle interpolation depends on
    which representative a key is stored as.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        Euler angles in radians.
    seq : str
        One of :data:`EULER_SEQUENCES`.

    Returns
    -------
    ndarray, shape (..., 3)
        The other triple, every angle wrapped into ``(-π, π]``, with
        ``euler_to_matrix(other_euler_angles(a, seq), seq) == euler_to_matrix(a, seq)``.

    Examples
    --------
    >>> a = np.radians([-126.2, 65.6, -126.2])
    >>> np.round(np.degrees(other_euler_angles(a, "xyz")), 1)
    array([ 53.8, 114.4,  53.8])
    >>> np.allclose(euler_to_matrix(other_euler_angles(a, "xyz"), "xyz"), euler_to_matrix(a, "xyz"))
    True
    """
    i, _, k = parse_sequence(seq)
    angles = as_float_array(angles, "angles", (3,))
    middle = -angles[..., 1] if i == k else np.pi - angles[..., 1]
    other = np.stack([angles[..., 0] + np.pi, middle, angles[..., 2] + np.pi], axis=-1)
    return np.pi - np.remainder(np.pi - other, 2 * np.pi)
