"""Joint refit: every accepted effect fitted once more with all the others in the model.

The search adds effects one at a time, so an effect found early is fitted while the later
ones are still missing from the model, and its parameters take up part of their residual
(a wheel flat's depth fitted before the unsupported sleeper next to it was modelled, say).
When the search stops, each earlier effect in turn is taken out of the final model and
fitted again with the others present, its structure held (the sleeper, the span, the wheel,
the wavelength; a sleeper or a span may still move in the solver refinement of
railedu.diagnose.refine): one sweep of coordinate descent on -2 log L, which ends with the last
effect when any earlier one moved.  A refit is kept only when the solver's -2 log L of the
whole model falls, on the channels that hypothesis is judged on in the search; the finding's
evidence stays the one it was accepted with, its Delta BIC given all the other findings is
added to its notes, and its RMS reduction is then measured against the final model without it.

Only effects that live in the track, the wheels, the axle load or a sensor's gain are refitted;
the speed and the axle layout are tied to the train's timing, which realignment already refits.
"""
from __future__ import annotations

from dataclasses import replace

from railedu.diagnose.fit import State
from railedu.diagnose.hypotheses import mean_wheel_load_N, scaled_gaps
from railedu.diagnose.problem import predict_full, predict_qs

REFIT = ("unsupported_sleeper", "soft_spot", "pad_stiffness", "wheel_flat", "rail_corrugation", "vehicle_load",
         "sensor_gain")


def without(model, before, with_effect):
    """``model`` with the change that turned ``before`` into ``with_effect`` taken out.

    The change is read off the two models: the defects and wheel flats that were added, the
    corrugation that was set, the sensor gains that were set, the vehicle that was replaced.
    None when the change cannot be separated (the vehicle was replaced again by a later effect)."""
    out = model
    tb, tw = before.scenario.track, with_effect.scenario.track
    # a defect is known by what and where it is: a load change scales the closing gaps
    # (railedu.diagnose.hypotheses.scaled_gaps), which adds no defect
    added = {_place(d) for d in tw.defects} - {_place(d) for d in tb.defects}
    if added:
        tr = out.scenario.track
        out = replace(out, scenario=replace(out.scenario, track=replace(
            tr, defects=tuple(d for d in tr.defects if _place(d) not in added))))
    flats = [f for f in with_effect.flats if f not in before.flats]
    if flats:
        out = replace(out, flats=tuple(f for f in out.flats if f not in flats))
    if with_effect.corrugation != before.corrugation:
        out = replace(out, corrugation=before.corrugation)
    if with_effect.gains != before.gains:
        out = replace(out, gains=before.gains)
    if with_effect.scenario.vehicle != before.scenario.vehicle:
        if model.scenario.vehicle != with_effect.scenario.vehicle:
            return None
        ratio = mean_wheel_load_N(before.scenario.vehicle) / mean_wheel_load_N(with_effect.scenario.vehicle)
        out = replace(out, scenario=replace(out.scenario, vehicle=before.scenario.vehicle,
                                            track=scaled_gaps(out.scenario.track, ratio)))
    return out if out != model else None


def _place(defect):
    return replace(defect, gap_mm=None)


def _refit_one(problem, scorer, state, item, fitter_for, confirm):
    """(state, item) after refitting one accepted effect, or the same pair when it did not help."""
    hyp, cand, dbic, before = item
    m0 = without(state.model, before.model, cand.model)
    if m0 is None:
        return state, item
    full0 = predict_full(problem, m0)
    s0 = State(m0, full0, predict_qs(problem, m0), scorer.objective(problem, full0))
    f = fitter_for(hyp, s0)
    new = hyp.fit(f, structure=cand.structure)
    if new is not None:
        new = confirm(problem, f.scorer, hyp, new, f)
    # judged on the channels the hypothesis is judged on in the search (support effects leave out
    # channels the believed model cannot reproduce)
    now = f.scorer.objective(problem, state.full)
    if new is None or new.obj >= now:
        given = f.scorer.delta_bic(f.state.obj, now, cand.n_params)
        return state, (hyp, replace(cand, notes=tuple(cand.notes) + (_given(given),)), dbic, before)
    obj = scorer.objective(problem, new.prediction)
    moved = ", ".join(f"{k} {cand.parameters[k]} -> {v}" for k, v in new.parameters.items()
                      if isinstance(v, (int, float)) and cand.parameters.get(k) != v)
    note = "refitted with the other findings in the model" + (f" ({moved})" if moved else "")
    given = f.scorer.delta_bic(f.state.obj, new.obj, new.n_params)
    new = replace(new, notes=tuple(new.notes) + (note, _given(given)))
    return State(new.model, new.prediction, predict_qs(problem, new.model), obj), (hyp, new, dbic, s0)


def _given(dbic: float) -> str:
    return f"Delta BIC given the other findings {dbic:.0f}"


def refit_jointly(problem, scorer, state, accepted, fitter_for, confirm, say=lambda msg, frac: None):
    """(state, accepted) after one sweep of the joint refit (see the module docstring).

    ``fitter_for(hyp, state)`` gives the Fitter a hypothesis is fitted with (as in the search);
    ``confirm`` is railedu.diagnose.engine.confirm."""
    accepted = list(accepted)
    if len(accepted) < 2:
        return state, accepted
    moved = False
    for i, item in enumerate(accepted[:-1]):
        if item[0].key not in REFIT:
            continue
        say(f"refitting {item[0].key} with the other findings", 0.92)
        state, accepted[i] = _refit_one(problem, scorer, state, item, fitter_for, confirm)
        moved = moved or accepted[i][1].model is not item[1].model
    if moved and accepted[-1][0].key in REFIT:
        state, accepted[-1] = _refit_one(problem, scorer, state, accepted[-1], fitter_for, confirm)
    return state, accepted
