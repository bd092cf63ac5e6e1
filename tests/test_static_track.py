"""Static rail deflection: Winkler closed form, an exact discrete-support calculation, ends."""
from dataclasses import replace

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from railedu import boef, presets
from railedu.track import (Defect, assemble_track, equivalent_winkler_modulus_N_per_m2,
                           static_point_stiffness_N_per_m, support_stiffness_N_per_m)

P = 100e3  # N, a wheel load


def rail_deflection_line(track, x_load):
    """Static rail deflection at the rail nodes under a point load P at x_load (K u = N P)."""
    m = assemble_track(track)
    dofs, N = m.load_vector(x_load)
    f = np.zeros(m.n_dof)
    f[dofs] = N * P
    u = spla.spsolve(m.K.tocsc(), f)
    return m, u


def winkler_track(epb, n_sleepers=60):
    return presets.winkler_teaching_track(elements_per_bay=epb, n_sleepers=n_sleepers)


def test_winkler_static_converges_to_closed_form():
    """Hermite elements on a consistent Winkler bed converge to w = P beta / 2k under the load.

    The error falls as h^4 for the deflection of cubic elements; we check the fitted rate
    (> 3.5) and that 2 elements per bay are already within 1 % (the issue's requirement).
    """
    errs, hs = [], []
    for epb in (1, 2, 4, 8):
        tr = winkler_track(epb)
        x0 = tr.sleeper_x_m(30) + 0.5 * tr.sleeper_spacing_m / epb * (epb % 2)  # a node, mid-track
        m, u = rail_deflection_line(tr, x0)
        w_fe = u[m.rail_w_dof][np.argmin(abs(m.node_x_m - x0))]
        w_exact = boef.static_deflection_m(0.0, P, tr.rail.EI_Nm2, tr.winkler_modulus_N_per_m2)
        errs.append(abs(w_fe - w_exact) / w_exact)
        hs.append(m.element_length_m)
    assert errs[1] < 0.01, errs                      # issue 2: within 1 % on a continuous bed
    rate = np.polyfit(np.log(hs[:3]), np.log(errs[:3]), 1)[0]
    assert rate > 3.5, (rate, errs)                  # cubic elements: O(h^4) for w


def test_winkler_deflection_line_matches_closed_form():
    """The whole deflection line (not only the peak) within 1 % of the peak, 4 elements per bay."""
    tr = winkler_track(4)
    x0 = tr.sleeper_x_m(30)
    m, u = rail_deflection_line(tr, x0)
    w = u[m.rail_w_dof]
    w_exact = boef.static_deflection_m(m.node_x_m - x0, P, tr.rail.EI_Nm2, tr.winkler_modulus_N_per_m2)
    assert np.max(np.abs(w - w_exact)) < 0.01 * w_exact.max()


def exact_discrete_support_deflection(EI, spacing, k_support, x_load, n_each_side, removed=()):
    """Exact deflection under a load over a support, supports at x_load + k a (k = -n..n) less ``removed``."""
    ks = [k for k in range(-n_each_side, n_each_side + 1) if k not in removed]
    return _flexibility_at(EI, np.inf, k_support, x_load + spacing * np.array(ks, float), x_load)


@pytest.mark.parametrize("unsupported", [False, True])
def test_unsupported_sleeper_static_equals_exact_discrete_calculation(unsupported):
    """Point load over the 30th sleeper of zakeri2020, full and with sleeper 30 unsupported.

    Hermite elements are exact for a rail loaded and supported only at nodes, so the FE
    deflection must equal the flexibility-method solution to round-off (1e-7 relative: the
    end impedance stands for 45 characteristic lengths of track, exp(-45) negligible, and
    the dense flexibility system of ~120 supports is solved to ~1e-10).
    """
    tr = presets.zakeri2020_track()
    if unsupported:
        tr = replace(tr, defects=(Defect("unsupported_sleeper", sleeper=30),))
    x0 = tr.sleeper_x_m(30)
    m, u = rail_deflection_line(tr, x0)
    w_fe = u[m.rail_w_dof[m.sleeper_node[29]]]
    w_exact = exact_discrete_support_deflection(tr.rail.EI_Nm2, tr.sleeper_spacing_m,
                                                support_stiffness_N_per_m(tr), x0, 60,
                                                removed=(0,) if unsupported else ())
    assert w_fe == pytest.approx(w_exact, rel=1e-7)


def test_static_unsupported_ratio_is_large_with_seed_stiffnesses():
    """With 002's stiffnesses, a sleeper without ballast raises the static deflection by far more
    than 002's 13 % (the validation report explains the difference)."""
    tr = presets.zakeri2020_track()
    _, u_full = rail_deflection_line(tr, tr.sleeper_x_m(30))
    tr_u = replace(tr, defects=(Defect("unsupported_sleeper", sleeper=30),))
    m, u_uns = rail_deflection_line(tr_u, tr.sleeper_x_m(30))
    d = m.rail_w_dof[m.sleeper_node[29]]
    assert u_uns[d] / u_full[d] > 1.3


def test_discrete_support_differs_from_winkler_by_a_stated_amount():
    """Discrete supports vs the equivalent Winkler bed k = k_s / a (002 track, beta a = 0.75).

    Over a sleeper the discrete track is stiffer than the smeared bed, at mid-span softer;
    both within 5 % of Winkler (the smeared bed is a good model while beta a < pi / 4).
    """
    tr = presets.zakeri2020_track()
    k = equivalent_winkler_modulus_N_per_m2(tr)
    w_wink = boef.static_deflection_m(0.0, P, tr.rail.EI_Nm2, k)
    m = assemble_track(tr)
    w_on = P / static_point_stiffness_N_per_m(m, tr.sleeper_x_m(30))
    w_mid = P / static_point_stiffness_N_per_m(m, tr.sleeper_x_m(30) + 0.3)
    assert w_on < w_wink < w_mid
    assert abs(w_on / w_wink - 1) < 0.05 and abs(w_mid / w_wink - 1) < 0.05


def test_ends_neither_stiffen_nor_soften_the_track():
    """Static point stiffness at the rail ends equals the middle's (semi-infinite end impedance),
    while a free end is about 4 times softer (semi-infinite Winkler beam: w(0) = 2 P beta / k)."""
    tr = presets.zakeri2020_track()
    m = assemble_track(tr)
    k_mid = static_point_stiffness_N_per_m(m, tr.sleeper_x_m(30))
    for x in (0.0, tr.length_m):
        assert static_point_stiffness_N_per_m(m, x) == pytest.approx(k_mid, rel=1e-6)
    free = assemble_track(replace(tr, end_treatment="free"))
    ratio = static_point_stiffness_N_per_m(free, tr.sleeper_x_m(30)) / static_point_stiffness_N_per_m(free, 0.0)
    assert 1.8 < ratio < 4.5       # discrete supports at the very end: between 2 and the Winkler 4


def test_timoshenko_rail_on_discrete_supports_equals_exact_calculation():
    """The shear-deformable element (interdependent interpolation) is exact for nodal loads too.

    Load at mid-span (a node with 2 elements per bay).  With kappa G A of a UIC60-like rail
    (kappa = 0.4) the shear adds about P / (4 kappa G A beta) ~ 8 % here: Timoshenko matters
    for a concentrated load, and far more at short wavelengths (notebook 02, railedu.derive).
    """
    tr = replace(presets.zakeri2020_track(), beam="timoshenko")
    x0 = tr.sleeper_x_m(30) + 0.3
    m, u = rail_deflection_line(tr, x0)
    w_fe = u[m.rail_w_dof][np.argmin(abs(m.node_x_m - x0))]
    xs = tr.sleeper_x_m(30) + tr.sleeper_spacing_m * np.arange(-60, 61)
    w_exact = _flexibility_at(tr.rail.EI_Nm2, tr.rail.shear_stiffness_N, support_stiffness_N_per_m(tr), xs, x0)
    assert w_fe == pytest.approx(w_exact, rel=1e-7)
    w_eb = _flexibility_at(tr.rail.EI_Nm2, np.inf, support_stiffness_N_per_m(tr), xs, x0)
    assert 1.03 < w_fe / w_eb < 1.15


def _flexibility_at(EI, kGA, k, xs, x_load):
    """Independent exact solution: rail on point springs k at xs, load P at x_load.

    A free beam under point forces F_j at x_j (their sum and moment zero) deflects as
    w(x) = sum_j F_j g(x - x_j) + c0 + c1 x with g(r) = |r|^3 / (12 EI) - |r| / (2 kappa G A)
    (bending, and shear for a Timoshenko rail: shear force -F sgn(r) / 2, slope V / kappa G A).  The support forces are F_j = -k w(x_j);
    with the load they give a linear system for (F_j, c0, c1).  This is the flexibility
    method, a different route from the finite elements it checks.
    """
    def green(r):
        return np.abs(r) ** 3 / (12 * EI) - np.abs(r) / (2 * kGA)
    n = len(xs)
    A = np.zeros((n + 2, n + 2))
    b = np.zeros(n + 2)
    A[:n, :n] = np.eye(n) / k + green(xs[:, None] - xs[None, :])
    A[:n, n], A[:n, n + 1] = 1.0, xs
    b[:n] = -P * green(xs - x_load)
    A[n, :n], b[n] = 1.0, -P
    A[n + 1, :n], b[n + 1] = xs, -P * x_load
    sol = np.linalg.solve(A, b)
    return float(np.sum(sol[:n] * green(x_load - xs)) + sol[n] + sol[n + 1] * x_load)


def test_sleeper_at_inverts_sleeper_x_m():
    """Position -> nearest sleeper is the inverse of sleeper -> position, also a third of a bay off."""
    tr = presets.zakeri2020_track()
    a = tr.sleeper_spacing_m
    for k in (1, 2, 30, tr.n_sleepers):
        assert tr.sleeper_at(tr.sleeper_x_m(k)) == k
        assert tr.sleeper_at(tr.sleeper_x_m(k) + a / 3) == k
