"""Refining a candidate with the solver: correct the surrogate, realign the train, repeat.

A hypothesis is searched on the surrogate (railedu.diagnose.fit) around the model it extends.
Its best candidate is then simulated with railedu.solver and refined:

1. **Defect correction**: the simulated candidate becomes the surrogate's reference and the
   effect is fitted again on the model it extends; for the keys in ``RESEARCH_ON_CONFIRM`` its
   structure (the sleeper, the span) is searched again too, now around the simulated candidate
   instead of the believed track.  Kept if the solver's -2 log L falls.
2. **Realign** (for the keys in ``REALIGN_ON_CONFIRM``): the train's position and speed (A, B
   of x(t) = A + B t + C t^2 / 2, the acceleration C kept) are refitted with the effect in the
   model.  The believed model's timing was fitted without the effect, and a changed basin moves
   and widens the bumps, so an effect fitted at that timing is biased.  An accepted axle layout is
   fitted again with them (``refit_layout``; not for a load, ``LAYOUT_HELD_ON_CONFIRM``).
   A gap that closes under the axles is searched with the solver itself before the first
   realignment (``polish_gap``).
3. Steps 1-2 are repeated while -2 log L falls by more than ``REFINE_MIN_GAIN``, at most
   ``REFINE_STEPS`` times (depth and timing are coupled for a deep basin).

The structure is searched before the timing moves: realigned first, the timing settles on the
candidate's structure and the search stays there (a spot 0.4 over sleepers 29-31, first fitted
over 30-31, then went to 0.318 over 30-31 instead of 0.418; tests/test_diagnose_units.py).

Measured (docs/diagnosis.md): on soft_spot+rail_corrugation-706 (factor 0.442 over sleepers
33-35, that stretch's own scatter making it about 0.49) the solver's -2 log L at the believed
model's timing is lowest near 0.65, with the timing refitted near 0.52; on soft_spot-103 (0.24
over sleepers 28-32) the first search on the surrogate took 29-33, which the solver scores 197
worse than 28-32.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.optimize import least_squares

from railedu.diagnose.fit import Fitter, State, interval_1d, minimise_1d
from railedu.diagnose.hypotheses import NEVER_CLOSED_SHARE, closing_travel_mm, weighted_residuals, with_gap
from railedu.diagnose.problem import predict_full, predict_qs
from railedu.vehicle import RailVehicle

REALIGN_ON_CONFIRM = ("unsupported_sleeper", "soft_spot", "pad_stiffness", "vehicle_load", "sensor_gain")
RESEARCH_ON_CONFIRM = ("unsupported_sleeper", "soft_spot")
#: A load change scales every bump alike and leaves their timing and width, which are what place the
#: axles: an accepted layout is not refitted with it.  (Refitted with it, the layout's own small misfit
#: was credited to the load: calibration track 1109, axles 2.175 / 13.40 m and the believed load, took a
#: load of 0.77 that then predicted the held-out deflection channel, gain 12.7 instead of -11.0.)
LAYOUT_HELD_ON_CONFIRM = ("vehicle_load",)
#: A closing gap is searched with the solver within this factor of the surrogate's, to
#: GAP_POLISH_XTOL in log gap (about 12 solver runs), its interval to GAP_INTERVAL_XTOL.
GAP_POLISH_RANGE = 3.0
GAP_POLISH_XTOL = 0.02
GAP_INTERVAL_XTOL = 0.05
REFINE_STEPS = 3
#: A refinement step that lowers -2 log L by less than this ends the refinement.
REFINE_MIN_GAIN = 1.0


def refine_kinematics(fitter, model, layout: bool = True):
    """Least-squares (A, B) of the model on the fitter's surrogate, C kept; with them the axle layout
    when the model's layout is not the believed one (``refit_layout``)."""
    A, B, C = model.kin

    def res(x):
        return weighted_residuals(fitter, fitter.surrogate(replace(model, kin=(x[0], x[1], C))))
    sol = least_squares(res, [A, B], x_scale=[0.01, 0.01 * abs(B)], diff_step=[1e-7, 1e-6], max_nfev=30)
    model = replace(model, kin=(float(sol.x[0]), float(sol.x[1]), C))
    return refit_layout(fitter, model) if layout and layout_changed(fitter.problem, model) else model


def layout_changed(problem, model) -> bool:
    """Does the model's vehicle have another axle layout than the believed one (an accepted
    vehicle_layout finding)?"""
    veh, believed = model.scenario.vehicle, problem.scenario.vehicle
    return isinstance(veh, RailVehicle) and isinstance(believed, RailVehicle) and \
        (veh.axle_spacing_m, veh.bogie_centres_m) != (believed.axle_spacing_m, believed.bogie_centres_m)


def refit_layout(fitter, model):
    """An accepted axle layout fitted again with the model's other effects present: axle spacing,
    bogie centres and the train's position A on the surrogate at the model's speed where the passage
    times measure the axle offsets model-free (railedu.diagnose.layout), and with the speed where
    they cannot (as the layout itself was fitted).  A layout scaled by s trades with the speed scaled
    by s: fitted from the waveforms with the speed free where the passages time the axles, the scale
    was lost (benchmark 707 run towards -x: 1.74 / 12.43 m for 2.04 / 14.51 m)."""
    from railedu.diagnose.layout import measured_layout
    A, B, C = model.kin
    veh = model.scenario.vehicle
    free = 3 if measured_layout(fitter.problem, veh, C) else 4       # spacing, centres, A (, B)

    def make(y):
        v = replace(veh, axle_spacing_m=float(y[0]), bogie_centres_m=float(y[1]))
        return replace(model, scenario=replace(model.scenario, vehicle=v),
                       kin=(float(y[2]), float(y[3]) if free == 4 else B, C))

    def res(y):
        if y[1] <= (veh.axles_per_bogie - 1) * y[0] + 0.5:     # the bogies would overlap
            return 1e3 * np.ones(sum(fitter.scorer.n_use.astype(int)))
        return weighted_residuals(fitter, fitter.surrogate(make(y)))
    sol = least_squares(res, [veh.axle_spacing_m, veh.bogie_centres_m, A, B][:free],
                        x_scale=[0.05, 0.1, 0.01, 0.01 * abs(B)][:free], diff_step=[1e-4, 1e-4, 1e-7, 1e-6][:free],
                        bounds=([1.0, 5.0, -np.inf, -np.inf][:free], [4.0, 25.0, np.inf, np.inf][:free]),
                        max_nfev=40)
    return make(sol.x)


def state_of(problem, scorer, model, full=None) -> State:
    """The State of a model: its solver and surrogate predictions and its -2 log L."""
    full = predict_full(problem, model) if full is None else full
    return State(model, full, predict_qs(problem, model), scorer.objective(problem, full))


def realign(problem, scorer, state, layout: bool = True):
    """Refit the position and speed of the train (A, B; the acceleration kept) of a state, with
    one solver run; the realigned state if it lowers -2 log L, else the same one.

    Used on a candidate after each defect correction (``confirm``) and after every accepted
    change, so that the next round's candidates are not credited for re-alignment alone (a
    speed change, say, that only moves the passage by a millisecond).  An accepted axle layout is
    fitted again with them unless ``layout`` is False (``refit_layout``)."""
    model = refine_kinematics(Fitter(problem, scorer, state), state.model, layout)
    if model == state.model:
        return state
    new = state_of(problem, scorer, model)
    return new if new.obj < state.obj else state


def polish_gap(problem, scorer, cand, fitter):
    """A candidate's closing gap searched with the solver, its sleeper and the timing kept; the
    candidate itself when it has no closing gap or the search finds nothing better.

    How a gap closes (which axles close it, how hard the sleeper is struck) is what the
    quasi-static surrogate sees least well, and the anchored surrogate of ``confirm`` keeps its
    slope: on calibration track 1101 (a gap of 0.213 mm under sleeper 25, the two rail sensors
    1.5 and 2.1 m away) the surrogate's best gap was 0.317 mm, which the solver scores -5.4, and
    0.2 mm +24.  The search is bounded above by the sleeper's travel (a wider gap never closes)
    and the interval is taken on the solver's -2 log L as well."""
    g0 = cand.parameters.get("gap_mm") if cand.key == "unsupported_sleeper" else None
    if g0 is None:
        return cand
    k = cand.structure
    lo = np.log(g0 / GAP_POLISH_RANGE)
    never_closed = NEVER_CLOSED_SHARE * closing_travel_mm(problem, cand.model)
    hi = max(np.log(min(g0 * GAP_POLISH_RANGE, never_closed)), np.log(g0))
    runs = {}

    def obj(lg):
        if lg not in runs:
            full = fitter.full(with_gap(cand.model, k, float(np.exp(lg))))
            runs[lg] = (scorer.objective(problem, full), full)
        return runs[lg][0]
    runs[np.log(g0)] = (cand.obj, cand.prediction)
    lg, f = minimise_1d(obj, lo, hi, GAP_POLISH_XTOL)
    if f >= cand.obj:
        return cand
    a, b = interval_1d(obj, lg, f, lo, hi, xtol=GAP_INTERVAL_XTOL)
    gap = float(np.exp(lg))
    interval = [round(float(np.exp(a)), 3) if a > lo else None, round(float(np.exp(b)), 3) if b < hi else None]
    return replace(cand, model=with_gap(cand.model, k, gap), prediction=runs[lg][1], obj=f,
                   parameters={**cand.parameters, "gap_mm": round(gap, 3)},
                   intervals={**cand.intervals, "gap_mm": interval})


def confirm(problem, scorer, hyp, cand, fitter):
    """A surrogate candidate simulated with the solver and refined (see the module docstring)."""
    if cand.confirmed:
        return cand
    full = fitter.full(cand.model)
    best = replace(cand, prediction=full, obj=scorer.objective(problem, full), confirmed=True)
    base = fitter.state.model
    moves = hyp.key in REALIGN_ON_CONFIRM
    for step in range(REFINE_STEPS if moves else 1):
        before = best.obj
        # the reference is the simulated candidate, but the hypothesis is fitted again on the model
        # it extends (the candidate's model would get the effect twice)
        ref = replace(base, kin=best.model.kin)
        if moves and hyp.key not in LAYOUT_HELD_ON_CONFIRM:    # with the layout realigned (``refit_layout``)
            ref = replace(ref, scenario=replace(ref.scenario, vehicle=best.model.scenario.vehicle))
        f2 = Fitter(problem, scorer, State(ref, best.prediction, predict_qs(problem, best.model), best.obj))
        again = hyp.fit(f2, structure=None if hyp.key in RESEARCH_ON_CONFIRM else cand.structure)
        if again is not None:
            full2 = f2.full(again.model)
            fitter.n_full += f2.n_full
            second = replace(again, prediction=full2, obj=scorer.objective(problem, full2), confirmed=True)
            if second.obj < best.obj:
                best = second
        if step == 0:
            best = polish_gap(problem, scorer, best, fitter)
        if moves:
            st = realign(problem, scorer, State(best.model, best.prediction, predict_qs(problem, best.model),
                                                best.obj), layout=hyp.key not in LAYOUT_HELD_ON_CONFIRM)
            fitter.n_full += 1
            if st.model != best.model:
                best = replace(best, model=st.model, prediction=st.full, obj=st.obj)
        if before - best.obj <= REFINE_MIN_GAIN:
            break
    return best
