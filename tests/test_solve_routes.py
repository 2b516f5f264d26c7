"""Routes of :func:`tabular.solve` at tight tolerances (issue 19, target 4).

What is checked: ``"auto"`` takes exact evaluation (route ``"pi"``) at ``tol = 1e-10`` where the
sweeps contract slowly, and its answer is within ``tol`` of a ``V*`` computed without
:mod:`tabular` (plain numpy value iteration to a fixed policy, then a dense linear solve of that
policy; on tiny models, the best of every deterministic policy); the switch rule itself depends
on the tolerance, the size and the measured contraction; on the benchmark's dense models
``"auto"`` stays ``"mpi"`` at ``tol = 1e-6`` (what keeps its >= 10x) and at ``1e-10``; and the
compiled step kernels behind the loop compute exactly what the numpy expressions they replaced
compute.
"""

from __future__ import annotations

import numpy as np
import pytest
from _exact import atol as _atol
from _exact import v_star_by_enumeration as _exact_v_star

import tabular as tb
from simlemma_app.commands.bench_solvers import TIGHT_ERROR, TIGHT_TOL, dense_model
from tabular import MDP, iteration, optimistic, solve, solvers
from tabular import certified as cert


def _ring(S: int, gamma: float, seed: int = 0) -> MDP:
    """Slowly mixing: action ``a`` moves ``a + 1`` states on with probability 0.9 (the ring of
    ``tests/test_certified.py``)."""
    rng = np.random.default_rng(seed)
    P = np.zeros((S, 2, S))
    for a in range(2):
        P[np.arange(S), a, (np.arange(S) + a + 1) % S] = 0.9
        P[np.arange(S), a, np.arange(S)] += 0.1
    return MDP(P, rng.uniform(0.0, 1.0, (S, 2)), gamma)


def _v_star_numpy(m: MDP) -> np.ndarray:
    """``V*`` without :mod:`tabular`: value iteration in numpy until its greedy policy has not
    changed for 200 backups, then the exact value of that policy (``numpy.linalg.solve``)."""
    P, R, g = np.asarray(m.P), np.asarray(m.R), m.gamma
    S = P.shape[0]
    v, pi, same = np.zeros(S), None, 0
    while same < 200:
        q = R + g * (P @ v)
        new = q.argmax(axis=1)
        same = same + 1 if pi is not None and np.array_equal(new, pi) else 0
        v, pi = q.max(axis=1), new
    rows = np.arange(S)
    return np.linalg.solve(np.eye(S) - g * P[rows, pi], R[rows, pi])


def _work(res: tb.CertifiedResult, S: int, A: int) -> float:
    """Multiply-adds: backups ``S^2 A``, sweeps ``S^2``, dense LU ``S^3 / 3``."""
    return res.backups * S * S * A + res.sweeps * S * S + res.evaluations * S**3 / 3


# ------------------------------------------------------------------------------------------
# Exact evaluation at tight tolerances
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("S", "gamma"), [(100, 0.95), (100, 0.99), (200, 0.99)])
def test_auto_takes_exact_evaluation_at_a_tight_tolerance_on_a_slowly_mixing_model(S, gamma):
    m = _ring(S, gamma)
    res = solve(m, tol=1e-10)
    assert res.method == "pi" and res.requested == "auto" and res.evaluations >= 1
    # It started as modified policy iteration: one batch of sweeps measured the contraction.
    assert res.sweeps == cert.MPI_SWEEPS
    assert res.error_bound <= 1e-10
    v_star = _v_star_numpy(m)
    assert np.max(np.abs(res.v - v_star)) <= res.error_bound + _atol(m)
    # Exact evaluation was the cheaper route: "mpi" runs hundreds of sweeps here.
    mpi = solve(m, tol=1e-10, method="mpi")
    assert _work(res, S, 2) < _work(mpi, S, 2) / 4
    np.testing.assert_array_equal(res.q, tb.q_from_v(m, res.v))


@pytest.mark.parametrize("tol", [1e-10, 1e-12])
@pytest.mark.parametrize(("S", "gamma"), [(6, 0.95), (8, 0.99)])
def test_tight_answers_of_auto_on_tiny_rings_are_within_tol_of_brute_force(S, gamma, tol):
    m = _ring(S, gamma, seed=S)
    res = solve(m, tol=tol)
    assert res.method == "pi" and res.error_bound <= tol
    assert np.max(np.abs(res.v - _exact_v_star(m))) <= tol + _atol(m)


# ------------------------------------------------------------------------------------------
# The switch rule: contraction, tolerance, size
# ------------------------------------------------------------------------------------------


def _spans(rate: float, n: int = cert.MPI_SWEEPS, first: float = 1e-2) -> np.ndarray:
    return first * rate ** np.arange(n)


def test_the_switch_comes_sooner_at_tighter_tolerances():
    # The same measured contraction: a tighter tol predicts more sweeps, so exact evaluation
    # wins below some tolerance and at every tolerance below that.
    spans, S, A, gamma = _spans(0.97), 3000, 4, 0.99
    tols = [10.0**-k for k in range(3, 15)]
    picks = [cert._exact_is_cheaper(spans, cert._sweep_target(t, gamma), S, A) for t in tols]
    assert picks == sorted(picks)  # False ... False, True ... True
    assert not picks[0] and picks[-1]


def test_the_switch_comes_later_on_larger_models():
    # An evaluation grows as S^3, a sweep as S^2: the same prediction favours the sweeps as S
    # grows.
    spans, A, target = _spans(0.9), 4, cert._sweep_target(1e-10, 0.99)
    sizes = [10, 30, 100, 300, 1000, 3000, 10_000]
    picks = [cert._exact_is_cheaper(spans, target, S, A) for S in sizes]
    assert picks == sorted(picks, reverse=True)  # True ... True, False ... False
    assert picks[0] and not picks[-1]


def test_the_switch_follows_the_measured_contraction():
    S, A, target = 300, 4, cert._sweep_target(1e-10, 0.99)
    assert not cert._exact_is_cheaper(_spans(0.3), target, S, A)  # well mixing
    assert cert._exact_is_cheaper(_spans(0.99), target, S, A)  # a ring
    # Spans that stopped contracting predict no end of sweeps.
    assert cert._exact_is_cheaper(np.full(10, 1e-6), target, S, A)
    assert cert._exact_is_cheaper(_spans(1.01), target, S, A)


def test_the_evaluation_cost_is_a_gather_an_lu_and_a_lookahead():
    S, A = 1000, 4
    expected = S * S + S**3 / (3.0 * cert.LU_SPEEDUP) + S * S * A
    assert cert._evaluation_cost(S, A) == expected


# ------------------------------------------------------------------------------------------
# The benchmark's dense models: "mpi" at both tolerances
# ------------------------------------------------------------------------------------------


@pytest.fixture(scope="module", params=[100, 300, 1000])
def bench_model(request):
    return dense_model(request.param)


@pytest.mark.parametrize("gamma", [0.95, 0.99])
def test_auto_stays_mpi_on_the_benchmark_models_at_both_tolerances(bench_model, gamma):
    """What ``auto`` picked before on the benchmark's models, and what keeps its speed-ups
    over pymdptoolbox: modified policy iteration, no LU, two or three backups, at
    ``tol = 1e-6`` and at the tight pass's ``tol = 1e-10`` (both answers within
    ``TIGHT_ERROR`` of ``V*`` there)."""
    P, R = bench_model
    m = MDP(P, R, gamma)
    ref = tb.policy_iteration(m)
    for tol, backups in ((1e-6, (2, 3)), (TIGHT_TOL, (3,))):
        res = solve(m, tol=tol)
        assert res.method == "mpi" and res.evaluations == 0, (tol, res.method)
        assert res.backups in backups and res.sweeps <= 2 * cert.MPI_SWEEPS
        assert res.error_bound <= tol
        assert np.max(np.abs(res.v - ref.v)) <= res.error_bound + ref.error_bound + _atol(m)
    assert np.max(np.abs(res.v - ref.v)) <= TIGHT_ERROR
    np.testing.assert_array_equal(res.policy, ref.policy)


# ------------------------------------------------------------------------------------------
# The compiled steps compute what the numpy expressions compute
# ------------------------------------------------------------------------------------------


def _no_kernels(monkeypatch):
    monkeypatch.setattr(optimistic, "_KERNELS", None)
    monkeypatch.setattr(optimistic, "_KERNELS_TRIED", True)


def _dense(S: int, A: int, gamma: float, seed: int) -> MDP:
    rng = np.random.default_rng(seed)
    return MDP(rng.dirichlet(np.ones(S), size=(S, A)), rng.uniform(0.0, 1.0, (S, A)), gamma)


def test_step_statistics_are_exactly_those_of_numpy():
    pytest.importorskip("numba")
    m = _dense(50, 3, 0.95, 1)
    rng = np.random.default_rng(2)
    v = rng.uniform(-3.0, 3.0, 50)
    q = tb.q_from_v(m, v)
    tv, d_min, d_max, v_inf, tv_inf = cert._Steps(m).stats(q, v)
    np.testing.assert_array_equal(tv, q.max(axis=-1))
    d = q.max(axis=-1) - v
    assert (d_min, d_max) == (d.min(), d.max())
    assert (v_inf, tv_inf) == (np.max(np.abs(v)), np.max(np.abs(tv)))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_the_residual_is_not_finite_when_t_v_minus_v_is_not(bad):
    m = _dense(6, 3, 0.9, 0)
    q = np.ones((6, 3))
    q[4, 1] = bad
    tv, d_min, d_max, _, _ = cert._Steps(m).stats(q, np.zeros(6))
    residual = cert._np_max(abs(d_max), abs(d_min))  # as the loop computes it
    if bad == -np.inf:  # not the maximum of its row: T v is finite
        assert np.isfinite(residual)
    else:
        assert not np.isfinite(residual)
    np.testing.assert_array_equal(tv, q.max(axis=-1))  # NaN propagates as in numpy


def test_greedy_rows_and_lookahead_are_those_of_the_numpy_rules(monkeypatch):
    m = _dense(40, 4, 0.99, 3)
    v = np.random.default_rng(4).uniform(0.0, 50.0, 40)
    steps = cert._Steps(m)
    q = steps.lookahead(v)
    np.testing.assert_array_equal(q, tb.q_from_v(m, v))
    # Ties within TIE_RTOL go to the first action, as in tabular.greedy_policy.
    q = q.copy()
    q[7, 2] = q[7].max()
    q[7, 3] = q[7].max()
    rows, r = steps.greedy_rows(q)
    pi = tb.greedy_policy(q)
    np.testing.assert_array_equal(rows, np.arange(40) * 4 + pi)
    np.testing.assert_array_equal(r, m.R[np.arange(40), pi])
    np.testing.assert_array_equal(steps.policy(rows), pi)
    _no_kernels(monkeypatch)
    plain = cert._Steps(m)
    rows_np, r_np = plain.greedy_rows(q)
    np.testing.assert_array_equal(rows_np, rows)
    np.testing.assert_array_equal(r_np, r)
    np.testing.assert_array_equal(plain.lookahead(v), tb.q_from_v(m, v))


@pytest.mark.parametrize("method", ["auto", "mpi", "vi-bounds"])
def test_solve_without_numba_takes_the_same_route_to_the_same_answer(method, monkeypatch):
    m = _dense(60, 3, 0.99, 5)
    compiled = {tol: solve(m, tol=tol, method=method) for tol in (1e-6, 1e-10)}
    ring = solve(_ring(50, 0.99), tol=1e-10, method=method)
    _no_kernels(monkeypatch)
    for tol, c in compiled.items():
        p = solve(m, tol=tol, method=method)
        assert (p.method, p.backups, p.evaluations) == (c.method, c.backups, c.evaluations)
        np.testing.assert_allclose(p.v, c.v, rtol=0, atol=_atol(m))
        assert p.error_bound <= tol
    p = solve(_ring(50, 0.99), tol=1e-10, method=method)
    assert p.method == ring.method and p.error_bound <= 1e-10


@pytest.mark.parametrize("numba", [True, False])
def test_overflow_still_raises_floating_point_error(numba, monkeypatch):
    if not numba:
        _no_kernels(monkeypatch)
    m = _dense(7, 3, 0.99, 6)
    huge = MDP(m.P, np.full((7, 3), 1e308), 0.99)
    for method in ("auto", "mpi", "vi-bounds"):
        with np.errstate(over="ignore", invalid="ignore"):
            with pytest.raises(FloatingPointError, match="iterates became non-finite"):
                solve(huge, tol=1e-8, method=method)


def test_resolution_watch_takes_the_norm_it_is_given():
    watch = iteration.ResolutionWatch(1e-12, 0.99, 10, "test")
    v = np.linspace(-5.0, 3.0, 10)
    for residual in (0.0, 1e-15, 1e-13, 1e-3):
        assert watch.at_rounding_level(v, residual) == watch.at_rounding_level(v, residual, 5.0)


# ------------------------------------------------------------------------------------------
# Policy iteration: a deterministic policy's chain is gathered, the same numbers
# ------------------------------------------------------------------------------------------


def test_policy_iteration_by_gathered_rows_is_bit_for_bit_the_weighted_sum(monkeypatch):
    m = _dense(80, 4, 0.97, 7)
    gathered = tb.policy_iteration(m)

    def weighted(mdp, action):
        pi = np.zeros((mdp.n_states, mdp.n_actions))
        pi[np.arange(mdp.n_states), action] = 1.0
        return solvers._evaluate(mdp, pi)

    monkeypatch.setattr(solvers, "_evaluate_actions", weighted)
    summed = tb.policy_iteration(m)
    np.testing.assert_array_equal(gathered.v, summed.v)
    np.testing.assert_array_equal(gathered.q, summed.q)
    np.testing.assert_array_equal(gathered.policy, summed.policy)
    assert (gathered.iterations, gathered.error_bound) == (summed.iterations, summed.error_bound)


def test_a_nearly_deterministic_initial_policy_is_evaluated_by_its_weights(monkeypatch):
    # Rows that sum to 1 within PROB_ATOL but are not one-hot: the first evaluation must use
    # the weights, not the largest one.
    m = _dense(5, 2, 0.9, 8)
    policy0 = np.array([[1.0, 1e-12]] * 5)
    calls = []
    real = solvers._evaluate_actions
    monkeypatch.setattr(solvers, "_evaluate_actions", lambda *a: calls.append(1) or real(*a))
    res = tb.policy_iteration(m, policy0=policy0, max_iter=1_000)
    assert res.iterations == len(calls) + 1  # every evaluation after the first is gathered
    np.testing.assert_allclose(res.v, _exact_v_star(m), rtol=0, atol=_atol(m))
