"""Console output: one number format per column, aligned columns, never a float's full repr,
never ``-0``, never rounding noise such as ``1e-16`` (simlemma_app/_format.py and the commands
that print through it: worst-case, explore, bench, deep run, validate, figures)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from simlemma_app import _format as f
from simlemma_app.cli import main

NOISE = re.compile(r"e-1\d|e-0[5-9]|\b-0(\.0+)?\b|0\.\d*0000000\d|\d\.\d{12,}")


def _clean(text: str) -> None:
    """No exponent noise, no negative zero, no full float repr."""
    bad = NOISE.search(text)
    assert bad is None, (bad.group(0), text)


@pytest.mark.parametrize(
    "call, expected",
    [
        (lambda: f.sig(-0.0), "0"),
        (lambda: f.sig(0.1 + 0.2), "0.3"),
        (lambda: f.sig(2 / 3), "0.6667"),
        (lambda: f.sig(np.int64(7)), "7"),
        (lambda: f.sig(float("nan")), "nan"),
        (lambda: f.sig(None), "-"),
        (lambda: f.fixed(-1e-9), "0.0000"),
        (lambda: f.fixed(-0.5, 2), "-0.50"),
        (lambda: f.fixed(1234.5, 0, thousands=True), "1,234"),
        (lambda: f.sig_column([7.75, 1e-16, -2e-16]), ["7.75", "0", "0"]),
        (lambda: f.seconds(0.00099995), "1 ms"),
        (lambda: f.seconds(0.99995), "1 s"),
        (lambda: f.seconds(2.5e-6), "2.5 us"),
        (lambda: f.seconds(float("nan")), "-"),
        (lambda: f.nested({"a": [0.1 + 0.2, -0.0, 3], "b": True}), "{a: [0.3, 0, 3], b: True}"),
    ],
)
def test_number_formats(call, expected):
    assert call() == expected


def test_table_right_aligns_numbers_and_left_aligns_text():
    text = f.table(["name", "value"], [["a", "1.5"], ["longer", "-22.25"]])
    lines = text.splitlines()
    assert lines == ["name     value", "a          1.5", "longer  -22.25"]
    md = f.markdown_table(["name", "value"], [["a", "1.5"], ["longer", "-22.25"]])
    assert len({len(line) for line in md.splitlines()}) == 1
    assert "---:|" in md.splitlines()[1]


def _model(tmp_path):
    path = tmp_path / "m.npz"
    rng = np.random.default_rng(3)
    P = rng.dirichlet(np.ones(4), size=(4, 2))
    np.savez(path, P=P, R=rng.uniform(0, 1, (4, 2)) / 3, gamma=0.1 + 0.2 + 0.6)
    return path


def _table_block(lines, first):
    i = next(k for k, line in enumerate(lines) if line.startswith(first))
    block = []
    for line in lines[i:]:
        if not line.strip() or not line[0].isalnum() and not line.startswith("  "):
            break
        block.append(line)
    return block


@pytest.mark.parametrize("eps", ["0", "0.1"])
def test_worst_case_table_is_aligned_and_clean(eps, tmp_path, capsys):
    assert main(["worst-case", str(_model(tmp_path)), "--eps-t", eps, "--eps-r", eps]) == 0
    out = capsys.readouterr().out
    _clean(out)
    lines = out.splitlines()
    table = lines[lines.index(next(x for x in lines if x.startswith("state"))):][:5]
    assert len({len(line) for line in table}) == 1, table  # right-aligned last column
    assert f"requested  eps_t={eps}  eps_r={eps}" in out  # as given
    assert "gamma=0.9 " in out or out.count("gamma=0.9\n")  # not 0.8999999999999999


def test_explore_table_is_aligned_and_clean(tmp_path, capsys):
    argv = ["explore", "--env", "combolock", "--agents", "rmax,qlearning", "--steps", "30",
            "--seeds", "2", "--out", str(tmp_path / "o"), "--no-progress", "--epsilon", "0.3"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    _clean(out.replace("(0.", "("))  # the wall time in parentheses is free
    rows = [line for line in out.splitlines() if line.startswith("|")]
    assert len(rows) == 5 and len({len(r) for r in rows}) == 1, rows
    assert "epsilon=0.3 (as given)" in out


def test_explore_column_has_one_number_of_decimals():
    from simlemma_app.commands.explore import format_table

    rows = [{"agent": a, "n": 2, "cumulative_reward_mean": m, "cumulative_reward_se": 0.1,
             "sample_complexity_mean": 30.0, "sample_complexity_se": 0.0, "regret_mean": -0.0,
             "regret_se": 0.0, "oracle_reward": 21.0} for a, m in (("a", 0.5), ("b", 12.25))]
    text = format_table(rows)
    assert "0.50 ± 0.10" in text and "12.25 ± 0.10" in text and "21.00" in text
    assert "30 ± 0" in text  # counts: no decimals
    _clean(text)


def test_validate_summary_formats_nested_numbers():
    from simlemma_app.commands.validate import print_summary

    summary = {"title": "T", "profile": "quick", "seeds": 1, "runs": 2, "verdicts": [
        {"verdict": "reproduced at small scale", "claim": "c", "reference": "r",
         "criterion": "x", "numbers": {"a": 0.1 + 0.2, "bb": [0.30000000000000004, -0.0],
                                       "c": {"k": 2 / 3}, "flag": True}}]}  # fmt: skip
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        print_summary(summary)
    text = buf.getvalue()
    _clean(text)
    assert "[0.3, 0]" in text and "{k: 0.6667}" in text
    measured = [line for line in text.splitlines() if line.startswith("      ")]
    assert len({line.index(line.split()[1]) for line in measured}) == 1  # values aligned


def _bench_report():
    case = {"case": "dense", "S": 200, "A": 4, "rows": 800, "note": "n"}
    return {
        "machine": {"platform": "p", "processor": "x", "cpu_count": 2, "python": "3", "numpy":
                    "2", "scipy": "1", "numba": None, "cvxpy": None,
                    "load_average_start": [0.1, 0.2, 0.3]},  # fmt: skip
        "settings": {"quick": True, "best_of": 3, "sections": ["dense"]},
        "cases": [{**case, "method": "a", "seconds": 0.00099995, "median_seconds": 0.0011},
                  {**case, "method": "bb", "seconds": 12.5, "median_seconds": 999.96},
                  {**case, "S": 0, "A": 0, "method": "c", "seconds": 2e-6,
                   "median_seconds": float("nan")}],  # fmt: skip
        "targets": [{"target": "t", "measured": "2.00x", "pass": True},
                    {"target": "u", "measured": "skipped", "pass": None}],  # fmt: skip
    }


def test_bench_report_units_and_alignment(capsys):
    from simlemma_app.commands import bench

    bench.print_report(_bench_report())
    out = capsys.readouterr().out
    assert "e+03" not in out and "1e+" not in out
    lines = out.splitlines()
    head = lines[0]
    end = head.index("median") + len("median")
    for line in lines[1:4]:
        assert line[end - 1] in "s-" and line[end] == " ", line  # right edge of "median"
    assert "SKIP" in out  # a skipped target is not a FAIL
    md = bench.to_markdown(_bench_report())
    tables = md.split("\n\n")
    for t in tables[:2]:
        assert len({len(line) for line in t.strip().splitlines()}) == 1, t


def test_bench_solvers_report_is_aligned(capsys):
    from simlemma_app.commands import bench_solvers

    row = {"S": 100, "gamma": 0.95, "runs": 3, "iterations": 7, "blas_threads": "1",
           "note": "n"}  # fmt: skip
    report = {
        "cases": [{**row, "method": "a", "seconds": 5.2, "median_seconds": 5.3, "error": 3e-14,
                   "certificate": 1e-6},
                  {**row, "method": "bbb", "seconds": 0.0004, "median_seconds": 0.0005,
                   "error": None, "certificate": None}],  # fmt: skip
        "findings": [],
        "targets": [{"target": "t", "measured": "skipped", "pass": None}],
        "settings": {"tol": 1e-6, "tol_kind": "abs", "repeat": 3, "long_call_seconds": 2.0,
                     "load_average_1min_before": 0.5, "load_average_1min_after": 0.6,
                     "wall_seconds": 10.0},  # fmt: skip
    }
    bench_solvers.print_report(report)
    out = capsys.readouterr().out
    assert "5.2 s" in out and "5.2e+03" not in out and "3.0e-14" in out
    lines = out.splitlines()[:3]
    end = lines[0].index("cert") + len("cert")
    assert all(line[end] == " " for line in lines), lines


def test_figure_progress_lines_are_aligned(capsys, tmp_path):
    from simlemma_app.cli import _figure_progress

    report = _figure_progress(len("validate-vmi-vs-bbe"))
    report("figure-4-2", 1.25, [tmp_path / "figure-4-2.png", tmp_path / "figure-4-2.pdf"])
    report("validate-vmi-vs-bbe", 12.0, [tmp_path / "validate-vmi-vs-bbe.png"])
    err = capsys.readouterr().err.splitlines()
    assert len({line.index(" s  ") for line in err}) == 1, err


def test_deep_run_prints_requested_and_measured_apart(tmp_path, capsys):
    pytest.importorskip("torch")
    argv = ["deep", "run", "--env", "riverswim", "--steps", "60", "--learning-starts", "20",
            "--batch-size", "8", "--kappa", "0.1", "--no-progress"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "requested: riverswim, rule plain" in out and "kappa 0.1" in out
    assert "measured:" in out and "nan" not in out
