"""Run a scenario: static equilibrium, then Newmark time integration of the coupled system.

    result = simulate(scenario)          # time histories, envelopes, contact forces
    state = static_solve(scenario)       # static equilibrium at the start position

The run starts from the static equilibrium of vehicle and track under gravity at t = 0
(so no start-up transient), then integrates with railedu.newmark.  Wheels off the
modelled rail ride on an equivalent spring equal to the track's own static point
stiffness at that end, so a wheel's static deflection is continuous where it enters or
leaves the model (see docs/conventions.md).
"""
from __future__ import annotations

import time
import warnings

import numpy as np

from railedu.errors import InputError, RailEduWarning, SolverError
from railedu.motion import kinematics, time_to_travel_s
from railedu.newmark import run_newmark
from railedu.result import Result, StaticResult
from railedu.scenario import Scenario, validate_scenario
from railedu.static import static_equilibrium
from railedu.system import build_system
from railedu.track import assemble_track, equivalent_winkler_modulus_N_per_m2
from railedu.vehicle import vehicle_model


#: Damping of a closing ballast gap builds up over the first 10 micrometres of contact, so
#: the gap force stays continuous (a Hunt-Crossley-like regularisation; see newmark._force).
GAP_SMOOTHING_M = 1e-5


def _chunks(n_steps: int, k: int):
    """Split steps 0..n into k consecutive spans sharing their end points."""
    edges = np.unique(np.linspace(0, n_steps, k + 1).astype(int))
    return list(zip(edges[:-1], edges[1:])) if n_steps > 0 else [(0, 0)]


def default_duration_s(sc: Scenario, vm) -> float:
    """Time [s] until the last axle has left the modelled track (or reached its far end)."""
    L = sc.track.length_m
    m = sc.motion
    last_offset = float(vm.axle_offsets_m.max())
    if m.direction == "+x":
        distance = L - (m.start_x_m - last_offset)
        first_reaches = 0.0 - m.start_x_m
    else:
        distance = (m.start_x_m + last_offset) - 0.0
        first_reaches = m.start_x_m - L
    if distance <= 0:
        raise InputError("motion.start_x_m", m.start_x_m,
                         f"the vehicle is already past the track (0 to {L:.2f} m) for direction {m.direction}", "m")
    if first_reaches > 0 and first_reaches > distance:
        raise InputError("motion.start_x_m", m.start_x_m, "the vehicle never reaches the track", "m")
    return time_to_travel_s(m, distance)


def critical_speed_ms(track) -> float:
    """c_cr = (4 k EI / m^2)^(1/4) [m/s] of the equivalent Winkler beam (m: rail + sleeper per metre)."""
    k = equivalent_winkler_modulus_N_per_m2(track)
    m = track.rail.mass_kg_per_m
    if track.foundation == "discrete" and track.sleeper_mass_kg:
        m += track.sleeper_mass_kg / track.sleeper_spacing_m
    return (4 * k * track.rail.EI_Nm2 / m**2) ** 0.25


def _warnings(sc: Scenario, vm, max_speed_ms: float) -> None:
    dt = sc.solver.dt_s
    tr = sc.track
    c_cr = critical_speed_ms(tr)
    if max_speed_ms >= c_cr:
        warnings.warn(f"speed {max_speed_ms * 3.6:.0f} km/h is above the track's critical speed "
                      f"{c_cr * 3.6:.0f} km/h: deflections grow without the damping that bounds them; "
                      "lower motion.speed_kmh or stiffen the track", RailEduWarning, stacklevel=3)
    if tr.foundation == "discrete" and tr.sleeper_mass_kg:
        kb = tr.ballast.k_N_per_m if tr.ballast else 0.0
        w = np.sqrt((tr.pad.k_N_per_m + kb) / tr.sleeper_mass_kg)
        if w * dt > 0.5:
            warnings.warn(f"solver.dt_s = {dt:g} s resolves the sleeper bounce ({w / 2 / np.pi:.0f} Hz) "
                          f"with only {2 * np.pi / (w * dt):.0f} steps per period: the period error "
                          f"exceeds 2 %; use dt_s <= {0.5 / w:.1e} s", RailEduWarning, stacklevel=3)
    rough = sc.irregularity is not None and (sc.irregularity.kind != "none" or sc.irregularity.wheel_flats)
    if rough and vm.n_dof:
        from railedu.contact import hertz_linear_stiffness_N_per_m
        kH = hertz_linear_stiffness_N_per_m(np.mean(vm.static_wheel_load_N), sc.contact.C_H_N_per_m1_5)
        # P1-type resonance: wheel and the rail mass of one bay on the contact spring
        m_w = min(vm.M[d, d] for d in vm.wheel_dof)
        m_r = tr.rail.mass_kg_per_m * tr.sleeper_spacing_m
        w = np.sqrt(kH * (1.0 / m_w + 1.0 / m_r))
        if w * dt > 1.0:
            warnings.warn(f"solver.dt_s = {dt:g} s does not resolve the wheel-on-contact-spring "
                          f"frequency {w / 2 / np.pi:.0f} Hz excited by the irregularity: impact "
                          f"forces will be wrong; use dt_s <= {1.0 / w:.1e} s", RailEduWarning, stacklevel=3)


def prepare(sc: Scenario, n_steps: int | None = None):
    """Validate, assemble and build the System; returns (system, kinematics, n_steps)."""
    validate_scenario(sc)
    tm = assemble_track(sc.track)
    vm = vehicle_model(sc.vehicle)
    dt = sc.solver.dt_s
    if n_steps is None:
        t_end = sc.solver.t_end_s if sc.solver.t_end_s is not None else default_duration_s(sc, vm)
        n_steps = int(np.ceil(t_end / dt - 1e-9))
    t = np.arange(n_steps + 1) * dt
    kin = kinematics(sc.motion, t)
    _warnings(sc, vm, float(kin.speed_ms.max()))
    system = build_system(tm, vm, sc.contact, kin, sc.motion.sign, sc.irregularity, sc.sensors,
                          dt, sc.solver.gamma, sc.solver.beta, sc.solver.window_tolerance)
    return system, kin, n_steps


def quasi_static_start(system, st, dt: float, n_steps: int):
    """Initial u, v, a of track and vehicle: the static state, moving with the vehicle.

    A vehicle that is already running carries its deflection bowl along: u(x - v t) has
    the velocity -v du/dx, not zero.  Starting at rest would launch a transient (waves of
    several m/s^2 ahead of the wheels).  The static states at steps 0, 1, 2 (the vehicle
    moved on by v dt, 2 v dt) give v0 = (-3 u0 + 4 u1 - u2) / (2 dt) and
    a0 = (u0 - 2 u1 + u2) / dt^2 (second-order differences): the quasi-static motion at
    t = 0, from which only the dynamic part of the response has to grow.
    """
    n_t, n_v = system.track_model.n_dof, system.vehicle_model.n_dof
    if n_steps < 2:
        return st.u_t.copy(), np.zeros(n_t), np.zeros(n_t), st.u_v.copy(), np.zeros(n_v), np.zeros(n_v)
    s1 = static_equilibrium(system, 1)
    s2 = static_equilibrium(system, 2)
    out = []
    for u0, u1, u2 in ((st.u_t, s1.u_t, s2.u_t), (st.u_v, s1.u_v, s2.u_v)):
        out += [u0.copy(), (-3 * u0 + 4 * u1 - u2) / (2 * dt), (u0 - 2 * u1 + u2) / dt**2]
    return tuple(out)


def static_solve(sc: Scenario) -> StaticResult:
    """Static equilibrium with the vehicle at its start position (t = 0)."""
    validate_scenario(sc)
    system, kin, _ = prepare(sc, n_steps=0)
    st = static_equilibrium(system, 0)
    return StaticResult.from_state(sc, system, st)


def simulate(sc: Scenario, progress=None) -> Result:
    """Time integration of the scenario; see the module docstring.

    progress: optional callable(fraction) called in chunks (the CLI's progress bar).
    """
    t0 = time.perf_counter()
    system, kin, n_steps = prepare(sc)
    st = static_equilibrium(system, 0)
    tm, vm = system.track_model, system.vehicle_model
    n_v, n_w = vm.n_dof, vm.n_wheels
    n_g = len(tm.gap_top_dof)
    n_s = len(system.sensors.names)
    u_t, v_t, a_t, u_v, v_v, a_v = quasi_static_start(system, st, sc.solver.dt_s, n_steps)
    n_out = n_steps + 1
    sens_u = np.zeros((n_s, n_out))
    sens_v = np.zeros((n_s, n_out))
    sens_a = np.zeros((n_s, n_out))
    force = np.zeros((n_w, n_out))
    force[:, 0] = st.contact_force_N
    gapf = np.zeros((n_g, n_out))
    gapf[:, 0] = st.gap_force_N
    veh = np.zeros((n_v, n_out))
    env_dofs = tm.rail_w_dof[tm.sleeper_node]
    env_max = np.full(len(env_dofs), -np.inf)
    env_min = np.full(len(env_dofs), np.inf)
    iters = np.zeros(n_out, dtype=np.int64)
    s = sc.solver
    chunks = [(0, n_steps)] if progress is None else _chunks(n_steps, 20)
    loop_s = 0.0
    for n0, n1 in chunks:
        span = slice(n0, n1 + 1)
        t_loop = time.perf_counter()
        status, step, _ = run_newmark(
            s.dt_s, s.beta, s.gamma, s.contact_tolerance_m, s.max_iterations,
            system.S_band, system.bandwidth, system.indptr, system.indices, system.kdata, system.cdata,
            system.Zw, system.W,
            u_t, v_t, a_t,
            tm.gap_top_dof, tm.gap_bottom_dof, tm.gap_k, tm.gap_c, tm.gap_m, system.gap_cols, GAP_SMOOTHING_M,
            vm.K, vm.C, system.Sv_inv, vm.gravity_N, vm.pitch_per_acceleration, u_v, v_v, a_v,
            vm.wheel_dof, vm.prescribed_load_N, system.wheel_dofs[span], system.wheel_N[span],
            system.wheel_h[span], system.offset[span], system.law, system.C_H, system.k_lin,
            kin.acceleration_ms2[span],
            system.sensors.dofs, system.sensors.N, sens_u[:, span], sens_v[:, span], sens_a[:, span],
            force[:, span], gapf[:, span], veh[:, span], env_dofs, env_max, env_min, iters[span])
        loop_s += time.perf_counter() - t_loop
        step += n0
        if progress is not None:
            progress(n1 / max(n_steps, 1))
        if status:
            break
    wall = time.perf_counter() - t0
    t_fail = step * s.dt_s
    if status == 1:
        raise SolverError(f"the solution became non-finite or diverged at step {step} (t = {t_fail:.4f} s, "
                          f"first axle at x = {kin.x_m[step]:.2f} m); reduce solver.dt_s or check stiffness values")
    if status == 2:
        raise SolverError(f"the contact iteration did not converge at step {step} (t = {t_fail:.4f} s, "
                          f"first axle at x = {kin.x_m[step]:.2f} m) within {s.max_iterations} iterations; "
                          "reduce solver.dt_s or loosen solver.contact_tolerance_m")
    if not np.all(np.isfinite(u_t)):
        bad = int(np.flatnonzero(~np.isfinite(u_t))[0])
        raise SolverError(f"track DOF {bad} is non-finite at the end of the run (t = {n_steps * s.dt_s:.4f} s)")
    return Result(scenario=sc, time_s=kin.time_s, first_axle_x_m=kin.x_m, speed_ms=kin.speed_ms,
                  acceleration_ms2=kin.acceleration_ms2,
                  wheel_x_m=system.x_wheel.T.copy(), channels=system.sensors.names,
                  sensor_quantities=system.sensors.quantities, sensor_x_m=system.sensors.x_m,
                  sensor_displacement_m=sens_u, sensor_velocity_ms=sens_v, sensor_acceleration_ms2=sens_a,
                  contact_force_N=force, gap_force_N=gapf, gap_sleepers=tm.gap_sleeper.copy(),
                  vehicle_dof_names=vm.dof_names, vehicle_dof=veh,
                  sleeper_x_m=tm.node_x_m[tm.sleeper_node],
                  max_rail_deflection_m=env_max, min_rail_deflection_m=env_min,
                  contact_iterations=iters, n_dof=system.n_dof, n_steps=n_steps, wall_s=wall, loop_s=loop_s,
                  window=system.W, bandwidth=system.bandwidth)
