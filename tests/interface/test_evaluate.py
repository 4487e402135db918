"""The numpy evaluator, checked against numpy itself on random inputs."""

import warnings

import numpy as np
import pytest
import scipy.special

from judo.interface.elementary import FUNCTIONS, OPERATORS
from judo.interface.errors import UnsupportedError
from judo.interface.evaluate import evaluate
from judo.interface.expressions import (
    UNARY_FUNCTIONS,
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

RNG = np.random.default_rng(20241214)
TIMES = np.sort(RNG.uniform(-3.0, 3.0, 40))
X = VariableRef(0, "x", phase=0)
Y = VariableRef(1, "y", phase=0)
P = VariableRef(2, "p", phase=None)
T = PhaseTime(0, "t")


def x_of(t):  # noqa: ANN001, ANN201
    return np.sin(1.3 * t) + 0.2 * t


def y_of(t):  # noqa: ANN001, ANN201
    return 1.5 + np.cos(t) ** 2


VALUES = {0: x_of, 1: y_of, 2: 0.75}


def at(expression: Expression, times=TIMES):  # noqa: ANN001, ANN201
    return evaluate(expression, VALUES.__getitem__, times, lambda phase: (-3.0, 3.0))


UNARY = sorted(name for name, function in FUNCTIONS.items() if function.arity == 1)


def test_the_registry_holds_every_judo_function_and_operator():
    assert set(UNARY) == set(UNARY_FUNCTIONS) | {"neg"}
    assert set(OPERATORS) == {"+", "-", "*", "/", "**"}


@pytest.mark.parametrize("function", UNARY)
def test_unary_functions_match_numpy(function):
    expected = (
        scipy.special.erf
        if function == "erf"
        else getattr(np, {"neg": "negative"}.get(function, function))
    )
    with np.errstate(all="ignore"):
        direct = expected(x_of(TIMES))
    np.testing.assert_allclose(at(Unary(function, X)), direct, rtol=1e-15, equal_nan=True)


@pytest.mark.parametrize("operator", sorted(OPERATORS))
def test_binary_operators_match_numpy(operator):
    function = {"+": np.add, "-": np.subtract, "*": np.multiply, "/": np.divide, "**": np.power}
    with np.errstate(all="ignore"):
        direct = function[operator](x_of(TIMES), y_of(TIMES))
        with_static = function[operator](y_of(TIMES), 0.75)
    np.testing.assert_allclose(at(Binary(operator, X, Y)), direct, rtol=1e-15, equal_nan=True)
    np.testing.assert_allclose(at(Binary(operator, Y, P)), with_static, rtol=1e-15)


def test_a_compound_expression_matches_numpy():
    expression = 2 * X**2 - Y / (1 + T) * P + abs(X) ** 0.5
    x, y = x_of(TIMES), y_of(TIMES)
    with np.errstate(all="ignore"):
        direct = 2 * x**2 - y / (1 + TIMES) * 0.75 + np.abs(x) ** 0.5
    np.testing.assert_allclose(at(expression), direct, rtol=1e-14)


def test_undefined_values_are_nan_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        values = at(Unary("log", T))
    assert np.isnan(values[TIMES < 0]).all() and np.isfinite(values[TIMES > 0]).all()


def test_leaves_named_expressions_and_static_values():
    assert at(Constant(2.5)) == 2.5
    np.testing.assert_array_equal(at(T), TIMES)
    np.testing.assert_allclose(at(NamedRef(0, "r", X + 1) * 2), 2 * (x_of(TIMES) + 1))
    assert float(evaluate(3 * P, VALUES.__getitem__)) == 2.25


def test_initial_and_final_read_the_phase_span():
    span = {0: (0.5, 2.0)}.__getitem__
    value = evaluate(Final(X, 0) - Initial(X, 0) + Final(T, 0), VALUES.__getitem__, None, span)
    assert value == pytest.approx(x_of(2.0) - x_of(0.5) + 2.0, rel=1e-15)


def test_a_shared_node_is_evaluated_once():
    calls = []

    def counted(t):  # noqa: ANN001, ANN202
        calls.append(1)
        return 2 * t

    shared = X * X
    evaluate(shared + Unary("sin", shared), {0: counted}.__getitem__, TIMES)
    assert len(calls) == 1


def test_what_cannot_be_evaluated_raises():
    with pytest.raises(UnsupportedError, match="needs the phase's initial and final times"):
        evaluate(Final(X, 0), VALUES.__getitem__)
    with pytest.raises(UnsupportedError, match=r"`integral\(x\)` cannot be evaluated"):
        evaluate(Integral(X, 0), VALUES.__getitem__, TIMES)
    with pytest.raises(UnsupportedError, match=r"`derivative\(x\)` cannot be evaluated"):
        evaluate(Derivative(X), VALUES.__getitem__, TIMES)
    with pytest.raises(TypeError, match="unknown expression node"):
        evaluate(Expression(), VALUES.__getitem__, TIMES)
