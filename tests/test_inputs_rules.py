"""Bad and extreme inputs to :mod:`tabular.rules`: every rule on numpy, torch and
array-api-strict, for each input class of the module docstring's policy.

=================  ==========================================================================
class              what a case asserts
=================  ==========================================================================
int, bool          integer / boolean arrays are promoted to the backend's default floating
                   dtype and give the float64 formula's value (the old bug: a Python-number
                   parameter cast to the input's integer dtype, 0.0 where 0.4 is right)
float16, bfloat16  promoted to float32: the float64 formula's value to float32 accuracy
nan (number)       a NaN or infinite Python-number parameter is refused, naming it
nan (entry)        a NaN array entry gives NaN exactly where the formula depends on it, the
                   float64 formula's value elsewhere, on every backend and the compiled path
inf (entry)        the IEEE value (a limit where the formula has one), the same everywhere
zero scale/count   ``d0 = 0``, ``gamma * v_max = 0`` refused by name; a zero update count is 1
empty              an empty batch gives an empty result; an empty reduction axis is refused
0-d                0-d arrays broadcast like numbers; a rule that reduces refuses them
kinds              lists, strings, complex arrays, mismatched next-state axes refused by name
=================  ==========================================================================

Every expected value is computed here in float64 numpy from the printed formula (the MBIE
expectation from a per-row greedy written out below, itself checked against
:func:`tabular.optimistic.optimistic_expectation`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pytest

from tabular import optimistic, rules

torch = pytest.importorskip("torch")
xps = pytest.importorskip("array_api_strict")

BACKENDS = ("numpy", "torch", "strict")
NP_DTYPES = {"float64": np.float64, "float32": np.float32, "float16": np.float16,
             "int": np.int64, "bool": np.bool_}  # fmt: skip
TORCH_DTYPES = {"float64": torch.float64, "float32": torch.float32, "float16": torch.float16,
                "bfloat16": torch.bfloat16, "int": torch.int64, "bool": torch.bool}  # fmt: skip
STRICT_DTYPES = {"float64": xps.float64, "float32": xps.float32, "int": xps.int64,
                 "bool": xps.bool}  # fmt: skip
ARRAY_TYPES = {"numpy": (np.ndarray, np.generic), "torch": torch.Tensor,
               "strict": type(xps.asarray(1.0))}  # fmt: skip


def arr(backend: str, a, dtype: str = "float64"):
    """``a`` (float64 data) as an array of ``backend`` and ``dtype``."""
    a = np.asarray(a, dtype=np.float64)
    if dtype in ("int", "bool"):
        a = a.astype(NP_DTYPES[dtype])
    if backend == "numpy":
        return a.astype(NP_DTYPES[dtype])
    if backend == "torch":
        return torch.asarray(a).to(TORCH_DTYPES[dtype])
    return xps.asarray(a, dtype=STRICT_DTYPES[dtype])


def to_np(x) -> np.ndarray:
    if isinstance(x, torch.Tensor):
        x = x.detach().cpu()
        return (x.double() if x.is_floating_point() else x).numpy()
    return np.asarray(x)


def dtype_name(x) -> str:
    return str(x.dtype).rsplit(".", 1)[-1]


def default_float(backend: str) -> str:
    return {"numpy": "float64", "torch": str(torch.get_default_dtype()).rsplit(".")[-1],
            "strict": "float64"}[backend]  # fmt: skip


# --------------------------------------------------------------------------------------------
# The float64 references
# --------------------------------------------------------------------------------------------


def mbie_ref(p, v, eps_t, v_max=None) -> np.ndarray:
    """``max q @ v`` over the L1 ball, row by row: walk the states in increasing ``v`` and
    move ``eps_t / 2`` of their mass to the best state (the absorbing ``v_max`` one if given);
    NaN for a row with a NaN input."""
    p, eps_t = np.asarray(p, dtype=np.float64), np.asarray(eps_t, dtype=np.float64)
    v = np.broadcast_to(np.asarray(v, dtype=np.float64), p.shape)
    eps_t = np.broadcast_to(eps_t, p.shape[:-1])
    out = np.empty(p.shape[:-1])
    for idx in np.ndindex(*p.shape[:-1]):
        pr, vr, e = p[idx], v[idx], float(eps_t[idx])
        if np.isnan(pr).any() or np.isnan(vr).any() or math.isnan(e):
            out[idx] = np.nan
            continue
        if v_max is not None:
            pr, vr = np.append(pr, 0.0), np.append(vr, v_max)
        order = np.argsort(vr, kind="stable")
        best = order[-1]
        left, q = e / 2.0, pr.copy()
        for i in order[:-1]:
            take = min(left, q[i])
            q[i] -= take
            q[best] += take
            left -= take
        out[idx] = float(q @ vr)
    return out[()] if out.ndim else float(out)


def _mean_sq(f):
    return np.mean(np.asarray(f) ** 2, axis=-1)


def _q_plus(q, k, qm):
    return k * q + (1.0 - k) * qm


# --------------------------------------------------------------------------------------------
# The rules, their data and formulas
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Spec:
    """A rule with integer-valued arrays ``ints``, 0/1 arrays ``bits`` (for booleans),
    Python-number ``params``, its float64 formula ``ref(**kwargs)``, the arrays whose last
    axis it reduces over (``axis``) and the arrays that carry the batch axis (``batched``)."""

    fn: Callable
    ints: dict
    bits: dict
    params: dict
    ref: Callable
    axis: tuple[str, ...] = ()
    batched: tuple[str, ...] = field(default=())
    index: bool = False  # returns indices (doie_action)


P_INT = [[1, 0, 0], [0, 1, 0]]  # one-hot rows: valid distributions in every dtype
V_INT = [0, 1, 2]

SPECS: dict[str, Spec] = {
    "td_target": Spec(
        rules.td_target, {"r": [1, 0], "v_next": [3, 1]}, {"r": [1, 0], "v_next": [1, 1]},
        {"gamma": 0.9}, lambda r, v_next, gamma: r + gamma * v_next,
        batched=("r", "v_next")),
    "q_learning_update": Spec(
        rules.q_learning_update, {"q": [1, 2], "target": [3, 0]}, {"q": [1, 0], "target": [0, 1]},
        {"alpha": 0.3}, lambda q, target, alpha: q + alpha * (target - q),
        batched=("q", "target")),
    "bbe_target": Spec(
        rules.bbe_target, {"r": [1, 0], "v_next": [3, 1], "bonus": [1, 2]},
        {"r": [1, 0], "v_next": [1, 1], "bonus": [0, 1]}, {"gamma": 0.9},
        lambda r, v_next, bonus, gamma: r + bonus + gamma * v_next,
        batched=("r", "v_next", "bonus")),
    "vmi_target": Spec(
        rules.vmi_target, {"r": [1, 0], "v_next": [3, 1], "weight": [0, 1]},
        {"r": [1, 0], "v_next": [1, 0], "weight": [0, 1]}, {"v_max": 10.5, "gamma": 0.9},
        lambda r, v_next, weight, v_max, gamma: r + gamma * (weight * v_max
                                                             + (1 - weight) * v_next),
        batched=("r", "v_next", "weight")),
    "vmi_weight": Spec(
        rules.vmi_weight, {"bonus": [0, 1, 3]}, {"bonus": [0, 1, 1]},
        {"kappa": 7.0, "gamma": 0.95, "v_max": 20.0},
        lambda bonus, kappa, gamma, v_max: np.clip(kappa / (gamma * v_max) * bonus, 0, 1),
        batched=("bonus",)),
    "q_plus": Spec(
        rules.q_plus, {"q": [[1, 2], [3, 0]], "knownness": [[1, 0], [0, 1]]},
        {"q": [[1, 0], [1, 1]], "knownness": [[1, 0], [0, 1]]}, {"q_max": 8.5},
        lambda q, knownness, q_max: _q_plus(q, knownness, q_max), batched=("q", "knownness")),
    "doie_target": Spec(
        rules.doie_target, {"r": [1, 0], "q_next": [[1, 2], [3, 0]],
                            "knownness_next": [[1, 1], [1, 0]]},
        {"r": [1, 0], "q_next": [[1, 0], [1, 1]], "knownness_next": [[1, 1], [1, 0]]},
        {"q_max_next": 8.5, "gamma": 0.9},
        lambda r, q_next, knownness_next, q_max_next, gamma: r + gamma * np.max(
            _q_plus(q_next, knownness_next, q_max_next), axis=-1),
        axis=("q_next",), batched=("r", "q_next", "knownness_next")),
    "doie_action": Spec(
        rules.doie_action, {"q": [[1, 2], [3, 0]], "knownness": [[1, 1], [1, 0]]},
        {"q": [[1, 0], [1, 1]], "knownness": [[1, 1], [1, 0]]}, {"q_max": 8.5},
        lambda q, knownness, q_max: np.argmax(_q_plus(q, knownness, q_max), axis=-1),
        axis=("q",), batched=("q", "knownness"), index=True),
    "knownness": Spec(
        rules.knownness, {"d_min": [0, 1, 3]}, {"d_min": [0, 1, 1]}, {"d0": 0.5},
        lambda d_min, d0: 1.0 / (1.0 + (d_min / d0) ** 2), batched=("d_min",)),
    "optimistic_d_min": Spec(
        rules.optimistic_d_min, {"d_min": [0, 1, 3]}, {"d_min": [0, 1, 1]}, {"eps": 0.4},
        lambda d_min, eps: np.maximum(d_min - eps, 0.0), batched=("d_min",)),
    "clip_target": Spec(
        rules.clip_target, {"y": [1, 2, 3]}, {"y": [0, 1, 1]}, {"v_max": 2.5},
        lambda y, v_max: np.minimum(y, v_max), batched=("y",)),
    "cfn_bonus": Spec(
        rules.cfn_bonus, {"f": [[1, -1, 1], [0, 2, 0]]}, {"f": [[1, 0, 1], [0, 1, 0]]}, {},
        lambda f: np.sqrt(_mean_sq(f)), axis=("f",), batched=("f",)),
    "cfn_priority": Spec(
        rules.cfn_priority, {"n_updates": [1, 3], "f": [[1, -1, 1], [0, 2, 0]]},
        {"n_updates": [1, 0], "f": [[1, 0, 1], [0, 1, 0]]}, {"alpha": 0.3},
        lambda n_updates, f, alpha: alpha / np.maximum(n_updates, 1.0)
        + (1 - alpha) * _mean_sq(f),
        axis=("f",), batched=("n_updates", "f")),
    "expected_value": Spec(
        rules.expected_value, {"p": P_INT, "v": V_INT}, {"p": P_INT, "v": [0, 1, 1]}, {},
        lambda p, v: np.sum(p * v, axis=-1), axis=("p", "v"), batched=("p",)),
    "empirical_expectation": Spec(
        rules.empirical_expectation, {"r": [1, 0], "p": P_INT, "v": V_INT},
        {"r": [1, 0], "p": P_INT, "v": [0, 1, 1]}, {"gamma": 0.9},
        lambda r, p, v, gamma: r + gamma * np.sum(p * v, axis=-1),
        axis=("p", "v"), batched=("r", "p")),
    "mbie_expectation": Spec(
        rules.mbie_expectation, {"p": P_INT, "v": V_INT}, {"p": P_INT, "v": [0, 1, 1]},
        {"eps_t": 0.8}, lambda p, v, eps_t, v_max=None: mbie_ref(p, v, eps_t, v_max),
        axis=("p", "v"), batched=("p",)),
    "mbie_eb_expectation": Spec(
        rules.mbie_eb_expectation, {"r": [1, 0], "p": P_INT, "v": V_INT, "bonus": [1, 2]},
        {"r": [1, 0], "p": P_INT, "v": [0, 1, 1], "bonus": [0, 1]}, {"gamma": 0.9},
        lambda r, p, v, gamma, bonus: r + bonus + gamma * np.sum(p * v, axis=-1),
        axis=("p", "v"), batched=("r", "p", "bonus")),
    "vmi_expectation": Spec(
        rules.vmi_expectation, {"r": [1, 0], "p": P_INT, "v": V_INT, "weight": [0, 1]},
        {"r": [1, 0], "p": P_INT, "v": [0, 1, 1], "weight": [0, 1]},
        {"gamma": 0.9, "v_max": 10.5},
        lambda r, p, v, gamma, weight, v_max: r + gamma * (
            weight * v_max + (1 - weight) * np.sum(p * v, axis=-1)),
        axis=("p", "v"), batched=("r", "p", "weight")),
    "distributional_mbie": Spec(
        rules.distributional_mbie, {"r": [1, 0], "p": P_INT, "v": V_INT},
        {"r": [1, 0], "p": P_INT, "v": [0, 1, 1]}, {"gamma": 0.9, "eps_t": 0.8, "v_max": 10.5},
        lambda r, p, v, gamma, eps_t, v_max: r + gamma * mbie_ref(p, v, eps_t, v_max),
        axis=("p", "v"), batched=("r", "p")),
}  # fmt: skip


def _ref(spec: Spec, data: dict) -> np.ndarray:
    kw = {k: np.asarray(x, dtype=np.float64) for k, x in data.items()}
    with np.errstate(all="ignore"):
        return np.asarray(spec.ref(**kw, **spec.params))


def _call(spec: Spec, backend: str, data: dict, dtype: str = "float64", **params):
    kw = {k: arr(backend, x, dtype) for k, x in data.items()}
    return spec.fn(**kw, **{**spec.params, **params})


def _check(out, expected, backend: str, *, rtol: float, dtype: str | None = None):
    assert isinstance(out, ARRAY_TYPES[backend]), type(out)
    if dtype is not None:
        assert dtype_name(out) == dtype, (dtype_name(out), dtype)
    np.testing.assert_allclose(to_np(out).astype(np.float64), expected, rtol=rtol, atol=rtol)


def test_the_mbie_reference_is_the_optimistic_expectation():
    rng = np.random.default_rng(0)
    p = rng.dirichlet(np.ones(5), 20)
    v = np.round(rng.uniform(0, 4, 5), 1)
    eps = rng.uniform(0, 2, 20)
    for vm in (None, 3.0, 6.0):
        np.testing.assert_allclose(mbie_ref(p, v, eps, vm),
                                   optimistic.optimistic_expectation(p, v, eps, v_max=vm),
                                   atol=1e-12)  # fmt: skip


# --------------------------------------------------------------------------------------------
# int, bool, float16, bfloat16: promoted, the right answer
# --------------------------------------------------------------------------------------------


def test_an_integer_distribution_gives_0_4_not_0():
    """The issue's case: p = [1, 0], v = [0, 1] as integers, eps_t = 0.8: 0.4 of the mass
    moves to the better state. A parameter cast to the input's dtype gave 0.0."""
    for backend in BACKENDS:
        out = rules.mbie_expectation(arr(backend, [1, 0], "int"), arr(backend, [0, 1], "int"), 0.8)
        assert float(to_np(out)) == pytest.approx(0.4, abs=1e-7), backend


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name", sorted(SPECS))
def test_integer_arrays_are_promoted_to_the_default_float(name, backend):
    spec = SPECS[name]
    out = _call(spec, backend, spec.ints, "int")
    want = None if spec.index else default_float(backend)
    _check(out, _ref(spec, spec.ints), backend, rtol=1e-6, dtype=want)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name", sorted(SPECS))
def test_boolean_arrays_are_promoted_to_the_default_float(name, backend):
    spec = SPECS[name]
    out = _call(spec, backend, spec.bits, "bool")
    want = None if spec.index else default_float(backend)
    _check(out, _ref(spec, spec.bits), backend, rtol=1e-6, dtype=want)


@pytest.mark.parametrize("backend,dtype", [("numpy", "float16"), ("torch", "float16"),
                                           ("torch", "bfloat16")])  # fmt: skip
@pytest.mark.parametrize("name", sorted(SPECS))
def test_half_precision_arrays_are_computed_in_float32(name, backend, dtype):
    """Integer-valued half-precision inputs are exact; the non-integer Python parameters
    (0.9, 0.8, 2.5, ...) would lose digits in float16 arithmetic (0.9 -> 0.8999)."""
    spec = SPECS[name]
    out = _call(spec, backend, spec.ints, dtype)
    _check(out, _ref(spec, spec.ints), backend, rtol=1e-6,
           dtype=None if spec.index else "float32")  # fmt: skip


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name", ["mbie_expectation", "distributional_mbie", "clip_target",
                                  "vmi_target", "knownness", "cfn_priority"])  # fmt: skip
def test_one_integer_argument_among_float64_ones(name, backend):
    """Only the first array argument is an integer array; the others float64. (On torch the
    integer array becomes float32, the default, and a float32 tensor with dimensions is not
    widened by 0-d float64 ones: torch's promotion, so float32 accuracy there.)"""
    spec = SPECS[name]
    first = next(iter(spec.ints))
    kw = {k: arr(backend, x, "int" if k == first else "float64") for k, x in spec.ints.items()}
    out = spec.fn(**kw, **spec.params)
    dtype = "float64" if len(spec.ints) > 1 else default_float(backend)
    _check(out, _ref(spec, spec.ints), backend, rtol=1e-6 if backend == "torch" else 1e-12,
           dtype=dtype)  # fmt: skip


@pytest.mark.parametrize("backend", ["numpy", "torch"])
def test_non_integer_float16_values_keep_float32_accuracy(backend):
    p = np.array([[0.5, 0.25, 0.25], [0.0, 0.75, 0.25]])
    v = np.array([0.5, 1.25, 2.0])
    out = rules.mbie_expectation(arr(backend, p, "float16"), arr(backend, v, "float16"), 0.3)
    _check(out, mbie_ref(p, v, 0.3), backend, rtol=1e-6, dtype="float32")
    out = rules.vmi_target(arr(backend, [1.25, -0.5], "float16"), arr(backend, [3.5, 0.75],
                           "float16"), 0.1, 10.0, 0.99)  # fmt: skip
    expected = np.array([1.25, -0.5]) + 0.99 * (1.0 + 0.9 * np.array([3.5, 0.75]))
    _check(out, expected, backend, rtol=1e-6, dtype="float32")


@pytest.mark.parametrize("backend", BACKENDS)
def test_python_ints_and_bools_count_as_floats(backend):
    y = arr(backend, [1.0, 2.0, 3.0])
    _check(rules.clip_target(y, 2), np.array([1.0, 2.0, 2.0]), backend, rtol=1e-12)
    _check(rules.td_target(y, y, True), np.array([2.0, 4.0, 6.0]), backend, rtol=1e-12)
    assert rules.td_target(1, 2, 1) == 3.0 and isinstance(rules.td_target(1, 2, 1), float)


@pytest.mark.parametrize("backend", BACKENDS)
def test_complex_arrays_are_refused(backend):
    if backend == "numpy":
        z = np.ones(3, dtype=complex)
    elif backend == "torch":
        z = torch.ones(3, dtype=torch.complex128)
    else:
        z = xps.ones(3, dtype=xps.complex128)
    with pytest.raises(TypeError, match=r"^r must hold real numbers, got dtype .*complex"):
        rules.td_target(z, 1.0, 0.9)


# --------------------------------------------------------------------------------------------
# NaN and infinity
# --------------------------------------------------------------------------------------------

PARAMS = [(name, param) for name in sorted(SPECS) for param in SPECS[name].params]


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize("name,param", PARAMS)
def test_a_non_finite_python_number_parameter_is_refused_by_name(name, param, value, backend):
    spec = SPECS[name]
    with pytest.raises(ValueError, match=rf"^{param} = {value!r} is not finite"):
        _call(spec, backend, spec.ints, **{param: value})


@pytest.mark.parametrize("value", [np.float64(np.nan), np.float32(np.inf)])
def test_non_finite_numpy_scalars_are_refused_like_python_numbers(value):
    with pytest.raises(ValueError, match=r"^gamma = (nan|inf) is not finite"):
        rules.td_target(np.ones(2), np.ones(2), value)
    with pytest.raises(ValueError, match=r"^eps_t = (nan|inf) is not finite"):
        rules.mbie_expectation(np.eye(2), np.arange(2.0), value)


def _nan_cases():
    for name, spec in sorted(SPECS.items()):
        for arg in spec.ints:
            yield name, arg


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name,arg", list(_nan_cases()))
def test_a_nan_entry_gives_nan_where_the_formula_depends_on_it(name, arg, backend):
    """NaN at the first entry of one array: the output is NaN exactly where the float64
    formula is NaN, and the formula's value elsewhere (doie_action: NaN counts as largest)."""
    spec = SPECS[name]
    data = {k: np.asarray(x, dtype=np.float64) for k, x in spec.ints.items()}
    data[arg] = data[arg].copy()
    data[arg].flat[0] = np.nan
    out = _call(spec, backend, data)
    expected = _ref(spec, data)
    if spec.index:
        q_plus = _q_plus(data["q"], data["knownness"], spec.params["q_max"])
        expected = np.where(np.isnan(q_plus).any(-1), np.argmax(np.isnan(q_plus), -1), expected)
    assert np.isnan(expected).any() or spec.index  # the case tests something
    _check(out, expected, backend, rtol=1e-12)


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_nan_radius_array_gives_nan_not_the_plain_expectation(backend):
    """The issue's case: a NaN eps_t passed through as p @ v on the compiled numpy path."""
    p, v = np.array([[0.5, 0.5, 0.0]] * 2), np.array([0.0, 1.0, 2.0])
    out = rules.mbie_expectation(arr(backend, p), arr(backend, v), arr(backend, [np.nan, 0.5]))
    _check(out, np.array([np.nan, 1.0]), backend, rtol=1e-12)
    out = rules.mbie_expectation(arr(backend, p), arr(backend, v), arr(backend, [np.nan, 0.5]),
                                 5.0)  # fmt: skip
    _check(out, np.array([np.nan, 1.75]), backend, rtol=1e-12)


def test_a_nan_v_max_array_gives_nan_on_the_compiled_path():
    out = rules.mbie_expectation(np.array([0.5, 0.5]), np.array([0.0, 1.0]), 0.5, np.array(np.nan))
    assert np.isnan(out)


INF = math.inf
#: (rule, arrays, params, expected): an infinite entry where the formula has a limit.
INF_LIMITS = [
    ("knownness", {"d_min": [INF, 0.0]}, {"d0": 0.5}, [0.0, 1.0]),
    ("optimistic_d_min", {"d_min": [INF, 1.0]}, {"eps": 0.4}, [INF, 0.6]),
    ("vmi_weight", {"bonus": [INF, 0.0]}, {"kappa": 1.0, "gamma": 0.9, "v_max": 10.0},
     [1.0, 0.0]),
    ("clip_target", {"y": [INF, -INF]}, {"v_max": 2.5}, [2.5, -INF]),
    ("td_target", {"r": [INF, 1.0], "v_next": [1.0, -INF]}, {"gamma": 0.9}, [INF, -INF]),
    ("cfn_priority", {"n_updates": [INF, 2.0], "f": [[1.0, 1.0], [0.0, 0.0]]}, {"alpha": 0.5},
     [0.5, 0.25]),
    ("cfn_bonus", {"f": [[INF, 0.0], [1.0, 1.0]]}, {}, [INF, 1.0]),
    ("mbie_expectation", {"p": [[0.5, 0.5, 0.0]], "v": [0.0, 1.0, 2.0], "eps_t": [INF]}, {},
     [2.0]),
    ("doie_action", {"q": [[1.0, INF], [-INF, 0.0]], "knownness": [[1.0, 1.0], [1.0, 1.0]]},
     {"q_max": 5.0}, [1, 1]),
    ("q_plus", {"q": [[INF, 1.0]], "knownness": [[1.0, 0.0]]}, {"q_max": 5.0}, [[INF, 5.0]]),
]  # fmt: skip


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name,data,params,expected", INF_LIMITS,
                         ids=[c[0] for c in INF_LIMITS])  # fmt: skip
def test_an_infinite_entry_gives_the_limit(name, data, params, expected, backend):
    fn = SPECS[name].fn
    out = fn(**{k: arr(backend, x) for k, x in data.items()}, **params)
    _check(out, np.array(expected, dtype=np.float64), backend, rtol=1e-12)


#: Infinite values in the sort-based rules: NaN where IEEE arithmetic meets inf - inf or
#: 0 * inf (the compiled kernel would give inf for the first two: it defers), -inf where the
#: kept mass sits on a -inf target.
INF_VALUES = [
    ("mbie_expectation", [0.0, INF, 2.0], None, np.nan),
    ("mbie_expectation", [0.0, 1.0, INF], None, np.nan),
    ("mbie_expectation", [-INF, 1.0, 2.0], 5.0, np.nan),
    ("expected_value", [0.0, 1.0, INF], None, np.nan),  # 0 * inf at a zero-mass state
    ("distributional_mbie", [-INF, 1.0, 2.0], 5.0, -INF),
]


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name,v,v_max,expected", INF_VALUES)
def test_an_infinite_value_is_the_same_non_finite_answer_everywhere(
    name, v, v_max, expected, backend
):
    p = np.array([[0.5, 0.5, 0.0]])
    args = {"p": arr(backend, p), "v": arr(backend, v)}
    if name == "mbie_expectation":
        out = rules.mbie_expectation(**args, eps_t=0.5, v_max=v_max)
    elif name == "distributional_mbie":
        out = rules.distributional_mbie(1.0, **args, gamma=0.9, eps_t=0.5, v_max=v_max)
    else:
        out = rules.expected_value(**args)
    reference = rules._mbie_expectation_sorted(rules.namespace(p), p, np.asarray(v), 0.5, v_max) \
        if name == "mbie_expectation" else None  # fmt: skip
    got = to_np(out)
    if reference is not None:
        np.testing.assert_array_equal(got, reference)  # the compiled path defers to this one
    np.testing.assert_array_equal(got, [expected])


# --------------------------------------------------------------------------------------------
# Degenerate parameters: zero scales and counts
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("d0", [0.0, 0, -0.5, np.float32(0.0)])
def test_a_zero_or_negative_length_scale_is_refused(d0, backend):
    with pytest.raises(ValueError, match=r"^d0 = -?0\.[05] must be > 0 \(the length scale"):
        rules.knownness(arr(backend, [0.0, 1.0]), d0)


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_length_scale_array_is_used_as_given(backend):
    out = rules.knownness(arr(backend, [0.0, 1.0]), arr(backend, 0.5))
    _check(out, np.array([1.0, 0.2]), backend, rtol=1e-12)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("param,value", [("gamma", 0.0), ("gamma", -0.1), ("v_max", 0.0),
                                         ("v_max", -2.0)])  # fmt: skip
def test_a_vmi_weight_with_an_infinite_lambda_is_refused(param, value, backend):
    kw = {"kappa": 1.0, "bonus": arr(backend, [0.0, 1.0]), "gamma": 0.9, "v_max": 10.0}
    kw[param] = value
    with pytest.raises(ValueError, match=rf"^{param} = {value!r} must be > 0 \(lambda"):
        rules.vmi_weight(**kw)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("counts", [[0.0, 0.0], [0.0, 4.0], [0.5, 1.0]])
def test_an_update_count_below_one_counts_as_one(counts, backend):
    f = np.array([[1.0, -1.0], [0.5, 0.5]])
    out = rules.cfn_priority(arr(backend, counts), arr(backend, f), 0.5)
    expected = 0.5 / np.maximum(counts, 1.0) + 0.5 * _mean_sq(f)
    assert np.isfinite(to_np(out)).all()
    _check(out, expected, backend, rtol=1e-12)


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_zero_python_count_is_one_and_a_negative_one_is_refused(backend):
    f = arr(backend, [1.0, -1.0, 1.0])
    _check(rules.cfn_priority(0, f, 0.5), np.array(1.0), backend, rtol=1e-12)
    with pytest.raises(ValueError, match=r"^n_updates = -1\.0 is negative"):
        rules.cfn_priority(-1, f, 0.5)


# --------------------------------------------------------------------------------------------
# Empty batches, empty axes, 0-d arrays
# --------------------------------------------------------------------------------------------


def _empty_batch(spec: Spec) -> dict:
    out = {}
    for k, x in spec.ints.items():
        a = np.asarray(x, dtype=np.float64)
        out[k] = a[:0] if k in spec.batched else a
    return out


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name", sorted(SPECS))
def test_an_empty_batch_gives_an_empty_result(name, backend):
    spec = SPECS[name]
    out = _call(spec, backend, _empty_batch(spec))
    assert isinstance(out, ARRAY_TYPES[backend])
    assert tuple(out.shape) == tuple(_ref(spec, _empty_batch(spec)).shape)
    assert math.prod(out.shape) == 0


def _axis_cases():
    for name, spec in sorted(SPECS.items()):
        for arg in spec.axis:
            yield name, arg


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name,arg", list(_axis_cases()))
def test_an_empty_reduction_axis_is_refused_by_name(name, arg, backend):
    spec = SPECS[name]
    data = {k: np.asarray(x, dtype=np.float64) for k, x in spec.ints.items()}
    data[arg] = data[arg][..., :0]
    if name.startswith("doie"):
        for k in data:
            if data[k].ndim == 2:
                data[k] = data[k][..., :0]
    names = arg if not name.startswith("doie") else r"q.*"
    with pytest.raises(ValueError, match=rf"^({names} has an empty last axis|{names}.* A >= 1)"):
        _call(spec, backend, data)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name,arg", list(_axis_cases()))
def test_a_0d_array_where_a_rule_reduces_is_refused_by_name(name, arg, backend):
    spec = SPECS[name]
    data = {k: np.asarray(x, dtype=np.float64) for k, x in spec.ints.items()}
    data = {k: (x.flat[0] * np.ones(()) if k == arg or name.startswith("doie") else x)
            for k, x in data.items()}  # fmt: skip
    if name.startswith("doie"):
        data = {k: np.asarray(x).reshape(-1)[0] * np.ones(()) for k, x in data.items()}
    pattern = (
        rf"^{arg} must have a last axis .*got a 0-d array"
        if not name.startswith("doie")
        else r"must broadcast to a shape \(\.\.\., A\) .*got shape \(\)"
    )
    with pytest.raises(ValueError, match=pattern):
        _call(spec, backend, data)


ELEMENTWISE = [n for n, s in sorted(SPECS.items()) if not s.axis]


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name", ELEMENTWISE)
def test_0d_arrays_broadcast_like_numbers(name, backend):
    spec = SPECS[name]
    data = {k: np.asarray(x, dtype=np.float64).flat[-1] * np.ones(()) for k, x in spec.ints.items()}
    out = _call(spec, backend, data)
    assert isinstance(out, ARRAY_TYPES[backend]) and tuple(out.shape) == ()
    _check(out, _ref(spec, data), backend, rtol=1e-12)


@pytest.mark.parametrize("name", ["cfn_bonus", "expected_value", "doie_action"])
def test_a_python_number_where_a_rule_reduces_is_refused(name):
    with pytest.raises(ValueError, match=r"(must have a last axis .*the number 1\.0|got shape)"):
        if name == "cfn_bonus":
            rules.cfn_bonus(1.0)
        elif name == "expected_value":
            rules.expected_value(1.0, np.ones(3))
        else:
            rules.doie_action(1.0, 1.0, 2.0)


# --------------------------------------------------------------------------------------------
# Kinds and shapes
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("value,kind", [([1.0, 2.0], "a list of length 2"), ("0.9", "str"),
                                        (1 + 2j, "complex"), (None, "NoneType")])  # fmt: skip
@pytest.mark.parametrize("name,param", [("td_target", "gamma"), ("knownness", "d0"),
                                        ("mbie_expectation", "eps_t")])  # fmt: skip
def test_a_non_number_non_array_is_refused_by_name(name, param, value, kind):
    spec = SPECS[name]
    with pytest.raises(TypeError, match=rf"^{param} must be a real number or an array .*{kind}"):
        _call(spec, "numpy", spec.ints, **{param: value})


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name", ["expected_value", "mbie_expectation", "distributional_mbie"])
def test_a_value_vector_of_another_length_is_refused(name, backend):
    spec = SPECS[name]
    data = {**spec.ints, "v": [0, 1]}
    with pytest.raises(ValueError, match=r"^v has 2 next-state values .* p has S = 3"):
        _call(spec, backend, data)


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_v_max_vector_is_refused_by_mbie_expectation(backend):
    with pytest.raises(ValueError, match=r"^v_max must be a number or a 0-d array, got shape"):
        rules.mbie_expectation(arr(backend, P_INT), arr(backend, V_INT), 0.5,
                               arr(backend, [3.0, 4.0]))  # fmt: skip


def test_namespace_names_the_argument_it_cannot_read():
    with pytest.raises(TypeError, match=r"^argument 1 of namespace\(\) .*a list of length 2"):
        rules.namespace(np.ones(2), [1.0, 2.0])


@pytest.mark.parametrize("backend", BACKENDS)
def test_valid_float_inputs_are_unchanged(backend):
    """The policy changes nothing for float64 inputs: bit-identical to the formula."""
    r, v = np.array([1.0, 0.25]), np.array([3.0, -1.5])
    out = rules.td_target(arr(backend, r), arr(backend, v), 0.9)
    np.testing.assert_array_equal(to_np(out), r + 0.9 * v)
    p, vv = np.array([[0.2, 0.3, 0.5], [0.6, 0.4, 0.0]]), np.array([0.5, 2.0, 1.0])
    np.testing.assert_allclose(to_np(rules.mbie_expectation(arr(backend, p), arr(backend, vv),
                                                            0.7)),
                               mbie_ref(p, vv, 0.7), rtol=1e-14, atol=1e-14)  # fmt: skip


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("p_shape, v_shape, eps_shape", [
    ((3, 4), (4,), (2,)),       # eps_t's batch against p's
    ((3, 4), (2, 4), ()),       # v's batch against p's
    ((2, 3, 4), (4,), (2,)),    # eps_t against the last batch axis
])  # fmt: skip
def test_mbie_batch_shapes_that_do_not_broadcast_are_named(backend, p_shape, v_shape,
                                                           eps_shape):
    """The same message on every backend, the fast path's included: the three arguments with
    their batch shapes (never the backend's numbering of its own arguments)."""
    p = arr(backend, np.full(p_shape, 0.25))
    v = arr(backend, np.arange(4.0) * np.ones(v_shape))
    eps = arr(backend, np.full(eps_shape, 0.1)) if eps_shape else 0.1
    msg = (f"the batch shapes of p {p_shape[:-1]}, v {v_shape[:-1]} and eps_t {eps_shape} "
           "do not broadcast")
    with pytest.raises(ValueError, match=re.escape(msg)):
        rules.mbie_expectation(p, v, eps)
