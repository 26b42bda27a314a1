# Jupyter Book 1.x configuration of the railvib companion book.
title: "railvib: active vibration control of flexible railway vehicles"
author: "The railvib project"
copyright: "2026"
only_build_toc_files: true
bibtex_reference_style: author_year
bibtex_bibfiles:
  - references.bib

exclude_patterns: [_build, .venv, .pytest_cache, .git, "**.ipynb_checkpoints", README.md, tests, benchmarks, .ci]

execute:
  # Every number in the book is computed when the chapters run; unchanged
  # chapters are served from the cache.
  execute_notebooks: cache
  timeout: 900
  allow_errors: false

parse:
  myst_enable_extensions:
    - dollarmath
    - amsmath

sphinx:
  extra_extensions:
    # Serves MathJax 3 from the book itself, so equations typeset offline.
    - sphinx-mathjax-offline
  config:
    html_show_copyright: false
    suppress_warnings: ["mystnb.unknown_mime_type"]
    nb_execution_show_tb: true

html:
  use_issues_button: false
  use_repository_button: false
  home_page_in_navbar: true

launch_buttons:
  notebook_interface: classic
