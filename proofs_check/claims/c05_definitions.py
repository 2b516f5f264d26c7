"""Sec. 5.1's numbered definitions not covered by a claim: DOIE's bootstrap target (Eq. 5.2),
its greedy action (Eq. 5.3) and the weighted metric (Eq. 5.7). Status *definition* (see
:mod:`._definitions`)."""

from __future__ import annotations

import numpy as np

from tabular import knownness as kn
from tabular import rules

from ..ledger import Evidence, Profile, Status, check, claim
from ._definitions import agreement

claim(
    "eq-5.2",
    "Sec. 5.1, Eq. 5.2",
    "Definition, DOIE's bootstrapping: Q(s, a) <- r(s, a) + max_a' gamma Q^+(s', a'), with "
    "Q^+ = kappa Q + (1 - kappa) Q_MAX (Eq. 5.1) at the next pairs (s', a'). Implemented by "
    "tabular.rules.doie_target(r, q_next, knownness_next, q_max_next, gamma); used by "
    "deep.targets (the 'doie' rule).",
    Status.DEFINITION,
)

claim(
    "eq-5.3",
    "Sec. 5.1, Eq. 5.3",
    "Definition, DOIE's acting: pi_{Q+}(s) = argmax_a Q^+(s, a), with the knownness of the "
    "current pairs (s, a) (ties to the lowest action index). Implemented by "
    "tabular.rules.doie_action(q, knownness, q_max); used by deep.dqn (acting) and "
    "deep.targets (double DQN's choice of a').",
    Status.DEFINITION,
)

claim(
    "eq-5.7",
    "Sec. 5.1, Eq. 5.7",
    "Definition, the weighted L2 metric on state-action vectors: d(x1, x2) = ||A x1 - A x2||_2. "
    "Implemented by tabular.knownness.distances(x, y, A) (pairwise, A a matrix; A = None is "
    "the plain L2); tabular.knownness.CoveringSet and deep.novelty.knownness take a diagonal "
    "A as a vector and scale x * A, the same metric. Used by tabular.knownness.d_min "
    "(Eq. 5.5) and so by the knownness of Eq. 5.4 and 5.8-5.9.",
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


@check("eq-5.2")
def doie_target_is_eq_5_2(profile: Profile) -> Evidence:
    rng, N, A, q, kappa, q_max = _next_state_values(profile, "eq-5.2")
    r = rng.uniform(0, 1, N)
    gamma = rng.uniform(0, 0.999, N)
    impl = rules.doie_target(r, q, kappa, q_max, gamma)
    direct = np.array([r[i] + max(gamma[i] * (kappa[i, a] * q[i, a]
                                               + (1 - kappa[i, a]) * q_max[i, a])
                                  for a in range(A)) for i in range(N)])  # fmt: skip
    return agreement("Eq. 5.2", impl, direct, instances=N, atol=1e-12, rtol=1e-12,
                     uses=[("doie_target", ["deep/targets.py"])])


@check("eq-5.3")
def doie_action_is_eq_5_3(profile: Profile) -> Evidence:
    rng, N, A, q, kappa, q_max = _next_state_values(profile, "eq-5.3")
    q[: N // 4] = np.round(q[: N // 4])  # exact ties among the known pairs
    kappa[: N // 4] = 1.0
    impl = rules.doie_action(q, kappa, q_max)
    direct = []
    for i in range(N):
        vals = [kappa[i, a] * q[i, a] + (1 - kappa[i, a]) * q_max[i, a] for a in range(A)]
        direct.append(vals.index(max(vals)))  # the first maximiser
    return agreement("Eq. 5.3", np.asarray(impl), np.array(direct), instances=N,
                     uses=[("doie_action", ["deep/dqn.py", "deep/targets.py"])])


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
            Ax = [[sum(M[r, c] * x[i, c] for c in range(k)) for r in range(k)] for i in range(nx)]
            Ay = [[sum(M[r, c] * y[j, c] for c in range(k)) for r in range(k)] for j in range(ny)]
            want = np.array([[np.sqrt(sum((Ax[i][r] - Ay[j][r]) ** 2 for r in range(k)))
                              for j in range(ny)] for i in range(nx)])  # fmt: skip
            impl.append(got.ravel())
            direct.append(want.ravel())
    return agreement("Eq. 5.7", np.concatenate(impl), np.concatenate(direct), instances=3 * n,
                     atol=1e-12, rtol=1e-12,
                     uses=[("distances", ["tabular/knownness.py"])])
