"""Drawing an oriented 3D body, and widgets to explore quaternions and slerp.

The body is a small asymmetric "plane": its nose points along body +x, its
tail fin along +z and its green wing along +y, and it carries its frame axes
(x red, y green, z blue), so any orientation can be read at a glance.

Every widget draws its figure once and, when a slider moves, only updates the
artists in place (``set_verts``, ``set_data_3d``, ``set_height``, ``set_text``).

Axes limits and aspect come from :mod:`artanim_ref.viz.axes3d`. Unlike the
skeleton views (y up), these figures keep matplotlib's z-up view: the axis of
a rotation and the unit sphere read more naturally that way.
"""

from __future__ import annotations

from collections.abc import Callable

import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

import artanim_ref as ref
from artanim_ref.interpolation import euler_lerp
from artanim_ref.viz.axes3d import set_equal_aspect
from artanim_ref.viz.widgets import FigureWidget, degree_slider, widget_figure

AXIS_COLORS = ("tab:red", "tab:green", "tab:blue")
"""Colours of the body's x, y and z axes."""

PATH_STYLES = {
    "slerp": {"color": "tab:blue", "linestyle": "-", "marker": "o"},
    "nlerp": {"color": "tab:orange", "linestyle": ":", "marker": "s"},
    "euler": {"color": "tab:purple", "linestyle": "--", "marker": "^"},
}
"""Line style of each interpolation method in the path and speed plots."""


# --------------------------------------------------------------------------- geometry


def body_faces() -> tuple[list[np.ndarray], list[str]]:
    """Polygons of the asymmetric body in its own frame, and their colours.

    Returns
    -------
    faces : list of ndarray, each shape (k, 3)
        Polygon vertices (body coordinates, about 1 unit long).
    colors : list of str
        One colour per face: grey fuselage, red nose, green +y wing,
        grey -y wing, blue tail fin.

    Examples
    --------
    >>> faces, colors = body_faces()
    >>> len(faces) == len(colors), all(face.shape[1] == 3 for face in faces)
    (True, True)
    """
    x0, x1, hy, hz = -0.6, 0.55, 0.12, 0.08
    box = np.array([[x, y, z] for x in (x0, x1) for y in (-hy, hy) for z in (-hz, hz)])
    quads = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    faces = [box[list(f)] for f in quads]
    colors = ["0.75"] * len(quads)
    tip = np.array([0.9, 0.0, 0.0])
    for a, b in [(4, 5), (5, 7), (7, 6), (6, 4)]:
        faces.append(np.array([box[a], box[b], tip]))
        colors.append("tab:red")
    faces.append(np.array([[0.25, 0.0, 0.0], [-0.1, 0.0, 0.0], [-0.2, 0.75, 0.0], [0.0, 0.75, 0.0]]))
    colors.append("tab:green")
    faces.append(np.array([[0.25, 0.0, 0.0], [-0.1, 0.0, 0.0], [-0.2, -0.75, 0.0], [0.0, -0.75, 0.0]]))
    colors.append("0.55")
    faces.append(np.array([[-0.3, 0.0, hz], [-0.6, 0.0, hz], [-0.65, 0.0, 0.45], [-0.5, 0.0, 0.45]]))
    colors.append("tab:blue")
    return faces, colors


def setup_axes3d(ax, limit: float = 1.1, title: str | None = None, ticks: bool = False) -> None:
    """Equal-aspect cube ``[-limit, limit]^3`` with labelled world axes (z up).

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> ax = plt.figure().add_subplot(projection="3d")
    >>> setup_axes3d(ax, limit=2.0)
    >>> tuple(map(float, ax.get_xlim())), tuple(map(float, ax.get_zlim()))
    ((-2.0, 2.0), (-2.0, 2.0))
    >>> plt.close(ax.figure)
    """
    set_equal_aspect(ax, radius=limit)
    ax.set_box_aspect((1, 1, 1), zoom=0.88)  # room for the z label inside narrow panels
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    if not ticks:
        ax.set_xticklabels([])
        ax.set_yticklabels([])
        ax.set_zticklabels([])
    if title:
        ax.set_title(title)


def draw_unit_sphere(ax, alpha: float = 0.12, color: str = "0.5") -> None:
    """A light wireframe unit sphere with its equator.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> ax = plt.figure().add_subplot(projection="3d")
    >>> draw_unit_sphere(ax)
    >>> equator = ax.lines[-1].get_data_3d()
    >>> bool(np.allclose(np.hypot(equator[0], equator[1]), 1.0) and np.allclose(equator[2], 0.0))
    True
    >>> plt.close(ax.figure)
    """
    u = np.linspace(0, 2 * np.pi, 25)
    v = np.linspace(0, np.pi, 13)
    ax.plot_wireframe(np.outer(np.cos(u), np.sin(v)), np.outer(np.sin(u), np.sin(v)),
                      np.outer(np.ones_like(u), np.cos(v)), color=color, alpha=alpha, linewidth=0.6)
    ax.plot(np.cos(u), np.sin(u), 0 * u, color=color, alpha=2 * alpha, linewidth=0.8)


class OrientedBody:
    """The body and its frame axes drawn in a 3D axes, re-orientable in place.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.Axes3D
    q : array_like, shape (4,), optional
        Initial orientation (any non-zero quaternion); the identity by default.
    alpha : float
        Opacity of the faces; a faint body makes a good "ghost" of a key pose.
    show_axes : bool
        Draw the body's x, y, z axes as coloured lines with letters at the tips.
    ghost : bool
        A faint body without edges or axes, to mark a reference or key orientation.
    """

    def __init__(self, ax, q=None, alpha: float = 0.9, show_axes: bool = True,
                 axis_length: float = 1.0, ghost: bool = False):
        self.ax = ax
        self._faces, colors = body_faces()
        if ghost:
            alpha, show_axes = min(alpha, 0.15), False
        self.poly = Poly3DCollection(self._faces, facecolors=colors, edgecolors="none" if ghost else "0.25",
                                     linewidths=0.4, alpha=alpha)
        ax.add_collection3d(self.poly)
        self.axis_length = axis_length
        self.axis_lines = []
        self.axis_labels = []
        if show_axes:
            for k, name in enumerate("xyz"):
                (line,) = ax.plot([0, 0], [0, 0], [0, 0], color=AXIS_COLORS[k], linewidth=2.2, alpha=alpha)
                self.axis_lines.append(line)
                self.axis_labels.append(ax.text(0, 0, 0, name, color=AXIS_COLORS[k], fontsize=10))
        if q is None:
            self.set_matrix(np.eye(3))
        else:
            self.set_quat(q)

    def set_quat(self, q) -> None:
        """Turn the drawn body to orientation ``q`` (updates artists, draws nothing)."""
        self.set_matrix(ref.quat_to_matrix(q))

    def set_matrix(self, R) -> None:
        """Turn the drawn body to the rotation matrix ``R`` (3, 3) (updates artists, draws nothing)."""
        R = np.asarray(R, dtype=float)
        self.world_faces = [f @ R.T for f in self._faces]
        self.poly.set_verts(self.world_faces)
        for k, (line, label) in enumerate(zip(self.axis_lines, self.axis_labels, strict=True)):
            tip = self.axis_length * R[:, k]
            line.set_data_3d([0, tip[0]], [0, tip[1]], [0, tip[2]])
            label.set_position_3d(1.08 * tip)

    @property
    def axis_tips(self) -> np.ndarray:
        """World positions of the drawn x, y, z axis tips, shape (3, 3) (one row each)."""
        return np.array([np.array(line.get_data_3d())[:, 1] for line in self.axis_lines])


# --------------------------------------------------------------------------- static figures


def plot_orientations(quats, titles=None, figsize=None, suptitle: str | None = None):
    """One 3D panel per orientation, the body drawn in each.

    Parameters
    ----------
    quats : sequence of array_like, each shape (4,)
    titles : sequence of str, optional
    figsize : tuple, optional

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import IDENTITY, axis_angle_to_quat
    >>> fig = plot_orientations([IDENTITY, axis_angle_to_quat([0, 0, 1], 1.0)], titles=["rest", "yaw"])
    >>> [ax.get_title() for ax in fig.axes]
    ['rest', 'yaw']
    >>> plt.close(fig)
    """
    quats = [np.asarray(q, dtype=float) for q in quats]
    n = len(quats)
    fig = plt.figure(figsize=figsize or (3.3 * n, 3.6))
    for i, q in enumerate(quats):
        ax = fig.add_subplot(1, n, i + 1, projection="3d")
        setup_axes3d(ax, title=None if titles is None else titles[i])
        OrientedBody(ax, q)
    if suptitle:
        fig.suptitle(suptitle)
        fig.tight_layout(rect=(0, 0, 1, 0.93))
    else:
        fig.tight_layout()
    return fig


def plot_double_cover(axis=(0.0, 0.0, 1.0), angle=np.pi / 3, figsize=(12, 3.8)):
    """``q(θ)`` needs 720° to come back, the rotation it represents only 360°.

    Left: ``w = cos(θ/2)`` and ``v·r̂ = sin(θ/2)`` of ``q(θ) = axis_angle_to_quat(axis, θ)``
    and the matrix entry ``R_00`` over ``θ ∈ [0°, 720°]``. Right: the body at
    ``q(angle)`` and at ``-q(angle) = q(angle + 360°)``: the same orientation.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> fig = plot_double_cover()
    >>> w = fig.axes[0].lines[0]                           # w = cos(θ/2) over 0..720°
    >>> float(np.round(np.interp(360.0, w.get_xdata(), w.get_ydata()), 6))   # -1 at 360°: q turned into -q
    -1.0
    >>> plt.close(fig)
    """
    axis = np.asarray(axis, dtype=float)
    theta = np.linspace(0, 4 * np.pi, 361)
    q = ref.axis_angle_to_quat(axis, theta)
    R = ref.quat_to_matrix(q)
    unit = axis / np.linalg.norm(axis)
    fig = plt.figure(figsize=figsize)
    grid = fig.add_gridspec(1, 3, width_ratios=(1.7, 1, 1))
    ax = fig.add_subplot(grid[0])
    deg = np.degrees(theta)
    ax.plot(deg, q[:, 0], label="$w = \\cos(\\theta/2)$")
    ax.plot(deg, q[:, 1:] @ unit, label="$\\mathbf{v}\\cdot\\hat{r} = \\sin(\\theta/2)$")
    ax.plot(deg, R[:, 0, 0], "k--", label="matrix entry $R_{00}$")
    ax.plot([360], [-1], "o", color="tab:blue", markersize=8, label="θ = 360°: R = I but q = −1")
    ax.axvline(360, color="0.5", linewidth=0.8)
    ax.set_xticks(np.arange(0, 721, 90))
    ax.set_xlabel("rotation angle θ about the axis (degrees)")
    ax.set_ylim(-1.15, 1.15)
    ax.set_title("q repeats after 720°, the matrix after 360°")
    ax.legend(fontsize=8, loc="lower left")
    q1 = ref.axis_angle_to_quat(axis, angle)
    for k, (qk, name) in enumerate(((q1, "q"), (-q1, "−q"))):
        ax3 = fig.add_subplot(grid[k + 1], projection="3d")
        setup_axes3d(ax3, title=f"{name} = ({', '.join(f'{c + 0.0:+.2f}' for c in qk)})")
        OrientedBody(ax3, qk)
    fig.tight_layout()
    return fig


def axis_tip_path(quats, body_axis=(1.0, 0.0, 0.0)) -> np.ndarray:
    """Where the body axis ``body_axis`` points for each orientation, shape (..., 3).

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref import axis_angle_to_quat
    >>> np.round(axis_tip_path(axis_angle_to_quat([0, 0, 1], [0.0, np.pi / 2])), 12) + 0.0
    array([[1., 0., 0.],
           [0., 1., 0.]])
    """
    a = np.asarray(body_axis, dtype=float)
    return ref.quat_rotate(quats, a / np.linalg.norm(a))


def interpolators(slerp_fn: Callable | None = None, euler_seq: str | None = "xyz") -> dict[str, Callable]:
    """The interpolation methods compared in the figures, name -> ``f(q0, q1, t)``.

    ``slerp_fn`` replaces the reference slerp (e.g. the student's); it is
    called with one scalar ``t`` at a time, so it need not broadcast.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref import axis_angle_to_quat, slerp
    >>> methods = interpolators()
    >>> q0, q1 = axis_angle_to_quat([0, 0, 1], 0.0), axis_angle_to_quat([1, 1, 0], 2.0)
    >>> "slerp" in methods, bool(np.allclose(methods["slerp"](q0, q1, 0.3), slerp(q0, q1, 0.3)))
    (True, True)
    """
    methods: dict[str, Callable] = {}
    if slerp_fn is None:
        methods["slerp"] = ref.slerp
    else:
        methods["slerp"] = lambda q0, q1, t: np.array([slerp_fn(q0, q1, float(s)) for s in np.ravel(t)])
    methods["nlerp"] = ref.nlerp
    if euler_seq is not None:
        methods["euler"] = lambda q0, q1, t: euler_lerp(q0, q1, t, euler_seq)
    return methods


def plot_angular_speed(q0, q1, methods: dict[str, Callable] | None = None, n: int = 201, figsize=(6.5, 3.4)):
    """Angular speed (degrees per unit ``t``) of each interpolation between ``q0`` and ``q1``.

    The speed is the geodesic angle (:func:`artanim_ref.quat_angle`) between
    successive samples divided by the step in ``t``: constant for slerp.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import axis_angle_to_quat, slerp
    >>> q0, q1 = axis_angle_to_quat([0, 0, 1], 0.0), axis_angle_to_quat([0, 0, 1], np.pi / 2)
    >>> fig = plot_angular_speed(q0, q1, methods={"slerp": slerp}, n=51)
    >>> np.allclose(fig.axes[0].lines[0].get_ydata(), 90.0)   # 90° turned at a constant rate
    True
    >>> plt.close(fig)
    """
    methods = methods or interpolators()
    t = np.linspace(0, 1, n)
    fig, ax = plt.subplots(figsize=figsize)
    for name, f in methods.items():
        qs = np.asarray(f(q0, q1, t))
        speed = np.degrees(ref.quat_angle(qs[:-1], qs[1:])) / np.diff(t)
        style = PATH_STYLES.get(name, {})
        ax.plot(0.5 * (t[1:] + t[:-1]), speed, color=style.get("color"), linestyle=style.get("linestyle"),
                linewidth=2, label=name)
    ax.set_xlabel("t")
    ax.set_ylabel("angular speed (° per unit t)")
    ax.set_ylim(bottom=0)
    ax.set_title(f"total rotation {np.degrees(ref.quat_angle(q0, q1)):.0f}°: who turns at constant speed?")
    ax.legend()
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------- widgets


def spherical_axis(azimuth_deg: float, elevation_deg: float) -> np.ndarray:
    """Unit vector at ``azimuth`` (about z, from x) and ``elevation`` (from the xy-plane), in degrees.

    Examples
    --------
    >>> import numpy as np
    >>> np.round(spherical_axis(90.0, 0.0), 12) + 0.0, np.round(spherical_axis(0.0, 90.0), 12) + 0.0
    (array([0., 1., 0.]), array([0., 0., 1.]))
    """
    az, el = np.radians(azimuth_deg), np.radians(elevation_deg)
    return np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])


class QuaternionExplorer(FigureWidget):
    """Axis-angle sliders, the unit quaternion they give, and the body it rotates.

    Sliders: axis azimuth and elevation (degrees) and the rotation angle θ
    (degrees, from -360° to 720° so that the double cover shows: θ and θ + 360°
    give ``q`` and ``-q``, the same orientation). The left panel shows the body
    and the rotation axis; the right panel shows ``w, x, y, z`` as bars.

    Attributes
    ----------
    fig : matplotlib.figure.Figure
    sliders : dict of str -> ipywidgets.FloatSlider
        ``"azimuth"``, ``"elevation"``, ``"angle"``.
    q : ndarray, shape (4,)
        The quaternion currently shown.
    widget : ipywidgets.VBox
        What the notebook displays (built on first access).
    """

    def __init__(self, azimuth=30.0, elevation=40.0, angle=90.0, figsize=(9, 4.2),
                 to_quat: Callable | None = None):
        self._to_quat = to_quat or ref.axis_angle_to_quat
        self.fig = widget_figure(figsize)
        ax3 = self.fig.add_subplot(1, 2, 1, projection="3d")
        setup_axes3d(ax3, title="body rotated by q (faint: start)")
        OrientedBody(ax3, ref.IDENTITY, ghost=True)
        self.body = OrientedBody(ax3)
        (self.axis_line,) = ax3.plot([0, 0], [0, 0], [0, 0], color="k", linewidth=1.5, linestyle="--")
        axb = self.fig.add_subplot(1, 2, 2)
        self.bars = axb.bar(["w", "x", "y", "z"], [0, 0, 0, 0], color=["0.4", *AXIS_COLORS])
        axb.axhline(0, color="k", linewidth=0.8)
        axb.set_ylim(-1.05, 1.05)
        self.info = axb.set_title("")
        self.bar_labels = [axb.text(i, 0, "", ha="center", fontsize=9) for i in range(4)]
        self.fig.tight_layout()
        self.sliders = {
            "azimuth": degree_slider("axis azimuth ", azimuth, -180, 180, 1),
            "elevation": degree_slider("axis elevation ", elevation, -90, 90, 1),
            "angle": degree_slider("angle θ ", angle, -360, 720, 1),
        }
        for s in self.sliders.values():
            s.observe(self._on_change, names="value")
        self._widget = None
        self.update()

    def update(self) -> None:
        """Recompute ``q`` from the sliders and update the artists in place."""
        r = spherical_axis(self.sliders["azimuth"].value, self.sliders["elevation"].value)
        theta = np.radians(self.sliders["angle"].value)
        self.q = np.asarray(self._to_quat(r, theta), dtype=float)
        self.body.set_quat(self.q)
        self.axis_line.set_data_3d(*np.stack([-1.2 * r, 1.2 * r], axis=1))
        for bar, label, value in zip(self.bars, self.bar_labels, self.q, strict=True):
            bar.set_height(value)
            label.set_text(f"{value:+.3f}")
            label.set_y(value + (0.04 if value >= 0 else -0.1))
        half = np.degrees(theta) / 2
        self.info.set_text(f"q = (w, x, y, z),  θ/2 = {half:.0f}°,  |q| = {np.linalg.norm(self.q):.3f}")
        self.fig.canvas.draw_idle()

    def controls(self) -> list:
        import ipywidgets as widgets

        return [widgets.HBox(list(self.sliders.values()))]


class SlerpExplorer(FigureWidget):
    """A ``t`` slider between two orientations, with the body axis path on the unit sphere.

    Left: the body at ``slerp(q0, q1, t)`` with faint ghosts at ``q0`` and ``q1``.
    Right: the unit sphere and the path of the tip of ``body_axis`` for each
    method (dots at ``t = 0, 0.1, ..., 1`` show the speed), with the current
    point of each method.

    Parameters
    ----------
    q0, q1 : array_like, shape (4,)
        Unit quaternions of the two key orientations.
    slerp_fn : callable, optional
        ``slerp_fn(q0, q1, t)`` for scalar ``t``; default the reference slerp.
        The notebook passes ``student_or_reference(slerp)``.
    compare : sequence of str
        Methods drawn beside slerp: any of ``"nlerp"``, ``"euler"``.
    euler_seq : str
        Sequence for the Euler-angle interpolation.
    body_axis : array_like, shape (3,)
        Body axis whose tip traces the path (default the nose, +x).

    Attributes
    ----------
    fig, slider, q (current slerp quaternion), markers (name -> Line3D), widget.
    """

    def __init__(self, q0, q1, slerp_fn: Callable | None = None, compare=("nlerp", "euler"),
                 euler_seq: str = "xyz", body_axis=(1.0, 0.0, 0.0), t=0.3, figsize=(9.5, 4.6)):
        self.q0 = ref.quat_normalize(q0)
        self.q1 = ref.quat_normalize(q1)
        self.body_axis = np.asarray(body_axis, dtype=float)
        every = interpolators(slerp_fn, euler_seq if "euler" in compare else None)
        self.methods = {name: f for name, f in every.items() if name == "slerp" or name in compare}
        self.fig = widget_figure(figsize)
        axb = self.fig.add_subplot(1, 2, 1, projection="3d")
        setup_axes3d(axb, title="body at slerp(q0, q1, t)")
        OrientedBody(axb, self.q0, ghost=True)
        OrientedBody(axb, self.q1, ghost=True)
        self.body = OrientedBody(axb)
        axs = self.fig.add_subplot(1, 2, 2, projection="3d")
        setup_axes3d(axs, title="path of the nose tip on the unit sphere")
        axs.set_axis_off()  # the sphere is the reference here; panes and grid would double the redraw time
        # Drawn in order (no depth sorting): sphere, paths with their t-ticks (slerp's big
        # dots under the others' small ones, so every spacing shows), then current markers,
        # slerp's last so it stays on top.
        axs.computed_zorder = False
        draw_unit_sphere(axs)
        dense = np.linspace(0, 1, 101)
        ticks = np.linspace(0, 1, 11)
        for name, f in self.methods.items():
            style = PATH_STYLES[name]
            path = axis_tip_path(np.asarray(f(self.q0, self.q1, dense)), self.body_axis)
            dots = axis_tip_path(np.asarray(f(self.q0, self.q1, ticks)), self.body_axis)
            axs.plot(*path.T, color=style["color"], linestyle=style["linestyle"], linewidth=1.8, label=name)
            axs.plot(*dots.T, color=style["color"], linestyle="none", marker=style["marker"],
                     markersize=6.5 if name == "slerp" else 3.5)
        self.markers = {}
        for name in reversed(self.methods):
            style = PATH_STYLES[name]
            (self.markers[name],) = axs.plot([0], [0], [0], color=style["color"], marker=style["marker"],
                                             markersize=12 if name == "slerp" else 8, markeredgecolor="k",
                                             linestyle="none")
        for q, label in ((self.q0, "q0"), (self.q1, "q1")):
            axs.text(*(1.12 * axis_tip_path(q, self.body_axis)), label, fontsize=10)
        axs.legend(loc="upper left", fontsize=8)
        self.info = self.fig.text(0.5, 0.02, "", ha="center", fontsize=9)
        self.fig.tight_layout(rect=(0, 0.05, 1, 1))
        import ipywidgets as widgets

        self.slider = widgets.FloatSlider(value=t, min=0, max=1, step=0.01, description="t",
                                          readout_format=".2f", layout=widgets.Layout(width="500px"))
        self.slider.observe(self._on_change, names="value")
        self._widget = None
        self.update()

    def update(self) -> None:
        """Move the body and the markers to the slider's ``t`` (in place)."""
        t = self.slider.value
        for name, f in self.methods.items():
            q = np.asarray(f(self.q0, self.q1, np.array([t])), dtype=float).reshape(4)
            if name == "slerp":
                self.q = q
            tip = axis_tip_path(q, self.body_axis)
            self.markers[name].set_data_3d([tip[0]], [tip[1]], [tip[2]])
        self.body.set_quat(self.q)
        a0 = np.degrees(ref.quat_angle(self.q0, self.q))
        a1 = np.degrees(ref.quat_angle(self.q, self.q1))
        self.info.set_text(f"t = {t:.2f}:  {a0:.1f}° from q0, {a1:.1f}° to q1 (slerp)")
        self.fig.canvas.draw_idle()


def quaternion_explorer(**kwargs) -> QuaternionExplorer:
    """Build the axis-angle/quaternion explorer; see :class:`QuaternionExplorer`.

    Examples
    --------
    >>> w = quaternion_explorer()
    >>> sorted(w.sliders)
    ['angle', 'azimuth', 'elevation']
    """
    return QuaternionExplorer(**kwargs)


def slerp_explorer(q0, q1, slerp_fn: Callable | None = None, **kwargs) -> SlerpExplorer:
    """Build the slerp widget; see :class:`SlerpExplorer`.

    Examples
    --------
    >>> from artanim_ref import axis_angle_to_quat
    >>> w = slerp_explorer(axis_angle_to_quat([0, 0, 1], 0.0), axis_angle_to_quat([1, 0, 0], 2.0))
    >>> w.slider.min, w.slider.max
    (0.0, 1.0)
    """
    return SlerpExplorer(q0, q1, slerp_fn=slerp_fn, **kwargs)
