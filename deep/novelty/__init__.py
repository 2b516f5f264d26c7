"""Novelty modules with one interface (:class:`NoveltyModule`, :mod:`deep.novelty.base`).

==============================  =======================================================
:class:`CFN`                    Coin Flip Network pseudocounts (thesis ch. 3, app. A)
:class:`RND`                    Random Network Distillation (Burda et al. 2019)
:class:`ExactCounts`            tabular counts of one-hot states
:class:`DiscretizedCounts`      hypercube counts of the normalised space (OPIQ, C.4.5)
:class:`Knownness`              DOIE's covering-set knownness (Sec. 5.1, Algorithm 2)
==============================  =======================================================

:data:`MODULES` maps a name to its constructor; :func:`make_novelty` builds one by name.
"""

import torch

from ._options import check_options
from .base import NoveltyModule
from .cfn import CFN
from .discretized_counts import DiscretizedCounts
from .exact_counts import ExactCounts
from .knownness import Knownness
from .rnd import RND

__all__ = [
    "NoveltyModule",
    "CFN",
    "RND",
    "ExactCounts",
    "DiscretizedCounts",
    "Knownness",
    "MODULES",
    "make_novelty",
    "check_options",
]

#: name -> constructor ``(obs_shape, n_actions, seed, **options)``.
MODULES: dict[str, type[NoveltyModule]] = {
    "cfn": CFN,
    "rnd": RND,
    "counts": DiscretizedCounts,
    "exact-counts": ExactCounts,
    "knownness": Knownness,
}


def make_novelty(
    name: str, obs_shape: tuple[int, ...], n_actions: int, seed: int | torch.Generator, **options
) -> NoveltyModule:
    """The module :data:`MODULES` names, built with ``(obs_shape, n_actions, seed, **options)``."""
    if name not in MODULES:
        raise ValueError(f"novelty module name must be one of {sorted(MODULES)}, got {name!r}")
    return MODULES[name](obs_shape, n_actions, seed, **options)
