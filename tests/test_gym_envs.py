"""The package's environments in gymnasium's registry (``deep.gym_envs``): every ``simlemma/``
id passes gymnasium's environment checker, and every environment of the package has an id."""

from __future__ import annotations

import subprocess
import sys
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from deep import gym_envs
from deep.envs import ENVIRONMENTS as DEEP_ENVIRONMENTS
from tabular.envs import ENVIRONMENTS as TABULAR_ENVIRONMENTS

gym_envs.register_envs()
#: Every id in the namespace, read from gymnasium's registry (not from our table).
REGISTERED = sorted(i for i in gymnasium.registry if i.startswith(f"{gym_envs.NAMESPACE}/"))


def test_every_environment_of_the_package_has_an_id():
    assert set(gym_envs.TABULAR_IDS) == set(TABULAR_ENVIRONMENTS)
    assert set(gym_envs.DEEP_IDS) == set(DEEP_ENVIRONMENTS) - {"mountaincar"}
    assert sorted(gym_envs.IDS) == REGISTERED
    assert len(set(gym_envs.IDS)) == len(gym_envs.IDS) == 10


@pytest.mark.parametrize("env_id", REGISTERED)
def test_every_registered_id_passes_the_gymnasium_env_checker(env_id):
    env = gymnasium.make(env_id)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning of the checker fails the test
        check_env(env.unwrapped, skip_render_check=True)
        # and through make's own wrappers (the passive checker runs on the first calls)
        obs, _ = env.reset(seed=3)
        assert env.observation_space.contains(obs)
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs) and np.isfinite(reward)
    env.close()


def test_an_id_builds_the_class_it_names_with_make_kwargs():
    env = gymnasium.make("simlemma/VisualGridworld-v0", size=5)
    assert type(env.unwrapped).__name__ == "VisualGridworld" and env.unwrapped.size == 5
    one_hot = gymnasium.make("simlemma/RiverSwimOneHot-v0", max_steps=7)
    assert one_hot.observation_space.shape == (6,) and one_hot.unwrapped.max_steps == 7
    assert type(one_hot.unwrapped.env).__name__ == "RiverSwim"


def test_registering_twice_is_a_no_op_and_a_foreign_entry_point_is_refused(monkeypatch):
    spec = gymnasium.registry["simlemma/RiverSwim-v0"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "overriding" warning
        assert gym_envs.register_envs() == gym_envs.IDS
    assert gymnasium.registry["simlemma/RiverSwim-v0"] is spec
    monkeypatch.setitem(
        gymnasium.registry, "simlemma/RiverSwim-v0",
        gymnasium.envs.registration.EnvSpec("simlemma/RiverSwim-v0", entry_point="x.y:Z"),
    )  # fmt: skip
    with pytest.raises(ValueError, match=r"simlemma/RiverSwim-v0.*'x\.y:Z'"):
        gym_envs.register_envs()


def test_gymnasium_make_reaches_the_ids_without_an_import_of_ours():
    """gymnasium's own ``module:id`` form, in a fresh interpreter."""
    code = (
        "import gymnasium\n"
        "env = gymnasium.make('deep.gym_envs:simlemma/CombinationLock-v0')\n"
        "print(type(env.unwrapped).__name__, env.reset(seed=0)[0])\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=False)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split()[0] == "CombinationLock"
