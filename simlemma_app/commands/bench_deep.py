"""The deep-RL layer's performance targets (``simlemma bench --only deep``), on one torch thread.

* **Loop speed.** ``deep.dqn.train`` with CFN bonuses (rule BBE) on the 8 x 8 visual gridworld
  (16 x 16 images), batch 64, MLPs 2 x 256 for the Q-network and for CFN, one DQN update and one
  CFN update every 4 environment steps, training from step 64 on; against a *bare loop*: plain
  torch running only those two updates (the double-DQN update with its target network, and the
  CFN regression with its prior's forward pass) on fixed tensors of the same shapes, with the
  same optimisers (fused Adam). The two are timed alternately (A B A B), best of ``k``.
  Reported: environment steps per second; the loop's own overhead, ``1 - networks / total``,
  where ``networks`` is the time inside the networks' forward, backward and optimizer steps
  (acting, targets, bonuses, both updates; ``timings["networks"]`` of ``train``); and the
  loop's cost per 4 steps against one bare pair of updates.
* **Knownness query.** ``Knownness.knownness`` of a batch of 64 state-action pairs of the point
  maze (2-D states, 4 actions) against 10,000 stored points (``eps = 0``), through the public
  method (validation included), for both nearest-neighbour methods.
* **Memory.** The peak resident memory of ``simlemma deep run`` for 100,000 steps with CFN on the
  visual gridworld, a separate process (``os.wait4``'s ``ru_maxrss``).
"""

from __future__ import annotations

import copy
import os
import subprocess
import sys
import time
from typing import Any

import numpy as np

TARGETS = {
    "deep_steps_per_second": 1000.0,  # DQN + CFN on the visual gridworld, one core
    "deep_overhead": 0.25,  # the loop's share of time outside the networks
    "knownness_query_ms": 1.0,  # 64 queries against 10,000 points
    "deep_peak_mb": 1024.0,  # peak RSS of a 100,000-step run
}

BATCH, HIDDEN, EVERY = 64, (256, 256), 4


def _bare_pair(obs_dim: int, n_actions: int, d: int = 20):
    """One step of the two updates in plain torch, as a closure (fixed random tensors)."""
    import torch
    from torch import nn

    from deep.nets import mlp

    gen = torch.Generator().manual_seed(0)
    q, f_hat, f_prior = mlp(obs_dim, HIDDEN, n_actions), mlp(obs_dim, HIDDEN, d), mlp(
        obs_dim, HIDDEN, d)
    q_target = copy.deepcopy(q)
    opt_q = torch.optim.Adam(q.parameters(), lr=1e-4, fused=True)
    opt_f = torch.optim.Adam(f_hat.parameters(), lr=1e-4, fused=True)
    x, x_next = torch.rand(BATCH, obs_dim, generator=gen), torch.rand(BATCH, obs_dim, generator=gen)
    a = torch.randint(0, n_actions, (BATCH, 1), generator=gen)
    r = torch.rand(BATCH, generator=gen)
    coins = torch.randint(0, 2, (BATCH, d), generator=gen).float() * 2 - 1

    def step() -> None:
        with torch.no_grad():
            best = q(x_next).argmax(1, keepdim=True)
            y = r + 0.99 * q_target(x_next).gather(1, best).squeeze(1)
        loss = nn.functional.smooth_l1_loss(q(x).gather(1, a).squeeze(1), y)
        opt_q.zero_grad(set_to_none=True)
        loss.backward()
        nn.utils.clip_grad_norm_(q.parameters(), 10.0)
        opt_q.step()
        with torch.no_grad():
            prior = f_prior(x)
        loss_f = ((f_hat(x) + prior - coins) ** 2).mean()
        opt_f.zero_grad(set_to_none=True)
        loss_f.backward()
        opt_f.step()

    return step


def _loop_speed(rep: Any, quick: bool, k: int) -> None:
    import torch

    from deep.dqn import DQNConfig, train

    steps = 800 if quick else 6_000
    config = DQNConfig(env="visual-gridworld", rule="bbe", novelty="cfn", kappa=0.1,
                       steps=steps, learning_starts=BATCH, batch_size=BATCH, hidden=HIDDEN,
                       train_every=EVERY, novelty_every=EVERY, seed=0)  # fmt: skip
    n_pairs = 200 if quick else 500
    bare = _bare_pair(256, 4)
    loop_t: list[tuple[float, float]] = []  # (total, networks)
    bare_t: list[float] = []
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        for _ in range(20):  # warm-up of both
            bare()
        train(DQNConfig(**{**config.to_dict(), "hidden": HIDDEN, "steps": 300}))
        for _ in range(k):
            timings: dict[str, float] = {}
            train(config, timings=timings)
            loop_t.append((timings["total"], timings["networks"]))
            t0 = time.perf_counter()
            for _ in range(n_pairs):
                bare()
            bare_t.append((time.perf_counter() - t0) / n_pairs)
    finally:
        torch.set_num_threads(threads)
    best = min(loop_t)
    total, networks = best
    sps = steps / total
    overhead = 1.0 - networks / total
    pair = min(bare_t)
    per_cycle = total / ((steps - BATCH) / EVERY)
    median = float(np.median([t for t, _ in loop_t]))
    rep.case("deep", 64, 4, f"DQN + CFN loop (BBE), visual gridworld, best of {k}",
             (total, median), steps, f"{sps:,.0f} steps/s; networks {networks:.2f} s; "
             f"overhead {overhead:.0%}")  # fmt: skip
    rep.case("deep", 64, 4, "bare torch: one DQN + one CFN update", (pair, float(np.median(
        bare_t))), 1, f"{1 / pair:,.0f} pairs/s; loop per 4 steps {per_cycle * 1e3:.2f} ms = "
        f"{per_cycle / pair:.2f}x one bare pair")  # fmt: skip
    rep.target(
        f"DQN + CFN, batch 64, MLP 2x256, updates every 4 steps, one core: >= "
        f"{TARGETS['deep_steps_per_second']:,.0f} steps/s (bare pair {1 / pair:,.0f}/s, so at "
        f"most {4 / pair:,.0f} steps/s with no overhead)",
        f"{sps:,.0f} steps/s", sps >= TARGETS["deep_steps_per_second"], quick,
    )  # fmt: skip
    rep.target(
        f"the loop's own overhead (outside the networks' forward, backward and optimizer "
        f"steps) <= {TARGETS['deep_overhead']:.0%}",
        f"{overhead:.1%}", overhead <= TARGETS["deep_overhead"], quick,
    )  # fmt: skip


def _knownness(rep: Any, quick: bool, k: int) -> None:
    import torch

    from deep.novelty import Knownness

    n_points = 10_000
    gen = np.random.default_rng(0)
    obs = torch.as_tensor(gen.random((n_points, 2)), dtype=torch.float32)
    acts = torch.as_tensor(gen.integers(0, 4, n_points))
    q_obs = torch.as_tensor(gen.random((BATCH, 2)), dtype=torch.float32)
    q_acts = torch.as_tensor(gen.integers(0, 4, BATCH))
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        for method in ("kdtree", "cdist"):
            mod = Knownness((2,), 4, d0=0.1, eps=0.0, low=0.0, high=1.0, method=method)
            mod.observe(obs, acts)
            mod.knownness(q_obs, q_acts)  # builds the index
            reps = 200 if quick else 2_000
            times = []
            for _ in range(k):
                t0 = time.perf_counter()
                for _ in range(reps):
                    mod.knownness(q_obs, q_acts)
                times.append((time.perf_counter() - t0) / reps)
            t = (min(times), float(np.median(times)))
            rep.case("deep", len(mod), 4, f"knownness query, {method}", t, BATCH,
                     f"{BATCH} queries against {len(mod):,} points")  # fmt: skip
            if method == "kdtree":
                rep.target(
                    f"knownness of 64 queries against 10,000 points <= "
                    f"{TARGETS['knownness_query_ms']:g} ms (the default kd-tree)",
                    f"{t[0] * 1e3:.3f} ms", t[0] * 1e3 <= TARGETS["knownness_query_ms"], quick,
                )  # fmt: skip
    finally:
        torch.set_num_threads(threads)


def _memory(rep: Any, quick: bool) -> None:
    steps = 1_000 if quick else 100_000
    argv = [sys.executable, "-c", "from simlemma_app.cli import main; raise SystemExit(main())",
            "deep", "run", "--env", "visual-gridworld", "--rule", "bbe", "--novelty", "cfn",
            "--kappa", "0.1", "--steps", str(steps), "--no-progress"]  # fmt: skip
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"the memory run {' '.join(argv[3:])} exited with {proc.returncode}")
    peak_mb = usage.ru_maxrss / 1024  # kilobytes on Linux
    rep.case("deep", 64, 4, f"simlemma deep run, {steps:,} steps, CFN", (wall, wall), steps,
             f"peak RSS {peak_mb:,.0f} MB")  # fmt: skip
    rep.target(f"peak memory of a {steps:,}-step DQN + CFN run < "
               f"{TARGETS['deep_peak_mb']:,.0f} MB", f"{peak_mb:,.0f} MB",
               peak_mb < TARGETS["deep_peak_mb"], quick)  # fmt: skip


def run(rep: Any, quick: bool, k: int) -> None:
    """Add the deep layer's cases and targets to the report ``rep`` (needs torch)."""
    k = max(1, min(k, 3 if quick else 5))
    _loop_speed(rep, quick, k)
    _knownness(rep, quick, k)
    _memory(rep, quick)
