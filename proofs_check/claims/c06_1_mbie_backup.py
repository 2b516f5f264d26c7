"""Sec. 6.1.3: MBIE's optimistic transition (Eq. 6.1), its backup (Eq. 6.2, an erratum: its
indices do not match Eq. 6.1's) and how far it raises the target.

The printed Eq. 6.1 is evaluated directly as the linear program it is (``printed_eq_6_1``,
HiGHS), and Eq. 6.2 with the printed indices (``printed_eq_6_2``), against
``tabular.optimistic`` and ``tabular.backups.mbie_backup``.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

from tabular import MDP
from tabular.backups import empirical_backup, mbie_backup
from tabular.optimistic import optimistic_expectation, optimistic_transition

from ..ledger import Evidence, Profile, Status, check, claim
from ._backup_rows import _rows
from ._definitions import erratum_agreement

claim(
    "eq-6.1",
    "Sec. 6.1.3, Eq. 6.1 and footnote 2",
    "With an absorbing state of value V_MAX >= max V appended, the maximiser of sum T_hat V over "
    "the L1 ball ||T_hat - T_tilde||_1 <= eps_T moves exactly eps_T/2 of probability from the "
    "lowest-value successors (draining them in increasing order of value) to the V_MAX state; "
    "its value equals the linear program's optimum. Without the V_MAX state the printed "
    "maximum over distributions on the successors is attained by moving the mass to the best "
    "successor. tabular.optimistic.optimistic_transition / optimistic_expectation compute the "
    "printed argmax and maximum (code = printed formula; the printed |.|_1 is the L1 norm, and "
    "V_hat_i is read as the value the backup multiplies, see eq-6.2).",
    Status.HOLDS,
)
claim(
    "eq-6.2",
    "Sec. 6.1.3, Eq. 6.2 (and the identical second line of Eq. D.1)",
    "MBIE's backup at step i: Q_hat_i(s, a) = R_hat(s, a) + gamma sum_s' T_hat_i(s, a, s') "
    "V_hat_{i-1}(s'), with T_hat_i Eq. 6.1's maximiser against V_hat_{i-1}, the values it "
    "multiplies; because T_hat sums to 1 this equals sum_s' T_hat (R_hat + gamma V_hat_{i-1}) "
    "(the printed second line). Implemented by tabular.backups.mbie_backup (r + eps_r + gamma "
    "times the optimistic expectation of the values passed). The printed indices disagree (see "
    "the erratum); the code implements the corrected form.",
    Status.TEXT_ERROR,
    erratum="Sec. 6.1.3, Eq. 6.1-6.2: Eq. 6.2's left side is Q_hat_t while its right side uses "
    "V_hat_{i-1} ('at the i-th step'), and the T_hat it uses is Eq. 6.1's maximiser against "
    "V_hat_i, not against the V_hat_{i-1} it multiplies. Read literally (T_hat chosen for "
    "V_hat_i, applied to V_hat_{i-1}) the backup falls below MBIE's whenever the two iterates "
    "order the successors differently (a seeded pair of successive iterates is recorded), and "
    "V_hat_i, the maximum of Q_hat_i, is not available when Q_hat_i is computed. Corrected: "
    "Q_hat_i(s, a) <- R_hat(s, a) + gamma max_{||T_hat - T_tilde(s, a)||_1 <= eps_T} sum_s' "
    "T_hat(s') V_hat_{i-1}(s'). Appendix D.1 repeats the backup with one index, t, consistently "
    "(its first line drops the hat of V_hat_{t-1}).",
)
claim(
    "sec-6.1.3",
    "Sec. 6.1.3 (after Eq. 6.2)",
    "With successor values in [0, V_MAX], replacing T_tilde by MBIE's T_hat raises the target "
    "by gamma sum_i take_i (V_MAX - V_i) <= gamma V_MAX eps_T/2, with equality exactly when the "
    "empirical successors of value 0 carry at least eps_T/2 of the mass; and the MBIE target is "
    "at most R_hat + gamma V_MAX.",
    Status.TEXT_ERROR,
    erratum="Sec. 6.1.3: the maximal increase gamma V_MAX eps_T/2 is said to occur 'in the case "
    "where an observed successor to s has value exactly 0'. One such successor is not enough: "
    "its empirical probability must be at least eps_T/2 (e.g. T_tilde = (0.1, 0.9), "
    "V = (0, 5), V_MAX = 10, eps_T = 1 gives an increase of 3 gamma, not 5 gamma). Corrected: "
    "the increase is at most gamma V_MAX eps_T/2, attained iff the successors of value 0 have "
    "total empirical probability >= eps_T/2.",
)


def printed_eq_6_1_argmax(p: np.ndarray, v: np.ndarray, eps: float) -> np.ndarray:
    r"""Eq. 6.1 as printed: ``\hat T(s, a) = \arg\max_{|\hat T(s, a) - \tilde T(s, a)|_1
    \le \epsilon_T(s, a)} \sum_{s'} \hat T(s, a, s') \hat V_i(s')`` over distributions
    ``\hat T``, solved as the linear program it is (HiGHS; variables ``q`` and
    ``u >= |q - p|``)."""
    S = len(p)
    eye = np.eye(S)
    A_ub = np.block([[eye, -eye], [-eye, -eye], [np.zeros((1, S)), np.ones((1, S))]])
    b_ub = np.concatenate([p, -p, [eps]])
    A_eq = np.concatenate([np.ones(S), np.zeros(S)])[None]
    res = linprog(np.concatenate([-v, np.zeros(S)]), A_ub=A_ub, b_ub=b_ub, A_eq=A_eq,
                  b_eq=[1.0], bounds=(0, None), method="highs")
    if res.status != 0:
        raise RuntimeError(f"HiGHS failed: {res.message}")
    return np.asarray(res.x[:S])


def printed_eq_6_1(p: np.ndarray, v: np.ndarray, eps: float) -> float:
    """The printed maximum of Eq. 6.1, ``sum_s' T_hat(s') V(s')`` at the printed argmax."""
    return float(printed_eq_6_1_argmax(p, v, eps) @ v)


#: The former name of :func:`printed_eq_6_1`.
_lp_value = printed_eq_6_1


@check("eq-6.1")
def optimistic_transition_vs_lp(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-6.1", "rows"))
    v_max = 10.0
    worst_lp = worst_mass = 0.0
    order_ok = True
    n = profile.instances
    for k, (p, v, eps, _, _) in enumerate(_rows(rng, n, v_max)):
        q = optimistic_transition(p, v, eps, v_max=v_max)
        q_lp = optimistic_transition(p, v, eps, v_max=v_max, method="highs")
        lp = printed_eq_6_1(np.append(p, 0.0), np.append(v, v_max), eps)  # footnote 2's state
        val = float(q @ np.append(v, v_max))
        worst_lp = max(worst_lp, abs(val - lp), abs(float(q_lp @ np.append(v, v_max)) - lp))
        if k % 4 == 0:  # the printed maximum over the successors alone (no V_MAX state)
            plain = printed_eq_6_1(p, v, eps)
            q0 = optimistic_transition(p, v, eps)
            worst_lp = max(worst_lp, abs(float(q0 @ v) - plain),
                           abs(float(optimistic_expectation(p, v, eps)) - plain))
            order_ok &= bool(np.abs(q0 - p).sum() <= eps + 1e-12 and abs(q0.sum() - 1) < 1e-12)
        taken = p - q[:-1]
        worst_mass = max(worst_mass, abs(q[-1] - eps / 2), abs(taken.sum() - eps / 2),
                         float(-taken.min()))
        # lowest first: a state gives mass only if every strictly lower-valued one is drained
        for i in np.flatnonzero(taken > 1e-12):
            lower = v < v[i]
            order_ok &= bool(np.all(q[:-1][lower] <= 1e-12))
    return Evidence(
        kind="property",
        passed=worst_lp <= 1e-6 and worst_mass <= 1e-12 and order_ok,
        summary=f"code = printed formula: the sort maximiser's value = the printed Eq. 6.1 solved "
        f"as an LP by HiGHS, with footnote 2's V_MAX state and without it (within "
        f"{worst_lp:.1e}; without it on every fourth row); mass on the V_MAX state = eps_T/2 "
        f"(error {worst_mass:.1e}), taken from the lowest values first",
        instances=n,
    )


@check("eq-6.2")
def backup_lines_equal(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("eq-6.2", "rows"))
    worst = 0.0
    for p, v, eps, gamma, r in _rows(rng, profile.instances):
        q = optimistic_transition(p, v, eps, v_max=10.0)
        ve = np.append(v, 10.0)
        line1 = r + gamma * q @ ve
        line2 = q @ (r + gamma * ve)
        lib = float(mbie_backup(r, p, v, gamma, eps, v_max=10.0))
        worst = max(worst, abs(line1 - line2), abs(line1 - lib))
    return Evidence(
        kind="property",
        passed=worst <= 1e-12,
        summary=f"|line 1 - line 2| and |line 1 - mbie_backup| <= {worst:.1e}",
        instances=profile.instances,
    )


def printed_eq_6_2(r_hat: float, p: np.ndarray, eps: float, gamma: float, v_i: np.ndarray,
                   v_im1: np.ndarray) -> tuple[float, float]:
    r"""Eq. 6.2 as printed, with Eq. 6.1's ``\hat T`` (maximiser against ``\hat V_i``):
    ``\hat Q_t(s, a) \leftarrow \hat R(s, a) + \gamma \sum_{s'} \hat T(s, a, s')
    \hat V_{i-1}(s') = \sum_{s'} \hat T(s, a, s') (\hat R(s, a) + \gamma \hat V_{i-1}(s'))``.
    Returns both lines."""
    t_hat = printed_eq_6_1_argmax(p, v_i, eps)
    first = r_hat + gamma * sum(t_hat[j] * v_im1[j] for j in range(len(p)))
    second = sum(t_hat[j] * (r_hat + gamma * v_im1[j]) for j in range(len(p)))
    return float(first), float(second)


def corrected_eq_6_2(r_hat: float, p: np.ndarray, eps: float, gamma: float,
                     v_im1: np.ndarray) -> float:
    r"""Eq. 6.2 corrected: ``\hat R(s, a) + \gamma \max_{\|\hat T - \tilde T\|_1 \le
    \epsilon_T} \sum_{s'} \hat T(s') \hat V_{i-1}(s')``, ``\hat T`` chosen against the
    values it multiplies."""
    return r_hat + gamma * printed_eq_6_1(p, v_im1, eps)


@check("eq-6.2")
def mbie_backup_is_corrected_eq_6_2(profile: Profile) -> Evidence:
    """Successive iterates V_hat_{i-1}, V_hat_i of MBIE's value iteration on random empirical
    models: the code's backup of V_hat_{i-1} against the printed Eq. 6.2 (T_hat chosen for
    V_hat_i) and the corrected one (T_hat chosen for V_hat_{i-1})."""
    rng = np.random.default_rng(profile.rng_seed("eq-6.2", "iterates"))
    printed, corrected, code, inputs = [], [], [], []
    line_gap = 0.0
    for _ in range(min(20, max(5, profile.instances // 40))):
        S, A = int(rng.integers(2, 5)), int(rng.integers(1, 3))
        m = MDP(rng.dirichlet(np.full(S, 0.5), (S, A)), rng.uniform(0, 1, (S, A)),
                float(rng.choice([0.5, 0.9])))
        eps_t, eps_r = float(rng.uniform(0.1, 1.5)), float(rng.uniform(0, 0.1))
        v_prev = rng.uniform(0, 1 / (1 - m.gamma), S)  # V_hat_0
        for _i in range(3):
            q = np.array([[float(mbie_backup(m.R[s, a], m.P[s, a], v_prev, m.gamma, eps_t, eps_r))
                           for a in range(A)] for s in range(S)])
            v_next = q.max(axis=1)  # V_hat_i
            for s in range(S):
                for a in range(A):
                    r_hat = m.R[s, a] + eps_r
                    first, second = printed_eq_6_2(r_hat, m.P[s, a], eps_t, m.gamma, v_next, v_prev)
                    line_gap = max(line_gap, abs(first - second))
                    printed.append(first)
                    corrected.append(corrected_eq_6_2(r_hat, m.P[s, a], eps_t, m.gamma, v_prev))
                    code.append(q[s, a])
                    inputs.append({"R_hat": r_hat, "T_tilde": m.P[s, a], "eps_t": eps_t,
                                   "gamma": m.gamma, "V_hat_i": v_next, "V_hat_i-1": v_prev})
            v_prev = v_next
    ev = erratum_agreement("Eq. 6.2", printed=printed, corrected=corrected, code=code,
                           inputs=inputs, atol=1e-8, rtol=1e-8, min_gap=1e-7,
                           details={"printed_lines_gap": line_gap})
    below = sum(p_ < c - 1e-7 for p_, c in zip(printed, corrected, strict=True))
    return Evidence(**{**ev.to_dict(), "passed": ev.passed and line_gap <= 1e-9,
                       "summary": ev.summary + f" (below it on {below}: T_hat is chosen for "
                       f"another vector); the two printed lines agree within {line_gap:.1e}"})


@check("sec-6.1.3")
def mbie_increase_bound(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("sec-6.1.3", "rows"))
    v_max, worst, cap_ok = 10.0, 0.0, True
    attained = 0
    for p, v, eps, gamma, r in _rows(rng, profile.instances, v_max):
        if gamma == 0 or eps == 0:
            continue
        inc = float(mbie_backup(r, p, v, gamma, eps, v_max=v_max) - empirical_backup(r, p, v,
                                                                                        gamma))
        worst = max(worst, inc / (gamma * v_max * eps / 2))
        cap_ok &= float(mbie_backup(r, p, v, gamma, eps, v_max=v_max)) <= r + gamma * v_max + 1e-9
        # equality iff value-0 successors carry >= eps/2
        v0 = v.copy()
        v0[0] = 0.0
        inc0 = float(mbie_backup(r, p, v0, gamma, eps, v_max=v_max)
                     - empirical_backup(r, p, v0, gamma))
        full = p[v0 == 0].sum() >= eps / 2 - 1e-12
        attained += full == (abs(inc0 - gamma * v_max * eps / 2) <= 1e-9 * v_max)
    # the thesis's condition, one successor of value 0, is not sufficient
    gamma = 0.9
    ce = float(mbie_backup(0.0, [0.1, 0.9], [0.0, 5.0], gamma, 1.0, v_max=10.0)
               - empirical_backup(0.0, [0.1, 0.9], [0.0, 5.0], gamma))
    n = profile.instances
    return Evidence(
        kind="property",
        passed=worst <= 1 + 1e-9 and cap_ok and abs(ce - 3 * gamma) < 1e-12,
        summary=f"increase / (gamma V_MAX eps_T/2) <= {worst:.4f}; target <= R + gamma V_MAX; "
        f"equality iff value-0 successors carry >= eps_T/2 in {attained} cases checked; "
        f"counterexample T = (0.1, 0.9), V = (0, 5): increase {ce:.2f} = 3 gamma < 5 gamma",
        instances=n,
        worst_ratio=worst,
        counterexample={"p": [0.1, 0.9], "v": [0.0, 5.0], "v_max": 10.0, "eps_t": 1.0,
                        "gamma": gamma, "increase": ce, "claimed_max": gamma * 5.0},
    )


claim(
    "sec-6.1.3-vmax",
    "Sec. 6.1.3 ('naturally bounds learning targets below V_MAX')",
    "MBIE's reweighting keeps its targets, and so its fixed point, at most V_MAX "
    "= r_max / (1 - gamma) exactly when the optimistic reward R_hat = R_tilde + eps_R is at "
    "most r_max; with R_hat = R_tilde + eps_R above r_max the fixed point exceeds V_MAX.",
    Status.FALSE,
    erratum="Sec. 6.1.3 says MBIE's reweighting 'naturally bounds learning targets below "
    "V_MAX'. The reweighting moves mass onto successors of value <= V_MAX, but the reward bonus "
    "eps_R is added on top: with R_hat = R_tilde + eps_R (Eq. 6.2) the fixed point is "
    "(r + eps_R)/(1 - gamma) for a one-state model with reward r, e.g. r = 1, eps_R = 0.1, "
    "gamma = 0.9 gives V = 11 > V_MAX = 10. Corrected statement: MBIE's targets stay at most "
    "V_MAX whenever max(R_tilde + eps_R) <= r_max (for example with the reward bonus clipped, "
    "R_hat = min(R_tilde + eps_R, r_max)), and that condition is also necessary for the "
    "fixed point (a state whose optimistic reward exceeds r_max and that can stay put "
    "exceeds V_MAX).",
)


@check("sec-6.1.3-vmax")
def mbie_bounded_iff_reward_bounded(profile: Profile) -> Evidence:
    from tabular.backups import optimistic_value_iteration

    # the counterexample of the erratum, through the package's public solver
    one = optimistic_value_iteration((np.ones((1, 1, 1)), [[1.0]], np.ones((1, 1), bool)), 0.9,
                                     method="mbie", eps_t=0.5, eps_r=0.1, v_max=10.0)  # fmt: skip
    v_one = float(np.max(one.v))
    rng = np.random.default_rng(profile.rng_seed("sec-6.1.3-vmax"))
    worst_in, worst_out, n = 0.0, np.inf, min(profile.instances, 200)
    for _ in range(n):
        S, A = int(rng.integers(2, 6)), int(rng.integers(1, 4))
        gamma = float(rng.uniform(0.5, 0.95))
        P = rng.dirichlet(np.ones(S), (S, A))
        r_max, eps_t = 1.0, float(rng.uniform(0, 1))
        eps_r = float(rng.uniform(0, 0.3))
        v_max = r_max / (1 - gamma)
        known = np.ones((S, A), bool)
        R_in = rng.uniform(0, r_max - eps_r, (S, A))  # R_tilde + eps_R <= r_max
        res = optimistic_value_iteration((P, R_in, known), gamma, method="mbie", eps_t=eps_t,
                                         eps_r=eps_r, v_max=v_max)  # fmt: skip
        worst_in = max(worst_in, float(np.max(res.v)) / v_max)
        R_out = R_in.copy()  # one pair whose optimistic reward exceeds r_max, and P stays
        R_out[0, 0] = r_max - eps_r / 2
        P_out = P.copy()
        P_out[0, 0] = np.eye(S)[0]
        res = optimistic_value_iteration((P_out, R_out + eps_r / 2 + eps_r, known), gamma,
                                         method="mbie", eps_t=eps_t, eps_r=0.0,
                                         v_max=v_max)  # fmt: skip
        worst_out = min(worst_out, float(res.v[0]) / v_max)
    passed = v_one > 10.0 and abs(v_one - 11.0) < 1e-6 and worst_in <= 1 + 1e-9 and (
        worst_out > 1.0
    )
    return Evidence(
        kind="property",
        passed=bool(passed),
        summary=f"one state, r = 1, eps_R = 0.1, gamma = 0.9: V = {v_one:.6g} > V_MAX = 10; "
        f"{n} random models with R_tilde + eps_R <= r_max: max V / V_MAX = {worst_in:.6g}; "
        f"with one self-looping pair of optimistic reward above r_max: min V(s0) / V_MAX = "
        f"{worst_out:.6g} (> 1)",
        instances=n,
        worst_ratio=worst_in,
        counterexample={"P": [[[1.0]]], "R": [[1.0]], "gamma": 0.9, "eps_t": 0.5,
                        "eps_r": 0.1, "v_max": 10.0, "V": v_one},
    )  # fmt: skip
