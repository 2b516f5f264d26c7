r"""Compare a model with its estimate: measured premises, exact gaps and every bound's slack.

:func:`compare` answers the question a user with a model ``M`` and an estimate ``M_hat`` asks:
*how far apart are their values for my policy, and how much of that does each simulation lemma
predict?* It measures the premises of Eq. 4.2 and 4.3, computes the exact per-state value gap
(:func:`tabular.value_gap`), and evaluates every applicable bound of chapter 4 with its slack.

Reward shift. The value gap, ``eps_t`` and ``eps_r`` are unchanged when the same constant is
added to both reward functions (it adds ``c / (1 - gamma)`` to both values). The theorems assume
rewards in ``[0, r_max]``, so by default the rewards are shifted by their common minimum and
``r_max`` is taken as the common reward range; pass ``r_max`` to use rewards as they are (they
must then lie in ``[0, r_max]``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

import tabular
from tabular import MDP, FiniteHorizonMDP, OptionModel
from tabular._validation import check_range

from . import bounds as _bounds
from .premises import (
    check_same_shape,
    option_reward_error,
    option_transition_error,
    reward_error,
    transition_error,
)

__all__ = ["BoundCheck", "CompareResult", "compare"]


@dataclass(frozen=True)
class BoundCheck:
    """One bound evaluated against a measured gap.

    Attributes
    ----------
    name : str
        Bound name in :mod:`simlemma.bounds`.
    reference : str
        Thesis reference.
    premises : str
        ``"policy"`` (computed from the premises for the given policy only) or ``"uniform"``
        (from the premises for every policy, as Eq. 4.2-4.3 state them).
    value : float
        The bound.
    measured : float
        The quantity it bounds (max value gap, or max optimal-policy loss).
    slack : float
        ``value - measured``; negative would mean the bound is violated.
    ratio : float
        ``measured / value`` (1 means the bound is attained; 0 when the bound is 0).
    sharp : float
        The family's sharp bound (:mod:`simlemma.bounds` ``sharp*``: the exact supremum over
        every pair of models of this size within the same premises), never above ``value``.
    sharp_slack : float
        ``sharp - measured``: how far this pair is from the worst pair its premises allow
        (``value - sharp`` of the slack is the printed bound's own looseness).
    """

    name: str
    reference: str
    premises: str
    value: float
    measured: float
    slack: float
    ratio: float
    sharp: float
    sharp_slack: float

    @property
    def holds(self) -> bool:
        """Whether ``measured <= value`` up to floating-point rounding."""
        return self.measured <= self.value * (1 + 1e-9) + 1e-12


@dataclass(frozen=True)
class CompareResult:
    """Result of :func:`compare`.

    Attributes
    ----------
    setting : str
        ``"discounted"`` (two :class:`tabular.MDP`), ``"finite_horizon"`` (two
        :class:`tabular.FiniteHorizonMDP`, values at step 0) or ``"options"`` (two
        :class:`tabular.OptionModel`).
    gamma : float or None
        Discount (``None`` in the finite-horizon setting).
    horizon : int or None
        Horizon (finite-horizon setting only).
    policy : (S, A) or (H, S, A) ndarray
        The compared policy, as row-stochastic matrices.
    eps_t, eps_r : float
        Premises of Eq. 4.2 and 4.3 over every policy (``eps_t`` is L1). In the options setting
        ``eps_t`` is the per-entry error of Eq. B.1.
    eps_t_policy, eps_r_policy : float
        The same premises for the compared policy only.
    reward_shift : float
        Constant subtracted from both reward functions before applying the bounds.
    r_max : float
        Upper end of the (shifted) reward range ``[0, r_max]``.
    v_max : float or None
        Largest (shifted) value of any policy in either model (Theorem 2's ``V_MAX``);
        discounted setting only.
    v_max_policy : float or None
        Largest (shifted) value of the compared policy in either model; discounted only.
    v, v_hat : (S,) ndarray
        Exact values of the policy in both models (unshifted rewards).
    gap : (S,) ndarray
        ``v - v_hat``, computed without cancellation.
    max_gap : float
        ``max_s |gap[s]|``.
    worst_state : int
        A state attaining ``max_gap``.
    optimal_loss : (S,) ndarray or None
        ``V*(s) - V^{pi_hat*}(s)`` on the true model, where ``pi_hat*`` is optimal for ``M_hat``
        (the quantity of Sec. 4.1.5); discounted setting only.
    checks : tuple of BoundCheck
        Every applicable bound, for the policy's premises and for the uniform ones.
    """

    setting: str
    gamma: float | None
    horizon: int | None
    policy: np.ndarray
    eps_t: float
    eps_r: float
    eps_t_policy: float
    eps_r_policy: float
    reward_shift: float
    r_max: float
    v_max: float | None
    v_max_policy: float | None
    v: np.ndarray
    v_hat: np.ndarray
    gap: np.ndarray
    max_gap: float
    worst_state: int
    optimal_loss: np.ndarray | None
    checks: tuple[BoundCheck, ...]

    def check(self, name: str, premises: str = "policy") -> BoundCheck:
        """The :class:`BoundCheck` called ``name`` for the given premises."""
        for c in self.checks:
            if c.name == name and c.premises == premises:
                return c
        known = sorted({(c.name, c.premises) for c in self.checks})
        raise KeyError(f"no bound check {(name, premises)!r}; available: {known}")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary of every field."""
        out: dict[str, Any] = {}
        for key, val in self.__dict__.items():
            if key == "checks":
                out[key] = [dict(c.__dict__, holds=c.holds) for c in val]
            elif isinstance(val, np.ndarray):
                out[key] = val.tolist()
            else:
                out[key] = val
        return out


def _bound_info(name: str) -> str:
    for info in _bounds.BOUND_INFO:
        if info.name == name:
            return info.reference
    return ""


def _check(
    name: str, premises: str, value: float, measured: float, sharp: float
) -> BoundCheck:
    value = float(value)
    ratio = measured / value if value > 0 else 0.0
    return BoundCheck(
        name=name,
        reference=_bound_info(name),
        premises=premises,
        value=value,
        measured=float(measured),
        slack=value - float(measured),
        ratio=float(ratio),
        sharp=float(sharp),
        sharp_slack=float(sharp) - float(measured),
    )


def _reward_shift(models: tuple[Any, Any], r_max: float | None) -> tuple[float, float]:
    """``(shift, r_top)``: subtract ``shift`` from both rewards so they lie in ``[0, r_top]``."""
    lo = float(min(m.R.min() for m in models))
    hi = float(max(m.R.max() for m in models))
    if r_max is None:
        return lo, (hi - lo if hi > lo else 1.0)
    r_top = float(check_range(r_max, "r_max", 0.0, None, lo_open=True))
    if lo < 0 or hi > r_top:
        raise ValueError(
            f"rewards span [{lo!r}, {hi!r}], outside [0, r_max] = [0, {r_top!r}]; pass "
            "r_max=None to shift them automatically"
        )
    return 0.0, r_top


def compare(
    mdp: MDP | FiniteHorizonMDP | OptionModel,
    mdp_hat: MDP | FiniteHorizonMDP | OptionModel,
    policy: object | None = None,
    *,
    r_max: float | None = None,
) -> CompareResult:
    r"""Measure a model and its estimate against every applicable simulation-lemma bound.

    Parameters
    ----------
    mdp, mdp_hat : tabular.MDP, tabular.FiniteHorizonMDP or tabular.OptionModel
        The true model and its estimate: two records of the same kind, shape and ``gamma``
        (or ``horizon``).
    policy : array_like, optional
        The policy to compare: ``(S,)`` int or ``(S, A)`` float (for a finite horizon also
        ``(H, S)`` int or ``(H, S, A)`` float). Default: an optimal policy of ``mdp`` (policy
        iteration, backward induction, or option value iteration).
    r_max : float, optional
        Upper end of the reward range. Default: rewards are shifted by their common minimum and
        ``r_max`` is the common range (see the module docstring); if that range is 0 the value
        1 is used (any upper end is valid).

    Returns
    -------
    CompareResult
        Premises, exact gaps, and every applicable bound with its slack against the measured
        maximum gap, once from the policy's own premises and once from the uniform ones; each
        check also carries its family's sharp bound (the exact supremum for models with this
        many states under the same premises) and the slack against it.

        * Discounted: ``classic`` (Eq. 4.4), ``tight`` (Theorem 1), ``classic_vmax`` and
          ``tight_vmax`` (Theorem 2), and ``optimal_policy_loss`` (Sec. 4.1.5, twice the tight
          bound) against the measured loss of the estimate's optimal policy.
        * Finite horizon: ``classic_finite`` and ``tight_finite`` (appendix B.2), on step-0
          values.
        * Options: ``options_classic`` and ``options_tight`` (Sec. 4.1.6, appendix B.3) with the
          per-entry ``eps_t`` of Eq. B.1. Appendix B.3's argument counts ``n_states - 1``
          entries per row because a phi-relative option never ends where it started
          (``P^o[s, s] = 0``); when either model has a non-zero diagonal the bounds are
          evaluated with ``n_states + 1`` instead, which is what the same argument gives with
          all ``n_states`` entries free.
    """
    check_same_shape(mdp, mdp_hat, (MDP, FiniteHorizonMDP, OptionModel))
    if isinstance(mdp, FiniteHorizonMDP):
        return _compare_finite(mdp, mdp_hat, policy, r_max)
    if isinstance(mdp, OptionModel):
        return _compare_options(mdp, mdp_hat, policy, r_max)
    return _compare_discounted(mdp, mdp_hat, policy, r_max)


def _gap_summary(gap: np.ndarray) -> tuple[int, float]:
    worst = int(np.argmax(np.abs(gap)))
    return worst, float(np.abs(gap[worst]))


def _compare_discounted(
    mdp: MDP, mdp_hat: MDP, policy: object | None, r_max: float | None
) -> CompareResult:
    S, A = mdp.n_states, mdp.n_actions
    if policy is None:
        policy = tabular.policy_iteration(mdp).policy
    pi = tabular.policy_matrix(policy, S, A)
    shift, r_top = _reward_shift((mdp, mdp_hat), r_max)
    m0 = mdp.replace(R=mdp.R - shift)
    m1 = mdp_hat.replace(R=mdp_hat.R - shift)

    # Round-off can push a measured L1 distance a hair above 2; the bounds need [0, 2].
    eps_t = min(transition_error(mdp, mdp_hat), 2.0)
    eps_r = reward_error(mdp, mdp_hat)
    eps_t_pi = min(transition_error(mdp, mdp_hat, pi), 2.0)
    eps_r_pi = reward_error(mdp, mdp_hat, pi)

    v = tabular.evaluate(mdp, pi)
    v_hat = tabular.evaluate(mdp_hat, pi)
    gap = tabular.value_gap(mdp, mdp_hat, pi)
    worst, max_gap = _gap_summary(gap)

    opt = tabular.policy_iteration(m0)
    opt_hat = tabular.policy_iteration(m1)
    v_max = float(max(opt.v.max(), opt_hat.v.max(), 0.0))
    v_shift = shift / (1 - mdp.gamma)
    v_max_pi = float(max((v - v_shift).max(), (v_hat - v_shift).max(), 0.0))
    loss = opt.v - tabular.evaluate(m0, opt_hat.policy)
    max_loss = float(np.max(np.abs(loss)))

    g = mdp.gamma
    checks: list[BoundCheck] = []
    for premises, et, er, vm in (
        ("policy", eps_t_pi, eps_r_pi, v_max_pi),
        ("uniform", eps_t, eps_r, v_max),
    ):
        er_r = min(er, r_top)
        sharp = _bounds.sharp(g, et, er_r, r_top, n_states=S)
        for name in ("classic", "tight"):
            value = _bounds.BOUNDS[name](g, et, er_r, r_top)
            checks.append(_check(name, premises, value, max_gap, sharp))
        if vm > 0:
            er_v = min(er, vm)
            sharp_v = _bounds.sharp_vmax(g, et, er_v, vm, n_states=S)
            for name in ("classic_vmax", "tight_vmax"):
                value = _bounds.BOUNDS[name](g, et, er_v, vm)
                checks.append(_check(name, premises, value, max_gap, sharp_v))
    er_r = min(eps_r, r_top)
    loss_bound = _bounds.optimal_policy_loss(g, eps_t, er_r, r_top, bound="tight")
    loss_sharp = _bounds.optimal_policy_loss_sharp(g, eps_t, er_r, r_top)
    checks.append(_check("optimal_policy_loss", "uniform", loss_bound, max_loss, loss_sharp))
    return CompareResult(
        setting="discounted",
        gamma=g,
        horizon=None,
        policy=pi,
        eps_t=eps_t,
        eps_r=eps_r,
        eps_t_policy=eps_t_pi,
        eps_r_policy=eps_r_pi,
        reward_shift=shift,
        r_max=r_top,
        v_max=v_max,
        v_max_policy=v_max_pi,
        v=v,
        v_hat=v_hat,
        gap=gap,
        max_gap=max_gap,
        worst_state=worst,
        optimal_loss=loss,
        checks=tuple(checks),
    )


def _compare_finite(
    fh: FiniteHorizonMDP, fh_hat: FiniteHorizonMDP, policy: object | None, r_max: float | None
) -> CompareResult:
    H, S, A = fh.horizon, fh.n_states, fh.n_actions
    if policy is None:
        policy = tabular.backward_induction(fh).policy
    pis = tabular.time_policy_matrix(policy, H, S, A)
    shift, r_top = _reward_shift((fh, fh_hat), r_max)
    eps_t = min(transition_error(fh, fh_hat), 2.0)
    eps_r = reward_error(fh, fh_hat)
    # The premise for a non-stationary policy: the worst step's chain.
    eps_t_pi = min(max(transition_error(fh, fh_hat, pis[h]) for h in range(H)), 2.0)
    eps_r_pi = max(reward_error(fh, fh_hat, pis[h]) for h in range(H))
    v = tabular.finite_horizon_evaluate(fh, pis)[0]
    v_hat = tabular.finite_horizon_evaluate(fh_hat, pis)[0]
    gap = tabular.finite_horizon_value_gap(fh, fh_hat, pis)[0]
    worst, max_gap = _gap_summary(gap)
    checks: list[BoundCheck] = []
    for premises, et, er in (("policy", eps_t_pi, eps_r_pi), ("uniform", eps_t, eps_r)):
        er_r = min(er, r_top)
        sharp = _bounds.sharp_finite(H, et, er_r, r_top, n_states=S)
        for name in ("classic_finite", "tight_finite"):
            value = _bounds.BOUNDS[name](H, et, er_r, r_top)
            checks.append(_check(name, premises, value, max_gap, sharp))
    return CompareResult(
        setting="finite_horizon",
        gamma=None,
        horizon=H,
        policy=pis,
        eps_t=eps_t,
        eps_r=eps_r,
        eps_t_policy=eps_t_pi,
        eps_r_policy=eps_r_pi,
        reward_shift=shift,
        r_max=r_top,
        v_max=None,
        v_max_policy=None,
        v=v,
        v_hat=v_hat,
        gap=gap,
        max_gap=max_gap,
        worst_state=worst,
        optimal_loss=None,
        checks=tuple(checks),
    )


def _compare_options(
    om: OptionModel, om_hat: OptionModel, policy: object | None, r_max: float | None
) -> CompareResult:
    S, n_opt = om.n_states, om.n_options
    if policy is None:
        policy = tabular.option_value_iteration(om).policy
    pi = tabular.policy_matrix(policy, S, n_opt)
    # Shifting option rewards is not value-neutral (an option's discounted duration varies),
    # so option rewards are used as they are: they must lie in [0, r_max].
    lo = float(min(om.R.min(), om_hat.R.min()))
    hi = float(max(om.R.max(), om_hat.R.max()))
    if lo < 0:
        raise ValueError(
            f"option rewards must be non-negative for the bounds of appendix B.3, got minimum "
            f"{lo!r}"
        )
    r_top = hi if r_max is None else float(check_range(r_max, "r_max", 0.0, None, lo_open=True))
    if r_top <= 0:
        r_top = 1.0
    if hi > r_top:
        raise ValueError(f"option rewards reach {hi!r}, above r_max = {r_top!r}")
    g = om.gamma
    # Entries lie in [0, gamma + PROB_ATOL]; clip round-off so the bound's domain holds.
    eps_t = min(option_transition_error(om, om_hat), g)
    eps_r = option_reward_error(om, om_hat)
    diff = np.abs(np.einsum("so,sot->st", pi, om.P - om_hat.P))
    eps_t_pi = min(float(diff.max()), g)
    eps_r_pi = float(np.abs(((om.R - om_hat.R) * pi).sum(-1)).max())
    diag = np.arange(S)
    zero_diag = not (np.any(om.P[diag, :, diag]) or np.any(om_hat.P[diag, :, diag]))
    n_eff = S if zero_diag else S + 1
    v = tabular.option_evaluate(om, pi)
    v_hat = tabular.option_evaluate(om_hat, pi)
    gap = tabular.option_value_gap(om, om_hat, pi)
    worst, max_gap = _gap_summary(gap)
    checks: list[BoundCheck] = []
    for premises, et, er in (("policy", eps_t_pi, eps_r_pi), ("uniform", eps_t, eps_r)):
        er_r = min(er, r_top)
        sharp = _bounds.options_sharp(g, et, er_r, max(S, 2), r_top, zero_diagonal=zero_diag)
        for name in ("options_classic", "options_tight"):
            value = _bounds.BOUNDS[name](g, et, er_r, max(n_eff, 2), r_top)
            checks.append(_check(name, premises, value, max_gap, sharp))
    return CompareResult(
        setting="options",
        gamma=g,
        horizon=None,
        policy=pi,
        eps_t=eps_t,
        eps_r=eps_r,
        eps_t_policy=eps_t_pi,
        eps_r_policy=eps_r_pi,
        reward_shift=0.0,
        r_max=r_top,
        v_max=None,
        v_max_policy=None,
        v=v,
        v_hat=v_hat,
        gap=gap,
        max_gap=max_gap,
        worst_state=worst,
        optimal_loss=None,
        checks=tuple(checks),
    )
