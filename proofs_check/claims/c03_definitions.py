"""Chapter 3's numbered definitions not covered by a claim: the CFN regression (Eq. 3.1) and the
CFN buffer's priority (Eq. 3.5). Status *definition* (see :mod:`._definitions`)."""

from __future__ import annotations

import inspect

import numpy as np

from tabular import cfn, rules

from ..ledger import Evidence, Profile, Status, check, claim
from ._definitions import agreement, callers_missing

claim(
    "eq-3.1",
    "Sec. 3.1, Eq. 3.1",
    "Definition, the CFN regression: f_phi = argmin_phi E_{(s_i, y_i) ~ D}[L(s_i, y_i)] with L "
    "the squared error ||y_i - f_phi(s_i)||^2 over a dataset of state-label pairs (Eq. 3.3 "
    "takes the labels to be coin-flip vectors). Implemented in closed form for a linear f_phi "
    "by tabular.cfn.linear_cfn (minimum-norm least squares, appendix A.2) and by gradient "
    "descent on the mean squared error for the network of deep.novelty.cfn.",
    Status.DEFINITION,
)

claim(
    "eq-3.5",
    "Sec. 3.1.5, Eq. 3.5",
    "Definition, the CFN buffer's sampling priority: priority(s) = alpha / n_updates(s) + "
    "(1 - alpha) ||f_phi(s)||^2 / d, with alpha = 0.5. Implemented by "
    "tabular.rules.cfn_priority(n_updates, f, alpha=0.5); used by deep.novelty.cfn (its "
    "sum-tree priorities, with n_updates = 1 for an item never drawn).",
    Status.DEFINITION,
)


@check("eq-3.1")
def linear_cfn_minimises_eq_3_1(profile: Profile) -> Evidence:
    """On seeded datasets: linear_cfn equals a direct least-squares solve, its normal-equation
    residual vanishes, no perturbation lowers the empirical loss, and on one-hot states its
    prediction is each state's mean label."""
    rng = np.random.default_rng(profile.rng_seed("eq-3.1", "inputs"))
    trials = max(10, profile.instances // 10)
    worst_solve = worst_normal = 0.0
    lowered = 0
    for _ in range(trials):
        N, p, d = int(rng.integers(8, 30)), int(rng.integers(2, 6)), int(rng.integers(1, 5))
        S = rng.normal(0, 1, (N, p))
        Y = rng.normal(0, 1, (N, d))
        W = cfn.linear_cfn(S, Y)
        W_direct = np.linalg.lstsq(S, Y, rcond=None)[0]
        worst_solve = max(worst_solve, float(np.max(np.abs(W - W_direct))))
        worst_normal = max(worst_normal, float(np.max(np.abs(S.T @ (S @ W - Y)))))
        loss = np.mean(np.sum((Y - S @ W) ** 2, axis=-1))
        for _ in range(5):
            W2 = W + rng.normal(0, 1e-3, W.shape)
            lowered += int(np.mean(np.sum((Y - S @ W2) ** 2, axis=-1)) < loss - 1e-15)
    # one-hot states (a table): the minimiser predicts each state's mean label
    n_states, d = 6, 4
    visits = rng.integers(1, 9, n_states)
    states = np.repeat(np.arange(n_states), visits)
    labels = rng.choice([-1.0, 1.0], (states.size, d))
    W = cfn.linear_cfn(np.eye(n_states)[states], labels)
    means = np.array([labels[states == s].mean(0) for s in range(n_states)])
    onehot_err = float(np.max(np.abs(W - means)))
    missing = callers_missing("backward", ["deep/novelty/cfn.py"])
    passed = (worst_solve < 1e-9 and worst_normal < 1e-9 and lowered == 0
              and onehot_err < 1e-12 and not missing)  # fmt: skip
    return Evidence(
        kind="property",
        passed=passed,
        summary=f"on {trials} seeded datasets linear_cfn = direct least squares (max |diff| "
        f"{worst_solve:.1e}), normal equations hold ({worst_normal:.1e}), {lowered} of "
        f"{5 * trials} perturbations lower the loss; one-hot states give each state's mean "
        f"label ({onehot_err:.1e}); deep.novelty.cfn descends its MSE (calls backward)",
        instances=trials + 1,
        details={"max_abs_difference_lstsq": worst_solve, "normal_residual": worst_normal,
                 "perturbations_lowering_loss": lowered, "one_hot_vs_means": onehot_err,
                 "not_called_by": missing},
    )  # fmt: skip


@check("eq-3.5")
def cfn_priority_is_eq_3_5(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-3.5", "inputs"))
    N, d = profile.instances, 8
    n_updates = rng.integers(1, 50, N).astype(float)
    f = rng.normal(0, 1 / np.sqrt(n_updates)[:, None], (N, d))
    alpha = np.where(np.arange(N) % 2 == 0, 0.5, rng.uniform(0, 1, N))
    impl = np.array([rules.cfn_priority(n_updates[i], f[i], float(alpha[i])) for i in range(N)])
    direct = np.array([alpha[i] * (1 / n_updates[i])
                       + (1 - alpha[i]) * (1 / d) * sum(float(x) ** 2 for x in f[i])
                       for i in range(N)])  # fmt: skip
    default = inspect.signature(rules.cfn_priority).parameters["alpha"].default
    ev = agreement("Eq. 3.5", impl, direct, instances=N,
                   uses=[("cfn_priority", ["deep/novelty/cfn.py"])],
                   details={"default_alpha": default})  # fmt: skip
    if default != 0.5:
        return Evidence(**{**ev.to_dict(), "passed": False,
                           "summary": ev.summary + f"; default alpha {default}, not 0.5"})
    return Evidence(**{**ev.to_dict(), "summary": ev.summary + "; default alpha 0.5"})
