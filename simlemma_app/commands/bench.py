"""``simlemma bench``: every performance target of the package, measured in one run.

Each case is timed best-of-k after a warm-up call (numba's compilation excluded) and reported
with its minimum and median; each target is a ratio against its floor or its peer, measured
side by side in the same run, with PASS or FAIL. The report records the machine, the load
average before and after, and the thread counts, because the machines are shared: a ratio
measured while other jobs ran is not the same measurement as one on an idle machine.

Cases:

* ``dense``: the optimistic backup over every (s, a) of a random dense model (Dirichlet(1)
  rows, V ~ U(0, 10), eps_t ~ U(0, 2)) through tabular.optimistic_expectation, with
  all numba threads, with one thread, and in pure numpy; against the plain backup
  np.einsum('sat,t->sa', P, V), which reads P once: the floor no backup can beat.
  Per-row LPs (HiGHS, cvxpy) are timed on a subset of rows and extrapolated.
* ``sparse``: the same on a CSR model with S = 100,000, A = 4 and ten successors per row,
  against the plain sparse product P @ V.
* ``planning``: one warm-started MBIE plan on RiverSwim (the agents' replanning step) against a
  plain value-iteration plan of the same model, tolerance and start, both through
  the package's public functions.
* ``explore``: the command 'simlemma explore --env riverswim --agents <all six> --steps 5000
  --seeds 20 --jobs 2' (wall time, and MBIE's time per step against Q-learning's).
* ``solve``: tabular.solve against pymdptoolbox, both to the same certified sup-norm error.
* ``commands``: 'simlemma check' (quick profile) and 'simlemma figures', wall time, reading
  the committed validation records as in the checkout; the figures also in an empty directory.
* ``threads``: the measured serial/parallel break-even of the compiled kernels.
* ``deep``: the deep-RL layer on one torch thread: plain DQN, DQN + CFN and stable-
  baselines3's DQN in steps per second, beside the bare torch networks of one
  4-step cycle (the ceiling of the CFN/plain ratio), the knownness query against
  10,000 points, the peak memory of a 100,000-step run
  (simlemma_app/commands/bench_deep.py).

--quick runs every case at a small size (a smoke test for CI; its targets are marked as not
at the target size). The numbers are measurements for the record, never assertions.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import scipy.sparse as sp

from .._format import markdown_table, table
from .._format import seconds as _seconds
from .machine import machine

#: Thresholds of the targets (ratios are measured / floor unless noted).
TARGETS = {
    "dense_threads": 1.1,  # dense optimistic backup, all threads, vs einsum, S=1000, A=4
    "dense_one_thread": 2.0,  # the same with one numba thread
    "highs_speedup": 1000.0,  # at least this much faster than per-row HiGHS, S=200
    "sparse": 2.0,  # sparse optimistic backup vs plain sparse P @ V, S=100,000
    "plan": 3.0,  # warm-started MBIE plan vs plain value-iteration plan, RiverSwim
    "explore_seconds": 60.0,  # the explore command, wall seconds
    "explore_step_ratio": 3.0,  # MBIE's time per step vs Q-learning's, same run
    "check_seconds": 60.0,  # simlemma check (quick profile), wall seconds
    "figures_seconds": 60.0,  # simlemma figures, wall seconds
}


def measure(fn: Callable[[], Any], k: int) -> tuple[float, float]:
    """``(best, median)`` wall time in seconds of ``k`` calls after one warm-up call."""
    fn()
    times = []
    for _ in range(k):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(min(times)), float(np.median(times))


def measure_pair(
    fa: Callable[[], Any], fb: Callable[[], Any], k: int
) -> tuple[tuple[float, float], tuple[float, float]]:
    """Time two functions A B A B ... (after a warm-up of each), so that both see the same
    machine state; ``((best_a, median_a), (best_b, median_b))``."""
    fa()
    fb()
    ta, tb = [], []
    for _ in range(k):
        t0 = time.perf_counter()
        fa()
        t1 = time.perf_counter()
        fb()
        t2 = time.perf_counter()
        ta.append(t1 - t0)
        tb.append(t2 - t1)
    return (min(ta), float(np.median(ta))), (min(tb), float(np.median(tb)))


def dense_model(S: int, A: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``P (S, A, S)`` with Dirichlet(1) rows, ``V`` uniform in ``[0, 10]``, ``eps_t``
    uniform in ``[0, 2]`` per ``(s, a)``."""
    rng = np.random.default_rng(seed)
    return (
        rng.dirichlet(np.ones(S), size=(S, A)),
        rng.uniform(0.0, 10.0, S),
        rng.uniform(0.0, 2.0, (S, A)),
    )


def sparse_model(S: int, A: int, k: int, seed: int = 0):
    """CSR ``(S * A, S)`` with ``k`` distinct successors per row (random masses), ``V`` and
    ``eps_t`` as in :func:`dense_model`."""
    rng = np.random.default_rng(seed)
    N = S * A
    steps = rng.integers(1, max(2, S // k), size=(N, k))
    cols = (rng.integers(0, S, size=(N, 1)) + np.cumsum(steps, axis=1)) % S
    w = rng.exponential(size=(N, k))
    w /= w.sum(axis=1, keepdims=True)
    P = sp.csr_matrix((w.ravel(), (np.repeat(np.arange(N), k), cols.ravel())), shape=(N, S))
    return P, rng.uniform(0.0, 10.0, S), rng.uniform(0.0, 2.0, N)


def _numba_threads() -> int | None:
    from tabular import optimistic

    if not optimistic.numba_available():
        return None
    import numba

    return int(numba.get_num_threads())


def _parallel_note(entries: int, n_rows: int) -> tuple[bool, str]:
    """Whether the compiled kernels run an input of ``entries`` entries in parallel chunks in
    this process, and a note saying so (or why they run serially), from the break-even this
    process measured (``tabular._kernels.chunks``; a transient load during that measurement can
    put it above the input, and the "threads" row then times the serial kernel)."""
    from tabular import _kernels as K

    if K.chunks(entries, n_rows) > 1:
        return True, f"ran in parallel (break-even {K.parallel_min():,} entries in this process)"
    if K.n_threads() < 2:
        return False, "ran serially (one numba thread)"
    if entries < K.CALIBRATE_FROM:
        return False, f"ran serially (below {K.CALIBRATE_FROM:,} entries)"
    return False, (f"ran serially: this process measured its break-even at "
                   f"{K.parallel_min():,} entries, above this input's {entries:,}")


class _OneThread:
    """Context: numba kernels run with one thread (``numba.set_num_threads(1)``)."""

    def __enter__(self) -> None:
        self.n = _numba_threads()
        if self.n is not None:
            import numba

            numba.set_num_threads(1)

    def __exit__(self, *exc: object) -> None:
        if self.n is not None:
            import numba

            numba.set_num_threads(self.n)


class _Report:
    def __init__(self) -> None:
        self.cases: list[dict[str, Any]] = []
        self.targets: list[dict[str, Any]] = []

    def case(self, case: str, S: int, A: int, method: str, t: tuple[float, float], rows: int,
             note: str = "") -> None:  # fmt: skip
        self.cases.append(
            {
                "case": case,
                "S": S,
                "A": A,
                "rows": rows,
                "method": method,
                "seconds": t[0],
                "median_seconds": t[1],
                "per_row_us": 1e6 * t[0] / max(rows, 1),
                "note": note,
            }
        )

    def target(self, text: str, measured: str, ok: bool, quick: bool = False) -> None:
        if quick:
            text += " (--quick: not the target size)"
        self.targets.append({"target": text, "measured": measured, "pass": bool(ok),
                             "full_size": not quick})  # fmt: skip

    def skip(self, text: str, why: str) -> None:
        """A target that could not be measured here (its peer is not installed): SKIP."""
        self.targets.append({"target": text, "measured": f"skipped ({why})", "pass": None,
                             "full_size": False})  # fmt: skip


# ------------------------------------------------------------------------------------- cases


def _dense(rep: _Report, quick: bool, k: int) -> None:
    from tabular.optimistic import numba_available, optimistic_expectation

    sizes = [(200, 4)] if quick else [(200, 4), (1000, 4)]
    big = sizes[-1][0]
    for S, A in sizes:
        P, V, E = dense_model(S, A)
        N = S * A

        def floor(P=P, V=V):
            return np.einsum("sat,t->sa", P, V)

        def optimistic(P=P, V=V, E=E, m="sort"):
            return optimistic_expectation(P, V, E, method=m)

        t_floor, t_opt = measure_pair(floor, optimistic, k)
        rep.case("dense", S, A, "einsum 'sat,t->sa' (the floor)", t_floor, N)
        threads = _numba_threads()
        label = f"optimistic_expectation, numba {threads} threads" if threads else "numpy"
        parallel, how = _parallel_note(N * S, N) if threads else (False, "")
        serial = bool(threads) and not parallel
        rep.case("dense", S, A, label, t_opt, N, "eps_t ~ U(0, 2)" + (f"; {how}" if how else ""))
        ratio = t_opt[0] / t_floor[0]
        ratio1 = None
        if numba_available():
            with _OneThread():
                t_floor1, t_one = measure_pair(floor, optimistic, k)
            rep.case("dense", S, A, "optimistic_expectation, numba 1 thread", t_one, N,
                     "eps_t ~ U(0, 2)")  # fmt: skip
            ratio1 = t_one[0] / t_floor1[0]
            t_np = measure(lambda P=P, V=V, E=E: optimistic(P, V, E, "sort-numpy"),
                           max(1, k // 3))  # fmt: skip
            rep.case("dense", S, A, "optimistic_expectation, numpy fallback", t_np, N,
                     "eps_t ~ U(0, 2)")  # fmt: skip
        if S == 200:
            for m, n in (("highs", 20 if quick else 100), ("cvxpy", 10 if quick else 30)):
                sub_p, sub_e = P.reshape(N, S)[:n], E.reshape(N)[:n]
                t = measure(lambda p=sub_p, e=sub_e, m=m, V=V: optimistic_expectation(
                    p, V, e, method=m), 1)  # fmt: skip
                per = (t[0] / n * N, t[1] / n * N)
                rep.case("dense", S, A, f"per-row LP ({m})", per, N,
                         f"extrapolated: {n} of {N} rows timed, x {N / n:g}")  # fmt: skip
                if m == "highs":
                    speedup = per[0] / t_opt[0]
                    rep.target(
                        f">= {TARGETS['highs_speedup']:g}x faster than per-row HiGHS, S=200",
                        f"{speedup:,.0f}x", speedup >= TARGETS["highs_speedup"],
                    )  # fmt: skip
        if S == big:
            rep.target(
                f"dense optimistic backup <= {TARGETS['dense_threads']:g}x the einsum floor, "
                f"S={S}, A=4, {threads or 0} threads",
                f"{ratio:.2f}x" + (" (ran serially)" if serial else ""),
                ratio <= TARGETS["dense_threads"], quick,
            )  # fmt: skip
            if ratio1 is not None:
                rep.target(
                    f"dense optimistic backup <= {TARGETS['dense_one_thread']:g}x the einsum "
                    f"floor with one thread, S={S}, A=4",
                    f"{ratio1:.2f}x", ratio1 <= TARGETS["dense_one_thread"], quick,
                )  # fmt: skip


def _sparse(rep: _Report, quick: bool, k: int) -> None:
    from tabular.optimistic import numba_available, optimistic_expectation

    S = 10_000 if quick else 100_000
    P, V, E = sparse_model(S, 4, 10)
    t_floor, t_opt = measure_pair(lambda: P @ V, lambda: optimistic_expectation(P, V, E), k)
    rep.case("sparse", S, 4, "P @ V (the floor)", t_floor, P.shape[0], "10 successors")
    threads = _numba_threads()
    label = f"optimistic_expectation, numba {threads} threads" if threads else "numpy"
    how = f"; {_parallel_note(P.nnz, P.shape[0])[1]}" if threads else ""
    rep.case("sparse", S, 4, label, t_opt, P.shape[0], f"10 successors{how}")
    if numba_available():
        with _OneThread():  # the floor is one thread (scipy); the kernel's own scaling
            t_floor1, t_one = measure_pair(lambda: P @ V, lambda: optimistic_expectation(P, V, E),
                                           k)  # fmt: skip
        rep.case("sparse", S, 4, "optimistic_expectation, numba 1 thread", t_one, P.shape[0],
                 f"10 successors; {t_one[0] / t_floor1[0]:.2f}x the floor beside it")
        t_np = measure(lambda: optimistic_expectation(P, V, E, method="sort-numpy"),
                       max(1, k // 3))  # fmt: skip
        rep.case("sparse", S, 4, "optimistic_expectation, numpy fallback", t_np, P.shape[0],
                 "10 successors")  # fmt: skip
    ratio = t_opt[0] / t_floor[0]
    rep.target(
        f"sparse optimistic backup <= {TARGETS['sparse']:g}x plain sparse P @ V, S={S:,}, "
        "A=4, 10 successors",
        f"{ratio:.2f}x", ratio <= TARGETS["sparse"], quick,
    )  # fmt: skip


def _riverswim_plan_inputs(steps: int):
    """An MBIE agent's empirical model after ``steps`` RiverSwim steps, its radii, its values
    before the last observation (the warm start) and its planning tolerance."""
    from tabular import explore
    from tabular.agents import make_agent
    from tabular.envs import make_env

    env = make_env("riverswim")
    params = explore.DEFAULT_AGENT_PARAMS["riverswim"]["mbie"]
    agent = make_agent("mbie", env.n_states, env.n_actions, env.model.gamma, env.r_max, seed=0,
                       **params)  # fmt: skip
    s, _ = env.reset(seed=0)
    for _ in range(steps):
        a = agent.act(s)
        v_warm = agent.q.max(axis=-1).copy()
        s_next, r, _, _, _ = env.step(a)
        agent.observe(s, a, r, s_next)
        s = s_next
    p_hat, r_hat, visited = agent.empirical()
    eps_t, eps_r = agent.radii()
    eps_r = np.minimum(r_hat + eps_r, agent.r_max) - r_hat
    return agent, (p_hat, r_hat, visited), eps_t, eps_r, v_warm


def _planning(rep: _Report, quick: bool, k: int) -> None:
    from tabular.backups import optimistic_value_iteration

    agent, model, eps_t, eps_r, v_warm = _riverswim_plan_inputs(500 if quick else 2000)
    g, vmax, tol = agent.gamma, agent.v_max, agent.tol * agent.v_max

    def mbie():
        return optimistic_value_iteration(model, g, method="mbie", eps_t=eps_t, eps_r=eps_r,
                                          v_max=vmax, vmax_state=False, tol=tol, v0=v_warm)

    def plain():
        return optimistic_value_iteration(model, g, method="empirical", v_max=vmax, tol=tol,
                                          v0=v_warm)  # fmt: skip

    reps = 20 * k
    t_plain, t_mbie = measure_pair(plain, mbie, reps)
    S, A = model[1].shape
    n_mbie, n_plain = mbie().iterations, plain().iterations
    rep.case("planning", S, A, "plain value-iteration plan (public)", t_plain, S * A,
             f"RiverSwim, warm start, {n_plain} backups")  # fmt: skip
    rep.case("planning", S, A, "MBIE plan (public)", t_mbie, S * A,
             f"RiverSwim, warm start, {n_mbie} backups")  # fmt: skip
    t_agent = measure(agent.plan, reps)
    rep.case("planning", S, A, "MBIE agent.plan() (validated once)", t_agent, S * A,
             "RiverSwim, the agents' replanning step")  # fmt: skip
    ratio = t_mbie[0] / t_plain[0]
    rep.target(
        f"warm-started MBIE plan <= {TARGETS['plan']:g}x a plain value-iteration plan, "
        "RiverSwim, same tolerance and start",
        f"{ratio:.2f}x", ratio <= TARGETS["plan"],
    )  # fmt: skip


def _simlemma(*args: str) -> list[str]:
    return [sys.executable, "-c", "from simlemma_app.cli import main; raise SystemExit(main())",
            *args]  # fmt: skip


def _run_command(argv: list[str], cwd: str) -> float:
    """Wall time of ``argv`` run in ``cwd``, its validation records kept in ``cwd/results``."""
    from deep.validate.runner import RESULTS_ENV

    env = {**os.environ, RESULTS_ENV: str(Path(cwd) / "results")}
    t0 = time.perf_counter()
    subprocess.run(argv, cwd=cwd, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL, env=env)  # fmt: skip
    return time.perf_counter() - t0


def _explore(rep: _Report, quick: bool) -> None:
    steps, seeds = (500, 2) if quick else (5000, 20)
    agents = "mbie,mbie-eb,vmi,rmax,ucrl2,qlearning"
    with tempfile.TemporaryDirectory() as tmp:
        argv = _simlemma("explore", "--env", "riverswim", "--agents", agents, "--steps",
                         str(steps), "--seeds", str(seeds), "--jobs", "2", "--out", "out",
                         "--timings", "timings.json", "--no-progress")  # fmt: skip
        wall = _run_command(argv, tmp)
        per_step: dict[str, float] = {}
        for run_name, seconds in json.loads(Path(tmp, "timings.json").read_text()).items():
            name = run_name.split("__seed")[0]
            per_step[name] = per_step.get(name, 0.0) + seconds / (steps * seeds)
    rep.case("explore", 6, 2, "simlemma explore, 6 agents", (wall, wall), seeds * 6,
             f"{seeds} seeds x {steps} steps, --jobs 2; rows = runs")  # fmt: skip
    for name in agents.split(","):
        t = per_step.get(name, float("nan"))
        rep.case("explore", 6, 2, f"{name} time per step", (t, t), 1, "mean over the seeds")
    rep.target(
        f"explore riverswim, 6 agents x {seeds} seeds x {steps} steps, --jobs 2, under "
        f"{TARGETS['explore_seconds']:g} s",
        f"{wall:.1f} s", wall < TARGETS["explore_seconds"], quick,
    )  # fmt: skip
    ratio = per_step["mbie"] / per_step["qlearning"]
    rep.target(
        f"MBIE time per step <= {TARGETS['explore_step_ratio']:g}x Q-learning's, same run",
        f"{ratio:.2f}x", ratio <= TARGETS["explore_step_ratio"], quick,
    )  # fmt: skip


#: The source checkout this module runs from (``results/validate`` there holds the committed
#: full-profile validation records; an installed package has none).
_CHECKOUT = Path(__file__).resolve().parents[2]


def _stage_committed_records(cwd: str) -> list[str]:
    """Copy the checkout's committed full-profile validation records into
    ``cwd/results/validate``, so that a command run in ``cwd`` reads them as it does in the
    checkout, and the checkout itself is never written; returns the experiments copied (none
    for an installed package)."""
    names = []
    for full in sorted(_CHECKOUT.glob("results/validate/*/full")):
        if (full / "summary.json").is_file():
            shutil.copytree(full, Path(cwd, "results", "validate", full.parent.name, "full"))
            names.append(full.parent.name)
    return names


def _commands(rep: _Report, quick: bool) -> None:
    """Both commands as a user runs them in the checkout: the measured claims and the
    ``validate-*`` figures read the committed full-profile records (copied into a temporary
    directory, nothing is trained). At full size, ``simlemma figures`` is also timed in an
    empty directory, where each ``validate-*`` figure first trains its experiment's quick
    profile (a row without a target)."""
    with tempfile.TemporaryDirectory() as tmp:
        staged = _stage_committed_records(tmp)
        records = (f"the committed full records of {len(staged)} experiments" if staged else
                   "no committed records in this installation")  # fmt: skip
        check = _simlemma("check", "--jobs", "2", "--no-report")
        if quick:
            check += ["--only", "thm-1,thm-2"]
        label = "simlemma check --jobs 2" + (" --only thm-1,thm-2" if quick else "")
        # The first run solves every proof step (z3, sympy) and caches the outcomes
        # (tmp/results/proof-cache); a later run reads them. Both are reported; the target is
        # the later one, the command as a user reruns it.
        cold = _run_command(check, tmp)
        rep.case("commands", 0, 0, label + ", first run", (cold, cold), 1,
                 f"quick profile, wall time; proof steps solved; {records}")  # fmt: skip
        t = _run_command(check, tmp)
        rep.case("commands", 0, 0, label, (t, t), 1,
                 f"quick profile, wall time; proof steps cached; {records}")  # fmt: skip
        rep.target(f"simlemma check (quick profile, validation records stored) <= "
                   f"{TARGETS['check_seconds']:g} s", f"{t:.1f} s (first run {cold:.1f} s)",
                   t <= TARGETS["check_seconds"], quick)  # fmt: skip
        figures = _simlemma("figures", "--out", "figs")
        if quick:
            figures += ["--only", "figure-4-2"]
        t = _run_command(figures, tmp)
        rep.case("commands", 0, 0, "simlemma figures" + (" --only figure-4-2" if quick else ""),
                 (t, t), 1, f"wall time; {records}")  # fmt: skip
    empty = None
    if not quick:
        with tempfile.TemporaryDirectory() as tmp:
            empty = _run_command(_simlemma("figures", "--out", "figs"), tmp)
        rep.case("commands", 0, 0, "simlemma figures, in an empty directory", (empty, empty), 1,
                 "wall time; trains the quick profile of each validate-* figure's experiment")
    shown = f"{t:.1f} s" + ("" if empty is None else f" ({empty:.1f} s in an empty directory)")
    rep.target(f"simlemma figures <= {TARGETS['figures_seconds']:g} s (validation records "
               "stored)", shown, t <= TARGETS["figures_seconds"], quick)  # fmt: skip


def _solvers(rep: _Report, quick: bool, k: int) -> None:
    try:
        from . import bench_solvers
    except ImportError:  # pragma: no cover - the module ships with the package
        return
    res = bench_solvers.run(quick=quick, repeat=max(1, min(k, 5)))
    for c in res["cases"]:
        c.setdefault("median_seconds", c["seconds"])
        rep.cases.append(c)
    rep.targets.extend({**t, "full_size": not quick} for t in res["targets"])


def _threads(rep: _Report) -> dict[str, Any]:
    from tabular import optimistic

    K = optimistic._load_kernels()
    if K is None:
        return {"break_even_entries": None, "measurements": []}
    size, rows = K.measure_break_even()
    for n, ts, tp in rows:
        rep.case("threads", 512, 0, "dense kernel serial / parallel", (ts, ts), n // 512,
                 f"{n:,} entries; parallel {tp * 1e3:.3g} ms")  # fmt: skip
    return {"break_even_entries": None if size == K.NEVER else size,
            "in_use_entries": K.parallel_min(), "measurements": rows}  # fmt: skip


def _deep(rep: _Report, quick: bool, k: int) -> None:
    import importlib.util

    if importlib.util.find_spec("torch") is None:
        rep.case("deep", 0, 0, "skipped: torch is not installed", (float("nan"),) * 2, 0,
                 'pip install -e ".[deep]"')  # fmt: skip
        return
    from . import bench_deep

    bench_deep.run(rep, quick, k)


SECTIONS = ("dense", "sparse", "planning", "solve", "explore", "commands", "threads", "deep")


def run(quick: bool = False, repeat: int | None = None, only: list[str] | None = None,
        on_section: Callable[[dict[str, Any]], None] | None = None) -> dict[str, Any]:
    """Run the benchmark; returns ``{"machine", "settings", "cases", "targets", "threads",
    "sections"}``. ``on_section``, when given, is called as each section finishes with its
    entry of ``sections``: ``{"section", "seconds", "targets", "failed", "load_average"}``
    (so that a slow machine shows progress as it goes)."""
    k = repeat or (3 if quick else 7)
    chosen = list(SECTIONS) if only is None else only
    info = machine()
    rep = _Report()
    threads: dict[str, Any] = {}
    sections: list[dict[str, Any]] = []
    for name in chosen:
        t0, n0 = time.perf_counter(), len(rep.targets)
        threads = _section(name, rep, quick, k) or threads
        new = rep.targets[n0:]
        entry = {"section": name, "seconds": time.perf_counter() - t0, "targets": len(new),
                 "failed": sum(t["pass"] is False for t in new),
                 "load_average": list(os.getloadavg())}  # fmt: skip
        sections.append(entry)
        if on_section is not None:
            on_section(entry)
    info["load_average_end"] = list(os.getloadavg())
    from tabular import optimistic

    if optimistic.numba_available():
        import numba

        info["numba_threading_layer"] = numba.threading_layer()
    return {
        "machine": info,
        "settings": {"quick": quick, "best_of": k, "sections": chosen},
        "cases": rep.cases,
        "targets": rep.targets,
        "threads": threads,
        "sections": sections,
    }


def _section(name: str, rep: _Report, quick: bool, k: int) -> dict[str, Any] | None:
    """Run one section; the threads section returns its break-even table."""
    if name == "threads":
        return _threads(rep)
    runs: dict[str, Callable[[], None]] = {
        "dense": lambda: _dense(rep, quick, k), "sparse": lambda: _sparse(rep, quick, k),
        "planning": lambda: _planning(rep, quick, k), "solve": lambda: _solvers(rep, quick, k),
        "explore": lambda: _explore(rep, quick), "commands": lambda: _commands(rep, quick),
        "deep": lambda: _deep(rep, quick, k),
    }  # fmt: skip
    runs[name]()
    return None


# ------------------------------------------------------------------------------------ output


def _fmt_seconds(s: float) -> str:
    return _seconds(s)


def table_rows(report: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    head = ["case", "S", "A", "method", "best", "median", "note"]
    rows = [
        [
            c["case"],
            f"{c['S']:,}" if c["S"] else "-",
            str(c["A"]) if c["A"] else "-",
            c["method"],
            _fmt_seconds(c["seconds"]),
            _fmt_seconds(c.get("median_seconds", c["seconds"])),
            c["note"],
        ]
        for c in report["cases"]
    ]
    return head, rows


#: Alignment of the columns of :func:`table_rows` (numbers to the right).
_ALIGN = "lrrlrrl"


def _verdict(t: dict[str, Any]) -> str:
    return "SKIP" if t["pass"] is None else ("PASS" if t["pass"] else "FAIL")


def machine_line(report: dict[str, Any]) -> str:
    m = report["machine"]
    numba = (
        f"numba {m['numba']} ({m['numba_threads']} threads, {m['numba_threading_layer']} layer)"
        if m["numba"]
        else "no numba"
    )
    la0 = ", ".join(f"{x:.2f}" for x in m["load_average_start"])
    la1 = ", ".join(f"{x:.2f}" for x in m.get("load_average_end", m["load_average_start"]))
    return (
        f"{m['platform']}, {m['processor']}, {m['cpu_count']} CPUs; python {m['python']}, "
        f"numpy {m['numpy']}, scipy {m['scipy']}, {numba}, cvxpy {m['cvxpy']}; "
        f"load average {la0} at the start, {la1} at the end"
    )


def to_markdown(report: dict[str, Any]) -> str:
    lines = [markdown_table(["target", "measured", "result"],
                            [[t["target"], t["measured"], _verdict(t)] for t in report["targets"]])]
    head, rows = table_rows(report)
    lines += ["", markdown_table(head, rows, align=_ALIGN)]
    s = report["settings"]
    lines += ["", f"Machine: {machine_line(report)}. Best and median of {s['best_of']} after a "
              "warm-up."]  # fmt: skip
    return "\n".join(lines) + "\n"


def print_report(report: dict[str, Any]) -> None:
    head, rows = table_rows(report)
    print(table(head, rows, align=_ALIGN))
    print()
    print(table(["result", "measured", "target"],
                [[_verdict(t), t["measured"], t["target"]] for t in report["targets"]],
                ))  # fmt: skip
    s = report["settings"]
    print(f"\nmachine: {machine_line(report)}")
    print(
        f"best and median of {s['best_of']} timed calls after a warm-up (numba JIT excluded); "
        "ratios are measured side by side (A B A B) in this run; LP rows are timed on a subset "
        "and extrapolated (see note); validation of the inputs is included in every "
        "public-function timing."
    )


def cmd_bench(args: argparse.Namespace) -> int:
    from simlemma_app.cli import UsageError, names_option, output_file
    from tabular.sweep import write_atomic

    if args.repeat is not None and args.repeat < 1:
        raise UsageError(f"--repeat must be >= 1, got {args.repeat}")
    # an empty or comma-only value is refused (it used to run every section)
    only = names_option(args.only, "--only", list(SECTIONS), "section", "simlemma bench --help")
    for path, option in ((args.json, "--json"), (args.markdown, "--markdown")):
        if path:
            output_file(path, option)  # before the (long) run, not after it
    report = run(quick=args.quick, repeat=args.repeat, only=only, on_section=_progress_line)
    print_report(report)
    if args.json:
        write_atomic(args.json, json.dumps(report, indent=2) + "\n")
    if args.markdown:
        write_atomic(args.markdown, to_markdown(report))
    # exit 1 only for a target measured at its full size (--quick marks its own as not)
    return int(any(t["pass"] is False and t["full_size"] for t in report["targets"]))


def _progress_line(entry: dict[str, Any]) -> None:
    """One line on stderr as a section finishes: its time, its verdicts, the load average."""
    verdicts = (f"{entry['targets']} target{'s' if entry['targets'] != 1 else ''}, "
                f"{entry['failed']} failed" if entry["targets"] else "no target")
    load = ", ".join(f"{x:.2f}" for x in entry["load_average"])
    print(f"bench: {entry['section']} finished in {_seconds(entry['seconds'])} ({verdicts}; "
          f"load average {load})", file=sys.stderr, flush=True)  # fmt: skip


def register(sub: Any) -> None:
    """Add ``simlemma bench`` to the sub-parsers of :func:`simlemma_app.cli.build_parser`."""
    pb = sub.add_parser(
        "bench",
        help="measure every performance target (ratios against floors and peers)",
        description=__doc__.replace("``", "'"),  # plain text for --help
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    pb.add_argument("--quick", action="store_true", help="small CI-sized run (not the targets)")
    pb.add_argument("--only", metavar="SECTIONS", help=f"comma-separated: {', '.join(SECTIONS)}")
    pb.add_argument("--json", metavar="FILE", help="also write the report as JSON")
    pb.add_argument("--markdown", metavar="FILE", help="also write the tables as Markdown")
    pb.add_argument("--repeat", type=int, help="best of this many timed calls (default 7)")
    pb.set_defaults(func=cmd_bench)
