"""The docs site (mkdocs.yml, docs/): it builds strictly, it fetches nothing from outside
when read, and its generated command-line page is what the typer app renders now.

The build needs the ``docs`` extra (``pip install ".[docs]"``), which the README's test
command does not install: without mkdocs those tests skip, unless ``PFNAV_REQUIRE_DOCS=1``
(``.ci/run`` sets it in its docs step), where a skip would hide a broken site.
"""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
HOOKS = ROOT / "docs" / "hooks"


def _hook(name: str):
    """A module of docs/hooks/, loaded from its file (the hooks are not a package)."""
    spec = importlib.util.spec_from_file_location(f"docs_hooks_{name}", HOOKS / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _need_mkdocs() -> None:
    """Skip without the docs extra, or fail where it is required."""
    if importlib.util.find_spec("mkdocs") and importlib.util.find_spec("material") \
            and importlib.util.find_spec("mkdocstrings_handlers"):
        return
    reason = 'the docs extra is not installed (pip install ".[docs]")'
    if os.environ.get("PFNAV_REQUIRE_DOCS") == "1":
        pytest.fail(f"PFNAV_REQUIRE_DOCS=1 but {reason}")
    pytest.skip(reason)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The site built with ``mkdocs build --strict`` into a temporary folder: (the
    completed process, the folder). Not with ``-q``: mkdocs counts the warnings it logs,
    and at ``-q`` it logs none, so a strict build with warnings would pass."""
    _need_mkdocs()
    out = tmp_path_factory.mktemp("site")
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1",
               PYTHONPATH=os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]))
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict",
                           "-f", str(ROOT / "mkdocs.yml"), "-d", str(out)],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    return done, out


def test_the_site_builds_strictly(built):
    done, out = built
    assert done.returncode == 0, done.stderr[-4000:]
    assert (out / "index.html").is_file() and (out / "cli.html").is_file()
    # the API pages are mkdocstrings' render of the docstrings, not empty pages
    robot = (out / "api" / "robot.html").read_text(encoding="utf-8")
    assert "pfnav.robot.navigator.Navigator" in robot and "Drives a differential" in robot
    # a docstring's Sphinx role shows as the name alone (docs/hooks/api.py)
    assert ":class:<code>" not in robot


class _Fetches(HTMLParser):
    """What a page makes the browser fetch: every ``src``/``srcset``/``data``/``poster``
    and a ``<link>``'s ``href``, and any ``url(...)`` in a ``style``."""

    def __init__(self) -> None:
        super().__init__()
        self.urls: list[str] = []

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if value is None:
                continue
            if name in ("src", "data", "poster") or (tag == "link" and name == "href"):
                self.urls.append(value)
            elif name == "srcset":
                self.urls += [part.split()[0] for part in value.split(",") if part.strip()]
            elif name == "style":
                self.urls += re.findall(r"url\(\s*['\"]?([^'\")]+)", value)


_REMOTE = re.compile(r"^(?:https?:)?//", re.IGNORECASE)


def remote_fetches(html: str) -> list[str]:
    """The URLs of a page's fetches that leave the machine (http://, https://, //host)."""
    parser = _Fetches()
    parser.feed(html)
    inline_css = re.findall(r"<style[^>]*>(.*?)</style>", html, re.DOTALL | re.IGNORECASE)
    css_urls = [u for css in inline_css for u in re.findall(r"url\(\s*['\"]?([^'\")]+)", css)]
    css_urls += re.findall(r"@import\s+['\"]([^'\"]+)", " ".join(inline_css))
    return [u for u in parser.urls + css_urls if _REMOTE.match(u.strip())]


def test_the_offline_check_finds_what_it_is_meant_to():
    page = ('<link rel="stylesheet" href="https://fonts.example/x.css">'
            '<script src="//cdn.example/a.js"></script><img src="../pic.png">'
            '<img srcset="a.png 1x, https://x.example/b.png 2x">'
            '<a href="https://doi.org/10.1/x">the paper</a><link rel="icon" href="f.png">'
            '<style>@import "https://f.example/c.css"; p{background:url(http://i.example/b)}'
            '</style>')
    assert remote_fetches(page) == ["https://fonts.example/x.css", "//cdn.example/a.js",
                                    "https://x.example/b.png", "http://i.example/b",
                                    "https://f.example/c.css"]


def test_the_built_site_fetches_nothing_from_outside(built):
    done, out = built
    assert done.returncode == 0, done.stderr[-4000:]
    pages = sorted(out.rglob("*.html"))
    assert len(pages) > 20
    found = {str(p.relative_to(out)): remote_fetches(p.read_text(encoding="utf-8"))
             for p in pages}
    assert {page: urls for page, urls in found.items() if urls} == {}
    # nor do the theme's style sheets and scripts (web fonts, an @import, a CDN)
    for asset in sorted(out.rglob("*.css")) + sorted(out.rglob("*.js")):
        text = asset.read_text(encoding="utf-8", errors="replace")
        assert not re.search(r"url\(\s*['\"]?(?:https?:)?//|@import\s+url\(\s*['\"]?https?:|"
                             r"fonts\.(?:googleapis|gstatic)\.com", text), asset


def test_the_cli_page_is_what_the_typer_app_renders_now():
    cli = _hook("cli")
    page = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    assert page == cli.render(), "docs/cli.md is stale: run python docs/hooks/cli.py"


def test_the_cli_page_has_every_command_and_every_option():
    import typer

    from pfnav.cli import app
    from pfnav.options import HIDDEN_ALIASES

    page = _hook("cli").render()

    def walk(command, path):
        yield path, command
        for name, sub in getattr(command, "commands", {}).items():
            yield from walk(sub, [*path, name])

    for path, command in walk(typer.main.get_command(app), ["pfnav"]):
        anchor = "-".join(path[1:]) or "pfnav"
        heading = f"`{' '.join(path)}` {{#{anchor}}}"
        assert heading in page, heading
        section = page.split(heading, 1)[1].split("\n#", 1)[0]
        for param in command.params:
            if param.param_type_name != "option" or "--help" in param.opts:
                continue
            for name in set(param.opts) - HIDDEN_ALIASES:
                assert f"`{name}`" in section, (path, name)
            if param.min is not None and param.max is not None:
                assert f"{param.min} to {param.max}" in section, (path, param.opts)
            elif param.min is not None:
                assert f"≥ {param.min}" in section, (path, param.opts)
    # a range is shown as the option allows it: -n/--count's, from options.py
    assert "| `-n`, `--count` |" in page and "| 1 to 100000 |" in page
    assert "`--n`" not in page  # the old spelling stays out of the help, and of the page


def test_the_cli_check_fails_on_a_stale_page(tmp_path, monkeypatch, capsys):
    cli = _hook("cli")
    monkeypatch.setattr(cli, "PAGE", tmp_path / "cli.md")
    assert cli.main(["--check"]) == 1
    assert cli.main([]) == 0 and cli.main(["--check"]) == 0
    (tmp_path / "cli.md").write_text(cli.render().replace("--seed", "--sede"), encoding="utf-8")
    assert cli.main(["--check"]) == 1
    assert "stale" in capsys.readouterr().err


def test_the_config_makes_a_broken_link_or_anchor_fail_and_stays_offline():
    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"))
    assert config["theme"]["name"] == "material" and config["theme"]["font"] is False
    validation = config["validation"]
    assert set(validation["links"].values()) == {"warn"}, validation["links"]
    assert {"not_found", "anchors", "absolute_links", "unrecognized_links"} <= \
        set(validation["links"])
    assert validation["nav"] == {"omitted_files": "warn", "not_found": "warn",
                                 "absolute_links": "warn"}
    assert "notes/*" in config["not_in_nav"]
    # no script or style sheet from elsewhere added to the theme's
    assert not config.get("extra_javascript") and not config.get("extra_css")
    assert "analytics" not in config.get("extra", {})
    # the .ci/run docs step builds it strictly
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert 'pip install ".[docs]" && mkdocs build --strict' in ci


def _nav_pages(nav) -> list[str]:
    """Every page a nav names, in order."""
    out: list[str] = []
    for item in nav:
        value = next(iter(item.values())) if isinstance(item, dict) else item
        out += _nav_pages(value) if isinstance(value, list) else [value]
    return out


def test_the_nav_names_every_page_of_the_agreed_tree():
    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"))
    pages = _nav_pages(config["nav"])
    assert len(pages) == len(set(pages)), "a page twice in the nav"
    agreed = {"index.md", "quickstart.md", "scenarios.md", "paper.md", "methods.md",
              "navigator.md", "settings.md", "simulate.md", "match.md", "viewer.md",
              "tuning.md", "firasim.md", "envs.md", "cli.md", "architecture.md",
              "references.md", "benchmarks/index.md", "changelog.md", "contributing.md"}
    assert agreed <= set(pages), sorted(agreed - set(pages))
    # one API page per file under docs/api, and every bench has its page
    api = {f"api/{p.name}" for p in (ROOT / "docs" / "api").glob("*.md")}
    assert api == {p for p in pages if p.startswith("api/")}
    from pfnav.benchcli import bench_app

    benches = {f"benchmarks/{c.name}.md" for c in bench_app.registered_commands}
    assert benches <= set(pages), sorted(benches - set(pages))


def test_a_root_page_s_links_work_from_the_site():
    _need_mkdocs()
    rewrite = _hook("root_pages").rewrite
    text = ("See [the layers](docs/architecture.md#layers), [CI](.ci/run), "
            "[`pyproject.toml`](pyproject.toml), [the paper](https://doi.org/10.1/x), "
            "[below](#install) and ![a figure](docs/figures/fig7-paper-3.png).\n"
            "[ref]: docs/cli.md\n")
    assert rewrite(text) == (
        "See [the layers](architecture.md#layers), CI (`.ci/run`), `pyproject.toml`, "
        "[the paper](https://doi.org/10.1/x), [below](#install) and "
        "![a figure](figures/fig7-paper-3.png).\n[ref]: cli.md\n")


def _all(module: str) -> set[str]:
    """A package's ``__all__``, read from its source (nothing imported)."""
    import ast

    path = ROOT / "src" / Path(*module.split(".")) / "__init__.py"
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "__all__"
                                                for t in node.targets):
            return set(ast.literal_eval(node.value))
    raise AssertionError(f"{module} has no __all__")


def _documented(*pages: str) -> set[str]:
    """The objects the API pages render (``::: pfnav.x.y``), by their last name."""
    names = set()
    for page in pages:
        for line in (ROOT / "docs" / "api" / page).read_text(encoding="utf-8").splitlines():
            if line.startswith("::: "):
                names.add(line[4:].strip().rsplit(".", 1)[-1])
    return names


@pytest.mark.parametrize("module, pages", [
    ("pfnav", ("pfnav.md", "robot.md")), ("pfnav.robot", ("robot.md",)),
    ("pfnav.soccer", ("soccer.md",)), ("pfnav.envs", ("envs.md",))])
def test_every_public_name_has_its_api_entry(module, pages):
    missing = _all(module) - {"__version__"} - _documented(*pages)
    assert not missing, f"{module}: {sorted(missing)} not on docs/api/{pages[0]}"
