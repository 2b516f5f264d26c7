"""Sec. 3.1.3 and appendix A.2: the Coin Flip Network's least-squares solution (Eq. 3.3) and its
bonus (Eq. 3.4), for an unrestricted network and for a linear one.

Split from :mod:`.c03_cfn` (Sec. 3.1.1 and appendix A.1, the moments of the coin-flip mean).
"""

from __future__ import annotations

import numpy as np

from tabular import cfn, rules

from ..blocks import reduce_rows
from ..ledger import Evidence, Profile, Status, check, claim
from ._definitions import agreement

#: Half-width of the Monte Carlo intervals, in standard errors (two-sided level ~ 1 - 6e-5).
Z = 4.0

claim(
    "sec-3.1.3",
    "Sec. 3.1.3, Eq. 3.3-3.4",
    "With one free output per unique state (an unrestricted f), the minimiser of Eq. 3.3 maps a "
    "state of count n to the mean of its n coin-flip vectors, and E[||f*(s)||^2 / d] = 1/n; the "
    "bonus of Eq. 3.4 is the square root of an unbiased estimate of 1/n (by Jensen it is biased "
    "low for 1/sqrt(n), hence the thesis's 'approximately'). Eq. 3.3's two printed lines are "
    "the same objective, tabular.cfn.linear_cfn minimises it (one-hot states: an unrestricted "
    "f), and tabular.rules.cfn_bonus computes Eq. 3.4's sqrt(||f||^2 / d) (code = printed "
    "formula).",
    Status.HOLDS,
)

claim(
    "sec-A.2",
    "Appendix A.2 (linear CFN); Sec. 3.1.4",
    "For a linear CFN f(s) = s . phi fitted by (minimum-norm) least squares to i.i.d. "
    "unit-variance labels c on a full-column-rank state matrix S (n x p), "
    "E[(s . phi)^2] = s (S^T S)^{-1} s^T = p (Lambda^T Lambda)^{-1} p^T with p = s V. For "
    "one-hot states, phi_j is the mean of the labels of the occurrences of state j and "
    "E[(s . phi)^2] = 1/n(s): the linear CFN recovers tabular inverse counts.",
    Status.TEXT_ERROR,
    erratum="Appendix A.2, the display deriving E[1/N(s)]: (i) its first line reads "
    "E[||f_phi(S)||]^2 (the square of the mean norm, on the matrix S) where E[(f_phi(s))^2] "
    "(the mean of the square, at the query s) is meant; the two differ, e.g. a one-hot state "
    "visited twice has E[|f|]^2 = 1/4 but E[f^2] = 1/2 = 1/n(s). (ii) Its third line places "
    "Lambda^{-T} before U^T c and Lambda^{-1} after U^T, which is not even conformable when "
    "n != p (Lambda^{-1} is p x n); corrected: E[(s phi)^2] = p Lambda^{-1} U^T E[c c^T] U "
    "Lambda^{-T} p^T = p (Lambda^T Lambda)^{-1} p^T. The conclusion (one-hot states give "
    "1/n(s)) holds.",
)



def _one_hot_dataset(rng: np.random.Generator, p: int, d: int):
    counts = rng.integers(1, 12, size=p)
    idx = rng.permutation(np.repeat(np.arange(p), counts))
    S = np.eye(p)[idx]
    C = rng.choice([-1.0, 1.0], size=(len(idx), d))
    return counts, idx, S, C


def printed_eq_3_3(f_of_s: np.ndarray, c: np.ndarray) -> tuple[float, float]:
    r"""Eq. 3.3's two printed objectives: ``\sum_{i=1}^{|\mathcal D|} \|\mathbf c_i -
    f_\phi(s_i)\|^2`` and ``\sum_{i=1}^{|\mathcal D|} \sum_{j=1}^d (c_{ij} -
    f_\phi(s_i)_j)^2`` (``f_of_s[i] = f_phi(s_i)``)."""
    first = sum(float(np.sqrt(sum((c[i, j] - f_of_s[i, j]) ** 2 for j in range(c.shape[1]))))
                ** 2 for i in range(len(c)))
    second = sum((c[i, j] - f_of_s[i, j]) ** 2 for i in range(len(c)) for j in range(c.shape[1]))
    return float(first), float(second)


def printed_eq_3_4(f: np.ndarray) -> float:
    r"""Eq. 3.4 as printed: ``\mathcal B(s) := \sqrt{\frac1d \|f_\phi(s)\|^2}``."""
    return float(np.sqrt(1 / len(f) * sum(float(x) ** 2 for x in f)))


@check("sec-3.1.3")
def code_is_printed_eq_3_3_and_3_4(profile: Profile) -> Evidence:
    """One-hot datasets: the two lines of Eq. 3.3 agree, linear_cfn's fit has the least printed
    objective among perturbations, and rules.cfn_bonus equals the printed Eq. 3.4."""
    rng = np.random.default_rng(profile.rng_seed("sec-3.1.3", "printed"))
    trials = max(10, profile.instances // 10)
    line_gap, lowered, impl, direct = 0.0, 0, [], []
    for _ in range(trials):
        counts, idx, S, C = _one_hot_dataset(rng, int(rng.integers(1, 6)), int(rng.integers(1, 6)))
        W = cfn.linear_cfn(S, C)
        first, second = printed_eq_3_3(S @ W, C)
        line_gap = max(line_gap, abs(first - second))
        for _ in range(3):
            lowered += int(printed_eq_3_3(S @ (W + rng.normal(0, 1e-3, W.shape)), C)[1]
                           < second - 1e-12)
        f = W + rng.normal(0, 0.3, W.shape)  # any network output, not only the minimiser
        impl.append(np.asarray(rules.cfn_bonus(f)))
        direct.append(np.array([printed_eq_3_4(row) for row in f]))
    ev = agreement("Eq. 3.4", np.concatenate(impl), np.concatenate(direct), instances=trials,
                   atol=1e-14, rtol=1e-13, uses=[("cfn_bonus", ["deep/novelty/cfn.py"])])
    return Evidence(**{**ev.to_dict(), "passed": ev.passed and line_gap <= 1e-9 and lowered == 0,
                       "summary": ev.summary + f"; Eq. 3.3's two printed lines agree within "
                       f"{line_gap:.1e} and {lowered} of {3 * trials} perturbations of "
                       f"linear_cfn's fit lower them"})


@check("sec-3.1.3")
def tabular_minimiser_is_mean(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("sec-3.1.3", "mean"))
    worst = 0.0
    for _ in range(profile.instances // 4):
        counts, idx, S, C = _one_hot_dataset(rng, int(rng.integers(1, 8)), int(rng.integers(1, 9)))
        f = cfn.linear_cfn(S, C)  # one free output vector per state: an unrestricted f
        means = np.stack([C[idx == j].mean(0) for j in range(len(counts))])
        worst = max(worst, float(np.abs(f - means).max()))
    # E[||f*||^2 / d] = 1/n and the Jensen bias of the bonus of Eq. 3.4
    N = max(2000, profile.samples)
    coin, _ = cfn.ZERO_MEAN_UNIT_VARIANCE["coin flip"]
    rows, dev = [], []
    for n, d in ((1, 1), (3, 8), (10, 32)):
        est = reduce_rows(coin, rng, (N, n, d), cfn.inverse_count_estimate)
        dev.append(abs(est.mean() - 1 / n) / max(est.std() / np.sqrt(N), 1e-300))
        rows.append({"n": n, "d": d, "mean_estimate": float(est.mean()),
                     "mean_bonus": float(np.sqrt(est).mean()), "one_over_sqrt_n": n**-0.5})
    jensen = all(r["mean_bonus"] <= r["one_over_sqrt_n"] + 1e-12 for r in rows)
    return Evidence(
        kind="property",
        passed=worst <= 1e-12 and max(dev) <= Z and jensen,
        summary=f"least-squares outputs equal the per-state label means (max error "
        f"{worst:.1e}); E[||f*||^2/d] within {max(dev):.2f} s.e. of 1/n; E[bonus] <= 1/sqrt(n)",
        instances=profile.instances // 4 + 3 * N,
        details={"rows": rows},
    )


@check("sec-A.2")
def linear_cfn_one_hot_recovers_counts(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("sec-A.2", "onehot"))
    worst_mean = worst_inv = 0.0
    for _ in range(profile.instances // 4):
        counts, idx, S, C = _one_hot_dataset(rng, int(rng.integers(1, 10)), 1)
        phi = cfn.linear_cfn(S, C[:, 0])
        means = np.array([C[idx == j, 0].mean() for j in range(len(counts))])
        worst_mean = max(worst_mean, float(np.abs(np.eye(len(counts)) @ phi - means).max()))
        e2 = cfn.linear_cfn_expected_square(S, np.eye(len(counts)))
        worst_inv = max(worst_inv, float(np.abs(e2 - 1 / counts).max()))
    # Monte Carlo of the squared prediction over fresh coin flips on one fixed dataset
    counts, idx, S, _ = _one_hot_dataset(rng, 4, 1)
    N = max(500, profile.samples // 4)
    C = rng.choice([-1.0, 1.0], size=(len(idx), N))
    pred2 = (cfn.linear_cfn(S, C)) ** 2  # (p, N)
    se = pred2.std(1) / np.sqrt(N)
    dev = float(np.max(np.abs(pred2.mean(1) - 1 / counts) / np.maximum(se, 1e-300)))
    passed = worst_mean <= 1e-12 and worst_inv <= 1e-12 and dev <= Z
    return Evidence(
        kind="property",
        passed=passed,
        summary=f"one-hot: phi_j = mean label of state j (max error {worst_mean:.1e}); "
        f"s (S^T S)^-1 s^T = 1/n(s) (max error {worst_inv:.1e}); Monte Carlo E[(s phi)^2] within "
        f"{dev:.2f} s.e. of 1/n(s)",
        instances=profile.instances // 4,
        details={"counts": counts.tolist(), "mc_mean_square": pred2.mean(1).tolist()},
    )


@check("sec-A.2")
def linear_cfn_printed_derivation(profile: Profile) -> Evidence:
    """General full-rank S: the SVD form; the printed transposes; ``E[|f|]^2`` vs ``E[f^2]``."""
    rng = np.random.default_rng(profile.rng_seed("sec-A.2", "svd"))
    worst = 0.0
    for _ in range(profile.instances // 4):
        n_rows, p = int(rng.integers(4, 12)), int(rng.integers(1, 4))
        S = rng.standard_normal((n_rows, p))
        s = rng.standard_normal(p)
        U, lam, Vt = np.linalg.svd(S)
        L_inv = np.zeros((p, n_rows))
        L_inv[np.arange(p), np.arange(p)] = 1 / lam  # the p x n pseudo-inverse of Lambda
        coef = s @ Vt.T  # p = s V
        corrected = coef @ L_inv @ U.T @ U @ L_inv.T @ coef
        worst = max(worst, abs(corrected - cfn.linear_cfn_expected_square(S, s))
                    / cfn.linear_cfn_expected_square(S, s))
    # the printed order Lambda^{-T} U^T ... U Lambda^{-1} is not conformable when n != p
    try:
        coef @ L_inv.T @ U.T @ U @ L_inv @ coef
        conformable = True
    except ValueError:
        conformable = False
    # E[|f|]^2 vs E[f^2] for a one-hot state visited twice (f = mean of two coin flips)
    vals = np.array([-1.0, 0.0, 0.0, 1.0])  # the four equally likely means
    mean_abs_sq, mean_sq = float(np.abs(vals).mean() ** 2), float((vals**2).mean())
    passed = worst <= 1e-9 and not conformable and mean_abs_sq == 0.25 and mean_sq == 0.5
    return Evidence(
        kind="proof-step",
        passed=passed,
        summary=f"p Lambda^-1 U^T U Lambda^-T p^T = s (S^T S)^-1 s^T (max rel. error {worst:.1e}); "
        f"the printed order is non-conformable for n != p; one-hot n = 2: E[|f|]^2 = "
        f"{mean_abs_sq} != E[f^2] = {mean_sq} = 1/n",
        instances=profile.instances // 4,
        counterexample={"n_visits": 2, "E_abs_f_squared": mean_abs_sq, "E_f_squared": mean_sq},
    )
