"""Figures and widgets for procedural animation: the clock and the walking bug.

Everything is 2D: the clock face is the x-y plane seen from +z, and the bug
is seen from above (x forward, y to the left). Each widget draws its figure
once; a slider move only updates the artists in place (``set_data``).

The functions that compute the motion can be swapped, so the notebook can
drive the figures with the student's own ``clock_hand_tips`` or
``bug_leg_angles`` (wrapped by ``student_or_reference``).
"""

from __future__ import annotations

from collections.abc import Callable

import matplotlib.pyplot as plt
import numpy as np

import artanim_ref as ref
from artanim_ref.procedural import BUG_LEG_NAMES, BUG_TRIPODS
from artanim_ref.viz.widgets import FigureWidget, widget_figure

HAND_STYLES = (
    {"color": "tab:red", "linewidth": 1.2, "label": "second"},
    {"color": "0.15", "linewidth": 3.0, "label": "minute"},
    {"color": "tab:blue", "linewidth": 4.5, "label": "hour"},
)
"""Line styles of the second, minute and hour hands."""

TRIPOD_COLORS = ("tab:orange", "tab:purple")
"""Colour of each tripod's legs in the bug figures."""

SHORT_LEG_NAMES = ("L1", "L2", "L3", "R1", "R2", "R3")
"""Leg labels for small figures: left/right, 1 = front to 3 = rear."""


def time_label(seconds: float) -> str:
    """``h:mm:ss`` on a 12-hour dial (12 for 0) for ``seconds`` since 12:00:00.

    Examples
    --------
    >>> time_label(0), time_label(3 * 3600 + 25 * 60 + 40), time_label(13 * 3600 + 5)
    ('12:00:00', '3:25:40', '1:00:05')
    """
    s = int(np.floor(seconds)) % 43200
    h, rest = divmod(s, 3600)
    return f"{h or 12}:{rest // 60:02d}:{rest % 60:02d}"


# --------------------------------------------------------------------------- the clock


class ClockView:
    """A clock face on a 2D axes whose hands follow ``tips_fn(seconds, lengths)``.

    Parameters
    ----------
    ax : matplotlib Axes
    tips_fn : callable, optional
        ``tips_fn(seconds, lengths) -> (3, 2)``; default :func:`artanim_ref.clock_hand_tips`.
    lengths : array_like, shape (3,)
        Second, minute and hour hand lengths.
    numerals : bool
        Write 12, 3, 6 and 9 on the dial.
    """

    def __init__(self, ax, tips_fn: Callable | None = None, lengths=ref.CLOCK_HAND_LENGTHS, numerals: bool = True):
        self.ax = ax
        self.tips_fn = tips_fn or ref.clock_hand_tips
        self.lengths = np.asarray(lengths, dtype=float)
        a = np.linspace(0, 2 * np.pi, 121)
        ax.plot(np.cos(a), np.sin(a), color="0.3", linewidth=1.5)
        k = np.arange(12) * np.pi / 6
        ticks = np.full((12, 3, 2), np.nan)
        ticks[:, 0] = 0.88 * np.stack([np.sin(k), np.cos(k)], -1)
        ticks[:, 1] = 1.0 * np.stack([np.sin(k), np.cos(k)], -1)
        ax.plot(*ticks.reshape(-1, 2).T, color="0.3", linewidth=1.5)
        if numerals:
            for n, (x, y) in zip((12, 3, 6, 9), ((0, 0.74), (0.74, 0), (0, -0.74), (-0.74, 0)), strict=True):
                ax.text(x, y, str(n), ha="center", va="center", fontsize=9, color="0.3")
        self.hands = [ax.plot([0, 0], [0, 0], solid_capstyle="round", **style)[0] for style in HAND_STYLES]
        ax.plot([0], [0], "o", color="0.15", markersize=4)
        ax.set_xlim(-1.1, 1.1)
        ax.set_ylim(-1.1, 1.1)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        for spine in ax.spines.values():
            spine.set_visible(False)

    def update(self, seconds: float) -> np.ndarray:
        """Move the hands to time ``seconds``; returns their tips ``(3, 2)``."""
        tips = np.asarray(self.tips_fn(float(seconds), self.lengths), dtype=float).reshape(3, 2)
        for line, tip in zip(self.hands, tips, strict=True):
            line.set_data([0.0, tip[0]], [0.0, tip[1]])
        return tips


def plot_clocks(times, tips_fn: Callable | None = None, titles=None, figsize=None):
    """One small clock per time (seconds since 12:00:00); returns the figure.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig = plot_clocks([0, 3 * 3600])
    >>> [ax.get_title() for ax in fig.axes]
    ['12:00:00', '3:00:00']
    >>> second, minute, hour = (line.get_xydata()[-1] for line in fig.axes[1].lines[2:5])
    >>> bool(hour[0] > 0 and abs(hour[1]) < 1e-12 and minute[1] > 0)   # 3:00: hour hand at 3, minute at 12
    True
    >>> plt.close(fig)
    """
    times = np.atleast_1d(np.asarray(times, dtype=float))
    n = times.size
    fig, axes = plt.subplots(1, n, figsize=figsize or (2.2 * n, 2.5))
    for k, (ax, s) in enumerate(zip(np.atleast_1d(axes), times, strict=True)):
        ClockView(ax, tips_fn).update(s)
        ax.set_title(titles[k] if titles is not None else time_label(s), fontsize=10)
    fig.tight_layout()
    return fig


def plot_slide_clock_check(seconds: float, figsize=(6.4, 3.2)):
    """The slide's angles taken literally next to the corrected ones, at one time.

    Left: :math:`\\theta = +2\\pi s/60, \\dots` applied as ``rot_z`` to hands that
    start along :math:`+x` (the default of ``rot_z``), which turns them
    counterclockwise from 3 o'clock. Right: :func:`artanim_ref.clock_hand_tips`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig = plot_slide_clock_check(15.0)
    >>> literal, corrected = (ax.lines[2].get_xydata()[-1] for ax in fig.axes)   # the second hands at 15 s
    >>> bool(literal[1] > 0 and abs(literal[0]) < 1e-12)     # the slide's: a quarter turn counterclockwise from 3
    True
    >>> bool(corrected[0] > 0 and abs(corrected[1]) < 1e-12)  # a clock's: a quarter turn clockwise from 12
    True
    >>> plt.close(fig)
    """
    lengths = ref.CLOCK_HAND_LENGTHS

    def literal(s, lengths):
        theta = -ref.clock_angles(s)          # the slide's 2πs/60, 2πm/60, 2πh/12: no minus sign
        return lengths[:, None] * ref.rot_z(theta)[:, :2, 0]   # and measured from +x

    fig, (a0, a1) = plt.subplots(1, 2, figsize=figsize)
    ClockView(a0, literal, lengths).update(seconds)
    ClockView(a1, None, lengths).update(seconds)
    a0.set_title("slide, taken literally\n(+θ about z, from +x)", fontsize=9)
    a1.set_title("corrected: −θ about z, from +y\n(clock_hand_tips)", fontsize=9)
    fig.suptitle(f"the time is {time_label(seconds)}", fontsize=10)
    fig.tight_layout()
    return fig


class ClockWidget(FigureWidget):
    """A time slider (seconds since 12:00:00) driving a clock face.

    Parameters
    ----------
    tips_fn : callable, optional
        ``tips_fn(seconds, lengths)``; the notebook passes ``student_or_reference(clock_hand_tips)``.
    seconds : float
        Initial time.
    step : float
        Slider step in seconds.
    figsize : tuple

    Attributes
    ----------
    fig, view (ClockView), slider, widget
    """

    def __init__(self, tips_fn: Callable | None = None, seconds: float = 3 * 3600 + 25 * 60 + 40,
                 step: float = 5.0, figsize=(3.2, 3.4)):
        import ipywidgets as widgets

        self.fig = widget_figure(figsize)
        ax = self.fig.add_axes((0.02, 0.02, 0.96, 0.88))
        self.view = ClockView(ax, tips_fn)
        self.title = ax.set_title("", fontsize=11)
        self.slider = widgets.FloatSlider(value=seconds, min=0, max=12 * 3600, step=step, description="s (seconds)",
                                          readout_format=".0f", continuous_update=True,
                                          style={"description_width": "initial"},
                                          layout=widgets.Layout(width="520px"))
        self.slider.observe(self._on_change, names="value")
        self._widget = None
        self.update()

    def update(self) -> None:
        s = self.slider.value
        self.view.update(s)
        self.title.set_text(f"{time_label(s)}   (s = {s:.0f})")
        self.fig.canvas.draw_idle()


def clock_widget(tips_fn: Callable | None = None, **kwargs) -> ClockWidget:
    """Build the clock widget; see :class:`ClockWidget`.

    Examples
    --------
    >>> w = clock_widget()
    >>> w.slider.min, w.slider.max                         # twelve hours of seconds
    (0.0, 43200.0)
    """
    return ClockWidget(tips_fn, **kwargs)


# --------------------------------------------------------------------------- the bug


def _body_outline(n: int = 40) -> np.ndarray:
    """An ellipse around the hips in the body frame (x forward), shape (n, 2)."""
    a = np.linspace(0, 2 * np.pi, n)
    return np.stack([0.62 * np.cos(a), 0.22 * np.sin(a)], -1)


def bug_stride(**gait) -> float:
    """How far the stance feet sweep back relative to the body in one half cycle (the middle legs).

    Moving the body forward by twice this per cycle keeps the planted feet
    roughly still on the ground.

    Examples
    --------
    >>> bool(bug_stride() > 0), bool(bug_stride(amplitude=0.0) == 0.0)   # no swing, no stride
    (True, True)
    """
    _, legs = ref.bug_pose(np.array([0.0, np.pi - 1e-9]), **gait)
    return float(legs[0, 4, 2, 0] - legs[1, 4, 2, 0])


class BugView:
    """The bug seen from above: body, six two-segment legs, feet on the ground filled.

    Legs are coloured by tripod; a foot in stance is a filled dot, a foot in the air a ring.
    """

    def __init__(self, ax, legend: bool = True):
        self.ax = ax
        self._outline = _body_outline()
        (self.body,) = ax.plot([], [], color="0.25", linewidth=2)
        self.legs = []
        for t, tripod in enumerate(BUG_TRIPODS):
            (line,) = ax.plot([], [], color=TRIPOD_COLORS[t], linewidth=2.2,
                              label=f"tripod {', '.join(BUG_LEG_NAMES[i] for i in tripod)}")
            self.legs.append((list(tripod), line))
        (self.planted,) = ax.plot([], [], "o", color="k", markersize=7, label="foot on the ground")
        (self.lifted,) = ax.plot([], [], "o", markerfacecolor="white", markeredgecolor="k", markersize=7,
                                 label="foot in the air")
        (self.head,) = ax.plot([], [], ">", color="0.25", markersize=8)
        ax.set_aspect("equal")
        if legend:
            ax.legend(loc="upper left", fontsize=7, ncol=2, framealpha=0.9)

    def update(self, body, legs, stance) -> None:
        """Draw one pose: ``body`` (3,), ``legs`` (6, 3, 3) from ``bug_pose``, ``stance`` (6,) bool."""
        body, legs, stance = np.asarray(body), np.asarray(legs), np.asarray(stance, dtype=bool)
        ring = self._outline + body[:2]
        self.body.set_data(ring[:, 0], ring[:, 1])
        self.head.set_data([body[0] + 0.66], [body[1]])
        for idx, line in self.legs:
            pts = np.full((len(idx), 4, 2), np.nan)
            pts[:, :3] = legs[idx, :, :2]
            line.set_data(*pts.reshape(-1, 2).T)
        feet = legs[:, 2, :2]
        self.planted.set_data(*feet[stance].T)
        self.lifted.set_data(*feet[~stance].T)


def plot_gait_diagram(stance_fn: Callable | None = None, ax=None, n: int = 360, cycles: float = 1.0,
                      short_names: bool = False):
    """Which legs are on the ground over the walk phase: one bar per leg, dark = stance.

    Parameters
    ----------
    stance_fn : callable, optional
        ``stance_fn(phase) -> (..., 6) bool``; default :func:`artanim_ref.bug_stance`.
    ax : matplotlib Axes, optional
    n : int
        Samples per cycle.
    cycles : float
        How many cycles to show.
    short_names : bool
        Label the legs L1-L3, R1-R3 (front to rear) instead of by their full names.

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> ax = plot_gait_diagram(short_names=True)
    >>> sorted(label.get_text() for label in ax.get_yticklabels())
    ['L1', 'L2', 'L3', 'R1', 'R2', 'R3']
    >>> plt.close(ax.figure)
    """
    stance_fn = stance_fn or ref.bug_stance
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 2.4))
    phase = np.linspace(0, 2 * np.pi * cycles, int(n * cycles) + 1)
    on = np.asarray(stance_fn(phase), dtype=bool)
    color = {i: TRIPOD_COLORS[t] for t, tripod in enumerate(BUG_TRIPODS) for i in tripod}
    deg = np.degrees(phase)
    for i in range(6):
        edges = np.flatnonzero(np.diff(np.concatenate([[False], on[:, i], [False]]).astype(int)))
        runs = [(deg[a], deg[min(b, deg.size - 1)] - deg[a]) for a, b in zip(edges[::2], edges[1::2], strict=True)]
        ax.broken_barh(runs, (5 - i - 0.35, 0.7), color=color[i], linewidth=0)
    ax.set_yticks(range(6))
    names = SHORT_LEG_NAMES if short_names else BUG_LEG_NAMES
    ax.set_yticklabels([names[i] for i in range(5, -1, -1)], fontsize=8)
    ax.set_xticks(np.arange(0, deg[-1] + 1, 90 if cycles <= 1 else 180))
    ax.set_xlim(0, deg[-1])
    ax.set_ylim(-0.6, 5.6)
    ax.set_xlabel("walk phase φ (degrees)")
    ax.set_title("gait diagram: bars = foot on the ground", fontsize=10)
    return ax


class BugWidget(FigureWidget):
    """A walk-phase slider (degrees) driving the bug (top view) and a cursor on its gait diagram.

    Parameters
    ----------
    angles_fn : callable, optional
        ``angles_fn(phase) -> (6, 2)``; default :func:`artanim_ref.bug_leg_angles`. The
        notebook passes ``student_or_reference(bug_leg_angles)``.
    walk : bool
        Move the body forward with the phase (so the planted feet stay nearly still);
        otherwise the body stays at the origin (a treadmill).
    cycles : int
        Slider range in walk cycles.
    figsize : tuple

    Attributes
    ----------
    fig, view (BugView), cursor (gait diagram line), slider, widget
    """

    def __init__(self, angles_fn: Callable | None = None, walk: bool = True, cycles: int = 2,
                 figsize=(7.0, 4.6)):
        import ipywidgets as widgets

        self.angles_fn = angles_fn or ref.bug_leg_angles
        self.speed = 2 * bug_stride() / (2 * np.pi) if walk else 0.0   # body travel per radian of phase
        self.fig = widget_figure(figsize)
        ax = self.fig.add_axes((0.02, 0.36, 0.96, 0.58))
        self.view = BugView(ax, legend=False)   # text is the slow part of a redraw
        reach = 1.6
        ax.set_xlim(-reach, reach + self.speed * 2 * np.pi * cycles)
        ax.set_ylim(-1.45, 1.7)
        ax.set_xticks([])
        ax.set_yticks([])
        self.title = ax.set_title("", fontsize=10)
        axg = self.fig.add_axes((0.08, 0.1, 0.88, 0.2))
        plot_gait_diagram(ax=axg, cycles=cycles, short_names=True)
        axg.set_title("")
        axg.xaxis.label.set_fontsize(8)
        axg.tick_params(labelsize=7)
        (self.cursor,) = axg.plot([0, 0], [-0.6, 5.6], color="k", linewidth=1.5)
        self.slider = widgets.FloatSlider(value=0.0, min=0, max=360 * cycles, step=5, description="walk phase φ°",
                                          readout_format=".0f", continuous_update=True,
                                          style={"description_width": "initial"},
                                          layout=widgets.Layout(width="520px"))
        self.slider.observe(self._on_change, names="value")
        self._widget = None
        self.update()

    def update(self) -> None:
        deg = self.slider.value
        phase = np.radians(deg)
        angles = np.asarray(self.angles_fn(phase), dtype=float).reshape(6, 2)
        body, legs = ref.bug_pose(phase, [self.speed * phase, 0.0, 0.0], angles=angles)
        on = ref.bug_stance(phase)
        self.view.update(body, legs, on)
        self.cursor.set_xdata([deg, deg])
        planted = " ".join(SHORT_LEG_NAMES[i] for i in np.flatnonzero(on))
        self.title.set_text(f"φ = {deg:.0f}°, on the ground: {planted}")
        self.fig.canvas.draw_idle()


def bug_widget(angles_fn: Callable | None = None, **kwargs) -> BugWidget:
    """Build the walking-bug widget; see :class:`BugWidget`.

    Examples
    --------
    >>> w = bug_widget(cycles=2)
    >>> w.slider.max                                       # two walk cycles, degrees of phase
    720.0
    """
    return BugWidget(angles_fn, **kwargs)


def plot_hand_turns(seconds, angles):
    """Clockwise turns of the minute and hour hands against time (hours).

    Parameters
    ----------
    seconds : array_like, shape (n,)
    angles : array_like, shape (n, 3)
        ``clock_angles(seconds)``: second, minute, hour.

    Returns
    -------
    matplotlib Figure

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import clock_angles
    >>> seconds = np.linspace(0, 12 * 3600, 145)
    >>> fig = plot_hand_turns(seconds, clock_angles(seconds))
    >>> [(line.get_label(), round(float(line.get_ydata()[-1]), 9)) for line in fig.axes[0].lines]   # after 12 h
    [('minute hand', 12.0), ('hour hand', 1.0)]
    >>> plt.close(fig)
    """
    s, a = np.asarray(seconds, dtype=float), np.asarray(angles, dtype=float)
    fig, ax = plt.subplots(figsize=(6.5, 2.8))
    for k, name in ((1, "minute"), (2, "hour")):
        style = {key: v for key, v in HAND_STYLES[k].items() if key != "label"}
        ax.plot(s / 3600, -a[:, k] / (2 * np.pi), label=f"{name} hand", **style)
    ax.set_xlabel("time since 12:00 (hours)")
    ax.set_ylabel("clockwise turns")
    ax.legend(fontsize=8)
    ax.set_title("the minute hand turns 12 times per turn of the hour hand", fontsize=10)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def plot_gait_and_swing(angles_fn: Callable | None = None, cycles: float = 2.0, legs=(0, 3)):
    """The gait diagram over ``cycles`` and, below it, the swing ψ = -σ(θ1 - γ) and knee |θ2| of ``legs``.

    Parameters
    ----------
    angles_fn : callable, optional
        ``angles_fn(phase) -> (..., 6, 2)``; :func:`~artanim_ref.bug_leg_angles` by default.

    Returns
    -------
    matplotlib Figure

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> fig = plot_gait_and_swing(cycles=2.0)
    >>> gait, angles = fig.axes
    >>> [line.get_label() for line in angles.lines]
    ['left front: swing ψ', 'left front: knee |θ2|', 'right front: swing ψ', 'right front: knee |θ2|']
    >>> phase, swing = angles.lines[0].get_xdata(), angles.lines[0].get_ydata()
    >>> float(phase[360]), bool(np.isclose(swing[0], swing[360]))   # one cycle later: the same swing
    (360.0, True)
    >>> plt.close(fig)
    """
    angles_fn = ref.bug_leg_angles if angles_fn is None else angles_fn
    phi = np.linspace(0, cycles * 2 * np.pi, int(360 * cycles) + 1)
    A = np.asarray(angles_fn(phi))
    fig, (a0, a1) = plt.subplots(2, 1, figsize=(7, 4.6), sharex=True)
    plot_gait_diagram(ax=a0, cycles=cycles)
    a0.set_xlabel("")
    for i, color in zip(legs, ("tab:orange", "tab:purple", "tab:green")[: len(legs)], strict=True):
        psi = -ref.BUG_SIDE[i] * (A[:, i, 0] - ref.BUG_REST_YAW[i])          # foot forward
        a1.plot(np.degrees(phi), np.degrees(psi), color=color, lw=2, label=f"{BUG_LEG_NAMES[i]}: swing ψ")
        a1.plot(np.degrees(phi), np.degrees(np.abs(A[:, i, 1])), ":", color=color,
                label=f"{BUG_LEG_NAMES[i]}: knee |θ2|")
    a1.set_xlabel("walk phase φ (degrees)")
    a1.set_ylabel("degrees")
    a1.grid(alpha=0.3)
    a1.legend(fontsize=7, ncol=2, loc="upper right")
    a1.set_ylim(-30, 95)
    fig.tight_layout()
    return fig


def plot_hour_hand_mistakes(hours_only_angles: Callable, hours_only_tips: Callable, ccw_tips: Callable):
    """The hour hand from whole hours against the fractional one over 4 h, and three clocks at 2:30.

    Parameters
    ----------
    hours_only_angles : callable
        ``seconds -> (..., 3)`` angles with the hour hand from whole hours.
    hours_only_tips, ccw_tips : callable
        ``(seconds, lengths) -> (..., 3, 2)`` tips of the two wrong clocks.

    Returns
    -------
    (Figure, Figure)

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> import artanim_ref as ref
    >>> def whole_hours(s):
    ...     a = np.array(ref.clock_angles(s))
    ...     a[..., 2] = -2 * np.pi * np.floor(np.asarray(s) / 3600) / 12
    ...     return a
    >>> def whole_hour_tips(s, lengths):
    ...     a = whole_hours(s)
    ...     return np.stack([-np.asarray(lengths) * np.sin(a), np.asarray(lengths) * np.cos(a)], axis=-1)
    >>> mirrored = lambda s, lengths: ref.clock_hand_tips(s, lengths) * [-1.0, 1.0]
    >>> fig, clocks = plot_hour_hand_mistakes(whole_hours, whole_hour_tips, mirrored)
    >>> hour = fig.axes[0].lines
    >>> float(hour[0].get_xdata()[300]), [round(float(line.get_ydata()[300]), 9) for line in hour]   # 2:30
    (2.5, [75.0, 60.0])
    >>> [ax.get_title() for ax in clocks.axes]
    ['2:30, right', 'whole hours', 'counterclockwise']
    >>> plt.close(fig)
    >>> plt.close(clocks)
    """
    s = np.linspace(0, 4 * 3600, 481)
    fig, ax = plt.subplots(figsize=(6, 2.8))
    ax.plot(s / 3600, -np.degrees(ref.clock_angles(s)[:, 2]), color="tab:blue", lw=2.5, label="h = s / 3600")
    ax.plot(s / 3600, -np.degrees(np.asarray(hours_only_angles(s))[:, 2]), "--", color="tab:red", lw=2,
            label="whole hours")
    ax.set_xlabel("time since 12:00 (hours)")
    ax.set_ylabel("hour hand, degrees clockwise")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    clocks, axes = plt.subplots(1, 3, figsize=(7, 2.6))
    for a, fn, title in ((axes[0], None, "2:30, right"), (axes[1], hours_only_tips, "whole hours"),
                         (axes[2], ccw_tips, "counterclockwise")):
        ClockView(a, fn).update(ref.clock_seconds(2, 30))
        a.set_title(title, fontsize=10)
    clocks.tight_layout()
    return fig, clocks


def plot_leg_mistake(right, wrong, name: str, segment2_start=None):
    """One leg drawn right (blue) and with a mistake (red, dashed), seen from above.

    Parameters
    ----------
    right, wrong : array_like, shape (3, 3)
        Hip, knee and foot (:func:`~artanim_ref.bug_leg_points`, or a wrong variant).
    name : str
        The mistake, for the legend and title.
    segment2_start : array_like, shape (3,), optional
        Where the wrong stack starts segment 2, when that is not the knee (it is then drawn detached).

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import bug_leg_points
    >>> ax = plot_leg_mistake(bug_leg_points(0.0, 0.0, (1.0, 2.0)), [[0, 0, 0], [1, 0, 0], [1, 2, 0]], "knee at 90°")
    >>> ax.get_title(), [line.get_label() for line in ax.lines[:2]]
    ('knee at 90°', ['right', 'knee at 90°'])
    >>> ax.lines[0].get_xydata()                  # the right leg, straight: hip, knee at L1, foot at L1 + L2
    array([[0., 0.],
           [1., 0.],
           [3., 0.]])
    >>> plt.close(ax.figure)
    """
    right, wrong = np.asarray(right, dtype=float), np.asarray(wrong, dtype=float)
    start2 = wrong[1] if segment2_start is None else np.asarray(segment2_start, dtype=float)
    fig, ax = plt.subplots(figsize=(3.8, 3.2))
    ax.plot(*right[:, :2].T, "o-", lw=3, color="tab:blue", label="right")
    ax.plot(*wrong[:2, :2].T, "o--", lw=2, color="tab:red", label=name)
    ax.plot(*np.stack([start2, wrong[2]])[:, :2].T, "o--", lw=2, color="tab:red")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(name, fontsize=10)
    fig.tight_layout()
    return ax


def plot_leg_poses(points_fn: Callable, lengths, poses_deg=((0, 0), (30, -45), (60, -90), (90, 45))):
    """A few poses of one leg, ``points_fn(θ1, θ2, lengths) -> (3, 3)``, angles given in degrees.

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import bug_leg_points
    >>> ax = plot_leg_poses(bug_leg_points, (1.0, 2.0))
    >>> [line.get_label() for line in ax.lines]
    ['θ1 = 0°, θ2 = 0°', 'θ1 = 30°, θ2 = -45°', 'θ1 = 60°, θ2 = -90°', 'θ1 = 90°, θ2 = 45°']
    >>> np.round(ax.lines[2].get_xydata(), 6)     # knee at (cos 60°, sin 60°); foot 2 further along -30°
    array([[ 0.      ,  0.      ],
           [ 0.5     ,  0.866025],
           [ 2.232051, -0.133975]])
    >>> plt.close(ax.figure)
    """
    fig, ax = plt.subplots(figsize=(6, 3.2))
    for t1, t2 in np.radians(np.asarray(poses_deg, dtype=float)):
        pts = np.asarray(points_fn(t1, t2, lengths))
        ax.plot(*pts[:, :2].T, "o-", lw=2.5, label=f"θ1 = {np.degrees(t1):.0f}°, θ2 = {np.degrees(t2):.0f}°")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1))
    ax.set_title("draw_bug_leg(θ1, θ2)", fontsize=10)
    fig.tight_layout()
    return ax
