"""Figures and a widget for key-frame interpolation (notebook 04).

* :func:`plot_channel` — one keyed angle channel θ(t): keys, step, linear and
  Catmull-Rom in-betweens, and one Hermite segment drawn with its tangents and
  its Bezier control points.
* :class:`KeyframedArmWidget` — a planar arm whose joints are keyed at
  different times; a time slider moves the arm and a cursor over the channels.
* :func:`plot_tumble` — a tumbling body's orientation keys in-betweened by
  per-angle Euler splines, piecewise slerp and squad: where a body axis points,
  and the angular speed and direction over time.

Widgets draw once and update artists in place when the slider moves.
"""

from __future__ import annotations

from collections.abc import Callable

import matplotlib.pyplot as plt
import numpy as np

import artanim_ref as ref
from artanim_ref.viz.orientation import axis_tip_path, draw_unit_sphere, setup_axes3d
from artanim_ref.viz.skeleton import SkeletonView2D
from artanim_ref.viz.widgets import canvas_widget, widget_figure

METHOD_STYLES = {
    "step": {"color": "0.55", "linestyle": ":"},
    "linear": {"color": "tab:orange", "linestyle": "--"},
    "catmull_rom": {"color": "tab:blue", "linestyle": "-"},
    "euler": {"color": "tab:purple", "linestyle": "--"},
    "slerp": {"color": "tab:orange", "linestyle": "-"},
    "squad": {"color": "tab:blue", "linestyle": "-"},
}
"""Line style of each interpolation method."""

KEY_STYLE = {"marker": "o", "color": "k", "linestyle": "none", "markersize": 6, "zorder": 5}


def _keyed(interpolate: Callable | None):
    return ref.interpolate_keys if interpolate is None else interpolate


# --------------------------------------------------------------------------- one channel


def plot_channel(times, values, segment: int = 1, methods=("step", "linear", "catmull_rom"),
                 interpolate: Callable | None = None, n: int = 400, ax=None, degrees: bool = True):
    """θ(t) of one keyed channel with several in-betweens and one segment's Hermite/Bezier handles.

    Parameters
    ----------
    times, values : array_like, shape (K,)
        Key times and keyed angles (radians).
    segment : int or None
        Segment ``k`` (from key ``k`` to ``k + 1``) whose Catmull-Rom tangents and
        Bezier control points are drawn; ``None`` draws none.
    methods : sequence of str
        Methods of :func:`artanim_ref.interpolate_keys` to draw.
    interpolate : callable, optional
        Replaces :func:`artanim_ref.interpolate_keys` (e.g. the student's).
    degrees : bool
        Label the vertical axis in degrees.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> times, values = [0.0, 1.0, 2.0, 3.0], np.radians([0.0, 40.0, 10.0, 30.0])
    >>> ax = plot_channel(times, values, methods=("linear",), segment=None)
    >>> line = ax.lines[0]
    >>> bool(np.isclose(np.interp(0.5, line.get_xdata(), line.get_ydata()), 20.0))   # halfway between 0° and 40°
    True
    >>> plt.close(ax.figure)
    """
    f = _keyed(interpolate)
    times, values = np.asarray(times, dtype=float), np.asarray(values, dtype=float)
    scale = np.degrees(1.0) if degrees else 1.0
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 3.6))
    pad = 0.05 * (times[-1] - times[0])
    t = np.linspace(times[0] - pad, times[-1] + pad, n)
    for method in methods:
        ax.plot(t, scale * np.asarray(f(times, values, t, method)), lw=2, label=method.replace("_", "-"),
                **METHOD_STYLES.get(method, {}))
    if segment is not None:
        k = int(segment)
        h = times[k + 1] - times[k]
        v = ref.catmull_rom_tangents(times, values)
        b = ref.hermite_to_bezier(values[k], h * v[k], values[k + 1], h * v[k + 1])
        tb = times[k] + h * np.arange(4) / 3.0
        ax.plot(tb, scale * b, "s--", color="tab:green", ms=6, lw=1.2, label=f"Bezier control points, segment {k}")
        for j in (k, k + 1):
            dt = 0.25 * h
            tip = (times[j] + dt, scale * (values[j] + dt * v[j]))
            ax.annotate("", xy=tip, xytext=(times[j], scale * values[j]),
                        arrowprops={"arrowstyle": "->", "color": "tab:red", "lw": 1.8})
            ax.update_datalim([tip])  # an arrow whose tip leaves the axes would not be drawn at all
        ax.autoscale_view()
        ax.plot([], [], color="tab:red", lw=1.8, label="Catmull-Rom tangents")
    ax.plot(times, scale * values, label="keys", **KEY_STYLE)
    ax.set_xlabel("time t")
    ax.set_ylabel("θ (°)" if degrees else "θ (rad)")
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    return ax


def plot_hermite_basis(basis: Callable | None = None, ax=None):
    """The four Hermite basis functions on [0, 1]; ``basis`` replaces :func:`artanim_ref.hermite_basis`.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> ax = plot_hermite_basis()
    >>> [float(np.round(line.get_ydata()[0], 12)) for line in ax.lines[:4]]   # at s = 0 only h00 is 1
    [1.0, 0.0, 0.0, 0.0]
    >>> plt.close(ax.figure)
    """
    basis = ref.hermite_basis if basis is None else basis
    if ax is None:
        _, ax = plt.subplots(figsize=(5, 3.2))
    s = np.linspace(0, 1, 101)
    h = np.asarray(basis(s))
    for i, (name, color) in enumerate(zip(("h00 (p0)", "h10 (m0)", "h01 (p1)", "h11 (m1)"),
                                          ("tab:blue", "tab:red", "tab:cyan", "tab:pink"), strict=True)):
        ax.plot(s, h[:, i], lw=2, color=color, label=name)
    ax.axhline(0, color="0.7", lw=0.8)
    ax.set_xlabel("s")
    ax.set_title("cubic Hermite basis")
    ax.legend(fontsize=8)
    return ax


# --------------------------------------------------------------------------- keyed arm


def dof_labels(skeleton) -> list[str]:
    """One label per DOF, ``"<joint>.<axis>"``, in the order of the angle vector.

    Examples
    --------
    >>> from artanim_ref import Skeleton
    >>> arm = Skeleton(["shoulder", "elbow", "hand"], [-1, 0, 1],
    ...                [[0, 0, 0], [0.3, 0, 0], [0.25, 0, 0]], ["xz", "y", ""])
    >>> dof_labels(arm)
    ['shoulder.x', 'shoulder.z', 'elbow.y']
    """
    return [f"{name}.{axis}" for name, dofs in zip(skeleton.names, skeleton.dofs, strict=True) for axis in dofs]


class KeyframedArmWidget:
    """A skeleton whose DOFs are keyed channels, with a time slider.

    Parameters
    ----------
    skeleton : Skeleton
        A planar skeleton (drawn in ``plane``), e.g. :func:`artanim_ref.skeletons.planar_arm`.
    channels : list of (times, values)
        One keyed channel per DOF, each with its own key times.
    method : str
        Method of :func:`artanim_ref.interpolate_keys`.
    interpolate : callable, optional
        Replaces :func:`artanim_ref.interpolate_keys` (e.g. the student's).
    ghosts : int
        Number of faint poses drawn at evenly spaced times (the in-betweens).
    """

    def __init__(self, skeleton, channels, method: str = "catmull_rom", interpolate: Callable | None = None,
                 plane: str = "xy", ghosts: int = 0, figsize=(8, 3.2), n: int = 300):
        import ipywidgets as widgets

        self.skeleton, self.channels, self.method = skeleton, channels, method
        self.f = _keyed(interpolate)
        starts = [np.asarray(c[0], dtype=float)[0] for c in channels]
        ends = [np.asarray(c[0], dtype=float)[-1] for c in channels]
        self.t0, self.t1 = min(starts), max(ends)
        self.fig = widget_figure(figsize)
        ax_arm = self.fig.add_subplot(1, 2, 1)
        ax_ch = self.fig.add_subplot(1, 2, 2)
        reach = float(np.sum(np.linalg.norm(skeleton.offsets, axis=-1)))
        ts = np.linspace(self.t0, self.t1, n)
        curves = np.degrees(self.angles(ts))
        for g in np.linspace(self.t0, self.t1, ghosts) if ghosts else []:
            SkeletonView2D(ax_arm, skeleton, ref.forward_kinematics(skeleton, self.angles(g)), plane=plane,
                           alpha=0.15, joint_size=3)
        self.view = SkeletonView2D(ax_arm, skeleton, ref.forward_kinematics(skeleton, self.angles(self.t0)),
                                   plane=plane, trace=False)
        ax_arm.set_xlim(-reach * 1.05, reach * 1.05)
        ax_arm.set_ylim(-reach * 1.05, reach * 1.05)
        ax_arm.set_title("keyed arm", fontsize=10)
        colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        labels = dof_labels(skeleton)
        for d, (times, values) in enumerate(channels):
            c = colors[d % len(colors)]
            ax_ch.plot(ts, curves[:, d], color=c, lw=1.8, label=labels[d])
            ax_ch.plot(times, np.degrees(values), "o", color=c, ms=5)
        self.cursor = ax_ch.axvline(self.t0, color="k", lw=1)
        ax_ch.set_xlabel("time t")
        ax_ch.set_ylabel("joint angle (°)")
        ax_ch.set_title(f"channels ({method.replace('_', '-')}), dots = keys", fontsize=10)
        ax_ch.legend(fontsize=7, loc="best")
        self.fig.tight_layout()
        self.slider = widgets.FloatSlider(value=self.t0, min=self.t0, max=self.t1, step=(self.t1 - self.t0) / 200,
                                          description="time t", readout_format=".2f", continuous_update=True,
                                          layout=widgets.Layout(width="420px"))
        self.slider.observe(self._on_change, names="value")
        self._box = widgets.VBox([self.slider, canvas_widget(self.fig)])

    def angles(self, t) -> np.ndarray:
        """All DOF angles at time(s) ``t``, shape ``np.shape(t) + (n_dofs,)``."""
        return np.stack([np.asarray(self.f(times, values, t, self.method), dtype=float)
                         for times, values in self.channels], axis=-1)

    def set_time(self, t: float) -> None:
        """Show the pose at time ``t``."""
        self.view.update(ref.forward_kinematics(self.skeleton, self.angles(float(t))))
        self.cursor.set_xdata([t, t])
        self.fig.canvas.draw_idle()

    def _on_change(self, change) -> None:
        self.set_time(change["new"])

    @property
    def widget(self):
        return self._box

    def _ipython_display_(self):
        from IPython.display import display

        display(self._box)


def keyframed_arm_widget(skeleton, channels, **kwargs) -> KeyframedArmWidget:
    """A :class:`KeyframedArmWidget` (display it as the cell's last value).

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref import Skeleton
    >>> arm = Skeleton(["shoulder", "elbow", "hand"], [-1, 0, 1],
    ...                [[0, 0, 0], [0.3, 0, 0], [0.25, 0, 0]], ["z", "z", ""])
    >>> channels = [([0.0, 2.0], [0.0, 1.0]), ([0.0, 1.0, 2.0], [0.0, 0.5, 0.0])]   # (times, values) per DOF
    >>> import contextlib, io
    >>> with contextlib.redirect_stdout(io.StringIO()):   # outside a notebook the figure prints its repr
    ...     w = keyframed_arm_widget(arm, channels)
    >>> w.slider.min, w.slider.max                         # the slider spans the keys' times
    (0.0, 2.0)
    """
    return KeyframedArmWidget(skeleton, channels, **kwargs)


# --------------------------------------------------------------------------- tumbling body


def orientation_tracks(times, quats, t, seq: str = "xyz", slerp_keys: Callable | None = None,
                       squad_keys: Callable | None = None) -> dict[str, np.ndarray]:
    """The keys in-betweened three ways, name -> quaternions ``(len(t), 4)``.

    ``"euler"``: Catmull-Rom through each Euler angle (``seq``, unwrapped so that
    neighbouring keys differ by less than π per angle); ``"slerp"``: piecewise
    slerp; ``"squad"``: Shoemake's squad.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref import axis_angle_to_quat
    >>> keys = axis_angle_to_quat([0, 0, 1], [0.0, 0.5, 1.0])
    >>> tracks = orientation_tracks([0.0, 1.0, 2.0], keys, [0.0, 1.0, 2.0])
    >>> sorted(tracks), all(np.allclose(np.abs(np.sum(q * keys, axis=-1)), 1.0) for q in tracks.values())
    (['euler', 'slerp', 'squad'], True)
    """
    slerp_keys = ref.slerp_keys if slerp_keys is None else slerp_keys
    squad_keys = ref.squad_keys if squad_keys is None else squad_keys
    euler = np.unwrap(ref.quat_to_euler(quats, seq), axis=0)
    return {
        "euler": ref.euler_to_quat(ref.interpolate_keys(times, euler, t, "catmull_rom"), seq),
        "slerp": np.asarray(slerp_keys(times, quats, t)),
        "squad": np.asarray(squad_keys(times, quats, t)),
    }


def plot_tumble(times, quats, tracks: dict[str, np.ndarray] | None = None, body_axis=(1.0, 0.0, 0.0),
                n: int = 601, figsize=(12, 4.2)):
    """Where a body axis points, the angular speed, and the change of spin direction, per method.

    Parameters
    ----------
    times : array_like, shape (K,)
    quats : array_like, shape (K, 4)
        Key orientations.
    tracks : dict, optional
        Precomputed ``name -> quaternions`` sampled at ``np.linspace(times[0], times[-1], n)``
        (default :func:`orientation_tracks`).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import axis_angle_to_quat, quat_mul
    >>> keys = [axis_angle_to_quat([1, 0, 0], 0.0), axis_angle_to_quat([0, 1, 0], 2.0),
    ...         quat_mul(axis_angle_to_quat([0, 0, 1], 2.0), axis_angle_to_quat([0, 1, 0], 2.0))]
    >>> fig = plot_tumble([0.0, 1.0, 2.0], keys, n=61)
    >>> len(fig.axes)                                      # axis path, angular speed, spin direction
    3
    >>> slerp_speed = fig.axes[1].lines[1]                 # each segment turns 2 rad in one unit of time
    >>> slerp_speed.get_label(), bool(np.allclose(slerp_speed.get_ydata(), np.degrees(2.0)))
    ('slerp', True)
    >>> plt.close(fig)
    """
    times, quats = np.asarray(times, dtype=float), np.asarray(quats, dtype=float)
    t = np.linspace(times[0], times[-1], n)
    tracks = orientation_tracks(times, quats, t) if tracks is None else tracks
    fig = plt.figure(figsize=figsize)
    ax3 = fig.add_subplot(1, 3, 1, projection="3d")
    setup_axes3d(ax3, title=f"tip of the body's {'xyz'[int(np.argmax(body_axis))]} axis")
    draw_unit_sphere(ax3)
    ax_speed = fig.add_subplot(1, 3, 2)
    ax_turn = fig.add_subplot(1, 3, 3)
    for name, q in tracks.items():
        style = METHOD_STYLES.get(name, {})
        tip = axis_tip_path(q, body_axis)
        ax3.plot(*tip.T, lw=2, label=name, **style)
        t_mid, omega = ref.angular_velocity(t, q)
        speed = np.linalg.norm(omega, axis=-1)
        ax_speed.plot(t_mid, np.degrees(speed), lw=2, label=name, **style)
        unit = omega / np.maximum(speed, 1e-12)[:, None]
        turn = np.degrees(np.arccos(np.clip(np.sum(unit[1:] * unit[:-1], axis=-1), -1, 1)))
        ax_turn.plot(t_mid[1:], turn, lw=2, label=name, **style)
    key_tips = axis_tip_path(quats, body_axis)
    ax3.plot(*key_tips.T, "ko", ms=5, label="keys")
    ax3.legend(fontsize=7, loc="upper left")
    for ax in (ax_speed, ax_turn):
        for tk in times:
            ax.axvline(tk, color="0.8", lw=0.8, zorder=0)
        ax.set_xlabel("time t (grey lines: keys)")
        ax.legend(fontsize=8)
    ax_speed.set_ylabel("angular speed |ω| (°/unit t)")
    ax_speed.set_ylim(bottom=0)
    ax_speed.set_title("how fast the body spins", fontsize=10)
    ax_turn.set_ylabel("change of ω direction per sample (°)")
    ax_turn.set_title("jumps of the spin axis", fontsize=10)
    fig.tight_layout()
    return fig
