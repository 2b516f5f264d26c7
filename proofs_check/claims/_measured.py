"""Shared by the measured claims (the experimental statements of chapters 3, 5 and 6): their
evidence comes from the verdicts of a validation experiment (:mod:`deep.validate`), computed
from its records under the ledger's profile (``quick`` or ``full``).

The records live in the experiment's default directory (``$SIMLEMMA_RESULTS/validate/<name>/
<profile>``, ``results/`` by default): a later ``simlemma check`` loads them instead of
training again, and a killed one resumes. Several checks of one experiment share one
computation: the first takes a lock on the directory, the others wait and load its records.
Without torch, a measured claim is "not checkable here".
"""

from __future__ import annotations

import fcntl
import importlib.util
import os
from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from ..ledger import Evidence, Profile

__all__ = ["measured_evidence"]


@contextmanager
def _locked(directory: Path):
    directory.mkdir(parents=True, exist_ok=True)
    with open(directory / ".lock", "w") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def _summary(experiment: str, profile: str) -> dict[str, Any]:
    from deep.validate.runner import default_out, validate

    out = default_out(experiment, profile)
    with _locked(out):  # two local workers: the runs are independent, one torch thread each
        return validate(experiment, profile, out=out, jobs=min(2, os.cpu_count() or 1)).summary


def measured_evidence(
    experiment: str, profile: Profile, select: Callable[[dict[str, Any]], bool]
) -> Evidence:
    """Evidence from the verdicts of ``experiment`` that ``select`` picks (a verdict dict ->
    bool): ``details["reproduced"]`` is whether all of them are reproduced (``None`` when the
    experiment cannot run here)."""
    if importlib.util.find_spec("torch") is None:
        return Evidence(kind="measurement", passed=True,
                        summary="needs torch (pip install -e '.[deep]'): not measured here",
                        details={"reproduced": None, "experiment": experiment})  # fmt: skip
    summary = _summary(experiment, profile.name)
    chosen = [v for v in summary["verdicts"] if select(v)]
    if not chosen:
        return Evidence(kind="measurement", passed=False,
                        summary=f"no verdict of {experiment} matches this claim",
                        details={"reproduced": False, "experiment": experiment})  # fmt: skip
    reproduced = all(v["passed"] for v in chosen)

    def fmt(x: Any) -> str:
        return f"{x:.3g}" if isinstance(x, float) else str(x)

    text = "; ".join(
        f"{v['verdict']}: " + ", ".join(f"{k} {fmt(x)}" for k, x in v["numbers"].items())
        for v in chosen
    )
    return Evidence(
        kind="measurement",
        passed=True,
        summary=f"{experiment} ({summary['profile']} profile, {summary['seeds']} seed(s)): "
        + text,
        instances=summary["runs"],
        details={"reproduced": reproduced, "experiment": experiment,
                 "profile": summary["profile"], "verdicts": chosen},
    )  # fmt: skip
