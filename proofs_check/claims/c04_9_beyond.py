r"""Beyond the thesis (chapter 4, appendix B): the exact suprema of Theorem 1 with one state,
of Sec. 4.1.5's policy loss, of Theorem 2 (Sec. 4.2-4.2.1) and of the options bound (B.3).

Our results, not the thesis's (registered with ``ours=True``; the adversarial searches against
Theorem 1 and Eq. 4.4, ``adv-thm-1`` and ``adv-classic``, are in :mod:`.c04_9_adversarial`):

* ``beyond-thm-2``: the exact supremum under Theorem 2's premises for every ``eps_r``:
  ``min(Eq. 4.13, v_max)``; Eq. 4.13 exceeds ``v_max`` exactly when
  ``eps_r > (1 - gamma) v_max``, and there a one-state pair attains ``v_max``.
* ``beyond-options``: the exact supremum of the options gap (appendix B.3) for every ``eps_t``:
  ``r_max / (1 - gamma) - (r_max - eps_r) / (1 - max(0, gamma - (n - 1) eps_t))`` for
  ``n >= 2``, and ``eps_r`` for ``n = 1``.
* ``beyond-small-S``: with one state the supremum under Theorem 1's premises is
  ``eps_r / (1 - gamma)``, below Eq. 4.11 whenever ``eps_t > 0`` and ``eps_r < r_max``.
* ``beyond-sec-4.1.5``: the exact supremum of the optimal-policy loss of Sec. 4.1.5 is
  ``min(2 * Eq. 4.11, V_MAX)``: the factor 2 is attained whenever ``2 * Eq. 4.11 <= V_MAX``.

The closed forms are the sharp bounds of :mod:`simlemma.bounds` (``sharp``, ``sharp_vmax``,
``options_sharp``, ``optimal_policy_loss_sharp``) and their witnesses those of
:mod:`simlemma.witnesses`; each claim checks its closed form against a witness (exact evaluation
of concrete models, premises measured) and against the search.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

import tabular
from simlemma import bounds, premises, witnesses
from tabular import OptionModel

from .. import adversarial as adv
from ..ledger import Evidence, Profile, Status, check, claim
from ._search_settings import _ATTAIN, _ITERS, _MATCH, _ROUND, _rel, _seed

__all__ = ["sup_options"]


def sup_options(gamma: float, eps_t: float, eps_r: float, n_states: int, r_max: float = 1.0):
    """:func:`simlemma.bounds.options_sharp`, extended to ``n = 1``: a zero-diagonal option
    with one state cannot move, so ``V = R`` and the supremum is ``eps_r``."""
    if n_states == 1:
        return eps_r
    return bounds.options_sharp(gamma, eps_t, eps_r, n_states, r_max)


# --------------------------------------------------------------------------------------------
# beyond-thm-2.
# --------------------------------------------------------------------------------------------

#: (gamma, eps_t, eps_r, v_max, n_states); the first four have eps_r > (1 - gamma) v_max.
VMAX_CASES = (
    (0.9, 0.2, 0.5, 2.0, 2),
    (0.5, 1.0, 0.9, 1.0, 2),
    (0.9, 0.0, 0.3, 1.0, 3),
    (0.99, 1.5, 0.05, 1.0, 2),
    (0.9, 0.2, 0.1, 2.0, 2),
    (0.9, 0.5, 0.05, 1.0, 3),
)

claim(
    "beyond-thm-2",
    "Theorem 2, Eq. 4.13 and Sec. 4.2.1 (tightness only for eps_r <= (1 - gamma) V_MAX)",
    "Under Theorem 2's premises (rewards >= 0, all values in [0, v_max]) the exact supremum of "
    "|V - V_hat| is min(Eq. 4.13, v_max) for every eps_r. Eq. 4.13 - v_max = (eps_r - (1 - "
    "gamma) v_max) / (1 - gamma (1 - eps_t / 2)), so for eps_r > (1 - gamma) v_max Eq. 4.13 "
    "exceeds v_max and is not tight; there the supremum v_max is attained by one self-looping "
    "state with reward (1 - gamma) v_max in M and 0 in M_hat (eps_t = 0 suffices). The "
    "adversarial search over 2-3 state models reaches the closed form in both regimes.",
    Status.TIGHT,
    ours=True,
)


@check("beyond-thm-2")
def vmax_switch_symbolic(profile: Profile) -> Evidence:
    g, e, er, vm = sp.symbols("gamma e eps_r v_max", positive=True)
    eq413 = (er + g * e * vm) / (1 - g * (1 - e))
    residual = sp.simplify(eq413 - vm - (er - (1 - g) * vm) / (1 - g * (1 - e)))
    return Evidence(
        kind="symbolic",
        passed=residual == 0,
        summary="Eq. 4.13 - v_max - (eps_r - (1-gamma) v_max)/(1 - gamma(1 - eps_t/2)) "
        f"simplifies to {residual} (e = eps_t/2): Eq. 4.13 > v_max iff eps_r > (1-gamma) v_max",
        residual=str(residual),
    )


@check("beyond-thm-2")
def vmax_witnesses_attain_closed_form(profile: Profile) -> Evidence:
    rows, worst = [], 0.0
    ok = True
    for g, et, er, vm, _ in VMAX_CASES[:4]:
        w = witnesses.sharp_vmax(g, et, er, vm)
        m, mh = w.mdp, w.mdp_hat
        v, vh = tabular.evaluate(m, w.policy), tabular.evaluate(mh, w.policy)
        gap = float(v[0] - vh[0])
        err = _rel(gap, bounds.sharp_vmax(g, et, er, vm))
        worst = max(worst, err)
        meas_t, meas_r = premises.transition_error(m, mh), premises.reward_error(m, mh)
        ok &= bool(meas_t <= et and meas_r <= er and v.max() <= vm * (1 + 1e-15) and vh.min() >= 0)
        rows.append({"gamma": g, "eps_t": et, "eps_r": er, "v_max": vm, "gap": gap,
                     "eq_4_13": bounds.tight_vmax(g, et, er, vm), "eps_r_used": meas_r})
    for g, et, er, vm, _ in VMAX_CASES[4:]:
        w = witnesses.tight_vmax(g, et, er, vm)  # the thesis's witness, Sec. 4.2.1
        wc = w.check()
        err = _rel(wc.gap, bounds.sharp_vmax(**w.params))
        worst = max(worst, err)
        ok &= bool(wc.eps_t <= et + 1e-15 and wc.eps_r <= er + 1e-15 and wc.reward_min >= 0)
        rows.append({"gamma": g, "eps_t": et, "eps_r": er, "v_max": vm, "gap": wc.gap,
                     "eq_4_13": wc.bound, "witness": "Sec. 4.2.1"})
    return Evidence(
        kind="witness",
        passed=ok and worst <= _ATTAIN,
        summary=f"gap = min(Eq. 4.13, v_max) to rel. {worst:.1e}: one-state witness (= v_max) in "
        "4 settings with eps_r > (1-gamma) v_max, the Sec. 4.2.1 witness (= Eq. 4.13) in 2 with "
        "eps_r <= (1-gamma) v_max; premises measured",
        instances=len(rows),
        worst_ratio=1.0 - worst,
        witness=rows[0],
        details={"cases": rows},
    )


@check("beyond-thm-2")
def vmax_search_matches_closed_form(profile: Profile) -> Evidence:
    rows, ratios = [], []
    for k, (g, et, er, vm, S) in enumerate(VMAX_CASES):
        r = adv.worst_gap_search_vmax(g, et, er, S, v_max=vm, restarts=profile.restarts,
                                      iters=_ITERS, seed=_seed(profile, "beyond-thm-2", k))
        q = r.gap / bounds.sharp_vmax(g, et, er, vm)
        ratios.append(q)
        rows.append({"gamma": g, "eps_t": et, "eps_r": er, "v_max": vm, "n_states": S,
                     "gap": r.gap, "closed_form": bounds.sharp_vmax(g, et, er, vm),
                     "ratio_eq_4_13": r.ratios["tight_vmax"], "ratio_closed_form": q})
    passed = max(ratios) <= 1.0 + _ROUND and min(ratios) >= 1.0 - _MATCH
    return Evidence(
        kind="adversarial",
        passed=passed,
        summary=f"search / min(Eq. 4.13, v_max) in [{min(ratios):.9f}, {max(ratios):.12f}] over "
        f"{len(rows)} settings; search / Eq. 4.13 as low as "
        f"{min(r['ratio_eq_4_13'] for r in rows):.4f} when eps_r > (1-gamma) v_max",
        instances=len(rows),
        worst_ratio=max(ratios),
        details={"cases": rows},
    )


# --------------------------------------------------------------------------------------------
# beyond-options.
# --------------------------------------------------------------------------------------------

#: (gamma, eps_t, eps_r, n_states); the first four have (n - 1) eps_t > gamma.
OPTIONS_CASES = (
    (0.9, 0.5, 0.1, 3),
    (0.6, 0.5, 0.2, 4),
    (0.5, 0.3, 0.0, 5),
    (0.9, 0.2, 0.3, 6),
    (0.9, 0.2, 0.1, 2),
    (0.9, 0.05, 0.1, 3),
    (0.9, 0.3, 0.1, 1),
    (0.5, 0.5, 0.4, 1),
)

claim(
    "beyond-options",
    "Sec. 4.1.6, appendix B.3 and B.3.1 (witness needs (|S| - 1) eps_t <= gamma)",
    "For option models with zero diagonal, per-entry transition error eps_t and rewards in "
    "[0, r_max], the exact supremum of the options value gap is r_max/(1-gamma) - (r_max - "
    "eps_r)/(1 - max(0, gamma - (|S|-1) eps_t)) for |S| >= 2: the printed bound when "
    "(|S|-1) eps_t <= gamma, and r_max/(1-gamma) - (r_max - eps_r) (strictly below the printed "
    "bound if eps_r < r_max) when the B.3.1 witness cannot be built; it is attained by true "
    "options moving uniformly with discounted probability gamma/(|S|-1) whose estimates never "
    "move. With "
    "|S| = 1 no option can move and the supremum is eps_r. Search over option models agrees.",
    Status.TIGHT,
    ours=True,
)


@check("beyond-options")
def options_witness_attains(profile: Profile) -> Evidence:
    rows, worst, ok = [], 0.0, True
    for g, et, er, n in OPTIONS_CASES:
        if n == 1:
            om = OptionModel(np.zeros((1, 1, 1)), np.array([[1.0]]), g)
            om_hat = OptionModel(np.zeros((1, 1, 1)), np.array([[1.0 - er]]), g)
        else:
            w = witnesses.options_sharp(g, et, er, n)
            om, om_hat = w.mdp, w.mdp_hat
        gap = float(np.max(tabular.option_value_gap(om, om_hat, np.zeros(n, dtype=np.int64))))
        closed = sup_options(g, et, er, n)
        err = _rel(gap, closed) if closed > 0 else abs(gap)
        worst = max(worst, err)
        ok &= premises.option_transition_error(om, om_hat) <= et + 1e-15
        ok &= premises.option_reward_error(om, om_hat) <= er + 1e-15
        ok &= bool(np.all(np.diagonal(om.P[:, 0, :]) == 0))
        printed = bounds.options_tight(g, et, er, n) if n > 1 else None
        rows.append({"gamma": g, "eps_t": et, "eps_r": er, "n_states": n, "gap": gap,
                     "closed_form": closed, "printed": printed,
                     "printed_over_sup": printed / closed if printed and closed else None})
    return Evidence(
        kind="witness",
        passed=bool(ok) and worst <= _ATTAIN,
        summary=f"witness gap = closed form to rel. {worst:.1e} in {len(rows)} settings; where "
        "(|S|-1) eps_t > gamma the printed bound is up to "
        f"{max(r['printed_over_sup'] or 0 for r in rows[:4]):.4f}x the supremum",
        instances=len(rows),
        worst_ratio=1.0 - worst,
        witness=rows[0],
        details={"cases": rows},
    )


@check("beyond-options")
def options_search_matches_closed_form(profile: Profile) -> Evidence:
    rows, ratios = [], []
    for k, (g, et, er, n) in enumerate(OPTIONS_CASES):
        r = adv.options_gap_search(g, et, er, n, restarts=profile.restarts, iters=6 * _ITERS,
                                   seed=_seed(profile, "beyond-options", k))
        closed = sup_options(g, et, er, n)
        q = r.gap / closed if closed > 0 else (1.0 if r.gap <= 1e-15 else np.inf)
        ratios.append(q)
        rows.append({"gamma": g, "eps_t": et, "eps_r": er, "n_states": n, "gap": r.gap,
                     "closed_form": closed, "ratio": q,
                     "ratio_printed": r.ratios["options_tight"]})
    passed = max(ratios) <= 1.0 + _ROUND and min(ratios) >= 1.0 - _MATCH
    return Evidence(
        kind="adversarial",
        passed=passed,
        summary=f"search / closed form in [{min(ratios):.9f}, {max(ratios):.12f}] over "
        f"{len(rows)} settings (|S| = 1..6, both sides of (|S|-1) eps_t = gamma)",
        instances=len(rows),
        worst_ratio=max(ratios),
        details={"cases": rows},
    )


# --------------------------------------------------------------------------------------------
# beyond-small-S.
# --------------------------------------------------------------------------------------------

#: (gamma, eps_t, eps_r, n_actions) with one state.
SMALL_CASES = ((0.9, 0.2, 0.1, 1), (0.5, 2.0, 0.3, 2), (0.99, 1.0, 0.01, 1), (0.7, 0.4, 1.0, 2))

claim(
    "beyond-small-S",
    "Theorem 1, Eq. 4.11 and its witness (Sec. 4.1.4, two states)",
    "With a single state both models send all mass back to it, so transitions cannot differ and "
    "the exact supremum of |V - V_hat| is eps_r/(1 - gamma) (attained by rewards r_max and "
    "r_max - eps_r), strictly below Eq. 4.11 whenever gamma > 0, eps_t > 0 and eps_r < r_max "
    "(at gamma = 0 both are eps_r); from two states on Eq. 4.11 is attained (the thesis's "
    "witness; adv-thm-1). Likewise with one state the supremum is min(eps_r/(1 - gamma), "
    "v_max) under Theorem 2's premises and eps_r H over H undiscounted steps (sharp_vmax and "
    "sharp_finite with n_states=1), each attained.",
    Status.TIGHT,
    ours=True,
)


@check("beyond-small-S")
def single_state_exact(profile: Profile) -> Evidence:
    rows, ratios, worst_w = [], [], 0.0
    for k, (g, et, er, A) in enumerate(SMALL_CASES):
        r = adv.worst_gap_search(g, et, er, 1, A, restarts=profile.restarts, iters=_ITERS // 3,
                                 seed=_seed(profile, "beyond-small-S", k))
        closed = bounds.sharp(g, et, er, n_states=1)
        w1 = witnesses.sharp(g, et, er, n_states=1)
        m, mh = w1.mdp, w1.mdp_hat
        w = float(tabular.value_gap(m, mh, [0])[0])
        worst_w = max(worst_w, _rel(w, closed))
        ratios.append(r.gap / closed)
        rows.append({"gamma": g, "eps_t": et, "eps_r": er, "n_actions": A, "search": r.gap,
                     "closed_form": closed, "witness": w, "eq_4_11": r.bounds["tight"],
                     "sup_over_eq_4_11": closed / r.bounds["tight"]})
    passed = (
        worst_w <= _ATTAIN and max(ratios) <= 1.0 + _ROUND and min(ratios) >= 1.0 - _MATCH
    )
    return Evidence(
        kind="adversarial",
        passed=passed,
        summary=f"|S| = 1: search / (eps_r/(1-gamma)) in [{min(ratios):.9f}, {max(ratios):.12f}]"
        f", witness to rel. {worst_w:.1e}; supremum / Eq. 4.11 = "
        + ", ".join(f"{r['sup_over_eq_4_11']:.3f}" for r in rows),
        instances=len(rows),
        worst_ratio=max(ratios),
        details={"cases": rows},
    )


# --------------------------------------------------------------------------------------------
# beyond-sec-4.1.5.
# --------------------------------------------------------------------------------------------

#: (gamma, eps_t, eps_r); the first three have 2 * Eq. 4.11 <= V_MAX, the rest above.
LOSS_CASES = (
    (0.9, 0.02, 0.01),
    (0.5, 0.2, 0.1),
    (0.99, 0.001, 0.002),
    (0.9, 0.2, 0.1),
    (0.5, 1.0, 0.4),
)

claim(
    "beyond-sec-4.1.5",
    "Sec. 4.1.5 (value loss of the estimate's optimal policy, factor 2)",
    "The exact supremum of V*(s) - V^{pi_hat*}(s) under the premises of Theorem 1 is "
    "min(2 * Eq. 4.11, V_MAX): the factor 2 is attained whenever 2 * Eq. 4.11 <= V_MAX, and "
    "otherwise the loss is capped by V_MAX (values lie in [0, V_MAX]), also attained. Witness: "
    "three states, two actions at s0; a stays with reward 1 in M but leaks eps_t/2 to a "
    "zero state in M_hat with reward 1 - eps_r; b earns c and leaks eps_t/2 to the zero state in "
    "M, earns c + eps_r and leaks to a reward-1 state in M_hat, with c = max(0, 1 - 2 eps_r - "
    "gamma (eps_t/2)/(1-gamma)); then b is optimal in M_hat (tied with a when c > 0). A local "
    "search over 2-state, 2-action models finds smaller losses and never exceeds the bound.",
    Status.TIGHT,
    ours=True,
)


@check("beyond-sec-4.1.5")
def policy_loss_symbolic(profile: Profile) -> Evidence:
    g, e, er = sp.symbols("gamma e eps_r", positive=True)
    c = 1 - 2 * er - g * e / (1 - g)
    loss = 1 / (1 - g) - c / (1 - g + g * e)
    two_tight = 2 * (1 / (1 - g) - (1 - er) / (1 - g * (1 - e)))
    residual = sp.simplify(loss - two_tight)
    return Evidence(
        kind="symbolic",
        passed=residual == 0,
        summary=f"witness loss - 2 * Eq. 4.11 simplifies to {residual} (r_max = 1, e = eps_t/2); "
        "equivalently V_MAX - 2 Eq. 4.11 = c / (1 - gamma + gamma e), so c >= 0 iff "
        "2 Eq. 4.11 <= V_MAX",
        residual=str(residual),
    )


@check("beyond-sec-4.1.5")
def policy_loss_witness_attains(profile: Profile) -> Evidence:
    rows, worst, ok = [], 0.0, True
    for g, et, er in LOSS_CASES:
        for slack in (0.0, 1e-7):
            w = witnesses.optimal_policy_loss_sharp(g, et, er, slack=slack)
            m, mh, c = w.mdp, w.mdp_hat, float(w.mdp.R[0, 1])
            q_hat = tabular.evaluate_q(mh, [1, 0, 0])
            b_optimal = bool(q_hat[0, 0] <= q_hat[0, 1] + 1e-12 * (1 + abs(q_hat[0, 1])))
            v_star = tabular.policy_iteration(m).v
            loss = float(v_star[0] - tabular.evaluate(m, [1, 0, 0])[0])
            closed = bounds.optimal_policy_loss_sharp(g, et, er)
            ok &= b_optimal and premises.transition_error(m, mh) <= et + 1e-15
            ok &= premises.reward_error(m, mh) <= er + 1e-15
            ok &= bool(m.R.min() >= 0 and mh.R.min() >= 0 and max(m.R.max(), mh.R.max()) <= 1)
            if slack == 0.0:
                worst = max(worst, _rel(loss, closed))
            else:
                strict = tabular.policy_iteration(mh).policy[0] == 1
                ok &= bool(strict) and loss <= closed * (1 + _ROUND)
            rows.append({"gamma": g, "eps_t": et, "eps_r": er, "slack": slack, "c": c,
                         "loss": loss, "closed_form": closed, "two_tight": 2 * bounds.tight(
                             g, et, er), "v_max": 1 / (1 - g), "ratio_two_tight": loss / (
                             2 * bounds.tight(g, et, er))})
    return Evidence(
        kind="witness",
        passed=bool(ok) and worst <= _ATTAIN,
        summary=f"witness loss = min(2 Eq. 4.11, V_MAX) to rel. {worst:.1e} in {len(LOSS_CASES)} "
        "settings (b optimal in M_hat; with slack 1e-7 strictly, by policy iteration); ratio to "
        "2 Eq. 4.11 = 1 in the first 3",
        instances=len(rows),
        worst_ratio=1.0 - worst,
        witness=rows[0],
        details={"cases": rows},
    )


@check("beyond-sec-4.1.5")
def policy_loss_search_respects_bound(profile: Profile) -> Evidence:
    rows, ratios = [], []
    for k, (g, et, er) in enumerate(LOSS_CASES[:3]):
        r = adv.policy_loss_search(g, et, er, 2, 2, restarts=max(1, profile.restarts // 2),
                                   iters=_ITERS // 2, seed=_seed(profile, "beyond-sec-4.1.5", k))
        ratios.append(r.ratios["two_tight"])
        rows.append({"gamma": g, "eps_t": et, "eps_r": er, "loss": r.gap,
                     "two_tight": r.bounds["two_tight"], "ratio": r.ratios["two_tight"]})
    return Evidence(
        kind="adversarial",
        passed=max(ratios) <= 1.0 + _ROUND,
        summary="local search (2 states, 2 actions): best loss / (2 Eq. 4.11) = "
        + ", ".join(f"{q:.3f}" for q in ratios)
        + " (a search result; the 3-state witness attains 1)",
        instances=len(rows),
        worst_ratio=max(ratios),
        details={"cases": rows},
    )
