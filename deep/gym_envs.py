"""Every environment of the package in gymnasium's registry, under the namespace ``simlemma``.

After :func:`register_envs` (or on importing this module, which calls it),
``gymnasium.make("simlemma/RiverSwim-v0")`` builds :class:`tabular.envs.RiverSwim`; without
any import of ours, gymnasium's own ``module:id`` form imports this module first::

    import gymnasium
    env = gymnasium.make("deep.gym_envs:simlemma/VisualGridworld-v0", size=6)

Keyword arguments of ``gymnasium.make`` go to the constructor. The ids:

===================================  =============================================  ===========
id                                   builds                                         observation
===================================  =============================================  ===========
``simlemma/RiverSwim-v0``            :class:`tabular.envs.RiverSwim`                ``Discrete``
``simlemma/SixArms-v0``              :class:`tabular.envs.SixArms`                  ``Discrete``
``simlemma/CombinationLock-v0``      :class:`tabular.envs.CombinationLock`          ``Discrete``
``simlemma/GridWorld-v0``            :class:`tabular.envs.GridWorld`                ``Discrete``
``simlemma/VisualGridworld-v0``      :class:`deep.envs.VisualGridworld`             ``Box``
``simlemma/PointMaze-v0``            :class:`deep.envs.PointMaze`                   ``Box``
``simlemma/<Tabular>OneHot-v0``      :class:`deep.envs.OneHot` of the tabular one   ``Box``
===================================  =============================================  ===========

(``deep.envs``'s ``"mountaincar"`` is gymnasium's own ``MountainCar-v0`` and is not registered
again.) The tabular tasks are continuing, as in :mod:`tabular.envs`: they never terminate and
carry no time limit unless one is asked for (``gymnasium.make(..., max_episode_steps=N)``).

Why no entry point: gymnasium 1.0 removed the plugin system that read the ``gymnasium.envs``
entry-point group at import (``load_plugin_envs``; Farama-Foundation/Arcade-Learning-Environment
issue 487), and the installed gymnasium 1.x reads no entry point, so an entry in
``pyproject.toml`` would be dead configuration. The ``module:id`` form above is gymnasium 1.x's
supported way to reach a package's environments without importing it first.

Entry points are strings (``"tabular.envs:RiverSwim"``), so registering imports neither
:mod:`tabular.envs` nor :mod:`deep.envs`; each is imported by the first ``make`` of one of its
environments. Nothing here imports torch.
"""

from __future__ import annotations

import threading
from typing import Any

import gymnasium

__all__ = ["NAMESPACE", "TABULAR_IDS", "DEEP_IDS", "IDS", "register_envs", "one_hot"]

#: gymnasium namespace of every id registered here.
NAMESPACE = "simlemma"

#: ``tabular.envs.ENVIRONMENTS`` name -> (id, entry point).
TABULAR_IDS: dict[str, tuple[str, str]] = {
    "riverswim": (f"{NAMESPACE}/RiverSwim-v0", "tabular.envs:RiverSwim"),
    "sixarms": (f"{NAMESPACE}/SixArms-v0", "tabular.envs:SixArms"),
    "combolock": (f"{NAMESPACE}/CombinationLock-v0", "tabular.envs:CombinationLock"),
    "gridworld": (f"{NAMESPACE}/GridWorld-v0", "tabular.envs:GridWorld"),
}

#: ``deep.envs.ENVIRONMENTS`` name -> (id, entry point, constructor kwargs); every name but
#: ``"mountaincar"`` (gymnasium's ``MountainCar-v0`` itself).
DEEP_IDS: dict[str, tuple[str, str, dict[str, Any]]] = {
    "visual-gridworld": (f"{NAMESPACE}/VisualGridworld-v0", "deep.envs:VisualGridworld", {}),
    "point-maze": (f"{NAMESPACE}/PointMaze-v0", "deep.envs:PointMaze", {}),
    **{
        name: (f"{tab_id[:-3]}OneHot-v0", "deep.gym_envs:one_hot", {"tabular_name": name})
        for name, (tab_id, _) in TABULAR_IDS.items()
    },
}

#: Every id :func:`register_envs` registers, tabular ones first.
IDS: tuple[str, ...] = (
    *(i for i, _ in TABULAR_IDS.values()),
    *(i for i, _, _ in DEEP_IDS.values()),
)

_LOCK = threading.Lock()


def one_hot(tabular_name: str, max_steps: int | None = None, **params: Any) -> gymnasium.Env:
    """``deep.envs.OneHot(tabular.envs.make_env(tabular_name, **params), max_steps)``: the entry
    point of the ``simlemma/<Tabular>OneHot-v0`` ids (``tabular_name`` a name of
    :data:`tabular.envs.ENVIRONMENTS`)."""
    from tabular.envs import make_env

    from .envs import OneHot

    return OneHot(make_env(tabular_name, **params), max_steps=max_steps)


def _specs() -> list[tuple[str, str, dict[str, Any]]]:
    return [
        *((env_id, entry, {}) for env_id, entry in TABULAR_IDS.values()),
        *((env_id, entry, dict(kw)) for env_id, entry, kw in DEEP_IDS.values()),
    ]


def register_envs() -> tuple[str, ...]:
    """Register every id of :data:`IDS` with gymnasium (idempotent, thread-safe); returns them.

    An id already registered with the same entry point and kwargs is left as it is (no
    "overriding" warning); one registered by someone else with another entry point raises
    ``ValueError``, naming the id and both entry points, rather than being overwritten.
    """
    registry = gymnasium.envs.registration.registry
    with _LOCK:
        for env_id, entry, kwargs in _specs():
            spec = registry.get(env_id)
            if spec is None:
                gymnasium.register(id=env_id, entry_point=entry, kwargs=kwargs)
            elif spec.entry_point != entry or dict(spec.kwargs) != kwargs:
                raise ValueError(
                    f"id {env_id!r} is already registered with entry point "
                    f"{spec.entry_point!r} and kwargs {spec.kwargs!r}, not {entry!r}, {kwargs!r}"
                )
    return IDS


# Importing the module registers: what gymnasium's "deep.gym_envs:<id>" form relies on.
register_envs()
