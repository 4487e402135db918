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
of everything that can change them (docs/_gallery_cache.py): every file of ``examples/`` and
``src/judo/``, the gallery's code, ``pyproject.toml``, and the versions of Python, numpy,
scipy, casadi and matplotlib. A build with the same key shows the kept run (its page says who
ran it and when) instead of solving again; any change to an example or to judo makes a new
key, so no page shows a stale figure. The tests that run an example's ``main()`` keep their
runs there too (tests/examples/gallery.py), so in CI (``.ci/run``: the tests, then this build,
on one fresh clone) the build runs only the examples no test ran as the script does; a build
without the tests runs them all. ``JUDO_GALLERY_CACHE=0 mkdocs build`` runs them all
regardless.
"""

from __future__ import annotations

import ast
import os
import subprocess
import sys
import tempfile
import time
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

from mkdocs.structure.files import File, Files

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _gallery_cache import ROOT, Run, cached, example_key, keep, sources_key  # noqa: E402
from _problems import STATEMENTS  # noqa: E402  (docs/ is not a package)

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
# The examples run in the background from the start of the build (two at a time), while
# MkDocs reads the other pages; a gallery page waits for its own run only when it is read.
_POOL = ThreadPoolExecutor(2)
_RUNS: dict[str, Future[Run]] = {}
_KEYS: dict[str, str] = {}  # the sources' key each run was submitted with
_FILES: list[Files] = []


def _run(name: str, key: str) -> Run:
    kept = cached(name, key)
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
    return keep(name, key, run)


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
    """Where the page's output comes from: this build, an earlier one on the same sources, or
    a test that ran the example's ``main()`` on the same sources and checked its results."""
    if run.cached_on is None:
        return f"In this site's build it ran in {run.seconds:.1f} s and printed:"
    same = (
        "on the same sources as this site (judo, the examples and the numerical packages "
        "unchanged: see docs/_gallery_cache.py)"
    )
    if run.by is not None:
        return (
            f"Run on {run.cached_on} by the test `{run.by}`, which runs its `main()` as the "
            f"script does and checks the results, {same}: `main()` took {run.seconds:.1f} s "
            "and printed:"
        )
    return (
        f"Run by the docs build of {run.cached_on} {same}: it took {run.seconds:.1f} s and printed:"
    )


def _index() -> str:
    lines = [
        "# Gallery",
        "",
        "Every script of `examples/`, run by the docs build itself or, on the same sources, "
        "by the test that checks its results (each page says which): what each prints and "
        "the figures it writes are those of the code in this repository.",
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
            _RUNS[name] = _POOL.submit(_run, name, example_key(name, key))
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
