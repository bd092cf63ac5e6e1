"""Scenario: track + vehicle + motion + contact + irregularity + sensors + solver settings.

A ``Scenario`` is built in Python or read from a TOML file (fields as in docs/scenario.md
and the design notes).  Every field is checked: an unknown key gets a "did you mean", a
bad value one message naming the field, the value, the unit and what is allowed.
"""
from __future__ import annotations

import difflib
import sys
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from railedu import presets as _presets
from railedu.contact import Contact, Irregularity, WheelFlat, validate_contact, validate_irregularity
from railedu.errors import InputError, require_positive
from railedu.motion import Motion, validate_motion
from railedu.track import Defect, Layer, Rail, Track, validate_track
from railedu.vehicle import MovingLoad, MovingMass, QuarterCar, vehicle_model


@dataclass(frozen=True)
class Sensor:
    """A virtual sensor: quantity (see railedu.system.SENSOR_QUANTITIES) at x [m]."""
    quantity: str
    x_m: float


@dataclass(frozen=True)
class SolverSettings:
    """dt_s [s]; Newmark gamma, beta; t_end_s [s] (None: until the last axle leaves the
    track); contact_tolerance_m [m] on the closure; max_iterations of the contact Newton;
    window_tolerance: truncation of S^-1 columns (0 = exact, full columns)."""
    dt_s: float = 1.0e-4
    gamma: float = 0.5
    beta: float = 0.25
    t_end_s: float | None = None
    contact_tolerance_m: float = 1e-12
    max_iterations: int = 50
    window_tolerance: float = 1e-13


@dataclass(frozen=True)
class Scenario:
    track: Track = field(default_factory=_presets.zakeri2020_track)
    vehicle: object = field(default_factory=_presets.zakeri2020_wagon)
    motion: Motion = field(default_factory=Motion)
    contact: Contact = field(default_factory=Contact)
    irregularity: Irregularity | None = None
    sensors: tuple = ()
    solver: SolverSettings = field(default_factory=SolverSettings)
    name: str = "scenario"


def validate_sensors(track: Track, sensors) -> None:
    """Each sensor: a known quantity, on the track, and on a sleeper for sleeper quantities."""
    from railedu.system import SENSOR_QUANTITIES
    L = track.length_m
    for i, s in enumerate(sensors):
        where = f"sensors[{i}]"
        if s.quantity not in SENSOR_QUANTITIES:
            raise InputError(f"{where}.quantity", s.quantity, "allowed: " + ", ".join(SENSOR_QUANTITIES))
        try:
            x = float(s.x_m)
        except (TypeError, ValueError):
            raise InputError(f"{where}.x_m", s.x_m, "must be a number", "m") from None
        if not 0.0 <= x <= L:
            raise InputError(f"{where}.x_m", x, f"lies off the track: allowed 0 to {L:.2f} m", "m")
        if SENSOR_QUANTITIES[s.quantity][0] == "sleeper":
            if track.foundation != "discrete" or track.ballast is None:
                raise InputError(f"{where}.quantity", s.quantity, "this track has no sleeper masses")
            a = track.sleeper_spacing_m
            k = int(round(x / a))
            if abs(k * a - x) > 0.25 * a:
                raise InputError(f"{where}.x_m", x, f"a sleeper sensor must sit on a sleeper (nearest at {k * a:.2f} m)", "m")


def validate_scenario(sc: Scenario) -> None:
    validate_track(sc.track)
    validate_sensors(sc.track, sc.sensors)
    vm = vehicle_model(sc.vehicle)
    validate_motion(sc.motion)
    validate_contact(sc.contact)
    if sc.irregularity is not None:
        validate_irregularity(sc.irregularity, vm.n_wheels)
    s = sc.solver
    require_positive("solver.dt_s", s.dt_s, "s")
    if s.dt_s > 0.01:
        raise InputError("solver.dt_s", s.dt_s, "must be at most 0.01 s (a track needs far smaller steps)", "s")
    if not (0.5 <= s.gamma <= 1.0):
        raise InputError("solver.newmark.gamma", s.gamma, "must lie in [0.5, 1] (unconditionally stable range)")
    if not (0.25 * (0.5 + s.gamma) ** 2 - 1e-12 <= s.beta <= 0.5):
        raise InputError("solver.newmark.beta", s.beta,
                         f"must lie in [(gamma + 1/2)^2 / 4, 1/2] = [{0.25 * (0.5 + s.gamma) ** 2:.4f}, 0.5]")
    if s.t_end_s is not None:
        require_positive("solver.t_end_s", s.t_end_s, "s")
    if sc.contact.law == "rigid" and s.gamma < 0.55:
        raise InputError("solver.newmark.gamma", s.gamma,
                         "rigid contact is a constraint and makes the undamped Newmark rule chatter: "
                         "use gamma >= 0.55 with beta = (gamma + 1/2)^2 / 4, e.g. "
                         "newmark = { gamma = 0.55, beta = 0.275625 }")
    require_positive("solver.contact_tolerance_m", s.contact_tolerance_m, "m")


# --------------------------------------------------------------------------- TOML

_TOP = {"name", "track", "vehicle", "motion", "contact", "irregularity", "solver", "sensors"}
_TRACK_KEYS = {"preset", "n_sleepers", "sleeper_spacing_m", "elements_per_bay", "foundation", "beam",
               "rail", "pad", "sleeper", "ballast", "subgrade", "modulus_N_per_m2", "damping_Ns_per_m2",
               "defects", "end_treatment", "pad_k_factors", "ballast_k_factors", "subgrade_k_factors"}
_RAIL_KEYS = {f.name for f in fields(Rail)}
_LAYER_KEYS = {"k_N_per_m", "c_Ns_per_m", "mass_kg"}
_DEFECT_KEYS = {f.name for f in fields(Defect)}
_MOTION_KEYS = {f.name for f in fields(Motion)}
_CONTACT_KEYS = {f.name for f in fields(Contact)}
_IRR_KEYS = {"kind", "wavelength_m", "amplitude_mm", "from_x_m", "to_x_m", "x_m", "z_mm", "wheel_flat"}
_FLAT_KEYS = {f.name for f in fields(WheelFlat)}
_SOLVER_KEYS = {"dt_s", "newmark", "t_end_s", "contact_tolerance_m", "max_iterations", "window_tolerance"}
_SENSOR_KEYS = {"quantity", "x_m"}


def _check_keys(table: dict, allowed: set, where: str) -> None:
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(key, sorted(allowed), n=1)
            hint = f'; did you mean "{close[0]}"?' if close else "; allowed: " + ", ".join(sorted(allowed))
            raise InputError(f"{where}.{key}" if where else key, table[key], "unknown key" + hint)


def _layer(table, where, current: Layer | None) -> Layer:
    _check_keys(table, _LAYER_KEYS - {"mass_kg"}, where)
    k = table.get("k_N_per_m", current.k_N_per_m if current else None)
    if k is None:
        raise InputError(f"{where}.k_N_per_m", None, "is required", "N/m")
    c = table.get("c_Ns_per_m", current.c_Ns_per_m if current else 0.0)
    return Layer(float(k), float(c))


def track_from_table(t: dict) -> Track:
    _check_keys(t, _TRACK_KEYS, "track")
    base = _presets.get_track(t["preset"]) if "preset" in t else Track()
    kw = {}
    for key in ("n_sleepers", "sleeper_spacing_m", "elements_per_bay", "foundation", "beam", "end_treatment"):
        if key in t:
            kw[key] = t[key]
    if "rail" in t:
        _check_keys(t["rail"], _RAIL_KEYS, "track.rail")
        kw["rail"] = replace(base.rail, **{k: float(v) for k, v in t["rail"].items()})
    if "pad" in t:
        kw["pad"] = _layer(t["pad"], "track.pad", base.pad)
    if "sleeper" in t:
        _check_keys(t["sleeper"], {"mass_kg"}, "track.sleeper")
        kw["sleeper_mass_kg"] = float(t["sleeper"]["mass_kg"])
    if "ballast" in t:
        b = dict(t["ballast"])
        _check_keys(b, _LAYER_KEYS, "track.ballast")
        if "mass_kg" in b:
            kw["ballast_mass_kg"] = float(b.pop("mass_kg"))
        kw["ballast"] = _layer(b, "track.ballast", base.ballast)
    if "subgrade" in t:
        kw["subgrade"] = _layer(t["subgrade"], "track.subgrade", base.subgrade)
    if t.get("foundation") == "winkler":
        kw.update(pad=None, sleeper_mass_kg=None, ballast=None, ballast_mass_kg=None, subgrade=None)
        if "modulus_N_per_m2" in t:
            kw["winkler_modulus_N_per_m2"] = float(t["modulus_N_per_m2"])
        if "damping_Ns_per_m2" in t:
            kw["winkler_damping_Ns_per_m2"] = float(t["damping_Ns_per_m2"])
    for key in ("pad_k_factors", "ballast_k_factors", "subgrade_k_factors"):
        if key in t:
            kw[key] = tuple(float(v) for v in t[key])
    defects = []
    for i, d in enumerate(t.get("defects", [])):
        _check_keys(d, _DEFECT_KEYS, f"track.defects[{i}]")
        if "kind" not in d:
            raise InputError(f"track.defects[{i}].kind", None, "is required")
        dd = dict(d)
        if dd.get("sleeper") == "all":
            dd["sleeper"] = None
        defects.append(Defect(**dd))
    if defects:
        kw["defects"] = tuple(base.defects) + tuple(defects)
    return replace(base, **kw)


_VEHICLE_CLASSES = {"moving_load": MovingLoad, "moving_mass": MovingMass, "quarter_car": QuarterCar}


def vehicle_from_table(v: dict):
    v = dict(v)
    preset = v.pop("preset", "zakeri2020_wagon")
    base = _presets.get_vehicle(preset)
    allowed = {f.name for f in fields(type(base))} | {"wheel_load_kN"}
    _check_keys(v, allowed, "vehicle")
    if "wheel_load_kN" in v:
        kn = v.pop("wheel_load_kN")
        if isinstance(base, MovingLoad):
            n = len(v.get("axles_m", base.axles_m))
            loads = kn if isinstance(kn, list) else [kn] * n
            v["wheel_load_N"] = tuple(float(x) * 1e3 for x in loads)
        elif isinstance(base, MovingMass):
            v["wheel_load_N"] = float(kn) * 1e3
        else:
            raise InputError("vehicle.wheel_load_kN", kn, f"applies to moving_load and moving_mass; "
                             f"for {preset} change the masses (e.g. carbody_mass_kg)")
    if "axles_m" in v:
        v["axles_m"] = tuple(float(x) for x in v["axles_m"])
        if isinstance(base, MovingLoad) and "wheel_load_N" not in v and len(base.wheel_load_N) != len(v["axles_m"]):
            v["wheel_load_N"] = (base.wheel_load_N[0],) * len(v["axles_m"])
    return replace(base, **v)


def motion_from_table(m: dict) -> Motion:
    _check_keys(m, _MOTION_KEYS, "motion")
    m = dict(m)
    for key in ("table_x_m", "table_speed_kmh"):
        if key in m:
            m[key] = tuple(float(x) for x in m[key])
    if m.get("profile", "constant") != "constant" and "speed_kmh" not in m:
        m["speed_kmh"] = None
    return Motion(**m)


def irregularity_from_table(t: dict) -> Irregularity:
    _check_keys(t, _IRR_KEYS, "irregularity")
    t = dict(t)
    flats = t.pop("wheel_flat", [])
    if isinstance(flats, dict):
        flats = [flats]
    wf = []
    for i, f in enumerate(flats):
        _check_keys(f, _FLAT_KEYS, f"irregularity.wheel_flat[{i}]")
        wf.append(WheelFlat(**f))
    kind = t.pop("kind", "none")
    for key in ("x_m", "z_mm"):
        if key in t:
            t[key] = tuple(float(x) for x in t[key])
    return Irregularity(kind=kind, wheel_flats=tuple(wf), **t)


def solver_from_table(s: dict) -> SolverSettings:
    _check_keys(s, _SOLVER_KEYS, "solver")
    s = dict(s)
    nm = s.pop("newmark", {})
    _check_keys(nm, {"gamma", "beta"}, "solver.newmark")
    return SolverSettings(**s, **nm)


def scenario_from_dict(d: dict, name: str = "scenario") -> Scenario:
    _check_keys(d, _TOP, "")
    sensors = []
    for i, s in enumerate(d.get("sensors", [])):
        _check_keys(s, _SENSOR_KEYS, f"sensors[{i}]")
        for key in _SENSOR_KEYS:
            if key not in s:
                raise InputError(f"sensors[{i}].{key}", None, "is required")
        sensors.append(Sensor(s["quantity"], float(s["x_m"])))
    sc = Scenario(
        track=track_from_table(d.get("track", {"preset": "zakeri2020"})),
        vehicle=vehicle_from_table(d.get("vehicle", {})),
        motion=motion_from_table(d.get("motion", {})),
        contact=Contact(**_checked(d.get("contact", {}), _CONTACT_KEYS, "contact")),
        irregularity=irregularity_from_table(d["irregularity"]) if "irregularity" in d else None,
        sensors=tuple(sensors),
        solver=solver_from_table(d.get("solver", {})),
        name=d.get("name", name),
    )
    try:
        validate_scenario(sc)
    except TypeError as exc:  # a value of the wrong type deep inside
        raise InputError("scenario", name, f"a value has the wrong type ({exc})") from None
    return sc


def _checked(t: dict, allowed: set, where: str) -> dict:
    _check_keys(t, allowed, where)
    return t


def load_scenario(path) -> Scenario:
    """Read and validate a scenario TOML file."""
    p = Path(path)
    if not p.is_file():
        raise InputError("SCENARIO", str(path), "no such file")
    try:
        d = tomllib.loads(p.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise InputError("SCENARIO", str(path), f"is not valid TOML ({exc})") from None
    return scenario_from_dict(d, name=p.stem)
