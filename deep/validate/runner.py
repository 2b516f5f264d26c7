"""Run one validation experiment: records through :func:`tabular.sweep.run_sweep`, then the
summary and the CSV, all written atomically and byte-identically for the same command.

Layout of ``out`` (default ``results/validate/<name>/<profile>``)::

    records/<id>.json     one per configuration and seed (resumable)
    code.json             the fingerprint of the code that produced the records
    machine.json          the machine(s) that trained them (:func:`machine`; absent in
                          directories written before it was stored)
    summary.json          every measured quantity and every verdict, with the claim it tests
    <name>.csv            the experiment's flat rows

Records are keyed by their configuration (:func:`tabular.sweep.run_sweep`) *and* by the code
that trains them: :func:`code_fingerprint` hashes every source file the experiment's module
imports within ``tabular`` and ``deep`` (:func:`code_files`: the static import closure,
imports inside functions included), and ``code.json`` stores it beside the records. When the
stored fingerprint differs from the code's (or is missing, beside existing records),
:func:`validate` removes the records and trains again; :func:`stale_records` says so without
touching anything.

:func:`read_summary` is the read path of the ledger's measured claims: it reads the stored
``summary.json`` beside fresh records (JSON and a hash of source files, nothing else: no
torch, no experiment module, no training), or says in one sentence why it cannot.
"""

from __future__ import annotations

import ast
import csv
import hashlib
import io
import json
import os
import platform
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tabular.sweep import (
    canonical_json,
    load_record,
    make_dirs,
    remove_empty,
    run_sweep,
    write_atomic,
)

from . import EXPERIMENT_MODULES
from .base import PROFILES, get

__all__ = ["ValidationResult", "Staleness", "StoredSummary", "code_files", "code_fingerprint",
           "default_out", "results_root", "machine", "machine_text", "read_summary",
           "stale_records", "stored_summary", "validate", "rows_csv", "CODE_FILE",
           "MACHINE_FILE"]  # fmt: skip

#: The file beside ``records/`` holding the fingerprint of the code that produced them.
CODE_FILE = "code.json"
#: The file beside ``records/`` naming the machine(s) that trained them (:func:`machine`).
MACHINE_FILE = "machine.json"
#: The packages whose sources an experiment's records depend on (the layers below the ledger).
CODE_PACKAGES = ("tabular", "deep")
_ROOT = Path(__file__).resolve().parents[2]


@dataclass(frozen=True, eq=False)
class ValidationResult:
    """The summary (measured quantities and verdicts), the records, what was run, and how many
    stored records were removed because another version of the code had produced them."""

    summary: dict[str, Any]
    records: list[dict[str, Any]]
    ran: int
    loaded: int
    out: Path | None
    removed: int = 0


#: Environment variable naming the results directory (default ``results``, relative to the
#: working directory).
RESULTS_ENV = "SIMLEMMA_RESULTS"


def results_root() -> Path:
    """``$SIMLEMMA_RESULTS``, or ``results`` when it is unset or empty: the directory under
    which validation records, the ledger's finished checks and the proof cache are kept."""
    return Path(os.environ.get(RESULTS_ENV) or "results")


def default_out(name: str, profile: str) -> Path:
    """``$SIMLEMMA_RESULTS/validate/<name>/<profile>`` (``results/validate/...`` by default)."""
    return results_root() / "validate" / name / profile


def _module_path(module: str) -> Path | None:
    base = _ROOT.joinpath(*module.split("."))
    for path in (base / "__init__.py", base.with_suffix(".py")):
        if path.is_file():
            return path
    return None


#: Parsed imports by (path, module, modification time, size): the ledger's measured checks
#: fingerprint the same files many times in one process; an edited file is parsed again.
_IMPORTS_CACHE: dict[tuple[str, str, int, int], list[str]] = {}


def _imports(path: Path, module: str) -> list[str]:
    """Every module an ``import`` in ``path`` (module ``module``) may load, relative ones
    resolved; ``from a import b`` gives ``a`` and ``a.b`` (``b`` may be a submodule)."""
    st = path.stat()
    key = (str(path), module, st.st_mtime_ns, st.st_size)
    if key not in _IMPORTS_CACHE:
        _IMPORTS_CACHE[key] = _parse_imports(path, module)
    return list(_IMPORTS_CACHE[key])


def _parse_imports(path: Path, module: str) -> list[str]:
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    out: list[str] = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            out += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                parts = parts[: len(parts) - (node.level - 1)]
                base = ".".join(parts + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            out.append(base)
            out += [f"{base}.{alias.name}" for alias in node.names if alias.name != "*"]
    return out


#: Modules of the validation package that no record depends on: the registry, the verdict
#: words and records of :mod:`.base`, the statistics of the summaries, and this runner. A
#: record is a function of its configuration and of the code its experiment's ``run``
#: reaches; verdicts are recomputed from the records by ``summarize``, so a new experiment in
#: the registry or a change in how intervals are computed leaves stored records valid. (The
#: experiment's own module is fingerprinted whole: its ``summarize`` sits beside its ``run``.)
NOT_TRAINING = ("deep.validate", "deep.validate.base", "deep.validate.stats",
                "deep.validate.runner")  # fmt: skip


def code_files(name: str) -> list[str]:
    """The source files (relative to the repository) that experiment ``name``'s records
    depend on: its module and everything it imports within :data:`CODE_PACKAGES`, directly or
    not, imports inside functions included, with the ``__init__.py`` of every package on the
    way (they run on import), except the modules of :data:`NOT_TRAINING`. Sorted."""
    if name not in EXPERIMENT_MODULES:
        raise ValueError(f"experiment name = {name!r} is not one of {sorted(EXPERIMENT_MODULES)}")
    todo = [f"deep.validate.{EXPERIMENT_MODULES[name]}"]
    seen: set[str] = set()
    files: set[Path] = set()
    while todo:
        module = todo.pop()
        if module in seen or module.split(".")[0] not in CODE_PACKAGES or \
                module in NOT_TRAINING:
            continue
        seen.add(module)
        path = _module_path(module)
        if path is None:
            continue  # a name imported from a module, not a module
        files.add(path)
        parts = module.split(".")
        todo += [".".join(parts[:i]) for i in range(1, len(parts))]
        todo += _imports(path, module)
    return sorted(str(p.relative_to(_ROOT)) for p in files)


def code_fingerprint(name: str) -> str:
    """sha256 (16 hex digits) of the paths and contents of :func:`code_files` of ``name``."""
    h = hashlib.sha256()
    for rel in code_files(name):
        h.update(rel.encode() + b"\0")
        h.update((_ROOT / rel).read_bytes() + b"\0")
    return h.hexdigest()[:16]


@dataclass(frozen=True)
class Staleness:
    """Stored records that another version of the code produced: the fingerprint stored with
    them (``None`` when none was stored), the current one, and how many records there are."""

    stored: str | None
    current: str
    records: int

    def describe(self, name: str, profile: str) -> str:
        """One sentence for a user: what is stale and the command that refreshes it."""
        old = (f"were produced by code {self.stored}" if self.stored is not None
               else "carry no code fingerprint (written before records were keyed by code)")
        flag = "" if profile == "quick" else f" --profile {profile}"
        return (f"the {self.records} stored {name} records ({profile} profile) {old}, the "
                f"training code is now {self.current}: rerun `simlemma validate {name}{flag}` "
                "to refresh them")  # fmt: skip


def _stored(out: Path) -> str | None:
    try:
        data = json.loads((out / CODE_FILE).read_text())
    except (OSError, ValueError):
        return None
    value = data.get("fingerprint") if isinstance(data, dict) else None
    return value if isinstance(value, str) else None


def stale_records(name: str, out: str | os.PathLike[str]) -> Staleness | None:
    """``None`` when the records in ``out`` (if any) were produced by the current code of
    experiment ``name``; otherwise what is stale. Reads only."""
    out = Path(out)
    n = len(list((out / "records").glob("*.json"))) if (out / "records").is_dir() else 0
    current = code_fingerprint(name)
    stored = _stored(out)
    if n == 0 or stored == current:
        return None
    return Staleness(stored, current, n)


def _cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo`` on Linux), else :func:`platform.processor`."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown CPU"


def machine(backend: str = "loky") -> dict[str, Any]:
    """What produced records here: operating system, CPU, core count, Python and torch
    versions, and the sweep's backend (with ``"dask"`` the records were trained on the
    cluster's workers, which this does not describe). No host name, user or path."""
    torch = sys.modules.get("torch")
    return {"system": f"{platform.system()} {platform.release()}", "cpu": _cpu_model(),
            "cpus": os.cpu_count(), "python": platform.python_version(),
            "torch": getattr(torch, "__version__", None), "backend": backend}  # fmt: skip


def machine_text(m: dict[str, Any]) -> str:
    """One phrase for :func:`machine`'s dict: ``Linux 6.8, AMD EPYC 7B13 (4 CPUs), Python
    3.12.3, torch 2.13.0``."""
    text = (f"{m.get('system', '?')}, {m.get('cpu', '?')} ({m.get('cpus', '?')} CPUs), "
            f"Python {m.get('python', '?')}")  # fmt: skip
    if m.get("torch"):
        text += f", torch {m['torch']}"
    if m.get("backend") == "dask":
        text += " (dask client; records trained on the cluster's workers)"
    return text


def _machines(out: Path) -> list[dict[str, Any]] | None:
    """The machines stored in ``out / MACHINE_FILE`` (``None``: none stored, or unreadable)."""
    try:
        data = json.loads((out / MACHINE_FILE).read_text())
    except (OSError, ValueError):
        return None
    found = data.get("machines") if isinstance(data, dict) else None
    return found if isinstance(found, list) and all(isinstance(m, dict) for m in found) \
        else None


def _note_machine(out: Path, fingerprint: str, backend: str, fresh: bool) -> None:
    """Add this machine to ``out / MACHINE_FILE`` (start a new list when ``fresh``: every
    record there was trained now); unchanged when already listed."""
    here = machine(backend)
    known = [] if fresh else (_machines(out) or [])
    if here in known and not fresh:
        return
    write_atomic(out / MACHINE_FILE, canonical_json(
        {"fingerprint": fingerprint, "machines": [*known, here]}))  # fmt: skip


@dataclass(frozen=True)
class StoredSummary:
    """What :func:`read_summary` found in ``out``: the stored summary (``None`` when it cannot
    be used, ``reason`` then says why in one sentence), the current code fingerprint, the
    machines that trained the records (``None``: not stored) and how many records there are."""

    name: str
    profile: str
    out: Path
    summary: dict[str, Any] | None
    fingerprint: str
    machines: list[dict[str, Any]] | None
    records: int
    reason: str | None = None

    def machines_text(self) -> str:
        """The machines as one phrase (``"machine not recorded"`` for older directories)."""
        if not self.machines:
            return "machine not recorded"
        return "; ".join(machine_text(m) for m in self.machines)


def read_summary(name: str, profile: str = "full",
                 out: str | os.PathLike[str] | None = None) -> StoredSummary:  # fmt: skip
    """The stored ``summary.json`` of experiment ``name`` under ``profile`` in ``out``
    (default :func:`default_out`), usable when its records were produced by the current
    code (:func:`stale_records`, with a stored fingerprint) and it summarizes all of them
    (its ``runs`` is the number of records, its experiment and profile are these).

    Reads JSON and hashes source files only: it imports no torch and no experiment module,
    trains nothing and writes nothing. (:func:`stored_summary` recomputes the summary from
    the records instead; ``tests/test_committed_outputs.py`` checks that the committed
    summaries are that recomputation.)"""
    if name not in EXPERIMENT_MODULES:
        raise ValueError(f"experiment name = {name!r} is not one of {sorted(EXPERIMENT_MODULES)}")
    if profile not in PROFILES:
        raise ValueError(f"profile = {profile!r} is not one of {list(PROFILES)}")
    out_dir = Path(out) if out is not None else default_out(name, profile)
    current = code_fingerprint(name)
    n = len(list((out_dir / "records").glob("*.json"))) if (out_dir / "records").is_dir() else 0
    flag = "" if profile == "quick" else f" --profile {profile}"
    run = f"`simlemma validate {name}{flag}`"

    def unusable(why: str) -> StoredSummary:
        return StoredSummary(name, profile, out_dir, None, current, _machines(out_dir), n, why)

    if n == 0:
        return unusable(f"no {profile}-profile records of {name} in {out_dir}: {run} trains "
                        "them")  # fmt: skip
    stale = stale_records(name, out_dir)
    if stale is not None:
        return unusable(f"{stale.describe(name, profile)} (in {out_dir})")
    try:
        summary = json.loads((out_dir / "summary.json").read_text())
    except (OSError, ValueError) as exc:
        return unusable(f"the {n} records of {name} in {out_dir} have no readable summary.json "
                        f"({type(exc).__name__}): the sweep did not finish; {run} completes "
                        "it")  # fmt: skip
    if not isinstance(summary, dict) or summary.get("experiment") != name or \
            summary.get("profile") != profile or summary.get("runs") != n or \
            not isinstance(summary.get("verdicts"), list):
        runs = summary.get("runs") if isinstance(summary, dict) else None
        return unusable(f"{out_dir}/summary.json does not summarize the {n} {profile}-profile "
                        f"records of {name} there (it reports {runs!r} runs): {run} "
                        "rewrites it")  # fmt: skip
    return StoredSummary(name, profile, out_dir, summary, current, _machines(out_dir), n)


def _code_record(name: str) -> str:
    return canonical_json({"experiment": name, "fingerprint": code_fingerprint(name),
                           "files": code_files(name)})  # fmt: skip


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


def _summary_of(exp: Any, profile: str, seeds: int, records: list[dict[str, Any]]) -> dict:
    """The summary of ``records`` as :func:`validate` stores it (tuples become lists)."""
    summary = {
        "experiment": exp.name,
        "title": exp.title,
        "claim": exp.claim,
        "criterion": exp.criterion,
        "fairness": exp.fairness,
        "profile": profile,
        "seeds": seeds,
        "runs": len(records),
        **exp.summarize(records, profile),
    }
    return json.loads(canonical_json(summary))


def stored_summary(name: str, profile: str = "full",
                   out: str | os.PathLike[str] | None = None) -> dict[str, Any] | None:  # fmt: skip
    """The summary of the stored records of experiment ``name`` under ``profile`` (its
    default seeds) in ``out`` (default :func:`default_out`), computed from them without
    training or writing anything; ``None`` unless every record of the sweep is there and
    was produced by the current code (:func:`stale_records`, with a stored fingerprint)."""
    exp = get(name)
    if profile not in PROFILES:
        raise ValueError(f"profile = {profile!r} is not one of {list(PROFILES)}")
    out_dir = Path(out) if out is not None else default_out(name, profile)
    # records of other code, or without a fingerprint, are stale (an empty directory is not,
    # and returns None below at its first missing record)
    if not (out_dir / "records").is_dir() or stale_records(name, out_dir) is not None:
        return None
    seeds = exp.default_seeds[profile]
    records = []
    for c in exp.configs(profile, seeds):
        record = load_record(out_dir / "records" / f"{c['id']}.json", c)
        if record is None:
            return None
        records.append(record)
    return _summary_of(exp, profile, seeds, records)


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
    ``out`` (default :func:`default_out`), and finished records there are reused when the
    code that produced them is the current code (:func:`stale_records`); records of other code
    are removed and computed again."""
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
    removed = 0
    made: list[Path] = []
    new_code_file = False
    if out_dir is not None:
        stale = stale_records(name, out_dir)
        if stale is not None:  # another version of the training code: these are not ours
            for p in sorted((out_dir / "records").glob("*.json")):
                p.unlink()
                removed += 1
        made = make_dirs(out_dir)
        if stale is not None or _stored(out_dir) != code_fingerprint(name):
            new_code_file = not (out_dir / CODE_FILE).exists()
            write_atomic(out_dir / CODE_FILE, _code_record(name))
    tasks = [(c["id"], c) for c in configs]
    try:
        outcome = run_sweep(exp.run, tasks,
                            out=None if out_dir is None else out_dir / "records", jobs=jobs,
                            backend=backend, scheduler=scheduler, client=client,
                            progress=progress)  # fmt: skip
    except BaseException:  # interrupted or failed before any record: leave nothing behind
        if out_dir is not None and new_code_file and not any(
                (out_dir / "records").glob("*.json")):
            (out_dir / CODE_FILE).unlink(missing_ok=True)
            remove_empty(made)
        raise
    summary = _summary_of(exp, profile, seeds, outcome.records)
    if out_dir is not None:
        if outcome.ran:  # records trained here: say on what (the fingerprint is not keyed by it)
            _note_machine(out_dir, code_fingerprint(name), backend, fresh=outcome.loaded == 0)
        write_atomic(out_dir / "summary.json", canonical_json(summary))
        write_atomic(out_dir / f"{exp.name}.csv", rows_csv(exp.rows(outcome.records)))
    return ValidationResult(summary=summary, records=outcome.records, ran=outcome.ran,
                            loaded=outcome.loaded, out=out_dir, removed=removed)  # fmt: skip
