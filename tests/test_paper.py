"""The generated paper: report.md and report.tex from a ledger run, deterministic and escaped."""

import re
import shutil

import pytest

from proofs_check.report import claims_markdown
from proofs_check.runner import ClaimResult, LedgerResult
from simlemma_app import paper
from simlemma_app.cli import main

SPECIAL = r"eps_t <= 50% & x_1 # $5 ^2 ~y {z} back\slash"


def _claim(id, reference, statement, status="holds", erratum=None, ours=False, passed=True):
    ev = {
        "kind": "property",
        "passed": passed,
        "summary": f"checked {id}: 100% of cases_ok & fine",
        "instances": 3,
        "worst_ratio": 0.5,
        "residual": None,
        "claim": id,
        "check": "check_" + id.replace("-", "_"),
    }
    return ClaimResult(id, reference, statement, status, status, erratum, ours, (ev,))


@pytest.fixture
def ledger():
    return LedgerResult(
        "quick",
        12.345,  # a timing: must not reach the files
        (
            _claim("thm-1", "Theorem 1, Eq. 4.11, Sec. 4.1.3", "Tight bound " + SPECIAL),
            _claim("sec-B.2-tight", "App. B.2, second derivation", "Finite horizon, tight."),
            _claim(
                "eq-5.1",
                "Sec. 5.1, Eq. 5.1",
                "Q^+ >= Q where Q <= Q_MAX.",
                status="false as printed",
                erratum="Corrected: Q^+ >= Q wherever Q <= Q_MAX (50% & more).",
            ),
            _claim("beyond-x", "Sec. 4.1.5 (ours)", "An exact supremum_of_gap.", ours=True),
        ),
    )


@pytest.fixture
def dirs(tmp_path):
    figs = tmp_path / "figures"
    figs.mkdir()
    (figs / "figure-4-2.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    (figs / "figure-4-2.pdf").write_bytes(b"%PDF-1.4\n%%EOF\n")
    return tmp_path / "paper", figs


def test_files_are_written_with_the_generated_notice(ledger, dirs):
    out, figs = dirs
    files = paper.write_paper(ledger, out, figs)
    assert files.markdown.read_text().startswith(paper.GENERATED_MD + "\n")
    assert files.latex.read_text().startswith(paper.GENERATED_TEX + "\n")
    assert files.claims.read_text() == claims_markdown(ledger)
    assert sorted(p.name for p in out.iterdir()) == ["claims.md", "report.md", "report.tex"]


def test_building_twice_gives_identical_files(ledger, dirs):
    out, figs = dirs
    files = paper.write_paper(ledger, out, figs)
    first = {p: p.read_bytes() for p in (files.markdown, files.latex, files.claims)}
    paper.write_paper(ledger, out, figs)
    assert {p: p.read_bytes() for p in first} == first
    assert "12.3" not in first[files.markdown].decode()
    assert "12.3" not in first[files.latex].decode()


def test_every_claim_id_appears(ledger, dirs):
    out, figs = dirs
    md = paper.report_markdown(ledger, figs, out)
    tex = paper.report_latex(ledger, figs, out)
    for c in ledger.claims:
        assert f"`{c.id}`" in md
        assert r"\texttt{" + paper.tex_escape(c.id) + "}" in tex


def test_tex_escape_each_special_character():
    assert paper.tex_escape("a_b") == r"a\_b"
    assert paper.tex_escape("50%") == r"50\%"
    assert paper.tex_escape("A&B") == r"A\&B"
    assert paper.tex_escape("#$") == r"\#\$"
    assert paper.tex_escape("^~") == r"\textasciicircum{}\textasciitilde{}"
    assert paper.tex_escape("{x}") == r"\{x\}"
    assert paper.tex_escape("\\") == r"\textbackslash{}"
    assert paper.tex_escape("Schölkopf ⊆") == r"Sch{\"o}lkopf $\subseteq$"
    assert all(ord(ch) < 128 for ch in paper.tex_escape("é ≤ ∑ γ"))


def test_latex_escapes_ledger_text(ledger, dirs):
    out, figs = dirs
    tex = paper.report_latex(ledger, figs, out)
    assert paper.tex_escape("Tight bound " + SPECIAL) in tex
    assert r"eps\_t \textless{}= 50\% \& x\_1 \# \$5" in tex
    assert r"supremum\_of\_gap" in tex and r"100\% of cases\_ok \& fine" in tex
    body = tex.split("\n", 1)[1]  # after the generated comment
    assert not re.search(r"(?<!\\)%", body), "an unescaped % would comment out the rest"
    for line in body.splitlines():
        if "Tight bound" in line or "supremum" in line:
            assert not re.search(r"(?<!\\)[_&#$]", line.replace(r"\subseteq", ""))


def test_latex_is_structurally_sound(ledger, dirs):
    out, figs = dirs
    tex = paper.report_latex(ledger, figs, out)
    unescaped = re.sub(r"\\[{}]", "", tex)
    assert unescaped.count("{") == unescaped.count("}")
    begins = re.findall(r"\\begin\{(\w+)\}", tex)
    ends = re.findall(r"\\end\{(\w+)\}", tex)
    assert sorted(begins) == sorted(ends)
    assert r"\documentclass[11pt]{article}" in tex and tex.rstrip().endswith(r"\end{document}")
    packages = set(re.findall(r"\\usepackage(?:\[[^]]*\])?\{([^}]*)\}", tex))
    assert packages <= {
        "inputenc",
        "geometry",
        "amsmath",
        "graphicx",
        "booktabs",
        "longtable",
        "hyperref",
    }


def test_existing_figure_is_included_and_missing_one_omitted(ledger, dirs):
    out, figs = dirs
    md = paper.report_markdown(ledger, figs, out)
    tex = paper.report_latex(ledger, figs, out)
    assert "](../figures/figure-4-2.png)" in md
    assert r"\includegraphics[width=\linewidth]{../figures/figure-4-2.pdf}" in tex
    assert tex.count(r"\includegraphics") == 1 and md.count("![") == 1
    # sec-B.2-tight maps to finite-horizon and thm-1 to adversarial-gap: neither file exists
    for name in ("finite-horizon", "adversarial-gap"):
        assert name not in md and name not in tex


def test_errata_beyond_and_summary(ledger, dirs):
    out, figs = dirs
    md = paper.report_markdown(ledger, figs, out)
    errata = md.split("## Errata", 1)[1].split("## Beyond the thesis", 1)
    assert "Corrected: Q^+ >= Q wherever Q <= Q_MAX" in errata[0]
    assert "`beyond-x`" in errata[1] and "supremum_of_gap" in errata[1]
    summary = md.split("## Summary of statuses", 1)[1]
    assert "| holds | 3 |" in summary and "| false as printed | 1 |" in summary
    tex = paper.report_latex(ledger, figs, out)
    assert r"\section{Errata}" in tex and r"\section{Beyond the thesis}" in tex
    assert r"\begin{longtable}" in tex


def test_order_follows_the_thesis_not_the_input(ledger, dirs):
    out, figs = dirs
    reversed_ = LedgerResult(ledger.profile, 0.0, ledger.claims[::-1])
    md = paper.report_markdown(ledger, figs, out)
    ids = re.findall(r"^#### `([^`]+)`", md, flags=re.M)
    assert ids == ["thm-1", "beyond-x", "eq-5.1", "sec-B.2-tight"]
    assert (
        re.findall(r"^#### `([^`]+)`", paper.report_markdown(reversed_, figs, out), flags=re.M)
        == ids
    )


def test_sections_and_figure_rules():
    def sec(ref, id="x"):
        return paper.section_of(_claim(id, ref, ""))

    assert sec("Theorem 1, Eq. 4.11, Sec. 4.1.3") == "4.1.3"
    assert sec("Theorem 2, Eq. 4.13") == "4.2"
    assert sec("Appendix A.1.2, Eq. A.1") == "A.1.2"
    assert sec("App. B.1 (proof of Eq. 4.4)") == "B.1"
    assert sec("nowhere", id="eq-6.9") == "6"
    assert paper.figures_for("thm-1") == ("figure-4-2", "adversarial-gap")
    assert paper.figures_for("sec-B.2-classic") == ("finite-horizon",)
    assert paper.figures_for("sec-B.3.1") == ("options",)
    assert paper.figures_for("eq-6.4") == ("optimism",)
    assert paper.figures_for("sec-A.1.3") == ("cfn-variance",)
    assert paper.figures_for("sec-5.1.1") == ("knownness",)
    assert paper.figures_for("eq-2.2") == ()


def test_cli_builds_from_a_real_ledger_run(capsys, tmp_path, dirs):
    out, figs = dirs
    argv = [
        "paper",
        "--no-figures",
        "--only",
        "eq-5.1,sec-4.1.2-chain",
        "--out",
        str(out),
        "--figures",
        str(figs),
    ]
    assert main(argv) == 0
    first = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    assert set(first) == {"claims.md", "report.md", "report.tex"}
    assert (out / "proofs" / "MANIFEST.json").is_file()  # the certificates claims.md cites
    certs = {p: p.read_bytes() for p in (out / "proofs").rglob("*") if p.is_file()}
    assert first["claims.md"].startswith(b"<!-- GENERATED by `simlemma check`")
    for name in ("report.md", "report.tex"):
        text = first[name].decode()
        assert "eq-5.1" in text and "sec-4.1.2-chain" in text
    assert main(argv) == 0
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == first
    assert {p: p.read_bytes() for p in (out / "proofs").rglob("*") if p.is_file()} == certs
    assert "wrote" in capsys.readouterr().out


def test_cli_regenerates_named_figures(tmp_path):
    out, figs = tmp_path / "paper", tmp_path / "figs"
    argv = [
        "paper",
        "--figures-only",
        "figure-4-2",
        "--only",
        "sec-4.1.3-taylor",
        "--out",
        str(out),
        "--figures",
        str(figs),
    ]
    assert main(argv) == 0
    assert (figs / "figure-4-2.pdf").is_file()
    assert r"{../figs/figure-4-2.pdf}" in (out / "report.tex").read_text()


@pytest.mark.parametrize(
    "extra",
    [["--jobs", "0"], ["--only", "no-such-claim"], ["--figures-only", "no-such-figure"]],
)
def test_cli_bad_input_exits_2(capsys, tmp_path, extra):
    argv = ["paper", "--no-figures", "--out", str(tmp_path / "p"), *extra]
    if extra[0] == "--figures-only":
        argv.remove("--no-figures")
    assert main(argv) == 2
    assert "simlemma paper: error:" in capsys.readouterr().err
    assert not (tmp_path / "p").exists()


def test_cli_unknown_profile_exits_2(capsys, tmp_path):
    with pytest.raises(SystemExit) as exc:
        main(["paper", "--profile", "huge", "--no-figures", "--out", str(tmp_path)])
    assert exc.value.code == 2
    assert "--profile" in capsys.readouterr().err


def test_pdf_flag(capsys, dirs):
    out, figs = dirs
    argv = [
        "paper",
        "--no-figures",
        "--pdf",
        "--only",
        "eq-5.1",
        "--out",
        str(out),
        "--figures",
        str(figs),
    ]
    if shutil.which("pdflatex") is None:
        assert main(argv) == 0
        assert "pdflatex is not available" in capsys.readouterr().err
        with pytest.raises(RuntimeError, match="pdflatex is not available"):
            paper.compile_pdf(out / "report.tex")
    else:  # only where TeX is installed: the LaTeX source must really build
        from matplotlib.figure import Figure

        for f in figs.glob("*.pdf"):  # the fixture's placeholder files are not real PDFs
            fig = Figure(figsize=(2, 1))
            fig.add_subplot().plot([0, 1], [0, 1])
            fig.savefig(f, format="pdf")
        assert main(argv) == 0
        pdf = out / "report.pdf"
        assert pdf.is_file() and pdf.read_bytes()[:5] == b"%PDF-"
