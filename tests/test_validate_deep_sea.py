"""``deep-sea`` (deep/validate/deep_sea.py): the gymnasium adapter of bsuite's DeepSea, bsuite's
score through the pandas shim, configurations, one tiny run, and verdicts from records."""

from __future__ import annotations

import copy
import re

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("bsuite")

import pandas as pd  # noqa: E402
from bsuite.environments.deep_sea import DeepSea  # noqa: E402

from deep.envs import ENVIRONMENTS  # noqa: E402
from deep.validate import deep_sea as ds  # noqa: E402
from deep.validate.base import INCONCLUSIVE, NOT_REPRODUCED, REPRODUCED  # noqa: E402


def test_adapter_reproduces_bsuite_dynamics():
    n = 6
    rng = np.random.default_rng(0)
    env, raw = ds.DeepSeaEnv(n), DeepSea(size=n, mapping_seed=ds.MAPPING_SEED)
    for _ in range(5):
        obs, _ = env.reset(seed=1)
        np.testing.assert_array_equal(obs, raw.reset().observation.reshape(-1))
        for t in range(n):
            a = int(rng.integers(2))
            obs, r, term, trunc, info = env.step(a)
            ts = raw.step(a)
            np.testing.assert_array_equal(obs, ts.observation.reshape(-1))
            assert obs.dtype == np.float32 and obs.shape == (n * n,)
            assert r == ts.reward and term == ts.last() and trunc is False
            assert term == (t == n - 1)
        assert info == raw.bsuite_info()
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(0)
    assert env.v_max(0.99) == 1.0


def test_optimal_path_earns_bsuite_optimal_return():
    n = 5
    env = ds.DeepSeaEnv(n)
    mapping = env.env._action_mapping
    env.reset()
    total = 0.0
    for t in range(n):
        _, r, term, _, info = env.step(int(mapping[t, t]))  # "right" on the diagonal
        total += r
    assert term and total == pytest.approx(0.99) and info["total_bad_episodes"] == 0


def test_shim_scores_with_bsuite_and_leaves_pandas_unchanged():
    assert not hasattr(pd.Series, "append")
    with ds.pandas_series_append():
        assert hasattr(pd.Series, "append")
    assert not hasattr(pd.Series, "append")
    # size 4 solved at episode 2 (bad, good: 1/2 < 0.9); size 12 never solved
    solved = [1, 1, 1, 1, 1]
    unsolved = list(range(1, 51))
    out = ds.bsuite_score([4, 12], [solved, unsolved])
    assert out["per_size"] == {4: 1.0, 12: 0.0} and out["score"] == 0.5
    assert out["solved_episode"] == {4: 2, 12: None}
    assert not hasattr(pd.Series, "append")


def test_shim_restores_even_on_error():
    with pytest.raises(KeyError), ds.pandas_series_append():
        raise KeyError("inside")
    assert not hasattr(pd.Series, "append")


def test_configs_have_unique_safe_ids():
    for profile in ("quick", "full"):
        cs = ds.configs(profile, 3)
        ids = [c["id"] for c in cs]
        assert len(set(ids)) == len(ids)
        assert all(re.fullmatch(r"[A-Za-z0-9_.\-]+", i) for i in ids)
        for c in cs:
            assert c["dqn"]["steps"] == c["size"] * c["episodes"]
    full = ds.configs("full", 1)
    assert min(c["size"] for c in full) == 8 and max(c["size"] for c in full) >= 30
    assert {c["contestant"] for c in ds.configs("quick", 1)} == set(ds.CONTESTANTS)


def _tiny(contestant: str = "doie-counts", episodes: int = 6) -> dict:
    c = copy.deepcopy(next(c for c in ds.configs("quick", 1)
                           if c["contestant"] == contestant and c["size"] == 4))  # fmt: skip
    c["episodes"] = episodes
    c["dqn"].update(steps=4 * episodes, hidden=[8], learning_starts=8)
    return c


def test_tiny_run_logs_bsuite_bookkeeping_and_restores_registry():
    c = _tiny("vmi-counts")
    c["stop_when_solved"] = False
    r = ds.run(c)
    assert ds.ENV_NAME not in ENVIRONMENTS
    assert r["episodes_run"] == 6 and len(r["total_bad_episodes"]) == 6
    assert np.all(np.diff(r["total_bad_episodes"]) >= 0)
    good = [t > 0.5 for t in r["episode_returns"]]
    bad = np.diff([0, *r["total_bad_episodes"]])
    assert [not b for b in bad] == good  # deterministic DeepSea: good iff reward reached
    assert r == ds.run(c)  # a pure function of its configuration


def test_run_stops_once_solved():
    c = _tiny("doie-counts", episodes=40)
    r = ds.run(c)
    if r["solved_episode"] is not None:
        assert r["episodes_run"] == r["solved_episode"]
        assert r["total_bad_episodes"][-1] / r["episodes_run"] < ds.THRESH
    out = ds.bsuite_score([4], [r["total_bad_episodes"]])
    assert out["solved_episode"][4] == r["solved_episode"]


def _record(contestant: str, size: int, seed: int, solved_at: int | None, budget: int = 50):
    """A run whose episodes are all bad until ``solved_at`` (< 10: ``(e - 1) / e < 0.9``
    first there), which is good."""
    if solved_at is None:
        bad = list(range(1, budget + 1))
    else:
        bad = [*range(1, solved_at), solved_at - 1]
    returns = [0.99 if (i and bad[i] == bad[i - 1]) or (i == 0 and bad[0] == 0) else 0.0
               for i in range(len(bad))]  # fmt: skip
    return {"config": {"contestant": contestant, "size": size, "seed": seed, "episodes": budget},
            "episode_returns": returns, "total_bad_episodes": bad, "denoised_return": 0.0,
            "episodes_run": len(bad), "first_success_episode": solved_at,
            "solved_episode": solved_at, "stopped_early": solved_at is not None}  # fmt: skip


def _records(optimist_solves, egreedy_solves, seeds=4):
    recs = []
    for s in range(seeds):
        for n in (8, 12, 30):
            recs.append(_record("egreedy", n, s, 9 if egreedy_solves(s) else None))
            for name in ds.TESTED:
                recs.append(_record(name, n, s, 9 if optimist_solves(s) else None))
    return recs


def _by_claim(summary):
    return {v["claim"]: v["verdict"] for v in summary["verdicts"]}


def test_summarize_reproduces_when_optimism_solves_and_dithering_fails():
    v = _by_claim(ds.summarize(_records(lambda s: True, lambda s: False), "full"))
    assert len(v) == len(ds.TESTED) + 1 and set(v.values()) == {REPRODUCED}


def test_summarize_does_not_reproduce_when_dithering_solves():
    v = _by_claim(ds.summarize(_records(lambda s: True, lambda s: True), "full"))
    assert set(v.values()) == {NOT_REPRODUCED}


def _optimists_solve(sizes, seeds=10):
    """Records in which every optimist solves exactly ``sizes`` and dithering nothing."""
    recs = []
    for s in range(seeds):
        for n in (8, 12, 30):
            recs.append(_record("egreedy", n, s, None))
            recs += [_record(name, n, s, 9 if n in sizes else None) for name in ds.TESTED]
    return recs


def test_claim_one_reads_only_the_sizes_beyond_small_n():
    # every optimist solves N = 8 and nothing larger, dithering solves nothing: no lead at N >= 12
    summary = ds.summarize(_optimists_solve({8}), "full")
    claim1 = [v for v in summary["verdicts"] if "beats epsilon-greedy" in v["claim"]]
    assert len(claim1) == len(ds.TESTED)
    assert {v["verdict"] for v in claim1} == {NOT_REPRODUCED}
    assert {v["numbers"]["sizes"] == [12, 30] for v in claim1} == {True}


def test_claim_one_pools_the_large_sizes():
    # solving N = 12 in every seed and N = 30 in none is a pooled score of 0.5 > 0
    summary = ds.summarize(_optimists_solve({12}), "full")
    claim1 = [v for v in summary["verdicts"] if "beats" in v["claim"]]
    assert {v["verdict"] for v in claim1} == {REPRODUCED}
    assert {v["numbers"]["score"] for v in claim1} == {0.5}


def test_summarize_is_inconclusive_when_seeds_disagree():
    v = _by_claim(ds.summarize(_records(lambda s: s % 2 == 0, lambda s: s % 2 == 1), "full"))
    assert set(v.values()) == {INCONCLUSIVE}


def test_one_seed_is_inconclusive_with_point_verdicts():
    s = ds.summarize(_records(lambda s: True, lambda s: False, seeds=1), "full")
    assert {v["verdict"] for v in s["verdicts"]} == {INCONCLUSIVE}
    assert {v["numbers"]["point_verdict"] for v in s["verdicts"]} == {REPRODUCED}
    assert s["measured"]["table"]["egreedy"][0]["bsuite_score"] == 0.0


def test_criteria_are_pre_registered_with_power_notes():
    for crit in (ds.BEATS_DITHERING, ds.DITHERING_FAILS):
        assert crit.seeds == ds.SEEDS_FULL and crit.power and crit.how_it_could_fail
    assert "Sec. 2.2.1" in ds.__doc__ and "not PAC-efficient" in ds.__doc__


def test_scoring_leaves_matplotlib_settings_as_they_were():
    """bsuite's analysis module sets a plotting style on import; the score must not leak it
    into figures drawn later in the same process."""
    import subprocess
    import sys

    code = ("import matplotlib; before = dict(matplotlib.rcParams); "
            "from deep.validate import deep_sea; "
            "deep_sea.bsuite_score([4], [[1, 1, 1]]); "
            "after = dict(matplotlib.rcParams); "
            "print(sorted(k for k in before if str(before[k]) != str(after[k])))")  # fmt: skip
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)  # fmt: skip
    assert out.stdout.strip() == "[]"
