r"""The ``doie-coverage`` validation run (thesis Figures 5.3 and 5.5, at small scale): coverage
of the point maze over episodes per method, and coverage and cover size over the cover radius.

The figure is a function of the stored records (:mod:`deep.validate.doie_coverage`): those of
``results/validate/doie-coverage/full`` when its ``summary.json`` exists, else ``.../quick``,
else a fresh ``quick`` run in memory (about half a CPU-minute; needs torch).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._common import new_figure, readonly
from .validation import band_note, experiment_root, find_validation, mean_band, quick_run

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = [
    "ValidateDoieCoverageData",
    "validate_doie_coverage_data",
    "plot_validate_doie_coverage",
]

NAME = "doie-coverage"
METHOD_STYLE = {
    "egreedy": {"color": "0.45", "label": r"$\epsilon$-greedy"},
    "bbe": {"color": "tab:orange", "label": "BBE, count bonus"},
    "doie": {"color": "tab:blue", "label": "DOIE, knownness"},
}


@dataclass(frozen=True, eq=False)
class ValidateDoieCoverageData:
    r"""Coverage curves and the radius sweep of one ``doie-coverage`` profile.

    Attributes
    ----------
    source : str
        Where the records came from (a directory, or ``"quick run (not stored)"``).
    profile : str
    seeds : int
        The number of distinct seeds in the records.
    episodes : (K,) ndarray
        ``1..K`` (float64, as every array of the record).
    methods : tuple of str
        ``egreedy``, ``bbe``, ``doie`` (DOIE at the smallest radius).
    coverage_mean, coverage_low, coverage_high : dict of str -> (K,) ndarray
        Fraction of the open cells of the 40 x 40 grid visited by episode ``k``, per method:
        mean over seeds and its 95% percentile-bootstrap interval over seeds
        (:func:`.validation.mean_band`; with one seed ``low == high == mean``, as below).
    eps : (E,) ndarray
        The cover radii of the sweep.
    eps_coverage_mean, eps_coverage_low, eps_coverage_high : (E,) ndarray
        Coverage after ``K`` episodes per radius, mean and interval.
    cover_size_mean, cover_size_low, cover_size_high : (E,) ndarray
        Covering-set size after ``K`` episodes per radius, mean and interval.
    verdicts : tuple of dict
        The experiment's verdicts (:func:`deep.validate.doie_coverage.summarize`).
    """

    source: str
    profile: str
    seeds: int
    episodes: np.ndarray
    methods: tuple[str, ...]
    coverage_mean: dict[str, np.ndarray]
    coverage_low: dict[str, np.ndarray]
    coverage_high: dict[str, np.ndarray]
    eps: np.ndarray
    eps_coverage_mean: np.ndarray
    eps_coverage_low: np.ndarray
    eps_coverage_high: np.ndarray
    cover_size_mean: np.ndarray
    cover_size_low: np.ndarray
    cover_size_high: np.ndarray
    verdicts: tuple[dict[str, Any], ...]


def _load(root: Path) -> tuple[list[dict[str, Any]], str, str] | None:
    """The stored run under ``root`` (:func:`.validation.find_validation`)."""
    found = find_validation(root)
    if found is None:
        return None
    d, profile, records, _ = found
    return records, profile, str(d)


def _readonly_band(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`.validation.mean_band` of ``a`` (seeds on axis 0), as read-only arrays."""
    return tuple(readonly(b) for b in mean_band(a, axis=0))  # type: ignore[return-value]


def validate_doie_coverage_data(
    root: str | os.PathLike[str] | None = None,
) -> ValidateDoieCoverageData:
    """Load (or, with nothing stored under ``root``, compute the ``quick`` profile of) the
    ``doie-coverage`` records and reduce them to the figure's curves. ``root`` is a run
    directory or the experiment's results directory (default
    ``$SIMLEMMA_RESULTS/validate/doie-coverage``).

    Returns
    -------
    ValidateDoieCoverageData
    """
    from deep.validate import doie_coverage as dc

    loaded = _load(Path(experiment_root(NAME) if root is None else root))
    if loaded is None:
        res = quick_run(NAME)
        records, profile = res.records, "quick"
        source = f"quick profile, computed into {res.out}"
    else:
        records, profile, source = loaded
    seeds = len({r["config"]["seed"] for r in records})
    summary = dc.summarize(records, profile)
    k = summary["measured"]["episodes"]

    def coverage(rs: list[dict[str, Any]]) -> np.ndarray:
        return np.array([[dc._coverage_at(r, i) for i in range(1, k + 1)] for r in rs])

    def arm(method: str, eps: float | None) -> list[dict[str, Any]]:
        return [r for r in records
                if r["config"]["method"] == method and r["config"]["eps"] == eps]  # fmt: skip

    cov: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
    for method in dc.METHODS:
        cov[method] = _readonly_band(coverage(arm(method, dc.DOIE_EPS if method == "doie"
                                                   else None)))  # fmt: skip
    eps = sorted({r["config"]["eps"] for r in records if r["config"]["method"] == "doie"})
    ecov = [mean_band(coverage(arm("doie", e))[:, -1]) for e in eps]
    size = [mean_band([dc._at(r, "cover_sizes", k) for r in arm("doie", e)]) for e in eps]
    return ValidateDoieCoverageData(
        source=source, profile=profile, seeds=seeds,
        episodes=readonly(np.arange(1, k + 1)), methods=tuple(dc.METHODS),
        coverage_mean={m: b[0] for m, b in cov.items()},
        coverage_low={m: b[1] for m, b in cov.items()},
        coverage_high={m: b[2] for m, b in cov.items()}, eps=readonly(eps),
        eps_coverage_mean=readonly([b[0] for b in ecov]),
        eps_coverage_low=readonly([b[1] for b in ecov]),
        eps_coverage_high=readonly([b[2] for b in ecov]),
        cover_size_mean=readonly([b[0] for b in size]),
        cover_size_low=readonly([b[1] for b in size]),
        cover_size_high=readonly([b[2] for b in size]),
        verdicts=tuple(summary["verdicts"]),
    )  # fmt: skip


def _yerr(data: ValidateDoieCoverageData, name: str) -> np.ndarray | None:
    """The ``(2, E)`` error bars of ``<name>_mean`` reaching its interval ``<name>_low`` to
    ``<name>_high`` (clipped at 0 against rounding); ``None`` (no bars) with one seed."""
    if data.seeds < 2:
        return None
    mean = getattr(data, f"{name}_mean")
    down, up = mean - getattr(data, f"{name}_low"), getattr(data, f"{name}_high") - mean
    return np.maximum(np.stack([down, up]), 0.0)


def plot_validate_doie_coverage(data: ValidateDoieCoverageData) -> Figure:
    """Left (Figure 5.3 analogue): coverage of the maze's 40 x 40 grid over episodes, mean over
    seeds and its 95% bootstrap interval (:func:`.validation.mean_band`; the mean only with one
    seed), per method. Right (Figure 5.5 analogue): DOIE's coverage after
    the last episode (left axis) and its covering-set size (right axis, log: a knownness
    query's cost is proportional to it) over the cover radius. Titles carry the verdicts."""
    fig, (left, right) = new_figure(11.0, 4.4)
    x = data.episodes
    for m in data.methods:
        style = METHOD_STYLE.get(m, {"color": None, "label": m})
        mean, lo, hi = data.coverage_mean[m], data.coverage_low[m], data.coverage_high[m]
        left.plot(x, mean, color=style["color"], label=style["label"])
        if data.seeds > 1:
            left.fill_between(x, lo, hi, color=style["color"], alpha=0.2, linewidth=0)
    left.set_xlim(1, x[-1])
    left.set_ylim(0.0, 1.0)
    left.set_xlabel("episode")
    left.set_ylabel("fraction of the 40x40 cells visited")
    first = data.verdicts[0]["verdict"] if data.verdicts else ""
    left.set_title(f"coverage over episodes (Fig. 5.3)\n(1) {first}", fontsize="medium")
    left.legend(loc="lower right", fontsize="small",
                title=f"mean; {band_note(data.seeds)}", title_fontsize="small")  # fmt: skip

    e, k = data.eps, int(x[-1])
    right.errorbar(e, data.eps_coverage_mean, yerr=_yerr(data, "eps_coverage"),
                   color="tab:blue", marker="o", capsize=3,
                   label=f"coverage after {k} episodes")  # fmt: skip
    right.set_xscale("log")
    right.set_ylim(0.0, 1.0)
    right.set_xlabel(r"cover radius $\epsilon$ ($d_0 = 0.1$)")
    right.set_ylabel("coverage", color="tab:blue")
    twin = right.twinx()
    twin.errorbar(e, data.cover_size_mean, yerr=_yerr(data, "cover_size"), color="tab:green",
                  marker="s", linestyle="--", capsize=3, label="cover size")  # fmt: skip
    twin.set_yscale("log")
    twin.set_ylabel(r"covering-set size $|\hat X|$", color="tab:green")
    rest = [f"({tag}) {d['verdict']}"
            for tag, d in zip(("2a", "2b"), data.verdicts[1:3], strict=True)]
    right.set_title("\n".join(["radius sweep (Fig. 5.5)", *rest]), fontsize="medium")
    handles = right.get_legend_handles_labels()
    thandles = twin.get_legend_handles_labels()
    right.legend(handles[0] + thandles[0], handles[1] + thandles[1], loc="lower left",
                 fontsize="small", title=f"mean; {band_note(data.seeds, 'bars')}",
                 title_fontsize="small")  # fmt: skip
    fig.suptitle(f"doie-coverage, {data.profile} profile, {data.seeds} seed(s): {data.source}",
                 fontsize="small")  # fmt: skip
    return fig
