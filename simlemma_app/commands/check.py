"""``simlemma check``: run the claims ledger of :mod:`proofs_check`."""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

#: The committed full report: ``check`` compares a run of every claim with it and never writes
#: it unless ``--report`` names it (``simlemma paper`` regenerates it with report.md/.tex).
DEFAULT_REPORT = "paper/claims.md"


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "check",
        help="run the claims ledger (every mathematical claim of the thesis)",
        description="Run every check of the claims ledger (proofs_check): symbolic (sympy), "
        "property-based, adversarial worst-case search, Monte Carlo, proof-step audits and "
        "proof chains (each printed line a step discharged by z3 or sympy). Each status has a "
        "basis: 'proved' when a proof chain of the claim, and every proof it cites, was "
        "discharged step by step; 'tested' otherwise (a tested claim reads 'holds (tested)', "
        "never a bare 'holds'). "
        "Prints a table (id, thesis reference, status, basis, evidence; no cell is cut), "
        "one line per reason a claim is not checkable here, one line saying where the measured "
        "evidence came from (records, profile, code fingerprint, machine), a summary line and "
        "the coverage of the thesis's numbered equations by the whole ledger (an entry covers "
        "the equations its reference cites; definitions have entries with the status "
        "'definition', whose checks compare the implementing code with the printed formula), "
        "and exits 1 when a claim does not earn its recorded status. "
        "Measured claims read the committed full-profile validation records "
        "(results/validate/<experiment>/full/summary.json, 10 seeds) when the code that "
        "trained them is the current code: no torch and no training needed. Otherwise they are "
        "'not checkable here', with the reason; --train trains them instead (needs torch). "
        "Files: by default check writes nothing (with --profile full it keeps finished checks "
        "under results/ledger/, git-ignored); a run of every claim of the quick profile says "
        "whether the committed paper/claims.md agrees with it, byte for byte. --report FILE "
        "writes the report there, and the proof certificates beside it (FILE's "
        "directory/proofs/<proof>/<step>.smt2; --verify-proofs re-runs them); `simlemma "
        "paper` regenerates the committed paper/ as a whole. "
        "worst=R is the largest measured/claimed ratio over the instances tried "
        "(<= 1 for a bound that holds, 1 when attained).",
    )
    p.add_argument(
        "--profile",
        choices=("quick", "full"),
        default="quick",
        help="quick (default): about a minute with --jobs 2 on two cores (measured claims "
        "read stored records, nothing is trained); full: many more instances, about 3 min "
        "with --jobs 2",
    )
    p.add_argument(
        "--train",
        action="store_true",
        help="a measured claim whose committed full-profile records are missing or were "
        "produced by other code trains its experiment under this --profile instead of being "
        "'not checkable here' (needs torch: pip install -e '.[deep]'; deep-sea also bsuite, "
        "'.[validate]'); records go to results/validate/<experiment>/<profile> (the quick "
        "profile's are git-ignored; --profile full rewrites the committed ones)",
    )
    p.add_argument("--only", help="comma-separated claim ids (see --list)")
    p.add_argument("--list", action="store_true", help="list every claim id and its thesis "
                   "reference, then exit")
    p.add_argument("--jobs", type=int, default=1, help="parallel workers (joblib)")
    p.add_argument(
        "--backend",
        default="loky",
        help="joblib backend: loky (local processes), threading, or dask",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="with --backend dask: address of a dask.distributed scheduler (default: start a "
        "local cluster of --jobs worker processes)",
    )
    p.add_argument("--json", metavar="FILE", help="also write the full results as JSON")
    p.add_argument(
        "--report",
        metavar="FILE",
        help="write the generated report (claims.md) to FILE, and the proof certificates "
        "beside it unless --no-proofs (default: no report is written; a run of every claim "
        "compares itself with the committed paper/claims.md instead)",
    )
    p.add_argument("--no-report", action="store_true",
                   help="neither write a report nor compare with paper/claims.md")
    p.add_argument(
        "--store",
        metavar="DIR",
        help="keep each finished check in DIR and reuse it on a rerun, so a killed run resumes "
        "(default with --profile full: results/ledger/full-<code hash>; the quick profile "
        "stores nothing unless given)",
    )
    p.add_argument("--no-store", action="store_true", help="recompute every check, store none")
    p.add_argument(
        "--proofs",
        metavar="DIR",
        help="where to write the proof certificates (one SMT-LIB 2 or sympy file per step of "
        "every proof chain run, and MANIFEST.json; default: proofs/ beside --report FILE, "
        "none without it)",
    )
    p.add_argument("--no-proofs", action="store_true", help="do not write proof certificates")
    p.add_argument(
        "--verify-proofs",
        action="store_true",
        help="do not run the ledger: re-run every certificate listed in the proofs directory's "
        "MANIFEST.json through z3 (or sympy) and compare each answer with the recorded one; "
        "exits 1 on any difference, missing or changed file",
    )
    p.set_defaults(func=run)


def _verify(directory: str) -> int:
    from proofs_check.proofs.export import verify

    try:
        results = verify(directory)
    except FileNotFoundError as exc:
        from ..cli import UsageError

        raise UsageError(f"--verify-proofs: {exc}") from None
    bad = [r for r in results if not r.ok]
    by_proof: dict[str, list] = {}
    for r in results:
        by_proof.setdefault(r.file.split("/", 1)[0], []).append(r)
    for name, rs in by_proof.items():
        n_ok = sum(r.ok for r in rs)
        print(f"{name:<22} {n_ok}/{len(rs)} certificates re-checked to their recorded answers")
    for r in bad:
        print(f"MISMATCH {r.file}: recorded {r.recorded!r}, now {r.answer!r} ({r.reason})")
    print(f"{len(results) - len(bad)} of {len(results)} certificates in {directory} re-check "
          "to their recorded answers" + ("" if not bad else f"; {len(bad)} do not"))
    return 1 if bad else 0


def _compare(res, path: str) -> str:
    """One line: whether ``path`` (the committed report) is byte for byte this run's report."""
    from proofs_check.report import claims_markdown

    try:
        committed = Path(path).read_bytes()
    except OSError:
        return f"{path} is not there: `simlemma paper` (or --report {path}) writes it"
    now = claims_markdown(res).encode()
    if committed == now:
        return f"{path} is this run's report, byte for byte (left untouched)"
    old, new = committed.decode(errors="replace").splitlines(), now.decode().splitlines()
    first = next((i for i, (a, b) in enumerate(zip(old, new, strict=False)) if a != b),
                 min(len(old), len(new)))  # fmt: skip
    return (f"{path} differs from this run's report (first at line {first + 1}): left "
            f"untouched; `simlemma paper` regenerates it (or --report {path})")


def run(args: argparse.Namespace) -> int:
    from proofs_check.ledger import PROFILES, REGISTRY, all_claims
    from proofs_check.report import (
        coverage_line,
        measured_source_line,
        summary_line,
        table,
        unchecked_lines,
        write_claims_md,
    )
    from proofs_check.runner import default_store, run_ledger
    from tabular.sweep import write_atomic

    from ..cli import UsageError, names_option, output_dir, output_file, resume_note

    if args.verify_proofs:
        if args.only or args.json or args.store:
            raise UsageError("--verify-proofs re-checks certificates only; it takes --proofs DIR")
        return _verify(args.proofs or "paper/proofs")
    if args.proofs and args.no_proofs:
        raise UsageError("--proofs and --no-proofs exclude each other")
    all_claims()
    if args.list:
        for c in REGISTRY.values():
            print(f"{c.id:<22} {c.reference}")
        return 0
    only = names_option(args.only, "--only", list(REGISTRY), "claim id", "simlemma check --list")
    if args.jobs < 1:
        raise UsageError(f"--jobs must be >= 1, got {args.jobs}")
    if args.backend not in ("loky", "threading", "multiprocessing", "dask"):
        raise UsageError(
            f"--backend must be loky, threading, multiprocessing or dask, got {args.backend!r}"
        )
    if args.scheduler and args.backend != "dask":
        raise UsageError("--scheduler goes with --backend dask")
    if args.store and args.no_store:
        raise UsageError("--store and --no-store exclude each other")
    if args.train:
        import importlib.util

        if importlib.util.find_spec("torch") is None:
            raise UsageError("--train needs torch, the deep extra: pip install -e '.[deep]'")
    profile = replace(PROFILES[args.profile], train=args.train)
    store = None
    if args.store:
        store = Path(args.store)
    elif args.profile == "full" and not args.no_store:
        store = default_store(profile)
    if args.report and args.no_report:
        raise UsageError("--report and --no-report exclude each other")
    # A report, and certificates beside it, are written only where --report says: a check
    # never rewrites the committed paper/ (a fresh clone's `git status` stays clean).
    report = args.report
    # Every path is checked before the ledger runs, so a bad one costs nothing.
    if args.json:
        output_file(args.json, "--json")
    if report is not None:
        output_file(report, "--report")
    proofs_dir = None
    if args.proofs or (report is not None and not args.no_proofs):
        # beside the report by default: paper/claims.md -> paper/proofs
        proofs_dir = Path(args.proofs or Path(report).parent / "proofs")
        output_dir(proofs_dir, "--proofs")
    if store is not None:
        output_dir(store, "--store")
        resume_note(args, f"finished checks are kept in {store}/: the same command continues "
                    "where it stopped; no report was written")
    else:
        resume_note(args, "no report was written (--store DIR keeps finished checks, so that "
                    "a rerun continues)")
    if args.backend == "dask":
        try:
            from dask.distributed import Client
        except ImportError as exc:
            raise UsageError(
                "--backend dask needs dask.distributed: pip install 'simlemma[dask]'"
            ) from exc
        from tabular.sweep import dask_client

        client = (
            dask_client(None, args.scheduler)[0]
            if args.scheduler
            else Client(n_workers=args.jobs, threads_per_worker=1, dashboard_address=None)
        )
        try:
            res = run_ledger(profile, only=only, jobs=args.jobs, backend="dask",
                             store=store)  # fmt: skip
        finally:
            client.close()
    else:
        res = run_ledger(
            profile,
            only=only,
            jobs=args.jobs,
            backend=args.backend,
            progress=args.jobs == 1,
            store=store,
        )
    print(table(res))
    for line in unchecked_lines(res):
        print(line)
    source = measured_source_line(res)
    if source:
        print(source)
    print(summary_line(res))
    if coverage_line(res):
        print(coverage_line(res))
    if report is not None:
        print(f"wrote {write_claims_md(res, report)}")
    elif only and not args.no_report:
        print(f"--only checked {len(only)} of {len(REGISTRY)} claims: {DEFAULT_REPORT} is left "
              "as it is (--report FILE writes this subset's report)")
    elif not args.no_report and args.profile == "quick":  # the committed report's profile
        print(_compare(res, DEFAULT_REPORT))
    if proofs_dir is not None:
        from proofs_check.proofs.export import export

        files = export(res, proofs_dir)
        if files:
            print(f"wrote {len(files)} proof certificates under {proofs_dir}")
    if args.json:
        path = Path(args.json)
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, json.dumps(res.to_dict(), indent=2, default=str))
    return 1 if res.failed else 0
