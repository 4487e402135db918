"""Evaluate expression trees with numpy, on a solution or on given values.

This is the modelling layer's own evaluator: it gives the values of named expressions after a
solve, and is an independent check of what a solver compiles.

>>> import numpy as np
>>> from judo.interface import VariableRef
>>> from judo.interface.evaluate import evaluate
>>> x = VariableRef(0, "x", phase=0)
>>> values = {0: lambda t: 2 * t}
>>> evaluate(x * x + 1, values.__getitem__, times=np.array([1.0, 2.0]))
array([ 5., 17.])
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from judo.interface.calls import BinaryFunction, IfElse, Lookup
from judo.interface.elementary import FUNCTIONS, OPERATORS
from judo.interface.errors import UnsupportedError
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

__all__ = ["evaluate", "numpy_handlers", "condition_holds"]


def condition_holds(sense: str, lhs: Any, rhs: Any) -> Any:
    """Whether an ``if_else`` condition holds: ``lhs - rhs >= 0`` (or ``<= 0``), as CasADi tests it.

    >>> from judo.interface.evaluate import condition_holds
    >>> bool(condition_holds(">=", 1.0, 1.0)), bool(condition_holds("<=", 2.0, 1.0))
    (True, False)
    """
    difference = np.subtract(lhs, rhs)
    return difference >= 0 if sense == ">=" else difference <= 0


def evaluate(
    expression: Expression,
    variable: Callable[[int], object],
    times: np.ndarray | float | None = None,
    phase_span: Callable[[int], tuple[float, float]] | None = None,
) -> np.ndarray | float:
    """The value of ``expression``, with numpy semantics (NaN where a function is undefined).

    Args:
        expression: the expression to evaluate.
        variable: maps a variable index to its value: a callable of time for a dynamic
            variable, a number for a static one.
        times: the values of the independent variable, for a path expression.
        phase_span: maps a phase index to its ``(initial, final)`` values, for ``initial`` and
            ``final``.

    >>> from judo.interface import VariableRef
    >>> from judo.interface.evaluate import evaluate
    >>> p = VariableRef(0, "p", phase=None)
    >>> float(evaluate(2 * p, {0: 3.0}.__getitem__))
    6.0
    """
    with np.errstate(all="ignore"):
        return fold(expression, numpy_handlers(variable, times, phase_span), stop=_STOP)


_Span = Callable[[int], tuple[float, float]]
# The boundary operators read their operand at another time, in a fold of their own.
_STOP = (Initial, Final, At, Integral, Derivative)


def _span(phase_span: _Span | None, node: Expression) -> _Span:
    if phase_span is None:
        raise UnsupportedError(f"evaluating `{node}` needs the phase's initial and final times")
    return phase_span


def numpy_handlers(
    variable: Callable[[int], object],
    times: object,
    phase_span: Callable[[int], tuple[float, float]] | None,
) -> dict[type, Handler]:
    """The numpy evaluator's table for :func:`~judo.interface.fold.fold`, at ``times``.

    >>> from judo.interface import Constant, Expression
    >>> from judo.interface.evaluate import numpy_handlers
    >>> from judo.interface.fold import fold, handler_for, node_types
    >>> handlers = numpy_handlers({}.__getitem__, None, None)
    >>> _ = [handler_for(handlers, kind) for kind in node_types(Expression)]  # all covered
    >>> float(fold(Constant(2.0) * 3.0, handlers))
    6.0
    """

    def again(expression: Expression, at: object) -> object:
        return fold(expression, numpy_handlers(variable, at, phase_span), stop=_STOP)

    def variable_value(node: VariableRef, _: tuple[()]) -> object:
        entry = variable(node.index)
        return entry(times) if node.is_dynamic else entry  # type: ignore[operator]

    def at_value(node: At, _: tuple[()]) -> object:
        _span(phase_span, node)
        return again(node.argument, float(again(node.time, None)))  # type: ignore[arg-type]

    def end_value(node: Initial | Final, _: tuple[()]) -> object:
        initial, final = _span(phase_span, node)(node.phase)
        return again(node.argument, initial if isinstance(node, Initial) else final)

    def refused(node: Expression, _: tuple[()]) -> object:
        raise UnsupportedError(f"`{node}` cannot be evaluated from trajectories alone")

    return {
        Constant: lambda node, _: node.value,
        VariableRef: variable_value,
        PhaseTime: lambda node, _: times,
        NamedRef: lambda node, values: values[0],
        Unary: lambda node, values: FUNCTIONS[node.function].numpy(*values),
        Binary: lambda node, values: OPERATORS[node.operator].numpy(*values),
        BinaryFunction: lambda node, values: FUNCTIONS[node.function].numpy(*values),
        IfElse: _if_else_value,
        Lookup: lambda node, values: node.table.evaluate(*values),
        At: at_value,
        Initial: end_value,
        Final: end_value,
        Integral: refused,
        Derivative: refused,
    }


def _if_else_value(node: IfElse, values: tuple[Any, ...]) -> Any:
    lhs, rhs, if_true, if_false = values
    chosen = np.where(condition_holds(node.condition.sense, lhs, rhs), if_true, if_false)
    return chosen if np.ndim(chosen) else float(chosen)
