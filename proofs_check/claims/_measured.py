"""Shared by the measured claims (the experimental statements of chapters 3, 5 and 6): their
evidence comes from the verdicts of a validation experiment (:mod:`deep.validate`).

**The measurement of record** is the committed full profile of the experiment (10 seeds,
``$SIMLEMMA_RESULTS/validate/<name>/full``, ``results/`` by default), under either ledger
profile. A claim reads its stored ``summary.json`` through
:func:`deep.validate.runner.read_summary`: JSON and a hash of the training code's source
files, nothing else, so it needs no torch, no bsuite and no training, and gives the same
status on every machine. It is used only when the records beside it were produced by the
current code (:func:`deep.validate.runner.code_fingerprint`) and it summarizes all of them.

When they are missing or stale the claim is "not checkable here", and its evidence says why
(which code produced the records, which code is current) and what refreshes them: ``simlemma
validate <name> --profile full``, or ``simlemma check --train`` (:attr:`Profile.train`), which
trains the ledger's profile of the experiment into its default directory (the quick profile's
records are git-ignored; several checks of one experiment share one computation: the first
takes a lock on the directory, the others wait and load its records). Without ``--train``
nothing is ever trained or written.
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

__all__ = ["measured_evidence", "TRAIN_HINT"]

#: What a claim whose records cannot be used suggests besides ``simlemma validate``.
TRAIN_HINT = "or `simlemma check --train` (needs torch) trains them here"


@contextmanager
def _locked(directory: Path):
    directory.mkdir(parents=True, exist_ok=True)
    with open(directory / ".lock", "w") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def _trained(experiment: str, profile: str) -> dict[str, Any]:
    """Train (or load, when fresh) ``profile``'s records of ``experiment`` into its default
    directory and return their summary (only under :attr:`Profile.train`)."""
    from deep.validate.runner import default_out, validate

    out = default_out(experiment, profile)
    with _locked(out):  # two local workers: the runs are independent, one torch thread each
        return validate(experiment, profile, out=out, jobs=min(2, os.cpu_count() or 1)).summary


def _unmeasured(experiment: str, why: str, **details: Any) -> Evidence:
    """Evidence of a claim that is not checkable here, saying why."""
    return Evidence(kind="measurement", passed=True, summary=f"not measured: {why}",
                    details={"reproduced": None, "experiment": experiment, "reason": why,
                             **details})  # fmt: skip


def measured_evidence(
    experiment: str, profile: Profile, select: Callable[[dict[str, Any]], bool]
) -> Evidence:
    """Evidence from the verdicts of ``experiment`` that ``select`` picks (a verdict dict ->
    bool): ``details["verdict"]`` is their combined verdict (:func:`deep.validate.base.combine`)
    and ``details["reproduced"]`` whether it is "reproduced" (``None`` when the experiment
    cannot run here)."""
    from deep.validate.runner import read_summary

    stored = read_summary(experiment, "full")
    source = {"source": str(stored.out), "source_profile": "full",
              "fingerprint": stored.fingerprint, "machines": stored.machines}
    summary = stored.summary
    if summary is None and not profile.train:
        return _unmeasured(experiment, f"{stored.reason}; {TRAIN_HINT}", profile=profile.name,
                           stale=stored.reason, **source)  # fmt: skip
    if summary is None:
        from deep.validate import missing

        lacks = "torch" if importlib.util.find_spec("torch") is None else None
        hint = ("needs torch: pip install -e '.[deep]'" if lacks else missing(experiment))
        if hint is not None:
            return _unmeasured(experiment, f"{stored.reason}; training here {hint}",
                               profile=profile.name, **source)  # fmt: skip
        from deep.validate.runner import code_fingerprint, default_out

        summary = _trained(experiment, profile.name)
        source = {"source": str(default_out(experiment, profile.name)),
                  "source_profile": profile.name, "fingerprint": code_fingerprint(experiment),
                  "machines": None, "trained": True}  # fmt: skip
    chosen = [v for v in summary["verdicts"] if select(v)]
    if not chosen:
        return Evidence(kind="measurement", passed=False,
                        summary=f"no verdict of {experiment} matches this claim",
                        details={"reproduced": False, "experiment": experiment,
                                 **source})  # fmt: skip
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
    # several verdicts decide the claim: each is named by its own claim
    label = (lambda v: f"[{v['claim']}] ") if len(chosen) > 1 else (lambda v: "")
    text = "; ".join(
        label(v) + f"{v['verdict']}: " + ", ".join(item(k, x) for k, x in v["numbers"].items()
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
                 "profile": summary["profile"], "verdicts": chosen, **source},
    )  # fmt: skip
