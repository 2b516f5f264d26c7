r"""Appendix B.1 as a proof chain: the classic simulation lemma, Eq. 4.6 then Eq. 4.4.

Per state ``s`` (the policy fixed): ``a = <P_s, V>``, ``b = <P_hat_s, V>``, ``c = <P_hat_s,
V_hat>``; the midpoint ``k = 1/(2(1-gamma))``; ``D = ||V - V_hat||_inf``.
"""

from __future__ import annotations

from functools import cache

import z3

from . import lemmas as L
from .core import Proof, Step, definition, domain, from_step, premise
from .formulas import eq_4_4

__all__ = ["classic_proof"]

g, eT, eR = z3.Reals("gamma eps_T eps_R")
_V = {
    "gamma": "discount", "eps_T": "L1 transition error (Eq. 4.2)",
    "eps_R": "sup reward error (Eq. 4.3)", "V": "V^pi_s", "Vh": "V_hat^pi_s",
    "r": "R^pi_s", "rh": "R_hat^pi_s", "a": "<P_s, V>", "b": "<P_hat_s, V>",
    "c": "<P_hat_s, V_hat>", "k": "the midpoint 1/(2(1-gamma))",
    "ac": "<P_s, V - k 1>", "bc": "<P_hat_s, V - k 1>", "e": "||P_s - P_hat_s||_1",
    "cinf": "||V - k 1||_inf", "nph": "||P_hat_s||_1", "D": "||V - V_hat||_inf",
    "x": "one entry V_{s'} of V", "lhs": "|V_s - V_hat_s|",
}


def _abs(x):
    return z3.If(x >= 0, x, -x)


@cache
def classic_proof() -> Proof:
    """App. B.1, one step per displayed line, then solving the recursion."""
    V, Vh, r, rh, a, b, c = z3.Reals("V Vh r rh a b c")
    k, ac, bc, e, cinf, nph, D, x = z3.Reals("k ac bc e cinf nph D x")
    dom = (domain(z3.And(g >= 0, g < 1), "0 <= gamma < 1"),
           domain(z3.And(eT >= 0, eT <= 2), "0 <= eps_T <= 2"),
           domain(eR >= 0, "eps_R >= 0"))
    mid = definition(k == 1 / (2 * (1 - g)), "the midpoint of [0, 1/(1-gamma)]")
    s1 = Step("01-bellman", "line 1: |V_s - V_hat_s| = |R_s + gamma <P_s, V> - R_hat_s - gamma "
              "<P_hat_s, V_hat>| (Eq. 4.5)",
              (L.bellman(V, r, a, g), L.bellman(Vh, rh, c, g)),
              _abs(V - Vh) == _abs(r + g * a - rh - g * c), variables=_V)
    s2 = Step("02-triangle-and-reward", "line 2: the triangle inequality, |R_s - R_hat_s| <= "
              "eps_R, and adding and subtracting <P_hat_s, V>",
              (dom[0], premise(_abs(r - rh) <= eR, "Eq. 4.3")),
              _abs(r + g * a - rh - g * c) <= eR + g * _abs(a - b + b - c), variables=_V)
    s3 = Step("03-centring", "line 3: subtracting the midpoint k from V changes neither inner "
              "product difference, since P_s and P_hat_s have mass 1: <P_s, V - k1> = <P_s, V> "
              "- k",
              (L.inner_bilinear(ac, a, k, "<P_s, V - k 1> = <P_s, V> - k <P_s, 1>, and "
                                "<P_s, 1> = 1"),
               L.inner_bilinear(bc, b, k, "<P_hat_s, V - k 1> = <P_hat_s, V> - k"),),
              eR + g * _abs(a - b + b - c) == eR + g * _abs(ac - bc + b - c),
              lemmas=("stochastic_mass",), variables=_V)
    s4 = Step("04-holder", "line 4: Hölder on <P_s - P_hat_s, V - k1> and <P_hat_s, V - V_hat>",
              (dom[0], L.holder(ac - bc, e, cinf, "<P_s - P_hat_s, V - k 1> = ac - bc"),
               L.holder(b - c, nph, D, "<P_hat_s, V - V_hat> = b - c")),
              eR + g * _abs(ac - bc + b - c) <= eR + g * e * cinf + g * nph * D,
              lemmas=("inner_bilinear",), variables=_V)
    s5 = Step("05-centred-range", "0 <= V <= 1/(1-gamma) (rewards in [0, 1]) puts every entry "
              "of V - k1 in [-k, k]",
              (dom[0], mid, L.value_range(x, 0, 1 / (1 - g), "rewards of M in [0, 1]")),
              _abs(x - k) <= k, lift="sup_norm", lifted=cinf <= k, variables=_V)
    s6 = Step("06-eq-4.6", "line 5 (Eq. 4.6 at s): ||P_s - P_hat_s||_1 <= eps_T, "
              "||V - k1||_inf <= 1/(2(1-gamma)), ||P_hat_s||_1 = 1",
              (*dom, mid, premise(z3.And(e >= 0, e <= eT), "Eq. 4.2"), from_step(s5),
               L.stochastic_mass(nph), domain(z3.And(cinf >= 0, D >= 0), "norms")),
              eR + g * e * cinf + g * nph * D <= eR + g * eT / (2 * (1 - g)) + g * D,
              variables=_V)
    lhs = z3.Real("lhs")
    s7 = Step("07-chain-at-s", "lines 1-5 together: |V_s - V_hat_s| <= eps_R + gamma eps_T / "
              "(2(1-gamma)) + gamma ||V - V_hat||_inf (Eq. 4.6)",
              (definition(lhs == _abs(V - Vh), "|V_s - V_hat_s|"),
               *(from_step(s) for s in (s1, s2, s3, s4, s6))),
              lhs <= eR + g * eT / (2 * (1 - g)) + g * D, lift="sup_norm",
              lifted=D <= eR + g * eT / (2 * (1 - g)) + g * D, variables=_V)
    s8 = Step("08-solve", "line 6: x <= a + gamma x with gamma < 1 gives x <= a/(1-gamma): "
              "Eq. 4.4 as printed",
              (*dom, from_step(s7)), D <= eq_4_4(g, eT, eR), variables=_V)
    return Proof("eq-4.4", "Eq. 4.4 and Eq. 4.6, the classic proof of appendix B.1",
                 (s1, s2, s3, s4, s5, s6, s7, s8))
