"""Bad and extreme inputs of the certified solvers and the sweep runner (issue 18, parts 4, 5, 7).

Each case asserts the exact refusal (the exception class and the option named in the message)
or the correct result. The unreachable-tolerance cases check the policy of
:mod:`tabular.iteration` ("Unreachable tolerances"): a ``tol`` that float64 cannot reach is
refused as soon as the iterates stall at rounding level, with the achievable tolerance, and a
tolerance that is reached is never refused."""

from __future__ import annotations

import re

import numpy as np
import pytest

import tabular
from tabular import backups, iteration, optimistic
from tabular.explore import run, sweep
from tabular.iteration import FIRST_CHUNK, STALL_ITERATIONS, UnreachableTolerance
from tabular.sweep import run_sweep


def _random_mdp(S=5, A=2, gamma=0.9, seed=0):
    rng = np.random.default_rng(seed)
    return tabular.MDP(rng.dirichlet(np.ones(S), size=(S, A)), rng.random((S, A)), gamma)


def _chain(length, gamma):
    """A deterministic chain to an absorbing goal: reward -1 per step, 0 at the goal, so
    ``||V*|| = length`` however close ``gamma`` is to 1 (``max|R| / (1 - gamma)`` is 1e6)."""
    S = length + 1
    P = np.zeros((S, 1, S))
    R = np.zeros((S, 1))
    for s in range(length):
        P[s, 0, s + 1] = 1.0
        R[s, 0] = -1.0
    P[length, 0, length] = 1.0
    return tabular.MDP(P, R, gamma)


M = _random_mdp()
NEAR_ONE = _random_mdp(gamma=0.999999)
METHODS = tabular.certified.METHODS


# --------------------------------------------------------------------------------------------
# tabular.solve: bad arguments
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kw, exc, needle",
    [
        (dict(tol=0.0), ValueError, "tol = 0.0"),
        (dict(tol=-1e-8), ValueError, "tol = -1e-08"),
        (dict(tol=float("nan")), ValueError, "tol"),
        (dict(tol=float("inf")), ValueError, "tol"),
        (dict(tol=-float("inf")), ValueError, "tol"),
        (dict(tol="1e-8"), TypeError, "tol"),
        (dict(tol=True), TypeError, "tol"),
        (dict(tol=None), TypeError, "tol"),
        (dict(tol=1e-8 + 0j), TypeError, "tol"),
        (dict(tol=[1e-8, 1e-9]), ValueError, "tol must be a scalar"),
        (dict(tol=np.array([1e-8])), ValueError, "tol must be a scalar"),
        (dict(method="fast"), ValueError, "method must be one of"),
        (dict(method=""), ValueError, "method must be one of"),
        (dict(method="VI"), ValueError, "'VI'"),
        (dict(method=None), TypeError, "method must be a string"),
        (dict(method=1), TypeError, "method must be a string"),
        (dict(method=["vi"]), TypeError, "method must be a string"),
        (dict(max_iter=0), ValueError, "max_iter = 0"),
        (dict(max_iter=-5), ValueError, "max_iter = -5"),
        (dict(max_iter=1.5), ValueError, "max_iter = 1.5"),
        (dict(max_iter="10"), TypeError, "max_iter"),
        (dict(max_iter=True), TypeError, "max_iter"),
        (dict(max_iter=None), TypeError, "max_iter"),
        (dict(max_iter=float("nan")), ValueError, "max_iter"),
        (dict(max_iter=float("inf")), ValueError, "max_iter"),
        (dict(v0=np.zeros(4)), ValueError, "v0"),
        (dict(v0=np.zeros((5, 1))), ValueError, "v0"),
        (dict(v0=[0.0, 0.0, np.nan, 0.0, 0.0]), ValueError, "v0"),
        (dict(v0=[0.0, np.inf, 0.0, 0.0, 0.0]), ValueError, "v0"),
        (dict(v0="zeros"), TypeError, "v0"),
        (dict(v0=[]), ValueError, "v0"),
    ],
)  # fmt: skip
def test_solve_refuses_bad_arguments_by_name(kw, exc, needle):
    with pytest.raises(exc, match=needle.replace("[", r"\[").replace("(", r"\(")):
        tabular.solve(M, **kw)


@pytest.mark.parametrize("mdp", [None, {"P": 1}, (M.P, M.R, M.gamma), M.P])
def test_solve_refuses_a_model_that_is_not_an_mdp(mdp):
    with pytest.raises(TypeError, match="mdp"):
        tabular.solve(mdp)


@pytest.mark.parametrize("method", ["auto", "vi-bounds", "mpi", "pi"])
def test_bracket_methods_refuse_gamma_within_prob_atol_of_one(method):
    m = _random_mdp(gamma=1.0 - 1e-10)
    with pytest.raises(ValueError, match=r"mdp.gamma = .* too close to 1"):
        tabular.solve(m, method=method)


# --------------------------------------------------------------------------------------------
# Unreachable tolerances: refused early, with the achievable value
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["auto", "vi-bounds", "pi"])
def test_unreachable_default_tolerance_near_gamma_one_is_refused_within_a_second(method):
    """The issue's case: gamma = 0.999999, default tol = 1e-8, ||V*|| = 5.8e5 (resolution
    1.3e-4). It used to run 100,000 backups (25-42 s) before failing."""
    with pytest.raises(UnreachableTolerance) as info:
        tabular.solve(NEAR_ONE, method=method)
    e = info.value
    msg = str(e)
    # counted, not timed: it stops within the first chunks of iterations, never at max_iter
    k = int(re.search(r"after (\d+) ", msg).group(1))
    assert k <= STALL_ITERATIONS + 2 * FIRST_CHUNK, msg
    assert isinstance(e, ValueError) and isinstance(e, RuntimeError)
    assert f"solve(method={method!r})" in msg and "tol = 1e-08 is unreachable" in msg
    assert f"achievable tol about {e.achievable:.3g}" in msg
    assert e.tol == 1e-8 and 1e-5 < e.achievable < 1e-3 and 1e-5 < e.resolution < 1e-3
    assert len(msg) < 220


def test_the_achievable_tolerance_of_the_message_is_met():
    """vi-bounds' iterates do not depend on tol: rerun with the achievable value succeeds."""
    with pytest.raises(UnreachableTolerance) as info:
        tabular.solve(NEAR_ONE, method="vi-bounds")
    res = tabular.solve(NEAR_ONE, method="vi-bounds", tol=info.value.achievable)
    assert res.error_bound <= info.value.achievable


def test_mpi_still_returns_an_exact_float_fixed_point_near_gamma_one():
    """Reached within the stall window, an exact fixed point is returned as before."""
    res = tabular.solve(NEAR_ONE, method="mpi")
    assert res.residual == 0.0 and res.error_bound == 0.0


def _goal(S, gamma):
    """A stochastic goal-reaching model: reward -1 until the absorbing goal ``S - 1``."""
    P = np.zeros((S, 2, S))
    R = -np.ones((S, 2))
    for s in range(S - 1):
        P[s, 0, s + 1], P[s, 0, s] = 0.9, 0.1
        P[s, 1, min(s + 2, S - 1)], P[s, 1, 0] = 0.5, 0.5
    P[S - 1, :, S - 1] = 1.0
    R[S - 1] = 0.0
    return tabular.MDP(P, R, gamma)


@pytest.mark.parametrize("use_numba", [True, False])
def test_a_cycling_certified_loop_stops_at_once_instead_of_at_max_iter(use_numba):
    """The optimistic (MBIE) backup at tol = 1e-14 on a goal model: its iterates enter a
    2-cycle at rounding level, bound 1.6e-14. Stopped there (the compiled loop looks after its
    first chunk of 256), not after 100,000 iterations; the achievable value is met."""
    m = _goal(12, 0.9)
    S, A = 12, 2
    b = iteration.Backup("mbie", np.ascontiguousarray(m.P.reshape(S * A, S)), m.R.reshape(-1),
                         m.gamma, S, A, half=np.full(S * A, 0.05))  # fmt: skip
    with pytest.raises(UnreachableTolerance, match=r"^t: tol = 1e-14 is unreachable in float64 "
                       r"here: after \d+ iterations the iterates cycle at rounding level "
                       r"\(period 2\); achievable tol about 1.6e-14") as info:  # fmt: skip
        iteration.iterate(b, np.zeros(S), 1e-14, 100_000, "t", use_numba=use_numba)
    n = int(str(info.value).split("after ")[1].split()[0])
    assert n == (259 if use_numba else 51)
    out = iteration.iterate(b, np.zeros(S), info.value.achievable, 100_000, "t",
                            use_numba=use_numba)  # fmt: skip
    assert out[2] == 48 and out[4] <= info.value.achievable


def test_optimistic_value_iteration_names_itself_in_the_refusal():
    with pytest.raises(UnreachableTolerance, match=r"^optimistic_value_iteration\(method='mbie'"
                       r"\): tol = 1e-14 is unreachable"):  # fmt: skip
        backups.optimistic_value_iteration(_goal(12, 0.9), method="mbie", eps_t=0.1, tol=1e-14)


@pytest.mark.parametrize("gamma", [0.9, 0.99, 0.999])
def test_value_iteration_far_below_the_resolution_still_reaches_its_float_fixed_point(gamma):
    """Value iteration's float map is monotone, so it ends at an exact float fixed point:
    tol = 1e-300 is met (bound 0), never refused."""
    res = tabular.value_iteration(_random_mdp(S=6, gamma=gamma, seed=3), tol=1e-300)
    assert res.error_bound == 0.0 and res.residual == 0.0


def test_option_value_iteration_far_below_the_resolution_still_converges():
    m = _random_mdp(S=6, gamma=0.99, seed=3)
    om = tabular.OptionModel(m.gamma * m.P, m.R, m.gamma)
    assert tabular.option_value_iteration(om, tol=1e-300).error_bound == 0.0


def test_max_iter_message_says_raise_tol_when_tol_is_below_the_resolution():
    with pytest.raises(RuntimeError, match=r"max_iter = 100000 .*tol is below it: raise tol"):
        tabular.value_iteration(NEAR_ONE, tol=1e-8)
    with pytest.raises(RuntimeError, match=r"max_iter = 2 .*raise max_iter or tol"):
        tabular.value_iteration(M, tol=1e-8, max_iter=2)


# --------------------------------------------------------------------------------------------
# Reachable tolerances are never refused
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("tol", [1e-11, 1e-12])
def test_small_tolerances_on_small_models_are_still_met(method, tol):
    res = tabular.solve(M, tol=tol, method=method)
    assert res.error_bound <= tol
    ref = tabular.evaluate(M, res.policy)
    np.testing.assert_allclose(res.v, ref, atol=1e-9)


@pytest.mark.parametrize("method", ["vi", "pi", "auto"])
def test_goal_reaching_chain_near_gamma_one_is_solved_exactly(method):
    """||V*|| = 60 while max|R| / (1 - gamma) = 1e6: an a priori refusal would be wrong.
    tol = 1e-12 is below eps ||V*|| / (1 - gamma) = 1.3e-8, and still met: value iteration
    reaches the exact fixed point after 60 backups, policy iteration at once."""
    m = _chain(60, 0.999999)
    res = tabular.solve(m, tol=1e-12, method=method)
    assert res.error_bound == 0.0
    np.testing.assert_allclose(res.v[0], -sum(0.999999**k for k in range(60)), rtol=1e-12)


@pytest.mark.parametrize("method", ["auto", "vi", "mpi", "pi"])
def test_the_default_tolerance_on_the_goal_chain_near_gamma_one_is_met(method):
    m = _chain(60, 0.999999)
    assert tabular.solve(m, method=method).error_bound <= 1e-8


def test_a_late_lucky_state_at_rounding_level_is_still_returned():
    """vi-bounds on the chain sits at rounding level from backup 121 (bound 1.07e-8, above the
    default tol) and meets tol = 1e-8 at backup 193, 72 backups later: the backstop
    (STALL_ITERATIONS) must not cut that, and did not cycle before."""
    res = tabular.solve(_chain(60, 0.999999), method="vi-bounds")
    assert res.iterations == 193 and res.error_bound <= 1e-8


@pytest.mark.parametrize("kind", ["linear", "vmi", "mbie", "fixed-clip"])
def test_chunked_compiled_loop_equals_one_uninterrupted_kernel_call(kind):
    """iterate() runs the compiled loop in chunks (FIRST_CHUNK, doubling); the result is bit
    for bit that of one call over all the iterations."""
    K = optimistic._load_kernels()
    if K is None:
        pytest.skip("numba is not available")
    m = _random_mdp(S=7, A=3, gamma=0.999, seed=11)
    S, A, N = 7, 3, 21
    P, r = np.ascontiguousarray(m.P.reshape(N, S)), m.R.reshape(N)
    kw: dict = {}
    if kind == "vmi":
        kw = dict(w=np.full(N, 1e-4), v_extra=1000.0)
    elif kind == "mbie":
        kw = dict(half=np.full(N, 0.05))
    elif kind == "fixed-clip":
        fixed = np.zeros(N, np.bool_)
        fixed[[0, 5]] = True
        kw = dict(fixed=fixed, fixed_value=300.0, clip=999.0)
    b = iteration.Backup("mbie" if kind == "mbie" else "linear", P, r, m.gamma, S, A, **kw)
    v, q, k, res, bound = iteration.iterate(b, np.zeros(S), 1e-9, 100_000, "t")
    assert k > 3 * iteration.FIRST_CHUNK  # several chunks ran
    w = np.zeros(N) if b.w is None else b.w
    half = np.zeros(N) if b.half is None else b.half
    fx = np.zeros(N, np.bool_) if b.fixed is None else b.fixed
    ref = K.fixed_point(K.MBIE if kind == "mbie" else K.LINEAR, P, r, m.gamma, w, half,
                        0.0 if b.v_extra is None else b.v_extra, b.v_extra is not None, fx,
                        float(b.fixed_value), b.clip is not None,
                        0.0 if b.clip is None else b.clip, np.zeros(S), 1e-9, 100_000, S, A)
    assert ref[5] == K.CONVERGED
    assert v.tobytes() == ref[0].tobytes() and q.tobytes() == ref[1].reshape(S, A).tobytes()
    assert (k, res, bound) == (ref[2], ref[3], ref[4])


ULP = float(np.spacing(1e3))


def test_watch_never_stops_a_loop_whose_bound_is_still_falling():
    watch = iteration.ResolutionWatch(1e-20, 0.9, 3, "t")
    for k in range(1, 3000):  # at rounding level, distinct iterates, each bound a new best
        watch.see(k, np.full(3, 1e3 + k * ULP), 1e-14, 1.0 / k)
    assert watch.stalled == 0


def test_watch_never_stops_a_loop_moving_by_more_than_rounding():
    watch = iteration.ResolutionWatch(1e-20, 0.9, 3, "t")
    v = np.full(3, 1e3)
    for k in range(1, 500):  # a chain propagating value: the bound does not fall
        watch.see(k, v, 1.0, 10.0)
    assert watch.stalled == 0


def test_watch_stops_after_exactly_stall_iterations_without_progress():
    watch = iteration.ResolutionWatch(1e-20, 0.9, 3, "loop", "backups")
    W = iteration.STALL_ITERATIONS
    watch.see(1, np.full(3, 1e3), 1e-13, 1e-12)
    for k in range(2, W + 1):  # distinct iterates (no cycle), no better bound
        watch.see(k, np.full(3, 1e3 + k * ULP), 1e-13, 1e-12)
    with pytest.raises(UnreachableTolerance, match=rf"after {W + 1} backups the iterates sit at "
                       rf"rounding level, {W} backups without a better bound; achievable tol "
                       r"about 1e-12"):  # fmt: skip
        watch.see(W + 1, np.full(3, 1e3 - ULP), 1e-13, 1e-12)


def test_watch_stops_at_the_first_repeated_iterate_at_rounding_level():
    """A repeated iterate proves a cycle (the loop is deterministic in v): stopped at once."""
    watch = iteration.ResolutionWatch(1e-20, 0.9, 3, "loop", "backups")
    a, b = np.full(3, 1e3), np.full(3, 1e3 + ULP)
    watch.see(1, a, 1e-13, 1e-12)
    watch.see(2, b, 1e-13, 2e-12)
    with pytest.raises(UnreachableTolerance, match=r"after 3 backups the iterates cycle at "
                       r"rounding level \(period 2\)"):  # fmt: skip
        watch.see(3, a.copy(), 1e-13, 1e-12)


def test_a_repeated_iterate_away_from_rounding_level_is_no_cycle():
    watch = iteration.ResolutionWatch(1e-20, 0.9, 3, "loop")
    v = np.full(3, 1e3)
    for k in range(1, 10):
        watch.see(k, v, 1.0, 1.0)  # moving by more than rounding: not recorded
    assert watch.seen == {}


# --------------------------------------------------------------------------------------------
# The sweep runner (tabular.sweep.run_sweep)
# --------------------------------------------------------------------------------------------


def _echo(config):
    return {"config": config}


TASKS = [("a", {"x": 1})]


@pytest.mark.parametrize(
    "kw, exc, needle",
    [
        (dict(fn=None), TypeError, "fn must be callable"),
        (dict(fn="echo"), TypeError, "fn must be callable"),
        (dict(tasks="abc"), TypeError, "tasks must be a list"),
        (dict(tasks={"a": {}}), TypeError, "tasks must be a list"),
        (dict(tasks=None), TypeError, "tasks must be a list"),
        (dict(tasks=5), TypeError, "tasks must be a list"),
        (dict(tasks=[("a", {}, 1)]), ValueError, r"tasks\[0\] must be a \(name, config\) pair"),
        (dict(tasks=[(1, {})]), ValueError, r"tasks\[0\] name = 1"),
        (dict(tasks=[(".hidden", {})]), ValueError, r"tasks\[0\] name = '.hidden'"),
        (dict(tasks=[("a", "cfg")]), ValueError, r"tasks\[0\] config must be a dict"),
        (dict(jobs=-2), ValueError, "jobs = -2"),
        (dict(jobs=0), ValueError, "jobs = 0"),
        (dict(jobs=True), ValueError, "jobs = True"),
        (dict(jobs=2.0), ValueError, "jobs = 2.0"),
        (dict(jobs="2"), ValueError, "jobs = '2'"),
        (dict(jobs=10**6), ValueError, "jobs = 1000000 must be a positive integer up to 1024"),
        (dict(backend="LOKY"), ValueError, "backend = 'LOKY'"),
        (dict(backend=None), ValueError, "backend = None"),
        (dict(backend=["loky"]), ValueError, r"backend = \['loky'\] is not one of"),
        (dict(backend="dask", scheduler=""), ValueError, "scheduler = ''"),
        (dict(backend="dask", scheduler=8786), ValueError, "scheduler = 8786"),
        (dict(progress="yes"), TypeError, "progress must be callable"),
        (dict(config_key=""), ValueError, "config_key = ''"),
        (dict(config_key=1), ValueError, "config_key = 1"),
        (dict(out=5), TypeError, "out must be a path"),
        (dict(out=""), ValueError, "out must be a non-empty path"),
        (dict(scheduler="tcp://x:1"), ValueError, "scheduler and client need backend='dask'"),
    ],
)  # fmt: skip
def test_run_sweep_refuses_bad_arguments_by_name(kw, exc, needle, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    args = {"fn": _echo, "tasks": TASKS, **kw}
    with pytest.raises(exc, match=needle):
        run_sweep(args.pop("fn"), args.pop("tasks"), **args)
    assert list(tmp_path.iterdir()) == []  # nothing was written


def test_run_sweep_of_no_tasks_runs_nothing():
    out = run_sweep(_echo, [])
    assert (out.records, out.ran, out.loaded) == ([], 0, 0)


def test_run_sweep_accepts_every_core_and_a_tuple_of_tasks(tmp_path):
    out = run_sweep(_echo, (("a", {"x": 1}), ("b", {"x": 2})), out=tmp_path, jobs=-1)
    assert [r["config"]["x"] for r in out.records] == [1, 2]


# --------------------------------------------------------------------------------------------
# The exploration sweep and run (tabular.explore)
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kw, exc, needle",
    [
        (dict(agents="mbie"), TypeError, "agents must be a list of agent names, got 'mbie'"),
        (dict(agents=None), TypeError, "agents must be a list"),
        (dict(agents=[]), ValueError, "agents must name at least one agent"),
        (dict(agents=["mbie", 3]), TypeError, "agent must be a string"),
        (dict(agents=["MBIE"]), ValueError, "agent = 'MBIE'"),
        (dict(seeds=0), ValueError, "seeds = 0"),
        (dict(seeds=-1), ValueError, "seeds = -1"),
        (dict(seeds=True), TypeError, "seeds must be a number of seeds"),
        (dict(seeds="3"), TypeError, "seeds must be a number of seeds"),
        (dict(seeds=None), TypeError, "seeds must be a number of seeds"),
        (dict(seeds=[]), ValueError, "seeds must contain at least one seed"),
        (dict(seeds=[0, 0]), ValueError, "seeds has duplicates"),
        (dict(seeds=[-1]), ValueError, r"seeds\[0\] = -1"),
        (dict(seeds=[1.5]), TypeError, r"seeds\[0\] must be an integer"),
        (dict(seeds=2**70), ValueError, "seeds = 1180591620717411303424 is outside"),
        (dict(steps=0), ValueError, "steps = 0"),
        (dict(steps=10**12), ValueError, r"steps = 1000000000000 is outside \[1, 1000000000\]"),
        (dict(steps="10"), TypeError, "steps must be an integer"),
        (dict(steps=float("nan")), TypeError, "steps must be an integer"),
        (dict(steps=True), TypeError, "steps must be an integer"),
        (dict(n_jobs=True), ValueError, "n_jobs = True"),
        (dict(n_jobs=0), ValueError, "n_jobs = 0"),
        (dict(n_jobs=-2), ValueError, "n_jobs = -2"),
        (dict(n_jobs=10**6), ValueError, "n_jobs = 1000000"),
        (dict(n_jobs="2"), ValueError, "n_jobs = '2'"),
        (dict(progress="no"), TypeError, "progress must be a bool"),
        (dict(progress=0), TypeError, "progress must be a bool"),
        (dict(env_params="n=3"), TypeError, "env_params must be a dict"),
        (dict(env_params=[("n", 3)]), TypeError, "env_params must be a dict"),
        (dict(agent_params={"mbie": "scale=1"}), TypeError,
         r"agent_params\['mbie'\] must be a dict"),
        (dict(agent_params=["mbie"]), TypeError, "agent_params must be a dict"),
        (dict(agent_params={"qlearning": {}}), ValueError, "agent_params names agents not in"),
        (dict(agent_params={"mbie": {"scale": float("nan")}}), ValueError,
         r"agent_params\['scale'\] = nan"),
        (dict(agent_params={"mbie": {"scale": -1.0}}), ValueError, "scale"),
        (dict(agent_params={"mbie": {"bogus": 1}}), TypeError, "bogus"),
        (dict(replan=True), TypeError, "replan must be an integer"),
        (dict(replan=0), ValueError, "replan = 0"),
        (dict(replan=-1), ValueError, "replan = -1"),
        (dict(replan="weekly"), ValueError, "replan = 'weekly'"),
        (dict(backend="spark"), ValueError, "backend = 'spark'"),
        (dict(epsilon=float("nan")), ValueError, "epsilon = nan must be finite"),
        (dict(epsilon=float("inf")), ValueError, "epsilon = inf must be finite"),
        (dict(epsilon=-1.0), ValueError, r"epsilon = -1.0 is outside \[0, inf\)"),
        (dict(epsilon="0.1"), TypeError, "epsilon must be a real number"),
        (dict(epsilon=[0.1]), TypeError, "epsilon must be a real number"),
        (dict(env_name="RiverSwim"), ValueError, "env = 'RiverSwim'"),
        (dict(env_name=5), TypeError, "env must be a string"),
    ],
)  # fmt: skip
def test_explore_sweep_refuses_bad_options_before_any_run(kw, exc, needle, tmp_path):
    args = dict(env_name="riverswim", agents=["mbie"], seeds=1, steps=10, out=tmp_path / "o",
                progress=False)  # fmt: skip
    args.update(kw)
    with pytest.raises(exc, match=needle):
        sweep(args.pop("env_name"), args.pop("agents"), args.pop("seeds"), args.pop("steps"),
              **args)  # fmt: skip
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize(
    "kw, exc, needle",
    [
        (dict(steps=0), ValueError, "steps = 0"),
        (dict(steps=2.5), TypeError, "steps must be an integer"),
        (dict(steps=10**10), ValueError, "steps = 10000000000 is outside"),
        (dict(seed=-1), ValueError, "seed = -1"),
        (dict(seed="0"), TypeError, "seed must be an integer"),
        (dict(seed=2**64), ValueError, "seed = 18446744073709551616 is outside"),
        (dict(epsilon=float("nan")), ValueError, "epsilon = nan"),
        (dict(epsilon=True), TypeError, "epsilon must be a real number"),
        (dict(env_params="n=3"), TypeError, "env_params must be a dict"),
        (dict(env_params={1: 2}), TypeError, "env_params keys must be identifiers"),
        (dict(scale=float("inf")), ValueError, r"agent_params\['scale'\] = inf"),
    ],
)  # fmt: skip
def test_explore_run_refuses_bad_options_by_name(kw, exc, needle):
    args = dict(steps=10, seed=0)
    args.update(kw)
    with pytest.raises(exc, match=needle):
        run("riverswim", "mbie", args.pop("steps"), args.pop("seed"), **args)


def test_explore_run_accepts_integral_floats_and_numpy_integers_as_before():
    a = run("riverswim", "qlearning", 20.0, np.int64(3), epsilon=0)
    b = run("riverswim", "qlearning", 20, 3, epsilon=0.0)
    assert a.to_dict() == b.to_dict()
