"""Writes that fail: a full disk (a small tmpfs, where this machine lets the tests mount one)
and a read-only directory. Each ends in one line naming the file and the option that chose it;
nothing half-written is left, and a run that created a directory and wrote nothing to it
removes it again."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import uuid
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: a progress bar's line (tqdm writes to stderr), not a message
_BAR = re.compile(r"\d+%\|")


@pytest.fixture
def small_fs(tmp_path):
    """A mounted tmpfs of a given size (skipped where mounting is not allowed)."""
    mounts = []

    def make(size: str, read_only: bool = False) -> Path:
        d = tmp_path / f"fs-{uuid.uuid4().hex[:6]}"
        d.mkdir()
        opts = f"size={size}" + (",ro" if read_only else "")
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", opts, "tmpfs", str(d)],
                           capture_output=True, text=True)
        if r.returncode != 0:
            pytest.skip(f"cannot mount a tmpfs here: {r.stderr.strip()[:80]}")
        mounts.append(d)
        return d

    yield make
    for d in mounts:
        subprocess.run(["umount", "-l", str(d)], capture_output=True)


def _run(*args: str, tmp_path: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "SIMLEMMA_RESULTS": str(tmp_path / "results"), "MPLBACKEND": "Agg",
           "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "simlemma_app", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=600)


def _one_line(r: subprocess.CompletedProcess, *words: str) -> str:
    lines = [x for x in r.stderr.strip().splitlines() if x.strip() and not _BAR.search(x)]
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert len(lines[0]) < 300
    return lines[0]


def _no_tmp(root: Path) -> None:
    assert not [p for p in root.rglob("*") if p.name.endswith(".tmp")]


def test_explore_on_a_full_disk_names_the_file_and_the_option(small_fs, tmp_path):
    fs = small_fs("48k")
    out = fs / "ex"
    r = _run("explore", "--env", "riverswim", "--agents", "mbie,qlearning", "--steps", "300",
             "--seeds", "40", "--out", str(out), "--no-progress", tmp_path=tmp_path)
    line = _one_line(r, "--out", "No space left on device", ".json' under --out")
    assert "cannot write" in line and len(line) <= 200
    assert str(out) in line or "..." in line  # the path, or its start and end
    _no_tmp(fs)
    for rec in out.glob("*.json"):  # what was written is whole
        json.loads(rec.read_text())


def test_paper_on_a_full_disk_writes_nothing(small_fs, tmp_path):
    fs = small_fs("48k")
    out = fs / "paper"
    r = _run("paper", "--only", "thm-1,thm-2,eq-4.10", "--no-figures", "--out", str(out),
             tmp_path=tmp_path)
    _one_line(r, "--out", "No space left on device")
    assert not out.exists()  # not report.md and report.tex without claims.md
    _no_tmp(fs)


def test_check_report_on_a_full_disk_is_one_line(small_fs, tmp_path):
    fs = small_fs("16k")
    report = fs / "sub" / "claims.md"
    r = _run("check", "--only", "thm-1,thm-2,eq-4.10", "--report", str(report),
             tmp_path=tmp_path)
    line = _one_line(r, "No space left on device")
    assert "--report" in line or "--proofs" in line
    _no_tmp(fs)


def test_a_read_only_directory_is_refused_before_any_work(small_fs, tmp_path):
    fs = small_fs("1m", read_only=True)
    for args, option in ((["explore", "--steps", "100", "--seeds", "1", "--out", str(fs / "x")],
                          "--out"),
                         (["check", "--only", "thm-1", "--report", str(fs / "c.md")],
                          "--report"),
                         (["paper", "--only", "thm-1", "--no-figures", "--out", str(fs)],
                          "--out")):
        r = _run(*args, tmp_path=tmp_path)
        _one_line(r, option, "not writable")
