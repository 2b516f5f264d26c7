r"""The ``fitted-q`` validation experiment (:mod:`deep.validate.fitted_q`): the network's
``Q`` against the tabular fixed point of the same rule, and the distance over the FQI rounds
per setting (environment, rule and its parameter): the mean over the setting's seeds with the
95% percentile-bootstrap interval of :func:`.validation.mean_band`.

The figure is a function of the experiment's stored records (bsuite's habit): the full
profile's if ``results/validate/fitted-q/full/summary.json`` exists, else the quick one's,
else a quick run computed on the spot (not written).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ._common import REFERENCE_STYLE, readonly
from .validation import band_note, experiment_root, find_validation, mean_band, quick_run

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = [
    "ValidateFittedQData",
    "validate_fitted_q_data",
    "plot_validate_fitted_q",
]

#: Colour of each rule (the verdict order of the experiment).
RULE_COLORS = {"plain": "0.3", "bbe": "tab:red", "vmi": "tab:blue", "doie": "tab:green"}


@dataclass(frozen=True, eq=False)
class ValidateFittedQData:
    r"""Every run's network and tabular values and its distance curve, in units of V_MAX.

    Attributes
    ----------
    source : str
        Where the records came from: ``"full"``, ``"quick"`` (stored) or ``"computed"``.
    ids, rules : tuple of str
        Each run's id and rule, in record order.
    q_network, q_tabular : tuple of (S * A,) ndarray
        ``Q / V_MAX`` of each run's network after training and of the tabular fixed point.
    curves : tuple of (K,) ndarray
        ``||Q_net - Q_tab||_inf / V_MAX`` after each FQI round, per run.
    settings, setting_rules : tuple of str
        Each setting (``"<env> <rule> <parameter>"``, e.g. ``"combolock bbe kappa=0.1"``, in
        order of first appearance) and its rule.
    setting_seeds : tuple of int
        How many runs (seeds) each setting has.
    curve_mean, curve_low, curve_high : tuple of (K,) ndarray
        Per setting, ``curves`` reduced over its seeds: the mean and its 95% bootstrap
        interval (:func:`.validation.mean_band`; all three equal with one seed).
    criterion : float
        The experiment's pass threshold on the final distance.
    verdicts : tuple of dict
        The summary's verdicts (claim, verdict, numbers), as stored or computed.
    """

    source: str
    ids: tuple[str, ...]
    rules: tuple[str, ...]
    q_network: tuple[np.ndarray, ...]
    q_tabular: tuple[np.ndarray, ...]
    curves: tuple[np.ndarray, ...]
    settings: tuple[str, ...]
    setting_rules: tuple[str, ...]
    setting_seeds: tuple[int, ...]
    curve_mean: tuple[np.ndarray, ...]
    curve_low: tuple[np.ndarray, ...]
    curve_high: tuple[np.ndarray, ...]
    criterion: float
    verdicts: tuple[dict[str, Any], ...]


def _stored(root: Path) -> tuple[str, list[dict[str, Any]], dict[str, Any]] | None:
    """``(profile, records, summary)`` under ``root`` (:func:`.validation.find_validation`)."""
    found = find_validation(root)
    return None if found is None else (found[1], found[2], found[3])


def validate_fitted_q_data(root: str | os.PathLike[str] | None = None) -> ValidateFittedQData:
    """Load the ``fitted-q`` records under ``root`` (a run directory, else ``<root>/full`` if
    its ``summary.json`` exists, else ``<root>/quick``; default the experiment's results
    directory), or run the quick profile without writing
    (:func:`deep.validate.runner.validate`).

    Returns
    -------
    ValidateFittedQData
    """
    from deep.validate.fitted_q import CRITERION, _setting
    if root is None:  # $SIMLEMMA_RESULTS/validate/fitted-q
        root = experiment_root("fitted-q")
    found = _stored(Path(root))
    if found is None:
        result = quick_run("fitted-q")
        source, records, summary = "computed", result.records, result.summary
    else:
        source, records, summary = found
    if not records:
        raise ValueError(f"no fitted-q records found under {str(root)!r} ({source} profile)")
    groups: dict[str, list[dict[str, Any]]] = {}
    for r in records:
        c = r["config"]
        groups.setdefault(f"{c['env']} {c['rule']} {_setting(c)}".strip(), []).append(r)
    bands = []
    for name, rs in groups.items():
        lengths = {len(r["sup_over_v_max_curve"]) for r in rs}
        if len(lengths) != 1:
            raise ValueError(f"the runs of setting {name!r} have distance curves of lengths "
                             f"{sorted(lengths)}, expected one length")  # fmt: skip
        bands.append(mean_band([r["sup_over_v_max_curve"] for r in rs], axis=0))
    return ValidateFittedQData(
        source=source,
        ids=tuple(r["config"]["id"] for r in records),
        rules=tuple(r["config"]["rule"] for r in records),
        q_network=tuple(readonly(np.ravel(r["q_network"]) / r["v_max"]) for r in records),
        q_tabular=tuple(readonly(np.ravel(r["q_tabular"]) / r["v_max"]) for r in records),
        curves=tuple(readonly(r["sup_over_v_max_curve"]) for r in records),
        settings=tuple(groups),
        setting_rules=tuple(rs[0]["config"]["rule"] for rs in groups.values()),
        setting_seeds=tuple(len(rs) for rs in groups.values()),
        curve_mean=tuple(readonly(b[0]) for b in bands),
        curve_low=tuple(readonly(b[1]) for b in bands),
        curve_high=tuple(readonly(b[2]) for b in bands),
        criterion=float(CRITERION),
        verdicts=tuple(summary.get("verdicts", [])),
    )


def plot_validate_fitted_q(data: ValidateFittedQData) -> Figure:
    r"""Left: every pair's network ``Q / V_MAX`` against the tabular fixed point of the same
    rule, one colour per rule, with the identity line (the tabular answer) and ``V_MAX``.
    Right: :math:`\|Q_\theta - Q_{tab}\|_\infty / V_{MAX}` after each FQI round, per setting
    the mean over its seeds with a band of 95% bootstrap interval (none with one seed), with
    the pass criterion."""
    from ._common import new_figure

    fig, (left, right) = new_figure(11.0, 4.6)
    seen: set[str] = set()
    lo, hi = 0.0, 1.0
    order = list(RULE_COLORS) + sorted(set(data.rules) - set(RULE_COLORS))
    runs = sorted(range(len(data.ids)), key=lambda i: order.index(data.rules[i]))
    for i in runs:  # grouped by rule, in the verdicts' order
        rule, qn, qt = data.rules[i], data.q_network[i], data.q_tabular[i]
        color = RULE_COLORS.get(rule, "tab:purple")
        label = None if rule in seen else rule
        seen.add(rule)
        left.plot(qt, qn, linestyle="none", marker="o", markersize=3, alpha=0.6, color=color,
                  label=label)  # fmt: skip
        lo = min(lo, float(qt.min()), float(qn.min()))
        hi = max(hi, float(qt.max()), float(qn.max()))
    seen.clear()
    settings = sorted(range(len(data.settings)), key=lambda j: order.index(data.setting_rules[j]))
    for j in settings:
        rule, mean = data.setting_rules[j], data.curve_mean[j]
        color = RULE_COLORS.get(rule, "tab:purple")
        label = None if rule in seen else rule
        seen.add(rule)
        rounds = np.arange(1, len(mean) + 1)
        right.plot(rounds, np.maximum(mean, 1e-12), color=color, linewidth=0.8, alpha=0.7,
                   label=label)  # fmt: skip
        if data.setting_seeds[j] > 1:
            right.fill_between(rounds, np.maximum(data.curve_low[j], 1e-12),
                               np.maximum(data.curve_high[j], 1e-12), color=color, alpha=0.15,
                               linewidth=0)  # fmt: skip
    pad = 0.03 * (hi - lo)
    ends = [lo - pad, hi + pad]
    left.plot(ends, ends, color="black", linewidth=1.0, label="tabular fixed point (identity)")
    left.axhline(1.0, label=r"$V_{MAX}$", **REFERENCE_STYLE)
    left.axvline(1.0, **REFERENCE_STYLE)
    left.set_xlim(*ends)
    left.set_ylim(*ends)
    left.set_xlabel(r"tabular $Q(s, a) / V_{MAX}$ (same rule, empirical model)")
    left.set_ylabel(r"network $Q_\theta(s, a) / V_{MAX}$ after FQI")
    left.set_title(f"every pair of {len(data.ids)} runs ({data.source} profile)")
    left.legend(loc="upper left", fontsize="small")

    right.axhline(data.criterion, color="black", linestyle="--", linewidth=1.0,
                  label=f"criterion {data.criterion:g}")  # fmt: skip
    right.set_yscale("log")
    right.set_xlabel("FQI round (target-network update)")
    right.set_ylabel(r"$\|Q_\theta - Q_{tab}\|_\infty / V_{MAX}$")
    right.set_title("distance to the tabular fixed point")
    right.legend(loc="upper right", fontsize="small",
                 title=f"mean per setting; {band_note(data.setting_seeds)}",
                 title_fontsize="small")  # fmt: skip
    return fig
