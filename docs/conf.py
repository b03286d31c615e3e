"""Sphinx configuration of rbk-sym's documentation site (``sphinx-build -W -b html docs DIR``).

The reference pages are rendered from the code when the site is built (``_ext/rbk_docs.py``):
the API from ``__all__``, the command line from the argument parsers, the vessel and scenario
files from the schema, the catalogue, MSS's names and the generated C headers.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "rbk-sym"
author = "the rbk-sym developers"
copyright = "2026, the rbk-sym developers"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.doctest",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinxarg.ext",
    "rbk_docs",
]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
templates_path = ["_templates"]
exclude_patterns = ["_build", "readme.py", "figures.py", "diagrams.py"]

myst_enable_extensions = ["colon_fence", "dollarmath"]
myst_heading_anchors = 3
smartquotes = False  # help texts keep their "--flag"s

autosummary_generate = True
autosummary_imported_members = True
autodoc_typehints = "none"  # the numpydoc sections say the types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set[str] = set()

html_theme = "furo"
html_title = "rbk-sym"
html_static_path: list[str] = []
