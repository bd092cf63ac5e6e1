"""Headless: the coupled-model explorer re-runs the solver when a slider moves."""
import numpy as np
import pytest

from railedu.solver import simulate
from railedu.widgets import passage_explorer
from railedu.widgets.passage import passage_scenario


def test_pad_slider_changes_plot_to_library_result():
    box = passage_explorer()
    p = box.parts
    before = np.array(p.history_line.get_ydata())
    p.pad_slider.value = 120.0
    after = np.array(p.history_line.get_ydata())
    assert after.max() > before.max()                         # softer pad, deeper bowl (002 Table 4)
    ref = simulate(passage_scenario(100.0, 120.0, True, 0.0))
    np.testing.assert_allclose(after, ref.channel(ref.channels[0]), rtol=1e-12)
    assert f"{after.max():.3f} mm" in p.result_label.value


def test_support_checkbox_and_gap():
    box = passage_explorer()
    p = box.parts
    uns = p.last["result"].max_rail_deflection_m[29]
    p.gap_slider.value = 0.3
    partial = p.last["result"].max_rail_deflection_m[29]
    p.unsupported_box.value = False
    full = p.last["result"].max_rail_deflection_m[29]
    assert full < partial < uns
