"""simlemma: executable, checkable simulation-lemma theory (thesis chapter 4, appendix B).

Modules: :mod:`simlemma.bounds` (every bound), :mod:`simlemma.witnesses` (model pairs attaining
them), :mod:`simlemma.compare` (a model against its estimate), :mod:`simlemma.premises`
(measured ``eps_t`` and ``eps_r``) and :mod:`simlemma.strategies` (hypothesis strategies; imports
hypothesis, so it is not imported here: ``import simlemma`` needs only numpy and scipy). The
application on top of everything (the ``simlemma`` command, figures, report) is
:mod:`simlemma_app`, a layer of its own (``ARCHITECTURE.md``).

``eps_t`` is always an L1 distance; total variation is ``eps_t / 2``.
"""

from . import bounds, premises, witnesses
from .bounds import (
    classic,
    classic_finite,
    classic_vmax,
    l1_drift,
    l1_drift_from_overlap,
    l1_drift_sharp,
    optimal_policy_loss,
    optimal_policy_loss_sharp,
    options_classic,
    options_sharp,
    options_tight,
    overlap,
    overlap_drift,
    overlap_mass,
    sharp,
    sharp_finite,
    sharp_vmax,
    tight,
    tight_finite,
    tight_vmax,
)
from .compare import BoundCheck, CompareResult, compare
from .witnesses import Witness, WitnessCheck

__version__ = "0.1.0"

__all__ = [
    "bounds",
    "premises",
    "witnesses",
    "compare",
    "CompareResult",
    "BoundCheck",
    "Witness",
    "WitnessCheck",
    "classic",
    "tight",
    "classic_vmax",
    "tight_vmax",
    "classic_finite",
    "tight_finite",
    "options_classic",
    "options_tight",
    "optimal_policy_loss",
    "overlap",
    "overlap_mass",
    "overlap_drift",
    "l1_drift",
    "l1_drift_from_overlap",
    "sharp",
    "sharp_vmax",
    "sharp_finite",
    "options_sharp",
    "optimal_policy_loss_sharp",
    "l1_drift_sharp",
]
