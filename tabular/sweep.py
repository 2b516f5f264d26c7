"""One resumable sweep runner for every sweep of the package (``simlemma explore``, ``simlemma
validate``): local processes through joblib, or a ``dask.distributed`` cluster, unchanged.

A sweep is a list of tasks ``(name, config)`` and one pure function ``fn(config) -> record`` (a
JSON-ready dict; the same configuration always gives the same record), or ``fn(config) ->
(record, timing)`` when it also measures wall-clock time: the timing (a dict) is returned
beside the records, never written into them, so records stay byte-identical. :func:`run_sweep`

* loads the finished records of ``out/<name>.json`` whose stored configuration equals the
  requested one (a different one is an error: another sweep's directory), so a killed sweep
  resumes where it stopped;
* runs the others through ``backend``: ``"loky"`` (joblib's local processes, ``jobs`` of them;
  ``jobs=1`` runs in this process) or ``"dask"`` (the ``Client`` given, or one connected to
  ``scheduler``, or the current one; ``jobs`` is then the cluster's business);
* writes each record from *this* process as it arrives (so workers on other machines need no
  access to ``out``), atomically (a temporary file in the same directory, then ``os.replace``),
  as canonical JSON (sorted keys, one-space indent, a final newline), with the mode the
  user's umask gives;
* returns the records in task order, whatever order they finished in.

A killed and resumed sweep therefore ends with the same bytes as an uninterrupted one, and a
local run and a cluster run write the same records.
"""

from __future__ import annotations

import json
import os
import signal
import tempfile
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ._options import check_callable, check_path, show

__all__ = [
    "BACKENDS", "SweepOutcome", "atomic_target", "canonical_json", "ignore_interrupts",
    "shield_worker_starts", "dask_client",
    "load_record", "make_dirs",
    "remove_empty", "run_sweep", "write_atomic"]

BACKENDS = ("loky", "dask")

#: The most local worker processes ``jobs`` may ask for (``-1`` asks for every core).
MAX_JOBS = 1024


def canonical_json(data: Any) -> str:
    """``data`` as the sweep's canonical JSON text (sorted keys, indent 1, final newline)."""
    return json.dumps(data, indent=1, sort_keys=True, allow_nan=True) + "\n"


@contextmanager
def atomic_target(path: str | os.PathLike[str]) -> Iterator[str]:
    """A temporary file name beside ``path`` to write to; on success it becomes ``path``
    (``os.replace``: readers see the old file or the new one, never a part), with the mode
    ``0o666`` minus the user's umask, as ``open`` would give it. On any failure the temporary
    file is removed, and an ``OSError`` that names no file (a full disk while writing) is
    raised again naming ``path``."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        yield tmp
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException as exc:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(exc, OSError) and (not exc.filename or exc.filename == tmp):
            raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from exc
        raise


def write_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` atomically (:func:`atomic_target`, with an fsync)."""
    with atomic_target(path) as tmp, open(tmp, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())


@dataclass(frozen=True, eq=False)
class SweepOutcome:
    """The records of a sweep in task order, how many were run or loaded, and the timings of
    the runs computed now (task name -> timing dict, for functions that return one)."""

    records: list[dict[str, Any]]
    ran: int
    loaded: int
    timings: dict[str, dict[str, Any]]


def _check_tasks(tasks: Sequence[tuple[str, dict[str, Any]]]) -> list[tuple[str, dict]]:
    if isinstance(tasks, (str, bytes, dict)) or not isinstance(tasks, (list, tuple)):
        raise TypeError(f"tasks must be a list of (name, config) pairs, got {show(tasks)}")
    out = []
    seen: set[str] = set()
    for i, task in enumerate(tasks):
        if not (isinstance(task, tuple) and len(task) == 2):
            raise ValueError(f"tasks[{i}] must be a (name, config) pair, got {show(task)}")
        name, config = task
        if not isinstance(name, str) or not name or "/" in name or name.startswith("."):
            raise ValueError(f"tasks[{i}] name = {show(name)} must be a non-empty file name")
        if name in seen:
            raise ValueError(f"tasks[{i}] name = {show(name)} is repeated")
        if not isinstance(config, dict):
            raise ValueError(f"tasks[{i}] config must be a dict, got {type(config).__name__}")
        seen.add(name)
        out.append((name, config))
    return out


def _load(path: Path, config: dict[str, Any], config_key: str) -> dict[str, Any] | None:
    if not path.exists():
        return None
    try:
        record = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise ValueError(f"{path} is not a readable JSON record: {exc}") from exc
    if not isinstance(record, dict) or config_key not in record:
        raise ValueError(f"{path} is not a sweep record (no {config_key!r} field)")
    # compare through JSON, as the record was stored (tuples become lists)
    wanted = json.loads(canonical_json(config))
    if record[config_key] != wanted:
        old = record[config_key] if isinstance(record[config_key], dict) else {}
        diff = sorted(k for k in set(wanted) | set(old) if wanted.get(k) != old.get(k))
        raise ValueError(
            f"{path} holds a run with a different configuration (differs in {diff}); use "
            "another output directory or delete it"
        )
    return record


def load_record(path: str | os.PathLike[str], config: dict[str, Any],
                config_key: str = "config") -> dict[str, Any] | None:  # fmt: skip
    """The stored record at ``path`` of the run of ``config`` (what :func:`run_sweep` would
    load instead of running it), ``None`` when there is none; ``ValueError`` when the file is
    not a record or holds another configuration. Reads only."""
    return _load(Path(path), config, config_key)


def ignore_interrupts() -> None:
    """Initializer of local worker processes: they ignore SIGINT, so a Ctrl-C (which a terminal
    sends to the whole process group) interrupts only the process that started them, which
    then shuts them down; a worker never prints a traceback of its own."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def shield_worker_starts() -> None:
    """Make loky start its worker processes with SIGINT ignored (installed once, idempotent).

    A worker starts by importing numpy and the package, before its initializer
    (:func:`ignore_interrupts`) runs: a Ctrl-C in that second would make it print a traceback
    of its own. An ignored signal stays ignored through fork and exec, so loky's method that
    forks the workers (``_adjust_process_count``) runs with SIGINT ignored for the
    milliseconds it takes, when it runs on the main thread; a worker then ignores SIGINT from
    its first instruction. (A worker that loky restarts later, from its own thread, is
    covered by the initializer only.)"""
    import threading

    try:
        from joblib.externals.loky.process_executor import ProcessPoolExecutor
    except ImportError:  # pragma: no cover - joblib is a dependency
        return
    original = ProcessPoolExecutor._adjust_process_count
    if getattr(original, "_ignores_sigint", False):
        return

    def adjust(self: Any) -> None:
        if threading.current_thread() is not threading.main_thread():
            return original(self)
        handler = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            return original(self)
        finally:
            signal.signal(signal.SIGINT, handler)

    adjust._ignores_sigint = True  # type: ignore[attr-defined]
    ProcessPoolExecutor._adjust_process_count = adjust  # type: ignore[method-assign]


def dask_client(client: Any, scheduler: str | None) -> tuple[Any, bool]:
    """The dask client to submit to, and whether this call created it (then the caller closes
    it): ``client`` itself, a new client of the scheduler at address ``scheduler`` (an
    unreachable one is a ``ValueError`` naming it, after dask's connect timeout,
    ``distributed.comm.timeouts.connect``), or the current client."""
    try:
        from dask.distributed import Client, get_client
    except ImportError as exc:  # pragma: no cover - dask is a test dependency
        raise ModuleNotFoundError(
            "backend='dask' needs dask.distributed: pip install 'simlemma[dask]'"
        ) from exc
    if client is not None:
        return client, False
    if scheduler is not None:
        try:
            return Client(scheduler), True
        except OSError as exc:  # unreachable (a timeout), refused, or not a scheduler
            raise ValueError(f"scheduler = {scheduler!r}: cannot connect ({exc})") from None
    try:
        return get_client(), False
    except ValueError as exc:
        raise ValueError(
            "backend='dask' needs a cluster: give scheduler='tcp://HOST:PORT' or client=, or "
            "start a dask.distributed Client first"
        ) from exc


def run_sweep(
    fn: Callable[[dict[str, Any]], Any],
    tasks: Sequence[tuple[str, dict[str, Any]]],
    *,
    out: str | os.PathLike[str] | None = None,
    jobs: int = 1,
    backend: str = "loky",
    scheduler: str | None = None,
    client: Any = None,
    progress: Callable[[int, int], None] | None = None,
    config_key: str = "config",
) -> SweepOutcome:
    """Run ``fn(config)`` for every task not already finished in ``out``; see the module.

    Parameters
    ----------
    fn : callable
        A module-level function (it is pickled to the workers) returning a JSON-ready dict
        whose ``config_key`` field is the configuration it ran, or ``(record, timing)``.
    tasks : sequence of (name, config)
        ``name`` is the record's file name without ``.json``; names are unique.
    out : path, optional
        The record directory (created); without it nothing is read or written.
    jobs : int
        Local worker processes for ``backend="loky"`` (``-1``: every core; 1: this process).
    backend : {"loky", "dask"}
    scheduler : str, optional
        A dask scheduler address (``tcp://host:8786``) to connect to (``backend="dask"``).
    client : dask.distributed.Client, optional
        An existing client (``backend="dask"``; it is not closed afterwards).
    progress : callable ``(done, total)``, optional
        Called after each finished task (loaded ones count as done at the start).
    config_key : str, optional
        The record field that holds the configuration.

    Every argument is checked before anything runs or is written: ``fn`` and ``progress``
    callable, ``tasks`` a list or tuple of pairs, ``out`` ``None`` or a path, ``jobs`` an
    integer in ``[1, MAX_JOBS]`` or ``-1`` (a ``bool`` is refused), ``backend`` one of
    :data:`BACKENDS`, ``scheduler`` ``None`` or a non-empty string, ``config_key`` a non-empty
    string; ``TypeError`` or ``ValueError`` naming the argument.
    """
    check_callable(fn, "fn", optional=False)
    tasks = _check_tasks(tasks)
    if not isinstance(backend, str) or backend not in BACKENDS:
        raise ValueError(f"backend = {show(backend)} is not one of {list(BACKENDS)}")
    if (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs == 0 or jobs < -1
            or jobs > MAX_JOBS):  # fmt: skip
        raise ValueError(f"jobs = {show(jobs)} must be a positive integer up to {MAX_JOBS} or -1")
    if scheduler is not None and (not isinstance(scheduler, str) or not scheduler.strip()):
        raise ValueError(f"scheduler = {show(scheduler)} must be an address such as "
                         "'tcp://HOST:8786'")  # fmt: skip
    check_callable(progress, "progress")
    if not isinstance(config_key, str) or not config_key:
        raise ValueError(f"config_key = {show(config_key)} must be a non-empty string")
    check_path(out, "out")
    if backend == "loky" and (scheduler is not None or client is not None):
        raise ValueError("scheduler and client need backend='dask'")
    out_dir = None if out is None else Path(out)
    made: list[Path] = []
    if out_dir is not None:
        if out_dir.exists() and not out_dir.is_dir():
            raise ValueError(f"out = {str(out_dir)!r} exists and is not a directory")
        made = make_dirs(out_dir)
    try:
        return _sweep(fn, tasks, out_dir, jobs, backend, scheduler, client, progress, config_key)
    except BaseException:  # interrupted or failed: no empty directory is left behind
        remove_empty(made)
        raise


def make_dirs(path: Path) -> list[Path]:
    """``path.mkdir(parents=True, exist_ok=True)``, returning the directories it created
    (deepest first), so that a failed run can remove them again (:func:`remove_empty`)."""
    made = []
    p = Path(path)
    while not p.exists():
        made.append(p)
        p = p.parent
    Path(path).mkdir(parents=True, exist_ok=True)
    return made


def remove_empty(made: Sequence[Path]) -> None:
    """Remove the directories of :func:`make_dirs` that are still empty (deepest first)."""
    for d in made:
        try:
            d.rmdir()
        except OSError:
            return  # not empty (finished work is kept), or gone


def _sweep(fn, tasks, out_dir, jobs, backend, scheduler, client, progress, config_key):
    """The body of :func:`run_sweep`, after its checks (trusted arguments)."""
    records: dict[str, dict[str, Any]] = {}
    todo: list[tuple[str, dict[str, Any]]] = []
    for name, config in tasks:
        old = None if out_dir is None else _load(out_dir / f"{name}.json", config, config_key)
        if old is None:
            todo.append((name, config))
        else:
            records[name] = old
    loaded = len(records)
    total = len(tasks)
    if progress is not None:
        progress(loaded, total)

    timings: dict[str, dict[str, Any]] = {}

    def finish(name: str, result: Any) -> None:
        record = result
        if isinstance(result, tuple):
            record, timings[name] = result
        text = canonical_json(record)
        records[name] = json.loads(text)  # what a resumed run would load
        if out_dir is not None:
            write_atomic(out_dir / f"{name}.json", text)
        if progress is not None:
            progress(len(records), total)

    if todo:
        if backend == "dask":
            from dask.distributed import as_completed

            c, owned = dask_client(client, scheduler)
            futures: dict[Any, str] = {}
            try:
                futures = {c.submit(fn, config, pure=False): name for name, config in todo}
                for fut in as_completed(list(futures)):
                    finish(futures[fut], fut.result())
            except BaseException:  # an interrupt or a failed run: nothing left running
                if futures:
                    c.cancel(list(futures))
                raise
            finally:
                if owned:
                    c.close()
        elif jobs == 1 or len(todo) == 1:
            for name, config in todo:
                finish(name, fn(config))
        else:
            from joblib import Parallel, delayed, parallel_config

            with parallel_config(backend="loky", initializer=ignore_interrupts):
                shield_worker_starts()
                results = Parallel(n_jobs=jobs, return_as="generator_unordered")(
                    delayed(_named)(fn, name, config) for name, config in todo
                )
                for name, record in results:
                    finish(name, record)
    return SweepOutcome(records=[records[n] for n, _ in tasks], ran=len(todo), loaded=loaded,
                        timings=timings)


def _named(
    fn: Callable[[dict[str, Any]], Any], name: str, config: dict[str, Any]
) -> tuple[str, Any]:
    return name, fn(config)
