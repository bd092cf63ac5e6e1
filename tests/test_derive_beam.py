"""Beam element matrices from energy: equal to 002 Eqs. (10)-(11) exactly, physically
right (rigid motions, exact cantilever), and equal to the numeric railedu.elements."""
import numpy as np
import pytest

sp = pytest.importorskip("sympy", reason="sympy missing: derivations NOT tested")

from railedu import elements
from railedu.derive import beam_element, foundation_matrix, numeric_function, point_load_vector
from railedu.derive.beam import E, I, a, k, m, seed002_eq10_eq11
from railedu.derive.shape import L

EL = beam_element()
TRANSLATION = sp.Matrix([1, 0, 1, 0])
ROTATION = sp.Matrix([0, 1, L, 1])      # w = x: slope 1 at both nodes, w_j = L


def test_stiffness_and_mass_equal_002_eqs_10_and_11_exactly():
    K10, M11 = seed002_eq10_eq11()
    assert sp.simplify(EL.K - K10) == sp.zeros(4, 4)
    assert sp.simplify(EL.M - M11) == sp.zeros(4, 4)


def test_rigid_motions_store_no_strain_energy():
    assert sp.simplify(EL.K * TRANSLATION) == sp.zeros(4, 1)
    assert sp.simplify(EL.K * ROTATION) == sp.zeros(4, 1)


def test_rigid_translation_carries_the_whole_element_mass():
    # kinetic energy of a unit velocity: 1/2 (m L) 1^2, so r^T M r = m L exactly
    assert sp.simplify((TRANSLATION.T * EL.M * TRANSLATION)[0] - m * L) == 0
    # rotation about node i: int m x^2 dx = m L^3 / 3 (second moment of the mass)
    assert sp.simplify((ROTATION.T * EL.M * ROTATION)[0] - m * L**3 / 3) == 0


def test_single_element_cantilever_is_exact():
    # clamped at node i, tip load P at node j: w_tip = P L^3 / (3 EI), theta_tip = P L^2 / (2 EI)
    # (cubic deflection, so the Hermite element is exact; Gere & Timoshenko, Mechanics of Materials)
    P = sp.Symbol("P", positive=True)
    u = EL.K[2:, 2:].LUsolve(sp.Matrix([P, 0]))
    assert sp.simplify(u[0] - P * L**3 / (3 * E * I)) == 0
    assert sp.simplify(u[1] - P * L**2 / (2 * E * I)) == 0


def test_foundation_matrix_is_the_consistent_mass_pattern_and_carries_k_L():
    Kf = foundation_matrix()
    assert sp.simplify(Kf - EL.M.subs(m, k)) == sp.zeros(4, 4)
    # a uniform settlement of 1 m pushes back with k L [N]: r^T K_f r = k L
    assert sp.simplify((TRANSLATION.T * Kf * TRANSLATION)[0] - k * L) == 0


def test_point_load_vector_balances_force_and_moment():
    f = point_load_vector()
    assert sp.simplify(f[0] + f[2] - 1) == 0              # nodal forces add up to the unit load
    # moment about node i: nodal moments + L * force at j = a * 1
    assert sp.simplify(f[1] + f[3] + L * f[2] - a) == 0
    assert point_load_vector(0) == sp.Matrix([1, 0, 0, 0])


@pytest.mark.parametrize("which", ["stiffness", "mass", "foundation"])
def test_numeric_elements_equal_the_derivation(which):
    rng = np.random.default_rng(7)
    if which == "stiffness":
        f = numeric_function(EL.K, (E, I, L))
        numeric = lambda p, L_m: elements.beam_stiffness(p[0] * p[1], L_m)
        draw = lambda: (rng.uniform(1e10, 3e11), rng.uniform(1e-6, 1e-4))
    elif which == "mass":
        f = numeric_function(EL.M, (m, L))
        numeric = lambda p, L_m: elements.beam_mass(p[0], L_m)
        draw = lambda: (rng.uniform(20.0, 80.0),)
    else:
        f = numeric_function(foundation_matrix(), (k, L))
        numeric = lambda p, L_m: elements.foundation_stiffness(p[0], L_m)
        draw = lambda: (rng.uniform(1e7, 2e8),)
    for _ in range(25):
        p, L_m = draw(), rng.uniform(0.05, 1.5)
        want, got = f(*p, L_m), numeric(p, L_m)
        # same rational numbers, different order of operations: rounding only
        assert np.max(np.abs(got - want)) <= 1e-12 * np.max(np.abs(want))


def test_numeric_load_vector_equals_the_derivation():
    f = numeric_function(point_load_vector(), (a, L))
    rng = np.random.default_rng(11)
    for _ in range(20):
        L_m = rng.uniform(0.1, 1.0)
        a_m = rng.uniform(0.0, L_m)
        np.testing.assert_allclose(elements.hermite_shape(a_m, L_m), f(a_m, L_m).ravel(),
                                   rtol=1e-12, atol=1e-12 * L_m)
