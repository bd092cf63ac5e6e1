"""Proofs for railedu.boef: the closed forms satisfy their equations, balance the load,
and agree with an independent numerical solution.

Typical track: UIC 60 rail (EI = 2.1e11 Pa * 3.055e-5 m^4 = 6.42 MN m^2, 60 kg/m) on a
foundation of 50 MPa; these are textbook magnitudes, chosen so that beta ~ 1.2 1/m.
"""
import numpy as np
import pytest
from scipy.integrate import quad

from railedu import boef

EI = 2.1e11 * 3.055e-5      # N m^2, UIC 60 rail
MASS = 60.0                 # kg/m, rail only
K = 50e6                    # N/m^2, track modulus
P = 100e3                   # N, wheel load
ZETA = 0.1                  # damping ratio of the foundation, c / (2 sqrt(k m))
C = ZETA * 2 * np.sqrt(K * MASS)   # N s/m^2, ~1.1e4: foundation damping per unit length

W0 = P * boef.beta_per_m(EI, K) / (2 * K)   # static deflection under the load, m
V_CR = boef.critical_speed_ms(EI, MASS, K)


# ------------------------------------------------------------------ static solution


def test_static_solution_satisfies_the_beam_equation_away_from_the_load():
    h = 5e-3
    x = np.arange(0.05, 6.0, h)          # x > 0 only: the load sits at x = 0
    w = boef.static_deflection_m(x, P, EI, K)
    w4 = (w[:-4] - 4 * w[1:-3] + 6 * w[2:-2] - 4 * w[3:-1] + w[4:]) / h**4
    residual = EI * w4 + K * w[2:-2]
    # 5-point stencil error ~ (beta h)^2 / 6 ~ 6e-6 of K*w0; 1e-4 leaves room for rounding
    assert np.max(np.abs(residual)) / (K * W0) < 1e-4


def test_shear_jumps_by_the_load_half_on_each_side():
    # EI w''' = +P/2 just right of the load and -P/2 just left (jump of P across it)
    h = 1e-4
    for side in (+1.0, -1.0):
        x0 = side * 2 * h                # 3rd-derivative stencil x0 +- 2h stays on one side
        x = x0 + h * np.array([-2, -1, 1, 2])
        w = boef.static_deflection_m(x, P, EI, K)
        w3 = (-w[0] + 2 * w[1] - 2 * w[2] + w[3]) / (2 * h**3)
        # w''' changes by a relative beta*2h ~ 5e-4 between x = 0 and x0; allow 1e-3
        assert EI * w3 == pytest.approx(side * P / 2, rel=1e-3)


def test_moment_is_minus_EI_times_curvature_and_sagging_under_the_load():
    h = 1e-3
    x = np.linspace(0.1, 4.0, 40)
    w_minus, w_0, w_plus = (boef.static_deflection_m(x + d, P, EI, K) for d in (-h, 0, h))
    curvature = (w_minus - 2 * w_0 + w_plus) / h**2
    moment = boef.bending_moment_Nm(x, P, EI, K)
    # central difference error ~ (beta h)^2 / 12 ~ 1e-7 of P/(4 beta); 1e-5 for rounding
    assert np.max(np.abs(-EI * curvature - moment)) < 1e-5 * P / (4 * boef.beta_per_m(EI, K))
    assert boef.max_bending_moment_Nm(P, EI, K) > 0          # sagging positive
    assert boef.bending_moment_Nm(np.pi / (2 * boef.beta_per_m(EI, K)), P, EI, K) < 0


def test_foundation_carries_the_whole_load():
    half, _ = quad(lambda x: K * boef.static_deflection_m(x, P, EI, K), 0.0, np.inf)
    # vertical equilibrium, integral k w dx = P; quad is accurate to ~1e-10 here
    assert 2 * half == pytest.approx(P, rel=1e-8)


def test_superposition_of_an_axle_group_balances_all_loads():
    loads, positions = [80e3, 90e3, 100e3], [-1.7, 0.0, 1.7]
    x = np.linspace(-30, 30, 60001)
    w = boef.static_deflection_many_m(x, loads, positions, EI, K)
    # trapezoid on a 1 mm grid, tails beyond 28 m below exp(-34): 1e-6 is generous
    assert np.trapezoid(K * w, x) == pytest.approx(sum(loads), rel=1e-6)
    one = boef.static_deflection_m(x - 1.7, 100e3, EI, K)
    assert boef.static_deflection_many_m(x, [100e3], [1.7], EI, K) == pytest.approx(one, abs=1e-15)


def test_characteristic_length_sets_the_zero_crossings():
    L = boef.characteristic_length_m(EI, K)
    assert L == pytest.approx((4 * EI / K) ** 0.25, rel=1e-14)
    # cos + sin = 0 at beta x = 3 pi/4 (deflection), cos - sin = 0 at pi/4 (moment)
    assert abs(boef.static_deflection_m(3 * np.pi * L / 4, P, EI, K)) < 1e-12 * W0
    assert abs(boef.bending_moment_Nm(np.pi * L / 4, P, EI, K)) < 1e-12 * P * L


def test_sleepers_share_the_wheel_load():
    spacing = 0.6
    k_s = 30e6                                   # N/m, one rail support
    k = boef.track_modulus_from_support_N_per_m2(k_s, spacing)
    assert k == pytest.approx(k_s / spacing, rel=1e-15)
    x = spacing * np.arange(-40, 41)
    forces = boef.rail_seat_load_N(x, P, EI, k, spacing)
    # sum over sleepers = sampled integral of k w; the sampling error is the foundation's
    # response at wavenumber 2 pi/a, ~1/(1 + (2 pi/(a beta))^4 / 4) ~ 1e-3 for these values
    assert forces.sum() == pytest.approx(P, rel=5e-3)
    beta = boef.beta_per_m(EI, k)
    assert forces[40] == pytest.approx(P * beta * spacing / 2, rel=1e-14)


def test_bad_inputs_raise_clear_errors():
    with pytest.raises(ValueError, match="modulus_N_per_m2"):
        boef.static_deflection_m(0.0, P, EI, -1.0)
    with pytest.raises(ValueError, match="one position per load"):
        boef.static_deflection_many_m(0.0, [1.0, 2.0], [0.0], EI, K)
    with pytest.raises(ValueError, match="mass_kg_per_m"):
        boef.critical_speed_ms(EI, 0.0, K)


# ------------------------------------------------------------------ moving load


def test_critical_speed_is_where_the_undamped_roots_reach_the_imaginary_axis():
    roots = boef.characteristic_roots_per_m(V_CR, EI, MASS, K)
    # at v_cr the quartic has a double pair +-i beta: real parts vanish (up to the
    # ~sqrt(machine eps) splitting of a double root by numpy.roots)
    assert np.max(np.abs(roots.real)) < 1e-6 * boef.beta_per_m(EI, K)
    below = boef.characteristic_roots_per_m(0.99 * V_CR, EI, MASS, K)
    assert np.min(np.abs(below.real)) > 1e-3 * boef.beta_per_m(EI, K)


def test_moving_solution_tends_to_static_as_speed_tends_to_zero():
    xi = np.linspace(-6, 6, 241)
    static = boef.static_deflection_m(xi, P, EI, K)
    assert boef.moving_load_deflection_m(xi, P, 0.0, EI, MASS, K) == pytest.approx(
        static, abs=1e-12 * W0)                       # v = 0: the same equation exactly
    ratios = np.array([0.1, 0.05, 0.025])
    errors = [np.max(np.abs(boef.moving_load_deflection_m(xi, P, a * V_CR, EI, MASS, K)
                            - static)) for a in ratios]
    rate = np.polyfit(np.log(ratios), np.log(errors), 1)[0]
    # the inertia term m v^2 W'' is a perturbation of order (v/v_cr)^2
    assert rate == pytest.approx(2.0, abs=0.05)


def test_undamped_solution_is_symmetric_about_the_load():
    xi = np.linspace(0, 8, 161)
    w_ahead = boef.moving_load_deflection_m(xi, P, 0.7 * V_CR, EI, MASS, K)
    w_behind = boef.moving_load_deflection_m(-xi, P, 0.7 * V_CR, EI, MASS, K)
    assert w_ahead == pytest.approx(w_behind, abs=1e-12 * W0)


def test_amplification_grows_towards_the_critical_speed():
    ratios = np.array([0.0, 0.3, 0.6, 0.8, 0.9, 0.95, 0.99])
    daf = np.array([boef.dynamic_amplification(a * V_CR, EI, MASS, K) for a in ratios])
    assert np.all(np.diff(daf) > 0)
    # undamped: W(0) = w_static(0) / sqrt(1 - (v/v_cr)^2) (from the residues; Fryba 1999)
    assert daf == pytest.approx(1 / np.sqrt(1 - ratios**2), rel=1e-8)
    with pytest.raises(ValueError, match="critical speed"):
        boef.moving_load_deflection_m(0.0, P, V_CR, EI, MASS, K)
    with pytest.raises(ValueError, match="critical speed"):
        boef.moving_load_deflection_m(0.0, P, 1.5 * V_CR, EI, MASS, K)
    # damping keeps the response bounded at the critical speed, and more damping lowers it
    daf_light = boef.dynamic_amplification(V_CR, EI, MASS, K, C)
    daf_heavy = boef.dynamic_amplification(V_CR, EI, MASS, K, 2 * C)
    assert 1.0 < daf_heavy < daf_light < 1 / ZETA


def fft_steady_state(xi, speed, damping):
    """Independent solution of EI W'''' + m v^2 W'' - c v W' + k W = P delta(xi) by a
    Fourier transform in xi: W_hat(q) = P / (EI q^4 - m v^2 q^2 - i c v q + k)."""
    dxi = xi[1] - xi[0]
    q = 2 * np.pi * np.fft.fftfreq(xi.size, dxi)
    w_hat = P / (EI * q**4 - MASS * speed**2 * q**2 - 1j * damping * speed * q + K)
    w = np.fft.ifft(w_hat * np.exp(-1j * q * xi[0])) / dxi   # grid starts at xi[0]
    return w.real


@pytest.mark.parametrize("ratio, damping", [(0.6, 0.0), (0.8, C), (1.3, C), (0.95, 2e4)])
def test_closed_form_matches_fft_solution_of_the_steady_state_equation(ratio, damping):
    xi = np.linspace(-200, 200, 2**17, endpoint=False)
    speed = ratio * V_CR
    closed = boef.moving_load_deflection_m(xi, P, speed, EI, MASS, K, damping)
    numeric = fft_steady_state(xi, speed, damping)
    # the FFT sums periodic images 400 m apart (decayed below 1e-10 here) and drops
    # wavenumbers above pi/dxi (W_hat ~ 1/q^4 there): 1e-6 of the peak is ample
    assert np.max(np.abs(closed - numeric)) < 1e-6 * np.max(np.abs(closed))


def test_damped_peak_lags_behind_the_load():
    for speed in (0.5 * V_CR, 1.2 * V_CR):
        peak = boef.moving_load_peak(P, speed, EI, MASS, K, C)
        assert peak.xi_m < -0.01            # behind the load (load moves to +x)
        d = abs(peak.xi_m)
        assert boef.moving_load_deflection_m(-d, P, speed, EI, MASS, K, C) > \
            boef.moving_load_deflection_m(d, P, speed, EI, MASS, K, C)
    mirrored = boef.moving_load_peak(P, -0.5 * V_CR, EI, MASS, K, C)
    assert mirrored.xi_m == pytest.approx(-boef.moving_load_peak(P, 0.5 * V_CR, EI, MASS, K, C).xi_m,
                                          rel=1e-6)


# ------------------------------------------------------------------ seed 001


def test_seed001_moduli_give_the_measured_deflections():
    """Seed 001 (field test): max deflection about 0.6 mm (concrete) and 1.2 mm (wooden)
    under a 100 t six-axle locomotive, 1.7 m axle spacing, 10.8 m between bogie centres.

    Moduli read from its Table 1 regressions, SD in mm, TM in MPa:
      concrete SD = -0.006 TM + 1.224      -> TM = (1.224 - 0.6) / 0.006 = 104 MPa
      wooden   SD = 44.47 TM**0.94 (paper) -> TM = 0.02 MPa for 1.2 mm: not a track;
               read as TM**-0.94           -> TM = (44.47 / 1.2)**(1/0.94) = 46.7 MPa
    The paper gives no rail section; a UIC 60 rail is assumed.
    """
    wheel_N = 100e3 * 9.81 / 12          # 100 t on 12 wheels; one rail modelled
    axles = np.array([-1.7, 0.0, 1.7, 9.1, 10.8, 12.5])
    tm_concrete = (1.224 - 0.6) / 0.006 * 1e6
    tm_wood = (44.47 / 1.2) ** (1 / 0.94) * 1e6
    tm_wood_as_printed = (1.2 / 44.47) ** (1 / 0.94) * 1e6
    for tm, measured_mm in ((tm_concrete, 0.6), (tm_wood, 1.2)):
        w = boef.static_deflection_many_m(axles, [wheel_N] * 6, axles, EI, tm)
        # static Winkler rail deflection vs a dynamic sleeper-deflection regression and a
        # rail section we had to assume: agreement within 10 % is what such a model can claim
        assert w.max() * 1e3 == pytest.approx(measured_mm, rel=0.10)
    # the printed exponent gives a "track" that sinks by more than half a metre
    w_printed = boef.static_deflection_many_m(0.0, [wheel_N] * 3, axles[:3], EI, tm_wood_as_printed)
    assert w_printed > 0.5


def test_deflection_falls_with_modulus_so_the_wooden_exponent_must_be_negative():
    # Winkler: w(0) = P beta / (2k) with beta ~ k^(1/4), so w ~ k^(-3/4). Seed 001's wooden
    # regression SD = 44.47 TM^0.94 rises with TM; only the exponent -0.94 has the physical sign.
    moduli = np.array([20e6, 40e6, 80e6, 160e6])
    w = [boef.max_static_deflection_m(P, EI, k) for k in moduli]
    slope = np.polyfit(np.log(moduli), np.log(w), 1)[0]
    assert slope == pytest.approx(-0.75, abs=1e-12)      # exact power law
