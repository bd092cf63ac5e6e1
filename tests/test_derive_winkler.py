"""The Winkler point-load solution from sympy's dsolve equals railedu.boef."""
import numpy as np
import pytest

sp = pytest.importorskip("sympy", reason="sympy missing: derivations NOT tested")

from railedu import boef
from railedu.derive import numeric_function, winkler_point_load
from railedu.derive.winkler import EI, P, beta, k, x
from railedu.presets import winkler_teaching_track

SOL = winkler_point_load()
w = SOL.deflection


def test_solution_satisfies_the_equation_and_the_three_conditions():
    assert sp.simplify(EI * sp.diff(w, x, 4) + k * w) == 0
    assert sp.simplify(sp.diff(w, x).subs(x, 0)) == 0                     # symmetry
    assert sp.simplify(EI * sp.diff(w, x, 3).subs(x, 0) - P / 2) == 0     # half the load each side
    assert sp.limit(w, x, sp.oo) == 0                                       # decay


def test_springs_carry_the_whole_load():
    # vertical equilibrium: 2 int_0^inf k w dx = P
    assert sp.simplify(2 * sp.integrate(k * SOL.deflection_in_beta.subs(EI, k / (4 * beta**4)),
                                        (x, 0, sp.oo)) - P) == 0


def test_decay_rate_is_beta_and_its_inverse_the_characteristic_length():
    assert sp.simplify(SOL.beta - (k / (4 * EI))**sp.Rational(1, 4)) == 0
    assert sp.simplify(SOL.characteristic_length * SOL.beta - 1) == 0


@pytest.mark.parametrize("EI_Nm2, modulus", [
    (2.06e11 * 3.22e-5, winkler_teaching_track().winkler_modulus_N_per_m2),  # 002 rail, its track modulus
    (2.1e11 * 3.055e-5, 50e6),                                                # UIC60 on 50 MPa
])
def test_equals_boef_at_several_points(EI_Nm2, modulus):
    f = numeric_function(w, (x, P, EI, k))
    x_m = np.array([0.0, 0.1, 0.5, 1.0, 2.0, 2.5, 4.0, 7.0])
    want = boef.static_deflection_m(x_m, 97.9e3, EI_Nm2, modulus)
    got = f(x_m, 97.9e3, EI_Nm2, modulus)
    # two algebraic forms (sqrt(2) sin(bx + pi/4) vs cos + sin): rounding of the largest value
    assert np.max(np.abs(got - want)) <= 1e-12 * want[0]
    L = float(SOL.characteristic_length.subs({EI: EI_Nm2, k: modulus}))
    assert L == pytest.approx(boef.characteristic_length_m(EI_Nm2, modulus), rel=1e-12)
