"""Where the residual lives: in time (which axle over which sensor), along the track (which
sleeper), in frequency (which band) and against load (linear or not).

* axle x sensor: RMS of the residual r = y - f while wheel j is within WINDOW_M of
  sensor c, divided by the RMS of the recorded signal there (n_w, n_c).
* along the track: the discrepancy term of railedu.diagnose.select fits a log-stiffness
  delta_k to every sleeper's support near the sensors, with the prior of the normal
  scatter (15 %); exp(delta_k) is the apparent support stiffness relative to the model.
  A sleeper far below 1 is where the model is too stiff.
* bands: share of the residual energy in each band of ``BANDS_HZ``.
* load: the recorded signal regressed on the model's, y = a m + b m^2 / max|m| over the
  samples where m exceeds 20 % of its peak; nonlinearity = b / (a + b) (a gap that closes
  under load, or lost contact, makes it large).  ``deflection_level_fit``: one gain for all
  deflection channels together (load or whole-track stiffness, which deflections cannot separate).
* pads: where a rail and a sleeper deflection sensor stand at one place, the measured pad
  compression (rail minus sleeper deflection) over the model's, ``pad_compression``.
"""
from __future__ import annotations

import numpy as np

from railedu.diagnose.dynamic import wheel_windows

BANDS_HZ = ((0.0, 10.0), (10.0, 30.0), (30.0, 60.0), (60.0, 150.0), (150.0, 600.0))
#: Outside this range the final model's deflection level is reported as "load or track stiffness".
#: On 40 healthy generated tracks (seeds 500-519, 900-919) the believed model's level was 1.00-1.26
#: (its Euler-Bernoulli rail misses the rail's shear deflection, some 8 %, and the support scatter
#: moves the rest); on four empty wagons believed loaded, 0.69-0.77.
DEFLECTION_LEVEL_RANGE = (0.85, 1.4)


def axle_sensor_matrix(problem, model, residual) -> np.ndarray:
    win, _ = wheel_windows(problem, model)
    n_c, n_w, _ = win.shape
    out = np.full((n_w, n_c), np.nan)
    for c in range(n_c):
        for j in range(n_w):
            w = win[c, j] & problem.usable[c]
            if w.sum() > 4:
                sig = np.sqrt(np.mean(problem.y[c][w] ** 2))
                out[j, c] = np.sqrt(np.mean(residual[c][w] ** 2)) / max(sig, 1e-12)
    return out


def along_track(problem, scorer, prediction) -> dict:
    """{sleeper: apparent support stiffness factor} from the discrepancy term."""
    _, delta, _, _ = scorer.evaluate(problem, prediction)
    out = {}
    for lab, d in zip(scorer.labels, delta):
        if lab.startswith("support log-stiffness, sleeper"):
            out[int(lab.rsplit(" ", 1)[1])] = float(np.exp(d))
    return out


def frequency_bands(problem, residual) -> dict:
    fs = 1.0 / problem.recording.dt_s
    out = {}
    for c, name in enumerate(problem.channels):
        r = np.where(problem.usable[c], residual[c], 0.0)
        P = np.abs(np.fft.rfft(r - r.mean())) ** 2
        f = np.fft.rfftfreq(len(r), 1.0 / fs)
        tot = P.sum() or 1.0
        out[name] = {f"{a:.0f}-{b:.0f} Hz": round(float(P[(f >= a) & (f < b)].sum() / tot), 3)
                     for a, b in BANDS_HZ if a < problem.cutoff_hz[c]}
    return out


def _loaded_samples(problem, prediction):
    """(channel index, model m_c, selection) for each deflection channel: the usable samples where
    |m_c| exceeds 20 % of its peak (at least 8 of them)."""
    for c in range(problem.n_channels):
        if not problem.quantities[c].endswith("deflection_mm"):
            continue
        m = prediction[c]
        sel = problem.usable[c] & (np.abs(m) > 0.2 * (float(np.max(np.abs(m))) or 1.0))
        if sel.sum() >= 8:
            yield c, m, sel


def load_scaling(problem, prediction) -> dict:
    out = {}
    for c, m, sel in _loaded_samples(problem, prediction):
        peak = float(np.max(np.abs(m))) or 1.0
        X = np.column_stack([m[sel], m[sel] ** 2 / peak])
        (a, b), *_ = np.linalg.lstsq(X, problem.y[c][sel], rcond=None)
        out[problem.channels[c]] = {"gain": round(float(a + b), 3),
                                    "nonlinearity": round(float(b / (a + b)) if a + b else 0.0, 3)}
    return out


def _centred(v, groups):
    """v less its mean within each group (a free offset per group, fitted)."""
    return v - (np.bincount(groups, v) / np.bincount(groups))[groups]


def _rms(r) -> float:
    return float(np.sqrt(np.mean(r ** 2)))


def scale_fit(m, y, groups):
    """(s, reduction, relative_residual): least squares y = s m + o_g with an offset o_g per group;
    the share of the RMS residual that the free s removes against s = 1 (the offsets refitted);
    the RMS residual left with s free over the RMS of y about its group means.  With the offsets
    free, s = <m', y'> / <m', m'> on the group-centred m' and y'."""
    mc, yc = _centred(m, groups), _centred(y, groups)
    s = float(mc @ yc / (mc @ mc)) if mc @ mc > 0 else 1.0
    rms_unit, rms_free, rms_y = _rms(yc - mc), _rms(yc - s * mc), _rms(yc)
    return (s, 1.0 - rms_free / rms_unit if rms_unit > 0 else 0.0,
            rms_free / rms_y if rms_y > 0 else 0.0)


def deflection_level_fit(problem, prediction):
    """(s, reduction, relative_residual): the measured deflections over the model's, one gain s for
    all deflection channels, y_c = s m_c + o_c (an offset o_c per channel) over the samples where
    |m_c| exceeds 20 % of its peak, the share of that RMS residual s removes and what it leaves
    (``scale_fit``); None without a deflection channel.  A load change and a change of the whole
    track's stiffness both scale it, and nothing else in a deflection recording tells them apart."""
    parts = list(_loaded_samples(problem, prediction))
    if not parts:
        return None
    m = np.concatenate([mc[sel] for _, mc, sel in parts])
    which = np.concatenate([np.full(sel.sum(), i) for i, (_, _, sel) in enumerate(parts)])
    y = np.concatenate([problem.y[c][sel] for c, _, sel in parts])
    return scale_fit(m, y, which)


def channel_levels(problem, prediction) -> dict:
    """{channel: s_c}: each deflection channel's own level, y_c = s_c m_c + o_c (``scale_fit``) over
    its loaded samples.  A load change scales every one alike; something local does not."""
    return {problem.channels[c]: scale_fit(m[sel], problem.y[c][sel], np.zeros(sel.sum(), int))[0]
            for c, m, sel in _loaded_samples(problem, prediction)}


#: Rail and sleeper deflection sensors this close [m] measure the same sleeper's pad compression.
SAME_PLACE_M = 0.05
#: Outside this range the pad compression under a sensor sleeper is reported (cannot_tell_apart):
#: the generator's pads scatter by +-25 % (0.8-1.33 in compression) and the believed rail misses
#: some shear deflection; see docs/diagnosis.md for the healthy tracks' values.
PAD_COMPRESSION_RANGE = (0.6, 1.6)


def pad_compression_fits(problem, prediction) -> dict:
    """{sleeper: (c, reduction, x_m)}: the measured rail minus sleeper deflection where a rail and
    a sleeper deflection sensor stand at the same place (the compression of that sleeper's pad),
    over the model's, y_r - y_s = c (m_r - m_s) + o, over the samples where the model's
    compression exceeds 20 % of its peak; the share of that RMS residual c removes
    (``scale_fit``); the sensors' position.  A pad k times as stiff as believed gives c ~ 1 / k."""
    out = {}
    for s, qs in enumerate(problem.quantities):
        if qs != "sleeper_deflection_mm":
            continue
        for r, qr in enumerate(problem.quantities):
            if qr == "rail_deflection_mm" and abs(problem.x_m[r] - problem.x_m[s]) <= SAME_PLACE_M:
                m = prediction[r] - prediction[s]
                sel = problem.usable[r] & problem.usable[s] & (np.abs(m) > 0.2 * (float(np.max(np.abs(m))) or 1.0))
                if sel.sum() < 8:
                    continue
                c, red, _ = scale_fit(m[sel], (problem.y[r] - problem.y[s])[sel], np.zeros(sel.sum(), int))
                out[problem.scenario.track.sleeper_at(problem.x_m[s])] = (round(c, 3), red, float(problem.x_m[s]))
                break
    return out


def pad_compression(problem, prediction) -> dict:
    """{sleeper: c} of ``pad_compression_fits``."""
    return {k: v[0] for k, v in pad_compression_fits(problem, prediction).items()}


def localise(problem, scorer, model, prediction) -> dict:
    r = problem.y - prediction
    return {"axle_by_sensor": axle_sensor_matrix(problem, model, r),
            "support_factor_by_sleeper": along_track(problem, scorer, prediction),
            "bands": frequency_bands(problem, r),
            "load_scaling": load_scaling(problem, prediction)}
