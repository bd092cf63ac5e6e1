"""Slider explorer for the rail on a Winkler foundation (front-end of railedu.boef).

Only wiring lives here: sliders in course units (MN m^2, MPa, kN) are converted to SI,
railedu.boef computes, and the plot artists are updated in place.
"""
from __future__ import annotations

from dataclasses import dataclass

import ipywidgets as widgets
import matplotlib
import numpy as np
from matplotlib.figure import Figure

from railedu import boef
from railedu.widgets.figure import grow_to_fit, new_figure, redraw

RESULT_CLASS = "railedu-result"     # CSS class of the result label (for browser tests)


@dataclass(frozen=True)
class ExplorerParts:
    """The pieces of one explorer, so that code (and tests) can reach them by name."""

    EI_slider: widgets.FloatSlider           # rail bending stiffness [MN m^2]
    modulus_slider: widgets.FloatSlider      # track modulus [MN/m^2 = MPa]
    load_slider: widgets.FloatSlider         # wheel load [kN]
    result_label: widgets.Label
    figure: Figure
    deflection_line: matplotlib.lines.Line2D     # w [mm] against x [m]
    moment_line: matplotlib.lines.Line2D         # M [kN m] against x [m]
    image: widgets.Image | None                  # the picture when ipympl is not in use


@dataclass(frozen=True)
class ExplorerPlotData:
    """What the explorer's plot shows now: x [m], deflection [mm], bending moment [kN m]."""

    x_m: np.ndarray
    deflection_mm: np.ndarray
    moment_kNm: np.ndarray


def winkler_explorer(EI_MNm2: float = 6.4, modulus_MPa: float = 50.0,
                     load_kN: float = 100.0) -> widgets.VBox:
    """Sliders for EI [MN m^2], k [MPa] and P [kN]; a label with the maximum deflection
    [mm], the characteristic length [m] and the maximum bending moment [kN m]; and a plot
    of w(x) and M(x) under one static wheel load.

    With `%matplotlib widget` (ipympl) active the plot is a live canvas; otherwise it is
    shown as a PNG in an Image widget, redrawn on each change.
    Returns the VBox; its `.parts` (ExplorerParts) names every piece.
    """
    slider_style = {"description_width": "8em"}
    EI_slider = widgets.FloatSlider(value=EI_MNm2, min=2.0, max=12.0, step=0.2,
                                    description="EI (MN m²)", readout_format=".1f",
                                    style=slider_style)
    modulus_slider = widgets.FloatSlider(value=modulus_MPa, min=10.0, max=200.0, step=5.0,
                                         description="k (MPa)", readout_format=".0f",
                                         style=slider_style)
    load_slider = widgets.FloatSlider(value=load_kN, min=20.0, max=200.0, step=5.0,
                                      description="P (kN)", readout_format=".0f",
                                      style=slider_style)
    EI_slider.add_class("railedu-slider-EI")
    modulus_slider.add_class("railedu-slider-modulus")
    load_slider.add_class("railedu-slider-load")
    result_label = widgets.Label()
    result_label.add_class(RESULT_CLASS)

    x_m = np.linspace(-6.0, 6.0, 1201)
    figure, view, image = new_figure((7, 4.2))
    ax_w, ax_m = figure.subplots(2, 1, sharex=True)
    (deflection_line,) = ax_w.plot(x_m, np.zeros_like(x_m), color="C0")
    (moment_line,) = ax_m.plot(x_m, np.zeros_like(x_m), color="C3")
    ax_w.set_ylabel("deflection w (mm)")
    ax_w.invert_yaxis()                       # z is downward positive: draw it downwards
    ax_m.set_ylabel("moment M (kN m)")
    ax_m.set_xlabel("distance from the wheel x (m)")
    for ax in (ax_w, ax_m):
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.grid(True, alpha=0.4)

    parts = ExplorerParts(EI_slider, modulus_slider, load_slider, result_label, figure,
                          deflection_line, moment_line, image)

    def update(change=None):
        EI = EI_slider.value * 1e6            # MN m^2 -> N m^2
        k = modulus_slider.value * 1e6        # MPa -> N/m^2
        P = load_slider.value * 1e3           # kN -> N
        deflection_line.set_ydata(boef.static_deflection_m(x_m, P, EI, k) * 1e3)
        moment_line.set_ydata(boef.bending_moment_Nm(x_m, P, EI, k) / 1e3)
        grow_to_fit(ax_w, deflection_line.get_ydata())
        grow_to_fit(ax_m, moment_line.get_ydata())
        result_label.value = (
            f"max deflection = {boef.max_static_deflection_m(P, EI, k) * 1e3:.3f} mm, "
            f"characteristic length = {boef.characteristic_length_m(EI, k):.3f} m, "
            f"max moment = {boef.max_bending_moment_Nm(P, EI, k) / 1e3:.2f} kN m")
        redraw(figure, image)

    for slider in (EI_slider, modulus_slider, load_slider):
        slider.observe(update, names="value")
    update()

    box = widgets.VBox([EI_slider, modulus_slider, load_slider, result_label, view])
    box.parts = parts
    return box


def explorer_plot_data(explorer: widgets.VBox) -> ExplorerPlotData:
    """The data the explorer's lines show now (copies), for checks without a browser."""
    parts: ExplorerParts = explorer.parts
    return ExplorerPlotData(
        x_m=np.array(parts.deflection_line.get_xdata(), dtype=float),
        deflection_mm=np.array(parts.deflection_line.get_ydata(), dtype=float),
        moment_kNm=np.array(parts.moment_line.get_ydata(), dtype=float))
