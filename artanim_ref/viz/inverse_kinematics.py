"""Figures for notebook 07: the reachable annulus, both elbow solutions, the wheel widget.

:class:`WheelArmWidget` is the slides' "hard example" live: a slider turns a
star-shaped wheel (degrees), a pin on one of its points moves, a slotted bar
pivoted at ``pivot`` keeps pointing at it and a two-link arm keeps its tip on
it with inverse kinematics. The figure is drawn once; a slider move only
moves its lines.
"""

from __future__ import annotations

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Wedge

from artanim_ref.inverse_kinematics import (
    arm_angle_on_wheel,
    dls_ik,
    is_reachable,
    planar_jacobian,
    reach_annulus,
    two_link_ik,
    wheel_pin,
)
from artanim_ref.skeletons import planar_fk
from artanim_ref.viz.widgets import widget_figure

UP_COLOR, DOWN_COLOR, TARGET_COLOR, FAIL_COLOR = "tab:blue", "tab:orange", "tab:red", "tab:gray"


def draw_chain(ax, points, **style):
    """A planar chain as one ``o-`` line through its joints; returns the Line2D (``set_data`` moves it).

    Parameters
    ----------
    ax : matplotlib Axes
    points : array_like, shape (n + 1, 2)
        Joint positions, e.g. from :func:`~artanim_ref.planar_fk`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import planar_fk
    >>> fig, ax = plt.subplots()
    >>> line = draw_chain(ax, planar_fk([1.0, 1.0], [0.0, 1.5707963267948966]))
    >>> line.get_xydata().round(12) + 0.0                 # base, elbow, tip
    array([[0., 0.],
           [1., 0.],
           [1., 1.]])
    >>> plt.close(fig)
    """
    P = np.asarray(points, dtype=float)
    style = {"marker": "o", "lw": 3, "ms": 5, **style}
    (line,) = ax.plot(P[:, 0], P[:, 1], **style)
    return line


def draw_reach_annulus(ax, lengths, base=(0.0, 0.0), **style):
    """Shade the ring :math:`r_{\\min} \\le |\\mathbf{t} - \\mathbf{b}| \\le r_{\\max}` the tip can reach.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> ring = draw_reach_annulus(ax, [1.0, 0.5])
    >>> ring.r, ring.width                                # outer radius 1 + 0.5, ring from 0.5 to 1.5
    (1.5, 1.0)
    >>> plt.close(fig)
    """
    r_min, r_max = reach_annulus(lengths)
    style = {"color": "tab:green", "alpha": 0.12, "lw": 0, **style}
    patch = Wedge(tuple(np.asarray(base, dtype=float)), r_max, 0, 360, width=r_max - r_min, **style)
    ax.add_patch(patch)
    return patch


def plot_two_link_solutions(l1, l2, target, ax=None, solver=two_link_ik, title=None):
    """Both elbow solutions for ``target``, over the reachable annulus.

    Parameters
    ----------
    l1, l2 : float
    target : array_like, shape (2,)
    ax : matplotlib Axes, optional
    solver : callable
        ``solver(l1, l2, target, elbow)``; :func:`~artanim_ref.two_link_ik` by default.

    Returns
    -------
    matplotlib Axes

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> ax = plot_two_link_solutions(1.0, 1.0, [1.0, 1.0])
    >>> tips = [line.get_xydata()[-1] for line in ax.lines if len(line.get_xydata()) == 3]
    >>> all(abs(tip[0] - 1.0) < 1e-9 and abs(tip[1] - 1.0) < 1e-9 for tip in tips), len(tips)   # both elbows reach
    (True, 2)
    >>> plt.close(ax.figure)
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(4.5, 4.5))
    t = np.asarray(target, dtype=float)
    draw_reach_annulus(ax, [l1, l2], label="reachable")
    for elbow, color in (("up", UP_COLOR), ("down", DOWN_COLOR)):
        P = planar_fk([l1, l2], solver(l1, l2, t, elbow))
        draw_chain(ax, P, color=color, label=f'elbow "{elbow}"')
    ax.plot(*t, "*", ms=14, color=TARGET_COLOR, label="target")
    reach = max(l1 + l2, float(np.linalg.norm(t)))
    ax.set_xlim(-1.1 * reach, 1.1 * reach)
    ax.set_ylim(-1.1 * reach, 1.1 * reach)
    ax.set_aspect("equal")
    ax.legend(loc="lower left", fontsize=8)
    reachable = bool(is_reachable([l1, l2], t))
    ax.set_title(title or f"l1 = {l1:g}, l2 = {l2:g}, target {np.round(t, 2).tolist()}"
                 + ("" if reachable else " (out of reach)"), fontsize=10)
    return ax


def boundary_phases(base, center, radius, r) -> np.ndarray:
    """Wheel phases at which the pin is exactly ``r`` from ``base`` (0, 1 or 2 of them, radians).

    :math:`|\\mathbf{c} - \\mathbf{b} + \\rho(\\cos\\varphi, \\sin\\varphi)|^2 = r^2` is
    :math:`\\mathbf{d}\\cdot(\\cos\\varphi, \\sin\\varphi) = (r^2 - |\\mathbf{d}|^2 - \\rho^2)/(2\\rho)`
    with :math:`\\mathbf{d} = \\mathbf{c} - \\mathbf{b}`.

    Examples
    --------
    >>> import numpy as np
    >>> np.round(boundary_phases((0, 0), (2, 0), 1.0, 2.0), 6)   # 4 + 4 cos φ + 1 = 4: cos φ = -1/4
    array([-1.823477,  1.823477])
    >>> boundary_phases((0, 0), (2, 0), 1.0, 3.0), boundary_phases((0, 0), (2, 0), 1.0, 0.5)   # once; none
    (array([0.]), array([], dtype=float64))
    """
    d = np.asarray(center, dtype=float) - np.asarray(base, dtype=float)
    c = (r * r - d @ d - radius * radius) / (2.0 * radius * np.linalg.norm(d))
    if abs(c) > 1:
        return np.array([])
    towards = np.arctan2(d[1], d[0])
    return np.unique(np.angle(np.exp(1j * (towards + np.array([-1.0, 1.0]) * np.arccos(c)))))


def plot_wheel_reach(l1, l2, center, radius, base=(0.0, 0.0), solver=two_link_ik, samples: int = 361):
    """Over a whole turn of the wheel: the pin's distance against the annulus, and both shoulder angles.

    The phases where the pin crosses the annulus's rims (:func:`boundary_phases`) are added to the
    samples, so the two elbow curves are drawn up to the point where they meet.

    Returns
    -------
    matplotlib Figure

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> fig = plot_wheel_reach(1.0, 1.0, center=(1.5, 0.0), radius=1.0)
    >>> distance, shoulder = fig.axes
    >>> [line.get_label() for line in shoulder.lines]
    ['θ1, elbow "up"', 'θ1, elbow "down"', 'boundary: one solution']
    >>> np.round(shoulder.lines[2].get_xdata(), 4)       # |w| = 2 where 3.25 + 3 cos φ = 4: cos φ = 1/4
    array([-75.5225,  75.5225])
    >>> plt.close(fig)
    """
    r_min, r_max = reach_annulus([l1, l2])
    edges = np.concatenate([boundary_phases(base, center, radius, r) for r in (r_min, r_max) if r > 0])
    phi = np.union1d(np.radians(np.linspace(-180, 180, samples)), edges)
    offset = wheel_pin(center, radius, phi) - np.asarray(base, dtype=float)
    ok = is_reachable([l1, l2], offset, tol=1e-9)
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(9.5, 3.4))
    a0.plot(np.degrees(phi), np.linalg.norm(offset, axis=-1), "k")
    a0.axhspan(r_min, r_max, color="tab:green", alpha=0.15, label="reachable")
    top = 1.2 * max(r_max, float(np.linalg.norm(offset, axis=-1).max()))
    a0.fill_between(np.degrees(phi), 0, top, where=~ok, color="tab:red", alpha=0.1, label="no solution")
    a0.set(xlabel="φ (°)", ylabel="|w − b|", ylim=(0, top), title="distance from the base to the pin")
    a0.legend(fontsize=8)
    for elbow, color in (("up", UP_COLOR), ("down", DOWN_COLOR)):
        theta1 = np.asarray(solver(l1, l2, offset, elbow))[:, 0]
        a1.plot(np.degrees(phi), np.where(ok, np.degrees(theta1), np.nan), color=color, label=f'θ1, elbow "{elbow}"')
    a1.plot(np.degrees(edges), np.degrees(np.asarray(solver(l1, l2, wheel_pin(center, radius, edges)
                                                             - np.asarray(base, dtype=float), "up"))[:, 0]),
            "ko", ms=4, label="boundary: one solution")
    a1.set(xlabel="φ (°)", ylabel="shoulder angle (°)", title="the two solutions meet on the boundary")
    a1.legend(fontsize=8)
    fig.tight_layout()
    return fig


def plot_loop_closure(lengths, fk_only, closed, anchor, frames, shown=(0, 15, 45)):
    """Frozen-arm FK against IK every frame: a few poses of each, and the loop-closure error over time.

    Parameters
    ----------
    lengths : array_like, shape (n,)
    fk_only, closed : array_like, shape (frames, n)
        The poses with the last joints frozen, and re-solved (``close_chain``).
    anchor : array_like, shape (2,)
    frames : array_like, shape (frames,)
        Times, for the x axis.

    Returns
    -------
    matplotlib Figure

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> frozen, solved = np.zeros((4, 2)), np.tile([0.0, np.pi / 2], (4, 1))   # hand at (2, 0); at (1, 1)
    >>> fig = plot_loop_closure([1.0, 1.0], frozen, solved, anchor=(1.0, 1.0), frames=np.arange(4), shown=(0,))
    >>> poses, error = fig.axes
    >>> [line.get_label() for line in error.lines]
    ['FK only', 'IK every frame']
    >>> np.round(error.lines[0].get_ydata(), 6), np.round(error.lines[1].get_ydata(), 12) + 0.0   # √2, then 0
    (array([1.414214, 1.414214, 1.414214, 1.414214]), array([0., 0., 0., 0.]))
    >>> plt.close(fig)
    """
    anchor = np.asarray(anchor, dtype=float)
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(9.5, 3.8))
    for k in shown:
        draw_chain(a0, planar_fk(lengths, fk_only[k]), color="tab:red", alpha=0.35, lw=2)
        draw_chain(a0, planar_fk(lengths, closed[k]), color="tab:blue", alpha=0.6, lw=2)
    a0.plot(*anchor, "k*", ms=12)
    a0.set(aspect="equal", title="red: FK with frozen arm, blue: IK every frame")
    for poses, color, label in ((fk_only, "r", "FK only"), (closed, "b", "IK every frame")):
        a1.plot(frames, np.linalg.norm(anchor - planar_fk(lengths, poses)[..., -1, :], axis=-1), color, label=label)
    a1.set(xlabel="time", ylabel="|a − p_hand|", title="loop-closure error")
    a1.legend()
    fig.tight_layout()
    return fig


def plot_convergence(steps: dict, lengths, start, target, iterations: int = 40):
    """Distance to the target per iteration, and the final poses, for several one-iteration solvers.

    Parameters
    ----------
    steps : dict
        ``{label: step}`` with ``step(angles) -> angles`` one iteration of a solver.
    lengths, start, target : array_like
        The chain, its initial pose ``(n,)`` and the target ``(2,)``.

    Returns
    -------
    matplotlib Figure

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import dls_ik
    >>> step = lambda a: dls_ik([1.0, 1.0], a, (1.0, 1.0), iterations=1)
    >>> fig = plot_convergence({"DLS": step}, [1.0, 1.0], [0.0, np.pi / 4], (1.0, 1.0), iterations=20)
    >>> error = fig.axes[0].lines[0].get_ydata()
    >>> len(error), round(float(error[0]), 6), round(float(np.sqrt(2 - np.sqrt(2))), 6)   # tip (1 + 1/√2, 1/√2)
    (20, 0.765367, 0.765367)
    >>> bool(error[-1] < 1e-6)
    True
    >>> plt.close(fig)
    """
    target = np.asarray(target, dtype=float)
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(9.5, 3.6))
    for label, step in steps.items():
        a, err = np.array(start, dtype=float), []
        for _ in range(iterations):
            err.append(np.linalg.norm(target - planar_fk(lengths, a)[-1]))
            a = step(a)
        a0.semilogy(np.maximum(err, 1e-16), label=label)
        draw_chain(a1, planar_fk(lengths, a), label=label, lw=2)
    draw_chain(a1, planar_fk(lengths, start), color="0.7", lw=1.5, label="start")
    a1.plot(*target, "r*", ms=12)
    a0.set(xlabel="iteration", ylabel="|t − p_tip|", title="convergence")
    a0.legend(fontsize=8)
    a1.set(aspect="equal", title="final poses")
    a1.legend(fontsize=8)
    fig.tight_layout()
    return fig


def joint_steps(lengths, start, target, iterations: int, **dls_options) -> np.ndarray:
    """The largest joint change (radians, on the circle) of each of ``iterations`` single :func:`dls_ik` steps.

    Examples
    --------
    >>> import numpy as np
    >>> joint_steps([1.0, 1.0], [0.0, np.pi / 2], (1.0, 1.0), 3) + 0.0   # already on the target: nothing moves
    array([0., 0., 0.])
    """
    a, steps = np.array(start, dtype=float), []
    for _ in range(iterations):
        b = dls_ik(lengths, a, target, iterations=1, tol=0.0, **dls_options)
        steps.append(np.abs(np.angle(np.exp(1j * (b - a)))).max())
        a = b
    return np.array(steps)


def plot_straight_arm_steps(lengths, target, dampings=(1e-4, 0.05), start_bend: float = 1e-3,
                            iterations: int = 30):
    """Textbook DLS steps from a nearly straight arm, and the smallest singular value of J against the bend.

    Returns
    -------
    matplotlib Figure

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> fig = plot_straight_arm_steps([1.0, 1.0, 1.0], (2.0, 1.0))
    >>> steps, singular = fig.axes
    >>> [line.get_label() for line in steps.lines]
    ['λ = 0.0001', 'λ = 0.05']
    >>> bend, sigma = singular.lines[0].get_xydata()[90]
    >>> float(bend), round(float(sigma), 12) + 0.0                  # straight: J loses a direction
    (0.0, 0.0)
    >>> plt.close(fig)
    """
    n = len(lengths)
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(9.5, 3.4))
    for lam in dampings:
        a0.semilogy(joint_steps(lengths, np.full(n, start_bend), target, iterations, damping=lam, settle=False),
                    label=f"λ = {lam:g}")
    a0.set(xlabel="iteration", ylabel="largest joint step (rad)", title="step sizes from a straight arm")
    a0.legend()
    bend = np.radians(np.linspace(-90, 90, 181))
    poses = np.zeros((bend.size, n))
    poses[:, n // 2] = bend
    sv = np.linalg.svd(planar_jacobian(lengths, poses), compute_uv=False)
    a1.plot(np.degrees(bend), sv[:, -1])
    a1.set(xlabel=f"bend of the middle joint, angles[{n // 2}] (°)", ylabel="smallest singular value of J",
           title="straight arm = singular")
    fig.tight_layout()
    return fig


def plot_unreachable_dls(lengths, start, target, damping: float = 0.05, iterations: int = 200):
    """Textbook DLS against the settling reference on a target out of reach.

    Left: the largest joint step per iteration, for ``settle=False`` (the textbook step) and the
    default. Right: the textbook arm's last ten poses (it keeps moving) and the settled arm,
    stretched towards the target, with the circle of reach.

    Returns
    -------
    matplotlib Figure

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> fig = plot_unreachable_dls([1.0, 1.0], [0.3, 0.3], (3.0, 0.0))
    >>> steps, arms = fig.axes
    >>> settled = next(line for line in arms.lines if line.get_label() == "settled")
    >>> np.round(settled.get_xydata(), 6) + 0.0    # stretched straight towards the target, 2 short of it
    array([[0., 0.],
           [1., 0.],
           [2., 0.]])
    >>> plt.close(fig)
    """
    target = np.asarray(target, dtype=float)
    fig, (a0, a1) = plt.subplots(1, 2, figsize=(9.5, 3.8))
    for settle, color, label in ((False, FAIL_COLOR, "textbook: μ = λ²"), (True, UP_COLOR, "μ = λ² + |e| Σl / 2")):
        a0.semilogy(np.maximum(joint_steps(lengths, start, target, iterations, damping=damping, settle=settle),
                               1e-17), color=color, label=label)
    a = dls_ik(lengths, start, target, damping=damping, iterations=iterations, settle=False)
    for k in range(10):
        draw_chain(a1, planar_fk(lengths, a), color=FAIL_COLOR, alpha=0.35, lw=1.5,
                   label="textbook, last 10 iterations" if k == 0 else None)
        a = dls_ik(lengths, a, target, damping=damping, iterations=1, settle=False)
    draw_chain(a1, planar_fk(lengths, dls_ik(lengths, start, target, damping=damping, iterations=iterations)),
               color=UP_COLOR, lw=3, label="settled")
    reach = float(np.sum(lengths))
    a1.add_patch(plt.Circle((0, 0), reach, fill=False, ls=":", color="tab:green"))
    a1.plot(*target, "*", ms=14, color=TARGET_COLOR, label="target")
    a0.set(xlabel="iteration", ylabel="largest joint step (rad)", title=f"target out of reach, λ = {damping:g}")
    a0.legend(fontsize=8)
    a1.set(aspect="equal", title="where the arm ends")
    a1.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    return fig


def star_outline(center, radius, phase, points: int = 5, inner: float = 0.45) -> np.ndarray:
    """Vertices ``(2 * points + 1, 2)`` of a closed star; its first point is at angle ``phase``.

    Examples
    --------
    >>> import numpy as np
    >>> star = star_outline([0.0, 0.0], 1.0, 0.0)
    >>> star.shape, np.allclose(star[0], star[-1]), np.allclose(star[0], [1.0, 0.0])   # closed, first tip at phase 0
    ((11, 2), True, True)
    """
    k = np.arange(2 * points + 1)
    r = np.where(k % 2 == 0, radius, inner * radius)
    a = phase + np.pi * k / points
    return np.asarray(center, dtype=float) + r[:, None] * np.stack([np.cos(a), np.sin(a)], -1)


def _new_figure(figsize):
    fig = widget_figure(figsize, toolbar=False)
    return fig, fig.add_subplot()


class WheelArmWidget(widgets.HBox):
    """A slider for the wheel angle φ (degrees) driving the arm that follows the pin.

    Parameters
    ----------
    l1, l2 : float
        Link lengths of the two-link arm, based at ``base``.
    base, center : array_like, shape (2,)
    radius : float
        Distance of the pin from the wheel's centre.
    pivot : array_like, shape (2,), optional
        Pivot of a slotted bar that aims at the pin (:func:`arm_angle_on_wheel`); none if omitted.
    elbow : {"up", "down"}
    solver : callable
        ``solver(l1, l2, target, elbow)``, e.g. the student's ``two_link_ik``.
    angle : callable
        ``angle(pivot, center, radius, phase)``, e.g. the student's ``arm_angle_on_wheel``.
    phase : float
        Initial φ, radians.
    figsize : tuple

    Attributes
    ----------
    slider : ipywidgets.FloatSlider
        φ in degrees.
    figure, ax
    """

    def __init__(self, l1, l2, base, center, radius, pivot=None, elbow="up", solver=two_link_ik,
                 angle=arm_angle_on_wheel, phase=0.0, figsize=(4.6, 4.0)):
        self.l1, self.l2 = float(l1), float(l2)
        self.base = np.asarray(base, dtype=float)
        self.center = np.asarray(center, dtype=float)
        self.radius = float(radius)
        self.pivot = None if pivot is None else np.asarray(pivot, dtype=float)
        self.elbow, self.solver, self.angle = elbow, solver, angle
        self.figure, ax = _new_figure(figsize)
        self.ax = ax
        draw_reach_annulus(ax, [self.l1, self.l2], self.base)
        (self._star,) = ax.plot([], [], color="0.35", lw=1.5)
        ax.plot(*self.center, "+", color="0.35")
        (self._pin,) = ax.plot([], [], "o", ms=8, color=TARGET_COLOR, zorder=5)
        self._bar = None
        if self.pivot is not None:
            ax.plot(*self.pivot, "s", color="k", ms=6)
            self._bar_length = np.linalg.norm(self.center - self.pivot) + 1.3 * self.radius
            (self._bar,) = ax.plot([], [], color="tab:purple", lw=6, alpha=0.45, solid_capstyle="round")
        self._arm = draw_chain(ax, np.zeros((3, 2)), color=UP_COLOR, zorder=4)
        self._text = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=8)
        pts = [self.base + (self.l1 + self.l2) * np.array([np.cos(a), np.sin(a)])
               for a in np.linspace(0, 2 * np.pi, 17)]
        pts += [self.center + self.radius * np.array(v) for v in ((1, 1), (-1, -1), (1, -1), (-1, 1))]
        if self.pivot is not None:
            pts.append(self.pivot)
        pts = np.array(pts)
        lo, hi = pts.min(0), pts.max(0)
        pad = 0.05 * (hi - lo).max()
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title("the arm's tip follows the pin", fontsize=10)
        self.figure.tight_layout()
        self.slider = widgets.FloatSlider(value=float(np.degrees(phase)), min=-180, max=180, step=1.0,
                                          description="φ (°)", readout_format=".0f", continuous_update=True)
        self.slider.observe(lambda _change: self._redraw(), names="value")
        children = [self.figure.canvas] if isinstance(self.figure.canvas, widgets.DOMWidget) else []
        super().__init__(children + [self.slider])
        self._redraw()

    @property
    def phase(self) -> float:
        """φ in radians."""
        return float(np.radians(self.slider.value))

    def arm_points(self) -> np.ndarray:
        """Base, elbow and tip of the arm for the current φ, shape (3, 2)."""
        target = wheel_pin(self.center, self.radius, self.phase) - self.base
        return self.base + planar_fk([self.l1, self.l2], self.solver(self.l1, self.l2, target, self.elbow))

    def _redraw(self) -> None:
        phi = self.phase
        pin = wheel_pin(self.center, self.radius, phi)
        self._star.set_data(*star_outline(self.center, self.radius, phi).T)
        self._pin.set_data([pin[0]], [pin[1]])
        P = self.arm_points()
        ok = bool(is_reachable([self.l1, self.l2], pin - self.base, tol=1e-9))
        self._arm.set_data(P[:, 0], P[:, 1])
        self._arm.set_color(UP_COLOR if ok else FAIL_COLOR)
        self._arm.set_linestyle("-" if ok else "--")
        d = np.linalg.norm(pin - self.base)
        msg = f"|pin − base| = {d:.2f}: " + ("two solutions" if ok else "no solution, stretched towards the pin")
        if self._bar is not None:
            alpha = float(self.angle(self.pivot, self.center, self.radius, phi))
            end = self.pivot + self._bar_length * np.array([np.cos(alpha), np.sin(alpha)])
            self._bar.set_data([self.pivot[0], end[0]], [self.pivot[1], end[1]])
            msg += f"\nslotted bar at α = {np.degrees(alpha):.1f}°"
        self._text.set_text(msg)
        self.figure.canvas.draw_idle()


def wheel_widget(l1, l2, base, center, radius, **kwargs) -> WheelArmWidget:
    """The slides' hard example as a live figure; see :class:`WheelArmWidget`.

    Examples
    --------
    >>> w = wheel_widget(0.6, 0.5, [0, 0], [0.8, 0.0], 0.4)
    >>> w.slider.min, w.slider.max                         # the wheel's phase, degrees
    (-180.0, 180.0)
    """
    return WheelArmWidget(l1, l2, base, center, radius, **kwargs)
