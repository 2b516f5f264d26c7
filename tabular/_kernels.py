"""Compiled (numba) kernels of the optimistic transition and of whole fixed-point solves.

Importing this module imports numba; :mod:`tabular.optimistic` imports it lazily and falls back
to its pure-numpy path when numba is missing. The kernels trust their inputs (C-contiguous
float64 rows, a stable ascending order of ``v``, half-radii ``eps_t / 2`` already checked).

Row kernels. Each row is one fused pass: the dot product ``p_hat @ v`` (with the row sum and
minimum for the boundary check, so validation costs no extra pass over ``p_hat``), then the
walk over the lowest-value states while the row is still in cache. The walk is the sequential
rule of the numpy path: remove ``min(p[i], rem)`` from the states in the walk order until the
``rem = eps_t / 2`` still to move is used up.

Serial and parallel variants. Every row kernel exists as a serial function (rows ``lo:hi``)
and a parallel driver that splits the rows into chunks with ``prange`` and calls the *same*
serial function on each chunk. The two variants are distinct Python functions: one function
compiled both ways shared, and swapped, one on-disk cache entry (numba keys its cache by
function, not by the ``parallel`` flag), so a small input could run the parallel code. The
serial kernels are cached; the parallel drivers are not (they compile at their first use in a
process: caching ``parallel=True`` code is fragile in numba, issues #8578 and #10128), and they
are only ever called from Python, never from another compiled function. The row reductions
allow reassociation only (see ``_FM``), in one compiled row function shared by both variants,
so a row's result does not depend on the variant or the chunking: serial and parallel results
are bitwise identical.

Fixed-point kernels. :func:`fixed_point` runs a whole certified value iteration (the rule of
:func:`tabular.iteration.fixed_point_iteration`) in one compiled call, for the linear backups
(empirical, MBIE-EB, V_MAX interpolation, R-max) and for MBIE's optimistic backup; and
:func:`extended_vi` runs UCRL2's extended value iteration. Small models (the agents' replanning)
then cost microseconds instead of one Python round trip per backup.
"""

from __future__ import annotations

import os
import time

import numba
import numpy as np
from numba import njit, prange

#: Row sums must lie within this distance of 1 (the same value as ``tabular.PROB_ATOL``).
_ATOL = 1e-9

#: ``fixed_point`` status codes.
CONVERGED, NOT_CONVERGED, NOT_FINITE = 0, 1, 2

#: ``fixed_point`` backup kinds.
LINEAR, MBIE = 0, 1


# --------------------------------------------------------------------------------------------
# Row helpers
# --------------------------------------------------------------------------------------------


#: Floating-point flags of the row kernels: reassociation only, so LLVM may vectorise the
#: sums (the order of a row's sum is then fixed by the compiled code, the same in every
#: variant and every chunking); no ``nnan``/``ninf``, so NaN and infinity still propagate to
#: the checks.
_FM = {"reassoc"}

#: States per block of the optimistic walk (see :func:`_expectation_range`).
_BLOCK = 32


@njit(cache=True, inline="always")
def _walk_take(p, order, n_walk, rem, out):
    """Subtract the takes of the walk from ``out`` (a copy of ``p``); return their sum."""
    removed = 0.0
    for j in range(n_walk):
        if rem <= 0.0:
            break
        i = order[j]
        x = p[i]
        if x > 0.0:
            take = rem if x >= rem else x
            out[i] = x - take
            removed += take
            rem -= take
    return removed


@njit(cache=True, inline="always")
def _is_bad(s, neg):
    # NaN or +-inf anywhere makes the sum non-finite, so this catches them as well.
    return not (abs(s - 1.0) <= _ATOL) or neg > 0


@njit(cache=True, inline="always")
def _chunk(n, n_chunks, c):
    size = (n + n_chunks - 1) // n_chunks
    return c * size, min(n, (c + 1) * size)


# --------------------------------------------------------------------------------------------
# Row kernels: a serial function over rows lo:hi, and a parallel driver over chunks
# --------------------------------------------------------------------------------------------


@njit(cache=True, inline="always")
def _tops(vs, order, n_walk, vs_top, order_top):
    """``order_top = order[:n_walk][::-1]`` and ``vs_top`` likewise, into given buffers."""
    for t in range(n_walk):
        order_top[t] = order[n_walk - 1 - t]
        vs_top[t] = vs[n_walk - 1 - t]


@njit(cache=True, fastmath=_FM)
def _expectation_range(p, V, VS, ORD, VST, OT, NW, VB, half, out, bad, lo, hi):
    """``out[r] = max_{||q - p[r]||_1 <= 2 half[r]} q @ v`` for rows ``lo:hi``, one pass each.

    ``V``, ``VS = V[ORD]``, the stable orders ``ORD``, their reversals ``OT = ORD[:, :NW][::-1]``
    (``VST`` likewise), walk lengths ``NW`` and best values ``VB`` have one row per ``p``
    row, or a single row shared by all (the fast case). Written as one function: numba calls
    with array arguments cost ~100 ns each, more than a small row's work.

    Per row: the fused pass ``dot = p @ v`` with the row sum and the count of negative entries
    (the boundary check, ``bad[r]``, at no extra pass), then the gain
    ``sum_i take_i * (vb - v[i])``. The taken states are the lowest-value prefix of the walk
    holding ``rem = eps_t / 2`` of its mass ``T``; the rest hold ``T - rem``. For
    ``rem <= T / 2`` the walk goes up from the lowest value; otherwise it is shorter to walk the
    kept states down from the top and subtract: ``gain = (vb T - sum_walk p v) - kept`` (no
    cancellation to speak of: kept states have the smaller weights and at most the taken mass,
    so ``kept <= gain``). Each walk proceeds in blocks of :data:`_BLOCK` states, taking a whole
    block at once while its mass is below what is left to move (the two block sums vectorise),
    and walks the block that exhausts it state by state.
    """
    S = p.shape[1]
    shared = V.shape[0] == 1
    for r in range(lo, hi):
        k = 0 if shared else r
        d = 0.0
        tot = 0.0
        neg = 0
        for i in range(S):
            x = p[r, i]
            d += x * V[k, i]
            tot += x
            neg += x < 0.0
        bad[r] = not (abs(tot - 1.0) <= _ATOL) or neg > 0
        rem = half[r]
        n_walk = NW[k]
        vb = VB[k]
        gain = 0.0
        if rem > 0.0:
            if n_walk == S:  # the mass goes to the absorbing V_MAX state: all states walked
                T = tot
                pv = d
            else:
                pb = p[r, ORD[k, n_walk]]
                T = tot - pb
                pv = d - pb * vb
            if rem >= T:
                gain = vb * T - pv
            else:
                top = rem > 0.5 * T
                left = T - rem if top else rem
                acc = 0.0
                j = 0
                while j + _BLOCK <= n_walk:
                    sb = 0.0
                    ab = 0.0
                    for t in range(j, j + _BLOCK):
                        if top:
                            x = p[r, np.uint64(OT[k, t])]
                            ab += x * (vb - VST[k, t])
                        else:
                            x = p[r, np.uint64(ORD[k, t])]
                            ab += x * (vb - VS[k, t])
                        sb += x
                    if sb >= left:
                        break
                    acc += ab
                    left -= sb
                    j += _BLOCK
                while j < n_walk and left > 0.0:
                    if top:
                        x = p[r, np.uint64(OT[k, j])]
                        w = vb - VST[k, j]
                    else:
                        x = p[r, np.uint64(ORD[k, j])]
                        w = vb - VS[k, j]
                    if x >= left:
                        acc += left * w
                        break
                    acc += x * w
                    left -= x
                    j += 1
                gain = (vb * T - pv) - acc if top else acc
        out[r] = d + gain


@njit(cache=True, inline="always")
def _shared(v, vs, order, n_walk, vb):
    """One-row views and the reversed walk of a shared ``v`` (for :func:`_expectation_range`)."""
    S = v.shape[0]
    order_top = np.empty(max(n_walk, 1), np.int64)
    vs_top = np.empty(max(n_walk, 1))
    _tops(vs, order, n_walk, vs_top, order_top)
    return (v.reshape(1, S), vs.reshape(1, S), order.reshape(1, S),
            vs_top.reshape(1, -1), order_top.reshape(1, -1), np.array([n_walk]),
            np.array([vb]))  # fmt: skip


@njit(cache=True)
def dense_expectation(p, v, vs, order, n_walk, vb, half, out, bad, lo, hi):
    """Shared ``v (S,)``: ``out[r] = max p[r] @ v`` over the ball, rows ``lo:hi`` of ``p``."""
    V, VS, ORD, VST, OT, NW, VB = _shared(v, vs, order, n_walk, vb)
    _expectation_range(p, V, VS, ORD, VST, OT, NW, VB, half, out, bad, lo, hi)


@njit(cache=True)
def dense_expectation_rows(p, v, vs, order, n_walk, vb, half, out, bad, lo, hi):
    """Per-row ``v (N, S)``, ``vs = take_along_axis(v, order)``, ``order (N, S)``,
    ``n_walk (N,)`` and ``vb (N,)``."""
    N, S = v.shape
    OT = np.empty((N, S), np.int64)
    VST = np.empty((N, S))
    for r in range(lo, hi):
        _tops(vs[r], order[r], n_walk[r], VST[r], OT[r])
    _expectation_range(p, v, vs, order, VST, OT, n_walk, vb, half, out, bad, lo, hi)


@njit(cache=True)
def dense_transition(p, order, n_walk, bcol, half, out, lo, hi):
    """Shared order: write the maximiser of rows ``lo:hi`` into ``out (N, W)`` (``W >= S``)."""
    S = p.shape[1]
    for r in range(lo, hi):
        o = out[r]
        o[:S] = p[r]
        o[bcol] += _walk_take(p[r], order, n_walk, half[r], o)


@njit(cache=True)
def dense_transition_rows(p, order, n_walk, bcol, half, out, lo, hi):
    """Per-row ``order (N, S)``, ``n_walk (N,)`` and best column ``bcol (N,)``."""
    S = p.shape[1]
    for r in range(lo, hi):
        o = out[r]
        o[:S] = p[r]
        o[bcol[r]] += _walk_take(p[r], order[r], n_walk[r], half[r], o)


#: Rows with up to this many successors get the value of their walk from its dual
#: (:func:`_lowest_mass_value`, ``O(k^2)`` branch-free); up to :data:`SPARSE_SHORT`, by repeated
#: selection of the lowest remaining value; longer rows are argsorted
#: (:func:`sparse_expectation`). The crossovers were measured on rows of 3 to 32 random
#: successors (``benchmarks/sparse_walk.py``): the dual is 1.3x-2.5x faster than selection up
#: to 10 successors, and slower from about 16.
SPARSE_DUAL = 12
SPARSE_SHORT = 32


@njit(cache=True, fastmath=_FM, inline="always")
def _lowest_mass_value(key, mass, m, rem):
    """``min { q @ key : 0 <= q <= mass, sum(q) = rem }`` over the first ``m`` slots, for
    ``0 < rem < sum(mass)``: the value of the lowest ``rem`` of mass, which the optimistic walk
    removes. By LP duality it is ``max_tau [tau rem - sum_i mass_i (tau - key_i)^+]``, a
    concave piecewise-linear function of ``tau`` whose maximum lies at a breakpoint
    ``tau = key_j``; every ``tau`` gives a lower bound, so the maximum over the ``m`` keys is
    exact, whatever their order or ties (a slot of mass 0 adds a valid candidate and nothing to
    the sums). ``O(m^2)`` multiply-adds without a data-dependent branch, against the walk's
    sort or repeated selection."""
    best = -np.inf
    for j in range(m):
        t = key[j]
        s = 0.0
        for i in range(m):
            d = t - key[i]
            s += mass[i] * (d if d > 0.0 else 0.0)
        c = t * rem - s
        best = c if c > best else best
    return best


@njit(cache=True, fastmath=_FM)
def sparse_expectation(indptr, indices, data, v, bcol, vb, half, scale, out, bad, lo, hi):
    """CSR rows ``lo:hi``: the row's dot product plus the value of its optimistic walk, with
    ``scale * half[r]`` the mass to move (``scale = 0.5`` when ``half`` holds ``eps_t``).

    No global sort of ``v`` is needed: the walk visits a row's successors in increasing
    ``v``, and since successors of equal value contribute the same ``vb - v`` per unit of
    mass, the value does not depend on how ties are ordered. ``bcol`` is the column that
    receives the added mass (``-1`` for the extra V_MAX state, which no row holds) and is
    never walked.

    A row of at most :data:`SPARSE_DUAL` successors takes the walk's value from its dual,
    ``gain = rem * vb - L`` with ``L`` the value of the lowest ``rem`` of walked mass
    (:func:`_lowest_mass_value`; ``gain`` is clipped at 0, its exact sign, against rounding).
    A longer short row (at most :data:`SPARSE_SHORT` successors) is walked by selection: a
    branch-free scan picks the lowest remaining value, the walk takes ``min(p, rem)`` from it
    and removes it, until ``rem = eps_t / 2`` is used up, so the cost follows the states
    actually visited (no full sort); from the top (highest values, keeping ``T - rem``) when
    that end is nearer, as :func:`_expectation_range` does. Longer rows are argsorted,
    ``O(k log k)``. The three agree to rounding (the dual's sums are in another order).
    """
    # Unsigned indices throughout: numba then emits no negative-index wraparound code, which
    # costs a third of the time of these short, gather-heavy loops.
    one = np.uint64(1)
    key = np.empty(SPARSE_SHORT)
    mass = np.empty(SPARSE_SHORT)
    for r in range(lo, hi):
        start, stop = np.uint64(indptr[r]), np.uint64(indptr[r + 1])
        dot = 0.0
        tot = 0.0
        neg = 0
        xb = 0.0  # mass on the column that receives the mass (never walked)
        m = stop - start
        short = m <= SPARSE_SHORT
        if short:
            # Every successor gets a slot; the one receiving the mass (never walked) gets mass
            # 0, so the walk takes nothing from it (no loop-carried slot counter).
            for k in range(start, stop):
                x = data[k]
                c = indices[k]
                vk = v[np.uint64(c)]
                dot += x * vk
                tot += x
                neg += x < 0.0
                walked = c != bcol
                xb += 0.0 if walked else x
                i = k - start
                key[i] = vk
                mass[i] = x if walked else 0.0
        else:
            for k in range(start, stop):
                x = data[k]
                vk = v[np.uint64(indices[k])]
                dot += x * vk
                tot += x
                neg += x < 0.0
                xb += x if indices[k] == bcol else 0.0
        T = tot - xb  # walked mass
        pv = dot - xb * vb  # walked mass times value
        bad[r] = _is_bad(tot, neg)
        rem = scale * half[r]
        gain = 0.0
        if rem > 0.0 and T > 0.0:
            if rem >= T:
                gain = vb * T - pv
            elif m <= SPARSE_DUAL:
                gain = rem * vb - _lowest_mass_value(key, mass, m, rem)
                gain = gain if gain > 0.0 else 0.0
            elif short:
                # Walk from the nearer end: up from the lowest value taking rem, or down from
                # the highest keeping T - rem (then gain = (vb T - pv) - kept; see
                # _expectation_range).
                top = rem > 0.5 * T
                left = T - rem if top else rem
                acc = 0.0
                while left > 0.0 and m > 0:
                    b = np.uint64(0)
                    kb = key[0]
                    for i in range(one, m):
                        ki = key[i]
                        better = ki > kb if top else ki < kb
                        b = i if better else b
                        kb = ki if better else kb
                    x = mass[b]
                    if x >= left:
                        acc += left * (vb - kb)
                        break
                    acc += x * (vb - kb)
                    left -= x
                    m -= one
                    key[b] = key[m]
                    mass[b] = mass[m]
                gain = (vb * T - pv) - acc if top else acc
            else:
                kk = np.empty(int(m))
                pp = np.empty(int(m))
                n = 0
                for k in range(start, stop):
                    c = indices[k]
                    if c != bcol:
                        kk[n] = v[c]
                        pp[n] = data[k]
                        n += 1
                perm = np.argsort(kk[:n])
                for t in range(n):
                    x = pp[perm[t]]
                    w = vb - kk[perm[t]]
                    if x >= rem:
                        gain += rem * w
                        break
                    gain += x * w
                    rem -= x
        out[r] = dot + gain


@njit(parallel=True)
def dense_expectation_par(p, v, vs, order, n_walk, vb, half, out, bad, n_chunks):
    """:func:`dense_expectation` over all rows, ``n_chunks`` chunks in parallel."""
    N = p.shape[0]
    V, VS, ORD, VST, OT, NW, VB = _shared(v, vs, order, n_walk, vb)
    for c in prange(n_chunks):
        lo, hi = _chunk(N, n_chunks, c)
        _expectation_range(p, V, VS, ORD, VST, OT, NW, VB, half, out, bad, lo, hi)


@njit(parallel=True)
def dense_expectation_rows_par(p, v, vs, order, n_walk, vb, half, out, bad, n_chunks):
    """:func:`dense_expectation_rows` over all rows, in parallel chunks."""
    N, S = v.shape
    OT = np.empty((N, S), np.int64)
    VST = np.empty((N, S))
    for r in prange(N):
        _tops(vs[r], order[r], n_walk[r], VST[r], OT[r])
    for c in prange(n_chunks):
        lo, hi = _chunk(N, n_chunks, c)
        _expectation_range(p, v, vs, order, VST, OT, n_walk, vb, half, out, bad, lo, hi)


@njit(parallel=True)
def dense_transition_par(p, order, n_walk, bcol, half, out, n_chunks):
    """:func:`dense_transition` over all rows, in parallel chunks."""
    N = p.shape[0]
    for c in prange(n_chunks):
        lo, hi = _chunk(N, n_chunks, c)
        dense_transition(p, order, n_walk, bcol, half, out, lo, hi)


@njit(parallel=True)
def dense_transition_rows_par(p, order, n_walk, bcol, half, out, n_chunks):
    """:func:`dense_transition_rows` over all rows, in parallel chunks."""
    N = p.shape[0]
    for c in prange(n_chunks):
        lo, hi = _chunk(N, n_chunks, c)
        dense_transition_rows(p, order, n_walk, bcol, half, out, lo, hi)


@njit(parallel=True)
def sparse_expectation_par(indptr, indices, data, v, bcol, vb, half, scale, out, bad, n_chunks):
    """:func:`sparse_expectation` over all rows, in parallel chunks."""
    N = indptr.shape[0] - 1
    for c in prange(n_chunks):
        lo, hi = _chunk(N, n_chunks, c)
        sparse_expectation(indptr, indices, data, v, bcol, vb, half, scale, out, bad, lo, hi)


#: ``(serial, parallel)`` kernel of each name.
KERNELS = {
    "dense_expectation": (dense_expectation, dense_expectation_par),
    "dense_expectation_rows": (dense_expectation_rows, dense_expectation_rows_par),
    "dense_transition": (dense_transition, dense_transition_par),
    "dense_transition_rows": (dense_transition_rows, dense_transition_rows_par),
    "sparse_expectation": (sparse_expectation, sparse_expectation_par),
}


def n_threads() -> int:
    """Number of threads the parallel kernels use."""
    return int(numba.get_num_threads())


# --------------------------------------------------------------------------------------------
# Serial or parallel: the measured break-even
# --------------------------------------------------------------------------------------------

#: Environment variable that sets the break-even (entries of ``p_hat``) instead of measuring it.
PARALLEL_ENV = "SIMLEMMA_PARALLEL_MIN"

#: Inputs below this many entries (about a millisecond of serial work) always run serially.
#: On an idle machine a parallel launch pays off from ~2**14 entries, but on a busy one the
#: second thread can wait for a whole scheduler time slice (measured here: 7.5 ms for any input
#: up to 2**19 entries while the other core ran another process), so a small input's time
#: would swing by 100x with the load. Above the floor the break-even is measured.
CALIBRATE_FROM = 1 << 20

#: Never parallel (one thread, or no size wins).
NEVER = 1 << 62

_parallel_min: int | None = None


def measure_break_even(
    max_log2: int = 22, repeat: int = 7, margin: float = 0.9
) -> tuple[int, list[tuple[int, float, float]]]:
    """Measure where the parallel dense kernel starts to beat the serial one on this machine.

    Times both variants of :func:`dense_expectation` (interleaved, ``repeat`` pairs) on
    Dirichlet rows of 512 states with ``2**k`` entries, ``k`` from ``log2(CALIBRATE_FROM)`` to
    ``max_log2``, and returns the smallest size at which the parallel median time is at most
    ``margin`` times the serial median at that size and every larger one measured
    (:data:`NEVER` if none), with the ``(size, serial median, parallel median)`` seconds.
    Medians, not minima: a break-even must hold in the typical state of a shared machine.
    """
    if n_threads() < 2:
        return NEVER, []
    rng = np.random.default_rng(0)
    S = 512
    v = rng.uniform(0.0, 10.0, S)
    order = np.argsort(v, kind="mergesort")
    vs = v[order]
    vb = float(vs[-1])
    n_chunks = 4 * n_threads()
    rows: list[tuple[int, float, float]] = []
    start = max(CALIBRATE_FROM.bit_length() - 1, 9)
    for k in range(start, max_log2 + 1):
        N = (1 << k) // S
        p = rng.dirichlet(np.ones(S), N)
        half = rng.uniform(0.0, 1.0, N)
        args = (p, v, vs, order, S - 1, vb, half, np.empty(N), np.zeros(N, np.bool_))
        dense_expectation(*args, 0, N)
        dense_expectation_par(*args, n_chunks)
        ts, tp = [], []
        for _ in range(repeat):
            t0 = time.perf_counter()
            dense_expectation(*args, 0, N)
            t1 = time.perf_counter()
            dense_expectation_par(*args, n_chunks)
            t2 = time.perf_counter()
            ts.append(t1 - t0)
            tp.append(t2 - t1)
        rows.append((1 << k, float(np.median(ts)), float(np.median(tp))))
    size = NEVER
    for n, ts_med, tp_med in reversed(rows):
        if tp_med > margin * ts_med:
            break
        size = n
    return size, rows


def parallel_min() -> int:
    """Entries of ``p_hat`` from which the parallel kernels run: :data:`PARALLEL_ENV` if set,
    else measured once per process by :func:`measure_break_even` (at the first input of at
    least :data:`CALIBRATE_FROM` entries, so small problems never pay for the measurement)."""
    global _parallel_min
    if _parallel_min is None:
        env = os.environ.get(PARALLEL_ENV)
        if env is not None and env.strip():
            try:
                value = int(env)
            except ValueError:
                raise ValueError(
                    f"{PARALLEL_ENV} must be an integer number of entries, got {env!r}"
                ) from None
            _parallel_min = max(value, 0)
        else:
            _parallel_min = measure_break_even()[0]
    return _parallel_min


def chunks(size: int, n_rows: int) -> int:
    """How many parallel chunks to split ``n_rows`` rows (``size`` entries) into: 1 (serial)
    below the break-even or with one thread (``numba.set_num_threads(1)``), else four per
    thread."""
    if size < CALIBRATE_FROM or n_rows < 2:
        return 1
    threads = n_threads()
    if threads < 2 or size < parallel_min():
        return 1
    return min(n_rows, 4 * threads)


# --------------------------------------------------------------------------------------------
# Best state of a shared v
# --------------------------------------------------------------------------------------------


@njit(cache=True)
def best_index(v):
    """The last state of the stable ascending order of ``v``: the highest index among its
    maximisers (``O(S)``, no sort)."""
    b = 0
    for i in range(1, v.shape[0]):
        if v[i] >= v[b]:
            b = i
    return b


@njit(cache=True, inline="always")
def _sort_into(v, order):
    """The stable ascending order of ``v`` into ``order`` (insertion sort for short ``v``,
    where it beats an allocating merge sort; the same order either way)."""
    S = v.shape[0]
    if S > 32:
        order[:] = np.argsort(v, kind="mergesort")
        return
    for i in range(S):
        order[i] = i
    for i in range(1, S):
        key = order[i]
        x = v[key]
        j = i - 1
        while j >= 0 and v[order[j]] > x:
            order[j + 1] = order[j]
            j -= 1
        order[j + 1] = key


# --------------------------------------------------------------------------------------------
# Whole fixed-point solves
# --------------------------------------------------------------------------------------------


@njit(cache=True, fastmath=_FM)
def _linear_range(P, r, g, w, vx, v, q, lo, hi):
    """``q[n] = r[n] + g * (w[n] * vx + (1 - w[n]) * (P[n] @ v))`` for rows ``lo:hi``."""
    S = P.shape[1]
    for n in range(lo, hi):
        d = 0.0
        for i in range(S):
            d += P[n, i] * v[i]
        q[n] = r[n] + g * (w[n] * vx + (1.0 - w[n]) * d)


@njit(cache=True)
def lookahead(P, r, g, V, out):
    """``out[b, n] = r[n] + g * (P[n] @ V[b])`` for a batch ``V (B, S)`` of value vectors: the
    linear backup of :func:`fixed_point` (the same code, so the same rounding)."""
    zero = np.zeros(P.shape[0])
    for b in range(V.shape[0]):
        _linear_range(P, r, g, zero, 0.0, V[b], out[b], 0, P.shape[0])


@njit(parallel=True)
def lookahead_par(P, r, g, v, out, n_chunks):
    """:func:`lookahead` of one value vector ``v (S,)`` in ``n_chunks`` parallel chunks (the
    same rows, so the same rounding)."""
    N = P.shape[0]
    zero = np.zeros(N)
    for c in prange(n_chunks):
        lo, hi = _chunk(N, n_chunks, c)
        _linear_range(P, r, g, zero, 0.0, v, out, lo, hi)


@njit(cache=True)
def _backup_rows(kind, P, r, g, w, half, vx, v, vs, order, vs_top, order_top, n_walk, vb, q,
                 bad, lo, hi):  # fmt: skip
    """One backup of rows ``lo:hi`` into ``q (N,)`` (see :func:`_backup`)."""
    if kind == LINEAR:
        _linear_range(P, r, g, w, vx, v, q, lo, hi)
    else:
        # The optimistic expectation of the public function, row for row (same rounding).
        S = v.shape[0]
        nt = vs_top.shape[0]
        _expectation_range(P, v.reshape(1, S), vs.reshape(1, S), order.reshape(1, S),
                           vs_top.reshape(1, nt), order_top.reshape(1, nt), np.array([n_walk]),
                           np.array([vb]), half, q, bad, lo, hi)  # fmt: skip
        for n in range(lo, hi):
            q[n] = r[n] + g * q[n]


@njit(parallel=True)
def backup_par(kind, P, r, g, w, half, vx, v, vs, order, n_walk, vb, q, n_chunks):
    """:func:`_backup_rows` over all rows in ``n_chunks`` parallel chunks (called from Python:
    numba cannot load a cached function that calls a parallel one, numba issue #8578)."""
    N = P.shape[0]
    order_top = np.empty(n_walk, np.int64)
    vs_top = np.empty(n_walk)
    _tops(vs, order, n_walk, vs_top, order_top)
    bad = np.empty(N, np.bool_)
    for c in prange(n_chunks):
        lo, hi = _chunk(N, n_chunks, c)
        _backup_rows(kind, P, r, g, w, half, vx, v, vs, order, vs_top, order_top, n_walk, vb, q,
                     bad, lo, hi)  # fmt: skip


@njit(cache=True)
def _workspace(S, N):
    """Buffers one backup needs, allocated once per solve: order, sorted values, their
    reversal, and the fused row checks (ignored: the rows were validated at the boundary)."""
    return (np.empty(S, np.int64), np.empty(S), np.empty(S, np.int64), np.empty(S),
            np.empty(N, np.bool_))  # fmt: skip


@njit(cache=True)
def _backup(kind, P, r, g, w, half, vx, use_vx, v, q, work):
    """One backup of every row into ``q (N,)``, serially, in the buffers ``work``.

    ``LINEAR``: ``q = r + g * (w * vx + (1 - w) * (P @ v))`` (``w = 0``: ``r + g * P @ v``).
    ``MBIE``: ``q = r + g * max_{||p - P||_1 <= 2 half} p @ v`` (mass to the V_MAX state of
    value ``vx`` when ``use_vx`` and ``vx >= max(v)``).
    """
    order, vs, order_top, vs_top, bad = work
    N = P.shape[0]
    if kind == LINEAR:
        _backup_rows(kind, P, r, g, w, half, vx, v, vs, order, vs_top, order_top, 0, 0.0, q, bad,
                     0, N)  # fmt: skip
        return
    S = v.shape[0]
    _sort_into(v, order)
    best = order[S - 1]
    if use_vx and vx >= v[best]:
        n_walk, vb = S, vx
    else:
        n_walk, vb = S - 1, v[best]
    for t in range(S):
        vs[t] = v[order[t]]
    _tops(vs, order, n_walk, vs_top, order_top)
    _backup_rows(kind, P, r, g, w, half, vx, v, vs, order, vs_top, order_top, n_walk, vb, q, bad,
                 0, N)  # fmt: skip


@njit(cache=True, inline="always")
def _finish(q, fixed, fixed_val, clip, clip_val, S, A, tv):
    """Clip, pin the fixed pairs and take the max over actions: ``tv = max_a q``."""
    for s in range(S):
        best = -np.inf
        for a in range(A):
            n = s * A + a
            x = q[n]
            if clip and x > clip_val:
                x = clip_val
            if fixed[n]:
                x = fixed_val
            q[n] = x
            if x > best or x != x:
                best = x
        tv[s] = best


@njit(cache=True, inline="always")
def _sup_diff(a, b):
    """``max |a - b|``, NaN if any difference is NaN."""
    m = 0.0
    for i in range(a.shape[0]):
        d = abs(a[i] - b[i])
        if d != d:
            return np.nan
        if d > m:
            m = d
    return m


@njit(cache=True)
def fixed_point(kind, P, r, g, w, half, vx, use_vx, fixed, fixed_val, clip, clip_val, v0, tol,
                max_iter, S, A):
    """Certified value iteration of one backup kind, the rule of
    :func:`tabular.iteration.fixed_point_iteration` in one compiled call.

    ``P (S * A, S)`` rows of the ``(s, a)`` pairs; ``r, w, half (S * A,)``; ``fixed (S * A,)``
    pairs pinned at ``fixed_val`` after the backup (unvisited pairs); ``clip``: ``min(q,
    clip_val)`` first. Serial (large models iterate in Python over :func:`backup_par`). Returns
    ``(v, q (S * A,), k, residual, bound, status)`` with ``status`` one of ``CONVERGED``,
    ``NOT_CONVERGED`` (``max_iter`` reached) or ``NOT_FINITE``.
    """
    N = S * A
    q = np.empty(N)
    tv = np.empty(S)
    work = _workspace(S, N)
    _backup(kind, P, r, g, w, half, vx, use_vx, v0, q, work)
    _finish(q, fixed, fixed_val, clip, clip_val, S, A, tv)
    v = v0.copy()
    v_prev = np.empty(S)
    bound = np.inf
    residual = np.inf
    for k in range(1, max_iter + 1):
        v_prev[:] = v
        v[:] = tv
        _backup(kind, P, r, g, w, half, vx, use_vx, v, q, work)
        _finish(q, fixed, fixed_val, clip, clip_val, S, A, tv)
        step = _sup_diff(v, v_prev)
        residual = _sup_diff(tv, v)
        bound = min(g * step, residual) / (1.0 - g)
        if step != step or residual != residual:
            bound = np.nan
        if not np.isfinite(bound):
            return v, q, k, residual, bound, NOT_FINITE
        if bound <= tol:
            return v, q, k, residual, bound, CONVERGED
    return v, q, max_iter, residual, bound, NOT_CONVERGED


@njit(cache=True)
def extended_vi(P, r, half, stop, tau, v0, max_iter, S, A):
    """UCRL2's extended value iteration (Jaksch et al. 2010, Sec. 3.1.2) in one call.

    ``u_{i+1} = (1 - tau) u_i + tau max_a [r + max_{||p - P||_1 <= 2 half} p @ u_i]`` from
    ``u_0 = v0`` until ``span(u_{i+1} - u_i) < stop``, re-centring ``u`` (``u - min u``)
    after each sweep. Returns ``(q (S * A,), sweeps, status)``; ``status`` is ``CONVERGED``
    or ``NOT_CONVERGED``.
    """
    N = S * A
    q = np.empty(N)
    u = v0.copy()
    zero = np.zeros(N)
    no_fix = np.zeros(N, np.bool_)
    tu = np.empty(S)
    work = _workspace(S, N)
    u_new = np.empty(S)
    for i in range(max_iter):
        _backup(MBIE, P, r, 1.0, zero, half, 0.0, False, u, q, work)
        _finish(q, no_fix, 0.0, False, 0.0, S, A, tu)
        lo = np.inf
        hi = -np.inf
        low = np.inf
        for s in range(S):
            x = (1.0 - tau) * u[s] + tau * tu[s]
            u_new[s] = x
            d = x - u[s]
            lo = min(lo, d)
            hi = max(hi, d)
            low = min(low, x)
        if hi - lo < stop:
            return q, i + 1, CONVERGED
        for s in range(S):
            u[s] = u_new[s] - low
    return q, max_iter, NOT_CONVERGED


# --------------------------------------------------------------------------------------------
# Partial policy evaluation (tabular.certified): sweeps of T_pi read straight from P
# --------------------------------------------------------------------------------------------


@njit(cache=True, fastmath=_FM)
def _sweep_rows(P2, rows, r, g, prev, cur, lo, hi):
    """``cur[s] = r[s] + g * P2[rows[s]] @ prev`` for states ``lo:hi``."""
    S = prev.shape[0]
    for s in range(lo, hi):
        row = np.uint64(rows[s])
        acc = 0.0
        for t in range(S):
            acc += P2[row, t] * prev[t]
        cur[s] = r[s] + g * acc


@njit(cache=True)
def policy_sweeps(P2, rows, r, g, u, n_max, target, spans):
    """Up to ``n_max`` sweeps ``u <- r + g * P2[rows] @ u``, stopping once the span of a
    sweep's increment is at most ``target``. Returns ``(u_prev, u_last = T_pi u_prev, n, lo,
    hi)`` with ``spans[j]`` the span of sweep ``j``'s increment and ``lo, hi`` the extremes of
    the last increment ``u_last - u_prev``."""
    S = u.shape[0]
    prev = u.copy()
    cur = np.empty(S)
    n = 0
    for j in range(n_max):
        _sweep_rows(P2, rows, r, g, prev, cur, 0, S)
        lo = np.inf
        hi = -np.inf
        for s in range(S):
            e = cur[s] - prev[s]
            lo = min(lo, e)
            hi = max(hi, e)
        spans[j] = hi - lo
        n = j + 1
        if spans[j] <= target or j + 1 == n_max:
            break
        prev, cur = cur, prev
    return prev, cur, n, lo, hi


@njit(parallel=True)
def policy_sweep_par(P2, rows, r, g, prev, cur, n_chunks):
    """One sweep of :func:`policy_sweeps` in ``n_chunks`` parallel chunks (the same rows, so
    the same rounding)."""
    S = prev.shape[0]
    for c in prange(n_chunks):
        lo, hi = _chunk(S, n_chunks, c)
        _sweep_rows(P2, rows, r, g, prev, cur, lo, hi)


@njit(cache=True)
def backup_stats(q, v, tv):
    """``tv[s] = max_a q[s, a]`` (NaN if any ``q[s, a]`` is, as ``numpy.max``), and
    ``(min(tv - v), max(tv - v), max|v|, max|tv|)``: one pass for a step of
    :func:`tabular.certified.solve`. The extremes of ``tv - v`` are NaN when any entry of it is
    not finite."""
    S, A = q.shape
    lo = np.inf
    hi = -np.inf
    v_inf = 0.0
    tv_inf = 0.0
    finite = True
    for s in range(S):
        t = q[s, 0]
        for a in range(1, A):
            x = q[s, a]
            if x > t or x != x:
                t = x
                if x != x:
                    break
        tv[s] = t
        d = t - v[s]
        if not np.isfinite(d):
            finite = False
        lo = min(lo, d)
        hi = max(hi, d)
        v_inf = max(v_inf, abs(v[s]))
        tv_inf = max(tv_inf, abs(t))
    if not finite:
        lo = np.nan
        hi = np.nan
    return lo, hi, v_inf, tv_inf


@njit(cache=True)
def greedy_rows(q, rtol, r_all, rows, r):
    """Rows of the greedy policy of ``q (S, A)`` in the flattened ``(S * A)`` model:
    ``rows[s] = s * A + greedy(q)[s]`` (the rule of :func:`greedy`) and ``r[s] =
    r_all[rows[s]]``."""
    A = q.shape[1]
    greedy(q, rtol, rows)
    for s in range(q.shape[0]):
        rows[s] += s * A
        r[s] = r_all[rows[s]]


@njit(cache=True)
def greedy(q, rtol, out):
    """``out[s]`` = the first action within ``rtol * max_a |q[s, a]|`` of ``max_a q[s, a]``
    (the rule of :func:`tabular.greedy_policy`, the same float operations)."""
    S, A = q.shape
    for s in range(S):
        top = -np.inf
        mag = 0.0
        for a in range(A):
            x = q[s, a]
            if x > top:
                top = x
            if abs(x) > mag:
                mag = abs(x)
        cut = top - rtol * mag
        best = 0
        for a in range(A):
            if q[s, a] >= cut:
                best = a
                break
        out[s] = best

