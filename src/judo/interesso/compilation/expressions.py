"""One expression tree as a CasADi expression: the fold of :mod:`judo.interface.fold` with
CasADi's handler for each node type, the elementary functions mapped from the one registry
(:mod:`judo.interface.elementary`), and interpolation tables made CasADi functions once.

>>> import casadi
>>> from judo.interesso.compilation.expressions import to_casadi
>>> from judo.interface.expressions import VariableRef
>>> from judo.interface.functions import sin
>>> x = VariableRef(0, "x", phase=0)
>>> print(to_casadi(2 * sin(x), {id(x): casadi.SX.sym("x")}.get, {}))
(2.*sin(x))
"""

from __future__ import annotations

import re
import weakref
from collections.abc import Callable
from typing import cast

import casadi

from judo.interface.calls import BinaryFunction, IfElse, Lookup
from judo.interface.elementary import FUNCTIONS, OPERATORS
from judo.interface.expressions import (
    At,
    Binary,
    Constant,
    Derivative,
    Expression,
    Final,
    Initial,
    Integral,
    NamedRef,
    PhaseTime,
    Unary,
    VariableRef,
)
from judo.interface.fold import Handler, fold
from judo.interface.tables import Interpolant

__all__ = ["casadi_handlers", "to_casadi"]


def _casadi(name: str) -> Callable[..., casadi.SX]:
    """CasADi's function of the registry's name: an attribute of ``casadi`` (or a dunder
    method of ``casadi.SX``, as ``__neg__``)."""
    function = getattr(casadi, name, None)
    return getattr(casadi.SX, name) if function is None else function


# The registry's functions and operators, as CasADi's.
_FUNCTIONS = {name: _casadi(function.casadi) for name, function in FUNCTIONS.items()}


_OPERATORS = {symbol: _casadi(operator.casadi) for symbol, operator in OPERATORS.items()}

# The operators' and functions' own nodes: CasADi's plus(x, y) is SX.binary(OP_ADD, x, y), and
# its sin(x) SX.unary(OP_SIN, x), once SWIG has picked the overload, which costs 20 us of the
# 24 a call; built directly, the same nodes.
_ARITHMETIC = {"+": casadi.OP_ADD, "-": casadi.OP_SUB, "*": casadi.OP_MUL, "/": casadi.OP_DIV}
_OPS = {
    name: getattr(casadi, "OP_" + name.upper())
    for name in (
        *("sin", "cos", "tan", "exp", "log", "sqrt", "sinh", "cosh", "tanh", "asin", "acos"),
        *("atan", "sign", "erf", "fabs", "expm1", "log1p", "atan2", "hypot", "fmin", "fmax"),
    )
}
_FUNCTION_OPS = {
    name: _OPS[function.casadi] for name, function in FUNCTIONS.items() if function.casadi in _OPS
}


def _function(node: Unary | BinaryFunction, values: tuple[casadi.SX, ...]) -> casadi.SX:
    operation = _FUNCTION_OPS.get(node.function)
    if operation is None or not all(isinstance(value, casadi.SX) for value in values):
        return _FUNCTIONS[node.function](*values)
    if len(values) == 1:
        return casadi.SX.unary(operation, values[0])
    return casadi.SX.binary(operation, *values)


def _binary(node: Binary, values: tuple[casadi.SX, ...]) -> casadi.SX:
    exponent = node.right
    # An integer exponent compiles to repeated products (exact derivatives at base <= 0).
    if node.operator == "**" and isinstance(exponent, Constant) and exponent.value.is_integer():
        if isinstance(values[0], casadi.SX):
            return casadi.SX.binary(casadi.OP_CONSTPOW, values[0], casadi.SX(int(exponent.value)))
        return casadi.constpow(values[0], int(exponent.value))
    operation = _ARITHMETIC.get(node.operator)
    if operation is not None and all(isinstance(value, casadi.SX) for value in values):
        return casadi.SX.binary(operation, *values)
    return _OPERATORS[node.operator](*values)


def _refused(node: Expression, _: tuple[()]) -> casadi.SX:
    raise TypeError(f"cannot compile expression node {node!r}")


# The CasADi compiler's table for the nodes that need no context (see to_casadi).
_HANDLERS: dict[type, Handler] = {
    Constant: lambda node, _: casadi.SX(node.value),
    NamedRef: lambda node, values: values[0],
    Unary: _function,
    Binary: _binary,
    BinaryFunction: _function,
    IfElse: lambda node, values: _if_else(node, *values),
    Lookup: lambda node, values: _lookup(node, list(values)),
    Derivative: _refused,
}


# The boundary operators are compiled by the context (their operands are other symbols).
_BOUNDARY = (Initial, Final, Integral, At)


def to_casadi(
    expression: Expression,
    leaf: Callable[[int], casadi.SX | None],
    memo: dict[int, casadi.SX],
    boundary: Callable[[Expression], casadi.SX] | None = None,
) -> casadi.SX:
    """The CasADi expression of a judo expression.

    Args:
        expression: the tree to compile.
        leaf: maps ``id(node)`` of a variable or phase-time leaf to its symbol (None if unknown).
        memo: compiled sub-trees by ``id(node)``, shared between the functions of one context.
        boundary: compiles ``initial``/``final``/``integral`` nodes (boundary functions only).

    >>> import casadi
    >>> from judo.interesso.compilation.expressions import to_casadi
    >>> from judo.interface import VariableRef
    >>> x = VariableRef(0, "x", phase=0); s = casadi.SX.sym("s")
    >>> print(to_casadi(x * x + 1, {id(x): s}.get, {}))
    (sq(s)+1)
    """

    def leaf_symbol(node: VariableRef | PhaseTime, _: tuple[()]) -> casadi.SX:
        symbol = leaf(id(node))
        if symbol is None:
            raise ValueError(f"`{node}` has no symbol in this function")
        return symbol

    def boundary_symbol(node: Expression, _: tuple[()]) -> casadi.SX:
        if boundary is None:
            raise ValueError(f"`{node}` cannot appear in a path function")
        return boundary(node)

    handlers = {
        **_HANDLERS,
        VariableRef: leaf_symbol,
        PhaseTime: leaf_symbol,
        **dict.fromkeys(_BOUNDARY, boundary_symbol),
    }
    return fold(expression, handlers, memo, _BOUNDARY)


def casadi_handlers() -> dict[type, Handler]:
    """The node types the CasADi compiler handles (leaves and boundary operators through
    :func:`to_casadi`'s context), for the test that every node type has a handler.

    >>> from judo.interesso.compilation.expressions import casadi_handlers
    >>> from judo.interface import Expression
    >>> from judo.interface.fold import handler_for, node_types
    >>> handlers = casadi_handlers()
    >>> all(handler_for(handlers, kind) for kind in node_types(Expression))
    True
    """
    context = dict.fromkeys((VariableRef, PhaseTime, *_BOUNDARY), _refused)
    return {**_HANDLERS, **context}


def _if_else(
    node: IfElse, lhs: casadi.SX, rhs: casadi.SX, if_true: casadi.SX, if_false: casadi.SX
) -> casadi.SX:
    difference = lhs - rhs
    holds = difference >= 0 if node.condition.sense == ">=" else difference <= 0
    return casadi.if_else(holds, if_true, if_false)


# One CasADi interpolant per table, however many expressions use it.
_TABLES: weakref.WeakKeyDictionary[Interpolant, casadi.Function] = weakref.WeakKeyDictionary()


def _lookup(node: Lookup, arguments: list[casadi.SX]) -> casadi.SX:
    """A table at its arguments: CasADi's interpolant, with the same method as the table's.

    A B-spline table's arguments are held to its grid, where CasADi's spline would be zero.
    """
    table = cast(Interpolant, node.table)
    function = _TABLES.get(table)
    if function is None:
        values = table.values.ravel(order="F")  # CasADi takes the first argument fastest
        # CasADi's names start with a letter and have no double underscores.
        name = "table_" + re.sub("_+", "_", table.name).strip("_")
        function = casadi.interpolant(name, table.method, [list(g) for g in table.grid], values)
        _TABLES[table] = function
    if table.method == "bspline":
        arguments = [
            casadi.fmin(casadi.fmax(a, low), high)
            for a, (low, high) in zip(arguments, table.bounds)
        ]
    return function(casadi.vertcat(*arguments))
