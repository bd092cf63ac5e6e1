"""The diagnosis report: JSON of the design notes, a text a student can read, and plots.

``Report.to_json()`` gives the ``railedu-diagnosis/1`` document (baseline_rms, final_rms,
findings with effect, parameters, where, rms_reduction, evidence, explanation; plus
scatter_only_rms,
intervals, alignment, sensor checks, localisation, what cannot be told apart and the
search log).  ``baseline_rms``: the believed model at the measured speed (sensor offsets
removed); ``final_rms``: the final model, findings added and its discrepancy terms (the
track's sleeper-to-sleeper scatter, load and level, timing, offsets) fitted;
``scatter_only_rms``: the believed model with only those terms fitted, i.e. what the normal
scatter of a real track explains without any finding.  A finding's own ``rms_reduction``
compares the fitted models just before and after it was added.  Besides the catalogue's accepted
effects and the sensor faults, ``findings`` holds the levels far beyond a healthy track's scatter
that no hypothesis claimed (railedu.diagnose.levels: the deflection level, a pad's compression).
``Report.summary()`` is the plain-word text; ``Report.plot(path)`` draws every channel before and
after, and the residual by axle and sensor.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np

from railedu.diagnose.accelerometers import GAIN_TOLERANCE
from railedu.diagnose.finding import Finding, explain
from railedu.diagnose.levels import beyond_scatter, gain_reading
from railedu.diagnose.localise import channel_levels, deflection_level_fit, localise, pad_compression_fits
from railedu.diagnose.select import with_discrepancy
from railedu.vehicle import vehicle_model

FORMAT = "railedu-diagnosis/1"

@dataclass(frozen=True)
class Report:
    """The outcome of ``diagnose``; arrays for the plots are kept alongside the JSON fields."""
    baseline_rms: dict
    final_rms: dict
    findings: tuple
    alignment: dict
    sensor_checks: tuple
    localisation: dict
    cannot_tell_apart: tuple
    search_log: tuple
    threshold: float
    runtime_s: float
    t_s: np.ndarray = field(repr=False, default=None)
    recorded: np.ndarray = field(repr=False, default=None)
    before: np.ndarray = field(repr=False, default=None)
    after: np.ndarray = field(repr=False, default=None)
    channels: tuple = ()
    scatter_only_rms: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        loc = dict(self.localisation)
        loc["axle_by_sensor"] = {"rows": "axle (front first)", "columns": list(self.channels),
                                 "relative_rms": np.round(loc["axle_by_sensor"], 4).tolist()}
        loc["support_factor_by_sleeper"] = {str(k): round(v, 3) for k, v in loc["support_factor_by_sleeper"].items()}
        return {"format": FORMAT, "baseline_rms": self.baseline_rms, "final_rms": self.final_rms,
                "scatter_only_rms": self.scatter_only_rms,
                "findings": [f.to_dict() for f in self.findings], "alignment": self.alignment,
                "sensor_checks": [{"channel": c.channel, "note": c.note(), "offset": round(c.offset, 6),
                                   "drift": round(c.drift, 6), "clipped_samples": c.clipped_samples,
                                   "dropout_samples": c.dropout_samples, "inverted": c.inverted,
                                   "gain_check": None if c.gain is None else {
                                       "reference": c.gain.reference, "gain": round(c.gain.gain, 4),
                                       "standard_error": round(c.gain.se, 4),
                                       "band_hz": round(c.gain.cutoff_hz, 1), "fault": c.gain.fault}}
                                  for c in self.sensor_checks],
                "localisation": loc, "cannot_tell_apart": list(self.cannot_tell_apart),
                "search_log": list(self.search_log), "accept_delta_bic": self.threshold,
                "runtime_s": round(self.runtime_s, 2)}

    def write_json(self, path) -> None:
        from pathlib import Path
        Path(path).write_text(json.dumps(self.to_json(), indent=2), encoding="utf-8")

    @property
    def effects(self) -> list:
        return [f.effect for f in self.findings]

    @property
    def level_named(self) -> bool:
        """Is the deflection level named as "axle load or track stiffness" (cannot_tell_apart)?"""
        return any("deflection_level" in a.get("alternative_parameters", {}) for a in self.cannot_tell_apart)

    def summary(self) -> str:
        lines = []
        a = self.alignment
        if a["n_passages"]:
            lines.append(f"Alignment: {a['n_passages']} axle passages; speed {a['speed_kmh']:.1f} km/h "
                         f"(believed {a['believed_speed_kmh']:.1f}); acceleration {a['acceleration_ms2']:+.2f} m/s^2 "
                         "from the passage times alone.")
        else:
            lines.append("Alignment: no passage matched the believed axles (is the vehicle the believed one?), so "
                         f"the speed was fitted with the believed vehicle: {a['speed_kmh']:.1f} km/h (believed "
                         f"{a['believed_speed_kmh']:.1f}); the final model runs at {a['final_speed_kmh']:.1f} km/h.")
        for c in self.sensor_checks:
            if c.note() != "ok":
                lines.append(f"Sensor {c.channel}: {c.note()}.")
        for ch in self.localisation.get("model_form_channels", []):
            lines.append(f"Channel {ch}: the believed model reproduces almost nothing of it, even with the track's "
                         "scatter fitted (model-form error, e.g. a beam theory without shear); support, pad, load "
                         "and speed effects were judged without it.")
        if not self.findings:
            lines.append("No finding: nothing the catalogue knows explains the residual better than the normal "
                         "sleeper-to-sleeper scatter of a real track.")
        for f in self.findings:
            lines.append(f"{f.explanation[0].upper()}{f.explanation[1:]}. Evidence: {f.evidence}.")
        for amb in self.cannot_tell_apart:
            lines.append(f"Cannot be told apart with these channels: {amb['finding']} and {amb['alternative']} "
                         f"(Delta BIC gap {amb['delta_bic_gap']}); {amb['sensor_that_would_settle_it']} would settle it.")
        b = np.sqrt(np.mean([v**2 for v in self.baseline_rms.values()]))
        e = np.sqrt(np.mean([v**2 for v in self.final_rms.values()]))
        per = "; ".join(f"{k}: {self.baseline_rms[k]:.4g} -> {self.final_rms[k]:.4g}" for k in self.baseline_rms)
        lines.append(f"RMS residual per channel, believed model -> final model: {per}.")
        if self.scatter_only_rms:
            sc = "; ".join(f"{k}: {v:.4g}" for k, v in self.scatter_only_rms.items())
            lines.append(f"The normal sleeper-to-sleeper scatter of a track, fitted alone, leaves: {sc}.")
        if self.findings:
            lines.append(f"After adding {', '.join(self.effects)} the RMS residual fell by "
                         f"{100 * (1 - self.relative_final_rms):.0f} % (all channels, each relative to its signal; "
                         "the track's scatter fitted as well).")
        del b, e
        return "\n".join(lines)

    @property
    def relative_final_rms(self) -> float:
        """RMS residual after / before over all channels, each channel in units of its own signal
        RMS (so the channel with the largest mismatch counts most, whatever its unit)."""
        return self.relative_rms_of()

    def relative_rms_of(self, quantity_suffix: str = "", after: dict | None = None,
                        before: dict | None = None) -> float:
        """As ``relative_final_rms``, over the channels whose quantity ends with ``quantity_suffix``
        (e.g. "deflection_mm"; "" for all); ``after`` / ``before``: other per-channel RMS dicts
        (default final_rms / baseline_rms).  1.0 when there is no such channel."""
        after = self.final_rms if after is None else after
        before = self.baseline_rms if before is None else before
        chans = [k for k in self.channels if k.partition("@")[0].endswith(quantity_suffix)]
        sig = {k: float(np.sqrt(np.mean(np.square(self.recorded[self.channels.index(k)])))) for k in chans}
        b = sum((before[k] / sig[k]) ** 2 for k in chans if sig[k] > 0)
        a = sum((after[k] / sig[k]) ** 2 for k in chans if sig[k] > 0)
        return float(np.sqrt(a / b)) if b > 0 else 1.0

    def plot(self, path=None):
        from railedu.diagnose.plots import plot_report
        return plot_report(self, path)


def _rms(problem, pred):
    out = {}
    for c, name in enumerate(problem.channels):
        u = problem.usable[c]
        out[name] = round(float(np.sqrt(np.mean((problem.y[c] - pred[c])[u] ** 2))), 6)
    return out


def _rel(problem, before, after):
    r = []
    for c in range(problem.n_channels):
        u = problem.usable[c]
        rb = np.sum((problem.y[c] - before[c])[u] ** 2)
        ra = np.sum((problem.y[c] - after[c])[u] ** 2)
        r.append(ra / rb if rb > 0 else 1.0)
    return 1.0 - float(np.sqrt(np.mean(r)))


def _where(problem, cand):
    p = cand.parameters
    kin = cand.model.kin
    a = problem.scenario.track.sleeper_spacing_m
    vm = vehicle_model(cand.model.scenario.vehicle)

    def times_at(x):
        from railedu.diagnose.align import KinematicFit
        k = KinematicFit(kin[0], kin[1], kin[2], np.zeros(1), False, 0, 0, ())
        t0 = k.time_at(x)
        t1 = k.time_at(x + problem.sign * vm.length_m)
        return [round(float(min(t0, t1)), 4), round(float(max(t0, t1)), 4)]
    if cand.effect == "unsupported_sleeper":
        x = (p["sleeper"] - 1) * a
    elif cand.effect == "soft_spot":
        x = 0.5 * (p["from_sleeper"] + p["to_sleeper"] - 2) * a
    elif cand.effect == "wheel_flat":
        x = float(cand.structure[1])
    elif cand.effect == "sensor_gain":
        x = float(problem.x_m[cand.structure])
    else:
        return {"x_m": [round(float(problem.x_m.min()), 2), round(float(problem.x_m.max()), 2)],
                "t_s": [round(float(problem.t_s[0]), 4), round(float(problem.t_s[-1]), 4)]}
    return {"x_m": round(float(x), 3), "t_s": times_at(x)}


def _accelerometer_gain_findings(problem, final, found_gains) -> list:
    """``sensor_gain`` findings of the accelerometers whose gain against the deflection sensor beside
    them is off (railedu.diagnose.accelerometers; those channels were used divided by it).  When the
    catalogue found that deflection sensor's own gain g_ref off, the accelerometer reads
    ratio * g_ref times the motion, and it is reported only if that is off too."""
    out = []
    for i, c in enumerate(problem.checks):
        gc = c.gain
        if gc is None or not gc.fault:
            continue
        g_ref = found_gains.get(gc.reference, 1.0)
        g, se = gc.gain * g_ref, gc.se * g_ref
        if abs(g - 1.0) <= GAIN_TOLERANCE:
            continue
        u = problem.usable[i]
        after = float(np.sqrt(np.mean((problem.y[i] - final.full[i])[u] ** 2)))
        before = float(np.sqrt(np.mean((gc.gain * problem.y[i] - final.full[i])[u] ** 2)))
        params = {"channel": c.channel, "gain": round(float(g), 4)}
        text = (f"the sensor {c.channel} reads {g:.2f} times the acceleration that the deflection sensor "
                f"{gc.reference} beside it implies (its gain or calibration is off); this is a sensor fault, "
                "not track physics")
        out.append(Finding("sensor_gain", params, {"x_m": Recording_x(c.channel), "t_s": None},
                           1.0 - after / before if before > 0 else 0.0,
                           f"below {gc.cutoff_hz:.0f} Hz, under {gc.n_passages} of {gc.n_total} axles, it reads "
                           f"{gc.gain:.3f} (standard error {gc.se:.3f}) times the second derivative of "
                           f"{gc.reference}" + (f", whose own gain is {g_ref:.3f}" if g_ref != 1.0 else ""),
                           text, {"gain": [round(float(g - 2 * se), 4), round(float(g + 2 * se), 4)]}))
    return out


def make_report(problem, scorer, base, final, accepted, ambiguities, log, wall_s, n_full, threshold,
                model_form_channels=()) -> Report:
    findings = []
    for c in problem.checks:
        if c.clipped:
            i = problem.channels.index(c.channel)
            raw = problem.recording.data[i][problem.window] - c.offset
            full = float(np.sqrt(np.mean((raw - final.full[i]) ** 2)))
            use = float(np.sqrt(np.mean((raw - final.full[i])[problem.usable[i]] ** 2)))
            lim = c.clip_limits[0]
            params = {"channel": c.channel, "limit": round(float(lim), 6)}
            findings.append(Finding("sensor_clipping", params, {"x_m": Recording_x(c.channel), "t_s": None},
                                    1.0 - use / full if full > 0 else 0.0,
                                    f"{c.clipped_samples} samples held exactly at {lim:.4g}, far more than any "
                                    "value just inside it", explain("sensor_clipping", params)))
    found_gains = {c.parameters["channel"]: c.parameters["gain"] for _, c, _, _ in accepted
                   if c.effect == "sensor_gain"}
    findings += _accelerometer_gain_findings(problem, final, found_gains)
    prev = base.full
    for hyp, cand, dbic, before in accepted:
        red = _rel(problem, with_discrepancy(scorer, problem, before.full),
                   with_discrepancy(scorer, problem, cand.prediction))
        notes = "; ".join(cand.notes)
        ev = (f"Delta BIC = {dbic:.0f} (threshold {threshold:.0f}, effective samples {scorer.n_eff_total:.0f}); "
              f"relative RMS residual down by {100 * red:.0f} %" + (f"; {notes}" if notes else ""))
        findings.append(Finding(cand.effect, cand.parameters, _where(problem, cand), red, ev,
                                explain(cand.effect, cand.parameters), cand.intervals, dbic))
        prev = cand.prediction
    del prev
    k = problem.kin
    t_mid = float(np.mean(problem.t_s))
    vm = vehicle_model(problem.scenario.vehicle)
    from railedu.motion import kinematics
    believed = float(kinematics(problem.scenario.motion, np.array([0.0])).speed_ms[0]) * 3.6
    alignment = {"speed_kmh": abs(float(base.model.kin[1] + 2 * base.model.kin[2] * t_mid)) * 3.6,
                 "final_speed_kmh": abs(float(final.model.kin[1] + 2 * final.model.kin[2] * t_mid)) * 3.6,
                 "believed_speed_kmh": believed,
                 "acceleration_ms2": float(2 * k.C * problem.sign),
                 "first_axle_at_first_sensor_s": round(float(k.time_at(problem.x_m[0])), 5),
                 "timing_rms_ms": round(1e3 * k.rms_timing_s, 3) if np.isfinite(k.rms_timing_s) else None,
                 "n_passages": int(k.n_passages), "believed_axles": int(vm.n_wheels),
                 "passages": [{"channel": c, "axle": j, "t_s": t, "speed_kmh": round(v * 3.6 * problem.sign, 2)}
                              for c, j, t, v in k.table]}
    loc = localise(problem, scorer, base.model, base.full)
    loc["model_form_channels"] = list(model_form_channels)
    level_fit = deflection_level_fit(problem, final.full)
    loc["deflection_level"] = None if level_fit is None else round(level_fit[0], 3)
    pad_fits = pad_compression_fits(problem, final.full)
    loc["pad_compression"] = {str(k): v[0] for k, v in pad_fits.items()}
    extra, named = beyond_scatter(problem, findings, level_fit, channel_levels(problem, final.full), pad_fits,
                                  found_gains)
    findings, ambiguities = gain_reading(problem, findings + extra, list(ambiguities) + named, level_fit)
    loc["after"] = {"axle_by_sensor_max": float(np.nanmax(localise(problem, scorer, final.model, final.full)
                                                          ["axle_by_sensor"]))}
    after = with_discrepancy(scorer, problem, final.full)
    return Report(_rms(problem, base.full), _rms(problem, after), tuple(findings), alignment,
                  tuple(problem.checks), loc, tuple(ambiguities), tuple(log), threshold, wall_s,
                  problem.t_s, problem.y, base.full, after, problem.channels,
                  scatter_only_rms=_rms(problem, with_discrepancy(scorer, problem, base.full)))


def Recording_x(name):  # noqa: N802
    return float(name.partition("@")[2])
