r"""The claims ledger: every mathematical claim of the thesis, with the checks that test it.

A :class:`Claim` has a stable id tied to the thesis's numbering (``thm-1``, ``eq-4.10``,
``sec-4.1.5``, ``eq-A.1``, ...), its reference, the claim in our own words with its premises,
the status we *claim* for it (:class:`Status`), and, for errata, what is wrong and the corrected
statement. Checks are functions registered against a claim with :func:`check`; each receives a
:class:`Profile` and returns an :class:`Evidence` record of what it computed.

Statuses are earned, never copied: :func:`run_check` runs a check and the runner
(:mod:`proofs_check.runner`) reports a claim's status as the claimed one only when every one of
its checks passed; otherwise the claim is reported ``"check failed"``. What "passed" means is the
check's own computation: a bound claimed to hold passes when no instance exceeded it; a claim
recorded as false passes when a counterexample was found and verified; a tightness claim passes
when a witness attains the bound.

Every reported status also has a *basis* (:data:`BASES`): **proved** when a proof chain of the
claim (:mod:`proofs_check.proofs`: every step an implication between real quantities,
discharged by z3 or by a sympy identity, from the premises and named lemmas, with an SMT-LIB 2
certificate per step) and every proof it cites were discharged; **tested** when the evidence is
sampled, adversarial or symbolic but not a complete chain. The report never prints a bare
*holds* for a tested claim: it reads *holds (tested)*, and a proved one *proved*.

The status vocabulary (:class:`Status`): *holds*; *holds and tight*; *holds, but the printed
proof or text has an error*; *false as printed*; *not checkable here*; for measured claims
*reproduced at small scale*, *not reproduced at small scale* and *inconclusive at small scale*
(the interval of a pre-registered test straddles its criterion); and *definition*, the status
of an entry that records a numbered equation defining something (an update rule, a premise,
a quantity) rather than asserting it. A definition cannot be true or false; its entry says what
the definition is and which code implements it, and its checks compute that the implementing
function agrees with a direct evaluation of the printed formula on seeded inputs (and that the
code said to use it calls it). Where the printed formula differs from the one the code
implements, the entry is not a definition but an erratum (*holds, but the printed proof or
text has an error*): its check evaluates the printed and the corrected formulas and stores an
input on which they disagree. Like any other status it is reported only when every check
passed. :mod:`proofs_check.equations` maps every numbered equation of the thesis to the entries
covering it.
"""

from __future__ import annotations

import enum
import hashlib
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "Status",
    "Profile",
    "PROFILES",
    "Evidence",
    "Claim",
    "REGISTRY",
    "claim",
    "check",
    "get",
    "all_claims",
    "run_check",
    "CHECK_KINDS",
    "BASES",
]


class Status(enum.StrEnum):
    """The fixed vocabulary of claim statuses."""

    HOLDS = "holds"
    TIGHT = "holds and tight"
    TEXT_ERROR = "holds, but the printed proof or text has an error"
    FALSE = "false as printed"
    NOT_CHECKABLE = "not checkable here"
    #: The three statuses of a *measured* claim (an experimental statement, decided by the
    #: records of a validation run, :mod:`deep.validate`; the same words as its verdicts);
    #: none is a failure of the ledger.
    REPRODUCED = "reproduced at small scale"
    NOT_REPRODUCED = "not reproduced at small scale"
    INCONCLUSIVE = "inconclusive at small scale"
    #: A numbered equation that defines something; its checks show the code computes it.
    DEFINITION = "definition"


#: The statuses a measured claim can earn.
MEASURED_STATUSES = (Status.REPRODUCED.value, Status.NOT_REPRODUCED.value,
                     Status.INCONCLUSIVE.value)  # fmt: skip


#: Kinds of check; every :class:`Evidence` names one. ``"proof-step"`` is a sampled audit of
#: a printed proof's lines; ``"proof"`` is a proof chain discharged by z3 and sympy
#: (:mod:`proofs_check.proofs`).
CHECK_KINDS = ("symbolic", "property", "adversarial", "monte-carlo", "proof-step", "witness",
               "measurement", "proof")

#: The basis of a reported status: ``"proved"`` (a proof chain of the claim, and every proof it
#: cites, was discharged step by step by z3 or sympy, with certificates), ``"tested"``
#: (sampled, adversarial and symbolic evidence only), and for the other entries
#: ``"definition"`` and ``"measured"``.
BASES = ("proved", "tested", "definition", "measured")


@dataclass(frozen=True)
class Profile:
    """How much work a check may do.

    Attributes
    ----------
    name : str
        ``"quick"`` (the whole ledger within minutes on two cores) or ``"full"``.
    instances : int
        Random instances for property checks.
    restarts : int
        Restarts of adversarial searches.
    samples : int
        Monte Carlo samples.
    seed : int
        Base seed; each check derives its own from it and the claim id (:meth:`rng_seed`).
    train : bool
        Whether a measured claim whose committed full-profile records are missing or stale
        may train its experiment's records under this profile (needs torch; ``simlemma check
        --train``). Off by default: measured claims then read the committed records only
        (:mod:`proofs_check.claims._measured`).
    """

    name: str
    instances: int
    restarts: int
    samples: int
    seed: int = 20261212
    train: bool = False

    def rng_seed(self, claim_id: str, salt: str = "") -> int:
        """A deterministic seed for one check of one claim."""
        digest = hashlib.sha256(f"{self.seed}:{claim_id}:{salt}".encode()).digest()
        return int.from_bytes(digest[:8], "little")


PROFILES = {
    "quick": Profile("quick", instances=200, restarts=4, samples=20_000),
    "full": Profile("full", instances=5_000, restarts=40, samples=1_000_000),
}


@dataclass(frozen=True)
class Evidence:
    """What one check computed.

    Attributes
    ----------
    kind : str
        One of :data:`CHECK_KINDS`.
    passed : bool
        Whether the computation supports the claimed status (see the module docstring).
    summary : str
        One line for the table.
    instances : int
        Instances tried (0 for a purely symbolic check).
    worst_ratio : float or None
        Largest measured / claimed over the instances (a bound that holds has it <= 1; a tight
        one reaches 1).
    residual : str or None
        Symbolic residual (``"0"`` when an identity holds).
    counterexample : dict or None
        A verified counterexample (JSON-ready).
    witness : dict or None
        Parameters of a witness attaining a bound.
    details : dict
        Anything else worth keeping (JSON-ready).
    """

    kind: str
    passed: bool
    summary: str
    instances: int = 0
    worst_ratio: float | None = None
    residual: str | None = None
    counterexample: dict[str, Any] | None = None
    witness: dict[str, Any] | None = None
    details: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.kind not in CHECK_KINDS:
            raise ValueError(f"Evidence.kind = {self.kind!r} is not one of {CHECK_KINDS}")

    def to_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


CheckFn = Callable[[Profile], Evidence]


@dataclass
class Claim:
    """One claim of the thesis.

    Attributes
    ----------
    id : str
        Stable id tied to the thesis numbering, e.g. ``"thm-1"``, ``"eq-4.10"``.
    reference : str
        Where the thesis states it, e.g. ``"Theorem 1, Eq. 4.11, Sec. 4.1.3"``.
    statement : str
        The claim in our own words, with its premises.
    status : Status
        The status we claim; the runner reports it only if every check passes.
    erratum : str or None
        For ``TEXT_ERROR`` and ``FALSE``: the place, what is wrong, and the corrected statement.
    ours : bool
        ``True`` for results beyond the thesis (our own, e.g. an exact supremum).
    checks : list of (name, function)
        Registered by :func:`check`.
    measured : bool
        An experimental statement: its checks are measurements (``kind="measurement"``,
        ``details["verdict"]``, and ``details["reproduced"]``, ``None`` when it cannot be
        measured here), and the status it earns is :attr:`Status.REPRODUCED`,
        :attr:`Status.NOT_REPRODUCED` or :attr:`Status.INCONCLUSIVE` from the records,
        whichever it is (``status`` is only the thesis's expectation; a claim that does not
        reproduce is a result, not a failure).
    """

    id: str
    reference: str
    statement: str
    status: Status
    erratum: str | None = None
    ours: bool = False
    checks: list[tuple[str, CheckFn]] = field(default_factory=list)
    measured: bool = False


#: Every claim, by id, in registration order.
REGISTRY: dict[str, Claim] = {}


def claim(
    id: str,
    reference: str,
    statement: str,
    status: Status,
    *,
    erratum: str | None = None,
    ours: bool = False,
    measured: bool = False,
) -> Claim:
    """Register a claim (ids are unique; an erratum is required for errata statuses; a
    ``measured`` claim has status :attr:`Status.REPRODUCED`, the thesis's expectation)."""
    if id in REGISTRY:
        raise ValueError(f"claim id {id!r} is registered twice")
    if status in (Status.TEXT_ERROR, Status.FALSE) and not erratum:
        raise ValueError(f"claim {id!r} has status {status.value!r} but no erratum text")
    if measured != (Status(status).value in MEASURED_STATUSES):
        raise ValueError(f"claim {id!r}: measured claims, and only they, take a measured status")
    c = Claim(id, reference, statement, Status(status), erratum, ours, measured=measured)
    REGISTRY[id] = c
    return c


def check(claim_id: str) -> Callable[[CheckFn], CheckFn]:
    """Decorator registering ``fn(profile) -> Evidence`` as a check of ``claim_id``."""

    def deco(fn: CheckFn) -> CheckFn:
        if claim_id not in REGISTRY:
            raise KeyError(f"check {fn.__name__} names unknown claim {claim_id!r}")
        REGISTRY[claim_id].checks.append((fn.__name__, fn))
        return fn

    return deco


def _load() -> None:
    from . import claims  # noqa: F401  (importing registers every claim module)


def all_claims() -> list[Claim]:
    """Every registered claim, loading the claim modules on first use."""
    _load()
    return list(REGISTRY.values())


def get(claim_id: str) -> Claim:
    """The claim called ``claim_id``; ``KeyError`` listing the valid ids otherwise."""
    _load()
    try:
        return REGISTRY[claim_id]
    except KeyError:
        import difflib

        near = difflib.get_close_matches(str(claim_id), list(REGISTRY), n=3, cutoff=0.5)
        hint = f"; did you mean {', '.join(map(repr, near))}?" if near else ""
        raise KeyError(f"unknown claim id {claim_id!r}{hint} (all ids: proofs_check.ledger."
                       "REGISTRY, or simlemma check --list)") from None


def run_check(claim_id: str, check_name: str, profile: Profile) -> dict[str, Any]:
    """Run one check; never raises: an exception becomes failed evidence with its traceback."""
    c = get(claim_id)
    fns = dict(c.checks)
    if check_name not in fns:
        raise KeyError(f"claim {claim_id!r} has no check {check_name!r}; it has {list(fns)}")
    try:
        ev = fns[check_name](profile)
        if not isinstance(ev, Evidence):
            raise TypeError(f"check {check_name} returned {type(ev).__name__}, not Evidence")
        out = ev.to_dict()
    except Exception as exc:  # a crashing check is a failed check, reported with its cause
        out = Evidence(
            kind="property",
            passed=False,
            summary=f"check raised {type(exc).__name__}: {exc}",
            details={"traceback": traceback.format_exc()},
        ).to_dict()
    out["claim"] = claim_id
    out["check"] = check_name
    return out
