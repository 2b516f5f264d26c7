"""``simlemma explore``: run exploration agents on a hard-exploration MDP and report exact metrics.

Writes, in ``--out``: one JSON record per (agent, seed) (written atomically, so an interrupted
run resumes where it stopped), ``summary.csv``, ``summary.json``, ``runs.csv`` and
``learning_curves.png``; prints the summary table.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

from simlemma_app._format import fixed, markdown_table, sig
from simlemma_app.cli import UsageError, output_dir, output_file, resume_note
from tabular.sweep import atomic_target

HELP = """\
numbers:
  --steps T      length of the single continuing trajectory of every run (S&L 2008 used 5000)
  --seeds N      runs per agent, seeds 0 .. N-1; the table reports mean +- standard error
                 (sample standard deviation / sqrt(N))
  --jobs J       parallel worker processes (joblib; -1 = all cores); results do not depend on J
  --epsilon E    accuracy of the PAC sample complexity in value units: a step t counts when
                 V^pi_t(s_t) < V*(s_t) - E (thesis Sec. 2.2.1); default 0.1 * max_s V*(s)
  --replan K     MBIE, MBIE-EB, VMI and R-max re-plan after every K-th step (default 1);
                 'doubling' re-plans when a pair's count has doubled; UCRL2 always uses its
                 own doubling episodes, Q-learning never plans

metrics (exact, from the true model and discount gamma of the environment):
  reward   cumulative reward sum_t r_t of the run
  sc       PAC sample complexity: number of steps whose policy is not E-optimal from s_t
  regret   value regret sum_t (V*(s_t) - V^pi_t(s_t))
  oracle   expected cumulative reward of the optimal policy over the same T steps from the
           start distribution (state distribution propagated exactly, no sampling)

environments: riverswim, sixarms (Strehl & Littman 2008, gamma 0.95), combolock (thesis
Fig. 2.2, n = 10), gridworld (sparse goal, slip 0.1).
agents: mbie, mbie-eb, vmi, rmax, ucrl2, qlearning (see tabular.agents).
"""


def _parse_replan(text: str) -> int | str:
    if text == "doubling":
        return text
    try:
        k = int(text)
    except ValueError:
        msg = f"must be a positive integer or 'doubling', got {text!r}"
        raise argparse.ArgumentTypeError(msg) from None
    if k < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {k}")
    return k


def _decimals(values: list[float], digits: int = 4) -> int:
    """Decimals that give the largest magnitude of a column ``digits`` significant digits
    (0 for numbers of ``digits`` digits or more): one fixed format for the whole column."""
    finite = [abs(v) for v in values if math.isfinite(v)]
    top = max(finite, default=0.0)
    if top == 0.0 or all(v == int(v) for v in finite):  # counts: no decimals
        return 0
    return max(0, min(6, digits - 1 - math.floor(math.log10(top))))


def format_table(rows: list[dict]) -> str:
    """The summary rows as a Markdown table (mean ± standard error), its cells padded so that
    the columns line up; each column has one number of decimals, for its means and errors
    (4 significant digits of its largest mean)."""
    metrics = ("cumulative_reward", "sample_complexity", "regret")
    oracle = [rows[0]["oracle_reward"]] if rows else []
    columns = []
    for key in metrics:
        values = [r[f"{key}_{part}"] for r in rows for part in ("mean", "se")]
        d = _decimals(values + (oracle if key == "cumulative_reward" else []))

        def num(x: float, d: int = d) -> str:
            return fixed(x, d, thousands=True)

        columns.append([f"{num(r[f'{key}_mean'])} ± {num(r[f'{key}_se'])}" for r in rows])
        if key == "cumulative_reward":
            oracle_cell = num(oracle[0]) if rows else ""
    body = [[r["agent"], str(r["n"]), *(c[i] for c in columns)] for i, r in enumerate(rows)]
    if rows:
        body.append(["oracle (expected)", "-", oracle_cell, "0", "0"])
    head = ["agent", "seeds", "cumulative reward", "sample complexity", "value regret"]
    return markdown_table(head, body, align="lrrrr")


def _savefig_atomic(fig, path: Path) -> None:
    """``fig`` as a PNG at ``path``: a temporary file beside it, then ``os.replace``."""
    with atomic_target(path) as tmp:
        fig.savefig(tmp, format="png", dpi=120)


def cmd_explore(args: argparse.Namespace) -> int:
    from tabular import agents as ag
    from tabular import envs
    from tabular import explore as ex
    from tabular.sweep import write_atomic

    if args.env not in envs.ENVIRONMENTS:
        raise UsageError(f"--env {args.env!r} is not one of {sorted(envs.ENVIRONMENTS)}")
    names = [a.strip() for a in args.agents.split(",")]
    if not all(names):
        raise UsageError(f"--agents {args.agents!r} has an empty item: give agent names "
                         "separated by commas")  # fmt: skip
    if not names:
        raise UsageError("--agents must name at least one agent")
    bad = [a for a in names if a not in ag.AGENTS]
    if bad:
        raise UsageError(f"--agents: {bad} not among {sorted(ag.AGENTS)}")
    if args.steps < 1:
        raise UsageError(f"--steps must be >= 1, got {args.steps}")
    if args.seeds < 1:
        raise UsageError(f"--seeds must be >= 1, got {args.seeds}")
    if args.jobs == 0 or args.jobs < -1:
        raise UsageError(f"--jobs must be a positive integer or -1, got {args.jobs}")
    if args.scheduler is not None and args.backend != "dask":
        raise UsageError("--scheduler needs --backend dask")
    if args.epsilon is not None and args.epsilon < 0:
        raise UsageError(f"--epsilon must be >= 0, got {args.epsilon}")
    out = output_dir(args.out or f"explore-{args.env}-{args.steps}", "--out")
    resume_note(args, f"finished runs are kept in {out}/: the same command continues where it "
                "stopped")
    if args.timings:
        output_file(args.timings, "--timings")
    t0 = time.perf_counter()
    res = ex.sweep(
        args.env,
        names,
        args.seeds,
        args.steps,
        out=out,
        n_jobs=args.jobs,
        epsilon=args.epsilon,
        replan=args.replan,
        progress=not args.no_progress,
        backend=args.backend,
        scheduler=args.scheduler,
    )
    if args.timings:
        write_atomic(args.timings, json.dumps(res.timings, indent=1, sort_keys=True) + "\n")
    elapsed = time.perf_counter() - t0
    rows = ex.summarize(res.records)
    write_atomic(out / "summary.csv", ex.summary_csv(rows))
    write_atomic(out / "runs.csv", ex.runs_csv(res.records))
    write_atomic(out / "summary.json", json.dumps(rows, indent=1))
    fig = ex.plot_learning_curves(
        ex.learning_curves(res.records), title=f"{args.env}, {args.seeds} seeds"
    )
    _savefig_atomic(fig, out / "learning_curves.png")
    print(format_table(rows))
    eps = (f"epsilon={args.epsilon!r} (as given)" if args.epsilon is not None else
           f"epsilon={sig(rows[0]['epsilon'])} (default: 0.1 max_s V*(s))")  # fmt: skip
    print(
        f"\n{args.env}: steps={args.steps}, seeds={args.seeds}, {eps}; "
        f"{res.ran} runs computed, {res.loaded} loaded from {out}/ ({elapsed:.1f} s)"
    )
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "explore",
        help="exploration agents on RiverSwim, SixArms, ... with exact metrics",
        description="Run exploration agents (seeds in parallel, resumable) on a hard-exploration "
        "MDP and report cumulative reward, PAC sample complexity and value regret, computed "
        "exactly from the true model, next to the optimal policy's expected reward.",
        epilog=HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--env", default="riverswim", help="environment (default riverswim)")
    p.add_argument(
        "--agents",
        default="mbie,mbie-eb,vmi,rmax,ucrl2,qlearning",
        help="comma-separated agents (default all six)",
    )
    p.add_argument("--steps", type=int, default=5000, help="steps per run T >= 1 (default 5000)")
    p.add_argument("--seeds", type=int, default=20, help="seeds per agent N >= 1 (default 20)")
    p.add_argument("--jobs", type=int, default=1, help="parallel workers (default 1; -1 = all)")
    p.add_argument("--out", help="output directory (default explore-ENV-STEPS)")
    p.add_argument("--epsilon", type=float, help="sample-complexity accuracy E >= 0")
    p.add_argument("--replan", type=_parse_replan, help="re-plan every K steps or 'doubling'")
    p.add_argument("--backend", choices=("loky", "dask"), default="loky",
                   help="loky (local processes, default) or dask (a dask.distributed cluster)")
    p.add_argument("--scheduler", metavar="ADDR",
                   help="dask scheduler address, e.g. tcp://host:8786 (with --backend dask)")
    p.add_argument("--timings", metavar="FILE",
                   help="write the wall-clock seconds of the runs computed now to FILE (JSON); "
                        "the records never hold times")
    p.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    p.set_defaults(func=cmd_explore)
