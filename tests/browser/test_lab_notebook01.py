"""Notebook 01 as a student sees it: JupyterLab in headless Chromium, run all cells, move the
track-modulus slider with the keyboard, and check that the label shows what railedu.boef
gives for the new value (computed here, independently of the widget) and that the plot
pixels changed."""
import re
import time

import pytest

from labharness import KERNEL_PRINT_JS, RUN_ALL_JS, WAIT_FOR_IDLE_KERNEL_JS, changed_pixel_fraction
from railedu import boef

NOTEBOOK = "01_beam_on_elastic_foundation.ipynb"
# the explorer cell of notebook 01: EI = 6.4 MN m^2, k = 50 MPa, P = 100 kN; k step 5 MPa
EI_NM2, START_MODULUS_MPA, LOAD_N, STEP_MPA = 6.4e6, 50.0, 100e3, 5.0
KEY_PRESSES = 4


def label_numbers(text):
    match = re.fullmatch(r"max deflection = ([\d.]+) mm, characteristic length = ([\d.]+) m, "
                         r"max moment = ([\d.]+) kN m", text.strip())
    return tuple(float(g) for g in match.groups()) if match else None


def expected_numbers(modulus_MPa):
    k = modulus_MPa * 1e6
    return (boef.max_static_deflection_m(LOAD_N, EI_NM2, k) * 1e3,
            boef.characteristic_length_m(EI_NM2, k),
            boef.max_bending_moment_Nm(LOAD_N, EI_NM2, k) / 1e3)


def shows(text, modulus_MPa):
    """Label agrees with railedu.boef to half the last printed digit (3, 3, 2 decimals)."""
    shown = label_numbers(text)
    return shown is not None and all(
        abs(s - e) <= half for s, e, half in zip(shown, expected_numbers(modulus_MPa),
                                                  (5e-4, 5e-4, 5e-3)))


def wait_for_label(page, label, modulus_MPa, timeout_s=30.0):
    """Poll the rendered label until it shows the numbers for modulus_MPa."""
    label.wait_for(timeout=timeout_s * 1000)
    label.scroll_into_view_if_needed()      # Lab does not render text of cells out of view
    deadline = time.monotonic() + timeout_s
    while not shows(label.inner_text(), modulus_MPa) and time.monotonic() < deadline:
        page.wait_for_timeout(100)
    assert shows(label.inner_text(), modulus_MPa), (
        f"label {label.inner_text()!r}, expected numbers {expected_numbers(modulus_MPa)}")


@pytest.mark.browser
def test_modulus_slider_updates_label_and_plot(lab_server, browser_context):
    started = time.monotonic()
    page = browser_context.new_page()
    page_errors = []
    page.on("pageerror", lambda error: page_errors.append(str(error)))

    page.goto(lab_server.url(NOTEBOOK))
    page.wait_for_function("() => window.jupyterapp !== undefined", timeout=60_000)
    assert page.evaluate(WAIT_FOR_IDLE_KERNEL_JS, 60_000) == "idle", lab_server.log_text()

    cell_errors = page.evaluate(RUN_ALL_JS)
    assert cell_errors == [], f"notebook cells failed in JupyterLab: {cell_errors}"
    assert page.evaluate(WAIT_FOR_IDLE_KERNEL_JS, 60_000) == "idle"

    label = page.locator(".railedu-result")
    wait_for_label(page, label, START_MODULUS_MPA)
    explorer = page.locator(".widget-vbox", has=label).first
    plot = explorer.locator(".jupyter-matplotlib-canvas-container canvas").first
    plot.wait_for(timeout=30_000)
    plot.scroll_into_view_if_needed()
    page.wait_for_timeout(600)                     # let the first frame land
    plot_before = plot.screenshot()

    handle = page.locator(".railedu-slider-modulus .noUi-handle")
    handle.focus()
    for _ in range(KEY_PRESSES):
        page.keyboard.press("ArrowRight")
    new_modulus = START_MODULUS_MPA + KEY_PRESSES * STEP_MPA

    wait_for_label(page, label, new_modulus)
    readout = page.locator(".railedu-slider-modulus .widget-readout")
    assert readout.inner_text().strip() == f"{new_modulus:.0f}"

    page.wait_for_timeout(700)                     # ipympl sends the new frame after the label
    fraction = changed_pixel_fraction(plot_before, plot.screenshot())
    assert fraction > 0.001, f"plot pixels hardly changed ({fraction:.5f})"

    kernel_value = page.evaluate(KERNEL_PRINT_JS, "print(explorer.parts.modulus_slider.value)")
    assert float(kernel_value) == new_modulus
    assert page_errors == []
    page.close()
    print(f"browser test body took {time.monotonic() - started:.1f} s")
