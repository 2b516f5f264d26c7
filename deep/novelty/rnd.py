r"""Random Network Distillation (Burda et al. 2019, "Exploration by Random Network
Distillation"; the thesis's baseline, chapter 3 and appendix C.4.6).

A frozen, randomly initialised target network :math:`g` and a predictor :math:`\hat g_\theta`
trained to match it on the visited states; the prediction error is large on states unlike the
training data. With observations normalised by the running per-feature mean and standard
deviation of every observed state and clipped (Burda et al., Sec. 2.4),

.. math:: \tilde s = \mathrm{clip}\Big(\frac{s - \mu}{\sigma}, -c, c\Big), \qquad c = 5,

the bonus is

.. math:: \mathcal B(s) = \frac{1}{k}\,\|\hat g_\theta(\tilde s) - g(\tilde s)\|_2^2

(``squared=True``, the default: the mean squared error over the ``k`` outputs, as in Burda et
al.'s code) or :math:`\|\hat g_\theta(\tilde s) - g(\tilde s)\|_2` (``squared=False``: the
L2 distance of the thesis's C.4.6). With ``normalize_bonus=True`` the bonus is divided by the
running standard deviation of the (unnormalised) bonuses of the training minibatches, i.e. of
the buffer (Burda et al. divide by a running std of intrinsic returns; the thesis normalises
over the replay buffer); the mean is not subtracted, so the bonus stays non-negative.

The predictor is trained by Adam on uniform minibatches of a FIFO buffer of observed states
(loss: the mean of the squared error over batch and outputs). Observations are stored raw and
normalised with the statistics current at use, so bonus and training never use stale
normalisers. CPU tensors.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Any

import numpy as np
import torch

from ._learned import NetworkFactory, OptimizerFactory, TrainingOptions, build_network, make_adam
from ._options import count, factory, flag, positive, widths
from ._running import RunningMeanVar
from ._seeding import child_seeds
from .base import NoveltyModule

__all__ = ["RND"]


class RND(NoveltyModule):
    """Random Network Distillation state novelty module.

    Parameters
    ----------
    obs_shape, n_actions, seed
        As in :class:`deep.novelty.cfn.CFN` (actions are ignored).
    out_dim : int
        Output width ``k`` of target and predictor.
    hidden : sequence of int
        Hidden widths of the default networks (an MLP on the flattened observation).
    conv : bool
        Put a small CNN before the MLP for ``(C, H, W)`` images (default: off, as the DQN).
    network : callable ``(obs_shape, out_dim) -> nn.Module``, optional
        Builds the target and the predictor (two initialisations).
    lr : float
        Adam learning rate (thesis A.4.5: ``1e-4``).
    optimizer : callable ``(params) -> Optimizer``, optional
        Replaces the default Adam.
    batch_size, capacity : int
        Minibatch size and FIFO buffer size.
    obs_clip : float
        The clip ``c > 0`` of the normalised observations (Burda et al.: 5).
    squared : bool
        Mean squared error (default) or L2 norm of the prediction error.
    normalize_bonus : bool
        Divide the bonus by the running std of the training minibatches' bonuses.
    """

    #: Constructor options and their checks (:mod:`deep.novelty._options`).
    OPTIONS = {"out_dim": count, "hidden": widths, "conv": flag, "network": factory,
               "lr": positive, "optimizer": factory, "batch_size": count, "capacity": count,
               "obs_clip": positive, "squared": flag, "normalize_bonus": flag}  # fmt: skip

    def __init__(
        self,
        obs_shape: tuple[int, ...],
        n_actions: int,
        seed: int | torch.Generator,
        *,
        out_dim: int = 64,
        hidden: Sequence[int] = (256, 256),
        conv: bool = False,
        network: NetworkFactory | None = None,
        lr: float = 1e-4,
        optimizer: OptimizerFactory | None = None,
        batch_size: int = 64,
        capacity: int = 100_000,
        obs_clip: float = 5.0,
        squared: bool = True,
        normalize_bonus: bool = False,
    ) -> None:
        super().__init__(obs_shape, n_actions)
        self.out_dim = count(out_dim, "out_dim")
        opts = TrainingOptions.check(hidden, conv, lr, batch_size, capacity)
        self.hidden, self.conv, self.lr = opts.hidden, opts.conv, opts.lr
        self.batch_size, self.capacity = opts.batch_size, opts.capacity
        self.obs_clip = positive(obs_clip, "obs_clip")
        self.squared = flag(squared, "squared")
        self.normalize_bonus = flag(normalize_bonus, "normalize_bonus")
        network, optimizer = factory(network, "network"), factory(optimizer, "optimizer")

        init_target, init_pred, sample_seed = child_seeds(seed, 3)
        self.target = build_network(
            network, opts, self.obs_shape, self.out_dim, init_target, frozen=True
        )
        self.predictor = build_network(network, opts, self.obs_shape, self.out_dim, init_pred)
        self.optimizer = make_adam(optimizer, self.lr, self.predictor.parameters())
        self.obs_stats = RunningMeanVar(self.obs_shape)
        self.bonus_stats = RunningMeanVar(())
        self._refresh()
        self.rng = np.random.default_rng(sample_seed)
        self._states = torch.empty((0, *self.obs_shape), dtype=torch.float32)
        self._ptr = 0
        self._size = 0

    def __len__(self) -> int:
        """Number of states in the FIFO buffer."""
        return self._size

    def _refresh(self) -> None:
        self._obs_mean = torch.from_numpy(self.obs_stats.mean.astype(np.float32))
        self._obs_std = torch.from_numpy(self.obs_stats.std().astype(np.float32))

    def normalize(self, obs: torch.Tensor) -> torch.Tensor:
        """``clip((s - mu) / sigma, -c, c)`` with the current running statistics, float32
        ``(B, *obs_shape)`` (``obs`` checked as :meth:`bonus` checks it)."""
        return self._normalize(self._obs(obs))

    def _normalize(self, obs: torch.Tensor) -> torch.Tensor:
        z = (obs.to(torch.float32) - self._obs_mean) / self._obs_std
        return torch.clamp(z, -self.obs_clip, self.obs_clip)

    def _error(self, obs: torch.Tensor) -> torch.Tensor:
        """The unnormalised bonus ``(B,)`` (with a gradient through the predictor)."""
        z = self._normalize(obs)
        with torch.no_grad():
            target = self.target(z)
        sq = (self.predictor(z) - target) ** 2
        return sq.mean(dim=-1) if self.squared else torch.sqrt(sq.sum(dim=-1))

    def _observe(self, obs: torch.Tensor, actions: torch.Tensor | None) -> None:
        obs = obs.to(torch.float32)
        self.obs_stats.update(obs)
        self._refresh()
        if obs.shape[0] > self.capacity:
            obs = obs[-self.capacity :]
        b = obs.shape[0]
        if b == 0:
            return
        have = self._states.shape[0]
        need = min(self.capacity, self._size + b)
        if need > have:
            grown = torch.empty((min(self.capacity, max(need, 2 * have, 1024)), *self.obs_shape))
            grown[:have] = self._states
            self._states = grown
        idx = torch.from_numpy((self._ptr + np.arange(b)) % self.capacity)
        self._states[idx] = obs
        self._ptr = int((self._ptr + b) % self.capacity)
        self._size = need

    def _bonus(self, obs: torch.Tensor, actions: torch.Tensor | None) -> torch.Tensor:
        err = self._error(obs)
        if self.normalize_bonus:
            err = err / float(self.bonus_stats.std())
        return err.to(obs.dtype)

    def update(self) -> dict[str, float] | None:
        """One Adam step of the predictor on a uniform minibatch of the buffer; returns
        ``{"loss", "bonus_mean"}`` (before the step; the bonus unnormalised), ``None`` while the
        buffer is empty."""
        if self._size == 0:
            return None
        idx = torch.from_numpy(self.rng.integers(0, self._size, size=self.batch_size))
        z = self._normalize(self._states[idx])
        with torch.no_grad():
            target = self.target(z)
        sq = (self.predictor(z) - target) ** 2
        loss = sq.mean()
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        self.optimizer.step()
        with torch.no_grad():
            err = sq.mean(dim=-1) if self.squared else torch.sqrt(sq.sum(dim=-1))
            self.bonus_stats.update(err)
        return {"loss": float(loss.detach()), "bonus_mean": float(err.mean())}

    def state_dict(self) -> dict[str, Any]:
        n = self._size
        return {
            "target": {k: v.clone() for k, v in self.target.state_dict().items()},
            "predictor": {k: v.clone() for k, v in self.predictor.state_dict().items()},
            "optimizer": copy.deepcopy(self.optimizer.state_dict()),
            "obs_stats": self.obs_stats.state_dict(),
            "bonus_stats": self.bonus_stats.state_dict(),
            "states": self._states[:n].clone(),
            "ptr": self._ptr,
            "size": n,
            "rng": self.rng.bit_generator.state,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.target.load_state_dict(state["target"])
        self.predictor.load_state_dict(state["predictor"])
        self.optimizer.load_state_dict(copy.deepcopy(state["optimizer"]))
        self.obs_stats.load_state_dict(state["obs_stats"])
        self.bonus_stats.load_state_dict(state["bonus_stats"])
        self._refresh()
        n = int(state["size"])
        if n > self.capacity:
            raise ValueError(f"state size = {n} exceeds capacity {self.capacity}")
        self._states = state["states"].clone().to(torch.float32)
        self._ptr, self._size = int(state["ptr"]), n
        self.rng.bit_generator.state = state["rng"]
