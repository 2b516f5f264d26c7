"""Run one validation experiment: records through :func:`tabular.sweep.run_sweep`, then the
summary and the CSV, all written atomically and byte-identically for the same command.

Layout of ``out`` (default ``results/validate/<name>/<profile>``)::

    records/<id>.json     one per configuration and seed (resumable)
    summary.json          every measured quantity and every verdict, with the claim it tests
    <name>.csv            the experiment's flat rows
"""

from __future__ import annotations

import csv
import io
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tabular.sweep import canonical_json, run_sweep, write_atomic

from .base import PROFILES, get

__all__ = ["ValidationResult", "default_out", "validate", "rows_csv"]


@dataclass(frozen=True, eq=False)
class ValidationResult:
    """The summary (measured quantities and verdicts), the records, and what was run."""

    summary: dict[str, Any]
    records: list[dict[str, Any]]
    ran: int
    loaded: int
    out: Path | None


#: Environment variable naming the results directory (default ``results``, relative to the
#: working directory).
RESULTS_ENV = "SIMLEMMA_RESULTS"


def default_out(name: str, profile: str) -> Path:
    """``$SIMLEMMA_RESULTS/validate/<name>/<profile>`` (``results/validate/...`` by default)."""
    return Path(os.environ.get(RESULTS_ENV) or "results") / "validate" / name / profile


def rows_csv(rows: list[dict[str, Any]]) -> str:
    """CSV text of ``rows`` (columns in first-seen order; floats by ``repr``)."""
    cols: list[str] = []
    for r in rows:
        cols += [k for k in r if k not in cols]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    return buf.getvalue()


def validate(
    name: str,
    profile: str = "quick",
    *,
    seeds: int | None = None,
    out: str | os.PathLike[str] | None = None,
    write: bool = True,
    jobs: int = 1,
    backend: str = "loky",
    scheduler: str | None = None,
    client: Any = None,
    progress: Any = None,
) -> ValidationResult:
    """Run experiment ``name`` under ``profile`` with ``seeds`` seeds (default: the
    experiment's for the profile); with ``write`` (default), records, summary and CSV go to
    ``out`` (default :func:`default_out`), and finished records there are reused."""
    exp = get(name)
    if profile not in PROFILES:
        raise ValueError(f"profile = {profile!r} is not one of {list(PROFILES)}")
    if seeds is None:
        seeds = exp.default_seeds[profile]
    if isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1:
        raise ValueError(f"seeds = {seeds!r} must be a positive integer")
    configs = exp.configs(profile, seeds)
    out_dir = (Path(out) if out is not None else default_out(name, profile)) if write else None
    if out_dir is not None and out_dir.exists() and not out_dir.is_dir():
        raise ValueError(f"out = {str(out_dir)!r} exists and is not a directory")
    tasks = [(c["id"], c) for c in configs]
    outcome = run_sweep(exp.run, tasks, out=None if out_dir is None else out_dir / "records",
                        jobs=jobs, backend=backend, scheduler=scheduler, client=client,
                        progress=progress)  # fmt: skip
    measured = exp.summarize(outcome.records, profile)
    summary = {
        "experiment": exp.name,
        "title": exp.title,
        "claim": exp.claim,
        "criterion": exp.criterion,
        "fairness": exp.fairness,
        "profile": profile,
        "seeds": seeds,
        "runs": len(outcome.records),
        **measured,
    }
    summary = json.loads(canonical_json(summary))  # as stored: tuples become lists
    if out_dir is not None:
        write_atomic(out_dir / "summary.json", canonical_json(summary))
        write_atomic(out_dir / f"{exp.name}.csv", rows_csv(exp.rows(outcome.records)))
    return ValidationResult(summary=summary, records=outcome.records, ran=outcome.ran,
                            loaded=outcome.loaded, out=out_dir)  # fmt: skip
