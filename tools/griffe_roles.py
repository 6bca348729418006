"""A griffe extension for the API reference: Sphinx roles in docstrings become code spans.

admsel's docstrings cross-reference with Sphinx roles (``:func:`load```, ``:mod:`admsel.exact```),
which Markdown would print verbatim; the reference shows them as code.
"""

from __future__ import annotations

import re

import griffe

ROLE = re.compile(r":(?:func|class|meth|mod|data|attr|obj|exc):`~?([^`]+)`")


class SphinxRoles(griffe.Extension):
    def on_instance(self, *, obj, **kwargs) -> None:
        if obj.docstring is not None:
            obj.docstring.value = ROLE.sub(r"`\1`", obj.docstring.value)
