"""Euler-Bernoulli beam element matrices from energy (stiffness, mass, Winkler bed, load).

With w(x, t) = N(x)^T q(t) (shape functions from ``shape.py``) the energies of one
element of length L are quadratic forms in the nodal values q and velocities q_t:

    strain energy      U   = 1/2 int_0^L EI (w'')^2 dx    = 1/2 q^T K q
    kinetic energy     T   = 1/2 int_0^L m (w_t)^2 dx     = 1/2 q_t^T M q_t
    Winkler bed        U_f = 1/2 int_0^L k w^2 dx         = 1/2 q^T K_f q
    point load P at a  W   = P w(a)                        = q^T (P N(a))

so K = d^2 U / dq dq, M = d^2 T / dq_t dq_t, K_f = d^2 U_f / dq dq and the consistent
load vector is dW/dq = P N(a).  Symbols: E [Pa], I [m^4], m [kg/m] mass per length,
k [N/m^2] foundation modulus, L [m], a [m] load position from node i.

Source: 002 Eqs. (10)-(11) (K and M), Eq. (15) (w from the nodal values); the Winkler
bed matrix has the pattern of the consistent mass (Hetenyi's foundation, FE form).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from railedu.derive.shape import (L, hermite_shape_derivatives, hermite_shape_functions,
                                  integrate_over_element, x)

E = sp.Symbol("E", positive=True)
I = sp.Symbol("I", positive=True)
m = sp.Symbol("m", positive=True)
k = sp.Symbol("k", positive=True)
a = sp.Symbol("a", real=True)

#: nodal values (w_i, theta_i, w_j, theta_j); their velocities use the same symbols
q = sp.Matrix(sp.symbols("w_i theta_i w_j theta_j", real=True))

SYMBOLS = {E: "Young's modulus of the rail [Pa]", I: "second moment of area [m^4]",
           m: "mass per unit length of rail [kg/m]", k: "foundation (track) modulus [N/m^2]",
           L: "element length [m]", x: "distance from node i [m]",
           a: "position of the point load from node i [m]"}


@dataclass(frozen=True)
class BeamElement:
    """K [N/m, N, N m] and M [kg, kg m, kg m^2] (4x4 sympy), the energies they come from."""
    K: sp.Matrix
    M: sp.Matrix
    strain_energy: sp.Expr
    kinetic_energy: sp.Expr
    dofs: sp.Matrix
    symbols: dict


def quadratic_form_matrix(energy: sp.Expr, variables: sp.Matrix) -> sp.Matrix:
    """The symmetric matrix A of energy = 1/2 v^T A v (its Hessian), entries factored."""
    return sp.hessian(sp.expand(energy), list(variables)).applyfunc(sp.factor)


@lru_cache(maxsize=None)
def beam_element() -> BeamElement:
    """Stiffness and consistent mass of the Euler-Bernoulli element (002 Eqs. 10-11)."""
    N = hermite_shape_functions()
    w_xx = (hermite_shape_derivatives(2).T * q)[0]
    w_t = (N.T * q)[0]                    # q stands for the nodal velocities here
    U = sp.Rational(1, 2) * integrate_over_element(E * I * w_xx**2)
    T = sp.Rational(1, 2) * integrate_over_element(m * w_t**2)
    return BeamElement(quadratic_form_matrix(U, q), quadratic_form_matrix(T, q), U, T, q,
                       dict(SYMBOLS))


@lru_cache(maxsize=None)
def foundation_matrix() -> sp.Matrix:
    """Consistent Winkler bed matrix K_f = k int_0^L N N^T dx [N/m, N, N m]."""
    w = (hermite_shape_functions().T * q)[0]
    U_f = sp.Rational(1, 2) * integrate_over_element(k * w**2)
    return quadratic_form_matrix(U_f, q)


def point_load_vector(position=a) -> sp.Matrix:
    """Consistent nodal loads [N, N m] of a unit downward point load at x = position.

    From the work W = 1 * w(position) of the load: f = dW/dq = N(position).
    ``position`` may be a sympy expression or a number in [0, L].
    """
    w_at = (hermite_shape_functions().T * q)[0].subs(x, position)
    return sp.Matrix([sp.diff(w_at, qi) for qi in q])


def seed002_eq10_eq11() -> tuple[sp.Matrix, sp.Matrix]:
    """002 Eqs. (10) and (11) exactly as printed, for comparison with the derivation."""
    K10 = E * I / L**3 * sp.Matrix([[12, 6 * L, -12, 6 * L],
                                    [6 * L, 4 * L**2, -6 * L, 2 * L**2],
                                    [-12, -6 * L, 12, -6 * L],
                                    [6 * L, 2 * L**2, -6 * L, 4 * L**2]])
    M11 = m * L / 420 * sp.Matrix([[156, 22 * L, 54, -13 * L],
                                   [22 * L, 4 * L**2, 13 * L, -3 * L**2],
                                   [54, 13 * L, 156, -22 * L],
                                   [-13 * L, -3 * L**2, -22 * L, 4 * L**2]])
    return K10, M11
