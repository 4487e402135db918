# The documentation site: `pip install -e ".[docs]" && mkdocs build --strict` (CI: .ci/run).
# The build runs every example of examples/ for the gallery (docs/_gallery.py), unless a run
# on the same sources is kept in .cache/gallery (keyed by a hash of examples/, src/judo/, the
# gallery's code and the package versions: docs/_gallery_cache.py), as the tests that run an
# example leave it, CI running them first; and it executes the notebooks of docs/tutorials
# (mkdocs-jupyter) unless a page executed on the same sources is kept (docs/_notebooks.py),
# so neither can rot; it needs no network.
# MkDocs rather than Sphinx: the docstrings and README are Markdown-flavoured (backticks, not
# reST roles), mkdocstrings renders them without a reST rewrite, README's own sections are
# included unchanged (pymdownx.snippets), and --strict turns every broken link, failed
# include and docstring mismatch into an error.
site_name: judo
site_description: Dynamic optimisation (optimal control) in Python
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  _*.py
theme:
  name: material
  font: false            # no web fonts fetched: the site works offline
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
  palette:
    primary: blue grey
# Mathematics: written $...$ and $$...$$ in the pages (arithmatex) and the notebooks, and
# typeset by the KaTeX vendored in docs/assets/katex (no network: no CDN script).
extra_javascript:
  - assets/katex/katex.min.js
  - assets/katex/auto-render.min.js
  - assets/katex/render.js
extra_css:
  - assets/katex/katex.min.css
hooks:
  - docs/_gallery.py
  - docs/_notebooks.py
plugins:
  - search
  - mkdocs-jupyter:
      execute: true
      allow_errors: false
      include: ["tutorials/*.ipynb"]
      include_source: true
      # mkdocs-jupyter's own cache would key a page by the notebook's text alone and show it
      # after judo changed; docs/_notebooks.py turns it on in a folder per hash of judo's and
      # the examples' sources, so a page is executed again whenever anything it runs changed.
      cache: false
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: google
            extensions:
              - docs/_griffe_doctest.py:DoctestFences
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            show_signature_annotations: true
            separate_signature: true
            signature_crossrefs: true
            inherited_members: true
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            show_if_no_docstring: false
            heading_level: 2
markdown_extensions:
  - pymdownx.arithmatex:
      generic: true
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
nav:
  - Home: index.md
  - Getting started: guide/getting-started.md
  - Language reference: guide/language.md
  - Solver guide: guide/solver.md
  - Options: guide/options.md
  - Statuses: guide/statuses.md
  - Results: guide/results.md
  - Batch and Dask: guide/batch.md
  - Model-predictive control: guide/mpc.md
  - Sensitivities: guide/sensitivity.md
  - Tutorials:
      - The cart-pole tour: tutorials/cart_pole_tour.ipynb
      - The Space Shuttle reentry: tutorials/space_shuttle.ipynb
      - A multi-phase launch: tutorials/launch.ipynb
      - A batch sweep: tutorials/batch_sweep.ipynb
      - Model-predictive control: tutorials/mpc.ipynb
  - Gallery:
      - gallery/index.md
      - gallery/cart_pole.md
      - gallery/space_shuttle.md
      - gallery/goddard.md
      - gallery/launch.md
      - gallery/cart_pole_sweep.md
      - gallery/methanol.md
      - gallery/attitude_slew.md
      - gallery/river_crossing.md
      - gallery/mpc_cart_pole.md
      - gallery/shuttle_sensitivity.md
  - API reference:
      - judo: api/judo.md
      - judo.interesso: api/interesso.md
      - judo.interface: api/interface.md
      - judo.batch: api/batch.md
      - judo.mpc: api/mpc.md
      - judo.problems: api/problems.md
