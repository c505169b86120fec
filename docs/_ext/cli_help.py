"""``.. vep-help:: [COMMAND]``: the ``vep [COMMAND] --help`` text as a literal block, at build time.

The text comes from :func:`vep_exact.cli.build_parser`, so the page can never
disagree with the installed command line.
"""

from __future__ import annotations

import argparse
import os

from docutils import nodes
from sphinx.util.docutils import SphinxDirective


def help_text(command=None):
    """The help of ``vep`` (command None) or of one sub-command, at a fixed width of 100 columns."""
    from vep_exact.cli import build_parser

    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "100"
    try:
        parser = build_parser()
        if command is None:
            return parser.format_help()
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                return action.choices[command].format_help()
        raise KeyError(command)
    finally:
        if old is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = old


class VepHelp(SphinxDirective):
    optional_arguments = 1
    has_content = False

    def run(self):
        command = self.arguments[0] if self.arguments else None
        text = help_text(command)
        block = nodes.literal_block(text, text)
        block["language"] = "text"
        return [block]


def setup(app):
    app.add_directive("vep-help", VepHelp)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
