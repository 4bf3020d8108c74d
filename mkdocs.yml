# The docs site: `pip install ".[docs]" && mkdocs build --strict` (.ci/run builds it so).
# It builds and reads offline: no web fonts (font: false), no scripts or images from
# elsewhere (tests/docs/test_site.py checks the built pages); the search is Material's own,
# run in the reader's browser.
site_name: pfnav
site_description: Mobile robot navigation with artificial potential fields (Soares & Alsina)
docs_dir: docs
# Pages as page.html, not page/index.html: the built site reads from the disk too
# (file://), where a link to a folder would show the folder, not its page.
use_directory_urls: false
# The hooks are code, not pages of the site.
exclude_docs: |
  hooks/
# The development notes are built (links to them work) but are not in the navigation.
not_in_nav: |
  notes/*
# A broken link, an anchor that is not on its page, a page that is not in the navigation:
# each is a warning, and `--strict` (above, and in .ci/run) makes a warning fail the build.
validation:
  nav:
    omitted_files: warn
    not_found: warn
    absolute_links: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn

theme:
  name: material
  font: false
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - navigation.footer
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      toggle:
        icon: material/brightness-7
        name: Dark mode
    - scheme: slate
      toggle:
        icon: material/brightness-4
        name: Light mode

hooks:
  # docs/cli.md rendered from the typer app at build time (and checked to be current)
  - docs/hooks/cli.py
  # CHANGELOG.md and CONTRIBUTING.md of the repository's root shown as pages
  - docs/hooks/root_pages.py
  # the docstrings' Sphinx roles (:class:`X`) shown as the name alone
  - docs/hooks/api.py

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            # The house's docstrings are descriptions, not Google or NumPy sections:
            # rendered as they are written.
            docstring_style: null
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            show_symbol_type_heading: true
            show_symbol_type_toc: true
            show_signature_annotations: true
            separate_signature: true
            signature_crossrefs: true
            members_order: source
            filters: ["!^_"]
            heading_level: 2

markdown_extensions:
  - toc:
      permalink: true
  - admonition
  - attr_list
  - md_in_html
  - tables
  - def_list
  - footnotes
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.superfences

nav:
  - Home: index.md
  - Quick start: quickstart.md
  - Scenario files: scenarios.md
  - The paper: paper.md
  - Planning methods: methods.md
  - The Navigator:
      - The Navigator: navigator.md
      - Settings reference: settings.md
  - Simulate: simulate.md
  - The match: match.md
  - The viewer: viewer.md
  - Tuning and Dask: tuning.md
  - FIRASim: firasim.md
  - Environments: envs.md
  - Command line: cli.md
  - Architecture: architecture.md
  - References: references.md
  - API:
      - api/index.md
      - pfnav: api/pfnav.md
      - pfnav.robot: api/robot.md
      - pfnav.soccer: api/soccer.md
      - pfnav.envs: api/envs.md
      - pfnav.vss: api/vss.md
      - pfnav.tune: api/tune.md
      - pfnav.server: api/server.md
  - Benchmarks:
      - benchmarks/index.md
      - Quality: benchmarks/quality.md
      - Speed: benchmarks/speed.md
      - Navigator: benchmarks/navigator.md
      - Motion: benchmarks/motion.md
      - Match: benchmarks/match.md
      - Restarts: benchmarks/restarts.md
      - Targets: benchmarks/targets.md
      - Scale: benchmarks/scale.md
      - FIRASim client: benchmarks/vss.md
      - Environments: benchmarks/envs.md
  - Changelog: changelog.md
  - Contributing: contributing.md
