"""Boundary checks of the novelty modules (``STYLE.md`` sections 4-5): the public methods call
these once; the internals trust their inputs. Each error names the argument and the value."""

from __future__ import annotations

import numpy as np
import torch

from tabular._validation import check_scalar_int

#: Floating dtypes whose CPU tensors numpy can view without a copy.
NUMPY_FLOATS = (torch.float16, torch.float32, torch.float64)
#: Signed integer dtypes and the unsigned numpy dtype of the same width (the range check).
_SIGNED = {torch.int64: np.uint64, torch.int32: np.uint32, torch.int16: np.uint16,
           torch.int8: np.uint8, torch.uint8: np.uint8}  # fmt: skip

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
    if tuple(obs.shape[1:]) != obs_shape or obs.ndim != len(obs_shape) + 1:
        raise ValueError(
            f"{name} must have shape (B, {', '.join(map(str, obs_shape))}), got {tuple(obs.shape)}"
        )
    if obs.dtype in NUMPY_FLOATS and obs.device.type == "cpu":
        a = (obs.detach() if obs.requires_grad else obs).numpy()
        if obs.dtype == torch.float64:
            ok = bool(np.isfinite(a).all())
        else:
            # A finite sum proves every entry finite (NaN and inf propagate through a sum), and
            # a float64 sum of float32 or float16 entries cannot overflow: two microseconds
            # against four for small batches.
            ok = bool(np.isfinite(np.add.reduce(a, axis=None, dtype=np.float64)))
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
    if actions.is_floating_point() or actions.is_complex() or actions.dtype == torch.bool:
        raise TypeError(f"actions must be an integer tensor, got dtype {actions.dtype}")
    if tuple(actions.shape) != (batch,):
        raise ValueError(f"actions must have shape ({batch},), got {tuple(actions.shape)}")
    unsigned = _SIGNED.get(actions.dtype)
    if unsigned is not None and batch and actions.device.type == "cpu":
        # viewed as unsigned, a negative entry is larger than any n_actions: one reduction
        ok = bool(actions.numpy().view(unsigned).max() < n_actions)
    elif actions.device.type == "cpu" and batch:
        a = actions.numpy()
        ok = bool(a.min() >= 0 and a.max() < n_actions)
    else:
        ok = not bool(((actions < 0) | (actions >= n_actions)).any())
    if not ok:
        bad = (actions < 0) | (actions >= n_actions)
        i = int(torch.argmax(bad.to(torch.uint8)))
        raise ValueError(f"actions[{i}] = {int(actions[i])} is outside [0, {n_actions})")
    return actions if actions.dtype == torch.int64 else actions.to(torch.int64)
