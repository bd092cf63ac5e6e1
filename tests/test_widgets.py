"""Headless checks of the widgets: moving a slider in Python changes the label and the
plotted data to what railedu.boef computes (the widgets add no physics of their own)."""
import re

import matplotlib
import numpy as np
import pytest

from railedu import boef
from railedu.widgets import explorer_plot_data, winkler_explorer

# ipympl 0.10 passes an argument that traitlets deprecates when it builds its toolbar
pytestmark = pytest.mark.filterwarnings(
    "ignore:Passing unrecognized arguments to super\\(Toolbar\\):DeprecationWarning")


def label_numbers(text):
    """(max deflection mm, characteristic length m, max moment kN m) from the label."""
    match = re.fullmatch(r"max deflection = ([\d.]+) mm, characteristic length = ([\d.]+) m, "
                         r"max moment = ([\d.]+) kN m", text)
    assert match, f"unexpected label text: {text!r}"
    return tuple(float(g) for g in match.groups())


def expected(EI_MNm2, modulus_MPa, load_kN):
    EI, k, P = EI_MNm2 * 1e6, modulus_MPa * 1e6, load_kN * 1e3
    return (boef.max_static_deflection_m(P, EI, k) * 1e3, boef.characteristic_length_m(EI, k),
            boef.max_bending_moment_Nm(P, EI, k) / 1e3)


def check_explorer_follows_sliders(explorer):
    parts = explorer.parts
    before = explorer_plot_data(explorer)
    label_before = parts.result_label.value
    parts.modulus_slider.value = 120.0
    parts.load_slider.value = 150.0
    parts.EI_slider.value = 8.0
    after = explorer_plot_data(explorer)

    assert parts.result_label.value != label_before
    # the label prints 3, 3 and 2 decimals: agree to half the last printed digit
    for shown, want, half_digit in zip(label_numbers(parts.result_label.value),
                                       expected(8.0, 120.0, 150.0), (5e-4, 5e-4, 5e-3)):
        assert abs(shown - want) <= half_digit
    assert not np.allclose(before.deflection_mm, after.deflection_mm)
    EI, k, P = 8.0e6, 120e6, 150e3
    np.testing.assert_allclose(after.deflection_mm,
                               boef.static_deflection_m(after.x_m, P, EI, k) * 1e3, rtol=1e-12)
    np.testing.assert_allclose(after.moment_kNm,
                               boef.bending_moment_Nm(after.x_m, P, EI, k) / 1e3, rtol=1e-12)
    # the plot's axis follows the data (else a bigger deflection would leave the frame)
    low, high = sorted(parts.deflection_line.axes.get_ylim())
    assert low <= after.deflection_mm.min() and after.deflection_mm.max() <= high


def test_explorer_without_ipympl_updates_label_line_and_picture():
    explorer = winkler_explorer()
    assert explorer.parts.image is not None          # agg backend: a PNG in an Image widget
    picture_before = explorer.parts.image.value
    assert "railedu-result" in explorer.parts.result_label._dom_classes
    check_explorer_follows_sliders(explorer)
    assert explorer.parts.image.value != picture_before


def test_explorer_with_ipympl_uses_the_live_canvas():
    pytest.importorskip("ipympl", reason="ipympl not installed: live-canvas path not tested")
    import matplotlib.pyplot as plt
    previous = matplotlib.get_backend()
    plt.switch_backend("module://ipympl.backend_nbagg")
    try:
        explorer = winkler_explorer()
        assert explorer.parts.image is None
        assert explorer.children[-1] is explorer.parts.figure.canvas
        check_explorer_follows_sliders(explorer)
        plt.close(explorer.parts.figure)
    finally:
        plt.switch_backend(previous)


def test_two_explorers_do_not_share_state():
    first, second = winkler_explorer(), winkler_explorer()
    first.parts.modulus_slider.value = 150.0
    assert label_numbers(second.parts.result_label.value) != label_numbers(
        first.parts.result_label.value)
    np.testing.assert_allclose(
        explorer_plot_data(second).deflection_mm,
        boef.static_deflection_m(explorer_plot_data(second).x_m, 100e3, 6.4e6, 50e6) * 1e3,
        rtol=1e-12)
