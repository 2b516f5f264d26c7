"""The figures of the validation experiments (``simlemma validate``): where their records come
from, and one entry point that draws an experiment's figure next to its records.

:func:`load_validation` reads the stored records of an experiment: ``out`` when given, else the
full profile's directory when it holds a summary, else the quick profile's; with none stored, it
runs the quick profile and stores it there (so the next call loads it).
:func:`write_validation_figure` draws the experiment's figure (its module in this package,
registered in :data:`VALIDATION_FIGURES`) and saves it as ``<out>/<name>.png``.
:func:`mean_band` is the one uncertainty band of these figures: the mean over seeds and its 95%
percentile-bootstrap interval (:func:`band_note` words it for a legend or a title).
"""

from __future__ import annotations

import importlib
import json
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from ._common import save_atomically

__all__ = ["VALIDATION_FIGURES", "band_note", "load_validation", "mean_band",
           "write_validation_figure"]  # fmt: skip

#: The band of :func:`mean_band`: its confidence level, bootstrap resamples and the seed of its
#: generator (fixed, so the same records give the same figure).
BAND_CONFIDENCE = 0.95
BAND_RESAMPLES = 2000
BAND_SEED = 0

#: Experiment name -> (figure module, compute function, plot function).
VALIDATION_FIGURES = {
    "cfn-counts": ("validate_cfn_counts", "validate_cfn_counts_data", "plot_validate_cfn_counts"),
    "vmi-vs-bbe": ("validate_vmi_vs_bbe", "validate_vmi_vs_bbe_data", "plot_validate_vmi_vs_bbe"),
    "doie-coverage": ("validate_doie_coverage", "validate_doie_coverage_data",
                      "plot_validate_doie_coverage"),
    "fitted-q": ("validate_fitted_q", "validate_fitted_q_data", "plot_validate_fitted_q"),
    "deep-sea": ("validate_deep_sea", "validate_deep_sea_data", "plot_validate_deep_sea"),
}  # fmt: skip


def find_validation(
    root: str | Path,
) -> tuple[Path, str, list[dict[str, Any]], dict[str, Any]] | None:
    """The stored run under ``root``: ``root`` itself when it holds ``summary.json`` (a run
    directory, as ``simlemma validate --out`` writes it), else its ``full``, then its
    ``quick`` profile directory. ``(directory, profile, records, summary)``, the records in
    file-name order; ``None`` when nothing is stored there."""
    root = Path(root)
    candidates = [root] if (root / "summary.json").is_file() else [root / "full",
                                                                   root / "quick"]  # fmt: skip
    for d in candidates:
        if (d / "summary.json").is_file():
            summary = json.loads((d / "summary.json").read_text())
            records = [json.loads(f.read_text()) for f in sorted((d / "records").glob("*.json"))]
            if not records:
                raise ValueError(f"{d} has a summary.json but no records/*.json")
            return d, summary.get("profile", d.name), records, summary
    return None


def experiment_root(name: str) -> Path:
    """``$SIMLEMMA_RESULTS/validate/<name>``: where an experiment's profiles are stored."""
    from deep.validate.runner import default_out

    return default_out(name, "full").parent


def quick_run(name: str) -> Any:
    """Run experiment ``name``'s quick profile into its default directory (two local workers),
    so the next figure loads it instead of training again."""
    from deep.validate.runner import validate

    return validate(name, "quick", jobs=min(2, os.cpu_count() or 1))


def load_validation(
    name: str, out: str | Path | None = None
) -> tuple[list[dict[str, Any]], dict[str, Any], str]:
    """``(records, summary, source)`` of experiment ``name`` (see the module docstring)."""
    found = find_validation(experiment_root(name) if out is None else out)
    if found is not None:
        d, _, records, summary = found
        return records, summary, str(d)
    res = quick_run(name)
    return res.records, res.summary, f"quick profile, computed now into {res.out}"


def write_validation_figure(name: str, out: str | Path | None) -> Path:
    """Draw experiment ``name``'s figure from the records in ``out`` and save
    ``out/<name>.png`` (returns the path)."""
    module, compute, plot = VALIDATION_FIGURES[name]
    mod = importlib.import_module(f"{__package__}.{module}")
    fig = getattr(mod, plot)(getattr(mod, compute)(None if out is None else Path(out)))
    path = Path(out) / f"{name}.png"
    save_atomically(fig, path, "png")
    return path


def mean_band(x: object, axis: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""The mean over seeds and its 95% percentile-bootstrap interval (the interval rliable
    reports: Agarwal et al. 2021, "Deep RL at the edge of the statistical precipice").

    With :math:`n` seeds :math:`x_1, \dots, x_n` at a point, draw :math:`B` resamples of
    :math:`n` seeds with replacement, take each resample's mean :math:`\bar x^{*b}`, and
    report the 2.5% and 97.5% quantiles of :math:`\{\bar x^{*b}\}`. In code:
    ``scipy.stats.bootstrap((x,), np.mean, axis=axis, method="percentile",
    confidence_level=0.95, n_resamples=2000, rng=np.random.default_rng(0))``. Every point of
    a curve shares the resampled seeds (a seed's curve is resampled whole), and the generator
    is fresh and seeded at each call, so the same ``x`` gives the same arrays.

    Parameters
    ----------
    x : (..., n, ...) array_like
        Finite values, the ``n >= 1`` seeds along ``axis``; e.g. ``(n, K)`` for ``K`` points
        of a curve with ``axis=0``.
    axis : int
        The seed axis.

    Returns
    -------
    mean, low, high : ndarray
        Of ``x``'s shape without ``axis`` (0-d for a 1-D ``x``); ``low <= high``. With one
        seed there is no band: ``low == high == mean`` (plot the mean only; nothing is NaN).

    Raises
    ------
    ValueError
        When ``x`` is empty, has no axis ``axis``, or holds a non-finite value.
    """
    from scipy import stats

    arr = np.asarray(x, dtype=np.float64)
    if isinstance(axis, bool) or not isinstance(axis, (int, np.integer)):
        raise ValueError(f"axis = {axis!r} must be an integer")
    if not -arr.ndim <= axis < arr.ndim:
        raise ValueError(f"axis = {axis} is out of range for x of shape {arr.shape}")
    if arr.size == 0:
        raise ValueError(f"x must be non-empty, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
        raise ValueError(f"x must be finite, x[{', '.join(map(str, bad))}] = {float(arr[bad])}")
    mean = np.asarray(arr.mean(axis=axis))
    if arr.shape[axis] == 1:
        return mean, mean.copy(), mean.copy()
    ci = stats.bootstrap((arr,), np.mean, axis=axis, vectorized=True, method="percentile",
                         confidence_level=BAND_CONFIDENCE, n_resamples=BAND_RESAMPLES,
                         batch=200, rng=np.random.default_rng(BAND_SEED)).confidence_interval
    return mean, np.asarray(ci.low, dtype=np.float64), np.asarray(ci.high, dtype=np.float64)


def band_note(seeds: int | Iterable[int], kind: str = "band") -> str:
    """The legend or title note of :func:`mean_band`'s ``kind`` (``"band"``, ``"bars"``) over
    ``seeds`` seeds (a count, or the counts of a panel's curves):
    ``"band: 95% bootstrap interval over 10 seeds"``, ``"... over 2-3 seeds"``, and with one
    seed ``"1 seed: mean only, no band"``."""
    counts = sorted({int(seeds)} if isinstance(seeds, (int, np.integer)) else
                    {int(n) for n in seeds})  # fmt: skip
    if not counts or counts[0] < 1:
        raise ValueError(f"seeds = {seeds!r} must be seed counts >= 1")
    if counts[-1] == 1:
        return f"1 seed: mean only, no {kind}"
    n = f"{counts[0]}" if len(counts) == 1 else f"{counts[0]}-{counts[-1]}"
    return f"{kind}: {BAND_CONFIDENCE:.0%} bootstrap interval over {n} seeds"
