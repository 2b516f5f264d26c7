"""Gymnasium ids as DQN environments (``deep.gym_ids``) and ``simlemma deep run --env <id>``:
the id is available for the run only, bad ids are one line, V_MAX is never invented, and the
DQN learns CartPole-v1 in 5,000 steps."""

from __future__ import annotations

import json
import sys
import threading

import pytest

pytest.importorskip("torch")

from deep import gym_ids  # noqa: E402
from deep.dqn import DQNConfig  # noqa: E402
from deep.envs import ENVIRONMENTS, make_env  # noqa: E402
from simlemma_app.cli import main  # noqa: E402


def test_an_id_is_a_deep_env_name_inside_the_block_only():
    assert "CartPole-v1" not in ENVIRONMENTS
    with gym_ids.available("CartPole-v1") as name:
        assert name == "CartPole-v1"
        env = make_env("CartPole-v1")
        assert env.observation_space.shape == (4,) and env.action_space.n == 2
        with gym_ids.available("CartPole-v1"):  # nested: one entry, kept for the outer block
            pass
        assert "CartPole-v1" in ENVIRONMENTS
    assert "CartPole-v1" not in ENVIRONMENTS


def test_a_package_name_is_left_alone():
    before = ENVIRONMENTS["riverswim"]
    with gym_ids.available("riverswim"):
        assert ENVIRONMENTS["riverswim"] is before
    assert ENVIRONMENTS["riverswim"] is before


def test_concurrent_blocks_share_one_entry_and_leave_the_table_as_before():
    before = dict(ENVIRONMENTS)
    barrier, seen, errors = threading.Barrier(6), [], []

    def user() -> None:
        try:
            with gym_ids.available("Acrobot-v1"):
                barrier.wait(timeout=30)  # every thread inside at once
                seen.append(ENVIRONMENTS["Acrobot-v1"])
                barrier.wait(timeout=30)
        except Exception as exc:  # pragma: no cover - reported below
            errors.append(exc)

    threads = [threading.Thread(target=user) for _ in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert len(seen) == 6 and all(f is seen[0] for f in seen)
    assert ENVIRONMENTS == before


def test_the_entry_is_removed_when_the_block_raises():
    with pytest.raises(RuntimeError), gym_ids.available("CartPole-v1"):
        raise RuntimeError
    assert "CartPole-v1" not in ENVIRONMENTS


@pytest.mark.parametrize(
    "env, needle",
    [
        ("Pendulum-v1", "action space Box"),
        ("simlemma/RiverSwim-v0", "observation space Discrete(6) is not a Box"),
        ("nowhere", "neither a name of deep.envs.ENVIRONMENTS nor a registered gymnasium id"),
        ("CartPole-v9", "doesn't exist"),
        ("no_such_module:CartPole-v1", "module 'no_such_module' cannot be imported"),
        ("", "must be a non-empty string"),
    ],
)
def test_a_bad_id_is_refused_naming_the_argument_and_the_value(env, needle):
    with pytest.raises(ValueError, match="^env = ") as info:
        with gym_ids.available(env):
            pass
    assert needle in str(info.value) and repr(env) in str(info.value)


def test_a_tabular_id_points_at_its_one_hot_form():
    with pytest.raises(ValueError, match="its one-hot form is 'simlemma/SixArmsOneHot-v0'"):
        with gym_ids.available("simlemma/SixArms-v0"):
            pass


def test_a_minigrid_id_without_minigrid_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "minigrid", None)  # import minigrid raises ImportError
    with pytest.raises(ValueError, match=r"needs the minigrid package: pip install"):
        with gym_ids.available("MiniGrid-NotRegisteredAnywhere-v0"):
            pass


def test_our_ids_carry_their_own_v_max_and_other_ids_none():
    with gym_ids.available("simlemma/VisualGridworld-v0"):
        assert make_env("simlemma/VisualGridworld-v0").v_max(0.99) == 1.0  # V_MAX = R_MAX = 1
    assert gym_ids.knows_v_max("simlemma/RiverSwimOneHot-v0")
    assert gym_ids.knows_v_max("mountaincar")  # a package name: deep.dqn's own rule
    assert not gym_ids.knows_v_max("CartPole-v1")


@pytest.mark.parametrize("rule, clip", [("vmi", False), ("doie", False), ("bbe", True)])
def test_a_rule_needing_v_max_is_refused_on_an_unbounded_env_unless_given(rule, clip):
    with pytest.raises(ValueError, match=r"^v_max = None: .*needs V_MAX.*'CartPole-v1'"):
        gym_ids.check_v_max("CartPole-v1", rule, clip, None)
    gym_ids.check_v_max("CartPole-v1", rule, clip, 100.0)  # given: accepted
    gym_ids.check_v_max("simlemma/PointMaze-v0", rule, clip, None)  # its own bound
    gym_ids.check_v_max("CartPole-v1", "plain", False, None)  # V_MAX only reported


def test_run_trains_on_an_id_and_names_its_record_without_a_slash(tmp_path):
    from deep.run import run

    config = DQNConfig(env="simlemma/RiverSwimOneHot-v0", env_kwargs={"max_steps": 40},
                       steps=200, learning_starts=50, batch_size=8)  # fmt: skip
    record, _ = run(config, out=tmp_path)
    assert record.config["env"] == "simlemma/RiverSwimOneHot-v0"
    assert record.v_max == pytest.approx(make_env("riverswim").v_max(0.99))  # its own bound
    assert (tmp_path / "simlemma--RiverSwimOneHot-v0__plain__none__kappa0__seed0.json").exists()
    assert "simlemma/RiverSwimOneHot-v0" not in ENVIRONMENTS


def _cli(argv, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    return code, capsys.readouterr()


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--env", "Pendulum-v1"], "--env = 'Pendulum-v1'"),
        (["--env", "Taxi-v3"], "--env = 'Taxi-v3'"),
        (["--env", "CartPole-v1", "--rule", "vmi", "--novelty", "rnd"], "--v-max"),
        (["--env", "CartPole-v1", "--clip"], "--v-max"),
        (["--env", "CartPole-v1", "--v-max", "nan"], "--v-max"),
        (["--env", "CartPole-v1", "--v-max", "-1"], "v_max"),
    ],
)
def test_a_bad_gym_id_on_the_command_line_is_one_line(extra, needle, capsys):
    code, out = _cli(["deep", "run", "--steps", "10", "--no-progress", *extra], capsys)
    assert code == 2
    assert "Traceback" not in out.err and len(out.err.strip().splitlines()) == 1
    assert needle in out.err, out.err


#: Pre-registered (fixed before the first run): seeded CartPole-v1, 5,000 steps, the command's
#: defaults; the mean return of the last 10 episodes must reach 100, against about 22 for a
#: uniformly random policy (22.7 over 200 episodes). Measured: 168.9 for seed 0; seeds 0-9 gave
#: 169, 156, 163, 147, 186, 108, 309, 159, 110, 184.
CARTPOLE_LEARNED = 100.0


def test_deep_run_learns_cartpole_in_5000_steps(tmp_path, capsys):
    argv = ["deep", "run", "--env", "CartPole-v1", "--steps", "5000", "--seed", "0",
            "--no-progress", "--out", str(tmp_path)]  # fmt: skip
    code, out = _cli(argv, capsys)
    assert code == 0, out.err
    assert "preset of CartPole-v1" in out.out and "(no V_MAX known)" in out.out
    record = json.loads((tmp_path / "CartPole-v1__plain__none__kappa0__seed0.json").read_text())
    assert record["config"]["hidden"] == [120, 84] and record["config"]["eps_decay"] == 2500
    tail = record["episode_returns"][-10:]
    assert len(tail) == 10 and sum(tail) / 10 >= CARTPOLE_LEARNED, tail


def test_bbe_without_clipping_runs_on_cartpole(tmp_path, capsys):
    argv = ["deep", "run", "--env", "CartPole-v1", "--rule", "bbe", "--novelty", "rnd",
            "--kappa", "0.1", "--steps", "700", "--learning-starts", "100", "--no-progress"]
    code, out = _cli(argv, capsys)
    assert code == 0, out.err
    assert "bonus mean" in out.out and "bonus mean 0," not in out.out


def test_minigrid_runs_through_a_flat_observation(capsys):
    pytest.importorskip("minigrid")
    with gym_ids.available("MiniGrid-Empty-5x5-v0"):
        env = make_env("MiniGrid-Empty-5x5-v0")
        obs, _ = env.reset(seed=0)
        assert obs.shape == (147,) and obs.dtype.name == "float32"
        assert env.action_space.n == 7
    argv = ["deep", "run", "--env", "MiniGrid-Empty-5x5-v0", "--steps", "300",
            "--learning-starts", "100", "--batch-size", "16", "--no-progress"]  # fmt: skip
    code, out = _cli(argv, capsys)
    assert code == 0, out.err
    assert "episodes" in out.out
