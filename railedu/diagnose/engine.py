"""The diagnosis: align, check, then add effects one at a time while they pay for themselves.

    report = diagnose(recording, scenario)

1. Sensors first (railedu.diagnose.sensors): clipped and frozen samples are excluded and
   reported; offsets and drift are free nuisance terms.
2. Kinematics before mechanics (railedu.diagnose.align): passage times give the speed;
   the baseline is the believed scenario at the measured constant speed, its timing
   refined on the waveforms.
3. Forward selection (railedu.diagnose.select): every hypothesis of the catalogue is
   fitted on the surrogate; the best one of the kinematics-and-vehicle group is tried
   first, then the best of all; it is simulated with railedu.solver, refined
   (railedu.diagnose.refine), and accepted when its Delta BIC exceeds the calibrated
   threshold.  The model is refitted after every accepted change, and the search stops when
   nothing more pays (at most ``MAX_FINDINGS`` effects).
"""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from railedu.diagnose import crossval, dynamic, gain, hypotheses as H, joint, layout
from railedu.diagnose.align import fit_kinematics
from railedu.diagnose.fit import Fitter, State
from railedu.diagnose.problem import Model, build_problem, predict_full, predict_qs
from railedu.diagnose.refine import confirm, realign, refine_kinematics, state_of
from railedu.diagnose.select import (ACCEPT_DELTA_BIC, ACCEPT_DELTA_BIC_LATER, ACCEPT_DELTA_BIC_ROUND_ONE, build_scorer,
                                     restrict_to_adequate)
from railedu.vehicle import vehicle_model

MAX_FINDINGS = 3
AMBIGUITY_MARGIN = 10.0
#: An effect must also lower the held-out score of the splits in CV_SPLITS (railedu.diagnose.crossval);
#: the other splits are computed and logged.
CROSS_VALIDATE = True
CV_SPLITS = ("passages",)
#: A change of every axle's load scales every deflection channel alike, so fitted on all but one
#: deflection channel it must predict that one too ("channels": leave one deflection channel out).
#: A load that only one channel wants is taking up a local misfit: after an axle layout and a hanging
#: sleeper (benchmark 707) a load of 0.51 paid 70.6 and predicted held-out passages (+240), but made
#: the held-out channel worse by 379.
CV_SPLITS_OF = {"vehicle_load": ("passages", "channels")}
CV_MIN_GAIN = 0.0
CV_FROM_ROUND = 2
#: Confusable on the surrogate; when one pays, both are simulated and the solver decides.
SUPPORT_PAIR = ("unsupported_sleeper", "soft_spot")
#: At most this many candidates per group are simulated with the solver in one round.
MAX_JUDGED = 4
#: Hypotheses that live in the accelerations, judged on every channel; all others are judged on
#: the channels the believed model can reproduce (railedu.diagnose.select.restrict_to_adequate).
DYNAMIC = ("wheel_flat", "rail_corrugation")
#: The surrogate is approximate: a candidate within this of its threshold is still simulated and
#: judged with the solver (the acceptance itself is always on the solver's Delta BIC).
SCREEN_MARGIN = 25.0
#: ... except the pads once the model holds a flat or a corrugation: the pads set how the rail answers
#: that excitation, which the quasi-static surrogate does not see (702 run towards -x: pads 0.40 times
#: as stiff after a corrugation, Delta BIC 14 on the surrogate and 143 with the solver), so a pad
#: candidate is then always simulated.
SCREENED_OUT_BY_DYNAMICS = ("pad_stiffness",)
#: Judged after every other candidate of the same round.  A corrugation's wavelength is searched
#: within 6 % (railedu.diagnose.dynamic) and a passage holds some 100 of its periods, so the train's
#: speed must be right to a fraction of a per cent, and an unmodelled support defect biases the
#: speed fitted to the waveforms: on 706 (a soft spot and a corrugation) it put the best wavelength
#: 1.6 % off (0.1727 m for 0.1755 m), the corrugation was accepted first, and the soft spot, whose
#: realignment then dephased that corrugation, lost (Delta BIC 25 for 149).  A wheel flat strikes a
#: few times at points of its own and is judged in order of evidence (judged after the supports,
#: fresh pair 1718's unmodelled flat made a heavier wagon pay, a spurious finding).
JUDGED_LAST = ("rail_corrugation",)
#: ... and while such a candidate waits above its own threshold, the candidates judged before it need
#: the common threshold, not a lower one of their own: those were calibrated on rounds without a
#: strong unexplained effect in the residual.  (Fresh pair 1711, pads and a corrugation of Delta BIC
#: 862: a hanging sleeper that is not there scored 25 against the round-one 20 and was accepted
#: first; the true support effects judged before a corrugation score 149-369.)
#: A soft spot over at most this many sleepers is as narrow as one unsupported sleeper's basin.
NARROW_SPAN = 2

CATALOGUE = (
    H.Hypothesis("speed_change", "speed_change", 0, "the train was accelerating or braking", H.fit_speed_change),
    H.Hypothesis("vehicle_layout", "vehicle_mismatch", 0, "the axles are not where the believed vehicle has them",
                 layout.fit_vehicle_layout),
    H.Hypothesis("vehicle_load", "vehicle_mismatch", 1, "the axle load is not the believed one", H.fit_vehicle_load),
    H.Hypothesis("unsupported_sleeper", "unsupported_sleeper", 1,
                 "a sleeper hangs from the rail with a gap under it (voided ballast)", H.fit_unsupported),
    H.Hypothesis("soft_spot", "soft_spot", 1, "the ballast and subgrade are soft over several sleepers",
                 H.fit_soft_spot),
    H.Hypothesis("pad_stiffness", "pad_stiffness", 1, "the rail pads are stiffer or softer than believed", H.fit_pad),
    H.Hypothesis("wheel_flat", "wheel_flat", 1, "a wheel has a flat that strikes the rail once per revolution",
                 dynamic.fit_wheel_flat),
    H.Hypothesis("rail_corrugation", "rail_corrugation", 1,
                 "the rail head is corrugated (a periodic irregularity)", dynamic.fit_corrugation),
    H.Hypothesis("sensor_gain", "sensor_gain", 1,
                 "a sensor's gain is off: it reads a fixed multiple of the motion it measures", gain.fit_sensor_gain),
)

GAIN_CHECK = ("a calibration of the sensor against a known displacement, or a second sensor of the same "
              "kind at the same place")
#: Pairs that some channel sets cannot separate, and the sensor that would.
CONFUSABLE = {
    frozenset({"pad_stiffness", "vehicle_load"}): "a sleeper deflection sensor next to a rail deflection sensor "
                                                  "(the pad's compression is their difference)",
    frozenset({"pad_stiffness", "soft_spot"}): "a sleeper deflection sensor (a pad shows in rail minus sleeper "
                                               "deflection, the ballast in the sleeper's own)",
    frozenset({"soft_spot", "unsupported_sleeper"}): "a sleeper deflection or acceleration sensor on the suspect "
                                                     "sleeper",
    frozenset({"vehicle_load", "soft_spot"}): "a second deflection sensor a few metres away (a load change shows "
                                              "everywhere, a soft spot only locally)",
    frozenset({"vehicle_load", "unsupported_sleeper"}): "a second deflection sensor a few metres away",
    frozenset({"sensor_gain", "unsupported_sleeper"}): GAIN_CHECK,
    frozenset({"sensor_gain", "soft_spot"}): GAIN_CHECK,
    frozenset({"sensor_gain", "pad_stiffness"}): GAIN_CHECK,
}


def baseline(problem, progress=None):
    """The believed scenario at the measured constant speed: (scorer, state)."""
    sc = problem.scenario
    vm = vehicle_model(sc.vehicle)
    k = fit_kinematics(problem.passages, problem.sign * vm.axle_offsets_m, accelerate=False) or problem.kin
    model = Model(sc, (k.A, k.B, 0.0))
    full = predict_full(problem, model)
    scorer = build_scorer(problem, model, full, predict_qs)
    fitter = Fitter(problem, scorer, state_of(problem, scorer, model, full))
    model = refine_kinematics(fitter, model)
    full = predict_full(problem, model)
    scorer = build_scorer(problem, model, full, predict_qs)
    return scorer, state_of(problem, scorer, model, full)


def _judge(problem, scorer, state, hyp, cand, dbic_sur, fitter, threshold, round_, log, floor=-np.inf):
    """Simulate a candidate with the solver and judge it twice: its Delta BIC on all data must
    exceed the threshold (and ``floor``, see JUDGED_LAST), and from round CV_FROM_ROUND on it must
    predict held-out passages (cross-validation, railedu.diagnose.crossval).  Returns (hyp, candidate,
    Delta BIC) or None."""
    c = confirm(problem, scorer, hyp, cand, fitter)
    dbic_full = scorer.delta_bic(state.obj, c.obj, c.n_params)
    gains = crossval.cv_gains(scorer, problem, state.full, c.prediction, c.model)
    cv_ok = all(gains[k] is None or gains[k] > CV_MIN_GAIN for k in CV_SPLITS_OF.get(hyp.key, CV_SPLITS))
    # the first effect is judged by its Delta BIC (calibrated on healthy tracks); every further one must
    # also predict held-out passages, so that it cannot merely absorb what an accepted effect left over
    need_cv = CROSS_VALIDATE and round_ >= CV_FROM_ROUND - 1
    passed = dbic_full > max(_threshold(hyp.key, threshold, round_), floor) and (cv_ok or not need_cv)
    log.append({"round": round_ + 1, "hypothesis": hyp.key, "parameters": c.parameters,
                "delta_bic_surrogate": round(float(dbic_sur), 1), "delta_bic": round(float(dbic_full), 1),
                "cv_gain": {k: None if g is None else round(float(g), 1) for k, g in gains.items()},
                "accepted": bool(passed)})
    return (hyp, c, dbic_full) if passed else None


def support_tie_break(options, margin: float = AMBIGUITY_MARGIN):
    """Choose between judged support options [(hyp, candidate, Delta BIC, ...)].

    The solver's evidence decides, unless the best unsupported sleeper and the best soft spot
    are within ``margin`` of each other (a tie: both explain a deeper basin near one place).
    Then the width of the basin decides: a soft spot fitted over at most ``NARROW_SPAN``
    sleepers is no wider than the basin of one sleeper without ballast (the rail's bending
    spreads either over several sleepers), so the single sleeper, the simpler structure, is
    kept; a soft spot over three or more sleepers is a broad basin and is kept itself."""
    best = max(options, key=lambda o: o[2])
    by_key = {}
    for o in options:
        if o[0].key not in by_key or o[2] > by_key[o[0].key][2]:
            by_key[o[0].key] = o
    u, s = by_key.get("unsupported_sleeper"), by_key.get("soft_spot")
    if u is None or s is None or abs(u[2] - s[2]) >= margin:
        return best
    a, b = s[1].structure
    return u if b - a + 1 <= NARROW_SPAN else s


def _support_choice(problem, scorer, state, judged, cands, fitter, threshold, round_, log, floor=-np.inf):
    """An unsupported sleeper and a soft spot look alike on the surrogate: judge the other one
    with the solver too (and, for a narrow soft spot, an unsupported sleeper under each of its
    sleepers) and choose by support_tie_break.  Returns ((hyp, candidate, Delta BIC), the
    surrogate Delta BIC of the choice)."""
    options = [judged]
    for h2, c2, d2 in cands:
        near = d2 > _threshold(h2.key, threshold, round_) - SCREEN_MARGIN
        if h2.key in SUPPORT_PAIR and h2.key != judged[0].key and near:
            other = _judge(problem, scorer, state, h2, c2, d2, fitter, threshold, round_, log, floor)
            if other is not None:
                options.append((*other, d2))
    soft = [o for o in options if o[0].key == "soft_spot"]
    if soft:
        a, b = max(soft, key=lambda o: o[2])[1].structure
        unsup = next(h for h in CATALOGUE if h.key == "unsupported_sleeper")
        done = {c2.structure for h2, c2, _ in cands if h2.key == unsup.key}
        for k in range(a, b + 1) if b - a + 1 <= NARROW_SPAN else ():
            if k in done:
                continue
            c = unsup.fit(fitter, structure=k)
            if c is None:
                continue
            d = scorer.delta_bic(state.obj, c.obj, c.n_params)
            other = _judge(problem, scorer, state, unsup, c, d, fitter, threshold, round_, log, floor)
            if other is not None:
                options.append((*other, d))
    choice = support_tie_break(options)
    return choice[:3], choice[3]


def _gain_ambiguities(fitter, cand, dbic, threshold) -> list:
    """Another deflection sensor whose gain explains the mismatch beyond the threshold as well:
    the recording shows the sensors' ratio, not which one is off (railedu.diagnose.gain)."""
    p = cand.parameters
    return [{"finding": f"sensor_gain ({p['channel']} reads {p['gain']:.3g} times the deflection)",
             "alternative": f"sensor_gain ({alt['channel']} reads {alt['gain']:.3g} times the deflection)",
             "alternative_parameters": alt,
             "delta_bic_gap": round(float(dbic - alt["delta_bic"]), 1),
             "sensor_that_would_settle_it": f"a calibration of {cand.parameters['channel']} and {alt['channel']} "
                                            "against a known displacement, or a third deflection sensor"}
            for alt in gain.alternatives(fitter, cand, threshold)]


def _threshold(key, threshold, round_=0):
    """The acceptance threshold of a hypothesis: its own where calibration gave one.

    ACCEPT_DELTA_BIC_ROUND_ONE holds thresholds calibrated per hypothesis on the first round
    of healthy tracks (a hypothesis whose null Delta BIC never comes near the common threshold
    need not wait for it); ACCEPT_DELTA_BIC_LATER those of later rounds, where the null is what a
    false candidate scores once a true effect is accepted (the benchmark's --calibrate-later:
    on 40 single-effect tracks the false support candidates stayed below 8); every other
    hypothesis uses the common threshold.  An explicit ``threshold`` other than the default
    overrides every per-hypothesis one."""
    if threshold != ACCEPT_DELTA_BIC:
        return threshold
    return ACCEPT_DELTA_BIC_ROUND_ONE.get(key, threshold) if round_ == 0 else ACCEPT_DELTA_BIC_LATER.get(key, threshold)


def _fitters(problem, scorer, quasi_scorer, state):
    """{"all": Fitter, "quasi": Fitter} with the state's -2 log L under each scorer (one Fitter
    when no channel was set aside)."""
    def make(sc):
        return Fitter(problem, sc, replace(state, obj=sc.objective(problem, state.full)))
    every = make(scorer)
    return {"all": every, "quasi": every if quasi_scorer is scorer else make(quasi_scorer)}


def _fitter_for(hyp, fitters):
    return fitters["all" if hyp.key in DYNAMIC else "quasi"]


def diagnose(recording, scenario, progress=None, threshold: float = ACCEPT_DELTA_BIC,
             max_findings: int = MAX_FINDINGS):
    """Diagnose a recording against a believed scenario; returns a railedu.diagnose.report.Report."""
    from railedu.diagnose.report import make_report
    t_start = time.perf_counter()
    say = progress or (lambda msg, frac: None)
    say("checking sensors and aligning the passage", 0.02)
    problem = build_problem(recording, scenario)
    say("simulating the believed model", 0.08)
    scorer, state = baseline(problem)
    base_state = state
    accepted, log, ambiguities = [], [], []
    n_full = 3
    quasi_scorer, kept = restrict_to_adequate(scorer, problem, state.full)
    for round_ in range(max_findings):
        fitters = _fitters(problem, scorer, quasi_scorer, state)
        taken = {a[1].key for a in accepted}
        found = None
        tried = []
        for group in (0, 1):
            cands = []
            for i, hyp in enumerate(h for h in CATALOGUE if h.group <= group and h.key not in taken):
                say(f"round {round_ + 1}: trying {hyp.key}", min(0.1 + 0.8 * (round_ + (i + 1) / 9) / MAX_FINDINGS, 0.9))
                if any(t[0].key == hyp.key for t in tried):
                    cands.append(next(t for t in tried if t[0].key == hyp.key))
                    continue
                f = _fitter_for(hyp, fitters)
                c = hyp.fit(f)
                if c is not None:
                    cands.append((hyp, c, f.scorer.delta_bic(f.state.obj, c.obj, c.n_params)))
            tried = cands
            # the strongest evidence first, among those near enough to their own threshold
            cands.sort(key=lambda t: -t[2])
            dynamic = bool(state.model.flats) or state.model.corrugation is not None
            eligible = [t for t in cands if t[2] > _threshold(t[0].key, threshold, round_) - SCREEN_MARGIN
                        or (dynamic and t[0].key in SCREENED_OUT_BY_DYNAMICS)]
            # a corrugation's fit is only as good as the train's timing (see JUDGED_LAST)
            eligible.sort(key=lambda t: t[0].key in JUDGED_LAST)      # stable: the order kept otherwise
            waiting = any(t[0].key in JUDGED_LAST and t[2] > _threshold(t[0].key, threshold, round_) for t in eligible)
            for hyp, c, dbic in eligible[:MAX_JUDGED]:
                f = _fitter_for(hyp, fitters)
                floor = threshold if waiting and hyp.key not in JUDGED_LAST else -np.inf
                judged = _judge(problem, f.scorer, f.state, hyp, c, dbic, f, threshold, round_, log, floor)
                if judged is None:
                    continue
                if hyp.key in SUPPORT_PAIR:
                    judged, dbic = _support_choice(problem, f.scorer, f.state, (*judged, dbic), cands, f,
                                                   threshold, round_, log, floor)
                hyp, c, dbic_full = judged
                found = (hyp, c, dbic_full, state)
                for h2, c2, d2 in cands:
                    pair = frozenset({hyp.key, h2.key})
                    if h2.key != hyp.key and pair in CONFUSABLE and d2 > dbic - AMBIGUITY_MARGIN:
                        ambiguities.append({"finding": hyp.key, "alternative": h2.key,
                                            "alternative_parameters": c2.parameters,
                                            "delta_bic_gap": round(float(dbic - d2), 1),
                                            "sensor_that_would_settle_it": CONFUSABLE[pair]})
                if hyp.key == "sensor_gain":
                    ambiguities += _gain_ambiguities(f, c, dbic_full, _threshold(hyp.key, threshold, round_))
                break
            if found:
                break
        n_full += sum(f.n_full for f in set(fitters.values()))
        if not found:
            break
        hyp, c, dbic, before = found
        accepted.append((hyp, c, dbic, before))
        state = realign(problem, scorer, State(c.model, c.prediction, predict_qs(problem, c.model),
                                               scorer.objective(problem, c.prediction)))
        n_full += 1
    # effects found early were fitted without the later ones: fit each again with the others present
    state, accepted = joint.refit_jointly(
        problem, scorer, state, accepted, confirm=confirm, say=say,
        fitter_for=lambda hyp, st: _fitter_for(hyp, _fitters(problem, scorer, quasi_scorer, st)))
    # an accepted axle layout is fitted again at every realignment (railedu.diagnose.refine.refit_layout),
    # a closing gap scaled by a later load change (railedu.diagnose.hypotheses.scaled_gaps)
    accepted = [(h, layout.as_refitted(c, problem.scenario.vehicle, state.model) if h.key == "vehicle_layout"
                 else H.with_final_gap(c, state.model), d, b) for h, c, d, b in accepted]
    say("writing the report", 0.95)
    return make_report(problem, scorer, base_state, state, accepted, ambiguities, log,
                       wall_s=time.perf_counter() - t_start, n_full=n_full, threshold=threshold,
                       model_form_channels=[ch for ch, k in zip(problem.channels, kept) if not k])


def round_one_statistics(recording, scenario, n_confirm: int = 3) -> dict:
    """{hypothesis: Delta BIC} of the first round, the best ``n_confirm`` by the surrogate
    simulated with the solver: the statistic whose null distribution calibrates the threshold."""
    problem = build_problem(recording, scenario)
    scorer, state = baseline(problem)
    fitters = _fitters(problem, scorer, restrict_to_adequate(scorer, problem, state.full)[0], state)
    cands = []
    for hyp in CATALOGUE:
        f = _fitter_for(hyp, fitters)
        c = hyp.fit(f)
        if c is not None:
            cands.append((hyp, c, f.scorer.delta_bic(f.state.obj, c.obj, c.n_params)))
    cands.sort(key=lambda t: -t[2])
    out = {}
    for hyp, c, d in cands:
        if len(out) < n_confirm:
            f = _fitter_for(hyp, fitters)
            c = confirm(problem, f.scorer, hyp, c, f)
            out[hyp.key] = float(f.scorer.delta_bic(f.state.obj, c.obj, c.n_params))
        else:
            out[hyp.key + " (surrogate)"] = float(d)
    return out


def try_hypothesis(problem, state, effect: str, **params):
    """The surrogate prediction (n_c, n_w) and the relative RMS residual (vs the believed model)
    of one hand-picked hypothesis: for students trying ideas before the search.

    effect: "none", "unsupported_sleeper" (sleeper, gap_mm or None), "soft_spot"
    (from_sleeper, to_sleeper, stiffness_factor), "pad_stiffness" (factor),
    "vehicle_load" (load_factor), "sensor_gain" (channel: name or index, gain).
    """
    from railedu.track import Defect
    m = state.model
    if effect == "sensor_gain":
        ch = params["channel"]
        c = problem.channels.index(ch) if isinstance(ch, str) else int(ch)
        pred = np.array(state.full, float)
        pred[c] *= float(params["gain"]) / gain.gain_of(m, c)
        return pred, _relative_rms(problem, state.full, pred)
    if effect == "unsupported_sleeper":
        m = H.with_defect(m, Defect("unsupported_sleeper", sleeper=int(params["sleeper"]), gap_mm=params.get("gap_mm")))
    elif effect == "soft_spot":
        m = H.with_defect(m, Defect("soft_spot", from_sleeper=int(params["from_sleeper"]),
                                    to_sleeper=int(params["to_sleeper"]),
                                    stiffness_factor=float(params["stiffness_factor"])))
    elif effect == "pad_stiffness":
        m = H.with_defect(m, Defect("pad_stiffness", sleeper=None, factor=float(params["factor"])))
    elif effect == "vehicle_load":
        m = replace(m, scenario=replace(m.scenario, vehicle=H.scaled_vehicle(m.scenario.vehicle,
                                                                             float(params["load_factor"]))))
    elif effect != "none":
        from railedu.errors import InputError
        raise InputError("effect", effect, "allowed: none, unsupported_sleeper, soft_spot, pad_stiffness, "
                                           "vehicle_load, sensor_gain")
    pred = state.full + predict_qs(problem, m) - state.qs
    return pred, _relative_rms(problem, state.full, pred)


def _relative_rms(problem, before, after) -> float:
    """RMS over the channels of (residual of ``after``) / (residual of ``before``)."""
    ratios = []
    for c in range(problem.n_channels):
        u = problem.usable[c]
        ratios.append(np.sum((problem.y[c] - after[c])[u] ** 2) / np.sum((problem.y[c] - before[c])[u] ** 2))
    return float(np.sqrt(np.mean(ratios)))
