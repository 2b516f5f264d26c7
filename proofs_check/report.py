"""Render a ledger run as a terminal table and as ``paper/claims.md`` (a generated file)."""

from __future__ import annotations

import os
from pathlib import Path

from tabular.sweep import write_atomic

from .equations import EQUATIONS
from .runner import LedgerResult

__all__ = ["evidence_line", "table", "summary_line", "coverage_line", "coverage_markdown",
           "claims_markdown", "write_claims_md"]


def _fmt_ratio(x: float | None) -> str:
    return "" if x is None else f"{x:.6g}"


def _refuted_lines(ev: dict) -> list[str]:
    """For a proof chain: each printed step refuted by the solver, with its model."""
    out = []
    results = ev.get("details", {}).get("results", {})
    own = results.get(ev.get("details", {}).get("proof", ""), {})
    for s in own.get("steps", []):
        if s["expect"] == "sat" and s["ok"] and s.get("counterexample"):
            vals = ", ".join(f"{k} = {v}" for k, v in s["counterexample"].items())
            what = ("refuted as printed" if s.get("printed", True) else
                    "a needed hypothesis (the step fails without it)")
            out.append(f"{what}, `{s['name']}` ({s['line']}): z3 counterexample {vals}")
    return out


def evidence_line(ev: dict) -> str:
    """One short line per piece of evidence: kind, verdict, counts and worst ratio."""
    parts = [ev["kind"], "ok" if ev["passed"] else "FAILED"]
    if ev.get("instances"):
        parts.append(f"n={ev['instances']}")
    if ev.get("worst_ratio") is not None:
        parts.append(f"worst={_fmt_ratio(ev['worst_ratio'])}")
    if ev.get("residual") is not None:
        parts.append(f"residual={ev['residual']}")
    return " ".join(parts) + f": {ev['summary']}"


def table(res: LedgerResult) -> str:
    """The terminal table: id, reference, status, evidence (first line of each check)."""
    rows = []
    for c in res.claims:
        ev = "; ".join(
            f"{e['kind']}{'' if e['passed'] else ' FAILED'}"
            + (f" worst={_fmt_ratio(e['worst_ratio'])}" if e.get("worst_ratio") is not None else "")
            for e in c.evidence
        )
        status = c.display_status if c.ok else f"{c.status} (claimed: {c.claimed})"
        rows.append((c.id, c.reference, status, c.basis_text, ev))
    head = ("id", "thesis", "status", "basis", "evidence")
    caps = (22, 40, 60, 18)
    w = [min(caps[i], max(len(str(r[i])) for r in [head, *rows])) for i in range(4)]
    lines = ["  ".join(h.ljust(w[i]) if i < 4 else h for i, h in enumerate(head))]
    for r in rows:
        lines.append(
            "  ".join(str(x)[: w[i]].ljust(w[i]) if i < 4 else str(x) for i, x in enumerate(r))
        )
    return "\n".join(lines)


def summary_line(res: LedgerResult) -> str:
    counts = ", ".join(f"{n} {s}" for s, n in sorted(res.counts().items()))
    basis = ", ".join(f"{n} {b}" for b, n in sorted(res.basis_counts().items()))
    bad = len(res.failed)
    verdict = "all statuses earned" if not bad else f"{bad} claim(s) did not earn their status"
    return (
        f"{len(res.claims)} claims ({counts}); basis: {basis}; {verdict}; profile "
        f"{res.profile}, {res.seconds:.1f} s"
    )


def coverage_line(res: LedgerResult) -> str:
    """The coverage of the thesis's numbered equations by the whole ledger (one line; empty
    when ``res`` carries no coverage)."""
    return "" if res.coverage is None else res.coverage.line()


def coverage_markdown(res: LedgerResult) -> list[str]:
    """The coverage section of ``paper/claims.md``: the line, then one row per equation with
    the entries covering it and how its printed form relates to the code."""
    if res.coverage is None:
        return []
    by = dict(res.coverage.by_equation)
    out = [
        "## Coverage of the numbered equations",
        "",
        res.coverage.line() + ".",
        "",
        "An entry covers the equations its reference cites (`proofs_check.equations`). The last",
        "column says how the printed formula relates to the code: *code = printed* (the entry",
        "evaluates the printed formula against the implementing code), *with a stated reading*",
        "(where the printed symbols leave something open), *code = corrected* (the printed",
        "formula is an erratum; the named entry records an input on which the two disagree), or",
        "*statement only* (no code implements it; the entry checks the statement).",
        "",
        "| Eq. | section | what it is | kind | entries | relation to the code |",
        "|---|---|---|---|---|---|",
    ]
    for e in EQUATIONS:
        ids = ", ".join(f"`{i}`" for i in by[e.number]) or "none yet"
        what = e.what.replace("|", "\\|")
        relation = e.relation.replace("|", "\\|")
        for i in e.errata:
            relation = relation.replace(f"erratum in {i}", f"erratum in `{i}`")
        out.append(f"| {e.number} | {e.section} | {what} | {e.kind} | {ids} | {relation} |")
    out.append("")
    return out


def claims_markdown(res: LedgerResult) -> str:
    """``paper/claims.md``: per claim, statement, earned status, evidence; then the errata.

    Deterministic given the results: no timestamps or timings are written.
    """
    out = [
        "<!-- GENERATED by `simlemma check`; do not edit by hand. -->",
        "",
        "# The claims ledger",
        "",
        "Every mathematical claim of the thesis, checked by computation (symbolic, property-based,",
        "adversarial, Monte Carlo, proof-step audit, proof chain). A status is reported only when",
        "every check of the claim passed; otherwise the claim reads *check failed*. Each status",
        "has a basis. **proved**: a proof chain of the claim, one step per displayed line or",
        "inference, and every proof it cites were discharged step by step by z3 (real",
        "arithmetic) or sympy (identities), from the premises and named lemmas; each step's",
        "certificate is in `paper/proofs/<proof>/<step>.smt2` (re-run: `z3 FILE`, or all of them:",
        "`simlemma check --verify-proofs`). **tested**: sampled, adversarial and symbolic evidence",
        "only; such a claim reads *holds (tested)*, never a bare *holds*. The named lemmas are",
        "standard vector facts (Hölder, Eq. 4.7-4.8, geometric series, ...), each stated once in",
        "`proofs_check.proofs.lemmas`, with its scalar core discharged like a step and its vector",
        "statement checked by property tests. An entry with the status *definition* records a",
        "numbered equation that defines something; its checks compute that the code",
        "implementing it agrees with the printed formula.",
        f"Profile: `{res.profile}`.",
        "",
        "| id | thesis | status | basis | checks |",
        "|---|---|---|---|---|",
    ]
    for c in res.claims:
        kinds = ", ".join(sorted({e["kind"] for e in c.evidence}))
        status = c.display_status if c.ok else f"{c.status} (claimed: {c.claimed})"
        out.append(
            f"| `{c.id}` | {c.reference} | {status}{' (ours)' if c.ours else ''} | "
            f"{c.basis_text} | {kinds} |"
        )
    out.append("")
    for c in res.claims:
        out.append(f"## `{c.id}`: {c.reference}")
        out.append("")
        out.append(c.statement)
        out.append("")
        out.append(f"**Status:** {c.display_status if c.ok else c.status}"
                   + ("" if c.ok else f" (claimed: {c.claimed})")
                   + f". **Basis:** {c.basis_text}.")
        if c.erratum:
            out.append("")
            out.append(f"**Erratum:** {c.erratum}")
        out.append("")
        for e in c.evidence:
            out.append(f"- {evidence_line(e)}")
            if e["kind"] == "proof":
                name = e.get("details", {}).get("proof", "")
                out.append(f"  - certificates: `paper/proofs/{name}/`")
                out += [f"  - {x}" for x in _refuted_lines(e)]
        out.append("")
    out += coverage_markdown(res)
    errata = [c for c in res.claims if c.erratum]
    ours = [c for c in res.claims if c.ours]
    out.append("## Errata")
    out.append("")
    for c in errata or []:
        out.append(f"- `{c.id}` ({c.reference}): {c.erratum}")
    if not errata:
        out.append("None recorded.")
    out.append("")
    out.append("## Beyond the thesis")
    out.append("")
    for c in ours:
        out.append(f"- `{c.id}` ({c.reference}): {c.statement}")
    if not ours:
        out.append("None recorded.")
    out.append("")
    return "\n".join(out)


def write_claims_md(res: LedgerResult, path: str | os.PathLike = "paper/claims.md") -> Path:
    """Write :func:`claims_markdown` atomically (:func:`tabular.sweep.write_atomic`)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, claims_markdown(res))  # the mode follows the umask
    return path
