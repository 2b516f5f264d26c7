r"""``vmi-vs-bbe`` (thesis Figure 6.1 analog): the mean return over training against the bonus
scale kappa for BBE and VMI, per novelty module, clipping on (the thesis's setting) and off; and
the largest ``max Q / V_MAX`` of each run, with the bound VMI's targets respect (1, Eq. 6.4-6.5)
drawn on the same axes.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .validation import load_validation

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["VmiVsBbeData", "validate_vmi_vs_bbe_data", "plot_validate_vmi_vs_bbe"]


@dataclass(frozen=True, eq=False)
class VmiVsBbeData:
    """The summary's curves (``"<novelty>/<rule>/<clip|noclip>"`` -> rows with ``kappa``,
    ``return``, ``se``, ``max_q_over_v_max``), its verdicts, and where the records came from."""

    curves: dict[str, list[dict[str, Any]]]
    verdicts: list[dict[str, Any]]
    profile: str
    seeds: int
    source: str


def validate_vmi_vs_bbe_data(out: str | Path | None = None) -> VmiVsBbeData:
    """From the records in ``out`` (else stored full, else stored quick, else the quick
    profile computed now)."""
    _, summary, source = load_validation("vmi-vs-bbe", out)
    return VmiVsBbeData(curves=summary["measured"]["curves"], verdicts=summary["verdicts"],
                        profile=summary["profile"], seeds=summary["seeds"],
                        source=source)  # fmt: skip


def plot_validate_vmi_vs_bbe(data: VmiVsBbeData) -> Figure:
    from matplotlib.figure import Figure

    modules = sorted({k.split("/")[0] for k in data.curves})
    fig = Figure(figsize=(11, 3.6 * len(modules)), layout="constrained")
    axes = fig.subplots(len(modules), 2, squeeze=False)
    style = {"bbe": {"color": "tab:red", "marker": "o"}, "vmi": {"color": "tab:blue",
                                                                 "marker": "s"}}  # fmt: skip
    for row, module in zip(axes, modules, strict=True):
        for key, pts in sorted(data.curves.items()):
            nov, rule, clip = key.split("/")
            if nov != module:
                continue
            k = [p["kappa"] for p in pts]
            ls = "-" if clip == "clip" else ":"
            label = f"{rule.upper()}, {'clipped' if clip == 'clip' else 'not clipped'}"
            ret = [p["return"] for p in pts]
            se = [p["se"] for p in pts]
            row[0].errorbar(k, ret, yerr=se, linestyle=ls, capsize=2, label=label,
                            **style[rule])  # fmt: skip
            row[1].plot(k, [p["max_q_over_v_max"] for p in pts], linestyle=ls, label=label,
                        **style[rule])  # fmt: skip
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
        row[0].legend(fontsize=7)
        row[1].legend(fontsize=7)
    fig.suptitle(f"VMI vs BBE on a combination lock ({data.profile} profile, {data.seeds} "
                 f"seed(s); {data.source})", fontsize=9)  # fmt: skip
    return fig
