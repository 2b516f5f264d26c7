r"""Certified planning by the fastest route: one entry point, :func:`solve`.

Every method returns the same certified kind of answer as :func:`tabular.value_iteration`: a
value ``v`` with ``error_bound >= ||v - V*||_inf`` and ``error_bound <= tol``, its one-step
lookahead ``q`` (exactly :func:`tabular.q_from_v` of ``v``), a greedy ``policy`` and the residual
:math:`\|T v - v\|_\infty` of ``v``. What differs is how the answer is reached:

``"vi"``
    Value iteration with the sup-norm certificate (thesis Sec. 2.1.3), delegated to
    :func:`tabular.value_iteration`. Needs about :math:`\log(\text{tol}(1-\gamma)) / \log\gamma`
    backups: 1,800 at ``gamma = 0.99``, ``tol = 1e-6``.
``"vi-bounds"``
    Value iteration with MacQueen's bounds (MacQueen 1966; Porteus 1971; Puterman 1994,
    Sec. 6.6): after each backup the midpoint of the bracket :func:`macqueen_bounds` puts
    around :math:`V^*` becomes the next iterate. The bracket's width shrinks with the *span*
    of :math:`T v - v`, which on well-mixing MDPs contracts far faster than ``gamma``: a dense
    random MDP with 1000 states is certified to ``1e-6`` at ``gamma = 0.99`` after 6 backups.
``"mpi"``
    Modified policy iteration (Puterman 1994, Sec. 6.5) with the same bounds: after each
    backup, up to :data:`MPI_SWEEPS` sweeps of the greedy policy's operator :math:`T_\pi`
    (``S^2`` multiply-adds each instead of ``S^2 A``), read straight from ``P``, stopped early
    once the policy's own MacQueen bracket is narrow enough to certify the next iterate by its
    residual, or narrower than :data:`FORCING` times the last backup's span (an inexact Newton
    step); the next iterate is the centre of that bracket. The same 1000-state model takes 2
    backups and 7 sweeps (the lookahead of the default ``v0 = 0`` is ``R``, free).
``"pi"``
    Howard's policy iteration with exact evaluation (thesis Sec. 2.1.3; Puterman 1994,
    Sec. 6.4), delegated to :func:`tabular.policy_iteration`, certified by the residual of its
    exact value; if float noise leaves that certificate above ``tol``, bounds-accelerated
    backups from its value finish the job.
``"auto"``
    ``"mpi"``, watching the measured span contraction of its sweeps: when a batch of sweeps
    ends without reaching its target and the sweeps still predicted at the measured rate
    (geometric extrapolation of the batch's spans down to the span that certifies ``tol``)
    cost more than :data:`PI_EVALUATIONS` exact evaluations (a dense LU of ``S^3 / 3``
    multiply-adds each, at :data:`LU_SPEEDUP` times the rate of a memory-bound matrix-vector
    product, plus a backup), it switches to policy iteration warm-started at the current
    greedy policy (route ``"pi"``). The route so depends on the measured contraction, the
    tolerance (the predicted sweeps grow with ``log(1 / tol)``) and the size (an evaluation
    grows as ``S^3``, a sweep as ``S^2``). On well-mixing models the sweeps reach their
    target and ``"auto"`` is ``"mpi"`` at every tolerance, including ``tol = 1e-10``: on the
    benchmark's dense models (``S = 100`` to ``3000``, ``gamma = 0.95, 0.99``) three backups
    and 8 to 20 sweeps reach rounding level, and one exact evaluation costs about as much as
    the whole solve at ``S = 100`` and several times more above (measured:
    ``numpy.linalg.solve`` of ``I - gamma P_pi`` in 45-80 us against a 60 us solve at ``S =
    100``; 10-20 ms against 2-6 ms at 1000; 0.5 s on one BLAS thread, 0.3 s on two, against
    50-75 ms at 3000). On slowly mixing models (a ring, where the span contracts at about
    ``gamma`` per sweep) it becomes ``"pi"``. The result's ``method`` says which route
    produced the answer.

Implementation. The arithmetic of a step of ``"vi-bounds"``, ``"mpi"`` and ``"auto"`` (the
extremes of ``T v - v`` with ``||v||`` and ``||T v||``, the greedy policy's rows, the batch of
sweeps with the extremes of its last increment, the lookahead) is one compiled call each when
numba is available (:mod:`tabular._kernels`), so a step costs a few microseconds of Python: at
``S = 100`` the Python round trips were half of a solve's time (137 us before, 60 us now at
``tol = 1e-10``, ``gamma = 0.99``; best of 200 calls). The iterates are the same bit for bit as
those of the numpy expressions they replace (extremes and maxima are exact; the lookahead is
the kernel :func:`tabular.q_from_v` uses): 576 solves of every bracket method on dense and ring
models, ``tol`` from 1e-6 to 1e-12, return the same values, work counts and errors as before.

Why not Gauss-Seidel. A Gauss-Seidel sweep roughly halves the number of *plain* value
iterations on dense random MDPs (its sup-norm modulus is about ``gamma**2`` per sweep there),
but it destroys what the bounds exploit: the span of its successive differences contracts at
about ``0.9``-``0.98`` per sweep instead of ``0.03`` (measured at ``S = 100, 300``, ``A = 4``,
Dirichlet(1) rows), so bounds-accelerated Jacobi backups need 6-9 backups where Gauss-Seidel
needs about 900 sweeps at ``gamma = 0.99``. It is not offered.

Floating point. As in :mod:`tabular.solvers`, certified bounds are exact-arithmetic bounds
evaluated in float64: they do not include rounding of order
``S * eps * ||v||_inf / (1 - gamma)`` (``eps`` = 2.2e-16) in the backups, nor the rounding of
the midpoint ``T v + shift`` itself (about ``eps * ||v||_inf``). They do include the row-sum
tolerance of the model: an :class:`tabular.MDP` guarantees only that every row of ``P`` sums
to 1 within :data:`tabular.PROB_ATOL`, and MacQueen's bounds rely on ``P @ 1 = 1`` (the shift
of a constant), so :func:`macqueen_bounds` and :func:`residual_bound` use the row-sum range
``[1 - PROB_ATOL, 1 + PROB_ATOL]`` rather than exactly 1 (at ``gamma = 0.99`` and rewards of
order 1, ignoring it could certify an answer ``1e-5`` away from ``V*``).

Unreachable tolerances. Every route refuses a ``tol`` that float64 cannot reach for the values
at hand, as soon as its iterates show it, with :class:`tabular.iteration.UnreachableTolerance`
(a ``ValueError`` and a ``RuntimeError``) naming ``tol`` and the achievable tolerance: the
bounded loop of ``"vi-bounds"``, ``"mpi"``, ``"auto"`` and the end of ``"pi"`` through
:class:`tabular.iteration.ResolutionWatch` (at rounding level: an iterate that repeats an
earlier one bit for bit, which proves the loop cycles above ``tol``, or, as a backstop,
``STALL_ITERATIONS`` backups without a better bound), ``"vi"`` through
:func:`tabular.iteration.iterate`'s same watch. The resolution is about ``eps ||V*||_inf / (1 -
gamma)`` (the bracket's half-width can go a little below it), so it is refused when it is met,
not guessed: a priori bounds on ``||V*||`` such as ``max|R| / (1 - gamma)`` can be orders of
magnitude too large (goal-reaching models), and a tolerance the loop reaches is never refused
(over 1,050 solves of every method, ``gamma`` from 0.9 to 0.999999 and ``tol`` from 1e-6 to
1e-14, every answer that was returned before is returned bit for bit, and the 164 failures end
40 times sooner in all). Neither is ``tol`` relaxed: a silently looser answer than requested is
the failure mode this avoids. Measured at ``gamma = 0.999999`` with the default ``tol = 1e-8``
(random dense models, ``||V*|| = 5.8e5``, resolution ``1.3e-4``), where every bracket method
ran 100,000 backups (2-40 s by size) and then failed: ``"auto"`` now stops after 3 backups at
5 states (1 ms), 23 at 50 (3 ms), 91 at 200 (20 ms) and 640 at 500 (0.6 s), naming the
achievable ``tol`` (about ``1e-4``). Plain value iteration (``"vi"``) is not stopped early
there: it needs millions of backups to reach rounding level at all, and ends at ``max_iter``
with a message that says ``tol`` is below the resolution.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from . import optimistic
from ._validation import PROB_ATOL, check_scalar_int
from .iteration import ResolutionWatch, UnreachableTolerance, not_converged
from .mdp import MDP
from .solvers import (
    TIE_RTOL,
    SolveResult,
    _check_record,
    _check_tol,
    _check_values,
    _greedy,
    _lookahead,
    policy_iteration,
    value_iteration,
)

__all__ = [
    "CertifiedResult",
    "UnreachableTolerance",
    "METHODS",
    "MPI_SWEEPS",
    "FORCING",
    "LU_SPEEDUP",
    "PI_EVALUATIONS",
    "SPAN_FLOOR",
    "solve",
    "macqueen_bounds",
    "macqueen_midpoint",
    "residual_bound",
]

_EPS = float(np.finfo(np.float64).eps)

#: Methods :func:`solve` accepts.
METHODS = ("auto", "vi", "vi-bounds", "mpi", "pi")

#: Maximum partial-evaluation sweeps of :math:`T_\pi` per improvement step (``"mpi"``,
#: ``"auto"``); the sweeps stop earlier once the policy's bracket is narrow enough.
MPI_SWEEPS = 10

#: Forcing term of the partial evaluations (``"mpi"``, ``"auto"``): a batch of sweeps stops once
#: the span of its increments is below ``FORCING`` times the span of ``T v - v`` at the last
#: backup, or below the span that certifies the answer, whichever is larger. Policy iteration is
#: Newton's method on the Bellman equation (Puterman & Brumelle 1979) and modified policy
#: iteration an inexact Newton method, whose step needs solving only to a fraction of the current
#: residual (Dembo, Eisenstat & Steihaug 1982). Measured on dense Dirichlet(1) models (S = 100 to
#: 3000, gamma = 0.95, 0.99) and on sparse and ring models: ``1e-5`` never needs an extra backup
#: and runs 25-40% fewer sweeps than evaluating every policy to the final target; ``1e-4`` saves
#: one more sweep at S = 1000 but costs an extra backup at S = 100, 300 and 3000.
FORCING = 1e-5

#: Rounding level of the partial evaluations (``"auto"``): a batch of sweeps of :math:`T_\pi`
#: whose last span is at most this many units of ``eps * ||T v||_inf`` never hands over to
#: policy iteration. Measured on dense Dirichlet(1) models at S = 1000, gamma = 0.99: the
#: spans stop contracting at 4-5 units (about 1e-13 for values of order 100) and wander there.
SPAN_FLOOR = 64.0

#: Cost model of ``"auto"``: a dense LU runs this many times more multiply-adds per second than
#: a matrix-vector product, which is bound by memory bandwidth (measured on the two-core
#: benchmark machine, one thread: ``S = 1000`` LU in 20 ms, ``S^2 A`` backup in 1.1 ms; 4.6).
LU_SPEEDUP = 4.0

#: Cost model of ``"auto"``: policy evaluations a warm-started policy iteration is expected to
#: need (Howard's method typically stops after 2-5 on the models measured).
PI_EVALUATIONS = 3


# --------------------------------------------------------------------------------------------
# Result record
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class CertifiedResult(SolveResult):
    r"""Answer of :func:`solve`: a :class:`tabular.SolveResult` plus the route and its cost.

    Attributes
    ----------
    v : (S,) ndarray
        The returned value estimate.
    q : (S, A) ndarray
        One-step lookahead of ``v``, exactly ``tabular.q_from_v(mdp, v)``.
    policy : (S,) int64 ndarray
        Greedy in ``q`` (:func:`tabular.greedy_policy`).
    iterations : int
        Iterations of the method that produced the answer: backups for ``"vi"`` and
        ``"vi-bounds"``, improvement steps (backups) for ``"mpi"``, policy evaluations for
        ``"pi"``.
    residual : float
        :math:`\|T v - v\|_\infty` of the returned ``v``.
    error_bound : float
        Certified bound on :math:`\|v - V^*\|_\infty` in exact arithmetic (see the module
        docstring for rounding), at most the requested ``tol``.
    converged : bool
        Always ``True`` for a returned result (non-convergence raises ``RuntimeError``).
    method : str
        The algorithm that produced the answer, one of ``"vi"``, ``"vi-bounds"``, ``"mpi"``,
        ``"pi"`` (``"auto"`` reports the route it took).
    requested : str
        The ``method`` argument, one of :data:`METHODS`.
    backups : int
        Bellman optimality backups (``S^2 A`` multiply-adds each), including the final
        lookahead ``q`` and the lookahead inside each policy-iteration step.
    sweeps : int
        Partial-evaluation sweeps of a policy operator :math:`T_\pi` (``S^2`` each).
    evaluations : int
        Exact policy evaluations (dense linear solves, ``S^3 / 3``).
    """

    method: str
    requested: str
    backups: int
    sweeps: int
    evaluations: int

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "method", str(self.method))
        object.__setattr__(self, "requested", str(self.requested))
        object.__setattr__(self, "backups", int(self.backups))
        object.__setattr__(self, "sweeps", int(self.sweeps))
        object.__setattr__(self, "evaluations", int(self.evaluations))


# --------------------------------------------------------------------------------------------
# Rules: the bounds (pure functions of arrays; trusted inputs)
# --------------------------------------------------------------------------------------------


def _sum_factor(gamma: float, sigma: float) -> float:
    r""":math:`\sum_{t \ge 1} (\gamma\sigma)^t = \gamma\sigma / (1 - \gamma\sigma)`, ``inf``
    when the series diverges."""
    x = gamma * sigma
    return x / (1.0 - x) if x < 1.0 else math.inf


def _offsets(
    d_min: np.ndarray, d_max: np.ndarray, gamma: float, row_sum_atol: float
) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper shifts of MacQueen's bracket, for row sums in ``1 +- row_sum_atol``."""
    c_lo = _sum_factor(gamma, 1.0 - row_sum_atol)
    c_hi = _sum_factor(gamma, 1.0 + row_sum_atol)

    def times(d: np.ndarray, c: float) -> np.ndarray:
        # The shift of a zero difference is zero even when the series diverges (0 * inf).
        return np.where(d == 0.0, 0.0, d * c) if math.isinf(c) else d * c

    with np.errstate(invalid="ignore"):
        lo = np.minimum(times(d_min, c_lo), times(d_min, c_hi))
        hi = np.maximum(times(d_max, c_lo), times(d_max, c_hi))
    return lo, hi


def _np_min(a: float, b: float) -> float:
    """``np.minimum`` of two floats, bit for bit (NaN propagates; of two equal zeros, ``b``)."""
    return a if (a < b or a != a) else b


def _np_max(a: float, b: float) -> float:
    """``np.maximum`` of two floats, bit for bit (NaN propagates; of two equal zeros, ``b``)."""
    return a if (a > b or a != a) else b


def _offsets_of(
    d_min: float, d_max: float, gamma: float, factors: tuple[float, float] | None = None
) -> tuple[float, float]:
    """:func:`_offsets` of two floats for the model's row-sum tolerance, in Python floats:
    the same numbers without numpy's per-call cost (the solver loop calls it per step).
    ``factors``: :func:`_row_sum_factors` of ``gamma``, when the caller has them."""
    c_lo, c_hi = _row_sum_factors(gamma) if factors is None else factors
    if math.isinf(c_lo) or math.isinf(c_hi):

        def times(d: float, c: float) -> float:
            return 0.0 if (d == 0.0 and math.isinf(c)) else d * c

        lo = _np_min(times(d_min, c_lo), times(d_min, c_hi))
        hi = _np_max(times(d_max, c_lo), times(d_max, c_hi))
        return lo, hi
    return _np_min(d_min * c_lo, d_min * c_hi), _np_max(d_max * c_lo, d_max * c_hi)


def _row_sum_factors(gamma: float) -> tuple[float, float]:
    """The factors ``c(sigma)`` of :func:`_offsets` at both ends ``1 -+ PROB_ATOL`` of the row
    sums."""
    return _sum_factor(gamma, 1.0 - PROB_ATOL), _sum_factor(gamma, 1.0 + PROB_ATOL)


def macqueen_bounds(
    tv: np.ndarray, v: np.ndarray, gamma: float, row_sum_atol: float = PROB_ATOL
) -> tuple[np.ndarray, np.ndarray]:
    r"""Componentwise bracket on :math:`V^*` from one backup (MacQueen 1966; Porteus 1971;
    Puterman 1994, Thm. 6.6.3).

    With :math:`d = T v - v` and :math:`c = \gamma / (1 - \gamma)`,

    .. math:: T v + c \min_s d_s \;\le\; V^* \;\le\; T v + c \max_s d_s .

    Proof sketch: :math:`V^{\pi} = T v + \sum_{t \ge 1} (\gamma P^\pi)^t d` for the greedy
    policy :math:`\pi` of ``v`` and :math:`V^* \ge V^\pi` give the left side; the right side
    follows from :math:`V^* - T v \le \gamma P^{\pi^*} (V^* - v)` iterated. Both use
    :math:`P \mathbf 1 = \mathbf 1`; when the rows only sum to :math:`\sigma \in [1 -
    \text{atol}, 1 + \text{atol}]`, :math:`c` becomes :math:`c(\sigma) = \gamma\sigma / (1 -
    \gamma\sigma)` at the end of the range that loosens each side (the smaller of ``min(d) *
    c(sigma)`` below, the larger of ``max(d) * c(sigma)`` above). The same bracket holds for a
    policy operator :math:`T_\pi` (pass ``tv = T_pi v``) around :math:`V^\pi`.

    In code: ``lower = tv + min(m * c_lo, m * c_hi)``, ``upper = tv + max(M * c_lo, M *
    c_hi)`` with ``m, M = min(tv - v), max(tv - v)``.

    Parameters
    ----------
    tv : (..., S) ndarray
        :math:`T v` (or :math:`T_\pi v`).
    v : (..., S) ndarray
        The backed-up values; leading axes are batch axes.
    gamma : float
        Discount, with ``gamma * (1 + row_sum_atol) < 1`` for a finite bracket.
    row_sum_atol : float, optional
        Tolerance of the row sums of ``P`` around 1 (default :data:`tabular.PROB_ATOL`, what
        :class:`tabular.MDP` guarantees).

    Returns
    -------
    lower, upper : (..., S) ndarray
    """
    d = tv - v
    lo, hi = _offsets(d.min(axis=-1), d.max(axis=-1), gamma, row_sum_atol)
    return tv + lo[..., None], tv + hi[..., None]


def macqueen_midpoint(
    tv: np.ndarray, v: np.ndarray, gamma: float, row_sum_atol: float = PROB_ATOL
) -> tuple[np.ndarray, np.ndarray]:
    r"""Centre of MacQueen's bracket and its certified half-width (Puterman 1994, Sec. 6.6.3).

    .. math:: \hat v = T v + \tfrac{c}{2}\big(\min_s d_s + \max_s d_s\big), \qquad
              \|\hat v - V^*\|_\infty \le \tfrac{c}{2}\,\mathrm{sp}(d)

    with :math:`\mathrm{sp}(d) = \max_s d_s - \min_s d_s` (row-sum tolerance handled as in
    :func:`macqueen_bounds`). The bracket has the same width in every state, so its centre is
    :math:`T v` shifted by a constant: :math:`\hat v` differs from value iteration's iterate
    only by a constant, and successive spans are exactly those of value iteration.

    In code: ``tv + (lo + hi) / 2`` and ``(hi - lo) / 2`` for the shifts of
    :func:`macqueen_bounds`.

    Parameters
    ----------
    tv, v : (..., S) ndarray
    gamma : float
    row_sum_atol : float, optional

    Returns
    -------
    v_hat : (..., S) ndarray
    half_width : (...) ndarray
        Certified bound on :math:`\|\hat v - V^*\|_\infty` (``inf`` if the bracket is).
    """
    d = tv - v
    lo, hi = _offsets(d.min(axis=-1), d.max(axis=-1), gamma, row_sum_atol)
    return tv + (0.5 * (lo + hi))[..., None], 0.5 * (hi - lo)


def residual_bound(
    tv: np.ndarray, v: np.ndarray, gamma: float, row_sum_atol: float = PROB_ATOL
) -> np.ndarray:
    r"""Sup-norm certificate of any ``v`` from its Bellman residual (thesis Sec. 2.1.3).

    .. math:: \|v - V^*\|_\infty \le \frac{\|T v - v\|_\infty}{1 - \gamma\sigma_{max}}

    because :math:`T` is a :math:`\gamma\sigma_{max}`-contraction in sup norm, with
    :math:`\sigma_{max} = 1 + \text{row\_sum\_atol}` the largest row sum of ``P``.

    In code: ``max|tv - v| / (1 - gamma * (1 + row_sum_atol))``.

    Parameters
    ----------
    tv, v : (..., S) ndarray
    gamma : float
    row_sum_atol : float, optional

    Returns
    -------
    (...) ndarray
        ``inf`` when ``gamma * (1 + row_sum_atol) >= 1``.
    """
    modulus = gamma * (1.0 + row_sum_atol)
    res = np.max(np.abs(tv - v), axis=-1)
    return res / (1.0 - modulus) if modulus < 1.0 else np.full_like(res, np.inf)


# --------------------------------------------------------------------------------------------
# Partial policy evaluation: sweeps of T_pi read straight from P (no S x S gather)
# --------------------------------------------------------------------------------------------


def _sweeps(
    P2: np.ndarray,
    rows: np.ndarray,
    r: np.ndarray,
    g: float,
    u: np.ndarray,
    n_max: int,
    target: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
    """``(u_prev, u_last, spans, lo, hi)`` of up to ``n_max`` sweeps of :math:`T_\\pi` from
    ``u``: the last two iterates, the span of each increment, and the extremes ``min, max`` of
    the last increment ``u_last - u_prev``."""
    spans = np.empty(n_max)
    K = optimistic._load_kernels()
    if K is not None:
        S = u.shape[0]
        # One parallel region per sweep; the batch's work decides (as a backup's work would).
        n_chunks = K.chunks(n_max * S * S, S)
        if n_chunks == 1:
            prev, cur, n, lo, hi = K.policy_sweeps(P2, rows, r, float(g),
                                                   np.ascontiguousarray(u), n_max, target,
                                                   spans)  # fmt: skip
            return prev, cur, spans[:n], float(lo), float(hi)
        prev, cur = np.array(u, dtype=np.float64), np.empty(S)
        for j in range(n_max):
            K.policy_sweep_par(P2, rows, r, float(g), prev, cur, n_chunks)
            e = cur - prev
            lo, hi = float(e.min()), float(e.max())
            spans[j] = hi - lo
            if spans[j] <= target or j + 1 == n_max:
                return prev, cur, spans[: j + 1], lo, hi
            prev, cur = cur, prev
    P_pi = P2[rows]
    prev, cur = u, r + g * (P_pi @ u)
    for j in range(n_max):
        e = cur - prev
        lo, hi = float(e.min()), float(e.max())
        spans[j] = hi - lo
        if spans[j] <= target or j + 1 == n_max:
            return prev, cur, spans[: j + 1], lo, hi
        prev, cur = cur, r + g * (P_pi @ cur)
    raise AssertionError("unreachable")  # pragma: no cover


class _Steps:
    """The arithmetic of one step of :func:`_bounded_loop` on one model (trusted inputs).

    With numba each piece is one compiled call (:mod:`tabular._kernels`), so the Python cost of
    a step is a few microseconds (at 100 states it was half the time of a solve); without, the
    same rules in numpy. Either way the lookahead is exactly :func:`tabular.q_from_v`'s (the
    same kernel on the same flattened model), and the statistics are exact (extremes).
    """

    __slots__ = ("P", "R", "g", "S", "A", "P2", "R2", "K", "chunks")

    def __init__(self, mdp: MDP) -> None:
        self.P, self.R, self.g = mdp.P, mdp.R, float(mdp.gamma)
        self.S, self.A = S, A = mdp.n_states, mdp.n_actions
        self.P2 = np.ascontiguousarray(mdp.P).reshape(S * A, S)
        self.R2 = np.ascontiguousarray(mdp.R, dtype=np.float64).reshape(S * A)
        self.K = optimistic._load_kernels()
        self.chunks = 1 if self.K is None else self.K.chunks(self.P2.size, S * A)

    def stats(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, float, float, float, float]:
        """``(tv, min(tv - v), max(tv - v), ||v||_inf, ||tv||_inf)`` with ``tv = max_a q``;
        the extremes are NaN (or infinite) when ``tv - v`` is not finite."""
        if self.K is not None and q.flags.c_contiguous and v.flags.c_contiguous:
            tv = np.empty(self.S)
            lo, hi, v_inf, tv_inf = self.K.backup_stats(q, v, tv)
            return tv, lo, hi, v_inf, tv_inf
        tv = q.max(axis=-1)
        d = tv - v
        return (tv, float(d.min()), float(d.max()), float(np.max(np.abs(v))),
                float(np.max(np.abs(tv))))  # fmt: skip

    def greedy_rows(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rows ``s * A + pi[s]`` of the greedy policy ``pi`` of ``q`` (:func:`_greedy`'s rule)
        in the flattened model, and their rewards."""
        if self.K is not None and q.flags.c_contiguous:
            rows, r = np.empty(self.S, np.int64), np.empty(self.S)
            self.K.greedy_rows(q, TIE_RTOL, self.R2, rows, r)
            return rows, r
        rows = np.arange(self.S) * self.A + _greedy(q)
        return rows, self.R2[rows]

    def policy(self, rows: np.ndarray) -> np.ndarray:
        """The policy whose rows are ``rows``."""
        return rows - np.arange(self.S) * self.A

    def lookahead(self, v: np.ndarray) -> np.ndarray:
        """``R + gamma * P @ v``, ``(S, A)``: exactly what :func:`tabular.q_from_v` returns."""
        K = self.K
        if K is None:
            return _lookahead(self.P, self.R, self.g, v)
        out = np.empty((1, self.S * self.A))
        V = np.ascontiguousarray(v, dtype=np.float64).reshape(1, self.S)
        if self.chunks > 1:
            K.lookahead_par(self.P2, self.R2, self.g, V[0], out[0], self.chunks)
        else:
            K.lookahead(self.P2, self.R2, self.g, V, out)
        return out.reshape(self.S, self.A)


# --------------------------------------------------------------------------------------------
# Methods (trusted inputs)
# --------------------------------------------------------------------------------------------


@dataclass
class _Counters:
    backups: int = 0
    sweeps: int = 0
    evaluations: int = 0


def _result(v, q, residual, bound, iterations, method, requested, n: _Counters) -> CertifiedResult:
    return CertifiedResult(
        v=v,
        q=q,
        policy=_greedy(q),
        iterations=iterations,
        residual=residual,
        error_bound=bound,
        converged=True,
        method=method,
        requested=requested,
        backups=n.backups,
        sweeps=n.sweeps,
        evaluations=n.evaluations,
    )


def _not_converged(
    requested: str, max_iter: int, what: str, bound: float, tol: float, v, gamma: float
) -> RuntimeError:
    return not_converged(f"solve(method={requested!r})", max_iter, what, bound, tol, v, gamma)


def _solve_vi(mdp: MDP, tol: float, max_iter: int, v0, requested: str) -> CertifiedResult:
    kw = {} if v0 is None else {"v0": v0}
    res = value_iteration(mdp, tol=tol, max_iter=max_iter, **kw)
    # value_iteration backs up v0 once, then once per iteration.
    n = _Counters(backups=res.iterations + 1)
    return _result(res.v, res.q, res.residual, res.error_bound, res.iterations, "vi", requested, n)


def _solve_pi(
    mdp: MDP, tol: float, max_iter: int, policy0, requested: str, n: _Counters
) -> CertifiedResult:
    res = policy_iteration(mdp, policy0=policy0, max_iter=max_iter)
    n.evaluations += res.iterations
    n.backups += res.iterations
    tv = res.q.max(axis=-1)
    bound = float(residual_bound(tv, res.v, mdp.gamma))
    if bound <= tol:
        return _result(res.v, res.q, res.residual, bound, res.iterations, "pi", requested, n)
    # Float noise in the last evaluation left the certificate above tol: finish with
    # bounds-accelerated backups from the exact value (its lookahead q is already known).
    out = _bounded_loop(mdp, res.v, res.q, tol, max_iter, 0, False, requested, n)
    return _result(out.v, out.q, out.residual, out.error_bound, res.iterations, "pi", requested, n)


def _sweep_target(tol: float, gamma: float) -> float:
    r"""Span of the sweep increments at which a policy's bracket certifies the next iterate.

    If :math:`\pi` is optimal and :math:`\|v - V^*\| \le \delta = \tfrac{c}{2}\,\mathrm{sp}(e)`
    (the half-width of :math:`T_\pi`'s bracket), then :math:`\|T v - v\| \le (1 + \gamma)
    \delta`, so the residual certificate of ``v`` is at most ``tol / 2`` once
    :math:`\mathrm{sp}(e) \le \text{tol}\,(1 - \gamma)^2 / (\gamma (1 + \gamma))`.
    """
    if gamma == 0.0:
        return math.inf
    return tol * (1.0 - gamma) ** 2 / (gamma * (1.0 + gamma))


def _evaluation_cost(S: int, A: int) -> float:
    """Cost of one step of policy iteration in multiply-adds at the rate of a matrix-vector
    product: gather :math:`P_\\pi` (``S^2``), the dense LU (``S^3 / 3`` at
    :data:`LU_SPEEDUP`) and the lookahead (``S^2 A``)."""
    return S * S + S**3 / (3.0 * LU_SPEEDUP) + S * S * A


def _exact_is_cheaper(spans: np.ndarray, target: float, S: int, A: int) -> bool:
    r"""The switch of ``"auto"`` (trusted inputs): whether :data:`PI_EVALUATIONS` exact
    evaluations are predicted to cost less than the sweeps still needed.

    ``spans`` are those of a batch of sweeps that ended above its target. Their geometric rate
    over the second half of the batch predicts how many more sweeps bring the span down to
    ``target``, the span that certifies ``tol`` (:func:`_sweep_target`), each with its share of
    the backup that follows every ``spans.size`` sweeps; against them,
    ``PI_EVALUATIONS * _evaluation_cost(S, A)``. So the route depends on all three: the
    measured contraction (the rate), the tolerance (the prediction grows with
    ``log(1 / tol)``) and the size (an evaluation grows as ``S^3``, a sweep as ``S^2``). Spans
    that stopped contracting predict infinitely many sweeps.

    In code: ``more = log(target / spans[-1]) / log(rate)``; switch when ``more * (S^2 + S^2 A
    / n) > PI_EVALUATIONS * _evaluation_cost(S, A)``.
    """
    n = spans.size
    first = spans[n // 2]
    steps = n - 1 - n // 2
    rate = (spans[-1] / first) ** (1.0 / steps) if steps > 0 and first > 0 else 1.0
    if rate >= 1.0 or not math.isfinite(rate):
        more = math.inf
    else:
        more = math.log(target / spans[-1]) / math.log(rate)
    sweep_cost = more * (S * S + S * S * A / n)
    return sweep_cost > PI_EVALUATIONS * _evaluation_cost(S, A)


def _bounded_loop(
    mdp: MDP,
    v: np.ndarray,
    q: np.ndarray,
    tol: float,
    max_iter: int,
    n_sweeps: int,
    switch: bool,
    requested: str,
    n: _Counters,
) -> CertifiedResult:
    """Bounds-accelerated value iteration (``n_sweeps = 0``) or modified policy iteration.

    ``q`` is the lookahead of ``v``. Each step certifies the current ``v`` by
    ``min(half-width of the bracket it is the centre of, its residual certificate)``, returns
    it when that is at most ``tol``, and otherwise moves to the centre of MacQueen's bracket
    (when that alone meets ``tol``, or ``n_sweeps = 0``) or to the centre of the greedy
    policy's bracket after up to ``n_sweeps`` sweeps of :math:`T_\\pi`. ``switch``: hand over
    to policy iteration when the sweeps are predicted to cost more than exact evaluation.
    """
    g, S, A = mdp.gamma, mdp.n_states, mdp.n_actions
    ops = _Steps(mdp)
    factors = _row_sum_factors(g)
    target = _sweep_target(tol, g)
    half_prev = math.inf  # certified distance of v from V* as a bracket centre
    used_sweeps = False
    modulus = g * (1.0 + PROB_ATOL)  # the contraction of T (rows sum to 1 within PROB_ATOL)
    watch = ResolutionWatch(tol, modulus, S, f"solve(method={requested!r})", "backups")
    for k in range(max_iter + 1):
        # d = T v - v once per step: its extremes give the residual, the residual certificate
        # (residual_bound), MacQueen's bracket (macqueen_midpoint) and the forcing span, the
        # same numbers as those functions compute from tv and v
        tv, d_min, d_max, v_inf, tv_inf = ops.stats(q, v)
        residual = _np_max(abs(d_max), abs(d_min))  # max |d|, +0.0 for d = 0
        bound = min(half_prev, residual / (1.0 - modulus) if modulus < 1.0 else math.inf)
        if not math.isfinite(residual):
            raise FloatingPointError(
                f"solve(method={requested!r}): the iterates became non-finite after {k} "
                f"iterations (float64 overflow)"
            )
        if bound <= tol:
            method = "mpi" if used_sweeps else "vi-bounds"
            return _result(v, q, residual, bound, k, method, requested, n)
        watch.see(k, v, residual, bound, v_inf)
        if k == max_iter:
            break
        lo, hi = _offsets_of(d_min, d_max, g, factors)
        half = 0.5 * (hi - lo)
        if half <= tol or n_sweeps == 0:
            v, half_prev = tv + 0.5 * (lo + hi), half  # the centre of the bracket
        else:
            rows, r = ops.greedy_rows(q)
            forced = max(target, FORCING * (d_max - d_min))
            u_prev, u, spans, e_min, e_max = _sweeps(ops.P2, rows, r, g, tv, n_sweeps, forced)
            n.sweeps += spans.size
            used_sweeps = True
            # A batch whose spans ended at rounding level (SPAN_FLOOR units of eps ||T v||)
            # is no reason to switch: below it the spans only wander, and exact evaluation
            # cannot do better in float64 (at tol = 1e-10 and gamma = 0.99 the certifying
            # span is below the rounding of the sweeps themselves).
            floor = SPAN_FLOOR * _EPS * tv_inf
            if (
                switch
                and spans.size == n_sweeps
                and spans[-1] > max(forced, floor)
                and _exact_is_cheaper(spans, target, S, A)
            ):
                return _solve_pi(mdp, tol, max_iter - k, ops.policy(rows), requested, n)
            lo, hi = _offsets_of(e_min, e_max, g, factors)
            v = u + 0.5 * (lo + hi)  # the centre of T_pi's bracket (macqueen_midpoint)
            half_prev = math.inf
        q = ops.lookahead(v)
        n.backups += 1
    raise _not_converged(requested, max_iter, "backups", bound, tol, v, g)


# --------------------------------------------------------------------------------------------
# Public entry point
# --------------------------------------------------------------------------------------------


def _check_method(method: object) -> str:
    if not isinstance(method, str):
        raise TypeError(f"method must be a string, one of {METHODS}, got {type(method).__name__}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    return method


def solve(
    mdp: MDP,
    *,
    tol: float = 1e-8,
    method: str = "auto",
    max_iter: int = 100_000,
    v0: ArrayLike | None = None,
) -> CertifiedResult:
    r"""Certified optimal values by the fastest route (thesis Sec. 2.1.3; Puterman 1994, 6.5-6.6).

    Returns ``v`` with a certified :math:`\|v - V^*\|_\infty \le` ``error_bound`` ``<= tol``
    (exact arithmetic; see the module docstring for float64 rounding), whatever the method.
    Certificates, all for the *returned* ``v``: the residual bound
    :math:`\|T v - v\|_\infty / (1 - \gamma)` (:func:`residual_bound`), and for a ``v`` that
    is the centre of MacQueen's bracket, the bracket's half-width (:func:`macqueen_midpoint`);
    ``"vi"`` also uses :math:`\gamma \|v_k - v_{k-1}\|_\infty / (1 - \gamma)`.

    Parameters
    ----------
    mdp : MDP
    tol : float, optional
        Target for the certified error bound, ``> 0``.
    method : {"auto", "vi", "vi-bounds", "mpi", "pi"}, optional
        See the module docstring. ``"auto"`` (default) runs ``"mpi"`` and switches to policy
        iteration when the measured contraction of the sweeps, at this ``tol`` and size, makes
        exact evaluation cheaper.
    max_iter : int, optional
        Maximum number of backups (``"vi"``, ``"vi-bounds"``, ``"mpi"``, ``"auto"``) or policy
        evaluations (``"pi"``), ``>= 1``.
    v0 : (S,) array_like, optional
        Initial values (default zeros, whose lookahead ``R`` costs no backup), finite. For
        ``"pi"`` the initial policy is greedy in the lookahead of ``v0`` (default: greedy in
        ``R``).

    Returns
    -------
    CertifiedResult
        ``v``, its lookahead ``q`` (exactly :func:`tabular.q_from_v`), the greedy ``policy``,
        ``residual``, ``error_bound <= tol``, the ``method`` that produced the answer and the
        work done (``backups``, ``sweeps``, ``evaluations``).

    Raises
    ------
    TypeError
        If ``mdp`` is not an :class:`tabular.MDP`, or ``method`` is not a string.
    ValueError
        For a ``tol`` that is not a positive scalar, an unknown ``method``, ``max_iter < 1``,
        a ``v0`` of the wrong shape, or (bounds-based methods) ``mdp.gamma`` so close to 1 that
        ``gamma * (1 + PROB_ATOL) >= 1``.
    RuntimeError
        If the bound is still above ``tol`` after ``max_iter`` iterations.
    UnreachableTolerance
        (a ``ValueError`` and a ``RuntimeError``) If ``tol`` is below what float64 lets the
        certificate reach for these values: the iterates cycle, or stall, at rounding level
        (module docstring, "Unreachable tolerances"); the message and the exception's
        ``achievable`` give the best bound reached. At ``gamma = 0.999999`` with values near
        ``6e5`` and the default ``tol``, ``"auto"`` ends after 3 to 640 backups (5 to 500
        states) instead of running 100,000.
    """
    _check_record(mdp, MDP, "mdp")
    if tol is None:  # a float conversion would read it as NaN
        raise TypeError("tol must be a real number > 0, got None")
    # The common case, a finite positive Python float and a Python int >= 1, passes as is
    # (the checks cost more than a 100-state solve's arithmetic step); anything else goes
    # through the full checks and their messages.
    if not (type(tol) is float and 0.0 < tol < math.inf):
        tol = _check_tol(tol)
    method = _check_method(method)
    if not (type(max_iter) is int and max_iter >= 1):
        max_iter = check_scalar_int(max_iter, "max_iter", 1)
    S = mdp.n_states
    v = None if v0 is None else _check_values(v0, S, "v0", batch=False).copy()
    if method == "vi":
        return _solve_vi(mdp, tol, max_iter, v, method)
    if mdp.gamma * (1.0 + PROB_ATOL) >= 1.0:
        raise ValueError(
            f"mdp.gamma = {mdp.gamma!r} is too close to 1 for method {method!r}: the rows of P "
            f"sum to 1 only within PROB_ATOL = {PROB_ATOL:g}, so gamma * (1 + PROB_ATOL) >= 1 "
            f"and the backup need not contract; use method='vi'"
        )
    n = _Counters()
    if method == "pi":
        policy0 = None
        if v is not None:
            policy0 = _greedy(_lookahead(mdp.P, mdp.R, mdp.gamma, v))
            n.backups += 1
        return _solve_pi(mdp, tol, max_iter, policy0, method, n)
    if v is None:
        # The lookahead of v = 0 is R + gamma * P @ 0 = R exactly: no backup needed.
        v, q = np.zeros(S), mdp.R + 0.0
    else:
        q = _lookahead(mdp.P, mdp.R, mdp.gamma, v)
        n.backups += 1
    sweeps = 0 if method == "vi-bounds" else MPI_SWEEPS
    return _bounded_loop(mdp, v, q, tol, max_iter, sweeps, method == "auto", method, n)
