"""FFT / PSD helpers and the axle-passing frequencies of a vehicle.

Axle passing: a bogie with axle spacing a passing at speed v excites f = v / a (000
Section 4: "a frequency close to 4 Hz ... the pass of two axles of a same bogie");
bogie centres L_b give v / L_b, the whole vehicle v / L_v.
"""
from __future__ import annotations

import numpy as np
from scipy import signal


def amplitude_spectrum(y, dt_s: float, detrend: bool = True):
    """One-sided amplitude spectrum |Y(f)| * 2 / n of a sampled signal: (f [Hz], amplitude)."""
    y = np.asarray(y, float)
    if detrend:
        y = y - y.mean()
    n = len(y)
    Y = np.fft.rfft(y * np.hanning(n))
    f = np.fft.rfftfreq(n, dt_s)
    return f, 2.0 * np.abs(Y) / (0.5 * n)


def psd(y, dt_s: float, segment_s: float | None = None):
    """Welch power spectral density: (f [Hz], PSD [unit^2/Hz])."""
    y = np.asarray(y, float)
    nper = len(y) if segment_s is None else max(16, int(segment_s / dt_s))
    return signal.welch(y - y.mean(), fs=1.0 / dt_s, nperseg=min(nper, len(y)))


def axle_passing_frequencies_hz(speed_ms: float, axle_offsets_m) -> dict:
    """Passing frequencies [Hz] of the distinct spacings of an axle layout at speed v."""
    a = np.asarray(axle_offsets_m, float)
    spacings = np.unique(np.round(np.diff(a), 6))
    out = {f"axles {s:g} m": speed_ms / s for s in spacings if s > 0}
    if len(a) > 1:
        out[f"vehicle {a[-1]:g} m"] = speed_ms / a[-1]
    return out


def peak_frequency_hz(y, dt_s: float, f_min: float = 0.5, f_max: float = 20.0) -> float:
    f, p = amplitude_spectrum(y, dt_s)
    band = (f >= f_min) & (f <= f_max)
    return float(f[band][np.argmax(p[band])])


def mark_axle_frequencies(ax, speed_ms: float, scenario) -> None:
    from railedu.vehicle import vehicle_model
    vm = vehicle_model(scenario.vehicle)
    for label, f in axle_passing_frequencies_hz(speed_ms, vm.axle_offsets_m).items():
        ax.axvline(f, color="k", ls=":", lw=0.8)
        ax.text(f, ax.get_ylim()[1], label, rotation=90, va="top", fontsize=7)
