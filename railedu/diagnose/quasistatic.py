"""Quasi-static surrogate: the track's influence lines, for fast screening of hypotheses.

Below the critical speed the rail deflection at a sensor follows the static response to
the wheels where they are now.  By Maxwell-Betti reciprocity the influence line of a
sensor, the deflection at x_s under a unit load at x, equals the deflection at x under a
unit load at x_s:

    G_s(x) = e_s^T K^-1 f(x) = f(x)^T (K^-1 e_s),           y_s(t) = sum_j P_j G_s(x_j(t))

so one sparse solve K u = e_s per sensor gives the whole influence line (K the track
stiffness [N/m], e_s the sensor's interpolation vector, f(x) the Hermite load vector of a
unit wheel load, P_j the static wheel loads [N]).  A sleeper with a ballast gap g [m]
(railedu.track: compression-only spring k_g once the gap is closed) is piecewise linear:
while the sleeper's travel d(t) = sum_j P_j D(x_j) under the open track stays below g the
open influence lines hold; beyond it the closed track K + k_g e_g e_g^T holds with the
pre-load k_g g e_g (one gap per track is handled; a second gap is treated as open).

The surrogate is never the last word: the diagnosis adds the difference between the full
solver and this surrogate at the current model (a defect correction, see fit.py), and
confirms every finding with railedu.solver.  Accelerations are d^2 y / dt^2 of the
quasi-static deflection (their low-frequency part only).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.sparse.linalg as spla

from railedu.system import wheel_load_vectors
from railedu.track import assemble_track


@dataclass(frozen=True)
class InfluenceLines:
    """Unit-load responses of the sensors on one track.

    U_open (n_dof, n_c): K^-1 e_s of every sensor; gap (index, U_closed, k_g, gap_m,
    d_open (n_dof,), preload response (n_c,)) or None; part (n_c,): "rail" / "sleeper".
    """
    track_model: object
    U_open: np.ndarray
    gap: tuple | None
    quantities: tuple


def _sensor_vector(tm, quantity: str, x_m: float, n: int) -> np.ndarray:
    e = np.zeros(n)
    if quantity.startswith("rail"):
        d, N = tm.load_vector(x_m)
        e[d] += N
    else:
        k = int(round(x_m / tm.track.sleeper_spacing_m))
        e[tm.sleeper_dof[k]] = 1.0
    return e


def _solve(K, rhs):
    diag = K.diagonal()
    free = np.flatnonzero(diag > 0)
    lu = spla.splu(K[free][:, free].tocsc())
    out = np.zeros_like(rhs)
    out[free] = lu.solve(rhs[free])
    return out


def influence_lines(track, quantities, x_m) -> InfluenceLines:
    """Influence lines of the sensors (quantity, x) on ``track`` (see the module docstring).

    The speed, layout and load hypotheses change the vehicle, not the track, so the same
    influence lines serve hundreds of their trial models: the last few tracks are remembered
    (the result is shared; treat it as read-only).  A track that cannot be hashed (a field
    given as a list or an array) is solved every time."""
    key = (tuple(quantities), tuple(float(x) for x in x_m))
    try:
        hash(track)
    except TypeError:
        return _solve_influence_lines(track, *key)
    return _remembered(track, *key)


def _solve_influence_lines(track, quantities, x_m) -> InfluenceLines:
    tm = assemble_track(track)
    n = tm.n_dof
    E = np.column_stack([_sensor_vector(tm, q, x, n) for q, x in zip(quantities, x_m)])
    K = tm.K.tocsc()
    gap = None
    if len(tm.gap_top_dof):
        eg = np.zeros(n)
        eg[tm.gap_top_dof[0]] = 1.0
        if tm.gap_bottom_dof[0] >= 0:
            eg[tm.gap_bottom_dof[0]] = -1.0
        U = _solve(K, np.column_stack([E, eg]))
        kg, g = float(tm.gap_k[0]), float(tm.gap_m[0])
        Kc = K + kg * _outer_sparse(eg)
        Uc = _solve(Kc.tocsc(), np.column_stack([E, eg]))
        preload = kg * g * (E.T @ Uc[:, -1])                 # response to the pre-load k_g g e_g
        gap = (Uc[:, :-1], kg, g, U[:, -1], preload)
        U = U[:, :-1]
    else:
        U = _solve(K, E)
    return InfluenceLines(tm, U, gap, tuple(quantities))


_remembered = lru_cache(maxsize=16)(_solve_influence_lines)


def _outer_sparse(e):
    import scipy.sparse as sp
    idx = np.flatnonzero(e)
    v = e[idx]
    return sp.coo_matrix((np.outer(v, v).ravel(), (np.repeat(idx, len(idx)), np.tile(idx, len(idx)))),
                         shape=(len(e), len(e))).tocsc()


def _line(U, dofs, N, loads):
    """sum_j P_j N_j . U[dofs_j] for every time: (n_c, n_t) from U (n_dof, n_c).

    dofs, N (n_t, n_w, 4): each wheel's element DOFs and shape-function values; one channel at
    a time, so that no (n_t, n_w, 4, n_c) array is gathered."""
    n_t = N.shape[0]
    W = (N * np.asarray(loads, float)[None, :, None]).reshape(n_t, -1)
    D = dofs.reshape(n_t, -1)
    out = np.empty((U.shape[1], n_t))
    for c in range(U.shape[1]):
        out[c] = np.einsum("tk,tk->t", W, U[D, c])
    return out


def deflection_m(il: InfluenceLines, x_wheel: np.ndarray, loads_N: np.ndarray) -> np.ndarray:
    """Quasi-static deflections [m] (n_c, n_t) at the sensors for wheels at x_wheel (n_t, n_w)."""
    dofs, N, _ = wheel_load_vectors(il.track_model, x_wheel)
    y = _line(il.U_open, dofs, N, loads_N)
    if il.gap is not None:
        Uc, kg, g, d_open_vec, preload = il.gap
        d = _line(d_open_vec[:, None], dofs, N, loads_N)[0]
        closed = d > g
        if closed.any():
            yc = _line(Uc, dofs[closed], N[closed], loads_N) + preload[:, None]
            y[:, closed] = yc
    return y


def sleeper_travel_m(il: InfluenceLines, x_wheel: np.ndarray, loads_N: np.ndarray) -> np.ndarray:
    """Downward travel [m] of the gapped sleeper relative to its ballast on the open track."""
    if il.gap is None:
        return np.zeros(len(x_wheel))
    dofs, N, _ = wheel_load_vectors(il.track_model, x_wheel)
    return _line(il.gap[3][:, None], dofs, N, loads_N)[0]


def channel_values(il: InfluenceLines, x_wheel, loads_N, dt_s: float) -> np.ndarray:
    """Sensor values in channel units (mm or m/s^2), (n_c, n_t), samples dt_s [s] apart."""
    y = deflection_m(il, x_wheel, loads_N)
    out = np.empty_like(y)
    for c, q in enumerate(il.quantities):
        if q.endswith("deflection_mm"):
            out[c] = y[c] * 1e3
        elif q.endswith("velocity_mm_s"):
            out[c] = np.gradient(y[c], dt_s) * 1e3
        else:
            out[c] = np.gradient(np.gradient(y[c], dt_s), dt_s)
    return out
