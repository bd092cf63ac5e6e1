"""The catalogue of physics a model may have left out: each a model extension, a signature
test and a fit of bounded, physically meaningful parameters.

=====================  ===========================================  ==============================
effect                 model extension (railedu objects)            parameters (bounds)
=====================  ===========================================  ==============================
speed_change           constant acceleration x_1 = A + B t + C t^2  acceleration (|a| <= 3 m/s^2)
vehicle_mismatch       axle layout (axle_spacing_m,                 layout: spacing 1-4 m, bogie
                       bogie_centres_m) or axle load (car body       centres 5-25 m; load factor
                       mass so that every wheel load scales)         0.45-2
unsupported_sleeper    Defect("unsupported_sleeper"): no ballast,   sleeper near a sensor; gap
                       or a ballast gap that closes under load      0.02-3 mm or never closed
soft_spot              Defect("soft_spot"): ballast and subgrade    2-6 sleepers; factor 0.05-0.85
                       stiffness times a factor
pad_stiffness          Defect("pad_stiffness", sleeper=None)        factor 0.15-6
wheel_flat             WheelFlat on one wheel (length sqrt(8 R d))  wheel; depth 0.1-4 mm
rail_corrugation       r(x) = a sin(2 pi x / l) + b cos(2 pi x / l)  wavelength 0.03-1 m,
                                                                    amplitude <= 0.5 mm
sensor_clipping        (railedu.diagnose.sensors: clipped samples   channel, limit
                       are excluded from every fit)
sensor_gain            one deflection channel of the model times g  channel; gain 0.2-5, not
                       (railedu.diagnose.gain)                      within 10 % of 1
=====================  ===========================================  ==============================

Signature tests say where an effect would show, before it is fitted: a support defect
changes the deflection of every axle near one place along the track; pads change the rail
deflection but hardly the sleeper's; a load change scales all deflections alike; a speed
change stretches the time between passages as the train goes on; a wheel flat strikes
with one wheel only, as a short broadband burst; corrugation is a spectral line at
f = v / wavelength that is not a harmonic of the sleeper passing frequency v / a.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import least_squares, minimize

from railedu.track import Defect
from railedu.vehicle import MovingLoad, MovingMass, QuarterCar, RailVehicle, vehicle_model
from railedu.diagnose.align import KinematicFit
from railedu.diagnose.fit import Candidate, interval_1d, minimise_1d
from railedu.diagnose.problem import Model, wheel_positions

NEAR_SENSOR_M = 2.5


@dataclass(frozen=True)
class Hypothesis:
    """One catalogue entry: key, effect name, group (0: kinematics and vehicle, tested
    first; 1: track and wheels), plain-word description, and its fit function."""
    key: str
    effect: str
    group: int
    plain: str
    fit: object


# --------------------------------------------------------------------------- helpers

def with_defect(model: Model, defect: Defect) -> Model:
    tr = model.scenario.track
    return replace(model, scenario=replace(model.scenario, track=replace(tr, defects=tr.defects + (defect,))))


def near_sleepers(problem, reach_m=NEAR_SENSOR_M) -> list:
    tr = problem.scenario.track
    a = tr.sleeper_spacing_m
    return [k for k in range(1, tr.n_sleepers + 1) if np.min(np.abs(problem.x_m - (k - 1) * a)) <= reach_m]


def weighted_residuals(fitter, prediction):
    """Residuals scaled by the current misfit level of each channel (for least squares)."""
    p = fitter.problem
    _, _, sig, _ = fitter.scorer.evaluate(p, fitter.state.full)
    nu = fitter.scorer.n_eff / fitter.scorer.n_use
    out = [np.sqrt(nu[c]) * (p.y[c] - prediction[c])[fitter.scorer.usable[c]] / sig[c] for c in range(p.n_channels)]
    return np.concatenate(out)


def scaled_vehicle(vehicle, factor: float):
    """The vehicle with every static wheel load times ``factor`` (car-body mass for a rail vehicle)."""
    if isinstance(vehicle, RailVehicle):
        n_w = 2 * vehicle.axles_per_bogie
        total = vehicle.carbody_mass_kg + 2 * vehicle.bogie_mass_kg + n_w * vehicle.wheel_mass_kg
        body = factor * total - 2 * vehicle.bogie_mass_kg - n_w * vehicle.wheel_mass_kg
        return replace(vehicle, carbody_mass_kg=max(body, 1.0))
    if isinstance(vehicle, MovingLoad):
        return replace(vehicle, wheel_load_N=tuple(np.atleast_1d(vehicle.wheel_load_N) * factor))
    if isinstance(vehicle, MovingMass):
        return replace(vehicle, wheel_load_N=vehicle.wheel_load_N * factor)
    if isinstance(vehicle, QuarterCar):
        return replace(vehicle, body_mass_kg=vehicle.body_mass_kg * factor)
    return vehicle


def mean_wheel_load_N(vehicle) -> float:
    """The mean static wheel load of a vehicle [N]."""
    return float(np.mean(vehicle_model(vehicle).static_wheel_load_N))


def min_load_factor(vehicle) -> float:
    if isinstance(vehicle, RailVehicle):
        n_w = 2 * vehicle.axles_per_bogie
        total = vehicle.carbody_mass_kg + 2 * vehicle.bogie_mass_kg + n_w * vehicle.wheel_mass_kg
        return max(0.45, 1.05 * (2 * vehicle.bogie_mass_kg + n_w * vehicle.wheel_mass_kg) / total)
    return 0.45


# --------------------------------------------------------------------------- kinematics and vehicle

#: The constant-speed alignment resolves the speed to about 1 % (fixed-offset passage fits on six
#: healthy generated tracks: 0.04-0.9 % from the true speed); a smaller change over the passage is
#: not reported as a speed change.
SPEED_MIN_CHANGE = 0.01
#: Where no axle was timed model-free the kinematics are polished on the evidence (Nelder-Mead from the
#: least squares' solution: first steps 5 mm, 0.1 m/s and 2 SPEED_POLISH_HALF_ACC m/s^2; at most
#: SPEED_POLISH_MAXFEV surrogate runs).
SPEED_POLISH_HALF_ACC = 0.5
SPEED_POLISH_MAXFEV = 80
#: ... and the polished kinematics replace the least squares' only when the surrogate's -2 log L falls by
#: more than this.  Smaller gains are within what the surrogate's evidence differs from the solver's:
#: 206 (a speed change alone) gained 8.0 on the surrogate, 4.6 with the solver, for a rate 25 % off
#: where the least squares' is 8 % off; 705 (with a wheel flat) 2.2 on the surrogate and -7.3 with the
#: solver.  701 gains 22.7 (and 68.9 against 45 once judged).
SPEED_POLISH_MIN_GAIN = 10.0


def passage_span_s(problem, kin, vehicle) -> tuple[float, float]:
    """Recording times [s] at which the first axle reaches the first sensor and the last axle the
    last one, from the kinematics kin = (A, B, C) (first axle at A + B t + C t^2) and the axle
    offsets: the span over which a speed change is read.  (Read off the model, not off the bumps
    detected in the recording: a deep soft spot can merge them, benchmark 701.)"""
    k = KinematicFit(*kin, np.zeros(1), False, 0.0, 0, ())
    o_last = float(np.max(vehicle_model(vehicle).axle_offsets_m))
    lo, hi = float(problem.x_m.min()), float(problem.x_m.max())
    if problem.sign > 0:
        return k.time_at(lo), k.time_at(hi + o_last)
    return k.time_at(hi), k.time_at(lo - o_last)


def _polished(x, u):
    """(position, speed, half acceleration) at the middle time moved by the polish's u (see below)."""
    return [x[0] + 0.005 * u[0], x[1] + 0.1 * u[1], float(np.clip(x[2] + SPEED_POLISH_HALF_ACC * u[2], -1.5, 1.5))]


def fit_speed_change(fitter, structure=None):
    p, st = fitter.problem, fitter.state
    # start from the model-free fit of the passage times (exact kinematics, no track model), and from
    # the current alignment with the model-free acceleration added
    starts = ([(p.kin.A, p.kin.B, p.kin.C), (st.model.kin[0], st.model.kin[1], p.kin.C)] if structure is None
              else [st.model.kin])
    t_mid = float(np.mean(p.t_s))

    def kin_of(x):
        # x = (position, speed, half acceleration) at the window's middle time: well scaled
        return (x[0] - x[1] * t_mid + x[2] * t_mid**2, x[1] - 2 * x[2] * t_mid, x[2])

    def res(x):
        return weighted_residuals(fitter, fitter.surrogate(replace(st.model, kin=kin_of(x))))
    best = None
    for A, B, C in starts:
        C = float(np.clip(C, -1.5, 1.5))       # the bound below: |a| <= 3 m/s^2
        x0 = [A + B * t_mid + C * t_mid**2, B + 2 * C * t_mid, C]
        sol = least_squares(res, x0, x_scale=[0.01, 0.01 * abs(x0[1]), 0.05], diff_step=[1e-6, 1e-6, 1e-3],
                            bounds=([-np.inf, -np.inf, -1.5], [np.inf, np.inf, 1.5]), max_nfev=40)
        for x in (x0, sol.x):
            o = fitter.objective(fitter.surrogate(replace(st.model, kin=kin_of(x))))
            if best is None or o < best[0]:
                best = (o, list(x), sol)
    o, x, sol = best

    # the least squares weigh the raw residual; the evidence fits the track's scatter, a time shift
    # and a speed scale as well, and can prefer another rate (701, a speed change over a deep soft
    # spot: 0.52 m/s^2 from the least squares, 1.32 from the evidence, 1.37 true).  Where no axle was
    # timed model-free the waveforms are all there is, and the rate is polished on the evidence (kept
    # when it gains beyond SPEED_POLISH_MIN_GAIN); where the passage times give the rate, they hold it
    # (1701: polished before its soft spot was modelled, the rate went from 1.45 to 2.33 for a true
    # 1.19, took up the soft spot's evidence and was accepted in its place)
    if p.kin.n_passages == 0:
        def evidence(u):
            return fitter.objective(fitter.surrogate(replace(st.model, kin=kin_of(_polished(x, u)))))
        pol = minimize(evidence, [0.0, 0.0, 0.0], method="Nelder-Mead",
                       options={"initial_simplex": np.vstack([np.zeros(3), np.eye(3)]), "xatol": 0.02,
                                "fatol": 0.2, "maxfev": SPEED_POLISH_MAXFEV})
        if pol.fun < o - SPEED_POLISH_MIN_GAIN:
            x = _polished(x, pol.x)
    model = replace(st.model, kin=kin_of(x))
    pred = fitter.surrogate(model)
    kin = model.kin
    acc = 2 * kin[2] * p.sign
    t_first, t_last = passage_span_s(p, kin, st.model.scenario.vehicle)
    v0 = abs(kin[1] + 2 * kin[2] * t_first)
    v1 = abs(kin[1] + 2 * kin[2] * t_last)
    J = sol.jac
    try:
        cov = np.linalg.inv(J.T @ J)
        sa = 2 * np.sqrt(max(cov[2, 2], 0.0)) * 1.96
    except np.linalg.LinAlgError:
        sa = float("nan")
    if abs(v1 - v0) < SPEED_MIN_CHANGE * max(v0, v1):
        return None     # within what the alignment resolves: a constant speed
    params = {"v_start_kmh": round(v0 * 3.6, 2), "v_end_kmh": round(v1 * 3.6, 2), "acceleration_ms2": round(acc, 3)}
    return Candidate("speed_change", "speed_change", params, model, fitter.objective(pred), pred, 1,
                     intervals={"acceleration_ms2": [round(acc - sa, 3), round(acc + sa, 3)]},
                     structure="kinematics")


#: A global pad factor within exp(+-0.2) = 0.82-1.22 is inside the pads' normal scatter (+-25 %
#: sleeper to sleeper, global prior 15 %): not a finding.
PAD_MIN_LOG_CHANGE = 0.2
#: A pad factor fitted within exp(+-0.01) of the search's bounds (0.15-6) is a bound, not a value.
PAD_AT_BOUND_LOG = 0.01


def fit_vehicle_load(fitter, structure=None):
    st = fitter.state
    veh = st.model.scenario.vehicle
    w0 = mean_wheel_load_N(veh)

    def make(lf):
        sc = st.model.scenario
        return replace(st.model, scenario=replace(sc, vehicle=scaled_vehicle(veh, float(np.exp(lf))),
                                                  track=scaled_gaps(sc.track, float(np.exp(lf)))))
    lo, hi = np.log(min_load_factor(veh)), np.log(2.0)
    f = lambda lf: fitter.sur_obj(make(lf))  # noqa: E731
    x, fx = minimise_1d(f, lo, hi, 0.005)
    model = make(x)
    pred = fitter.surrogate(model)
    a, b = interval_1d(f, x, fx, lo, hi)
    w1 = mean_wheel_load_N(model.scenario.vehicle)
    params = {"detail": f"axle load {w1 / w0:.2f} times the believed one ({w1 / 1e3:.1f} kN per wheel on the "
                        f"modelled rail, believed {w0 / 1e3:.1f} kN)", "load_factor": round(w1 / w0, 4)}
    scaled = [f"the closing gap under sleeper {d.sleeper} scaled with it, {d0.gap_mm:.3f} -> {d.gap_mm:.3f} mm"
              for d0, d in zip(st.model.scenario.track.defects, model.scenario.track.defects) if d0 != d]
    return Candidate("vehicle_load", "vehicle_mismatch", params, model, fx, pred, 1,
                     intervals={"load_factor": [round(float(np.exp(a)), 3), round(float(np.exp(b)), 3)]},
                     notes=tuple(scaled), structure="load")


def scaled_gaps(track, factor: float):
    """The track with every closing gap under an unsupported sleeper times ``factor``.

    Quasi-statically the rail's deflection u is homogeneous of degree one in the wheel loads P and
    the gaps g together, u(s P, s g) = s u(P, g): a gap fitted under the believed load is the true
    gap over the load factor (benchmark 703: a gap of 0.336 mm under a wagon 0.70 times as heavy was
    fitted as 0.43-0.47 mm under the believed one).  A load change therefore takes the gaps with it;
    a sleeper that never closes its gap (gap None) stays so."""
    if factor == 1.0 or not any(d.kind == "unsupported_sleeper" and d.gap_mm is not None for d in track.defects):
        return track
    return replace(track, defects=tuple(replace(d, gap_mm=d.gap_mm * factor)
                                        if d.kind == "unsupported_sleeper" and d.gap_mm is not None else d
                                        for d in track.defects))


# --------------------------------------------------------------------------- supports

#: The coarse grid on which every candidate sleeper's closing gap is first tried [mm].
COARSE_GAPS_MM = (0.1, 0.25, 0.6)
#: A gap fitted at this share of the sleeper's largest travel or more is one the axles never close
#: (``closing_travel_mm``): only a lower bound is reported.
NEVER_CLOSED_SHARE = 0.97


def fit_unsupported(fitter, structure=None):
    p, st = fitter.problem, fitter.state
    cands = [structure] if structure is not None else near_sleepers(p)
    never = []
    for k in cands:
        m = with_defect(st.model, Defect("unsupported_sleeper", sleeper=k, gap_mm=None))
        never.append((fitter.sur_obj(m), k))
    never.sort()
    best = (never[0][0], never[0][1], None)
    # a gap that closes has another signature than a sleeper that hangs throughout: each sleeper is
    # ranked by its best of a coarse gap grid as well, and the gap is refined on the three best
    coarse = sorted((min([o] + [fitter.sur_obj(with_defect(st.model, Defect("unsupported_sleeper", sleeper=k,
                                                                             gap_mm=g))) for g in COARSE_GAPS_MM]), k)
                    for o, k in never)
    for obj_k, k in coarse[:3]:
        f = lambda lg: fitter.sur_obj(with_defect(st.model, Defect("unsupported_sleeper", sleeper=k,  # noqa: E731
                                                                   gap_mm=float(np.exp(lg)))))
        lg, fg = minimise_1d(f, np.log(0.02), np.log(3.0), 0.02)
        if fg < best[0]:
            best = (fg, k, float(np.exp(lg)))
    obj, k, gap = best
    notes, intervals = [], {}
    if gap is not None:
        travel = closing_travel_mm(p, with_defect(st.model, Defect("unsupported_sleeper", sleeper=k, gap_mm=gap)))
        f = lambda lg: fitter.sur_obj(with_defect(st.model, Defect("unsupported_sleeper", sleeper=k,  # noqa: E731
                                                                   gap_mm=float(np.exp(lg)))))
        a, b = interval_1d(f, np.log(gap), obj, np.log(0.02), np.log(3.0))
        if gap >= NEVER_CLOSED_SHARE * travel:
            notes.append(f"the axles never close the gap: it is at least {travel:.2f} mm (only a lower bound "
                         "can be given)")
            gap = None
            intervals["gap_mm"] = [round(float(np.exp(a)), 3), None]
        else:
            intervals["gap_mm"] = [round(float(np.exp(a)), 3), round(float(np.exp(b)), 3)]
    if gap is None:
        never_obj = min(o for o, kk in never if kk == k)
        obj = min(obj, never_obj)
        intervals.setdefault("gap_mm", [None, None])
    near = sorted(kk for o, kk in never if o <= never[0][0] + 2 * 3.84)
    intervals["sleeper"] = [min(near + [k]), max(near + [k])]
    model = with_defect(st.model, Defect("unsupported_sleeper", sleeper=k, gap_mm=gap))
    pred = fitter.surrogate(model)
    params = {"sleeper": int(k), "gap_mm": None if gap is None else round(gap, 3)}
    return Candidate("unsupported_sleeper", "unsupported_sleeper", params, model, fitter.objective(pred), pred,
                     2, intervals=intervals, notes=tuple(notes), structure=k)


def closing_travel_mm(problem, model) -> float:
    """The largest travel [mm] of the model's gapped sleeper towards its ballast, quasi-statically,
    as if the gap never closed: a gap at least this wide is never closed by the axles."""
    from railedu.diagnose import quasistatic
    il = quasistatic.influence_lines(model.scenario.track, problem.quantities, problem.x_m)
    vm = vehicle_model(model.scenario.vehicle)
    return float(quasistatic.sleeper_travel_m(il, wheel_positions(problem, model.kin, vm.axle_offsets_m),
                                              vm.static_wheel_load_N).max() * 1e3)


def with_gap(model, sleeper: int, gap_mm):
    """The model with the gap under ``sleeper``'s unsupported-sleeper defect set to ``gap_mm``."""
    tr = model.scenario.track
    defects = tuple(replace(d, gap_mm=gap_mm) if d.kind == "unsupported_sleeper" and d.sleeper == sleeper else d
                    for d in tr.defects)
    return replace(model, scenario=replace(model.scenario, track=replace(tr, defects=defects)))


def with_final_gap(cand, final_model):
    """An accepted closing-gap finding with the gap that the final model holds under its sleeper:
    a load change found later scales the gaps with it (``scaled_gaps``), the interval alike."""
    g0 = cand.parameters.get("gap_mm")
    g = next((d.gap_mm for d in final_model.scenario.track.defects
              if d.kind == "unsupported_sleeper" and d.sleeper == cand.parameters.get("sleeper")), None)
    if cand.key != "unsupported_sleeper" or g0 is None or g is None or round(g, 3) == g0:
        return cand
    ratio = g / g0
    intervals = dict(cand.intervals)
    if "gap_mm" in intervals:
        intervals["gap_mm"] = [None if v is None else round(v * ratio, 3) for v in intervals["gap_mm"]]
    return replace(cand, parameters={**cand.parameters, "gap_mm": round(g, 3)}, intervals=intervals,
                   notes=tuple(cand.notes) + (f"the gap scaled with the axle load found with it, {g0:.3f} -> "
                                              f"{g:.3f} mm",))


def fit_soft_spot(fitter, structure=None):
    p, st = fitter.problem, fitter.state
    near = near_sleepers(p, NEAR_SENSOR_M + 1.0)
    n = p.scenario.track.n_sleepers
    spans = [structure] if structure is not None else [(a, a + L - 1) for a in near for L in range(2, 7)
                                                       if a + L - 1 <= n]

    def make(span, lf):
        return with_defect(st.model, Defect("soft_spot", from_sleeper=span[0], to_sleeper=span[1],
                                            stiffness_factor=float(np.exp(lf))))
    coarse = sorted((fitter.sur_obj(make(s, np.log(0.35))), s) for s in spans)
    best = None
    for _, s in coarse[:4]:
        f = lambda lf, s=s: fitter.sur_obj(make(s, lf))  # noqa: E731
        x, fx = minimise_1d(f, np.log(0.05), np.log(0.85), 0.01)
        if best is None or fx < best[0]:
            best = (fx, s, x, f)
    fx, s, x, f = best
    a, b = interval_1d(f, x, fx, np.log(0.05), np.log(0.85))
    model = make(s, x)
    pred = fitter.surrogate(model)
    params = {"from_sleeper": int(s[0]), "to_sleeper": int(s[1]), "stiffness_factor": round(float(np.exp(x)), 3)}
    return Candidate("soft_spot", "soft_spot", params, model, fitter.objective(pred), pred, 3,
                     intervals={"stiffness_factor": [round(float(np.exp(a)), 3), round(float(np.exp(b)), 3)]},
                     structure=s)


def fit_pad(fitter, structure=None):
    st = fitter.state
    make = lambda lf: with_defect(st.model, Defect("pad_stiffness", sleeper=None,  # noqa: E731
                                                   factor=float(np.exp(lf))))
    f = lambda lf: fitter.sur_obj(make(lf))  # noqa: E731
    lo, hi = np.log(0.15), np.log(6.0)
    x, fx = minimise_1d(f, lo, hi, 0.005)
    if abs(x) < PAD_MIN_LOG_CHANGE:
        return None     # within the pads' normal scatter
    a, b = interval_1d(f, x, fx, lo, hi)
    model = make(x)
    pred = fitter.surrogate(model)
    interval, notes = [round(float(np.exp(a)), 3), round(float(np.exp(b)), 3)], ()
    if min(x - lo, hi - x) < PAD_AT_BOUND_LOG:      # the data say only "at least" / "at most"
        side = "at least" if hi - x < PAD_AT_BOUND_LOG else "at most"
        interval[1 if side == "at least" else 0] = None
        notes = (f"at the bound of the search ({np.exp(lo):.2f}-{np.exp(hi):.0f}): the pads are {side} "
                 f"{np.exp(x):.2f} times as stiff as believed (only a bound can be given)",)
    return Candidate("pad_stiffness", "pad_stiffness", {"factor": round(float(np.exp(x)), 3)}, model, fx, pred, 1,
                     intervals={"factor": interval}, notes=notes, structure="all")
