"""MkDocs hook: the gallery, one page per script of examples/, made by running it.

Each example runs as a user would run it (``python examples/NAME.py``, in a fresh folder,
matplotlib headless); its page shows its narrative (the module docstring), what it printed,
every figure it wrote, and its source. A failing example fails the build, so the gallery
cannot show what the code no longer does.

The runs start when the build does (``on_config``), two at a time, and go on while MkDocs
reads the other pages (the API reference is the slow one); each gallery page waits for its own
run when it is read (``on_page_read_source``), and registers its figures then, before its
links are checked and the site's files copied.

A run's output and figures are kept in ``.cache/gallery/`` (git ignores it), keyed by a hash
of everything that can change them: every file of ``examples/`` and ``src/judo/``, this hook,
``pyproject.toml``, and the versions of Python, numpy, scipy, casadi and matplotlib. A later
build with the same key shows the kept run (its page says so, with the run's date) instead of
solving again; any change to an example or to judo makes a new key, so no page shows a stale
figure. A fresh clone has no cache and runs every example, as CI does (``.ci/run``).
``JUDO_GALLERY_CACHE=0 mkdocs build`` runs them all regardless.
"""

from __future__ import annotations

import ast
import datetime
import hashlib
import importlib.metadata
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from mkdocs.structure.files import File, Files

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _problems import STATEMENTS  # noqa: E402  (docs/ is not a package)

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = [
    "cart_pole",
    "space_shuttle",
    "goddard",
    "launch",
    "cart_pole_sweep",
    "attitude_slew",
    "river_crossing",
    "methanol",
    "mpc_cart_pole",
    "shuttle_sensitivity",
]
_TEMP = tempfile.TemporaryDirectory(prefix="judo-gallery-")
CACHE = ROOT / ".cache" / "gallery"
# The packages whose versions can change what an example prints or draws.
PACKAGES = ("numpy", "scipy", "casadi", "matplotlib")


@dataclass(frozen=True)
class Run:
    """What one example printed and drew, how long it ran, and when (None: in this build)."""

    output: str
    figures: list[Path]
    seconds: float
    cached_on: str | None = None


# The examples run in the background from the start of the build (two at a time), while
# MkDocs reads the other pages; a gallery page waits for its own run only when it is read.
_POOL = ThreadPoolExecutor(2)
_RUNS: dict[str, Future[Run]] = {}
_KEYS: dict[str, str] = {}  # the sources' key each run was submitted with
_FILES: list[Files] = []


def sources_key() -> str:
    """A hash of every input an example's run depends on, other than the example's name."""
    digest = hashlib.sha256()
    files = [ROOT / "docs" / "_gallery.py", ROOT / "pyproject.toml"]
    for folder in (ROOT / "examples", ROOT / "src" / "judo"):
        files += sorted(
            path
            for path in folder.rglob("*")
            if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc"
        )
    for path in files:
        digest.update(str(path.relative_to(ROOT)).encode() + b"\0" + path.read_bytes() + b"\0")
    digest.update(sys.version.encode())
    for package in PACKAGES:
        digest.update(f"{package}={importlib.metadata.version(package)}".encode())
    return digest.hexdigest()


def _cached(name: str, key: str) -> Run | None:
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
    return Run(output, figures, float(meta["seconds"]), meta["date"])


def _keep(name: str, key: str, run: Run) -> Run:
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
    }
    (staging / "run.json").write_text(json.dumps(meta, indent=1))
    folder = CACHE / name
    shutil.rmtree(folder, ignore_errors=True)
    staging.rename(folder)
    return Run(run.output, [folder / figure.name for figure in run.figures], run.seconds)


def _run(name: str, key: str) -> Run:
    kept = _cached(name, key)
    if kept is not None:
        return kept
    folder = Path(_TEMP.name) / name
    folder.mkdir(parents=True, exist_ok=True)
    env = {**os.environ, "MPLBACKEND": "Agg"}
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / f"{name}.py")],
        cwd=folder,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    if done.returncode != 0:
        raise RuntimeError(f"examples/{name}.py failed in the docs build:\n{done.stderr}")
    run = Run(done.stdout, sorted(folder.glob("*.png")), time.perf_counter() - start)
    return _keep(name, key, run)


def _page(name: str, run: Run) -> str:
    source = (ROOT / "examples" / f"{name}.py").read_text()
    doc = ast.get_docstring(ast.parse(source)) or name
    title, _, body = doc.partition("\n")
    lines = [f"# {title.rstrip('.')}", "", body.strip(), ""]
    if name in STATEMENTS:
        lines += ["## The problem", "", STATEMENTS[name].strip(), "", "## The run", ""]
    lines += [
        f"Run it from a checkout with `python examples/{name}.py`. {_page_when(run)}",
        "",
        "```text",
        run.output.rstrip(),
        "```",
        "",
    ]
    for figure in run.figures:
        lines += [f"![{figure.stem}]({figure.name})", ""]
    lines += ["## The script", "", "```python", source.rstrip(), "```", ""]
    return "\n".join(lines)


def _page_when(run: Run) -> str:
    """Where the page's output comes from: this build, or an earlier one on the same sources."""
    if run.cached_on is None:
        return f"In this site's build it ran in {run.seconds:.1f} s and printed:"
    return (
        f"Run by the docs build of {run.cached_on} from the same sources (judo, the examples "
        f"and the numerical packages unchanged since: see docs/_gallery.py), it ran in "
        f"{run.seconds:.1f} s and printed:"
    )


def _index() -> str:
    lines = [
        "# Gallery",
        "",
        "Every script of `examples/`, run by the docs build itself: what each prints and the "
        "figures it writes are those of the code in this repository.",
        "",
    ]
    for name in EXAMPLES:
        source = (ROOT / "examples" / f"{name}.py").read_text()
        title = (ast.get_docstring(ast.parse(source)) or name).partition("\n")[0]
        lines.append(f"- [{name}]({name}.md): {title}")
    return "\n".join(lines) + "\n"


def on_config(config):  # noqa: ANN001, ANN201  (the MkDocs hook signature)
    key = sources_key()
    for name in EXAMPLES:
        # Once per process and key: `mkdocs serve` rebuilds reuse the runs until a source
        # changes.
        if name not in _RUNS or _KEYS.get(name) != key:
            _KEYS[name] = key
            example_key = hashlib.sha256(f"{key} {name}".encode()).hexdigest()
            _RUNS[name] = _POOL.submit(_run, name, example_key)
    return config


def on_files(files, config):  # noqa: ANN001, ANN201  (the MkDocs hook signature)
    _FILES[:] = [files]
    files.append(File.generated(config, "gallery/index.md", content=_index()))
    for name in EXAMPLES:
        files.append(File.generated(config, f"gallery/{name}.md", content=f"# {name}\n"))
    return files


def on_page_read_source(page, config):  # noqa: ANN001, ANN201  (the MkDocs hook signature)
    name = page.file.src_uri.removeprefix("gallery/").removesuffix(".md")
    if not page.file.src_uri.startswith("gallery/") or name not in _RUNS:
        return None
    run = _RUNS[name].result()  # an example's failure fails the build
    for figure in run.figures:  # before the page's links are checked and the files copied
        _FILES[0].append(File.generated(config, f"gallery/{figure.name}", abs_src_path=str(figure)))
    return _page(name, run)
