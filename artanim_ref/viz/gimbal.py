"""A three-ring gimbal driven by Euler angles, and a slider widget that shows gimbal lock.

A gimbal realises an *intrinsic* Euler sequence :math:`ijk` mechanically: the
outer ring turns by :math:`a_0` about the world axis :math:`e_i`, the middle
ring is pivoted in the outer one and turns by :math:`a_1` about the outer
ring's :math:`e_j`, the inner ring is pivoted in the middle one and turns by
:math:`a_2` about the middle ring's :math:`e_k`, and the body is fixed to the
inner ring. The ring frames are

.. math::

    F_0 = R_i(a_0), \\qquad F_1 = F_0\\,R_j(a_1), \\qquad F_2 = F_1\\,R_k(a_2) = R,

and each ring is a circle through its own pivot axis and the pivot axis of the
ring inside it. An extrinsic sequence is drawn as the intrinsic reversed one
(extrinsic ``"xyz"`` with ``(a0, a1, a2)`` is intrinsic ``"zyx"`` with
``(a2, a1, a0)``), so its *last* angle drives the outer ring.

Rings and pivot rods are coloured by their axis letter (x red, y green,
z blue). At gimbal lock the inner pivot axis lies along the outer one: both
pivot rods are drawn with a gold halo, and the world direction that no slider
can turn the body about (:func:`artanim_ref.euler_rates.unreachable_axis`) is
drawn as a dashed black line.

The body and the 3D axes set-up are those of :mod:`artanim_ref.viz.orientation`.
Sliders update the artists in place (``set_data_3d``, ``set_verts``).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

import artanim_ref as ref
from artanim_ref.euler import parse_sequence
from artanim_ref.euler_rates import distance_to_gimbal_lock, euler_rate_jacobian, unreachable_axis
from artanim_ref.viz.orientation import OrientedBody, setup_axes3d
from artanim_ref.viz.widgets import widget_figure

AXIS_LETTERS = "xyz"
AXIS_COLORS = {"x": "tab:red", "y": "tab:green", "z": "tab:blue"}
"""Colour of a ring, rod or body axis by its axis letter."""

RING_RADII = (1.45, 1.27, 1.09)
"""Radii of the outer, middle and inner ring (the body is about 1.5 long)."""

ROLES = ("outer", "middle", "inner")

ANGLE_NAMES = ("θ", "φ", "σ")
"""Names of ``angles[0]``, ``angles[1]``, ``angles[2]``, as on the slides' XYZ(θ, φ, σ)."""

LOCK_TOLERANCE = np.radians(0.5)
"""Distance (radians) from a lock angle within which the view says "gimbal lock"."""


def gimbal_frames(angles, seq, extrinsic=False):
    """World frames of the outer, middle and inner ring, and the physical order.

    Parameters
    ----------
    angles : array_like, shape (3,)
        Euler angles in radians, ``angles[n]`` about ``seq[n]``.
    seq : str
        One of the 12 sequences.
    extrinsic : bool, default False
        Angles about the fixed axes; the gimbal then realises the reversed
        intrinsic sequence.

    Returns
    -------
    frames : ndarray, shape (3, 3, 3)
        ``frames[n]`` is :math:`F_n`; ``frames[2]`` is the body's rotation.
    axes : tuple of int
        Axis index (0, 1, 2 for x, y, z) of the outer, middle and inner ring.
    order : tuple of int
        ``order[n]`` is the index into ``angles`` of the angle that drives ring ``n``.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref import euler_to_matrix
    >>> a = np.array([0.3, -0.5, 1.2])
    >>> frames, axes, order = gimbal_frames(a, "xyz")
    >>> axes, order                                       # outer ring x, middle y, inner z
    ((0, 1, 2), (0, 1, 2))
    >>> np.allclose(frames[2], euler_to_matrix(a, "xyz"))  # the inner ring carries the body
    True
    """
    axes = parse_sequence(seq)
    angles = np.asarray(angles, dtype=float)
    if angles.shape != (3,):
        raise ValueError(f"angles must have shape (3,), got {angles.shape}")
    order = (2, 1, 0) if extrinsic else (0, 1, 2)
    if extrinsic:
        axes = axes[::-1]
    frames = np.empty((3, 3, 3))
    F = np.eye(3)
    for n in range(3):
        F = F @ ref.rot_axis(AXIS_LETTERS[axes[n]], angles[order[n]])
        frames[n] = F
    return frames, axes, order


def _ring_planes(axes):
    """For each ring, the two axis indices spanning its plane (its own pivot, then the next)."""
    i, j, k = axes
    return ((i, j), (j, k), (k, 3 - k - j))


def _circle(F, plane, radius, n=97):
    t = np.linspace(0.0, 2 * np.pi, n)
    u, v = F[:, plane[0]], F[:, plane[1]]
    return radius * (np.cos(t)[:, None] * u + np.sin(t)[:, None] * v)


class GimbalView:
    """Gimbal rings, pivot rods and body in a 3D axes, updated in place.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.Axes3D
    seq : str, default "xyz"
        Euler sequence.
    extrinsic : bool, default False
        Angles about the fixed axes.
    angles : array_like, shape (3,)
        Initial angles in radians.

    Attributes
    ----------
    rings, halos, rods : list of Line3D
        One per ring (outer, middle, inner); the halos (around the outer and inner
        pivot rods) are visible at lock.
    lost_axis : Line3D
        The unreachable world direction, visible at lock.
    body : artanim_ref.viz.orientation.OrientedBody
    locked : bool
        Whether the last drawn pose is within :data:`LOCK_TOLERANCE` of lock.
    """

    def __init__(self, ax, seq="xyz", extrinsic=False, angles=(0.0, 0.0, 0.0)):
        self.ax = ax
        self.seq = seq
        self.extrinsic = bool(extrinsic)
        _, self.axes, self.order = gimbal_frames(np.zeros(3), seq, extrinsic)
        setup_axes3d(ax, limit=1.5)
        letters = [AXIS_LETTERS[a] for a in self.axes]
        self.halos, self.rings, self.rods = [], [], []
        for n, letter in enumerate(letters):
            (halo,) = ax.plot([], [], [], color="gold", linewidth=11, alpha=0.55, solid_capstyle="round")
            (ring,) = ax.plot([], [], [], color=AXIS_COLORS[letter], linewidth=4,
                              label=f"{ROLES[n]} ring: {ANGLE_NAMES[self.order[n]]} about {letter}")
            (rod,) = ax.plot([], [], [], color=AXIS_COLORS[letter], linewidth=3.5 - n,
                             linestyle=("-", "-", (0, (4, 3)))[n])
            self.halos.append(halo)
            self.rings.append(ring)
            self.rods.append(rod)
        (self.lost_axis,) = ax.plot([], [], [], color="black", linewidth=2.5, linestyle="--",
                                    label="no rotation possible about this axis")
        self.body = OrientedBody(ax, show_axes=False)
        self.status = ax.text2D(0.02, 0.98, "", transform=ax.transAxes, va="top", fontsize=10)
        ax.legend(loc="lower left", fontsize=8, framealpha=0.8)
        ax.view_init(elev=22, azim=35)
        ax.set_box_aspect((1, 1, 1), zoom=0.9)
        self.locked = False
        self.update(angles)

    def update(self, angles) -> None:
        """Redraw the gimbal for ``angles`` (radians) by changing the artists' data."""
        angles = np.asarray(angles, dtype=float)
        frames, axes, _ = gimbal_frames(angles, self.seq, self.extrinsic)
        self.locked = bool(distance_to_gimbal_lock(angles, self.seq) <= LOCK_TOLERANCE)
        planes = _ring_planes(axes)
        parents = (np.eye(3), frames[0], frames[1])
        rod_lengths = (1.65, RING_RADII[0], RING_RADII[1])
        for n in range(3):
            pts = _circle(frames[n], planes[n], RING_RADII[n])
            self.rings[n].set_data_3d(*pts.T)
            tip = rod_lengths[n] * parents[n][:, axes[n]]
            pivot = np.stack([-tip, tip])
            self.rods[n].set_data_3d(*pivot.T)
            halo_on = self.locked and n != 1
            self.halos[n].set_data_3d(*(pivot.T if halo_on else np.empty((3, 0))))
        if self.locked:
            lost = 1.65 * unreachable_axis(angles, self.seq, self.extrinsic)
            self.lost_axis.set_data_3d([-lost[0], lost[0]], [-lost[1], lost[1]], [-lost[2], lost[2]])
        else:
            self.lost_axis.set_data_3d([], [], [])
        self.body.set_matrix(frames[2])
        self.status.set_text(self.describe(angles))

    def describe(self, angles) -> str:
        """One or two lines: the pose, the rank of the Euler-rate Jacobian, the lock."""
        angles = np.asarray(angles, dtype=float)
        J = euler_rate_jacobian(angles, self.seq, self.extrinsic)
        s = np.linalg.svd(J, compute_uv=False)
        kind = "extrinsic" if self.extrinsic else "intrinsic"
        degrees = ", ".join(f"{d:.0f}°" for d in np.degrees(angles))
        text = f"{kind} {self.seq}({degrees})\nsingular values of J: " + ", ".join(f"{v:.2f}" for v in s)
        if self.locked:
            lost = unreachable_axis(angles, self.seq, self.extrinsic) + 0.0
            outer, inner = ANGLE_NAMES[self.order[0]], ANGLE_NAMES[self.order[2]]
            text += (f"\nGIMBAL LOCK: {outer} and {inner} turn about the same axis;"
                     f"\nno turn about ({lost[0]:.2f}, {lost[1]:.2f}, {lost[2]:.2f}) is possible")
        return text


class GimbalWidget:
    """Three angle sliders (degrees) driving a :class:`GimbalView`.

    Parameters
    ----------
    seq : str, default "xyz"
    extrinsic : bool, default False
    angles_deg : sequence of 3 floats, default (0, 0, 0)
        Initial slider values in degrees.
    figsize : tuple, default (7.5, 7)

    Attributes
    ----------
    sliders : list of ipywidgets.FloatSlider
        ``sliders[n]`` sets ``angles[n]``, in degrees.
    view : GimbalView
    figure : matplotlib.figure.Figure
    widget : ipywidgets.VBox
        What the notebook displays (sliders above the figure).
    """

    def __init__(self, seq="xyz", extrinsic=False, angles_deg=(0.0, 0.0, 0.0), figsize=(7.5, 7.0)):
        import ipywidgets as widgets

        angles_deg = np.asarray(angles_deg, dtype=float)
        if angles_deg.shape != (3,) or not np.all(np.isfinite(angles_deg)):
            raise ValueError(f"angles_deg must be three finite numbers, got {angles_deg!r}")
        self.figure = widget_figure(figsize)
        ax = self.figure.add_subplot(projection="3d")
        self.view = GimbalView(ax, seq, extrinsic, np.radians(angles_deg))
        self.figure.subplots_adjust(left=0, right=1, bottom=0, top=1)
        self.sliders = [
            widgets.FloatSlider(value=float(angles_deg[n]), min=-180.0, max=180.0, step=1.0,
                                description=f"{ANGLE_NAMES[n]} about {seq[n]} (°)", readout_format=".0f",
                                continuous_update=True, style={"description_width": "initial"},
                                layout=widgets.Layout(width="420px"))
            for n in range(3)
        ]
        for slider in self.sliders:
            slider.observe(self._on_change, names="value")
        canvas = self.figure.canvas
        if isinstance(canvas, widgets.DOMWidget):
            view = canvas
        else:
            view = widgets.Output()
            with view:
                from IPython.display import display

                display(self.figure)
        self.widget = widgets.VBox([*self.sliders, view])

    @property
    def angles(self) -> np.ndarray:
        """Current angles in radians, shape (3,)."""
        return np.radians([s.value for s in self.sliders])

    def _on_change(self, change) -> None:
        self.view.update(self.angles)
        self.figure.canvas.draw_idle()

    def _ipython_display_(self):
        from IPython.display import display

        display(self.widget)


def gimbal_widget(seq="xyz", extrinsic=False, angles_deg=(0.0, 0.0, 0.0)) -> GimbalWidget:
    """A gimbal with three angle sliders in degrees; see :class:`GimbalWidget`.

    Examples
    --------
    >>> import contextlib, io
    >>> with contextlib.redirect_stdout(io.StringIO()):   # outside a notebook the figure prints its repr
    ...     w = gimbal_widget("zyx", angles_deg=(10.0, 20.0, 30.0))
    >>> [s.value for s in w.sliders], [(s.min, s.max) for s in w.sliders][0]
    ([10.0, 20.0, 30.0], (-180.0, 180.0))
    """
    return GimbalWidget(seq, extrinsic, angles_deg)


def plot_gimbals(poses_deg, seq="xyz", extrinsic=False, titles=None, figsize=None):
    """Static gimbals side by side, one per pose (angles in degrees).

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig = plot_gimbals([(0, 0, 0), (0, 90, 0)], titles=["rest", "locked"])
    >>> [ax.get_title() for ax in fig.axes]
    ['rest', 'locked']
    >>> plt.close(fig)
    """
    poses = np.radians(np.asarray(poses_deg, dtype=float).reshape(-1, 3))
    figsize = figsize or (5.2 * len(poses), 5.4)
    fig = plt.figure(figsize=figsize)
    for n, angles in enumerate(poses):
        ax = fig.add_subplot(1, len(poses), n + 1, projection="3d")
        GimbalView(ax, seq, extrinsic, angles)
        if titles is not None:
            ax.set_title(titles[n])
    fig.subplots_adjust(left=0, right=1, bottom=0, top=0.92, wspace=0.02)
    return fig
