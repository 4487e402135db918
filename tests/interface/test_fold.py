"""Every backend's table covers every node type; expm1 and log1p work everywhere."""

import math

import numpy as np
import pytest

import judo
from judo.interface import Expression
from judo.interface.elementary import FUNCTIONS
from judo.interface.evaluate import evaluate, numpy_handlers
from judo.interface.expressions import VariableRef
from judo.interface.fold import handler_for, node_types
from judo.interface.text import PRINTING

X = VariableRef(0, "x", phase=0)


def _backends() -> dict:
    from judo.interesso.compilation.expressions import casadi_handlers

    return {
        "numpy": numpy_handlers({}.__getitem__, None, None),
        "casadi": casadi_handlers(),
        "printing": PRINTING,
    }


@pytest.mark.parametrize("backend", ["numpy", "casadi", "printing"])
def test_every_backend_handles_every_node_type(backend: str) -> None:
    import judo.interesso  # noqa: F401  (every module that may define node types)

    handlers = _backends()[backend]
    kinds = node_types(Expression)
    assert len(kinds) >= 14
    for kind in kinds:
        handler_for(handlers, kind)  # raises for a node type the backend forgot


def test_a_node_type_without_handler_is_refused() -> None:
    class Delay(Expression):
        __slots__ = ()

    with pytest.raises(TypeError, match="unknown expression node type Delay"):
        evaluate(Delay(), {}.__getitem__)


@pytest.mark.parametrize("name", ["expm1", "log1p"])
def test_expm1_and_log1p_are_judo_functions(name: str) -> None:
    function = getattr(judo, name)
    assert name in judo.__all__ and FUNCTIONS[name].arity == 1
    assert str(function(X)) == f"{name}(x)"
    assert str(getattr(np, name)(X)) == f"{name}(x)"  # numpy's ufunc on an expression
    assert function(1e-12) == pytest.approx(1e-12, rel=1e-12)
    times = np.array([1e-9, 0.5])
    value = evaluate(function(X), {0: lambda t: t}.__getitem__, times)
    np.testing.assert_allclose(value, getattr(np, name)(times), rtol=1e-15)


@pytest.mark.parametrize("name", ["expm1", "log1p"])
def test_expm1_and_log1p_compile_to_casadi(name: str) -> None:
    casadi = pytest.importorskip("casadi")
    from judo.interesso.compilation.expressions import to_casadi

    symbol = casadi.SX.sym("s")
    compiled = to_casadi(getattr(judo, name)(X), {id(X): symbol}.get, {})
    result = float(casadi.Function("f", [symbol], [compiled])(1e-9))
    assert result == pytest.approx(getattr(math, name)(1e-9), rel=1e-14)


def test_expm1_and_log1p_solve_and_verify() -> None:
    pytest.importorskip("casadi")
    from judo import DynModel, derivative, expm1, final, initial, integral, interesso, log1p

    model = DynModel(interesso.Optimizer)
    t = model.phase("t")
    model.constraint(initial(t) == 0)
    model.constraint(final(t) == 1)
    x = model.variable("x", defined_on=t)
    u = model.variable("u", defined_on=t)
    model.constraint(derivative(x) == expm1(u) - log1p(x**2))
    model.constraint(initial(x) == 0)
    model.constraint(final(x) == 0.5)
    model.objective("min", integral(u**2))
    model.optimize()
    assert model.termination_status().is_success
    assert model.verify().max_relative_deviation < 1e-5
