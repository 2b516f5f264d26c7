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
import inspect
import math
import time
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
import torch
from torch import nn

from tabular import rules
from tabular._options import (
    check_int,
    check_json,
    check_kwargs,
    check_name,
    check_number,
    show,
)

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
    vmi_terminal : {"eq-6.3", "no-optimism"}
        Rule "vmi" at terminal transitions (:data:`deep.targets.VMI_TERMINALS`): Eq. 6.3's
        derivation, ``r + gamma w V_MAX`` (default), or ``r``.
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
    vmi_terminal: str = "eq-6.3"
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
    raise ValueError(f"{name} = {show(value)} {rule}")


#: Integer options and their least value (the largest is :data:`tabular._options.MAX_INT`).
_INT_OPTIONS = {"steps": 1, "batch_size": 1, "buffer_size": 1, "learning_starts": 0,
                "train_every": 1, "novelty_every": 1, "target_every": 1, "eps_decay": 1,
                "seed": 0}  # fmt: skip
#: Real options: (low, high, low end open, high end open).
_REAL_OPTIONS = {
    "gamma": (0.0, 1.0, False, True), "kappa": (0.0, None, False, False),
    "lr": (0.0, None, True, False), "adam_eps": (0.0, None, True, False),
    "grad_clip": (0.0, None, True, False), "eps_start": (0.0, 1.0, False, False),
    "eps_end": (0.0, 1.0, False, False),
}  # fmt: skip
#: Flags: each must be a ``bool`` (``"no"`` or ``0`` is refused, not read as true or false).
_FLAG_OPTIONS = ("clip", "conv", "double", "prioritized")


def _check_env_keys(name: str, constructor: Any, kwargs: dict[str, Any]) -> None:
    """Unknown ``env_kwargs`` keys are refused before anything is built, when the
    environment's constructor names its options (not for those taking ``**params``)."""
    try:
        params = inspect.signature(constructor).parameters.values()
    except (TypeError, ValueError):  # pragma: no cover - a constructor without a signature
        return
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params):
        return
    known = [p.name for p in params if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]
    for key in kwargs:
        if key not in known:
            raise TypeError(f"env_kwargs key {key!r} is not an option of environment {name!r} "
                            f"(options: {', '.join(known)})")  # fmt: skip


def check_config(c: DQNConfig) -> DQNConfig:
    """Validate a configuration at the boundary and return it unchanged.

    Strict about kinds, because the record stores the configuration as JSON and a conversion
    would misread it: every flag (``clip``, ``conv``, ``double``, ``prioritized``) must be a
    ``bool``; integers must be Python ``int`` (not ``bool``, not ``5.0``) in ``[least,
    2**62]``; reals Python ``int`` or ``float``, finite, in their interval (``gamma`` in
    ``[0, 1)``, ``kappa >= 0``, ``lr``, ``adam_eps``, ``grad_clip > 0``, ``eps_start`` and
    ``eps_end`` in ``[0, 1]``, ``v_max`` ``None`` or ``> 0``); names must be strings naming
    what they name; ``hidden`` a non-empty list or tuple of positive integers;
    ``env_kwargs`` and ``novelty_kwargs`` dicts with identifier keys and JSON values,
    ``novelty_kwargs`` empty without a ``novelty`` and otherwise only options of that module,
    each checked by the module's own rules (:func:`deep.novelty.check_options`; checks that
    need the observation shape, such as the lengths of ``low`` and ``high``, run when the
    module is built). ``TypeError`` for a wrong kind, ``ValueError`` for a value outside its
    domain; each message names the option and shows the value.
    """
    from .envs import ENVIRONMENTS
    from .novelty import MODULES, check_options

    if not isinstance(c, DQNConfig):
        raise TypeError(f"config must be a DQNConfig, got {type(c).__name__}")
    check_name(c.env, "env", sorted(ENVIRONMENTS))
    check_name(c.rule, "rule", list(targets.RULES))
    if c.novelty is not None:
        check_name(c.novelty, "novelty", list(NOVELTIES))
    if c.rule in ("bbe", "vmi", "doie") and c.novelty is None:
        _fail("novelty", c.novelty, f"must name a novelty module for rule={c.rule!r}")
    if c.rule == "doie" and c.novelty not in KNOWNNESS_MODULES:
        _fail("novelty", c.novelty, f"must provide knownness for rule='doie': one of "
              f"{list(KNOWNNESS_MODULES)}")  # fmt: skip
    for name, least in _INT_OPTIONS.items():
        x = getattr(c, name)
        if isinstance(x, int) and not isinstance(x, bool) and x < least:
            _fail(name, x, "must be a positive integer" if least else "must be an integer >= 0")
        check_int(x, name, least, numpy=False)
    if not isinstance(c.hidden, (tuple, list)) or not c.hidden:
        _fail("hidden", c.hidden, "must be a non-empty tuple of positive integers")
    for i, h in enumerate(c.hidden):
        check_int(h, f"hidden[{i}]", 1, numpy=False)
    for name, (lo, hi, lo_open, hi_open) in _REAL_OPTIONS.items():
        check_number(getattr(c, name), name, lo, hi, lo_open=lo_open, hi_open=hi_open,
                     numpy=False)  # fmt: skip
    for name in _FLAG_OPTIONS:
        x = getattr(c, name)
        if not isinstance(x, bool):
            raise TypeError(f"{name} must be a bool (True or False), got {show(x)}")
    if c.rule in ("vmi",) and c.gamma == 0.0:
        _fail("gamma", c.gamma, "must be > 0 for rule='vmi' (lambda = kappa / (gamma V_MAX))")
    if c.v_max is not None:
        check_number(c.v_max, "v_max", 0.0, lo_open=True, numpy=False)
    check_name(c.loss, "loss", ["huber", "mse"])
    check_name(c.vmi_terminal, "vmi_terminal", list(targets.VMI_TERMINALS))
    for name in ("env_kwargs", "novelty_kwargs"):
        kw = getattr(c, name)
        if not isinstance(kw, dict):
            raise TypeError(f"{name} must be a dict of keyword arguments, got {show(kw)}")
        check_kwargs(kw, name)
        check_json(kw, name)
    _check_env_keys(c.env, ENVIRONMENTS[c.env], c.env_kwargs)
    if c.novelty is None:
        if c.novelty_kwargs:
            _fail("novelty_kwargs", c.novelty_kwargs, "needs a novelty module (novelty is None)")
    else:
        check_options(MODULES[c.novelty], c.novelty_kwargs, "novelty_kwargs")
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
            novelty.observe_trusted(obs_t.unsqueeze(0), torch.tensor([action])
                                    if novelty.uses_actions else None)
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
                        # recomputed now (the visits' numbers let CFN reuse its frozen
                        # prior's outputs of those states)
                        bonus = novelty.bonus_trusted(batch.obs, batch.actions, batch.ids)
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
                        scale=c.kappa, v_max=v_max, clip=c.clip, vmi_terminal=c.vmi_terminal,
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
