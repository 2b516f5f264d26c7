"""Pre-registered statistical tests for the measured claims: an effect size, its 95% interval
from a stratified bootstrap over seeds, and one of three verdicts.

The definitions follow rliable (Agarwal et al., 2021, "Deep reinforcement learning at the edge
of the statistical precipice"), computed with :func:`scipy.stats.bootstrap` (rliable 1.2.0
does not import beside pandas 3: its pin ``arch < 8`` resolves to a release that breaks there):

* **Stratified bootstrap.** The runs of each stratum (a task, an environment, a configuration)
  are resampled with replacement within that stratum, never across strata, and the statistic
  is recomputed on every resample; the interval is the percentile interval of those
  recomputations (rliable's default). ``scipy.stats.bootstrap`` resamples each sample it is
  given independently (``paired=False``), which is exactly this when each sample is a stratum.
* **Interquartile mean** (IQM): the mean of the middle 50% of the pooled scores, 25% trimmed
  on each side (:func:`scipy.stats.trim_mean`); claims spanning several environments aggregate
  with it.
* **Three verdicts.** A criterion is a threshold on the effect and a direction fixed before
  any data. The claim is *reproduced* when the whole interval lies beyond the threshold, *not
  reproduced* when the whole interval lies on the other side (or on it), and *inconclusive*
  when the interval straddles it: the seeds cannot tell.
* **Power note.** The smallest effect a design can detect: for a difference of two means over
  ``n`` seeds each with per-seed standard deviation ``sd``, a two-sided test at level
  ``alpha`` reaches power ``power`` at :math:`(z_{1-\\alpha/2} + z_{power})\\, sd\\, \\sqrt{2 / n}`
  (normal approximation). It is stated with the criterion, before the data.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats

from .base import INCONCLUSIVE, NOT_REPRODUCED, REPRODUCED

__all__ = [
    "REPRODUCED",
    "NOT_REPRODUCED",
    "INCONCLUSIVE",
    "DIRECTIONS",
    "Interval",
    "iqm",
    "stratified_bootstrap",
    "three_way",
    "minimum_detectable_effect",
    "Criterion",
]

#: The three verdicts of a measured claim are :mod:`deep.validate.base`'s.

#: How an effect must lie against its threshold for the claim to hold (``">="`` and ``"<="``
#: admit the threshold itself: a statistic on a grid, such as a ratio of grid points).
DIRECTIONS = (">", "<", ">=", "<=")


def iqm(scores: Any) -> float:
    """The interquartile mean of ``scores`` (any shape, pooled): 25% trimmed on each side."""
    x = np.asarray(scores, dtype=np.float64).reshape(-1)
    if x.size == 0:
        raise ValueError("scores must hold at least one value, got an empty array")
    if not np.all(np.isfinite(x)):
        raise ValueError("scores must be finite")
    return float(stats.trim_mean(x, 0.25))


@dataclass(frozen=True)
class Interval:
    """A point estimate and its two-sided confidence interval."""

    estimate: float
    low: float
    high: float
    confidence: float

    def to_dict(self) -> dict[str, float]:
        return {"estimate": self.estimate, "low": self.low, "high": self.high,
                "confidence": self.confidence}  # fmt: skip


def _strata(strata: Sequence[Any]) -> list[np.ndarray]:
    if isinstance(strata, np.ndarray) or not isinstance(strata, Sequence) or not strata:
        raise TypeError("strata must be a non-empty list of 1-d arrays (the runs of each stratum)")
    out = []
    for i, s in enumerate(strata):
        x = np.asarray(s, dtype=np.float64)
        if x.ndim != 1 or x.size < 2:
            raise ValueError(f"strata[{i}] must be a 1-d array of at least 2 runs, got shape "
                             f"{x.shape}")  # fmt: skip
        if not np.all(np.isfinite(x)):
            raise ValueError(f"strata[{i}] must be finite")
        out.append(x)
    return out


def stratified_bootstrap(
    strata: Sequence[Any],
    statistic: Callable[..., float],
    *,
    confidence: float = 0.95,
    n_resamples: int = 2000,
    seed: int = 0,
) -> Interval:
    """``statistic(*strata)`` and its percentile interval under the stratified bootstrap.

    Parameters
    ----------
    strata : list of (n_i,) arrays
        The runs (seeds) of each stratum, at least 2 each; they are resampled within their
        stratum only.
    statistic : callable
        ``statistic(x_1, ..., x_k) -> float`` on one array per stratum (for example the
        difference of two conditions' means, or the IQM of the pooled strata).
    confidence, n_resamples, seed
        The interval's level, the number of resamples and the seed of the resampling
        (deterministic: the same inputs give the same interval).
    """
    xs = _strata(strata)
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence = {confidence!r} must be in (0, 1)")
    if isinstance(n_resamples, bool) or not isinstance(n_resamples, int) or n_resamples < 100:
        raise ValueError(f"n_resamples = {n_resamples!r} must be an integer >= 100")
    estimate = float(statistic(*xs))
    res = stats.bootstrap(tuple(xs), statistic, n_resamples=n_resamples, vectorized=False,
                          paired=False, confidence_level=confidence, method="percentile",
                          rng=np.random.default_rng(seed))  # fmt: skip
    ci = res.confidence_interval
    return Interval(estimate, float(ci.low), float(ci.high), confidence)


def three_way(interval: Interval, threshold: float, direction: str = ">") -> str:
    """The verdict of ``effect <direction> threshold`` given the effect's ``interval``: the
    whole interval on the claim's side of the threshold reproduces, the whole interval on the
    other side does not, an interval that straddles it is inconclusive. With ``">"`` (``"<"``)
    an interval touching the threshold is not on the claim's side; with ``">="`` (``"<="``)
    it is."""
    if direction not in DIRECTIONS:
        raise ValueError(f"direction = {direction!r} is not one of {DIRECTIONS}")
    if not math.isfinite(threshold):
        raise ValueError(f"threshold = {threshold!r} must be finite")
    lo, hi = interval.low, interval.high
    if direction in ("<", "<="):
        lo, hi, threshold = -hi, -lo, -threshold
    if direction in (">", "<"):
        holds, fails = lo > threshold, hi <= threshold
    else:
        holds, fails = lo >= threshold, hi < threshold
    if holds:
        return REPRODUCED
    if fails:
        return NOT_REPRODUCED
    return INCONCLUSIVE


def minimum_detectable_effect(sd: float, n: int, *, alpha: float = 0.05,
                              power: float = 0.8) -> float:  # fmt: skip
    """The smallest difference of two means, ``n`` seeds each, per-seed standard deviation
    ``sd``, that a two-sided test at level ``alpha`` detects with probability ``power``
    (normal approximation): ``(z_{1 - alpha/2} + z_power) * sd * sqrt(2 / n)``."""
    if not (math.isfinite(sd) and sd >= 0.0):
        raise ValueError(f"sd = {sd!r} must be finite and >= 0")
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise ValueError(f"n = {n!r} must be an integer >= 2")
    if not (0.0 < alpha < 1.0 and 0.0 < power < 1.0):
        raise ValueError(f"alpha = {alpha!r} and power = {power!r} must be in (0, 1)")
    z = stats.norm.ppf(1.0 - alpha / 2.0) + stats.norm.ppf(power)
    return float(z * sd * math.sqrt(2.0 / n))


@dataclass(frozen=True)
class Criterion:
    """A pre-registered test: what is measured, the threshold and direction that decide it,
    the seed count, how it could fail and its power note; fixed before any data
    (:meth:`describe` is what the docstring and the summary state), then :meth:`evaluate` on
    the runs.

    ``power`` says the smallest effect the design can detect (:func:`minimum_detectable_effect`
    on a pilot's spread, or why the statistic needs no such note)."""

    statistic: str
    threshold: float
    direction: str
    seeds: int
    how_it_could_fail: str
    power: str = ""

    def __post_init__(self) -> None:
        if self.direction not in DIRECTIONS:
            raise ValueError(f"direction = {self.direction!r} is not one of {DIRECTIONS}")
        if isinstance(self.seeds, bool) or not isinstance(self.seeds, int) or self.seeds < 2:
            raise ValueError(f"seeds = {self.seeds!r} must be an integer >= 2")
        if not math.isfinite(self.threshold):
            raise ValueError(f"threshold = {self.threshold!r} must be finite")

    def describe(self) -> str:
        text = (f"{self.statistic} {self.direction} {self.threshold:g}, 95% stratified "
                f"bootstrap interval over {self.seeds} seeds per configuration in the full "
                f"profile; fails if {self.how_it_could_fail}")  # fmt: skip
        return f"{text}; power: {self.power}" if self.power else text

    def evaluate(self, strata: Sequence[Any], statistic: Callable[..., float], *,
                 seed: int = 0) -> dict[str, Any]:  # fmt: skip
        """The interval of ``statistic`` over ``strata`` and its verdict, with
        ``"point_verdict"``: where the estimate alone lies (the verdict of a zero-width
        interval at it). A stratum with fewer than 2 runs (a one-seed profile) gives no
        interval: the verdict is inconclusive, the estimate and point verdict are kept."""
        runs = [int(np.asarray(s).size) for s in strata] if strata else []
        if runs and min(runs) < 2:
            xs = [np.asarray(s, dtype=np.float64).reshape(-1) for s in strata]
            estimate = float(statistic(*xs))
            if not math.isfinite(estimate):
                raise ValueError(f"statistic of {self.statistic!r} is not finite: {estimate!r}")
            point = three_way(Interval(estimate, estimate, estimate, 0.95), self.threshold,
                              self.direction)  # fmt: skip
            return {"criterion": self.describe(),
                    "interval": {"estimate": estimate, "low": None, "high": None,
                                 "confidence": 0.95},
                    "verdict": INCONCLUSIVE, "point_verdict": point,
                    "why": f"{min(runs)} run(s) in a stratum: no interval"}  # fmt: skip
        interval = stratified_bootstrap(strata, statistic, seed=seed)
        point = three_way(Interval(interval.estimate, interval.estimate, interval.estimate,
                                   interval.confidence), self.threshold, self.direction)
        return {"criterion": self.describe(), "interval": interval.to_dict(),
                "verdict": three_way(interval, self.threshold, self.direction),
                "point_verdict": point}  # fmt: skip
