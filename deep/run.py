"""One configuration and seed to a record: :func:`run` (one torch thread, atomic JSON).

The record (:class:`deep.dqn.DQNRecord`) holds everything the run measured and nothing that
depends on the machine: wall-clock timings are returned apart (and written to a separate
``.timing.json`` file when asked), so the same command twice gives byte-identical records.
``config.env`` may be any registered gymnasium id with ``Discrete`` actions and ``Box``
observations (:mod:`deep.gym_ids`), not only a name of :data:`deep.envs.ENVIRONMENTS`.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from tabular.sweep import write_atomic

from .dqn import DQNConfig, DQNRecord, train
from .gym_ids import available, check_v_max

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
    (the timings), ``name`` built from the environment (a ``/`` of a gymnasium namespace
    written ``--``), rule, novelty, kappa and seed. A gymnasium id is made available to
    :func:`deep.dqn.train` for the run (:func:`deep.gym_ids.available`); a rule that needs
    V_MAX there needs ``config.v_max`` (:func:`deep.gym_ids.check_v_max`).
    """
    timings: dict[str, float] = {}
    if not isinstance(config, DQNConfig):
        raise TypeError(f"config must be a DQNConfig, got {type(config).__name__}")
    with available(config.env, env_kwargs=config.env_kwargs):
        check_v_max(config.env, config.rule, config.clip, config.v_max,
                    env_kwargs=config.env_kwargs)  # fmt: skip
        record = train(config, progress=progress, timings=timings)  # one thread, inside train
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        env = config.env.replace("/", "--")
        name = (f"{env}__{config.rule}__{config.novelty or 'none'}__kappa{config.kappa:g}"
                f"{'__clip' if config.clip else ''}__seed{config.seed}")  # fmt: skip
        write_atomic(out / f"{name}.json", record_json(record))
        write_atomic(out / f"{name}.timing.json", json.dumps(timings, indent=1) + "\n")
    return record, timings
