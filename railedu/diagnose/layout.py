"""Vehicle mismatch by axle layout: the axles are not where the believed vehicle has them.

Kinematics before mechanics: the passage times at two sensor positions measure each axle's
offset and the speed without a track model (railedu.diagnose.align.fit_kinematics with free
offsets); the layout is then fitted to the waveforms at that speed.  Where a bogie's axles pass
as one bump (closely spaced axles, a stiff track), the bumps' spacing times the speed gives the
bogie centres to start from.  A layout that is the believed one scaled by a common factor is a
speed error, not another vehicle (``LAYOUT_MIN_SCALE``).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.optimize import least_squares

from railedu.vehicle import RailVehicle, vehicle_model
from railedu.diagnose.fit import Candidate
from railedu.diagnose.hypotheses import weighted_residuals

LAYOUT_MIN_DEVIATION_M = 0.1
LAYOUT_MIN_CHANGE = 0.05      # vehicle drawings are exact: a fitted change below 5 % is model error
#: Passage times scale with axle offsets / speed: a layout that is the believed one times a common
#: factor s is a speed error of the same size.  The speed is known to PRIOR["speed"] = 3 % (select.py),
#: so a pure scale counts only beyond three times that.
LAYOUT_MIN_SCALE = 0.09
#: The shape of the layout (axle spacing over bogie centres) is timed at one sensor whatever the
#: speed: intervals of 80-600 ms to about 1 ms, i.e. 1-1.5 %; a shape change beyond 3 % is measured.
LAYOUT_MIN_SHAPE = 0.03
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


def measured_layout(problem, veh, C: float):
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


def _merged_bogie_centres(problem, veh, speed_ms: float):
    """Bogie centres [m] from the passage times when each bogie's axles passed as one bump (as many
    passages per sensor as bogies, on a stiff track or with closely spaced axles): the time between
    the bumps times the speed.  None otherwise."""
    counts = [len(tt) for tt in problem.passages.times_s if len(tt)]
    if not counts or any(n_ != 2 for n_ in counts) or veh.axles_per_bogie < 2:    # a rail vehicle has 2 bogies
        return None
    gaps = [float(np.diff(tt)[0]) for tt in problem.passages.times_s if len(tt)]
    return float(np.median(gaps) * abs(speed_ms))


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
    measured = measured_layout(p, veh, C)
    starts = [(veh.axle_spacing_m, veh.bogie_centres_m)] + ([measured[:2]] if measured else [])
    merged = _merged_bogie_centres(p, veh, B)
    if measured is None and merged is not None:
        starts.append((min(veh.axle_spacing_m, 0.5 * merged), merged))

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
    # intervals: the curvature of sum(res^2) = -2 log L gives a few millimetres, far less than the
    # common scale that trades with the speed (see LAYOUT_MIN_SCALE: 707 fitted 1.958 m for 2.042,
    # 110 2.073 m for 1.961); the interval is the fitted value times 1 -+ LAYOUT_MIN_SCALE, widened
    # by the curvature's 95 %
    try:
        sd = 1.96 * np.sqrt(np.maximum(np.diag(np.linalg.inv(sol.jac.T @ sol.jac))[:2], 0.0))
    except np.linalg.LinAlgError:
        sd = np.zeros(2)
    params, intervals = _report(veh, x[0], x[1], sd)
    return Candidate("vehicle_layout", "vehicle_mismatch", params, model, obj, pred, 2, intervals=intervals,
                     structure="layout")


def _report(believed, spacing: float, centres: float, sd):
    """(parameters, intervals) of a fitted layout; sd (2,): the curvature's 95 % half-widths [m]."""
    params = {"detail": f"axle layout: axles {spacing:.2f} m apart in a bogie (believed "
                        f"{believed.axle_spacing_m:.2f} m), bogie centres {centres:.2f} m apart (believed "
                        f"{believed.bogie_centres_m:.2f} m)",
              "axle_spacing_m": round(float(spacing), 3), "bogie_centres_m": round(float(centres), 3)}
    intervals = {k: [round(float(v * (1 - LAYOUT_MIN_SCALE) - sd[i]), 3),
                     round(float(v * (1 + LAYOUT_MIN_SCALE) + sd[i]), 3)]
                 for i, (k, v) in enumerate((("axle_spacing_m", spacing), ("bogie_centres_m", centres)))}
    return params, intervals


def as_refitted(cand, believed, final_model):
    """The accepted layout finding with the final model's axle spacing and bogie centres.

    Every realignment after the layout was accepted fits it again with the later effects in the
    model (railedu.diagnose.refine.refit_layout); the finding then reports where that left it,
    its intervals as wide as before (the same curvature, recentred)."""
    v0, v = cand.model.scenario.vehicle, final_model.scenario.vehicle
    old, new = (v0.axle_spacing_m, v0.bogie_centres_m), (v.axle_spacing_m, v.bogie_centres_m)
    if old == new:
        return cand
    sd = [cand.intervals[k][1] - o * (1 + LAYOUT_MIN_SCALE)
          for k, o in zip(("axle_spacing_m", "bogie_centres_m"), old)]
    params, intervals = _report(believed, *new, sd)
    moved = ", ".join(f"{k} {cand.parameters[k]} -> {params[k]}" for k in ("axle_spacing_m", "bogie_centres_m"))
    return replace(cand, parameters=params, intervals=intervals,
                   notes=tuple(cand.notes) + (f"refitted with the other findings in the model ({moved})",))
