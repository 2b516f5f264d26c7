r"""Eq. 4.7-4.8 (the overlap identity) line by line, and the first-order expansions of Sec.
4.1.3, 4.1.6 and appendix B.2 (the classic bounds as the linearisations of the tight ones).

An expansion is a sympy identity: the tight bound at ``(eps_R, eps_T) = k (a, b)`` has the
value 0 and the derivative in ``k`` at ``k = 0`` of the classic bound at ``(a, b)``. That a
linear upper bound cannot lie below the tangent plane is the lemma ``tangent_minimal``.
"""

from __future__ import annotations

from functools import cache

import sympy as sp
import z3

from . import lemmas as L
from .core import Proof, Step, SympyStep, domain, from_step, premise
from .formulas import b2_classic, eq_4_4, eq_4_11, options_classic, options_tight, zmax, zmin

__all__ = ["overlap_identity", "taylor_discounted", "taylor_finite", "options_linearisation"]

_g, _k, _a, _b = sp.symbols("gamma k a b", nonnegative=True)


def _first_order(f: sp.Expr) -> sp.Expr:
    """``f(0) + k f'(0)``, unevaluated (``doit`` evaluates it)."""
    return sp.Subs(f, _k, 0) + _k * sp.Subs(sp.Derivative(f, _k), _k, 0)


@cache
def overlap_identity() -> Proof:
    """Eq. 4.7 and the lines of Eq. 4.8, entrywise, lifted to the sums."""
    p, q = z3.Reals("p_i ph_i")
    m = zmin(p, q)
    n_p, n_q, n_m, n_d, n_pm, n_qm, n_pos = z3.Reals("np nph nbar nd npm nphm npos")
    V = {"p_i": "p_i", "ph_i": "p_hat_i", "np": "||p||_1", "nph": "||p_hat||_1",
         "nbar": "||p_bar||_1", "nd": "||p - p_hat||_1", "npm": "||p - p_bar||_1",
         "nphm": "||p_hat - p_bar||_1", "npos": "||[p - p_bar]^+||_1"}
    dom = domain(z3.And(p >= 0, q >= 0), "probabilities are non-negative")
    ab = lambda u: z3.If(u >= 0, u, -u)  # noqa: E731
    s1 = Step("01-eq-4.7", "Eq. 4.7 (termwise): |p_i - p_bar_i| = p_i - p_bar_i, because "
              "p_bar_i <= p_i; summed: ||p - p_bar||_1 = ||p||_1 - ||p_bar||_1", (dom,),
              ab(p - m) == p - m, lift="series_linear", lifted=n_pm == n_p - n_m, variables=V)
    s2 = Step("02-eq-4.8-line-1", "Eq. 4.8, line 1 (termwise): |p_i - p_hat_i| = [p_i - "
              "p_bar_i]^+ + |p_hat_i - p_bar_i|", (dom,),
              ab(p - q) == zmax(p - m, 0) + ab(q - m), lift="series_linear",
              lifted=n_d == n_pos + n_qm, variables=V)
    s3 = Step("03-eq-4.8-line-2", "line 2 (termwise): [p_i - p_bar_i]^+ = |p_i - p_bar_i|",
              (dom,), zmax(p - m, 0) == ab(p - m), lift="series_linear", lifted=n_pos == n_pm,
              variables=V)
    s4 = Step("04-eq-4.8-lines-3-5", "lines 3-5: Eq. 4.7 for both vectors, unit masses, so "
              "||p_bar||_1 = 1 - ||p - p_hat||_1/2",
              (from_step(s1), from_step(s2), from_step(s3),
               L.lemma_hyp("overlap_split", n_qm == n_q - n_m, "Eq. 4.7 for p_hat"),
               L.stochastic_mass(n_p), L.stochastic_mass(n_q)),
              n_m == 1 - n_d / 2, variables=V)
    return Proof("eq-4.8", "Eq. 4.7-4.8 (Sec. 4.1.2), line by line", (s1, s2, s3, s4))


def _tangent_steps(name: str, line: str, tight_k: sp.Expr, classic_ab: sp.Expr) -> list:
    """The expansion identity and the minimality of the tangent plane."""
    l1, l2 = z3.Reals("l_R l_T")
    ca, cb, ea, eb = z3.Reals("c_R c_T a b")
    return [
        SympyStep(f"{name}-expansion", line, sp.expand(_first_order(tight_k)),
                  sp.expand(classic_ab.subs({_a: _k * _a, _b: _k * _b}))),
        Step(f"{name}-best-linear", "no linear bound l_R eps_R + l_T eps_T valid near zero lies "
             "below the tangent plane c_R eps_R + c_T eps_T, on any direction (a, b) >= 0",
             (L.lemma_hyp("tangent_minimal", z3.And(l1 >= ca, l2 >= cb), "a linear upper bound "
                          "of a function with value 0 at 0 dominates its first-order terms"),
              domain(z3.And(ea >= 0, eb >= 0), "a direction of errors")),
             l1 * ea + l2 * eb >= ca * ea + cb * eb,
             variables={"l_R": "coefficient of eps_R in a linear bound", "l_T": "of eps_T",
                        "c_R": "d(tight)/d eps_R at 0", "c_T": "d(tight)/d eps_T at 0",
                        "a": "eps_R direction", "b": "eps_T direction"}),
    ]


@cache
def taylor_discounted() -> Proof:
    """Sec. 4.1.3: Eq. 4.4 is the first-order expansion of Eq. 4.11 at zero error, and Eq. 4.11
    never exceeds it (so it is the best linear bound there)."""
    from .theorem1 import _domain, _tight_below_classic_steps, eR, eT, g

    tight_k = eq_4_11(_g, _k * _b, _k * _a)
    classic_ab = eq_4_4(_g, _b, _a)
    gap = (eR + g * eT / (2 * (1 - g))) * (g * eT / 2) / ((1 - g) * (1 - g + g * eT / 2))
    return Proof("sec-4.1.3-taylor", "Eq. 4.4 as the linearisation of Eq. 4.11 (Sec. 4.1.3)",
                 (*_tangent_steps("01", "the first-order expansion of Eq. 4.11 at (eps_R, "
                                  "eps_T) = k (a, b), k -> 0, is Eq. 4.4 at k (a, b)",
                                  tight_k, classic_ab),
                  *_tight_below_classic_steps(_domain(), gap)))


@cache
def taylor_finite() -> Proof:
    """Appendix B.2, last sentence: for every H the first-order expansion of the improved
    finite-horizon bound (as the sum it comes from) is the classic one."""
    t = sp.symbols("t", integer=True, nonnegative=True)
    H = sp.symbols("H", integer=True, positive=True)
    f = H - (1 - _k * _a) * sp.Sum((1 - _k * _b / 2) ** t, (t, 0, H - 1))
    return Proof("sec-B.2-taylor", "Appendix B.2: the classic finite-horizon bound as the "
                 "linearisation of the improved one", (
        SympyStep("01-value-at-zero", "at k = 0 the improved bound is 0", sp.Subs(f, _k, 0),
                  sp.Integer(0), lemmas=("geometric_finite",)),
        SympyStep("02-derivative-at-zero", "d/dk at k = 0 is eps_R H + eps_T H(H-1)/4 at (a, b)",
                  sp.Subs(sp.Derivative(f, _k), _k, 0), b2_classic(H, _b, _a),
                  lemmas=("geometric_finite",)),
    ))


@cache
def options_linearisation() -> Proof:
    """Sec. 4.1.6: the options bound never exceeds Abel et al.'s, but Abel et al.'s is not its
    linearisation (the text's 'in much the same way')."""
    n_, R_ = sp.symbols("n R_MAX", positive=True)
    tight_k = options_tight(_g, _k * _b, _k * _a, n_, R_)
    lin = _k * _a / (1 - _g) + (n_ - 1) * _k * _b * R_ / ((1 - _g) * (1 - _g))
    g, e, er, n, R = z3.Reals("gamma eps_T eps_R n R_MAX")
    dom = (domain(z3.And(g > 0, g < 1), "0 < gamma < 1"),
           domain(z3.And(e >= 0, e <= g), "0 <= eps_T <= gamma"),
           domain(z3.And(er >= 0, er <= R, R > 0), "0 <= eps_R <= R_MAX"),
           domain(n >= 2, "|S| >= 2 (relaxed to a real)"))
    V = {"gamma": "discount", "eps_T": "per-entry error", "eps_R": "reward error",
         "n": "|S|", "R_MAX": "reward bound"}
    lin_z = er / (1 - g) + (n - 1) * e * R / ((1 - g) * (1 - g))
    return Proof("sec-4.1.6", "The options bound against Abel et al.'s (Sec. 4.1.6)", (
        SympyStep("01-linearisation", "the first-order expansion of the options bound at zero "
                  "error is eps_R/(1-gamma) + (|S|-1) eps_T R_MAX/(1-gamma)^2",
                  sp.expand(_first_order(tight_k)), sp.expand(lin)),
        Step("02-printed-same-way", "as printed ('in much the same way'): Abel et al.'s bound "
             "is the linearisation of the options bound, as Eq. 4.4 is of Eq. 4.11",
             (*dom, premise(z3.Or(e > 0, er > 0), "some error")),
             options_classic(g, e, er, n, R) == lin_z, expect="sat", variables=V),
        Step("03-improves", "the options bound never exceeds Abel et al.'s", dom,
             options_tight(g, e, er, n, R) <= options_classic(g, e, er, n, R), variables=V),
        Step("04-linearisation-below-abel", "and its linearisation is below Abel et al.'s in "
             "both terms", dom, lin_z <= options_classic(g, e, er, n, R), variables=V),
    ))

