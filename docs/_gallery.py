"""MkDocs hook: the gallery, one page per script of examples/, made by running it.

Each example runs as a user would run it (``python examples/NAME.py``, in a fresh folder,
matplotlib headless); its page shows its narrative (the module docstring), what it printed,
every figure it wrote, and its source. A failing example fails the build, so the gallery
cannot show what the code no longer does.

The runs start when the build does (``on_config``), two at a time, and go on while MkDocs
reads the other pages (the API reference is the slow one); each gallery page waits for its own
run when it is read (``on_page_read_source``), and registers its figures then, before its
links are checked and the site's files copied.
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
    "shuttle_sensitivity",
]
_TEMP = tempfile.TemporaryDirectory(prefix="judo-gallery-")
# The examples run in the background from the start of the build (two at a time), while
# MkDocs reads the other pages; a gallery page waits for its own run only when it is read.
_POOL = ThreadPoolExecutor(2)
_RUNS: dict[str, Future[tuple[str, list[Path], float]]] = {}
_FILES: list[Files] = []


def _run(name: str) -> tuple[str, list[Path], float]:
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
    return done.stdout, sorted(folder.glob("*.png")), time.perf_counter() - start


def _page(name: str, output: str, figures: list[Path], seconds: float) -> str:
    source = (ROOT / "examples" / f"{name}.py").read_text()
    doc = ast.get_docstring(ast.parse(source)) or name
    title, _, body = doc.partition("\n")
    lines = [f"# {title.rstrip('.')}", "", body.strip(), ""]
    if name in STATEMENTS:
        lines += ["## The problem", "", STATEMENTS[name].strip(), "", "## The run", ""]
    lines += [
        f"Run it from a checkout with `python examples/{name}.py`. In this site's build it "
        f"ran in {seconds:.1f} s and printed:",
        "",
        "```text",
        output.rstrip(),
        "```",
        "",
    ]
    for figure in figures:
        lines += [f"![{figure.stem}]({figure.name})", ""]
    lines += ["## The script", "", "```python", source.rstrip(), "```", ""]
    return "\n".join(lines)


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
    for name in EXAMPLES:
        if name not in _RUNS:  # once per process: `mkdocs serve` rebuilds reuse the runs
            _RUNS[name] = _POOL.submit(_run, name)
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
    output, figures, seconds = _RUNS[name].result()  # an example's failure fails the build
    for figure in figures:  # before the page's links are checked and the files copied
        _FILES[0].append(
            File.generated(config, f"gallery/{figure.name}", abs_src_path=str(figure))
        )
    return _page(name, output, figures, seconds)
