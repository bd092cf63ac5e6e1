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
from scipy.optimize import least_squares

from railedu.track import Defect
from railedu.vehicle import MovingLoad, MovingMass, QuarterCar, RailVehicle, vehicle_model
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
            m = replace(st.model, kin=kin_of(x))
            pr_ = fitter.surrogate(m)
            o = fitter.objective(pr_)
            if best is None or o < best[0]:
                best = (o, m, pr_, sol)
    _, model, pred, sol = best
    kin = model.kin
    acc = 2 * kin[2] * p.sign
    t_first = p.passages.times_s[0][0] if len(p.passages.times_s[0]) else p.t_s[0]
    t_last = max((tt[-1] for tt in p.passages.times_s if len(tt)), default=p.t_s[-1])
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


LAYOUT_MIN_DEVIATION_M = 0.1
LAYOUT_MIN_CHANGE = 0.05      # vehicle drawings are exact: a fitted change below 5 % is model error
#: Passage times scale with axle offsets / speed: a layout that is the believed one times a common
#: factor s is a speed error of the same size.  The speed is known to PRIOR["speed"] = 3 % (select.py),
#: so a pure scale counts only beyond three times that.
LAYOUT_MIN_SCALE = 0.09
#: The shape of the layout (axle spacing over bogie centres) is timed at one sensor whatever the
#: speed: intervals of 80-600 ms to about 1 ms, i.e. 1-1.5 %; a shape change beyond 3 % is measured.
LAYOUT_MIN_SHAPE = 0.03
#: A global pad factor within exp(+-0.2) = 0.82-1.22 is inside the pads' normal scatter (+-25 %
#: sleeper to sleeper, global prior 15 %): not a finding.
PAD_MIN_LOG_CHANGE = 0.2
PATTERN_MIN_DEVIATION = 0.02


def layout_signature(problem, vehicle) -> bool:
    """Do the passage times contradict the believed axle layout?  With two sensor positions
    the offsets are measured (deviation > LAYOUT_MIN_DEVIATION_M); with one, the pattern of
    intervals between passages (share of each interval, deviation > PATTERN_MIN_DEVIATION)."""
    from railedu.diagnose.align import fit_kinematics
    vm = vehicle_model(vehicle)
    o = vm.axle_offsets_m
    counts = [len(tt) for tt in problem.passages.times_s]
    if any(n_ != len(o) for n_ in counts if n_):
        return True
    if len(set(np.round(problem.x_m, 3))) >= 2:
        free = fit_kinematics(problem.passages, problem.sign * o, free_offsets=True)
        if free is not None:
            return bool(np.max(np.abs(np.abs(free.offsets_m) - o)) > LAYOUT_MIN_DEVIATION_M)
    for tt in problem.passages.times_s:
        if len(tt) == len(o):
            d = np.diff(tt) / np.ptp(tt)
            return bool(np.max(np.abs(d - np.diff(o) / np.ptp(o))) > PATTERN_MIN_DEVIATION)
    return False


def _measured_layout(problem, veh, C: float):
    """(axle spacing, bogie centres, A, B) from the free-offset fit of the passage times, its
    x = A + B t + C t^2 taken at the model's C (matched in position and speed at the middle of
    the passages); None with one sensor position or a pattern that is not two bogies."""
    from railedu.diagnose.align import fit_kinematics
    if len(set(np.round(problem.x_m, 3))) < 2:
        return None
    free = fit_kinematics(problem.passages, problem.sign * vehicle_model(veh).axle_offsets_m, free_offsets=True)
    n = veh.axles_per_bogie
    if free is None or len(free.offsets_m) != 2 * n or n < 2:
        return None
    o = np.abs(free.offsets_m)
    spacing = float(np.mean(np.concatenate([np.diff(o[:n]), np.diff(o[n:])])))
    centres = float(np.mean(o[n:]) - np.mean(o[:n]))
    if not (0.8 < spacing < 5 and centres > (n - 1) * spacing):
        return None
    tm = float(np.mean(np.concatenate([t for t in problem.passages.times_s if len(t)])))
    B = free.B + 2.0 * (free.C - C) * tm
    A = free.A + free.B * tm + free.C * tm**2 - B * tm - C * tm**2
    return spacing, centres, A, B


def fit_vehicle_layout(fitter, structure=None):
    """Axle spacing and bogie centres (and the train's position) fitted to the waveforms.

    Kinematics before mechanics: with two sensor positions the passage times measure the axle
    offsets and the speed without any track model, and the speed is then held at that value.
    A layout scaled by s with the speed scaled by s times the passages at one sensor alike,
    and the waveforms alone decide between them by the width of the bumps, which an unmodelled
    support defect widens: vehicle_layout+unsupported_sleeper-707 fitted 1.61 / 11.74 m at
    19.4 m/s for the true 2.04 / 14.51 m at 23.9 m/s (the passage times said 24.2 m/s), and
    the slower train then absorbed the unsupported sleeper."""
    p, st = fitter.problem, fitter.state
    veh = st.model.scenario.vehicle
    if not isinstance(veh, RailVehicle) or (structure is None and not layout_signature(p, veh)):
        return None
    A, B, C = st.model.kin
    measured = _measured_layout(p, veh, C)
    starts = [(veh.axle_spacing_m, veh.bogie_centres_m)] + ([measured[:2]] if measured else [])

    def make(x):
        v = replace(veh, axle_spacing_m=float(x[0]), bogie_centres_m=float(x[1]))
        return replace(st.model, scenario=replace(st.model.scenario, vehicle=v), kin=(x[2], x[3], C))
    if measured is None:        # spacing, centres, A, B
        def unpack(y):
            return y
        a0, scale, step, lo, hi = [A, B], [0.01, 0.01 * abs(B)], [1e-7, 1e-6], [-np.inf] * 2, [np.inf] * 2
    else:                       # spacing, centres, A at the measured speed
        def unpack(y):
            return [y[0], y[1], y[2], measured[3]]
        a0, scale, step, lo, hi = [measured[2]], [0.01], [1e-7], [-np.inf], [np.inf]

    def res(y):
        if y[1] <= (veh.axles_per_bogie - 1) * y[0] + 0.5:
            return 1e3 * np.ones(sum(fitter.scorer.n_use.astype(int)))
        return weighted_residuals(fitter, fitter.surrogate(make(unpack(y))))
    best = None
    for s, c in starts:
        sol = least_squares(res, [s, c] + a0, x_scale=[0.05, 0.1] + scale, diff_step=[1e-4, 1e-4] + step,
                            bounds=([1.0, 5.0] + lo, [4.0, 25.0] + hi), max_nfev=40)
        x = np.asarray(unpack(sol.x), float)
        model = make(x)
        pred = fitter.surrogate(model)
        obj = fitter.objective(pred)
        if best is None or obj < best[0]:
            best = (obj, model, pred, x, sol)
    obj, model, pred, x, sol = best
    r1, r2 = x[0] / veh.axle_spacing_m, x[1] / veh.bogie_centres_m
    if max(abs(r1 - 1), abs(r2 - 1)) < LAYOUT_MIN_CHANGE:
        return None     # the believed vehicle, up to the model's own error: not a different vehicle
    scale, shape = np.sqrt(r1 * r2), r1 / r2
    if abs(shape - 1) < LAYOUT_MIN_SHAPE and abs(np.log(scale)) < LAYOUT_MIN_SCALE:
        return None     # the believed layout scaled by a few per cent: a speed error, not another vehicle
    params = {"detail": f"axle layout: axles {x[0]:.2f} m apart in a bogie (believed {veh.axle_spacing_m:.2f} m), "
                        f"bogie centres {x[1]:.2f} m apart (believed {veh.bogie_centres_m:.2f} m)",
              "axle_spacing_m": round(float(x[0]), 3), "bogie_centres_m": round(float(x[1]), 3)}
    # intervals: the curvature of sum(res^2) = -2 log L gives a few millimetres, far less than the
    # common scale that trades with the speed (see LAYOUT_MIN_SCALE: 707 fitted 1.958 m for 2.042,
    # 110 2.073 m for 1.961); the interval is the fitted value times 1 -+ LAYOUT_MIN_SCALE, widened
    # by the curvature's 95 %
    try:
        sd = 1.96 * np.sqrt(np.maximum(np.diag(np.linalg.inv(sol.jac.T @ sol.jac))[:2], 0.0))
    except np.linalg.LinAlgError:
        sd = np.zeros(2)
    intervals = {k: [round(float(x[i] * (1 - LAYOUT_MIN_SCALE) - sd[i]), 3),
                     round(float(x[i] * (1 + LAYOUT_MIN_SCALE) + sd[i]), 3)]
                 for i, k in enumerate(("axle_spacing_m", "bogie_centres_m"))}
    return Candidate("vehicle_layout", "vehicle_mismatch", params, model, obj, pred, 2, intervals=intervals,
                     structure="layout")


def fit_vehicle_load(fitter, structure=None):
    st = fitter.state
    veh = st.model.scenario.vehicle
    w0 = float(np.mean(vehicle_model(veh).static_wheel_load_N))

    def make(lf):
        return replace(st.model, scenario=replace(st.model.scenario, vehicle=scaled_vehicle(veh, float(np.exp(lf)))))
    lo, hi = np.log(min_load_factor(veh)), np.log(2.0)
    f = lambda lf: fitter.sur_obj(make(lf))  # noqa: E731
    x, fx = minimise_1d(f, lo, hi, 0.005)
    model = make(x)
    pred = fitter.surrogate(model)
    a, b = interval_1d(f, x, fx, lo, hi)
    w1 = float(np.mean(vehicle_model(model.scenario.vehicle).static_wheel_load_N))
    params = {"detail": f"axle load {w1 / w0:.2f} times the believed one ({w1 / 1e3:.1f} kN per wheel on the "
                        f"modelled rail, believed {w0 / 1e3:.1f} kN)", "load_factor": round(w1 / w0, 4)}
    return Candidate("vehicle_load", "vehicle_mismatch", params, model, fx, pred, 1,
                     intervals={"load_factor": [round(float(np.exp(a)), 3), round(float(np.exp(b)), 3)]},
                     structure="load")


# --------------------------------------------------------------------------- supports

#: The coarse grid on which every candidate sleeper's closing gap is first tried [mm].
COARSE_GAPS_MM = (0.1, 0.25, 0.6)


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
    from railedu.diagnose import quasistatic
    for obj_k, k in coarse[:3]:
        f = lambda lg: fitter.sur_obj(with_defect(st.model, Defect("unsupported_sleeper", sleeper=k,  # noqa: E731
                                                                   gap_mm=float(np.exp(lg)))))
        lg, fg = minimise_1d(f, np.log(0.02), np.log(3.0), 0.02)
        if fg < best[0]:
            best = (fg, k, float(np.exp(lg)))
    obj, k, gap = best
    notes, intervals = [], {}
    if gap is not None:
        m = with_defect(st.model, Defect("unsupported_sleeper", sleeper=k, gap_mm=gap))
        il = quasistatic.influence_lines(m.scenario.track, p.quantities, p.x_m)
        vm = vehicle_model(m.scenario.vehicle)
        travel = quasistatic.sleeper_travel_m(il, wheel_positions(p, m.kin, vm.axle_offsets_m),
                                              vm.static_wheel_load_N).max() * 1e3
        f = lambda lg: fitter.sur_obj(with_defect(st.model, Defect("unsupported_sleeper", sleeper=k,  # noqa: E731
                                                                   gap_mm=float(np.exp(lg)))))
        a, b = interval_1d(f, np.log(gap), obj, np.log(0.02), np.log(3.0))
        if gap >= 0.97 * travel:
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
    return Candidate("pad_stiffness", "pad_stiffness", {"factor": round(float(np.exp(x)), 3)}, model, fx, pred, 1,
                     intervals={"factor": [round(float(np.exp(a)), 3), round(float(np.exp(b)), 3)]},
                     structure="all")
