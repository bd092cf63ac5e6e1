"""``railedu diagnose RECORDING --scenario SCENARIO [--json FILE] [--plot FILE]``.

Exit status 0 on success, 2 on bad input (one message naming field, value and what is
allowed).  ``python -m railedu.diagnose`` runs the same command.
"""
from __future__ import annotations

import argparse
import sys

from railedu.errors import InputError, SolverError


def run(recording_path, scenario_path, json_path=None, plot_path=None, progress=True):
    """Read the files, diagnose, write the optional JSON and plot; returns the Report."""
    from railedu.recording import read_recording
    from railedu.scenario import load_scenario
    from railedu.diagnose.engine import diagnose
    rec = read_recording(recording_path)
    sc = load_scenario(scenario_path)
    say = _progress_bar if progress is True else (progress or None)
    report = diagnose(rec, sc, progress=say)
    if progress is True:
        print(file=sys.stderr)
    if json_path:
        report.write_json(json_path)
    if plot_path:
        report.plot(plot_path)
    return report


def _progress_bar(message: str, fraction: float) -> None:
    n = int(30 * fraction)
    sys.stderr.write(f"\r[{'#' * n}{'.' * (30 - n)}] {100 * fraction:3.0f} % {message[:60]:<60}")
    sys.stderr.flush()


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("recording", help="recording CSV (railedu-recording/1)")
    p.add_argument("--scenario", required=True, help="the believed scenario (TOML)")
    p.add_argument("--json", dest="json_path", default=None, help="write the diagnosis report (JSON) here")
    p.add_argument("--plot", dest="plot_path", default=None, help="write the before/after plot (PNG) here")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def main(argv=None) -> int:
    """Entry point; ``argv`` a list of strings or an argparse Namespace."""
    if isinstance(argv, argparse.Namespace):
        args = argv
    else:
        p = argparse.ArgumentParser(prog="railedu diagnose", description=__doc__.splitlines()[0])
        add_arguments(p)
        args = p.parse_args(argv)
    try:
        report = run(args.recording, args.scenario, args.json_path, args.plot_path,
                     progress=not getattr(args, "quiet", False))
    except InputError as exc:
        print(f"railedu diagnose: bad input: {exc}", file=sys.stderr)
        return 2
    except SolverError as exc:
        print(f"railedu diagnose: the solver failed: {exc}", file=sys.stderr)
        return 1
    print(report.summary())
    return 0
