"""What a reader of the exploration and vmi-vs-bbe figures is told: the exploration figure says
what its bands are and prints epsilon without an exponent; in vmi-vs-bbe a "not clipped" curve
that equals its clipped twin is not hidden under it."""

from __future__ import annotations

import io

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from simlemma_app.figures.exploration import (  # noqa: E402
    ExplorationData,
    plot_exploration,
    readable_number,
)
from simlemma_app.figures.validate_vmi_vs_bbe import (  # noqa: E402
    NOCLIP_OFFSET,
    VmiVsBbeData,
    curves_of,
    plot_validate_vmi_vs_bbe,
    same_as_clipped,
)


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()


# ---------------------------------------------------------------- exploration
@pytest.mark.parametrize("x, text", [
    (1681.2, "1,681"), (12000.0, "12,000"), (2.0, "2"), (16.84, "16.8"), (0.0123, "0.0123"),
    (0.0, "0"), (100.0, "100"), (1.68e7, r"$1.68 \times 10^{7}$"), (-3e-5, r"$-3 \times 10^{-5}$"),
])  # fmt: skip
def test_readable_number_never_prints_an_exponent_in_e_notation(x, text):
    assert readable_number(x) == text


def test_readable_number_refuses_a_non_finite_value():
    with pytest.raises(ValueError, match="x = nan must be finite"):
        readable_number(float("nan"))


def _exploration(seeds: int) -> ExplorationData:
    k = np.array([10.0, 20.0, 40.0])
    curve = np.array([[[1.0, 5.0, 20.0], [2.0, 6.0, 25.0]]])
    return ExplorationData(
        envs=("riverswim",), agents=("mbie", "vmi"), steps=40, seeds=tuple(range(seeds)),
        replan=10, checkpoints=k, reward_mean=curve, reward_se=0.1 * curve,
        oracle=np.array([[10.0, 20.0, 40.0]]), sample_complexity_mean=curve / 2,
        sample_complexity_se=0.1 * curve, epsilon=np.array([1681.2]),
    )


@pytest.mark.parametrize("seeds", [1, 5])
def test_exploration_says_what_its_bands_are_and_prints_epsilon_readably(seeds):
    fig = plot_exploration(_exploration(seeds))
    top, bottom = fig.axes
    assert "e+" not in bottom.get_title() and "$\\epsilon$ = 1,681" in bottom.get_title()
    for ax in (top, bottom):
        title = ax.get_legend().get_title().get_text()
        if seeds == 1:
            assert title == "line: 1 seed (no band)"
        else:
            assert title == "line: mean over 5 seeds\nshaded: mean ± 1 standard error"
    assert _png(fig) == _png(plot_exploration(_exploration(seeds)))  # deterministic


# ---------------------------------------------------------------- vmi-vs-bbe
def _records() -> list[dict]:
    """BBE's not-clipped returns differ from its clipped ones; VMI's are the same (its targets
    never exceed V_MAX)."""
    out = []
    for rule in ("bbe", "vmi"):
        for clip in (False, True):
            for i, kappa in enumerate((0.1, 1.0, 10.0)):
                for seed in range(3):
                    ret = 10.0 - i + seed + (2.0 if rule == "bbe" and not clip else 0.0)
                    out.append({"config": {"novelty": "cfn", "rule": rule, "clip": clip,
                                           "kappa": kappa, "seed": seed},
                                "mean_return": ret, "max_q_over_v_max": 0.9})  # fmt: skip
    return out


def test_same_as_clipped_finds_exactly_the_identical_twins():
    curves = curves_of(_records())
    assert same_as_clipped(curves) == {"cfn/vmi/noclip"}
    del curves["cfn/vmi/clip"]
    assert same_as_clipped(curves) == set()


def test_a_not_clipped_curve_is_visible_beside_its_identical_twin():
    data = VmiVsBbeData(curves=curves_of(_records()), verdicts=[], profile="full", seeds=3,
                        source="synthetic")  # fmt: skip
    fig = plot_validate_vmi_vs_bbe(data)
    returns, values = fig.axes[:2]
    by_label = [{c.get_label(): c.lines[0] for c in returns.containers},  # errorbar's data line
                {ln.get_label(): ln for ln in values.get_lines()}]  # fmt: skip
    for lines in by_label:
        clipped, free = lines["VMI, clipped"], lines["VMI, not clipped (same as clipped)"]
        assert "BBE, not clipped" in lines  # different from its twin: no "same as" label
        np.testing.assert_array_equal(free.get_ydata(), clipped.get_ydata())
        np.testing.assert_allclose(np.asarray(free.get_xdata(), dtype=float),
                                   NOCLIP_OFFSET * np.asarray(clipped.get_xdata(), dtype=float))
        assert free.get_linestyle() != clipped.get_linestyle()
        assert free.get_markerfacecolor() == "white" != clipped.get_markerfacecolor()
    assert f"drawn at {NOCLIP_OFFSET:g} x kappa" in fig._suptitle.get_text()
    assert _png(fig) == _png(plot_validate_vmi_vs_bbe(data))  # deterministic
