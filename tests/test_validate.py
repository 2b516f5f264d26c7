"""``simlemma validate`` and the vmi-vs-bbe experiment: verdicts computed from records, a
resumed run ends with the same bytes, bad input is one line."""

from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("torch")

from deep.validate import base, names, vmi_vs_bbe  # noqa: E402
from deep.validate.runner import validate  # noqa: E402
from simlemma_app.cli import main  # noqa: E402

TINY = {"n": 4, "steps": 150, "kappas": [0.1, 10.0]}


@pytest.fixture
def tiny(monkeypatch):
    monkeypatch.setitem(vmi_vs_bbe.PROFILE_SETTINGS, "quick", TINY)
    monkeypatch.setitem(vmi_vs_bbe.NOVELTY, "cfn", {"hidden": [8], "lr": 1e-3, "batch_size": 8})


def test_every_experiment_is_registered_with_its_claim():
    assert names() == ["cfn-counts", "vmi-vs-bbe", "doie-coverage", "fitted-q", "deep-sea"]
    for name in names():
        exp = base.get(name)
        assert exp.claim and exp.criterion and exp.fairness
        ids = [c["id"] for c in exp.configs("quick", 2)]
        assert len(ids) == len(set(ids))


def test_the_kappa_sweep_spans_at_least_two_decades():
    for profile in base.PROFILES:
        k = vmi_vs_bbe.PROFILE_SETTINGS[profile]["kappas"]
        assert max(k) / min(k) >= 100


def _record(novelty, rule, clip, kappa, ret, max_q, seed=0):
    return {"config": {"novelty": novelty, "rule": rule, "clip": clip, "kappa": kappa,
                       "seed": seed}, "mean_return": ret, "max_q_over_v_max": max_q,
            "episode_returns": [ret], "bonus_mean": 0.1}  # fmt: skip


def _synthetic(vmi_collapse_at: float, seeds: int = 4, gap: float = 0.0,
               noisy: bool = False) -> list[dict]:
    """BBE collapses above kappa 1, VMI above ``vmi_collapse_at``; returns 10 (learned) or 1
    (collapsed), seeds a little apart; VMI ``gap`` above BBE at every kappa <= 1; ``noisy``:
    half of VMI's seeds already collapse at ``vmi_collapse_at``."""
    recs = []
    grid = (0.1, 1.0, 10.0, 100.0)
    for nov in vmi_vs_bbe.NOVELTY:
        for clip in (False, True):
            for k in grid:
                for s in range(seeds):
                    jitter = 0.1 * s
                    recs.append(_record(nov, "bbe", clip, k, (10.0 if k <= 1 else 1.0) + jitter,
                                        2.0 * k, seed=s))  # fmt: skip
                    vmi = 10.0 if k <= vmi_collapse_at else 1.0
                    if noisy and k == vmi_collapse_at and s % 2:
                        vmi = 1.0
                    recs.append(_record(nov, "vmi", clip, k,
                                        vmi + jitter + (gap if k <= 1 else 0.0), 0.9,
                                        seed=s))  # fmt: skip
    return recs


def _by_claim(verdicts, needle):
    out = [v for v in verdicts if needle in v["claim"]]
    assert out
    return out


def test_verdicts_are_computed_from_the_records_either_way():
    good = vmi_vs_bbe.summarize(_synthetic(10.0), "full")["verdicts"]
    bad = vmi_vs_bbe.summarize(_synthetic(1.0, gap=6.0), "full")["verdicts"]
    robust = _by_claim(good, "10x")
    assert all(v["verdict"] == base.REPRODUCED for v in robust)
    assert robust[0]["numbers"]["ratio"] == 10.0
    assert robust[0]["numbers"]["interval"]["low"] == pytest.approx(1.0)
    assert all(v["verdict"] == base.NOT_REPRODUCED for v in _by_claim(bad, "10x"))
    # tracking: equal returns at kappa <= 1 track; a gap of 6 (> 0.25 x 19) does not
    assert all(v["verdict"] == base.REPRODUCED for v in _by_claim(good, "track"))
    track_bad = _by_claim(bad, "track")
    assert all(v["verdict"] == base.NOT_REPRODUCED for v in track_bad)
    assert track_bad[0]["numbers"]["mean_difference"]["0.1"] == pytest.approx(6.0)
    assert all(v["passed"] for v in _by_claim(good, "at most V_MAX"))
    over = [dict(r, max_q_over_v_max=1.2) if r["config"]["rule"] == "vmi" and
            r["config"]["seed"] == 3 else r for r in _synthetic(10.0)]  # fmt: skip
    assert not any(v["passed"] for v in _by_claim(
        vmi_vs_bbe.summarize(over, "full")["verdicts"], "at most V_MAX"))


def test_seeds_that_disagree_at_the_collapse_edge_are_inconclusive():
    """Half of VMI's seeds collapse at kappa 10, where its mean is then near half its best:
    resamples put kappa_half(VMI) at 1 or at 10, so the interval of the log-ratio straddles
    1."""
    out = vmi_vs_bbe.summarize(_synthetic(10.0, seeds=6, noisy=True), "full")["verdicts"]
    robust = _by_claim(out, "10x")
    assert all(v["verdict"] == base.INCONCLUSIVE for v in robust)
    assert robust[0]["numbers"]["interval"]["low"] < 1.0 <= robust[0]["numbers"]["interval"][
        "high"]


def test_one_seed_is_inconclusive_with_its_point_verdict():
    out = vmi_vs_bbe.summarize(_synthetic(10.0, seeds=1), "full")["verdicts"]
    tested = _by_claim(out, "10x") + _by_claim(out, "track")
    assert all(v["verdict"] == base.INCONCLUSIVE for v in tested)
    assert all(v["numbers"]["point_verdict"] == base.REPRODUCED for v in tested)


def test_the_tracking_scale_is_the_optimal_return_of_the_lock():
    """``n - 1`` steps to the lock's end, then 1 per step: 4n - (n - 1) = 3n + 1."""
    assert [vmi_vs_bbe.optimal_return(n, 4 * n) for n in (4, 5, 6)] == [13.0, 16.0, 19.0]


def test_kappa_half_is_the_largest_scale_keeping_half_the_best():
    assert vmi_vs_bbe.kappa_half({0.1: 1.0, 1.0: 2.0, 10.0: 1.1, 100.0: 0.2}) == (10.0, 2.0)
    assert vmi_vs_bbe.kappa_half({0.1: 0.0, 1.0: -1.0}) == (None, 0.0)


def test_a_resumed_validation_ends_with_the_same_bytes(tiny, tmp_path):
    full = validate("vmi-vs-bbe", "quick", out=tmp_path / "full")
    part = tmp_path / "part"
    validate("vmi-vs-bbe", "quick", out=part)
    killed = sorted((part / "records").glob("*.json"))[::2]
    for p in killed:  # as if killed before these were written
        p.unlink()
    again = validate("vmi-vs-bbe", "quick", out=part)
    assert again.ran == len(killed) and again.loaded == full.ran - len(killed)

    def tree(d):
        return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*"))
                if p.is_file() and p.name != ".lock"}  # fmt: skip

    assert tree(part) == tree(tmp_path / "full")
    assert json.loads((part / "summary.json").read_text())["verdicts"]


def test_the_command_prints_verdicts_and_writes_records_summary_csv_and_figure(
    tiny, tmp_path, capsys
):
    out = tmp_path / "v"
    assert main(["validate", "vmi-vs-bbe", "--out", str(out), "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "REPRODUCED AT SMALL SCALE" in text and "criterion:" in text and "measured:" in text
    for f in ("summary.json", "vmi-vs-bbe.csv", "vmi-vs-bbe.png"):
        assert (out / f).is_file()
    assert main(["validate", "vmi-vs-bbe", "--out", str(out), "--no-progress",
                 "--no-figure"]) == 0  # fmt: skip
    assert "0 run(s) computed" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["validate", "nothing"], "NAME"),
        (["validate", "vmi-vs-bbe", "--seeds", "0"], "--seeds"),
        (["validate", "vmi-vs-bbe", "--seeds", "1e400"], "--seeds"),
        (["validate", "vmi-vs-bbe", "--jobs", "0"], "--jobs"),
        (["validate", "vmi-vs-bbe", "--profile", "huge"], "--profile"),
        (["validate", "vmi-vs-bbe", "--scheduler", "tcp://x:1"], "--scheduler"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv, needle, capsys):
    try:
        code = main([*argv, "--no-progress"])
    except SystemExit as exc:
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2 and needle in err.strip().splitlines()[-1] and "Traceback" not in err


def test_an_out_path_that_is_a_file_is_refused(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("")
    assert main(["validate", "vmi-vs-bbe", "--out", str(f), "--no-progress"]) == 2
    assert "out" in capsys.readouterr().err


def test_a_measured_claim_earns_the_combined_verdict_of_its_measurements(monkeypatch):
    """One not reproduced measurement decides; then one inconclusive; none is a failure."""
    from proofs_check.ledger import REGISTRY, Evidence, Status, all_claims
    from proofs_check.runner import run_ledger

    all_claims()
    c = REGISTRY["fig-6.1-robust"]
    R, N, U = base.REPRODUCED, base.NOT_REPRODUCED, base.INCONCLUSIVE
    for words, status in (([R, R], Status.REPRODUCED), ([R, U], Status.INCONCLUSIVE),
                          ([U, N], Status.NOT_REPRODUCED), ([N, R], Status.NOT_REPRODUCED),
                          ([U], Status.INCONCLUSIVE)):  # fmt: skip
        checks = []
        for i, w in enumerate(words):
            def fake(profile, w=w):
                return Evidence(kind="measurement", passed=True, summary="synthetic",
                                details={"reproduced": w == R, "verdict": w})  # fmt: skip

            checks.append((f"fake{i}", fake))
        monkeypatch.setattr(c, "checks", checks)
        res = run_ledger("quick", only=[c.id])
        assert res.claims[0].status == status.value and res.claims[0].ok and not res.failed


def test_the_verdict_words_are_the_ledgers_measured_statuses():
    from deep.validate import stats
    from proofs_check.ledger import MEASURED_STATUSES

    assert tuple(base.VERDICTS) == MEASURED_STATUSES
    assert (stats.REPRODUCED, stats.NOT_REPRODUCED, stats.INCONCLUSIVE) == base.VERDICTS


def test_a_verdict_from_a_straddling_interval_is_inconclusive():
    from deep.validate.stats import Criterion

    crit = Criterion("difference of means", 0.0, ">", 4, "the interval lies at or below 0")
    strata = [np.array([0.0, 1.0, -1.0, 0.5]), np.array([0.2, -0.3, 0.1, 0.0])]

    def diff(a, b):
        return float(np.mean(a) - np.mean(b))

    v = base.Verdict.from_test("a claim", "Sec. 0", crit.evaluate(strata, diff), {"n": 4})
    assert v.passed is None and v.verdict == base.INCONCLUSIVE
    d = v.to_dict()
    assert d["verdict"] == base.INCONCLUSIVE and d["passed"] is None
    assert d["numbers"]["n"] == 4 and d["numbers"]["interval"]["low"] < 0 < d["numbers"][
        "interval"]["high"]
    assert d["criterion"] == crit.describe()
    shifted = [strata[0] + 10.0, strata[1]]
    assert base.Verdict.from_test("c", "r", crit.evaluate(shifted, diff)).passed is True
    with pytest.raises(ValueError, match=r"^result\['verdict'\] = 'maybe' is not one of"):
        base.Verdict.from_test("c", "r", {"verdict": "maybe", "criterion": "", "interval": {}})


def test_combining_verdicts_refuses_nothing_and_unknown_words():
    with pytest.raises(ValueError, match="at least one verdict"):
        base.combine([])
    with pytest.raises(ValueError, match=r"^verdict 'holds' is not one of"):
        base.combine([base.REPRODUCED, "holds"])


def test_a_measured_claim_earns_either_status_and_neither_is_a_failure(monkeypatch):
    from proofs_check.ledger import REGISTRY, Evidence, Status, all_claims
    from proofs_check.runner import run_ledger

    all_claims()
    c = REGISTRY["fig-6.1-robust"]
    assert c.measured
    for reproduced, status in ((True, Status.REPRODUCED), (False, Status.NOT_REPRODUCED),
                               (None, Status.NOT_CHECKABLE)):  # fmt: skip
        def fake(profile, reproduced=reproduced):
            return Evidence(kind="measurement", passed=True, summary="synthetic",
                            details={"reproduced": reproduced})  # fmt: skip

        monkeypatch.setattr(c, "checks", [("fake", fake)])
        res = run_ledger("quick", only=[c.id]).claims[0]
        assert res.status == status.value and res.ok and not run_ledger(
            "quick", only=[c.id]).failed


def test_the_paper_has_a_section_for_the_measured_claims(monkeypatch):
    from proofs_check.ledger import REGISTRY, Evidence, all_claims
    from proofs_check.runner import run_ledger
    from simlemma_app.paper import report_latex, report_markdown

    all_claims()
    c = REGISTRY["fig-6.1-robust"]

    def fake(profile):
        return Evidence(kind="measurement", passed=True, summary="vmi-vs-bbe: ratio 100",
                        details={"reproduced": True})  # fmt: skip

    monkeypatch.setattr(c, "checks", [("fake", fake)])
    res = run_ledger("quick", only=[c.id])
    md = report_markdown(res)
    assert "## The deep claims, measured at small scale" in md
    assert "`fig-6.1-robust`" in md.split("## The deep claims")[1]
    assert "The deep claims, measured at small scale" in report_latex(res)
