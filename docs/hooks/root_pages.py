"""The repository root's CHANGELOG.md and CONTRIBUTING.md as pages of the site
(``changelog.md``, ``contributing.md``), without a copy under docs/ to drift.

They are written to be read on the repository's front page, so their links are relative to
the root: a link (or a picture) into ``docs/`` becomes the page's own link, and a link to another file of
the repository (``.ci/run``, ``pyproject.toml``), which the site does not hold, becomes that
path as code. A missing root file is a warning (``--strict`` fails on it), as is the nav's
page it leaves missing.
"""

from __future__ import annotations

import logging
import re
from pathlib import Path

from mkdocs.exceptions import PluginError
from mkdocs.structure.files import File

log = logging.getLogger("mkdocs.hooks.root_pages")

ROOT = Path(__file__).resolve().parents[2]
#: The root's file, and the page it becomes.
PAGES = {"CHANGELOG.md": "changelog.md", "CONTRIBUTING.md": "contributing.md"}

_INLINE = re.compile(r"(!?)\[([^\]\n]+)\]\(([^)\s]+)\)")
_REFERENCE = re.compile(r"^(\s{0,3}\[[^\]\n]+\]:\s*)(\S+)", re.MULTILINE)


def _outside(target: str) -> bool:
    """Whether a link leaves the repository (a URL, an e-mail) or stays on its page."""
    return target.startswith(("#", "mailto:")) or re.match(r"^[a-z][a-z0-9+.-]*://", target) \
        is not None


def _in_docs(target: str) -> str | None:
    """A root-relative link into docs/ as a link between pages; None for any other file."""
    path = target.removeprefix("./")
    return path.removeprefix("docs/") if path.startswith("docs/") else None


def rewrite(markdown: str) -> str:
    """A root page's Markdown with its links made to work from the site's root."""
    def inline(match: re.Match[str]) -> str:
        bang, text, target = match.groups()
        if _outside(target):
            return match.group(0)
        page = _in_docs(target)
        if page is not None:
            return f"{bang}[{text}]({page})"
        if bang:
            return match.group(0)  # a picture outside docs/: the build says it is missing
        path = target.split("#", 1)[0]
        return f"`{path}`" if text.strip("`") == path else f"{text} (`{path}`)"

    def reference(match: re.Match[str]) -> str:
        lead, target = match.groups()
        page = None if _outside(target) else _in_docs(target)
        return lead + (page if page is not None else target)

    return _REFERENCE.sub(reference, _INLINE.sub(inline, markdown))


def on_files(files, config):
    """The mkdocs hook: each root page added to the site's files, its links rewritten."""
    for name, uri in PAGES.items():
        source = ROOT / name
        if not source.is_file():
            log.warning(f"{name} is missing from the repository's root (the nav names "
                        f"{uri}, made from it by docs/hooks/root_pages.py)")
            continue
        if files.get_file_from_path(uri) is not None:
            raise PluginError(f"docs/{uri} exists: the page is made from the root's {name}")
        files.append(File.generated(config, uri,
                                    content=rewrite(source.read_text(encoding="utf-8"))))
    return files
