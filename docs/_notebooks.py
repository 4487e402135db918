"""MkDocs hook: a notebook is executed again only when something it can depend on changed.

mkdocs-jupyter executes every notebook of docs/tutorials in every build, unless its own cache
holds the page; that cache is keyed by the notebook's text and the plugin's options only, so
on its own it would show a page made by an older judo. This hook gives it a folder per hash
of the sources (docs/_gallery_cache.py: every file of ``src/judo/`` and ``examples/``, which
the notebooks import, and the versions of Python, numpy, scipy, casadi and matplotlib):
a rebuild on the same sources shows the executed pages kept by the last build, and any change
executes every notebook again. A fresh clone, as in CI, has no kept page and executes them
all; ``JUDO_GALLERY_CACHE=0 mkdocs build`` executes them regardless.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _gallery_cache import CACHE, sources_key  # noqa: E402  (docs/ is not a package)

NOTEBOOKS = CACHE.parent / "notebooks"


def notebook_cache(key: str) -> Path:
    """The folder of the executed pages made on the sources of ``key``; the folders of other
    keys are removed, since no build can show them."""
    for folder in NOTEBOOKS.glob("*"):
        if folder.name != key:
            shutil.rmtree(folder, ignore_errors=True)
    return NOTEBOOKS / key


def on_config(config):  # noqa: ANN001, ANN201  (the MkDocs hook signature)
    plugin = config.plugins.get("mkdocs-jupyter")
    if plugin is None:
        return config
    keep = os.environ.get("JUDO_GALLERY_CACHE") != "0"
    plugin.config["cache"] = keep
    if keep:
        plugin.config["cache_dir"] = str(notebook_cache(sources_key()))
    return config
