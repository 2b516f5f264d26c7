r"""``cfn-counts``: does CFN's bonus track :math:`1/\sqrt{N(s)}`? (thesis Figs. 3.2, 3.3, A.3,
A.4; Sec. 3.2.1, 3.2.2, appendix A.5.2-A.5.3).

**Setting.** The visual gridworld (:class:`deep.envs.VisualGridworld`: image observations, 2 x 2
pixels per cell as in A.3, start bottom-left, episodes of ``4 size`` steps) explored by a
*fixed* policy: uniform random actions from ``numpy.random.default_rng((seed, 1))``. The policy
is the confounder A.5.1 removes the same way ("all interaction is performed with a random
policy, and only the bonus modules are trained"), so every variant of a seed sees the *same*
trajectory. The states observed are those the agent acts in (Algorithm 1, lines 12-15: ``s_t``;
a terminal goal state is not observed), one per interaction, each followed by one training step
of the module (A.4.2: CFN update period 1; A.5.1: "one training step per interaction"). At each
checkpoint the record keeps, for **every** state, its true count ``N(s)`` so far and the
module's current bonus (:meth:`deep.novelty.base.NoveltyModule.bonus` on the rendered state),
so every metric below can be recomputed from the records alone.

**Variants** (:data:`VARIANTS`): full CFN (random prior, prioritized sampling, Eq. 3.5); without
the prior; without prioritization; without either (Fig. 3.3 / A.4); with zero coin labels
(A.5.2, Fig. A.3: prior and prioritization kept, labels :math:`\{0\}^d`); and RND (Burda et al.
2019), the Fig. 3.2 baseline. Same network (an MLP, :data:`NETWORK`), optimiser, batch size and
seed for all, so the CFN variants of a seed start from the same weights.

**Metrics** (pure functions of a checkpoint's ``counts`` and ``bonus``, over the visited
states, ``N(s) >= 1``, as Fig. 3.3's caption averages "over all visited states"):
:func:`pearson` correlation with :math:`1/\sqrt N`; the mean squared error :func:`mse` (Fig. 3.3's
vertical axis); the MSE after the best least-squares affine map ``a B + b`` of the bonus onto
:math:`1/\sqrt N` (:func:`affine_fit`); and, by count bucket ``[2^k, 2^{k+1})``, the mean bonus,
mean target and MSE (:func:`bucket_metrics`, Fig. A.4's view of the low-count regime).

**RND.** RND's bonus is a prediction error, not a pseudocount on the scale of
:math:`1/\sqrt N`, so its raw MSE means nothing; it is compared by correlation (invariant to
any positive affine rescaling, so also to the reward normalisation of C.4.6) and by the MSE
after the best affine fit, which is an *oracle* calibration that only favours RND. RND's bonus
comes in two forms: the mean squared error of Burda et al.'s code (the module default) and the
L2 distance of the thesis's C.4.6; both are computed from the same trained networks
(``l2 = sqrt(k * mse)``, ``k`` the output width) and reported as the series ``rnd`` and
``rnd-l2``. Claim 1 compares CFN with the **better** of the two, again in RND's favour.

**Claims, statistics and criteria** (pre-registered: the :class:`~deep.validate.stats.Criterion`
constants :data:`CLAIM1`, :data:`CLAIM2`, :data:`CLAIM3`, fixed before the 10-seed run and
never tuned to pass; every metric is taken at the final checkpoint):

1. *Fig. 3.2, Sec. 3.2.1: "CFN is able to predict the count-based exploration bonus with high
   accuracy, PixelCNN and RND are not."* Statistic: :math:`\min(\bar r_{CFN} - 0.8,\;
   \overline{r_{CFN} - r_{RND}})`, ``r`` the correlation with :math:`1/\sqrt N`, bars means
   over seeds, and per seed :math:`r_{RND}` the larger of its two forms' correlations (more
   generous to RND than picking one form for all seeds). Reproduced when the interval lies
   above 0: both halves of the sentence at once, in one statistic (the minimum), so one
   interval decides and no multiplicity has to be handled. Why 0.8
   (:data:`HIGH_CORRELATION`): the exact fixed point of Eq. 3.3 (the mean of the ``n`` coin
   vectors, no function approximation) already carries the coin noise of Eq. 3.4 (relative
   standard deviation about :math:`\sqrt{2/d}/2 \approx 0.16` at ``d = 20``, appendix A.1),
   which caps the attainable correlation a little below 1; that ceiling is computed from the
   same counts and reported (``ideal_pearson``, :func:`ideal_cfn_bonus`). A bonus explaining
   less than :math:`0.8^2 = 64\%` of the variance of :math:`1/\sqrt N` is not "high
   accuracy".
2. *Fig. 3.3, Sec. 3.2.2: "both additions lead to more accurate predictions"* (and A.5.3, Fig.
   A.4). Statistic: the minimum over the three ablations (no prior, no prioritization, neither;
   :data:`ABLATIONS`) of the mean over seeds of ``MSE(ablation) - MSE(CFN)``. Reproduced when
   the interval lies above 0: full CFN's error is below every ablation's. The time-averaged
   MSE (Fig. 3.3's whole curve) is reported beside it.
3. *A.5.2, Fig. A.3: with coin labels* :math:`\{0\}^d`, *"states visited more than once get
   almost no exploration bonus"*. The sentence is about magnitude, so the test is too (a
   correlation is scale-free: a bonus shrunk a hundredfold but still decreasing in ``N``
   correlates as well as an accurate one). Statistic: the mean over seeds of
   :func:`revisit_ratio`, the zero-coin variant's mean bonus over the states with
   :math:`N(s) \ge 2` divided by their mean target :math:`1/\sqrt{N(s)}`. Reproduced when the
   interval lies below :data:`ALMOST_NO` = 0.1. Why a tenth: "almost no" is stronger than
   "less", and an order of magnitude is the usual line for negligible. In a pseudocount
   method's own terms a bonus scaled by :math:`\rho` reads as a count :math:`1/\rho^2` times
   too large: at :math:`\rho = 0.1` a state seen twice looks as if seen 200 times (bonus 0.07
   where the count calls for 0.71, the largest target among these states), which on Fig.
   A.3's unit axes sits on the floor; at a quarter it would look seen 32 times, a bonus of
   0.18, plainly visible and not "almost none". The target, not full CFN's bonus, is the
   reference because the sentence compares with the true count (Fig. A.3's horizontal axis)
   and full CFN's bonus carries its own error; the ratio to full CFN's bonus on the same
   states is reported. The threshold was set after the issue had quoted the committed 3-seed
   pilot (a bonus of 0.026 against a target of 0.28, a ratio near 0.09), from the words
   above and not moved towards it; the pilot lies close to it, so the 10-seed test can fail.
   Reported, not tested: the old scale-free comparison (``pearson_gap``, CFN's correlation
   minus the zero-coin one, which had been held against :data:`WELL_BELOW` = 0.3), and the
   zero-coin bonus on states seen once (the sentence's other half, "states seen for the first
   time get a high exploration bonus").

**Statistics** (:mod:`deep.validate.stats`; issue 20). Each claim's statistic is an effect
size with its 95% percentile interval from the stratified bootstrap over seeds, and its
verdict is *reproduced* (interval wholly on the claim's side), *not reproduced* (wholly on
the other) or *inconclusive* (straddling). The design is **paired**: the variants of a seed
share the trajectory and, for the CFN variants, the initial weights. So the bootstrap resamples
*seeds*, each seed carrying all of its variants' measurements, and never resamples variants
independently (which would add the trajectory-to-trajectory spread to every difference and
break the pairing). There is one stratum: the experiment has one environment and one
configuration per variant, and the unit of replication is the seed. Claims 1 and 2 are
minima over comparisons that share a seed's full-CFN run (claim 2's three differences all
subtract the same ``MSE(CFN)``), so they are correlated. One stratum per comparison would
resample them independently, and the distribution of a minimum depends on that correlation,
so the statistic is recomputed from the resampled seed indices instead (``_seed_test``).
For claim 3, a mean of one per-seed number, this is the plain bootstrap of that mean. The
quick profile has 1 seed: no interval, so every verdict is inconclusive and the point verdict
(where the estimate alone lies) is kept. The full profile has :data:`FULL_SEEDS` = 10.

**Power** (:func:`deep.validate.stats.minimum_detectable_effect` at 10 seeds, two-sided 5%,
power 0.8, from the per-seed standard deviations of the committed 3-seed full-profile pilot,
:data:`PILOT_SD`). This is the two-sample formula, so for a paired mean it is conservative by
a factor :math:`\sqrt 2`. Claim 1: 0.0011 on CFN's mean correlation and 0.0016 on its gap to
RND. Claim 2: 0.030, 0.0026 and 0.014 on the MSE gaps to no prior, no prioritization and
neither. Claim 3: 0.0037 on the ratio. Each criterion's ``power`` text states its own.

**Why this is fair at this scale.** The thesis's gridworld is 42 x 42 with 100,000 interactions,
batch 1024 and learning rate 1e-4 on a GPU. Here (``full``) the grid is 16 x 16 with 20,000
interactions of a random policy, which spans the same range of counts, from states seen once
to states seen thousands of times (the ``quick`` profile: 8 x 8, 3,000 interactions, 1 seed,
counts 1 to a few hundred). With 5-33 times fewer training steps and a 16 times smaller batch
(CPU budget), the learning rate is 1e-3 (the thesis's own CFN rate for Ant, A.4.2, and Adam's
default) for every learned module alike, and the networks are MLPs of two hidden layers of 64
units (the same for CFN and RND, as A.4 has "the same architecture as RND's prediction
network"). These choices were fixed before any verdict was seen. The comparisons are paired
(same trajectory, same seed) and every criterion compares methods under the same budget; a
claim that fails here is reported as not reproduced at small scale, not re-tuned.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from typing import Any

import numpy as np

from .base import Experiment, Verdict, register
from .stats import Criterion, minimum_detectable_effect

__all__ = [
    "ABLATIONS",
    "ALMOST_NO",
    "CLAIM1",
    "CLAIM2",
    "CLAIM3",
    "EXPERIMENT",
    "FULL_SEEDS",
    "HIGH_CORRELATION",
    "NETWORK",
    "PILOT_SD",
    "PROFILE_SETTINGS",
    "VARIANTS",
    "WELL_BELOW",
    "affine_fit",
    "bucket_metrics",
    "checkpoint_metrics",
    "configs",
    "ideal_cfn_bonus",
    "mse",
    "pearson",
    "random_trajectory",
    "revisit_ratio",
    "rows",
    "run",
    "series_of",
    "summarize",
    "target_bonus",
]

#: Claim 1's threshold on CFN's mean correlation with ``1/sqrt(N)`` (module docstring).
HIGH_CORRELATION = 0.8
#: Claim 3's threshold: "almost no bonus" is a mean bonus below a tenth of the mean target
#: ``1/sqrt(N)`` over the states seen at least twice (module docstring).
ALMOST_NO = 0.1
#: The former claim 3 margin on the correlation (CFN's minus the zero-coin one), now only
#: reported beside the magnitude test (``pearson_gap``).
WELL_BELOW = 0.3
#: Seeds per configuration of the full profile (issue 20: at least 10).
FULL_SEEDS = 10

#: Per-seed standard deviations (``ddof = 1``) of the committed 3-seed pilot, the full
#: profile's records in ``results/validate/cfn-counts/full/records/`` (seeds 0-2, before the
#: 10-seed run), read off with a script; they only feed the power notes.
PILOT_SD: dict[str, float] = {
    "cfn_pearson": 0.00087,  # CFN's final correlation
    "cfn_minus_rnd_pearson": 0.00127,  # CFN's minus RND's better form, per seed
    "mse_gap:cfn-no-prior": 0.0241,  # MSE(ablation) - MSE(CFN), per seed
    "mse_gap:cfn-no-prio": 0.00205,
    "mse_gap:cfn-neither": 0.0111,
    "revisit_ratio": 0.00294,  # the zero-coin variant's revisit_ratio
}


def _mde(key: str) -> str:
    return f"{minimum_detectable_effect(PILOT_SD[key], FULL_SEEDS):.2g}"


_POWER_SOURCE = (f"minimum detectable effect at {FULL_SEEDS} seeds (two-sided 5%, power 0.8, "
                 f"two-sample form, conservative for this paired design) from the per-seed "
                 f"sd of the 3-seed pilot")  # fmt: skip

#: Claim 1 (Sec. 3.2.1, Fig. 3.2), fixed before the 10-seed run.
CLAIM1 = Criterion(
    statistic="with r the final Pearson correlation of the bonus with 1/sqrt(N) over the "
              "visited states, RND r per seed the better of its squared-error and L2 forms, "
              "and means over seeds resampled jointly (paired): "
              "min(mean CFN r - 0.8, mean(CFN r - RND r))",
    threshold=0.0,
    direction=">",
    seeds=FULL_SEEDS,
    how_it_could_fail="the interval lies at or below 0: CFN's mean correlation is not above "
                      "0.8, or not above RND's better form on the same trajectories",
    power=f"{_POWER_SOURCE}: {_mde('cfn_pearson')} on CFN's mean r, "
          f"{_mde('cfn_minus_rnd_pearson')} on its gap to RND",
)  # fmt: skip
#: Claim 2 (Sec. 3.2.2, Fig. 3.3; A.5.3, Fig. A.4), fixed before the 10-seed run.
CLAIM2 = Criterion(
    statistic="with MSE the final mean squared error against 1/sqrt(N) over the visited "
              "states and means over seeds resampled jointly (paired): the minimum over the "
              "ablations (no prior, no prioritization, neither) of mean(MSE(ablation) - "
              "MSE(CFN))",
    threshold=0.0,
    direction=">",
    seeds=FULL_SEEDS,
    how_it_could_fail="the interval lies at or below 0: some ablation's mean error is not "
                      "above full CFN's on the same trajectories",
    power=f"{_POWER_SOURCE}: {_mde('mse_gap:cfn-no-prior')}, {_mde('mse_gap:cfn-no-prio')} "
          f"and {_mde('mse_gap:cfn-neither')} on the MSE gap to no prior, no prioritization "
          f"and neither",
)  # fmt: skip
#: Claim 3 (A.5.2, Fig. A.3), fixed before the 10-seed run.
CLAIM3 = Criterion(
    statistic="the revisit ratio (the zero-coin variant's mean final bonus over the states "
              "visited at least twice divided by their mean 1/sqrt(N)), mean over seeds",
    threshold=ALMOST_NO,
    direction="<",
    seeds=FULL_SEEDS,
    how_it_could_fail="the interval lies at or above a tenth: states seen twice or more keep "
                      "at least a tenth of their count bonus, not 'almost none'",
    power=f"{_POWER_SOURCE}: {_mde('revisit_ratio')} on the ratio",
)  # fmt: skip

#: variant -> (module name, options of :func:`deep.novelty.make_novelty`).
VARIANTS: dict[str, tuple[str, dict[str, bool]]] = {
    "cfn": ("cfn", {"prior": True, "prioritized": True, "zero_coins": False}),
    "cfn-no-prior": ("cfn", {"prior": False, "prioritized": True, "zero_coins": False}),
    "cfn-no-prio": ("cfn", {"prior": True, "prioritized": False, "zero_coins": False}),
    "cfn-neither": ("cfn", {"prior": False, "prioritized": False, "zero_coins": False}),
    "cfn-zero-coins": ("cfn", {"prior": True, "prioritized": True, "zero_coins": True}),
    "rnd": ("rnd", {}),
}
#: The Fig. 3.3 / A.4 ablations of claim 2.
ABLATIONS = ("cfn-no-prior", "cfn-no-prio", "cfn-neither")

#: Network and optimiser shared by every learned module (module docstring).
NETWORK: dict[str, Any] = {"hidden": [64, 64], "lr": 1e-3, "batch_size": 64}
#: CFN's coin flips per visit (A.4.2: 20) and RND's output width (the module default).
COINS = 20
RND_OUT = 64

#: profile -> grid side, interactions and the checkpoints (interaction counts) recorded.
PROFILE_SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {"size": 8, "steps": 3000, "checkpoints": [500, 1000, 2000, 3000]},
    "full": {"size": 16, "steps": 20000,
             "checkpoints": [1000, 2500, 5000, 10000, 15000, 20000]},
}  # fmt: skip
#: Pixels per cell side (A.3: 2 x 2).
CELL = 2


# --------------------------------------------------------------------------------------------
# Configurations and the run
# --------------------------------------------------------------------------------------------


def configs(profile: str, seeds: int) -> list[dict[str, Any]]:
    """Every (seed, variant) run of ``profile``: ``id`` is ``"<variant>-s<seed>"``."""
    if profile not in PROFILE_SETTINGS:
        raise ValueError(f"profile = {profile!r} is not one of {sorted(PROFILE_SETTINGS)}")
    p = PROFILE_SETTINGS[profile]
    out = []
    for seed in range(seeds):
        for variant, (module, options) in VARIANTS.items():
            out.append({
                "id": f"{variant}-s{seed}", "variant": variant, "module": module,
                "options": dict(options), "seed": seed, "size": p["size"], "cell": CELL,
                "steps": p["steps"], "checkpoints": list(p["checkpoints"]),
                "d": COINS, "out_dim": RND_OUT, **NETWORK,
            })  # fmt: skip
    return out


def random_trajectory(size: int, steps: int, seed: int) -> np.ndarray:
    """The tabular states ``s_0 .. s_{steps-1}`` a uniform random policy acts in on the
    ``size x size`` :class:`~deep.envs.VisualGridworld` (actions from
    ``numpy.random.default_rng((seed, 1))``; after an episode ends the next state is the
    reset state). ``(steps,)`` int64."""
    from deep.envs import VisualGridworld

    env = VisualGridworld(size=size, cell=1)
    _, info = env.reset(seed=seed)
    actions = np.random.default_rng((seed, 1)).integers(0, 4, size=steps)
    states = np.empty(steps, dtype=np.int64)
    s = info["state"]
    for t in range(steps):
        states[t] = s
        _, _, terminated, truncated, info = env.step(int(actions[t]))
        s = info["state"]
        if terminated or truncated:
            _, info = env.reset()
            s = info["state"]
    return states


def run(config: dict[str, Any]) -> dict[str, Any]:
    """One variant on one seed's trajectory: observe ``s_t``, take one training step, and at
    each checkpoint record every state's count and bonus. A pure function of ``config`` (one
    torch thread)."""
    import torch

    from deep.dqn import torch_worker_settings
    from deep.envs import VisualGridworld
    from deep.novelty import make_novelty

    states = random_trajectory(config["size"], config["steps"], config["seed"])
    env = VisualGridworld(size=config["size"], cell=config["cell"])
    images = torch.from_numpy(np.stack([env._observe(s) for s in range(env.n_states)]))
    shape = tuple(images.shape[1:])
    opts = dict(config["options"], hidden=tuple(config["hidden"]), lr=config["lr"],
                batch_size=config["batch_size"])  # fmt: skip
    if config["module"] == "cfn":
        opts["d"] = config["d"]
    else:
        opts["out_dim"] = config["out_dim"]
    marks = set(config["checkpoints"])
    checkpoints = []
    with torch_worker_settings():
        module = make_novelty(config["module"], shape, 4, config["seed"], **opts)
        for t, s in enumerate(states.tolist(), start=1):
            module.observe(images[s : s + 1])
            module.update()
            if t in marks:
                counts = np.bincount(states[:t], minlength=env.n_states)
                bonus = module.bonus(images).numpy().astype(np.float64)
                checkpoints.append({"step": t, "counts": counts.tolist(),
                                    "bonus": bonus.tolist()})  # fmt: skip
    return {
        "config": config,
        "n_states": env.n_states,
        "trajectory_sha256": hashlib.sha256(states.tobytes()).hexdigest(),
        "checkpoints": checkpoints,
    }


# --------------------------------------------------------------------------------------------
# Metrics: pure functions of (counts, bonus)
# --------------------------------------------------------------------------------------------


def target_bonus(counts: np.ndarray) -> np.ndarray:
    r"""The count-based bonus :math:`1/\sqrt{N(s)}` of the visited states (``counts >= 1``),
    in state order; ``(S,) -> (V,)``."""
    n = np.asarray(counts, dtype=np.float64)
    return 1.0 / np.sqrt(n[n >= 1])


def pearson(x: np.ndarray, y: np.ndarray) -> float:
    """Pearson's correlation of two equal-length 1-D arrays; 0.0 when either is constant (no
    linear association can be read off a constant) or has fewer than 2 entries."""
    x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    if x.size < 2:
        return 0.0
    dx, dy = x - x.mean(), y - y.mean()
    sx, sy = float(np.sqrt(dx @ dx)), float(np.sqrt(dy @ dy))
    if sx == 0.0 or sy == 0.0:
        return 0.0
    return float(np.clip((dx @ dy) / (sx * sy), -1.0, 1.0))


def mse(pred: np.ndarray, target: np.ndarray) -> float:
    """``mean((pred - target) ** 2)`` (Fig. 3.3's error, averaged over the visited states)."""
    diff = np.asarray(pred, dtype=np.float64) - np.asarray(target, dtype=np.float64)
    return float(np.mean(diff * diff))


def affine_fit(pred: np.ndarray, target: np.ndarray) -> tuple[float, float]:
    """``(a, b)`` minimising ``mean((a pred + b - target) ** 2)`` (least squares; ``a = 0`` and
    ``b = mean(target)`` for a constant ``pred``)."""
    x, y = np.asarray(pred, dtype=np.float64), np.asarray(target, dtype=np.float64)
    dx = x - x.mean()
    var = float(dx @ dx)
    a = float(dx @ (y - y.mean())) / var if var > 0 else 0.0
    return a, float(y.mean() - a * x.mean())


def checkpoint_metrics(counts: np.ndarray, bonus: np.ndarray) -> dict[str, float]:
    """Correlation, MSE and affine-fit MSE of ``bonus`` against ``1/sqrt(N)`` over the
    visited states; ``counts, bonus : (S,)``."""
    counts, bonus = np.asarray(counts), np.asarray(bonus, dtype=np.float64)
    visited = counts >= 1
    y, b = target_bonus(counts), bonus[visited]
    a, c = affine_fit(b, y)
    return {"n_visited": int(visited.sum()), "pearson": pearson(b, y), "mse": mse(b, y),
            "mse_affine": mse(a * b + c, y), "fit_scale": a, "fit_offset": c}  # fmt: skip


def bucket_of(counts: np.ndarray) -> np.ndarray:
    """``floor(log2 N)`` of each count ``>= 1``: bucket ``k`` holds ``N`` in ``[2^k, 2^{k+1})``."""
    return np.floor(np.log2(np.asarray(counts, dtype=np.float64))).astype(np.int64)


def bucket_label(k: int) -> str:
    """``"1"``, ``"2-3"``, ``"4-7"``, ...: the counts of bucket ``k``."""
    return "1" if k == 0 else f"{2**k}-{2 ** (k + 1) - 1}"


def bucket_metrics(counts: np.ndarray, bonus: np.ndarray) -> list[dict[str, Any]]:
    """Per non-empty count bucket ``[2^k, 2^{k+1})`` of the visited states: the number of
    states, the mean bonus, the mean ``1/sqrt(N)`` and the MSE (Fig. A.4's view)."""
    counts, bonus = np.asarray(counts), np.asarray(bonus, dtype=np.float64)
    visited = counts >= 1
    y, b, k = target_bonus(counts), bonus[visited], bucket_of(counts[visited])
    out = []
    for j in np.unique(k).tolist():
        m = k == j
        out.append({"bucket": bucket_label(j), "k": j, "n_states": int(m.sum()),
                    "mean_bonus": float(b[m].mean()), "mean_target": float(y[m].mean()),
                    "mse": mse(b[m], y[m])})  # fmt: skip
    return out


def ideal_cfn_bonus(counts: np.ndarray, d: int, rng: np.random.Generator) -> np.ndarray:
    r"""The bonus of the exact fixed point of Eq. 3.3 on the visited states: for a state seen
    ``n`` times, :math:`\sqrt{\tfrac1d\|\bar{\mathbf c}_n\|^2}` of ``n`` fresh coin vectors
    (:func:`tabular.cfn.inverse_count_estimate`, Eq. 3.4); the coin noise alone, without any
    function approximation. ``(S,) -> (V,)``."""
    from tabular.cfn import inverse_count_estimate

    n = np.asarray(counts)
    out = [np.sqrt(inverse_count_estimate(rng.choice([-1.0, 1.0], size=(int(c), d))))
           for c in n[n >= 1].tolist()]  # fmt: skip
    return np.array(out, dtype=np.float64)


def series_of(record: dict[str, Any]) -> dict[str, list[np.ndarray]]:
    """The bonus series of a record, one array per checkpoint: ``{variant: [...]}``; an RND
    record gives two, ``rnd`` (mean squared error, as recorded) and ``rnd-l2`` (the L2
    distance of C.4.6, ``sqrt(out_dim * rnd)``)."""
    c = record["config"]
    bonuses = [np.asarray(cp["bonus"], dtype=np.float64) for cp in record["checkpoints"]]
    if c["module"] == "rnd":
        return {c["variant"]: bonuses,
                f"{c['variant']}-l2": [np.sqrt(c["out_dim"] * b) for b in bonuses]}  # fmt: skip
    return {c["variant"]: bonuses}


# --------------------------------------------------------------------------------------------
# Summary and verdicts: from the records alone
# --------------------------------------------------------------------------------------------


def _mean(xs: list[float]) -> float:
    return float(np.mean(xs))


def _series_table(records: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per series: checkpoints' steps and, per seed, the metrics at each checkpoint and the
    final checkpoint's (counts, bonus)."""
    table: dict[str, dict[str, Any]] = {}
    for rec in sorted(records, key=lambda r: (r["config"]["seed"], r["config"]["variant"])):
        steps = [cp["step"] for cp in rec["checkpoints"]]
        counts = [np.asarray(cp["counts"]) for cp in rec["checkpoints"]]
        for name, bonuses in series_of(rec).items():
            entry = table.setdefault(name, {"steps": steps, "seeds": [], "metrics": [],
                                            "final": []})  # fmt: skip
            if entry["steps"] != steps:
                raise ValueError(f"records of {name!r} disagree on checkpoints: "
                                 f"{entry['steps']} and {steps}")  # fmt: skip
            entry["seeds"].append(rec["config"]["seed"])
            entry["metrics"].append(
                [checkpoint_metrics(n, b) for n, b in zip(counts, bonuses, strict=True)]
            )
            entry["final"].append((counts[-1], bonuses[-1]))
    return table


def _summarize_series(entry: dict[str, Any]) -> dict[str, Any]:
    per_seed = entry["metrics"]
    curves = {key: [_mean([m[i][key] for m in per_seed]) for i in range(len(entry["steps"]))]
              for key in ("pearson", "mse", "mse_affine")}  # fmt: skip
    finals = {key: [m[-1][key] for m in per_seed] for key in ("pearson", "mse", "mse_affine")}
    pooled_counts = np.concatenate([n for n, _ in entry["final"]])
    pooled_bonus = np.concatenate([b for _, b in entry["final"]])
    return {
        "seeds": entry["seeds"],
        "steps": entry["steps"],
        "curve_mean": curves,
        "final_per_seed": finals,
        "final_mean": {key: _mean(v) for key, v in finals.items()},
        "mse_time_mean": _mean(curves["mse"]),
        "n_visited_final": [m[-1]["n_visited"] for m in per_seed],
        "buckets_final_pooled": bucket_metrics(pooled_counts, pooled_bonus),
    }


def revisit_ratio(counts: np.ndarray, bonus: np.ndarray) -> float:
    r"""Claim 3's per-seed magnitude: the mean bonus over the states visited at least twice
    divided by their mean :math:`1/\sqrt{N(s)}` (A.5.2: "states visited more than once");
    ``counts, bonus : (S,)``. ``ValueError`` when no state has ``N(s) >= 2``."""
    counts, bonus = np.asarray(counts), np.asarray(bonus, dtype=np.float64)
    again = counts >= 2
    if not again.any():
        raise ValueError(f"counts has no state with N(s) >= 2 (max {int(counts.max())})")
    return float(bonus[again].mean() / np.mean(1.0 / np.sqrt(counts[again])))


def _seed_test(criterion: Criterion, per_seed: dict[str, np.ndarray],
               statistic: Callable[[dict[str, np.ndarray]], float]) -> dict[str, Any]:  # fmt: skip
    """``criterion`` evaluated with the seeds as the one stratum: ``per_seed`` maps a name to
    one value per seed (aligned), and each bootstrap resample draws seed indices and hands
    ``statistic`` every array at those indices, so a seed's paired measurements stay together
    (module docstring, Statistics)."""
    n = {v.size for v in per_seed.values()}
    if len(n) != 1:
        raise ValueError(f"per-seed arrays disagree on the number of seeds: {sorted(n)}")

    def on_seeds(idx: np.ndarray) -> float:
        i = np.asarray(idx).astype(np.int64)
        return statistic({k: v[i] for k, v in per_seed.items()})

    return criterion.evaluate([np.arange(n.pop(), dtype=np.float64)], on_seeds)


def summarize(records: list[dict[str, Any]], profile: str) -> dict[str, Any]:
    """Every series' metrics (over time, final, by count bucket) and the three verdicts, each
    a pre-registered test (:data:`CLAIM1`, :data:`CLAIM2`, :data:`CLAIM3`) with its interval
    over seeds; one seed gives inconclusive verdicts with their point verdicts."""
    table = _series_table(records)
    needed = [*VARIANTS, "rnd-l2"]
    missing = [v for v in needed if v not in table]
    if missing:
        raise ValueError(f"records lack the variants {missing} (have {sorted(table)})")
    seeds = table["cfn"]["seeds"]
    unpaired = [v for v in needed if table[v]["seeds"] != seeds]
    if unpaired:
        raise ValueError(f"the variants {unpaired} were not run on the seeds {seeds} of cfn: "
                         f"the comparisons are paired by seed")  # fmt: skip
    series = {name: _summarize_series(table[name]) for name in needed}
    ideal = []
    for (counts, _), seed in zip(table["cfn"]["final"], seeds, strict=True):
        rng = np.random.default_rng((seed, 2))
        ideal.append(pearson(ideal_cfn_bonus(counts, COINS, rng), target_bonus(counts)))
    fin = {name: s["final_mean"] for name, s in series.items()}
    per = {name: {k: np.asarray(v, dtype=np.float64) for k, v in s["final_per_seed"].items()}
           for name, s in series.items()}  # fmt: skip

    cfn_r = per["cfn"]["pearson"]
    rnd_best = np.maximum(per["rnd"]["pearson"], per["rnd-l2"]["pearson"])
    t1 = _seed_test(CLAIM1, {"cfn": cfn_r, "rnd": rnd_best},
                    lambda x: min(float(np.mean(x["cfn"])) - HIGH_CORRELATION,
                                  float(np.mean(x["cfn"] - x["rnd"]))))  # fmt: skip
    v1 = Verdict.from_test(
        claim="CFN predicts the count-based bonus 1/sqrt(N(s)) with high accuracy, better than "
              "RND",
        reference="thesis Sec. 3.2.1, Fig. 3.2: 'CFN is able to predict the count-based "
                  "exploration bonus with high accuracy, PixelCNN and RND are not'",
        result=t1,
        numbers={"cfn_pearson": fin["cfn"]["pearson"],
                 "cfn_pearson_per_seed": cfn_r.tolist(), "rnd_pearson": fin["rnd"]["pearson"],
                 "rnd_l2_pearson": fin["rnd-l2"]["pearson"],
                 "rnd_best_pearson_per_seed": rnd_best.tolist(),
                 "cfn_minus_rnd_pearson": float(np.mean(cfn_r - rnd_best)),
                 "threshold": HIGH_CORRELATION, "ideal_pearson": _mean(ideal),
                 "cfn_mse": fin["cfn"]["mse"], "cfn_mse_affine": fin["cfn"]["mse_affine"],
                 "rnd_mse_affine": fin["rnd"]["mse_affine"],
                 "rnd_l2_mse_affine": fin["rnd-l2"]["mse_affine"]},
    )  # fmt: skip

    gaps = {a: per[a]["mse"] - per["cfn"]["mse"] for a in ABLATIONS}
    t2 = _seed_test(CLAIM2, gaps, lambda x: min(float(np.mean(g)) for g in x.values()))
    v2 = Verdict.from_test(
        claim="Prioritized sampling and the random prior each make CFN's bonus more accurate "
              "(lower MSE against 1/sqrt(N))",
        reference="thesis Sec. 3.2.2, Fig. 3.3 (and A.5.3, Fig. A.4): 'both additions lead "
                  "to more accurate predictions'",
        result=t2,
        numbers={"cfn_mse": fin["cfn"]["mse"], **{f"{a}_mse": fin[a]["mse"] for a in ABLATIONS},
                 "cfn_mse_per_seed": per["cfn"]["mse"].tolist(),
                 **{f"{a}_mse_per_seed": per[a]["mse"].tolist() for a in ABLATIONS},
                 **{f"{a}_mse_gap": float(np.mean(g)) for a, g in gaps.items()},
                 "cfn_mse_time_mean": series["cfn"]["mse_time_mean"],
                 **{f"{a}_mse_time_mean": series[a]["mse_time_mean"] for a in ABLATIONS}},
    )  # fmt: skip

    zero_final, cfn_final = table["cfn-zero-coins"]["final"], table["cfn"]["final"]
    ratio = np.array([revisit_ratio(n, b) for n, b in zero_final])
    vs_cfn = [float(b[n >= 2].mean() / c[n >= 2].mean())
              for (n, b), (_, c) in zip(zero_final, cfn_final, strict=True)]  # fmt: skip
    once = [float(b[n == 1].mean()) for n, b in zero_final if np.any(n == 1)]
    t3 = _seed_test(CLAIM3, {"ratio": ratio}, lambda x: float(np.mean(x["ratio"])))
    zero_r = fin["cfn-zero-coins"]["pearson"]
    v3 = Verdict.from_test(
        claim="With zero coin labels, states visited more than once get almost no bonus: the "
              "random prior alone does not explain CFN's accuracy",
        reference="thesis A.5.2, Fig. A.3: with c ~ {0}^d 'states visited more than once get "
                  "almost no exploration bonus'",
        result=t3,
        numbers={"revisit_ratio": float(np.mean(ratio)),
                 "revisit_ratio_per_seed": ratio.tolist(), "threshold": ALMOST_NO,
                 "zero_coins_revisit_bonus": _mean([float(b[n >= 2].mean())
                                                    for n, b in zero_final]),
                 "revisit_target": _mean([float(np.mean(1.0 / np.sqrt(n[n >= 2])))
                                          for n, _ in zero_final]),
                 "revisit_ratio_to_cfn": _mean(vs_cfn),
                 "zero_coins_once_bonus": _mean(once) if once else None,
                 "cfn_pearson": fin["cfn"]["pearson"], "zero_coins_pearson": zero_r,
                 "pearson_gap": fin["cfn"]["pearson"] - zero_r,
                 "old_pearson_margin": WELL_BELOW,
                 "zero_coins_mse": fin["cfn-zero-coins"]["mse"], "cfn_mse": fin["cfn"]["mse"]},
    )  # fmt: skip
    return {"measured": {"series": series, "ideal_cfn_pearson_per_seed": ideal},
            "verdicts": [v1.to_dict(), v2.to_dict(), v3.to_dict()]}  # fmt: skip


def rows(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per record, series, checkpoint and count bucket (``bucket = "all"``: every
    visited state, with the correlation and the affine-fit MSE)."""
    out = []
    for rec in records:
        c = rec["config"]
        for name, bonuses in series_of(rec).items():
            for cp, b in zip(rec["checkpoints"], bonuses, strict=True):
                base = {"id": c["id"], "series": name, "seed": c["seed"], "step": cp["step"]}
                m = checkpoint_metrics(cp["counts"], b)
                out.append({**base, "bucket": "all", "n_states": m["n_visited"],
                            "pearson": m["pearson"], "mse": m["mse"],
                            "mse_affine": m["mse_affine"]})  # fmt: skip
                for bk in bucket_metrics(cp["counts"], b):
                    out.append({**base, "bucket": bk["bucket"], "n_states": bk["n_states"],
                                "mse": bk["mse"], "mean_bonus": bk["mean_bonus"],
                                "mean_target": bk["mean_target"]})  # fmt: skip
    return out


EXPERIMENT = register(Experiment(
    name="cfn-counts",
    title="CFN's bonus against the true 1/sqrt(N(s)) on a visual gridworld (Figs. 3.2, 3.3, "
          "A.3, A.4)",
    claim="CFN's bonus tracks 1/sqrt(N(s)) accurately, better than RND (Fig. 3.2); the random "
          "prior and prioritized sampling each lower its error (Fig. 3.3); with zero coin "
          "labels states visited more than once get almost no bonus (A.5.2, Fig. A.3)",
    criterion=f"final checkpoint, 95% stratified bootstrap interval over {FULL_SEEDS} seeds "
              f"resampled jointly (paired), reproduced when it lies wholly beyond the "
              f"threshold: (1) min(mean CFN r - {HIGH_CORRELATION}, mean(CFN r - RND r)) > 0, "
              f"r = Pearson(bonus, 1/sqrt N) over visited states; (2) min over the three "
              f"ablations of mean(MSE(ablation) - MSE(CFN)) > 0; (3) zero-coin bonus over "
              f"states with N >= 2 relative to their 1/sqrt N, mean over seeds, < {ALMOST_NO}",
    fairness="one fixed random-walk trajectory per seed shared by every variant (A.5.1's "
             "protocol); one training step per interaction; the same MLP, optimiser and "
             "seed for all; a 16 x 16 grid and 20,000 interactions span counts from 1 to "
             "thousands as the thesis's 42 x 42 grid does; RND judged by correlation and "
             "oracle affine-fit MSE, in the better of its two forms per seed (scale-free, in "
             "its favour); criteria fixed a priori",
    configs=configs,
    run=run,
    summarize=summarize,
    rows=rows,
    default_seeds={"quick": 1, "full": FULL_SEEDS},
))  # fmt: skip
