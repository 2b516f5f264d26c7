"""What ``simlemma check`` prints and writes: no cell of its table is cut, and by default it
writes nothing (a fresh clone's ``git status`` stays clean): a run of every claim compares
itself with the committed ``paper/claims.md`` instead. The report's figure captions are
complete sentences."""

from __future__ import annotations

import dataclasses

import pytest

from proofs_check import report
from proofs_check.runner import run_ledger
from simlemma_app import paper
from simlemma_app.cli import main


@pytest.fixture(scope="module")
def small():
    return run_ledger("quick", only=["eq-2.5", "thm-1"])


def test_no_cell_of_the_check_table_is_cut(small):
    status = "holds, but the printed proof or text has an error (tested) " + "x" * 60
    reference = "Sec. 4.1.3, Theorem 1, Eq. 4.11; appendix B.1 (and a long parenthesis here)"
    claims = (dataclasses.replace(small.claims[0], status=status, reference=reference),
              *small.claims[1:])  # fmt: skip
    text = report.table(dataclasses.replace(small, claims=claims))
    lines = text.splitlines()
    assert status in text  # the status column is as wide as its widest cell
    assert all(c.id in text for c in claims)
    # the reference wraps under its own column, every word kept, in order
    col = lines[0].index("thesis")
    width = lines[0].index("status") - col
    n = 1 + next(i for i, line in enumerate(lines[2:]) if line[:col].strip())
    assert n >= 2  # continuation lines have no id
    pieces = [line[col:col + width].strip() for line in lines[1:1 + n]]
    assert " ".join(pieces) == reference
    assert all(len(p) <= report.REFERENCE_WIDTH for p in pieces)


def _fake_ledger(monkeypatch, res):
    import proofs_check.runner

    monkeypatch.setattr(proofs_check.runner, "run_ledger", lambda *a, **k: res)


def test_check_writes_nothing_and_compares_with_the_committed_report(
        small, tmp_path, monkeypatch, capsys):  # fmt: skip
    monkeypatch.chdir(tmp_path)
    _fake_ledger(monkeypatch, small)  # stands for a run of every claim
    assert main(["check", "--no-store"]) == 0
    assert "paper/claims.md is not there: `simlemma paper`" in capsys.readouterr().out
    assert not any(tmp_path.iterdir())  # nothing written
    (tmp_path / "paper").mkdir()
    committed = tmp_path / "paper" / "claims.md"
    committed.write_text("an older report\n")
    assert main(["check", "--no-store"]) == 0
    out = capsys.readouterr().out
    assert "paper/claims.md differs from this run's report (first at line 1): left untouched" in out
    assert committed.read_text() == "an older report\n"
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["claims.md", "paper"]
    committed.write_text(report.claims_markdown(small))
    before = committed.stat().st_mtime_ns
    assert main(["check", "--no-store"]) == 0
    assert "paper/claims.md is this run's report, byte for byte" in capsys.readouterr().out
    assert committed.stat().st_mtime_ns == before
    # --report writes the report where it says, with the certificates beside it
    assert main(["check", "--no-store", "--report", "out/claims.md"]) == 0
    assert (tmp_path / "out" / "claims.md").read_text() == report.claims_markdown(small)
    assert (tmp_path / "out" / "proofs" / "MANIFEST.json").is_file()
    assert "wrote out/claims.md" in capsys.readouterr().out


def test_the_check_help_says_what_it_writes(capsys):
    with pytest.raises(SystemExit):
        main(["check", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "by default check writes nothing" in text
    assert "--train" in text and "not checkable here" in text


@pytest.mark.parametrize("name", sorted(__import__("simlemma_app.figures",
                                                   fromlist=["FIGURES"]).FIGURES))
def test_every_figure_caption_is_a_complete_sentence(name):
    caption = paper._caption(name)
    assert caption.endswith("."), caption
    assert caption.count("(") == caption.count(")"), caption
    assert "``" not in caption and not caption.startswith(("Compute", "Load", "From"))


def test_a_docstring_caption_is_its_whole_first_paragraph(monkeypatch):
    from simlemma_app import figures

    def compute():
        """Load the records under ``root`` (a run directory, else
        ``<root>/full``) and reduce them.

        More text."""

    monkeypatch.setitem(figures.FIGURES, "made-up", figures.FIGURES["options"]._replace(
        compute=compute))  # fmt: skip
    assert paper._caption("made-up") == (
        "Load the records under root (a run directory, else <root>/full) and reduce them.")
