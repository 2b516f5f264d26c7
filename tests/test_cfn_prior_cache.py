"""CFN's reuse of its frozen prior's outputs for rows that repeat observed visits
(:meth:`deep.novelty.NoveltyModule.bonus_trusted` with ``visits``): the bonus is the one
computed from scratch, the prior runs only on rows it has not seen, and a wrong visit number
(another state, an overwritten or pending slot) falls back to computing."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from deep.novelty import CFN
from deep.replay import Replay

OBS = (6,)


def _module(capacity: int = 8, **kw) -> CFN:
    return CFN(OBS, 2, seed=3, hidden=(16, 16), capacity=capacity, batch_size=4, **kw)


def _rows(n: int, seed: int = 0) -> torch.Tensor:
    return torch.as_tensor(np.random.default_rng(seed).random((n, *OBS)), dtype=torch.float32)


def _prior_rows(m: CFN) -> list[int]:
    seen: list[int] = []
    m.f_prior.register_forward_hook(lambda mod, inp, out: seen.append(inp[0].shape[0]))
    return seen


def _observe_steps(m: CFN, x: torch.Tensor, flush_every: int) -> None:
    for i in range(x.shape[0]):
        m.observe_trusted(x[i : i + 1], None)
        if (i + 1) % flush_every == 0:
            m.flush()


@pytest.mark.parametrize("flush_every", [1, 3, 50])
def test_bonus_with_visits_equals_bonus_without(flush_every: int) -> None:
    x = _rows(20)
    m = _module()
    _observe_steps(m, x, flush_every)
    visits = np.array([19, 12, 13, 5, 0, 18, 14])  # stored, overwritten and never-stored rows
    a = m.bonus_trusted(x[visits], None, visits)
    b = m.bonus_trusted(x[visits], None)
    torch.testing.assert_close(a, b, rtol=1e-6, atol=0.0)


def test_a_stored_visit_runs_no_prior() -> None:
    x = _rows(12)
    m = _module(capacity=16)
    _observe_steps(m, x, 1)
    rows = _prior_rows(m)
    visits = np.array([3, 7, 11, 0])
    m.bonus_trusted(x[visits], None, visits)
    assert rows == []  # every row's prior outputs were cached at its visit
    m.bonus_trusted(x[visits], None)
    assert rows == [4]


def test_pending_visits_and_misses_share_one_prior_pass() -> None:
    x = _rows(10)
    m = _module(capacity=16)
    _observe_steps(m, x[:8], 1)
    m.observe_trusted(x[8:10], None)  # two pending visits
    rows = _prior_rows(m)
    visits = np.array([9, 2, 8, 5])  # two pending (not cached yet), two cached
    got = m.bonus_trusted(x[visits], None, visits)
    assert rows == [2 + 2]  # the pending visits and the two pending rows, one pass
    torch.testing.assert_close(got, m.bonus_trusted(x[visits], None), rtol=1e-6, atol=0.0)


def test_a_wrong_visit_number_is_computed_not_reused() -> None:
    x = _rows(12)
    m = _module(capacity=16)
    _observe_steps(m, x, 1)
    other = _rows(3, seed=1)  # states never observed, claiming visits 0-2
    rows = _prior_rows(m)
    got = m.bonus_trusted(other, None, np.array([0, 1, 2]))
    assert rows == [3]
    torch.testing.assert_close(got, m.bonus_trusted(other, None), rtol=1e-6, atol=0.0)
    # a visit number out of range, negative or not yet observed
    got = m.bonus_trusted(x[:3], None, np.array([-1, 40, 12]))
    torch.testing.assert_close(got, m.bonus_trusted(x[:3], None), rtol=1e-6, atol=0.0)


def test_visits_survive_state_dict() -> None:
    x = _rows(12)
    m = _module(capacity=8)
    _observe_steps(m, x, 2)
    m2 = _module(capacity=8)
    m2.load_state_dict(m.state_dict())
    rows = _prior_rows(m2)
    visits = np.array([11, 6, 4])
    torch.testing.assert_close(m2.bonus_trusted(x[visits], None, visits),
                               m.bonus_trusted(x[visits], None), rtol=1e-6, atol=0.0)
    assert rows == []


def test_without_a_prior_visits_change_nothing() -> None:
    x = _rows(6)
    m = _module(prior=False)
    _observe_steps(m, x, 1)
    v = np.arange(6)
    torch.testing.assert_close(m.bonus_trusted(x, None, v), m.bonus_trusted(x, None))


def test_replay_numbers_transitions_in_insertion_order() -> None:
    r = Replay(4, OBS, seed=0)
    x = _rows(7).numpy()
    for i in range(6):
        r.add(x[i], 0, 0.0, x[i + 1], False, False)
    b = r.all()
    assert b.ids.tolist() == [4, 5, 2, 3]  # slots 0-1 overwritten by the 5th and 6th adds
    np.testing.assert_array_equal(b.obs.numpy(), x[b.ids])


def test_f_is_f_hat_plus_the_normalised_prior() -> None:
    # Sec. 3.1.5: f_phi = f_hat + (f_prior - mu) / sigma, mu and sigma the moments of the prior's
    # outputs over every observed state (computed here from those outputs, independently of the
    # module's running statistics). f_hat is trained a few steps first so it is not zero.
    x = _rows(30)
    m = _module(capacity=64)
    _observe_steps(m, x, 4)
    for _ in range(5):
        m.update()
    y = _rows(7, seed=2)
    with torch.no_grad():
        raw = m.f_prior(x).double()
        mu, var = raw.mean(0), raw.var(0, unbiased=False)
        want = m.f_hat(y).double() + (m.f_prior(y).double() - mu) / torch.sqrt(var + 1e-12)
    torch.testing.assert_close(m.f(y).double(), want, rtol=1e-4, atol=1e-5)
    visits = np.array([29, 3, 17])
    expected = torch.sqrt((m.f(x[visits]).double() ** 2).mean(1))  # Eq. 3.4 from f
    torch.testing.assert_close(m.bonus_trusted(x[visits], None, visits).double(), expected,
                               rtol=1e-5, atol=0.0)  # fmt: skip


def test_a_one_slot_buffer_reuses_its_slot_and_computes_the_rest() -> None:
    # capacity 1: the storage has a single row, so a row without a cached slot must never be
    # looked up at another index
    x = _rows(3)
    m = _module(capacity=1)
    _observe_steps(m, x, 1)
    visits = np.array([0, 2, 1, 7])  # overwritten, stored, overwritten, never made
    torch.testing.assert_close(m.bonus_trusted(x[[0, 2, 1, 2]], None, visits),
                               m.bonus_trusted(x[[0, 2, 1, 2]], None), rtol=1e-6, atol=0.0)
