"""Articulated skeletons as hierarchies, and their forward kinematics.

A skeleton is a tree of joints stored in topological order: ``parents[j] < j``
and the root has ``parents[0] == -1``. Joint ``j`` sits at the rest offset
``offsets[j]`` from its parent and turns about the axes ``dofs[j]`` (a string
of 0 to 3 letters from ``x``, ``y``, ``z``). Its local transform is

.. math::

    L_j = T(\\mathbf{o}_j)\\, R_j, \\qquad
    R_j = R_{a_1}(\\theta_1) R_{a_2}(\\theta_2) \\cdots

(for ``"xz"``: :math:`R_x(\\theta_1) R_z(\\theta_2)`; for three letters it is
the intrinsic Euler matrix of that sequence). The root is first translated by
the root translation :math:`\\mathbf{t}`, :math:`L_0 = T(\\mathbf{t})\\,T(\\mathbf{o}_0)\\,R_0`,
and world transforms compose from the root down,

.. math::

    W_0 = L_0, \\qquad W_j = W_{p(j)}\\, L_j .

``angles`` has shape ``(..., n_dofs)``: the joints' DOFs concatenated in joint
order, so there is exactly one angle per degree of freedom and no constraint
to enforce. Every function broadcasts over the leading dimensions ``...``
(frames, samples) and is vectorized level by level: the joints at one depth
are composed with one batched matrix product.
"""

from __future__ import annotations

from collections.abc import Sequence
from contextlib import contextmanager

import numpy as np

from artanim_ref._validate import as_float_array, as_vec3
from artanim_ref.quaternion import axis_angle_to_quat, quat_to_matrix
from artanim_ref.rotations import rot_axis
from artanim_ref.transforms import as_transform, make_transform, transform_points, translation

AXIS_LETTERS = "xyz"


def _check_dofs(dofs: str, where: str) -> str:
    if not isinstance(dofs, str):
        raise ValueError(f"{where} must be a string of axis letters such as 'xz', got {type(dofs).__name__}")
    if len(dofs) > 3:
        raise ValueError(f"{where} = {dofs!r} has more than 3 rotational DOFs")
    bad = [c for c in dofs if c not in AXIS_LETTERS]
    if bad:
        raise ValueError(f"{where} = {dofs!r} contains {bad[0]!r}; use only the letters 'x', 'y', 'z'")
    for a, b in zip(dofs, dofs[1:], strict=False):
        if a == b:
            raise ValueError(
                f"{where} = {dofs!r} turns twice in a row about {a!r}; "
                "two consecutive turns about one axis are one DOF"
            )
    return dofs


def _check_parents(parents, n: int | None = None) -> np.ndarray:
    try:
        arr = np.asarray(parents)
    except (TypeError, ValueError):
        raise ValueError("parents must be a list of integers") from None
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"parents must be a non-empty 1-D list of integers, got shape {arr.shape}")
    if not (np.issubdtype(arr.dtype, np.integer) or np.all(np.mod(arr, 1) == 0)):
        raise ValueError("parents must contain integers (joint indices)")
    arr = arr.astype(int)
    if n is not None and arr.size != n:
        raise ValueError(f"parents has {arr.size} entries but there are {n} joints")
    if arr[0] != -1:
        raise ValueError(f"the root (joint 0) must have parent -1, got {arr[0]}")
    for j in range(1, arr.size):
        if not 0 <= arr[j] < j:
            raise ValueError(
                f"parents[{j}] = {arr[j]}: every joint's parent must come before it "
                f"(0 <= parents[j] < j) and only joint 0 is a root"
            )
    return arr


def _levels(parents: np.ndarray) -> list[np.ndarray]:
    """Joint indices grouped by depth; level 0 is the root."""
    depth = np.zeros(parents.size, dtype=int)
    for j in range(1, parents.size):
        depth[j] = depth[parents[j]] + 1
    return [np.flatnonzero(depth == d) for d in range(depth.max() + 1)]


class Skeleton:
    """A tree of joints with rest offsets and rotational DOFs.

    Parameters
    ----------
    names : sequence of str, length J
        Unique joint names.
    parents : sequence of int, length J
        ``parents[0] == -1`` (the root), ``0 <= parents[j] < j`` otherwise.
    offsets : array_like, shape (J, 3)
        Rest translation of each joint from its parent, in the parent's frame
        (metres in the built-in skeletons). The root's offset is its rest
        position in the world.
    dofs : sequence of str, length J
        Rotation axes of each joint, applied left to right: ``""`` fixed,
        ``"x"`` a hinge (knee), ``"xz"`` two DOFs (wrist), ``"xyz"`` three
        (shoulder). No letter may repeat consecutively.

    Raises
    ------
    ValueError
        If the lengths disagree, a parent does not come before its child,
        an offset is not finite, or a DOF string is invalid.

    Examples
    --------
    >>> arm = Skeleton(["shoulder", "elbow", "hand"], [-1, 0, 1],
    ...                [[0, 0, 0], [0.3, 0, 0], [0.25, 0, 0]], ["xyz", "y", ""])
    >>> arm.n_joints, arm.n_dofs, arm.dof_slices[1]
    (3, 4, slice(3, 4, None))
    """

    def __init__(self, names: Sequence[str], parents: Sequence[int], offsets, dofs: Sequence[str]):
        if isinstance(names, str) or not all(isinstance(n, str) for n in names):
            raise ValueError("names must be a list of strings, one per joint")
        names = tuple(names)
        if len(set(names)) != len(names):
            dup = next(n for n in names if names.count(n) > 1)
            raise ValueError(f"joint names must be unique; {dup!r} appears more than once")
        J = len(names)
        if J == 0:
            raise ValueError("a skeleton needs at least one joint")
        self._parents = _check_parents(parents, J)
        offsets = as_float_array(offsets, "offsets", (3,))
        if offsets.shape != (J, 3):
            raise ValueError(f"offsets must have shape ({J}, 3), one row per joint; got {offsets.shape}")
        if isinstance(dofs, str) or len(dofs) != J:
            raise ValueError(f"dofs must be a list of {J} axis strings, one per joint")
        self._dofs = tuple(_check_dofs(d, f"dofs[{j}] ({names[j]})") for j, d in enumerate(dofs))
        self._names = names
        self._offsets = offsets.copy()
        self._offsets.setflags(write=False)
        self._parents.setflags(write=False)
        self._levels = _levels(self._parents)
        starts = np.cumsum([0] + [len(d) for d in self._dofs])
        self._slices = tuple(slice(int(a), int(b)) for a, b in zip(starts[:-1], starts[1:], strict=True))
        self._turns = _turn_groups(self)

    @property
    def names(self) -> tuple[str, ...]:
        """Joint names, in joint order."""
        return self._names

    @property
    def parents(self) -> np.ndarray:
        """Parent index of each joint, shape ``(J,)``; ``-1`` for the root."""
        return self._parents

    @property
    def offsets(self) -> np.ndarray:
        """Rest offsets from the parent, shape ``(J, 3)``."""
        return self._offsets

    @property
    def dofs(self) -> tuple[str, ...]:
        """Rotation axes of each joint."""
        return self._dofs

    @property
    def n_joints(self) -> int:
        """Number of joints ``J``."""
        return len(self._names)

    @property
    def n_dofs(self) -> int:
        """Number of rotational DOFs, the length of the last axis of ``angles``."""
        return self._slices[-1].stop

    @property
    def dof_slices(self) -> tuple[slice, ...]:
        """``angles[..., dof_slices[j]]`` are joint ``j``'s angles."""
        return self._slices

    @property
    def levels(self) -> list[np.ndarray]:
        """Joint indices grouped by depth in the tree (level 0 holds the root)."""
        return list(self._levels)

    def index(self, joint: int | str) -> int:
        """Index of a joint given by name or index."""
        if isinstance(joint, str):
            if joint not in self._names:
                raise ValueError(f"no joint named {joint!r}; the joints are {', '.join(self._names)}")
            return self._names.index(joint)
        if isinstance(joint, (int, np.integer)) and not isinstance(joint, bool):
            if not -self.n_joints <= joint < self.n_joints:
                raise ValueError(f"joint index {joint} is out of range for {self.n_joints} joints")
            return int(joint) % self.n_joints
        raise ValueError(f"a joint is given by its name or index, got {type(joint).__name__}")

    def children(self, joint: int | str) -> list[int]:
        """Indices of the joints whose parent is ``joint``."""
        j = self.index(joint)
        return [int(c) for c in np.flatnonzero(self._parents == j)]

    def angles_of(self, angles, joint: int | str) -> np.ndarray:
        """Joint ``joint``'s angles, ``angles[..., dof_slices[j]]``."""
        return np.asarray(angles)[..., self._slices[self.index(joint)]]

    def zero_pose(self) -> np.ndarray:
        """All angles zero, shape ``(n_dofs,)``: the rest pose."""
        return np.zeros(self.n_dofs)

    def to_dict(self) -> dict:
        """Plain lists and strings (JSON-ready); :meth:`from_dict` inverts it."""
        return {
            "names": list(self._names),
            "parents": [int(p) for p in self._parents],
            "offsets": [[float(v) for v in row] for row in self._offsets],
            "dofs": list(self._dofs),
        }

    @classmethod
    def from_dict(cls, d: dict) -> Skeleton:
        """Skeleton from :meth:`to_dict`'s output."""
        if not isinstance(d, dict):
            raise ValueError("from_dict needs a dict with keys names, parents, offsets, dofs")
        missing = {"names", "parents", "offsets", "dofs"} - set(d)
        if missing:
            raise ValueError(f"skeleton dict is missing {', '.join(sorted(missing))}")
        return cls(list(d["names"]), list(d["parents"]), d["offsets"], list(d["dofs"]))

    def __eq__(self, other) -> bool:
        if not isinstance(other, Skeleton):
            return NotImplemented
        return (self._names == other._names and self._dofs == other._dofs
                and np.array_equal(self._parents, other._parents)
                and np.array_equal(self._offsets, other._offsets))

    __hash__ = None

    def __repr__(self) -> str:
        return f"Skeleton({self.n_joints} joints, {self.n_dofs} DOFs, root {self._names[0]!r})"


def _check_angles(skeleton: Skeleton, angles) -> np.ndarray:
    if not isinstance(skeleton, Skeleton):
        raise ValueError(f"skeleton must be an artanim_ref.Skeleton, got {type(skeleton).__name__}")
    return as_float_array(angles, "angles", (skeleton.n_dofs,))


def joint_rotation(dofs: str, angles) -> np.ndarray:
    """Rotation of one joint: the product of its elemental rotations.

    .. math:: R = R_{a_1}(\\theta_1)\\, R_{a_2}(\\theta_2)\\, R_{a_3}(\\theta_3)

    for ``dofs = a_1 a_2 a_3`` (fewer factors for fewer DOFs; the identity for ``""``).

    Parameters
    ----------
    dofs : str
        0 to 3 axis letters, e.g. ``"x"`` (knee), ``"xz"`` (wrist), ``"xyz"`` (shoulder).
    angles : array_like, shape (..., len(dofs))
        Radians; ``angles[..., i]`` turns about ``dofs[i]``.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np
    >>> R = joint_rotation("xz", [np.pi / 2, np.pi / 2])   # Rx(90°) @ Rz(90°)
    >>> np.round(R @ [1.0, 0.0, 0.0], 12)                   # z first: x -> y, then x: y -> z
    array([0., 0., 1.])
    """
    dofs = _check_dofs(dofs, "dofs")
    angles = as_float_array(angles, "angles", (len(dofs),))
    R = np.broadcast_to(np.eye(3), angles.shape[:-1] + (3, 3)).copy()
    for i, axis in enumerate(dofs):
        R = R @ rot_axis(axis, angles[..., i])
    return R


def _turn_groups(skeleton: Skeleton) -> list[tuple[int, np.ndarray, np.ndarray]]:
    """The elemental turns of every joint, grouped for :func:`_world_components`.

    One entry ``(axis, joints, columns)`` per DOF position (first, second,
    third letter) and axis: the joints whose DOF at that position turns about
    ``axis`` (0, 1, 2 for x, y, z) and the column of ``angles`` for each.
    """
    turns = []
    for position in range(3):
        for axis in range(3):
            joints = [j for j, d in enumerate(skeleton.dofs) if len(d) > position and "xyz".index(d[position]) == axis]
            if joints:
                columns = [skeleton.dof_slices[j].start + position for j in joints]
                turns.append((axis, np.array(joints, dtype=int), np.array(columns, dtype=int)))
    return turns


def _local_rotation_components(skeleton: Skeleton, angles: np.ndarray) -> np.ndarray:
    """Every joint's rotation :math:`R_j`, component first: shape ``(3, 3, J, N)``.

    A turn about axis ``i`` by ``a`` multiplies from the right by
    :math:`R_i(a)`, which only mixes columns ``j = i+1`` and ``k = i+2``:
    :math:`c_j' = \\cos a\\, c_j + \\sin a\\, c_k`,
    :math:`c_k' = -\\sin a\\, c_j + \\cos a\\, c_k`.
    """
    aT = angles.T
    R = np.zeros((3, 3, skeleton.n_joints, angles.shape[0]))
    for i in range(3):
        R[i, i] = 1.0
    for axis, joints, columns in skeleton._turns:
        j, k = (axis + 1) % 3, (axis + 2) % 3
        c, s = np.cos(aT[columns]), np.sin(aT[columns])
        cj, ck = R[:, j, joints], R[:, k, joints]
        R[:, j, joints] = c * cj + s * ck
        R[:, k, joints] = c * ck - s * cj
    return R


def _transform_buffer(J: int, N: int) -> np.ndarray:
    """Transforms component first, ``(4, 4, J, N)``, with the last row set to (0, 0, 0, 1)."""
    out = np.empty((4, 4, J, N))
    out[3, :3] = 0.0
    out[3, 3] = 1.0
    return out


def _frames_first(components: np.ndarray, lead: tuple) -> np.ndarray:
    """``(r, c, J, N)`` -> ``(*lead, J, r, c)``, a view where the shapes allow."""
    X = components.transpose(3, 2, 0, 1)
    return X.reshape(lead + X.shape[1:])


def _world_components(skeleton: Skeleton, angles: np.ndarray, root_translation) -> np.ndarray:
    """World transforms component first, shape ``(4, 4, J, N)``, for angles ``(N, n_dofs)``.

    Each matrix entry is a ``(J, N)`` slab, so every step is an element-wise
    operation on long arrays instead of many tiny 4x4 products. One tree
    level at a time, :math:`R^w_j = R^w_{p(j)} R_j` and
    :math:`\\mathbf{t}^w_j = R^w_{p(j)} \\mathbf{o}_j + \\mathbf{t}^w_{p(j)}`.
    """
    R = _local_rotation_components(skeleton, angles)
    out = _transform_buffer(skeleton.n_joints, angles.shape[0])
    W, t = out[:3, :3], out[:3, 3]
    offsets = skeleton.offsets.T  # (3, J)
    root = skeleton._levels[0]
    W[:, :, root] = R[:, :, root]
    t[:, root] = offsets[:, root, None]
    if root_translation is not None:
        t[:, root] += root_translation.T[:, None, :]
    parents = skeleton.parents
    for joints in skeleton._levels[1:]:
        Wp = W[:, :, parents[joints]]
        W[:, :, joints] = np.einsum("ilmn,lkmn->ikmn", Wp, R[:, :, joints])
        t[:, joints] = np.einsum("ilmn,lm->imn", Wp, offsets[:, joints]) + t[:, parents[joints]]
    return out


def _flatten_pose(skeleton: Skeleton, angles, root_translation):
    """``angles`` as ``(N, n_dofs)``, the root translation as ``(N, 3)`` or None, and the leading shape."""
    angles = _check_angles(skeleton, angles)
    lead = angles.shape[:-1]
    if root_translation is not None:
        rt = as_vec3(root_translation, "root_translation")
        lead = np.broadcast_shapes(lead, rt.shape[:-1])
        root_translation = np.broadcast_to(rt, lead + (3,)).reshape(-1, 3)
    angles = np.broadcast_to(angles, lead + (skeleton.n_dofs,)).reshape(-1, skeleton.n_dofs)
    return angles, root_translation, lead


def _to_frames_first(X: np.ndarray, lead: tuple) -> np.ndarray:
    """``(J, N, 4, 4)`` -> ``(*lead, J, 4, 4)`` (a view)."""
    return np.moveaxis(X, 0, 1).reshape(lead + X.shape[:1] + X.shape[2:])


def local_rotations(skeleton: Skeleton, angles) -> np.ndarray:
    """Every joint's rotation :math:`R_j`, shape ``(..., J, 3, 3)``."""
    a, _, lead = _flatten_pose(skeleton, angles, None)
    return _frames_first(_local_rotation_components(skeleton, a), lead)


def local_transforms(skeleton: Skeleton, angles, root_translation=None) -> np.ndarray:
    """Every joint's local transform :math:`L_j = T(\\mathbf{o}_j) R_j`.

    Parameters
    ----------
    skeleton : Skeleton
    angles : array_like, shape (..., n_dofs)
        Radians, the joints' DOFs concatenated in joint order.
    root_translation : array_like, shape (..., 3), optional
        Added to the root's offset: :math:`L_0 = T(\\mathbf{t}) T(\\mathbf{o}_0) R_0`.

    Returns
    -------
    ndarray, shape (..., J, 4, 4)
        Leading dimensions are those of ``angles`` and ``root_translation`` broadcast.

    Examples
    --------
    >>> import numpy as np
    >>> arm = Skeleton(["base", "elbow", "tip"], [-1, 0, 1],
    ...                [[0, 0, 0], [1, 0, 0], [1, 0, 0]], ["z", "z", ""])
    >>> L = local_transforms(arm, [0.0, np.pi / 2])
    >>> L.shape, L[1, :3, 3]                            # T(offset) R: the offset is not rotated
    ((3, 4, 4), array([1., 0., 0.]))
    >>> np.allclose(L[0] @ L[1] @ L[2], forward_kinematics(arm, [0.0, np.pi / 2])[2])
    True
    """
    a, rt, lead = _flatten_pose(skeleton, angles, root_translation)
    out = _transform_buffer(skeleton.n_joints, a.shape[0])
    out[:3, :3] = _local_rotation_components(skeleton, a)
    out[:3, 3] = skeleton.offsets.T[:, :, None]
    if rt is not None:
        out[:3, 3, skeleton._levels[0]] += rt.T[:, None, :]
    return _frames_first(out, lead)


def _compose(parents: np.ndarray, levels: list[np.ndarray], local: np.ndarray, overwrite: bool = False) -> np.ndarray:
    """World transforms from joint-major local transforms ``(J, N, 4, 4)``; one product per level.

    With ``overwrite`` the result is written into ``local`` itself (each
    level only reads the finished level above it).
    """
    world = local.copy() if not overwrite else local
    for joints in levels[1:]:
        world[joints] = world[parents[joints]] @ world[joints]
    return world


def world_transforms(parents, local) -> np.ndarray:
    """Compose local transforms down a tree: :math:`W_0 = L_0`, :math:`W_j = W_{p(j)} L_j`.

    Parameters
    ----------
    parents : sequence of int, length J
        ``parents[0] == -1``, ``0 <= parents[j] < j``.
    local : array_like, shape (..., J, 4, 4)
        Rigid transforms of each joint relative to its parent.

    Returns
    -------
    ndarray, shape (..., J, 4, 4)
        World transforms. One batched matrix product per depth of the tree.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref.transforms import translation
    >>> W = world_transforms([-1, 0, 1], translation([[1, 0, 0], [0, 1, 0], [0, 0, 1]]))
    >>> W[2, :3, 3]
    array([1., 1., 1.])
    """
    parents = _check_parents(parents)
    local = as_transform(local, "local")
    if local.ndim < 3 or local.shape[-3] != parents.size:
        raise ValueError(f"local must have shape (..., {parents.size}, 4, 4), one transform per joint; "
                         f"got {local.shape}")
    lead = local.shape[:-3]
    jm = np.moveaxis(local.reshape((-1,) + local.shape[-3:]), 1, 0)
    return _to_frames_first(_compose(parents, _levels(parents), jm), lead)


def forward_kinematics(skeleton: Skeleton, angles, root_translation=None) -> np.ndarray:
    """World transforms of every joint for the given joint angles.

    .. math:: W_j = W_{p(j)}\\, T(\\mathbf{o}_j)\\, R_j(\\boldsymbol{\\theta}_j), \\qquad
              W_0 = T(\\mathbf{t})\\, T(\\mathbf{o}_0)\\, R_0(\\boldsymbol{\\theta}_0)

    Parameters
    ----------
    skeleton : Skeleton
    angles : array_like, shape (..., n_dofs)
        Radians, joint DOFs concatenated in joint order.
    root_translation : array_like, shape (..., 3), optional
        Translation of the root, applied before its offset and rotation.

    Returns
    -------
    ndarray, shape (..., J, 4, 4)
        ``W[..., j, :3, 3]`` is joint ``j``'s world position, ``W[..., j, :3, :3]``
        its orientation.

    Examples
    --------
    >>> import numpy as np
    >>> arm = Skeleton(["base", "elbow", "tip"], [-1, 0, 1],
    ...                [[0, 0, 0], [1, 0, 0], [1, 0, 0]], ["z", "z", ""])
    >>> W = forward_kinematics(arm, [np.pi / 2, -np.pi / 2])
    >>> np.round(W[:, :3, 3], 12)
    array([[0., 0., 0.],
           [0., 1., 0.],
           [1., 1., 0.]])
    """
    a, rt, lead = _flatten_pose(skeleton, angles, root_translation)
    return _frames_first(_world_components(skeleton, a, rt), lead)


def joint_positions(skeleton: Skeleton, angles, root_translation=None) -> np.ndarray:
    """World positions of every joint, shape ``(..., J, 3)``.

    Examples
    --------
    >>> import numpy as np
    >>> arm = Skeleton(["base", "elbow", "tip"], [-1, 0, 1],
    ...                [[0, 0, 0], [1, 0, 0], [1, 0, 0]], ["z", "z", ""])
    >>> np.round(joint_positions(arm, [np.pi / 2, 0.0], root_translation=[0.0, 0.0, 2.0]), 12) + 0.0
    array([[0., 0., 2.],
           [0., 1., 2.],
           [0., 2., 2.]])
    """
    return forward_kinematics(skeleton, angles, root_translation)[..., :3, 3]


def sensor_position(skeleton: Skeleton, angles, joint: int | str, point, root_translation=None) -> np.ndarray:
    """World position of a point fixed in a joint's frame (a sensor or effector).

    .. math:: \\mathbf{v}_w = W_j \\mathbf{v}_s
              = T(\\mathbf{t})\\, L_0 \\cdots L_{p(j)} L_j \\, \\mathbf{v}_s

    the composition of every joint transform between the root and the sensor.

    Parameters
    ----------
    skeleton : Skeleton
    angles : array_like, shape (..., n_dofs)
    joint : int or str
        The joint whose frame ``point`` is given in.
    point : array_like, shape (..., 3)
        The sensor's position in that frame.
    root_translation : array_like, shape (..., 3), optional

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import numpy as np
    >>> arm = Skeleton(["base", "elbow", "tip"], [-1, 0, 1],
    ...                [[0, 0, 0], [1, 0, 0], [1, 0, 0]], ["z", "z", ""])
    >>> np.round(sensor_position(arm, [0.0, np.pi / 2], "elbow", [0.5, 0.0, 0.0]), 12) + 0.0
    array([1. , 0.5, 0. ])
    """
    j = skeleton.index(joint) if isinstance(skeleton, Skeleton) else joint
    W = forward_kinematics(skeleton, angles, root_translation)
    return transform_points(W[..., j, :, :], point)


def count_dofs(dofs: Sequence[str], root_translation: bool = True) -> tuple[int, int, int]:
    """DOFs of a skeleton stored as a hierarchy and as separate bones.

    *Hierarchy*: one angle per rotational DOF, plus 3 for the root translation.
    *Explicit* ("model and connect each bone"): every bone is a free rigid body
    with 6 numbers (position and orientation); the joints then need
    constraints: each non-root joint pins its position to its parent (3) and
    forbids the rotations it lacks (``3 - len(dofs[j])``); the root forbids
    the rotations it lacks, and its translation when ``root_translation`` is False.

    .. math:: n_\\text{hier} = 3\\,[\\text{root translation}] + \\sum_j |d_j|
              = n_\\text{explicit} - n_\\text{constraints}, \\qquad n_\\text{explicit} = 6J

    Parameters
    ----------
    dofs : sequence of str, length J
        Each joint's axis string.
    root_translation : bool
        Whether the root can translate.

    Returns
    -------
    (hierarchy, explicit, constraints) : tuple of int

    Examples
    --------
    >>> count_dofs(["xyz", "x", ""])   # 3 + 3 + 1 angles; 18 - 14 constraints
    (7, 18, 11)
    """
    if isinstance(dofs, str):
        raise ValueError("dofs must be a list of axis strings, one per joint, e.g. ['xyz', 'x', '']")
    dofs = [_check_dofs(d, f"dofs[{j}]") for j, d in enumerate(dofs)]
    if not dofs:
        raise ValueError("dofs must have at least one joint")
    J = len(dofs)
    rotational = sum(len(d) for d in dofs)
    hierarchy = rotational + (3 if root_translation else 0)
    explicit = 6 * J
    constraints = 3 * (J - 1) + sum(3 - len(d) for d in dofs) + (0 if root_translation else 3)
    return hierarchy, explicit, constraints


def bone_length_violation(positions, parents, offsets) -> np.ndarray:
    """How much each bone is stretched in an explicit (per-bone) pose.

    .. math:: e_j = \\lVert \\mathbf{p}_j - \\mathbf{p}_{p(j)} \\rVert - \\lVert \\mathbf{o}_j \\rVert

    zero for the root. A hierarchy has :math:`e = 0` by construction; joint
    positions stored independently (mocap markers, interpolated positions)
    generally do not.

    Parameters
    ----------
    positions : array_like, shape (..., J, 3)
        Joint positions in the world.
    parents : sequence of int, length J
    offsets : array_like, shape (J, 3)
        Rest offsets; their lengths are the bone lengths.

    Returns
    -------
    ndarray, shape (..., J)
        Signed: positive where a bone is longer than at rest.

    Examples
    --------
    >>> import numpy as np
    >>> offsets = [[0, 0, 0], [1, 0, 0], [1, 0, 0]]
    >>> positions = np.array([[0, 0, 0], [0, 1, 0], [0, 1, 1.5]])   # second bone stretched to 1.5
    >>> bone_length_violation(positions, [-1, 0, 1], offsets)
    array([0. , 0. , 0.5])
    """
    parents = _check_parents(parents)
    J = parents.size
    positions = as_float_array(positions, "positions", (3,))
    if positions.ndim < 2 or positions.shape[-2] != J:
        raise ValueError(f"positions must have shape (..., {J}, 3), one row per joint; got {positions.shape}")
    offsets = as_float_array(offsets, "offsets", (3,))
    if offsets.shape != (J, 3):
        raise ValueError(f"offsets must have shape ({J}, 3); got {offsets.shape}")
    out = np.zeros(positions.shape[:-1])
    if J > 1:
        bones = positions[..., 1:, :] - positions[..., parents[1:], :]
        out[..., 1:] = np.linalg.norm(bones, axis=-1) - np.linalg.norm(offsets[1:], axis=-1)
    return out


def signed_bend(skeleton: Skeleton, angles, joints, axis=(1.0, 0.0, 0.0)) -> np.ndarray:
    """Signed angle from bone ``a -> b`` to bone ``b -> c`` about a world axis.

    For ``joints = (a, b, c)`` with positions :math:`\\mathbf{p}_a, \\mathbf{p}_b, \\mathbf{p}_c`,
    :math:`\\mathbf{u} = \\mathbf{p}_b - \\mathbf{p}_a`, :math:`\\mathbf{v} = \\mathbf{p}_c - \\mathbf{p}_b`:

    .. math::

        \\beta = \\operatorname{atan2}(\\mathbf{n}\\cdot(\\mathbf{u}\\times\\mathbf{v}),\\;
                                    \\mathbf{u}\\cdot\\mathbf{v})

    with :math:`\\mathbf{n}` the unit ``axis``. The joints are named along the
    body, not along the tree, so the angle means the same after :func:`reroot`
    (e.g. ``("thigh", "calf", "foot")`` is the knee's bend whichever end is the root).

    Parameters
    ----------
    skeleton : Skeleton
    angles : array_like, shape (..., n_dofs)
        Radians.
    joints : sequence of 3 int or str
        Three joints along a path of the body.
    axis : array_like, shape (3,)
        World axis the sign is measured about (need not be unit length).

    Returns
    -------
    ndarray, shape (...)
        Radians in ``(-π, π]``; 0 when the bones are in line.

    Examples
    --------
    >>> from artanim_ref.skeletons import planar_arm
    >>> arm = planar_arm([1.0, 1.0, 1.0])
    >>> round(float(np.degrees(signed_bend(arm, np.radians([10.0, 30.0, 0.0]), (0, 1, 2), axis=(0, 0, 1)))), 9)
    30.0
    """
    if len(joints) != 3:
        raise ValueError(f"joints must name 3 joints along the body, got {len(joints)}")
    n = as_vec3(axis, "axis")
    norm = np.linalg.norm(n)
    if norm == 0:
        raise ValueError("axis must be a non-zero vector")
    a, b, c = (skeleton.index(j) for j in joints)
    P = joint_positions(skeleton, angles)
    u, v = P[..., b, :] - P[..., a, :], P[..., c, :] - P[..., b, :]
    return np.arctan2(np.cross(u, v) @ (n / norm), np.sum(u * v, axis=-1))


def reroot(skeleton: Skeleton, new_root: int | str) -> Skeleton:
    """The same bones hung from another joint: a new root for a new set of control knobs.

    The path from ``new_root`` to the old root is reversed: a bone that went
    from parent ``p`` to child ``c`` with offset :math:`\\mathbf{o}_c` now goes
    from ``c`` to ``p`` with offset :math:`-\\mathbf{o}_c`, and the new root's
    offset is its rest world position. Every joint keeps its DOF axes, which
    now turn the part of the body on the *old* root's side. At rest (all
    angles zero) every joint is where it was; in other poses the same angles
    mean different things (a planted foot stays put while the hip moves).

    Parameters
    ----------
    skeleton : Skeleton
    new_root : int or str

    Returns
    -------
    Skeleton
        Joints renumbered in topological order from the new root; names,
        DOF strings and bone lengths are unchanged.

    Examples
    --------
    >>> import numpy as np
    >>> leg = Skeleton(["hip", "knee", "foot"], [-1, 0, 1],
    ...                [[0, 1, 0], [0, -0.5, 0], [0, -0.5, 0]], ["x", "x", ""])
    >>> planted = reroot(leg, "foot")
    >>> planted.names, planted.parents.tolist()
    (('foot', 'knee', 'hip'), [-1, 0, 1])
    >>> np.allclose(joint_positions(planted, np.zeros(planted.n_dofs))[::-1],   # at rest nothing moves
    ...             joint_positions(leg, np.zeros(leg.n_dofs)))
    True
    """
    r = skeleton.index(new_root)
    J = skeleton.n_joints
    rest = joint_positions(skeleton, skeleton.zero_pose())
    neighbours: list[list[int]] = [[] for _ in range(J)]
    for j in range(1, J):
        p = int(skeleton.parents[j])
        neighbours[p].append(j)
        neighbours[j].append(p)
    order, new_parent = [r], {r: -1}
    for j in order:  # breadth-first; order grows while we walk it
        for k in sorted(neighbours[j]):
            if k not in new_parent:
                new_parent[k] = j
                order.append(k)
    position = {old: i for i, old in enumerate(order)}
    names = [skeleton.names[j] for j in order]
    parents = [-1] + [position[new_parent[j]] for j in order[1:]]
    offsets = [rest[r]] + [rest[j] - rest[new_parent[j]] for j in order[1:]]
    dofs = [skeleton.dofs[j] for j in order]
    return Skeleton(names, parents, offsets, dofs)


class MatrixStack:
    """The matrix stack of immediate-mode graphics (``glPushMatrix`` / ``glPopMatrix``).

    The top of the stack is the current transform; ``translate`` and
    ``rotate`` multiply it on the right (:math:`M \\leftarrow M\\,T`), so the
    most recent call acts first on the points drawn, exactly as in the
    slides' ``draw_bug``. ``push`` saves a copy of the top, ``pop`` restores it.

    Examples
    --------
    >>> import numpy as np
    >>> s = MatrixStack()
    >>> s.translate([1, 0, 0]); s.rotate("z", np.pi / 2)
    >>> s.push(); s.translate([1, 0, 0])
    >>> np.round(s.point([0, 0, 0]), 12).tolist()
    [1.0, 1.0, 0.0]
    >>> _ = s.pop()
    >>> np.round(s.point([0, 0, 0]), 12).tolist()
    [1.0, 0.0, 0.0]
    """

    def __init__(self, initial=None):
        self._stack = [np.eye(4) if initial is None else as_transform(initial, "initial").copy()]

    @property
    def top(self) -> np.ndarray:
        """The current transform (a copy), shape ``(4, 4)``."""
        return self._stack[-1].copy()

    def __len__(self) -> int:
        return len(self._stack)

    def push(self) -> None:
        """Save the current transform (``pushmatrix``)."""
        self._stack.append(self._stack[-1].copy())

    def pop(self) -> np.ndarray:
        """Restore the transform saved by the matching :meth:`push` (``popmatrix``); returns the discarded one."""
        if len(self._stack) == 1:
            raise ValueError("pop without a matching push: the stack holds only its base matrix")
        return self._stack.pop()

    @contextmanager
    def pushed(self):
        """``with stack.pushed(): ...`` pushes on entry and pops on exit."""
        self.push()
        try:
            yield self
        finally:
            self.pop()

    def multiply(self, T) -> None:
        """``M <- M @ T`` for a rigid transform ``T`` (4, 4)."""
        T = as_transform(T)
        if T.shape != (4, 4):
            raise ValueError(f"multiply takes one (4, 4) transform, got shape {T.shape}")
        self._stack[-1] = self._stack[-1] @ T

    def translate(self, t) -> None:
        """``M <- M @ T(t)``."""
        self.multiply(translation(t))

    def rotate(self, axis, angle: float) -> None:
        """``M <- M @ R``: ``angle`` radians about ``axis`` (``"x"``, ``"y"``, ``"z"`` or a 3-vector)."""
        if isinstance(axis, str):
            R = rot_axis(axis, angle)
        else:
            R = quat_to_matrix(axis_angle_to_quat(axis, angle))
        self.multiply(make_transform(R))

    def point(self, p) -> np.ndarray:
        """A point given in the current frame, in world coordinates."""
        return transform_points(self._stack[-1], p)
