"""The proof-chain engine (proofs_check.proofs): steps are discharged from their certificate
text, a false step is refuted with a model, vacuous hypotheses are caught, certificates re-check
to their recorded answers, and the proof claims earn the basis *proved*."""

import json

import pytest
import sympy as sp
import z3

from proofs_check.proofs import core, export, registry
from proofs_check.proofs.core import Proof, Step, SympyStep, domain, premise
from proofs_check.runner import display_status, run_ledger

x, y = z3.Reals("x y")


@pytest.fixture
def _no_cache(monkeypatch):
    monkeypatch.setenv("SIMLEMMA_PROOF_CACHE", "0")


def _one(step) -> core.StepResult:
    """Discharge one step, never from the cache."""
    import os

    old = os.environ.get("SIMLEMMA_PROOF_CACHE")
    os.environ["SIMLEMMA_PROOF_CACHE"] = "0"
    try:
        return core.discharge(Proof("t", "test", (step,))).steps[0]
    finally:
        if old is None:
            del os.environ["SIMLEMMA_PROOF_CACHE"]
        else:
            os.environ["SIMLEMMA_PROOF_CACHE"] = old


def test_a_true_step_is_discharged():
    r = _one(Step("01", "x >= 1 gives x >= 0", (premise(x >= 1, "h"),), x >= 0))
    assert r.ok and r.decided and r.answer == "sat unsat"


def test_a_false_step_is_a_finding_with_a_counterexample():
    r = _one(Step("01", "x >= 0 gives x >= 1 (false)", (premise(x >= 0, "h"),), x >= 1))
    assert r.decided and not r.ok and r.answer == "sat sat"
    assert r.counterexample is not None and 0 <= float(sp.Rational(r.counterexample["x"])) < 1


def test_a_step_recorded_as_false_passes_with_its_model():
    r = _one(Step("01", "printed", (premise(x >= 0, "h"),), x >= 1, expect="sat"))
    assert r.ok and r.counterexample is not None


def test_inconsistent_hypotheses_are_not_a_proof():
    r = _one(Step("01", "vacuous", (premise(x >= 1, "h"), premise(x <= 0, "h")), y >= 5))
    assert not r.ok and r.answer.startswith("unsat") and "inconsistent" in r.reason


def test_a_false_monotonicity_is_refuted():
    from proofs_check.proofs.formulas import tight

    g, g2, et, er = z3.Reals("g g2 et er")
    dom = domain(z3.And(g >= 0, g <= g2, g2 < 1, et >= 0, et <= 2, er >= 0, er <= 1))
    wrong = Step("01", "tight decreasing in gamma (false)", (dom,),
                 tight(g, et, er, 1) >= tight(g2, et, er, 1))
    assert _one(wrong).answer == "sat sat"


def test_sympy_step_checks_an_identity():
    a = sp.symbols("a")
    assert _one(SympyStep("01", "ok", (a + 1) ** 2, a**2 + 2 * a + 1)).ok
    bad = _one(SympyStep("02", "bad", (a + 1) ** 2, a**2 + 1))
    assert not bad.ok and "residual" in bad.answer


def test_certificate_text_is_what_is_solved(tmp_path):
    step = Step("01-x", "x >= 1 gives x >= 0", (premise(x >= 1, "h"),), x >= 0)
    path = tmp_path / step.filename
    path.write_text(step.smt2("t"))
    assert core.verify_file(path) == "sat unsat"
    refuted = Step("02-y", "false", (premise(x >= 0, "h"),), x >= 1, expect="sat")
    path2 = tmp_path / refuted.filename
    path2.write_text(refuted.smt2("t"))
    assert path2.name.endswith(".refuted.smt2") and core.verify_file(path2) == "sat sat"


def test_cache_returns_the_same_answer(tmp_path, monkeypatch):
    monkeypatch.setenv("SIMLEMMA_PROOF_CACHE", "1")
    monkeypatch.setenv("SIMLEMMA_RESULTS", str(tmp_path))
    proof = Proof("t", "test", (Step("01", "x >= 1 gives x >= 0", (premise(x >= 1, "h"),),
                                     x >= 0),))
    a = core.discharge(proof).steps[0]
    assert list((tmp_path / "proof-cache").glob("*.json"))
    assert core.discharge(proof).steps[0] == a


@pytest.mark.parametrize("value", [None, "", "elsewhere"])
def test_the_proof_cache_and_the_ledger_store_share_one_results_root(value, monkeypatch):
    """``$SIMLEMMA_RESULTS`` (``results`` when unset or empty) is read in one place
    (``deep.validate.runner.results_root``) by the proof cache, the ledger's store and the
    validation records."""
    from deep.validate import runner as validate_runner
    from proofs_check.ledger import PROFILES
    from proofs_check.runner import default_store

    monkeypatch.delenv("SIMLEMMA_PROOF_CACHE", raising=False)
    if value is None:
        monkeypatch.delenv("SIMLEMMA_RESULTS", raising=False)
    else:
        monkeypatch.setenv("SIMLEMMA_RESULTS", value)
    root = validate_runner.results_root()
    assert str(root) == (value or "results")
    assert core._cache_dir() == root / "proof-cache"
    assert default_store(PROFILES["quick"]).parent == root / "ledger"
    assert validate_runner.default_out("fitted-q", "full") == root / "validate/fitted-q/full"


def test_citations_instantiate_a_proved_conclusion():
    eq_4_10 = registry.build("eq-4.10")
    hyp = core.from_proof(eq_4_10, "11-induction", {"m": x})
    assert str(hyp.expr) == "x >= q_t" and hyp.label == "eq-4.10/11-induction"
    with pytest.raises(ValueError, match="no variable"):
        core.from_proof(eq_4_10, "11-induction", {"nope": x})


def test_every_proof_is_proved_and_its_refuted_steps_carry_models(_no_cache):
    for p in registry.all_proofs():
        r = core.discharge(p)
        assert r.discharged and r.proved == p.complete, (
            p.name, [(s.name, s.answer, s.reason) for s in r.steps if not s.ok])
        for s in r.refuted:
            assert s.counterexample, (p.name, s.name)


def test_every_proof_is_attached_to_its_claims():
    from proofs_check.ledger import all_claims

    ids = {c.id for c in all_claims()}
    for name, claims in registry.CLAIM_PROOFS.items():
        assert set(claims) <= ids, name
        registry.build(name)


def test_display_status_never_prints_a_bare_holds_for_a_tested_claim():
    assert display_status("holds", "tested") == "holds (tested)"
    assert display_status("holds", "proved") == "proved"
    assert display_status("holds and tight", "tested") == "holds and tight (tested)"
    assert display_status("holds and tight", "proved") == "proved and tight"


@pytest.mark.claim("order-bounds")
def test_order_bounds_is_proved():
    res = run_ledger("quick", only=["order-bounds"])
    c = res.claims[0]
    assert c.ok and c.basis == "proved" and c.proof_steps >= 15


@pytest.mark.claim("monotone-bounds")
def test_monotone_bounds_is_proved():
    res = run_ledger("quick", only=["monotone-bounds"])
    c = res.claims[0]
    assert c.ok and c.basis == "proved" and c.proof_steps >= 40


@pytest.mark.parametrize("cid", ["thm-1", "thm-2", "eq-4.10", "eq-4.4", "sec-B.2-tight",
                                 "sec-B.3", "beyond-thm-2", "beyond-options", "beyond-small-S",
                                 "beyond-sec-4.1.5", "sec-4.1.5"])
def test_the_issue_claims_read_proved(cid):
    c = run_ledger("quick", only=[cid]).claims[0]
    assert c.ok and c.basis == "proved" and c.display_status.startswith(
        ("proved", "holds, but")), (cid, c.display_status)


def test_export_and_verify_round_trip(tmp_path):
    res = run_ledger("quick", only=["thm-2", "sec-4.1.2-chain"])
    files = export.export(res, tmp_path)
    names = {f.parent.name for f in files}
    assert {"thm-2", "eq-4.10", "eq-4.9", "lemmas"} <= names
    assert any(f.name.endswith(".refuted.smt2") for f in files)
    results = export.verify(tmp_path)
    assert results and all(r.ok for r in results), [r for r in results if not r.ok]
    man = json.loads((tmp_path / export.MANIFEST).read_text())
    assert man["proofs"]["thm-2"]["proved"] is True
    # a second export of the same run writes the same bytes
    before = {f: f.read_bytes() for f in files}
    export.export(res, tmp_path)
    assert all(f.read_bytes() == b for f, b in before.items())


def test_verify_finds_a_tampered_or_missing_certificate(tmp_path):
    res = run_ledger("quick", only=["eq-4.9"])
    files = export.export(res, tmp_path)
    smt = next(f for f in files if f.suffix == ".smt2")
    smt.write_text(smt.read_text().replace("(assert", "(assert (> 1 2)) (assert", 1))
    bad = [r for r in export.verify(tmp_path) if not r.ok]
    assert bad and bad[0].reason == "changed since it was recorded"
    smt.unlink()
    assert any(r.reason == "missing" for r in export.verify(tmp_path))
    (tmp_path / "eq-4.9" / "stray.smt2").write_text("(check-sat)\n")
    assert any(r.reason == "not in the manifest" for r in export.verify(tmp_path))


def test_check_writes_and_verifies_certificates(tmp_path, capsys):
    from simlemma_app.cli import main

    proofs = tmp_path / "proofs"
    assert main(["check", "--only", "eq-4.9,beyond-small-S", "--no-report", "--proofs",
                 str(proofs)]) == 0
    assert (proofs / "MANIFEST.json").is_file() and (proofs / "eq-4.9").is_dir()
    capsys.readouterr()
    assert main(["check", "--verify-proofs", "--proofs", str(proofs)]) == 0
    out = capsys.readouterr().out
    assert "re-check to their recorded answers" in out and "MISMATCH" not in out
    cert = next((proofs / "eq-4.9").glob("*.smt2"))
    cert.write_text(cert.read_text() + "; edited\n")
    assert main(["check", "--verify-proofs", "--proofs", str(proofs)]) == 1
    assert "changed since it was recorded" in capsys.readouterr().out


def test_verify_proofs_without_a_manifest_is_one_line(tmp_path, capsys):
    from simlemma_app.cli import main

    assert main(["check", "--verify-proofs", "--proofs", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--verify-proofs" in err[0] and "MANIFEST" in err[0]


def test_no_report_writes_no_certificates(tmp_path, monkeypatch):
    from simlemma_app.cli import main

    monkeypatch.chdir(tmp_path)
    assert main(["check", "--only", "eq-4.9", "--no-report"]) == 0
    assert not (tmp_path / "paper").exists()
