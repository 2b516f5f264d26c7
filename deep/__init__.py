"""The deep-RL layer: a thin PyTorch layer whose targets are the shared rules of
:mod:`tabular.rules` (thesis chapters 3, 5 and 6).

* :mod:`deep.envs`: small, seeded environments (a visual gridworld, a point maze, the tabular
  environments with one-hot observations, gymnasium's MountainCar);
* :mod:`deep.novelty`: novelty modules with one interface: CFN (chapter 3), RND, discretised and
  exact counts, knownness (chapter 5);
* :mod:`deep.replay`: experience replay with ``terminated`` and ``truncated`` kept apart;
* :mod:`deep.targets`: the DQN target of each rule (plain, BBE, VMI, DOIE), one call into
  :mod:`tabular.rules` each;
* :mod:`deep.dqn`: the DQN agent and its training loop; :mod:`deep.run`: one configuration and
  seed to a record.

Requires torch (``pip install "simlemma[torch]"``, pinned to the CPU wheel ``torch==2.13.0``);
nothing below this layer imports it. Submodules are imported on first use.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["envs", "novelty", "replay", "targets", "nets", "dqn", "run"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        return importlib.import_module(f"deep.{name}")
    raise AttributeError(f"module 'deep' has no attribute {name!r}")
