"""The teaching notebooks in ``notebooks/``: the four exist, and the paired files are in sync.

Each notebook is a jupytext percent-format ``.py`` paired with an output-free ``.ipynb``. They
are executed once per test run, by the documentation build (myst-nb, a failing cell fails the
build), in ``tests/test_docs_site.py::test_every_notebook_is_executed_by_the_build``: the site
shows their outputs, and running them a second time here would double the time they take.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

jupytext = pytest.importorskip("jupytext")

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK_DIR = ROOT / "notebooks"
NOTEBOOKS = sorted(p.stem for p in NOTEBOOK_DIR.glob("[0-9][0-9]_*.py"))


def test_the_four_notebooks_exist():
    assert NOTEBOOKS == [
        "01_simulation_lemma",
        "02_mbie_vmi_riverswim",
        "03_property_based_bound_checking",
        "04_cfn_and_vmi_at_small_scale",
    ]


def _sources(nb) -> list[tuple[str, str]]:
    return [(c.cell_type, c.source.strip()) for c in nb.cells]


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_py_and_ipynb_are_in_sync(name):
    py = jupytext.read(NOTEBOOK_DIR / f"{name}.py")
    ipynb = jupytext.read(NOTEBOOK_DIR / f"{name}.ipynb")
    assert _sources(py) == _sources(ipynb), (
        f"{name}.py and {name}.ipynb differ; run `jupytext --sync notebooks/{name}.py`"
    )


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_ipynb_is_stored_without_outputs(name):
    raw = json.loads((NOTEBOOK_DIR / f"{name}.ipynb").read_text(encoding="utf-8"))
    for cell in raw["cells"]:
        if cell["cell_type"] == "code":
            assert cell.get("outputs", []) == [] and cell.get("execution_count") is None, name
