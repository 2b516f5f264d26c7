"""Run one validation experiment: records through :func:`tabular.sweep.run_sweep`, then the
summary and the CSV, all written atomically and byte-identically for the same command.

Layout of ``out`` (default ``results/validate/<name>/<profile>``)::

    records/<id>.json     one per configuration and seed (resumable)
    code.json             the fingerprint of the code that produced the records
    summary.json          every measured quantity and every verdict, with the claim it tests
    <name>.csv            the experiment's flat rows

Records are keyed by their configuration (:func:`tabular.sweep.run_sweep`) *and* by the code
that trains them: :func:`code_fingerprint` hashes every source file the experiment's module
imports within ``tabular`` and ``deep`` (:func:`code_files`: the static import closure,
imports inside functions included), and ``code.json`` stores it beside the records. When the
stored fingerprint differs from the code's (or is missing, beside existing records),
:func:`validate` removes the records and trains again; :func:`stale_records` says so without
touching anything (the ledger's measured claims use it for the committed full profile).
"""

from __future__ import annotations

import ast
import csv
import hashlib
import io
import json
import os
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

__all__ = ["ValidationResult", "Staleness", "code_files", "code_fingerprint", "default_out",
           "stale_records", "stored_summary", "validate", "rows_csv", "CODE_FILE"]  # fmt: skip

#: The file beside ``records/`` holding the fingerprint of the code that produced them.
CODE_FILE = "code.json"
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


def default_out(name: str, profile: str) -> Path:
    """``$SIMLEMMA_RESULTS/validate/<name>/<profile>`` (``results/validate/...`` by default)."""
    return Path(os.environ.get(RESULTS_ENV) or "results") / "validate" / name / profile


def _module_path(module: str) -> Path | None:
    base = _ROOT.joinpath(*module.split("."))
    for path in (base / "__init__.py", base.with_suffix(".py")):
        if path.is_file():
            return path
    return None


def _imports(path: Path, module: str) -> list[str]:
    """Every module an ``import`` in ``path`` (module ``module``) may load, relative ones
    resolved; ``from a import b`` gives ``a`` and ``a.b`` (``b`` may be a submodule)."""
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
        write_atomic(out_dir / "summary.json", canonical_json(summary))
        write_atomic(out_dir / f"{exp.name}.csv", rows_csv(exp.rows(outcome.records)))
    return ValidationResult(summary=summary, records=outcome.records, ran=outcome.ran,
                            loaded=outcome.loaded, out=out_dir, removed=removed)  # fmt: skip
