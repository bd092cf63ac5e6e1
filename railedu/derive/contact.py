"""Hertz contact, linearised about the static wheel load.

Nonlinear law (compression positive, d [m] the contact closure / indentation):

    F(d) = C_H d^(3/2)                  C_H [N/m^1.5]   (002 Eq. 14, C_H in 002 Table 1)

Static indentation under the wheel load P [N]: F(d0) = P  ->  d0 = (P / C_H)^(2/3).
Tangent stiffness k_H = dF/dd = 3/2 C_H d^(1/2) (002 Eq. 20 writes it with Z for d);
at d0 it is k_H = 3/2 C_H^(2/3) P^(1/3) [N/m].

Source: H. Hertz (1882); K. L. Johnson, *Contact Mechanics*, CUP 1985, Ch. 4; 002 Eqs. 14, 20.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from railedu.derive.numeric import numeric_function

C_H = sp.Symbol("C_H", positive=True)
d = sp.Symbol("d", positive=True)
P = sp.Symbol("P", positive=True)

SYMBOLS = {C_H: "Hertz constant [N/m^1.5]", d: "contact closure (indentation) [m]",
           P: "static wheel load on the rail [N]"}


@dataclass(frozen=True)
class HertzLinearisation:
    """force F(d) [N], stiffness dF/dd [N/m], static indentation d0(P) [m], k_H(P) [N/m]."""
    force: sp.Expr
    stiffness_of_closure: sp.Expr
    static_closure: sp.Expr
    stiffness_at_load: sp.Expr
    symbols: dict


@lru_cache(maxsize=None)
def hertz_linearisation() -> HertzLinearisation:
    """Differentiate F = C_H d^(3/2), solve F(d0) = P, evaluate the slope at d0."""
    F = C_H * d**sp.Rational(3, 2)
    k_of_d = sp.diff(F, d)
    (d0,) = sp.solve(sp.Eq(F, P), d)
    k_at_P = sp.simplify(sp.powdenest(k_of_d.subs(d, d0), force=True))
    return HertzLinearisation(F, k_of_d, d0, k_at_P, dict(SYMBOLS))


@dataclass(frozen=True)
class HertzNumbers:
    """Static indentation [m] and linearised stiffness [N/m] for C_H [N/m^1.5] and P [N]."""
    C_H_N_per_m1_5: float
    load_N: float
    static_closure_m: float
    stiffness_N_per_m: float


def hertz_numbers(C_H_N_per_m1_5: float, load_N: float) -> HertzNumbers:
    """Evaluate the derived d0 and k_H (lambdified) for C_H and P."""
    h = hertz_linearisation()
    d0 = numeric_function(h.static_closure, (C_H, P))(C_H_N_per_m1_5, load_N)
    kH = numeric_function(h.stiffness_at_load, (C_H, P))(C_H_N_per_m1_5, load_N)
    return HertzNumbers(C_H_N_per_m1_5, load_N, float(d0), float(kH))
