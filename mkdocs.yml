site_name: admsel
site_description: Admittance control laws for force-guided assembly that are guaranteed, not tuned.
docs_dir: docs
site_dir: site
# Plain file URLs, so that the built site also reads from disk (file://) without a server.
use_directory_urls: false
strict: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tutorial: tutorial.ipynb
  - The spec format: spec.md
  - CLI: cli.md
  - Reports: reports.md
  - Python API: api.md
  - Theory:
      - The conditions: conditions.md
      - The whole insertion: insertion.md
      - From a matrix to a device: device.md
  - Reproducing the paper: reproduction.md
  - Results: results.md
  - Spatial insertion: spatial.md
  - Performance: performance.md
  - Limitations: limitations.md

extra_css:
  - stylesheets/extra.css

theme:
  name: material
  font: false          # no web fonts: the site builds and reads offline
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.suggest
  palette:
    - scheme: default
      primary: indigo

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.inlinehilite

hooks:
  - tools/mkdocs_hooks.py

plugins:
  - search
  - mkdocs-jupyter:
      include: ["*.ipynb"]
      execute: true
      allow_errors: false
      cache: false
      include_requirejs: false
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
            heading_level: 2
            extensions:
              - tools/griffe_roles.py:SphinxRoles
