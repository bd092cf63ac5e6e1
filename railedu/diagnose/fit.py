"""Fitting a hypothesis: surrogate search, defect correction with the real solver, intervals.

The search runs on the surrogate prediction

    f_sur(theta) = f_full(theta_ref) + [f_qs(theta) - f_qs(theta_ref)]

(the full solver at the current model plus the change the quasi-static surrogate
predicts), which is exact at theta_ref and carries the solver's dynamics along.  The best
theta is then simulated with railedu.solver, theta_ref moves there, and the continuous
parameters are searched once more (a defect correction); the finding's evidence is always
the full solver's.  Intervals are the range over which -2 log L rises by at most
``INTERVAL_RISE`` (3.84: 95 % for one parameter, the others held).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from railedu.diagnose.problem import Model, predict_full, predict_qs

INTERVAL_RISE = 3.84


@dataclass(frozen=True)
class State:
    """The current model, its full-solver and surrogate predictions, and its -2 log L."""
    model: Model
    full: np.ndarray
    qs: np.ndarray
    obj: float


@dataclass(frozen=True)
class Candidate:
    """A fitted hypothesis.

    key: catalogue key; effect: report name; parameters: report parameters; model: the
    model with the effect; obj: -2 log L (surrogate or full, see ``confirmed``);
    prediction (n_c, n_w); n_params; intervals: {parameter: [low, high]}; notes: list of
    plain-word remarks (bounds, ambiguity); structure: what the refinement keeps fixed.
    """
    key: str
    effect: str
    parameters: dict
    model: Model
    obj: float
    prediction: np.ndarray
    n_params: int
    intervals: dict = field(default_factory=dict)
    notes: tuple = ()
    structure: object = None
    confirmed: bool = False


class Fitter:
    """Evaluates candidate models against the recording (see the module docstring)."""

    def __init__(self, problem, scorer, state: State, progress=None):
        self.problem = problem
        self.scorer = scorer
        self.state = state
        self.progress = progress
        self.n_full = 0
        self.n_qs = 0

    def surrogate(self, model: Model) -> np.ndarray:
        self.n_qs += 1
        return self.state.full + predict_qs(self.problem, model) - self.state.qs

    def full(self, model: Model) -> np.ndarray:
        self.n_full += 1
        return predict_full(self.problem, model)

    def objective(self, prediction) -> float:
        return self.scorer.objective(self.problem, prediction)

    def sur_obj(self, model: Model) -> float:
        return self.objective(self.surrogate(model))


def minimise_1d(fun, lo: float, hi: float, xatol: float):
    """Bounded scalar minimum (x, f) of fun on [lo, hi], also trying the end points."""
    res = minimize_scalar(fun, bounds=(lo, hi), method="bounded", options={"xatol": xatol})
    best = (float(res.x), float(res.fun))
    for x in (lo, hi):
        f = float(fun(x))
        if f < best[1]:
            best = (x, f)
    return best


def interval_1d(fun, x_best: float, f_best: float, lo: float, hi: float, rise: float = INTERVAL_RISE,
                xtol: float | None = None):
    """[a, b] around x_best where fun <= f_best + rise (clipped to the bounds); ends to ``xtol``
    (default a thousandth of the range)."""
    g = lambda x: fun(x) - f_best - rise  # noqa: E731
    out = []
    for end in (lo, hi):
        try:
            out.append(float(brentq(g, min(x_best, end), max(x_best, end), xtol=xtol or 1e-3 * (hi - lo)))
                       if g(end) > 0 else float(end))
        except ValueError:
            out.append(float(end))
    return sorted(out)
