"""Sphinx extension of the simlemma site: pages rendered from the package's registries.

* ``figure-gallery``: every figure of :data:`simlemma_app.figures.registry.FIGURES` whose PNG
  is committed in ``figures/``, with the registry's description as its caption, in writing
  order.
* ``proof-manifest``: the proof chains of ``paper/proofs/MANIFEST.json``, one table per proof
  (its claims, each step's tool, expected and recorded answer, and certificate file).
* Docstrings that are not valid reStructuredText, listed in :data:`VERBATIM_DOCSTRINGS` with
  the reason they cannot be fixed in place: they are shown as written, in a literal block,
  instead of failing the build (which treats every warning as an error). An entry goes as soon
  as its docstring is fixed.
* A Jupyter kernel for the notebooks: a kernelspec named ``python3`` that runs the interpreter
  running Sphinx (so a fresh virtualenv needs no ``ipykernel install`` and the kernel sees the
  same packages) with matplotlib's inline backend (so figures are captured even when the
  caller exports ``MPLBACKEND=Agg``, as CI does). It is written under the build's doctree
  directory and put first on ``JUPYTER_PATH`` for the build.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path
from typing import Any

from docutils.parsers.rst import Directive
from docutils.statemachine import StringList
from sphinx.application import Sphinx

ROOT = Path(__file__).resolve().parents[2]
KERNEL = "python3"

#: Object name -> why its docstring, invalid reStructuredText, is not fixed in its file.
VERBATIM_DOCSTRINGS: dict[str, str] = {}
_ORIGINAL: dict[str, list[str]] = {}


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


class _MarkdownDirective(Directive):
    """A directive whose output is Markdown text, parsed in place (MyST pages only)."""

    has_content = False

    def markdown(self) -> list[str]:  # pragma: no cover - overridden
        raise NotImplementedError

    def run(self) -> list[Any]:
        from docutils import nodes

        env = self.state.document.settings.env
        container = nodes.container()
        lines = self.markdown()
        self.state.nested_parse(StringList(lines, source=env.docname), self.content_offset,
                                container)  # fmt: skip
        return container.children


class FigureGallery(_MarkdownDirective):
    """The committed figures, in the registry's order, each under its name."""

    def markdown(self) -> list[str]:
        from simlemma_app.figures.registry import FIGURES

        env = self.state.document.settings.env
        doc_dir = (Path(env.srcdir) / env.docname).parent
        lines: list[str] = []
        for name, entry in FIGURES.items():
            png = ROOT / "figures" / f"{name}.png"
            env.note_dependency(str(png))
            if not png.is_file():
                lines += [f"## `{name}`", "", f"{entry.description}. Not generated yet: "
                          f"`simlemma figures --only {name}` writes it.", ""]  # fmt: skip
                continue
            rel = os.path.relpath(png, doc_dir)
            lines += [f"## `{name}`", "", f"{entry.description}. "
                      f"`simlemma figures --only {name}` regenerates it "
                      f"(`figures/{name}.png` and `.pdf`).", "",
                      f"```{{image}} {rel}", f":alt: {_cell(entry.description)}",
                      ":width: 100%", "```", ""]  # fmt: skip
        return lines


class ProofManifest(_MarkdownDirective):
    """One table per proof chain of ``paper/proofs/MANIFEST.json``."""

    def markdown(self) -> list[str]:
        path = ROOT / "paper" / "proofs" / "MANIFEST.json"
        self.state.document.settings.env.note_dependency(str(path))
        proofs = json.loads(path.read_text(encoding="utf-8"))["proofs"]
        n_steps = sum(len(p["steps"]) for p in proofs.values())
        lines = [f"{len(proofs)} proof chains, {n_steps} certificates.", ""]
        for name, proof in proofs.items():
            claims = ", ".join(f"`{c}`" for c in proof["claims"])
            status = "proved" if proof["proved"] else "not proved (a step is refuted or open)"
            lines += [f"### `{name}`", "", f"Claims: {claims}. Status: {status}.", "",
                      "| step | tool | expected | recorded | certificate |",
                      "| --- | --- | --- | --- | --- |"]  # fmt: skip
            for s in proof["steps"]:
                lines.append(f"| `{s['step']}` | {s['tool']} | {_cell(s['expected_answer'])} "
                             f"| {_cell(s['answer'])} | `paper/proofs/{s['file']}` |")
            lines.append("")
        return lines


def _keep_original(app: Sphinx, what: str, name: str, obj: Any, options: Any,
                   lines: list[str]) -> None:
    if name in VERBATIM_DOCSTRINGS:
        _ORIGINAL[name] = list(lines)


def _show_verbatim(app: Sphinx, what: str, name: str, obj: Any, options: Any,
                   lines: list[str]) -> None:
    if name in VERBATIM_DOCSTRINGS:
        original = _ORIGINAL.pop(name, list(lines))
        lines[:] = ["*This docstring is shown as written: it is not valid reStructuredText, and "
                    f"{VERBATIM_DOCSTRINGS[name]}.*", "", "::", ""]  # fmt: skip
        lines.extend(f"    {line}" if line.strip() else "" for line in original)
        lines.append("")


def _install_kernel(app: Sphinx) -> None:
    spec_dir = Path(app.doctreedir) / "jupyter" / "kernels" / KERNEL
    spec_dir.mkdir(parents=True, exist_ok=True)
    pythonpath = os.pathsep.join([str(ROOT)] + ([os.environ["PYTHONPATH"]]
                                                if os.environ.get("PYTHONPATH") else []))
    spec = {
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": f"Python 3 ({sys.executable})",
        "language": "python",
        "env": {"MPLBACKEND": "module://matplotlib_inline.backend_inline",
                "PYTHONPATH": pythonpath},
    }  # fmt: skip
    (spec_dir / "kernel.json").write_text(json.dumps(spec, indent=1), encoding="utf-8")
    previous = os.environ.get("JUPYTER_PATH")
    os.environ["JUPYTER_PATH"] = os.pathsep.join(
        [str(spec_dir.parents[1])] + ([previous] if previous else []))


def setup(app: Sphinx) -> dict[str, Any]:
    app.add_directive("figure-gallery", FigureGallery)
    app.add_directive("proof-manifest", ProofManifest)
    app.connect("builder-inited", _install_kernel)
    # before numpydoc (priority 500) sees the docstring, and after it has rewritten it
    app.connect("autodoc-process-docstring", _keep_original, priority=400)
    app.connect("autodoc-process-docstring", _show_verbatim, priority=600)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
