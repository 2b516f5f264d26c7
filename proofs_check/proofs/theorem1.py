r"""Theorem 1 (Eq. 4.11, Sec. 4.1.3) as a proof chain, with its tightness witness (Sec. 4.1.4),
the three limits after it, and the order against the classic bound (Eq. 4.4).

One step per displayed line of the printed proof. A line that sums over ``t`` is checked for
the generic term ``t`` (with ``w = gamma^t``) and lifted to the series by ``series_monotone``
or ``series_linear``; the series are the variables ``L2 .. L9``.
"""

from __future__ import annotations

from functools import cache

import z3

from . import lemmas as L
from . import overlap
from .core import Proof, Step, definition, domain, from_proof, from_step, premise
from .formulas import eq_4_4, eq_4_11

__all__ = ["theorem_1", "theorem_1_limits"]

g, eT, eR = z3.Reals("gamma eps_T eps_R")
_V = {
    "gamma": "discount, 0 <= gamma < 1", "eps_T": "L1 transition error (Eq. 4.2)",
    "eps_R": "sup reward error (Eq. 4.3)", "w": "gamma^t at the generic step t",
    "q": "1 - eps_T/2", "q_t": "(1 - eps_T/2)^t",
    "x1": "<P^t_{s0}, R>", "x2": "<M^t_{s0}, R>", "x3": "<M^t_{s0}, R_hat>",
    "x4": "<P_hat^t_{s0}, R_hat>", "i1": "<P^t_{s0} - M^t_{s0}, R>",
    "i2": "<M^t_{s0}, R - R_hat>", "i3": "<M^t_{s0} - P_hat^t_{s0}, R_hat>",
    "nPt": "||P^t_{s0}||_1", "nM": "||M^t_{s0}||_1", "nPM": "||P^t_{s0} - M^t_{s0}||_1",
    "rinf": "||R||_inf", "dinf": "||R - R_hat||_inf",
    "V": "V^pi_{s0}", "Vh": "V_hat^pi_{s0}", "d": "V^pi_{s0} - V_hat^pi_{s0}",
    "S1": "sum_t gamma^t <P^t_{s0}, R>", "S4": "sum_t gamma^t <P_hat^t_{s0}, R_hat>",
    "G1": "sum_t gamma^t", "G2": "sum_t (gamma (1 - eps_T/2))^t",
    "B": "the right side of Eq. 4.11",
    **{f"L{k}": f"the series on line {k} of the proof" for k in range(2, 10)},
}


def _domain() -> tuple:
    return (domain(z3.And(g >= 0, g < 1), "0 <= gamma < 1"),
            domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2 (an L1 distance)"),
            domain(z3.And(eR >= 0, eR <= 1), "0 <= eps_R <= 1 (rewards lie in [0, 1])"))


@cache
def theorem_1() -> Proof:
    """The printed proof of Theorem 1, line by line, then the witness of Sec. 4.1.4."""
    w, q, q_t = z3.Reals("w q q_t")
    x1, x2, x3, x4, i1, i2, i3 = z3.Reals("x1 x2 x3 x4 i1 i2 i3")
    nPt, nM, nPM, rinf, dinf = z3.Reals("nPt nM nPM rinf dinf")
    V, Vh, d, S1, S4, G1, G2, B = z3.Reals("V Vh d S1 S4 G1 G2 B")
    L2, L3, L4, L5, L6, L7, L8, L9 = z3.Reals("L2 L3 L4 L5 L6 L7 L8 L9")
    wpos = L.power_range(g, w, "w = gamma^t lies in [0, 1]")
    dom = _domain()
    s1 = Step("01-series", "first display, line 2: V_{s0} - V_hat_{s0} = sum_t gamma^t "
              "<P^t_{s0}, R> - "
              "gamma^t <P_hat^t_{s0}, R_hat> (the value as a series, Sec. 4.1)",
              (L.lemma_hyp("bellman", z3.And(V == S1, Vh == S4), "V = sum_t gamma^t (P^t R)"),
               L.lemma_hyp("series_linear", L2 == S1 - S4, "difference of two convergent "
                           "series"),
               definition(d == V - Vh, "the gap")),
              d == L2, variables=_V)
    s2 = Step("02-add-and-subtract", "first display, lines 3-5 (termwise): <P^t, R> - <P_hat^t, "
              "R_hat> = "
              "<P^t - M^t, R> + <M^t, R - R_hat> + <M^t - P_hat^t, R_hat>",
              (L.inner_bilinear(i1, x1, x2), L.inner_bilinear(i2, x2, x3),
               L.inner_bilinear(i3, x3, x4)),
              w * (x1 - x4) == w * (i1 + i2 + i3), lift="series_linear", lifted=L2 == L3,
              variables=_V)
    s3 = Step("03-drop-third-term", "second display, line 1 (termwise): the third inner product "
              "is <= 0 "
              "(entries of M^t - P_hat^t are <= 0 by construction, R_hat >= 0), so it is dropped",
              (wpos, domain(z3.And(g >= 0, g < 1), "0 <= gamma < 1"),
               L.inner_sign(i3, -1, "M^t - P_hat^t <= 0 entrywise (M^t = min(P^t, P_hat^t)) "
                            "and R_hat >= 0 (rewards in [0, 1])")),
              w * (i1 + i2 + i3) <= w * (i1 + i2), lift="series_monotone", lifted=L3 <= L4,
              variables=_V)
    s4 = Step("04-holder", "second display, line 2 (termwise): Hölder on both inner products",
              (wpos, domain(z3.And(g >= 0, g < 1), "0 <= gamma < 1"),
               L.holder(i1, nPM, rinf), L.holder(i2, nM, dinf)),
              w * (i1 + i2) <= w * (nPM * rinf + nM * dinf), lift="series_monotone",
              lifted=L4 <= L5, variables=_V)
    s5 = Step("05-reward-ranges", "second display, line 3 (termwise): ||R||_inf <= 1 and ||R - "
              "R_hat||_inf <= "
              "eps_R",
              (wpos, domain(z3.And(g >= 0, g < 1), "0 <= gamma < 1"),
               premise(z3.And(rinf >= 0, rinf <= 1), "Theorem 1", "0 <= R <= 1"),
               premise(dinf <= eR, "Eq. 4.3"),
               domain(z3.And(nPM >= 0, nM >= 0), "norms are non-negative")),
              w * (nPM * rinf + nM * dinf) <= w * (nPM + nM * eR), lift="series_monotone",
              lifted=L5 <= L6, variables=_V)
    s6 = Step("06-split-eq-4.7", "second display, line 4 (termwise): ||P^t - M^t||_1 = "
              "||P^t||_1 - ||M^t||_1 "
              "(Eq. 4.7, since 0 <= M^t <= P^t)",
              (L.overlap_split(nPM, nPt, nM),),
              w * (nPM + nM * eR) == w * nPt - w * nM + w * nM * eR, lift="series_linear",
              lifted=L6 == L7, variables=_V)
    s7 = Step("07-unit-mass", "second display, line 5 (termwise): ||P^t_{s0}||_1 = 1 (a "
              "distribution)",
              (L.stochastic_mass(nPt, "P^t_{s0} is a row of a power of a stochastic matrix"),),
              w * nPt - w * nM + w * nM * eR == w + w * (eR - 1) * nM, lift="series_linear",
              lifted=L7 == L8, variables=_V)
    s8 = Step("08-eq-4.10", "second display, line 6 (termwise): ||M^t_{s0}||_1 >= (1 - "
              "eps_T/2)^t (Eq. 4.10) "
              "and eps_R - 1 <= 0",
              (wpos, *dom, from_proof(overlap.eq_4_10(), "11-induction", {"m": nM},
                                      "Eq. 4.10 at step t")),
              w + w * (eR - 1) * nM <= w + w * (eR - 1) * q_t, lift="series_monotone",
              lifted=L8 <= L9, variables=_V)
    s9 = Step("09-geometric-sums", "second display, lines 7-8: sum_t gamma^t = 1/(1-gamma) and "
              "sum_t "
              "gamma^t (1 - eps_T/2)^t = 1/(1 - gamma (1 - eps_T/2)), which is Eq. 4.11",
              (*dom, definition(q == 1 - eT / 2, "q"),
               L.geometric_series(G1, g, "sum_t gamma^t"),
               L.geometric_series(G2, g * q, "sum_t (gamma q)^t, with gamma^t q^t = (gamma q)^t"),
               L.lemma_hyp("series_linear", L9 == G1 + (eR - 1) * G2, "line 11"),
               definition(B == eq_4_11(g, eT, eR), "Eq. 4.11 as printed")),
              L9 == B, variables=_V)
    s10 = Step("10-chain", "both displays chained: V_{s0} - V_hat_{s0} <= Eq. 4.11",
               tuple(from_step(s) for s in (s1, s2, s3, s4, s5, s6, s7, s8, s9)),
               d <= B, variables=_V)
    s11 = Step("11-both-directions", "without loss of generality (the premises are symmetric "
               "in M and M_hat and Eq. 4.11 depends only on gamma, eps_T, eps_R): the chain "
               "for the swapped pair gives V_hat - V <= Eq. 4.11, so |V - V_hat| <= Eq. 4.11",
               (from_step(s10, "for (M, M_hat)"),
                L.lemma_hyp("symmetric_premises", -d <= B, "step 10 for (M_hat, M)"),
                definition(B == eq_4_11(g, eT, eR), "Eq. 4.11 as printed")),
               z3.If(d >= 0, d, -d) <= eq_4_11(g, eT, eR), variables=_V)
    return Proof("thm-1", "Theorem 1, Eq. 4.11 (Sec. 4.1.3) and its witness (Sec. 4.1.4)",
                 (s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, *witness_4_1_4()))


def witness_4_1_4() -> tuple[Step, ...]:
    """Sec. 4.1.4: two self-looping states (rewards 1, 0); the estimate leaks eps_T/2 from s1
    to s2 and pays 1 - eps_R. Its gap at s1 is Eq. 4.11: no smaller bound is valid."""
    v1, v2, u1, u2, B = z3.Reals("v1 v2 u1 u2 B")
    V = {**_V, "v1": "V(s1)", "v2": "V(s2)", "u1": "V_hat(s1)", "u2": "V_hat(s2)"}
    dom = _domain()
    bell = (
        L.lemma_hyp("bellman", z3.And(v1 == 1 + g * v1, v2 == 0 + g * v2),
                    "M: both states loop, R(s1) = 1, R(s2) = 0"),
        L.lemma_hyp("bellman", z3.And(u1 == (1 - eR) + g * ((1 - eT / 2) * u1 + eT / 2 * u2),
                                      u2 == 0 + g * u2),
                    "M_hat: s1 pays 1 - eps_R and moves to s2 with probability eps_T/2"),
    )
    w1 = Step("12-witness-premises", "Sec. 4.1.4: the pair satisfies the premises: the rows "
              "of s1 are eps_T apart in L1, the rewards differ by eps_R, all rewards lie in "
              "[0, 1], the estimated row is a distribution",
              dom,
              z3.And(z3.If(eT / 2 >= 0, eT / 2, -eT / 2) + z3.If(-eT / 2 >= 0, -eT / 2, eT / 2)
                     == eT, 1 - eR >= 0, 1 - eR <= 1, 1 - eT / 2 >= 0, eT / 2 <= 1),
              variables=V)
    w2 = Step("13-witness-gap", "Sec. 4.1.4: solving both Bellman systems, V(s1) - V_hat(s1) "
              "equals Eq. 4.11 (the values are the unique solutions)",
              (*dom, *bell, definition(B == eq_4_11(g, eT, eR), "Eq. 4.11 as printed")),
              v1 - u1 == B, lemmas=("bellman_unique",), variables=V)
    return (w1, w2)


@cache
def theorem_1_limits() -> Proof:
    """The three remarks after Theorem 1, each over the whole remaining domain."""
    dom = _domain()
    V = dict(_V)
    return Proof("thm-1-limits", "The three limits after Theorem 1 (Sec. 4.1.3)", (
        Step("01-gamma-zero", "at gamma = 0, Eq. 4.11 equals eps_R", dom[1:],
             eq_4_11(0, eT, eR) == eR, variables=V),
        Step("02-eps-r-one", "at eps_R = 1, Eq. 4.11 equals 1/(1-gamma) = V_MAX for every eps_T",
             (dom[0], dom[1]), eq_4_11(g, eT, 1) == 1 / (1 - g), variables=V),
        Step("03-identical-models", "at eps_R = eps_T = 0, Eq. 4.11 is 0", (dom[0],),
             eq_4_11(g, 0, 0) == 0, variables=V),
    ))


def _tight_below_classic_steps(dom, gap):
    s1 = Step("01-factored-gap", "Eq. 4.4 - Eq. 4.11 = (eps_R + gamma eps_T/(2(1-gamma))) "
              "(gamma eps_T/2) / ((1-gamma)(1 - gamma + gamma eps_T/2))", dom,
              eq_4_4(g, eT, eR) - eq_4_11(g, eT, eR) == gap, variables=_V)
    s2 = Step("02-gap-non-negative", "each factor of the gap is >= 0 and the denominator > 0",
              dom, gap >= 0, variables=_V)
    s3 = Step("03-tight-below-classic", "so Eq. 4.11 <= Eq. 4.4 for every gamma, eps_T, eps_R",
              (*dom, from_step(s1), from_step(s2)), eq_4_11(g, eT, eR) <= eq_4_4(g, eT, eR),
              variables=_V)
    return (s1, s2, s3)
