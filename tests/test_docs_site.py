"""The documentation site: built by exactly the README's docs command, then opened in a browser.

The build runs the command between the README's ``docs-command`` markers, from the repository
root, into ``build/docs`` (git-ignored), after removing what an earlier build left there. The
command treats every warning as an error, and the build executes the four notebooks with a
failing cell failing it: so this module is also the notebooks' execution test
(``tests/test_notebooks.py`` keeps their pairing checks).

The browser test serves the built site from 127.0.0.1 (``http.server`` in a thread) and opens
the index, an API page, a notebook and the claims in headless Chromium, Debian's ``chromium``
driven through ``chromium-driver`` by selenium. Each page must have a title, log no console
error (level SEVERE: a failed load, a script error), and show every image (``naturalWidth >
0``); the search page must find a known word. Screenshots go to ``build/docs-screenshots/``.
Without Chromium (or selenium) the browser test skips with the reason, except where
``SIMLEMMA_REQUIRE_BROWSER=1`` (set by ``.ci/run``, which installs them): there it fails.
"""

from __future__ import annotations

import functools
import http.server
import json
import os
import pkgutil
import re
import shlex
import shutil
import subprocess
import threading
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
NOTEBOOKS = sorted(p.stem for p in (ROOT / "notebooks").glob("[0-9][0-9]_*.py"))
CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")
REQUIRE_BROWSER = os.environ.get("SIMLEMMA_REQUIRE_BROWSER") == "1"
SCREENSHOTS = ROOT / "build" / "docs-screenshots"
#: The pages the browser opens: name -> path in the site.
PAGES = {
    "index": "index.html",
    "api": "api/generated/simlemma.bounds.html",
    "notebook": "notebooks/01_simulation_lemma.html",
    "claims": "ledger/claims.html",
}
#: The packages whose public modules the API reference documents, one page each.
PACKAGES = ("tabular", "simlemma", "deep", "proofs_check", "simlemma_app")


def docs_command() -> str:
    m = re.search(r"<!-- docs-command:start -->\n```bash\n(.*?)\n```\n<!-- docs-command:end -->",
                  README, flags=re.S)  # fmt: skip
    assert m, "README has no marked docs command"
    return m.group(1).strip()


def _unavailable(reason: str) -> None:
    if REQUIRE_BROWSER:
        pytest.fail(f"{reason} (required here: SIMLEMMA_REQUIRE_BROWSER=1)")
    pytest.skip(reason)


def test_the_docs_command_treats_warnings_as_errors():
    cmd = shlex.split(docs_command())
    assert "-W" in cmd and "--keep-going" in cmd, cmd
    assert cmd[-1] == "build/docs" and cmd[-2] == "docs", cmd  # source and untracked output


@pytest.fixture(scope="module")
def site() -> Path:
    """Build the site with the README's docs command; the built site's directory."""
    try:
        import sphinx  # noqa: F401
    except ImportError:
        _unavailable("sphinx is not installed (pip install -e '.[docs]')")
    cmd = docs_command()
    interpreter = shlex.split(cmd)[0]
    if not (ROOT / interpreter).exists() and shutil.which(interpreter) is None:
        _unavailable(f"the docs command's interpreter {interpreter} is not installed")
    out = ROOT / shlex.split(cmd)[-1]
    shutil.rmtree(out, ignore_errors=True)
    start = time.perf_counter()
    proc = subprocess.run(["bash", "-euo", "pipefail", "-c", cmd], cwd=ROOT, text=True,
                          capture_output=True, timeout=1800, check=False)  # fmt: skip
    took = time.perf_counter() - start
    log = proc.stdout + proc.stderr
    assert proc.returncode == 0, f"docs build failed ({took:.0f} s):\n{log[-6000:]}"
    (out.parent / "docs-build-time.txt").write_text(f"{took:.1f} s\n", encoding="utf-8")
    return out


def test_the_site_builds_without_a_warning(site):
    # -W turns the first warning into a failure of the build; say so on the page too
    assert (site / "index.html").is_file() and (site / "search.html").is_file()
    assert (site / "searchindex.js").stat().st_size > 10_000


def test_every_public_module_has_an_api_page(site):
    public = set()
    for package in PACKAGES:
        public.add(package)
        for info in pkgutil.walk_packages([str(ROOT / package.replace(".", "/"))],
                                          prefix=f"{package}."):  # fmt: skip
            if not any(part.startswith("_") for part in info.name.split(".")):
                public.add(info.name)
    pages = {p.stem for p in (site / "api" / "generated").glob("*.html")}
    assert public - pages == set(), f"no API page for {sorted(public - pages)}"


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_every_notebook_is_executed_by_the_build(site, name):
    """The build ran each notebook top to bottom: its page shows outputs and no error."""
    page = (site / "notebooks" / f"{name}.html").read_text(encoding="utf-8")
    assert page.count('class="cell_output') >= 3, name
    assert "<img" in page, f"{name}: no figure among the outputs"
    executed = ROOT / "build" / "jupyter_execute" / "notebooks" / f"{name}.ipynb"
    nb = json.loads(executed.read_text(encoding="utf-8"))
    outputs = [o for c in nb["cells"] if c["cell_type"] == "code" for o in c.get("outputs", [])]
    assert outputs and not [o for o in outputs if o["output_type"] == "error"], name
    assert all(c.get("execution_count") for c in nb["cells"] if c["cell_type"] == "code"), name


def test_the_moved_results_are_pages_of_the_site(site):
    validation = (site / "results" / "validation.html").read_text(encoding="utf-8")
    assert "reproduced at small scale" in validation and "<table" in validation
    performance = (site / "results" / "performance.html").read_text(encoding="utf-8")
    assert "tabular.solve auto" in performance
    gallery = (site / "gallery.html").read_text(encoding="utf-8")
    for png in sorted((ROOT / "figures").glob("*.png")):
        assert png.name in gallery, f"{png.name} is not in the gallery"
    errata = (site / "ledger" / "errata.html").read_text(encoding="utf-8")
    assert "Corrected" in errata or "corrected" in errata


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):  # noqa: A002 (the base class's name)
        pass


@pytest.fixture(scope="module")
def served(site):
    """The built site on an ephemeral port of 127.0.0.1; its base URL."""
    handler = functools.partial(_QuietHandler, directory=str(site))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=10)


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    if not (CHROMIUM.is_file() and CHROMEDRIVER.is_file()):
        _unavailable(f"headless Chromium needs {CHROMIUM} and {CHROMEDRIVER} "
                     "(apt-get install chromium chromium-driver)")  # fmt: skip
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        _unavailable("selenium is not installed (pip install -e '.[docs]')")
    os.environ.setdefault("SE_OFFLINE", "true")  # selenium manager: no download, no network
    os.environ.setdefault("SE_AVOID_STATS", "true")
    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--window-size=1280,900",
                 f"--user-data-dir={tmp_path_factory.mktemp('chromium-profile')}"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(options=options, service=Service(str(CHROMEDRIVER)))
    driver.set_page_load_timeout(60)
    try:
        yield driver
    finally:
        driver.quit()


def _wait(driver, predicate, what: str, timeout: float = 30.0):
    from selenium.webdriver.support.ui import WebDriverWait

    return WebDriverWait(driver, timeout).until(lambda d: predicate(d), message=what)


_BROKEN_IMAGES = """
return Array.from(document.images)
  .filter(img => !(img.complete && img.naturalWidth > 0))
  .map(img => img.currentSrc || img.src);
"""


def test_pages_render_in_headless_chromium(served, browser):
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    browser.get_log("browser")  # start from an empty log
    for name, path in PAGES.items():
        browser.get(served + path)
        _wait(browser, lambda d: d.execute_script("return document.readyState") == "complete",
              f"{path} did not finish loading")  # fmt: skip
        browser.execute_script("document.querySelectorAll('img').forEach("
                               "i => { i.loading = 'eager'; });")  # fmt: skip
        _wait(browser, lambda d: d.execute_script(
            "return Array.from(document.images).every(i => i.complete)"),
            f"{path}: images still loading")  # fmt: skip
        assert browser.title.strip() and "simlemma" in browser.title, (path, browser.title)
        broken = browser.execute_script(_BROKEN_IMAGES)
        assert not broken, f"{path}: images that did not load: {broken}"
        if name == "api":  # MathJax is served by the site itself and typesets the formulas
            _wait(browser, lambda d: d.execute_script(
                "return document.querySelectorAll('mjx-container').length > 0"),
                f"{path}: MathJax did not typeset")  # fmt: skip
        browser.save_screenshot(str(SCREENSHOTS / f"{name}.png"))
        errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
        assert not errors, f"{path}: console errors {errors}"


def test_search_finds_a_known_word(served, browser):
    browser.get(served + "search.html?q=simulation")
    _wait(browser, lambda d: d.execute_script(
        "return document.querySelectorAll('#search-results ul.search li').length > 0"),
        "the search page returned no result for 'simulation'")  # fmt: skip
    hits = browser.execute_script(
        "return Array.from(document.querySelectorAll('#search-results ul.search li a'))"
        ".map(a => a.getAttribute('href'));")  # fmt: skip
    assert any("bounds" in h or "claims" in h for h in hits), hits
    browser.save_screenshot(str(SCREENSHOTS / "search.png"))
    errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, f"search: console errors {errors}"
