"""Accelerometers checked against the motion they measure: polarity and gain.

An accelerometer reads the second time derivative of the motion a deflection sensor at the
same place reads.  Below the sleeper-passing frequency the passing train's motion is
quasi-static and large against the noise, so both checks are made in the band

    f < QS_BAND_SHARE * v / a_s          (v: speed [m/s] from the passage times; a_s: sleeper spacing [m])

and need no track model (railedu.diagnose.align gives each axle's passage time).

* Polarity.  z is downward positive (docs/conventions.md).  Under an axle the quasi-static
  deflection is a bump; on an elastic foundation w(x) = w0 e^(-beta |x|) (cos beta x + sin beta x),
  so at the moment the axle passes, x = v t = 0, the acceleration is
  w'' = -2 beta^2 v^2 w0 < 0 (w0 [m] the peak deflection, beta [1/m] the foundation's wave
  number).  An accelerometer whose low-band reading at the passage times is positive beyond
  ``SIGN_Z`` times its low-band noise under at least ``MIN_SIGN_SHARE`` of the axles reads upward
  positive: it is reported and used with its sign reversed.  Below that share (an impact can
  swamp the low band under some axles), or when no axle was timed model-free (the passage times
  are then the believed speed's guess), the sign is left as recorded.  The low-band noise is the
  spread in the record's first and last ``NOISE_SHARE``, where the train is not over the sensor.
  A gain (below) significantly negative also means a reversed sensor.
* Gain.  Where a deflection sensor on the same component (rail or sleeper) stands within
  ``COLOCATED_M``, the accelerometer's reading over the second derivative of that deflection,

      g = sum(a w'') / sum(w''^2)      over the samples within half the shortest axle interval of each passage,

  is its gain relative to the deflection sensor (1 when both are calibrated).  A passage whose
  misfit is more than ``OUTLIER_RATIO`` times the median passage's (an impact under one axle: a
  wheel flat's burst leaves more in the low band than the deflection sensor's band shows) is left
  out.  The standard error counts the low-band residual's effective samples (2 f_c per second).
  A gain beyond ``GAIN_TOLERANCE`` of 1 and beyond ``GAIN_Z`` standard errors is a sensor fault:
  the channel is used divided by g and reported (a ``sensor_gain`` finding).  The deflection
  sensor is the reference: it is itself checked against the other deflection channels and the
  model (railedu.diagnose.gain), and the report re-reads the ratio when that sensor is the faulty
  one.  Without a deflection sensor beside it an accelerometer's gain is not checked: the
  model's acceleration depends on the track under it, which is what the diagnosis searches.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from railedu.diagnose.align import lowpass

#: The checks' band: below this share of the sleeper-passing frequency v / a_s.
QS_BAND_SHARE = 0.5
#: A deflection sensor this close [m] stands "beside" the accelerometer.
COLOCATED_M = 0.05
#: Polarity: an axle's low-band reading counts as positive beyond SIGN_Z low-band noise levels,
#: and the sensor reads upward positive when at least MIN_SIGN_SHARE of the axles do.
SIGN_Z = 2.0
MIN_SIGN_SHARE = 0.75
#: Gain: a passage whose mean squared misfit exceeds OUTLIER_RATIO times the median passage's is left out.
OUTLIER_RATIO = 4.0
#: Gain fault: |g - 1| beyond GAIN_TOLERANCE (as the catalogue's sensor_gain) and GAIN_Z standard errors.
GAIN_TOLERANCE = 0.10
GAIN_Z = 4.0
#: Low-band noise from the first and last NOISE_SHARE of the record, the outer EDGE_SHARE left out.
NOISE_SHARE = 0.10
EDGE_SHARE = 0.02


@dataclass(frozen=True)
class GainCheck:
    """An accelerometer's gain against the deflection sensor beside it.

    reference: that deflection channel; gain: a / w'' (dimensionless); se: its standard error;
    cutoff_hz: the band; n_passages: passages used (of n_total); fault: beyond tolerance."""
    reference: str
    gain: float
    se: float
    cutoff_hz: float
    n_passages: int
    n_total: int
    fault: bool

    def note(self) -> str:
        text = (f"reads {self.gain:.3f} (standard error {self.se:.3f}) times the second derivative of "
                f"{self.reference} beside it below {self.cutoff_hz:.0f} Hz, under {self.n_passages} of "
                f"{self.n_total} axles")
        if self.fault:
            text += "; its gain is off: used divided by that"
        return text


def quiet_std(y_low: np.ndarray) -> float:
    """Low-band noise: the spread of the low-passed record in its first and last NOISE_SHARE, where the
    train is not over the sensor (the outer EDGE_SHARE left out: the filter's start-up)."""
    n = len(y_low)
    a, b = int(EDGE_SHARE * n), max(int(NOISE_SHARE * n), int(EDGE_SHARE * n) + 3)
    quiet = np.concatenate([y_low[a:b], y_low[n - b:n - a]])
    return float(np.std(quiet))


def passage_times(kin, x_m: float) -> np.ndarray:
    """Recording time [s] at which each axle passes x [m] (the kinematic fit's x_1(t) = x + o_j)."""
    return np.array([kin.time_at(x_m + o) for o in kin.offsets_m])


def _windows(t_s, kin, x_m, speed):
    offs = np.sort(np.abs(np.asarray(kin.offsets_m, float)))
    gaps = np.diff(offs)
    half = 0.5 * float(gaps[gaps > 0].min()) / speed if np.any(gaps > 0) else 0.5 / speed
    return [np.abs(t_s - tc) <= half for tc in passage_times(kin, x_m)]


def reads_upward(a_low: np.ndarray, t_s: np.ndarray, kin, x_m: float, noise_low: float) -> bool:
    """Is the low-band acceleration positive under most axles?  (See the module docstring.)"""
    tj = passage_times(kin, x_m)
    tj = tj[(tj > t_s[0]) & (tj < t_s[-1])]
    if not len(tj):
        return False
    up = np.sum(np.interp(tj, t_s, a_low) > SIGN_Z * noise_low)
    return bool(up >= MIN_SIGN_SHARE * len(tj))


def gain_against(a_low, w_low_m, t_s, kin, x_m, speed, fc, fs, usable) -> tuple:
    """(gain, standard error, passages used, passages with signal) of a = g w'' (module docstring);
    None when no passage holds signal."""
    dt = 1.0 / fs
    d2 = np.gradient(np.gradient(w_low_m, dt), dt)
    rows = []
    for m in _windows(t_s, kin, x_m, speed):
        m = m & usable
        den = float(d2[m] @ d2[m])
        if m.sum() < 8 or den <= 0:
            continue
        g = float(a_low[m] @ d2[m]) / den
        rows.append((m, g, float(np.mean((a_low[m] - g * d2[m]) ** 2))))
    if not rows:
        return None
    mis = np.array([r[2] for r in rows])
    keep = [r for r, e in zip(rows, mis) if e <= OUTLIER_RATIO * np.median(mis)]
    m = np.any([r[0] for r in keep], axis=0)
    den = float(d2[m] @ d2[m])
    g = float(a_low[m] @ d2[m]) / den
    res = a_low[m] - g * d2[m]
    n_eff = max(m.sum() * 2.0 * fc / fs, 1.0)          # band-limited residual: 2 f_c samples per second
    se = float(np.sqrt(np.mean(res ** 2) * m.sum() / n_eff / den))
    return g, se, len(keep), len(rows)


def _scaled(check, factor: float, **changes):
    """The ChannelCheck of the channel multiplied by ``factor`` (-1: reversed; 1 / g: a gain taken out)."""
    return replace(check, offset=check.offset * factor, drift=check.drift * factor,
                   peak=check.peak * abs(factor), clip_limits=tuple(v * factor for v in check.clip_limits),
                   **changes)


def check_accelerometers(recording, quantities, x_m, checks, usable, kin, sleeper_spacing_m):
    """Checks with every accelerometer's polarity and gain (module docstring), and the recording
    with the inverted ones reversed and the faulty ones divided by their gain."""
    fs = 1.0 / recording.dt_s
    t = recording.time_s
    speed = max(abs(float(kin.speed_at(np.mean(t)))), 1e-3)
    fc = QS_BAND_SHARE * speed / sleeper_spacing_m
    data = np.array(recording.data, float)
    checks = list(checks)
    changed = False
    for i, q in enumerate(quantities):
        if not q.endswith("acceleration_ms2"):
            continue
        c = checks[i]
        a_low = lowpass(np.where(usable[i], data[i] - c.offset, 0.0), fc, fs)
        noise_low = quiet_std(a_low)
        # the sign is read at the measured passage times only (not at the believed speed's guess)
        if kin.n_passages and reads_upward(a_low, t, kin, x_m[i], noise_low):
            data[i], a_low, c, changed = -data[i], -a_low, _scaled(c, -1.0, inverted=True), True
        component = q.split("_")[0]
        ref = [j for j, q2 in enumerate(quantities)
               if q2 == f"{component}_deflection_mm" and abs(x_m[j] - x_m[i]) <= COLOCATED_M]
        if ref:
            j = ref[0]
            w_low = 1e-3 * lowpass(np.where(usable[j], data[j] - checks[j].offset, 0.0), fc, fs)
            est = gain_against(a_low, w_low, t, kin, x_m[i], speed, fc, fs, usable[i] & usable[j])
            if est is not None:
                g, se, n_used, n_total = est
                if g < 0 and abs(g) > GAIN_Z * se and not c.inverted:     # mounted the other way round
                    data[i], g, c, changed = -data[i], -g, _scaled(c, -1.0, inverted=True), True
                fault = g > GAIN_Z * se and abs(g - 1.0) > max(GAIN_TOLERANCE, GAIN_Z * se)
                c = replace(c, gain=GainCheck(recording.channels[j], g, se, fc, n_used, n_total, fault))
                if fault:
                    data[i], c, changed = data[i] / g, _scaled(c, 1.0 / g), True
        checks[i] = c
    return checks, (replace(recording, data=data) if changed else recording)
