"""The code's citations point inside the repository: each ``docs/references.md#anchor``
in src/ names a heading of that page (as MkDocs makes its anchors), and no citation names
a file the repository does not hold."""

import re
import unicodedata
from pathlib import Path

ROOT = Path(__file__).parents[1]
PAGE = ROOT / "docs" / "references.md"
CITE = re.compile(r"docs/references\.md(?:#([\w-]+))?")


def slug(title: str) -> str:
    """A heading's anchor as Python-Markdown's ``toc`` makes it (MkDocs' default)."""
    text = unicodedata.normalize("NFKD", title).encode("ascii", "ignore").decode("ascii")
    text = re.sub(r"[^\w\s-]", "", text).strip().lower()
    return re.sub(r"[-\s]+", "-", text)


def anchors() -> set[str]:
    """The anchors of the page's headings."""
    text = PAGE.read_text(encoding="utf-8")
    return {slug(m[1]) for m in re.finditer(r"^#{1,6} (.+?)\s*$", text, flags=re.M)}


def sources() -> dict[Path, str]:
    """Every source file of the package (Python and the protocol's .proto files)."""
    files = [*ROOT.joinpath("src").rglob("*.py"), *ROOT.joinpath("src").rglob("*.proto")]
    return {p: p.read_text(encoding="utf-8") for p in files}


def test_no_citation_names_a_file_outside_the_repository():
    gone = "REFERENCES" + ".md"
    cited = [str(p.relative_to(ROOT)) for p, text in sources().items() if gone in text]
    assert cited == []


def test_every_anchor_the_code_cites_is_a_heading_of_the_page():
    found = anchors()
    cites = {(str(p.relative_to(ROOT)), m[1]) for p, text in sources().items()
             for m in CITE.finditer(text)}
    assert len(cites) >= 6  # the field, the referee, rSoccer, FIRASim, moving, univector
    assert {a for _, a in cites} <= found, sorted(c for c in cites if c[1] not in found)


def test_the_slug_is_the_one_mkdocs_makes():
    try:
        from markdown.extensions.toc import slugify
    except ImportError:  # the docs extra is not installed
        return
    for title in ("Moving obstacles", "Table I", "Univector field", "rSoccer", "FIRASim"):
        assert slug(title) == slugify(title, "-")
