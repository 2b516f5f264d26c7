"""The shared sweep runner (tabular.sweep): the same records serially, with joblib and on a dask
LocalCluster; a killed sweep resumes to the same bytes; bad input is refused by name."""

from __future__ import annotations

import json

import pytest

from tabular.explore import _resolve, _sweep_task
from tabular.sweep import canonical_json, run_sweep


def _explore_tasks(n_seeds: int = 3) -> list[tuple[str, dict]]:
    tasks = []
    for agent in ("mbie", "qlearning"):
        for seed in range(n_seeds):
            config, _ = _resolve("riverswim", agent, 200, seed, None, None, {})
            tasks.append((f"{agent}__seed{seed}", config))
    return tasks


def _bytes(directory) -> dict[str, bytes]:
    """The records of a directory (``*.json``; a stray temporary file is not a record)."""
    return {p.name: p.read_bytes() for p in sorted(directory.glob("*.json"))}


def test_serial_and_joblib_give_the_same_records_in_task_order(tmp_path):
    tasks = _explore_tasks()
    serial = run_sweep(_sweep_task, tasks, out=tmp_path / "a")
    parallel = run_sweep(_sweep_task, tasks, out=tmp_path / "b", jobs=2)
    assert [r["config"] for r in serial.records] == [json.loads(canonical_json(c))
                                                     for _, c in tasks]  # fmt: skip
    assert serial.records == parallel.records
    assert _bytes(tmp_path / "a") == _bytes(tmp_path / "b")
    assert set(serial.timings) == {n for n, _ in tasks}  # timings apart, per run computed
    assert serial.ran == parallel.ran == len(tasks) and serial.loaded == 0


def test_a_killed_sweep_resumes_to_the_same_bytes(tmp_path):
    tasks = _explore_tasks()
    full = run_sweep(_sweep_task, tasks, out=tmp_path / "full")
    part = tmp_path / "part"
    run_sweep(_sweep_task, tasks[:2], out=part)  # as if killed after two records
    (part / ".mbie__seed2.json.123.tmp").write_text("{")  # a half-written temporary file
    resumed = run_sweep(_sweep_task, tasks, out=part)
    assert resumed.loaded == 2 and resumed.ran == len(tasks) - 2
    assert resumed.records == full.records
    assert {k: v for k, v in _bytes(part).items()} == _bytes(tmp_path / "full")
    again = run_sweep(_sweep_task, tasks, out=part)
    assert again.ran == 0 and again.loaded == len(tasks)


def test_a_directory_of_another_sweep_is_refused(tmp_path):
    tasks = _explore_tasks(1)
    run_sweep(_sweep_task, tasks, out=tmp_path)
    other = [(name, {**config, "steps": 100}) for name, config in tasks]
    with pytest.raises(ValueError, match="different configuration.*steps"):
        run_sweep(_sweep_task, other, out=tmp_path)
    (tmp_path / "mbie__seed0.json").write_text("not json")
    with pytest.raises(ValueError, match="mbie__seed0.json"):
        run_sweep(_sweep_task, tasks, out=tmp_path)


def test_records_are_written_with_the_users_umask(tmp_path):
    import os

    old = os.umask(0o022)
    try:
        run_sweep(_sweep_task, _explore_tasks(1)[:1], out=tmp_path)
    finally:
        os.umask(old)
    (path,) = tmp_path.glob("*.json")
    assert path.stat().st_mode & 0o777 == 0o644


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(jobs=0), "jobs"),
        (dict(jobs=True), "jobs"),
        (dict(backend="spark"), "backend"),
        (dict(scheduler="tcp://x:1"), "scheduler"),
    ],
)
def test_bad_arguments_are_refused_by_name(kw, match):
    with pytest.raises(ValueError, match=match):
        run_sweep(_sweep_task, _explore_tasks(1), **kw)


@pytest.mark.parametrize(
    "tasks, match",
    [
        ([("a", {}), ("a", {})], "repeated"),
        ([("", {})], "name"),
        ([("../x", {})], "name"),
        ([("a", [1])], "config"),
        ([("a",)], "pair"),
    ],
)
def test_bad_tasks_are_refused(tasks, match):
    with pytest.raises(ValueError, match=match):
        run_sweep(_sweep_task, tasks)


def test_out_must_be_a_directory(tmp_path):
    f = tmp_path / "file"
    f.write_text("")
    with pytest.raises(ValueError, match="out"):
        run_sweep(_sweep_task, _explore_tasks(1), out=f)


def _deep_tasks() -> list[tuple[str, dict]]:
    from deep.validate import vmi_vs_bbe

    tasks = []
    for c in vmi_vs_bbe.configs("quick", 1)[:: 10][:3]:
        c = json.loads(json.dumps(c))
        c["dqn"]["steps"] = 150
        c["dqn"]["learning_starts"] = 20
        tasks.append((c["id"], c))
    return tasks


def test_a_dask_local_cluster_writes_the_same_records_as_a_local_run(tmp_path):
    """Processes, one thread per worker: the explore sweep and a deep validation sweep give
    the records of the local run (byte-identical for the deep records, which hold no time)."""
    distributed = pytest.importorskip("dask.distributed")
    pytest.importorskip("torch")
    from deep.validate.vmi_vs_bbe import run as deep_run

    explore, deep = _explore_tasks(2), _deep_tasks()
    local_e = run_sweep(_sweep_task, explore, out=tmp_path / "le")
    local_d = run_sweep(deep_run, deep, out=tmp_path / "ld", jobs=2)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:  # fmt: skip
        with distributed.Client(cluster) as client:
            dask_e = run_sweep(_sweep_task, explore, out=tmp_path / "de", backend="dask",
                               client=client)  # fmt: skip
            dask_d = run_sweep(deep_run, deep, out=tmp_path / "dd", backend="dask",
                               scheduler=cluster.scheduler_address)  # fmt: skip
    assert dask_e.records == local_e.records
    assert _bytes(tmp_path / "de") == _bytes(tmp_path / "le")
    assert dask_d.records == local_d.records
    assert _bytes(tmp_path / "dd") == _bytes(tmp_path / "ld")
