"""Certified planners: :func:`tabular.solve` against pymdptoolbox, to the same certified error.

Models. Random dense MDPs, ``A = 4``: rows ``P[s, a]`` Dirichlet(1), renormalised until every
row sum is within ``10 * eps`` of 1 (pymdptoolbox's stochasticity check); rewards uniform in
``[0, 1]``, so ``V_MAX = 1 / (1 - gamma)`` (20 and 100). ``S = 100, 1000, 3000`` (quick:
``100, 300``), ``gamma = 0.95, 0.99``, one fixed seed.

Common target. Every timed answer is certified to the same *fixed absolute* sup-norm error
:data:`TOL` ``= 1e-6`` (that is ``5e-8 V_MAX`` at 0.95 and ``1e-8 V_MAX`` at 0.99), and every
reported error is measured against the reference :math:`V^*` (:func:`tabular.policy_iteration`,
exact value of an optimal policy; its own certificate is reported).

The peers (pymdptoolbox, installed with ``pip install --no-deps pymdptoolbox``; if it is not
importable every peer row and target is reported as skipped):

* ``ValueIteration`` stops on a *span* test, ``span(V_k - V_{k-1}) < eps (1 - gamma) / gamma``,
  which is not a sup-norm certificate: on these models it stops after a handful of iterations
  with a sup-norm error of 10-80 (the native rows, a finding, not timings to compare). For the
  timing its span test is disabled (``epsilon = 1e-300``) and it runs exactly the number of
  iterations its own iterates need until the sup-norm certificate
  ``gamma / (1 - gamma) ||V_k - V_{k-1}||_inf <= TOL`` holds. That count is found by one
  monitored run (``mdptoolbox.util.getSpan`` wrapped to report a zero span at the first
  certified iterate, so the toolbox's own loop stops there); the timed runs are unmodified
  with ``max_iter`` set to the count. A monitored run longer than :data:`LONG` seconds is itself
  the single timed run (its extra ``O(S)`` check per iteration is below 0.1% of an ``O(A S^2)``
  iteration at those sizes).
* ``PolicyIteration`` (matrix evaluation): its answer is the exact value of its last policy,
  certified here by its residual, ``||T V - V||_inf / (1 - gamma)``.
* ``PolicyIterationModified`` at ``epsilon = TOL`` and ``max_iter = 10000`` (each partial
  evaluation then runs to its own epsilon test instead of 10 sweeps): certified by its residual
  when that is at most ``TOL``, reported as not certified otherwise. Its defaults
  (``epsilon = 0.01``, 10 sweeps) are reported as a native row.

Timing. ``time.perf_counter`` around the solve only: model records and peer objects are built
outside the timer (both sides validate their input there; pymdptoolbox's constructors also do
its iteration-bound estimate or first greedy step, which is left out in its favour). One
warm-up call of every method of a case, then ``repeat`` rounds that time each method once in
turn, each timed call right after an untimed call of the same method (interleaved, so a burst
of load on the shared machine hits all methods alike, and warm whatever ran before it; the
garbage collector is off during a timed call). ``seconds`` is the best, ``median_seconds`` the
median. A method whose warm-up call took more than :data:`LONG` seconds keeps that single
timing (numba's kernels are compiled or loaded by a warm-up on a small model at the start, so
no timed call includes compilation).

BLAS threads. :mod:`tabular.certified` runs serial numba kernels; pymdptoolbox runs on numpy's
OpenBLAS. On a shared two-core machine OpenBLAS's default threading can be many times slower
than one thread (measured once here, while another job held the second core: 25x for the
``(S, S)`` matrix-vector products of value iteration at ``S = 1000``; at other times two threads
were 20% faster), which would make the comparison depend on the neighbours. So every method
that calls BLAS (each pymdptoolbox method and tabular's ``"pi"``) is timed with the thread
count, 1 or numpy's default, that a probe found faster for it (the probe: one call, or 20
iterations of value iteration for the methods built on its matrix-vector product); the row's
``blas_threads`` says which. The numba methods run with BLAS pinned to 1 thread (they do not
call it). Without a way to set OpenBLAS's threads (:func:`blas_threads`), everything runs at
the default and the rows say ``"default"``. The 1-minute load average before and after is part
of the report: the machine is shared, so the timings are measurements for the record, not
assertions.
"""

from __future__ import annotations

import contextlib
import gc
import math
import os
import statistics
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: Common certified sup-norm error of every timed answer (absolute).
TOL = 1e-6

#: The tight tolerance of the second pass: what policy iteration's answer (the exact value of
#: its policy) matches, so that a peer's policy iteration and ours are compared on equal terms.
TIGHT_TOL = 1e-10

#: Both answers of the tight pass must be this close to the reference ``V*`` (sup norm).
TIGHT_ERROR = 1e-9

#: Methods of :func:`tabular.solve` that are timed ("vi" only up to :data:`VI_MAX_STATES`).
OURS = ("auto", "mpi", "vi-bounds", "pi", "vi")

#: Largest ``S`` at which tabular's plain value iteration is timed (it does the same backups as
#: pymdptoolbox's value iteration, about a minute per run at ``S = 3000``, ``gamma = 0.99``).
VI_MAX_STATES = 1000

#: Calls longer than this (seconds) are timed once.
LONG = 2.0

#: Speed-up targets.
TARGETS = {"speedup": 10.0, "target_S": 1000, "target_gamma": 0.99, "tight_speedup": 3.0}

_A = 4
_SEED = 0


# --------------------------------------------------------------------------------------------
# BLAS threads (OpenBLAS, through ctypes; threadpoolctl is not a dependency)
# --------------------------------------------------------------------------------------------

_OPENBLAS: Any = None


def _openblas() -> tuple[Any, Any] | None:
    """``(get_num_threads, set_num_threads)`` of the OpenBLAS numpy is linked with, or
    ``None`` when it cannot be found."""
    global _OPENBLAS
    if _OPENBLAS is None:
        import ctypes
        import glob

        _OPENBLAS = False
        root = os.path.dirname(np.__file__)
        paths = glob.glob(os.path.join(root, os.pardir, "numpy.libs", "*openblas*"))
        paths += glob.glob(os.path.join(root, ".dylibs", "*openblas*"))
        names = [
            ("scipy_openblas_get_num_threads64_", "scipy_openblas_set_num_threads64_"),
            ("scipy_openblas_get_num_threads", "scipy_openblas_set_num_threads"),
            ("openblas_get_num_threads64_", "openblas_set_num_threads64_"),
            ("openblas_get_num_threads", "openblas_set_num_threads"),
        ]
        for path in paths:
            try:
                lib = ctypes.CDLL(path)
            except OSError:
                continue
            for get, put in names:
                if hasattr(lib, get) and hasattr(lib, put):
                    getattr(lib, put).argtypes = [ctypes.c_int]
                    _OPENBLAS = (getattr(lib, get), getattr(lib, put))
                    break
            if _OPENBLAS:
                break
    return _OPENBLAS or None


@contextlib.contextmanager
def blas_threads(n: int | None) -> Iterator[str]:
    """Run the block with OpenBLAS at ``n`` threads (``None``: numpy's default); yields the
    setting as a label (``"1"``, ``"default (2)"``, or ``"default"`` when not controllable)."""
    handle = _openblas()
    if handle is None:
        yield "default"
        return
    get, put = handle
    before = int(get())
    default = _DEFAULT_THREADS if _DEFAULT_THREADS else before
    put(default if n is None else n)
    try:
        yield f"default ({default})" if n is None else str(n)
    finally:
        put(before)


#: numpy's default OpenBLAS threads, read at import.
_DEFAULT_THREADS = int(_openblas()[0]()) if _openblas() else 0


def _faster_threads(probe: Callable[[], Any]) -> tuple[int | None, dict[str, float]]:
    """Run ``probe`` three times at 1 thread and at the default, interleaved; return the
    faster setting by best time (``1`` or ``None``) and the best times."""
    if _openblas() is None or _DEFAULT_THREADS <= 1:
        return (None if _openblas() is None else 1), {}
    out: dict[str, float] = {}
    for _ in range(3):
        for n in (1, None):
            with blas_threads(n) as label:
                t0 = time.perf_counter()
                probe()
                out[label] = min(out.get(label, math.inf), time.perf_counter() - t0)
    return (1 if out["1"] <= min(out.values()) else None), out


# --------------------------------------------------------------------------------------------
# Models and references
# --------------------------------------------------------------------------------------------


def dense_model(S: int, A: int = _A, seed: int = _SEED) -> tuple[np.ndarray, np.ndarray]:
    """``P (S, A, S)`` with Dirichlet(1) rows whose numpy row sums are within ``10 eps`` of 1,
    and ``R (S, A)`` uniform in ``[0, 1]``."""
    rng = np.random.default_rng(seed)
    P = rng.dirichlet(np.ones(S), size=(S, A))
    R = rng.uniform(0.0, 1.0, (S, A))
    tol = 10 * np.spacing(1.0)
    for _ in range(10):
        P /= P.sum(axis=-1, keepdims=True)
        err = P.sum(axis=-1) - 1.0
        bad = np.abs(err) > tol
        if not np.any(bad):
            return P, R
        # Put the residual of the bad rows on their largest entry.
        idx = np.nonzero(bad)
        top = P[idx].argmax(axis=-1)
        P[idx + (top,)] -= err[idx]
    raise RuntimeError(f"could not normalise the rows of a {S}-state model to 10 eps")


def _certificate(mdp, v: np.ndarray) -> float:
    """Residual certificate ``||T v - v||_inf / (1 - gamma)`` of any ``v``."""
    import tabular

    tv = tabular.bellman_optimality_backup(mdp, v)
    return float(np.max(np.abs(tv - v))) / (1.0 - mdp.gamma)


# --------------------------------------------------------------------------------------------
# Timing
# --------------------------------------------------------------------------------------------


@dataclass
class _Contestant:
    """One timed method of a case: ``call(make())`` under BLAS at ``threads`` (``make`` is
    untimed), and ``report(out)`` turning its last output into ``(iterations, v, certificate,
    note)``."""

    name: str
    make: Callable[[], Any]
    call: Callable[[Any], Any]
    report: Callable[[Any], tuple[Any, Any, Any, str]]
    threads: int | None = 1
    times: list[float] = field(default_factory=list)
    out: Any = None
    label: str = "-"

    def once(self) -> float:
        """One timed call, with the garbage collector disabled during it (as :mod:`timeit`
        does)."""
        obj = self.make()
        enabled = gc.isenabled()
        gc.disable()
        try:
            with blas_threads(self.threads) as self.label:
                t0 = time.perf_counter()
                self.out = self.call(obj)
                return time.perf_counter() - t0
        finally:
            if enabled:
                gc.enable()


#: Seconds of idle time before each contestant's calls (see :func:`_time_interleaved`).
SETTLE = 0.2


def _time_interleaved(contestants: list[_Contestant], repeat: int) -> None:
    """One warm-up call of each contestant, then ``repeat`` rounds in which every contestant in
    turn makes an untimed call and a timed one (interleaved, so a burst of load on the shared
    machine hits all of them alike; the untimed call puts each timed call in the same warm
    state, whatever ran before it). A contestant whose warm-up took more than :data:`LONG`
    seconds keeps that single timing."""
    rounds = []
    for c in contestants:
        first = c.once()
        if first > LONG:
            c.times = [first]
        else:
            rounds.append(c)
    for _ in range(repeat):
        for c in rounds:
            gc.collect()
            # OpenBLAS's idle threads busy-wait for about 0.1 s after a threaded call before
            # they sleep; a call timed inside that window shares the cores with them (its own
            # threads, numba's or BLAS's, then wait). Let them settle first.
            time.sleep(SETTLE)
            c.once()
            c.times.append(c.once())


@contextlib.contextmanager
def _certified_stop(gamma: float, tol: float, record: dict[str, float]) -> Iterator[None]:
    """Make pymdptoolbox's value iteration stop at its first sup-norm-certified iterate.

    Its loop computes ``getSpan(V_k - V_{k-1})`` once per iteration and stops when that is
    below ``thresh``; the wrapper returns the true span, or ``0.0`` (below any positive
    ``thresh``) at the first ``k`` with ``gamma / (1 - gamma) ||V_k - V_{k-1}||_inf <= tol``,
    and records that certificate.
    """
    import mdptoolbox.util as util

    original = util.getSpan
    factor = gamma / (1.0 - gamma)

    def span(W):
        cert = factor * float(np.max(np.abs(W)))
        if cert <= tol:
            record["certificate"] = cert
            return 0.0
        return original(W)

    util.getSpan = span
    try:
        yield
    finally:
        util.getSpan = original


def _peer_module() -> Any:
    try:
        import mdptoolbox.mdp as mm
    except ImportError:
        return None
    return mm


#: Improvement steps after which a modified policy iteration run is abandoned (its outer loop
#: has no cap of its own and stops only on its span test).
PIM_MAX_IMPROVEMENTS = 10_000


def _guarded_pim(mm: Any) -> type:
    """``PolicyIterationModified`` that raises ``RuntimeError`` after
    :data:`PIM_MAX_IMPROVEMENTS` improvement steps (one Python counter per step)."""

    class GuardedPIM(mm.PolicyIterationModified):
        def _bellmanOperator(self, V=None):
            self._steps = getattr(self, "_steps", 0) + 1
            if self._steps > PIM_MAX_IMPROVEMENTS:
                raise RuntimeError(
                    f"PolicyIterationModified did not stop within {PIM_MAX_IMPROVEMENTS} "
                    "improvement steps"
                )
            return super()._bellmanOperator(V)

    return GuardedPIM


# --------------------------------------------------------------------------------------------
# The run
# --------------------------------------------------------------------------------------------


def _warm_up() -> None:
    """Compile or load every numba kernel the timed calls use (and the serial/parallel
    break-even of :mod:`tabular._kernels`), on a small model, before any timing."""
    import tabular

    P, R = dense_model(100, _A, seed=1)
    mdp = tabular.MDP(P, R, 0.95)
    for method in OURS:
        tabular.solve(mdp, tol=TOL, method=method)
    tabular.policy_iteration(mdp)


def _row(
    S, gamma, method, times, iterations, error, certificate, note="", threads="-", tol=TOL
) -> dict[str, Any]:
    rows = S * _A
    sec = min(times) if times else float("nan")
    return {
        "case": f"dense gamma={gamma:g}",
        "S": S,
        "A": _A,
        "gamma": gamma,
        "rows": rows,
        "method": method,
        "seconds": sec,
        "median_seconds": statistics.median(times) if times else float("nan"),
        "runs": len(times),
        "per_row_us": 1e6 * sec / rows,
        "iterations": iterations,
        "error": error,
        "certificate": certificate,
        "certified": bool(certificate is not None and certificate <= tol),
        "tol": tol,
        "blas_threads": threads,
        "note": note,
    }


def _sup_error(v: Any, v_star: np.ndarray) -> float:
    return float(np.max(np.abs(np.asarray(v, dtype=np.float64) - v_star)))


def _backups_note(mdp) -> str:
    """Whether ``tabular.solve``'s compiled backups on ``mdp`` run in parallel chunks in this
    process (``"; backups ran in parallel ..."`` or ``"; backups ran serially ..."``), from the
    break-even in use after the timed calls: they split into chunks only when the model's
    ``S * A * S`` entries reach it (``tabular._kernels.chunks``), and a process whose
    measurement found none times the serial kernels. Empty without numba."""
    from tabular.optimistic import numba_available

    if not numba_available():
        return ""
    from .bench import _parallel_note

    S, A = mdp.n_states, mdp.n_actions
    return "; backups " + _parallel_note(S * A * S, S * A)[1]


def _ours(mdp, v_star: np.ndarray) -> list[_Contestant]:
    """Every method of :func:`tabular.solve` on one model."""
    import tabular

    out = []
    for method in OURS:
        if method == "vi" and mdp.n_states > VI_MAX_STATES:
            continue

        def call(m, method=method):
            return tabular.solve(m, tol=TOL, method=method)

        def report(res, method=method):
            work = f"{res.backups} backups, {res.sweeps} sweeps, {res.evaluations} LU"
            note = f"route {res.method}: {work}{_backups_note(mdp)}" if method == "auto" else work
            return res.iterations, res.v, res.error_bound, note

        threads = _faster_threads(lambda call=call: call(mdp))[0] if method == "pi" else 1
        out.append(_Contestant(f"tabular.solve {method}", lambda: mdp, call, report, threads))
    return out


def _peers(
    mm: Any, mdp, Pt: np.ndarray, R: np.ndarray, v_star: np.ndarray, repeat: int
) -> tuple[list[_Contestant], list[dict[str, Any]], list[str]]:
    """pymdptoolbox on one model: the timed contestants (value iteration to the certified
    error when its run is short, policy iteration, modified policy iteration), and the rows
    measured once (native stops; value iteration when its monitored run is long)."""
    S, g = mdp.n_states, mdp.gamma
    rows, findings = [], []

    def make_vi(n_iter: int) -> Any:
        o = mm.ValueIteration(Pt, R, g, epsilon=1e-300)  # span test never triggers
        o.max_iter = n_iter
        return o

    vi_threads, probe = _faster_threads(lambda: make_vi(20).run())
    if probe:
        per_it = ", ".join(f"{k} threads {1e3 * t / 20:.3g} ms" for k, t in probe.items())
        findings.append(
            f"S={S}, gamma={g:g}: pymdptoolbox value iteration per iteration, BLAS at {per_it}"
        )
    for eps in (0.01, TOL):
        c = _Contestant(
            "",
            lambda eps=eps: mm.ValueIteration(Pt, R, g, epsilon=eps),
            lambda o: o.run() or o,
            None,
            vi_threads,
        )
        t = c.once()
        e = _sup_error(c.out.V, v_star)
        name = f"pymdptoolbox ValueIteration native stop (epsilon={eps:g})"
        note = f"span test, NOT a certificate: sup-norm error {e:.3g}"
        rows.append(_row(S, g, name, [t], c.out.iter, e, None, note, c.label))
        findings.append(
            f"S={S}, gamma={g:g}: pymdptoolbox ValueIteration(epsilon={eps:g}) stops after "
            f"{c.out.iter} iterations with sup-norm error {e:.3g} against V*"
        )

    # Value iteration to the certified error: the count from one monitored run.
    record: dict[str, float] = {}

    def monitored(o):
        with _certified_stop(g, TOL, record):
            o.run()
        return o

    mon = _Contestant("", lambda: make_vi(10**7), monitored, None, vi_threads)
    t_monitored = mon.once()
    n_vi = mon.out.iter
    cert = record.get("certificate")
    name = "pymdptoolbox ValueIteration to certified error"
    note = f"gamma/(1-gamma)||V_k - V_k-1|| <= {TOL:g} first at k={n_vi}; "
    contestants = []
    if t_monitored > LONG:
        note += f"timed: the monitored run (> {LONG:g} s)"
        err = _sup_error(mon.out.V, v_star)
        rows.append(_row(S, g, name, [t_monitored], n_vi, err, cert, note, mon.label))
    else:
        note += f"timed unmodified with max_iter={n_vi}"

        def report_vi(o):
            if o.iter != n_vi:
                raise RuntimeError(
                    f"pymdptoolbox ValueIteration ran {o.iter} iterations, not {n_vi}"
                )
            return n_vi, o.V, cert, note

        contestants.append(
            _Contestant(name, lambda: make_vi(n_vi), lambda o: o.run() or o, report_vi, vi_threads)
        )

    def make_pi():
        return mm.PolicyIteration(Pt, R, g)

    def report_pi(o):
        v = np.array(o.V)
        return (
            o.iter,
            v,
            _certificate(mdp, v),
            "exact value of its last policy, certified by its residual",
        )

    pi_threads = _faster_threads(lambda: make_pi().run())[0]
    contestants.append(
        _Contestant(
            "pymdptoolbox PolicyIteration", make_pi, lambda o: o.run() or o, report_pi, pi_threads
        )
    )

    PIM = _guarded_pim(mm)
    c = _Contestant("", lambda: PIM(Pt, R, g), lambda o: o.run() or o, None, vi_threads)
    t = c.once()
    e = _sup_error(c.out.V, v_star)
    rows.append(
        _row(
            S,
            g,
            "pymdptoolbox PolicyIterationModified native (defaults)",
            [t],
            c.out.iter,
            e,
            _certificate(mdp, np.array(c.out.V)),
            "epsilon=0.01, 10 sweeps: span test",
            c.label,
        )
    )
    findings.append(
        f"S={S}, gamma={g:g}: pymdptoolbox PolicyIterationModified (defaults) stops after "
        f"{c.out.iter} improvements with sup-norm error {e:.3g} against V*"
    )

    def report_pim(o):
        v = np.array(o.V)
        cert = _certificate(mdp, v)
        if cert <= TOL:
            note = "max_iter=10000 sweeps per evaluation; certified by its residual"
        else:
            note = f"NOT certified: residual certificate {cert:.3g} > {TOL:g}"
        return o.iter, v, cert, note

    contestants.append(
        _Contestant(
            f"pymdptoolbox PolicyIterationModified (epsilon={TOL:g})",
            lambda: PIM(Pt, R, g, epsilon=TOL, max_iter=10_000),
            lambda o: o.run() or o,
            report_pim,
            vi_threads,
        )
    )
    return contestants, rows, findings


def _bench_case(mm: Any, mdp, Pt, R, v_star, repeat) -> tuple[list[dict[str, Any]], list[str]]:
    """Every row of one model: tabular's methods and pymdptoolbox's, timed interleaved."""
    S, g = mdp.n_states, mdp.gamma
    contestants = _ours(mdp, v_star)
    rows: list[dict[str, Any]] = []
    findings: list[str] = []
    if mm is None:
        rows.append(
            _row(
                S,
                g,
                "pymdptoolbox (all methods)",
                [],
                None,
                None,
                None,
                "skipped: pymdptoolbox is not importable",
            )
        )
    else:
        peers, rows, findings = _peers(mm, mdp, Pt, R, v_star, repeat)
        contestants += peers
    _time_interleaved(contestants, repeat)
    timed = []
    for c in contestants:
        iterations, v, cert, note = c.report(c.out)
        err = _sup_error(v, v_star)
        timed.append(_row(S, g, c.name, c.times, iterations, err, cert, note, c.label))
    return timed + rows, findings


def _tight_case(mm: Any, mdp, Pt, v_star, repeat) -> list[dict[str, Any]]:
    """The tight pass of one model: ``tabular.solve`` (auto) at :data:`TIGHT_TOL` against
    pymdptoolbox's policy iteration (its best method there: the exact value of its last
    policy), timed interleaved; empty without pymdptoolbox."""
    import tabular

    if mm is None:
        return []
    S, g = mdp.n_states, mdp.gamma

    def report_ours(res):
        work = f"{res.backups} backups, {res.sweeps} sweeps, {res.evaluations} LU"
        return res.iterations, res.v, res.error_bound, f"route {res.method}: {work}" + \
            _backups_note(mdp)

    def report_pi(o):
        v = np.array(o.V)
        return o.iter, v, _certificate(mdp, v), "exact value of its last policy"

    ours = _Contestant(f"tabular.solve auto (tol={TIGHT_TOL:g})", lambda: mdp,
                       lambda m: tabular.solve(m, tol=TIGHT_TOL), report_ours)  # fmt: skip
    def make_pi():
        return mm.PolicyIteration(Pt, mdp.R, g)

    threads = _faster_threads(lambda: make_pi().run())[0]
    peer = _Contestant(f"pymdptoolbox PolicyIteration (tol={TIGHT_TOL:g})", make_pi,
                       lambda o: o.run() or o, report_pi, threads)  # fmt: skip
    _time_interleaved([ours, peer], repeat)
    rows = []
    for c in (ours, peer):
        iterations, v, cert, note = c.report(c.out)
        err = _sup_error(v, v_star)
        rows.append(_row(S, g, c.name, c.times, iterations, err, cert, note, c.label,
                         tol=TIGHT_TOL))  # fmt: skip
    return rows


#: Which timed rows the targets compare.
_KEYS = {
    "tabular.solve auto": "ours auto",
    "pymdptoolbox ValueIteration to certified error": "peer vi",
    "pymdptoolbox PolicyIteration": "peer pi",
    f"pymdptoolbox PolicyIterationModified (epsilon={TOL:g})": "peer pim",
}


def run(quick: bool = False, repeat: int = 3) -> dict[str, Any]:
    """Benchmark every case; returns ``{"cases", "targets", "findings", "settings", "machine"}``.

    ``cases`` rows have ``case, S, A, rows, method, seconds, median_seconds, per_row_us, note``
    (as :func:`simlemma_app.commands.bench.run`) plus ``gamma``, ``runs``, ``iterations``,
    ``error`` (measured sup-norm error against the reference ``V*``), ``certificate`` (the
    certified bound of the answer, ``None`` for a stop that certifies nothing) and
    ``certified``. ``targets`` rows have ``target, measured, pass``; ``pass`` is ``None``
    (skipped) when pymdptoolbox is not importable.
    """
    import tabular

    from .machine import machine

    if isinstance(repeat, bool) or not isinstance(repeat, int) or repeat < 1:
        raise ValueError(f"repeat must be an integer >= 1, got {repeat!r}")
    sizes = (100, 300) if quick else (100, 1000, 3000)
    gammas = (0.95, 0.99)
    mm = _peer_module()
    load_before = os.getloadavg()
    t_start = time.perf_counter()
    _warm_up()
    cases: list[dict[str, Any]] = []
    findings: list[str] = []
    for S in sizes:
        P, R = dense_model(S)
        Pt = np.ascontiguousarray(P.transpose(1, 0, 2))  # pymdptoolbox's (A, S, S)
        for gamma in gammas:
            mdp = tabular.MDP(P, R, gamma)
            ref = tabular.policy_iteration(mdp)
            findings.append(
                f"S={S}, gamma={gamma:g}: reference V* by policy iteration, certified to "
                f"{ref.error_bound:.2g}"
            )
            rows, found = _bench_case(mm, mdp, Pt, R, ref.v, repeat)
            cases += rows + _tight_case(mm, mdp, Pt, ref.v, repeat)
            findings += found
    best = {
        (_KEYS[c["method"]], c["S"], c["gamma"]): c["seconds"]
        for c in cases
        if c["method"] in _KEYS and c["certified"] and c["runs"] > 0
    }
    targets = _targets(best, sizes, gammas, quick, mm is not None)
    targets += _tight_targets(cases, sizes, gammas, quick, mm is not None)
    return {
        "machine": machine(),
        "settings": {
            "quick": quick,
            "repeat": repeat,
            "tol": TOL,
            "tight_tol": TIGHT_TOL,
            "tol_kind": "absolute sup-norm error (rewards in [0, 1])",
            "sizes": list(sizes),
            "gammas": list(gammas),
            "A": _A,
            "long_call_seconds": LONG,
            "load_average_1min_before": load_before[0],
            "load_average_1min_after": os.getloadavg()[0],
            "wall_seconds": time.perf_counter() - t_start,
            "peer": "pymdptoolbox" if mm is not None else None,
            "blas_default_threads": _DEFAULT_THREADS or None,
            "blas_threads_controllable": _openblas() is not None,
        },
        "cases": cases,
        "targets": targets,
        "findings": findings,
    }


def _targets(best, sizes, gammas, quick: bool, have_peer: bool) -> list[dict[str, Any]]:
    from .._format import seconds

    k = TARGETS["speedup"]
    S_t = TARGETS["target_S"] if not quick else max(sizes)
    g_t = TARGETS["target_gamma"]
    where = f"S={S_t}, gamma={g_t:g}" + (" (quick: not the target size S=1000)" if quick else "")
    out = []

    def fastest_peer(S, gamma):
        peers = {
            m: best[m, S, gamma]
            for m in ("peer vi", "peer pi", "peer pim")
            if (m, S, gamma) in best
        }
        if not peers:
            return None, None
        name = min(peers, key=peers.get)
        return name, peers[name]

    if not have_peer:
        for t in (
            f">= {k:g}x faster than pymdptoolbox's fastest certified method, {where}",
            f">= {k:g}x faster than pymdptoolbox's value iteration, {where}",
            "never slower than pymdptoolbox at any size",
        ):
            out.append(
                {"target": t, "measured": "skipped (pymdptoolbox not importable)", "pass": None}
            )
        return out

    def speedup(peer_key, S, gamma) -> tuple[float, str]:
        ours = best.get(("ours auto", S, gamma))
        if peer_key is None or ours is None:
            return math.nan, "no certified run to compare"
        peer = best[peer_key, S, gamma]
        return peer / ours, f"{peer / ours:.1f}x ({seconds(peer)} vs {seconds(ours)})"

    name, _ = fastest_peer(S_t, g_t)
    ratio, text = speedup(name, S_t, g_t)
    out.append(
        {
            "target": f">= {k:g}x faster than pymdptoolbox's fastest certified method "
            f"({name[5:] if name else 'none certified'}), tabular.solve auto, {where}",
            "measured": text,
            "pass": bool(ratio >= k),
        }
    )
    ratio, text = speedup("peer vi" if ("peer vi", S_t, g_t) in best else None, S_t, g_t)
    out.append(
        {
            "target": f">= {k:g}x faster than pymdptoolbox's value iteration to the same "
            f"certified error, tabular.solve auto, {where}",
            "measured": text,
            "pass": bool(ratio >= k),
        }
    )
    ratios = []
    for S in sizes:
        for gamma in gammas:
            ratios.append((speedup(fastest_peer(S, gamma)[0], S, gamma)[0], S, gamma))
    worst = min(ratios, key=lambda x: -math.inf if math.isnan(x[0]) else x[0])
    out.append(
        {
            "target": "never slower than pymdptoolbox (its fastest certified method) at any "
            "size, tabular.solve auto",
            "measured": f"smallest speed-up {worst[0]:.1f}x at S={worst[1]}, gamma={worst[2]:g}",
            "pass": bool(worst[0] >= 1.0),
        }
    )
    return out


def _tight_targets(cases, sizes, gammas, quick: bool, have_peer: bool) -> list[dict[str, Any]]:
    """At :data:`TIGHT_TOL`: ``tabular.solve`` (auto) at least ``tight_speedup`` times faster
    than pymdptoolbox's policy iteration at every size and discount, both answers within
    :data:`TIGHT_ERROR` of ``V*``; one target per (S, gamma)."""
    from .._format import seconds

    k = TARGETS["tight_speedup"]
    out = []
    rows = {(c["method"].split(" (tol=")[0], c["S"], c["gamma"]): c for c in cases
            if c.get("tol") == TIGHT_TOL}  # fmt: skip
    for S in sizes:
        for gamma in gammas:
            text = (f">= {k:g}x faster than pymdptoolbox's policy iteration at tol = "
                    f"{TIGHT_TOL:g}, both within {TIGHT_ERROR:g} of V*, tabular.solve auto, "
                    f"S={S}, gamma={gamma:g}")  # fmt: skip
            if quick:
                text += " (quick)"
            if not have_peer:
                out.append({"target": text, "measured": "skipped (pymdptoolbox not "
                            "importable)", "pass": None})  # fmt: skip
                continue
            ours = rows[("tabular.solve auto", S, gamma)]
            peer = rows[("pymdptoolbox PolicyIteration", S, gamma)]
            ratio = peer["seconds"] / ours["seconds"]
            close = max(ours["error"], peer["error"]) <= TIGHT_ERROR
            out.append({
                "target": text,
                "measured": f"{ratio:.1f}x ({seconds(peer['seconds'])} vs "
                            f"{seconds(ours['seconds'])}; errors {ours['error']:.1e}, "
                            f"{peer['error']:.1e})",
                "pass": bool(ratio >= k and close and ours["certified"]),
            })  # fmt: skip
    return out


def _sci(x: float | None) -> str:
    """An error or certificate: two significant digits in scientific notation, the same
    format for the whole column (``3.5e-14``, ``1.0e-06``); ``-`` for none."""
    if x is None:
        return "-"
    return "0" if x == 0 else f"{x:.1e}"


def print_report(report: dict[str, Any]) -> None:
    """Print the cases, the findings and the targets (PASS / FAIL / SKIP)."""
    from .._format import seconds, table

    head = ["S", "gamma", "method", "best", "median", "runs", "iter", "error", "cert", "blas",
            "note"]  # fmt: skip
    rows = []
    for c in report["cases"]:
        rows.append(
            [
                f"{c['S']:,}",
                f"{c['gamma']:g}",
                c["method"],
                "-" if c["runs"] == 0 else seconds(c["seconds"]),
                "-" if c["runs"] == 0 else seconds(c["median_seconds"]),
                str(c["runs"]),
                "-" if c["iterations"] is None else str(c["iterations"]),
                _sci(c["error"]),
                _sci(c["certificate"]),
                c["blas_threads"],
                c["note"],
            ]
        )
    print(table(head, rows, align="rrlrrrrrrll"))
    print()
    for f in report["findings"]:
        print(f"finding: {f}")
    print()
    verdicts = [
        ["SKIP" if t["pass"] is None else ("PASS" if t["pass"] else "FAIL"), t["measured"],
         t["target"]]
        for t in report["targets"]
    ]  # fmt: skip
    print(table(["result", "measured", "target"], verdicts))
    s = report["settings"]
    print(
        f"\ncertified sup-norm error {s['tol']:g} ({s['tol_kind']}); best of {s['repeat']} after "
        f"a warm-up (calls over {s['long_call_seconds']:g} s timed once); load average "
        f"{s['load_average_1min_before']:.2f} before, {s['load_average_1min_after']:.2f} after; "
        f"wall {s['wall_seconds']:.0f} s"
    )
