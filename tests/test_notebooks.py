"""The teaching notebooks in ``notebooks/``: paired files in sync, and each runs top to bottom.

Each notebook is a jupytext percent-format ``.py`` paired with an output-free ``.ipynb``. The
execution test runs the ``.py`` source through a Jupyter kernel (nbclient) whose interpreter
is the one running pytest: a kernelspec pointing at ``sys.executable`` is written to a
temporary directory put first on ``JUPYTER_PATH``, so a fresh virtualenv needs no
``ipykernel install``. The kernel runs in ``notebooks/`` with ``MPLBACKEND=Agg`` and the
repository root on ``PYTHONPATH`` (so the package imports even when it is not installed).
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import pytest

jupytext = pytest.importorskip("jupytext")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("ipykernel")

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK_DIR = ROOT / "notebooks"
NOTEBOOKS = sorted(p.stem for p in NOTEBOOK_DIR.glob("[0-9][0-9]_*.py"))
KERNEL = "python3"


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


@pytest.fixture(scope="module")
def kernel_env(tmp_path_factory):
    """Environment for a kernel named ``python3`` that runs ``sys.executable``."""
    jupyter_path = tmp_path_factory.mktemp("jupyter")
    spec_dir = jupyter_path / "kernels" / KERNEL
    spec_dir.mkdir(parents=True)
    spec = {
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": f"Python 3 ({sys.executable})",
        "language": "python",
    }
    (spec_dir / "kernel.json").write_text(json.dumps(spec), encoding="utf-8")
    saved = {k: os.environ.get(k) for k in ("JUPYTER_PATH", "MPLBACKEND", "PYTHONPATH")}
    os.environ["JUPYTER_PATH"] = os.pathsep.join(
        [str(jupyter_path)] + ([saved["JUPYTER_PATH"]] if saved["JUPYTER_PATH"] else [])
    )
    os.environ["MPLBACKEND"] = "Agg"
    os.environ["PYTHONPATH"] = os.pathsep.join(
        [str(ROOT)] + ([saved["PYTHONPATH"]] if saved["PYTHONPATH"] else [])
    )
    try:
        from jupyter_client.kernelspec import KernelSpecManager

        found = KernelSpecManager().get_kernel_spec(KERNEL)
        assert found.argv[0] == sys.executable, found.argv
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_executes(name, kernel_env):
    nb = jupytext.read(NOTEBOOK_DIR / f"{name}.py")
    client = nbclient.NotebookClient(
        nb,
        timeout=300,
        kernel_name=KERNEL,
        resources={"metadata": {"path": str(NOTEBOOK_DIR)}},
    )
    client.execute()  # raises CellExecutionError on any failing cell
    errors = [
        out
        for cell in nb.cells
        if cell.cell_type == "code"
        for out in cell.get("outputs", [])
        if out.get("output_type") == "error"
    ]
    assert not errors, errors
