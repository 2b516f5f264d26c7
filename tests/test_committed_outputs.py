"""The committed outputs are the code's: the report (paper/claims.md, report.md, report.tex, the
proof certificates under paper/proofs) and the figures (figures/*.png) regenerate, byte for
byte, from the code and the committed validation records; the committed validation summaries
are the summaries of their records; and the measured claims get their statuses from those
records without torch.

A failure names the files that differ: regenerate them with ``simlemma paper --jobs 2`` (the
figures too; ``--no-figures`` keeps them) and commit the result, or, for a summary, rerun
``simlemma validate <name> --profile full``.
"""

from __future__ import annotations

import filecmp
import json
import math
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from proofs_check.ledger import MEASURED_STATUSES, REGISTRY, all_claims
from simlemma_app import paper

ROOT = Path(__file__).resolve().parents[1]
PAPER_FILES = ("claims.md", "report.md", "report.tex")


def _committed_figures() -> list[str]:
    return sorted(p.stem for p in (ROOT / "figures").glob("*.png"))


def _differing(ours: Path, committed: Path, pattern: str) -> list[str]:
    """Files matching ``pattern`` under ``committed`` that ``ours`` lacks or has other bytes
    of, and files ``ours`` has that ``committed`` lacks, relative to ``committed``."""
    theirs = {p.relative_to(committed) for p in committed.glob(pattern) if p.is_file()}
    mine = {p.relative_to(ours) for p in ours.glob(pattern) if p.is_file()}
    diff = [str(r) for r in sorted(theirs & mine)
            if not filecmp.cmp(ours / r, committed / r, shallow=False)]  # fmt: skip
    diff += [f"{r} (not regenerated)" for r in sorted(theirs - mine)]
    diff += [f"{r} (not committed)" for r in sorted(mine - theirs)]
    return diff


@pytest.fixture(scope="module")
def regenerated(tmp_path_factory):
    """The report and the committed figures, rebuilt from the code into a temporary tree:
    the figures (PNG) in a second process while the ledger runs here (two workers), which
    keeps the wall time near the larger of the two."""
    pytest.importorskip("torch")  # the validate-* figures are drawn from the records
    all_claims()
    tmp = tmp_path_factory.mktemp("regenerated")
    figures_dir, out_dir = tmp / "figures", tmp / "paper"
    names = _committed_figures()
    env = {k: v for k, v in os.environ.items() if k != "SIMLEMMA_RESULTS"}
    env["MPLBACKEND"] = "Agg"
    code = ("import sys; from simlemma_app.figures import write_figures; "
            "write_figures(sys.argv[1], only=sys.argv[2].split(','), formats=('png', 'pdf'))")
    figs = subprocess.Popen([sys.executable, "-c", code, str(figures_dir), ",".join(names)],
                            cwd=ROOT, env=env, stderr=subprocess.PIPE, text=True)  # fmt: skip
    old_cwd, old_results = Path.cwd(), os.environ.pop("SIMLEMMA_RESULTS", None)
    os.chdir(ROOT)  # evidence names the records relative to the working directory
    try:
        from proofs_check.runner import run_ledger

        res = run_ledger("quick", jobs=2)
    finally:
        os.chdir(old_cwd)
        if old_results is not None:
            os.environ["SIMLEMMA_RESULTS"] = old_results
    _, err = figs.communicate(timeout=900)
    assert figs.returncode == 0, f"the figures did not build: {err[-2000:]}"
    paper.write_paper(res, out_dir, figures_dir)
    return out_dir, figures_dir


#: A number printed as rounding noise (``4.4e-16``, ``2.1e-09``): its digits depend on the CPU
#: and the libraries' kernels, not on the code.
NOISE = re.compile(r"\d(\.\d+)?e-(09|[1-9]\d)")


def _noise_only(ours: str, committed: str) -> bool:
    """Whether two texts differ only in rounding-noise numbers (:data:`NOISE`)."""
    return NOISE.sub("noise", ours) == NOISE.sub("noise", committed)


def test_the_committed_report_is_regenerated_byte_for_byte(regenerated):
    out_dir, _ = regenerated
    differ = [f if not _noise_only((out_dir / f).read_text(), (ROOT / "paper" / f).read_text())
              else f"{f} (only in rounding-noise numbers such as 2.1e-09: another CPU or "
              "library kernel gives other last digits; regenerate on this machine)"
              for f in PAPER_FILES
              if (out_dir / f).read_bytes() != (ROOT / "paper" / f).read_bytes()]  # fmt: skip
    differ += [f"proofs/{f}" for f in _differing(out_dir / "proofs", ROOT / "paper" / "proofs",
                                                 "**/*")]  # fmt: skip
    assert not differ, (
        f"paper/ is not what the code and the committed records give; these differ: {differ} "
        "(regenerate: simlemma paper --no-figures --jobs 2)"
    )


def test_the_committed_figures_are_regenerated_byte_for_byte(regenerated):
    _, figures_dir = regenerated
    differ = _differing(figures_dir, ROOT / "figures", "*.png")
    differ += _differing(figures_dir, ROOT / "figures", "*.pdf")
    assert not differ, (
        f"figures/ is not what the code and the committed records give; these differ: {differ} "
        "(regenerate: simlemma figures; bytes also depend on the matplotlib and FreeType "
        "versions)"
    )


def test_every_figure_this_installation_draws_is_committed():
    # the byte-for-byte test above covers what is committed: nothing may escape it
    from simlemma_app import figures as fg

    drawable = [n for n in fg.FIGURES if fg._available(n)]
    missing = [n for n in drawable
               if not ((ROOT / "figures" / f"{n}.png").is_file()
                       and (ROOT / "figures" / f"{n}.pdf").is_file())]  # fmt: skip
    assert not missing, f"figures not committed (simlemma figures --only ...): {missing}"


def _close(a, b, path="") -> list[str]:
    """Where two JSON values differ beyond floating-point noise (relative 1e-9)."""
    if isinstance(a, float) and isinstance(b, float):
        return [] if math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12) else [path]
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) != set(b):
            return [f"{path} (keys)"]
        return [d for k in a for d in _close(a[k], b[k], f"{path}/{k}")]
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{path} (length)"]
        return [d for i, (x, y) in enumerate(zip(a, b, strict=True))
                for d in _close(x, y, f"{path}[{i}]")]  # fmt: skip
    return [] if a == b else [path]


def test_the_committed_summaries_are_the_summaries_of_their_records():
    """The measured claims read summary.json without recomputing it (no torch); here it is
    recomputed from the records (:func:`deep.validate.runner.stored_summary`), so a change of
    the statistics (deep.validate.stats, which no record depends on) cannot leave a committed
    verdict behind. Last-digit float differences (another BLAS, another machine) are noise."""
    pytest.importorskip("torch")
    from deep.validate import missing, names, runner

    checked = []
    for name in names():
        out = ROOT / "results" / "validate" / name / "full"
        if not (out / "summary.json").is_file() or missing(name):
            continue
        stored = runner.read_summary(name, "full", out=out)
        assert stored.summary is not None, stored.reason
        recomputed = runner.stored_summary(name, "full", out=out)
        assert recomputed is not None, f"{name}: the records do not make a full sweep"
        where = _close(stored.summary, recomputed)
        assert not where, f"{out}/summary.json is not the summary of its records at {where[:5]}"
        checked.append(name)
    assert {"cfn-counts", "vmi-vs-bbe", "doie-coverage", "fitted-q"} <= set(checked)


#: Makes torch unimportable in a child process, as if it were not installed: the path finder
#: finds no ``torch`` (``importlib.util.find_spec`` returns ``None``, ``import torch`` raises
#: ModuleNotFoundError). Setting ``sys.modules["torch"] = None`` instead breaks scipy's array
#: API helpers, which probe ``sys.modules`` for torch.
NO_TORCH = textwrap.dedent("""
    import importlib.machinery as _m

    _find = _m.PathFinder.find_spec.__func__


    def _find_spec(cls, name, path=None, target=None):
        if name.split(".")[0] == "torch":
            return None
        return _find(cls, name, path, target)


    _m.PathFinder.find_spec = classmethod(_find_spec)
""")


def _without_torch(tmp_path: Path, *args: str) -> subprocess.CompletedProcess:
    (tmp_path / "sitecustomize.py").write_text(NO_TORCH)
    env = {k: v for k, v in os.environ.items() if k != "SIMLEMMA_RESULTS"}
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path), env.get("PYTHONPATH", "")])
    return subprocess.run([sys.executable, *args], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=600, check=False)  # fmt: skip


def test_every_measured_claim_gets_its_status_from_the_committed_records_without_torch(
        tmp_path):  # fmt: skip
    all_claims()
    ids = [c.id for c in REGISTRY.values() if c.measured]
    assert len(ids) >= 14
    script = textwrap.dedent(f"""
        import importlib.util, json, sys
        assert importlib.util.find_spec("torch") is None
        from proofs_check.runner import run_ledger
        res = run_ledger("quick", only={ids!r})
        assert not [m for m in sys.modules if m.split(".")[0] == "torch"]
        print(json.dumps([[c.id, c.status, [e["summary"] for e in c.evidence]]
                          for c in res.claims]))
    """)
    proc = _without_torch(tmp_path, "-c", script)
    assert proc.returncode == 0, proc.stderr[-3000:]
    got = json.loads(proc.stdout.splitlines()[-1])
    bad = [(cid, status, ev) for cid, status, ev in got if status not in MEASURED_STATUSES]
    assert not bad, f"measured claims without a status from the committed records: {bad}"
    assert [cid for cid, _, _ in got] == ids


def test_check_train_without_torch_is_one_line_and_exit_2(tmp_path):
    proc = _without_torch(tmp_path, "-m", "simlemma_app", "check", "--train", "--only",
                          "eq-2.5")  # fmt: skip
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "--train needs torch" in proc.stderr and "pip install -e '.[deep]'" in proc.stderr
