"""Kinematics before mechanics: when each axle passes each sensor, and how fast.

Each axle makes a bump in a deflection channel as it rolls over the sensor, and a burst
in an acceleration channel; the times of these bumps are found model-free (peaks of the
low-passed deflection, peaks of the envelope of the acceleration).  If axle j (offset
o_j [m] behind the first) passes the sensor at x_c [m] at time t_cj [s] and the first
axle moves as x_1(t) = A + B t + C t^2 (constant acceleration a = 2C), then

    x_c + o_j = A + B t_cj + C t_cj^2                                  (linear in A, B, C)

so a least-squares fit over all passages gives the position, the speed v(t) = B + 2 C t
[m/s] and the acceleration a [m/s^2] without any track model.  With two or more sensor
positions the offsets o_j can be left free as well (the axle layout is measured); with
one position only the speed and the layout scale together and the believed layout is used.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.signal import butter, find_peaks, sosfiltfilt


@dataclass(frozen=True)
class Passages:
    """Detected axle passages: times[c] (array of peak times [s]) per channel."""
    channels: tuple
    x_m: np.ndarray
    times_s: tuple


@dataclass(frozen=True)
class KinematicFit:
    """x_1(t) = A + B t + C t^2 of the first axle; passage table and timing residual.

    speed_at(t) [m/s]; acceleration_ms2 = 2 C; offsets_m: axle offsets used (measured or
    believed); rms_timing_s: root-mean-square misfit of the passage times [s];
    table: list of (channel, axle (1-based), t_s, local speed [m/s] or None).
    """
    A: float
    B: float
    C: float
    offsets_m: np.ndarray
    offsets_measured: bool
    rms_timing_s: float
    n_passages: int
    table: tuple

    @property
    def acceleration_ms2(self) -> float:
        return 2.0 * self.C

    def speed_at(self, t_s):
        return self.B + 2.0 * self.C * np.asarray(t_s, float)

    def position_at(self, t_s):
        t = np.asarray(t_s, float)
        return self.A + self.B * t + self.C * t * t

    def time_at(self, x_m: float) -> float:
        """Recording time [s] at which the first axle is at x [m]: the root of C t^2 + B t + A = x
        that tends to (x - A) / B as C -> 0, in the form that holds for either sign of B (a train
        running towards -x has B < 0):  t = 2 (x - A) / (B + sign(B) sqrt(B^2 + 4 C (x - A)))."""
        if abs(self.C) < 1e-12:
            return (x_m - self.A) / self.B
        disc = self.B**2 + 4 * self.C * (x_m - self.A)
        return 2 * (x_m - self.A) / (self.B + np.copysign(np.sqrt(max(disc, 0.0)), self.B))


@lru_cache(maxsize=64)
def _butterworth(order: int, cutoff_hz: float, fs_hz: float) -> np.ndarray:
    return butter(order, cutoff_hz, fs=fs_hz, output="sos")


def lowpass(y: np.ndarray, cutoff_hz: float, fs_hz: float, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth low-pass along the last axis."""
    cutoff = min(float(cutoff_hz), 0.45 * float(fs_hz))
    return sosfiltfilt(_butterworth(order, cutoff, float(fs_hz)), y, axis=-1)


def lowpass_channels(y: np.ndarray, cutoffs_hz, fs_hz: float) -> np.ndarray:
    """``lowpass`` of every row of y (n_c, n_t) at its own cut-off, rows that share one filtered
    together."""
    y = np.asarray(y, float)
    out = np.empty_like(y)
    cut = np.asarray(cutoffs_hz, float)
    for f in np.unique(cut):
        rows = np.flatnonzero(cut == f)
        out[rows] = lowpass(y[rows], f, fs_hz)
    return out


def bump_signal(quantity: str, y: np.ndarray, fs_hz: float, offset: float) -> np.ndarray:
    """A positive bump per axle: low-passed deflection, or the envelope of an acceleration."""
    if quantity.endswith("deflection_mm"):
        return lowpass(y - offset, 60.0, fs_hz)
    hp = y - lowpass(y, 3.0, fs_hz)
    return lowpass(np.abs(lowpass(hp, 120.0, fs_hz)), 12.0, fs_hz)


def detect_passages(recording, quantities, x_m, offsets, mask, min_gap_s: float) -> Passages:
    """Peak times [s] per channel (parabolic refinement of the sampled peak)."""
    fs = 1.0 / recording.dt_s
    t = recording.time_s
    times = []
    for c, q in enumerate(quantities):
        y = np.where(mask[c], recording.data[c], offsets[c])
        b = bump_signal(q, y, fs, offsets[c])
        dist = max(int(min_gap_s * fs), 1)
        pk, _ = find_peaks(b, prominence=0.3 * float(np.max(b)), distance=dist)
        tt = []
        for p in pk:
            if 0 < p < len(b) - 1:
                y0, y1, y2 = b[p - 1], b[p], b[p + 1]
                den = y0 - 2 * y1 + y2
                frac = 0.5 * (y0 - y2) / den if den != 0 else 0.0
                tt.append(t[p] + np.clip(frac, -1, 1) * recording.dt_s)
            else:
                tt.append(t[p])
        times.append(np.array(tt))
    return Passages(tuple(recording.channels), np.asarray(x_m, float), tuple(times))


def _assign(times, n_axles):
    """Axle numbers (0-based) of the peaks in one channel, or None when they do not match."""
    if len(times) == n_axles:
        return np.arange(n_axles)
    return None


#: Another channel's passages are taken when their intervals match a deflection channel's to
#: within this share of its shortest interval: peaks of different quantities differ by about a
#: tenth of an axle interval (a sleeper-acceleration envelope against a rail-deflection bump: 8 ms
#: in 83 ms), while a spurious or swapped peak moves an interval by a whole one.
PATTERN_TOLERANCE = 0.25


def _kinematic_channels(passages: Passages, n_axles: int) -> set:
    """Channels whose passages time the axles.

    A deflection bump is one smooth peak per axle; an acceleration envelope also peaks at
    impacts (a closing ballast gap, a flat) and can show one peak per axle with the wrong
    peaks.  So when a deflection channel has one bump per axle, the deflection channels with
    one bump per axle are used, and another channel only if the intervals between its peaks
    match theirs (same axles, same speed: the same pattern, shifted in time) to within
    PATTERN_TOLERANCE of the shortest interval; without such a deflection channel, every
    channel with one peak per axle."""
    ok = [c for c, tt in enumerate(passages.times_s) if _assign(tt, n_axles) is not None]
    defl = [c for c in ok if "deflection" in passages.channels[c].partition("@")[0]]
    if not defl or n_axles < 2:
        return set(ok)
    ref = np.diff(passages.times_s[defl[0]])
    tol = PATTERN_TOLERANCE * float(np.min(np.abs(ref)))
    return set(defl) | {c for c in ok if np.max(np.abs(np.diff(passages.times_s[c]) - ref)) <= tol}


def fit_kinematics(passages: Passages, believed_offsets_m, free_offsets: bool = False,
                   accelerate: bool = True) -> KinematicFit | None:
    """Least-squares x_1(t) (module docstring); None when too few passages match the axles."""
    off = np.asarray(believed_offsets_m, float)
    n = len(off)
    rows, rhs, meta = [], [], []
    t_all = [tt for tt in passages.times_s if len(tt)]
    if not t_all:
        return None
    t_mid = float(np.mean(np.concatenate(t_all)))
    use = _kinematic_channels(passages, n)
    for c, tt in enumerate(passages.times_s):
        idx = _assign(tt, n)
        if idx is None or c not in use:
            continue
        for j, tj in zip(idx, tt):
            s = tj - t_mid
            row = [1.0, s, s * s if accelerate else 0.0]
            if free_offsets:
                e = np.zeros(n - 1)
                if j > 0:
                    e[j - 1] = -1.0
                row += list(e)
                rhs.append(passages.x_m[c])
            else:
                rhs.append(passages.x_m[c] + off[j])
            rows.append(row)
            meta.append((passages.channels[c], int(j) + 1, float(tj)))
    X, b = np.array(rows), np.array(rhs)
    n_par = X.shape[1] if X.size else 0
    if len(rows) < n_par + 1 or (free_offsets and len(set(passages.x_m)) < 2):
        return None
    if not accelerate:
        X = X[:, [0, 1] + list(range(3, n_par))]
    coef, *_ = np.linalg.lstsq(X, b, rcond=None)
    if not accelerate:
        coef = np.concatenate([coef[:2], [0.0], coef[2:]])
    A0, B, C = coef[:3]
    offsets = off.copy()
    if free_offsets:
        offsets = np.concatenate([[0.0], coef[3:]])
    # back to absolute time: x = A0 + B (t - tm) + C (t - tm)^2
    A = A0 - B * t_mid + C * t_mid**2
    Bt = B - 2 * C * t_mid
    pos = A + Bt * np.array([m[2] for m in meta]) + C * np.array([m[2] for m in meta]) ** 2
    target = np.array([passages.x_m[passages.channels.index(m[0])] + offsets[m[1] - 1] for m in meta])
    v = Bt + 2 * C * np.array([m[2] for m in meta])
    rms_t = float(np.sqrt(np.mean(((pos - target) / v) ** 2)))
    table = []
    for m, vi in zip(meta, v):
        table.append((m[0], m[1], round(m[2], 5), round(float(vi), 4)))
    return KinematicFit(float(A), float(Bt), float(C), offsets, free_offsets, rms_t, len(meta), tuple(table))
