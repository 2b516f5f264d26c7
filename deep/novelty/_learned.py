"""What the two learned novelty modules (CFN, RND) share: the checks of their training options,
building their two networks (one trained, one frozen, each from its own seed) and the default
optimiser. Internal; the modules validate their other arguments themselves."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import torch
from torch import nn

from ._networks import default_network
from ._options import count, flag, positive, widths
from ._seeding import seeded_init

__all__ = ["NetworkFactory", "OptimizerFactory", "TrainingOptions", "build_network", "make_adam"]

NetworkFactory = Callable[[tuple[int, ...], int], nn.Module]
OptimizerFactory = Callable[[Iterable[nn.Parameter]], torch.optim.Optimizer]


@dataclass(frozen=True)
class TrainingOptions:
    """The validated options every learned novelty module takes.

    Attributes
    ----------
    hidden : tuple of int
        Hidden widths of the default network.
    conv : bool
        A small CNN before the MLP for ``(C, H, W)`` images.
    lr : float
        Learning rate of the default Adam.
    batch_size, capacity : int
        Minibatch size of ``update`` and size of the FIFO buffer.
    """

    hidden: tuple[int, ...]
    conv: bool
    lr: float
    batch_size: int
    capacity: int

    @classmethod
    def check(
        cls, hidden: Sequence[int], conv: bool, lr: float, batch_size: int, capacity: int
    ) -> TrainingOptions:
        """Validate at the boundary; each error names the argument and the value."""
        return cls(
            hidden=widths(hidden, "hidden"),
            conv=flag(conv, "conv"),
            lr=positive(lr, "lr"),
            batch_size=count(batch_size, "batch_size"),
            capacity=count(capacity, "capacity"),
        )


def build_network(
    network: NetworkFactory | None,
    options: TrainingOptions,
    obs_shape: tuple[int, ...],
    out_dim: int,
    seed: int,
    *,
    frozen: bool = False,
) -> nn.Module:
    """``network(obs_shape, out_dim)`` (default: :func:`default_network` with the options'
    widths) initialised from ``seed`` without touching the global RNG; ``frozen`` networks get
    no gradients and stay in eval mode."""
    with seeded_init(seed):
        if network is None:
            net = default_network(obs_shape, out_dim, options.hidden, conv=options.conv)
        else:
            net = network(obs_shape, out_dim)
    if frozen:
        net.requires_grad_(False)
        net.eval()
    return net


def make_adam(
    optimizer: OptimizerFactory | None, lr: float, params: Iterable[nn.Parameter]
) -> torch.optim.Optimizer:
    """``optimizer(params)``, by default ``Adam(params, lr, fused=True)`` (the fused CPU kernel:
    the same algorithm, faster per step than the per-tensor loop)."""
    if optimizer is None:
        return torch.optim.Adam(params, lr=lr, fused=True)
    return optimizer(params)
