"""Chapter 2's claims: the value-iteration display of Sec. 2.1.3, and Sec. 2.2.3's Hoeffding
radii (Eq. 2.2-2.3) and simulation lemma as printed (Eq. 2.4).

Each printed formula is written out as its own function (``printed_eq_2_2`` ...) from the
printed symbols and evaluated against the code that implements it (``tabular.confidence``,
``simlemma.bounds``, ``tabular.solvers``); where the printed form is wrong, the corrected form
is written out too and the check records an input on which the two disagree.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import sympy as sp
from scipy.stats import binomtest

from simlemma import bounds
from tabular import MDP, bellman_optimality_backup
from tabular import confidence as conf

from ..blocks import row_blocks
from ..ledger import Evidence, Profile, Status, check, claim
from ._definitions import agreement, erratum_agreement

# --------------------------------------------------------------------------------------------
# Sec. 2.1.3: value iteration
# --------------------------------------------------------------------------------------------

claim(
    "sec-2.1.3",
    "Sec. 2.1.3 (the value-iteration display)",
    "Value iteration's step V_{k+1}(s) = max_a [R(s, a) + gamma sum_s' T(s'|s, a) V_k(s')] "
    "(tabular.bellman_optimality_backup, iterated by tabular.value_iteration) is the one-step "
    "backup of V_k along pi^{V_k}, the policy greedy for V_k; V_k -> V*, and pi^{V_k} is an "
    "optimal policy once k is large (the printed lim pi^{V_k} = pi*, read for an MDP whose "
    "optimal actions do not tie). The display's second equality, V_{k+1} = V^{pi^{V_{k+1}}} "
    "(the iterate equals the value of the policy greedy for it), is false: an iterate is a "
    "one-step lookahead, not the value of a policy, and the two agree only at the fixed point.",
    Status.FALSE,
    erratum="Sec. 2.1.3, the value-iteration display: 'V_{k+1}(s) = max_a [R(s, a) + gamma "
    "sum_s' T(s'|s, a) V_k(s')] = V^{pi^{V_{k+1}}}(s)'. The first equality is value "
    "iteration; the second is false: from V_0 = 0 a single state with one action, reward 1 and "
    "gamma = 0.9 has V_1 = 1, while the only policy is worth 1/(1 - gamma) = 10 (and random "
    "MDPs give such a gap at nearly every iterate; a seeded one is recorded). Corrected: "
    "V_{k+1}(s) = R(s, pi^{V_k}(s)) + gamma sum_s' T(s'|s, pi^{V_k}(s)) V_k(s'), the backup "
    "of V_k along the policy greedy for V_k (superscript V_k, not V_{k+1}, and a one-step "
    "backup, not a policy's value); V_{k+1} = V^{pi^{V_{k+1}}} holds only when V_k = V*.",
)


def printed_vi_display(P: np.ndarray, R: np.ndarray, gamma: float, v_k: np.ndarray):
    r"""Sec. 2.1.3's display as printed, both sides:
    ``V_{k+1}(s) = \max_a [R(s, a) + \gamma \sum_{s'} T(s'|s, a) V_k(s')]
    = V^{\pi^{V_{k+1}}}(s)``, with ``\pi^V(s) = \arg\max_a [R(s, a) + \gamma \sum_{s'}
    T(s'|s, a) V(s')]`` (ties to the lowest action). Returns ``(middle, right)``: the bracket's
    maximum and the value of the policy greedy for it, by loops and one linear solve."""
    S, A = R.shape

    def bracket(v: np.ndarray) -> np.ndarray:
        return np.array([[R[s, a] + gamma * sum(P[s, a, t] * v[t] for t in range(S))
                          for a in range(A)] for s in range(S)])

    middle = np.array([max(row) for row in bracket(v_k)])
    pi = [list(row).index(max(row)) for row in bracket(middle)]  # pi^{V_{k+1}}
    P_pi = np.array([[P[s, pi[s], t] for t in range(S)] for s in range(S)])
    R_pi = np.array([R[s, pi[s]] for s in range(S)])
    right = np.linalg.solve(np.eye(S) - gamma * P_pi, R_pi)  # V^pi = sum_t gamma^t P^t R
    return middle, right


def corrected_vi_display(P: np.ndarray, R: np.ndarray, gamma: float, v_k: np.ndarray):
    r"""The corrected right-hand side: the backup of ``V_k`` along ``\pi^{V_k}``,
    ``R(s, \pi^{V_k}(s)) + \gamma \sum_{s'} T(s'|s, \pi^{V_k}(s)) V_k(s')``."""
    S, A = R.shape
    out = np.empty(S)
    for s in range(S):
        vals = [R[s, a] + gamma * sum(P[s, a, t] * v_k[t] for t in range(S)) for a in range(A)]
        a = vals.index(max(vals))
        out[s] = R[s, a] + gamma * sum(P[s, a, t] * v_k[t] for t in range(S))
    return out


@check("sec-2.1.3")
def value_iteration_display(profile: Profile) -> Evidence:
    """Random MDPs and iterates V_k (k = 0..5 from V_0 = 0): the code's step equals the printed
    maximum and the corrected backup along pi^{V_k}; the printed policy value differs."""
    rng = np.random.default_rng(profile.rng_seed("sec-2.1.3", "mdps"))
    printed, corrected, code, inputs = [], [], [], []
    middle_err = 0.0
    for _ in range(max(10, profile.instances // 20)):
        S, A = int(rng.integers(1, 5)), int(rng.integers(1, 4))
        P = rng.dirichlet(np.full(S, 0.5), (S, A))
        R = rng.uniform(0, 1, (S, A))
        gamma = float(rng.choice([0.5, 0.9]))
        m = MDP(P, R, gamma)
        v = np.zeros(S)
        for k in range(6):
            nxt = bellman_optimality_backup(m, v)
            middle, right = printed_vi_display(P, R, gamma, v)
            middle_err = max(middle_err, float(np.max(np.abs(middle - nxt))))
            printed.append(right)
            corrected.append(corrected_vi_display(P, R, gamma, v))
            code.append(nxt)
            inputs.append({"P": P, "R": R, "gamma": gamma, "k": k, "V_k": v})
            v = nxt
    # the one-state witness of the erratum
    one = MDP(np.ones((1, 1, 1)), np.ones((1, 1)), 0.9)
    v1 = float(bellman_optimality_backup(one, np.zeros(1))[0])
    w_mid, w_right = printed_vi_display(one.P, one.R, 0.9, np.zeros(1))
    # the limit: the greedy policy of a late iterate (here V_400, within 1e-12 of V*) is optimal
    late = v
    for _ in range(400):
        late = bellman_optimality_backup(m, late)
    _, v_pi = printed_vi_display(P, R, gamma, late)
    limit_err = float(np.max(np.abs(v_pi - late)))
    ev = erratum_agreement("Sec. 2.1.3 (V_{k+1} vs V^{pi^{V_{k+1}}})", printed=printed,
                           corrected=corrected, code=code, inputs=inputs, atol=1e-12,
                           rtol=1e-12, details={"first_equality_max_error": middle_err,
                                    "late_greedy_value_error": limit_err})  # fmt: skip
    ok = (ev.passed and middle_err <= 1e-12 and v1 == 1.0 and abs(w_mid[0] - 1.0) < 1e-15
          and abs(w_right[0] - 10.0) < 1e-9 and limit_err <= 1e-9)
    return Evidence(**{**ev.to_dict(), "passed": ok, "summary": ev.summary +
                       f"; the first equality (the code's step = printed max) holds within "
                       f"{middle_err:.1e}; one state, reward 1, gamma 0.9: V_1 = {v1:g} but "
                       f"V^pi = {w_right[0]:.6g}; greedy policy of V* is worth V* within "
                       f"{limit_err:.1e}"})  # fmt: skip


# --------------------------------------------------------------------------------------------
# Sec. 2.2.3: Hoeffding radii and the simulation lemma
# --------------------------------------------------------------------------------------------

#: Confidence level of the Clopper-Pearson intervals on Monte Carlo coverage.
CI_LEVEL = 0.999

claim(
    "eq-2.2",
    "Sec. 2.2.3, Eq. 2.2 (after Jiang 2018)",
    "After n samples of every (s, a), the empirical next-state distributions satisfy "
    "||T(s, a) - T_hat(s, a)||_1 <= 2 sqrt(ln(2 |S| |A| 2^|S| / delta) / (2n)) for all (s, a) "
    "simultaneously with probability at least 1 - delta/2 (Hoeffding over the 2^|S| subsets, "
    "union bound over pairs). tabular.confidence.thesis_transition_radius computes the printed "
    "radius, capped at 2 (the largest L1 distance between two distributions) where the printed "
    "value exceeds it; so capped, it is still a valid radius.",
    Status.HOLDS,
)

claim(
    "eq-2.3",
    "Sec. 2.2.3, Eq. 2.3",
    "With rewards in [0, R_MAX] and n samples of every (s, a), |R(s, a) - R_hat(s, a)| <= "
    "R_MAX sqrt(ln(4 |S| |A| / delta) / (2n)) for all (s, a) simultaneously with probability at "
    "least 1 - delta/2 (Hoeffding, two-sided, union bound over pairs). "
    "tabular.confidence.thesis_reward_radius computes the printed radius, capped at R_MAX "
    "(the largest reward error) where the printed value exceeds it.",
    Status.HOLDS,
)

claim(
    "eq-2.4",
    "Sec. 2.2.3, Eq. 2.4 (vs Eq. 4.4)",
    "If every (s, a) has ||T - T_hat||_1 <= eps_T and |R - R_hat| <= eps_R, rewards in [0, 1], "
    "then for every policy |Q^pi(s, a) - Q_hat^pi(s, a)| <= eps_R/(1-gamma) + "
    "eps_T/(2(1-gamma)^2). This is valid but it is Eq. 4.4 with the factor gamma on the "
    "transition term dropped: Eq. 2.4 exceeds Eq. 4.4 by eps_T/(2(1-gamma)) everywhere and is "
    "not first-order tight, whereas Eq. 4.4 is. The code (simlemma.bounds.classic) implements "
    "the corrected form, Eq. 4.4; no code implements the printed Eq. 2.4.",
    Status.TEXT_ERROR,
    erratum="Sec. 2.2.3, Eq. 2.4: printed eps_r/(1-gamma) + eps_T/(2(1-gamma)^2), with a "
    "lowercase eps_r and no gamma on the transition term. It is a valid but looser bound (by "
    "eps_T/(2(1-gamma)), a factor 1/gamma on the transition term), not the simulation lemma of "
    "Kearns & Singh / Jiang that the text cites and that Eq. 4.4 states. Corrected: "
    "|Q^pi - Q_hat^pi| <= eps_R/(1-gamma) + gamma eps_T/(2(1-gamma)^2) (Eq. 4.4, R_MAX = 1).",
)


def _clopper_pearson(k: int, n: int) -> tuple[float, float]:
    ci = binomtest(k, n).proportion_ci(confidence_level=CI_LEVEL, method="exact")
    return float(ci.low), float(ci.high)


def _coverage_evidence(rows: list[dict], trials: int) -> Evidence:
    passed = all(r["ci_high"] >= r["target"] for r in rows)
    worst = min(rows, key=lambda r: r["coverage"])
    return Evidence(
        kind="monte-carlo",
        passed=passed,
        summary=f"joint coverage >= {worst['coverage']:.4f} (CI {CI_LEVEL:.1%} "
        f"[{worst['ci_low']:.4f}, {worst['ci_high']:.4f}]) vs target 1 - delta/2 = "
        f"{worst['target']:.3f}, over {len(rows)} settings x {trials} trials",
        instances=trials * len(rows),
        worst_ratio=max(r["worst_ratio"] for r in rows),
        details={"settings": rows, "ci_level": CI_LEVEL},
    )


@check("eq-2.2")
def transition_radius_coverage(profile: Profile) -> Evidence:
    """Sample n transitions per pair from random (half of them uniform) distributions."""
    rng = np.random.default_rng(profile.rng_seed("eq-2.2", "mc"))
    trials = max(200, profile.samples // 4)
    rows = []
    for S, A, n, delta in [(2, 1, 4, 0.9), (4, 2, 10, 0.5), (8, 2, 30, 0.2)]:
        eps = float(conf.thesis_transition_radius(n, S, A, delta))
        # The numbers of one (trials, S A, S) draw, all gamma rows then all multinomial
        # counts, without materialising it (proofs_check.blocks): a copy of the generator
        # replays the gamma rows block by block while the generator, advanced past them,
        # draws the counts.
        blocks = list(row_blocks(trials, (S * A, S)))
        replay = copy.deepcopy(rng)
        for b in blocks:
            rng.gamma(1.0, size=(b.stop - b.start, S * A, S))
        err = np.empty(trials)
        for b in blocks:
            T = replay.gamma(1.0, size=(b.stop - b.start, S * A, S))
            T[: max(0, trials // 2 - b.start)] = 1.0  # uniform rows: the largest L1 deviation
            T /= T.sum(-1, keepdims=True)
            T_hat = rng.multinomial(n, T) / n
            err[b] = np.abs(T - T_hat).sum(-1).max(-1)  # worst pair of each trial
        k = int(np.sum(err <= eps))
        lo, hi = _clopper_pearson(k, trials)
        rows.append(
            {"S": S, "A": A, "n": n, "delta": delta, "eps_t": eps, "coverage": k / trials,
             "ci_low": lo, "ci_high": hi, "target": 1 - delta / 2,
             "worst_ratio": float(err.max() / eps)}
        )
    return _coverage_evidence(rows, trials)


@check("eq-2.3")
def reward_radius_coverage(profile: Profile) -> Evidence:
    """Bernoulli rewards scaled by R_MAX (the largest variance in [0, R_MAX])."""
    rng = np.random.default_rng(profile.rng_seed("eq-2.3", "mc"))
    trials = max(200, profile.samples // 4)
    rows = []
    for S, A, n, delta, r_max in [(1, 1, 3, 0.9, 1.0), (4, 2, 10, 0.5, 2.0), (8, 2, 30, 0.2, 1.0)]:
        eps = float(conf.thesis_reward_radius(n, S, A, delta, r_max))
        p = rng.random((trials, S * A))
        p[: trials // 2] = 0.5
        R_hat = rng.binomial(n, p) / n * r_max
        err = np.abs(p * r_max - R_hat).max(-1)
        k = int(np.sum(err <= eps))
        lo, hi = _clopper_pearson(k, trials)
        rows.append(
            {"S": S, "A": A, "n": n, "delta": delta, "r_max": r_max, "eps_r": eps,
             "coverage": k / trials, "ci_low": lo, "ci_high": hi, "target": 1 - delta / 2,
             "worst_ratio": float(err.max() / eps)}
        )
    return _coverage_evidence(rows, trials)


def printed_eq_2_2(n: int, S: int, A: int, delta: float) -> float:
    r"""Eq. 2.2's radius as printed:
    ``2 \sqrt{\frac{1}{2n} \ln \frac{2 |S| |A| 2^{|S|}}{\delta}}`` (``2^{|S|}`` formed
    exactly as an integer)."""
    return 2.0 * math.sqrt(1.0 / (2 * n) * math.log(2 * S * A * 2**S / delta))


def printed_eq_2_3(n: int, S: int, A: int, delta: float, r_max: float) -> float:
    r"""Eq. 2.3's radius as printed: ``R_{MAX} \sqrt{\frac{1}{2n} \ln \frac{4|S||A|}{\delta}}``."""
    return r_max * math.sqrt(1.0 / (2 * n) * math.log(4 * S * A / delta))


def _radius_inputs(profile: Profile, claim_id: str):
    rng = np.random.default_rng(profile.rng_seed(claim_id, "printed"))
    N = profile.instances
    n = rng.integers(1, 10_000, N)
    n[: N // 5] = rng.integers(1, 4, N // 5)  # small counts: the printed radius exceeds the cap
    S, A = rng.integers(1, 40, N), rng.integers(1, 10, N)
    delta = rng.uniform(1e-6, 1.0, N)
    return rng, N, n, S, A, delta


@check("eq-2.2")
def transition_radius_is_printed_eq_2_2(profile: Profile) -> Evidence:
    _, N, n, S, A, delta = _radius_inputs(profile, "eq-2.2")
    printed = [printed_eq_2_2(int(n[i]), int(S[i]), int(A[i]), float(delta[i])) for i in range(N)]
    code = [float(conf.thesis_transition_radius(int(n[i]), int(S[i]), int(A[i]),
                                                float(delta[i]))) for i in range(N)]
    capped = int(sum(p > 2.0 for p in printed))
    return agreement("Eq. 2.2", np.array(code), np.minimum(printed, 2.0), instances=N,
                     atol=1e-13, rtol=1e-13, reading=f"capped at 2, the largest L1 distance: "
                     f"{capped} of {N} printed radii exceed it", details={"capped": capped})


@check("eq-2.3")
def reward_radius_is_printed_eq_2_3(profile: Profile) -> Evidence:
    rng, N, n, S, A, delta = _radius_inputs(profile, "eq-2.3")
    r_max = rng.uniform(0.1, 5.0, N)
    printed = [printed_eq_2_3(int(n[i]), int(S[i]), int(A[i]), float(delta[i]), float(r_max[i]))
               for i in range(N)]
    code = [float(conf.thesis_reward_radius(int(n[i]), int(S[i]), int(A[i]), float(delta[i]),
                                            float(r_max[i]))) for i in range(N)]
    capped = int(sum(p > r for p, r in zip(printed, r_max, strict=True)))
    return agreement("Eq. 2.3", np.array(code), np.minimum(printed, r_max), instances=N,
                     atol=1e-13, rtol=1e-13, reading=f"capped at R_MAX, the largest reward "
                     f"error: {capped} of {N} printed radii exceed it", details={"capped": capped})


def printed_eq_2_4(gamma: float, eps_t: float, eps_r: float) -> float:
    r"""Eq. 2.4 as printed (rewards in [0, 1]):
    ``\frac{\epsilon_r}{1-\gamma} + \frac{\epsilon_T}{2(1-\gamma)^2}``."""
    return eps_r / (1 - gamma) + eps_t / (2 * (1 - gamma) ** 2)


def corrected_eq_2_4(gamma: float, eps_t: float, eps_r: float) -> float:
    r"""Eq. 2.4 corrected to the simulation lemma it cites (Eq. 4.4, R_MAX = 1):
    ``\frac{\epsilon_R}{1-\gamma} + \frac{\gamma \epsilon_T}{2(1-\gamma)^2}``."""
    return eps_r / (1 - gamma) + gamma * eps_t / (2 * (1 - gamma) ** 2)


#: The former name of :func:`printed_eq_2_4`.
eq_2_4 = printed_eq_2_4


@check("eq-2.4")
def classic_code_is_corrected_eq_2_4(profile: Profile) -> Evidence:
    """simlemma.bounds.classic against the printed and the corrected Eq. 2.4."""
    rng = np.random.default_rng(profile.rng_seed("eq-2.4", "printed"))
    N = profile.instances
    gamma, eps_t = rng.uniform(0, 0.99, N), rng.uniform(0, 2, N)
    eps_r = rng.uniform(0, 1, N)
    printed = [printed_eq_2_4(*x) for x in zip(gamma, eps_t, eps_r, strict=True)]
    corrected = [corrected_eq_2_4(*x) for x in zip(gamma, eps_t, eps_r, strict=True)]
    code = [float(bounds.classic(*x)) for x in zip(gamma, eps_t, eps_r, strict=True)]
    inputs = [{"gamma": g, "eps_t": t, "eps_r": r} for g, t, r in zip(gamma, eps_t, eps_r,
                                                                       strict=True)]
    return erratum_agreement("Eq. 2.4", printed=printed, corrected=corrected, code=code,
                             inputs=inputs, atol=1e-12, rtol=1e-12)


@check("eq-2.4")
def eq_2_4_minus_eq_4_4_symbolic(profile: Profile) -> Evidence:
    g = sp.symbols("gamma", positive=True)
    et, er = sp.symbols("epsilon_T epsilon_R", nonnegative=True)
    e24 = er / (1 - g) + et / (2 * (1 - g) ** 2)
    e44 = er / (1 - g) + g * et / (2 * (1 - g) ** 2)
    residual = sp.simplify(e24 - e44 - et / (2 * (1 - g)))
    # the first-order expansion of Theorem 1 (Eq. 4.11) at eps = 0 is Eq. 4.4, not Eq. 2.4
    t = sp.symbols("t", nonnegative=True)
    tight = 1 / (1 - g) - (1 - er * t) / (1 - g * (1 - et * t / 2))
    first = sp.simplify(sp.diff(tight, t).subs(t, 0))
    r44 = sp.simplify(first - e44)
    r24 = sp.simplify(first - e24)
    return Evidence(
        kind="symbolic",
        passed=residual == 0 and r44 == 0 and r24 != 0,
        summary="Eq. 2.4 - Eq. 4.4 = eps_T/(2(1-gamma)) >= 0 (residual 0); the first-order "
        f"term of Theorem 1 equals Eq. 4.4 (residual {r44}) but not Eq. 2.4 (residual {r24})",
        residual=str(residual),
        details={"first_order_minus_eq_2_4": str(r24)},
    )


def _q_values(P: np.ndarray, R: np.ndarray, pi: np.ndarray, gamma: float) -> np.ndarray:
    S = R.shape[0]
    P_pi = np.einsum("sa,sat->st", pi, P)
    R_pi = np.einsum("sa,sa->s", pi, R)
    V = np.linalg.solve(np.eye(S) - gamma * P_pi, R_pi)
    return R + gamma * P @ V


@check("eq-2.4")
def eq_2_4_valid_but_loose(profile: Profile) -> Evidence:
    """Random and adversarial pairs: gaps never exceed Eq. 4.4; a witness shows 2.4 is loose."""
    rng = np.random.default_rng(profile.rng_seed("eq-2.4", "pairs"))
    worst44 = worst24 = 0.0
    for _ in range(profile.instances):
        S, A = int(rng.integers(2, 6)), 2
        gamma = float(rng.choice([0.0, 0.5, 0.9, 0.99]))
        P = rng.dirichlet(np.ones(S), size=(S, A))
        P_hat = rng.dirichlet(np.ones(S), size=(S, A))
        mix = rng.random()
        P_hat = (1 - mix) * P + mix * P_hat
        R = rng.random((S, A))
        R_hat = np.clip(R + rng.uniform(-0.2, 0.2, (S, A)), 0, 1)
        pi = rng.dirichlet(np.ones(A), size=S)
        gap = np.abs(_q_values(P, R, pi, gamma) - _q_values(P_hat, R_hat, pi, gamma)).max()
        et = float(np.abs(P - P_hat).sum(-1).max())
        er = float(np.abs(R - R_hat).max())
        worst44 = max(worst44, gap / float(bounds.classic(gamma, min(et, 2.0), er)))
        worst24 = max(worst24, gap / eq_2_4(gamma, et, er))
    # two self-looping states, rewards 1 and 0; the estimate leaks eps_T/2 from the first
    gamma, et = 0.9, 1e-4
    gap = 1 / (1 - gamma) - 1 / (1 - gamma * (1 - et / 2))
    ratio44 = gap / float(bounds.classic(gamma, et, 0.0))
    ratio24 = gap / eq_2_4(gamma, et, 0.0)
    passed = worst44 <= 1 + 1e-9 and ratio44 > 0.99 and abs(ratio24 - gamma) < 1e-2
    return Evidence(
        kind="witness",
        passed=passed,
        summary=f"max gap / Eq. 4.4 = {worst44:.3f} <= 1 over random pairs (gap / Eq. 2.4 <= "
        f"{worst24:.3f}); witness (gamma = 0.9, eps_T = 1e-4): gap / Eq. 4.4 = {ratio44:.5f}, "
        f"gap / Eq. 2.4 = {ratio24:.5f} ~ gamma",
        instances=profile.instances,
        worst_ratio=worst44,
        witness={"gamma": gamma, "eps_t": et, "gap": gap, "gap_over_eq_4_4": ratio44,
                 "gap_over_eq_2_4": ratio24},
    )
