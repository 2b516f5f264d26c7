"""Bad input, across the public API and the command line: a clear exception naming the argument
(the API), one line on stderr and exit 2 (the CLI), never a traceback, never a silent wrong
answer. (Started here; more cases join as they are fixed.)"""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pytest

import tabular
from simlemma import bounds
from simlemma_app.cli import main


@pytest.mark.parametrize(
    "call, exc, needle",
    [
        (lambda: tabular.MDP(np.ones((1, 1, 1)) * (1 + 0j), [[1.0]], 0.9), TypeError, "P"),
        (lambda: tabular.MDP(np.ones((1, 1, 1)), np.array([[1.0 + 2j]]), 0.9), TypeError, "R"),
        (lambda: tabular.MDP(np.ones((1, 1, 1)), [[1.0]], 0.9 + 0j), TypeError, "gamma"),
        (lambda: bounds.optimal_policy_loss(0.9 + 0j, 0.1, 0.1), TypeError, "gamma"),
        (lambda: bounds.optimal_policy_loss(0.9, np.array([0.1 + 1e-9j]), 0.1), TypeError,
         "eps_t"),
    ],
)  # fmt: skip
def test_complex_input_is_refused_not_truncated(call, exc, needle):
    with pytest.raises(exc, match=needle):
        call()


def _cli(argv, capsys):
    try:
        code = main(argv)
    except SystemExit as e:  # argparse's own errors
        code = e.code
    err = capsys.readouterr().err
    return code, err


BOUNDS = ["bounds", "--eps-t", "0.1", "--eps-r", "0.01"]


@pytest.mark.parametrize(
    "argv, needle",
    [
        ([*BOUNDS, "--gamma", "0.5,,0.9"], "empty item"),
        ([*BOUNDS, "--gamma", "0.5,"], "empty item"),
        ([*BOUNDS, "--gamma", ","], "--gamma"),
        ([*BOUNDS, "--gamma", "0.9", "--horizon", "inf"], "--horizon"),
        ([*BOUNDS, "--gamma", "0.9", "--horizon", "1e400"], "--horizon"),
        ([*BOUNDS, "--gamma", "0.9", "--horizon", "nan"], "--horizon"),
        ([*BOUNDS, "--gamma", "0.9", "--n-states", "inf"], "--n-states"),
        ([*BOUNDS, "--gamma", "0.9", "--n-states", "2.5"], "--n-states"),
        (["witness", "tight-finite", "--horizon", "inf", "--eps-t", "0.1", "--eps-r", "0"],
         "--horizon"),
        (["nonsense"], "COMMAND"),
    ],
)  # fmt: skip
def test_cli_usage_errors_are_one_line_naming_the_option(argv, needle, capsys):
    code, err = _cli(argv, capsys)
    assert code == 2
    assert err.count("\n") == 1 and needle in err, err
    assert "Traceback" not in err


def test_compare_reports_a_text_file_as_not_an_npz(tmp_path, capsys):
    t = tmp_path / "m.txt"
    t.write_text("hello\n")
    code, err = _cli(["compare", str(t), str(t)], capsys)
    assert code == 2 and "not an .npz" in err and "pickle" not in err


def test_compare_names_gamma_when_it_is_an_array(tmp_path, capsys):
    f = tmp_path / "m.npz"
    np.savez(f, P=np.ones((1, 1, 1)), R=np.ones((1, 1)), gamma=np.array([0.9, 0.8]))
    code, err = _cli(["compare", str(f), str(f)], capsys)
    assert code == 2 and "gamma" in err and "scalar" in err


def test_explore_out_pointing_at_a_file_is_one_line(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("")
    code, err = _cli(["explore", "--steps", "5", "--seeds", "1", "--agents", "qlearning",
                      "--out", str(f), "--no-progress"], capsys)  # fmt: skip
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err


def test_a_closed_pipe_is_not_an_error():
    """``simlemma bounds ... --json | head -c 10``: the reader closes early; exit 0, no
    BrokenPipeError traceback."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "simlemma_app", "bounds", "--gamma",
         ",".join(f"{g:.3f}" for g in np.linspace(0.5, 0.99, 200)), "--eps-t", "0.1,0.2,0.3",
         "--eps-r", "0.01,0.02", "--json"],  # far more than a pipe's buffer
        stdout=subprocess.PIPE, stderr=subprocess.PIPE,
    )  # fmt: skip
    proc.stdout.read(10)
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait() == 0, err
    assert "BrokenPipeError" not in err and "Traceback" not in err


# ------------------------------------------------------------------ every bound, every argument
BOUND_FUNCTIONS = ("classic", "tight", "classic_vmax", "tight_vmax", "classic_finite",
                   "tight_finite", "options_classic", "options_tight", "optimal_policy_loss",
                   "overlap_drift", "l1_drift", "l1_drift_from_overlap")  # fmt: skip
GOOD = {"gamma": 0.9, "eps_t": 0.1, "eps_r": 0.05, "r_max": 1.0, "v_max": 10.0, "horizon": 5,
        "n_states": 3, "t": 3}  # fmt: skip
#: bad value -> the exception it must raise (a ValueError for a wrong number, a TypeError for
#: something that is not a real number)
BAD = {
    "nan": (float("nan"), ValueError),
    "inf": (float("inf"), ValueError),
    "-inf": (float("-inf"), ValueError),
    "negative": (-0.5, ValueError),
    "huge": (1e9, ValueError),
    "string": ("0.5", TypeError),
    "complex": (0.5 + 1j, TypeError),
    "none": (None, ValueError),
    "nan in an array": ([0.1, float("nan")], ValueError),
}


def _bound_cases():
    import inspect

    for name in BOUND_FUNCTIONS:
        params = [p for p in inspect.signature(getattr(bounds, name)).parameters if p in GOOD
                  and not (name == "optimal_policy_loss" and p == "v_max")]  # fmt: skip
        for p in params:
            for kind, (value, exc) in BAD.items():
                if kind == "huge" and p in ("horizon", "n_states", "t", "v_max", "r_max"):
                    continue  # large values are valid there
                yield pytest.param(name, params, p, value, exc, id=f"{name}-{p}-{kind}")


@pytest.mark.parametrize("name, params, arg, value, exc", list(_bound_cases()))
def test_every_bound_refuses_bad_arguments_by_name(name, params, arg, value, exc):
    kwargs = {p: GOOD[p] for p in params}
    getattr(bounds, name)(**kwargs)  # the good call works
    kwargs[arg] = value
    with pytest.raises(exc, match=arg):
        getattr(bounds, name)(**kwargs)


# ------------------------------------------------------------------ every command
@pytest.mark.parametrize(
    "argv, needle",
    [
        (["witness", "tight", "--gamma", "1.5", "--eps-t", "0.1", "--eps-r", "0"], "gamma"),
        (["witness", "tight", "--gamma", "nan", "--eps-t", "0.1", "--eps-r", "0"], "gamma"),
        (["witness", "tight-vmax", "--gamma", "0.9", "--eps-t", "0.1", "--eps-r", "0",
          "--v-max", "-1"], "v_max"),
        (["compare", "missing.npz", "missing.npz"], "no such file"),
        (["figures", "--only", "figure-9-9"], "figure-9-9"),
        (["figures", "--formats", "gif"], "--formats"),
        (["worst-case", "missing.npz", "--eps-t", "0.1", "--eps-r", "0"], "missing.npz"),
        (["explore", "--env", "nowhere", "--steps", "5", "--no-progress"], "env"),
        (["explore", "--agents", "mbie,,qlearning", "--steps", "5", "--no-progress"],
         "empty item"),
        (["explore", "--steps", "0", "--no-progress"], "steps"),
        (["explore", "--jobs", "0", "--no-progress"], "jobs"),
        (["explore", "--scheduler", "tcp://x:1", "--no-progress"], "--scheduler"),
        (["bench", "--only", "nothing"], "--only"),
        (["bench", "--repeat", "0"], "--repeat"),
        (["check", "--only", "thm-99", "--no-report"], "thm-99"),
        (["check", "--jobs", "0", "--no-report"], "--jobs"),
        (["check", "--store", "x", "--no-store", "--no-report"], "--store"),
        (["paper", "--profile", "huge"], "--profile"),
        (["deep", "run", "--env", "nowhere", "--no-progress"], "env"),
        (["validate", "nothing", "--no-progress"], "NAME"),
    ],
)  # fmt: skip
def test_every_command_reports_bad_input_in_one_line(argv, needle, capsys, tmp_path,
                                                     monkeypatch):  # fmt: skip
    monkeypatch.chdir(tmp_path)
    code, err = _cli(argv, capsys)
    assert code == 2, err
    assert err.strip().count("\n") == 0 and needle in err, err
    assert "Traceback" not in err


# ------------------------------------------------------------------ arrays: every dtype, shape
_P, _R = np.full((2, 2, 2), 0.5), np.zeros((2, 2))


@pytest.mark.parametrize(
    "P, R, gamma, exc, needle",
    [
        pytest.param(np.full((2, 2, 2), "0.5"), _R, 0.9, TypeError, "strings", id="P-str"),
        pytest.param(np.ones((2, 2, 2), bool), _R, 0.9, TypeError, "booleans", id="P-bool"),
        pytest.param(np.full((2, 2, 2), np.datetime64("2020-01-01")), _R, 0.9, TypeError,
                     "dates", id="P-datetime"),
        pytest.param(np.full((2, 2, 2), 0.5, dtype=object), _R, 0.9, None, None,
                     id="P-object-numbers-ok"),
        pytest.param(np.array([[[0.5, "a"]] * 2] * 2, dtype=object), _R, 0.9, TypeError,
                     "shape (2, 2, 2)", id="P-object-mixed"),
        pytest.param(np.full((2, 2, 2), 0.5, dtype=np.float16), _R, 0.9, None, None,
                     id="P-float16-ok"),
        pytest.param(np.full((2, 2, 2), 0.5, dtype=np.float32), _R, 0.9, None, None,
                     id="P-float32-ok"),
        pytest.param(np.full((2, 2, 2), 1, dtype=np.uint8), _R, 0.9, ValueError, "sums to",
                     id="P-uint8-not-stochastic"),
        pytest.param(np.full((2, 2), 0.5), _R, 0.9, ValueError, "shape", id="P-2d"),
        pytest.param(np.full((2, 2, 2, 1), 0.5), _R, 0.9, ValueError, "shape", id="P-4d"),
        pytest.param(np.full((2, 2, 3), 1 / 3), _R, 0.9, ValueError, "shape", id="P-not-square"),
        pytest.param(np.array([[[1.5, -0.5]] * 2] * 2), _R, 0.9, ValueError, "negative",
                     id="P-negative"),
        pytest.param(np.full((2, 2, 2), 0.45), _R, 0.9, ValueError, "sums to", id="P-rows"),
        pytest.param(np.zeros((0, 0, 0)), np.zeros((0, 0)), 0.9, ValueError, "at least one",
                     id="P-empty"),
        pytest.param([[[0.5, 0.5], [1.0]], [[0.5, 0.5], [0.5, 0.5]]], _R, 0.9, TypeError,
                     "length 2", id="P-ragged"),
        pytest.param(_P, np.zeros((2, 3)), 0.9, ValueError, "shape", id="R-shape"),
        pytest.param(_P, np.zeros(2), 0.9, ValueError, "shape", id="R-1d"),
        pytest.param(_P, np.array([[np.nan, 0], [0, 0]]), 0.9, ValueError, "R[0, 0]",
                     id="R-nan"),
        pytest.param(_P, np.array([[np.inf, 0], [0, 0]]), 0.9, ValueError, "R[0, 0]",
                     id="R-inf"),
        pytest.param(_P, np.full((2, 2), "x"), 0.9, TypeError, "strings", id="R-str"),
        pytest.param(_P, np.zeros((2, 2), bool), 0.9, TypeError, "booleans", id="R-bool"),
        pytest.param(_P, _R, 1.0, ValueError, "gamma", id="gamma-1"),
        pytest.param(_P, _R, -0.1, ValueError, "gamma", id="gamma-negative"),
        pytest.param(_P, _R, np.array([0.9, 0.8]), ValueError, "gamma", id="gamma-array"),
        pytest.param(_P, _R, "0.9", TypeError, "gamma", id="gamma-str"),
        pytest.param(_P, _R, True, TypeError, "gamma", id="gamma-bool"),
        pytest.param(_P, _R, float("nan"), ValueError, "gamma", id="gamma-nan"),
    ],
)  # fmt: skip
def test_model_arrays_of_every_dtype_and_shape(P, R, gamma, exc, needle):
    if exc is None:
        assert tabular.MDP(P, R, gamma).P.dtype == np.float64
        return
    with pytest.raises(exc, match=re.escape(needle)) as info:
        tabular.MDP(P, R, gamma)
    assert len(str(info.value)) < 200  # a description, never the whole array
