"""Cross-validation: does an effect also explain data it was not fitted to?

The information criterion of railedu.diagnose.select judges an effect on all the data at
once.  Cross-validation asks a second question: with the data split into folds, and every
free term of the model fitted on all folds but one, does the effect lower the misfit of
the fold that was held out?  An effect that only absorbs the model-form error of a few
samples (a line of the other simulator's mesh, the shear cusp of a Timoshenko rail under
one axle) fails that test even when its Delta BIC is large.

Folds are *passages* (the samples nearest to each axle as it passes the sensors) and,
with two or more deflection channels, *channels* (leave one deflection channel out).  For one fold the held-out
score is

    S = sum_c [ nu_c |r_c,h - J_c,h delta_t|^2 / sigma_c,t^2 + nu_c n_c,h ln sigma_c,t^2 ]

with delta_t (the discrepancy terms of the Scorer) and sigma_c,t (misfit levels) fitted on
the training folds only; r = y - f is the residual of the model judged.  The candidate is
scored with the *base model's* sigma_c,t: a candidate that fits the training folds better
must not be charged for a residual of the held-out fold that neither model explains (a
wheel flat's impacts under the one held-out axle would otherwise weigh against every
support candidate, because its smaller training sigma scales that residual up).  The candidate
itself is the base model plus its change d = f_cand - f_base times an amplitude alpha that is
*refitted on the training folds* (one more column of J, alpha ~ N(0, ``AMPLITUDE_PRIOR_SD``^2)),
so nothing the held-out fold says about the effect reaches its own prediction.  The
effect's discrete structure (which sleeper, which wavelength) is that of the full fit.

An effect that lives in one fold only (a wheel flat striking under one axle, a change seen
by one channel) cannot be tested by that split: the training folds know nothing of it.
Such a split is reported as not testable (None) when one fold carries more than
``ONE_FOLD_SHARE`` of the change's weighted energy.

    CV gain = sum over folds of S(base) - S(candidate)     (positive: the effect predicts)

The passage of a wheel with a flat in the model is not held out (it stays in every training set):
its impacts respond to the support they strike, and that response was fitted on that passage
alone, so no other passage can predict how a support candidate changes it.  (Fresh pair 1709, a
hanging sleeper under a flat's impacts: the sleeper, Delta BIC 274, failed with -251 on the flat
wheel's passage and a soft spot over it, 97, was kept instead; without that fold +300 and -123.)
Whether a split is testable at all is decided on every fold.

A misfit level never falls below the channel's floor (as in the Scorer).
"""
from __future__ import annotations

import numpy as np

from railedu.vehicle import vehicle_model

AMPLITUDE_PRIOR_SD = 2.0
ONE_FOLD_SHARE = 0.9
ITERATIONS = 6


def passage_folds(problem, model) -> list:
    """One fold per axle: (n_c, n_w) masks of the samples at which that axle is the nearest
    to the channel's sensor.  Fewer than two axles give no passage folds ([])."""
    from railedu.diagnose.problem import wheel_positions
    vm = vehicle_model(model.scenario.vehicle)
    if vm.n_wheels < 2:
        return []
    xw = wheel_positions(problem, model.kin, vm.axle_offsets_m)         # (n_w, n_wheels)
    nearest = np.array([np.argmin(np.abs(xw - x), axis=1) for x in problem.x_m])   # (n_c, n_w)
    return [nearest == j for j in range(vm.n_wheels)]


def channel_folds(problem) -> list:
    """Leave one deflection channel out: fold c holds every sample of deflection channel c
    ([] with fewer than two).  Acceleration channels always stay in training: predicted from
    deflections alone their misfit is the other beam theory's (see docs/diagnosis.md), not
    the effect's."""
    n_c, n_w = problem.y.shape
    defl = [c for c, q in enumerate(problem.quantities) if q.endswith("deflection_mm")]
    if len(defl) < 2:
        return []
    out = []
    for c in defl:
        m = np.zeros((n_c, n_w), bool)
        m[c] = True
        out.append(m)
    return out


def held_out_score(scorer, problem, prediction, folds, sigma_ref, change=None, score_levels=None):
    """(Sum over folds of the held-out score S, the misfit levels the folds were scored with).

    prediction (n_c, n_w): the model judged (the base); sigma_ref (n_c,): the misfit level of a channel
    that is held out as a whole (no training samples of its own: the base model's level on
    all data, the same for base and candidate); change (n_c, n_w) or None: f_cand - f_base,
    whose amplitude is fitted on the training folds of each split; score_levels: the sigma_c,t^2 per
    fold to score with (the base model's, so that base and candidate are scored on one scale).
    """
    n_c = problem.n_channels
    u = scorer.usable
    r = [(problem.y[c] - prediction[c])[u[c]] for c in range(n_c)]
    J = list(scorer.J)
    lam = scorer.prior_precision
    if change is not None:
        J = [np.column_stack([Jc, change[c][u[c]]]) for c, Jc in enumerate(J)]
        lam = np.append(lam, 1.0 / AMPLITUDE_PRIOR_SD**2)
    nu = scorer.n_eff / scorer.n_use
    total, levels = 0.0, []
    for i, fold in enumerate(folds):
        held = [fold[c][u[c]] for c in range(n_c)]
        train = [~h for h in held]
        n_tr = np.array([t.sum() for t in train], float)
        G = [J[c][train[c]].T @ J[c][train[c]] for c in range(n_c)]
        b = [J[c][train[c]].T @ r[c][train[c]] for c in range(n_c)]
        rr = np.array([r[c][train[c]] @ r[c][train[c]] for c in range(n_c)])
        # a channel held out as a whole has no training samples: its level is sigma_ref
        sig2 = np.where(n_tr > 0, np.maximum(rr / np.maximum(n_tr, 1.0), scorer.floor**2), sigma_ref**2)
        delta = np.zeros(len(lam))
        for _ in range(ITERATIONS):
            w = nu / sig2
            A = np.diag(lam) + sum(wc * Gc for wc, Gc in zip(w, G))
            delta = np.linalg.solve(A, sum(wc * bc for wc, bc in zip(w, b)))
            rss = np.array([rr[c] - 2 * delta @ b[c] + delta @ G[c] @ delta for c in range(n_c)])
            sig2 = np.where(n_tr > 0, np.maximum(np.maximum(rss, 0.0) / np.maximum(n_tr, 1.0), scorer.floor**2),
                            sig2)
        if score_levels is not None:
            sig2 = score_levels[i]
        levels.append(sig2)
        for c in range(n_c):
            if not held[c].any():
                continue
            e = r[c][held[c]] - J[c][held[c]] @ delta
            total += nu[c] * (e @ e) / sig2[c] + nu[c] * held[c].sum() * np.log(sig2[c])
    return float(total), levels


def cv_gains(scorer, problem, base_prediction, cand_prediction, model) -> dict:
    """{"passages": gain or None, "channels": gain or None} of a candidate over the base
    (None: the split has fewer than two folds, or one fold carries the whole change)."""
    out = {}
    change = cand_prediction - base_prediction
    sigma_ref = scorer.evaluate(problem, base_prediction)[2]
    u = scorer.usable
    energy = np.where(u, (change / sigma_ref[:, None]) ** 2, 0.0)
    for name, folds in (("passages", passage_folds(problem, model)), ("channels", channel_folds(problem))):
        shares = np.array([energy[f].sum() for f in folds]) / max(energy.sum(), 1e-300)
        if len(folds) < 2 or shares.max() > ONE_FOLD_SHARE:
            out[name] = None
            continue
        if name == "passages":      # the flat wheels' passages stay in training (module docstring)
            struck = {int(f[0]) for f in model.flats}
            folds = [f for j, f in enumerate(folds) if j + 1 not in struck]
            if len(folds) < 2:
                out[name] = None
                continue
        base, levels = held_out_score(scorer, problem, base_prediction, folds, sigma_ref)
        cand, _ = held_out_score(scorer, problem, base_prediction, folds, sigma_ref, change=change,
                                 score_levels=levels)
        out[name] = base - cand
    return out
