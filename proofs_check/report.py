"""Render a ledger run as a terminal table and as ``paper/claims.md`` (a generated file)."""

from __future__ import annotations

import os
import re
import textwrap
from pathlib import Path

from tabular.sweep import write_atomic

from .equations import EQUATIONS
from .runner import LedgerResult

__all__ = ["evidence_line", "machine_independent", "table", "summary_line", "coverage_line",
           "coverage_markdown", "claims_markdown", "measured_source_line", "unchecked_lines",
           "write_claims_md"]


#: The width of the terminal table's reference column; a longer reference wraps (no cell of
#: the table is ever cut).
REFERENCE_WIDTH = 40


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


#: A number the checks print at rounding level: one decimal of mantissa (``f"{x:.1e}"``), any
#: exponent ``<= 0``. Measured quantities are printed with more digits and are left alone.
_ROUNDOFF = re.compile(r"(?<![\w.])[-+]?\d\.\de[-+]\d\d\b")
#: The classes a rounding-level number is shown as, smallest first: (bound, text).
ROUNDOFF_CLASSES = ((1e-10, "< 1e-10"), (1e-6, "< 1e-6"))


def _roundoff_class(match: re.Match[str]) -> str:
    x = abs(float(match.group(0)))
    for bound, text in ROUNDOFF_CLASSES:
        if x < bound:
            return text
    return match.group(0)


def machine_independent(text: str) -> str:
    """``text`` with every rounding-level number (``d.de-XX`` below ``1e-6``, and ``0.0e+00``)
    replaced by its class in :data:`ROUNDOFF_CLASSES`: ``"< 1e-10"`` (float64 rounding, exact
    zeros included) or ``"< 1e-6"`` (float32 and solver tolerances).

    Such residuals (``max |difference| 4.4e-16``) are the floating-point rounding of the CPU,
    BLAS and library versions at hand: the same code gives ``1.8e-15`` on one machine and
    ``0.0e+00`` on another. The committed report shows the bound they meet, so it is what the
    code produces on every machine; the exact values stay in the ledger's JSON."""
    return _ROUNDOFF.sub(_roundoff_class, text)


def evidence_line(ev: dict) -> str:
    """One short line per piece of evidence: kind, verdict, counts and worst ratio, with
    rounding-level residuals shown by class (:func:`machine_independent`)."""
    parts = [ev["kind"], "ok" if ev["passed"] else "FAILED"]
    if ev.get("instances"):
        parts.append(f"n={ev['instances']}")
    if ev.get("worst_ratio") is not None:
        parts.append(f"worst={_fmt_ratio(ev['worst_ratio'])}")
    if ev.get("residual") is not None:
        parts.append(f"residual={ev['residual']}")
    return machine_independent(" ".join(parts) + f": {ev['summary']}")


def table(res: LedgerResult) -> str:
    """The terminal table: id, reference, status, basis, evidence (the kind of each check).

    No cell is cut: the id, status and basis columns are as wide as their widest cell, and a
    reference longer than :data:`REFERENCE_WIDTH` wraps onto continuation lines (at spaces,
    or mid-word for a longer word) under its own column."""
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
    refs = [textwrap.wrap(r[1], REFERENCE_WIDTH, break_on_hyphens=False) or [""] for r in rows]
    widths = [[len(r[0]) for r in rows], [len(x) for ref in refs for x in ref],
              [len(r[2]) for r in rows], [len(r[3]) for r in rows]]
    w = [max([len(h), *ws]) for h, ws in zip(head, widths, strict=False)]

    def line(cells: tuple[str, ...]) -> str:
        return "  ".join([*(x.ljust(w[i]) for i, x in enumerate(cells[:4])), cells[4]]).rstrip()

    lines = [line(head)]
    for r, ref in zip(rows, refs, strict=True):
        lines.append(line((r[0], ref[0], r[2], r[3], r[4])))
        lines += [line(("", more, "", "", "")) for more in ref[1:]]
    return "\n".join(lines)


def _measurements(res: LedgerResult) -> list[tuple[str, dict]]:
    """(claim id, details) of every measurement evidence of ``res``, in ledger order."""
    return [(c.id, e.get("details", {})) for c in res.claims for e in c.evidence
            if e["kind"] == "measurement"]  # fmt: skip


def unchecked_lines(res: LedgerResult) -> list[str]:
    """One line per reason a measured claim is not checkable here, with the claims it
    concerns: ``not checkable here (fig-3.2-accuracy, ...): <reason>``."""
    by_reason: dict[str, list[str]] = {}
    for cid, d in _measurements(res):
        if d.get("reproduced") is None and d.get("reason"):
            ids = by_reason.setdefault(d["reason"], [])
            if cid not in ids:
                ids.append(cid)
    return [f"not checkable here ({', '.join(ids)}): {why}" for why, ids in by_reason.items()]


def measured_source_line(res: LedgerResult) -> str:
    """Where the measured evidence came from, in one line (empty without measured claims):
    per experiment its records (directory and profile) and code fingerprint, then the
    machine(s) that trained them (:func:`deep.validate.runner.machine_text`; "machine not
    recorded" for records stored before the machine was)."""
    from deep.validate.runner import machine_text

    seen: dict[str, dict] = {}
    for _, d in _measurements(res):
        if d.get("experiment") and d["experiment"] not in seen:
            seen[d["experiment"]] = d
    if not seen:
        return ""
    used, unused, machines = [], [], {}
    for name, d in seen.items():
        if d.get("reproduced") is None:
            unused.append(name)
            continue
        how = "trained now" if d.get("trained") else "stored"
        used.append(f"{d.get('source', '?')} ({d.get('source_profile', '?')} profile, {how}, "
                    f"code {d.get('fingerprint', '?')})")  # fmt: skip
        ms = d.get("machines")
        text = ("this machine" if d.get("trained") else
                "; ".join(machine_text(m) for m in ms) if ms else "machine not recorded")
        machines.setdefault(text, []).append(name)
    if not used:
        return f"measured evidence: none usable here ({', '.join(unused)}: see above)"
    where = (next(iter(machines)) if len(machines) == 1 else
             "; ".join(f"{', '.join(n)}: {m}" for m, n in machines.items()))
    text = f"measured evidence: records {', '.join(used)}; produced on: {where}"
    return text + (f"; none usable for {', '.join(unused)} (see above)" if unused else "")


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
