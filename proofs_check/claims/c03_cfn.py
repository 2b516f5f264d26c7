"""Chapter 3 (Sec. 3.1.1-3.1.2) and appendix A.1: the coin-flip estimator of inverse counts,
its mean (Eq. 3.2) and its variance (Eq. A.1). Sec. 3.1.3 and appendix A.2 (the network's
least-squares solution) are in :mod:`.c03_cfn_linear`."""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from itertools import product
from math import comb

import numpy as np
import sympy as sp

from tabular import cfn

from ..blocks import reduce_rows
from ..ledger import Evidence, Profile, Status, check, claim
from ._definitions import agreement

#: Half-width of the Monte Carlo intervals, in standard errors (two-sided level ~ 1 - 6e-5).
Z = 4.0
NS = (1, 2, 5, 10)

claim(
    "sec-3.1.1",
    "Sec. 3.1.1, Eq. 3.2; appendix A.1.1",
    "If x_1..x_n are i.i.d. with mean 0 and variance 1 (the fair coin over {-1, 1} is one such "
    "law), the mean z_n = (x_1 + ... + x_n)/n has E[z_n^2] = 1/n, so z_n^2 is an unbiased "
    "estimator of the inverse count 1/n. For the coin, Eq. 3.2's middle form "
    "sum_i Pr(z_n = i) i^2 is exactly the mean of tabular.cfn.inverse_count_estimate over all "
    "2^n coin sequences (code = printed formula).",
    Status.HOLDS,
)

claim(
    "sec-A.1.2",
    "Appendix A.1.2 (the fourth-moment expansion)",
    "For i.i.d. x_i with mean 0 and variance 1, E[(x_1 + ... + x_n)^4] = n E[X^4] + 3n(n-1): "
    "only the index patterns i=j=k=l (n terms) and the three pairings (n(n-1) terms each) "
    "survive; every other term has an odd exponent and mean 0 (the third moment drops out).",
    Status.HOLDS,
)

claim(
    "eq-A.1",
    "Appendix A.1.2, Eq. A.1",
    "For i.i.d. x_i with mean 0 and variance 1, Var[z_n^2] = E[X^4]/n^3 + 2/n^2 - 3/n^3 (both "
    "printed lines of the display, the first being E[X^4]/n^3 + 3/n^2 - 3/n^3 - 1/n^2). "
    "tabular.cfn.var_z2(n, m4) computes it (code = printed formula).",
    Status.HOLDS,
)

claim(
    "sec-A.1.3",
    "Appendix A.1.3; Sec. 3.1.1",
    "Among zero-mean unit-variance label laws, Var[z_n^2] is increasing in E[X^4] (slope "
    "1/n^3), and E[X^4] >= 1 because E[X^4] - 1 = Var[X^2] = Var[z_1^2] >= 0, with equality "
    "exactly for the fair coin (X^2 = 1 almost surely); so the coin flip has the least variance, "
    "Var[z_n^2] = 2/n^2 - 2/n^3, for every n >= 1.",
    Status.HOLDS,
)

claim(
    "sec-A.1.3-argument",
    "Appendix A.1.3 (the printed argument, last paragraph)",
    "Step audit of the printed proof that the coin flip minimises Var[z_n^2]: Var[z_n^2] "
    "depends on the label law only through E[X^4], increasingly (Eq. A.1); the coin has "
    "E[C^4] = 1, so Var[z_n^2] = 2/n^2 - 2/n^3 and Var[z_1^2] = 0. The step to E[X^4] >= 1 for "
    "every admissible X is valid only through Eq. A.1 at n = 1 for a general X: Var[z_1^2] = "
    "Var[X^2] = E[X^4] - 1, which is non-negative (not 'positive': the coin's is 0); with it the "
    "conclusion (the coin attains the least variance, for every n) follows.",
    Status.TEXT_ERROR,
    erratum="Appendix A.1.3, last paragraph: 'Therefore Var[z_1^2] = 0 ... Since variance must "
    "always be positive, this means that E[x^4] >= 1 for all X' (i) calls variance 'always "
    "positive', which the coin itself refutes (its Var[z_1^2] is exactly 0): variance is "
    "non-negative; and (ii) infers a statement about every X from the coin's value alone. "
    "Corrected: for any zero-mean unit-variance X, Eq. A.1 at n = 1 gives Var[z_1^2] = "
    "Var[X^2] = E[X^4] - 1 >= 0, so E[X^4] >= 1 = E[C^4], with equality only when X^2 = 1 "
    "almost surely (the fair coin); since Var[z_n^2] increases in E[X^4] (slope 1/n^3), the "
    "coin gives the least variance for every n. (Sec. 3.1.1 also says this fact is proved in "
    "'Appendix A.1.2'; A.1.2 derives Eq. A.1 and the proof is A.1.3.)",
)


claim(
    "sec-A.1.4",
    "Appendix A.1.4; Sec. 3.1.2",
    "Averaging d independent copies of z_n^2 (d coins per visit) keeps the mean 1/n and divides "
    "the variance by d; equivalently ||z||^2 of the averaged d-dimensional coin vector is "
    "unbiased for d/n (Sec. 3.1.2, Fig. 3.1).",
    Status.HOLDS,
)

def _moments_of_sum_fourth(n: int, m3: sp.Symbol, m4: sp.Symbol) -> sp.Expr:
    """E[(x_1 + ... + x_n)^4] by expanding and replacing each x_i^k by its moment."""
    xs = sp.symbols(f"x1:{n + 1}")
    moment = {0: 1, 1: 0, 2: 1, 3: m3, 4: m4}
    total = sp.Integer(0)
    for powers, coeff in sp.Poly(sum(xs) ** 4, *xs).terms():
        term = sp.Integer(coeff)
        for k in powers:
            term *= moment[k]
        total += term
    return sp.expand(total)


@check("sec-3.1.1")
def second_moment_symbolic(profile: Profile) -> Evidence:
    """E[(sum x_i)^2] = n for n = 1..8 by expansion; degree <= 2 in n, so for every n."""
    m3 = sp.symbols("m3")
    bad = []
    for n in range(1, 9):
        xs = sp.symbols(f"x1:{n + 1}")
        e2 = sum(
            sp.Integer(c) * sp.Mul(*[{0: 1, 1: 0, 2: 1, 3: m3}[k] for k in p])
            for p, c in sp.Poly(sum(xs) ** 2, *xs).terms()
        )
        if sp.simplify(e2 / n**2 - sp.Rational(1, n)) != 0:
            bad.append(n)
    return Evidence(
        kind="symbolic",
        passed=not bad,
        summary="E[z_n^2] - 1/n expands to 0 for n = 1..8 (E[(sum x)^2] is a polynomial of "
        "degree <= 2 in n, so agreement at 3+ points is identity)",
        residual="0" if not bad else f"nonzero at n = {bad}",
    )


@lru_cache(maxsize=4)
def _mc_moments(profile: Profile, salt: str) -> list[dict]:
    """Mean and variance of z_n^2 for every law and n, with standard errors."""
    rng = np.random.default_rng(profile.rng_seed("cfn", salt))
    N = max(2000, profile.samples)
    rows = []
    for name, (sample, m4) in cfn.ZERO_MEAN_UNIT_VARIANCE.items():
        for n in NS:
            y = reduce_rows(sample, rng, (N, n), lambda x: x.mean(-1) ** 2)
            mean, dev = y.mean(), y - y.mean()
            var = dev.var()
            rows.append(
                {"law": name, "n": n, "m4": m4, "mean": float(mean),
                 "mean_se": float(y.std() / np.sqrt(N)), "var": float(var),
                 "var_se": float(np.sqrt(max((dev**4).mean() - var**2, 0.0) / N)),
                 "var_formula": float(cfn.var_z2(n, m4))}
            )
    return rows


@check("sec-3.1.1")
def second_moment_monte_carlo(profile: Profile) -> Evidence:
    rows = _mc_moments(profile, "moments")
    dev = [abs(r["mean"] - 1 / r["n"]) / max(r["mean_se"], 1e-300) for r in rows]
    return Evidence(
        kind="monte-carlo",
        passed=max(dev) <= Z,
        summary=f"|mean(z_n^2) - 1/n| <= {max(dev):.2f} standard errors (limit {Z}) for "
        f"{len(cfn.ZERO_MEAN_UNIT_VARIANCE)} laws x n in {NS}",
        instances=len(rows) * max(2000, profile.samples),
        worst_ratio=max(dev) / Z,
        details={"rows": [{k: r[k] for k in ("law", "n", "mean", "mean_se")} for r in rows]},
    )


def printed_eq_3_2(n: int) -> Fraction:
    r"""Eq. 3.2's middle form as printed, for the fair coin:
    ``\sum_i \Pr(z_n = i) \cdot i^2`` over the values ``i = (2k - n)/n`` of ``z_n``
    (``k`` heads, probability ``C(n, k) / 2^n``), in exact rationals."""
    return sum((Fraction(comb(n, k), 2**n) * Fraction(2 * k - n, n) ** 2 for k in range(n + 1)),
               Fraction(0))


@check("sec-3.1.1")
def second_moment_is_printed_eq_3_2(profile: Profile) -> Evidence:
    """The printed sum, exactly, against the exact mean of the code's estimator over every coin
    sequence (n = 1..12), and against 1/n."""
    ns = range(1, 13)
    printed = [printed_eq_3_2(n) for n in ns]
    code = []
    for n in ns:
        seqs = np.array(list(product((-1.0, 1.0), repeat=n)))[:, :, None]  # (2^n, n, d = 1)
        code.append(float(cfn.inverse_count_estimate(seqs).mean()))
    exact = all(p == Fraction(1, n) for p, n in zip(printed, ns, strict=True))
    ev = agreement("Eq. 3.2 (sum_i Pr(z_n = i) i^2)", np.array(code),
                   np.array([float(p) for p in printed]), instances=len(ns), atol=1e-15,
                   rtol=1e-14)  # fmt: skip
    return Evidence(**{**ev.to_dict(), "passed": ev.passed and exact,
                       "summary": ev.summary + f"; the printed sum is exactly 1/n for n = 1..12: "
                       f"{exact}"})


@check("sec-A.1.2")
def fourth_moment_symbolic(profile: Profile) -> Evidence:
    m3, m4, n = sp.symbols("m3 m4 n")
    bad = [
        k for k in range(1, 7)
        if sp.expand(_moments_of_sum_fourth(k, m3, m4) - (k * m4 + 3 * k * (k - 1))) != 0
    ]
    return Evidence(
        kind="symbolic",
        passed=not bad,
        summary="E[(sum x)^4] - (n E[X^4] + 3n(n-1)) expands to 0 (third moment cancels) for "
        "n = 1..6; both sides are polynomials of degree <= 4 in n, so it holds for every n",
        residual="0" if not bad else f"nonzero at n = {bad}",
    )


@check("eq-A.1")
def variance_formula_symbolic(profile: Profile) -> Evidence:
    n, m4 = sp.symbols("n m4", positive=True)
    derived = (n * m4 + 3 * n * (n - 1)) / n**4 - 1 / n**2
    printed = m4 / n**3 + 2 / n**2 - 3 / n**3
    residual = sp.simplify(derived - printed)
    per_n = [
        sp.simplify(_moments_of_sum_fourth(k, sp.Symbol("m3"), m4) / k**4 - sp.Rational(1, k * k)
                    - printed.subs(n, k))
        for k in range(1, 6)
    ]
    return Evidence(
        kind="symbolic",
        passed=residual == 0 and all(r == 0 for r in per_n),
        summary="E[z_n^4] - E[z_n^2]^2 from the expansion minus Eq. A.1 simplifies to 0 "
        "(general n from the pattern count, and by full expansion for n = 1..5)",
        residual=str(residual),
    )


def printed_eq_A_1(n: float, m4: float) -> tuple[float, float]:
    r"""Eq. A.1's two printed lines: ``\frac{1}{n^3}\mathbb E[\mathcal X^4] + \frac{3}{n^2}
    - \frac{3}{n^3} - \frac{1}{n^2}`` and ``\frac{1}{n^3}\mathbb E[\mathcal X^4]
    + \frac{2}{n^2} - \frac{3}{n^3}``."""
    return (1 / n**3 * m4 + 3 / n**2 - 3 / n**3 - 1 / n**2, 1 / n**3 * m4 + 2 / n**2 - 3 / n**3)


@check("eq-A.1")
def var_z2_is_printed_eq_A_1(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-A.1", "printed"))
    N = profile.instances
    n = rng.integers(1, 200, N).astype(float)
    m4 = rng.uniform(1.0, 20.0, N)
    lines = [printed_eq_A_1(n[i], m4[i]) for i in range(N)]
    line_gap = max(abs(a - b) for a, b in lines)
    ev = agreement("Eq. A.1", np.asarray(cfn.var_z2(n, m4)), np.array([b for _, b in lines]),
                   instances=N, atol=1e-15, rtol=1e-12)
    return Evidence(**{**ev.to_dict(), "passed": ev.passed and line_gap <= 1e-12,
                       "summary": ev.summary + f"; the two printed lines agree within "
                       f"{line_gap:.1e}"})


@check("eq-A.1")
def variance_formula_monte_carlo(profile: Profile) -> Evidence:
    rows = _mc_moments(profile, "moments")
    dev = [abs(r["var"] - r["var_formula"]) / max(r["var_se"], 1e-12) for r in rows
           if r["var_formula"] > 0]
    exact_zero = [r["var"] for r in rows if r["var_formula"] == 0]
    passed = max(dev) <= Z and all(v <= 1e-24 for v in exact_zero)
    return Evidence(
        kind="monte-carlo",
        passed=passed,
        summary=f"sample Var[z_n^2] within {max(dev):.2f} standard errors of Eq. A.1 (limit {Z})"
        f" over {len(dev)} (law, n) cells; the coin at n = 1 has sample variance exactly 0",
        instances=len(rows) * max(2000, profile.samples),
        worst_ratio=max(dev) / Z,
        details={"rows": [{k: r[k] for k in ("law", "n", "var", "var_se", "var_formula")}
                          for r in rows]},
    )


@check("sec-A.1.3")
def coin_flip_minimises_variance_symbolic(profile: Profile) -> Evidence:
    n, m4 = sp.symbols("n m4", positive=True)
    var = m4 / n**3 + 2 / n**2 - 3 / n**3
    slope = sp.diff(var, m4)
    coin = sp.simplify(var.subs(m4, 1) - (2 / n**2 - 2 / n**3))
    # two-point laws: E[X^4] = (1 - 3p + 3p^2)/(p(1-p)), minimised only at p = 1/2, value 1
    p = sp.symbols("p", positive=True)
    m4p = (1 - 3 * p + 3 * p**2) / (p * (1 - p))
    crit = sp.solve(sp.diff(m4p, p), p)
    gap = sp.factor(sp.simplify(m4p - 1))
    # E[(X^2 - 1)^2] = E[X^4] - 2 E[X^2] + 1 = m4 - 1 >= 0
    return Evidence(
        kind="symbolic",
        passed=slope == 1 / n**3 and coin == 0 and crit == [sp.Rational(1, 2)]
        and sp.simplify(gap - (2 * p - 1) ** 2 / (p * (1 - p))) == 0,
        summary="dVar/dE[X^4] = 1/n^3 > 0; coin: Var = 2/n^2 - 2/n^3 (residual 0); two-point "
        f"laws: E[X^4] - 1 = {gap} >= 0, zero only at p = 1/2",
        residual=str(coin),
    )


@check("sec-A.1.3")
def coin_flip_minimises_variance_search(profile: Profile) -> Evidence:
    """Random discrete zero-mean unit-variance laws: E[X^4] >= 1, approaching 1 only near +-1."""
    rng = np.random.default_rng(profile.rng_seed("sec-A.1.3", "laws"))
    worst, arg = np.inf, None
    for _ in range(profile.instances * 10):
        k = int(rng.integers(2, 7))
        w = rng.dirichlet(np.full(k, rng.choice([0.2, 1.0, 5.0])))
        a = rng.standard_normal(k)
        a = (a - w @ a) / np.sqrt(w @ (a - w @ a) ** 2)
        m4 = float(w @ a**4)
        if m4 < worst:
            worst, arg = m4, (a, w)
    dist_to_coin = float(np.abs(np.abs(arg[0]) - 1).max())
    rows = _mc_moments(profile, "moments")
    ordering = all(
        min((r for r in rows if r["n"] == n), key=lambda r: r["var"])["law"] == "coin flip"
        for n in NS[:3]
    )
    return Evidence(
        kind="property",
        passed=worst >= 1 - 1e-12 and ordering,
        summary=f"min E[X^4] = {worst:.4f} >= 1 over {profile.instances * 10} random discrete "
        f"laws (its atoms are within {dist_to_coin:.2f} of +-1); the coin has the least sample "
        f"Var[z_n^2] for n in {NS[:3]} (at n = 10 the gaps are below the Monte Carlo noise)",
        instances=profile.instances * 10,
        details={"min_m4": worst, "coin_smallest_sample_variance": ordering},
    )


@check("sec-A.1.3-argument")
def printed_argument_steps(profile: Profile) -> Evidence:
    """Each line of A.1.3 in sympy: the knob, the coin's moment and variance, the n = 1 step
    (printed with 'positive', valid as 'non-negative' via Eq. A.1 for a general X), the end."""
    n, m4 = sp.symbols("n m4", positive=True)
    var = m4 / n**3 + 2 / n**2 - 3 / n**3  # Eq. A.1
    knob = sp.diff(var, m4)  # (1) the only law-dependent term, increasing
    coin_m4 = sp.Rational(1, 2) * 1**4 + sp.Rational(1, 2) * (-1) ** 4  # (2) E[C^4]
    coin_var = sp.simplify(var.subs(m4, coin_m4) - (2 / n**2 - 2 / n**3))  # (3)
    coin_var_1 = (2 / n**2 - 2 / n**3).subs(n, 1)  # (4) Var[z_1^2] = 0 for the coin
    # (4') the coin's z_1^2 = x^2 takes the value 1 on both atoms: exactly zero variance
    atoms = [sp.Integer(-1), sp.Integer(1)]
    z1 = [a**2 for a in atoms]
    coin_var_exact = sum(sp.Rational(1, 2) * (z - sum(sp.Rational(1, 2) * y for y in z1)) ** 2
                         for z in z1)
    positive_refuted = not (coin_var_exact > 0)  # (5, printed) 'variance is always positive'
    # (5, corrected) for a general X: Eq. A.1 at n = 1 is E[X^4] - 1 = E[(X^2 - 1)^2]
    at_one = sp.simplify(var.subs(n, 1) - (m4 - 1))
    x = sp.Symbol("x")
    moment = {0: 1, 1: 0, 2: 1, 4: m4}  # E[X^k] of a zero-mean unit-variance law
    e_sq = sum(sp.Integer(c) * moment[k] for (k,), c in sp.Poly((x**2 - 1) ** 2, x).terms())
    var_x2 = sp.simplify(e_sq - (m4 - 1))  # Var[X^2] = E[(X^2 - 1)^2], expanded
    # (6) with m4 >= 1 and slope 1/n^3 > 0, min over laws is at m4 = 1, the coin, for all n
    least = sp.simplify(var - var.subs(m4, 1) - (m4 - 1) / n**3)
    passed = (knob == 1 / n**3 and coin_m4 == 1 and coin_var == 0 and coin_var_1 == 0
              and coin_var_exact == 0 and positive_refuted and at_one == 0 and var_x2 == 0
              and least == 0)
    return Evidence(
        kind="proof-step",
        passed=passed,
        summary=f"dVar/dE[X^4] = {knob}; E[C^4] = {coin_m4}; coin Var[z_n^2] - (2/n^2 - 2/n^3) "
        f"= {coin_var}; coin Var[z_1^2] = {coin_var_exact} (so 'always positive' is false); "
        f"Eq. A.1 at n = 1 minus (E[X^4] - 1) = {at_one} and E[(X^2-1)^2] - (E[X^4] - 1) = "
        f"{var_x2}: the valid step is Var[z_1^2] = E[X^4] - 1 >= 0; Var - Var_coin - (E[X^4] - 1)"
        f"/n^3 = {least}",
        residual=str([coin_var, at_one, var_x2, least]),
        counterexample={"law": "fair coin on {-1, 1}", "Var[z_1^2]": str(coin_var_exact),
                        "printed": "variance must always be positive"},
    )


@check("sec-A.1.3-argument")
def n_one_identity_on_random_laws(profile: Profile) -> Evidence:
    """Random discrete zero-mean unit-variance laws: the exact Var[X^2] (from the atoms) equals
    E[X^4] - 1 and Eq. A.1 at n = 1, and is >= 0; zero only for the coin."""
    rng = np.random.default_rng(profile.rng_seed("sec-A.1.3-argument", "laws"))
    N = profile.instances * 5
    err, least = 0.0, np.inf
    for _ in range(N):
        k = int(rng.integers(2, 7))
        w = rng.dirichlet(np.ones(k))
        a = rng.standard_normal(k)
        a = (a - w @ a) / np.sqrt(w @ (a - w @ a) ** 2)
        m4 = float(w @ a**4)
        var_x2 = float(w @ (a**2 - w @ a**2) ** 2)
        err = max(err, abs(var_x2 - (m4 - 1)), abs(var_x2 - float(cfn.var_z2(1, m4))))
        least = min(least, var_x2)
    coin = np.array([-1.0, 1.0])
    coin_var = float(np.mean((coin**2 - np.mean(coin**2)) ** 2))
    return Evidence(
        kind="property",
        passed=err <= 1e-9 and least >= 0 and coin_var == 0.0,
        summary=f"{N} random discrete laws: exact Var[X^2] = E[X^4] - 1 = Eq. A.1 at n = 1 "
        f"(max error {err:.1e}), least value {least:.4f} >= 0; the coin's is {coin_var}",
        instances=N,
    )


@check("sec-A.1.4")
def d_coin_averaging(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("sec-A.1.4", "mc"))
    N = max(2000, profile.samples)
    rows, dev = [], []
    for name in ("coin flip", "gaussian"):
        sample, m4 = cfn.ZERO_MEAN_UNIT_VARIANCE[name]
        for n, d in ((2, 4), (5, 16), (3, 64)):
            est = reduce_rows(sample, rng, (N, n, d), cfn.inverse_count_estimate)
            mean, var = est.mean(), est.var()
            d_ = est - mean
            var_se = np.sqrt(max((d_**4).mean() - var**2, 0.0) / N)
            target = cfn.var_z2(n, m4) / d
            dev += [abs(mean - 1 / n) / (est.std() / np.sqrt(N)), abs(var - target) / var_se]
            rows.append({"law": name, "n": n, "d": d, "mean": float(mean), "var": float(var),
                         "var_formula_over_d": float(target)})
    d, v = sp.symbols("d v", positive=True)
    residual = sp.simplify(d * v / d**2 - v / d)
    return Evidence(
        kind="monte-carlo",
        passed=max(dev) <= Z and residual == 0,
        summary=f"mean of ||z||^2/d within {Z} s.e. of 1/n and its variance within {Z} s.e. of "
        f"Var[z_n^2]/d (worst {max(dev):.2f} s.e.) for 6 (law, n, d); d Var/d^2 = Var/d",
        instances=6 * N,
        worst_ratio=max(dev) / Z,
        residual=str(residual),
        details={"rows": rows},
    )
