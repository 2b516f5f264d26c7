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
from deep.validate.base import NOT_REPRODUCED, REPRODUCED  # noqa: E402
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


def _records(doie_cov: float, eps_cov: list[float], sizes: list[int]) -> list[dict]:
    out = []
    for seed in range(2):
        out.append(_record("egreedy", None, seed, 0.4, None))
        out.append(_record("bbe", None, seed, 0.45, None))
        for e, c, s in zip(dc.EPS_GRID, eps_cov, sizes, strict=True):
            out.append(_record("doie", e, seed, doie_cov if e == dc.DOIE_EPS else c, s))
    return out


def test_summarize_passes_on_records_that_show_the_claims():
    recs = _records(0.8, [0.8, 0.7, 0.6, 0.5, 0.4], [5000, 2000, 500, 50, 10])
    s = dc.summarize(recs, "quick")
    assert [v["verdict"] for v in s["verdicts"]] == [REPRODUCED] * 3
    v1 = s["verdicts"][0]["numbers"]
    assert v1["episodes"] == 10 and v1["coverage"]["doie"] == pytest.approx(0.8)
    assert s["verdicts"][1]["numbers"]["speedup_cover_ratio"][-1] == pytest.approx(500.0)
    rows = dc.rows(recs)
    assert len(rows) == len(recs) and rows[0]["episode"] == 10


def test_summarize_fails_on_records_that_do_not():
    recs = _records(0.42, [0.42, 0.5, 0.6, 0.7, 0.8], [5000, 2000, 2000, 50, 10])
    s = dc.summarize(recs, "quick")
    assert [v["verdict"] for v in s["verdicts"]] == [NOT_REPRODUCED] * 3
    assert s["verdicts"][0]["numbers"]["coverage"]["bbe"] == pytest.approx(0.45)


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
    fig = plot_validate_doie_coverage(data)
    assert len(fig.axes) == 3
