r"""``fitted-q``: the deep targets implement the tabular rules (the bridge between the halves).

**Claim.** :mod:`deep.targets` computes, for every rule, the sampled form of a tabular optimistic
backup on the empirical model (chapter 6; Eq. 2.5, 2.7, 6.4-6.5, 5.1-5.2). So fitted Q
iteration (FQI) with a Q-network and a rule's target, on a fixed dataset with *frozen* exact
counts, converges to the fixed point of that rule's tabular backup on the dataset's empirical
model. Sec. 6.2.2 adds: VMI's values stay below :math:`V_{MAX}` by construction, while BBE's
may exceed it "by a factor of up to :math:`1/(1-\gamma)`" when the bonus scale is large; DOIE's
:math:`Q^+` bootstrap (a convex combination with :math:`Q_{MAX} = V_{MAX}`) stays below too.

**Setting.** A one-hot tabular environment (:class:`deep.envs.OneHot`: RiverSwim, SixArms, the
combination lock, the gridworld). The dataset samples every pair ``(s, a)`` ``n(s, a)`` times
from the environment (``reset(options={"state": s})`` then ``step(a)``), with ``n(s, a)`` drawn
uniformly from ``1..n_max`` (seeded), so the bonuses differ between pairs and every pair is
visited. :class:`deep.novelty.exact_counts.ExactCounts` observes the dataset once; its bonus
:math:`\mathcal B = 1/\sqrt{n(s, a)}` and knownness :math:`\kappa = 1 - (n + 1)^{-M}` never
change afterwards (DOIE runs at OPIQ's ``M = 2``, knownness 0.75 to 0.96 here, and at
``M = 1/2``, 0.29 to 0.55, where ``Q+`` leans on ``V_MAX``). Rewards are divided by the
environment's ``r_max`` and the bonus scale ``kappa`` is in units of ``r_max``: every rule
is positively homogeneous of degree one in ``(r, kappa, V_MAX)`` (Eq. 6.5's ``lambda`` is
scale-free), so this fixes the units of the values (``V_MAX = 1 / (1 - gamma)``) without
changing any fixed point up to that scale.

**The correspondence** (``P_hat``, ``R_hat`` the empirical model of the dataset,
:class:`tabular.empirical.EmpiricalModel`; ``B`` the frozen bonus table; ``K`` the knownness
table; :func:`tabular.backups.optimistic_value_iteration` is ``ovi``):

========  ==========================================  ===========================================
rule      deep target (:func:`deep.targets.target`)   tabular fixed point on ``(P_hat, R_hat)``
========  ==========================================  ===========================================
plain     ``r + gamma max_a' Q(s', a')`` (Eq. 2.5)    ``ovi(method="empirical")``:
                                                      ``Q = R_hat + gamma P_hat V``
bbe       ``r + kappa B(s, a) + gamma V(s')``         ``ovi(method="mbie-eb", bonus=kappa * B)``:
          (Eq. 2.7)                                   ``Q = R_hat + kappa B + gamma P_hat V``
                                                      (the MBIE-EB backup with that bonus)
vmi       ``r + gamma (w V_MAX + (1 - w) V(s'))``,    ``ovi(method="vmi", weight=w)``:
          ``w = vmi_weight(kappa, B, gamma, V_MAX)``  ``Q = R_hat + gamma (w V_MAX
          (Eq. 6.4-6.5)                               + (1 - w) P_hat V)``
doie      ``r + gamma max_a' Q+(s', a')``,            not a method of ``ovi``:
          ``Q+ = K Q + (1 - K) V_MAX`` (Eq. 5.1-5.2)  :func:`doie_fixed_point`,
                                                      ``Q = R_hat + gamma P_hat V+``,
                                                      ``V+(s) = max_a Q+(s, a)``
========  ==========================================  ===========================================

Why the left column converges to the right one: with a squared loss over the whole dataset, a
network that can represent any table (one-hot inputs) minimises it at the per-pair mean of the
targets, and every target above is the sampled ``r`` plus a function of ``s'`` (given the
target network's values and the frozen ``B(s, a)``, ``K``), so that mean is ``R_hat`` plus the
``P_hat``-expectation of that function: the tabular backup of the target network's values on
the empirical model (``tests/test_deep_dqn.py::test_loss_is_minimised_at_the_tabular_backup``).
FQI (copy the online network to the target network, then regress) therefore iterates the
tabular operator, a sup-norm ``gamma``-contraction for each rule, up to each regression's
error. Eq. 5.2's text bootstraps on ``Q+(s, a')``; the target uses ``s'`` (Sec. 5.1's prose,
and :func:`tabular.rules.doie_target`).

**What FQI is here.** ``q_network`` (an MLP, ``hidden`` widths) initialised from the run's seed,
its output multiplied by ``V_MAX`` (:class:`ScaledQ`: the MLP learns ``Q / V_MAX``, of order one;
Adam's steps have a fixed size in parameter space, and in a pilot without the scale the rounds
on BBE's values of several ``V_MAX`` lagged behind the contraction, 0.17 ``V_MAX`` from the fixed
point after 150 rounds on SixArms at ``kappa = 4`` against 0.002 with it); ``iterations`` rounds
of: target network <- online network, the full-batch targets of the rule
(:func:`deep.targets.target`, no double DQN, no clipping, ``terminated = 0``: the tasks are
continuing), then ``steps`` full-batch Adam steps on the mean squared error. A squared loss
(not the DQN's Huber default) because its minimiser is the mean target; a Huber loss's is not
(for residuals above its threshold it is closer to a median). One torch thread
(:func:`deep.dqn.torch_worker_settings`); no randomness after the initialisation. The network
computes in float32 (its targets use the module's float32 bonus); the tabular side reads the
same module's tables in float64 (a relative difference of order 1e-8, far below the criterion).

**Criterion** (chosen before the runs; a pre-registered test, :mod:`deep.validate.stats`):
for each rule, the statistic is the largest, over the *settings* of the rule (environment and
bonus scale or knownness exponent), of the mean over seeds of the final
:math:`\|Q_\theta - Q_{tab}\|_\infty / V_{MAX}`; the rule's claim is reproduced when the whole
95% stratified-bootstrap interval of that statistic (the seeds of each setting resampled within
the setting) lies below 0.05 (:data:`CRITERION`), not reproduced when it lies at or above, and
inconclusive when it straddles 0.05. The maximum over settings, not a pooled mean or an IQM:
the claim is that the target implements the rule in *every* setting, so one environment in
which FQI lands elsewhere must be able to fail it. The full profile runs 10 seeds per setting
(:data:`SEEDS_FULL`); the power note (:data:`POWER`) is from the 3-seed pilot. The worst single
run is reported beside it. Fairness: the network sees exactly the targets the theory
talks about, so what separates it from the tabular answer is optimisation error (a finite
number of Adam steps per regression), the finite number of FQI rounds (``gamma^K`` times the
initial distance, which for BBE at a large ``kappa`` is several ``V_MAX``), and float32
arithmetic; 5% of ``V_MAX`` is a tolerance on those at this scale (a few hundred samples, an
MLP of two 64-unit layers). It is not always a tolerance finer than the differences between
the rules: BBE's bonus moves the fixed point by up to ``kappa max(B) / (1 - gamma)``, which in
units of ``V_MAX`` is ``kappa max(B) / r_max``, so at ``kappa = 0.1`` the rules can be closer
to one another than 0.05. The summary therefore also reports, per rule, the smallest distance
from a run's tabular fixed point to that of any other rule or scale on the same dataset (the
resolution of the test) and how often the network is nearer its own rule's fixed point than
every other one (``identified``); these are reported, not part of the pass criterion. The
training budget (rounds, steps, learning rate) was fixed on pilot runs of one seed, not to make
a verdict pass.

**The bound of Sec. 6.2.2** is a second verdict, read off the same records: the tabular VMI
and DOIE fixed points are at most ``V_MAX`` (within ``1e-9``: the solver's certificate) and
the networks' within the criterion of it, in *every* run. A bound is refuted by one run above
it, so this verdict is the worst case over all runs, not an interval. That BBE's tabular fixed
point exceeds ``V_MAX`` at the largest bonus scale is arithmetic (its bonus alone is
``kappa max(B) / (1 - gamma)``), so it is reported beside the verdict, with BBE's ceiling
``(1 + kappa max(B)) V_MAX`` and the networks' BBE values, and is not part of the criterion.
"""

from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from torch import nn

from .base import Experiment, Verdict, register
from .stats import Criterion

__all__ = [
    "CRITERION",
    "CONVERGENCE",
    "BOUND_TOL",
    "PROFILES",
    "Dataset",
    "collect",
    "tabular_fixed_point",
    "doie_fixed_point",
    "ScaledQ",
    "fitted_q_iteration",
    "configs",
    "run",
    "summarize",
    "rows",
    "EXPERIMENT",
]

#: Pass criterion: final ``||Q_net - Q_tab||_inf / V_MAX`` of every run of a rule.
CRITERION = 0.05
#: Seeds per setting of the full profile.
SEEDS_FULL = 10
#: The power note, from the 3-seed pilot (the records committed before this criterion): the
#: per-seed standard deviation of the final sup / V_MAX of a setting was at most 0.0054
#: (median 0.00045); with 10 seeds a setting's mean has a 95% interval of half-width about
#: 1.96 * 0.0054 / sqrt(10) = 0.0034, so a setting whose mean is within about 0.003 of the
#: criterion can come out inconclusive, and one further away is decided.
POWER = ("pilot (3 seeds) per-seed sd of a setting's sup / V_MAX <= 0.0054, so the 95% "
         "interval of a 10-seed mean is about +-0.0034: means within ~0.003 of 0.05 can be "
         "inconclusive")  # fmt: skip
#: The pre-registered test of each rule's convergence (module docstring).
CONVERGENCE = Criterion(
    statistic="max over the rule's settings of the mean over seeds of final "
              "||Q_net - Q_tab||_inf / V_MAX",
    threshold=CRITERION, direction="<", seeds=SEEDS_FULL,
    how_it_could_fail="in some setting (environment, bonus scale) FQI with the rule's deep "
                      "target ends, on average over seeds, 5% of V_MAX or more away from the "
                      "rule's tabular fixed point (a target that implements another backup "
                      "lands at that backup's fixed point instead)",
    power=POWER,
)  # fmt: skip
#: Tolerance of "the tabular fixed point is at most V_MAX" (the solver's ``tol`` is 1e-10).
BOUND_TOL = 1e-9
#: Rules in the order of the verdicts (:data:`deep.targets.RULES`).
RULE_ORDER = ("plain", "bbe", "vmi", "doie")
#: Rules whose target has a bonus scale ``kappa``.
SCALED_RULES = ("bbe", "vmi")

#: Shared training budget and dataset (the same for both profiles; the full one adds
#: environments, bonus scales and seeds).
_COMMON = {
    "gamma": 0.95,
    "n_max": 4,
    "hidden": [64, 64],
    "iterations": 150,
    "steps": 20,
    "lr": 3e-3,
}

#: The sweeps: environments (name, constructor arguments), the bonus scales of BBE and VMI,
#: and DOIE's knownness exponents ``M`` (``kappa = 1 - (n + 1)^-M``: OPIQ's 2, and 1/2, whose
#: optimism ``1 / sqrt(n + 1)`` decays like the bonus).
PROFILES: dict[str, dict[str, Any]] = {
    "quick": {"envs": [["combolock", {}]], "kappas": [0.1, 2.0], "ms": [0.5, 2.0]},
    "full": {
        "envs": [["riverswim", {}], ["sixarms", {}], ["combolock", {}], ["gridworld", {}]],
        "kappas": [0.1, 1.0, 4.0],
        "ms": [0.5, 2.0],
    },
}


# --------------------------------------------------------------------------------------------
# The dataset and its frozen counts
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Dataset:
    """A fixed dataset of transitions of a one-hot environment, rewards divided by ``r_max``.

    Attributes
    ----------
    s, a, s_next : (N,) int64 ndarray
    r : (N,) float64 ndarray
        ``reward / r_max``.
    n : (S, A) int64 ndarray
        Visits of each pair (all ``>= 1``).
    n_states, n_actions : int
    r_max : float
        The environment's ``r_max`` (the reward unit).
    """

    s: np.ndarray
    a: np.ndarray
    r: np.ndarray
    s_next: np.ndarray
    n: np.ndarray
    n_states: int
    n_actions: int
    r_max: float


def _seeds(seed: int) -> tuple[int, int]:
    """The data seed and the network seed of a run's ``seed``."""
    data_ss, net_ss = np.random.SeedSequence(seed).spawn(2)
    return int(data_ss.generate_state(1)[0]), int(net_ss.generate_state(1)[0])


def collect(config: dict[str, Any]) -> Dataset:
    """Sample every pair ``(s, a)`` ``n(s, a) ~ U{1..n_max}`` times from the environment of
    ``config`` (pairs in ``s``-major order); a pure function of ``env``, ``env_kwargs``,
    ``n_max`` and ``seed`` (every rule of a seed sees the same dataset)."""
    from deep.envs import make_env

    env = make_env(config["env"], **config["env_kwargs"])
    S, A = env.n_states, env.n_actions
    data_seed, _ = _seeds(config["seed"])
    rng = np.random.default_rng(data_seed)
    n = rng.integers(1, int(config["n_max"]) + 1, size=(S, A))
    s_pair, a_pair = np.divmod(np.arange(S * A), A)
    s = np.repeat(s_pair, n.ravel())
    a = np.repeat(a_pair, n.ravel())
    r = np.empty(len(s))
    s_next = np.empty(len(s), dtype=np.int64)
    env.reset(seed=data_seed)
    for i in range(len(s)):
        env.reset(options={"state": int(s[i])})
        _, reward, _, _, info = env.step(int(a[i]))
        r[i], s_next[i] = reward, info["state"]
    if not env.r_max > 0:
        raise ValueError(f"env = {config['env']!r} has r_max = {env.r_max!r}; it must be > 0")
    return Dataset(s=s, a=a, r=r / env.r_max, s_next=s_next, n=n.astype(np.int64),
                   n_states=S, n_actions=A, r_max=float(env.r_max))  # fmt: skip


def _novelty(data: Dataset, m: float) -> Any:
    """:class:`ExactCounts` that has observed the whole dataset (then frozen)."""
    from deep.novelty.exact_counts import ExactCounts

    nov = ExactCounts((data.n_states,), data.n_actions, m=m)
    eye = torch.eye(data.n_states)
    nov.observe(eye[torch.as_tensor(data.s)], torch.as_tensor(data.a))
    return nov


def _tables(nov: Any, n_states: int, n_actions: int) -> tuple[np.ndarray, np.ndarray]:
    """The bonus ``B (S, A)`` and knownness ``K (S, A)`` tables of a frozen module, queried
    with float64 observations (the module answers in their dtype) for the tabular side."""
    eye = torch.eye(n_states, dtype=torch.float64)
    obs = eye.repeat_interleave(n_actions, dim=0)
    acts = torch.arange(n_actions).repeat(n_states)
    B = nov.bonus(obs, acts).reshape(n_states, n_actions)
    K = nov.knownness_all(eye)
    return B.numpy(), K.numpy()


# --------------------------------------------------------------------------------------------
# The tabular side
# --------------------------------------------------------------------------------------------


def doie_fixed_point(
    P: np.ndarray, R: np.ndarray, knownness: np.ndarray, gamma: float, v_max: float,
    *, tol: float = 1e-10, max_iter: int = 100_000,
) -> tuple[np.ndarray, int, float]:  # fmt: skip
    r"""The fixed point of DOIE's tabular backup (thesis Eq. 5.1-5.2 in expectation).

    .. math:: Q(s, a) = \hat R(s, a) + \gamma \sum_{s'} \hat P(s, a, s')
              \max_{a'} Q^+(s', a'), \qquad Q^+ = K Q + (1 - K) V_{MAX}

    :func:`tabular.backups.optimistic_value_iteration` has no such method, so this iterates
    ``u = max_a Q+`` with :func:`tabular.iteration.fixed_point_iteration` (the same certified
    stopping rule): the operator ``u -> q_plus(empirical_expectation(R, P, u, gamma), K,
    V_MAX)`` is a sup-norm ``gamma``-contraction (``0 <= K <= 1``). Then ``Q = R + gamma P u``.

    Parameters
    ----------
    P : (S, A, S) ndarray
    R : (S, A) ndarray
    knownness : (S, A) ndarray in [0, 1]
    gamma : float in [0, 1)
    v_max : float
        :math:`Q_{MAX} = V_{MAX}`.

    Returns
    -------
    q : (S, A) ndarray
    iterations : int
    error_bound : float
        The certified bound on ``||u - u*||``, ``<= tol``.
    """
    from tabular import rules
    from tabular.iteration import fixed_point_iteration

    def operator(u: np.ndarray) -> np.ndarray:
        return rules.q_plus(rules.empirical_expectation(R, P, u, gamma), knownness, v_max)

    u, _, k, _, bound = fixed_point_iteration(
        operator, np.zeros(R.shape[0]), gamma, tol, max_iter, "doie_fixed_point"
    )
    return rules.empirical_expectation(R, P, u, gamma), k, bound


def tabular_fixed_point(
    rule: str, data: Dataset, bonus: np.ndarray, knownness: np.ndarray, gamma: float,
    kappa: float, v_max: float,
) -> tuple[np.ndarray, int, float]:  # fmt: skip
    """``(Q (S, A), iterations, error_bound)``: the fixed point of ``rule``'s tabular backup on
    the empirical model of ``data`` (the module docstring's table)."""
    from tabular import rules
    from tabular.backups import optimistic_value_iteration
    from tabular.empirical import EmpiricalModel

    model = EmpiricalModel.from_transitions(data.n_states, data.n_actions, data.s, data.a,
                                            data.r, data.s_next)  # fmt: skip
    if rule == "doie":
        return doie_fixed_point(model.p_hat(), model.r_hat(), knownness, gamma, v_max)
    if rule == "plain":
        res = optimistic_value_iteration(model, gamma, method="empirical")
    elif rule == "bbe":
        res = optimistic_value_iteration(model, gamma, method="mbie-eb", bonus=kappa * bonus)
    elif rule == "vmi":
        w = rules.vmi_weight(kappa, bonus, gamma, v_max)
        res = optimistic_value_iteration(model, gamma, method="vmi", weight=w, v_max=v_max)
    else:
        raise ValueError(f"rule = {rule!r} is not one of {list(RULE_ORDER)}")
    return res.q, res.iterations, res.error_bound


# --------------------------------------------------------------------------------------------
# The deep side: fitted Q iteration with deep.targets.target
# --------------------------------------------------------------------------------------------


class ScaledQ(nn.Module):
    """``scale * body(x)``: a Q-network whose body learns values in units of ``scale``."""

    def __init__(self, body: nn.Module, scale: float) -> None:
        super().__init__()
        self.body = body
        self.scale = float(scale)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.scale * self.body(x)


def fitted_q_iteration(
    config: dict[str, Any], data: Dataset, nov: Any, q_tab: np.ndarray, v_max: float,
) -> dict[str, Any]:  # fmt: skip
    """Run FQI (module docstring) on ``data``; returns the network's final ``Q (S, A)`` and,
    after every round, ``||Q_net - q_tab||_inf / V_MAX`` and the regression error
    ``max_(s, a) |Q_net(s, a) - mean target(s, a)| / V_MAX`` of that round."""
    from deep import targets
    from deep.nets import q_network

    S, A = data.n_states, data.n_actions
    rule, gamma, kappa = config["rule"], float(config["gamma"]), float(config["kappa"])
    eye = torch.eye(S)
    obs, next_obs = eye[torch.as_tensor(data.s)], eye[torch.as_tensor(data.s_next)]
    actions = torch.as_tensor(data.a)
    rewards = torch.as_tensor(data.r, dtype=torch.float32)
    terminated = torch.zeros_like(rewards)
    bonus = nov.bonus(obs, actions) if rule in SCALED_RULES else None
    knownness_next = nov.knownness_all(next_obs) if rule == "doie" else None
    pair = torch.as_tensor(data.s * A + data.a)
    n_pair = torch.as_tensor(data.n.ravel(), dtype=torch.float64)

    _, net_seed = _seeds(config["seed"])
    torch.manual_seed(net_seed)
    q = ScaledQ(q_network((S,), A, tuple(config["hidden"])), v_max)
    q_target = copy.deepcopy(q)
    opt = torch.optim.Adam(q.parameters(), lr=float(config["lr"]), fused=True)
    sup_curve: list[float] = []
    regression: list[float] = []
    for _ in range(int(config["iterations"])):
        q_target.load_state_dict(q.state_dict())
        with torch.no_grad():
            y = targets.target(rule, rewards, terminated, q_target(next_obs), gamma,
                               bonus=bonus, knownness_next=knownness_next, scale=kappa,
                               v_max=v_max)  # fmt: skip
        for _ in range(int(config["steps"])):
            q_sa = q(obs).gather(1, actions.unsqueeze(1)).squeeze(1)
            loss = ((q_sa - y) ** 2).mean()
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
        with torch.no_grad():
            table = q(eye).double()
            y_mean = torch.zeros(S * A, dtype=torch.float64).index_add_(0, pair, y.double())
            y_mean = (y_mean / n_pair).reshape(S, A)
        q_np = table.numpy()
        if not np.all(np.isfinite(q_np)):
            raise FloatingPointError(f"fitted Q iteration of {config['id']}: non-finite Q")
        sup_curve.append(float(np.max(np.abs(q_np - q_tab))) / v_max)
        regression.append(float((table - y_mean).abs().max()) / v_max)
    return {"q": q_np, "sup_curve": sup_curve, "regression": regression}


# --------------------------------------------------------------------------------------------
# The experiment: configs, run, summarize, rows
# --------------------------------------------------------------------------------------------


def _setting(c: dict[str, Any]) -> str:
    """The rule's own parameter of a configuration: ``"kappa=0.1"``, ``"M=2"`` or ``""``."""
    if c["rule"] in SCALED_RULES:
        return f"kappa={c['kappa']:g}"
    if c["rule"] == "doie":
        return f"M={c['m']:g}"
    return ""


def configs(profile: str, seeds: int) -> list[dict[str, Any]]:
    """Every run: each environment and seed, ``plain`` once, ``bbe`` and ``vmi`` at every bonus
    scale of the profile, ``doie`` at every knownness exponent ``M`` (key ``"m"``, only in
    DOIE's configurations)."""
    if profile not in PROFILES:
        raise ValueError(f"profile = {profile!r} is not one of {sorted(PROFILES)}")
    p = PROFILES[profile]
    out = []
    for env, env_kwargs in p["envs"]:
        for seed in range(seeds):
            for rule in RULE_ORDER:
                if rule in SCALED_RULES:
                    own = [(f"-kappa{k:g}", {"kappa": float(k)}) for k in p["kappas"]]
                elif rule == "doie":
                    own = [(f"-m{m:g}", {"kappa": 0.0, "m": float(m)}) for m in p["ms"]]
                else:
                    own = [("", {"kappa": 0.0})]
                for tag, extra in own:
                    out.append({
                        "id": f"{env}-{rule}{tag}-seed{seed}", "env": env,
                        "env_kwargs": dict(env_kwargs), "rule": rule, **extra, "seed": seed,
                        **copy.deepcopy(_COMMON),
                    })  # fmt: skip
    return out


def run(config: dict[str, Any]) -> dict[str, Any]:
    """One run: the dataset, the tabular fixed point of the rule, FQI, and their distance."""
    from deep.dqn import torch_worker_settings

    with torch_worker_settings():
        data = collect(config)
        gamma = float(config["gamma"])
        v_max = 1.0 / (1.0 - gamma)  # r_max / (1 - gamma) with rewards in units of r_max
        # the knownness exponent matters to DOIE only (the other rules read the bonus)
        nov = _novelty(data, float(config["m"]) if config["rule"] == "doie" else 2.0)
        B, K = _tables(nov, data.n_states, data.n_actions)
        q_tab, tab_iters, tab_bound = tabular_fixed_point(
            config["rule"], data, B, K, gamma, float(config["kappa"]), v_max
        )
        fit = fitted_q_iteration(config, data, nov, q_tab, v_max)
    q_net = fit["q"]
    return {
        "config": config,
        "n_states": data.n_states,
        "n_actions": data.n_actions,
        "n_samples": int(len(data.s)),
        "r_max": data.r_max,
        "v_max": v_max,
        "counts": data.n.tolist(),
        "bonus_max": float(B.max()),
        "q_tabular": q_tab.tolist(),
        "q_network": q_net.tolist(),
        "tabular_iterations": int(tab_iters),
        "tabular_error_bound": float(tab_bound),
        "sup_over_v_max": fit["sup_curve"][-1],
        "sup_over_v_max_curve": fit["sup_curve"],
        "regression_error_curve": fit["regression"],
        "max_q_tabular_over_v_max": float(q_tab.max()) / v_max,
        "max_q_network_over_v_max": float(q_net.max()) / v_max,
    }


def _max_of_means(*settings: np.ndarray) -> float:
    """The largest of the settings' mean final sup / V_MAX (:data:`CONVERGENCE`'s statistic)."""
    return float(max(np.mean(x) for x in settings))


def _max_by(records: list[dict[str, Any]], key: str) -> tuple[float, str]:
    worst = max(records, key=lambda r: r[key])
    return float(worst[key]), worst["config"]["id"]


def _dataset_key(c: dict[str, Any]) -> str:
    """Runs with the same key share a dataset (and so an empirical model)."""
    keys = ("env", "env_kwargs", "seed", "n_max", "gamma")
    return json.dumps({k: c[k] for k in keys}, sort_keys=True)


def _separation(records: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per run id: the distance (/ V_MAX) from its tabular fixed point to the nearest one of
    another rule or scale on the same dataset, and whether its network is nearer its own
    fixed point than to every other one (``None`` when the dataset has a single run)."""
    groups: dict[str, list[dict[str, Any]]] = {}
    for r in records:
        groups.setdefault(_dataset_key(r["config"]), []).append(r)
    out = {}
    for group in groups.values():
        tabs = [np.asarray(r["q_tabular"]) for r in group]
        for i, r in enumerate(group):
            if len(group) == 1:
                out[r["config"]["id"]] = {"separation": None, "identified": None}
                continue
            v_max, q_net = r["v_max"], np.asarray(r["q_network"])
            d_tab = [float(np.max(np.abs(tabs[i] - t))) / v_max for t in tabs]
            d_net = [float(np.max(np.abs(q_net - t))) / v_max for t in tabs]
            others = [d for j, d in enumerate(d_tab) if j != i]
            nearest_other = min(d for j, d in enumerate(d_net) if j != i)
            out[r["config"]["id"]] = {"separation": min(others),
                                      "identified": bool(d_net[i] < nearest_other)}  # fmt: skip
    return out


def summarize(records: list[dict[str, Any]], profile: str) -> dict[str, Any]:
    """Per rule: the largest final sup-norm / V_MAX over its runs (one verdict each); then the
    V_MAX bound of Sec. 6.2.2 from the largest values of each rule and bonus scale."""
    measured: dict[str, Any] = {"criterion": CRITERION, "per_rule": {}, "max_q_over_v_max": {}}
    verdicts = []
    sep = _separation(records)
    for rule in RULE_ORDER:
        rs = [r for r in records if r["config"]["rule"] == rule]
        if not rs:
            continue
        sups = [r["sup_over_v_max"] for r in rs]
        worst, worst_id = _max_by(rs, "sup_over_v_max")
        by_setting: dict[str, float] = {}
        for r in rs:
            c = r["config"]
            key = f"{c['env']} {_setting(c)}".strip()
            by_setting[key] = max(by_setting.get(key, -math.inf), r["sup_over_v_max"])
        numbers = {
            "runs": len(rs),
            "max_sup_over_v_max": worst,
            "worst_run": worst_id,
            "median_sup_over_v_max": float(np.median(sups)),
            "max_sup_over_v_max_by_setting": by_setting,
            "max_final_regression_error": max(r["regression_error_curve"][-1] for r in rs),
        }
        seps = [sep[r["config"]["id"]] for r in rs if sep[r["config"]["id"]]["separation"]
                is not None]  # fmt: skip
        if seps:
            numbers["min_separation_over_v_max"] = min(x["separation"] for x in seps)
            numbers["identified"] = f"{sum(x['identified'] for x in seps)}/{len(seps)}"
        settings: dict[str, list[float]] = {}
        for r in rs:
            c = r["config"]
            settings.setdefault(f"{c['env']} {_setting(c)}".strip(), []).append(
                r["sup_over_v_max"])
        names = sorted(settings)
        result = CONVERGENCE.evaluate([np.asarray(settings[k]) for k in names],
                                      _max_of_means)  # fmt: skip
        numbers["mean_sup_over_v_max_by_setting"] = {k: float(np.mean(settings[k]))
                                                     for k in names}  # fmt: skip
        measured["per_rule"][rule] = numbers
        verdicts.append(Verdict.from_test(
            claim=f"FQI with the {rule!r} deep target converges to the fixed point of the "
                  f"same rule's tabular backup on the empirical model",
            reference=_REFERENCES[rule], result=result, numbers=numbers,
        ).to_dict())  # fmt: skip

    bound: dict[str, dict[str, dict[str, float]]] = {}
    for r in records:
        c = r["config"]
        key = _setting(c) or "-"
        cell = bound.setdefault(c["rule"], {}).setdefault(
            key, {"tabular": -math.inf, "network": -math.inf}
        )
        cell["tabular"] = max(cell["tabular"], r["max_q_tabular_over_v_max"])
        cell["network"] = max(cell["network"], r["max_q_network_over_v_max"])
    measured["max_q_over_v_max"] = bound
    bounded = [v for rule in ("vmi", "doie") for v in bound.get(rule, {}).values()]
    bbe = [r for r in records if r["config"]["rule"] == "bbe"]
    if bounded and bbe:
        kappa_big = max(r["config"]["kappa"] for r in bbe)
        bbe_big = max(r["max_q_tabular_over_v_max"] for r in bbe
                      if r["config"]["kappa"] == kappa_big)  # fmt: skip
        tab_max = max(v["tabular"] for v in bounded)
        net_max = max(v["network"] for v in bounded)
        numbers = {
            "vmi_doie_max_q_tabular_over_v_max": tab_max,
            "vmi_doie_max_q_network_over_v_max": net_max,
            "bbe_largest_kappa": kappa_big,
            "bbe_max_q_tabular_over_v_max_at_largest_kappa": bbe_big,
            "bbe_max_q_network_over_v_max_at_largest_kappa": max(
                r["max_q_network_over_v_max"] for r in bbe if r["config"]["kappa"] == kappa_big
            ),
            # BBE's values are at most (r_max + kappa max B) / (1 - gamma), in V_MAX units:
            "bbe_ceiling_1_plus_kappa_max_bonus_at_largest_kappa": max(
                1.0 + kappa_big * r["bonus_max"] for r in bbe if r["config"]["kappa"] == kappa_big
            ),
        }
        measured["bound"] = numbers
        verdicts.append(Verdict(
            claim="VMI's and DOIE's values stay at most V_MAX (BBE's exceed it at a large "
                  "bonus scale: reported, arithmetic)",
            reference="thesis Sec. 6.2.2 (after Eq. 6.5); Eq. 5.1",
            criterion=f"in every run (a bound: the worst case, no interval): tabular VMI/DOIE "
                      f"max Q / V_MAX <= 1 + {BOUND_TOL:g} and the network's <= 1 + "
                      f"{CRITERION}; fails if one run of either rule is above",
            passed=bool(tab_max <= 1.0 + BOUND_TOL and net_max <= 1.0 + CRITERION),
            numbers=numbers,
        ).to_dict())  # fmt: skip
    return {"measured": measured, "verdicts": verdicts}


_REFERENCES = {
    "plain": "thesis Eq. 2.5; Sec. 6.1.1 (the empirical MDP)",
    "bbe": "thesis Eq. 2.7, Sec. 6.2.2; Sec. 6.1.2 (MBIE-EB, bonus kappa * B)",
    "vmi": "thesis Eq. 6.4-6.5 (Sec. 6.2.1-6.2.2)",
    "doie": "thesis Eq. 5.1-5.2",
}


def rows(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per run: the setting, the final distance and the largest values."""
    out = []
    for r in records:
        c = r["config"]
        out.append({
            "id": c["id"], "env": c["env"], "rule": c["rule"], "kappa": c["kappa"],
            "seed": c["seed"], "n_samples": r["n_samples"], "v_max": r["v_max"],
            "sup_over_v_max": r["sup_over_v_max"],
            "final_regression_error": r["regression_error_curve"][-1],
            "max_q_tabular_over_v_max": r["max_q_tabular_over_v_max"],
            "max_q_network_over_v_max": r["max_q_network_over_v_max"],
            "passed": r["sup_over_v_max"] <= CRITERION,
        })  # fmt: skip
    return out


EXPERIMENT = register(Experiment(
    name="fitted-q",
    title="Fitted Q iteration with the deep targets reaches the tabular optimistic fixed points",
    claim="The deep targets (plain, BBE, VMI, DOIE) implement the tabular rules: fitted Q "
          "iteration with a rule's target on a fixed one-hot dataset with frozen exact counts "
          "converges to the fixed point of the same rule's tabular backup on the empirical "
          "model; VMI's and DOIE's values stay at most V_MAX, BBE's may exceed it at a large "
          "bonus scale (Sec. 6.2.2).",
    criterion=f"per rule: the 95% interval of the largest setting mean (over {SEEDS_FULL} "
              f"seeds) of final ||Q_net - Q_tab||_inf / V_MAX below {CRITERION}; bound: in "
              "every run, tabular VMI/DOIE max Q <= V_MAX and the network's within the "
              "criterion (BBE's values above V_MAX at the largest kappa are reported)",
    fairness="The network regresses on exactly the targets whose per-pair mean is the tabular "
             "backup (squared loss, full batch, every pair in the data), so the remaining gap "
             "is optimisation error, the finite number of FQI rounds and float32. 5% of V_MAX "
             "is not always finer than the gap between rules (BBE moves the fixed point by up "
             "to kappa max(B) / r_max in V_MAX units, small at kappa = 0.1), so the summary "
             "also reports that gap (min_separation_over_v_max) and whether each network is "
             "nearest its own rule's fixed point (identified). The training budget is the same "
             "for every rule and was fixed on pilot runs.",
    configs=configs,
    run=run,
    summarize=summarize,
    rows=rows,
    default_seeds={"quick": 1, "full": SEEDS_FULL},
))  # fmt: skip
