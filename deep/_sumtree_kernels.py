"""Compiled (numba) kernels of :class:`deep.sumtree.SumTree`: the leaf write with its ancestor
refresh, and the batched descent. The tree is one float64 array, level by level from the
leaves (``offsets[level]`` is where a level starts); node ``j`` of a level has children
``j * fanout ... j * fanout + fanout - 1`` on the level below. Both kernels add children left
to right, as the numpy path does (``cumsum``), so the two paths give the same bits.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["set_leaves", "descend"]


@njit(cache=True)
def set_leaves(tree, offsets, fanout, idx, p):  # pragma: no cover - compiled
    """``leaf[idx[i]] = p[i]`` in order (a repeated index keeps its last value), then each
    ancestor of a written leaf recomputed from its children."""
    n = idx.shape[0]
    for i in range(n):
        tree[offsets[0] + idx[i]] = p[i]
    depth = offsets.shape[0] - 1
    node = idx.copy()
    for level in range(1, depth + 1):
        below, here = offsets[level - 1], offsets[level]
        for i in range(n):
            node[i] //= fanout
            first = below + node[i] * fanout
            s = 0.0
            for c in range(fanout):
                s += tree[first + c]
            tree[here + node[i]] = s


@njit(cache=True)
def descend(tree, offsets, fanout, u):  # pragma: no cover - compiled
    """The leaf of each draw ``u[i]`` in ``[0, total)``: at every level, the first child whose
    cumulative mass exceeds the remaining ``u`` (the last child of positive mass when rounding
    puts ``u`` past them all), ``u`` reduced by the mass before it."""
    depth = offsets.shape[0] - 1
    out = np.empty(u.shape[0], dtype=np.int64)
    for i in range(u.shape[0]):
        x = u[i]
        node = 0
        for level in range(depth, 0, -1):
            first = offsets[level - 1] + node * fanout
            cum = 0.0
            j = fanout
            for c in range(fanout):
                cum += tree[first + c]
                if cum > x:
                    j = c
                    break
            if j == fanout:  # rounding: the last child of positive mass
                j = fanout - 1
                while j > 0 and tree[first + j] <= 0.0:
                    j -= 1
                cum = 0.0
                for c in range(j + 1):
                    cum += tree[first + c]
            x -= cum - tree[first + j]  # the mass before child j, as the numpy path has it
            node = node * fanout + j
        out[i] = node
    return out
