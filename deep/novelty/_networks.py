"""The small default networks of the learned novelty modules (CFN, RND): an MLP on the
flattened observation (:func:`deep.nets.mlp`), or, with ``conv=True`` for images ``(C, H, W)``,
a small CNN before it. Both end in a ``Linear`` layer to ``out_dim`` outputs, so the caller
can zero or freeze it."""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch
from torch import nn

from ..nets import mlp

__all__ = ["default_network", "zero_output_layer"]


def _conv_out(n: int) -> int:
    """Spatial size after a 3x3 convolution with stride 2 and padding 1."""
    return (n - 1) // 2 + 1


def default_network(
    obs_shape: tuple[int, ...], out_dim: int, hidden: Sequence[int] = (256, 256),
    *, conv: bool = False,
) -> nn.Module:  # fmt: skip
    """An MLP (``hidden`` widths, ReLU) on the flattened observation; with ``conv=True`` and
    ``(C, H, W)`` images, three 3x3 stride-2 convolutions (32 channels, ReLU, halving ``H`` and
    ``W`` each time) before that MLP."""
    hidden = tuple(int(h) for h in hidden)
    if conv and len(obs_shape) == 3:
        c, h, w = obs_shape
        convs: list[nn.Module] = []
        for i in range(3):
            convs += [nn.Conv2d(c if i == 0 else 32, 32, 3, stride=2, padding=1), nn.ReLU()]
            h, w = _conv_out(h), _conv_out(w)
        return nn.Sequential(*convs, nn.Flatten(), mlp(32 * h * w, hidden, out_dim))
    in_dim = math.prod(obs_shape)
    head: list[nn.Module] = [nn.Flatten()] if len(obs_shape) > 1 else []
    return nn.Sequential(*head, *mlp(in_dim, hidden, out_dim))


def zero_output_layer(net: nn.Module) -> None:
    """Zero the weights and bias of the last ``Linear`` layer of ``net`` (its output layer), so
    the network outputs exactly 0 at initialisation."""
    last = [m for m in net.modules() if isinstance(m, nn.Linear)]
    if not last:
        raise ValueError("the network has no Linear layer to zero")
    with torch.no_grad():
        last[-1].weight.zero_()
        if last[-1].bias is not None:
            last[-1].bias.zero_()
