"""Hypotheses that only the full solver can fit: wheel flats and rail corrugation.

Both leave the quasi-static response alone and act through the wheel-rail contact, so
they are searched with railedu.solver directly, and only after their signature test has
found them in the residual r = y - f(current model):

* wheel flat: the high-passed residual (above ``FLAT_HIGHPASS_HZ``) in the windows where
  each wheel is within ``WINDOW_M`` of a sensor; a flat strikes with one wheel only, so
  one wheel's window holds at least ``FLAT_RATIO`` times the median energy of the others.
  Where it strikes is estimated from the time of the burst and that wheel's position, then
  searched with the solver on a 1 cm grid within 12 cm of that estimate.
* corrugation: the spectrum of the residual during the passages shows a line at
  f0 = v / wavelength above ``LINE_MIN_HZ``, at least ``LINE_RATIO`` times the median
  level, and more than ``HARMONIC_BAND`` (relative) away from the harmonics k v / a of the
  sleeper passing frequency (a the sleeper spacing): the discrete supports themselves
  excite those, so a corrugation of wavelength a / k cannot be told from them.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.optimize import least_squares, minimize

from railedu.vehicle import vehicle_model
from railedu.diagnose.align import lowpass
from railedu.diagnose.fit import Candidate, interval_1d, minimise_1d
from railedu.diagnose.problem import predict_stretch, wheel_positions

FLAT_HIGHPASS_HZ = 40.0
WINDOW_M = 1.2
FLAT_RATIO = 4.0
#: The impact point is searched on this grid within FLAT_X_SEARCH_M of the burst's estimate
#: (the burst's peak can sit a few centimetres from the impact), then refined [m].
FLAT_X_SEARCH_M = 0.12
FLAT_X_STEP_M = 0.01
#: The depth is bracketed on this grid (the catalogue's range, 0.1-4 mm), then refined [mm].
FLAT_DEPTH_GRID_MM = (0.1, 0.3, 0.8, 1.6, 4.0)
#: The joint refit (railedu.diagnose.joint) polishes a flat fitted before: its depth within a factor
#: exp(+-0.3) of the earlier one, and at most FLAT_REFIT_MAXFEV solver runs for depth and point together
#: (a flat's fit takes some 80 runs of about 0.3 s; on benchmark 700 the refit was a third of the time).
FLAT_REFIT_LOG_REACH = 0.3
FLAT_REFIT_MAXFEV = 16
#: The flat is searched with short solver runs (``stretch_search``): the flat wheel within
#: FLAT_STRETCH_M of the sensors, after FLAT_SETTLE_M of run-in; then corrected by one full run and
#: its depth polished within exp(+-FLAT_POLISH_LOG_REACH) [m, m, -].
FLAT_STRETCH_M = 3.0
FLAT_SETTLE_M = 1.0
FLAT_POLISH_LOG_REACH = 0.1
LINE_RATIO = 100.0
LINE_MIN_HZ = 50.0
HARMONIC_BAND = 0.08
PROBE_AMPLITUDE_MM = 0.03
#: The wavelength is searched on a grid of lam0 (1 + s) for s in WAVELENGTH_REACH (lam0 from the
#: residual's strongest line), then halved steps around the best.  A line seen through a sensor's
#: passage envelope is that envelope's spectrum shifted to the line, and the spectrum of an
#: envelope without mean (an accelerometer's, a residual's) peaks off zero: the strongest line of
#: fresh pair 1706 sat at 206.3 Hz for a corrugation at 199.1 Hz (3.6 %), and the former grid of
#: lam0 (1 +- 1.5 %) fitted 0.1664 m at half the amplitude for 0.1727 m.  The fit's evidence varies
#: by hundreds within 1 % of wavelength (a passage holds some 100 periods), so the grid is fine.
WAVELENGTH_REACH = tuple(np.round(np.arange(-0.06, 0.0601, 0.01), 3))
WAVELENGTH_HALVINGS = (0.005, 0.0025)
#: A periodic irregularity below 10 um is of the order of the normal roughness of a rail head in
#: service: fitted smaller, it is not reported as corrugation.
CORRUGATION_MIN_AMPLITUDE_MM = 0.01


def _residual(fitter):
    p = fitter.problem
    return np.where(fitter.scorer.usable, p.y - fitter.state.full, 0.0)


def wheel_windows(problem, model):
    """(n_c, n_w, n_t) True where wheel j is within WINDOW_M of sensor c."""
    vm = vehicle_model(model.scenario.vehicle)
    xw = wheel_positions(problem, model.kin, vm.axle_offsets_m)
    return np.abs(xw.T[None, :, :] - problem.x_m[:, None, None]) < WINDOW_M, xw


def flat_signature(fitter):
    """(wheel, impact_x_m, ratio) of the strongest single-wheel burst, or None."""
    p = fitter.problem
    fs = 1.0 / p.recording.dt_s
    r = _residual(fitter)
    hf = r - np.array([lowpass(rc, FLAT_HIGHPASS_HZ, fs) for rc in r])
    win, xw = wheel_windows(p, fitter.state.model)
    n_w = win.shape[1]
    if n_w < 3:
        return None
    best = None
    for c in range(p.n_channels):
        E = np.array([np.mean(hf[c][win[c, j]] ** 2) if win[c, j].any() else 0.0 for j in range(n_w)])
        j = int(np.argmax(E))
        others = np.delete(E, j)
        ratio = E[j] / max(np.median(others), 1e-30)
        if best is None or ratio > best[2]:
            idx = np.flatnonzero(win[c, j])
            k = idx[np.argmax(np.abs(hf[c][idx]))]
            best = (j + 1, float(xw[k, j]), float(ratio))
    if best is None or best[2] < FLAT_RATIO:
        return None
    return best


def stretch_search(fitter, wheel: int):
    """A fast stand-in for fitter.full while one wheel's flat is searched: a model's prediction
    is the current one plus the change a flat makes in a short run, the solver run only while
    that wheel is within FLAT_STRETCH_M of the sensors (and FLAT_SETTLE_M before, dropped),

        y(flat) ~ y_full(current) + [y_run(flat) - y_run(current)]   over the run's samples.

    Both runs start from the same quasi-static state, so their start cancels.  What the short
    run leaves out is the flat's strikes further away, through the vehicle's bounce (on benchmark
    106: 4-16 % of the flat's change per channel, a shift of -2 log L that moves little with the
    depth or the point); the fit corrects for it with one full run (``fit_wheel_flat``)."""
    p, st = fitter.problem, fitter.state
    o = vehicle_model(st.model.scenario.vehicle).axle_offsets_m[wheel - 1]
    s = p.sign
    lo, hi = p.x_m.min(), p.x_m.max()
    if s > 0:
        span = (lo - FLAT_STRETCH_M - FLAT_SETTLE_M + o, hi + FLAT_STRETCH_M + o)
    else:
        span = (hi + FLAT_STRETCH_M + FLAT_SETTLE_M - o, lo - FLAT_STRETCH_M - o)
    settle = FLAT_SETTLE_M / max(abs(float(st.model.kin[1])), 1.0)
    mask, base = predict_stretch(p, st.model, span, settle)

    def predict(model, correction=0.0):
        _, y = predict_stretch(p, model, span, settle)
        out = st.full + correction
        out[:, mask] += y - base
        return out
    return predict


def fit_wheel_flat(fitter, structure=None):
    sig = flat_signature(fitter) if structure is None else structure
    if sig is None:
        return None
    wheel, x_imp, ratio = sig[:3]
    refit = structure is not None and len(structure) > 3     # a refit starts from the depth fitted before
    st = fitter.state
    R = vehicle_model(st.model.scenario.vehicle).wheel_radius_m

    def make(depth, x):
        # x is where the flat's trailing end meets the rail: where a wheel that has lost contact
        # over the flat lands, and a point that moves little with the depth
        length = 1e3 * np.sqrt(8 * R * depth * 1e-3)
        centre = x - fitter.problem.sign * 0.5e-3 * length
        return replace(st.model, flats=st.model.flats + ((wheel, float(depth), float(length), float(centre)),))
    quick = stretch_search(fitter, wheel)
    correction = [0.0]
    cache = {}

    def f(ld, x=x_imp):
        key = (round(ld, 4), round(x, 4), id(correction[0]))
        if key not in cache:
            cache[key] = fitter.objective(quick(make(np.exp(ld), x), correction[0]))
        return cache[key]
    # where the flat strikes first: the impact's response is a few milliseconds long, so a
    # centimetre off in x fits a deeper flat worse than a shallow one and biases the depth low
    reach = FLAT_X_SEARCH_M if structure is None else FLAT_X_STEP_M
    ld = np.log(0.8)
    xs = x_imp + np.arange(-reach, reach + 1e-9, FLAT_X_STEP_M)
    x_imp = float(xs[int(np.argmin([f(ld, x) for x in xs]))])
    x_imp, _ = minimise_1d(lambda x: f(ld, x), x_imp - FLAT_X_STEP_M, x_imp + FLAT_X_STEP_M, 0.001)
    if refit:
        ld0 = np.log(structure[3])
        ld, fx = minimise_1d(lambda g: f(g, x_imp), ld0 - FLAT_REFIT_LOG_REACH, ld0 + FLAT_REFIT_LOG_REACH, 0.04)
    else:
        grid = np.log(FLAT_DEPTH_GRID_MM)
        vals = [f(g, x_imp) for g in grid]
        i = int(np.argmin(vals))
        lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
        ld, fx = minimise_1d(lambda g: f(g, x_imp), lo, hi, 0.04) if hi > lo else (grid[i], vals[i])
    # then both together: the point of the flat that strikes hardest moves with the depth and the
    # speed (the wheel follows a shallow flat and lands past the end of a deep one)
    d_lo, d_hi = np.log(FLAT_DEPTH_GRID_MM[0]), np.log(FLAT_DEPTH_GRID_MM[-1])

    def g(u):
        return f(float(np.clip(ld + 0.1 * u[0], d_lo, d_hi)), x_imp + FLAT_X_STEP_M * u[1])
    sol = minimize(g, [0.0, 0.0], method="Nelder-Mead",
                   options={"initial_simplex": [[0.0, 0.0], [1.0, 0.0], [0.0, 0.5]], "xatol": 0.05,
                            "fatol": 0.5, "maxfev": FLAT_REFIT_MAXFEV if refit else 40})
    if sol.fun < fx:
        ld, x_imp = float(np.clip(ld + 0.1 * sol.x[0], d_lo, d_hi)), x_imp + FLAT_X_STEP_M * sol.x[1]
    # one full run corrects the short runs for what they leave out, then the depth is polished
    # with the corrected stand-in and judged with the full solver
    pred = fitter.full(make(np.exp(ld), x_imp))
    correction[0] = pred - quick(make(np.exp(ld), x_imp))
    fx = fitter.objective(pred)
    ld1, fx1 = minimise_1d(lambda g: f(g, x_imp), ld - FLAT_POLISH_LOG_REACH, ld + FLAT_POLISH_LOG_REACH, 0.02)
    if fx1 < fx and abs(ld1 - ld) > 1e-3:
        pred1 = fitter.full(make(np.exp(ld1), x_imp))
        fx1 = fitter.objective(pred1)
        if fx1 < fx:
            ld, pred, fx = ld1, pred1, fx1
    model = make(np.exp(ld), x_imp)
    # the depth's interval with the impact point held, its ends to 2 % (corrected stand-in)
    a, b = interval_1d(lambda g: f(g, x_imp) - f(ld, x_imp) + fx, ld, fx, d_lo, d_hi, xtol=0.02)
    params = {"wheel": int(wheel), "depth_mm": round(float(np.exp(ld)), 3)}
    return Candidate("wheel_flat", "wheel_flat", params, model, fx, pred, 3,
                     intervals={"depth_mm": [round(float(np.exp(a)), 3), round(float(np.exp(b)), 3)]},
                     notes=(f"strikes the rail near x = {x_imp:.2f} m; burst energy "
                            f"{ratio:.0f} times that of the other wheels",),
                     structure=(wheel, x_imp, ratio, float(np.exp(ld))), confirmed=True)


def corrugation_signature(fitter):
    """(f0 [Hz], wavelength [m], line ratio) of the strongest line in the residual, or None."""
    p = fitter.problem
    fs = 1.0 / p.recording.dt_s
    r = _residual(fitter)
    win, _ = wheel_windows(p, fitter.state.model)
    kin = fitter.state.model.kin
    v = float(np.mean(np.abs(kin[1] + 2 * kin[2] * p.t_s)))
    a = p.scenario.track.sleeper_spacing_m
    best = None
    for c in range(p.n_channels):
        w = win[c].any(axis=0).astype(float)
        if w.sum() < 64:
            continue
        seg = r[c] * w
        n = 1 << int(np.ceil(np.log2(len(seg) * 4)))
        P = np.abs(np.fft.rfft(seg - seg.mean(), n)) ** 2
        f = np.fft.rfftfreq(n, 1.0 / fs)
        band = (f > LINE_MIN_HZ) & (f < min(0.9 * p.cutoff_hz[c], 0.33 * fs))
        harm = np.abs(f / (v / a) - np.round(f / (v / a))) * (v / a) < HARMONIC_BAND * f
        ok = band & ~harm
        if ok.sum() < 10:
            continue
        k = np.flatnonzero(ok)[np.argmax(P[ok])]
        ratio = P[k] / max(np.median(P[band]), 1e-30)
        if best is None or ratio > best[2]:
            best = (float(f[k]), v / float(f[k]), float(ratio))
    if best is None or best[2] < LINE_RATIO or not 0.03 <= best[1] <= 1.0:
        return None
    return best


def fit_corrugation(fitter, structure=None):
    sig = corrugation_signature(fitter) if structure is None else structure
    if sig is None:
        return None
    f0, lam0, ratio = sig
    st = fitter.state
    p = fitter.problem

    def solve(lam):
        base = fitter.state.full
        rs = fitter.full(replace(st.model, corrugation=(lam, PROBE_AMPLITUDE_MM, 0.0))) - base
        rc = fitter.full(replace(st.model, corrugation=(lam, 0.0, PROBE_AMPLITUDE_MM))) - base

        def res(x):
            return _weighted(fitter, base + x[0] * rs + x[1] * rc)
        sol = least_squares(res, [0.0, 0.0], max_nfev=20)
        a, b = sol.x * PROBE_AMPLITUDE_MM
        change = sol.x[0] * rs + sol.x[1] * rc
        return fitter.objective(base + change), a, b, change
    trials = {}
    # searched on the grid (see WAVELENGTH_REACH); a refit with the wavelength held looks only next to it
    for s_ in WAVELENGTH_REACH if structure is None else (0.0,):
        trials[lam0 * (1 + s_)] = solve(lam0 * (1 + s_))
    for h in WAVELENGTH_HALVINGS:
        best = min(trials, key=lambda k: trials[k][0])
        for lam in (best * (1 - h), best * (1 + h)):
            trials[lam] = solve(lam)
    lam = min(trials, key=lambda k: trials[k][0])
    obj, a, b, change = trials[lam]
    # the amplitude's interval: the fitted pattern scaled (the response is linear in a small amplitude)
    s_lo, s_hi = interval_1d(lambda s: fitter.objective(fitter.state.full + s * change), 1.0, obj, 0.0, 3.0)
    if np.hypot(a, b) < CORRUGATION_MIN_AMPLITUDE_MM:
        return None     # the normal roughness of a rail head, not corrugation
    model = replace(st.model, corrugation=(lam, float(a), float(b)))
    pred = fitter.full(model)
    amp = float(np.hypot(a, b))
    params = {"wavelength_m": round(float(lam), 4), "amplitude_mm": round(amp, 4)}
    return Candidate("rail_corrugation", "rail_corrugation", params, model, fitter.objective(pred), pred, 3,
                     intervals={"wavelength_m": [round(lam * (1 - WAVELENGTH_HALVINGS[-1]), 4),
                                                 round(lam * (1 + WAVELENGTH_HALVINGS[-1]), 4)],
                                "amplitude_mm": [round(s_lo * amp, 4), round(s_hi * amp, 4)]},
                     notes=(f"a line at {f0:.0f} Hz in the residual, {ratio:.0f} times the median level; "
                            f"at {p.kin.B * 3.6:.0f} km/h that is a wavelength of {lam:.3f} m",),
                     structure=(f0, lam, ratio), confirmed=True)


def _weighted(fitter, prediction):
    from railedu.diagnose.hypotheses import weighted_residuals
    return weighted_residuals(fitter, prediction)
