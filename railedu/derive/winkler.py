"""The rail on a Winkler bed under a point load, solved with sympy's ODE solver.

    EI w'''' + k w = P delta(x)          (w downward positive, load P at x = 0)

For x > 0 the right-hand side is zero: ``dsolve`` gives four exponentially growing or
decaying oscillations.  The conditions that pick one solution:

    * decay: w -> 0 as x -> infinity (the two growing terms are dropped);
    * symmetry: w'(0) = 0 (the bowl is symmetric about the load);
    * shear: EI w'''(0+) = P/2 (integrating the equation across x = 0, the shear force
      jumps by P, half on each side).

The decay rate of the kept terms is beta = (k / (4 EI))^(1/4) [1/m]; its inverse is the
characteristic length L_c = (4 EI / k)^(1/4) [m].  Symbols: EI [N m^2], k [N/m^2] track
modulus, P [N], x [m].  Source: M. Hetenyi, *Beams on Elastic Foundation*, 1946, Ch. 2;
the numeric twin is railedu.boef.static_deflection_m.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

EI = sp.Symbol("EI", positive=True)
k = sp.Symbol("k", positive=True)
P = sp.Symbol("P", positive=True)
x = sp.Symbol("x", nonnegative=True)
beta = sp.Symbol("beta", positive=True)

SYMBOLS = {EI: "bending stiffness of the rail [N m^2]", k: "track modulus [N/m^2]",
           P: "wheel load [N]", x: "distance from the load, x >= 0 [m]",
           beta: "decay wavenumber (k / (4 EI))^(1/4) [1/m]"}


@dataclass(frozen=True)
class WinklerSolution:
    """w(x) for x >= 0 in EI, k, P and in beta; beta and the characteristic length [m]."""
    ode: sp.Eq
    general: sp.Expr
    deflection: sp.Expr
    deflection_in_beta: sp.Expr
    beta: sp.Expr
    characteristic_length: sp.Expr
    symbols: dict


def _grows(term) -> bool:
    """True if a term of the general solution contains exp(c x) with c > 0."""
    return any(sp.diff(e.args[0], x).is_positive for e in term.atoms(sp.exp))


@lru_cache(maxsize=None)
def winkler_point_load() -> WinklerSolution:
    """Solve EI w'''' + k w = 0 on x > 0 with decay, w'(0) = 0 and EI w'''(0+) = P/2."""
    w = sp.Function("w")
    ode = sp.Eq(EI * w(x).diff(x, 4) + k * w(x), 0)
    general = sp.dsolve(ode).rhs
    constants = sorted(general.free_symbols - {EI, k, x}, key=str)
    terms = sp.expand(general).as_ordered_terms()
    growing = {c for term in terms if _grows(term) for c in constants if term.has(c)}
    decaying = general.subs({c: 0 for c in growing})
    conditions = [sp.diff(decaying, x).subs(x, 0),
                  EI * sp.diff(decaying, x, 3).subs(x, 0) - P / 2]
    sol = sp.solve(conditions, [c for c in constants if c not in growing], dict=True)[0]
    deflection = sp.simplify(decaying.subs(sol))
    rates = {-sp.diff(e.args[0], x) for e in deflection.atoms(sp.exp)}
    (rate,) = rates
    in_beta = sp.factor(sp.expand_trig(sp.simplify(deflection.subs(k, 4 * EI * beta**4))))
    return WinklerSolution(ode, general, deflection, in_beta, sp.simplify(rate),
                           sp.simplify(1 / rate), dict(SYMBOLS))
