"""Tests of :mod:`tabular.certified`: every method of :func:`tabular.solve` is certified.

Reference values: on the small hypothesis-generated MDPs, the exact :math:`V^*` is the best of
all deterministic stationary policies (one batched ``numpy.linalg`` solve, independent of
:mod:`tabular`); on seeded dense random MDPs it is :func:`tabular.policy_iteration`'s value.
Comparisons allow the float64 rounding the bounds do not include (``_atol``, as in
``tests/test_tabular.py``).
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest
from _exact import EPS
from _exact import atol as _atol
from _exact import v_star_by_enumeration as _exact_v_star
from hypothesis import given
from hypothesis import strategies as st

import tabular as tb
from simlemma.strategies import mdps, value_functions
from tabular import MDP, PROB_ATOL, CertifiedResult, solve
from tabular import certified as cert

METHODS = ("auto", "vi", "vi-bounds", "mpi", "pi")
CONCRETE = ("vi", "vi-bounds", "mpi", "pi")
TOL = 1e-8

small_mdps = mdps(max_states=4, max_actions=3)


def _dense(S: int, A: int, gamma: float, seed: int) -> MDP:
    rng = np.random.default_rng(seed)
    return MDP(rng.dirichlet(np.ones(S), size=(S, A)), rng.uniform(0.0, 1.0, (S, A)), gamma)


def _ring(S: int, gamma: float, seed: int = 0) -> MDP:
    """Slowly mixing: action ``a`` moves ``a + 1`` states on with probability 0.9."""
    rng = np.random.default_rng(seed)
    P = np.zeros((S, 2, S))
    for a in range(2):
        P[np.arange(S), a, (np.arange(S) + a + 1) % S] = 0.9
        P[np.arange(S), a, np.arange(S)] += 0.1
    return MDP(P, rng.uniform(0.0, 1.0, (S, 2)), gamma)


def _near_greedy_slack(m: MDP, res: tb.SolveResult, bound: float) -> float:
    """How far below ``max_a Q*`` the action of ``res.policy`` may be: a greedy action of the
    lookahead of a ``v`` within ``bound`` of ``V*`` loses at most ``2 gamma bound`` plus the
    tie band of :func:`tabular.greedy_policy`."""
    band = tb.solvers.TIE_RTOL * float(np.max(np.abs(res.q)))
    return 2 * m.gamma * bound + band + _atol(m)


# ------------------------------------------------------------------------------------------
# The certificate of every method, on generated MDPs
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
@given(m=small_mdps)
def test_error_bound_holds_against_exact_optimal_values(method, m):
    res = solve(m, tol=TOL, method=method)
    assert res.converged and res.error_bound <= TOL
    assert np.max(np.abs(res.v - _exact_v_star(m))) <= res.error_bound + _atol(m)


@pytest.mark.parametrize("method", METHODS)
@given(m=small_mdps)
def test_q_is_exactly_the_lookahead_of_the_returned_v(method, m):
    res = solve(m, tol=TOL, method=method)
    np.testing.assert_array_equal(res.q, tb.q_from_v(m, res.v))


@pytest.mark.parametrize("method", METHODS)
@given(m=small_mdps)
def test_residual_is_that_of_the_returned_v(method, m):
    res = solve(m, tol=TOL, method=method)
    tv = tb.bellman_optimality_backup(m, res.v)
    np.testing.assert_allclose(res.residual, np.max(np.abs(tv - res.v)), rtol=0, atol=_atol(m))


@pytest.mark.parametrize("method", METHODS)
@given(m=small_mdps)
def test_policy_is_greedy_in_q(method, m):
    res = solve(m, tol=TOL, method=method)
    np.testing.assert_array_equal(res.policy, tb.greedy_policy(res.q))


@pytest.mark.parametrize("method", METHODS)
@given(m=small_mdps)
def test_policy_agrees_with_policy_iteration_up_to_ties(method, m):
    res = solve(m, tol=TOL, method=method)
    ref = tb.policy_iteration(m)
    q_star = tb.q_from_v(m, _exact_v_star(m))
    rows = np.arange(m.n_states)
    improve_rtol = max(tb.solvers.TIE_RTOL, 16 * EPS * m.n_states / (1 - m.gamma))
    slack = max(
        _near_greedy_slack(m, res, res.error_bound),
        _near_greedy_slack(m, ref, ref.error_bound) + improve_rtol * np.max(np.abs(ref.q)),
    )
    gap = np.abs(q_star[rows, res.policy] - q_star[rows, ref.policy])
    assert np.max(gap) <= slack


@given(m=small_mdps)
def test_every_method_agrees_with_every_other_within_the_sum_of_their_bounds(m):
    results = {method: solve(m, tol=TOL, method=method) for method in METHODS}
    for a, b in itertools.combinations(METHODS, 2):
        ra, rb = results[a], results[b]
        gap = np.max(np.abs(ra.v - rb.v))
        assert gap <= ra.error_bound + rb.error_bound + 2 * _atol(m), (a, b)


@given(m=small_mdps)
def test_auto_reports_the_concrete_method_it_used(m):
    res = solve(m, tol=TOL, method="auto")
    assert res.requested == "auto"
    assert res.method in ("vi-bounds", "mpi", "pi")
    assert (res.method == "pi") == (res.evaluations > 0)
    if res.method == "mpi":
        assert res.sweeps > 0


@pytest.mark.parametrize("method", CONCRETE)
@given(m=small_mdps)
def test_a_concrete_method_reports_itself(method, m):
    res = solve(m, tol=TOL, method=method)
    assert res.requested == method
    # "mpi" may certify by MacQueen's bracket before its first sweep: it is then bounds-VI.
    assert res.method == method or (method == "mpi" and res.method == "vi-bounds")


@pytest.mark.parametrize("method", ("vi-bounds", "mpi", "auto"))
@given(m=small_mdps, data=st.data())
def test_certificate_holds_from_any_initial_values(method, m, data):
    v0 = data.draw(value_functions(n_states=m.n_states, v_max=1.0 / (1.0 - m.gamma)))
    res = solve(m, tol=TOL, method=method, v0=v0)
    assert np.max(np.abs(res.v - _exact_v_star(m))) <= res.error_bound + _atol(m)
    np.testing.assert_array_equal(res.q, tb.q_from_v(m, res.v))


# ------------------------------------------------------------------------------------------
# The bounds themselves
# ------------------------------------------------------------------------------------------


@given(m=small_mdps, data=st.data())
def test_macqueen_bounds_bracket_the_optimal_values(m, data):
    v = data.draw(value_functions(n_states=m.n_states, v_max=1.0 / (1.0 - m.gamma)))
    lower, upper = cert.macqueen_bounds(tb.bellman_optimality_backup(m, v), v, m.gamma)
    v_star = _exact_v_star(m)
    assert np.all(lower <= v_star + _atol(m)) and np.all(v_star <= upper + _atol(m))


@given(m=small_mdps, data=st.data())
def test_macqueen_bounds_of_a_policy_operator_bracket_its_value(m, data):
    v = data.draw(value_functions(n_states=m.n_states, v_max=1.0 / (1.0 - m.gamma)))
    actions = st.integers(0, m.n_actions - 1)
    policy = np.array(data.draw(st.lists(actions, min_size=m.n_states, max_size=m.n_states)))
    P_pi, R_pi = tb.policy_chain(m, policy)
    lower, upper = cert.macqueen_bounds(R_pi + m.gamma * P_pi @ v, v, m.gamma)
    v_pi = tb.evaluate(m, policy)
    assert np.all(lower <= v_pi + _atol(m)) and np.all(v_pi <= upper + _atol(m))


@given(m=small_mdps, data=st.data())
def test_macqueen_midpoint_is_within_its_half_width_of_the_optimal_values(m, data):
    v = data.draw(value_functions(n_states=m.n_states, v_max=1.0 / (1.0 - m.gamma)))
    v_hat, half = cert.macqueen_midpoint(tb.bellman_optimality_backup(m, v), v, m.gamma)
    assert np.max(np.abs(v_hat - _exact_v_star(m))) <= half + _atol(m)


@given(m=small_mdps, data=st.data())
def test_macqueen_half_width_never_exceeds_the_contraction_certificate(m, data):
    # Value iteration certifies T v by gamma ||T v - v|| / (1 - gamma); the bracket's centre
    # (T v shifted by a constant) gets half the span instead of the sup norm.
    v = data.draw(value_functions(n_states=m.n_states, v_max=1.0 / (1.0 - m.gamma)))
    tv = tb.bellman_optimality_backup(m, v)
    _, half = cert.macqueen_midpoint(tv, v, m.gamma)
    g = m.gamma * (1 + PROB_ATOL)
    assert half <= g / (1 - g) * np.max(np.abs(tv - v)) * (1 + 1e-12)


@given(m=small_mdps, data=st.data())
def test_residual_bound_holds_for_any_values(m, data):
    v = data.draw(value_functions(n_states=m.n_states, v_max=1.0 / (1.0 - m.gamma)))
    bound = cert.residual_bound(tb.bellman_optimality_backup(m, v), v, m.gamma)
    assert np.max(np.abs(v - _exact_v_star(m))) <= bound + _atol(m)


def test_macqueen_bounds_account_for_the_row_sum_tolerance():
    # One state whose only row sums to 1 + 0.9 PROB_ATOL, which MDP accepts: V* = 1 / (1 -
    # gamma * sigma) is 8.9e-6 above 1 / (1 - gamma). MacQueen's bracket with exact row sums
    # has width 0 around 1 / (1 - gamma) and misses V*; the tolerance-aware one contains it.
    gamma, sigma = 0.99, 1.0 + 0.9 * PROB_ATOL
    m = MDP(P=[[[sigma]]], R=[[1.0]], gamma=gamma)
    v_star = 1.0 / (1.0 - gamma * sigma)
    v, tv = np.zeros(1), np.ones(1)
    lower, upper = cert.macqueen_bounds(tv, v, gamma, row_sum_atol=0.0)
    assert upper[0] < v_star - 1e-6
    lower, upper = cert.macqueen_bounds(tv, v, gamma)
    assert lower[0] <= v_star <= upper[0]
    for method in ("vi-bounds", "mpi", "auto"):
        res = solve(m, tol=1e-9, method=method)
        assert abs(res.v[0] - v_star) <= res.error_bound + _atol(m)


def test_macqueen_bounds_broadcast_over_leading_axes():
    rng = np.random.default_rng(0)
    tv, v = rng.uniform(size=(3, 5)), rng.uniform(size=(3, 5))
    lower, upper = cert.macqueen_bounds(tv, v, 0.9)
    v_hat, half = cert.macqueen_midpoint(tv, v, 0.9)
    for i in range(3):
        lo_i, hi_i = cert.macqueen_bounds(tv[i], v[i], 0.9)
        np.testing.assert_array_equal(lower[i], lo_i)
        np.testing.assert_array_equal(upper[i], hi_i)
    np.testing.assert_allclose(upper - lower, np.repeat(2 * half[:, None], 5, axis=1), rtol=1e-12)
    np.testing.assert_allclose(v_hat, (lower + upper) / 2, rtol=1e-14)


# ------------------------------------------------------------------------------------------
# Seeded dense random MDPs (the benchmark's kind, small)
# ------------------------------------------------------------------------------------------

DENSE = [(S, gamma, seed) for S in (30, 120) for gamma in (0.95, 0.99) for seed in (0, 1)]


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize(("S", "gamma", "seed"), DENSE)
def test_dense_certificate_holds_against_policy_iteration(method, S, gamma, seed):
    m = _dense(S, 4, gamma, seed)
    ref = tb.policy_iteration(m)
    res = solve(m, tol=1e-6, method=method)
    assert res.error_bound <= 1e-6
    assert np.max(np.abs(res.v - ref.v)) <= res.error_bound + ref.error_bound + _atol(m)
    np.testing.assert_array_equal(res.q, tb.q_from_v(m, res.v))
    tv = res.q.max(axis=-1)
    np.testing.assert_allclose(res.residual, np.max(np.abs(tv - res.v)), rtol=0, atol=0)


@pytest.mark.parametrize(("S", "gamma", "seed"), DENSE)
def test_dense_policies_equal_policy_iteration(S, gamma, seed):
    # Continuous random rewards: no ties, so every certified method finds the same policy.
    m = _dense(S, 4, gamma, seed)
    ref = tb.policy_iteration(m).policy
    for method in METHODS:
        np.testing.assert_array_equal(solve(m, tol=1e-6, method=method).policy, ref)


def _work(res: CertifiedResult, S: int, A: int) -> float:
    """Multiply-adds: backups ``S^2 A``, sweeps ``S^2``, dense LU ``S^3 / 3``."""
    return res.backups * S * S * A + res.sweeps * S * S + res.evaluations * S**3 / 3


@pytest.mark.parametrize(("S", "gamma", "seed"), [(120, 0.95, 0), (120, 0.99, 1), (300, 0.99, 0)])
def test_auto_is_mpi_and_does_the_least_work_on_well_mixing_mdps(S, gamma, seed):
    # (At a few dozen states one LU is cheaper than the sweeps; the sizes here are the
    # benchmark's kind.)
    m = _dense(S, 4, gamma, seed)
    res = {method: solve(m, tol=1e-6, method=method) for method in METHODS}
    assert res["auto"].method == "mpi"
    assert res["auto"].evaluations == 0
    work = {method: _work(r, S, 4) for method, r in res.items()}
    assert work["auto"] == min(work.values())


@pytest.mark.parametrize(("S", "gamma", "seed"), [(300, 0.99, 0), (300, 0.95, 1), (120, 0.99, 2)])
def test_auto_does_not_switch_when_its_sweeps_end_at_rounding_level(S, gamma, seed):
    """At tol = 1e-10 and gamma = 0.99 the span that certifies the next iterate (about 4e-14)
    is below the rounding of the sweeps themselves (about 1e-13): their spans plateau, and
    "auto" used to read the plateau as slow mixing and hand over to policy iteration, which
    cannot do better in float64 and costs dense LUs. It stays "mpi": the same iterates, bit
    for bit, as "mpi" itself, and the least work of all methods."""
    m = _dense(S, 4, gamma, seed)
    res = {method: solve(m, tol=1e-10, method=method) for method in METHODS}
    assert res["auto"].method == "mpi" and res["auto"].evaluations == 0
    np.testing.assert_array_equal(res["auto"].v, res["mpi"].v)
    assert res["auto"].error_bound <= 1e-10
    work = {method: _work(r, S, 4) for method, r in res.items()}
    assert work["auto"] == min(work.values())


def test_bounds_cut_the_backups_of_value_iteration_by_orders_of_magnitude():
    m = _dense(120, 4, 0.99, 0)
    vi = solve(m, tol=1e-6, method="vi")
    vb = solve(m, tol=1e-6, method="vi-bounds")
    assert vi.backups > 1000 and vb.backups <= 12


def test_auto_switches_to_policy_iteration_on_a_slowly_mixing_ring():
    m = _ring(100, 0.99)
    res = solve(m, tol=1e-6, method="auto")
    assert res.method == "pi" and res.evaluations >= 1
    # The sweeps it ran before switching are counted.
    assert res.sweeps == cert.MPI_SWEEPS
    ref = tb.policy_iteration(m)
    assert np.max(np.abs(res.v - ref.v)) <= res.error_bound + ref.error_bound + _atol(m)
    mpi = solve(m, tol=1e-6, method="mpi")
    assert _work(res, 100, 2) < _work(mpi, 100, 2)


def test_policy_iteration_is_finished_by_bounded_backups_when_its_certificate_misses_tol(
    monkeypatch,
):
    # Stand-in for float noise in the last evaluation: policy iteration hands back a value
    # 1e-4 off; "pi" must not return it uncertified but finish with bounded backups.
    m = _dense(8, 3, 0.9, 2)
    exact = tb.policy_iteration(m)
    v = exact.v + 1e-4 * np.linspace(0.0, 1.0, 8)
    q = tb.q_from_v(m, v)
    residual = float(np.max(np.abs(q.max(axis=-1) - v)))
    noisy = tb.SolveResult(v, q, exact.policy, 2, residual, residual / (1 - m.gamma), True)
    monkeypatch.setattr(cert, "policy_iteration", lambda *args, **kwargs: noisy)
    res = solve(m, tol=1e-9, method="pi")
    assert res.method == "pi" and res.evaluations == 2 and res.backups > res.evaluations
    assert res.error_bound <= 1e-9
    assert np.max(np.abs(res.v - exact.v)) <= res.error_bound + exact.error_bound + _atol(m)
    np.testing.assert_array_equal(res.q, tb.q_from_v(m, res.v))


def test_numpy_sweeps_agree_with_compiled_sweeps(monkeypatch):
    m = _dense(40, 3, 0.95, 3)
    S, A = 40, 3
    P2 = np.ascontiguousarray(m.P).reshape(S * A, S)
    rows = np.arange(S) * A + np.arange(S) % A
    r = m.R.reshape(S * A)[rows]
    u = np.linspace(0.0, 1.0, S)
    compiled = cert._sweeps(P2, rows, r, m.gamma, u, 6, 0.0)
    from tabular import _kernels as K

    with monkeypatch.context() as mp:
        mp.setattr(K, "chunks", lambda size, n_rows: 3)  # the parallel sweeps
        parallel = cert._sweeps(P2, rows, r, m.gamma, u, 6, 0.0)
    for a, b in zip(compiled, parallel, strict=True):
        np.testing.assert_array_equal(a, b)
    monkeypatch.setattr(tb.optimistic, "_KERNELS", None)
    monkeypatch.setattr(tb.optimistic, "_KERNELS_TRIED", True)
    plain = cert._sweeps(P2, rows, r, m.gamma, u, 6, 0.0)
    for a, b in zip(compiled, plain, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-15)
    res = solve(m, tol=1e-8, method="mpi")
    np.testing.assert_array_equal(res.q, tb.q_from_v(m, res.v))


# ------------------------------------------------------------------------------------------
# Small exact cases
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_gamma_zero_is_one_greedy_step(method):
    m = MDP(P=[[[1.0], [1.0]]], R=[[0.3, 0.7]], gamma=0.0)
    res = solve(m, method=method)
    np.testing.assert_array_equal(res.v, [0.7])
    np.testing.assert_array_equal(res.policy, [1])
    assert res.error_bound == 0.0


@pytest.mark.parametrize("method", ("vi-bounds", "mpi", "auto"))
def test_starting_at_the_fixed_point_costs_one_backup(method):
    m = _dense(6, 3, 0.9, 1)
    v_star = tb.policy_iteration(m).v
    res = solve(m, method=method, v0=v_star)
    assert res.backups == 1 and res.iterations == 0 and res.sweeps == 0
    np.testing.assert_array_equal(res.v, v_star)


def test_default_start_costs_no_backup_for_its_lookahead():
    # v0 = 0 has lookahead R exactly; a model whose rewards are all zero is solved at once.
    m = MDP(P=np.full((3, 2, 3), 1 / 3), R=np.zeros((3, 2)), gamma=0.9)
    res = solve(m, method="vi-bounds")
    assert res.backups == 0
    np.testing.assert_array_equal(res.v, np.zeros(3))
    np.testing.assert_array_equal(res.q, tb.q_from_v(m, res.v))


def test_result_is_a_frozen_solve_result():
    res = solve(_dense(5, 2, 0.9, 0))
    assert isinstance(res, tb.SolveResult) and isinstance(res, CertifiedResult)
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.method = "vi"  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        res.v[0] = 1.0


# ------------------------------------------------------------------------------------------
# Boundary checks and non-convergence
# ------------------------------------------------------------------------------------------

# Greedy-in-R starts with action 0 in state 0 (reward 0.5, then absorbing 0); action 1 is
# better, so policy iteration needs two evaluations and value iteration many backups.
_M = MDP(
    P=[[[0.0, 1.0], [1.0, 0.0]], [[0.0, 1.0], [0.0, 1.0]]], R=[[0.5, 0.4], [0.0, 0.0]], gamma=0.9
)


@pytest.mark.parametrize(
    ("kwargs", "exc", "match"),
    [
        ({"mdp": "model"}, TypeError, r"mdp must be an instance of MDP, got str"),
        ({"tol": 0.0}, ValueError, r"tol = 0\.0 is outside \(0\.0, inf\]"),
        ({"tol": -1e-3}, ValueError, r"tol = -0\.001 is outside"),
        ({"tol": [1e-3, 1e-4]}, ValueError, r"tol must be a scalar"),
        ({"tol": "small"}, TypeError, r"tol must be numeric"),
        ({"tol": float("nan")}, ValueError, r"tol = nan is not finite"),
        ({"method": "newton"}, ValueError, r"method must be one of .*'auto'.*got 'newton'"),
        ({"method": 3}, TypeError, r"method must be a string.*got int"),
        ({"max_iter": 0}, ValueError, r"max_iter"),
        ({"max_iter": True}, TypeError, r"max_iter must be an integer"),
        ({"max_iter": 2.5}, ValueError, r"max_iter"),
        ({"v0": [0.0]}, ValueError, r"v0 must have shape \(S,\) = \(2,\).* is \(1,\)"),
        ({"v0": [0.0, np.nan]}, ValueError, r"v0\[1\] = nan is not finite"),
    ],
)
def test_bad_inputs_raise_naming_the_argument(kwargs, exc, match):
    kw = {"mdp": _M, **kwargs}
    mdp = kw.pop("mdp")
    with pytest.raises(exc, match=match):
        solve(mdp, **kw)


@pytest.mark.parametrize("method", ("vi-bounds", "mpi", "pi", "auto"))
def test_gamma_too_close_to_one_for_the_row_sum_tolerance_raises(method):
    m = MDP(P=[[[1.0]]], R=[[1.0]], gamma=1.0 - 1e-12)
    with pytest.raises(ValueError, match=r"mdp\.gamma = .* too close to 1"):
        solve(m, method=method)


@pytest.mark.parametrize("method", METHODS)
def test_max_iter_exhaustion_raises_runtime_error(method):
    with pytest.raises(RuntimeError, match=r"did not converge: .*max_iter = 1"):
        solve(_M, method=method, max_iter=1)
