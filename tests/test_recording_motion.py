"""Recording CSV round trip, sensor models, speed profiles, vehicle presets, spectra."""
import numpy as np
import pytest

from railedu import presets, spectra
from railedu.errors import InputError
from railedu.motion import Motion, kinematics
from railedu.recording import Recording, add_noise, band_limit, clip, read_recording, write_recording
from railedu.vehicle import vehicle_model


def test_recording_round_trip(tmp_path):
    t = np.arange(200) * 1e-3
    rec = Recording(t, ("rail_deflection_mm@17.40", "sleeper_acceleration_ms2@18.00"),
                    np.vstack([np.sin(t), np.cos(t)]), {"source": "test"})
    write_recording(rec, tmp_path / "r.csv")
    back = read_recording(tmp_path / "r.csv")
    assert back.channels == rec.channels and back.metadata["source"] == "test"
    np.testing.assert_allclose(back.data, rec.data, rtol=1e-8)   # 9 significant digits written


@pytest.mark.parametrize("mutate, fragment", [
    (lambda s: s.replace("# format: railedu-recording/1\n", ""), "format"),
    (lambda s: s.replace("rail_deflection_mm@17.40", "rail_temperature@17.40"), "unknown quantity"),
    (lambda s: "\n".join(s.splitlines()[:12]) + "\n", "too short"),
    (lambda s: s.replace("0.003,", "0.0031,", 1), "uniform"),
    (lambda s: "\n".join(ln if not ln.startswith("0.005,") else "0.005,nan" for ln in s.splitlines()) + "\n", "NaN"),
])
def test_bad_recordings_rejected(tmp_path, mutate, fragment):
    lines = ["# format: railedu-recording/1", "time_s,rail_deflection_mm@17.40"]
    lines += [f"{i * 0.001:g},{np.sin(i * 0.1):.6f}" for i in range(50)]
    text = mutate("\n".join(lines) + "\n")
    (tmp_path / "r.csv").write_text(text)
    with pytest.raises(InputError, match=fragment):
        read_recording(tmp_path / "r.csv")


def test_sensor_models():
    t = np.arange(4000) * 1e-4
    y = np.sin(2 * np.pi * 5 * t) + 0.5 * np.sin(2 * np.pi * 2000 * t)
    rec = Recording(t, ("rail_acceleration_ms2@1.00",), y[None, :])
    low = band_limit(rec, 200.0)
    # a 4th-order Butterworth at 200 Hz, applied forward and back: 2 kHz falls by > 1e-3
    f, a = spectra.amplitude_spectrum(low.data[0], 1e-4)
    assert a[np.argmin(abs(f - 2000))] < 1e-3 * 0.5 and a[np.argmin(abs(f - 5))] > 0.9
    assert np.abs(clip(rec, {"rail_acceleration_ms2@1.00": 0.8}).data).max() == pytest.approx(0.8)
    noisy = add_noise(rec, 0.1, seed=1)
    assert np.std(noisy.data - rec.data) == pytest.approx(0.1, rel=0.05)   # 4000 samples: ~2 % scatter


def test_constant_acceleration_kinematics_match_closed_form():
    """000 Section 5.1: 27 -> 80 km/h over 54 m: a = (v1^2 - v0^2) / (2 s), x = v0 t + a t^2 / 2."""
    m = Motion(profile="constant_acceleration", v_start_kmh=27, v_end_kmh=80, over_m=54, speed_kmh=None)
    v0, v1 = 27 / 3.6, 80 / 3.6
    a = (v1**2 - v0**2) / (2 * 54)
    t_acc = (v1 - v0) / a
    t = np.linspace(0, t_acc, 50)
    k = kinematics(m, t)
    np.testing.assert_allclose(k.distance_m, v0 * t + 0.5 * a * t**2, atol=1e-5)   # 1 mm grid: O(1e-6) m
    np.testing.assert_allclose(k.acceleration_ms2[5:-5], a, rtol=1e-3)
    braking = kinematics(Motion(profile="constant_acceleration", v_start_kmh=50, v_end_kmh=22, over_m=54,
                                speed_kmh=None), t)
    assert np.all(np.diff(braking.speed_ms) < 0)


def test_table_profile_and_direction():
    m = Motion(profile="table", table_x_m=(0.0, 100.0), table_speed_kmh=(36.0, 72.0), start_x_m=0.0, speed_kmh=None)
    k = kinematics(m, np.array([0.0, 1.0]))
    # v(x) = 10 + 0.1 x m/s: t(x) = 10 ln(1 + x / 100): after 1 s, x = 100 (e^0.1 - 1)
    assert k.x_m[1] == pytest.approx(100 * (np.exp(0.1) - 1), rel=1e-5)
    back = kinematics(Motion(speed_kmh=36, start_x_m=30.0, direction="-x"), np.array([1.0]))
    assert back.x_m[0] == pytest.approx(20.0)


def test_vehicle_presets_weight_shared_on_one_rail():
    """Half of each vehicle on the modelled rail: static wheel loads sum to half its weight."""
    for name, mass_t in (("zakeri2020_wagon", 79.8), ("field_locomotive", 100.0), ("seed000_coach", 48.0)):
        vm = vehicle_model(presets.get_vehicle(name))
        assert vm.static_wheel_load_N.sum() == pytest.approx(mass_t * 1e3 * 9.81 / 2, rel=1e-12)
    loco = vehicle_model(presets.field_locomotive())
    np.testing.assert_allclose(loco.axle_offsets_m, [0, 1.7, 3.4, 10.8, 12.5, 14.2])   # 001 Section 2


def test_axle_passing_frequency_of_seed000_coach():
    """000 Section 4: at 30 km/h the two axles of a bogie pass at a frequency close to 4 Hz."""
    vm = vehicle_model(presets.seed000_coach())
    f = spectra.axle_passing_frequencies_hz(30 / 3.6, vm.axle_offsets_m)
    assert f["axles 2.1 m"] == pytest.approx(4.0, abs=0.05)
