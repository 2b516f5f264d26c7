"""Tests of :mod:`simlemma_app.figures`: compute functions, plot functions and the file writer."""

from __future__ import annotations

import dataclasses
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure

from simlemma import bounds
from simlemma_app import figures as fg

TINY = {
    "figure-4-2": lambda: fg.figure_4_2_data([0.0, 0.5, 0.9], [0.0, 0.5, 1.0]),
    "finite-horizon": lambda: fg.finite_horizon_data([1, 5, 20], [0.0, 0.5, 1.0], horizon=4),
    "options": lambda: fg.options_data([0.1, 0.5, 0.9], [0.0, 0.01, 0.1], n_states=(2, 3)),
}
#: Tiny inputs of the figures added for issue 5 (each computes in well under a second or two).
NEW_TINY = {
    "adversarial-gap": lambda: fg.adversarial_gap_data(
        [0.05, 0.5], [0.5, 0.9], n_states=2, restarts=1, iters=10
    ),
    "optimism": lambda: fg.optimism_data([0.01, 1.0], [0.5, 0.9], envs=("riverswim",), n_max=5),
    "exploration": lambda: fg.exploration_data(
        ("combolock",), ("vmi", "rmax"), steps=40, seeds=2, n_jobs=1
    ),
    "cfn-variance": lambda: fg.cfn_variance_data((2, 8), (1, 4), trials=400),
    "knownness": lambda: fg.knownness_data(20, n_queries=50),
}
#: Lines per panel: classic + tight + the trivial-bound reference, per curve family.
EXPECTED_LINES = {"figure-4-2": 3, "finite-horizon": 3, "options": 2 * 2 + 1}


def _pairs(ax):
    """(classic, tight) y-data of an axis, matched by the label's ``|S|=n`` suffix if any."""

    def key(line):
        return line.get_label().partition(",")[2]

    classic = {key(ln): ln.get_ydata() for ln in ax.lines if "classic" in ln.get_label()}
    tight = {key(ln): ln.get_ydata() for ln in ax.lines if "tight" in ln.get_label()}
    assert classic and classic.keys() == tight.keys()
    return [(classic[k], tight[k]) for k in classic]


#: The figures of the validation experiments (their data come from stored records).
VALIDATION = ["validate-cfn-counts", "validate-vmi-vs-bbe", "validate-doie-coverage",
              "validate-fitted-q", "validate-deep-sea"]  # fmt: skip


def test_registry_names_every_figure():
    assert list(fg.FIGURES) == ["figure-4-2", "finite-horizon", "options", *NEW_TINY,
                                *VALIDATION]  # fmt: skip
    for entry in fg.FIGURES.values():
        assert isinstance(entry, fg.FigureEntry)
        assert callable(entry.compute) and callable(entry.plot)
        assert entry.description.strip() and "\n" not in entry.description


def test_registry_is_the_one_the_package_exports():
    from simlemma_app.figures import registry

    assert fg.FIGURES is registry.FIGURES
    for name, entry in fg.FIGURES.items():
        # Each figure lives in its own module, named after it, and is re-exported here.
        module = f"simlemma_app.figures.{name.replace('-', '_')}"
        assert entry.compute.__module__ == entry.plot.__module__ == module
        assert getattr(fg, entry.compute.__name__) is entry.compute
        assert getattr(fg, entry.plot.__name__) is entry.plot


@pytest.mark.parametrize("name", sorted(TINY))
def test_each_figure_builds_from_tiny_inputs(name):
    plot = fg.FIGURES[name].plot
    fig = plot(TINY[name]())
    assert isinstance(fig, Figure)
    assert len(fig.axes) == 2
    for ax in fig.axes:
        assert len(ax.lines) == EXPECTED_LINES[name]
        assert ax.get_xlabel() and ax.get_ylabel() and ax.get_title()


@pytest.mark.parametrize("name", sorted(TINY))
def test_plotted_tight_curve_never_exceeds_the_classic_curve(name):
    plot = fg.FIGURES[name].plot
    for data in (TINY[name](), fg.FIGURES[name].compute()):
        fig = plot(data)
        for ax in fig.axes:
            for classic, tight in _pairs(ax):
                assert np.all(tight <= classic * (1 + 1e-12))


@pytest.mark.parametrize("name", sorted(TINY))
def test_each_panel_draws_the_trivial_bound_at_one(name):
    fig = fg.FIGURES[name].plot(TINY[name]())
    for ax in fig.axes:
        refs = [
            ln
            for ln in ax.lines
            if "classic" not in ln.get_label() and "tight" not in ln.get_label()
        ]
        assert len(refs) == 1
        np.testing.assert_array_equal(refs[0].get_ydata(), [1.0, 1.0])


def test_figure_4_2_data_is_the_bounds_over_v_max():
    gammas, m = np.array([0.0, 0.5, 0.9]), np.array([0.0, 0.25, 1.0])
    data = fg.figure_4_2_data(gammas, m, eps_t=0.1, eps_r=0.02, gamma=0.8)
    np.testing.assert_allclose(
        data.classic_vs_gamma, bounds.classic(gammas, 0.1, 0.02) * (1 - gammas)
    )
    np.testing.assert_allclose(data.tight_vs_gamma, bounds.tight(gammas, 0.1, 0.02) * (1 - gammas))
    np.testing.assert_allclose(data.tight_vs_misspecification, bounds.tight(0.8, 2 * m, m) * 0.2)
    # m = 1: eps_r = r_max and eps_t = 2, so the tight bound is V_MAX; the classic one is
    # unclipped at 1 / (1 - gamma) = 5 times V_MAX.
    assert data.tight_vs_misspecification[-1] == pytest.approx(1.0)
    assert data.classic_vs_misspecification[-1] == pytest.approx(5.0)


def test_default_figure_4_2_shows_the_classic_bound_above_v_max():
    data = fg.figure_4_2_data()
    assert data.classic_vs_gamma.max() > 1.0 > data.tight_vs_gamma.max()
    assert data.classic_vs_misspecification.max() > 1.0
    assert data.tight_vs_misspecification.max() <= 1.0 + 1e-12


def test_finite_horizon_data_is_the_bounds_over_h():
    h = np.array([1, 5, 20])
    data = fg.finite_horizon_data(h, [0.5], eps_t=0.1, eps_r=0.02, horizon=4)
    np.testing.assert_allclose(data.tight_vs_horizon, bounds.tight_finite(h, 0.1, 0.02) / h)
    np.testing.assert_allclose(data.classic_vs_horizon, bounds.classic_finite(h, 0.1, 0.02) / h)
    assert data.tight_vs_misspecification[0] == pytest.approx(bounds.tight_finite(4, 1.0, 0.5) / 4)


def test_options_data_has_one_row_per_number_of_states():
    data = fg.options_data([0.1, 0.5], [0.0, 0.05], n_states=(2, 4, 8))
    assert data.classic_vs_gamma.shape == data.tight_vs_gamma.shape == (3, 2)
    assert data.classic_vs_eps_t.shape == data.tight_vs_eps_t.shape == (3, 2)
    np.testing.assert_allclose(
        data.tight_vs_eps_t[1], bounds.options_tight(0.9, [0.0, 0.05], 0.01, 4) * 0.1
    )


def test_data_records_are_frozen_and_read_only():
    data = fg.figure_4_2_data([0.0, 0.5], [0.0, 1.0])
    with pytest.raises(dataclasses.FrozenInstanceError):
        data.gamma = 0.5  # type: ignore[misc]
    with pytest.raises(ValueError):
        data.tight_vs_gamma[0] = 1.0


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: fg.figure_4_2_data([0.5, 1.0]), r"gammas\[1\]"),
        (lambda: fg.figure_4_2_data(None, [0.5, 1.5]), r"eps_values\[1\]"),
        (lambda: fg.figure_4_2_data([]), "gammas must be a non-empty 1-D array"),
        (lambda: fg.figure_4_2_data(eps_t=3.0), "eps_t"),
        (lambda: fg.figure_4_2_data(gamma=np.nan), "gamma"),
        (lambda: fg.finite_horizon_data([0, 1]), "horizons"),
        (lambda: fg.finite_horizon_data(horizon=2.5), "horizon"),
        (lambda: fg.options_data(n_states=(1, 2)), "n_states"),
        (lambda: fg.options_data([0.0, 0.5]), "eps_t"),
        (lambda: fg.options_data(None, [0.95]), r"eps_values\[0\]"),
    ],
)
def test_compute_functions_reject_bad_input_naming_the_argument(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_write_figures_writes_non_empty_png_and_pdf(tmp_path, monkeypatch):
    # Every committed figure, PNG and PDF, is rebuilt in full and compared byte for byte by
    # tests/test_committed_outputs.py; here the default call's contract (every registered
    # figure, both formats, a nested directory made, no temporary file left) on a registry of
    # the new figures drawn from tiny inputs and one cheap figure of the thesis.
    registry = {name: fg.FIGURES[name]._replace(compute=compute)
                for name, compute in NEW_TINY.items()}  # fmt: skip
    registry["figure-4-2"] = fg.FIGURES["figure-4-2"]
    monkeypatch.setattr(fg, "FIGURES", registry)
    out = tmp_path / "nested" / "figures"
    paths = fg.write_figures(out)
    assert paths == [out / f"{n}.{e}" for n in registry for e in ("png", "pdf")]
    for p in paths:
        head = p.read_bytes()[:8]
        assert p.stat().st_size > 1000
        assert head.startswith(b"\x89PNG") if p.suffix == ".png" else head.startswith(b"%PDF")
    assert sorted(os.listdir(out)) == sorted(p.name for p in paths)  # no temporary files left


def test_write_figures_is_reproducible_byte_for_byte(tmp_path):
    first = [p.read_bytes() for p in fg.write_figures(tmp_path / "a", only="figure-4-2")]
    second = [p.read_bytes() for p in fg.write_figures(tmp_path / "b", only=["figure-4-2"])]
    assert first == second


def test_write_figures_only_selects_figures_and_formats(tmp_path):
    paths = fg.write_figures(tmp_path, only=["options"], formats=("svg",))
    assert paths == [tmp_path / "options.svg"]
    assert paths[0].stat().st_size > 0


def test_write_figures_rejects_an_unknown_figure_name(tmp_path):
    with pytest.raises(ValueError, match="unknown figures"):
        fg.write_figures(tmp_path, only=["figure-4-3"])
    assert not any(tmp_path.iterdir())


def test_write_figures_rejects_an_unknown_format(tmp_path):
    with pytest.raises(ValueError, match="formats"):
        fg.write_figures(tmp_path, formats=("gif",))


def test_importing_figures_neither_imports_matplotlib_nor_selects_a_backend():
    root = Path(__file__).resolve().parents[1]
    code = "import sys, simlemma_app.figures; print('matplotlib' in sys.modules)"
    env = dict(os.environ, PYTHONPATH=str(root))
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True
    )
    assert out.stdout.strip() == "False"


# --------------------------------------------------------------------------------------------
# The figures of issue 5: adversarial gap, optimism, exploration, CFN variance, knownness.
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def tiny():
    """Each new figure's tiny data, computed once for the module."""
    return {name: compute() for name, compute in NEW_TINY.items()}


def _line(ax, label_part):
    found = [ln for ln in ax.lines if label_part in ln.get_label()]
    assert len(found) == 1, [ln.get_label() for ln in ax.lines]
    return found[0]


#: (number of axes, lines on each data axis) of each new figure's tiny plot.
NEW_SHAPES = {
    "adversarial-gap": (2, [4, 4]),
    "optimism": (2, [6, 6]),
    "exploration": (2, [3, 3]),
    "cfn-variance": (2, [4, 4]),
    "knownness": (3, [3, 2, 2]),  # points, covering set, line | kappas | distances
}


@pytest.mark.parametrize("name", list(NEW_TINY))
def test_each_new_figure_builds_from_tiny_inputs(name, tiny):
    fig = fg.FIGURES[name].plot(tiny[name])
    assert isinstance(fig, Figure)
    n_axes, n_lines = NEW_SHAPES[name]
    assert len(fig.axes) == n_axes
    assert [len(ax.lines) for ax in fig.axes] == n_lines
    for ax in fig.axes:
        assert ax.get_ylabel()
    assert all(ax.get_xlabel() and ax.get_title() for ax in fig.axes[:2])


@pytest.mark.parametrize("name", list(NEW_TINY))
def test_new_compute_functions_are_deterministic(name, tiny):
    again = NEW_TINY[name]()
    for f in dataclasses.fields(again):
        a, b = getattr(tiny[name], f.name), getattr(again, f.name)
        if isinstance(a, np.ndarray):
            np.testing.assert_array_equal(a, b, err_msg=f.name)
        else:
            assert a == b, f.name


def test_adversarial_gap_is_drawn_with_both_bounds_and_never_beats_the_tight_one(tiny):
    data = tiny["adversarial-gap"]
    fig = fg.plot_adversarial_gap(data)
    panels = ((data.gap_vs_eps_t, data.tight_vs_eps_t), (data.gap_vs_gamma, data.tight_vs_gamma))
    for ax, (gap, tight) in zip(fig.axes, panels, strict=True):
        np.testing.assert_array_equal(_line(ax, "worst gap").get_ydata(), gap)
        np.testing.assert_array_equal(_line(ax, "tight").get_ydata(), tight)
        assert _line(ax, "classic") is not None
        np.testing.assert_array_equal(_line(ax, "V_{MAX}").get_ydata(), [1.0, 1.0])
        assert np.all(gap <= tight * (1 + 1e-9)) and np.all(gap > 0)
    np.testing.assert_allclose(data.tight_vs_gamma, bounds.tight(data.gammas, 0.1, 0.01) * (
        1 - data.gammas))


def test_optimism_shows_mbie_eb_above_v_max_and_vmi_mbie_below(tiny):
    data = tiny["optimism"]
    eb, vmi, mbie = (data.methods.index(m) for m in ("mbie-eb", "vmi", "mbie"))
    for arr in (data.vs_scale[0], data.vs_gamma[0]):
        assert np.all(arr[vmi] <= 1 + 1e-9) and np.all(arr[mbie] <= 1 + 1e-9)
        assert np.all(arr[eb] >= arr[vmi] - 1e-9)
        assert np.all(arr[mbie] >= arr[vmi] - 1e-9)  # MBIE takes mass from the lowest values
    assert data.vs_scale[0, eb, -1] > 1.0  # lambda = 1: MBIE-EB is above V_MAX
    fig = fg.plot_optimism(data)
    left, right = fig.axes
    np.testing.assert_array_equal(_line(left, "MBIE-EB").get_ydata(), data.vs_scale[0, eb])
    np.testing.assert_array_equal(_line(left, "true").get_ydata(), [data.v_star_vs_scale[0]] * 2)
    np.testing.assert_array_equal(_line(right, "true").get_ydata(), data.v_star_vs_gamma[0])
    np.testing.assert_allclose(_line(right, "(1 - ").get_ydata(), 1 / (1 - data.gammas))
    (v_max,) = [ln for ln in right.lines if ln.get_label() == "$V_{MAX}$"]
    np.testing.assert_array_equal(v_max.get_ydata(), np.ones_like(data.gammas))


def test_exploration_draws_the_optimal_policy_on_the_reward_axes(tiny):
    data = tiny["exploration"]
    assert data.reward_mean.shape == data.reward_se.shape == (1, 2, data.checkpoints.size)
    assert data.checkpoints[-1] == 40
    fig = fg.plot_exploration(data)
    top, bottom = fig.axes
    np.testing.assert_array_equal(_line(top, "optimal").get_ydata(), data.oracle[0])
    np.testing.assert_array_equal(_line(bottom, "every step").get_ydata(), data.checkpoints)
    np.testing.assert_array_equal(_line(top, "vmi").get_ydata(), data.reward_mean[0, 0])
    # No policy collects more than r_max = 1 per step; none is suboptimal on more than t steps.
    assert np.all(data.reward_mean <= data.checkpoints + 1e-9)
    assert np.all(data.sample_complexity_mean <= data.checkpoints)


def test_cfn_monte_carlo_variance_matches_appendix_a1(tiny):
    data = tiny["cfn-variance"]
    n, d = data.counts.astype(float), data.dims.astype(float)
    np.testing.assert_allclose(data.theory, (2 / n**2 - 2 / n**3)[None, :] / d[:, None])
    # 4 first-order standard errors, plus the second-order O(Var / trials) term (the first
    # order vanishes at n = 2, d = 1, where z^2 is a fair 0/1 coin).
    tol = 4 * data.variance_se + 4 * data.theory / data.trials
    assert np.all(np.abs(data.variance - data.theory) <= tol)
    np.testing.assert_allclose(data.mean, 1 / n[None, :] + 0 * d[:, None], atol=0.05)
    left, right = fg.plot_cfn_variance(data).axes
    np.testing.assert_array_equal(_line(left, "Eq. A.1 / d, d=4").get_ydata(), data.theory[1])
    assert len(left.containers) == len(data.dims)  # the Monte Carlo error bars, same axes


def test_knownness_covering_set_bounds_hold(tiny):
    from tabular import knownness as kn

    data = tiny["knownness"]
    assert kn.is_covering(data.points[data.cover], data.points, data.eps)
    assert np.all(data.kappa_hat >= data.kappa - 1e-15)  # Eq. 5.10
    assert np.all(data.d_min_hat <= data.d_min + 1e-15)
    right = fg.plot_knownness(data).axes[1]
    np.testing.assert_array_equal(_line(right, "exact").get_ydata(), data.kappa)
    np.testing.assert_array_equal(_line(right, "covering-set").get_ydata(), data.kappa_hat)


def test_write_figures_rejects_unknown_names_among_new_ones(tmp_path):
    with pytest.raises(ValueError, match=r"\['optimsm'\]"):
        fg.write_figures(tmp_path, only=["optimism", "optimsm"])
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: fg.adversarial_gap_data([3.0]), r"eps_t_values\[0\]"),
        (lambda: fg.adversarial_gap_data(restarts=0), "restarts"),
        (lambda: fg.optimism_data(at="min"), "at"),
        (lambda: fg.optimism_data(envs=()), "envs"),
        (lambda: fg.exploration_data(steps=0), "steps"),
        (lambda: fg.cfn_variance_data([0, 2]), "counts"),
        (lambda: fg.cfn_variance_data(trials=1), "trials"),
        (lambda: fg.knownness_data(d0=0.0), "d0"),
    ],
)
def test_new_compute_functions_reject_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_write_figures_reports_each_figure_as_it_is_written(tmp_path):
    seen = []

    def on_written(name, seconds, paths):
        assert all(p.exists() for p in paths)  # called after the files are in place
        seen.append((name, seconds, paths))

    paths = fg.write_figures(tmp_path, only=["options", "figure-4-2"], on_written=on_written)
    assert [s[0] for s in seen] == ["options", "figure-4-2"]
    assert all(s[1] >= 0.0 for s in seen)
    assert [p for s in seen for p in s[2]] == paths


def test_figures_command_prints_one_progress_line_per_figure_to_stderr(tmp_path, capsys):
    from simlemma_app.cli import main

    out = tmp_path / "figs"
    code = main(["figures", "--out", str(out), "--only", "figure-4-2,options"])
    stdout, stderr = capsys.readouterr()
    assert code == 0
    # stdout lists the written files, one a line, as before; progress goes to stderr only.
    assert stdout.splitlines() == [
        str(out / f"{n}.{e}") for n in ("figure-4-2", "options") for e in ("png", "pdf")
    ]
    lines = stderr.splitlines()
    assert len(lines) == 3, stderr
    for line, name in zip(lines, ("figure-4-2", "options"), strict=False):
        assert re.fullmatch(rf"{name} +\d+\.\d s  {re.escape(str(out / name))}\.png, \.pdf", line)
    assert re.fullmatch(r"2 figures \(4 files\) in \d+\.\d s", lines[2])


def test_figures_command_help_names_every_figure(capsys):
    from simlemma_app.cli import main

    with pytest.raises(SystemExit) as exc:
        main(["figures", "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    text = "".join(out.split())  # a line may wrap (at a space or a hyphen)
    missing = [name for name in fg.FIGURES if name not in text]
    assert not missing, f"simlemma figures --help does not name {missing}"
    # Each name is followed by its registry description, one figure per entry of the list.
    for name, entry in fg.FIGURES.items():
        assert "".join((name + entry.description).split()) in text, name
    listed = [ln.split()[0] for ln in out.splitlines() if ln.startswith("  ") and ln.split()
              and ln.split()[0] in fg.FIGURES]
    assert listed == list(fg.FIGURES)


@pytest.mark.parametrize("only", ["figure-4-2,no-such-figure", "no-such-figure", ","])
def test_figures_command_rejects_an_unknown_only_name_pointing_to_the_list(
    only, tmp_path, capsys
):
    from simlemma_app.cli import main

    out = tmp_path / "figs"
    assert main(["figures", "--out", str(out), "--only", only]) == 2
    stdout, stderr = capsys.readouterr()
    assert stdout == ""
    lines = stderr.splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith("simlemma figures: error: --only")
    if "no-such-figure" in only:
        assert "'no-such-figure'" in lines[0]
        # only the unknown name is called unknown (a known one may be offered as a close match)
        assert "unknown figure name 'figure-4-2'" not in lines[0]
    else:
        assert "names no figure name" in lines[0]
    # a pointer to where the names are listed, never the whole list (issue: short messages)
    assert "simlemma figures --help" in lines[0] and len(lines[0]) < 200
    assert not out.exists()
    assert not out.exists()  # nothing was computed or written


def test_figures_command_exits_2_on_an_unknown_only_name_as_a_script(tmp_path):
    root = Path(__file__).resolve().parents[1]
    env = dict(os.environ, PYTHONPATH=str(root))
    res = subprocess.run(
        [sys.executable, "-m", "simlemma_app", "figures", "--out", str(tmp_path / "f"),
         "--only", "figure-4-3"],
        capture_output=True, text=True, env=env, check=False,
    )
    assert res.returncode == 2
    assert res.stderr.count("\n") == 1 and "'figure-4-3'" in res.stderr
    # close matches and a pointer to the list, not the whole list
    assert "simlemma figures --help" in res.stderr and len(res.stderr) < 200
    assert sum(name in res.stderr for name in fg.FIGURES) <= 3
