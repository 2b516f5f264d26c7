r"""``vmi-vs-bbe``: V_MAX Interpolation against bonus-based exploration over bonus scales
(thesis Sec. 6.3, Figure 6.1; Eq. 2.7, 6.4-6.5; footnote 3 of chapter 6).

**The thesis's claims.** (a) "performance of both algorithms track each other closely for small
kappa scales"; (b) "VMI successfully learns for a much larger range of bonus scales than BBE,
successfully learning at 10x the value of kappa with which BBE training collapses" (Figure 6.1,
both with Q targets clipped at V_MAX, footnote 3); (c) VMI's targets interpolate towards V_MAX
with a weight clipped to [0, 1] (Eq. 6.4-6.5), so its values stay at most V_MAX without any
clipping, where BBE's grow with kappa (Sec. 6.2.2).

**The setting here.** The DQN of :mod:`deep.dqn` on the combination lock of thesis Figure 2.2
with one-hot observations (``n`` states; *right* ``n - 1`` times to reach the large reward 1 per
step, *up* back to the start with 0.01: a sparse reward with a distractor), episodes of
``4 n`` steps, ``gamma = 0.9`` (``V_MAX = 10``), for the two rules with the same novelty module:
exact counts (``B = 1 / sqrt(N(s, a))``, the tabular analogue of the thesis's discretised counts)
and a learned one (CFN, chapter 3, a small MLP); kappa on a log grid over three decades and
more; clipping at V_MAX off and on. Acting is greedy up to a fixed ``epsilon = 0.05`` (the
optimism is the exploration). One DQN update per environment step: Adam moves the weights by
about the learning rate per update whatever the size of the TD error, so with the usual one
update per four steps the values of these short runs cannot follow large targets at all, and
the effect under test (targets that grow with kappa) would be hidden by the run length. The
return of a run is Figure 6.1's: the mean return over all the episodes of training ("average
return throughout training, as opposed to a final score").

**Pass criteria** (pre-registered tests, :mod:`deep.validate.stats`; chosen from the text
before the 10-seed runs; numbers in the summary):

* (b) for each novelty module, clipping on (the thesis's setting) and off: ``kappa_half``, the
  largest kappa of the grid at which a rule's mean return over seeds keeps at least half of its
  best mean return over the grid. The statistic is ``log10(kappa_half(VMI) / kappa_half(BBE))``
  (:data:`RANGE`), its 95% interval from the stratified bootstrap with one stratum per (rule,
  kappa) cell, so each resample recomputes both curves, both bests and both ``kappa_half``.
  Reproduced when the whole interval is at least 1 (the thesis's "10x"); it fails when VMI
  collapses within a decade of BBE's collapse, or BBE does not collapse below the grid's top
  decade. A rule whose best mean return is not positive (it never learned) gets ``kappa_half``
  half a decade below the grid.
* (a) per module, clipping on: at every *small* kappa (:data:`SMALL_KAPPA`: at most 1, where
  a first visit's bonus is at most the largest reward per step, so the bonus is on the
  reward's scale and the two rules' targets differ), the two rules' returns differ by less
  than a quarter of the optimal policy's episode return (:func:`optimal_return`, from the
  task's model, not from the data). Both rules of one seed share the network's initialisation
  and the environment's seed, so the test is paired: one stratum per small kappa holding the
  per-seed differences ``return(VMI) - return(BBE)``, the statistic ``max_k |mean_k| /
  optimal_return`` (:data:`TRACKING`) and the criterion ``< 0.25``. It fails when, at a kappa
  where the bonus matters, the interpolation and the additive bonus lead to returns a quarter
  of the achievable return apart. (Before, this was read at kappa = 0.1 alone, where both are
  plain DQN and the test could not fail.)
* (c) with clipping off, every VMI run has ``max Q / V_MAX <= 1.05`` (:data:`BOUND_TOL`). A
  bound is refuted by one run, so this is the worst case over all runs, not an interval. BBE's
  largest ``max Q / V_MAX`` is reported beside it, not tested: with a bonus of ``kappa`` per
  step its values above ``V_MAX`` at large kappa follow from the target's arithmetic.

**The kappa grid** stops where VMI's weight can still vary: ``w = clip(kappa B / (gamma
V_MAX), 0, 1)`` with ``B = 1 / sqrt(N)`` and ``N`` at most the run's length, so every pair's
weight is 1 once ``kappa >= gamma V_MAX sqrt(N_max)``, about 400 at 2,000 steps and lower
for the pairs actually visited; a kappa of 1,000 said nothing about VMI and is gone. The grid
is the half-decades from 0.1 to 100.

**Seeds and power.** The full profile runs 10 seeds per cell. From the 3-seed pilot (the
records committed before these criteria): the per-seed return of a cell has a standard
deviation up to 7.8 (learning is all or nothing per seed), so a cell's mean near the collapse
threshold moves by about a grid point between resamples, and (b) can come out inconclusive
when a rule's collapse edge is within a grid point of the 10x ratio; the paired differences
of (a) have a standard deviation up to 1.0, so 10 seeds detect a mean difference of about
0.9 return units (:func:`deep.validate.stats.minimum_detectable_effect`, one-sample form),
far below the criterion's 0.25 x 19 = 4.75.

**VMI at terminal transitions** (:data:`deep.targets.VMI_TERMINALS`): the combination lock is
a continuing task (no transition terminates), so the two variants give the same runs here and
only the default (Eq. 6.3's derivation) is run.

**Why fair at this scale.** The chain has the ingredients of the thesis's claim (a sparse reward
behind an exploration problem, a bonus that can swamp the reward, bootstrapped targets through
a network) and none of its scale; a factor of 10 on a grid of half-decades is the thesis's own
ratio, measurable here; "half of its best return" is the usual collapse threshold of sweeps like
Figure 6.1. What this cannot show: the continuous-control domains, the network sizes, or the
thousands of episodes of the thesis; a verdict here is about the rules, at small scale.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .base import Experiment, Verdict, register
from .stats import Criterion

__all__ = ["EXPERIMENT", "configs", "run", "summarize", "rows"]

#: Sizes of each profile.
PROFILE_SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {"n": 5, "steps": 1200, "kappas": [0.1, 1.0, 100.0]},
    "full": {"n": 6, "steps": 2000, "kappas": [0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0]},
}  # fmt: skip
NOVELTY = {
    "exact-counts": {},
    "cfn": {"hidden": [32], "lr": 1e-3, "batch_size": 32},
}
RULES = ("bbe", "vmi")
GAMMA = 0.9
#: The collapse threshold (a fraction of the best return) and the thesis's ratio.
HALF, RATIO = 0.5, 10.0
#: Boundedness tolerance of max Q / V_MAX (network error around the exact bound 1).
BOUND_TOL = 1.05
#: "Small" bonus scales for claim (a): a first visit's bonus ``kappa`` at most the largest
#: reward per step (1).
SMALL_KAPPA = 1.0
#: The tracking tolerance of claim (a), a fraction of the optimal episode return.
TRACK = 0.25
#: Seeds per cell of the full profile.
SEEDS_FULL = 10
#: Claim (b)'s test: the bonus-scale range, in decades.
RANGE = Criterion(
    statistic="log10(kappa_half(VMI) / kappa_half(BBE)) from the cells' mean returns",
    threshold=math.log10(RATIO), direction=">=", seeds=SEEDS_FULL,
    how_it_could_fail="VMI's return collapses within a decade of the kappa at which BBE's "
                      "does, or BBE keeps half its best return up to the grid's top decade",
    power="pilot (3 seeds) per-seed return sd up to 7.8 in a cell: a cell near half the best "
          "return moves about one half-decade grid point between resamples",
)  # fmt: skip
#: Claim (a)'s test: the paired return differences at small kappa.
TRACKING = Criterion(
    statistic="max over kappa <= 1 of |mean over seeds of return(VMI) - return(BBE)| / "
              "optimal episode return (paired by seed, clipping on)",
    threshold=TRACK, direction="<", seeds=SEEDS_FULL,
    how_it_could_fail="at a bonus scale on the reward's scale (kappa <= 1) VMI's interpolation "
                      "and BBE's additive bonus give returns a quarter of the optimal return "
                      "apart",
    power="pilot (3 seeds) sd of a paired difference up to 1.0: 10 seeds detect a mean "
          "difference of about 0.9 return units (0.05 of the optimal return 19)",
)  # fmt: skip


def _dqn(profile: str, rule: str, novelty: str, kappa: float, clip: bool, seed: int) -> dict:
    p = PROFILE_SETTINGS[profile]
    n = p["n"]
    return {
        "env": "combolock", "env_kwargs": {"n": n, "max_steps": 4 * n}, "rule": rule,
        "novelty": novelty, "novelty_kwargs": NOVELTY[novelty], "kappa": kappa, "clip": clip,
        "steps": p["steps"], "gamma": GAMMA, "lr": 1e-3, "batch_size": 32, "hidden": [32],
        "buffer_size": p["steps"], "learning_starts": 100, "target_every": 100, "train_every": 1,
        "eps_start": 0.05, "eps_end": 0.05, "eps_decay": 1, "seed": seed,
    }  # fmt: skip


def configs(profile: str, seeds: int) -> list[dict[str, Any]]:
    """Every (module, rule, clip, kappa, seed) of ``profile``."""
    out = []
    for novelty in NOVELTY:
        for rule in RULES:
            for clip in (False, True):
                for kappa in PROFILE_SETTINGS[profile]["kappas"]:
                    for seed in range(seeds):
                        out.append({
                            "id": f"{novelty}__{rule}__{'clip' if clip else 'noclip'}__"
                                  f"kappa{kappa:g}__seed{seed}",
                            "profile": profile, "novelty": novelty, "rule": rule,
                            "clip": clip, "kappa": kappa, "seed": seed,
                            "dqn": _dqn(profile, rule, novelty, kappa, clip, seed),
                        })  # fmt: skip
    return out


def run(config: dict[str, Any]) -> dict[str, Any]:
    """Train one configuration (one torch thread) and keep what the summary needs."""
    from deep.dqn import DQNConfig, train

    d = dict(config["dqn"])
    d["hidden"] = tuple(d["hidden"])
    rec = train(DQNConfig(**d))
    returns = [float(r) for r in rec.episode_returns]
    return {
        "config": config,
        "episode_returns": returns,
        "episode_end_steps": list(rec.episode_end_steps),
        "mean_return": float(np.mean(returns)) if returns else 0.0,
        "max_q_over_v_max": float(rec.max_q_over_v_max),
        "bonus_mean": float(rec.bonus_mean),
        "v_max": float(rec.v_max),
    }


def _cells(records: list[dict[str, Any]]) -> dict[tuple, dict[str, Any]]:
    """Per (novelty, rule, clip, kappa): the mean and standard error of the return over seeds,
    and the largest max Q / V_MAX."""
    groups: dict[tuple, list[dict[str, Any]]] = {}
    for r in records:
        c = r["config"]
        groups.setdefault((c["novelty"], c["rule"], c["clip"], c["kappa"]), []).append(r)
    out = {}
    for key, rs in groups.items():
        ret = np.array([r["mean_return"] for r in rs])
        se = float(ret.std(ddof=1) / math.sqrt(len(ret))) if len(ret) > 1 else 0.0
        out[key] = {"return": float(ret.mean()), "se": se, "seeds": len(rs),
                    "max_q_over_v_max": float(max(r["max_q_over_v_max"] for r in rs))}  # fmt: skip
    return out


def optimal_return(n: int, max_steps: int) -> float:
    """The episode return of an optimal policy of the combination lock of ``n`` states over
    ``max_steps`` steps (undiscounted, from the start): backward induction on its model
    (:class:`tabular.envs.CombinationLock`)."""
    from tabular.envs import CombinationLock

    env = CombinationLock(n=n, gamma=GAMMA)
    P, R = env.model.P, env.model.R
    v = np.zeros(P.shape[0])
    for _ in range(max_steps):
        v = np.max(R + P @ v, axis=1)
    return float(env.start_dist @ v)


def kappa_half(curve: dict[float, float]) -> tuple[float | None, float]:
    """``(largest kappa whose return >= HALF * best, best)``; ``None`` when the best return is
    not positive (the rule never learned at any kappa)."""
    best = max(curve.values())
    if not best > 0:
        return None, best
    return max(k for k, v in curve.items() if v >= HALF * best), best


def _by_seed(records: list[dict[str, Any]]) -> dict[tuple, dict[int, float]]:
    """Per (novelty, rule, clip, kappa): the mean return of each seed."""
    out: dict[tuple, dict[int, float]] = {}
    for r in records:
        c = r["config"]
        key = (c["novelty"], c["rule"], c["clip"], c["kappa"])
        out.setdefault(key, {})[c["seed"]] = r["mean_return"]
    return out


def _log_range(kappas: list[float]):
    """Claim (b)'s statistic on the strata ``[VMI cell per kappa..., BBE cell per kappa...]``."""
    floor = kappas[0] / math.sqrt(10.0)  # a rule that never learned: below the grid

    def stat(*cells: np.ndarray) -> float:
        k = len(kappas)
        halves = []
        for part in (cells[:k], cells[k:]):
            kh, _ = kappa_half({kap: float(np.mean(x)) for kap, x in zip(kappas, part,
                                                                          strict=True)})
            halves.append(floor if kh is None else kh)
        return round(math.log10(halves[0] / halves[1]), 9)

    return stat


def _tracking(scale: float):
    """Claim (a)'s statistic on one stratum of paired differences per small kappa."""

    def stat(*diffs: np.ndarray) -> float:
        return float(max(abs(float(np.mean(d))) for d in diffs)) / scale

    return stat


def summarize(records: list[dict[str, Any]], profile: str) -> dict[str, Any]:
    """Return curves over kappa, ``kappa_half`` per arm, and the verdicts of claims (b), (a)
    and (c) (module docstring)."""
    cells = _cells(records)
    seeds = _by_seed(records)
    kappas = sorted({k[3] for k in cells})
    p = PROFILE_SETTINGS[profile]
    opt = optimal_return(p["n"], 4 * p["n"])
    curves: dict[str, Any] = {}
    halves: dict[tuple, tuple[float | None, float]] = {}
    for novelty in NOVELTY:
        for clip in (False, True):
            for rule in RULES:
                curve = {k: cells[(novelty, rule, clip, k)]["return"] for k in kappas
                         if (novelty, rule, clip, k) in cells}  # fmt: skip
                if not curve:
                    continue
                halves[(novelty, rule, clip)] = kappa_half(curve)
                curves[f"{novelty}/{rule}/{'clip' if clip else 'noclip'}"] = [
                    {"kappa": k, **cells[(novelty, rule, clip, k)]} for k in sorted(curve)
                ]
    verdicts = []
    measured: dict[str, Any] = {"curves": curves, "kappa_half": {}, "optimal_return": opt}
    for (novelty, rule, clip), (kh, best) in halves.items():
        measured["kappa_half"][f"{novelty}/{rule}/{'clip' if clip else 'noclip'}"] = {
            "kappa_half": kh, "best_return": best}

    def strata(novelty: str, rule: str, clip: bool) -> list[np.ndarray]:
        return [np.asarray([v for _, v in sorted(seeds[(novelty, rule, clip, k)].items())])
                for k in kappas]  # fmt: skip

    for novelty in NOVELTY:
        for clip in (True, False):
            if (novelty, "vmi", clip) not in halves or (novelty, "bbe", clip) not in halves:
                continue
            kv, bv = halves[(novelty, "vmi", clip)]
            kb, bb = halves[(novelty, "bbe", clip)]
            result = RANGE.evaluate(strata(novelty, "vmi", clip) + strata(novelty, "bbe", clip),
                                    _log_range(kappas))  # fmt: skip
            verdicts.append(Verdict.from_test(
                claim=f"VMI keeps learning at >= 10x the bonus scale at which BBE collapses "
                      f"({novelty}, clipping {'on' if clip else 'off'})",
                reference="Sec. 6.3, Figure 6.1" + (" (footnote 3: clipped)" if clip else ""),
                result=result,
                numbers={"kappa_half_vmi": kv, "kappa_half_bbe": kb,
                         "ratio": (kv / kb) if (kv is not None and kb is not None) else None,
                         "best_return_vmi": bv, "best_return_bbe": bb,
                         "bbe_collapsed_within_grid": kb is not None and kb < kappas[-1],
                         "largest_kappa": kappas[-1]},
            ).to_dict())  # fmt: skip
        small = [k for k in kappas if k <= SMALL_KAPPA]
        if (novelty, "vmi", True) in halves and small:
            diffs, numbers = [], {"kappas": small, "optimal_return": opt, "mean_difference": {}}
            for k in small:
                v, b = seeds[(novelty, "vmi", True, k)], seeds[(novelty, "bbe", True, k)]
                common = sorted(set(v) & set(b))
                d = np.asarray([v[s] - b[s] for s in common])
                diffs.append(d)
                numbers["mean_difference"][f"{k:g}"] = float(d.mean())
            verdicts.append(Verdict.from_test(
                claim=f"BBE and VMI track each other closely at small kappa ({novelty})",
                reference="Sec. 6.3",
                result=TRACKING.evaluate(diffs, _tracking(opt)),
                numbers=numbers,
            ).to_dict())  # fmt: skip
        vmi_q = [cells[(novelty, "vmi", False, k)]["max_q_over_v_max"] for k in kappas
                 if (novelty, "vmi", False, k) in cells]  # fmt: skip
        if vmi_q:
            bbe_q = [cells[(novelty, "bbe", False, k)]["max_q_over_v_max"] for k in kappas
                     if (novelty, "bbe", False, k) in cells]  # fmt: skip
            verdicts.append(Verdict(
                claim=f"VMI's values stay at most V_MAX without clipping ({novelty})",
                reference="Eq. 6.4-6.5, Sec. 6.2.2",
                criterion=f"in every VMI run without clipping (a bound: the worst case, no "
                          f"interval) max Q / V_MAX <= {BOUND_TOL}; fails if one run is above "
                          f"(BBE's largest is reported, not tested)",
                passed=bool(max(vmi_q) <= BOUND_TOL),
                numbers={"vmi_max_q_over_v_max": max(vmi_q),
                         "bbe_max_q_over_v_max": max(bbe_q) if bbe_q else None,
                         "largest_kappa": kappas[-1]},
            ).to_dict())  # fmt: skip
    return {"measured": measured, "verdicts": verdicts}


def rows(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per run."""
    return [{"novelty": r["config"]["novelty"], "rule": r["config"]["rule"],
             "clip": r["config"]["clip"], "kappa": r["config"]["kappa"],
             "seed": r["config"]["seed"], "episodes": len(r["episode_returns"]),
             "mean_return": r["mean_return"], "max_q_over_v_max": r["max_q_over_v_max"],
             "bonus_mean": r["bonus_mean"]} for r in records]  # fmt: skip


EXPERIMENT = register(Experiment(
    name="vmi-vs-bbe",
    title="VMI vs BBE over bonus scales (Figure 6.1 analog)",
    claim="VMI learns over a much larger range of bonus scales than BBE (10x the kappa at "
          "which BBE collapses); the two track each other at small kappa; VMI's values stay "
          "at most V_MAX (Sec. 6.3, Figure 6.1; Eq. 6.4-6.5)",
    criterion="95% intervals over 10 seeds: log10(kappa_half(VMI) / kappa_half(BBE)) >= 1 "
              "per novelty module and clipping; at every kappa <= 1 the paired return "
              "difference below a quarter of the optimal return; every VMI run without "
              "clipping has max Q / V_MAX <= 1.05",
    fairness="a sparse-reward chain (thesis Fig. 2.2) with one-hot inputs has the claim's "
             "ingredients (a bonus that can swamp the reward, bootstrapping through a network) "
             "at a scale that runs in minutes; the 10x ratio and the half-return collapse "
             "threshold are the thesis's own",
    configs=configs, run=run, summarize=summarize, rows=rows,
    default_seeds={"quick": 1, "full": SEEDS_FULL},
))  # fmt: skip
