r"""Sharp simulation-lemma bounds: for each family of :mod:`simlemma.bounds`, the exact supremum
of the bounded quantity under the same premises, in every regime (our results; the ledger's
``beyond-*`` claims prove and check them, :mod:`proofs_check.claims.c04_9_beyond`).

The printed bounds are not always the supremum: Eq. 4.13 exceeds ``V_MAX`` when
``eps_r > (1 - gamma) V_MAX``; the options bound uses a negative overlap when
``(|S| - 1) eps_t > gamma``; twice Eq. 4.11 can exceed ``V_MAX``. Each function here has the
arguments of its printed counterparts (plus an optional ``n_states`` where the size of the
models changes the answer), is attained by the witness of the same name in
:mod:`simlemma.witnesses`, and never exceeds the printed bounds of its family. They are
re-exported by :mod:`simlemma.bounds` and listed in its registry (``BoundInfo.sharp``).
Conventions (argument ranges, broadcasting, ``float`` for scalars, errors naming the argument)
are those of :mod:`simlemma.bounds`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from tabular._validation import as_float_array, check_integer

from ._bound_kernels import (
    _EPS_R_HINT,
    _EPS_R_VMAX_HINT,
    Bound,
    _all_scalar,
    _broadcast,
    _discounted_args,
    _drift_args,
    _finite_args,
    _finite_float_args,
    _l1_drift_kernel,
    _options_args,
    _options_kernel,
    _result,
    _tight_finite_kernel,
    _tight_kernel,
    _tight_vmax_kernel,
)

__all__ = [
    "l1_drift_sharp",
    "optimal_policy_loss_sharp",
    "options_sharp",
    "sharp",
    "sharp_finite",
    "sharp_vmax",
]


def _single_state(n_states: object) -> np.ndarray | None:
    """``n_states == 1`` as a bool array, or ``None`` for models of any size."""
    if n_states is None:
        return None
    _finite_float_args(n_states=n_states)
    return check_integer(n_states, "n_states", 1) == 1


def _with_single_state(value, single_value, one, scalar, func):
    """``value`` where the models have 2+ states, ``single_value`` where ``one`` is True."""
    if one is not None:
        value, single_value, one = _broadcast(bound=value, single=single_value, n_states=one)
        value = np.where(one, single_value, value)
    return _result(value, scalar, func)


def sharp(
    gamma: ArrayLike,
    eps_t: ArrayLike,
    eps_r: ArrayLike,
    r_max: ArrayLike = 1.0,
    *,
    n_states: ArrayLike | None = None,
) -> Bound:
    r"""Exact supremum of ``|V^pi_s - V_hat^pi_s|`` under Theorem 1's premises (Eq. 4.2-4.3).

    .. math::

        \sup |V^\pi_s - \hat V^\pi_s| =
        \begin{cases} \text{Eq. 4.11} & |S| \ge 2 \\
                      \epsilon_R / (1 - \gamma) & |S| = 1 \end{cases}

    over all pairs of MDPs with rewards in ``[0, r_max]``, ``||P_s - P_hat_s||_1 <= eps_t``
    and ``|R - R_hat| <= eps_r``, every policy and state. For two or more states this is
    :func:`simlemma.bounds.tight` itself: Eq. 4.11 is attained in every regime by the two-state
    pair of Sec. 4.1.4 (:func:`simlemma.witnesses.sharp`), and it never exceeds
    ``V_MAX = r_max / (1 - gamma)`` (it equals it at ``eps_r = r_max``). With one state both
    models return all mass to it, so only rewards differ (ledger ``beyond-small-S``).

    Parameters
    ----------
    gamma, eps_t, eps_r, r_max : array_like
        As in :func:`simlemma.bounds.tight`.
    n_states : array_like of int, optional
        Number of states ``|S| >= 1`` of the models; default ``None``: models of any size
        (the supremum is then Eq. 4.11).

    Returns
    -------
    float or ndarray
        The supremum, of the broadcast shape of the arguments (a ``float`` for scalars).

    Raises
    ------
    ValueError
        If an argument is NaN, infinite or outside its range, naming it and its value.
    """
    scalar = _all_scalar(gamma, eps_t, eps_r, r_max, n_states)
    g, et, er, r = _discounted_args(gamma, eps_t, eps_r, r_max, "r_max", _EPS_R_HINT)
    one = _single_state(n_states)
    return _with_single_state(_tight_kernel(g, et, er, r), er / (1.0 - g), one, scalar, "sharp")


def sharp_vmax(
    gamma: ArrayLike,
    eps_t: ArrayLike,
    eps_r: ArrayLike,
    v_max: ArrayLike,
    *,
    n_states: ArrayLike | None = None,
) -> Bound:
    r"""Exact supremum under Theorem 2's premises: ``min(Eq. 4.13, v_max)`` for every ``eps_r``.

    .. math::

        \sup |V^\pi_s - \hat V^\pi_s| = \min\left(
            \frac{\epsilon_R + \gamma \frac{\epsilon_T}{2} V_{MAX}}{1 - \gamma(1 - \epsilon_T/2)},
            V_{MAX}\right) \quad (|S| \ge 2)

    over pairs with non-negative rewards and every value in ``[0, v_max]``. Eq. 4.13 minus
    ``v_max`` is ``(eps_r - (1 - gamma) v_max) / (1 - gamma (1 - eps_t / 2))``, so the minimum
    is Eq. 4.13 exactly when ``eps_r <= (1 - gamma) v_max`` (attained by the pair of
    Sec. 4.2.1) and ``v_max`` otherwise (attained by one self-looping state with reward
    ``(1 - gamma) v_max`` in ``M`` and 0 in ``M_hat``); ledger ``beyond-thm-2``. With one state,
    ``min(eps_r / (1 - gamma), v_max)``.

    Parameters
    ----------
    gamma, eps_t, eps_r, v_max : array_like
        As in :func:`simlemma.bounds.tight_vmax`.
    n_states : array_like of int, optional
        Number of states ``|S| >= 1``; default ``None`` (any size).

    Returns
    -------
    float or ndarray
        The supremum (a ``float`` for scalar arguments), never above ``v_max``.

    Raises
    ------
    ValueError
        If an argument is NaN, infinite or outside its range, naming it and its value.
    """
    scalar = _all_scalar(gamma, eps_t, eps_r, v_max, n_states)
    g, et, er, v = _discounted_args(gamma, eps_t, eps_r, v_max, "v_max", _EPS_R_VMAX_HINT)
    one = _single_state(n_states)
    value = np.minimum(_tight_vmax_kernel(g, et, er, v), v)
    single = np.minimum(er / (1.0 - g), v)
    return _with_single_state(value, single, one, scalar, "sharp_vmax")


def sharp_finite(
    horizon: ArrayLike,
    eps_t: ArrayLike,
    eps_r: ArrayLike,
    r_max: ArrayLike = 1.0,
    *,
    n_states: ArrayLike | None = None,
) -> Bound:
    r"""Exact supremum of the step-0 value gap over ``H`` undiscounted steps (appendix B.2).

    For two or more states this is :func:`simlemma.bounds.tight_finite`: appendix B.2's
    improved bound is attained in every regime by the Sec. 4.1.4 pair run for ``H`` steps, and
    it never exceeds ``H r_max``. With one state only rewards can differ and the supremum is
    ``eps_r H``.

    Parameters
    ----------
    horizon, eps_t, eps_r, r_max : array_like
        As in :func:`simlemma.bounds.tight_finite`.
    n_states : array_like of int, optional
        Number of states ``|S| >= 1``; default ``None`` (any size).

    Returns
    -------
    float or ndarray
        The supremum (a ``float`` for scalar arguments).

    Raises
    ------
    ValueError
        If an argument is NaN, infinite, out of range, or ``horizon`` is not an integer.
    """
    scalar = _all_scalar(horizon, eps_t, eps_r, r_max, n_states)
    h, et, er, r = _finite_args(horizon, eps_t, eps_r, r_max)
    one = _single_state(n_states)
    value = _tight_finite_kernel(h, et, er, r)
    return _with_single_state(value, er * h, one, scalar, "sharp_finite")


def options_sharp(
    gamma: ArrayLike,
    eps_t: ArrayLike,
    eps_r: ArrayLike,
    n_states: ArrayLike,
    r_max: ArrayLike = 1.0,
    *,
    zero_diagonal: bool = True,
) -> Bound:
    r"""Exact supremum of the options value gap (Sec. 4.1.6, appendix B.3), every ``eps_t``.

    .. math::

        \sup |V^{\pi_{o^*}}_s - V^{\pi_{\hat o}}_s| = \frac{R_{MAX}}{1-\gamma}
            - \frac{R_{MAX} - \epsilon_R}{1 - \max(0,\ \gamma - k\,\epsilon_T)}, \qquad
            k = |S| - 1

    **Premise: a zero diagonal** (the default, ``zero_diagonal=True``): the multi-time models
    of both option sets have ``P^o[s, s] = 0``, as appendix B.3 assumes (a phi-relative option
    never ends in the abstract state it started in), so only the ``|S| - 1`` off-diagonal
    entries of a row can differ. For models whose diagonal may be non-zero pass
    ``zero_diagonal=False``: all ``|S|`` entries can differ and the supremum has ``k = |S|``
    (6.4 against 5.5 at ``gamma = 0.9, eps_t = 0.05, eps_r = 0.1, |S| = 3``); this is the
    value :func:`simlemma.compare` uses when either model has a non-zero diagonal.

    The overlap of two multi-time rows is at least ``max(0, gamma - k eps_t)``; the printed
    bound (:func:`simlemma.bounds.options_tight`, with ``|S| - 1``) uses ``gamma - (|S| - 1)
    eps_t`` even when it is negative. So with a zero diagonal this equals the printed bound
    when ``(|S| - 1) eps_t <= gamma`` and is ``r_max / (1 - gamma) - (r_max - eps_r)``,
    strictly smaller unless ``eps_r = r_max``, otherwise. Attained in every case
    (:func:`simlemma.witnesses.options_sharp`, with the same ``zero_diagonal``); proved in the
    ledger's ``beyond-options``. In code: the printed bound's form with ``k eps_t`` clipped at
    ``gamma``.

    Parameters
    ----------
    gamma, eps_t, eps_r, n_states, r_max : array_like
        As in :func:`simlemma.bounds.options_tight` (``eps_t`` per entry, ``n_states >= 2``).
    zero_diagonal : bool, optional
        Whether both models have a zero diagonal (appendix B.3's premise; default ``True``).

    Returns
    -------
    float or ndarray
        The supremum (a ``float`` for scalar arguments).

    Raises
    ------
    ValueError
        If an argument is NaN, infinite, out of range, or ``n_states`` is not an integer.
    TypeError
        If ``zero_diagonal`` is not a bool.
    """
    if not isinstance(zero_diagonal, bool | np.bool_):
        raise TypeError(f"zero_diagonal = {zero_diagonal!r} must be True or False")
    scalar = _all_scalar(gamma, eps_t, eps_r, n_states, r_max)
    g, et, er, n, r = _options_args(gamma, eps_t, eps_r, n_states, r_max)
    k = n - 1.0 if zero_diagonal else n
    value = _options_kernel(g, np.minimum(k * et, g), er, r)
    return _result(value, scalar, "options_sharp")


def optimal_policy_loss_sharp(
    gamma: ArrayLike,
    eps_t: ArrayLike,
    eps_r: ArrayLike,
    r_max: ArrayLike = 1.0,
    *,
    v_max: ArrayLike | None = None,
) -> Bound:
    r"""Exact supremum of the loss ``V^*_s - V^{\hat\pi^*}_s`` of Sec. 4.1.5.

    .. math::

        \sup\,(V^{\pi^*}_s - V^{\hat\pi^*}_s) = \min(2\,\text{Eq. 4.11},\ V_{MAX})

    with ``V_MAX = r_max / (1 - gamma)`` under Theorem 1's premises, and
    ``min(2 Eq. 4.13, v_max)`` under Theorem 2's (pass ``v_max``). The factor 2 of Sec. 4.1.5
    is attained whenever twice the bound stays below ``V_MAX``; beyond, the loss is capped by
    ``V_MAX`` because both values lie in ``[0, V_MAX]`` (ledger ``beyond-sec-4.1.5``). The
    supremum is over models of any size; the witness
    (:func:`simlemma.witnesses.optimal_policy_loss_sharp`) has three states and attains it when
    the estimate's optimal policy breaks a tie against the true model, and approaches it
    through strictly optimal estimated policies otherwise.

    Parameters
    ----------
    gamma, eps_t, eps_r : array_like
        As in :func:`simlemma.bounds.tight`.
    r_max : array_like, optional
        Reward range ``[0, r_max]`` (Theorem 1's premises). Not used with ``v_max``.
    v_max : array_like, optional
        Theorem 2's premises instead: rewards non-negative, values in ``[0, v_max]``.

    Returns
    -------
    float or ndarray
        The supremum (a ``float`` for scalar arguments).

    Raises
    ------
    ValueError
        If an argument is NaN, infinite or outside its range, or ``r_max`` is given with
        ``v_max``.
    """
    if v_max is None:
        scalar = _all_scalar(gamma, eps_t, eps_r, r_max)
        g, et, er, r = _discounted_args(gamma, eps_t, eps_r, r_max, "r_max", _EPS_R_HINT)
        value = np.minimum(2.0 * _tight_kernel(g, et, er, r), r / (1.0 - g))
    else:
        if np.any(as_float_array(r_max, "r_max") != 1.0):
            raise ValueError(f"r_max = {r_max!r} is not used with v_max; pass v_max only")
        scalar = _all_scalar(gamma, eps_t, eps_r, v_max)
        g, et, er, v = _discounted_args(gamma, eps_t, eps_r, v_max, "v_max", _EPS_R_VMAX_HINT)
        value = np.minimum(2.0 * _tight_vmax_kernel(g, et, er, v), v)
    return _result(value, scalar, "optimal_policy_loss_sharp")


def l1_drift_sharp(eps_t: ArrayLike, t: ArrayLike) -> Bound:
    r"""Exact supremum of ``||P^t_{s_0} - P_hat^t_{s_0}||_1`` given one-step L1 error ``eps_t``.

    .. math:: \sup \|P^t_{s_0} - \hat P^t_{s_0}\|_1 = 2\left(1 - (1 - \epsilon_T/2)^t\right)

    This is :func:`simlemma.bounds.l1_drift_from_overlap` (Eq. 4.10 via Eq. 4.8), which is
    already sharp: a state that keeps all its mass in ``M`` while ``M_hat`` leaks ``eps_t / 2``
    of it per step into an absorbing state attains it, and the same pair attains Eq. 4.10's
    overlap
    ``(1 - eps_t / 2)^t`` (:func:`simlemma.witnesses.l1_drift_sharp`). The printed L1
    recursion's ``t eps_t`` (:func:`simlemma.bounds.l1_drift`) exceeds it for every ``t >= 2`` and
    ``eps_t > 0``.

    Parameters
    ----------
    eps_t, t : array_like
        As in :func:`simlemma.bounds.l1_drift_from_overlap`.

    Returns
    -------
    float or ndarray
        The supremum, in ``[0, 2]`` (a ``float`` for scalar arguments).
    """
    scalar = _all_scalar(eps_t, t)
    et, steps = _drift_args(eps_t, t)
    return _result(_l1_drift_kernel(et, steps), scalar, "l1_drift_sharp")
