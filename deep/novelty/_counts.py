r"""The two count transforms shared by :class:`~deep.novelty.exact_counts.ExactCounts` and
:class:`~deep.novelty.discretized_counts.DiscretizedCounts`.

* :func:`count_bonus`: the count-based bonus the CFN approximates (Sec. 3.1, Eq. 3.4's right
  side) and OPIQ's :math:`\beta / \sqrt{N(s, a)}` with :math:`\beta = 1` (appendix C.4.5),

  .. math:: \mathcal B = \frac{1}{\sqrt{\max(N, 1)}}

  An unvisited pair (``N = 0``) gets 1, the bonus of a single visit: the same optimistic
  pseudocount of 1 that CFN's prior gives a novel state (Sec. 3.1.5). It equals
  :func:`tabular.confidence.mbie_eb_bonus` with ``beta = 1`` wherever ``N >= 1``; that function
  returns ``inf`` at ``N = 0`` instead.

* :func:`count_knownness`: a knownness for DOIE's Eq. 5.1 from a count,

  .. math:: \kappa = 1 - (N + 1)^{-M}

  so that :math:`1 - \kappa = (N+1)^{-M}` is exactly OPIQ's optimism schedule
  :math:`C / (N + 1)^M` with :math:`C = 1` (appendix C.4.5; ``M = 2`` as there). Then DOIE's
  :math:`Q^+ = Q + (1 - \kappa)(Q_{MAX} - Q)` is OPIQ's :math:`Q^+` with
  :math:`C = Q_{MAX} - Q`. ``kappa = 0`` for an unvisited pair, ``3/4`` after one visit
  (``M = 2``), tending to 1. ``M = 1/2`` gives ``1 - 1/sqrt(N + 1)`` (the bonus's decay).
"""

from __future__ import annotations

import torch

__all__ = ["count_bonus", "count_knownness"]


def count_bonus(n: torch.Tensor) -> torch.Tensor:
    """``1 / sqrt(max(n, 1))`` elementwise (float tensor out)."""
    return torch.rsqrt(torch.clamp(n.to(torch.float64), min=1.0))


def count_knownness(n: torch.Tensor, m: float) -> torch.Tensor:
    """``1 - (n + 1) ** (-m)`` elementwise (float tensor out)."""
    return 1.0 - torch.pow(n.to(torch.float64) + 1.0, -m)
