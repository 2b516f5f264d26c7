"""Sec. 4.1's setting: the policy-conditioned chain (Eq. 4.1), the premises of the simulation
lemma (Eq. 4.2-4.3, status *definition*, see :mod:`._definitions`) and the Bellman equation
(Eq. 4.5, an identity: status *holds*).

Each printed formula is its own function (``printed_eq_4_1`` ...), written with loops from the
printed symbols and evaluated against the code (``tabular.policy_chain``,
``simlemma.premises``, ``tabular.evaluate``)."""

from __future__ import annotations

import numpy as np

from simlemma import premises
from tabular import MDP, evaluate, policy_chain

from ..ledger import Evidence, Profile, Status, check, claim
from ._definitions import agreement

claim(
    "eq-4.1",
    "Sec. 4.1, Eq. 4.1",
    "Definition, the chain and reward vector of a policy: P^pi_{s,s'} = sum_a T(s'|s, a) "
    "pi(a|s) and R^pi_s = sum_a R(s, a) pi(a|s). Implemented by tabular.policy_chain (its "
    "helper _chain, an einsum); used by tabular.solvers (evaluate, value_gap, "
    "state_distributions and the finite-horizon solvers). Code = printed formula.",
    Status.DEFINITION,
)

claim(
    "eq-4.2",
    "Sec. 4.1, Eq. 4.2",
    "Definition, the transition premise: for all s and pi, ||P^pi_s - P_hat^pi_s||_1 <= eps_T "
    "(eps_T an L1 distance; total variation eps_T / 2). The smallest such eps_T is "
    "max_{s,a} ||T(s, a) - T_hat(s, a)||_1: P^pi_s - P_hat^pi_s is a convex combination over "
    "actions, so a deterministic policy attains the supremum. Implemented by "
    "simlemma.premises.transition_error (for one policy: max_s ||P^pi_s - P_hat^pi_s||_1); "
    "used by simlemma.compare and simlemma.witnesses. The printed premise is an inequality; the "
    "code returns the number it constrains, read as the smallest eps_T that satisfies it (code "
    "= printed formula under that reading).",
    Status.DEFINITION,
)

claim(
    "eq-4.3",
    "Sec. 4.1, Eq. 4.3",
    "Definition, the reward premise: for all pi, ||R^pi - R_hat^pi||_inf <= eps_R. The "
    "smallest such eps_R is max_{s,a} |R(s, a) - R_hat(s, a)| (attained by a deterministic "
    "policy). Implemented by simlemma.premises.reward_error (for one policy: "
    "max_s |R^pi_s - R_hat^pi_s|); used by simlemma.compare and simlemma.witnesses. Read, like "
    "Eq. 4.2, as the smallest eps_R that satisfies the printed premise.",
    Status.DEFINITION,
)

claim(
    "eq-4.5",
    "Sec. 4.1.1, Eq. 4.5",
    "The Bellman equation: V^pi = sum_t gamma^t (P^pi)^t R^pi satisfies V^pi = R^pi + gamma "
    "P^pi sum_t gamma^t (P^pi)^t R^pi = R^pi + gamma P^pi V^pi, for gamma < 1 and any policy "
    "(the series converges absolutely since P^pi is stochastic). tabular.evaluate computes "
    "V^pi by solving (I - gamma P^pi) V = R^pi; it equals the printed series and both printed "
    "right-hand sides (code = printed formula).",
    Status.HOLDS,
)


def _pair(rng: np.random.Generator):
    S, A = int(rng.integers(2, 7)), int(rng.integers(1, 4))
    P = rng.dirichlet(np.full(S, 0.5), (S, A))
    P_hat = rng.dirichlet(np.full(S, 0.5), (S, A))
    mix = rng.uniform()
    P_hat = mix * P + (1 - mix) * P_hat  # near and far pairs
    R, R_hat = rng.uniform(0, 1, (S, A)), rng.uniform(0, 1, (S, A))
    gamma = float(rng.uniform(0, 0.99))
    pi = rng.dirichlet(np.ones(A), S)
    if rng.uniform() < 0.3:
        pi = np.eye(A)[rng.integers(A, size=S)]
    return MDP(P, R, gamma), MDP(P_hat, R_hat, gamma), pi


def printed_eq_4_1(m: MDP, pi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r"""Eq. 4.1 as printed: ``P^\pi_{s,s'} = \sum_{a} T(s'|s, a) \pi(a|s)`` and
    ``R^\pi_s = \sum_a R(s, a) \pi(a|s)``, by loops."""
    S, A = m.R.shape
    P_pi, R_pi = np.zeros((S, S)), np.zeros(S)
    for s in range(S):
        for a in range(A):
            R_pi[s] += m.R[s, a] * pi[s, a]
            for t in range(S):
                P_pi[s, t] += m.P[s, a, t] * pi[s, a]
    return P_pi, R_pi


def _trials(profile: Profile) -> int:
    return max(20, profile.instances // 4)


@check("eq-4.1")
def policy_chain_is_eq_4_1(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-4.1", "inputs"))
    impl, direct = [], []
    n = _trials(profile)
    for _ in range(n):
        m, _, pi = _pair(rng)
        P_pi, R_pi = policy_chain(m, pi)
        L_P, L_R = printed_eq_4_1(m, pi)
        impl += [P_pi.ravel(), R_pi]
        direct += [L_P.ravel(), L_R]
    return agreement("Eq. 4.1", np.concatenate(impl), np.concatenate(direct), instances=n,
                     uses=[("_chain", ["tabular/solvers.py"])])  # fmt: skip


def printed_eq_4_2(P_pi: np.ndarray, P_hat_pi: np.ndarray) -> float:
    r"""The constant of Eq. 4.2 for one policy, as printed: the least ``\epsilon_T`` with
    ``\|P^\pi_s - \hat P^\pi_s\|_1 \le \epsilon_T`` for every ``s``, by loops."""
    S = len(P_pi)
    return max(sum(abs(P_pi[s, t] - P_hat_pi[s, t]) for t in range(S)) for s in range(S))


def printed_eq_4_3(R_pi: np.ndarray, R_hat_pi: np.ndarray) -> float:
    r"""The constant of Eq. 4.3 for one policy, as printed: the least ``\epsilon_R`` with
    ``\|R^\pi - \hat R^\pi\|_\infty \le \epsilon_R``, by loops."""
    return max(abs(R_pi[s] - R_hat_pi[s]) for s in range(len(R_pi)))


def _premise_check(profile: Profile, claim_id: str, which: str) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed(claim_id, "inputs"))
    fn = premises.transition_error if which == "T" else premises.reward_error
    n = _trials(profile)
    impl, direct = [], []
    above = 0  # sampled policies whose premise constant exceeds the all-policy one
    for _ in range(n):
        m, mh, pi = _pair(rng)
        S, A = m.R.shape

        def of_policy(p: np.ndarray, m: MDP = m, mh: MDP = mh) -> float:
            """The printed premise for one policy, by loops."""
            (P_pi, R_pi), (Q_pi, U_pi) = printed_eq_4_1(m, p), printed_eq_4_1(mh, p)
            return printed_eq_4_2(P_pi, Q_pi) if which == "T" else printed_eq_4_3(R_pi, U_pi)

        # the all-policy constant: the best deterministic policy, state by state
        if which == "T":
            per = np.abs(m.P - mh.P).sum(-1)
        else:
            per = np.abs(m.R - mh.R)
        best = np.eye(A)[per.argmax(-1)]
        impl += [fn(m, mh, pi), fn(m, mh)]
        direct += [of_policy(pi), of_policy(best)]
        for _ in range(3):
            above += of_policy(rng.dirichlet(np.ones(A), S)) > fn(m, mh) + 1e-12
    ev = agreement(f"Eq. 4.{2 if which == 'T' else 3}", np.array(impl), np.array(direct),
                   instances=n, atol=1e-12, rtol=1e-12,
                   uses=[(fn.__name__, ["simlemma/compare.py", "simlemma/witnesses.py"])],
                   details={"random_policies_above_sup": above})  # fmt: skip
    return Evidence(**{**ev.to_dict(), "passed": ev.passed and above == 0,
                       "summary": ev.summary + f"; for every policy and for the sup over "
                       f"policies (a deterministic one attains it; {above} of {3 * n} random "
                       "stochastic policies exceed it)"})  # fmt: skip


@check("eq-4.2")
def transition_error_is_eq_4_2(profile: Profile) -> Evidence:
    return _premise_check(profile, "eq-4.2", "T")


@check("eq-4.3")
def reward_error_is_eq_4_3(profile: Profile) -> Evidence:
    return _premise_check(profile, "eq-4.3", "R")


def printed_eq_4_5(P_pi: np.ndarray, R_pi: np.ndarray, gamma: float, V: np.ndarray, T: int):
    r"""Eq. 4.5 as printed, ``V^\pi = R^\pi + \gamma P^\pi \sum_{t=0}^{\infty} \gamma^t
    (P^\pi)^t R^\pi = R^\pi + \gamma P^\pi V^\pi``, the series cut after ``T`` terms.
    Returns ``(series, middle, right)``: the series, the middle and the right-hand side."""
    term, series = R_pi.copy(), np.zeros_like(R_pi)
    for _t in range(T):  # sum_{t < T} gamma^t (P^pi)^t R^pi
        series += term
        term = gamma * (P_pi @ term)
    return series, R_pi + gamma * P_pi @ series, R_pi + gamma * P_pi @ V


@check("eq-4.5")
def bellman_equation_and_series(profile: Profile) -> Evidence:
    """V from tabular.evaluate against the truncated series (tail below 1e-11 V_MAX) and the
    Bellman residual; and the middle form R + gamma P (series) against the series."""
    rng = np.random.default_rng(profile.rng_seed("eq-4.5", "inputs"))
    n = _trials(profile)
    worst_series = worst_residual = worst_middle = 0.0
    for _ in range(n):
        m, _, pi = _pair(rng)
        P_pi, R_pi = printed_eq_4_1(m, pi)
        v_max = 1.0 / (1.0 - m.gamma)
        T = int(np.ceil(np.log(1e-11) / np.log(m.gamma))) + 1 if m.gamma > 0 else 1
        V = evaluate(m, pi)
        series, middle, right = printed_eq_4_5(P_pi, R_pi, m.gamma, V, T)
        worst_series = max(worst_series, float(np.max(np.abs(V - series))) / v_max)
        worst_residual = max(worst_residual, float(np.max(np.abs(right - V))) / v_max)
        worst_middle = max(worst_middle, float(np.max(np.abs(middle - series))) / v_max)
    passed = worst_series < 1e-9 and worst_residual < 1e-12 and worst_middle < 1e-9
    return Evidence(
        kind="property",
        passed=passed,
        summary=f"on {n} seeded MDPs and policies, code = printed formula (tabular.evaluate "
        f"against the printed Eq. 4.5): "
        f"|V - series| / V_MAX <= {worst_series:.1e}, "
        f"Bellman residual / V_MAX <= {worst_residual:.1e}, |R + gamma P series - series| / "
        f"V_MAX <= {worst_middle:.1e}",
        instances=n,
        details={"series": worst_series, "residual": worst_residual, "middle": worst_middle},
    )
