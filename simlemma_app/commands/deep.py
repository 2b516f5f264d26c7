"""``simlemma deep run``: one DQN configuration of the deep-RL layer, to a JSON record.

Needs torch (``pip install -e ".[deep]"``, the CPU wheel ``torch==2.13.0``).
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
from typing import Any

from simlemma_app._format import sig
from simlemma_app.cli import UsageError, output_dir, resume_note

HELP = """\
rules (the target of every update; thesis Eq. 2.5, 2.7, 5.1-5.3, 6.4-6.5):
  plain   r + gamma V(s')
  bbe     r + kappa B(s, a) + gamma V(s')                       (the bonus added at terminals too)
  vmi     r + gamma (w V_MAX + (1 - w) V(s')), w = clip(kappa B / (gamma V_MAX), 0, 1)
  doie    r + gamma max_a' Q+(s', a'), Q+ = k Q + (1 - k) V_MAX  (k the knownness; acting in Q+)
  --clip clips every target at V_MAX (chapter 6, footnote 3).

novelty modules: cfn (coin-flip network, ch. 3), rnd (random network distillation),
counts (discretised counts, OPIQ), exact-counts (one-hot inputs), knownness (ch. 5 cover).
environments: visual-gridworld, point-maze, riverswim, sixarms, combolock, gridworld,
mountaincar; or any registered gymnasium id with Discrete actions and Box observations:
CartPole-v1, simlemma/VisualGridworld-v0 (and the package's other simlemma/ ids),
MiniGrid-Empty-5x5-v0 (with minigrid installed: pip install -e ".[minigrid]"; seen through
its flattened 7x7x3 image), module:id. Only the package's own environments know their V_MAX:
on any other gymnasium id, rules vmi and doie and --clip need --v-max. CartPole gets
short-run defaults (a 120-84 network, lr 1e-3, learning from step 500, epsilon over half the
steps; deep.gym_ids.PRESETS).

The record (config, per-episode returns, losses, the largest max_a Q / V_MAX seen, bonus
statistics) is written atomically to OUT/<env>__<rule>__<novelty>__kappa<K>__seed<S>.json;
wall-clock timings go to a separate .timing.json, so the same command twice gives
byte-identical records.
"""


def _positive_int(text: str) -> int:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}") from None
    if not math.isfinite(value) or value != int(value) or value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return int(value)


def _nonneg_int(text: str) -> int:
    if text.strip() in ("0", "0.0"):
        return 0
    return _positive_int(text)


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return value


def _option(text: str) -> tuple[str, Any]:
    """``KEY=VALUE`` with VALUE a JSON literal (number, true/false, list) or else a string."""
    key, sep, value = text.partition("=")
    if not sep or not key.strip().isidentifier():
        raise argparse.ArgumentTypeError(f"must be KEY=VALUE, got {text!r}")
    try:
        parsed = json.loads(value)
    except ValueError:
        parsed = value
    if isinstance(parsed, float) and not math.isfinite(parsed):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return key.strip(), parsed


def cmd_run(args: argparse.Namespace) -> int:
    if importlib.util.find_spec("torch") is None:
        raise UsageError('needs torch: pip install -e ".[deep]" (the CPU wheel torch==2.13.0)')
    from deep.dqn import DQNConfig, check_config

    if args.agent != "dqn":
        raise UsageError(f"--agent {args.agent!r}: the only agent is 'dqn'")
    from deep.envs import make_env
    from deep.gym_ids import available, check_v_max, is_builtin, preset

    kw: dict[str, Any] = dict(
        env=args.env, rule=args.rule, novelty=args.novelty, kappa=args.kappa, clip=args.clip,
        vmi_terminal=args.vmi_terminal, steps=args.steps, seed=args.seed,
        double=not args.no_double, v_max=args.v_max,
    )  # fmt: skip
    presets = preset(args.env, args.steps)
    kw.update(presets)  # the options given explicitly go on top
    for name in ("gamma", "learning_starts", "batch_size", "buffer_size"):
        value = getattr(args, name)
        if value is not None:
            kw[name] = value
    if args.novelty_arg:
        if args.novelty is None:
            raise UsageError("--novelty-arg needs --novelty")
        kw["novelty_kwargs"] = dict(args.novelty_arg)
    if args.env_arg:
        kw["env_kwargs"] = dict(args.env_arg)
    # A gymnasium id is a deep.envs name for the length of the run (checked: one line if not).
    with available(args.env, env_kwargs=kw.get("env_kwargs"), argument="--env"):
        config = check_config(DQNConfig(**kw))  # before the progress bar: errors are one line
        check_v_max(config.env, config.rule, config.clip, config.v_max, argument="--v-max",
                    env_kwargs=config.env_kwargs)  # fmt: skip
        probe = make_env(config.env, **config.env_kwargs)  # the options' values, before the bar
        probe.close()
        bounded = (config.v_max is not None or is_builtin(config.env)
                   or callable(getattr(probe, "v_max", None)))  # fmt: skip
        return _train(args, config, bounded=bounded, preset=bool(presets))


def _train(args: argparse.Namespace, config: Any, *, bounded: bool, preset: bool) -> int:
    """Train the checked ``config`` (its environment available) and print what it measured:
    ``max Q / V_MAX`` when a V_MAX is known (``bounded``), ``max Q`` otherwise."""
    from deep.run import run

    if args.out is not None:
        output_dir(args.out, "--out")  # before training, not after
    resume_note(args, "no record was written (a run does not resume: start it again)")
    bar = None
    if not args.no_progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=args.steps, desc=f"deep {args.rule} on {args.env}", unit="step")

    def progress(done: int) -> None:
        if bar is not None:
            bar.n = done
            bar.refresh()

    try:
        record, timings = run(config, out=args.out, progress=progress)
    finally:
        if bar is not None:
            bar.close()
    ret = record.episode_returns
    tail = ret[-10:]
    mean_tail = (f"mean return of the last {len(tail)} {sig(sum(tail) / len(tail))}" if tail
                 else "no episode finished, so no mean return")  # fmt: skip
    print(
        f"requested: {args.env}, rule {args.rule}, novelty {args.novelty or 'none'}, "
        f"kappa {args.kappa!r}{', clipped' if args.clip else ''}, seed {args.seed}, "
        f"{args.steps:,} steps   (as given)"
    )
    if preset:
        print(f"defaults:  the short-run preset of {args.env} (deep.gym_ids.PRESETS) under the "
              f"options given")  # fmt: skip
    if bounded:
        q = f"max Q / V_MAX {sig(record.max_q_over_v_max)}"
    else:  # the ratio to dqn's nominal 1 / (1 - gamma) would read as a bound: show max Q
        q = f"max Q {sig(record.max_q_over_v_max * record.v_max)} (no V_MAX known)"
    print(f"measured:  {len(ret)} episodes, {mean_tail}, {q}, "
          f"bonus mean {sig(record.bonus_mean)}")  # fmt: skip
    print(f"time:      {timings['total']:.1f} s ({args.steps / timings['total']:,.0f} steps/s)")
    if args.out:
        print(f"record written to {args.out}/")
    return 0


def register(sub: Any) -> None:
    """Add ``simlemma deep`` (with ``run``) to the sub-parsers of the ``simlemma`` command."""
    p = sub.add_parser(
        "deep",
        help="the deep-RL layer (DQN with the thesis's target rules and novelty modules)",
        description="The deep-RL layer: a DQN whose targets are the rules of tabular.rules.",
    )
    deep_sub = p.add_subparsers(dest="deep_command", metavar="SUBCOMMAND", required=True)
    r = deep_sub.add_parser(
        "run",
        help="train one configuration and write its record",
        description="Train one DQN configuration (a seed) and write its JSON record.",
        epilog=HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    r.add_argument("--env", default="visual-gridworld", help="environment (see below)")
    r.add_argument("--agent", default="dqn", help="agent (only 'dqn')")
    r.add_argument("--rule", default="plain", choices=("plain", "bbe", "vmi", "doie"))
    r.add_argument(
        "--novelty", choices=("cfn", "rnd", "counts", "exact-counts", "knownness"),
        help="novelty module (required by bbe, vmi and doie)",
    )  # fmt: skip
    r.add_argument("--kappa", type=_finite, default=0.0, help="bonus scale kappa >= 0")
    r.add_argument("--steps", type=_positive_int, default=10_000, help="environment steps")
    r.add_argument("--seed", type=_nonneg_int, default=0, help="seed >= 0")
    r.add_argument("--clip", action="store_true", help="clip targets at V_MAX")
    r.add_argument("--vmi-terminal", choices=["eq-6.3", "no-optimism"], default="eq-6.3",
                   help="rule vmi at terminal transitions: r + gamma w V_MAX (Eq. 6.3 with the "
                        "terminal state worth 0, default) or r")  # fmt: skip
    r.add_argument("--no-double", action="store_true", help="plain (not double) DQN targets")
    r.add_argument("--gamma", type=_finite, help="discount in [0, 1) (default 0.99)")
    r.add_argument("--v-max", type=_finite, help="V_MAX > 0 (default: the environment's own; "
                   "needed by vmi, doie and --clip on a gymnasium id)")  # fmt: skip
    r.add_argument("--learning-starts", type=_nonneg_int, help="steps before learning")
    r.add_argument("--batch-size", type=_positive_int, help="minibatch size (default 64)")
    r.add_argument("--buffer-size", type=_positive_int, help="replay capacity (default 1e5)")
    r.add_argument("--novelty-arg", type=_option, action="append", metavar="KEY=VALUE",
                   help="an option of the novelty module (repeatable), e.g. d0=0.2")
    r.add_argument("--env-arg", type=_option, action="append", metavar="KEY=VALUE",
                   help="an option of the environment (repeatable), e.g. size=6")
    r.add_argument("--out", help="directory for the JSON record")
    r.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    r.set_defaults(func=cmd_run)
