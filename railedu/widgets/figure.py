"""One figure helper for every widget: a live ipympl canvas, or a PNG redrawn on each change.

With `%matplotlib widget` (ipympl) the figure is a canvas whose artists are updated in
place; without it (plain inline backend, headless tests) the figure is rendered into an
ipywidgets Image.  Widgets call ``new_figure`` once and ``redraw`` after each update.
"""
from __future__ import annotations

import io

import ipywidgets as widgets
import matplotlib
from matplotlib.figure import Figure


def ipympl_active() -> bool:
    return "ipympl" in matplotlib.get_backend().lower()


def new_figure(figsize=(7, 4.2)):
    """(figure, view, image): view is what goes into the widget box; image is None with ipympl."""
    if ipympl_active():
        import matplotlib.pyplot as plt
        with plt.ioff():                      # shown once, inside the box
            figure = plt.figure(figsize=figsize, layout="constrained")
        figure.canvas.header_visible = False
        return figure, figure.canvas, None
    figure = Figure(figsize=figsize, layout="constrained")
    image = widgets.Image(format="png")
    return figure, image, image


def redraw(figure, image) -> None:
    if image is None:
        figure.canvas.draw_idle()
    else:
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png", dpi=90)
        image.value = buffer.getvalue()


def grow_to_fit(ax, values) -> None:
    """Widen the y-range of ax so that values fit, with 25 % headroom; never shrink it,
    so that a shallower curve is seen as shallower. Keeps an inverted axis inverted."""
    import numpy as np
    low, high = sorted(ax.get_ylim())
    vmin, vmax = float(np.min(values)), float(np.max(values))
    if low <= vmin and vmax <= high:
        return
    pad = 0.25 * (vmax - vmin)
    new = (min(low, vmin - pad), max(high, vmax + pad))
    ax.set_ylim(new[::-1] if ax.yaxis_inverted() else new)
