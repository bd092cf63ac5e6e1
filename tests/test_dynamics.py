"""Moving loads and the coupled vehicle-track system in time: closed forms, convergence, seeds."""
from dataclasses import replace

import numpy as np
import pytest

from railedu import boef, presets
from railedu.contact import Contact, Irregularity, WheelFlat, hertz_static_closure_m
from railedu.motion import Motion
from railedu.scenario import Scenario, Sensor, SolverSettings
from railedu.solver import simulate, static_solve
from railedu.track import Defect
from railedu.vehicle import MovingLoad

X30 = 17.4  # m, the 30th sleeper


@pytest.mark.parametrize("fraction", [0.1, 0.4, 0.7])
def test_moving_load_on_winkler_matches_steady_state_closed_form(fraction):
    """Peak deflection of a constant load moving on a damped Winkler beam (Fryba's steady state).

    Issue 2 asks for 2 % up to 0.7 of the critical speed.  Damping 10 % of critical
    (c = 0.2 sqrt(k m)) lets the start-up transient decay before the sensors at 60 and
    90 m; 4 elements per bay and a time step of a quarter element crossing resolve the
    moving bowl.
    """
    tr = presets.winkler_teaching_track(n_sleepers=201, elements_per_bay=4)
    k, m, EI = tr.winkler_modulus_N_per_m2, tr.rail.mass_kg_per_m, tr.rail.EI_Nm2
    c = 0.1 * 2 * np.sqrt(k * m)
    tr = replace(tr, winkler_damping_Ns_per_m2=c)
    v = fraction * boef.critical_speed_ms(EI, m, k)
    dt = min(2e-4, 0.15 / v / 4)
    sc = Scenario(track=tr, vehicle=MovingLoad((1e5,), (0.0,)), motion=Motion(speed_kmh=v * 3.6, start_x_m=5.0),
                  sensors=(Sensor("rail_deflection_mm", 60.0), Sensor("rail_deflection_mm", 90.0)),
                  solver=SolverSettings(dt_s=dt, t_end_s=(tr.length_m - 10) / v))
    res = simulate(sc)
    peak_mm = boef.moving_load_peak(1e5, v, EI, m, k, c).deflection_m * 1e3
    for name in res.channels:
        assert res.channel(name).max() == pytest.approx(peak_mm, rel=0.02)


def _wagon_scenario(track=None, speed_kmh=100.0, sensors=(Sensor("rail_deflection_mm", X30),), **solver):
    """The zakeri2020 wagon from the first wheel on the track until the last has passed sleeper 40."""
    track = track or presets.zakeri2020_track()
    v = speed_kmh / 3.6
    t_end = (track.sleeper_x_m(40) + 19.5) / v
    return Scenario(track=track, vehicle=presets.zakeri2020_wagon(), motion=Motion(speed_kmh=speed_kmh, start_x_m=0.0),
                    sensors=sensors, solver=SolverSettings(t_end_s=t_end, **solver))


def test_wagon_static_start_carries_the_weight():
    """At t = 0 the contact forces equal the static wheel loads: 79.8 t g / 8 per wheel on one rail,
    and the Hertz closure is (P / C_H)^(2/3) (002 Table 1: C_H = 1e11 N/m^1.5)."""
    st = static_solve(_wagon_scenario())
    P = 79800 * 9.81 / 8
    assert st.contact_force_N == pytest.approx(np.full(4, P), rel=1e-9)
    assert hertz_static_closure_m(P, 1e11) == pytest.approx((P / 1e11) ** (2 / 3))


def test_unsupported_ratio_reported_beside_seed_and_static():
    """Issue 2: ratio of max rail deflection over an unsupported 30th sleeper to the fully supported
    track at 100 km/h, beside 002 Table 2's 1.13 and the static ratio.

    At 100 km/h the train runs at 8 % of the critical speed, so the passage is quasi-static:
    the dynamic ratio must lie within 5 % of the static one (not of 002's 1.13: a
    consistent model differs from the paper, see docs/validation.md).
    """
    full = simulate(_wagon_scenario())
    uns_track = replace(presets.zakeri2020_track(), defects=(Defect("unsupported_sleeper", sleeper=30),))
    uns = simulate(_wagon_scenario(uns_track))
    ratio = uns.max_rail_deflection_m[29] / full.max_rail_deflection_m[29]
    st_full = static_solve(replace(_wagon_scenario(), motion=Motion(speed_kmh=100, start_x_m=X30)))
    st_uns = static_solve(replace(_wagon_scenario(uns_track), motion=Motion(speed_kmh=100, start_x_m=X30)))
    i = np.argmin(abs(st_full.node_x_m - X30))
    static_ratio = st_uns.rail_deflection_m[i] / st_full.rail_deflection_m[i]
    print(f"unsupported / fully supported at sleeper 30: dynamic {ratio:.3f}, static {static_ratio:.3f}, 002 Table 2: 1.13")
    assert ratio > 1.13
    assert ratio == pytest.approx(static_ratio, rel=0.05)


def test_deflection_falls_as_pad_stiffness_rises():
    """002 Table 4: max rail deflection over sleeper 30 falls as k_p rises from 0.6e8 to 2.4e8 N/m."""
    maxima = []
    for kp in (0.6e8, 1.2e8, 1.8e8, 2.4e8):
        tr = presets.zakeri2020_track(pad=presets.Layer(kp, 2.48e4))
        maxima.append(simulate(_wagon_scenario(tr)).max_rail_deflection_m[29])
    assert np.all(np.diff(maxima) < 0), maxima


def test_time_step_convergence_second_order():
    """Newmark (average acceleration) is second order: halving dt divides the change by ~4.

    Quantity: peak rail deflection over sleeper 30 on dt = 3.2e-4, 1.6e-4, 0.8e-4 s (the
    largest still resolves the 222 Hz sleeper bounce with 14 steps); the observed order must
    lie between 1.5 and 5 (2 in theory; the peak's position on the time grid adds noise).
    """
    vals = []
    for dt in (3.2e-4, 1.6e-4, 0.8e-4):
        res = simulate(_wagon_scenario(sensors=(Sensor("rail_deflection_mm", X30),), dt_s=dt))
        vals.append(res.channel(res.channels[0]).max())
    d1, d2 = abs(vals[1] - vals[0]), abs(vals[2] - vals[1])
    assert d2 < d1
    order = np.log2(d1 / d2)
    assert 1.5 < order < 5.0, (vals, order)
    assert d2 < 1e-3 * vals[2]          # at dt = 1e-4 s the peak has converged to 0.1 %


def test_mesh_convergence_of_coupled_deflection():
    """Elements per bay 1, 2, 4: the peak deflection over sleeper 30 converges (changes shrink)."""
    vals = []
    for epb in (1, 2, 4):
        tr = presets.zakeri2020_track(elements_per_bay=epb)
        res = simulate(_wagon_scenario(tr))
        vals.append(res.channel(res.channels[0]).max())
    assert abs(vals[2] - vals[1]) < abs(vals[1] - vals[0])
    assert abs(vals[2] - vals[1]) < 0.005 * vals[2]


def test_windowed_inverse_equals_exact_columns():
    """Truncating the columns of S^-1 to |entry| > 1e-13 max changes nothing visible (1e-9 relative)."""
    a = simulate(_wagon_scenario())
    b = simulate(_wagon_scenario(window_tolerance=0.0))
    assert b.window > a.window
    np.testing.assert_allclose(a.sensor_displacement_m, b.sensor_displacement_m, rtol=0, atol=1e-9 * 1e-3)
    np.testing.assert_allclose(a.contact_force_N, b.contact_force_N, rtol=1e-9, atol=1e-3)


def test_ends_do_not_disturb_the_middle():
    """The vehicle enters and leaves the model without a transient (static start, end impedance,
    wheels beyond the ends loading it through the continuing track): the envelope is uniform
    within 1 % from end to end (the first and last sleeper see the massless track beyond), and
    the middle third equals that of a track twice as long within 0.05 %."""
    res = simulate(replace(_wagon_scenario(), solver=SolverSettings()))
    env = res.max_rail_deflection_m
    assert np.max(np.abs(env / env[29] - 1)) < 0.01
    long = simulate(Scenario(track=presets.zakeri2020_track(n_sleepers=120), vehicle=presets.zakeri2020_wagon(),
                             motion=Motion(speed_kmh=100, start_x_m=0.0)))
    mid = long.max_rail_deflection_m[50:70]
    assert np.max(np.abs(env[20:40] / mid.mean() - 1)) < 5e-4
    on = res.on_track()
    P = 79800 * 9.81 / 8
    assert np.all(np.abs(res.contact_force_N[on] / P - 1) < 0.05)


def test_loss_of_contact_on_a_large_irregularity():
    """A 1.5 mm, 1 m sine at 150 km/h lifts the wheels: F = 0 at some steps, never negative."""
    irr = Irregularity(kind="sine", wavelength_m=1.0, amplitude_mm=1.5, from_x_m=10.0, to_x_m=20.0)
    sc = replace(_wagon_scenario(speed_kmh=150.0, dt_s=5e-5), irregularity=irr)
    res = simulate(sc)
    assert res.loss_of_contact
    assert res.contact_force_N.min() == 0.0
    assert not res.summary()["loss_of_contact"] is False


def test_wheel_flat_impacts_repeat_once_per_revolution():
    """A 1 mm flat on wheel 1 hits the rail every 2 pi R = 2.89 m (R = 0.46 m)."""
    flat = WheelFlat(wheel=1, depth_mm=1.0, length_mm=50.0, phase_m=1.0)
    sc = replace(_wagon_scenario(speed_kmh=50.0, dt_s=5e-5), irregularity=Irregularity(wheel_flats=(flat,)))
    res = simulate(sc)
    f = res.contact_force_N[0]
    x = res.wheel_x_m[0]
    P = 79800 * 9.81 / 8
    hits = x[1:][(f[1:] < 0.2 * P) & (f[:-1] >= 0.2 * P)]   # unloading as the flat arrives
    circumference = 2 * np.pi * 0.46
    gaps = np.diff(hits)
    gaps = gaps[gaps > 0.5]
    assert len(gaps) >= 3
    assert np.allclose(gaps, circumference, atol=0.02)
    assert f.max() > 1.5 * P                        # the impact after the flat


def test_direction_minus_x_mirrors_the_envelope():
    """Running -x over a track whose defect is mirrored gives the mirrored envelope (to 1e-6 mm)."""
    tr = presets.zakeri2020_track(defects=(Defect("unsupported_sleeper", sleeper=20),))
    tr_m = presets.zakeri2020_track(defects=(Defect("unsupported_sleeper", sleeper=41),))
    a = simulate(Scenario(track=tr, vehicle=presets.zakeri2020_wagon(), motion=Motion(speed_kmh=100, start_x_m=0.0)))
    b = simulate(Scenario(track=tr_m, vehicle=presets.zakeri2020_wagon(),
                          motion=Motion(speed_kmh=100, start_x_m=tr.length_m, direction="-x")))
    np.testing.assert_allclose(a.max_rail_deflection_m, b.max_rail_deflection_m[::-1], atol=1e-9)


def test_partially_supported_sleeper_lies_between_full_and_unsupported():
    """002 Table 3 ordering: fully supported < partially supported (gap closes) < unsupported.
    A gap far larger than any deflection behaves as no support at all (to 1e-9 m)."""
    env = {}
    for name, defects in [("full", ()), ("partial", (Defect("unsupported_sleeper", sleeper=30, gap_mm=0.3),)),
                          ("uns", (Defect("unsupported_sleeper", sleeper=30),)),
                          ("huge_gap", (Defect("unsupported_sleeper", sleeper=30, gap_mm=50.0),))]:
        env[name] = simulate(_wagon_scenario(presets.zakeri2020_track(defects=defects))).max_rail_deflection_m[29]
    assert env["full"] < env["partial"] < env["uns"]
    assert env["huge_gap"] == pytest.approx(env["uns"], abs=1e-9)


def test_rigid_contact_needs_numerical_damping_and_then_agrees():
    """Rigid law (a constraint, solved as a penalty 1e6 times stiffer than the track): with the
    undamped Newmark rule it chatters, so gamma = 0.5 is refused; with gamma = 0.55 the wheel
    follows the rail and the deflection agrees with Hertz and linear contact (1 %: the contact
    compliance is 0.1 mm against 0.9 mm of track deflection, and it does not change the load)."""
    from railedu.errors import InputError
    sc = replace(_wagon_scenario(), contact=Contact(law="rigid"))
    with pytest.raises(InputError, match="gamma"):
        simulate(sc)
    damped = replace(sc.solver, gamma=0.55, beta=0.275625)
    res = simulate(replace(sc, solver=damped))
    assert res.contact_force_N.min() > 0
    lin = simulate(replace(_wagon_scenario(), contact=Contact(law="linear")))
    hz = simulate(_wagon_scenario())
    # the three laws change the rail deflection only through the small contact compliance
    a, b, c = (r.max_rail_deflection_m[29] for r in (res, lin, hz))
    assert a == pytest.approx(c, rel=0.01) and b == pytest.approx(c, rel=0.01)
