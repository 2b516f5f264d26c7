"""Any registered gymnasium id as a :class:`deep.dqn.DQNConfig` environment, for one run.

:class:`deep.dqn.DQNConfig` names its environment by a key of :data:`deep.envs.ENVIRONMENTS`.
:func:`available` puts a gymnasium id there for the duration of a ``with`` block (the
reference-counted pattern of :mod:`deep.validate.deep_sea`'s own registration), so that
``check_config``, ``train`` and the record see the id itself::

    with available("CartPole-v1"):
        record = train(DQNConfig(env="CartPole-v1", steps=5_000))

What an id may be:

* a name already in :data:`deep.envs.ENVIRONMENTS` (left as it is: :func:`available` is then a
  no-op);
* an id of gymnasium's registry, ``simlemma/...`` included (:mod:`deep.gym_envs`), or
  gymnasium's ``module:id`` form (the module is imported first, as ``gymnasium.make`` does);
* a MiniGrid id (``MiniGrid-...``, ``BabyAI-...``) when the ``minigrid`` package is installed:
  ``minigrid`` is imported (it registers its ids on import) and the environment is seen through
  a flat observation, :func:`flat_minigrid` (the agent's ``7 x 7 x 3`` view as a float32 vector).

The DQN needs a ``Discrete`` action space and a ``Box`` observation space; anything else is
refused with a ``ValueError`` naming the argument and the value.

**V_MAX.** The rules ``vmi`` and ``doie`` and clipped targets use :math:`V_{MAX}` (thesis
Sec. 4.2, Eq. 5.3, 6.4). An environment of this package carries its own bound (its ``v_max``,
read through the wrappers); any other gymnasium environment carries none, so
:func:`check_v_max` refuses those rules there unless ``v_max`` is given. The rules ``plain``
and ``bbe`` without clipping use :math:`V_{MAX}` only to report ``max Q / V_MAX``; there the
record's ``v_max`` is :mod:`deep.dqn`'s default ``1 / (1 - gamma)`` (rewards taken to lie in
``[0, 1]``), a normaliser and not a bound claimed for the environment.
"""

from __future__ import annotations

import contextlib
import functools
import importlib
import re
from collections.abc import Iterator
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

__all__ = [
    "MINIGRID_PREFIXES",
    "RULES_NEEDING_V_MAX",
    "available",
    "is_builtin",
    "make_gym_env",
    "flat_minigrid",
    "knows_v_max",
    "check_v_max",
    "PRESETS",
    "preset",
]

#: Id prefixes of the ``minigrid`` package's environments.
MINIGRID_PREFIXES = ("MiniGrid-", "BabyAI-")
#: Rules whose target or action uses V_MAX (clipping, ``clip=True``, uses it for every rule).
RULES_NEEDING_V_MAX = ("vmi", "doie")

#: Hyperparameters for a short DQN run on an id, in place of :class:`deep.dqn.DQNConfig`'s
#: defaults (tuned for the sparse-reward tasks of the thesis, which do not learn CartPole in
#: 5,000 steps: a last-10-episode mean of 32, 48 and 60 for seeds 0-2). Shaped after CleanRL's
#: ``dqn.py`` CartPole settings (a 120-84 MLP, a replay of 10,000, epsilon decayed over half the
#: run), shortened for a 5,000-step run: learning from step 500, an update every 2 steps at
#: ``lr = 1e-3``, the target copied every 100. Measured with them, 5,000 steps: last-10 mean
#: return 169, 156, 163, 147, 186 for seeds 0-4 and 108, 309, 159, 110, 184 for seeds 5-9 (a
#: uniformly random policy averages 22.7 over 200 episodes).
#: ``eps_decay`` is set by :func:`preset` to half of ``steps``.
PRESETS: dict[str, dict[str, Any]] = {
    env_id: {"lr": 1e-3, "batch_size": 64, "hidden": (120, 84), "buffer_size": 10_000,
             "learning_starts": 500, "train_every": 2, "target_every": 100}
    for env_id in ("CartPole-v0", "CartPole-v1")
}  # fmt: skip


def preset(env: str, steps: int) -> dict[str, Any]:
    """The :data:`PRESETS` of ``env`` for a run of ``steps`` steps (``eps_decay = steps // 2``,
    at least 1); ``{}`` for an id without one."""
    if env not in PRESETS:
        return {}
    return {**PRESETS[env], "eps_decay": max(1, steps // 2)}


_ANSI = re.compile(r"\x1b\[[0-9;]*m")


def is_builtin(env: object) -> bool:
    """Whether ``env`` is a name of :data:`deep.envs.ENVIRONMENTS` that :func:`available` did
    not put there."""
    from .envs import ENVIRONMENTS, is_temporary

    return isinstance(env, str) and env in ENVIRONMENTS and not is_temporary(env)


def _bare_id(env: str, argument: str) -> str:
    """The registry id of ``env`` after the imports it needs (``module:id``, minigrid, ours)."""
    from . import gym_envs

    gym_envs.register_envs()
    module, sep, env_id = env.rpartition(":")
    if sep:
        try:
            importlib.import_module(module)
        except ImportError as exc:
            raise ValueError(
                f"{argument} = {env!r}: module {module!r} cannot be imported ({exc})"
            ) from None
    if env_id.startswith(MINIGRID_PREFIXES) and env_id not in gymnasium.registry:
        try:
            importlib.import_module("minigrid")
        except ImportError:
            raise ValueError(
                f"{argument} = {env!r} is a MiniGrid id and needs the minigrid package: "
                f"pip install -e '.[minigrid]'"
            ) from None
    return env_id


def _check_id(env: str, argument: str) -> str:
    if not isinstance(env, str) or not env:
        raise ValueError(f"{argument} = {env!r} must be a non-empty string")
    env_id = _bare_id(env, argument)
    try:
        gymnasium.spec(env_id)
    except gymnasium.error.Error as exc:
        reason = _ANSI.sub("", str(exc)).strip()
        raise ValueError(
            f"{argument} = {env!r} is neither a name of deep.envs.ENVIRONMENTS nor a "
            f"registered gymnasium id: {reason}"
        ) from None
    return env_id


def flat_minigrid(env: gymnasium.Env) -> gymnasium.Env:
    """A MiniGrid environment seen through its image alone, flattened to float32.

    minigrid's ``ImgObsWrapper`` keeps the ``"image"`` entry of the observation (the agent's
    egocentric ``7 x 7 x 3`` grid of object, colour and state codes; the mission string and
    direction are dropped), gymnasium's ``FlattenObservation`` makes it a vector and
    ``DtypeObservation`` float32: ``Box(0, 255, (147,), float32)``.
    """
    from minigrid.wrappers import ImgObsWrapper

    flat = gymnasium.wrappers.FlattenObservation(ImgObsWrapper(env))
    return gymnasium.wrappers.DtypeObservation(flat, np.float32)


def _check_spaces(env: gymnasium.Env, name: str, argument: str) -> None:
    if not isinstance(env.action_space, spaces.Discrete):
        raise ValueError(
            f"{argument} = {name!r}: the action space {env.action_space} is not Discrete "
            f"(the DQN needs a finite set of actions)"
        )
    if not isinstance(env.observation_space, spaces.Box):
        from .gym_envs import TABULAR_IDS

        hint = {i: f"; its one-hot form is {i[:-3] + 'OneHot-v0'!r}" for i, _ in
                TABULAR_IDS.values()}.get(name.rpartition(":")[2], "")  # fmt: skip
        raise ValueError(
            f"{argument} = {name!r}: the observation space {env.observation_space} is not a Box"
            f" (the Q-network needs an array observation){hint}"
        )


def make_gym_env(env: str, *, argument: str = "env", **kwargs: Any) -> gymnasium.Env:
    """``gymnasium.make(env, **kwargs)``, checked for the DQN (a ``Discrete`` action space, a
    ``Box`` observation space; MiniGrid through :func:`flat_minigrid`).

    When the environment itself knows its bound (this package's environments: ``v_max`` and
    ``r_max`` of ``env.unwrapped``), the returned environment carries them as attributes, which
    is where :mod:`deep.dqn` looks for them (gymnasium's wrappers do not forward attributes).
    """
    env_id = _check_id(env, argument)
    made = gymnasium.make(env_id, **kwargs)
    if env_id.startswith(MINIGRID_PREFIXES):
        made = flat_minigrid(made)
    try:
        _check_spaces(made, env, argument)
    except ValueError:
        made.close()
        raise
    inner = made.unwrapped
    if callable(getattr(inner, "v_max", None)):
        made.v_max = inner.v_max  # type: ignore[attr-defined]
        made.r_max = float(getattr(inner, "r_max", 1.0))  # type: ignore[attr-defined]
    return made


def knows_v_max(env: str, **kwargs: Any) -> bool:
    """Whether environment ``env`` (a name or an id, as :func:`available` takes it) carries its
    own :math:`V_{MAX}`: every name of :data:`deep.envs.ENVIRONMENTS` does (``deep.dqn``'s
    rule), a gymnasium id only when its environment is one of this package's."""
    if is_builtin(env):
        return True
    made = make_gym_env(env, **kwargs)
    try:
        return callable(getattr(made, "v_max", None))
    finally:
        made.close()


def check_v_max(
    env: str, rule: str, clip: bool, v_max: float | None, *, argument: str = "v_max",
    env_kwargs: dict[str, Any] | None = None,
) -> None:  # fmt: skip
    """Refuse a run that needs :math:`V_{MAX}` on an environment that has none.

    ``rule`` in :data:`RULES_NEEDING_V_MAX` or ``clip`` with ``v_max is None`` on an
    environment for which :func:`knows_v_max` is false raises ``ValueError`` naming
    ``argument``; every other combination passes.
    """
    needs = rule in RULES_NEEDING_V_MAX or clip
    if not needs or v_max is not None or knows_v_max(env, **(env_kwargs or {})):
        return
    what = f"rule {rule!r}" if rule in RULES_NEEDING_V_MAX else "clipping at V_MAX"
    raise ValueError(
        f"{argument} = None: {what} needs V_MAX, and {env!r} (a gymnasium environment) "
        f"has no known bound on its values; give {argument}"
    )


@contextlib.contextmanager
def available(
    env: str, *, env_kwargs: dict[str, Any] | None = None, argument: str = "env"
) -> Iterator[str]:
    """Make ``env`` a key of :data:`deep.envs.ENVIRONMENTS` for the ``with`` block; yields it.

    A name already there (one of the package's) is left alone. A gymnasium id is checked
    first (registered, ``Discrete`` actions, ``Box`` observations: it is built once, with
    ``env_kwargs``, and closed), then registered under the id itself as
    ``functools.partial(make_gym_env, env)``. Reference-counted and thread-safe: nested and
    concurrent blocks share one entry, removed when the last one leaves, so the table is as
    before afterwards. Bad ids raise ``ValueError`` naming ``argument`` and the value.
    """
    from .envs import is_temporary, registered

    if is_builtin(env):
        yield env
        return
    if not is_temporary(env):  # an id in use by another block was checked by that block
        make_gym_env(env, argument=argument, **(env_kwargs or {})).close()
    with registered(env, functools.partial(make_gym_env, env), argument=argument):
        yield env
