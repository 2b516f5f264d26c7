"""The proof chains of chapter 4 and appendix B, and the erratum lines of appendix A
(:mod:`proofs_check.proofs`) as ledger checks,
and two claims of ours proved over whole domains: the order of every bound family (sharp <=
tight <= classic) and the monotonicity of each bound in each argument.

Each proof of :data:`proofs_check.proofs.registry.CLAIM_PROOFS` becomes a check named
``proof_chain`` of every claim it proves; a claim whose proof chain (and every proof it cites)
is discharged earns the basis *proved* (:func:`proofs_check.runner.display_status`).
"""

from __future__ import annotations

import numpy as np

from simlemma import bounds

from ..ledger import Evidence, Profile, Status, check, claim
from ..proofs.orderings import BOUND_FORMULAS
from ..proofs.registry import CLAIM_PROOFS, proof_evidence

claim(
    "order-bounds",
    "Sec. 4.1.3-4.1.6, 4.2, appendix B.2-B.3 and simlemma.sharp (ours)",
    "Over the whole domain of every argument (rewards in [0, r_max], 0 <= gamma < 1, "
    "0 <= eps_T <= 2, or per entry 0 <= eps_T <= gamma for options, any horizon H >= 1 and "
    "|S| >= 2): tight <= classic for the discounted, V_MAX, finite-horizon and options "
    "families; each sharp supremum <= its family's printed bounds (one state included); the "
    "sharp drift 2(1 - (1 - eps_T/2)^t) <= t eps_T, attained by the drift witness; with a "
    "nonzero option diagonal the supremum lies between the zero-diagonal one and the printed "
    "bound at |S| + 1 states.",
    Status.HOLDS,
    ours=True,
)

claim(
    "monotone-bounds",
    "Chapter 4 and appendix B bounds, simlemma.bounds and simlemma.sharp (ours)",
    "Each bound is non-decreasing in each of its arguments over its whole domain (gamma, "
    "eps_T, eps_R, r_max or v_max, the horizon H, |S|), except Eq. 4.13 in eps_T, which is "
    "non-decreasing when eps_R <= (1 - gamma) V_MAX and non-increasing when eps_R >= (1 - "
    "gamma) V_MAX, and the overlap drift (1 - eps_T/2)^t, non-increasing in eps_T and t.",
    Status.HOLDS,
    ours=True,
)


def _package_matches_formulas(profile: Profile, claim_id: str) -> Evidence:
    """The package's functions compute the closed forms the proofs are about (seeded points
    over each domain, float64)."""
    rng = np.random.default_rng(profile.rng_seed(claim_id, "formulas"))
    m = max(50, profile.instances)
    g = rng.uniform(0, 0.999, m) * (rng.random(m) < 0.95)
    et, r = rng.uniform(0, 2, m), rng.uniform(0.1, 5, m)
    er = rng.uniform(0, 1, m) * r
    go = rng.uniform(0.01, 0.999, m)
    eto, n = rng.uniform(0, 1, m) * go, rng.integers(2, 9, m)
    worst, rows = 0.0, {}
    cases = {
        "classic": ((g, et, er, r), {}), "tight": ((g, et, er, r), {}),
        "classic_vmax": ((g, et, er, r), {}), "tight_vmax": ((g, et, er, r), {}),
        "sharp_vmax": ((g, et, er, r), {}),
        "options_classic": ((go, eto, er, n, r), {}), "options_tight": ((go, eto, er, n, r), {}),
        "options_sharp": ((go, eto, er, n, r), {}),
        "optimal_policy_loss": ((g, et, er, r), {}),
        "optimal_policy_loss_sharp": ((g, et, er, r), {}),
    }
    for name, (args, kw) in cases.items():
        got = np.asarray(getattr(bounds, name)(*args, **kw))
        want = np.asarray(BOUND_FORMULAS[name](*(a.astype(float) for a in args)))
        err = float(np.max(np.abs(got - want) / np.maximum(1.0, np.abs(want))))
        rows[name] = err
        worst = max(worst, err)
    return Evidence(
        kind="property",
        passed=worst <= 1e-9,
        summary=f"simlemma.bounds computes the proved closed forms: max relative difference "
        f"{worst:.1e} over {len(cases)} functions x {m} seeded points",
        instances=m * len(cases),
        details={"max_relative_difference": rows},
    )


@check("order-bounds")
def package_computes_the_proved_forms(profile: Profile) -> Evidence:
    return _package_matches_formulas(profile, "order-bounds")


@check("monotone-bounds")
def package_is_monotone_on_grids(profile: Profile) -> Evidence:
    """The package's functions are monotone on seeded grids (the proof is about the closed
    forms; this checks the code's numerics keep the direction)."""
    rng = np.random.default_rng(profile.rng_seed("monotone-bounds", "grid"))
    bad, n = [], 0
    for _ in range(max(20, profile.instances // 10)):
        g, et = float(rng.uniform(0, 0.99)), float(rng.uniform(0, 2))
        r = float(rng.uniform(0.1, 3))
        er = float(rng.uniform(0, r))
        for name, vary, arr in (
            ("tight", 0, np.sort(rng.uniform(0, 0.999, 30))),
            ("tight", 1, np.sort(rng.uniform(0, 2, 30))),
            ("classic", 0, np.sort(rng.uniform(0, 0.999, 30))),
            ("tight_finite", 1, np.sort(rng.uniform(0, 2, 30))),
        ):
            args: list = ([g, et, er, r] if name != "tight_finite" else [17, et, er, r])
            vals = []
            for x in arr:
                args[vary] = x
                vals.append(getattr(bounds, name)(*args))
            n += 1
            if np.any(np.diff(vals) < -1e-12 * np.maximum(1, np.abs(vals[1:]))):
                bad.append({"function": name, "argument": vary, "at": args})
    return Evidence(
        kind="property",
        passed=not bad,
        summary=f"non-decreasing on {n} seeded sorted grids of 30 points (tight and classic in "
        f"gamma, tight and tight_finite in eps_T): {len(bad)} violations",
        instances=n,
        counterexample=bad[0] if bad else None,
    )


def _register(proof: str, claim_id: str) -> None:
    def proof_chain(profile: Profile) -> Evidence:
        return proof_evidence(proof)

    proof_chain.__doc__ = f"The proof chain {proof!r}, discharged by z3 and sympy."
    check(claim_id)(proof_chain)


for _proof, _claims in CLAIM_PROOFS.items():
    for _cid in _claims:
        _register(_proof, _cid)
