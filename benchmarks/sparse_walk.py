"""Where the sparse optimistic backup spends its time (issue 19, raised goal: <= 2x ``P @ v``).

Run: ``python benchmarks/sparse_walk.py [--states 100000] [--successors 10] [--repeat 7]``.
On the input of ``simlemma bench --only sparse`` (CSR, ``S * A`` rows of ten successors,
``eps_t ~ U(0, 2)``), this script times, interleaved (A B C ... repeated), best and median of
``--repeat``:

* ``P @ V``, scipy's sparse product: the floor;
* the package's kernel (``tabular._kernels.sparse_expectation``, serial and parallel), as
  ``optimistic_expectation`` runs it;
* ``loading pass``: the part of any walk that cannot be avoided, one pass over each row that
  forms its dot product and mass and gathers its successors' values into a scratch row,
  without the walk. Its distance to the floor is the cost of the pass; its distance to the
  kernel is the cost of the walk;
* two other walks for the same row values, both written here and not in the package:
  ``pairwise ranks`` (branch-free: each successor's place in the value order from comparisons
  with every other) and ``sorting network`` (the 29-comparator network for 10 inputs, then a
  branch-free prefix walk; only for rows of exactly 10 successors, as here);
* the kernel's two ways of valuing a short row, each on every row: ``selection`` (repeated
  selection of the lowest or highest remaining value, the kernel's path for rows of 13 to 32
  successors) and ``dual`` (``tabular._kernels._lowest_mass_value``, the LP dual, its path up to
  ``SPARSE_DUAL``). ``--successors K`` (3 to 32) times them on rows of ``K`` successors: the
  crossover that sets ``SPARSE_DUAL``.

Each alternative walk is checked against the package's kernel (largest difference printed),
so a faster variant found here is a candidate for the kernel, not a different formula. The
numbers are measurements for the record (the load average is printed beside them), never
assertions.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit, prange

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from simlemma_app.commands.bench import sparse_model  # noqa: E402
from tabular import _kernels as K  # noqa: E402

#: The 29-comparator sorting network for 10 inputs (Knuth, TAOCP vol. 3, 5.3.4).
NETWORK_10 = np.array([(4, 9), (3, 8), (2, 7), (1, 6), (0, 5), (1, 4), (6, 9), (0, 3), (5, 8),
                       (0, 2), (3, 6), (7, 9), (0, 1), (2, 4), (5, 7), (8, 9), (1, 2), (4, 6),
                       (7, 8), (3, 5), (2, 5), (6, 8), (1, 3), (4, 7), (2, 3), (6, 7), (3, 4),
                       (5, 6), (4, 5)], dtype=np.int64)  # fmt: skip


def sorts_every_binary_input(network: np.ndarray, n: int) -> bool:
    """The 0-1 principle: a comparator network sorts every input iff it sorts the ``2**n``
    inputs of zeros and ones."""
    for bits in range(1 << n):
        a = [(bits >> i) & 1 for i in range(n)]
        for i, j in network:
            if a[i] > a[j]:
                a[i], a[j] = a[j], a[i]
        if any(a[k] > a[k + 1] for k in range(n - 1)):
            return False
    return True


@njit(inline="always")
def _load_rows(indptr, indices, data, v, bcol, key, mass, r):
    """Row ``r``'s dot product, walked mass and the mass on ``bcol``; its successors' values and
    walked masses in ``key``/``mass`` (the mass of ``bcol`` as 0). Returns ``(dot, T, xb, m)``."""
    # unsigned indices, as the package's kernel: no negative-index wraparound code
    start, stop = np.uint64(indptr[r]), np.uint64(indptr[r + 1])
    dot = tot = xb = 0.0
    for k in range(start, stop):
        x, c = data[k], indices[k]
        vk = v[np.uint64(c)]
        dot += x * vk
        tot += x
        walked = c != bcol
        xb += 0.0 if walked else x
        key[k - start] = vk
        mass[k - start] = x if walked else 0.0
    return dot, tot - xb, xb, stop - start


@njit(boundscheck=False)
def loading_pass(indptr, indices, data, v, bcol, vb, half, scale, out, lo, hi):
    key, mass = np.empty(64), np.empty(64)
    for r in range(lo, hi):
        dot, T, xb, m = _load_rows(indptr, indices, data, v, bcol, key, mass, r)
        out[r] = dot + T + xb + key[m - np.uint64(1)] * mass[0]  # every loaded value used


#: The walks timed here (``_rows``'s ``how``).
PAIRWISE, NETWORK, SELECTION, DUAL = 0, 1, 2, 3


@njit(inline="always")
def _selection(key, mass, m, left, vb, top):
    """``sum(take * (vb - value))`` over the first ``left`` of walked mass, by repeated
    selection of the lowest (``top``: highest) remaining value: a copy of the selection branch
    of ``tabular._kernels.sparse_expectation``, which has no function of its own to call."""
    acc = 0.0
    while left > 0.0 and m > 0:
        b = np.uint64(0)
        kb = key[0]
        for i in range(np.uint64(1), m):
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
        m -= np.uint64(1)
        key[b] = key[m]
        mass[b] = mass[m]
    return acc


@njit(inline="always")
def _walked(key, mass, m, left, vb, top, how):
    """``sum(take * (vb - value))`` over the first ``left`` of walked mass in the value order
    (from the top when ``top``), by the sorting network, by pairwise ranks or by selection."""
    if how == SELECTION:
        return _selection(key, mass, m, left, vb, top)
    acc = 0.0
    if how == NETWORK:
        net = NETWORK_10  # a global array: a compile-time constant for numba
        for q in range(net.shape[0]):
            i, j = net[q, 0], net[q, 1]
            a, b, ma, mb = key[i], key[j], mass[i], mass[j]
            swap = a > b
            key[i], key[j] = (b, a) if swap else (a, b)
            mass[i], mass[j] = (mb, ma) if swap else (ma, mb)
        cum = 0.0
        for t in range(m):
            i = m - np.uint64(1) - t if top else t
            acc += min(max(left - cum, 0.0), mass[i]) * (vb - key[i])
            cum += mass[i]
    else:
        for i in range(m):
            ki, before = key[i], 0.0
            for j in range(m):
                kj = key[j]
                first = (kj > ki) if top else (kj < ki)
                before += mass[j] if (first or (kj == ki and j < i)) else 0.0
            acc += min(max(left - before, 0.0), mass[i]) * (vb - ki)
    return acc


@njit(inline="always")
def _rows(indptr, indices, data, v, bcol, vb, half, scale, out, lo, hi, how):
    """Rows ``lo:hi`` (at most 64 successors each): the dot product plus the optimistic gain,
    by the dual (``how = DUAL``) or by a walk from the nearer end of the order (as the
    package's kernel: from the top keeping ``T - rem`` when more than half the walked mass
    moves)."""
    key, mass = np.empty(64), np.empty(64)
    for r in range(lo, hi):
        dot, T, xb, m = _load_rows(indptr, indices, data, v, bcol, key, mass, r)
        pv = dot - xb * vb
        rem = scale * half[r]
        gain = 0.0
        if rem > 0.0 and T > 0.0:
            if rem >= T:
                gain = vb * T - pv
            elif how == DUAL:
                gain = max(rem * vb - K._lowest_mass_value(key, mass, m, rem), 0.0)
            else:
                top = rem > 0.5 * T
                acc = _walked(key, mass, m, T - rem if top else rem, vb, top, how)
                gain = (vb * T - pv) - acc if top else acc
        out[r] = dot + gain


@njit(boundscheck=False)
def pairwise_ranks(indptr, indices, data, v, bcol, vb, half, scale, out, lo, hi):
    _rows(indptr, indices, data, v, bcol, vb, half, scale, out, lo, hi, PAIRWISE)


@njit(boundscheck=False)
def sorting_network(indptr, indices, data, v, bcol, vb, half, scale, out, lo, hi):
    _rows(indptr, indices, data, v, bcol, vb, half, scale, out, lo, hi, NETWORK)


@njit(boundscheck=False)
def selection_walk(indptr, indices, data, v, bcol, vb, half, scale, out, lo, hi):
    _rows(indptr, indices, data, v, bcol, vb, half, scale, out, lo, hi, SELECTION)


@njit(boundscheck=False)
def dual_walk(indptr, indices, data, v, bcol, vb, half, scale, out, lo, hi):
    _rows(indptr, indices, data, v, bcol, vb, half, scale, out, lo, hi, DUAL)


@njit(parallel=True)
def _in_chunks(kernel, n_chunks, indptr, indices, data, v, bcol, vb, half, scale, out):
    N = indptr.shape[0] - 1
    for c in prange(n_chunks):
        kernel(indptr, indices, data, v, bcol, vb, half, scale, out, N * c // n_chunks,
               N * (c + 1) // n_chunks)  # fmt: skip


def _timed(cases: dict, repeat: int) -> dict[str, tuple[float, float]]:
    for fn in cases.values():
        fn()
    times: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(repeat):
        for name, fn in cases.items():
            t0 = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t0)
    return {name: (min(t), float(np.median(t))) for name, t in times.items()}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--states", type=int, default=100_000, help="S (default 100,000; A = 4)")
    ap.add_argument("--successors", type=int, default=10,
                    help="successors per row, 3 to 32 (default 10, the bench's)")
    ap.add_argument("--repeat", type=int, default=7, help="timed calls of each case (default 7)")
    args = ap.parse_args(argv)
    k = args.successors
    if not 3 <= k <= 32:
        raise SystemExit(f"--successors = {k} must be between 3 and 32")
    if not sorts_every_binary_input(NETWORK_10, 10):
        raise SystemExit("NETWORK_10 does not sort 10 inputs")
    P, V, E = sparse_model(args.states, 4, k)
    if np.any(np.diff(P.indptr) != k):
        raise SystemExit(f"the model's rows must hold exactly {k} successors")
    ip, ix, d = P.indptr, P.indices, P.data
    N = P.shape[0]
    bcol = int(K.best_index(V))
    vb = float(V[bcol])
    chunks = 4 * K.n_threads()
    ser, par = K.KERNELS["sparse_expectation"]
    outs = {name: np.empty(N) for name in ("kernel", "pairwise", "network", "loading",
                                           "selection", "dual")}  # fmt: skip
    bad = np.zeros(N, np.bool_)
    common = (ip, ix, d, V, bcol, vb, E, 0.5)

    cases = {
        "P @ V (the floor)": lambda: P @ V,
        "package kernel, parallel": lambda: par(*common, outs["kernel"], bad, chunks),
        "package kernel, serial": lambda: ser(*common, outs["kernel"], bad, 0, N),
        "loading pass, parallel": lambda: _in_chunks(loading_pass, chunks, *common,
                                                     outs["loading"]),
        "pairwise ranks, parallel": lambda: _in_chunks(pairwise_ranks, chunks, *common,
                                                       outs["pairwise"]),
        "sorting network, parallel": lambda: _in_chunks(sorting_network, chunks, *common,
                                                        outs["network"]),
        "sorting network, serial": lambda: sorting_network(*common, outs["network"], 0, N),
        "selection, serial": lambda: selection_walk(*common, outs["selection"], 0, N),
        "dual, serial": lambda: dual_walk(*common, outs["dual"], 0, N),
    }  # fmt: skip
    if k != 10:  # the network sorts exactly 10
        del cases["sorting network, parallel"], cases["sorting network, serial"]
    load0 = os.getloadavg()
    res = _timed(cases, args.repeat)
    load1 = os.getloadavg()
    floor = res["P @ V (the floor)"][0]
    print(f"S = {args.states:,}, A = 4, {k} successors per row, {N:,} rows; numba "
          f"{K.n_threads()} threads, {chunks} chunks; best and median of {args.repeat}")
    for name, (best, med) in res.items():
        print(f"  {name:28s} {best * 1e3:8.2f} ms  {med * 1e3:8.2f} ms  {best / floor:5.2f}x floor")
    for name in ("pairwise", "selection", "dual") + (("network",) if k == 10 else ()):
        diff = float(np.max(np.abs(outs[name] - outs["kernel"])))
        print(f"  {name} against the package kernel: largest difference {diff:.1e}")
    print("load average {:.2f}, {:.2f}, {:.2f} before; {:.2f}, {:.2f}, {:.2f} after".format(
        *load0, *load1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
