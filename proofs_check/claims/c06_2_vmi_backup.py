"""Sec. 6.2.1-6.2.2: V_MAX interpolation's transition and backup (Eq. 6.3), its target
(Eq. 6.4) and its correspondence with BBE's bonus (Eq. 6.5).
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from tabular.backups import empirical_backup, mbie_backup, vmi_backup, vmi_target

from ..ledger import Evidence, Profile, Status, check, claim
from ._backup_rows import _rows

claim(
    "sec-6.2.1",
    "Sec. 6.2.1 (VMI's transition)",
    "VMI's transition, (1 - eps_T/2) T_tilde on the successors plus eps_T/2 on s_max, lies at "
    "L1 distance exactly eps_T from T_tilde extended by 0 on s_max (so inside MBIE's ball), and "
    "for values V <= V_MAX the VMI backup lies between the empirical backup and MBIE's backup "
    "with a V_MAX state: optimistic for the empirical MDP, never above MBIE.",
    Status.HOLDS,
)
claim(
    "eq-6.3",
    "Sec. 6.2.1, Eq. 6.3",
    "The two lines of Eq. 6.3 are equal: R + gamma(e V_MAX + (1-e) sum T V) = "
    "R + gamma sum T (e V_MAX + (1-e) V) with e = eps_T/2, because T sums to 1.",
    Status.HOLDS,
)
claim(
    "eq-6.4",
    "Sec. 6.2.2, Eq. 6.4",
    "The two lines of Eq. 6.4 are equal: R + gamma(lam B V_MAX + (1 - lam B) V') = "
    "R + gamma lam B (V_MAX - V') + gamma V'.",
    Status.HOLDS,
)
claim(
    "eq-6.5",
    "Sec. 6.2.2, Eq. 6.5",
    "With lam = kappa/(gamma V_MAX) (and kappa B <= gamma V_MAX so that the VMI weight lam B is "
    "in [0, 1]), the VMI target minus the BBE target R + kappa B + gamma V' is exactly "
    "-gamma lam B V' = -kappa B V'/V_MAX: they coincide iff V' = 0 (or B = 0) and differ by a "
    "fraction V'/V_MAX of the bonus otherwise ('identical when V(s') is small' is first order).",
    Status.HOLDS,
)


@check("sec-6.2.1")
def vmi_transition_in_ball(profile: Profile) -> Evidence:
    rng = np.random.default_rng(profile.rng_seed("sec-6.2.1", "rows"))
    worst_l1 = 0.0
    order_ok = True
    for p, v, eps, gamma, r in _rows(rng, profile.instances):
        t_vmi = np.append((1 - eps / 2) * p, eps / 2)
        worst_l1 = max(worst_l1, abs(np.abs(t_vmi - np.append(p, 0.0)).sum() - eps))
        vmi = float(vmi_backup(r, p, v, gamma, eps / 2, 10.0))
        emp = float(empirical_backup(r, p, v, gamma))
        mb = float(mbie_backup(r, p, v, gamma, eps, v_max=10.0))
        order_ok &= emp - 1e-12 <= vmi <= mb + 1e-12
        order_ok &= abs(vmi - (r + gamma * t_vmi @ np.append(v, 10.0))) <= 1e-12
    return Evidence(
        kind="property",
        passed=worst_l1 <= 1e-12 and order_ok,
        summary=f"| ||T_vmi - T_tilde||_1 - eps_T | <= {worst_l1:.1e}; empirical <= VMI <= MBIE "
        "on every row",
        instances=profile.instances,
    )


@check("eq-6.3")
def eq_6_3_lines_symbolic(profile: Profile) -> Evidence:
    t1, t2, v1, v2, v3, R, g, e, vm = sp.symbols("t1 t2 v1 v2 v3 R gamma e V_MAX")
    T = [t1, t2, 1 - t1 - t2]
    V = [v1, v2, v3]
    line1 = R + g * (e * vm + (1 - e) * sum(t * x for t, x in zip(T, V, strict=True)))
    line2 = R + g * sum(t * (e * vm + (1 - e) * x) for t, x in zip(T, V, strict=True))
    residual = sp.expand(line1 - line2)
    return Evidence(kind="symbolic", passed=residual == 0,
                    summary="line 1 - line 2 of Eq. 6.3 expands to 0 (three successors)",
                    residual=str(residual))


@check("eq-6.4")
def eq_6_4_lines_symbolic(profile: Profile) -> Evidence:
    R, g, lam, B, vm, v = sp.symbols("R gamma lambda B V_MAX V")
    residual = sp.expand(R + g * (lam * B * vm + (1 - lam * B) * v)
                         - (R + g * lam * B * (vm - v) + g * v))
    return Evidence(kind="symbolic", passed=residual == 0,
                    summary="line 1 - line 2 of Eq. 6.4 expands to 0", residual=str(residual))


@check("eq-6.5")
def eq_6_5_correspondence(profile: Profile) -> Evidence:
    R, g, k, B, vm, v = sp.symbols("R gamma kappa B V_MAX V", positive=True)
    lam = k / (g * vm)
    vmi = R + g * (lam * B * vm + (1 - lam * B) * v)
    bbe = R + k * B + g * v
    residual = sp.simplify(vmi - bbe + g * lam * B * v)
    at_zero = sp.simplify((vmi - bbe).subs(v, 0))
    rng = np.random.default_rng(profile.rng_seed("eq-6.5", "num"))
    n = profile.instances
    gm, vmax = rng.uniform(0.1, 0.99, n), rng.uniform(1, 100, n)
    b = rng.uniform(0, 1, n)
    kap = rng.uniform(0, 1, n) * gm * vmax  # kappa B <= gamma V_MAX: weight in [0, 1]
    vn, r = rng.uniform(0, 1, n) * vmax, rng.uniform(0, 1, n)
    lam_n = kap / (gm * vmax)
    diff = vmi_target(r, vn, lam_n * b, vmax, gm) - (r + kap * b + gm * vn)
    err = float(np.max(np.abs(diff + gm * lam_n * b * vn)))
    zero = float(np.max(np.abs(vmi_target(r, 0.0, lam_n * b, vmax, gm) - (r + kap * b))))
    return Evidence(
        kind="symbolic",
        passed=residual == 0 and at_zero == 0 and err <= 1e-9 and zero <= 1e-12,
        summary="VMI - BBE + gamma lam B V' simplifies to 0 and VMI - BBE = 0 at V' = 0; "
        f"numerically (vmi_target) the difference is -gamma lam B V' within {err:.1e}",
        instances=n,
        residual=str(residual),
    )


claim(
    "sec-6.2.1-optimistic",
    "Sec. 6.2.1 ('guaranteed to be optimistic compared to' the empirical MDP)",
    "VMI's fixed point is at least the empirical MDP's, state by state and for every weight "
    "w in [0, 1], exactly when the empirical MDP's values are at most V_MAX (guaranteed when "
    "R_tilde <= r_max = (1 - gamma) V_MAX); with empirical values above V_MAX it can be lower.",
    Status.TEXT_ERROR,
    erratum="Sec. 6.2.1 calls VMI's transition 'guaranteed to be optimistic compared to' the "
    "empirical MDP without a condition. Each VMI backup adds gamma w (V_MAX - V(s')) to the "
    "empirical one, which is >= 0 only where V(s') <= V_MAX. Corrected statement: VMI is "
    "optimistic with respect to the empirical MDP whenever the empirical values lie in "
    "[0, V_MAX], for instance when every empirical reward is at most r_max = (1 - gamma) V_MAX; "
    "a one-state model with reward 2, gamma = 0.9, V_MAX = 10 and w = 0.5 has empirical value "
    "20 but VMI value 130/11 = 11.82.",
)


@check("sec-6.2.1-optimistic")
def vmi_optimistic_iff_values_below_vmax(profile: Profile) -> Evidence:
    from tabular.backups import optimistic_value_iteration

    def fixed(P, R, gamma, method, **kw):
        known = np.ones(R.shape, bool)
        return optimistic_value_iteration((P, R, known), gamma, method=method, **kw).v

    one_p, one_r = np.ones((1, 1, 1)), np.array([[2.0]])
    v_emp = float(fixed(one_p, one_r, 0.9, "empirical")[0])
    v_vmi = float(fixed(one_p, one_r, 0.9, "vmi", weight=0.5, v_max=10.0)[0])
    rng = np.random.default_rng(profile.rng_seed("sec-6.2.1-optimistic"))
    n, worst = min(profile.instances, 200), np.inf
    for _ in range(n):
        S, A = int(rng.integers(2, 6)), int(rng.integers(1, 4))
        gamma, r_max = float(rng.uniform(0.5, 0.95)), 1.0
        P = rng.dirichlet(np.ones(S), (S, A))
        R = rng.uniform(0, r_max, (S, A))
        w = rng.uniform(0, 1, (S, A))
        diff = fixed(P, R, gamma, "vmi", weight=w, v_max=r_max / (1 - gamma)) - fixed(
            P, R, gamma, "empirical")
        worst = min(worst, float(np.min(diff)))
    passed = worst >= -1e-8 and abs(v_emp - 20.0) < 1e-6 and abs(v_vmi - 130 / 11) < 1e-6
    return Evidence(
        kind="property",
        passed=bool(passed),
        summary=f"{n} random models with R <= r_max and weights in [0, 1]: min over states of "
        f"V_VMI - V_empirical = {worst:.3g} (>= 0); one state with R = 2 > r_max = 1: empirical "
        f"{v_emp:.6g}, VMI (w = 0.5) {v_vmi:.6g}",
        instances=n,
        counterexample={"R": 2.0, "gamma": 0.9, "v_max": 10.0, "weight": 0.5,
                        "v_empirical": v_emp, "v_vmi": v_vmi},
    )  # fmt: skip
