"""Bad input, across the public API and the command line: a clear exception naming the argument
(the API), one line on stderr and exit 2 (the CLI), never a traceback, never a silent wrong
answer. (Started here; more cases join as they are fixed.)"""

from __future__ import annotations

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
