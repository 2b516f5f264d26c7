r"""DQN with a pluggable target rule and novelty module (thesis chapters 2.3, 3, 5, 6).

The loop reads like the algorithm (Mnih et al. 2015; CleanRL's ``dqn.py`` as a library): act
epsilon-greedily in the online network's values (DOIE: in :math:`Q^+`, Eq. 5.3), store the
transition, let the novelty module see the visited pair, and every ``train_every`` steps
regress ``Q(s, a)`` on the target of :func:`deep.targets.target` for a sampled batch, whose
bonuses and knownness are computed *now*, from the module's current state (never stored at
insertion: stale bonuses are a known pitfall); every ``novelty_every`` steps the module trains
(CFN, RND); every ``target_every`` steps the target network copies the online one. Adam, gradient
clipping by global norm, Huber loss, optional double DQN and prioritized replay.

A run is a pure function of its :class:`DQNConfig` (seed included): separate generators for the
environment, the exploration, the learner (network initialisation, ``torch.manual_seed``) and
the replay, and one torch thread (set by :func:`deep.run.run`), so the same configuration gives
the same record, bit for bit.
"""

from __future__ import annotations

import contextlib
import copy
import math
import time
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
import torch
from torch import nn

from tabular import rules

from . import targets
from .nets import q_network
from .replay import Replay

__all__ = ["DQNConfig", "DQNRecord", "NOVELTIES", "NOVELTY_DEFAULTS", "train", "check_config",
           "novelty_options"]

#: Novelty modules by name (:mod:`deep.novelty`); ``None`` for no module.
NOVELTIES = ("cfn", "rnd", "counts", "exact-counts", "knownness")
#: Novelty modules that provide a knownness in [0, 1] (what DOIE needs).
KNOWNNESS_MODULES = ("counts", "exact-counts", "knownness")


@dataclass(frozen=True)
class DQNConfig:
    """Everything a run depends on (the record stores it).

    Attributes
    ----------
    env : str
        A name of :data:`deep.envs.ENVIRONMENTS`; ``env_kwargs`` its constructor's arguments.
    rule : {"plain", "bbe", "vmi", "doie"}
        The target rule (:mod:`deep.targets`).
    novelty : str, optional
        A name of :data:`NOVELTIES` (required by "bbe", "vmi" and "doie"); ``novelty_kwargs``
        its constructor's arguments.
    kappa : float
        The bonus scale ``kappa >= 0`` (Sec. 6.2.2; VMI's ``lambda = kappa / (gamma V_MAX)``).
    clip : bool
        Clip targets at ``V_MAX`` (chapter 6, footnote 3).
    v_max : float, optional
        :math:`V_{MAX}` (= DOIE's :math:`Q_{MAX}`); default ``env.v_max(gamma)`` when the
        environment defines it, else ``r_max / (1 - gamma)``.
    """

    env: str = "visual-gridworld"
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    rule: str = "plain"
    novelty: str | None = None
    novelty_kwargs: dict[str, Any] = field(default_factory=dict)
    kappa: float = 0.0
    clip: bool = False
    steps: int = 10_000
    gamma: float = 0.99
    v_max: float | None = None
    batch_size: int = 64
    hidden: tuple[int, ...] = (256, 256)
    conv: bool = False
    lr: float = 1.25e-4
    adam_eps: float = 1.5e-4
    buffer_size: int = 100_000
    learning_starts: int = 1_000
    train_every: int = 4
    novelty_every: int = 4
    target_every: int = 500
    double: bool = True
    grad_clip: float = 10.0
    eps_start: float = 1.0
    eps_end: float = 0.05
    eps_decay: int = 5_000
    prioritized: bool = False
    loss: str = "huber"
    seed: int = 0

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["hidden"] = list(self.hidden)
        return d


def _fail(name: str, value: object, rule: str) -> None:
    raise ValueError(f"{name} = {value!r} {rule}")


def check_config(c: DQNConfig) -> DQNConfig:
    """Validate a configuration; ``ValueError`` naming the argument and the value."""
    from .envs import ENVIRONMENTS

    if c.env not in ENVIRONMENTS:
        _fail("env", c.env, f"is not one of {sorted(ENVIRONMENTS)}")
    if c.rule not in targets.RULES:
        _fail("rule", c.rule, f"is not one of {list(targets.RULES)}")
    if c.novelty is not None and c.novelty not in NOVELTIES:
        _fail("novelty", c.novelty, f"is not one of {list(NOVELTIES)}")
    if c.rule in ("bbe", "vmi", "doie") and c.novelty is None:
        _fail("novelty", c.novelty, f"must name a novelty module for rule={c.rule!r}")
    if c.rule == "doie" and c.novelty not in KNOWNNESS_MODULES:
        _fail("novelty", c.novelty, f"must provide knownness for rule='doie': one of "
              f"{list(KNOWNNESS_MODULES)}")  # fmt: skip
    for name in ("steps", "batch_size", "buffer_size", "train_every", "novelty_every",
                 "target_every", "eps_decay"):  # fmt: skip
        x = getattr(c, name)
        if isinstance(x, bool) or not isinstance(x, int) or x < 1:
            _fail(name, x, "must be a positive integer")
    if isinstance(c.learning_starts, bool) or not isinstance(c.learning_starts, int) or (
        c.learning_starts < 0
    ):
        _fail("learning_starts", c.learning_starts, "must be an integer >= 0")
    if not c.hidden or any(isinstance(h, bool) or not isinstance(h, int) or h < 1
                           for h in c.hidden):  # fmt: skip
        _fail("hidden", c.hidden, "must be a non-empty tuple of positive integers")
    for name, lo, hi, lo_open, hi_open in (
        ("gamma", 0.0, 1.0, False, True), ("kappa", 0.0, math.inf, False, True),
        ("lr", 0.0, math.inf, True, True), ("adam_eps", 0.0, math.inf, True, True),
        ("grad_clip", 0.0, math.inf, True, True), ("eps_start", 0.0, 1.0, False, False),
        ("eps_end", 0.0, 1.0, False, False),
    ):  # fmt: skip
        x = getattr(c, name)
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            _fail(name, x, "must be a finite number")
        if (x <= lo if lo_open else x < lo) or (x >= hi if hi_open else x > hi):
            left, right = "(" if lo_open else "[", ")" if hi_open else "]"
            _fail(name, x, f"is outside {left}{lo}, {hi}{right}")
    if c.rule in ("vmi",) and c.gamma == 0.0:
        _fail("gamma", c.gamma, "must be > 0 for rule='vmi' (lambda = kappa / (gamma V_MAX))")
    if c.v_max is not None and (isinstance(c.v_max, bool) or not isinstance(c.v_max, (int, float))
                                or not math.isfinite(c.v_max) or c.v_max <= 0):  # fmt: skip
        _fail("v_max", c.v_max, "must be a finite number > 0")
    if c.loss not in ("huber", "mse"):
        _fail("loss", c.loss, "is not one of ['huber', 'mse']")
    if not isinstance(c.seed, int) or isinstance(c.seed, bool) or c.seed < 0:
        _fail("seed", c.seed, "must be an integer >= 0")
    return c


@dataclass(frozen=True, eq=False)
class DQNRecord:
    """What a run measured (JSON-ready through :meth:`to_dict`); timings are kept apart.

    Attributes
    ----------
    config : dict
    episode_returns, episode_lengths : list
        Per finished episode (terminated or truncated).
    episode_end_steps : list of int
        The step count at which each episode ended.
    losses : list of float
        Mean TD loss per block of ``train_every * 25`` steps of training.
    max_q_over_v_max : float
        The largest ``max_a Q(s, a) / V_MAX`` over every sampled batch.
    bonus_mean, bonus_max : float
        Of the novelty ``B(s, a)`` of sampled batches (0 without a module).
    v_max : float
    """

    config: dict[str, Any]
    episode_returns: list[float]
    episode_lengths: list[int]
    episode_end_steps: list[int]
    losses: list[float]
    max_q_over_v_max: float
    bonus_mean: float
    bonus_max: float
    v_max: float

    def to_dict(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def _v_max(env: Any, gamma: float, given: float | None) -> float:
    if given is not None:
        return float(given)
    fn = getattr(env, "v_max", None)
    if callable(fn):
        return float(fn(gamma))
    r_max = float(getattr(env, "r_max", 1.0))
    return r_max / (1.0 - gamma)


#: Defaults of the novelty modules whose constructors need a length scale (overridden by
#: ``novelty_kwargs``): counts over hypercubes of side ``d0 = 0.1`` of the range-normalised
#: observation (OPIQ's discretisation, appendix C.4.5) and DOIE's knownness with ``d0 = 0.1``
#: and a cover radius ``eps = 0.02`` (a tenth and a fiftieth of the range, as C.4.4's
#: normalised inputs have it); ranges from the observation space when it is bounded, else
#: appendix C.2's adaptive scaling.
NOVELTY_DEFAULTS: dict[str, dict[str, Any]] = {
    "counts": {"d0": 0.1},
    "knownness": {"d0": 0.1, "eps": 0.02},
}


def novelty_options(name: str, space: Any, given: dict[str, Any]) -> dict[str, Any]:
    """The constructor options of novelty module ``name`` for observation space ``space``:
    :data:`NOVELTY_DEFAULTS` with the space's bounds (``low``, ``high``, when finite and not
    constant) or ``adaptive=True``, then ``given`` on top."""
    opts = dict(NOVELTY_DEFAULTS.get(name, {}))
    if name in NOVELTY_DEFAULTS and not any(k in given for k in ("low", "high", "adaptive")):
        low = np.asarray(getattr(space, "low", np.nan), dtype=np.float64).reshape(-1)
        high = np.asarray(getattr(space, "high", np.nan), dtype=np.float64).reshape(-1)
        if np.all(np.isfinite(low)) and np.all(np.isfinite(high)) and np.all(high > low):
            opts["low"], opts["high"] = low.tolist(), high.tolist()
        else:
            opts["adaptive"] = True
    opts.update(given)
    return opts


def _obs_tensor(x: np.ndarray) -> torch.Tensor:
    return torch.as_tensor(np.asarray(x, dtype=np.float32))


def _check_finite(obs: np.ndarray, reward: float, step: int) -> None:
    if not np.isfinite(reward):
        raise ValueError(f"reward = {reward!r} at step {step} is not finite")
    if not np.all(np.isfinite(obs)):
        raise ValueError(f"observation at step {step} is not finite")


class _Timer:
    """Wall time spent in the networks: every forward pass (acting, targets, bonuses and
    knownness), backward pass and optimizer step; the rest of the loop is its own overhead."""

    def __init__(self) -> None:
        self.seconds = 0.0

    def __enter__(self) -> None:
        self._t0 = time.perf_counter()

    def __exit__(self, *exc: object) -> None:
        self.seconds += time.perf_counter() - self._t0


@contextlib.contextmanager
def torch_worker_settings() -> Iterator[None]:
    """One torch thread for the duration of a run (runs are swept one per core, and a run's
    numbers then do not depend on the machine's thread count); the caller's count is restored
    afterwards."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(threads)


def train(
    config: DQNConfig,
    *,
    progress: Any = None,
    timings: dict[str, float] | None = None,
) -> DQNRecord:
    """Run one configuration; returns its :class:`DQNRecord`.

    ``progress`` (a callable ``f(steps_done)``) is called every 1,000 steps; ``timings``, if
    given, receives ``total`` seconds and ``networks`` seconds (spent in :class:`_Timer`'s
    blocks: the networks' forward, backward and optimizer steps, and the novelty module's
    queries), kept out of the record so that records are identical across runs.
    """
    c = check_config(config)
    with torch_worker_settings():
        return _train(c, progress, timings)


def _train(c: DQNConfig, progress: Any, timings: dict[str, float] | None) -> DQNRecord:
    from .envs import make_env
    from .novelty import make_novelty

    env_ss, explore_ss, learner_ss, replay_ss, novelty_ss = np.random.SeedSequence(c.seed).spawn(5)
    env = make_env(c.env, **c.env_kwargs)
    obs, _ = env.reset(seed=int(env_ss.generate_state(1)[0]))
    obs_shape = tuple(np.asarray(obs).shape)
    n_actions = int(env.action_space.n)
    v_max = _v_max(env, c.gamma, c.v_max)
    explore = np.random.default_rng(explore_ss)
    torch.manual_seed(int(learner_ss.generate_state(1)[0]))
    q = q_network(obs_shape, n_actions, c.hidden, conv=c.conv)
    q_target = copy.deepcopy(q)
    opt = torch.optim.Adam(q.parameters(), lr=c.lr, eps=c.adam_eps, fused=True)
    replay = Replay(c.buffer_size, obs_shape, seed=replay_ss, prioritized=c.prioritized)
    novelty = None
    if c.novelty is not None:
        options = novelty_options(c.novelty, env.observation_space, c.novelty_kwargs)
        novelty = make_novelty(c.novelty, obs_shape, n_actions,
                               seed=int(novelty_ss.generate_state(1)[0]), **options)
    loss_fn = nn.SmoothL1Loss(reduction="none") if c.loss == "huber" else nn.MSELoss(
        reduction="none"
    )
    timer = _Timer()
    t_start = time.perf_counter()

    returns: list[float] = []
    lengths: list[int] = []
    ends: list[int] = []
    losses: list[float] = []
    loss_block: list[float] = []
    max_q = -math.inf
    bonus_sum, bonus_n, bonus_max = 0.0, 0, 0.0
    ep_return, ep_len = 0.0, 0
    obs_t = _obs_tensor(obs)

    for step in range(1, c.steps + 1):
        frac = min(1.0, (step - 1) / c.eps_decay)
        eps = c.eps_start + frac * (c.eps_end - c.eps_start)
        if explore.random() < eps:
            action = int(explore.integers(n_actions))
        else:
            with timer, torch.no_grad():
                qs = q(obs_t.unsqueeze(0))
                if c.rule == "doie":
                    kappa = novelty.knownness_all_trusted(obs_t.unsqueeze(0))
                    action = int(rules.doie_action(qs, kappa, v_max)[0])  # Eq. 5.3
                else:
                    action = int(qs.argmax(dim=1)[0])
        next_obs, reward, terminated, truncated, _ = env.step(action)
        reward = float(reward)
        _check_finite(next_obs, reward, step)
        replay.add(obs, action, reward, next_obs, bool(terminated), bool(truncated))
        if novelty is not None:
            novelty.observe_trusted(obs_t.unsqueeze(0), torch.tensor([action]))
        ep_return += reward
        ep_len += 1
        if terminated or truncated:
            returns.append(ep_return)
            lengths.append(ep_len)
            ends.append(step)
            ep_return, ep_len = 0.0, 0
            obs, _ = env.reset()
        else:
            obs = next_obs
        obs_t = _obs_tensor(obs)

        if step > c.learning_starts:
            if step % c.train_every == 0:
                batch = replay.sample(c.batch_size)
                bonus = knownness_next = None
                if novelty is not None and c.rule in ("bbe", "vmi"):
                    with timer:
                        bonus = novelty.bonus_trusted(batch.obs, batch.actions)  # recomputed now
                    bonus_sum += float(bonus.sum())
                    bonus_n += bonus.numel()
                    bonus_max = max(bonus_max, float(bonus.max()))
                if c.rule == "doie":
                    with timer:
                        knownness_next = novelty.knownness_all_trusted(batch.next_obs)
                with timer:
                    with torch.no_grad():
                        q_next_t = q_target(batch.next_obs)
                        q_next_o = q(batch.next_obs) if c.double else None
                    y = targets.target(
                        c.rule, batch.rewards, batch.terminated, q_next_t, c.gamma,
                        q_next_online=q_next_o, bonus=bonus, knownness_next=knownness_next,
                        scale=c.kappa, v_max=v_max, clip=c.clip,
                    )  # fmt: skip
                    q_all = q(batch.obs)
                    q_sa = q_all.gather(1, batch.actions.unsqueeze(1)).squeeze(1)
                    per = loss_fn(q_sa, y)
                    loss = (per * batch.weights).mean()
                    opt.zero_grad(set_to_none=True)
                    loss.backward()
                    nn.utils.clip_grad_norm_(q.parameters(), c.grad_clip)
                    opt.step()
                max_q = max(max_q, float(q_all.detach().max()) / v_max)
                loss_block.append(float(loss.detach()))
                if len(loss_block) == 25:
                    losses.append(float(np.mean(loss_block)))
                    loss_block = []
                if c.prioritized:
                    replay.update_priorities(batch.indices, (q_sa - y).detach().abs().numpy())
            if novelty is not None and step % c.novelty_every == 0:
                with timer:
                    novelty.update()
            if step % c.target_every == 0:
                q_target.load_state_dict(q.state_dict())
        if progress is not None and step % 1000 == 0:
            progress(step)

    if loss_block:
        losses.append(float(np.mean(loss_block)))
    if timings is not None:
        timings["total"] = time.perf_counter() - t_start
        timings["networks"] = timer.seconds
    return DQNRecord(
        config=c.to_dict(),
        episode_returns=returns,
        episode_lengths=lengths,
        episode_end_steps=ends,
        losses=losses,
        max_q_over_v_max=max_q if math.isfinite(max_q) else 0.0,
        bonus_mean=bonus_sum / bonus_n if bonus_n else 0.0,
        bonus_max=bonus_max,
        v_max=v_max,
    )
