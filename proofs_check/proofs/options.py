r"""Appendix B.3 as a proof chain (the options bound of Sec. 4.1.6) and its witness (B.3.1).

One option per abstract state; multi-time rows ``P^o_s`` with zero diagonal (a phi-relative
option never ends where it starts) and mass at most ``gamma``; the absorbing state ``s_x``
takes the missing mass, so every row has mass ``gamma``. ``eps_T`` bounds each entry
(Eq. B.1), ``n = |S|``, option rewards lie in ``[0, R_MAX]``. The printed text says to
"follow the same algebraic steps as in the main body"; with ``b = gamma - (n - 1) eps_T``
the step that mirrors Eq. 4.10's induction needs ``b >= 0``, which the text does not require:
that step is refuted, and the corrected one uses ``max(0, b)``.
"""

from __future__ import annotations

from functools import cache

import z3

from . import lemmas as L
from . import overlap
from .core import Proof, Step, definition, domain, from_proof, from_step, premise
from .formulas import options_tight, zmax

__all__ = ["options_bound", "options_witness"]

g, e, eR, R = z3.Reals("gamma eps_T eps_R R_MAX")
n = z3.Int("n")  # |S|: an integer
_V = {"gamma": "discount (0 < gamma < 1)", "eps_T": "per-entry error of Eq. B.1",
      "eps_R": "option reward error", "n": "|S|, the number of abstract states",
      "R_MAX": "option rewards lie in [0, R_MAX]", "mP": "sum_{s' in S} P^o_{s,s'}",
      "mPh": "sum_{s' in S} P^o_hat_{s,s'}", "x": "P^o_{s,s_x}", "xh": "P^o_hat_{s,s_x}",
      "off": "sum_{s' in S} |P^o_{s,s'} - P^o_hat_{s,s'}| (the diagonal term is 0)",
      "L1": "||P^o_s - P^o_hat_s||_1 over S + s_x", "o": "||P_bar_s||_1 (augmented rows)",
      "b": "gamma - (|S| - 1) eps_T", "bp": "max(0, gamma - (|S| - 1) eps_T)",
      "M": "||M^t_s||_1, the t-step overlap mass", "Mn": "||M^{t+1}_s||_1",
      "bt": "b^t", "bn": "b^(t+1)", "o_min": "min_s ||P_bar_s||_1"}


def _dom() -> tuple:
    return (domain(z3.And(g > 0, g < 1), "0 < gamma < 1"),
            domain(z3.And(e >= 0, e <= g), "0 <= eps_T <= gamma (entries lie in [0, gamma])"),
            domain(z3.And(eR >= 0, eR <= R, R > 0), "0 <= eps_R <= R_MAX"),
            domain(n >= 1, "|S| >= 1"))


@cache
def options_bound() -> Proof:
    mP, mPh, x, xh, off, L1, o = z3.Reals("mP mPh x xh off L1 o")
    b, bp, M, Mn, bt, bn, o_min = z3.Reals("b bp M Mn bt bn o_min")
    dom = _dom()
    dx = z3.If(x - xh >= 0, x - xh, xh - x)
    absorb = (definition(x == g - mP, "P_{s,s_x} = gamma - sum_{s' != s_x} P_{s,s'}"),
              definition(xh == g - mPh, "the same for the estimate"))
    s1 = Step("01-absorbing-state", "adding s_x: every augmented row has mass gamma",
              absorb, z3.And(mP + x == g, mPh + xh == g), variables=_V)
    s2 = Step("02-s-x-entry", "first display: |P_{s,s_x} - P_hat_{s,s_x}| <= sum_{s' != s_x, "
              "s} |P_{s,s'} - P_hat_{s,s'}| (the diagonal is zero by construction)",
              (*absorb, L.lemma_hyp("abs_sum", z3.And(mPh - mP <= off, mP - mPh <= off),
                                    "|sum_{s'} (P_hat - P)| <= sum_{s'} |P - P_hat|, the s' = s "
                                    "term being |0 - 0|"),
               premise(off >= 0, "B.3", "P_{s,s} = P_hat_{s,s} = 0")),
              dx <= off, variables=_V)
    s3 = Step("03-count", "first display: the sum has |S| - 1 terms, each at most eps_T (Eq. "
              "B.1), so |P_{s,s_x} - P_hat_{s,s_x}| <= (|S| - 1) eps_T",
              (L.lemma_hyp("sum_of_bounded", off <= (n - 1) * e, "|S| - 1 entries off the "
                           "diagonal, each within eps_T"), from_step(s2)),
              z3.And(dx <= (n - 1) * e, off <= (n - 1) * e), variables=_V)
    s4 = Step("04-l1-over-augmented-row", "second display: ||P_s - P_hat_s||_1 over S + s_x is "
              "at most 2 (|S| - 1) eps_T", (definition(L1 == off + dx, "split off the s_x term"),
                                             from_step(s3)),
              L1 <= 2 * (n - 1) * e, variables=_V)
    s5 = Step("05-overlap", "third display (the analogue of Eq. 4.9): ||P_bar_s||_1 = gamma - "
              "L1/2 >= gamma - (|S| - 1) eps_T, both augmented rows having mass gamma",
              (L.overlap_identity(o, g, g, L1, "both rows have mass gamma"), from_step(s4)),
              o >= g - (n - 1) * e, variables=_V)
    bdef = definition(b == g - (n - 1) * e, "b")
    chain = from_proof(overlap.eq_4_10(), "07-chain-to-min", {"m_next": Mn, "m": M}, "lines 1-7 of "
                       "the chain before Eq. 4.10, which use only non-negative entries")
    ind = (bdef, chain, premise(o_min >= b, "step 05 at the minimising state"),
           domain(z3.And(M >= 0, Mn >= 0, o_min >= 0), "masses are non-negative"))
    s6 = Step("06-printed-induction", "'the same algebraic steps as in the main body': "
              "||M^t||_1 >= b^t by Eq. 4.10's induction with b = gamma - (|S| - 1) eps_T in "
              "place of 1 - eps_T/2; b < 0 when (|S| - 1) eps_T > gamma, and then the step "
              "fails (an even power of b is positive while the overlap can be 0)",
              (*dom, *ind, definition(bt == b, "at t = 1: b^1 = b"),
               domain(z3.And(M <= g, Mn <= g * g), "an overlap is at most the mass of the "
                      "rows (gamma^t at step t)"),
               premise(M >= bt, "induction hypothesis at t = 1"),
               L.lemma_hyp("power_range", bn == b * bt, "b^2 = b b")),
              Mn >= bn, expect="sat", variables=_V)
    s7 = Step("07-corrected-induction", "the corrected step: ||M^t||_1 >= max(0, b)^t",
              (*dom, *ind, definition(bp == zmax(b, 0), "max(0, b)"),
               premise(z3.And(M >= bt, bt >= 0), "induction hypothesis", "bt = max(0, b)^t"),
               L.lemma_hyp("power_range", bn == bp * bt, "bn = max(0, b)^(t+1)")),
              Mn >= bn, lift="induction", lifted=M >= bt, variables=_V)
    # the value series, termwise (the discount is inside the multi-time rows)
    x1, x4, i1, i2, i3, nPt, nPM, rinf, dinf, w = z3.Reals(
        "x1 x4 i1 i2 i3 nPt nPM rinf dinf w")
    S1, S2, S3, S4, S5, G1, G2, B, d = z3.Reals("S1 S2 S3 S4 S5 G1 G2 B d")
    V = {**_V, "x1": "<P^t_s, R>", "x4": "<P_hat^t_s, R_hat>", "i1": "<P^t - M^t, R>",
         "i2": "<M^t, R - R_hat>", "i3": "<M^t - P_hat^t, R_hat>", "nPt": "||P^t_s||_1",
         "nPM": "||P^t_s - M^t_s||_1", "rinf": "||R||_inf",
         "dinf": "||R - R_hat||_inf", "w": "gamma^t", "d": "V_s - V_hat_s",
         "G1": "sum_t gamma^t", "G2": "sum_t max(0, b)^t", "B": "the sharp form",
         **{f"S{k}": f"the series on line {k} of the mirrored chain" for k in range(1, 6)}}
    s8 = Step("08-mirrored-chain", "the main body's lines with multi-time rows (termwise): add "
              "and subtract the overlap, drop <M^t - P_hat^t, R_hat> <= 0, Hölder, ||R|| <= "
              "R_MAX, ||R - R_hat|| <= eps_R, and ||P^t - M^t||_1 = ||P^t||_1 - ||M^t||_1 "
              "with ||P^t_s||_1 = gamma^t",
              (L.inner_bilinear(i1 + i2 + i3, x1, x4, "the three terms of the add-and-subtract "
                                "identity sum to x1 - x4"),
               L.inner_sign(i3, -1, "M^t <= P_hat^t entrywise, R_hat >= 0"),
               L.holder(i1, nPM, rinf), L.holder(i2, M, dinf),
               premise(z3.And(rinf >= 0, rinf <= R), "B.3", "option rewards in [0, R_MAX]"),
               premise(dinf <= eR, "Eq. B.1"),
               L.overlap_split(nPM, nPt, M),
               L.lemma_hyp("stochastic_mass", nPt == w, "augmented rows have mass gamma, so "
                           "rows of the t-th power have mass gamma^t")),
              x1 - x4 <= R * w + (eR - R) * M, lift="series_monotone", lifted=S1 <= S2,
              variables=V)
    s9 = Step("09-overlap-bound", "termwise: ||M^t_s||_1 >= max(0, b)^t and eps_R - R_MAX <= 0",
              (*dom, from_step(s7)), R * w + (eR - R) * M <= R * w + (eR - R) * bt,
              lift="series_monotone", lifted=S2 <= S3, variables=V)
    s10 = Step("10-geometric-sums", "sum_t gamma^t = 1/(1-gamma), sum_t max(0, b)^t = "
               "1/(1 - max(0, b)) (0 <= max(0, b) <= gamma < 1)",
               (*dom, bdef, definition(bp == zmax(b, 0), "max(0, b)"),
                L.geometric_series(G1, g), L.geometric_series(G2, bp),
                L.lemma_hyp("series_linear", S3 == R * G1 + (eR - R) * G2, "the sum of line 3"),
                definition(B == R / (1 - g) - (R - eR) / (1 - bp), "the sharp form")),
               S3 == B, variables=V)
    s11 = Step("11-below-printed", "the sharp form is at most the printed bound: 1 - max(0, b) "
               "<= 1 - gamma + (|S| - 1) eps_T and R_MAX - eps_R >= 0",
               (*dom, bdef, definition(bp == zmax(b, 0), "max(0, b)"),
                definition(B == R / (1 - g) - (R - eR) / (1 - bp), "the sharp form")),
               B <= options_tight(g, e, eR, n, R), variables=V)
    sharp = R / (1 - g) - (R - eR) / (1 - zmax(g - (n - 1) * e, 0))
    s12 = Step("12-sharp-chain", "V_s - V_hat_s <= R_MAX/(1-gamma) - (R_MAX - eps_R)/(1 - "
               "max(0, b)), and by symmetry of the premises |V_s - V_hat_s| too",
               (L.lemma_hyp("bellman", d == S1, "the value as the series of multi-time rows"),
                bdef, definition(bp == zmax(b, 0), "max(0, b)"),
                definition(B == R / (1 - g) - (R - eR) / (1 - bp), "the sharp form"),
                from_step(s8), from_step(s9), from_step(s10),
                L.lemma_hyp("symmetric_premises", -d <= B, "the chain for (M_hat, M)")),
               z3.If(d >= 0, d, -d) <= sharp, variables=V)
    s13 = Step("13-printed-bound", "so |V_s - V_hat_s| is at most the printed bound",
               (*dom, from_step(s12), from_step(s11), bdef,
                definition(bp == zmax(b, 0), "max(0, b)"),
                definition(B == R / (1 - g) - (R - eR) / (1 - bp), "the sharp form")),
               z3.If(d >= 0, d, -d) <= options_tight(g, e, eR, n, R), variables=V)
    return Proof("sec-B.3", "Appendix B.3 (the options bound of Sec. 4.1.6)",
                 (s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13))


@cache
def options_witness() -> Proof:
    """B.3.1: true options move to every other state with discounted probability
    ``gamma/(|S|-1)`` and reward R_MAX; the estimate uses ``gamma/(|S|-1) - eps_T`` and
    ``R_MAX - eps_R``. A valid pair exactly when ``(|S| - 1) eps_T <= gamma``, with the printed
    bound as its gap."""
    v, u = z3.Reals("v u")
    dom = (*_dom()[:3], domain(n >= 2, "|S| >= 2"))
    V = {**_V, "v": "V_s (the same at every s, by symmetry)", "u": "V_hat_s"}
    bell = (L.lemma_hyp("bellman", v == R + (n - 1) * (g / (n - 1)) * v, "each true option "
                        "spreads gamma over the |S| - 1 other states"),
            L.lemma_hyp("bellman", u == (R - eR) + (n - 1) * (g / (n - 1) - e) * u,
                        "each estimate spreads gamma - (|S| - 1) eps_T"))
    return Proof("sec-B.3.1", "Appendix B.3.1 (the options witness)", (
        Step("01-valid", "the estimated entries gamma/(|S|-1) - eps_T are >= 0 exactly when "
             "(|S| - 1) eps_T <= gamma; entries differ by eps_T; rewards stay in [0, R_MAX]; "
             "rows have mass at most gamma", dom,
             z3.And((g / (n - 1) - e >= 0) == ((n - 1) * e <= g), R - eR >= 0, R - eR <= R,
                    (n - 1) * (g / (n - 1)) == g,
                    z3.Implies((n - 1) * e <= g, (n - 1) * (g / (n - 1) - e) <= g)),
             variables=V),
        Step("02-gap", "the constant vectors solve both Bellman systems (unique solutions), and "
             "their difference is the printed bound", (*dom, *bell),
             v - u == options_tight(g, e, eR, n, R), lemmas=("bellman_unique",), variables=V),
    ))
