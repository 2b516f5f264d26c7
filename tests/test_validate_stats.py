"""The statistics of the measured claims (deep.validate.stats): the stratified bootstrap
resamples within strata only, the interval covers at its level, the three verdicts follow the
interval, and the power note's effect is detected at its stated power. Everything seeded."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats as sps

from deep.validate.stats import (
    INCONCLUSIVE,
    NOT_REPRODUCED,
    REPRODUCED,
    Criterion,
    Interval,
    iqm,
    minimum_detectable_effect,
    stratified_bootstrap,
    three_way,
)


def test_iqm_is_the_mean_of_the_middle_half():
    x = np.arange(1.0, 9.0)  # 1..8: the middle half is 3, 4, 5, 6
    assert iqm(x) == pytest.approx(4.5)
    rng = np.random.default_rng(0)
    y = rng.normal(size=400)
    middle = np.sort(y)[100:300]
    assert iqm(y) == pytest.approx(middle.mean())
    assert iqm(y.reshape(20, 20)) == iqm(y)  # pooled, whatever the shape


def test_resampling_never_mixes_strata():
    """With stratum 0 all zeros and stratum 1 all ones, every resample keeps the means 0 and
    1: the interval of their difference is the single point 1 (a pooled bootstrap would
    spread it)."""
    out = stratified_bootstrap([np.zeros(5), np.ones(7)], lambda a, b: b.mean() - a.mean())
    assert out.estimate == out.low == out.high == 1.0


def test_the_interval_covers_near_its_level():
    """Over 200 seeded experiments of 10 normal runs, the 95% interval of the mean covers the
    true mean about 95% of the time (percentile intervals undercover a little at n = 10)."""
    rng = np.random.default_rng(1)
    covered = 0
    for i in range(200):
        x = rng.normal(2.0, 1.0, size=10)
        ci = stratified_bootstrap([x], np.mean, n_resamples=500, seed=i)
        covered += ci.low <= 2.0 <= ci.high
    assert 0.85 <= covered / 200 <= 0.99


def test_the_same_inputs_give_the_same_interval():
    x = np.random.default_rng(2).normal(size=12)
    assert stratified_bootstrap([x], np.mean, seed=3) == stratified_bootstrap([x], np.mean,
                                                                               seed=3)


@pytest.mark.parametrize("low, high, threshold, direction, verdict", [
    (0.1, 0.5, 0.0, ">", REPRODUCED),
    (-0.5, -0.1, 0.0, ">", NOT_REPRODUCED),
    (-0.1, 0.5, 0.0, ">", INCONCLUSIVE),
    (0.0, 0.5, 0.0, ">", INCONCLUSIVE),   # touching the threshold is not beyond it
    (-0.5, 0.0, 0.0, ">", NOT_REPRODUCED),
    (-0.5, -0.1, 0.0, "<", REPRODUCED),
    (0.1, 0.5, 0.0, "<", NOT_REPRODUCED),
    (-0.1, 0.5, 0.0, "<", INCONCLUSIVE),
    (0.03, 0.06, 0.1, "<", REPRODUCED),  # a magnitude claim: "almost no bonus"
    (1.0, 1.5, 1.0, ">=", REPRODUCED),  # a ratio on a grid: the threshold itself holds
    (0.5, 1.0, 1.0, ">=", INCONCLUSIVE),
    (0.5, 0.9, 1.0, ">=", NOT_REPRODUCED),
    (0.5, 1.0, 1.0, "<=", REPRODUCED),
    (1.0, 1.5, 1.0, "<=", INCONCLUSIVE),
])  # fmt: skip
def test_three_way_follows_the_interval(low, high, threshold, direction, verdict):
    assert three_way(Interval(0.5 * (low + high), low, high, 0.95), threshold,
                     direction) == verdict  # fmt: skip


def test_the_detectable_effect_is_detected_at_its_power():
    """Two conditions of n = 10 seeds, sd 1, true difference the MDE at power 0.8: the
    two-sided t-test rejects in about 80% of 400 seeded trials (the normal approximation
    slightly overstates t's power at n = 10)."""
    n, sd = 10, 1.0
    mde = minimum_detectable_effect(sd, n)
    assert mde == pytest.approx((sps.norm.ppf(0.975) + sps.norm.ppf(0.8)) * np.sqrt(0.2))
    rng = np.random.default_rng(4)
    hits = sum(sps.ttest_ind(rng.normal(mde, sd, n), rng.normal(0.0, sd, n)).pvalue < 0.05
               for _ in range(400))  # fmt: skip
    assert 0.68 <= hits / 400 <= 0.86
    assert minimum_detectable_effect(sd, 40) == pytest.approx(mde / 2)


def test_a_criterion_states_itself_and_decides():
    c = Criterion("mean return of VMI minus BBE", 0.0, ">", 10, "the interval lies at or below 0")
    assert "over 10 seeds" in c.describe() and "fails if" in c.describe()
    rng = np.random.default_rng(5)
    better = c.evaluate([rng.normal(1.0, 0.3, 10), rng.normal(0.0, 0.3, 10)],
                        lambda a, b: a.mean() - b.mean())  # fmt: skip
    assert better["verdict"] == REPRODUCED and better["interval"]["low"] > 0


def test_one_seed_gives_no_interval_and_an_inconclusive_verdict():
    """A one-seed profile (quick) cannot say how far its estimate would move: the verdict is
    inconclusive whatever the estimate, and the point verdict says where the estimate lies."""
    c = Criterion("mean return of VMI minus BBE", 0.0, ">", 10, "the interval lies at or below 0")
    res = c.evaluate([np.array([3.0]), np.array([1.0])], lambda a, b: a.mean() - b.mean())
    assert res["verdict"] == INCONCLUSIVE and res["point_verdict"] == REPRODUCED
    assert res["interval"]["estimate"] == 2.0 and res["interval"]["low"] is None
    res = c.evaluate([np.array([0.0]), np.array([1.0])], lambda a, b: a.mean() - b.mean())
    assert res["verdict"] == INCONCLUSIVE and res["point_verdict"] == NOT_REPRODUCED


@pytest.mark.parametrize("call, exc, needle", [
    (lambda: stratified_bootstrap([np.ones(1)], np.mean), ValueError, r"strata\[0\]"),
    (lambda: stratified_bootstrap(np.ones((2, 3)), np.mean), TypeError, "strata"),
    (lambda: stratified_bootstrap([[1.0, np.nan]], np.mean), ValueError, "finite"),
    (lambda: stratified_bootstrap([np.ones(3)], np.mean, confidence=1.0), ValueError,
     "confidence"),
    (lambda: stratified_bootstrap([np.ones(3)], np.mean, n_resamples=10), ValueError,
     "n_resamples"),
    (lambda: three_way(Interval(0, 0, 0, 0.95), 0.0, "=>"), ValueError, "direction"),
    (lambda: minimum_detectable_effect(1.0, 1), ValueError, "n = 1"),
    (lambda: iqm([]), ValueError, "empty"),
    (lambda: Criterion("x", 0.0, ">", 1, "-"), ValueError, "seeds"),
    (lambda: Criterion("x", float("nan"), ">", 10, "-"), ValueError, "threshold"),
])  # fmt: skip
def test_bad_input_is_refused_by_name(call, exc, needle):
    with pytest.raises(exc, match=needle):
        call()
