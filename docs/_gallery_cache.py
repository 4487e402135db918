"""The gallery's kept runs: what each example printed and drew, in ``.cache/gallery/``.

A run is kept under a key that hashes everything that can change it: every file of
``examples/`` and ``src/judo/``, the gallery's own code (this module, docs/_gallery.py and the
tests' recorder, tests/examples/gallery.py), ``pyproject.toml``, and the versions of Python,
numpy, scipy, casadi and matplotlib. A run is shown only under the key it was made with, so
a change to any example or to judo makes every kept run stale, and the gallery runs the
examples again.

Two writers fill the cache: the docs build (docs/_gallery.py), which runs an example as
``python examples/NAME.py`` in a fresh folder, and the tests that run an example's ``main()``
the same way and check its results (tests/examples/gallery.py). CI runs the tests first, on
the same clone, so its docs build shows those runs instead of solving them again.
``JUDO_GALLERY_CACHE=0`` makes the docs build ignore every kept run.

This module needs the standard library only: the tests use it where MkDocs is not installed.
"""

from __future__ import annotations

import datetime
import hashlib
import importlib.metadata
import json
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CACHE = ROOT / ".cache" / "gallery"
# The packages whose versions can change what an example prints or draws.
PACKAGES = ("numpy", "scipy", "casadi", "matplotlib")
# The gallery's own code, which decides how an example is run and what of it is kept.
GALLERY_CODE = ("docs/_gallery.py", "docs/_gallery_cache.py", "tests/examples/gallery.py")


@dataclass(frozen=True)
class Run:
    """What one example printed and drew, and how long it ran.

    ``cached_on`` is the date of a kept run (None: a run of this build); ``by`` says who ran
    it: None for a docs build, or the test that ran it (its pytest node id).
    """

    output: str
    figures: list[Path]
    seconds: float
    cached_on: str | None = None
    by: str | None = None


def sources_key() -> str:
    """A hash of every input an example's run depends on, other than the example's name."""
    digest = hashlib.sha256()
    files = [ROOT / "pyproject.toml", *(ROOT / path for path in GALLERY_CODE)]
    for folder in (ROOT / "examples", ROOT / "src" / "judo"):
        files += sorted(
            path
            for path in folder.rglob("*")
            if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc"
        )
    for path in files:
        content = path.read_bytes() if path.is_file() else b"(absent)"
        digest.update(str(path.relative_to(ROOT)).encode() + b"\0" + content + b"\0")
    digest.update(sys.version.encode())
    for package in PACKAGES:
        digest.update(f"{package}={importlib.metadata.version(package)}".encode())
    return digest.hexdigest()


def example_key(name: str, sources: str | None = None) -> str:
    """The key of one example's run: the sources' key (computed if not given) and its name."""
    sources = sources_key() if sources is None else sources
    return hashlib.sha256(f"{sources} {name}".encode()).hexdigest()


def cached(name: str, key: str) -> Run | None:
    """The run of ``name`` kept under ``key``, or None (none kept, stale, or bypassed)."""
    folder = CACHE / name
    try:
        meta = json.loads((folder / "run.json").read_text())
    except (OSError, ValueError):
        return None
    if meta.get("key") != key or os.environ.get("JUDO_GALLERY_CACHE") == "0":
        return None
    figures = [folder / figure for figure in meta["figures"]]
    if not all(figure.is_file() for figure in figures):
        return None
    output = (folder / "output.txt").read_text()
    return Run(output, figures, float(meta["seconds"]), meta["date"], meta.get("by"))


def keep(name: str, key: str, run: Run) -> Run:
    """Store the run under ``.cache/gallery/name`` (replacing the earlier one), and return it
    with its figures read from there."""
    CACHE.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{name}-", dir=CACHE))
    for figure in run.figures:
        shutil.copy2(figure, staging / figure.name)
    (staging / "output.txt").write_text(run.output)
    meta = {
        "key": key,
        "seconds": run.seconds,
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "figures": [figure.name for figure in run.figures],
        "by": run.by,
    }
    (staging / "run.json").write_text(json.dumps(meta, indent=1))
    folder = CACHE / name
    shutil.rmtree(folder, ignore_errors=True)
    staging.rename(folder)
    figures = [folder / figure.name for figure in run.figures]
    return Run(run.output, figures, run.seconds, by=run.by)
