"""Regenerate ``regression_solve.npz``: what :func:`tabular.solve` returns on fixed models.

Provenance: the stored file was written by this script with the package at commit d33a36e,
before the solver loop computed ``T v - v`` once per step (issue 19's tight-tolerance work), so
``tests/test_regression_solve.py`` checks that the loop's answers and its work counts are
unchanged. Run from the repository root: ``python tests/data/make_regression_solve.py``. Do not
regenerate it to make a failing regression test pass.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import tabular

METHODS = ("auto", "vi-bounds", "mpi", "pi")


def models() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Dense Dirichlet(1) models of 1 to 100 states, and a slowly mixing ring."""
    rng = np.random.default_rng(20261221)
    out = {}
    for S in (1, 5, 30, 100):
        P = rng.dirichlet(np.ones(S), size=(S, 4))
        P /= P.sum(-1, keepdims=True)
        out[f"dense{S}"] = (P, rng.random((S, 4)))
    S = 40
    P = np.zeros((S, 2, S))
    for s in range(S):
        P[s, 0, (s + 1) % S], P[s, 0, s], P[s, 1, (s - 1) % S] = 0.9, 0.1, 1.0
    out["ring40"] = (P, rng.uniform(-1.0, 1.0, (S, 2)))
    return out


def cases() -> dict[str, np.ndarray]:
    """``v``, ``policy`` and the work done (``iterations, backups, sweeps, evaluations``, and
    the route as an index of :data:`tabular.certified.METHODS`), by name."""
    out: dict[str, np.ndarray] = {}
    for name, (P, R) in models().items():
        for g in (0.0, 0.9, 0.99):
            mdp = tabular.MDP(P, R, g)
            for tol in (1e-6, 1e-10):
                for method in METHODS:
                    r = tabular.solve(mdp, tol=tol, method=method)
                    tag = f"{name}_g{g:g}_tol{tol:g}_{method}"
                    out[f"{tag}_v"] = r.v
                    out[f"{tag}_policy"] = r.policy
                    route = tabular.certified.METHODS.index(r.method)
                    out[f"{tag}_work"] = np.array(
                        [r.iterations, r.backups, r.sweeps, r.evaluations, route], dtype=np.int64
                    )
    return out


if __name__ == "__main__":
    np.savez_compressed(Path(__file__).with_name("regression_solve.npz"), **cases())
