"""Error messages are one short line: list options name the culprit, close matches and where
the valid values are listed, never the whole list; empty lists are refused; an unreachable
dask scheduler is named and leaves no directory behind."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from simlemma_app.cli import main, short_message

ROOT = Path(__file__).resolve().parents[1]


def _err(argv, capsys) -> str:
    with pytest.raises(SystemExit) as info:
        code = main(argv)
        raise SystemExit(code)
    assert info.value.code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    return lines[0]


@pytest.mark.parametrize("argv, words", [
    (["check", "--only", "nosuch"], ["unknown claim id 'nosuch'", "simlemma check --list"]),
    (["check", "--only", "thm1"], ["did you mean 'thm-1'"]),
    (["check", "--only", ""], ["names no claim id"]),
    (["check", "--only", ",,"], ["names no claim id"]),
    (["check", "--only", "thm-1,,thm-2"], ["has an empty item"]),
    (["check", "--only", "a,b,c,d"], ["(and 3 more)"]),
    (["paper", "--only", "nosuch"], ["unknown claim id"]),
    (["paper", "--figures-only", "nosuch"], ["unknown figure name"]),
    (["figures", "--only", "figure42"], ["did you mean 'figure-4-2'"]),
    (["figures", "--only", ","], ["names no figure name"]),
    (["witness", "tigth"], ["invalid choice 'tigth'", "did you mean 'tight'"]),
])
def test_list_options_give_a_short_line(argv, words, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    line = _err(argv, capsys)
    for w in words:
        assert w in line, line
    assert len(line) < 200, line
    assert "sec-2.1.3" not in line  # never the whole list of ids


def test_check_list_prints_every_claim(capsys):
    from proofs_check.ledger import all_claims

    assert main(["check", "--list"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert [x.split()[0] for x in out] == [c.id for c in all_claims()]


def test_a_long_message_keeps_its_head_and_tail():
    msg = "--opt: " + "x" * 5000 + " the reason"
    short = short_message(msg)
    assert len(short) <= 170 and short.startswith("--opt: ") and short.endswith("the reason")
    assert len(short_message(msg, 100)) <= 100
    assert short_message("fine") == "fine"


def test_ledger_get_does_not_list_every_id():
    from proofs_check.ledger import get

    with pytest.raises(KeyError) as info:
        get("thm1")
    assert "thm-1" in str(info.value) and len(str(info.value)) < 200


def test_an_unreachable_scheduler_is_named_and_leaves_nothing(tmp_path):
    pytest.importorskip("dask.distributed")
    out = tmp_path / "new" / "ex"
    env = {**os.environ, "DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT": "1s",
           "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    r = subprocess.run([sys.executable, "-m", "simlemma_app", "explore", "--backend", "dask",
                        "--scheduler", "tcp://127.0.0.1:9", "--steps", "50", "--seeds", "1",
                        "--out", str(out), "--no-progress"], cwd=ROOT, env=env,
                       capture_output=True, text=True, timeout=120)
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1, r.stderr
    assert "scheduler = 'tcp://127.0.0.1:9': cannot connect" in lines[0]
    assert not (tmp_path / "new").exists()


def test_the_resource_trackers_cleanup_warnings_are_silenced_for_child_processes(monkeypatch):
    """After a Ctrl-C, loky's resource tracker (its own process) warns of the stopped
    workers' semaphores as it unlinks them; the command passes it a warnings filter through
    PYTHONWARNINGS, keeping whatever the user set."""
    from simlemma_app import cli

    monkeypatch.setenv("PYTHONWARNINGS", "default::DeprecationWarning")
    assert main(["bounds", "--gamma", "0.9", "--eps-t", "0.1", "--eps-r", "0.01"]) == 0
    filters = os.environ["PYTHONWARNINGS"].split(",")
    assert filters == ["default::DeprecationWarning", cli._TRACKER_QUIET]
    main(["bounds", "--gamma", "0.9", "--eps-t", "0.1", "--eps-r", "0.01"])  # not twice
    assert os.environ["PYTHONWARNINGS"].split(",") == filters
    out = subprocess.run(
        [sys.executable, "-c", "import warnings; warnings.warn_explicit('x', UserWarning, 'f', "
         "1, module='joblib.externals.loky.backend.resource_tracker')"],
        capture_output=True, text=True, check=True)  # fmt: skip
    assert out.stderr == ""


@pytest.mark.parametrize("exc", [RuntimeError("certificate x does not match the text that was "
                                              "solved; rerun simlemma check"),
                                 FloatingPointError("the iterates became non-finite")])
def test_a_computation_that_fails_is_one_line_not_a_traceback(exc, capsys, monkeypatch):
    from simlemma_app import cli

    def boom(args):
        raise exc

    monkeypatch.setattr(cli, "cmd_bounds", boom)
    assert cli.main(["bounds", "--gamma", "0.9", "--eps-t", "0.2", "--eps-r", "0.1"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("simlemma bounds: failed: ") and str(exc)[:20] in err


def test_a_subset_check_leaves_the_full_report_alone(tmp_path, capsys, monkeypatch):
    # `check --only thm-1,thm-2` once overwrote the committed 96-claim paper/claims.md (and
    # certificates under paper/proofs) with a two-claim report
    monkeypatch.chdir(tmp_path)
    (tmp_path / "paper").mkdir()
    full = tmp_path / "paper" / "claims.md"
    full.write_text("the full report\n")
    assert main(["check", "--only", "eq-2.5", "--no-store"]) == 0
    out = capsys.readouterr().out
    assert full.read_text() == "the full report\n"
    assert not (tmp_path / "paper" / "proofs").exists()
    assert "paper/claims.md is left as it is" in out
    # an explicit --report writes the subset's report there, and its certificates beside it
    assert main(["check", "--only", "eq-2.5", "--no-store", "--report", "sub/claims.md"]) == 0
    assert "eq-2.5" in (tmp_path / "sub" / "claims.md").read_text()
    assert full.read_text() == "the full report\n"


def test_report_and_no_report_exclude_each_other(capsys):
    assert main(["check", "--only", "eq-2.5", "--report", "x.md", "--no-report"]) == 2
    assert "--report and --no-report exclude each other" in capsys.readouterr().err
