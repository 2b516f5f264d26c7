"""Shared by the measured claims (the experimental statements of chapters 3, 5 and 6): their
evidence comes from the verdicts of a validation experiment (:mod:`deep.validate`), computed
from its records under the ledger's profile (``quick`` or ``full``).

The records live in the experiment's default directory (``$SIMLEMMA_RESULTS/validate/<name>/
<profile>``, ``results/`` by default): a later ``simlemma check`` loads them instead of
training again, and a killed one resumes. Under the quick profile a claim reads the committed
full profile (10 seeds) when all its records are there and were produced by the current code
(:func:`deep.validate.runner.stored_summary`: read only): that is the measurement of record,
and the quick profile's one-seed runs, whose tested claims can only be inconclusive, are
trained only when it is missing or stale. Several checks of one experiment share one
computation: the first takes a lock on the directory, the others wait and load its records.
Without torch, a measured claim is "not checkable here".

Records are keyed by the training code too (:func:`deep.validate.runner.code_fingerprint`).
The quick profile's records (git-ignored) are recomputed when the code changed. The full
profile's records are committed: a ``simlemma check`` never rewrites them, so when they were
produced by other code the claim is "not checkable here", with evidence that says which code
produced them, which code is current, and the command that refreshes them; it neither
retrains nor reuses them.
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


#: Profiles whose records are computed by the ledger when missing or produced by other code
#: (git-ignored); the records of the others are committed and only read.
RECOMPUTED_PROFILES = ("quick",)


def _summary(experiment: str, profile: str) -> dict[str, Any]:
    """The summary the claim reads: under a recomputed profile, the committed full profile's
    when its records are complete and were produced by the current code (the measurement of
    record, 10 seeds; read, never rewritten), else the profile's own, trained if needed."""
    from deep.validate.runner import default_out, stored_summary, validate

    if profile in RECOMPUTED_PROFILES:
        of_record = stored_summary(experiment, "full")
        if of_record is not None:
            return of_record
    out = default_out(experiment, profile)
    with _locked(out):  # two local workers: the runs are independent, one torch thread each
        return validate(experiment, profile, out=out, jobs=min(2, os.cpu_count() or 1)).summary


def _stale(experiment: str, profile: str) -> str | None:
    """What is stale about the stored records of a committed profile (``None``: nothing)."""
    if profile in RECOMPUTED_PROFILES:
        return None
    from deep.validate.runner import default_out, stale_records

    stale = stale_records(experiment, default_out(experiment, profile))
    return None if stale is None else stale.describe(experiment, profile)


def measured_evidence(
    experiment: str, profile: Profile, select: Callable[[dict[str, Any]], bool]
) -> Evidence:
    """Evidence from the verdicts of ``experiment`` that ``select`` picks (a verdict dict ->
    bool): ``details["verdict"]`` is their combined verdict (:func:`deep.validate.base.combine`)
    and ``details["reproduced"]`` whether it is "reproduced" (``None`` when the experiment
    cannot run here)."""
    if importlib.util.find_spec("torch") is None:
        return Evidence(kind="measurement", passed=True,
                        summary="needs torch (pip install -e '.[deep]'): not measured here",
                        details={"reproduced": None, "experiment": experiment})  # fmt: skip
    stale = _stale(experiment, profile.name)
    if stale is not None:  # committed records of other code: neither retrain nor reuse them
        return Evidence(kind="measurement", passed=True, summary=f"not measured: {stale}",
                        details={"reproduced": None, "experiment": experiment,
                                 "profile": profile.name, "stale": stale})  # fmt: skip
    summary = _summary(experiment, profile.name)
    chosen = [v for v in summary["verdicts"] if select(v)]
    if not chosen:
        return Evidence(kind="measurement", passed=False,
                        summary=f"no verdict of {experiment} matches this claim",
                        details={"reproduced": False, "experiment": experiment})  # fmt: skip
    from deep.validate.base import REPRODUCED, combine

    verdict = combine([v["verdict"] for v in chosen])
    reproduced = verdict == REPRODUCED

    def fmt(x: Any) -> str:
        if isinstance(x, dict):
            return "{" + ", ".join(f"{k}: {fmt(v)}" for k, v in x.items()) + "}"
        if isinstance(x, list):
            return "[" + ", ".join(fmt(v) for v in x) + "]"
        return f"{x:.3g}" if isinstance(x, float) else str(x)

    def item(k: str, x: Any) -> str:
        if k == "interval" and isinstance(x, dict):  # a pre-registered test's interval
            if x.get("low") is None:
                return f"estimate {fmt(x.get('estimate'))} (no interval: one seed)"
            return (f"estimate {fmt(x['estimate'])}, {x['confidence']:.0%} interval "
                    f"[{fmt(x['low'])}, {fmt(x['high'])}]")  # fmt: skip
        return f"{k} {fmt(x)}"

    # per-seed values stay in summary.json: the evidence line gives what decided the verdict
    text = "; ".join(
        f"{v['verdict']}: " + ", ".join(item(k, x) for k, x in v["numbers"].items()
                                        if not k.endswith("_per_seed"))
        for v in chosen
    )
    return Evidence(
        kind="measurement",
        passed=True,
        summary=f"{experiment} ({summary['profile']} profile, {summary['seeds']} seed(s)): "
        + text,
        instances=summary["runs"],
        details={"reproduced": reproduced, "verdict": verdict, "experiment": experiment,
                 "profile": summary["profile"], "verdicts": chosen},
    )  # fmt: skip
