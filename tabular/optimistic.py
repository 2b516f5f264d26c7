r"""The optimistic transition of MBIE (thesis Eq. 6.1) and its pessimistic twin.

For a next-state distribution :math:`\hat p` (a row ``p_hat[s, a]`` of an empirical model),
values :math:`v` and an **L1** radius :math:`\epsilon_T` (total variation is ``eps_t / 2``),

.. math:: \tilde p = \arg\max_{p \in \Delta_S,\ \|p - \hat p\|_1 \le \epsilon_T} p \cdot v
   \qquad \text{(thesis Eq. 6.1; Strehl and Littman 2008, Sec. 3.1.1).}

In code: add ``delta = min(eps_t / 2, 1 - p_hat[b])`` to the best state ``b`` and remove the
same amount from the other states in increasing order of ``v``, each down to zero at most. The
optimal value is then ``p_hat @ v + sum_i take_i * (v[b] - v[i])``, which is what
:func:`optimistic_expectation` computes without materialising ``p``.

Ties. ``v`` is sorted once with a stable sort; the best state is the *last* state of that
order (the highest index among the maximisers of ``v``) and mass is removed walking the order
from the front (lowest value first, lowest index first among equal values). With an absorbing
V_MAX state (index ``S``, see ``v_max``) this makes the V_MAX state the best one whenever
``v_max >= max(v)``, ties included.

Methods (the ``method`` argument of every function here):

``"sort"`` (default)
    The greedy rule above: one stable sort of ``v`` (shared by all rows), then one pass per
    row. Uses the compiled numba kernels of :mod:`tabular._kernels` (numba is a dependency),
    the pure numpy path when numba is not importable.
``"sort-numpy"``, ``"sort-numba"``
    Force one of the two implementations of ``"sort"`` (``"sort-numba"`` raises
    ``ModuleNotFoundError`` without numba). They agree to rounding: the dot products are summed
    in different orders. Sparse transitions always use the numpy path. numba is a dependency
    of the package; where it cannot be installed (or with ``SIMLEMMA_NO_NUMBA=1``) ``"sort"``
    selects the numpy path automatically.
``"highs"``, ``"cvxpy"``
    Oracles for the tests, not for production: one linear program per row, solved by
    ``scipy.optimize.linprog(method="highs")`` or by cvxpy (Clarabel), with the solver status
    checked (``RuntimeError`` naming the row on failure). Both solve the L1 ball with an
    auxiliary ``d >= |p - p_hat|``: maximise ``v @ p`` subject to ``p >= 0``,
    ``sum(p) = sum(p_hat)`` (1 within :data:`tabular.PROB_ATOL`; using the row's own sum
    keeps ``eps_t = 0`` feasible), ``-d <= p - p_hat <= d`` and ``sum(d) <= eps_t``. Both
    run with feasibility tolerances of 1e-10 or tighter (HiGHS's default, 1e-7, lets the
    optimum overshoot the L1 budget and the value by ~1e-8).

Sparse models. ``p_hat`` may be a ``scipy.sparse`` matrix or array of shape ``(N, S)`` (rows
are the flattened ``(s, a)`` pairs): the expectation is a dense ``(N,)`` array and the
transition a CSR matrix whose rows may gain the best state outside their support. Cost
``O(nnz + S log S)``: the order of ``v`` is shared, and each row's support is sorted by its
rank in that order.

Validation happens once, at these public functions: non-finite or negative entries, rows not
summing to 1 within :data:`tabular.PROB_ATOL`, shape mismatches, ``eps_t`` outside ``[0, 2]``
and unknown methods raise ``ValueError`` (``TypeError`` for non-numeric input) naming the
argument and the value. The numba path checks the rows inside its fused pass and re-runs the
numpy checks (for the exact message) only when a row fails.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike

from ._lp_oracles import Row, solve_cvxpy, solve_highs
from ._validation import PROB_ATOL, as_float_array, check_distribution_rows, check_eps_t

__all__ = [
    "METHODS",
    "optimistic_transition",
    "pessimistic_transition",
    "optimistic_expectation",
    "pessimistic_expectation",
    "numba_available",
]

#: Values accepted by the ``method`` argument.
METHODS = ("sort", "sort-numpy", "sort-numba", "highs", "cvxpy")

_KERNELS: Any = None
_KERNELS_TRIED = False


def numba_available() -> bool:
    """Whether the compiled kernels (numba) can be used by ``method="sort"``."""
    return _load_kernels() is not None


#: Set this environment variable to a non-empty value other than ``0`` to run the pure-numpy
#: paths even when numba is installed (what a platform without numba gets automatically).
NO_NUMBA_ENV = "SIMLEMMA_NO_NUMBA"


def _load_kernels() -> Any:
    """The compiled kernels (:mod:`tabular._kernels`), or ``None`` when numba is missing or
    disabled by :data:`NO_NUMBA_ENV`; decided once per process."""
    global _KERNELS, _KERNELS_TRIED
    if not _KERNELS_TRIED:
        _KERNELS_TRIED = True
        if os.environ.get(NO_NUMBA_ENV, "").strip() not in ("", "0"):
            _KERNELS = None
            return None
        try:
            from . import _kernels
        except ImportError:
            _KERNELS = None
        else:
            _KERNELS = _kernels
    return _KERNELS


def _check_method(method: object) -> str:
    if not isinstance(method, str) or method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    return method


def _kernels_for(method: str) -> Any:
    """The numba kernel module for a ``sort`` method, or ``None`` for the numpy path."""
    if method == "sort-numpy":
        return None
    k = _load_kernels()
    if k is None and method == "sort-numba":
        raise ModuleNotFoundError(
            "method='sort-numba' needs numba, which is not importable or is disabled by "
            f"{NO_NUMBA_ENV} (pip install numba); use method='sort' or 'sort-numpy'"
        )
    return k


# --------------------------------------------------------------------------------------------
# Boundary checks
# --------------------------------------------------------------------------------------------


def _float_array(x: object, name: str) -> np.ndarray:
    """``x`` as float64 without the finiteness pass (the fused kernels check rows themselves)."""
    if isinstance(x, (str, bytes)):
        raise TypeError(f"{name} must be numeric, got a string {x!r}")
    try:
        return np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be numeric, got {type(x).__name__} {x!r}") from exc


def _check_dense_rows(p: object, name: str = "p_hat") -> None:
    check_distribution_rows(as_float_array(p, name), name)


def _check_scalar(x: object, name: str) -> float:
    arr = as_float_array(x, name)
    if arr.ndim != 0:
        raise ValueError(f"{name} must be a scalar, got an array of shape {arr.shape}")
    return float(arr)


def _sparse_csr(p_hat: Any, name: str = "p_hat") -> sp.csr_matrix:
    if p_hat.ndim != 2:
        raise ValueError(f"a sparse {name} must have shape (N, S), got shape {p_hat.shape}")
    if not (np.issubdtype(p_hat.dtype, np.number) or p_hat.dtype == bool) or np.issubdtype(
        p_hat.dtype, np.complexfloating
    ):
        raise TypeError(f"{name} must be real-valued, got dtype {p_hat.dtype}")
    P = sp.csr_matrix(p_hat)
    if P.dtype != np.float64:
        P = P.astype(np.float64)
    return P


def _check_sparse_rows(P: sp.csr_matrix, name: str = "p_hat") -> None:
    """The checks of :func:`tabular._validation.check_distribution_rows` for CSR rows."""
    data = P.data

    def where(k: int) -> str:
        row = int(np.searchsorted(P.indptr, k, side="right") - 1)
        return f"{name}[{row}, {int(P.indices[k])}]"

    finite = np.isfinite(data)
    if not np.all(finite):
        k = int(np.argmin(finite))
        raise ValueError(f"{where(k)} = {data[k].item()!r} is not finite")
    neg = data < 0
    if np.any(neg):
        k = int(np.argmax(neg))
        raise ValueError(f"{where(k)} = {data[k].item()!r} is negative")
    sums = P @ np.ones(P.shape[1])
    bad = np.abs(sums - 1.0) > PROB_ATOL
    if np.any(bad):
        r = int(np.argmax(bad))
        raise ValueError(
            f"row {name}[{r}] sums to {sums[r].item()!r}, expected 1.0 within {PROB_ATOL:g}"
        )


@dataclass
class _Plan:
    """Validated, flattened inputs and the sort of ``v`` (internal)."""

    lead: tuple[int, ...]
    S: int
    width: int  # S, or S + 1 with the absorbing V_MAX state
    p: Any  # (N, S) C-contiguous float64, or a CSR matrix
    v: np.ndarray  # (S,) shared, or (N, S) per row
    half: np.ndarray  # (N,) eps_t / 2
    order: np.ndarray  # (S,) or (N, S) stable ascending order of v
    n_walk: Any  # int or (N,) int64: positions of `order` the walk may visit
    vb: Any  # float or (N,) value of the state receiving the mass
    bcol: Any  # int or (N,) column receiving the mass (S for the V_MAX state)
    v_extra: float | None
    source: Any  # the user's p_hat (for error messages on the fused path)
    half_scale: float = 1.0  # the compiled sparse path receives eps_t and this factor 0.5

    @property
    def n_rows(self) -> int:
        return self.half.shape[0]

    @property
    def shared(self) -> bool:
        return self.v.ndim == 1


def _plan(
    p_hat: object,
    v: object,
    eps_t: object,
    v_extra: object,
    *,
    sign: float,
    extra_name: str,
    check_rows: bool,
    need_order: bool = True,
) -> _Plan:
    """Validate everything but (when ``check_rows`` is false) the rows of a dense ``p_hat``.

    ``sign = -1`` negates ``v`` and ``v_extra`` (the pessimistic twin), after their checks.
    """
    sparse = sp.issparse(p_hat)
    if sparse:
        p = _sparse_csr(p_hat)
        if check_rows:
            _check_sparse_rows(p)
    else:
        p = as_float_array(p_hat, "p_hat") if check_rows else _float_array(p_hat, "p_hat")
        if p.ndim == 0:
            raise ValueError("p_hat must have at least one axis (next states last), got a scalar")
    S = p.shape[-1]
    if S == 0:
        raise ValueError(f"p_hat must have at least one next state, got shape {p.shape}")
    vv = as_float_array(v, "v")
    if vv.ndim == 0 or vv.shape[-1] != S:
        raise ValueError(
            f"v must have shape (S,) or (..., S) with S = {S} next states of p_hat "
            f"(shape {p.shape}), but the shape of v is {vv.shape}"
        )
    if sparse and vv.ndim != 1:
        raise ValueError(f"v must have shape (S,) = ({S},) when p_hat is sparse, got {vv.shape}")
    eps = check_eps_t(eps_t)
    vx = None if v_extra is None else _check_scalar(v_extra, extra_name)
    try:
        lead = np.broadcast_shapes(p.shape[:-1], vv.shape[:-1], eps.shape)
    except ValueError:
        lead = None
    if lead is None or (sparse and lead != p.shape[:-1]):
        raise ValueError(
            f"the leading shapes do not broadcast to p_hat's: p_hat {p.shape} (rows "
            f"{p.shape[:-1]}), v {vv.shape} (rows {vv.shape[:-1]}), eps_t {eps.shape}"
        )
    if not sparse and check_rows:
        check_distribution_rows(p, "p_hat")
    return _flat_plan(lead, p, vv, eps, vx, sign, p_hat, need_order=need_order)


def _flat_plan(
    lead: tuple[int, ...],
    p: Any,
    vv: np.ndarray,
    eps: np.ndarray,
    vx: float | None,
    sign: float,
    source: Any,
    *,
    need_order: bool = True,
) -> _Plan:
    """Broadcast validated arrays to the leading shape ``lead``, flatten the rows, and plan."""
    S = p.shape[-1]
    N = math.prod(lead)
    if sp.issparse(p) and not need_order:
        # The compiled sparse kernel halves eps_t itself: no N-sized temporary here.
        half = np.ascontiguousarray(np.broadcast_to(eps, lead).reshape(N))
        plan = _order_plan(lead, p, vv if sign == 1.0 else -vv,
                           half, None if vx is None else sign * vx, source, need_order=False)
        plan.half_scale = 0.5
        return plan
    half = 0.5 * np.broadcast_to(eps, lead).reshape(N)
    if not sp.issparse(p):
        p = np.ascontiguousarray(np.broadcast_to(p, (*lead, S)).reshape(N, S))
    vv = vv if sign == 1.0 else -vv
    vx = None if vx is None else sign * vx
    if vv.ndim != 1:
        vv = np.ascontiguousarray(np.broadcast_to(vv, (*lead, S)).reshape(N, S))
    return _order_plan(lead, p, vv, half, vx, source, need_order=need_order)


def _best_index(v: np.ndarray) -> int:
    """The last state of the stable ascending order of ``v`` (the highest index among its
    maximisers), in ``O(S)``."""
    return v.shape[0] - 1 - int(np.argmax(v[::-1]))


def _order_plan(
    lead: tuple[int, ...],
    p: Any,
    vv: np.ndarray,
    half: np.ndarray,
    vx: float | None,
    source: Any,
    *,
    need_order: bool = True,
) -> _Plan:
    """The plan of trusted, flattened inputs: the stable order of ``v`` and the state that
    receives the mass. ``need_order=False`` (the compiled sparse path) skips the sort."""
    S = p.shape[-1]
    N = half.shape[0]
    if vv.ndim == 1:
        if need_order:
            order = np.argsort(vv, kind="stable")
            best = int(order[-1])
        else:
            order = np.empty(0, np.int64)
            best = _best_index(vv)
        if vx is not None and vx >= vv[best]:
            n_walk, vb, bcol = S, vx, S
        else:
            n_walk, vb, bcol = S - 1, float(vv[best]), best
    else:
        order = np.argsort(vv, axis=1, kind="stable")
        best = order[:, -1]
        vbest = vv[np.arange(N), best]
        use = np.zeros(N, bool) if vx is None else vx >= vbest
        n_walk = np.where(use, S, S - 1).astype(np.int64)
        vb = np.where(use, vx if vx is not None else 0.0, vbest)
        bcol = np.where(use, S, best).astype(np.int64)
    width = S + (vx is not None)
    return _Plan(lead, S, width, p, vv, half, order, n_walk, vb, bcol, vx, source)


# --------------------------------------------------------------------------------------------
# Pure numpy path
# --------------------------------------------------------------------------------------------


def _walk_blocks(
    rem: np.ndarray, mass_at: Callable[[np.ndarray, int, int], tuple[np.ndarray, Any]], n_pos: int
) -> Iterator[tuple[np.ndarray, Any, np.ndarray]]:
    """Greedy removal, vectorised over rows, in blocks of walk positions of doubling width.

    ``rem (N,)`` is the mass each row still has to remove (updated in place);
    ``mass_at(rows, lo, hi)`` returns the masses ``(len(rows), hi - lo)`` at walk positions
    ``lo:hi`` of those rows and a key the caller uses to locate them. Yields
    ``(rows, key, take)``: ``take = min(mass, rem - mass already taken before it)`` (clipped at
    zero), the sequential rule evaluated with a cumulative sum inside the block. Rows leave the
    walk once ``rem`` is used up, so the cost follows the states actually visited.
    """
    active = np.flatnonzero(rem > 0)
    lo, width = 0, 16
    while active.size and lo < n_pos:
        hi = min(n_pos, lo + width)
        m, key = mass_at(active, lo, hi)
        cum = np.cumsum(m, axis=1)
        before = np.zeros_like(cum)
        before[:, 1:] = cum[:, :-1]
        r = rem[active]
        take = np.minimum(m, np.maximum(r[:, None] - before, 0.0))
        yield active, key, take
        left = r - cum[:, -1]
        done = left <= 0
        rem[active] = np.where(done, 0.0, left)
        active = active[~done]
        lo, width = hi, 2 * width


def _dense_mass_at(plan: _Plan) -> Callable[[np.ndarray, int, int], tuple[np.ndarray, Any]]:
    p, order = plan.p, plan.order
    if plan.shared:

        def mass_at(rows: np.ndarray, lo: int, hi: int) -> tuple[np.ndarray, Any]:
            cols = order[lo:hi]
            return p[rows[:, None], cols], cols

    else:

        def mass_at(rows: np.ndarray, lo: int, hi: int) -> tuple[np.ndarray, Any]:
            cols = order[rows, lo:hi]
            m = p[rows[:, None], cols]
            inside = np.arange(lo, hi)[None, :] < plan.n_walk[rows, None]
            return np.where(inside, m, 0.0), cols

    return mass_at


def _dense_n_pos(plan: _Plan) -> int:
    return int(plan.n_walk) if plan.shared else plan.S


def _dense_expectation_numpy(plan: _Plan) -> np.ndarray:
    p, v = plan.p, plan.v
    out = p @ v if plan.shared else np.einsum("ns,ns->n", p, v)
    acc = np.zeros(plan.n_rows)
    for rows, cols, take in _walk_blocks(
        plan.half.copy(), _dense_mass_at(plan), _dense_n_pos(plan)
    ):
        if plan.shared:
            w = plan.vb - v[cols]
        else:
            w = plan.vb[rows, None] - v[rows[:, None], cols]
        acc[rows] += (take * w).sum(axis=1)
    return out + acc


def _dense_transition_numpy(plan: _Plan) -> np.ndarray:
    N, S = plan.n_rows, plan.S
    out = np.zeros((N, plan.width))
    out[:, :S] = plan.p
    removed = np.zeros(N)
    for rows, cols, take in _walk_blocks(
        plan.half.copy(), _dense_mass_at(plan), _dense_n_pos(plan)
    ):
        out[rows[:, None], cols] -= take
        removed[rows] += take.sum(axis=1)
    out[np.arange(N), plan.bcol] += removed
    return out


def _sparse_sorted(plan: _Plan) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Each CSR row's entries reordered by the rank of their column in the order of ``v``.

    Returns ``(data, cols, start, length)`` of the reordered entries. Sorting positions
    (stored as exact float64 integers) with scipy's per-row index sort is ``O(nnz log k)``.
    """
    P = plan.p
    rank = np.empty(plan.S, np.int64)
    rank[plan.order] = np.arange(plan.S)
    pos = sp.csr_matrix(
        (np.arange(P.nnz, dtype=np.float64), rank[P.indices], P.indptr), shape=P.shape
    )
    pos.has_sorted_indices = False
    pos.sort_indices()
    perm = pos.data.astype(np.int64)
    return P.data[perm], P.indices[perm], P.indptr[:-1], np.diff(P.indptr)


def _sparse_walk(plan: _Plan) -> tuple[np.ndarray, np.ndarray, Iterator[Any]]:
    data, cols, start, length = _sparse_sorted(plan)
    movable = np.where(cols == plan.bcol, 0.0, data)

    def mass_at(rows: np.ndarray, lo: int, hi: int) -> tuple[np.ndarray, Any]:
        j = np.arange(lo, hi)[None, :]
        valid = j < length[rows, None]
        idx = np.where(valid, start[rows, None] + j, 0)
        return np.where(valid, movable[idx], 0.0), (idx, valid)

    n_pos = int(length.max(initial=0))
    return data, cols, _walk_blocks(plan.half.copy(), mass_at, n_pos)


def _sparse_expectation_numpy(plan: _Plan) -> np.ndarray:
    out = plan.p @ plan.v
    if plan.p.nnz == 0:
        return out
    _, cols, blocks = _sparse_walk(plan)
    for rows, (idx, _), take in blocks:
        out[rows] += (take * (plan.vb - plan.v[cols[idx]])).sum(axis=1)
    return out


def _sparse_transition_numpy(plan: _Plan) -> sp.csr_matrix:
    N = plan.n_rows
    P = plan.p
    if P.nnz == 0:
        return sp.csr_matrix((N, plan.width))
    data, cols, blocks = _sparse_walk(plan)
    data = data.copy()
    removed = np.zeros(N)
    for rows, (idx, valid), take in blocks:
        data[idx[valid]] -= take[valid]
        removed[rows] += take.sum(axis=1)
    rows_e = np.repeat(np.arange(N), np.diff(P.indptr))
    gained = np.flatnonzero(removed > 0)
    out = sp.csr_matrix(
        (
            np.concatenate([data, removed[gained]]),
            (
                np.concatenate([rows_e, gained]),
                np.concatenate([cols, np.full(gained.size, plan.bcol)]),
            ),
        ),
        shape=(N, plan.width),
    )
    out.sum_duplicates()
    out.eliminate_zeros()
    return out


# --------------------------------------------------------------------------------------------
# Compiled path
# --------------------------------------------------------------------------------------------


def _fused_failed(plan: _Plan, bad: np.ndarray) -> None:
    """A row failed the fused check: raise the boundary check's exact message."""
    if np.any(bad):
        if sp.issparse(plan.p):
            _check_sparse_rows(plan.p)
        else:
            _check_dense_rows(plan.source)


def _launch(K: Any, name: str, size: int, n_rows: int, *args: Any) -> None:
    """Run kernel ``name`` over ``n_rows`` rows: serially, or in parallel chunks when the
    input (``size`` entries) is past the measured break-even (:func:`_kernels.chunks`)."""
    serial, parallel = K.KERNELS[name]
    n_chunks = K.chunks(size, n_rows)
    if n_chunks > 1:
        parallel(*args, n_chunks)
    else:
        serial(*args, 0, n_rows)


def _dense_expectation_numba(K: Any, plan: _Plan) -> tuple[np.ndarray, np.ndarray]:
    """Values of every row and the rows that failed the fused check."""
    N = plan.n_rows
    out = np.empty(N)
    bad = np.zeros(N, np.bool_)
    if plan.shared:
        vs = plan.v[plan.order]
        name = "dense_expectation"
    else:
        vs = np.take_along_axis(plan.v, plan.order, axis=1)
        name = "dense_expectation_rows"
    _launch(
        K, name, plan.p.size, N,
        plan.p, plan.v, vs, plan.order, plan.n_walk, plan.vb, plan.half, out, bad,
    )  # fmt: skip
    return out, bad


def _dense_transition_numba(K: Any, plan: _Plan) -> np.ndarray:
    out = np.zeros((plan.n_rows, plan.width))
    name = "dense_transition" if plan.shared else "dense_transition_rows"
    _launch(
        K, name, plan.p.size, plan.n_rows,
        plan.p, plan.order, plan.n_walk, plan.bcol, plan.half, out,
    )  # fmt: skip
    return out


def _sparse_expectation_numba(K: Any, plan: _Plan) -> tuple[np.ndarray, np.ndarray]:
    P = plan.p
    N = plan.n_rows
    out = np.empty(N)
    bad = np.zeros(N, np.bool_)
    if N == 0:
        return out, bad
    bcol = -1 if plan.bcol == plan.S else int(plan.bcol)
    _launch(
        K, "sparse_expectation", P.nnz, N,
        P.indptr, P.indices, P.data, plan.v, bcol, float(plan.vb), plan.half, plan.half_scale,
        out, bad,
    )  # fmt: skip
    return out, bad


# --------------------------------------------------------------------------------------------
# Trusted entry points for the package's own loops (no validation)
# --------------------------------------------------------------------------------------------


def _trusted_kernels(numba_ok: bool = True) -> Any:
    return _load_kernels() if numba_ok else None


def expectation_rows(
    p: np.ndarray,
    v: np.ndarray,
    half: np.ndarray,
    v_extra: float | None = None,
    *,
    sign: float = 1.0,
    use_numba: bool = True,
) -> np.ndarray:
    """Trusted :func:`optimistic_expectation` (``sign = -1``: the pessimistic one) of rows.

    For the package's fixed-point loops, which validate once at their public entry: ``p`` is
    ``(N, S)`` C-contiguous float64 with valid rows (or a CSR matrix of them), ``v`` ``(S,)``
    finite float64, ``half (N,)`` the half-radii ``eps_t / 2`` in ``[0, 1]``. Nothing is
    checked or copied; the result equals the public function's on the same inputs.
    """
    K = _trusted_kernels(use_numba)
    sparse = sp.issparse(p)
    vv = v if sign == 1.0 else -v
    vx = None if v_extra is None else sign * v_extra
    plan = _order_plan(
        (half.shape[0],), p, vv, half, vx, p, need_order=K is None or not sparse
    )
    if K is None:
        out = _sparse_expectation_numpy(plan) if sparse else _dense_expectation_numpy(plan)
    elif sparse:
        out = _sparse_expectation_numba(K, plan)[0]
    else:
        out = _dense_expectation_numba(K, plan)[0]
    return out if sign == 1.0 else -out


def expectation_checked(
    p: np.ndarray, v: np.ndarray, eps_t: np.ndarray, v_extra: float | None = None
) -> np.ndarray:
    """:func:`optimistic_expectation` of arrays the caller has validated (dense ``p (..., S)``
    with valid rows, ``v (S,)`` or broadcastable ``(..., S)``, ``eps_t`` in ``[0, 2]``
    broadcastable to ``p.shape[:-1]``): the public backups' path, so that they validate once."""
    lead = np.broadcast_shapes(p.shape[:-1], v.shape[:-1], eps_t.shape)
    plan = _flat_plan(lead, p, v, eps_t, v_extra, 1.0, p)
    K = _load_kernels()
    out = _dense_expectation_numpy(plan) if K is None else _dense_expectation_numba(K, plan)[0]
    return out.reshape(plan.lead)[()]


def transition_rows(
    p: np.ndarray,
    v: np.ndarray,
    half: np.ndarray,
    v_extra: float | None = None,
    *,
    sign: float = 1.0,
    use_numba: bool = True,
) -> np.ndarray:
    """Trusted :func:`optimistic_transition` of dense rows ``p (N, S)`` (``sign = -1``: the
    pessimistic one); inputs as for :func:`expectation_rows`. Returns ``(N, W)``."""
    K = _trusted_kernels(use_numba)
    vv = v if sign == 1.0 else -v
    vx = None if v_extra is None else sign * v_extra
    plan = _order_plan((half.shape[0],), p, vv, half, vx, p)
    return _dense_transition_numpy(plan) if K is None else _dense_transition_numba(K, plan)


# --------------------------------------------------------------------------------------------
# LP oracles (tabular._lp_oracles): the rows they solve
# --------------------------------------------------------------------------------------------


def _lp_rows(plan: _Plan) -> Iterator[Row]:
    """Per row: its label, the (augmented) ``p_hat`` row and ``v`` row, and ``eps_t``."""
    P = plan.p.toarray() if sp.issparse(plan.p) else plan.p
    S, W = plan.S, plan.width
    for n in range(plan.n_rows):
        p = np.zeros(W)
        p[:S] = P[n]
        v = np.empty(W)
        v[:S] = plan.v if plan.shared else plan.v[n]
        if W > S:
            v[S] = plan.v_extra
        idx = np.unravel_index(n, plan.lead) if plan.lead else ()
        label = "p_hat" + (f"[{', '.join(str(int(i)) for i in idx)}]" if idx else "")
        yield label, p, v, 2.0 * float(plan.half[n])


# --------------------------------------------------------------------------------------------
# Public functions
# --------------------------------------------------------------------------------------------


def _expectation(p_hat, v, eps_t, method, v_extra, sign, extra_name):
    method = _check_method(method)
    K = _kernels_for(method) if method.startswith("sort") else None
    sparse_fused = K is not None and sp.issparse(p_hat)
    plan = _plan(
        p_hat, v, eps_t, v_extra, sign=sign, extra_name=extra_name, check_rows=K is None,
        need_order=not sparse_fused,
    )  # fmt: skip
    if method == "highs":
        out = solve_highs(_lp_rows(plan), plan.n_rows, plan.width)[0]
    elif method == "cvxpy":
        out = solve_cvxpy(_lp_rows(plan), plan.n_rows, plan.width)[0]
    elif K is None:
        sparse = sp.issparse(plan.p)
        out = _sparse_expectation_numpy(plan) if sparse else _dense_expectation_numpy(plan)
    else:
        fused = _sparse_expectation_numba if sp.issparse(plan.p) else _dense_expectation_numba
        out, bad = fused(K, plan)
        _fused_failed(plan, bad)
    if sign != 1.0:
        out = -out
    return out if sp.issparse(plan.p) else out.reshape(plan.lead)[()]


def _transition(p_hat, v, eps_t, method, v_extra, sign, extra_name):
    method = _check_method(method)
    K = _kernels_for(method) if method.startswith("sort") else None
    plan = _plan(p_hat, v, eps_t, v_extra, sign=sign, extra_name=extra_name, check_rows=True)
    sparse = sp.issparse(plan.p)
    if method in ("highs", "cvxpy"):
        solve = solve_highs if method == "highs" else solve_cvxpy
        out = solve(_lp_rows(plan), plan.n_rows, plan.width)[1]
        if sparse:
            out = sp.csr_matrix(out)
    elif sparse:
        out = _sparse_transition_numpy(plan)
    else:
        out = _dense_transition_numpy(plan) if K is None else _dense_transition_numba(K, plan)
    if sparse:
        return sp.csr_array(out) if isinstance(p_hat, sp.sparray) else out
    return out.reshape(*plan.lead, plan.width)


_SHAPES = """
    Parameters
    ----------
    p_hat : (..., S) array_like, or (N, S) scipy.sparse matrix or array
        Estimated next-state distributions, next state last; every row non-negative and
        summing to 1 within :data:`tabular.PROB_ATOL`. Sparse rows are the flattened
        ``(s, a)`` pairs of a model.
    v : (S,) or (..., S) array_like
        Values of the next states, shared by all rows (the fast case: sorted once) or one
        vector per row, broadcast against ``p_hat``. ``(S,)`` only for a sparse ``p_hat``.
    eps_t : float or array_like broadcastable to the leading shape ``(...)``
        **L1** radius of the confidence set, in ``[0, 2]`` (total variation is
        ``eps_t / 2``); values outside ``[0, 2]`` raise ``ValueError``. ``eps_t = 2`` allows
        every distribution.
    method : {"sort", "sort-numpy", "sort-numba", "highs", "cvxpy"}, optional
        ``"sort"`` (default) is the exact greedy rule; the LPs are test oracles (see the
        module docstring).
"""


def optimistic_transition(
    p_hat: ArrayLike | sp.spmatrix,
    v: ArrayLike,
    eps_t: ArrayLike,
    *,
    method: str = "sort",
    v_max: float | None = None,
) -> np.ndarray | sp.csr_matrix:
    r"""The maximiser of ``p @ v`` over the L1 ball of radius ``eps_t`` around ``p_hat``.

    Thesis Eq. 6.1 (MBIE's optimistic transition; Strehl and Littman 2008, Sec. 3.1.1):

    .. math:: \tilde p = \arg\max_{p \in \Delta,\ \|p - \hat p\|_1 \le \epsilon_T} p \cdot v

    In code: with ``b`` the best state (the last of the stable ascending order of ``v``, i.e.
    the highest index among the maximisers), ``p = p_hat.copy()``; walk the other states in
    increasing ``v`` (lowest index first among equal values) removing ``min(p[i], rem)`` from
    each until ``rem = eps_t / 2`` is used up or the states are empty; add what was removed,
    ``min(eps_t / 2, 1 - p_hat[b])``, to ``p[b]``.

    Why greedy is optimal: with ``w_i = v[b] - v[i] >= 0``, ``p @ v = v[b] sum(p) -
    sum_{i != b} p_i w_i``. Lowering any ``p_i > p_hat_i`` (``i != b``) to ``p_hat_i`` and
    giving the excess to ``b`` keeps ``p`` a distribution, cannot increase the L1 distance
    (each unit moved removes one unit of ``|p_i - p_hat_i|`` and adds at most one to
    ``|p_b - p_hat_b|``) and cannot lower the value, so some optimum only takes amounts
    ``r_i in [0, p_hat_i]`` from states ``i != b`` and adds ``r = sum r_i`` to ``b``, at L1
    cost ``2 r <= eps_t``. For a fixed ``r`` the gain ``sum r_i w_i`` is a fractional
    knapsack, maximised by taking from the largest ``w_i`` (lowest ``v_i``) first, and it is
    non-decreasing in ``r`` since ``w >= 0``; hence ``r = min(eps_t / 2, 1 - p_hat_b)``.
    {shapes}
    v_max : float, optional
        Value of an absorbing V_MAX state appended as next state ``S`` with ``p_hat = 0``
        (thesis footnote 2 of Sec. 6.1.3: the thesis's MBIE moves the ``eps_t / 2`` to a state
        of value exactly V_MAX). The result is the exact maximiser over the augmented ball,
        shape ``(..., S + 1)``. When ``v_max >= max(v)`` (the thesis's premise: V_MAX bounds
        every value) the V_MAX state is the best, so it receives ``min(eps_t / 2, 1)`` and the
        lowest-value states give it up. When ``v_max < max(v)`` the V_MAX state is not the
        best: the mass goes to ``argmax v`` as without ``v_max`` and the last entry is 0
        (moving mass to a state of value below ``max(v)`` would not be a maximiser).

    Returns
    -------
    p : (..., S) or (..., S + 1) ndarray, or (N, S) / (N, S + 1) CSR matrix
        The maximiser for every row; rows lie in the simplex and within ``eps_t`` of
        ``p_hat``. A sparse ``p_hat`` gives a CSR result (a ``csr_array`` for sparse-array
        input) in which a row may gain the best state outside its support. For the LP methods,
        the solver's maximiser (one of them, when several exist).

    Examples
    --------
    >>> optimistic_transition([0.5, 0.3, 0.2], [0.0, 1.0, 2.0], 0.4)
    array([0.3, 0.3, 0.4])
    """
    return _transition(p_hat, v, eps_t, method, v_max, 1.0, "v_max")


def pessimistic_transition(
    p_hat: ArrayLike | sp.spmatrix,
    v: ArrayLike,
    eps_t: ArrayLike,
    *,
    method: str = "sort",
    v_min: float | None = None,
) -> np.ndarray | sp.csr_matrix:
    r"""The minimiser of ``p @ v`` over the L1 ball of radius ``eps_t`` around ``p_hat``.

    The pessimistic twin of :func:`optimistic_transition` (the inner problem of robust
    evaluation over ``(s, a)``-rectangular L1 balls):

    .. math:: \arg\min_{\|p - \hat p\|_1 \le \epsilon_T} p \cdot v
       = \arg\max_{\|p - \hat p\|_1 \le \epsilon_T} p \cdot (-v).

    In code: ``optimistic_transition(p_hat, -v, eps_t, v_max=-v_min)``, i.e. the same greedy
    rule reversed: add up to ``eps_t / 2`` to the worst state (the highest index among the
    minimisers of ``v``) and remove it from the highest-value states first (lowest index
    first among equal values).
    {shapes}
    v_min : float, optional
        Value of an absorbing state appended as next state ``S`` (for example 0, or
        ``-V_MAX``); it receives the mass when ``v_min <= min(v)``.

    Returns
    -------
    p : (..., S) or (..., S + 1) ndarray, or CSR matrix for a sparse ``p_hat``

    Examples
    --------
    >>> pessimistic_transition([0.5, 0.3, 0.2], [0.0, 1.0, 2.0], 0.4)
    array([0.7, 0.3, 0. ])
    """
    return _transition(p_hat, v, eps_t, method, v_min, -1.0, "v_min")


def optimistic_expectation(
    p_hat: ArrayLike | sp.spmatrix,
    v: ArrayLike,
    eps_t: ArrayLike,
    *,
    method: str = "sort",
    v_max: float | None = None,
) -> np.ndarray | np.float64:
    r"""The optimistic expected next value ``max p @ v`` over the L1 ball, for every row.

    The value of thesis Eq. 6.1, the term MBIE's backup (Eq. 6.2) needs, without
    materialising the maximiser:

    .. math:: \max_{\|p - \hat p\|_1 \le \epsilon_T} p \cdot v
       = \hat p \cdot v + \sum_i \mathrm{take}_i\,(v_b - v_i),

    where ``take_i`` are the amounts :func:`optimistic_transition` removes (from the
    lowest-value states) and ``b`` is the state receiving them. In code, per row: the dot
    product, then the walk over the lowest-value states with positive mass until
    ``eps_t / 2`` is used up. It equals ``(optimistic_transition(...) * v).sum(-1)`` (with
    ``v_max`` appended to ``v`` when given).
    {shapes}
    v_max : float, optional
        Value of an absorbing V_MAX state (see :func:`optimistic_transition`); with
        ``v_max >= max(v)`` the row's value is ``p_hat @ v + sum_i take_i (v_max - v_i)``
        with ``min(eps_t / 2, 1)`` removed in total.

    Returns
    -------
    value : (...) ndarray (a float64 scalar for a single row), or (N,) ndarray for a sparse
        ``p_hat``.

    Examples
    --------
    >>> float(optimistic_expectation([0.5, 0.3, 0.2], [0.0, 1.0, 2.0], 0.4))
    1.1
    """
    return _expectation(p_hat, v, eps_t, method, v_max, 1.0, "v_max")


def pessimistic_expectation(
    p_hat: ArrayLike | sp.spmatrix,
    v: ArrayLike,
    eps_t: ArrayLike,
    *,
    method: str = "sort",
    v_min: float | None = None,
) -> np.ndarray | np.float64:
    r"""The pessimistic expected next value ``min p @ v`` over the L1 ball, for every row.

    In code: ``-optimistic_expectation(p_hat, -v, eps_t, v_max=-v_min)`` (see
    :func:`pessimistic_transition`).
    {shapes}
    v_min : float, optional
        Value of an absorbing low state appended as next state ``S``.

    Returns
    -------
    value : (...) ndarray (a float64 scalar for a single row), or (N,) ndarray for a sparse
        ``p_hat``.

    Examples
    --------
    >>> round(float(pessimistic_expectation([0.5, 0.3, 0.2], [0.0, 1.0, 2.0], 0.4)), 12)
    0.3
    """
    return _expectation(p_hat, v, eps_t, method, v_min, -1.0, "v_min")


for _f in (
    optimistic_transition,
    pessimistic_transition,
    optimistic_expectation,
    pessimistic_expectation,
):
    _f.__doc__ = _f.__doc__.replace("    {shapes}\n", "\n" + _SHAPES.lstrip("\n"))
del _f
