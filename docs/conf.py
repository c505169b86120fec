"""Sphinx configuration of the vep_exact documentation site.

Build (from the repository root):

    python3 -m pip install -e '.[docs]' && python3 -m sphinx -W -b html docs docs/_build/html

The Markdown pages (guide, errata, accuracy, performance) are read by MyST, the
API reference is built from the docstrings by autodoc/autosummary + numpydoc,
the gallery (``docs/gallery/*.py``) is run by sphinx-gallery at build time, and
the command-line page embeds ``vep <command> --help`` as generated here.
"""

from __future__ import annotations

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))   # the package of this checkout, not an installed copy
sys.path.insert(0, HERE)                    # docs/_ext

import vep_exact  # noqa: E402
from _ext.api_pages import write_pages  # noqa: E402

write_pages(HERE)

os.environ.setdefault("MPLBACKEND", "Agg")

project = "vep_exact"
author = "vep_exact authors"
copyright = "vep_exact authors"
release = vep_exact.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",      # MathJax 3 shipped with the site: the math renders offline too
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "_ext.cli_help",
    "_ext.plain_docstrings",
    "_ext.resolve_aliases",
    "_ext.api_members",
    "_ext.source_anchors",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "figures/README.md", "gallery/README.rst", "**.ipynb_checkpoints",
                    "auto_examples/*.ipynb", "auto_examples/*.py", "auto_examples/*.zip",
                    "auto_examples/*.json"]
templates_path = ["_templates"]

# ---------------------------------------------------------------- MyST (the Markdown pages)
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3          # the guide's "#1-imposed-shear-from-rest" style anchors

# ---------------------------------------------------------------- autodoc / autosummary / numpydoc
autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {}           # the class template asks for :members:; a module section for none
autodoc_typehints = "none"         # the docstrings say the types; annotations are often "object"
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_validation_checks = set()
add_module_names = False

# ---------------------------------------------------------------- gallery
sphinx_gallery_conf = {
    "examples_dirs": "gallery",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
    "reset_modules": ("matplotlib",),
    "matplotlib_animations": False,
    # the library's pyplot-free figures and the PNG files an example saved, then pyplot's figures
    "image_scrapers": ("_ext.png_scraper.png_scraper", "matplotlib"),
    "plot_gallery": "True",
    "show_memory": False,
    "capture_repr": (),           # print() output only, not the repr of a last expression
    "write_computation_times": False,
}

# ---------------------------------------------------------------- HTML
html_theme = "furo"
html_title = f"vep_exact {release}"
html_static_path = ["_static"]
html_css_files = ["custom.css"]
html_show_sourcelink = False

# Warnings as errors (-W) must mean something: every cross-reference resolves (nitpicky mode).
# The docstrings' references to names of the package resolve to the page where each is
# documented (_ext/resolve_aliases).  The site is built offline (no intersphinx inventories
# of mpmath or matplotlib can be fetched), so the few references to their types stay plain
# text, and only these are ignored:
nitpicky = True
nitpick_ignore = [
    ("py:class", "mpmath.MPContext"),          # mpmath's documentation
    ("py:func", "mpmath.findroot"),
    ("py:class", "matplotlib.figure.Figure"),  # matplotlib's documentation
]
