"""The deep-RL layer's performance targets (``simlemma bench --only deep``), on one torch thread.

* **Loop speed.** ``deep.dqn.train`` on the 8 x 8 visual gridworld (16 x 16 images), batch 64,
  MLPs 2 x 256 (Q-network and CFN), one DQN update (and one CFN update) every 4 environment
  steps, training from step 64 on, in three configurations timed in turn (A B C A B C), best of
  ``k``: plain double DQN, DQN + CFN bonuses (rule BBE), and plain DQN without double targets;
  beside them stable-baselines3's DQN on the same environment and hyperparameters (its DQN is
  not double), when it is installed (``pip install --no-deps stable-baselines3 pandas``, which
  leaves torch 2.13.0 alone; SKIP otherwise), and the *bare cycles* (:func:`_bare_cycles`):
  plain torch running only the networks of one cycle of 4 steps, for plain DQN and for DQN +
  CFN, on fixed tensors of the same shapes with the same optimisers. Their ratio is the
  ceiling of the loops' ratio. Targets: DQN + CFN at least 0.7x the plain DQN's steps per
  second (issue 19; the bare cycles put the ceiling near 0.5-0.6x on the benchmark machine:
  the CFN update alone costs about half a DQN update, so this row reports how far the target
  is out of reach), that ratio at least 0.9 of the bare
  ceiling (the loop adds no more to CFN than to plain DQN), plain DQN at least 1.5x SB3's,
  and the CFN loop's own overhead, ``1 - networks / total``, where ``networks`` is the time
  inside ``deep.dqn``'s timed blocks (``timings["networks"]``): the Q-networks' forward,
  backward and optimizer steps and the novelty module's bonus and update calls (their buffer
  bookkeeping included), so this overhead is the loop outside those calls.
* **Knownness query.** ``Knownness.knownness`` of a batch of 64 state-action pairs of the point
  maze (2-D states, 4 actions) against 10,000 stored points (``eps = 0``), through the public
  method (validation included), for both nearest-neighbour methods, against scipy's
  ``cKDTree.query`` alone on the same scaled points and queries (the floor), interleaved.
  Target: at most 1.5x the floor.
* **Memory.** The peak resident memory of ``simlemma deep run`` for 100,000 steps with CFN on the
  visual gridworld, a separate process that reports its own ``VmHWM`` (Linux; see
  :data:`_MEMORY_RUN` for why not ``ru_maxrss``).
"""

from __future__ import annotations

import copy
import importlib.util
import resource
import subprocess
import sys
import time
from typing import Any

import numpy as np

TARGETS = {
    "cfn_over_plain": 0.7,  # DQN + CFN steps/s over the plain DQN's, same configuration
    "cfn_of_ceiling": 0.9,  # that ratio over the ratio of the bare networks' times
    "plain_over_sb3": 1.5,  # plain DQN steps/s over stable-baselines3's DQN, same settings
    "deep_overhead": 0.25,  # the loop's share of time outside the networks
    "knownness_over_kdtree": 1.5,  # 64 queries against 10,000 points, over cKDTree.query
    "deep_peak_mb": 1024.0,  # peak RSS of a 100,000-step run
}

BATCH, HIDDEN, EVERY = 64, (256, 256), 4


def _bare_cycles(obs_dim: int, n_actions: int, d: int = 20) -> dict[str, Any]:
    """What one cycle of 4 environment steps must compute, in plain torch on fixed random
    tensors (no environment, no replay, no bookkeeping), as closures:

    * ``"plain"``: 4 greedy forward passes of one state, the double-DQN targets (target and
      online networks on the next states) and one DQN update;
    * ``"cfn"``: the same, plus the sampled batch's bonus as the loop computes it (the frozen
      prior on the 4 new states only: the batch's rows reuse their visits' prior outputs,
      :meth:`deep.novelty.NoveltyModule.bonus_trusted`; ``f_hat`` on the batch and the 4
      new states) and one CFN update;
    * ``"cfn, prior on the batch"``: ``"cfn"`` with the prior run on the batch as well (the
      loop before it reused the prior's outputs), for reference.

    The ratio of ``"plain"`` to ``"cfn"`` is the ceiling of the loops' ratio: no loop runs
    these networks faster than plain torch does."""
    import torch
    from torch import nn

    from deep.nets import mlp

    gen = torch.Generator().manual_seed(0)
    q, f_hat, f_prior = (mlp(obs_dim, HIDDEN, n_actions), mlp(obs_dim, HIDDEN, d),
                         mlp(obs_dim, HIDDEN, d).requires_grad_(False))  # fmt: skip
    q_target = copy.deepcopy(q)
    opt_q = torch.optim.Adam(q.parameters(), lr=1e-4, fused=True)
    opt_f = torch.optim.Adam(f_hat.parameters(), lr=1e-4, fused=True)
    x, x_next = torch.rand(BATCH, obs_dim, generator=gen), torch.rand(BATCH, obs_dim, generator=gen)
    x_bonus = torch.rand(BATCH + EVERY, obs_dim, generator=gen)
    one = torch.rand(1, obs_dim, generator=gen)
    a = torch.randint(0, n_actions, (BATCH, 1), generator=gen)
    r = torch.rand(BATCH, generator=gen)
    coins = torch.randint(0, 2, (BATCH, d), generator=gen).float() * 2 - 1
    prior_x = f_prior(x).detach()

    def plain() -> None:
        with torch.no_grad():
            for _ in range(EVERY):
                q(one).argmax(1)
            best = q(x_next).argmax(1, keepdim=True)
            y = r + 0.99 * q_target(x_next).gather(1, best).squeeze(1)
        loss = nn.functional.smooth_l1_loss(q(x).gather(1, a).squeeze(1), y)
        opt_q.zero_grad(set_to_none=True)
        loss.backward()
        nn.utils.clip_grad_norm_(q.parameters(), 10.0)
        opt_q.step()

    def cfn_update() -> None:
        loss_f = ((f_hat(x) + prior_x - coins) ** 2).mean()
        opt_f.zero_grad(set_to_none=True)
        loss_f.backward()
        opt_f.step()

    def cfn() -> None:
        plain()
        with torch.no_grad():
            prior_new = f_prior(x_bonus[:EVERY])
            (f_hat(x_bonus) + torch.cat([prior_new, prior_x])).pow(2).mean(1).sqrt()
        cfn_update()

    def cfn_uncached() -> None:
        plain()
        with torch.no_grad():
            (f_hat(x_bonus) + f_prior(x_bonus)).pow(2).mean(1).sqrt()
        cfn_update()

    return {"plain": plain, "cfn": cfn, "cfn, prior on the batch": cfn_uncached}


def _sb3_dqn(config: Any) -> Any:
    """stable-baselines3's DQN with ``config``'s environment and hyperparameters (its DQN is
    not double: compare with ``double=False``), or ``None`` when SB3 is not installed."""
    try:
        from stable_baselines3 import DQN
    except ImportError:
        return None
    import torch

    from deep.envs import make_env

    env = make_env(config.env, **config.env_kwargs)
    return DQN(
        "MlpPolicy", env, learning_rate=config.lr, buffer_size=config.buffer_size,
        learning_starts=config.learning_starts, batch_size=config.batch_size,
        gamma=config.gamma, train_freq=config.train_every, gradient_steps=1,
        target_update_interval=config.target_every,
        exploration_fraction=config.eps_decay / config.steps,
        exploration_initial_eps=config.eps_start, exploration_final_eps=config.eps_end,
        max_grad_norm=config.grad_clip, seed=config.seed, device="cpu", verbose=0,
        policy_kwargs={"net_arch": list(config.hidden), "optimizer_class": torch.optim.Adam,
                       "optimizer_kwargs": {"eps": config.adam_eps}},
    )  # fmt: skip


def _loop_speed(rep: Any, quick: bool, k: int) -> None:
    """Plain DQN, DQN + CFN and (when installed) stable-baselines3's DQN on the same
    configuration, timed in turn (A B C A B C), best of ``k``; the bare cycles of the
    networks beside them."""
    import torch

    from deep.dqn import DQNConfig, train

    steps = 400 if quick else 6_000
    base = dict(env="visual-gridworld", steps=steps, learning_starts=BATCH, batch_size=BATCH,
                hidden=HIDDEN, train_every=EVERY, novelty_every=EVERY, seed=0)  # fmt: skip
    configs = {
        "plain": DQNConfig(**base),
        "cfn": DQNConfig(**base, rule="bbe", novelty="cfn", kappa=0.1),
        "plain, not double": DQNConfig(**base, double=False),
    }
    n_cycles = 100 if quick else 400
    bare = _bare_cycles(256, 4)
    runs: dict[str, list[tuple[float, float]]] = {name: [] for name in configs}
    sb3_t: list[float] = []
    bare_t: dict[str, list[float]] = {name: [] for name in bare}
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        for _ in range(20):  # warm-up of every contestant
            for cycle in bare.values():
                cycle()
        for c in configs.values():
            train(DQNConfig(**{**c.to_dict(), "steps": 300}))
        have_sb3 = importlib.util.find_spec("stable_baselines3") is not None  # builds nothing
        for _ in range(k):
            for name, c in configs.items():
                timings: dict[str, float] = {}
                train(c, timings=timings)
                runs[name].append((timings["total"], timings["networks"]))
            if have_sb3:
                model = _sb3_dqn(configs["plain, not double"])  # built outside the timing
                t0 = time.perf_counter()
                model.learn(total_timesteps=steps)
                sb3_t.append(time.perf_counter() - t0)
            for name, cycle in bare.items():  # interleaved with the loops, and among themselves
                t0 = time.perf_counter()
                for _ in range(n_cycles):
                    cycle()
                bare_t[name].append((time.perf_counter() - t0) / n_cycles)
    finally:
        torch.set_num_threads(threads)
    best = {name: min(t) for name, t in runs.items()}
    sps = {name: steps / t[0] for name, t in best.items()}
    for name, label in (("plain", "plain DQN (double)"), ("cfn", "DQN + CFN (BBE)"),
                        ("plain, not double", "plain DQN (not double, as SB3's)")):
        total, networks = best[name]
        median = float(np.median([t for t, _ in runs[name]]))
        rep.case("deep", 64, 4, f"{label}, visual gridworld, best of {k}", (total, median),
                 steps, f"{sps[name]:,.0f} steps/s; networks {networks:.2f} s; overhead "
                 f"{1.0 - networks / total:.0%}")  # fmt: skip
    total, networks = best["cfn"]
    overhead = 1.0 - networks / total
    n_cycles_run = (steps - BATCH) / EVERY
    bare_best = {name: min(t) for name, t in bare_t.items()}
    for name, t in bare_t.items():
        loop = best["plain" if name == "plain" else "cfn"][0] / n_cycles_run
        rep.case("deep", 64, 4, f"bare torch cycle ({name}): the networks of 4 steps",
                 (bare_best[name], float(np.median(t))), 1,
                 f"the {'plain' if name == 'plain' else 'CFN'} loop takes {loop * 1e3:.2f} ms "
                 f"per 4 steps = {loop / bare_best[name]:.2f}x")  # fmt: skip
    ceiling = bare_best["plain"] / bare_best["cfn"]
    ceiling_uncached = bare_best["plain"] / bare_best["cfn, prior on the batch"]
    ratio = sps["cfn"] / sps["plain"]
    rep.target(
        f"DQN + CFN >= {TARGETS['cfn_over_plain']:g}x the plain DQN's steps/s (batch 64, MLP "
        f"2x256, updates every 4 steps, one core; plain {sps['plain']:,.0f} steps/s; the bare "
        f"networks allow at most {ceiling:.2f}x; {ceiling_uncached:.2f}x running the prior on "
        "the batch)",
        f"{ratio:.2f}x ({sps['cfn']:,.0f} steps/s)", ratio >= TARGETS["cfn_over_plain"], quick,
    )  # fmt: skip
    rep.target(
        f"DQN + CFN's ratio to the plain DQN >= {TARGETS['cfn_of_ceiling']:g} of the bare "
        f"networks' ratio ({ceiling:.2f}x: the loops add no more to CFN than to plain DQN)",
        f"{ratio / ceiling:.2f} of it", ratio >= TARGETS["cfn_of_ceiling"] * ceiling, quick,
    )  # fmt: skip
    rep.target(
        f"the DQN + CFN loop's own overhead (outside the Q-networks' passes and optimizer "
        f"steps and CFN's bonus and update calls, their bookkeeping included) <= "
        f"{TARGETS['deep_overhead']:.0%}",
        f"{overhead:.1%}", overhead <= TARGETS["deep_overhead"], quick,
    )  # fmt: skip
    text = (f"plain DQN >= {TARGETS['plain_over_sb3']:g}x stable-baselines3's DQN, same "
            "environment and hyperparameters (both not double)")
    if sb3_t:
        t = min(sb3_t)
        rep.case("deep", 64, 4, f"stable-baselines3 DQN, visual gridworld, best of {k}",
                 (t, float(np.median(sb3_t))), steps, f"{steps / t:,.0f} steps/s")
        r = sps["plain, not double"] * t / steps
        rep.target(text, f"{r:.2f}x ({steps / t:,.0f} steps/s)",
                   r >= TARGETS["plain_over_sb3"], quick)  # fmt: skip
    else:
        rep.skip(text, "stable-baselines3 not installed (pip install --no-deps "
                       "stable-baselines3 pandas)")


def _knownness(rep: Any, quick: bool, k: int) -> None:
    import torch
    from scipy.spatial import cKDTree

    from deep.novelty import Knownness

    n_points = 10_000
    gen = np.random.default_rng(0)
    obs = torch.as_tensor(gen.random((n_points, 2)), dtype=torch.float32)
    acts = torch.as_tensor(gen.integers(0, 4, n_points))
    q_obs = torch.as_tensor(gen.random((BATCH, 2)), dtype=torch.float32)
    q_acts = torch.as_tensor(gen.integers(0, 4, BATCH))
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    reps = 200 if quick else 2_000

    def per_call(fn: Any) -> float:
        t0 = time.perf_counter()
        for _ in range(reps):
            fn()
        return (time.perf_counter() - t0) / reps

    try:
        mods = {}
        for method in ("kdtree", "cdist"):
            mods[method] = Knownness((2,), 4, d0=0.1, eps=0.0, low=0.0, high=1.0,
                                     method=method)  # fmt: skip
            mods[method].observe(obs, acts)
            mods[method].knownness(q_obs, q_acts)  # builds the index
        # the floor: scipy's cKDTree.query alone, on the same scaled points and queries
        mod = mods["kdtree"]
        tree = cKDTree(mod.points * mod.A, balanced_tree=False)  # as the module builds it
        y = mod.features(q_obs, q_acts) * mod.A
        times: dict[str, list[float]] = {"kdtree": [], "cdist": [], "floor": []}
        for _ in range(k):  # interleaved: A B C A B C
            for method, m in mods.items():
                times[method].append(per_call(lambda m=m: m.knownness(q_obs, q_acts)))
            times["floor"].append(per_call(lambda: tree.query(y, k=1)))
        for method in ("kdtree", "cdist"):
            t = (min(times[method]), float(np.median(times[method])))
            rep.case("deep", len(mods[method]), 4, f"knownness query, {method}", t, BATCH,
                     f"{BATCH} queries against {len(mods[method]):,} points")  # fmt: skip
        floor = min(times["floor"])
        rep.case("deep", len(mod), 4, "scipy cKDTree.query alone (the floor)",
                 (floor, float(np.median(times["floor"]))), BATCH, "same points and queries")
        ratio = min(times["kdtree"]) / floor
        rep.target(
            f"knownness of 64 queries against 10,000 points (public method, validation "
            f"included) <= {TARGETS['knownness_over_kdtree']:g}x scipy cKDTree.query alone",
            f"{ratio:.2f}x ({min(times['kdtree']) * 1e6:.0f} us against {floor * 1e6:.0f} us)",
            ratio <= TARGETS["knownness_over_kdtree"], quick,
        )  # fmt: skip
    finally:
        torch.set_num_threads(threads)


#: The memory run: the command, then (Linux) its own peak resident set read from
#: ``/proc/self/status`` as it exits. ``ru_maxrss`` from ``wait4`` is not used on Linux: a
#: child inherits its parent's resident-set high-water mark at fork, so after a benchmark
#: process has grown (a full run holds S = 3000 models) it reported the parent's size.
_MEMORY_RUN = """
import sys
from simlemma_app.cli import main
try:
    code = main()
finally:
    try:
        with open("/proc/self/status") as f:
            peak = [line.split()[1] for line in f if line.startswith("VmHWM:")]
        sys.stderr.write(f"SIMLEMMA_PEAK_KB {peak[0]}\\n")
    except (OSError, IndexError):  # no /proc (not Linux)
        pass
raise SystemExit(code)
"""


def _memory(rep: Any, quick: bool) -> None:
    steps = 1_000 if quick else 100_000
    argv = [sys.executable, "-c", _MEMORY_RUN,
            "deep", "run", "--env", "visual-gridworld", "--rule", "bbe", "--novelty", "cfn",
            "--kappa", "0.1", "--steps", str(steps), "--no-progress"]  # fmt: skip
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    err = proc.communicate()[1]
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"the memory run {' '.join(argv[3:])} exited with {proc.returncode}")
    peak = [line.split()[1] for line in err.splitlines() if line.startswith("SIMLEMMA_PEAK_KB")]
    if peak:
        peak_mb, how = int(peak[0]) / 1024, "its own VmHWM"
    else:  # no /proc: the child's ru_maxrss, which counts the parent's size at fork
        peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
        how = "ru_maxrss of the children (includes this process's size at fork)"
        if sys.platform == "darwin":
            peak_mb /= 1024  # bytes there
    rep.case("deep", 64, 4, f"simlemma deep run, {steps:,} steps, CFN", (wall, wall), steps,
             f"peak RSS {peak_mb:,.0f} MB ({how})")  # fmt: skip
    rep.target(f"peak memory of a {steps:,}-step DQN + CFN run < "
               f"{TARGETS['deep_peak_mb']:,.0f} MB", f"{peak_mb:,.0f} MB",
               peak_mb < TARGETS["deep_peak_mb"], quick)  # fmt: skip


def run(rep: Any, quick: bool, k: int) -> None:
    """Add the deep layer's cases and targets to the report ``rep`` (needs torch)."""
    k = max(1, min(k, 3 if quick else 5))
    _loop_speed(rep, quick, k)
    _knownness(rep, quick, k)
    _memory(rep, quick)
