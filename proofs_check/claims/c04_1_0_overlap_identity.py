"""Sec. 4.1.2: overlap of two distributions (Eq. 4.7-4.8), the identity the rest of the chapter
uses.

Numbered 0 because the ledger lists ``eq-4.8`` first in chapter 4, before Sec. 4.1.1's claims;
the rest of Sec. 4.1.2 is in :mod:`.c04_1_2_overlap_drift`.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from simlemma import bounds

from ..ledger import Evidence, Profile, Status, check, claim

claim(
    "eq-4.8",
    "Sec. 4.1.2, Eq. 4.7-4.8",
    "For two probability vectors p and p_hat with overlap p_bar = min(p, p_hat) (elementwise), "
    "the overlap mass is ||p_bar||_1 = 1 - ||p - p_hat||_1 / 2; Eq. 4.7's step "
    "||p - p_bar||_1 = ||p||_1 - ||p_bar||_1 holds because p - p_bar >= 0. Every line of the two "
    "printed displays holds as printed (Eq. 4.8's first line thresholds p - p_bar, which is "
    "already non-negative, so [p - p_bar]^+ = p - p_bar), and simlemma.bounds.overlap_mass "
    "computes ||p_bar||_1 (code = printed formula).",
    Status.HOLDS,
)


def printed_eq_4_7(p: np.ndarray, p_hat: np.ndarray) -> list[float]:
    r"""Eq. 4.7's chain as printed, ``\|p - \bar p\|_1 = \sum_i |p_i - \bar p_i| = \sum_i p_i
    - \sum_i \bar p_i = \|p\|_1 - \|\bar p\|_1`` with ``\bar p_i = \min(p_i, \hat p_i)``,
    each member by loops."""
    bar = [min(a, b) for a, b in zip(p, p_hat, strict=True)]
    return [sum(abs(a - b) for a, b in zip(p, bar, strict=True)),
            sum(abs(a - b) for a, b in zip(p, bar, strict=True)),
            sum(p) - sum(bar),
            sum(abs(a) for a in p) - sum(abs(b) for b in bar)]


def printed_eq_4_8(p: np.ndarray, p_hat: np.ndarray) -> list[float]:
    r"""Eq. 4.8's lines as printed: ``\|p - \hat p\|_1``, ``\|[p - \bar p]^+\|_1 + \|\hat p -
    \bar p\|_1``, ``\|p - \bar p\|_1 + \|\hat p - \bar p\|_1``, ``\|p\|_1 - \|\bar p\|_1 +
    \|\hat p\|_1 - \|\bar p\|_1``, ``1 + 1 - 2 \|\bar p\|_1``; then the conclusion
    ``\|\bar p\|_1 = 1 - \|p - \hat p\|_1 / 2`` as its last entry (the printed right side)."""
    bar = [min(a, b) for a, b in zip(p, p_hat, strict=True)]
    l1 = sum(abs(a - b) for a, b in zip(p, p_hat, strict=True))
    n_bar = sum(bar)
    d_p = sum(abs(a - b) for a, b in zip(p, bar, strict=True))
    d_q = sum(abs(a - b) for a, b in zip(p_hat, bar, strict=True))
    plus = sum(max(a - b, 0.0) for a, b in zip(p, bar, strict=True))
    return [l1, plus + d_q, d_p + d_q, sum(p) - n_bar + sum(p_hat) - n_bar, 2 - 2 * n_bar,
            1 - l1 / 2]


@check("eq-4.8")
def overlap_identity_symbolic(profile: Profile) -> Evidence:
    """``min(a, b) = (a + b - |a - b|) / 2`` summed over a distribution gives Eq. 4.8."""
    a, b = sp.symbols("a b", nonnegative=True)
    residual = sp.simplify((sp.Min(a, b) - (a + b - sp.Abs(a - b)) / 2).rewrite(sp.Piecewise))
    return Evidence(
        kind="symbolic",
        passed=residual == 0,
        summary="min(a, b) - (a + b - |a - b|)/2 simplifies to 0; summing over entries of two "
        "distributions gives ||p_bar||_1 = (1 + 1 - ||p - p_hat||_1)/2",
        residual=str(residual),
    )


@check("eq-4.8")
def overlap_identity_random(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-4.8", "random"))
    n = profile.instances
    S = rng.integers(2, 12, size=n)
    worst = 0.0
    for k in range(n):
        alpha = rng.choice([0.1, 1.0, 10.0])
        p, q = rng.dirichlet(np.full(S[k], alpha), size=2)
        q[rng.random(S[k]) < 0.3] = 0.0
        q = q / q.sum() if q.sum() > 0 else np.eye(S[k])[0]
        lines7, lines8 = printed_eq_4_7(p, q), printed_eq_4_8(p, q)
        code = float(bounds.overlap_mass(p, q))
        err = max(abs(code - lines8[-1]), max(lines8[:5]) - min(lines8[:5]),
                  max(lines7) - min(lines7), abs(lines7[-1] - (1 - code)))
        worst = max(worst, float(err))
    return Evidence(
        kind="property",
        passed=worst <= 1e-14,
        summary=f"code = printed formula: overlap_mass = 1 - ||p - p_hat||_1 / 2 and every line "
        f"of the printed Eq. 4.7 and 4.8 agree (max |difference| {worst:.2e}) over {n} random "
        "sparse pairs",
        instances=n,
        details={"max_abs_error": worst},
    )
