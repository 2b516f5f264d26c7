"""Chapter 2's numbered definitions: the Q-learning update (Eq. 2.1), the bootstrapped target
(Eq. 2.5), the semi-gradient step (Eq. 2.6) and the bonus-based target (Eq. 2.7).

Each entry has the status *definition*: its check evaluates the formula as printed
(``printed_eq_2_*``, written from the printed symbols, one transition at a time) on seeded
inputs and compares it with the function that implements it (``tabular.rules``), and reads the
modules said to use that function. Where the printed symbols leave something open (Eq. 2.1's
unindexed ``Q``, Eq. 2.6's ``(s, a)`` and missing step size) the statement says which reading
is taken and why.
"""

from __future__ import annotations

import numpy as np

from tabular import rules

from ..ledger import Evidence, Profile, Status, check, claim
from ._definitions import agreement, callers_missing

claim(
    "eq-2.1",
    "Sec. 2.1.4, Eq. 2.1",
    "Definition, Q-learning's update, as printed: Q_{k+1}(s_k, a_k) = (1 - alpha) Q_k(s_k, a_k) "
    "+ alpha (R(s_k, a_k) + gamma max_a' Q(s_{k+1}, a')). The printed max has an unindexed Q; "
    "we read it as Q_k, the only table that exists when step k is taken (Q_{k+1} is the one "
    "being defined, and Q* is unknown to the learner). Implemented by "
    "tabular.rules.q_learning_update (as Q + alpha (y - Q), the same value) with the target of "
    "tabular.rules.td_target; used by tabular.agents (the Q-learning agent). Code = printed "
    "formula under that reading.",
    Status.DEFINITION,
)

claim(
    "eq-2.5",
    "Sec. 2.3.1, Eq. 2.5",
    "Definition, the bootstrapped (DQN) target, as printed: y_t = r_t + gamma max_a' "
    "Q_theta(s_{t+1}, a'). Implemented by tabular.rules.td_target(r, v_next, gamma) with "
    "v_next = max_a' Q(s', a'); used by deep.targets (the 'plain' rule), tabular.agents, "
    "tabular.iteration and tabular.backups. Code = printed formula.",
    Status.DEFINITION,
)

claim(
    "eq-2.6",
    "Sec. 2.3.1, Eq. 2.6",
    "Definition, the semi-gradient step, as printed: theta <- theta + (y_t - Q_theta(s_t, a_t)) "
    "grad_theta Q_theta(s, a), the target y_t held fixed. Two readings, both forced by the "
    "symbols: the gradient's (s, a) is the transition's (s_t, a_t) (no other pair is in scope), "
    "and the step size is the printed 1 (a learning rate alpha multiplies the increment in "
    "practice). So read, it is gradient descent on (y_t - Q_theta(s_t, a_t))^2 / 2, and with a "
    "one-hot (tabular) Q_theta and step size alpha it is Q-learning's update, Eq. 2.1. "
    "Implemented by deep.dqn's training step, which computes the target without gradients "
    "(deep.targets, under torch.no_grad) and descends the squared or Huber TD error with Adam; "
    "the Huber (smooth L1, beta 1) loss has the same gradient for |y - Q| <= 1 and clips it to "
    "sign(y - Q) grad Q beyond.",
    Status.DEFINITION,
)

claim(
    "eq-2.7",
    "Sec. 2.3.5, Eq. 2.7",
    "Definition, the bonus-based exploration target, as printed: y_t = r_t + B(s_t, a_t) + "
    "gamma max_a' Q_theta(s_{t+1}, a'). Implemented by tabular.rules.bbe_target(r, v_next, "
    "bonus, gamma); used by deep.targets (the 'bbe' rule, bonus kappa B(s, a) of Sec. 6.2.2). "
    "Code = printed formula.",
    Status.DEFINITION,
)


def _transitions(profile: Profile, claim_id: str, n_actions: int = 4):
    rng = np.random.default_rng(profile.rng_seed(claim_id, "inputs"))
    N = profile.instances
    r = rng.uniform(-1, 2, N)
    q_next = rng.normal(0, 3, (N, n_actions))
    gamma = rng.uniform(0, 0.999, N)
    gamma[: N // 10] = 0.0  # terminal transitions: no bootstrap
    return rng, N, r, q_next, gamma


def _max_loop(q_next: np.ndarray) -> np.ndarray:
    """max_a' Q(s', a'), one row at a time."""
    return np.array([max(float(x) for x in row) for row in q_next])


def printed_eq_2_1(q_k: float, alpha: float, r: float, gamma: float, q_k_next) -> float:
    r"""Eq. 2.1 as printed, one transition:
    ``Q_{k+1}(s_k, a_k) = (1 - \alpha) Q_k(s_k, a_k) + \alpha (R(s_k, a_k)
    + \gamma \max_{a'} Q(s_{k+1}, a'))``, the unindexed ``Q`` read as ``Q_k``
    (``q_k_next`` is the row ``Q_k(s_{k+1}, .)``)."""
    return (1 - alpha) * q_k + alpha * (r + gamma * max(float(x) for x in q_k_next))


def printed_eq_2_5(r_t: float, gamma: float, q_next) -> float:
    r"""Eq. 2.5 as printed: ``y_t = r_t + \gamma \max_{a'} Q_\theta(s_{t+1}, a')``
    (``q_next`` is the row ``Q_theta(s_{t+1}, .)``)."""
    return r_t + gamma * max(float(x) for x in q_next)


def printed_eq_2_6(theta: np.ndarray, y_t: float, q_st_at: float, grad: np.ndarray) -> np.ndarray:
    r"""Eq. 2.6 as printed:
    ``\theta \leftarrow \theta + (y_t - Q_\theta(s_t, a_t)) \nabla_\theta Q_\theta(s, a)``,
    with the gradient taken at ``(s_t, a_t)`` and the printed step size 1."""
    return np.array([theta[j] + (y_t - q_st_at) * grad[j] for j in range(len(theta))])


def printed_eq_2_7(r_t: float, bonus: float, gamma: float, q_next) -> float:
    r"""Eq. 2.7 as printed: ``y_t = r_t + \mathcal B(s_t, a_t) + \gamma \max_{a'}
    Q_\theta(s_{t+1}, a')``."""
    return r_t + bonus + gamma * max(float(x) for x in q_next)


@check("eq-2.1")
def q_learning_update_is_eq_2_1(profile: Profile) -> Evidence:
    rng, N, r, q_next, gamma = _transitions(profile, "eq-2.1")
    q = rng.normal(0, 3, N)
    alpha = rng.uniform(0, 1, N)
    impl = rules.q_learning_update(q, rules.td_target(r, q_next.max(-1), gamma), alpha)
    direct = np.array([printed_eq_2_1(q[i], alpha[i], r[i], gamma[i], q_next[i])
                       for i in range(N)])
    return agreement(
        "Eq. 2.1", impl, direct, instances=N, atol=1e-12, rtol=1e-12,
        uses=[("q_learning_update", ["tabular/agents.py"]),
              ("td_target", ["tabular/agents.py"])],
    )  # fmt: skip


@check("eq-2.5")
def td_target_is_eq_2_5(profile: Profile) -> Evidence:
    _, N, r, q_next, gamma = _transitions(profile, "eq-2.5")
    impl = rules.td_target(r, q_next.max(-1), gamma)
    direct = np.array([printed_eq_2_5(r[i], gamma[i], q_next[i]) for i in range(N)])
    return agreement(
        "Eq. 2.5", impl, direct, instances=N,
        uses=[("td_target", ["deep/targets.py", "tabular/agents.py", "tabular/iteration.py",
                             "tabular/backups.py"])],
    )  # fmt: skip


def _huber(delta: np.ndarray) -> np.ndarray:
    """torch's SmoothL1Loss with beta = 1: delta^2 / 2 inside [-1, 1], |delta| - 1/2 outside."""
    a = np.abs(delta)
    return np.where(a <= 1.0, 0.5 * delta * delta, a - 0.5)


@check("eq-2.6")
def semi_gradient_step_is_eq_2_6(profile: Profile) -> Evidence:
    """Linear Q_theta(s, a) = theta . phi(s, a): the printed step against a step down the
    numerical gradient of the squared and Huber losses (y fixed), and the one-hot case against
    Eq. 2.1."""
    rng = np.random.default_rng(profile.rng_seed("eq-2.6", "inputs"))
    N, k, h = max(20, profile.instances // 4), 6, 1e-6
    worst_sq = worst_hub = 0.0
    for _ in range(N):
        theta, phi = rng.normal(0, 1, k), rng.normal(0, 1, k)
        y = float(theta @ phi + rng.normal(0, 2))
        printed = printed_eq_2_6(theta, y, float(theta @ phi), phi)  # grad of theta . phi
        grad_sq, grad_hub = np.empty(k), np.empty(k)
        for j in range(k):
            e = np.zeros(k)
            e[j] = h
            lo, hi = y - (theta - e) @ phi, y - (theta + e) @ phi
            grad_sq[j] = (0.5 * hi**2 - 0.5 * lo**2) / (2 * h)
            grad_hub[j] = (_huber(np.array(hi)) - _huber(np.array(lo))) / (2 * h)
        delta = y - theta @ phi
        hub_step = np.clip(delta, -1.0, 1.0) * phi  # Huber's descent direction
        worst_sq = max(worst_sq, float(np.max(np.abs((theta - grad_sq) - printed))))
        worst_hub = max(worst_hub, float(np.max(np.abs(-grad_hub - hub_step))))
    # one-hot features (a table): theta + alpha (y - Q) e_{sa} is Eq. 2.1 at (s, a)
    S, A = 5, 3
    q = rng.normal(0, 1, (S, A))
    s, a, s2 = int(rng.integers(S)), int(rng.integers(A)), int(rng.integers(S))
    r, gamma, alpha = float(rng.uniform()), 0.9, 0.3
    y = rules.td_target(r, q[s2].max(), gamma)
    one_hot = np.zeros((S, A))
    one_hot[s, a] = 1.0
    table = q + alpha * (y - q[s, a]) * one_hot
    expected = q.copy()
    expected[s, a] = rules.q_learning_update(q[s, a], y, alpha)
    table_err = float(np.max(np.abs(table - expected)))
    missing = callers_missing("backward", ["deep/dqn.py"]) + callers_missing(
        "no_grad", ["deep/targets.py"])
    passed = worst_sq < 1e-6 and worst_hub < 1e-6 and table_err < 1e-15 and not missing
    return Evidence(
        kind="property",
        passed=passed,
        summary=f"on {N} seeded linear Q_theta, code = printed formula (read with the gradient "
        f"at (s_t, a_t), step size 1): the descent step on (y - Q)^2/2 = the printed Eq. 2.6 "
        f"(max |difference| {worst_sq:.1e}), Huber's = clip(y - Q, -1, 1) grad Q "
        f"({worst_hub:.1e}); one-hot Q_theta with step alpha gives Eq. 2.1 "
        f"({table_err:.1e}); deep.dqn calls backward, deep.targets computes y under no_grad",
        instances=N + 1,
        details={"max_abs_difference_squared": worst_sq, "max_abs_difference_huber": worst_hub,
                 "one_hot_vs_eq_2_1": table_err, "not_called_by": missing},
    )  # fmt: skip


@check("eq-2.7")
def bbe_target_is_eq_2_7(profile: Profile) -> Evidence:
    rng, N, r, q_next, gamma = _transitions(profile, "eq-2.7")
    bonus = rng.exponential(1.0, N)
    impl = rules.bbe_target(r, q_next.max(-1), bonus, gamma)
    direct = np.array([printed_eq_2_7(r[i], bonus[i], gamma[i], q_next[i]) for i in range(N)])
    return agreement(
        "Eq. 2.7", impl, direct, instances=N, uses=[("bbe_target", ["deep/targets.py"])]
    )
