"""How ``benchmarks/mutation.py`` runs its kill tests: a snapshot of the tree, worker processes
that own a copy of it, a fork per run, and the traced coverage that picks the tests and
claims a mutant's line runs under.

* :func:`snapshot` copies the working tree once (sources, tests, ``pyproject.toml``, the
  ``__pycache__`` directories with numba's cache; never ``.git``, ``.venv`` or ``results``) to a
  temporary directory: the working tree is never written, and edits made to it during a run do
  not reach the run.
* :class:`Pool` starts ``jobs`` worker processes (``spawn``); each imports the third-party
  libraries once (numpy, scipy, numba, torch, pytest, hypothesis, ...: :data:`PRELOAD`) and
  copies the snapshot to a directory of its own. For a mutant, a worker writes the mutated
  file into its copy, then runs each kill step in a ``fork`` of itself (so the project's modules
  are imported fresh, from the copy, and the libraries are not), with a time limit and its own
  process group (killed as a group on timeout), and finally puts the original file back.
* A step is ``pytest -x -q`` on given test ids, or ``simlemma check --only <ids> --no-report
  --no-store`` (through ``simlemma_app.cli.main``); a step fails when its exit status is not 0.
* :func:`trace_tests` and :func:`trace_claims` run the test files and the ledger's claims once
  on the unmutated snapshot with a line tracer (``sys.settrace``) restricted to the mutation
  sites: for each site line, the tests and claims that execute it, with their durations and
  whether they pass. The result is cached under ``~/.cache/simlemma-mutation/`` by a hash of the
  snapshot's sources.

Each child runs with ``PYTHONDONTWRITEBYTECODE=1`` and ``SIMLEMMA_RESULTS`` in a temporary
directory, one thread per numerical library, and standard input closed.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
import sys
import tempfile
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from multiprocessing import get_context
from pathlib import Path
from typing import Any

__all__ = ["PRELOAD", "Step", "StepResult", "Pool", "snapshot", "tree_hash", "cache_dir"]

#: Libraries each worker imports once before forking (absent ones are skipped).
PRELOAD = ("numpy", "scipy", "scipy.sparse", "scipy.optimize", "scipy.spatial", "scipy.stats",
           "numba", "torch", "gymnasium", "pytest", "hypothesis", "array_api_compat",
           "array_api_strict", "sympy", "joblib", "cvxpy", "highspy", "z3")  # fmt: skip
#: What :func:`snapshot` leaves out of the copy.
_IGNORE = (".git", ".venv", "results", "figures", "notebooks", ".hypothesis", ".pytest_cache",
           ".ruff_cache", "*.egg-info", "mutants", ".mutation_cache")  # fmt: skip
#: Environment of every child: one thread per library, no bytecode written into the copy.
_THREADS = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
            "NUMBA_NUM_THREADS": "1", "PYTHONDONTWRITEBYTECODE": "1"}  # fmt: skip


def snapshot(root: Path, dest: Path) -> Path:
    """Copy the tree at ``root`` to ``dest/tree`` (modification times kept, so numba's cache
    stays valid) and return it."""
    out = dest / "tree"
    shutil.copytree(root, out, ignore=shutil.ignore_patterns(*_IGNORE), symlinks=True)
    return out


def tree_hash(tree: Path, dirs: tuple[str, ...]) -> str:
    """sha256 (16 hex digits) of every ``.py`` file under ``dirs`` of ``tree``, and
    ``pyproject.toml``."""
    h = hashlib.sha256()
    for d in dirs:
        for path in sorted((tree / d).rglob("*.py")):
            h.update(str(path.relative_to(tree)).encode())
            h.update(path.read_bytes())
    if (tree / "pyproject.toml").exists():
        h.update((tree / "pyproject.toml").read_bytes())
    return h.hexdigest()[:16]


def cache_dir() -> Path:
    """``$XDG_CACHE_HOME/simlemma-mutation`` (``~/.cache/...`` by default), created."""
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    out = base / "simlemma-mutation"
    out.mkdir(parents=True, exist_ok=True)
    return out


@dataclass(frozen=True)
class Step:
    """One kill step: ``kind`` is ``"pytest"`` (``ids`` are test node ids; ``"pytest-all"``
    without ``-x``), ``"check"``
    (claim ids), ``"trace-tests"`` (test files), ``"trace-claims"`` (claim ids) or
    ``"list-claims"`` (the ledger's claims that are not measured)."""

    kind: str
    ids: tuple[str, ...]
    timeout: float
    sites: tuple[str, ...] = ()


@dataclass(frozen=True)
class StepResult:
    """``status``: ``"pass"`` (exit 0), ``"fail"`` (killed), ``"timeout"``, ``"crash"`` (a
    signal), ``"error"`` (pytest's usage error or no test collected: not a kill); ``detail``:
    the failing tests or claims (test ids may hold commas and spaces); ``data``: a tracer's
    output."""

    kind: str
    status: str
    seconds: float
    detail: tuple[str, ...] = ()
    data: Any = None


@dataclass(frozen=True)
class Task:
    """Apply ``text`` to ``file`` in the worker's copy (``None``: the unmutated tree), then
    run ``steps`` until one fails (all of them with ``run_all``)."""

    file: str | None
    text: str | None
    steps: tuple[Step, ...]
    run_all: bool = False
    tag: str = ""


# --------------------------------------------------------------------------------------------
# Worker side
# --------------------------------------------------------------------------------------------

_COPY: Path | None = None
_RESULTS: Path | None = None


def _init_worker(tree: str, base: str) -> None:
    global _COPY, _RESULTS
    os.environ.update(_THREADS)
    sys.dont_write_bytecode = True  # no child writes a .pyc of a mutant into the copy
    for name in PRELOAD:
        try:
            __import__(name)
        except Exception:  # noqa: BLE001 - an optional library; the tests say if it is needed
            pass
    work = Path(tempfile.mkdtemp(prefix=f"worker-{os.getpid()}-", dir=base))
    _COPY = Path(shutil.copytree(tree, work / "tree", symlinks=True))
    _RESULTS = work / "results"
    _RESULTS.mkdir()


class _LineTracer:
    """``sys.settrace`` tracer recording ``(site, line)`` of the site files only."""

    def __init__(self, root: Path, sites: tuple[str, ...]) -> None:
        self.files = {str(root / s): s for s in sites}
        self.lines: set[tuple[str, int]] = set()

    def _local(self, frame: Any, event: str, arg: Any) -> Any:
        if event == "line":
            self.lines.add((self.files[frame.f_code.co_filename], frame.f_lineno))
        return self._local

    def __call__(self, frame: Any, event: str, arg: Any) -> Any:
        if event == "call" and frame.f_code.co_filename in self.files:
            self.lines.add((self.files[frame.f_code.co_filename], frame.f_lineno))
            return self._local
        return None

    def start(self) -> None:
        self.lines = set()
        threading.settrace(self)
        sys.settrace(self)

    def stop(self) -> set[tuple[str, int]]:
        sys.settrace(None)
        threading.settrace(None)  # type: ignore[arg-type]
        return self.lines


class _TestTracer:
    """pytest plugin: per test, the site lines it runs, its duration and its outcome."""

    def __init__(self, root: Path, sites: tuple[str, ...]) -> None:
        self.tracer = _LineTracer(root, sites)
        self.tests: dict[str, dict[str, Any]] = {}

    def pytest_runtest_protocol(self, item: Any, nextitem: Any) -> None:
        self._t0 = time.perf_counter()
        self.tests[item.nodeid] = {"passed": True}
        self.tracer.start()

    def pytest_runtest_logreport(self, report: Any) -> None:
        rec = self.tests.get(report.nodeid)
        if rec is not None and (report.failed or (report.when == "call" and report.skipped)):
            rec["passed"] = rec["passed"] and not report.failed
            rec["skipped"] = rec.get("skipped", False) or report.skipped
        if report.when == "teardown" and rec is not None:
            rec["lines"] = sorted(self.tracer.stop())
            rec["seconds"] = time.perf_counter() - self._t0


def _failures(log: Path) -> list[str]:
    """The test ids (or files, for a collection error) of pytest's ``-rfE`` summary lines."""
    out = []
    for line in log.read_text(errors="replace").splitlines():
        if line.startswith(("FAILED ", "ERROR ")):
            tid = line.split(" ", 1)[1].split(" - ")[0].strip()
            if tid:  # an empty id would make the killers' re-check run every test
                out.append(tid)
    return out


def _collection_failed(log: Path) -> bool:
    """Whether pytest's log shows a test module that failed to import (``ERROR collecting``):
    a mutant that breaks the import of its module is killed, though pytest then exits with a
    usage error (no collector for the requested ids)."""
    return "ERROR collecting " in log.read_text(errors="replace")


def _child(step: Step, log: Path, data_out: Path) -> int:
    """The body of a forked child (never returns normally in the harness)."""
    assert _COPY is not None and _RESULTS is not None
    os.chdir(_COPY)
    sys.path.insert(0, str(_COPY))
    os.environ["SIMLEMMA_RESULTS"] = str(_RESULTS)
    if step.kind in ("pytest", "pytest-all", "trace-tests"):
        import pytest

        args = ["-q", "--tb=line", "-p", "no:cacheprovider", "-rfE", *step.ids]
        if step.kind == "pytest":
            return int(pytest.main(["-x", *args]))
        if step.kind == "pytest-all":
            return int(pytest.main(args))
        plugin = _TestTracer(_COPY, step.sites)
        rc = int(pytest.main(["-q", "--tb=line", "-p", "no:cacheprovider", "-rfE", *step.ids],
                             plugins=[plugin]))  # fmt: skip
        data_out.write_text(json.dumps(plugin.tests))
        return 0 if rc in (0, 1) else rc
    if step.kind == "check":
        from proofs_check.ledger import all_claims
        from simlemma_app.cli import main

        known = {c.id for c in all_claims()}
        ids = [i for i in step.ids if i in known]  # a claim removed since the trace kills nothing
        if not ids:
            return 0
        return int(main(["check", "--only", ",".join(ids), "--no-report", "--no-store",
                         "--jobs", "1", "--json", str(data_out)]))  # fmt: skip
    if step.kind == "list-claims":
        from proofs_check.ledger import all_claims

        data_out.write_text(json.dumps([c.id for c in all_claims() if not c.measured]))
        return 0
    if step.kind == "trace-claims":
        from proofs_check.ledger import PROFILES, get, run_check

        tracer = _LineTracer(_COPY, step.sites)
        out = {}
        for cid in step.ids:
            c = get(cid)
            t0 = time.perf_counter()
            tracer.start()
            evidence = [run_check(cid, name, PROFILES["quick"]) for name, _ in c.checks]
            lines = tracer.stop()
            out[cid] = {"lines": sorted(lines), "seconds": time.perf_counter() - t0,
                        "passed": all(e["passed"] for e in evidence)}  # fmt: skip
        data_out.write_text(json.dumps(out))
        return 0
    raise ValueError(f"step kind = {step.kind!r} is not one of pytest, check, trace-*")


def _run_step(step: Step, log: Path) -> StepResult:
    data_out = log.with_suffix(".json")
    t0 = time.perf_counter()
    pid = os.fork()
    if pid == 0:  # the child
        code = 3
        try:
            os.setpgid(0, 0)
            fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            null = os.open(os.devnull, os.O_RDONLY)
            os.dup2(null, 0)
            os.dup2(fd, 1)
            os.dup2(fd, 2)
            code = _child(step, log, data_out)
        except BaseException:  # noqa: BLE001 - report it in the log and exit non-zero
            import traceback

            traceback.print_exc()
        finally:
            try:
                sys.stdout.flush()
                sys.stderr.flush()
            finally:
                os._exit(code)
    deadline = t0 + step.timeout
    status = None
    while status is None:
        done, st = os.waitpid(pid, os.WNOHANG)
        if done:
            if os.WIFSIGNALED(st):
                status = "crash"
            elif os.WEXITSTATUS(st) == 0:
                status = "pass"
            elif step.kind.startswith("pytest") and os.WEXITSTATUS(st) in (4, 5):
                # a usage error or no test collected: not a kill, unless a test module failed
                # to import (pytest then finds no collector for the ids: exit 4)
                status = "fail" if _collection_failed(log) else "error"
            else:
                status = "fail"
            break
        if time.perf_counter() > deadline:
            try:
                os.killpg(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            os.waitpid(pid, 0)
            status = "timeout"
            break
        time.sleep(0.02)
    seconds = time.perf_counter() - t0
    # reap whatever the child's group left behind (loky workers of a killed run)
    try:
        os.killpg(pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    data = None
    if data_out.exists():
        try:
            data = json.loads(data_out.read_text())
        except ValueError:
            data = None
        data_out.unlink()
    detail: tuple[str, ...] = ()
    if status == "fail" and step.kind.startswith("pytest"):
        detail = tuple(_failures(log))
    elif status == "fail" and step.kind == "check" and isinstance(data, dict):
        detail = tuple(c["id"] for c in data.get("claims", []) if not c.get("ok", True))
    keep = step.kind.startswith(("trace", "list"))
    return StepResult(step.kind, status, seconds, detail, data if keep else None)


def _run_task(task: Task) -> list[StepResult]:
    assert _COPY is not None
    logs = _COPY.parent / "logs"
    logs.mkdir(exist_ok=True)
    target = None if task.file is None else _COPY / task.file
    original = None if target is None else target.read_bytes()
    stat = None if target is None else target.stat()
    results: list[StepResult] = []
    try:
        if target is not None and task.text is not None:
            for pyc in (target.parent / "__pycache__").glob(f"{target.stem}.*.pyc"):
                pyc.unlink()  # never let a cached bytecode stand in for the mutant
            target.write_text(task.text)
        for i, step in enumerate(task.steps):
            res = _run_step(step, logs / f"step{i}.log")
            results.append(res)
            if res.status != "pass" and not task.run_all:
                break
    finally:
        if target is not None and original is not None and stat is not None:
            target.write_bytes(original)
            os.utime(target, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    return results


# --------------------------------------------------------------------------------------------
# Harness side
# --------------------------------------------------------------------------------------------


@dataclass
class Pool:
    """``jobs`` workers, each with its own copy of ``tree``; :meth:`submit` returns a future of
    the task's step results."""

    tree: Path
    jobs: int
    base: Path
    _ex: ProcessPoolExecutor | None = field(default=None, init=False)

    def __enter__(self) -> Pool:
        os.environ.update(_THREADS)  # the workers start with them (and write no bytecode)
        self._ex = ProcessPoolExecutor(self.jobs, mp_context=get_context("spawn"),
                                       initializer=_init_worker,
                                       initargs=(str(self.tree), str(self.base)))  # fmt: skip
        return self

    def __exit__(self, *exc: object) -> None:
        assert self._ex is not None
        self._ex.shutdown(wait=True, cancel_futures=True)

    def submit(self, task: Task) -> Any:
        assert self._ex is not None
        return self._ex.submit(_run_task, task)
