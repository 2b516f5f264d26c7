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
