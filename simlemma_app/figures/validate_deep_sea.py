r"""``deep-sea`` (:mod:`deep.validate.deep_sea`) as bsuite's own DeepSea scaling plot: the
episodes each contestant needs to bsuite's solution against the size ``N``, with dithering's
``2^N`` line on the same axes, the episodes to a first success beside it, and bsuite's score of
each contestant.

Everything is recomputed from the records (one per contestant, size and seed), not read from
the summary:

* per (contestant, size), the episode of bsuite's solution (the first episode whose average of
  bad episodes ``total_bad_episodes / episode`` is below 0.9; the record's ``solved_episode``)
  and of the first success (``first_success_episode``): the mean over the seeds that reached
  it, with the 95% percentile-bootstrap interval of :func:`.validation.mean_band`, and the
  number of seeds that did not within the size's episode budget (drawn at the budget with an
  open marker, annotated ``k/n``). Only the seeds that solved enter the mean: an unsolved run
  has no solve episode, only the lower bound "more than the budget", which the count reports.
* per contestant, bsuite's score of each seed, by bsuite's own code
  (:func:`deep.validate.deep_sea.bsuite_score`: the fraction of the contestant's sizes solved
  before ``2^N + 100`` episodes), reduced over seeds by :func:`.validation.mean_band`.

bsuite draws dithering's ``2^N`` as a dashed line (``analysis._base_scaling``); so does this
figure, with each size's episode budget dotted: past the point where ``2^N`` crosses the
budget, "solved within the budget" alone beats dithering. The y axis is cut at 20 times the
largest budget (``2^N`` runs off the top at the large sizes).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .validation import band_note, load_validation, mean_band

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["DeepSeaData", "cells_of", "scores_of", "validate_deep_sea_data",
           "plot_validate_deep_sea"]  # fmt: skip

#: The experiment's contestants in drawing order, with their colour and marker (a contestant
#: not listed here is drawn after them, in grey shades).
STYLE: dict[str, dict[str, str]] = {
    "egreedy": {"color": "black", "marker": "x"},
    "bbe-cfn": {"color": "tab:red", "marker": "o"},
    "bbe-counts": {"color": "tab:orange", "marker": "o"},
    "vmi-cfn": {"color": "tab:blue", "marker": "s"},
    "vmi-counts": {"color": "tab:cyan", "marker": "s"},
    "vmi-counts-noopt": {"color": "tab:purple", "marker": "D"},
    "doie-counts": {"color": "tab:green", "marker": "^"},
    "doie-knownness": {"color": "tab:olive", "marker": "v"},
}
#: bsuite's forgiveness: a size beats dithering when solved before ``2^N + FORGIVENESS``.
FORGIVENESS = 100
#: The y axis is cut at this multiple of the largest episode budget.
Y_TOP_FACTOR = 20.0


@dataclass(frozen=True, eq=False)
class DeepSeaData:
    """The scaling points and scores of the records, the summary's verdicts, and where the
    records came from.

    Attributes
    ----------
    cells : dict of str -> list of dict
        Contestant -> one row per size it ran, in increasing size: ``size``; ``seeds`` (how
        many); ``budget`` (the size's episode budget); ``dither`` (``2^N``); for ``kind`` in
        ``"solved"`` (bsuite's solution) and ``"success"`` (the first success):
        ``<kind>_episodes`` (per seed, in seed order, ``None`` where not reached),
        ``<kind>_mean``, ``<kind>_low``, ``<kind>_high`` (mean over the seeds that reached it
        and its 95% bootstrap interval; ``None`` when none did), ``<kind>_count`` (how many
        reached it) and ``<kind>_missing`` (how many did not, within the budget).
    scores : dict of str -> dict
        Contestant -> bsuite's score: ``per_seed`` (in seed order), ``mean``, ``low``,
        ``high`` (:func:`.validation.mean_band` over seeds), ``seeds``, ``sizes`` (the sizes
        the score is over).
    verdicts : list of dict
        The summary's verdicts, as stored.
    profile : str
    seeds : int
        The number of distinct seeds in the records.
    source : str
    """

    cells: dict[str, list[dict[str, Any]]]
    scores: dict[str, dict[str, Any]]
    verdicts: list[dict[str, Any]]
    profile: str
    seeds: int
    source: str


def validate_deep_sea_data(out: str | Path | None = None) -> DeepSeaData:
    """From the records in ``out`` (else stored full, else stored quick, else the quick
    profile computed now)."""
    records, summary, source = load_validation("deep-sea", out)
    return DeepSeaData(cells=cells_of(records), scores=scores_of(records),
                       verdicts=summary["verdicts"], profile=summary["profile"],
                       seeds=len({r["config"]["seed"] for r in records}),
                       source=source)  # fmt: skip


def _order(names: set[str]) -> list[str]:
    return [n for n in STYLE if n in names] + sorted(names - set(STYLE))


def _reached(episodes: list[int | None], prefix: str) -> dict[str, Any]:
    """Mean, band, count and missing count of the episodes that are not ``None``."""
    found = [float(e) for e in episodes if e is not None]
    if found:
        mean, low, high = (float(v) for v in mean_band(found))
    else:
        mean = low = high = None
    return {f"{prefix}_episodes": list(episodes), f"{prefix}_mean": mean,
            f"{prefix}_low": low, f"{prefix}_high": high, f"{prefix}_count": len(found),
            f"{prefix}_missing": len(episodes) - len(found)}  # fmt: skip


def cells_of(records: list[dict[str, Any]]) -> dict[str, list[dict[str, Any]]]:
    """:attr:`DeepSeaData.cells` of ``records``: per (contestant, size), the seeds'
    ``solved_episode`` and ``first_success_episode``, reduced by :func:`_reached` (the mean
    and :func:`.validation.mean_band` over the seeds that reached it, and the count of those
    that did not)."""
    by_cell: dict[str, dict[int, dict[int, dict[str, Any]]]] = {}
    for r in records:
        c = r["config"]
        seeds = by_cell.setdefault(c["contestant"], {}).setdefault(int(c["size"]), {})
        if int(c["seed"]) in seeds:
            raise ValueError(f"two records of contestant {c['contestant']!r}, size "
                             f"{c['size']}, seed {c['seed']}")  # fmt: skip
        seeds[int(c["seed"])] = r
    cells: dict[str, list[dict[str, Any]]] = {}
    for name in _order(set(by_cell)):
        cells[name] = []
        for n in sorted(by_cell[name]):
            rs = [by_cell[name][n][s] for s in sorted(by_cell[name][n])]
            budgets = {int(r["config"]["episodes"]) for r in rs}
            if len(budgets) != 1:
                raise ValueError(f"contestant {name!r}, size {n}: the seeds' episode budgets "
                                 f"differ, {sorted(budgets)}")  # fmt: skip
            cells[name].append({
                "size": n, "seeds": len(rs), "budget": budgets.pop(), "dither": 2**n,
                **_reached([r["solved_episode"] for r in rs], "solved"),
                **_reached([r["first_success_episode"] for r in rs], "success"),
            })  # fmt: skip
    return cells


def scores_of(records: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """:attr:`DeepSeaData.scores` of ``records``: bsuite's score of each (contestant, seed)
    over its sizes by bsuite's own ``analysis.score``
    (:func:`deep.validate.deep_sea.bsuite_score`, from each size's cumulative
    ``total_bad_episodes``), then :func:`.validation.mean_band` over the seeds. Leaves
    matplotlib's ``rcParams`` as they were (bsuite restyles them when imported)."""
    import matplotlib

    from deep.validate.deep_sea import bsuite_score

    groups: dict[str, dict[int, list[dict[str, Any]]]] = {}
    for r in records:
        c = r["config"]
        groups.setdefault(c["contestant"], {}).setdefault(int(c["seed"]), []).append(r)
    scores: dict[str, dict[str, Any]] = {}
    for name in _order(set(groups)):
        per_seed, sizes = [], set()
        for seed in sorted(groups[name]):
            rs = sorted(groups[name][seed], key=lambda r: r["config"]["size"])
            ns = [int(r["config"]["size"]) for r in rs]
            sizes.update(ns)
            # bsuite's analysis imports bsuite.utils.plotting, which restyles matplotlib
            # process-wide (style.use("ggplot")): keep the caller's rcParams as they were.
            with matplotlib.rc_context():
                score = bsuite_score(ns, [r["total_bad_episodes"] for r in rs])["score"]
            per_seed.append(score)
        mean, low, high = (float(v) for v in mean_band(per_seed))
        scores[name] = {"per_seed": per_seed, "mean": mean, "low": low, "high": high,
                        "seeds": len(per_seed), "sizes": sorted(sizes)}  # fmt: skip
    return scores


def _style(name: str, names: list[str]) -> dict[str, str]:
    if name in STYLE:
        return STYLE[name]
    extra = [n for n in names if n not in STYLE]
    return {"color": str(0.2 + 0.5 * extra.index(name) / max(len(extra), 1)), "marker": "P"}


def _scaling_panel(ax: Any, data: DeepSeaData, kind: str, offsets: dict[str, float]) -> None:
    """Episodes to ``kind`` ("solved" or "success") against ``N``: one series per contestant,
    the misses at the budget (open markers, ``k/n``), ``2^N`` dashed, the budget dotted."""
    names = list(data.cells)
    for name in names:
        st = _style(name, names)
        rows = data.cells[name]
        x = np.array([row["size"] + offsets[name] for row in rows], dtype=np.float64)
        mean = np.array([np.nan if row[f"{kind}_mean"] is None else row[f"{kind}_mean"]
                         for row in rows])  # fmt: skip
        got = ~np.isnan(mean)
        if got.any():
            low = np.array([row[f"{kind}_low"] for row, g in zip(rows, got, strict=True) if g])
            high = np.array([row[f"{kind}_high"] for row, g in zip(rows, got, strict=True)
                             if g])  # fmt: skip
            yerr = np.maximum(np.stack([mean[got] - low, high - mean[got]]), 0.0)
            ax.errorbar(x[got], mean[got], yerr=yerr if np.any(yerr > 0) else None,
                        color=st["color"], marker=st["marker"], linestyle="-", linewidth=1,
                        markersize=5, markeredgewidth=1.2, capsize=2, label=name)  # fmt: skip
        else:  # never reached: the legend still names the contestant
            ax.plot([], [], color=st["color"], marker=st["marker"], linestyle="-",
                    linewidth=1, markersize=5, markeredgewidth=1.2, label=name)  # fmt: skip
        for xi, row in zip(x, rows, strict=True):
            k = row[f"{kind}_missing"]
            if k:
                ax.plot([xi], [row["budget"]], linestyle="none", marker="o",
                        markerfacecolor="none", markeredgecolor=st["color"], markersize=6,
                        markeredgewidth=1.2)  # fmt: skip
                ax.annotate(f"{k}/{row['seeds']}", (xi, row["budget"]),
                            xytext=(0, 6), textcoords="offset points", ha="center",
                            va="bottom", rotation=90, fontsize=6,
                            color=st["color"])  # fmt: skip
    sizes = sorted({row["size"] for rows in data.cells.values() for row in rows})
    budget = {row["size"]: row["budget"] for rows in data.cells.values() for row in rows}
    pad = 0.5 + max(abs(v) for v in offsets.values())
    n_grid = np.linspace(sizes[0] - pad, sizes[-1] + pad, 200)
    ax.plot(n_grid, 2.0**n_grid, color="0.3", linestyle="--", linewidth=1.5,
            label="dithering, 2^N (bsuite's baseline)")  # fmt: skip
    ax.plot(sizes, [budget[n] for n in sizes], color="0.3", linestyle=":", linewidth=1.5,
            label="episode budget per size")  # fmt: skip
    ax.plot([], [], linestyle="none", marker="o", markerfacecolor="none",
            markeredgecolor="0.3", markersize=6, markeredgewidth=1.2,
            label="open circle at the budget: k/n seeds not reached")  # fmt: skip
    ax.set_yscale("log")
    ax.set_ylim(0.8, Y_TOP_FACTOR * max(budget.values()))
    ax.set_xlim(sizes[0] - pad, sizes[-1] + pad)
    ax.set_xticks(sizes)
    ax.set_xlabel("DeepSea size N")
    ax.grid(alpha=0.3, which="both")


def plot_validate_deep_sea(data: DeepSeaData) -> Figure:
    from matplotlib.figure import Figure

    names = list(data.cells)
    sizes = sorted({row["size"] for rows in data.cells.values() for row in rows})
    gap = min(np.diff(sizes)) if len(sizes) > 1 else 2.0
    step = 0.5 * float(gap) / max(len(names), 1)
    offsets = {name: (i - (len(names) - 1) / 2) * step for i, name in enumerate(names)}
    fig = Figure(figsize=(16, 6.0), layout="constrained")
    ax_solve, ax_first, ax_score = fig.subplots(1, 3, width_ratios=[1.2, 1.2, 1.0])
    counts = [row["seeds"] for rows in data.cells.values() for row in rows]
    _scaling_panel(ax_solve, data, "solved", offsets)
    _scaling_panel(ax_first, data, "success", offsets)
    ax_solve.set_ylabel("episodes until < 90% bad episodes (log scale)")
    ax_solve.set_title("bsuite's scaling plot: episodes to bsuite's solution", fontsize=10)
    ax_first.set_ylabel("episode of the first success (log scale)")
    ax_first.set_title("episodes to the first success (return > 0.5)", fontsize=10)
    by_label = dict(zip(*reversed(ax_solve.get_legend_handles_labels()), strict=True))
    labels = names + [lb for lb in by_label if lb not in names]  # contestants first
    fig.legend([by_label[lb] for lb in labels], labels, loc="outside lower center", ncol=6,
               fontsize=7,
               title=f"mean over the seeds that reached it; {band_note(counts, 'bars')}",
               title_fontsize=7)  # fmt: skip

    x = np.arange(len(names))
    for i, name in enumerate(names):
        s, st = data.scores[name], _style(name, names)
        yerr = np.maximum([[s["mean"] - s["low"]], [s["high"] - s["mean"]]], 0.0)
        ax_score.bar(i, s["mean"], color=st["color"], alpha=0.75,
                     yerr=yerr if s["seeds"] > 1 else None, capsize=3)  # fmt: skip
        ax_score.annotate(f"{s['mean']:.2f}", (i, s["high"]), xytext=(0, 3),
                          textcoords="offset points", ha="center", fontsize=7)  # fmt: skip
    ax_score.set_xticks(x, [f"{n}\n(N <= {max(data.scores[n]['sizes'])})"
                            if max(data.scores[n]["sizes"]) < sizes[-1] else n
                            for n in names], rotation=45, ha="right", fontsize=7)  # fmt: skip
    ax_score.set_ylim(0.0, 1.1)
    ax_score.set_ylabel(f"bsuite score: fraction of sizes solved before 2^N + {FORGIVENESS}")
    note = band_note([s["seeds"] for s in data.scores.values()], "bars")
    ax_score.set_title(f"bsuite's score per contestant\n({note})", fontsize=9)
    ax_score.grid(alpha=0.3, axis="y")
    fig.suptitle(f"DeepSea (bsuite): optimism against dithering ({data.profile} profile, "
                 f"{data.seeds} seed(s); {data.source})", fontsize=10)  # fmt: skip
    return fig
