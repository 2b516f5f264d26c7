r"""Our suprema (the ``beyond-*`` claims) as proofs: an upper bound and, in every regime, a
witness whose gap, solved from its Bellman equations, equals the closed form of
:mod:`simlemma.sharp`.
"""

from __future__ import annotations

from functools import cache

import z3

from . import lemmas as L
from . import options, policy_loss, theorem2
from .core import Proof, Step, definition, domain, from_proof, premise
from .formulas import eq_4_11, eq_4_13, tight, zmax, zmin

__all__ = ["beyond_thm_2", "beyond_options", "beyond_small_s", "beyond_policy_loss"]

g, eT, eR, vm, r = z3.Reals("gamma eps_T eps_R V_MAX r_max")


def _abs(x):
    return z3.If(x >= 0, x, -x)


@cache
def beyond_thm_2() -> Proof:
    """``sup |V - V_hat| = min(Eq. 4.13, V_MAX)`` under Theorem 2's premises, every eps_R."""
    d, v0, w0, V, W = z3.Reals("d v0 w0 V W")
    var = {"d": "V_s - V_hat_s", "v0": "V_s", "w0": "V_hat_s", "V": "V(s) of the one-state "
           "witness", "W": "V_hat(s) of the one-state witness", "gamma": "discount",
           "eps_T": "L1 transition error", "eps_R": "reward error", "V_MAX": "value bound"}
    dom = (domain(z3.And(g >= 0, g < 1), "0 <= gamma < 1"),
           domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2"),
           domain(z3.And(eR >= 0, eR <= vm, vm > 0), "0 <= eps_R <= V_MAX"))
    sup = zmin(eq_4_13(g, eT, eR, vm), vm)
    s1 = Step("01-upper", "|V - V_hat| <= Eq. 4.13 (Theorem 2) and |V - V_hat| <= V_MAX (both "
              "values lie in [0, V_MAX]), so |V - V_hat| <= min(Eq. 4.13, V_MAX)",
              (*dom, definition(d == v0 - w0, "the gap"),
               from_proof(theorem2.theorem_2(), "10-solve", None,
                          "Theorem 2: D = ||V - V_hat||_inf <= Eq. 4.13"),
               L.sup_norm(d, z3.Real("D"), "|V_s - V_hat_s| <= D"),
               premise(z3.And(v0 >= 0, v0 <= vm, w0 >= 0, w0 <= vm), "Theorem 2",
                       "values in [0, V_MAX]")),
              _abs(d) <= sup, variables=var)
    s2 = Step("02-one-state-witness", "for eps_R >= (1-gamma) V_MAX: one self-looping state "
              "with reward (1-gamma) V_MAX in M and 0 in M_hat is a valid pair (reward error "
              "(1-gamma) V_MAX <= eps_R, transition error 0, values in [0, V_MAX]) with gap "
              "V_MAX = min(Eq. 4.13, V_MAX)",
              (*dom, premise(eR >= (1 - g) * vm, "regime"),
               L.lemma_hyp("bellman", z3.And(V == (1 - g) * vm + g * V, W == 0 + g * W),
                           "one state, both models loop")),
              z3.And(V - W == vm, V == vm, W == 0, (1 - g) * vm <= eR, (1 - g) * vm >= 0,
                     sup == vm), lemmas=("bellman_unique",), variables=var)
    s3 = Step("03-sec-4.2.1-witness", "for eps_R <= (1-gamma) V_MAX the witness of Sec. 4.2.1 "
              "is valid and its gap is Eq. 4.13 = min(Eq. 4.13, V_MAX)",
              (*dom, premise(eR <= (1 - g) * vm, "regime"),
               from_proof(theorem2.vmax_facts(), "02-below-vmax-iff", None,
                          "Eq. 4.13 <= V_MAX iff eps_R <= (1-gamma) V_MAX"),
               from_proof(theorem2.theorem_2(), "12-witness-gap", {"v1": v0, "u1": w0},
                          "the Sec. 4.2.1 witness (valid in this regime, step 11) attains "
                          "Eq. 4.13")),
              v0 - w0 == sup, variables=var)
    return Proof("beyond-thm-2", "The supremum under Theorem 2's premises (ours)",
                 (s1, s2, s3))


@cache
def beyond_options() -> Proof:
    """The options supremum R/(1-gamma) - (R - eps_R)/(1 - max(0, gamma - (n-1) eps_T)) for
    zero-diagonal models (and with a diagonal, n in place of n - 1)."""
    e, R = z3.Reals("eps_T R_MAX")
    n = z3.Int("n")
    d, v, u, bp, Bs = z3.Reals("d v u bp Bs")
    var = {"eps_T": "per-entry error (Eq. B.1)", "R_MAX": "option reward bound", "n": "|S|",
           "d": "V_s - V_hat_s", "v": "V_s of a witness", "u": "V_hat_s of a witness",
           "bp": "max(0, gamma - k eps_T), k = |S| - 1 (or |S| with a diagonal)",
           "Bs": "the sharp form", "gamma": "discount", "eps_R": "reward error"}
    dom = (domain(z3.And(g > 0, g < 1), "0 < gamma < 1"),
           domain(z3.And(e >= 0, e <= g), "0 <= eps_T <= gamma"),
           domain(z3.And(eR >= 0, eR <= R, R > 0), "0 <= eps_R <= R_MAX"),
           domain(n >= 2, "|S| >= 2"))
    sharp = R / (1 - g) - (R - eR) / (1 - bp)
    bpdef = definition(bp == zmax(0, g - (n - 1) * e), "zero diagonal: k = |S| - 1")
    s1 = Step("01-upper", "the chain of sec-B.3 (steps 08-10) bounds the gap by the sharp form",
              (*dom, bpdef,
               from_proof(options.options_bound(), "12-sharp-chain", None, "steps 08-12")),
              _abs(d) <= sharp, variables=var)
    s2 = Step("02-b31-witness", "for (|S|-1) eps_T <= gamma: max(0, b) = b, the sharp form is the "
              "printed bound, attained by the witness of B.3.1",
              (*dom, bpdef, premise((n - 1) * e <= g, "regime"),
               from_proof(options.options_witness(), "02-gap", None, "B.3.1")),
              v - u == sharp, variables=var)
    stay = (L.lemma_hyp("bellman", z3.And(v == R + g * v, u == R - eR),
                        "true options spread gamma/(|S|-1) over the other states (row mass "
                        "gamma, constant value); the estimated options never move (all entries "
                        "0), so V_hat = R_hat"),)
    s3 = Step("03-still-witness", "for (|S|-1) eps_T >= gamma: true options as in B.3.1, "
              "estimates that never move; every entry differs by gamma/(|S|-1) <= eps_T, and "
              "the gap R/(1-gamma) - (R - eps_R) is the sharp form (max(0, b) = 0)",
              (*dom, bpdef, premise((n - 1) * e >= g, "regime"), *stay),
              z3.And(g / (n - 1) <= e, v - u == sharp), lemmas=("bellman_unique",),
              variables=var)
    bpdiag = definition(bp == zmax(0, g - n * e), "with a diagonal: k = |S|")
    s4 = Step("04-diagonal-upper", "with a nonzero diagonal the s' = s term no longer vanishes: "
              "|P_{s,s_x} - P_hat_{s,s_x}| <= |S| eps_T, overlap >= gamma - |S| eps_T, and the "
              "same chain gives R/(1-gamma) - (R - eps_R)/(1 - max(0, gamma - |S| eps_T))",
              (*dom, bpdiag, L.lemma_hyp("sum_of_bounded", _abs(d) <= sharp, "sec-B.3's "
                                         "chain with |S| terms in steps 02-05")),
              _abs(d) <= sharp, variables=var)
    s5 = Step("05-diagonal-witnesses", "with a diagonal, true options spread gamma/|S| over all "
              "|S| states (themselves included); estimates use gamma/|S| - eps_T when |S| "
              "eps_T <= gamma and never move otherwise; both gaps are the sharp form",
              (*dom, bpdiag,
               L.lemma_hyp("bellman", z3.And(v == R + g * v, u == z3.If(
                   n * e <= g, (R - eR) / (1 - g + n * e), R - eR)),
                   "constant solutions of both Bellman systems")),
              z3.And(v - u == sharp, z3.Implies(n * e <= g, g / n - e >= 0),
                     z3.Implies(n * e >= g, g / n <= e)), lemmas=("bellman_unique",),
              variables=var)
    x = z3.Real("x")
    s6 = Step("06-one-state", "with |S| = 1 a zero-diagonal option cannot move: V = R, V_hat = "
              "R_hat, and the supremum is eps_R (attained)",
              (domain(z3.And(eR >= 0, eR <= R, R > 0), "0 <= eps_R <= R_MAX"),
               premise(_abs(x) <= eR, "Eq. B.1", "x = R_s - R_hat_s")),
              z3.And(_abs(x) <= eR, _abs(R - (R - eR)) == eR), variables={**var, "x": "R - "
                                                                           "R_hat"})
    return Proof("beyond-options", "The options supremum, every eps_T (ours)",
                 (s1, s2, s3, s4, s5, s6))


@cache
def beyond_small_s() -> Proof:
    """One state: ``sup |V - V_hat| = eps_R/(1-gamma)``, below Eq. 4.11 when gamma > 0, eps_T > 0
    and eps_R < 1, equal to it at gamma = 0."""
    V, W, rr, rh, Hh = z3.Reals("V W r rh H")
    var = {"V": "V(s)", "W": "V_hat(s)", "r": "R(s)", "rh": "R_hat(s)", "gamma": "discount",
           "eps_T": "L1 transition error", "eps_R": "reward error"}
    dom = (domain(z3.And(g >= 0, g < 1), "0 <= gamma < 1"),
           domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2"),
           domain(z3.And(eR >= 0, eR <= 1), "0 <= eps_R <= 1"))
    bell = L.lemma_hyp("bellman", z3.And(V == rr + g * V, W == rh + g * W),
                       "one state: both models return all mass to it")
    return Proof("beyond-small-S", "The supremum with one state (ours)", (
        Step("01-upper", "with one state transitions cannot differ, and |V - V_hat| = |R - "
             "R_hat|/(1-gamma) <= eps_R/(1-gamma)",
             (*dom, bell, premise(_abs(rr - rh) <= eR, "Eq. 4.3")),
             _abs(V - W) <= eR / (1 - g), lemmas=("bellman_unique",), variables=var),
        Step("02-attained", "rewards 1 and 1 - eps_R attain it",
             (*dom, bell, definition(z3.And(rr == 1, rh == 1 - eR), "the witness")),
             V - W == eR / (1 - g), lemmas=("bellman_unique",), variables=var),
        Step("03-strictly-below-eq-4.11", "eps_R/(1-gamma) < Eq. 4.11 when gamma > 0, eps_T > 0 "
             "and eps_R < 1", (*dom, premise(z3.And(g > 0, eT > 0, eR < 1), "the case")),
             eR / (1 - g) < eq_4_11(g, eT, eR), variables=var),
        Step("04-equal-at-gamma-zero", "at gamma = 0 both are eps_R (only the first reward "
             "counts)", dom[1:], eR / (1 - 0) == eq_4_11(0, eT, eR), variables=var),
        Step("05-never-above", "and never above Eq. 4.11", dom, eR / (1 - g) <=
             eq_4_11(g, eT, eR), variables=var),
        Step("06-vmax-one-state", "under Theorem 2's premises with one state (values in "
             "[0, v_max]) the gap is at most min(eps_R/(1-gamma), v_max), attained by R = "
             "(1-gamma) v_max and R_hat = max(0, R - eps_R)",
             (dom[0], domain(z3.And(vm > 0, eR >= 0, eR <= vm), "0 <= eps_R <= v_max"),
              bell, premise(z3.And(_abs(rr - rh) <= eR, rr >= 0, rh >= 0), "Eq. 4.3, R >= 0"),
              premise(z3.And(V <= vm, W <= vm), "Theorem 2", "values at most v_max")),
             z3.And(_abs(V - W) <= zmin(eR / (1 - g), vm),
                    zmin(eR / (1 - g), vm) == z3.If(eR <= (1 - g) * vm, eR / (1 - g), vm)),
             lemmas=("bellman_unique", "value_range"), variables={**var, "V_MAX": "v_max"}),
        Step("07-vmax-one-state-attained", "the witness R = (1-gamma) v_max, R_hat = max(0, R - "
             "eps_R) attains min(eps_R/(1-gamma), v_max)",
             (dom[0], domain(z3.And(vm > 0, eR >= 0, eR <= vm), "0 <= eps_R <= v_max"), bell,
              definition(z3.And(rr == (1 - g) * vm, rh == zmax(0, (1 - g) * vm - eR)),
                         "the witness")),
             z3.And(V - W == zmin(eR / (1 - g), vm), _abs(rr - rh) <= eR, V <= vm, W >= 0),
             lemmas=("bellman_unique",), variables={**var, "V_MAX": "v_max"}),
        Step("08-finite-one-state", "over H undiscounted steps with one state the gap is H |R - "
             "R_hat| <= eps_R H (the sharp_finite value), attained by R = 1, R_hat = 1 - eps_R",
             (domain(z3.And(eR >= 0, eR <= 1, Hh >= 1), "0 <= eps_R <= 1, H >= 1"),
              L.lemma_hyp("bellman", z3.And(V == Hh * rr, W == Hh * rh), "V_0 = sum_{t<H} R"),
              premise(_abs(rr - rh) <= eR, "Eq. 4.3")),
             z3.And(_abs(V - W) <= eR * Hh, z3.Implies(z3.And(rr == 1, rh == 1 - eR),
                                                      V - W == eR * Hh)),
             variables={**var, "H": "horizon"}),
    ))


@cache
def beyond_policy_loss() -> Proof:
    """sup (V* - V^{pi_hat*}) = min(2 Eq. 4.11, V_MAX), rewards in [0, r_max]."""
    loss, Vs, Vp, va, vb, wa, wb, c, ee = z3.Reals("loss Vs Vp va vb wa wb c e")
    var = {"loss": "V*(s) - V^{pi_hat*}(s) in M", "Vs": "V*(s)", "Vp": "V^{pi_hat*}(s)",
           "va": "V(s0) under action a in M", "vb": "V(s0) under b in M",
           "wa": "V_hat(s0) under a", "wb": "V_hat(s0) under b",
           "c": "the reward of b in M", "e": "eps_T/2", "gamma": "discount",
           "eps_T": "L1 transition error", "eps_R": "reward error", "r_max": "reward bound"}
    dom = (domain(z3.And(g >= 0, g < 1), "0 <= gamma < 1"),
           domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2"),
           domain(z3.And(eR >= 0, eR <= r, r > 0), "0 <= eps_R <= r_max"))
    vmax = r / (1 - g)
    sup = zmin(2 * tight(g, eT, eR, r), vmax)
    s1 = Step("01-upper", "the loss is at most 2 Eq. 4.11 (Sec. 4.1.5) and at most V_MAX (V* "
              "<= V_MAX, V^{pi_hat*} >= 0)",
              (*dom, definition(loss == Vs - Vp, "the loss"),
               from_proof(policy_loss.policy_loss(), "05-chain",
                          {"Vs": Vs / r, "Vp": Vp / r, "eps_R": eR / r},
                          "Sec. 4.1.5 for the rewards divided by r_max (in [0, 1], reward error "
                          "eps_R/r_max)"),
               L.value_range(Vs, 0, vmax), L.value_range(Vp, 0, vmax)),
              loss <= sup, lemmas=("reward_scaling",), variables=var)
    x = r - 2 * eR - g * ee * r / (1 - g)
    wit = (definition(ee == eT / 2, "e"), definition(c == zmax(0, x), "c = max(0, r - 2 eps_R "
                                                                  "- gamma e r/(1-gamma))"),
           L.lemma_hyp("bellman", z3.And(va == r + g * va, vb == c + g * (1 - ee) * vb),
                       "M at s0: a stays and earns r; b earns c and falls to z (value 0) w.p. e"),
           L.lemma_hyp("bellman", z3.And(wa == (r - eR) + g * (1 - ee) * wa,
                                         wb == (c + eR) + g * ((1 - ee) * wb + ee * vmax)),
                       "M_hat at s0: a earns r - eps_R and falls to z w.p. e; b earns c + eps_R "
                       "and jumps to h (value r/(1-gamma)) w.p. e"))
    s2 = Step("02-witness-premises", "the three-state witness (simlemma.witnesses."
              "optimal_policy_loss_sharp) satisfies the premises: each row pair is eps_T apart, "
              "each reward pair eps_R apart, every reward in [0, r_max]",
              (*dom, *wit),
              z3.And(_abs(1 - (1 - ee)) + _abs(0 - ee) == eT, _abs(ee) + _abs(-ee) == eT,
                     c >= 0, c + eR <= r, r - eR >= 0), variables=var)
    s3 = Step("03-witness-optimal-policies", "a is optimal in M (its value is V_MAX) and b is "
              "optimal in M_hat (V_hat_b >= V_hat_a)", (*dom, *wit),
              z3.And(va == vmax, va >= vb, wb >= wa), lemmas=("bellman_unique", "optimal_policy"),
              variables=var)
    s4 = Step("04-witness-loss", "the loss of b in M is min(2 Eq. 4.11, V_MAX)", (*dom, *wit),
              va - vb == sup, lemmas=("bellman_unique",), variables=var)
    return Proof("beyond-sec-4.1.5", "The supremum of the optimal-policy loss (ours)",
                 (s1, s2, s3, s4))
