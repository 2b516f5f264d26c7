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

from dataclasses import dataclass
from typing import Any

import numpy as np
import torch

__all__ = ["Batch", "Replay"]


@dataclass(frozen=True)
class Batch:
    """A sampled minibatch (torch tensors on the CPU).

    Attributes
    ----------
    obs, next_obs : (B, *obs_shape) float32
    actions : (B,) int64
    rewards : (B,) float32
    terminated, truncated : (B,) float32 (1.0 or 0.0)
    indices : (B,) int64 ndarray
        Buffer slots of the transitions (for :meth:`Replay.update_priorities`).
    weights : (B,) float32
        Importance weights ``(N P(i))^-beta / max`` for prioritized sampling, ones otherwise.
    """

    obs: torch.Tensor
    actions: torch.Tensor
    rewards: torch.Tensor
    next_obs: torch.Tensor
    terminated: torch.Tensor
    truncated: torch.Tensor
    indices: np.ndarray
    weights: torch.Tensor


def _positive_int(x: object, name: str) -> int:
    if isinstance(x, bool) or not isinstance(x, (int, np.integer)) or x < 1:
        raise ValueError(f"{name} must be a positive integer, got {x!r}")
    return int(x)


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
        Prioritization exponent and importance-weight exponent (Schaul et al. 2016).
    obs_dtype : numpy dtype, optional
        Storage type of observations (default float32).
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
        self.capacity = _positive_int(capacity, "capacity")
        self.obs_shape = tuple(int(k) for k in obs_shape)
        if any(k < 1 for k in self.obs_shape):
            raise ValueError(f"obs_shape must hold positive sizes, got {obs_shape!r}")
        self.rng = np.random.default_rng(seed)
        self.prioritized = bool(prioritized)
        self.alpha = float(alpha)
        self.beta = float(beta)
        shape = (self.capacity, *self.obs_shape)
        self._obs = np.zeros(shape, dtype=obs_dtype)
        self._next = np.zeros(shape, dtype=obs_dtype)
        self._act = np.zeros(self.capacity, dtype=np.int64)
        self._rew = np.zeros(self.capacity, dtype=np.float32)
        self._term = np.zeros(self.capacity, dtype=np.float32)
        self._trunc = np.zeros(self.capacity, dtype=np.float32)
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
        if self._tree is not None:
            self._tree.update(np.array([i]), np.array([self._max_priority**self.alpha]))
        self._next_slot = (i + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)
        return i

    def sample(self, batch_size: int) -> Batch:
        """A minibatch of ``batch_size`` transitions (with replacement)."""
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
        )

    def update_priorities(self, indices: np.ndarray, priorities: np.ndarray) -> None:
        """Set the priorities (e.g. absolute TD errors) of sampled slots (prioritized only)."""
        if self._tree is None:
            return
        pr = np.maximum(np.asarray(priorities, dtype=np.float64), 1e-6)
        self._max_priority = max(self._max_priority, float(pr.max()))
        self._tree.update(np.asarray(indices), pr**self.alpha)

    def all(self) -> Batch:
        """Every stored transition, in slot order (for tests and exact analyses)."""
        return self._gather(np.arange(self.size), np.ones(self.size, dtype=np.float32))
