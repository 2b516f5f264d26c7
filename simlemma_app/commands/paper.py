"""``simlemma paper``: build ``paper/`` (report.md, report.tex, claims.md) from the ledger."""

from __future__ import annotations

import argparse
import shutil
import sys


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "paper",
        help="build the generated paper (report.md, report.tex, claims.md) from the ledger",
        description="Regenerate the figures (unless --no-figures), run the claims ledger, and "
        "write OUT/report.md and OUT/report.tex (per thesis chapter and section: each claim in "
        "our words, its earned status and evidence, its figure; then the errata with their "
        "corrected statements, the results beyond the thesis, and a summary table) and "
        "OUT/claims.md. Generated files are deterministic: building twice gives identical "
        "files. Exits 1 when a claim does not earn its recorded status (the paper is still "
        "written).",
    )
    p.add_argument(
        "--profile",
        choices=("quick", "full"),
        default="quick",
        help="ledger profile: quick (default) or full",
    )
    p.add_argument("--jobs", type=int, default=1, help="parallel workers of the ledger (joblib)")
    p.add_argument("--only", help="comma-separated claim ids (default: every claim)")
    p.add_argument("--out", default="paper", help="output directory (default: paper)")
    p.add_argument("--figures", default="figures", help="figures directory (default: figures)")
    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--no-figures",
        action="store_true",
        help="do not regenerate figures; use the files already in the figures directory",
    )
    g.add_argument(
        "--figures-only",
        metavar="NAMES",
        help="regenerate only these comma-separated figures (simlemma_app.figures.FIGURES names)",
    )
    p.add_argument(
        "--pdf",
        action="store_true",
        help="also compile report.tex with pdflatex, when pdflatex is on PATH",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from proofs_check.ledger import REGISTRY, all_claims

    from .. import paper
    from ..cli import UsageError, names_option, output_dir

    if args.jobs < 1:
        raise UsageError(f"--jobs must be >= 1, got {args.jobs}")
    all_claims()
    only = names_option(args.only, "--only", list(REGISTRY), "claim id",
                        "simlemma check --list")
    figures_only = None
    if args.figures_only is not None:
        from .. import figures

        figures_only = names_option(args.figures_only, "--figures-only",
                                    list(figures.FIGURES), "figure name",
                                    "simlemma figures --help")
    output_dir(args.out, "--out")  # before the figures and the ledger run, not after
    if not args.no_figures:
        output_dir(args.figures, "--figures")
    if args.pdf and shutil.which("pdflatex") is None:
        print(
            "simlemma paper: pdflatex is not available on PATH; report.pdf will not be built",
            file=sys.stderr,
        )
    res, files = paper.build_paper(
        args.profile,
        only=only,
        jobs=args.jobs,
        out_dir=args.out,
        figures_dir=args.figures,
        regenerate_figures=not args.no_figures,
        figures_only=figures_only,
        pdf=False,
        progress=args.jobs == 1 and sys.stderr.isatty(),
    )
    for path in (files.markdown, files.latex, files.claims):
        print(f"wrote {path}")
    if args.pdf and shutil.which("pdflatex") is not None:
        try:
            print(f"wrote {paper.compile_pdf(files.latex)}")
        except RuntimeError as exc:
            print(f"simlemma paper: {exc}", file=sys.stderr)
            return 1
    return 1 if res.failed else 0
