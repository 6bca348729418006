"""mkdocs hooks of the admsel site (mkdocs.yml ``hooks:``).

:func:`cli_reference` builds the CLI reference from the argparse parser, one section per
subcommand with its ``--help`` text; ``scripts/docs_tables.py`` writes it into docs/cli.md (the
``cli-reference`` block), so it is in the Markdown too, and a test fails while it is stale.
"""

from __future__ import annotations

import os
import re

def cli_reference() -> str:
    """Every subcommand's ``--help``, as Markdown (100 columns, whatever the terminal)."""
    os.environ["COLUMNS"] = "100"  # argparse wraps to the terminal width; fix it for a stable page
    from admsel.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    out = ["### `admsel`", "", "```text", parser.format_help().rstrip(), "```", ""]
    for name, p in sub.choices.items():
        out += [f"### `admsel {name}`", "", "```text", p.format_help().rstrip(), "```", ""]
    return "\n".join(out)


NOTEBOOK_LINK = re.compile(r'href="([\w.-]+)\.md(#[^"]*)?"')


def on_post_page(output: str, page, config) -> str:
    """A notebook's Markdown links to ``page.md`` (right in Jupyter) point at the built page on the site.

    mkdocs resolves the links of Markdown pages; mkdocs-jupyter renders a notebook's cells itself,
    so its links would stay ``.md`` and break.
    """
    if page.file.src_uri.endswith(".ipynb"):
        return NOTEBOOK_LINK.sub(lambda m: f'href="{m.group(1)}.html{m.group(2) or ""}"', output)
    return output
