"""Evidence for a model: Gaussian likelihood with a discrepancy term, and an information criterion.

The believed track is never the real one: sleeper to sleeper the support scatters by
about 15 %, pads by about 25 %, axle loads by a few per cent, and the clock and speed of a
recording are known only to within the alignment.  These are modelled as a prior, not as
findings.  Their effect on the channels is linear to first order,

    y = f(theta) + J delta + e,    delta ~ N(0, diag(s^2)),    e_c ~ N(0, sigma_c^2 / nu_c)

with J (n_samples, n_delta) the sensitivities d y / d delta from the quasi-static surrogate
(columns: each sleeper's support and pad log-stiffness near the sensors, their common
mean (the believed track stiffness is itself known to about 15 %), each axle's
log-load, the model's deflection level, the rail's shear flexibility (the quasi-static
Timoshenko minus Euler-Bernoulli prediction: a real rail shears, prior sd 1 from none to
twice a Timoshenko rail's), a time shift, a speed scale, and a free offset and drift per
channel), s the prior
standard deviations in ``PRIOR``, sigma_c the misfit level of channel c (at least its
noise and ``FLOOR_REL`` of its signal) and nu_c = n_eff_c / n_c the share of independent
samples in its correlated residual.  For a candidate theta,

    -2 log L = min over delta, sigma of  sum_c [nu_c |r_c - J_c delta|^2 / sigma_c^2 + n_eff_c ln sigma_c^2]
               + delta^T diag(1/s^2) delta,                 r_c = y_c - f_c(theta)

(alternating: ridge solve for delta, then sigma_c^2 = RSS_c / n_c).  A hypothesis with p
more parameters is worth adding when

    Delta BIC = (-2 log L)_before - (-2 log L)_after - p ln(n_eff) > ACCEPT_DELTA_BIC.

n_eff_c = n_c / tau_c with tau_c = 1 + 2 sum_k rho_k the integrated autocorrelation of the
baseline residual (summed while rho_k > 0.05).  ACCEPT_DELTA_BIC is calibrated on simulated
healthy tracks with scatter (benchmarks/diagnose_benchmark.py --calibrate) so that at most
about 5 % of them raise a finding.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from railedu.vehicle import vehicle_model
from railedu.diagnose import quasistatic
from railedu.diagnose.align import lowpass_channels

#: Prior standard deviations of the discrepancy terms (log factors are natural logs).
PRIOR = {"support": 0.15, "pad": 0.25, "load": 0.04, "time_s": 0.005, "speed": 0.03, "offset": 1e3, "drift": 1e3,
         "global_support": 0.15, "global_pad": 0.15, "global_load": 0.15,
         "rail_shear": 1.0}
FLOOR_REL = 0.01
#: Calibrated on healthy simulated tracks (see the module docstring and docs/diagnosis.md).
ACCEPT_DELTA_BIC = 45.0
#: First-round thresholds of hypotheses whose null Delta BIC stayed far below the common one on
#: the calibration tracks (seeds 900-919: largest -17.3 soft spot, -4.0 before the refinement of
#: railedu.diagnose.refine; -4.8 unsupported sleeper; speed change, vehicle layout and corrugation
#: no candidate at all; pad 20.4 and axle load 8.9 keep the common 45).  20 is more than 20
#: above every one of them (Delta BIC 10 is already "very strong" evidence).
ACCEPT_DELTA_BIC_ROUND_ONE = {"soft_spot": 20.0, "unsupported_sleeper": 20.0, "speed_change": 20.0,
                              "vehicle_layout": 20.0, "sensor_gain": 90.0}
#: A sensor's gain, every round, from 90: with the model's deflection level free, "sensor A reads too
#: little" mimics "something local deepens the basin under sensor B" (benchmark 707: an unsupported
#: sleeper taken for a gain of 0.61 at 67, its own solver Delta BIC 37), and a healthy track gave 46.5
#: (null-503, gain 1.11); 90 is more than 20 above both.  Gain faults of 25 % and more score 93-192.
#: Later rounds: the support hypotheses from 30.  With their candidates screened from 5, the false
#: later-round ones on 40 single-effect tracks (seeds 1100-1139, --calibrate-later 40) scored at most
#: 7.4 (unsupported sleeper) and 4.1 (soft spot): 30 is more than 20 above, as in round one.
ACCEPT_DELTA_BIC_LATER = {"soft_spot": 30.0, "unsupported_sleeper": 30.0, "sensor_gain": 90.0}
SCATTER_REACH_M = 3.0
#: A channel that the believed model (with its discrepancy terms fitted) leaves with a relative RMS
#: residual above this is dominated by model-form error (e.g. another simulator's beam theory in
#: rail accelerations); see ``restrict_to_adequate``.
ADEQUATE_REL_RMS = 0.5


@dataclass(frozen=True)
class Scorer:
    """Precomputed pieces of the evidence (see the module docstring).

    J[c] (n_use_c, p) per channel, G[c] = J[c]^T J[c]; labels (p,): what each column is;
    prior_precision (p,); n_eff (n_c,), n_use (n_c,), floor (n_c,).
    """
    J: tuple
    G: tuple
    labels: tuple
    prior_precision: np.ndarray
    n_eff: np.ndarray
    n_use: np.ndarray
    floor: np.ndarray
    usable: np.ndarray

    @property
    def n_eff_total(self) -> float:
        return float(self.n_eff.sum())

    def evaluate(self, problem, prediction: np.ndarray, iterations: int = 8):
        """(-2 log L, delta, sigma (n_c,), RSS (n_c,)) of a prediction (n_c, n_w)."""
        r = [(problem.y[c] - prediction[c])[self.usable[c]] for c in range(problem.n_channels)]
        b = [Jc.T @ rc for Jc, rc in zip(self.J, r)]
        rr = np.array([rc @ rc for rc in r])
        nu = self.n_eff / self.n_use
        sig2 = np.maximum(rr / self.n_use, self.floor**2)
        lam = self.prior_precision
        delta = np.zeros(len(lam))
        for _ in range(iterations):
            w = nu / sig2
            A = np.diag(lam) + sum(wc * Gc for wc, Gc in zip(w, self.G))
            rhs = sum(wc * bc for wc, bc in zip(w, b))
            delta = np.linalg.solve(A, rhs)
            rss = np.array([rr[c] - 2 * delta @ b[c] + delta @ self.G[c] @ delta for c in range(len(rr))])
            rss = np.maximum(rss, 1e-30)
            sig2 = np.maximum(rss / self.n_use, self.floor**2)
        obj = float(np.sum(nu * rss / sig2 + self.n_eff * np.log(sig2)) + delta @ (lam * delta))
        return obj, delta, np.sqrt(sig2), rss

    def objective(self, problem, prediction) -> float:
        return self.evaluate(problem, prediction)[0]

    def delta_bic(self, obj_before: float, obj_after: float, n_params: int) -> float:
        return obj_before - obj_after - n_params * np.log(self.n_eff_total)


def integrated_autocorrelation(r: np.ndarray, max_lag: int | None = None) -> float:
    """tau = 1 + 2 sum_k rho_k, summed while rho_k > 0.05 (a correlated residual has tau >> 1)."""
    r = r - r.mean()
    n = len(r)
    if n < 8 or not np.any(r):
        return 1.0
    f = np.fft.rfft(r, 2 * n)
    ac = np.fft.irfft(f * np.conj(f))[:n]
    ac /= ac[0]
    tau = 1.0
    for k in range(1, max_lag or n // 4):
        if ac[k] <= 0.05:
            break
        tau += 2 * ac[k]
    return float(tau)


def _columns(problem, base_model, predict_qs):
    """Sensitivity columns (n_c, n_w) each, with labels and prior sigmas."""
    q0 = predict_qs(problem, base_model)
    cols, labels, sig = [], [], []
    dt = problem.recording.dt_s
    dq = np.gradient(q0, dt, axis=1)
    t = problem.t_s - problem.t_s.mean()
    cols.append(dq)
    labels.append("time shift [s]")
    sig.append(PRIOR["time_s"])
    cols.append(dq * t[None, :])
    labels.append("speed scale [-]")
    sig.append(PRIOR["speed"])
    track = base_model.scenario.track
    a = track.sleeper_spacing_m
    near = [k for k in range(1, track.n_sleepers + 1)
            if np.min(np.abs(problem.x_m - (k - 1) * a)) <= SCATTER_REACH_M]
    step = 0.1
    for kind, attr in (("support", "ballast_k_factors"), ("pad", "pad_k_factors")):
        glob = 0.0
        for k in near:
            f = np.ones(track.n_sleepers)
            if getattr(track, attr) is not None:
                f = np.array(getattr(track, attr), float)
            f[k - 1] *= np.exp(step)
            kw = {attr: tuple(f)}
            if kind == "support":
                g = np.ones(track.n_sleepers) if track.subgrade_k_factors is None else np.array(track.subgrade_k_factors)
                g[k - 1] *= np.exp(step)
                kw["subgrade_k_factors"] = tuple(g)
            m = replace(base_model, scenario=replace(base_model.scenario, track=replace(track, **kw)))
            cols.append((predict_qs(problem, m) - q0) / step)
            glob = glob + cols[-1]
            labels.append(f"{kind} log-stiffness, sleeper {k}")
            sig.append(PRIOR[kind])
        # the believed mean stiffness itself is uncertain: a column moving all near sleepers together
        cols.append(glob)
        labels.append(f"{kind} log-stiffness, all sleepers near the sensors")
        sig.append(PRIOR["global_" + kind])
    # a real rail shears: the believed Euler-Bernoulli rail misses the local extra deflection under
    # each wheel (one column, coefficient 1 = a Timoshenko rail; tests/test_diagnose_units.py)
    if track.beam == "euler_bernoulli" and PRIOR["rail_shear"] > 0:
        shear = replace(base_model, scenario=replace(base_model.scenario, track=replace(track, beam="timoshenko")))
        cols.append(predict_qs(problem, shear) - q0)
        labels.append("rail shear flexibility (Timoshenko minus Euler-Bernoulli)")
        sig.append(PRIOR["rail_shear"])
    vm = vehicle_model(base_model.scenario.vehicle)
    il = quasistatic.influence_lines(track, problem.quantities, problem.x_m)
    from railedu.diagnose.problem import wheel_positions
    xw = wheel_positions(problem, base_model.kin, vm.axle_offsets_m)
    fs = 1.0 / dt
    for j in range(vm.n_wheels):
        P = np.zeros(vm.n_wheels)
        P[j] = vm.static_wheel_load_N[j]
        y = quasistatic.channel_values(il, xw, P, dt)
        cols.append(lowpass_channels(y, problem.cutoff_hz, fs))
        labels.append(f"log-load, axle {j + 1}")
        sig.append(PRIOR["load"])
    # the deflection level of the believed model as a whole (its load, the sensors' gain): one column
    cols.append(sum(cols[-vm.n_wheels:]))
    labels.append("log-load, all axles (model deflection level)")
    sig.append(PRIOR["global_load"])
    return cols, labels, sig


def build_scorer(problem, base_model, baseline_prediction, predict_qs) -> Scorer:
    """The Scorer of a problem, with sensitivities taken at ``base_model`` (see the docstring)."""
    cols, labels, sig = _columns(problem, base_model, predict_qs)
    n_c = problem.n_channels
    t = np.linspace(-1.0, 1.0, len(problem.t_s))
    J, G, n_use, floor = [], [], [], []
    extra_labels, extra_sig = [], []
    for c in range(n_c):
        extra_labels += [f"offset {problem.channels[c]}", f"drift {problem.channels[c]}"]
        extra_sig += [PRIOR["offset"], PRIOR["drift"]]
    for c in range(n_c):
        u = problem.usable[c]
        Jc = np.column_stack([col[c][u] for col in cols])
        E = np.zeros((u.sum(), 2 * n_c))
        E[:, 2 * c] = 1.0
        E[:, 2 * c + 1] = t[u]
        Jc = np.column_stack([Jc, E])
        J.append(Jc)
        G.append(Jc.T @ Jc)
        n_use.append(u.sum())
        floor.append(max(problem.noise[c], FLOOR_REL * float(np.sqrt(np.mean(problem.y[c][u] ** 2)))))
    prec = 1.0 / np.array(sig + extra_sig) ** 2
    provisional = Scorer(tuple(J), tuple(G), tuple(labels + extra_labels), prec, np.array(n_use, float),
                         np.array(n_use, float), np.array(floor), problem.usable)
    _, delta, _, _ = provisional.evaluate(problem, baseline_prediction)
    n_eff = []
    for c in range(n_c):
        u = problem.usable[c]
        r = (problem.y[c] - baseline_prediction[c])[u] - J[c] @ delta
        n_eff.append(max(n_use[c] / integrated_autocorrelation(r), 4.0))
    return replace(provisional, n_eff=np.array(n_eff))


def with_discrepancy(scorer, problem, prediction) -> np.ndarray:
    """The prediction with its discrepancy terms fitted, f + J delta (support and pad scatter,
    load and level, time shift, speed scale, offset and drift per channel), at the usable
    samples; elsewhere the prediction itself.  (n_c, n_w)."""
    _, delta, _, _ = scorer.evaluate(problem, prediction)
    out = np.array(prediction, float)
    for c in range(problem.n_channels):
        out[c][scorer.usable[c]] += scorer.J[c] @ delta
    return out


def relative_residuals(scorer, problem, prediction) -> np.ndarray:
    """Per channel: RMS of the residual left after the discrepancy terms are fitted, over the RMS of
    the recorded signal (n_c,).  Near 1: the model reproduces nothing of that channel."""
    fit = with_discrepancy(scorer, problem, prediction)
    out = []
    for c in range(problem.n_channels):
        u = scorer.usable[c]
        y = problem.y[c][u]
        out.append(float(np.sqrt(np.mean((y - fit[c][u]) ** 2)) / max(np.sqrt(np.mean(y**2)), 1e-300)))
    return np.array(out)


def restrict_to_adequate(scorer, problem, prediction):
    """(scorer, kept (n_c,) bool): the scorer that judges the quasi-static hypotheses.

    A support, pad, load, speed or layout effect changes every channel's prediction a little.
    On a channel that the believed model cannot reproduce at all (relative residual above
    ADEQUATE_REL_RMS: model-form error, not noise), that small change is scored against a
    residual of the size of the signal itself, and the log-likelihood swings by tens of units
    either way whatever the effect's merit.  Such channels are given weight zero for these
    hypotheses (their share of effective samples set to 0); deflection channels are always kept,
    and when nothing would be left the scorer is returned unchanged.  Wheel flats and corrugation
    live in the accelerations and are judged on every channel."""
    rel = relative_residuals(scorer, problem, prediction)
    defl = np.array([q.endswith("deflection_mm") for q in problem.quantities])
    keep = defl | (rel <= ADEQUATE_REL_RMS)
    if keep.all() or not keep.any():
        return scorer, np.ones(problem.n_channels, bool)
    return replace(scorer, n_eff=np.where(keep, scorer.n_eff, 0.0)), keep
