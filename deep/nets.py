"""Small Q-networks: an MLP for vector observations, a small CNN for images.

``q_network(obs_shape, n_actions, hidden)`` returns an ``nn.Module`` mapping a batch of
observations ``(B, *obs_shape)`` (float32) to action values ``(B, A)``; images (three-dimensional
``(C, H, W)`` observations) are flattened after two small convolutions, vectors go straight into
the MLP. Initialisation uses torch's defaults, drawn from the global generator the caller seeds
(``torch.manual_seed``) just before building.
"""

from __future__ import annotations

import torch
from torch import nn

__all__ = ["mlp", "q_network"]


def mlp(n_in: int, hidden: tuple[int, ...], n_out: int) -> nn.Sequential:
    """``Linear -> ReLU`` layers of the given widths, then a linear head."""
    layers: list[nn.Module] = []
    width = n_in
    for h in hidden:
        layers += [nn.Linear(width, h), nn.ReLU()]
        width = h
    layers.append(nn.Linear(width, n_out))
    return nn.Sequential(*layers)


class _ConvQ(nn.Module):
    """Two 3x3 convolutions (stride 2 when the image is larger than 16 pixels), then an MLP."""

    def __init__(self, obs_shape: tuple[int, int, int], hidden: tuple[int, ...], n_out: int):
        super().__init__()
        c, h, w = obs_shape
        stride = 2 if min(h, w) > 16 else 1
        self.conv = nn.Sequential(
            nn.Conv2d(c, 16, 3, stride=stride, padding=1), nn.ReLU(),
            nn.Conv2d(16, 16, 3, stride=stride, padding=1), nn.ReLU(),
            nn.Flatten(),
        )  # fmt: skip
        with torch.no_grad():
            n_flat = self.conv(torch.zeros(1, c, h, w)).shape[1]
        self.head = mlp(n_flat, hidden, n_out)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.head(self.conv(x))


class _FlatQ(nn.Module):
    def __init__(self, n_in: int, hidden: tuple[int, ...], n_out: int, conv: bool = False):
        super().__init__()
        self.body = mlp(n_in, hidden, n_out)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.body(x.reshape(x.shape[0], -1))


def q_network(
    obs_shape: tuple[int, ...], n_actions: int, hidden: tuple[int, ...] = (256, 256),
    *, conv: bool = False,
) -> nn.Module:  # fmt: skip
    """The Q-network of an observation shape: an MLP on the flattened observation, or, with
    ``conv=True`` and image observations ``(C, H, W)``, :class:`_ConvQ`."""
    if conv and len(obs_shape) == 3:
        return _ConvQ(tuple(obs_shape), tuple(hidden), n_actions)  # type: ignore[arg-type]
    n_in = 1
    for k in obs_shape:
        n_in *= int(k)
    return _FlatQ(n_in, tuple(hidden), n_actions)
