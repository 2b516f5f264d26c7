"""The deep-RL environments (deep/envs.py): gymnasium API, seeding, episode ends, walls, one-hot
observations, coverage cells and argument errors."""

import math
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from deep.envs import (
    COVERAGE_BINS,
    ENVIRONMENTS,
    MAZES,
    OneHot,
    PointMaze,
    VisualGridworld,
    coverage_cells,
    make_env,
)
from tabular.envs import CombinationLock, GridWorld, RiverSwim, SixArms

UP, RIGHT, DOWN, LEFT = VisualGridworld.UP, VisualGridworld.RIGHT, VisualGridworld.DOWN, 3
EAST, NORTH_EAST, NORTH, SOUTH_EAST, SOUTH = 0, 1, 2, 7, 6

#: A route through the "u" maze from (0.1, 0.1): north-east, north past the arm's top, east
#: over it, down into the cup (30 moves of 0.05).
U_ROUTE = [NORTH_EAST] * 10 + [NORTH] * 10 + [EAST] * 3 + [SOUTH_EAST] * 5 + [SOUTH] * 2

CHECKED = {
    "visual-gridworld": lambda: VisualGridworld(),
    "visual-gridworld-slip": lambda: VisualGridworld(size=5, cell=3, slip=0.3, goal_marker=0.2),
    "visual-gridworld-walls": lambda: VisualGridworld(size=4, walls=[(1, 1), (2, 2)]),
    "point-maze": lambda: PointMaze(),
    "point-maze-open": lambda: PointMaze("open", step_size=0.1, max_steps=20),
    "riverswim": lambda: make_env("riverswim"),
    "sixarms": lambda: make_env("sixarms", max_steps=100),
    "combolock": lambda: make_env("combolock", n=5),
    "gridworld": lambda: make_env("gridworld", slip=0.2),
}


def _rollout(env, seed, actions, options=None):
    """(obs, reward, terminated, truncated, info) of every step, resetting at episode ends."""
    obs, info = env.reset(seed=seed, options=options)
    out = [(obs, 0.0, False, False, info)]
    for a in actions:
        step = env.step(a)
        out.append(step)
        if step[2] or step[3]:
            out.append((*env.reset(), False, False))
    return out


def _same(a, b):
    if len(a) != len(b):
        return False
    for x, y in zip(a, b, strict=True):
        if not np.array_equal(x[0], y[0]) or x[1:] != y[1:]:
            return False
    return True


# --- gymnasium API ---------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(CHECKED))
def test_check_env_passes_without_warnings(name):
    env = CHECKED[name]()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)


@pytest.mark.parametrize("name", list(CHECKED))
def test_observations_are_float32_in_the_observation_space(name):
    env = CHECKED[name]()
    rng = np.random.default_rng(0)
    obs, _ = env.reset(seed=1)
    for a in rng.integers(env.action_space.n, size=200).tolist():
        assert obs.dtype == np.float32 and obs in env.observation_space
        obs, reward, terminated, truncated, _ = env.step(a)
        assert type(reward) is float and type(terminated) is bool and type(truncated) is bool
        if terminated or truncated:
            obs, _ = env.reset()


def test_registry_names_and_types():
    assert set(ENVIRONMENTS) == {
        "visual-gridworld", "point-maze", "riverswim", "sixarms", "combolock", "gridworld",
        "mountaincar",
    }  # fmt: skip
    assert isinstance(make_env("visual-gridworld", size=4), VisualGridworld)
    assert isinstance(make_env("point-maze"), PointMaze)
    for name, cls in [("riverswim", RiverSwim), ("sixarms", SixArms),
                      ("combolock", CombinationLock), ("gridworld", GridWorld)]:  # fmt: skip
        env = make_env(name)
        assert isinstance(env, OneHot) and isinstance(env.env, cls)


def test_mountaincar_is_gymnasiums_own():
    env = make_env("mountaincar")
    assert isinstance(env, gymnasium.Env) and env.spec.id == "MountainCar-v0"
    a = _rollout(env, 3, [0, 2, 1] * 10)
    b = _rollout(make_env("mountaincar"), 3, [0, 2, 1] * 10)
    assert _same(a, b)


# --- seeding ---------------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(CHECKED))
def test_same_seed_gives_the_same_trajectory(name):
    env = CHECKED[name]()
    actions = np.random.default_rng(5).integers(env.action_space.n, size=300).tolist()
    first = _rollout(env, 11, actions)
    assert _same(first, _rollout(env, 11, actions))  # the same env, reseeded
    assert _same(first, _rollout(CHECKED[name](), 11, actions))  # a fresh env


@pytest.mark.parametrize(
    "name", ["visual-gridworld-slip", "point-maze", "riverswim", "sixarms", "gridworld"]
)
def test_different_seeds_differ_where_there_is_randomness(name):
    env = CHECKED[name]()
    actions = np.random.default_rng(5).integers(env.action_space.n, size=300).tolist()
    assert not _same(_rollout(env, 1, actions), _rollout(env, 2, actions))


def test_deterministic_gridworld_ignores_the_seed():
    env = VisualGridworld(size=5)
    actions = np.random.default_rng(0).integers(4, size=100).tolist()
    assert _same(_rollout(env, 1, actions), _rollout(env, 2, actions))


def test_one_hot_follows_the_tabular_trajectory_of_the_same_seed():
    """OneHot reduces to the tabular environment: same seed, same states and rewards."""
    actions = np.random.default_rng(2).integers(2, size=500).tolist()
    tab = RiverSwim()
    s, _ = tab.reset(seed=9)
    states, rewards = [s], []
    for a in actions:
        s, r, *_ = tab.step(a)
        states.append(s)
        rewards.append(r)
    env = OneHot(RiverSwim())
    obs, info = env.reset(seed=9)
    got_states, got_rewards = [info["state"]], []
    for a in actions:
        obs, r, _, _, info = env.step(a)
        got_states.append(info["state"])
        got_rewards.append(r)
    assert got_states == states and got_rewards == rewards


# --- episode ends ----------------------------------------------------------------------------


def test_gridworld_goal_terminates_with_reward_one():
    env = VisualGridworld(size=4)
    obs, info = env.reset(seed=0)
    assert info["state"] == env.start_state == 12
    path = [UP] * 3 + [RIGHT] * 3
    for k, a in enumerate(path):
        obs, r, terminated, truncated, info = env.step(a)
        last = k == len(path) - 1
        assert (r, terminated, truncated) == ((1.0, True, False) if last else (0.0, False, False))
    assert info["state"] == env.goal_state == 3
    with pytest.raises(RuntimeError, match="reset"):
        env.step(UP)


def test_gridworld_time_limit_truncates_only():
    env = VisualGridworld(size=4)
    assert env.max_steps == 16
    env.reset(seed=0)
    for t in range(1, env.max_steps + 1):
        _, r, terminated, truncated, _ = env.step(DOWN)  # into the bottom edge: stays
        assert r == 0.0 and terminated is False and truncated is (t == env.max_steps)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(DOWN)


def test_goal_on_the_last_step_is_termination_not_truncation():
    env = VisualGridworld(size=4, max_steps=6)
    env.reset(seed=0)
    for a in [UP] * 3 + [RIGHT] * 2:
        assert env.step(a)[2:4] == (False, False)
    assert env.step(RIGHT)[1:4] == (1.0, True, False)


@pytest.mark.parametrize(
    "size, slip, max_steps, expected",
    [
        (8, 0.0, None, 32),  # max(ceil(150 * 8 / 42) = 29, 4 * 8)
        (42, 0.0, None, 168),  # max(150, 168)
        (8, 0.2, None, 40),  # 32 / 0.8
        (42, 0.1, 150, 167),  # ceil(150 / 0.9) (A.3)
        (8, 0.0, 7, 7),
    ],
)
def test_gridworld_time_limit(size, slip, max_steps, expected):
    assert VisualGridworld(size=size, slip=slip, max_steps=max_steps).max_steps == expected


def test_point_maze_goal_terminates_and_time_limit_truncates():
    env = PointMaze()
    env.reset(seed=0, options={"position": (0.1, 0.1)})
    for k, a in enumerate(U_ROUTE):
        _, r, terminated, truncated, _ = env.step(a)
        last = k == len(U_ROUTE) - 1
        assert (r, terminated, truncated) == ((1.0, True, False) if last else (0.0, False, False))
    assert math.dist(env.position, MAZES["u"].goal) <= env.goal_radius
    env.reset(seed=0)
    for t in range(1, 51):
        _, r, terminated, truncated, _ = env.step(SOUTH)  # against the bottom edge
        assert r == 0.0 and terminated is False and truncated is (t == 50)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(SOUTH)


def test_one_hot_truncates_at_max_steps_and_otherwise_never_ends():
    env = make_env("combolock", n=4, max_steps=5)
    env.reset(seed=0)
    ends = [env.step(1)[2:4] for _ in range(5)]
    assert ends == [(False, False)] * 4 + [(False, True)]
    env = make_env("combolock", n=4)
    env.reset(seed=0)
    assert all(env.step(1)[2:4] == (False, False) for _ in range(1000))


# --- dynamics --------------------------------------------------------------------------------


def test_gridworld_edges_and_walls_block():
    env = VisualGridworld(size=4, walls=[(2, 0), (1, 2)])
    start = env.start_state  # (3, 0): a wall above, edges below and to the left
    for a, expected in [(UP, start), (DOWN, start), (LEFT, start), (RIGHT, start + 1)]:
        env.reset(seed=0)
        assert env.step(a)[4]["state"] == expected
    env.reset(seed=0, options={"state": 0})  # the top-left corner
    assert env.step(LEFT)[4]["state"] == 0 and env.step(UP)[4]["state"] == 0
    assert env.step(DOWN)[4]["state"] == 4
    env.reset(seed=0, options={"state": 5})  # (1, 1), the wall (1, 2) to its right
    assert env.step(RIGHT)[4]["state"] == 5
    assert env.next_state[5].tolist() == [1, 5, 9, 4]


def test_gridworld_slip_replaces_the_action_uniformly():
    """P(intended move) = 1 - eta + eta / 4; each other move eta / 4 (appendix A.3)."""
    eta, n = 0.4, 4000
    env = VisualGridworld(size=5, slip=eta, max_steps=10 * n)
    env.reset(seed=3, options={"state": 12})  # the centre: every move changes the cell
    moves = {-5: 0, 1: 0, 5: 0, -1: 0}
    for _ in range(n):
        env.reset(options={"state": 12})
        moves[env.step(UP)[4]["state"] - 12] += 1
    expected = {-5: 1 - eta + eta / 4, 1: eta / 4, 5: eta / 4, -1: eta / 4}
    for d, p in expected.items():
        assert abs(moves[d] / n - p) < 4 * math.sqrt(p * (1 - p) / n), (d, moves)


def test_point_maze_wall_stops_the_move_just_short_of_it():
    env = PointMaze()
    env.reset(options={"position": (0.47, 0.5)})
    obs, *_ = env.step(EAST)  # the left arm starts at x = 0.5
    x, y = env.position
    assert 0.5 - 1e-6 < x < 0.5 and y == 0.5
    assert env.step(EAST)[0][0] == obs[0]  # pushing again does not move it
    env.reset(options={"position": (0.8, 0.4)})
    env.step(SOUTH)  # the base's top is y = 0.35
    assert 0.35 < env.position[1] < 0.35 + 1e-6


def test_point_maze_never_enters_a_wall_and_its_cells_are_open():
    env = PointMaze(step_size=0.037)
    rng = np.random.default_rng(0)
    env.reset(seed=4)
    seen = set()
    for a in rng.integers(8, size=20_000).tolist():
        obs, _, terminated, truncated, info = env.step(a)
        x, y = env.position
        assert 0.0 <= x <= 1.0 and 0.0 <= y <= 1.0
        for x0, y0, x1, y1 in env.walls:
            assert not (x0 <= x <= x1 and y0 <= y <= y1), (x, y)
        assert 0 <= info["cell"] < COVERAGE_BINS**2 and env.open_cells[info["cell"]]
        assert info["cell"] == coverage_cells(env.position)
        seen.add(info["cell"])
        if terminated or truncated:
            env.reset(options={"position": tuple(rng.uniform(0, 0.45, size=2))})
    assert len(seen) > 200


def test_point_maze_start_is_drawn_from_the_start_box():
    env = PointMaze()
    layout = MAZES["u"]
    starts = np.array([env.reset(seed=s)[0] for s in range(50)])
    assert (starts >= np.float32(layout.start_low)).all()
    assert (starts <= np.float32(layout.start_high)).all()
    assert len({tuple(p) for p in starts.tolist()}) == 50


def test_coverage_cells_partition_the_square():
    pts = np.array([[0.0, 0.0], [1.0, 1.0], [0.999, 0.0], [0.0, 0.026], [0.5, 0.5]])
    np.testing.assert_array_equal(coverage_cells(pts), [0, 1599, 39, 40, 20 * 40 + 20])
    u = PointMaze()
    assert u.n_cells == 1600 and u.open_cells.shape == (1600,)
    # The "u" walls cover whole cells: the arm 2 x 24 and the base 20 x 2, sharing 2 x 2.
    assert int((~u.open_cells).sum()) == 2 * 24 + 20 * 2 - 4
    assert PointMaze("open").open_cells.all()


# --- observations ----------------------------------------------------------------------------


def test_gridworld_image_marks_the_agent_cell():
    env = VisualGridworld(size=4, cell=3, goal_marker=0.25)
    obs, info = env.reset(seed=0)
    assert obs.shape == (1, 12, 12)
    r, c = divmod(info["state"], 4)
    np.testing.assert_array_equal(obs[0, 3 * r : 3 * r + 3, 3 * c : 3 * c + 3], 1.0)
    np.testing.assert_array_equal(obs[0, 0:3, 9:12], 0.25)  # the goal, top-right
    assert obs.sum() == 9 * 1.0 + 9 * 0.25
    obs2, *_ = env.step(RIGHT)
    assert not np.shares_memory(obs, obs2) and obs[0, 9, 0] == 1.0  # the old one is kept
    plain, _ = VisualGridworld(size=4, cell=3).reset(seed=0)
    assert plain.sum() == 9.0


@pytest.mark.parametrize("name", ["riverswim", "sixarms", "combolock", "gridworld"])
def test_one_hot_observation_matches_info_state(name):
    env = make_env(name)
    obs, info = env.reset(seed=0)
    rng = np.random.default_rng(1)
    for a in rng.integers(env.n_actions, size=300).tolist():
        assert obs.shape == (env.n_states,) and obs.sum() == 1.0
        assert int(obs.argmax()) == info["state"] == env.state
        obs, _, _, _, info = env.step(a)


def test_one_hot_keeps_the_exact_model():
    inner = RiverSwim(gamma=0.9)
    env = OneHot(inner, max_steps=10)
    assert env.model is inner.model and (env.n_states, env.n_actions) == (6, 2)
    assert env.r_max == 10000.0
    assert env.v_max() == pytest.approx(10000.0 / (1 - 0.9))
    assert env.v_max(0.5) == pytest.approx(20000.0)


def test_goal_tasks_have_v_max_equal_to_r_max():
    """Terminal goal reward 1 is the only reward: V_MAX = R_MAX = 1 (thesis Sec. 4.2)."""
    for env in (VisualGridworld(), PointMaze()):
        assert env.r_max == 1.0 and env.v_max(0.99) == 1.0 and env.v_max(1.0) == 1.0


# --- argument errors -------------------------------------------------------------------------


@pytest.mark.parametrize(
    "build, match",
    [
        (lambda: VisualGridworld(size=0), r"size = 0"),
        (lambda: VisualGridworld(size=-3), r"size = -3"),
        (lambda: VisualGridworld(size=2.5), r"size = 2.5"),
        (lambda: VisualGridworld(cell=0), r"cell = 0"),
        (lambda: VisualGridworld(max_steps=0), r"max_steps = 0"),
        (lambda: VisualGridworld(max_steps=1.5), r"max_steps = 1.5"),
        (lambda: VisualGridworld(slip=1.0), r"slip = 1.0"),
        (lambda: VisualGridworld(slip=-0.1), r"slip = -0.1"),
        (lambda: VisualGridworld(goal_marker=1.0), r"goal_marker = 1.0"),
        (lambda: VisualGridworld(size=3, walls=[(2, 0)]), r"walls entry \(2, 0\)"),
        (lambda: VisualGridworld(size=3, walls=[(0, 1), (1, 2)]), r"walls = .* cut"),
        (lambda: VisualGridworld(size=3, walls=[(3, 0)]), r"walls entry \(3, 0\)"),
        (lambda: PointMaze(maze="zigzag"), r"maze = 'zigzag'"),
        (lambda: PointMaze(step_size=0.0), r"step_size = 0.0"),
        (lambda: PointMaze(step_size=0.7), r"step_size = 0.7"),
        (lambda: PointMaze(goal_radius=-1), r"goal_radius = -1"),
        (lambda: PointMaze(max_steps=0), r"max_steps = 0"),
        (lambda: OneHot(RiverSwim(), max_steps=-2), r"max_steps = -2"),
        (lambda: make_env("pong"), r"name = 'pong'"),
        (lambda: make_env("riverswim", max_steps=0), r"max_steps = 0"),
        (lambda: make_env("visual-gridworld", size=0), r"size = 0"),
        (lambda: coverage_cells([0.5, 1.5]), r"positions\[1\] = 1.5"),
    ],
)
def test_bad_arguments_raise_value_error_naming_them(build, match):
    with pytest.raises(ValueError, match=match):
        build()


def test_wrong_kinds_raise_type_error():
    with pytest.raises(TypeError, match="size"):
        VisualGridworld(size="8")
    with pytest.raises(TypeError, match="env must be a tabular"):
        OneHot(VisualGridworld())


@pytest.mark.parametrize("name", list(CHECKED))
def test_bad_actions_raise(name):
    env = CHECKED[name]()
    env.reset(seed=0)
    for bad in (-1, env.action_space.n, 1.5, True):
        with pytest.raises(ValueError, match="action"):
            env.step(bad)
    env.step(np.int64(0))
    env.step(np.array(0))


def test_bad_reset_options_raise():
    with pytest.raises(ValueError, match="state = 3 is the goal"):
        VisualGridworld(size=4).reset(options={"state": 3})
    with pytest.raises(ValueError, match="state = 16"):
        VisualGridworld(size=4).reset(options={"state": 16})
    with pytest.raises(ValueError, match="on a wall"):
        PointMaze().reset(options={"position": (0.52, 0.5)})
    with pytest.raises(ValueError, match=r"position\[0\] = 1.2"):
        PointMaze().reset(options={"position": (1.2, 0.5)})
