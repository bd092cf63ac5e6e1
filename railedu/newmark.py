"""The compiled Newmark time-step loop of the coupled vehicle-track system.

Newmark-beta in acceleration form (002 Eqs. 23-24, gamma = 1/2, beta = 1/4 by default):

    u_pred = u_n + dt v_n + (1/2 - beta) dt^2 a_n,     v_pred = v_n + (1 - gamma) dt a_n
    S a_{n+1} = F_{n+1} - C v_pred - K u_pred - sum_i c_i f_i,   S = M + gamma dt C + beta dt^2 K
    u_{n+1} = u_pred + beta dt^2 a_{n+1},                v_{n+1} = v_pred + gamma dt a_{n+1}

S is block diagonal (track, vehicle) and constant: it is factorised once.  The track and
the vehicle touch only through the nonlinear elements i (wheel contacts that move, and
ballast gaps under partially supported sleepers), each with a closure q_i = c_i^T u - s_i
and a force f_i = phi_i(q_i).  By linearity

    q = q0 - A f,     A = beta dt^2 C^T S^-1 C,

where q0 is the closure with no nonlinear force.  The small system q - q0 + A phi(q) = 0
(one unknown per wheel and gap) is solved by Newton's method to ``tol`` [m] every step:
the contact is converged, not lagged.  S^-1 c_i for a moving wheel is a combination of
precomputed columns of S^-1 (the track's dynamic influence decays within a window of W
DOFs because the mass term dominates S at small dt), so a step costs one banded solve,
one sparse product and O(W) work per wheel: no dense N x N work anywhere.

Where the time goes (002's track, 358 track DOFs, a few microseconds a step): the two
substitution sweeps of the banded solve and the sparse product K u + C v; the wheels'
Newton iterations and window updates are a quarter of it.  ``railedu bench`` measures it;
railedu.benchmark_baseline is the same step written with dense matrices, as a check.

Status codes returned: 0 ok, 1 non-finite value, 2 contact iteration did not converge.
"""
from __future__ import annotations

import numpy as np

from railedu.banded import band_back_substitution, band_forward_substitution, csr_two_matvec, factor_layouts
from railedu.jit import njit


@njit
def _dense_solve(A, b, n, x):
    """Gaussian elimination with partial pivoting of the leading n x n block (A, b overwritten)."""
    for k in range(n):
        p = k
        for i in range(k + 1, n):
            if abs(A[i, k]) > abs(A[p, k]):
                p = i
        if p != k:
            for j in range(n):
                A[k, j], A[p, j] = A[p, j], A[k, j]
            b[k], b[p] = b[p], b[k]
        for i in range(k + 1, n):
            m = A[i, k] / A[k, k]
            for j in range(k, n):
                A[i, j] -= m * A[k, j]
            b[i] -= m * b[k]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= A[i, j] * x[j]
        x[i] = s / A[i, i]


@njit
def _sinv(Zw, W, r, c):
    """Entry (r, c) of S^-1 from the windowed column c (0 outside the window)."""
    k = r - c + W
    if k < 0 or k > 2 * W:
        return 0.0
    return Zw[c, k]


@njit
def _force(law, q, qdot_pred, q_pred, C_H, k_lin, k_gap, c_gap, smooth, g_over_bdt, is_gap):
    """Force phi(q) [N] and its derivative of a contact (law 0 hertz, 1 linear/rigid) or gap."""
    if q <= 0.0:
        return 0.0, 0.0
    if is_gap:
        s = q / smooth if q < smooth else 1.0
        ds = 1.0 / smooth if q < smooth else 0.0
        qdot = qdot_pred + g_over_bdt * (q - q_pred)
        f = k_gap * q + c_gap * s * qdot
        if f <= 0.0:
            return 0.0, 0.0
        return f, k_gap + c_gap * (ds * qdot + s * g_over_bdt)
    if law == 0:
        r = np.sqrt(q)
        return C_H * q * r, 1.5 * C_H * r
    return k_lin * q, k_lin


@njit
def _forces(law, q, qdp, qp, C_H, k_lin, gap_k, gap_c, smooth, g_over_bdt, n_c, n_nl, f, df):
    """phi(q) and phi'(q) of every nonlinear element: contacts 0..n_c-1, then the gaps."""
    for i in range(n_nl):
        gap = i >= n_c
        f[i], df[i] = _force(law, q[i], qdp[i], qp[i], C_H, k_lin,
                             gap_k[i - n_c] if gap else 0.0, gap_c[i - n_c] if gap else 0.0,
                             smooth, g_over_bdt, gap)


@njit
def run_newmark(dt, beta, gamma, tol, max_iter,
                # track
                ub, bw, indptr, indices, kdata, cdata, Zw, W,
                u_t, v_t, a_t,
                # gaps (ballast under partially supported sleepers)
                gap_top, gap_bot, gap_k, gap_c, gap_s, gap_cols, gap_smooth,
                # vehicle
                Kv, Cv, Sv_inv, grav, pitch, u_v, v_v, a_v,
                # wheels
                wheel_dof, presc_load, wdofs, wN, wh, offset,
                law, C_H, k_lin, ax,
                # outputs
                sens_dofs, sens_N, sens_u, sens_v, sens_a, force_out, gapf_out, veh_out,
                env_dofs, env_max, env_min, iters_out):
    n_t = u_t.shape[0]
    n_v = u_v.shape[0]
    n_w = wheel_dof.shape[0]
    n_g = gap_top.shape[0]
    n_steps = offset.shape[0] - 1
    n_s = sens_dofs.shape[0]
    bdt2 = beta * dt * dt
    g_over_bdt = gamma / (beta * dt)
    prescribed = n_v == 0
    n_c = 0 if prescribed else n_w
    n_nl = n_c + n_g
    up_t = np.empty(n_t)
    vp_t = np.empty(n_t)
    a_lin = np.empty(n_t)
    up_v = np.empty(n_v)
    vp_v = np.empty(n_v)
    av_lin = np.empty(n_v)
    tmp_v = np.empty(n_v)
    N = np.empty((n_w, 4))
    dofs = np.zeros((n_w, 4), dtype=np.int64)
    q0 = np.empty(n_nl)
    q = np.zeros(n_nl)
    qp = np.zeros(n_nl)
    qdp = np.zeros(n_nl)
    A = np.zeros((n_nl, n_nl))
    J = np.zeros((n_nl, n_nl))
    R = np.zeros(n_nl)
    dq = np.zeros(n_nl)
    f = np.zeros(n_nl)
    df = np.zeros(n_nl)
    # the Cholesky factor in the layouts the two sweeps read (O(n b), once per call)
    U_col, U_row, inv_diag = factor_layouts(ub, bw)
    first = True
    for n in range(n_steps + 1):
        # ---- where each wheel loads the track (element under it, or an end node)
        for j in range(n_w):
            for a in range(4):
                N[j, a] = wN[n, j, a]
                dofs[j, a] = wdofs[n, j, a]
        if first:
            # step 0 is the initial (static) state: record it, do not integrate
            first = False
        else:
            # ---- predictors
            for i in range(n_t):
                up_t[i] = u_t[i] + dt * v_t[i] + (0.5 - beta) * dt * dt * a_t[i]
                vp_t[i] = v_t[i] + (1.0 - gamma) * dt * a_t[i]
            for i in range(n_v):
                up_v[i] = u_v[i] + dt * v_v[i] + (0.5 - beta) * dt * dt * a_v[i]
                vp_v[i] = v_v[i] + (1.0 - gamma) * dt * a_v[i]
            # ---- linear accelerations (no nonlinear force): S a_lin = F - K u_pred - C v_pred
            csr_two_matvec(indptr, indices, kdata, cdata, up_t, vp_t, a_lin)
            for i in range(n_t):
                a_lin[i] = -a_lin[i]
            if prescribed:
                for j in range(n_w):
                    for a in range(4):
                        a_lin[dofs[j, a]] += N[j, a] * presc_load[j]
            band_forward_substitution(U_col, bw, inv_diag, a_lin)
            band_back_substitution(U_row, bw, inv_diag, a_lin)
            for i in range(n_v):
                s = grav[i] + pitch[i] * ax[n]
                for k in range(n_v):
                    s -= Kv[i, k] * up_v[k] + Cv[i, k] * vp_v[k]
                tmp_v[i] = s
            for i in range(n_v):
                s = 0.0
                for k in range(n_v):
                    s += Sv_inv[i, k] * tmp_v[k]
                av_lin[i] = s
            # ---- closures without nonlinear force, and the compliance A
            for j in range(n_c):
                wd = wheel_dof[j]
                zw = up_v[wd] + bdt2 * av_lin[wd]
                zwp = up_v[wd]
                wr = 0.0
                wrp = 0.0
                for a in range(4):
                    d = dofs[j, a]
                    wr += N[j, a] * (up_t[d] + bdt2 * a_lin[d])
                    wrp += N[j, a] * up_t[d]
                q0[j] = zw - wr - offset[n, j]
                qp[j] = zwp - wrp - offset[n, j]
                for k in range(j, n_c):
                    s = Sv_inv[wd, wheel_dof[k]]
                    for a in range(4):
                        for b in range(4):
                            s += N[j, a] * N[k, b] * _sinv(Zw, W, dofs[j, a], dofs[k, b])
                    A[j, k] = bdt2 * s
                    A[k, j] = bdt2 * s
                A[j, j] += wh[n, j]          # the static track beyond an end (0 on the rail)
            for g in range(n_g):
                i = n_c + g
                top, bot = gap_top[g], gap_bot[g]
                qt = up_t[top] + bdt2 * a_lin[top]
                qb = 0.0 if bot < 0 else up_t[bot] + bdt2 * a_lin[bot]
                q0[i] = qt - qb - gap_s[g]
                qp[i] = up_t[top] - (0.0 if bot < 0 else up_t[bot]) - gap_s[g]
                qdp[i] = vp_t[top] - (0.0 if bot < 0 else vp_t[bot])
                for g2 in range(g, n_g):
                    i2 = n_c + g2
                    s = gap_cols[g2, top] - (0.0 if bot < 0 else gap_cols[g2, bot])
                    A[i, i2] = bdt2 * s
                    A[i2, i] = bdt2 * s
                for j in range(n_c):
                    s = 0.0
                    for a in range(4):
                        s -= N[j, a] * gap_cols[g, dofs[j, a]]
                    A[j, i] = bdt2 * s
                    A[i, j] = bdt2 * s
            # ---- Newton on q - q0 + A phi(q) = 0
            for i in range(n_nl):
                q[i] = q0[i] if q[i] > q0[i] else q[i]
            converged = n_nl == 0
            it = 0
            while not converged and it < max_iter:
                it += 1
                _forces(law, q, qdp, qp, C_H, k_lin, gap_k, gap_c, gap_smooth, g_over_bdt, n_c, n_nl, f, df)
                for i in range(n_nl):
                    s = q[i] - q0[i]
                    for k in range(n_nl):
                        s += A[i, k] * f[k]
                        J[i, k] = A[i, k] * df[k]
                    J[i, i] += 1.0
                    R[i] = -s
                _dense_solve(J, R, n_nl, dq)
                step = 0.0
                for i in range(n_nl):
                    q[i] += dq[i]
                    if abs(dq[i]) > step:
                        step = abs(dq[i])
                converged = step < tol
            if not converged:
                iters_out[n] = it
                return 2, n, 0
            iters_out[n] = it
            _forces(law, q, qdp, qp, C_H, k_lin, gap_k, gap_c, gap_smooth, g_over_bdt, n_c, n_nl, f, df)
            # ---- accelerations with the nonlinear forces, then the Newmark update
            for j in range(n_c):
                if f[j] != 0.0:
                    for a in range(4):
                        d = dofs[j, a]
                        w = N[j, a] * f[j]
                        lo = d - W if d - W > 0 else 0
                        hi = d + W if d + W < n_t - 1 else n_t - 1
                        for r in range(lo, hi + 1):
                            a_lin[r] += w * Zw[d, r - d + W]
                wd = wheel_dof[j]
                for i in range(n_v):
                    av_lin[i] -= Sv_inv[i, wd] * f[j]
            for g in range(n_g):
                fg = f[n_c + g]
                if fg != 0.0:
                    for r in range(n_t):
                        a_lin[r] -= gap_cols[g, r] * fg
            for i in range(n_t):
                a_t[i] = a_lin[i]
                u_t[i] = up_t[i] + bdt2 * a_t[i]
                v_t[i] = vp_t[i] + gamma * dt * a_t[i]
            for i in range(n_v):
                a_v[i] = av_lin[i]
                u_v[i] = up_v[i] + bdt2 * a_v[i]
                v_v[i] = vp_v[i] + gamma * dt * a_v[i]
        # ---- outputs
        for s in range(n_s):
            su = 0.0
            sv = 0.0
            sa = 0.0
            for a in range(4):
                d = sens_dofs[s, a]
                su += sens_N[s, a] * u_t[d]
                sv += sens_N[s, a] * v_t[d]
                sa += sens_N[s, a] * a_t[d]
            sens_u[s, n] = su
            sens_v[s, n] = sv
            sens_a[s, n] = sa
        bad = False
        for j in range(n_w):
            if prescribed:
                force_out[j, n] = presc_load[j]
            else:
                force_out[j, n] = f[j] if n > 0 else force_out[j, 0]
                if not np.isfinite(force_out[j, n]):
                    bad = True
        for g in range(n_g):
            if n > 0:
                gapf_out[g, n] = f[n_c + g]
        for i in range(n_v):
            veh_out[i, n] = u_v[i]
            if not np.isfinite(u_v[i]):
                bad = True
        for k in range(env_dofs.shape[0]):
            w = u_t[env_dofs[k]]
            if w > env_max[k]:
                env_max[k] = w
            if w < env_min[k]:
                env_min[k] = w
            if not np.isfinite(w):
                bad = True
        if bad:
            return 1, n, 0
    return 0, n_steps, 0
