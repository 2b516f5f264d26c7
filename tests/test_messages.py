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
