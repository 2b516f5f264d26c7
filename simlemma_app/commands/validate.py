"""``simlemma validate NAME``: one small deep-RL validation experiment of the thesis's claims.

Runs the experiment's configurations and seeds through the shared sweep runner (joblib locally,
or a dask cluster with ``--backend dask``), one atomic record per configuration and seed, so a
killed run resumes and ends byte-identical to an uninterrupted one; then writes the summary
(every measured quantity and its verdict), the CSV and the figure, and prints the verdicts
with their numbers.
"""

from __future__ import annotations

import argparse
import importlib.util
from typing import Any

from simlemma_app._format import nested, table
from simlemma_app.cli import UsageError, output_dir, resume_note

HELP = """\
experiments (deep.validate; thesis chapters 3, 5, 6):
  cfn-counts      CFN's bonus against the true 1/sqrt(N(s)) on the visual gridworld, with its
                  ablations and RND (Fig. 3.2, 3.3, A.3, A.4)
  vmi-vs-bbe      VMI against BBE over two decades and more of bonus scales kappa, clipping
                  off and on, with exact counts and CFN (Fig. 6.1)
  doie-coverage   coverage of the point maze by DOIE, epsilon-greedy and a bonus method, and
                  the cover radius's effect (Fig. 5.3-5.5)
  fitted-q        the DQN on a one-hot MDP with frozen counts against the tabular optimistic
                  backup of the same rule (the bridge between the two halves)

Each states the thesis's claim, the pass criterion and why it is fair at this scale; the
verdict ("reproduced at small scale", "not reproduced at small scale", or "inconclusive at
small scale" when a test's interval straddles its criterion) is computed from the
records. Output (default results/validate/NAME/PROFILE): records/*.json, summary.json,
NAME.csv, NAME.png. --backend dask runs on a dask.distributed cluster: --scheduler
tcp://HOST:8786 (start one with `dask scheduler` and `dask worker tcp://HOST:8786
--nthreads 1` on each machine); the records are the same as a local run's.
"""


def _positive_int(text: str) -> int:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}") from None
    if not value == value or value in (float("inf"), float("-inf")) or value != int(value) or (
        value < 1
    ):
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return int(value)


def _jobs(text: str) -> int:
    if text.strip() == "-1":
        return -1
    return _positive_int(text)


def print_summary(summary: dict[str, Any]) -> None:
    """The verdicts, one block each, with the numbers that decided them: one measured quantity
    a line, names aligned, every number to 4 significant digits (lists and dicts too)."""
    print(f"{summary['title']} ({summary['profile']} profile, {summary['seeds']} seed(s), "
          f"{summary['runs']} runs)")  # fmt: skip
    for v in summary["verdicts"]:
        print(f"  {v['verdict'].upper()}: {v['claim']} [{v['reference']}]")
        print(f"    criterion: {v['criterion']}")
        print("    measured:")
        rows = [[k, _fmt(x)] for k, x in v["numbers"].items()]
        if rows:
            print("\n".join(table(["", ""], rows, align="ll", indent="      ").splitlines()[1:]))


def _fmt(x: Any) -> str:
    return nested(x, 4)


def cmd_validate(args: argparse.Namespace) -> int:
    if importlib.util.find_spec("torch") is None:
        raise UsageError('needs torch: pip install -e ".[deep]" (the CPU wheel torch==2.13.0)')
    from deep.validate import missing, names
    from deep.validate.runner import default_out, validate

    if args.name not in names():
        raise UsageError(f"NAME {args.name!r} is not one of {names()}")
    if missing(args.name) is not None:
        raise UsageError(f"{args.name} {missing(args.name)}")
    if args.backend != "dask" and args.scheduler is not None:
        raise UsageError("--scheduler needs --backend dask")
    out = args.out if args.out is not None else str(default_out(args.name, args.profile))
    output_dir(out, "--out")  # before any run
    resume_note(args, f"finished runs are kept in {out}/: the same command continues where it "
                "stopped")
    client = None
    if args.backend == "dask":  # connect before the progress bar: an error is one line
        from tabular.sweep import dask_client

        client, _ = dask_client(None, args.scheduler)
    bar = None
    if not args.no_progress:
        from tqdm.auto import tqdm

        bar = tqdm(desc=f"validate {args.name} ({args.profile})", unit="run")

    def progress(done: int, total: int) -> None:
        if bar is not None:
            bar.total = total
            bar.n = done
            bar.refresh()

    try:
        res = validate(args.name, args.profile, seeds=args.seeds, out=out, jobs=args.jobs,
                       backend=args.backend, client=client,
                       progress=progress)  # fmt: skip
    finally:
        if bar is not None:
            bar.close()
        if client is not None and args.scheduler is not None:
            client.close()
    print_summary(res.summary)
    if not args.no_figure:
        from simlemma_app.figures.validation import write_validation_figure

        path = write_validation_figure(args.name, res.out)
        print(f"figure written to {path}")
    if res.removed:
        print(f"{res.removed} stored record(s) were produced by other training code: removed "
              "and computed again")  # fmt: skip
    print(f"{res.ran} run(s) computed, {res.loaded} loaded; records, code.json, summary.json "
          f"and {args.name}.csv in {out}/")  # fmt: skip
    return 0


def register(sub: Any) -> None:
    """Add ``simlemma validate`` to the sub-parsers of the ``simlemma`` command."""
    p = sub.add_parser(
        "validate",
        help="run one small deep-RL validation experiment of the thesis's claims",
        description=__doc__.replace("``", "'"),  # plain text for --help
        epilog=HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("name", metavar="NAME",
                   help="cfn-counts, vmi-vs-bbe, doie-coverage, fitted-q, deep-sea")
    p.add_argument("--profile", choices=("quick", "full"), default="quick",
                   help="quick (CI-sized, minutes) or full (the README's table)")  # fmt: skip
    p.add_argument("--seeds", type=_positive_int, help="seeds per configuration")
    p.add_argument("--out", help="output directory (default results/validate/NAME/PROFILE)")
    p.add_argument("--jobs", type=_jobs, default=1, help="local worker processes (-1: all)")
    p.add_argument("--backend", choices=("loky", "dask"), default="loky",
                   help="loky (local processes) or dask (a dask.distributed cluster)")
    p.add_argument("--scheduler", metavar="ADDR", help="dask scheduler address (tcp://...)")
    p.add_argument("--no-figure", action="store_true", help="skip the figure")
    p.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    p.set_defaults(func=cmd_validate)
