r"""State-action vectors for the metric modules (:class:`~deep.novelty.knownness.Knownness`,
:class:`~deep.novelty.discretized_counts.DiscretizedCounts`).

``x = (s, e(a))``: the flattened state's ``k`` features, then the action's features, in
float64. The thesis normalises the state space to range 1 (known bounds, C.4.4; or the adaptive
diagonal of C.2) and "further scale[s] the action space by some constant alpha" (C.4.4,
C.4.5); for ``n_actions`` discrete actions the action features are, with ``alpha =
action_scale``:

* ``"index"``: one feature ``alpha * a / (n_actions - 1)`` (0 for a single action): actions as
  an ordered discretisation of a continuous range normalised to ``[0, 1]``, then scaled;
  neighbouring actions are ``alpha / (n_actions - 1)`` apart, the extremes ``alpha``;
* ``"onehot"``: ``n_actions`` features ``alpha / sqrt(2) * onehot(a)``: unordered actions, any
  two distinct ones exactly ``alpha`` apart.

In both the largest distance between two actions is ``alpha``. Scaling (bounds or adaptive)
applies to the state features only; the action features are already normalised.
"""

from __future__ import annotations

import math

import numpy as np
import torch

from tabular._validation import as_float_array, check_range

from ._checks import NUMPY_FLOATS

__all__ = ["ACTION_ENCODINGS", "action_dim", "host_rows", "features", "check_encoding",
           "check_bounds"]  # fmt: skip

ACTION_ENCODINGS = ("index", "onehot")


def action_dim(n_actions: int, encoding: str) -> int:
    """Number of action features."""
    return 1 if encoding == "index" else n_actions


def host_rows(obs: torch.Tensor) -> np.ndarray:
    """The rows of a batch of observations as a ``(B, k)`` numpy array on the host: a view of
    a CPU float16, float32 or float64 tensor, else a float64 copy (bfloat16, which numpy lacks,
    and other devices)."""
    x = obs.detach()
    if x.dtype not in NUMPY_FLOATS or x.device.type != "cpu":
        x = x.to(device="cpu", dtype=torch.float64)
    return x.numpy().reshape(x.shape[0], math.prod(x.shape[1:]))  # B = 0 too


def features(
    obs: torch.Tensor,
    actions: torch.Tensor,
    n_actions: int,
    action_scale: float,
    encoding: str,
    scale: np.ndarray | None = None,
) -> np.ndarray:
    """``(B, k + action_dim)`` float64 state-action vectors (trusted inputs); with ``scale``,
    the ``(k,)`` diagonal of the metric on the state features, the scaled vectors ``A x``
    (``A`` is 1 on the action features)."""
    s = host_rows(obs)
    a = actions.detach().cpu().numpy()
    b, k = s.shape
    out = np.empty((b, k + action_dim(n_actions, encoding)))  # one array, filled in place
    if scale is None:
        out[:, :k] = s
    else:
        np.multiply(s, scale, out=out[:, :k])
    if encoding == "index":
        np.multiply(a, action_scale / max(n_actions - 1, 1), out=out[:, k], casting="unsafe")
    else:
        out[:, k:] = 0.0
        out[np.arange(b), k + a] = action_scale / math.sqrt(2.0)
    return out


def check_encoding(encoding: object) -> str:
    if encoding not in ACTION_ENCODINGS:
        raise ValueError(f"action_encoding must be one of {ACTION_ENCODINGS}, got {encoding!r}")
    return str(encoding)


def check_bounds(
    low: object, high: object, k: int, adaptive: bool
) -> tuple[np.ndarray, np.ndarray] | None:
    """``(low, high)`` as ``(k,)`` float64 arrays with ``high > low`` (scalars broadcast), or
    ``None`` when both are ``None``; bounds and ``adaptive=True`` exclude each other."""
    if low is None and high is None:
        return None
    if low is None or high is None:
        raise ValueError(f"low and high must be given together, got low={low!r}, high={high!r}")
    if adaptive:
        raise ValueError("adaptive=True and fixed bounds (low, high) exclude each other")
    lo = as_float_array(low, "low").reshape(-1)
    hi = as_float_array(high, "high").reshape(-1)
    try:
        lo, hi = (np.broadcast_to(v, (k,)).copy() for v in (lo, hi))
    except ValueError as exc:
        raise ValueError(
            f"low and high must be scalars or have {k} entries (the flattened observation), "
            f"got {lo.shape} and {hi.shape}"
        ) from exc
    check_range(hi - lo, "high - low", 0.0, lo_open=True)
    return lo, hi
