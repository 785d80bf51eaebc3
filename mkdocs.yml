# The documentation site: `make docs` builds it into site/ (warnings are errors).
# Env pages, the command-line page and the README excerpts are made at build time by
# scripts/mkdocs_hooks.py.
site_name: Hearth
site_description: A fast, deterministic household simulator for conversational embodied agents
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - content.code.copy
    - navigation.sections
    - navigation.top
    - toc.follow

nav:
  - Home: index.md
  - Getting started: getting-started.md
  # Expanded by the hooks into the index and one page per registered env id.
  - Environments: envs/index.md
  - Benchmark:
      - Datasets and judging: benchmark.md
      - The TEACh rules: teach-rules.md
  - Agents and evaluation: agents.md
  - Learned policies: learning.md
  - Command line: cli.md
  - Results: results.md

hooks:
  - scripts/mkdocs_hooks.py

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true
            members_order: source
            heading_level: 4
            filters: ["!^_"]
