r"""``deep-sea``: optimism against dithering on bsuite's DeepSea, scored by bsuite's own analysis
(thesis Sec. 2.2.1, Figure 2.2; Sec. 2.2.2 and 2.3.4; issue 20, item 3).

**The thesis's claim.** Sec. 2.2.1, on the combination lock of Figure 2.2: "In some MDPs, random
exploration requires an exponential number of interactions to even visit every state, let alone
learn an optimal policy. [...] random exploration is not PAC-efficient. On the other hand, the
simple procedure of methodically working through each action in each state explores the MDP
much more quickly." Sec. 2.3.4 carries it to deep RL: "optimistic exploration is a powerful
technique for incentivizing exploration in the absence of an informative reward signal". In
short: *optimism explores where dithering does not*. (The thesis never uses the word "dither";
it is bsuite's word for the same epsilon-greedy baseline, ``beat_dither`` in its score.)

**The setting here.** bsuite's own environment, :class:`bsuite.environments.deep_sea.DeepSea`
(deterministic, ``unscaled_move_cost = 0.01``, randomized action mapping with
``mapping_seed = 42`` for every size, as ``bsuite.experiments.deep_sea.sweep`` has it), through
a thin gymnasium adapter, :class:`DeepSeaEnv`: the observation is bsuite's ``N x N`` grid,
flattened (float32, one-hot over the ``N^2`` cells while the episode runs, bsuite's all-zero
null observation after its last step), two actions, bsuite's reward (+1 for the right move in
the bottom-right cell, ``-0.01 / N`` per right move), and ``terminated = True`` at bsuite's
``termination`` (every episode lasts exactly ``N`` steps and ends below the bottom row: a true
terminal, never a truncation). After each episode the adapter copies bsuite's own
``bsuite_info()`` (``total_bad_episodes``, ``denoised_return``) into the run's record: that is
what bsuite's analysis scores. ``V_MAX = 1`` (:meth:`DeepSeaEnv.v_max`): an episode earns at most
one reward of +1 and every other reward is at most 0, so no discounted value exceeds 1.

The DQN of :mod:`deep.dqn` with bsuite's baseline DQN's settings (``bsuite.baselines.tf.dqn``:
an MLP ``50-50``, Adam at ``1e-3``, batch 32, replay 10,000, 100 transitions before learning,
one update per step, the target network copied every 4 updates, no double DQN, ``gamma =
0.99``, a fixed ``epsilon = 0.05``), the same for every contestant; targets *not* clipped at
``V_MAX`` (chapter 6, footnote 3 makes clipping a practical option; the pilot below shows why it
is off here, and for the plain rule it is inert, rewards are at most 1).
The contestants (:data:`CONTESTANTS`):

* ``egreedy``: rule ``"plain"``, the dithering baseline (bsuite's DQN);
* ``bbe-cfn``, ``bbe-counts``: rule ``"bbe"`` (Eq. 2.7) with CFN (chapter 3; the small CFN of
  ``vmi-vs-bbe``) and with exact counts (:class:`deep.novelty.ExactCounts`: the flattened grid
  is one-hot, so ``argmax`` is the cell; the module only ever sees pre-step observations, never
  the null one);
* ``vmi-cfn``, ``vmi-counts``: rule ``"vmi"`` (Eq. 6.4-6.5), the same modules, the default
  terminal variant ``vmi_terminal = "eq-6.3"``;
* ``vmi-counts-noopt``: ``vmi-counts`` with ``vmi_terminal = "no-optimism"`` (the terminal
  variant is a property of the target rule, so it is measured with the cheap module only, and
  only up to ``N = 12``, where the optimistic contestants solve at all within the budget);
* ``doie-counts``: rule ``"doie"`` (Eq. 5.2-5.3), ``Q_MAX = V_MAX = 1``, with the knownness
  ``1 - (n + 1)^-2`` of exact counts (:class:`deep.novelty.DiscretizedCounts` with cells of
  side ``d0 = 0.5`` of the [0, 1] range: exact on the 0/1 grid, the null observation
  included, which :class:`~deep.novelty.ExactCounts` refuses and DOIE's bootstrap queries);
* ``doie-knownness``: the same rule with DOIE's own covering-set knownness
  (:class:`deep.novelty.Knownness`, :data:`deep.dqn.NOVELTY_DEFAULTS`' ``d0 = 0.1, eps = 0.02``
  on the grid's [0, 1] range; two distinct cells are ``sqrt 2`` apart, so it is practically a
  binary visited / unvisited knownness), nearest neighbours by ``"cdist"`` (a k-d tree was
  3.5x slower in ``N^2 + 1`` dimensions). Only up to ``N = 12`` in the full profile: its query
  scans the covering set in ``N^2 + 1`` dimensions, measured at about 40 ms per 32-state batch
  at ``N = 30`` (a pilot run cost 48 ms per step there, 430 s for 300 episodes, against
  about 3 ms for the other contestants), which the full profile cannot afford; at the small
  sizes it cross-checks ``doie-counts``.

Bonus scale ``kappa = 1`` for BBE and VMI, not tuned: VMI's ``lambda = kappa / (gamma V_MAX)``
is then about 1, so a first visit's weight is 1 (the pair is worth ``V_MAX``, the thesis's
"unknown is maximal"), and BBE's first-visit bonus equals the largest reward. Every
optimistic contestant keeps the baseline's ``epsilon = 0.05`` on top of its optimism.

**Why no clipping (pilot, fixed before the 10-seed runs).** With ``kappa = 1`` a first visit's
bonus alone reaches ``V_MAX = 1``, so clipped BBE and VMI targets sit at ``V_MAX`` on every
visited pair whatever its count: the optimism no longer orders the pairs, and in a pilot at
``N = 8`` (seeds 100 and 101, disjoint from the test seeds 0 to 9; 400 episodes) clipped
``bbe-counts`` and ``vmi-counts`` at ``kappa = 1`` solved 0 of 3 runs, against 4 of 4 unclipped
(``bbe-counts`` at episodes 246 and 96, ``vmi-counts`` at 57 and 383). ``kappa = 0.1``,
clipped or not, solved 1 of 2 for each of the four BBE/VMI contestants, and ``kappa = 0.01``
(unclipped) 1 of 2 for each, later. So the scale stays at its untuned 1 and clipping is off for
every contestant (``doie-counts`` unclipped solved ``N = 8`` and ``N = 12`` in both pilot
seeds).

**The two VMI terminal variants differ here.** DeepSea's last move of every episode is a
terminal transition. With ``"eq-6.3"`` its target is ``r + gamma w V_MAX`` (clipped at
unclipped here), with ``"no-optimism"`` it is ``r``. They coincide once a pair is so well
visited that ``w`` is negligible; on every cell of the bottom row the default keeps
``gamma w V_MAX`` of optimism that the variant drops. Both are measured; they are compared in the
summary, not tested.

**Measured** for every (contestant, size, seed): the episode of the first success (the first
episode with return > 0.5; on deterministic DeepSea an episode is "good", not bad in bsuite's
sense, exactly when it reaches the reward), and bsuite's score by bsuite's own code,
:func:`bsuite.experiments.deep_sea.analysis.score` and ``find_solution``: a size is *solved* at
the first episode whose average of bad episodes ``total_bad_episodes / episode`` is below 0.9,
and *beats dithering* when solved before ``2^N + 100`` episodes (its ``forgiveness``); the
score is the fraction of sizes that beat dithering. Each run is logged at every episode
(bsuite's ``Logging`` wrapper logs on a log-spaced schedule; every episode only makes the
solve episode exact). bsuite's criterion counts a
lucky first episode (a success at episode 1, probability about ``2^-N``) as a solve; it is kept
as bsuite has it. bsuite's analysis calls ``pandas.Series.append``, removed in pandas 2;
:func:`pandas_series_append` restores it as ``pandas.concat`` for the duration of the call only.

**The budget, against bsuite's.** bsuite runs 10,000 episodes per size. Here each size gets
:data:`PROFILE_SETTINGS`' ``episodes`` (chosen from the CPU cost of a short pilot, so that the
full profile fits its time), and a run stops as soon as bsuite's criterion is met (its score is
then decided: later episodes cannot change ``find_solution``'s first solve episode), so the
solved runs are short and the unsolved ones run the whole budget. The score here is
``solved before min(budget + 1, 2^N + 100)`` where bsuite's is ``solved before min(10001,
2^N + 100)``: the same wherever the budget is at least ``2^N + 99`` (``N = 8``: 355 episodes),
and a lower bound of bsuite's elsewhere. At every size where ``2^N + 100`` exceeds the budget,
"solved within the budget" alone is "beats dithering", and for ``N >= 14`` (``2^N > 10,000``)
it is so under bsuite's own 10,000 episodes too: a dithering agent needs of the order of
``2^N`` episodes for a first success (uniform random actions reach the reward with probability
``2^-N`` per episode, epsilon-greedy with a greedy policy pointing away far less often).

**Pre-registered tests** (:data:`BEATS_DITHERING`, :data:`DITHERING_FAILS`; fixed before the
10-seed runs; the numbers are in the summary). The strata hold the seeds' per-size bsuite scores
(0 or 1); the contestants' runs on one seed number share no trajectory, so there is no pairing.

* (1) Beyond small ``N``, for each of the five optimistic contestants run at every size
  (``bbe-cfn``, ``bbe-counts``, ``vmi-cfn``, ``vmi-counts``, ``doie-counts``): its bsuite score
  over the sizes ``N >= 12`` (:data:`LARGE_N`: the mean over those sizes of the per-size mean
  over seeds, one stratum per size, as bsuite's own score is the fraction of sizes solved)
  minus epsilon-greedy's, ``> 0``. At ``N >= 12`` a score of 1 is "solved within the budget",
  far below ``2^N`` episodes. It fails when the contestant solves the large sizes in no more of
  its runs than dithering does. (Before the pilot this claim read the largest size alone; the
  pilot's optimistic runs did not reach ``N = 20`` or ``30`` within budgets the full profile can
  afford, so the test was moved to the pooled large sizes before any 10-seed data; the
  per-size scores are in ``measured["table"]``.)
* (2) bsuite's picture, in which epsilon-greedy DQN fails beyond small ``N`` (its bsuite score
  is near 0 on the sweep's sizes 10 to 50): epsilon-greedy's mean bsuite score over the sizes
  ``N >= 12`` (:data:`LARGE_N`; one stratum per size), ``< 0.5``. It fails when dithering beats
  its own ``2^N`` baseline in at least half the runs beyond small ``N``.

**Pilots** (CPU seconds on the shared 2-core machine). A timing pilot (one seed): about
1.7 to 3.4 ms per step for every contestant but ``doie-knownness`` at ``N = 8`` and 2.9 ms for
``vmi-counts`` at ``N = 30``. A second pilot of the final settings (unclipped, seeds 100 and
101, budgets 400, 400 and 300 at ``N = 8, 12, 20``): epsilon-greedy solved ``N = 8`` once
(episode 217) and nothing larger; ``bbe-cfn``, ``bbe-counts`` and ``vmi-counts`` solved
``N = 8`` in both seeds, ``vmi-cfn`` in one, none of the four ``N = 12`` or ``20``;
``doie-counts`` solved ``N = 8`` (59, 74), ``N = 12`` (139, 182) and ``N = 20`` once (296);
``doie-knownness`` ``N = 8`` (34, 72) and ``N = 12`` (147, 135). The budgets of the full
profile may well be too short for BBE and VMI beyond ``N = 8``, and claim (1) may then not
reproduce for them for want of episodes; that is stated, not tuned away.

**Power.** The pilots' two seeds give no usable spread. The statistic of (1) is a
difference of two means of 0/1 scores, 10 runs per size and three sizes; with epsilon-greedy
solving none, the percentile interval excludes 0 once the resampled contestant keeps at least one
solve with probability above 0.975, which takes about 4 solves among its 30 runs (4 in one size:
``0.6^10 = 0.006``; one in each of three: ``0.9^30 = 0.04``, not enough): a pooled solve rate of
0.2 gives at least 4 of 30 with probability 0.88. Where epsilon-greedy solves some runs too the
design needs correspondingly more. (2) needs epsilon-greedy's solve fraction to sit well
below 0.5; a true rate of 0.2 over the sizes pooled is excluded from ``>= 0.5`` with high
probability.

**Why fair at this scale.** bsuite's environment, sweep mapping and scoring code, bsuite's DQN
settings for every contestant, one bonus scale fixed by the rules' own normalisation, and sizes
up to 30, where dithering's ``2^N`` is astronomically beyond any budget. What it cannot show:
bsuite's 10,000 episodes and its sizes 32 to 50, or the thesis's own domains; a solve counted
here is a lower bound on bsuite's, so the comparison with its published picture (epsilon-greedy
failing beyond small ``N``, ``measured["bsuite_picture"]``) is of that direction only.
"""

from __future__ import annotations

import contextlib
import threading
import warnings
from collections.abc import Iterator
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from .base import Experiment, Verdict, register
from .stats import Criterion

__all__ = [
    "EXPERIMENT",
    "DeepSeaEnv",
    "ENV_NAME",
    "pandas_series_append",
    "bsuite_score",
    "configs",
    "run",
    "summarize",
    "rows",
]

#: The name under which :func:`run` registers :class:`DeepSeaEnv` in
#: :data:`deep.envs.ENVIRONMENTS`, for the duration of the call only.
ENV_NAME = "bsuite-deep-sea"
#: bsuite's sweep fixes the action mapping's seed for every size (``sweep.SETTINGS``).
MAPPING_SEED = 42
#: bsuite's solution threshold on the average of bad episodes, and its forgiveness.
THRESH, FORGIVENESS = 0.9, 100.0
#: Sizes and episode budgets of each profile (``episodes``: per size).
PROFILE_SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {"sizes": [4, 6], "episodes": {4: 40, 6: 40}, "learning_starts": 40,
              "large_n": 6},
    "full": {"sizes": [8, 12, 20, 30], "episodes": {8: 400, 12: 400, 20: 400, 30: 500},
             "learning_starts": 100, "large_n": 12},
}  # fmt: skip
#: The contestants: rule, novelty module, VMI's terminal variant.
CONTESTANTS: dict[str, dict[str, Any]] = {
    "egreedy": {"rule": "plain", "novelty": None},
    "bbe-cfn": {"rule": "bbe", "novelty": "cfn"},
    "bbe-counts": {"rule": "bbe", "novelty": "exact-counts"},
    "vmi-cfn": {"rule": "vmi", "novelty": "cfn"},
    "vmi-counts": {"rule": "vmi", "novelty": "exact-counts"},
    "vmi-counts-noopt": {"rule": "vmi", "novelty": "exact-counts",
                         "vmi_terminal": "no-optimism", "max_size": 12},
    "doie-counts": {"rule": "doie", "novelty": "counts"},
    "doie-knownness": {"rule": "doie", "novelty": "knownness", "max_size": 12},
}  # fmt: skip
#: The baseline and the optimistic contestants of the thesis that claim (1) tests.
BASELINE = "egreedy"
TESTED = ("bbe-cfn", "bbe-counts", "vmi-cfn", "vmi-counts", "doie-counts")
#: Novelty modules' options.
NOVELTY = {
    "cfn": {"hidden": [32], "lr": 1e-3, "batch_size": 32},
    "exact-counts": {},
    "counts": {"d0": 0.5},
    "knownness": {"d0": 0.1, "eps": 0.02, "method": "cdist"},
}
GAMMA = 0.99
KAPPA = 1.0
#: Targets are not clipped at ``V_MAX`` (module docstring, "Why no clipping").
CLIP = False
EPSILON = 0.05
#: "Beyond small N" for claim (2) in the full profile (the quick profile reads its larger size,
#: ``PROFILE_SETTINGS["quick"]["large_n"]``, to run the code path).
LARGE_N = 12
#: Seeds per cell of the full profile.
SEEDS_FULL = 10
#: Claim (1)'s test.
BEATS_DITHERING = Criterion(
    statistic=f"over the sizes N >= {LARGE_N}: the mean over sizes of the contestant's mean "
              f"bsuite score (score 1: solved within the budget) minus epsilon-greedy's (one "
              f"stratum per contestant and size)",
    threshold=0.0, direction=">", seeds=SEEDS_FULL,
    how_it_could_fail="the optimistic contestant solves DeepSea beyond small N in no more of "
                      "its runs than epsilon-greedy does",
    power="no usable pilot spread (two pilot seeds): 0/1 scores, 10 runs in each of 3 sizes; "
          "with epsilon-greedy at 0 the interval excludes 0 from about 4 solves in 30 runs, "
          "which a pooled solve rate of 0.2 reaches with probability 0.88",
)  # fmt: skip
#: Claim (2)'s test.
DITHERING_FAILS = Criterion(
    statistic=f"epsilon-greedy's mean bsuite score over the sizes N >= {LARGE_N} (one "
              f"stratum per size)",
    threshold=0.5, direction="<", seeds=SEEDS_FULL,
    how_it_could_fail="epsilon-greedy DQN beats its 2^N baseline in at least half its runs "
                      "beyond small N",
    power="no pilot spread: Bernoulli runs pooled over the large sizes (>= 30 runs); a true "
          "rate of 0.2 gives an interval below 0.5 with high probability",
)  # fmt: skip


# --------------------------------------------------------------------------------------------
# The adapter
# --------------------------------------------------------------------------------------------


class _Log:
    """What a run's environment reports, episode by episode: the return and bsuite's own
    cumulative ``total_bad_episodes`` (``bsuite_info()``) at the end of each episode."""

    def __init__(self, stop_when_solved: bool = False, max_episodes: int | None = None) -> None:
        self.returns: list[float] = []
        self.total_bad: list[int] = []
        self.denoised_return = 0.0
        self.stop_when_solved = stop_when_solved
        self.max_episodes = max_episodes
        self.solved_episode: int | None = None


class _Stop(Exception):
    """Raised by the environment's ``reset`` to end a run whose score is decided."""


_LOCAL = threading.local()


class DeepSeaEnv(gymnasium.Env):
    """bsuite's :class:`~bsuite.environments.deep_sea.DeepSea` as a gymnasium environment.

    Parameters
    ----------
    size : int
        ``N``, the grid's side (``>= 1``).
    mapping_seed : int
        The seed of bsuite's randomized action mapping (bsuite's sweep: 42).

    The observation is bsuite's ``(N, N)`` float32 grid flattened to ``(N^2,)``; the reward is
    bsuite's; ``terminated`` is bsuite's ``timestep.last()`` (every episode ends after ``N``
    steps, at a true terminal); ``truncated`` is always ``False``. ``info`` holds bsuite's
    ``bsuite_info()``. The dynamics are deterministic: ``reset(seed=...)`` seeds nothing bsuite
    uses (the mapping is fixed by ``mapping_seed``, as in bsuite).
    """

    metadata = {"render_modes": []}

    def __init__(self, size: int, mapping_seed: int = MAPPING_SEED) -> None:
        from bsuite.environments.deep_sea import DeepSea

        if isinstance(size, bool) or not isinstance(size, int) or size < 1:
            raise ValueError(f"size = {size!r} must be an integer >= 1")
        if isinstance(mapping_seed, bool) or not isinstance(mapping_seed, int):
            raise TypeError(f"mapping_seed must be an int, got {mapping_seed!r}")
        self.size = size
        self.env = DeepSea(size=size, deterministic=True, randomize_actions=True,
                           mapping_seed=mapping_seed)  # fmt: skip
        self.observation_space = spaces.Box(0.0, 1.0, (size * size,), np.float32)
        self.action_space = spaces.Discrete(2)
        self._log: _Log | None = getattr(_LOCAL, "log", None)
        self._return = 0.0
        self._running = False

    def v_max(self, gamma: float | None = None) -> float:
        """1: one reward of at most +1 per episode, every other reward at most 0."""
        return 1.0

    def _obs(self, timestep: Any) -> np.ndarray:
        return np.asarray(timestep.observation, dtype=np.float32).reshape(-1).copy()

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        log = self._log
        if log is not None and log.returns:
            if log.stop_when_solved and log.solved_episode is not None:
                raise _Stop
            if log.max_episodes is not None and len(log.returns) >= log.max_episodes:
                raise _Stop
        self._return, self._running = 0.0, True
        return self._obs(self.env.reset()), dict(self.env.bsuite_info())

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if not self._running:
            raise RuntimeError("the episode has ended (or never started): call reset() first")
        a = int(action)
        if a not in (0, 1):
            raise ValueError(f"action = {action!r} must be 0 or 1")
        ts = self.env.step(a)
        reward = float(ts.reward)
        self._return += reward
        terminated = bool(ts.last())
        info = dict(self.env.bsuite_info())
        if terminated:
            self._running = False
            log = self._log
            if log is not None:
                log.returns.append(self._return)
                log.total_bad.append(int(info["total_bad_episodes"]))
                log.denoised_return = float(info["denoised_return"])
                k = len(log.returns)
                if log.solved_episode is None and log.total_bad[-1] / k < THRESH:
                    log.solved_episode = k
        return self._obs(ts), reward, terminated, False, info

    def __repr__(self) -> str:
        return f"DeepSeaEnv(size={self.size})"


@contextlib.contextmanager
def _registered(log: _Log) -> Iterator[None]:
    """Register :data:`ENV_NAME` (:func:`deep.envs.registered`: reference-counted) and route
    this thread's environments to ``log``; the registry is as before once the last user
    leaves."""
    from deep.envs import registered

    with registered(ENV_NAME, DeepSeaEnv):
        _LOCAL.log = log
        try:
            yield
        finally:
            _LOCAL.log = None


# --------------------------------------------------------------------------------------------
# bsuite's scoring under pandas >= 2
# --------------------------------------------------------------------------------------------


def _series_append(self: Any, to_append: Any, ignore_index: bool = False,
                   verify_integrity: bool = False) -> Any:  # fmt: skip
    """pandas 1's ``Series.append``: ``pandas.concat([self, *to_append])``."""
    import pandas as pd

    others = list(to_append) if isinstance(to_append, (list, tuple)) else [to_append]
    return pd.concat([self, *others], ignore_index=ignore_index,
                     verify_integrity=verify_integrity)  # fmt: skip


_SHIM_LOCK = threading.Lock()


@contextlib.contextmanager
def pandas_series_append() -> Iterator[None]:
    """Provide ``pandas.Series.append`` (removed in pandas 2.0) as ``pandas.concat`` inside the
    block only, for bsuite 0.3.6's ``deep_sea.analysis.find_solution`` (``solved.append(
    unsolved)``); afterwards ``Series`` has no ``append`` again. A pandas that still has the
    method is left alone. Held under a lock: the patch is process-wide while it lasts."""
    import pandas as pd

    with _SHIM_LOCK:
        patched = not hasattr(pd.Series, "append")
        if patched:
            pd.Series.append = _series_append
        try:
            yield
        finally:
            if patched:
                del pd.Series.append


def _frame(sizes: list[int], total_bad: list[list[int]]) -> Any:
    """bsuite's logged columns (``episode``, ``total_bad_episodes``, ``size``), every episode."""
    import pandas as pd

    parts = [pd.DataFrame({"episode": np.arange(1, len(tb) + 1), "total_bad_episodes": tb,
                           "size": n}) for n, tb in zip(sizes, total_bad, strict=True)]  # fmt: skip
    return pd.concat(parts, ignore_index=True)


def bsuite_score(sizes: list[int], total_bad: list[list[int]]) -> dict[str, Any]:
    """bsuite's DeepSea score of one agent and seed over ``sizes``, by bsuite's own
    ``analysis.score`` (and per size ``analysis.score`` of that size alone, and
    ``find_solution``'s solve episode), from each size's cumulative ``total_bad_episodes``.

    Importing bsuite's analysis runs ``matplotlib.style.use("ggplot")`` (``bsuite.utils.
    plotting``) for the whole process; the import sits inside ``matplotlib.rc_context()``, so
    matplotlib's settings are as before afterwards (figures drawn later keep their look)."""
    import matplotlib

    with matplotlib.rc_context():
        from bsuite.experiments.deep_sea import analysis

    df = _frame(sizes, total_bad)
    with pandas_series_append(), warnings.catch_warnings():
        # pandas 3 deprecations raised in bsuite's analysis (its ``inplace=True`` calls)
        warnings.filterwarnings("ignore", module=r"bsuite\.experiments\.deep_sea\.analysis")
        overall = float(analysis.score(df, forgiveness=FORGIVENESS))
        sol = analysis.find_solution(df, merge=False, thresh=THRESH)
        per = {int(n): float(analysis.score(df[df["size"] == n], forgiveness=FORGIVENESS))
               for n in sizes}  # fmt: skip
    solved = {int(r["size"]): (int(r["episode"]) if bool(r["solved"]) else None)
              for _, r in sol.iterrows()}  # fmt: skip
    return {"score": overall, "per_size": per, "solved_episode": solved}


# --------------------------------------------------------------------------------------------
# Configurations and runs
# --------------------------------------------------------------------------------------------


def _dqn(profile: str, contestant: str, size: int, seed: int) -> dict[str, Any]:
    p = PROFILE_SETTINGS[profile]
    c = CONTESTANTS[contestant]
    steps = size * p["episodes"][size]
    novelty = c["novelty"]
    return {
        "env": ENV_NAME, "env_kwargs": {"size": size, "mapping_seed": MAPPING_SEED},
        "rule": c["rule"], "novelty": novelty,
        "novelty_kwargs": NOVELTY[novelty] if novelty else {},
        "kappa": KAPPA if c["rule"] in ("bbe", "vmi") else 0.0, "clip": CLIP,
        "vmi_terminal": c.get("vmi_terminal", "eq-6.3"),
        "steps": steps, "gamma": GAMMA, "lr": 1e-3, "batch_size": 32, "hidden": [50, 50],
        "buffer_size": 10_000, "learning_starts": p["learning_starts"], "train_every": 1,
        "target_every": 4, "double": False, "eps_start": EPSILON, "eps_end": EPSILON,
        "eps_decay": 1, "seed": seed,
    }  # fmt: skip


def configs(profile: str, seeds: int) -> list[dict[str, Any]]:
    """Every (contestant, size, seed) of ``profile``."""
    out = []
    for contestant in CONTESTANTS:
        for size in PROFILE_SETTINGS[profile]["sizes"]:
            if size > CONTESTANTS[contestant].get("max_size", size):
                continue
            for seed in range(seeds):
                out.append({
                    "id": f"{contestant}__n{size}__seed{seed}", "profile": profile,
                    "contestant": contestant, "size": size, "seed": seed,
                    "episodes": PROFILE_SETTINGS[profile]["episodes"][size],
                    "stop_when_solved": True,
                    "dqn": _dqn(profile, contestant, size, seed),
                })  # fmt: skip
    return out


def run(config: dict[str, Any]) -> dict[str, Any]:
    """Train one configuration (one torch thread) on bsuite's DeepSea until its budget of
    episodes, or until bsuite's solution criterion is met when ``config["stop_when_solved"]``;
    keep every episode's return and bsuite's ``total_bad_episodes``."""
    from deep.dqn import DQNConfig, train

    d = dict(config["dqn"])
    d["hidden"] = tuple(d["hidden"])
    if d["env"] != ENV_NAME:
        raise ValueError(f"config['dqn']['env'] = {d['env']!r} must be {ENV_NAME!r}")
    episodes = int(config["episodes"])
    size = int(d["env_kwargs"]["size"])
    if d["steps"] != size * episodes:
        raise ValueError(f"config['dqn']['steps'] = {d['steps']!r} must be size * episodes = "
                         f"{size * episodes}")  # fmt: skip
    log = _Log(stop_when_solved=bool(config["stop_when_solved"]), max_episodes=episodes)
    with _registered(log):
        cfg = DQNConfig(**d)
        with contextlib.suppress(_Stop):
            train(cfg)
    if len(log.returns) > episodes:
        raise RuntimeError(f"{len(log.returns)} episodes logged, budget {episodes}")
    success = [i + 1 for i, r in enumerate(log.returns) if r > 0.5]
    return {
        "config": config,
        "episode_returns": log.returns,
        "total_bad_episodes": log.total_bad,
        "denoised_return": log.denoised_return,
        "episodes_run": len(log.returns),
        "first_success_episode": success[0] if success else None,
        "solved_episode": log.solved_episode,
        "stopped_early": log.solved_episode is not None and len(log.returns) < episodes,
    }


# --------------------------------------------------------------------------------------------
# Summary
# --------------------------------------------------------------------------------------------


def _scores(records: list[dict[str, Any]]) -> dict[tuple[str, int], dict[str, Any]]:
    """bsuite's score of each (contestant, seed) over its sizes."""
    groups: dict[tuple[str, int], list[dict[str, Any]]] = {}
    for r in records:
        c = r["config"]
        groups.setdefault((c["contestant"], c["seed"]), []).append(r)
    out = {}
    for key, rs in groups.items():
        rs = sorted(rs, key=lambda r: r["config"]["size"])
        out[key] = bsuite_score([r["config"]["size"] for r in rs],
                                [r["total_bad_episodes"] for r in rs])  # fmt: skip
    return out


def _mean(xs: list[float]) -> float | None:
    return float(np.mean(xs)) if xs else None


def _mean_of_means(*xs: np.ndarray) -> float:
    return float(np.mean([np.mean(x) for x in xs]))


def summarize(records: list[dict[str, Any]], profile: str) -> dict[str, Any]:
    """Per (contestant, size): solve fraction, bsuite score, episodes to first success; per
    contestant bsuite's overall score; the verdicts of claims (1) and (2)."""
    scores = _scores(records)
    by_cell: dict[tuple[str, int], list[dict[str, Any]]] = {}
    for r in records:
        c = r["config"]
        by_cell.setdefault((c["contestant"], c["size"]), []).append(r)
    sizes = sorted({n for _, n in by_cell})
    contestants = [c for c in CONTESTANTS if any((c, n) in by_cell for n in sizes)]
    table: dict[str, list[dict[str, Any]]] = {}
    for name in contestants:
        table[name] = []
        for n in sizes:
            rs = by_cell.get((name, n), [])
            if not rs:
                continue
            per = [scores[(name, r["config"]["seed"])]["per_size"][n] for r in rs]
            firsts = [r["first_success_episode"] for r in rs]
            found = [f for f in firsts if f is not None]
            table[name].append({
                "size": n, "seeds": len(rs), "budget": rs[0]["config"]["episodes"],
                "dither_episodes": 2**n + FORGIVENESS,
                "bsuite_score": _mean(per),
                "solved_fraction": _mean([float(r["solved_episode"] is not None) for r in rs]),
                "success_fraction": _mean([float(f is not None) for f in firsts]),
                "median_first_success": float(np.median(found)) if found else None,
                "first_success_episodes": firsts,
                "solved_episodes": [r["solved_episode"] for r in rs],
            })  # fmt: skip
    overall = {name: {"mean": _mean([s["score"] for (c, _), s in scores.items() if c == name]),
                      "per_seed": [s["score"] for (c, _), s in sorted(scores.items())
                                   if c == name]}
               for name in contestants}  # fmt: skip

    def cell(name: str, n: int) -> np.ndarray:
        rs = sorted(by_cell.get((name, n), []), key=lambda r: r["config"]["seed"])
        return np.asarray([scores[(name, r["config"]["seed"])]["per_size"][n] for r in rs])

    measured: dict[str, Any] = {
        "sizes": sizes, "table": table, "bsuite_score": overall,
        "bsuite_picture": {
            "published": "bsuite (Osband et al. 2020), deep_sea: epsilon-greedy DQN fails "
                         "beyond small N (score near 0 on sizes 10 to 50 in 10,000 episodes); "
                         "the dashed 2^N line is dithering's",
            "here": {name: {str(row["size"]): row["bsuite_score"] for row in table[name]}
                     for name in contestants},
        },
    }  # fmt: skip
    noopt = {}
    for novelty in ("counts",):
        a, b = f"vmi-{novelty}", f"vmi-{novelty}-noopt"
        if a in table and b in table:
            noopt[novelty] = {str(ra["size"]): {"eq-6.3": ra["solved_fraction"],
                                                "no-optimism": rb["solved_fraction"]}
                              for ra, rb in zip(table[a], table[b], strict=False)}  # fmt: skip
    measured["vmi_terminal_solved_fraction"] = noopt
    verdicts = []
    large_n = PROFILE_SETTINGS[profile]["large_n"]
    large = [n for n in sizes if n >= large_n and (BASELINE, n) in by_cell]
    for name in TESTED:
        if not large or any((name, n) not in by_cell for n in large):
            continue
        mine, base = [cell(name, n) for n in large], [cell(BASELINE, n) for n in large]
        k = len(large)
        verdicts.append(Verdict.from_test(
            claim=f"optimism explores where dithering does not: {name} beats epsilon-greedy on "
                  f"DeepSea beyond small N (N >= {large_n})",
            reference="Sec. 2.2.1 (Figure 2.2), Sec. 2.3.4",
            result=BEATS_DITHERING.evaluate(
                mine + base, lambda *xs, k=k: _mean_of_means(*xs[:k]) - _mean_of_means(*xs[k:])),
            numbers={"sizes": large, "score": _mean_of_means(*mine),
                     "score_egreedy": _mean_of_means(*base),
                     "score_per_size": {str(n): float(m.mean()) for n, m in zip(large, mine,
                                                                                strict=True)},
                     "seeds": int(mine[0].size)},
        ).to_dict())  # fmt: skip
    if large:
        strata = [cell(BASELINE, n) for n in large]
        verdicts.append(Verdict.from_test(
            claim=f"epsilon-greedy DQN fails on DeepSea beyond small N (N >= {large_n}), as "
                  f"in bsuite's published picture",
            reference="Sec. 2.2.1; bsuite deep_sea baseline",
            result=DITHERING_FAILS.evaluate(strata, _mean_of_means),
            numbers={"sizes": large,
                     "score_per_size": {str(n): float(s.mean()) for n, s in zip(large, strata,
                                                                                strict=True)}},
        ).to_dict())  # fmt: skip
    return {"measured": measured, "verdicts": verdicts}


def rows(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per run."""
    return [{"contestant": r["config"]["contestant"], "size": r["config"]["size"],
             "seed": r["config"]["seed"], "budget": r["config"]["episodes"],
             "episodes_run": r["episodes_run"],
             "first_success_episode": r["first_success_episode"],
             "solved_episode": r["solved_episode"], "stopped_early": r["stopped_early"],
             "total_bad_episodes": r["total_bad_episodes"][-1] if r["total_bad_episodes"]
             else 0, "denoised_return": r["denoised_return"]} for r in records]  # fmt: skip


EXPERIMENT = register(Experiment(
    name="deep-sea",
    title="Optimism against dithering on bsuite's DeepSea, bsuite's score",
    claim="optimism explores where dithering does not: optimistic DQNs (BBE and VMI with CFN "
          "and exact counts, DOIE with knownness) solve DeepSea sizes where epsilon-greedy DQN "
          "fails beyond small N (Sec. 2.2.1, Figure 2.2; Sec. 2.3.4; bsuite's deep_sea)",
    criterion="95% intervals over 10 seeds of bsuite's per-size score: over the sizes "
              f"N >= {LARGE_N} each optimistic contestant's mean minus epsilon-greedy's > 0; "
              f"epsilon-greedy's mean over sizes N >= {LARGE_N} < 0.5",
    fairness="bsuite's own environment, mapping seed and scoring code; bsuite's DQN settings "
             "for every contestant; one untuned bonus scale; a truncated episode budget makes "
             "each score a lower bound of bsuite's 10,000-episode score",
    configs=configs, run=run, summarize=summarize, rows=rows,
    default_seeds={"quick": 1, "full": SEEDS_FULL},
))  # fmt: skip
