"""Timoshenko element from the energy with shear, tied to railedu.elements, and the
pinned-pinned rail mode that shows when shear matters."""
import numpy as np
import pytest

sp = pytest.importorskip("sympy", reason="sympy missing: derivations NOT tested")
from scipy.linalg import eigh

from railedu import elements
from railedu.derive import beam_element, numeric_function, pinned_pinned_frequencies_hz
from railedu.derive.beam import E, I, m
from railedu.derive.shape import L, x
from railedu.derive.timoshenko import (A, G, Phi, in_terms_of_phi, interdependent_shape_functions,
                                       kappa, rho_I, timoshenko_element)
from railedu.presets import zakeri2020_track

EL = timoshenko_element()
RAIL = zakeri2020_track().rail      # 002 Table 1 rail; kappa G A and rho I from railedu.track.Rail


def test_shape_functions_solve_the_homogeneous_equations_and_take_the_nodal_values():
    N_w, N_psi = interdependent_shape_functions()
    kGA = kappa * G * A
    for i in range(4):
        shear = kGA * (sp.diff(N_w[i], x) - N_psi[i])
        assert sp.simplify(sp.diff(shear, x)) == 0
        assert sp.simplify(E * I * sp.diff(N_psi[i], x, 2) + shear) == 0
        values = [N_w[i].subs(x, 0), N_psi[i].subs(x, 0), N_w[i].subs(x, L), N_psi[i].subs(x, L)]
        assert [sp.simplify(v) for v in values] == [int(i == j) for j in range(4)]


def test_stiffness_in_terms_of_phi_is_the_textbook_matrix():
    # Przemieniecki 1968, Eq. (5.116): EI/((1+Phi) L^3) [[12, 6L, -12, 6L], [6L, (4+Phi)L^2, ...]]
    textbook = E * I / ((1 + Phi) * L**3) * sp.Matrix([
        [12, 6 * L, -12, 6 * L], [6 * L, (4 + Phi) * L**2, -6 * L, (2 - Phi) * L**2],
        [-12, -6 * L, 12, -6 * L], [6 * L, (2 - Phi) * L**2, -6 * L, (4 + Phi) * L**2]])
    assert sp.simplify(in_terms_of_phi(EL.K) - textbook) == sp.zeros(4, 4)


def test_cantilever_tip_deflection_has_the_bending_and_the_shear_part():
    # exact Timoshenko cantilever: w_tip = P L^3 / (3 EI) + P L / (kappa G A)
    P = sp.Symbol("P", positive=True)
    u = EL.K[2:, 2:].LUsolve(sp.Matrix([P, 0]))
    assert sp.simplify(u[0] - (P * L**3 / (3 * E * I) + P * L / (kappa * G * A))) == 0


def test_tends_to_euler_bernoulli_as_shear_stiffness_grows():
    eb = beam_element()
    assert sp.simplify(EL.K.applyfunc(lambda e: sp.limit(e, G, sp.oo)) - eb.K) == sp.zeros(4, 4)
    M_no_shear = EL.M.subs(rho_I, 0).applyfunc(lambda e: sp.limit(e, G, sp.oo))
    assert sp.simplify(M_no_shear - eb.M) == sp.zeros(4, 4)


def test_numeric_timoshenko_matrices_equal_the_derivation():
    fK = numeric_function(EL.K, (E, I, kappa, G, A, L))
    fM = numeric_function(EL.M, (m, rho_I, E, I, kappa, G, A, L))
    rng = np.random.default_rng(3)
    for _ in range(25):
        EI, kGA = rng.uniform(1e6, 1e7), rng.uniform(5e7, 1e9)
        mass, rhoI, L_m = rng.uniform(40, 70), rng.uniform(0.05, 0.5), rng.uniform(0.02, 0.6)
        # E = EI, I = 1, kappa = G = 1, A = kGA: the matrices depend on the products only
        Ks, Ms = fK(EI, 1, 1, 1, kGA, L_m), fM(mass, rhoI, EI, 1, 1, 1, kGA, L_m)
        Kn = elements.timoshenko_stiffness(EI, kGA, L_m)
        Mn = elements.timoshenko_mass(mass, rhoI, EI, kGA, L_m)
        assert np.max(np.abs(Kn - Ks)) <= 1e-12 * np.max(np.abs(Ks))
        assert np.max(np.abs(Mn - Ms)) <= 1e-12 * np.max(np.abs(Ms))


def test_numeric_timoshenko_tends_to_numeric_euler_bernoulli():
    EI, L_m = RAIL.EI_Nm2, 0.3
    for kGA in (1e12, 1e14):
        # Phi = 12 EI / (kGA L^2) ~ 9e-4 / 9e-6: K differs from EB by a factor ~ Phi
        phi = elements.shear_parameter(EI, kGA, L_m)
        Kt = elements.timoshenko_stiffness(EI, kGA, L_m)
        Kb = elements.beam_stiffness(EI, L_m)
        assert np.max(np.abs(Kt - Kb)) <= 2 * phi * np.max(np.abs(Kb))


def _fe_pinned_span_hz(span_m, n_el, timoshenko):
    """Lowest frequency of a span with w = 0 at both ends (rotations free), by FE."""
    L_m = span_m / n_el
    if timoshenko:
        ke = elements.timoshenko_stiffness(RAIL.EI_Nm2, RAIL.shear_stiffness_N, L_m)
        me = elements.timoshenko_mass(RAIL.mass_kg_per_m, RAIL.rotary_inertia_kg_m, RAIL.EI_Nm2,
                                      RAIL.shear_stiffness_N, L_m)
    else:
        ke, me = elements.beam_stiffness(RAIL.EI_Nm2, L_m), elements.beam_mass(RAIL.mass_kg_per_m, L_m)
    n = 2 * (n_el + 1)
    K, M = np.zeros((n, n)), np.zeros((n, n))
    for e in range(n_el):
        d = slice(2 * e, 2 * e + 4)
        K[d, d] += ke
        M[d, d] += me
    free = [i for i in range(n) if i not in (0, n - 2)]
    lam = eigh(K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True)
    return np.sqrt(lam[0]) / (2 * np.pi)


def test_pinned_pinned_frequency_of_a_0_6_m_span():
    a = 0.6          # 002 Section 5: sleepers 60 cm apart
    f = pinned_pinned_frequencies_hz(a, RAIL.EI_Nm2, RAIL.shear_stiffness_N, RAIL.mass_kg_per_m,
                                     RAIL.rotary_inertia_kg_m)
    # Euler-Bernoulli: omega = (pi/a)^2 sqrt(EI/m) (simply supported beam, any text)
    f_eb = (np.pi / a) ** 2 * np.sqrt(RAIL.EI_Nm2 / RAIL.mass_kg_per_m) / (2 * np.pi)
    assert f.euler_bernoulli_hz[0] == pytest.approx(f_eb, rel=1e-12)
    # measured and computed pinned-pinned resonances of 0.6 m spans are ~1 kHz (Knothe and
    # Grassie 1993 report 900-1100 Hz for UIC60-like rails): Timoshenko lands there, EB does not
    assert 900.0 < f.timoshenko_hz[0] < 1200.0
    assert f.euler_bernoulli_hz[0] > 1.3 * f.timoshenko_hz[0]
    # shear, not rotary inertia, makes most of the difference (rho_I = 0 is still far below EB)
    assert f.shear_only_hz[0] < 0.8 * f.euler_bernoulli_hz[0]
    # the numeric elements, assembled on the span, converge to both closed forms
    assert _fe_pinned_span_hz(a, 32, timoshenko=False) == pytest.approx(f_eb, rel=1e-6)
    n_el = np.array([8, 16, 32, 64])
    err = np.array([_fe_pinned_span_hz(a, n, timoshenko=True) / f.timoshenko_hz[0] - 1 for n in n_el])
    # the interdependent element carries a constant shear force (hence shear strain) per
    # element: energy-norm error O(h), eigenvalue error its square, O(h^2) (EB: curvature
    # linear per element, O(h^4): 32 elements are within 1e-6 above)
    rate = -np.polyfit(np.log(n_el), np.log(err), 1)[0]
    assert 1.8 < rate < 2.2
    assert np.all(err > 0)            # Rayleigh-Ritz: a conforming FE model is too stiff
    assert err[-1] < 1e-4


def test_shear_matters_only_at_short_wavelengths():
    # mode n of a span a has the wavelength 2a/n: a long span is a long wave
    ratios = []
    for span in (10.0, 3.0, 0.6, 0.2):
        f = pinned_pinned_frequencies_hz(span, RAIL.EI_Nm2, RAIL.shear_stiffness_N,
                                         RAIL.mass_kg_per_m, RAIL.rotary_inertia_kg_m, modes=1)
        ratios.append(f.timoshenko_hz[0] / f.euler_bernoulli_hz[0])
    # correction ~ 1 - (EI/kGA + rho_I/m)(pi/a)^2 / 2 for long waves: 20 m wave -> < 1 %
    assert ratios[0] > 0.99
    assert all(r1 > r2 for r1, r2 in zip(ratios, ratios[1:]))      # falls as the wave shortens
    assert ratios[-1] < 0.5
