# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.7
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 4. CFN pseudocounts and VMI vs BBE, at small scale
#
# The deep half of the thesis in two experiments that run on a laptop in seconds, with the
# package's deep layer (`deep`, PyTorch on the CPU).
#
# **Coin Flip Networks** (chapter 3, appendix A). Each visit of a state draws `d` fair coin
# flips `c` in `{-1, 1}^d`; a network regressed on them (Eq. 3.3) predicts, for a state seen
# `n` times, the mean of its `n` coin vectors `z`, and `E[mean(z^2)] = 1/n` (Eq. 3.2): the
# bonus `sqrt(mean f^2)` (Eq. 3.4) is an estimate of `1/sqrt(n)`, a count-based bonus from a
# regression. With one-hot inputs and a linear network the regression is a table, so we can
# see it exactly.
#
# **VMI vs BBE** (chapter 6). BBE adds `kappa B(s, a)` to the reward (Eq. 2.7); VMI
# interpolates the bootstrap towards `V_MAX` with weight `clip(kappa B / (gamma V_MAX), 0, 1)`
# (Eq. 6.4-6.5). VMI's targets are convex combinations of bounded ones, so its values never
# exceed `V_MAX`; BBE's grow with `kappa`.

# %%
import matplotlib.pyplot as plt
import numpy as np
import torch
from torch import nn

from deep.dqn import DQNConfig, train
from deep.novelty import CFN
from tabular import rules

torch.manual_seed(0)

# %% [markdown]
# ## CFN in the linear one-hot case
#
# 20 states, visited 1, 2, 4, 8 or 16 times (four states each). A linear network without the
# random prior (`prior=False`), trained to convergence on the whole buffer, fits each state's
# mean coin vector (the least-squares solution of Eq. 3.3 for a one-hot input).

# %%
counts = np.repeat([1, 2, 4, 8, 16], 4)
n_states, d = len(counts), 64
eye = torch.eye(n_states)
visits = torch.cat([eye[s].repeat(int(n), 1) for s, n in enumerate(counts)])


def linear(shape, out):
    return nn.Sequential(nn.Linear(shape[0], out, bias=False))


cfn = CFN((n_states,), 1, seed=0, d=d, prior=False, prioritized=False, network=linear,
          optimizer=lambda p: torch.optim.Adam(p, lr=0.05))
cfn.observe(visits)
everything = range(len(cfn))
for _ in range(1500):
    cfn.update(indices=everything)  # full-batch steps

# the least-squares answer: each state's mean coin vector
coins, states = cfn.coins, cfn.states.argmax(dim=1)
mean_coins = torch.stack([coins[states == s].mean(dim=0) for s in range(n_states)])
fitted = cfn.f(eye)
print("largest |f - mean coin vector|:", float((fitted - mean_coins).abs().max()))
assert torch.allclose(fitted, mean_coins, atol=1e-2)

# %% [markdown]
# So `mean(f^2)` is `mean(z^2)`, whose expectation is `1/n`. Per state it is noisy (its
# variance is `(2/n^2 - 2/n^3) / d`, appendix A.1.3-A.1.4); averaged over the four states of
# each count it is close to `1/n`:

# %%
bonus = rules.cfn_bonus(fitted).numpy()
for n in np.unique(counts):
    est = float(np.mean(bonus[counts == n] ** 2))
    print(f"n = {n:2d}: mean bonus^2 = {est:.4f}   1/n = {1 / n:.4f}")
    assert abs(est * n - 1) < 0.35

fig, ax = plt.subplots(figsize=(5, 4))
ax.scatter(1 / np.sqrt(counts), bonus, label="CFN bonus, linear one-hot")
grid = np.linspace(0.2, 1.0, 50)
ax.plot(grid, grid, "k--", label="1 / sqrt(N(s)) (Eq. 3.2, 3.4)")
ax.set_xlabel("1 / sqrt(N(s))")
ax.set_ylabel("predicted bonus")
ax.legend()
plt.show()

# %% [markdown]
# ## VMI vs BBE on a combination lock
#
# The DQN of `deep.dqn` on thesis Figure 2.2's chain (5 states, one-hot inputs, episodes of 20
# steps, `gamma = 0.9`, so `V_MAX = 10`) with exact-count bonuses `B = 1/sqrt(N(s, a))`, for
# both rules and three bonus scales, without clipping, one update per step (Adam moves the
# weights by about the learning rate per update whatever the size of the TD error, so values
# can only grow as fast as updates come). We record the largest `max_a Q / V_MAX` seen in
# training and the mean return over training.

# %%
base = dict(env="combolock", env_kwargs={"n": 5, "max_steps": 20}, novelty="exact-counts",
            gamma=0.9, steps=1200, lr=1e-3, batch_size=32, hidden=(32,), buffer_size=1200,
            learning_starts=100, target_every=100, eps_start=0.05, eps_end=0.05, eps_decay=1,
            train_every=1)
kappas = [0.1, 10.0, 1000.0]
results = {}
for rule in ("bbe", "vmi"):
    for kappa in kappas:
        rec = train(DQNConfig(rule=rule, kappa=kappa, seed=0, **base))
        results[rule, kappa] = (float(np.mean(rec.episode_returns)), rec.max_q_over_v_max)
        print(f"{rule} kappa {kappa:6g}: mean return {results[rule, kappa][0]:6.2f}, "
              f"max Q / V_MAX {rec.max_q_over_v_max:.3f}")

# %%
assert all(results["vmi", k][1] <= 1.05 for k in kappas)  # Eq. 6.4-6.5: at most V_MAX
assert results["bbe", kappas[-1]][1] > 1.05  # BBE's values grow past V_MAX

fig, ax = plt.subplots(figsize=(5, 4))
for rule, style in (("bbe", "o-"), ("vmi", "s-")):
    ax.plot(kappas, [results[rule, k][1] for k in kappas], style, label=rule.upper())
ax.axhline(1.0, color="black", linestyle="--", label="V_MAX")
ax.set_xscale("log")
ax.set_xlabel("bonus scale kappa")
ax.set_ylabel("largest max_a Q / V_MAX")
ax.legend()
plt.show()

# %% [markdown]
# The whole sweep of Figure 6.1's analog (kappa over four decades, two novelty modules, clipping
# off and on, several seeds, with verdicts computed from the records) is
# `simlemma validate vmi-vs-bbe --profile full`; CFN against the true counts with its ablations
# is `simlemma validate cfn-counts`.
