"""Findings that no hypothesis can claim: a measured level far beyond a healthy track's scatter.

Two numbers a recording gives almost without a model can lie far outside what any healthy track
shows, and still no hypothesis of the catalogue pays for itself, because the discrepancy terms of
railedu.diagnose.select take them up at the cost of their prior alone (a Gaussian prior's
penalty grows only as the square of the deviation in prior standard deviations):

* the deflection level s (``localise.deflection_level_fit``): every deflection channel reads s
  times the final model.  A load factor L scales it as L; the whole track's stiffness factor K
  as K^(-3/4) (beam on elastic foundation: w0 = P beta / (2 k), beta = (k / 4 E I)^(1/4)).
  Deflection alone cannot tell the two apart.
* the compression c of the pad under a sensor sleeper (``localise.pad_compression_fits``): rail
  minus sleeper deflection over the model's, relative to the deflection level (a load change
  scales the compression as it scales every deflection), c / s ~ 1 / f for pads f times as
  stiff.  One sleeper cannot tell its own pad's scatter from a change of every pad.

"``findings`` is empty when nothing significant is missing" (the diagnosis report's contract):
outside the range that healthy tracks with scatter give, each becomes a finding, a
``vehicle_mismatch`` with the load factor and a ``pad_stiffness`` with the pad factor, and the
other reading is named in ``cannot_tell_apart`` with the sensor that would settle it.
"""
from __future__ import annotations

import numpy as np

from railedu.diagnose.finding import Finding, explain
from railedu.diagnose.localise import DEFLECTION_LEVEL_RANGE, PAD_COMPRESSION_RANGE

#: The believed model's deflection level on healthy generated tracks with scatter (40 tracks,
#: seeds 500-519 and 900-919; docs/diagnosis.md): its Euler-Bernoulli rail misses some of the
#: rail's shear deflection and the support scatter moves the rest.  A load factor read off a level
#: s is therefore given the interval s / 1.26 .. s / 1.00.
HEALTHY_LEVEL = (1.00, 1.26)
#: A load scales every deflection alike, so the model scaled by the level must fit the deflections as
#: well as the believed model fits a healthy track: on the 40 healthy tracks above the RMS residual
#: left after the level fit was 0.059-0.153 of the deflections' RMS (the empty wagons: 0.11).  Above
#: this the level is a symptom of something that does not scale every deflection alike.
MAX_SCALED_RESIDUAL = 0.25
#: A real track's pads scatter by about +-25 % (the generator's range): one pad's
#: compression c gives every pad's factor within 1 / (1.25 c) .. 1 / (0.75 c).
PAD_SCATTER = 0.25


def _span(problem) -> dict:
    return {"x_m": [round(float(problem.x_m.min()), 2), round(float(problem.x_m.max()), 2)],
            "t_s": [round(float(problem.t_s[0]), 4), round(float(problem.t_s[-1]), 4)]}


def level_ambiguity(level: float) -> dict:
    """The ``cannot_tell_apart`` entry of a deflection level outside DEFLECTION_LEVEL_RANGE."""
    return {"finding": f"an axle load {level:.2f} times the believed one",
            "alternative": f"a track about {level ** (-4 / 3):.2f} times as stiff as believed "
                           "(pads, ballast and subgrade together; deflection ~ k^(-3/4))",
            "alternative_parameters": {"deflection_level": round(level, 3)},
            "delta_bic_gap": 0.0,
            "sensor_that_would_settle_it": "a wheel-load measuring site (strain gauges on the rail web "
                                           "between two sleepers)"}


def relative_compressions(pad_fits: dict, level_fit) -> dict:
    """{sleeper: (c, reduction, x_m)} of ``localise.pad_compression_fits`` -> the same with c over
    the deflection level s (the load and every sensor's common gain scale c as they scale s)."""
    s = 1.0 if level_fit is None or level_fit[0] <= 0 else level_fit[0]
    return {k: (round(c / s, 3), red, x) for k, (c, red, x) in pad_fits.items()}


def pad_ambiguities(pads: dict) -> list:
    """{sleeper: c} (relative compressions) -> the ``cannot_tell_apart`` entries of those outside
    PAD_COMPRESSION_RANGE: that one pad or all of them."""
    out = []
    for k, c in pads.items():
        if c > 0 and not PAD_COMPRESSION_RANGE[0] <= c <= PAD_COMPRESSION_RANGE[1]:
            word = f"{1 / c:.2f} times as stiff" if c < 1 else f"{c:.2f} times as soft"
            out.append({"finding": f"the pad under sleeper {k} is about {word} as believed (its compression, rail "
                                   f"minus sleeper deflection, is {c:.2f} times the model's, relative to the "
                                   "deflections as a whole)",
                        "alternative": "every pad so (pad_stiffness): one pad's own scatter and a change of all "
                                       "pads look alike under one sleeper",
                        "alternative_parameters": {"sleeper": k, "pad_compression": c},
                        "delta_bic_gap": 0.0,
                        "sensor_that_would_settle_it": "a sleeper deflection sensor under another sleeper, next "
                                                       "to a rail deflection sensor"})
    return out


def level_finding(problem, level_fit, deflection_gains=(), channel_levels=None) -> Finding | None:
    """A ``vehicle_mismatch`` finding when the final model's deflection level s lies outside
    DEFLECTION_LEVEL_RANGE, else None.

    ``level_fit``: (s, reduction, relative residual) of ``localise.deflection_level_fit``; the
    relative residual must not exceed MAX_SCALED_RESIDUAL.  ``deflection_gains``: the gains g of
    the deflection sensors found off (sensor_gain).  "Sensor A reads g times too much" at level s
    and "the other sensors read 1 / g times too little" at level s g fit alike
    (railedu.diagnose.gain), so the level counts as beyond the scatter only when every such reading
    puts it outside the range.  ``channel_levels`` {channel: s_c}
    (``localise.channel_levels``): a load or the whole track's stiffness scales every deflection
    channel alike, so each one's own level must lie beyond the range on the side of s as well (one
    channel far off and another in range is something local or a sensor, not a load)."""
    if level_fit is None:
        return None
    s, reduction, left = level_fit
    lo, hi = DEFLECTION_LEVEL_RANGE
    if any(lo <= level <= hi for level in (s, *(s * g for g in deflection_gains))):
        return None                 # some reading of the level is in range
    if any((sc >= lo) if s < lo else (sc <= hi) for sc in (channel_levels or {}).values()):
        return None                 # not every channel scales alike
    if left > MAX_SCALED_RESIDUAL:
        return None                 # scaled, the model still does not fit: not a pure scale
    k = s ** (-4 / 3)
    params = {"detail": f"axle load about {s:.2f} times the believed one, or a track about {k:.2f} times as stiff "
                        "(deflection alone cannot tell them apart)",
              "load_factor": round(s, 4), "track_stiffness_factor": round(k, 3)}
    evidence = (f"every deflection channel reads {s:.3f} times the final model (one gain for all, offsets free, "
                f"over the loaded samples, leaving {100 * left:.0f} % of them unexplained); healthy tracks with "
                f"scatter give {HEALTHY_LEVEL[0]:.2f}-{HEALTHY_LEVEL[1]:.2f}, and outside {lo}-{hi} it is reported; "
                "no load candidate pays for itself because the model's overall level is a discrepancy term that "
                "takes up any common scale")
    text = (f"the deflections as a whole are {s:.2f} times the model's: the axle load is about {s:.2f} times the "
            f"believed one, or the track about {k:.2f} times as stiff; deflection alone cannot tell which")
    return Finding("vehicle_mismatch", params, _span(problem), reduction, evidence, text,
                   {"load_factor": [round(s / HEALTHY_LEVEL[1], 3), round(s / HEALTHY_LEVEL[0], 3)]})


def pad_findings(problem, pad_fits: dict) -> list:
    """{sleeper: (c, reduction, x_m)} (``relative_compressions``) -> at most one ``pad_stiffness``
    finding, from the sensor sleeper whose compression lies farthest outside PAD_COMPRESSION_RANGE."""
    lo, hi = PAD_COMPRESSION_RANGE
    out = [(abs(np.log(c)), k, c, red, x) for k, (c, red, x) in pad_fits.items() if c > 0 and not lo <= c <= hi]
    if not out:
        return []
    _, k, c, red, x = max(out)
    f = 1.0 / c
    params = {"factor": round(f, 3), "measured_at_sleeper": int(k)}
    evidence = (f"the pad under sleeper {k} compresses {c:.3f} times as much as the model's (rail minus sleeper "
                "deflection, offsets free, over the loaded samples, relative to the deflections as a whole); a real "
                f"track's pads scatter by +-{100 * PAD_SCATTER:.0f} % ({1 / (1 + PAD_SCATTER):.2f}-"
                f"{1 / (1 - PAD_SCATTER):.2f} in compression), and outside {lo}-{hi} it is reported")
    text = explain("pad_stiffness", params) + (f" (measured under sleeper {k}; one sleeper cannot tell whether "
                                               "only its pad or every pad is so)")
    return [Finding("pad_stiffness", params, {"x_m": round(x, 3), "t_s": None}, red, evidence, text,
                    {"factor": [round(f / (1 + PAD_SCATTER), 3), round(f / (1 - PAD_SCATTER), 3)]})]


def beyond_scatter(problem, findings, level_fit, channel_levels, pad_fits, found_gains) -> tuple:
    """(findings, cannot_tell_apart entries) that the final model's deflection level and pad
    compressions add to the report's ``findings``: the level when no axle-load finding was made,
    the pads when no pad finding was; ``found_gains`` {channel name: gain} of the sensor_gain findings."""
    extra, named = [], []
    if not any(f.effect == "vehicle_mismatch" and "load_factor" in f.parameters for f in findings):
        gains = [g for ch, g in found_gains.items() if problem.quantities[problem.channels.index(ch)]
                 .endswith("deflection_mm")]
        found = level_finding(problem, level_fit, gains, channel_levels)
        if found is not None:
            extra.append(found)
            named.append(level_ambiguity(level_fit[0]))
    if not any(f.effect == "pad_stiffness" for f in findings):
        relative = relative_compressions(pad_fits, level_fit)
        extra += pad_findings(problem, relative)
        named += pad_ambiguities({k: v[0] for k, v in relative.items()})
    return extra, named


def gain_reading(problem, findings, ambiguities, level_fit) -> tuple:
    """(findings, ambiguities) with a deflection sensor's gain read on the other sensor where that
    reading leaves the deflection level in range and the found one does not.

    With two deflection sensors "A reads g times too much" at level s and "B reads about 1 / g too
    little" at level s g fit alike but for the level (railedu.diagnose.gain), and the search's
    evidence weighs the level with a linear discrepancy column (prior 15 % about 1).  When s lies
    outside DEFLECTION_LEVEL_RANGE and s g inside it, the reading on A also needs the load or the
    whole track to be far off, the reading on B needs nothing else: B is reported (its own fitted
    gain and Delta BIC), and A becomes the alternative in ``cannot_tell_apart``."""
    if level_fit is None:
        return findings, ambiguities
    s = level_fit[0]
    lo, hi = DEFLECTION_LEVEL_RANGE
    if lo <= s <= hi:
        return findings, ambiguities
    findings, ambiguities = list(findings), list(ambiguities)
    for i, f in enumerate(findings):
        ch = f.parameters.get("channel")
        if f.effect != "sensor_gain" or ch not in problem.channels or not \
                problem.quantities[problem.channels.index(ch)].endswith("deflection_mm"):
            continue
        g = f.parameters["gain"]
        if not lo <= s * g <= hi:
            continue
        for j, a in enumerate(ambiguities):
            alt = a.get("alternative_parameters", {})
            if not (a["finding"].startswith(f"sensor_gain ({ch} ") and {"channel", "gain", "delta_bic"} <= set(alt)):
                continue
            params = {"channel": alt["channel"], "gain": alt["gain"]}
            g_lo, g_hi = f.intervals.get("gain", (g, g))
            scale = alt["gain"] * g          # the found interval, read on the other sensor
            evidence = (f"read on {ch} (gain {g:.3g}): {f.evidence}; reported on {alt['channel']} (its own Delta BIC "
                        f"{alt['delta_bic']:.0f}) because the two readings fit alike but for the model's deflection "
                        f"level, which read on {ch} would be {s:.2f}, beyond a healthy track's {lo}-{hi}, and read "
                        f"on {alt['channel']} is {s * g:.2f}")
            findings[i] = Finding("sensor_gain", params, {"x_m": float(alt["channel"].partition("@")[2]), "t_s": None},
                                  f.rms_reduction, evidence, explain("sensor_gain", params),
                                  {"gain": [round(scale / g_hi, 4), round(scale / g_lo, 4)]}, alt["delta_bic"])
            ambiguities[j] = dict(a, finding=a["alternative"], alternative=a["finding"],
                                  alternative_parameters={"channel": ch, "gain": g, "delta_bic": f.delta_bic},
                                  delta_bic_gap=-a["delta_bic_gap"])
            break
    return findings, ambiguities
