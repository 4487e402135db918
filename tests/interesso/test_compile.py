"""Tests of the compilation of expression trees to CasADi, against judo's numpy evaluator."""

import casadi
import numpy as np
import pytest

from judo.interesso.compilation.expressions import to_casadi
from judo.interface.elementary import FUNCTIONS
from judo.interface.evaluate import evaluate
from judo.interface.expressions import Binary, Constant, NamedRef, Unary, VariableRef

X = VariableRef(0, "x", phase=0)
Y = VariableRef(1, "y", phase=0)


def _compile_and_run(expression, x: float, y: float) -> float:
    sx, sy = casadi.SX.sym("x"), casadi.SX.sym("y")
    leaves = {id(X): sx, id(Y): sy}
    compiled = to_casadi(expression, leaves.get, {})
    return float(casadi.Function("f", [sx, sy], [compiled])(x, y))


def _numpy(expression, x: float, y: float) -> float:
    values = {0: lambda t: np.full_like(t, x), 1: lambda t: np.full_like(t, y)}
    return float(evaluate(expression, values.__getitem__, np.array([0.0]))[0])


@pytest.mark.parametrize(
    "function", sorted(name for name, spec in FUNCTIONS.items() if spec.arity == 1)
)
def test_every_unary_function_matches_numpy(function: str) -> None:
    expression = Unary(function, X * 0.5)
    for x in (0.3, 0.9, 1.7):
        expected = _numpy(expression, x, 0.0)
        if np.isfinite(expected):
            assert np.isclose(_compile_and_run(expression, x, 0.0), expected, rtol=1e-14)


@pytest.mark.parametrize("operator", ["+", "-", "*", "/", "**"])
def test_every_binary_operator_matches_numpy(operator: str) -> None:
    expression = Binary(operator, X, Y)
    for x, y in ((1.5, 2.0), (0.25, -3.0), (2.0, 0.5)):
        assert np.isclose(_compile_and_run(expression, x, y), _numpy(expression, x, y), rtol=1e-14)


def test_integer_power_of_negative_base_is_exact() -> None:
    assert _compile_and_run(X**3, -2.0, 0.0) == -8.0


def test_named_expressions_are_compiled_once_and_shared() -> None:
    r = NamedRef(0, "r", X + 1)
    memo: dict = {}
    sx = casadi.SX.sym("x")
    to_casadi(r * r + r, {id(X): sx}.get, memo)
    # One compiled entry per distinct node: r, its body, x, the constant, and two operations.
    assert len(memo) == 6


def test_deep_trees_do_not_overflow_the_stack() -> None:
    expression = X
    for _ in range(5000):
        expression = expression + Constant(1.0)
    assert _compile_and_run(expression, 1.0, 0.0) == 5001.0


def test_random_trees_agree_with_numpy() -> None:
    rng = np.random.default_rng(7)
    safe = ["sin", "cos", "tanh", "arctan", "exp", "neg"]
    for _ in range(50):
        expression = X if rng.random() < 0.5 else Y
        for _ in range(rng.integers(1, 8)):
            choice = rng.random()
            if choice < 0.4:
                expression = Unary(safe[rng.integers(len(safe))], expression)
            else:
                operand = [X, Y, Constant(float(rng.normal()))][rng.integers(3)]
                expression = Binary(["+", "-", "*"][rng.integers(3)], expression, operand)
        x, y = rng.normal(size=2)
        assert np.isclose(
            _compile_and_run(expression, x, y), _numpy(expression, x, y), rtol=1e-12, atol=1e-12
        )


def test_function_names_are_those_the_pattern_casadi_accepts_allows() -> None:
    import random
    import re

    from judo.interesso.compilation.compile import function_name

    # The check without a regular expression against the pattern it replaced.
    pattern = re.compile(r"[A-Za-z][A-Za-z0-9]*(_[A-Za-z0-9]+)*")
    letters = "aZ09_ é τ-²٣"
    generator = random.Random(11)
    for _ in range(20000):
        prefix = generator.choice(["phase", "x", "", "_", "a_", "1"])
        name = "".join(generator.choice(letters) for _ in range(generator.randint(0, 5)))
        candidate = f"{prefix}_{name}"
        expected = candidate if pattern.fullmatch(candidate) else f"{prefix}_3"
        assert function_name(prefix, name, 3) == expected


def _serialized(expression, symbols) -> str:
    return casadi.Function("f", list(symbols), [expression]).serialize()


@pytest.mark.parametrize("function", sorted(FUNCTIONS))
def test_a_function_compiles_to_the_node_casadis_own_function_makes(function) -> None:
    # The compiler builds the node without SWIG's overload dispatch (SX.unary, SX.binary):
    # the same node as CasADi's function of the registry's name, to the byte.
    from judo.interface.calls import BinaryFunction

    sx, sy = casadi.SX.sym("x"), casadi.SX.sym("y")
    leaves = {id(X): sx, id(Y): sy}
    spec = FUNCTIONS[function]
    if spec.arity == 1:
        expression, arguments = Unary(function, X * Y), (sx * sy,)
    else:
        expression, arguments = BinaryFunction(function, X, Y), (sx, sy)
    own = getattr(casadi, spec.casadi, None) or getattr(casadi.SX, spec.casadi)
    ours = to_casadi(expression, leaves.get, {})
    assert _serialized(ours, (sx, sy)) == _serialized(own(*arguments), (sx, sy))


@pytest.mark.parametrize("operator", ["+", "-", "*", "/", "**"])
def test_an_operator_compiles_to_the_node_casadis_operator_makes(operator) -> None:
    sx, sy = casadi.SX.sym("x"), casadi.SX.sym("y")
    leaves = {id(X): sx, id(Y): sy}
    own = {"+": sx + sy, "-": sx - sy, "*": sx * sy, "/": sx / sy, "**": sx**sy}[operator]
    ours = to_casadi(Binary(operator, X, Y), leaves.get, {})
    assert _serialized(ours, (sx, sy)) == _serialized(own, (sx, sy))
    cubed = to_casadi(Binary("**", X, Constant(3.0)), leaves.get, {})
    assert _serialized(cubed, (sx,)) == _serialized(casadi.constpow(sx, 3), (sx,))
