"""The ``deep-sea`` validation figure (simlemma_app/figures/validate_deep_sea.py): its data from
synthetic records of a contestant that solves every size and one that never does, a
deterministic drawing, and the drawing of a real quick-profile run's stored records."""

from __future__ import annotations

import io

import numpy as np
import pytest

pytest.importorskip("bsuite")
matplotlib = pytest.importorskip("matplotlib")

from simlemma_app.figures.validate_deep_sea import (  # noqa: E402
    DeepSeaData,
    cells_of,
    plot_validate_deep_sea,
    scores_of,
    validate_deep_sea_data,
)
from simlemma_app.figures.validation import band_note, mean_band  # noqa: E402

SIZES, SEEDS, BUDGET = (4, 6), 3, 40


def _record(contestant: str, size: int, seed: int, first: int | None) -> dict:
    """A run whose episodes before ``first`` are bad and all later ones good (``first =
    None``: every episode of the budget is bad); with ``first < 10`` bsuite's solution
    (average of bad episodes below 0.9) is at ``first`` itself, where the run stops."""
    if first is None:
        total_bad, solved = list(range(1, BUDGET + 1)), None
    else:
        if not 1 <= first < 10:
            raise ValueError(f"first = {first} must be in [1, 10)")
        total_bad, solved = [*range(1, first), first - 1], first
    config = {"id": f"{contestant}__n{size}__seed{seed}", "profile": "quick",
              "contestant": contestant, "size": size, "seed": seed, "episodes": BUDGET,
              "stop_when_solved": True}  # fmt: skip
    return {"config": config, "total_bad_episodes": total_bad, "episodes_run": len(total_bad),
            "first_success_episode": first, "solved_episode": solved,
            "stopped_early": solved is not None}  # fmt: skip


def _first(size: int, seed: int) -> int:
    return 2 + seed + size // 2  # 4, 5, 6 at N = 4; 5, 6, 7 at N = 6


def _records() -> list[dict]:
    return [_record(name, n, s, _first(n, s) if name == "vmi-counts" else None)
            for name in ("egreedy", "vmi-counts") for n in SIZES
            for s in range(SEEDS)]  # fmt: skip


def _data(records: list[dict]) -> DeepSeaData:
    return DeepSeaData(cells=cells_of(records), scores=scores_of(records), verdicts=[],
                       profile="quick", seeds=SEEDS, source="synthetic")  # fmt: skip


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()


def test_solver_cells_are_the_band_of_its_solve_episodes_with_none_unsolved():
    rows = cells_of(_records())["vmi-counts"]
    assert [r["size"] for r in rows] == list(SIZES)
    for row in rows:
        n = row["size"]
        episodes = [_first(n, s) for s in range(SEEDS)]
        mean, low, high = mean_band(np.array(episodes, dtype=np.float64))
        assert row["solved_episodes"] == episodes == row["success_episodes"]
        assert row["solved_mean"] == pytest.approx(float(mean)) == np.mean(episodes)
        assert (row["solved_low"], row["solved_high"]) == pytest.approx((float(low), float(high)))
        assert row["solved_count"] == SEEDS and row["solved_missing"] == 0
        assert row["success_mean"] == row["solved_mean"]
        assert row["budget"] == BUDGET and row["dither"] == 2**n and row["seeds"] == SEEDS


def test_never_solving_contestant_has_no_mean_and_every_seed_unsolved():
    for row in cells_of(_records())["egreedy"]:
        assert row["solved_mean"] is None and row["solved_low"] is None
        assert row["success_mean"] is None
        assert row["solved_missing"] == row["success_missing"] == SEEDS
        assert row["solved_count"] == row["success_count"] == 0
        assert row["solved_episodes"] == [None] * SEEDS


def test_contestants_are_in_the_experiment_order():
    assert list(cells_of(_records()[::-1])) == ["egreedy", "vmi-counts"]


def test_bsuite_score_is_one_for_the_solver_and_zero_for_the_never_solver():
    scores = scores_of(_records())
    assert scores["vmi-counts"]["per_seed"] == [1.0] * SEEDS
    assert scores["egreedy"]["per_seed"] == [0.0] * SEEDS
    for name, value in (("vmi-counts", 1.0), ("egreedy", 0.0)):
        s = scores[name]
        assert s["mean"] == s["low"] == s["high"] == value
        assert s["seeds"] == SEEDS and s["sizes"] == list(SIZES)


def test_scores_leave_matplotlib_style_as_it_was():
    before = dict(matplotlib.rcParams)
    scores_of(_records())
    assert dict(matplotlib.rcParams) == before


def test_half_solved_seed_scores_one_half():
    records = [_record("bbe-cfn", 4, 0, 3), _record("bbe-cfn", 6, 0, None)]
    assert scores_of(records)["bbe-cfn"]["per_seed"] == [0.5]
    rows = cells_of(records)["bbe-cfn"]
    assert [r["solved_missing"] for r in rows] == [0, 1]


def test_two_records_of_one_run_are_refused():
    r = _record("egreedy", 4, 0, None)
    with pytest.raises(ValueError, match="two records of contestant 'egreedy', size 4, seed 0"):
        cells_of([r, r])


def test_figure_is_deterministic_and_counts_the_unsolved_runs():
    data = _data(_records())
    fig = plot_validate_deep_sea(data)
    assert _png(fig) == _png(plot_validate_deep_sea(data))
    ax_solve, ax_first, ax_score = fig.axes
    for ax in (ax_solve, ax_first):
        assert sorted(t.get_text() for t in ax.texts) == [f"{SEEDS}/{SEEDS}"] * len(SIZES)
        assert ax.get_yscale() == "log"
        labels = [ln.get_label() for ln in ax.lines]
        assert "dithering, 2^N (bsuite's baseline)" in labels
        assert "episode budget per size" in labels
    dither = next(ln for ln in ax_solve.lines if ln.get_label().startswith("dithering"))
    np.testing.assert_allclose(dither.get_ydata(), 2.0 ** np.asarray(dither.get_xdata()))
    assert [p.get_height() for p in ax_score.patches] == [0.0, 1.0]
    title = fig.legends[0].get_title().get_text()
    assert title == f"mean over the seeds that reached it; {band_note(SEEDS, 'bars')}"
    assert "quick profile, 3 seed(s)" in fig.get_suptitle()


def test_figure_with_one_seed_draws_without_bands():
    records = [r for r in _records() if r["config"]["seed"] == 0]
    data = DeepSeaData(cells=cells_of(records), scores=scores_of(records), verdicts=[],
                       profile="quick", seeds=1, source="synthetic")  # fmt: skip
    fig = plot_validate_deep_sea(data)
    assert fig.legends[0].get_title().get_text().endswith(band_note(1, "bars"))
    assert _png(fig)


# -- a real quick-profile run ---------------------------------------------------------------


@pytest.fixture(scope="module")
def quick_records(tmp_path_factory):
    """The quick profile of ``deep-sea``, run once (one job) and stored as the CLI stores it."""
    pytest.importorskip("torch")
    from deep.validate.runner import validate

    out = tmp_path_factory.mktemp("deep-sea-quick")
    with matplotlib.rc_context():  # its summary imports bsuite, which restyles matplotlib
        res = validate("deep-sea", "quick", out=out, jobs=1)
    return out, res


def test_quick_run_records_draw_and_agree_with_the_summary(quick_records):
    out, res = quick_records
    data = validate_deep_sea_data(out)
    assert data.source == str(out) and data.profile == "quick" and data.seeds == 1
    measured = res.summary["measured"]
    for name, s in data.scores.items():
        assert s["per_seed"] == pytest.approx(measured["bsuite_score"][name]["per_seed"])
    for name, rows in data.cells.items():
        table = {row["size"]: row for row in measured["table"][name]}
        for row in rows:
            assert row["solved_episodes"] == table[row["size"]]["solved_episodes"]
            assert row["success_episodes"] == table[row["size"]]["first_success_episodes"]
    fig = plot_validate_deep_sea(data)
    png = _png(fig)
    assert png == _png(plot_validate_deep_sea(validate_deep_sea_data(out)))
    (out / "figure-check.png").write_bytes(png)


def test_quick_run_is_drawn_from_stored_records_by_name(quick_records, monkeypatch):
    from simlemma_app.figures import validation
    from simlemma_app.figures.registry import FIGURES

    out, _ = quick_records

    def no_training(name):
        raise AssertionError(f"{name} trained although records are stored")

    monkeypatch.setattr(validation, "quick_run", no_training)
    path = validation.write_validation_figure("deep-sea", out)
    assert path == out / "deep-sea.png" and path.stat().st_size > 0
    assert FIGURES["validate-deep-sea"].compute is validate_deep_sea_data
    assert FIGURES["validate-deep-sea"].plot is plot_validate_deep_sea
