"""Vehicle equations from Lagrange's equations equal railedu.vehicle's matrices, for the
presets and for random parameters; the physics of rigid motions and static loads."""
from dataclasses import replace

import numpy as np
import pytest

sp = pytest.importorskip("sympy", reason="sympy missing: derivations NOT tested")

from railedu.derive import (numeric_matrices, static_wheel_loads, vehicle_equations,
                            vehicle_modes)
from railedu.derive.vehicle_eom import (L_c, L_t, M_c, M_t, M_w, g, rail_vehicle_equations, s,
                                        wheel_arms)
from railedu.presets import field_locomotive, zakeri2020_quarter_car, zakeri2020_wagon
from railedu.vehicle import GRAVITY_MS2, QuarterCar, RailVehicle, vehicle_model

PRESETS = [("quarter_car", zakeri2020_quarter_car), ("zakeri2020_wagon", zakeri2020_wagon),
           ("field_locomotive", field_locomotive)]


def assert_same(derived, vm):
    assert derived.dof_names == vm.dof_names
    for a, b in ((derived.M, vm.M), (derived.C, vm.C), (derived.K, vm.K),
                 (derived.gravity_N, vm.gravity_N)):
        # the same sums of products in another order: rounding only
        assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b))


@pytest.mark.parametrize("name, preset", PRESETS)
def test_derived_matrices_equal_vehicle_model_for_the_presets(name, preset):
    assert_same(numeric_matrices(vehicle_equations(name), preset()), vehicle_model(preset()))


def random_rail_vehicle(rng, axles):
    spacing = rng.uniform(1.5, 3.0)
    return RailVehicle(
        carbody_mass_kg=rng.uniform(2e4, 8e4), carbody_pitch_inertia_kg_m2=rng.uniform(5e5, 3e6),
        bogie_mass_kg=rng.uniform(3e3, 15e3), bogie_pitch_inertia_kg_m2=rng.uniform(2e3, 2e4),
        wheel_mass_kg=rng.uniform(1e3, 3e3), primary_k_N_per_m=rng.uniform(1e6, 1e7),
        primary_c_Ns_per_m=rng.uniform(1e4, 3e5), secondary_k_N_per_m=rng.uniform(3e5, 5e6),
        secondary_c_Ns_per_m=rng.uniform(1e4, 3e5), bogie_centres_m=rng.uniform(8, 20),
        axle_spacing_m=spacing, axles_per_bogie=axles, share_on_rail=rng.uniform(0.3, 1.0))


@pytest.mark.parametrize("axles", [2, 3, 4])
def test_derived_matrices_equal_vehicle_model_for_random_parameters(axles):
    rng = np.random.default_rng(100 + axles)
    eq = rail_vehicle_equations(axles)
    for _ in range(10):
        v = random_rail_vehicle(rng, axles)
        assert_same(numeric_matrices(eq, v), vehicle_model(v))


def test_one_axle_per_bogie_is_refused_by_the_numeric_model_but_derivable():
    # one wheel under the bogie centre leaves the bogie pitch unrestrained: vehicle_model
    # refuses it; the derivation shows why (the bogie pitch row of K is zero)
    from railedu.errors import InputError
    with pytest.raises(InputError):
        vehicle_model(random_rail_vehicle(np.random.default_rng(1), 1))
    eq = rail_vehicle_equations(1)
    pitch_row = eq.dof_names.index("phi_t1")
    assert eq.K.row(pitch_row) == sp.zeros(1, len(eq.dof_names))


def test_quarter_car_for_random_parameters():
    rng = np.random.default_rng(5)
    eq = vehicle_equations("quarter_car")
    for _ in range(10):
        v = QuarterCar(rng.uniform(2e3, 1e4), rng.uniform(500, 2e3), rng.uniform(1e5, 1e6),
                       rng.uniform(1e3, 1e5))
        assert_same(numeric_matrices(eq, v), vehicle_model(v))


@pytest.mark.parametrize("name, preset", PRESETS[1:])
@pytest.mark.parametrize("wheels_fixed", [True, False])
def test_natural_frequencies_from_the_derivation_equal_vehicle_model(name, preset, wheels_fixed):
    for primary_factor in (1.0, 0.5, 2.0):
        v = replace(preset(), primary_k_N_per_m=preset().primary_k_N_per_m * primary_factor)
        f_derived = vehicle_modes(vehicle_equations(name), v, wheels_fixed).frequencies_hz
        f_numeric = vehicle_model(v).natural_frequencies_hz(wheels_fixed)
        # same matrices, eigh on each: agree to rounding, 1e-10 relative; with the wheels free
        # the two rigid modes (0 Hz) come out as sqrt(rounding) ~ 1e-8 f_max, hence atol
        np.testing.assert_allclose(f_derived, f_numeric, rtol=1e-10, atol=1e-6 * f_numeric.max())


@pytest.mark.parametrize("axles", [2, 3])
def test_rigid_bounce_and_rigid_pitch_store_no_spring_energy(axles):
    # a whole vehicle moved down by 1 m, or pitched by 1 rad about the car body centre
    # (every point at x ahead moving by x phi), must not stretch a spring: K r = 0.
    # This checks every lever arm and its sign (phi positive nose-down).
    eq = rail_vehicle_equations(axles)
    n = len(eq.dof_names)
    bounce = sp.Matrix([1 if not name.startswith("phi") else 0 for name in eq.dof_names])
    pitch = sp.zeros(n, 1)
    pitch[1] = 1
    for i, a in enumerate((L_c, -L_c)):
        pitch[2 + 2 * i], pitch[3 + 2 * i] = a, 1
        for j, b in enumerate(wheel_arms(axles)):
            pitch[6 + i * axles + j] = a + b * L_t
    assert sp.expand(eq.K * bounce) == sp.zeros(n, 1)
    assert sp.expand(eq.K * pitch) == sp.zeros(n, 1)
    assert eq.M.is_diagonal() and eq.K == eq.K.T and eq.C == eq.C.T


@pytest.mark.parametrize("axles", [2, 3])
def test_static_wheel_loads_add_up_to_the_weight_on_the_rail(axles):
    eq = rail_vehicle_equations(axles)
    R = static_wheel_loads(eq)
    weight = s * g * (M_c + 2 * M_t + 2 * axles * M_w)
    assert sp.simplify(sum(R) - weight) == 0
    # symmetric vehicle, equal springs: every wheel carries the same share
    assert all(sp.simplify(r - weight / (2 * axles)) == 0 for r in R)
    # contact forces push the wheels up (z downward): B has -1 on each wheel row
    assert eq.B == -sp.eye(len(eq.dof_names))[:, list(eq.wheel_dof)]


@pytest.mark.parametrize("name, preset, whole_mass_kg, wheels", [
    # 002 Table 1: 49.5 + 2 x 10.75 + 4 x 2.2 = 79.8 t, 8 wheels (half on the modelled rail)
    ("zakeri2020_wagon", zakeri2020_wagon, 79800.0, 8),
    # 001 Section 2: 100 t locomotive, 6 axles = 12 wheels
    ("field_locomotive", field_locomotive, 100000.0, 12)])
def test_static_wheel_loads_in_numbers(name, preset, whole_mass_kg, wheels):
    eq = vehicle_equations(name)
    v = preset()
    from railedu.derive import parameter_values
    R = np.array([float(r.subs(parameter_values(eq, v))) for r in static_wheel_loads(eq)])
    assert R == pytest.approx(whole_mass_kg * GRAVITY_MS2 / wheels, rel=1e-12)
    np.testing.assert_allclose(R, vehicle_model(v).static_wheel_load_N, rtol=1e-12)
    # the numbers quoted in the docs: 97.9 kN and 81.75 kN per wheel (rounded to 0.05 kN)
    assert R[0] / 1e3 == pytest.approx({"zakeri2020_wagon": 97.9, "field_locomotive": 81.75}[name],
                                       abs=0.05)


def test_parameters_are_keyed_by_the_symbols_and_a_mismatch_is_refused():
    eq = vehicle_equations("zakeri2020_wagon")
    from railedu.derive import parameter_values
    vals = parameter_values(eq, zakeri2020_wagon())
    assert set(vals) == set(eq.parameters)
    assert vals[L_c] == 8.5 and vals[L_t] == 1.25          # 002 Table 1: L_c, L_t
    with pytest.raises(ValueError):
        parameter_values(eq, field_locomotive())            # 3 axles per bogie, not 2
