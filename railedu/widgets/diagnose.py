"""Try a hypothesis by hand: sliders for a missing effect, the fit redrawn in place.

Only wiring lives here: railedu.diagnose.engine.try_hypothesis computes the model with
the effect (the surrogate corrected by the solver's baseline) and the relative RMS
residual; this widget moves its parameters and updates the plot artists.
"""
from __future__ import annotations

from dataclasses import dataclass

import ipywidgets as widgets
import matplotlib
import numpy as np
from matplotlib.figure import Figure

from railedu.diagnose.engine import try_hypothesis


@dataclass(frozen=True)
class HypothesisParts:
    effect: widgets.Dropdown
    sleeper: widgets.IntSlider              # sleeper number (unsupported sleeper; first of a soft spot)
    span: widgets.IntSlider                 # sleepers in a soft spot
    factor: widgets.FloatLogSlider          # stiffness / pad / load factor, or a sensor's gain [-]
    channel: widgets.Dropdown               # the deflection sensor whose gain is tried
    result_label: widgets.Label
    figure: Figure
    model_lines: tuple                      # one Line2D per channel: the model with the hypothesis


def _plot_data(problem, state, parts_values):
    effect, sleeper, span, factor, channel = parts_values
    params = {"unsupported_sleeper": dict(sleeper=sleeper, gap_mm=None),
              "soft_spot": dict(from_sleeper=sleeper, to_sleeper=sleeper + span - 1, stiffness_factor=factor),
              "pad_stiffness": dict(factor=factor), "vehicle_load": dict(load_factor=factor),
              "sensor_gain": dict(channel=channel, gain=factor)}.get(effect, {})
    return try_hypothesis(problem, state, effect, **params)


def hypothesis_explorer(problem, state, sleeper: int | None = None):
    """Widget box and its parts for a diagnosis problem and its baseline state."""
    n = problem.scenario.track.n_sleepers
    near = problem.scenario.track.sleeper_at(problem.x_m[0])
    effect = widgets.Dropdown(options=["none", "unsupported_sleeper", "soft_spot", "pad_stiffness", "vehicle_load",
                                       "sensor_gain"], value="none", description="effect")
    deflections = [ch for ch, q in zip(problem.channels, problem.quantities) if q.endswith("deflection_mm")]
    channel = widgets.Dropdown(options=deflections or list(problem.channels), description="sensor")
    sl = widgets.IntSlider(value=sleeper or near, min=1, max=n, description="sleeper")
    span = widgets.IntSlider(value=3, min=2, max=6, description="sleepers")
    factor = widgets.FloatLogSlider(value=0.5, base=10, min=-1, max=0.7, step=0.02, description="factor")
    label = widgets.Label()
    fig = Figure(figsize=(9, 2.2 * problem.n_channels), layout="constrained")
    axs = fig.subplots(problem.n_channels, 1, squeeze=False)[:, 0]
    lines = []
    for c, ax in enumerate(axs):
        ax.plot(problem.t_s, problem.y[c], color="k", lw=0.9, label="recording")
        ax.plot(problem.t_s, state.full[c], color="tab:red", ls="--", lw=0.8, label="believed model")
        (ln,) = ax.plot(problem.t_s, state.full[c], color="tab:blue", lw=0.9, label="with your hypothesis")
        lines.append(ln)
        ax.set_ylabel(problem.channels[c], fontsize=7)
        if "deflection" in problem.channels[c]:
            ax.invert_yaxis()
    axs[0].legend(fontsize=7, loc="upper right")
    parts = HypothesisParts(effect, sl, span, factor, channel, label, fig, tuple(lines))
    image = widgets.Image(format="png")
    use_canvas = "ipympl" in matplotlib.get_backend().lower()

    def update(_=None):
        pred, rel = _plot_data(problem, state, (effect.value, sl.value, span.value, factor.value, channel.value))
        for ln, y in zip(lines, pred):
            ln.set_ydata(y)
        label.value = f"RMS residual {100 * rel:.0f} % of the believed model's"
        if use_canvas:
            fig.canvas.draw_idle()
        else:
            import io
            buf = io.BytesIO()
            fig.savefig(buf, format="png", dpi=80)
            image.value = buf.getvalue()
    for w in (effect, sl, span, factor, channel):
        w.observe(update, names="value")
    update()
    shown = fig.canvas if use_canvas else image
    return widgets.VBox([widgets.HBox([effect, sl]), widgets.HBox([span, factor]), channel, label, shown]), parts


def model_line_data(parts: HypothesisParts) -> np.ndarray:
    """What the plot shows now: the model lines' y data (n_c, n_w)."""
    return np.array([ln.get_ydata() for ln in parts.model_lines])
