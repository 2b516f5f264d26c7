r"""The DQN target of each rule, one call into :mod:`tabular.rules` each.

With ``V(s') = max_a' Q_target(s', a')`` (double DQN: ``Q_target(s', argmax_a' Q(s', a'))``),
``gamma_t = gamma * (1 - terminated)`` (a time-limit truncation still bootstraps) and ``B(s, a)``
the novelty of the sampled pair, recomputed when the batch is drawn:

========  ==================================================================================
plain     ``td_target(r, V(s'), gamma_t)`` (Eq. 2.5)
bbe       ``bbe_target(r, V(s'), kappa * B(s, a), gamma_t)`` (Eq. 2.7): the bonus is added at
          terminal transitions too
vmi       ``vmi_target(r, V(s'), w, V_MAX, gamma_t)`` with ``w = vmi_weight(kappa, B, gamma,
          V_MAX)`` (Eq. 6.4-6.5; ``gamma`` the scalar discount in ``lambda``): no optimism at
          terminal transitions (``gamma_t = 0``)
doie      ``doie_target(r, Q_target(s', .), kappa(s', .), Q_MAX, gamma_t)`` (Eq. 5.2): the next
          state's optimistic values :math:`Q^+ = \kappa Q + (1 - \kappa) Q_{MAX}` (Eq. 5.1) with
          the knownness of ``(s', a')`` for every ``a'``; with double DQN ``a'`` is greedy in the
          online network's :math:`Q^+` (Eq. 5.3)
========  ==================================================================================

and, with ``clip=True``, ``clip_target(y, V_MAX)`` (chapter 6, footnote 3). ``kappa`` above is
the bonus scale of Sec. 6.2.2 (not DOIE's knownness, which the table writes ``kappa(s', .)``).
"""

from __future__ import annotations

import torch

from tabular import rules

__all__ = ["RULES", "target"]

#: Target rules :func:`target` computes.
RULES = ("plain", "bbe", "vmi", "doie")


def _gather(q: torch.Tensor, a: torch.Tensor) -> torch.Tensor:
    return q.gather(1, a.unsqueeze(1)).squeeze(1)


def target(
    rule: str,
    rewards: torch.Tensor,
    terminated: torch.Tensor,
    q_next_target: torch.Tensor,
    gamma: float,
    *,
    q_next_online: torch.Tensor | None = None,
    bonus: torch.Tensor | None = None,
    knownness_next: torch.Tensor | None = None,
    scale: float = 0.0,
    v_max: float | None = None,
    clip: bool = False,
) -> torch.Tensor:
    """The regression target ``y (B,)`` of ``rule`` for a batch (no gradient flows into it).

    Parameters
    ----------
    rule : {"plain", "bbe", "vmi", "doie"}
    rewards, terminated : (B,) tensors
    q_next_target : (B, A) tensor
        The target network's values of the next states.
    gamma : float
        The discount.
    q_next_online : (B, A) tensor, optional
        The online network's values of the next states (double DQN picks ``a'`` with them).
    bonus : (B,) tensor, optional
        ``B(s, a)`` of the sampled pairs ("bbe", "vmi").
    knownness_next : (B, A) tensor, optional
        ``kappa(s', a')`` for every action ("doie").
    scale : float, optional
        The bonus scale ``kappa >= 0`` of Sec. 6.2.2 ("bbe", "vmi").
    v_max : float, optional
        :math:`V_{MAX}` (= :math:`Q_{MAX}` for "doie"); required by "vmi", "doie" and ``clip``.
    clip : bool, optional
        Clip the target at ``v_max``.
    """
    with torch.no_grad():
        gamma_t = gamma * (1.0 - terminated)
        if rule == "doie":
            if q_next_online is None:
                y = rules.doie_target(rewards, q_next_target, knownness_next, v_max, gamma_t)
            else:
                a_star = rules.doie_action(q_next_online, knownness_next, v_max)
                q_plus = rules.q_plus(q_next_target, knownness_next, v_max)
                y = rules.td_target(rewards, _gather(q_plus, a_star), gamma_t)
        else:
            if q_next_online is None:
                v_next = q_next_target.max(dim=1).values
            else:
                v_next = _gather(q_next_target, q_next_online.argmax(dim=1))
            if rule == "plain":
                y = rules.td_target(rewards, v_next, gamma_t)
            elif rule == "bbe":
                y = rules.bbe_target(rewards, v_next, scale * bonus, gamma_t)
            elif rule == "vmi":
                w = rules.vmi_weight(scale, bonus, gamma, v_max)
                y = rules.vmi_target(rewards, v_next, w, v_max, gamma_t)
            else:
                raise ValueError(f"rule must be one of {RULES}, got {rule!r}")
        if clip:
            y = rules.clip_target(y, v_max)
        return y
