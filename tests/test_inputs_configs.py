"""Bad and extreme configuration options of the deep layer (issue 18, parts 4 and 7):
``DQNConfig`` and ``check_config``, the novelty modules' constructor options (directly and as
``novelty_kwargs``), and the replay buffer's options. Each case asserts the exact refusal (the
exception class and the option named with its value) or the correct result."""

from __future__ import annotations

import dataclasses
import inspect
import json
import math

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from deep.dqn import DQNConfig, check_config  # noqa: E402
from deep.novelty import (  # noqa: E402
    CFN,
    MODULES,
    RND,
    DiscretizedCounts,
    ExactCounts,
    Knownness,
    check_options,
)
from deep.replay import Replay  # noqa: E402


def _refused(exc, needle, **kw):
    with pytest.raises(exc) as info:
        check_config(DQNConfig(**kw))
    msg = str(info.value)
    assert needle in msg, msg
    assert len(msg) < 200 and "\n" not in msg, msg
    return msg


# --------------------------------------------------------------------------------------------
# DQNConfig: flags must be bools
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["clip", "conv", "double", "prioritized"])
@pytest.mark.parametrize("value", ["no", "false", 0, 1, None])
def test_flags_must_be_bools(name, value):
    """``bool("no")`` is True: a string (or a number, or None) is refused, never read."""
    _refused(TypeError, f"{name} must be a bool (True or False), got {value!r}", **{name: value})


@pytest.mark.parametrize("name", ["clip", "conv", "double", "prioritized"])
def test_flags_given_as_bools_are_kept(name):
    for value in (True, False):
        c = DQNConfig(**{name: value})
        assert check_config(c) is c and getattr(c, name) is value


# --------------------------------------------------------------------------------------------
# DQNConfig: integers
# --------------------------------------------------------------------------------------------

INTS = ["steps", "batch_size", "buffer_size", "learning_starts", "train_every", "novelty_every",
        "target_every", "eps_decay", "seed"]  # fmt: skip


@pytest.mark.parametrize("name", INTS)
@pytest.mark.parametrize("value", [True, 5.0, "5", np.int64(5)])
def test_integer_options_refuse_other_kinds(name, value):
    """Integers must be Python ints (what the JSON record holds): not bools, floats, strings
    or numpy integers."""
    _refused(TypeError, f"{name} must be an integer, got", **{name: value})


@pytest.mark.parametrize("name", ["steps", "buffer_size", "seed", "target_every"])
def test_huge_integers_are_refused_by_their_domain(name):
    msg = _refused(ValueError, f"{name} = an integer of 231 bits is outside", **{name: 2**230})
    assert msg.endswith("2**62]")


@pytest.mark.parametrize(
    "name, value, needle",
    [
        ("steps", 0, "steps = 0 must be a positive integer"),
        ("eps_decay", -1, "eps_decay = -1 must be a positive integer"),
        ("learning_starts", -1, "learning_starts = -1 must be an integer >= 0"),
        ("seed", -3, "seed = -3 must be an integer >= 0"),
    ],
)  # fmt: skip
def test_integers_below_their_least_value_are_refused(name, value, needle):
    _refused(ValueError, needle, **{name: value})


def test_learning_starts_zero_and_a_large_seed_are_valid():
    c = check_config(DQNConfig(learning_starts=0, seed=2**62))
    assert json.loads(json.dumps(c.to_dict()))["seed"] == 2**62


# --------------------------------------------------------------------------------------------
# DQNConfig: reals
# --------------------------------------------------------------------------------------------

REALS = ["gamma", "kappa", "lr", "adam_eps", "grad_clip", "eps_start", "eps_end"]


@pytest.mark.parametrize("name", REALS)
@pytest.mark.parametrize("value", [True, "0.5", None, [0.5], np.float32(0.5)])
def test_real_options_refuse_other_kinds(name, value):
    _refused(TypeError, f"{name} must be a real number, got", **{name: value})


@pytest.mark.parametrize("name", REALS)
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_real_options_must_be_finite(name, value):
    _refused(ValueError, f"{name} = {value!r} must be finite", **{name: value})


@pytest.mark.parametrize(
    "name, value, needle",
    [
        ("gamma", 1.0, "gamma = 1.0 is outside [0, 1)"),
        ("gamma", -0.1, "gamma = -0.1 is outside [0, 1)"),
        ("kappa", -1e-9, "kappa = -1e-09 is outside [0, inf)"),
        ("lr", 0.0, "lr = 0.0 is outside (0, inf)"),
        ("adam_eps", -1.0, "adam_eps = -1.0 is outside (0, inf)"),
        ("grad_clip", 0, "grad_clip = 0.0 is outside (0, inf)"),
        ("eps_start", 1.5, "eps_start = 1.5 is outside [0, 1]"),
        ("eps_end", -0.1, "eps_end = -0.1 is outside [0, 1]"),
        ("kappa", 1e308 * 10, "kappa = inf must be finite"),
    ],
)  # fmt: skip
def test_real_options_outside_their_interval_are_refused(name, value, needle):
    _refused(ValueError, needle, **{name: value})


@pytest.mark.parametrize(
    "value, exc, needle",
    [
        (0.0, ValueError, "v_max = 0.0 is outside (0, inf)"),
        (-1.0, ValueError, "v_max = -1.0 is outside (0, inf)"),
        (math.inf, ValueError, "v_max = inf must be finite"),
        (math.nan, ValueError, "v_max = nan must be finite"),
        ("10", TypeError, "v_max must be a real number, got '10'"),
        (True, TypeError, "v_max must be a real number, got True"),
    ],
)  # fmt: skip
def test_v_max_is_none_or_a_positive_finite_number(value, exc, needle):
    _refused(exc, needle, v_max=value)


def test_integers_for_reals_are_valid_and_kept():
    c = check_config(DQNConfig(kappa=1, gamma=0, v_max=10, rule="plain"))
    assert c.to_dict()["kappa"] == 1 and c.to_dict()["v_max"] == 10


def test_vmi_needs_a_positive_gamma():
    _refused(ValueError, "gamma = 0.0 must be > 0 for rule='vmi'", rule="vmi",
             novelty="exact-counts", gamma=0.0)  # fmt: skip


# --------------------------------------------------------------------------------------------
# DQNConfig: names and hidden widths
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kw, exc, needle",
    [
        (dict(env=["riverswim"]), TypeError, "env must be a string"),
        (dict(env=None), TypeError, "env must be a string"),
        (dict(env=""), ValueError, "env = '' is not one of"),
        (dict(env="RiverSwim"), ValueError, "env = 'RiverSwim' is not one of"),
        (dict(rule=None), TypeError, "rule must be a string"),
        (dict(rule=["plain"]), TypeError, "rule must be a string"),
        (dict(rule="PLAIN"), ValueError, "rule = 'PLAIN'"),
        (dict(novelty=5), TypeError, "novelty must be a string"),
        (dict(novelty=""), ValueError, "novelty = '' is not one of"),
        (dict(loss=None), TypeError, "loss must be a string"),
        (dict(loss="l1"), ValueError, "loss = 'l1' is not one of [huber, mse]"),
        (dict(hidden="256"), ValueError, "hidden = '256' must be a non-empty tuple"),
        (dict(hidden=256), ValueError, "hidden = 256 must be a non-empty tuple"),
        (dict(hidden=[]), ValueError, "hidden = [] must be a non-empty tuple"),
        (dict(hidden={16}), ValueError, "hidden = set {16} must be a non-empty tuple"),
        (dict(hidden=[0]), ValueError, "hidden[0] = 0 is outside [1, 2**62]"),
        (dict(hidden=[16.0]), TypeError, "hidden[0] must be an integer, got 16.0"),
        (dict(hidden=(True,)), TypeError, "hidden[0] must be an integer, got True"),
        (dict(hidden=[16, "16"]), TypeError, "hidden[1] must be an integer, got '16'"),
    ],
)  # fmt: skip
def test_names_and_widths_are_checked_by_kind_and_value(kw, exc, needle):
    _refused(exc, needle, **kw)


def test_hidden_as_a_list_stays_valid_and_is_recorded_as_a_list():
    c = check_config(DQNConfig(hidden=[32, 16]))
    assert c.to_dict()["hidden"] == [32, 16]


def test_a_config_that_is_not_a_dqnconfig_is_refused():
    with pytest.raises(TypeError, match="config must be a DQNConfig, got dict"):
        check_config({"env": "riverswim"})


# --------------------------------------------------------------------------------------------
# DQNConfig: keyword dictionaries
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kw, exc, needle",
    [
        (dict(env_kwargs="size=6"), TypeError, "env_kwargs must be a dict of keyword arguments"),
        (dict(env_kwargs=[("size", 6)]), TypeError, "env_kwargs must be a dict"),
        (dict(env_kwargs=None), TypeError, "env_kwargs must be a dict"),
        (dict(env_kwargs={1: 2}), TypeError, "env_kwargs keys must be identifiers"),
        (dict(env_kwargs={"not a name": 2}), TypeError, "env_kwargs keys must be identifiers"),
        (dict(env_kwargs={"size": math.nan}), ValueError,
         "env_kwargs['size'] = nan must be finite"),
        (dict(env_kwargs={"size": len}), TypeError, "env_kwargs['size'] must be JSON data"),
        (dict(env_kwargs={"size": np.int64(6)}), TypeError, "env_kwargs['size'] must be JSON data"),
        (dict(env_kwargs={"colour": 1}), TypeError,
         "env_kwargs key 'colour' is not an option of environment 'visual-gridworld'"),
        (dict(novelty_kwargs="d0=0.2", novelty="counts"), TypeError,
         "novelty_kwargs must be a dict"),
        (dict(novelty_kwargs=[("d0", 0.2)], novelty="counts"), TypeError,
         "novelty_kwargs must be a dict"),
        (dict(novelty_kwargs={"d0": 0.2}), ValueError,
         "novelty_kwargs = {'d0': 0.2} needs a novelty module (novelty is None)"),
        (dict(novelty="counts", novelty_kwargs={"foo": 1}), TypeError,
         "novelty_kwargs key 'foo' is not an option of DiscretizedCounts"),
        (dict(novelty="counts", novelty_kwargs={"d0": math.inf}), ValueError,
         "novelty_kwargs['d0'] = inf must be finite"),
        (dict(novelty="counts", novelty_kwargs={"d0": -1}), ValueError,
         "novelty_kwargs['d0'] = -1.0 is outside (0, inf)"),
        (dict(novelty="counts", novelty_kwargs={"adaptive": "no"}), TypeError,
         "novelty_kwargs['adaptive'] must be a bool (True or False), got 'no'"),
        (dict(novelty="counts", novelty_kwargs={"low": "0"}), TypeError,
         "novelty_kwargs['low'] must be a real number, got '0'"),
        (dict(novelty="counts", novelty_kwargs={"low": [0, "1"]}), TypeError,
         "novelty_kwargs['low'] must hold real numbers"),
        (dict(novelty="cfn", novelty_kwargs={"prior": "no"}), TypeError,
         "novelty_kwargs['prior'] must be a bool (True or False), got 'no'"),
        (dict(novelty="cfn", novelty_kwargs={"hidden": 256}), TypeError,
         "novelty_kwargs['hidden'] must be a list or tuple of layer widths, got 256"),
        (dict(novelty="cfn", novelty_kwargs={"lr": 0}), ValueError,
         "novelty_kwargs['lr'] = 0.0 is outside (0, inf)"),
        (dict(novelty="cfn", novelty_kwargs={"alpha": 2}), ValueError,
         "novelty_kwargs['alpha'] = 2.0 is outside [0, 1]"),
        (dict(novelty="cfn", novelty_kwargs={"network": "mlp"}), TypeError,
         "novelty_kwargs['network'] must be callable or None, got 'mlp'"),
        (dict(novelty="rnd", novelty_kwargs={"squared": 1}), TypeError,
         "novelty_kwargs['squared'] must be a bool"),
        (dict(novelty="knownness", rule="doie", novelty_kwargs={"method": "ball"}), ValueError,
         "novelty_kwargs['method'] = 'ball' is not one of [kdtree, cdist]"),
        (dict(novelty="exact-counts", novelty_kwargs={"m": "2"}), TypeError,
         "novelty_kwargs['m'] must be a real number, got '2'"),
    ],
)  # fmt: skip
def test_keyword_dictionaries_are_checked_before_training(kw, exc, needle):
    _refused(exc, needle, **kw)


def test_valid_keyword_dictionaries_pass_unchanged():
    kw = dict(env="point-maze", env_kwargs={"maze": "u", "max_steps": 20}, rule="doie",
              novelty="knownness", novelty_kwargs={"d0": 0.1, "eps": 0.02, "low": [0, 0],
                                                   "high": [1, 1], "method": "cdist"})  # fmt: skip
    c = DQNConfig(**kw)
    assert check_config(c) is c
    assert c.to_dict()["novelty_kwargs"] == kw["novelty_kwargs"]


def test_one_hot_environments_keep_their_open_options():
    """Environments taking ``**params`` check their own options when built."""
    check_config(DQNConfig(env="combolock", env_kwargs={"n": 5, "max_steps": 20}))


# --------------------------------------------------------------------------------------------
# Novelty constructors: the same options, given directly
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "build, exc, needle",
    [
        (lambda: CFN((3,), 2, 0, prior="no"), TypeError, "prior must be a bool"),
        (lambda: CFN((3,), 2, 0, prioritized=0), TypeError, "prioritized must be a bool"),
        (lambda: CFN((3,), 2, 0, zero_coins=None), TypeError, "zero_coins must be a bool"),
        (lambda: CFN((3,), 2, 0, conv="false"), TypeError, "conv must be a bool"),
        (lambda: CFN((3,), 2, 0, hidden=256), TypeError, "hidden must be a list or tuple"),
        (lambda: CFN((3,), 2, 0, hidden="256"), TypeError, "hidden must be a list or tuple"),
        (lambda: CFN((3,), 2, 0, hidden=[8, 0]), ValueError, "hidden[1] = 0"),
        (lambda: CFN((3,), 2, 0, lr="1e-3"), TypeError, "lr must be a real number"),
        (lambda: CFN((3,), 2, 0, lr=math.nan), ValueError, "lr = nan must be finite"),
        (lambda: CFN((3,), 2, 0, lr=[1e-3]), TypeError, "lr must be a real number"),
        (lambda: CFN((3,), 2, 0, alpha=True), TypeError, "alpha must be a real number"),
        (lambda: CFN((3,), 2, 0, alpha=math.nan), ValueError, "alpha = nan must be finite"),
        (lambda: CFN((3,), 2, 0, d=2.5), TypeError, "d must be an integer, got 2.5"),
        (lambda: CFN((3,), 2, 0, d=True), TypeError, "d must be an integer, got True"),
        (lambda: CFN((3,), 2, 0, batch_size="64"), TypeError, "batch_size must be an integer"),
        (lambda: CFN((3,), 2, 0, capacity=math.nan), TypeError, "capacity must be an integer"),
        (lambda: CFN((3,), 2, 0, capacity=2**70), ValueError, "capacity = 1180591620717411303424"),
        (lambda: CFN((3,), 2, 0, network="mlp"), TypeError, "network must be callable"),
        (lambda: CFN((3,), 2, 0, optimizer=5), TypeError, "optimizer must be callable"),
        (lambda: RND((3,), 2, 0, squared="no"), TypeError, "squared must be a bool"),
        (lambda: RND((3,), 2, 0, normalize_bonus=1), TypeError, "normalize_bonus must be a bool"),
        (lambda: RND((3,), 2, 0, obs_clip=math.inf), ValueError, "obs_clip = inf must be finite"),
        (lambda: RND((3,), 2, 0, obs_clip=math.nan), ValueError, "obs_clip = nan must be finite"),
        (lambda: RND((3,), 2, 0, out_dim=0.5), TypeError, "out_dim must be an integer"),
        (lambda: DiscretizedCounts((3,), 2, d0=0.1, adaptive="yes"), TypeError,
         "adaptive must be a bool"),
        (lambda: DiscretizedCounts((3,), 2, d0=0.1, rescale_every_batch=1), TypeError,
         "rescale_every_batch must be a bool"),
        (lambda: DiscretizedCounts((3,), 2, d0="0.1"), TypeError, "d0 must be a real number"),
        (lambda: DiscretizedCounts((3,), 2, d0=math.inf), ValueError, "d0 = inf must be finite"),
        (lambda: DiscretizedCounts((3,), 2, d0=0.1, m=math.nan), ValueError,
         "m = nan must be finite"),
        (lambda: DiscretizedCounts((3,), 2, d0=0.1, delta=-1), ValueError,
         "delta = -1.0 is outside"),
        (lambda: DiscretizedCounts((3,), 2, d0=0.1, action_scale=math.nan), ValueError,
         "action_scale = nan must be finite"),
        (lambda: DiscretizedCounts((2,), 2, d0=0.1, low=[0, math.inf], high=[1, 1]), ValueError,
         "low[1] = inf must be finite"),
        (lambda: DiscretizedCounts((2,), 2, d0=0.1, low=[[0], [1, 2]], high=1), TypeError,
         "low must be a number or a flat list"),
        (lambda: DiscretizedCounts((2,), 2, d0=0.1, low=[], high=[]), ValueError,
         "low must not be empty"),
        (lambda: ExactCounts((3,), 2, m="2"), TypeError, "m must be a real number"),
        (lambda: ExactCounts((3,), 2, m=True), TypeError, "m must be a real number"),
        (lambda: ExactCounts((3,), 2, m=math.inf), ValueError, "m = inf must be finite"),
        (lambda: Knownness((3,), 2, d0=0.1, adaptive="no"), TypeError, "adaptive must be a bool"),
        (lambda: Knownness((3,), 2, d0=0.1, method=None), TypeError, "method must be a string"),
        (lambda: Knownness((3,), 2, d0=0.1, method=["kdtree"]), TypeError,
         "method must be a string"),
        (lambda: Knownness((3,), 2, d0=0.1, action_encoding=1), TypeError,
         "action_encoding must be a string"),
        (lambda: Knownness((3,), 2, d0=0.1, chunk=0), ValueError, "chunk = 0"),
        (lambda: Knownness((3,), 2, d0=0.1, chunk=1.5), TypeError, "chunk must be an integer"),
        (lambda: Knownness((3,), 2, d0=0.1, eps=math.nan), ValueError, "eps = nan must be finite"),
        (lambda: Knownness((3,), 2, d0=0.1, eps="0"), TypeError, "eps must be a real number"),
        (lambda: Knownness((3,), 2, d0=[0.1]), TypeError, "d0 must be a real number"),
    ],
)  # fmt: skip
def test_novelty_constructor_options_are_strict(build, exc, needle):
    with pytest.raises(exc) as info:
        build()
    assert needle in str(info.value), str(info.value)


@pytest.mark.parametrize("name", sorted(MODULES))
def test_every_keyword_option_of_a_module_is_in_its_options_table(name):
    """``check_options`` (what ``check_config`` uses) knows exactly the constructor's options."""
    cls = MODULES[name]
    params = inspect.signature(cls.__init__).parameters.values()
    keyword = {p.name for p in params if p.kind is inspect.Parameter.KEYWORD_ONLY}
    assert set(cls.OPTIONS) == keyword


def test_check_options_without_a_prefix_names_the_option():
    with pytest.raises(TypeError, match="option 'bogus' is not an option of CFN"):
        check_options(CFN, {"bogus": 1})
    with pytest.raises(TypeError, match="options must be a dict"):
        check_options(CFN, "d=3")
    assert check_options(CFN, {"d": 20.0, "prior": np.bool_(False)}) == {"d": 20, "prior": False}


def test_valid_lenient_values_still_build_the_same_module():
    """Integral floats for counts, numpy scalars and numpy bools stay valid, with the same
    result as the plain Python values."""
    a = CFN((3,), 2, 0, d=4.0, lr=np.float64(1e-3), prior=np.bool_(True), hidden=(8,))
    b = CFN((3,), 2, 0, d=4, lr=1e-3, prior=True, hidden=[8])
    x = torch.rand(5, 3, generator=torch.Generator().manual_seed(0))
    assert torch.equal(a.bonus(x), b.bonus(x)) and (a.d, a.use_prior) == (4, True)


# --------------------------------------------------------------------------------------------
# Replay options
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kw, exc, needle",
    [
        (dict(prioritized="no"), TypeError, "prioritized must be a bool"),
        (dict(prioritized=1), TypeError, "prioritized must be a bool"),
        (dict(prioritized=None), TypeError, "prioritized must be a bool"),
        (dict(alpha=math.nan), ValueError, "alpha = nan must be finite"),
        (dict(alpha=-0.1), ValueError, "alpha = -0.1 is outside [0, 1]"),
        (dict(alpha=1.5), ValueError, "alpha = 1.5 is outside [0, 1]"),
        (dict(alpha="0.6"), TypeError, "alpha must be a real number"),
        (dict(alpha=True), TypeError, "alpha must be a real number"),
        (dict(alpha=math.inf), ValueError, "alpha = inf must be finite"),
        (dict(beta=math.nan), ValueError, "beta = nan must be finite"),
        (dict(beta=-1.0), ValueError, "beta = -1.0 is outside [0, 1]"),
        (dict(beta=2.0), ValueError, "beta = 2.0 is outside [0, 1]"),
        (dict(beta=None), TypeError, "beta must be a real number"),
        (dict(capacity=0), ValueError, "capacity = 0 is outside"),
        (dict(capacity=True), TypeError, "capacity must be an integer"),
        (dict(capacity=2.5), TypeError, "capacity must be an integer"),
        (dict(capacity="10"), TypeError, "capacity must be an integer"),
        (dict(capacity=2**70), ValueError, "capacity = 1180591620717411303424 is outside"),
        (dict(capacity=10**12, obs_shape=(100,)), ValueError,
         "capacity = 1000000000000 transitions of shape (100,) need"),
        (dict(obs_shape=3), TypeError, "obs_shape must be a tuple"),
        (dict(obs_shape="3"), TypeError, "obs_shape must be a tuple"),
        (dict(obs_shape=(0,)), ValueError, "obs_shape[0] = 0 is outside"),
        (dict(obs_shape=(2.5,)), TypeError, "obs_shape[0] must be an integer"),
        (dict(obs_shape=("3",)), TypeError, "obs_shape[0] must be an integer"),
        (dict(obs_dtype="not-a-dtype"), TypeError, "obs_dtype must be a numpy dtype"),
        (dict(obs_dtype=object), TypeError, "obs_dtype must be a numeric dtype"),
        (dict(obs_dtype=bool), TypeError, "obs_dtype must be a numeric dtype"),
    ],
)  # fmt: skip
def test_replay_options_are_strict(kw, exc, needle):
    args = dict(capacity=8, obs_shape=(2,), seed=0)
    args.update(kw)
    with pytest.raises(exc) as info:
        Replay(args.pop("capacity"), args.pop("obs_shape"), **args)
    assert needle in str(info.value), str(info.value)


def test_replay_edge_options_are_valid():
    """alpha = 0 (uniform weights), beta = 1 (full correction), a numpy capacity and a
    torch.Size shape are accepted, and the buffer samples as before."""
    rb = Replay(np.int64(4), torch.Size([1]), seed=0, prioritized=True, alpha=0.0, beta=1.0)
    for i in range(4):
        rb.add(np.array([i]), 0, float(i), np.array([i + 1]), False, False)
    b = rb.sample(16)
    assert rb.capacity == 4 and rb.obs_shape == (1,)
    np.testing.assert_array_equal(b.weights.numpy(), np.ones(16, np.float32))


def test_a_valid_config_round_trips_through_json_unchanged():
    c = DQNConfig(env="riverswim", rule="bbe", novelty="exact-counts", kappa=0.5, clip=True,
                  hidden=(16,), steps=50)  # fmt: skip
    d = check_config(c).to_dict()
    again = DQNConfig(**{**json.loads(json.dumps(d)), "hidden": tuple(d["hidden"])})
    assert dataclasses.asdict(check_config(again)) == dataclasses.asdict(c)
