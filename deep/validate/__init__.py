"""Small deep-RL validation runs of the thesis's experimental claims (chapters 3, 5, 6).

``validate(name, profile, seeds, out, jobs, backend, ...)`` (:mod:`.runner`) runs one named
experiment (:mod:`.base`) through the shared sweep runner (:mod:`tabular.sweep`): one atomic
record per configuration and seed, resumable, the same records locally and on a dask cluster;
then its summary (every measured quantity and its verdict) and a CSV.

Experiments: ``cfn-counts`` (:mod:`.cfn_counts`), ``vmi-vs-bbe`` (:mod:`.vmi_vs_bbe`),
``doie-coverage`` (:mod:`.doie_coverage`), ``fitted-q`` (:mod:`.fitted_q`), ``deep-sea``
(:mod:`.deep_sea`: bsuite's DeepSea, needs the ``validate`` extra).
"""

from __future__ import annotations

import importlib

__all__ = ["EXPERIMENT_MODULES", "PORTABLE_ENV", "REQUIRES", "missing", "names"]

#: Module of each experiment (imported on first use: they need torch).
EXPERIMENT_MODULES = {
    "cfn-counts": "cfn_counts",
    "vmi-vs-bbe": "vmi_vs_bbe",
    "doie-coverage": "doie_coverage",
    "fitted-q": "fitted_q",
    "deep-sea": "deep_sea",
}


#: The portable CPU-kernel settings: torch's baseline kernels instead of the ones it picks for
#: the instruction set, and MKL's processor-independent code path. They take effect only in the
#: environment of a process before torch loads. Record bytes depend on these choices (and so
#: on the machine); the verdicts must not (``tests/test_validate_portable.py``).
PORTABLE_ENV = {"ATEN_CPU_CAPABILITY": "default", "MKL_CBWR": "COMPATIBLE"}


#: Optional packages an experiment needs beyond torch, and the extra that installs them.
REQUIRES = {"deep-sea": (("bsuite",), "validate")}


def missing(name: str) -> str | None:
    """What experiment ``name`` lacks here, as an install hint, or ``None``."""
    import importlib.util

    mods, extra = REQUIRES.get(name, ((), ""))
    gone = [m for m in mods if importlib.util.find_spec(m) is None]
    return f"needs {', '.join(gone)}: pip install -e \".[{extra}]\"" if gone else None


def names() -> list[str]:
    """The experiment names, in the order of the thesis."""
    return list(EXPERIMENT_MODULES)


def _load_all() -> None:
    for mod in EXPERIMENT_MODULES.values():
        try:
            importlib.import_module(f"{__name__}.{mod}")
        except ModuleNotFoundError as exc:
            if exc.name != f"{__name__}.{mod}":
                raise
