r"""Sec. 4.1.5 as a proof chain: the optimal policy of ``M_hat`` loses at most twice Eq. 4.11.

At one state ``s``: ``Vs = V^{pi*}_s``, ``Vp = V^{pi_hat*}_s`` (both in ``M``), ``Hs =
V_hat^{pi*}_s``, ``Hp = V_hat^{pi_hat*}_s`` (both in ``M_hat``).
"""

from __future__ import annotations

from functools import cache

import z3

from . import lemmas as L
from . import theorem1
from .core import Proof, Step, definition, from_proof, from_step
from .formulas import eq_4_11

__all__ = ["policy_loss"]

g, eT, eR = z3.Reals("gamma eps_T eps_R")
_V = {"Vs": "V^{pi*}_s in M", "Vp": "V^{pi_hat*}_s in M", "Hs": "V_hat^{pi*}_s in M_hat",
      "Hp": "V_hat^{pi_hat*}_s in M_hat", "B": "Eq. 4.11", "gamma": "discount",
      "eps_T": "L1 transition error (Eq. 4.2)", "eps_R": "sup reward error (Eq. 4.3)"}


def _abs(x):
    return z3.If(x >= 0, x, -x)


@cache
def policy_loss() -> Proof:
    Vs, Vp, Hs, Hp, B = z3.Reals("Vs Vp Hs Hp B")
    s1 = Step("01-add-zero", "lines 1-2: add and subtract V_hat^{pi*}_s and V_hat^{pi_hat*}_s, "
              "then regroup", (), Vs - Vp == (Vs - Hs) + (Hs - Hp) + (Hp - Vp), variables=_V)
    s2 = Step("02-optimality", "line 3: V_hat^{pi*}_s - V_hat^{pi_hat*}_s <= 0, since pi_hat* "
              "is optimal in M_hat",
              (L.lemma_hyp("optimal_policy", Hp >= Hs, "pi_hat* is optimal in M_hat"),),
              (Vs - Hs) + (Hs - Hp) + (Hp - Vp) <= (Vs - Hs) + 0 + (Hp - Vp), variables=_V)
    s3 = Step("03-absolute-values", "line 4: each remaining difference is at most its absolute "
              "value", (), (Vs - Hs) + 0 + (Hp - Vp) <= _abs(Vs - Hs) + _abs(Hp - Vp),
              variables=_V)
    s4 = Step("04-theorem-1-twice", "Theorem 1 applied to pi* and to pi_hat* (Eq. 4.2-4.3 hold "
              "for every policy): each absolute gap is at most Eq. 4.11",
              (definition(B == eq_4_11(g, eT, eR), "Eq. 4.11 as printed"),
               from_proof(theorem1.theorem_1(), "11-both-directions", {"d": Vs - Hs},
                          "Theorem 1 for pi*"),
               from_proof(theorem1.theorem_1(), "11-both-directions", {"d": Hp - Vp},
                          "Theorem 1 for pi_hat* (the pair in the other order)")),
              _abs(Vs - Hs) + _abs(Hp - Vp) <= 2 * B, variables=_V)
    s5 = Step("05-chain", "V^{pi*}_s - V^{pi_hat*}_s <= 2 x Eq. 4.11",
              (from_step(s1), from_step(s2), from_step(s3), from_step(s4),
               definition(B == eq_4_11(g, eT, eR), "Eq. 4.11 as printed")),
              Vs - Vp <= 2 * eq_4_11(g, eT, eR), variables=_V)
    return Proof("sec-4.1.5", "The value loss of the estimate's optimal policy (Sec. 4.1.5)",
                 (s1, s2, s3, s4, s5))
