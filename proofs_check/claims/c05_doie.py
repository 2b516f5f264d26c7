"""Chapter 5, Sec. 5.1-5.1.1 and appendix C.1: DOIE's optimistic Q-function (Eq. 5.1), its
knownness (Eq. 5.4-5.6) and the covering-set knownness (Algorithm 2, Eq. 5.8-5.10).

The printed formulas are written out as ``printed_eq_5_*`` functions and evaluated against the
code (``tabular.rules``, ``tabular.knownness``). Value shaping (Eq. 5.11), adaptive filtering
and reward shaping (appendix C) are in :mod:`.c05_e_shaping`."""

from __future__ import annotations

import numpy as np
import sympy as sp

from tabular import knownness as kn
from tabular import rules

from ..ledger import Evidence, Profile, Status, check, claim
from ._definitions import agreement

claim(
    "eq-5.1",
    "Sec. 5.1, Eq. 5.1",
    "Q^+ = kappa Q + (1 - kappa) Q_MAX with kappa in [0, 1] satisfies Q^+ >= Q wherever "
    "Q_MAX >= Q (the current estimate), with Q^+ = Q at kappa = 1 (complete exploration) and "
    "Q^+ = Q_MAX at kappa = 0 (no interaction). The premise the text gives, Q_MAX >= Q*, does "
    "not suffice: an estimate Q above Q_MAX is pulled down.",
    Status.FALSE,
    erratum="Sec. 5.1, after Eq. 5.1: 'Choosing an optimistic upper-bound where Q_MAX >= Q* "
    "everywhere ensures that Q^+(s, a) >= Q(s, a)' is false for an estimate Q: "
    "Q^+ - Q = (1 - kappa)(Q_MAX - Q), negative wherever Q > Q_MAX and kappa < 1 (e.g. Q* = 0, "
    "Q = 2, Q_MAX = 1, kappa = 1/2 gives Q^+ = 1.5 < Q). Corrected: Q^+ >= Q wherever "
    "Q <= Q_MAX (or kappa = 1); Q_MAX >= Q* gives Q^+ >= Q only for estimates Q <= Q_MAX, "
    "e.g. Q = Q*. (The formula of Eq. 5.1 itself is printed correctly: tabular.rules.q_plus "
    "computes it.)",
)

claim(
    "eq-5.6",
    "Sec. 5.1, Eq. 5.4-5.6",
    "beta(d) = 1/(1 + (d/d0)^2) has beta(0) = 1, decreases strictly on d >= 0 to 0 at infinity, "
    "agrees with the Gaussian exp(-(d/d0)^2) to second order at 0 and decays polynomially "
    "(beta(d) (d/d0)^2 -> 1), not exponentially; so kappa = beta(d_min) is 1 on observed points "
    "and in (0, 1) elsewhere. tabular.knownness.knownness, d_min and kernel (tabular.rules."
    "knownness) compute Eq. 5.4, 5.5 and 5.6 as printed, X the observed points.",
    Status.HOLDS,
)

claim(
    "alg-2",
    "Sec. 5.1.1, Algorithm 2",
    "The set kept by Algorithm 2 (a point is added iff it is farther than eps from every point "
    "kept so far) is an eps-covering of all points seen so far, and its members are pairwise "
    "more than eps apart.",
    Status.HOLDS,
)

claim(
    "eq-5.10",
    "Sec. 5.1.1, Eq. 5.8-5.10; appendix C.1",
    "If X_hat is an eps-covering of the observed set X (every x in X within eps of X_hat), then "
    "d_hat_min(x) = max(min_{X_hat} d(x, .) - eps, 0) <= d_min(x) for every query x, hence "
    "kappa_hat(x) >= kappa(x) (beta is non-increasing): the covering-set knownness is an upper "
    "bound of the exact knownness. Each step of the proof in appendix C.1 holds. "
    "tabular.knownness.d_min_hat (tabular.rules.optimistic_d_min) and approx_knownness compute "
    "Eq. 5.8 and 5.9 as printed.",
    Status.TEXT_ERROR,
    erratum="Sec. 5.1.1 says the proof of Eq. 5.10 is 'in Appendix A'; it is in appendix C.1, "
    "whose heading calls it 'Proof of Equation 11' (the paper's numbering) instead of "
    "Eq. 5.10. The relation itself, kappa_hat >= kappa, holds as printed.",
)

claim(
    "sec-5.1.1",
    "Sec. 5.1.1 (after Eq. 5.10); Fig. 5.1 caption",
    "If the state-action space is compact and X_hat is an eps-covering of the whole space, then "
    "d_hat_min(x) = 0 and kappa_hat(x) = beta(0) = 1 for every x: the approximate knownness goes "
    "to 1 everywhere in the limit of thorough exploration (Q^+ reduces to Q), as Fig. 5.1's "
    "caption (d_hat_min = 0) implies.",
    Status.FALSE,
    erratum="Sec. 5.1.1, after Eq. 5.10: 'if X_hat is an eps-covering of the space, it follows "
    "that kappa_hat(x) = 0 for all x ... knownness goes to 0 everywhere in the limit of thorough "
    "exploration' has the limit backwards. Covering gives d_hat_min = 0 (the caption of "
    "Fig. 5.1 says so), so kappa_hat = beta(0) = 1 everywhere. Corrected: kappa_hat(x) = 1 for "
    "all x, knownness goes to 1 (Q^+ -> Q, the 'reduces to Q-learning' of the chapter "
    "introduction).",
)


@check("eq-5.1")
def optimism_premise_counterexample(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-5.1", "search"))
    N = profile.instances * 10
    q_star = rng.uniform(0, 1, N)
    q_max = q_star + rng.uniform(0, 1, N)  # the premise Q_MAX >= Q*
    q = q_star + rng.normal(0, 1, N)  # an estimate of Q*
    kappa = rng.uniform(0, 1, N)
    q_plus = kappa * q + (1 - kappa) * q_max
    bad = np.flatnonzero(q_plus < q - 1e-12)
    # the corrected statement: Q <= Q_MAX implies Q^+ >= Q; kappa = 1 and 0 are the two limits
    ok = q <= q_max
    corrected = bool(np.all(q_plus[ok] >= q[ok] - 1e-12))
    limits = np.allclose(1.0 * q + 0.0 * q_max, q) and np.allclose(0.0 * q + 1.0 * q_max, q_max)
    i = int(bad[0]) if bad.size else None
    ce = None if i is None else {"Q_star": q_star[i], "Q": q[i], "Q_MAX": q_max[i],
                                 "kappa": kappa[i], "Q_plus": q_plus[i]}
    return Evidence(
        kind="property",
        passed=bad.size > 0 and corrected and limits,
        summary=f"{bad.size} of {N} random instances with Q_MAX >= Q* have Q^+ < Q (all with "
        "Q > Q_MAX); whenever Q <= Q_MAX, Q^+ >= Q",
        instances=N,
        counterexample={k: float(v) for k, v in ce.items()} if ce else None,
    )


def printed_eq_5_1(q: float, kappa: float, q_max: float) -> float:
    r"""Eq. 5.1 as printed: ``Q^+(s, a) = \kappa(s, a) Q(s, a) + (1 - \kappa(s, a))
    Q_{MAX}(s, a)``."""
    return kappa * q + (1 - kappa) * q_max


@check("eq-5.1")
def q_plus_is_printed_eq_5_1(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-5.1", "printed"))
    N, A = profile.instances, 4
    q, q_max = rng.normal(0, 3, (N, A)), rng.uniform(0, 5, (N, A))
    kappa = rng.uniform(0, 1, (N, A))
    kappa[: N // 5] = rng.choice([0.0, 1.0], (N // 5, A))
    direct = np.array([[printed_eq_5_1(q[i, a], kappa[i, a], q_max[i, a]) for a in range(A)]
                       for i in range(N)])
    return agreement("Eq. 5.1", rules.q_plus(q, kappa, q_max), direct, instances=N,
                     uses=[("q_plus", ["deep/targets.py"])])


def printed_eq_5_5(x, X, A=None) -> float:
    r"""Eq. 5.5 as printed: ``d_{\min}(x) = \min_{x' \in X} d(x, x')``, with Eq. 5.7's
    ``d(x_1, x_2) = \|A x_1 - A x_2\|_2`` (``A = I`` when ``None``), by loops."""
    M = np.eye(len(x)) if A is None else A
    k = len(x)

    def d(u, w) -> float:
        du = [sum(M[r, c] * (u[c] - w[c]) for c in range(k)) for r in range(M.shape[0])]
        return float(np.sqrt(sum(t * t for t in du)))

    return min(d(x, xp) for xp in X)


def printed_eq_5_6(d: float, d0: float) -> float:
    r"""Eq. 5.6 as printed: ``\beta(d) = \frac{1}{1 + (d / d_0)^2}``."""
    return 1 / (1 + (d / d0) ** 2)


def printed_eq_5_4(x, X, d0: float, A=None) -> float:
    r"""Eq. 5.4 as printed: ``\kappa(x) = \beta(d_{\min}(x))``."""
    return printed_eq_5_6(printed_eq_5_5(x, X, A), d0)


def printed_eq_5_8(x, X_hat, eps: float, A=None) -> float:
    r"""Eq. 5.8 as printed: ``\hat d_{\min}(x) = \max\{\min_{x' \in \hat X} d(x, x') -
    \epsilon,\ 0\}``."""
    return max(printed_eq_5_5(x, X_hat, A) - eps, 0.0)


def printed_eq_5_9(x, X_hat, eps: float, d0: float, A=None) -> float:
    r"""Eq. 5.9 as printed: ``\hat\kappa(x) = \beta(\hat d_{\min}(x))``."""
    return printed_eq_5_6(printed_eq_5_8(x, X_hat, eps, A), d0)


def _query_sets(profile: Profile, claim_id: str):
    rng = np.random.default_rng(profile.rng_seed(claim_id, "printed"))
    for _ in range(max(10, profile.instances // 20)):
        k = int(rng.integers(1, 4))
        X = rng.normal(0, 2, (int(rng.integers(1, 12)), k))
        x = np.concatenate([X[:2], rng.normal(0, 3, (6, k))])  # observed points and others
        A = rng.normal(0, 1, (k, k)) if rng.random() < 0.5 else None
        yield rng, x, X, A, float(rng.choice([0.1, 1.0, 3.0]))


@check("eq-5.6")
def knownness_is_printed_eq_5_4_to_5_6(profile: Profile) -> Evidence:
    impl, direct = [], []
    n = 0
    for _, x, X, A, d0 in _query_sets(profile, "eq-5.6"):
        impl += [kn.knownness(x, X, d0, A), kn.d_min(x, X, A)]
        direct += [np.array([printed_eq_5_4(q, X, d0, A) for q in x]),
                   np.array([printed_eq_5_5(q, X, A) for q in x])]
        n += 1
    d = np.linspace(0, 10, 41)
    impl.append(np.asarray(kn.kernel(d, 0.7)))
    direct.append(np.array([printed_eq_5_6(t, 0.7) for t in d]))
    return agreement("Eq. 5.4-5.6", np.concatenate(impl), np.concatenate(direct), instances=n,
                     atol=1e-12, rtol=1e-12, uses=[("knownness", ["tabular/knownness.py"])])


@check("eq-5.6")
def kernel_properties_symbolic(profile: Profile) -> Evidence:
    d, d0 = sp.symbols("d d0", positive=True)
    beta = 1 / (1 + (d / d0) ** 2)
    at0 = beta.subs(d, 0)
    deriv = sp.simplify(sp.diff(beta, d))
    decreasing = sp.ask(sp.Q.negative(deriv), sp.Q.positive(d) & sp.Q.positive(d0))
    series_gap = sp.series(beta - sp.exp(-(d / d0) ** 2), d, 0, 4).removeO()
    tail = sp.limit(beta * (d / d0) ** 2, d, sp.oo)
    return Evidence(
        kind="symbolic",
        passed=at0 == 1 and bool(decreasing) and sp.simplify(series_gap) == 0 and tail == 1
        and sp.limit(beta, d, sp.oo) == 0,
        summary=f"beta(0) = {at0}; beta' = {deriv} < 0; beta - exp(-(d/d0)^2) = O(d^4); "
        f"beta (d/d0)^2 -> {tail} (polynomial tail)",
        residual=str(sp.simplify(series_gap)),
    )


def _point_sets(rng: np.random.Generator, profile: Profile):
    for _ in range(max(10, profile.instances // 10)):
        k = int(rng.integers(1, 4))
        n = int(rng.integers(5, 120))
        centers = rng.normal(0, 3, (int(rng.integers(1, 5)), k))
        X = centers[rng.integers(0, len(centers), n)] + rng.normal(0, 1, (n, k))
        A = rng.normal(0, 1, (k, k)) if rng.random() < 0.5 else None
        eps = float(rng.choice([0.05, 0.3, 1.0, 3.0]))
        yield X, A, eps


@check("alg-2")
def covering_set_is_covering_and_packing(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("alg-2", "sets"))
    count = cover_ok = pack_ok = 0
    sizes = []
    for X, A, eps in _point_sets(rng, profile):
        kept = kn.covering_set(X, eps, A)
        Xh = X[kept]
        # covering of every prefix (all points seen so far), at every time
        cover_ok += all(
            kn.is_covering(Xh[kept <= t], X[: t + 1], eps, A) for t in range(0, len(X), 7)
        ) and kn.is_covering(Xh, X, eps, A)
        D = kn.distances(Xh, Xh, A)
        pack_ok += bool(np.all(D[~np.eye(len(Xh), dtype=bool)] > eps))
        sizes.append(len(Xh) / len(X))
        count += 1
    return Evidence(
        kind="property",
        passed=cover_ok == count and pack_ok == count,
        summary=f"{cover_ok}/{count} kept sets are eps-coverings of every prefix, {pack_ok}/"
        f"{count} are eps-packings (mean kept fraction {np.mean(sizes):.2f})",
        instances=count,
    )


@check("eq-5.10")
def approx_knownness_upper_bounds_exact(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-5.10", "sets"))
    worst = -np.inf
    count = strict = total = 0
    step_violation = 0.0
    for X, A, eps in _point_sets(rng, profile):
        # Algorithm 2's covering, and a random eps-covering not built by Algorithm 2
        order = rng.permutation(len(X))
        coverings = [X[order][kn.covering_set(X[order], eps, A)]]
        jitter = X + rng.normal(0, 1, X.shape) * eps / (4 * np.sqrt(X.shape[1]))
        if A is None:
            coverings.append(jitter[kn.covering_set(jitter, eps / 2)])
        for Xh in coverings:
            if not kn.is_covering(Xh, X, eps, A):
                continue
            x = np.concatenate([X, X.mean(0) + rng.normal(0, 4, (50, X.shape[1]))])
            d0 = float(rng.choice([0.1, 1.0, 5.0]))
            k_exact = kn.knownness(x, X, d0, A)
            k_hat = kn.approx_knownness(x, Xh, eps, d0, A)
            worst = max(worst, float(np.max(k_exact - k_hat)))
            strict += int(np.sum(k_hat > k_exact + 1e-12))
            total += len(x)
            # appendix C.1, step by step: x* nearest in X, x_hat* covering x*
            D = kn.distances(x, X, A)
            star = D.argmin(1)
            Dh = kn.distances(X[star], Xh, A)
            hat_star = Dh.argmin(1)
            lhs = kn.distances(x, Xh, A)[np.arange(len(x)), hat_star]
            triangle = lhs - (D[np.arange(len(x)), star] + Dh[np.arange(len(x)), hat_star])
            covered = Dh[np.arange(len(x)), hat_star] - eps
            final = kn.d_min_hat(x, Xh, eps, A) - D.min(1)
            step_violation = max(step_violation, float(triangle.max()), float(covered.max()),
                                 float(final.max()))
            count += 1
    return Evidence(
        kind="property",
        passed=count > 0 and worst <= 1e-12 and step_violation <= 1e-9,
        summary=f"max(kappa - kappa_hat) = {worst:.1e} <= 0 over {total} queries in {count} "
        f"coverings ({strict} strict); appendix C.1's steps (triangle inequality, covering "
        f"radius, d_hat <= d) never violated (max {step_violation:.1e})",
        instances=total,
        worst_ratio=None,
        details={"strict_queries": strict},
    )


@check("eq-5.10")
def covering_knownness_is_printed_eq_5_8_and_5_9(profile: Profile) -> Evidence:
    impl, direct = [], []
    n = 0
    for rng, x, X, A, d0 in _query_sets(profile, "eq-5.10"):
        eps = float(rng.choice([0.0, 0.2, 1.0]))
        Xh = X[kn.covering_set(X, eps, A)]
        impl += [kn.d_min_hat(x, Xh, eps, A), kn.approx_knownness(x, Xh, eps, d0, A)]
        direct += [np.array([printed_eq_5_8(q, Xh, eps, A) for q in x]),
                   np.array([printed_eq_5_9(q, Xh, eps, d0, A) for q in x])]
        n += 1
    return agreement("Eq. 5.8-5.9", np.concatenate(impl), np.concatenate(direct), instances=n,
                     atol=1e-12, rtol=1e-12,
                     uses=[("optimistic_d_min", ["tabular/knownness.py"])])


@check("sec-5.1.1")
def full_covering_gives_knownness_one(profile: Profile) -> Evidence:
    """A grid eps-covering of [0, 1]^2: kappa_hat is 1 everywhere, not 0."""
    rng = np.random.default_rng(profile.rng_seed("sec-5.1.1", "grid"))
    eps = 0.1
    m = int(np.ceil(1.0 / (eps * np.sqrt(2.0))))  # cells of side <= eps sqrt 2: centres cover
    g = (np.arange(m) + 0.5) / m
    Xh = np.stack(np.meshgrid(g, g), -1).reshape(-1, 2)
    x = rng.random((max(1000, profile.samples // 10), 2))
    covered = kn.is_covering(Xh, x, eps)
    k_hat = kn.approx_knownness(x, Xh, eps, d0=0.05)
    k_exact = kn.knownness(x, Xh, d0=0.05)  # exact knownness of the covering set itself
    passed = covered and bool(np.all(k_hat == 1.0)) and float(k_exact.min()) < 1.0
    return Evidence(
        kind="witness",
        passed=passed,
        summary=f"{len(Xh)}-point grid eps-covering of [0,1]^2 (eps = {eps}): kappa_hat = 1 at "
        f"all {len(x)} random queries (min {k_hat.min():.3f}), never 0; exact kappa of the grid "
        f"points ranges down to {k_exact.min():.3f}",
        instances=len(x),
        counterexample={"eps": eps, "grid_points": len(Xh), "min_kappa_hat": float(k_hat.min()),
                        "max_kappa_hat": float(k_hat.max())},
    )
