"""Sec. 6.2.1-6.2.2: V_MAX interpolation's transition and backup (Eq. 6.3), its target
(Eq. 6.4), its correspondence with BBE's bonus (Eq. 6.5), and its optimism with respect to the
empirical MDP.

Each printed formula is written out (``printed_eq_6_3`` ...) and evaluated against the code
(``tabular.backups``, ``tabular.rules.vmi_target`` and ``vmi_weight``).
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from tabular import rules
from tabular.backups import empirical_backup, mbie_backup, vmi_backup, vmi_target

from ..ledger import Evidence, Profile, Status, check, claim
from ._backup_rows import _rows
from ._definitions import agreement

claim(
    "sec-6.2.1",
    "Sec. 6.2.1 (VMI's transition)",
    "VMI's transition, (1 - eps_T/2) T_tilde on the successors plus eps_T/2 on s_max, lies at "
    "L1 distance exactly eps_T from T_tilde extended by 0 on s_max (so inside MBIE's ball), and "
    "for values V <= V_MAX the VMI backup lies between the empirical backup and MBIE's backup "
    "with a V_MAX state: optimistic for the empirical MDP, never above MBIE.",
    Status.HOLDS,
)
claim(
    "eq-6.3",
    "Sec. 6.2.1, Eq. 6.3",
    "The two lines of Eq. 6.3 are equal: R + gamma(e V_MAX + (1-e) sum T V) = "
    "R + gamma sum T (e V_MAX + (1-e) V) with e = eps_T/2, because T sums to 1. "
    "tabular.backups.vmi_backup with weight eps_T/2 (tabular.rules.vmi_expectation) computes "
    "both (code = printed formula).",
    Status.HOLDS,
)
claim(
    "eq-6.4",
    "Sec. 6.2.2, Eq. 6.4",
    "The two lines of Eq. 6.4 are equal: R + gamma(lam B V_MAX + (1 - lam B) V') = "
    "R + gamma lam B (V_MAX - V') + gamma V'. tabular.rules.vmi_target(r, V', lam B, V_MAX, "
    "gamma), which deep.targets' 'vmi' rule calls, computes both (code = printed formula).",
    Status.HOLDS,
)
claim(
    "eq-6.5",
    "Sec. 6.2.2, Eq. 6.5",
    "With lam = kappa/(gamma V_MAX) (and kappa B <= gamma V_MAX so that the VMI weight lam B is "
    "in [0, 1]), the VMI target minus the BBE target R + kappa B + gamma V' is exactly "
    "-gamma lam B V' = -kappa B V'/V_MAX: they coincide iff V' = 0 (or B = 0) and differ by a "
    "fraction V'/V_MAX of the bonus otherwise ('identical when V(s') is small' is first order). "
    "tabular.rules.vmi_weight(kappa, B, gamma, V_MAX) computes the printed lam B, clipped to "
    "[0, 1] where it leaves it (there the printed interpolation would extrapolate past V_MAX or "
    "turn pessimistic); code = printed formula with that reading.",
    Status.HOLDS,
)


@check("sec-6.2.1")
def vmi_transition_in_ball(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("sec-6.2.1", "rows"))
    worst_l1 = 0.0
    order_ok = True
    for p, v, eps, gamma, r in _rows(rng, profile.instances):
        t_vmi = np.append((1 - eps / 2) * p, eps / 2)
        worst_l1 = max(worst_l1, abs(np.abs(t_vmi - np.append(p, 0.0)).sum() - eps))
        vmi = float(vmi_backup(r, p, v, gamma, eps / 2, 10.0))
        emp = float(empirical_backup(r, p, v, gamma))
        mb = float(mbie_backup(r, p, v, gamma, eps, v_max=10.0))
        order_ok &= emp - 1e-12 <= vmi <= mb + 1e-12
        order_ok &= abs(vmi - (r + gamma * t_vmi @ np.append(v, 10.0))) <= 1e-12
    return Evidence(
        kind="property",
        passed=worst_l1 <= 1e-12 and order_ok,
        summary=f"| ||T_vmi - T_tilde||_1 - eps_T | <= {worst_l1:.1e}; empirical <= VMI <= MBIE "
        "on every row",
        instances=profile.instances,
    )


@check("eq-6.3")
def eq_6_3_lines_symbolic(profile: Profile) -> Evidence:
    t1, t2, v1, v2, v3, R, g, e, vm = sp.symbols("t1 t2 v1 v2 v3 R gamma e V_MAX")
    T = [t1, t2, 1 - t1 - t2]
    V = [v1, v2, v3]
    line1 = R + g * (e * vm + (1 - e) * sum(t * x for t, x in zip(T, V, strict=True)))
    line2 = R + g * sum(t * (e * vm + (1 - e) * x) for t, x in zip(T, V, strict=True))
    residual = sp.expand(line1 - line2)
    return Evidence(kind="symbolic", passed=residual == 0,
                    summary="line 1 - line 2 of Eq. 6.3 expands to 0 (three successors)",
                    residual=str(residual))


@check("eq-6.4")
def eq_6_4_lines_symbolic(profile: Profile) -> Evidence:
    R, g, lam, B, vm, v = sp.symbols("R gamma lambda B V_MAX V")
    residual = sp.expand(R + g * (lam * B * vm + (1 - lam * B) * v)
                         - (R + g * lam * B * (vm - v) + g * v))
    return Evidence(kind="symbolic", passed=residual == 0,
                    summary="line 1 - line 2 of Eq. 6.4 expands to 0", residual=str(residual))


def printed_eq_6_3(r: float, p: np.ndarray, v: np.ndarray, eps_t: float, v_max: float,
                   gamma: float) -> tuple[float, float]:
    r"""Eq. 6.3's two printed lines, ``\tilde R + \gamma (\frac{\epsilon_T}{2} V_{MAX} +
    (1 - \frac{\epsilon_T}{2}) \sum_{s'} \tilde T(s') V(s'))`` and ``\tilde R + \gamma
    \sum_{s'} \tilde T(s') (\frac{\epsilon_T}{2} V_{MAX} + (1 - \frac{\epsilon_T}{2})
    V(s'))``."""
    e = eps_t / 2
    first = r + gamma * (e * v_max + (1 - e) * sum(p[j] * v[j] for j in range(len(p))))
    second = r + gamma * sum(p[j] * (e * v_max + (1 - e) * v[j]) for j in range(len(p)))
    return float(first), float(second)


def printed_eq_6_4(r: float, lam: float, bonus: float, v_max: float, v_next: float,
                   gamma: float) -> tuple[float, float]:
    r"""Eq. 6.4's two printed lines, ``R + \gamma (\lambda \mathcal B V_{MAX} + (1 - \lambda
    \mathcal B) V(s'))`` and ``R + \gamma \lambda \mathcal B (V_{MAX} - V(s')) + \gamma
    V(s')``."""
    first = r + gamma * (lam * bonus * v_max + (1 - lam * bonus) * v_next)
    second = r + gamma * lam * bonus * (v_max - v_next) + gamma * v_next
    return first, second


def printed_eq_6_5(kappa: float, gamma: float, v_max: float) -> float:
    r"""Eq. 6.5 as printed: ``\lambda = \frac{\kappa}{\gamma V_{MAX}}``."""
    return kappa / (gamma * v_max)


@check("eq-6.3")
def vmi_backup_is_printed_eq_6_3(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-6.3", "printed"))
    impl, direct, line_gap, n = [], [], 0.0, 0
    for p, v, eps, gamma, r in _rows(rng, profile.instances):
        first, second = printed_eq_6_3(r, p, v, eps, 10.0, gamma)
        line_gap = max(line_gap, abs(first - second))
        impl += [float(vmi_backup(r, p, v, gamma, eps / 2, 10.0)),
                 float(rules.vmi_expectation(r, p, v, gamma, eps / 2, 10.0))]
        direct += [first, first]
        n += 1
    ev = agreement("Eq. 6.3", np.array(impl), np.array(direct), instances=n, atol=1e-12,
                   rtol=1e-12, uses=[("vmi_expectation", ["tabular/backups.py"])])
    return Evidence(**{**ev.to_dict(), "passed": ev.passed and line_gap <= 1e-12,
                       "summary": ev.summary + f"; the two printed lines agree within "
                       f"{line_gap:.1e}"})


@check("eq-6.4")
def vmi_target_is_printed_eq_6_4(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-6.4", "printed"))
    N = profile.instances
    r, gamma = rng.uniform(0, 1, N), rng.uniform(0, 0.99, N)
    v_max = rng.uniform(1, 100, N)
    v_next = rng.uniform(0, 1, N) * v_max
    bonus = rng.uniform(0, 1, N)
    lam = rng.uniform(0, 1, N)  # lam B in [0, 1]
    lines = [printed_eq_6_4(r[i], lam[i], bonus[i], v_max[i], v_next[i], gamma[i])
             for i in range(N)]
    line_gap = max(abs(a - b) for a, b in lines) / float(v_max.max())
    direct = np.array([a for a, _ in lines])
    impl = np.concatenate([rules.vmi_target(r, v_next, lam * bonus, v_max, gamma),
                           vmi_target(r, v_next, lam * bonus, v_max, gamma)])
    ev = agreement("Eq. 6.4", impl, np.concatenate([direct, direct]), instances=N, atol=1e-12,
                   rtol=1e-12, uses=[("vmi_target", ["deep/targets.py", "tabular/iteration.py"])])
    return Evidence(**{**ev.to_dict(), "passed": ev.passed and line_gap <= 1e-12,
                       "summary": ev.summary + f"; the two printed lines agree within "
                       f"{line_gap:.1e} V_MAX"})


@check("eq-6.5")
def vmi_weight_is_printed_eq_6_5(profile: Profile) -> Evidence:
    """rules.vmi_weight against the printed lambda times B, clipped to [0, 1]; half the inputs
    have lambda B above 1 (where the code clips)."""
    rng = np.random.default_rng(profile.rng_seed("eq-6.5", "printed"))
    N = profile.instances
    gamma, v_max = rng.uniform(0.05, 0.99, N), rng.uniform(1, 100, N)
    bonus = rng.uniform(0, 1, N)
    kappa = rng.uniform(0, 2, N) * gamma * v_max  # lambda B up to 2
    printed = np.array([printed_eq_6_5(kappa[i], gamma[i], v_max[i]) * bonus[i]
                        for i in range(N)])
    code = np.array([rules.vmi_weight(kappa[i], bonus[i], float(gamma[i]), v_max[i])
                     for i in range(N)])
    code_vec = rules.vmi_weight(kappa, bonus, 0.5, v_max * gamma / 0.5)  # same lambda, array path
    clipped = int(np.sum(printed > 1))
    expected = np.clip(printed, 0.0, 1.0)
    ev = agreement("Eq. 6.5", np.concatenate([code, code_vec]),
                   np.concatenate([expected, expected]), instances=N, atol=1e-12, rtol=1e-12,
                   reading=f"with lambda B clipped to [0, 1]: {clipped} of {N} printed values "
                   "exceed 1", uses=[("vmi_weight", ["deep/targets.py"])],
                   details={"clipped": clipped})  # fmt: skip
    return ev


@check("eq-6.5")
def eq_6_5_correspondence(profile: Profile) -> Evidence:
    R, g, k, B, vm, v = sp.symbols("R gamma kappa B V_MAX V", positive=True)
    lam = k / (g * vm)
    vmi = R + g * (lam * B * vm + (1 - lam * B) * v)
    bbe = R + k * B + g * v
    residual = sp.simplify(vmi - bbe + g * lam * B * v)
    at_zero = sp.simplify((vmi - bbe).subs(v, 0))
    rng = np.random.default_rng(profile.rng_seed("eq-6.5", "num"))
    n = profile.instances
    gm, vmax = rng.uniform(0.1, 0.99, n), rng.uniform(1, 100, n)
    b = rng.uniform(0, 1, n)
    kap = rng.uniform(0, 1, n) * gm * vmax  # kappa B <= gamma V_MAX: weight in [0, 1]
    vn, r = rng.uniform(0, 1, n) * vmax, rng.uniform(0, 1, n)
    lam_n = kap / (gm * vmax)
    diff = vmi_target(r, vn, lam_n * b, vmax, gm) - (r + kap * b + gm * vn)
    err = float(np.max(np.abs(diff + gm * lam_n * b * vn)))
    zero = float(np.max(np.abs(vmi_target(r, 0.0, lam_n * b, vmax, gm) - (r + kap * b))))
    return Evidence(
        kind="symbolic",
        passed=residual == 0 and at_zero == 0 and err <= 1e-9 and zero <= 1e-12,
        summary="VMI - BBE + gamma lam B V' simplifies to 0 and VMI - BBE = 0 at V' = 0; "
        f"numerically (vmi_target) the difference is -gamma lam B V' within {err:.1e}",
        instances=n,
        residual=str(residual),
    )


claim(
    "sec-6.2.1-optimistic",
    "Sec. 6.2.1 ('guaranteed to be optimistic compared to' the empirical MDP)",
    "Under the thesis's premises, rewards in [0, r_max] (so every empirical reward R_tilde, an "
    "average of observed rewards, is in [0, r_max]) and V_MAX >= r_max / (1 - gamma) a bound on "
    "the values (so every empirical value is in [0, V_MAX]), VMI is optimistic with respect to "
    "the empirical MDP. Derivation: for any V <= V_MAX and weight w(s, a) in [0, 1] (Eq. 6.3's "
    "w = eps_T/2 among them), the VMI backup minus the empirical one is gamma w (V_MAX - "
    "sum_s' T_tilde(s') V(s')) >= 0; the VMI operator is monotone and a gamma-contraction, so "
    "iterating it from the empirical fixed point V_e (<= V_MAX) gives a non-decreasing sequence "
    "that converges to VMI's fixed point, hence V_VMI >= V_e state by state. (This entry first "
    "recorded the sentence as a text error, with a one-state model of empirical reward 2, "
    "gamma 0.9, V_MAX 10, w 0.5: empirical value 20, VMI value 130/11. That model violates the "
    "premise, its empirical reward exceeds r_max = (1 - gamma) V_MAX = 1 and its empirical "
    "value exceeds V_MAX, so it is not a counterexample; the last check records that it is "
    "outside the premises.)",
    Status.HOLDS,
)


def _fixed(P: np.ndarray, R: np.ndarray, gamma: float, method: str, **kw) -> np.ndarray:
    from tabular.backups import optimistic_value_iteration

    known = np.ones(R.shape, bool)
    return optimistic_value_iteration((P, R, known), gamma, method=method, tol=1e-11, **kw).v


@check("sec-6.2.1-optimistic")
def vmi_optimistic_under_the_premises(profile: Profile) -> Evidence:
    """Random empirical models satisfying the premises (R_tilde in [0, r_max], V_MAX >=
    r_max / (1 - gamma)), weights in [0, 1]: empirical values <= V_MAX; every backup's gain is
    gamma w (V_MAX - T_tilde V) >= 0; the fixed points are ordered; and VMI's iteration from
    the empirical fixed point never decreases."""
    rng = np.random.default_rng(profile.rng_seed("sec-6.2.1-optimistic", "premises"))
    n = max(20, min(profile.instances, 200) // 2)
    worst_fixed, worst_gain, gain_err, worst_emp, worst_step = np.inf, np.inf, 0.0, 0.0, np.inf
    for k in range(n):
        S, A = int(rng.integers(1, 6)), int(rng.integers(1, 4))
        gamma, r_max = float(rng.uniform(0.3, 0.97)), float(rng.choice([1.0, 2.5]))
        v_max = r_max / (1 - gamma) * (1.0 if k % 2 else float(rng.uniform(1, 2)))
        P = rng.dirichlet(np.full(S, 0.5), (S, A))
        R = rng.uniform(0, r_max, (S, A))
        R[0, 0] = r_max  # the premise's edge
        w = rng.uniform(0, 1, (S, A)) if k % 3 else np.full((S, A), rng.uniform(0, 1))
        v_emp = _fixed(P, R, gamma, "empirical")
        worst_emp = max(worst_emp, float(v_emp.max() / v_max))
        v_vmi = _fixed(P, R, gamma, "vmi", weight=w, v_max=v_max)
        worst_fixed = min(worst_fixed, float(np.min(v_vmi - v_emp)) / v_max)
        # one backup at a random V in [0, V_MAX]: the gain and its closed form
        V = rng.uniform(0, v_max, S)
        gain = vmi_backup(R, P, V, gamma, w, v_max) - empirical_backup(R, P, V, gamma)
        closed = gamma * w * (v_max - P @ V)
        gain_err = max(gain_err, float(np.max(np.abs(gain - closed))) / v_max)
        worst_gain = min(worst_gain, float(gain.min()) / v_max)
        # monotone iteration from V_e: V_e <= T V_e <= T^2 V_e ...
        v = v_emp
        for _ in range(5):
            nxt = vmi_backup(R, P, v, gamma, w, v_max).max(axis=1)
            worst_step = min(worst_step, float(np.min(nxt - v)) / v_max)
            v = nxt
    passed = (worst_emp <= 1 + 1e-9 and worst_fixed >= -1e-9 and worst_gain >= -1e-12
              and gain_err <= 1e-12 and worst_step >= -1e-9)
    return Evidence(
        kind="property",
        passed=bool(passed),
        summary=f"{n} random models within the premises (R_tilde <= r_max, V_MAX >= "
        f"r_max/(1-gamma), weights in [0, 1]): max V_empirical / V_MAX = {worst_emp:.6g} <= 1; "
        f"one backup's gain = gamma w (V_MAX - T_tilde V) within {gain_err:.1e} V_MAX, least "
        f"{worst_gain:.3g} V_MAX >= 0; VMI's iteration from V_e never decreases (least step "
        f"{worst_step:.1e} V_MAX); min over states of V_VMI - V_empirical = {worst_fixed:.3g} "
        "V_MAX >= 0",
        instances=n,
        details={"max_empirical_over_vmax": worst_emp, "min_fixed_point_gap": worst_fixed,
                 "min_backup_gain": worst_gain, "min_iteration_step": worst_step},
    )


@check("sec-6.2.1-optimistic")
def one_step_gain_symbolic(profile: Profile) -> Evidence:
    """The derivation's two algebraic facts: the backup gain factors as gamma w (V_MAX - T V)
    (three successors, T summing to 1), and rewards in [0, r_max] bound the empirical value by
    the geometric series r_max / (1 - gamma)."""
    t1, t2, v1, v2, v3, R, g, w, vm = sp.symbols("t1 t2 v1 v2 v3 R gamma w V_MAX")
    T, V = [t1, t2, 1 - t1 - t2], [v1, v2, v3]
    tv = sum(t * x for t, x in zip(T, V, strict=True))
    vmi = R + g * (w * vm + (1 - w) * tv)
    residual = sp.expand(vmi - (R + g * tv) - g * w * (vm - tv))
    # the empirical value is a discounted sum of rewards in [0, r_max]: its partial sums
    # S_K = r_max (1 - gamma^K)/(1 - gamma) (induction: S_0 = 0, S_{K+1} - S_K = r_max gamma^K)
    # stay below r_max / (1 - gamma), the gap being r_max gamma^K / (1 - gamma) >= 0
    K, r_max, gamma = sp.symbols("K r_max gamma", positive=True)
    S_K = r_max * (1 - gamma**K) / (1 - gamma)
    step = sp.cancel(sp.expand(S_K.subs(K, K + 1) - S_K - r_max * gamma**K))
    gap = sp.cancel(sp.expand(r_max / (1 - gamma) - S_K - r_max * gamma**K / (1 - gamma)))
    base = S_K.subs(K, 0)
    return Evidence(
        kind="proof-step",
        passed=residual == 0 and step == 0 and gap == 0 and base == 0,
        summary="VMI backup - empirical backup - gamma w (V_MAX - T V) expands to 0 (each factor "
        "gamma, w, V_MAX - T V is >= 0 when V <= V_MAX); the partial sums S_K = r_max (1 - "
        "gamma^K)/(1 - gamma) of sum_k gamma^k r_max satisfy S_0 = 0, S_{K+1} - S_K = r_max "
        "gamma^K and r_max/(1 - gamma) - S_K = r_max gamma^K/(1 - gamma) >= 0 (residuals "
        f"{step}, {gap}): rewards in [0, r_max] give empirical values in [0, V_MAX]",
        residual=str([residual, step, gap]),
    )


@check("sec-6.2.1-optimistic")
def former_counterexample_violates_the_premise(profile: Profile) -> Evidence:
    """The model the entry once recorded against the sentence: one state, empirical reward 2,
    gamma 0.9, V_MAX 10, w 0.5. It breaks the premise (R_tilde = 2 > r_max = (1 - gamma)
    V_MAX = 1, so its empirical value 20 > V_MAX), and only there is VMI below the empirical
    value: raising V_MAX to a true bound on the values (>= 20) restores the order."""
    one_p, one_r, gamma, v_max, w = np.ones((1, 1, 1)), np.array([[2.0]]), 0.9, 10.0, 0.5
    r_max = (1 - gamma) * v_max
    v_emp = float(_fixed(one_p, one_r, gamma, "empirical")[0])
    v_vmi = float(_fixed(one_p, one_r, gamma, "vmi", weight=w, v_max=v_max)[0])
    v_ok = float(_fixed(one_p, one_r, gamma, "vmi", weight=w, v_max=2.0 / (1 - gamma))[0])
    outside = bool(one_r[0, 0] > r_max and v_emp > v_max)
    passed = (outside and abs(v_emp - 20.0) < 1e-8 and abs(v_vmi - 130 / 11) < 1e-8
              and v_ok >= v_emp - 1e-8)
    return Evidence(
        kind="property",
        passed=passed,
        summary=f"the former counterexample is outside the premises: R_tilde = 2 > r_max = "
        f"(1 - gamma) V_MAX = {r_max:g} and V_empirical = {v_emp:.6g} > V_MAX = {v_max:g}; there "
        f"V_VMI = {v_vmi:.6g}; with V_MAX = r_max/(1-gamma) = 20 (the premise restored) V_VMI = "
        f"{v_ok:.6g} >= V_empirical",
        instances=1,
        details={"outside_premises": {"R_tilde": 2.0, "gamma": gamma, "v_max": v_max,
                                      "weight": w, "r_max_implied": r_max,
                                      "v_empirical": v_emp, "v_vmi": v_vmi},
                 "premise_restored": {"v_max": 2.0 / (1 - gamma), "v_vmi": v_ok}},
    )
