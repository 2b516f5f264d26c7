r"""The errata of appendix A's printed proofs, as solver steps: the line as printed (refuted,
with z3's model) and the line that replaces it. These chains cover only those lines
(``complete=False``): the rest of each derivation is checked by the ledger's other evidence,
so the claims stay *tested*.
"""

from __future__ import annotations

from functools import cache

import z3

from . import lemmas as L
from .core import Proof, Step, definition, domain

__all__ = ["coin_argument", "linear_cfn_first_line"]


@cache
def coin_argument() -> Proof:
    """A.1.3, last paragraph: 'since variance must always be positive, E[X^4] >= 1'."""
    m2, m4, var, p = z3.Reals("m2 m4 var p")
    V = {"m2": "E[X^2] = 1 (unit variance, zero mean)", "m4": "E[X^4]",
         "var": "Var[z_1^2] = Var[X^2] = E[X^4] - E[X^2]^2", "p": "P(X = 1) for a two-atom law"}
    law = (definition(m2 == 1, "A.1.1: E[X] = 0, E[X^2] = 1"),
           definition(var == m4 - m2 * m2, "Var[X^2] = E[X^4] - E[X^2]^2 (Eq. A.1 at n = 1)"))
    coin = (definition(p == z3.RealVal(1) / 2, "the coin: X = +1 or -1 with probability 1/2"),
            definition(m4 == p * 1 + (1 - p) * 1, "E[C^4] = 1/2 1^4 + 1/2 (-1)^4"))
    return Proof("sec-A.1.3-argument", "Appendix A.1.3, the printed argument (erratum lines)", (
        Step("01-printed-positive", "as printed: 'variance must always be positive', here for "
             "Var[z_1^2] of a zero-mean unit-variance law; the coin refutes it (its Var[z_1^2] is "
             "0)", (*law, *coin), var > 0, expect="sat", variables=V),
        Step("02-non-negative", "corrected: a variance is non-negative, Var[X^2] = E[(X^2 - "
             "E[X^2])^2] >= 0, so E[X^4] >= 1 for every admissible law",
             (*law, L.lemma_hyp("inner_sign", var >= 0, "the mean of a square is >= 0")),
             m4 >= 1, variables=V),
        Step("03-coin-attains", "the coin's E[C^4] = 1 attains the least value, so it minimises "
             "Var[z_n^2] (which increases with E[X^4], Eq. A.1)", (*law, *coin),
             z3.And(m4 == 1, var == 0), variables=V),
    ), complete=False)


@cache
def linear_cfn_first_line() -> Proof:
    """A.2, first line of the display for E[1/N(s)]: E[||f_phi(S)||]^2 where E[f_phi(s)^2] is
    meant. A one-hot state seen twice: f(s) is the mean of two coins, -1, 0 or 1 with
    probabilities 1/4, 1/2, 1/4."""
    a, b, c, ef2, eabs, n = z3.Reals("p_minus p_zero p_plus E_f2 E_abs_f N")
    V = {"p_minus": "P(f = -1)", "p_zero": "P(f = 0)", "p_plus": "P(f = 1)",
         "E_f2": "E[f_phi(s)^2]", "E_abs_f": "E[|f_phi(s)|]", "N": "the count of s"}
    dist = (definition(z3.And(a == z3.RealVal(1) / 4, b == z3.RealVal(1) / 2,
                              c == z3.RealVal(1) / 4), "the mean of two fair coins"),
            definition(ef2 == a * 1 + b * 0 + c * 1, "E[f^2]"),
            definition(eabs == a * 1 + b * 0 + c * 1, "E[|f|]"),
            definition(n == 2, "a one-hot state visited twice"))
    return Proof("sec-A.2", "Appendix A.2, the first line of the E[1/N(s)] display (erratum "
                 "line)", (
        Step("01-printed-square-of-mean", "as printed: E[1/N(s)] = E[||f_phi||]^2 (the square of "
             "the mean norm)", dist, eabs * eabs == 1 / n, expect="sat", variables=V),
        Step("02-mean-of-square", "corrected: E[1/N(s)] = E[f_phi(s)^2] (the mean of the square, "
             "as Eq. 3.3 and the next line use)", (*dist, domain(n > 0, "a count")),
             ef2 == 1 / n, variables=V),
    ), complete=False)
