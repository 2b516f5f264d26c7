r"""``vmi-vs-bbe`` (thesis Figure 6.1 analog): the mean return over training against the bonus
scale kappa for BBE and VMI, per novelty module, clipping on (the thesis's setting) and off; and
the largest ``max Q / V_MAX`` of each run, with the bound VMI's targets respect (1, Eq. 6.4-6.5)
drawn on the same axes.

The curves are recomputed from the records (one per configuration and seed), not read from the
summary: the return of each (novelty, rule, clipping, kappa) cell is the mean over its seeds with
the 95% percentile-bootstrap interval of :func:`.validation.mean_band`. The figure uses whatever
kappa grid the records hold (the full profile's now stops at 100).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .validation import band_note, load_validation, mean_band

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["NOCLIP_OFFSET", "VmiVsBbeData", "curves_of", "plot_validate_vmi_vs_bbe",
           "same_as_clipped", "validate_vmi_vs_bbe_data"]


@dataclass(frozen=True, eq=False)
class VmiVsBbeData:
    """The curves of the records, the summary's verdicts, and where the records came from.

    Attributes
    ----------
    curves : dict of str -> list of dict
        ``"<novelty>/<rule>/<clip|noclip>"`` -> one row per kappa, in increasing kappa:
        ``kappa``; ``return``, ``return_low``, ``return_high`` (the mean return over training,
        mean over seeds and its 95% bootstrap interval, :func:`.validation.mean_band`; equal
        with one seed); ``seeds`` (how many); ``max_q_over_v_max`` (the largest over seeds).
    verdicts : list of dict
        The summary's verdicts, as stored.
    profile : str
    seeds : int
        The number of distinct seeds in the records.
    source : str
    """

    curves: dict[str, list[dict[str, Any]]]
    verdicts: list[dict[str, Any]]
    profile: str
    seeds: int
    source: str


def validate_vmi_vs_bbe_data(out: str | Path | None = None) -> VmiVsBbeData:
    """From the records in ``out`` (else stored full, else stored quick, else the quick
    profile computed now)."""
    records, summary, source = load_validation("vmi-vs-bbe", out)
    return VmiVsBbeData(curves=curves_of(records), verdicts=summary["verdicts"],
                        profile=summary["profile"],
                        seeds=len({r["config"]["seed"] for r in records}),
                        source=source)  # fmt: skip


def curves_of(records: list[dict[str, Any]]) -> dict[str, list[dict[str, Any]]]:
    """:attr:`VmiVsBbeData.curves` of ``records``: per (novelty, rule, clipping), the seeds'
    ``mean_return`` at each kappa, reduced by :func:`.validation.mean_band` (one call per curve
    on the ``(n_seeds, K)`` array when every kappa has the same seeds, else one per kappa)."""
    cells: dict[str, dict[float, dict[int, dict[str, Any]]]] = {}
    for r in records:
        c = r["config"]
        key = f"{c['novelty']}/{c['rule']}/{'clip' if c['clip'] else 'noclip'}"
        cells.setdefault(key, {}).setdefault(float(c["kappa"]), {})[int(c["seed"])] = r
    curves: dict[str, list[dict[str, Any]]] = {}
    for key in sorted(cells):
        by_kappa = cells[key]
        kappas = sorted(by_kappa)
        returns = [[by_kappa[k][s]["mean_return"] for s in sorted(by_kappa[k])] for k in kappas]
        if len({tuple(sorted(by_kappa[k])) for k in kappas}) == 1:
            mean, low, high = mean_band(np.array(returns, dtype=np.float64).T, axis=0)
        else:
            mean, low, high = (np.array(b) for b in zip(*(mean_band(x) for x in returns),
                                                        strict=True))
        curves[key] = [{"kappa": k, "return": float(mean[i]), "return_low": float(low[i]),
                        "return_high": float(high[i]), "seeds": len(by_kappa[k]),
                        "max_q_over_v_max": max(float(r["max_q_over_v_max"])
                                                for r in by_kappa[k].values())}
                       for i, k in enumerate(kappas)]  # fmt: skip
    return curves


#: The "not clipped" curves are drawn at ``kappa * NOCLIP_OFFSET`` with hollow markers, so that
#: where they equal the clipped curves (VMI's always do: its targets never exceed V_MAX, so
#: there is nothing to clip) both stay visible; the figure's title says so.
NOCLIP_OFFSET = 1.15


def same_as_clipped(curves: dict[str, list[dict[str, Any]]]) -> set[str]:
    """The ``.../noclip`` keys of ``curves`` whose every point (kappa, return, its interval and
    ``max_q_over_v_max``) equals that of the ``.../clip`` curve of the same novelty and rule."""
    fields = ("kappa", "return", "return_low", "return_high", "max_q_over_v_max")
    out = set()
    for key, pts in curves.items():
        if key.endswith("/noclip"):
            twin = curves.get(key[: -len("noclip")] + "clip")
            if twin is not None and [[p[f] for f in fields] for p in pts] == [
                    [p[f] for f in fields] for p in twin]:  # fmt: skip
                out.add(key)
    return out


def plot_validate_vmi_vs_bbe(data: VmiVsBbeData) -> Figure:
    """Return over kappa (mean over seeds with its bootstrap bars) and the largest
    ``max Q / V_MAX``, per novelty module; the "not clipped" curves are dashed, hollow and
    drawn at ``kappa *`` :data:`NOCLIP_OFFSET`, and labelled "same as clipped" where they are
    (:func:`same_as_clipped`)."""
    from matplotlib.figure import Figure

    modules = sorted({k.split("/")[0] for k in data.curves})
    identical = same_as_clipped(data.curves)
    fig = Figure(figsize=(11, 3.6 * len(modules)), layout="constrained")
    axes = fig.subplots(len(modules), 2, squeeze=False)
    style = {"bbe": {"color": "tab:red", "marker": "o"}, "vmi": {"color": "tab:blue",
                                                                 "marker": "s"}}  # fmt: skip
    for row, module in zip(axes, modules, strict=True):
        for key, pts in sorted(data.curves.items()):
            nov, rule, clip = key.split("/")
            if nov != module:
                continue
            clipped = clip == "clip"
            k = [p["kappa"] * (1.0 if clipped else NOCLIP_OFFSET) for p in pts]
            ls = "-" if clipped else "--"
            label = f"{rule.upper()}, {'clipped' if clipped else 'not clipped'}"
            if key in identical:
                label += " (same as clipped)"
            marks = {} if clipped else {"markerfacecolor": "white", "markersize": 7,
                                        "markeredgewidth": 1.5}  # fmt: skip
            ret = np.array([p["return"] for p in pts])
            band = np.array([[p["return_low"] for p in pts], [p["return_high"] for p in pts]])
            yerr = (np.maximum(np.stack([ret - band[0], band[1] - ret]), 0.0)
                    if data.seeds > 1 else None)  # fmt: skip
            row[0].errorbar(k, ret, yerr=yerr, linestyle=ls, capsize=2, label=label,
                            **style[rule], **marks)  # fmt: skip
            row[1].plot(k, [p["max_q_over_v_max"] for p in pts], linestyle=ls, label=label,
                        **style[rule], **marks)  # fmt: skip
        row[1].axhline(1.0, color="black", linestyle="--", linewidth=1,
                       label="V_MAX (VMI's bound, Eq. 6.4-6.5)")  # fmt: skip
        for ax in row:
            ax.set_xscale("log")
            ax.set_xlabel("bonus scale kappa (VMI: lambda = kappa / (gamma V_MAX), Eq. 6.5)")
            ax.grid(alpha=0.3)
        row[0].set_ylabel("mean return over training")
        row[1].set_ylabel("largest max_a Q / V_MAX")
        row[1].set_yscale("log")
        row[0].set_title(f"{module}: return (Figure 6.1 analog)")
        row[1].set_title(f"{module}: values against V_MAX")
        counts = [p["seeds"] for key, pts in data.curves.items()
                  if key.split("/")[0] == module for p in pts]  # fmt: skip
        row[0].legend(fontsize=7, title=f"mean over seeds; {band_note(counts, 'bars')}",
                      title_fontsize=7)  # fmt: skip
        row[1].legend(fontsize=7)
    fig.suptitle(f"VMI vs BBE on a combination lock ({data.profile} profile, {data.seeds} "
                 f"seed(s); {data.source})\n'not clipped' points (dashed, hollow) are drawn at "
                 f"{NOCLIP_OFFSET:g} x kappa so that they stay visible where they equal the "
                 "clipped ones", fontsize=9)  # fmt: skip
    return fig
