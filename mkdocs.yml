site_name: pcspark
site_description: Open, fast, validated simulator of electric sparking between pantograph and catenary
repo_name: pcspark
docs_dir: docs
exclude_docs: |
  _ext/
strict: true

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.suggest

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - User guide:
      - Catenary and line files: guide/catenary.md
      - The spark model: guide/spark.md
      - Arcs and NQ: guide/arcs.md
      - Sparks along the line: guide/line-map.md
      - Dynamics: guide/dynamics.md
      - Wind: guide/wind.md
      - The vehicle–grid model: guide/grid.md
      - Studies and sampling: guide/studies.md
      - Running on a Dask cluster: guide/dask.md
      - Command line: guide/cli.md
  - Tutorials:
      - Spark rate of a measured force: tutorials/spark_rate_of_a_force_series.ipynb
      - A chained study and its plots: tutorials/chained_study.ipynb
      - Sobol study on a cached force: tutorials/sobol_cached_force.ipynb
      - Where does my line spark?: tutorials/where_does_my_line_spark.ipynb
  - Theory and modelling choices:
      - Spark model: model.md
      - Pantograph–catenary dynamics: dynamics.md
      - Wear of wire and strips: wear.md
      - Vehicle–grid model: grid.md
      - Studies at scale: studies.md
  - Validation: validation.md
  - Reproduction of the paper: reproduction.md
  - API reference:
      - pcspark: api/pcspark.md
      - pcspark.spark: api/spark.md
      - pcspark.arc: api/arc.md
      - pcspark.dynamics: api/dynamics.md
      - pcspark.survey: api/survey.md
      - pcspark.linemap: api/linemap.md
      - pcspark.acceptance: api/acceptance.md
      - pcspark.wear: api/wear.md
      - pcspark.wind: api/wind.md
      - pcspark.grid: api/grid.md
      - pcspark.materials: api/materials.md
      - pcspark.series: api/series.md
      - pcspark.plot: api/plot.md
      - pcspark.study: api/study.md
      - pcspark.errors: api/errors.md
  - Changelog: changelog.md

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

plugins:
  - search
  - mkdocs-jupyter:
      execute: true
      allow_errors: false
      include_source: true
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            extensions:
              - docs/_ext/sphinx_roles.py:SphinxRoles
            docstring_style: numpy
            allow_inspection: false
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
