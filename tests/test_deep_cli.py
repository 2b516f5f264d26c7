"""``simlemma deep run``: a record written atomically, identical twice; bad input is one line."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

pytest.importorskip("torch")

from simlemma_app.cli import main  # noqa: E402

SMALL = ["--steps", "300", "--learning-starts", "50", "--batch-size", "16", "--no-progress"]


def test_run_writes_a_record_and_the_same_command_gives_the_same_bytes(tmp_path, capsys):
    argv = ["deep", "run", "--env", "riverswim", "--rule", "vmi", "--novelty", "exact-counts",
            "--kappa", "0.5", "--clip", *SMALL]  # fmt: skip
    assert main([*argv, "--out", str(tmp_path / "a")]) == 0
    assert main([*argv, "--out", str(tmp_path / "b")]) == 0
    out = capsys.readouterr().out
    assert "rule vmi" in out and "max Q / V_MAX" in out
    (rec,) = sorted((tmp_path / "a").glob("*[!g].json"))
    assert rec.name == "riverswim__vmi__exact-counts__kappa0.5__clip__seed0.json"
    assert rec.read_bytes() == (tmp_path / "b" / rec.name).read_bytes()
    data = json.loads(rec.read_text())
    assert data["config"]["rule"] == "vmi" and data["config"]["clip"] is True
    assert data["max_q_over_v_max"] <= 1.0 + 1e-6  # clipped targets, VMI bounded
    assert (tmp_path / "a" / rec.name.replace(".json", ".timing.json")).exists()
    assert not list((tmp_path / "a").glob(".*tmp"))  # no temporary file left behind


def test_novelty_and_env_options_reach_the_constructors(tmp_path, capsys):
    argv = ["deep", "run", "--env", "point-maze", "--rule", "doie", "--novelty", "knownness",
            "--novelty-arg", "d0=0.2", "--novelty-arg", "eps=0.05", *SMALL,
            "--out", str(tmp_path)]  # fmt: skip
    assert main(argv) == 0
    (rec,) = sorted(p for p in tmp_path.glob("*.json") if not p.name.endswith("timing.json"))
    cfg = json.loads(rec.read_text())["config"]
    assert cfg["novelty_kwargs"] == {"d0": 0.2, "eps": 0.05}


@pytest.mark.parametrize(
    "extra, needle",
    [
        (["--env", "nowhere"], "env"),
        (["--rule", "bbe"], "novelty"),
        (["--rule", "doie", "--novelty", "cfn"], "novelty"),
        (["--kappa", "-1"], "kappa"),
        (["--kappa", "nan"], "--kappa"),
        (["--gamma", "1"], "gamma"),
        (["--steps", "0"], "--steps"),
        (["--steps", "1e400"], "--steps"),
        (["--batch-size", "-3"], "--batch-size"),
        (["--agent", "ppo"], "agent"),
        (["--novelty", "knownness", "--rule", "doie", "--novelty-arg", "d0=-1"], "d0"),
        (["--novelty", "cfn", "--rule", "bbe", "--novelty-arg", "bogus=1"], "bogus"),
        (["--novelty-arg", "d0"], "--novelty-arg"),
        (["--novelty-arg", "d0=1"], "--novelty-arg"),
    ],
)
def test_bad_input_is_one_line_naming_the_argument_and_exit_2(extra, needle, capsys):
    argv = ["deep", "run", "--env", "riverswim", "--steps", "10", "--no-progress"]
    argv = [*argv[:2], *[a for a in argv[2:]], *extra]
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2
    last = err.strip().splitlines()[-1]
    assert needle in last, err
    assert "Traceback" not in err


def test_the_console_command_prints_no_traceback_on_bad_input():
    proc = subprocess.run(
        [sys.executable, "-m", "simlemma_app", "deep", "run", "--env", "nowhere", "--steps", "5"],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert proc.returncode == 2
    assert proc.stderr.strip().count("\n") == 0 and "env" in proc.stderr
