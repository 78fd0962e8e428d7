"""Building blocks shared by the notebooks' widgets: the figure, its canvas, a slider.

Widgets draw into a figure created once; slider callbacks move its artists
and call ``fig.canvas.draw_idle()``. With ipympl (``%matplotlib widget``) the
canvas is itself an ipywidget; with another backend it is shown in an
``Output`` widget.
"""

from __future__ import annotations

import matplotlib.pyplot as plt


def widget_figure(figsize, toolbar: bool = True):
    """A figure that is not displayed on its own (the widget places its canvas).

    Parameters
    ----------
    figsize : tuple of float
        Width and height in inches.
    toolbar : bool
        Keep ipympl's toolbar (on the left), e.g. to rotate or zoom a 3D view.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig = widget_figure((4.0, 3.0))
    >>> tuple(fig.get_size_inches().tolist())
    (4.0, 3.0)
    """
    with plt.ioff():
        fig = plt.figure(figsize=figsize)
    settings = {"header_visible": False, "footer_visible": False, "resizable": False}
    settings.update({"toolbar_position": "left"} if toolbar else {"toolbar_visible": False})
    for name, value in settings.items():
        if hasattr(fig.canvas, name):
            setattr(fig.canvas, name, value)
    return fig


def canvas_widget(fig):
    """The figure as an ipywidget: the ipympl canvas itself, or an Output showing it.

    Examples
    --------
    >>> import ipywidgets
    >>> fig = widget_figure((4.0, 3.0))
    >>> import contextlib, io
    >>> with contextlib.redirect_stdout(io.StringIO()):   # outside a notebook the figure prints its repr
    ...     canvas = canvas_widget(fig)
    >>> isinstance(canvas, ipywidgets.DOMWidget)
    True
    """
    import ipywidgets as widgets

    if isinstance(fig.canvas, widgets.DOMWidget):
        return fig.canvas
    out = widgets.Output()
    with out:
        from IPython.display import display

        display(fig)
    return out


def degree_slider(description, value, lo, hi, step, readout_format=".0f", suffix="°"):
    """A continuous ``FloatSlider`` labelled ``description`` + ``suffix`` (degrees by default).

    Examples
    --------
    >>> s = degree_slider("elbow ", 30.0, -90, 90, 1)
    >>> s.description, s.value, (s.min, s.max)
    ('elbow °', 30.0, (-90.0, 90.0))
    """
    import ipywidgets as widgets

    return widgets.FloatSlider(value=value, min=lo, max=hi, step=step, description=f"{description}{suffix}",
                               readout_format=readout_format, continuous_update=True,
                               style={"description_width": "initial"},
                               layout=widgets.Layout(width="330px"))


class FigureWidget:
    """Base of the widgets that show controls above one figure.

    A subclass sets ``self.fig``, implements :meth:`update`, observes its
    sliders with ``_on_change`` and returns them (or boxes of them) from
    :meth:`controls`; the ipywidget is built on first use, and a widget left
    as the last expression of a cell displays itself.
    """

    _widget = None

    def update(self) -> None:
        """Redraw from the controls' values (subclasses move their artists here)."""
        raise NotImplementedError

    def _on_change(self, change) -> None:
        self.update()

    def controls(self) -> list:
        """The widgets shown above the figure."""
        return [self.slider]

    @property
    def widget(self):
        """The controls and the figure's canvas, as one ipywidgets ``VBox``."""
        if self._widget is None:
            import ipywidgets as widgets

            self._widget = widgets.VBox([*self.controls(), canvas_widget(self.fig)])
        return self._widget

    def _ipython_display_(self):
        from IPython.display import display

        display(self.widget)
