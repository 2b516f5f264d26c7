"""Run the ledger: every check of every (selected) claim, in parallel through joblib."""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import os
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tabular.sweep import ignore_interrupts, shield_worker_starts, write_atomic

from .equations import Coverage, coverage
from .ledger import (
    MEASURED_STATUSES,
    PROFILES,
    Claim,
    Profile,
    Status,
    all_claims,
    get,
    run_check,
)

__all__ = ["ClaimResult", "LedgerResult", "run_ledger", "FAILED", "NO_CHECK", "code_fingerprint",
           "default_store", "display_status"]

#: Reported status of a claim one of whose checks did not pass.
FAILED = "check failed"
#: Reported status of a claim with no check (never expected: a test forbids it).
NO_CHECK = "no check"


@dataclass(frozen=True)
class ClaimResult:
    """A claim with the evidence its checks computed and the status they earned."""

    id: str
    reference: str
    statement: str
    claimed: str
    status: str
    erratum: str | None
    ours: bool
    evidence: tuple[dict[str, Any], ...]
    basis: str = "tested"
    proof_steps: int = 0

    @property
    def ok(self) -> bool:
        return self.status == self.claimed

    @property
    def display_status(self) -> str:
        """The status with its basis, as the report prints it: a tested claim never reads a
        bare *holds* (:data:`proofs_check.ledger.BASES`)."""
        return display_status(self.status, self.basis)

    @property
    def basis_text(self) -> str:
        """``"proved (N steps)"``, ``"tested"``, ``"definition"`` or ``"measured"``."""
        if self.basis == "proved":
            return f"proved ({self.proof_steps} steps)"
        return self.basis

    def to_dict(self) -> dict[str, Any]:
        return {**self.__dict__, "evidence": list(self.evidence), "ok": self.ok,
                "display_status": self.display_status}


def display_status(status: str, basis: str) -> str:
    """``status`` with its ``basis``: *proved* / *proved and tight* for proved claims that
    hold, *holds (tested)* / *holds and tight (tested)* for tested ones; an erratum status gets
    ``(proved)`` or ``(tested)`` appended; other statuses are unchanged."""
    if status == Status.HOLDS.value:
        return "proved" if basis == "proved" else "holds (tested)"
    if status == Status.TIGHT.value:
        return "proved and tight" if basis == "proved" else "holds and tight (tested)"
    if status == Status.TEXT_ERROR.value:
        return f"{status} ({'proved' if basis == 'proved' else 'tested'})"
    if status == Status.FALSE.value and basis == "proved":
        return f"{status} (proved)"
    return status


def _basis(c: Claim, status: str, evidence: list[dict[str, Any]]) -> tuple[str, int]:
    """Proved when the claim earned its status and a proof chain among its checks was
    discharged completely (the chain and every proof it cites)."""
    if c.measured:
        return "measured", 0
    if Status(c.status) == Status.DEFINITION:
        return "definition", 0
    proofs = [e for e in evidence if e["kind"] == "proof"]
    if status == Status(c.status).value and proofs and all(
            e["passed"] and e["details"].get("proved") for e in proofs):
        return "proved", sum(int(e["details"].get("steps", 0)) for e in proofs)
    return "tested", 0


@dataclass(frozen=True)
class LedgerResult:
    """The claims run (in ledger order) and, as ``coverage``, which entries of the whole ledger
    (not only the claims run) cover each numbered equation (:mod:`proofs_check.equations`)."""

    profile: str
    seconds: float
    claims: tuple[ClaimResult, ...] = field(default_factory=tuple)
    coverage: Coverage | None = None

    @property
    def failed(self) -> list[ClaimResult]:
        return [c for c in self.claims if not c.ok]

    def counts(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for c in self.claims:
            out[c.status] = out.get(c.status, 0) + 1
        return out

    def basis_counts(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for c in self.claims:
            out[c.basis] = out.get(c.basis, 0) + 1
        return out

    def to_dict(self) -> dict[str, Any]:
        return {
            "profile": self.profile,
            "counts": self.counts(),
            "basis_counts": self.basis_counts(),
            "claims": [c.to_dict() for c in self.claims],
            "coverage": None if self.coverage is None else self.coverage.to_dict(),
        }


def _earned(c: Claim, evidence: list[dict[str, Any]]) -> str:
    if not evidence:
        return NO_CHECK
    if not all(e["passed"] for e in evidence):
        return FAILED
    if c.measured:  # the records decide, whichever way
        flags = [e["details"].get("reproduced") for e in evidence]
        if any(f is None for f in flags):
            return Status.NOT_CHECKABLE.value  # the experiment cannot run here (no torch)
        # each measurement's verdict (older evidence has only the flag); one not reproduced
        # decides, then one inconclusive
        words = [e["details"].get("verdict") or (Status.REPRODUCED.value if f else
                 Status.NOT_REPRODUCED.value) for e, f in zip(evidence, flags, strict=True)]
        for status in (Status.NOT_REPRODUCED, Status.INCONCLUSIVE):
            if status.value in words:
                return status.value
        return Status.REPRODUCED.value
    return Status(c.status).value


def _claimed(c: Claim, earned: str) -> str:
    """What the claim is reported against: its status, or for a measured claim whatever its
    measurement earned (both outcomes are results)."""
    if c.measured and earned in (*MEASURED_STATUSES, Status.NOT_CHECKABLE.value):
        return earned
    return Status(c.status).value


def code_fingerprint() -> str:
    """A hash of the source of every package the ledger's checks run (``tabular``,
    ``simlemma``, ``deep``, ``proofs_check``): stored evidence is reused only by the same
    code."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for pkg in ("tabular", "simlemma", "deep", "proofs_check"):
        for path in sorted((root / pkg).rglob("*.py")):
            h.update(str(path.relative_to(root)).encode())
            h.update(path.read_bytes())
    return h.hexdigest()[:16]


def default_store(profile: Profile) -> Path:
    """Where :func:`run_ledger` keeps finished checks of ``profile`` for this code:
    ``$SIMLEMMA_RESULTS/ledger/<profile>-<code fingerprint>`` (``results/`` by default)."""
    from deep.validate.runner import results_root

    seed = "" if profile == PROFILES.get(profile.name) else f"-{_profile_key(profile)}"
    return results_root() / "ledger" / f"{profile.name}{seed}-{code_fingerprint()}"


def _profile_key(profile: Profile) -> str:
    text = json.dumps(dataclasses.asdict(profile), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:8]


def _caller() -> tuple[int, str, str | None]:
    """What a worker needs to read the files its caller would: the caller's process id,
    working directory and ``$SIMLEMMA_RESULTS`` (relative paths such as ``results/`` resolve
    against the working directory)."""
    from deep.validate.runner import RESULTS_ENV

    return os.getpid(), os.getcwd(), os.environ.get(RESULTS_ENV)


@contextlib.contextmanager
def _as_caller(caller: tuple[int, str, str | None] | None) -> Iterator[None]:
    """In a worker process (not the caller's own, where threads share one environment), take
    the caller's working directory and ``$SIMLEMMA_RESULTS`` for the duration of a task, then
    restore the worker's. A reused worker (loky keeps its processes between runs) otherwise
    keeps whatever it was started with, and would read another run's records."""
    if caller is None or caller[0] == os.getpid():
        yield
        return
    from deep.validate.runner import RESULTS_ENV

    def set_results(value: str | None) -> None:
        if value is None:
            os.environ.pop(RESULTS_ENV, None)
        else:
            os.environ[RESULTS_ENV] = value

    _, cwd, results = caller
    old_cwd, old_results = os.getcwd(), os.environ.get(RESULTS_ENV)
    set_results(results)
    if os.path.isdir(cwd):
        os.chdir(cwd)
    try:
        yield
    finally:
        os.chdir(old_cwd)
        set_results(old_results)


def _stored_check(cid: str, name: str, prof: Profile, store: str | None,
                  caller: tuple[int, str, str | None] | None = None) -> dict[str, Any]:  # fmt: skip
    """:func:`run_check`, through the store: a finished check's evidence is read back, a new
    one written atomically as soon as it is computed (so a killed run loses only the checks in
    flight). The checks of a measured claim bypass the store: they read the validation
    records, which change without the ledger's code changing (a sweep finishes, a profile is
    regenerated), and reading them costs little. ``caller`` (:func:`_caller`): run as the
    calling process would, in its directory and with its results directory."""
    with _as_caller(caller):
        return _through_store(cid, name, prof, store)


def _through_store(cid: str, name: str, prof: Profile, store: str | None) -> dict[str, Any]:
    if store is None or get(cid).measured:
        return run_check(cid, name, prof)
    path = Path(store) / f"{cid}__{name}.json"
    if path.is_file():
        try:
            return json.loads(path.read_text())
        except ValueError:
            pass  # a damaged file (not written by us atomically): recompute it
    ev = run_check(cid, name, prof)
    # as --json reports it (numpy scalars and the like by str); the same text read back
    text = json.dumps(ev, indent=1, sort_keys=True, default=str) + "\n"
    write_atomic(path, text)
    return json.loads(text)


def run_ledger(
    profile: str | Profile = "quick",
    *,
    only: list[str] | None = None,
    jobs: int = 1,
    backend: str = "loky",
    progress: bool = False,
    store: str | os.PathLike[str] | None = None,
) -> LedgerResult:
    """Run the checks of every claim (or of ``only``) under ``profile``.

    Parameters
    ----------
    profile : "quick", "full" or Profile
    only : list of str, optional
        Claim ids; an unknown id raises ``KeyError`` listing the valid ones.
    jobs : int
        Parallel workers (joblib ``n_jobs``); 1 runs in this process.
    backend : str
        joblib backend: ``"loky"`` (local processes, default), ``"threading"``, or ``"dask"``
        (needs ``dask.distributed`` and an active ``Client``; for users who outgrow one machine).
    progress : bool
        Show a tqdm progress bar.
    store : path, optional
        A directory keeping each finished check's evidence (see :func:`default_store`): a
        rerun reads them back instead of recomputing, so a killed run resumes, and ends with
        the same evidence, bit for bit, as an uninterrupted one (the evidence is stored as
        the JSON it is reported as).
    """
    prof = PROFILES[profile] if isinstance(profile, str) else profile
    if isinstance(profile, str) and profile not in PROFILES:
        raise ValueError(f"profile = {profile!r} must be one of {sorted(PROFILES)}")
    claims = all_claims() if only is None else [get(i) for i in only]
    tasks = [(c.id, name) for c in claims for name, _ in c.checks]
    store_dir = None if store is None else str(Path(store))
    if store_dir is not None:
        Path(store_dir).mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    if jobs == 1:
        it = tasks
        if progress:
            from tqdm import tqdm

            it = tqdm(tasks, desc=f"simlemma check ({prof.name})", unit="check")
        results = [_stored_check(cid, name, prof, store_dir) for cid, name in it]
    else:
        from joblib import Parallel, delayed, parallel_backend

        if backend == "dask":
            try:
                from dask.distributed import get_client
            except ImportError as exc:
                raise ModuleNotFoundError(
                    "backend='dask' needs dask.distributed (pip install 'simlemma[dask]')"
                ) from exc
            try:
                get_client()
            except ValueError as exc:
                raise RuntimeError(
                    "backend='dask' needs an active dask.distributed Client (create one, or "
                    "pass --scheduler ADDRESS to simlemma check)"
                ) from exc
        # local workers ignore SIGINT: a Ctrl-C stops this process, which shuts them down
        extra = {"initializer": ignore_interrupts} if backend == "loky" else {}
        with parallel_backend(backend, n_jobs=jobs, **extra):
            if backend == "loky":
                shield_worker_starts()
            caller = _caller()
            results = Parallel(verbose=0)(
                delayed(_stored_check)(cid, name, prof, store_dir, caller)
                for cid, name in tasks
            )
    by_claim: dict[str, list[dict[str, Any]]] = {}
    for r in results:
        by_claim.setdefault(r["claim"], []).append(r)
    out = []
    for c in claims:
        ev = by_claim.get(c.id, [])
        earned = _earned(c, ev)
        basis, steps = _basis(c, earned, ev)
        out.append(
            ClaimResult(
                id=c.id,
                reference=c.reference,
                statement=c.statement,
                claimed=_claimed(c, earned),
                status=earned,
                erratum=c.erratum,
                ours=c.ours,
                evidence=tuple(ev),
                basis=basis,
                proof_steps=steps,
            )
        )
    return LedgerResult(prof.name, time.perf_counter() - t0, tuple(out), coverage(all_claims()))
