"""Sliders that pose a skeleton live: one slider per DOF, in degrees.

:func:`skeleton_widget` returns a :class:`SkeletonWidget`, an ipywidgets box
holding the figure (an ipympl canvas under ``%matplotlib widget``, so the 3D
view can be rotated with the mouse) and the sliders. Sliders show degrees;
everything else (``.angles``, ``set_angles``) is in radians. Moving a slider
runs forward kinematics for one pose and moves the existing artists; the
figure is never rebuilt.
"""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np

from artanim_ref.skeleton import Skeleton, forward_kinematics
from artanim_ref.viz.axes3d import make_axes3d, set_equal_aspect
from artanim_ref.viz.skeleton import SkeletonView2D, SkeletonView3D, skeleton_extent
from artanim_ref.viz.widgets import widget_figure


class SkeletonWidget(widgets.HBox):
    """A live figure of a skeleton and one slider per DOF.

    Parameters
    ----------
    skeleton : Skeleton
    angles : array_like, shape (n_dofs,), optional
        Initial pose, radians.
    root_translation : array_like, shape (3,), optional
        Initial root translation (metres); ``translate=True`` adds sliders for it.
    translate : bool
        Add x, y, z sliders for the root translation.
    sensor : (joint, point), optional
        A point in a joint's frame, drawn as a star; ``trace=True`` draws its path.
    trace : bool
    frames : bool
        Draw every joint's frame.
    dims : {3, 2}
        3D view, or 2D projection on ``plane``.
    plane : str
        For ``dims=2``.
    limit : float, optional
        Half-width of the displayed region; fitted to the skeleton when omitted.
    figsize : tuple
    slider_range : float
        Sliders go from ``-slider_range`` to ``+slider_range`` degrees.
    title : str, optional

    Attributes
    ----------
    figure : matplotlib Figure
    view : SkeletonView3D or SkeletonView2D
    sliders : list of ipywidgets.FloatSlider
        One per DOF, in joint order (degrees).
    translation_sliders : list of ipywidgets.FloatSlider
    """

    def __init__(self, skeleton: Skeleton, angles=None, root_translation=None, translate: bool = False,
                 sensor=None, trace: bool = False, frames: bool = False, dims: int = 3, plane: str = "xy",
                 limit: float | None = None, figsize=(5.5, 5.5), slider_range: float = 180.0,
                 title: str | None = None):
        if not isinstance(skeleton, Skeleton):
            raise ValueError(f"skeleton must be an artanim_ref.Skeleton, got {type(skeleton).__name__}")
        self.skeleton = skeleton
        angles = skeleton.zero_pose() if angles is None else np.asarray(angles, dtype=float)
        if angles.shape != (skeleton.n_dofs,):
            raise ValueError(f"angles must have shape ({skeleton.n_dofs},), got {angles.shape}")
        t0 = np.zeros(3) if root_translation is None else np.asarray(root_translation, dtype=float)

        self.figure = widget_figure(figsize)
        if dims == 3:
            ax = make_axes3d(self.figure, title=title)
            self.view = SkeletonView3D(ax, skeleton, frames=frames, sensor=sensor, trace=trace)
        else:
            ax = self.figure.add_subplot(111)
            self.view = SkeletonView2D(ax, skeleton, plane=plane, frames=frames, sensor=sensor, trace=trace)
            if title:
                ax.set_title(title)
        self.ax = ax
        pts = skeleton_extent(skeleton)
        if sensor is not None:
            pts = np.vstack([pts, self.view.sensor_world(forward_kinematics(skeleton, skeleton.zero_pose()))])
        reach = np.linalg.norm(pts - pts[0], axis=1).max()
        r = limit if limit is not None else 1.05 * max(reach, 1e-3)
        c = pts[0] + t0   # the root: every pose fits in the sphere of radius `reach` around it
        if dims == 3:
            set_equal_aspect(ax, center=c, radius=r)
        else:
            i, j = ("xyz".index(plane[0]), "xyz".index(plane[1]))
            c = pts[0] + t0
            ax.set_xlim(c[i] - r, c[i] + r)
            ax.set_ylim(c[j] - r, c[j] + r)
            ax.grid(alpha=0.3)

        style = {"description_width": "18px"}
        layout = widgets.Layout(width="210px")
        self.sliders = []
        rows = []
        for j, name in enumerate(skeleton.names):
            if not skeleton.dofs[j]:
                continue
            row = []
            for k, axis in zip(range(skeleton.dof_slices[j].start, skeleton.dof_slices[j].stop),
                               skeleton.dofs[j], strict=True):
                s = widgets.FloatSlider(value=float(np.degrees(angles[k])), min=-slider_range, max=slider_range,
                                        step=1.0, description=axis, readout_format=".0f", style=style,
                                        layout=layout, continuous_update=True)
                s.observe(self._on_change, names="value")
                self.sliders.append(s)
                row.append(s)
            rows.append(widgets.HBox([widgets.Label(name, layout=widgets.Layout(width="80px"))] + row))
        self.translation_sliders = []
        if translate:
            row = []
            for k, axis in enumerate("xyz"):
                s = widgets.FloatSlider(value=float(t0[k]), min=t0[k] - 1.0, max=t0[k] + 1.0, step=0.01,
                                        description=axis, readout_format=".2f", style=style, layout=layout,
                                        continuous_update=True)
                s.observe(self._on_change, names="value")
                self.translation_sliders.append(s)
                row.append(s)
            rows.insert(0, widgets.HBox([widgets.Label("root (m)", layout=widgets.Layout(width="80px"))] + row))
        self._t_fixed = t0
        reset = widgets.Button(description="rest pose", layout=widgets.Layout(width="100px"))
        reset.on_click(lambda _: self.set_angles(skeleton.zero_pose()))
        buttons = [reset]
        if trace and sensor is not None:
            clear = widgets.Button(description="clear trace", layout=widgets.Layout(width="100px"))
            clear.on_click(lambda _: self.clear_trace())
            buttons.append(clear)
        panel = widgets.VBox(rows + [widgets.HBox(buttons)],
                             layout=widgets.Layout(max_height="520px", overflow="auto"))
        children = [self.figure.canvas, panel] if isinstance(self.figure.canvas, widgets.DOMWidget) else [panel]
        super().__init__(children)
        self._hold = False
        self._redraw()

    @property
    def angles(self) -> np.ndarray:
        """The current pose in radians, shape ``(n_dofs,)``."""
        return np.radians([s.value for s in self.sliders]) if self.sliders else np.zeros(0)

    @property
    def root_translation(self) -> np.ndarray:
        """The current root translation, shape ``(3,)``."""
        if self.translation_sliders:
            return np.array([s.value for s in self.translation_sliders])
        return self._t_fixed

    def set_angles(self, angles) -> None:
        """Set every slider from ``angles`` (radians) and redraw once."""
        angles = np.asarray(angles, dtype=float)
        if angles.shape != (self.skeleton.n_dofs,):
            raise ValueError(f"angles must have shape ({self.skeleton.n_dofs},), got {angles.shape}")
        self._hold = True
        try:
            for s, a in zip(self.sliders, angles, strict=True):
                s.value = float(np.clip(np.degrees(a), s.min, s.max))
        finally:
            self._hold = False
        self._redraw()

    def clear_trace(self) -> None:
        self.view.clear_trace()
        self.figure.canvas.draw_idle()

    def world(self) -> np.ndarray:
        """World transforms of the current pose, ``(J, 4, 4)``."""
        return forward_kinematics(self.skeleton, self.angles, self.root_translation)

    def _on_change(self, _change) -> None:
        if not self._hold:
            self._redraw()

    def _redraw(self) -> None:
        self.view.update(self.world())
        self.figure.canvas.draw_idle()


def skeleton_widget(skeleton: Skeleton, angles=None, **kwargs) -> SkeletonWidget:
    """Sliders (degrees) for every DOF of ``skeleton`` driving a live figure; see :class:`SkeletonWidget`.

    Examples
    --------
    >>> import numpy as np
    >>> from artanim_ref import Skeleton
    >>> arm = Skeleton(["shoulder", "elbow", "hand"], [-1, 0, 1],
    ...                [[0, 0, 0], [0.3, 0, 0], [0.25, 0, 0]], ["xyz", "y", ""])
    >>> w = skeleton_widget(arm, angles=np.radians([10.0, 0.0, 0.0, 45.0]))
    >>> [round(s.value, 9) for s in w.sliders]             # one slider per DOF, in degrees
    [10.0, 0.0, 0.0, 45.0]
    """
    return SkeletonWidget(skeleton, angles, **kwargs)
