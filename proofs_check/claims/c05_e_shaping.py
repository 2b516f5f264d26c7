"""Sec. 5.2.3 and appendix C: value shaping (Eq. 5.11, repeated in C.4.8), adaptive filtering
(C.2) and potential-based reward shaping (C.4.9).

Split from :mod:`.c05_doie` (Sec. 5.1-5.1.1). The speed-limited goal tasks are built exactly in
:mod:`._value_shaping`.
"""

from __future__ import annotations

import numpy as np

import tabular
from tabular import knownness as kn

from ..ledger import Evidence, Profile, Status, check, claim
from . import _value_shaping as vs

# --------------------------------------------------------------------------------------------
# Sec. 5.2.3, Eq. 5.11: value shaping on a speed-limited task
# --------------------------------------------------------------------------------------------

claim(
    "eq-5.11",
    "Sec. 5.2.3, Eq. 5.11 (value shaping on MountainCar; repeated in appendix C.4.8)",
    "On a speed-limited task (every step changes the position by at most v_max, the only reward "
    "is r_g, collected on the transition that enters the terminal goal region s >= s_g), the "
    "goal is at least k(s) = ceil(|s_g - s| / v_max) steps away, so Q*(s, a) <= r_g "
    "gamma^(k(s) - 1) <= r_g gamma^(|s_g - s|/v_max - 1), the first attained wherever full speed "
    "reaches the goal in k(s) steps. Eq. 5.11's r_g gamma^(|s_g - s|/v_max) is smaller than "
    "that at every s != s_g, so it is not an upper bound on Q* under this convention; it is one "
    "when the goal reward is counted one step after arrival (discounted by gamma^k(s)). "
    "Appendix C.4.8's anti-shaping r_g gamma^(-|s_g - s|/v_max) >= r_g >= Q* is an upper bound "
    "under either convention.",
    Status.FALSE,
    erratum="Sec. 5.2.3, Eq. 5.11: Q_MAX(s, a) = r_g gamma^(|s_g - s|/v_max) is called an upper "
    "bound on Q*, but with r_g collected on the transition that reaches the terminal goal (the "
    "convention of Sec. 5.1, 'Q_MAX = r_goal' when the episode ends with the reward) a state one "
    "full-speed step away has Q* = r_g > r_g gamma, and on a full-speed chain Eq. 5.11 is below "
    "Q* at every non-goal state (also on MountainCar's own dynamics). Corrected: Q*(s, a) <= "
    "r_g gamma^(ceil(|s_g - s|/v_max) - 1) (tight), or the smooth r_g gamma^(|s_g - s|/v_max - "
    "1) (tight at multiples of v_max). The printed form holds only if the goal reward is "
    "received one step after arrival (it bounds gamma Q* under the arrival convention). "
    "(Sec. 5.2 also places the shaping functions in 'Appendix D'; they are in appendix C.4.8, "
    "appendix D being chapter 6's.)",
)


def _ratio_stats(q: np.ndarray, bound: np.ndarray, scale: float) -> tuple[float, float]:
    """Largest ``Q* - bound`` (relative to ``scale``) and largest ``Q* / bound`` over the
    entries whose bound is at least ``1e-3 scale`` (below that the solve's certified error,
    ``1e-11``, would dominate a ratio; the excess covers every entry)."""
    big = bound >= 1e-3 * scale
    return float(np.max(q - bound)) / scale, float(np.max(np.where(big, q / bound, 0.0)))


#: Q* is certified within this of the exact value (relative to r_g), solve tolerance included.
_Q_TOL = 1e-9


@check("eq-5.11")
def printed_bound_below_q_star_on_full_speed_chains(profile: Profile) -> Evidence:
    """Full-speed chains: Q* exact; Eq. 5.11 fails at every non-goal state, the corrected
    ceil form is attained at every state and the smooth one at multiples of v_max."""
    rows, fails, states, attain_err, smooth_err = [], 0, 0, 0.0, 0.0
    for m in (1, 2, 3, 5):
        for gamma in (0.5, 0.9, 0.99):
            task = vs.full_speed_chain(4 * m + 2, m, gamma, r_g=1.0)
            q = vs.exact_q(task)
            on = task.distance > 0
            d, v = task.distance[on], q[on].max(axis=1)
            printed = vs.printed_q_max(d, m, 1.0, gamma)
            fails += int(np.sum(v > printed + _Q_TOL))
            states += int(on.sum())
            attain_err = max(attain_err, float(np.max(np.abs(v - vs.tight_q_max(d, m, 1.0,
                                                                                 gamma)))))
            mult = d % m == 0
            smooth_err = max(smooth_err, float(np.max(np.abs(
                v[mult] - vs.smooth_q_max(d[mult], m, 1.0, gamma)))))
            one = int(np.flatnonzero(d == m)[0])
            rows.append({"v_max": m, "gamma": gamma, "Q*_one_step_away": float(v[one]),
                         "eq_5_11_one_step_away": float(printed[one])})
    r = next(x for x in rows if x["v_max"] == 3 and x["gamma"] == 0.9)
    return Evidence(
        kind="witness",
        passed=fails == states and attain_err <= _Q_TOL and smooth_err <= _Q_TOL,
        summary=f"full-speed chains (v_max in 1,2,3,5 cells; gamma in 0.5,0.9,0.99): Q* > Eq. "
        f"5.11 at {fails}/{states} non-goal states; one full step away (v_max = 3, gamma = 0.9) "
        f"Q* = {r['Q*_one_step_away']:.4f} vs Eq. 5.11 {r['eq_5_11_one_step_away']:.4f}; "
        f"r_g gamma^(ceil(d/v_max)-1) attained at every state (max error {attain_err:.1e}), "
        f"the smooth r_g gamma^(d/v_max-1) at multiples of v_max ({smooth_err:.1e})",
        instances=states,
        counterexample={"v_max_cells": 3, "gamma": 0.9, "r_g": 1.0, "distance": 3,
                        "Q_star": r["Q*_one_step_away"], "eq_5_11": r["eq_5_11_one_step_away"]},
        details={"rows": rows},
    )


@check("eq-5.11")
def corrected_bound_holds_on_random_speed_limited_tasks(profile: Profile) -> Evidence:
    """Random stochastic speed-limited tasks with hidden modes: the corrected bounds are never
    exceeded by the exact Q*; Eq. 5.11 is exceeded on most of them."""
    rng = np.random.default_rng(profile.rng_seed("eq-5.11", "random"))
    n = max(20, min(400, profile.instances // 4))
    excess = smooth_excess = anti_excess = 0.0
    worst = 0.0
    printed_fail = 0
    cex = None
    for _ in range(n):
        task = vs.random_speed_limited(rng)
        q = vs.exact_q(task)
        on = task.distance > 0
        d, qs, gm, rg, m = task.distance[on, None], q[on], task.mdp.gamma, task.r_g, task.cells
        e, w = _ratio_stats(qs, vs.tight_q_max(d, m, rg, gm), rg)
        excess, worst = max(excess, e), max(worst, w)
        smooth_excess = max(smooth_excess, _ratio_stats(qs, vs.smooth_q_max(d, m, rg, gm),
                                                        rg)[0])
        anti_excess = max(anti_excess, float(np.max(qs - rg * gm ** (-d / m))) / rg)
        gap = qs - vs.printed_q_max(d, m, rg, gm)
        if np.max(gap) > _Q_TOL * rg:
            printed_fail += 1
            if cex is None:
                s, a = np.unravel_index(int(np.argmax(gap)), gap.shape)
                cex = {"v_max_cells": m, "gamma": gm, "r_g": rg, "distance": int(d[s, 0]),
                       "Q_star": float(qs[s, a]),
                       "eq_5_11": float(vs.printed_q_max(d[s, 0], m, rg, gm))}
    return Evidence(
        kind="property",
        passed=excess <= _Q_TOL and smooth_excess <= _Q_TOL and anti_excess <= _Q_TOL
        and printed_fail > 0,
        summary=f"{n} random stochastic speed-limited tasks: max Q*/(r_g gamma^(ceil(d/v_max)-1))"
        f" = {worst:.6f} (excess {excess:.1e}), smooth bound excess {smooth_excess:.1e}, "
        f"C.4.8 anti-shaping excess {anti_excess:.1e}; Eq. 5.11 exceeded by Q* on "
        f"{printed_fail}/{n}",
        instances=n,
        worst_ratio=worst,
        counterexample=cex,
    )


@check("eq-5.11")
def printed_bound_holds_when_reward_is_delayed(profile: Profile) -> Evidence:
    """The condition under which Eq. 5.11 holds: the goal pays r_g on the step taken from it
    (one step after arrival). Then Q* <= Eq. 5.11, with equality at multiples of v_max."""
    rng = np.random.default_rng(profile.rng_seed("eq-5.11", "delayed"))
    n = max(20, min(400, profile.instances // 4))
    excess, worst = 0.0, 0.0
    for _ in range(n):
        task = vs.random_speed_limited(rng, convention="delayed")
        q = vs.exact_q(task)
        keep = task.distance > 0
        keep[np.flatnonzero(task.distance == 0)[0]] = True  # the goal state itself
        d = task.distance[keep, None]
        e, w = _ratio_stats(q[keep], vs.printed_q_max(d, task.cells, task.r_g, task.mdp.gamma),
                            task.r_g)
        excess, worst = max(excess, e), max(worst, w)
    attain = 0.0
    for m, gamma in ((1, 0.9), (3, 0.9), (4, 0.99)):
        task = vs.full_speed_chain(4 * m + 2, m, gamma, convention="delayed")
        v = vs.exact_q(task).max(axis=1)
        mult = np.flatnonzero(task.distance % m == 0)[:-1]  # the post-goal state is last
        attain = max(attain, float(np.max(np.abs(
            v[mult] - vs.printed_q_max(task.distance[mult], m, 1.0, gamma)))))
    return Evidence(
        kind="property",
        passed=excess <= _Q_TOL and attain <= _Q_TOL,
        summary=f"reward counted one step after arrival: max Q*/Eq. 5.11 = {worst:.6f} over {n} "
        f"random speed-limited tasks (excess {excess:.1e}); attained at multiples of v_max on "
        f"full-speed chains (max error {attain:.1e})",
        instances=n,
        worst_ratio=worst,
    )


@check("eq-5.11")
def mountain_car_one_step_counterexample(profile: Profile) -> Evidence:
    """gymnasium's MountainCar dynamics (``deep.envs``, numpy only; imported here so the
    ledger loads without it): every step moves the position by at most max_speed = v_max, and
    states one push from the goal have Q* = r_g (the reward of a terminating transition, the
    largest any return can be) above Eq. 5.11."""
    from deep.envs import make_env  # numpy and gymnasium only, no torch

    env = make_env("mountaincar").unwrapped
    v_max, s_g, gamma, r_g = float(env.max_speed), float(env.goal_position), 0.99, 1.0
    rng = np.random.default_rng(profile.rng_seed("eq-5.11", "mountaincar"))
    n = max(300, profile.instances * 2)
    pos = np.concatenate([rng.uniform(env.min_position, s_g, n),
                          rng.uniform(s_g - 1.5 * v_max, s_g, n)])
    vel = rng.uniform(-v_max, v_max, 2 * n)
    moved, one_step = 0.0, []
    for x, v in zip(pos, vel, strict=True):
        for a in range(3):
            env.state = np.array([x, v])
            _, _, terminated, _, _ = env.step(a)
            moved = max(moved, abs(float(env.state[0]) - x))
            if terminated:
                one_step.append((float(x), float(v), a))
    # Q*(s, a) = r_g on a terminating transition; Eq. 5.11 gives r_g gamma^(d / v_max) < r_g
    printed = [r_g * gamma ** ((s_g - x) / v_max) for x, _, _ in one_step]
    tight = [float(vs.tight_q_max(np.ceil((s_g - x) / v_max), 1, r_g, gamma))
             for x, _, _ in one_step]
    x0 = s_g - 0.06
    env.state = np.array([x0, v_max])
    _, _, term0, _, _ = env.step(2)
    return Evidence(
        kind="witness",
        passed=moved <= v_max + 1e-12 and len(one_step) > 0 and max(printed) < r_g
        and all(t == r_g for t in tight) and term0,
        summary=f"MountainCar-v0: max |position change| = {moved:.4f} <= v_max = {v_max} over "
        f"{6 * n} steps; {len(one_step)} (state, action) end the episode in one step, so Q* = "
        f"r_g = 1 there, above Eq. 5.11 (between {min(printed):.4f} and {max(printed):.6f} at "
        f"gamma = {gamma}) and equal to the corrected bound; e.g. position {x0:.2f}, velocity "
        f"{v_max}, push right: Eq. 5.11 = {r_g * gamma ** ((s_g - x0) / v_max):.4f}",
        instances=6 * n,
        counterexample={"position": x0, "velocity": v_max, "action": 2, "gamma": gamma,
                        "r_g": r_g, "Q_star": r_g,
                        "eq_5_11": r_g * gamma ** ((s_g - x0) / v_max)},
    )


# --------------------------------------------------------------------------------------------
# Appendix C.2: adaptive filtering
# --------------------------------------------------------------------------------------------

claim(
    "sec-C.2",
    "Appendix C.2 (adaptive filtering); Sec. 5.1.1, Eq. 5.7, Algorithm 2",
    "Recomputing Eq. 5.7's diagonal A_ii = 1/(max_X x_i - min_X x_i + delta) from a history X "
    "that only grows can only widen each range, so A^{t+1} <= A^t entrywise and "
    "||A^{t+1}(x - y)|| <= ||A^t(x - y)|| for all x, y: a set that eps-covers the history under "
    "A^t still eps-covers it under A^{t+1} (and its knownness still upper-bounds the exact one, "
    "Eq. 5.10), so Algorithm 2 runs unchanged with adaptive scaling. The condition needed is "
    "that no feature's range shrinks: a history that forgets its extreme points makes A grow "
    "and a covering can stop covering.",
    Status.TEXT_ERROR,
    erratum="Appendix C.2 cites 'equation 8' and 'Algorithm 1' (the paper's numbering): the "
    "normalisation is Eq. 5.7's weighted metric d(x_1, x_2) = ||A x_1 - A x_2||_2 and the "
    "covering procedure is Algorithm 2 (Sec. 5.1.1; Algorithm 1 is Rainbow-CFN, Sec. 3.1.6); "
    "Sec. 5.1.1 likewise sends the reader to 'Appendix B' for adaptive filtering, which is "
    "appendix C.2 (appendix C.4.5, for OPIQ's 'same normalization procedure described in "
    "Appendix B', too). The argument holds as printed for a history that only grows (ranges only "
    "widen, so A only shrinks); it needs exactly that no range shrinks: with X = {0, 0.5, 1, 10} "
    "and eps = 0.1, Algorithm 2 under A = 1/10 keeps {0, 10}, and once 10 leaves the history "
    "A = 1 and 0.5 lies 0.5 > eps from the set.",
)


def _episodes(rng: np.random.Generator, k: int, n_ep: int) -> list[np.ndarray]:
    """Random-walk episodes in ``k`` features of very different scales (C.2's Acrobot has
    velocities about 50x the positions), some features constant."""
    scale = 10.0 ** rng.uniform(-2, 2, k)
    if k > 1 and rng.random() < 0.3:
        scale[int(rng.integers(0, k))] = 0.0  # a constant feature: A_ii = 1/delta
    start = rng.normal(0, 1, k) * scale
    eps = []
    for _ in range(n_ep):
        steps = rng.normal(0, 1, (int(rng.integers(5, 40)), k)) * scale * rng.uniform(0.05, 0.5)
        eps.append(start + np.cumsum(steps, axis=0))
    return eps


@check("sec-C.2")
def adaptive_rescaling_keeps_coverings(profile: Profile) -> Evidence:
    """Growing histories, episode by episode, through :class:`tabular.knownness.CoveringSet`
    (scale="adaptive", rescaled after each episode as in C.2, or before each batch)."""
    rng = np.random.default_rng(profile.rng_seed("sec-C.2", "growing"))
    n = max(10, min(300, profile.instances // 8))
    updates = uncovered = a_grew = bound_fail = 0
    dist_ratio = 0.0
    scaled_range = []
    for inst in range(n):
        k = int(rng.integers(1, 5))
        episodes = _episodes(rng, k, int(rng.integers(3, 9)))
        eps_r, d0 = float(rng.choice([0.02, 0.1, 0.3])), float(rng.choice([0.05, 0.5]))
        cs = kn.CoveringSet(k, eps_r, d0, scale="adaptive", rescale_every_batch=bool(inst % 2))
        history = np.empty((0, k))
        for ep in episodes:
            A_old = cs.A.copy()
            cs.observe(ep)
            covered_old = kn.is_covering(cs.points, history, eps_r, np.diag(A_old)) \
                if len(history) else True
            history = np.concatenate([history, ep])
            cs.rescale()
            A_new = cs.A
            updates += 1
            a_grew += int(np.any(A_new > A_old + 1e-15 * A_old) and len(history) > len(ep))
            # the argument: distances shrink, so the old covering still covers under A^{t+1}
            pair = history[rng.integers(0, len(history), (64, 2))]
            d_old = np.linalg.norm((pair[:, 0] - pair[:, 1]) * A_old, axis=1)
            d_new = np.linalg.norm((pair[:, 0] - pair[:, 1]) * A_new, axis=1)
            if len(history) > len(ep):
                dist_ratio = max(dist_ratio, float(np.max(d_new / np.maximum(d_old, 1e-300))))
            uncovered += int(not covered_old or not kn.is_covering(cs.points, history, eps_r,
                                                                   np.diag(A_new)))
            q = np.concatenate([history[:50], history.mean(0) + rng.normal(0, 1, (20, k))
                                * (history.max(0) - history.min(0) + 1.0)])
            bound_fail += int(np.any(cs.knownness(q) < kn.knownness(q, history, d0,
                                                                    np.diag(A_new)) - 1e-12))
        rng_ = history.max(0) - history.min(0)
        scaled_range.extend((rng_ * cs.A)[rng_ > 1e-3].tolist())
    return Evidence(
        kind="property",
        passed=uncovered == 0 and a_grew == 0 and dist_ratio <= 1 + 1e-12 and bound_fail == 0,
        summary=f"{n} growing histories, {updates} rescalings: A grew {a_grew} times, max "
        f"distance ratio new/old = {dist_ratio:.6f} <= 1, covering lost {uncovered} times, "
        f"kappa_hat < kappa {bound_fail} times; scaled ranges of non-constant features in "
        f"[{min(scaled_range):.6f}, {max(scaled_range):.6f}] (close to 1, as C.2 says)",
        instances=updates,
        worst_ratio=dist_ratio,
    )


@check("sec-C.2")
def shrinking_ranges_break_coverings(profile: Profile) -> Evidence:
    """The condition is needed: a history that forgets points. The explicit 1-D example, and
    sliding-window histories: a covering is lost only when some feature's range shrank."""
    X = np.array([[0.0], [0.5], [1.0], [10.0]])
    eps_r = 0.1

    def scale(H: np.ndarray) -> np.ndarray:
        return np.diag(kn.adaptive_scale(H.min(0), H.max(0)))

    kept = kn.covering_set(X, eps_r, scale(X))
    before = kn.is_covering(X[kept], X, eps_r, scale(X))
    after = kn.is_covering(X[kept], X[:3], eps_r, scale(X[:3]))
    gap = float(kn.d_min(X[1:2], X[kept], scale(X[:3]))[0])
    rng = np.random.default_rng(profile.rng_seed("sec-C.2", "window"))
    lost = lost_without_shrink = shrink = trials = 0
    for _ in range(max(20, min(300, profile.instances // 4))):
        k = int(rng.integers(1, 4))
        H = np.concatenate(_episodes(rng, k, 6))
        w = int(rng.integers(10, max(11, len(H) // 2)))
        for t in range(0, len(H) - w - 5, max(1, w // 3)):
            old, new = H[t : t + w], H[t + 5 : t + w + 5]  # forget 5 points, see 5 new
            A_old, A_new = scale(old), scale(new)
            S = old[kn.covering_set(old, eps_r, A_old)]
            retained = H[t + 5 : t + w]
            ok = kn.is_covering(S, retained, eps_r, A_new)
            shrank = bool(np.any(np.diag(A_new) > np.diag(A_old)))
            trials += 1
            shrink += shrank
            lost += not ok
            lost_without_shrink += (not ok) and not shrank
    passed = (list(kept) == [0, 3] and before and not after and gap > eps_r and lost > 0
              and lost_without_shrink == 0)
    return Evidence(
        kind="witness",
        passed=passed,
        summary=f"X = {{0, 0.5, 1, 10}}, eps = {eps_r}: Algorithm 2 under A = 1/10 keeps "
        f"{X[kept, 0].tolist()}; dropping 10 sets A = 1 and 0.5 is {gap:.2f} from the set "
        f"(not covered); sliding windows: {lost}/{trials} retained histories lost their covering,"
        f" all among the {shrink} where a range shrank ({lost_without_shrink} otherwise)",
        instances=trials,
        counterexample={"X": X[:, 0].tolist(), "eps": eps_r, "kept": X[kept, 0].tolist(),
                        "dropped": 10.0, "uncovered_point": 0.5, "distance_after": gap},
    )


@check("sec-C.2")
def adaptive_filtering_is_algorithm_2_with_eq_5_7(profile: Profile) -> Evidence:
    """The corrected references: C.2's normalised metric is Eq. 5.7's ||A x - A y|| with
    A = diag(A_ii), and the procedure run with it is Algorithm 2 (``covering_set``): the
    incremental ``CoveringSet`` with a fixed diagonal keeps exactly Algorithm 2's points."""
    rng = np.random.default_rng(profile.rng_seed("sec-C.2", "references"))
    same = metric_err = 0
    n = max(10, profile.instances // 10)
    for _ in range(n):
        k = int(rng.integers(1, 4))
        episodes = _episodes(rng, k, 4)
        H = np.concatenate(episodes)
        a = kn.adaptive_scale(H.min(0), H.max(0))
        eps_r = float(rng.choice([0.05, 0.2]))
        cs = kn.CoveringSet(k, eps_r, 1.0, scale=a)
        for ep in episodes:
            cs.observe(ep)
        alg2 = H[kn.covering_set(H, eps_r, np.diag(a))]
        same += int(cs.points.shape == alg2.shape and np.array_equal(cs.points, alg2))
        x, y = H[rng.integers(0, len(H), 30)], H[rng.integers(0, len(H), 30)]
        direct = np.linalg.norm(np.diag(a) @ x[:, :, None] - np.diag(a) @ y[:, :, None],
                                axis=(1, 2))
        metric_err = max(metric_err, float(np.max(np.abs(
            np.diag(kn.distances(x, y, np.diag(a))) - direct) / np.maximum(direct, 1e-300))))
    return Evidence(
        kind="proof-step",
        passed=same == n and metric_err <= 1e-12,
        summary=f"CoveringSet with C.2's diagonal keeps exactly Algorithm 2's points on {same}/{n}"
        f" episode streams; its metric is Eq. 5.7's ||A x - A y|| (max rel. error "
        f"{metric_err:.1e})",
        instances=n,
    )


# --------------------------------------------------------------------------------------------
# Appendix C.4.9: potential-based reward shaping
# --------------------------------------------------------------------------------------------

claim(
    "sec-C.4.9",
    "Appendix C.4.9 (reward shaping on MountainCar, after Ng et al. 1999)",
    "Potential-based shaping r_t = r + alpha r_dense, r_dense(s, a, s') = gamma Phi(s') - "
    "Phi(s), with the printed potential Phi(s) = |s - s_g| (0 at the absorbing goal), leaves "
    "the optimal policy unchanged, but not the fixed point of the Bellman updates: the shaped "
    "task's optimal values are Q*(s, a) - alpha Phi(s), lower by alpha |s - s_g| at every "
    "state away from the goal. With this potential, largest far from the goal, r_dense is "
    "negative on every step that moves toward the goal (Phi(s') < Phi(s)); a potential pulling "
    "toward the goal would be -|s - s_g|.",
    Status.FALSE,
    erratum="Appendix C.4.9: 'As r_dense is a potential-based shaped reward, it does not modify "
    "the fixed point of Bellman updates (Ng et al., 1999)'. Ng et al.'s result is that the "
    "optimal *policy* is unchanged; the fixed point moves to Q*(s, a) - alpha Phi(s) (on a "
    "speed-limited chain with alpha = 10 the shaped Q* is below the unshaped one by 10 |s - "
    "s_g|; a seeded task is recorded). Corrected: potential-based shaping does not change the "
    "optimal (greedy) policy; the Bellman fixed point shifts by -alpha Phi(s). Also, as printed "
    "the potential V(s) = |s - s_g| grows away from the goal, so the dense reward penalises "
    "every step toward it (and is described as 'the difference in the position dimension "
    "between one state and the next', which is r_dense, not V).",
)


def printed_c_4_9_dense(gamma: float, s: float, s_next: float, s_g: float) -> float:
    r"""Appendix C.4.9 as printed: ``r_{dense}(s, a, s') = \gamma V(s') - V(s)`` with
    ``V(s) = |s - s_g|``."""
    return gamma * abs(s_next - s_g) - abs(s - s_g)


def _shaped(task: vs.GoalTask, alpha: float) -> tabular.MDP:
    """The task with ``r + alpha E[r_dense]``, the printed dense reward in expectation over
    ``s'`` (positions in cells, the goal at ``s_g = 0``, so ``|s - s_g|`` is the distance)."""
    m, pos = task.mdp, -task.distance.astype(np.float64)
    S, A = m.R.shape
    dense = np.array([[sum(m.P[s, a, t] * printed_c_4_9_dense(m.gamma, pos[s], pos[t], 0.0)
                           for t in range(S) if m.P[s, a, t] > 0) for a in range(A)]
                      for s in range(S)])
    return m.replace(R=m.R + alpha * dense)


@check("sec-C.4.9")
def shaping_keeps_policy_moves_fixed_point(profile: Profile) -> Evidence:
    """Random speed-limited tasks (:mod:`._value_shaping`) with the printed dense reward and
    alpha = 10 (the thesis's choice): shaped Q* = Q* - alpha Phi(s) and the same optimal
    actions, so the fixed point moves while the policy does not; r_dense < 0 on every
    transition toward the goal."""
    rng = np.random.default_rng(profile.rng_seed("sec-C.4.9", "tasks"))
    n, alpha = max(10, min(100, profile.instances // 8)), 10.0
    shift_err, moved, policy_bad, toward, toward_neg = 0.0, 0.0, 0, 0, 0
    ce = None
    for _ in range(n):
        task = vs.random_speed_limited(rng, convention="arrival")
        q = vs.exact_q(task)
        q_sh = tabular.solve(_shaped(task, alpha), tol=vs.SOLVE_TOL).q
        phi = task.distance.astype(np.float64)[:, None]
        shift_err = max(shift_err, float(np.max(np.abs(q_sh - (q - alpha * phi)))))
        gap = float(np.max(np.abs(q_sh - q)))
        moved = max(moved, gap)
        # the shaped task's greedy actions are optimal in the original one
        pi = q_sh.argmax(axis=1)
        policy_bad += int(np.any(q[np.arange(len(pi)), pi] < q.max(axis=1) - 1e-8))
        P, d = task.mdp.P, task.distance
        for s_, _a, t in zip(*np.nonzero(P), strict=True):
            if d[t] < d[s_]:
                toward += 1
                toward_neg += printed_c_4_9_dense(task.mdp.gamma, -d[s_], -d[t], 0.0) < 0
        if ce is None and gap > 1e-6:
            s_, a = np.unravel_index(int(np.argmax(np.abs(q_sh - q))), q.shape)
            ce = {"gamma": task.mdp.gamma, "alpha": alpha, "r_g": task.r_g,
                  "distance": int(task.distance[s_]), "Q_star": float(q[s_, a]),
                  "Q_star_shaped": float(q_sh[s_, a])}
    passed = (shift_err <= 1e-8 * alpha and moved > 1.0 and policy_bad == 0
              and toward > 0 and toward_neg == toward)
    return Evidence(
        kind="property",
        passed=bool(passed),
        summary=f"{n} random speed-limited tasks, alpha = {alpha:g}: shaped Q* = Q* - alpha "
        f"|s - s_g| within {shift_err:.1e}, so the fixed point moves (by up to {moved:.3g}); "
        f"the shaped greedy actions are optimal unshaped ({policy_bad} tasks otherwise); the "
        f"printed r_dense is negative on {toward_neg} of {toward} transitions toward the goal",
        instances=n,
        counterexample=ce,
    )
