"""A sphinx-gallery image scraper for figures pyplot does not know of.

The library draws on pyplot-free :class:`matplotlib.figure.Figure` objects
(:func:`vep_exact.plotting.new_figure`: ``FitResult.plot``, ``plot_fit``) and
``vep paper`` (:func:`vep_exact.paper.generate`) saves its figures as PNG
files; sphinx-gallery's matplotlib scraper sees only pyplot's figures.  After
each code block this scraper takes every global variable of the example that
holds such a ``Figure``, or the path (``str`` or :class:`os.PathLike`) of an
existing ``.png`` file, not shown yet, writes it to the gallery's next image
name and embeds it, in the order the variables were assigned.  It runs before
the matplotlib scraper, while pyplot's figures are still open, so that it can
tell them apart.
"""

from __future__ import annotations

import os
import shutil

from sphinx_gallery.scrapers import figure_rst

_shown: set[tuple[str, object]] = set()     # (example source, png path or id of a Figure) already embedded


def _pyplot_figures():
    import sys

    plt = sys.modules.get("matplotlib.pyplot")
    return {id(plt.figure(n)) for n in plt.get_fignums()} if plt is not None else set()


def png_scraper(block, block_vars, gallery_conf, **kwargs):
    from matplotlib.figure import Figure

    example = str(block_vars.get("src_file", ""))
    managed = _pyplot_figures()            # open pyplot figures: left to the matplotlib scraper (run next)
    names = []
    for value in list(block_vars["example_globals"].values()):
        if isinstance(value, Figure):
            key = id(value)
            if (example, key) in _shown:
                continue
            _shown.add((example, key))      # a pyplot figure too: the matplotlib scraper shows it
            if key in managed:
                continue
            dest = next(block_vars["image_path_iterator"])
            value.savefig(dest)
            names.append(dest)
        elif isinstance(value, (str, os.PathLike)):
            path = os.fspath(value)
            if path.lower().endswith(".png") and os.path.isfile(path) and (example, path) not in _shown:
                _shown.add((example, path))
                dest = next(block_vars["image_path_iterator"])
                shutil.copyfile(path, dest)
                names.append(dest)
    return figure_rst(names, gallery_conf["src_dir"]) if names else ""
