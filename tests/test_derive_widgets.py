"""Headless checks of the derivation widgets: moving a slider in Python changes the plotted
data to what the library computes (the widgets add no physics of their own)."""
import re
from dataclasses import replace

import numpy as np
import pytest

pytest.importorskip("ipywidgets", reason="ipywidgets missing: widgets NOT tested")
pytest.importorskip("sympy", reason="sympy missing: derivation widgets NOT tested")

from railedu import elements
from railedu.presets import field_locomotive, zakeri2020_wagon
from railedu.vehicle import vehicle_model
from railedu.widgets.hermite import hermite_load_explorer
from railedu.widgets.vehicle_modes import vehicle_modes_explorer

pytestmark = pytest.mark.filterwarnings(
    "ignore:Passing unrecognized arguments to super\\(Toolbar\\):DeprecationWarning")


def test_hermite_slider_moves_the_markers_and_bars_to_the_shape_function_values():
    box = hermite_load_explorer(element_length_m=0.3, position=0.3)
    p = box.parts
    before = np.array(p.markers.get_ydata(), dtype=float)
    label_before = p.label.value
    picture_before = p.image.value if p.image is not None else None
    p.position_slider.value = 0.8
    after = np.array(p.markers.get_ydata(), dtype=float)
    assert not np.allclose(before, after)
    want = elements.hermite_shape(0.8 * 0.3, 0.3) / np.array([1, 0.3, 1, 0.3])
    np.testing.assert_allclose(after, want, rtol=1e-12)
    np.testing.assert_allclose([b.get_height() for b in p.bars], want, rtol=1e-12)
    assert np.allclose(p.markers.get_xdata(), 0.8) and np.allclose(p.load_line.get_xdata(), 0.8)
    assert p.label.value != label_before
    if picture_before is not None:
        assert p.image.value != picture_before
    # the nodal forces printed add up to the unit load (3 decimals printed)
    F = [float(v) for v in re.findall(r"F_[ij] = ([-\d.]+)", p.label.value)]
    assert abs(sum(F) - 1.0) <= 1e-3


@pytest.mark.parametrize("name, preset", [("zakeri2020_wagon", zakeri2020_wagon),
                                          ("field_locomotive", field_locomotive)])
def test_vehicle_slider_changes_the_modes_to_what_vehicle_model_gives(name, preset):
    box = vehicle_modes_explorer(name)
    p = box.parts
    titles_before = [ax.get_title() for ax in p.axes]
    drawn = lambda: np.concatenate([np.ravel(ln.get_ydata()) for ln in
                                    list(p.carbody_lines) + [b for pair in p.bogie_lines for b in pair]])
    drawn_before = drawn()
    p.secondary_slider.value = p.secondary_slider.value * 2
    p.primary_slider.value = p.primary_slider.value * 0.5
    v = replace(preset(), primary_k_N_per_m=p.primary_slider.value * 1e6,
                secondary_k_N_per_m=p.secondary_slider.value * 1e6)
    want = vehicle_model(v).natural_frequencies_hz()
    shown = [float(f) for f in re.findall(r"([\d.]+)", p.label.value.split(":")[1])]
    # the label prints 3 decimals: agree to half the last digit
    assert np.all(np.abs(np.array(shown) - want) <= 5e-4)
    titles = [ax.get_title() for ax in p.axes]
    assert titles != titles_before
    assert titles[0] == f"mode 1: {want[0]:.2f} Hz"
    # every drawn mode is the library's side view of the new vehicle, at the drawing scale
    from railedu.derive.vehicle_eom import mode_side_view, vehicle_equations, vehicle_modes
    modes = vehicle_modes(vehicle_equations(name), v)
    for k in range(6):
        view = mode_side_view(modes, v, k)
        scale = 0.4 / max(np.abs(view.carbody_z).max(), np.abs(view.bogie_z).max())
        np.testing.assert_allclose(p.carbody_lines[k].get_ydata(), scale * view.carbody_z,
                                   rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(p.bogie_lines[k][0].get_ydata(), 1 + scale * view.bogie_z[0],
                                   rtol=1e-9, atol=1e-12)
    assert not np.allclose(drawn_before, drawn())
