"""Chapter 3's numbered definitions not covered by a claim, the CFN regression (Eq. 3.1) and the
CFN buffer's priority (Eq. 3.5), status *definition* (see :mod:`._definitions`); and the
random prior's normalisation (Sec. 3.1.5), which the buffer's first priorities rest on."""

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
    "descent on the mean squared error for the network of deep.novelty.cfn. The printed L is "
    "'the mean-squared error'; whether it averages or sums over the d outputs does not move the "
    "argmin. Code = printed formula.",
    Status.DEFINITION,
)

claim(
    "eq-3.5",
    "Sec. 3.1.5, Eq. 3.5",
    "Definition, the CFN buffer's sampling priority: priority(s) = alpha / n_updates(s) + "
    "(1 - alpha) ||f_phi(s)||^2 / d, with alpha = 0.5. Implemented by "
    "tabular.rules.cfn_priority(n_updates, f, alpha=0.5); used by deep.novelty.cfn (its "
    "sum-tree priorities, with n_updates = 1 for an item never drawn: the printed "
    "1/n_updates(s) is undefined for a state not yet sampled, and deep.novelty.cfn reads it as "
    "1/1). Code = printed formula wherever it is defined.",
    Status.DEFINITION,
)


def printed_eq_3_1_objective(f_of_s: np.ndarray, y: np.ndarray) -> float:
    r"""Eq. 3.1's objective as printed, ``\mathbb E_{(s_i, y_i) \sim \mathcal D}
    [\mathcal L(s_i, y_i)]`` with ``\mathcal L`` the squared error: the dataset mean of
    ``||y_i - f_phi(s_i)||^2`` (``f_of_s[i] = f_phi(s_i)``)."""
    return sum(sum((float(a) - float(b)) ** 2 for a, b in zip(y[i], f_of_s[i], strict=True))
               for i in range(len(y))) / len(y)


def printed_eq_3_5(n_updates: float, f: np.ndarray, alpha: float) -> float:
    r"""Eq. 3.5 as printed: ``\alpha (\frac{1}{n_{updates}(s)}) + (1 - \alpha) \frac1d
    \|f_\phi(s)\|^2`` (``d = len(f)``)."""
    d = len(f)
    return alpha * (1 / n_updates) + (1 - alpha) * (1 / d) * sum(float(x) ** 2 for x in f)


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
        loss = printed_eq_3_1_objective(S @ W, Y)
        for _ in range(5):
            W2 = W + rng.normal(0, 1e-3, W.shape)
            lowered += int(printed_eq_3_1_objective(S @ W2, Y) < loss - 1e-12)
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
        f"{5 * trials} perturbations lower the printed objective of Eq. 3.1 (code = printed "
        f"argmin); one-hot states give each state's mean "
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
    direct = np.array([printed_eq_3_5(n_updates[i], f[i], float(alpha[i])) for i in range(N)])
    default = inspect.signature(rules.cfn_priority).parameters["alpha"].default
    ev = agreement("Eq. 3.5", impl, direct, instances=N,
                   uses=[("cfn_priority", ["deep/novelty/cfn.py"])],
                   details={"default_alpha": default})  # fmt: skip
    if default != 0.5:
        return Evidence(**{**ev.to_dict(), "passed": False,
                           "summary": ev.summary + f"; default alpha {default}, not 0.5"})
    return Evidence(**{**ev.to_dict(), "summary": ev.summary + "; default alpha 0.5"})


# --------------------------------------------------------------------------------------------
# Sec. 3.1.5: the random prior's normalisation
# --------------------------------------------------------------------------------------------

claim(
    "sec-3.1.5-prior",
    "Sec. 3.1.5 ('Optimistic Initialization of Bonus'; Algorithm 1, line 12)",
    "If each output dimension i of the random prior is normalised over the data, "
    "E_{s~D}[f_prior^(i)(s)^2] = 1 for i = 1..d, then with f_hat = 0 the squared norm "
    "||f_phi(s)||^2 = sum_i f_prior^(i)(s)^2 averages d over D, not 1; what averages 1 is "
    "(1/d) ||f_phi(s)||^2, the inverse-count estimate behind Eq. 3.4's bonus and Eq. 3.5's "
    "priority, so a new state starts near pseudocount 1 (on average over D, not exactly for "
    "every state). deep.novelty.cfn normalises its prior this way and reads the pseudocount "
    "from (1/d) ||f||^2 (tabular.rules.cfn_bonus, cfn_priority).",
    Status.FALSE,
    erratum="Sec. 3.1.5: 'we use a running mean and variance to normalize the prior so that "
    "E_{s~D}[f_prior^(i)(s)^2] = 1 over all output dimensions i ... This ensures that if "
    "f_hat_phi(s) = 0 on a novel state s, then ||f_phi(s)||^2 = 1'. The squared norm sums the d "
    "normalised outputs, so it averages d (20 with the thesis's d = 20 coin flips, appendix "
    "A.4.2), and it equals 1 for no particular state. Corrected: then (1/d) ||f_phi(s)||^2 "
    "averages 1 over D, i.e. B(s) of Eq. 3.4 is about 1 and the initial pseudocount about 1, "
    "as the sentence goes on to say. (Reading 'E[f^(i)^2] = 1 over all output dimensions' as a "
    "condition on the sum over i instead would make ||f||^2 average 1 but (1/d) ||f||^2, the "
    "estimate of Eq. 3.4, average 1/d, a pseudocount of d: under either reading the printed "
    "norm and the pseudocount of 1 cannot both hold.)",
)


def _prior_outputs(rng: np.random.Generator, n: int, k: int, d: int) -> np.ndarray:
    """A frozen random two-layer tanh network (the prior) on ``n`` random states in R^k."""
    W1, b1 = rng.normal(0, 1 / np.sqrt(k), (k, 32)), rng.normal(0, 0.1, 32)
    W2 = rng.normal(0, 1 / np.sqrt(32), (32, d))
    states = rng.normal(0, 1, (n, k)) * rng.uniform(0.1, 3.0, k)
    return np.tanh(states @ W1 + b1) @ W2 + rng.normal(0, 1, d)  # an arbitrary offset


def printed_sec_3_1_5_norm(f_prior_normalised: np.ndarray) -> np.ndarray:
    r"""The quantity Sec. 3.1.5 says equals 1: ``\|f_\phi(s)\|^2`` with ``\hat f_\phi = 0``,
    i.e. ``\sum_{i=1}^d f_{prior}^{(i)}(s)^2``, per state."""
    return np.array([sum(float(x) ** 2 for x in row) for row in f_prior_normalised])


def corrected_sec_3_1_5_norm(f_prior_normalised: np.ndarray) -> np.ndarray:
    r"""The corrected quantity: ``\frac1d \|f_\phi(s)\|^2`` per state."""
    return printed_sec_3_1_5_norm(f_prior_normalised) / f_prior_normalised.shape[1]


@check("sec-3.1.5-prior")
def normalised_prior_norm_is_d_not_one(profile: Profile) -> Evidence:
    """Random frozen priors, normalised per dimension by the mean and variance of their outputs
    on the data (Algorithm 1, line 12): the dataset mean of ||f||^2 is d, of ||f||^2 / d is 1
    (both exactly, up to rounding), and the code's bonus and priority read the latter."""
    rng = np.random.default_rng(profile.rng_seed("sec-3.1.5-prior", "priors"))
    trials = min(40, max(10, profile.instances // 20))
    printed_mean, corrected_mean, rows = [], [], []
    code_err = 0.0
    for t in range(trials):
        d = 20 if t == 0 else int(rng.integers(2, 64))  # the thesis's d = 20 first
        raw = _prior_outputs(rng, int(rng.integers(50, 400)), int(rng.integers(2, 9)), d)
        f = (raw - raw.mean(0)) / raw.std(0)  # per-dimension mean 0, mean square 1 over D
        printed_mean.append(float(printed_sec_3_1_5_norm(f).mean()))
        corrected_mean.append(float(corrected_sec_3_1_5_norm(f).mean()))
        code_err = max(code_err, float(np.max(np.abs(
            rules.cfn_bonus(f) ** 2 - corrected_sec_3_1_5_norm(f)))), float(np.max(np.abs(
                rules.cfn_priority(1.0, f, 0.0) - corrected_sec_3_1_5_norm(f)))))
        rows.append({"d": d, "mean_norm_sq": printed_mean[-1], "mean_norm_sq_over_d":
                     corrected_mean[-1]})
    d_err = max(abs(p / r["d"] - 1.0) for p, r in zip(printed_mean, rows, strict=True))
    one_err = max(abs(c - 1.0) for c in corrected_mean)
    missing = callers_missing("cfn_bonus", ["deep/novelty/cfn.py"]) + callers_missing(
        "cfn_priority", ["deep/novelty/cfn.py"])
    passed = d_err <= 1e-9 and one_err <= 1e-9 and code_err <= 1e-12 and not missing
    return Evidence(
        kind="property",
        passed=passed,
        summary=f"{trials} random priors normalised over their data: mean ||f||^2 = d (max "
        f"relative error {d_err:.1e}; {printed_mean[0]:.6g} at the thesis's d = 20, not 1), "
        f"mean ||f||^2 / d = 1 (error {one_err:.1e}); rules.cfn_bonus^2 and cfn_priority "
        f"(alpha = 0) compute ||f||^2 / d (max |difference| {code_err:.1e}); deep.novelty.cfn "
        "calls both",
        instances=trials,
        counterexample={"d": rows[0]["d"], "printed_norm_sq_mean": printed_mean[0],
                        "claimed": 1.0, "corrected_norm_sq_over_d_mean": corrected_mean[0]},
        details={"priors": rows[:5], "not_called_by": missing},
    )  # fmt: skip
