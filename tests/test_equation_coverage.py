"""Every numbered equation of the thesis has a ledger entry (proofs_check.equations): the table
matches the thesis text when it is present, the reference parser reads the citation forms the
ledger uses, definition entries earn their status, every equation says how its printed form
relates to the code (and an erratum relation names an erratum entry with a counterexample), and
``simlemma check`` prints the coverage."""

import functools
import inspect
import json
import re
from pathlib import Path

import numpy as np
import pytest

from proofs_check import equations as eqs
from proofs_check.ledger import PROFILES, REGISTRY, Status, all_claims, run_check
from proofs_check.report import claims_markdown
from proofs_check.runner import run_ledger
from simlemma_app.cli import main

CLAIMS = all_claims()
#: The thesis text, next to the repository (../shared/seed); CI clones only the repository.
SEED = Path(__file__).resolve().parents[1].parent / "shared" / "seed"

#: The entries of the ``c0N_*definitions`` modules: definitions, the identity Eq. 4.5, and
#: Eq. 5.2, whose printed form is an erratum.
NEW_ENTRIES = ["eq-2.1", "eq-2.5", "eq-2.6", "eq-2.7", "eq-3.1", "eq-3.5", "eq-4.1", "eq-4.2",
               "eq-4.3", "eq-4.5", "eq-B.1", "eq-5.2", "eq-5.3", "eq-5.7"]  # fmt: skip
#: Their statuses other than *definition*.
NOT_DEFINITIONS = {"eq-4.5": Status.HOLDS, "eq-5.2": Status.TEXT_ERROR}
ERRATUM_STATUSES = (Status.TEXT_ERROR, Status.FALSE)
#: Eq. 5.11 is the job of the claim ``eq-5.11`` (value shaping, chapter 5's claim module):
#: until that claim is registered, 5.11 may be the one equation without an entry.
PENDING = {"5.11": "eq-5.11"}


def _thesis_text() -> str | None:
    files = sorted(SEED.glob("*.txt")) if SEED.is_dir() else []
    for f in files:
        text = f.read_text(errors="replace")
        if "Simulation Lemma" in text and "Coin Flip" in text:
            return text
    return None


def test_table_matches_the_numbered_equations_of_the_thesis():
    text = _thesis_text()
    if text is None:
        pytest.skip(f"the thesis text is not present in {SEED}")
    assert [e.number for e in eqs.EQUATIONS] == eqs.numbered_in_text(text)


def test_table_is_well_formed():
    numbers = [e.number for e in eqs.EQUATIONS]
    assert len(numbers) == len(set(numbers)) == 46
    assert {e.kind for e in eqs.EQUATIONS} == set(eqs.KINDS)
    for e in eqs.EQUATIONS:
        assert e.section.split(".")[0] == e.number.split(".")[0] and e.what, e
    with pytest.raises(ValueError, match="kind"):
        eqs.Equation("9.9", "9.9", "x", "lemma", "code = printed")
    with pytest.raises(ValueError, match="relation"):
        eqs.Equation("9.9", "9.9", "x", "claim", "code is close to printed")


def test_numbers_are_read_from_displays_only():
    text = (
        "Prose cites (Eq. 2.1) and (4.4) outside any display.\n"
        "$$y = r \\quad (2.5)$$\n"
        "$$\\begin{aligned} a &= b \\\\ c &= d \\end{aligned} \\tag{4.8}$$\n"
        "$$Q_D = q. \\quad (\\text{D.2})$$\n"
        "$$x = 1,$$\n"
    )
    assert eqs.numbered_in_text(text) == ["2.5", "4.8", "D.2"]


@pytest.mark.parametrize(
    "reference, cited",
    [
        ("Sec. 4.1.1, Eq. 4.4", ("4.4",)),
        ("Sec. 4.1.2, Eq. 4.7-4.8", ("4.7", "4.8")),
        ("Sec. 5.1, Eq. 5.4\u20135.6", ("5.4", "5.5", "5.6")),
        ("Eqs. 5.2, 5.3 and 5.9", ("5.2", "5.3", "5.9")),
        ("Equation 6.1; Equations 6.2 / 6.3", ("6.1", "6.2", "6.3")),
        ("Eq 3.1 and Eq. 3.1", ("3.1",)),
        ("Appendix D.1, Eq. D.1-D.2 (the construction)", ("D.1", "D.2")),
        ("Theorem 2 / Eq. 4.13, and the last sentence of Sec. 4.2.1", ("4.13",)),
        ("Sec. 6.2.2 (after Eq. 6.5); Eq. 5.1", ("5.1",)),
        ("Sec. 4.1.2, chain of inequalities before Eq. 4.10", ()),
        ("Sec. 2.2.3, Eq. 2.4 (vs Eq. 4.4)", ("2.4",)),
        ("App. B.3, overlap display (analogue of Eq. 4.9)", ()),
        ("Sec. 4.1.6 (proof in App. B.3)", ()),
        ("Sec. 6.1.3, Eq. 6.1 and footnote 2", ("6.1",)),
    ],
)
def test_reference_parser(reference, cited):
    assert eqs.cited_equations(reference) == cited


@pytest.mark.parametrize("bad", ["Eq. 4.8-4.7", "Eq. 4.9-5.1"])
def test_reference_parser_refuses_a_bad_range(bad):
    with pytest.raises(ValueError, match="range"):
        eqs.cited_equations(bad)


def test_every_numbered_equation_is_covered():
    cov = eqs.coverage(CLAIMS)
    allowed = {n for n, cid in PENDING.items() if cid not in REGISTRY}
    assert set(cov.uncovered) <= allowed, cov.line()
    for n, cid in PENDING.items():
        if cid in REGISTRY:
            assert n in eqs.cited_equations(REGISTRY[cid].reference)
    assert not cov.unknown, f"references citing equations the thesis does not number: {cov.unknown}"
    assert cov.entries == len(CLAIMS)
    assert cov.definitions == sum(c.status == Status.DEFINITION for c in CLAIMS)


def test_coverage_counts_and_line():
    class E:
        def __init__(self, id, reference, status):
            self.id, self.reference, self.status = id, reference, status

    cov = eqs.coverage([E("a", "Eq. 2.1-2.2", Status.DEFINITION), E("b", "Eq. 2.2, 9.1",
                                                                     Status.HOLDS)])
    d = cov.to_dict()
    assert d["covered"] == 2 and d["equations"] == len(eqs.EQUATIONS)
    assert d["by_equation"]["2.2"] == ["a", "b"] and d["definition_entries"] == 1
    assert d["unknown"] == [["b", "9.1"]]
    line = cov.line()
    assert line.startswith("coverage: 2 of 46 numbered equations have a ledger entry")
    assert "no entry yet: Eq. 2.3," in line and "b (Eq. 9.1)" in line


def test_definition_entries_are_definition_equations():
    kinds = {e.number: e.kind for e in eqs.EQUATIONS}
    for c in CLAIMS:
        if c.status == Status.DEFINITION:
            cited = eqs.cited_equations(c.reference)
            assert cited and all(kinds[n] == "definition" for n in cited), c.id
            assert c.statement.startswith("Definition, ") and "Implemented " in c.statement
            assert re.search(r"\b(?:tabular|simlemma|deep)\.\w+", c.statement), c.id


@pytest.mark.parametrize(
    "claim_id", [pytest.param(i, marks=pytest.mark.claim(i)) for i in NEW_ENTRIES]
)
def test_new_entry_earns_its_status(claim_id):
    c = REGISTRY[claim_id]
    expected = NOT_DEFINITIONS.get(claim_id, Status.DEFINITION)
    assert c.status == expected and c.checks
    for name, _ in c.checks:
        ev = run_check(claim_id, name, PROFILES["quick"])
        assert ev["passed"], f"{claim_id}/{name}: {ev['summary']}\n{ev['details']}"
        assert ev["instances"] > 0 and ev["kind"] == "property"


def test_a_definition_check_fails_when_a_named_user_does_not_call_it():
    from proofs_check.claims._definitions import agreement, calls

    assert calls("deep/targets.py", "td_target") and not calls("deep/targets.py", "cfn_bonus")
    ev = agreement("x", [1.0], [1.0], instances=1, uses=[("cfn_bonus", ["deep/targets.py"])])
    assert not ev.passed and "NOT called" in ev.summary
    assert not agreement("x", [1.0], [1.0 + 1e-9], instances=1).passed
    assert not agreement("x", [1, 2], [1, 3], instances=1).passed


def test_definition_status_is_reported_by_the_runner_and_the_report():
    res = run_ledger("quick", only=["eq-2.1", "eq-4.5"])
    assert [c.status for c in res.claims] == ["definition", "holds"] and not res.failed
    assert res.coverage is not None and res.coverage.entries == len(CLAIMS)
    md = claims_markdown(res)
    assert "**Status:** definition" in md and "## Coverage of the numbered equations" in md
    assert "| 2.1 | 2.1.4 |" in md and res.coverage.line() in md
    assert "| relation to the code |" in md
    assert "| 5.2 | 5.1 |" in md and "code = corrected (erratum in `eq-5.2`) |" in md
    assert claims_markdown(run_ledger("quick", only=["eq-2.1", "eq-4.5"])) == md
    d = res.to_dict()
    assert d["coverage"]["equations"] == 46 and d["counts"] == {"definition": 1, "holds": 1}


def test_check_command_prints_the_coverage_line(tmp_path, capsys):
    out_json = tmp_path / "ledger.json"
    code = main(["check", "--only", "eq-2.5,eq-5.3", "--no-report", "--json", str(out_json)])
    out = capsys.readouterr().out
    assert code == 0
    line = eqs.coverage(CLAIMS).line()
    assert line in out.splitlines()
    assert out.splitlines().index(line) == len(out.splitlines()) - 1  # after the summary
    assert json.loads(out_json.read_text())["coverage"] == eqs.coverage(CLAIMS).to_dict()


# --------------------------------------------------------------------------------------------
# How each printed formula relates to the code
# --------------------------------------------------------------------------------------------


def test_every_equation_has_a_relation_of_a_known_form():
    forms = [re.compile(f"^{f}") for f in eqs.RELATIONS]
    for e in eqs.EQUATIONS:
        assert e.relation and any(f.match(e.relation) for f in forms), e
        if e.relation.startswith(("code = corrected", "statement only (no code), false")):
            assert e.errata, e  # an erratum relation names its entry
    d = eqs.coverage(CLAIMS).to_dict()["relations"]
    assert d == {e.number: e.relation for e in eqs.EQUATIONS}


def test_relation_errata_are_parsed():
    assert eqs.relation_errata("code = corrected (erratum in eq-5.2)") == ("eq-5.2",)
    assert eqs.relation_errata("code = printed; the remark after it (erratum in sec-4.2-remark)"
                               ) == ("sec-4.2-remark",)
    assert eqs.relation_errata("code = printed") == ()


@pytest.mark.parametrize("number", [e.number for e in eqs.EQUATIONS if e.errata])
def test_an_erratum_relation_names_an_erratum_entry(number):
    e = next(x for x in eqs.EQUATIONS if x.number == number)
    for cid in e.errata:
        assert cid in REGISTRY, f"Eq. {number}: relation names unknown entry {cid!r}"
        c = REGISTRY[cid]
        assert c.status in ERRATUM_STATUSES and c.erratum, (number, cid, c.status)


CORRECTED = [e for e in eqs.EQUATIONS if e.relation.startswith("code = corrected")]


@pytest.mark.parametrize(
    "number, claim_id",
    [pytest.param(e.number, e.errata[0], marks=pytest.mark.claim(e.errata[0]))
     for e in CORRECTED],
)
def test_a_corrected_relation_is_backed_by_a_counterexample(number, claim_id):
    """The entry of a "code = corrected" relation cites the equation, and one of its checks
    records an input on which the printed and the corrected forms disagree, the code taking
    the corrected value."""
    c = REGISTRY[claim_id]
    assert number in eqs.cited_equations(c.reference)
    found = []
    for name, fn in c.checks:
        if "erratum_agreement(" not in inspect.getsource(fn):
            continue
        ev = run_check(claim_id, name, PROFILES["quick"])
        assert ev["passed"], ev["summary"]
        ce = ev["counterexample"]
        assert ce and "printed" in ce and "corrected" in ce and "input" in ce
        gap = np.max(np.abs(np.subtract(ce["printed"], ce["corrected"])))
        assert gap > 1e-9
        np.testing.assert_allclose(ce["code"], ce["corrected"], rtol=1e-8, atol=1e-8)
        found.append(name)
    assert found, f"{claim_id} has no check comparing the printed and the corrected form"


#: Chapter 4's bounds: their entries belong to the proof-chain work; the relation "code =
#: printed" is checked here against simlemma.bounds.
CHAPTER_4_BOUNDS = {"4.4", "4.11", "4.13"}


@pytest.mark.parametrize(
    "number",
    [e.number for e in eqs.EQUATIONS
     if e.relation.startswith("code = printed") and e.number not in CHAPTER_4_BOUNDS],
)
def test_a_printed_relation_is_backed_by_a_check_against_the_printed_formula(number):
    """Some entry covering the equation has a passing check whose evidence says that the code
    equals the printed formula (proofs_check.claims._definitions.agreement writes it so)."""
    cov = dict(eqs.coverage(CLAIMS).by_equation)
    for cid in cov[number]:
        if REGISTRY[cid].measured:
            continue
        for name, _ in REGISTRY[cid].checks:
            ev = _quick(cid, name)
            if "code = printed" in ev["summary"]:
                assert ev["passed"], ev["summary"]
                return
    pytest.fail(f"Eq. {number}: no entry of {cov[number]} checks the code against it as printed")


@functools.cache
def _quick(claim_id: str, check_name: str) -> dict:
    return run_check(claim_id, check_name, PROFILES["quick"])


def test_chapter_4_bounds_are_their_printed_formulas():
    """Eq. 4.4, 4.11 and 4.13 as printed (R_MAX = 1) against simlemma.bounds on seeded inputs."""
    from simlemma import bounds

    rng = np.random.default_rng(20261212)
    g, et = rng.uniform(0, 0.99, 300), rng.uniform(0, 2, 300)
    er, vmax = rng.uniform(0, 1, 300), rng.uniform(1, 50, 300)
    er_v = er * (1 - g) * vmax  # eps_R <= (1 - gamma) V_MAX
    printed_4_4 = er / (1 - g) + g * et / (2 * (1 - g) ** 2)
    printed_4_11 = 1 / (1 - g) - (1 - er) / (1 - g * (1 - et / 2))
    printed_4_13 = (er_v + g * et / 2 * vmax) / (1 - g * (1 - et / 2))
    np.testing.assert_allclose(bounds.classic(g, et, er), printed_4_4, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(bounds.tight(g, et, er), printed_4_11, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(bounds.tight_vmax(g, et, er_v, vmax), printed_4_13, rtol=1e-12,
                               atol=1e-12)
    for n in CHAPTER_4_BOUNDS:
        assert next(e for e in eqs.EQUATIONS if e.number == n).relation.startswith(
            "code = printed")
