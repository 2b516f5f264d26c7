"""The optimistic transition (thesis Eq. 6.1) and its pessimistic twin, ``tabular.optimistic``.

The sort-based method is checked against two independent LP solutions (HiGHS and cvxpy) on
every generated case, against its own numba and numpy implementations, against the sparse
path, and through the "reduces to" identities (pessimistic = optimistic of ``-v``, the V_MAX
variant = the plain one on augmented values, ``eps_t = 0`` returns ``p_hat``).
"""

import importlib.util
import json
import os
import subprocess
import sys

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import example, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from tabular.optimistic import (
    numba_available,
    optimistic_expectation,
    optimistic_transition,
    pessimistic_expectation,
    pessimistic_transition,
)

ATOL = 1e-12  # rounding of the sort method itself (rows of <= 6 states)
LP_ATOL = 1e-9  # agreement with the LP oracles

needs_numba = pytest.mark.skipif(not numba_available(), reason="numba is not importable")

_mass = st.one_of(st.just(0.0), st.floats(0.0, 1.0, allow_nan=False, allow_subnormal=False))
_value = st.one_of(
    st.integers(-2, 2).map(float),  # frequent ties
    st.floats(-5.0, 5.0, allow_nan=False, allow_infinity=False, allow_subnormal=False),
)
_radius = st.floats(0.0, 2.0, allow_nan=False, allow_subnormal=False)


@st.composite
def cases(draw, max_states=6, max_rows=3):
    """``(p_hat (N, S), v (S,), eps_t)`` with zeros in ``p_hat``, ties in ``v`` and
    ``eps_t`` a scalar (often exactly 0 or 2) or one radius per row."""
    S = draw(st.integers(1, max_states))
    N = draw(st.integers(1, max_rows))
    w = draw(arrays(np.float64, (N, S), elements=_mass))
    empty = w.sum(axis=1) == 0
    w[empty, draw(st.integers(0, S - 1))] = 1.0
    p_hat = w / w.sum(axis=1, keepdims=True)
    v = draw(arrays(np.float64, S, elements=_value))
    eps_t = draw(
        st.one_of(st.sampled_from([0.0, 2.0]), _radius, arrays(np.float64, N, elements=_radius))
    )
    return p_hat, v, eps_t


# Witnesses pinned for every property test: ties at the top and bottom of v, a best state
# already holding all the mass, eps_t = 0 and eps_t = 2, and removal spanning several states.
TIES = (np.array([[0.2, 0.5, 0.3]]), np.array([1.0, 0.0, 1.0]), 0.2)
ALL_ON_BEST = (np.array([[0.0, 0.0, 1.0]]), np.array([0.0, 1.0, 2.0]), 2.0)
EPS_ZERO = (np.array([[0.25, 0.75]]), np.array([3.0, -1.0]), 0.0)
SPANS = (np.array([[0.1, 0.2, 0.7], [0.3, 0.3, 0.4]]), np.array([0.0, 0.0, 1.0]), [0.6, 0.8])


def pinned_with(*extra):
    """Pin the witnesses (followed by ``extra`` for the test's further arguments)."""

    def decorate(test):
        for case in (TIES, ALL_ON_BEST, EPS_ZERO, SPANS):
            test = example(case, *extra)(test)
        return test

    return decorate


pinned = pinned_with()


# ---------------------------------------------------------------- the maximiser itself


@given(cases())
@pinned
def test_transition_lies_in_the_simplex(case):
    p_hat, v, eps_t = case
    p = optimistic_transition(p_hat, v, eps_t)
    assert np.all(p >= 0)
    np.testing.assert_allclose(p.sum(axis=-1), 1.0, rtol=0, atol=ATOL)


@given(cases())
@pinned
def test_transition_lies_within_the_l1_ball(case):
    p_hat, v, eps_t = case
    p = optimistic_transition(p_hat, v, eps_t)
    assert np.all(np.abs(p - p_hat).sum(axis=-1) <= np.asarray(eps_t) + ATOL)


@given(cases())
@pinned
def test_value_equals_the_highs_optimum(case):
    p_hat, v, eps_t = case
    np.testing.assert_allclose(
        optimistic_expectation(p_hat, v, eps_t),
        optimistic_expectation(p_hat, v, eps_t, method="highs"),
        rtol=0,
        atol=LP_ATOL,
    )


@given(cases())
@pinned
def test_value_equals_the_cvxpy_optimum(case):
    p_hat, v, eps_t = case
    np.testing.assert_allclose(
        optimistic_expectation(p_hat, v, eps_t),
        optimistic_expectation(p_hat, v, eps_t, method="cvxpy"),
        rtol=0,
        atol=LP_ATOL,
    )


@given(cases())
@pinned
def test_lp_maximisers_attain_the_sort_value(case):
    """The oracles' transitions are themselves feasible maximisers (not just their values)."""
    p_hat, v, eps_t = case
    for method in ("highs", "cvxpy"):
        p = optimistic_transition(p_hat, v, eps_t, method=method)
        np.testing.assert_allclose(p @ v, optimistic_expectation(p_hat, v, eps_t), atol=LP_ATOL)


@given(cases())
@pinned
def test_expectation_equals_value_of_transition(case):
    p_hat, v, eps_t = case
    np.testing.assert_allclose(
        optimistic_expectation(p_hat, v, eps_t),
        (optimistic_transition(p_hat, v, eps_t) * v).sum(axis=-1),
        rtol=0,
        atol=ATOL,
    )


@given(cases())
@pinned
def test_pessimistic_reduces_to_optimistic_of_negated_values(case):
    p_hat, v, eps_t = case
    np.testing.assert_array_equal(
        pessimistic_transition(p_hat, v, eps_t), optimistic_transition(p_hat, -v, eps_t)
    )
    np.testing.assert_array_equal(
        pessimistic_expectation(p_hat, v, eps_t), -optimistic_expectation(p_hat, -v, eps_t)
    )


@given(cases())
@pinned
def test_pessimistic_value_equals_the_highs_minimum(case):
    p_hat, v, eps_t = case
    np.testing.assert_allclose(
        pessimistic_expectation(p_hat, v, eps_t),
        pessimistic_expectation(p_hat, v, eps_t, method="highs"),
        rtol=0,
        atol=LP_ATOL,
    )


@given(cases())
@pinned
def test_empirical_value_is_bracketed(case):
    p_hat, v, eps_t = case
    lo = pessimistic_expectation(p_hat, v, eps_t)
    hi = optimistic_expectation(p_hat, v, eps_t)
    mid = p_hat @ v
    assert np.all(lo <= mid + ATOL) and np.all(mid <= hi + ATOL)


@given(cases(), _radius, _radius)
def test_value_is_monotone_in_eps_t(case, e1, e2):
    p_hat, v, _ = case
    small, large = min(e1, e2), max(e1, e2)
    assert np.all(
        optimistic_expectation(p_hat, v, small) <= optimistic_expectation(p_hat, v, large) + ATOL
    )


@given(cases())
@pinned
def test_eps_zero_returns_p_hat(case):
    p_hat, v, _ = case
    np.testing.assert_array_equal(optimistic_transition(p_hat, v, 0.0), p_hat)
    np.testing.assert_allclose(optimistic_expectation(p_hat, v, 0.0), p_hat @ v, atol=ATOL)


@given(cases(), st.floats(0.0, 3.0, allow_nan=False))
@example(TIES, 0.0)  # v_max == max(v): the V_MAX state wins the tie
def test_vmax_variant_equals_plain_transition_on_augmented_values(case, extra):
    """With ``v_max >= max(v)``, the V_MAX variant is the plain transition of ``(p_hat, 0)``
    on ``(v, v_max)`` (thesis footnote 2 of Sec. 6.1.3)."""
    p_hat, v, eps_t = case
    v_max = float(v.max()) + extra
    p_aug = np.concatenate([p_hat, np.zeros((p_hat.shape[0], 1))], axis=1)
    v_aug = np.append(v, v_max)
    np.testing.assert_array_equal(
        optimistic_transition(p_hat, v, eps_t, v_max=v_max),
        optimistic_transition(p_aug, v_aug, eps_t),
    )
    np.testing.assert_allclose(
        optimistic_expectation(p_hat, v, eps_t, v_max=v_max),
        optimistic_expectation(p_aug, v_aug, eps_t),
        rtol=0,
        atol=ATOL,
    )


@given(cases(), st.floats(-3.0, 3.0, allow_nan=False))
def test_vmax_value_equals_the_highs_optimum_for_any_vmax(case, v_max):
    """Including ``v_max < max(v)``, where the V_MAX state is not the best."""
    p_hat, v, eps_t = case
    np.testing.assert_allclose(
        optimistic_expectation(p_hat, v, eps_t, v_max=v_max),
        optimistic_expectation(p_hat, v, eps_t, v_max=v_max, method="highs"),
        rtol=0,
        atol=LP_ATOL,
    )


@given(cases())
@pinned
def test_vmax_below_max_v_leaves_the_vmax_state_empty(case):
    p_hat, v, eps_t = case
    p = optimistic_transition(p_hat, v, eps_t, v_max=float(v.max()) - 1.0)
    np.testing.assert_array_equal(p[:, :-1], optimistic_transition(p_hat, v, eps_t))
    np.testing.assert_array_equal(p[:, -1], 0.0)


# ---------------------------------------------------------------- shapes and broadcasting


@given(cases(), st.integers(1, 3))
def test_leading_axes_are_independent_rows(case, reps):
    """An ``(A, N, S)`` stack gives the rows' values one by one."""
    p_hat, v, eps_t = case
    stack = np.broadcast_to(p_hat, (reps, *p_hat.shape))
    got = optimistic_expectation(stack, v, eps_t)
    assert got.shape == (reps, p_hat.shape[0])
    for r in range(reps):
        np.testing.assert_array_equal(got[r], optimistic_expectation(p_hat, v, eps_t))


@given(cases(), st.data())
def test_per_row_values_equal_row_by_row(case, data):
    p_hat, v, eps_t = case
    vs = data.draw(arrays(np.float64, p_hat.shape, elements=_value))
    eps = np.broadcast_to(eps_t, p_hat.shape[:1])
    got_e = optimistic_expectation(p_hat, vs, eps_t)
    got_t = optimistic_transition(p_hat, vs, eps_t)
    for n in range(p_hat.shape[0]):
        np.testing.assert_allclose(
            got_e[n], optimistic_expectation(p_hat[n], vs[n], eps[n]), rtol=0, atol=ATOL
        )
        np.testing.assert_array_equal(got_t[n], optimistic_transition(p_hat[n], vs[n], eps[n]))


def test_single_row_gives_a_scalar():
    assert np.ndim(optimistic_expectation([0.5, 0.5], [0.0, 1.0], 0.2)) == 0
    assert optimistic_transition([0.5, 0.5], [0.0, 1.0], 0.2).shape == (2,)
    assert optimistic_transition([0.5, 0.5], [0.0, 1.0], 0.2, v_max=2.0).shape == (3,)


# ---------------------------------------------------------------- sparse rows


@given(cases(), st.sampled_from([None, 0.0, 1.0]))
@pinned_with(None)
@pinned_with(0.0)
def test_sparse_expectation_equals_dense(case, extra):
    p_hat, v, eps_t = case
    v_max = None if extra is None else float(v.max()) + extra
    np.testing.assert_allclose(
        optimistic_expectation(sp.csr_matrix(p_hat), v, eps_t, v_max=v_max),
        optimistic_expectation(p_hat, v, eps_t, v_max=v_max),
        rtol=0,
        atol=ATOL,
    )


@given(cases(), st.sampled_from([None, 0.0, 1.0]))
@pinned_with(None)
@pinned_with(0.0)
def test_sparse_transition_equals_dense(case, extra):
    p_hat, v, eps_t = case
    v_max = None if extra is None else float(v.max()) + extra
    got = optimistic_transition(sp.csr_matrix(p_hat), v, eps_t, v_max=v_max)
    assert sp.issparse(got) and got.format == "csr"
    np.testing.assert_allclose(
        got.toarray(), optimistic_transition(p_hat, v, eps_t, v_max=v_max), rtol=0, atol=ATOL
    )


def test_sparse_mass_goes_to_a_best_state_outside_the_support():
    """Row ``[0.5, 0.5, 0]``, ``v = [0, 1, 2]``, ``eps_t = 0.5``: state 2 holds no mass but is
    the best, so it receives ``eps_t / 2 = 0.25``, taken from state 0 (the lowest value)."""
    p = optimistic_transition(sp.csr_array([[0.5, 0.5, 0.0]]), [0.0, 1.0, 2.0], 0.5)
    assert isinstance(p, sp.csr_array)
    np.testing.assert_allclose(p.toarray(), [[0.25, 0.5, 0.25]], atol=ATOL)


# ---------------------------------------------------------------- numba against numpy


@needs_numba
@given(cases(), st.sampled_from([None, 0.0, -1.0]))
@pinned_with(None)
@pinned_with(-1.0)
def test_numba_expectation_equals_numpy(case, extra):
    p_hat, v, eps_t = case
    v_max = None if extra is None else float(v.max()) + extra
    for p in (p_hat, sp.csr_matrix(p_hat)):
        np.testing.assert_allclose(
            optimistic_expectation(p, v, eps_t, method="sort-numba", v_max=v_max),
            optimistic_expectation(p, v, eps_t, method="sort-numpy", v_max=v_max),
            rtol=0,
            atol=ATOL,
        )


@needs_numba
@given(cases(), st.sampled_from([None, 0.0, -1.0]))
@pinned_with(None)
@pinned_with(-1.0)
def test_numba_transition_equals_numpy(case, extra):
    p_hat, v, eps_t = case
    v_max = None if extra is None else float(v.max()) + extra
    np.testing.assert_allclose(
        optimistic_transition(p_hat, v, eps_t, method="sort-numba", v_max=v_max),
        optimistic_transition(p_hat, v, eps_t, method="sort-numpy", v_max=v_max),
        rtol=0,
        atol=ATOL,
    )


@needs_numba
@given(cases(), st.data())
def test_numba_equals_numpy_with_per_row_values(case, data):
    p_hat, _, eps_t = case
    vs = data.draw(arrays(np.float64, p_hat.shape, elements=_value))
    for f in (optimistic_expectation, optimistic_transition):
        np.testing.assert_allclose(
            f(p_hat, vs, eps_t, method="sort-numba", v_max=3.0),
            f(p_hat, vs, eps_t, method="sort-numpy", v_max=3.0),
            rtol=0,
            atol=ATOL,
        )


@needs_numba
def test_numba_equals_numpy_on_a_large_random_model():
    """Walks of hundreds of states (the blocked walks of both paths), dense and sparse."""
    rng = np.random.default_rng(0)
    S, A = 300, 3
    P = rng.dirichlet(np.full(S, 0.3), size=(S, A))
    v = rng.normal(size=S)
    eps = rng.uniform(0, 2, size=(S, A))
    for p in (P, sp.csr_matrix(np.where(P > 0.004, P, 0.0).reshape(-1, S))):
        if sp.issparse(p):
            p = sp.csr_matrix(p.multiply(1.0 / p.sum(axis=1)))
            e = eps.reshape(-1)
        else:
            e = eps
        np.testing.assert_allclose(
            optimistic_expectation(p, v, e, method="sort-numba"),
            optimistic_expectation(p, v, e, method="sort-numpy"),
            rtol=0,
            atol=1e-12,
        )


# ---------------------------------------------------------------- hand-computed cases


@pytest.mark.parametrize(
    ("p_hat", "v", "eps_t", "v_max", "want"),
    [
        # Best state 2 gains eps_t / 2 = 0.2, taken from state 0 (lowest v), which holds 0.5.
        ([0.5, 0.3, 0.2], [0.0, 1.0, 2.0], 0.4, None, [0.3, 0.3, 0.4]),
        # delta = min(0.3, 1 - 0.7) = 0.3: all 0.1 of state 0, then 0.2 of state 1.
        ([0.1, 0.2, 0.7], [0.0, 1.0, 2.0], 0.6, None, [0.0, 0.0, 1.0]),
        # delta capped by what the others hold: min(0.5, 1 - 0.8) = 0.2.
        ([0.1, 0.1, 0.8], [0.0, 1.0, 2.0], 1.0, None, [0.0, 0.0, 1.0]),
        # Tie at the top (states 0 and 2): the highest index, 2, is the best; 0.1 from state 1.
        ([0.2, 0.5, 0.3], [1.0, 0.0, 1.0], 0.2, None, [0.2, 0.4, 0.4]),
        # Tie at the bottom (states 0 and 1): the lowest index is emptied first, 0.3 then 0.1.
        ([0.3, 0.3, 0.4], [0.0, 0.0, 1.0], 0.8, None, [0.0, 0.2, 0.8]),
        # The best state already holds everything: nothing moves, even at eps_t = 2.
        ([0.0, 0.0, 1.0], [0.0, 1.0, 2.0], 2.0, None, [0.0, 0.0, 1.0]),
        # V_MAX state (value 10 >= max v) gains eps_t / 2 = 0.25, taken from state 0.
        ([0.5, 0.5], [0.0, 1.0], 0.5, 10.0, [0.25, 0.5, 0.25]),
        # v_max = 0.5 < max v = 1: state 1 is the best, the V_MAX state stays empty.
        ([0.5, 0.5], [0.0, 1.0], 0.5, 0.5, [0.25, 0.75, 0.0]),
    ],
)
def test_hand_computed_transitions(p_hat, v, eps_t, v_max, want):
    """Each case's derivation is the comment above it; the value is ``want @ v``."""
    for method in ("sort-numpy", "sort"):
        got = optimistic_transition(p_hat, v, eps_t, v_max=v_max, method=method)
        np.testing.assert_allclose(got, want, rtol=0, atol=ATOL)
    v_full = v if v_max is None else [*v, v_max]
    np.testing.assert_allclose(
        optimistic_expectation(p_hat, v, eps_t, v_max=v_max), np.dot(want, v_full), atol=ATOL
    )


def test_hand_computed_pessimistic_transition():
    """``[0.5, 0.3, 0.2]``, ``v = [0, 1, 2]``, ``eps_t = 0.4``: the worst state 0 gains 0.2,
    all of it taken from the best state 2; value ``0.7 - 0.2 * 2 = 0.3``."""
    p = pessimistic_transition([0.5, 0.3, 0.2], [0.0, 1.0, 2.0], 0.4)
    np.testing.assert_allclose(p, [0.7, 0.3, 0.0], atol=ATOL)
    np.testing.assert_allclose(pessimistic_expectation([0.5, 0.3, 0.2], [0, 1, 2], 0.4), 0.3)


def test_pessimistic_v_min_state_receives_the_mass():
    """``v_min = -1 <= min v``: the absorbing low state gains 0.25, taken from state 1."""
    p = pessimistic_transition([0.5, 0.5], [0.0, 1.0], 0.5, v_min=-1.0)
    np.testing.assert_allclose(p, [0.5, 0.25, 0.25], atol=ATOL)


# ---------------------------------------------------------------- bad input

GOOD = {"p_hat": [[0.5, 0.5], [0.2, 0.8]], "v": [0.0, 1.0], "eps_t": 0.1}
BAD = [
    ({"p_hat": [[0.5, np.nan], [0.2, 0.8]]}, ValueError, r"p_hat\[0, 1\] = nan is not finite"),
    ({"p_hat": [[1.5, -0.5], [0.2, 0.8]]}, ValueError, r"p_hat\[0, 1\] = -0.5 is negative"),
    ({"p_hat": [[0.5, 0.5], [0.25, 0.5]]}, ValueError, r"row p_hat\[1\] sums to 0.75, expected"),
    ({"p_hat": "rows"}, TypeError, r"p_hat must be numeric"),
    ({"p_hat": 1.0}, ValueError, r"p_hat must have at least one axis"),
    ({"v": [0.0, np.inf]}, ValueError, r"v\[1\] = inf is not finite"),
    ({"v": [0.0, 1.0, 2.0]}, ValueError, r"shape of v is \(3,\)"),
    ({"v": 1.0}, ValueError, r"shape of v is \(\)"),
    ({"eps_t": 2.5}, ValueError, r"eps_t = 2.5 is outside \[0.0, 2.0\]"),
    ({"eps_t": -0.1}, ValueError, r"eps_t = -0.1 is outside"),
    ({"eps_t": [0.1, 0.2, 0.3]}, ValueError, r"eps_t \(3,\)"),
    ({"method": "simplex"}, ValueError, r"method must be one of .* got 'simplex'"),
    ({"v_max": [1.0, 2.0]}, ValueError, r"v_max must be a scalar"),
    ({"v_max": np.nan}, ValueError, r"v_max = nan is not finite"),
]


@pytest.mark.parametrize("method", ["sort-numpy", "sort", "highs"])
@pytest.mark.parametrize(("change", "exc", "match"), BAD)
@pytest.mark.parametrize("func", [optimistic_expectation, optimistic_transition])
def test_bad_input_raises_naming_the_argument(func, change, exc, match, method):
    kwargs = {**GOOD, "method": method, **change}
    with pytest.raises(exc, match=match):
        func(kwargs.pop("p_hat"), kwargs.pop("v"), kwargs.pop("eps_t"), **kwargs)


@pytest.mark.parametrize(
    ("p_hat", "v", "eps_t", "match"),
    [
        (sp.csr_matrix([[0.5, 0.5], [0.25, 0.5]]), [0, 1], 0.1, r"row p_hat\[1\] sums to 0.75"),
        (sp.csr_matrix([[1.5, -0.5], [0.2, 0.8]]), [0.0, 1.0], 0.1, r"p_hat\[0, 1\] = -0.5"),
        (sp.csr_matrix([[0.5, 0.5]]), [[0.0, 1.0]], 0.1, r"v must have shape \(S,\)"),
        (sp.csr_matrix([[0.5, 0.5]]), [0.0, 1.0], [0.1, 0.2], r"eps_t \(2,\)"),
    ],
)
@pytest.mark.parametrize("method", ["sort-numpy", "sort"])
def test_bad_sparse_input_raises_naming_the_argument(p_hat, v, eps_t, match, method):
    for func in (optimistic_expectation, optimistic_transition):
        with pytest.raises(ValueError, match=match):
            func(p_hat, v, eps_t, method=method)


def test_pessimistic_names_v_min():
    with pytest.raises(ValueError, match="v_min must be a scalar"):
        pessimistic_expectation([0.5, 0.5], [0.0, 1.0], 0.1, v_min=[1.0, 2.0])


def test_failed_lp_raises_naming_the_row(monkeypatch):
    import scipy.optimize

    class Failed:
        status, message, x = 2, "The problem is infeasible.", None

    real = scipy.optimize.linprog
    calls = []

    def fail_second(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs) if len(calls) == 1 else Failed()

    monkeypatch.setattr(scipy.optimize, "linprog", fail_second)
    with pytest.raises(RuntimeError, match=r"row p_hat\[0, 1\].*status 2"):
        optimistic_expectation(np.full((1, 2, 2), 0.5), [0.0, 1.0], 0.1, method="highs")


# ---------------------------------------------------------------- the bench command


def _bench_in_a_fresh_process(tmp_path, only: str) -> tuple[int, str, dict]:
    """``simlemma bench --quick --only ONLY --json F`` in its own interpreter: the exit status,
    standard output and the JSON report.

    Not ``main()`` in this process: the solver section collects garbage before every timed
    call (``bench_solvers._time_interleaved``), and late in the suite this process holds
    millions of objects, so each collection walks all of them (measured: the quick bench took
    2.5x-3.7x its own time in-process; ``gc.freeze()`` removes the difference)."""
    out = tmp_path / "bench.json"
    proc = subprocess.run(
        [sys.executable, "-m", "simlemma_app", "bench", "--quick", "--only", only, "--json",
         str(out)],
        capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"},
    )  # fmt: skip
    assert "Traceback" not in proc.stderr, proc.stderr
    return proc.returncode, proc.stdout, json.loads(out.read_text())


def test_bench_quick_runs_and_writes_json(tmp_path):
    """Checks the command runs and reports every case; timings are not asserted."""
    # every section but deep, which has its own test below
    only = "dense,sparse,planning,solve,explore,commands,threads"
    code, text, report = _bench_in_a_fresh_process(tmp_path, only)
    assert {"machine", "cases", "targets"} <= set(report)
    # --quick fails only for a target it measured at full size (the RiverSwim plan is one)
    full_size_failed = [t for t in report["targets"] if t["pass"] is False and t["full_size"]]
    assert code == (1 if full_size_failed else 0)
    assert "PASS" in text or "FAIL" in text


def test_bench_quick_reports_the_deep_targets(tmp_path):
    """The deep section measures its six targets (timings are not asserted), among them the
    CFN ratio against the bare networks' ceiling; the SB3 one is SKIP when
    stable-baselines3 is not installed."""
    pytest.importorskip("torch")
    code, _, report = _bench_in_a_fresh_process(tmp_path, "deep")
    assert code == 0
    targets = [t["target"] for t in report["targets"]]
    assert len(targets) == 6
    assert any("steps/s" in t for t in targets) and any("knownness" in t for t in targets)
    assert any("bare networks' ratio" in t for t in targets)
    sb3 = next(t for t in report["targets"] if "stable-baselines3" in t["target"])
    assert (sb3["pass"] is None) == (importlib.util.find_spec("stable_baselines3") is None)


def test_cvxpy_oracle_at_radius_zero_returns_the_estimate_itself():
    """The L1 ball of radius 0 is the single point p_hat: no interior point tolerance leaks in
    (Clarabel alone returned 5e-9 instead of 0 on this row)."""
    p_hat = np.array([[2.28571428e-09, 1.0 - 2.28571428e-09, 0.0, 0.0]])
    v = np.array([0.0, 0.0, 2.0, 0.0])
    np.testing.assert_array_equal(
        optimistic_transition(p_hat, v, 0.0, method="cvxpy"), p_hat
    )
    assert optimistic_expectation(p_hat, v, 0.0, method="cvxpy")[0] == 0.0
