"""The validation table of the docs site (``docs/results/validation.md``) is computed from the
committed full-profile summaries (simlemma_app.validation_table), so a regenerated profile that
is not carried into the page, or a hand edit of the table, fails here."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from deep.validate import names as vt_names
from simlemma_app import validation_table as vt

ROOT = Path(__file__).resolve().parents[1]


def test_the_page_table_is_the_rendering_of_the_committed_summaries():
    text = (ROOT / vt.TARGET).read_text(encoding="utf-8")
    assert text.count(vt.START) == 1 and text.count(vt.END) == 1
    block = text[text.index(vt.START):text.index(vt.END) + len(vt.END)]
    summaries = vt.load_summaries(ROOT / "results")
    # every experiment's full profile is committed and fresh
    assert [s["experiment"] for s in summaries] == vt_names()
    assert all(s["profile"] == "full" and s["seeds"] >= 10 for s in summaries)
    assert block == vt.block(ROOT / "results")


def test_the_readme_no_longer_holds_the_table():
    assert vt.START not in (ROOT / "README.md").read_text(encoding="utf-8")


def test_write_replaces_only_the_block(tmp_path):
    page = tmp_path / "page.md"
    page.write_text(f"# head\n\n{vt.START}\n| stale |\n{vt.END}\n\ntail\n", encoding="utf-8")
    assert vt.write(page, ROOT / "results") is True
    text = page.read_text(encoding="utf-8")
    assert text.startswith("# head\n\n") and text.endswith("\n\ntail\n")
    assert vt.block(ROOT / "results") in text and "| stale |" not in text
    assert vt.write(page, ROOT / "results") is False  # already up to date
    (tmp_path / "twice.md").write_text(text + vt.START, encoding="utf-8")
    with pytest.raises(ValueError, match="markers"):
        vt.write(tmp_path / "twice.md", ROOT / "results")


def test_a_measurement_shows_the_interval_the_estimate_or_the_worst_case():
    tested = {"numbers": {"x": 1.0, "interval": {"estimate": 0.5, "low": 0.25, "high": 0.75,
                                                "confidence": 0.95}}}  # fmt: skip
    assert vt.measurement(tested) == "0.5 [0.25, 0.75]"
    one = {"numbers": {"interval": {"estimate": 0.5, "low": None, "high": None}}}
    assert vt.measurement(one) == "0.5 (one seed: no interval)"
    bound = {"numbers": {"vmi_max": 1.0125, "bbe_max": 21.0, "largest_kappa": 100.0, "n": 3}}
    assert vt.measurement(bound) == "vmi_max 1.012; bbe_max 21"
    assert vt.measurement({"numbers": {}}) == "-"
    # a bound shows the worst case it is decided on, whatever the key order
    named = {"numbers": {"bbe_max_q_over_v_max": 8.0, "largest_kappa": 100.0,
                         "vmi_max_q_over_v_max": 1.12}}  # fmt: skip
    assert vt.measurement(named) == "vmi_max_q_over_v_max 1.12"


def test_a_pipe_in_a_cell_does_not_split_the_row():
    s = {"experiment": "e", "seeds": 10, "runs": 20, "verdicts": [
        {"claim": "a | b", "reference": "r", "numbers": {}, "verdict": "v"}]}
    row = vt.render([s]).splitlines()[-1]
    assert row == "| `e` (10, 20) | a \\| b (r) | - | v |"


def test_a_summary_the_ledger_cannot_use_has_no_row(tmp_path):
    # a copied summary.json without its records (or beside stale ones) is not a measurement
    src = ROOT / "results" / "validate" / "fitted-q" / "full"
    dst = tmp_path / "validate" / "fitted-q" / "full"
    dst.mkdir(parents=True)
    shutil.copy(src / "summary.json", dst / "summary.json")
    assert vt.load_summaries(tmp_path) == []
    shutil.copytree(src / "records", dst / "records")
    shutil.copy(src / "code.json", dst / "code.json")
    assert [s["experiment"] for s in vt.load_summaries(tmp_path)] == ["fitted-q"]
