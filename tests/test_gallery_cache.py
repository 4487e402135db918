"""The docs gallery's cache (docs/_gallery_cache.py): a kept run is shown only for the same
sources, and the tests that run an example keep their runs in it (tests/examples/gallery.py);
the executed notebooks are kept per hash of the same sources (docs/_notebooks.py)."""

import dataclasses
import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

from tests.examples import gallery as recorder

ROOT = Path(__file__).resolve().parents[1]


def _small_checkout(root: Path) -> None:
    for path, text in {
        "docs/_gallery.py": "# the hook",
        "docs/_gallery_cache.py": "# the cache",
        "tests/examples/gallery.py": "# the recorder",
        "pyproject.toml": "[project]",
        "examples/demo.py": (
            "import sys\nfrom pathlib import Path\n\n\n"
            "def main(output):\n    print('demo')\n    (output / 'demo.png').write_bytes(b'png')\n"
            "    return 42\n\n\nif __name__ == '__main__':\n"
            '    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("."))\n'
        ),
        "src/judo/solver.py": "TOLERANCE = 1e-6",
    }.items():
        (root / path).parent.mkdir(parents=True, exist_ok=True)
        (root / path).write_text(text)


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> ModuleType:
    """docs/_gallery_cache.py loaded anew, on a small copy of a checkout in ``tmp_path``."""
    spec = importlib.util.spec_from_file_location(
        "_gallery_cache_under_test", ROOT / "docs" / "_gallery_cache.py"
    )
    module = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, "_gallery_cache_under_test", module)  # for its dataclass
    spec.loader.exec_module(module)
    _small_checkout(tmp_path)
    monkeypatch.setattr(module, "ROOT", tmp_path)
    monkeypatch.setattr(module, "CACHE", tmp_path / ".cache" / "gallery")
    monkeypatch.delenv("JUDO_GALLERY_CACHE", raising=False)
    return module


def _kept(cache: ModuleType, tmp_path: Path, key: str, by: str | None = None):  # noqa: ANN202
    figure = tmp_path / "run" / "demo.png"
    figure.parent.mkdir()
    figure.write_bytes(b"png")
    return cache.keep("demo", key, cache.Run("printed\n", [figure], 1.5, by=by))


def test_a_kept_run_is_shown_for_the_same_key_with_its_date(cache, tmp_path: Path) -> None:
    key = cache.example_key("demo")
    _kept(cache, tmp_path, key)
    run = cache.cached("demo", key)
    assert run.output == "printed\n" and run.seconds == 1.5 and run.cached_on
    assert run.by is None
    assert [figure.read_bytes() for figure in run.figures] == [b"png"]


def test_a_change_to_judo_an_example_or_the_gallery_makes_a_new_key(cache, tmp_path) -> None:  # noqa: ANN001
    key = cache.example_key("demo")
    _kept(cache, tmp_path, key)
    (tmp_path / "src/judo/solver.py").write_text("TOLERANCE = 1e-8")
    changed = cache.example_key("demo")
    assert changed != key and cache.cached("demo", changed) is None
    (tmp_path / "src/judo/solver.py").write_text("TOLERANCE = 1e-6")
    assert cache.example_key("demo") == key
    for path in ("examples/demo.py", "tests/examples/gallery.py", "docs/_gallery_cache.py"):
        before = (tmp_path / path).read_text()
        (tmp_path / path).write_text(before + "\n# changed")
        assert cache.example_key("demo") != key, path
        (tmp_path / path).write_text(before)
    assert cache.example_key("other") != key


def test_the_cache_can_be_bypassed(cache, tmp_path: Path, monkeypatch) -> None:  # noqa: ANN001
    key = cache.example_key("demo")
    _kept(cache, tmp_path, key)
    monkeypatch.setenv("JUDO_GALLERY_CACHE", "0")
    assert cache.cached("demo", key) is None


def test_a_fresh_clone_has_no_kept_run(cache) -> None:  # noqa: ANN001
    assert cache.cached("demo", cache.example_key("demo")) is None


def _demo(root: Path) -> ModuleType:
    spec = importlib.util.spec_from_file_location("demo", root / "examples" / "demo.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture
def recording(cache, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> ModuleType:  # noqa: ANN001
    """The tests' recorder, keeping its runs in the small checkout's cache."""
    monkeypatch.setattr(recorder, "cache", cache)
    monkeypatch.setattr(recorder, "_SESSION_KEY", cache.sources_key())
    return recorder


def test_a_test_keeps_the_run_it_checked_as_the_script_makes_it(recording, cache, tmp_path) -> None:  # noqa: ANN001
    folder = tmp_path / "test_folder"
    folder.mkdir()
    run = recording.run_example(_demo(tmp_path), folder)
    assert run.result == 42 and run.output == "demo\n"  # main(Path(".")) in the folder
    assert (folder / "demo.png").read_bytes() == b"png" and Path.cwd() != folder
    assert cache.cached("demo", cache.example_key("demo")) is None  # not before it is checked
    run.keep()
    kept = cache.cached("demo", cache.example_key("demo"))
    assert kept.output == "demo\n" and [f.name for f in kept.figures] == ["demo.png"]
    assert kept.by.startswith("tests/test_gallery_cache.py::test_a_test_keeps_the_run")


def test_nothing_is_kept_if_a_source_changed_during_the_tests(recording, tmp_path) -> None:  # noqa: ANN001
    folder = tmp_path / "test_folder"
    folder.mkdir()
    run = recording.run_example(_demo(tmp_path), folder)
    (tmp_path / "src/judo/solver.py").write_text("TOLERANCE = 1e-8")  # an edit mid-session
    run.keep()
    assert not (tmp_path / ".cache" / "gallery" / "demo").exists()


def test_an_example_whose_script_runs_otherwise_is_refused(recording, tmp_path) -> None:  # noqa: ANN001
    script = tmp_path / "examples" / "demo.py"
    script.write_text(script.read_text().replace('Path(".")', "Path.cwd()"))
    with pytest.raises(ValueError, match="demo.py does not call"):
        recording.run_example(_demo(tmp_path), tmp_path)


def test_a_page_says_which_test_ran_its_example(cache, tmp_path: Path) -> None:  # noqa: ANN001
    pytest.importorskip("mkdocs")
    sys.path.insert(0, str(ROOT / "docs"))
    try:
        import _gallery
    finally:
        sys.path.remove(str(ROOT / "docs"))
    key = cache.example_key("demo")
    _kept(cache, tmp_path, key, by="tests/examples/test_demo.py::test_demo")
    run = cache.cached("demo", key)
    assert "by the test `tests/examples/test_demo.py::test_demo`" in _gallery._page_when(run)
    assert "Run by the docs build of" in _gallery._page_when(dataclasses.replace(run, by=None))
    assert "In this site's build" in _gallery._page_when(dataclasses.replace(run, cached_on=None))


@pytest.fixture
def notebooks(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> ModuleType:
    """docs/_notebooks.py, keeping its pages under ``tmp_path``, on sources of key "k1"."""
    spec = importlib.util.spec_from_file_location("_notebooks", ROOT / "docs" / "_notebooks.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setattr(module, "NOTEBOOKS", tmp_path / "notebooks")
    monkeypatch.setattr(module, "sources_key", lambda: "k1")
    monkeypatch.delenv("JUDO_GALLERY_CACHE", raising=False)
    return module


class _Plugin:
    def __init__(self) -> None:
        self.config = {"cache": False, "cache_dir": ".cache/mkdocs-jupyter"}


class _Config:
    def __init__(self) -> None:
        self.plugins = {"mkdocs-jupyter": _Plugin()}


def test_executed_notebooks_are_kept_per_hash_of_the_sources(notebooks, tmp_path) -> None:  # noqa: ANN001
    (tmp_path / "notebooks" / "k0").mkdir(parents=True)  # pages of older sources
    options = notebooks.on_config(_Config()).plugins["mkdocs-jupyter"].config
    assert options["cache"] and options["cache_dir"] == str(tmp_path / "notebooks" / "k1")
    assert not (tmp_path / "notebooks" / "k0").exists()


def test_executing_every_notebook_can_be_forced(notebooks, monkeypatch) -> None:  # noqa: ANN001
    monkeypatch.setenv("JUDO_GALLERY_CACHE", "0")
    assert notebooks.on_config(_Config()).plugins["mkdocs-jupyter"].config["cache"] is False
