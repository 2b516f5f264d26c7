r"""Appendix B.2 as proof chains: the finite-horizon classic bound (first derivation) and the
improved bound (second derivation), with the Sec. 4.1.4 pair run for ``H`` steps.

``H`` undiscounted steps, time-dependent policies ``pi_h``, rewards in ``[0, 1]``. The printed
closed form of the improved bound divides by ``eps_T``; at ``eps_T = 0`` the sum it comes from
is ``eps_R H`` (a separate step).
"""

from __future__ import annotations

from functools import cache

import sympy as sp
import z3

from . import lemmas as L
from . import overlap
from .core import (
    Proof,
    Step,
    SympyStep,
    definition,
    domain,
    from_proof,
    from_step,
    premise,
)
from .formulas import b2_classic, b2_tight

__all__ = ["classic_finite", "tight_finite"]

H, h, eT, eR = z3.Reals("H h eps_T eps_R")
_V = {"H": "the horizon, an integer >= 1", "h": "the step, 0 <= h <= H - 1",
      "eps_T": "L1 transition error at every step", "eps_R": "sup reward error at every step",
      "V": "V_{h,s}", "Vh": "V_hat_{h,s}", "r": "R^{pi_h}_s", "rh": "R_hat^{pi_h}_s",
      "a": "<P^{pi_h}_s, V_{h+1}>", "b": "<P_hat^{pi_h}_s, V_{h+1}>",
      "c": "<P_hat^{pi_h}_s, V_hat_{h+1}>", "k": "the midpoint (H - h - 1)/2",
      "ac": "<P_s, V_{h+1} - k 1>", "bc": "<P_hat_s, V_{h+1} - k 1>",
      "e": "||P^{pi_h}_s - P_hat^{pi_h}_s||_1", "cinf": "||V_{h+1} - k 1||_inf",
      "D0": "||V_h - V_hat_h||_inf", "D1": "||V_{h+1} - V_hat_{h+1}||_inf",
      "x": "one entry of V_{h+1}", "S0": "sum_{i=h}^{H-1} (eps_R + eps_T (H-i-1)/2)",
      "S1": "sum_{i=h+1}^{H-1} (eps_R + eps_T (H-i-1)/2)", "lhs": "|V_{h,s} - V_hat_{h,s}|"}


def _abs(x):
    return z3.If(x >= 0, x, -x)


@cache
def classic_finite() -> Proof:
    """App. B.2, first derivation: the one-step recursion, unrolled, and its closed form."""
    V, Vh, r, rh, a, b, c = z3.Reals("V Vh r rh a b c")
    k, ac, bc, e, cinf, D0, D1, x = z3.Reals("k ac bc e cinf D0 D1 x")
    S0, S1, lhs = z3.Reals("S0 S1 lhs")
    dom = (domain(z3.And(H >= 1, h >= 0, h <= H - 1), "0 <= h <= H - 1"),
           domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2"), domain(eR >= 0, "eps_R >= 0"))
    mid = definition(k == (H - h - 1) / 2, "the midpoint of [0, H - h - 1]")
    s1 = Step("01-bellman-triangle", "lines 1-2: the undiscounted Bellman expansion, the "
              "triangle inequality and |R - R_hat| <= eps_R",
              (L.bellman(V, r, a, 1, "V_h = R^{pi_h} + P^{pi_h} V_{h+1}"),
               L.bellman(Vh, rh, c, 1), premise(_abs(r - rh) <= eR, "Eq. 4.3 at step h")),
              _abs(V - Vh) <= eR + _abs(a - b) + _abs(b - c), variables=_V)
    s2 = Step("02-centring", "line 3: centring V_{h+1} at (H-h-1)/2 leaves <P - P_hat, V_{h+1}> "
              "unchanged (rows have mass 1)",
              (L.inner_bilinear(ac, a, k, "<P_s, V - k 1> = <P_s, V> - k"),
               L.inner_bilinear(bc, b, k, "<P_hat_s, V - k 1> = <P_hat_s, V> - k")),
              _abs(a - b) == _abs(ac - bc), lemmas=("stochastic_mass",), variables=_V)
    s3 = Step("03-centred-range", "0 <= V_{h+1} <= H - h - 1 puts V_{h+1} - k1 in [-k, k]",
              (dom[0], mid, L.value_range(x, 0, H - h - 1, "rewards in [0, 1], H - h - 1 steps "
                                                            "left")),
              _abs(x - k) <= k, lift="sup_norm", lifted=cinf <= k, variables=_V)
    s4 = Step("04-holder", "lines 4-5: Hölder, ||P - P_hat||_1 <= eps_T, ||P_hat_s||_1 = 1",
              (*dom, mid, L.holder(ac - bc, e, cinf), L.holder(b - c, 1, D1, "||P_hat_s||_1 = "
                                                                      "1"),
               premise(z3.And(e >= 0, e <= eT), "Eq. 4.2 at step h"), from_step(s3)),
              eR + _abs(ac - bc) + _abs(b - c) <= eR + eT * (H - h - 1) / 2 + D1,
              lemmas=("stochastic_mass",), variables=_V)
    s5 = Step("05-recursion", "lines 1-5: |V_{h,s} - V_hat_{h,s}| <= eps_R + eps_T (H-h-1)/2 + "
              "||V_{h+1} - V_hat_{h+1}||_inf",
              (definition(lhs == _abs(V - Vh), "the gap at (h, s)"), from_step(s1),
               from_step(s2), from_step(s4)),
              lhs <= eR + eT * (H - h - 1) / 2 + D1, lift="sup_norm",
              lifted=D0 <= eR + eT * (H - h - 1) / 2 + D1, variables=_V)
    s6 = Step("06-unroll", "line 6 (induction from h = H, where both values are 0): the gap "
              "at step h is at most sum_{i=h}^{H-1} (eps_R + eps_T (H-i-1)/2)",
              (from_step(s5), premise(D1 <= S1, "induction hypothesis at h + 1"),
               definition(S0 == eR + eT * (H - h - 1) / 2 + S1, "peeling the first term")),
              D0 <= S0, lift="induction", lifted=D0 <= S0, variables=_V)
    s0 = Step("00-base", "base of the induction: at h = H both values are 0 (V_{H,s} = 0) and "
              "the sum is empty", (definition(z3.And(D0 == 0, S0 == 0), "h = H"),), D0 <= S0,
              variables=_V)
    i = sp.symbols("i", integer=True, nonnegative=True)
    Hs = sp.symbols("H", integer=True, positive=True)
    es, ers = sp.symbols("epsilon_T epsilon_R", nonnegative=True)
    s7 = SympyStep("07-closed-form", "line 7: sum_{i=0}^{H-1} (eps_R + eps_T (H-i-1)/2) = eps_R H "
                   "+ eps_T H(H-1)/4", sp.Sum(ers + es * (Hs - i - 1) / 2, (i, 0, Hs - 1)),
                   b2_classic(Hs, es, ers), lemmas=("series_linear",))
    return Proof("sec-B.2-classic", "Appendix B.2, first derivation (finite-horizon classic "
                 "bound)", (s0, s1, s2, s3, s4, s5, s6, s7))


@cache
def tight_finite() -> Proof:
    """App. B.2, second derivation: Theorem 1's chain with finite undiscounted sums."""
    x1, x2, x3, x4, i1, i2, i3 = z3.Reals("x1 x2 x3 x4 i1 i2 i3")
    nPt, nM, nPM, rinf, dinf, q, q_t, q_H = z3.Reals("nPt nM nPM rinf dinf q q_t q_H")
    G, d, B = z3.Reals("G d B")
    L1, L2, L2b, L2c, L3, L4, L5 = z3.Reals("L1 L2 L2b L2c L3 L4 L5")
    V = {**_V, "x1": "<P^t_{s0}, R^{pi_t}>", "x2": "<M^t_{s0}, R^{pi_t}>",
         "x3": "<M^t_{s0}, R_hat^{pi_t}>", "x4": "<P_hat^t_{s0}, R_hat^{pi_t}>",
         "i1": "<P^t - M^t, R>", "i2": "<M^t, R - R_hat>", "i3": "<M^t - P_hat^t, R_hat>",
         "nPt": "||P^t_{s0}||_1", "nM": "||M^t_{s0}||_1", "nPM": "||P^t_{s0} - M^t_{s0}||_1",
         "rinf": "||R^{pi_t}||_inf", "dinf": "||R^{pi_t} - R_hat^{pi_t}||_inf",
         "q": "1 - eps_T/2", "q_t": "(1 - eps_T/2)^t", "q_H": "(1 - eps_T/2)^H",
         "G": "sum_{t<H} (1 - eps_T/2)^t", "d": "V_{0,s0} - V_hat_{0,s0}",
         "B": "the printed closed form", "L1": "sum on line 2", "L2": "sum on line 3",
         "L2b": "sum on line 4", "L2c": "sum on line 5", "L3": "sum on line 6",
         "L4": "sum on line 7", "L5": "sum on line 8"}
    dom = (domain(H >= 1, "H >= 1"), domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2"),
           domain(z3.And(eR >= 0, eR <= 1), "0 <= eps_R <= 1"))
    s1 = Step("01-series", "lines 1-3 (termwise): V_{0,s0} - V_hat_{0,s0} = sum_{t<H} <P^t, "
              "R^{pi_t}> - <P_hat^t, R_hat^{pi_t}>, split by adding and subtracting the overlap",
              (L.inner_bilinear(i1, x1, x2), L.inner_bilinear(i2, x2, x3),
               L.inner_bilinear(i3, x3, x4),
               L.lemma_hyp("bellman", d == L1, "the value over H steps is the finite sum with "
                           "P^t = prod_{i<t} P^{pi_i} (App. B.2)")),
              x1 - x4 == i1 + i2 + i3, lift="series_linear", lifted=L1 == L2, variables=V)
    s2a = Step("02-drop-third-term", "line 4 (termwise): <M^t - P_hat^t, R_hat> <= 0 (M^t <= "
               "P_hat^t entrywise, R_hat >= 0) is dropped",
               (L.inner_sign(i3, -1, "M^t <= P_hat^t entrywise, R_hat >= 0"),),
               i1 + i2 + i3 <= i1 + i2, lift="series_monotone", lifted=L2 <= L2b, variables=V)
    s2b = Step("03-holder", "line 5 (termwise): Hölder on both inner products",
               (L.holder(i1, nPM, rinf), L.holder(i2, nM, dinf)),
               i1 + i2 <= nPM * rinf + nM * dinf, lift="series_monotone", lifted=L2b <= L2c,
               variables=V)
    s2 = Step("04-reward-ranges", "line 6 (termwise): ||R^{pi_t}||_inf <= 1 and ||R - "
              "R_hat||_inf <= eps_R",
              (premise(z3.And(rinf >= 0, rinf <= 1), "App. B.2", "rewards in [0, 1]"),
               premise(dinf <= eR, "Eq. 4.3 at every step"),
               domain(z3.And(nPM >= 0, nM >= 0), "norms")),
              nPM * rinf + nM * dinf <= nPM + nM * eR, lift="series_monotone", lifted=L2c <= L3,
              variables=V)
    s3 = Step("05-split", "line 7 (termwise): ||P^t - M^t||_1 = ||P^t||_1 - ||M^t||_1 = 1 - "
              "||M^t||_1 (Eq. 4.7 and unit mass)",
              (L.overlap_split(nPM, nPt, nM), L.stochastic_mass(nPt, "P^t_{s0} is a product "
                                                               "of stochastic rows")),
              nPM + nM * eR == 1 - nM + nM * eR, lift="series_linear", lifted=L3 == L4,
              variables=V)
    s4 = Step("06-eq-4.10", "line 8 (termwise): ||M^t||_1 >= (1 - eps_T/2)^t; Eq. 4.10's proof "
              "uses only the overlap of each step's row pair, so it holds for time-dependent "
              "chains",
              (*dom, from_proof(overlap.eq_4_10(), "11-induction", {"m": nM}, "Eq. 4.10 with "
                                "P^{pi_t}")),
              1 - nM + nM * eR <= 1 + (eR - 1) * q_t, lift="series_monotone", lifted=L4 <= L5,
              variables=V)
    s5 = Step("07-closed-form", "line 9 for eps_T > 0: sum_{t<H} 1 + (eps_R - 1)(1 - eps_T/2)^t "
              "= H - (1 - eps_R)(2/eps_T)(1 - (1 - eps_T/2)^H), as printed",
              (*dom, premise(eT > 0, "eps_T > 0", "the printed closed form divides by eps_T"),
               definition(q == 1 - eT / 2, "q"),
               L.geometric_finite(G, q, q_H, H, "sum_{t<H} q^t"),
               L.lemma_hyp("series_linear", L5 == H + (eR - 1) * G, "line 9"),
               definition(B == b2_tight(H, eT, eR, q_H), "the printed closed form")),
              L5 == B, variables=V)
    s6 = Step("08-at-eps-t-zero", "at eps_T = 0 the printed form divides by zero; the sum it "
              "comes from is eps_R H (the limit of the printed form)",
              (*dom, premise(eT == 0, "eps_T = 0"), definition(q == 1 - eT / 2, "q = 1"),
               L.geometric_finite(G, q, q_H, H, "sum_{t<H} 1 = H"),
               L.lemma_hyp("series_linear", L5 == H + (eR - 1) * G, "line 9")),
              L5 == eR * H, variables=V)
    s7 = Step("09-chain", "lines 1-9: V_{0,s0} - V_hat_{0,s0} <= the printed bound (eps_T > 0)",
              (*(from_step(s) for s in (s1, s2a, s2b, s2, s3, s4, s5)),
               L.lemma_hyp("bellman", d == L1, "the value as a finite sum")),
              d <= B, variables=V)
    s8 = Step("10-both-directions", "by symmetry of the premises (WLOG in the text) the bound "
              "holds for |V_{0,s0} - V_hat_{0,s0}|",
              (from_step(s7), L.lemma_hyp("symmetric_premises", -d <= B, "step 09 for "
                                          "(M_hat, M)")),
              z3.If(d >= 0, d, -d) <= B, variables=V)
    return Proof("sec-B.2-tight", "Appendix B.2, second derivation (finite-horizon improved "
                 "bound) and its witness",
                 (s1, s2a, s2b, s2, s3, s4, s5, s6, s7, s8, *_finite_witness()))


def _finite_witness() -> tuple[Step, ...]:
    """Sec. 4.1.4's pair run for H steps: with n = H - h steps to go, V_h(s1) = n and
    V_hat_h(s1) = (1 - eps_R) G_n, G_n = sum_{t<n} q^t (induction on n), so the gap at step 0
    is H - (1 - eps_R) G_H: the printed bound."""
    n, Vn, Wn, Gn, Vn1, Wn1, Gn1, q, q_H, B = z3.Reals("n Vn Wn Gn Vn1 Wn1 Gn1 q q_H B")
    V = {**_V, "n": "steps to go", "Vn": "V(s1) with n steps to go", "Wn": "V_hat(s1) with n "
         "steps to go", "Gn": "sum_{t<n} q^t", "Vn1": "V(s1) with n + 1 steps to go",
         "Wn1": "V_hat(s1) with n + 1 steps to go", "Gn1": "sum_{t<n+1} q^t = 1 + q G_n",
         "q": "1 - eps_T/2", "q_H": "q^H", "B": "the printed bound"}
    dom = (domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2"),
           domain(z3.And(eR >= 0, eR <= 1), "0 <= eps_R <= 1"), definition(q == 1 - eT / 2, "q"))
    w1 = Step("11-witness-values", "the pair's values (induction on the steps to go, from "
              "n = 0 where all values are 0): V(s1) = n, V_hat(s1) = (1 - eps_R) G_n",
              (*dom, premise(z3.And(Vn == n, Wn == (1 - eR) * Gn), "induction hypothesis"),
               L.lemma_hyp("bellman", z3.And(Vn1 == 1 + Vn, Wn1 == (1 - eR) + q * Wn),
                           "s1 loops with reward 1 in M; in M_hat it pays 1 - eps_R and leaks "
                           "eps_T/2 to s2, whose value is 0"),
               L.lemma_hyp("geometric_finite", Gn1 == 1 + q * Gn, "G_{n+1} = 1 + q G_n")),
              z3.And(Vn1 == n + 1, Wn1 == (1 - eR) * Gn1), lift="induction",
              lifted=z3.And(Vn == n, Wn == (1 - eR) * Gn), variables=V)
    w2 = Step("12-witness-gap", "at step 0 (n = H, eps_T > 0) the gap H - (1 - eps_R) G_H is the "
              "printed bound",
              (*dom, domain(H >= 1, "H >= 1"), premise(eT > 0, "eps_T > 0"),
               definition(n == H, "n = H"), from_step(w1),
               L.geometric_finite(Gn, q, q_H, H, "G_H"),
               definition(B == b2_tight(H, eT, eR, q_H), "the printed closed form")),
              Vn - Wn == B, variables=V)
    return (w1, w2)
