r"""A sum-tree for proportional prioritized sampling (Schaul et al. 2015, appendix B.2.1).

Leaf ``i`` holds priority ``p_i >= 0``; every internal node holds the sum of its children, so
the root is :math:`\sum_i p_i`. Drawing ``u ~ U[0, total)`` and descending (into the child
whose cumulative range contains ``u``, with ``u`` reduced by the mass of the children before
it) lands on leaf ``i`` with probability

.. math:: P(i) = \frac{p_i}{\sum_j p_j}.

The tree has fan-out ``fanout`` (default 32; 2 is the textbook binary tree), so it has
:math:`L = \lceil \log_{fanout} n \rceil` levels: 4 for a million items instead of 20, which
keeps the descent short. Both operations run compiled kernels
(:mod:`deep._sumtree_kernels`, numba) on one flat array of the levels, or, without numba
(``SIMLEMMA_NO_NUMBA=1``), the same arithmetic vectorised with numpy, bit for bit:
:meth:`SumTree.update` writes the leaves and recomputes each written leaf's ancestors
(``O(B fanout L)``), :meth:`SumTree.sample` walks ``B`` draws down the levels
(``O(B fanout L)``); nothing is ``O(n)`` per call. Parents are recomputed from their children,
added left to right (never incremented by deltas), so the sums do not drift however many
updates are made. The CFN buffer (:mod:`deep.novelty.cfn`, thesis Eq. 3.5) samples
through it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tabular._validation import check_scalar_int

__all__ = ["SumTree"]


def _kernels() -> Any:
    """The compiled kernels, or ``None`` without numba (the gate of :mod:`tabular.optimistic`)."""
    from tabular.optimistic import numba_available

    if not numba_available():
        return None
    from . import _sumtree_kernels

    return _sumtree_kernels


class SumTree:
    """Priorities of ``capacity`` items and i.i.d. sampling proportional to them.

    Parameters
    ----------
    capacity : int
        Number of items (leaves), ``>= 1``. All priorities start at 0.
    seed : int, numpy.random.Generator or None
        The sampling randomness: a seed or a generator (used, not copied). ``None`` draws
        fresh OS entropy (not reproducible); library code always passes one.
    fanout : int
        Children per internal node, ``>= 2``.

    Notes
    -----
    Priorities are float64. :meth:`sample` never returns an item of priority 0: a child of
    mass 0 has an empty cumulative range, and when rounding puts ``u`` past the last child's
    range the descent takes the last child of positive mass. It raises when every priority is 0.
    """

    def __init__(
        self, capacity: int, seed: int | np.random.Generator | None = None, *, fanout: int = 32
    ) -> None:
        self.capacity = check_scalar_int(capacity, "capacity", 1)
        self.fanout = check_scalar_int(fanout, "fanout", 2)
        depth, size = 0, 1
        while size < self.capacity:
            depth, size = depth + 1, size * self.fanout
        # _levels[0] are the leaves (padded to fanout ** depth), _levels[depth] the root: views
        # of one flat array, level after level, which the compiled kernels index by _offsets.
        sizes = [size // self.fanout**level for level in range(depth + 1)]
        ends = np.cumsum(sizes).astype(np.int64)
        self._offsets = ends - np.asarray(sizes, dtype=np.int64)
        self._tree = np.zeros(int(ends[-1]))
        self._levels = [self._tree[a:b] for a, b in zip(self._offsets, ends, strict=True)]
        self._k = _kernels()
        self.rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)

    def __len__(self) -> int:
        return self.capacity

    @property
    def depth(self) -> int:
        """Number of levels above the leaves."""
        return len(self._levels) - 1

    @property
    def total(self) -> float:
        """The sum of all priorities (the root)."""
        return float(self._levels[-1][0])

    def _check_indices(self, indices: Any) -> np.ndarray:
        idx = np.asarray(indices)
        if idx.dtype == bool or not np.issubdtype(idx.dtype, np.integer):
            raise TypeError(f"indices must be integers, got dtype {idx.dtype}")
        idx = idx.reshape(-1).astype(np.int64, copy=False)
        bad = (idx < 0) | (idx >= self.capacity)
        if bad.any():
            raise ValueError(
                f"indices[{int(np.argmax(bad))}] = {int(idx[bad][0])} is outside "
                f"[0, {self.capacity})"
            )
        return idx

    def update(self, indices: Any, priorities: Any) -> None:
        """Set ``priority[indices] = priorities`` (broadcast), then refresh their ancestors.

        A repeated index takes its last value (numpy assignment order).
        """
        idx = self._check_indices(indices)
        p = np.broadcast_to(np.asarray(priorities, dtype=np.float64), idx.shape)
        bad = ~np.isfinite(p) | (p < 0)
        if bad.any():
            i = int(np.argmax(bad))
            raise ValueError(f"priorities[{i}] = {float(p[i])!r} is not a finite number >= 0")
        if idx.size:
            self._set(idx, p)

    def _set(self, idx: np.ndarray, p: np.ndarray) -> None:
        """:meth:`update` on trusted inputs. A repeated ancestor is written several times with
        the same value (its children are final by then), so no de-duplication is needed."""
        if self._k is not None:
            self._k.set_leaves(self._tree, self._offsets, self.fanout, np.ascontiguousarray(idx),
                               np.ascontiguousarray(p, dtype=np.float64))  # fmt: skip
            return
        levels, k = self._levels, self.fanout
        levels[0][idx] = p
        node = idx
        for level in range(1, len(levels)):
            node = node // k
            levels[level][node] = np.cumsum(levels[level - 1].reshape(-1, k)[node], axis=1)[:, -1]

    def get(self, indices: Any) -> np.ndarray:
        """The priorities of ``indices`` (float64 array)."""
        return self._levels[0][self._check_indices(indices)].copy()

    def probabilities(self, indices: Any) -> np.ndarray:
        """``p_i / total`` for ``indices``: each one's probability per draw of :meth:`sample`."""
        total = self.total
        if not total > 0:
            raise ValueError("cannot compute probabilities: the total priority is 0")
        return self.get(indices) / total

    def sample(self, batch_size: int) -> np.ndarray:
        """``batch_size`` i.i.d. indices with ``P(i) = p_i / total``; int64 array.

        Raises ``ValueError`` when the total priority is 0.
        """
        b = batch_size
        if type(b) is not int or b < 1:  # the common case skips the full check
            b = check_scalar_int(batch_size, "batch_size", 1)
        total = self.total
        if not total > 0:
            raise ValueError(f"cannot sample: the total priority is {total!r}, expected > 0")
        k = self.fanout
        u = self.rng.random(b) * total
        if self._k is not None:
            return self._k.descend(self._tree, self._offsets, k, u)
        node = np.zeros(b, dtype=np.int64)
        rows = np.arange(b)
        last = np.arange(k)
        for level in range(len(self._levels) - 1, 0, -1):
            mass = self._levels[level - 1].reshape(-1, k)[node]  # (b, k) children
            cum = np.cumsum(mass, axis=1)
            j = (cum <= u[:, None]).sum(axis=1)  # the first child with u < cum
            if j.max() == k:  # rounding put u past the children: take the last positive one
                over = j == k
                j[over] = np.max(np.where(mass[over] > 0, last, -1), axis=1)
            u = u - (cum[rows, j] - mass[rows, j])
            node = node * k + j
        return node

    def state_dict(self) -> dict[str, Any]:
        """Capacity, fan-out, the leaf priorities and the generator's state (a deep copy)."""
        return {
            "capacity": self.capacity,
            "fanout": self.fanout,
            "priorities": self._levels[0][: self.capacity].copy(),
            "rng": self.rng.bit_generator.state,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore :meth:`state_dict`'s output (capacity and fan-out must match)."""
        for name in ("capacity", "fanout"):
            if int(state[name]) != getattr(self, name):
                raise ValueError(
                    f"state {name} = {state[name]!r} does not match this tree's "
                    f"{name} {getattr(self, name)}"
                )
        p = np.asarray(state["priorities"], dtype=np.float64)
        self._tree[:] = 0.0
        self._set(np.arange(self.capacity, dtype=np.int64), p)
        self.rng.bit_generator.state = state["rng"]
