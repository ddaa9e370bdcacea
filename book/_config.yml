# Jupyter Book 1 configuration for the geogait book.
#
# The book is never built from this folder directly: the nox session `book`
# (noxfile.py) copies it to build/book/, giving each chapter notebook papermill's
# parameters cell, and builds there with
#   jupyter-book build build/book -W -n --keep-going --all
# so every warning fails the build. Everything the HTML needs is served
# locally (a subset of the MathJax of sphinx-mathjax-offline, copied by
# tools/geogait_sphinx.py; no launch/repository/download buttons, no analytics,
# no comments): the browser test fails on any request to a host other than
# 127.0.0.1, and on pages heavier than the limits in CONTRIBUTING.md ("Book pages").

title: "geogait: geometric gait design for sprawled quadrupeds"
author: the geogait team
copyright: "2024"
logo: ""
only_build_toc_files: true
exclude_patterns: [_build, Thumbs.db, .DS_Store, "**.ipynb_checkpoints"]

execute:
  # Outputs come from jupyter-cache (build/book/_build/.jupyter_cache), keyed on a
  # notebook's code cells and their metadata, where noxfile.py puts a hash of geogait/
  # and data/; noxfile.py runs the stale notebooks (two at a time) before the build,
  # so jupyter-book executes a notebook itself only when it is run on its own.
  execute_notebooks: cache
  timeout: 1800  # seconds per cell
  run_in_temp: true  # the notebooks write only into their out_dir (build/)

parse:
  myst_enable_extensions:
    - dollarmath
    - amsmath
    - colon_fence

bibtex_bibfiles:
  - references.bib

html:
  use_edit_page_button: false
  use_repository_button: false
  use_issues_button: false
  use_multitoc_numbering: true
  home_page_in_navbar: true
  extra_footer: ""
  announcement: ""
  analytics:
    google_analytics_id: ""
    plausible_analytics_domain: ""
  comments:
    hypothesis: false
    utterances: false

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  jupyterhub_url: ""
  thebe: false
  colab_url: ""
  deepnote_url: ""

# No repository: an empty URL keeps the theme from linking anywhere.
repository:
  url: ""
  path_to_book: ""
  branch: main

latex:
  latex_engine: xelatex
  use_jupyterbook_latex: true

sphinx:
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
    # tools/geogait_sphinx.py (noxfile.py puts tools/ on PYTHONPATH): animations as
    # <video preload="none">, figures linked to their SVG, alt text from captions, the
    # MathJax subset of sphinx-mathjax-offline (instead of loading that extension, which
    # copies all 24 MB), no font-awesome script, and it removes the duplicate inline
    # thebe <script> that throws a JavaScript error on every page
    - geogait_sphinx
  # merge the dictionaries below into jupyter-book's (html_theme_options)
  recursive_update: true
  config:
    # figures, tables and equations numbered by chapter (_toc.yml numbers the chapters)
    numfig: true
    numfig_secnum_depth: 1
    numfig_format:
      figure: "Figure %s"
      table: "Table %s"
      code-block: "Listing %s"
      section: "Section %s"
    math_numfig: true
    html_theme_options:
      # the download button links the page's source (_sources/, not copied) and "print to PDF"
      use_download_button: false
    # the sources of the pages (the executed notebooks) are not part of the site
    html_copy_source: false
    # allow display math $$...$$ inside a paragraph (jupyter-book's documented default;
    # parse: cannot set it in jupyter-book 1)
    myst_dmath_double_inline: true
    # a notebook that fails prints its traceback (and the build fails, -W)
    nb_execution_show_tb: true
    # numpydoc-style docstrings (napoleon)
    napoleon_numpy_docstring: true
    napoleon_google_docstring: false
    napoleon_use_rtype: false
    autodoc_member_order: bysource
    autodoc_typehints: description
    autodoc_default_options:
      show-inheritance: true
    # Nitpicky mode (-n) cannot resolve third-party types (numpy, scipy, ...)
    # without intersphinx, which would need the internet. Unresolved class
    # and object names outside the geogait namespace are therefore ignored;
    # broken references to geogait objects, documents, labels, equations and
    # citations still fail the build.
    nitpick_ignore_regex:
      - ["py:(class|obj|data|exc|func|meth|attr)", "(?!geogait\\.).*"]
    bibtex_reference_style: author_year
    bibtex_default_style: plain
    # text/markdown outputs of notebook cells (IPython.display.Markdown) are parsed as
    # MyST, so their tables and $math$ render like markdown cells (default: commonmark,
    # which leaves both raw)
    nb_render_markdown_format: myst
    html_show_sourcelink: false
    html_context:
      # without it pydata-sphinx-theme logs "Got invalid theme mode" as a console error
      default_mode: light
