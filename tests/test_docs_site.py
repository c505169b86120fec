"""The documentation site: it builds with warnings as errors, every public name has an API page,
and no internal link of the built site is broken.

The site is built once (with Sphinx's own ``build_main``, ``-W``, into a temporary
directory) unless ``VEP_DOCS_HTML`` names a finished build of it.  The public names
come from the package: ``vep_exact.__all__``, the ``__all__`` of the public
subpackages (families, fitting, reference) and the functions named like their
module (creep.creep, stress_history.stress_history, waveform.waveform); the pages
from the build's own inventory (``objects.inv``).  Internal links are checked by
Sphinx's ``linkcheck`` builder restricted to the site's own files, and their
``#anchors`` by reading the ids of the built pages.  The configuration is nitpicky:
with ``-W`` every cross-reference of the docstrings must resolve.
"""

from __future__ import annotations

import html
import importlib
import json
import os
import re
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote

# the docs stack is part of the test extra: a missing package fails here instead of skipping the site
import furo  # noqa: F401
import matplotlib  # noqa: F401
import myst_parser  # noqa: F401
import numpydoc  # noqa: F401
import pytest
import sphinx_gallery  # noqa: F401
from sphinx.cmd.build import build_main
from sphinx.util.inventory import InventoryFile

import vep_exact

DOCS = Path(__file__).resolve().parent.parent / "docs"
SUBPACKAGES = ("families", "fitting", "reference")
NAMED_LIKE_MODULE = ("creep.creep", "stress_history.stress_history", "waveform.waveform")


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    prebuilt = os.environ.get("VEP_DOCS_HTML")
    if prebuilt:
        return Path(prebuilt)
    out = tmp_path_factory.mktemp("site")
    html = out / "html"
    status = build_main(["-W", "-q", "-b", "html", "-d", str(out / "doctrees"), str(DOCS), str(html)])
    assert status == 0, "the documentation site does not build with warnings as errors (see the output above)"
    return html


def _inventory(html):
    with open(html / "objects.inv", "rb") as fh:
        inv = InventoryFile.load(fh, "", lambda base, uri: uri)
    out = {}
    for role, entries in inv.data.items() if hasattr(inv, "data") else inv.items():
        if not role.startswith("py:"):
            continue
        for name, item in entries.items():
            uri = getattr(item, "uri", None) or item[2]
            out[name] = uri.split("#")[0]
    return out


def public_names():
    """Every documented public name, as its full dotted name."""
    names = [f"vep_exact.{n}" for n in vep_exact.__all__ if n != "__version__"]
    for sub in SUBPACKAGES:
        mod = importlib.import_module(f"vep_exact.{sub}")
        for n in mod.__all__:
            same = n in vep_exact.__all__ and getattr(vep_exact, n) is getattr(mod, n)
            names.append(f"vep_exact.{n}" if same else f"vep_exact.{sub}.{n}")
    names += [f"vep_exact.{n}" for n in NAMED_LIKE_MODULE]
    return sorted(set(names))


def test_every_public_name_has_an_api_page(site):
    inv = _inventory(site)
    missing = [n for n in public_names() if n not in inv]
    assert not missing, f"public names without an API page: {missing}"
    no_file = [n for n in public_names() if not (site / inv[n]).is_file()]
    assert not no_file, f"API pages listed in objects.inv but not written: {no_file}"


def test_gallery_has_one_page_per_script_with_its_figure(site):
    scripts = sorted(p.stem for p in (DOCS / "gallery").glob("plot_*.py"))
    assert len(scripts) >= 9
    for stem in scripts:
        assert (site / "auto_examples" / f"{stem}.html").is_file(), stem
        assert list((site / "_images").glob(f"sphx_glr_{stem}_*.png")), f"{stem} drew no figure"


def test_no_broken_internal_link(site, tmp_path):
    """linkcheck on the site's own links: external ones (http, https, mailto) are not followed."""
    out = tmp_path / "linkcheck"
    status = build_main(["-q", "-b", "linkcheck", "-D", "linkcheck_ignore=^https?://,^mailto:",
                         "-d", str(tmp_path / "doctrees"), str(DOCS), str(out)])
    records = [json.loads(line) for line in (out / "output.json").read_text().splitlines() if line.strip()]
    assert records, "linkcheck found no link at all"
    broken = [r for r in records if r["status"] == "broken"]
    assert not broken, f"broken internal links: {broken}"
    # linkcheck leaves links to the site's own files unchecked: each must name a file of the build
    missing = []
    for r in records:
        target = r["uri"].split("#")[0]
        if not target or "://" in target or target.startswith("mailto:"):
            continue
        page = site / (r["filename"].rsplit(".", 1)[0] + ".html")
        if not (page.parent / target).exists() and not (DOCS / Path(r["filename"]).parent / target).exists():
            missing.append((r["filename"], r["uri"]))
    assert not missing, f"links to files that are not in the site: {missing}"
    assert status == 0


def test_tutorial_goes_from_a_sweep_to_creep_and_a_laos_file(site):
    """The worked tutorial: its page, its four figures (sweep, fit, creep, waveform), the fitted
    parameters of examples/sweep.csv (written for mu = 1700 Pa, eta = 30 Pa s, U_Y = 0.045, n = 2)
    and the exported .laos file, read back, giving the exact first harmonic."""
    stem = "plot_10_tutorial_sweep_to_laos"
    page = site / "auto_examples" / f"{stem}.html"
    assert page.is_file()
    assert len(list((site / "_images").glob(f"sphx_glr_{stem}_0*.png"))) >= 4
    text = html.unescape(page.read_text(encoding="utf-8"))
    for needle in ("mu = 1700 +/-", "eta = 30 +/-", "U_Y = 0.045 +/-", "n = 2 +/-", "omega=1.0;gamma=0.2;"):
        assert needle in text, needle
    pairs = re.findall(r"G'+ +exact ([0-9.]+) Pa, FFT of the file ([0-9.]+) Pa", text)
    assert len(pairs) == 2 and all(a == b for a, b in pairs), pairs


def test_paper_figures_drawn_at_build_time(site):
    from vep_exact.paper import FIGURES

    stem = "plot_11_paper_figures"
    assert (site / "auto_examples" / f"{stem}.html").is_file()
    assert len(list((site / "_images").glob(f"sphx_glr_{stem}_0*.png"))) == len(FIGURES)


class _Anchors(HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids, self.hrefs = set(), []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "a" and a.get("name"):
            self.ids.add(a["name"])
        if tag == "a" and a.get("href"):
            self.hrefs.append(a["href"])


def test_internal_links_reach_their_anchors(site):
    """Every link of the site to one of its own pages with a #fragment lands on an element of that id."""
    pages = {}
    for f in site.rglob("*.html"):
        p = _Anchors()
        p.feed(f.read_text(encoding="utf-8"))
        pages[f.resolve()] = p
    broken = []
    checked = 0
    for f, p in pages.items():
        for href in p.hrefs:
            if "://" in href or href.startswith(("mailto:", "javascript:")) or "#" not in href:
                continue
            path, frag = href.split("#", 1)
            if not frag:
                continue
            target = f if not path else (f.parent / unquote(path)).resolve()
            if target.suffix != ".html":
                continue
            checked += 1
            if target not in pages or unquote(frag) not in pages[target].ids:
                broken.append((str(f.relative_to(site.resolve())), href))
    assert checked > 1000, checked
    assert not broken, f"{len(broken)} links to missing anchors, e.g. {broken[:10]}"


def test_no_page_shows_a_theme_error(site):
    """The theme renders an error box in the page (not a build warning) for directives it refuses."""
    shown = [str(f.relative_to(site)) for f in site.rglob("*.html")
             if "Adding a table of contents in Furo" in f.read_text(encoding="utf-8")]
    assert not shown, shown
