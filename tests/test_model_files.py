"""``python -m simlemma``, ``simlemma witness --save`` and the shipped example model files.

One model file format: :func:`simlemma_app.cli.save_model` writes what ``_load_mdp`` (``compare``,
``worst-case``) reads; the examples in ``simlemma_app/data/models/`` are the output of the
commands in :data:`simlemma_app.examples.EXAMPLES`, and regenerate byte for byte.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tomllib
from fnmatch import fnmatch
from pathlib import Path

import numpy as np
import pytest

from simlemma import witnesses
from simlemma_app import examples
from simlemma_app.cli import _load_mdp, main, save_model
from tabular import MDP, FiniteHorizonMDP, OptionModel

ROOT = Path(__file__).resolve().parents[1]


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


# ---------------------------------------------------------------- python -m simlemma
def _python_m(*argv: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", *argv], capture_output=True, text=True,
                          cwd=ROOT, timeout=120)  # fmt: skip


def test_python_m_simlemma_is_the_simlemma_command():
    shim, app = _python_m("simlemma", "--help"), _python_m("simlemma_app", "--help")
    assert shim.returncode == app.returncode == 0
    assert shim.stdout == app.stdout and shim.stdout.startswith("usage: simlemma ")
    ran = _python_m("simlemma", "bounds", "--gamma", "0.9", "--eps-t", "0.2", "--eps-r", "0.1",
                    "--json")  # fmt: skip
    assert ran.returncode == 0, ran.stderr
    tight = [r for r in json.loads(ran.stdout) if r["bound"] == "tight"]
    assert tight[0]["value"] == pytest.approx(witnesses.tight(0.9, 0.2, 0.1).gap, rel=1e-12)


def test_python_m_simlemma_reports_bad_input_in_one_line():
    bad = _python_m("simlemma", "bounds", "--gamma", "2", "--eps-t", "0.1", "--eps-r", "0.1")
    assert bad.returncode == 2 and bad.stdout == ""
    assert len(bad.stderr.strip().splitlines()) == 1 and "gamma" in bad.stderr


def test_importing_the_shim_runs_nothing():
    done = subprocess.run([sys.executable, "-c", "import simlemma.__main__, sys; "
                           "print('simlemma_app' in sys.modules)"],
                          capture_output=True, text=True, cwd=ROOT, timeout=60)  # fmt: skip
    assert done.returncode == 0 and done.stdout.strip() == "False"


# ---------------------------------------------------------------- one writer, one reader
def _models() -> list:
    return [
        witnesses.tight(0.9, 0.2, 0.1).mdp_hat,
        witnesses.tight_finite(5, 0.5, 0.1).mdp_hat,
        witnesses.options_tight(0.8, 0.1, 0.1, 3).mdp_hat,
        witnesses.optimal_policy_loss_sharp(0.9, 0.2, 0.1).mdp,
    ]


@pytest.mark.parametrize("model", _models(), ids=["mdp", "finite", "options", "two-actions"])
def test_what_save_model_writes_load_reads_back_exactly(tmp_path, model):
    path = save_model(model, tmp_path / "m.npz")
    back = _load_mdp(str(path), "M")
    assert type(back) is type(model)
    np.testing.assert_array_equal(back.P, model.P)
    np.testing.assert_array_equal(back.R, model.R)
    if isinstance(model, FiniteHorizonMDP):
        assert back.horizon == model.horizon
    else:
        assert back.gamma == model.gamma
    with np.load(path, allow_pickle=False) as data:  # an ordinary .npz
        expected = {"P", "R", "horizon"} if isinstance(model, FiniteHorizonMDP) else (
            {"P", "R", "gamma", "kind"} if isinstance(model, OptionModel) else {"P", "R", "gamma"})
        assert set(data.files) == expected


def test_save_model_bytes_depend_only_on_the_model(tmp_path):
    model = _models()[0]
    a, b = save_model(model, tmp_path / "a.npz"), save_model(model, tmp_path / "b.npz")
    assert a.read_bytes() == b.read_bytes()


def test_save_model_refuses_what_is_not_a_model(tmp_path):
    with pytest.raises(TypeError, match="model must be a tabular MDP.*got dict"):
        save_model({"P": 1}, tmp_path / "m.npz")
    assert not (tmp_path / "m.npz").exists()


# ---------------------------------------------------------------- witness --save
SAVE_KINDS = [
    ["tight", "--gamma", "0.9", "--eps-t", "0.2", "--eps-r", "0.1"],
    ["sharp", "--gamma", "0.9", "--eps-t", "0.5", "--eps-r", "0.1", "--n-states", "3"],
    ["sharp-vmax", "--gamma", "0.8", "--eps-t", "0.3", "--eps-r", "0.1", "--v-max", "2"],
    ["tight-finite", "--horizon", "6", "--eps-t", "0.3", "--eps-r", "0.1"],
    ["options-tight", "--gamma", "0.8", "--eps-t", "0.1", "--eps-r", "0.1", "--n-states", "3"],
]


@pytest.mark.parametrize("argv", SAVE_KINDS, ids=[a[0] for a in SAVE_KINDS])
def test_witness_save_gives_compare_the_witness_gap(capsys, tmp_path, argv):
    m, m_hat = tmp_path / "out" / "m.npz", tmp_path / "out" / "m_hat.npz"
    code, out, _ = run(capsys, "witness", *argv, "--save", str(m), str(m_hat), "--json")
    assert code == 0
    wit = json.loads(out)  # --json output stays pure JSON
    code, out, err = run(capsys, "compare", str(m), str(m_hat), "--json")
    assert code == 0, err
    assert json.loads(out)["max_gap"] == pytest.approx(wit["gap"], rel=1e-12)


def test_witness_save_text_says_where(capsys, tmp_path):
    m, m_hat = str(tmp_path / "m.npz"), str(tmp_path / "m_hat.npz")
    code, out, _ = run(capsys, "witness", *SAVE_KINDS[0], "--save", m, m_hat)
    assert code == 0 and out.splitlines()[-1].startswith(f"saved        mdp to {m!r}")


@pytest.mark.parametrize("save, message", [
    (["same.npz", "same.npz"], "--save: M.npz and M_HAT.npz are the same file 'same.npz'"),
    (["adir", "m_hat.npz"], "--save 'adir' is a directory, expected a file name"),
])  # fmt: skip
def test_witness_save_bad_paths_are_one_line_usage_errors(capsys, tmp_path, monkeypatch, save,
                                                          message):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "adir").mkdir()
    code, out, err = run(capsys, "witness", *SAVE_KINDS[0], "--save", *save)
    assert code == 2 and out == ""
    assert err == f"simlemma witness: error: {message}\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["adir"]  # nothing written


def test_witness_save_is_not_offered_for_the_drift_chains(capsys, tmp_path):
    with pytest.raises(SystemExit) as exc:
        main(["witness", "l1-drift-sharp", "--eps-t", "0.5", "--t", "3", "--save",
              str(tmp_path / "a.npz"), str(tmp_path / "b.npz")])  # fmt: skip
    assert exc.value.code == 2
    assert "unrecognized arguments: --save" in capsys.readouterr().err


# ---------------------------------------------------------------- the shipped examples
def test_shipped_examples_are_exactly_what_their_commands_write(tmp_path):
    written = examples.write_examples(tmp_path)
    shipped = sorted(p.name for p in examples.example_dir().glob("*.npz"))
    assert sorted(p.name for p in written) == shipped  # none missing, none extra
    for name in examples.EXAMPLES:
        for new, old in zip(examples._pair(tmp_path, name), examples.example_files(name),
                            strict=True):  # fmt: skip
            assert new.read_bytes() == old.read_bytes(), (
                f"{old} is stale: regenerate with python -m simlemma_app.examples --write "
                "simlemma_app/data/models")


@pytest.mark.parametrize("name", list(examples.EXAMPLES))
def test_compare_runs_on_each_shipped_example(capsys, name):
    m, m_hat = examples.example_files(name)
    code, out, err = run(capsys, "compare", str(m), str(m_hat))
    assert code == 0, err
    assert "max |V - V_hat|" in out and "VIOLATED" not in out


DISCOUNTED = [n for n in examples.EXAMPLES
              if isinstance(_load_mdp(str(examples.example_files(n)[0]), "M"), MDP)]


def test_the_discounted_examples_are_the_documented_ones():
    assert DISCOUNTED == ["tight", "sharp-3-states", "policy-loss"]


@pytest.mark.parametrize("name", DISCOUNTED)
def test_worst_case_runs_on_each_discounted_example(capsys, name):
    m, _ = examples.example_files(name)
    code, out, err = run(capsys, "worst-case", str(m), "--eps-t", "0.2", "--eps-r", "0.1",
                         "--json")  # fmt: skip
    assert code == 0, err
    res = json.loads(out)
    tight = [b["value"] for b in res["bounds"] if b["bound"] == "tight"][0]
    assert 0 < res["max_width"] <= tight * (1 + 1e-12)  # the exact worst case within Theorem 1


def test_examples_are_package_data():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    globs = config["tool"]["setuptools"]["package-data"]["simlemma_app"]
    files = [p.relative_to(ROOT / "simlemma_app").as_posix()
             for p in examples.example_dir().iterdir()]  # fmt: skip
    assert files and all(any(fnmatch(f, g) for g in globs) for f in files)


def test_examples_listing_names_every_file_and_its_command():
    done = _python_m("simlemma_app.examples")
    assert done.returncode == 0, done.stderr
    for name in examples.EXAMPLES:
        m, m_hat = examples.example_files(name)
        assert str(m) in done.stdout and str(m_hat) in done.stdout
        assert f"simlemma witness {' '.join(examples.EXAMPLES[name])} --save {name}.npz" in (
            done.stdout)


def test_an_unknown_example_is_named():
    with pytest.raises(KeyError, match="name = 'nope' is not an example; examples: tight"):
        examples.example_files("nope")
