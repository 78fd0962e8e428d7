"""Notebook 08's static figures: how 3D IK solvers converge, and errors measured over a captured clip.

The solvers and the measurements are the package's (:mod:`artanim_ref.ik3d`);
this module only runs them for a number of iterations (:func:`trace`) and
draws what they give.
"""

from __future__ import annotations

from collections.abc import Callable

import matplotlib.pyplot as plt
import numpy as np


def trace(advance: Callable, state, miss: Callable, iterations: int) -> tuple[np.ndarray, np.ndarray]:
    """Run an iterative solver: the distance before every step, and every state on the way.

    Parameters
    ----------
    advance : callable
        ``advance(state) -> state``, one iteration of a solver.
    state : array_like
        The start (quaternions ``(n, 4)``, Euler angles ``(3,)``, ...).
    miss : callable
        ``miss(state) -> float``, the distance still to go.
    iterations : int
        Number of steps, ``>= 0``.

    Returns
    -------
    misses : ndarray, shape (iterations,)
        ``misses[k]`` is ``miss`` of the state before step ``k``.
    states : ndarray, shape (iterations + 1, ...)
        The start, then the state after each step.

    Examples
    --------
    >>> misses, states = trace(lambda x: x / 2, 8.0, abs, 3)
    >>> misses, states
    (array([8., 4., 2.]), array([8., 4., 2., 1.]))
    """
    if isinstance(iterations, bool) or not isinstance(iterations, (int, np.integer)) or iterations < 0:
        raise ValueError(f"iterations must be a whole number >= 0, got {iterations!r}")
    states = [np.asarray(state, dtype=float)]
    misses = []
    for _ in range(int(iterations)):
        misses.append(float(miss(states[-1])))
        states.append(np.asarray(advance(states[-1]), dtype=float))
    return np.array(misses), np.stack(states)


def _series(curves: dict, what: str) -> dict:
    if not curves:
        raise ValueError(f"{what}: give at least one curve, as {{label: values}}")
    out = {}
    for label, values in curves.items():
        values = np.asarray(values, dtype=float)
        if values.ndim != 1 or values.size == 0:
            raise ValueError(f"{what}: {label!r} must be a non-empty 1-D array, got shape {values.shape}")
        out[label] = values
    return out


def plot_misses(misses: dict, title: str = "", ylabel: str = "distance to the goal", floor: float = 1e-16,
                ax=None, figsize=(5, 3.2)):
    """Distance to the goal per iteration, one ``o-`` line per solver, on a log scale.

    Parameters
    ----------
    misses : dict
        ``{label: distances (iterations,)}``, e.g. from :func:`trace`.
    title, ylabel : str
    floor : float
        Distances below it are drawn at ``floor`` (a log axis has no 0).
    ax : matplotlib Axes, optional
        Drawn into a new figure when omitted.
    figsize : tuple

    Returns
    -------
    matplotlib Figure

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig = plot_misses({"halving": [1.0, 0.5, 0.0]}, title="one solver")
    >>> ax = fig.axes[0]
    >>> ax.get_yscale(), ax.get_title(), ax.lines[0].get_ydata().tolist()
    ('log', 'one solver', [1.0, 0.5, 1e-16])
    >>> plt.close(fig)
    """
    misses = _series(misses, "plot_misses")
    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    else:
        fig = ax.figure
    for label, values in misses.items():
        ax.semilogy(np.maximum(values, floor), "o-", ms=3, label=label)
    ax.set(xlabel="iteration", ylabel=ylabel, title=title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def plot_chain_convergence(reachable: dict, beyond_best: dict, linthresh: float = 1e-3, figsize=(9.5, 3.4)):
    """Two panels: distance to a reachable target, and distance beyond the best possible to one out of reach.

    Parameters
    ----------
    reachable : dict
        ``{label: |t - p_end| per iteration}``: drawn on a log scale (zeros at ``1e-12``).
    beyond_best : dict
        ``{label: |t - p_end| - (|t| - reach) per iteration}`` for a target out of reach
        (``reach`` the chain's length): zero once the chain is stretched towards it.
        Drawn on a symmetric log scale from 0, linear below ``linthresh``.
    linthresh : float
        Where the right panel's scale turns from linear to logarithmic.
    figsize : tuple

    Returns
    -------
    matplotlib Figure
        ``fig.axes[0]`` the reachable target, ``fig.axes[1]`` the one out of reach.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig = plot_chain_convergence({"DLS": [0.5, 0.1, 0.0]}, {"halving": [0.3, 0.0]})
    >>> [ax.get_title() for ax in fig.axes]
    ['reachable target', 'target out of reach']
    >>> fig.axes[0].lines[0].get_ydata().tolist(), fig.axes[1].get_yscale()
    ([0.5, 0.1, 1e-12], 'symlog')
    >>> plt.close(fig)
    """
    reachable = _series(reachable, "plot_chain_convergence (reachable)")
    beyond_best = _series(beyond_best, "plot_chain_convergence (beyond_best)")
    fig, (a0, a1) = plt.subplots(1, 2, figsize=figsize)
    plot_misses(reachable, title="reachable target", ylabel="|t − p_end|", floor=1e-12, ax=a0)
    for line in a0.lines:
        line.set_marker("")
    a0.legend(fontsize=7)
    for label, values in beyond_best.items():
        a1.plot(values, label=label)
    a1.set_yscale("symlog", linthresh=linthresh)      # linear near 0 (a settled chain), logarithmic above
    a1.set(xlabel="iteration", ylabel="distance − (|t| − reach)", title="target out of reach", ylim=(0, None))
    a1.legend(fontsize=7)
    fig.tight_layout()
    return fig


def plot_clip_curves(seconds, curves: dict, ylabel: str, title: str, linestyles=("-", "--"), figsize=(6.5, 3.2)):
    """Quantities measured on every frame of a clip, against time.

    Parameters
    ----------
    seconds : array_like, shape (F,)
        Time of each frame.
    curves : dict
        ``{label: values (F,)}``, drawn in order; the line styles cycle through
        ``linestyles`` (pairs "captured" / "after the edit" read as solid / dashed).
    ylabel, title : str
    linestyles : sequence of str
    figsize : tuple

    Returns
    -------
    matplotlib Figure

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig = plot_clip_curves([0.0, 0.5], {"captured": [3.0, 4.0], "after IK": [0.0, 0.0]}, "cm", "error")
    >>> [(line.get_label(), line.get_linestyle()) for line in fig.axes[0].lines]
    [('captured', '-'), ('after IK', '--')]
    >>> plt.close(fig)
    """
    seconds = np.asarray(seconds, dtype=float)
    curves = _series(curves, "plot_clip_curves")
    for label, values in curves.items():
        if values.shape != seconds.shape:
            raise ValueError(f"plot_clip_curves: {label!r} has {values.size} values for {seconds.size} frames")
    fig, ax = plt.subplots(figsize=figsize)
    for k, (label, values) in enumerate(curves.items()):
        ax.plot(seconds, values, linestyles[k % len(linestyles)], label=label)
    ax.set(xlabel="time (s)", ylabel=ylabel, title=title)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig
