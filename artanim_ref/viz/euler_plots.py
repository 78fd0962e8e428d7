"""Figures for the Euler-angle notebook: the Jacobian's singular values, Euler vs slerp.

* :func:`plot_jacobian_singular_values` sweeps the middle angle and plots the
  three singular values of :func:`artanim_ref.euler_rates.euler_rate_jacobian`;
  the smallest one touches 0 (rank 2) exactly at the lock angles.
* :func:`plot_euler_vs_slerp` interpolates between two orientations by
  interpolating their Euler angles and by slerp, and shows side by side the
  paths that the body's axes trace on the unit sphere, ghosts of the body along
  the way, and the angular speed of each.

The body, the sphere, the Euler interpolation and the speed measure are those
of :mod:`artanim_ref.viz.orientation`.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

import artanim_ref as ref
from artanim_ref.euler_rates import euler_rate_jacobian, gimbal_lock_angles
from artanim_ref.interpolation import euler_lerp
from artanim_ref.viz.orientation import (
    PATH_STYLES,
    OrientedBody,
    axis_tip_path,
    draw_unit_sphere,
    setup_axes3d,
)

AXIS_COLORS = ("tab:red", "tab:green", "tab:blue")


def plot_jacobian_singular_values(seq="xyz", extrinsic=False, outer=(0.3, -0.5), ax=None, n=721):
    """Singular values of the Euler-rate Jacobian as the middle angle sweeps -180°..180°.

    Parameters
    ----------
    seq : str, default "xyz"
    extrinsic : bool, default False
    outer : tuple of 2 floats
        First and third angles (radians), held fixed; the singular values do
        not depend on them.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure when omitted.
    n : int
        Number of samples.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> ax = plot_jacobian_singular_values("xyz", n=181)
    >>> smallest = ax.lines[2]                             # the third singular value
    >>> degrees, value = smallest.get_xdata(), smallest.get_ydata()
    >>> float(abs(degrees[np.argmin(value)])), bool(value.min() < 1e-9)   # it vanishes at gimbal lock, ±90°
    (90.0, True)
    >>> plt.close(ax.figure)
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 3.6))
    middle = np.linspace(-np.pi, np.pi, n)
    locks = gimbal_lock_angles(seq)
    middle = np.union1d(middle, np.concatenate([locks, locks - 2 * np.pi]))
    middle = middle[(middle >= -np.pi) & (middle <= np.pi)]
    angles = np.stack([np.full_like(middle, outer[0]), middle, np.full_like(middle, outer[1])], axis=-1)
    s = np.linalg.svd(euler_rate_jacobian(angles, seq, extrinsic), compute_uv=False)
    degrees = np.degrees(middle)
    for k, style in enumerate(("-", "--", "-")):
        ax.plot(degrees, s[:, k], linestyle=style, linewidth=2.2 if k == 2 else 1.6,
                color=("0.45", "0.65", "tab:purple")[k], label=f"$s_{k + 1}$" + (" (smallest)" if k == 2 else ""))
    for lock in np.degrees(np.concatenate([locks, locks - 360])):
        if -180 <= lock <= 180:
            ax.axvline(lock, color="tab:red", linestyle=":", linewidth=1.2)
            right = lock < 170
            ax.annotate("rank 2", (lock, 0.02), xytext=(4 if right else -4, 6), textcoords="offset points",
                        color="tab:red", fontsize=9, ha="left" if right else "right")
    kind = "extrinsic" if extrinsic else "intrinsic"
    ax.set_title(f"{kind} {seq}: singular values of J")
    ax.set_xlabel(f"middle angle (about {seq[1]}), degrees")
    ax.set_ylabel("singular value")
    ax.set_xticks(np.arange(-180, 181, 45))
    ax.set_xlim(-180, 180)
    ax.set_ylim(0, 1.8)
    ax.legend(loc="upper right", fontsize=8, ncol=3)
    ax.grid(alpha=0.3)
    return ax


def _interpolations(q0, q1, t, seq):
    return {
        "euler": np.asarray(euler_lerp(q0, q1, t, seq)),
        "slerp": np.asarray(ref.slerp(q0, q1, t)),
    }


def plot_euler_vs_slerp(q0, q1, seq="xyz", n_ghosts=3, n=201, figsize=(13.5, 4.6)):
    """Interpolating Euler angles vs slerp between two orientations, side by side.

    Left and middle: the paths the body's x, y, z axis tips trace on the unit
    sphere, with faint ghosts of the body at ``n_ghosts`` evenly spaced times
    (the first and last solid). Right: angular speed (degrees per unit t).

    Parameters
    ----------
    q0, q1 : array_like, shape (4,)
        Start and end orientations (unit quaternions).
    seq : str, default "xyz"
        Intrinsic sequence whose angles are interpolated linearly.
    n_ghosts : int
        Number of body poses drawn along each path.
    n : int
        Samples per path.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import axis_angle_to_quat
    >>> fig = plot_euler_vs_slerp(axis_angle_to_quat([1, 0, 0], 0.0), axis_angle_to_quat([1, 1, 0], 2.0), n=41)
    >>> len(fig.axes)                                      # Euler path, slerp path, angular speed
    3
    >>> euler, slerp = fig.axes[2].lines[:2]
    >>> np.allclose(slerp.get_ydata(), np.degrees(2.0))    # slerp turns at the constant rate 2 rad per unit t
    True
    >>> bool(np.ptp(euler.get_ydata()) > 10)               # the Euler path speeds up and slows down
    True
    >>> plt.close(fig)
    """
    t = np.linspace(0.0, 1.0, n)
    paths = _interpolations(q0, q1, t, seq)
    fig = plt.figure(figsize=figsize)
    grid = fig.add_gridspec(1, 3, width_ratios=(1, 1, 0.9))
    ghost_t = np.linspace(0.0, 1.0, n_ghosts)
    titles = {"euler": f"linear in the {seq} Euler angles", "slerp": "slerp (quaternions)"}
    for col, name in enumerate(("euler", "slerp")):
        ax = fig.add_subplot(grid[col], projection="3d")
        setup_axes3d(ax, limit=1.05, title=titles[name])
        draw_unit_sphere(ax, alpha=0.08)
        for k in range(3):
            tips = axis_tip_path(paths[name], np.eye(3)[k])
            ax.plot(*tips.T, color=AXIS_COLORS[k], linewidth=2)
            ax.scatter(*tips[[0, -1]].T, color=AXIS_COLORS[k], s=18)
        ghosts = _interpolations(q0, q1, ghost_t, seq)[name]
        for g, q in enumerate(ghosts):
            solid = g in (0, len(ghosts) - 1)
            OrientedBody(ax, q, alpha=0.85 if solid else 0.18, show_axes=False)
        ax.view_init(elev=20, azim=40)
    ax = fig.add_subplot(grid[2])
    for name, qs in paths.items():
        speed = np.degrees(ref.quat_angle(qs[:-1], qs[1:])) / np.diff(t)
        travelled = np.degrees(ref.quat_angle(qs[:-1], qs[1:]).sum())
        style = PATH_STYLES[name]
        ax.plot(0.5 * (t[1:] + t[:-1]), speed, color=style["color"], linestyle=style["linestyle"],
                linewidth=2, label=f"{name}: turns {travelled:.0f}° in all")
    ax.set_xlabel("t")
    ax.set_ylabel("angular speed (° per unit t)")
    ax.set_ylim(bottom=0)
    ax.set_title(f"start to end is a {np.degrees(ref.quat_angle(q0, q1)):.0f}° turn")
    ax.legend(fontsize=9)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig
