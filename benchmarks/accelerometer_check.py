"""The accelerometer check (railedu.diagnose.accelerometers) on generated recordings.

For every generated recording with an accelerometer (seeds FROM..TO, the effects of EFFECTS in
turn), the accelerometer is checked as recorded, reversed, and read 1.4 and 0.7 times too much.
Printed per recording: whether it was found reversed and its gain against the deflection sensor
beside it (when there is one), then the counts that docs/diagnosis.md quotes.

    python benchmarks/accelerometer_check.py              # seeds 500-559
    python benchmarks/accelerometer_check.py 500 700
"""
from __future__ import annotations

import sys
from dataclasses import replace

import numpy as np

from railedu.diagnose import synth
from railedu.diagnose.problem import build_problem

EFFECTS = ((), ("wheel_flat",), ("rail_corrugation",), ("unsupported_sleeper",), ("soft_spot",),
           ("unsupported_sleeper_gap",))
READINGS = (("as recorded", 1.0), ("reversed", -1.0), ("x1.4", 1.4), ("x0.7", 0.7))


def check(seed: int) -> dict | None:
    effects = EFFECTS[seed % len(EFFECTS)]
    case = synth.generate(seed, effects)
    acc = [i for i, ch in enumerate(case.recording.channels) if "acceleration" in ch]
    if not acc:
        return None
    i = acc[0]
    out = {"name": case.name, "channel": case.recording.channels[i], "flat": "wheel_flat" in effects}
    for label, factor in READINGS:
        data = np.array(case.recording.data, float)
        data[i] *= factor
        c = build_problem(replace(case.recording, data=data), case.scenario).checks[i]
        out[label] = (c.inverted, None if c.gain is None else (c.gain.gain, c.gain.se, c.gain.fault))
    return out


def main(argv=None) -> int:
    args = [int(a) for a in (argv if argv is not None else sys.argv[1:])]
    first, last = args if len(args) == 2 else (500, 560)
    rows = [r for r in map(check, range(first, last)) if r is not None]
    for r in rows:
        cells = []
        for label, _ in READINGS:
            inv, g = r[label]
            cells.append(f"{label}: {'reversed' if inv else 'as is'}" +
                         ("" if g is None else f", gain {g[0]:.3f} +- {g[1]:.3f}{' FAULT' if g[2] else ''}"))
        print(f"{r['name']:32s} {r['channel']:32s} " + " | ".join(cells))
    sound = [r for r in rows if not r["flat"]]
    flat = [r for r in rows if r["flat"]]
    beside = [r for r in rows if r["as recorded"][1] is not None]
    print(f"\n{len(rows)} recordings with an accelerometer, {len(beside)} beside a deflection sensor")
    for group, name in ((sound, "without a wheel flat"), (flat, "with a wheel flat")):
        g = [r["as recorded"][1] for r in group if r["as recorded"][1] is not None]
        if g:
            print(f"  {name}: gains {min(x[0] for x in g):.3f}-{max(x[0] for x in g):.3f}, standard errors "
                  f"{min(x[1] for x in g):.3f}-{max(x[1] for x in g):.3f}, faults {sum(x[2] for x in g)}")
        scaled = [r[lab][1] for r in group for lab in ("x1.4", "x0.7") if r[lab][1] is not None]
        print(f"  {name}: scaled readings flagged {sum(x[2] for x in scaled)}/{len(scaled)}; reversed found "
              f"{sum(r['reversed'][0] for r in group)}/{len(group)}; reversed as recorded "
              f"{sum(r['as recorded'][0] for r in group)}/{len(group)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
