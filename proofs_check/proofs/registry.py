"""Every proof chain, by name, the claims each one proves, and the ledger evidence of a proof.

A proof's name is the id of its main claim; its certificates are exported to
``<dir>/<name>/`` (:mod:`proofs_check.proofs.export`). A claim whose checks include a proof
earns the basis *proved* when that proof and every proof it cites are proved
(:func:`proof_evidence`); otherwise it stays *tested*.
"""

from __future__ import annotations

from collections.abc import Callable

from ..ledger import Evidence
from .core import Proof, ProofResult, discharge

__all__ = ["CLAIM_PROOFS", "build", "all_proofs", "proof_evidence", "discharge_all", "closure",
           "unknown_lemmas"]


def _builders() -> dict[str, Callable[[], Proof]]:
    from . import (
        appendix_a,
        beyond,
        classic,
        expansions,
        finite_horizon,
        options,
        orderings,
        overlap,
        policy_loss,
        theorem1,
        theorem2,
    )
    from .lemmas import lemma_proof

    return {
        "lemmas": lemma_proof,
        "eq-4.9": overlap.eq_4_9,
        "eq-4.10": overlap.eq_4_10,
        "sec-4.1.2-l1-steps": overlap.l1_recursion,
        "thm-1": theorem1.theorem_1,
        "thm-1-limits": theorem1.theorem_1_limits,
        "sec-4.1.3-taylor": expansions.taylor_discounted,
        "sec-B.2-taylor": expansions.taylor_finite,
        "sec-4.1.6": expansions.options_linearisation,
        "eq-4.8": expansions.overlap_identity,
        "eq-4.4": classic.classic_proof,
        "sec-4.1.5": policy_loss.policy_loss,
        "thm-2": theorem2.theorem_2,
        "thm-2-monotone": theorem2.vmax_facts,
        "sec-B.2-classic": finite_horizon.classic_finite,
        "sec-B.2-tight": finite_horizon.tight_finite,
        "sec-B.3": options.options_bound,
        "sec-B.3.1": options.options_witness,
        "beyond-thm-2": beyond.beyond_thm_2,
        "beyond-options": beyond.beyond_options,
        "beyond-small-S": beyond.beyond_small_s,
        "beyond-sec-4.1.5": beyond.beyond_policy_loss,
        "sec-A.1.3-argument": appendix_a.coin_argument,
        "sec-A.2": appendix_a.linear_cfn_first_line,
        "order-bounds": orderings.orderings,
        "monotone-bounds": orderings.monotonicity,
    }


_BUILT: dict[str, Proof] = {}


#: Which claims each proof proves (the proof's own name is its first claim).
CLAIM_PROOFS: dict[str, tuple[str, ...]] = {
    "eq-4.9": ("eq-4.9",),
    "eq-4.10": ("eq-4.10", "sec-4.1.2-chain"),
    "sec-4.1.2-l1-steps": ("sec-4.1.2-l1-steps", "sec-4.1.2-l1"),
    "thm-1": ("thm-1", "thm-1-proof", "sec-4.1.4"),
    "thm-1-limits": ("thm-1-limits",),
    "sec-4.1.3-taylor": ("sec-4.1.3-taylor",),
    "sec-B.2-taylor": ("sec-B.2-taylor",),
    "sec-4.1.6": ("sec-4.1.6",),
    "eq-4.8": ("eq-4.8",),
    "eq-4.4": ("eq-4.4", "eq-4.6", "sec-B.1"),
    "sec-4.1.5": ("sec-4.1.5",),
    "thm-2": ("thm-2", "thm-2-proof", "eq-4.12", "sec-4.2.1"),
    "thm-2-monotone": ("thm-2-monotone", "sec-4.2-remark"),
    "sec-B.2-classic": ("sec-B.2-classic",),
    "sec-B.2-tight": ("sec-B.2-tight",),
    "sec-B.3": ("sec-B.3", "sec-B.3-l1", "sec-B.3-overlap"),
    "sec-B.3.1": ("sec-B.3.1",),
    "beyond-thm-2": ("beyond-thm-2",),
    "beyond-options": ("beyond-options",),
    "beyond-small-S": ("beyond-small-S",),
    "beyond-sec-4.1.5": ("beyond-sec-4.1.5",),
    "order-bounds": ("order-bounds",),
    "monotone-bounds": ("monotone-bounds",),
    "sec-A.1.3-argument": ("sec-A.1.3-argument",),
    "sec-A.2": ("sec-A.2",),
    "lemmas": (),
}


def build(name: str) -> Proof:
    """The proof called ``name`` (built once; the modules import the proofs they cite, so
    citations cannot form a cycle)."""
    if name in _BUILT:
        return _BUILT[name]
    builders = _builders()
    if name not in builders:
        raise KeyError(f"unknown proof {name!r}; proofs: {', '.join(builders)}")
    p = builders[name]()
    if p.name != name:
        raise ValueError(f"builder of {name!r} made a proof named {p.name!r}")
    unknown_lemmas(p)
    _BUILT[name] = p
    return p


def unknown_lemmas(proof: Proof) -> None:
    """Refuse a proof whose steps cite a lemma not stated in :data:`lemmas.LEMMAS`, or cite a
    proof not in the registry."""
    from .lemmas import LEMMAS

    bad = sorted({f"{s.name}: {x}" for s in proof.steps for x in s.uses if x not in LEMMAS})
    if bad:
        raise ValueError(f"proof {proof.name!r} cites unknown lemma(s): {bad}")
    missing = [c for c in proof.cites if c not in _builders()]
    if missing:
        raise ValueError(f"proof {proof.name!r} cites proofs not in the registry: {missing}")


def all_proofs() -> list[Proof]:
    return [build(n) for n in _builders()]


def closure(name: str) -> list[str]:
    """``name`` and every proof it cites, transitively (and the lemma cores), in order."""
    out: list[str] = []

    def visit(n: str) -> None:
        if n in out:
            return
        out.append(n)
        for c in build(n).cites:
            visit(c)

    visit(name)
    if "lemmas" not in out:
        out.append("lemmas")
    return out


def discharge_all(names: list[str]) -> dict[str, ProofResult]:
    return {n: discharge(build(n), CLAIM_PROOFS.get(n, ())) for n in names}


def proof_evidence(name: str) -> Evidence:
    """The ledger evidence of proof ``name``: it is *proved* when it and every proof it cites
    (and the lemma cores) answered as expected; a step whose definite answer contradicts its
    expectation fails the check (a finding); an undecided step leaves the claim tested."""
    results = discharge_all(closure(name))
    own = results[name]
    proved = all(r.proved for r in results.values())
    contradicted = [f"{r.name}/{s.name}: {s.reason}" for r in results.values()
                    for s in r.contradicted]
    undecided = [f"{r.name}/{s.name}: {s.reason}" for r in results.values()
                 for s in r.undecided]
    n = len(own.steps)
    tools = {}
    for s in own.steps:
        tools[s.tool] = tools.get(s.tool, 0) + 1
    refuted = own.refuted
    verdict = ("proved" if proved else "discharged, but the chain covers only the erratum's "
               "lines (the claim stays tested)" if not own.complete and own.discharged
               else "not proved")
    parts = [f"{verdict}: {sum(s.ok for s in own.steps)} of {n} steps answered as expected ("
             + ", ".join(f"{k} {v}" for k, v in tools.items()) + ")"]
    printed = [s for s in refuted if s.printed]
    needed = [s for s in refuted if not s.printed]
    if printed:
        parts.append(f"{len(printed)} printed step(s) refuted with a solver counterexample: "
                     + ", ".join(s.name for s in printed))
    if needed:
        parts.append(f"{len(needed)} step(s) showing a hypothesis is needed (counterexample "
                     "without it): " + ", ".join(s.name for s in needed))
    cited = [c for c in closure(name)[1:]]
    if cited:
        parts.append("uses " + ", ".join(f"{c} ({'proved' if results[c].proved else 'NOT'})"
                                         for c in cited))
    if undecided:
        parts.append(f"undecided: {'; '.join(undecided)}")
    if contradicted:
        parts.append(f"CONTRADICTED: {'; '.join(contradicted)}")
    lemmas = sorted({lem for s in own.steps for lem in s.lemmas})
    cex = {f"{s.name}": s.counterexample for s in refuted}
    return Evidence(
        kind="proof",
        passed=not contradicted,
        summary="; ".join(parts),
        instances=0,
        counterexample=cex or None,
        details={"proof": name, "proved": proved, "steps": n,
                 "results": {k: v.to_dict() for k, v in results.items()},
                 "lemmas": lemmas, "cites": cited},
    )
