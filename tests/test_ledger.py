"""The claims ledger: every claim earns its status under the quick profile, every claim has a
tagged test, and the command and report behave."""

import json

import numpy as np
import pytest

from proofs_check.ledger import PROFILES, REGISTRY, Status, all_claims, run_check
from proofs_check.report import claims_markdown
from proofs_check.runner import run_ledger
from simlemma_app.cli import main
from tabular import cfn

CLAIMS = all_claims()


@pytest.mark.parametrize(
    "claim_id", [pytest.param(c.id, marks=pytest.mark.claim(c.id)) for c in CLAIMS]
)
def test_claim_earns_its_status(claim_id):
    c = REGISTRY[claim_id]
    assert c.checks, f"claim {claim_id} has no check"
    for name, _ in c.checks:
        ev = run_check(claim_id, name, PROFILES["quick"])
        assert ev["passed"], f"{claim_id}/{name}: {ev['summary']}\n{ev['details']}"


def test_every_claim_has_a_tagged_test(request):
    tagged = {
        m.args[0]
        for item in request.session.items
        for m in item.iter_markers(name="claim")
        if m.args
    }
    missing = [c.id for c in CLAIMS if c.id not in tagged]
    assert not missing, f"claims without a test tagged @pytest.mark.claim(id): {missing}"


def test_errata_name_what_is_wrong():
    for c in CLAIMS:
        if c.status in (Status.TEXT_ERROR, Status.FALSE):
            assert c.erratum and len(c.erratum) > 40, c.id


def test_a_failing_check_is_reported_not_raised(monkeypatch):
    c = CLAIMS[0]

    def broken(profile):
        raise ArithmeticError("boom")

    monkeypatch.setattr(c, "checks", [("broken", broken)])
    res = run_ledger("quick", only=[c.id])
    assert res.claims[0].status == "check failed" and res.failed
    assert "boom" in res.claims[0].evidence[0]["summary"]


def test_report_is_deterministic():
    ids = [CLAIMS[0].id]
    a = claims_markdown(run_ledger("quick", only=ids))
    b = claims_markdown(run_ledger("quick", only=ids))
    assert a == b and a.startswith("<!-- GENERATED")


def test_check_command_runs_and_writes_report(tmp_path, capsys):
    out_md, out_json = tmp_path / "claims.md", tmp_path / "ledger.json"
    code = main(["check", "--only", CLAIMS[0].id, "--report", str(out_md), "--json", str(out_json)])
    assert code == 0
    assert out_md.read_text().startswith("<!-- GENERATED")
    d = json.loads(out_json.read_text())
    assert d["claims"][0]["id"] == CLAIMS[0].id
    assert "all statuses earned" in capsys.readouterr().out


def test_check_only_unknown_id_points_to_the_list_of_valid_ids(capsys):
    """The unknown id, a few close matches and the pointer, never every id (short messages)."""
    code = main(["check", "--only", "thm-99", "--no-report"])
    err = capsys.readouterr().err
    assert code == 2 and "thm-99" in err and "simlemma check --list" in err
    assert "thm-1" in err and len(err) < 200


def test_dask_backend_gives_the_same_statuses():
    distributed = pytest.importorskip("dask.distributed")
    ids = [c.id for c in CLAIMS[:3]]
    with distributed.LocalCluster(
        n_workers=2, processes=False, dashboard_address=None
    ) as cluster, distributed.Client(cluster):
        res = run_ledger("quick", only=ids, jobs=2, backend="dask")
    local = run_ledger("quick", only=ids)
    assert [c.status for c in res.claims] == [c.status for c in local.claims]


def test_dask_backend_without_a_client_is_a_clear_error():
    pytest.importorskip("dask.distributed")
    with pytest.raises(RuntimeError, match="Client"):
        run_ledger("quick", only=[CLAIMS[0].id], jobs=2, backend="dask")


def test_loky_backend_gives_the_same_statuses():
    ids = [c.id for c in CLAIMS[:3]]
    par = run_ledger("quick", only=ids, jobs=2)
    seq = run_ledger("quick", only=ids)
    assert [c.to_dict()["evidence"] for c in par.claims] == [
        c.to_dict()["evidence"] for c in seq.claims
    ]


# --------------------------------------------------------------------------------------------
# Blocked Monte Carlo draws (proofs_check.blocks): the full profile draws up to 10**6 samples
# of shape (n, d) in blocks of rows; the numbers, the reductions and the generator state must
# be exactly those of the one-shot draw, so the evidence does not depend on the block size.
# --------------------------------------------------------------------------------------------


def _one_shot_and_blocked(sample, shape, reduce, block_elements):
    from proofs_check.blocks import reduce_rows

    a, b = np.random.default_rng(7), np.random.default_rng(7)
    whole = reduce(sample(a, shape))
    blocked = reduce_rows(sample, b, shape, reduce, block_elements=block_elements)
    return whole, blocked, a.bit_generator.state, b.bit_generator.state


@pytest.mark.parametrize("law", list(cfn.ZERO_MEAN_UNIT_VARIANCE))
@pytest.mark.parametrize("shape, block", [((1001, 3, 5), 64), ((257, 10, 1), 7), ((40, 1, 1), 1)])
def test_blocked_draw_equals_the_one_shot_draw(law, shape, block):
    sample, _ = cfn.ZERO_MEAN_UNIT_VARIANCE[law]
    whole, blocked, state_a, state_b = _one_shot_and_blocked(
        sample, shape, cfn.inverse_count_estimate, block
    )
    np.testing.assert_array_equal(blocked, whole)
    assert state_a == state_b
    whole, blocked, state_a, state_b = _one_shot_and_blocked(
        sample, shape[:2], lambda x: x.mean(-1) ** 2, block
    )
    np.testing.assert_array_equal(blocked, whole)
    assert state_a == state_b


def test_replayed_gamma_and_multinomial_equal_the_one_shot_draw():
    """The draws of the eq-2.2 check: every gamma row, then every multinomial count; blocked,
    a copy of the generator replays the gamma rows while the generator draws the counts."""
    import copy

    from proofs_check.blocks import row_blocks

    trials, rows, S, n = 503, 4, 3, 10
    a, b = np.random.default_rng(3), np.random.default_rng(3)
    T = a.gamma(1.0, size=(trials, rows, S))
    T[: trials // 2] = 1.0
    T /= T.sum(-1, keepdims=True)
    err = np.abs(T - a.multinomial(n, T) / n).sum(-1).max(-1)
    blocks = list(row_blocks(trials, (rows, S), block_elements=50))
    assert len(blocks) > 10 and blocks[-1].stop == trials
    replay = copy.deepcopy(b)
    for blk in blocks:
        b.gamma(1.0, size=(blk.stop - blk.start, rows, S))
    err_b = np.empty(trials)
    for blk in blocks:
        T_b = replay.gamma(1.0, size=(blk.stop - blk.start, rows, S))
        T_b[: max(0, trials // 2 - blk.start)] = 1.0
        T_b /= T_b.sum(-1, keepdims=True)
        err_b[blk] = np.abs(T_b - b.multinomial(n, T_b) / n).sum(-1).max(-1)
    np.testing.assert_array_equal(err_b, err)
    assert a.bit_generator.state == b.bit_generator.state


def test_a_killed_check_resumes_from_its_store_to_the_same_bytes(tmp_path):
    """kill -9 during ``simlemma check --store DIR``, then the same command again: the report and
    the JSON are byte-identical to an uninterrupted run's."""
    import signal
    import subprocess
    import sys
    import time

    ids = ",".join(c.id for c in CLAIMS[:8])

    def argv(tag, store):
        return [sys.executable, "-m", "simlemma_app", "check", "--only", ids, "--store",
                str(store), "--report", str(tmp_path / f"{tag}.md"), "--json",
                str(tmp_path / f"{tag}.json")]  # fmt: skip

    subprocess.run(argv("whole", tmp_path / "s1"), check=True, capture_output=True)
    store = tmp_path / "s2"
    proc = subprocess.Popen(argv("killed", store), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)  # fmt: skip
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        if store.is_dir() and len(list(store.glob("*.json"))) >= 3:
            break
        time.sleep(0.02)
    killed = proc.poll() is None
    if killed:
        proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = len(list(store.glob("*.json")))
    subprocess.run(argv("resumed", store), check=True, capture_output=True)
    total = len(list(store.glob("*.json")))
    assert killed and 1 <= done < total  # it was stopped part-way, with some checks stored
    assert (tmp_path / "resumed.md").read_bytes() == (tmp_path / "whole.md").read_bytes()
    assert (tmp_path / "resumed.json").read_bytes() == (tmp_path / "whole.json").read_bytes()


def test_parallel_workers_read_the_callers_results_directory(tmp_path, monkeypatch):
    # loky keeps its worker processes between calls, with the environment and working
    # directory they were started with; a later run_ledger from another SIMLEMMA_RESULTS
    # (or directory) must still read that run's records, not the first run's.
    cid = "fig-3.2-accuracy"
    assert REGISTRY[cid].measured
    seen = []
    for name in ("first", "second"):
        monkeypatch.setenv("SIMLEMMA_RESULTS", str(tmp_path / name))
        (tmp_path / name).mkdir()
        monkeypatch.chdir(tmp_path / name)
        res = run_ledger("quick", only=[cid], jobs=2)
        text = json.dumps([r.evidence for r in res.claims], default=str)
        seen.append((str(tmp_path / "first") in text, str(tmp_path / "second") in text))
    assert seen == [(True, False), (False, True)]


@pytest.mark.parametrize("caller_dir_exists", [True, False])
def test_a_task_from_another_process_runs_with_the_callers_results_and_directory(
    tmp_path, monkeypatch, caller_dir_exists
):
    # What a worker of any backend (loky, or a dask worker on another host) does with the
    # caller's (pid, cwd, $SIMLEMMA_RESULTS): take them for the task, then restore its own. A
    # caller directory the worker cannot see (another host) is left alone; the results
    # directory is still the caller's.
    import os

    from proofs_check import runner

    worker_dir, caller_dir = tmp_path / "worker", tmp_path / "caller"
    worker_dir.mkdir()
    if caller_dir_exists:
        caller_dir.mkdir()
    monkeypatch.chdir(worker_dir)
    monkeypatch.setenv("SIMLEMMA_RESULTS", "worker-results")
    caller = (os.getpid() + 1, str(caller_dir), "caller-results")
    with runner._as_caller(caller):
        inside = (os.getcwd(), os.environ.get("SIMLEMMA_RESULTS"))
    after = (os.getcwd(), os.environ.get("SIMLEMMA_RESULTS"))
    assert inside == (str(caller_dir if caller_dir_exists else worker_dir), "caller-results")
    assert after == (str(worker_dir), "worker-results")
    # a caller without $SIMLEMMA_RESULTS: the variable is unset for the task, then restored
    with runner._as_caller((os.getpid() + 1, str(worker_dir), None)):
        assert "SIMLEMMA_RESULTS" not in os.environ
    assert os.environ["SIMLEMMA_RESULTS"] == "worker-results"
    # the caller's own process (threads share its environment): nothing is touched
    with runner._as_caller((os.getpid(), str(caller_dir), "caller-results")):
        assert (os.getcwd(), os.environ["SIMLEMMA_RESULTS"]) == after
