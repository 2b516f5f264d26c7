"""Tests for :mod:`tabular.solvers`: golden values, cross-method agreement, "reduces to" checks,
and the errors raised for bad solver arguments.

Hypothesis settings come from the profile loaded in ``tests/conftest.py``; the strategies here
are bounded and finite. Tolerances are scaled to the size of the values involved,
``(1 + max|R|) / (1 - gamma)``, times a few float64 epsilons per state.
"""

from __future__ import annotations

import dataclasses
import itertools
from fractions import Fraction

import numpy as np
import pytest
from _exact import atol as _atol
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import tabular as tb
from tabular import MDP, FiniteHorizonMDP, OptionModel

# ------------------------------------------------------------------------------------------
# Strategies
# ------------------------------------------------------------------------------------------

unit = st.floats(0.0, 1.0, allow_nan=False, allow_infinity=False, allow_subnormal=False)
signed_unit = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False, allow_subnormal=False)
gammas = st.floats(0.0, 0.95, allow_nan=False, allow_infinity=False, allow_subnormal=False)


def _normalize(w: np.ndarray) -> np.ndarray:
    """Rows of ``w`` (last axis) scaled to sum to 1; all-zero rows become uniform."""
    sums = w.sum(axis=-1, keepdims=True)
    uniform = np.full_like(w, 1.0 / w.shape[-1])
    return np.where(sums > 0, w / np.where(sums > 0, sums, 1.0), uniform)


@st.composite
def sizes(draw, max_states=6, max_actions=4):
    return draw(st.integers(1, max_states)), draw(st.integers(1, max_actions))


@st.composite
def transitions(draw, S, A):
    return _normalize(draw(arrays(np.float64, (S, A, S), elements=unit)))


@st.composite
def mdps(draw, max_states=6, max_actions=4):
    S, A = draw(sizes(max_states, max_actions))
    R = draw(arrays(np.float64, (S, A), elements=signed_unit))
    return MDP(draw(transitions(S, A)), R, draw(gammas))


@st.composite
def mdp_pairs(draw, max_states=6, max_actions=4):
    m = draw(mdps(max_states, max_actions))
    S, A = m.n_states, m.n_actions
    R_hat = draw(arrays(np.float64, (S, A), elements=signed_unit))
    return m, MDP(draw(transitions(S, A)), R_hat, m.gamma)


@st.composite
def stochastic_policies(draw, S, A):
    return _normalize(draw(arrays(np.float64, (S, A), elements=unit)))


@st.composite
def mdps_with_policy(draw, max_states=6, max_actions=4):
    m = draw(mdps(max_states, max_actions))
    return m, draw(stochastic_policies(m.n_states, m.n_actions))


@st.composite
def finite_horizon_mdps(draw, max_states=4, max_actions=3, max_horizon=6):
    S, A = draw(sizes(max_states, max_actions))
    R = draw(arrays(np.float64, (S, A), elements=signed_unit))
    return FiniteHorizonMDP(draw(transitions(S, A)), R, draw(st.integers(1, max_horizon)))


@st.composite
def option_models(draw, max_states=5, max_options=3):
    """Multi-time models: normalized rows scaled by ``gamma * c`` with ``c`` in [0, 1]."""
    S, n_opt = draw(sizes(max_states, max_options))
    gamma = draw(gammas)
    scale = draw(arrays(np.float64, (S, n_opt), elements=unit))
    P = draw(transitions(S, n_opt)) * (gamma * scale)[..., None]
    R = draw(arrays(np.float64, (S, n_opt), elements=signed_unit))
    return OptionModel(P, R, gamma)


def _all_deterministic_values(P, R, discount) -> np.ndarray:
    """Reference: values of every deterministic stationary policy by one batched solve.

    Returns ``(A**S, S)``; independent of :mod:`tabular.solvers` (plain ``numpy.linalg``).
    """
    S, A, _ = P.shape
    pols = np.array(list(itertools.product(range(A), repeat=S)))  # (N, S)
    rows = np.arange(S)
    P_pi = P[rows, pols]  # (N, S, S)
    R_pi = R[rows, pols]  # (N, S)
    return np.linalg.solve(np.eye(S) - discount * P_pi, R_pi[..., None])[..., 0]


# ------------------------------------------------------------------------------------------
# Golden values
# ------------------------------------------------------------------------------------------


def test_golden_two_state_chain():
    r"""A 2-state, 1-action chain whose value is solved on paper.

    State 0 earns 1 and moves to 0 or 1 with probability 1/2 each; state 1 earns 2 and is
    absorbing; ``gamma = 0.9``. Then :math:`V_1 = 2 / (1 - 0.9) = 20` and
    :math:`V_0 = 1 + 0.9 (V_0 / 2 + 20 / 2)`, i.e. :math:`0.55 V_0 = 10`,
    :math:`V_0 = 200 / 11`. With a single action, :math:`Q = V` and :math:`V^* = V`.
    """
    m = MDP(P=[[[0.5, 0.5]], [[0.0, 1.0]]], R=[[1.0], [2.0]], gamma=0.9)
    expected = np.array([200.0 / 11.0, 20.0])
    np.testing.assert_allclose(tb.evaluate(m, [0, 0]), expected, rtol=1e-14)
    np.testing.assert_allclose(tb.evaluate_q(m, [0, 0])[:, 0], expected, rtol=1e-14)
    np.testing.assert_allclose(tb.value_iteration(m).v, expected, rtol=1e-11)
    np.testing.assert_allclose(tb.policy_iteration(m).v, expected, rtol=1e-14)
    P_pi, R_pi = tb.policy_chain(m, [0, 0])
    np.testing.assert_array_equal(P_pi, [[0.5, 0.5], [0.0, 1.0]])
    np.testing.assert_array_equal(R_pi, [1.0, 2.0])


def test_golden_two_action_choice():
    r"""Optimal control on paper: state 0 can ``stay`` (reward 0.5, self-loop) or ``go``
    (reward 0, to absorbing state 1 that earns 1 forever); ``gamma = 0.5``.

    ``stay`` forever is worth :math:`0.5 / (1 - 0.5) = 1`; ``go`` is worth
    :math:`0 + 0.5 \cdot 1 / (1 - 0.5) = 1`: a tie, so the greedy choice is action 0 (lowest
    index). ``V* = (1, 2)``.
    """
    P = [[[1.0, 0.0], [0.0, 1.0]], [[0.0, 1.0], [0.0, 1.0]]]
    R = [[0.5, 0.0], [1.0, 1.0]]
    m = MDP(P, R, 0.5)
    for res in (tb.value_iteration(m), tb.policy_iteration(m)):
        np.testing.assert_allclose(res.v, [1.0, 2.0], rtol=1e-10)
        np.testing.assert_array_equal(res.policy, [0, 0])


@pytest.mark.parametrize("eps_t", [1e-12, 1e-8, 1e-3, 0.5, 2.0])
@pytest.mark.parametrize("eps_r", [0.0, 1e-13, 1e-6, 0.3])
@pytest.mark.parametrize("gamma", [0.0, 0.5, 0.99])
def test_value_gap_of_tightness_witness_to_1e12(eps_t, eps_r, gamma):
    r"""The thesis Sec. 4.1.4 witness, where the gap is known in closed form.

    ``M``: two self-looping states with rewards (1, 0). ``M_hat``: reward ``1 - eps_r`` in
    state 0, which leaks to state 1 with probability ``eps_t / 2``. With ``p`` the stored
    self-loop probability of ``M_hat`` and ``r`` its stored reward,
    :math:`V_0 - \hat V_0 = 1/(1-\gamma) - r / (1 - \gamma p)
    = [(1 - r)(1 - \gamma) + \gamma (1 - p)] / [(1 - \gamma)(1 - \gamma p)]`,
    where every difference on the right is exact in float64; ``value_gap`` must match it to
    relative accuracy 1e-12 even when the gap is 1e-12 of the values.
    """
    m = MDP(P=[[[1.0, 0.0]], [[0.0, 1.0]]], R=[[1.0], [0.0]], gamma=gamma)
    p = 1.0 - eps_t / 2
    m_hat = MDP(P=[[[p, 1.0 - p]], [[0.0, 1.0]]], R=[[1.0 - eps_r], [0.0]], gamma=gamma)
    r = m_hat.R[0, 0]
    p = m_hat.P[0, 0, 0]
    expected = ((1 - r) * (1 - gamma) + gamma * (1 - p)) / ((1 - gamma) * (1 - gamma * p))
    gap = tb.value_gap(m, m_hat, [0, 0])
    np.testing.assert_allclose(gap[0], expected, rtol=1e-12, atol=0)
    assert gap[1] == 0.0
    # The bound of thesis Eq. 4.11 is attained, up to the rounding of the stored ``p`` (at
    # most eps, amplified by d gap / d p <= 1 / (1 - gamma)^2) and the cancellation in the
    # closed form itself.
    bound = 1 / (1 - gamma) - (1 - eps_r) / (1 - gamma * (1 - eps_t / 2))
    eps = np.finfo(np.float64).eps
    np.testing.assert_allclose(gap[0], bound, rtol=1e-12, atol=4 * eps / (1 - gamma) ** 2)


def _fraction_solve(M: list[list[Fraction]], b: list[Fraction]) -> list[Fraction]:
    """Exact Gaussian elimination (test reference only)."""
    n = len(b)
    A = [row[:] + [bi] for row, bi in zip(M, b, strict=True)]
    for c in range(n):
        piv = next(r for r in range(c, n) if A[r][c] != 0)
        A[c], A[piv] = A[piv], A[c]
        for r in range(n):
            if r != c and A[r][c] != 0:
                f = A[r][c] / A[c][c]
                A[r] = [x - f * y for x, y in zip(A[r], A[c], strict=True)]
    return [A[i][n] / A[i][i] for i in range(n)]


def _exact_value(m: MDP, policy: np.ndarray) -> list[Fraction]:
    """V^pi of the *stored* float model in exact rational arithmetic."""
    S = m.n_states
    g = Fraction(m.gamma)
    M = [
        [Fraction(int(i == j)) - g * Fraction(m.P[i, policy[i], j]) for j in range(S)]
        for i in range(S)
    ]
    return _fraction_solve(M, [Fraction(m.R[i, policy[i]]) for i in range(S)])


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("delta", [1e-13, 1e-9, 1e-4])
def test_value_gap_small_gaps_match_exact_rational_reference(seed, delta):
    """``value_gap`` keeps 1e-12 relative accuracy on gaps many orders below the values.

    ``M_hat`` lowers rewards by ``delta * u`` (``u >= 0``) and moves ``delta`` of every row's
    mass to the lowest-value state ``z``, so every term of the gap is non-negative (no
    cancellation in the exact answer). The reference solves both stored models exactly with
    fractions.
    """
    rng = np.random.default_rng(seed)
    S, A, gamma = 4, 2, 0.97
    P = rng.dirichlet(np.ones(S), size=(S, A))
    R = rng.uniform(0, 1, size=(S, A))
    m = MDP(P, R, gamma)
    policy = rng.integers(0, A, size=S)
    z = int(np.argmin(tb.evaluate(m, policy)))
    P_hat = (1 - delta) * P
    P_hat[..., z] += delta
    m_hat = MDP(P_hat, R - delta * rng.uniform(0, 1, size=(S, A)), gamma)
    pairs = zip(_exact_value(m, policy), _exact_value(m_hat, policy), strict=True)
    exact = np.array([float(a - b) for a, b in pairs])
    assert np.all(exact >= 0)
    np.testing.assert_allclose(tb.value_gap(m, m_hat, policy), exact, rtol=1e-12, atol=0)


def test_golden_finite_horizon():
    r"""H = 3: a rewarding state and a dead end, solved on paper.

    States: 0 and 1 (dead: reward 0, absorbing). In state 0, action 0 earns 1 and stays;
    action 1 earns 2 and moves to state 1. With ``k`` steps to go,
    :math:`V(0) = \max(1 + V'(0), 2)` where :math:`V'` has ``k - 1`` steps to go, so
    ``h = 2``: max(1, 2) = 2 (action 1); ``h = 1``: max(1 + 2, 2) = 3 (action 0);
    ``h = 0``: max(1 + 3, 2) = 4 (action 0). Hence :math:`V(0) = (4, 3, 2, 0)` for
    ``h = 0..3``. In state 1 both actions tie at every step, broken to action 0.
    """
    P = [[[1.0, 0.0], [0.0, 1.0]], [[0.0, 1.0], [0.0, 1.0]]]
    R = [[1.0, 2.0], [0.0, 0.0]]
    res = tb.backward_induction(FiniteHorizonMDP(P, R, 3))
    np.testing.assert_array_equal(res.v[:, 0], [4.0, 3.0, 2.0, 0.0])
    np.testing.assert_array_equal(res.v[:, 1], 0.0)
    np.testing.assert_array_equal(res.policy, [[0, 0], [0, 0], [1, 0]])


# ------------------------------------------------------------------------------------------
# Discounted evaluation and planning
# ------------------------------------------------------------------------------------------


@given(mdps())
def test_value_iteration_policy_iteration_and_linear_solve_agree(m):
    vi = tb.value_iteration(m)
    pi = tb.policy_iteration(m)
    atol = _atol(m)
    assert vi.converged and pi.converged
    assert vi.error_bound <= 1e-10
    # Policy iteration's value is the exact value of its policy.
    np.testing.assert_allclose(pi.v, tb.evaluate(m, pi.policy), rtol=0, atol=atol)
    # Both are within their certified bounds of V*, hence of each other.
    assert np.max(np.abs(vi.v - pi.v)) <= vi.error_bound + pi.error_bound + atol
    # The greedy policy of v_k loses at most (2 gamma ||v_k - V*|| + band) / (1 - gamma), where
    # band is greedy_policy's tie band (1e-12 relative).
    loss = pi.v - tb.evaluate(m, vi.policy)
    band = tb.solvers.TIE_RTOL * np.max(np.abs(vi.q))
    assert np.max(loss) <= (2 * m.gamma * vi.error_bound + band) / (1 - m.gamma) + atol
    # Reported residuals are the Bellman optimality residuals of the returned v.
    for res in (vi, pi):
        tv = tb.bellman_optimality_backup(m, res.v)
        np.testing.assert_allclose(res.residual, np.max(np.abs(tv - res.v)), rtol=0, atol=atol)
        np.testing.assert_allclose(res.q, tb.q_from_v(m, res.v), rtol=0, atol=0)


@given(mdps(max_states=4, max_actions=3))
def test_policy_iteration_equals_best_of_all_deterministic_policies(m):
    values = _all_deterministic_values(m.P, m.R, m.gamma)
    best = values.max(axis=0)
    pi = tb.policy_iteration(m)
    # Policy iteration stops once no action gains more than its documented threshold, so it
    # may stop at a policy within that threshold of optimal (a near-tie); its certified bound
    # covers the difference.
    assert np.max(np.abs(pi.v - best)) <= pi.error_bound + _atol(m)
    eps = np.finfo(np.float64).eps
    improve_rtol = max(tb.solvers.TIE_RTOL, 16 * eps * m.n_states / (1 - m.gamma))
    assert pi.residual <= improve_rtol * np.max(np.abs(pi.q)) + _atol(m)


@given(mdps_with_policy())
def test_policy_iteration_from_stochastic_policy0(m_pi):
    m, policy0 = m_pi
    ref = tb.policy_iteration(m)
    res = tb.policy_iteration(m, policy0=policy0)
    assert res.policy.dtype == np.int64 and res.policy.shape == (m.n_states,)
    # Both runs are certified against V*, so they agree up to the sum of their bounds.
    atol = _atol(m) + res.error_bound + ref.error_bound
    np.testing.assert_allclose(res.v, ref.v, rtol=0, atol=atol)


@given(mdps())
def test_one_hot_matrix_policy_equals_integer_policy(m):
    policy = np.arange(m.n_states) % m.n_actions
    one_hot = np.eye(m.n_actions)[policy]
    np.testing.assert_array_equal(tb.evaluate(m, one_hot), tb.evaluate(m, policy))
    np.testing.assert_array_equal(tb.evaluate_q(m, one_hot), tb.evaluate_q(m, policy))
    for a, b in zip(tb.policy_chain(m, one_hot), tb.policy_chain(m, policy), strict=True):
        np.testing.assert_array_equal(a, b)


@given(mdps_with_policy())
def test_value_is_policy_average_of_q(m_pi):
    m, policy = m_pi
    v = tb.evaluate(m, policy)
    q = tb.evaluate_q(m, policy)
    np.testing.assert_allclose((policy * q).sum(axis=-1), v, rtol=0, atol=_atol(m))
    # Q^pi is the lookahead of V^pi, and V^pi is the fixed point of the policy's Bellman eq.
    np.testing.assert_allclose(q, tb.q_from_v(m, v), rtol=0, atol=0)
    P_pi, R_pi = tb.policy_chain(m, policy)
    np.testing.assert_allclose(R_pi + m.gamma * P_pi @ v, v, rtol=0, atol=_atol(m))
    np.testing.assert_allclose(P_pi.sum(axis=-1), 1.0, rtol=0, atol=1e-12)


@given(mdps(), st.integers(0, 3))
def test_q_from_v_and_backup_broadcast_over_batch_axes(m, batch):
    rng = np.random.default_rng(batch)
    v = rng.normal(size=(batch, 2, m.n_states))
    q = tb.q_from_v(m, v)
    assert q.shape == (batch, 2, m.n_states, m.n_actions)
    ref = m.R + m.gamma * np.einsum("sat,bct->bcsa", m.P, v)
    np.testing.assert_allclose(q, ref, rtol=1e-13, atol=1e-13)
    np.testing.assert_array_equal(tb.bellman_optimality_backup(m, v), q.max(axis=-1))
    assert tb.greedy_policy(q).shape == (batch, 2, m.n_states)


@given(mdps(), st.integers(0, 2**32 - 1))
def test_value_is_discounted_sum_of_state_distributions(m, seed):
    """``V^pi_s = sum_t gamma^t <(P^pi)^t_s, R^pi>`` (thesis Sec. 4.1), truncated."""
    rng = np.random.default_rng(seed)
    policy = rng.integers(0, m.n_actions, size=m.n_states)
    start = int(rng.integers(0, m.n_states))
    steps = 800  # 0.95 ** 800 < 1e-17
    d = tb.state_distributions(m, policy, start, steps)
    assert d.shape == (steps + 1, m.n_states)
    np.testing.assert_allclose(d.sum(axis=-1), 1.0, rtol=0, atol=1e-12)
    _, R_pi = tb.policy_chain(m, policy)
    total = (m.gamma ** np.arange(steps + 1)) @ (d @ R_pi)
    np.testing.assert_allclose(total, tb.evaluate(m, policy)[start], rtol=0, atol=_atol(m))


def test_state_distributions_match_matrix_powers_and_accept_a_distribution():
    rng = np.random.default_rng(0)
    S, A = 5, 3
    m = MDP(rng.dirichlet(np.ones(S), size=(S, A)), rng.uniform(size=(S, A)), 0.9)
    policy = rng.dirichlet(np.ones(A), size=S)
    P_pi, _ = tb.policy_chain(m, policy)
    d = tb.state_distributions(m, policy, 2, 6)
    for t in range(7):
        np.testing.assert_allclose(d[t], np.linalg.matrix_power(P_pi, t)[2], atol=1e-15)
    # A start distribution gives the mu-mixture of the per-state rows (linearity).
    mu = rng.dirichlet(np.ones(S))
    per_state = np.stack([tb.state_distributions(m, policy, s, 6) for s in range(S)])
    mixture = np.einsum("s,stk->tk", mu, per_state)
    np.testing.assert_allclose(tb.state_distributions(m, policy, mu, 6), mixture, atol=1e-15)
    np.testing.assert_array_equal(tb.state_distributions(m, policy, 4, 0), np.eye(S)[[4]])


@given(mdp_pairs())
def test_value_gap_equals_difference_of_evaluations(pair):
    m, m_hat = pair
    for policy in (
        np.zeros(m.n_states, dtype=int),
        np.full((m.n_states, m.n_actions), 1.0 / m.n_actions),
    ):
        direct = tb.evaluate(m, policy) - tb.evaluate(m_hat, policy)
        atol = _atol(m) + _atol(m_hat)
        np.testing.assert_allclose(tb.value_gap(m, m_hat, policy), direct, rtol=0, atol=atol)


@given(mdps())
def test_value_gap_of_identical_models_is_exactly_zero(m):
    policy = np.zeros(m.n_states, dtype=int)
    np.testing.assert_array_equal(tb.value_gap(m, m, policy), 0.0)


def test_greedy_policy_breaks_ties_to_lowest_index():
    q = np.array(
        [
            [1.0, 1.0, 0.0],  # exact tie -> 0
            [0.0, 1.0 + 1e-14, 1.0],  # within 1e-12 relative -> 1
            [0.0, 1.0, 1.0 + 1e-9],  # a real difference -> 2
            [-5.0, -5.0, -5.0],  # all tied -> 0
            [0.0, 0.0, 0.0],
        ]
    )
    np.testing.assert_array_equal(tb.greedy_policy(q), [0, 1, 2, 0, 0])
    assert tb.greedy_policy(q).dtype == np.int64
    np.testing.assert_array_equal(
        tb.greedy_policy(np.stack([q, -q])), [[0, 1, 2, 0, 0], [2, 0, 0, 0, 0]]
    )
    # Scale invariance of the tie band.
    np.testing.assert_array_equal(tb.greedy_policy(1e8 * q), [0, 1, 2, 0, 0])


def test_value_iteration_from_the_fixed_point_stops_after_one_backup():
    rng = np.random.default_rng(1)
    S, A = 4, 3
    m = MDP(rng.dirichlet(np.ones(S), size=(S, A)), rng.uniform(size=(S, A)), 0.9)
    v_star = tb.policy_iteration(m).v
    res = tb.value_iteration(m, v0=v_star)
    assert res.iterations == 1
    np.testing.assert_allclose(res.v, v_star, rtol=0, atol=1e-12)


def test_value_iteration_with_gamma_zero_is_one_greedy_step():
    m = MDP(P=[[[1.0], [1.0]]], R=[[0.3, 0.7]], gamma=0.0)
    res = tb.value_iteration(m)
    assert res.iterations == 1 and res.error_bound == 0.0
    np.testing.assert_array_equal(res.v, [0.7])
    np.testing.assert_array_equal(res.policy, [1])


def test_value_iteration_raises_when_max_iter_is_reached():
    m = MDP(P=[[[1.0]]], R=[[1.0]], gamma=0.9)
    with pytest.raises(
        RuntimeError, match=r"max_iter = 1 iterations .* bound is 9, above tol = 1e-10"
    ):
        tb.value_iteration(m, max_iter=1)
    with pytest.raises(RuntimeError, match=r"max_iter = 5"):
        tb.value_iteration(m, max_iter=5, tol=1e-3)


def test_policy_iteration_raises_when_max_iter_is_reached():
    # Greedy-in-R starts with action 0 (reward 0.5 then absorbing 0); action 1 is better.
    P = [[[0.0, 1.0], [1.0, 0.0]], [[0.0, 1.0], [0.0, 1.0]]]
    R = [[0.5, 0.4], [0.0, 0.0]]
    m = MDP(P, R, 0.9)
    assert tb.policy_iteration(m).iterations == 2
    with pytest.raises(RuntimeError, match=r"policy_iteration .* max_iter = 1 evaluations"):
        tb.policy_iteration(m, max_iter=1)


def test_results_are_frozen_and_read_only():
    m = MDP(P=[[[1.0]]], R=[[1.0]], gamma=0.5)
    res = tb.value_iteration(m)
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.v = np.zeros(1)  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        res.v[0] = 0.0
    fres = tb.backward_induction(FiniteHorizonMDP([[[1.0]]], [[1.0]], 2))
    with pytest.raises(ValueError, match="read-only"):
        fres.policy[0, 0] = 1


# ------------------------------------------------------------------------------------------
# Finite horizon (appendix B.2)
# ------------------------------------------------------------------------------------------


@given(finite_horizon_mdps(), st.integers(0, 2**32 - 1))
def test_finite_horizon_evaluate_equals_brute_force_sum(fh, seed):
    r"""``V_h = sum_{t=h}^{H-1} (prod_{h<=i<t} P^{pi_i}) R^{pi_t}`` for a time-varying policy."""
    rng = np.random.default_rng(seed)
    H, S, A = fh.horizon, fh.n_states, fh.n_actions
    pis = rng.dirichlet(np.ones(A), size=(H, S))
    v = tb.finite_horizon_evaluate(fh, pis)
    assert v.shape == (H + 1, S)
    P_pi = np.einsum("hsa,sat->hst", pis, fh.P)
    R_pi = np.einsum("hsa,sa->hs", pis, fh.R)
    for h in range(H + 1):
        total, reach = np.zeros(S), np.eye(S)
        for t in range(h, H):
            total += reach @ R_pi[t]
            reach = reach @ P_pi[t]
        np.testing.assert_allclose(v[h], total, rtol=0, atol=1e-12 * H)


@given(finite_horizon_mdps(max_states=2, max_actions=3, max_horizon=3))
def test_backward_induction_equals_max_over_all_deterministic_policies(fh):
    H, S, A = fh.horizon, fh.n_states, fh.n_actions
    stationary = list(itertools.product(range(A), repeat=S))
    values = np.stack(
        [
            tb.finite_horizon_evaluate(fh, np.array(pol, dtype=np.int64))
            for pol in itertools.product(stationary, repeat=H)
        ]
    )
    res = tb.backward_induction(fh)
    np.testing.assert_allclose(res.v, values.max(axis=0), rtol=0, atol=1e-12 * H)
    # The returned policy attains the optimum, and q is consistent with v.
    np.testing.assert_allclose(
        tb.finite_horizon_evaluate(fh, res.policy), res.v, rtol=0, atol=1e-12 * H
    )
    np.testing.assert_allclose(res.q.max(axis=-1), res.v[:-1], rtol=0, atol=0)


@given(finite_horizon_mdps(), st.integers(0, 2**32 - 1))
def test_finite_horizon_value_gap_equals_difference(fh, seed):
    rng = np.random.default_rng(seed)
    S, A = fh.n_states, fh.n_actions
    fh_hat = FiniteHorizonMDP(
        rng.dirichlet(np.ones(S), size=(S, A)), rng.uniform(-1, 1, size=(S, A)), fh.horizon
    )
    policy = rng.integers(0, A, size=(fh.horizon, S))
    direct = tb.finite_horizon_evaluate(fh, policy) - tb.finite_horizon_evaluate(fh_hat, policy)
    np.testing.assert_allclose(
        tb.finite_horizon_value_gap(fh, fh_hat, policy), direct, rtol=0, atol=1e-12 * fh.horizon
    )
    np.testing.assert_array_equal(tb.finite_horizon_value_gap(fh, fh, policy), 0.0)


def test_finite_horizon_value_gap_of_tightness_witness():
    r"""Appendix B.2 witness: the stay-state of the Sec. 4.1.4 pair, undiscounted.

    With stored self-loop ``p`` and reward ``r = 1 - eps_r`` of ``M_hat`` and ``V_hat(1) = 0``,
    :math:`\hat V_0 = r \sum_{t<H} p^t`, so :math:`V_0 - \hat V_0 = \sum_{t<H} (1 - r p^t)`,
    which equals the bound :math:`H - (1-\epsilon_R)\frac{2}{\epsilon_T}(1-(1-\epsilon_T/2)^H)`.
    """
    eps_t, eps_r, H = 1e-9, 1e-10, 50
    fh = FiniteHorizonMDP([[[1.0, 0.0]], [[0.0, 1.0]]], [[1.0], [0.0]], H)
    p = 1 - eps_t / 2
    fh_hat = FiniteHorizonMDP([[[p, 1 - p]], [[0.0, 1.0]]], [[1.0 - eps_r], [0.0]], H)
    p, r = Fraction(fh_hat.P[0, 0, 0]), Fraction(fh_hat.R[0, 0])
    exact = float(sum(1 - r * p**t for t in range(H)))
    gap = tb.finite_horizon_value_gap(fh, fh_hat, [0, 0])
    np.testing.assert_allclose(gap[0, 0], exact, rtol=1e-12)
    # 1 - (1 - eps_t / 2)^H evaluated without cancellation; the stored p carries a relative
    # error of eps / (1 - p) ~ 2e-7 in 1 - p, hence the rtol.
    one_minus_pow = -np.expm1(H * np.log1p(-eps_t / 2))
    bound = H - (1 - eps_r) * (2 / eps_t) * one_minus_pow
    np.testing.assert_allclose(gap[0, 0], bound, rtol=1e-5)


# ------------------------------------------------------------------------------------------
# Multi-time option models (appendix B.3)
# ------------------------------------------------------------------------------------------


def _as_option_model(m: MDP) -> OptionModel:
    """One-step options: ``P^o = gamma P`` and ``R^o = R``."""
    return OptionModel(m.gamma * m.P, m.R, m.gamma)


@given(mdps_with_policy())
def test_option_model_of_one_step_actions_reduces_to_the_mdp(m_pi):
    m, policy = m_pi
    om = _as_option_model(m)
    atol = _atol(m)
    np.testing.assert_allclose(tb.option_evaluate(om, policy), tb.evaluate(m, policy), atol=atol)
    P_o, R_o = tb.option_chain(om, policy)
    P_pi, R_pi = tb.policy_chain(m, policy)
    np.testing.assert_allclose(P_o, m.gamma * P_pi, rtol=1e-15, atol=1e-300)
    np.testing.assert_array_equal(R_o, R_pi)
    vi_o = tb.option_value_iteration(om)
    vi = tb.value_iteration(m)
    assert np.max(np.abs(vi_o.v - vi.v)) <= vi_o.error_bound + vi.error_bound + atol


@given(mdp_pairs())
def test_option_value_gap_reduces_to_value_gap(pair):
    m, m_hat = pair
    policy = np.arange(m.n_states) % m.n_actions
    np.testing.assert_allclose(
        tb.option_value_gap(_as_option_model(m), _as_option_model(m_hat), policy),
        tb.value_gap(m, m_hat, policy),
        rtol=0,
        atol=_atol(m) + _atol(m_hat),
    )


@given(option_models(max_states=3, max_options=3))
def test_option_value_iteration_is_certified_and_its_policy_is_near_optimal(om):
    res = tb.option_value_iteration(om)
    atol = _atol(om)
    values = _all_deterministic_values(om.P, om.R, 1.0)
    v_star = values.max(axis=0)
    assert np.max(np.abs(res.v - v_star)) <= res.error_bound + atol
    # Greedy loss (2 beta ||v - V*|| + band) / (1 - beta), band = the 1e-12 relative tie band.
    beta = float(om.P.sum(axis=-1).max())
    band = tb.solvers.TIE_RTOL * np.max(np.abs(res.q))
    v_greedy = tb.option_evaluate(om, res.policy)
    loss_bound = (2 * beta * res.error_bound + band) / (1 - beta)
    assert np.max(v_star - v_greedy) <= loss_bound + atol
    np.testing.assert_allclose(v_greedy, res.v, rtol=0, atol=res.error_bound + loss_bound + atol)


@given(option_models(), st.integers(0, 2**32 - 1))
def test_option_value_gap_equals_difference(om, seed):
    rng = np.random.default_rng(seed)
    S, n_opt = om.n_states, om.n_options
    P_hat = rng.dirichlet(np.ones(S), size=(S, n_opt)) * om.gamma * rng.uniform(size=(S, n_opt, 1))
    om_hat = OptionModel(P_hat, rng.uniform(-1, 1, size=(S, n_opt)), om.gamma)
    policy = rng.dirichlet(np.ones(n_opt), size=S)
    direct = tb.option_evaluate(om, policy) - tb.option_evaluate(om_hat, policy)
    np.testing.assert_allclose(
        tb.option_value_gap(om, om_hat, policy), direct, rtol=0, atol=2 * _atol(om)
    )
    P_pi, R_pi = tb.option_chain(om, policy)
    assert np.all(P_pi.sum(axis=-1) <= om.gamma + 1e-12)
    np.testing.assert_allclose(
        tb.option_evaluate(om, policy),
        R_pi + P_pi @ tb.option_evaluate(om, policy),
        rtol=0,
        atol=2 * _atol(om),
    )


def test_option_value_iteration_raises_when_max_iter_is_reached():
    om = OptionModel([[[0.9]]], [[1.0]], 0.9)
    with pytest.raises(RuntimeError, match=r"option_value_iteration .* max_iter = 2"):
        tb.option_value_iteration(om, max_iter=2)


# ------------------------------------------------------------------------------------------
# Bad solver arguments: each raises the documented error, naming the argument
# ------------------------------------------------------------------------------------------

M2 = MDP(
    P=[[[0.5, 0.5], [1.0, 0.0]], [[0.0, 1.0], [0.2, 0.8]]], R=[[1.0, 0.0], [0.0, 2.0]], gamma=0.9
)
FH2 = FiniteHorizonMDP(M2.P, M2.R, 3)
OM2 = OptionModel(0.9 * M2.P, M2.R, 0.9)


@pytest.mark.parametrize(
    ("func", "args"),
    [
        (tb.policy_chain, ([0, 0],)),
        (tb.evaluate, ([0, 0],)),
        (tb.evaluate_q, ([0, 0],)),
        (tb.q_from_v, (np.zeros(2),)),
        (tb.bellman_optimality_backup, (np.zeros(2),)),
        (tb.value_iteration, ()),
        (tb.policy_iteration, ()),
        (tb.state_distributions, ([0, 0], 0, 3)),
    ],
)
@pytest.mark.parametrize("wrong", [FH2, OM2, M2.P, None])
def test_mdp_functions_reject_other_records(func, args, wrong):
    with pytest.raises(TypeError, match=r"mdp must be an instance of MDP, got "):
        func(wrong, *args)


@pytest.mark.parametrize(
    ("func", "name", "args"),
    [
        (tb.finite_horizon_evaluate, "fh", ([0, 0],)),
        (tb.backward_induction, "fh", ()),
        (tb.option_chain, "om", ([0, 0],)),
        (tb.option_evaluate, "om", ([0, 0],)),
        (tb.option_value_iteration, "om", ()),
    ],
)
def test_other_functions_reject_wrong_records(func, name, args):
    with pytest.raises(TypeError, match=rf"{name} must be an instance of \w+, got MDP"):
        func(M2, *args)


def test_value_gaps_reject_wrong_second_record():
    with pytest.raises(TypeError, match="mdp_hat must be an instance of MDP, got OptionModel"):
        tb.value_gap(M2, OM2, [0, 0])
    with pytest.raises(TypeError, match="fh_hat must be an instance of FiniteHorizonMDP"):
        tb.finite_horizon_value_gap(FH2, M2, [0, 0])
    with pytest.raises(TypeError, match="om_hat must be an instance of OptionModel, got MDP"):
        tb.option_value_gap(OM2, M2, [0, 0])


def test_value_gaps_reject_mismatched_models():
    m3 = MDP(np.full((3, 2, 3), 1 / 3), np.zeros((3, 2)), 0.9)
    with pytest.raises(ValueError, match=r"mdp\.P has shape \(2, 2, 2\) and mdp_hat\.P has shape"):
        tb.value_gap(M2, m3, [0, 0])
    with pytest.raises(ValueError, match=r"share gamma, but mdp\.gamma = 0\.9 and mdp_hat\.gamma"):
        tb.value_gap(M2, M2.replace(gamma=0.5), [0, 0])
    with pytest.raises(ValueError, match=r"share horizon, but fh\.horizon = 3 and fh_hat\.horizon"):
        tb.finite_horizon_value_gap(FH2, FiniteHorizonMDP(M2.P, M2.R, 4), [0, 0])
    with pytest.raises(ValueError, match=r"share gamma, but om\.gamma = 0\.9"):
        tb.option_value_gap(OM2, OptionModel(0.5 * M2.P, M2.R, 0.5), [0, 0])


@pytest.mark.parametrize(
    ("policy", "error", "match"),
    [
        ([0, 2], ValueError, r"policy\[1\] = 2 is not an action index in \[0, 1\]"),
        ([-1, 0], ValueError, r"policy\[0\] = -1 is not an action index"),
        ([[0.5, 0.4], [1.0, 0.0]], ValueError, r"row policy\[0\] sums to 0\.9, expected 1"),
        ([[1.5, -0.5], [1.0, 0.0]], ValueError, r"policy\[0, 1\] = -0\.5 is negative"),
        ([0, 0, 0], ValueError, r"policy must have shape \(S,\) = \(2,\)"),
        ([0.5, 1.0], TypeError, r"policy of shape \(S,\) must hold integer action indices"),
        ([[np.nan, 1.0], [1.0, 0.0]], ValueError, r"policy\[0, 0\] = nan is not finite"),
        ("01", TypeError, r"policy must be an array"),
    ],
)
@pytest.mark.parametrize(
    "call",
    [
        lambda p: tb.evaluate(M2, p),
        lambda p: tb.evaluate_q(M2, p),
        lambda p: tb.policy_chain(M2, p),
        lambda p: tb.value_gap(M2, M2, p),
        lambda p: tb.state_distributions(M2, p, 0, 2),
        lambda p: tb.option_evaluate(OM2, p),
        lambda p: tb.option_value_gap(OM2, OM2, p),
    ],
)
def test_bad_policies_are_rejected(policy, error, match, call):
    with pytest.raises(error, match=match):
        call(policy)


def test_bad_policy0_is_rejected_by_name():
    with pytest.raises(ValueError, match=r"policy0\[1\] = 5 is not an action index"):
        tb.policy_iteration(M2, policy0=[0, 5])


def test_bad_time_policies_are_rejected():
    with pytest.raises(ValueError, match=r"\(H, S\) = \(3, 2\), but the shape of policy is"):
        tb.finite_horizon_evaluate(FH2, np.zeros((2, 2), dtype=int))
    with pytest.raises(ValueError, match=r"policy\[1\]\[0\] = 7 is not an action index"):
        tb.finite_horizon_evaluate(FH2, np.array([[0, 0], [7, 0], [0, 0]]))
    with pytest.raises(ValueError, match=r"row policy\[2, 0\] sums to 2\.0"):
        tb.finite_horizon_value_gap(FH2, FH2, np.stack([np.eye(2)] * 2 + [np.ones((2, 2))]))


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"tol": 0.0}, ValueError, r"tol = 0\.0 is outside \(0\.0, inf\]"),
        ({"tol": -1e-3}, ValueError, r"tol = -0\.001 is outside"),
        ({"tol": float("nan")}, ValueError, r"tol = nan is not finite"),
        ({"tol": [1e-3, 1e-3]}, ValueError, r"tol must be a scalar"),
        ({"tol": "small"}, TypeError, r"tol must be numeric"),
        ({"max_iter": 0}, ValueError, r"max_iter = 0 must be >= 1"),
        ({"max_iter": 2.5}, ValueError, r"max_iter = 2\.5 is not an integer"),
        ({"max_iter": "10"}, TypeError, r"max_iter must be an integer"),
        ({"max_iter": True}, TypeError, r"max_iter must be an integer"),
    ],
)
@pytest.mark.parametrize(
    "solver",
    [
        lambda **kw: tb.value_iteration(M2, **kw),
        lambda **kw: tb.option_value_iteration(OM2, **kw),
    ],
)
def test_bad_iteration_controls_are_rejected(kwargs, error, match, solver):
    with pytest.raises(error, match=match):
        solver(**kwargs)


def test_bad_policy_iteration_max_iter_is_rejected():
    with pytest.raises(ValueError, match=r"max_iter = 0 must be >= 1"):
        tb.policy_iteration(M2, max_iter=0)


@pytest.mark.parametrize(
    ("v0", "match"),
    [
        (np.zeros(3), r"v0 must have shape \(S,\) = \(2,\), but the shape of v0 is \(3,\)"),
        (np.zeros((1, 2)), r"v0 must have shape \(S,\) = \(2,\)"),
        ([0.0, np.inf], r"v0\[1\] = inf is not finite"),
    ],
)
def test_bad_v0_is_rejected(v0, match):
    with pytest.raises(ValueError, match=match):
        tb.value_iteration(M2, v0=v0)


@pytest.mark.parametrize("func", [tb.q_from_v, tb.bellman_optimality_backup])
def test_bad_value_arrays_are_rejected(func):
    with pytest.raises(ValueError, match=r"v must have shape \(\.\.\., S\) = \(\.\.\., 2\)"):
        func(M2, np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"v must have shape"):
        func(M2, 1.0)
    with pytest.raises(ValueError, match=r"v\[0, 1\] = nan is not finite"):
        func(M2, [[0.0, np.nan]])


def test_bad_q_is_rejected():
    with pytest.raises(ValueError, match=r"q must have shape \(\.\.\., S, A\).*\(\)"):
        tb.greedy_policy(1.0)
    with pytest.raises(ValueError, match=r"at least one action.*\(2, 0\)"):
        tb.greedy_policy(np.zeros((2, 0)))
    with pytest.raises(ValueError, match=r"q\[1, 0\] = -inf is not finite"):
        tb.greedy_policy([[0.0, 1.0], [-np.inf, 0.0]])


@pytest.mark.parametrize(
    ("start", "steps", "error", "match"),
    [
        (2, 3, ValueError, r"start = 2 is not a state index in \[0, 1\]"),
        (-1, 3, ValueError, r"start = -1 must be >= 0"),
        (0.5, 3, ValueError, r"start = 0\.5 is not an integer"),
        ([0.5, 0.4], 3, ValueError, r"row start sums to 0\.9, expected 1"),
        ([1.5, -0.5], 3, ValueError, r"start\[1\] = -0\.5 is negative"),
        ([1.0, 0.0, 0.0], 3, ValueError, r"start must have shape \(S,\) = \(2,\)"),
        (0, -1, ValueError, r"steps = -1 must be >= 0"),
        (0, 1.5, ValueError, r"steps = 1\.5 is not an integer"),
        (0, "3", TypeError, r"steps must be an integer"),
    ],
)
def test_bad_state_distribution_arguments_are_rejected(start, steps, error, match):
    with pytest.raises(error, match=match):
        tb.state_distributions(M2, [0, 1], start, steps)


def test_overflowing_values_raise_instead_of_returning_inf_or_nan():
    m = MDP(P=[[[1.0]]], R=[[1e308]], gamma=0.9)
    with np.errstate(over="ignore", invalid="ignore"):
        with pytest.raises(FloatingPointError, match="V\\^pi is not finite"):
            tb.evaluate(m, [0])
        with pytest.raises(FloatingPointError, match="value_iteration: the iterates"):
            tb.value_iteration(m)
