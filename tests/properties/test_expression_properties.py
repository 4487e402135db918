"""Property: judo's numpy evaluator and interesso's compiled CasADi function give the same values.

Random expression trees over two dynamic variables ``x`` and ``y``, a static variable ``p`` and
the phase time ``t`` are built with judo's own operators (``+ - * / **`` and unary minus, with
plain numbers on either side) and functions (``judo.sin``, ``judo.exp``, ..., ``abs`` and numpy
ufuncs on expressions), with named expressions and sub-trees used twice. Each tree is evaluated
at random finite inputs:

* by :func:`judo.interface.evaluate.evaluate`, judo's numpy evaluator (NaN where a function is
  undefined), which ``dyn_value`` and ``verify()`` use;
* by :func:`judo.interesso.compilation.expressions.to_casadi` made into a ``casadi.Function``,
  which is what the solver sees;
* by this module's own walk of the tree, applying numpy's function of each node (IEEE
  arithmetic node by node) and carrying a bound of how far a few ulps of difference in one
  node (numpy's ``pow`` against CasADi's products, say) can move the result.

The reference values are that node-by-node IEEE evaluation. The properties:

* judo's evaluator is exactly numpy node by node;
* where every intermediate value is finite, CasADi's value matches to 1e-9 relative + 1e-12
  absolute, widened only by the propagated bound where the tree is ill-conditioned there
  (``cos(y ** -3)`` at ``y = 1e-8``: one ulp of ``y ** -3`` changes the cosine);
* where some intermediate value is NaN or infinite (0/0, log(-1), 1/0, inf - inf), CasADi's
  value is the same: NaN at the same points, infinities of the same sign, and the same finite
  limits (``exp(-1/0) = 0``, ``arctan(x/0) = -pi/2`` for ``x < 0``).

The last property fails (see the xfails at the end): CasADi's SX algebra simplifies the
compiled graph in ways that are not IEEE-faithful.
"""

from __future__ import annotations

import operator
from collections.abc import Callable

import casadi
import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import judo
from judo.interesso.compilation.expressions import to_casadi
from judo.interface.evaluate import evaluate
from judo.interface.expressions import (
    Binary,
    Constant,
    Expression,
    NamedRef,
    PhaseTime,
    Unary,
    VariableRef,
)

X = VariableRef(0, "x", phase=0)
Y = VariableRef(1, "y", phase=0)
P = VariableRef(2, "p", phase=None)
T = PhaseTime(0, "t")
LEAVES = (X, Y, P, T)

UNARY = (
    judo.sin,
    judo.cos,
    judo.tan,
    judo.exp,
    judo.log,
    judo.sqrt,
    judo.sinh,
    judo.cosh,
    judo.tanh,
    judo.arcsin,
    judo.arccos,
    judo.arctan,
    abs,
    operator.neg,
    np.sin,
    np.square,
)
BINARY = (operator.add, operator.sub, operator.mul, operator.truediv)

numbers = st.floats(min_value=-3.0, max_value=3.0, allow_nan=False, allow_infinity=False)
simple_numbers = st.sampled_from([0.0, 1.0, -1.0, 0.5, 2.0])
any_number = st.one_of(numbers, simple_numbers)
leaves = st.one_of(st.sampled_from(LEAVES), any_number.map(Constant))


def _unary(parts: tuple) -> Expression:
    function, argument = parts
    return function(argument)


def _binary(parts: tuple) -> Expression:
    # A plain number on either side exercises the reflected operators (2 - x, 1 / x).
    function, left, right, swap = parts
    return function(right, left) if swap else function(left, right)


def _twice(parts: tuple) -> Expression:
    # One node on both sides, as a named expression is used: r * r, r - r.
    function, shared = parts
    return function(shared, shared)


def _extend(children: st.SearchStrategy) -> st.SearchStrategy:
    operands = st.one_of(children, any_number)
    unary = st.tuples(st.sampled_from(UNARY), children).map(_unary)
    binary = st.tuples(st.sampled_from(BINARY), children, operands, st.booleans())
    pow_ = st.just(operator.pow)
    integer_power = st.tuples(pow_, children, st.integers(-3, 4), st.just(False))
    # x ** 0.5, and 0.5 ** x through the reflected operator.
    real_power = st.tuples(pow_, children, st.sampled_from([0.5, 1.5, -0.5]), st.booleans())
    free_power = st.tuples(pow_, children, children, st.just(False))  # x ** y
    twice = st.tuples(st.sampled_from(BINARY), children).map(_twice)
    named = children.map(lambda body: NamedRef(0, "r", body))
    powers = st.one_of(integer_power, integer_power, real_power, free_power)
    return st.one_of(unary, binary.map(_binary), powers.map(_binary), twice, named)


expressions = st.recursive(leaves, _extend, max_leaves=12)
inputs = st.floats(min_value=-4.0, max_value=4.0, allow_nan=False, allow_infinity=False)
# Rows (x, y, t): the dynamic variables and the phase time at a few instants.
rows = st.lists(st.tuples(inputs, inputs, inputs), min_size=1, max_size=6)


def numpy_values(expression: Expression, points: list, p: float) -> np.ndarray:
    """judo's numpy evaluator, at the instants ``points`` (x, y, t), with the static value p."""
    x, y, t = (np.array(column, dtype=float) for column in zip(*points))
    values = {0: lambda _: x, 1: lambda _: y, 2: p}
    value = evaluate(expression, values.__getitem__, t)
    return np.broadcast_to(np.asarray(value, dtype=float), (len(points),)).copy()


def casadi_values(expression: Expression, points: list, p: float) -> np.ndarray:
    """The expression compiled by interesso into a CasADi function, at the same instants."""
    symbols = {node: casadi.SX.sym(node.name) for node in LEAVES}
    leaf = {id(node): symbol for node, symbol in symbols.items()}.get
    inputs = [symbols[X], symbols[Y], symbols[T], symbols[P]]
    function = casadi.Function("f", inputs, [to_casadi(expression, leaf, {})])
    x, y, t = (casadi.DM(list(column)).T for column in zip(*points))
    return np.array(function.map(len(points))(x, y, t, p)).ravel()


def readable(expression: Expression) -> str:
    """The expression with its named expressions written out, for failure messages."""
    if isinstance(expression, NamedRef):
        return f"{{{readable(expression.expression)}}}"
    if isinstance(expression, Unary):
        return f"{expression.function}({readable(expression.argument)})"
    if isinstance(expression, Binary):
        return f"({readable(expression.left)} {expression.operator} {readable(expression.right)})"
    return str(expression)


_FUNCTIONS = {
    "neg": np.negative,
    "abs": np.abs,
    "sin": np.sin,
    "cos": np.cos,
    "tan": np.tan,
    "exp": np.exp,
    "log": np.log,
    "sqrt": np.sqrt,
    "sinh": np.sinh,
    "cosh": np.cosh,
    "tanh": np.tanh,
    "arcsin": np.arcsin,
    "arccos": np.arccos,
    "arctan": np.arctan,
}
_OPERATORS = {"+": np.add, "-": np.subtract, "*": np.multiply, "/": np.divide, "**": np.power}
# Bounds of |f'| on [a - e, a + e]: a global Lipschitz constant, or the largest |f'| at the ends
# and the middle (|f'| is monotone or convex there), NaN if the interval leaves the domain.
_LIPSCHITZ_ONE = ("neg", "abs", "sin", "cos", "tanh", "arctan")
_SLOPES = {
    "exp": np.exp,
    "sinh": np.cosh,
    "cosh": np.sinh,
    "tan": lambda a: 1 + np.tan(a) ** 2,
    "log": lambda a: np.where(a > 0, 1 / a, np.nan),
    "sqrt": lambda a: 0.5 / np.sqrt(a),
    "arcsin": lambda a: 1 / np.sqrt(1 - a * a),
    "arccos": lambda a: 1 / np.sqrt(1 - a * a),
}
ELEMENTARY_ULPS = 8  # numpy's SIMD functions are within 4 ulps; CasADi's x**-3 is 1/(x*sq(x))


def _steepest(slope: Callable, a: np.ndarray, error: np.ndarray) -> np.ndarray:
    ends = np.abs(np.broadcast_arrays(slope(a - error), slope(a), slope(a + error)))
    return np.where(np.isnan(ends).any(axis=0), np.inf, ends.max(axis=0))


def _times(slope: np.ndarray, error: np.ndarray) -> np.ndarray:
    # An exact operand (error 0) contributes nothing, whatever the slope (0 * inf = 0 here).
    return np.where(error == 0, 0.0, np.abs(slope) * error)


def reference(expression: Expression, points: list, p: float) -> tuple[np.ndarray, ...]:
    """numpy applied node by node: (values, bound on CasADi's deviation, all intermediates finite).

    The bound is what rounding differences of a few ulps in each node (none in an exact leaf)
    can grow to through the rest of the tree; it is NaN or inf where the tree is singular.
    """
    x, y, t = (np.array(column, dtype=float) for column in zip(*points))
    # Numbers stay scalars, as in judo's evaluator: numpy's power(x, -1.0) of a scalar exponent
    # takes a reciprocal, of an array of exponents a pow(), and they differ in the last bit.
    leaves = {id(X): x, id(Y): y, id(T): t, id(P): np.float64(p)}
    memo: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    def walk(node: Expression) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if id(node) in memo:
            return memo[id(node)]
        if isinstance(node, Constant):
            value, error, finite = np.float64(node.value), 0.0, True
        elif id(node) in leaves:
            value, error, finite = leaves[id(node)], 0.0, True
        elif isinstance(node, NamedRef):
            value, error, finite = walk(node.expression)
        elif isinstance(node, Unary):
            a, e, finite = walk(node.argument)
            value = _FUNCTIONS[node.function](a)
            if node.function in _LIPSCHITZ_ONE:
                error = e + (0 if node.function in ("neg", "abs") else ulp(value))
            else:
                steepest = _steepest(_SLOPES[node.function], a, e)
                error = _times(steepest, e) + ELEMENTARY_ULPS * ulp(value)
        else:
            (a, e_a, finite_a), (b, e_b, finite_b) = walk(node.left), walk(node.right)
            value, finite = _OPERATORS[node.operator](a, b), finite_a & finite_b
            error = _binary_error(node.operator, a, e_a, b, e_b, value)
        result = value, error, finite & np.isfinite(value)
        memo[id(node)] = result
        return result

    with np.errstate(all="ignore"):
        return tuple(np.broadcast_to(part, x.shape) for part in walk(expression))


def ulp(value: np.ndarray) -> np.ndarray:
    return np.spacing(np.abs(value))


def _binary_error(
    symbol: str, a: np.ndarray, e_a: np.ndarray, b: np.ndarray, e_b: np.ndarray, value: np.ndarray
) -> np.ndarray:
    if symbol in "+-":
        return e_a + e_b + ulp(value)
    if symbol == "*":
        return _times(b, e_a) + _times(a, e_b) + e_a * e_b + ulp(value)
    if symbol == "/":
        # |a/b - (a + da)/(b + db)| <= (|b| e_a + |a| e_b) / (|b| (|b| - e_b)) for e_b < |b|.
        spread = _times(b, e_a) + _times(a, e_b)
        denominator = np.abs(b) * (np.abs(b) - e_b)
        return np.where(spread == 0, 0.0, spread / np.where(denominator > 0, denominator, 0.0))
    # a ** b: the largest slopes over the corners of the box [a -+ e_a] x [b -+ e_b].
    corners = [(a + i * e_a, b + j * e_b) for i in (-1, 0, 1) for j in (-1, 0, 1)]
    by_a = np.abs(np.broadcast_arrays(*(v * u ** (v - 1) for u, v in corners)))
    by_b = np.abs(np.broadcast_arrays(*(u**v * np.log(np.abs(u)) for u, v in corners)))
    by_a = np.where(np.isnan(by_a).any(axis=0), np.inf, by_a.max(axis=0))
    by_b = np.where(np.isnan(by_b).any(axis=0), np.inf, by_b.max(axis=0))
    return _times(by_a, e_a) + _times(by_b, e_b) + ELEMENTARY_ULPS * ulp(value)


SETTINGS = settings(
    max_examples=300, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow]
)


@SETTINGS
@given(expressions, rows, inputs)
@example(X**3 - 2 * X * Y + judo.exp(-(T**2)), [(-1.5, 2.0, 0.5)], 0.0)
@example(judo.arcsin(X / 4) / judo.log(abs(Y) + 1), [(4.0, -1.0, 0.0), (5.0, 0.0, 0.0)], 1.0)
def test_the_evaluator_is_numpy_node_by_node(
    expression: Expression, points: list, p: float
) -> None:
    expected, _, _ = reference(expression, points, p)
    np.testing.assert_array_equal(numpy_values(expression, points, p), expected)


@SETTINGS
@given(expressions, rows, inputs)
@example(X**3 - 2 * X * Y + judo.exp(-(T**2)), [(-1.5, 2.0, 0.5)], 0.0)
@example(judo.sqrt(abs(X)) ** -3 / (1 + P**2), [(-2.0, 0.0, 0.0), (1e-3, 0.0, 0.0)], 3.0)
@example(judo.cos(Y**-3), [(0.0, 1e-8, 0.0), (0.0, 0.5, 0.0)], 0.0)  # ill-conditioned at 1e-8
def test_finite_arithmetic_agrees(expression: Expression, points: list, p: float) -> None:
    expected, bound, finite = reference(expression, points, p)
    actual = casadi_values(expression, points, p)
    with np.errstate(all="ignore"):  # an infinite bound where the tree is singular
        tolerance = 1e-12 + 1e-9 * np.abs(expected) + 2 * np.nan_to_num(bound, nan=np.inf)
        wrong = finite & ~(np.abs(actual - expected) <= tolerance)
    assert not wrong.any(), (
        f"{readable(expression)} at (x, y, t) = {np.array(points)[wrong].tolist()}, p = {p}: "
        f"CasADi {actual[wrong]}, numpy {expected[wrong]}, tolerance {tolerance[wrong]}"
    )


NAMED_RECIPROCAL = NamedRef(0, "r", 1 / X)

# Minimal failing examples of the property below: (expression, x, the IEEE value). CasADi's SX
# rewrites `a / 0` to +inf whatever a is, `a / a` to 1, `a - a` to 0 and `0 * a` to 0 while it
# builds the graph, so the compiled function loses the NaN, or the sign of the infinity.
SIMPLIFIED = [
    pytest.param(X / 0, -1.0, -np.inf, id="x/0 at x=-1"),
    pytest.param(X / 0, 0.0, np.nan, id="x/0 at x=0"),
    pytest.param(judo.arctan(X / 0), -1.0, -np.pi / 2, id="arctan(x/0) at x=-1"),
    pytest.param(judo.exp(-1 / (0 * X)), 1.0, 0.0, id="exp(-1/(0*x)) at x=1"),
    pytest.param(X / X, 0.0, np.nan, id="x/x at x=0"),
    pytest.param(NAMED_RECIPROCAL - NAMED_RECIPROCAL, 0.0, np.nan, id="r-r, r=1/x, at x=0"),
    pytest.param(0 * judo.log(X), -1.0, np.nan, id="0*log(x) at x=-1"),
]
BUG = (
    "judo bug: to_casadi builds CasADi SX graphs, whose algebraic simplifications (a/0 -> inf, "
    "a/a -> 1, a-a -> 0, 0*a -> 0) disagree with the numpy evaluator on NaN and inf"
)


@pytest.mark.parametrize("expression, x, expected", SIMPLIFIED)
def test_the_minimal_examples_have_these_ieee_values(
    expression: Expression, x: float, expected: float
) -> None:
    point = [(x, 0.0, 0.0)]
    np.testing.assert_array_equal(reference(expression, point, 0.0)[0], [expected])
    np.testing.assert_array_equal(numpy_values(expression, point, 0.0), [expected])


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=BUG)
@pytest.mark.parametrize("expression, x, expected", SIMPLIFIED)
def test_minimal_non_finite_disagreements(
    expression: Expression, x: float, expected: float
) -> None:
    actual = casadi_values(expression, [(x, 0.0, 0.0)], 0.0)
    np.testing.assert_array_equal(actual, [expected], err_msg=readable(expression))


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=BUG)
@SETTINGS
@given(expressions, rows, inputs)
@example(X / 0, [(-1.0, 0.0, 0.0)], 0.0)
def test_non_finite_arithmetic_agrees(expression: Expression, points: list, p: float) -> None:
    expected, _, finite = reference(expression, points, p)
    actual = casadi_values(expression, points, p)
    np.testing.assert_allclose(
        actual[~finite], expected[~finite], rtol=1e-9, atol=1e-12, err_msg=readable(expression)
    )
