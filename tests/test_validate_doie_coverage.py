"""``doie-coverage`` (deep/validate/doie_coverage.py): the traced maze, the coverage and cover
measures, determinism of a run, and verdicts computed from records."""

from __future__ import annotations

import copy
import re

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from deep.envs import ENVIRONMENTS, PointMaze  # noqa: E402
from deep.validate import doie_coverage as dc  # noqa: E402
from deep.validate.base import INCONCLUSIVE, NOT_REPRODUCED, REPRODUCED  # noqa: E402
from tabular.sweep import canonical_json  # noqa: E402


def _tiny(method: str = "doie", eps: float | None = 0.03, episodes: int = 4) -> dict:
    """A configuration of the sweep cut down to a few episodes of a tiny network."""
    c = next(c for c in dc.configs("quick", 1)
             if c["method"] == method and (eps is None or c["eps"] == eps))  # fmt: skip
    c = copy.deepcopy(c)
    c["episodes"] = episodes
    c["dqn"].update(steps=dc.MAX_STEPS * episodes, hidden=[8], learning_starts=20,
                    buffer_size=dc.MAX_STEPS * episodes, target_every=20)  # fmt: skip
    return c


@pytest.fixture(scope="module")
def tiny_record() -> dict:
    return dc.run(_tiny())


def test_coverage_is_monotone_fraction(tiny_record):
    r = tiny_record
    cov = np.array(r["covered_cells"]) / r["n_open_cells"]
    assert len(cov) == len(r["episode_end_steps"]) >= 4
    assert np.all(np.diff(cov) >= 0)
    assert 0 < cov[0] and cov[-1] <= 1
    sizes = np.array(r["cover_sizes"])
    assert len(sizes) == len(cov) and np.all(np.diff(sizes) >= 0) and sizes[0] >= 1


def test_same_config_same_record(tiny_record):
    assert canonical_json(dc.run(_tiny())) == canonical_json(tiny_record)


def test_registry_restored_and_trace_needs_run(tiny_record):
    assert dc.TRACED_ENV not in ENVIRONMENTS
    with pytest.raises(RuntimeError, match="inside doie_coverage.run"):
        dc.TracedPointMaze()


def test_traced_maze_has_point_maze_dynamics():
    rng = np.random.default_rng(3)
    actions = rng.integers(8, size=120).tolist()
    trace = dc._Trace()
    with dc._traced(trace):
        traced = ENVIRONMENTS[dc.TRACED_ENV]()
        plain = PointMaze()
        for env in (traced, plain):
            env.reset(seed=5)
        for a in actions:
            out_t, out_p = traced.step(a), plain.step(a)
            np.testing.assert_array_equal(out_t[0], out_p[0])
            assert out_t[1:] == out_p[1:]
            if out_p[2] or out_p[3]:
                traced.reset()
                plain.reset()
    assert dc.TRACED_ENV not in ENVIRONMENTS
    assert len(trace.actions) == len(actions) and trace.step_ends == [50, 100]
    assert len(trace.cells) == len(actions) + 3  # three starts


def test_coverage_curve_counts_open_first_visits():
    open_cells = np.array([True, True, False, True])
    # cell 2 is closed; visits 0, 0, 2, 1, 3, 1
    assert dc.coverage_curve([0, 0, 2, 1, 3, 1], [1, 3, 4, 6], open_cells) == [1, 1, 2, 3]
    assert dc.coverage_curve([], [0, 0], open_cells) == [0, 0]


def test_cover_replay_by_episode_equals_step_by_step():
    """Algorithm 2 is sequential within a batch: feeding an episode at once keeps the set
    that feeding one pair per step (as the DQN does) keeps."""
    from deep.novelty import Knownness

    rng = np.random.default_rng(0)
    trace = dc._Trace()
    trace.obs = list(rng.random((150, 2)).astype(np.float32))
    trace.actions = rng.integers(8, size=150).tolist()
    trace.step_ends = [50, 100, 150]
    by_episode = dc._cover_sizes(trace, 0.05)
    m = Knownness((2,), 8, d0=dc.D0, eps=0.05, action_scale=dc.ACTION_SCALE, low=[0, 0],
                  high=[1, 1])  # fmt: skip
    sizes = []
    for i, (o, a) in enumerate(zip(trace.obs, trace.actions, strict=True)):
        m.observe(torch.from_numpy(o[None]), torch.tensor([a]))
        if i + 1 in trace.step_ends:
            sizes.append(len(m))
    assert by_episode == sizes


def test_configs_have_unique_safe_ids():
    for profile in ("quick", "full"):
        cs = dc.configs(profile, 3)
        ids = [c["id"] for c in cs]
        assert len(set(ids)) == len(ids) == 3 * (len(dc.METHODS) - 1 + len(dc.EPS_GRID))
        assert all(re.fullmatch(r"[A-Za-z0-9_.\-]+", i) for i in ids)
        assert {c["dqn"]["steps"] for c in cs} == {50 * dc.PROFILE_SETTINGS[profile]["episodes"]}


def _record(method: str, eps: float | None, seed: int, cov: float, cover: int | None) -> dict:
    """A synthetic record: coverage rising linearly to ``cov`` over 10 episodes."""
    n_open = 1000
    return {
        "config": {"method": method, "eps": eps, "seed": seed, "episodes": 10},
        "n_open_cells": n_open,
        "covered_cells": [round(n_open * cov * (k + 1) / 10) for k in range(10)],
        "cover_sizes": None if cover is None else [cover * (k + 1) // 10 for k in range(10)],
        "episode_returns": [0.0] * 9 + [1.0],
        "episode_end_steps": [50 * (k + 1) for k in range(10)],
        "first_success_episode": 10,
        "max_q_over_v_max": 1.0, "bonus_mean": 0.0,
    }  # fmt: skip


def _records(doie_cov: float, eps_cov: list[float], sizes: list[int], *, seeds: int = 3,
             spread: float = 0.01, base_cov: tuple[float, float] = (0.4, 0.45),
             size_spread: float = 0.05) -> list[dict]:
    """Synthetic records, ``seeds`` per arm: coverage ``cov + spread * (seed - middle)`` and
    cover sizes ``size * (1 + size_spread * (seed - middle))``, so the seeds disagree by a
    chosen amount."""
    out = []
    for seed in range(seeds):
        d = seed - (seeds - 1) / 2
        out.append(_record("egreedy", None, seed, base_cov[0] + spread * d, None))
        out.append(_record("bbe", None, seed, base_cov[1] + spread * d, None))
        for e, c, s in zip(dc.EPS_GRID, eps_cov, sizes, strict=True):
            cov = (doie_cov if e == dc.DOIE_EPS else c) + spread * d
            out.append(_record("doie", e, seed, cov, round(s * (1 + size_spread * d))))
    return out


GOOD = (0.8, [0.8, 0.7, 0.6, 0.5, 0.4], [5000, 2000, 500, 50, 10])
BAD = (0.42, [0.42, 0.5, 0.6, 0.7, 0.8], [5000, 2000, 2000, 1000, 1000])


def _verdicts(summary: dict) -> list[str]:
    return [v["verdict"] for v in summary["verdicts"]]


def test_summarize_reproduces_on_records_that_show_the_claims():
    recs = _records(*GOOD)
    s = dc.summarize(recs, "full")
    assert _verdicts(s) == [REPRODUCED] * 3
    v1, v2a, v2b = (v["numbers"] for v in s["verdicts"])
    assert v1["episodes"] == 10 and v1["coverage"]["doie"] == pytest.approx(0.8)
    assert v1["coverage_per_seed"]["bbe"] == pytest.approx([0.44, 0.45, 0.46])
    assert v1["interval"]["estimate"] == pytest.approx(0.35)
    assert 0 < v1["interval"]["low"] <= 0.35 <= v1["interval"]["high"]
    assert v2a["speedup_cover_ratio"][-1] == pytest.approx(500.0)
    assert v2a["interval"]["low"] >= dc.SPEEDUP_FACTOR
    assert v2b["interval"]["estimate"] == pytest.approx(0.4)
    assert v2b["coverage_per_seed"]["eps_max"] == pytest.approx([0.39, 0.4, 0.41])
    assert all(v["numbers"]["point_verdict"] == REPRODUCED for v in s["verdicts"])
    rows = dc.rows(recs)
    assert len(rows) == len(recs) and rows[0]["episode"] == 10


def test_summarize_does_not_reproduce_on_records_that_contradict():
    s = dc.summarize(_records(*BAD), "full")
    assert _verdicts(s) == [NOT_REPRODUCED] * 3
    assert s["verdicts"][0]["numbers"]["coverage"]["bbe"] == pytest.approx(0.45)
    assert s["verdicts"][1]["numbers"]["interval"]["high"] < dc.SPEEDUP_FACTOR


def test_summarize_is_inconclusive_when_seeds_disagree():
    """Means on the claim's side, but seeds spread so widely that every interval straddles
    the criterion."""
    recs = _records(0.5, [0.5, 0.5, 0.5, 0.5, 0.46], [5000, 2000, 500, 50, 450], seeds=4,
                    spread=0.2, base_cov=(0.45, 0.46), size_spread=0.6)  # fmt: skip
    s = dc.summarize(recs, "full")
    assert _verdicts(s) == [INCONCLUSIVE] * 3
    for v in s["verdicts"]:
        assert v["numbers"]["point_verdict"] == REPRODUCED
        iv = v["numbers"]["interval"]
        assert iv["low"] < iv["estimate"] < iv["high"]


def test_one_seed_gives_inconclusive_verdicts_with_point_verdicts():
    for args, point in ((GOOD, REPRODUCED), (BAD, NOT_REPRODUCED)):
        s = dc.summarize(_records(*args, seeds=1), "quick")
        assert _verdicts(s) == [INCONCLUSIVE] * 3
        for v in s["verdicts"]:
            assert v["numbers"]["point_verdict"] == point
            assert v["numbers"]["interval"]["low"] is None
            assert "no interval" in v["numbers"]["why"]


def test_criteria_are_pre_registered_with_power_notes():
    assert dc.EXPERIMENT.default_seeds == {"quick": 1, "full": 10}
    s = dc.summarize(_records(*GOOD), "full")
    crits = (dc.CRITERION_COVERAGE, dc.CRITERION_SPEEDUP, dc.CRITERION_FILTER_COST)
    for v, c in zip(s["verdicts"], crits, strict=True):
        assert v["criterion"] == c.describe()
        assert c.seeds == 10 and "10 seeds" in v["criterion"] and "power:" in v["criterion"]
        assert "3-seed full pilot" in c.power
    assert (dc.CRITERION_SPEEDUP.threshold, dc.CRITERION_SPEEDUP.direction) == (10.0, ">=")
    # the power notes' numbers: minimum_detectable_effect of the pilot's spread at 10 seeds
    assert "0.069" in dc.CRITERION_COVERAGE.power and "0.091" in dc.CRITERION_FILTER_COST.power


def test_pilot_spreads_match_the_committed_pilot_records():
    """The power notes' standard deviations are those of the 3-seed full records, if present."""
    import json
    from pathlib import Path

    d = Path(__file__).resolve().parents[1] / "results/validate/doie-coverage/full/records"
    recs = [json.loads(f.read_text()) for f in sorted(d.glob("*.json"))]
    if not recs or max(r["config"]["seed"] for r in recs) != 2:
        pytest.skip("no 3-seed pilot records")
    k = min(r["config"]["episodes"] for r in recs)

    def arm(m, e, key):
        return [dc._coverage_at(r, k) if key == "cov" else np.log(dc._at(r, "cover_sizes", k))
                for r in recs if (r["config"]["method"], r["config"]["eps"]) == (m, e)]

    def pooled(groups):
        return np.sqrt(np.mean([np.var(g, ddof=1) for g in groups]))

    lo, hi = dc.EPS_GRID[0], dc.EPS_GRID[-1]
    methods = [arm("egreedy", None, "cov"), arm("bbe", None, "cov"), arm("doie", lo, "cov")]
    assert pooled(methods) == pytest.approx(dc.PILOT_SD_COVERAGE_METHODS, abs=1e-4)
    radii = [arm("doie", lo, "cov"), arm("doie", hi, "cov")]
    assert pooled(radii) == pytest.approx(dc.PILOT_SD_COVERAGE_RADII, abs=1e-4)
    logs = [arm("doie", lo, "log"), arm("doie", hi, "log")]
    assert pooled(logs) == pytest.approx(dc.PILOT_SD_LOG_COVER, abs=1e-4)


def test_query_seconds_is_a_positive_machine_measurement():
    t = dc.query_seconds([10, 100], n_queries=16, repeats=1)
    assert len(t) == 2 and all(x > 0 for x in t)


def test_figure_reads_stored_records(tmp_path):
    """The figure's data come from the stored records of the profile whose summary exists."""
    pytest.importorskip("matplotlib")
    from simlemma_app.figures.validate_doie_coverage import (
        plot_validate_doie_coverage,
        validate_doie_coverage_data,
    )

    recdir = tmp_path / "quick" / "records"
    recdir.mkdir(parents=True)
    cov = {0.001: 0.8, 0.01: 0.7, 0.03: 0.6, 0.1: 0.5, 0.3: 0.4, None: 0.4}
    for c in dc.configs("quick", 2):
        r = _record(c["method"], c["eps"], c["seed"], cov[c["eps"]],
                    None if c["eps"] is None else int(10 / c["eps"]))  # fmt: skip
        r["config"] = {**c, "episodes": 10}
        (recdir / f"{c['id']}.json").write_text(canonical_json(r))
    (tmp_path / "quick" / "summary.json").write_text(canonical_json({"seeds": 2}))
    data = validate_doie_coverage_data(tmp_path)
    assert data.profile == "quick" and data.seeds == 2 and data.episodes[-1] == 10
    np.testing.assert_allclose(data.coverage_mean["doie"][-1], 0.8)
    np.testing.assert_allclose(data.cover_size_mean, [10_000, 1000, 333, 100, 33])
    assert [v["passed"] for v in data.verdicts] == [True, True, True]
    for name in ("eps_coverage", "cover_size"):
        mean, low, high = (getattr(data, f"{name}_{x}") for x in ("mean", "low", "high"))
        assert mean.shape == low.shape == high.shape == data.eps.shape
        assert np.all(low <= mean + 1e-12) and np.all(mean <= high + 1e-12)
    for m in data.methods:
        assert data.coverage_low[m].shape == data.coverage_high[m].shape == data.episodes.shape
    fig = plot_validate_doie_coverage(data)
    assert len(fig.axes) == 3
    note = fig.axes[0].get_legend().get_title().get_text()
    assert note == "mean; band: 95% bootstrap interval over 2 seeds"
