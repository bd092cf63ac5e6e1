"""Hermite cubic shape functions of a 2-node beam element, solved, not typed in.

An element of length L [m] has the degrees of freedom q = (w_i, theta_i, w_j, theta_j):
the vertical displacement w [m] (downward positive) and the slope theta = dw/dx [rad]
at node i (x = 0) and node j (x = L).  With theta = dw/dx a positive theta means the
rail goes *down* as x grows (w is downward positive), so theta is clockwise in a plot
with x to the right and z downward.

The deflection inside the element is the cubic w(x) = c0 + c1 x + c2 x^2 + c3 x^3,
the lowest polynomial with four free coefficients.  Writing the four nodal conditions
w(0) = w_i, w'(0) = theta_i, w(L) = w_j, w'(L) = theta_j and solving for c0..c3 gives
w(x) = N(x)^T q; the four functions N_1..N_4 are 002 Eqs. (16)-(19) (Psi_1..Psi_4).

Source: Zakeri et al. 2020 (seed 002), Eqs. (15)-(19); any FE text, e.g. Przemieniecki,
*Theory of Matrix Structural Analysis*, 1968, Ch. 5.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp

#: position along the element from node i [m] and element length [m]
x = sp.Symbol("x", real=True)
L = sp.Symbol("L", positive=True)

SYMBOLS = {x: "distance from node i along the element [m]",
           L: "element length [m]"}


def nodal_dofs(expr: sp.Expr) -> list:
    """The four degrees of freedom of a function w(x): [w(0), w'(0), w(L), w'(L)]."""
    slope = sp.diff(expr, x)
    return [expr.subs(x, 0), slope.subs(x, 0), expr.subs(x, L), slope.subs(x, L)]


@lru_cache(maxsize=None)
def hermite_shape_functions() -> sp.Matrix:
    """N = (N_1, N_2, N_3, N_4)(x; L) as a 4x1 sympy Matrix, with w(x) = N^T q.

    Solved from w = c0 + c1 x + c2 x^2 + c3 x^3 and the conditions dof_j(w) = q_j; the
    self-check dof_j(N_i) = delta_ij is made here and raises if it fails.  Units: N_1,
    N_3 [-]; N_2, N_4 [m] (they multiply a slope).  Source: 002 Eqs. (16)-(19).
    """
    c = sp.symbols("c0:4")
    q = sp.symbols("q1:5")
    cubic = sum(ci * x**p for p, ci in enumerate(c))
    coeffs = sp.solve([d - qj for d, qj in zip(nodal_dofs(cubic), q)], c, dict=True)[0]
    w = sp.expand(cubic.subs(coeffs))
    N = sp.Matrix([sp.factor(w.coeff(qj)) for qj in q])
    check = sp.Matrix([[sp.simplify(d) for d in nodal_dofs(Ni)] for Ni in N])
    if check != sp.eye(4):
        raise ArithmeticError(f"shape functions fail dof_j(N_i) = delta_ij: {check}")
    return N


def integrate_over_element(expr: sp.Expr) -> sp.Expr:
    """int_0^L expr dx for an expr polynomial in x (term by term, much faster than integrate)."""
    poly = sp.Poly(sp.expand(expr), x)
    antiderivative = poly.integrate()
    return sp.expand(antiderivative.as_expr().subs(x, L))


@lru_cache(maxsize=None)
def hermite_shape_derivatives(order: int) -> sp.Matrix:
    """d^order N / dx^order; order 2 is the curvature used in the bending energy."""
    return sp.diff(hermite_shape_functions(), x, order)


def seed002_shape_functions() -> sp.Matrix:
    """002 Eqs. (16)-(19) exactly as printed (Psi_1..Psi_4, element length l = L).

    A transcription of the paper, kept only to be compared with the derivation.
    """
    return sp.Matrix([1 - 3 * (x / L)**2 + 2 * (x / L)**3,          # 002 Eq. (16)
                      x - 2 * (x**2 / L) + x**3 / L**2,             # 002 Eq. (17)
                      3 * (x / L)**2 - 2 * (x / L)**3,              # 002 Eq. (18)
                      x**3 / L**2 - x**2 / L])                      # 002 Eq. (19)
