"""Seeds for the novelty modules: one integer seed or ``torch.Generator`` in, independent
child seeds out (one per purpose: initialisation, coin flips, sampling), so that every module
is deterministic given its seed and never touches the global random state."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np
import torch

__all__ = ["child_seeds", "torch_generator", "seeded_init"]


def child_seeds(seed: int | torch.Generator, n: int) -> list[int]:
    """``n`` independent 63-bit seeds from an integer seed (numpy ``SeedSequence``) or from a
    ``torch.Generator`` (``n`` draws, which advance it)."""
    if isinstance(seed, torch.Generator):
        draws = torch.randint(0, 2**62, (n,), generator=seed, dtype=torch.int64)
        return [int(x) for x in draws]
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError(f"seed must be an int or a torch.Generator, got {type(seed).__name__}")
    if seed < 0:
        raise ValueError(f"seed = {seed!r} must be >= 0")
    state = np.random.SeedSequence(int(seed)).generate_state(n, dtype=np.uint64)
    return [int(x >> np.uint64(1)) for x in state]


def torch_generator(seed: int) -> torch.Generator:
    """A CPU ``torch.Generator`` seeded with ``seed``."""
    return torch.Generator().manual_seed(int(seed))


@contextmanager
def seeded_init(seed: int) -> Iterator[None]:
    """Context in which the global torch RNG is seeded with ``seed`` and restored afterwards
    (``torch.random.fork_rng``): modules built inside get a deterministic initialisation
    without changing the caller's random state."""
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(int(seed))
        yield
