r"""DOIE's knownness over a covering set of visited state-actions (thesis Sec. 5.1, Eq.
5.4-5.10, Algorithm 2; appendix C.2), for tensors.

The points are state-action vectors ``x = (s, e(a))`` (:mod:`deep.novelty._encoding`: the
flattened state, then the action features scaled by ``action_scale``), with the metric of Eq.
5.7, :math:`d(x_1, x_2) = \|A x_1 - A x_2\|_2`, ``A`` diagonal: ``1 / (high - low)`` on the
state features for given bounds (C.4.4), appendix C.2's adaptive
:math:`A_{ii} = 1/(\max_X x_i - \min_X x_i + \delta)` (:func:`tabular.knownness.adaptive_scale`),
or 1; always 1 on the action features. The module keeps Algorithm 2's
:math:`\epsilon`-covering :math:`\hat X` of everything observed (a point is added iff it is
farther than :math:`\epsilon` from every point kept so far, earlier points of its own batch
included) and answers

.. math:: \hat\kappa(x) = \beta(\hat d_{\min}(x)), \quad
          \hat d_{\min}(x) = \max\{\min_{x' \in \hat X} d(x, x') - \epsilon, 0\}, \quad
          \beta(d) = \frac{1}{1 + (d/d_0)^2}

(Eq. 5.8-5.9 and 5.6: :func:`tabular.rules.optimistic_d_min`, :func:`tabular.rules.knownness`),
an upper bound of the exact knownness :math:`\kappa(x) = \beta(\min_{x' \in X} d(x, x'))` of the
whole history (Eq. 5.10); the queries compute the two rules with their in-place numpy twins
(:func:`_d_hat_numpy`, :func:`_kappa_numpy`: the same operations, the same numbers, tested bit
for bit). Before anything is observed :math:`\hat\kappa = 0`. It is the same
set and the same numbers as :class:`tabular.knownness.CoveringSet` fed the same vectors (the
tests check it); this class adds the tensor interface, per-action queries and a faster
nearest-neighbour search.

* ``knownness(obs, actions)``: :math:`\hat\kappa` of each pair, in ``[0, 1]``;
* ``knownness_all(obs)``: ``(B, A)``, every action of each state, as DOIE's bootstrap
  over ``a'`` (Eq. 5.2) and action selection (Eq. 5.3) need;
* ``bonus(obs, actions)``: :math:`1 - \hat\kappa` (0 on known pairs, towards 1 far away);
  actions are required.

Nearest neighbours (``method``):

* ``"kdtree"``: a ``scipy.spatial.cKDTree`` over the scaled covering set (built by the
  sliding-midpoint rule, ``balanced_tree=False``: it builds in half the time of the median
  split and answered 64 queries among 10,000 points about 15% faster; the distances are the
  same numbers, computed from the same point pairs), rebuilt lazily: new
  points go to an unindexed tail searched by brute force, and the tree is rebuilt at the next
  query once the tail exceeds ``max(256, n / 16)`` points (or after a rescale), so a query costs
  ``O(log n + tail)`` and rebuilds ``O(n log n)`` amortise to ``O(log n)`` per added point.
* ``"cdist"``: ``torch.cdist`` (exact differences, not the matrix-product expansion) against
  every point, in chunks of ``chunk`` queries.

The default is ``"kdtree"``: for 64 queries against 10,000 points in 2-6 dimensions it measured
about 10x faster than ``"cdist"`` on one core (the README of :mod:`deep.novelty` and the
tests' benchmark record the numbers). Both give the same distances up to rounding (tested).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

from tabular.knownness import SCALE_DELTA, adaptive_scale

from ._checks import NUMPY_FLOATS
from ._encoding import ACTION_ENCODINGS, action_dim, check_bounds, features
from ._options import bound, choice, count, flag, nonnegative, positive
from .base import NoveltyModule

__all__ = ["Knownness", "METHODS"]

METHODS = ("kdtree", "cdist")
_METHOD = choice(*METHODS)
_ENCODING = choice(*ACTION_ENCODINGS)

#: Output dtypes numpy can produce, by the dtype of the observations.
_HOST_DTYPES = {torch.float32: np.float32, torch.float64: np.float64, torch.float16: np.float16}

#: The kd-tree is rebuilt when its unindexed tail exceeds max(TAIL_MIN, n // TAIL_FRACTION).
TAIL_MIN = 256
TAIL_FRACTION = 16

#: Largest table of action features kept for the queries (``n_actions * action_dim`` entries:
#: 8 MB); more one-hot actions than that build their features per query instead.
_ACTION_TABLE_MAX = 1 << 20


def _d_hat_numpy(d: np.ndarray, eps: float) -> np.ndarray:
    r"""Eq. 5.8, :math:`\max\{d - \epsilon, 0\}`, in place on float64 distances ``d >= 0``
    (overwritten and returned).

    The numpy twin of :func:`tabular.rules.optimistic_d_min` for the query path: the same
    operations in the same order on the same dtype, so the same numbers (the tests check it
    bit for bit), without the rule's input classification and array-API dispatch, which cost
    more than the arithmetic on a batch of 64. With ``eps = 0`` the rule is the identity on
    ``d >= 0`` (``d - 0 = d`` exactly, ``inf`` included), and nothing is computed.
    """
    if eps:
        np.subtract(d, eps, out=d)
        np.maximum(d, 0.0, out=d)
    return d


def _kappa_numpy(d: np.ndarray, eps: float, d0: float, dtype: type = np.float64) -> np.ndarray:
    r"""Eq. 5.9, :math:`\beta(\hat d_{\min}) = 1 / (1 + (\hat d_{\min} / d_0)^2)` at Eq. 5.8's
    :math:`\hat d_{\min}` of float64 distances ``d >= 0`` (overwritten), answered in ``dtype``.

    The numpy twin of ``rules.knownness(rules.optimistic_d_min(d, eps), d0)`` (then cast to
    ``dtype``): the same float64 operations in the same order, computed in place in one buffer
    and then cast (the tests check it bit for bit against the rules).
    """
    z = _d_hat_numpy(d, eps)
    np.divide(z, d0, out=z)
    np.multiply(z, z, out=z)
    np.add(z, 1.0, out=z)
    np.divide(1.0, z, out=z)
    return z if dtype is np.float64 else z.astype(dtype)


class Knownness(NoveltyModule):
    """Covering-set knownness of state-action pairs (DOIE, thesis chapter 5).

    Parameters
    ----------
    obs_shape, n_actions
        As in :class:`~deep.novelty.base.NoveltyModule` (observations are flattened).
    seed : ignored
        Accepted for the common constructor signature; the module has no randomness.
    d0 : float
        Length scale of Eq. 5.6, ``> 0``.
    eps : float
        Covering radius of Algorithm 2, ``>= 0`` (0 keeps every distinct point).
    action_scale : float
        The action-space scale ``alpha > 0`` (C.4.4).
    action_encoding : {"index", "onehot"}
        How an action becomes features (:mod:`deep.novelty._encoding`).
    low, high : float or array_like, optional
        Bounds of the state features: ``A = 1 / (high - low)`` there (range 1, C.4.4).
    adaptive : bool
        Appendix C.2's adaptive ``A`` on the state features, set from the first batch, then
        by :meth:`rescale` (the thesis: after each episode) or after every batch with
        ``rescale_every_batch=True``. The ranges only grow, so ``A`` only shrinks and the set
        stays a covering (C.2).
    delta : float
        C.2's constant (``1e-6``).
    method : {"kdtree", "cdist"}
        Nearest-neighbour search (module docstring).
    chunk : int
        Queries per block of the ``"cdist"`` path (memory ``chunk * len(self)`` distances).
    """

    uses_actions = True
    has_knownness = True
    #: Numpy on host copies of the inputs throughout: no graph can form, no ``no_grad`` needed.
    uses_autograd = False

    #: Constructor options and their checks (:mod:`deep.novelty._options`).
    OPTIONS = {"d0": positive, "eps": nonnegative, "action_scale": positive,
               "action_encoding": _ENCODING, "low": bound, "high": bound, "adaptive": flag,
               "rescale_every_batch": flag, "delta": positive, "method": _METHOD,
               "chunk": count}  # fmt: skip

    def __init__(
        self,
        obs_shape: tuple[int, ...],
        n_actions: int,
        seed: int | torch.Generator | None = None,
        *,
        d0: float,
        eps: float = 0.0,
        action_scale: float = 1.0,
        action_encoding: str = "index",
        low: object = None,
        high: object = None,
        adaptive: bool = False,
        rescale_every_batch: bool = False,
        delta: float = SCALE_DELTA,
        method: str = "kdtree",
        chunk: int = 1024,
    ) -> None:
        super().__init__(obs_shape, n_actions)
        self.d0 = positive(d0, "d0")
        self.eps = nonnegative(eps, "eps")
        self.action_scale = positive(action_scale, "action_scale")
        self.action_encoding = _ENCODING(action_encoding, "action_encoding")
        self.delta = positive(delta, "delta")
        self.method = _METHOD(method, "method")
        self.chunk = count(chunk, "chunk")
        low, high = bound(low, "low"), bound(high, "high")
        self.k = int(np.prod(self.obs_shape))
        self.dim = self.k + action_dim(self.n_actions, self.action_encoding)
        self.adaptive = flag(adaptive, "adaptive")
        self.rescale_every_batch = flag(rescale_every_batch, "rescale_every_batch")
        bounds = check_bounds(low, high, self.k, self.adaptive)
        scale = np.ones(self.dim)
        if bounds is not None:
            scale[: self.k] = 1.0 / (bounds[1] - bounds[0])
        self._set_scale(scale)
        # the features of each action (rows), for the queries; computed by the encoding itself
        n_feat = self.n_actions * (self.dim - self.k)
        self._action_table = (
            self._features(torch.zeros(self.n_actions, self.k, dtype=torch.float64),
                           torch.arange(self.n_actions))[:, self.k :].copy()
            if n_feat <= _ACTION_TABLE_MAX else None
        )  # fmt: skip
        self._lo = np.full(self.k, np.inf)
        self._hi = np.full(self.k, -np.inf)
        self.n_observed = 0
        self._pts = np.empty((0, self.dim))  # unscaled covering set, capacity doubling
        self._n = 0
        self._tree: cKDTree | None = None
        self._n_tree = 0  # points [0, _n_tree) are in the tree, [_n_tree, _n) the tail

    # -- the covering set -------------------------------------------------------------------

    def __len__(self) -> int:
        """Number of points in the covering set."""
        return self._n

    @property
    def points(self) -> np.ndarray:
        """The covering set ``(n, dim)``, unscaled, in insertion order (a copy)."""
        return self._pts[: self._n].copy()

    def features(self, obs: torch.Tensor, actions: torch.Tensor) -> np.ndarray:
        """The unscaled state-action vectors ``(B, dim)`` of a batch (float64)."""
        x = self._obs(obs)
        a = self._actions(actions, x.shape[0], required=True)
        return self._features(x, a)

    def _features(self, obs: torch.Tensor, actions: torch.Tensor) -> np.ndarray:
        return features(obs, actions, self.n_actions, self.action_scale, self.action_encoding)

    def _scaled(self, obs: torch.Tensor, actions: torch.Tensor) -> np.ndarray:
        """``A x`` of each pair ``(B, dim)``, float64 (trusted inputs).

        The same numbers as ``_features(obs, actions) * A`` (``A`` is 1 on the action
        features): the state features are the observations cast to float64 and multiplied by
        ``A`` (skipped where ``A`` is exactly 1, which leaves every float unchanged), the
        action features are rows of the table :func:`~deep.novelty._encoding.features` built
        for every action; one output array, no intermediate copies.
        """
        if self._action_table is None:
            return features(obs, actions, self.n_actions, self.action_scale,
                            self.action_encoding, scale=self._state_scale)  # fmt: skip
        if obs.is_cpu and obs.dtype in NUMPY_FLOATS:
            s = (obs.detach() if obs.requires_grad else obs).numpy()
        else:  # bfloat16 (numpy has none) or another device
            s = obs.detach().to(device="cpu", dtype=torch.float64).numpy()
        a = (actions if actions.is_cpu else actions.cpu()).numpy()
        b, k = s.shape[0], self.k
        if s.ndim != 2:
            s = s.reshape(b, k)
        y = np.empty((b, self.dim))
        if self._state_scale is None:
            y[:, :k] = s
        else:
            np.multiply(s, self._state_scale, out=y[:, :k])
        y[:, k:] = self._action_table.take(a, axis=0)  # take: a third of indexing's cost
        return y

    def _set_scale(self, scale: np.ndarray) -> None:
        """Set the metric's diagonal ``A`` (and ``_state_scale``: ``A`` on the state features,
        ``None`` where it is exactly 1, which multiplies nothing)."""
        self.A = scale
        state = scale[: self.k]
        self._state_scale = None if bool(np.all(state == 1.0)) else state.copy()

    def rescale(self) -> None:
        """Adaptive only: set ``A`` from the state ranges observed so far (appendix C.2)."""
        if not (self.adaptive and self.n_observed):
            return
        new = self.A.copy()
        new[: self.k] = adaptive_scale(self._lo, self._hi, self.delta)
        if not np.array_equal(new, self.A):
            self._set_scale(new)
            self._tree, self._n_tree = None, 0  # distances changed: re-index

    def _append(self, x: np.ndarray) -> None:
        n, b = self._n, x.shape[0]
        if n + b > self._pts.shape[0]:
            grown = np.empty((max(n + b, 2 * self._pts.shape[0], 256), self.dim))
            grown[:n] = self._pts[:n]
            self._pts = grown
        self._pts[n : n + b] = x
        self._n = n + b

    def _nearest(self, y: np.ndarray) -> np.ndarray:
        """Distance from each scaled query row to the nearest scaled covering point."""
        if self._n == 0:
            return np.full(y.shape[0], np.inf)
        if self.method == "cdist":
            return self._nearest_cdist(y)
        return self._nearest_kdtree(y)

    def _nearest_cdist(self, y: np.ndarray) -> np.ndarray:
        stored = torch.from_numpy(self._pts[: self._n] * self.A)
        q = torch.from_numpy(y)
        out = torch.empty(y.shape[0], dtype=torch.float64)
        for lo in range(0, y.shape[0], self.chunk):
            dist = torch.cdist(
                q[lo : lo + self.chunk], stored, compute_mode="donot_use_mm_for_euclid_dist"
            )
            out[lo : lo + self.chunk] = dist.min(dim=1).values
        return out.numpy()

    def _nearest_kdtree(self, y: np.ndarray) -> np.ndarray:
        tail = self._n - self._n_tree
        if self._tree is None or tail > max(TAIL_MIN, self._n_tree // TAIL_FRACTION):
            self._tree = cKDTree(self._pts[: self._n] * self.A, balanced_tree=False)
            self._n_tree, tail = self._n, 0
        d, _ = self._tree.query(y, k=1)
        if tail:
            rest = cdist(y, self._pts[self._n_tree : self._n] * self.A).min(axis=1)
            d = np.minimum(d, rest)
        return d

    def _observe(self, obs: torch.Tensor, actions: torch.Tensor | None) -> None:
        x = self._features(obs, actions)
        if x.shape[0] == 0:
            return
        s = x[:, : self.k]
        self._lo = np.minimum(self._lo, s.min(axis=0))
        self._hi = np.maximum(self._hi, s.max(axis=0))
        first = self.n_observed == 0
        self.n_observed += x.shape[0]
        if self.adaptive and (first or self.rescale_every_batch):
            # From the first batch's ranges on, the ranges only grow and A only shrinks (C.2).
            self.rescale()
        y = x * self.A
        far = np.flatnonzero(self._nearest(y) > self.eps)  # covered by the old set: skipped
        added: list[int] = []
        for i in far:  # Algorithm 2 within the batch, in order
            if added and np.min(np.linalg.norm(y[added] - y[i], axis=1)) <= self.eps:
                continue
            added.append(int(i))
        if added:
            self._append(x[added])

    # -- queries ----------------------------------------------------------------------------

    def _kappa(self, y: np.ndarray, dtype: type = np.float64) -> np.ndarray:
        """Eq. 5.9's knownness (Eq. 5.6 at Eq. 5.8's ``d_hat``) of scaled pairs ``y = A x``
        ``(B, dim)``, in ``dtype`` (:func:`_kappa_numpy`, the rules' twin)."""
        return _kappa_numpy(self._nearest(y), self.eps, self.d0, dtype)

    def _knownness(self, obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        host = _HOST_DTYPES.get(obs.dtype)
        if host is not None:  # numpy's cast: a microsecond against torch's five
            return torch.from_numpy(self._kappa(self._scaled(obs, actions), host))
        return torch.from_numpy(self._kappa(self._scaled(obs, actions))).to(obs.dtype)

    def d_min_hat(self, obs: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """Eq. 5.8's ``max(d(x, covering set) - eps, 0)`` of each pair, scaled metric
        (``inf`` before anything is observed), float64 ``(B,)``."""
        x = self._obs(obs)
        y = self._scaled(x, self._actions(actions, x.shape[0], required=True))
        return torch.from_numpy(_d_hat_numpy(self._nearest(y), self.eps))

    def _bonus(self, obs: torch.Tensor, actions: torch.Tensor | None) -> torch.Tensor:
        if actions is None:
            raise ValueError("actions are required by Knownness.bonus, got None")
        return 1.0 - self._knownness(obs, actions)

    # -- state ------------------------------------------------------------------------------

    def state_dict(self) -> dict[str, Any]:
        return {
            "points": self.points,
            "A": self.A.copy(),
            "lo": self._lo.copy(),
            "hi": self._hi.copy(),
            "n_observed": self.n_observed,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        pts = np.asarray(state["points"], dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != self.dim:
            raise ValueError(f"points must have shape (n, {self.dim}), got {pts.shape}")
        scale = np.asarray(state["A"], dtype=np.float64)
        if scale.shape != (self.dim,) or not np.all(scale[self.k :] == 1.0):
            raise ValueError(f"A must have shape ({self.dim},) and be 1 on the action features, "
                             f"got {scale.tolist()}")  # fmt: skip
        self._pts, self._n = pts.copy(), pts.shape[0]
        self._set_scale(scale.copy())
        self._lo = np.asarray(state["lo"], dtype=np.float64).copy()
        self._hi = np.asarray(state["hi"], dtype=np.float64).copy()
        self.n_observed = int(state["n_observed"])
        self._tree, self._n_tree = None, 0
