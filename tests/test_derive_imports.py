"""railedu and the solver-free workflow import no sympy; railedu.derive does.

The import times are measured and printed (run with -s to see them); they are documented
in docs/derivations.md, not asserted: a test does not assert wall-clock time.
"""
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def run(code: str) -> str:
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return out.stdout.strip()


def test_the_numeric_package_imports_no_sympy():
    # every module of railedu except the derivations themselves and the widgets (one of
    # which, vehicle_modes, evaluates the derived equations on purpose)
    run("import importlib, pkgutil, sys, railedu\n"
        "names = [m.name for m in pkgutil.iter_modules(railedu.__path__)\n"
        "         if m.name not in ('derive', 'widgets', '__main__')]\n"
        "assert {'track', 'vehicle', 'elements', 'solver', 'boef'} <= set(names)\n"
        "for name in names:\n"
        "    importlib.import_module('railedu.' + name)\n"
        "    assert 'sympy' not in sys.modules, f'railedu.{name} imports sympy'\n")


def test_the_brief_import_line_imports_no_sympy():
    run("import railedu, railedu.track, railedu.vehicle, railedu.elements, sys; "
        "assert 'sympy' not in sys.modules")


def test_a_solver_free_workflow_imports_no_sympy():
    run("import sys\n"
        "from railedu.presets import zakeri2020_track, zakeri2020_wagon\n"
        "from railedu.track import assemble_track, static_point_stiffness_N_per_m\n"
        "from railedu.vehicle import vehicle_model\n"
        "m = assemble_track(zakeri2020_track(n_sleepers=10))\n"
        "assert static_point_stiffness_N_per_m(m, 2.7) > 0\n"
        "assert vehicle_model(zakeri2020_wagon()).natural_frequencies_hz().size == 6\n"
        "assert 'sympy' not in sys.modules\n")


def test_a_static_solve_of_a_scenario_imports_no_sympy():
    run("import sys\n"
        "from railedu.scenario import load_scenario\n"
        "from railedu.solver import static_solve\n"
        "static_solve(load_scenario('scenarios/zakeri2020_100kmh.toml'))\n"
        "assert 'sympy' not in sys.modules\n")


def test_derive_does_import_sympy_and_import_times_are_printed():
    code = ("import time, sys\n"
            "t0 = time.perf_counter(); import railedu; t1 = time.perf_counter()\n"
            "import railedu.derive; t2 = time.perf_counter()\n"
            "assert 'sympy' in sys.modules\n"
            "print(f'{t1 - t0:.3f} {t2 - t1:.3f}')")
    t_railedu, t_derive = (float(v) for v in run(code).split())
    print(f"\nimport railedu: {t_railedu * 1e3:.0f} ms; then import railedu.derive: "
          f"{t_derive * 1e3:.0f} ms (sympy included)")
