"""Tests of the uncertainty band of the validation figures (:func:`mean_band`, :func:`band_note`)
and of the vmi-vs-bbe figure's curves, which are built with it."""

from __future__ import annotations

import io

import numpy as np
import pytest
from scipy import stats

from simlemma_app.figures.validation import BAND_RESAMPLES, band_note, mean_band


def test_band_of_a_large_normal_sample_contains_the_mean_and_has_the_normal_width():
    n, mu, sd = 400, 3.0, 2.0
    x = np.random.default_rng(12345).normal(mu, sd, size=n)
    mean, low, high = mean_band(x)
    assert mean == pytest.approx(x.mean())
    assert low < mu < high
    assert low < mean < high
    assert high - low == pytest.approx(2 * 1.96 * sd / np.sqrt(n), rel=0.2)


def test_band_is_vectorized_over_the_points_of_a_curve():
    x = np.random.default_rng(7).normal(size=(10, 5)) + np.arange(5)
    mean, low, high = mean_band(x, axis=0)
    assert mean.shape == low.shape == high.shape == (5,)
    np.testing.assert_allclose(mean, x.mean(axis=0))
    assert np.all(low < mean) and np.all(mean < high)
    # the seed axis may be any axis
    for got, want in zip(mean_band(x.T, axis=1), (mean, low, high), strict=True):
        np.testing.assert_allclose(got, want)


def test_band_is_the_percentile_bootstrap_of_scipy_with_a_seeded_generator():
    x = np.random.default_rng(3).exponential(size=(6, 4))
    ci = stats.bootstrap((x,), np.mean, axis=0, method="percentile", confidence_level=0.95,
                         n_resamples=BAND_RESAMPLES, batch=200,
                         rng=np.random.default_rng(0)).confidence_interval  # fmt: skip
    _, low, high = mean_band(x)
    np.testing.assert_array_equal(low, ci.low)
    np.testing.assert_array_equal(high, ci.high)


def test_one_seed_gives_no_band_low_equals_high_equals_the_mean():
    x = np.array([[0.25, 1.5, -2.0]])
    mean, low, high = mean_band(x, axis=0)
    np.testing.assert_array_equal(mean, x[0])
    np.testing.assert_array_equal(low, x[0])
    np.testing.assert_array_equal(high, x[0])
    assert np.all(np.isfinite(low)) and np.all(np.isfinite(high))
    assert band_note(1) == "1 seed: mean only, no band"


def test_identical_seeds_give_a_zero_width_band_at_the_mean():
    mean, low, high = mean_band(np.full((4, 3), 0.1))
    np.testing.assert_array_equal(low, mean)
    np.testing.assert_array_equal(high, mean)


@pytest.mark.parametrize(
    ("x", "axis", "match"),
    [
        ([], 0, "x must be non-empty"),
        (np.zeros((0, 3)), 0, "x must be non-empty"),
        ([1.0, np.nan, 2.0], 0, r"x must be finite, x\[1\] = nan"),
        ([[1.0, 2.0], [np.inf, 0.0]], 0, r"x must be finite, x\[1, 0\] = inf"),
        ([1.0, 2.0], 1, "axis = 1 is out of range for x of shape"),
        ([1.0, 2.0], 0.5, "axis = 0.5 must be an integer"),
    ],
)
def test_bad_input_raises_a_value_error_naming_the_argument(x, axis, match):
    with pytest.raises(ValueError, match=match):
        mean_band(x, axis=axis)


def test_band_is_deterministic():
    x = np.random.default_rng(11).normal(size=(5, 20))
    first, second = mean_band(x), mean_band(x.copy())
    for a, b in zip(first, second, strict=True):
        np.testing.assert_array_equal(a, b)


def test_band_note_names_the_interval_and_the_seed_count():
    assert band_note(10) == "band: 95% bootstrap interval over 10 seeds"
    assert band_note([3, 2, 3], "bars") == "bars: 95% bootstrap interval over 2-3 seeds"
    assert band_note([1, 1], "bars") == "1 seed: mean only, no bars"
    with pytest.raises(ValueError, match="seeds"):
        band_note([])


# -- the vmi-vs-bbe figure, from synthetic records -------------------------------------------


def _vmi_records(seeds: int) -> list[dict]:
    out = []
    for rule in ("bbe", "vmi"):
        for clip in (False, True):
            for i, kappa in enumerate((0.1, 1.0, 10.0, 100.0)):
                for seed in range(seeds):
                    out.append({
                        "config": {"novelty": "cfn", "rule": rule, "clip": clip, "kappa": kappa,
                                   "seed": seed},
                        "mean_return": 10.0 - i + seed, "max_q_over_v_max": 0.5 + 0.1 * seed,
                    })  # fmt: skip
    return out


def test_vmi_curves_are_the_band_of_the_seeds_returns():
    from simlemma_app.figures.validate_vmi_vs_bbe import curves_of

    curves = curves_of(_vmi_records(3))
    assert sorted(curves) == ["cfn/bbe/clip", "cfn/bbe/noclip", "cfn/vmi/clip", "cfn/vmi/noclip"]
    rows = curves["cfn/vmi/clip"]
    assert [r["kappa"] for r in rows] == [0.1, 1.0, 10.0, 100.0]
    mean, low, high = mean_band(np.array([[10.0, 9, 8, 7], [11, 10, 9, 8], [12, 11, 10, 9]]))
    assert [r["return"] for r in rows] == pytest.approx(mean)
    assert [r["return_low"] for r in rows] == pytest.approx(low)
    assert [r["return_high"] for r in rows] == pytest.approx(high)
    assert all(r["seeds"] == 3 and r["max_q_over_v_max"] == pytest.approx(0.7) for r in rows)
    one = curves_of(_vmi_records(1))["cfn/bbe/noclip"]
    assert all(r["return_low"] == r["return"] == r["return_high"] for r in one)


@pytest.mark.parametrize("seeds", [1, 3])
def test_vmi_figure_is_deterministic_and_names_its_band(seeds):
    pytest.importorskip("matplotlib")
    from simlemma_app.figures.validate_vmi_vs_bbe import (
        VmiVsBbeData,
        curves_of,
        plot_validate_vmi_vs_bbe,
    )

    data = VmiVsBbeData(curves=curves_of(_vmi_records(seeds)), verdicts=[], profile="full",
                        seeds=seeds, source="synthetic")  # fmt: skip
    pngs = []
    for _ in range(2):
        fig = plot_validate_vmi_vs_bbe(data)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", metadata={"Software": None})
        pngs.append(buf.getvalue())
    assert pngs[0] == pngs[1]
    title = fig.axes[0].get_legend().get_title().get_text()
    assert title == f"mean over seeds; {band_note(seeds, 'bars')}"
