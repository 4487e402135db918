"""The docs gallery's runs, made by the tests that run an example.

A test that runs an example's ``main()`` runs it as ``python examples/NAME.py`` does (in a
folder of its own, which becomes the current folder, with ``main(Path("."))``), and once it has
checked the results, keeps what the run printed and drew in the docs gallery's cache
(docs/_gallery_cache.py), under the hash of the sources it ran with. The docs build then shows
that run instead of solving the example again: CI runs the tests before the docs build, on
the same clone.

A run is kept only if the sources' key is the same when the tests start (this module's
import) and when the run is kept, so an edit during the tests keeps nothing.
"""

from __future__ import annotations

import contextlib
import importlib.util
import io
import os
import sys
import time
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any, TextIO

ROOT = Path(__file__).resolve().parents[2]


def _load_cache() -> Any:
    """docs/_gallery_cache.py, the module the docs build keeps its runs with (docs/ is not a
    package, and this must not need MkDocs)."""
    if "_gallery_cache" in sys.modules:  # already imported, by the docs hook or a test
        return sys.modules["_gallery_cache"]
    path = ROOT / "docs" / "_gallery_cache.py"
    spec = importlib.util.spec_from_file_location("_gallery_cache", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["_gallery_cache"] = module  # before it runs: its dataclass looks itself up
    spec.loader.exec_module(module)
    return module


cache = _load_cache()
_SESSION_KEY = cache.sources_key()
# What an example's `if __name__ == "__main__":` must run for main(Path(".")) in its folder to
# be the script's run.
_AS_THE_SCRIPT = 'main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("."))'


class _Tee(io.StringIO):
    """Keeps what is printed and passes it on (to pytest's capture, which tests read)."""

    def __init__(self, passed_on: TextIO) -> None:
        super().__init__()
        self.passed_on = passed_on

    def write(self, text: str) -> int:
        self.passed_on.write(text)
        return super().write(text)


@dataclass
class ExampleRun:
    """One run of an example's ``main()``: what it returned, printed and drew."""

    name: str
    result: Any
    folder: Path
    output: str
    seconds: float

    def keep(self) -> None:
        """Keep this run for the docs gallery; call it once the test has checked the result."""
        if cache.sources_key() != _SESSION_KEY:
            return  # a source changed since the tests started: this run is not the sources'
        by = os.environ.get("PYTEST_CURRENT_TEST", "").removesuffix(" (call)") or None
        figures = sorted(self.folder.glob("*.png"))
        try:
            run = cache.Run(self.output, figures, self.seconds, by=by or "the test suite")
            cache.keep(self.name, cache.example_key(self.name, _SESSION_KEY), run)
        except OSError as error:  # a read-only checkout: the docs build runs the example
            warnings.warn(f"the gallery's cache was not written: {error}", stacklevel=2)


@contextlib.contextmanager
def _inside(folder: Path) -> Iterator[None]:
    before = Path.cwd()
    os.chdir(folder)
    try:
        yield
    finally:
        os.chdir(before)


def run_example(example: ModuleType, folder: Path) -> ExampleRun:
    """Run an example's ``main()`` as ``python examples/NAME.py`` does, in the empty ``folder``.

    Example:
        ``run = run_example(load("cart_pole"), tmp_path)``, ``dop, _ = run.result``, the
        test's checks, then ``run.keep()``.
    """
    path = Path(str(example.__file__))
    if _AS_THE_SCRIPT not in path.read_text():
        raise ValueError(
            f"{path.name} does not call `{_AS_THE_SCRIPT}` under `if __name__ == "
            '"__main__":`, so its main(Path(".")) is not what the script runs: run its main() '
            "directly, without run_example, or give it that line"
        )
    name = path.stem
    with _inside(folder), contextlib.redirect_stdout(_Tee(sys.stdout)) as printed:
        start = time.perf_counter()
        result = example.main(Path("."))
        seconds = time.perf_counter() - start
    return ExampleRun(name, result, folder, printed.getvalue(), seconds)
