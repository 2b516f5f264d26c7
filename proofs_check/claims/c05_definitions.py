"""Sec. 5.1's numbered definitions not covered by a claim: DOIE's bootstrap target (Eq. 5.2, an
erratum: it is printed at the current state), its greedy action (Eq. 5.3) and the weighted
metric (Eq. 5.7). Status *definition* where the printed formula is the code's (see
:mod:`._definitions`)."""

from __future__ import annotations

import numpy as np

from tabular import knownness as kn
from tabular import rules

from ..ledger import Evidence, Profile, Status, check, claim
from ._definitions import agreement, erratum_agreement

claim(
    "eq-5.2",
    "Sec. 5.1, Eq. 5.2",
    "DOIE's bootstrapping, as intended: Q(s, a) <- r(s, a) + max_a' gamma Q^+(s', a'), the "
    "next state's optimistic values, Q^+ = kappa Q + (1 - kappa) Q_MAX (Eq. 5.1) at the next "
    "pairs (s', a'). Implemented by tabular.rules.doie_target(r, q_next, knownness_next, "
    "q_max_next, gamma); used by deep.targets (the 'doie' rule). The printed Eq. 5.2 takes "
    "Q^+ at the current state s instead (see the erratum); the code implements the corrected "
    "form.",
    Status.TEXT_ERROR,
    erratum="Sec. 5.1, Eq. 5.2 prints Q(s, a) <- r(s, a) + max_a' gamma Q^+(s, a'): the "
    "bootstrap is taken at the current state s, which makes the target depend on s's own "
    "optimistic values and never on where the transition leads. The surrounding text says the "
    "opposite (knownness 'modulates only the next-state's value'), Eq. 2.5 and 2.7 bootstrap "
    "from s_{t+1}, and the code does too. Corrected: Q(s, a) <- r(s, a) + gamma max_a' "
    "Q^+(s', a'). The two differ whenever the current and next states' optimistic values "
    "differ (a seeded input is recorded). Appendix C.4.4 cites Eq. 5.2 and 5.3 as 'equation 3 "
    "and equation 4' (the paper's numbering).",
)

claim(
    "eq-5.3",
    "Sec. 5.1, Eq. 5.3",
    "Definition, DOIE's acting, as printed: pi_{Q+}(s) = argmax_a Q^+(s, a), with the "
    "knownness of the current pairs (s, a). The printed argmax leaves ties open; we break them "
    "to the lowest action index, as numpy's argmax does. Implemented by "
    "tabular.rules.doie_action(q, knownness, q_max); used by deep.dqn (acting) and "
    "deep.targets (double DQN's choice of a'). Code = printed formula.",
    Status.DEFINITION,
)

claim(
    "eq-5.7",
    "Sec. 5.1, Eq. 5.7",
    "Definition, the weighted L2 metric on state-action vectors: d(x1, x2) = ||A x1 - A x2||_2. "
    "Implemented by tabular.knownness.distances(x, y, A) (pairwise, A a matrix; A = None is "
    "the plain L2); tabular.knownness.CoveringSet and deep.novelty.knownness take a diagonal "
    "A as a vector and scale x * A, the same metric. Used by tabular.knownness.d_min "
    "(Eq. 5.5) and so by the knownness of Eq. 5.4 and 5.8-5.9. Code = printed formula.",
    Status.DEFINITION,
)


def _next_state_values(profile: Profile, claim_id: str):
    rng = np.random.default_rng(profile.rng_seed(claim_id, "inputs"))
    N, A = profile.instances, 5
    q = rng.normal(0, 2, (N, A))
    kappa = rng.uniform(0, 1, (N, A))
    kappa[: N // 5] = rng.choice([0.0, 1.0], (N // 5, A))  # the two limits
    q_max = rng.uniform(0, 4, (N, A))
    return rng, N, A, q, kappa, q_max


def _q_plus(q: float, kappa: float, q_max: float) -> float:
    """Eq. 5.1, one pair: kappa Q + (1 - kappa) Q_MAX."""
    return kappa * q + (1 - kappa) * q_max


def printed_eq_5_2(r: float, gamma: float, q_s, kappa_s, q_max_s) -> float:
    r"""Eq. 5.2 as printed: ``Q(s, a) \leftarrow r(s, a) + \max_{a'} \gamma Q^+(s, a')``, with
    ``Q^+`` of Eq. 5.1 at the *current* state's pairs ``(s, a')`` (the rows ``q_s``,
    ``kappa_s``, ``q_max_s`` over ``a'``)."""
    return r + max(gamma * _q_plus(q_s[a], kappa_s[a], q_max_s[a]) for a in range(len(q_s)))


def corrected_eq_5_2(r: float, gamma: float, q_next, kappa_next, q_max_next) -> float:
    r"""Eq. 5.2 corrected: ``r(s, a) + \gamma \max_{a'} Q^+(s', a')``, at the next state."""
    return r + gamma * max(_q_plus(q_next[a], kappa_next[a], q_max_next[a])
                           for a in range(len(q_next)))


@check("eq-5.2")
def doie_target_is_corrected_eq_5_2(profile: Profile) -> Evidence:
    """Seeded transitions (s, a, r, s') with the current and the next state's Q, knownness and
    Q_MAX rows: the code's target against the printed (current state) and corrected (next
    state) Eq. 5.2."""
    rng, N, A, q, kappa, q_max = _next_state_values(profile, "eq-5.2")
    q_s = rng.normal(0, 2, (N, A))  # the current state's rows
    kappa_s, q_max_s = rng.uniform(0, 1, (N, A)), rng.uniform(0, 4, (N, A))
    r = rng.uniform(0, 1, N)
    gamma = rng.uniform(0, 0.999, N)
    code = rules.doie_target(r, q, kappa, q_max, gamma)
    printed = [printed_eq_5_2(r[i], gamma[i], q_s[i], kappa_s[i], q_max_s[i]) for i in range(N)]
    corrected = [corrected_eq_5_2(r[i], gamma[i], q[i], kappa[i], q_max[i]) for i in range(N)]
    inputs = [{"r": r[i], "gamma": gamma[i], "Q(s, .)": q_s[i], "kappa(s, .)": kappa_s[i],
               "Q_MAX(s, .)": q_max_s[i], "Q(s', .)": q[i], "kappa(s', .)": kappa[i],
               "Q_MAX(s', .)": q_max[i]} for i in range(N)]  # fmt: skip
    return erratum_agreement("Eq. 5.2", printed=printed, corrected=corrected, code=list(code),
                             inputs=inputs, atol=1e-12, rtol=1e-12,
                             uses=[("doie_target", ["deep/targets.py"])])


def printed_eq_5_3(q_s, kappa_s, q_max_s) -> int:
    r"""Eq. 5.3 as printed: ``\pi_{Q^+}(s) = \arg\max_a Q^+(s, a)`` (the first maximiser)."""
    vals = [_q_plus(q_s[a], kappa_s[a], q_max_s[a]) for a in range(len(q_s))]
    return vals.index(max(vals))


def printed_eq_5_7(x1, x2, A: np.ndarray) -> float:
    r"""Eq. 5.7 as printed: ``d(x_1, x_2) = \|A x_1 - A x_2\|_2``, by loops."""
    k = len(x1)
    Ax1 = [sum(A[r, c] * x1[c] for c in range(k)) for r in range(A.shape[0])]
    Ax2 = [sum(A[r, c] * x2[c] for c in range(k)) for r in range(A.shape[0])]
    return float(np.sqrt(sum((a - b) ** 2 for a, b in zip(Ax1, Ax2, strict=True))))


@check("eq-5.3")
def doie_action_is_eq_5_3(profile: Profile) -> Evidence:
    rng, N, A, q, kappa, q_max = _next_state_values(profile, "eq-5.3")
    q[: N // 4] = np.round(q[: N // 4])  # exact ties among the known pairs
    kappa[: N // 4] = 1.0
    impl = rules.doie_action(q, kappa, q_max)
    direct = [printed_eq_5_3(q[i], kappa[i], q_max[i]) for i in range(N)]
    return agreement("Eq. 5.3", np.asarray(impl), np.array(direct), instances=N,
                     uses=[("doie_action", ["deep/dqn.py", "deep/targets.py"])],
                     reading="with ties to the lowest action")


@check("eq-5.7")
def distances_are_eq_5_7(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-5.7", "inputs"))
    n = max(10, profile.instances // 20)
    impl, direct = [], []
    for _ in range(n):
        k, nx, ny = int(rng.integers(1, 5)), int(rng.integers(1, 6)), int(rng.integers(1, 6))
        x, y = rng.normal(0, 1, (nx, k)), rng.normal(0, 1, (ny, k))
        A = rng.normal(0, 1, (k, k))
        a = rng.uniform(0.1, 3, k)
        for M, got in ((A, kn.distances(x, y, A)), (np.diag(a), kn.distances(x * a, y * a)),
                       (np.eye(k), kn.distances(x, y))):
            want = np.array([[printed_eq_5_7(x[i], y[j], M) for j in range(ny)]
                             for i in range(nx)])
            impl.append(got.ravel())
            direct.append(want.ravel())
    return agreement("Eq. 5.7", np.concatenate(impl), np.concatenate(direct), instances=3 * n,
                     atol=1e-12, rtol=1e-12,
                     uses=[("distances", ["tabular/knownness.py"])])
