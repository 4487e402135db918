"""Element-wise MX arithmetic without SWIG's overload dispatch.

CasADi's Python operators on MX (``x + y``, ``2.0 * x``, ``x / d``) call functions overloaded
for every type (float, DM, SX, MX, Sparsity), and picking the overload costs 20 to 60 us a
call, more than building the node; ``MX.binary`` takes MX alone and costs 2 to 4 us. The
operators build their node with it, in C++, so the node is the same: a transcription built
with these serializes to the same bytes as one built with the operators.

>>> import casadi
>>> from judo.interesso.transcription._mx import plus, times
>>> x = casadi.MX.sym("x")
>>> same = casadi.Function("f", [x], [times(2.0, plus(x, 1.0))])
>>> same.serialize() == casadi.Function("f", [x], [2.0 * (x + 1.0)]).serialize()
True
"""

from __future__ import annotations

from typing import Any

import casadi

__all__ = ["column", "divide", "minus", "plus", "times"]

_binary = casadi.MX.binary


def _mx(value: Any) -> casadi.MX:
    """``value`` as an MX: itself, or a constant (as the operators convert a float or a DM)."""
    return value if isinstance(value, casadi.MX) else casadi.MX(value)


def plus(x: Any, y: Any) -> casadi.MX:
    """``x + y`` for MX, floats and DM (see the module's example)."""
    return _binary(casadi.OP_ADD, _mx(x), _mx(y))


def minus(x: Any, y: Any) -> casadi.MX:
    """``x - y`` for MX, floats and DM.

    >>> import casadi
    >>> from judo.interesso.transcription._mx import minus
    >>> float(casadi.evalf(minus(casadi.MX(3.0), 1.0)))
    2.0
    """
    return _binary(casadi.OP_SUB, _mx(x), _mx(y))


def times(x: Any, y: Any) -> casadi.MX:
    """``x * y`` (element-wise) for MX, floats and DM (see the module's example)."""
    return _binary(casadi.OP_MUL, _mx(x), _mx(y))


def divide(x: Any, y: Any) -> casadi.MX:
    """``x / y`` (element-wise) for MX, floats and DM.

    >>> import casadi
    >>> from judo.interesso.transcription._mx import divide
    >>> float(casadi.evalf(divide(casadi.MX(3.0), 2.0)))
    1.5
    """
    return _binary(casadi.OP_DIV, _mx(x), _mx(y))


def column(x: casadi.MX) -> casadi.MX:
    """``casadi.vec(x)``: a column is its own (CasADi returns it, after the dispatch).

    >>> import casadi
    >>> from judo.interesso.transcription._mx import column
    >>> x = casadi.MX.sym("x", 3)
    >>> column(x) is x, column(casadi.MX.sym("y", 2, 2)).shape
    (True, (4, 1))
    """
    return x if x.size2() == 1 else casadi.vec(x)
