r"""Speed-limited goal tasks and goal-reaching MDPs, built exactly for the ledger.

Shared by :mod:`.c04_2_vmax` (Sec. 4.2, ``sec-4.2-goal``) and :mod:`.c05_e_shaping` (Sec. 5.2.3,
Eq. 5.11, ``eq-5.11``). Registers no claim.

A *speed-limited task* is a 1-D task on the integer positions ``0 .. L-1`` with the goal region
at position ``L`` and beyond: every step moves the position by at most ``m`` cells (the speed
limit ``v_max = m``, in cells), positions below 0 are clipped to 0, and an optional hidden
*mode* (a stand-in for MountainCar's velocity) may change freely. State ``i * K + mode`` is
position ``i``; the distance to the goal is ``L - i``. Two reward conventions:

``"arrival"``
    ``r_g`` on the transition that enters the goal, which is absorbing with reward 0 (an
    episode that terminates when the reward is collected; thesis Sec. 5.1, "Q_MAX = r_goal").
``"delayed"``
    entering the goal pays 0; the goal state itself pays ``r_g`` once (on the step taken from
    it) and moves to an absorbing zero-reward state: the reward is counted one step after
    arrival.

Both give a validated :class:`tabular.MDP`, solved exactly by :func:`tabular.solve`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import tabular

#: Certified tolerance of every exact solve here (``||v - V*||_inf <= SOLVE_TOL``).
SOLVE_TOL = 1e-11


@dataclass(frozen=True)
class GoalTask:
    """A speed-limited task and the distance of each of its states to the goal.

    Attributes
    ----------
    mdp : tabular.MDP
    distance : (S,) int ndarray
        ``L - position`` for the position states, 0 for the goal (and the post-goal state of
        the delayed convention, which never matters: its value is 0).
    cells : int
        Speed limit ``m`` (cells per step).
    r_g : float
    convention : str
        ``"arrival"`` or ``"delayed"``.
    """

    mdp: tabular.MDP
    distance: np.ndarray
    cells: int
    r_g: float
    convention: str

    @property
    def n_positions(self) -> int:
        return int(np.count_nonzero(self.distance > 0))


def _task(P: np.ndarray, L: int, K: int, m: int, gamma: float, r_g: float,
          convention: str) -> GoalTask:
    """Close a position-state kernel ``P[:, :, :L*K + 1]`` (goal at index ``L*K``) with the
    goal's own rows and the rewards of ``convention``."""
    n_pos, A = L * K, P.shape[1]
    goal = n_pos
    if convention == "arrival":
        S = n_pos + 1
        Pf = np.zeros((S, A, S))
        Pf[:n_pos] = P
        Pf[goal, :, goal] = 1.0
        R = np.zeros((S, A))
        R[:n_pos] = r_g * P[:, :, goal]  # the expected reward of entering the goal
    elif convention == "delayed":
        S = n_pos + 2
        Pf = np.zeros((S, A, S))
        Pf[:n_pos, :, : n_pos + 1] = P
        Pf[goal, :, goal + 1] = 1.0
        Pf[goal + 1, :, goal + 1] = 1.0
        R = np.zeros((S, A))
        R[goal] = r_g
    else:
        raise ValueError(f"convention must be 'arrival' or 'delayed', got {convention!r}")
    dist = np.zeros(S, dtype=np.int64)
    dist[:n_pos] = L - np.repeat(np.arange(L), K)
    return GoalTask(tabular.MDP(Pf, R, gamma), dist, m, float(r_g), convention)


def full_speed_chain(L: int, m: int, gamma: float, r_g: float = 1.0,
                     convention: str = "arrival") -> GoalTask:
    """Deterministic control of the displacement: action ``j`` in ``0 .. 2m`` moves the position
    by ``j - m`` cells. From distance ``d`` the goal is reached in exactly ``ceil(d/m)`` steps
    at full speed, the fewest the speed limit allows."""
    A = 2 * m + 1
    P = np.zeros((L, A, L + 1))
    for i in range(L):
        for j in range(A):
            P[i, j, min(max(i + j - m, 0), L)] = 1.0
    return _task(P, L, 1, m, gamma, r_g, convention)


def random_speed_limited(rng: np.random.Generator, convention: str = "arrival") -> GoalTask:
    """A random stochastic speed-limited task: 1-3 hidden modes, 2-4 actions, each (state,
    action) spread over 1-3 (displacement in ``[-m, m]``, next mode) outcomes."""
    L = int(rng.integers(3, 25))
    m = int(rng.integers(1, 5))
    K = int(rng.integers(1, 4))
    A = int(rng.integers(2, 5))
    gamma = float(rng.choice([0.5, 0.9, 0.97, rng.uniform(0.3, 0.99)]))
    r_g = float(rng.choice([1.0, rng.uniform(0.1, 10.0)]))
    P = np.zeros((L * K, A, L * K + 1))
    for s in range(L * K):
        i = s // K
        for a in range(A):
            k = int(rng.integers(1, 4))
            # bias toward fast progress in half of the (s, a): the bound is then nearly attained
            lo = m if rng.random() < 0.3 else -m
            steps = rng.integers(lo, m + 1, size=k)
            modes = rng.integers(0, K, size=k)
            w = rng.dirichlet(np.ones(k))
            for dj, md, p in zip(steps, modes, w, strict=True):
                j = i + int(dj)
                P[s, a, L * K if j >= L else max(j, 0) * K + int(md)] += p
    return _task(P, L, K, m, gamma, r_g, convention)


def exact_q(task: GoalTask) -> np.ndarray:
    """Certified Q* of the task (``tabular.solve``), ``(S, A)``."""
    return tabular.solve(task.mdp, tol=SOLVE_TOL).q


def min_steps(distance: np.ndarray, cells: int) -> np.ndarray:
    """``ceil(d / m)`` in integer arithmetic: the fewest steps that cover distance ``d``."""
    return -(-np.asarray(distance) // cells)


def printed_q_max(distance: np.ndarray, cells: float, r_g: float, gamma: float) -> np.ndarray:
    r"""Eq. 5.11 as printed: :math:`r_g \gamma^{|s_g - s| / v_{max}}`."""
    return r_g * gamma ** (np.asarray(distance, dtype=np.float64) / cells)


def tight_q_max(distance: np.ndarray, cells: int, r_g: float, gamma: float) -> np.ndarray:
    r"""The corrected bound for reward on arrival:
    :math:`r_g \gamma^{\lceil |s_g - s| / v_{max} \rceil - 1}` (``r_g`` at the goal itself)."""
    k = min_steps(distance, cells)
    return r_g * gamma ** np.maximum(k - 1, 0).astype(np.float64)


def smooth_q_max(distance: np.ndarray, cells: float, r_g: float, gamma: float) -> np.ndarray:
    r"""The smooth corrected bound for reward on arrival:
    :math:`r_g \gamma^{|s_g - s| / v_{max} - 1}` (at least :func:`tight_q_max`, equal to it
    where the distance is a multiple of ``v_max``)."""
    return r_g * gamma ** (np.asarray(distance, dtype=np.float64) / cells - 1.0)


# --------------------------------------------------------------------------------------------
# Goal-reaching MDPs on random graphs (Sec. 4.2)
# --------------------------------------------------------------------------------------------


def random_goal_graph(rng: np.random.Generator, *, sure_edge: bool) -> tuple[np.ndarray, float]:
    """A random sparse kernel ``P`` ``(S, A, S)`` with state 0 the goal (its own rows are left
    to the caller); with ``sure_edge`` some (s, a) enters the goal with probability 1, otherwise
    every (s, a) enters it with probability at most 0.9. Returns ``(P, gamma)``."""
    S = int(rng.integers(3, 13))
    A = int(rng.integers(1, 5))
    P = np.zeros((S, A, S))
    for s in range(1, S):
        for a in range(A):
            k = int(rng.integers(1, 4))
            nxt = rng.choice(S, size=k, replace=False)
            P[s, a, nxt] = rng.dirichlet(np.ones(k))
            if not sure_edge and P[s, a, 0] > 0.9:  # keep every row clearly short of sure
                P[s, a, s] += P[s, a, 0] - 0.9
                P[s, a, 0] = 0.9
    if sure_edge:
        s, a = int(rng.integers(1, S)), int(rng.integers(0, A))
        P[s, a] = 0.0
        P[s, a, 0] = 1.0
    gamma = float(rng.choice([0.5, 0.9, 0.99, rng.uniform(0.1, 0.99)]))
    return P, gamma


def goal_mdp(P: np.ndarray, gamma: float, goal_pays: str, step_cost: float = 0.0) -> tabular.MDP:
    """Close the goal (state 0) of ``P`` under one reward convention.

    ``goal_pays = "once"``: reward 1 on entering the goal, which is absorbing with reward 0;
    ``"at-goal"``: the goal pays 1 on the step taken from it, then moves to an absorbing
    zero-reward state (appended as the last state); ``"forever"``: the goal is absorbing and
    pays 1 on every step. Every non-goal step also pays ``-step_cost`` (``>= 0``).
    """
    S, A = P.shape[0], P.shape[1]
    if goal_pays == "at-goal":
        Pf = np.zeros((S + 1, A, S + 1))
        Pf[:S, :, :S] = P
        Pf[0, :, S] = 1.0
        Pf[S, :, S] = 1.0
        R = np.zeros((S + 1, A))
        R[1:S] = -step_cost
        R[0] = 1.0
        return tabular.MDP(Pf, R, gamma)
    Pf = P.copy()
    Pf[0] = 0.0
    Pf[0, :, 0] = 1.0
    R = np.zeros((S, A))
    R[1:] = -step_cost
    if goal_pays == "once":
        R[1:] += P[1:, :, 0]
    elif goal_pays == "forever":
        R[0] = 1.0
    else:
        raise ValueError(f"goal_pays must be 'once', 'at-goal' or 'forever', got {goal_pays!r}")
    return tabular.MDP(Pf, R, gamma)
