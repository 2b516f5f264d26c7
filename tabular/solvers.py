r"""Exact policy evaluation and planning for tabular models.

Every function here is one equation of the thesis, vectorized over states and actions (matrix
products and ``einsum``; the only Python loops run over iterations or horizon steps):

* the policy-conditioned chain :math:`(P^\pi, R^\pi)` (Eq. 4.1),
* exact evaluation through the Bellman equation :math:`V^\pi = R^\pi + \gamma P^\pi V^\pi`
  (Eq. 4.5) and one-step lookahead / greedy improvement (Sec. 2.1.2-2.1.3),
* value iteration and Howard's policy iteration (Sec. 2.1.3) with a certified error bound,
* cancellation-free value gaps :math:`V^\pi - \hat V^\pi` between two models (chapter 4),
* the finite-horizon undiscounted setting (appendix B.2),
* multi-time option models, whose rows already carry the discount (appendix B.3).

Public functions validate their arguments once (record types, policies through
:func:`tabular.policy_matrix` / :func:`tabular.time_policy_matrix`, tolerances, start states);
the private helpers below trust their inputs.

Floating point. Certified error bounds are exact-arithmetic bounds evaluated in float64: they
do not include rounding of order ``S * eps * ||v||_inf / (1 - gamma)`` (``eps`` = 2.2e-16), so a
comparison against an independent reference needs an ``atol`` of that order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from . import optimistic
from ._validation import (
    as_float_array,
    check_distribution_rows,
    check_range,
    check_scalar_int,
)
from .iteration import _EPS, Backup, fixed_point_iteration, iterate
from .mdp import MDP, FiniteHorizonMDP, OptionModel, policy_matrix, time_policy_matrix

__all__ = [
    "SolveResult",
    "FiniteHorizonResult",
    "policy_chain",
    "evaluate",
    "evaluate_q",
    "q_from_v",
    "bellman_optimality_backup",
    "greedy_policy",
    "value_iteration",
    "policy_iteration",
    "value_gap",
    "state_distributions",
    "finite_horizon_evaluate",
    "finite_horizon_value_gap",
    "backward_induction",
    "option_chain",
    "option_evaluate",
    "option_value_gap",
    "option_value_iteration",
]

#: Relative tolerance under which two action values count as tied in :func:`greedy_policy`
#: (``q[s, a] >= max_a q[s] - TIE_RTOL * max_a |q[s]|``), and the minimum relative improvement
#: :func:`policy_iteration` requires before it switches an action.
TIE_RTOL = 1e-12



# --------------------------------------------------------------------------------------------
# Result records
# --------------------------------------------------------------------------------------------


def _frozen(x: ArrayLike, dtype: type) -> np.ndarray:
    arr = np.array(x, dtype=dtype, copy=True)
    arr.flags.writeable = False
    return arr


@dataclass(frozen=True, eq=False)
class SolveResult:
    r"""Answer of an infinite-horizon planner (value iteration, policy iteration).

    Attributes
    ----------
    v : (S,) ndarray
        The returned value estimate.
    q : (S, A) ndarray
        One-step lookahead ``R + gamma * P @ v`` of ``v`` (``R + P @ v`` for option models).
    policy : (S,) int64 ndarray
        A deterministic policy greedy with respect to ``q``.
    iterations : int
        Backups (value iteration) or policy evaluations (policy iteration) performed.
    residual : float
        Bellman optimality residual :math:`\|T v - v\|_\infty` of the returned ``v``.
    error_bound : float
        Certified upper bound on :math:`\|v - V^*\|_\infty`, in exact arithmetic: the rounding
        of the backups, about ``S * eps * (max|R| + gamma * ||v||_inf) / (1 - gamma)``, is not
        included (value iteration that lands on an exact float64 fixed point reports 0).
    converged : bool
        Whether ``error_bound`` met the requested tolerance. Planners raise ``RuntimeError``
        instead of returning an unconverged answer, so a returned result has ``True``.
    """

    v: np.ndarray
    q: np.ndarray
    policy: np.ndarray
    iterations: int
    residual: float
    error_bound: float
    converged: bool

    def __post_init__(self) -> None:
        object.__setattr__(self, "v", _frozen(self.v, np.float64))
        object.__setattr__(self, "q", _frozen(self.q, np.float64))
        object.__setattr__(self, "policy", _frozen(self.policy, np.int64))
        object.__setattr__(self, "iterations", int(self.iterations))
        object.__setattr__(self, "residual", float(self.residual))
        object.__setattr__(self, "error_bound", float(self.error_bound))
        object.__setattr__(self, "converged", bool(self.converged))


@dataclass(frozen=True, eq=False)
class FiniteHorizonResult:
    r"""Optimal solution of a finite-horizon MDP by backward induction (appendix B.2).

    Attributes
    ----------
    v : (H + 1, S) ndarray
        Optimal values :math:`V^*_h`, with ``v[H] = 0``.
    q : (H, S, A) ndarray
        :math:`Q^*_h = R + P V^*_{h+1}`.
    policy : (H, S) int64 ndarray
        Optimal non-stationary deterministic policy, ties broken to the lowest action index.
    """

    v: np.ndarray
    q: np.ndarray
    policy: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "v", _frozen(self.v, np.float64))
        object.__setattr__(self, "q", _frozen(self.q, np.float64))
        object.__setattr__(self, "policy", _frozen(self.policy, np.int64))


# --------------------------------------------------------------------------------------------
# Boundary checks (private; each public function calls them once)
# --------------------------------------------------------------------------------------------


def _check_record(obj: object, cls: type, name: str) -> None:
    if not isinstance(obj, cls):
        raise TypeError(f"{name} must be an instance of {cls.__name__}, got {type(obj).__name__}")


def _check_same_space(
    m: MDP | FiniteHorizonMDP | OptionModel,
    m_hat: MDP | FiniteHorizonMDP | OptionModel,
    name: str,
    name_hat: str,
) -> None:
    if m.P.shape != m_hat.P.shape:
        raise ValueError(
            f"{name} and {name_hat} must share the state and action spaces, but {name}.P has "
            f"shape {m.P.shape} and {name_hat}.P has shape {m_hat.P.shape}"
        )
    for attr in ("gamma", "horizon"):
        if hasattr(m, attr) and getattr(m, attr) != getattr(m_hat, attr):
            raise ValueError(
                f"{name} and {name_hat} must share {attr}, but {name}.{attr} = "
                f"{getattr(m, attr)!r} and {name_hat}.{attr} = {getattr(m_hat, attr)!r}"
            )


def _check_tol(tol: object) -> float:
    arr = check_range(tol, "tol", 0.0, lo_open=True)
    if arr.ndim != 0:
        raise ValueError(f"tol must be a scalar, got an array of shape {arr.shape}")
    return float(arr)


def _check_values(v: object, n_states: int, name: str = "v", batch: bool = True) -> np.ndarray:
    arr = as_float_array(v, name)
    ok = arr.ndim >= 1 and arr.shape[-1] == n_states if batch else arr.shape == (n_states,)
    if not ok:
        want = f"(..., S) = (..., {n_states})" if batch else f"(S,) = ({n_states},)"
        raise ValueError(f"{name} must have shape {want}, but the shape of {name} is {arr.shape}")
    return arr


# --------------------------------------------------------------------------------------------
# Private kernels (trust their inputs)
# --------------------------------------------------------------------------------------------


def _chain(P: np.ndarray, R: np.ndarray, pi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``P_pi[..., s, s'] = sum_a pi[..., s, a] P[s, a, s']``, ``R_pi = sum_a pi R``."""
    return np.einsum("...sa,sat->...st", pi, P), np.einsum("...sa,sa->...s", pi, R)


def _lookahead(P: np.ndarray, R: np.ndarray, discount: float, v: np.ndarray) -> np.ndarray:
    """``R + discount * P @ v`` for ``v`` of shape ``(..., S)``; returns ``(..., S, A)``.

    With numba this is the compiled linear backup of :func:`tabular.iteration.iterate` (same
    sums, same rounding), so ``value_iteration(...).q`` equals ``q_from_v`` of its ``v``
    exactly; without numba, one matrix product.
    """
    S, A, _ = P.shape
    K = optimistic._load_kernels()
    if K is None:
        pv = v @ P.reshape(S * A, S).T
        return R + discount * pv.reshape(v.shape[:-1] + (S, A))
    V = np.ascontiguousarray(v, dtype=np.float64).reshape(-1, S)
    out = np.empty((V.shape[0], S * A))
    P2 = np.ascontiguousarray(P).reshape(S * A, S)
    r = np.ascontiguousarray(np.broadcast_to(R, (S, A)), dtype=np.float64).reshape(S * A)
    n_chunks = K.chunks(P2.size, S * A)
    if n_chunks > 1 and V.shape[0] == 1:
        K.lookahead_par(P2, r, float(discount), V[0], out[0], n_chunks)
    else:
        K.lookahead(P2, r, float(discount), V, out)
    return out.reshape(v.shape[:-1] + (S, A))


def _solve(M: np.ndarray, b: np.ndarray, what: str) -> np.ndarray:
    """``M^{-1} b`` by LU; raise instead of returning a non-finite answer (overflow)."""
    x = np.linalg.solve(M, b)
    if not np.all(np.isfinite(x)):
        raise FloatingPointError(
            f"{what} is not finite (float64 overflow): max |right-hand side| = "
            f"{float(np.max(np.abs(b)))!r}"
        )
    return x


def _greedy(q: np.ndarray) -> np.ndarray:
    K = optimistic._load_kernels()
    if K is not None and q.ndim == 2 and q.dtype == np.float64 and np.isfinite(q).all():
        out = np.empty(q.shape[0], np.int64)
        K.greedy(q, TIE_RTOL, out)
        return out
    qmax = q.max(axis=-1, keepdims=True)
    band = TIE_RTOL * np.abs(q).max(axis=-1, keepdims=True)
    return np.argmax(q >= qmax - band, axis=-1).astype(np.int64)


def _iterate_values(
    P: np.ndarray,
    R: np.ndarray,
    discount: float,
    modulus: float,
    v0: np.ndarray,
    tol: float,
    max_iter: int,
    caller: str,
) -> SolveResult:
    """Value iteration ``v_k = max_a (R + discount * P @ v_{k-1})`` (see
    :func:`fixed_point_iteration`)."""
    v, q, k, residual, bound = fixed_point_iteration(
        lambda x: _lookahead(P, R, discount, x), v0, modulus, tol, max_iter, caller
    )
    return SolveResult(
        v=v,
        q=q,
        policy=_greedy(q),
        iterations=k,
        residual=residual,
        error_bound=bound,
        converged=True,
    )


# --------------------------------------------------------------------------------------------
# Discounted MDPs
# --------------------------------------------------------------------------------------------


def policy_chain(mdp: MDP, policy: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    r"""Markov chain and reward vector induced by a policy (thesis Eq. 4.1).

    .. math:: P^\pi_{s,s'} = \sum_a T(s' \mid s, a)\,\pi(a \mid s), \qquad
              R^\pi_s = \sum_a R(s, a)\,\pi(a \mid s)

    In code: ``einsum("sa,sat->st", pi, P)`` and ``(pi * R).sum(-1)``.

    Parameters
    ----------
    mdp : MDP
    policy : (S,) int array_like or (S, A) float array_like
        Deterministic or stochastic policy (see :func:`tabular.policy_matrix`).

    Returns
    -------
    P_pi : (S, S) ndarray
        Row-stochastic state-to-state transition matrix.
    R_pi : (S,) ndarray
        Expected one-step reward in each state.
    """
    _check_record(mdp, MDP, "mdp")
    pi = policy_matrix(policy, mdp.n_states, mdp.n_actions)
    return _chain(mdp.P, mdp.R, pi)


def _evaluate(mdp: MDP, pi: np.ndarray) -> np.ndarray:
    P_pi, R_pi = _chain(mdp.P, mdp.R, pi)
    return _solve(np.eye(mdp.n_states) - mdp.gamma * P_pi, R_pi, "V^pi")


def _evaluate_actions(mdp: MDP, action: np.ndarray) -> np.ndarray:
    """:func:`_evaluate` of the deterministic policy ``action (S,)``: ``P[s, action[s]]``
    gathered instead of summed over actions (bit for bit the same matrix and rewards)."""
    rows = np.arange(mdp.n_states)
    P_pi, R_pi = mdp.P[rows, action], mdp.R[rows, action]
    return _solve(np.eye(mdp.n_states) - mdp.gamma * P_pi, R_pi, "V^pi")


def evaluate(mdp: MDP, policy: ArrayLike) -> np.ndarray:
    r"""Exact value of a policy from the Bellman equation (thesis Eq. 4.5).

    .. math:: V^\pi = R^\pi + \gamma P^\pi V^\pi
              \iff V^\pi = (I - \gamma P^\pi)^{-1} R^\pi
              = \sum_{t \ge 0} \gamma^t (P^\pi)^t R^\pi

    In code: ``np.linalg.solve(I - gamma * P_pi, R_pi)``; the matrix is invertible because
    ``gamma * P_pi`` has row sums ``gamma < 1``.

    Parameters
    ----------
    mdp : MDP
    policy : (S,) int array_like or (S, A) float array_like

    Returns
    -------
    (S,) ndarray
        :math:`V^\pi`.
    """
    _check_record(mdp, MDP, "mdp")
    return _evaluate(mdp, policy_matrix(policy, mdp.n_states, mdp.n_actions))


def evaluate_q(mdp: MDP, policy: ArrayLike) -> np.ndarray:
    r"""Exact action values of a policy (thesis Sec. 2.1.2).

    .. math:: Q^\pi(s, a) = R(s, a) + \gamma \sum_{s'} T(s' \mid s, a) V^\pi(s')

    In code: ``R + gamma * P @ evaluate(mdp, policy)``. It satisfies
    ``V^pi = (pi * Q^pi).sum(-1)``.

    Parameters
    ----------
    mdp : MDP
    policy : (S,) int array_like or (S, A) float array_like

    Returns
    -------
    (S, A) ndarray
        :math:`Q^\pi`.
    """
    _check_record(mdp, MDP, "mdp")
    v = _evaluate(mdp, policy_matrix(policy, mdp.n_states, mdp.n_actions))
    return _lookahead(mdp.P, mdp.R, mdp.gamma, v)


def q_from_v(mdp: MDP, v: ArrayLike) -> np.ndarray:
    r"""One-step lookahead of a value function (the bracket of thesis Sec. 2.1.3).

    .. math:: Q(s, a) = R(s, a) + \gamma \sum_{s'} T(s' \mid s, a) V(s')

    In code: ``R + gamma * P @ v``, broadcast over leading axes of ``v``.

    Parameters
    ----------
    mdp : MDP
    v : (..., S) array_like
        Value function(s), finite; leading axes are batch axes.

    Returns
    -------
    (..., S, A) ndarray
    """
    _check_record(mdp, MDP, "mdp")
    v = _check_values(v, mdp.n_states)
    return _lookahead(mdp.P, mdp.R, mdp.gamma, v)


def bellman_optimality_backup(mdp: MDP, v: ArrayLike) -> np.ndarray:
    r"""Bellman optimality operator :math:`T` (thesis Sec. 2.1.3, value iteration step).

    .. math:: (T V)(s) = \max_a \Big[R(s, a) + \gamma \sum_{s'} T(s' \mid s, a) V(s')\Big]

    In code: ``q_from_v(mdp, v).max(-1)``.

    Parameters
    ----------
    mdp : MDP
    v : (..., S) array_like

    Returns
    -------
    (..., S) ndarray
    """
    return q_from_v(mdp, v).max(axis=-1)


def greedy_policy(q: ArrayLike) -> np.ndarray:
    r"""Greedy policy :math:`\pi^Q(s) = \arg\max_a Q(s, a)` (thesis Sec. 2.1.3).

    Ties are broken deterministically to the lowest action index, where two values count as
    tied when they differ by at most :data:`TIE_RTOL` ``= 1e-12`` times the largest magnitude in
    the row: the result is the first ``a`` with
    ``q[..., a] >= max(q) - 1e-12 * max(|q|)``. This makes the choice insensitive to float
    noise in values that are equal in exact arithmetic.

    Parameters
    ----------
    q : (..., S, A) array_like
        Action values, finite; the argmax is taken over the last axis.

    Returns
    -------
    (..., S) int64 ndarray
    """
    arr = as_float_array(q, "q")
    if arr.ndim < 1 or arr.shape[-1] == 0:
        raise ValueError(
            f"q must have shape (..., S, A) with at least one action, but the shape of q is "
            f"{arr.shape}"
        )
    return _greedy(arr)


def value_iteration(
    mdp: MDP, *, tol: float = 1e-10, max_iter: int = 100_000, v0: ArrayLike | None = None
) -> SolveResult:
    r"""Value iteration with a certified stopping rule (thesis Sec. 2.1.3).

    .. math:: V_{k}(s) = \max_a \Big[R(s, a) + \gamma \sum_{s'} T(s' \mid s, a) V_{k-1}(s')\Big]

    Because :math:`T` is a :math:`\gamma`-contraction in sup norm, both
    :math:`\frac{\gamma}{1-\gamma}\|V_k - V_{k-1}\|_\infty` and
    :math:`\frac{1}{1-\gamma}\|T V_k - V_k\|_\infty` bound :math:`\|V_k - V^*\|_\infty`; the
    smaller one is ``error_bound``, and iteration stops at the first ``k`` where it is at most
    ``tol``.

    Parameters
    ----------
    mdp : MDP
    tol : float, optional
        Target for the certified error bound, ``> 0``.
    max_iter : int, optional
        Maximum number of backups, ``>= 1``.
    v0 : (S,) array_like, optional
        Initial values (default zeros), finite.

    Returns
    -------
    SolveResult
        ``v`` is :math:`V_k`, ``q`` its lookahead, ``policy`` greedy in ``q``,
        ``iterations = k``.

    Raises
    ------
    RuntimeError
        If the bound is still above ``tol`` after ``max_iter`` backups.
    """
    _check_record(mdp, MDP, "mdp")
    tol = _check_tol(tol)
    max_iter = check_scalar_int(max_iter, "max_iter", 1)
    S, A = mdp.n_states, mdp.n_actions
    v = np.zeros(S) if v0 is None else _check_values(v0, S, "v0", batch=False).copy()
    backup = Backup(
        "linear", np.ascontiguousarray(mdp.P).reshape(S * A, S), mdp.R.reshape(S * A),
        mdp.gamma, S, A,
    )  # fmt: skip
    v, q, k, residual, bound = iterate(backup, v, tol, max_iter, "value_iteration")
    return SolveResult(
        v=v,
        q=q,
        policy=_greedy(q),
        iterations=k,
        residual=residual,
        error_bound=bound,
        converged=True,
    )


def policy_iteration(
    mdp: MDP, *, policy0: ArrayLike | None = None, max_iter: int = 10_000
) -> SolveResult:
    r"""Howard's policy iteration with exact evaluation (thesis Sec. 2.1.3, Eq. 4.5).

    Repeats: evaluate :math:`V^{\pi_k}` by a linear solve, form
    :math:`Q = R + \gamma P V^{\pi_k}`, and switch the action in state ``s`` to the greedy one
    (:func:`greedy_policy`) only where
    :math:`\max_a Q(s, a) - \sum_a \pi_k(a \mid s) Q(s, a)` exceeds
    ``max(1e-12, 16 * eps * S / (1 - gamma)) * max|Q|``. Demanding a strict improvement above
    float noise keeps it from cycling between tied policies. A stochastic ``policy0`` is
    replaced by a deterministic one at the first improvement step.

    Parameters
    ----------
    mdp : MDP
    policy0 : (S,) int array_like or (S, A) float array_like, optional
        Initial policy; default is greedy in the immediate reward ``R``.
    max_iter : int, optional
        Maximum number of policy evaluations, ``>= 1``.

    Returns
    -------
    SolveResult
        ``v`` is :math:`V^{\pi}` of the final policy, ``policy`` that policy,
        ``iterations`` the number of evaluations, ``error_bound``
        :math:`\|T v - v\|_\infty / (1 - \gamma)`.

    Raises
    ------
    RuntimeError
        If the policy is still improving after ``max_iter`` evaluations.
    """
    _check_record(mdp, MDP, "mdp")
    max_iter = check_scalar_int(max_iter, "max_iter", 1)
    S, A = mdp.n_states, mdp.n_actions
    gamma = mdp.gamma
    rows = np.arange(S)
    if policy0 is None:
        pi = np.zeros((S, A))
        pi[rows, _greedy(mdp.R)] = 1.0
    else:
        pi = policy_matrix(policy0, S, A, "policy0")
    # Current deterministic action per state, -1 where policy0 is not one-hot.
    action = np.where(pi.max(axis=-1) == 1.0, np.argmax(pi, axis=-1), -1)
    improve_rtol = max(TIE_RTOL, 16.0 * _EPS * S / (1.0 - gamma))
    # Exactly one-hot rows (each has a 1.0, and there is one nonzero per row).
    one_hot = bool(np.all(action >= 0)) and np.count_nonzero(pi) == S
    for k in range(1, max_iter + 1):
        # A deterministic policy's chain is a gather of rows of P (``S^2``), the same numbers
        # as the weighted sum over actions (``S^2 A``) with one weight 1 and the rest 0.
        v = _evaluate_actions(mdp, action) if one_hot else _evaluate(mdp, pi)
        q = _lookahead(mdp.P, mdp.R, gamma, v)
        gain = q.max(axis=-1) - np.einsum("sa,sa->s", pi, q)
        switch = (gain > improve_rtol * np.max(np.abs(q))) | (action < 0)
        if not np.any(switch):
            residual = float(np.max(np.abs(q.max(axis=-1) - v)))
            return SolveResult(
                v=v,
                q=q,
                policy=action,
                iterations=k,
                residual=residual,
                error_bound=residual / (1.0 - gamma),
                converged=True,
            )
        action = np.where(switch, _greedy(q), action)
        pi = np.zeros((S, A))
        pi[rows, action] = 1.0
        one_hot = True
    raise RuntimeError(
        f"policy_iteration did not converge: the policy was still improving after "
        f"max_iter = {max_iter} evaluations (largest gain {float(np.max(gain)):.6g})"
    )


def value_gap(mdp: MDP, mdp_hat: MDP, policy: ArrayLike) -> np.ndarray:
    r"""Value difference :math:`V^\pi - \hat V^\pi` of one policy in two MDPs (chapter 4).

    Computed without subtracting two large values, from the identity (subtract the Bellman
    equations 4.5 of the two models)

    .. math:: (I - \gamma \hat P^\pi)(V^\pi - \hat V^\pi)
              = (R^\pi - \hat R^\pi) + \gamma (P^\pi - \hat P^\pi) V^\pi

    where the model differences are formed entrywise (``P - P_hat``, ``R - R_hat``) before
    they are averaged over the policy. Small gaps therefore keep full relative accuracy,
    which the simulation-lemma tightness checks rely on.

    Parameters
    ----------
    mdp, mdp_hat : MDP
        Must share ``S``, ``A`` and ``gamma``.
    policy : (S,) int array_like or (S, A) float array_like

    Returns
    -------
    (S,) ndarray
        :math:`V^\pi - \hat V^\pi`.
    """
    _check_record(mdp, MDP, "mdp")
    _check_record(mdp_hat, MDP, "mdp_hat")
    _check_same_space(mdp, mdp_hat, "mdp", "mdp_hat")
    pi = policy_matrix(policy, mdp.n_states, mdp.n_actions)
    v = _evaluate(mdp, pi)
    P_hat_pi, _ = _chain(mdp_hat.P, mdp_hat.R, pi)
    dP_pi, dR_pi = _chain(mdp.P - mdp_hat.P, mdp.R - mdp_hat.R, pi)
    g = mdp.gamma
    return _solve(np.eye(mdp.n_states) - g * P_hat_pi, dR_pi + g * (dP_pi @ v), "V^pi - V_hat^pi")


def state_distributions(mdp: MDP, policy: ArrayLike, start: ArrayLike, steps: int) -> np.ndarray:
    r"""State distributions :math:`\Pr(s_t = \cdot \mid s_0, \pi) = (P^\pi)^t_{s_0}` (Sec. 4.1).

    Row ``t`` is :math:`d_0 (P^\pi)^t` for ``t = 0, ..., steps``, where :math:`d_0` is the
    one-hot vector of ``start`` or the given start distribution. In code:
    ``d[t + 1] = d[t] @ P_pi``.

    Parameters
    ----------
    mdp : MDP
    policy : (S,) int array_like or (S, A) float array_like
    start : int or (S,) array_like
        A start state index in ``[0, S - 1]`` or a start distribution (non-negative, summing
        to 1).
    steps : int
        Number of transitions, ``>= 0``.

    Returns
    -------
    (steps + 1, S) ndarray
        Each row is a probability distribution.
    """
    _check_record(mdp, MDP, "mdp")
    S = mdp.n_states
    pi = policy_matrix(policy, S, mdp.n_actions)
    steps = check_scalar_int(steps, "steps", 0)
    if np.ndim(start) == 0:
        s0 = check_scalar_int(start, "start", 0)
        if s0 >= S:
            raise ValueError(f"start = {s0} is not a state index in [0, {S - 1}]")
        d0 = np.zeros(S)
        d0[s0] = 1.0
    else:
        d0 = _check_values(start, S, "start", batch=False)
        check_distribution_rows(d0, "start", row_sum=1.0)
    P_pi, _ = _chain(mdp.P, mdp.R, pi)
    out = np.empty((steps + 1, S))
    out[0] = d0
    for t in range(steps):
        out[t + 1] = out[t] @ P_pi
    return out


# --------------------------------------------------------------------------------------------
# Finite horizon, undiscounted (appendix B.2)
# --------------------------------------------------------------------------------------------


def _fh_evaluate(fh: FiniteHorizonMDP, pis: np.ndarray) -> np.ndarray:
    P_pi, R_pi = _chain(fh.P, fh.R, pis)  # (H, S, S), (H, S)
    v = np.zeros((fh.horizon + 1, fh.n_states))
    for h in range(fh.horizon - 1, -1, -1):
        v[h] = R_pi[h] + P_pi[h] @ v[h + 1]
    return v


def finite_horizon_evaluate(fh: FiniteHorizonMDP, policy: ArrayLike) -> np.ndarray:
    r"""Values of a (non-stationary) policy in a finite-horizon MDP (thesis appendix B.2).

    .. math:: V_H = 0, \qquad V_h = R^{\pi_h} + P^{\pi_h} V_{h+1}, \quad h = H-1, \dots, 0,

    so :math:`V_0 = \sum_{t=0}^{H-1} \big(\prod_{i<t} P^{\pi_i}\big) R^{\pi_t}` (undiscounted).

    Parameters
    ----------
    fh : FiniteHorizonMDP
    policy : (S,), (S, A), (H, S) or (H, S, A) array_like
        Stationary or time-indexed policy (see :func:`tabular.time_policy_matrix`).

    Returns
    -------
    (H + 1, S) ndarray
        Row ``h`` is :math:`V^\pi_h`; the last row is zero.
    """
    _check_record(fh, FiniteHorizonMDP, "fh")
    pis = time_policy_matrix(policy, fh.horizon, fh.n_states, fh.n_actions)
    return _fh_evaluate(fh, pis)


def backward_induction(fh: FiniteHorizonMDP) -> FiniteHorizonResult:
    r"""Optimal values and policy of a finite-horizon MDP (thesis appendix B.2).

    .. math:: V^*_H = 0, \qquad Q^*_h = R + P V^*_{h+1}, \qquad V^*_h = \max_a Q^*_h,
              \qquad \pi_h = \arg\max_a Q^*_h

    with ties broken to the lowest action index as in :func:`greedy_policy`.

    Parameters
    ----------
    fh : FiniteHorizonMDP

    Returns
    -------
    FiniteHorizonResult
        ``v`` ``(H + 1, S)``, ``q`` ``(H, S, A)``, ``policy`` ``(H, S)``.
    """
    _check_record(fh, FiniteHorizonMDP, "fh")
    H, S, A = fh.horizon, fh.n_states, fh.n_actions
    v = np.zeros((H + 1, S))
    q = np.empty((H, S, A))
    for h in range(H - 1, -1, -1):
        q[h] = _lookahead(fh.P, fh.R, 1.0, v[h + 1])
        v[h] = q[h].max(axis=-1)
    return FiniteHorizonResult(v=v, q=q, policy=_greedy(q))


def finite_horizon_value_gap(
    fh: FiniteHorizonMDP, fh_hat: FiniteHorizonMDP, policy: ArrayLike
) -> np.ndarray:
    r"""Value difference :math:`V^\pi_h - \hat V^\pi_h` of one policy in two finite-horizon MDPs.

    Cancellation-free backward recursion (appendix B.2), with :math:`D_H = 0`:

    .. math:: D_h = (R^{\pi_h} - \hat R^{\pi_h}) + \hat P^{\pi_h} D_{h+1}
                    + (P^{\pi_h} - \hat P^{\pi_h}) V^\pi_{h+1}

    Parameters
    ----------
    fh, fh_hat : FiniteHorizonMDP
        Must share ``S``, ``A`` and ``horizon``.
    policy : (S,), (S, A), (H, S) or (H, S, A) array_like

    Returns
    -------
    (H + 1, S) ndarray
        Row ``h`` is :math:`V^\pi_h - \hat V^\pi_h`; the last row is zero.
    """
    _check_record(fh, FiniteHorizonMDP, "fh")
    _check_record(fh_hat, FiniteHorizonMDP, "fh_hat")
    _check_same_space(fh, fh_hat, "fh", "fh_hat")
    pis = time_policy_matrix(policy, fh.horizon, fh.n_states, fh.n_actions)
    v = _fh_evaluate(fh, pis)
    P_hat_pi, _ = _chain(fh_hat.P, fh_hat.R, pis)
    dP_pi, dR_pi = _chain(fh.P - fh_hat.P, fh.R - fh_hat.R, pis)
    d = np.zeros_like(v)
    for h in range(fh.horizon - 1, -1, -1):
        d[h] = dR_pi[h] + P_hat_pi[h] @ d[h + 1] + dP_pi[h] @ v[h + 1]
    return d


# --------------------------------------------------------------------------------------------
# Multi-time option models (appendix B.3)
# --------------------------------------------------------------------------------------------


def option_chain(om: OptionModel, policy: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    r"""Discounted chain and reward of a policy over options (Eq. 4.1 for appendix B.3 models).

    .. math:: P^\pi_{s,s'} = \sum_o \pi(o \mid s) P^o_{s,s'}, \qquad
              R^\pi_s = \sum_o \pi(o \mid s) R^o_s

    ``P_pi`` is sub-stochastic (row sums at most ``gamma``): the discount is inside it.

    Parameters
    ----------
    om : OptionModel
    policy : (S,) int array_like or (S, O) float array_like

    Returns
    -------
    P_pi : (S, S) ndarray
    R_pi : (S,) ndarray
    """
    _check_record(om, OptionModel, "om")
    pi = policy_matrix(policy, om.n_states, om.n_options)
    return _chain(om.P, om.R, pi)


def _option_evaluate(om: OptionModel, pi: np.ndarray) -> np.ndarray:
    P_pi, R_pi = _chain(om.P, om.R, pi)
    return _solve(np.eye(om.n_states) - P_pi, R_pi, "V^pi")


def option_evaluate(om: OptionModel, policy: ArrayLike) -> np.ndarray:
    r"""Exact value of a policy over options (appendix B.3; Sutton et al. 1999).

    .. math:: V^\pi = R^\pi + P^\pi V^\pi \iff V^\pi = (I - P^\pi)^{-1} R^\pi

    No extra ``gamma``: the multi-time model ``P`` already discounts. In code:
    ``np.linalg.solve(I - P_pi, R_pi)``.

    Parameters
    ----------
    om : OptionModel
    policy : (S,) int array_like or (S, O) float array_like

    Returns
    -------
    (S,) ndarray
    """
    _check_record(om, OptionModel, "om")
    return _option_evaluate(om, policy_matrix(policy, om.n_states, om.n_options))


def option_value_gap(om: OptionModel, om_hat: OptionModel, policy: ArrayLike) -> np.ndarray:
    r"""Value difference :math:`V^\pi - \hat V^\pi` of a policy over two option models.

    Cancellation-free identity (appendix B.3 analogue of :func:`value_gap`):

    .. math:: (I - \hat P^\pi)(V^\pi - \hat V^\pi)
              = (R^\pi - \hat R^\pi) + (P^\pi - \hat P^\pi) V^\pi

    Parameters
    ----------
    om, om_hat : OptionModel
        Must share ``S``, the number of options ``O`` and ``gamma``.
    policy : (S,) int array_like or (S, O) float array_like

    Returns
    -------
    (S,) ndarray
    """
    _check_record(om, OptionModel, "om")
    _check_record(om_hat, OptionModel, "om_hat")
    _check_same_space(om, om_hat, "om", "om_hat")
    pi = policy_matrix(policy, om.n_states, om.n_options)
    v = _option_evaluate(om, pi)
    P_hat_pi, _ = _chain(om_hat.P, om_hat.R, pi)
    dP_pi, dR_pi = _chain(om.P - om_hat.P, om.R - om_hat.R, pi)
    return _solve(np.eye(om.n_states) - P_hat_pi, dR_pi + dP_pi @ v, "V^pi - V_hat^pi")


def option_value_iteration(
    om: OptionModel, *, tol: float = 1e-10, max_iter: int = 100_000
) -> SolveResult:
    r"""Value iteration over options (appendix B.3).

    .. math:: V_k(s) = \max_o \Big[R^o_s + \sum_{s'} P^o_{s,s'} V_{k-1}(s')\Big]

    The backup is a :math:`\beta`-contraction in sup norm with
    :math:`\beta = \max_{s,o} \sum_{s'} P^o_{s,s'} \le \gamma` (the largest row sum of the
    multi-time model), and the certified bound is that of :func:`value_iteration` with
    :math:`\beta` in place of :math:`\gamma`. Using the actual row sums is valid (and tighter)
    also when rows exceed ``gamma`` by the :data:`tabular.PROB_ATOL` the record tolerates.

    Parameters
    ----------
    om : OptionModel
    tol : float, optional
        Target for the certified error bound, ``> 0``.
    max_iter : int, optional
        Maximum number of backups, ``>= 1``.

    Returns
    -------
    SolveResult
        As for :func:`value_iteration`, with ``q[s, o] = R[s, o] + P[s, o] @ v``.

    Raises
    ------
    ValueError
        If a row of ``om.P`` sums to 1 or more (possible only for ``gamma`` within
        ``PROB_ATOL`` of 1), so the backup is not a contraction.
    RuntimeError
        If the bound is still above ``tol`` after ``max_iter`` backups.
    """
    _check_record(om, OptionModel, "om")
    tol = _check_tol(tol)
    max_iter = check_scalar_int(max_iter, "max_iter", 1)
    beta = float(om.P.sum(axis=-1).max())
    if beta >= 1.0:
        raise ValueError(
            f"om.P has a row summing to {beta!r} >= 1, so the option backup is not a "
            f"contraction (om.gamma = {om.gamma!r})"
        )
    return _iterate_values(
        om.P, om.R, 1.0, beta, np.zeros(om.n_states), tol, max_iter, "option_value_iteration"
    )
