"""The LP oracles of the optimistic transition (Eq. 6.1): the same maximisation over the L1
ball, ``max_p <p, v>`` with ``||p - p_hat||_1 <= eps_t`` and ``p`` a distribution of
``p_hat``'s mass, solved row by row by a general LP solver (HiGHS through scipy, or cvxpy).
They exist to check the exact greedy rule of :mod:`tabular.optimistic` against an independent
method; :mod:`tabular.optimistic` validates the input and builds the rows."""

from __future__ import annotations

import functools
import warnings
from collections.abc import Iterable
from typing import Any

import numpy as np
import scipy.sparse as sp

__all__ = ["Row", "solve_highs", "solve_cvxpy"]

#: One LP row: its label for error messages, the ``p_hat`` row, the ``v`` row and ``eps_t``.
Row = tuple[str, np.ndarray, np.ndarray, float]


@functools.lru_cache(maxsize=16)
def _highs_matrices(W: int) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """``A_ub x <= b_ub`` and ``A_eq x = b_eq`` for ``x = [p, d]`` (``2W`` variables)."""
    eye = sp.identity(W, format="csr")
    zeros, ones = sp.csr_matrix((1, W)), sp.csr_matrix(np.ones((1, W)))
    a_ub = sp.vstack(
        [sp.hstack([eye, -eye]), sp.hstack([-eye, -eye]), sp.hstack([zeros, ones])], format="csr"
    )
    a_eq = sp.hstack([ones, zeros], format="csr")
    return a_ub, a_eq


#: HiGHS's default feasibility tolerance (1e-7) lets its optimum overshoot the L1 budget by
#: that much, which moves the value by ~1e-8 (seen on rows with masses ~3e-8); 1e-10 is the
#: tightest HiGHS accepts and makes the oracle agree with the exact greedy rule to ~1e-12.
_HIGHS_OPTIONS = {"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10}


def solve_highs(rows: Iterable[Row], n_rows: int, width: int) -> tuple[np.ndarray, np.ndarray]:
    """Each row's maximiser by HiGHS (``scipy.optimize.linprog``): ``(values (N,), x (N, W))``."""
    from scipy.optimize import linprog

    a_ub, a_eq = _highs_matrices(width)
    values, xs = np.empty(n_rows), np.empty((n_rows, width))
    for n, (label, p, v, eps) in enumerate(rows):
        res = linprog(
            np.concatenate([-v, np.zeros_like(v)]),
            A_ub=a_ub,
            b_ub=np.concatenate([p, -p, [eps]]),
            A_eq=a_eq,
            b_eq=[p.sum()],
            bounds=(0, None),
            method="highs",
            options=_HIGHS_OPTIONS,
        )
        if res.status != 0:
            raise RuntimeError(
                f"HiGHS (scipy.optimize.linprog) failed on row {label} (eps_t={eps!r}): "
                f"status {res.status}, {res.message}"
            )
        xs[n] = res.x[: width]
        values[n] = v @ xs[n]
    return values, xs


def _build_cvxpy_problem(W: int) -> tuple[Any, ...]:
    import cvxpy as cp

    x = cp.Variable(W, nonneg=True)
    p = cp.Parameter(W, nonneg=True)
    v = cp.Parameter(W)
    eps = cp.Parameter(nonneg=True)
    total = cp.Parameter(nonneg=True)
    prob = cp.Problem(cp.Maximize(v @ x), [cp.sum(x) == total, cp.norm1(x - p) <= eps])
    return cp, prob, x, p, v, eps, total


#: One parametrised problem per width, reused across rows (cvxpy compiles it once).
_cvxpy_problem = functools.lru_cache(maxsize=16)(_build_cvxpy_problem)


def _feasible(x: np.ndarray | None, p: np.ndarray, eps: float, tol: float = 1e-9) -> bool:
    """Whether ``x`` is in the L1 ball of radius ``eps`` around ``p`` with ``p``'s mass, to
    ``tol``."""
    if x is None or not np.all(np.isfinite(x)):
        return False
    return bool(
        x.min() >= -tol
        and abs(x.sum() - p.sum()) <= tol
        and np.abs(x - p).sum() <= eps + tol
    )


def solve_cvxpy(rows: Iterable[Row], n_rows: int, width: int) -> tuple[np.ndarray, np.ndarray]:
    """Each row's maximiser by cvxpy (Clarabel when installed): ``(values (N,), x (N, W))``."""
    try:
        cp, prob, x, p_par, v_par, eps_par, total_par = _cvxpy_problem(width)
    except ImportError as exc:  # pragma: no cover - cvxpy is a dependency
        raise ModuleNotFoundError("method='cvxpy' needs cvxpy (pip install cvxpy)") from exc
    opts: dict[str, Any] = {}
    if "CLARABEL" in cp.installed_solvers():
        opts = {
            "solver": cp.CLARABEL,
            "tol_gap_abs": 1e-12,
            "tol_gap_rel": 1e-12,
            "tol_feas": 1e-12,
            "tol_ktratio": 1e-10,
            "max_iter": 500,
        }
    values, xs = np.empty(n_rows), np.empty((n_rows, width))
    for n, (label, p, v, eps) in enumerate(rows):
        if eps == 0.0:
            # The L1 ball of radius 0 is the single point p_hat; an interior point method
            # would only return it to within its feasibility tolerance (about 1e-9).
            xs[n] = p
            values[n] = v @ p
            continue
        p_par.value, v_par.value, eps_par.value, total_par.value = p, v, eps, p.sum()
        failed = False
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="Solution may be inaccurate")
            try:
                prob.solve(**opts)
            except cp.SolverError:  # e.g. Clarabel stalling at the tight tolerances
                failed = True
        x_row = x
        if not failed and prob.status == cp.OPTIMAL_INACCURATE and _feasible(x.value, p, eps):
            # At the tight tolerances above, tiny radii (eps_t ~ 1e-9) can end "inaccurate"
            # although the point is feasible to 1e-9 (checked here, independently of the
            # solver) and its value is within ~1e-9 of the optimum: accept it.
            xs[n] = x.value
            values[n] = v @ xs[n]
            continue
        if (failed or prob.status == cp.OPTIMAL_INACCURATE) and opts:
            # Tiny radii (eps_t ~ 1e-9) can stall the interior point at the tight tolerances;
            # solve this row once more, from scratch, at the solver's default tolerances.
            _, fresh, x_row, fp, fv, fe, ft = _build_cvxpy_problem(width)
            fp.value, fv.value, fe.value, ft.value = p, v, eps, p.sum()
            try:
                fresh.solve(solver=opts["solver"])
                status, solver = fresh.status, fresh.solver_stats.solver_name
            except cp.SolverError:
                status, solver = "solver error", opts["solver"]
        elif failed:
            status, solver = "solver error", "default solver"
        else:
            status, solver = prob.status, prob.solver_stats.solver_name
        if status != cp.OPTIMAL:
            raise RuntimeError(
                f"cvxpy ({solver}) failed on row {label} (eps_t={eps!r}): status {status!r}"
            )
        xs[n] = x_row.value
        values[n] = v @ xs[n]
    return values, xs
