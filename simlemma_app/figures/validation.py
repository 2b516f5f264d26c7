"""The figures of the validation experiments (``simlemma validate``): where their records come
from, and one entry point that draws an experiment's figure next to its records.

:func:`load_validation` reads the stored records of an experiment: ``out`` when given, else the
full profile's directory when it holds a summary, else the quick profile's; with none stored, it
runs the quick profile and stores it there (so the next call loads it).
:func:`write_validation_figure` draws the experiment's figure (its module in this package,
registered in :data:`VALIDATION_FIGURES`) and saves it as ``<out>/<name>.png``.
"""

from __future__ import annotations

import importlib
import json
import os
from pathlib import Path
from typing import Any

from ._common import save_atomically

__all__ = ["VALIDATION_FIGURES", "load_validation", "write_validation_figure"]

#: Experiment name -> (figure module, compute function, plot function).
VALIDATION_FIGURES = {
    "cfn-counts": ("validate_cfn_counts", "validate_cfn_counts_data", "plot_validate_cfn_counts"),
    "vmi-vs-bbe": ("validate_vmi_vs_bbe", "validate_vmi_vs_bbe_data", "plot_validate_vmi_vs_bbe"),
    "doie-coverage": ("validate_doie_coverage", "validate_doie_coverage_data",
                      "plot_validate_doie_coverage"),
    "fitted-q": ("validate_fitted_q", "validate_fitted_q_data", "plot_validate_fitted_q"),
}  # fmt: skip


def load_validation(
    name: str, out: str | Path | None = None
) -> tuple[list[dict[str, Any]], dict[str, Any], str]:
    """``(records, summary, source)`` of experiment ``name`` (see the module docstring)."""
    from deep.validate.runner import default_out, validate

    candidates = [Path(out)] if out is not None else [default_out(name, "full"),
                                                      default_out(name, "quick")]  # fmt: skip
    for d in candidates:
        if (d / "summary.json").is_file():
            summary = json.loads((d / "summary.json").read_text())
            from deep.validate.base import get

            exp = get(name)
            ids = [c["id"] for c in exp.configs(summary["profile"], summary["seeds"])]
            records = [json.loads((d / "records" / f"{i}.json").read_text()) for i in ids]
            return records, summary, str(d)
    res = validate(name, "quick", jobs=min(2, os.cpu_count() or 1))  # stored: reused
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
