"""The docs gallery's cache (docs/_gallery.py): a kept run is shown only for the same sources."""

import importlib.util
import sys
from pathlib import Path

import pytest

pytest.importorskip("mkdocs")
ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def gallery(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):  # noqa: ANN201
    """docs/_gallery.py loaded as a module, on a small copy of a checkout in ``tmp_path``."""
    spec = importlib.util.spec_from_file_location(
        "_gallery_under_test", ROOT / "docs" / "_gallery.py"
    )
    module = importlib.util.module_from_spec(spec)
    monkeypatch.syspath_prepend(str(ROOT / "docs"))
    monkeypatch.setitem(sys.modules, "_gallery_under_test", module)  # for its dataclass
    spec.loader.exec_module(module)
    for path, text in {
        "docs/_gallery.py": "# the hook",
        "pyproject.toml": "[project]",
        "examples/demo.py": "print('demo')",
        "src/judo/solver.py": "TOLERANCE = 1e-6",
    }.items():
        (tmp_path / path).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / path).write_text(text)
    monkeypatch.setattr(module, "ROOT", tmp_path)
    monkeypatch.setattr(module, "CACHE", tmp_path / ".cache" / "gallery")
    monkeypatch.delenv("JUDO_GALLERY_CACHE", raising=False)
    return module


def _kept(gallery, tmp_path: Path, key: str):  # noqa: ANN001, ANN202
    figure = tmp_path / "run" / "demo.png"
    figure.parent.mkdir()
    figure.write_bytes(b"png")
    return gallery._keep("demo", key, gallery.Run("printed\n", [figure], 1.5))


def test_a_kept_run_is_shown_for_the_same_key_with_its_date(gallery, tmp_path: Path) -> None:
    key = gallery.sources_key()
    _kept(gallery, tmp_path, key)
    run = gallery._cached("demo", key)
    assert run.output == "printed\n" and run.seconds == 1.5 and run.cached_on
    assert [figure.read_bytes() for figure in run.figures] == [b"png"]
    assert "Run by the docs build of" in gallery._page_when(run)


def test_a_change_to_judo_or_an_example_makes_a_new_key(gallery, tmp_path: Path) -> None:
    key = gallery.sources_key()
    _kept(gallery, tmp_path, key)
    (tmp_path / "src/judo/solver.py").write_text("TOLERANCE = 1e-8")
    changed = gallery.sources_key()
    assert changed != key and gallery._cached("demo", changed) is None
    (tmp_path / "src/judo/solver.py").write_text("TOLERANCE = 1e-6")
    assert gallery.sources_key() == key
    (tmp_path / "examples/demo.py").write_text("print('other')")
    assert gallery.sources_key() != key


def test_the_cache_can_be_bypassed(gallery, tmp_path: Path, monkeypatch) -> None:  # noqa: ANN001
    key = gallery.sources_key()
    _kept(gallery, tmp_path, key)
    monkeypatch.setenv("JUDO_GALLERY_CACHE", "0")
    assert gallery._cached("demo", key) is None


def test_a_fresh_clone_has_no_kept_run(gallery) -> None:  # noqa: ANN001
    assert gallery._cached("demo", gallery.sources_key()) is None
