r"""The ``cfn-counts`` validation run (:mod:`deep.validate.cfn_counts`) in the spirit of thesis
Figs. 3.2, 3.3, A.3 and A.4: each module's bonus against the true :math:`1/\sqrt{N(s)}`, with
the theory (the identity line) on the same axes, and the error of CFN and its ablations over
time.

The figure is a function of the stored records: those of the ``full`` profile when
``results/validate/cfn-counts/full/summary.json`` exists, else of ``quick``, else a fresh
``quick`` run, stored in the default directory (:func:`deep.validate.runner.validate`).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._common import readonly
from .validation import band_note, experiment_root, find_validation, mean_band, quick_run

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = [
    "ValidateCFNCountsData",
    "validate_cfn_counts_data",
    "plot_validate_cfn_counts",
]

#: The experiment's default result directory (relative to the working directory).
#: Series of the error-over-time panel (Fig. 3.3 and the zero-coin variant of A.5.2).
CFN_SERIES = ("cfn", "cfn-no-prior", "cfn-no-prio", "cfn-neither", "cfn-zero-coins")
LABELS = {
    "cfn": "CFN",
    "cfn-no-prior": "CFN, no random prior",
    "cfn-no-prio": "CFN, no prioritization",
    "cfn-neither": "CFN, neither",
    "cfn-zero-coins": "CFN, zero coins (A.5.2)",
    "rnd": "RND (squared error)",
    "rnd-l2": "RND (L2 distance)",
}
COLORS = {
    "cfn": "tab:blue",
    "cfn-no-prior": "tab:orange",
    "cfn-no-prio": "tab:green",
    "cfn-neither": "tab:red",
    "cfn-zero-coins": "tab:purple",
    "rnd": "tab:brown",
    "rnd-l2": "tab:gray",
}


@dataclass(frozen=True, eq=False)
class ValidateCFNCountsData:
    r"""Bonus against :math:`1/\sqrt N` at the last checkpoint, and the metrics over time.

    Attributes
    ----------
    source : str
        The record directory read, or ``"quick profile, computed (not written)"``.
    profile : str
    seeds : tuple of int
    scatter : tuple of str
        The series of the scatter panels: the five CFN variants and the RND form with the
        higher final correlation (the one claim 1 compares with).
    target, bonus : tuple of (V_i,) ndarray
        Per scatter series, over the visited states of every seed at the last checkpoint:
        :math:`1/\sqrt N` and the bonus (for RND after its least-squares affine fit onto
        :math:`1/\sqrt N`, an oracle calibration: its raw bonus is not on that scale).
    calibrated : tuple of bool
        Whether the scatter series was affine-fitted.
    pooled_pearson : tuple of float
        Per scatter series, the Pearson correlation of the pooled points' raw bonus with
        :math:`1/\sqrt N` (:func:`deep.validate.cfn_counts.pearson`; the verdicts average it
        per seed instead).
    steps : (C,) ndarray
        Checkpoints (interactions).
    curves : tuple of str
        The series of ``mse`` and ``pearson`` (every series of the records).
    mse, mse_low, mse_high : (K, C) ndarray
        MSE against :math:`1/\sqrt N` over the visited states: mean over seeds and its 95%
        percentile-bootstrap interval over seeds (:func:`.validation.mean_band`; with one
        seed ``mse_low == mse_high == mse``).
    pearson : (K, C) ndarray
        Pearson correlation with :math:`1/\sqrt N`, mean over seeds.
    verdicts : tuple of dict
        The experiment's verdicts, recomputed from the records.
    """

    source: str
    profile: str
    seeds: tuple[int, ...]
    scatter: tuple[str, ...]
    target: tuple[np.ndarray, ...]
    bonus: tuple[np.ndarray, ...]
    calibrated: tuple[bool, ...]
    pooled_pearson: tuple[float, ...]
    steps: np.ndarray
    curves: tuple[str, ...]
    mse: np.ndarray
    mse_low: np.ndarray
    mse_high: np.ndarray
    pearson: np.ndarray
    verdicts: tuple[dict[str, Any], ...]


def _load(root: Path) -> tuple[str, str, list[dict[str, Any]]]:
    """``(source, profile, records)`` (:func:`.validation.find_validation`), else a fresh quick
    run, stored in the default directory."""
    found = find_validation(root)
    if found is not None:
        d, profile, records, _ = found
        return str(d), profile, records
    result = quick_run("cfn-counts")
    return f"quick profile, computed into {result.out}", "quick", result.records


def validate_cfn_counts_data(
    root: str | os.PathLike[str] | None = None,
) -> ValidateCFNCountsData:
    """Compute the figure's data from the ``cfn-counts`` records under ``root`` (see the
    module docstring for which records), with the metrics of :mod:`deep.validate.cfn_counts`.

    Returns
    -------
    ValidateCFNCountsData
    """
    from deep.validate import cfn_counts as cc

    source, profile, records = _load(Path(experiment_root("cfn-counts") if root is None else root))
    summary = cc.summarize(records, profile)
    series = summary["measured"]["series"]
    records = sorted(records, key=lambda r: (r["config"]["seed"], r["config"]["variant"]))
    seeds = tuple(sorted({r["config"]["seed"] for r in records}))

    per_seed: dict[str, list[list[dict[str, float]]]] = {}
    finals: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
    for rec in records:
        counts = [np.asarray(cp["counts"]) for cp in rec["checkpoints"]]
        for name, bonuses in cc.series_of(rec).items():
            per_seed.setdefault(name, []).append(
                [cc.checkpoint_metrics(n, b) for n, b in zip(counts, bonuses, strict=True)]
            )
            finals.setdefault(name, []).append((counts[-1], bonuses[-1]))

    rnd = max(("rnd", "rnd-l2"), key=lambda s: series[s]["final_mean"]["pearson"])
    scatter = (*CFN_SERIES, rnd)
    targets, bonuses, calibrated, pooled = [], [], [], []
    for name in scatter:
        t = np.concatenate([cc.target_bonus(n) for n, _ in finals[name]])
        b = np.concatenate([b[n >= 1] for n, b in finals[name]])
        pooled.append(cc.pearson(b, t))  # of the raw bonus (a fit could flip its sign)
        fit = name.startswith("rnd")
        if fit:
            a, c = cc.affine_fit(b, t)
            b = a * b + c
        targets.append(readonly(t))
        bonuses.append(readonly(b))
        calibrated.append(fit)

    curves = (*CFN_SERIES, "rnd", "rnd-l2")
    steps = np.asarray(series["cfn"]["steps"], dtype=np.float64)

    def stat(name: str, key: str) -> np.ndarray:
        """``(n_seeds, C)``: the metric of every seed at every checkpoint."""
        return np.array([[m[key] for m in seed] for seed in per_seed[name]], dtype=np.float64)

    mse = [mean_band(stat(n, "mse"), axis=0) for n in curves]
    return ValidateCFNCountsData(
        source=source, profile=profile, seeds=seeds, scatter=scatter, target=tuple(targets),
        bonus=tuple(bonuses), calibrated=tuple(calibrated),
        pooled_pearson=tuple(pooled),
        steps=readonly(steps),
        curves=curves, mse=readonly([m for m, _, _ in mse]),
        mse_low=readonly([lo for _, lo, _ in mse]), mse_high=readonly([hi for _, _, hi in mse]),
        pearson=readonly([stat(n, "pearson").mean(axis=0) for n in curves]),
        verdicts=tuple(summary["verdicts"]),
    )  # fmt: skip


def plot_validate_cfn_counts(data: ValidateCFNCountsData) -> Figure:
    r"""Plot :func:`validate_cfn_counts_data`. Six panels in the manner of Figs. 3.2, A.3 and
    A.4: each module's bonus (vertical) against the true :math:`1/\sqrt N` (horizontal), one
    point per visited state and seed at the last checkpoint, with the identity line (the
    theory: a pseudocount method should lie on it). RND's panel shows its bonus after the
    oracle affine fit. Right column: the MSE against :math:`1/\sqrt N` over time for CFN and
    its ablations (Fig. 3.3; bands: 95% bootstrap interval of the mean over the seeds,
    :func:`.validation.mean_band`; none with one seed), and every series' Pearson
    correlation over time."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(15.0, 7.4), layout="constrained")
    names = list(data.scatter)
    mosaic = [[*names[:3], "mse"], [*names[3:], "pearson"]]
    axes = fig.subplot_mosaic(mosaic)
    panels = zip(data.scatter, data.target, data.bonus, data.calibrated, data.pooled_pearson,
                 strict=True)  # fmt: skip
    for name, t, b, fit, r in panels:
        ax = axes[name]
        top = max(1.05, 1.05 * float(b.max()) if b.size else 1.05)
        ax.plot([0.0, 1.0], [0.0, 1.0], color="0.3", linestyle="--", linewidth=1.0,
                label=r"theory: $1/\sqrt{N(s)}$")  # fmt: skip
        ax.plot(t, b, linestyle="none", marker="o", markersize=3, alpha=0.45,
                color=COLORS[name], label="visited states")  # fmt: skip
        ax.set_xlim(0.0, 1.05)
        ax.set_ylim(min(0.0, 1.05 * float(b.min()) if b.size else 0.0), top)
        ax.set_title(f"{LABELS[name]}{' (affine fit)' if fit else ''}\nPearson r = {r:.2f}",
                     fontsize="medium")  # fmt: skip
        ax.set_xlabel(r"true $1/\sqrt{N(s)}$")
        ax.set_ylabel("predicted bonus")
        ax.legend(loc="upper left", fontsize="x-small")

    ax = axes["mse"]
    for k, name in enumerate(data.curves):
        if name not in CFN_SERIES:
            continue
        m, lo, hi = data.mse[k], data.mse_low[k], data.mse_high[k]
        ax.plot(data.steps, m, color=COLORS[name], marker="o", markersize=3, label=LABELS[name])
        if len(data.seeds) > 1:
            ax.fill_between(data.steps, np.maximum(lo, 1e-12), np.maximum(hi, 1e-12),
                            color=COLORS[name], alpha=0.2, linewidth=0)  # fmt: skip
    ax.set_yscale("log")
    ax.set_xlabel("interactions")
    ax.set_ylabel(r"MSE vs $1/\sqrt{N}$ (visited states)")
    ax.set_title("Fig. 3.3 analogue: lower is better", fontsize="medium")
    ax.legend(fontsize="x-small", title=f"mean; {band_note(len(data.seeds))}",
              title_fontsize="x-small")  # fmt: skip

    ax = axes["pearson"]
    for k, name in enumerate(data.curves):
        ax.plot(data.steps, data.pearson[k], color=COLORS[name], marker="o", markersize=3,
                label=LABELS[name])  # fmt: skip
    ax.set_ylim(min(0.0, float(data.pearson.min()) - 0.05), 1.02)
    ax.set_xlabel("interactions")
    ax.set_ylabel(r"Pearson r with $1/\sqrt{N}$")
    ax.set_title("correlation over time", fontsize="medium")
    ax.legend(fontsize="x-small")

    passed = sum(bool(v["passed"]) for v in data.verdicts)
    fig.suptitle(f"cfn-counts, {data.profile} profile, seeds {list(data.seeds)}: "
                 f"{passed}/{len(data.verdicts)} claims reproduced at small scale "
                 f"({data.source})", fontsize="medium")  # fmt: skip
    return fig
