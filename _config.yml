title: "elastolab: moving elastic loads without the swing"
author: the elastolab team
copyright: "2026"
logo: ""
only_build_toc_files: true
# Sphinx walks the source tree: keep the venv, npm packages and copied assets out of it.
exclude_patterns: [_build, .venv, node_modules, book/_extra, "**.ipynb_checkpoints", Thumbs.db, .DS_Store]

execute:
  # Re-execute a notebook only when its code changed (jupyter-cache in _build/.jupyter_cache).
  execute_notebooks: cache
  timeout: 300
  allow_errors: false

bibtex_bibfiles:
  - book/references.bib

# The repository's address, written here only (the notebooks' Colab cells, pyproject.toml's urls and
# binder/ are checked against it by tests/test_course_setup.py). While the repository is not public,
# the repository, issues and launch buttons stay off: no dead links. To publish, set the address,
# then turn on use_repository_button, use_issues_button, binderhub_url and colab_url below.
repository:
  url: https://github.com/elastolab/elastolab   # must be a GitHub/GitLab/Bitbucket address
  path_to_book: ""
  branch: main

html:
  favicon: book/favicon.svg   # without one, browsers request /favicon.ico (a 404)
  use_repository_button: false
  use_issues_button: false
  use_download_button: true   # .ipynb and .md downloads on every page
  use_multitoc_numbering: true
  home_page_in_navbar: true

# Links only (the pages make no request to these services until a reader clicks); off while the
# repository is not public (set binderhub_url: https://mybinder.org and colab_url:
# https://colab.research.google.com then). thebe stays off: it loads its library from a CDN.
launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: ""
  colab_url: ""
  jupyterhub_url: ""   # set to your JupyterHub, e.g. https://hub.your-university.edu
  thebe: false

parse:
  myst_enable_extensions: [colon_fence, dollarmath, amsmath, linkify, substitution]

sphinx:
  local_extensions:
    authoryear: book/_ext   # bibliography labels that match the author-year citations
    static_explorer: book/_ext   # the explorers' static version, computed by elastolab at build time
  recursive_update: true   # merge html_theme_options below into Jupyter Book's instead of replacing them
  config:
    # Jupyter Book's default extensions without sphinx_thebe: it puts a script declaring
    # THEBE_JS_URL (an unpkg.com address) on every page, twice (a JavaScript error), even with
    # thebe off. Plus numbered exercises with hidden hints/solutions, and the bibliography.
    extensions:
      - sphinx_togglebutton
      - sphinx_copybutton
      - myst_nb
      - jupyter_book
      - sphinx_comments
      - sphinx_external_toc
      - sphinx.ext.intersphinx
      - sphinx_design
      - sphinx_book_theme
      - sphinxcontrib.bibtex
      - sphinx_exercise
      - authoryear   # book/_ext/authoryear.py (see local_extensions)
      - static_explorer   # book/_ext/static_explorer.py
    html_context:
      default_mode: auto   # follow the reader's light/dark setting (left empty: a console error)
    bibtex_reference_style: author_year
    bibtex_default_style: authoryear
    # Offline: every script comes from the site itself (book/assets.py copies them into
    # book/_extra/, which is copied to the site root). Sphinx prefixes relative script paths
    # with _static/, hence the "../".
    html_extra_path: [book/_extra]
    # Markdown that cells display (e.g. tables built by the package) is parsed as MyST,
    # not CommonMark, so that pipe tables render as tables.
    nb_render_markdown_format: myst
    # An explorer offers a live panel (widget view) and the static explorer's placeholder (text/html):
    # the book shows the static one, which works without a kernel (book/_ext/static_explorer.py).
    nb_mime_priority_overrides:
      - [html, text/html, 5]
    mathjax_path: ../mathjax/tex-mml-chtml.js
    html_js_files:
      - ["../a11y/a11y.js", {defer: defer}]   # book/a11y.js: the theme's markup made axe-clean
    nb_ipywidgets_js:
      ../ipywidgets/offline.js: {}
      ../ipywidgets/require.js: {}
      ../ipywidgets/embed-amd.js: {}
