"""The Timoshenko displacement interpolation of railedu.elements equals the derived one."""
import numpy as np
import pytest
import sympy as sp

from railedu import elements
from railedu.derive import timoshenko


@pytest.mark.parametrize("phi", [0.0, 0.7, 3.6, 14.6])
def test_timoshenko_shape_equals_derivation(phi):
    N_w, _ = timoshenko.interdependent_shape_functions()
    E, I, G, A, kappa = (timoshenko.sp.Symbol(n, positive=True) for n in ("E", "I", "G", "A", "kappa"))
    syms = {s.name: s for s in set().union(*[e.free_symbols for e in N_w])}
    L = 0.3
    EI = 6.6e6
    # choose G so that Phi = 12 EI / (kappa G A L^2) takes the wanted value (kappa = A = 1)
    values = {syms["L"]: L, syms["E"]: EI, syms["I"]: 1.0, syms["kappa"]: 1.0, syms["A"]: 1.0}
    values[syms["G"]] = 12 * EI / (phi * L**2) if phi > 0 else 1e30
    f = sp.lambdify(syms["x"], N_w.subs(values), "numpy")
    for x in np.linspace(0, L, 7):
        np.testing.assert_allclose(np.ravel(f(x)).astype(float), elements.timoshenko_shape(x, L, phi),
                                   rtol=1e-9, atol=1e-12)


def test_timoshenko_winkler_bed_matrix_tends_to_eb():
    np.testing.assert_allclose(elements.consistent_foundation(6e7, 0.3, 1e-12),
                               elements.foundation_stiffness(6e7, 0.3), rtol=1e-9)
