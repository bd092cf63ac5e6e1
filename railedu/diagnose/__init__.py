"""Diagnosis: when simulation and recording disagree, find where, name the missing physics,
model it, fit it, and show the fit improve.

    from railedu.diagnose import diagnose, run
    report = diagnose(recording, scenario)          # objects in, Report out
    report = run("rec.csv", "scenario.toml", json_path="report.json", plot_path="fit.png")

See docs/diagnosis.md for the method and the benchmark on concealed effects.
"""
from railedu.diagnose.engine import CATALOGUE, diagnose
from railedu.diagnose.cli import run

__all__ = ["diagnose", "run", "CATALOGUE"]
