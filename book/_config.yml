# jupyter-book 1.x configuration. Notebooks are executed by papermill (make book)
# into book/executed/ before the build, so the book itself never executes code.
title: "flutterlab: coupled flutter analysis with 18 flutter derivatives"
author: the flutterlab developers
copyright: "2026"
only_build_toc_files: true

execute:
  execute_notebooks: "off"

parse:
  myst_enable_extensions:
    - amsmath
    - dollarmath
    - colon_fence
    - deflist

html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  use_download_button: false
  extra_footer: "Every table in this book is computed by the notebooks and checked in CI."

launch_buttons:
  notebook_interface: "classic"
  binderhub_url: ""
  colab_url: ""
  thebe: false

sphinx:
  # MathJax is served from the venv (sphinx-mathjax-offline), never from a CDN,
  # so the equations render when the HTML is opened without network.
  extra_extensions:
    - sphinx-mathjax-offline
  # the performance page's figure and tables, drawn from benchmarks/results/direct_scaling.csv at build time
  local_extensions:
    scaling_page: _ext
  config:
    mathjax_path: mathjax/tex-chtml.js
    # Markdown that a notebook displays (the remarks on the shipped data) is MyST, with its $math$.
    nb_render_markdown_format: myst
    html_show_copyright: true
    suppress_warnings: ["myst.header"]
