"""railedu: railway vehicle-track interaction for teaching.

Conventions (see docs/conventions.md): SI units inside the library, z vertical and
downward positive, x along the track with x = 0 at sleeper 1 and sleeper k (1-based)
at x = (k - 1) * spacing, contact compression positive, one rail modelled.

The package imports no sympy: the symbolic derivations live in ``railedu.derive``
and are imported only on request.  The names below are loaded on first use, so
``import railedu`` stays quick.
"""
from railedu.errors import InputError, RailEduWarning, SolverError

__version__ = "0.1.0"

_LAZY = {
    "simulate": "railedu.solver", "static_solve": "railedu.solver",
    "Scenario": "railedu.scenario", "Sensor": "railedu.scenario", "SolverSettings": "railedu.scenario",
    "load_scenario": "railedu.scenario", "scenario_from_dict": "railedu.scenario",
    "Track": "railedu.track", "Layer": "railedu.track", "Rail": "railedu.track", "Defect": "railedu.track",
    "Motion": "railedu.motion", "Contact": "railedu.contact", "Irregularity": "railedu.contact",
    "WheelFlat": "railedu.contact", "MovingLoad": "railedu.vehicle", "MovingMass": "railedu.vehicle",
    "QuarterCar": "railedu.vehicle", "RailVehicle": "railedu.vehicle",
    "Recording": "railedu.recording", "read_recording": "railedu.recording",
    "write_recording": "railedu.recording", "get_track": "railedu.presets", "get_vehicle": "railedu.presets",
}

__all__ = ["InputError", "SolverError", "RailEduWarning", "__version__", *_LAZY]


def __getattr__(name):
    if name in _LAZY:
        import importlib
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'railedu' has no attribute {name!r}")
