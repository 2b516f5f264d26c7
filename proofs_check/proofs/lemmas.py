r"""The named lemmas of the proof chains: vector facts, each stated once.

A proof step never reasons about vectors directly; where the printed proof uses a fact about
vectors, matrices or series (Hölder's inequality, the overlap identity of Eq. 4.8, a geometric
series), the step takes an *instance* of a lemma here as a hypothesis, over the scalar
variables that stand for the norms and inner products involved. Each :class:`Lemma` has

* its statement, in words, and where it comes from (a textbook fact or a thesis equation);
* ``sample(rng)``: one random instance of the **vector** statement, evaluated in floating
  point; ``tests/test_proof_lemmas.py`` runs it on many seeded instances (property tests);
* where one exists, a **core**: the scalar fact the vector statement reduces to, entry by
  entry or term by term, as steps discharged by z3 or sympy (:func:`lemma_proof`), exported
  with the other certificates under ``lemmas/``.

The instance constructors (``holder(...)``, ``overlap_identity(...)``, ...) return the
:class:`~proofs_check.proofs.core.Hyp` a step asserts. Only lemmas listed in :data:`LEMMAS`
can be cited; :class:`~proofs_check.proofs.core.Step` refuses any other name.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp
import z3

from .core import Hyp, Proof, Step, SympyStep, domain, premise

__all__ = ["Lemma", "LEMMAS", "lemma_proof"]

_TOL = 1e-12


@dataclass(frozen=True)
class Lemma:
    """A named vector fact.

    Attributes
    ----------
    name : str
    statement : str
        The fact, in words.
    source : str
        Where it comes from.
    sample : callable
        ``sample(rng) -> bool``: draws one instance of the vector statement and evaluates it.
    """

    name: str
    statement: str
    source: str
    sample: Callable[[np.random.Generator], bool]


def _vec(rng: np.random.Generator, n: int | None = None, signed: bool = True) -> np.ndarray:
    n = int(rng.integers(1, 8)) if n is None else n
    x = rng.normal(size=n) * rng.choice([1e-3, 1.0, 10.0])
    return x if signed else np.abs(x)


def _prob(rng: np.random.Generator, n: int) -> np.ndarray:
    p = rng.dirichlet(np.full(n, float(rng.choice([0.2, 1.0, 5.0]))))
    if rng.random() < 0.3:  # exact zeros and a point mass
        p[rng.random(n) < 0.4] = 0.0
        p[int(rng.integers(n))] += 1e-3
        p /= p.sum()
    return p


def _stochastic(rng: np.random.Generator, n: int) -> np.ndarray:
    return np.stack([_prob(rng, n) for _ in range(n)])


# --- samples of the vector statements ------------------------------------------------------


def _s_holder(rng):
    x, y = _vec(rng), None
    y = _vec(rng, len(x))
    return abs(x @ y) <= np.abs(x).sum() * np.abs(y).max() * (1 + _TOL) + 1e-300


def _s_inner_bilinear(rng):
    n = int(rng.integers(1, 8))
    x, y, z = _vec(rng, n), _vec(rng, n), _vec(rng, n)
    ok1 = np.isclose((x - y) @ z, x @ z - y @ z, rtol=1e-12, atol=1e-12 * (1 + abs(x @ z)))
    ok2 = np.isclose(x @ (y - z), x @ y - x @ z, rtol=1e-12, atol=1e-12 * (1 + abs(x @ y)))
    return bool(ok1 and ok2)


def _s_inner_sign(rng):
    n = int(rng.integers(1, 8))
    x, y = _vec(rng, n, signed=False), _vec(rng, n, signed=False)
    return x @ y >= 0 and (-x) @ y <= 0


def _s_stochastic_mass(rng):
    n = int(rng.integers(1, 7))
    P, Q = _stochastic(rng, n), _stochastic(rng, n)
    t = int(rng.integers(0, 6))
    M = np.linalg.matrix_power(P, t) @ Q
    return bool(np.all(M >= 0) and np.allclose(M.sum(1), 1.0, atol=1e-12))


def _s_overlap_split(rng):
    n = int(rng.integers(1, 8))
    p = _vec(rng, n, signed=False)
    q = p * rng.uniform(0, 1, n)
    return bool(np.isclose(np.abs(p - q).sum(), p.sum() - q.sum(), rtol=1e-12, atol=1e-12))


def _s_overlap_identity(rng):
    n = int(rng.integers(1, 8))
    p, ph = _vec(rng, n, signed=False), _vec(rng, n, signed=False)
    lhs = np.minimum(p, ph).sum()
    rhs = (p.sum() + ph.sum() - np.abs(p - ph).sum()) / 2
    return bool(np.isclose(lhs, rhs, rtol=1e-12, atol=1e-12 * (1 + p.sum() + ph.sum())))


def _s_series_monotone(rng):
    n = int(rng.integers(1, 50))
    a = _vec(rng, n)
    b = a + _vec(rng, n, signed=False)
    return a.sum() <= b.sum() + 1e-9 * (1 + np.abs(b).sum())


def _s_series_linear(rng):
    n = int(rng.integers(1, 50))
    a, b, c = _vec(rng, n), _vec(rng, n), float(rng.normal())
    return bool(np.isclose((c * a + b).sum(), c * a.sum() + b.sum(), rtol=1e-9,
                           atol=1e-9 * (1 + np.abs(a).sum() + np.abs(b).sum())))


def _s_geometric_series(rng):
    x = float(rng.uniform(0, 0.99))
    t = np.arange(0, 20_000)
    return bool(np.isclose((x ** t).sum(), 1 / (1 - x), rtol=1e-9))


def _s_geometric_finite(rng):
    x, H = float(rng.uniform(0, 1.5)), int(rng.integers(1, 40))
    lhs = (x ** np.arange(H)).sum()
    rhs = H if x == 1 else (1 - x**H) / (1 - x)
    return bool(np.isclose(lhs, rhs, rtol=1e-9))


def _s_power_range(rng):
    x, t = float(rng.uniform(0, 1)), int(rng.integers(0, 60))
    y = float(rng.uniform(0, 1))
    return (0 <= x**t <= 1 and np.isclose(x ** (t + 1), x * x**t, rtol=1e-12, atol=1e-300)
            and np.isclose((x * y) ** t, x**t * y**t, rtol=1e-12, atol=1e-300))


def _s_bellman(rng):
    n = int(rng.integers(1, 6))
    P, R, g = _stochastic(rng, n), rng.uniform(0, 1, n), float(rng.uniform(0, 0.95))
    v = np.linalg.solve(np.eye(n) - g * P, R)
    T = int(np.ceil(np.log(1e-14) / np.log(max(g, 1e-3)))) + 1 if g > 0 else 1
    series = sum(g**t * np.linalg.matrix_power(P, t) @ R for t in range(T))
    return bool(np.allclose(v, R + g * P @ v, atol=1e-10) and np.allclose(v, series, atol=1e-9))


def _s_value_range(rng):
    n, r = int(rng.integers(1, 6)), float(rng.uniform(0.1, 5))
    P, g = _stochastic(rng, n), float(rng.uniform(0, 0.95))
    R = rng.uniform(0, r, n)
    v = np.linalg.solve(np.eye(n) - g * P, R)
    return bool(np.all(v >= -1e-12) and np.all(v <= r / (1 - g) * (1 + 1e-12)))


def _s_sup_norm(rng):
    x = _vec(rng)
    c = np.abs(x).max()
    return bool(np.all(np.abs(x) <= np.abs(x).max()) and np.abs(x).max() <= c)


def _s_chapman_kolmogorov(rng):
    n, t = int(rng.integers(1, 6)), int(rng.integers(0, 6))
    P = _stochastic(rng, n)
    Pt = np.linalg.matrix_power(P, t)
    return bool(np.allclose(np.linalg.matrix_power(P, t + 1), Pt @ P, atol=1e-12))


def _s_min_of_sums(rng):
    n = int(rng.integers(1, 8))
    x, y = _vec(rng, n), _vec(rng, n)
    return min(x.sum(), y.sum()) >= np.minimum(x, y).sum() - 1e-12 * (1 + np.abs(x).sum())


def _s_weighted_mean(rng):
    n = int(rng.integers(1, 8))
    w, o = _vec(rng, n, signed=False), _vec(rng, n)
    tot = w @ o
    tol = 1e-12 * (1 + np.abs(w).sum() * np.abs(o).max())
    return w.sum() * o.min() - tol <= tot <= w.sum() * o.max() + tol


def _s_optimal_policy(rng):
    import itertools

    S, A, g = int(rng.integers(1, 4)), int(rng.integers(1, 3)), float(rng.uniform(0, 0.9))
    P = np.stack([_stochastic(rng, S) for _ in range(A)], axis=1)
    R = rng.uniform(0, 1, (S, A))
    idx = np.arange(S)
    vals = [np.linalg.solve(np.eye(S) - g * P[idx, list(p)], R[idx, list(p)])
            for p in itertools.product(range(A), repeat=S)]
    best = np.max(vals, axis=0)  # the optimal value dominates every policy in every state
    return any(np.allclose(v, best, atol=1e-10) for v in vals)


def _s_abs_sum(rng):
    a = _vec(rng)
    return abs(a.sum()) <= np.abs(a).sum() * (1 + _TOL)


def _s_sum_of_bounded(rng):
    n, c = int(rng.integers(0, 9)), float(rng.uniform(0, 2))
    a = rng.uniform(-1, c, n)
    return a.sum() <= n * c + 1e-12


def _s_bellman_unique(rng):
    n, g = int(rng.integers(1, 6)), float(rng.uniform(0, 0.95))
    P = _stochastic(rng, n) * rng.uniform(0, 1, (n, 1)) * g  # row sums <= gamma < 1
    R = rng.normal(size=n)
    v = np.linalg.solve(np.eye(n) - P, R)
    w = np.zeros(n)
    for _ in range(2000):
        w = R + P @ w
    return bool(np.allclose(v, w, atol=1e-8 * (1 + np.abs(v).max())))


def _s_induction(rng):
    q, t = float(rng.uniform(0, 1)), int(rng.integers(0, 40))
    m = 1.0
    for _ in range(t):  # any sequence with m_{k+1} >= q m_k and m_0 = 1 stays above q^k
        m = m * q + float(rng.uniform(0, 1e-3))
    return m >= q**t * (1 - 1e-12)


def _s_symmetric_premises(rng):
    n = int(rng.integers(2, 5))
    P, Ph = _stochastic(rng, n), _stochastic(rng, n)
    R, Rh = rng.uniform(0, 1, n), rng.uniform(0, 1, n)
    return (np.abs(P - Ph).sum(1).max() == np.abs(Ph - P).sum(1).max()
            and np.abs(R - Rh).max() == np.abs(Rh - R).max())


def _s_reward_scaling(rng):
    n, g, c = int(rng.integers(1, 6)), float(rng.uniform(0, 0.95)), float(rng.uniform(0.1, 9))
    P, R = _stochastic(rng, n), rng.uniform(0, 1, n)
    v = np.linalg.solve(np.eye(n) - g * P, R)
    return bool(np.allclose(np.linalg.solve(np.eye(n) - g * P, c * R), c * v, rtol=1e-10))


def _s_tangent_minimal(rng):
    g = float(rng.uniform(0.05, 0.95))
    a, b = rng.uniform(0.1, 1, 2)

    def f(er, et):  # Eq. 4.11
        return 1 / (1 - g) - (1 - er) / (1 - g * (1 - et / 2))

    c = np.array([1 / (1 - g), g / (2 * (1 - g) ** 2)])  # its tangent plane (Eq. 4.4)
    l_r, l_t = c * (1 - float(rng.uniform(1e-3, 0.5)) * (np.arange(2) == rng.integers(2)))
    # a linear function below the tangent in one coefficient is not an upper bound near 0
    return any(f(k * a, k * b) > k * (l_r * a + l_t * b) for k in (1e-2, 1e-3, 1e-4, 1e-5))


def _s_row_operator_norm(rng):
    n = int(rng.integers(1, 6))
    y, A = _vec(rng, n), rng.normal(size=(n, n))
    return np.abs(y @ A).sum() <= np.abs(y).sum() * np.abs(A).sum(1).max() * (1 + _TOL)


_L = [
    Lemma("holder", "|<x, y>| <= ||x||_1 ||y||_inf for real vectors x, y (Hölder's inequality "
          "with the exponents 1 and infinity); norms are non-negative.", "Hölder (Rudin 1987), "
          "used in Sec. 4.1.3, 4.2, B.1-B.3", _s_holder),
    Lemma("inner_bilinear", "<x - y, z> = <x, z> - <y, z> and <x, y - z> = <x, y> - <x, z>.",
          "linearity of the inner product", _s_inner_bilinear),
    Lemma("inner_sign", "If x >= 0 and y >= 0 entrywise then <x, y> >= 0 (and <-x, y> <= 0).",
          "sign of an inner product", _s_inner_sign),
    Lemma("stochastic_mass", "Every row of a stochastic matrix, of its powers and of products "
          "of stochastic matrices is non-negative with L1 norm 1.", "definition of P^pi "
          "(Eq. 4.1)", _s_stochastic_mass),
    Lemma("overlap_split", "If 0 <= q <= p entrywise then ||p - q||_1 = ||p||_1 - ||q||_1.",
          "Eq. 4.7", _s_overlap_split),
    Lemma("overlap_identity", "For non-negative p, p_hat: ||min(p, p_hat)||_1 = (||p||_1 + "
          "||p_hat||_1 - ||p - p_hat||_1) / 2; for probability vectors, 1 - ||p - p_hat||_1/2.",
          "Eq. 4.8 (entrywise: min(a, b) = (a + b - |a - b|)/2)", _s_overlap_identity),
    Lemma("series_monotone", "If a_t <= b_t for every t then sum_t a_t <= sum_t b_t (finite "
          "sums; series that converge).", "monotonicity of sums", _s_series_monotone),
    Lemma("series_linear", "sum_t (c a_t + b_t) = c sum_t a_t + sum_t b_t (finite sums; "
          "convergent series); equal terms have equal sums.", "linearity of sums",
          _s_series_linear),
    Lemma("geometric_series", "For 0 <= x < 1, sum_{t >= 0} x^t = 1/(1 - x).",
          "geometric series (sympy: summation)", _s_geometric_series),
    Lemma("geometric_finite", "sum_{t < H} x^t = (1 - x^H)/(1 - x) for x != 1, and H for "
          "x = 1.", "finite geometric sum (sympy: summation)", _s_geometric_finite),
    Lemma("power_range", "For 0 <= x <= 1 and integers t >= 0: 0 <= x^t <= 1, x^(t+1) = "
          "x x^t and (x y)^t = x^t y^t.", "powers (induction on t)", _s_power_range),
    Lemma("bellman", "V^pi = sum_t gamma^t (P^pi)^t R^pi = R^pi + gamma P^pi V^pi, and the "
          "same for M_hat (Eq. 4.5); so V_s = R_s + gamma <P_s, V>.", "Eq. 4.5",
          _s_bellman),
    Lemma("value_range", "If every reward lies in [0, r] then every value lies in "
          "[0, r/(1 - gamma)] (the Bellman operator is monotone and the geometric series sums); "
          "over H undiscounted steps V_h lies in [0, (H - h) r].", "monotonicity of the Bellman "
          "operator", _s_value_range),
    Lemma("sup_norm", "|x_s| <= ||x||_inf for every s, and if |x_s| <= c for every s then "
          "||x||_inf <= c.", "definition of the sup norm", _s_sup_norm),
    Lemma("chapman_kolmogorov", "(P^pi)^(t+1)_{s0, s'} = sum_s (P^pi)^t_{s0, s} P^pi_{s, s'}.",
          "matrix powers", _s_chapman_kolmogorov),
    Lemma("min_of_sums", "min(sum_i x_i, sum_i y_i) >= sum_i min(x_i, y_i).",
          "Sec. 4.1.2, third line of the chain (entrywise core: min(a+A, b+B) >= min(a, b) + "
          "min(A, B))", _s_min_of_sums),
    Lemma("weighted_mean", "For weights w >= 0: (sum_s w_s) min_s o_s <= sum_s w_s o_s <= "
          "(sum_s w_s) max_s o_s.", "a weighted sum lies between its extreme values",
          _s_weighted_mean),
    Lemma("optimal_policy", "A finite MDP has a policy pi* with V^{pi*}_s >= V^pi_s for every "
          "policy pi and state s.", "Sec. 4.1.5 (Howard 1960; Puterman 1994)",
          _s_optimal_policy),
    Lemma("abs_sum", "|sum_i a_i| <= sum_i |a_i| (the triangle inequality).",
          "triangle inequality", _s_abs_sum),
    Lemma("sum_of_bounded", "A sum of n terms each at most c is at most n c.",
          "counting", _s_sum_of_bounded),
    Lemma("bellman_unique", "If every row of a non-negative matrix P sums to at most gamma < 1, "
          "V = R + P V has exactly one solution, the value (Banach's fixed-point theorem).",
          "contraction of the Bellman operator", _s_bellman_unique),
    Lemma("induction", "If a statement holds at t = 0 and its holding at t implies it at "
          "t + 1, it holds for every integer t >= 0.", "induction on t", _s_induction),
    Lemma("symmetric_premises", "Eq. 4.2-4.3 and the reward (or value) ranges are symmetric in "
          "M and M_hat, so a bound proved for V - V_hat >= 0 applies to V_hat - V >= 0 with the "
          "roles swapped.", "Sec. 4.1.3, first sentence of the proof", _s_symmetric_premises),
    Lemma("reward_scaling", "Dividing every reward of both models by r > 0 divides every "
          "value, value gap and the reward error eps_R by r and leaves eps_T unchanged, so a "
          "bound f(gamma, eps_T, eps_R) for rewards in [0, 1] gives r f(gamma, eps_T, eps_R/r) "
          "for rewards in [0, r].", "linearity of the value in the reward", _s_reward_scaling),
    Lemma("tangent_minimal", "If f has f(0) = 0 and first-order expansion c . x at 0 along a "
          "cone of directions, every linear l . x with f(x) <= l . x near 0 in that cone has "
          "l . d >= c . d for each direction d of the cone (divide by k and let k -> 0).",
          "first-order calculus", _s_tangent_minimal),
    Lemma("row_operator_norm", "||y A||_1 <= ||y||_1 max_s ||A_s||_1 (the induced norm of a "
          "row-vector map is the largest row L1 norm, ||A^T||_1).", "Sec. 4.1.2, L1 "
          "recursion", _s_row_operator_norm),
]

#: Every lemma, by name.
LEMMAS: dict[str, Lemma] = {lem.name: lem for lem in _L}


# --------------------------------------------------------------------------------------------
# Instances (the hypotheses a step asserts)
# --------------------------------------------------------------------------------------------


def _hyp(name: str, expr: z3.BoolRef, note: str = "") -> Hyp:
    return Hyp(expr, "lemma", name, note)


def holder(ip, n1, ninf, note: str = ""):
    """``|ip| <= n1 * ninf`` with ``n1, ninf >= 0`` (ip = <x, y>, n1 = ||x||_1, ninf =
    ||y||_inf)."""
    return _hyp("holder", z3.And(ip <= n1 * ninf, -ip <= n1 * ninf, n1 >= 0, ninf >= 0), note)


def inner_bilinear(lhs, a, b, note: str = ""):
    """``lhs = a - b`` (lhs = <x - y, z>, a = <x, z>, b = <y, z>)."""
    return _hyp("inner_bilinear", lhs == a - b, note)


def inner_sign(ip, sign: int, note: str = ""):
    """``ip >= 0`` (``sign=1``) or ``ip <= 0`` (``sign=-1``)."""
    return _hyp("inner_sign", ip >= 0 if sign > 0 else ip <= 0, note)


def stochastic_mass(n, note: str = ""):
    return _hyp("stochastic_mass", n == 1, note)


def overlap_split(n_diff, n_p, n_q, note: str = ""):
    """``||p - q||_1 = ||p||_1 - ||q||_1`` for ``0 <= q <= p``."""
    return _hyp("overlap_split", z3.And(n_diff == n_p - n_q, n_q >= 0, n_diff >= 0), note)


def overlap_identity(n_over, n_p, n_ph, n_diff, note: str = ""):
    """``||min(p, p_hat)||_1 = (||p||_1 + ||p_hat||_1 - ||p - p_hat||_1)/2``."""
    return _hyp("overlap_identity", z3.And(2 * n_over == n_p + n_ph - n_diff, n_over >= 0,
                                           n_diff >= 0), note)


def geometric_series(total, x, note: str = ""):
    """``total = 1/(1-x)`` for ``0 <= x < 1``."""
    return _hyp("geometric_series", z3.Implies(z3.And(x >= 0, x < 1), total * (1 - x) == 1), note)


def geometric_finite(total, x, x_h, H, note: str = ""):
    """``total = (1 - x^H)/(1 - x)`` (x != 1) and ``total = H`` (x = 1); ``x_h`` is ``x^H``."""
    return _hyp("geometric_finite", z3.And(z3.Implies(x != 1, total * (1 - x) == 1 - x_h),
                                           z3.Implies(x == 1, total == H)), note)


def power_range(x, x_t, note: str = ""):
    """``0 <= x^t <= 1`` for ``0 <= x <= 1``."""
    return _hyp("power_range", z3.Implies(z3.And(x >= 0, x <= 1), z3.And(x_t >= 0, x_t <= 1)),
                note)


def bellman(v, r, pv, gamma, note: str = ""):
    """``v = r + gamma * pv`` (v = V_s, r = R_s, pv = <P_s, V>)."""
    return _hyp("bellman", v == r + gamma * pv, note)


def value_range(v, lo, hi, note: str = ""):
    return _hyp("value_range", z3.And(v >= lo, v <= hi), note)


def sup_norm(x, norm, note: str = ""):
    """``|x| <= norm`` (x one entry, norm the sup norm)."""
    return _hyp("sup_norm", z3.And(x <= norm, -x <= norm), note)


def sup_of_bound(norm, c, note: str = ""):
    """Every entry bounded by ``c`` gives ``norm <= c``."""
    return _hyp("sup_norm", norm <= c, note)


def weighted_mean_low(total, weight, low, note: str = ""):
    return _hyp("weighted_mean", total >= weight * low, note)


def lemma_hyp(name: str, expr: z3.BoolRef, note: str = ""):
    """An instance of lemma ``name`` written out by the caller."""
    if name not in LEMMAS:
        raise ValueError(f"unknown lemma {name!r}")
    return _hyp(name, expr, note)


# --------------------------------------------------------------------------------------------
# The scalar cores, discharged like any proof (exported under ``lemmas/``)
# --------------------------------------------------------------------------------------------


@cache
def lemma_proof():
    """The scalar cores of the lemmas that have one, as one proof named ``lemmas``."""
    a, b, A, B, x, y, c = z3.Reals("a b A B x y c")
    m = z3.Real("m")

    def zmin(u, v):
        return z3.If(u <= v, u, v)

    def zabs(u):
        return z3.If(u >= 0, u, -u)

    steps = [
        Step("holder-core", "Hölder, one entry: |x y| <= |x| c when |y| <= c (summing over "
             "entries gives the lemma, by series_monotone)",
             (premise(zabs(y) <= c, "entry bound", "|y_i| <= ||y||_inf = c"),),
             zabs(x * y) <= zabs(x) * c),
        Step("overlap-identity-core", "Eq. 4.8 entrywise: min(a, b) = (a + b - |a - b|)/2",
             (), zmin(a, b) == (a + b - zabs(a - b)) / 2),
        Step("overlap-split-core", "Eq. 4.7 entrywise: |p_i - q_i| = p_i - q_i when 0 <= q_i <= "
             "p_i", (premise(z3.And(0 <= b, b <= a), "0 <= q <= p"),), zabs(a - b) == a - b),
        Step("min-of-sums-core", "min(a + A, b + B) >= min(a, b) + min(A, B) (induction on the "
             "number of terms gives min_of_sums)", (),
             zmin(a + A, b + B) >= zmin(a, b) + zmin(A, B)),
        Step("weighted-mean-core", "one term: w o >= w m when w >= 0 and o >= m",
             (premise(a >= 0, "weight"), premise(x >= m, "o_s >= min_s o_s")), a * x >= a * m),
        Step("abs-sum-core", "|a + b| <= |a| + |b| (induction gives abs_sum)", (),
             zabs(a + b) <= zabs(a) + zabs(b)),
        Step("power-range-step", "induction step of power_range: 0 <= x^t <= 1 and 0 <= x <= 1 "
             "give 0 <= x x^t <= 1",
             (domain(z3.And(x >= 0, x <= 1), "0 <= x <= 1"),
              premise(z3.And(y >= 0, y <= 1), "induction hypothesis", "y = x^t in [0, 1]")),
             z3.And(x * y >= 0, x * y <= 1)),
        Step("value-range-step", "value_range, one Bellman step: if every entry of V lies in "
             "[0, r/(1-gamma)] and R_s in [0, r], then R_s + gamma <P_s, V> does too (the "
             "operator maps the interval into itself; its fixed point is the value)",
             (domain(z3.And(c >= 0, c < 1), "0 <= gamma < 1"), domain(m > 0, "r > 0"),
              premise(z3.And(a >= 0, a <= m), "reward", "R_s in [0, r]"),
              premise(z3.And(b >= 0, b <= m / (1 - c)), "weighted mean of V",
                      "<P_s, V> in [0, r/(1-gamma)] (P_s a probability vector)")),
             z3.And(a + c * b >= 0, a + c * b <= m / (1 - c))),
    ]
    t, xs = sp.symbols("t", integer=True, nonnegative=True), sp.symbols("x", nonnegative=True)
    H = sp.symbols("H", integer=True, positive=True)
    steps += [
        SympyStep("geometric-series", "sum_{t>=0} x^t = 1/(1-x) for 0 <= x < 1 (sympy "
                  "summation, the branch x < 1)", sp.Sum(xs**t, (t, 0, sp.oo)), 1 / (1 - xs),
                  branch=0),
        SympyStep("geometric-finite", "sum_{t<H} x^t = (1 - x^H)/(1 - x) for x != 1 (sympy "
                  "summation, the branch x != 1)", sp.Sum(xs**t, (t, 0, H - 1)),
                  (1 - xs**H) / (1 - xs), branch=1),
        SympyStep("geometric-finite-at-1", "sum_{t<H} 1 = H",
                  sp.Sum(sp.Integer(1), (t, 0, H - 1)), H),
    ]
    return Proof("lemmas", "Scalar cores of the named lemmas", tuple(steps))
