"""Built-in skeletons: the slides' leg, a planar arm and a humanoid.

All use metres and the world axes of the course: **y up**, the character
facing **+z**, so **+x** is the character's left (right-handed).

The slides' leg
---------------
The slide "Computing a Sensor Position" writes

.. math::

    \\mathbf{v}_w = T(x_h, y_h, z_h)\\, R(\\theta_h, \\phi_h, \\sigma_h)\\,
    TR(\\theta_t, \\phi_t, \\sigma_t)\\, TR(\\theta_c)\\, TR(\\theta_f, \\phi_f)\\, \\mathbf{v}_s

:func:`leg` is that chain, four joints with these axis letters:

============  ==========  =======  =============================================
joint         parent      dofs     meaning
============  ==========  =======  =============================================
``hip``       (root)      ``xyz``  pelvis: :math:`T(x_h,y_h,z_h)` is the root translation
``thigh``     ``hip``     ``xyz``  hip joint, 3 DOFs (flex about x, twist about y, spread about z)
``calf``      ``thigh``   ``x``    knee, a hinge about the lateral x axis
``foot``      ``calf``    ``xz``   ankle: flex about x, roll about the forward z axis
============  ==========  =======  =============================================

Each ``TR`` is ``T(offset) @ R(dofs)``, so the angle vector is
``(θh, φh, σh, θt, φt, σt, θc, θf, φf)`` and ``v_s`` is a point in the foot's frame.
"""

from __future__ import annotations

import numpy as np

from artanim_ref._validate import as_float_array, as_vec3
from artanim_ref.skeleton import Skeleton, joint_positions, sensor_position

LEG_OFFSETS = np.array([
    [0.09, -0.06, 0.0],   # thigh (hip joint) from the pelvis centre
    [0.0, -0.42, 0.0],    # calf (knee) from the hip joint
    [0.0, -0.41, 0.0],    # foot (ankle) from the knee
])
"""Rest offsets of the leg's thigh, calf and foot joints, shape (3, 3)."""

LEG_SENSOR = np.array([0.0, -0.06, 0.15])
"""A sensor on the toes, in the foot's frame."""


def leg(offsets=None) -> Skeleton:
    """The slides' leg: ``hip`` (root) -> ``thigh`` -> ``calf`` -> ``foot``, 9 DOFs.

    Parameters
    ----------
    offsets : array_like, shape (3, 3), optional
        Offsets of thigh, calf and foot from their parents; :data:`LEG_OFFSETS` by default.
    """
    offsets = LEG_OFFSETS if offsets is None else as_float_array(offsets, "offsets", (3,))
    if offsets.shape != (3, 3):
        raise ValueError(f"the leg has three offsets (thigh, calf, foot): shape (3, 3), got {offsets.shape}")
    return Skeleton(["hip", "thigh", "calf", "foot"], [-1, 0, 1, 2],
                    np.vstack([np.zeros(3), offsets]), ["xyz", "xyz", "x", "xz"])


def leg_sensor_position(hip_position, angles, offsets, sensor) -> np.ndarray:
    """The slide's formula: world position of a sensor on the leg's foot.

    .. math::

        \\mathbf{v}_w = T(\\mathbf{h})\\, R_{xyz}(\\theta_h, \\phi_h, \\sigma_h)\\,
        T(\\mathbf{o}_t) R_{xyz}(\\theta_t, \\phi_t, \\sigma_t)\\,
        T(\\mathbf{o}_c) R_x(\\theta_c)\\, T(\\mathbf{o}_f) R_{xz}(\\theta_f, \\phi_f)\\, \\mathbf{v}_s

    with :math:`R_{xyz}(a, b, c) = R_x(a) R_y(b) R_z(c)` and :math:`R_{xz}(a, b) = R_x(a) R_z(b)`.

    Parameters
    ----------
    hip_position : array_like, shape (..., 3)
        :math:`(x_h, y_h, z_h)`.
    angles : array_like, shape (..., 9)
        ``(θh, φh, σh, θt, φt, σt, θc, θf, φf)`` in radians.
    offsets : array_like, shape (3, 3)
        :math:`\\mathbf{o}_t, \\mathbf{o}_c, \\mathbf{o}_f`: thigh, calf and foot offsets.
    sensor : array_like, shape (..., 3)
        :math:`\\mathbf{v}_s`, in the foot's frame.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np
    >>> offsets = np.array([[0, -0.5, 0], [0, -0.5, 0], [0, -0.1, 0.1]])
    >>> leg_sensor_position([0, 1, 0], np.zeros(9), offsets, [0, 0, 0.2])   # at rest: the offsets add up
    array([ 0. , -0.1,  0.3])
    """
    hip_position = as_vec3(hip_position, "hip_position")
    sensor = as_vec3(sensor, "sensor")
    return sensor_position(leg(offsets), angles, "foot", sensor, root_translation=hip_position)


def planar_arm(lengths=(0.5, 0.4, 0.3)) -> Skeleton:
    """A planar chain in the xy plane: every joint turns about z.

    Joints ``base`` (at the origin), ``joint1``, ..., and a fixed ``tip``;
    link ``i`` has length ``lengths[i]`` along its joint's x axis, so at rest
    the arm lies straight along +x.

    Parameters
    ----------
    lengths : sequence of float, length n >= 1

    Returns
    -------
    Skeleton
        ``n + 1`` joints and ``n`` DOFs, one ``"z"`` per link.
    """
    lengths = as_float_array(lengths, "lengths", ())
    if lengths.ndim != 1 or lengths.size == 0:
        raise ValueError(f"lengths must be a 1-D list of at least one link length, got shape {lengths.shape}")
    n = lengths.size
    names = ["base"] + [f"joint{i}" for i in range(1, n)] + ["tip"]
    offsets = np.zeros((n + 1, 3))
    offsets[1:, 0] = lengths
    return Skeleton(names, list(range(-1, n)), offsets, ["z"] * n + [""])


def planar_fk(lengths, angles) -> np.ndarray:
    """Joint positions of a planar chain with relative joint angles.

    .. math::

        \\mathbf{p}_0 = \\mathbf{0}, \\qquad
        \\mathbf{p}_{i+1} = \\mathbf{p}_i + l_i \\begin{pmatrix} \\cos\\Theta_i \\\\ \\sin\\Theta_i \\end{pmatrix},
        \\qquad \\Theta_i = \\theta_0 + \\cdots + \\theta_i

    Parameters
    ----------
    lengths : array_like, shape (n,)
        Link lengths.
    angles : array_like, shape (..., n)
        Radians; ``angles[..., i]`` is joint ``i``'s angle relative to link ``i - 1``.

    Returns
    -------
    ndarray, shape (..., n + 1, 2)
        The base, every joint, and the tip.

    Examples
    --------
    >>> import numpy as np
    >>> np.round(planar_fk([1.0, 1.0], [np.pi / 2, -np.pi / 2]), 12) + 0.0   # base, elbow, tip
    array([[0., 0.],
           [0., 1.],
           [1., 1.]])
    """
    arm = planar_arm(lengths)
    return joint_positions(arm, angles)[..., :2]


_HUMANOID = [
    # name, parent, offset (m), dofs
    ("pelvis", None, (0.0, 0.95, 0.0), "xyz"),
    ("spine", "pelvis", (0.0, 0.10, 0.0), "xyz"),
    ("chest", "spine", (0.0, 0.18, 0.0), "xyz"),
    ("neck", "chest", (0.0, 0.22, 0.0), "xyz"),
    ("head", "neck", (0.0, 0.12, 0.0), ""),
    ("l_shoulder", "chest", (0.18, 0.17, 0.0), "xyz"),
    ("l_elbow", "l_shoulder", (0.28, 0.0, 0.0), "y"),
    ("l_wrist", "l_elbow", (0.25, 0.0, 0.0), "yz"),
    ("l_hand", "l_wrist", (0.08, 0.0, 0.0), ""),
    ("r_shoulder", "chest", (-0.18, 0.17, 0.0), "xyz"),
    ("r_elbow", "r_shoulder", (-0.28, 0.0, 0.0), "y"),
    ("r_wrist", "r_elbow", (-0.25, 0.0, 0.0), "yz"),
    ("r_hand", "r_wrist", (-0.08, 0.0, 0.0), ""),
    ("l_hip", "pelvis", (0.09, -0.06, 0.0), "xyz"),
    ("l_knee", "l_hip", (0.0, -0.42, 0.0), "x"),
    ("l_ankle", "l_knee", (0.0, -0.41, 0.0), "xz"),
    ("l_toe", "l_ankle", (0.0, -0.06, 0.15), ""),
    ("r_hip", "pelvis", (-0.09, -0.06, 0.0), "xyz"),
    ("r_knee", "r_hip", (0.0, -0.42, 0.0), "x"),
    ("r_ankle", "r_knee", (0.0, -0.41, 0.0), "xz"),
    ("r_toe", "r_ankle", (0.0, -0.06, 0.15), ""),
]


def humanoid() -> Skeleton:
    """A 21-joint humanoid in a T-pose, 1.7 m tall, standing on y = 0 and facing +z.

    The pelvis is the root (3 DOFs; pass ``root_translation`` to move it);
    spine, chest and neck have 3 DOFs; shoulders ``xyz``, elbows ``y`` (a
    hinge, the arm lies along x), wrists ``yz``; hips ``xyz``, knees ``x``,
    ankles ``xz``; head, hands and toes are end points without DOFs. 36 DOFs.
    """
    names = [row[0] for row in _HUMANOID]
    parents = [-1 if row[1] is None else names.index(row[1]) for row in _HUMANOID]
    return Skeleton(names, parents, [row[2] for row in _HUMANOID], [row[3] for row in _HUMANOID])
