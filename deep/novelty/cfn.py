r"""Coin Flip Network pseudocounts (thesis chapter 3, Sec. 3.1.1-3.1.6, Algorithm 1; appendix A).

Every visit of a state ``s`` draws a fresh vector of ``d`` Rademacher coin flips
:math:`\mathbf c \sim \{-1, 1\}^d` (Sec. 3.1.2) and stores ``(s, c)`` in the CFN buffer
(Algorithm 1, lines 14-15). The network :math:`f_\phi = \hat f_\phi + f_{prior}` is regressed on
the coin flips (Eq. 3.3),

.. math:: f^*_\phi = \arg\min_\phi \sum_i \|\mathbf c_i - f_\phi(s_i)\|^2,

whose minimiser on a state seen ``n`` times is the mean of its ``n`` coin vectors, so that
:math:`E[\tfrac1d \|f^*(s)\|^2] = 1/n` (Eq. 3.2 and Sec. 3.1.3). The bonus is Eq. 3.4,

.. math:: \mathcal B(s) = \sqrt{\tfrac1d \|f_\phi(s)\|^2} \approx \frac{1}{\sqrt{N(s)}}

(:func:`tabular.rules.cfn_bonus`), computed from the current networks on every call.

* **Random prior** (Sec. 3.1.5, Osband et al. 2018): :math:`f_{prior}` is a frozen random
  network whose outputs are normalised per output dimension by the running mean and variance of
  the prior's outputs on every observed state (Algorithm 1, line 12), ``(f_prior(s) - mu) /
  sigma`` with the exact moments of the observed states (:mod:`._running`; ``sigma =
  sqrt(var + 1e-12)``), so :math:`E_{s\sim D}[f^{(i)}_{prior}(s)^2] = 1`. The output layer of
  :math:`\hat f_\phi` starts at zero, so at initialisation :math:`f = f_{prior}` and a novel
  state gets :math:`\tfrac1d\|f\|^2 \approx 1`: a pseudocount of 1.
* **Prioritized sampling** (Eq. 3.5, :func:`tabular.rules.cfn_priority`):

  .. math:: \mathrm{priority}(s) = \alpha\,\frac{1}{n_{updates}(s)}
            + (1 - \alpha)\,\frac1d\|f_\phi(s)\|^2, \qquad \alpha = 0.5,

  through a sum-tree (:class:`deep.sumtree.SumTree`). ``n_updates`` counts, per buffer item,
  the minibatches it has been drawn in; an item never drawn uses ``n_updates = 1`` (Eq. 3.5
  is undefined at 0), so a new item enters with ``alpha + (1 - alpha) * mean(f**2)``. After
  each update the drawn items' priorities are refreshed with their new ``n_updates`` and the
  outputs of that update's forward pass (before the step, as prioritized replay does with its
  TD errors; this saves a second forward pass). No importance-sampling correction: the thesis
  argues that the prioritisation leaves the fixed point unchanged (Sec. 3.1.5).
* **Ablations** (constructor flags): ``prior=False`` (``f = f_hat``, no optimistic
  initialisation: an unseen state's bonus is whatever ``f_hat`` generalises, 0 at
  initialisation); ``prioritized=False`` (uniform minibatches); ``zero_coins=True`` (labels
  :math:`\{0\}^d`, appendix A.5.2: only the decay of the prior is learned, so a state's bonus
  falls from about 1 towards 0 once it is trained on, whatever its count).

The loss is the mean squared error over the batch and the ``d`` outputs (Eq. 3.3 divided by
``B d``, which changes no minimiser). The prior is frozen, so its raw outputs are computed
once per visit (they update the running moments anyway) and kept with the item; training
normalises them with the current moments, so nothing is stale and no update runs the prior.
:meth:`CFN.observe` only stores ``(s, c)``; the network work of the visits (the prior's
outputs, its moments, the first priorities) is done in one batch by :meth:`CFN.flush`, which
every reader (``bonus``, ``update``, ``f``, ``priorities``, ``state_dict``) calls first: an
agent that observes one state per step and trains every 4 steps runs one forward pass of 4
states instead of four of one. A caller that knows which visits its rows repeat (the DQN's
replay numbers its transitions as this buffer numbers its visits) passes them to
:meth:`~deep.novelty.NoveltyModule.bonus_trusted`: a row whose visit is still stored, with the
same state bit for bit, reuses that visit's prior outputs, so a sampled batch's bonus runs the
prior only on the new visits; ``f_hat`` always runs now. The buffer is FIFO with ``capacity``
items (A.4.2 uses ``1e6``; its memory grows by doubling as it fills). CPU tensors.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Any

import numpy as np
import torch
from torch import nn

from tabular import rules
from tabular._validation import check_scalar_int

from ..sumtree import SumTree
from ._learned import NetworkFactory, OptimizerFactory, TrainingOptions, build_network, make_adam
from ._networks import zero_output_layer
from ._options import count, factory, flag, positive, unit_interval, widths
from ._running import RunningMeanVar
from ._seeding import child_seeds, torch_generator
from .base import NoveltyModule

__all__ = ["CFN"]

#: Added to the prior's running variance before the square root (a constant output).
PRIOR_EPS = 1e-12


class CFN(NoveltyModule):
    """The Coin Flip Network state novelty module (thesis chapter 3).

    Parameters
    ----------
    obs_shape : tuple of int
        The observation shape (the default network flattens it; see ``conv``).
    n_actions : int
        Number of actions (the bonus is a state bonus; actions are ignored).
    seed : int or torch.Generator
        All randomness: network initialisation, coin flips, minibatch sampling.
    d : int
        Coin flips per visit (thesis: 20).
    hidden : sequence of int
        Widths of the default network's hidden layers (default ``(256, 256)``).
    conv : bool
        Put a small CNN before the MLP for ``(C, H, W)`` images (default: off, as the DQN).
    network : callable ``(obs_shape, d) -> nn.Module``, optional
        Builds ``f_hat`` (and, with a different initialisation, ``f_prior``); must end in a
        ``Linear`` layer (it is zeroed in ``f_hat``). Default: the MLP / CNN above.
    lr : float
        Learning rate of the default Adam optimiser (A.4.2: ``1e-4``).
    optimizer : callable ``(params) -> Optimizer``, optional
        Replaces the default ``Adam(params, lr, fused=True)`` (the fused CPU kernel: the same
        algorithm, about 0.3 ms faster per step than the per-tensor loop here).
    batch_size : int
        Minibatch size of :meth:`update`.
    capacity : int
        Size of the FIFO CFN buffer.
    prior, prioritized, zero_coins : bool
        The ablation switches (module docstring).
    alpha : float
        Eq. 3.5's weight in ``[0, 1]`` (thesis: 0.5).
    """

    #: Constructor options and their checks (:mod:`deep.novelty._options`).
    OPTIONS = {"d": count, "hidden": widths, "conv": flag, "network": factory, "lr": positive,
               "optimizer": factory, "batch_size": count, "capacity": count, "prior": flag,
               "prioritized": flag, "zero_coins": flag, "alpha": unit_interval}  # fmt: skip

    def __init__(
        self,
        obs_shape: tuple[int, ...],
        n_actions: int,
        seed: int | torch.Generator,
        *,
        d: int = 20,
        hidden: Sequence[int] = (256, 256),
        conv: bool = False,
        network: NetworkFactory | None = None,
        lr: float = 1e-4,
        optimizer: OptimizerFactory | None = None,
        batch_size: int = 64,
        capacity: int = 1_000_000,
        prior: bool = True,
        prioritized: bool = True,
        zero_coins: bool = False,
        alpha: float = 0.5,
    ) -> None:
        super().__init__(obs_shape, n_actions)
        self.d = count(d, "d")
        opts = TrainingOptions.check(hidden, conv, lr, batch_size, capacity)
        self.hidden, self.conv, self.lr = opts.hidden, opts.conv, opts.lr
        self.batch_size, self.capacity = opts.batch_size, opts.capacity
        self.alpha = unit_interval(alpha, "alpha")
        self.use_prior = flag(prior, "prior")
        self.prioritized = flag(prioritized, "prioritized")
        self.zero_coins = flag(zero_coins, "zero_coins")
        network, optimizer = factory(network, "network"), factory(optimizer, "optimizer")

        init_hat, init_prior, coin_seed, sample_seed = child_seeds(seed, 4)
        self.f_hat = build_network(network, opts, self.obs_shape, self.d, init_hat)
        zero_output_layer(self.f_hat)
        self.f_prior: nn.Module | None = None
        if self.use_prior:
            self.f_prior = build_network(
                network, opts, self.obs_shape, self.d, init_prior, frozen=True
            )
        self.prior_stats = RunningMeanVar((self.d,), pseudo_count=0.0)
        self._refresh_prior_norm()
        self.optimizer = make_adam(optimizer, self.lr, self.f_hat.parameters())

        self._coin_gen = torch_generator(coin_seed)
        self.rng = np.random.default_rng(sample_seed)
        self.tree = SumTree(self.capacity, self.rng) if self.prioritized else None
        self._states = torch.empty((0, *self.obs_shape), dtype=torch.float32)
        self._coins = torch.empty((0, self.d), dtype=torch.int8)
        self._prior_raw = torch.empty((0, self.d), dtype=torch.float32)
        self._n_updates = np.zeros(0, dtype=np.int64)
        self._visit = np.zeros(0, dtype=np.int64)  # per slot: the number of the visit it holds
        self._n_visits = 0  # rows observed so far (the next visit's number)
        self._ptr = 0
        self._size = 0
        self._pending_obs: list[torch.Tensor] = []  # visits not yet stored (see flush)
        self._n_pending = 0

    # -- buffer -----------------------------------------------------------------------------

    def __len__(self) -> int:
        """Number of ``(state, coins)`` items in the CFN buffer (pending visits included)."""
        return min(self.capacity, self._size + self._n_pending)

    @property
    def n_updates(self) -> np.ndarray:
        """Per buffer item, the number of minibatches it was drawn in (a copy)."""
        self.flush()
        return self._n_updates[: self._size].copy()

    @property
    def coins(self) -> torch.Tensor:
        """The stored coin-flip labels ``(len, d)``, float32 (a copy)."""
        self.flush()
        return self._coins[: self._size].to(torch.float32)

    @property
    def states(self) -> torch.Tensor:
        """The stored states ``(len, *obs_shape)`` (a copy)."""
        self.flush()
        return self._states[: self._size].clone()

    def _reserve(self, n: int) -> None:
        """Grow the storage (doubling) to hold ``n <= capacity`` rows."""
        have = self._states.shape[0]
        if n <= have:
            return
        new = min(self.capacity, max(n, 2 * have, 1024))
        states = torch.empty((new, *self.obs_shape), dtype=torch.float32)
        coins = torch.empty((new, self.d), dtype=torch.int8)
        raw = torch.empty((new if self.f_prior is not None else 0, self.d), dtype=torch.float32)
        states[:have] = self._states
        coins[:have] = self._coins
        raw[: self._prior_raw.shape[0]] = self._prior_raw
        n_up = np.zeros(new, dtype=np.int64)
        n_up[:have] = self._n_updates
        visit = np.full(new, -1, dtype=np.int64)
        visit[:have] = self._visit
        self._states, self._coins, self._n_updates, self._visit = states, coins, n_up, visit
        self._prior_raw = raw

    # -- the network --------------------------------------------------------------------------

    def _refresh_prior_norm(self) -> None:
        self._prior_mean = torch.from_numpy(self.prior_stats.mean.astype(np.float32))
        self._prior_std = torch.from_numpy(self.prior_stats.std(PRIOR_EPS).astype(np.float32))

    def _prior(self, obs: torch.Tensor, raw: torch.Tensor | None = None) -> torch.Tensor:
        """The normalised prior ``(f_prior(s) - mu) / sigma`` (no gradient)."""
        if raw is None:
            with torch.no_grad():
                raw = self.f_prior(obs)
        return (raw - self._prior_mean) / self._prior_std

    def _f(self, obs: torch.Tensor, raw_prior: torch.Tensor | None = None) -> torch.Tensor:
        """``f_phi(s) = f_hat(s) + f_prior(s)`` ``(B, d)`` on trusted float32 input (with a
        gradient through ``f_hat`` unless called under ``no_grad``)."""
        out = self.f_hat(obs)
        if self.f_prior is not None:
            out = out + self._prior(obs, raw_prior)
        return out

    def f(self, obs: torch.Tensor) -> torch.Tensor:
        """``f_phi(s)`` ``(B, d)`` of float32 states with the current moments, no gradient."""
        self.flush()
        with torch.no_grad():
            return self._f(self._obs(obs).to(torch.float32))

    # -- the interface ------------------------------------------------------------------------

    def _observe(self, obs: torch.Tensor, actions: torch.Tensor | None) -> None:
        """Keep a copy of the visited states; everything else waits for :meth:`flush`, batched
        with the other visits since the last flush (one coin draw, one buffer write and one
        forward pass for several steps)."""
        if obs.shape[0]:
            self._pending_obs.append(obs.to(torch.float32, copy=True))
            self._n_pending += obs.shape[0]

    def _store(self, x: torch.Tensor) -> tuple[np.ndarray, np.ndarray]:
        """Write the visits ``x`` ``(n, *obs_shape)`` to the FIFO buffer with fresh coin flips
        (only the newest ``capacity`` rows survive); returns their slots and the rows of ``x``
        they hold."""
        n_all = x.shape[0]
        b = min(n_all, self.capacity)
        rows = np.arange(n_all - b, n_all)
        kept = x[n_all - b :]
        if self.zero_coins:
            coins = torch.zeros((b, self.d), dtype=torch.int8)
        else:
            coins = torch.randint(0, 2, (b, self.d), generator=self._coin_gen, dtype=torch.int8)
            coins.mul_(2).sub_(1)  # {0, 1} -> {-1, 1}
        self._reserve(min(self.capacity, self._size + b))
        start = self._ptr
        visits = self._n_visits + rows
        if start + b <= self.capacity:  # contiguous: slices are cheaper than index lists
            idx = np.arange(start, start + b)
            self._states[start : start + b] = kept
            self._coins[start : start + b] = coins
            self._n_updates[start : start + b] = 0
            self._visit[start : start + b] = visits
        else:
            idx = (start + np.arange(b)) % self.capacity
            idx_t = torch.from_numpy(idx)
            self._states[idx_t] = kept
            self._coins[idx_t] = coins
            self._n_updates[idx] = 0
            self._visit[idx] = visits
        self._n_visits += n_all
        self._ptr = int((start + b) % self.capacity)
        self._size = min(self.capacity, self._size + b)
        return idx, rows

    def flush(self) -> None:
        """Apply the pending visits: the prior's outputs on every visited state update its
        running moments (Algorithm 1, line 12) and are cached with the items still in the
        buffer, which get their first priority, Eq. 3.5 with ``n_updates`` taken as 1.
        :meth:`bonus`, :meth:`update`, :meth:`f`, :meth:`priorities` and :meth:`state_dict`
        call it first, so none of them sees a stale state."""
        self._flush()

    def _flush(
        self, extra: torch.Tensor | None = None, extra_slots: np.ndarray | None = None
    ) -> torch.Tensor | None:
        """:meth:`flush`; with ``extra`` states, also return their ``f_phi`` ``(B, d)`` under
        the updated moments, from the same forward passes as the pending visits (one pass of
        each network instead of two). ``extra_slots`` (with ``extra``): per row, the buffer
        slot whose cached prior outputs are this row's, or -1 (:meth:`_cached_slots`); the
        prior then runs only on the pending visits and the other rows. ``None`` when nothing
        was pending."""
        if not self._n_pending:
            return None
        pending = self._pending_obs
        x = pending[0] if len(pending) == 1 else torch.cat(pending)
        n_visits = x.shape[0]
        self._pending_obs, self._n_pending = [], 0
        raw_extra = miss = None
        if extra is not None and extra_slots is not None and self.f_prior is not None:
            # read before the pending visits are written (they may overwrite those slots)
            raw_extra, miss = self._cached_raw(extra_slots)
        idx, rows = self._store(x)
        with torch.no_grad():
            raw = None
            if raw_extra is not None:
                fresh = self.f_prior(x if miss is None else torch.cat([x, extra[miss]]))
                if miss is not None:
                    raw_extra[miss] = fresh[n_visits:]
                raw = torch.cat([fresh[:n_visits], raw_extra])
            if extra is not None:
                x = torch.cat([x, extra])
            if self.f_prior is not None:
                if raw is None:
                    raw = self.f_prior(x)
                self.prior_stats.update(raw[:n_visits])
                self._refresh_prior_norm()
                self._prior_raw[torch.from_numpy(idx)] = raw[torch.from_numpy(rows)]
            f = self._f(x, raw) if (self.tree is not None or extra is not None) else None
            if self.tree is not None:
                f_new = f[torch.from_numpy(rows)]
                n = torch.ones(len(idx), dtype=f.dtype)  # never drawn: n_updates taken as 1
                self.tree.update(idx, rules.cfn_priority(n, f_new, self.alpha).double().numpy())
        return None if extra is None else f[n_visits:]

    def _cached_slots(self, x: torch.Tensor, visits: np.ndarray) -> np.ndarray:
        """Per row of ``x``: the buffer slot of visit ``visits[i]`` when that slot still holds
        it (a pending visit is not stored yet) and its stored state equals the row
        bit for bit; otherwise -1. The FIFO buffer holds the newest ``len`` visits, the
        newest at slot ``ptr - 1``."""
        v = np.asarray(visits, dtype=np.int64).reshape(-1)
        if self._size == 0:
            return np.full(v.shape, -1, dtype=np.int64)
        ok = (v >= self._n_visits - self._size) & (v < self._n_visits)
        slots = np.where(ok, (self._ptr - (self._n_visits - v)) % self.capacity, 0)
        ok &= self._visit[slots] == v
        if ok.all():
            ok = (self._states[torch.from_numpy(slots)] == x).flatten(1).all(1).numpy()
        elif ok.any():
            idx = torch.from_numpy(slots[ok])
            ok[ok] = (self._states[idx] == x[torch.from_numpy(ok)]).flatten(1).all(1).numpy()
        return np.where(ok, slots, -1)

    def _cached_raw(self, slots: np.ndarray) -> tuple[torch.Tensor, torch.Tensor | None]:
        """The cached raw prior outputs ``(B, d)`` of the rows with a slot (others are left
        to fill) and the int64 positions of the rows without one (``None``: every row has
        one)."""
        hit = slots >= 0
        if hit.all():
            return self._prior_raw[torch.from_numpy(slots)], None
        raw = torch.empty((len(slots), self.d), dtype=torch.float32)
        if hit.any():
            raw[torch.from_numpy(np.flatnonzero(hit))] = self._prior_raw[
                torch.from_numpy(slots[hit])]
        return raw, torch.from_numpy(np.flatnonzero(~hit))

    def _bonus_of_visits(self, obs: torch.Tensor, actions: torch.Tensor | None,
                         visits: np.ndarray) -> torch.Tensor:  # fmt: skip
        """Eq. 3.4 of rows that repeat observed visits: the frozen prior's outputs of a
        visit are computed once (:meth:`flush`) and reused here; ``f_hat`` runs now."""
        if self.f_prior is None or len(visits) != obs.shape[0]:
            return self._bonus(obs, actions)
        x = obs.to(torch.float32)
        slots = self._cached_slots(x, visits)
        f = self._flush(x, slots)
        if f is None:
            raw, miss = self._cached_raw(slots)
            if miss is not None:
                raw[miss] = self.f_prior(x[miss])
            f = self._f(x, raw)
        return rules.cfn_bonus(f).to(obs.dtype)

    def priorities(self) -> np.ndarray:
        """Eq. 3.5's sampling priority of every buffer item ``(len,)`` (prioritized only)."""
        if self.tree is None:
            raise ValueError("priorities exist only with prioritized=True")
        self.flush()
        return self.tree.get(np.arange(self._size))

    def _bonus(self, obs: torch.Tensor, actions: torch.Tensor | None) -> torch.Tensor:
        x = obs.to(torch.float32)
        f = self._flush(x)
        if f is None:
            f = self._f(x)
        return rules.cfn_bonus(f).to(obs.dtype)

    def sample_indices(self, batch_size: int | None = None) -> np.ndarray:
        """Buffer indices of one minibatch: proportional to Eq. 3.5's priorities (sum-tree)
        when prioritized, else uniform; i.i.d., with replacement."""
        b = self.batch_size if batch_size is None else check_scalar_int(batch_size, "batch_size", 1)
        self.flush()
        if self._size == 0:
            raise ValueError("cannot sample: the CFN buffer is empty")
        if self.tree is not None:
            return self.tree.sample(b)
        return self.rng.integers(0, self._size, size=b)

    def update(self, indices: Any = None) -> dict[str, float] | None:
        """One Adam step on Eq. 3.3's regression over a minibatch (Algorithm 1, lines 18-19).

        ``indices``: train on these buffer items instead of a sampled minibatch (for example
        ``range(len(cfn))``, a full-batch step). Returns ``{"loss", "bonus_mean"}`` (the
        batch's loss before the step and its mean Eq. 3.4 bonus), or ``None`` while the
        buffer is empty.
        """
        self.flush()
        if self._size == 0:
            return None
        if indices is None:
            idx = self.sample_indices()
        else:
            idx = np.asarray(indices)
            if idx.size == 0:
                raise ValueError(
                    f"indices must be a non-empty set of buffer items in [0, {self._size}), "
                    f"got an empty {type(indices).__name__}"
                )
            if idx.dtype == bool or not np.issubdtype(idx.dtype, np.integer):
                raise TypeError(f"indices must be integers, got dtype {idx.dtype}")
            idx = idx.astype(np.int64, copy=False).reshape(-1)
            bad = (idx < 0) | (idx >= self._size)
            if bad.any():
                i = int(np.argmax(bad))
                raise ValueError(
                    f"indices[{i}] = {int(idx[i])} is outside the buffer items [0, {self._size})"
                )
        idx_t = torch.from_numpy(idx)
        states = self._states[idx_t]
        labels = self._coins[idx_t].to(torch.float32)
        raw = self._prior_raw[idx_t] if self.f_prior is not None else None
        f = self._f(states, raw)
        loss = torch.mean((f - labels) ** 2)
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        self.optimizer.step()
        np.add.at(self._n_updates, idx, 1)
        f = f.detach()
        if self.tree is not None:
            n = torch.from_numpy(self._n_updates[idx]).to(f.dtype)
            self.tree.update(idx, rules.cfn_priority(n, f, self.alpha).double().numpy())
        return {"loss": float(loss.detach()), "bonus_mean": float(rules.cfn_bonus(f).mean())}

    # -- state --------------------------------------------------------------------------------

    def state_dict(self) -> dict[str, Any]:
        self.flush()
        n = self._size
        return {
            "f_hat": {k: v.clone() for k, v in self.f_hat.state_dict().items()},
            "f_prior": None
            if self.f_prior is None
            else {k: v.clone() for k, v in self.f_prior.state_dict().items()},
            "optimizer": copy.deepcopy(self.optimizer.state_dict()),
            "prior_stats": self.prior_stats.state_dict(),
            "states": self._states[:n].clone(),
            "coins": self._coins[:n].clone(),
            "prior_raw": self._prior_raw[:n].clone(),
            "n_updates": self._n_updates[:n].copy(),
            "visits": self._visit[:n].copy(),
            "n_visits": self._n_visits,
            "ptr": self._ptr,
            "size": n,
            "tree": None if self.tree is None else self.tree.state_dict(),
            "coin_generator": self._coin_gen.get_state(),
            "rng": self.rng.bit_generator.state,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.f_hat.load_state_dict(state["f_hat"])
        if (state["f_prior"] is None) != (self.f_prior is None):
            raise ValueError("state and module disagree on prior (built with prior=True/False)")
        if self.f_prior is not None:
            self.f_prior.load_state_dict(state["f_prior"])
        self.optimizer.load_state_dict(copy.deepcopy(state["optimizer"]))
        self.prior_stats.load_state_dict(state["prior_stats"])
        self._refresh_prior_norm()
        n = int(state["size"])
        if n > self.capacity:
            raise ValueError(f"state size = {n} exceeds capacity {self.capacity}")
        self._states = torch.empty((0, *self.obs_shape), dtype=torch.float32)
        self._coins = torch.empty((0, self.d), dtype=torch.int8)
        self._prior_raw = torch.empty((0, self.d), dtype=torch.float32)
        self._n_updates = np.zeros(0, dtype=np.int64)
        self._visit = np.zeros(0, dtype=np.int64)
        self._reserve(n)
        self._states[:n] = state["states"]
        self._coins[:n] = state["coins"]
        if self.f_prior is not None:
            self._prior_raw[:n] = state["prior_raw"]
        self._n_updates[:n] = state["n_updates"]
        # a state saved before visits were numbered reuses no prior outputs (-1: none)
        self._visit[:n] = state.get("visits", -1)
        self._n_visits = int(state.get("n_visits", n))
        self._ptr, self._size = int(state["ptr"]), n
        self._pending_obs, self._n_pending = [], 0
        if (state["tree"] is None) != (self.tree is None):
            raise ValueError("state and module disagree on prioritized")
        self._coin_gen.set_state(state["coin_generator"])
        self.rng.bit_generator.state = state["rng"]
        if self.tree is not None:
            self.tree.load_state_dict(state["tree"])  # shares self.rng: restores it too
