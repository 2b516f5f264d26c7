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

**Pass criteria** (chosen from the text before running; numbers in the summary):

* (b) for each novelty module with clipping on (the thesis's setting): the largest kappa at
  which a rule keeps at least half of its best return over the grid, ``kappa_half``; reproduced
  when ``kappa_half(VMI) >= 10 kappa_half(BBE)`` (the thesis's "10x"). The same is reported with
  clipping off.
* (a) at the smallest kappa of the grid the two rules' returns differ by at most a quarter of
  the larger best return (per module, clipping on).
* (c) with clipping off, every VMI run has ``max Q / V_MAX <= 1.05`` and BBE at the largest
  kappa exceeds it (``max Q / V_MAX > 1.05``), for each module.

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

__all__ = ["EXPERIMENT", "configs", "run", "summarize", "rows"]

#: Sizes of each profile.
PROFILE_SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {"n": 5, "steps": 1200, "kappas": [0.1, 10.0, 1000.0]},
    "full": {"n": 6, "steps": 2000,
             "kappas": [0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 1000.0]},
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


def kappa_half(curve: dict[float, float]) -> tuple[float | None, float]:
    """``(largest kappa whose return >= HALF * best, best)``; ``None`` when the best return is
    not positive (the rule never learned at any kappa)."""
    best = max(curve.values())
    if not best > 0:
        return None, best
    return max(k for k, v in curve.items() if v >= HALF * best), best


def summarize(records: list[dict[str, Any]], profile: str) -> dict[str, Any]:
    """Return curves over kappa, ``kappa_half`` per arm, and the three verdicts."""
    cells = _cells(records)
    kappas = sorted({k[3] for k in cells})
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
    measured: dict[str, Any] = {"curves": curves, "kappa_half": {}}
    for (novelty, rule, clip), (kh, best) in halves.items():
        measured["kappa_half"][f"{novelty}/{rule}/{'clip' if clip else 'noclip'}"] = {
            "kappa_half": kh, "best_return": best}
    for novelty in NOVELTY:
        for clip in (True, False):
            if (novelty, "vmi", clip) not in halves or (novelty, "bbe", clip) not in halves:
                continue
            kv, bv = halves[(novelty, "vmi", clip)]
            kb, bb = halves[(novelty, "bbe", clip)]
            ratio = (kv / kb) if (kv is not None and kb is not None) else None
            bbe_collapsed = kb is not None and kb < kappas[-1]
            verdicts.append(Verdict(
                claim=f"VMI keeps learning at >= 10x the bonus scale at which BBE collapses "
                      f"({novelty}, clipping {'on' if clip else 'off'})",
                reference="Sec. 6.3, Figure 6.1" + (" (footnote 3: clipped)" if clip else ""),
                criterion="kappa_half(VMI) >= 10 kappa_half(BBE), kappa_half = the largest "
                          "kappa keeping >= half of the rule's best return",
                passed=ratio is not None and ratio >= RATIO,
                numbers={"kappa_half_vmi": kv, "kappa_half_bbe": kb, "ratio": ratio,
                         "best_return_vmi": bv, "best_return_bbe": bb,
                         "bbe_collapsed_within_grid": bbe_collapsed,
                         "largest_kappa": kappas[-1]},
            ).to_dict())  # fmt: skip
        if (novelty, "vmi", True) in halves:
            k0 = kappas[0]
            rv = cells[(novelty, "vmi", True, k0)]["return"]
            rb = cells[(novelty, "bbe", True, k0)]["return"]
            scale = max(halves[(novelty, "vmi", True)][1], halves[(novelty, "bbe", True)][1])
            verdicts.append(Verdict(
                claim=f"BBE and VMI track each other closely at small kappa ({novelty})",
                reference="Sec. 6.3",
                criterion="at the smallest kappa, |return(VMI) - return(BBE)| <= 0.25 x the "
                          "larger best return (clipping on)",
                passed=bool(scale > 0 and abs(rv - rb) <= 0.25 * scale),
                numbers={"kappa": k0, "return_vmi": rv, "return_bbe": rb,
                         "larger_best_return": scale},
            ).to_dict())  # fmt: skip
        vmi_q = [cells[(novelty, "vmi", False, k)]["max_q_over_v_max"] for k in kappas
                 if (novelty, "vmi", False, k) in cells]  # fmt: skip
        if vmi_q:
            bbe_top = cells[(novelty, "bbe", False, kappas[-1])]["max_q_over_v_max"]
            verdicts.append(Verdict(
                claim=f"VMI's values stay at most V_MAX without clipping, BBE's exceed it at "
                      f"large kappa ({novelty})",
                reference="Eq. 6.4-6.5, Sec. 6.2.2",
                criterion=f"max over VMI runs of max Q / V_MAX <= {BOUND_TOL} and BBE's at the "
                          f"largest kappa > {BOUND_TOL} (clipping off)",
                passed=bool(max(vmi_q) <= BOUND_TOL and bbe_top > BOUND_TOL),
                numbers={"vmi_max_q_over_v_max": max(vmi_q), "bbe_max_q_over_v_max_at_top":
                         bbe_top, "largest_kappa": kappas[-1]},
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
    criterion="kappa_half(VMI) >= 10 kappa_half(BBE) with clipping on, per novelty module; "
              "returns within a quarter of the best at the smallest kappa; max Q / V_MAX <= "
              "1.05 for VMI and > 1.05 for BBE at the largest kappa without clipping",
    fairness="a sparse-reward chain (thesis Fig. 2.2) with one-hot inputs has the claim's "
             "ingredients (a bonus that can swamp the reward, bootstrapping through a network) "
             "at a scale that runs in minutes; the 10x ratio and the half-return collapse "
             "threshold are the thesis's own",
    configs=configs, run=run, summarize=summarize, rows=rows,
    default_seeds={"quick": 1, "full": 3},
))  # fmt: skip
