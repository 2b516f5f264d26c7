"""``simlemma bench`` reports as it goes (one line per finished section, with its time and the
load average) and exits non-zero only for a target measured at its full size that fails."""

from __future__ import annotations

import re

import pytest

from simlemma_app.cli import main
from simlemma_app.commands import bench


def test_each_section_reports_one_line_as_it_finishes(capsys):
    assert main(["bench", "--quick", "--only", "threads,planning", "--repeat", "1"]) == 0
    err = capsys.readouterr().err.splitlines()
    lines = [x for x in err if x.startswith("bench: ")]
    assert [x.split()[1] for x in lines] == ["threads", "planning"]
    pattern = r"bench: \w+ finished in [\d.]+ \w+ \(.*; load average [\d.]+, [\d.]+, [\d.]+\)"
    assert all(re.fullmatch(pattern, x) for x in lines), lines


def test_the_sections_are_reported_to_the_caller_in_order():
    seen = []
    report = bench.run(quick=True, repeat=1, only=["threads"], on_section=seen.append)
    assert [e["section"] for e in seen] == ["threads"] == [e["section"]
                                                           for e in report["sections"]]
    assert seen[0]["seconds"] > 0 and len(seen[0]["load_average"]) == 3


def _fake_report(targets):
    return {"machine": {}, "settings": {"quick": True, "best_of": 1, "sections": []},
            "cases": [], "targets": targets, "threads": {}, "sections": []}


@pytest.mark.parametrize("targets, code", [
    ([{"target": "a", "measured": "1", "pass": False, "full_size": False}], 0),
    ([{"target": "a", "measured": "1", "pass": True, "full_size": True}], 0),
    ([{"target": "a", "measured": "1", "pass": False, "full_size": True}], 1),
    ([{"target": "a", "measured": "1", "pass": True, "full_size": False},
      {"target": "b", "measured": "1", "pass": False, "full_size": True}], 1),
])  # fmt: skip
def test_only_a_full_size_failure_makes_the_exit_status_non_zero(targets, code, monkeypatch,
                                                                 capsys):
    monkeypatch.setattr(bench, "run", lambda **kw: _fake_report(targets))
    monkeypatch.setattr(bench, "print_report", lambda report: None)
    assert main(["bench", "--quick"]) == code


def test_quick_targets_are_never_full_size():
    rep = bench._Report()
    rep.target("x", "1", False, quick=True)
    rep.target("y", "1", False, quick=False)
    assert [t["full_size"] for t in rep.targets] == [False, True]


@pytest.mark.skipif(not __import__("os").path.exists("/proc/self/status"), reason="needs /proc")
def test_the_memory_run_reports_its_own_peak_not_its_parents():
    # A child inherits its parent's resident-set high-water mark at fork, so wait4's
    # ru_maxrss of a small command run from a large process reports the large process: the
    # deep memory row once printed 1,377 MB for a 759 MB run that way.
    import os
    import subprocess
    import sys

    import numpy as np

    from simlemma_app.commands.bench_deep import _MEMORY_RUN

    ballast = np.ones(400 * 2**20 // 8)  # this process grows by 400 MB
    proc = subprocess.Popen([sys.executable, "-c", _MEMORY_RUN, "--help"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    _, status, usage = os.wait4(proc.pid, 0)
    err = proc.stderr.read()
    assert os.waitstatus_to_exitcode(status) == 0
    own = [int(x.split()[1]) for x in err.splitlines() if x.startswith("SIMLEMMA_PEAK_KB")]
    assert len(own) == 1 and own[0] < 300 * 1024, err
    assert usage.ru_maxrss > 400 * 1024  # the inherited figure the benchmark no longer uses
    assert ballast.sum() > 0


def test_the_commands_read_a_copy_of_the_committed_records(tmp_path):
    # The commands section times 'check' and 'figures' as they run in the checkout: with the
    # committed full-profile records, copied (the checkout is never written), so the
    # validate-* figures do not train their quick profiles first.
    import filecmp

    committed = sorted(p.parent.name for p in bench._CHECKOUT.glob("results/validate/*/full")
                       if (p / "summary.json").is_file())  # fmt: skip
    assert bench._stage_committed_records(str(tmp_path)) == committed
    for name in committed:
        ours = tmp_path / "results" / "validate" / name / "full"
        theirs = bench._CHECKOUT / "results" / "validate" / name / "full"
        files = sorted(f.relative_to(theirs) for f in theirs.rglob("*") if f.is_file())
        assert files and files == sorted(f.relative_to(ours) for f in ours.rglob("*")
                                         if f.is_file()), name  # fmt: skip
        assert all(filecmp.cmp(ours / f, theirs / f, shallow=False) for f in files), name
        assert ours.resolve() != theirs.resolve()


@pytest.mark.parametrize("threads, break_even, entries, expected", [
    (2, 1 << 20, 4_000_000, "ran in parallel (break-even 1,048,576 entries in this process)"),
    (2, 1 << 22, 4_000_000, "ran serially: this process measured its break-even at 4,194,304 "
                            "entries, above this input's 4,000,000"),
    (2, 1 << 20, 160_000, "ran serially (below 1,048,576 entries)"),
    (1, 1 << 20, 4_000_000, "ran serially (one numba thread)"),
])  # fmt: skip
def test_the_dense_row_says_whether_its_kernel_ran_in_parallel(threads, break_even, entries,
                                                               expected, monkeypatch):
    # The "numba 2 threads" row times whatever path the launch took; when this process's
    # break-even measurement came out above the input, the row must say it ran serially.
    pytest.importorskip("numba")
    from tabular import _kernels as K

    monkeypatch.setattr(K, "_parallel_min", break_even)
    monkeypatch.setattr(K, "n_threads", lambda: threads)
    assert bench._parallel_note(entries, 4_000) == (expected.startswith("ran in parallel"),
                                                    expected)


@pytest.mark.parametrize("S, break_even, expected", [
    (1000, 1 << 20, "; backups ran in parallel (break-even 1,048,576 entries in this process)"),
    (1000, 1 << 62, "; backups ran serially: this process measured its break-even "
                     "at 4,611,686,018,427,387,904 entries, above this input's "
                     "4,000,000"),
    (100, 1 << 20, "; backups ran serially (below 1,048,576 entries)"),
])  # fmt: skip
def test_the_solve_rows_say_whether_their_backups_ran_in_parallel(S, break_even, expected,
                                                                   monkeypatch):
    # tabular.solve's backups split into chunks by the model's S * A * S entries; a process
    # whose break-even measurement found none (as in the full run of 2026-12-21 23:31) times
    # the serial kernels, and the auto rows must say so.
    pytest.importorskip("numba")
    from types import SimpleNamespace

    from simlemma_app.commands import bench_solvers
    from tabular import _kernels as K

    monkeypatch.setattr(K, "_parallel_min", break_even)
    monkeypatch.setattr(K, "n_threads", lambda: 2)
    mdp = SimpleNamespace(n_states=S, n_actions=4)
    assert bench_solvers._backups_note(mdp) == expected
