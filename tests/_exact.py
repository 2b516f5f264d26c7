"""What the solver tests share: exact reference values computed without :mod:`tabular`, and the
float64 rounding allowance that the certified bounds do not include."""

from __future__ import annotations

import itertools

import numpy as np

EPS = np.finfo(np.float64).eps


def atol(m) -> float:
    """Rounding allowance for values of ``m`` (an MDP or option model with ``R`` and
    ``gamma``): ``64 * S * eps * (1 + max|R|) / (1 - gamma)``."""
    return 64 * m.n_states * EPS * (1.0 + np.max(np.abs(m.R))) / (1.0 - m.gamma)


def v_star_by_enumeration(m) -> np.ndarray:
    """``V*`` of a tiny MDP: the best, state by state, of the exact values of every deterministic
    stationary policy (one batched ``numpy.linalg.solve`` of ``(I - gamma P_pi) v = r_pi``).

    Shape ``(S,)``; costs ``A**S`` solves, so only for ``S`` of a few states.
    """
    S, A, _ = m.P.shape
    pols = np.array(list(itertools.product(range(A), repeat=S)))
    rows = np.arange(S)
    values = np.linalg.solve(np.eye(S) - m.gamma * m.P[rows, pols], m.R[rows, pols][..., None])
    return values[..., 0].max(axis=0)
