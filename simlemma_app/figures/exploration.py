r"""Exploration: learning curves and sample complexity of the tabular agents
(:func:`tabular.explore.sweep`), with the optimal policy's expected reward on the same axes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from tabular._validation import check_integer

from ._common import REFERENCE_STYLE, readonly

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

#: Per agent, in order: a line style and a marker (distinct even where curves coincide).
AGENT_LINESTYLES = ("-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1, 1, 1)))
AGENT_MARKERS = ("o", "s", "^", "D", "v", "x", "P", "*")

__all__ = [
    "ExplorationData",
    "exploration_data",
    "plot_exploration",
    "readable_number",
]


@dataclass(frozen=True, eq=False)
class ExplorationData:
    r"""Learning curves of :func:`tabular.explore.sweep`, mean and standard error over seeds.

    Attributes
    ----------
    envs, agents : tuple of str
    steps : int
        Steps per run.
    seeds : tuple of int
    replan : int or str or None
        Planning schedule of the model-based agents.
    checkpoints : (K,) ndarray
        Step counts ``t`` at which the curves are recorded (shared by every environment).
    reward_mean, reward_se : (N, A, K) ndarray
        Cumulative reward over the first ``t`` steps.
    oracle : (N, K) ndarray
        Expected cumulative reward of the optimal policy from the start distribution
        (:func:`tabular.metrics.oracle_expected_rewards`).
    sample_complexity_mean, sample_complexity_se : (N, A, K) ndarray
        Number of the first ``t`` steps at which the agent's policy was not
        ``epsilon``-optimal.
    epsilon : (N,) ndarray
        Accuracy of the sample complexity, ``0.1 max_s V*(s)`` per environment.
    """

    envs: tuple[str, ...]
    agents: tuple[str, ...]
    steps: int
    seeds: tuple[int, ...]
    replan: int | str | None
    checkpoints: np.ndarray
    reward_mean: np.ndarray
    reward_se: np.ndarray
    oracle: np.ndarray
    sample_complexity_mean: np.ndarray
    sample_complexity_se: np.ndarray
    epsilon: np.ndarray


#: Short names of the exploration environments in titles.
_ENV_TITLES = {"riverswim": "RiverSwim", "sixarms": "SixArms", "combolock": "chain (combo lock)"}


def exploration_data(
    envs: Sequence[str] = ("riverswim", "sixarms", "combolock"),
    agents: Sequence[str] = ("mbie", "mbie-eb", "vmi", "rmax"),
    *,
    steps: int = 5000,
    seeds: int | Sequence[int] = 5,
    replan: int | str | None = 10,
    n_jobs: int = 2,
) -> ExplorationData:
    r"""Run every agent on every environment (:func:`tabular.explore.sweep`, no files) and
    collect the curves of :func:`tabular.explore.learning_curves`.

    Defaults: RiverSwim, SixArms and the chain of thesis Figure 2.2 (``combolock``, 10 states)
    with their default agent parameters (:data:`tabular.explore.DEFAULT_AGENT_PARAMS`), MBIE,
    MBIE-EB, VMI and R-max, 5000 steps (Strehl & Littman's budget), seeds 0-4, replanning
    every 10 steps, two joblib workers (about 20 s on two cores). Runs are deterministic
    functions of their seeds, whatever ``n_jobs``.

    Returns
    -------
    ExplorationData
    """
    from tabular.explore import learning_curves, sweep

    env_names, agent_names = tuple(envs), tuple(agents)
    if not env_names:
        raise ValueError("envs must name at least one environment")
    n_steps = int(check_integer(steps, "steps", 1))
    if isinstance(seeds, (int, np.integer)) and not isinstance(seeds, bool):
        seed_list = tuple(range(int(check_integer(seeds, "seeds", 1))))
    else:
        seed_list = tuple(int(s) for s in check_integer(list(seeds), "seeds", 0))
    out: dict[str, list] = {k: [] for k in ("rm", "rs", "or", "sm", "ss", "eps")}
    checkpoints = None
    for env in env_names:
        res = sweep(env, list(agent_names), list(seed_list), n_steps, n_jobs=n_jobs,
                    replan=replan, progress=False)
        rew = learning_curves(res.records, "reward")
        sc = learning_curves(res.records, "sample_complexity")
        checkpoints = rew["steps"]
        out["rm"].append([rew["agents"][a][0] for a in agent_names])
        out["rs"].append([rew["agents"][a][1] for a in agent_names])
        out["or"].append(rew["oracle"])
        out["sm"].append([sc["agents"][a][0] for a in agent_names])
        out["ss"].append([sc["agents"][a][1] for a in agent_names])
        out["eps"].append(res.records[0].config["epsilon"])
    return ExplorationData(
        envs=env_names, agents=agent_names, steps=n_steps, seeds=seed_list, replan=replan,
        checkpoints=readonly(checkpoints), reward_mean=readonly(out["rm"]),
        reward_se=readonly(out["rs"]), oracle=readonly(out["or"]),
        sample_complexity_mean=readonly(out["sm"]), sample_complexity_se=readonly(out["ss"]),
        epsilon=readonly(out["eps"]),
    )


def readable_number(x: float) -> str:
    """``x`` for a title: ``1,681`` (an integer with thousands separators) from 100 up to a
    million, three significant digits below (``16.8``, ``2``, ``0.0123``), and mathtext
    powers of ten outside ``[0.001, 1e6)`` (``$1.68 \\times 10^{7}$``), never ``1.68e+03``."""
    x = float(x)
    if not np.isfinite(x):
        raise ValueError(f"x = {x!r} must be finite")
    size = abs(x)
    if size == 0 or 1e-3 <= size < 100:
        return f"{x:.3g}"
    if 100 <= size < 1e6:
        return f"{x:,.0f}"
    mantissa, exponent = f"{x:.2e}".split("e")
    return rf"${float(mantissa):.3g} \times 10^{{{int(exponent)}}}$"


def _band_title(seeds: int) -> str:
    """The legend title that says what the lines and the shaded bands are."""
    if seeds == 1:
        return "line: 1 seed (no band)"
    return f"line: mean over {seeds} seeds\nshaded: mean ± 1 standard error"


def plot_exploration(data: ExplorationData) -> Figure:
    """Plot :func:`exploration_data`: one column per environment. Top: cumulative reward
    (mean over seeds, shaded band mean +- one standard error over seeds, the legend says so)
    with the optimal policy's expected cumulative reward on the same axes (black dashed).
    Bottom: sample complexity (steps not epsilon-optimal so far, with the same band) and its
    trivial bound ``t`` (every step counted, dotted); epsilon is in the title
    (:func:`readable_number`)."""
    from matplotlib import colormaps
    from matplotlib.figure import Figure
    from matplotlib.ticker import EngFormatter

    cols = len(data.envs)
    fig = Figure(figsize=(4.6 * cols + 0.6, 7.6), layout="constrained")
    axes = fig.subplots(2, cols, squeeze=False)
    colors = colormaps["tab10"].colors
    x = data.checkpoints
    for j, env in enumerate(data.envs):
        top, bottom = axes[0, j], axes[1, j]
        for k, agent in enumerate(data.agents):
            c = colors[k % len(colors)]
            # a line style and a marker each, so an agent drawn under another stays visible
            style = {"linestyle": AGENT_LINESTYLES[k % len(AGENT_LINESTYLES)],
                     "marker": AGENT_MARKERS[k % len(AGENT_MARKERS)],
                     "markevery": max(1, len(x) // 8) + k, "markersize": 5}  # fmt: skip
            for ax, mean, se in (
                (top, data.reward_mean[j, k], data.reward_se[j, k]),
                (bottom, data.sample_complexity_mean[j, k], data.sample_complexity_se[j, k]),
            ):
                ax.plot(x, mean, color=c, label=agent, **style)
                ax.fill_between(x, mean - se, mean + se, color=c, alpha=0.2, linewidth=0)
        top.plot(x, data.oracle[j], color="black", linestyle="--", label="optimal policy")
        bottom.plot(x, x, label=r"every step ($t$)", **REFERENCE_STYLE)
        title = _ENV_TITLES.get(env, env)
        top.set_title(f"{title}: cumulative reward ({len(data.seeds)} seeds)")
        top.set_ylabel("cumulative reward")
        bottom.set_title(rf"{title}: sample complexity ($\epsilon$ = "
                         f"{readable_number(data.epsilon[j])})")
        bottom.set_ylabel(r"steps not $\epsilon$-optimal")
        top.yaxis.set_major_formatter(EngFormatter())
        for ax in (top, bottom):
            ax.set_xlabel("step t")
        for ax in (top, bottom):
            ax.legend(loc="upper left", fontsize="small", title=_band_title(len(data.seeds)),
                      title_fontsize="small", alignment="left")
    return fig
