"""Sphinx configuration of the deasim manual (``scripts/build-docs``).

The pages are Markdown (MyST); the Python API reference is generated from the
installed package's numpydoc docstrings. Everything builds offline from PyPI
packages (the ``docs`` extra of crates/deasim-py): no intersphinx inventories are
fetched, so references to numpy, pandas and the standard library are plain text.
"""

from __future__ import annotations

import deasim

project = "deasim"
author = "the deasim developers"
copyright = "2026, the deasim developers"
release = deasim.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "numpydoc",
]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "figures/README.md"]

# Markdown: heading anchors for [text](page.md#heading) links, checked by the build.
myst_heading_anchors = 4
myst_enable_extensions = ["dollarmath"]

# The API reference: signatures without annotations (the 30 case keys' types and
# units are in each docstring's "Other Parameters"), members in source order.
autodoc_typehints = "none"
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "show-inheritance": False}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

html_theme = "furo"
html_title = f"deasim {release}"
html_static_path: list[str] = []
