r"""Running mean and variance over every row seen so far (the normalisers of CFN's prior,
thesis Sec. 3.1.5 and Algorithm 1 line 12, and of RND's observations and bonus).

Batches are merged with the parallel (Chan et al. 1979) update: for the current moments
``(n, mean, M2)`` and a batch ``(m, mean_b, M2_b)``,

.. math:: \delta = \bar x_b - \bar x,\quad \bar x \leftarrow \bar x + \delta \frac{m}{n+m},
          \quad M_2 \leftarrow M_2 + M_{2,b} + \delta^2 \frac{n m}{n + m}

and ``var = M2 / n`` (population variance). The moments start at ``mean = 0``, ``var = 1``
with weight ``pseudo_count``: before any data the normaliser is the identity. With
``pseudo_count = 0`` (CFN's prior) those initial moments are discarded by the first batch and
the moments are exactly those of the rows seen, so the normalised rows have mean 0 and mean
square 1 per feature over the data (Sec. 3.1.5). With ``pseudo_count = 1e-4`` (OpenAI
baselines' ``RunningMeanStd``, which Burda et al.'s RND uses) the prior adds about
``1e-4 / n`` to the variance, which keeps a normaliser fitted to one row finite. Stored in
float64.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

__all__ = ["RunningMeanVar"]

#: The initial pseudo-count (OpenAI baselines' ``epsilon``).
PSEUDO_COUNT = 1e-4


class RunningMeanVar:
    """Per-feature running mean and variance of rows of shape ``shape`` (numpy float64; numpy
    is several times faster than torch for the one-row updates an agent makes per step)."""

    def __init__(self, shape: tuple[int, ...], pseudo_count: float = PSEUDO_COUNT) -> None:
        self.shape = tuple(shape)
        self.count = float(pseudo_count)
        self.mean = np.zeros(self.shape)
        self.var = np.ones(self.shape)

    def update(self, x: torch.Tensor) -> None:
        """Merge the rows of ``x`` ``(m, *shape)`` into the moments."""
        m = x.shape[0]
        if m == 0:
            return
        x = x.detach().cpu().numpy().astype(np.float64, copy=False)
        mean_b = x.mean(axis=0)
        var_b = x.var(axis=0) if m > 1 else np.zeros(self.shape)
        n = self.count
        tot = n + m
        delta = mean_b - self.mean
        self.mean = self.mean + delta * (m / tot)
        self.var = (self.var * n + var_b * m + delta * delta * (n * m / tot)) / tot
        self.count = tot

    def std(self, eps: float = 1e-8) -> np.ndarray:
        """``sqrt(var + eps)``, float64."""
        return np.sqrt(self.var + eps)

    def state_dict(self) -> dict[str, Any]:
        return {"count": self.count, "mean": self.mean.copy(), "var": self.var.copy()}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.count = float(state["count"])
        self.mean = np.array(state["mean"], dtype=np.float64)
        self.var = np.array(state["var"], dtype=np.float64)
