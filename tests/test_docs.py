"""The documentation: its code runs, its API reference is complete, its site builds and shows.

- Every ```python block of the README and of the site's pages runs as written, and every ```bash
  block too, except those whose first line says ``# not executed by the tests: <why>`` (installs,
  and runs of minutes), which the page then shows.
- numpydoc validation over ``esail_ocp.__all__``: each public function and class has a summary,
  parameters, returns (functions) and an example; each constant and dataclass field a one-line
  description.
- The site builds with Sphinx's warnings as errors: quickly (API reference and pages, the
  notebooks not executed) in the default run, in full (the notebooks executed) under ``-m slow``,
  and the full site opened in headless Chromium, also ``slow``.
"""

from __future__ import annotations

import dataclasses
import doctest
import html.parser
import importlib
import inspect
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

import esail_ocp

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
#: The pages whose code blocks run: the README and the site's own Markdown pages (not the build
#: output, nor the generated API pages, nor the notebooks' copies, which test_end_to_end runs).
PAGES = [ROOT / "README.md"] + sorted(
    p
    for p in DOCS.rglob("*.md")
    if not any(part in {"_build", "notebooks", "api", "jupyter_execute"} for part in p.relative_to(DOCS).parts)
)
NOT_EXECUTED = "# not executed by the tests:"
BLOCK = re.compile(r"^```(python|bash)\n(.*?)^```", flags=re.S | re.M)
#: Fenced blocks that are not code to run: synopses and file trees (text), data (yaml, json),
#: MyST directives ({figure}, {toctree}, {eval-rst}, ...). Any other language fails the test, so
#: that no block of code goes unexecuted under another name (```py, ```sh, ...).
NOT_CODE = {"text", "yaml", "json", "csv"}


def _blocks(page: Path, language: str) -> list[str]:
    return [code for lang, code in BLOCK.findall(page.read_text(encoding="utf-8")) if lang == language]


def test_pages_have_code_and_every_skipped_block_says_why():
    assert len(PAGES) > 10
    for page in PAGES:
        fences = re.findall(r"^```(\S*)", page.read_text(encoding="utf-8"), flags=re.M)
        openings = fences[0::2]  # fences alternate: opening (with its language), closing (bare)
        assert all(f == "" for f in fences[1::2]), f"{page.name}: unbalanced fences"
        for language in openings:
            assert language in {"python", "bash"} | NOT_CODE or language.startswith("{"), (
                f"{page.name}: ```{language or '(none)'}"
            )
    python_blocks = sum(len(_blocks(p, "python")) for p in PAGES)
    assert python_blocks >= 10  # the README and the user guide: 12 when written
    for page in PAGES:
        for code in _blocks(page, "bash"):
            first = code.splitlines()[0]
            if first.startswith(NOT_EXECUTED):
                assert len(first) > len(NOT_EXECUTED) + 10, f"{page.name}: say why the block is not executed"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_page_python_blocks_run(page, tmp_path, monkeypatch):
    """Every ```python block of the page runs as written (each in a namespace of its own). A block
    written as a script (``if __name__ == "__main__":``, for the process pools) runs as one, in a
    process of its own."""
    monkeypatch.chdir(tmp_path)
    for n, code in enumerate(_blocks(page, "python")):
        if '__name__ == "__main__"' in code:
            script = tmp_path / f"block_{n}.py"
            script.write_text(code, encoding="utf-8")
            proc = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=600)
            assert proc.returncode == 0, f"{page.name}, block {n}:\n{proc.stdout}\n{proc.stderr}"
        else:
            exec(compile(code, str(page.relative_to(ROOT)), "exec"), {"__name__": "__docs__"})


@pytest.mark.parametrize("page", [p for p in PAGES if _blocks(p, "bash")], ids=lambda p: str(p.relative_to(ROOT)))
def test_page_shell_blocks_run(page, tmp_path):
    """Every ```bash block of the page not marked as not executed runs, with the package's
    ``esail-ocp`` on the PATH, and exits 0."""
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}", MPLBACKEND="Agg")
    for code in _blocks(page, "bash"):
        if code.startswith(NOT_EXECUTED):
            continue
        proc = subprocess.run(
            ["bash", "-euo", "pipefail", "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300
        )
        assert proc.returncode == 0, f"{code}\n{proc.stdout}\n{proc.stderr}"


# --- numpydoc validation over the public API ---------------------------------------------------

#: The numpydoc checks that make an API page useful (numpydoc.validate's codes): a docstring, a
#: one-line summary, every parameter documented and none invented, a Returns section for a
#: function, and an Examples section.
REQUIRED = {
    "GL08": "no docstring",
    "SS01": "no summary",
    "PR01": "parameters not documented",
    "PR02": "unknown parameters documented",
    "RT01": "no Returns section",
    "EX01": "no Examples section",
}
#: The API page's constants, each with the module that defines it (``.. autodata:: module.NAME``).
CONSTANT_MODULES = dict(
    reversed(m.rsplit(".", 1))
    for m in re.findall(r"^\.\. autodata:: ([\w.]+)$", (DOCS / "api.md").read_text(encoding="utf-8"), flags=re.M)
)


def _public_objects():
    return [(name, getattr(esail_ocp, name)) for name in esail_ocp.__all__]


@pytest.mark.parametrize("name", [n for n, o in _public_objects() if inspect.isclass(o) or inspect.isfunction(o)])
def test_numpydoc_validation(name):
    from numpydoc import validate

    obj = getattr(esail_ocp, name)
    result = validate.validate(f"{obj.__module__}.{obj.__qualname__}")
    codes = {code for code, _ in result["errors"]}
    if inspect.isclass(obj):
        codes.discard("RT01")  # a class returns its instance: its Parameters are the constructor's
    if dataclasses.is_dataclass(obj) and not _class_doc(obj)["Parameters"]:
        # a result built by the solvers, not by users: its fields are described as Attributes,
        # every one of them (test_dataclass_fields_are_described)
        codes.discard("PR01")
    missing = {code: REQUIRED[code] for code in codes & REQUIRED.keys()}
    assert not missing, f"{name}: {missing}"


def _class_doc(cls):
    from numpydoc.docscrape import ClassDoc

    return ClassDoc(cls, config={"show_class_members": False})


def _documented_names(cls) -> set[str]:
    """The fields a dataclass's docstring (or a base dataclass's) lists under Parameters,
    Attributes or Other Parameters, or that carry a ``#:`` comment in its source."""
    from sphinx.pycode import ModuleAnalyzer

    names: set[str] = set()
    for klass in cls.__mro__:
        if not dataclasses.is_dataclass(klass):
            continue
        doc = _class_doc(klass)
        for section in ("Parameters", "Attributes", "Other Parameters"):
            for param in doc[section]:
                if any(line.strip() for line in param.desc):  # a name with no description does not count
                    names.update(n.strip() for n in param.name.split(","))
        attr_docs = ModuleAnalyzer.for_module(klass.__module__).find_attr_docs()
        names.update(
            attr for (qual, attr), lines in attr_docs.items() if qual == klass.__qualname__ and any(s.strip() for s in lines)
        )
    return names


@pytest.mark.parametrize("name", [n for n, o in _public_objects() if dataclasses.is_dataclass(o)])
def test_dataclass_fields_are_described(name):
    cls = getattr(esail_ocp, name)
    documented = _documented_names(cls)
    missing = [f.name for f in dataclasses.fields(cls) if not f.name.startswith("_") and f.name not in documented]
    assert not missing, f"{name}: fields without a description: {missing}"


@pytest.mark.parametrize("name", sorted(CONSTANT_MODULES))
def test_constants_are_described(name):
    from sphinx.pycode import ModuleAnalyzer

    assert name in esail_ocp.__all__
    attr_docs = ModuleAnalyzer.for_module(CONSTANT_MODULES[name]).find_attr_docs()
    lines = attr_docs.get(("", name))
    assert lines and lines[0].strip(), f"{name} has no #: description in {CONSTANT_MODULES[name]}"


def test_every_public_name_is_in_the_reference():
    """The API page lists every name of ``__all__``, and nothing else from the top level."""
    text = (DOCS / "api.md").read_text(encoding="utf-8")
    listed = re.findall(r"^   ([A-Za-z_][A-Za-z0-9_]*)$", text, flags=re.M) + list(CONSTANT_MODULES)
    assert sorted(listed) == sorted(esail_ocp.__all__)
    for name, module in CONSTANT_MODULES.items():
        assert getattr(esail_ocp, name) is getattr(importlib.import_module(module), name)


@pytest.mark.parametrize("name", [n for n, o in _public_objects() if inspect.isclass(o) or inspect.isfunction(o)])
def test_api_examples_run(name, tmp_path, monkeypatch):
    """Each public object's Examples section runs as a doctest (its outputs compared)."""
    monkeypatch.chdir(tmp_path)
    obj = getattr(esail_ocp, name)
    finder = doctest.DocTestFinder(recurse=False)
    tests = [t for t in finder.find(obj, name, globs={}) if t.examples]
    assert tests, f"{name} has no example"
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in tests:
        runner.run(test)
    assert runner.failures == 0, f"{name}: {runner.failures} example(s) failed (see the output above)"


# --- the site --------------------------------------------------------------------------------


def _build(tree: Path, out: Path, *extra: str, timeout: float) -> Path:
    """Build the site of ``tree`` (a copy of the tracked files: the build writes the API pages and
    the notebooks' copies into its docs/) with warnings as errors, the documented command's call."""
    cmd = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-E", "-q", "-b", "html", *extra, str(tree / "docs"), str(out)]
    proc = subprocess.run(cmd, cwd=tree, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert (out / "index.html").is_file()
    return out


class _Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.links: list[str] = []
        self.ids: set[str] = set()

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if attrs.get("id"):
            self.ids.add(attrs["id"])
        for key in ("href", "src"):
            if tag in {"a", "link", "img", "script"} and attrs.get(key):
                self.links.append(attrs[key])


def broken_internal_links(site: Path) -> list[str]:
    """Every link between the site's pages (and to its images, scripts and styles) that points
    to a missing file or a missing anchor."""
    parsed: dict[Path, _Links] = {}
    for page in site.rglob("*.html"):
        if page.relative_to(site).parts[0] == "_static":
            continue  # the theme's templates (webpack-macros.html), not pages
        parser = _Links()
        parser.feed(page.read_text(encoding="utf-8"))
        parsed[page.resolve()] = parser
    broken = []
    for page, parser in parsed.items():
        for link in parser.links:
            url = urlparse(link)
            if url.scheme or url.netloc or link.startswith(("mailto:", "javascript:")):
                continue  # external: not this site's to check
            target = (page.parent / unquote(url.path)).resolve() if url.path else page
            if target.is_dir():
                target = target / "index.html"
            if not target.exists():
                broken.append(f"{page.relative_to(site.resolve())}: {link}")
            elif url.fragment and target.suffix == ".html" and url.fragment not in parsed[target].ids:
                broken.append(f"{page.relative_to(site.resolve())}: {link} (no such anchor)")
    return broken


def test_site_quick_build(tracked_tree, tmp_path):
    """The API reference and the pages, the notebooks not executed: warnings are errors, and no
    link between the pages is broken."""
    site = _build(tracked_tree, tmp_path / "html", "-t", "quick", timeout=600)
    for page in ("getting_started", "guide/rendezvous", "guide/dated", "api", "cli", "reproduction", "performance", "citing"):
        assert (site / f"{page}.html").is_file(), page
    api = (site / "api.html").read_text(encoding="utf-8")
    for name in esail_ocp.__all__:
        if name in CONSTANT_MODULES:
            assert f'id="{CONSTANT_MODULES[name]}.{name}"' in api, name
        else:
            assert (site / "api" / "generated" / f"esail_ocp.{name}.html").is_file(), name
    assert broken_internal_links(site) == []


def test_broken_link_check_can_fail(tmp_path):
    (tmp_path / "index.html").write_text('<a href="missing.html">x</a><a href="#here">y</a><p id="there"></p>')
    assert broken_internal_links(tmp_path) == ["index.html: missing.html", "index.html: #here (no such anchor)"]


def _chromium() -> tuple[str, str]:
    """Debian's Chromium and its driver, installed when missing (the test runs as root in CI)."""
    browser, driver = shutil.which("chromium"), shutil.which("chromedriver")
    if browser is None or driver is None:
        subprocess.run(["apt-get", "update", "-qq"], check=True, timeout=600)
        subprocess.run(["apt-get", "install", "-y", "-qq", "chromium", "chromium-driver"], check=True, timeout=1200)
        browser, driver = shutil.which("chromium"), shutil.which("chromedriver")
    return browser, driver


#: The pages opened in the browser: the landing page, a user-guide page and a rendered notebook.
BROWSED = ("index.html", "guide/sail_models.html", "notebooks/02_rendezvous.html")


@pytest.mark.slow
def test_site_full_build_in_headless_chromium(tracked_tree, tmp_path):
    """The whole site, the notebooks executed at build time (their quick variants), warnings as
    errors; then, in headless Chromium, on the landing page, one user-guide page and one rendered
    notebook every image has loaded with a non-zero natural width, and no link between pages is
    broken."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.support.ui import WebDriverWait

    site = _build(tracked_tree, tmp_path / "html", timeout=3600)
    notebooks = sorted((site / "notebooks").glob("*.html"))
    assert len(notebooks) == len(list((ROOT / "notebooks").glob("*.ipynb")))
    assert broken_internal_links(site) == []

    browser, driver = _chromium()
    options = webdriver.ChromeOptions()
    options.binary_location = browser
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1280,1024"):
        options.add_argument(flag)
    chrome = webdriver.Chrome(service=Service(executable_path=driver), options=options)
    try:
        for page in BROWSED:
            chrome.get((site / page).as_uri())
            chrome.execute_script("window.scrollTo(0, document.body.scrollHeight);")  # lazy images load
            loaded = "return Array.from(document.images).every(i => i.complete);"
            WebDriverWait(chrome, 60).until(lambda c: c.execute_script(loaded))
            images = chrome.execute_script(
                "return Array.from(document.images).map(i => [i.currentSrc || i.src, i.naturalWidth]);"
            )
            assert images, f"{page} has no image"
            for src, width in images:
                assert width > 0, f"{page}: image {src} did not load"
    finally:
        chrome.quit()
