"""Boundary checks of the novelty modules (``STYLE.md`` sections 4-5): the public methods call
these once; the internals trust their inputs. Each error names the argument and the value."""

from __future__ import annotations

import math

import numpy as np
import torch

from tabular._validation import check_scalar_int

#: Floating dtypes whose CPU tensors numpy can view without a copy.
NUMPY_FLOATS = (torch.float16, torch.float32, torch.float64)
#: Integer dtypes, the unsigned numpy dtype of the same width and the largest ``n_actions``
#: for which the unsigned view proves the range (a negative entry, viewed unsigned, is at least
#: ``2**(bits - 1)``; uint8 has no negative entries).
_SIGNED = {torch.int64: (np.uint64, 1 << 63), torch.int32: (np.uint32, 1 << 31),
           torch.int16: (np.uint16, 1 << 15), torch.int8: (np.uint8, 1 << 7),
           torch.uint8: (np.uint8, 1 << 8)}  # fmt: skip
#: Observation entries whose finiteness is proven by one BLAS dot product (larger batches use a
#: reduction: OpenBLAS may thread long dot products).
_DOT_MAX = 4096

__all__ = ["NUMPY_FLOATS", "check_obs_shape", "check_obs", "check_actions"]


def check_obs_shape(obs_shape: object) -> tuple[int, ...]:
    """An observation shape: a non-empty tuple of positive integers (an int is ``(n,)``)."""
    if isinstance(obs_shape, (int,)) and not isinstance(obs_shape, bool):
        obs_shape = (obs_shape,)
    if isinstance(obs_shape, torch.Size):
        obs_shape = tuple(obs_shape)
    if not isinstance(obs_shape, (tuple, list)) or len(obs_shape) == 0:
        raise ValueError(f"obs_shape must be a non-empty tuple of positive ints, got {obs_shape!r}")
    return tuple(check_scalar_int(n, f"obs_shape[{i}]", 1) for i, n in enumerate(obs_shape))


def _first_bad(mask: torch.Tensor) -> tuple[int, ...]:
    flat = int(torch.argmax(mask.reshape(-1).to(torch.uint8)))
    return tuple(int(i) for i in torch.unravel_index(torch.tensor(flat), mask.shape))


def check_obs(obs: object, obs_shape: tuple[int, ...], name: str = "obs") -> torch.Tensor:
    """A floating tensor of shape ``(B, *obs_shape)`` with finite entries (``B >= 0``)."""
    if not isinstance(obs, torch.Tensor):
        raise TypeError(f"{name} must be a torch.Tensor, got {type(obs).__name__}")
    if not obs.is_floating_point():
        raise TypeError(f"{name} must be a floating tensor, got dtype {obs.dtype}")
    shape = obs.shape
    if len(shape) != len(obs_shape) + 1 or shape[1:] != obs_shape:
        raise ValueError(
            f"{name} must have shape (B, {', '.join(map(str, obs_shape))}), got {tuple(shape)}"
        )
    dtype = obs.dtype
    if obs.is_cpu and dtype in NUMPY_FLOATS:
        a = (obs.detach() if obs.requires_grad else obs).numpy()
        # A finite sum of squares (float32 and float64, up to _DOT_MAX entries: one dot
        # product, half a microsecond) or a finite float64 sum proves every entry finite: NaN
        # and inf propagate through both, and squares add no cancellation. A non-finite total
        # may be an overflow of finite entries, so only then are the entries checked one by one.
        if dtype != torch.float16 and a.size <= _DOT_MAX:
            total = np.vdot(a, a)
        else:
            total = np.add.reduce(a, axis=None, dtype=np.float64)
        ok = math.isfinite(total) or bool(np.isfinite(a).all())
    else:
        ok = bool(torch.isfinite(obs).all())
    if not ok:
        idx = _first_bad(~torch.isfinite(obs))
        raise ValueError(f"{name}[{', '.join(map(str, idx))}] = {obs[idx].item()} is not finite")
    return obs


def check_actions(actions: object, batch: int, n_actions: int) -> torch.Tensor:
    """An integer tensor of shape ``(batch,)`` with entries in ``[0, n_actions)``."""
    if not isinstance(actions, torch.Tensor):
        raise TypeError(f"actions must be a torch.Tensor, got {type(actions).__name__}")
    dtype = actions.dtype
    if actions.is_floating_point() or actions.is_complex() or dtype == torch.bool:
        raise TypeError(f"actions must be an integer tensor, got dtype {dtype}")
    if actions.shape != (batch,):
        raise ValueError(f"actions must have shape ({batch},), got {tuple(actions.shape)}")
    view = _SIGNED.get(dtype)
    if view is not None and batch and actions.is_cpu and n_actions <= view[1]:
        # viewed as unsigned, a negative entry is at least n_actions: one reduction
        ok = bool(np.maximum.reduce(actions.numpy().view(view[0])) < n_actions)
    elif actions.is_cpu and batch:
        a = actions.numpy()
        ok = bool(a.min() >= 0 and a.max() < n_actions)
    else:
        ok = not bool(((actions < 0) | (actions >= n_actions)).any())
    if not ok:
        bad = (actions < 0) | (actions >= n_actions)
        i = int(torch.argmax(bad.to(torch.uint8)))
        raise ValueError(f"actions[{i}] = {int(actions[i])} is outside [0, {n_actions})")
    return actions if dtype == torch.int64 else actions.to(torch.int64)
