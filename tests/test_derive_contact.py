"""Hertz contact linearised about the static load: derivation, physics, numeric twin."""
import numpy as np
import pytest

sp = pytest.importorskip("sympy", reason="sympy missing: derivations NOT tested")

from railedu import contact
from railedu.derive import hertz_linearisation, hertz_numbers
from railedu.derive.contact import C_H, P, d
from railedu.presets import ZAKERI_HERTZ_N_per_m1_5

H = hertz_linearisation()


def test_static_indentation_and_tangent_stiffness():
    assert sp.simplify(H.force.subs(d, H.static_closure) - P) == 0          # F(d0) = P
    want = sp.Rational(3, 2) * C_H**sp.Rational(2, 3) * P**sp.Rational(1, 3)
    assert sp.simplify(H.stiffness_at_load - want) == 0
    # 002 Eq. (20) writes the same stiffness in terms of the indentation: 3/2 C_H d^(1/2)
    eq20 = sp.Rational(3, 2) * C_H * sp.sqrt(H.static_closure)
    assert sp.simplify(sp.powdenest(eq20 - H.stiffness_at_load, force=True)) == 0


@pytest.mark.parametrize("load_N", [97.9e3, 81.75e3])     # 002 wagon and 001 locomotive wheels
def test_numbers_for_the_seed_wheel_loads(load_N):
    h = hertz_numbers(ZAKERI_HERTZ_N_per_m1_5, load_N)
    # round trip through the nonlinear law: F(d0) = P
    assert contact.hertz_force_N(h.static_closure_m, ZAKERI_HERTZ_N_per_m1_5) == pytest.approx(load_N, rel=1e-12)
    # a 3/2 power law: tangent stiffness = 1.5 x secant stiffness P / d0
    assert h.stiffness_N_per_m == pytest.approx(1.5 * load_N / h.static_closure_m, rel=1e-12)
    # slope of the law itself by central differences (h = 1e-4 d0: error ~ 1e-9 relative)
    step = 1e-4 * h.static_closure_m
    slope = (contact.hertz_force_N(h.static_closure_m + step, ZAKERI_HERTZ_N_per_m1_5)
             - contact.hertz_force_N(h.static_closure_m - step, ZAKERI_HERTZ_N_per_m1_5)) / (2 * step)
    assert h.stiffness_N_per_m == pytest.approx(slope, rel=1e-7)
    # magnitudes a wheel-rail contact has: ~0.1 mm indentation, ~1.5 GN/m
    assert 50e-6 < h.static_closure_m < 150e-6
    assert 1e9 < h.stiffness_N_per_m < 2e9


def test_numeric_contact_functions_equal_the_derivation():
    rng = np.random.default_rng(13)
    for _ in range(20):
        C, load = rng.uniform(5e10, 2e11), rng.uniform(1e3, 2e5)
        h = hertz_numbers(C, load)
        assert contact.hertz_static_closure_m(load, C) == pytest.approx(h.static_closure_m, rel=1e-12)
        assert contact.hertz_linear_stiffness_N_per_m(load, C) == pytest.approx(h.stiffness_N_per_m, rel=1e-12)


def test_the_K_H_printed_in_002_table_1_is_not_the_linearised_hertz_stiffness():
    # 002 Table 1 prints K_H = 108.7e3 N/m next to C_H = 1e11 N/m^1.5. The load that would
    # give that tangent stiffness is P = (K_H / (1.5 C_H^(2/3)))^3 ~ 1e-7 N: no wheel load.
    printed = 108.7e3
    P_needed = float(sp.solve(sp.Eq(H.stiffness_at_load.subs(C_H, ZAKERI_HERTZ_N_per_m1_5), printed), P)[0])
    assert P_needed < 1.0
    # for the wagon's 97.9 kN the derived stiffness is ~1e4 times the printed value
    assert hertz_numbers(ZAKERI_HERTZ_N_per_m1_5, 97.9e3).stiffness_N_per_m > 1e4 * printed
