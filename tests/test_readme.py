"""The README is a quick start that points into the docs site: its commands and Python examples
run, CI runs exactly its test command, and the manual's Python examples (moved from it into
``docs/``) run too."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
#: The docs pages whose ```python blocks are examples that must run (the manual's).
EXAMPLE_PAGES = sorted((ROOT / "docs" / "manual").glob("*.md")) + sorted(
    (ROOT / "docs" / "results").glob("*.md"))
MAX_LINES = 250


def _python_blocks(text: str) -> list[str]:
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_readme_python_examples_run():
    blocks = _python_blocks(README)
    assert blocks, "README has no python examples"
    for block in blocks:
        exec(compile(block, "README.md", "exec"), {})


def test_the_docs_python_examples_run():
    ran = 0
    for page in EXAMPLE_PAGES:
        for block in _python_blocks(page.read_text(encoding="utf-8")):
            exec(compile(block, str(page.relative_to(ROOT)), "exec"), {})
            ran += 1
    assert ran >= 8, f"only {ran} python examples in the docs pages"


def test_ci_runs_the_readme_test_command():
    m = re.search(r"<!-- test-command:start -->\n```bash\n(.*?)\n```", README, flags=re.S)
    assert m, "README has no marked test command"
    assert m.group(1) == ('python -m venv .venv && .venv/bin/pip install -e ".[test]" && '
                          ".venv/bin/python -m pytest -q -n 2 --dist loadfile && "
                          ".venv/bin/ruff check .")
    assert "test-command:start" in (ROOT / ".ci" / "run").read_text()


def test_the_readme_is_a_quick_start():
    assert len(README.splitlines()) <= MAX_LINES, f"README has {len(README.splitlines())} lines"
    for heading in ("## Install", "## Tests", "## Documentation", "## Notation",
                    "## Main commands", "## Environments", "## Checking the ledger"):
        assert f"\n{heading}\n" in README, heading
    assert README.count("<!-- docs-command:start -->") == 1
    assert README.count("<!-- docs-command:end -->") == 1


def test_the_readme_links_resolve():
    links = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", README)
    local = [link for link in links if "://" not in link]
    assert len(local) >= 15, local
    missing = [link for link in local if not (ROOT / link).exists()]
    assert not missing, f"README links to missing files: {missing}"


def test_the_moved_sections_have_their_docs_pages():
    # what left the README lives here (a page outside every toctree fails the -W build)
    pages = {p.relative_to(ROOT / "docs").with_suffix("").as_posix()
             for p in (ROOT / "docs").rglob("*.md")}  # fmt: skip
    assert {"index", "manual/setup", "manual/bounds", "results/validation",
            "results/performance", "ledger/claims", "ledger/errata", "ledger/proofs",
            "gallery", "architecture", "api/index", "notebooks/index"} <= pages
