r"""Sec. 4.1.2 as proof chains: Eq. 4.9, the overlap recursion before Eq. 4.10 (with its
printed line 7 refuted and corrected), Eq. 4.10 by induction, and the L1 recursion after it.

Notation of the thesis: ``M^t_{s0,s} = min(P^t_{s0,s}, P_hat^t_{s0,s})`` is the overlap of the
t-step distributions from ``s0``; ``P_bar_s = min(P_s, P_hat_s)`` the overlap of two rows.
"""

from __future__ import annotations

from functools import cache

import z3

from . import lemmas as L
from . import orderings
from .core import Proof, Step, definition, domain, from_proof, from_step, premise
from .formulas import zmax, zmin

__all__ = ["eq_4_9", "eq_4_10", "l1_recursion"]

_V = {
    "eps_T": "eps_T, the L1 transition error of Eq. 4.2",
    "e_s": "||P_s - P_hat_s||_1 for one state s",
    "o_s": "||P_bar_s||_1, the mass of the row overlap min(P_s, P_hat_s)",
    "o_min": "min_s ||P_bar_s||_1",
    "m": "||M^t_{s0}||_1, the overlap mass of the t-step distributions",
    "m_next": "||M^{t+1}_{s0}||_1",
    "q": "1 - eps_T/2",
    "q_t": "(1 - eps_T/2)^t",
    "q_next": "(1 - eps_T/2)^(t+1)",
    "A": "P^t_{s0,s}", "Ah": "P_hat^t_{s0,s}", "p": "P_{s,s'}", "ph": "P_hat_{s,s'}",
    "N1": "||M^{t+1}_{s0}||_1 (line 1 of the chain)",
    "N2": "sum_{s'} min(sum_s P^t_{s0,s} P_{s,s'}, sum_s P_hat^t_{s0,s} P_hat_{s,s'}) (line 2)",
    "N3": "sum_{s'} sum_s min(P^t_{s0,s} P_{s,s'}, P_hat^t_{s0,s} P_hat_{s,s'}) (line 3)",
    "N4": "sum_{s'} sum_s min(M^t_{s0,s} P_{s,s'}, M^t_{s0,s} P_hat_{s,s'}) (line 4)",
    "N5": "sum_s sum_{s'} M^t_{s0,s} min(P_{s,s'}, P_hat_{s,s'}) (line 5)",
    "N6": "sum_s M^t_{s0,s} ||P_bar_s||_1 (line 6)",
    "m1": "M^t_{s0,s1}", "m2": "M^t_{s0,s2}", "o1": "||P_bar_{s1}||_1", "o2": "||P_bar_{s2}||_1",
}

eT, e_s, o_s, o_min = z3.Reals("eps_T e_s o_s o_min")
m, m_next, q, q_t, q_next = z3.Reals("m m_next q q_t q_next")


@cache
def eq_4_9() -> Proof:
    """Eq. 4.9: every row overlap keeps mass at least ``1 - eps_T/2``."""
    s = Step(
        "01-eq-4.9", "Eq. 4.2 with Eq. 4.8: ||P_bar_s||_1 = 1 - ||P_s - P_hat_s||_1/2 >= "
        "1 - eps_T/2 (equality exactly when the row's L1 distance is eps_T)",
        (domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2"),
         L.overlap_identity(o_s, 1, 1, e_s, "rows are probability vectors (mass 1)"),
         premise(z3.And(e_s >= 0, e_s <= eT), "Eq. 4.2", "||P_s - P_hat_s||_1 <= eps_T")),
        z3.And(o_s >= 1 - eT / 2, (o_s == 1 - eT / 2) == (e_s == eT)),
        lemmas=("stochastic_mass",), variables=_V)
    return Proof("eq-4.9", "Eq. 4.9 (Sec. 4.1.2)", (s,))


@cache
def eq_4_10() -> Proof:
    """The chain before Eq. 4.10 (one step per line) and the induction giving Eq. 4.10."""
    A, Ah, p, ph = z3.Reals("A Ah p ph")
    N1, N2, N3, N4, N5, N6 = z3.Reals("N1 N2 N3 N4 N5 N6")
    mm = zmin(A, Ah)
    nonneg = domain(z3.And(A >= 0, Ah >= 0, p >= 0, ph >= 0), "probabilities are non-negative")
    s1 = Step("01-power", "line 1 = line 2: the (t+1)-step distribution is the t-step one times "
              "P (and likewise for M_hat)",
              (L.lemma_hyp("chapman_kolmogorov", N1 == N2, "entrywise P^{t+1}_{s0,s'} = sum_s "
                           "P^t_{s0,s} P_{s,s'}, so the minima summed over s' agree"),),
              N1 == N2, variables=_V)
    s2 = Step("02-min-inside", "line 2 >= line 3: moving min inside the sum over s",
              (L.lemma_hyp("min_of_sums", N2 >= N3, "for each s', then summed over s' "
                           "(series_monotone)"),),
              N2 >= N3, lemmas=("series_monotone",), variables=_V)
    s3 = Step("03-min-of-factors", "line 3 >= line 4 (termwise): min(A p, A_hat p_hat) >= "
              "min(m p, m p_hat) with m = min(A, A_hat), all factors non-negative",
              (nonneg,), zmin(A * p, Ah * ph) >= zmin(mm * p, mm * ph),
              lift="series_monotone", lifted=N3 >= N4, variables=_V)
    s4 = Step("04-factor", "line 4 = line 5 (termwise): min(m p, m p_hat) = m min(p, p_hat) "
              "for m >= 0", (nonneg,), zmin(mm * p, mm * ph) == mm * zmin(p, ph),
              lift="series_linear", lifted=N4 == N5, variables=_V)
    s5 = Step("05-sum-over-next-state", "line 5 = line 6: sum_{s'} min(P_{s,s'}, P_hat_{s,s'}) "
              "= ||P_bar_s||_1",
              (L.lemma_hyp("series_linear", N5 == N6, "the constant M^t_{s0,s} factors out of "
                           "the sum over s'; the remaining sum is ||P_bar_s||_1 by definition"),),
              N5 == N6, variables=_V)
    m1, m2, o1, o2 = z3.Reals("m1 m2 o1 o2")
    s6 = Step("06-printed-max", "line 6 >= line 7 as printed: sum_s M^t_{s0,s} ||P_bar_s||_1 >= "
              "||M^t_{s0}||_1 max_s ||P_bar_s||_1 (two states suffice for a counterexample: a "
              "weighted sum is not above its largest value)",
              (domain(z3.And(m1 >= 0, m2 >= 0, m1 + m2 <= 1), "overlap masses"),
               domain(z3.And(o1 >= 0, o1 <= 1, o2 >= 0, o2 <= 1), "row overlaps lie in [0, 1]")),
              m1 * o1 + m2 * o2 >= (m1 + m2) * zmax(o1, o2), expect="sat", variables=_V)
    s7 = Step("07-corrected-min", "line 6 >= ||M^t_{s0}||_1 min_s ||P_bar_s||_1 (the corrected "
              "line 7: a weighted sum is at least its smallest value)",
              (L.weighted_mean_low(N6, m, o_min, "weights M^t_{s0,s} >= 0, values "
                                   "||P_bar_s||_1"),),
              N6 >= m * o_min, variables=_V)
    s8 = Step("08-eq-4.9", "line 8: min_s ||P_bar_s||_1 >= 1 - eps_T/2 (Eq. 4.9), so "
              "||M^t||_1 min_s ||P_bar_s||_1 >= ||M^t||_1 (1 - eps_T/2)",
              (from_proof(eq_4_9(), "01-eq-4.9", {"o_s": o_min}, "Eq. 4.9 at the minimising "
                          "state"),
               domain(m >= 0, "a mass is non-negative")),
              m * o_min >= m * (1 - eT / 2), variables=_V)
    s7c = Step("07-chain-to-min", "lines 1-7 (corrected): ||M^{t+1}_{s0}||_1 >= ||M^t_{s0}||_1 "
               "min_s ||P_bar_s||_1; these lines use only non-negative entries (they hold for "
               "sub-stochastic rows too)",
               (definition(m_next == N1, "line 1"), from_step(s1), from_step(s2), from_step(s3),
                from_step(s4), from_step(s5), from_step(s7)),
               m_next >= m * o_min, variables=_V)
    s9 = Step("09-chain", "the chain: ||M^{t+1}_{s0}||_1 >= ||M^t_{s0}||_1 (1 - eps_T/2)",
              (from_step(s7c), from_step(s8)), m_next >= m * (1 - eT / 2), variables=_V)
    s10 = Step("10-base", "base case: M^0 = I, so ||M^0_{s0}||_1 = 1 = (1 - eps_T/2)^0",
               (definition(m == 1, "M^0_{s0} = e_{s0}"), definition(q_t == 1, "x^0 = 1")),
               m >= q_t, variables=_V)
    s11 = Step("11-induction", "Eq. 4.10, induction step: ||M^t||_1 >= q^t and the chain give "
               "||M^{t+1}||_1 >= q^(t+1), q = 1 - eps_T/2 >= 0",
               (domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2"),
                definition(q == 1 - eT / 2, "q"),
                L.lemma_hyp("power_range", q_next == q * q_t, "q^(t+1) = q q^t"),
                premise(m >= q_t, "induction hypothesis", "||M^t_{s0}||_1 >= q^t"),
                from_step(s9)),
               m_next >= q_next, lift="induction", lifted=m >= q_t, variables=_V)
    return Proof("eq-4.10", "Eq. 4.10 and the overlap chain before it (Sec. 4.1.2)",
                 (s1, s2, s3, s4, s5, s6, s7, s7c, s8, s9, s10, s11))


@cache
def l1_recursion() -> Proof:
    """The L1 recursion after Eq. 4.10: ||P^{t+1} - P_hat^{t+1}|| <= (t+1) eps_T, with its
    fourth line (the transpose dropped) refuted on a 2x2 instance."""
    d, dn, e, t = z3.Reals("d d_next eps_T t")
    n_pp, n_pm, n_sum, n_diff = z3.Reals("n_pp n_pm n_sum n_diff")
    V = {**_V, "d": "||P^t_{s0} - P_hat^t_{s0}||_1", "d_next": "||P^{t+1}_{s0} - P_hat^{t+1}"
         "_{s0}||_1", "n_pp": "||(P + P_hat)^T||_1 = max_s ||P_s + P_hat_s||_1",
         "n_pm": "||(P - P_hat)^T||_1 = max_s ||P_s - P_hat_s||_1",
         "n_sum": "||P^t_{s0} + P_hat^t_{s0}||_1", "n_diff": "||P^t_{s0} - P_hat^t_{s0}||_1",
         "t": "the step t >= 0"}
    s1 = Step("01-split-and-bound", "lines 1-3: the symmetric split x P - x_hat P_hat = ((x - "
              "x_hat)(P + P_hat) + (x + x_hat)(P - P_hat))/2, the triangle inequality and "
              "||y A||_1 <= ||y||_1 ||A^T||_1",
              (L.lemma_hyp("row_operator_norm", dn <= (n_diff * n_pp + n_sum * n_pm) / 2,
                           "the split is an identity (inner_bilinear); each half is bounded by "
                           "row_operator_norm, their sum by abs_sum"),),
              dn <= (n_diff * n_pp + n_sum * n_pm) / 2, lemmas=("inner_bilinear", "abs_sum"),
              variables=V)
    s2 = Step("02-masses", "line 3 = line 4: ||(P + P_hat)^T||_1 = 2 and ||x + x_hat||_1 = 2 "
              "(every row and every distribution has mass 1)",
              (L.stochastic_mass(n_pp / 2, "rows of P and P_hat have mass 1, so each row of "
                                 "P + P_hat has L1 norm 2"),
               L.stochastic_mass(n_sum / 2, "P^t_{s0} and P_hat^t_{s0} have mass 1"),
               definition(n_diff == d, "x - x_hat")),
              (n_diff * n_pp + n_sum * n_pm) / 2 == d + n_pm, variables=V)
    # the printed fourth line: ||P - P_hat||_1 read as the induced matrix 1-norm (max column
    # sum); three states are needed (with two, a column sum is at most the larger row distance)
    P = [[z3.Real(f"P_{i}{j}") for j in range(3)] for i in range(3)]
    Q = [[z3.Real(f"Ph_{i}{j}") for j in range(3)] for i in range(3)]
    ab = lambda u: z3.If(u >= 0, u, -u)  # noqa: E731
    rows = [sum(ab(P[i][j] - Q[i][j]) for j in range(3)) for i in range(3)]
    col0 = sum(ab(P[i][0] - Q[i][0]) for i in range(3))
    stoch = z3.And(*(x >= 0 for row in P + Q for x in row),
                   *(sum(row) == 1 for row in P + Q))
    s3 = Step("03-printed-transpose-dropped", "line 4 as printed: ||P^pi - P_hat^pi||_1 <= "
              "eps_T with ||.||_1 the induced matrix norm (max column sum), given only that "
              "every row is within eps_T (Eq. 4.2); a 3-state counterexample: every row moves "
              "mass into the same column",
              (domain(stoch, "two 3-state stochastic matrices"),
               premise(z3.And(*(x <= e for x in rows)), "Eq. 4.2", "each row within eps_T")),
              col0 <= e, expect="sat",
              variables={**{f"P_{i}{j}": f"P_{{s{i},s{j}}}" for i in range(3) for j in range(3)},
                         **{f"Ph_{i}{j}": f"P_hat_{{s{i},s{j}}}" for i in range(3)
                            for j in range(3)}, "eps_T": V["eps_T"]})
    s4 = Step("04-corrected-transposed", "line 4 with the transpose (as line 3 has it): "
              "||(P - P_hat)^T||_1 = max_s ||P_s - P_hat_s||_1 <= eps_T",
              (premise(n_pm <= e, "Eq. 4.2", "max over rows of the row L1 distance"),
               from_step(s1), from_step(s2)),
              dn <= d + e, variables=V)
    s5 = Step("05-induction", "conclusion: ||P^t_{s0} - P_hat^t_{s0}||_1 <= t eps_T for every "
              "t (induction: d_0 = 0, d_{t+1} <= d_t + eps_T)",
              (premise(d <= t * e, "induction hypothesis"), from_step(s4),
               domain(z3.And(t >= 0, e >= 0), "t >= 0, eps_T >= 0")),
              dn <= (t + 1) * e, lift="induction", lifted=d <= t * e, variables=V)
    s0 = Step("00-base", "base case: P^0 = P_hat^0 = I, so the distance is 0 = 0 eps_T",
              (definition(d == 0, "t = 0"), definition(t == 0, "t = 0")), d <= t * e,
              variables=V)
    m_t, q_, qt_ = z3.Reals("m q q_t")
    Vo = {**V, "m": "||M^t_{s0}||_1", "q": "1 - eps_T/2", "q_t": "(1 - eps_T/2)^t"}
    s6 = Step("06-overlap-route", "the overlap route: ||P^t - P_hat^t||_1 = 2 (1 - ||M^t||_1) "
              "(Eq. 4.8 for the t-step distributions) <= 2 (1 - (1 - eps_T/2)^t) (Eq. 4.10), "
              "which is at most min(2, t eps_T) (Bernoulli)",
              (L.overlap_identity(m_t, 1, 1, d, "t-step distributions have mass 1"),
               from_proof(eq_4_10(), "11-induction", {"m": m_t}, "Eq. 4.10"),
               definition(q_ == 1 - e / 2, "q"), L.power_range(q_, qt_),
               from_proof(orderings.orderings(), "bernoulli-step", {"q": q_},
                          "1 - q^t <= t (1 - q)"),
               domain(z3.And(e >= 0, e <= 2, t >= 0), "0 <= eps_T <= 2, t >= 0")),
              z3.And(d <= 2 * (1 - qt_), 2 * (1 - qt_) <= 2, 2 * (1 - qt_) <= t * e),
              variables=Vo)
    return Proof("sec-4.1.2-l1-steps", "The L1 recursion after Eq. 4.10 (Sec. 4.1.2) and the "
                 "overlap route", (s0, s1, s2, s3, s4, s5, s6))
