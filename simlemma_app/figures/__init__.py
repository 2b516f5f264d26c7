r"""Figures of the thesis results: the bounds of :mod:`simlemma.bounds` side by side, and the
measurements they explain.

Each figure is a pair of functions (``../STYLE.md`` section 10) in its own module: a *compute*
function returning a small frozen record of numpy arrays, and a *plot* function that takes that
record and returns a :class:`matplotlib.figure.Figure`, drawing the theory on the same axes as
the measurement. The module is named after the figure (``figure-4-2`` lives in
:mod:`simlemma_app.figures.figure_4_2`); :data:`FIGURES`, in
:mod:`simlemma_app.figures.registry`, maps each name to its two functions and a one-line
description; only :func:`write_figures` writes files, with the helpers of
:mod:`simlemma_app.figures._common`.

Matplotlib is imported lazily, inside the plot functions, and no backend is forced: figures are
built with :class:`matplotlib.figure.Figure` directly (no pyplot, nothing is ever shown).

Every curve of the bounds figures is a bound divided by the largest possible value, so that 1
is the trivial bound: ``V_MAX = r_max / (1 - gamma)`` with ``r_max = 1`` for the discounted and
options settings, ``H r_max`` for the finite-horizon one. The classic bounds are drawn exactly
as printed, unclipped, so they rise above the reference line at 1.

**Misspecification axis.** Where a panel varies "the misspecification" ``m`` in ``[0, 1]``, both
errors are the same fraction of their largest value: ``eps_r = m r_max`` and ``eps_t = 2 m``
(``eps_t`` is an L1 distance, so its total variation ``eps_t / 2`` equals ``m``). At ``m = 1``
the models can be arbitrarily different and the tight bound equals the trivial bound.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from ._common import OnWritten, check_formats, write_figure
from .adversarial_gap import AdversarialGapData, adversarial_gap_data, plot_adversarial_gap
from .cfn_variance import CFNVarianceData, cfn_variance_data, plot_cfn_variance
from .exploration import ExplorationData, exploration_data, plot_exploration
from .figure_4_2 import Figure42Data, figure_4_2_data, plot_figure_4_2
from .finite_horizon import FiniteHorizonData, finite_horizon_data, plot_finite_horizon
from .knownness import KnownnessData, knownness_data, plot_knownness
from .optimism import OPTIMISM_METHODS, OptimismData, optimism_data, plot_optimism
from .options import OptionsData, options_data, plot_options
from .registry import FIGURES, FigureEntry
from .validate_cfn_counts import plot_validate_cfn_counts, validate_cfn_counts_data
from .validate_deep_sea import plot_validate_deep_sea, validate_deep_sea_data
from .validate_doie_coverage import plot_validate_doie_coverage, validate_doie_coverage_data
from .validate_fitted_q import plot_validate_fitted_q, validate_fitted_q_data
from .validate_vmi_vs_bbe import plot_validate_vmi_vs_bbe, validate_vmi_vs_bbe_data

__all__ = [
    "FIGURES",
    "OPTIMISM_METHODS",
    "AdversarialGapData",
    "CFNVarianceData",
    "ExplorationData",
    "FigureEntry",
    "FiniteHorizonData",
    "Figure42Data",
    "KnownnessData",
    "OptimismData",
    "OptionsData",
    "adversarial_gap_data",
    "cfn_variance_data",
    "exploration_data",
    "figure_4_2_data",
    "finite_horizon_data",
    "knownness_data",
    "optimism_data",
    "options_data",
    "plot_adversarial_gap",
    "plot_cfn_variance",
    "plot_exploration",
    "plot_figure_4_2",
    "plot_finite_horizon",
    "plot_knownness",
    "plot_optimism",
    "plot_options",
    "plot_validate_cfn_counts",
    "plot_validate_deep_sea",
    "plot_validate_doie_coverage",
    "plot_validate_fitted_q",
    "plot_validate_vmi_vs_bbe",
    "validate_cfn_counts_data",
    "validate_deep_sea_data",
    "validate_doie_coverage_data",
    "validate_fitted_q_data",
    "validate_vmi_vs_bbe_data",
    "write_figures",
]


def _needs_deep(name: str) -> bool:
    """The figures of the validation experiments need the deep layer (torch, gymnasium)."""
    return name.startswith("validate-")


def _requires(name: str) -> tuple[str, ...]:
    """The packages figure ``name`` needs beyond the core (deep-sea: bsuite as well)."""
    if not _needs_deep(name):
        return ()
    return ("torch", "gymnasium", *(("bsuite",) if name == "validate-deep-sea" else ()))


def _available(name: str) -> bool:
    import importlib.util

    return all(importlib.util.find_spec(m) is not None for m in _requires(name))


def _names(only: str | Iterable[str] | None) -> list[str]:
    if only is None:  # every figure this installation can draw
        return [n for n in FIGURES if _available(n)]
    names = [only] if isinstance(only, str) else list(only)
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        raise ValueError(f"only = {unknown!r} names unknown figures; known: {sorted(FIGURES)}")
    missing = [n for n in names if not _available(n)]
    if missing:
        raise ValueError(f"figures {missing} need the deep layer: pip install -e '.[deep]' "
                         "(validate-deep-sea: '.[deep,validate]')")  # fmt: skip
    return list(dict.fromkeys(names))


def write_figures(
    out_dir: str | os.PathLike[str],
    *,
    only: str | Iterable[str] | None = None,
    formats: str | Iterable[str] = ("png", "pdf"),
    on_written: OnWritten | None = None,
) -> list[Path]:
    """Compute, plot and write the figures of :data:`FIGURES` with their default parameters.

    Each file ``out_dir / f"{name}.{fmt}"`` is written atomically (a temporary file in the same
    directory, then :func:`os.replace`), so a reader never sees a partial figure. PDF and SVG
    are written without a creation date, so regenerating them gives identical bytes.

    Parameters
    ----------
    out_dir : path-like
        Output directory, created (with parents) if missing.
    only : str or iterable of str, optional
        Names in :data:`FIGURES` to write; default all that this installation can draw (the
        ``validate-*`` figures need the deep layer, torch and gymnasium).
    formats : str or iterable of str, optional
        Any of ``"png"``, ``"pdf"``, ``"svg"``. Default PNG and PDF.
    on_written : callable ``(name, seconds, paths)``, optional
        Called as each figure's files are written, with its name, the wall time it took
        (compute, plot and save, in seconds) and its files (``simlemma figures`` prints a
        progress line from it).

    Returns
    -------
    list of pathlib.Path
        The written files, figure by figure, in the order of ``formats``.

    Raises
    ------
    ValueError
        For an unknown figure name or format.
    """
    names = _names(only)
    fmts = check_formats(formats)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    for name in names:
        entry = FIGURES[name]
        written += write_figure(name, entry.compute, entry.plot, out, fmts, on_written)
    return written
