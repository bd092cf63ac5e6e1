"""Timoshenko beam: element matrices from energy with shear, and when shear matters.

Kinematics: w(x) [m] deflection (downward positive), psi(x) [rad] rotation of the cross
section (positive where the Euler-Bernoulli slope dw/dx is positive), shear strain
gamma = w' - psi.  Energies per element of length L [m]:

    U = 1/2 int_0^L [ EI (psi')^2 + kappa G A (w' - psi)^2 ] dx
    T = 1/2 int_0^L [ m (w_t)^2 + rho_I (psi_t)^2 ] dx

EI [N m^2], kappa G A [N] shear stiffness (kappa [-] shear coefficient, G [Pa], A [m^2]),
m [kg/m] mass per length, rho_I = rho I [kg m] rotary inertia per length.

Interpolation ("interdependent", Reddy 1997): w and psi are taken as the exact solution
of the *homogeneous* static equations

    (kappa G A (w' - psi))' = 0,     EI psi'' + kappa G A (w' - psi) = 0,

which a cubic w and a quadratic psi satisfy when three relations between their seven
coefficients hold; the four nodal values (w_i, psi_i, w_j, psi_j) fix the rest.  With
these shape functions K is exact for the static element and tends to 002 Eq. (10) as
kappa G A -> infinity; Phi = 12 EI / (kappa G A L^2).

Sources: J. N. Reddy, "On locking-free shear deformable beam finite elements",
Comput. Methods Appl. Mech. Eng. 149 (1997) 113-132; Z. Friedman and J. B. Kosmatka,
"An improved two-node Timoshenko beam finite element", Comput. Struct. 47 (1993) 473-481;
S. P. Timoshenko, Philos. Mag. 41 (1921) 744-746 (the beam equations);
for the pinned-pinned rail mode, K. Knothe and S. L. Grassie, Veh. Syst. Dyn. 22 (1993) 209-262.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp
from sympy.calculus.euler import euler_equations

from railedu.derive.beam import E, I, m
from railedu.derive.numeric import numeric_function
from railedu.derive.shape import L, integrate_over_element, x

kappa = sp.Symbol("kappa", positive=True)
G = sp.Symbol("G", positive=True)
A = sp.Symbol("A", positive=True)
rho_I = sp.Symbol("rho_I", nonnegative=True)
Phi = sp.Symbol("Phi", nonnegative=True)
t = sp.Symbol("t", real=True)
omega = sp.Symbol("omega", positive=True)
wavenumber = sp.Symbol("k_x", positive=True)

q = sp.Matrix(sp.symbols("w_i psi_i w_j psi_j", real=True))

SYMBOLS = {E: "Young's modulus [Pa]", I: "second moment of area [m^4]",
           kappa: "shear coefficient of the section [-]", G: "shear modulus [Pa]",
           A: "cross-section area [m^2]", m: "mass per unit length [kg/m]",
           rho_I: "rotary inertia per unit length, rho I [kg m]", L: "element length [m]",
           Phi: "shear parameter 12 EI / (kappa G A L^2) [-]", x: "distance from node i [m]"}


@dataclass(frozen=True)
class TimoshenkoElement:
    """N_w, N_psi (4x1 shape functions), K and M (4x4), as sympy expressions."""
    N_w: sp.Matrix
    N_psi: sp.Matrix
    K: sp.Matrix
    M: sp.Matrix
    dofs: sp.Matrix
    symbols: dict


@lru_cache(maxsize=None)
def interdependent_shape_functions() -> tuple[sp.Matrix, sp.Matrix]:
    """(N_w, N_psi) solved from the homogeneous Timoshenko equations and the nodal values."""
    a = sp.symbols("a0:4")
    b = sp.symbols("b0:3")
    w = sum(ai * x**p for p, ai in enumerate(a))
    psi = sum(bi * x**p for p, bi in enumerate(b))
    kGA = kappa * G * A
    shear = kGA * (sp.diff(w, x) - psi)
    field = [sp.diff(shear, x), E * I * sp.diff(psi, x, 2) + shear]
    identities = [c for eq in field for c in sp.Poly(sp.expand(eq), x).all_coeffs()]
    nodal = [w.subs(x, 0) - q[0], psi.subs(x, 0) - q[1], w.subs(x, L) - q[2], psi.subs(x, L) - q[3]]
    sol = sp.solve(identities + nodal, a + b, dict=True)[0]
    w_q, psi_q = sp.expand(w.subs(sol)), sp.expand(psi.subs(sol))
    N_w = sp.Matrix([sp.factor(w_q.coeff(qi)) for qi in q])
    N_psi = sp.Matrix([sp.factor(psi_q.coeff(qi)) for qi in q])
    return N_w, N_psi


def _with_phi(expr):
    """Replace G by 12 EI / (Phi kappa A L^2), i.e. kappa G A by 12 EI / (Phi L^2)."""
    return sp.factor(sp.sympify(expr).subs(G, 12 * E * I / (Phi * L**2 * kappa * A)))


@lru_cache(maxsize=None)
def timoshenko_element() -> TimoshenkoElement:
    """K [N/m, N, N m] and consistent M [kg, kg m, kg m^2] of the 2-node Timoshenko element.

    U = 1/2 q^T K q and T = 1/2 q_t^T M q_t give, entry by entry,

        K_ab = int EI N_psi,a' N_psi,b' + kappa G A (N_w,a' - N_psi,a)(N_w,b' - N_psi,b) dx
        M_ab = int m N_w,a N_w,b + rho_I N_psi,a N_psi,b dx

    The shape functions are first written with Phi (they are then polynomials in x
    with coefficients rational in Phi), integrated, and the result is returned in terms
    of E, I, kappa, G, A (``in_terms_of_phi`` shows it with Phi).
    """
    N_w, N_psi = (Nm.applyfunc(_with_phi) for Nm in interdependent_shape_functions())
    kGA = 12 * E * I / (Phi * L**2)
    bend = sp.diff(N_psi, x)
    shear = sp.diff(N_w, x) - N_psi
    K = sp.zeros(4, 4)
    M = sp.zeros(4, 4)
    for i in range(4):
        for j in range(i, 4):
            K[i, j] = K[j, i] = integrate_over_element(
                E * I * bend[i] * bend[j] + kGA * shear[i] * shear[j])
            M[i, j] = M[j, i] = integrate_over_element(m * N_w[i] * N_w[j]
                                                       + rho_I * N_psi[i] * N_psi[j])
    back = {Phi: 12 * E * I / (kappa * G * A * L**2)}
    K = K.applyfunc(lambda e: sp.factor(sp.factor(e).subs(back)))
    M = M.applyfunc(lambda e: sp.factor(sp.factor(e).subs(back)))
    return TimoshenkoElement(*interdependent_shape_functions(), K, M, q, dict(SYMBOLS))


def in_terms_of_phi(expr):
    """Rewrite kappa G A as 12 EI / (Phi L^2) to compare with the textbook form."""
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(_with_phi)
    return _with_phi(expr)


# --------------------------------------------------------------------- when shear matters

@lru_cache(maxsize=None)
def timoshenko_field_equations() -> tuple:
    """The two equations of motion, from Hamilton's principle on the energy densities.

        m w_tt - (kappa G A (w' - psi))' = 0
        rho_I psi_tt - (EI psi')' - kappa G A (w' - psi) = 0
    """
    w = sp.Function("w")(x, t)
    psi = sp.Function("psi")(x, t)
    density = (sp.Rational(1, 2) * (m * sp.diff(w, t)**2 + rho_I * sp.diff(psi, t)**2)
               - sp.Rational(1, 2) * (E * I * sp.diff(psi, x)**2
                                      + kappa * G * A * (sp.diff(w, x) - psi)**2))
    return tuple(euler_equations(density, [w, psi], [x, t])), (w, psi)


@lru_cache(maxsize=None)
def bending_wave_frequencies_squared() -> dict:
    """omega^2 [rad^2/s^2] of a free bending wave of wavenumber k_x [1/m], both theories.

    Put w = W sin(k_x x) cos(omega t), psi = Psi cos(k_x x) cos(omega t) into the field
    equations; a non-zero (W, Psi) needs det = 0, a quadratic in omega^2 whose lower root
    is the bending branch.  A span a pinned at both ends (w = 0 and EI psi' = 0) has
    exactly these waves with k_x = n pi / a: its n-th pinned-pinned mode.
    Returns {"euler_bernoulli": EI k^4 / m, "timoshenko": lower root, "matrix": 2x2}.
    """
    (eq_w, eq_psi), (w, psi) = timoshenko_field_equations()
    W, Psi = sp.symbols("W Psi")
    ansatz = {w: W * sp.sin(wavenumber * x) * sp.cos(omega * t),
              psi: Psi * sp.cos(wavenumber * x) * sp.cos(omega * t)}
    rows = []
    for eq, mode in ((eq_w, sp.sin(wavenumber * x)), (eq_psi, sp.cos(wavenumber * x))):
        lhs = sp.simplify((eq.lhs - eq.rhs).subs(ansatz).doit() / (mode * sp.cos(omega * t)))
        rows.append([sp.expand(lhs).coeff(W), sp.expand(lhs).coeff(Psi)])
    D = sp.Matrix(rows)
    lam = sp.Symbol("lambda", positive=True)
    # det = a lam^2 + b lam + c with a = m rho_I >= 0; the lower root written as
    # 2 c / (-b + sqrt(b^2 - 4 a c)) stays finite when rho_I -> 0 (shear only)
    a2, b1, c0 = sp.Poly(sp.expand(D.det().subs(omega, sp.sqrt(lam))), lam).all_coeffs()
    sign = sp.sign(a2 / (m * rho_I))
    a2, b1, c0 = (sp.expand(sign * c) for c in (a2, b1, c0))
    lower = 2 * c0 / (-b1 + sp.sqrt(sp.expand(b1**2 - 4 * a2 * c0)))
    kGA = kappa * G * A
    return {"euler_bernoulli": E * I * wavenumber**4 / m, "timoshenko": lower, "matrix": D,
            "kGA": kGA}


@dataclass(frozen=True)
class PinnedPinnedFrequencies:
    """Mode n of a rail span pinned at both ends: wavelength 2 a / n [m], f [Hz] by theory."""
    mode: np.ndarray
    wavelength_m: np.ndarray
    euler_bernoulli_hz: np.ndarray
    timoshenko_hz: np.ndarray
    shear_only_hz: np.ndarray        # Timoshenko with rho_I = 0: the effect of shear alone


def pinned_pinned_frequencies_hz(span_m: float, EI_Nm2: float, shear_stiffness_N: float,
                                 mass_kg_per_m: float, rotary_inertia_kg_m: float,
                                 modes: int = 3) -> PinnedPinnedFrequencies:
    """Pinned-pinned frequencies of a rail span a [m] (sleeper spacing) by both theories.

    EI [N m^2], kappa G A [N], m [kg/m], rho I [kg m].  The rail between two sleepers
    behaves like this span when it vibrates at a node over every sleeper; the first mode
    (wavelength 2a) is the "pinned-pinned" resonance, near 1 kHz for a = 0.6 m.
    """
    res = bending_wave_frequencies_squared()
    args = (wavenumber, E, I, kappa, G, A, m, rho_I)
    f_eb = numeric_function(res["euler_bernoulli"], args)
    f_ti = numeric_function(res["timoshenko"], args)
    n = np.arange(1, modes + 1)
    kx = n * np.pi / span_m
    # E = EI, I = 1, kappa = G = 1, A = kappa G A: the derivation only sees the products
    vals = (kx, EI_Nm2, 1.0, 1.0, 1.0, shear_stiffness_N, mass_kg_per_m)
    to_hz = lambda w2: np.sqrt(w2) / (2 * np.pi)
    return PinnedPinnedFrequencies(
        mode=n, wavelength_m=2 * span_m / n,
        euler_bernoulli_hz=to_hz(f_eb(*vals, rotary_inertia_kg_m)) * np.ones_like(kx),
        timoshenko_hz=to_hz(f_ti(*vals, rotary_inertia_kg_m)),
        shear_only_hz=to_hz(f_ti(*vals, 0.0)))
