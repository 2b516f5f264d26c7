"""Sphinx configuration of the simlemma documentation site.

Build it with the command of the README's docs-command block (warnings are errors). The site
writes nothing by hand that the repository already holds: the API reference comes from the
docstrings (autosummary, numpydoc), the notebooks are executed at build time (myst-nb), and the
ledger, the figures, the validation table and the architecture are the committed generated
files, included (``docs/_ext/simlemma_docs.py`` renders the registries that have no Markdown
form: the figure registry and the proof manifest).
"""

from __future__ import annotations

import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(DOCS / "_ext"))
sys.path.insert(0, str(ROOT))

project = "simlemma"
author = "the simlemma authors"
copyright = "2026, the simlemma authors"  # noqa: A001 (Sphinx's name)
release = "0.1.0"

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_nb",
    "sphinx-mathjax-offline",  # MathJax served from _static: the site needs no network
    "simlemma_docs",
]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "**/.hypothesis", "**/.ipynb_checkpoints"]
templates_path = ["_templates"]
root_doc = "index"

# The API reference: one page per public module, generated from the docstrings.
autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {"members": True, "show-inheritance": True}
autodoc_member_order = "bysource"
# gymnasium's docstrings (Env.step, ...) are not the package's and not numpy style
autodoc_inherit_docstrings = False
autodoc_typehints = "none"  # numpydoc's Parameters sections carry the types and shapes
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set[str] = set()

# Markdown: the README's and the ledger's dialect (GitHub tables, $...$ in notebooks).
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
# Notebooks: executed on every build, a failing cell fails the build (this is the notebooks'
# execution test: tests/test_docs_site.py). In a temporary directory, so nothing is written
# beside them.
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_execution_timeout = 600
nb_execution_in_temp = True
nb_merge_streams = True

html_theme = "pydata_sphinx_theme"
html_title = "simlemma"
html_theme_options = {
    "navigation_depth": 2,
    "collapse_navigation": True,
    "show_toc_level": 2,
    "navbar_align": "left",
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
}
html_context = {"default_mode": "light"}  # else the theme logs a console error (empty mode)
html_sidebars = {"**": ["sidebar-nav-bs"]}
html_static_path = ["_static"]
html_favicon = "_static/favicon.svg"  # else browsers ask for /favicon.ico and log a 404
html_show_sourcelink = False
html_copy_source = False
