# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.8
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 1. The simulation lemma, and why the classic proof is loose
#
# Two MDPs share states and actions. Their next-state distributions differ by at most
# `eps_t` in **L1** (Eq. 4.2; the total variation distance is `eps_t / 2`) and their rewards by
# at most `eps_r` (Eq. 4.3), with rewards in `[0, 1]`. How far apart can the values of one
# policy be? This notebook walks through chapter 4 of the thesis with exact computations:
#
# 1. the classic recursion (Eq. 4.6) and the drift it implicitly assumes,
# 2. the overlap argument (Eq. 4.8-4.10) that replaces it,
# 3. the two-state MDP pair (Sec. 4.1.4) that attains Theorem 1 exactly,
# 4. the bounds side by side, and the Taylor expansion linking them.
#
# Every numerical claim below is an `assert`: if the package or the notebook breaks, running it
# fails.

# %%
import matplotlib.pyplot as plt
import numpy as np
import sympy as sp

import tabular
from simlemma import bounds, witnesses
from simlemma.premises import reward_error, transition_error
from tabular import MDP

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## 1. The classic recursion over-counts probability drift
#
# The classic proof (Jiang 2018; appendix B.1) establishes Eq. 4.6,
#
# $$|V_s - \hat V_s| \le \epsilon_R + \frac{\gamma\,\epsilon_T}{2(1-\gamma)}
#   + \gamma\,\|V - \hat V\|_\infty ,$$
#
# and unrolls it into Eq. 4.4. Each step charges a fresh `eps_t / 2` of misplaced probability
# mass, times the largest value swing `1 / (1 - gamma)`. Summed over `t` steps this is the
# same as saying that the t-step state distributions may be `t * eps_t` apart in L1
# (`bounds.l1_drift`). But two distributions can never be more than 2 apart, and, more to the
# point, mass that has already been moved cannot be moved "again" at full price.
#
# Let us measure the real drift on a concrete pair: a random 5-state MDP and a copy whose
# rows leak `eps_t / 2` of mass towards state 4 (row by row the L1 error is at most `eps_t`).

# %%
rng = np.random.default_rng(4)
S, A, gamma, eps_t = 5, 2, 0.9, 0.3
P = rng.dirichlet(np.ones(S), size=(S, A))
R = rng.random((S, A))
sink = np.zeros(S)
sink[S - 1] = 1.0
P_hat = (1 - eps_t / 2) * P + (eps_t / 2) * sink
mdp, mdp_hat = MDP(P, R, gamma), MDP(P_hat, R, gamma)
print("measured L1 transition error:", transition_error(mdp, mdp_hat))
assert transition_error(mdp, mdp_hat) <= eps_t + 1e-12

policy = np.zeros(S, dtype=np.int64)
T = 40
d = tabular.state_distributions(mdp, policy, start=0, steps=T)
d_hat = tabular.state_distributions(mdp_hat, policy, start=0, steps=T)
drift = np.abs(d - d_hat).sum(axis=1)            # ||P^t_{s0} - P_hat^t_{s0}||_1
overlap = np.minimum(d, d_hat).sum(axis=1)       # ||M^t_{s0}||_1 (Eq. 4.8 for t-step rows)
t = np.arange(T + 1)

# %% [markdown]
# Eq. 4.8 says overlap and L1 distance carry the same information, `||min(p, q)||_1 = 1 -
# ||p - q||_1 / 2`, and Eq. 4.10 says at least a fraction `1 - eps_t / 2` of the overlap
# survives each step, so `||M^t||_1 >= (1 - eps_t/2)^t` (`bounds.overlap_drift`). In L1 terms
# the drift is at most `2 (1 - (1 - eps_t/2)^t)` (`bounds.l1_drift_from_overlap`), which
# saturates at 2 instead of growing without limit like `t * eps_t`.

# %%
np.testing.assert_allclose(overlap, 1 - drift / 2, atol=1e-12)               # Eq. 4.8
assert np.all(overlap >= bounds.overlap_drift(eps_t, t) - 1e-12)              # Eq. 4.10
assert np.all(drift <= bounds.l1_drift_from_overlap(eps_t, t) + 1e-12)
assert np.all(bounds.l1_drift_from_overlap(eps_t, t) <= bounds.l1_drift(eps_t, t) + 1e-15)
first_vacuous = int(np.argmax(bounds.l1_drift(eps_t, t) > 2))
print(f"t * eps_t exceeds 2 (more than all the mass) from t = {first_vacuous} on")

fig, ax = plt.subplots(figsize=(6.4, 4))
ax.plot(t, drift, "k.", label="measured $\\|P^t_{s_0} - \\hat P^t_{s_0}\\|_1$")
ax.plot(t, bounds.l1_drift(eps_t, t), label="classic recursion: $t\\,\\epsilon_T$")
ax.plot(t, bounds.l1_drift_from_overlap(eps_t, t),
        label="overlap: $2(1 - (1-\\epsilon_T/2)^t)$")
ax.axhline(2, color="grey", ls=":", lw=1)
ax.set_ylim(0, 4)
ax.set_xlabel("step t")
ax.set_ylabel("L1 distance of state distributions")
ax.legend()
plt.show()

# %% [markdown]
# ## 2. From overlap to a value bound (Theorem 1)
#
# The proof of Theorem 1 splits each `P^t` into the overlap `M^t` and the rest. On the overlap
# the two models see the same states, so they can only disagree through rewards (at most
# `eps_r` per unit of mass). Off the overlap the true model can collect at most reward 1 per
# unit of mass, and the estimated model's own off-overlap term is non-positive and is dropped.
# With `||M^t||_1 >= (1 - eps_t/2)^t` this sums to Eq. 4.11:
#
# $$|V_s - \hat V_s| \le \frac{1}{1-\gamma} - \frac{1-\epsilon_R}{1 - \gamma(1-\epsilon_T/2)}.$$
#
# On our random pair (same rewards, so `eps_r = 0`) the exact gap, computed without
# cancellation by `tabular.value_gap`, must lie below both bounds.

# %%
gaps = tabular.value_gap(mdp, mdp_hat, policy)
eps_r = reward_error(mdp, mdp_hat)
print("gaps:", gaps)
print("tight:", bounds.tight(gamma, eps_t, eps_r), " classic:", bounds.classic(gamma, eps_t, eps_r))
assert np.max(np.abs(gaps)) <= bounds.tight(gamma, eps_t, eps_r)
assert bounds.tight(gamma, eps_t, eps_r) < bounds.classic(gamma, eps_t, eps_r)

# %% [markdown]
# ## 3. The witness: Theorem 1 cannot be improved
#
# Sec. 4.1.4 builds a pair that attains Eq. 4.11. In `M` both states loop on themselves and
# only `s1` pays (reward 1). In `M_hat`, `s1` pays `1 - eps_r` and leaks `eps_t / 2` of its
# mass to the worthless `s2` each step. So `V(s1) = 1 / (1 - gamma)` while
# `V_hat(s1) = (1 - eps_r) / (1 - gamma (1 - eps_t / 2))`: the leak acts as a smaller discount.
# `simlemma.witnesses.tight` builds it; we print both models and compare.

# %%
w = witnesses.tight(0.9, 0.2, 0.1)
for name, m in (("M", w.mdp), ("M_hat", w.mdp_hat)):
    print(f"{name}: P[:, 0, :] =\n{m.P[:, 0, :]}\n   R[:, 0] = {m.R[:, 0]}")
v, v_hat = w.values()
c = w.check()
print(f"V(s1) = {v[0]:.6f}, V_hat(s1) = {v_hat[0]:.6f}")
print(f"gap = {c.gap:.12f}  bound = {c.bound:.12f}  relative error = {c.relative_error:.1e}")
print(f"measured premises: eps_t = {c.eps_t}, eps_r = {c.eps_r}")
assert c.relative_error < 1e-12
np.testing.assert_allclose(v[0], 1 / (1 - 0.9))
np.testing.assert_allclose(v_hat[0], (1 - 0.1) / (1 - 0.9 * (1 - 0.2 / 2)))

# %% [markdown]
# In the witness the t-step overlap is exactly `(1 - eps_t/2)^t`: Eq. 4.10 holds with
# equality, which is why nothing is lost in the proof. And the classic bound stays strictly
# above the witness's gap, so the classic bound is not tight here.

# %%
tt = np.arange(30)
dw = tabular.state_distributions(w.mdp, w.policy, w.start, 29)
dw_hat = tabular.state_distributions(w.mdp_hat, w.policy, w.start, 29)
np.testing.assert_allclose(np.minimum(dw, dw_hat).sum(1), bounds.overlap_drift(c.eps_t, tt))
print("classic bound at the witness:", bounds.classic(0.9, c.eps_t, c.eps_r))
assert bounds.classic(0.9, c.eps_t, c.eps_r) > c.gap

# %% [markdown]
# ## 4. Playing with the bounds
#
# Normalised by `V_MAX = 1 / (1 - gamma)`, the tight bound never exceeds 1 (a gap cannot be
# larger than the whole value range), whereas the classic bound grows like
# `1 / (1 - gamma)` past it. This is Figure 4.2: on the left the discount grows, on the right
# the misspecification. Change the numbers and rerun.

# %%
g = np.linspace(0.0, 0.995, 400)
e = np.linspace(0.0, 2.0, 400)
et_fix, er_fix, g_fix = 0.1, 0.01, 0.9
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
ax1.plot(g, bounds.classic(g, et_fix, er_fix) * (1 - g), label="classic (Eq. 4.4)")
ax1.plot(g, bounds.tight(g, et_fix, er_fix) * (1 - g), label="tight (Eq. 4.11)")
ax1.set_xlabel("$\\gamma$")
ax1.set_ylabel("bound / $V_{MAX}$")
ax1.set_title(f"$\\epsilon_T$ = {et_fix}, $\\epsilon_R$ = {er_fix}")
ax1.set_ylim(0, 3)
ax2.plot(e, bounds.classic(g_fix, e, er_fix) * (1 - g_fix), label="classic (Eq. 4.4)")
ax2.plot(e, bounds.tight(g_fix, e, er_fix) * (1 - g_fix), label="tight (Eq. 4.11)")
ax2.set_xlabel("$\\epsilon_T$ (L1)")
ax2.set_title(f"$\\gamma$ = {g_fix}, $\\epsilon_R$ = {er_fix}")
for ax in (ax1, ax2):
    ax.axhline(1, color="grey", ls=":", lw=1)
    ax.legend()
plt.show()

assert np.all(bounds.tight(g, et_fix, er_fix) * (1 - g) <= 1 + 1e-12)
assert np.all(bounds.tight(g, et_fix, er_fix) <= bounds.classic(g, et_fix, er_fix) + 1e-12)
assert np.all(bounds.tight(g_fix, e, er_fix) <= bounds.classic(g_fix, e, er_fix) + 1e-12)
assert bounds.classic(0.99, et_fix, er_fix) * (1 - 0.99) > 1  # vacuous: more than V_MAX

# %% [markdown]
# ### The classic bound is the linearisation of the tight one
#
# The thesis notes that Eq. 4.4 is the first-order Taylor expansion of Eq. 4.11 around
# `eps_t = eps_r = 0`. Since Eq. 4.11 is concave in `eps_t` the linearisation is an upper
# bound, and it is the tightest linear one as the misspecification goes to zero. sympy checks
# the expansion symbolically.

# %%
gam, et, er = sp.symbols("gamma epsilon_T epsilon_R", nonnegative=True)
tight_sym = 1 / (1 - gam) - (1 - er) / (1 - gam * (1 - et / 2))
classic_sym = er / (1 - gam) + gam * et / (2 * (1 - gam) ** 2)
h = sp.symbols("h")
first_order = sp.series(tight_sym.subs({et: h * et, er: h * er}), h, 0, 2).removeO().subs(h, 1)
print("first-order expansion:", sp.simplify(first_order))
assert sp.simplify(first_order - classic_sym) == 0
assert sp.simplify(tight_sym.subs({et: 0, er: 0})) == 0
second = sp.diff(tight_sym, et, 2)
print("d^2 tight / d eps_T^2 =", sp.factor(second))
assert all(float(second.subs({gam: gv, et: ev, er: 0.1})) < 0
           for gv in (0.5, 0.9, 0.99) for ev in (0.0, 0.5, 1.5))
# Numerically, too: the two agree to first order and differ at second order.
for x in (1e-2, 1e-3, 1e-4):
    ratio = bounds.tight(0.9, x, x) / bounds.classic(0.9, x, x)
    print(f"eps = {x:g}: tight / classic = {ratio:.6f}")
assert abs(bounds.tight(0.9, 1e-6, 1e-6) / bounds.classic(0.9, 1e-6, 1e-6) - 1) < 1e-4

# %% [markdown]
# ### When a printed bound is not the supremum: the sharp bounds
#
# Theorem 1's bound is attained in every regime, but two of its relatives are not. Twice
# Eq. 4.11 (the loss of the estimate's optimal policy, Sec. 4.1.5) can exceed `V_MAX`, and
# Theorem 2's Eq. 4.13 exceeds `V_MAX` once `eps_r > (1 - gamma) V_MAX`. `simlemma.bounds`
# has, for each family, a `sharp*` function returning the exact supremum, and
# `simlemma.witnesses` has a pair of models of the same name attaining it. The witness's gap is
# computed from its two models, not copied from the formula.

# %%
print("policy loss: printed", bounds.optimal_policy_loss(0.9, 1.0, 0.5),
      "sharp", bounds.optimal_policy_loss_sharp(0.9, 1.0, 0.5), "V_MAX", 1 / (1 - 0.9))
loss = witnesses.optimal_policy_loss_sharp(0.9, 1.0, 0.5).check()
print("its witness: loss", loss.gap, "optimality gap of the two policies", loss.optimality_gap)
for eps_r in (0.1, 0.2, 0.5):  # (1 - gamma) v_max = 0.2
    w = witnesses.sharp_vmax(0.9, 0.2, eps_r, 2.0).check()
    print(f"eps_r = {eps_r}: Eq. 4.13 = {bounds.tight_vmax(0.9, 0.2, eps_r, 2.0):.4f}, "
          f"sharp = {bounds.sharp_vmax(0.9, 0.2, eps_r, 2.0):.4f}, witness gap = {w.gap:.4f}")
    assert abs(w.gap - bounds.sharp_vmax(0.9, 0.2, eps_r, 2.0)) < 1e-12
assert abs(loss.gap - bounds.optimal_policy_loss_sharp(0.9, 1.0, 0.5)) < 1e-12

# %% [markdown]
# **Takeaways.** The classic proof pays `eps_t / 2` of misplaced mass at every step, as if
# the t-step distributions could drift `t * eps_t` apart. Tracking the overlap instead shows
# the drift saturates, which turns `eps_t` into an effective extra discount
# `gamma (1 - eps_t / 2)`. The resulting bound is attained by a two-state pair, never exceeds
# `V_MAX`, and reduces to the classic bound to first order.
