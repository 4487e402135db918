"""Every function node evaluates identically in the three places that evaluate it: CasADi (the
solve), judo's numpy evaluator (results) and verify's generated Python (math and numpy)."""

import math

import casadi
import numpy as np
import pytest

from judo import atan2, erf, fmax, fmin, hypot, if_else, interpolant, log10, sign
from judo.interesso.compilation.compile import compile_boundary, compile_phase
from judo.interesso.compilation.expressions import to_casadi
from judo.interesso.compilation.resimulation import phase_dynamics
from judo.interface import Problem, Solution, TerminationStatus
from judo.interface.evaluate import evaluate

GRID_X = np.array([-1.0, -0.2, 0.3, 1.0, 2.5])
GRID_Y = np.array([0.0, 0.5, 1.5, 2.0])
VALUES = np.sin(GRID_X)[:, None] * np.cos(GRID_Y)[None, :] + 0.3 * GRID_X[:, None]


def _expressions(x, y):  # noqa: ANN001, ANN202
    """The new functions of the language, at their kinks and ties too."""
    linear = interpolant("lin", GRID_X, VALUES[:, 0])
    spline = interpolant("spl", GRID_X, VALUES[:, 0], method="bspline")
    linear2 = interpolant("lin2", [GRID_X, GRID_Y], VALUES)
    spline2 = interpolant("spl2", [GRID_X, GRID_Y], VALUES, method="bspline")
    return {
        "atan2": atan2(y, x),
        "hypot": hypot(x, y),
        "fmin": fmin(x, y),
        "fmax": fmax(x, 2 * y),
        "sign": sign(x),
        "log10": log10(1 + x**2),
        "erf": erf(x),
        "abs": abs(x - y),
        "if_else >=": if_else(x >= y, x**2, y - 1),
        "if_else <=": if_else(x <= 0.3, sign(y), hypot(x, 1)),
        "linear 1-D": linear(x),
        "bspline 1-D": spline(x),
        "linear 2-D": linear2(x, y),
        "bspline 2-D": spline2(x, y),
    }


def _points() -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(1)
    x = np.concatenate([rng.uniform(-3, 4, 200), GRID_X, [0.0, 0.0, 1.0, -2.0]])
    y = np.concatenate([rng.uniform(-1, 3, 200), GRID_Y, GRID_Y[:1], [0.0, 0.0, 1.0, 2.0]])
    y[200:205] = x[200:205]  # ties: x == y (fmin, fmax, if_else at the switch)
    return x, y


def _problem():  # noqa: ANN202
    """A phase whose states' right-hand sides are the expressions, of controls x and y."""
    problem = Problem()
    problem.add_phase("t")
    x = problem.add_variable("x", phase=0)
    y = problem.add_variable("y", phase=0)
    expressions = _expressions(x, y)
    states = []
    for name, expression in expressions.items():
        state = problem.add_variable(f"s_{name}", phase=0)
        problem.add_dynamics(state, expression)
        states.append(state.index)
    return problem, x, y, expressions, states


def test_casadi_numpy_and_verify_agree_on_every_new_function() -> None:
    problem, x, y, expressions, states = _problem()
    xs, ys = _points()
    sx, sy = casadi.SX.sym("x"), casadi.SX.sym("y")
    compiled = {}
    for name, expression in expressions.items():
        leaves = {id(x): sx, id(y): sy}
        compiled[name] = casadi.Function("f", [sx, sy], [to_casadi(expression, leaves.get, {})])
    solution = Solution(TerminationStatus.LOCALLY_SOLVED)
    rhs = phase_dynamics(problem, solution, 0)
    assert problem.controls(0) == [x.index, y.index]
    controls = np.vstack([xs, ys])
    verify_vector = rhs.mapped(np.zeros(xs.shape), np.zeros((len(states), len(xs))), controls)
    for row, (name, expression) in enumerate(expressions.items()):
        lookup = {0: lambda t: xs, 1: lambda t: ys}
        by_numpy = np.asarray(evaluate(expression, lookup.__getitem__, np.zeros(xs.shape)))
        by_casadi = np.array([float(compiled[name](a, b)) for a, b in zip(xs, ys)])
        by_point = np.array(
            [rhs(0.0, np.zeros(len(states)), np.array([a, b]))[row] for a, b in zip(xs, ys)]
        )
        np.testing.assert_allclose(by_numpy, by_casadi, rtol=1e-13, atol=1e-14, err_msg=name)
        np.testing.assert_allclose(verify_vector[row], by_casadi, rtol=1e-13, atol=1e-14)
        np.testing.assert_allclose(by_point, by_casadi, rtol=1e-13, atol=1e-14, err_msg=name)


def test_a_spline_table_is_held_at_its_edges_where_casadi_would_give_zero() -> None:
    spline = interpolant("spl", GRID_X, VALUES[:, 0], method="bspline")
    assert spline(10.0) == pytest.approx(VALUES[-1, 0], rel=1e-14)
    assert spline(-10.0) == pytest.approx(VALUES[0, 0], rel=1e-14)


def test_a_linear_table_extrapolates_its_last_cells_as_casadi_does() -> None:
    linear = interpolant("lin", GRID_X, VALUES[:, 0])
    slope = (VALUES[-1, 0] - VALUES[-2, 0]) / (GRID_X[-1] - GRID_X[-2])
    assert linear(3.5) == pytest.approx(VALUES[-1, 0] + slope, rel=1e-14)


def test_tables_and_functions_have_derivatives_ipopt_can_use() -> None:
    sx = casadi.SX.sym("x")
    from judo.interface.expressions import VariableRef

    x = VariableRef(0, "x", phase=0)
    spline = interpolant("spl", GRID_X, VALUES[:, 0], method="bspline")
    expression = spline(x) * atan2(x, 2.0) + fmax(x, 0.0) ** 2
    value = to_casadi(expression, {id(x): sx}.get, {})
    gradient = casadi.Function("g", [sx], [casadi.gradient(value, sx)])
    step = 1e-6
    f = casadi.Function("f", [sx], [value])
    for point in (-0.7, 0.4, 1.9):
        central = (float(f(point + step)) - float(f(point - step))) / (2 * step)
        assert float(gradient(point)) == pytest.approx(central, rel=1e-6)
    assert math.isfinite(float(casadi.Function("h", [sx], [casadi.hessian(value, sx)[0]])(0.4)))


def _tracking(function_of, tolerance=1e-8):  # noqa: ANN001, ANN202
    """min int (x - 1)^2 + u^2 with x' = g(x, u), x(0) = 0 on [0, 2], g from ``function_of``."""
    from judo import DynModel, derivative, final, initial, integral, interesso

    dop = DynModel(interesso.Optimizer(tolerance=tolerance))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 2)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-2, upper=2)
    dop.constraint(derivative(x) == function_of(x, u))
    dop.constraint(initial(x) == 0)
    dop.objective("min", integral((x - 1) ** 2 + u**2))
    dop.optimize()
    return dop


def test_a_2d_spline_table_of_a_cubic_solves_as_the_cubic_itself() -> None:
    # A not-a-knot cubic spline reproduces a cubic exactly: the table and the formula are one
    # model, solved through CasADi's interpolant and through arithmetic.
    def cubic(x, u):  # noqa: ANN001, ANN202
        return u - 0.1 * x**3 + 0.05 * x * u**2

    xs, us = np.linspace(-1.0, 3.0, 9), np.linspace(-2.0, 2.0, 7)
    table = interpolant("g", [xs, us], cubic(xs[:, None], us[None, :]), method="bspline")
    by_table = _tracking(lambda x, u: table(x, u))
    by_formula = _tracking(cubic)
    assert by_table.objective_value() == pytest.approx(by_formula.objective_value(), rel=1e-9)
    assert by_table.verify().max_relative_deviation < 1e-7


def test_switches_and_two_argument_functions_solve_and_resimulate() -> None:
    def dynamics(x, u):  # noqa: ANN001, ANN202
        # Continuous where it switches (a kink in x), as the language guide asks.
        return if_else(x >= 0.5, u - (x - 0.5), u) + 0.01 * atan2(x, 1.0) - 0.01 * fmin(x, 0.2)

    # The solution crosses the kinks at x = 0.2 and x = 0.5: each becomes a free mesh boundary
    # with the argument held at zero there (before, refinement to 1e-6 ended OTHER_LIMIT at
    # 8e-6, the kinks inside intervals).
    dop = _tracking(dynamics, tolerance=1e-6)
    assert dop.termination_status().name == "LOCALLY_SOLVED"
    assert dop.summary().accuracy.met
    crossings = sorted(s.time for s in dop.solution.switches if str(s.kind) == "crossing")
    assert len(crossings) == 2, dop.solution.switches
    assert dop.verify().max_relative_deviation < 1e-7


def test_the_derivatives_at_the_kinks_are_those_the_guide_documents() -> None:
    from judo.interface.expressions import VariableRef

    x, y = VariableRef(0, "x", phase=0), VariableRef(1, "y", phase=0)
    sx, sy = casadi.SX.sym("x"), casadi.SX.sym("y")
    leaves = {id(x): sx, id(y): sy}.get

    def jacobian(expression):  # noqa: ANN001, ANN202
        value = to_casadi(expression, leaves, {})
        row = casadi.jacobian(value, casadi.vertcat(sx, sy))
        return np.array(casadi.Function("j", [sx, sy], [row])(0.0, 0.0)).ravel()

    np.testing.assert_array_equal(jacobian(fmin(x, y)), [0.5, 0.5])  # a tie: the average
    np.testing.assert_array_equal(jacobian(fmax(x, y)), [0.5, 0.5])
    np.testing.assert_array_equal(jacobian(abs(x)), [0.0, 0.0])
    np.testing.assert_array_equal(jacobian(sign(x)), [0.0, 0.0])
    assert np.all(np.isnan(jacobian(hypot(x, y))))  # the origin: NaN


def test_a_phase_is_compiled_once_for_the_same_expressions_and_again_for_new_ones() -> None:
    problem = Problem()
    problem.add_phase("t")
    x = problem.add_variable("x", phase=0)
    problem.add_dynamics(x, -x)
    first = compile_phase(problem, 0, [])
    assert compile_phase(problem, 0, []).function is first.function
    other = Problem()
    other.add_phase("t")
    y = other.add_variable("x", phase=0)
    other.add_dynamics(y, 3 * y)  # the same layout, another equation: compiled anew
    again = compile_phase(other, 0, [])
    assert again.function is not first.function
    assert float(again.function(2.0, [], 0.0, [])[0]) == 6.0
    assert float(first.function(2.0, [], 0.0, [])[0]) == -2.0


def test_the_packed_map_gives_the_phase_function_values_and_derivatives_to_the_bit() -> None:
    problem = Problem()
    problem.add_phase("t")
    x = problem.add_variable("x", phase=0)
    v = problem.add_variable("v", phase=0)
    u = problem.add_variable("u", phase=0)
    p = problem.add_variable("p")
    problem.add_dynamics(x, v)
    problem.add_dynamics(v, p * u - 0.1 * v * v + x * x)
    functions = compile_phase(problem, 0, [])
    nodes = 7
    stacked = casadi.MX.sym("v", 5, nodes)  # x, v, u, t, p
    packed = functions.mapped(nodes)(stacked)
    X, U, T, P = stacked[:2, :], stacked[2:3, :], stacked[3:4, :], stacked[4:5, :]
    plain = casadi.vertcat(*functions.function.map(nodes, "serial")(X, U, T, P))
    both = casadi.Function("both", [stacked], [packed, plain])
    jacobians = casadi.Function(
        "jacobians", [stacked], [casadi.jacobian(packed, stacked), casadi.jacobian(plain, stacked)]
    )
    values = np.random.default_rng(2).normal(size=(5, nodes))
    ours, theirs = both(values)
    np.testing.assert_array_equal(ours.full(), theirs.full())
    ours, theirs = jacobians(values)
    assert ours.sparsity() == theirs.sparsity()
    np.testing.assert_array_equal(ours.full(), theirs.full())


def test_the_boundary_function_is_compiled_once_for_the_same_expressions() -> None:
    from judo.interface import Final
    from judo.interface.problem import Objective, ObjectiveSense

    problem = Problem()
    problem.add_phase("t")
    x = problem.add_variable("x", phase=0)
    problem.add_dynamics(x, -x)
    problem.objective = Objective(ObjectiveSense.MIN, Final(x, 0) ** 2)
    first = compile_boundary(problem, [])
    assert compile_boundary(problem, []).function is first.function
    problem.objective = Objective(ObjectiveSense.MIN, Final(x, 0) ** 3)  # another objective
    again = compile_boundary(problem, [])
    assert again.function is not first.function
    arguments = [2.0, 2.0, [], [], 0.0, 1.0, [], []]  # x0, xf, u0, uf, t0, tf, p, I
    assert float(again.function(*arguments)[0]) == 8.0
    assert float(first.function(*arguments)[0]) == 4.0
