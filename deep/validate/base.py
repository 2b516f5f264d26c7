"""What a validation experiment is: :class:`Experiment`, its :class:`Verdict` and the registry.

An experiment tests one or more experimental statements of the thesis (chapters 3, 5, 6) at a
scale that runs in minutes on a CPU. It says up front what the thesis claims, the pass criterion
it tests and why that criterion is fair at this scale, and then *computes* its verdicts from its
records: ``"reproduced at small scale"``, ``"not reproduced at small scale"`` or, for a claim
tested with an interval (:mod:`deep.validate.stats`) that straddles its criterion,
``"inconclusive at small scale"``, always with the numbers that decided it. A claim that does
not reproduce is a result, not a test to tune.

An experiment is four pure functions:

* ``configs(profile, seeds) -> list[dict]``: every run of the sweep, JSON-ready, each with a
  unique, file-name-safe ``"id"``;
* ``run(config) -> dict``: one run, a pure function of its configuration (one torch thread);
  the record holds ``"config"`` and everything measured (never a wall-clock time);
* ``summarize(records, profile) -> dict``: the measured quantities and the verdicts
  (``{"measured": {...}, "verdicts": [Verdict.to_dict(), ...]}``), from the records alone;
* ``rows(records) -> list[dict]``: flat rows for the CSV (one per run, or per run and bucket).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "EXPERIMENTS",
    "Experiment",
    "PROFILES",
    "REPRODUCED",
    "NOT_REPRODUCED",
    "INCONCLUSIVE",
    "VERDICTS",
    "Verdict",
    "combine",
    "get",
    "register",
]

#: The three verdicts a measured claim can earn (the ledger's measured statuses are the same
#: words, :class:`proofs_check.ledger.Status`).
REPRODUCED = "reproduced at small scale"
NOT_REPRODUCED = "not reproduced at small scale"
INCONCLUSIVE = "inconclusive at small scale"
VERDICTS = (REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE)
#: ``Verdict.passed`` of each verdict (``None``: the interval straddles the criterion).
_PASSED = {REPRODUCED: True, NOT_REPRODUCED: False, INCONCLUSIVE: None}
#: The profiles every experiment has: ``quick`` (CI-sized) and ``full`` (the README's table).
PROFILES = ("quick", "full")


@dataclass(frozen=True)
class Verdict:
    """One statement's verdict, with the numbers that decided it.

    ``passed`` is ``True`` (reproduced), ``False`` (not reproduced) or ``None``
    (inconclusive: the interval of a pre-registered test straddles its criterion; see
    :meth:`from_test`)."""

    claim: str
    reference: str
    criterion: str
    passed: bool | None
    numbers: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def from_test(
        cls, claim: str, reference: str, result: dict[str, Any],
        numbers: dict[str, Any] | None = None,
    ) -> Verdict:  # fmt: skip
        """The verdict of a pre-registered test's ``result``
        (:meth:`deep.validate.stats.Criterion.evaluate`): its criterion, its three-way
        verdict, and its interval beside ``numbers``."""
        verdict = result["verdict"]
        if verdict not in _PASSED:
            raise ValueError(f"result['verdict'] = {verdict!r} is not one of {list(VERDICTS)}")
        extra = {k: result[k] for k in ("point_verdict", "why") if k in result}
        return cls(claim, reference, result["criterion"], _PASSED[verdict],
                   {**(numbers or {}), "interval": result["interval"], **extra})  # fmt: skip

    @property
    def verdict(self) -> str:
        if self.passed is None:
            return INCONCLUSIVE
        return REPRODUCED if self.passed else NOT_REPRODUCED

    def to_dict(self) -> dict[str, Any]:
        return {"claim": self.claim, "reference": self.reference, "criterion": self.criterion,
                "verdict": self.verdict, "passed": self.passed,
                "numbers": self.numbers}  # fmt: skip


def combine(verdicts: list[str]) -> str:
    """One verdict for a claim decided by several: not reproduced if any is, else
    inconclusive if any is, else reproduced (``ValueError`` for an empty list or an unknown
    word)."""
    if not verdicts:
        raise ValueError("verdicts must hold at least one verdict, got an empty list")
    for v in verdicts:
        if v not in _PASSED:
            raise ValueError(f"verdict {v!r} is not one of {list(VERDICTS)}")
    if NOT_REPRODUCED in verdicts:
        return NOT_REPRODUCED
    return INCONCLUSIVE if INCONCLUSIVE in verdicts else REPRODUCED


@dataclass(frozen=True)
class Experiment:
    """A named validation experiment (see the module docstring)."""

    name: str
    title: str
    claim: str
    criterion: str
    fairness: str
    configs: Callable[[str, int], list[dict[str, Any]]]
    run: Callable[[dict[str, Any]], dict[str, Any]]
    summarize: Callable[[list[dict[str, Any]], str], dict[str, Any]]
    rows: Callable[[list[dict[str, Any]]], list[dict[str, Any]]]
    default_seeds: dict[str, int] = field(default_factory=lambda: {"quick": 1, "full": 3})


EXPERIMENTS: dict[str, Experiment] = {}


def register(exp: Experiment) -> Experiment:
    """Add ``exp`` to :data:`EXPERIMENTS` under its name."""
    EXPERIMENTS[exp.name] = exp
    return exp


def get(name: str) -> Experiment:
    """The experiment registered as ``name``; ``ValueError`` listing the names otherwise."""
    from . import _load_all

    _load_all()
    if name not in EXPERIMENTS:
        raise ValueError(f"experiment name = {name!r} is not one of {sorted(EXPERIMENTS)}")
    return EXPERIMENTS[name]
