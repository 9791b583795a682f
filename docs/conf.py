"""Sphinx configuration of the esail_ocp documentation site.

Build it (the one command, from a clone; warnings are errors)::

    python3 -m venv .venv && .venv/bin/pip install -e '.[docs]' && .venv/bin/python -m sphinx -W --keep-going -b html docs docs/_build/html

``-t quick`` builds the API reference and the pages, with the notebooks not executed (what the
default tests build). The notebooks are copied from ``notebooks/`` at build time and executed by myst-nb,
in their quick variant (``ESAIL_OCP_QUICK=1``) unless the environment sets ``ESAIL_OCP_QUICK=0``.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import esail_ocp

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent

project = "esail_ocp"
author = "The esail_ocp developers"
copyright = "2026, The esail_ocp developers"
release = esail_ocp.__version__  # the one place the version is set is esail_ocp/_version.py
version = release

extensions = [
    "myst_nb",  # Markdown pages (MyST) and the notebooks, executed at build time
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "numpydoc",
]

QUICK = tags.has("quick")  # noqa: F821 - Sphinx's build tags, set by -t quick

exclude_patterns = ["_build", "jupyter_execute", "Thumbs.db", ".DS_Store"]

# The notebooks live in notebooks/ (committed without outputs); the site renders copies of them.
# A quick build renders them without executing them.
_NOTEBOOKS = DOCS / "notebooks"
_NOTEBOOKS.mkdir(exist_ok=True)
for _nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
    if not (_NOTEBOOKS / _nb.name).exists() or (_NOTEBOOKS / _nb.name).read_bytes() != _nb.read_bytes():
        shutil.copy2(_nb, _NOTEBOOKS / _nb.name)
os.environ.setdefault("ESAIL_OCP_QUICK", "1")  # the quick variants: minutes, not an hour

# myst-nb: execute every notebook at build time; a cell that raises fails the build.
nb_execution_mode = "off" if QUICK else "force"
nb_execution_timeout = 900
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_merge_streams = True
myst_enable_extensions = ["colon_fence"]
myst_heading_anchors = 3

# The API reference: one page per public object (docs/api.md), from the numpydoc docstrings.
autosummary_generate = True
autodoc_typehints = "none"  # numpydoc's Parameters sections say the types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

html_theme = "pydata_sphinx_theme"
html_title = f"esail_ocp {release}"
html_theme_options = {"navigation_with_keys": False, "show_toc_level": 2, "header_links_before_dropdown": 5}
html_static_path: list[str] = []
