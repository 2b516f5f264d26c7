r"""The DQN target of each rule, one call into :mod:`tabular.rules` each.

With ``V(s') = max_a' Q_target(s', a')`` (double DQN: ``Q_target(s', argmax_a' Q(s', a'))``),
``gamma_t = gamma * (1 - terminated)`` (a time-limit truncation still bootstraps) and ``B(s, a)``
the novelty of the sampled pair, recomputed when the batch is drawn:

========  ==================================================================================
plain     ``td_target(r, V(s'), gamma_t)`` (Eq. 2.5)
bbe       ``bbe_target(r, V(s'), kappa * B(s, a), gamma_t)`` (Eq. 2.7): the bonus is added at
          terminal transitions too
vmi       ``vmi_target(r, (1 - terminated) V(s'), w, V_MAX, gamma)`` with ``w = vmi_weight(kappa,
          B, gamma, V_MAX)`` (Eq. 6.4-6.5; ``gamma`` the scalar discount in ``lambda``): at a
          terminal transition Eq. 6.3's derivation with the terminal state worth 0 gives
          ``r + gamma w V_MAX``, the mass ``w`` still entering the absorbing ``s_max``
          (``vmi_terminal="eq-6.3"``, the default); ``vmi_terminal="no-optimism"`` is the
          earlier variant, ``vmi_target(r, V(s'), w, V_MAX, gamma_t)``, whose target there is
          ``r``
doie      ``doie_target(r, Q_target(s', .), kappa(s', .), Q_MAX, gamma_t)`` (Eq. 5.2): the next
          state's optimistic values :math:`Q^+ = \kappa Q + (1 - \kappa) Q_{MAX}` (Eq. 5.1) with
          the knownness of ``(s', a')`` for every ``a'``; with double DQN ``a'`` is greedy in the
          online network's :math:`Q^+` (Eq. 5.3)
========  ==================================================================================

and, with ``clip=True``, ``clip_target(y, V_MAX)`` (chapter 6, footnote 3). ``kappa`` above is
the bonus scale of Sec. 6.2.2 (not DOIE's knownness, which the table writes ``kappa(s', .)``).
"""

from __future__ import annotations

import math
import numbers

import torch

from tabular import rules
from tabular._validation import real_input

__all__ = ["RULES", "VMI_TERMINALS", "target"]

#: Target rules :func:`target` computes.
RULES = ("plain", "bbe", "vmi", "doie")

#: What "vmi" does at a terminal transition (module docstring): Eq. 6.3's derivation, or no
#: optimism there.
VMI_TERMINALS = ("eq-6.3", "no-optimism")


def _gather(q: torch.Tensor, a: torch.Tensor) -> torch.Tensor:
    return q.gather(1, a.unsqueeze(1)).squeeze(1)


def _number(x: object, name: str, lo: float, *, hi: float = math.inf, open_lo: bool = False):
    """A finite real number (Python or numpy) in ``[lo, hi]`` (``(lo, hi]`` with ``open_lo``)."""
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(x).__name__} {x!r}")
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"{name} = {x!r} is not finite")
    if x < lo or (open_lo and x == lo) or x > hi:
        interval = f"{'(' if open_lo else '['}{lo:g}, {hi:g}]"
        raise ValueError(f"{name} = {x!r} is outside {interval}")
    return x


def _tensor(x: object, name: str, b: int | None, a: int | None = None) -> torch.Tensor:
    """``x`` a real tensor of shape ``(B,)`` (``a is None``) or ``(B, A)`` (``a = -1``: any
    ``A``); ``b``: the batch size required (``None``: any). Promoted as :mod:`tabular.rules`
    promotes (integer and boolean tensors to the default floating dtype, float16 and bfloat16
    to float32)."""
    what = "(B,)" if a is None else "(B, A)"
    if not isinstance(x, torch.Tensor):
        raise TypeError(f"{name} must be a torch.Tensor of shape {what}, got {type(x).__name__}")
    shape = x.shape
    if (
        len(shape) != (1 if a is None else 2)
        or (b is not None and shape[0] != b)
        or (a is not None and a >= 0 and shape[1] != a)
    ):
        want = [str(b) if b is not None else "B"]
        if a is not None:
            want.append(str(a) if a >= 0 else "A")
        shown = what if b is None else f"{what} = ({', '.join(want)}{',' * (a is None)})"
        raise ValueError(f"{name} must have shape {shown}, got {tuple(shape)}")
    return real_input(x, name)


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
    vmi_terminal: str = "eq-6.3",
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
    vmi_terminal : {"eq-6.3", "no-optimism"}, optional
        "vmi" at terminal transitions: ``r + gamma w V_MAX`` (Eq. 6.3 with the terminal
        state worth 0) or ``r`` (module docstring).

    Notes
    -----
    Inputs are checked once, cheaply (shapes and dtypes, no pass over the values): ``B = 0``
    (an empty batch) gives an empty target; a 0-d tensor, a missing or empty action axis, or
    tensors of different batch sizes are refused with a ``ValueError`` naming the argument and
    its shape; an argument the rule needs (``bonus``, ``knownness_next``, ``v_max``) missing
    is refused by name. ``gamma`` must be a number in ``[0, 1]``, ``scale >= 0`` and ``v_max``
    a finite number (``> 0`` for "vmi"). Integer and boolean tensors (``terminated`` as a
    mask) are promoted to the default floating dtype, float16 and bfloat16 to float32, as
    :mod:`tabular.rules` does; NaN entries propagate as NaN.
    """
    if rule not in RULES:
        raise ValueError(f"rule must be one of {RULES}, got {rule!r}")
    if vmi_terminal not in VMI_TERMINALS:
        raise ValueError(f"vmi_terminal must be one of {VMI_TERMINALS}, got {vmi_terminal!r}")
    gamma = _number(gamma, "gamma", 0.0, hi=1.0)
    rewards = _tensor(rewards, "rewards", None)
    b = rewards.shape[0]
    terminated = _tensor(terminated, "terminated", b)
    q_next_target = _tensor(q_next_target, "q_next_target", b, -1)
    n_actions = q_next_target.shape[1]
    if n_actions == 0:
        raise ValueError(f"q_next_target has no actions (shape {tuple(q_next_target.shape)})")
    if q_next_online is not None:
        q_next_online = _tensor(q_next_online, "q_next_online", b, n_actions)
    if rule in ("bbe", "vmi"):
        scale = _number(scale, "scale", 0.0)
        if bonus is None:
            raise ValueError(f"bonus is required by rule {rule!r}, got None")
        bonus = _tensor(bonus, "bonus", b)
    if rule == "doie":
        if knownness_next is None:
            raise ValueError("knownness_next is required by rule 'doie', got None")
        knownness_next = _tensor(knownness_next, "knownness_next", b, n_actions)
    if rule in ("vmi", "doie") or clip:
        if v_max is None:
            need = f"rule {rule!r}" if rule in ("vmi", "doie") else "clip=True"
            raise ValueError(f"v_max is required by {need}, got None")
        # vmi's lambda = kappa / (gamma V_MAX) divides by it
        v_max = _number(v_max, "v_max", 0.0 if rule == "vmi" else -math.inf, open_lo=rule == "vmi")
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
            else:  # "vmi"
                w = rules.vmi_weight(scale, bonus, gamma, v_max)
                if vmi_terminal == "eq-6.3":  # a terminal s' is worth 0; s_max keeps V_MAX
                    y = rules.vmi_target(rewards, v_next * (1.0 - terminated), w, v_max, gamma)
                else:
                    y = rules.vmi_target(rewards, v_next, w, v_max, gamma_t)
        if clip:
            y = rules.clip_target(y, v_max)
        return y
