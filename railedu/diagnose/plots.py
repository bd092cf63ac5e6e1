"""Plots of a diagnosis: every channel before and after, and where the residual lives.

Deflections are plotted as computed (downward positive) on an inverted axis; data are
never negated.
"""
from __future__ import annotations

import numpy as np


def plot_report(report, path=None, fig=None):
    """Before/after of every channel, the residual by axle and sensor, and the apparent
    support stiffness along the track.  Saved to ``path`` when given; returns the figure."""
    from matplotlib.figure import Figure
    n_c = len(report.channels)
    fig = fig or Figure(figsize=(11, 2.6 * n_c + 3.2), layout="constrained")
    gs = fig.add_gridspec(n_c + 1, 2)
    for c, name in enumerate(report.channels):
        ax = fig.add_subplot(gs[c, :])
        ax.plot(report.t_s, report.recorded[c], color="k", lw=0.9, label="recording")
        ax.plot(report.t_s, report.before[c], color="tab:red", lw=0.8, ls="--", label="believed model")
        ax.plot(report.t_s, report.after[c], color="tab:blue", lw=0.9, label="final model (findings, fitted scatter)")
        ax.set_ylabel(name.replace("@", "\n@ ") + " m")
        if "deflection" in name:
            ax.invert_yaxis()
        b, a = report.baseline_rms[name], report.final_rms[name]
        ax.set_title(f"{name}: RMS residual {b:.3g} -> {a:.3g}", fontsize=9)
        if c == 0:
            ax.legend(fontsize=7, loc="upper right")
    ax = fig.add_subplot(gs[n_c, 0])
    m = np.asarray(report.localisation["axle_by_sensor"], float)
    im = ax.imshow(m, aspect="auto", cmap="magma_r", vmin=0)
    ax.set_xticks(range(n_c), [c.split("@")[0].replace("_", " ")[:14] + "\n@" + c.split("@")[1] for c in report.channels],
                  fontsize=6)
    ax.set_yticks(range(m.shape[0]), [f"axle {j + 1}" for j in range(m.shape[0])], fontsize=7)
    ax.set_title("believed model: relative RMS residual\nby axle (row) and sensor (column)", fontsize=8)
    fig.colorbar(im, ax=ax)
    ax = fig.add_subplot(gs[n_c, 1])
    sup = report.localisation["support_factor_by_sleeper"]
    if sup:
        ks = sorted(sup)
        ax.bar(ks, [sup[k] for k in ks], color="tab:gray")
        ax.axhline(1.0, color="k", lw=0.7)
        ax.axhspan(np.exp(-2 * 0.15), np.exp(2 * 0.15), color="tab:green", alpha=0.15, label="normal scatter (2 sigma)")
        ax.legend(fontsize=7)
    ax.set_xlabel("sleeper")
    ax.set_ylabel("apparent support stiffness / believed")
    ax.set_title("where along the track the believed model is off", fontsize=8)
    if path is not None:
        fig.savefig(path, dpi=110)
    return fig
