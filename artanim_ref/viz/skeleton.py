"""Drawing skeletons in 2D and 3D, with joint frames, sensors and traces.

Each view creates its artists once and then only moves them
(``set_data`` / ``set_data_3d``), so a slider can redraw a pose quickly.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from artanim_ref.skeleton import Skeleton, forward_kinematics, joint_positions
from artanim_ref.transforms import make_transform
from artanim_ref.viz.axes3d import FrameArtist, draw_frame, make_axes3d, set_equal_aspect

BONE_COLOR = "0.25"
JOINT_COLOR = "tab:blue"
ROOT_COLOR = "tab:orange"
SENSOR_COLOR = "tab:red"


def bone_polyline(skeleton: Skeleton, positions) -> np.ndarray:
    """All bones as one polyline broken by NaN rows, shape ``(3 (J - 1), 3)``.

    One line artist with NaN breaks draws every bone at once.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref import Skeleton, joint_positions
    >>> arm = Skeleton(["base", "elbow", "tip"], [-1, 0, 1], [[0, 0, 0], [1, 0, 0], [1, 0, 0]], ["z", "z", ""])
    >>> bone_polyline(arm, joint_positions(arm, [0.0, 0.0]))   # parent, child, break, per bone
    array([[ 0.,  0.,  0.],
           [ 1.,  0.,  0.],
           [nan, nan, nan],
           [ 1.,  0.,  0.],
           [ 2.,  0.,  0.],
           [nan, nan, nan]])
    """
    P = np.asarray(positions, dtype=float)
    J = skeleton.n_joints
    out = np.full((3 * max(J - 1, 0), 3), np.nan)
    if J > 1:
        out[0::3] = P[skeleton.parents[1:]]
        out[1::3] = P[1:]
    return out


def _as_world(skeleton, pose):
    pose = np.asarray(pose, dtype=float)
    if pose.shape == (skeleton.n_joints, 4, 4):
        return pose
    return forward_kinematics(skeleton, pose)


class SkeletonView3D:
    """A skeleton in a 3D axes: bones, joints, optional joint frames and a sensor.

    Parameters
    ----------
    ax : Axes3D
    skeleton : Skeleton
    world : array_like, shape (J, 4, 4), optional
        World transforms to draw first (e.g. from ``forward_kinematics``);
        the rest pose when omitted.
    frames : bool
        Draw every joint's frame.
    frame_length : float
    sensor : (joint, point), optional
        A point fixed in a joint's frame, drawn as a red star.
    trace : bool
        Keep a line through the sensor's past positions.
    color, alpha : bone colour and opacity.
    """

    def __init__(self, ax, skeleton: Skeleton, world=None, frames: bool = False, frame_length: float = 0.08,
                 sensor=None, trace: bool = False, color: str = BONE_COLOR, alpha: float = 1.0,
                 joint_size: float = 4.0, label: str | None = None):
        self.ax, self.skeleton = ax, skeleton
        self.bones = ax.plot([], [], [], color=color, lw=2.5, alpha=alpha, solid_capstyle="round", label=label)[0]
        self.joints = ax.plot([], [], [], "o", color=JOINT_COLOR, ms=joint_size, alpha=alpha)[0]
        self.root = ax.plot([], [], [], "s", color=ROOT_COLOR, ms=joint_size + 2, alpha=alpha)[0]
        self.frames = [FrameArtist(ax, length=frame_length, linewidth=1.5) for _ in range(skeleton.n_joints)] \
            if frames else []
        self.sensor = None
        if sensor is not None:
            self.sensor = (skeleton.index(sensor[0]), np.asarray(sensor[1], dtype=float))
            self.sensor_link = ax.plot([], [], [], color=SENSOR_COLOR, lw=1.2, alpha=alpha)[0]
            self.sensor_dot = ax.plot([], [], [], "*", color=SENSOR_COLOR, ms=12, alpha=alpha)[0]
        self.trace_points: list[np.ndarray] | None = [] if trace else None
        self.trace = ax.plot([], [], [], color=SENSOR_COLOR, lw=1.0, alpha=0.6)[0] if trace else None
        self.update(skeleton.zero_pose() if world is None else world)
        self.clear_trace()

    def sensor_world(self, world) -> np.ndarray | None:
        """The sensor's world position for world transforms ``world`` (J, 4, 4)."""
        if self.sensor is None:
            return None
        j, p = self.sensor
        return world[j, :3, :3] @ p + world[j, :3, 3]

    def update(self, world) -> None:
        """Redraw for world transforms ``world`` (J, 4, 4), or angles ``(n_dofs,)``."""
        world = _as_world(self.skeleton, world)
        self.world = world
        P = world[:, :3, 3]
        self.bones.set_data_3d(*bone_polyline(self.skeleton, P).T)
        self.joints.set_data_3d(*P[1:].T)
        self.root.set_data_3d(*P[:1].T)
        for f, T in zip(self.frames, world, strict=False):
            f.update(T)
        if self.sensor is not None:
            s = self.sensor_world(world)
            o = P[self.sensor[0]]
            self.sensor_link.set_data_3d(*np.stack([o, s], axis=1))
            self.sensor_dot.set_data_3d([s[0]], [s[1]], [s[2]])
            if self.trace is not None:
                self.trace_points.append(s)
                self.trace.set_data_3d(*np.array(self.trace_points).T)

    def clear_trace(self) -> None:
        if self.trace is not None:
            self.trace_points.clear()
            self.trace.set_data_3d([], [], [])


class SkeletonView2D:
    """A skeleton projected on a plane of a 2D axes (``"xy"`` for the planar arm).

    Parameters are as for :class:`SkeletonView3D`, plus ``plane``, the two
    world axes shown (horizontal, vertical).
    """

    def __init__(self, ax, skeleton: Skeleton, world=None, plane: str = "xy", frames: bool = False,
                 frame_length: float = 0.08, sensor=None, trace: bool = False, color: str = BONE_COLOR,
                 alpha: float = 1.0, joint_size: float = 6.0, label: str | None = None):
        self.ax, self.skeleton, self.plane = ax, skeleton, plane
        self._ij = ("xyz".index(plane[0]), "xyz".index(plane[1]))
        self.bones = ax.plot([], [], color=color, lw=3, alpha=alpha, solid_capstyle="round", label=label)[0]
        self.joints = ax.plot([], [], "o", color=JOINT_COLOR, ms=joint_size, alpha=alpha)[0]
        self.root = ax.plot([], [], "s", color=ROOT_COLOR, ms=joint_size + 2, alpha=alpha)[0]
        self.frames = [FrameArtist(ax, length=frame_length, plane=plane, linewidth=1.5)
                       for _ in range(skeleton.n_joints)] if frames else []
        self.sensor = None
        if sensor is not None:
            self.sensor = (skeleton.index(sensor[0]), np.asarray(sensor[1], dtype=float))
            self.sensor_dot = ax.plot([], [], "*", color=SENSOR_COLOR, ms=12, alpha=alpha)[0]
        self.trace_points: list[np.ndarray] | None = [] if trace else None
        self.trace = ax.plot([], [], color=SENSOR_COLOR, lw=1.0, alpha=0.6)[0] if trace else None
        ax.set_aspect("equal")
        ax.set_xlabel(plane[0])
        ax.set_ylabel(plane[1])
        self.update(skeleton.zero_pose() if world is None else world)
        self.clear_trace()

    def sensor_world(self, world) -> np.ndarray | None:
        """The sensor's world position for world transforms ``world`` (J, 4, 4)."""
        if self.sensor is None:
            return None
        k, p = self.sensor
        return world[k, :3, :3] @ p + world[k, :3, 3]

    def clear_trace(self) -> None:
        if self.trace is not None:
            self.trace_points.clear()
            self.trace.set_data([], [])

    def update(self, world) -> None:
        """Redraw for world transforms ``(J, 4, 4)`` or angles ``(n_dofs,)``."""
        world = _as_world(self.skeleton, world)
        self.world = world
        i, j = self._ij
        P = world[:, :3, 3]
        B = bone_polyline(self.skeleton, P)
        self.bones.set_data(B[:, i], B[:, j])
        self.joints.set_data(P[1:, i], P[1:, j])
        self.root.set_data(P[:1, i], P[:1, j])
        for f, T in zip(self.frames, world, strict=False):
            f.update(T)
        if self.sensor is not None:
            s = self.sensor_world(world)
            self.sensor_dot.set_data([s[i]], [s[j]])
            if self.trace is not None:
                self.trace_points.append(s)
                T = np.array(self.trace_points)
                self.trace.set_data(T[:, i], T[:, j])


def skeleton_extent(skeleton: Skeleton, poses=None) -> np.ndarray:
    """Joint positions over some poses (angles ``(..., n_dofs)``), for choosing axis limits.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref import Skeleton
    >>> arm = Skeleton(["base", "elbow", "tip"], [-1, 0, 1], [[0, 0, 0], [1, 0, 0], [1, 0, 0]], ["z", "z", ""])
    >>> points = skeleton_extent(arm, [[0.0, 0.0], [np.pi / 2, 0.0]])
    >>> np.round(points.reshape(-1, 3).max(axis=0), 12)    # the arm reaches x = 2, then y = 2
    array([2., 2., 0.])
    """
    poses = skeleton.zero_pose() if poses is None else poses
    return forward_kinematics(skeleton, poses)[..., :3, 3].reshape(-1, 3)


def plot_skeleton_3d(skeleton: Skeleton, angles=None, root_translation=None, ax=None, frames: bool = False,
                     title: str | None = None, sensor=None, radius: float | None = None, **kwargs) -> SkeletonView3D:
    """Draw one pose of a skeleton in 3D (y up, equal aspect); returns the view.

    Parameters
    ----------
    skeleton : Skeleton
    angles : array_like, shape (n_dofs,), optional
        Radians; the rest pose when omitted.
    root_translation : array_like, shape (3,), optional
    ax : Axes3D, optional
        A new figure and axes when omitted.
    frames : bool
        Draw each joint's frame.
    title : str, optional
    sensor : (joint, point), optional
    radius : float, optional
        Half-width of the displayed cube; fitted to the pose when omitted.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import Skeleton
    >>> arm = Skeleton(["base", "elbow", "tip"], [-1, 0, 1], [[0, 0, 0], [1, 0, 0], [1, 0, 0]], ["z", "z", ""])
    >>> view = plot_skeleton_3d(arm, [np.pi / 2, 0.0])
    >>> np.round(view.world[-1, :3, 3], 12) + 0.0           # the tip, drawn where forward kinematics puts it
    array([0., 2., 0.])
    >>> plt.close(view.ax.figure)
    """
    if ax is None:
        ax = make_axes3d(plt.figure(figsize=(5, 5)))
    angles = skeleton.zero_pose() if angles is None else angles
    W = forward_kinematics(skeleton, angles, root_translation)
    view = SkeletonView3D(ax, skeleton, W, frames=frames, sensor=sensor, **kwargs)
    pts = W[:, :3, 3]
    if sensor is not None:
        pts = np.vstack([pts, view.sensor_world(W)])
    set_equal_aspect(ax, pts, radius=radius)
    if title:
        ax.set_title(title)
    return view


def plot_skeleton_2d(skeleton: Skeleton, angles=None, ax=None, plane: str = "xy", frames: bool = False,
                     title: str | None = None, **kwargs) -> SkeletonView2D:
    """Draw one pose of a skeleton projected on ``plane``; returns the view.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import Skeleton
    >>> arm = Skeleton(["base", "elbow", "tip"], [-1, 0, 1], [[0, 0, 0], [1, 0, 0], [1, 0, 0]], ["z", "z", ""])
    >>> view = plot_skeleton_2d(arm, [0.0, np.pi / 2], plane="xy")
    >>> np.round(view.bones.get_xydata()[-2], 12) + 0.0     # the tip at (1, 1)
    array([1., 1.])
    >>> plt.close(view.ax.figure)
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(5, 4))
    view = SkeletonView2D(ax, skeleton, skeleton.zero_pose() if angles is None else angles, plane=plane,
                          frames=frames, **kwargs)
    if title:
        ax.set_title(title)
    return view


def plot_sensor_sweep(skeleton: Skeleton, angles, dof: int, values, sensor, root_translation=None, ax=None,
                      n_ghosts: int = 5, title: str | None = None) -> SkeletonView3D:
    """Sweep one DOF and trace a sensor: faint ghosts of the skeleton and the sensor's path.

    Parameters
    ----------
    skeleton : Skeleton
    angles : array_like, shape (n_dofs,)
        The pose the sweep starts from (radians).
    dof : int
        Index into ``angles`` of the DOF that moves.
    values : array_like, shape (n,)
        The values it takes (radians).
    sensor : (joint, point)
    root_translation : array_like, shape (3,), optional
    ax : Axes3D, optional
    n_ghosts : int
        How many intermediate poses are drawn.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import Skeleton
    >>> arm = Skeleton(["base", "elbow", "tip"], [-1, 0, 1], [[0, 0, 0], [1, 0, 0], [1, 0, 0]], ["z", "z", ""])
    >>> view = plot_sensor_sweep(arm, [0.0, 0.0], 0, np.linspace(0, np.pi / 2, 19), ("tip", [0, 0, 0]))
    >>> path = np.array(view.ax.lines[-1].get_data_3d()).T   # the sensor's path
    >>> bool(np.allclose(np.linalg.norm(path, axis=-1), 2.0))   # turning the base: the tip stays 2 away
    True
    >>> plt.close(view.ax.figure)
    """
    if ax is None:
        ax = make_axes3d(plt.figure(figsize=(5.5, 5.5)))
    values = np.asarray(values, dtype=float)
    poses = np.repeat(np.asarray(angles, dtype=float)[None], values.size, axis=0)
    poses[:, dof] = values
    W = forward_kinematics(skeleton, poses, root_translation)
    j = skeleton.index(sensor[0])
    path = np.einsum("nij,j->ni", W[:, j, :3, :3], np.asarray(sensor[1], dtype=float)) + W[:, j, :3, 3]
    for k in np.linspace(0, values.size - 1, n_ghosts).round().astype(int)[:-1]:
        SkeletonView3D(ax, skeleton, W[k], sensor=sensor, alpha=0.25)
    view = SkeletonView3D(ax, skeleton, W[-1], sensor=sensor)
    ax.plot(*path.T, color=SENSOR_COLOR, lw=1.5, label="sensor path")
    set_equal_aspect(ax, np.vstack([W[:, :, :3, 3].reshape(-1, 3), path]))
    if title:
        ax.set_title(title)
    return view


def plot_blend_comparison(skeleton: Skeleton, pose0, pose1, violation, n: int = 41, figsize=(10, 3.8)):
    """Blend two poses by their joint positions and by their angles; plot the bone-length error of each.

    Left: the largest ``|violation(positions, parents, offsets)|`` along the
    blend parameter ``s``. Right: both poses and the two half-way poses, in the
    ``xy`` plane.

    Parameters
    ----------
    skeleton : Skeleton
    pose0, pose1 : array_like, shape (n_dofs,)
        Radians.
    violation : callable
        ``violation(positions (..., J, 3), parents, offsets) -> (..., J)``, e.g.
        :func:`artanim_ref.skeleton.bone_length_violation` or a student's.
    n : int
        Samples of ``s`` in ``[0, 1]`` (odd, so that ``s = 1/2`` is one of them).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import Skeleton
    >>> from artanim_ref.skeleton import bone_length_violation
    >>> arm = Skeleton(["base", "elbow", "tip"], [-1, 0, 1], [[0, 0, 0], [1, 0, 0], [1, 0, 0]], ["z", "z", ""])
    >>> fig = plot_blend_comparison(arm, [0.0, 0.0], [np.pi / 2, 0.0], bone_length_violation)
    >>> errors, poses = fig.axes
    >>> [line.get_label() for line in errors.lines]
    ['blend positions', 'blend angles']
    >>> s, error = errors.lines[0].get_xydata()[20]    # half-way, both bones shrink from 1 to 1/√2
    >>> float(s), round(float(error), 6), round(float(1 - 1 / np.sqrt(2)), 6)
    (0.5, 0.292893, 0.292893)
    >>> bool(np.allclose(errors.lines[1].get_ydata(), 0.0))   # blending angles keeps every bone's length
    True
    >>> len(poses.lines)                                # both poses and the two half-way poses
    4
    >>> plt.close(fig)
    """
    pose0, pose1 = np.asarray(pose0, dtype=float), np.asarray(pose1, dtype=float)
    s = np.linspace(0, 1, n)[:, None]
    P0, P1 = joint_positions(skeleton, pose0), joint_positions(skeleton, pose1)
    blended = {"blend positions": (1 - s)[..., None] * P0 + s[..., None] * P1,
               "blend angles": joint_positions(skeleton, (1 - s) * pose0 + s * pose1)}
    fig, (a0, a1) = plt.subplots(1, 2, figsize=figsize)
    for (label, P), style in zip(blended.items(), ("-", "--"), strict=True):
        error = np.abs(violation(P, skeleton.parents, skeleton.offsets)).max(axis=-1)
        a0.plot(s[:, 0], error, style, label=label)
    a0.set_xlabel("blend parameter s")
    a0.set_ylabel("largest |bone length error| (m)")
    a0.set_title("bone-length error while blending")
    a0.legend()
    half = n // 2
    for P, colour, label in [(P0, "0.6", "pose 0"), (P1, "0.3", "pose 1"),
                             (blended["blend positions"][half], "tab:red", "s = ½, positions blended"),
                             (blended["blend angles"][half], "tab:blue", "s = ½, angles blended")]:
        a1.plot(*P[:, :2].T, "o-", color=colour, lw=2, label=label)
    a1.legend(fontsize=8, loc="lower left")
    a1.set_aspect("equal")
    a1.grid(alpha=0.3)
    a1.set_title("half-way between two poses")
    fig.tight_layout()
    return fig


def plot_joint_reach(rotation, joints, bone=(0.0, -1.0, 0.0), n: int = 400, limit: float = np.pi / 2, seed: int = 0,
                     figsize=(12, 4.2)):
    """Where a bone's tip can go for joints with 1, 2 or 3 DOFs: one 3D panel per joint.

    Each panel scatters the tip of ``bone`` turned by ``rotation(dofs, a)`` for
    ``n`` random angle vectors ``a`` in ``[-limit, limit]`` (coloured by the
    first angle), and draws the frames of six of them, which show the twist.

    Parameters
    ----------
    rotation : callable
        ``rotation(dofs, angles (n, len(dofs))) -> (n, 3, 3)``, e.g.
        :func:`artanim_ref.skeleton.joint_rotation` or a student's.
    joints : sequence of (title, dofs)
    bone : array_like, shape (3,)
        The bone in the joint's frame at rest.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref.skeleton import joint_rotation
    >>> fig = plot_joint_reach(joint_rotation, [("hinge", "x"), ("ball", "zxy")], n=50)
    >>> [ax.get_title() for ax in fig.axes], [len(ax.lines) for ax in fig.axes]   # six frames of 3 axes + the bone
    (['hinge', 'ball'], [19, 19])
    >>> hinge = fig.axes[0]
    >>> tips = np.array([[c[0] for c in line.get_data_3d()] for line in hinge.lines[:-1]])   # where the frames sit
    >>> # turning keeps the bone's length; a hinge about x keeps the tip in the yz plane
    >>> bool(np.allclose(np.linalg.norm(tips, axis=-1), 1.0)), bool(np.allclose(tips[:, 0], 0.0))
    (True, True)
    >>> plt.close(fig)
    """
    rng = np.random.default_rng(seed)
    bone = np.asarray(bone, dtype=float)
    fig = plt.figure(figsize=figsize)
    for k, (title, dofs) in enumerate(joints):
        ax = make_axes3d(fig, (1, len(joints), k + 1), title=title, ticks=False)
        a = rng.uniform(-limit, limit, size=(n, len(dofs)))
        R = np.asarray(rotation(dofs, a))
        tips = R @ bone
        ax.scatter(*tips.T, s=3, c=a[:, 0], cmap="viridis")
        for Rk in R[:6]:
            draw_frame(ax, make_transform(Rk, Rk @ bone), length=0.3, linewidth=1.2)
        ax.plot(*np.stack([np.zeros(3), bone]).T, color="0.3", lw=3)
        set_equal_aspect(ax, center=0.4 * bone, radius=1.1)
    fig.tight_layout()
    return fig
