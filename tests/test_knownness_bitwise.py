"""Issue 19: the fast query path of :class:`deep.novelty.Knownness` gives bit-for-bit the
numbers of the code it replaced.

Two independent checks over the same seeded stream of cases (both nearest-neighbour methods,
both action encodings, fixed / adaptive / no bounds, ``eps`` zero and positive, a
multi-dimensional observation shape, every floating observation dtype, narrow integer actions,
empty and one-row batches, a non-contiguous batch, a grad-requiring batch, before anything is
observed, with and without an unindexed kd-tree tail, after a rescale):

* against a frozen copy of the replaced query path (written out below from numpy, scipy and
  :mod:`tabular.rules`, independent of the module's internals except the tree/tail split);
* against a SHA-256 of every output taken from the replaced code before the change (numpy 2.4,
  scipy 1.17, torch 2.13 on x86-64; skipped elsewhere, where the libraries' rounding may differ).

The rule twin (:func:`deep.novelty.knownness._kappa_numpy`) is also checked against
:func:`tabular.rules.optimistic_d_min` and :func:`tabular.rules.knownness` directly.
"""

from __future__ import annotations

import hashlib
import math
import platform

import numpy as np
import pytest
import scipy
import torch
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

from deep.novelty import Knownness
from deep.novelty._encoding import features
from deep.novelty.knownness import _d_hat_numpy, _kappa_numpy
from tabular import rules

torch.set_num_threads(1)

#: SHA-256 of every output of :func:`_outputs`, taken from the code before issue 19's change.
PINNED_SHA256 = "731d5d236fb130570e1b9a5a4d5635c78c538f457f19397827e9a1bddc60f87d"
_PINNED_ON = ("2.4", "1.17", "2.13")  # numpy, scipy, torch (major.minor)

_HOST = {torch.float32: np.float32, torch.float64: np.float64, torch.float16: np.float16}


def _reference(module: Knownness, obs: torch.Tensor, actions: torch.Tensor, what: str):
    """The replaced code's ``knownness`` / ``d_min_hat`` (frozen copy)."""
    y = features(obs, actions.to(torch.int64), module.n_actions, module.action_scale,
                 module.action_encoding, scale=module.A[: module.k])  # fmt: skip
    n, n_tree = len(module), module._n_tree
    pts = module.points
    if n == 0:
        d = np.full(y.shape[0], np.inf)
    elif module.method == "cdist":
        stored = torch.from_numpy(pts * module.A)
        q = torch.from_numpy(y)
        d = torch.empty(y.shape[0], dtype=torch.float64)
        for lo in range(0, y.shape[0], module.chunk):
            dist = torch.cdist(q[lo : lo + module.chunk], stored,
                               compute_mode="donot_use_mm_for_euclid_dist")  # fmt: skip
            d[lo : lo + module.chunk] = dist.min(dim=1).values
        d = d.numpy()
    else:
        d, _ = cKDTree(pts[:n_tree] * module.A, balanced_tree=False).query(y, k=1)
        if n_tree < n:
            d = np.minimum(d, cdist(y, pts[n_tree:n] * module.A).min(axis=1))
    d_hat = rules.optimistic_d_min(d, module.eps)
    if what == "d_min_hat":
        return torch.from_numpy(d_hat)
    kappa = rules.knownness(d_hat, module.d0)
    if obs.dtype in _HOST:
        out = torch.from_numpy(kappa.astype(_HOST[obs.dtype], copy=False))
    else:
        out = torch.from_numpy(kappa).to(obs.dtype)
    return out if what == "knownness" else 1.0 - out


def _outputs(check=None):
    """Every output of the stream of cases, in order; ``check(module, args, what, out)`` is
    called on each query."""

    def ask(module, what, obs, actions):
        out = getattr(module, what)(obs, actions)
        if check is not None:
            check(module, (obs, actions), what, out)
        return out

    rng = np.random.default_rng(19)
    outs = []
    for method in ("kdtree", "cdist"):
        for encoding in ("index", "onehot"):
            for bounds in ({"low": 0.0, "high": 1.0}, {"low": -0.5, "high": [1.0, 2.0, 3.0]},
                           {"adaptive": True}, {}):  # fmt: skip
                for eps in (0.0, 0.05):
                    module = Knownness((3,), 4, d0=0.2, eps=eps, action_encoding=encoding,
                                       method=method, action_scale=0.7, **bounds)  # fmt: skip
                    q = torch.as_tensor(rng.random((50, 3)) * 1.4 - 0.2, dtype=torch.float32)
                    qa = torch.as_tensor(rng.integers(0, 4, 50))
                    outs += [ask(module, "knownness", q, qa), ask(module, "d_min_hat", q, qa)]
                    for step, n in enumerate((1200, 40, 300, 1)):
                        obs = torch.as_tensor(rng.random((n, 3)) * 1.3 - 0.1, dtype=torch.float32)
                        module.observe(obs, torch.as_tensor(rng.integers(0, 4, n)))
                        for dt in (torch.float32, torch.float64, torch.float16, torch.bfloat16):
                            outs.append(ask(module, "knownness", q.to(dt), qa))
                            outs.append(ask(module, "d_min_hat", q.to(dt), qa))
                        for acts in (qa.to(torch.int32), qa.to(torch.int8), qa.to(torch.uint8)):
                            outs.append(ask(module, "knownness", q, acts))
                        outs.append(ask(module, "knownness", q.double().requires_grad_(), qa))
                        outs.append(ask(module, "knownness", q[:0], qa[:0]))
                        outs.append(ask(module, "knownness", q[:1], qa[:1]))
                        outs.append(ask(module, "knownness", q.T.contiguous().T, qa))
                        outs.append(ask(module, "knownness", q[::2], qa[::2]))
                        outs.append(ask(module, "bonus", q, qa))
                        outs.append(module.knownness_all(q))
                        if step == 1:
                            module.rescale()
    # a multi-dimensional observation (flattened to 6 features), onehot and index actions
    for encoding in ("index", "onehot"):
        module = Knownness((2, 3), 3, d0=0.5, eps=0.1, action_encoding=encoding)
        q = torch.as_tensor(rng.random((40, 2, 3)), dtype=torch.float32)
        qa = torch.as_tensor(rng.integers(0, 3, 40))
        for n in (500, 20):
            obs = torch.as_tensor(rng.random((n, 2, 3)), dtype=torch.float32)
            module.observe(obs, torch.as_tensor(rng.integers(0, 3, n)))
            outs.append(ask(module, "knownness", q, qa))
            outs.append(ask(module, "d_min_hat", q, qa))
            outs.append(module.knownness_all(q))
    return outs


def _digest(outs):
    h = hashlib.sha256()
    for o in outs:
        h.update(str((o.dtype, tuple(o.shape))).encode())
        o = o.detach()
        h.update((o.float() if o.dtype == torch.bfloat16 else o).numpy().tobytes())
    return h.hexdigest()


def test_queries_equal_the_replaced_code_bit_for_bit():
    def check(module, args, what, out):
        expected = _reference(module, *args, what)
        assert out.dtype == expected.dtype and out.shape == expected.shape, what
        assert not out.requires_grad
        assert torch.equal(out, expected), (what, module.method, module.action_encoding)

    _outputs(check)


@pytest.mark.skipif(
    (np.__version__.rsplit(".", 1)[0], scipy.__version__.rsplit(".", 1)[0],
     torch.__version__.split("+")[0].rsplit(".", 1)[0]) != _PINNED_ON
    or platform.machine() != "x86_64",
    reason="the digest was taken with numpy 2.4, scipy 1.17 and torch 2.13 on x86-64",
)  # fmt: skip
def test_queries_equal_the_digest_taken_before_the_change():
    assert _digest(_outputs()) == PINNED_SHA256


@pytest.mark.parametrize("eps", [0.0, 0.05, 0.3, 1.0])
@pytest.mark.parametrize("d0", [0.1, 0.2, 1.0, 3.0])
def test_rule_twins_equal_the_rules_bit_for_bit(eps, d0):
    rng = np.random.default_rng(int(100 * eps + 10 * d0))
    d = np.concatenate([rng.random(200) * 2.0, rng.exponential(5.0, 50),
                        [0.0, eps, math.nextafter(eps, 0.0), math.nextafter(eps, 2.0),
                         1e-300, 1e150, 1e200, np.inf]])  # fmt: skip
    with np.errstate(over="ignore"):  # (1e200 / d0)**2 overflows to inf: kappa = 0
        d_hat = rules.optimistic_d_min(d, eps)
        kappa = rules.knownness(d_hat, d0)
        got = _d_hat_numpy(d.copy(), eps)
        assert got.dtype == np.float64 and np.array_equal(got, d_hat)
        for dtype in (np.float64, np.float32, np.float16):
            twin = _kappa_numpy(d.copy(), eps, d0, dtype)
            assert twin.dtype == dtype
            assert np.array_equal(twin, kappa.astype(dtype)), dtype


def test_queries_do_not_rebuild_the_tree_when_nothing_was_added():
    rng = np.random.default_rng(7)
    module = Knownness((2,), 4, d0=0.1, low=0.0, high=1.0)
    module.observe(
        torch.from_numpy(rng.random((2000, 2))), torch.from_numpy(rng.integers(0, 4, 2000))
    )
    q, qa = torch.from_numpy(rng.random((64, 2))), torch.from_numpy(rng.integers(0, 4, 64))
    first = module.knownness(q, qa)
    tree = module._tree
    for _ in range(3):
        assert torch.equal(module.knownness(q, qa), first)
        module.d_min_hat(q, qa)
        module.knownness_all(q)
    assert module._tree is tree and module._n_tree == len(module)


@pytest.mark.parametrize("dtype", [torch.float16, torch.float32, torch.float64])
def test_large_finite_observations_pass_and_non_finite_ones_are_named(dtype):
    # The finiteness check sums squares (or entries): finite entries whose total overflows
    # must still pass, and a non-finite entry is reported by index.
    module = Knownness((3,), 2, d0=0.5)
    big = torch.finfo(dtype).max / 2
    obs = torch.full((5, 3), big, dtype=dtype)
    assert module.knownness(obs, torch.zeros(5, dtype=torch.int64)).shape == (5,)
    for bad in (math.inf, -math.inf, math.nan):
        obs[3, 1] = bad
        with pytest.raises(ValueError, match=r"obs\[3, 1\] = .* is not finite"):
            module.knownness(obs, torch.zeros(5, dtype=torch.int64))


def test_negative_narrow_actions_are_refused_beyond_the_unsigned_view():
    # int8 viewed as uint8 maps -1 to 255: below n_actions = 300, so the range check must not
    # rely on the view there.
    module = Knownness((1,), 300, d0=0.5)
    obs = torch.zeros(3, 1)
    with pytest.raises(ValueError, match=r"actions\[1\] = -1 is outside \[0, 300\)"):
        module.knownness(obs, torch.tensor([0, -1, 2], dtype=torch.int8))
    with pytest.raises(ValueError, match=r"actions\[2\] = -3 is outside \[0, 4\)"):
        Knownness((1,), 4, d0=0.5).knownness(obs, torch.tensor([0, 1, -3], dtype=torch.int8))
    assert module.knownness(obs, torch.tensor([0, 127, 2], dtype=torch.int8)).shape == (3,)
