site_name: pareto_rovers
site_description: Multi-rover lunar exploration as a two-objective problem; whole Pareto fronts computed, stored, compared and plotted.
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Getting started: index.md
  - Scenario files: scenarios.md
  - Methods: methods.md
  - Budgets and progress: budgets.md
  - Sweeps and Dask: sweeps.md
  - Exploring and choosing: explore.md
  - Stress (noise, lost links, lost rovers): stress.md
  - The model: model.md
  - Benchmarks: benchmarks.md
  - Experiments: experiments.md
  - Development: development.md
  - API reference: api.md
hooks:
  - docs/hooks.py
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
