"""Sec. 4.2 and 4.2.1: V_MAX of a goal-reaching task (the section's first paragraph), the V_MAX
simulation lemma (Eq. 4.12, Theorem 2 / Eq. 4.13), its proof, its tightness witness
(Sec. 4.2.1), the remark after Theorem 2 and its monotonicity in eps_T.

Sec. 4.2.1 shares this module with Sec. 4.2 because the ledger lists its claim between those
of Sec. 4.2 (``sec-4.2.1`` comes before ``sec-4.2-remark`` and ``thm-2-monotone``).
"""

from __future__ import annotations

import itertools

import numpy as np
import sympy as sp

import tabular
from simlemma import bounds, witnesses

from ..ledger import Evidence, Profile, Status, check, claim
from . import _value_shaping as vs
from ._chain_pairs import (
    FAMILIES,
    TIGHT_SYM,
    VMAX_SYM,
    StepAudit,
    _residual,
    _two_state_gap,
    audit_evidence,
    chain_value,
    draw_chain_pair,
    er,
    et,
    g,
    ratio_evidence,
    vm,
)


def draw_vmax_pair(rng: np.random.Generator, family: str) -> dict:
    """A pair with non-negative rewards of arbitrary scale; half are goal-reaching chains
    (an absorbing zero-reward state), where V_MAX is far below R_MAX/(1-gamma)."""
    d = draw_chain_pair(rng, family)
    scale = float(rng.choice([1.0, rng.uniform(0.1, 10)]))
    P, Ph, R, Rh = d["P"], d["Ph"], d["R"] * scale, d["Rh"] * scale
    if rng.random() < 0.5:  # goal-reaching: state 0 absorbing with reward 0 in both models
        P, Ph = P.copy(), Ph.copy()
        P[0], Ph[0] = np.eye(len(R))[0], np.eye(len(R))[0]
        R, Rh = R.copy(), Rh.copy()
        R[0] = Rh[0] = 0.0
    gm = d["gamma"]
    v, vh = chain_value(P, R, gm), chain_value(Ph, Rh, gm)
    return {"P": P, "Ph": Ph, "R": R, "Rh": Rh, "gamma": gm, "v": v, "vh": vh,
            "v_max": float(max(v.max(), vh.max())),
            "eps_t": float(min(2.0, np.abs(P - Ph).sum(1).max())),
            "eps_r": float(np.abs(R - Rh).max())}


def vmax_pairs(profile: Profile, claim_id: str, n: int | None = None) -> list[dict]:
    rng = np.random.default_rng(profile.rng_seed(claim_id, "vmax"))
    n = profile.instances if n is None else n
    return [draw_vmax_pair(rng, FAMILIES[i % 3]) for i in range(n)]


claim(
    "sec-4.2-goal",
    "Sec. 4.2, first paragraph ('V_MAX = R_MAX = 1' for a goal-reaching task)",
    "In a goal-reaching MDP whose only positive reward is 1, collected once (on entering a goal "
    "that ends the episode, i.e. is absorbing with reward 0 afterwards, or paid by the goal "
    "once before an absorbing zero-reward state), every discounted return is at most 1, so "
    "Q^pi(s, a) <= 1 = R_MAX for every policy and V_MAX = 1 is a valid value bound for Theorem "
    "2; max Q* = 1 exactly when some state-action enters the goal with probability 1 (else it "
    "is below 1). Step costs (negative rewards) keep this. A goal that keeps paying 1 while the "
    "agent stays has V = 1/(1-gamma), and Theorem 2 with V_MAX = 1 fails there.",
    Status.TEXT_ERROR,
    erratum="Sec. 4.2, first paragraph: 'in a goal-reaching task where the agent receives a "
    "reward of 1 for achieving the goal, V_MAX = R_MAX = 1' omits the condition it needs in "
    "chapter 4's infinite-horizon discounted setting: the reward is collected once (the episode "
    "ends, or the goal is absorbing with reward 0 afterwards) and no other reward is positive. "
    "Then Q^pi <= 1 for every policy, with equality for Q* exactly when some state-action "
    "reaches the goal surely in one step (otherwise 1 is an upper bound, not the maximum). A "
    "goal that keeps paying 1 has V(goal) = 1/(1-gamma) (10 at gamma = 0.9), and Eq. 4.13 with "
    "V_MAX = 1 is then violated (gap 9 vs bound 0.9 on a two-state pair).",
)


#: Certified solve tolerance for the goal-reaching MDPs (``||v - V*||_inf``).
_GOAL_TOL = 1e-11


@check("sec-4.2-goal")
def goal_reward_once_caps_values(profile: Profile) -> Evidence:
    """Random goal graphs (absorbing goal, sparse stochastic edges), reward 1 once: max Q* <= 1,
    = 1 iff a state-action enters the goal surely; pairs of such MDPs respect Eq. 4.13 with
    V_MAX = 1."""
    rng = np.random.default_rng(profile.rng_seed("sec-4.2-goal", "once"))
    n = max(40, min(600, profile.instances // 2))
    top, attained, below, strict_max, at_goal_err = 0.0, 0, 0, 0.0, 0.0
    n_sure = n_unsure = 0  # cost-free instances with and without a sure edge into the goal
    pair_ratio, pairs = 0.0, 0
    for i in range(n):
        sure = i % 2 == 0
        P, gm = vs.random_goal_graph(rng, sure_edge=sure)
        cost = float(rng.choice([0.0, 0.0, 0.05]))
        q = tabular.solve(vs.goal_mdp(P, gm, "once", cost), tol=_GOAL_TOL).q
        top = max(top, float(q.max()))
        if cost == 0.0:
            n_sure += sure
            n_unsure += not sure
            if sure:
                attained += int(abs(q.max() - 1.0) <= 1e-9)
            else:
                below += int(q.max() < 1.0 - 1e-9)
                strict_max = max(strict_max, float(q.max()))
        qg = tabular.solve(vs.goal_mdp(P, gm, "at-goal", cost), tol=_GOAL_TOL).q
        top = max(top, float(qg.max()))
        at_goal_err = max(at_goal_err, float(np.abs(qg[0] - 1.0).max()))
        # Theorem 2 with V_MAX = 1 on a pair of reward-once MDPs and a random policy
        S, A = P.shape[:2]
        lam = float(rng.choice([0.05, rng.uniform(0, 1)]))
        Q = rng.dirichlet(np.full(S, 0.3), size=(S, A))
        M = vs.goal_mdp(P, gm, "once")
        Mh = vs.goal_mdp((1 - lam) * P + lam * Q, gm, "once")
        pi = rng.integers(0, A, S)
        rows = np.arange(S)
        e_t = float(min(2.0, np.abs(M.P[rows, pi] - Mh.P[rows, pi]).sum(1).max()))
        e_r = float(np.abs(M.R[rows, pi] - Mh.R[rows, pi]).max())
        gap = float(np.abs(tabular.evaluate(M, pi) - tabular.evaluate(Mh, pi)).max())
        bound = float(bounds.tight_vmax(gm, e_t, e_r, 1.0))
        if bound > 0:
            pair_ratio = max(pair_ratio, gap / bound)
            pairs += 1
    return Evidence(
        kind="property",
        passed=top <= 1.0 + 1e-9 and at_goal_err <= 1e-9 and attained == n_sure > 0
        and below == n_unsure > 0 and pair_ratio <= 1.0 + 1e-9 and pairs > 0,
        summary=f"{n} random goal-reaching MDPs, reward 1 once (on arrival, or paid by the goal "
        f"once), with and without step costs: max Q* = {top:.6f} <= 1; among the cost-free ones "
        f"max Q* = 1 on {attained}/{n_sure} with a sure edge into the goal and < 1 on "
        f"{below}/{n_unsure} without (largest {strict_max:.6f}); {pairs} reward-once pairs: "
        f"gap / Eq. 4.13 at V_MAX = 1 <= {pair_ratio:.4f}",
        instances=2 * n + pairs,
        worst_ratio=top,
    )


@check("sec-4.2-goal")
def goal_that_keeps_paying_breaks_v_max_one(profile: Profile) -> Evidence:
    """The condition is needed: a goal that pays 1 on every step is worth 1/(1-gamma); a
    two-state pair then has a gap far above Eq. 4.13 evaluated with V_MAX = 1."""
    rng = np.random.default_rng(profile.rng_seed("sec-4.2-goal", "forever"))
    n = max(20, min(400, profile.instances // 4))
    err, top = 0.0, 0.0
    for _ in range(n):
        P, gm = vs.random_goal_graph(rng, sure_edge=bool(rng.random() < 0.5))
        v = tabular.solve(vs.goal_mdp(P, gm, "forever"), tol=_GOAL_TOL).v
        err = max(err, abs(float(v[0]) - 1 / (1 - gm)) * (1 - gm))
        top = max(top, float(v.max()))
    gm = 0.9
    P, Ph = np.zeros((2, 1, 2)), np.zeros((2, 1, 2))
    P[1, 0, 0] = 1.0  # s1 enters the goal
    Ph[1, 0, 1] = 1.0  # in the estimate s1 loops on itself
    M, Mh = vs.goal_mdp(P, gm, "forever"), vs.goal_mdp(Ph, gm, "forever")
    gap = float(np.abs(tabular.evaluate(M, [0, 0]) - tabular.evaluate(Mh, [0, 0])).max())
    e_t = float(np.abs(M.P[:, 0] - Mh.P[:, 0]).sum(1).max())
    e_r = float(np.abs(M.R - Mh.R).max())
    b1 = float(bounds.tight_vmax(gm, e_t, e_r, 1.0))
    v_goal = float(tabular.evaluate(M, [0, 0])[0])
    g_, t = sp.symbols("gamma t", positive=True)
    series = sp.simplify(sp.summation(g_**t, (t, 0, sp.oo)).args[0][0] - 1 / (1 - g_))
    return Evidence(
        kind="witness",
        passed=err <= 1e-9 and top > 1.0 and gap > b1 and series == 0,
        summary=f"goal paying 1 per step: V*(goal) = 1/(1-gamma) on {n} random goal graphs "
        f"(max scaled error {err:.1e}), max V* = {top:.2f} > 1; sum_t gamma^t - 1/(1-gamma) = "
        f"{series}; pair at gamma = {gm}: V(goal) = {v_goal:.2f}, gap {gap:.2f} > Eq. 4.13 with "
        f"V_MAX = 1 = {b1:.2f} (eps_T = {e_t:g}, eps_R = {e_r:g})",
        instances=n + 1,
        counterexample={"gamma": gm, "V_goal": v_goal, "gap": gap, "eps_t": e_t, "eps_r": e_r,
                        "eq_4_13_at_v_max_1": b1},
        residual=str(series),
    )


claim(
    "eq-4.12",
    "Sec. 4.2, Eq. 4.12",
    "Recursion of the V_MAX proof: with non-negative rewards in both models, values at most "
    "V_MAX and Eq. 4.2-4.3, at every state |V_s - V_hat_s| <= eps_R + gamma (eps_T/2) V_MAX + "
    "gamma (1 - eps_T/2) ||V - V_hat||_inf.",
    Status.HOLDS,
)


@check("eq-4.12")
def vmax_recursion_on_pairs(profile: Profile) -> Evidence:
    meas, clm = [], []
    for d in vmax_pairs(profile, "eq-4.12"):
        gm, e = d["gamma"], d["eps_t"]
        D = np.abs(d["v"] - d["vh"])
        meas.append(float(D.max()))
        clm.append(d["eps_r"] + gm * e / 2 * d["v_max"] + gm * (1 - e / 2) * D.max())
    return ratio_evidence("|V_s - V_hat_s| / right side of Eq. 4.12", meas, clm)


claim(
    "thm-2",
    "Theorem 2, Eq. 4.13",
    "V_MAX simulation lemma: with non-negative rewards, values of both models at most V_MAX and "
    "Eq. 4.2-4.3, |V - V_hat| <= (eps_R + gamma (eps_T/2) V_MAX)/(1 - gamma (1 - eps_T/2)) for "
    "every policy and state; for eps_R <= (1-gamma) V_MAX a pair attains it.",
    Status.TIGHT,
)


@check("thm-2")
def vmax_bound_on_pairs(profile: Profile) -> Evidence:
    meas, clm = [], []
    for d in vmax_pairs(profile, "thm-2"):
        if d["v_max"] == 0:
            continue
        meas.append(float(np.abs(d["v"] - d["vh"]).max()))
        clm.append(bounds.tight_vmax(d["gamma"], d["eps_t"], d["eps_r"], d["v_max"]))
    return ratio_evidence("|V - V_hat| / Eq. 4.13 (V_MAX measured on the pair)", meas, clm)


@check("thm-2")
def vmax_bound_attained(profile: Profile) -> Evidence:
    worst, n = 0.0, 0
    for gm, e_t, vmx, frac in itertools.product((0.0, 0.5, 0.95), (0.0, 0.4, 2.0), (1.0, 7.0),
                                                (0.0, 0.5, 1.0)):
        c = witnesses.tight_vmax(gm, e_t, frac * (1 - gm) * vmx, vmx).check()
        worst = max(worst, c.relative_error if c.reward_min >= 0 else np.inf)
        n += 1
    return Evidence(
        kind="witness",
        passed=worst <= 1e-12,
        summary=f"Sec. 4.2.1 witness for eps_R <= (1-gamma) V_MAX: |gap/bound - 1| <= {worst:.1e}"
        f" on {n} points",
        instances=n,
        worst_ratio=1 + worst,
    )


claim(
    "thm-2-proof",
    "Sec. 4.2, proof of Theorem 2 (lines before Eq. 4.12)",
    "Proof step audit of Theorem 2: the Bellman expansion, the reward step, the overlap "
    "identity, dropping <P_hat - P_bar, V_hat> >= 0 (needs V_hat >= 0), Hölder, the passage to "
    "Eq. 4.12 and solving the recursion all hold; but the cited '||P_bar_s||_1 <= 1 - eps_T/2 "
    "from Eq. 4.9' is false (Eq. 4.9 is a lower bound). The step holds for another reason: "
    "with e_s = ||P_s - P_hat_s||_1 <= eps_T, the right side is gamma((e_s/2) V_MAX + "
    "(1 - e_s/2) D), a convex combination increasing in e_s because D = ||V - V_hat|| <= V_MAX.",
    Status.TEXT_ERROR,
    erratum="Sec. 4.2, sentence before Eq. 4.12: 'we use the relation ||P_bar_{s0}||_1 <= "
    "1 - eps_T/2 from Equation 4.9' cites Eq. 4.9 in the wrong direction (Eq. 4.9 gives >=, and "
    "rows closer than eps_T have overlap above 1 - eps_T/2; counterexample recorded). Corrected "
    "reasoning: ||P_s - P_bar_s||_1 = e_s/2 and ||P_bar_s||_1 = 1 - e_s/2 exactly (Eq. 4.8), so "
    "the bracket is (e_s/2) V_MAX + (1 - e_s/2) ||V - V_hat||_inf, which is non-decreasing in e_s "
    "since ||V - V_hat||_inf <= V_MAX; replacing e_s by eps_T gives Eq. 4.12.",
)


@check("thm-2-proof")
def theorem2_steps(profile: Profile) -> Evidence:
    audit, cex = StepAudit(), None
    for d in vmax_pairs(profile, "thm-2-proof"):
        gm, e, er_, vmx = d["gamma"], d["eps_t"], d["eps_r"], d["v_max"]
        for (P, R, v, Ph, Rh, vh) in ((d["P"], d["R"], d["v"], d["Ph"], d["Rh"], d["vh"]),
                                      (d["Ph"], d["Rh"], d["vh"], d["P"], d["R"], d["v"])):
            audit.instances += 1
            sel = v - vh >= 0
            sc = max(vmx, 1e-12)
            Pb = np.minimum(P, Ph)
            Dn = np.abs(v - vh).max()
            c0 = v - vh
            c1 = R - Rh + gm * (P @ v - Ph @ vh)
            c2 = np.abs(R - Rh) + gm * (P @ v - Ph @ vh)
            c3 = er_ + gm * (P @ v - Ph @ vh)
            c4 = er_ + gm * ((P - Pb) @ v - (Ph - Pb) @ vh + Pb @ (v - vh))
            c5 = er_ + gm * ((P - Pb) @ v + Pb @ (v - vh))
            c6 = er_ + gm * (np.abs(P - Pb).sum(1) * np.abs(v).max() + Pb.sum(1) * Dn)
            c7 = np.full_like(c6, er_ + gm * e / 2 * vmx + gm * (1 - e / 2) * Dn)
            audit.eq("Bellman expansion", c0[sel], c1[sel], sc)
            audit.le("|R - R_hat|", c1[sel], c2[sel], sc)
            audit.le("<= eps_R", c2[sel], c3[sel], sc)
            audit.eq("overlap identity", c3[sel], c4[sel], sc)
            audit.le("drop <P_hat - P_bar, V_hat>", c4[sel], c5[sel], sc)
            audit.le("Hölder", c5[sel], c6[sel], sc)
            audit.le("to Eq. 4.12 (corrected reasoning)", c6[sel], c7[sel], sc)
            audit.le("D <= V_MAX (used by the corrected reasoning)", Dn, vmx, sc)
            over = Pb.sum(1)
            if cex is None and np.any(over > 1 - e / 2 + 1e-6):
                s = int(np.argmax(over))
                cex = {"P": P.tolist(), "P_hat": Ph.tolist(), "state": s, "eps_T": e,
                       "||P_bar_s||_1": float(over[s]), "1 - eps_T/2": 1 - e / 2}
    x = sp.symbols("x")
    sol = sp.solve(sp.Eq(x, er + g * et / 2 * vm + g * (1 - et / 2) * x), x)[0]
    res = _residual(sol - VMAX_SYM)
    return audit_evidence(audit, "Theorem 2 proof", extra_ok=cex is not None and res == 0,
                          counterexample=cex, residual=str(res))


claim(
    "sec-4.2.1",
    "Sec. 4.2.1",
    "Tightness witness of Theorem 2: Sec. 4.1.4's pair with reward (1-gamma) V_MAX and estimated "
    "reward (1-gamma) V_MAX - eps_R; its gap at the rewarded state equals Eq. 4.13, and it is a "
    "valid pair (R_hat >= 0) exactly when eps_R <= (1-gamma) V_MAX.",
    Status.TEXT_ERROR,
    erratum="Sec. 4.2.1: as in Sec. 4.1.4 the text writes V(s_0) = V_MAX and V_hat(s_0) = "
    "((1-gamma)V_MAX - eps_R)/(1-gamma(1-eps_T/2)) for a construction whose states are s_1 and "
    "s_2 (it even states V_{s_1} = V_MAX just before). Corrected: V(s_1) and V_hat(s_1).",
)


@check("sec-4.2.1")
def vmax_witness_closed_form(profile: Profile) -> Evidence:
    r1 = (1 - g) * vm
    gap, _ = _two_state_gap(r1, r1 - er)
    res1 = _residual(gap[0] - VMAX_SYM)
    res2 = _residual(gap[1])
    vmax_true = _residual((sp.eye(2) - g * sp.eye(2)).LUsolve(sp.Matrix([r1, 0]))[0] - vm)
    cond = sp.solve_univariate_inequality((r1 - er >= 0).subs({g: sp.Rational(1, 2), vm: 4}), er)
    try:
        witnesses.tight_vmax(0.5, 0.3, 2.5, 4.0)
        rejected = False
    except ValueError:
        rejected = True
    return Evidence(
        kind="symbolic",
        passed=res1 == 0 and res2 == 0 and vmax_true == 0 and rejected,
        summary=f"gap(s_1) - Eq. 4.13 = {res1}; gap(s_2) = {res2}; V(s_1) - V_MAX = {vmax_true}; "
        f"R_hat >= 0 at gamma=1/2, V_MAX=4 iff {cond}; witness rejects eps_R > (1-gamma)V_MAX: "
        f"{rejected}",
        residual=str([res1, res2, vmax_true]),
    )


claim(
    "sec-4.2-remark",
    "Sec. 4.2, sentence after Theorem 2",
    "With V_MAX = 1/(1-gamma) (rewards in [0, 1]), Eq. 4.13 coincides with Theorem 1's Eq. 4.11.",
    Status.TEXT_ERROR,
    erratum="Sec. 4.2, after Theorem 2: 'this bound exactly matches Theorem 2' compares Theorem 2 "
    "with itself. Corrected: with V_MAX = 1/(1-gamma) Eq. 4.13 equals Theorem 1's Eq. 4.11 "
    "(verified: residual 0).",
)


@check("sec-4.2-remark")
def vmax_reduces_to_theorem1(profile: Profile) -> Evidence:
    res = _residual(VMAX_SYM.subs(vm, 1 / (1 - g)) - TIGHT_SYM)
    G = np.linspace(0, 0.99, 20)[:, None, None]
    E = np.linspace(0, 2, 11)[None, :, None]
    Rr = np.linspace(0, 1, 11)[None, None, :]
    num = float(np.max(np.abs(bounds.tight_vmax(G, E, Rr, 1 / (1 - G)) - bounds.tight(G, E, Rr))
                       * (1 - G)))
    return Evidence(
        kind="symbolic",
        passed=res == 0 and num <= 1e-12,
        summary=f"Eq. 4.13 at V_MAX = 1/(1-gamma) minus Eq. 4.11 = {res} (package functions "
        f"agree within {num:.1e} of V_MAX)",
        residual=str(res),
    )


claim(
    "thm-2-monotone",
    "Theorem 2 / Eq. 4.13, and the last sentence of Sec. 4.2.1",
    "Eq. 4.13 increases in eps_T when eps_R < (1-gamma) V_MAX and decreases when "
    "eps_R > (1-gamma) V_MAX (derivative proportional to (1-gamma) V_MAX - eps_R). In the "
    "second regime its smallest value, at eps_T = 2, is eps_R + gamma V_MAX > V_MAX, so Eq. "
    "4.13 exceeds the trivial bound V_MAX for every eps_T there and is never tight; the tight "
    "answer is V_MAX itself (the exact supremum min(Eq. 4.13, V_MAX) of beyond-thm-2).",
    Status.TEXT_ERROR,
    erratum="Sec. 4.2.1 closes with 'the bound in Theorem 2 is true in all cases, it is only "
    "proven to be tight when eps_R <= (1-gamma)V_MAX', leaving tightness open elsewhere; in fact "
    "for eps_R > (1-gamma)V_MAX Eq. 4.13 decreases in eps_T down to eps_R + gamma V_MAX at "
    "eps_T = 2, which already exceeds V_MAX (as eps_R > (1-gamma)V_MAX), so there the theorem "
    "never beats the trivial bound. Corrected statement: |V - V_hat| <= min(Eq. 4.13, V_MAX) "
    "for every eps_R, which is Eq. 4.13 when eps_R <= (1-gamma)V_MAX and V_MAX otherwise; "
    "both are attained (beyond-thm-2).",
)


@check("thm-2-monotone")
def vmax_monotonicity(profile: Profile) -> Evidence:
    deriv = sp.diff(VMAX_SYM, et)
    res = _residual(deriv * (1 - g * (1 - et / 2)) ** 2 - g / 2 * ((1 - g) * vm - er))
    gm, vmx = 0.9, 1.0
    e_r = 0.5  # > (1 - gamma) V_MAX = 0.1
    ee = np.linspace(0, 2, 21)
    f = bounds.tight_vmax(gm, ee, e_r, vmx)
    decreasing = bool(np.all(np.diff(f) < 0))
    # the smaller bound at eps_T = 2 is valid on pairs in this regime
    meas, clm = [], []
    for d in vmax_pairs(profile, "thm-2-monotone"):
        if d["v_max"] > 0 and d["eps_r"] > (1 - d["gamma"]) * d["v_max"]:
            meas.append(float(np.abs(d["v"] - d["vh"]).max()))
            clm.append(bounds.tight_vmax(d["gamma"], 2.0, d["eps_r"], d["v_max"]))
    ev = ratio_evidence("gap / Eq. 4.13 at eps_T = 2 (pairs with eps_R > (1-gamma)V_MAX)",
                        meas, clm)
    # in that regime even the smallest value, eps_R + gamma V_MAX at eps_T = 2, exceeds V_MAX,
    # so the trivial bound V_MAX is the smaller one everywhere (sympy: the difference is
    # eps_R - (1 - gamma) V_MAX > 0)
    above = sp.simplify(VMAX_SYM.subs(et, 2) - vm - (er - (1 - g) * vm))
    exceeds = bool(np.all(f > vmx)) and above == 0
    return Evidence(
        kind="symbolic",
        passed=res == 0 and decreasing and exceeds and ev.passed and len(meas) > 0,
        summary=f"d/d eps_T Eq. 4.13 x denominator^2 - gamma/2 ((1-gamma)V_MAX - eps_R) = {res}; "
        f"at gamma=0.9, V_MAX=1, eps_R=0.5 the bound falls from {f[0]:.3f} to {f[-1]:.3f} over "
        f"eps_T in [0, 2], above V_MAX = 1 throughout (Eq. 4.13 at eps_T = 2 minus V_MAX - "
        f"(eps_R - (1-gamma)V_MAX) = {above}); {ev.summary}",
        residual=str(res),
        instances=ev.instances,
        worst_ratio=ev.worst_ratio,
        counterexample={"gamma": gm, "v_max": vmx, "eps_r": e_r,
                        "bound_at_eps_t=0": float(f[0]), "bound_at_eps_t=2": float(f[-1])},
    )
