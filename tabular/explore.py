r"""The online exploration loop, a single-run entry point and a resumable parallel sweep.

* :func:`run_online` is the one loop every agent shares: at step ``t`` in state ``s_t`` the
  agent picks ``a_t = agent.act(s_t)``, its policy :math:`\pi_t` = ``agent.policy()`` is
  recorded, the environment returns ``(s_{t+1}, r_t)`` and the agent ``observe``\ s it.
* :func:`run` builds an environment and an agent by name, runs ``steps`` steps from a seed and
  returns a :class:`RunRecord` with the exact metrics of :mod:`tabular.metrics`.
* :func:`sweep` runs agents x seeds in parallel (joblib), writing one JSON file per
  ``(agent, seed)`` atomically (temporary file + ``os.replace``), so an interrupted sweep
  resumes: finished files whose configuration matches are loaded, not re-run; a file whose
  configuration differs is an error (use another output directory).
* :func:`summarize`, :func:`learning_curves` and :func:`plot_learning_curves` turn records into
  the table and the figure; only ``simlemma explore`` writes the CSV, JSON and PNG files.

Seeding: ``numpy.random.SeedSequence(seed).spawn(2)`` gives the environment's seed (passed to
``env.reset(seed=...)``) and the agent's, so a run is a deterministic function of
``(env, agent, steps, seed, parameters)``.
"""

from __future__ import annotations

import csv
import io
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ._options import (
    MAX_INT,
    check_flag,
    check_int,
    check_json,
    check_kwargs,
    check_name,
    check_number,
    show,
)
from .agents import AGENTS, Agent, make_agent
from .envs import ENVIRONMENTS, TabularEnv, make_env
from .iteration import warm_up
from .metrics import PolicyValueCache, optimal_values, oracle_expected_rewards, trajectory_metrics
from .sweep import BACKENDS, MAX_JOBS, run_sweep

__all__ = [
    "Trajectory",
    "RunRecord",
    "SweepResult",
    "DEFAULT_AGENT_PARAMS",
    "run_online",
    "run",
    "sweep",
    "summarize",
    "learning_curves",
    "plot_learning_curves",
    "summary_csv",
    "runs_csv",
]

#: Version of the record layout; part of every configuration, so records written by an
#: incompatible version are never silently reused.
RECORD_VERSION = 1

#: Agent parameters used by :func:`run` and :func:`sweep` unless overridden, per environment.
#: RiverSwim and SixArms values were picked by a coarse grid (5 seeds, 5000 steps, seeds
#: 1000-1004, disjoint from the reported ones): MBIE/VMI ``scale`` in {0.01, 0.03, 0.1, 0.3, 1},
#: MBIE-EB ``beta / r_max`` in {0.01, 0.03, 0.1, 0.3, 1}, R-max ``m`` in {3, 5, 10, 20}; see
#: ``EXPLORE_SECTION.md``. UCRL2 and Q-learning use their textbook defaults everywhere.
DEFAULT_AGENT_PARAMS: dict[str, dict[str, dict[str, Any]]] = {
    "riverswim": {
        "mbie": {"scale": 0.01},
        "mbie-eb": {"beta": 300.0},
        "vmi": {"scale": 0.01},
        "rmax": {"m": 10},
    },
    "sixarms": {
        "mbie": {"scale": 0.03},
        "mbie-eb": {"beta": 6000.0},
        "vmi": {"scale": 0.03},
        "rmax": {"m": 5},
    },
}

#: Agents whose planning schedule ``replan`` applies.
REPLANNING_AGENTS = ("mbie", "mbie-eb", "vmi", "rmax")

#: The longest run :func:`run` and :func:`sweep` accept (a trajectory of this many steps
#: already takes hours and gigabytes).
MAX_STEPS = 10**9


@dataclass(frozen=True, eq=False)
class Trajectory:
    """What one online run saw: ``states[t]``, ``actions[t]``, ``rewards[t]`` and
    ``policies[policy_index[t]]``, the agent's policy at step ``t``."""

    states: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    policies: np.ndarray
    policy_index: np.ndarray


def run_online(env: TabularEnv, agent: Agent, steps: int, *, seed: int | None = None) -> Trajectory:
    """Run ``agent`` on ``env`` for ``steps`` steps of one continuing trajectory.

    ``env.reset(seed=seed)`` draws the first state; the loop is described in the module
    docstring. A new policy is stored only when it differs from the previous one.
    """
    steps = check_int(steps, "steps", 1, MAX_STEPS, floats=True)
    states = np.empty(steps, dtype=np.int64)
    actions = np.empty(steps, dtype=np.int64)
    rewards = np.empty(steps)
    index = np.empty(steps, dtype=np.int64)
    policies: list[np.ndarray] = []
    s, _ = env.reset(seed=seed)
    for t in range(steps):
        a = agent.act(s)
        pi = agent.policy()
        if not policies or not np.array_equal(pi, policies[-1]):
            policies.append(pi)
        s_next, r, _, _, _ = env.step(a)
        agent.observe(s, a, r, s_next)
        states[t], actions[t], rewards[t], index[t] = s, a, r, len(policies) - 1
        s = s_next
    return Trajectory(states, actions, rewards, np.stack(policies), index)


def _jsonable(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in sorted(x.items())}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, np.generic):
        return x.item()
    return x


@dataclass(frozen=True, eq=False)
class RunRecord:
    """Result of one ``(env, agent, seed)`` run.

    Attributes
    ----------
    config : dict
        Everything the result depends on (env, env_params, agent, agent_params, steps, seed,
        epsilon, record version); two runs with equal ``config`` give equal results.
    cumulative_reward, sample_complexity, regret : float, int, float
        See :mod:`tabular.metrics`.
    oracle_reward : float
        Expected cumulative reward of the optimal policy over the same steps.
    curve_steps : list of int
        Checkpoints ``t`` (number of steps taken).
    curve_reward, curve_sample_complexity, curve_regret : list
        The three metrics accumulated over the first ``t`` steps, at each checkpoint.
    curve_oracle : list of float
        The oracle's expected cumulative reward at each checkpoint.
    stats : dict
        Agent counters (plans, backups, episodes, ...).
    elapsed : float
        Wall-clock seconds of the run, in memory only: never written into the record (its
        JSON, :meth:`to_dict`, leaves it out, so identical runs give identical files); a sweep
        returns it apart (:attr:`SweepResult.timings`).
    """

    config: dict[str, Any]
    cumulative_reward: float
    sample_complexity: int
    regret: float
    oracle_reward: float
    curve_steps: list[int]
    curve_reward: list[float]
    curve_sample_complexity: list[int]
    curve_regret: list[float]
    curve_oracle: list[float]
    stats: dict[str, Any] = field(default_factory=dict)
    elapsed: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """The record as JSON-ready data, without the wall-clock ``elapsed``."""
        return _jsonable({k: getattr(self, k) for k in self.__dataclass_fields__
                          if k != "elapsed"})  # fmt: skip

    @classmethod
    def from_dict(cls, d: dict[str, Any], elapsed: float = 0.0) -> RunRecord:
        fields = [k for k in cls.__dataclass_fields__ if k != "elapsed"]
        missing = [k for k in fields if k not in d]
        if missing:
            raise ValueError(f"run record lacks fields {missing}")
        return cls(**{k: d[k] for k in fields}, elapsed=float(elapsed))

    def result(self) -> dict[str, Any]:
        """The record without ``elapsed``: what must be identical across reruns."""
        return self.to_dict()


def _check_names(env_name: str, agent_names: list[str]) -> None:
    check_name(env_name, "env", sorted(ENVIRONMENTS))
    for a in agent_names:
        check_name(a, "agent", sorted(AGENTS))


def _resolve(
    env_name: str,
    agent_name: str,
    steps: int,
    seed: int,
    epsilon: float | None,
    env_params: dict[str, Any] | None,
    agent_params: dict[str, Any],
) -> tuple[dict[str, Any], TabularEnv]:
    _check_names(env_name, [agent_name])
    steps = check_int(steps, "steps", 1, MAX_STEPS, floats=True)
    seed = check_int(seed, "seed", 0, MAX_INT, floats=True)
    env_params = check_kwargs(env_params, "env_params")
    check_json(_jsonable(env_params), "env_params")
    check_kwargs(agent_params, "agent_params")
    check_json(_jsonable(agent_params), "agent_params")
    if epsilon is not None:
        epsilon = check_number(epsilon, "epsilon", 0.0)
    env = make_env(env_name, **env_params)
    params = dict(DEFAULT_AGENT_PARAMS.get(env_name, {}).get(agent_name, {}))
    params.update(agent_params)
    if epsilon is None:
        v_star, _ = optimal_values(env.model)
        epsilon = 0.1 * float(np.max(v_star))
    epsilon = check_number(epsilon, "epsilon", 0.0)
    config = _jsonable(
        {
            "env": env_name,
            "env_params": dict(env_params or {}),
            "agent": agent_name,
            "agent_params": params,
            "steps": steps,
            "seed": seed,
            "epsilon": epsilon,
            "version": RECORD_VERSION,
        }
    )
    return config, env


def _checkpoints(steps: int, points: int = 100) -> np.ndarray:
    every = max(1, steps // points)
    cps = np.arange(every, steps + 1, every)
    return cps if cps[-1] == steps else np.append(cps, steps)


def _run_config(config: dict[str, Any], env: TabularEnv) -> RunRecord:
    warm_up()  # numba's one-off cache loading is not part of any run's time
    t0 = time.perf_counter()
    env_ss, agent_ss = np.random.SeedSequence(config["seed"]).spawn(2)
    agent = make_agent(
        config["agent"],
        env.n_states,
        env.n_actions,
        env.model.gamma,
        env.r_max,
        seed=agent_ss,
        **config["agent_params"],
    )
    steps = config["steps"]
    traj = run_online(env, agent, steps, seed=int(env_ss.generate_state(1)[0]))
    cache = PolicyValueCache(env.model)
    m = trajectory_metrics(
        env.model,
        traj.states,
        traj.policies,
        traj.policy_index,
        traj.rewards,
        config["epsilon"],
        cache=cache,
    )
    oracle = np.cumsum(oracle_expected_rewards(env.model, env.start_dist, steps))
    cps = _checkpoints(steps)
    idx = cps - 1
    return RunRecord(
        config=config,
        cumulative_reward=m.cumulative_reward,
        sample_complexity=m.sample_complexity,
        regret=m.regret,
        oracle_reward=float(oracle[-1]),
        curve_steps=cps.tolist(),
        curve_reward=np.cumsum(traj.rewards)[idx].tolist(),
        curve_sample_complexity=np.cumsum(m.not_optimal)[idx].tolist(),
        curve_regret=np.cumsum(m.v_star - m.v_policy)[idx].tolist(),
        curve_oracle=oracle[idx].tolist(),
        stats={**agent.stats(), "policies": int(traj.policies.shape[0])},
        elapsed=time.perf_counter() - t0,
    )


def run(
    env_name: str,
    agent_name: str,
    steps: int,
    seed: int,
    *,
    epsilon: float | None = None,
    env_params: dict[str, Any] | None = None,
    **agent_params: Any,
) -> RunRecord:
    """Run one agent on one environment for ``steps`` steps from ``seed``.

    Parameters
    ----------
    env_name : str
        A key of :data:`tabular.envs.ENVIRONMENTS`.
    agent_name : str
        A key of :data:`tabular.agents.AGENTS`.
    steps : int
        ``>= 1``.
    seed : int
        ``>= 0``.
    epsilon : float, optional
        Accuracy of the PAC sample complexity, in value units (default ``0.1 * max_s V*(s)``),
        a finite real ``>= 0``.
    env_params : dict, optional
        Keyword arguments of the environment's constructor.
    **agent_params
        Keyword arguments of the agent's constructor, on top of
        :data:`DEFAULT_AGENT_PARAMS`.

    ``steps`` lies in ``[1, MAX_STEPS]`` and ``seed`` in ``[0, 2**62]`` (integers, or integral
    floats); ``env_params`` is a ``dict`` with identifier keys; parameters must be JSON data
    (the record stores them: finite numbers, strings, booleans, lists). ``TypeError`` for a
    wrong kind, ``ValueError`` for a value outside its domain, each naming the argument.
    """
    config, env = _resolve(env_name, agent_name, steps, seed, epsilon, env_params, agent_params)
    return _run_config(config, env)


def _record_path(out: Path, agent: str, seed: int) -> Path:
    return out / f"{agent}__seed{seed}.json"


def _sweep_task(config: dict[str, Any]) -> dict[str, Any]:
    """One run of a sweep, from its configuration alone (what :func:`tabular.sweep.run_sweep`
    sends to a worker)."""
    env = make_env(config["env"], **config["env_params"])
    rec = _run_config(config, env)
    return rec.to_dict(), {"elapsed": rec.elapsed}


@dataclass(frozen=True, eq=False)
class SweepResult:
    """Records of a sweep (ordered by agent, then seed), how many were run or loaded, and the
    wall-clock seconds of the runs computed now (``"<agent>__seed<k>"`` -> seconds)."""

    records: list[RunRecord]
    ran: int
    loaded: int
    timings: dict[str, float] = field(default_factory=dict)


def sweep(
    env_name: str,
    agents: list[str],
    seeds: int | list[int],
    steps: int,
    *,
    out: str | os.PathLike[str] | None = None,
    n_jobs: int = 1,
    epsilon: float | None = None,
    env_params: dict[str, Any] | None = None,
    agent_params: dict[str, dict[str, Any]] | None = None,
    replan: int | str | None = None,
    progress: bool = True,
    backend: str = "loky",
    scheduler: str | None = None,
    client: Any = None,
) -> SweepResult:
    """Run every agent with every seed, in parallel, resumably.

    Parameters
    ----------
    env_name : str
    agents : list of str
        Agent names (:data:`tabular.agents.AGENTS`), no duplicates.
    seeds : int or list of int
        ``n`` means seeds ``0 .. n - 1``.
    steps : int
        ``>= 1``.
    out : path, optional
        Directory for one JSON record per ``(agent, seed)``. Existing records whose
        configuration equals the requested one are loaded instead of re-run; one whose
        configuration differs raises ``ValueError``.
    n_jobs : int, optional
        joblib workers (``-1``: all cores).
    epsilon : float, optional
        See :func:`run`; resolved once for all runs.
    env_params : dict, optional
    agent_params : dict of dict, optional
        Per-agent keyword arguments, on top of :data:`DEFAULT_AGENT_PARAMS`.
    replan : int or "doubling", optional
        Planning schedule of MBIE, MBIE-EB, VMI and R-max (default: every step).
    progress : bool, optional
        Show a tqdm progress bar.
    backend, scheduler, client : optional
        Where the runs go (:func:`tabular.sweep.run_sweep`): ``"loky"`` (local processes,
        ``n_jobs`` of them) or ``"dask"`` (a ``dask.distributed`` cluster: an existing
        ``client``, or the scheduler at address ``scheduler``); the records are the same.

    Every option is checked before any run starts or any file is written (``TypeError`` for a
    wrong kind, ``ValueError`` for a value outside its domain, each naming the option):
    ``agents`` a non-empty list of distinct names (a string is refused, not split into
    letters); ``seeds`` an integer in ``[1, 2**62]`` or a non-empty list of distinct integers
    ``>= 0``; ``steps`` in ``[1, MAX_STEPS]``; ``n_jobs`` in ``[1, MAX_JOBS]`` or ``-1`` (not a
    ``bool``); ``progress`` a ``bool``; ``env_params`` a ``dict`` and ``agent_params`` a
    ``dict`` of ``dict`` keyed by agents of the sweep; ``replan`` ``None``, an integer ``>= 1``
    or a schedule name the agents know (``"doubling"``); ``backend`` one of
    :data:`tabular.sweep.BACKENDS`. Each agent is built once with its parameters, so a bad
    agent parameter is refused here, not in a worker.
    """
    if isinstance(agents, (str, bytes)) or not isinstance(agents, (list, tuple)):
        raise TypeError(f"agents must be a list of agent names, got {show(agents)}")
    agents = list(agents)
    _check_names(env_name, agents)
    if not agents:
        raise ValueError("agents must name at least one agent")
    if len(set(agents)) != len(agents):
        raise ValueError(f"agents has duplicates: {agents}")
    if isinstance(seeds, (int, np.integer)) and not isinstance(seeds, bool):
        seed_list = list(range(check_int(seeds, "seeds", 1, MAX_INT)))
    elif isinstance(seeds, (list, tuple, range, np.ndarray)):
        seed_list = [check_int(s, f"seeds[{i}]", 0, MAX_INT, floats=True)
                     for i, s in enumerate(seeds)]  # fmt: skip
        if not seed_list:
            raise ValueError("seeds must contain at least one seed")
        if len(set(seed_list)) != len(seed_list):
            raise ValueError(f"seeds has duplicates: {show(seed_list, 60)}")
    else:
        raise TypeError(f"seeds must be a number of seeds or a list of seeds, got {show(seeds)}")
    steps = check_int(steps, "steps", 1, MAX_STEPS, floats=True)
    if (isinstance(n_jobs, bool) or not isinstance(n_jobs, (int, np.integer)) or n_jobs == 0
            or n_jobs < -1 or n_jobs > MAX_JOBS):  # fmt: skip
        raise ValueError(
            f"n_jobs = {show(n_jobs)} must be a positive integer up to {MAX_JOBS} or -1"
        )
    n_jobs = int(n_jobs)
    check_flag(progress, "progress")
    env_params = check_kwargs(env_params, "env_params")
    agent_params = dict(check_kwargs(agent_params, "agent_params"))
    unknown = sorted(set(agent_params) - set(agents))
    if unknown:
        raise ValueError(f"agent_params names agents not in the sweep: {unknown}")
    for name, kw in agent_params.items():
        check_kwargs(kw, f"agent_params[{name!r}]")
    if replan is not None and not isinstance(replan, str):  # a string: the agents check it
        check_int(replan, "replan", 1, MAX_INT)
    if not isinstance(backend, str) or backend not in BACKENDS:
        raise ValueError(f"backend = {show(backend)} is not one of {list(BACKENDS)}")
    if epsilon is not None:
        check_number(epsilon, "epsilon", 0.0)
    if epsilon is None:
        v_star, _ = optimal_values(make_env(env_name, **(env_params or {})).model)
        epsilon = 0.1 * float(np.max(v_star))
    out_dir = None if out is None else Path(out)

    tasks: list[tuple[str, dict[str, Any]]] = []
    for name in agents:
        params = dict(agent_params.get(name, {}))
        if replan is not None and name in REPLANNING_AGENTS:
            params["replan"] = replan
        for seed in seed_list:
            config, env = _resolve(env_name, name, steps, seed, epsilon, env_params, params)
            tasks.append((_record_path(Path("."), name, seed).stem, config))
        # build the agent once: a bad parameter is refused here, before any run or file
        make_agent(name, env.n_states, env.n_actions, env.model.gamma, env.r_max, seed=0,
                   **config["agent_params"])  # fmt: skip

    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(tasks), desc=f"explore {env_name}", unit="run")

    def advance(done: int, total: int) -> None:
        if bar is not None:
            bar.n = done
            bar.refresh()

    try:
        outcome = run_sweep(_sweep_task, tasks, out=out_dir, jobs=n_jobs, backend=backend,
                            scheduler=scheduler, client=client, progress=advance)  # fmt: skip
    finally:
        if bar is not None:
            bar.close()
    try:
        ordered = [RunRecord.from_dict(d, outcome.timings.get(name, {}).get("elapsed", 0.0))
                   for (name, _), d in zip(tasks, outcome.records, strict=True)]  # fmt: skip
    except (ValueError, TypeError) as exc:
        raise ValueError(f"{out_dir} holds a record that is not a valid run record: {exc}") from exc
    timings = {name: float(t["elapsed"]) for name, t in outcome.timings.items()}
    return SweepResult(records=ordered, ran=outcome.ran, loaded=outcome.loaded, timings=timings)


def _mean_se(x: list[float]) -> tuple[float, float]:
    arr = np.asarray(x, dtype=np.float64)
    se = float(arr.std(ddof=1) / math.sqrt(arr.size)) if arr.size > 1 else 0.0
    return float(arr.mean()), se


def summarize(records: list[RunRecord]) -> list[dict[str, Any]]:
    """One row per agent (in first-seen order): ``n`` seeds and the mean and standard error
    (sample standard deviation / sqrt(n)) of cumulative reward, sample complexity and value
    regret, with the oracle's expected cumulative reward."""
    by_agent: dict[str, list[RunRecord]] = {}
    for r in records:
        by_agent.setdefault(r.config["agent"], []).append(r)
    rows = []
    for name, recs in by_agent.items():
        row: dict[str, Any] = {"agent": name, "n": len(recs)}
        for key in ("cumulative_reward", "sample_complexity", "regret"):
            row[f"{key}_mean"], row[f"{key}_se"] = _mean_se([getattr(r, key) for r in recs])
        row["oracle_reward"] = recs[0].oracle_reward
        row["epsilon"] = recs[0].config["epsilon"]
        row["steps"] = recs[0].config["steps"]
        rows.append(row)
    return rows


def summary_csv(rows: list[dict[str, Any]]) -> str:
    """The rows of :func:`summarize` as CSV text."""
    buf = io.StringIO()
    if rows:
        w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    return buf.getvalue()


def runs_csv(records: list[RunRecord]) -> str:
    """One CSV line per run: agent, seed, the three metrics, oracle reward (no wall-clock
    time: the same sweep gives the same bytes)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(
        [
            "agent",
            "seed",
            "cumulative_reward",
            "sample_complexity",
            "regret",
            "oracle_reward",
        ]
    )
    for r in records:
        w.writerow(
            [
                r.config["agent"],
                r.config["seed"],
                r.cumulative_reward,
                r.sample_complexity,
                r.regret,
                r.oracle_reward,
            ]
        )
    return buf.getvalue()


def learning_curves(records: list[RunRecord], metric: str = "reward") -> dict[str, Any]:
    """Mean and standard error over seeds of a cumulative metric at the checkpoints.

    Parameters
    ----------
    records : list of RunRecord
        Runs of one environment and step budget.
    metric : {"reward", "sample_complexity", "regret"}

    Returns
    -------
    dict
        ``steps`` ``(K,)``, ``oracle`` ``(K,)`` (expected cumulative reward of the optimal
        policy) and ``agents``: name -> ``(mean (K,), se (K,))``.
    """
    if metric not in ("reward", "sample_complexity", "regret"):
        raise ValueError(f"metric = {metric!r} is not one of reward, sample_complexity, regret")
    if not records:
        raise ValueError("records is empty")
    steps = np.asarray(records[0].curve_steps)
    by_agent: dict[str, list[list[float]]] = {}
    for r in records:
        if r.curve_steps != records[0].curve_steps:
            raise ValueError("records have different checkpoints (different step budgets)")
        by_agent.setdefault(r.config["agent"], []).append(getattr(r, f"curve_{metric}"))
    agents = {}
    for name, curves in by_agent.items():
        arr = np.asarray(curves, dtype=np.float64)
        se = arr.std(axis=0, ddof=1) / math.sqrt(arr.shape[0]) if arr.shape[0] > 1 else 0 * arr[0]
        agents[name] = (arr.mean(axis=0), se)
    return {
        "steps": steps,
        "oracle": np.asarray(records[0].curve_oracle),
        "agents": agents,
        "metric": metric,
    }


def plot_learning_curves(curves: dict[str, Any], title: str | None = None):
    """Plot :func:`learning_curves` (mean +- standard error bands); for the reward metric the
    oracle's expected cumulative reward is drawn on the same axes. Returns a
    ``matplotlib.figure.Figure`` (matplotlib is imported here, lazily)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 4.2), layout="constrained")
    ax = fig.add_subplot()
    x = curves["steps"]
    styles = ("-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1, 1, 1)))
    markers = ("o", "s", "^", "D", "v", "x", "P", "*")
    for k, (name, (mean, se)) in enumerate(curves["agents"].items()):
        # a line style and a marker each: an agent whose curve lies under another's stays
        # visible
        (line,) = ax.plot(x, mean, label=name, linestyle=styles[k % len(styles)],
                          marker=markers[k % len(markers)], markevery=max(1, len(x) // 8) + k,
                          markersize=5)  # fmt: skip
        ax.fill_between(x, mean - se, mean + se, color=line.get_color(), alpha=0.2, lw=0)
    if curves["metric"] == "reward":
        ax.plot(x, curves["oracle"], "k--", label="oracle (expected)")
    ax.set_xlabel("step t")
    ax.set_ylabel(
        {
            "reward": "cumulative reward",
            "sample_complexity": "steps not epsilon-optimal",
            "regret": "value regret",
        }[curves["metric"]]
    )
    if title:
        ax.set_title(title)
    ax.legend(fontsize="small")
    return fig
