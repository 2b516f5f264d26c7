r"""Counts over a discretisation of the normalised state-action space (OPIQ, Rashid et al.
2020, as the thesis runs it: appendix C.4.5, and chapter 6's discretised counting module).

The state features are normalised to range 1, by given bounds ``(s - low) / (high - low)``
(C.4.4: "for tasks with known sizes ... normalize the spaces to have range 1") or adaptively
by appendix C.2's diagonal :math:`A_{ii} = 1 / (\max_X s_i - \min_X s_i + \delta)` from the
states observed so far (:func:`tabular.knownness.adaptive_scale`, origin at the observed
minimum), or left as they are. The normalised space is cut into hypercubes of side
:math:`d_0`: a state's cell is ``floor(z / d0)`` per feature. The action enters the key as

* ``action_scale=None`` (default): its index, exactly (per-action counts, the usual
  discrete-action choice);
* ``action_scale = alpha``: the coordinate ``alpha * a / (n_actions - 1)`` cut on the same grid
  (C.4.5: "we additionally scale the action-space by some constant alpha"), so that actions
  closer than ``d0`` share cells.

Keys are tuples of Python ints in a ``dict``: exact, unbounded (states outside the bounds get
cells outside ``[0, 1/d0)``) and collision-free by construction. Batches are reduced with
``numpy.unique`` first, so a dictionary operation is made per distinct cell of a batch.

* ``bonus(obs, actions)``: :math:`1/\sqrt{\max(N(s, a), 1)}` (OPIQ's :math:`\beta/\sqrt N` with
  :math:`\beta = 1`); ``actions=None``: the state cell's count :math:`N(s) = \sum_a N(s, a)`.
* ``knownness(obs, actions)``: :math:`1 - (N(s, a) + 1)^{-M}`, OPIQ's :math:`C/(N+1)^M`
  schedule as DOIE's ``1 - kappa`` (:mod:`deep.novelty._counts`).

With ``adaptive=True`` the scale changes as ranges grow, which moves every cell boundary, so
the module keeps the observed rows and recounts them all under the new scale: on the first
batch, on :meth:`DiscretizedCounts.rescale` (the thesis rescales after each episode) and, with
``rescale_every_batch=True``, after each batch whose ranges changed. A recount costs
``O(n log n)`` for ``n`` stored rows; fixed bounds never recount and store no rows.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from tabular.knownness import SCALE_DELTA, adaptive_scale

from ._counts import count_bonus, count_knownness
from ._encoding import check_bounds, host_rows
from ._options import bound, flag, optional_positive, positive
from .base import NoveltyModule

__all__ = ["DiscretizedCounts"]


class DiscretizedCounts(NoveltyModule):
    """Hypercube counts ``N(cell(s), a)`` (OPIQ, thesis appendix C.4.5).

    Parameters
    ----------
    obs_shape, n_actions
        As in :class:`~deep.novelty.base.NoveltyModule` (observations are flattened).
    seed : ignored
        Accepted for the common constructor signature; the module has no randomness.
    d0 : float
        Side of the hypercubes in the normalised space, ``> 0``.
    low, high : float or array_like, optional
        Bounds of the state features (scalars broadcast; ``high > low``).
    adaptive : bool
        Appendix C.2's adaptive normalisation instead of bounds.
    action_scale : float or None
        ``None``: count each action exactly; a float ``> 0``: the action coordinate above.
    m : float
        Knownness exponent ``M > 0`` (OPIQ: 2).
    delta : float
        C.2's constant (``1e-6``).
    rescale_every_batch : bool
        Adaptive only: rescale (and recount) after every batch that widened a range.
    """

    uses_actions = True
    has_knownness = True

    #: Constructor options and their checks (:mod:`deep.novelty._options`).
    OPTIONS = {"d0": positive, "low": bound, "high": bound, "adaptive": flag,
               "action_scale": optional_positive, "m": positive, "delta": positive,
               "rescale_every_batch": flag}  # fmt: skip

    def __init__(
        self,
        obs_shape: tuple[int, ...],
        n_actions: int,
        seed: int | torch.Generator | None = None,
        *,
        d0: float,
        low: object = None,
        high: object = None,
        adaptive: bool = False,
        action_scale: float | None = None,
        m: float = 2.0,
        delta: float = SCALE_DELTA,
        rescale_every_batch: bool = False,
    ) -> None:
        super().__init__(obs_shape, n_actions)
        self.k = int(np.prod(self.obs_shape))
        self.d0 = positive(d0, "d0")
        self.m = positive(m, "m")
        self.delta = positive(delta, "delta")
        self.action_scale = optional_positive(action_scale, "action_scale")
        self.adaptive = flag(adaptive, "adaptive")
        self.rescale_every_batch = flag(rescale_every_batch, "rescale_every_batch")
        low, high = bound(low, "low"), bound(high, "high")
        bounds = check_bounds(low, high, self.k, self.adaptive)
        if bounds is None:
            self.origin, self.scale = np.zeros(self.k), np.ones(self.k)
        else:
            self.origin, self.scale = bounds[0], 1.0 / (bounds[1] - bounds[0])
        self._lo = np.full(self.k, np.inf)
        self._hi = np.full(self.k, -np.inf)
        self.n_observed = 0
        # adaptive only: every observed (state row, action), to recount under a new scale
        self._rows = np.empty((0, self.k))
        self._acts = np.empty(0, dtype=np.int64)
        self._sa: dict[tuple[int, ...], int] = {}
        self._s: dict[tuple[int, ...], int] = {}

    # -- discretisation -------------------------------------------------------------------

    def _cells(self, s: np.ndarray, a: np.ndarray | None) -> np.ndarray:
        """Integer keys ``(B, k)`` (state cells) or ``(B, k + 1)`` (with the action part)."""
        cells = np.floor((s - self.origin) * self.scale / self.d0).astype(np.int64)
        if a is None:
            return cells
        if self.action_scale is None:
            act = a
        else:
            coord = (self.action_scale / max(self.n_actions - 1, 1)) * a.astype(np.float64)
            act = np.floor(coord / self.d0).astype(np.int64)
        return np.concatenate([cells, act[:, None]], axis=1)

    def cells(self, obs: torch.Tensor, actions: torch.Tensor | None = None) -> torch.Tensor:
        """The integer key of each row ``(B, k)`` or, with actions, ``(B, k + 1)``, int64."""
        x = self._obs(obs)
        a = self._actions(actions, x.shape[0], required=False)
        return torch.from_numpy(self._cells(self._np(x), None if a is None else a.numpy()))

    @staticmethod
    def _np(obs: torch.Tensor) -> np.ndarray:
        return host_rows(obs).astype(np.float64)  # B = 0 too

    @staticmethod
    def _add(table: dict[tuple[int, ...], int], keys: np.ndarray) -> None:
        if keys.shape[0] == 0:
            return
        uniq, cnt = np.unique(keys, axis=0, return_counts=True)
        for key, c in zip(map(tuple, uniq.tolist()), cnt.tolist(), strict=True):
            table[key] = table.get(key, 0) + c

    def _count(self, s: np.ndarray, a: np.ndarray) -> None:
        sa = self._cells(s, a)
        self._add(self._sa, sa)
        self._add(self._s, sa[:, : self.k])

    def rescale(self) -> bool:
        """Adaptive only: set the scale from the observed ranges (C.2) and, if it changed,
        recount every stored row (``O(n log n)``). Returns whether it recounted."""
        if not self.adaptive or self.n_observed == 0:
            return False
        scale = adaptive_scale(self._lo, self._hi, self.delta)
        if np.array_equal(scale, self.scale) and np.array_equal(self._lo, self.origin):
            return False
        self.scale, self.origin = scale, self._lo.copy()
        self._sa, self._s = {}, {}
        n = self.n_observed
        self._count(self._rows[:n], self._acts[:n])
        return True

    # -- the interface ----------------------------------------------------------------------

    def _observe(self, obs: torch.Tensor, actions: torch.Tensor | None) -> None:
        s, a = self._np(obs), actions.numpy()
        b = s.shape[0]
        if b == 0:
            return
        first = self.n_observed == 0
        if self.adaptive:
            self._lo = np.minimum(self._lo, s.min(axis=0))
            self._hi = np.maximum(self._hi, s.max(axis=0))
            self._store(s, a)
        self.n_observed += b
        if self.adaptive and (first or self.rescale_every_batch) and self.rescale():
            return  # recounted every stored row, this batch included
        self._count(s, a)

    def _store(self, s: np.ndarray, a: np.ndarray) -> None:
        """Append rows to the adaptive row store (capacity doubling: amortised O(1) a row)."""
        n, b = self.n_observed, s.shape[0]
        if n + b > self._rows.shape[0]:
            size = max(n + b, 2 * self._rows.shape[0], 1024)
            rows, acts = np.empty((size, self.k)), np.empty(size, dtype=np.int64)
            rows[:n], acts[:n] = self._rows[:n], self._acts[:n]
            self._rows, self._acts = rows, acts
        self._rows[n : n + b], self._acts[n : n + b] = s, a

    def _lookup(self, obs: torch.Tensor, actions: torch.Tensor | None) -> torch.Tensor:
        if actions is None:
            table, keys = self._s, self._cells(self._np(obs), None)
        else:
            table, keys = self._sa, self._cells(self._np(obs), actions.numpy())
        n = [table.get(key, 0) for key in map(tuple, keys.tolist())]
        return torch.tensor(n, dtype=torch.int64)

    def count(self, obs: torch.Tensor, actions: torch.Tensor | None = None) -> torch.Tensor:
        """``N(s, a)`` (or ``N(s)`` without actions) of each row, int64 ``(B,)``."""
        x = self._obs(obs)
        return self._lookup(x, self._actions(actions, x.shape[0], required=False))

    def __len__(self) -> int:
        """Number of distinct visited (cell, action) keys."""
        return len(self._sa)

    def _bonus(self, obs: torch.Tensor, actions: torch.Tensor | None) -> torch.Tensor:
        return count_bonus(self._lookup(obs, actions)).to(obs.dtype)

    def _knownness(self, obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        return count_knownness(self._lookup(obs, actions), self.m).to(obs.dtype)

    # -- state ------------------------------------------------------------------------------

    @staticmethod
    def _table_arrays(table: dict[tuple[int, ...], int], width: int) -> tuple[Any, Any]:
        keys = np.array(list(table.keys()), dtype=np.int64).reshape(len(table), width)
        return torch.from_numpy(keys), torch.tensor(list(table.values()), dtype=torch.int64)

    def state_dict(self) -> dict[str, Any]:
        sa_keys, sa_n = self._table_arrays(self._sa, self.k + 1)
        s_keys, s_n = self._table_arrays(self._s, self.k)
        return {
            "sa_keys": sa_keys,
            "sa_counts": sa_n,
            "s_keys": s_keys,
            "s_counts": s_n,
            "origin": self.origin.copy(),
            "scale": self.scale.copy(),
            "lo": self._lo.copy(),
            "hi": self._hi.copy(),
            "n_observed": self.n_observed,
            "rows": self._rows[: self.n_observed if self.adaptive else 0].copy(),
            "actions": self._acts[: self.n_observed if self.adaptive else 0].copy(),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self._sa = dict(
            zip(map(tuple, state["sa_keys"].tolist()), state["sa_counts"].tolist(), strict=True)
        )
        self._s = dict(
            zip(map(tuple, state["s_keys"].tolist()), state["s_counts"].tolist(), strict=True)
        )
        self.origin = np.asarray(state["origin"], dtype=np.float64).copy()
        self.scale = np.asarray(state["scale"], dtype=np.float64).copy()
        self._lo = np.asarray(state["lo"], dtype=np.float64).copy()
        self._hi = np.asarray(state["hi"], dtype=np.float64).copy()
        self.n_observed = int(state["n_observed"])
        self._rows = np.asarray(state["rows"], dtype=np.float64).copy()
        self._acts = np.asarray(state["actions"], dtype=np.int64).copy()
