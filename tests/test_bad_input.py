"""Bad input, across the public API and the command line: a clear exception naming the argument
(the API), one line on stderr and exit 2 (the CLI), never a traceback, never a silent wrong
answer. (Started here; more cases join as they are fixed.)"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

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


@pytest.fixture
def tmp_path():
    """A temporary directory with a short path, for this module instead of pytest's own.

    The command line shortens an error line to ``cli.MAX_LINE`` characters, and these tests
    require the whole path of the bad file in it. Under pytest's base directory the paths are
    55-70 characters long (longer still in a worker of ``pytest -n``, which adds
    ``popen-gwN/``), which leaves some messages a few characters over the limit; here they
    are about 20 characters long, whatever the base directory."""
    d = Path(tempfile.mkdtemp(prefix="sl-"))
    yield d
    shutil.rmtree(d, ignore_errors=True)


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
#: Every bound of the registry, the sharp ones included.
BOUND_FUNCTIONS = tuple(info.name for info in bounds.BOUND_INFO)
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
        signature = inspect.signature(getattr(bounds, name)).parameters
        params = [p for p in signature if p in GOOD
                  and not (name.startswith("optimal_policy_loss") and p == "v_max")]  # fmt: skip
        for p in params:
            for kind, (value, exc) in BAD.items():
                if kind == "huge" and p in ("horizon", "n_states", "t", "v_max", "r_max"):
                    continue  # large values are valid there
                if kind == "none" and signature[p].default is None:
                    continue  # None is the documented default (sharp*: models of any size)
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


# ------------------------------------------------------------------ malformed input files
ROOT = hasattr(os, "geteuid") and os.geteuid() == 0
needs_non_root = pytest.mark.skipif(ROOT, reason="root reads and writes through chmod 000")


def _one_line(code, err, *needles):
    """Exit 2, one line on stderr naming every needle, no traceback."""
    assert code == 2, err
    assert err.count("\n") == 1 and err.endswith("\n"), err
    assert "Traceback" not in err
    for needle in needles:
        assert needle in err, (needle, err)


_GOOD_P, _GOOD_R = np.full((2, 2, 2), 0.5), np.array([[0.0, 1.0], [0.5, 0.2]])


class _Alarm:
    """Unpickling this touches ``path``: proof that a file was (or was not) unpickled."""

    def __init__(self, path):
        self.path = str(path)

    def __reduce__(self):
        return (open, (self.path, "w"))


def _write_model(path, kind, tmp_path):
    """A malformed model file of kind ``kind`` at ``path``."""
    good = {"P": _GOOD_P, "R": _GOOD_R, "gamma": 0.9}
    if kind == "empty":
        path.write_bytes(b"")
    elif kind == "truncated":
        np.savez(tmp_path / "full.npz", **good)
        data = (tmp_path / "full.npz").read_bytes()
        path.write_bytes(data[: len(data) // 2])
    elif kind == "corrupt-member":  # a valid zip directory, a damaged compressed member
        np.savez_compressed(tmp_path / "full.npz", P=np.random.default_rng(0).random((30, 4, 30)),
                            R=np.zeros((30, 4)), gamma=0.9)  # fmt: skip
        data = bytearray((tmp_path / "full.npz").read_bytes())
        for i in range(200, 400):
            data[i] ^= 0xFF
        path.write_bytes(bytes(data))
    elif kind == "text":
        path.write_text("P = [[0.5, 0.5]]\n")
    elif kind == "npy-not-npz":
        with open(path, "wb") as f:
            np.save(f, _GOOD_P)
    elif kind == "wrong-keys":
        np.savez(path, A=_GOOD_P, B=_GOOD_R)
    elif kind == "missing-R":
        np.savez(path, P=_GOOD_P, gamma=0.9)
    elif kind == "missing-gamma":
        np.savez(path, P=_GOOD_P, R=_GOOD_R)
    elif kind == "P-not-square":
        np.savez(path, **{**good, "P": np.full((2, 2, 3), 1 / 3)})
    elif kind == "R-shape":
        np.savez(path, **{**good, "R": np.zeros((3, 2))})
    elif kind == "P-nan":
        P = _GOOD_P.copy()
        P[0, 1, 0] = np.nan
        np.savez(path, **{**good, "P": P})
    elif kind == "R-nan":
        R = _GOOD_R.copy()
        R[1, 0] = np.nan
        np.savez(path, **{**good, "R": R})
    elif kind == "gamma-nan":
        np.savez(path, **{**good, "gamma": np.nan})
    elif kind == "gamma-array":
        np.savez(path, **{**good, "gamma": np.array([0.9, 0.8])})
    elif kind == "P-strings":
        np.savez(path, **{**good, "P": np.full((2, 2, 2), "0.5")})
    elif kind == "P-bool":
        np.savez(path, **{**good, "P": np.ones((2, 2, 2), bool)})
    elif kind == "R-complex":
        np.savez(path, **{**good, "R": _GOOD_R + 1j})
    elif kind == "gamma-string":
        np.savez(path, **{**good, "gamma": "0.9"})
    elif kind == "P-object":
        np.savez(path, **{**good, "P": np.array([[[_Alarm(tmp_path / "ALARM"), 0.5]] * 2] * 2,
                                              dtype=object)})  # fmt: skip
    elif kind == "kind-unknown":
        np.savez(path, **good, kind="pomdp")
    elif kind == "directory":
        path.mkdir()
    elif kind == "missing":
        pass
    else:  # pragma: no cover
        raise AssertionError(kind)


#: kind of malformed model file -> what the one-line message must say besides the file name
MODEL_FILES = {
    "empty": "not an .npz", "truncated": "not an .npz", "corrupt-member": "cannot read",
    "text": "not an .npz", "npy-not-npz": "not an .npz", "wrong-keys": "lacks array(s)",
    "missing-R": "'R'", "missing-gamma": "gamma", "P-not-square": "shape of P",
    "R-shape": "R", "P-nan": "P[0, 1, 0] = nan", "R-nan": "R[1, 0] = nan",
    "gamma-nan": "gamma = nan", "gamma-array": "scalar", "P-strings": "strings",
    "P-bool": "booleans", "R-complex": "R", "gamma-string": "gamma", "P-object": "pickled",
    "kind-unknown": "kind", "directory": "is a directory", "missing": "no such file",
}  # fmt: skip


@pytest.mark.parametrize("kind", MODEL_FILES)
@pytest.mark.parametrize("command", ["worst-case", "compare"])
def test_a_malformed_model_file_is_one_line_naming_it(command, kind, tmp_path, capsys):
    bad = tmp_path / "bad.npz"
    _write_model(bad, kind, tmp_path)
    good = tmp_path / "good.npz"
    np.savez(good, P=_GOOD_P, R=_GOOD_R, gamma=0.9)
    argv = ([command, str(bad), "--eps-t", "0.1", "--eps-r", "0"] if command == "worst-case"
            else [command, str(good), str(bad)])  # fmt: skip
    code, err = _cli(argv, capsys)
    label = "M" if command == "worst-case" else "M_HAT"
    _one_line(code, err, label, str(bad), MODEL_FILES[kind])
    assert not (tmp_path / "ALARM").exists()  # an object array is never unpickled


def test_worst_case_needs_a_discounted_model(tmp_path, capsys):
    f = tmp_path / "h.npz"
    np.savez(f, P=_GOOD_P, R=_GOOD_R, horizon=3)
    _one_line(*_cli(["worst-case", str(f), "--eps-t", "0.1", "--eps-r", "0"], capsys), "M",
              "discounted")  # fmt: skip


def _write_array(path, kind, tmp_path):
    if kind == "empty":
        path.write_bytes(b"")
    elif kind == "truncated":
        np.save(tmp_path / "full.npy", np.zeros((2, 2)))
        path.write_bytes((tmp_path / "full.npy").read_bytes()[:-10])
    elif kind == "text":
        path.write_text("0.1 0.2\n")
    elif kind == "npz":
        with open(path, "wb") as f:
            np.savez(f, a=np.zeros((2, 2)))
    elif kind == "object":
        np.save(path, np.array([[_Alarm(tmp_path / "ALARM"), 0.1]] * 2, dtype=object),
                allow_pickle=True)  # fmt: skip
    elif kind == "directory":
        path.mkdir()
    elif kind == "nan":
        np.save(path, np.array([[0.1, np.nan], [0.0, 0.0]]))
    elif kind == "shape":
        np.save(path, np.zeros(3))
    elif kind == "strings":
        np.save(path, np.full((2, 2), "0.1"))
    else:  # pragma: no cover
        raise AssertionError(kind)


#: kind of malformed .npy -> what the message must say
ARRAY_FILES = {"empty": "not an .npy", "truncated": "cannot read", "text": "not an .npy",
               "npz": ".npz archive", "object": "pickled", "directory": "is a directory"}
#: kinds that load and are refused by the value check, which names the argument
ARRAY_VALUES = {"nan": "= nan", "shape": "shape", "strings": ""}  # "strings" or "dtype <U3"


@pytest.mark.parametrize("kind", [*ARRAY_FILES, *ARRAY_VALUES])
@pytest.mark.parametrize("flag", ["--eps-t", "--eps-r", "--policy"])
def test_worst_case_array_files_are_refused_in_one_line(flag, kind, tmp_path, capsys):
    model = tmp_path / "m.npz"
    np.savez(model, P=_GOOD_P, R=_GOOD_R, gamma=0.9)
    bad = tmp_path / "bad.npy"
    _write_array(bad, kind, tmp_path)
    args = {"--eps-t": "0.1", "--eps-r": "0.0"}
    args[flag] = str(bad)
    argv = ["worst-case", str(model), *(x for kv in args.items() for x in kv)]
    code, err = _cli(argv, capsys)
    if kind in ARRAY_FILES:
        _one_line(code, err, flag, str(bad), ARRAY_FILES[kind])
    else:
        name = flag[2:].replace("-", "_")
        _one_line(code, err, name, ARRAY_VALUES[kind])
    assert not (tmp_path / "ALARM").exists()


@pytest.mark.parametrize("flag", ["--eps-t", "--policy"])
def test_worst_case_missing_array_file_names_the_option(flag, tmp_path, capsys):
    model = tmp_path / "m.npz"
    np.savez(model, P=_GOOD_P, R=_GOOD_R, gamma=0.9)
    argv = ["worst-case", str(model), "--eps-t", "0.1", "--eps-r", "0"]
    argv += [flag, str(tmp_path / "nope.npy")]
    _one_line(*_cli(argv, capsys), flag, "nope.npy")


def _unreadable(tmp_path):
    f = tmp_path / "locked.npz"
    np.savez(f, P=_GOOD_P, R=_GOOD_R, gamma=0.9)
    return f


@needs_non_root
@pytest.mark.parametrize("command", ["worst-case", "compare"])
def test_an_unreadable_model_file_is_one_line(command, tmp_path, capsys):
    f = _unreadable(tmp_path)
    f.chmod(0)
    try:
        argv = ([command, str(f), "--eps-t", "0.1", "--eps-r", "0"] if command == "worst-case"
                else [command, str(f), str(f)])  # fmt: skip
        _one_line(*_cli(argv, capsys), str(f), "not readable")
    finally:
        f.chmod(0o644)


@pytest.mark.parametrize("command", ["worst-case", "compare"])
def test_an_unreadable_model_file_is_one_line_simulated(command, tmp_path, capsys, monkeypatch):
    """The same as above where chmod cannot lock root out: the permission check is the hook."""
    import simlemma_app.cli as cli

    f = _unreadable(tmp_path)
    monkeypatch.setattr(cli, "_readable", lambda p: Path(p) != f)
    argv = ([command, str(f), "--eps-t", "0.1", "--eps-r", "0"] if command == "worst-case"
            else [command, str(f), str(f)])  # fmt: skip
    _one_line(*_cli(argv, capsys), str(f), "not readable")


def test_an_unreadable_radius_file_is_one_line_simulated(tmp_path, capsys, monkeypatch):
    import simlemma_app.cli as cli

    model = _unreadable(tmp_path)
    radius = tmp_path / "e.npy"
    np.save(radius, np.zeros((2, 2)))
    monkeypatch.setattr(cli, "_readable", lambda p: Path(p) != radius)
    argv = ["worst-case", str(model), "--eps-t", str(radius), "--eps-r", "0"]
    _one_line(*_cli(argv, capsys), "--eps-t", str(radius), "not readable")


def test_compare_policy_empty_file_is_one_line(tmp_path, capsys):
    model = _unreadable(tmp_path)
    empty = tmp_path / "pi.npy"
    empty.write_bytes(b"")
    code, err = _cli(["compare", str(model), str(model), "--policy", str(empty)], capsys)
    _one_line(code, err, "--policy", str(empty))


# ------------------------------------------------------------------ output paths, up front
def _slow(*_args, **_kwargs):  # pragma: no cover - reaching it is the failure
    raise AssertionError("the long computation started before the output path was checked")


def _no_computation(monkeypatch):
    """Make every long computation fail: a path error must come before it."""
    import importlib.util

    import simlemma_app.commands.bench as bench
    import simlemma_app.figures as figures
    import simlemma_app.paper as paper
    import tabular.explore

    monkeypatch.setattr(tabular.explore, "sweep", _slow)
    monkeypatch.setattr(figures, "write_figures", _slow)
    monkeypatch.setattr(paper, "build_paper", _slow)
    monkeypatch.setattr(bench, "run", _slow)
    if importlib.util.find_spec("torch") is not None:
        import deep.run
        import deep.validate.runner

        monkeypatch.setattr(deep.run, "run", _slow)
        monkeypatch.setattr(deep.validate.runner, "validate", _slow)


#: every option that writes: (argv before the option, option, "dir" or "file")
WRITERS = [
    (["explore", "--steps", "5", "--seeds", "1", "--agents", "qlearning", "--no-progress"],
     "--out", "dir"),
    (["explore", "--steps", "5", "--seeds", "1", "--agents", "qlearning", "--no-progress",
      "--out", "OK"], "--timings", "file"),
    (["figures", "--only", "figure-4-2"], "--out", "dir"),
    (["paper", "--no-figures", "--out", "OK"], "--out", "dir"),
    (["paper", "--out", "OK"], "--figures", "dir"),
    (["deep", "run", "--env", "riverswim", "--steps", "10", "--no-progress"], "--out", "dir"),
    (["validate", "fitted-q", "--no-progress"], "--out", "dir"),
    (["bench", "--quick", "--only", "dense"], "--json", "file"),
    (["bench", "--quick", "--only", "dense"], "--markdown", "file"),
]  # fmt: skip
_WRITER_IDS = [f"{a[0]}{'-' + a[1] if a[0] == 'deep' else ''}{o}" for a, o, _ in WRITERS]


def _bad_path(tmp_path, problem, kind):
    """A path that ``problem`` makes unusable for an output of ``kind``."""
    f = tmp_path / "a-file"
    f.write_text("x")
    if problem == "existing-file":
        return f
    if problem == "under-a-file":
        return f / "sub" / ("out.json" if kind == "file" else "out")
    if problem == "a-directory":
        return tmp_path
    locked = tmp_path / "locked"
    locked.mkdir()
    return locked / ("out.json" if kind == "file" else "out")


def _paths_argv(base, option, tmp_path, path):
    argv = [str(tmp_path / "ok") if a == "OK" else a for a in base]
    return [*argv, option, str(path)]


@pytest.mark.parametrize("base, option, kind", WRITERS, ids=_WRITER_IDS)
@pytest.mark.parametrize("problem", ["existing-file", "under-a-file", "unwritable"])
def test_every_output_option_checks_its_path_before_computing(
    base, option, kind, problem, tmp_path, capsys, monkeypatch
):
    if base[0] in ("deep", "validate"):
        pytest.importorskip("torch")  # the deep layer
    if problem == "existing-file" and kind == "file":
        problem = "a-directory"  # an existing file is a fine target for a file option
    path = _bad_path(tmp_path, problem, kind)
    _no_computation(monkeypatch)
    if problem == "unwritable":
        import simlemma_app.cli as cli

        monkeypatch.setattr(cli, "_writable", lambda d: Path(d).name != "locked")
    code, err = _cli(_paths_argv(base, option, tmp_path, path), capsys)
    _one_line(code, err, option, repr(str(path)))


@needs_non_root
@pytest.mark.parametrize("base, option, kind", WRITERS, ids=_WRITER_IDS)
def test_every_output_option_refuses_a_real_unwritable_directory(base, option, kind, tmp_path,
                                                                 capsys, monkeypatch):  # fmt: skip
    if base[0] in ("deep", "validate"):
        pytest.importorskip("torch")
    path = _bad_path(tmp_path, "unwritable", kind)
    path.parent.chmod(0o500)
    _no_computation(monkeypatch)
    try:
        code, err = _cli(_paths_argv(base, option, tmp_path, path), capsys)
    finally:
        path.parent.chmod(0o700)
    _one_line(code, err, option, "not writable")


@pytest.mark.parametrize("helper, problem, needle", [
    ("output_dir", "existing-file", "exists and is not a directory"),
    ("output_dir", "under-a-file", "is a file, not a directory"),
    ("output_file", "a-directory", "is a directory"),
    ("output_file", "under-a-file", "is a file, not a directory"),
])  # fmt: skip
def test_path_helpers_name_the_option_and_the_path(helper, problem, needle, tmp_path):
    import simlemma_app.cli as cli

    kind = "file" if helper == "output_file" else "dir"
    path = _bad_path(tmp_path, problem, kind)
    with pytest.raises(cli.UsageError, match=re.escape(needle)) as info:
        getattr(cli, helper)(path, "--opt")
    assert "--opt" in str(info.value) and str(path) in str(info.value)


def test_path_helpers_accept_new_and_existing_paths(tmp_path):
    import simlemma_app.cli as cli

    assert cli.output_dir(tmp_path, "--out") == tmp_path
    assert cli.output_dir(tmp_path / "new" / "deeper", "--out") == tmp_path / "new" / "deeper"
    assert not (tmp_path / "new").exists()  # checking creates nothing
    (tmp_path / "old.json").write_text("{}")
    assert cli.output_file(tmp_path / "old.json", "--json") == tmp_path / "old.json"
    assert cli.output_file(tmp_path / "a" / "b.json", "--json") == tmp_path / "a" / "b.json"


#: check's file options; path errors come after the ledger run and do not name the option
#: (check.py is not this file's; see the reason)
CHECK_WRITERS = [
    (["check", "--only", "thm-1", "--no-store", "--no-report"], "--json", "file"),
    (["check", "--only", "thm-1", "--no-store"], "--report", "file"),
    (["check", "--only", "thm-1", "--no-report"], "--store", "dir"),
    (["check", "--only", "thm-1", "--no-store", "--no-report"], "--proofs", "dir"),
]


def _check_cases():
    for base, option, kind in CHECK_WRITERS:
        for problem in ("existing-file", "under-a-file", "unwritable"):
            yield pytest.param(base, option, kind, problem, id=f"{problem}-{option}")


@pytest.mark.parametrize("base, option, kind, problem", list(_check_cases()))
def test_check_output_options_check_their_paths_first(base, option, kind, problem, tmp_path,
                                                      capsys, monkeypatch):  # fmt: skip
    import proofs_check.runner

    if problem == "existing-file" and kind == "file":
        problem = "a-directory"
    path = _bad_path(tmp_path, problem, kind)
    monkeypatch.setattr(proofs_check.runner, "run_ledger", _slow)
    if problem == "unwritable":
        import simlemma_app.cli as cli

        monkeypatch.setattr(cli, "_writable", lambda d: Path(d).name != "locked")
    code, err = _cli([*base, option, str(path)], capsys)
    _one_line(code, err, option, repr(str(path)))
