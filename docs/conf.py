"""Sphinx configuration of the granmix_sym documentation site (``make docs``).

The site is built offline: MathJax is served from the built site (the npm package ``mathjax``
that ``make docs`` installs into build/docs-npm), never from a CDN. The formula pages
(formulas/) and the gallery (gallery/) are written at build time by _ext/granmix_pages.py
from generated/MANIFEST.json, generated/latex/ and scenes/.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(DOCS / "_ext"))

project = "granmix_sym"
author = "the granmix_sym developers"
copyright = "2026, the granmix_sym developers"
release = version = "0.1.0"

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "numpydoc",
    "plain_docstrings",
    "granmix_pages",
]

exclude_patterns = ["_build", "jupyter_execute", "**.ipynb_checkpoints"]
suppress_warnings = ["myst.header"]

# MyST: $...$ and $$...$$ math, the existing docs/*.md pages as they are
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

# tutorials are executed at every build; a failing cell fails the build
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_timeout = 120
nb_execution_show_tb = True

autodoc_member_order = "bysource"
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_validation_checks: set[str] = set()

# MathJax 3 from the site itself: build/docs-static/mathjax is copied into _static/
MATHJAX_DIR = Path(os.environ.get("GRANMIX_MATHJAX_DIR", ROOT / "build" / "docs-static"))
if not (MATHJAX_DIR / "mathjax" / "tex-chtml.js").is_file():
    raise RuntimeError(
        f"MathJax not found in {MATHJAX_DIR}/mathjax: build the site with `make docs`, which "
        "installs it from the npm registry"
    )
mathjax_path = "mathjax/tex-chtml.js"
mathjax3_config = {"tex": {"tags": "none"}, "options": {"enableMenu": False}}

html_theme = "pydata_sphinx_theme"
html_title = "granmix_sym"
html_static_path = [str(MATHJAX_DIR)]
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_sidebars = {"**": ["sidebar-nav-bs"]}
