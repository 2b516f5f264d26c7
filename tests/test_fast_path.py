"""The fast path: compiled kernels, one validation per solve, and the numpy fallback.

* the serial and parallel variants of each kernel are separate compiled functions with their
  own caches, and give bitwise identical results;
* a small input runs in the same order of time as a fresh compile of the same kernel (the
  cache-collision bug made the cached kernel thousands of times slower);
* solves validate once: the fixed-point loops and the agents never call the public,
  validating functions inside their loops;
* without numba (``SIMLEMMA_NO_NUMBA=1``, or numba missing) every path runs in numpy and
  agrees with the compiled one to rounding.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time

import numpy as np
import pytest
import scipy.sparse as sp

import tabular
from tabular import _validation, iteration, optimistic
from tabular.agents import make_agent
from tabular.backups import optimistic_value_iteration
from tabular.robust import worst_case_evaluate

numba = pytest.importorskip("numba")
from tabular import _kernels as K  # noqa: E402


def _rows(rng, N, S):
    p = rng.dirichlet(np.full(S, 0.5), N)
    p[rng.random((N, S)) < 0.3] = 0.0
    p[:, 0] += 1.0 - p.sum(1)
    p = np.abs(p)
    return p / p.sum(1, keepdims=True)


# ---------------------------------------------------------------- serial and parallel variants


@pytest.mark.parametrize("seed", range(4))
def test_parallel_dense_kernels_equal_serial_bitwise(seed):
    rng = np.random.default_rng(seed)
    N, S = 97, 53
    p = _rows(rng, N, S)
    v = np.round(rng.uniform(0, 5, S), 1)  # ties
    order = np.argsort(v, kind="stable")
    vs = v[order]
    half = rng.uniform(0, 1, N)
    half[::7] = 0.0
    outs = []
    for n_chunks in (None, 3, 16):
        out, bad = np.empty(N), np.zeros(N, np.bool_)
        args = (p, v, vs, order, S - 1, float(vs[-1]), half, out, bad)
        if n_chunks is None:
            K.dense_expectation(*args, 0, N)
        else:
            K.dense_expectation_par(*args, n_chunks)
        tr = np.zeros((N, S))
        targs = (p, order, S - 1, int(order[-1]), half, tr)
        if n_chunks is None:
            K.dense_transition(*targs, 0, N)
        else:
            K.dense_transition_par(*targs, n_chunks)
        outs.append((out.copy(), tr.copy()))
    for out, tr in outs[1:]:
        np.testing.assert_array_equal(out, outs[0][0])
        np.testing.assert_array_equal(tr, outs[0][1])


@pytest.mark.parametrize("seed", range(4))
def test_parallel_sparse_kernel_equals_serial_bitwise(seed):
    rng = np.random.default_rng(seed)
    N, S = 200, 80
    dense = _rows(rng, N, S)
    dense[rng.random((N, S)) < 0.8] = 0.0
    dense[:, 1] += 1.0 - dense.sum(1)
    dense = np.abs(dense)
    dense /= dense.sum(1, keepdims=True)
    dense[5] = 1.0 / S  # a long row (argsorted branch)
    P = sp.csr_matrix(dense)
    v = np.round(rng.uniform(0, 5, S), 1)
    half = rng.uniform(0, 1, N)
    b = optimistic._best_index(v)
    res = []
    for n_chunks in (None, 2, 7):
        out, bad = np.empty(N), np.zeros(N, np.bool_)
        args = (P.indptr, P.indices, P.data, v, b, float(v[b]), half, 1.0, out, bad)
        if n_chunks is None:
            K.sparse_expectation(*args, 0, N)
        else:
            K.sparse_expectation_par(*args, n_chunks)
        res.append(out)
    for out in res[1:]:
        np.testing.assert_array_equal(out, res[0])
    ref = optimistic.optimistic_expectation(P, v, 2 * half, method="sort-numpy")
    np.testing.assert_allclose(res[0], ref, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("k", [1, 2, 3, K.SPARSE_DUAL, K.SPARSE_DUAL + 1, K.SPARSE_SHORT,
                               K.SPARSE_SHORT + 1])
def test_each_sparse_row_branch_equals_the_numpy_walk(k):
    """Rows of ``k`` successors take the dual (``k <= SPARSE_DUAL``), selection or argsort
    branch of the kernel; each must give the numpy walk's value, with ties, explicit zeros, the
    best state inside and outside the row, and radii from 0 to past the walked mass."""
    rng = np.random.default_rng(k)
    N, S = 300, 60
    cols = np.array([rng.choice(S, k, replace=False) for _ in range(N)])
    w = rng.exponential(size=(N, k))
    w[rng.random((N, k)) < 0.15] = 0.0  # explicit zeros stay in the CSR structure
    w[:, 0] += 1e-3
    w /= w.sum(1, keepdims=True)
    P = sp.csr_matrix((w.ravel(), cols.ravel(), np.arange(0, N * k + 1, k)), shape=(N, S))
    v = np.round(rng.uniform(0, 3, S), 1)  # many ties
    eps = rng.uniform(0, 2, N)
    eps[::9], eps[1::9], eps[2::9] = 0.0, 2.0, 1e-9
    for v_max in (None, float(v.max()) + 0.5):
        got = optimistic.optimistic_expectation(P, v, eps, method="sort-numba", v_max=v_max)
        ref = optimistic.optimistic_expectation(P, v, eps, method="sort-numpy", v_max=v_max)
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12)
        assert np.all(got >= P @ v - 1e-12)  # the gain is never negative


def test_the_dual_of_the_lowest_mass_equals_the_walk():
    """``_lowest_mass_value`` (the dual of the walk) against the sorted walk itself."""
    rng = np.random.default_rng(0)
    for _ in range(200):
        m = int(rng.integers(1, 13))
        key = np.round(rng.uniform(-2, 2, m), 1)
        mass = rng.exponential(size=m) * (rng.random(m) > 0.2)
        if mass.sum() == 0:
            mass[0] = 1.0
        rem = float(rng.uniform(0, mass.sum()))
        left, walk = rem, 0.0
        for i in np.argsort(key, kind="stable"):
            take = min(mass[i], left)
            walk += take * key[i]
            left -= take
        got = K._lowest_mass_value(np.concatenate([key, [9.0]]), np.concatenate([mass, [5.0]]),
                                   np.uint64(m), rem)  # the slot past m is never read
        assert got == pytest.approx(walk, abs=1e-12)


def test_serial_and_parallel_variants_are_distinct_cached_functions():
    for name, (serial, parallel) in K.KERNELS.items():
        assert serial is not parallel, name
        assert serial.py_func is not parallel.py_func, name
        assert serial.targetoptions.get("parallel", False) is False, name
        assert parallel.targetoptions.get("parallel") is True, name
        # Distinct functions get distinct on-disk cache entries (keyed by qualname and line).
        assert serial.py_func.__qualname__ != parallel.py_func.__qualname__, name


def test_small_input_kernel_runs_in_the_time_of_a_fresh_compile():
    """The issue's reproduction: 12 rows of 6 states. A generous factor (20x) so it cannot
    flake; the cache-collision bug made the cached kernel ~4000x slower."""
    rng = np.random.default_rng(0)
    p = rng.dirichlet(np.ones(6), 12)
    v = np.random.default_rng(1).random(6)
    order = np.argsort(v, kind="stable")
    fresh = numba.njit(K.dense_expectation.py_func)

    def args():
        return (p, v, v[order], order, 5, float(v[order[-1]]), np.full(12, 0.05),
                np.empty(12), np.zeros(12, np.bool_), 0, 12)  # fmt: skip

    def per_call(f):
        f(*args())
        best = np.inf
        for _ in range(5):
            a = [args() for _ in range(200)]
            t0 = time.perf_counter()
            for x in a:
                f(*x)
            best = min(best, (time.perf_counter() - t0) / 200)
        return best

    cached, compiled = per_call(K.dense_expectation), per_call(fresh)
    assert cached <= 20 * compiled + 2e-6, (cached, compiled)


def test_small_inputs_never_run_in_parallel():
    assert K.chunks(K.CALIBRATE_FROM - 1, 10_000) == 1
    assert K.chunks(10**9, 1) == 1


def test_parallel_threshold_from_the_environment(tmp_path):
    code = (
        "from tabular import _kernels as K; "
        "print(K.parallel_min(), K.chunks(1 << 20, 1000) > 1, K.chunks(1 << 16, 1000))"
    )
    env = {**os.environ, K.PARALLEL_ENV: str(1 << 18), "NUMBA_NUM_THREADS": "2"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.split()  # fmt: skip
    assert out == [str(1 << 18), "True", "1"]


def test_parallel_threshold_env_must_be_an_integer():
    code = "from tabular import _kernels as K; K.parallel_min()"
    env = {**os.environ, K.PARALLEL_ENV: "lots"}
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert res.returncode != 0
    assert K.PARALLEL_ENV in res.stderr and "'lots'" in res.stderr


def test_break_even_measurement_reports_sizes_and_times():
    start = K.CALIBRATE_FROM.bit_length() - 1
    size, rows = K.measure_break_even(max_log2=start + 1, repeat=2)
    if K.n_threads() < 2:
        assert size == K.NEVER and rows == []
    else:
        assert [r[0] for r in rows] == [1 << start, 1 << (start + 1)]
        assert all(ts > 0 and tp > 0 for _, ts, tp in rows)
        assert size in (K.NEVER, 1 << start, 1 << (start + 1))


# ---------------------------------------------------------------- validate once per solve


def _random_model(seed, S=7, A=3):
    rng = np.random.default_rng(seed)
    P = _rows(rng, S * A, S).reshape(S, A, S)
    R = rng.random((S, A))
    visited = rng.random((S, A)) < 0.8
    visited[0, 0] = True
    return P, R, visited, rng


SOLVES = {
    "empirical": dict(method="empirical", v_max=12.0),
    "mbie": dict(method="mbie", eps_t=0.4, eps_r=0.05, v_max=12.0),
    "mbie-sl": dict(method="mbie", eps_t=0.4, v_max=12.0, vmax_state=False),
    "mbie-clip": dict(method="mbie", eps_t=0.4, v_max=12.0, clip=True),
    "mbie-eb": dict(method="mbie-eb", bonus=0.3, v_max=12.0),
    "vmi": dict(method="vmi", weight=0.2, v_max=12.0),
    "distributional-mbie": dict(method="distributional-mbie", eps_t=0.4, v_max=12.0),
}


def _count_calls(monkeypatch, module, name):
    calls = []
    original = getattr(module, name)

    def counting(*a, **k):
        calls.append(1)
        return original(*a, **k)

    monkeypatch.setattr(module, name, counting)
    return calls


@pytest.mark.parametrize("name", sorted(SOLVES))
def test_optimistic_value_iteration_validates_once(monkeypatch, name):
    P, R, visited, _ = _random_model(1)
    plans = _count_calls(monkeypatch, optimistic, "_plan")
    rows = _count_calls(monkeypatch, _validation, "check_distribution_rows")
    res = optimistic_value_iteration((P, R, visited), 0.9, tol=1e-9, **SOLVES[name])
    assert res.iterations > 5
    assert plans == []  # the public optimistic_* functions are never called in the loop
    assert len(rows) <= 1  # the model's rows are checked once, at the boundary


@pytest.mark.parametrize("agent", ["mbie", "mbie-eb", "vmi", "rmax", "ucrl2"])
def test_agents_plan_without_revalidating(monkeypatch, agent):
    P, R, _, rng = _random_model(2)
    ag = make_agent(agent, 7, 3, 0.9, 1.0, seed=0)
    plans = _count_calls(monkeypatch, optimistic, "_plan")
    rows = _count_calls(monkeypatch, _validation, "check_distribution_rows")
    s = 0
    for _ in range(50):
        a = ag.act(s)
        s_next = int(rng.choice(7, p=P[s, a]))
        ag.observe(s, a, float(R[s, a]), s_next)
        s = s_next
    assert ag.stats()["plans"] > 0
    assert plans == [] and rows == []


# ---------------------------------------------------------------- numpy fallback


def _fallback_and_compiled(fn, monkeypatch):
    compiled = fn()
    with monkeypatch.context() as m:
        m.setattr(optimistic, "_KERNELS", None)
        m.setattr(optimistic, "_KERNELS_TRIED", True)
        assert not optimistic.numba_available()
        fallback = fn()
    return compiled, fallback


@pytest.mark.parametrize("name", sorted(SOLVES))
def test_fallback_solves_agree_with_compiled(monkeypatch, name):
    P, R, visited, _ = _random_model(3)
    c, f = _fallback_and_compiled(
        lambda: optimistic_value_iteration((P, R, visited), 0.9, tol=1e-10, **SOLVES[name]),
        monkeypatch,
    )
    np.testing.assert_allclose(f.v, c.v, rtol=0, atol=1e-9)
    np.testing.assert_allclose(f.q, c.q, rtol=0, atol=1e-9)
    assert abs(f.iterations - c.iterations) <= 1


def test_fallback_value_iteration_and_robust_agree(monkeypatch):
    P, R, _, _ = _random_model(4)
    mdp = tabular.MDP(P, R, 0.95)
    c, f = _fallback_and_compiled(lambda: tabular.value_iteration(mdp, tol=1e-10), monkeypatch)
    np.testing.assert_allclose(f.v, c.v, rtol=0, atol=1e-9)
    pi = c.policy
    c, f = _fallback_and_compiled(
        lambda: worst_case_evaluate(mdp, pi, 0.3, 0.05, r_max=1.0), monkeypatch
    )
    np.testing.assert_allclose(f.v_upper, c.v_upper, rtol=0, atol=1e-8)
    np.testing.assert_allclose(f.v_lower, c.v_lower, rtol=0, atol=1e-8)


@pytest.mark.parametrize("agent", ["mbie", "mbie-eb", "vmi", "rmax", "ucrl2"])
def test_fallback_agents_act_identically(monkeypatch, agent):
    P, R, _, _ = _random_model(5)

    def run():
        rng = np.random.default_rng(9)
        ag = make_agent(agent, 7, 3, 0.9, 1.0, seed=0)
        s, actions = 0, []
        for _ in range(80):
            a = ag.act(s)
            actions.append(a)
            s_next = int(rng.choice(7, p=P[s, a]))
            ag.observe(s, a, float(R[s, a]), s_next)
            s = s_next
        return np.array(actions), ag.q.copy()

    (ac, qc), (af, qf) = _fallback_and_compiled(run, monkeypatch)
    np.testing.assert_array_equal(af, ac)
    np.testing.assert_allclose(qf, qc, rtol=0, atol=1e-6)


@pytest.mark.parametrize("kind", ["linear", "mbie"])
def test_compiled_fixed_point_equals_numpy_loop(kind):
    P, R, visited, rng = _random_model(6, S=9, A=2)
    N = 18
    backup = iteration.Backup(
        kind, P.reshape(N, 9), R.reshape(N), 0.9, 9, 2,
        w=rng.uniform(0, 0.5, N) if kind == "linear" else None,
        half=rng.uniform(0, 0.5, N) if kind == "mbie" else None,
        v_extra=11.0, fixed=~visited.reshape(N), fixed_value=11.0, clip=10.5,
    )  # fmt: skip
    v0 = rng.uniform(0, 3, 9)
    c = iteration.iterate(backup, v0, 1e-10, 10_000, "test")
    f = iteration.iterate(backup, v0, 1e-10, 10_000, "test", use_numba=False)
    np.testing.assert_allclose(c[0], f[0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(c[1], f[1], rtol=0, atol=1e-9)
    assert abs(c[2] - f[2]) <= 1


def test_compiled_fixed_point_raises_like_the_numpy_loop():
    P, R, _, _ = _random_model(7)
    backup = iteration.Backup("linear", P.reshape(21, 7), R.reshape(21), 0.99, 7, 3)
    for use in (True, False):
        with pytest.raises(RuntimeError, match="did not converge: after max_iter = 3"):
            iteration.iterate(backup, np.zeros(7), 1e-12, 3, "test", use_numba=use)
    huge = iteration.Backup("linear", P.reshape(21, 7), np.full(21, 1e308), 0.99, 7, 3)
    for use in (True, False):
        with np.errstate(over="ignore"), pytest.raises(FloatingPointError, match="non-finite"):
            iteration.iterate(huge, np.zeros(7), 1e-12, 100, "test", use_numba=use)


def test_numba_can_be_disabled_by_the_environment():
    code = (
        "import numpy as np, tabular; from tabular import optimistic as O; "
        "print(O.numba_available(), float(O.optimistic_expectation([0.5, 0.3, 0.2], "
        "[0.0, 1.0, 2.0], 0.4)))"
    )
    env = {**os.environ, optimistic.NO_NUMBA_ENV: "1"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.split()  # fmt: skip
    assert out == ["False", "1.1"]
    with pytest.raises(subprocess.CalledProcessError):
        subprocess.run(
            [sys.executable, "-c", "from tabular import optimistic as O; "
             "O.optimistic_expectation([1.0], [1.0], 0.1, method='sort-numba')"],
            env=env, capture_output=True, check=True,
        )  # fmt: skip


_EVERY_KERNEL = """
import numpy as np, scipy.sparse as sp, tabular
from tabular import _kernels as K, optimistic as O
from tabular.agents import make_agent
rng = np.random.default_rng(0)
P = rng.dirichlet(np.ones(5), (5, 2)); R = rng.random((5, 2)); m = tabular.MDP(P, R, 0.9)
out = [tabular.value_iteration(m).v.sum(), tabular.q_from_v(m, np.ones(5)).sum()]
out.append(tabular.backups.optimistic_value_iteration(m, method="mbie", eps_t=0.3).v.sum())
ag = make_agent("ucrl2", 5, 2, 0.9, 1.0, seed=0)
s = 0
for _ in range(30):
    a = ag.act(s); s2 = int(rng.integers(5)); ag.observe(s, a, 0.5, s2); s = s2
out.append(ag.q.sum())
big = rng.dirichlet(np.ones(512), 2048)
v = rng.random(512)
out.append(O.optimistic_expectation(big, v, 0.3).sum())
out.append(O.optimistic_transition(big, v, 0.3).sum())
out.append(O.optimistic_expectation(sp.csr_matrix(big), v, 0.3).sum())
print(" ".join(repr(float(x)) for x in out))
"""


def test_kernels_compile_then_load_from_a_fresh_cache(tmp_path):
    """Every kernel, serial and parallel, compiled into an empty cache and then loaded from it
    by a second process (numba segfaults when a cached function calls a parallel one: the
    parallel drivers are uncached and only called from Python)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path), K.PARALLEL_ENV: str(1 << 20)}
    runs = [
        subprocess.run([sys.executable, "-c", _EVERY_KERNEL], env=env, capture_output=True,
                       text=True, timeout=600)  # fmt: skip
        for _ in range(2)
    ]
    for r in runs:
        assert r.returncode == 0, r.stderr[-2000:]
    assert runs[0].stdout == runs[1].stdout
    assert any(tmp_path.rglob("*.nbi"))
