"""Ctrl-C: a command started as a terminal starts it (its own process group, SIGINT at its
default disposition) and sent SIGINT while it works stops within seconds, exits 130, prints
one line (what was interrupted and, where it resumes, that the same command continues), leaves
no temporary file, and resumes to the same bytes as an uninterrupted run."""

from __future__ import annotations

import importlib.util
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: a progress bar's line (tqdm writes to stderr), not a message
_BAR = re.compile(r"\d+%\|")
needs_torch = pytest.mark.skipif(importlib.util.find_spec("torch") is None,
                                 reason="needs torch")


def _start(args: list[str], env: dict[str, str]) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "simlemma_app", *args], cwd=ROOT, env=env,
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )


def _env(tmp_path: Path) -> dict[str, str]:
    return {**os.environ, "SIMLEMMA_RESULTS": str(tmp_path / "results"),
            "MPLBACKEND": "Agg", "PYTHONPATH": str(ROOT)}


def _interrupt(args, env, ready, limit=240.0):
    """Start ``args``; once ``ready()`` (or after ``limit`` s), send SIGINT to its process
    group as a terminal does; return (exit status, stderr, seconds from SIGINT to exit)."""
    p = _start(args, env)
    t0 = time.monotonic()
    while p.poll() is None and not ready() and time.monotonic() - t0 < limit:
        time.sleep(0.1)
    assert p.poll() is None, f"finished before it could be interrupted: {p.communicate()}"
    os.killpg(p.pid, signal.SIGINT)
    t1 = time.monotonic()
    try:
        _out, err = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        raise AssertionError("the command did not stop within 30 s of SIGINT") from None
    return p.returncode, err, time.monotonic() - t1


def _one_interrupt_line(code, err, seconds, what):
    lines = [x for x in err.strip().splitlines() if x.strip() and not _BAR.search(x)]
    assert code == 130, (code, err)
    assert len(lines) == 1 and "interrupted" in lines[0] and what in lines[0], err
    assert "Traceback" not in err
    assert seconds < 10, seconds


def _no_temporary_files(root: Path):
    assert not [p for p in root.rglob("*") if p.name.endswith(".tmp")]


def _files(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*.json"))}


EXPLORE = ["explore", "--env", "riverswim", "--agents", "mbie,qlearning", "--steps", "4000",
           "--seeds", "10", "--jobs", "2", "--no-progress"]


def test_explore_interrupted_resumes_to_the_same_records(tmp_path):
    env = _env(tmp_path)
    out = tmp_path / "ex"
    code, err, secs = _interrupt([*EXPLORE, "--out", str(out)], env,
                                 lambda: len(list(out.glob("*.json"))) >= 2)
    _one_interrupt_line(code, err, secs, "the same command continues")
    _no_temporary_files(tmp_path)
    done = len(list(out.glob("*.json")))
    assert done >= 2
    resumed = subprocess.run([sys.executable, "-m", "simlemma_app", *EXPLORE, "--out", str(out)],
                             cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    assert f"{20 - done} runs computed, {done} loaded" in resumed.stdout
    fresh = tmp_path / "fresh"
    subprocess.run([sys.executable, "-m", "simlemma_app", *EXPLORE, "--out", str(fresh)],
                   cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    assert _files(out) == _files(fresh)


def test_explore_interrupted_early_leaves_no_empty_directory(tmp_path):
    env = _env(tmp_path)
    out = tmp_path / "new" / "ex"
    t0 = time.monotonic()
    code, err, secs = _interrupt([*EXPLORE, "--out", str(out)], env,
                                 lambda: time.monotonic() - t0 > 2.0)
    _one_interrupt_line(code, err, secs, "interrupted")
    # finished runs are kept; a directory the run created and left empty is removed
    assert list(out.glob("*.json")) or not (tmp_path / "new").exists()


def test_check_interrupted_resumes_from_its_store(tmp_path):
    env = _env(tmp_path)
    store = tmp_path / "store"
    ids = "thm-1,adv-thm-1,adv-classic,sec-4.1.5,beyond-options,beyond-thm-2"
    args = ["check", "--only", ids, "--jobs", "2", "--store", str(store), "--no-report"]
    code, err, secs = _interrupt(args, env, lambda: len(list(store.glob("*.json"))) >= 1)
    _one_interrupt_line(code, err, secs, "the same command continues")
    _no_temporary_files(tmp_path)
    again = subprocess.run([sys.executable, "-m", "simlemma_app", *args], cwd=ROOT, env=env,
                           capture_output=True, text=True)
    assert again.returncode == 0, again.stderr


@needs_torch
def test_deep_run_interrupted_is_one_line_and_writes_nothing(tmp_path):
    env = _env(tmp_path)
    out = tmp_path / "deep"
    t0 = time.monotonic()
    code, err, secs = _interrupt(["deep", "run", "--steps", "200000", "--no-progress", "--out",
                                  str(out)], env, lambda: time.monotonic() - t0 > 6)
    _one_interrupt_line(code, err, secs, "no record was written")
    assert not out.exists() or not list(out.iterdir())


@needs_torch
def test_validate_interrupted_is_one_line(tmp_path):
    env = _env(tmp_path)
    out = tmp_path / "val"
    code, err, secs = _interrupt(["validate", "fitted-q", "--jobs", "2", "--no-progress",
                                  "--no-figure", "--out", str(out)], env,
                                 lambda: len(list((out / "records").glob("*.json"))) >= 1)
    _one_interrupt_line(code, err, secs, "the same command continues")
    _no_temporary_files(tmp_path)
