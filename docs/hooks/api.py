"""The API pages' docstrings as a reader sees them: a Sphinx role that a docstring writes
(``:class:`DiffDrive```) shows as its name in code, without the role's prefix, since the
docstrings are rendered as Markdown (``docstring_style: null`` in mkdocs.yml)."""

from __future__ import annotations

import re

_ROLE = re.compile(r":(?:py:)?(?:class|func|meth|mod|attr|data|obj|exc|const):(<code>)")


def on_page_content(html: str, page, config, files) -> str:
    """The mkdocs hook: each ``:role:<code>`` in a page's HTML left as its ``<code>``."""
    return _ROLE.sub(r"\1", html)
