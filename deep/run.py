"""One configuration and seed to a record: :func:`run` (one torch thread, atomic JSON).

The record (:class:`deep.dqn.DQNRecord`) holds everything the run measured and nothing that
depends on the machine: wall-clock timings are returned apart (and written to a separate
``.timing.json`` file when asked), so the same command twice gives byte-identical records.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from tabular.sweep import write_atomic

from .dqn import DQNConfig, DQNRecord, train

__all__ = ["run", "record_json"]


def record_json(record: DQNRecord) -> str:
    """The record as canonical JSON (sorted keys, fixed float formatting by ``json``)."""
    return json.dumps(record.to_dict(), indent=1, sort_keys=True) + "\n"


def run(
    config: DQNConfig,
    *,
    out: str | os.PathLike[str] | None = None,
    progress: Any = None,
) -> tuple[DQNRecord, dict[str, float]]:
    """Train ``config`` with one torch thread; returns ``(record, timings)``.

    With ``out`` (a directory), writes ``<name>.json`` (the record) and ``<name>.timing.json``
    (the timings), ``name`` built from the rule, novelty, kappa and seed.
    """
    timings: dict[str, float] = {}
    record = train(config, progress=progress, timings=timings)  # one thread, inside train
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        name = (f"{config.env}__{config.rule}__{config.novelty or 'none'}__kappa{config.kappa:g}"
                f"{'__clip' if config.clip else ''}__seed{config.seed}")  # fmt: skip
        write_atomic(out / f"{name}.json", record_json(record))
        write_atomic(out / f"{name}.timing.json", json.dumps(timings, indent=1) + "\n")
    return record, timings
