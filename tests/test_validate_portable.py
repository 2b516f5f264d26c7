"""The quick profile's verdicts do not depend on the CPU kernels torch and MKL pick.

Record *bytes* are per machine: torch chooses vectorised CPU kernels by the instruction set
(``ATEN_CPU_CAPABILITY``) and MKL its code path by the processor (``MKL_CBWR``), and a
trajectory amplifies their last-bit differences. Each experiment's quick profile runs twice,
natively and with the portable settings (``ATEN_CPU_CAPABILITY=default``,
``MKL_CBWR=COMPATIBLE``, set before torch loads): its records differ, and its verdicts must
be the same (issue "Verdicts with statistical power", item 4). A claim tested with an
interval is inconclusive on one seed, so its point verdict is compared as well.

The comparison costs two quick profiles per experiment (4.6 minutes for all five on 2 cores),
so CI compares two: a novelty module under a fixed policy (``cfn-counts``) and the DQN
(``deep-sea``), whose MLP updates run on the same torch kernels as fitted Q iteration's
(``fitted-q``, dropped from CI for time when the docs build joined the suite);
``SIMLEMMA_PORTABLE_ALL=1`` compares all five (on 2026-12-21 they agreed, 5 of 5)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

pytest.importorskip("torch")

from deep.validate import PORTABLE_ENV, names  # noqa: E402


def _verdicts(name: str, out, portable: bool) -> list[tuple[str, str | None]]:
    env = {k: v for k, v in os.environ.items() if k not in PORTABLE_ENV}  # native: unset
    if portable:
        env.update(PORTABLE_ENV)
    argv = [sys.executable, "-m", "simlemma_app", "validate", name, "--out", str(out),
            "--no-figure", "--no-progress", "--jobs", "2"]  # fmt: skip
    subprocess.run(argv, check=True, capture_output=True, env=env)
    summary = json.loads((out / "summary.json").read_text())
    # one seed: a tested claim is inconclusive, so its point verdict (where the estimate
    # lies) is compared too
    return [(v["verdict"], v["numbers"].get("point_verdict")) for v in summary["verdicts"]]


#: The experiments CI compares (module docstring); all with ``SIMLEMMA_PORTABLE_ALL=1``.
CI_EXPERIMENTS = ("cfn-counts", "deep-sea")


@pytest.mark.parametrize("name", names() if os.environ.get("SIMLEMMA_PORTABLE_ALL") == "1"
                         else [n for n in names() if n in CI_EXPERIMENTS])  # fmt: skip
def test_verdicts_are_the_same_under_native_and_portable_kernels(name, tmp_path):
    native = _verdicts(name, tmp_path / "native", portable=False)
    portable = _verdicts(name, tmp_path / "portable", portable=True)
    assert native == portable and native
    records = sorted((tmp_path / "native" / "records").glob("*.json"))
    assert records and len(records) == len(list((tmp_path / "portable" / "records").glob("*")))
