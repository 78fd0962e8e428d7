"""Figures and a widget for swing-twist joint limits (a bone along +x).

The bone of a joint points along its twist axis. On the unit sphere, the swing
moves the bone's tip; the twist turns a small "fin" at the tip (a marker
perpendicular to the bone) about the bone. A cone limit is a circle on the
sphere around the rest direction; a twist limit is an arc of the twist dial.

The widget draws everything once and then only moves artists
(``set_data_3d``, ``set_data``, ``set_text``): a slider move redraws one light
3D axes (no panes or grid) and one small 2D dial.
"""

from __future__ import annotations

from collections.abc import Callable

import matplotlib.pyplot as plt
import numpy as np

import artanim_ref as ref
from artanim_ref.viz.widgets import FigureWidget, degree_slider, widget_figure

REQUESTED_STYLE = {"color": "0.45", "linestyle": "--", "linewidth": 1.8}
CLAMPED_STYLE = {"color": "tab:red", "linestyle": "-", "linewidth": 2.6}
CONE_COLOR = "tab:blue"
FIN_LENGTH = 0.3


def _perpendicular_basis(axis):
    """Two unit vectors completing ``axis`` to a right-handed frame."""
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    helper = np.array([0.0, 0.0, 1.0]) if abs(a[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(helper, a)
    u /= np.linalg.norm(u)
    return u, np.cross(a, u)


def cone_rim(axis, half_angle, n: int = 97) -> np.ndarray:
    """Points ``(n, 3)`` of the circle on the unit sphere at ``half_angle`` from ``axis``.

    Examples
    --------
    >>> import numpy as np
    >>> rim = cone_rim([1.0, 0.0, 0.0], np.radians(30.0))
    >>> rim.shape, np.allclose(np.linalg.norm(rim, axis=-1), 1.0), np.allclose(rim[:, 0], np.cos(np.radians(30.0)))
    ((97, 3), True, True)
    """
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    u, v = _perpendicular_basis(a)
    phi = np.linspace(0, 2 * np.pi, n)[:, None]
    return np.cos(half_angle) * a + np.sin(half_angle) * (np.cos(phi) * u + np.sin(phi) * v)


def bone_and_fin(q, axis) -> tuple[np.ndarray, np.ndarray]:
    """Tip of the rotated bone, ``(3,)``, and the segment ``(2, 3)`` of its fin.

    The fin is the bone's first perpendicular direction (see :func:`cone_rim`),
    rotated with the bone, drawn from the tip: it shows the twist.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref import axis_angle_to_quat
    >>> tip, fin = bone_and_fin(axis_angle_to_quat([0, 0, 1], np.pi / 2), [1.0, 0.0, 0.0])
    >>> np.round(tip, 12) + 0.0                             # the bone x turned to y
    array([0., 1., 0.])
    >>> np.allclose(fin[0], tip)                            # the fin starts at the tip
    True
    """
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    u, _ = _perpendicular_basis(a)
    tip, fin = ref.quat_rotate(q, np.stack([a, u]))
    return tip, np.stack([tip, tip + FIN_LENGTH * fin])


def _sphere_outline(ax, color="0.75"):
    """Three great circles: a sphere drawn with lines only (cheap to redraw)."""
    t = np.linspace(0, 2 * np.pi, 73)
    c, s, z = np.cos(t), np.sin(t), np.zeros_like(t)
    for pts in ((c, s, z), (c, z, s), (z, c, s)):
        ax.plot(*pts, color=color, linewidth=0.7)


def _setup_sphere_axes(ax, title=None):
    ax.set_axis_off()
    ax.set_xlim(-1, 1)
    ax.set_ylim(-1, 1)
    ax.set_zlim(-1, 1)
    ax.set_box_aspect((1, 1, 1))
    ax.computed_zorder = False
    _sphere_outline(ax)
    for k, name in enumerate("xyz"):
        end = np.eye(3)[k] * 1.25
        ax.plot(*np.stack([np.zeros(3), end]).T, color="0.6", linewidth=0.8)
        ax.text(*(end * 1.05), name, color="0.4", fontsize=9)
    if title:
        ax.set_title(title, fontsize=10)


def plot_swing_twist(q, axis=(1.0, 0.0, 0.0), figsize=(5.2, 4.6)):
    """The swing of a bone as an arc on the unit sphere, its twist as a ring at the tip.

    Parameters
    ----------
    q : array_like, shape (4,)
        The joint's rotation.
    axis : array_like, shape (3,)
        The bone (twist) axis at rest.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import axis_angle_to_quat
    >>> fig = plot_swing_twist(axis_angle_to_quat([0, 0, 1], 0.8))   # a pure swing of 0.8 rad = 46°
    >>> labels = [line.get_label() for line in fig.axes[0].lines]
    >>> "swing 46° (bone tip path)" in labels, "fin after q: twist +0°" in labels
    (True, True)
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt

    q = ref.quat_normalize(q)
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    swing, twist = ref.swing_twist(q, a)
    s_angle, t_angle = ref.swing_angle(q, a), ref.twist_angle(q, a)
    fig = plt.figure(figsize=figsize)
    ax = fig.add_subplot(projection="3d")
    _setup_sphere_axes(ax)
    ax.view_init(elev=20, azim=35)
    ts = np.linspace(0, 1, 41)
    arc = ref.quat_rotate(ref.slerp(ref.IDENTITY, swing, ts), a)
    ax.plot(*arc.T, color=CONE_COLOR, linewidth=2, label=f"swing {np.degrees(s_angle):.0f}° (bone tip path)")
    rest_tip, rest_fin = bone_and_fin(ref.IDENTITY, a)
    tip, fin = bone_and_fin(q, a)
    _, swung_fin = bone_and_fin(swing, a)
    ax.plot(*np.stack([np.zeros(3), rest_tip]).T, **REQUESTED_STYLE, label="bone at rest")
    ax.plot(*np.stack([np.zeros(3), tip]).T, **CLAMPED_STYLE, label="bone after q")
    ring = tip + FIN_LENGTH * cone_rim(tip, np.pi / 2)
    ax.plot(*ring.T, color="tab:orange", linewidth=1.2)
    ax.plot(*swung_fin.T, color="tab:orange", linestyle=":", linewidth=2, label="fin after the swing only")
    ax.plot(*fin.T, color="tab:orange", linewidth=2.5, label=f"fin after q: twist {np.degrees(t_angle):+.0f}°")
    ax.plot(*rest_fin.T, color="0.45", linewidth=1.5)
    ax.set_title("q = swing ⊗ twist: the swing moves the tip, the twist turns the fin", fontsize=10)
    ax.legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    return fig


class JointLimitWidget(FigureWidget):
    """A shoulder with a cone and a twist limit: requested vs clamped bone.

    Sliders (degrees): the requested rotation as ``"zyx"`` Euler angles (swing
    about z, about y, then twist about the bone x), the cone's half-angle and a
    symmetric twist limit ``±``. Left: the unit sphere with the cone's rim, the
    requested bone (grey, dashed) and the clamped one (red), each with its fin.
    Right: the twist dial with the allowed arc.

    Parameters
    ----------
    clamp_cone_fn, clamp_twist_fn : callable, optional
        ``clamp_cone(q, axis, max_swing)`` and ``clamp_twist(q, axis, lo, hi)``;
        default the reference functions. The notebook passes the student's.
    angles_deg : sequence of 3 floats
        Initial requested ``"zyx"`` angles in degrees.
    max_swing_deg, twist_limit_deg : float
        Initial limits in degrees.

    Attributes
    ----------
    fig, sliders (dict of str -> FloatSlider), q_requested, q_clamped, widget.
    """

    axis = np.array([1.0, 0.0, 0.0])

    def __init__(self, clamp_cone_fn: Callable | None = None, clamp_twist_fn: Callable | None = None,
                 angles_deg=(70.0, -40.0, 60.0), max_swing_deg=45.0, twist_limit_deg=30.0, figsize=(8.4, 4.0)):
        self._clamp_cone = clamp_cone_fn or ref.clamp_cone
        self._clamp_twist = clamp_twist_fn or ref.clamp_twist
        self.fig = widget_figure(figsize)
        ax = self.fig.add_axes((0.0, 0.0, 0.55, 0.92), projection="3d")
        _setup_sphere_axes(ax)
        ax.view_init(elev=22, azim=-55)
        (self.rim,) = ax.plot([], [], [], color=CONE_COLOR, linewidth=1.8)
        (self.req_bone,) = ax.plot([], [], [], **REQUESTED_STYLE)
        (self.req_fin,) = ax.plot([], [], [], color="0.45", linewidth=1.5)
        (self.bone,) = ax.plot([], [], [], **CLAMPED_STYLE)
        (self.fin,) = ax.plot([], [], [], color="tab:orange", linewidth=2.5)
        self.title = ax.set_title("", fontsize=9)
        axd = self.fig.add_axes((0.6, 0.1, 0.38, 0.72))
        t = np.linspace(0, 2 * np.pi, 121)
        axd.plot(np.cos(t), np.sin(t), color="0.8", linewidth=1)
        (self.allowed,) = axd.plot([], [], color=CONE_COLOR, linewidth=6, alpha=0.5, solid_capstyle="butt")
        (self.req_hand,) = axd.plot([], [], **REQUESTED_STYLE)
        (self.hand,) = axd.plot([], [], color="tab:orange", linewidth=2.5)
        axd.set_xlim(-1.2, 1.2)
        axd.set_ylim(-1.2, 1.2)
        axd.set_aspect("equal")
        axd.set_xticks([])
        axd.set_yticks([])
        for side in axd.spines.values():
            side.set_visible(False)
        axd.text(1.08, 0, "0°", fontsize=8, va="center")
        self.dial_title = axd.set_title("", fontsize=9)
        self.sliders = {
            "z": degree_slider("swing about z ", angles_deg[0], -180, 180, 1),
            "y": degree_slider("swing about y ", angles_deg[1], -90, 90, 1),
            "x": degree_slider("twist about x ", angles_deg[2], -180, 180, 1),
            "cone": degree_slider("cone half-angle ", max_swing_deg, 0, 180, 1),
            "twist": degree_slider("twist limit ± ", twist_limit_deg, 0, 180, 1),
        }
        for s in self.sliders.values():
            s.observe(self._on_change, names="value")
        self._widget = None
        self.update()

    def update(self) -> None:
        """Clamp the requested rotation and move the artists (in place)."""
        v = {k: np.radians(s.value) for k, s in self.sliders.items()}
        self.q_requested = ref.euler_to_quat(np.array([v["z"], v["y"], v["x"]]), "zyx")
        coned = np.asarray(self._clamp_cone(self.q_requested, self.axis, v["cone"]), dtype=float)
        self.q_clamped = np.asarray(self._clamp_twist(coned, self.axis, -v["twist"], v["twist"]), dtype=float)
        origin = np.zeros(3)
        for q, bone, fin in ((self.q_requested, self.req_bone, self.req_fin), (self.q_clamped, self.bone, self.fin)):
            tip, fin_segment = bone_and_fin(q, self.axis)
            bone.set_data_3d(*np.stack([origin, tip]).T)
            fin.set_data_3d(*fin_segment.T)
        self.rim.set_data_3d(*cone_rim(self.axis, v["cone"]).T)
        t_req = ref.twist_angle(self.q_requested, self.axis)
        t_out = ref.twist_angle(self.q_clamped, self.axis)
        arc = np.linspace(-v["twist"], v["twist"], 61)
        self.allowed.set_data(np.cos(arc), np.sin(arc))
        self.req_hand.set_data([0, np.cos(t_req)], [0, np.sin(t_req)])
        self.hand.set_data([0, np.cos(t_out)], [0, np.sin(t_out)])
        s_req = np.degrees(ref.swing_angle(self.q_requested, self.axis))
        s_out = np.degrees(ref.swing_angle(self.q_clamped, self.axis))
        self.title.set_text(f"swing: requested {s_req:.0f}°, clamped {s_out:.0f}° (cone {np.degrees(v['cone']):.0f}°)")
        self.dial_title.set_text(f"twist: requested {np.degrees(t_req):+.0f}°, clamped {np.degrees(t_out):+.0f}°")
        self.fig.canvas.draw_idle()

    def controls(self) -> list:
        import ipywidgets as widgets

        names = list(self.sliders)
        return [widgets.HBox([widgets.VBox([self.sliders[k] for k in names[:3]]),
                              widgets.VBox([self.sliders[k] for k in names[3:]])])]


def joint_limit_widget(**kwargs) -> JointLimitWidget:
    """Build the shoulder-limits widget; see :class:`JointLimitWidget`.

    Examples
    --------
    >>> w = joint_limit_widget(max_swing_deg=30, twist_limit_deg=20)
    >>> sorted(w.sliders), w.sliders["cone"].value, w.sliders["twist"].value
    (['cone', 'twist', 'x', 'y', 'z'], 30.0, 20.0)
    """
    return JointLimitWidget(**kwargs)


def plot_euler_box(seq="zyx", limits_deg=((-60, 60), (-60, 60), (-45, 45)), n: int = 4000, seed: int = 0,
                   figsize=(8.4, 3.8)):
    """Where Euler box limits let the bone (+x) point, against a cone of the same size.

    Samples angles uniformly in the box, and plots the bone's direction as
    (azimuth, elevation) in degrees; the cone with half-angle the largest swing
    limit is drawn for comparison.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig = plot_euler_box("zyx", limits_deg=((-60, 60), (-50, 50), (-45, 45)), n=200)
    >>> round(float(fig.axes[1].lines[0].get_xdata()[0]), 9)   # the cone of the largest swing limit, 60°
    60.0
    >>> plt.close(fig)
    """
    import matplotlib.pyplot as plt

    rng = np.random.default_rng(seed)
    lim = np.radians(np.asarray(limits_deg, dtype=float))
    angles = rng.uniform(lim[:, 0], lim[:, 1], size=(n, 3))
    x = np.array([1.0, 0.0, 0.0])
    tips = ref.quat_rotate(ref.euler_to_quat(angles, seq), x)
    fig, axs = plt.subplots(1, 2, figsize=figsize)
    az = np.degrees(np.arctan2(tips[:, 1], tips[:, 0]))
    el = np.degrees(np.arcsin(np.clip(tips[:, 2], -1, 1)))
    axs[0].plot(az, el, ".", markersize=1.5, color="tab:purple")
    rim = cone_rim(x, lim[:2].max())
    axs[0].plot(np.degrees(np.arctan2(rim[:, 1], rim[:, 0])), np.degrees(np.arcsin(rim[:, 2])), color=CONE_COLOR,
                label=f"cone {np.degrees(lim[:2].max()):.0f}°")
    axs[0].set_xlabel("bone azimuth (°)")
    axs[0].set_ylabel("bone elevation (°)")
    axs[0].set_aspect("equal")
    axs[0].legend(fontsize=8, loc="upper right")
    axs[0].set_title(f"bone directions allowed by a {seq} box", fontsize=10)
    swing = np.degrees(ref.swing_angle(ref.euler_to_quat(angles, seq), x))
    axs[1].hist(swing, bins=40, color="tab:purple")
    axs[1].axvline(np.degrees(lim[:2].max()), color=CONE_COLOR, label="cone half-angle")
    axs[1].set_xlabel("swing angle (°)")
    axs[1].set_title("swing angles inside the box", fontsize=10)
    axs[1].legend(fontsize=8)
    fig.tight_layout()
    return fig


def plot_limited_channel(times, values, t, curve, limited, lo, hi, ax=None):
    """A keyed angle channel (degrees on the plot), its interpolated curve, the curve clipped to ``[lo, hi]``.

    Parameters
    ----------
    times, values : array_like, shape (K,)
        The keys (radians).
    t, curve, limited : array_like, shape (n,)
        Sample times, the interpolated curve and the limited curve (radians).
    lo, hi : float
        The joint's limits (radians), drawn as a band.

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> times, values = np.array([0.0, 1.0, 2.0]), np.radians([0.0, 150.0, 20.0])
    >>> t = np.linspace(0, 2, 41)
    >>> curve = np.interp(t, times, values)
    >>> ax = plot_limited_channel(times, values, t, curve, np.clip(curve, 0, np.radians(120)), 0, np.radians(120))
    >>> [line.get_label() for line in ax.lines]
    ['Catmull-Rom curve', 'after the joint limit', 'keys']
    >>> round(float(ax.lines[0].get_ydata().max()), 6), round(float(ax.lines[1].get_ydata().max()), 6)   # degrees
    (150.0, 120.0)
    >>> plt.close(ax.figure)
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 3.0))
    ax.axhspan(np.degrees(lo), np.degrees(hi), color="tab:blue", alpha=0.08, label="allowed range")
    ax.plot(t, np.degrees(curve), color="0.5", lw=1.5, ls="--", label="Catmull-Rom curve")
    ax.plot(t, np.degrees(limited), color="tab:red", lw=2.5, label="after the joint limit")
    ax.plot(times, np.degrees(values), "ko", ms=6, label="keys")
    ax.set_xlabel("time")
    ax.set_ylabel("elbow angle (°)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower center")
    ax.figure.tight_layout()
    return ax
