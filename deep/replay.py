r"""Experience replay for the DQN of :mod:`deep.dqn`.

A ring buffer of transitions ``(s, a, r, s', terminated, truncated)`` in preallocated numpy
arrays. ``terminated`` and ``truncated`` are stored apart: a transition cut by a time limit
still bootstraps from ``s'`` (the environment's last observation, not the next episode's
first), and only a true termination stops the bootstrap (``gamma * (1 - terminated)``).
Truncation by a time limit is never treated as termination.

Sampling is uniform or proportional to priorities (Schaul et al. 2016) through a sum-tree
(:class:`deep.sumtree.SumTree`, ``O(log n)`` per update and per draw), seeded by the buffer's
own generator. Only states and actions are stored; bonuses, weights and knownness are computed
from the *current* novelty module when a batch is sampled (:mod:`deep.dqn`), never at
insertion, so they are never stale.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch

from tabular._options import MAX_INT, check_flag, check_int, check_number, show

__all__ = ["Batch", "Replay"]


@dataclass(frozen=True)
class Batch:
    """A sampled minibatch (torch tensors on the CPU).

    Attributes
    ----------
    obs, next_obs : ``(B, *obs_shape)`` float32
    actions : (B,) int64
    rewards : (B,) float32
    terminated, truncated : (B,) float32 (1.0 or 0.0)
    indices : (B,) int64 ndarray
        Buffer slots of the transitions (for :meth:`Replay.update_priorities`).
    weights : (B,) float32
        Importance weights ``(N P(i))^-beta / max`` for prioritized sampling, ones otherwise.
    ids : (B,) int64 ndarray
        The transitions' 0-based numbers in the order they were added (the DQN adds one per
        step, as its novelty module observes one state per step: see
        :meth:`deep.novelty.NoveltyModule.bonus_trusted`).
    """

    obs: torch.Tensor
    actions: torch.Tensor
    rewards: torch.Tensor
    next_obs: torch.Tensor
    terminated: torch.Tensor
    truncated: torch.Tensor
    indices: np.ndarray
    weights: torch.Tensor
    ids: np.ndarray


def _positive_int(x: object, name: str) -> int:
    if isinstance(x, bool) or not isinstance(x, (int, np.integer)) or x < 1:
        raise ValueError(f"{name} must be a positive integer, got {show(x)}")
    return int(x)


def _memory() -> int | None:
    """This machine's physical memory in bytes (``None`` where it cannot be read)."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):  # pragma: no cover - not POSIX
        return None


def _check_options(
    capacity: object, obs_shape: object, prioritized: object, alpha: object, beta: object,
    obs_dtype: object,
) -> tuple[int, tuple[int, ...], bool, float, float, np.dtype]:  # fmt: skip
    """The buffer's options, checked strictly (each message names the option and the value):
    ``capacity`` an integer in ``[1, 2**62]``, ``obs_shape`` a tuple or list of integers
    ``>= 1``, ``prioritized`` a ``bool``, ``alpha`` and ``beta`` finite reals in ``[0, 1]``
    (Schaul et al. 2016: ``alpha = 0`` is uniform, ``beta = 1`` the full correction),
    ``obs_dtype`` a numeric numpy dtype; the two observation arrays must fit in this
    machine's memory."""
    cap = check_int(capacity, "capacity", 1, MAX_INT)
    if isinstance(obs_shape, torch.Size):
        obs_shape = tuple(obs_shape)
    if not isinstance(obs_shape, (tuple, list)):
        raise TypeError(f"obs_shape must be a tuple of positive sizes, got {show(obs_shape)}")
    shape = tuple(check_int(k, f"obs_shape[{i}]", 1, MAX_INT) for i, k in enumerate(obs_shape))
    flag = check_flag(prioritized, "prioritized")
    a = check_number(alpha, "alpha", 0.0, 1.0)
    b = check_number(beta, "beta", 0.0, 1.0)
    try:
        dtype = np.dtype(obs_dtype)
    except TypeError:
        raise TypeError(f"obs_dtype must be a numpy dtype, got {show(obs_dtype)}") from None
    if dtype.kind not in "fiu":
        raise TypeError(f"obs_dtype must be a numeric dtype, got {dtype}")
    need = 2 * cap * math.prod(shape) * dtype.itemsize
    have = _memory()
    if have is not None and need > have:
        raise ValueError(
            f"capacity = {cap} transitions of shape {shape} need {need / 2**30:.3g} GiB of "
            f"observations, more than this machine's {have / 2**30:.3g} GiB"
        )
    return cap, shape, flag, a, b, dtype


class Replay:
    """A seeded ring buffer of transitions, uniform or prioritized.

    Parameters
    ----------
    capacity : int
        Transitions kept; the oldest is overwritten first.
    obs_shape : tuple of int
        Shape of one observation.
    seed : int or numpy SeedSequence
        Seeds the buffer's own generator (used for sampling only).
    prioritized : bool, optional
        Sample proportionally to ``priority ** alpha`` (default uniform).
    alpha, beta : float, optional
        Prioritization exponent and importance-weight exponent (Schaul et al. 2016), each in
        ``[0, 1]``.
    obs_dtype : numpy dtype, optional
        Storage type of observations (default float32), numeric.

    Every option is checked strictly (a ``bool`` for ``prioritized``, finite reals in their
    interval, integers for sizes; ``TypeError`` for a wrong kind, ``ValueError`` for a value
    outside its domain, each naming the option), and a buffer whose observations would not
    fit in this machine's memory is refused before anything is allocated.
    """

    def __init__(
        self,
        capacity: int,
        obs_shape: tuple[int, ...],
        *,
        seed: Any,
        prioritized: bool = False,
        alpha: float = 0.6,
        beta: float = 0.4,
        obs_dtype: Any = np.float32,
    ) -> None:
        (self.capacity, self.obs_shape, self.prioritized, self.alpha, self.beta,
         obs_dtype) = _check_options(capacity, obs_shape, prioritized, alpha, beta, obs_dtype)
        self.rng = np.random.default_rng(seed)
        shape = (self.capacity, *self.obs_shape)
        self._obs = np.zeros(shape, dtype=obs_dtype)
        self._next = np.zeros(shape, dtype=obs_dtype)
        self._act = np.zeros(self.capacity, dtype=np.int64)
        self._rew = np.zeros(self.capacity, dtype=np.float32)
        self._term = np.zeros(self.capacity, dtype=np.float32)
        self._trunc = np.zeros(self.capacity, dtype=np.float32)
        self._ids = np.zeros(self.capacity, dtype=np.int64)
        self._n_added = 0
        self._tree = None
        self._max_priority = 1.0
        if self.prioritized:
            from .sumtree import SumTree

            self._tree = SumTree(self.capacity, seed=self.rng)
        self.size = 0
        self._next_slot = 0

    def __len__(self) -> int:
        return self.size

    def add(
        self,
        obs: np.ndarray,
        action: int,
        reward: float,
        next_obs: np.ndarray,
        terminated: bool,
        truncated: bool,
    ) -> int:
        """Store one transition; returns its slot. New transitions get the largest priority
        seen so far (so each is sampled at least about once, Schaul et al.)."""
        i = self._next_slot
        self._obs[i] = obs
        self._next[i] = next_obs
        self._act[i] = action
        self._rew[i] = reward
        self._term[i] = float(terminated)
        self._trunc[i] = float(truncated)
        self._ids[i] = self._n_added
        self._n_added += 1
        if self._tree is not None:
            self._tree.update(np.array([i]), np.array([self._max_priority**self.alpha]))
        self._next_slot = (i + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)
        return i

    def sample(self, batch_size: int) -> Batch:
        """A minibatch of ``batch_size`` transitions (with replacement). ``batch_size`` is a
        positive integer (a numpy integer too): 0, a bool or a float is refused by name, and
        so is sampling an empty buffer."""
        if self.size == 0:
            raise ValueError("cannot sample from an empty replay buffer")
        batch_size = _positive_int(batch_size, "batch_size")
        if self._tree is None:
            idx = self.rng.integers(0, self.size, size=batch_size)
            weights = np.ones(batch_size, dtype=np.float32)
        else:
            idx = self._tree.sample(batch_size)
            w = (self.size * self._tree.probabilities(idx)) ** (-self.beta)
            weights = (w / w.max()).astype(np.float32)
        return self._gather(idx, weights)

    def _gather(self, idx: np.ndarray, weights: np.ndarray) -> Batch:
        return Batch(
            obs=torch.from_numpy(self._obs[idx].astype(np.float32, copy=False)),
            actions=torch.from_numpy(self._act[idx]),
            rewards=torch.from_numpy(self._rew[idx]),
            next_obs=torch.from_numpy(self._next[idx].astype(np.float32, copy=False)),
            terminated=torch.from_numpy(self._term[idx]),
            truncated=torch.from_numpy(self._trunc[idx]),
            indices=idx,
            weights=torch.from_numpy(weights),
            ids=self._ids[idx],
        )

    def update_priorities(self, indices: np.ndarray, priorities: np.ndarray) -> None:
        """Set the priorities (e.g. absolute TD errors) of sampled slots (prioritized only).

        ``indices``: integer slots of stored transitions, in ``[0, len(self))``, any shape
        (flattened; a 0-d array is one slot); ``priorities``: finite numbers ``>= 0``
        broadcastable to ``indices`` (floored at ``1e-6``). No slot is updated when an entry
        is refused (``TypeError`` for non-integer indices, ``ValueError`` naming the entry
        otherwise); an empty ``indices`` updates nothing.
        """
        if self._tree is None:
            return
        idx = np.asarray(indices)
        if idx.size == 0:
            return
        if idx.dtype == bool or not np.issubdtype(idx.dtype, np.integer):
            raise TypeError(f"indices must be integers, got dtype {idx.dtype}")
        idx = idx.reshape(-1)
        try:
            pr = np.broadcast_to(np.asarray(priorities, dtype=np.float64).reshape(-1), idx.shape)
        except (TypeError, ValueError) as exc:
            shape = np.shape(priorities) if not isinstance(priorities, str) else "a string"
            raise ValueError(
                f"priorities must be numbers broadcastable to the {idx.size} indices, got "
                f"shape {shape}"
            ) from exc
        bad = (idx < 0) | (idx >= self.size)
        if bad.any():
            i = int(np.argmax(bad))
            raise ValueError(f"indices[{i}] = {int(idx[i])} is outside the {self.size} stored "
                             f"transitions [0, {self.size})")  # fmt: skip
        bad = ~np.isfinite(pr) | (pr < 0)
        if bad.any():
            i = int(np.argmax(bad))
            raise ValueError(f"priorities[{i}] = {float(pr[i])!r} is not a finite number >= 0")
        pr = np.maximum(pr, 1e-6)
        self._max_priority = max(self._max_priority, float(pr.max()))
        self._tree.update(idx, pr**self.alpha)

    def all(self) -> Batch:
        """Every stored transition, in slot order (for tests and exact analyses)."""
        return self._gather(np.arange(self.size), np.ones(self.size, dtype=np.float32))
