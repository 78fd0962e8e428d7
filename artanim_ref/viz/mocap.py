"""Notebook 08's widgets: a motion-capture player and a 3D IK chain under joint limits.

:class:`MocapPlayer` shows a whole clip whose forward kinematics was computed
once (batched); its frame slider and play button only move the artists.
:class:`ChainIKWidget` drags the target of a ball-joint chain and solves it
with damped least squares, with and without notebook 05's cone limits.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

import artanim_ref as ref
from artanim_ref.skeleton import Skeleton
from artanim_ref.viz.axes3d import FRAME_COLORS, draw_frame, make_axes3d, set_equal_aspect
from artanim_ref.viz.skeleton import bone_polyline
from artanim_ref.viz.widgets import FigureWidget, degree_slider, widget_figure

MARKER_COLORS = ("tab:red", "tab:green", "tab:purple", "tab:brown")


def _axis_arrows(ax, origin, length):
    """World x, y, z drawn as short coloured segments with labels (the 3D box is hidden: it is slow to draw)."""
    T = np.eye(4)
    T[:3, 3] = origin
    draw_frame(ax, T, length=length)
    for k, name in enumerate("xyz"):
        tip = np.asarray(origin, dtype=float) + 1.15 * length * np.eye(3)[k]
        ax.text(*tip, name, color=FRAME_COLORS[k], fontsize=8)


def _floor_grid(ax, height: float, lo, hi, up: int = 1, n: int = 7):
    """A square grid at ``height`` on the vertical axis ``up``, spanning ``lo``..``hi`` on the other two.

    One line whose ``2 n`` segments are separated by NaN rows: one artist to project and draw, not ``2 n``.
    """
    a, b = [k for k in range(3) if k != up]
    rows = []
    for s in np.linspace(0, 1, n):
        for fixed, free in ((a, b), (b, a)):
            seg = np.full((3, 3), np.nan)
            seg[:2, up] = height
            seg[:2, fixed] = lo[fixed] + s * (hi[fixed] - lo[fixed])
            seg[:2, free] = [lo[free], hi[free]]
            rows.append(seg)
    (grid,) = ax.plot(*np.concatenate(rows).T, color="0.8", lw=0.8)
    return grid


class MocapPlayer(FigureWidget):
    """Play a captured clip: a frame slider, a play button, the skeleton in 3D.

    Parameters
    ----------
    skeleton : Skeleton
    positions : array_like, shape (F, J, 3)
        World joint positions of every frame (the whole clip's FK, done once).
    frame_time : float
        Seconds per frame. The play button runs the clip at this rate: it
        shows every ``step``-th frame, the smallest step that draws at most
        about 30 frames a second (a 120 fps capture shows every 4th frame,
        one every 33 ms).
    ghost : array_like, shape (F, J, 3), optional
        A second version of the clip drawn thin and grey (e.g. before an edit).
    markers : dict of str -> array_like (F, 3), optional
        Points drawn as stars (targets, contacts), with a legend.
    floor : float, optional
        Height of a floor grid (on the y axis).
    title : str
    figsize : tuple

    Attributes
    ----------
    fig, slider (ipywidgets.IntSlider), play (ipywidgets.Play), frame (int)
    """

    def __init__(self, skeleton: Skeleton, positions, frame_time: float, ghost=None, markers=None, floor=None,
                 title: str = "", figsize=(4.4, 4.0), frame: int = 0, elev: float = 12, azim: float = -60):
        import ipywidgets as widgets

        self.skeleton = skeleton
        self.positions = np.asarray(positions, dtype=float)
        if self.positions.ndim != 3 or self.positions.shape[1:] != (skeleton.n_joints, 3):
            raise ValueError(f"positions must have shape (frames, {skeleton.n_joints}, 3); got {self.positions.shape}")
        if self.positions.shape[0] == 0:
            raise ValueError("the clip has no frames to play")
        self.ghost = None if ghost is None else np.asarray(ghost, dtype=float)
        self.markers = {k: np.asarray(v, dtype=float) for k, v in (markers or {}).items()}
        self.frame_time = float(frame_time)
        self.title = title
        self.fig = widget_figure(figsize)
        ax = make_axes3d(self.fig, 111, elev=elev, azim=azim)
        self.ax = ax
        everything = [self.positions] + ([self.ghost] if self.ghost is not None else [])
        pts = np.concatenate([p.reshape(-1, 3) for p in everything])
        lo, hi = pts.min(0), pts.max(0)
        self._floor = None if floor is None else _floor_grid(ax, float(floor), lo, hi)
        set_equal_aspect(ax, pts, margin=0.05)
        ax.set_axis_off()
        ax.set_box_aspect((1, 1, 1), zoom=1.5)
        self.fig.subplots_adjust(0, 0, 1, 0.93)
        _axis_arrows(ax, [lo[0], float(floor) if floor is not None else lo[1], lo[2]], 0.15 * float(np.ptp(pts[:, 1])))
        self._ghost = None
        if self.ghost is not None:
            (self._ghost,) = ax.plot([], [], [], color="0.55", lw=1.2, ls="--", label="before")
        (self._bones,) = ax.plot([], [], [], color="0.2", lw=2.2, solid_capstyle="round")
        (self._joints,) = ax.plot([], [], [], "o", color="tab:blue", ms=2.5)
        self._markers = {name: ax.plot([], [], [], "*", ms=10, color=MARKER_COLORS[k % len(MARKER_COLORS)],
                                       label=name)[0] for k, name in enumerate(self.markers)}
        if self.markers or self._ghost is not None:
            ax.legend(loc="upper left", fontsize=7)
        self._title = ax.set_title("", fontsize=9)
        n = self.positions.shape[0]
        self.slider = widgets.IntSlider(value=int(frame), min=0, max=n - 1, step=1, description="frame",
                                        continuous_update=True, layout=widgets.Layout(width="420px"))
        step = max(1, int(np.ceil(1 / (30.5 * self.frame_time))))     # draw at most about 30 frames a second
        self.play = widgets.Play(value=int(frame), min=0, max=n - 1, step=step,
                                 interval=max(int(round(1000 * step * self.frame_time)), 10), description="play")
        widgets.jslink((self.play, "value"), (self.slider, "value"))
        self.slider.observe(self._on_change, names="value")
        self.update()

    @property
    def frame(self) -> int:
        """The frame shown."""
        return int(self.slider.value)

    def controls(self) -> list:
        import ipywidgets as widgets

        return [widgets.HBox([self.play, self.slider])]

    def update(self) -> None:
        k = self.frame
        P = self.positions[k]
        self._bones.set_data_3d(*bone_polyline(self.skeleton, P).T)
        self._joints.set_data_3d(*P.T)
        if self._ghost is not None:
            self._ghost.set_data_3d(*bone_polyline(self.skeleton, self.ghost[k]).T)
        for name, artist in self._markers.items():
            m = self.markers[name][k]
            artist.set_data_3d([m[0]], [m[1]], [m[2]])
        head = f"{self.title}: " if self.title else ""
        self._title.set_text(f"{head}frame {k}, t = {k * self.frame_time:.2f} s")
        self.fig.canvas.draw_idle()


def play_motion(motion, compose: Callable | None = None, **kwargs) -> MocapPlayer:
    """A :class:`MocapPlayer` for a :class:`artanim_ref.Motion`, its FK done once for the whole clip.

    ``compose(parents, local) -> world`` composes the local transforms (the
    student's ``world_transforms`` from notebook 01, or the reference).

    Parameters
    ----------
    motion : Motion
    compose : callable, optional
        ``compose(parents, local (F, J, 4, 4)) -> world (F, J, 4, 4)``; the
        reference by default (see :meth:`artanim_ref.Motion.world_transforms`).
    **kwargs
        Passed to :class:`MocapPlayer` (``ghost``, ``markers``, ``floor``, ``title``, ...).

    Returns
    -------
    MocapPlayer

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import Motion, Skeleton, world_transforms
    >>> sk = Skeleton(["hip", "hip_end"], [-1, 0], [[0, 0, 0], [0, 1, 0]], ["z", ""])
    >>> clip = Motion(sk, (("Xposition", "Yposition", "Zposition", "Zrotation"), ()),
    ...               np.array([[0, 0, 0, 0.0], [1, 0, 0, 90.0]]), 0.5, (False, True))
    >>> player = play_motion(clip, compose=world_transforms, frame=1)
    >>> np.round(player.positions[1], 12) + 0.0     # moved 1 along x, then Rz(90°) turns the end's +y into -x
    array([[1., 0., 0.],
           [0., 0., 0.]])
    >>> player.slider.max, player.ax.get_title()
    (1, 'frame 1, t = 0.50 s')
    >>> plt.close(player.fig)
    """
    world = motion.world_transforms(compose)
    return MocapPlayer(motion.skeleton, world[..., :3, 3], motion.frame_time, **kwargs)


class ChainIKWidget(FigureWidget):
    """A ball-joint chain reaching for a target, solved with and without cone limits.

    Sliders: the target's x, y, z and the cone half-angle (degrees) of every
    joint. Blue: damped least squares with the limits applied inside the loop
    (:func:`artanim_ref.dls_ik_3d`); grey dashed: the same solver without
    limits. Each solve starts from the previous solution.

    Parameters
    ----------
    bones : array_like, shape (n, 3)
    target : array_like, shape (3,)
    max_swing_deg : float
    solver : callable, optional
        ``solver(quats, bones, target, max_swing=..., iterations=...)``; the
        reference DLS by default.
    iterations : int
        Iterations per slider move (eight times as many for the first solve, from the rest pose).
    figsize : tuple
    """

    def __init__(self, bones=((0, 0.3, 0), (0, 0.25, 0), (0, 0.2, 0), (0, 0.15, 0)), target=(0.35, 0.5, 0.2),
                 max_swing_deg: float = 35.0, solver: Callable | None = None, iterations: int = 6,
                 figsize=(4.4, 4.0)):
        self.bones = np.asarray(bones, dtype=float)
        self.solver = solver or ref.dls_ik_3d
        self.iterations = int(iterations)
        n = self.bones.shape[0]
        rest = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
        self.limited = rest.copy()
        self.free = rest.copy()
        reach = float(np.linalg.norm(self.bones, axis=1).sum())
        self.fig = widget_figure(figsize)
        ax = make_axes3d(self.fig, 111, elev=18, azim=-55)
        self.ax = ax
        set_equal_aspect(ax, center=[0, 0.5 * reach, 0], radius=0.8 * reach)
        ax.set_axis_off()
        ax.set_box_aspect((1, 1, 1), zoom=1.5)
        self.fig.subplots_adjust(0, 0, 1, 0.9)
        _axis_arrows(ax, [0.0, 0.0, 0.0], 0.25 * reach)
        ax.plot([0], [0], [0], "ks", ms=6)
        (self._free,) = ax.plot([], [], [], color="0.55", lw=1.5, ls="--", marker="o", ms=3, label="no limits")
        (self._chain,) = ax.plot([], [], [], color="tab:blue", lw=3, marker="o", ms=4, label="cone limits")
        (self._target,) = ax.plot([], [], [], "*", color="tab:red", ms=12, label="target")
        ax.legend(loc="upper left", fontsize=7)
        self._title = ax.set_title("", fontsize=9)
        t = np.asarray(target, dtype=float)
        self.sliders = {
            "x": degree_slider("target x", t[0], -reach, reach, 0.01, ".2f", ""),
            "y": degree_slider("target y", t[1], -reach, reach, 0.01, ".2f", ""),
            "z": degree_slider("target z", t[2], -reach, reach, 0.01, ".2f", ""),
            "cone": degree_slider("cone half-angle ", max_swing_deg, 5, 180, 1),
        }
        for s in self.sliders.values():
            s.observe(self._on_change, names="value")
        self.update()

    def controls(self) -> list:
        return list(self.sliders.values())

    @property
    def target(self) -> np.ndarray:
        return np.array([self.sliders[k].value for k in "xyz"])

    def _on_change(self, change) -> None:
        # the cone limits only the blue chain: when it moves, the free chain's problem is unchanged
        self.update(free=change.get("owner") is not self.sliders["cone"])

    def update(self, free: bool = True) -> None:
        """Solve the limited chain (and the free one unless ``free=False``) from their last poses; redraw."""
        t = self.target
        cone = np.radians(self.sliders["cone"].value)
        n = self.iterations if hasattr(self, "_solved_once") else 8 * self.iterations   # the first solve starts at rest
        free = free or not hasattr(self, "_solved_once")
        self._solved_once = True
        self.limited = self.solver(self.limited, self.bones, t, max_swing=cone, iterations=n)
        if free:
            self.free = self.solver(self.free, self.bones, t, iterations=n)
        P = ref.ball_chain_fk(self.limited, self.bones)[0]
        F = ref.ball_chain_fk(self.free, self.bones)[0]
        self._chain.set_data_3d(*P.T)
        self._free.set_data_3d(*F.T)
        self._target.set_data_3d([t[0]], [t[1]], [t[2]])
        swing = np.degrees(ref.swing_angle(self.limited, self.bones).max())
        self._title.set_text(f"miss: limited {np.linalg.norm(P[-1] - t):.3f}, free {np.linalg.norm(F[-1] - t):.3f}"
                             f"\nlargest swing {swing:.0f}° (cone {np.degrees(cone):.0f}°)")
        self.fig.canvas.draw_idle()
