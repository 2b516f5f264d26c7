r"""Tightness witnesses: concrete model pairs whose value gap equals a bound exactly.

Each constructor has the name and arguments of the bound it attains (:mod:`simlemma.bounds`)
and returns a :class:`Witness`: both models, the policy, the start state and the parameters.
The gap a witness reports is *computed* from the two models by exact policy evaluation
(:func:`tabular.value_gap` and its finite-horizon and option analogues), never copied from the
bound's formula; :meth:`Witness.check` compares the two and measures the premises.

The constructions (all with a single action, so every policy is the same policy):

* :func:`tight` (Theorem 1, Sec. 4.1.4): two self-looping states with rewards ``r_max`` and 0;
  the estimate lowers the first reward by ``eps_r`` and leaks ``eps_t / 2`` of its self-loop
  probability into the zero-reward state.
* :func:`tight_vmax` (Theorem 2, Sec. 4.2.1): the same with reward ``(1 - gamma) v_max``; it
  exists only for ``eps_r <= (1 - gamma) v_max`` (otherwise the lowered reward is negative).
* :func:`tight_finite` (appendix B.2): the construction of Sec. 4.1.4 run for ``H`` undiscounted
  steps.
* :func:`options_tight` (appendix B.3.1): ``n_states`` abstract states, one option each moving
  to every other state with discounted probability ``gamma / (n - 1)`` and reward ``r_max``; the
  estimate lowers each off-diagonal entry by ``eps_t`` and the reward by ``eps_r``. It exists only
  for ``(n - 1) eps_t <= gamma`` (otherwise an entry would be negative).

Floating point. A requested ``eps_t = 1e-8`` cannot be stored exactly as the difference of two
probabilities near 1, so a witness is built from the nearest errors that *are* exactly the
differences of its stored models (they differ from the request by at most one rounding, about
``1e-16`` absolute). :attr:`Witness.params` holds these realised values and
:attr:`Witness.requested` the arguments as given; the gap equals the bound at ``params`` to
full precision.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

import tabular
from tabular import MDP, FiniteHorizonMDP, OptionModel
from tabular._validation import check_range, check_scalar_gamma, check_scalar_int

from . import bounds as _bounds
from .premises import (
    option_reward_error,
    option_transition_error,
    reward_error,
    transition_error,
)

__all__ = [
    "DriftCheck",
    "DriftWitness",
    "Witness",
    "WitnessCheck",
    "WITNESSES",
    "l1_drift_sharp",
    "optimal_policy_loss_sharp",
    "options_sharp",
    "options_tight",
    "sharp",
    "sharp_finite",
    "sharp_vmax",
    "tight",
    "tight_finite",
    "tight_vmax",
]


@dataclass(frozen=True)
class WitnessCheck:
    """What a witness was verified to do.

    Attributes
    ----------
    gap : float
        Exact value gap ``V(start) - V_hat(start)``, computed from the models.
    bound : float
        The bound evaluated at the witness's parameters.
    relative_error : float
        ``|gap - bound| / bound`` (0 when both are 0).
    eps_t, eps_r : float
        The premises measured on the models (L1 / per-entry as the bound defines them).
    reward_min, reward_max : float
        The range of both models' rewards, to be within ``[0, r_max]`` (or ``[0, v_max]``).
    value_max : float
        Largest value of either model (Theorem 2 requires it ``<= v_max``).
    optimality_gap : float or None
        Policy-loss witnesses only: how far :attr:`Witness.policy` and
        :attr:`Witness.policy_hat` are from optimal in their models (the larger of
        ``max_s V*(s) - V^policy(s)`` in ``mdp`` and the same for ``policy_hat`` in
        ``mdp_hat``, by an independent solve); 0 up to rounding.
    """

    gap: float
    bound: float
    relative_error: float
    eps_t: float
    eps_r: float
    reward_min: float
    reward_max: float
    value_max: float
    optimality_gap: float | None = None


@dataclass(frozen=True)
class Witness:
    """A pair of models attaining a simulation-lemma bound.

    Attributes
    ----------
    name : str
        The bound attained (a name in :mod:`simlemma.bounds`).
    reference : str
        Where the thesis gives the construction.
    mdp, mdp_hat : MDP, FiniteHorizonMDP or OptionModel
        The true and the estimated model.
    policy : (S,) int ndarray
        The policy whose value gap attains the bound.
    start : int
        The state at which it is attained.
    params : Mapping[str, float]
        The bound's arguments the witness realises exactly (see the module docstring).
    requested : Mapping[str, float]
        The arguments as passed to the constructor.
    policy_hat : (S,) int ndarray or None
        For a policy-loss witness (Sec. 4.1.5): an optimal policy of ``mdp_hat``; the gap is
        then the loss ``V^policy - V^policy_hat``, both evaluated in ``mdp``, and
        :attr:`policy` is an optimal policy of ``mdp``. ``None`` for value-gap witnesses.
    """

    name: str
    reference: str
    mdp: Any
    mdp_hat: Any
    policy: np.ndarray
    start: int
    params: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    requested: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    policy_hat: np.ndarray | None = None

    def values(self) -> tuple[np.ndarray, np.ndarray]:
        """Exact values of the policy in both models: ``(V, V_hat)``, each ``(S,)``.

        For the finite-horizon witness these are the values at step 0.
        """
        if isinstance(self.mdp, FiniteHorizonMDP):
            v = tabular.finite_horizon_evaluate(self.mdp, self.policy)[0]
            v_hat = tabular.finite_horizon_evaluate(self.mdp_hat, self.policy)[0]
        elif isinstance(self.mdp, OptionModel):
            v = tabular.option_evaluate(self.mdp, self.policy)
            v_hat = tabular.option_evaluate(self.mdp_hat, self.policy)
        else:
            v = tabular.evaluate(self.mdp, self.policy)
            v_hat = tabular.evaluate(self.mdp_hat, self.policy)
        return v, v_hat

    def gaps(self) -> np.ndarray:
        """Exact value gap ``V - V_hat`` per state, ``(S,)``, computed without cancellation.

        For a policy-loss witness: the loss ``V^policy(s) - V^policy_hat(s)`` in ``mdp``.
        """
        if self.policy_hat is not None:
            return tabular.evaluate(self.mdp, self.policy) - tabular.evaluate(
                self.mdp, self.policy_hat
            )
        if isinstance(self.mdp, FiniteHorizonMDP):
            return tabular.finite_horizon_value_gap(self.mdp, self.mdp_hat, self.policy)[0]
        if isinstance(self.mdp, OptionModel):
            return tabular.option_value_gap(self.mdp, self.mdp_hat, self.policy)
        return tabular.value_gap(self.mdp, self.mdp_hat, self.policy)

    @property
    def gap(self) -> float:
        """Exact value gap at :attr:`start`."""
        return float(self.gaps()[self.start])

    @property
    def bound(self) -> float:
        """The attained bound, evaluated by :mod:`simlemma.bounds` at :attr:`params`."""
        return float(_bounds.BOUNDS[self.name](**self.params))

    def check(self) -> WitnessCheck:
        """Compute the gap, the bound and the measured premises."""
        gap, bound = self.gap, self.bound
        rel = 0.0 if bound == gap else abs(gap - bound) / max(abs(bound), np.finfo(float).tiny)
        if isinstance(self.mdp, OptionModel):
            eps_t = option_transition_error(self.mdp, self.mdp_hat)
            eps_r = option_reward_error(self.mdp, self.mdp_hat)
        else:
            eps_t = transition_error(self.mdp, self.mdp_hat)
            eps_r = reward_error(self.mdp, self.mdp_hat)
        v, v_hat = self.values()
        rewards = np.concatenate([self.mdp.R.ravel(), self.mdp_hat.R.ravel()])
        optimality_gap = None
        if self.policy_hat is not None:
            v_hat = tabular.evaluate(self.mdp_hat, self.policy_hat)
            v = tabular.evaluate(self.mdp, self.policy)
            best = tabular.policy_iteration(self.mdp).v
            best_hat = tabular.policy_iteration(self.mdp_hat).v
            optimality_gap = float(max(np.max(best - v), np.max(best_hat - v_hat)))
        return WitnessCheck(
            gap=gap,
            bound=bound,
            relative_error=float(rel),
            eps_t=eps_t,
            eps_r=eps_r,
            reward_min=float(rewards.min()),
            reward_max=float(rewards.max()),
            value_max=float(max(v.max(), v_hat.max())),
            optimality_gap=optimality_gap,
        )

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready description: both models' arrays, the policy, the check."""

        def model(m: Any) -> dict[str, Any]:
            d: dict[str, Any] = {"kind": type(m).__name__, "P": m.P.tolist(), "R": m.R.tolist()}
            if isinstance(m, FiniteHorizonMDP):
                d["horizon"] = m.horizon
            else:
                d["gamma"] = m.gamma
            return d

        c = self.check()
        return {
            "witness": self.name,
            "reference": self.reference,
            "params": dict(self.params),
            "requested": dict(self.requested),
            "start": self.start,
            "policy": self.policy.tolist(),
            **({} if self.policy_hat is None else {"policy_hat": self.policy_hat.tolist()}),
            "gap": c.gap,
            "bound": c.bound,
            "relative_error": c.relative_error,
            "premises": {
                "eps_t": c.eps_t,
                "eps_r": c.eps_r,
                "reward_min": c.reward_min,
                "reward_max": c.reward_max,
                "value_max": c.value_max,
                **({} if c.optimality_gap is None else {"optimality_gap": c.optimality_gap}),
            },
            "mdp": model(self.mdp),
            "mdp_hat": model(self.mdp_hat),
        }


def _scalar(x: object, name: str, lo: float, hi: float | None, **kw: Any) -> float:
    arr = check_range(x, name, lo, hi, **kw)
    if arr.ndim != 0:
        raise ValueError(f"{name} must be a scalar to build a witness, got shape {arr.shape}")
    return float(arr)


def _leak(eps_t: float) -> tuple[float, float]:
    """Row ``[stay, leak]`` summing to 1 exactly in floating point, with ``leak ~ eps_t / 2``.

    ``stay + leak == 1`` holds exactly (Sterbenz's lemma), so the realised L1 distance
    ``2 * leak`` is what every later floating-point computation sees.
    """
    half = eps_t / 2.0
    if half <= 0.5:
        stay = 1.0 - half
        leak = 1.0 - stay
    else:
        leak = half
        stay = 1.0 - leak
    return stay, leak


def _two_state_pair(reward: float, eps_t: float, eps_r: float):
    """The two-state construction of Sec. 4.1.4: ``(P, R, P_hat, R_hat, eps_t, eps_r)``.

    Returns the realised ``eps_t`` and ``eps_r`` (equal to the requested ones up to one
    rounding), which are the errors the floating-point models really have.
    """
    stay, leak = _leak(eps_t)
    P = np.zeros((2, 1, 2))
    P[0, 0, 0] = 1.0
    P[1, 0, 1] = 1.0
    P_hat = P.copy()
    P_hat[0, 0, 0] = stay
    P_hat[0, 0, 1] = leak
    r_hat = max(reward - eps_r, 0.0)
    R = np.array([[reward], [0.0]])
    R_hat = np.array([[r_hat], [0.0]])
    return P, R, P_hat, R_hat, 2.0 * leak, reward - r_hat


def tight(gamma: float, eps_t: float, eps_r: float, r_max: float = 1.0) -> Witness:
    r"""The pair of Sec. 4.1.4 attaining Theorem 1 (Eq. 4.11) exactly.

    ``M``: states ``s1, s2`` loop on themselves, ``R(s1) = r_max``, ``R(s2) = 0``.
    ``M_hat``: ``R_hat(s1) = r_max - eps_r`` and ``s1`` moves to ``s2`` with probability
    ``eps_t / 2``, so ``||P_s1 - P_hat_s1||_1 = eps_t``. Then ``V(s1) = r_max / (1 - gamma)`` and
    ``V_hat(s1) = (r_max - eps_r) / (1 - gamma (1 - eps_t / 2))``.

    Parameters
    ----------
    gamma : float in [0, 1)
    eps_t : float in [0, 2]
        L1 transition error (total variation ``eps_t / 2``).
    eps_r : float in [0, r_max]
    r_max : float > 0
    """
    gamma = check_scalar_gamma(gamma)
    eps_t = _scalar(eps_t, "eps_t", 0.0, 2.0)
    r_max = _scalar(r_max, "r_max", 0.0, None, lo_open=True)
    eps_r = _scalar(eps_r, "eps_r", 0.0, r_max, hint=" (eps_r must lie in [0, r_max])")
    req = MappingProxyType({"gamma": gamma, "eps_t": eps_t, "eps_r": eps_r, "r_max": r_max})
    P, R, P_hat, R_hat, eps_t, eps_r = _two_state_pair(r_max, eps_t, eps_r)
    return Witness(
        name="tight",
        reference="Theorem 1, Eq. 4.11; construction Sec. 4.1.4",
        mdp=MDP(P, R, gamma),
        mdp_hat=MDP(P_hat, R_hat, gamma),
        policy=np.zeros(2, dtype=np.int64),
        start=0,
        requested=req,
        params=MappingProxyType({"gamma": gamma, "eps_t": eps_t, "eps_r": eps_r, "r_max": r_max}),
    )


def tight_vmax(gamma: float, eps_t: float, eps_r: float, v_max: float) -> Witness:
    r"""The pair of Sec. 4.2.1 attaining Theorem 2 (Eq. 4.13) exactly.

    As :func:`tight` with ``R(s1) = (1 - gamma) v_max``, so ``V(s1) = v_max``. It satisfies the
    theorem's premise ``R_hat >= 0`` only when ``eps_r <= (1 - gamma) v_max``; outside that range
    this constructor raises ``ValueError`` (the thesis proves tightness only there).
    """
    gamma = check_scalar_gamma(gamma)
    eps_t = _scalar(eps_t, "eps_t", 0.0, 2.0)
    v_max = _scalar(v_max, "v_max", 0.0, None, lo_open=True)
    eps_r = _scalar(eps_r, "eps_r", 0.0, v_max, hint=" (eps_r must lie in [0, v_max])")
    reward = (1.0 - gamma) * v_max
    if eps_r > reward:
        raise ValueError(
            f"eps_r = {eps_r!r} exceeds (1 - gamma) * v_max = {reward!r}: the Theorem 2 witness "
            "(Sec. 4.2.1) needs R_hat(s1) = (1 - gamma) v_max - eps_r >= 0, so it exists only "
            "for eps_r <= (1 - gamma) v_max"
        )
    req = MappingProxyType({"gamma": gamma, "eps_t": eps_t, "eps_r": eps_r, "v_max": v_max})
    P, R, P_hat, R_hat, eps_t, eps_r = _two_state_pair(reward, eps_t, eps_r)
    return Witness(
        name="tight_vmax",
        reference="Theorem 2, Eq. 4.13; construction Sec. 4.2.1",
        mdp=MDP(P, R, gamma),
        mdp_hat=MDP(P_hat, R_hat, gamma),
        policy=np.zeros(2, dtype=np.int64),
        start=0,
        requested=req,
        params=MappingProxyType({"gamma": gamma, "eps_t": eps_t, "eps_r": eps_r, "v_max": v_max}),
    )


def tight_finite(horizon: int, eps_t: float, eps_r: float, r_max: float = 1.0) -> Witness:
    r"""The Sec. 4.1.4 construction over ``H`` undiscounted steps, attaining appendix B.2's bound.

    ``V_0(s1) = H r_max`` and ``V_hat_0(s1) = (r_max - eps_r) sum_{t<H} (1 - eps_t / 2)^t``.
    """
    horizon = check_scalar_int(horizon, "horizon", 1)
    eps_t = _scalar(eps_t, "eps_t", 0.0, 2.0)
    r_max = _scalar(r_max, "r_max", 0.0, None, lo_open=True)
    eps_r = _scalar(eps_r, "eps_r", 0.0, r_max, hint=" (eps_r must lie in [0, r_max])")
    req = MappingProxyType({"horizon": horizon, "eps_t": eps_t, "eps_r": eps_r, "r_max": r_max})
    P, R, P_hat, R_hat, eps_t, eps_r = _two_state_pair(r_max, eps_t, eps_r)
    return Witness(
        name="tight_finite",
        reference="appendix B.2 (finite-horizon bound); construction as Sec. 4.1.4",
        mdp=FiniteHorizonMDP(P, R, horizon),
        mdp_hat=FiniteHorizonMDP(P_hat, R_hat, horizon),
        policy=np.zeros(2, dtype=np.int64),
        start=0,
        requested=req,
        params=MappingProxyType(
            {"horizon": horizon, "eps_t": eps_t, "eps_r": eps_r, "r_max": r_max}
        ),
    )


def options_tight(
    gamma: float, eps_t: float, eps_r: float, n_states: int, r_max: float = 1.0
) -> Witness:
    r"""The abstract option models of appendix B.3.1 attaining the hierarchy bound exactly.

    ``n_states`` abstract states, one option per state. The true option moves to every *other*
    state with discounted probability ``gamma / (n - 1)`` (so its row sums to ``gamma``) and earns
    ``r_max``; the estimate moves with ``gamma / (n - 1) - eps_t`` and earns ``r_max - eps_r``.
    By symmetry ``V = r_max / (1 - gamma)`` and
    ``V_hat = (r_max - eps_r) / (1 - gamma + (n - 1) eps_t)`` everywhere.

    ``eps_t`` is the per-entry error of Eq. B.1. The construction needs
    ``(n_states - 1) eps_t <= gamma``; outside that range this raises ``ValueError``.
    """
    gamma = check_scalar_gamma(gamma)
    n = check_scalar_int(n_states, "n_states", 2)
    r_max = _scalar(r_max, "r_max", 0.0, None, lo_open=True)
    eps_r = _scalar(eps_r, "eps_r", 0.0, r_max, hint=" (eps_r must lie in [0, r_max])")
    eps_t = _scalar(
        eps_t,
        "eps_t",
        0.0,
        gamma,
        hint=" (per-entry eps_t on multi-time models lies in [0, gamma])",
    )
    entry = gamma / (n - 1)
    if eps_t > entry:
        raise ValueError(
            f"eps_t = {eps_t!r} exceeds gamma / (n_states - 1) = {entry!r}: the options witness "
            "(appendix B.3.1) lowers each entry gamma / (n - 1) by eps_t, so it exists only for "
            "(n_states - 1) * eps_t <= gamma"
        )
    return _options_witness("options_tight", gamma, eps_t, eps_r, n, r_max)


def _options_witness(name: str, gamma: float, eps_t: float, eps_r: float, n: int, r_max: float,
                     zero_diagonal: bool = True):
    """The models of appendix B.3.1 with each estimated entry ``max(gamma/(n-1) - eps_t, 0)``
    (with ``zero_diagonal=False``: every entry, the diagonal included, ``gamma/n`` and
    ``max(gamma/n - eps_t, 0)``)."""
    req = {"gamma": gamma, "eps_t": eps_t, "eps_r": eps_r, "n_states": n, "r_max": r_max}
    if not zero_diagonal:
        req["zero_diagonal"] = False
    req = MappingProxyType(req)
    entry = gamma / (n - 1) if zero_diagonal else gamma / n
    entry_hat = max(entry - eps_t, 0.0)
    r_hat = max(r_max - eps_r, 0.0)
    eps_t, eps_r = entry - entry_hat, r_max - r_hat  # the errors the float models really have
    off = 1.0 - np.eye(n) if zero_diagonal else np.ones((n, n))
    P = (entry * off)[:, None, :]
    P_hat = (entry_hat * off)[:, None, :]
    R = np.full((n, 1), r_max)
    R_hat = np.full((n, 1), r_hat)
    return Witness(
        name=name,
        reference="Sec. 4.1.6; appendix B.3, construction B.3.1",
        mdp=OptionModel(P, R, gamma),
        mdp_hat=OptionModel(P_hat, R_hat, gamma),
        policy=np.zeros(n, dtype=np.int64),
        start=0,
        requested=req,
        params=MappingProxyType(
            {"gamma": gamma, "eps_t": eps_t, "eps_r": eps_r, "n_states": n, "r_max": r_max,
             **({} if zero_diagonal else {"zero_diagonal": False})}
        ),
    )


# --------------------------------------------------------------------------------------------
# Witnesses of the sharp bounds (simlemma.bounds.sharp*): the exact suprema, in every regime.
# --------------------------------------------------------------------------------------------


def _n_states_arg(n_states: object, minimum: int = 1) -> int | None:
    return None if n_states is None else check_scalar_int(n_states, "n_states", minimum)


def _pad(P: np.ndarray, R: np.ndarray, n: int | None) -> tuple[np.ndarray, np.ndarray]:
    """Add zero-reward self-looping states (never reached from state 0) up to ``n`` states."""
    S = P.shape[0]
    if n is None or n <= S:
        return P, R
    P2 = np.zeros((n, P.shape[1], n))
    P2[:S, :, :S] = P
    for s in range(S, n):
        P2[s, :, s] = 1.0
    return P2, np.vstack([R, np.zeros((n - S, R.shape[1]))])


def _pair_of_size(reward: float, eps_t: float, eps_r: float, n: int | None):
    """Sec. 4.1.4's pair (``n >= 2`` or ``None``) or one self-looping state (``n == 1``).

    Returns ``(P, R, P_hat, R_hat, eps_t, eps_r)`` with the realised errors.
    """
    if n == 1:
        P = np.ones((1, 1, 1))
        r_hat = max(reward - eps_r, 0.0)
        return P, np.array([[reward]]), P, np.array([[r_hat]]), 0.0, reward - r_hat
    P, R, P_hat, R_hat, et, er = _two_state_pair(reward, eps_t, eps_r)
    P, R = _pad(P, R, n)
    P_hat, R_hat = _pad(P_hat, R_hat, n)
    return P, R, P_hat, R_hat, et, er


def _sized(params: dict[str, Any], n: int | None) -> MappingProxyType:
    return MappingProxyType(params if n is None else {**params, "n_states": n})


def sharp(
    gamma: float, eps_t: float, eps_r: float, r_max: float = 1.0, *, n_states: int | None = None
) -> Witness:
    r"""A pair attaining :func:`simlemma.bounds.sharp` in every regime.

    Two or more states: the pair of Sec. 4.1.4 (as :func:`tight`), padded with unreachable
    zero-reward states up to ``n_states``. One state: rewards ``r_max`` and ``r_max - eps_r``
    (transitions cannot differ), gap ``eps_r / (1 - gamma)``.
    """
    gamma = check_scalar_gamma(gamma)
    eps_t = _scalar(eps_t, "eps_t", 0.0, 2.0)
    r_max = _scalar(r_max, "r_max", 0.0, None, lo_open=True)
    eps_r = _scalar(eps_r, "eps_r", 0.0, r_max, hint=" (eps_r must lie in [0, r_max])")
    n = _n_states_arg(n_states)
    req = _sized({"gamma": gamma, "eps_t": eps_t, "eps_r": eps_r, "r_max": r_max}, n)
    P, R, P_hat, R_hat, et, er = _pair_of_size(r_max, eps_t, eps_r, n)
    return Witness(
        name="sharp",
        reference="Theorem 1, Eq. 4.11; construction Sec. 4.1.4 (one state: ledger "
        "beyond-small-S)",
        mdp=MDP(P, R, gamma),
        mdp_hat=MDP(P_hat, R_hat, gamma),
        policy=np.zeros(P.shape[0], dtype=np.int64),
        start=0,
        requested=req,
        params=_sized({"gamma": gamma, "eps_t": et, "eps_r": er, "r_max": r_max}, n),
    )


def sharp_vmax(
    gamma: float, eps_t: float, eps_r: float, v_max: float, *, n_states: int | None = None
) -> Witness:
    r"""A pair attaining :func:`simlemma.bounds.sharp_vmax` = ``min(Eq. 4.13, v_max)``.

    * ``eps_r <= (1 - gamma) v_max``: the pair of Sec. 4.2.1 (as :func:`tight_vmax`), gap
      Eq. 4.13.
    * ``eps_r > (1 - gamma) v_max``: state ``s1`` loops with reward ``(1 - gamma) v_max`` in
      ``M`` and 0 in ``M_hat`` (``V = v_max``, ``V_hat = 0``), so only ``(1 - gamma) v_max`` of
      the allowed reward error and none of the transition error is used; gap ``v_max``.
    * One state (``n_states=1``): rewards ``(1 - gamma) v_max`` and
      ``(1 - gamma) v_max - min(eps_r, (1 - gamma) v_max)``; gap
      ``min(eps_r / (1 - gamma), v_max)``.
    """
    gamma = check_scalar_gamma(gamma)
    eps_t = _scalar(eps_t, "eps_t", 0.0, 2.0)
    v_max = _scalar(v_max, "v_max", 0.0, None, lo_open=True)
    eps_r = _scalar(eps_r, "eps_r", 0.0, v_max, hint=" (eps_r must lie in [0, v_max])")
    n = _n_states_arg(n_states)
    req = _sized({"gamma": gamma, "eps_t": eps_t, "eps_r": eps_r, "v_max": v_max}, n)
    reward = (1.0 - gamma) * v_max
    if eps_r <= reward or n == 1:
        P, R, P_hat, R_hat, et, er = _pair_of_size(reward, eps_t, min(eps_r, reward), n)
        reference = "Theorem 2, Eq. 4.13; construction Sec. 4.2.1"
        if n == 1:
            reference = "min(eps_r / (1 - gamma), v_max) with one state (ledger beyond-small-S)"
    else:
        P, R, P_hat, R_hat, et, er = _pair_of_size(reward, 0.0, reward, n if n else 2)
        reference = "v_max, the supremum when eps_r > (1 - gamma) v_max (ledger beyond-thm-2)"
    return Witness(
        name="sharp_vmax",
        reference=reference,
        mdp=MDP(P, R, gamma),
        mdp_hat=MDP(P_hat, R_hat, gamma),
        policy=np.zeros(P.shape[0], dtype=np.int64),
        start=0,
        requested=req,
        params=_sized({"gamma": gamma, "eps_t": et, "eps_r": er, "v_max": v_max}, n),
    )


def sharp_finite(
    horizon: int, eps_t: float, eps_r: float, r_max: float = 1.0, *, n_states: int | None = None
) -> Witness:
    r"""A pair attaining :func:`simlemma.bounds.sharp_finite` (appendix B.2) in every regime:
    the Sec. 4.1.4 pair run for ``H`` steps, or one state whose reward drops by ``eps_r``."""
    horizon = check_scalar_int(horizon, "horizon", 1)
    eps_t = _scalar(eps_t, "eps_t", 0.0, 2.0)
    r_max = _scalar(r_max, "r_max", 0.0, None, lo_open=True)
    eps_r = _scalar(eps_r, "eps_r", 0.0, r_max, hint=" (eps_r must lie in [0, r_max])")
    n = _n_states_arg(n_states)
    req = _sized({"horizon": horizon, "eps_t": eps_t, "eps_r": eps_r, "r_max": r_max}, n)
    P, R, P_hat, R_hat, et, er = _pair_of_size(r_max, eps_t, eps_r, n)
    return Witness(
        name="sharp_finite",
        reference="appendix B.2 (finite-horizon bound); construction as Sec. 4.1.4",
        mdp=FiniteHorizonMDP(P, R, horizon),
        mdp_hat=FiniteHorizonMDP(P_hat, R_hat, horizon),
        policy=np.zeros(P.shape[0], dtype=np.int64),
        start=0,
        requested=req,
        params=_sized({"horizon": horizon, "eps_t": et, "eps_r": er, "r_max": r_max}, n),
    )


def options_sharp(
    gamma: float, eps_t: float, eps_r: float, n_states: int, r_max: float = 1.0, *,
    zero_diagonal: bool = True,
) -> Witness:
    r"""Option models attaining :func:`simlemma.bounds.options_sharp` for every ``eps_t``.

    The construction of :func:`options_tight` with each estimated entry
    ``max(gamma / (n - 1) - eps_t, 0)``: when ``(n - 1) eps_t > gamma`` the estimated options
    never move (their value is their reward ``r_max - eps_r``) and the realised per-entry error
    is ``gamma / (n - 1) < eps_t``. With ``zero_diagonal=False`` (the supremum for models whose
    diagonal may be non-zero) every entry of a true row, the diagonal included, is
    ``gamma / n`` and the estimate's ``max(gamma / n - eps_t, 0)``.
    """
    if not isinstance(zero_diagonal, bool | np.bool_):
        raise TypeError(f"zero_diagonal = {zero_diagonal!r} must be True or False")
    gamma = check_scalar_gamma(gamma)
    n = check_scalar_int(n_states, "n_states", 2)
    r_max = _scalar(r_max, "r_max", 0.0, None, lo_open=True)
    eps_r = _scalar(eps_r, "eps_r", 0.0, r_max, hint=" (eps_r must lie in [0, r_max])")
    hint = " (per-entry eps_t on multi-time models lies in [0, gamma])"
    eps_t = _scalar(eps_t, "eps_t", 0.0, gamma, hint=hint)
    return _options_witness("options_sharp", gamma, eps_t, eps_r, n, r_max,
                            bool(zero_diagonal))


def optimal_policy_loss_sharp(
    gamma: float,
    eps_t: float,
    eps_r: float,
    r_max: float = 1.0,
    *,
    v_max: float | None = None,
    slack: float = 0.0,
) -> Witness:
    r"""Three-state models whose optimal-policy loss (Sec. 4.1.5) is the sharp supremum.

    States ``s0, z, h``; ``z`` and ``h`` absorb with rewards 0 and ``r``, where ``r = r_max``
    (Theorem 1's premises) or ``r = (1 - gamma) v_max`` (Theorem 2's, with ``eps_r`` reduced to
    ``min(eps_r, r)``); ``e = eps_t / 2``. Two actions at ``s0``:

    * ``a``: ``M`` earns ``r`` and stays; ``M_hat`` earns ``r - eps_r``, stays w.p. ``1 - e``
      and falls to ``z`` w.p. ``e``.
    * ``b``: ``M`` earns ``c`` and falls to ``z`` w.p. ``e``; ``M_hat`` earns ``c + eps_r`` and
      jumps to ``h`` w.p. ``e``.

    With ``c = max(0, r - 2 eps_r - gamma e r / (1 - gamma)) + slack``, ``a`` is optimal in
    ``M`` and ``b`` in ``M_hat``; the loss at ``s0`` is ``r/(1-gamma) - c / (1 - gamma + gamma
    e)``, which is :func:`simlemma.bounds.optimal_policy_loss_sharp` at ``slack = 0``. There
    ``a`` and ``b`` tie in ``M_hat`` whenever ``c > 0``, and the witness takes ``b`` (an
    optimal policy of ``M_hat``). For ``slack > 0`` ``b`` is the unique optimal action of
    ``M_hat`` and the loss falls short of the supremum by ``slack / (1 - gamma + gamma e)``: a
    sequence of witnesses with strictly optimal estimated policies approaching it.

    ``policy`` is ``a`` (optimal in ``M``), ``policy_hat`` is ``b``; the gap reported is the
    loss, computed by evaluating both policies in ``M``.
    """
    gamma = check_scalar_gamma(gamma)
    eps_t = _scalar(eps_t, "eps_t", 0.0, 2.0)
    if v_max is None:
        r = _scalar(r_max, "r_max", 0.0, None, lo_open=True)
        eps_r = _scalar(eps_r, "eps_r", 0.0, r, hint=" (eps_r must lie in [0, r_max])")
        req = {"gamma": gamma, "eps_t": eps_t, "eps_r": eps_r, "r_max": r}
        er = eps_r
    else:
        if r_max != 1.0:
            raise ValueError(f"r_max = {r_max!r} is not used with v_max; pass v_max only")
        vm = _scalar(v_max, "v_max", 0.0, None, lo_open=True)
        eps_r = _scalar(eps_r, "eps_r", 0.0, vm, hint=" (eps_r must lie in [0, v_max])")
        req = {"gamma": gamma, "eps_t": eps_t, "eps_r": eps_r, "v_max": vm}
        r = (1.0 - gamma) * vm
        er = min(eps_r, r)
    slack = _scalar(slack, "slack", 0.0, None)
    stay, e = _leak(eps_t)
    c = max(0.0, r - 2.0 * er - gamma * e * r / (1.0 - gamma)) + slack
    z, h = 1, 2
    P = np.zeros((3, 2, 3))
    P_hat = np.zeros((3, 2, 3))
    for m in (P, P_hat):
        m[z, :, z] = 1.0
        m[h, :, h] = 1.0
    P[0, 0, 0] = 1.0
    P_hat[0, 0, 0], P_hat[0, 0, z] = stay, e
    P[0, 1, 0], P[0, 1, z] = stay, e
    P_hat[0, 1, 0], P_hat[0, 1, h] = stay, e
    R = np.array([[r, c], [0.0, 0.0], [r, r]])
    R_hat = np.array([[r - er, c + er], [0.0, 0.0], [r, r]])
    realised_er = float(np.max(np.abs(R - R_hat)))
    params = {"gamma": gamma, "eps_t": 2.0 * e, "eps_r": realised_er}
    params.update({"r_max": r} if v_max is None else {"v_max": req["v_max"]})
    return Witness(
        name="optimal_policy_loss_sharp",
        reference="Sec. 4.1.5; construction ledger beyond-sec-4.1.5",
        mdp=MDP(P, R, gamma),
        mdp_hat=MDP(P_hat, R_hat, gamma),
        policy=np.zeros(3, dtype=np.int64),
        start=0,
        requested=MappingProxyType({**req, "slack": slack}),
        params=MappingProxyType(params),
        policy_hat=np.array([1, 0, 0], dtype=np.int64),
    )


@dataclass(frozen=True)
class DriftCheck:
    """What a drift witness was verified to do.

    Attributes
    ----------
    distance : float
        ``||P^t_{s0} - P_hat^t_{s0}||_1``, from matrix powers of the two chains.
    bound : float
        :func:`simlemma.bounds.l1_drift_sharp` at the witness's parameters.
    relative_error : float
        ``|distance - bound| / bound`` (0 when both are 0).
    overlap : float
        ``sum_s min(P^t_{s0}(s), P_hat^t_{s0}(s))``, the overlap mass of Eq. 4.10.
    overlap_bound : float
        :func:`simlemma.bounds.overlap_drift`, attained as well.
    eps_t : float
        The one-step L1 error measured on the two chains.
    """

    distance: float
    bound: float
    relative_error: float
    overlap: float
    overlap_bound: float
    eps_t: float


@dataclass(frozen=True)
class DriftWitness:
    """Two Markov chains whose ``t``-step distributions drift apart as fast as possible.

    Attributes
    ----------
    name : str
        ``"l1_drift_sharp"``.
    chain, chain_hat : (S, S) ndarray
        Transition matrices of the true and the estimated chain.
    start : int
        The start state ``s0``.
    t : int
        Number of steps.
    params, requested : Mapping[str, float]
        Realised and requested arguments (see the module docstring).
    """

    name: str
    chain: np.ndarray
    chain_hat: np.ndarray
    start: int
    t: int
    params: MappingProxyType
    requested: MappingProxyType

    def distributions(self) -> tuple[np.ndarray, np.ndarray]:
        """The ``t``-step state distributions from :attr:`start`, ``(S,)`` each."""
        p = np.linalg.matrix_power(self.chain, self.t)[self.start]
        q = np.linalg.matrix_power(self.chain_hat, self.t)[self.start]
        return p, q

    def check(self) -> DriftCheck:
        """Measure the drift, the overlap and the one-step error from the chains."""
        p, q = self.distributions()
        distance = float(np.abs(p - q).sum())
        bound = float(_bounds.l1_drift_sharp(**self.params))
        rel = 0.0 if bound == distance else abs(distance - bound) / max(bound, np.finfo(float).tiny)
        return DriftCheck(
            distance=distance,
            bound=bound,
            relative_error=float(rel),
            overlap=float(np.minimum(p, q).sum()),
            overlap_bound=float(_bounds.overlap_drift(**self.params)),
            eps_t=float(np.abs(self.chain - self.chain_hat).sum(axis=1).max()),
        )

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready description: both chains, the distributions, the check."""
        c = self.check()
        p, q = self.distributions()
        return {
            "witness": self.name,
            "reference": "Eq. 4.10 via Eq. 4.8 (one state leaking eps_t / 2 per step)",
            "params": dict(self.params),
            "requested": dict(self.requested),
            "start": self.start,
            "distance": c.distance,
            "bound": c.bound,
            "relative_error": c.relative_error,
            "overlap": c.overlap,
            "overlap_bound": c.overlap_bound,
            "premises": {"eps_t": c.eps_t},
            "chain": self.chain.tolist(),
            "chain_hat": self.chain_hat.tolist(),
            "p_t": p.tolist(),
            "p_hat_t": q.tolist(),
        }


def l1_drift_sharp(eps_t: float, t: int) -> DriftWitness:
    r"""Chains attaining :func:`simlemma.bounds.l1_drift_sharp` and Eq. 4.10's overlap.

    ``s0`` keeps all its mass in the true chain; the estimate leaks ``eps_t / 2`` of it per step
    into an absorbing state. After ``t`` steps the estimate has ``(1 - eps_t/2)^t`` left at
    ``s0``, so the overlap is ``(1 - eps_t/2)^t`` and the L1 distance ``2 (1 - (1 -
    eps_t/2)^t)``.
    """
    eps_t = _scalar(eps_t, "eps_t", 0.0, 2.0)
    t = check_scalar_int(t, "t", 0)
    stay, leak = _leak(eps_t)
    chain = np.eye(2)
    chain_hat = np.array([[stay, leak], [0.0, 1.0]])
    return DriftWitness(
        name="l1_drift_sharp",
        chain=chain,
        chain_hat=chain_hat,
        start=0,
        t=t,
        params=MappingProxyType({"eps_t": 2.0 * leak, "t": t}),
        requested=MappingProxyType({"eps_t": eps_t, "t": t}),
    )


#: Witness constructors by the name of the bound they attain.
WITNESSES = {
    "tight": tight,
    "tight_vmax": tight_vmax,
    "tight_finite": tight_finite,
    "options_tight": options_tight,
    "sharp": sharp,
    "sharp_vmax": sharp_vmax,
    "sharp_finite": sharp_finite,
    "options_sharp": options_sharp,
    "optimal_policy_loss_sharp": optimal_policy_loss_sharp,
    "l1_drift_sharp": l1_drift_sharp,
}
