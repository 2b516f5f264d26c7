"""The ``cfn-counts`` validation experiment (:mod:`deep.validate.cfn_counts`): its records hold
the trajectory's true counts, runs are deterministic, and its verdicts are computed from the
records (both outcomes reachable)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

pytest.importorskip("torch")

from deep.validate import cfn_counts as cc  # noqa: E402
from deep.validate import runner  # noqa: E402
from deep.validate.base import INCONCLUSIVE, NOT_REPRODUCED, REPRODUCED, get  # noqa: E402
from deep.validate.stats import minimum_detectable_effect  # noqa: E402
from tabular.sweep import canonical_json  # noqa: E402


def tiny(variant: str = "cfn", seed: int = 0) -> dict:
    """A quick-profile configuration shrunk to a 4 x 4 grid and 150 interactions."""
    (c,) = [c for c in cc.configs("quick", seed + 1) if c["id"] == f"{variant}-s{seed}"]
    return {**c, "size": 4, "steps": 150, "checkpoints": [60, 150], "hidden": [16, 16],
            "batch_size": 8}  # fmt: skip


@pytest.fixture(scope="module")
def tiny_cfn() -> dict:
    return cc.run(tiny("cfn"))


def test_record_counts_are_the_trajectory_counts(tiny_cfn):
    c = tiny_cfn["config"]
    states = cc.random_trajectory(c["size"], c["steps"], c["seed"])
    assert [cp["step"] for cp in tiny_cfn["checkpoints"]] == c["checkpoints"]
    for cp in tiny_cfn["checkpoints"]:
        expected = np.bincount(states[: cp["step"]], minlength=c["size"] ** 2)
        np.testing.assert_array_equal(cp["counts"], expected)
        assert sum(cp["counts"]) == cp["step"]
        assert len(cp["bonus"]) == c["size"] ** 2
        assert np.all(np.isfinite(cp["bonus"]))


def test_same_config_gives_the_same_record(tiny_cfn):
    again = cc.run(tiny("cfn"))
    assert canonical_json(again) == canonical_json(tiny_cfn)


def test_variants_of_a_seed_share_the_trajectory(tiny_cfn):
    rnd = cc.run(tiny("rnd"))
    assert rnd["trajectory_sha256"] == tiny_cfn["trajectory_sha256"]
    for a, b in zip(rnd["checkpoints"], tiny_cfn["checkpoints"], strict=True):
        assert a["counts"] == b["counts"]
    other = cc.random_trajectory(4, 150, 1)
    assert not np.array_equal(other, cc.random_trajectory(4, 150, 0))


def test_random_trajectory_starts_bottom_left_and_moves_by_one_cell():
    s = cc.random_trajectory(5, 400, 3)
    assert s[0] == 20  # (size - 1) * size
    r, c = np.divmod(s, 5)
    step = np.abs(np.diff(r)) + np.abs(np.diff(c))
    reset = s[1:] == 20
    assert np.all((step <= 1) | reset)
    assert not np.any(s == 4)  # the goal is terminal: never acted in


# -- metrics --------------------------------------------------------------------------------


def test_pearson_of_an_affine_map_is_one_and_of_a_constant_is_zero():
    x = np.array([0.1, 0.4, 0.2, 0.9])
    assert cc.pearson(3 * x + 1, x) == pytest.approx(1.0)
    assert cc.pearson(-x, x) == pytest.approx(-1.0)
    assert cc.pearson(np.full(4, 0.5), x) == 0.0


def test_affine_fit_recovers_an_affine_map():
    x = np.array([0.0, 1.0, 2.0, 5.0])
    a, b = cc.affine_fit(x, 2.0 * x - 3.0)
    assert (a, b) == pytest.approx((2.0, -3.0))
    assert cc.affine_fit(np.ones(4), x) == pytest.approx((0.0, x.mean()))


def test_checkpoint_metrics_use_visited_states_only():
    counts = np.array([0, 1, 4, 16])
    bonus = np.array([123.0, 1.0, 0.5, 0.25])  # exact 1/sqrt(N) on the visited states
    m = cc.checkpoint_metrics(counts, bonus)
    assert m["n_visited"] == 3
    assert m["mse"] == 0.0
    assert m["pearson"] == pytest.approx(1.0)
    buckets = cc.bucket_metrics(counts, bonus)
    assert [b["bucket"] for b in buckets] == ["1", "4-7", "16-31"]
    assert all(b["mse"] == 0.0 for b in buckets)


def test_ideal_cfn_bonus_is_exact_at_one_visit_and_near_the_target():
    rng = np.random.default_rng(0)
    counts = np.array([1, 0, 400])
    ideal = cc.ideal_cfn_bonus(counts, 20, rng)
    assert ideal.shape == (2,)
    assert ideal[0] == 1.0
    assert ideal[1] == pytest.approx(0.05, rel=0.5)


# -- verdicts from records ------------------------------------------------------------------

COUNTS = np.array([0, 1, 1, 2, 3, 5, 8, 13, 21, 34, 55, 89])
TARGET = np.where(COUNTS > 0, 1.0 / np.sqrt(np.maximum(COUNTS, 1)), 0.0)


def bonuses(good: bool, seed: int) -> dict[str, np.ndarray]:
    """Made-up final bonuses of every variant on :data:`COUNTS` for one seed: with ``good``
    every claim holds, without it every claim fails. A small seed-dependent jitter keeps the
    bootstrap intervals from collapsing to a point; the good CFN is exact on every seed."""
    noise = np.random.default_rng((7, seed)).uniform(0.0, 1.0, size=COUNTS.size)
    j = 0.01 * seed
    zero = np.where(COUNTS >= 2, (0.02 + j) * TARGET, np.where(COUNTS == 1, 1.0, 0.0))
    return {
        "cfn": TARGET if good else noise,
        "cfn-no-prior": TARGET + 0.1 + j,
        "cfn-no-prio": TARGET * (0.8 - j),
        "cfn-neither": TARGET + 0.2,
        "cfn-zero-coins": zero if good else TARGET * (1.0 + j),
        "rnd": (TARGET + 0.2 * noise) ** 2 / 64 if good else (TARGET * (1.0 + j)) ** 2 / 64,
    }


def records_of(bonus_of, seeds: int) -> list[dict]:
    """Records of every variant on ``seeds`` seeds, every checkpoint holding :data:`COUNTS`
    and ``bonus_of(variant, seed)``."""
    records = []
    for c in cc.configs("quick", seeds):
        b = np.asarray(bonus_of(c["variant"], c["seed"]), dtype=np.float64)
        cps = [{"step": s, "counts": COUNTS.tolist(), "bonus": b.tolist()}
               for s in c["checkpoints"]]  # fmt: skip
        records.append({"config": c, "checkpoints": cps})
    return records


def synthetic(good: bool, seeds: int = 3) -> list[dict]:
    return records_of(lambda v, s: bonuses(good, s)[v], seeds)


def verdicts(records: list[dict]) -> list[str]:
    return [v["verdict"] for v in cc.summarize(records, "quick")["verdicts"]]


def test_revisit_ratio_is_the_mean_bonus_over_mean_target_of_states_seen_twice():
    counts = np.array([0, 1, 4, 16])
    bonus = np.array([9.0, 9.0, 0.05, 0.1])  # unvisited and once-seen states do not count
    assert cc.revisit_ratio(counts, bonus) == pytest.approx(0.075 / 0.375)
    assert cc.revisit_ratio(counts, 0.5 / np.sqrt(np.maximum(counts, 1))) == pytest.approx(0.5)
    with pytest.raises(ValueError, match="N\\(s\\) >= 2"):
        cc.revisit_ratio(np.array([0, 1, 1]), np.ones(3))


def test_summarize_reproduces_every_claim_on_good_records():
    out = cc.summarize(synthetic(good=True), "quick")
    assert [v["verdict"] for v in out["verdicts"]] == [REPRODUCED] * 3
    assert all(v["passed"] is True for v in out["verdicts"])
    for v in out["verdicts"]:
        iv = v["numbers"]["interval"]
        assert iv["low"] <= iv["estimate"] <= iv["high"] and iv["low"] < iv["high"]
        assert v["numbers"]["point_verdict"] == REPRODUCED
    n1, n2, n3 = (v["numbers"] for v in out["verdicts"])
    assert n1["cfn_pearson"] == pytest.approx(1.0)
    assert n1["cfn_pearson_per_seed"] == pytest.approx([1.0] * 3)
    assert n1["interval"]["estimate"] == pytest.approx(
        min(1.0 - cc.HIGH_CORRELATION, np.mean(1.0 - np.array(n1["rnd_best_pearson_per_seed"])))
    )
    assert n2["interval"]["estimate"] == pytest.approx(
        min(n2[f"{a}_mse_gap"] for a in cc.ABLATIONS)
    )
    assert n3["revisit_ratio_per_seed"] == pytest.approx([0.02, 0.03, 0.04])
    assert n3["interval"]["estimate"] == pytest.approx(0.03)
    assert n3["zero_coins_once_bonus"] == 1.0
    assert n3["pearson_gap"] == pytest.approx(n3["cfn_pearson"] - n3["zero_coins_pearson"])
    assert out["measured"]["series"]["cfn"]["final_mean"]["mse"] == 0.0


def test_summarize_fails_every_claim_on_bad_records():
    out = cc.summarize(synthetic(good=False), "quick")
    assert [v["verdict"] for v in out["verdicts"]] == [NOT_REPRODUCED] * 3
    assert all(v["passed"] is False for v in out["verdicts"])
    # RND's L2 form (sqrt of the recorded squared error) is exactly affine in 1/sqrt(N)
    assert out["verdicts"][0]["numbers"]["rnd_l2_pearson"] == pytest.approx(1.0)
    assert out["verdicts"][2]["numbers"]["revisit_ratio"] == pytest.approx(1.01)


def test_seeds_that_disagree_give_inconclusive_verdicts():
    """Two good seeds and two bad: a resample of good seeds only (1 in 16) passes every
    claim, one of bad seeds only fails it, so every interval straddles its threshold."""
    records = records_of(lambda v, s: bonuses(s % 2 == 0, s)[v], 4)
    out = cc.summarize(records, "quick")
    assert [v["verdict"] for v in out["verdicts"]] == [INCONCLUSIVE] * 3
    assert all(v["passed"] is None for v in out["verdicts"])
    for v, threshold in zip(out["verdicts"], [0.0, 0.0, cc.ALMOST_NO], strict=True):
        iv = v["numbers"]["interval"]
        assert iv["low"] < threshold < iv["high"]


def test_the_comparisons_are_paired_by_seed():
    """A seed effect far larger than the ablation's gap (every variant of a seed off by the
    same offset) cancels in the paired differences: resampling variants independently would
    leave the claim-2 interval straddling 0."""
    offset = [0.0, 0.3, 0.6, 0.9]
    worse = {"cfn": 0.0, "cfn-no-prior": 0.05, "cfn-no-prio": 0.02, "cfn-neither": 0.1}

    def bonus_of(variant: str, seed: int) -> np.ndarray:
        if variant in worse:  # MSE offset^2 against (offset + worse)^2: a gap >= worse^2
            return TARGET + offset[seed] + worse[variant]
        return bonuses(True, seed)[variant]

    out = cc.summarize(records_of(bonus_of, 4), "quick")
    v2 = out["verdicts"][1]
    assert v2["verdict"] == REPRODUCED
    cfn = np.array(v2["numbers"]["cfn_mse_per_seed"])
    assert np.ptp(cfn) > 10 * v2["numbers"]["cfn-no-prio_mse_gap"]  # seed effect >> gap
    assert v2["numbers"]["interval"]["low"] >= 0.02**2


def test_one_seed_gives_inconclusive_verdicts_with_point_verdicts():
    for good, point in [(True, REPRODUCED), (False, NOT_REPRODUCED)]:
        out = cc.summarize(synthetic(good=good, seeds=1), "quick")
        assert [v["verdict"] for v in out["verdicts"]] == [INCONCLUSIVE] * 3
        for v in out["verdicts"]:
            assert v["numbers"]["point_verdict"] == point
            assert v["numbers"]["interval"]["low"] is None
            assert "1 run(s)" in v["numbers"]["why"]


def test_criteria_state_statistic_seeds_and_pilot_power():
    out = cc.summarize(synthetic(good=True), "quick")
    crits = [cc.CLAIM1, cc.CLAIM2, cc.CLAIM3]
    assert [v["criterion"] for v in out["verdicts"]] == [c.describe() for c in crits]
    assert all(c.seeds == cc.FULL_SEEDS == get("cfn-counts").default_seeds["full"] >= 10
               for c in crits)  # fmt: skip
    assert (cc.CLAIM3.threshold, cc.CLAIM3.direction) == (cc.ALMOST_NO, "<")
    mde = minimum_detectable_effect(cc.PILOT_SD["revisit_ratio"], cc.FULL_SEEDS)
    assert f"{mde:.2g}" in cc.CLAIM3.power
    for key in cc.PILOT_SD:
        text = cc.CLAIM1.power + cc.CLAIM2.power + cc.CLAIM3.power
        assert f"{minimum_detectable_effect(cc.PILOT_SD[key], cc.FULL_SEEDS):.2g}" in text
    for c in crits:
        text = c.describe()
        assert "10 seeds" in text and "power:" in text and "pilot" in text
        assert c.how_it_could_fail


def test_summarize_needs_every_variant():
    records = [r for r in synthetic(good=True) if r["config"]["variant"] != "rnd"]
    with pytest.raises(ValueError, match="rnd"):
        cc.summarize(records, "quick")


def test_summarize_needs_every_variant_on_every_seed():
    records = [r for r in synthetic(good=True) if r["config"]["id"] != "cfn-no-prio-s1"]
    with pytest.raises(ValueError, match="paired by seed"):
        cc.summarize(records, "quick")


def test_rows_have_an_overall_row_per_checkpoint():
    records = synthetic(good=True, seeds=1)
    rows = cc.rows(records)
    overall = [r for r in rows if r["bucket"] == "all"]
    n_series = len(cc.VARIANTS) + 1  # rnd gives rnd and rnd-l2
    assert len(overall) == n_series * len(cc.PROFILE_SETTINGS["quick"]["checkpoints"])
    assert {r["series"] for r in overall} == {*cc.VARIANTS, "rnd-l2"}


# -- configurations --------------------------------------------------------------------------


@pytest.mark.parametrize("profile", ["quick", "full"])
def test_configs_have_unique_file_safe_ids_and_every_variant(profile):
    seeds = get("cfn-counts").default_seeds[profile]
    configs = cc.configs(profile, seeds)
    ids = [c["id"] for c in configs]
    assert len(set(ids)) == len(ids) == len(cc.VARIANTS) * seeds
    assert all(re.fullmatch(r"[A-Za-z0-9_.-]+", i) for i in ids)
    assert {c["variant"] for c in configs} == set(cc.VARIANTS)
    assert all(c["checkpoints"][-1] == c["steps"] for c in configs)
    json.dumps(configs)  # JSON-ready


def test_validate_quick_runs_every_variant(monkeypatch):
    seen: list[tuple[str, dict]] = []
    real_sweep = runner.run_sweep
    good = {r["config"]["id"]: r for r in synthetic(good=True, seeds=1)}

    def fake_sweep(fn, tasks, **kwargs):
        assert fn is cc.run
        seen.extend(tasks)
        return real_sweep(lambda c: good[c["id"]], tasks, **kwargs)  # synthetic, in-process

    monkeypatch.setattr(runner, "run_sweep", fake_sweep)
    result = runner.validate("cfn-counts", "quick", write=False)
    assert {c["variant"] for _, c in seen} == set(cc.VARIANTS)
    assert [name for name, _ in seen] == [c["id"] for _, c in seen]
    assert result.summary["experiment"] == "cfn-counts"
    assert len(result.summary["verdicts"]) == 3
    # one seed: no interval, so inconclusive, with where the estimate alone lies
    assert [v["verdict"] for v in result.summary["verdicts"]] == [INCONCLUSIVE] * 3
    assert [v["numbers"]["point_verdict"] for v in result.summary["verdicts"]] == [REPRODUCED] * 3
    assert get("cfn-counts") is cc.EXPERIMENT


# -- the figure -----------------------------------------------------------------------------


def write_profile(root, profile: str, records: list[dict]) -> None:
    d = root / profile
    (d / "records").mkdir(parents=True)
    for r in records:
        (d / "records" / f"{r['config']['id']}.json").write_text(canonical_json(r))
    (d / "summary.json").write_text(canonical_json(cc.summarize(records, profile)))


def test_figure_reads_full_records_before_quick_ones(tmp_path):
    pytest.importorskip("matplotlib")
    from simlemma_app.figures import validate_cfn_counts as fig

    write_profile(tmp_path, "quick", synthetic(good=False, seeds=1))
    data = fig.validate_cfn_counts_data(tmp_path)
    assert data.profile == "quick"
    assert not any(v["passed"] for v in data.verdicts)
    write_profile(tmp_path, "full", synthetic(good=True, seeds=2))
    data = fig.validate_cfn_counts_data(tmp_path)
    assert data.profile == "full" and data.seeds == (0, 1)
    assert all(v["passed"] for v in data.verdicts)
    assert data.scatter[:5] == fig.CFN_SERIES and data.calibrated[-1]
    k = data.scatter.index("cfn")
    np.testing.assert_array_equal(data.bonus[k], data.target[k])  # the synthetic CFN is exact
    assert data.mse.shape == data.pearson.shape == (len(data.curves), data.steps.size)
    assert data.mse_low.shape == data.mse_high.shape == data.mse.shape
    assert np.all(data.mse_low <= data.mse) and np.all(data.mse <= data.mse_high)
    figure = fig.plot_validate_cfn_counts(data)
    assert len(figure.axes) == 8
    (mse_ax,) = [ax for ax in figure.axes if ax.get_title().startswith("Fig. 3.3")]
    note = mse_ax.get_legend().get_title().get_text()
    assert note == "mean; band: 95% bootstrap interval over 2 seeds"
