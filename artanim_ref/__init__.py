"""artanim_ref: reference implementations for the artanim course.

Conventions (the full page is ``docs/conventions.md``)
------------------------------------------------------
* **Quaternions** are arrays of shape ``(..., 4)``, scalar first
  ``(w, x, y, z)``, multiplied with Hamilton's rule (``i j = k``).
  ``q`` and ``-q`` are the same rotation.
* **Rotations are active and act on column vectors**: ``v' = R @ v``.
  ``R_a @ R_b`` applies ``b`` first; a child's world rotation is
  ``R_parent @ R_local``. For quaternions, ``quat_mul(p, q)`` applies ``q`` first.
* **Homogeneous transforms** are ``(..., 4, 4)``; points are ``(..., 3)``.
* **Axes are right-handed; every angle is in radians.**
* **Euler angles** are ``(..., 3)`` with a sequence ``seq`` of three letters
  from ``x, y, z`` (12 sequences); ``angles[..., i]`` turns about ``seq[i]``.
  Intrinsic (moving axes) by default: intrinsic ``"xyz"`` is
  ``rot_x(a0) @ rot_y(a1) @ rot_z(a2)``; ``extrinsic=True`` turns about the
  fixed axes, so extrinsic ``"xyz"`` is ``rot_z(a2) @ rot_y(a1) @ rot_x(a0)``.
* **Swing-twist**: ``q = swing ⊗ twist``, the twist about the given axis.
* Every function broadcasts over leading dimensions, and bad input (wrong
  shape, NaN/inf, zero quaternion, non-rotation matrix, unknown sequence)
  raises ``ValueError``.

Errata to the slides
--------------------
* "Quaternion Inverse": :math:`q^{-1} = q^* / |q|^2`, not :math:`q^*/|q|`.
* "Matrix Form": the slide's matrix is for row vectors (``v' = v M``); for
  column vectors the rotation matrix is its transpose (:func:`quat_to_matrix`).
* "Quaternion Rotation": ``w(wp - pv)`` should read ``w(wp - p × v)``; the
  result is :math:`p' = (w^2 - v\\cdot v)\\,p + 2(v\\cdot p)\\,v + 2w\\,(v \\times p)`.
* The sphere of unit quaternions, :math:`S^3`, does not have "the same topology
  as rotation space": rotation space is :math:`\\mathbb{RP}^3` (:math:`q` and
  :math:`-q` glued together), and :math:`S^3` is its double cover.

Examples
--------
>>> import numpy as np
>>> import artanim_ref as ref
>>> q = ref.axis_angle_to_quat([0, 0, 1], np.pi / 2)     # 90° about z
>>> np.round(ref.quat_rotate(q, [1, 0, 0]), 12)           # x turns into y
array([0., 1., 0.])
>>> np.allclose(ref.quat_to_matrix(q), ref.rot_z(np.pi / 2))
True
>>> p = ref.axis_angle_to_quat([1, 0, 0], np.pi / 2)
>>> np.allclose(ref.quat_to_matrix(ref.quat_mul(p, q)),   # q first, then p
...             ref.rot_x(np.pi / 2) @ ref.rot_z(np.pi / 2))
True
"""

from artanim_ref import inverse_kinematics as _ik
from artanim_ref import joint_limits as _jl
from artanim_ref import keyframes as _kf
from artanim_ref import procedural as _proc
from artanim_ref.euler import (
    EULER_SEQUENCES,
    PROPER_EULER_SEQUENCES,
    TAIT_BRYAN_SEQUENCES,
    euler_to_matrix,
    euler_to_quat,
    matrix_to_euler,
    quat_to_euler,
)
from artanim_ref.euler_rates import (
    distance_to_gimbal_lock,
    euler_rate_jacobian,
    gimbal_lock_angles,
    is_gimbal_locked,
    unreachable_axis,
)
from artanim_ref.interpolation import euler_lerp, nlerp, slerp
from artanim_ref.inverse_kinematics import *  # noqa: F403  (names in inverse_kinematics.__all__)
from artanim_ref.joint_limits import *  # noqa: F403  (names in joint_limits.__all__)
from artanim_ref.keyframes import *  # noqa: F403  (names in keyframes.__all__)
from artanim_ref.procedural import *  # noqa: F403  (names in procedural.__all__)
from artanim_ref.quaternion import (
    IDENTITY,
    axis_angle_to_quat,
    matrix_to_quat,
    quat_angle,
    quat_canonical,
    quat_conj,
    quat_exp,
    quat_inv,
    quat_log,
    quat_mul,
    quat_norm,
    quat_normalize,
    quat_rotate,
    quat_to_axis_angle,
    quat_to_matrix,
)
from artanim_ref.rotations import rot_axis, rot_x, rot_y, rot_z
from artanim_ref.skeleton import (
    MatrixStack,
    Skeleton,
    bone_length_violation,
    count_dofs,
    forward_kinematics,
    joint_positions,
    joint_rotation,
    local_transforms,
    reroot,
    sensor_position,
    world_transforms,
)
from artanim_ref.skeletons import leg_sensor_position, planar_fk
from artanim_ref.swing_twist import swing_twist
from artanim_ref.transforms import (
    as_transform,
    make_transform,
    transform_compose,
    transform_inv,
    transform_points,
    translation,
)

__all__ = [
    "EULER_SEQUENCES",
    "IDENTITY",
    "PROPER_EULER_SEQUENCES",
    "TAIT_BRYAN_SEQUENCES",
    "as_transform",
    "axis_angle_to_quat",
    "bone_length_violation",
    "count_dofs",
    "distance_to_gimbal_lock",
    "euler_lerp",
    "euler_rate_jacobian",
    "euler_to_matrix",
    "euler_to_quat",
    "forward_kinematics",
    "gimbal_lock_angles",
    "is_gimbal_locked",
    "joint_positions",
    "joint_rotation",
    "leg_sensor_position",
    "local_transforms",
    "make_transform",
    "matrix_to_euler",
    "matrix_to_quat",
    "MatrixStack",
    "nlerp",
    "planar_fk",
    "quat_angle",
    "quat_canonical",
    "quat_conj",
    "quat_exp",
    "quat_inv",
    "quat_log",
    "quat_mul",
    "quat_norm",
    "quat_normalize",
    "quat_rotate",
    "quat_to_axis_angle",
    "quat_to_euler",
    "quat_to_matrix",
    "reroot",
    "rot_axis",
    "rot_x",
    "rot_y",
    "rot_z",
    "sensor_position",
    "Skeleton",
    "slerp",
    "swing_twist",
    "transform_compose",
    "transform_inv",
    "transform_points",
    "translation",
    "unreachable_axis",
    "world_transforms",
]


# The topic modules of notebooks 04-07 list their public names in their own __all__.
__all__ += [*_kf.__all__, *_jl.__all__, *_proc.__all__, *_ik.__all__]

# Notebook 08: motion capture (BVH) and 3D inverse kinematics.
from artanim_ref import bvh as _bvh  # noqa: E402
from artanim_ref import ik3d as _ik3d  # noqa: E402
from artanim_ref.bvh import *  # noqa: E402,F403  (names in bvh.__all__)
from artanim_ref.ik3d import *  # noqa: E402,F403  (names in ik3d.__all__)

__all__ += [*_bvh.__all__, *_ik3d.__all__]
