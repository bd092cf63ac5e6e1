"""The straightforward time-step loop, kept as the benchmark's baseline and as a cross-check.

Same physics as railedu.newmark, none of its economy: the coupled system is stored as
dense matrices (track and vehicle together, n = n_track + n_vehicle), and every Newton
iteration of every time step assembles and solves the whole bordered system with
numpy.linalg.solve, O(n^3).  Newmark-beta in acceleration form (002 Eqs. 23-24) with the
indentations d_j of the wheel contacts as extra unknowns:

    S a + sum_j c_j phi(d_j) = F - C v_pred - K u_pred,      S = M + gamma dt C + beta dt^2 K
    c_j^T (u_pred + beta dt^2 a) - s_j - h_j phi(d_j) - d_j = 0

c_j the closure vector of wheel j (+1 on its wheel DOF, -N(x_j) on the rail DOFs under it),
s_j its offset (irregularity), h_j the static compliance of the track beyond an end (0 on
the rail), phi the contact law.  Newton on (a, d) with the exact Jacobian, converged to
``tol`` [m] in d.  Nothing is windowed, factorised once or compiled, so it is slow but
easy to check: tests require it to give the fast solver's answer.
Not supported: ballast gaps (partially supported sleepers) and the rigid contact law.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from railedu.solver import prepare, quasi_static_start
from railedu.static import static_equilibrium


@dataclass(frozen=True)
class BaselineResult:
    """u (n_steps + 1, n) displacements of all DOFs [m or rad] (track first, then vehicle);
    a (n_steps + 1, n) accelerations; contact_force_N (n_w, n_steps + 1); wall_s; n_dof; n_steps."""
    u: np.ndarray
    a: np.ndarray
    contact_force_N: np.ndarray
    wall_s: float
    n_dof: int
    n_steps: int


def _law(law: int, C_H: float, k_lin: float, d: float):
    """Force phi(d) [N] and dphi/dd [N/m] of the contact law (0 hertz, 1 linear), 0 when separated."""
    if d <= 0.0:
        return 0.0, 0.0
    if law == 0:
        return C_H * d ** 1.5, 1.5 * C_H * d ** 0.5
    return k_lin * d, k_lin


def simulate_dense(sc, n_steps: int | None = None, tol: float = 1e-13, max_iter: int = 50) -> BaselineResult:
    """Integrate the scenario with the dense loop above (first ``n_steps`` steps, or all)."""
    import time
    t0 = time.perf_counter()
    system, kin, n_all = prepare(sc)
    n_steps = n_all if n_steps is None else min(n_steps, n_all)
    if len(system.track_model.gap_top_dof):
        raise NotImplementedError("the baseline loop has no ballast gaps (partially supported sleepers)")
    if sc.contact.law == "rigid":
        raise NotImplementedError("the baseline loop has no rigid contact law")
    st = static_equilibrium(system, 0)
    tm, vm = system.track_model, system.vehicle_model
    n_t, n_v, n_w = tm.n_dof, vm.n_dof, vm.n_wheels
    n = n_t + n_v
    s = sc.solver
    dt, beta, gamma = s.dt_s, s.beta, s.gamma
    M = sp.block_diag([tm.M, sp.csr_matrix(vm.M)]).toarray() if n_v else tm.M.toarray()
    C = sp.block_diag([tm.C, sp.csr_matrix(vm.C)]).toarray() if n_v else tm.C.toarray()
    K = sp.block_diag([tm.K, sp.csr_matrix(vm.K)]).toarray() if n_v else tm.K.toarray()
    S = M + gamma * dt * C + beta * dt * dt * K
    u_t, v_t, a_t, u_v, v_v, a_v = quasi_static_start(system, st, dt, n_all)   # as the fast solver starts
    u = np.concatenate([u_t, u_v])
    v = np.concatenate([v_t, v_v])
    a = np.concatenate([a_t, a_v])
    U = np.zeros((n_steps + 1, n))
    A = np.zeros((n_steps + 1, n))
    force = np.zeros((n_w, n_steps + 1))
    U[0], A[0] = u, a
    force[:, 0] = st.contact_force_N
    d = np.zeros(n_w)
    for step in range(1, n_steps + 1):
        up = u + dt * v + (0.5 - beta) * dt * dt * a
        vp = v + (1.0 - gamma) * dt * a
        F = np.zeros(n)
        Cmat = np.zeros((n, 0))
        if n_v:
            F[n_t:] = vm.gravity_N + vm.pitch_per_acceleration * kin.acceleration_ms2[step]
            Cmat = np.zeros((n, n_w))
            for j in range(n_w):
                Cmat[n_t + vm.wheel_dof[j], j] = 1.0
                np.add.at(Cmat[:, j], system.wheel_dofs[step, j], -system.wheel_N[step, j])
        else:
            for j in range(n_w):
                np.add.at(F, system.wheel_dofs[step, j], system.wheel_N[step, j] * vm.prescribed_load_N[j])
        r_lin = F - C @ vp - K @ up
        h = system.wheel_h[step] if n_v else np.zeros(0)
        off = system.offset[step]
        n_c = Cmat.shape[1]
        x = np.concatenate([a, d[:n_c]])
        for _ in range(max_iter):
            a_try, d_try = x[:n], x[n:]
            f = np.zeros(n_c)
            df = np.zeros(n_c)
            for j in range(n_c):
                f[j], df[j] = _law(system.law, system.C_H, system.k_lin, d_try[j])
            R = np.concatenate([S @ a_try + Cmat @ f - r_lin,
                                Cmat.T @ (up + beta * dt * dt * a_try) - off[:n_c] - h * f - d_try])
            J = np.zeros((n + n_c, n + n_c))
            J[:n, :n] = S
            J[:n, n:] = Cmat * df
            J[n:, :n] = beta * dt * dt * Cmat.T
            J[n:, n:] = -np.diag(1.0 + h * df)
            dx = np.linalg.solve(J, -R)
            x = x + dx
            if n_c == 0 or np.max(np.abs(dx[n:])) < tol:
                break
        else:
            raise RuntimeError(f"baseline Newton did not converge at step {step}")
        a, d = x[:n], x[n:]
        u = up + beta * dt * dt * a
        v = vp + gamma * dt * a
        U[step], A[step] = u, a
        if n_v:
            force[:, step] = [_law(system.law, system.C_H, system.k_lin, dj)[0] for dj in d]
        else:
            force[:, step] = vm.prescribed_load_N
    return BaselineResult(U, A, force, time.perf_counter() - t0, n, n_steps)
