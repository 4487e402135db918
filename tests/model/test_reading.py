"""Reading results: before and after optimize(), stale results, trajectories and values."""

import math

import numpy as np
import pytest

from judo import DynModel, derivative, final, initial, integral, sin
from judo.interface.errors import ModelError, OptimizeNotCalled, UnsupportedError, VariableNotOwned
from judo.interface.status import ResultStatus, TerminationStatus
from judo.interface.testing import MockOptimizer
from judo.interface.trajectory import Trajectory
from judo.model.results import ExpressionTrajectory


def build(optimizer=MockOptimizer):  # noqa: ANN001, ANN201
    """A phase on [0, 2] with x = 1 + t (warm start), u = 3 (a number), and p = 4."""
    model = DynModel(optimizer)
    t = model.phase("t")
    model.constraint(initial(t) == 0)
    model.constraint(final(t) == 2)
    x = model.variable("x", defined_on=t, start=lambda time: 1.0 + time)
    u = model.variable("u", defined_on=t, start=3.0)
    p = model.variable("p", start=4.0)
    model.constraint(derivative(x) == u)
    return model, t, x, u, p


READERS = {
    "solution": lambda m, t, x, p: m.solution,
    "objective_value": lambda m, t, x, p: m.objective_value(),
    "dyn_value": lambda m, t, x, p: m.dyn_value(x),
    "dyn_value of an expression": lambda m, t, x, p: m.dyn_value(2 * x),
    "value": lambda m, t, x, p: m.value(p),
    "value of final": lambda m, t, x, p: m.value(final(x)),
    "phase_final": lambda m, t, x, p: m.phase_final(t),
    "phase_initial": lambda m, t, x, p: m.phase_initial(t),
}


@pytest.mark.parametrize("reader", READERS)
def test_reading_before_optimize_raises(reader):
    model, t, x, _, p = build()
    with pytest.raises(OptimizeNotCalled, match=r"no results yet: call model.optimize\(\)"):
        READERS[reader](model, t, x, p)


def test_statuses_before_optimize():
    model, *_ = build()
    assert model.termination_status() is TerminationStatus.OPTIMIZE_NOT_CALLED
    assert model.primal_status() is ResultStatus.NO_SOLUTION
    summary = model.summary()
    assert (summary.solver, summary.status) == ("mock", TerminationStatus.OPTIMIZE_NOT_CALLED)


CHANGES = {
    "a variable": lambda m, t, x, p: m.variable("w", defined_on=t),
    "a constraint": lambda m, t, x, p: m.constraint(x <= 10),
    "an objective": lambda m, t, x, p: m.objective("min", final(x)),
    "a warm start": lambda m, t, x, p: m.warmstart(p, 5.0),
    "an expression": lambda m, t, x, p: m.expression("r", x + 1),
    "a phase": lambda m, t, x, p: m.phase("s"),
}


@pytest.mark.parametrize("change", CHANGES)
@pytest.mark.parametrize("reader", ["solution", "dyn_value", "value", "phase_final"])
def test_reading_after_the_model_changed_raises(change, reader):
    model, t, x, _, p = build()
    model.optimize()
    CHANGES[change](model, t, x, p)
    with pytest.raises(OptimizeNotCalled, match="the model changed since the last optimize()"):
        READERS[reader](model, t, x, p)


def test_optimizing_again_makes_results_current_and_earlier_trajectories_stay_valid():
    model, t, x, _, p = build()
    model.optimize()
    before = model.dyn_value(x)
    model.warmstart(x, lambda time: 10.0 * time)
    assert before(1.0) == 2.0
    model.optimize()
    assert model.dyn_value(x)(1.0) == 10.0 and model.optimizer.calls == 2


def test_a_failed_statement_does_not_make_results_stale():
    model, t, x, _, p = build()
    model.optimize()
    with pytest.raises(ModelError):
        model.constraint(x + final(x) <= 1)
    assert model.value(p) == 4.0


def test_after_optimize_the_mock_s_statuses_are_reported():
    model, *_ = build()
    model.optimize()
    assert model.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert model.primal_status() is ResultStatus.FEASIBLE_POINT
    assert model.summary().status is TerminationStatus.LOCALLY_SOLVED
    assert math.isnan(model.objective_value())
    assert model.optimizer.last_problem is model.problem


def test_an_infeasible_status_is_reported_and_the_point_is_still_readable():
    model, t, x, _, _ = build(MockOptimizer(TerminationStatus.LOCALLY_INFEASIBLE))
    model.optimize()
    assert model.termination_status() is TerminationStatus.LOCALLY_INFEASIBLE
    assert model.primal_status() is ResultStatus.INFEASIBLE_POINT
    assert "infeasible point" in model.termination_status().message
    assert model.dyn_value(x)(0.5) == 1.5


def test_dyn_value_of_a_variable_is_its_warm_start():
    model, t, x, u, _ = build()
    model.optimize()
    trajectory = model.dyn_value(x)
    assert isinstance(trajectory, Trajectory)
    assert (trajectory.t_initial, trajectory.t_final) == (0.0, 2.0)
    value = trajectory(0.5)
    assert type(value) is float and value == 1.5
    times = np.array([[0.0, 0.5], [1.0, 2.0]])
    values = trajectory(times)
    assert isinstance(values, np.ndarray) and values.shape == (2, 2)
    np.testing.assert_array_equal(values, 1.0 + times)
    np.testing.assert_array_equal(model.dyn_value(u)(np.array([0.0, 2.0])), [3.0, 3.0])


def test_dyn_value_is_nan_outside_the_time_span():
    model, t, x, _, _ = build()
    model.optimize()
    assert math.isnan(model.dyn_value(x)(2.5))
    values = model.dyn_value(x**2)(np.array([-1.0, 1.0, 3.0]))
    assert math.isnan(values[0]) and values[1] == 4.0 and math.isnan(values[2])


def test_dyn_value_of_an_expression_evaluates_it():
    model, t, x, u, p = build()
    r = model.expression("r", x * p)
    model.optimize()
    trajectory = model.dyn_value(sin(x) + u * p - t + r)
    assert isinstance(trajectory, ExpressionTrajectory)
    times = np.linspace(0.0, 2.0, 7)
    np.testing.assert_allclose(trajectory(times), np.sin(1 + times) + 12 - times + 4 * (1 + times))
    assert trajectory(1.0) == pytest.approx(math.sin(2.0) + 12 - 1 + 8)
    np.testing.assert_array_equal(model.dyn_value(t)(times), times)
    constant_in_time = model.dyn_value(0 * t + p)(times)  # broadcast to the shape of the times
    np.testing.assert_array_equal(constant_in_time, np.full(7, 4.0))


def test_dyn_value_of_a_number_points_to_value():
    model, t, x, _, p = build()
    model.optimize()
    words = r"is a number, not a trajectory; read it with model\.value"
    for number in (p, final(x), 3 * p + 1):
        with pytest.raises(ModelError, match=words):
            model.dyn_value(number)


def test_values_of_boundary_expressions_and_static_variables():
    model, t, x, u, p = build()
    model.optimize()
    assert model.value(p) == 4.0 and type(model.value(p)) is float
    assert model.value(final(x)) == 3.0
    assert model.value(initial(x)) == 1.0
    assert model.value(final(x) - initial(x) + 2 * p) == 10.0
    assert model.value(final(t) - initial(t)) == 2.0
    assert model.value(final(x * u + t)) == 11.0
    assert model.value(2.5) == 2.5


def test_value_of_a_path_expression_points_to_dyn_value():
    model, t, x, _, _ = build()
    model.optimize()
    words = r"value\(`x`\): the expression is a function of time; read it with model\.dyn_value"
    with pytest.raises(ModelError, match=words):
        model.value(x)


def test_value_of_an_integral_is_not_supported_yet():
    model, t, x, _, _ = build()
    model.optimize()
    with pytest.raises(UnsupportedError, match=r"`integral\(x\)` cannot be evaluated"):
        model.value(integral(x))


def test_phase_times():
    model, t, *_ = build()
    s = model.phase("s")
    model.constraint(initial(s) >= 2)
    model.warmstart(final(s), 7.5)
    model.optimize()
    assert (model.phase_initial(t), model.phase_final(t)) == (0.0, 2.0)
    assert (model.phase_initial(s), model.phase_final(s)) == (2.0, 7.5)


def test_results_of_objects_of_another_model():
    model, t, x, _, _ = build()
    other, t2, x2, _, _ = build()
    model.optimize()
    with pytest.raises(VariableNotOwned, match="dyn_value uses `x`, which belongs to another"):
        model.dyn_value(x2)
    with pytest.raises(VariableNotOwned, match="value uses `x`"):
        model.value(final(x2))
    with pytest.raises(ModelError, match=r"phase_final\(.*expected a phase of this model"):
        model.phase_final(t2)
