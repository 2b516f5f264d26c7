"""Tests of the ``fitted-q`` validation experiment (:mod:`deep.validate.fitted_q`)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from deep.validate import base  # noqa: E402
from deep.validate import fitted_q as fq  # noqa: E402
from tabular import rules  # noqa: E402
from tabular.backups import optimistic_value_iteration  # noqa: E402
from tabular.empirical import EmpiricalModel  # noqa: E402


def _tiny(rule: str, kappa: float = 1.0, seed: int = 0) -> dict:
    """A combination lock of 3 states, a short FQI (well under a second)."""
    kappa = kappa if rule in fq.SCALED_RULES else 0.0
    c = {
        "id": f"tiny-{rule}-seed{seed}", "env": "combolock", "env_kwargs": {"n": 3},
        "rule": rule, "kappa": kappa, "seed": seed, "gamma": 0.9, "n_max": 3,
        "hidden": [16], "iterations": 40, "steps": 10, "lr": 3e-3,
    }  # fmt: skip
    if rule == "doie":
        c["m"] = 1.0
    return c


def _by_hand(rule: str, config: dict, n: np.ndarray) -> np.ndarray:
    """Tabular iteration on the *samples*: ``Q(s, a) <-`` the mean over the dataset's
    transitions from ``(s, a)`` of the rule's one-sample target (tabular.rules, numpy), with
    the bonus ``1 / sqrt(n)`` and (DOIE) the knownness ``1 - (n + 1)^-m`` computed from the
    counts here."""
    data = fq.collect(config)
    S, A = data.n_states, data.n_actions
    gamma, kappa, m = config["gamma"], config["kappa"], config.get("m")
    v_max = 1.0 / (1.0 - gamma)
    B = 1.0 / np.sqrt(n)
    K = None if m is None else 1.0 - (n + 1.0) ** (-m)
    pair = data.s * A + data.a
    Q = np.zeros((S, A))
    for _ in range(3000):
        v_next = Q.max(axis=1)[data.s_next]
        if rule == "plain":
            y = rules.td_target(data.r, v_next, gamma)
        elif rule == "bbe":
            y = rules.bbe_target(data.r, v_next, kappa * B.ravel()[pair], gamma)
        elif rule == "vmi":
            w = np.clip(kappa / (gamma * v_max) * B.ravel()[pair], 0.0, 1.0)
            y = rules.vmi_target(data.r, v_next, w, v_max, gamma)
        else:
            y = rules.doie_target(data.r, Q[data.s_next], K[data.s_next], v_max, gamma)
        Q = (np.bincount(pair, weights=y, minlength=S * A) / n.ravel()).reshape(S, A)
    return Q


@pytest.fixture(scope="module")
def tiny_records():
    return {rule: fq.run(_tiny(rule)) for rule in fq.RULE_ORDER}


@pytest.mark.parametrize("rule", fq.RULE_ORDER)
def test_tabular_q_equals_iteration_by_hand(rule, tiny_records):
    rec = tiny_records[rule]
    n = np.array(rec["counts"])
    assert n.min() >= 1  # every pair is in the dataset
    np.testing.assert_allclose(rec["q_tabular"], _by_hand(rule, rec["config"], n),
                               rtol=0, atol=1e-8)  # fmt: skip


def test_record_is_consistent(tiny_records):
    for rule, rec in tiny_records.items():
        c = rec["config"]
        qn, qt = np.array(rec["q_network"]), np.array(rec["q_tabular"])
        assert qn.shape == qt.shape == (rec["n_states"], rec["n_actions"])
        assert len(rec["sup_over_v_max_curve"]) == len(rec["regression_error_curve"])
        assert len(rec["sup_over_v_max_curve"]) == c["iterations"]
        # the stored final distance is the one of the stored tables
        assert rec["sup_over_v_max"] == pytest.approx(
            np.abs(qn - qt).max() / rec["v_max"], abs=1e-6
        ), rule
        assert rec["v_max"] == pytest.approx(1.0 / (1.0 - c["gamma"]))
        assert rec["n_samples"] == int(np.sum(rec["counts"]))
    json.dumps(tiny_records)  # JSON-ready


def test_same_config_gives_identical_records(tiny_records):
    for rule in ("bbe", "doie"):
        assert fq.run(_tiny(rule)) == tiny_records[rule]
    assert fq.run(_tiny("bbe", seed=1)) != tiny_records["bbe"]


def test_every_rule_shares_the_seed_s_dataset():
    a, b = fq.collect(_tiny("plain")), fq.collect(_tiny("vmi"))
    for name in ("s", "a", "r", "s_next", "n"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    np.testing.assert_array_equal(np.bincount(a.s * a.n_actions + a.a), a.n.ravel())


def test_doie_fixed_point_reduces_to_empirical_and_to_v_max():
    """Knownness 1 everywhere is plain value iteration; knownness 0 is ``R + gamma V_MAX``."""
    g = np.random.default_rng(0)
    S, A, gamma, v_max = 4, 3, 0.9, 10.0
    P = g.dirichlet(np.ones(S), size=(S, A))
    R = g.uniform(0, 1, (S, A))
    q1, _, bound = fq.doie_fixed_point(P, R, np.ones((S, A)), gamma, v_max)
    assert bound <= 1e-10
    ref = optimistic_value_iteration((P, R, np.ones((S, A), bool)), gamma, method="empirical")
    np.testing.assert_allclose(q1, ref.q, rtol=0, atol=1e-9)
    q0, _, _ = fq.doie_fixed_point(P, R, np.zeros((S, A)), gamma, v_max)
    np.testing.assert_allclose(q0, R + gamma * v_max, rtol=0, atol=1e-12)


def test_tabular_fixed_point_of_bbe_with_zero_scale_is_plain():
    data = fq.collect(_tiny("bbe"))
    B = 1.0 / np.sqrt(data.n)
    K = np.zeros_like(B)
    q_bbe, _, _ = fq.tabular_fixed_point("bbe", data, B, K, 0.9, 0.0, 10.0)
    q_vmi, _, _ = fq.tabular_fixed_point("vmi", data, B, K, 0.9, 0.0, 10.0)
    q_plain, _, _ = fq.tabular_fixed_point("plain", data, B, K, 0.9, 0.0, 10.0)
    np.testing.assert_allclose(q_bbe, q_plain, rtol=0, atol=1e-9)
    np.testing.assert_allclose(q_vmi, q_plain, rtol=0, atol=1e-9)
    model = EmpiricalModel.from_transitions(data.n_states, data.n_actions, data.s, data.a,
                                            data.r, data.s_next)  # fmt: skip
    assert np.all(model.n == data.n)


@pytest.mark.parametrize("profile", ["quick", "full"])
def test_configs_have_unique_file_name_safe_ids(profile):
    cs = fq.configs(profile, 2)
    ids = [c["id"] for c in cs]
    assert len(set(ids)) == len(ids)
    assert all(re.fullmatch(r"[A-Za-z0-9._-]+", i) for i in ids)
    assert {c["rule"] for c in cs} == set(fq.RULE_ORDER)
    assert {c["seed"] for c in cs} == {0, 1}
    json.dumps(cs)
    with pytest.raises(ValueError, match="profile"):
        fq.configs("huge", 1)


def _synthetic(rule, kappa, sup, q_tab_max, q_net_max, env="combolock", seed=0):
    """A record with one-pair tables ``Q_tab = q_tab_max``, ``Q_net = Q_tab + sup`` (V_MAX 1)."""
    return {
        "config": {"id": f"{env}-{rule}-{kappa}-{seed}", "env": env, "env_kwargs": {},
                   "rule": rule, "kappa": kappa, "seed": seed, "n_max": 2, "gamma": 0.9,
                   **({"m": 2.0} if rule == "doie" else {})},
        "v_max": 1.0, "q_tabular": [[q_tab_max]], "q_network": [[q_tab_max + sup]],
        "bonus_max": 1.0,
        "sup_over_v_max": sup, "regression_error_curve": [sup / 10],
        "max_q_tabular_over_v_max": q_tab_max, "max_q_network_over_v_max": q_net_max,
    }  # fmt: skip


def _seeds3(rule, kappa, sups, q_tab_max, q_net_max):
    return [_synthetic(rule, kappa, sup, q_tab_max, q_net_max, seed=i)
            for i, sup in enumerate(sups)]  # fmt: skip


def test_summarize_computes_verdicts_from_records():
    records = [
        *_seeds3("plain", 0.0, [0.01, 0.012, 0.011], 0.9, 0.9),
        *_seeds3("bbe", 0.1, [0.01, 0.011, 0.012], 0.8, 0.8),
        # BBE misses the criterion at kappa 2 in every seed, exceeds V_MAX
        *_seeds3("bbe", 2.0, [0.2, 0.21, 0.19], 2.5, 2.3),
        *_seeds3("vmi", 0.1, [0.04, 0.041, 0.039], 0.7, 0.7),
        # one seed of three far off: the interval of the setting's mean straddles 0.05
        *_seeds3("vmi", 2.0, [0.01, 0.011, 0.3], 1.0, 1.01),
        *_seeds3("doie", 0.0, [0.001, 0.002, 0.001], 0.99, 0.99),
    ]
    out = fq.summarize(records, "full")
    verdicts = dict(zip([*fq.RULE_ORDER, "bound"], out["verdicts"], strict=True))
    assert [verdicts[r]["verdict"] for r in fq.RULE_ORDER] == [
        base.REPRODUCED, base.NOT_REPRODUCED, base.INCONCLUSIVE, base.REPRODUCED]
    assert [verdicts[r]["passed"] for r in fq.RULE_ORDER] == [True, False, None, True]
    bbe = verdicts["bbe"]["numbers"]
    assert bbe["worst_run"] == "combolock-bbe-2.0-1" and bbe["max_sup_over_v_max"] == 0.21
    assert bbe["interval"]["estimate"] == pytest.approx(0.2)
    assert bbe["interval"]["low"] >= 0.19 and bbe["interval"]["high"] <= 0.21
    assert bbe["mean_sup_over_v_max_by_setting"]["combolock kappa=0.1"] == pytest.approx(0.011)
    assert "over 10 seeds" in verdicts["plain"]["criterion"]
    assert verdicts["bound"]["passed"] is True
    assert verdicts["bound"]["verdict"] == base.REPRODUCED
    assert verdicts["bound"]["numbers"]["bbe_ceiling_1_plus_kappa_max_bonus_at_largest_kappa"] == 3
    assert out["measured"]["max_q_over_v_max"]["bbe"]["kappa=2"]["tabular"] == 2.5
    # resolution: VMI at kappa 2 (1.0) is 0.01 from DOIE (0.99), yet its networks are nearer
    # their own fixed point (1.3: 0.3 against 0.31); so are VMI at kappa 0.1's (0.74: 0.04
    # against 0.06)
    assert verdicts["vmi"]["numbers"]["min_separation_over_v_max"] == pytest.approx(0.01)
    assert verdicts["vmi"]["numbers"]["identified"] == "6/6"
    assert verdicts["plain"]["numbers"]["identified"] == "3/3"
    # the bound fails when one run of VMI has tabular values above V_MAX; BBE's values above
    # V_MAX are arithmetic and no longer part of it
    over = records[:-4] + [_synthetic("vmi", 2.0, 0.01, 1.2, 1.2, seed=2)] + records[-3:]
    assert fq.summarize(over, "full")["verdicts"][-1]["passed"] is False
    tame = [r if r["config"]["kappa"] != 2.0 or r["config"]["rule"] != "bbe" else
            _synthetic("bbe", 2.0, 0.01, 0.95, 0.95, seed=r["config"]["seed"])
            for r in records]  # fmt: skip
    assert fq.summarize(tame, "full")["verdicts"][-1]["passed"] is True
    json.dumps(out)


def test_one_seed_gives_inconclusive_convergence_with_a_point_verdict():
    records = [_synthetic("plain", 0.0, 0.01, 0.9, 0.9), _synthetic("bbe", 2.0, 0.2, 2.5, 2.3)]
    plain, bbe = fq.summarize(records, "quick")["verdicts"][:2]
    assert plain["verdict"] == bbe["verdict"] == base.INCONCLUSIVE
    assert plain["numbers"]["point_verdict"] == base.REPRODUCED
    assert bbe["numbers"]["point_verdict"] == base.NOT_REPRODUCED


def test_rows_and_registration(tiny_records):
    rows = fq.rows(list(tiny_records.values()))
    assert [r["rule"] for r in rows] == list(fq.RULE_ORDER)
    assert all(r["passed"] == (r["sup_over_v_max"] <= fq.CRITERION) for r in rows)
    assert base.get("fitted-q") is fq.EXPERIMENT
    assert fq.EXPERIMENT.run is fq.run and fq.EXPERIMENT.summarize is fq.summarize


def test_figure_from_stored_records(tmp_path, tiny_records):
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure

    from simlemma_app.figures.validate_fitted_q import (
        plot_validate_fitted_q,
        validate_fitted_q_data,
    )

    out = tmp_path / "quick"
    (out / "records").mkdir(parents=True)
    for rec in tiny_records.values():
        (out / "records" / f"{rec['config']['id']}.json").write_text(json.dumps(rec))
    (out / "summary.json").write_text(json.dumps(fq.summarize(list(tiny_records.values()),
                                                              "quick")))  # fmt: skip
    data = validate_fitted_q_data(tmp_path)
    assert data.source == "quick" and len(data.ids) == 4
    assert sorted(data.rules) == sorted(fq.RULE_ORDER)
    fig = plot_validate_fitted_q(data)
    assert isinstance(fig, Figure)
    left, right = fig.axes[:2]
    assert len(right.lines) == 4 + 1  # every setting's mean curve (one seed each), the criterion
    assert data.setting_seeds == (1, 1, 1, 1) and len(data.settings) == 4
    for mean, low, high, curve in zip(data.curve_mean, data.curve_low, data.curve_high,
                                      data.curves, strict=True):  # fmt: skip
        np.testing.assert_array_equal(mean, curve)  # one seed: the run's curve, no band
        np.testing.assert_array_equal(low, mean)
        np.testing.assert_array_equal(high, mean)
    assert right.get_legend().get_title().get_text() == (
        "mean per setting; 1 seed: mean only, no band")
