"""The layers of ARCHITECTURE.md, checked on the source: no module imports a layer above it.

Bottom to top: ``tabular`` (exact models, solvers, rules, optimism) -> ``simlemma``, the theory
library (bounds, witnesses, compare, premises, strategies), and ``deep`` (the deep-RL layer, when
present), which do not import each other -> ``proofs_check`` (the ledger) -> ``simlemma_app``
(the ``simlemma`` command, figures, report). Every ``import`` statement counts, including those
inside functions.

One declared exception, :data:`ENTRY_SHIMS`: ``simlemma/__main__.py``, the shim behind
``python -m simlemma``, imports ``simlemma_app.cli`` (and nothing else above it); no module may
import a shim.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: Layer of each top-level part, bottom (0) to top; equal numbers are peers.
LAYERS = {"tabular": 0, "simlemma": 1, "deep": 1, "proofs_check": 2, "simlemma_app": 3}

#: Entry shims: module -> the upward imports it is allowed, and why. ``python -m simlemma`` runs
#: ``simlemma/__main__.py``, which can only start the command by importing the application; the
#: library itself never does, and nothing imports the shim (checked below).
ENTRY_SHIMS: dict[str, frozenset[str]] = {
    "simlemma.__main__": frozenset({"simlemma_app.cli", "simlemma_app.cli.main"}),
}


def _part(module: str) -> str | None:
    """The part of the tree a dotted module name belongs to (``None``: not ours)."""
    top = module.split(".")[0]
    return top if top in LAYERS else None


def _modules() -> list[tuple[str, Path]]:
    out = []
    for pkg in LAYERS:
        if not (ROOT / pkg).is_dir():
            continue
        for path in sorted((ROOT / pkg).rglob("*.py")):
            rel = path.relative_to(ROOT).with_suffix("")
            parts = list(rel.parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out.append((".".join(parts), path))
    return out


def _imports(module: str, path: Path) -> list[tuple[int, str]]:
    """``(line, imported module)`` for every import in the file, relative ones resolved."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            found.append((node.lineno, target))
            # "from simlemma import app" imports the subpackage itself.
            found += [(node.lineno, f"{target}.{alias.name}") for alias in node.names]
    return found


MODULES = _modules()


def test_every_part_is_found():
    parts = {_part(m) for m, _ in MODULES}
    assert {"tabular", "simlemma", "proofs_check", "simlemma_app"} <= parts


def _upward(module: str, path: Path) -> list[str]:
    """The imports of ``module`` (file ``path``) that point up or sideways, except those
    :data:`ENTRY_SHIMS` allows it."""
    here = _part(module)
    allowed = ENTRY_SHIMS.get(module, frozenset())
    bad = []
    for line, target in _imports(module, path):
        there = _part(target)
        if there is None or there == here or target in allowed:
            continue
        if LAYERS[there] > LAYERS[here] or (LAYERS[there] == LAYERS[here] and there != here):
            bad.append(f"{_shown(path)}:{line} imports {target} ({there}, above {here})")
    return bad


def _shown(path: Path) -> Path:
    """``path`` relative to the root of the tree (as it is, for a file outside it)."""
    return path.relative_to(ROOT) if path.is_relative_to(ROOT) else path


@pytest.mark.parametrize("module, path", MODULES, ids=[m for m, _ in MODULES])
def test_no_module_imports_a_layer_above_it(module, path):
    bad = _upward(module, path)
    assert not bad, "\n".join(bad)


def test_no_module_imports_an_entry_shim():
    """A shim's exemption cannot be borrowed: importing it would import the layer above."""
    bad = [f"{path.relative_to(ROOT)}:{line} imports {target}"
           for module, path in MODULES for line, target in _imports(module, path)
           if any(target == s or target.startswith(s + ".") for s in ENTRY_SHIMS)]  # fmt: skip
    assert not bad, "\n".join(bad)


def test_every_entry_shim_exists():
    found = {m for m, _ in MODULES}
    assert set(ENTRY_SHIMS) <= found


def test_the_shim_exemption_is_only_its_declared_import(tmp_path):
    """The shim may import ``simlemma_app.cli``; the same module importing the ledger or
    another application module is still refused, and so is any other library module importing
    the command."""
    f = tmp_path / "__main__.py"
    f.write_text("from simlemma_app.cli import main\nimport proofs_check\n"
                 "from simlemma_app import figures\n")
    refused = [b.split(" imports ")[1].split(" ")[0] for b in _upward("simlemma.__main__", f)]
    assert refused == ["proofs_check", "simlemma_app", "simlemma_app.figures"]
    refused = [b.split(" imports ")[1].split(" ")[0] for b in _upward("simlemma.compare", f)]
    assert refused == ["simlemma_app.cli", "simlemma_app.cli.main", "proofs_check",
                       "simlemma_app", "simlemma_app.figures"]


def test_the_checker_catches_an_upward_import(tmp_path):
    """The check itself can fail: a tabular module importing the ledger is refused."""
    f = tmp_path / "bad.py"
    f.write_text("def f():\n    from proofs_check import ledger\n")
    found = [t for _, t in _imports("tabular.bad", f)]
    assert "proofs_check" in found and LAYERS[_part("proofs_check")] > LAYERS["tabular"]
