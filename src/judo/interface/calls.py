"""Expression nodes beyond arithmetic: functions of two arguments, ``if_else`` and table lookups.

They are plain immutable data like the nodes of :mod:`judo.interface.expressions`; a solver
compiles them (Interesso to CasADi's ``atan2``, ``hypot``, ``fmin``, ``fmax``, ``if_else`` and
``interpolant``), and :mod:`judo.interface.evaluate` evaluates them with numpy, identically.

>>> from judo.interface.calls import BinaryFunction, IfElse
>>> from judo.interface.expressions import VariableRef
>>> x, y = VariableRef(0, "x", phase=0), VariableRef(1, "y", phase=0)
>>> print(BinaryFunction("atan2", y, x), IfElse(x >= 0, x, -x))
atan2(y, x) if_else(x >= 0.0, x, -x)
"""

from __future__ import annotations

from typing import Any, Protocol

from judo.interface.comparison import Comparison
from judo.interface.elementary import BINARY_FUNCTIONS, FUNCTIONS
from judo.interface.errors import ModelError
from judo.interface.expressions import Expression

__all__ = ["BinaryFunction", "IfElse", "Lookup"]


class Table(Protocol):
    """What a :class:`Lookup` needs of its table (an :class:`~judo.interface.tables.Interpolant`,
    which builds lookups, so this module does not import it)."""

    name: str
    dimension: int

    def evaluate(self, *arguments: Any) -> Any: ...


class BinaryFunction(Expression):
    """An elementary function of two arguments: ``atan2``, ``hypot``, ``fmin`` or ``fmax``.

    >>> from judo.interface.calls import BinaryFunction
    >>> from judo.interface.expressions import Constant, VariableRef
    >>> print(BinaryFunction("fmax", VariableRef(0, "u", phase=0), Constant(0)))
    fmax(u, 0.0)
    """

    __slots__ = ("function", "left", "right")

    def __init__(self, function: str, left: Expression, right: Expression) -> None:
        if function not in FUNCTIONS or FUNCTIONS[function].arity != 2:
            raise ModelError(f"unknown function {function!r}; judo has {BINARY_FUNCTIONS}")
        self.function = function
        self.left = left
        self.right = right

    def children(self) -> tuple[Expression, ...]:
        return (self.left, self.right)


class IfElse(Expression):
    """``if_true`` where ``condition`` holds, else ``if_false`` (both branches are evaluated).

    The condition is a comparison ``lhs <= rhs`` or ``lhs >= rhs``; equality holds on its
    true side.

    >>> from judo.interface.calls import IfElse
    >>> from judo.interface.expressions import VariableRef
    >>> x = VariableRef(0, "x", phase=0)
    >>> node = IfElse(x <= 1, x**2, 2 * x - 1)
    >>> node.condition.sense, len(node.children())
    ('<=', 4)
    """

    __slots__ = ("condition", "if_true", "if_false")

    def __init__(self, condition: Comparison, if_true: Expression, if_false: Expression) -> None:
        if not isinstance(condition, Comparison) or condition.sense not in ("<=", ">="):
            raise ModelError(
                f"if_else({condition!r}, ...): the condition must be a comparison with <= or "
                ">= of judo expressions, such as `x >= 0`"
            )
        self.condition = condition
        self.if_true = if_true
        self.if_false = if_false

    def children(self) -> tuple[Expression, ...]:
        return (self.condition.lhs, self.condition.rhs, self.if_true, self.if_false)


class Lookup(Expression):
    """A lookup table (an :class:`~judo.interface.tables.Interpolant`) at its arguments.

    >>> import numpy as np
    >>> from judo.interface.calls import Lookup
    >>> from judo.interface.expressions import VariableRef
    >>> from judo.interface.tables import Interpolant
    >>> cd = Interpolant("cd", [0.0, 1.0, 2.0], [0.2, 0.5, 0.3])
    >>> print(Lookup(cd, (VariableRef(0, "mach", phase=0),)))
    cd(mach)
    """

    __slots__ = ("table", "arguments")

    def __init__(self, table: Table, arguments: tuple[Expression, ...]) -> None:
        if len(arguments) != table.dimension:
            raise ModelError(
                f"the table {table.name!r} takes {table.dimension} argument(s), got "
                f"{len(arguments)}"
            )
        self.table = table
        self.arguments = tuple(arguments)

    def children(self) -> tuple[Expression, ...]:
        return self.arguments
