"""The shape of the source tree: module and function sizes, and no import circles.

These tests read the sources under ``src/judo`` with :mod:`ast`; nothing is imported.

- **Module size**: a module fails when its file has more than ``MAX_MODULE_LINES`` lines
  (every physical line counts, blank and comment lines included, as ``wc -l`` counts them).
- **Function size**: a function or method fails when it has more than
  ``MAX_FUNCTION_LINES`` *code lines*. A code line is a line of the function's source span
  that is not blank, not a comment-only line and not part of the function's docstring (the
  first statement, when it is a string literal). A nested function's lines count towards
  the function that holds it as well as towards itself.
- **Import circles**: every ``import`` and ``from ... import`` at a module's top level
  (including under ``if TYPE_CHECKING:``, ``try:`` and other compound statements at that
  level, but not inside a function or class body's functions) is an edge from the importing
  module to the imported judo module. Relative imports are resolved against the importing
  package; ``from judo.pkg import name`` is an edge to ``judo.pkg.name`` when that is a
  module, else to ``judo.pkg``. Importing a package also runs its ``__init__``, but the
  test keeps only the named module as the edge's end, so a package re-exporting a
  sub-module's names is not a circle on its own. Imports done inside functions (lazy
  imports, which keep the layering by deferring the load) are *not* edges. Each strongly
  connected component of more than one module, or a module importing itself, is reported.
"""

from __future__ import annotations

import ast
import io
import tokenize
from collections.abc import Iterator
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = "judo"
MAX_MODULE_LINES = 500
MAX_FUNCTION_LINES = 60


def _modules() -> dict[str, Path]:
    """Map each module's dotted name (``judo.interesso.mesh``) to its file."""
    modules: dict[str, Path] = {}
    for path in sorted((SRC / PACKAGE).rglob("*.py")):
        parts = list(path.relative_to(SRC).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        modules[".".join(parts)] = path
    return modules


def _comment_or_blank_lines(source: str) -> set[int]:
    """The line numbers holding nothing but whitespace or a comment."""
    code_lines: set[int] = set()
    ignored = {tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT}
    ignored |= {tokenize.DEDENT, tokenize.ENDMARKER}
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type not in ignored:
            code_lines.update(range(token.start[0], token.end[0] + 1))
    return set(range(1, source.count("\n") + 2)) - code_lines


def _docstring_lines(function: ast.FunctionDef | ast.AsyncFunctionDef) -> set[int]:
    first = function.body[0]
    if (
        isinstance(first, ast.Expr)
        and isinstance(first.value, ast.Constant)
        and isinstance(first.value.value, str)
    ):
        return set(range(first.lineno, (first.end_lineno or first.lineno) + 1))
    return set()


def function_code_lines(source: str) -> Iterator[tuple[str, int, int]]:
    """Each function's name, first line and code-line count (see the module docstring)."""
    ignored = _comment_or_blank_lines(source)
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            first = min([node.lineno] + [d.lineno for d in node.decorator_list])
            span = set(range(first, (node.end_lineno or node.lineno) + 1))
            count = len(span - ignored - _docstring_lines(node))
            yield node.name, node.lineno, count


def _resolve(module: str, is_package: bool, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _top_level_imports(tree: ast.Module) -> Iterator[ast.Import | ast.ImportFrom]:
    """Imports run when the module loads: not those inside a function's body."""
    stack: list[ast.AST] = list(tree.body)
    while stack:
        node = stack.pop()
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        elif not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            stack.extend(ast.iter_child_nodes(node))


def import_graph(modules: dict[str, Path]) -> dict[str, set[str]]:
    """Edges from each judo module to the judo modules it imports at load time."""
    graph: dict[str, set[str]] = {name: set() for name in modules}
    for name, path in modules.items():
        is_package = path.name == "__init__.py"
        for node in _top_level_imports(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            else:
                base = _resolve(name, is_package, node)
                targets = [
                    f"{base}.{alias.name}" if f"{base}.{alias.name}" in modules else base
                    for alias in node.names
                ]
            graph[name].update(t for t in targets if t in modules and t != "")
    return graph


def import_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with a circle in them (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    cycles: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for target in sorted(graph[node]):
            if target not in index:
                visit(target)
                low[node] = min(low[node], low[target])
            elif target in on_stack:
                low[node] = min(low[node], index[target])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1 or node in graph[node]:
                cycles.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return cycles


def test_no_module_over_the_line_limit() -> None:
    too_long = {
        name: len(path.read_text().splitlines())
        for name, path in _modules().items()
        if len(path.read_text().splitlines()) > MAX_MODULE_LINES
    }
    assert not too_long, f"modules over {MAX_MODULE_LINES} lines: {too_long}"


def test_no_function_over_the_code_line_limit() -> None:
    too_long = [
        f"{path.relative_to(SRC)}:{line} {function} ({count} code lines)"
        for path in _modules().values()
        for function, line, count in function_code_lines(path.read_text())
        if count > MAX_FUNCTION_LINES
    ]
    assert not too_long, f"functions over {MAX_FUNCTION_LINES} code lines:\n" + "\n".join(too_long)


def test_no_import_circle() -> None:
    cycles = import_cycles(import_graph(_modules()))
    assert not cycles, "import circles (type-only imports included):\n" + "\n".join(
        " <-> ".join(cycle) for cycle in cycles
    )


def test_the_circle_finder_finds_a_planted_circle() -> None:
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}, "e": {"e"}}
    assert import_cycles(graph) == [["a", "b", "c"], ["e"]]


def test_the_line_counter_leaves_out_docstrings_comments_and_blanks() -> None:
    source = 'def f(x):\n    """Doc,\n    two lines."""\n\n    # a why\n    y = x\n    return y\n'
    assert list(function_code_lines(source)) == [("f", 1, 3)]


def test_type_only_imports_are_edges_and_lazy_imports_are_not(tmp_path: Path) -> None:
    files = {
        "pkg/__init__.py": "",
        "pkg/a.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from pkg import b\n",
        "pkg/b.py": "def f():\n    from pkg.a import x\n",
        "pkg/c.py": "from . import a\nfrom .b import f\n",
    }
    modules = {}
    for name, text in files.items():
        path = tmp_path / name
        path.parent.mkdir(exist_ok=True)
        path.write_text(text)
        dotted = name.removesuffix(".py").removesuffix("/__init__").replace("/", ".")
        modules[dotted] = path
    graph = import_graph(modules)
    assert graph["pkg.a"] == {"pkg.b"}
    assert graph["pkg.b"] == set()
    assert graph["pkg.c"] == {"pkg.a", "pkg.b"}
