"""Expression trees: the functions of a dynamic optimisation problem, as plain immutable data.

An expression is built with Python's operators and judo's elementary functions from leaves
(constants, variables, the independent variable of a phase) and from the boundary operators
``initial``, ``final`` and ``integral``. Comparing two expressions with ``==``, ``<=`` or
``>=`` does not return a bool: it returns a :class:`Comparison`, which a model turns into a
constraint.

Nodes compare by identity (``==`` is taken by the language), so they are hashed by identity.

>>> from judo import sin
>>> from judo.interface.expressions import VariableRef
>>> x = VariableRef(0, "x", phase=0)
>>> expr = 2 * sin(x) + 1
>>> print(expr)
2.0 * sin(x) + 1.0
>>> type(expr <= 3).__name__
'Comparison'
"""

from __future__ import annotations

import numbers
from collections.abc import Callable
from typing import Any, ClassVar, TypeVar, Union, cast

import numpy as np

from judo.interface._misuse import CHAINED as _CHAINED
from judo.interface._misuse import advice, no_truth, no_value, strict, written
from judo.interface.classify import at_phase
from judo.interface.comparison import Comparison
from judo.interface.elementary import BINARY_FUNCTIONS, FUNCTIONS, UNARY_FUNCTIONS
from judo.interface.errors import ModelError
from judo.interface.fold import walk

__all__ = [
    "Expression",
    "Constant",
    "VariableRef",
    "PhaseTime",
    "NamedRef",
    "Unary",
    "Binary",
    "Initial",
    "Final",
    "Integral",
    "At",
    "Derivative",
    "Comparison",
    "as_expression",
    "walk",
    "UNARY_FUNCTIONS",
    "BINARY_FUNCTIONS",
]


ExpressionLike = Union["Expression", float, int]

# What the layers above install when they are imported (judo.interface imports them all):
# "text", the printer of judo.interface.text, which knows every node type; "ufunc" and
# "array", numpy's ufuncs on expressions and the array of expressions, of
# judo.interface.arrays. So this module, the tree's data, imports neither.
INSTALLED: dict[str, Callable[..., Any]] = {}


_Operator = TypeVar("_Operator", bound=Callable[..., Any])


def _defer_to_arrays(operator: _Operator) -> _Operator:
    """An operator that leaves an array operand to the array, which applies it per element."""

    def method(self: Expression, other: Any) -> Any:
        # A numpy array of at least one dimension (numbers or expressions) applies it.
        array = isinstance(other, np.ndarray) and other.ndim > 0
        return NotImplemented if array else operator(self, other)

    method.__name__, method.__doc__ = operator.__name__, operator.__doc__
    return cast(_Operator, method)


class Expression:
    """The base of every expression node: operators, numpy ufuncs and printing.

    >>> from judo.interface.expressions import VariableRef
    >>> x = VariableRef(0, "x", phase=0)
    >>> print(x**2 - x / 2)
    x ** 2.0 - x / 2.0
    """

    __slots__ = ()
    # Where a node lives, for judo.interface.classify: "phase", "boundary", "derivative" or "".
    _place: ClassVar[str] = ""
    # Make numpy defer to our operators, so that np.float64(2.0) * x is an expression.
    __array_priority__ = 1000.0

    @_defer_to_arrays
    def __add__(self, other: ExpressionLike) -> Expression:
        return Binary("+", self, as_expression(other))

    @_defer_to_arrays
    def __radd__(self, other: ExpressionLike) -> Expression:
        return Binary("+", as_expression(other), self)

    @_defer_to_arrays
    def __sub__(self, other: ExpressionLike) -> Expression:
        return Binary("-", self, as_expression(other))

    @_defer_to_arrays
    def __rsub__(self, other: ExpressionLike) -> Expression:
        return Binary("-", as_expression(other), self)

    @_defer_to_arrays
    def __mul__(self, other: ExpressionLike) -> Expression:
        return Binary("*", self, as_expression(other))

    @_defer_to_arrays
    def __rmul__(self, other: ExpressionLike) -> Expression:
        return Binary("*", as_expression(other), self)

    @_defer_to_arrays
    def __truediv__(self, other: ExpressionLike) -> Expression:
        return Binary("/", self, as_expression(other))

    @_defer_to_arrays
    def __rtruediv__(self, other: ExpressionLike) -> Expression:
        return Binary("/", as_expression(other), self)

    @_defer_to_arrays
    def __pow__(self, other: ExpressionLike) -> Expression:
        return Binary("**", self, as_expression(other))

    @_defer_to_arrays
    def __rpow__(self, other: ExpressionLike) -> Expression:
        return Binary("**", as_expression(other), self)

    def __neg__(self) -> Expression:
        return Unary("neg", self)

    def __pos__(self) -> Expression:
        return self

    def __abs__(self) -> Expression:
        return Unary("abs", self)

    # Comparisons build constraints. Python calls the reflected method when the left operand
    # is a number, so `0 <= x` arrives here as `x >= 0`, which is what we want.
    @_defer_to_arrays
    def __eq__(self, other: object) -> Comparison:  # type: ignore[override]
        return Comparison(self, "==", as_expression(other))

    @_defer_to_arrays
    def __le__(self, other: ExpressionLike) -> Comparison:
        return Comparison(self, "<=", as_expression(other))

    @_defer_to_arrays
    def __ge__(self, other: ExpressionLike) -> Comparison:
        return Comparison(self, ">=", as_expression(other))

    def __lt__(self, other: ExpressionLike) -> Comparison:
        raise ModelError(strict(f"{self} < {other}", "<="))

    def __gt__(self, other: ExpressionLike) -> Comparison:
        raise ModelError(strict(f"{self} > {other}", ">="))

    def __ne__(self, other: object) -> bool:
        raise ModelError(f"`{self} != {other}` has no meaning as a constraint; use ==, <= or >=")

    __hash__ = object.__hash__

    def __bool__(self) -> bool:
        raise ModelError(advice(written(), str(self)) or no_truth(str(self)))

    def __float__(self) -> float:
        raise ModelError(no_value(str(self)))

    def at(self, time: Any) -> Any:
        """The value of this dynamic expression at ``time`` inside its phase (an :class:`At`
        term, a number like ``final(x)``), for boundary constraints and the objective; an
        array of times gives an array of terms, so that a least-squares fit reads
        ``sum((x.at(times) - data) ** 2)``.

        ``time`` is a constant, on a phase whose initial and final times are fixed, or an
        expression of the phase's initial and final times at a fixed fraction of it, as
        ``initial(t) + 0.5 * (final(t) - initial(t))``.

        >>> from judo import DynModel, final, initial
        >>> from judo.interface.testing import MockOptimizer
        >>> dop = DynModel(MockOptimizer); t = dop.phase("t")
        >>> x = dop.variable("x", defined_on=t)
        >>> print(x.at(2.0) >= 1)
        x.at(2.0) >= 1.0
        >>> print((x + 1).at(initial(t) + 0.5 * (final(t) - initial(t))))
        (x + 1.0).at(initial(t) + 0.5 * (final(t) - initial(t)))
        >>> [str(term) for term in x.at([1.0, 2.0])]
        ['x.at(1.0)', 'x.at(2.0)']
        """
        if isinstance(time, (list, tuple, np.ndarray)):
            times = np.asarray(time, dtype=object)
            terms = np.empty(times.shape, dtype=object)
            for index in np.ndindex(times.shape):
                terms[index] = self.at(times[index])
            return INSTALLED["array"](terms)  # compares element by element
        moment = as_expression(time)
        phase = at_phase(self, moment)
        return At(self, phase, moment)

    def __array_ufunc__(self, ufunc: Any, method: str, *inputs: Any, **kwargs: Any) -> Any:
        # numpy's ufuncs on expressions (np.sin(x), np.float64(2) * x, an array + x) build
        # judo nodes; the dispatch lives with the arrays of expressions.
        return INSTALLED["ufunc"](ufunc, method, inputs, kwargs)

    def children(self) -> tuple[Expression, ...]:
        """The direct sub-expressions of this node.

        >>> from judo.interface.expressions import VariableRef
        >>> len((VariableRef(0, "x", phase=0) + 1).children())
        2
        """
        return ()

    def __str__(self) -> str:
        return str(INSTALLED["text"](self))

    def __repr__(self) -> str:
        return f"<judo expression {self}>"


class Constant(Expression):
    """A real number.

    >>> from judo.interface.expressions import Constant
    >>> Constant(2).value
    2.0
    """

    __slots__ = ("value",)

    def __init__(self, value: float) -> None:
        self.value = float(value)


class VariableRef(Expression):
    """A decision variable: dynamic when defined on a phase, static (a parameter) otherwise.

    Args:
        index: the variable's position in its problem.
        name: the user's name for it.
        phase: the index of the phase it is defined on, or None for a static variable.

    >>> from judo.interface.expressions import VariableRef
    >>> VariableRef(1, "u", phase=0).is_dynamic
    True
    """

    __slots__ = ("index", "name", "phase")
    _place = "phase"

    def __init__(self, index: int, name: str, phase: int | None) -> None:
        self.index = index
        self.name = name
        self.phase = phase

    @property
    def is_dynamic(self) -> bool:
        """Whether the variable is a function of its phase's independent variable.

        >>> from judo.interface.expressions import VariableRef
        >>> VariableRef(0, "x", phase=0).is_dynamic, VariableRef(1, "p", phase=None).is_dynamic
        (True, False)
        """
        return self.phase is not None


class PhaseTime(Expression):
    """The independent variable (usually time) of a phase.

    >>> from judo.interface.expressions import PhaseTime
    >>> print(PhaseTime(0, "t") * 2)
    t * 2.0
    """

    __slots__ = ("index", "name")
    _place = "phase"

    def __init__(self, index: int, name: str) -> None:
        self.index = index
        self.name = name

    @property
    def phase(self) -> int:
        """The index of the phase, so that phase times and variables read alike.

        >>> from judo.interface.expressions import PhaseTime
        >>> PhaseTime(1, "s").phase
        1
        """
        return self.index


class NamedRef(Expression):
    """A named expression: a sub-expression the user gave a name, compiled once.

    >>> from judo.interface.expressions import NamedRef, VariableRef
    >>> x = VariableRef(0, "x", phase=0)
    >>> r = NamedRef(0, "r", x + 1)
    >>> print(r * 2)
    r * 2.0
    """

    __slots__ = ("index", "name", "expression")

    def __init__(self, index: int, name: str, expression: Expression) -> None:
        self.index = index
        self.name = name
        self.expression = expression

    def children(self) -> tuple[Expression, ...]:
        return (self.expression,)


class Unary(Expression):
    """An elementary function (``sin``, ``exp``, ...) or negation of one argument.

    >>> from judo.interface.expressions import Unary, VariableRef
    >>> print(Unary("exp", VariableRef(0, "x", phase=0)))
    exp(x)
    """

    __slots__ = ("function", "argument")

    def __init__(self, function: str, argument: Expression) -> None:
        if function not in FUNCTIONS or FUNCTIONS[function].arity != 1:
            raise ModelError(f"unknown function {function!r}; judo has {UNARY_FUNCTIONS}")
        self.function = function
        self.argument = argument

    def children(self) -> tuple[Expression, ...]:
        return (self.argument,)


class Binary(Expression):
    """An arithmetic operation ``+ - * / **`` of two expressions.

    >>> from judo.interface.expressions import Binary, Constant
    >>> Binary("*", Constant(2), Constant(3)).operator
    '*'
    """

    __slots__ = ("operator", "left", "right")

    def __init__(self, operator: str, left: Expression, right: Expression) -> None:
        self.operator = operator
        self.left = left
        self.right = right

    def children(self) -> tuple[Expression, ...]:
        return (self.left, self.right)


class _PhaseOperator(Expression):
    """An operator that reduces a dynamic expression of one phase to a number."""

    __slots__ = ("argument", "phase")
    _label = ""
    _place = "boundary"

    def __init__(self, argument: Expression, phase: int) -> None:
        self.argument = argument
        self.phase = phase

    def children(self) -> tuple[Expression, ...]:
        return (self.argument,)


class Initial(_PhaseOperator):
    """The value of a dynamic expression at the start of its phase.

    >>> from judo.interface.expressions import Initial, VariableRef
    >>> print(Initial(VariableRef(0, "x", phase=0), 0))
    initial(x)
    """

    __slots__ = ()
    _label = "initial"


class Final(_PhaseOperator):
    """The value of a dynamic expression at the end of its phase.

    >>> from judo.interface.expressions import Final, VariableRef
    >>> print(Final(VariableRef(0, "x", phase=0), 0))
    final(x)
    """

    __slots__ = ()
    _label = "final"


class Integral(_PhaseOperator):
    """The integral of a dynamic expression over its phase.

    >>> from judo.interface.expressions import Integral, VariableRef
    >>> print(Integral(VariableRef(0, "u", phase=0) ** 2, 0))
    integral(u ** 2.0)
    """

    __slots__ = ()
    _label = "integral"


class At(_PhaseOperator):
    """The value of a dynamic expression at a time inside its phase: ``x.at(2.0)``.

    ``time`` is a constant (on a phase whose initial and final times are fixed) or an
    expression of the phase's initial and final times at a fixed fraction of it, as
    ``initial(t) + 0.5 * (final(t) - initial(t))``; the solver puts a mesh boundary there,
    so that the value is a node's, not an interpolation.

    >>> from judo.interface.expressions import At, Constant, VariableRef
    >>> print(At(VariableRef(0, "x", phase=0), 0, Constant(2.0)))
    x.at(2.0)
    """

    __slots__ = ("time",)
    _label = "at"

    def __init__(self, argument: Expression, phase: int, time: Expression) -> None:
        super().__init__(argument, phase)
        self.time = time

    def children(self) -> tuple[Expression, ...]:
        return (self.argument, self.time)


class Derivative(Expression):
    """The derivative of a state with respect to its phase's independent variable.

    It only appears on the left of a dynamic equation, ``derivative(x) == f``.

    >>> from judo.interface.expressions import Derivative, VariableRef
    >>> print(Derivative(VariableRef(0, "x", phase=0)))
    derivative(x)
    """

    __slots__ = ("variable",)
    _place = "derivative"

    def __init__(self, variable: VariableRef) -> None:
        self.variable = variable

    def children(self) -> tuple[Expression, ...]:
        return (self.variable,)

    def _misuse(self, *_: Any) -> Expression:
        raise ModelError(
            f"{self} can only stand alone on the left of a dynamic equation, as in "
            f"`derivative({self.variable.name}) == f`; move the other terms into f"
        )

    __add__ = __radd__ = __sub__ = __rsub__ = __mul__ = __rmul__ = _misuse
    __truediv__ = __rtruediv__ = __pow__ = __rpow__ = __neg__ = _misuse


def as_expression(value: object) -> Expression:
    """Turn a number (or an expression) into an expression node.

    >>> from judo.interface.expressions import as_expression
    >>> as_expression(3).value
    3.0
    """
    if isinstance(value, Expression):
        return value
    if isinstance(value, Comparison):
        raise ModelError(_CHAINED)
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return Constant(float(value))
    if (
        isinstance(value, numbers.Complex)
        or getattr(getattr(value, "dtype", None), "kind", "") == "c"
    ):
        raise ModelError(
            f"cannot use the complex number {value!r} in a judo expression: judo's variables "
            "and functions are real; use its real part (value.real) if that is what you mean"
        )
    if hasattr(value, "shape") and getattr(value, "shape", None) == ():
        if isinstance(value, np.ndarray) and value.dtype == np.dtype(object):  # holds an expression
            return as_expression(value[()])
        return Constant(float(value))  # type: ignore[arg-type]  # a numpy scalar or 0-d array
    if hasattr(value, "shape") and hasattr(value, "dtype"):
        raise ModelError(
            f"an array of shape {value.shape} where one judo expression is expected; reduce it "
            "to one (np.sum(q), q @ q) or take one element (q[0]); constraints and "
            "derivative(...) take arrays, one element each"
        )
    raise ModelError(
        f"cannot use {value!r} (of type {type(value).__name__}) in a judo expression; "
        "use numbers, judo variables, expressions and judo functions"
    )
