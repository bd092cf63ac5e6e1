"""Benchmark of ``railedu diagnose`` on recordings with concealed effects (blind protocol).

Every case is made by railedu.diagnose.synth with a model of higher fidelity than the one
the diagnosis fits (Timoshenko rail on a finer mesh, other damping, support and pad
scatter, load scatter, sensor noise, anti-alias filter, resampling, offsets, unknown time
zero) and effect parameters drawn at random from the seed.  The diagnosis sees only the
recording and the believed scenario; the answer key is compared afterwards.

    python benchmarks/diagnose_benchmark.py                  # the table of docs/diagnosis.md
    python benchmarks/diagnose_benchmark.py --quick          # a few cases
    python benchmarks/diagnose_benchmark.py --calibrate 30   # null Delta BIC for the threshold
    python benchmarks/diagnose_benchmark.py --calibrate-later 20   # Delta BIC of false later-round candidates
    python benchmarks/diagnose_benchmark.py --direction=-x  # the same cases, trains from the far end
    python benchmarks/diagnose_benchmark.py --fresh-pairs 27  # pairs on seeds no rule was set on

Rates carry 95 % Wilson intervals; medians a bootstrap 95 % interval (seeded).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from multiprocessing import Pool
from pathlib import Path

# The cases run in parallel processes, one per core (--jobs); BLAS threads on top of them
# oversubscribe the cores, and a busy-waiting BLAS then slows a case down by up to 20 times
# (measured: two cases at once, 480 s each with two BLAS threads apiece, 18 s with one).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from railedu.diagnose.synth import EFFECTS  # noqa: E402

SINGLE_SEEDS = (101, 202, 303)
PAIRS = (("unsupported_sleeper", "wheel_flat"), ("soft_spot", "speed_change"), ("pad_stiffness", "rail_corrugation"),
         ("unsupported_sleeper_gap", "vehicle_load"), ("sensor_clipping", "unsupported_sleeper"),
         ("speed_change", "wheel_flat"), ("soft_spot", "rail_corrugation"), ("vehicle_layout", "unsupported_sleeper"),
         ("sensor_gain", "unsupported_sleeper"))
NULL_SEEDS = tuple(range(500, 520))
CALIBRATION_SEEDS = tuple(range(900, 1000))
#: Single-effect tracks for the later rounds' null distribution (not benchmark cases either).
LATER_CALIBRATION_SEEDS = tuple(range(1100, 1200))
#: Pairs of effects on fresh seeds: seed 1700 + i holds PAIRS[i % len(PAIRS)] (not benchmark cases).
FRESH_PAIR_SEEDS = tuple(range(1700, 1800))
LOCAL = ("unsupported_sleeper", "soft_spot")


def cases(quick=False):
    out = []
    seeds = SINGLE_SEEDS[:1] if quick else SINGLE_SEEDS[:2]
    for e in EFFECTS:
        for s in seeds:
            out.append((s + EFFECTS.index(e), (e,)))
    for i, p in enumerate(PAIRS[:2] if quick else PAIRS):
        out.append((700 + i, p))
    for s in NULL_SEEDS[:3] if quick else NULL_SEEDS:
        out.append((s, ()))
    return out


#: vehicle_mismatch is two findings: an axle load and an axle layout are counted apart, so that a
#: layout case with a made-up load (or a load case "found" as a layout) is not counted as right.
LOAD, LAYOUT = "vehicle_mismatch (axle load)", "vehicle_mismatch (axle layout)"


def effect_name(e):
    """What a generator effect (or a catalogue hypothesis key) is counted as."""
    return {"unsupported_sleeper_gap": "unsupported_sleeper", "vehicle_load": LOAD,
            "vehicle_layout": LAYOUT}.get(e, e)


def finding_kind(effect, parameters):
    """What a finding (or an answer-key entry) is counted as."""
    if effect != "vehicle_mismatch":
        return effect
    if "load_factor" in parameters or parameters.get("detail") == "axle_load":
        return LOAD
    return LAYOUT


def _rel(a, b):
    return abs(a - b) / abs(b) if b else float("nan")


def parameter_errors(truth, found):
    """Relative errors of the main parameters of every truly present and found effect."""
    errs, loc = {}, {}
    by = {}
    for f in found:
        by.setdefault(finding_kind(f["effect"], f["parameters"]), f)
    for t in truth["effects"]:
        f = by.get(finding_kind(t["effect"], t["parameters"]))
        if f is None:
            continue
        tp, fp = t["parameters"], f["parameters"]
        e = t["effect"]
        if e == "unsupported_sleeper":
            loc[e] = abs(fp["sleeper"] - tp["sleeper"])
            if tp["gap_mm"] is not None and fp["gap_mm"] is not None:
                errs[e + ".gap_mm"] = _rel(fp["gap_mm"], tp["gap_mm"])
        elif e == "soft_spot":
            loc[e] = abs(0.5 * (fp["from_sleeper"] + fp["to_sleeper"]) - 0.5 * (tp["from_sleeper"] + tp["to_sleeper"]))
            errs[e + ".stiffness_factor"] = _rel(fp["stiffness_factor"], tp["stiffness_factor"])
        elif e == "pad_stiffness":
            errs[e + ".factor"] = _rel(fp["factor"], tp["factor"])
        elif e == "speed_change":
            errs[e + ".acceleration_ms2"] = _rel(fp["acceleration_ms2"], tp["acceleration_ms2"])
        elif e == "wheel_flat":
            errs[e + ".depth_mm"] = _rel(fp["depth_mm"], tp["depth_mm"])
            loc["wheel_flat.wheel_correct"] = int(fp["wheel"] == tp["wheel"])
        elif e == "rail_corrugation":
            errs[e + ".wavelength_m"] = _rel(fp["wavelength_m"], tp["wavelength_m"])
            errs[e + ".amplitude_mm"] = _rel(fp["amplitude_mm"], tp["amplitude_mm"])
        elif e == "sensor_clipping":
            errs[e + ".limit"] = _rel(fp["limit"], tp["limit"])
        elif e == "sensor_gain":
            # with two sensors the recording shows their ratio: the gain is compared where the
            # channel is the right one (the other one is then named in cannot_tell_apart)
            loc["sensor_gain.channel_correct"] = int(fp["channel"] == tp["channel"])
            if fp["channel"] == tp["channel"]:
                errs[e + ".gain"] = _rel(fp["gain"], tp["gain"])
        elif e == "vehicle_mismatch":
            if "load_factor" in tp and "load_factor" in fp:
                errs[e + ".load_factor"] = _rel(fp["load_factor"], tp["load_factor"])
            if "axle_spacing_m" in tp and "axle_spacing_m" in fp:
                errs[e + ".axle_spacing_m"] = _rel(fp["axle_spacing_m"], tp["axle_spacing_m"])
                errs[e + ".bogie_centres_m"] = _rel(fp["bogie_centres_m"], tp["bogie_centres_m"])
    return errs, loc


def run_null_statistic(seed):
    from railedu.diagnose.engine import round_one_statistics
    from railedu.diagnose.synth import generate
    case = generate(seed, ())
    t = time.perf_counter()
    stats = round_one_statistics(case.recording, case.scenario)
    confirmed = {k: v for k, v in stats.items() if "surrogate" not in k}
    best = max(confirmed, key=confirmed.get)
    return {"name": case.name, "found": [best], "max_delta_bic": confirmed[best], "stats": stats,
            "wall_s": time.perf_counter() - t}


def run_later_statistic(seed):
    """One single-effect track (effects in turn): Delta BIC of every candidate judged after the
    first round that is not the concealed effect (the null of the later rounds)."""
    from railedu.diagnose.engine import CATALOGUE
    reported_as = {h.key: effect_name(h.key) if h.key in ("vehicle_load", "vehicle_layout") else h.effect
                   for h in CATALOGUE}
    effect = EFFECTS[seed % len(EFFECTS)]
    r = run_case((seed, (effect,), None, 3))
    false = [(e["hypothesis"], e["delta_bic"], e["accepted"]) for e in r["log"]
             if e["round"] >= 2 and reported_as[e["hypothesis"]] not in r["truth"]]
    return {"name": r["name"], "found": r["found"], "false_later": false, "wall_s": r["wall_s"]}


def excess_reduction(rep, noise_sd: dict) -> float:
    """1 - (residual above the sensor noise after the findings) / (the same before them).

    Per channel the part of the mean-square residual above the noise the generator added,
    e_c = max(rms_c^2 - sd_c^2, 0), in units of the channel's signal, summed over channels;
    before: the believed model with the track's scatter fitted (no finding), after: the final
    model.  Noise cannot be fitted, so a model that explains every concealed effect scores 1
    (less what remains of the model-form error: beam theory, mesh, damping); a null case,
    where nothing is found, scores 0.  The noise levels come from the answer key."""
    chans = list(rep.channels)
    num = den = 0.0
    for k in chans:
        sig2 = float(np.mean(np.square(rep.recorded[chans.index(k)])))
        if sig2 <= 0:
            continue
        sd2 = noise_sd.get(k, 0.0) ** 2
        num += max(rep.final_rms[k] ** 2 - sd2, 0.0) / sig2
        den += max(rep.scatter_only_rms[k] ** 2 - sd2, 0.0) / sig2
    return 1.0 - float(np.sqrt(num / den)) if den > 0 else float("nan")


def run_case(args):
    seed, effects, threshold, max_findings, *rest = args
    from railedu.diagnose import diagnose
    from railedu.diagnose.synth import generate
    case = generate(seed, effects, direction=rest[0] if rest else "+x")
    t = time.perf_counter()
    kw = {} if threshold is None else {"threshold": threshold}
    rep = diagnose(case.recording, case.scenario, max_findings=max_findings, **kw)
    wall = time.perf_counter() - t
    js = rep.to_json()
    truth_names = sorted({effect_name(e) for e in effects})
    found = sorted({finding_kind(f["effect"], f["parameters"]) for f in js["findings"]})
    errs, loc = parameter_errors(case.truth, js["findings"])
    return {"name": case.name, "seed": seed, "effects": list(effects), "truth": truth_names, "found": found,
            "truth_parameters": case.truth["effects"], "found_parameters": [f["parameters"] for f in js["findings"]],
            "hit": all(t in found for t in truth_names), "n_hit": sum(t in found for t in truth_names),
            "extra": [f for f in found if f not in truth_names], "rms_reduction": 1 - rep.relative_final_rms,
            "rms_reduction_deflection": 1 - rep.relative_rms_of("deflection_mm"),
            "rms_reduction_by_findings": 1 - rep.relative_rms_of(before=rep.scatter_only_rms),
            "excess_reduction_by_findings": excess_reduction(rep, case.truth["noise_sd"]),
            "level_named": rep.level_named, "deflection_level": rep.localisation.get("deflection_level"),
            "pad_compression": rep.localisation.get("pad_compression"),
            "model_form_channels": rep.localisation.get("model_form_channels", []),
            "param_errors": errs, "localisation": loc, "wall_s": wall, "log": js["search_log"],
            "channels": list(case.recording.channels)}


def wilson(k, n, z=1.96):
    if n == 0:
        return float("nan"), float("nan"), float("nan")
    p = k / n
    den = 1 + z * z / n
    c = (p + z * z / (2 * n)) / den
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return p, max(c - h, 0.0), min(c + h, 1.0)


def boot_median(x, seed=0):
    x = np.asarray([v for v in x if np.isfinite(v)])
    if len(x) == 0:
        return float("nan"), float("nan"), float("nan")
    rng = np.random.default_rng(seed)
    meds = np.median(rng.choice(x, (2000, len(x))), axis=1)
    return float(np.median(x)), float(np.percentile(meds, 2.5)), float(np.percentile(meds, 97.5))


def table(results) -> str:
    single = [r for r in results if len(r["effects"]) == 1]
    pairs = [r for r in results if len(r["effects"]) == 2]
    nulls = [r for r in results if not r["effects"]]
    effect_cases = single + pairs
    rows = []

    def rate(name, k, n, target):
        p, lo, hi = wilson(k, n)
        rows.append(f"| {name} | {k}/{n} = {100 * p:.0f} % | {100 * lo:.0f}-{100 * hi:.0f} % | {target} |")
    rate("correct effect identified, single-effect cases", sum(r["hit"] for r in single), len(single), ">= 90 %")
    rate("both effects identified, pairs", sum(r["hit"] for r in pairs), len(pairs), ">= 70 %")
    rate("finding on a null case (false positive)", sum(bool(r["found"]) for r in nulls), len(nulls), "<= 5 %")
    rate("spurious extra finding on effect cases", sum(bool(r["extra"]) for r in effect_cases), len(effect_cases),
         "<= 10 %")
    locs = [v for r in results for k, v in r["localisation"].items() if k in LOCAL]
    rate("sleeper-local effects located within +-1 sleeper", sum(v <= 1 for v in locs), len(locs), "all")
    perrs = [v for r in results for v in r["param_errors"].values() if np.isfinite(v)]
    rate("fitted parameters within 30 %", sum(v <= 0.3 for v in perrs), len(perrs), "all")
    m, lo, hi = boot_median([r["rms_reduction"] for r in effect_cases])
    rows.append("| median RMS residual reduction, believed -> final model, effect cases | "
                f"{100 * m:.0f} % | {100 * lo:.0f}-{100 * hi:.0f} % "
                f"| (the report's figure) |")
    for label, key, group in (("the same, null cases (the fitted scatter alone, no finding)", "rms_reduction", nulls),
                              ("the same, effect cases, deflection channels only", "rms_reduction_deflection",
                               effect_cases),
                              ("effect cases: scatter-only fit -> final model (the findings' own share)",
                               "rms_reduction_by_findings", effect_cases),
                              ("effect cases: the same, of the residual above the sensor noise",
                               "excess_reduction_by_findings", effect_cases),
                              ("null cases: the same, of the residual above the sensor noise",
                               "excess_reduction_by_findings", nulls)):
        m, lo, hi = boot_median([r.get(key, float("nan")) for r in group])
        target = ">= 70 %" if key == "excess_reduction_by_findings" and group is effect_cases else "(information)"
        rows.append(f"| {label} | {100 * m:.0f} % | {100 * lo:.0f}-{100 * hi:.0f} % | {target} |")
    gains = [r["localisation"]["sensor_gain.channel_correct"] for r in results
             if "sensor_gain.channel_correct" in r["localisation"]]
    rows.append(f"| sensor gain found on the faulty channel (else on the other, named as the alternative) | "
                f"{sum(gains)}/{len(gains)} | | (information) |")
    loads = [r for r in results if "vehicle_load" in r["effects"]]
    for label, group in (("axle-load cases", loads), ("null cases", nulls)):
        k = sum(bool(r.get("level_named")) for r in group)
        rows.append(f"| deflection level named as 'load or track stiffness', {label} | {k}/{len(group)} | | "
                    "(information) |")
    m, lo, hi = boot_median([r["param_errors"][k] for r in results for k in r["param_errors"]])
    rows.append(f"| median parameter error | {100 * m:.1f} % | {100 * lo:.1f}-{100 * hi:.1f} % | |")
    w = [r["wall_s"] for r in results]
    rows.append(f"| runtime per recording (median / max) | {np.median(w):.1f} s / {np.max(w):.1f} s | | <= 60 s |")
    head = "| metric | value | 95 % interval | target |\n|---|---|---|---|\n"
    per = ["", "| case | concealed | found | RMS reduction | parameter errors | s |", "|---|---|---|---|---|---|"]
    for r in results:
        pe = ", ".join(f"{k.split('.')[-1]} {100 * v:.0f} %" for k, v in r["param_errors"].items())
        per.append(f"| {r['name']} | {', '.join(r['effects']) or '-'} | {', '.join(r['found']) or '-'} | "
                   f"{100 * r['rms_reduction']:.0f} % | {pe} | {r['wall_s']:.0f} |")
    return head + "\n".join(rows) + "\n" + "\n".join(per) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--calibrate", type=int, default=0, help="run N null cases at threshold 0, print Delta BIC")
    ap.add_argument("--calibrate-later", type=int, default=0,
                    help="run N single-effect cases, print the Delta BIC of false later-round candidates")
    ap.add_argument("--fresh-pairs", type=int, default=0,
                    help="run N pairs of effects on fresh seeds (the table's pairs in turn) instead of the table")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--direction", default="+x", choices=("+x", "-x"),
                    help="the trains' direction (-x: the same cases, coming from the far end)")
    ap.add_argument("--json", default=None, help="write the per-case results here")
    ap.add_argument("--markdown", default=None, help="write the table here")
    args = ap.parse_args(argv)
    if args.calibrate:
        jobs, fn = list(CALIBRATION_SEEDS[:args.calibrate]), run_null_statistic
    elif args.calibrate_later:
        jobs, fn = list(LATER_CALIBRATION_SEEDS[:args.calibrate_later]), run_later_statistic
    elif args.fresh_pairs:
        jobs = [(s, PAIRS[i % len(PAIRS)], None, 3, args.direction)
                for i, s in enumerate(FRESH_PAIR_SEEDS[:args.fresh_pairs])]
        fn = run_case
    else:
        jobs, fn = [(s, e, None, 3, args.direction) for s, e in cases(args.quick)], run_case
    t0 = time.perf_counter()
    results = []
    with Pool(args.jobs) as pool:
        for i, r in enumerate(pool.imap(fn, jobs)):
            results.append(r)
            print(f"[{i + 1}/{len(jobs)}] {r['name']}: found {r['found']} ({r['wall_s']:.0f} s)", flush=True)
    print(f"total {time.perf_counter() - t0:.0f} s")
    if args.calibrate:
        d = sorted(r["max_delta_bic"] for r in results)
        print("null round-1 largest Delta BIC (full solver), sorted:", [round(x, 1) for x in d])
        print("95th percentile:", np.percentile(d, 95))
    elif args.calibrate_later:
        by = {}
        for r in results:
            for key, d, _ in r["false_later"]:
                by.setdefault(key, []).append(d)
        print("false candidates after round 1, largest Delta BIC per hypothesis:",
              {k: round(max(v), 1) for k, v in sorted(by.items())})
        print("accepted false findings:", sum(a for r in results for _, _, a in r["false_later"]))
    else:
        text = table(results)
        print(text)
        if args.markdown:
            Path(args.markdown).write_text(text, encoding="utf-8")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1, default=float), encoding="utf-8")


if __name__ == "__main__":
    main()
