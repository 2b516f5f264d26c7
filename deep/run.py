"""One configuration and seed to a record: :func:`run` (one torch thread, atomic JSON).

The record (:class:`deep.dqn.DQNRecord`) holds everything the run measured and nothing that
depends on the machine: wall-clock timings are returned apart (and written to a separate
``.timing.json`` file when asked), so the same command twice gives byte-identical records.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

from .dqn import DQNConfig, DQNRecord, train

__all__ = ["run", "write_json_atomic", "record_json"]


def record_json(record: DQNRecord) -> str:
    """The record as canonical JSON (sorted keys, fixed float formatting by ``json``)."""
    return json.dumps(record.to_dict(), indent=1, sort_keys=True) + "\n"


def write_json_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` atomically (temporary file in the same folder, then
    ``os.replace``), with the file mode the user's umask gives."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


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
        write_json_atomic(out / f"{name}.json", record_json(record))
        write_json_atomic(out / f"{name}.timing.json", json.dumps(timings, indent=1) + "\n")
    return record, timings
