"""Metrics against brute force, the runner (resume, determinism), and the explore command."""

import itertools
import json
import re

import numpy as np
import pytest

from simlemma_app.cli import main
from tabular import MDP
from tabular.explore import (
    RunRecord,
    learning_curves,
    plot_learning_curves,
    run,
    summarize,
    sweep,
)
from tabular.metrics import oracle_expected_rewards, trajectory_metrics


def _chain():
    """Three-state chain: a0 = back to 0 with reward 0.1, a1 = one step right (0 reward),
    a1 in state 2 stays with reward 1. gamma = 0.5."""
    P = np.zeros((3, 2, 3))
    P[:, 0, 0] = 1.0
    P[0, 1, 1] = P[1, 1, 2] = P[2, 1, 2] = 1.0
    R = np.zeros((3, 2))
    R[:, 0] = 0.1
    R[2, 1] = 1.0
    return MDP(P, R, 0.5)


def _brute_value(mdp, pi, s, horizon=200):
    """Deterministic chain: discounted return by rolling out ``horizon`` steps."""
    v, disc = 0.0, 1.0
    for _ in range(horizon):
        a = pi[s]
        v += disc * mdp.R[s, a]
        disc *= mdp.gamma
        s = int(np.argmax(mdp.P[s, a]))
    return v


def test_metrics_match_brute_force_on_tiny_chain():
    mdp = _chain()
    all_pis = [np.array(p) for p in itertools.product([0, 1], repeat=3)]
    v_star = np.array([max(_brute_value(mdp, p, s) for p in all_pis) for s in range(3)])
    states = np.array([0, 1, 2, 2, 0, 1])
    policies = np.array([[0, 0, 0], [1, 1, 1], [1, 0, 1]])
    index = np.array([0, 0, 1, 1, 2, 2])
    rewards = np.array([0.1, 0.0, 1.0, 1.0, 0.0, 0.1])
    eps = 0.05
    m = trajectory_metrics(mdp, states, policies, index, rewards, eps)
    v_pi = np.array([_brute_value(mdp, policies[i], s) for s, i in zip(states, index, strict=True)])
    np.testing.assert_allclose(m.v_policy, v_pi, atol=1e-12)
    np.testing.assert_allclose(m.v_star, v_star[states], atol=1e-12)
    assert m.sample_complexity == int(np.sum(v_pi < v_star[states] - eps))
    np.testing.assert_allclose(m.regret, np.sum(v_star[states] - v_pi), atol=1e-12)
    assert m.cumulative_reward == pytest.approx(2.2)


def test_oracle_expected_reward_is_exact_propagation():
    mdp = _chain()
    r = oracle_expected_rewards(mdp, [0.5, 0.5, 0.0], 4)
    # optimal policy: right everywhere; from 0: 0, 0, 1, 1; from 1: 0, 1, 1, 1
    np.testing.assert_allclose(r, [0.0, 0.5, 1.0, 1.0])


def test_run_is_deterministic_and_json_roundtrips():
    a = run("combolock", "mbie-eb", 60, 3, env_params={"n": 4})
    b = run("combolock", "mbie-eb", 60, 3, env_params={"n": 4})
    assert a.result() == b.result()
    back = RunRecord.from_dict(json.loads(json.dumps(a.to_dict())))
    assert back.result() == a.result()
    assert a.curve_steps[-1] == 60 and a.curve_reward[-1] == a.cumulative_reward


def test_sweep_resumes_without_redoing_finished_seeds(tmp_path):
    kw = dict(steps=40, epsilon=0.01, progress=False)
    full = sweep("riverswim", ["rmax", "qlearning"], 3, out=tmp_path / "full", **kw)
    assert (full.ran, full.loaded) == (6, 0)
    part = tmp_path / "part"
    first = sweep("riverswim", ["rmax", "qlearning"], [0, 2], out=part, **kw)
    assert first.ran == 4
    (part / "qlearning__seed0.json").unlink()  # a lost result
    finished = (part / "rmax__seed0.json").stat().st_mtime_ns
    resumed = sweep("riverswim", ["rmax", "qlearning"], 3, out=part, n_jobs=2, **kw)
    assert (resumed.ran, resumed.loaded) == (3, 3)
    assert (part / "rmax__seed0.json").stat().st_mtime_ns == finished
    assert [r.result() for r in resumed.records] == [r.result() for r in full.records]
    again = sweep("riverswim", ["rmax", "qlearning"], 3, out=part, **kw)
    assert (again.ran, again.loaded) == (0, 6)
    assert not list(part.glob("*.tmp"))


def test_sweep_refuses_mismatched_parameters(tmp_path):
    sweep("riverswim", ["rmax"], 1, 20, out=tmp_path, epsilon=0.01, progress=False)
    with pytest.raises(ValueError, match="different configuration.*steps"):
        sweep("riverswim", ["rmax"], 1, 30, out=tmp_path, epsilon=0.01, progress=False)


def test_summary_and_curves():
    recs = [
        run("combolock", name, 30, s, env_params={"n": 3}, epsilon=0.1)
        for name in ("rmax", "qlearning")
        for s in (0, 1)
    ]
    rows = summarize(recs)
    assert [r["agent"] for r in rows] == ["rmax", "qlearning"]
    x = [r.cumulative_reward for r in recs[:2]]
    assert rows[0]["cumulative_reward_mean"] == pytest.approx(np.mean(x))
    assert rows[0]["cumulative_reward_se"] == pytest.approx(np.std(x, ddof=1) / np.sqrt(2))
    curves = learning_curves(recs)
    assert curves["agents"]["rmax"][0].shape == curves["steps"].shape
    fig = plot_learning_curves(curves)
    assert fig.axes


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: run("nope", "mbie", 10, 0), "env = 'nope'"),
        (lambda: run("riverswim", "nope", 10, 0), "agent = 'nope'"),
        (lambda: run("riverswim", "mbie", 0, 0), "steps"),
        (lambda: run("riverswim", "mbie", 10, -1), "seed"),
        (lambda: run("riverswim", "mbie", 10, 0, epsilon=-1.0), "epsilon"),
        (lambda: sweep("riverswim", ["mbie", "mbie"], 1, 10), "duplicates"),
        (lambda: sweep("riverswim", ["mbie"], 0, 10), "seeds"),
        (lambda: sweep("riverswim", ["mbie"], 1, 10, n_jobs=0), "n_jobs"),
    ],
)
def test_bad_input_names_the_argument(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_explore_command_writes_results(tmp_path, capsys):
    out = tmp_path / "o"
    rc = main(
        [
            "explore",
            "--env",
            "combolock",
            "--agents",
            "rmax,qlearning",
            "--steps",
            "30",
            "--seeds",
            "2",
            "--out",
            str(out),
            "--no-progress",
            "--replan",
            "2",
        ]
    )
    assert rc == 0
    printed = capsys.readouterr().out
    assert re.search(r"\| rmax +\| +2 \|", printed) and "oracle" in printed
    for name in (
        "summary.csv",
        "summary.json",
        "runs.csv",
        "learning_curves.png",
        "rmax__seed1.json",
    ):
        assert (out / name).exists()
    rc = main(
        [
            "explore",
            "--env",
            "combolock",
            "--agents",
            "rmax,qlearning",
            "--steps",
            "30",
            "--seeds",
            "2",
            "--out",
            str(out),
            "--no-progress",
            "--replan",
            "2",
        ]
    )
    assert rc == 0 and "0 runs computed, 4 loaded" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--env", "nope"], "--env"),
        (["--agents", "mbie,nope"], "--agents"),
        (["--steps", "0"], "--steps"),
        (["--seeds", "0"], "--seeds"),
        (["--epsilon", "-1"], "--epsilon"),
    ],
)
def test_explore_command_bad_input_exits_2(argv, match, capsys, tmp_path):
    rc = main(["explore", "--out", str(tmp_path), "--no-progress", *argv])
    assert rc == 2
    assert match in capsys.readouterr().err


def test_explore_help_explains_numbers(capsys):
    with pytest.raises(SystemExit):
        main(["explore", "--help"])
    text = capsys.readouterr().out
    for word in ("--steps", "--seeds", "--epsilon", "--replan", "oracle", "standard error"):
        assert word in text


def test_the_same_explore_command_twice_gives_byte_identical_directories(tmp_path):
    """Records, CSVs, the summary and the figure hold no wall-clock time (issue: timings
    apart); wall times go only to --timings."""
    from simlemma_app.cli import main

    for d in ("a", "b"):
        argv = ["explore", "--env", "riverswim", "--agents", "mbie,qlearning", "--steps", "300",
                "--seeds", "2", "--out", str(tmp_path / d), "--no-progress",
                "--timings", str(tmp_path / f"{d}.timings.json")]  # fmt: skip
        assert main(argv) == 0
    a = {p.name: p.read_bytes() for p in sorted((tmp_path / "a").iterdir())}
    b = {p.name: p.read_bytes() for p in sorted((tmp_path / "b").iterdir())}
    assert set(a) >= {"summary.csv", "runs.csv", "summary.json", "learning_curves.png"}
    assert a == b
    timings = json.loads((tmp_path / "a.timings.json").read_text())
    assert set(timings) == {"mbie__seed0", "mbie__seed1", "qlearning__seed0", "qlearning__seed1"}
