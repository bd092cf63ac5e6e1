"""A sensor that reads a fixed multiple of what it measures: a gain (calibration) fault.

A displacement transducer with the wrong calibration constant, an amplifier on the wrong
range or a sensor read with another one's sensitivity gives

    y_c(t) = g * w(x_c, t) + noise,

g the gain [-], w the true deflection [mm].  Nothing in one channel shows it: only the
other channels, through the model that ties them together, do.  The hypothesis multiplies
one deflection channel of the model by g (``Model.gains``), which is exact on the solver's
prediction, so no surrogate is needed.

Signature: the channel's whole passage scales, the far parts of each axle's influence
line as much as its peak, and no other channel moves.  A support defect under that sensor
deepens and widens the basin there and moves the neighbouring sensors too, so the evidence
separates the two; the report names the pair when it cannot.

What the data cannot tell: with two deflection sensors the recording shows only their
ratio, so "sensor A reads g times too much" and "sensor B reads 1/g times too little" fit
alike but for the deflection level of the model as a whole (itself uncertain); both are
reported, and a calibration against a known displacement (or a third sensor) settles it.
Acceleration channels are not tested: the believed model often reproduces too little of
them (railedu.diagnose.select.restrict_to_adequate) for a gain to be read off.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from railedu.diagnose.fit import Candidate, interval_1d, minimise_1d

#: A gain within 10 % of 1 is not reported: on healthy generated tracks the fitted gain of a
#: single rail deflection channel, the track's scatter terms fitted, was 0.93-1.17 (seeds
#: 900-909), the deflection differences that one sleeper's support scatter makes under a sensor.
GAIN_MIN_LOG_CHANGE = float(np.log(1.1))
GAIN_BOUNDS = (0.2, 5.0)


def deflection_channels(problem) -> list:
    return [c for c, q in enumerate(problem.quantities) if q.endswith("deflection_mm")]


def gain_of(model, c: int) -> float:
    """The gain the model gives channel c (1 unless a sensor_gain set it)."""
    return dict(model.gains).get(c, 1.0)


def _fit_channel(fitter, c: int):
    """(log gain, -2 log L, interval of the gain, candidate model, prediction) for channel c."""
    st = fitter.state
    g0 = gain_of(st.model, c)

    def predict(lg):
        pred = np.array(st.full, float)
        pred[c] *= np.exp(lg) / g0
        return pred
    f = lambda lg: fitter.objective(predict(lg))  # noqa: E731
    lo, hi = np.log(GAIN_BOUNDS[0]), np.log(GAIN_BOUNDS[1])
    x, fx = minimise_1d(f, lo, hi, 1e-4)
    a, b = interval_1d(f, x, fx, lo, hi, xtol=1e-4)
    gains = tuple((k, g) for k, g in st.model.gains if k != c) + ((c, float(np.exp(x))),)
    return x, fx, (float(np.exp(a)), float(np.exp(b))), replace(st.model, gains=gains), predict(x)


def fit_sensor_gain(fitter, structure=None):
    """The deflection channel whose gain, fitted, lowers -2 log L most (``structure``: that
    channel's index, held); None with fewer than two deflection channels (one channel's gain
    is the deflection level, which the load and the track's stiffness explain as well) or when
    the gain is within GAIN_MIN_LOG_CHANGE of 1."""
    p = fitter.problem
    chans = deflection_channels(p)
    if len(chans) < 2:
        return None
    best = None
    for c in chans if structure is None else [structure]:
        x, fx, iv, model, pred = _fit_channel(fitter, c)
        if abs(x) >= GAIN_MIN_LOG_CHANGE and (best is None or fx < best[1]):
            best = (c, fx, x, iv, model, pred)
    if best is None:
        return None
    c, fx, x, iv, model, pred = best
    params = {"channel": p.channels[c], "gain": round(float(np.exp(x)), 4)}
    # the prediction is the solver's own, scaled: exact, so it needs no confirmation run
    return Candidate("sensor_gain", "sensor_gain", params, model, fx, pred, 1,
                     intervals={"gain": [round(iv[0], 4), round(iv[1], 4)]}, structure=c, confirmed=True)


def alternatives(fitter, cand, min_delta_bic: float) -> list:
    """Other deflection channels whose gain also explains the mismatch with Delta BIC above
    ``min_delta_bic``: [{"channel", "gain", "delta_bic"}] (see the module docstring)."""
    p, out = fitter.problem, []
    for c in deflection_channels(p):
        if c == cand.structure:
            continue
        x, fx, _, _, _ = _fit_channel(fitter, c)
        d = fitter.scorer.delta_bic(fitter.state.obj, fx, 1)
        if abs(x) >= GAIN_MIN_LOG_CHANGE and d > min_delta_bic:
            out.append({"channel": p.channels[c], "gain": round(float(np.exp(x)), 4), "delta_bic": round(float(d), 1)})
    return out
