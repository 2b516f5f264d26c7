r"""Theorem 2 (Eq. 4.12-4.13, Sec. 4.2) as a proof chain with its witness (Sec. 4.2.1), and the
facts about Eq. 4.13 against ``V_MAX`` (the regimes in ``eps_R``, the monotonicity in
``eps_T``, the remark after Theorem 2).

At one state ``s0``: ``a = <P_s0, V>``, ``b = <P_hat_s0, V_hat>``, the row overlap ``P_bar =
min(P_s0, P_hat_s0)``; ``i1 = <P - P_bar, V>``, ``i2 = <P_hat - P_bar, V_hat>``, ``i3 =
<P_bar, V - V_hat>``; ``D = ||V - V_hat||_inf``.
"""

from __future__ import annotations

from functools import cache

import z3

from . import lemmas as L
from .core import Proof, Step, definition, domain, from_step, premise
from .formulas import eq_4_11, eq_4_13

__all__ = ["theorem_2", "vmax_facts"]

g, eT, eR, vm = z3.Reals("gamma eps_T eps_R V_MAX")
_V = {
    "gamma": "discount", "eps_T": "L1 transition error (Eq. 4.2)",
    "eps_R": "sup reward error (Eq. 4.3)", "V_MAX": "bound on every value of M and M_hat",
    "V0": "V^pi_{s0}", "W0": "V_hat^pi_{s0}", "r": "R^pi_{s0}", "rh": "R_hat^pi_{s0}",
    "a": "<P_{s0}, V>", "b": "<P_hat_{s0}, V_hat>", "pv": "<P_bar_{s0}, V>",
    "pw": "<P_bar_{s0}, V_hat>", "i1": "<P_{s0} - P_bar_{s0}, V>",
    "i2": "<P_hat_{s0} - P_bar_{s0}, V_hat>", "i3": "<P_bar_{s0}, V - V_hat>",
    "n1": "||P_{s0} - P_bar_{s0}||_1", "o": "||P_bar_{s0}||_1", "vinf": "||V||_inf",
    "D": "||V - V_hat||_inf", "e_s": "||P_{s0} - P_hat_{s0}||_1", "lhs": "V_{s0} - V_hat_{s0}",
    "x": "|V_s - V_hat_s| at one state", "B": "Eq. 4.13",
}


def _abs(x):
    return z3.If(x >= 0, x, -x)


def _dom() -> tuple:
    return (domain(z3.And(g >= 0, g < 1), "0 <= gamma < 1"),
            domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2"),
            domain(eR >= 0, "eps_R >= 0"), domain(vm > 0, "V_MAX > 0"))


@cache
def theorem_2() -> Proof:
    V0, W0, r, rh, a, b, pv, pw = z3.Reals("V0 W0 r rh a b pv pw")
    i1, i2, i3, n1, o, vinf, D, e_s = z3.Reals("i1 i2 i3 n1 o vinf D e_s")
    lhs, x, B = z3.Reals("lhs x B")
    dom = _dom()
    c1 = r - rh + g * (a - b)
    c2 = _abs(r - rh) + g * (a - b)
    c3 = eR + g * (a - b)
    c4 = eR + g * (i1 - i2 + i3)
    c5 = eR + g * (i1 + i3)
    c6 = eR + g * (n1 * vinf + o * D)
    c7 = eR + g * (eT / 2) * vm + g * (1 - eT / 2) * D
    s1 = Step("01-bellman", "line 1: V_{s0} - V_hat_{s0} = R - R_hat + gamma (<P, V> - <P_hat, "
              "V_hat>) (Eq. 4.5)", (L.bellman(V0, r, a, g), L.bellman(W0, rh, b, g)),
              V0 - W0 == c1, variables=_V)
    s2 = Step("02-absolute-reward", "line 2: R - R_hat <= |R - R_hat|", (), c1 <= c2,
              variables=_V)
    s3 = Step("03-eps-r", "line 3: |R - R_hat| <= eps_R (Eq. 4.3)",
              (premise(_abs(r - rh) <= eR, "Eq. 4.3"),), c2 <= c3, variables=_V)
    s4 = Step("04-overlap-identity", "lines 4-6: add and subtract the overlap P_bar in both "
              "inner products and regroup",
              (L.inner_bilinear(i1, a, pv, "<P - P_bar, V> = <P, V> - <P_bar, V>"),
               L.inner_bilinear(i2, b, pw, "<P_hat - P_bar, V_hat> = <P_hat, V_hat> - "
                                "<P_bar, V_hat>"),
               L.inner_bilinear(i3, pv, pw, "<P_bar, V - V_hat>")),
              c3 == c4, variables=_V)
    s5 = Step("05-drop", "line 7: <P_hat - P_bar, V_hat> >= 0 (P_hat - P_bar >= 0 entrywise; "
              "V_hat >= 0 since rewards are >= 0), so it is dropped",
              (dom[0], L.inner_sign(i2, 1, "P_hat - P_bar >= 0 and V_hat >= 0")),
              c4 <= c5, lemmas=("value_range",), variables=_V)
    s6 = Step("06-holder", "line 8: Hölder on both inner products",
              (dom[0], L.holder(i1, n1, vinf), L.holder(i3, o, D)), c5 <= c6, variables=_V)
    s7p = Step("07-printed-citation", "the sentence before Eq. 4.12 as printed: "
               "'||P_bar_{s0}||_1 <= 1 - eps_T/2 from Eq. 4.9' (Eq. 4.9 gives >=; a row closer "
               "than eps_T has more overlap)",
               (dom[1], L.overlap_identity(o, 1, 1, e_s, "rows have mass 1"),
                premise(z3.And(e_s >= 0, e_s <= eT), "Eq. 4.2")),
               o <= 1 - eT / 2, expect="sat", variables=_V)
    hyp7 = (dom[0], dom[1], dom[3], L.overlap_identity(o, 1, 1, e_s, "o = 1 - e_s/2"),
            L.overlap_split(n1, 1, o, "||P - P_bar||_1 = 1 - ||P_bar||_1 = e_s/2"),
            premise(z3.And(e_s >= 0, e_s <= eT), "Eq. 4.2"),
            premise(z3.And(vinf >= 0, vinf <= vm), "Theorem 2", "0 <= V <= V_MAX"))
    s7n = Step("07-needs-gap-below-vmax", "the corrected step needs ||V - V_hat||_inf <= "
               "V_MAX, which the printed proof does not state: without it the step fails",
               (*hyp7, domain(D >= 0, "a norm")), c6 <= c7, expect="sat", printed=False,
               variables=_V)
    s7 = Step("07-eq-4.12", "line 9 (Eq. 4.12), corrected reasoning: with e_s = ||P - P_hat||_1 "
              "<= eps_T the bracket is (e_s/2) V_MAX + (1 - e_s/2) D at most, which grows with "
              "e_s because D <= V_MAX (both values lie in [0, V_MAX])",
              (*hyp7, premise(z3.And(D >= 0, D <= vm), "Theorem 2", "both values in [0, V_MAX] "
                              "give |V_s - V_hat_s| <= V_MAX")),
              c6 <= c7, lemmas=("sup_norm",), variables=_V)
    s8 = Step("08-chain", "lines 1-9: V_{s0} - V_hat_{s0} <= eps_R + gamma (eps_T/2) V_MAX + "
              "gamma (1 - eps_T/2) ||V - V_hat||_inf",
              (definition(lhs == V0 - W0, "the gap at s0"),
               *(from_step(s) for s in (s1, s2, s3, s4, s5, s6, s7))),
              lhs <= c7, variables=_V)
    s9 = Step("09-both-directions", "the premises are symmetric, so the same bound holds for "
              "V_hat_{s0} - V_{s0}; taking the sup over s0 (Eq. 4.12 as a recursion in D)",
              (from_step(s8), L.lemma_hyp("symmetric_premises", -lhs <= c7, "step 08 for "
                                          "(M_hat, M)")),
              _abs(lhs) <= c7, lift="sup_norm", lifted=D <= c7, variables=_V)
    s10 = Step("10-solve", "solving the recursion: gamma (1 - eps_T/2) < 1, so D <= Eq. 4.13 "
               "(as printed)", (*dom, from_step(s9)), D <= eq_4_13(g, eT, eR, vm), variables=_V)
    return Proof("thm-2", "Theorem 2, Eq. 4.12-4.13 (Sec. 4.2) and its witness (Sec. 4.2.1)",
                 (s1, s2, s3, s4, s5, s6, s7p, s7n, s7, s8, s9, s10, *witness_4_2_1()))


def witness_4_2_1() -> tuple[Step, ...]:
    """Sec. 4.2.1: Sec. 4.1.4's pair with reward (1-gamma) V_MAX, estimated (1-gamma) V_MAX -
    eps_R; a valid pair exactly when eps_R <= (1-gamma) V_MAX, and then its gap at s1 is
    Eq. 4.13."""
    v1, v2, u1, u2 = z3.Reals("v1 v2 u1 u2")
    V = {**_V, "v1": "V(s1)", "v2": "V(s2)", "u1": "V_hat(s1)", "u2": "V_hat(s2)"}
    dom = _dom()
    r1 = (1 - g) * vm
    bell = (L.lemma_hyp("bellman", z3.And(v1 == r1 + g * v1, v2 == g * v2),
                        "M: both states loop; R(s1) = (1-gamma) V_MAX, R(s2) = 0"),
            L.lemma_hyp("bellman", z3.And(u1 == (r1 - eR) + g * ((1 - eT / 2) * u1
                                                                 + eT / 2 * u2), u2 == g * u2),
                        "M_hat: R_hat(s1) = (1-gamma) V_MAX - eps_R, leak eps_T/2 to s2"))
    w1 = Step("11-witness-valid", "Sec. 4.2.1: R_hat(s1) >= 0 exactly when eps_R <= (1-gamma) "
              "V_MAX, and then V(s1) = V_MAX and every value of both models lies in [0, V_MAX]",
              (*dom, *bell),
              z3.And((r1 - eR >= 0) == (eR <= (1 - g) * vm), v1 == vm,
                     z3.Implies(eR <= (1 - g) * vm, z3.And(u1 >= 0, u1 <= vm, u2 == 0,
                                                           v2 == 0))),
              lemmas=("bellman_unique",), variables=V)
    w2 = Step("12-witness-gap", "Sec. 4.2.1: the gap at s1 equals Eq. 4.13",
              (*dom, *bell), v1 - u1 == eq_4_13(g, eT, eR, vm), lemmas=("bellman_unique",),
              variables=V)
    return (w1, w2)


@cache
def vmax_facts() -> Proof:
    """Eq. 4.13 against V_MAX: the identity Eq. 4.13 - V_MAX = (eps_R - (1-gamma) V_MAX) /
    (1 - gamma (1 - eps_T/2)), the regimes, monotonicity in eps_T, and the remark after
    Theorem 2 (at V_MAX = 1/(1-gamma), Eq. 4.13 is Eq. 4.11)."""
    dom = _dom()
    e2 = z3.Real("eps_T2")
    V = {**_V, "eps_T2": "a second eps_T, eps_T <= eps_T2 <= 2"}
    B, B2 = eq_4_13(g, eT, eR, vm), eq_4_13(g, e2, eR, vm)
    two = domain(z3.And(eT <= e2, e2 <= 2), "eps_T <= eps_T2 <= 2")
    return Proof("thm-2-monotone", "Eq. 4.13 against V_MAX (Sec. 4.2, 4.2.1)", (
        Step("01-excess-over-vmax", "Eq. 4.13 - V_MAX = (eps_R - (1-gamma) V_MAX) / (1 - gamma "
             "(1 - eps_T/2))", dom, B - vm == (eR - (1 - g) * vm) / (1 - g * (1 - eT / 2)),
             variables=V),
        Step("02-below-vmax-iff", "Eq. 4.13 <= V_MAX exactly when eps_R <= (1-gamma) V_MAX",
             dom, (B <= vm) == (eR <= (1 - g) * vm), variables=V),
        Step("03-increasing-in-eps-t", "for eps_R <= (1-gamma) V_MAX, Eq. 4.13 is "
             "non-decreasing in eps_T", (*dom, two, premise(eR <= (1 - g) * vm, "regime")),
             B <= B2, variables=V),
        Step("04-decreasing-in-eps-t", "for eps_R >= (1-gamma) V_MAX, Eq. 4.13 is "
             "non-increasing in eps_T", (*dom, two, premise(eR >= (1 - g) * vm, "regime")),
             B >= B2, variables=V),
        Step("05-above-vmax-everywhere", "for eps_R > (1-gamma) V_MAX even the smallest value "
             "(eps_T = 2), eps_R + gamma V_MAX, exceeds V_MAX, so Eq. 4.13 > V_MAX for every "
             "eps_T", (*dom, premise(eR > (1 - g) * vm, "regime")),
             z3.And(eq_4_13(g, 2, eR, vm) == eR + g * vm, eR + g * vm > vm, B > vm),
             variables=V),
        Step("06-remark-reduces-to-eq-4.11", "the sentence after Theorem 2: with V_MAX = "
             "1/(1-gamma), Eq. 4.13 equals Eq. 4.11 (Theorem 1)", dom[:3],
             eq_4_13(g, eT, eR, 1 / (1 - g)) == eq_4_11(g, eT, eR), variables=V),
    ))
