r"""The thesis's update rules, each written once against the Python array API.

Every function here is one equation: a pure function of arrays that broadcasts over leading
axes (a next-state axis, where there is one, is the last), trusts its inputs (the public
wrappers of :mod:`tabular.backups` and the deep-RL layer validate them) and computes with the
namespace of its arguments (``xp = array_namespace(...)``, from ``array-api-compat``), so the
same code runs on numpy arrays, torch tensors (any float dtype; gradients flow through every
rule where the rule is differentiable) and any other array-API library, and returns the
caller's array type. Python scalars stay Python scalars and take part in broadcasting; a call
whose arguments are all Python scalars computes with numpy.

Notation (README): ``r`` rewards, ``v_next`` / ``v`` next-state values, ``gamma`` the
discount (per sample: ``gamma * (1 - terminated)`` gives no bootstrap at terminals),
``eps_t`` an **L1** radius (total variation ``eps_t / 2``), ``v_max`` :math:`V_{MAX}`.

==============================  ================================================  ============
rule                            in code                                           thesis
==============================  ================================================  ============
:func:`td_target`               ``r + gamma * v_next``                            Eq. 2.5
:func:`q_learning_update`       ``q + alpha * (target - q)``                      Eq. 2.1
:func:`bbe_target`              ``r + bonus + gamma * v_next``                    Eq. 2.7
:func:`vmi_target`              ``r + gamma*(w*v_max + (1-w)*v_next)``            Eq. 6.3-6.4
:func:`vmi_weight`              ``clip(kappa/(gamma*v_max) * bonus, 0, 1)``       Eq. 6.5
:func:`q_plus`                  ``kappa*q + (1-kappa)*q_max``                     Eq. 5.1
:func:`doie_target`             ``r + gamma * max_a' q_plus(q', kappa', q_max)``  Eq. 5.2
:func:`doie_action`             ``argmax_a q_plus(q, kappa, q_max)``              Eq. 5.3
:func:`knownness`               ``1 / (1 + (d_min/d0)**2)``                       Eq. 5.6, 5.9
:func:`optimistic_d_min`        ``max(d_min - eps, 0)``                           Eq. 5.8
:func:`clip_target`             ``min(y, v_max)``                                 ch. 6 fn. 3
:func:`cfn_bonus`               ``sqrt(mean(f**2, -1))``                          Eq. 3.4
:func:`cfn_priority`            ``alpha/n_updates + (1-alpha)*mean(f**2, -1)``    Eq. 3.5
:func:`expected_value`          ``p @ v`` (``sum(p * v, -1)`` for batched ``v``)  Eq. 6.2
:func:`empirical_expectation`   ``r + gamma * p @ v``                             Sec. 6.1.1
:func:`mbie_expectation`        ``max_{||q-p||_1 <= eps_t} q @ v``                Eq. 6.1
:func:`mbie_eb_expectation`     ``bonus + gamma * p @ v`` (plus ``r``)            Sec. 6.1.2
:func:`vmi_expectation`         :func:`vmi_target` in expectation over ``p``      Eq. 6.3
:func:`distributional_mbie`     the mean of D.1's shifted target distribution     App. D.1
==============================  ================================================  ============

Inputs (checked at the top of every rule, cheaply: the deep-RL layer calls the rules on every
step, so no check reads an array's values or synchronises a device):

* **Kinds.** An argument is a Python real number or an array of an array-API library (numpy,
  torch, array-api-strict, ...). Anything else (a list, a string, a complex number, ``None``
  where no default allows it) is refused with a ``TypeError`` naming the argument.
* **Dtypes.** float32 and float64 arrays (and wider floats) are computed as given. Integer
  and boolean arrays are promoted to their backend's default floating dtype (numpy and
  array-api-strict: float64; torch: ``torch.get_default_dtype()``, float32 unless changed);
  float16 and bfloat16 arrays to float32, and the rule computes in float32 (their own
  precision would cost the sort-based rules digits). Python ``int`` and ``bool`` arguments
  count as floats (``True`` is 1.0). Complex arrays are refused (``TypeError``). The result
  then has the dtype the backend's promotion gives the (promoted) arguments, and always the
  caller's namespace and device: array type in equals array type out.
* **NaN and infinity.** A number on the host (a Python number or a numpy scalar) that is NaN
  or infinite is refused with a ``ValueError`` naming the argument and the value. Array
  entries are not inspected: a NaN entry makes every output entry that depends on it NaN,
  and an infinite entry gives what IEEE arithmetic gives (the formula's limit where it has
  one, e.g. ``knownness(inf, d0) = 0``; NaN where it is indeterminate, e.g. ``inf - inf``),
  identically on numpy (the compiled path included), torch and array-api-strict. A rule
  never turns a NaN into a finite number. :func:`doie_action` returns indices: a NaN value
  counts as the largest (numpy's and torch's ``argmax``).
* **Degenerate parameters.** A number on the host the formula divides by must be
  positive (``d0`` of :func:`knownness`; ``gamma`` and ``v_max`` of :func:`vmi_weight`);
  ``ValueError`` otherwise. :func:`cfn_priority` takes an update count below 1 (a state not
  yet drawn) as 1. An array-valued divisor is not inspected: its entries must be positive
  (a zero entry gives inf or NaN, as IEEE division does).
* **Shapes.** The axis a rule reduces over (the next states of ``p`` and ``v``, the actions
  of DOIE's ``q``, the ``d`` outputs of the coin-flip network) must exist and be non-empty:
  a Python number, a 0-d array or an empty last axis there is refused with a ``ValueError``
  naming the argument and its shape. Empty batches (a zero-length leading axis) are fine and
  give an empty result of the batch's shape.

The sort-based :func:`mbie_expectation` and :func:`distributional_mbie` use the standard's
``argsort(stable=True)``, ``take_along_axis`` and ``cumulative_sum`` (exact on every backend);
on float64 numpy arrays :func:`mbie_expectation` runs the compiled kernels of
:mod:`tabular.optimistic` instead (the fast path), and the tests check that both give the same
numbers (with a NaN or infinite entry the compiled path hands the call to the array-API one, so
that non-finite inputs give the same answer on every backend). The compiled whole-solve loops
of :mod:`tabular._kernels` are these rules' compiled twins (numba cannot run array-API code);
the tests check that they agree.
"""

from __future__ import annotations

import math
from typing import Any

import array_api_compat
import numpy as np
from array_api_compat import array_namespace

from ._validation import _describe, check_last_axis, check_positive_number, real_input

__all__ = [
    "namespace",
    "td_target",
    "q_learning_update",
    "bbe_target",
    "vmi_target",
    "vmi_weight",
    "q_plus",
    "doie_target",
    "doie_action",
    "knownness",
    "optimistic_d_min",
    "clip_target",
    "cfn_bonus",
    "cfn_priority",
    "expected_value",
    "empirical_expectation",
    "mbie_expectation",
    "mbie_eb_expectation",
    "vmi_expectation",
    "distributional_mbie",
]


def namespace(*xs: Any) -> Any:
    """The array namespace of the array arguments (Python scalars and ``None`` ignored);
    numpy's (array-api-compat's wrapper) when every argument is a Python scalar.

    ``TypeError`` naming the position of an argument that is neither an array nor a Python
    scalar (a list, a string), or when the arrays come from several libraries.
    """
    try:
        return array_namespace(*xs)
    except TypeError:
        if all(x is None or isinstance(x, (bool, int, float)) for x in xs):
            return array_api_compat.array_namespace(np.empty(0))
        for i, x in enumerate(xs):
            if x is None or isinstance(x, (bool, int, float)):
                continue
            try:
                array_namespace(x)
            except TypeError:
                raise TypeError(
                    f"argument {i} of namespace() must be an array or a Python scalar, got "
                    f"{_describe(x)}"
                ) from None
        raise


def _as(xp: Any, x: Any, like: Any) -> Any:
    """``x`` as an array of ``like``'s namespace, dtype and device (Python scalars too).
    ``like`` is floating (the rules promote their arguments first), so a Python-number
    parameter is never truncated to an integer."""
    if isinstance(x, (bool, int, float)):
        return xp.asarray(x, dtype=like.dtype, device=array_api_compat.device(like))
    return x


# --------------------------------------------------------------------------------------------
# Targets for sampled transitions
# --------------------------------------------------------------------------------------------


def td_target(r: Any, v_next: Any, gamma: Any) -> Any:
    r"""The one-step (Q-learning, DQN) target (thesis Eq. 2.5).

    .. math:: y = r + \gamma\, V(s'), \qquad V(s') = \max_{a'} Q(s', a')

    In code: ``r + gamma * v_next``; ``gamma = 0`` at a terminal transition.
    Shapes: any mutually broadcastable shapes. Inputs as the module docstring says (integer,
    boolean and float16 arrays promoted, NaN or infinite Python numbers refused).
    """
    r, v_next, gamma = real_input(r, "r"), real_input(v_next, "v_next"), real_input(gamma, "gamma")
    return r + gamma * v_next


def q_learning_update(q: Any, target: Any, alpha: Any) -> Any:
    r"""Q-learning's update towards a target (thesis Eq. 2.1).

    .. math:: Q \leftarrow (1 - \alpha)\,Q + \alpha\, y

    In code: ``q + alpha * (target - q)`` (the same value, one multiplication fewer).
    Inputs as the module docstring says.
    """
    q, target, alpha = real_input(q, "q"), real_input(target, "target"), real_input(alpha, "alpha")
    return q + alpha * (target - q)


def bbe_target(r: Any, v_next: Any, bonus: Any, gamma: Any) -> Any:
    r"""Bonus-based exploration target (thesis Eq. 2.7).

    .. math:: y = r + \mathcal B(s, a) + \gamma\, V(s')

    In code: ``r + bonus + gamma * v_next``, with ``v_next = max_a' Q(s', a')`` and ``bonus``
    the scaled bonus ``kappa * B(s, a)`` (Sec. 6.2.2). At a terminal transition the caller
    passes ``gamma = 0`` (or ``v_next = 0``): the bonus is still added there, unlike VMI's
    optimism (:func:`vmi_target`).

    Shapes: any mutually broadcastable shapes; returns the broadcast shape. Inputs as the
    module docstring says.
    """
    r, v_next = real_input(r, "r"), real_input(v_next, "v_next")
    bonus, gamma = real_input(bonus, "bonus"), real_input(gamma, "gamma")
    return r + bonus + gamma * v_next


def vmi_target(r: Any, v_next: Any, weight: Any, v_max: Any, gamma: Any) -> Any:
    r"""V_MAX-interpolation target for a sampled transition (thesis Eq. 6.4; Eq. 6.3).

    .. math:: y = r + \gamma\,\big(w\,V_{MAX} + (1 - w)\,V(s')\big)

    In code: ``r + gamma * (weight * v_max + (1 - weight) * v_next)``. Eq. 6.3 is
    ``weight = eps_t / 2``; Eq. 6.4 is ``weight = lambda * B(s, a)`` (:func:`vmi_weight`).
    With ``weight`` in ``[0, 1]`` the target is a convex combination of the empirical target
    and ``r + gamma * v_max``, hence at most ``V_MAX`` when ``v_next <= V_MAX`` and
    ``r <= (1 - gamma) V_MAX``; at a terminal transition (``gamma = 0``) it adds no optimism.

    Shapes: any mutually broadcastable shapes; returns the broadcast shape. Inputs as the
    module docstring says.
    """
    r, v_next = real_input(r, "r"), real_input(v_next, "v_next")
    weight, v_max = real_input(weight, "weight"), real_input(v_max, "v_max")
    gamma = real_input(gamma, "gamma")
    return r + gamma * (weight * v_max + (1.0 - weight) * v_next)


def vmi_weight(kappa: Any, bonus: Any, gamma: float, v_max: Any) -> Any:
    r"""VMI weight from a bonus scale (thesis Eq. 6.5 and Eq. 6.4's :math:`\lambda \mathcal B`).

    .. math:: w = \mathrm{clip}\big(\lambda\,\mathcal B(s, a),\ 0,\ 1\big), \qquad
              \lambda = \frac{\kappa}{\gamma V_{MAX}}

    In code: ``clip(kappa / (gamma * v_max) * bonus, 0, 1)``. With this ``lambda`` the VMI
    update equals the BBE update with bonus ``kappa * B`` when ``V(s') = 0`` (Eq. 6.5);
    clipping keeps the target a convex combination (:func:`vmi_target`). ``gamma`` is the
    scalar discount (``> 0``), not a per-sample one, and ``v_max > 0``: as Python numbers
    they are checked (``ValueError`` at 0, where ``lambda`` is infinite); as arrays they are
    not inspected. Inputs otherwise as the module docstring says.
    """
    kappa, bonus = real_input(kappa, "kappa"), real_input(bonus, "bonus")
    gamma, v_max = real_input(gamma, "gamma"), real_input(v_max, "v_max")
    check_positive_number(gamma, "gamma", "lambda = kappa / (gamma * v_max) divides by it")
    check_positive_number(v_max, "v_max", "lambda = kappa / (gamma * v_max) divides by it")
    xp = namespace(kappa, bonus, v_max)
    lam = kappa / (gamma * v_max)
    w = lam * bonus
    if type(w) is float:  # every argument a Python number (numpy scalars stay numpy's)
        return min(max(w, 0.0), 1.0)
    return xp.clip(w, 0.0, 1.0)


def q_plus(q: Any, knownness: Any, q_max: Any) -> Any:
    r"""DOIE's optimistic action values (thesis Eq. 5.1).

    .. math:: Q^+(s, a) = \kappa(s, a)\,Q(s, a) + (1 - \kappa(s, a))\,Q_{MAX}(s, a)

    In code: ``knownness * q + (1 - knownness) * q_max``. It interpolates between the learned
    values (known pairs, ``kappa = 1``) and the optimistic envelope ``Q_MAX`` (unknown pairs,
    ``kappa = 0``). (Eq. 5.1's text claims ``Q_MAX >= Q*`` ensures ``Q+ >= Q``; that needs
    ``Q_MAX >= Q``, see ledger entry ``eq-5.1``.)

    Shapes: ``q``, ``knownness`` and ``q_max`` broadcast (typically ``(..., A)``). Inputs as
    the module docstring says.
    """
    q, knownness = real_input(q, "q"), real_input(knownness, "knownness")
    return _q_plus(q, knownness, real_input(q_max, "q_max"))


def _q_plus(q: Any, knownness: Any, q_max: Any) -> Any:
    return knownness * q + (1.0 - knownness) * q_max


def _action_axis(qp: Any, names: str) -> None:
    """The broadcast ``Q+`` of DOIE's rules needs a non-empty last axis of actions."""
    shape = getattr(qp, "shape", None)
    if shape is None or len(shape) == 0 or shape[-1] == 0:
        got = "()" if shape is None else str(tuple(shape))
        raise ValueError(
            f"{names} must broadcast to a shape (..., A) with A >= 1 actions on the last axis, "
            f"got shape {got}"
        )


def doie_target(r: Any, q_next: Any, knownness_next: Any, q_max_next: Any, gamma: Any) -> Any:
    r"""DOIE's bootstrap target (thesis Eq. 5.2): the next state's optimistic values.

    .. math:: y = r + \gamma \max_{a'} Q^+(s', a')

    In code: ``r + gamma * max(q_plus(q_next, knownness_next, q_max_next), axis=-1)``. The
    knownness is that of the *next* pairs ``(s', a')`` for every ``a'`` (Sec. 5.1: DOIE
    modulates only the next state's value, not the whole target).

    Shapes: ``q_next``, ``knownness_next``, ``q_max_next`` ``(..., A)``, ``A >= 1`` (an empty
    or missing action axis is refused); ``r`` and ``gamma`` broadcast against ``(...)``.
    Returns ``(...)``. Inputs otherwise as the module docstring says.
    """
    r, gamma = real_input(r, "r"), real_input(gamma, "gamma")
    q_next, q_max_next = real_input(q_next, "q_next"), real_input(q_max_next, "q_max_next")
    knownness_next = real_input(knownness_next, "knownness_next")
    xp = namespace(q_next, knownness_next, q_max_next, r, gamma)
    qp = _q_plus(q_next, knownness_next, q_max_next)
    _action_axis(qp, "q_next, knownness_next and q_max_next")
    return r + gamma * xp.max(qp, axis=-1)


def doie_action(q: Any, knownness: Any, q_max: Any) -> Any:
    r"""DOIE's greedy action (thesis Eq. 5.3): ``argmax_a Q^+(s, a)``, with the knownness of
    the current pairs ``(s, a)``; ties to the lowest action index, and a NaN value counts as
    the largest. ``(..., A) -> (...)``, ``A >= 1`` (an empty or missing action axis is
    refused). Inputs otherwise as the module docstring says."""
    q, q_max = real_input(q, "q"), real_input(q_max, "q_max")
    knownness = real_input(knownness, "knownness")
    xp = namespace(q, knownness, q_max)
    qp = _q_plus(q, knownness, q_max)
    _action_axis(qp, "q, knownness and q_max")
    return xp.argmax(qp, axis=-1)


def knownness(d_min: Any, d0: Any) -> Any:
    r"""Knownness kernel (thesis Eq. 5.6; Eq. 5.9 when ``d_min`` is Eq. 5.8's optimistic one).

    .. math:: \beta(d) = \frac{1}{1 + (d / d_0)^2}

    In code: ``1 / (1 + (d_min / d0) ** 2)``: 1 at distance 0, decaying to 0 like
    ``(d0 / d)^2`` (``d_min = inf``, "nothing observed yet", gives 0). ``d0 > 0`` is the
    length scale: a Python-number ``d0 <= 0`` is refused (``ValueError``); an array ``d0`` is
    not inspected. Inputs otherwise as the module docstring says.
    """
    d_min, d0 = real_input(d_min, "d_min"), real_input(d0, "d0")
    check_positive_number(d0, "d0", "the length scale of the kernel")
    z = d_min / d0
    return 1.0 / (1.0 + z * z)


def optimistic_d_min(d_min: Any, eps: Any) -> Any:
    r"""Distance to the epsilon-balls of a covering set (thesis Eq. 5.8).

    .. math:: \hat d_{\min}(x) = \max\{d_{\min}(x) - \epsilon,\ 0\}

    In code: ``max(d_min - eps, 0)``, where ``d_min`` is the distance to the nearest point of
    the covering set. Since every observed point lies within ``eps`` of the covering set,
    ``d_hat_min`` is at most the true distance, so ``knownness(d_hat_min) >= knownness``
    (Eq. 5.10). Inputs as the module docstring says.
    """
    d_min, eps = real_input(d_min, "d_min"), real_input(eps, "eps")
    xp = namespace(d_min, eps)
    diff = d_min - eps
    if type(diff) is float:  # both arguments Python numbers (numpy scalars stay numpy's)
        return max(diff, 0.0)
    # maximum, not clip: the same numbers (NaN propagates through both), and on numpy arrays
    # array-api-compat's clip costs 15 us against 4 (the knownness query calls this per batch)
    return xp.maximum(diff, xp.zeros_like(diff))


def clip_target(y: Any, v_max: Any) -> Any:
    r"""Targets clipped at :math:`V_{MAX}` during bootstrapping (thesis chapter 6, footnote 3).

    In code: ``min(y, v_max)``, elementwise. Inputs as the module docstring says.
    """
    y, v_max = real_input(y, "y"), real_input(v_max, "v_max")
    xp = namespace(y, v_max)
    if isinstance(y, (int, float)) and isinstance(v_max, (int, float)):
        return min(float(y), float(v_max))
    y = _as(xp, y, v_max)
    return xp.minimum(y, _as(xp, v_max, y))


def cfn_bonus(f: Any) -> Any:
    r"""The coin-flip network's bonus (thesis Eq. 3.4).

    .. math:: \mathcal B(s) = \sqrt{\tfrac{1}{d}\,\|f_\phi(s)\|^2} \approx \frac{1}{\sqrt{N(s)}}

    In code: ``sqrt(mean(f ** 2, axis=-1))`` over the ``d`` coin-flip outputs, last axis.
    ``(..., d) -> (...)``, ``d >= 1`` (a number, a 0-d array or ``d = 0`` is refused). Inputs
    otherwise as the module docstring says.
    """
    f = real_input(f, "f")
    check_last_axis(f, "f", "the d coin-flip outputs")
    xp = namespace(f)
    return xp.sqrt(xp.mean(f * f, axis=-1))


def cfn_priority(n_updates: Any, f: Any, alpha: float = 0.5) -> Any:
    r"""Replay priority of a state in the CFN buffer (thesis Eq. 3.5).

    .. math:: \mathrm{priority}(s) = \alpha \frac{1}{n_{updates}(s)}
              + (1 - \alpha) \frac{1}{d}\|f_\phi(s)\|^2

    In code: ``alpha / n_updates + (1 - alpha) * mean(f ** 2, axis=-1)`` (``alpha = 0.5`` in
    the thesis). ``n_updates (...)``, ``f (..., d) -> (...)``, ``d >= 1``.

    A count below 1 (a state not yet drawn in a minibatch, ``n_updates = 0``) is taken as 1,
    as :class:`deep.novelty.cfn.CFN` gives a new state its first priority, so the priority
    stays finite; a negative count on the host (a number) is refused (``ValueError``). Inputs
    otherwise as the module docstring says.
    """
    n_updates, f = real_input(n_updates, "n_updates"), real_input(f, "f")
    alpha = real_input(alpha, "alpha")
    check_last_axis(f, "f", "the d coin-flip outputs")
    xp = namespace(n_updates, f)
    if isinstance(n_updates, (float, np.generic)):
        if n_updates < 0.0:
            raise ValueError(f"n_updates = {float(n_updates)!r} is negative (a count of updates)")
        n = max(n_updates, 1.0)
    else:
        n = xp.clip(n_updates, 1.0, None)
    return alpha / n + (1.0 - alpha) * xp.mean(f * f, axis=-1)


# --------------------------------------------------------------------------------------------
# Expectations over a distribution row (tabular backups, any backend)
# --------------------------------------------------------------------------------------------


def _rows(p: Any, v: Any) -> tuple[Any, Any]:
    """``p (..., S)`` and ``v (S,)`` or ``(..., S)`` checked: real, ``S >= 1``, same ``S``."""
    p, v = real_input(p, "p"), real_input(v, "v")
    S = check_last_axis(p, "p", "the next states s'")
    n = check_last_axis(v, "v", "the values of the next states s'")
    if n != S:
        raise ValueError(
            f"v has {n} next-state values (shape {tuple(v.shape)}) where p has S = {S} next "
            f"states (shape {tuple(p.shape)})"
        )
    return p, v


def expected_value(p: Any, v: Any) -> Any:
    r"""``sum_s' p[..., s'] v[..., s']``: the empirical expectation of Eq. 6.2.

    In code: ``p @ v`` for a shared ``v (S,)`` (one matrix product), ``sum(p * v, axis=-1)``
    for per-row values. ``p (..., S)``, ``v (S,)`` or broadcastable ``(..., S)`` -> ``(...)``,
    ``S >= 1`` (a number, a 0-d array, an empty next-state axis or a ``v`` of another length
    is refused). Inputs otherwise as the module docstring says.
    """
    p, v = _rows(p, v)
    return _expected_value(p, v)


def _expected_value(p: Any, v: Any) -> Any:
    xp = namespace(p, v)
    if v.ndim == 1:
        if p.dtype != v.dtype:  # a matrix product does not promote on every backend (torch)
            dtype = xp.result_type(p, v)
            p, v = xp.astype(p, dtype), xp.astype(v, dtype)
        return p @ v
    return xp.sum(p * v, axis=-1)


def empirical_expectation(r: Any, p: Any, v: Any, gamma: Any) -> Any:
    r"""The empirical MDP's backup (thesis Sec. 6.1.1): :func:`td_target` in expectation,
    ``r + gamma * p @ v``. ``p (..., S)``; ``r``, ``gamma`` broadcast against ``(...)``.
    Inputs as :func:`expected_value` and the module docstring say."""
    return td_target(r, expected_value(p, v), gamma)


def _is_numpy64(*xs: Any) -> bool:
    """Every argument a float64 numpy array or a Python number (the compiled path's inputs)."""
    return all(
        isinstance(x, (int, float)) or (isinstance(x, np.ndarray) and x.dtype == np.float64)
        for x in xs
    ) and any(isinstance(x, np.ndarray) for x in xs)


def _broadcast(xp: Any, *xs: Any) -> list[Any]:
    shape = tuple(int(n) for n in xp.broadcast_shapes(*(x.shape for x in xs)))
    return [xp.broadcast_to(x, shape) for x in xs]


def _with_extra(xp: Any, p: Any, v: Any, v_max: Any) -> tuple[Any, Any]:
    """Broadcast ``p`` and ``v``; with ``v_max``, append the absorbing V_MAX state (mass 0)."""
    p, v = _broadcast(xp, p, v)
    if v_max is None:
        return p, v
    lead = tuple(p.shape[:-1])
    zero = xp.zeros((*lead, 1), dtype=p.dtype, device=array_api_compat.device(p))
    vm = xp.broadcast_to(xp.astype(_as(xp, v_max, v), v.dtype), (*lead, 1))
    return xp.concat([p, zero], axis=-1), xp.concat([v, vm], axis=-1)


def mbie_expectation(p: Any, v: Any, eps_t: Any, v_max: Any = None) -> Any:
    r"""The optimistic expectation of MBIE (thesis Eq. 6.1): ``max q @ v`` over the L1 ball.

    .. math:: \max_{q \in \Delta,\ \|q - p\|_1 \le \epsilon_T} q \cdot v
              = p \cdot v + \sum_{i} \mathrm{take}_i\,(v_b - v_i)

    where the states are walked in increasing ``v`` (stable order), ``b`` is the last state
    of that order (with ``v_max``: an appended absorbing state of value ``v_max``, the best
    one when ``v_max >= max(v)``) and ``take_i = clip(eps_t / 2 - before_i, 0, p_i)`` with
    ``before_i`` the mass strictly before state ``i`` in the order. In code:
    ``order = argsort(v, stable=True)``, ``before = cumulative_sum(p_sorted) - p_sorted``,
    then the sum. The best state's own term is ``take_b * 0``, so it needs no mask. Exact (the
    greedy rule of :func:`tabular.optimistic.optimistic_transition`), differentiable almost
    everywhere in ``p`` and ``v``.

    Shapes: ``p (..., S)``, ``v (S,)`` or broadcastable ``(..., S)``, ``S >= 1``, ``eps_t``
    broadcastable to ``(...)``; ``v_max`` a number or a 0-d array; returns ``(...)``. Inputs
    otherwise as :func:`expected_value` and the module docstring say; ``eps_t`` is meant in
    ``[0, 2]`` (an array is not inspected).
    """
    p, v = _rows(p, v)
    eps_t = real_input(eps_t, "eps_t")
    if v_max is not None:
        v_max = real_input(v_max, "v_max")
        if getattr(v_max, "ndim", 0) != 0:
            raise ValueError(
                f"v_max must be a number or a 0-d array, got shape {tuple(v_max.shape)}"
            )
    xp = namespace(p, v, eps_t, v_max)
    _check_batch_shapes(p, v, eps_t)
    if _is_numpy64(p, v, eps_t):
        # The compiled kernels of tabular.optimistic: the same numbers, one fused pass per row.
        from .optimistic import expectation_checked

        eps = np.asarray(eps_t, dtype=np.float64)
        vx = None if v_max is None else float(v_max)
        out = expectation_checked(p, v, eps, vx)
        # A NaN eps_t (or v_max) would read as 0 in the kernel's comparisons, and an infinite
        # value's terms differ in how they cancel: non-finite inputs take the array-API path,
        # so that they give the same answer on every backend. Finite p and v give a finite
        # out (its dot product sums every p_i * v_i), so this reads O(rows), not the data.
        if np.isfinite(out).all() and not np.isnan(eps).any() and (vx is None or math.isfinite(vx)):
            return out
    return _mbie_expectation_sorted(xp, p, v, eps_t, v_max)


def _check_batch_shapes(p: Any, v: Any, eps_t: Any) -> None:
    """The batch shapes of ``p (..., S)``, ``v (..., S)`` and ``eps_t (...)`` broadcast;
    ``ValueError`` naming the three and their shapes otherwise (not the backend's own
    message, which numbers its arguments)."""
    shapes = (tuple(p.shape[:-1]), tuple(v.shape[:-1]), tuple(getattr(eps_t, "shape", ())))
    try:
        np.broadcast_shapes(*shapes)
    except ValueError:
        raise ValueError(
            f"the batch shapes of p {shapes[0]}, v {shapes[1]} and eps_t {shapes[2]} do not "
            f"broadcast (p and v have shapes {tuple(p.shape)} and {tuple(v.shape)}: their "
            "last axis is the next state)"
        ) from None


def _mbie_expectation_sorted(xp: Any, p: Any, v: Any, eps_t: Any, v_max: Any) -> Any:
    """The array-API path of :func:`mbie_expectation` (any backend)."""
    pe, ve = _with_extra(xp, p, v, v_max)
    order = xp.argsort(ve, axis=-1, stable=True)
    vs = xp.take_along_axis(ve, order, axis=-1)
    ps = xp.take_along_axis(pe, order, axis=-1)
    before = xp.cumulative_sum(ps, axis=-1) - ps
    half = _as(xp, eps_t, vs) / 2.0
    take = xp.clip(half[..., None] - before, 0.0, None)
    take = xp.minimum(take, ps)
    vb = vs[..., -1:]
    return xp.sum(pe * ve, axis=-1) + xp.sum(take * (vb - vs), axis=-1)


def mbie_eb_expectation(r: Any, p: Any, v: Any, gamma: Any, bonus: Any) -> Any:
    r"""MBIE-EB's backup (thesis Sec. 6.1.2): :func:`bbe_target` in expectation over ``p``,
    ``r + bonus + gamma * p @ v``. ``p (..., S)``; the rest broadcast against ``(...)``.
    Inputs as :func:`expected_value` and the module docstring say."""
    return bbe_target(r, expected_value(p, v), bonus, gamma)


def vmi_expectation(r: Any, p: Any, v: Any, gamma: Any, weight: Any, v_max: Any) -> Any:
    r"""V_MAX interpolation's backup (thesis Eq. 6.3): :func:`vmi_target` in expectation,
    ``r + gamma * (weight * v_max + (1 - weight) * p @ v)``. Inputs as
    :func:`expected_value` and the module docstring say."""
    return vmi_target(r, expected_value(p, v), weight, v_max, gamma)


def distributional_mbie(r: Any, p: Any, v: Any, gamma: Any, eps_t: Any, v_max: Any) -> Any:
    r"""Distributional MBIE (thesis appendix D.1) on a row's tabular target distribution.

    The targets ``y_s' = r + gamma * v[s']`` carry probabilities ``p[s']``; the lowest
    ``eps_t / 2`` of that mass (an atom split if needed) moves to the absorbing state's target
    ``r + gamma * v_max``; the result is the mean:

    .. math:: \hat Q = \frac{\epsilon_T}{2}\,(r + \gamma V_{MAX})
              + \sum_{s'} (p_{s'} - m_{s'})\,y_{s'},\qquad
              m_{s'} = \mathrm{clip}\Big(\frac{\epsilon_T}{2} - \sum_{y_u < y_{s'}} p_u,\
              0,\ p_{s'}\Big)

    (see :func:`tabular.backups.distributional_mbie_backup` for the printed Eq. D.3's
    discrepancies with this construction). Shapes: ``p (..., S)``, ``v`` broadcastable to
    ``p`` (``(S,)`` or ``(..., S)``, ``S >= 1``); ``r``, ``gamma``, ``eps_t``, ``v_max``
    broadcast against ``(...)``. Inputs otherwise as :func:`expected_value` and the module
    docstring say.
    """
    p, v = _rows(p, v)
    r, gamma = real_input(r, "r"), real_input(gamma, "gamma")
    eps_t, v_max = real_input(eps_t, "eps_t"), real_input(v_max, "v_max")
    xp = namespace(r, p, v, gamma, eps_t, v_max)
    like = p
    r, gamma, eps_t, v_max = (_as(xp, x, like) for x in (r, gamma, eps_t, v_max))
    y, pp = _broadcast(xp, r[..., None] + gamma[..., None] * v, p)
    order = xp.argsort(y, axis=-1, stable=True)
    ys = xp.take_along_axis(y, order, axis=-1)
    ws = xp.take_along_axis(pp, order, axis=-1)
    half = eps_t[..., None] / 2.0
    below = xp.cumulative_sum(ws, axis=-1) - ws
    moved = xp.minimum(xp.clip(half - below, 0.0, None), ws)
    kept = xp.sum((ws - moved) * ys, axis=-1)
    return kept + half[..., 0] * (r + gamma * v_max)
