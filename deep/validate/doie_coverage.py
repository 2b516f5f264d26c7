r"""``doie-coverage``: how fast DOIE covers the point maze, against epsilon-greedy and a bonus
method, and what the cover radius costs (thesis Sec. 5.1-5.2.1, Figures 5.3 and 5.5; Eq.
5.1-5.3, 5.6-5.9, Algorithm 2; appendix C.4.4-C.4.5).

**The thesis's claims.** (1) Figure 5.3, measured as here "by partitioning the maze into a 40 by
40 grid, and tracking the number of these squares that each agent visits throughout
training": "Optimistic initialization quickly covers the state space after 1000 episodes,
while the strongest baseline takes 2000 episodes to cover similar area"; epsilon-greedy does not
solve the maze in 5,000 episodes (Sec. 5.2.1). (2) Figure 5.5, at 500 episodes for several
filter radii: "increasing the amount filtered decreases exploration performance", in exchange
for a faster knownness calculation (a smaller covering set, Sec. 5.1.1).

**The setting here.** :class:`deep.envs.PointMaze` (the ``"u"`` maze, 50 steps an episode, the
40 x 40 coverage grid of Fig. 5.3) and the DQN of :mod:`deep.dqn` (a ``64-64`` MLP: the maze's
observation is two numbers), the same network, optimiser, replay, update rate and seeds for
every method:

* ``egreedy``: rule ``"plain"``, epsilon from 1 to 0.05 over the first half of the run (C.4.2's
  decaying epsilon-greedy baseline);
* ``bbe``: the same epsilon-greedy agent with a count bonus in its targets (rule ``"bbe"``,
  :class:`deep.novelty.DiscretizedCounts`, C.4.5's hypercubes of side ``d0 = 0.1`` of the
  normalised state, per-action counts, bonus scale ``kappa = 0.01``, the middle of C.4.5's
  beta grid);
* ``doie``: rule ``"doie"`` with :class:`deep.novelty.Knownness` (Table C.1's PointMaze values:
  ``d0 = 0.1``, action scale 0.01, cover radius ``eps = 0.001``; ``Q_MAX = r_goal = 1``, C.4.4),
  acting greedily in ``Q^+`` (Eq. 5.3) up to the 0.05 the other agents decay to;
* the radius sweep: ``doie`` with ``eps`` in :data:`EPS_GRID` (0.001 to 0.3, up to three times
  ``d0``).

Coverage after episode ``k`` is the fraction of the open cells (those no wall covers entirely)
that hold the start or a post-step position of some episode ``<= k``. A run has ``50 K`` steps,
so every run ends at least ``K`` episodes (exactly ``K`` if it never reaches the goal), and
episode ``K`` is where the claims are read.

**How the positions are recorded** (no change to :mod:`deep.dqn`). :func:`run` trains with the
environment name :data:`TRACED_ENV` registered in :data:`deep.envs.ENVIRONMENTS`, for the
duration of the call only (a reference-counted context, so concurrent runs in one process's
threads share it; the registry is as before once the last one returns). It names
:class:`TracedPointMaze`, a :class:`~deep.envs.PointMaze` with the same dynamics that appends
every position's coverage cell and every ``(observation, action)`` pair to the trace of the
calling thread. The stored configuration names the real environment, ``"point-maze"``; the
same seeds give the same trajectory as the untraced maze (tested).

**Cover size and query time.** The covering set of a run is recomputed from its trace by
feeding its ``(s, a)`` pairs, episode by episode, to a fresh :class:`~deep.novelty.Knownness`
with the run's options: Algorithm 2 is sequential within a batch, so this is the set DOIE's
own module held (up to distance ties at rounding level). A knownness query scans the set
(linearly for the thesis's naive search, ``torch.cdist`` here), so its cost is proportional to
the cover size, and Figure 5.5's "speedup" is reported as the *deterministic* ratio
``|X_hat(eps_min)| / |X_hat(eps)|`` of mean cover sizes at episode ``K``. Wall-clock query times
would break the byte-identity of records and summaries, so they are in neither:
:func:`query_seconds` measures them on this machine on demand (a machine measurement, to check
the proportionality, never a verdict's input).

**Pre-registered tests** (fixed before any data: :data:`CRITERION_COVERAGE`,
:data:`CRITERION_SPEEDUP` and :data:`CRITERION_FILTER_COST`, whose
:meth:`~deep.validate.stats.Criterion.describe` text lands in ``summary.json``). Each reads the
runs after ``K`` episodes, gives a point estimate, a 95% stratified-bootstrap interval over
seeds (:meth:`~deep.validate.stats.Criterion.evaluate`) and one of three verdicts: reproduced
(the whole interval on the claim's side of the threshold), not reproduced (the whole interval on
the other side) or inconclusive (it straddles the threshold). The strata are the arms compared,
each holding its seeds' values. The arms run on the same seed numbers, but a seed only starts a
run's random streams (network initialisation, maze starts, exploration, replay sampling): the
methods' (and radii's) trajectories diverge within the first episode, so seed ``i`` of two arms
shares at most its starting weights, not the trajectory or the coverage it leads to, and the
seeds are resampled independently within each arm (no pairing). The full profile runs
:data:`FULL_SEEDS` seeds per configuration; the quick profile's single seed gives no interval,
so its verdicts are inconclusive with the point verdict kept.

* (1) Figure 5.3, Sec. 5.2.1. Statistic: ``min(mean_doie - mean_egreedy, mean_doie -
  mean_bbe)`` of the coverage after ``K`` episodes; reproduced if ``> 0`` (DOIE ahead of both
  baselines). Fails if either baseline covers at least as much of the maze as DOIE.
* (2a) Figure 5.5, Sec. 5.1.1 and Sec. 5.2.1 ("Effect of approximation"). The old criterion
  "the cover shrinks as the radius grows" follows from Algorithm 2 (a larger ball admits fewer
  points) and could not fail. What the thesis claims about the radius is that filtering makes
  the knownness computation "much faster": statistic ``mean |X_hat(eps_min)| / mean
  |X_hat(eps_max)|`` (the query-cost ratio, see above) at the largest radius of
  :data:`EPS_GRID`; reproduced if ``>= 10`` (:data:`SPEEDUP_FACTOR`: "much faster" read as at
  least an order of magnitude; the thesis prints no number for Fig. 5.5's axis, so the factor
  is this reading of its text, not of any run). Fails if the unfiltered cover is already small
  at the scale of ``eps_max`` (an agent whose pairs are few or clustered, so the filter has
  little to remove) or if the coarse radius makes DOIE range so much more widely that its
  cover grows back. The pilot's ratio is far above 10 (about 1,800 at ``eps = 0.3``): the test
  is falsifiable, but at this radius and scale it has little bite, which is stated rather than
  tuned away (the threshold was not moved towards the data).
* (2b) Figure 5.5, Sec. 5.2.1. Statistic: ``mean_cov(eps_min) - mean_cov(eps_max)``, the
  coverage after ``K`` episodes at the smallest radius minus at the largest; reproduced if
  ``> 0`` (more filtering, less exploration). Fails if the coarse filter explores as much or
  more.

**Power** (from the 3-seed full-profile pilot, the records committed under
``results/validate/doie-coverage/full/records``, via
:func:`~deep.validate.stats.minimum_detectable_effect` at 10 seeds, two-sided 5%, power 0.8):
the pooled per-seed standard deviation of coverage at ``K`` was 0.055 over the three methods
and 0.073 over the smallest and largest radius, so the full profile detects a coverage
difference of about 0.069 for (1) and 0.091 for (2b); the per-seed standard deviation of
``log`` cover size was 0.071, so for (2a) it detects a speedup about 1.09 times away from the
factor (10.9 rather than 10).

**Why fair at this scale.** Same maze and coverage grid as the thesis, the thesis's own DOIE
hyperparameters and radius semantics, one network and optimiser for all methods, the bonus
method given the epsilon-greedy agent's schedule on top of its bonus (so it explores at least
as randomly as the baseline), and all methods compared at the same episode and on the same
seeds. It cannot show the thesis's horizon (2,000 episodes, Fig. 5.3; 500 for Fig. 5.5 is the
full profile's ``K``), RBF-DQN's continuous actions, or OMEGA; "faster" is read at one episode,
not as the thesis's "half the episodes". A verdict here is about the small-scale analogue.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import threading
import time
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np

from deep.envs import PointMaze, registered

from .base import Experiment, Verdict, register
from .stats import Criterion, minimum_detectable_effect

__all__ = [
    "CRITERION_COVERAGE",
    "CRITERION_FILTER_COST",
    "CRITERION_SPEEDUP",
    "EPS_GRID",
    "EXPERIMENT",
    "FULL_SEEDS",
    "METHODS",
    "PROFILE_SETTINGS",
    "SPEEDUP_FACTOR",
    "TRACED_ENV",
    "TracedPointMaze",
    "configs",
    "coverage_curve",
    "query_seconds",
    "rows",
    "run",
    "summarize",
]

#: Episodes per run (``K``, where the claims are read) and the steps of an episode.
PROFILE_SETTINGS: dict[str, dict[str, int]] = {
    "quick": {"episodes": 80},
    "full": {"episodes": 500},
}
MAX_STEPS = 50
#: The methods of claim (1); ``doie`` runs at :data:`DOIE_EPS`.
METHODS = ("egreedy", "bbe", "doie")
#: Cover radii of claim (2) (Table C.1's 0.001 first, up to ``3 d0``).
EPS_GRID = (0.001, 0.01, 0.03, 0.1, 0.3)
DOIE_EPS = EPS_GRID[0]
#: Table C.1 (PointMaze): length scale and action scale of the knownness; C.4.5's counts.
D0, ACTION_SCALE = 0.1, 0.01
BBE_KAPPA = 0.01
#: The epsilon every agent ends with (DOIE's throughout).
EPS_FLOOR = 0.05
#: The environment name :func:`run` trains with (registered for the call only).
TRACED_ENV = "point-maze-traced"
#: Episodes between two CSV rows of a run.
ROWS_EVERY = 10

# --------------------------------------------------------------------------------------------
# The pre-registered tests (fixed before any data; see the module docstring)
# --------------------------------------------------------------------------------------------

#: Seeds per configuration in the full profile.
FULL_SEEDS = 10
#: Claim (2a)'s factor: "much faster" (Sec. 5.2.1) read as at least an order of magnitude.
SPEEDUP_FACTOR = 10.0
#: Per-seed standard deviations of the 3-seed full-profile pilot (the committed records of
#: ``results/validate/doie-coverage/full/records``, at K = 500; pooled over the arms compared):
#: coverage over ``egreedy``, ``bbe`` and ``doie``; coverage over ``eps = 0.001`` and ``0.3``;
#: the natural log of the cover size over ``eps = 0.001`` and ``0.3``.
PILOT_SD_COVERAGE_METHODS = 0.0551
PILOT_SD_COVERAGE_RADII = 0.0726
PILOT_SD_LOG_COVER = 0.0707


def _power(sd: float, what: str) -> str:
    mde = minimum_detectable_effect(sd, FULL_SEEDS)
    return (f"with {FULL_SEEDS} seeds the full profile detects {what} of {mde:.3f} (two-sided "
            f"5%, power 0.8; per-seed sd {sd:g} from the 3-seed full pilot)")  # fmt: skip


CRITERION_COVERAGE = Criterion(
    statistic="min(mean_doie - mean_egreedy, mean_doie - mean_bbe) of the fraction of the "
              "40x40 grid covered after K episodes (Fig. 5.3)",
    threshold=0.0, direction=">", seeds=FULL_SEEDS,
    how_it_could_fail="epsilon-greedy or the count bonus covers at least as much of the maze "
                      "as DOIE after K episodes",
    power=_power(PILOT_SD_COVERAGE_METHODS, "a coverage difference"),
)  # fmt: skip
CRITERION_SPEEDUP = Criterion(
    statistic="knownness speedup at the largest radius, mean |X_hat(eps_min)| / mean "
              "|X_hat(eps_max)| of the cover sizes after K episodes (a query scans the cover, "
              "Sec. 5.1.1, Fig. 5.5; Sec. 5.2.1's 'much faster' read as an order of magnitude)",
    threshold=SPEEDUP_FACTOR, direction=">=", seeds=FULL_SEEDS,
    how_it_could_fail="the unfiltered cover is already less than 10 times the coarse one: "
                      "the agent's pairs are too few or too clustered for the filter to remove "
                      "much, or the coarse radius makes DOIE range so widely its cover grows "
                      "back",
    power=_power(PILOT_SD_LOG_COVER, "a change in the log of the speedup") + f" (a speedup "
          f"{math.exp(minimum_detectable_effect(PILOT_SD_LOG_COVER, FULL_SEEDS)):.2f} times "
          "the factor); the pilot's speedup is about 1,800, so at this radius the test has "
          "little bite",
)  # fmt: skip
CRITERION_FILTER_COST = Criterion(
    statistic="mean coverage after K episodes at eps_min minus at eps_max (Fig. 5.5)",
    threshold=0.0, direction=">", seeds=FULL_SEEDS,
    how_it_could_fail="DOIE with the largest radius covers as much of the maze as with the "
                      "smallest, or more",
    power=_power(PILOT_SD_COVERAGE_RADII, "a coverage difference"),
)  # fmt: skip


def _coverage_lead(egreedy: np.ndarray, bbe: np.ndarray, doie: np.ndarray) -> float:
    """Claim (1)'s statistic: DOIE's lead over the better baseline (mean coverages)."""
    return float(min(np.mean(doie) - np.mean(egreedy), np.mean(doie) - np.mean(bbe)))


def _ratio_of_means(small_eps: np.ndarray, large_eps: np.ndarray) -> float:
    """Claim (2a)'s statistic: mean cover size at the small radius over at the large one."""
    return float(np.mean(small_eps) / np.mean(large_eps))


def _difference_of_means(small_eps: np.ndarray, large_eps: np.ndarray) -> float:
    """Claim (2b)'s statistic: mean coverage at the small radius minus at the large one."""
    return float(np.mean(small_eps) - np.mean(large_eps))


# --------------------------------------------------------------------------------------------
# The traced maze
# --------------------------------------------------------------------------------------------


class _Trace:
    """What a :class:`TracedPointMaze` saw: every coverage cell (starts and post-step
    positions), every ``(observation, action)`` pair and where each episode ended."""

    def __init__(self) -> None:
        self.cells: list[int] = []
        self.obs: list[np.ndarray] = []
        self.actions: list[int] = []
        self.cell_ends: list[int] = []  # len(cells) at each episode's end
        self.step_ends: list[int] = []  # len(actions) at each episode's end
        self.open_cells: np.ndarray | None = None


_LOCAL = threading.local()


class TracedPointMaze(PointMaze):
    """:class:`~deep.envs.PointMaze` (same dynamics) recording every coverage cell and every
    ``(observation, action)`` pair into the calling thread's trace; built inside :func:`run`
    only."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        trace = getattr(_LOCAL, "trace", None)
        if trace is None:
            raise RuntimeError(f"{TRACED_ENV!r} is built inside doie_coverage.run only")
        self._trace: _Trace = trace
        trace.open_cells = np.array(self.open_cells)
        self._obs = np.zeros(2, dtype=np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = super().reset(seed=seed, options=options)
        self._trace.cells.append(int(info["cell"]))
        self._obs = obs
        return obs, info

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        out = super().step(action)
        obs, _, terminated, truncated, info = out
        t = self._trace
        t.obs.append(self._obs)
        t.actions.append(int(action))
        t.cells.append(int(info["cell"]))
        if terminated or truncated:
            t.cell_ends.append(len(t.cells))
            t.step_ends.append(len(t.actions))
        self._obs = obs
        return out


@contextlib.contextmanager
def _traced(trace: _Trace) -> Iterator[None]:
    """Register :data:`TRACED_ENV` (:func:`deep.envs.registered`: reference-counted) and
    route this thread's maze to ``trace``; the registry is restored when the last user
    leaves."""
    with registered(TRACED_ENV, TracedPointMaze):
        _LOCAL.trace = trace
        try:
            yield
        finally:
            _LOCAL.trace = None


# --------------------------------------------------------------------------------------------
# Measures of a trace
# --------------------------------------------------------------------------------------------


def coverage_curve(cells: Sequence[int], ends: Sequence[int], open_cells: np.ndarray) -> list[int]:
    """Number of distinct open cells among ``cells[:e]`` for each ``e`` of ``ends``
    (non-decreasing).

    Parameters
    ----------
    cells : (M,) int
        Coverage cells in visiting order (:func:`deep.envs.coverage_cells` indices).
    ends : (E,) int
        Prefix lengths, non-decreasing.
    open_cells : (n_cells,) bool
        The cells that count.
    """
    c = np.asarray(cells, dtype=np.int64)
    if c.size == 0:
        return [0] * len(ends)
    uniq, first = np.unique(c, return_index=True)
    first = np.sort(first[np.asarray(open_cells, dtype=bool)[uniq]])
    return np.searchsorted(first, np.asarray(ends, dtype=np.int64), side="left").tolist()


def _knownness_options(eps: float) -> dict[str, Any]:
    return {"d0": D0, "eps": eps, "action_scale": ACTION_SCALE}


def _cover_sizes(trace: _Trace, eps: float) -> list[int]:
    """Size of Algorithm 2's covering set of the trace's pairs after each episode (a fresh
    :class:`~deep.novelty.Knownness` with the run's options, fed one episode at a time)."""
    import torch
    from gymnasium import spaces

    from deep.dqn import novelty_options
    from deep.novelty import Knownness

    space = spaces.Box(0.0, 1.0, (2,), np.float32)
    module = Knownness((2,), 8, **novelty_options("knownness", space, _knownness_options(eps)))
    obs = np.asarray(trace.obs, dtype=np.float32).reshape(-1, 2)
    actions = np.asarray(trace.actions, dtype=np.int64)
    sizes, start = [], 0
    for end in trace.step_ends:
        module.observe(torch.from_numpy(obs[start:end]), torch.from_numpy(actions[start:end]))
        sizes.append(len(module))
        start = end
    return sizes


# --------------------------------------------------------------------------------------------
# Configs, run
# --------------------------------------------------------------------------------------------


def _dqn(method: str, eps: float | None, episodes: int, seed: int) -> dict[str, Any]:
    steps = MAX_STEPS * episodes
    d: dict[str, Any] = {
        "env": "point-maze", "env_kwargs": {"maze": "u", "max_steps": MAX_STEPS},
        "rule": "plain", "novelty": None, "novelty_kwargs": {}, "kappa": 0.0, "clip": False,
        "steps": steps, "gamma": 0.99, "hidden": [64, 64], "lr": 1e-3, "batch_size": 32,
        "buffer_size": steps, "learning_starts": 10 * MAX_STEPS, "train_every": 2,
        "target_every": 5 * MAX_STEPS, "eps_start": 1.0, "eps_end": EPS_FLOOR,
        "eps_decay": max(1, steps // 2), "seed": seed,
    }  # fmt: skip
    if method == "bbe":
        d.update(rule="bbe", novelty="counts", novelty_kwargs={"d0": D0}, kappa=BBE_KAPPA)
    elif method == "doie":
        d.update(rule="doie", novelty="knownness", novelty_kwargs=_knownness_options(eps),
                 eps_start=EPS_FLOOR, eps_end=EPS_FLOOR, eps_decay=1)  # fmt: skip
    return d


def configs(profile: str, seeds: int) -> list[dict[str, Any]]:
    """``egreedy`` and ``bbe``, and ``doie`` at every radius of :data:`EPS_GRID`, per seed."""
    episodes = PROFILE_SETTINGS[profile]["episodes"]
    arms = [(m, None) for m in METHODS if m != "doie"] + [("doie", e) for e in EPS_GRID]
    out = []
    for method, eps in arms:
        for seed in range(seeds):
            tag = method if eps is None else f"{method}__eps{eps:g}"
            out.append({
                "id": f"{tag}__seed{seed}", "profile": profile, "method": method, "eps": eps,
                "episodes": episodes, "seed": seed, "dqn": _dqn(method, eps, episodes, seed),
            })  # fmt: skip
    return out


def run(config: dict[str, Any]) -> dict[str, Any]:
    """Train one configuration (one torch thread) on the traced maze; keep the coverage after
    every episode, the cover size (knownness runs) and the returns."""
    from deep.dqn import DQNConfig, train

    d = dict(config["dqn"])
    d["hidden"] = tuple(d["hidden"])
    if d["env"] != "point-maze":
        raise ValueError(f"config['dqn']['env'] = {d['env']!r} must be 'point-maze'")
    trace = _Trace()
    with _traced(trace):
        rec = train(dataclasses.replace(DQNConfig(**d), env=TRACED_ENV))
    if trace.step_ends != list(rec.episode_end_steps):
        raise RuntimeError("the traced episodes differ from the DQN's (a second environment?)")
    n_open = int(np.count_nonzero(trace.open_cells))
    covered = coverage_curve(trace.cells, trace.cell_ends, trace.open_cells)
    cover = None
    if d["novelty"] == "knownness":
        cover = _cover_sizes(trace, float(d["novelty_kwargs"]["eps"]))
    returns = [float(r) for r in rec.episode_returns]
    success = [i + 1 for i, r in enumerate(returns) if r > 0]
    return {
        "config": config,
        "n_open_cells": n_open,
        "covered_cells": covered,
        "cover_sizes": cover,
        "episode_returns": returns,
        "episode_end_steps": list(rec.episode_end_steps),
        "first_success_episode": success[0] if success else None,
        "max_q_over_v_max": float(rec.max_q_over_v_max),
        "bonus_mean": float(rec.bonus_mean),
    }


# --------------------------------------------------------------------------------------------
# Summary
# --------------------------------------------------------------------------------------------


def _at(record: dict[str, Any], key: str, k: int) -> float:
    """``record[key]`` after episode ``k`` (1-based; the last one if the run ended fewer)."""
    values = record[key]
    return float(values[min(k, len(values)) - 1])


def _coverage_at(record: dict[str, Any], k: int) -> float:
    return _at(record, "covered_cells", k) / record["n_open_cells"]


def _mean_se(x: Sequence[float]) -> dict[str, float]:
    a = np.asarray(x, dtype=np.float64)
    se = float(a.std(ddof=1) / np.sqrt(a.size)) if a.size > 1 else 0.0
    return {"mean": float(a.mean()), "se": se, "seeds": int(a.size)}


def summarize(records: list[dict[str, Any]], profile: str) -> dict[str, Any]:
    """Coverage after ``K`` episodes per method and per radius, cover sizes and their ratio,
    success counts, and the verdicts of claims (1), (2a) and (2b): the pre-registered tests
    :data:`CRITERION_COVERAGE`, :data:`CRITERION_SPEEDUP` and :data:`CRITERION_FILTER_COST`,
    each with its stratified-bootstrap interval over seeds (strata: the arms compared, resampled
    independently) beside the means, standard errors and per-seed values. A profile with one
    seed per arm gives inconclusive verdicts with the point verdict kept."""
    groups: dict[tuple[str, float | None], list[dict[str, Any]]] = {}
    for r in records:
        c = r["config"]
        groups.setdefault((c["method"], c["eps"]), []).append(r)
    k = min(r["config"]["episodes"] for r in records)

    def cell(rs: list[dict[str, Any]]) -> dict[str, Any]:
        cov = [_coverage_at(r, k) for r in rs]
        out: dict[str, Any] = {"coverage": _mean_se(cov), "coverage_per_seed": cov,
                               "runs_reaching_goal": sum(r["first_success_episode"] is not None
                                                         for r in rs)}  # fmt: skip
        firsts = [r["first_success_episode"] for r in rs if r["first_success_episode"]]
        out["first_success_episode"] = min(firsts) if firsts else None
        if rs[0]["cover_sizes"] is not None:
            out["cover_size"] = _mean_se([_at(r, "cover_sizes", k) for r in rs])
        return out

    methods = {"egreedy": cell(groups[("egreedy", None)]), "bbe": cell(groups[("bbe", None)]),
               "doie": cell(groups[("doie", DOIE_EPS)])}  # fmt: skip
    eps_values = sorted(e for m, e in groups if m == "doie")
    by_eps = {f"{e:g}": cell(groups[("doie", e)]) for e in eps_values}
    base_size = by_eps[f"{eps_values[0]:g}"]["cover_size"]["mean"]
    for v in by_eps.values():
        v["cover_ratio"] = base_size / v["cover_size"]["mean"]

    eps_list = [float(e) for e in eps_values]
    lo, hi = by_eps[f"{eps_values[0]:g}"], by_eps[f"{eps_values[-1]:g}"]
    cov_seeds = {m: v["coverage_per_seed"] for m, v in methods.items()}
    t1 = CRITERION_COVERAGE.evaluate([cov_seeds[m] for m in METHODS], _coverage_lead)
    v1 = Verdict.from_test(
        claim="DOIE covers the point maze faster than epsilon-greedy and than a bonus method",
        reference="thesis Sec. 5.2.1, Figure 5.3 ('Optimistic initialization quickly covers "
                  "the state space ... while the strongest baseline takes 2000 episodes')",
        result=t1,
        numbers={"episodes": k, "coverage": {m: v["coverage"]["mean"] for m, v in methods.items()},
                 "coverage_se": {m: v["coverage"]["se"] for m, v in methods.items()},
                 "coverage_per_seed": cov_seeds},
    )  # fmt: skip
    size_seeds = [[_at(r, "cover_sizes", k) for r in groups[("doie", e)]]
                  for e in (eps_values[0], eps_values[-1])]  # fmt: skip
    t2a = CRITERION_SPEEDUP.evaluate(size_seeds, _ratio_of_means)
    v2a = Verdict.from_test(
        claim="filtering with a larger cover radius makes the knownness computation much faster "
              "(a covering set at least 10 times smaller at the largest radius)",
        reference="thesis Sec. 5.1.1 (Algorithm 2), Sec. 5.2.1 ('a filtering method that makes "
                  "this process much faster') and Figure 5.5 (speedup against radius)",
        result=t2a,
        numbers={"episodes": k, "eps": eps_list,
                 "cover_size": [by_eps[f"{e:g}"]["cover_size"]["mean"] for e in eps_values],
                 "cover_size_se": [by_eps[f"{e:g}"]["cover_size"]["se"] for e in eps_values],
                 "cover_size_per_seed": {"eps_min": size_seeds[0], "eps_max": size_seeds[1]},
                 "speedup_cover_ratio": [by_eps[f"{e:g}"]["cover_ratio"] for e in eps_values]},
    )  # fmt: skip
    t2b = CRITERION_FILTER_COST.evaluate([lo["coverage_per_seed"], hi["coverage_per_seed"]],
                                         _difference_of_means)  # fmt: skip
    v2b = Verdict.from_test(
        claim="more aggressive filtering (a larger radius) lowers exploration",
        reference="thesis Sec. 5.2.1, Figure 5.5 ('increasing the amount filtered decreases "
                  "exploration performance')",
        result=t2b,
        numbers={"episodes": k, "eps": eps_list,
                 "coverage": [by_eps[f"{e:g}"]["coverage"]["mean"] for e in eps_values],
                 "coverage_se": [by_eps[f"{e:g}"]["coverage"]["se"] for e in eps_values],
                 "coverage_per_seed": {"eps_min": lo["coverage_per_seed"],
                                       "eps_max": hi["coverage_per_seed"]}},
    )  # fmt: skip
    return {
        "measured": {"episodes": k, "methods": methods, "doie_by_eps": by_eps},
        "verdicts": [v1.to_dict(), v2a.to_dict(), v2b.to_dict()],
    }


def rows(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per run and every :data:`ROWS_EVERY`-th episode (and the last)."""
    out = []
    for r in records:
        c = r["config"]
        n = len(r["covered_cells"])
        for k in sorted(set(range(ROWS_EVERY, n + 1, ROWS_EVERY)) | {n}):
            out.append({
                "method": c["method"], "eps": c["eps"], "seed": c["seed"], "episode": k,
                "coverage": _coverage_at(r, k),
                "cover_size": None if r["cover_sizes"] is None else int(_at(r, "cover_sizes", k)),
                "successes": int(sum(x > 0 for x in r["episode_returns"][:k])),
            })  # fmt: skip
    return out


# --------------------------------------------------------------------------------------------
# A machine measurement (never in a record)
# --------------------------------------------------------------------------------------------


def query_seconds(
    cover_sizes: Sequence[int],
    *,
    n_queries: int = 512,
    method: str = "cdist",
    repeats: int = 3,
    seed: int = 0,
) -> list[float]:
    """Wall-clock seconds of one knownness query of ``n_queries`` state-action pairs against a
    covering set of each size in ``cover_sizes`` (best of ``repeats``; uniform random points of
    the maze's ``(x, y, alpha a / 7)`` space): *this machine's* cost of Figure 5.5's knownness
    calculation, to check that it grows with the cover size. Not deterministic; never stored
    in a record or a summary."""
    import torch

    from deep.novelty import Knownness

    rng = np.random.default_rng(seed)
    q_obs = torch.from_numpy(rng.random((n_queries, 2)).astype(np.float32))
    q_act = torch.from_numpy(rng.integers(8, size=n_queries))
    out = []
    for n in cover_sizes:
        module = Knownness((2,), 8, d0=D0, eps=0.0, action_scale=ACTION_SCALE, method=method)
        module.observe(torch.from_numpy(rng.random((int(n), 2)).astype(np.float32)),
                       torch.from_numpy(rng.integers(8, size=int(n))))  # fmt: skip
        best = np.inf
        for _ in range(repeats):
            t0 = time.perf_counter()
            module.knownness(q_obs, q_act)
            best = min(best, time.perf_counter() - t0)
        out.append(float(best))
    return out


EXPERIMENT = register(Experiment(
    name="doie-coverage",
    title="DOIE's coverage of the point maze and the cover radius (Figures 5.3, 5.5)",
    claim="DOIE explores the point maze faster than epsilon-greedy and a count bonus (Fig. "
          "5.3); a larger cover radius makes knownness much faster (a smaller covering set) "
          "and lowers exploration (Fig. 5.5)",
    criterion="pre-registered, 95% stratified bootstrap over seeds (10 per configuration in "
              "the full profile): (1) min(doie - egreedy, doie - bbe) of mean coverage after K "
              "episodes > 0; (2a) speedup |X_hat(eps_min)| / |X_hat(eps_max)| of mean cover "
              "sizes >= 10; (2b) mean coverage at the smallest eps minus at the largest > 0",
    fairness="same maze, grid, network, optimiser, update rate, steps and seeds for every "
             "method; DOIE with the thesis's PointMaze hyperparameters (Table C.1); the bonus "
             "method keeps epsilon-greedy's schedule; read at K = 80 (quick) or 500 (full) "
             "episodes, not the thesis's 2,000",
    configs=configs,
    run=run,
    summarize=summarize,
    rows=rows,
    default_seeds={"quick": 1, "full": FULL_SEEDS},
))  # fmt: skip
