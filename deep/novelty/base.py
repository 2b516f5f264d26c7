r"""The interface every novelty module implements (one abstract base, no deeper hierarchy).

A novelty module sees the agent's visited pairs (:meth:`NoveltyModule.observe`), answers
novelty queries (:meth:`NoveltyModule.bonus`, and :meth:`NoveltyModule.knownness` where it has
one), may learn (:meth:`NoveltyModule.update`), and saves its whole state
(:meth:`NoveltyModule.state_dict`). Batches are rows:

* ``obs``: a floating tensor ``(B, *obs_shape)`` (float32 in the deep layer), finite;
* ``actions``: an integer tensor ``(B,)`` with entries in ``[0, n_actions)``.

The public methods validate their arguments once (errors name the argument and the value) and
then call the module's ``_observe`` / ``_bonus`` / ``_knownness`` on trusted tensors.
:meth:`bonus` and :meth:`knownness` run under ``torch.no_grad()`` (a module that computes in
numpy on host copies of its inputs, ``uses_autograd = False``, builds no graph and skips the
context, a microsecond a call) and reflect the module's current state: no cached value is ever
returned. Outputs have the dtype of ``obs``, shape ``(B,)``.

Inputs: ``B = 0`` (an empty batch) is valid everywhere: it observes nothing and answers with an
empty tensor (``(0,)``, or ``(0, n_actions)`` for :meth:`NoveltyModule.knownness_all`).
Integer and boolean observations are refused by name (``TypeError``: a count-like tensor
passed as an observation is a caller's mistake, not a value to promote); float16 and
bfloat16 ones are computed in the module's own precision (float32 networks, float64
distances and counts) and answered in their dtype. NaN or infinite observations, a 0-d or
wrongly shaped ``obs``, and boolean, floating, 0-d or out-of-range ``actions`` are refused
with the argument, the entry or the shape in the message.

.. list-table::
   :header-rows: 1

   * - module
     - bonus
     - knownness
     - learns
   * - :class:`~deep.novelty.cfn.CFN`
     - Eq. 3.4, state
     - --
     - yes
   * - :class:`~deep.novelty.rnd.RND`
     - prediction error
     - --
     - yes
   * - :class:`~deep.novelty.exact_counts.ExactCounts`
     - ``1/sqrt(max(N,1))``
     - counts
     - no
   * - :class:`~deep.novelty.discretized_counts.DiscretizedCounts`
     - ``1/sqrt(max(N,1))``
     - counts
     - no
   * - :class:`~deep.novelty.knownness.Knownness`
     - ``1 - kappa_hat``
     - Eq. 5.9
     - no
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any

import numpy as np
import torch

from tabular._validation import check_scalar_int

from ._checks import check_actions, check_obs, check_obs_shape

__all__ = ["NoveltyModule"]


class NoveltyModule(ABC):
    """Abstract base of the novelty modules.

    Parameters
    ----------
    obs_shape : tuple of int
        Shape of one observation (``(k,)`` vectors, ``(C, H, W)`` images).
    n_actions : int
        Number of discrete actions, ``>= 1``.

    Attributes
    ----------
    uses_actions : bool
        Whether the module is about state-action pairs. State modules (CFN, RND) ignore
        ``actions`` entirely (not even validated); state-action modules require them in
        :meth:`observe` and :meth:`knownness`, and use them in :meth:`bonus` when given.
    has_knownness : bool
        Whether :meth:`knownness` is implemented (a value in ``[0, 1]``, 1 = known, as DOIE's
        Eq. 5.1 uses it).
    uses_autograd : bool
        Whether the module computes with torch operations that could record a graph: then
        every public method runs it under ``torch.no_grad()``. ``False`` for a module that
        computes in numpy on host copies of its inputs and returns fresh tensors: then
        :meth:`observe`, :meth:`bonus` and :meth:`knownness` skip the context (it would cost a
        microsecond a call and change nothing).
    """

    uses_actions: bool = False
    has_knownness: bool = False
    uses_autograd: bool = True

    def __init__(self, obs_shape: tuple[int, ...], n_actions: int) -> None:
        self.obs_shape = check_obs_shape(obs_shape)
        self.n_actions = check_scalar_int(n_actions, "n_actions", 1)

    # -- validation -------------------------------------------------------------------------

    def _obs(self, obs: object) -> torch.Tensor:
        return check_obs(obs, self.obs_shape)

    def _actions(self, actions: object, batch: int, required: bool) -> torch.Tensor | None:
        if actions is None:
            if required:
                raise ValueError(f"actions are required by {type(self).__name__}, got None")
            return None
        return check_actions(actions, batch, self.n_actions)

    # -- the interface ----------------------------------------------------------------------

    def observe(self, obs: torch.Tensor, actions: torch.Tensor | None = None) -> None:
        """Add a batch of visited pairs ``(obs[i], actions[i])`` (state modules ignore
        ``actions``, which may be ``None``)."""
        x = self._obs(obs)
        a = self._actions(actions, x.shape[0], required=True) if self.uses_actions else None
        if not self.uses_autograd:
            self._observe(x, a)
            return
        with torch.no_grad():
            self._observe(x, a)

    def bonus(self, obs: torch.Tensor, actions: torch.Tensor | None = None) -> torch.Tensor:
        """The novelty bonus ``B(s, a)`` of each row, ``(B,)``, from the current state."""
        x = self._obs(obs)
        a = self._actions(actions, x.shape[0], required=False) if self.uses_actions else None
        if not self.uses_autograd:
            return self._bonus(x, a)
        with torch.no_grad():
            return self._bonus(x, a)

    def knownness(self, obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """The knownness ``kappa(s, a)`` in ``[0, 1]`` of each row, ``(B,)``."""
        if not self.has_knownness:
            raise NotImplementedError(f"{type(self).__name__} has no knownness")
        x = self._obs(obs)
        a = self._actions(actions, x.shape[0], required=True)
        if not self.uses_autograd:
            return self._knownness(x, a)
        with torch.no_grad():
            return self._knownness(x, a)

    def knownness_all(self, obs: torch.Tensor) -> torch.Tensor:
        """``kappa(s, a)`` for every action of each state, ``(B, A)``: one batched query of
        ``B * A`` pairs (DOIE bootstraps over every ``a'``, Eq. 5.2, and acts greedily over
        every ``a``, Eq. 5.3)."""
        if not self.has_knownness:
            raise NotImplementedError(f"{type(self).__name__} has no knownness")
        x = self._obs(obs)
        with torch.no_grad():
            return self._knownness_all(x)

    # -- trusted entry points ---------------------------------------------------------------
    # For a caller that has validated its inputs once at its own boundary (the DQN checks each
    # observation from the environment, and builds the action tensors itself): the same
    # computations as the public methods without re-checking every tensor on every step.

    def observe_trusted(self, obs: torch.Tensor, actions: torch.Tensor | None) -> None:
        """:meth:`observe` on a float tensor ``(B, *obs_shape)`` of finite values and int64
        ``actions`` in range (or ``None`` for a state module)."""
        with torch.no_grad():
            self._observe(obs, actions if self.uses_actions else None)

    def bonus_trusted(
        self, obs: torch.Tensor, actions: torch.Tensor | None, visits: np.ndarray | None = None
    ) -> torch.Tensor:
        """:meth:`bonus` on trusted inputs (as :meth:`observe_trusted`).

        ``visits`` (optional, int64 ``(B,)``): for each row, the 0-based number of the
        :meth:`observe` row it repeats (the DQN's replay numbers its transitions as the module
        numbers its visits). A module may reuse work it did on that visit (CFN: the frozen
        prior's outputs), checking that the stored visit holds exactly this row; the answer
        is the bonus of the current state either way, never a stored bonus."""
        with torch.no_grad():
            a = actions if self.uses_actions else None
            if visits is None:
                return self._bonus(obs, a)
            return self._bonus_of_visits(obs, a, visits)

    def knownness_all_trusted(self, obs: torch.Tensor) -> torch.Tensor:
        """:meth:`knownness_all` on trusted inputs (as :meth:`observe_trusted`)."""
        if not self.has_knownness:
            raise NotImplementedError(f"{type(self).__name__} has no knownness")
        with torch.no_grad():
            return self._knownness_all(obs)

    def _knownness_all(self, x: torch.Tensor) -> torch.Tensor:
        b, n_a = x.shape[0], self.n_actions
        acts = torch.arange(n_a, dtype=torch.int64).repeat(b)
        return self._knownness(x.repeat_interleave(n_a, dim=0), acts).reshape(b, n_a)

    def update(self) -> dict[str, float] | None:
        """One learning step; scalar statistics (the loss) or ``None`` (no learning)."""
        return None

    @abstractmethod
    def state_dict(self) -> dict[str, Any]:
        """Everything needed to continue identically (networks, data, random states)."""

    @abstractmethod
    def load_state_dict(self, state: dict[str, Any]) -> None:
        """Restore :meth:`state_dict`'s output into a module built with the same arguments."""

    # -- implemented by the modules -------------------------------------------------------

    @abstractmethod
    def _observe(self, obs: torch.Tensor, actions: torch.Tensor | None) -> None: ...

    @abstractmethod
    def _bonus(self, obs: torch.Tensor, actions: torch.Tensor | None) -> torch.Tensor: ...

    def _bonus_of_visits(
        self, obs: torch.Tensor, actions: torch.Tensor | None, visits: np.ndarray
    ) -> torch.Tensor:
        """:meth:`_bonus` of rows that repeat the visits ``visits`` (see :meth:`bonus_trusted`);
        modules with per-visit work to reuse override it."""
        return self._bonus(obs, actions)

    def _knownness(self, obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        raise NotImplementedError  # pragma: no cover - guarded by has_knownness
