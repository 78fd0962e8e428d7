"""Small 3D plotting helpers: equal-aspect axes with y up, and coordinate frames.

The course's world has **y up**; :func:`make_axes3d` turns matplotlib's view
so that y is vertical (``vertical_axis="y"``) while the data stay in world
coordinates, and keeps the three axes at the same scale so that angles and
lengths look right.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import MaxNLocator

FRAME_COLORS = ("tab:red", "tab:green", "tab:blue")
"""Colours of a frame's x, y and z axes."""


def set_equal_aspect(ax, points=None, margin: float = 0.1, center=None, radius: float | None = None) -> None:
    """Make a 3D axes a cube in data units around ``points`` (or ``center`` and ``radius``).

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.Axes3D
    points : array_like, shape (..., 3), optional
        Points that must be visible.
    margin : float
        Extra room, as a fraction of the half-width.
    center : array_like, shape (3,), optional
    radius : float, optional
        Half-width of the cube; overrides the one computed from ``points``.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> ax = make_axes3d()
    >>> set_equal_aspect(ax, center=[0, 1, 0], radius=2.0)
    >>> [float(hi - lo) for lo, hi in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())]   # a cube: equal widths
    [4.0, 4.0, 4.0]
    >>> plt.close(ax.figure)
    """
    if points is not None:
        P = np.asarray(points, dtype=float).reshape(-1, 3)
        P = P[np.all(np.isfinite(P), axis=1)]
        lo, hi = P.min(axis=0), P.max(axis=0)
        c = (lo + hi) / 2 if center is None else np.asarray(center, dtype=float)
        r = max(float(np.max(hi - lo)) / 2, 1e-3) * (1 + margin) if radius is None else radius
    else:
        c = np.zeros(3) if center is None else np.asarray(center, dtype=float)
        r = 1.0 if radius is None else radius
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1))


def make_axes3d(fig=None, position=111, title: str | None = None, elev: float = 15, azim: float = 35,
                ticks: bool = True):
    """A 3D axes with y vertical, labelled x, y, z.

    Parameters
    ----------
    fig : matplotlib Figure, optional
        A new figure when omitted.
    position : int or tuple
        Subplot position, as for ``fig.add_subplot``.
    title : str, optional
    elev, azim : float
        Initial view, degrees.
    ticks : bool
        Show tick labels.

    Returns
    -------
    Axes3D

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> ax = make_axes3d(title="rest pose")
    >>> ax.name, ax.get_title(), (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel())
    ('3d', 'rest pose', ('x', 'y (up)', 'z'))
    >>> plt.close(ax.figure)
    """
    fig = plt.figure() if fig is None else fig
    pos = position if isinstance(position, tuple) else (position,)
    ax = fig.add_subplot(*pos, projection="3d")
    ax.view_init(elev=elev, azim=azim, vertical_axis="y")
    ax.set_xlabel("x")
    ax.set_ylabel("y (up)")
    ax.set_zlabel("z")
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))  # dense 3D tick labels run into each other
    if not ticks:
        ax.set_xticklabels([])
        ax.set_yticklabels([])
        ax.set_zticklabels([])
    if title:
        ax.set_title(title)
    return ax


class FrameArtist:
    """A coordinate frame drawn as three coloured segments, movable in place.

    Parameters
    ----------
    ax : Axes3D or Axes
        3D axes, or 2D axes (then the frame is projected on ``plane``).
    T : array_like, shape (4, 4)
        The frame's pose: origin ``T[:3, 3]``, axes the columns of ``T[:3, :3]``.
    length : float
        Length of the drawn axes.
    plane : str
        For 2D axes: the two world axes shown, e.g. ``"xy"``.
    """

    def __init__(self, ax, T=None, length: float = 0.1, plane: str = "xy", linewidth: float = 2.0, alpha=1.0):
        self.ax, self.length, self.plane = ax, length, plane
        self._is3d = hasattr(ax, "get_zlim")
        self.lines = [ax.plot([], [], [], color=c, lw=linewidth, alpha=alpha)[0] if self._is3d
                      else ax.plot([], [], color=c, lw=linewidth, alpha=alpha)[0]
                      for c in FRAME_COLORS[: 3 if self._is3d else 2]]
        self.update(np.eye(4) if T is None else T)

    def update(self, T) -> None:
        """Move the frame to pose ``T`` (4, 4)."""
        T = np.asarray(T, dtype=float)
        o = T[:3, 3]
        if self._is3d:
            for k, line in enumerate(self.lines):
                tip = o + self.length * T[:3, k]
                line.set_data_3d(*np.stack([o, tip], axis=1))
            return
        i, j = ("xyz".index(self.plane[0]), "xyz".index(self.plane[1]))
        for k, line in enumerate(self.lines):
            tip = o + self.length * T[:3, (i, j)[k]]
            line.set_data([o[i], tip[i]], [o[j], tip[j]])

    def remove(self) -> None:
        for line in self.lines:
            line.remove()


def draw_frame(ax, T=None, length: float = 0.1, **kwargs) -> FrameArtist:
    """Draw a coordinate frame (x red, y green, z blue); call ``.update(T)`` to move it.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> ax = make_axes3d()
    >>> frame = draw_frame(ax, np.eye(4), length=0.5)
    >>> len(frame.lines)                                  # x, y and z axis
    3
    >>> plt.close(ax.figure)
    """
    return FrameArtist(ax, T, length, **kwargs)


def update_frame(frame: FrameArtist, T) -> None:
    """Move a frame drawn by :func:`draw_frame` to pose ``T``.

    Examples
    --------
    >>> import numpy as np
    >>> import matplotlib.pyplot as plt
    >>> from artanim_ref import translation
    >>> ax = make_axes3d()
    >>> frame = draw_frame(ax, length=1.0)
    >>> update_frame(frame, translation([1.0, 2.0, 3.0]))
    >>> frame.lines[0].get_data_3d()[0]                   # the x axis now starts at x = 1
    array([1., 2.])
    >>> plt.close(ax.figure)
    """
    frame.update(T)
