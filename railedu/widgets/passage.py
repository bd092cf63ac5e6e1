"""Slider explorer for the full coupled model: a wagon passing an unsupported sleeper.

Sliders set the speed [km/h], the pad stiffness [MN/m] and the gap under the 30th
sleeper [mm]; a checkbox takes that sleeper's support away.  Each change re-runs
``railedu.simulate`` (a passage costs a fraction of a second) and updates the lines in
place.  No physics here: only scenario fields are set.
"""
from __future__ import annotations

from dataclasses import dataclass

import ipywidgets as widgets
import numpy as np

from railedu import presets
from railedu.motion import Motion
from railedu.scenario import Scenario, Sensor, SolverSettings
from railedu.solver import simulate
from railedu.track import Defect, Layer
from railedu.widgets.figure import grow_to_fit, new_figure, redraw

RESULT_CLASS = "railedu-result"


@dataclass(frozen=True)
class PassageParts:
    speed_slider: widgets.FloatSlider     # km/h
    pad_slider: widgets.FloatSlider       # MN/m
    gap_slider: widgets.FloatSlider       # mm
    unsupported_box: widgets.Checkbox
    result_label: widgets.Label
    history_line: object                  # rail deflection over the sleeper [mm] against first-axle x [m]
    envelope_line: object                 # max rail deflection at every sleeper [mm]
    figure: object
    last: dict                            # {"result": Result} of the latest run


def passage_scenario(speed_kmh: float, pad_MN_per_m: float, unsupported: bool, gap_mm: float,
                     sleeper: int = 30) -> Scenario:
    """The scenario a slider setting stands for (zakeri2020 track and wagon, 002 Table 1)."""
    defects = (Defect("unsupported_sleeper", sleeper=sleeper, gap_mm=gap_mm if gap_mm > 0 else None),) \
        if unsupported else ()
    track = presets.zakeri2020_track(pad=Layer(pad_MN_per_m * 1e6, presets.ZAKERI_PAD_DAMPING_READ_Ns_per_m),
                                     defects=defects)
    x = track.sleeper_x_m(sleeper)
    v = speed_kmh / 3.6
    return Scenario(track=track, vehicle=presets.zakeri2020_wagon(),
                    motion=Motion(speed_kmh=speed_kmh, start_x_m=x - 8.0),
                    sensors=(Sensor("rail_deflection_mm", x),),
                    solver=SolverSettings(t_end_s=(19.5 + 16.0) / v))


def passage_explorer(speed_kmh: float = 100.0, pad_MN_per_m: float = 240.0) -> widgets.VBox:
    style = {"description_width": "10em"}
    speed = widgets.FloatSlider(value=speed_kmh, min=20, max=300, step=10, description="speed (km/h)",
                                continuous_update=False, style=style)
    pad = widgets.FloatSlider(value=pad_MN_per_m, min=60, max=480, step=20, description="pad k (MN/m)",
                              continuous_update=False, style=style)
    gap = widgets.FloatSlider(value=0.0, min=0.0, max=2.0, step=0.1, description="gap (mm, 0 = none)",
                              continuous_update=False, style=style)
    unsupported = widgets.Checkbox(value=True, description="30th sleeper unsupported")
    label = widgets.Label()
    label.add_class(RESULT_CLASS)
    figure, view, image = new_figure((7, 4.6))
    ax_h, ax_e = figure.subplots(2, 1)
    (hist,) = ax_h.plot([0.0, 1.0], [0.0, 0.0])
    (env,) = ax_e.plot([0.0, 1.0], [0.0, 0.0], "o-", ms=2)
    ax_h.set_xlabel("first axle position x (m)")
    ax_h.set_ylabel("rail deflection over\nsleeper 30 (mm)")
    ax_e.set_xlabel("sleeper")
    ax_e.set_ylabel("max rail\ndeflection (mm)")
    for ax in (ax_h, ax_e):
        ax.invert_yaxis()
        ax.grid(alpha=0.4)
    last = {}
    parts = PassageParts(speed, pad, gap, unsupported, label, hist, env, figure, last)

    def update(change=None):
        sc = passage_scenario(speed.value, pad.value, unsupported.value, gap.value)
        res = simulate(sc)
        last["result"] = res
        w = res.channel(res.channels[0])
        hist.set_data(res.first_axle_x_m, w)
        env.set_data(np.arange(1, len(res.sleeper_x_m) + 1), res.max_rail_deflection_m * 1e3)
        for ax, line in ((ax_h, hist), (ax_e, env)):
            x, y = line.get_data()
            ax.set_xlim(float(np.min(x)), float(np.max(x)))
            grow_to_fit(ax, y)
        label.value = (f"max rail deflection over sleeper 30 = {w.max():.3f} mm; "
                       f"contact force {res.contact_force_N.min() / 1e3:.1f} to "
                       f"{res.contact_force_N.max() / 1e3:.1f} kN; {res.n_steps} steps in {res.wall_s:.2f} s")
        redraw(figure, image)

    for w in (speed, pad, gap, unsupported):
        w.observe(update, names="value")
    update()
    box = widgets.VBox([speed, pad, unsupported, gap, label, view])
    box.parts = parts
    return box
