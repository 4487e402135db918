"""The one walk over expression trees: a fold, bottom-up, with a table of handlers by node type.

Every backend (numpy evaluation, CasADi compilation, the re-simulation's generated code,
printing) is a table ``{node type: handler}``; :func:`fold` calls each node's handler with the
node and the results of its children, once per node (results are memoised by ``id``, so a
shared sub-tree is handled once), without recursion (model trees can be deeper than Python's
recursion limit). A node type missing from a table raises, and the tests check every table
against :func:`node_types`, so a backend that forgets a node type fails loudly.

This module imports no node class: it reads only ``type(node)`` and ``node.children()``.

>>> from judo.interface.expressions import Binary, Constant
>>> from judo.interface.fold import fold
>>> count = {Constant: lambda node, _: 1, Binary: lambda node, values: 1 + sum(values)}
>>> fold(Constant(1.0) + 2.0, count)
3
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Iterator, Mapping
from typing import Any, Protocol

__all__ = ["Handler", "Node", "fold", "handler_for", "node_types", "walk"]


class Node(Protocol):
    """What the fold needs of a node: its direct sub-expressions."""

    def children(self) -> tuple[Any, ...]: ...


# A handler takes a node and the results of its children (none for a node in ``stop``).
Handler = Callable[..., Any]


def fold(
    expression: Node,
    handlers: Mapping[type, Handler],
    memo: dict[int, Any] | None = None,
    stop: Collection[type] = (),
) -> Any:
    """The result of ``handlers[type(node)](node, results of its children)`` at the root.

    Args:
        expression: the root of the tree.
        handlers: the backend's table, by node type (or a base class of it).
        memo: results by ``id(node)``, to share between folds (a fresh one if None).
        stop: node types whose children are not folded first: their handler receives ``()``
            and deals with its operand itself (a boundary operator, read at another time).

    >>> from judo.interface.expressions import Constant, Unary
    >>> from judo.interface.fold import fold
    >>> fold(Unary("neg", Constant(2.0)), {Constant: lambda n, _: n.value,
    ...                                    Unary: lambda n, values: -values[0]})
    -2.0
    """
    memo = {} if memo is None else memo
    stack: list[tuple[Node, bool]] = [(expression, False)]
    while stack:
        node, expanded = stack.pop()
        key = id(node)
        if key in memo:
            continue
        handler = handler_for(handlers, type(node))
        if isinstance(node, tuple(stop)):
            memo[key] = handler(node, ())
            continue
        children = node.children()
        if not expanded and children:
            stack.append((node, True))
            stack.extend((child, False) for child in reversed(children))
            continue
        memo[key] = handler(node, tuple(memo[id(child)] for child in children))
    return memo[id(expression)]


def handler_for(handlers: Mapping[type, Handler], kind: type) -> Handler:
    """The handler of a node type: its own, or its nearest base class's (a model's variable
    handle is a :class:`~judo.interface.VariableRef`); a type with none raises.

    >>> from judo.interface.expressions import Constant
    >>> from judo.interface.fold import handler_for
    >>> handler_for({object: print}, Constant) is print
    True
    """
    for base in kind.__mro__:
        handler = handlers.get(base)
        if handler is not None:
            return handler
    raise TypeError(f"unknown expression node type {kind.__name__}: this backend has no handler")


def walk(expression: Node) -> Iterator[Any]:
    """Every node of an expression, each once, parents before children.

    >>> from judo.interface.expressions import VariableRef, walk
    >>> x = VariableRef(0, "x", phase=0)
    >>> [type(node).__name__ for node in walk(x * x)]
    ['Binary', 'VariableRef']
    """
    seen: set[int] = set()
    stack = [expression]
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        yield node
        stack.extend(reversed(node.children()))


def node_types(base: type) -> list[type]:
    """The concrete node types below ``base`` (its subclasses whose names do not start with
    an underscore), of every module imported so far, in the order they were defined.

    >>> import judo.interface
    >>> from judo.interface import Expression
    >>> from judo.interface.fold import node_types
    >>> [kind.__name__ for kind in node_types(Expression)][:2]
    ['Constant', 'VariableRef']
    """
    found: list[type] = []
    stack: list[type] = list(reversed(base.__subclasses__()))
    while stack:
        kind = stack.pop()
        if kind not in found:
            found.append(kind)
            stack.extend(reversed(kind.__subclasses__()))
    return [kind for kind in found if not kind.__name__.startswith("_")]
