r"""Certified value iteration over a trusted, flattened backup: one loop for every planner.

:func:`tabular.value_iteration`, :func:`tabular.backups.optimistic_value_iteration` and the
model-based agents of :mod:`tabular.agents` validate their inputs once, describe their backup
as a :class:`Backup` (rows of the ``(s, a)`` pairs, everything that does not change between
iterations precomputed), and call :func:`iterate`. Two backup kinds cover them:

``"linear"``
    :math:`Q = r + \gamma\,(w V_{MAX} + (1 - w)\,\hat P V)`: the empirical backup and R-max
    (``w = 0``), MBIE-EB (``r`` holds the bonus), V_MAX interpolation (Eq. 6.3-6.4).
``"mbie"``
    :math:`Q = r + \gamma \max_{\|p - \hat P\|_1 \le \epsilon_T} p \cdot V` (Eq. 6.1-6.2), with
    the mass optionally sent to an absorbing state of value ``v_extra`` (Sec. 6.1.3).

after which ``Q`` is clipped at ``clip`` (thesis footnote 3 of chapter 6) and the ``fixed``
pairs (unvisited ones) are set to ``fixed_value``. The stopping rule is that of
:func:`tabular.iteration.fixed_point_iteration`: stop at the first ``k`` with
``min(gamma ||V_k - V_{k-1}||, ||T V_k - V_k||) / (1 - gamma) <= tol``.

Unreachable tolerances. The certificate is computed in float64, so it cannot go below the
rounding of the iterates themselves: once ``v_k`` is a fixed point up to rounding,
``||T v_k - v_k||`` is a few units in the last place of ``||v_k||_inf`` (or exactly 0 at an exact
float fixed point), and the bound stays near ``eps ||v||_inf / (1 - gamma)``, which at ``gamma =
0.999999`` and values of order ``1e5`` is ``1e-5``, far above a default ``tol = 1e-8``. Such a
``tol`` is **refused, as soon as the loop shows it** (:class:`ResolutionWatch`). Once the
iterates move by rounding only (``||T v - v||_inf <= ROUNDING_SLACK (S + 1) eps ||v||_inf``),
the loop raises :class:`UnreachableTolerance`, naming ``tol`` and the best bound it reached
(the achievable tolerance), instead of running to ``max_iter``, when an iterate repeats an
earlier one bit for bit (the loop is deterministic in ``v``, so it would cycle through bounds
already found above ``tol`` forever: a proof), or, as a backstop, after
:data:`STALL_ITERATIONS` iterations without a better bound. Why refuse, and why not
up front: the resolution depends on ``||V*||_inf``, which is known only from the iterates (a
priori bounds such as ``max|R| / (1 - gamma)`` overstate it by orders of magnitude on
goal-reaching models, and would refuse tolerances that are met); relaxing ``tol`` silently
(or with a warning that a sweep's workers swallow) would hand back an answer less accurate than
requested. A loop still converging (its bound falling), or moving by more than rounding (value
propagating along a chain, which converges exactly after a few steps), is never stopped, and a
lucky float state or exact fixed point reached before a cycle or the backstop still returns,
with the same answer as before (the iterates are unchanged). Measured: the issue's case (5
states, ``gamma = 0.999999``, default ``tol``) ends in a cycle after 5 backups, in 6 ms, where
it ran 100,000 backups; 500 states end within about a second.

With numba the whole loop is one compiled call (:func:`tabular._kernels.fixed_point`): a
RiverSwim-sized plan costs microseconds, not one Python round trip per backup. Without numba
(or with ``use_numba=False``) the same loop runs in numpy through
:func:`tabular.iteration.fixed_point_iteration`. The two agree to rounding.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import optimistic, rules

__all__ = [
    "Backup",
    "iterate",
    "fixed_point_iteration",
    "extended_value_iteration",
    "KINDS",
    "ResolutionWatch",
    "UnreachableTolerance",
    "STALL_ITERATIONS",
    "ROUNDING_SLACK",
    "not_converged",
]

_EPS = float(np.finfo(np.float64).eps)

#: Backup kinds :func:`iterate` runs.
KINDS = ("linear", "mbie")

#: Consecutive iterations at rounding level without a new best bound after which a certified
#: loop gives up on ``tol`` (:class:`ResolutionWatch`), when no cycle has shown it earlier. At
#: rounding level the iterates wander over the float lattice around ``V*``, and a lucky state
#: can still meet ``tol``: over 1,050 solves (every method, 3 model families, ``gamma`` from
#: 0.9 to 0.999999, ``tol`` from 1e-6 to 1e-14) the latest such success came 340 iterations
#: into a stall; this is three times that, and a backstop only: most unreachable tolerances
#: end earlier, in a cycle.
STALL_ITERATIONS = 1000

#: An iterate is at rounding level when ``||T v - v||_inf <= ROUNDING_SLACK * (S + 1) * eps *
#: ||v||_inf``: a backup's rounding is at most ``S`` units of ``eps ||v||_inf`` (an ``S``-term
#: dot product), and measured residuals at rounding level are 1 to 3 units in the last place.
ROUNDING_SLACK = 8.0

#: Iterations of the first compiled call of :func:`iterate`; later calls double it. Between
#: calls the loop looks at its state (:class:`ResolutionWatch`); a call continues exactly where
#: the previous one stopped (its state is ``v`` alone), so the iterates are the same.
FIRST_CHUNK = 256


class UnreachableTolerance(ValueError, RuntimeError):
    """``tol`` is below what float64 lets the certificate reach for these values: the loop
    stalled at rounding level (:class:`ResolutionWatch`). A ``ValueError`` (the ``tol``
    argument cannot be met) and a ``RuntimeError`` (found by iterating, as non-convergence is).

    Attributes
    ----------
    tol : float
        The requested tolerance.
    achievable : float
        The best certified bound the loop reached, rounded up to three digits: a ``tol`` at
        least this large is met (value iteration's iterates do not depend on ``tol``).
    resolution : float
        ``eps * ||v||_inf / (1 - modulus)`` at the stall, the float64 resolution of the bound.
    """

    def __init__(self, message: str, tol: float, achievable: float, resolution: float) -> None:
        super().__init__(message)
        self.tol = tol
        self.achievable = achievable
        self.resolution = resolution


def _round_up(x: float, digits: int = 3) -> float:
    """``x > 0`` rounded up to ``digits`` significant digits (so that the printed value is at
    least ``x``)."""
    if not (x > 0.0 and math.isfinite(x)):
        return x
    shown = float(f"{x:.{digits}g}")
    if shown >= x:
        return shown
    unit = 10.0 ** (math.floor(math.log10(shown)) - digits + 1)
    return float(f"{shown + unit:.{digits}g}")


class ResolutionWatch:
    """Stops a certified loop whose ``tol`` float64 cannot reach (module docstring).

    Call :meth:`see` after every iteration whose bound is still above ``tol``: it counts the
    consecutive iterations at rounding level (:meth:`at_rounding_level`) that do not lower the
    best bound seen, and raises :class:`UnreachableTolerance` after :data:`STALL_ITERATIONS`.

    Parameters
    ----------
    tol : float
    modulus : float
        The contraction modulus of the certificate (``gamma``, or ``gamma (1 + PROB_ATOL)`` for
        the bracket methods), for the resolution in the message.
    n_states : int
    caller : str
        Names the loop in the message (``"value_iteration"``).
    what : str
        What an iteration is (``"iterations"``, ``"backups"``).
    """

    __slots__ = ("tol", "modulus", "slack", "caller", "what", "best", "stalled", "seen")

    def __init__(
        self, tol: float, modulus: float, n_states: int, caller: str, what: str = "iterations"
    ) -> None:
        self.tol = float(tol)
        self.modulus = float(modulus)
        self.slack = ROUNDING_SLACK * (n_states + 1) * _EPS
        self.caller = caller
        self.what = what
        self.best = math.inf
        self.stalled = 0
        self.seen: dict[bytes, int] = {}

    def at_rounding_level(self, v: np.ndarray, residual: float, v_inf: float | None = None) -> bool:
        """Whether ``v`` is a fixed point up to rounding: ``residual <= slack * ||v||_inf``
        (``v_inf``: ``||v||_inf`` when the caller already has it)."""
        if v_inf is None:
            v_inf = float(np.max(np.abs(v)))
        return residual <= self.slack * v_inf

    def see(
        self, k: int, v: np.ndarray, residual: float, bound: float, v_inf: float | None = None
    ) -> None:
        """Record iteration ``k`` (bound above ``tol``); raise when the loop has stalled.

        Two stops, both only at rounding level: a **cycle**, ``v_k`` equal bit for bit to an
        earlier iterate (the loop's next iterate and its bound are functions of ``v`` alone, so
        it repeats those iterations' bounds, all above ``tol``, forever: a proof that ``tol``
        is not reached), and :data:`STALL_ITERATIONS` iterations without a better bound (the
        iterates wander over the float lattice around ``V*`` without getting closer).
        ``v_inf``, optional: ``||v||_inf``, when the caller has computed it."""
        improved = bound < self.best
        if improved:
            self.best = bound
            self.stalled = 0
        if not self.at_rounding_level(v, residual, v_inf):
            self.stalled = 0
            return
        key = hashlib.blake2b(np.ascontiguousarray(v).tobytes(), digest_size=16).digest()
        first = self.seen.setdefault(key, k)
        if first != k:
            raise self.error(k, v, f"cycle at rounding level (period {k - first})")
        if improved:
            return
        self.stalled += 1
        if self.stalled >= STALL_ITERATIONS:
            raise self.error(
                k, v, f"sit at rounding level, {self.stalled} {self.what} without a better bound"
            )

    def error(self, k: int, v: np.ndarray, how: str) -> UnreachableTolerance:
        scale = 1.0 / (1.0 - self.modulus) if self.modulus < 1.0 else math.inf
        resolution = _EPS * float(np.max(np.abs(v))) * scale
        achievable = _round_up(self.best)
        return UnreachableTolerance(
            f"{self.caller}: tol = {self.tol:g} is unreachable in float64 here: after {k} "
            f"{self.what} the iterates {how}; achievable tol about {achievable:.3g} (eps * "
            f"||v||_inf / (1 - gamma) = {resolution:.3g})",
            self.tol, achievable, resolution,
        )  # fmt: skip


def fixed_point_iteration(
    operator: Callable[[np.ndarray], np.ndarray],
    v0: np.ndarray,
    modulus: float,
    tol: float,
    max_iter: int,
    caller: str,
) -> tuple[np.ndarray, np.ndarray, int, float, float]:
    """Iterate ``v_k = max_a operator(v_{k-1})`` for a sup-norm ``modulus``-contraction.

    ``operator(v)`` returns the action values ``q (S, A)`` of ``v``. Stops at the first ``k``
    whose certified bound on ``||v_k - v*||``,
    ``min(modulus * ||v_k - v_{k-1}||, ||T v_k - v_k||) / (1 - modulus)``, is at most ``tol``,
    and returns ``(v_k, q_k = operator(v_k), k, residual ||T v_k - v_k||, bound)``; raises
    ``RuntimeError`` if that does not happen within ``max_iter`` (never ends silently),
    :class:`UnreachableTolerance` as soon as the iterates stall at rounding level above ``tol``
    (module docstring), and ``FloatingPointError`` if the iterates overflow. Shared by
    :func:`value_iteration`, :func:`option_value_iteration` and
    :func:`tabular.backups.optimistic_value_iteration`.
    """
    v = v0
    tv = operator(v).max(axis=-1)
    bound = np.inf
    watch = ResolutionWatch(tol, modulus, v0.shape[0], caller)
    for k in range(1, max_iter + 1):
        v_prev, v = v, tv
        q = operator(v)
        tv = q.max(axis=-1)
        step = float(np.max(np.abs(v - v_prev)))
        residual = float(np.max(np.abs(tv - v)))
        bound = min(modulus * step, residual) / (1.0 - modulus)
        if not np.isfinite(bound):
            raise FloatingPointError(
                f"{caller}: the iterates became non-finite after {k} iterations "
                f"(float64 overflow)"
            )
        if bound <= tol:
            return v, q, k, residual, bound
        watch.see(k, v, residual, bound)
    raise not_converged(caller, max_iter, "iterations", bound, tol, v, modulus)


def not_converged(
    caller: str, max_iter: int, what: str, bound: float, tol: float, v: np.ndarray,
    modulus: float,
) -> RuntimeError:  # fmt: skip
    """The ``RuntimeError`` of a certified loop that reached ``max_iter`` above ``tol``, with
    the float64 resolution of its bound, ``eps ||v||_inf / (1 - modulus)``: when ``tol`` is
    below it, raising ``max_iter`` cannot help, and the message says so."""
    resolution = _EPS * float(np.max(np.abs(v))) / (1.0 - modulus)
    hint = "raise max_iter or tol" if resolution <= tol else "tol is below it: raise tol"
    return RuntimeError(
        f"{caller} did not converge: after max_iter = {max_iter} {what} the certified error "
        f"bound is {bound:.6g}, above tol = {tol:g} (float64 resolution of the bound here is "
        f"about eps * ||v||_inf / (1 - gamma) = {resolution:.3g}; {hint})"
    )


@dataclass(frozen=True, eq=False)
class Backup:
    """A trusted backup over the ``N = S * A`` rows of an ``(S, A)`` model (no validation).

    Attributes
    ----------
    kind : {"linear", "mbie"}
    P : (N, S) C-contiguous float64 ndarray
        Next-state distributions, row ``s * A + a``.
    r : (N,) float64 ndarray
        Rewards (with the bonus or ``eps_r`` already added).
    gamma : float
    S, A : int
    w : (N,) float64 ndarray, optional
        ``"linear"``: the V_MAX-interpolation weight (``None``: zero).
    half : (N,) float64 ndarray, optional
        ``"mbie"``: half the L1 radius, ``eps_t / 2``.
    v_extra : float, optional
        ``"linear"``: :math:`V_{MAX}` of the interpolation; ``"mbie"``: the value of the
        absorbing state the optimistic mass may go to (``None``: no such state).
    fixed : (N,) bool ndarray, optional
        Pairs whose value is pinned at ``fixed_value`` after every backup.
    fixed_value : float
    clip : float, optional
        Clip every ``Q`` at this value (``None``: no clipping).
    """

    kind: str
    P: np.ndarray
    r: np.ndarray
    gamma: float
    S: int
    A: int
    w: np.ndarray | None = None
    half: np.ndarray | None = None
    v_extra: float | None = None
    fixed: np.ndarray | None = None
    fixed_value: float = 0.0
    clip: float | None = None

    def numpy_operator(self):
        """``v -> Q (S, A)``: the backup in numpy (the fallback path, and the reference)."""
        P, r, g, S, A = self.P, self.r, self.gamma, self.S, self.A
        if self.kind == "linear":
            if self.w is None:

                def backup(v: np.ndarray) -> np.ndarray:
                    return rules.td_target(r, P @ v, g)
            else:
                w, vx = self.w, float(self.v_extra)

                def backup(v: np.ndarray) -> np.ndarray:
                    return rules.vmi_target(r, P @ v, w, vx, g)
        else:
            half, vx = self.half, self.v_extra

            def backup(v: np.ndarray) -> np.ndarray:
                expected = optimistic.expectation_rows(P, v, half, vx, use_numba=False)
                return rules.td_target(r, expected, g)

        clip, fixed, fixed_value = self.clip, self.fixed, self.fixed_value

        def operator(v: np.ndarray) -> np.ndarray:
            q = backup(v)
            if clip is not None:
                q = np.minimum(q, clip)
            if fixed is not None:
                q = np.where(fixed, fixed_value, q)
            return q.reshape(S, A)

        return operator


def _raise(status: int, k: int, bound: float, tol: float, v: np.ndarray, g: float, caller: str):
    """Raise the error of a compiled loop that ended with ``status`` after ``k`` iterations."""
    if status == 2:
        raise FloatingPointError(
            f"{caller}: the iterates became non-finite after {k} iterations (float64 overflow)"
        )
    raise not_converged(caller, k, "iterations", bound, tol, v, g)


def iterate(
    backup: Backup,
    v0: np.ndarray,
    tol: float,
    max_iter: int,
    caller: str,
    *,
    use_numba: bool = True,
) -> tuple[np.ndarray, np.ndarray, int, float, float]:
    """Certified value iteration of ``backup`` from ``v0 (S,)`` (trusted inputs).

    Returns ``(v, q (S, A), iterations, residual, error_bound)`` as
    :func:`tabular.iteration.fixed_point_iteration` does, and raises as it does
    (``RuntimeError`` when ``max_iter`` is reached, :class:`UnreachableTolerance` when the
    iterates stall at rounding level above ``tol``, ``FloatingPointError`` on overflow).

    The compiled loop runs in calls of :data:`FIRST_CHUNK`, then twice as many, iterations;
    one that ends at rounding level is followed one iteration at a time, through the same
    :class:`ResolutionWatch` as the numpy loop. A call resumes from the last ``v`` exactly
    (the next iterate is ``T v`` either way), so the iterates, the count and the certificate
    are those of one uninterrupted loop.
    """
    K = optimistic._load_kernels() if use_numba else None
    if K is None:
        return fixed_point_iteration(
            backup.numpy_operator(), v0, backup.gamma, tol, max_iter, caller
        )
    S, A = backup.S, backup.A
    N = S * A
    n_chunks = K.chunks(backup.P.size, N)
    if n_chunks > 1:
        return fixed_point_iteration(
            _parallel_operator(backup, K, n_chunks), v0, backup.gamma, tol, max_iter, caller
        )
    kind = K.LINEAR if backup.kind == "linear" else K.MBIE
    w = np.zeros(N) if backup.w is None else backup.w
    half = np.zeros(N) if backup.half is None else backup.half
    vx = 0.0 if backup.v_extra is None else float(backup.v_extra)
    fixed = np.zeros(N, np.bool_) if backup.fixed is None else backup.fixed
    clip = backup.clip is not None
    g = float(backup.gamma)
    model = (kind, backup.P, backup.r, g, w, half, vx, backup.v_extra is not None, fixed,
             float(backup.fixed_value), clip, float(backup.clip) if clip else 0.0)  # fmt: skip
    tol = float(tol)
    watch = ResolutionWatch(tol, g, S, caller)
    v = np.ascontiguousarray(v0, dtype=np.float64)
    done, chunk, single = 0, FIRST_CHUNK, False
    while True:
        n = 1 if single else min(chunk, max_iter - done)
        v, q, k, residual, bound, status = K.fixed_point(*model, v, tol, n, S, A)
        done += int(k)
        if status == K.CONVERGED:
            return v, q.reshape(S, A), done, float(residual), float(bound)
        if status != K.NOT_CONVERGED:
            _raise(status, done, bound, tol, v, g, caller)
        if single:
            watch.see(done, v, float(residual), float(bound))
        if done >= max_iter:
            _raise(status, max_iter, bound, tol, v, g, caller)
        # follow one iteration at a time while at rounding level (the watch needs each one)
        single = watch.at_rounding_level(v, float(residual))
        if not single:
            chunk *= 2


def _parallel_operator(backup: Backup, K: Any, n_chunks: int) -> Callable[[np.ndarray], Any]:
    """``v -> Q (S, A)`` through the parallel compiled rows (the same row sums as the serial
    loop, so the same rounding), for models past the serial/parallel break-even."""
    N = backup.S * backup.A
    kind = K.LINEAR if backup.kind == "linear" else K.MBIE
    w = np.zeros(N) if backup.w is None else backup.w
    half = np.zeros(N) if backup.half is None else backup.half
    use_vx = backup.v_extra is not None
    vx = float(backup.v_extra) if use_vx else 0.0
    empty = np.empty(0, np.int64)
    clip, fixed, fixed_value = backup.clip, backup.fixed, backup.fixed_value

    def operator(v: np.ndarray) -> np.ndarray:
        v = np.ascontiguousarray(v, dtype=np.float64)
        q = np.empty(N)
        if kind == K.LINEAR:
            K.backup_par(kind, backup.P, backup.r, backup.gamma, w, half, vx, v, v, empty, 0,
                         0.0, q, n_chunks)  # fmt: skip
        else:
            order = np.argsort(v, kind="stable")
            best = int(order[-1])
            if use_vx and vx >= v[best]:
                n_walk, vb = backup.S, vx
            else:
                n_walk, vb = backup.S - 1, float(v[best])
            K.backup_par(kind, backup.P, backup.r, backup.gamma, w, half, vx, v, v[order], order,
                         n_walk, vb, q, n_chunks)  # fmt: skip
        if clip is not None:
            q = np.minimum(q, clip)
        if fixed is not None:
            q = np.where(fixed, fixed_value, q)
        return q.reshape(backup.S, backup.A)

    return operator


def extended_value_iteration(
    P: np.ndarray,
    r: np.ndarray,
    half: np.ndarray,
    stop: float,
    tau: float,
    max_iter: int,
    S: int,
    A: int,
    *,
    use_numba: bool = True,
) -> tuple[np.ndarray, int, bool]:
    r"""UCRL2's extended value iteration (Jaksch, Ortner & Auer 2010, Sec. 3.1.2), trusted.

    .. math:: u_{i+1} = (1 - \tau)\,u_i + \tau \max_a \Big[r + \max_{\|p - \hat P\|_1 \le
              \epsilon_T} p \cdot u_i\Big]

    from :math:`u_0 = 0` until :math:`\max(u_{i+1} - u_i) - \min(u_{i+1} - u_i) <` ``stop``,
    re-centring :math:`u` by its minimum after each sweep (spans are unchanged); ``tau = 1`` is
    the plain iteration, ``tau < 1`` the aperiodicity transformation. ``P (S * A, S)`` rows,
    ``r`` and ``half = eps_t / 2`` of shape ``(S * A,)``. Returns ``(q (S, A), sweeps,
    converged)``: the last bracket, the sweeps run and whether the rule was met within
    ``max_iter`` sweeps.
    """
    K = optimistic._load_kernels() if use_numba else None
    if K is not None:
        q, sweeps, status = K.extended_vi(P, r, half, stop, tau, np.zeros(S), max_iter, S, A)
        return q.reshape(S, A), int(sweeps), status == K.CONVERGED
    u = np.zeros(S)
    q = np.zeros((S, A))
    for i in range(max_iter):
        q = (r + optimistic.expectation_rows(P, u, half, use_numba=False)).reshape(S, A)
        u_new = (1.0 - tau) * u + tau * q.max(axis=-1)
        diff = u_new - u
        if float(diff.max() - diff.min()) < stop:
            return q, i + 1, True
        u = u_new - u_new.min()
    return q, max_iter, False


_WARM = False


def warm_up() -> None:
    """Load (or compile) the compiled kernels the planners use, once per process.

    Calls each on a two-state problem, so that a timed run that follows measures steady-state
    planning, not numba's one-off loading of its on-disk cache (about 0.4 s per process) or
    its first compilation. Does nothing without numba, or after the first call.
    """
    global _WARM
    if _WARM or optimistic._load_kernels() is None:
        _WARM = True
        return
    P = np.full((4, 2), 0.5)
    r = np.zeros(4)
    fixed = np.zeros(4, np.bool_)
    for kind, kw in (("linear", {}), ("linear", {"w": np.zeros(4), "v_extra": 1.0}),
                     ("mbie", {"half": np.full(4, 0.1)})):  # fmt: skip
        iterate(Backup(kind, P, r, 0.5, 2, 2, fixed=fixed, fixed_value=1.0, **kw), np.zeros(2),
                1e-6, 1000, "warm_up")  # fmt: skip
    extended_value_iteration(P, r, np.full(4, 0.1), 1e-3, 1.0, 1000, 2, 2)
    optimistic.expectation_rows(P, np.zeros(2), np.full(4, 0.1))
    _WARM = True
