"""Matplotlib plots of results (computing and plotting are kept apart).

Deflections are plotted downward positive as computed; a plot may flip its axis
(``invert_yaxis``) so that down is down, but never negates data.
"""
from __future__ import annotations

import numpy as np


def plot_result(res, kind: str = "overview", fig=None):
    import matplotlib.pyplot as plt
    if kind == "overview":
        fig = fig or plt.figure(figsize=(10, 8), layout="constrained")
        axs = fig.subplots(3, 1)
        ax = axs[0]
        for i, name in enumerate(res.channels):
            ax.plot(res.time_s, res.channel(name), label=name, lw=0.9)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("sensor (mm or m/s²)")
        if res.channels:
            ax.legend(fontsize=7, loc="upper right")
        ax.set_title(f"{getattr(res.scenario, 'name', '')}: sensors")
        ax = axs[1]
        for j in range(res.contact_force_N.shape[0]):
            ax.plot(res.time_s, res.contact_force_N[j] / 1e3, lw=0.8, label=f"wheel {j + 1}")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("contact force [kN]")
        ax.legend(fontsize=7, ncol=6, loc="lower right")
        ax = axs[2]
        ax.plot(res.sleeper_x_m, res.max_rail_deflection_m * 1e3, "o-", ms=2, label="max (down)")
        ax.plot(res.sleeper_x_m, res.min_rail_deflection_m * 1e3, "o-", ms=2, label="min (uplift < 0)")
        ax.set_xlabel("x [m] (sleeper k at (k-1) a)")
        ax.set_ylabel("rail deflection at sleepers [mm]")
        ax.invert_yaxis()
        ax.legend(fontsize=7)
        return fig
    if kind == "spectrum":
        from railedu import spectra
        fig = fig or plt.figure(figsize=(8, 4), layout="constrained")
        ax = fig.subplots()
        for name in res.channels:
            f, p = spectra.amplitude_spectrum(res.channel(name), res.dt_s)
            ax.semilogy(f, p, lw=0.8, label=name)
        v = float(np.mean(res.speed_ms))
        spectra.mark_axle_frequencies(ax, v, res.scenario)
        ax.set_xlim(0, 60)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("amplitude")
        ax.legend(fontsize=7)
        return fig
    raise ValueError(f"plot kind {kind!r}: allowed overview, spectrum")


def plot_static(st, fig=None):
    import matplotlib.pyplot as plt
    fig = fig or plt.figure(figsize=(9, 3.5), layout="constrained")
    ax = fig.subplots()
    ax.plot(st.node_x_m, st.rail_deflection_m * 1e3, label="rail")
    if len(st.sleeper_x_m):
        ax.plot(st.sleeper_x_m, st.sleeper_deflection_m * 1e3, ".", label="sleepers")
    ax.invert_yaxis()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("deflection [mm] (down)")
    ax.legend()
    return fig
