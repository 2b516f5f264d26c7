r"""Exact visit counts for one-hot (tabular) observations.

A state is the index of its one-hot observation, ``s = argmax(obs)``; the module keeps the
table ``N[s, a]`` of visits of every pair, exactly the tabular counts ``n (S, A)`` of the
README's notation (:class:`tabular.empirical.EmpiricalModel` keeps the same table). It is the
reference the learned pseudocounts are compared against (thesis Sec. 3.1.4: a linear CFN on
one-hot inputs recovers these counts).

* ``bonus(obs, actions)``: :math:`1 / \sqrt{\max(N(s, a), 1)}`; with ``actions=None`` the
  state count :math:`N(s) = \sum_a N(s, a)` is used. Unvisited: 1 (:mod:`._counts`).
* ``knownness(obs, actions)``: :math:`1 - (N(s, a) + 1)^{-M}` (OPIQ's schedule, :mod:`._counts`).
"""

from __future__ import annotations

from typing import Any

import torch

from ._counts import count_bonus, count_knownness
from ._options import positive
from .base import NoveltyModule

__all__ = ["ExactCounts"]


class ExactCounts(NoveltyModule):
    """Tabular counts ``N[s, a]`` of one-hot observations.

    Parameters
    ----------
    obs_shape : (S,)
        One-hot observations over ``S`` states.
    n_actions : int
    seed : ignored
        Accepted for the common constructor signature; the module has no randomness.
    m : float
        The exponent ``M > 0`` of :func:`~deep.novelty._counts.count_knownness` (OPIQ: 2).
    """

    uses_actions = True
    has_knownness = True

    #: Constructor options and their checks (:mod:`deep.novelty._options`).
    OPTIONS = {"m": positive}

    def __init__(
        self,
        obs_shape: tuple[int, ...],
        n_actions: int,
        seed: int | torch.Generator | None = None,
        *,
        m: float = 2.0,
    ) -> None:
        super().__init__(obs_shape, n_actions)
        if len(self.obs_shape) != 1:
            raise ValueError(f"obs_shape must be (S,) for one-hot states, got {self.obs_shape}")
        self.n_states = self.obs_shape[0]
        self.m = positive(m, "m")
        self._n = torch.zeros((self.n_states, self.n_actions), dtype=torch.int64)

    @property
    def counts(self) -> torch.Tensor:
        """The table ``N (S, A)``, int64 (a copy)."""
        return self._n.clone()

    def _state_index(self, obs: torch.Tensor) -> torch.Tensor:
        ones = obs == 1
        onehot = (ones | (obs == 0)).all(dim=1) & (ones.sum(dim=1) == 1)
        if not bool(onehot.all()):
            i = int(torch.argmax((~onehot).to(torch.uint8)))
            raise ValueError(f"obs[{i}] = {obs[i].tolist()} is not a one-hot vector")
        return torch.argmax(obs, dim=1)

    def _n_of(self, obs: torch.Tensor, actions: torch.Tensor | None) -> torch.Tensor:
        s = self._state_index(obs)
        if actions is None:
            return self._n.sum(dim=1)[s]
        return self._n[s, actions]

    def _observe(self, obs: torch.Tensor, actions: torch.Tensor | None) -> None:
        s = self._state_index(obs)
        self._n.index_put_((s, actions), torch.ones_like(s), accumulate=True)

    def _bonus(self, obs: torch.Tensor, actions: torch.Tensor | None) -> torch.Tensor:
        return count_bonus(self._n_of(obs, actions)).to(obs.dtype)

    def _knownness(self, obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        return count_knownness(self._n_of(obs, actions), self.m).to(obs.dtype)

    def state_dict(self) -> dict[str, Any]:
        return {"counts": self._n.clone()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        n = state["counts"]
        if tuple(n.shape) != (self.n_states, self.n_actions):
            raise ValueError(
                f"counts must have shape ({self.n_states}, {self.n_actions}), got {tuple(n.shape)}"
            )
        self._n = n.clone().to(torch.int64)
