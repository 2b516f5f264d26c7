"""Stored validation records are keyed by the training code as well as the configuration
(deep.validate.runner.code_fingerprint): a change in the code recomputes the quick profile's
records, and makes the committed full profile's measured claims say that their records are
stale instead of retraining or silently reusing them."""

from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path

import pytest

pytest.importorskip("torch")

from deep.validate import base, runner  # noqa: E402
from proofs_check.claims import _measured  # noqa: E402
from proofs_check.ledger import PROFILES, Status  # noqa: E402
from proofs_check.runner import run_ledger  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def test_the_fingerprint_covers_what_the_experiment_imports_and_nothing_else():
    files = runner.code_files("fitted-q")
    for f in ("deep/validate/fitted_q.py", "deep/targets.py",
              "deep/dqn.py", "deep/nets.py", "deep/novelty/exact_counts.py",
              "tabular/rules.py", "tabular/backups.py", "deep/__init__.py",
              "deep/novelty/__init__.py"):  # fmt: skip
        assert f in files, f
    # another experiment, and the modules no record depends on (the registry, the verdict
    # words, the statistics of the summaries, the runner): adding an experiment or changing
    # how an interval is computed leaves stored records valid
    for f in ("deep/validate/cfn_counts.py", "deep/validate/runner.py",
              "deep/validate/__init__.py", "deep/validate/base.py", "deep/validate/stats.py"):
        assert f not in files, f
    assert all(f.startswith(("deep/", "tabular/")) for f in files)
    assert files == sorted(files)
    assert runner.code_fingerprint("fitted-q") == runner.code_fingerprint("fitted-q")
    with pytest.raises(ValueError, match="experiment name = 'nope'"):
        runner.code_files("nope")


def test_a_change_in_the_training_code_changes_the_fingerprint(tmp_path, monkeypatch):
    for pkg in ("deep", "tabular"):
        shutil.copytree(ROOT / pkg, tmp_path / pkg,
                        ignore=shutil.ignore_patterns("__pycache__"))  # fmt: skip
    monkeypatch.setattr(runner, "_ROOT", tmp_path)
    before = {n: runner.code_fingerprint(n) for n in ("fitted-q", "cfn-counts")}
    dqn = tmp_path / "deep" / "dqn.py"
    dqn.write_text(dqn.read_text().replace("next_obs)", "next_obs )", 1))
    assert runner.code_fingerprint("fitted-q") != before["fitted-q"]
    assert runner.code_fingerprint("cfn-counts") != before["cfn-counts"]  # imports deep.dqn
    after = runner.code_fingerprint("fitted-q")
    other = tmp_path / "deep" / "validate" / "cfn_counts.py"
    other.write_text(other.read_text() + "\n# another experiment's module\n")
    assert runner.code_fingerprint("fitted-q") == after


@pytest.fixture
def fake(monkeypatch):
    """A two-run experiment registered as ``fitted-q`` whose code fingerprint the test sets."""
    calls = []

    def run(config):
        calls.append(config["id"])
        return {"config": config, "value": config["seed"]}

    exp = base.Experiment(
        name="fitted-q", title="fake", claim="c", criterion="k", fairness="f",
        configs=lambda profile, seeds: [{"id": f"r{s}", "seed": s} for s in range(2)],
        run=run, summarize=lambda records, profile: {"measured": {}, "verdicts": []},
        rows=lambda records: [{"id": r["config"]["id"]} for r in records],
    )  # fmt: skip
    monkeypatch.setattr(runner, "get", lambda name: exp)
    code = {"fp": "a" * 16}
    monkeypatch.setattr(runner, "code_fingerprint", lambda name: code["fp"])
    return calls, code


def test_quick_records_of_other_code_are_recomputed(fake, tmp_path):
    calls, code = fake
    out = tmp_path / "quick"
    first = runner.validate("fitted-q", "quick", out=out)
    assert (first.ran, first.loaded, first.removed) == (2, 0, 0)
    assert json.loads((out / runner.CODE_FILE).read_text())["fingerprint"] == "a" * 16
    again = runner.validate("fitted-q", "quick", out=out)  # same code: reused
    assert (again.ran, again.loaded) == (0, 2) and calls == ["r0", "r1"]
    code["fp"] = "b" * 16  # the training code changed
    assert runner.stale_records("fitted-q", out) == runner.Staleness("a" * 16, "b" * 16, 2)
    third = runner.validate("fitted-q", "quick", out=out)
    assert (third.ran, third.loaded, third.removed) == (2, 0, 2)
    assert calls == ["r0", "r1", "r0", "r1"]
    assert json.loads((out / runner.CODE_FILE).read_text())["fingerprint"] == "b" * 16
    assert runner.stale_records("fitted-q", out) is None


def test_records_without_a_fingerprint_are_stale(fake, tmp_path):
    out = tmp_path / "old"
    runner.validate("fitted-q", "quick", out=out)
    (out / runner.CODE_FILE).unlink()
    stale = runner.stale_records("fitted-q", out)
    assert stale == runner.Staleness(None, "a" * 16, 2)
    assert "carry no code fingerprint" in stale.describe("fitted-q", "full")


def _full_records(tmp_path, monkeypatch, stored: str | None) -> Path:
    monkeypatch.setenv("SIMLEMMA_RESULTS", str(tmp_path))
    out = runner.default_out("fitted-q", "full")
    (out / "records").mkdir(parents=True)
    (out / "records" / "r0.json").write_text('{"config": {"id": "r0"}}\n')
    if stored is not None:
        (out / runner.CODE_FILE).write_text(json.dumps({"fingerprint": stored}))
    return out


def _no_training(*args, **kwargs):
    raise AssertionError("without --train, committed records are only read, never trained")


@pytest.mark.parametrize("profile", ["full", "quick"])
@pytest.mark.parametrize("stored", ["0123456789abcdef", None])
def test_a_measured_claim_says_its_records_are_stale(tmp_path, monkeypatch, stored, profile):
    out = _full_records(tmp_path, monkeypatch, stored)
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    monkeypatch.setattr(_measured, "_trained", _no_training)
    ev = _measured.measured_evidence("fitted-q", PROFILES[profile], lambda v: True)
    current = runner.code_fingerprint("fitted-q")
    assert ev.details["reproduced"] is None and ev.passed
    assert current in ev.summary and ev.details["reason"] in ev.summary
    assert "rerun `simlemma validate fitted-q --profile full` to refresh" in ev.summary
    assert "or `simlemma check --train` (needs torch) trains them here" in ev.summary
    if stored is None:
        assert "carry no code fingerprint" in ev.summary
    else:
        assert f"were produced by code {stored}, the training code is now {current}" in (
            ev.summary
        )
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
    # the ledger reports it as not checkable here, and the run still succeeds
    res = run_ledger(profile, only=["fitted-q-plain"])
    (claim,) = res.claims
    assert claim.status == Status.NOT_CHECKABLE.value and claim.ok
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before
    assert not runner.default_out("fitted-q", "quick").exists()


def test_check_prints_why_a_claim_is_not_checkable(tmp_path, monkeypatch, capsys):
    from simlemma_app.cli import main

    _full_records(tmp_path, monkeypatch, "0123456789abcdef")
    monkeypatch.chdir(tmp_path)
    assert main(["check", "--only", "fitted-q-plain", "--no-store"]) == 0
    out = capsys.readouterr().out.splitlines()
    (why,) = [line for line in out if line.startswith("not checkable here (fitted-q-plain): ")]
    assert "were produced by code 0123456789abcdef" in why and "check --train" in why
    assert any(line.startswith("measured evidence: none usable here (fitted-q") for line in out)


def _summary_json(out: Path, runs: int = 1) -> dict:
    verdict = {"claim": "x", "verdict": base.REPRODUCED, "passed": True, "numbers": {"d": 0.01}}
    summary = {"experiment": "fitted-q", "profile": "full", "seeds": 10, "runs": runs,
               "verdicts": [verdict]}  # fmt: skip
    (out / "summary.json").write_text(json.dumps(summary))
    return summary


def test_full_records_of_the_current_code_are_read(tmp_path, monkeypatch):
    out = _full_records(tmp_path, monkeypatch, runner.code_fingerprint("fitted-q"))
    _summary_json(out)
    monkeypatch.setattr(_measured, "_trained", _no_training)
    for profile in ("full", "quick"):  # the committed full profile is the measurement of record
        ev = _measured.measured_evidence("fitted-q", PROFILES[profile], lambda v: True)
        assert ev.details["reproduced"] is True and "stale" not in ev.details
        assert ev.details["source"] == str(out) and ev.details["source_profile"] == "full"
        assert ev.details["fingerprint"] == runner.code_fingerprint("fitted-q")
        assert ev.details["machines"] is None  # records stored before machines were
        assert ev.summary.startswith("fitted-q (full profile, 10 seed(s)): reproduced")


def test_a_summary_that_does_not_cover_the_records_is_not_read(tmp_path, monkeypatch):
    out = _full_records(tmp_path, monkeypatch, runner.code_fingerprint("fitted-q"))
    found = runner.read_summary("fitted-q", "full")
    assert found.summary is None and "no readable summary.json" in found.reason
    _summary_json(out, runs=2)  # a summary of another sweep
    found = runner.read_summary("fitted-q", "full")
    assert found.summary is None and "reports 2 runs" in found.reason
    _summary_json(out, runs=1)
    assert runner.read_summary("fitted-q", "full").summary["runs"] == 1
    with pytest.raises(ValueError, match="experiment name = 'nope'"):
        runner.read_summary("nope")
    with pytest.raises(ValueError, match="profile = 'medium'"):
        runner.read_summary("fitted-q", "medium")


def test_training_stores_the_machine_beside_the_records(fake, tmp_path):
    out = tmp_path / "full"
    runner.validate("fitted-q", "full", out=out)
    stored = json.loads((out / runner.MACHINE_FILE).read_text())
    assert stored["fingerprint"] == "a" * 16
    (m,) = stored["machines"]
    assert m == runner.machine("loky") and m["cpus"] and m["python"]
    found = runner.read_summary("fitted-q", "full", out=out)
    assert found.machines == [m] and found.machines_text() == runner.machine_text(m)
    before = (out / runner.MACHINE_FILE).read_bytes()
    runner.validate("fitted-q", "full", out=out)  # nothing trained: nothing to add
    assert (out / runner.MACHINE_FILE).read_bytes() == before
    text = runner.machine_text({**m, "backend": "dask"})
    assert "records trained on the cluster's workers" in text


def test_the_stored_summary_reads_a_complete_fresh_sweep_and_writes_nothing(fake, tmp_path):
    calls, code = fake
    out = tmp_path / "full"
    made = runner.validate("fitted-q", "full", out=out)
    files = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert runner.stored_summary("fitted-q", "full", out=out) == made.summary
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == files
    assert calls == ["r0", "r1"]  # nothing trained again
    code["fp"] = "b" * 16  # other code: not the measurement of record
    assert runner.stored_summary("fitted-q", "full", out=out) is None
    code["fp"] = "a" * 16
    fingerprint = (out / runner.CODE_FILE).read_bytes()
    (out / runner.CODE_FILE).unlink()  # records that carry no fingerprint
    assert runner.stored_summary("fitted-q", "full", out=out) is None
    (out / runner.CODE_FILE).write_bytes(fingerprint)
    (out / "records" / "r1.json").unlink()  # an unfinished sweep
    assert runner.stored_summary("fitted-q", "full", out=out) is None
    assert runner.stored_summary("fitted-q", "full", out=tmp_path / "none") is None


def test_without_fresh_full_records_only_train_trains_the_quick_profile(fake, tmp_path,
                                                                        monkeypatch):  # fmt: skip
    """Under the quick profile the committed full records, when complete and of the current
    code, are the measurement of record; without them the claim is not checkable here, unless
    the profile allows training (``check --train``), which trains the quick profile."""
    calls, _ = fake
    monkeypatch.setenv("SIMLEMMA_RESULTS", str(tmp_path))
    runner.validate("fitted-q", "full", out=runner.default_out("fitted-q", "full"))
    ev = _measured.measured_evidence("fitted-q", PROFILES["quick"], lambda v: True)
    assert ev.details["source_profile"] == "full" and ev.details["machines"]
    assert calls == ["r0", "r1"] and not runner.default_out("fitted-q", "quick").exists()
    shutil.rmtree(runner.default_out("fitted-q", "full"))
    ev = _measured.measured_evidence("fitted-q", PROFILES["quick"], lambda v: True)
    assert ev.details["reproduced"] is None and "no full-profile records" in ev.summary
    assert not runner.default_out("fitted-q", "quick").exists() and calls == ["r0", "r1"]
    train = dataclasses.replace(PROFILES["quick"], train=True)
    ev = _measured.measured_evidence("fitted-q", train, lambda v: True)
    assert ev.details["source_profile"] == "quick" and ev.details["trained"]
    assert len(list((runner.default_out("fitted-q", "quick") / "records").glob("*.json"))) == 2


def test_a_stored_ledger_run_reads_the_records_again(tmp_path, monkeypatch):
    """``--store`` keeps finished checks, but not those of measured claims: their records
    change (a sweep finishes) while the ledger's code does not."""
    out = _full_records(tmp_path, monkeypatch, "0123456789abcdef")
    store = tmp_path / "store"
    (first,) = run_ledger("full", only=["fitted-q-plain"], store=store).claims
    assert first.status == Status.NOT_CHECKABLE.value
    (out / runner.CODE_FILE).write_text(json.dumps({"fingerprint":
                                                    runner.code_fingerprint("fitted-q")}))
    summary = {"experiment": "fitted-q", "profile": "full", "seeds": 10, "runs": 1,
               "verdicts": [{"claim": "FQI with the 'plain' deep target", "numbers": {},
                             "verdict": base.REPRODUCED, "passed": True}]}  # fmt: skip
    (out / "summary.json").write_text(json.dumps(summary))
    (again,) = run_ledger("full", only=["fitted-q-plain"], store=store).claims
    assert again.status == Status.REPRODUCED.value and again.ok
    assert not list(store.glob("*.json"))
