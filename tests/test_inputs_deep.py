"""Bad and extreme inputs to the deep-RL layer's public functions: :func:`deep.targets.target`,
every novelty module (:mod:`deep.novelty`) and the replay buffer's sampling
(:class:`deep.replay.Replay`).

Each case asserts either the right answer (the DQN target from its float64 formula; an empty
result for an empty batch) or one clear ``ValueError`` / ``TypeError`` naming the argument and
the value or shape: empty batches no longer crash inside torch (``cannot reshape tensor of 0
elements``), and 0-d or zero-length inputs no longer raise torch's raw ``IndexError``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from deep import targets  # noqa: E402
from deep.novelty import CFN, RND, DiscretizedCounts, ExactCounts, Knownness  # noqa: E402
from deep.replay import Replay  # noqa: E402

B, A = 3, 2
RULES = targets.RULES


def _inputs(dtype=torch.float32):
    """A batch of 3 with 2 actions: rewards, terminated, target and online values, bonus,
    knownness of the next pairs (float64 numpy and tensors of ``dtype``)."""
    data = {
        "rewards": np.array([1.0, 0.0, 0.5]),
        "terminated": np.array([0.0, 1.0, 0.0]),
        "q_next_target": np.array([[1.0, 2.0], [3.0, 0.5], [0.25, 0.75]]),
        "q_next_online": np.array([[2.0, 1.0], [0.0, 1.0], [1.0, 0.0]]),
        "bonus": np.array([0.5, 1.0, 0.0]),
        "knownness_next": np.array([[1.0, 0.5], [0.0, 1.0], [0.25, 1.0]]),
    }
    return data, {k: torch.asarray(v).to(dtype) for k, v in data.items()}


def _expected(rule, d, gamma=0.9, scale=0.5, v_max=10.0, double=False, clip=False):
    """The DQN target of ``rule`` from its float64 formula (Eq. 2.5, 2.7, 5.2, 6.4-6.5)."""
    r, q = d["rewards"], d["q_next_target"]
    g = gamma * (1.0 - d["terminated"])
    rows = np.arange(len(r))
    if rule == "doie":
        qp_t = d["knownness_next"] * q + (1 - d["knownness_next"]) * v_max
        if double:
            qp_o = d["knownness_next"] * d["q_next_online"] + (1 - d["knownness_next"]) * v_max
            y = r + g * qp_t[rows, np.argmax(qp_o, axis=1)]
        else:
            y = r + g * qp_t.max(axis=1)
    else:
        v = q[rows, np.argmax(d["q_next_online"], axis=1)] if double else q.max(axis=1)
        if rule == "plain":
            y = r + g * v
        elif rule == "bbe":
            y = r + scale * d["bonus"] + g * v
        else:
            w = np.clip(scale / (gamma * v_max) * d["bonus"], 0.0, 1.0)
            # Eq. 6.3 with a terminal next state worth 0 (vmi_terminal="eq-6.3")
            y = r + gamma * (w * v_max + (1 - w) * (1.0 - d["terminated"]) * v)
    return np.minimum(y, v_max) if clip else y


def _call(rule, t, *, double=False, **kw):
    opts = {"scale": 0.5, "v_max": 10.0, "bonus": t["bonus"],
            "knownness_next": t["knownness_next"]}  # fmt: skip
    if double:
        opts["q_next_online"] = t["q_next_online"]
    opts.update(kw)
    gamma = opts.pop("gamma", 0.9)
    return targets.target(rule, t["rewards"], t["terminated"], t["q_next_target"], gamma, **opts)


# --------------------------------------------------------------------------------------------
# deep.targets.target
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("double", [False, True])
@pytest.mark.parametrize("rule", RULES)
def test_the_target_of_a_valid_batch_is_its_formula(rule, double):
    d, t = _inputs(torch.float64)
    y = _call(rule, t, double=double, clip=True)
    np.testing.assert_allclose(y.numpy(), _expected(rule, d, double=double, clip=True),
                               rtol=1e-12)  # fmt: skip


@pytest.mark.parametrize("double", [False, True])
@pytest.mark.parametrize("rule", RULES)
def test_an_empty_batch_gives_an_empty_target(rule, double):
    _, t = _inputs()
    empty = {k: v[:0] for k, v in t.items()}
    y = _call(rule, empty, double=double, clip=True)
    assert tuple(y.shape) == (0,) and y.dtype == torch.float32


@pytest.mark.parametrize("rule", RULES)
@pytest.mark.parametrize("arg,bad,message", [
    ("rewards", torch.tensor(1.0), r"^rewards must have shape \(B,\), got \(\)"),
    ("terminated", torch.zeros(2), r"^terminated must have shape \(B,\) = \(3,\), got \(2,\)"),
    ("terminated", torch.tensor(0.0), r"^terminated must have shape \(B,\) = \(3,\), got \(\)"),
    ("q_next_target", torch.ones(3), r"^q_next_target must have shape \(B, A\) = \(3, A\), "
                                     r"got \(3,\)"),
    ("q_next_target", torch.ones(3, 0), r"^q_next_target has no actions \(shape \(3, 0\)\)"),
    ("q_next_target", torch.ones(2, 2), r"^q_next_target must have shape \(B, A\) = \(3, A\)"),
    ("q_next_online", torch.ones(3, 3), r"^q_next_online must have shape \(B, A\) = \(3, 2\), "
                                        r"got \(3, 3\)"),
    ("q_next_online", torch.ones(3), r"^q_next_online must have shape \(B, A\) = \(3, 2\)"),
])  # fmt: skip
def test_a_0d_short_or_actionless_tensor_is_refused_by_name(rule, arg, bad, message):
    _, t = _inputs()
    t[arg] = bad
    with pytest.raises(ValueError, match=message):
        _call(rule, t, double=True)


@pytest.mark.parametrize("rule", RULES)
@pytest.mark.parametrize("arg", ["rewards", "terminated", "q_next_target"])
def test_a_list_or_numpy_array_is_refused_by_name(rule, arg):
    d, t = _inputs()
    t[arg] = d[arg]
    with pytest.raises(TypeError, match=rf"^{arg} must be a torch\.Tensor of shape .*ndarray"):
        _call(rule, t)
    t[arg] = d[arg].tolist()
    with pytest.raises(TypeError, match=rf"^{arg} must be a torch\.Tensor of shape .*list"):
        _call(rule, t)


@pytest.mark.parametrize("rule", RULES)
@pytest.mark.parametrize("gamma,error,message", [
    (math.nan, ValueError, r"^gamma = nan is not finite"),
    (math.inf, ValueError, r"^gamma = inf is not finite"),
    (1.5, ValueError, r"^gamma = 1\.5 is outside \[0, 1\]"),
    (-0.1, ValueError, r"^gamma = -0\.1 is outside \[0, 1\]"),
    ("0.9", TypeError, r"^gamma must be a real number, got str '0\.9'"),
    (True, TypeError, r"^gamma must be a real number, got bool True"),
    (None, TypeError, r"^gamma must be a real number, got NoneType"),
    (torch.tensor(0.9), TypeError, r"^gamma must be a real number, got Tensor"),
])  # fmt: skip
def test_a_bad_discount_is_refused_by_name(rule, gamma, error, message):
    _, t = _inputs()
    with pytest.raises(error, match=message):
        _call(rule, t, gamma=gamma)


@pytest.mark.parametrize("rule", RULES)
def test_a_numpy_discount_is_a_number(rule):
    d, t = _inputs(torch.float64)
    y = _call(rule, t, gamma=np.float32(0.5))
    np.testing.assert_allclose(y.numpy(), _expected(rule, d, gamma=float(np.float32(0.5))),
                               rtol=1e-12)  # fmt: skip


@pytest.mark.parametrize("rule", ["bbe", "vmi"])
@pytest.mark.parametrize("kw,error,message", [
    ({"bonus": None}, ValueError, r"^bonus is required by rule '(bbe|vmi)', got None"),
    ({"bonus": torch.ones(2)}, ValueError, r"^bonus must have shape \(B,\) = \(3,\), got \(2,\)"),
    ({"bonus": torch.tensor(1.0)}, ValueError, r"^bonus must have shape \(B,\) = \(3,\), got"),
    ({"scale": math.nan}, ValueError, r"^scale = nan is not finite"),
    ({"scale": -1.0}, ValueError, r"^scale = -1\.0 is outside \[0, inf\]"),
    ({"scale": "1"}, TypeError, r"^scale must be a real number"),
])  # fmt: skip
def test_a_bad_bonus_or_scale_is_refused_by_name(rule, kw, error, message):
    _, t = _inputs()
    with pytest.raises(error, match=message):
        _call(rule, t, **kw)


@pytest.mark.parametrize("kw,message", [
    ({"knownness_next": None}, r"^knownness_next is required by rule 'doie', got None"),
    ({"knownness_next": torch.ones(3)}, r"^knownness_next must have shape \(B, A\) = \(3, 2\)"),
    ({"knownness_next": torch.ones(3, 3)}, r"^knownness_next must have shape .* got \(3, 3\)"),
    ({"v_max": None}, r"^v_max is required by rule 'doie', got None"),
    ({"v_max": math.nan}, r"^v_max = nan is not finite"),
    ({"v_max": -math.inf}, r"^v_max = -inf is not finite"),
])  # fmt: skip
def test_doie_without_its_knownness_or_q_max_is_refused_by_name(kw, message):
    _, t = _inputs()
    with pytest.raises(ValueError, match=message):
        _call("doie", t, **kw)


@pytest.mark.parametrize("rule,kw,message", [
    ("vmi", {"v_max": None}, r"^v_max is required by rule 'vmi', got None"),
    ("vmi", {"v_max": 0.0}, r"^v_max = 0\.0 is outside \(0, inf\]"),
    ("vmi", {"v_max": -5.0}, r"^v_max = -5\.0 is outside \(0, inf\]"),
    ("vmi", {"gamma": 0.0}, r"^gamma = 0\.0 must be > 0 \(lambda"),
    ("plain", {"v_max": None, "clip": True}, r"^v_max is required by clip=True, got None"),
    ("bbe", {"v_max": math.inf, "clip": True}, r"^v_max = inf is not finite"),
])  # fmt: skip
def test_a_missing_or_degenerate_v_max_is_refused_by_name(rule, kw, message):
    _, t = _inputs()
    with pytest.raises(ValueError, match=message):
        _call(rule, t, **kw)


def test_an_unknown_rule_is_refused_before_any_computation():
    _, t = _inputs()
    with pytest.raises(ValueError, match=r"^rule must be one of .*got 'mbie'"):
        targets.target("mbie", t["rewards"], t["terminated"], t["q_next_target"], 0.9)


@pytest.mark.parametrize("double", [False, True])
@pytest.mark.parametrize("rule", RULES)
def test_a_boolean_terminated_mask_and_integer_rewards_are_promoted(rule, double):
    d, t = _inputs()
    t["terminated"] = t["terminated"].bool()
    t["rewards"] = torch.tensor([1, 0, 2])
    d = {**d, "rewards": np.array([1.0, 0.0, 2.0])}
    y = _call(rule, t, double=double)
    assert y.dtype == torch.get_default_dtype()
    np.testing.assert_allclose(y.numpy(), _expected(rule, d, double=double), rtol=1e-6)


@pytest.mark.parametrize("dtype", [torch.float16, torch.bfloat16])
@pytest.mark.parametrize("rule", RULES)
def test_half_precision_values_give_a_float32_target(rule, dtype):
    d, t = _inputs(dtype)  # every value is exact in float16 and bfloat16
    y = _call(rule, t, double=True, gamma=0.99)
    assert y.dtype == torch.float32
    np.testing.assert_allclose(y.numpy(), _expected(rule, d, gamma=0.99, double=True),
                               rtol=1e-6)  # fmt: skip


@pytest.mark.parametrize("arg", ["rewards", "q_next_target", "bonus", "knownness_next"])
@pytest.mark.parametrize("rule", RULES)
def test_a_nan_entry_gives_nan_in_its_row_only(rule, arg):
    d, t = _inputs(torch.float64)
    d = {k: v.copy() for k, v in d.items()}
    d[arg].flat[0] = np.nan
    t[arg] = torch.asarray(d[arg])
    y = _call(rule, t).numpy()
    with np.errstate(invalid="ignore"):
        expected = _expected(rule, d)
    if arg == "q_next_target" and rule != "doie":
        expected[0] = np.nan  # max over a row with a NaN is NaN (numpy: also NaN)
    np.testing.assert_allclose(y, expected, rtol=1e-12)  # NaN where expected is NaN


# --------------------------------------------------------------------------------------------
# Novelty modules
# --------------------------------------------------------------------------------------------

OBS = (4,)
MODULES = ("cfn", "rnd", "counts", "exact-counts", "knownness")
ACTION_MODULES = ("counts", "exact-counts", "knownness")


def _module(name):
    if name == "cfn":
        return CFN(OBS, A, 0, hidden=(8,), d=4, batch_size=4)
    if name == "rnd":
        return RND(OBS, A, 0, hidden=(8,), out_dim=4, batch_size=4)
    if name == "counts":
        return DiscretizedCounts(OBS, A, d0=0.5, low=0.0, high=1.0)
    if name == "exact-counts":
        return ExactCounts(OBS, A)
    return Knownness(OBS, A, d0=0.5, eps=0.1, low=0.0, high=1.0)


def _obs(name, n=3):
    if name == "exact-counts":
        return torch.eye(4)[:n]
    return torch.arange(4.0 * n).reshape(n, 4) / 16  # exact in float16


def _seen(name):
    m = _module(name)
    m.observe(_obs(name), torch.tensor([0, 1, 0]))
    return m


EMPTY_OBS = torch.zeros(0, 4)
EMPTY_ACT = torch.zeros(0, dtype=torch.int64)


@pytest.mark.parametrize("name", MODULES)
@pytest.mark.parametrize("fresh", [True, False])
def test_an_empty_batch_is_observed_and_answered(name, fresh):
    m = _module(name) if fresh else _seen(name)
    m.observe(EMPTY_OBS, EMPTY_ACT)
    b = m.bonus(EMPTY_OBS, EMPTY_ACT)
    assert tuple(b.shape) == (0,) and b.dtype == torch.float32
    b = m.bonus_trusted(EMPTY_OBS, EMPTY_ACT)
    assert tuple(b.shape) == (0,)
    if m.has_knownness:
        assert tuple(m.knownness(EMPTY_OBS, EMPTY_ACT).shape) == (0,)
        assert tuple(m.knownness_all(EMPTY_OBS).shape) == (0, A)
        assert tuple(m.knownness_all_trusted(EMPTY_OBS).shape) == (0, A)


@pytest.mark.parametrize("name", MODULES)
def test_an_empty_batch_changes_nothing(name):
    m = _seen(name)
    before = m.bonus(_obs(name), torch.tensor([0, 1, 1]))
    m.observe(EMPTY_OBS, EMPTY_ACT)
    torch.testing.assert_close(m.bonus(_obs(name), torch.tensor([0, 1, 1])), before)


@pytest.mark.parametrize("method", ["observe", "bonus"])
@pytest.mark.parametrize("name", MODULES)
@pytest.mark.parametrize("obs,message", [
    (torch.tensor(0.5), r"^obs must have shape \(B, 4\), got \(\)"),
    (torch.ones(4), r"^obs must have shape \(B, 4\), got \(4,\)"),
    (torch.ones(2, 3), r"^obs must have shape \(B, 4\), got \(2, 3\)"),
    (torch.ones(2, 4, 1), r"^obs must have shape \(B, 4\), got \(2, 4, 1\)"),
])  # fmt: skip
def test_an_observation_of_the_wrong_shape_is_refused(name, method, obs, message):
    m = _module(name)
    acts = torch.zeros(obs.shape[0] if obs.ndim > 1 else 1, dtype=torch.int64)
    with pytest.raises(ValueError, match=message):
        getattr(m, method)(obs, acts)


@pytest.mark.parametrize("name", MODULES)
@pytest.mark.parametrize("obs,error,message", [
    (torch.ones(2, 4, dtype=torch.int64), TypeError, r"^obs must be a floating tensor, got "
                                                     r"dtype torch\.int64"),
    (torch.ones(2, 4, dtype=torch.bool), TypeError, r"^obs must be a floating tensor"),
    (np.ones((2, 4), dtype=np.float32), TypeError, r"^obs must be a torch\.Tensor, got ndarray"),
    (torch.tensor([[0.0, math.nan, 0.0, 0.0]] * 2), ValueError, r"^obs\[0, 1\] = nan is not "
                                                                r"finite"),
    (torch.tensor([[0.0, 0.0, 0.0, math.inf]] * 2), ValueError, r"^obs\[0, 3\] = inf is not "
                                                                r"finite"),
])  # fmt: skip
def test_an_observation_of_the_wrong_kind_is_refused(name, obs, error, message):
    m = _module(name)
    with pytest.raises(error, match=message):
        m.bonus(obs, torch.zeros(2, dtype=torch.int64))


@pytest.mark.parametrize("name", ACTION_MODULES)
@pytest.mark.parametrize("actions,error,message", [
    (torch.tensor(0), ValueError, r"^actions must have shape \(3,\), got \(\)"),
    (torch.zeros(2, dtype=torch.int64), ValueError, r"^actions must have shape \(3,\), got \(2,\)"),
    (torch.zeros(0, dtype=torch.int64), ValueError, r"^actions must have shape \(3,\), got \(0,\)"),
    (torch.tensor([0, 1, 2]), ValueError, r"^actions\[2\] = 2 is outside \[0, 2\)"),
    (torch.tensor([0, -1, 0]), ValueError, r"^actions\[1\] = -1 is outside \[0, 2\)"),
    (torch.tensor([True, False, True]), TypeError, r"^actions must be an integer tensor"),
    (torch.tensor([0.0, 1.0, 0.0]), TypeError, r"^actions must be an integer tensor"),
    (None, ValueError, r"^actions are required by"),
])  # fmt: skip
def test_bad_actions_are_refused_by_name(name, actions, error, message):
    m = _module(name)
    with pytest.raises(error, match=message):
        m.observe(_obs(name), actions)


@pytest.mark.parametrize("dtype", [torch.float16, torch.bfloat16])
@pytest.mark.parametrize("name", MODULES)
def test_half_precision_observations_give_half_precision_answers(name, dtype):
    # bfloat16, which numpy lacks, once made the metric modules fail inside torch's .numpy()
    m = _seen(name)
    obs, acts = _obs(name), torch.tensor([1, 0, 1])  # exact in both half precisions
    half = m.bonus(obs.to(dtype), acts)
    assert half.dtype == dtype
    torch.testing.assert_close(half, m.bonus(obs, acts).to(dtype))
    if m.has_knownness:
        k = m.knownness(obs.to(dtype), acts)
        assert k.dtype == dtype
        torch.testing.assert_close(k, m.knownness(obs, acts).to(dtype))


@pytest.mark.parametrize("name", ["knownness", "counts"])
def test_the_metric_modules_answer_empty_queries(name):
    m = _seen(name)
    if name == "knownness":
        assert tuple(m.d_min_hat(EMPTY_OBS, EMPTY_ACT).shape) == (0,)
        assert m.features(EMPTY_OBS, EMPTY_ACT).shape == (0, m.dim)
    else:
        assert tuple(m.cells(EMPTY_OBS, EMPTY_ACT).shape) == (0, 5)
        assert tuple(m.count(EMPTY_OBS).shape) == (0,)


@pytest.mark.parametrize("obs,error", [(torch.tensor(1.0), ValueError),
                                       (torch.tensor([[math.nan] * 4]), ValueError),
                                       (np.zeros((1, 4)), TypeError)])  # fmt: skip
def test_rnd_normalize_checks_its_observations(obs, error):
    with pytest.raises(error, match=r"^obs"):
        _module("rnd").normalize(obs)


@pytest.mark.parametrize("indices,error,message", [
    ([], ValueError, r"^indices must be a non-empty set of buffer items in \[0, 3\), got an "
                     r"empty list"),
    (np.array([], dtype=np.int64), ValueError, r"^indices must be a non-empty set"),
    ([0.0, 1.0], TypeError, r"^indices must be integers, got dtype float64"),
    ([True, False], TypeError, r"^indices must be integers, got dtype bool"),
    ([0, 3], ValueError, r"^indices\[1\] = 3 is outside the buffer items \[0, 3\)"),
    ([-1], ValueError, r"^indices\[0\] = -1 is outside the buffer items \[0, 3\)"),
])  # fmt: skip
def test_cfn_update_on_bad_indices_is_refused_by_name(indices, error, message):
    m = _seen("cfn")
    with pytest.raises(error, match=message):
        m.update(indices)


def test_cfn_update_on_a_0d_index_trains_on_that_item():
    m = _seen("cfn")
    stats = m.update(np.int64(1))
    assert set(stats) == {"loss", "bonus_mean"} and math.isfinite(stats["loss"])
    np.testing.assert_array_equal(m.n_updates, [0, 1, 0])


# --------------------------------------------------------------------------------------------
# Replay sampling
# --------------------------------------------------------------------------------------------


def _replay(n=3, prioritized=True):
    r = Replay(8, (2,), seed=0, prioritized=prioritized)
    for i in range(n):
        r.add(np.full(2, i), i % 2, 1.0, np.full(2, i + 1), False, False)
    return r


@pytest.mark.parametrize("batch_size", [0, -1, 2.0, True, "4", None])
def test_a_bad_batch_size_is_refused_by_name(batch_size):
    with pytest.raises(ValueError, match=r"^batch_size must be a positive integer, got"):
        _replay().sample(batch_size)


def test_sampling_an_empty_buffer_is_refused():
    with pytest.raises(ValueError, match=r"^cannot sample from an empty replay buffer"):
        _replay(0).sample(4)


@pytest.mark.parametrize("indices,priorities,error,message", [
    (np.array([0.0, 1.0]), [1.0, 1.0], TypeError, r"^indices must be integers, got dtype float"),
    (np.array([True]), [1.0], TypeError, r"^indices must be integers, got dtype bool"),
    ([3], [1.0], ValueError, r"^indices\[0\] = 3 is outside the 3 stored transitions \[0, 3\)"),
    ([0, -1], [1.0, 1.0], ValueError, r"^indices\[1\] = -1 is outside the 3 stored"),
    ([0, 1], [1.0, math.nan], ValueError, r"^priorities\[1\] = nan is not a finite number >= 0"),
    ([0], [math.inf], ValueError, r"^priorities\[0\] = inf is not a finite number >= 0"),
    ([0, 1], [1.0, -0.5], ValueError, r"^priorities\[1\] = -0\.5 is not a finite number >= 0"),
    ([0], [1.0, 2.0], ValueError, r"^priorities must be numbers broadcastable to the 1 "
                                  r"indices, got shape \(2,\)"),
    ([0, 1], "high", ValueError, r"^priorities must be numbers broadcastable"),
])  # fmt: skip
def test_bad_priorities_are_refused_and_change_nothing(indices, priorities, error, message):
    r = _replay()
    before = (r._tree.total, r._max_priority)
    with pytest.raises(error, match=message):
        r.update_priorities(indices, priorities)
    assert (r._tree.total, r._max_priority) == before
    r.add(np.zeros(2), 0, 0.0, np.zeros(2), False, False)  # the next insertion is unharmed
    assert math.isfinite(r._tree.total)


@pytest.mark.parametrize("indices", [[], np.zeros(0, dtype=np.int64)])
def test_an_empty_priority_update_changes_nothing(indices):
    r = _replay()
    before = (r._tree.total, r._max_priority)
    r.update_priorities(indices, np.zeros(0))
    assert (r._tree.total, r._max_priority) == before


def test_a_0d_index_updates_one_slot():
    r = _replay()
    r.update_priorities(np.int64(1), 4.0)
    np.testing.assert_allclose(r._tree.get([0, 1, 2]), [1.0, 4.0**0.6, 1.0])
    assert r._max_priority == 4.0


def test_uniform_replay_ignores_priorities():
    r = _replay(prioritized=False)
    r.update_priorities([5.5], [math.nan])  # documented no-op: no tree
    assert len(r.sample(4).indices) == 4


@pytest.mark.parametrize("dtype", [torch.int8, torch.int16, torch.int32, torch.int64, torch.uint8])
@pytest.mark.parametrize("name", ACTION_MODULES)
def test_actions_of_every_integer_width_are_range_checked(name, dtype):
    # the range check views signed actions as unsigned (one reduction): a negative entry
    # must still be refused, and an in-range one accepted, at every width
    m = _module(name)
    m.observe(_obs(name), torch.tensor([0, 1, 0], dtype=dtype))
    with pytest.raises(ValueError, match=rf"^actions\[2\] = {A} is outside \[0, {A}\)"):
        m.observe(_obs(name), torch.tensor([0, 1, A], dtype=dtype))
    if dtype != torch.uint8:
        with pytest.raises(ValueError, match=r"^actions\[1\] = -1 is outside"):
            m.observe(_obs(name), torch.tensor([0, -1, 0], dtype=dtype))


def test_large_finite_half_precision_observations_are_accepted():
    # their sum overflows float16 (the finiteness test sums in float64), yet all are finite
    m = _module("knownness")
    obs = torch.full((3, 4), 60000.0, dtype=torch.float16)
    m.observe(obs, torch.tensor([0, 1, 0]))
    bad = obs.clone()
    bad[1, 2] = float("inf")
    with pytest.raises(ValueError, match=r"^obs\[1, 2\] = inf is not finite"):
        m.observe(bad, torch.tensor([0, 1, 0]))
