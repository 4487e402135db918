"""The mock optimizer: it returns the problem's guesses, on spans chosen from the time sets."""

import math

import numpy as np
import pytest

from judo.interface.optimizer import AbstractOptimizer
from judo.interface.problem import Problem
from judo.interface.sets import EqualTo, GreaterThan, Interval, LessThan
from judo.interface.status import ResultStatus, TerminationStatus
from judo.interface.testing import FunctionTrajectory, MockOptimizer
from judo.interface.trajectory import Trajectory


def one_phase(initial_time=None, final_time=None) -> Problem:  # noqa: ANN001
    problem = Problem()
    problem.add_phase("t", initial_time, final_time)
    return problem


def test_it_is_an_optimizer_that_records_what_it_was_given():
    optimizer = MockOptimizer()
    assert isinstance(optimizer, AbstractOptimizer)
    assert optimizer.name == "mock" and optimizer.status is TerminationStatus.LOCALLY_SOLVED
    assert optimizer.last_problem is None and optimizer.calls == 0
    problem = one_phase()
    optimizer.optimize(problem)
    optimizer.optimize(problem)
    assert optimizer.last_problem is problem and optimizer.calls == 2


def test_it_returns_the_guesses_as_the_solution():
    problem = one_phase(EqualTo(0.0), EqualTo(2.0))
    problem.add_variable("x", phase=0, start=lambda t: 3 * t)
    problem.add_variable("u", phase=0, start=1.5)
    problem.add_variable("v", phase=0)
    problem.add_variable("p", start=4.0)
    problem.add_variable("q")
    solution = MockOptimizer().optimize(problem)
    assert solution.termination_status is TerminationStatus.LOCALLY_SOLVED
    assert solution.primal_status is ResultStatus.FEASIBLE_POINT
    assert math.isnan(solution.objective_value)
    assert sorted(solution.trajectories) == [0, 1, 2]
    assert solution.static_values == {3: 4.0, 4: 0.0}
    times = np.array([0.0, 1.0, 2.0])
    np.testing.assert_array_equal(solution.trajectories[0](times), [0.0, 3.0, 6.0])
    np.testing.assert_array_equal(solution.trajectories[1](times), [1.5, 1.5, 1.5])
    np.testing.assert_array_equal(solution.trajectories[2](times), [0.0, 0.0, 0.0])
    assert solution.summary.solver == "mock"
    assert solution.summary.status is TerminationStatus.LOCALLY_SOLVED


@pytest.mark.parametrize(
    ("initial_time", "final_time", "span"),
    [
        (None, None, (0.0, 1.0)),
        (EqualTo(0.0), EqualTo(2500.0), (0.0, 2500.0)),
        (EqualTo(1.0), LessThan(2500.0), (1.0, 2500.0)),
        (GreaterThan(100.0), None, (100.0, 101.0)),
        (EqualTo(0.0), Interval(100.0, 2500.0), (0.0, 2500.0)),
        (EqualTo(5.0), GreaterThan(10.0), (5.0, 10.0)),
    ],
)
def test_spans_come_from_the_time_sets(initial_time, final_time, span):
    solution = MockOptimizer().optimize(one_phase(initial_time, final_time))
    assert (solution.phase_initial[0], solution.phase_final[0]) == span


def test_time_guesses_win_over_the_sets():
    problem = one_phase(GreaterThan(0.0), LessThan(2500.0))
    problem.phases[0].initial_start = 1.0
    problem.phases[0].final_start = 2000.0
    solution = MockOptimizer().optimize(problem)
    assert (solution.phase_initial, solution.phase_final) == ([1.0], [2000.0])


def test_trajectories_are_nan_outside_their_phase():
    problem = one_phase(EqualTo(0.0), EqualTo(1.0))
    problem.add_variable("x", phase=0, start=lambda t: t + 1)
    trajectory = MockOptimizer().optimize(problem).trajectories[0]
    assert isinstance(trajectory, Trajectory)
    assert (trajectory.t_initial, trajectory.t_final) == (0.0, 1.0)
    assert math.isnan(trajectory(1.5)) and math.isnan(trajectory(-0.5))


def test_the_status_it_is_given_is_reported():
    optimizer = MockOptimizer(TerminationStatus.LOCALLY_INFEASIBLE)
    solution = optimizer.optimize(one_phase())
    assert solution.termination_status is TerminationStatus.LOCALLY_INFEASIBLE
    assert solution.primal_status is ResultStatus.INFEASIBLE_POINT
    assert solution.summary.status is TerminationStatus.LOCALLY_INFEASIBLE


def test_it_leaves_the_problem_unchanged():
    problem = one_phase(EqualTo(0.0), LessThan(3.0))
    problem.add_variable("x", phase=0)
    MockOptimizer().optimize(problem)
    assert problem.phases[0].final_time == LessThan(3.0)
    assert problem.phases[0].final_start is None and problem.variables[0].start is None


def test_function_trajectory_vectorised_scalar_and_constant_functions():
    times = np.array([0.0, 0.5, 1.0])
    vectorised = FunctionTrajectory(np.sin, 0.0, 1.0)
    np.testing.assert_allclose(vectorised(times), np.sin(times))
    # math.sin and an `if` fail on arrays: the trajectory then calls them time by time.
    scalar = FunctionTrajectory(math.sin, 0.0, 1.0)
    np.testing.assert_allclose(scalar(times), np.sin(times))
    branch = FunctionTrajectory(lambda t: 1.0 if t > 0.5 else -1.0, 0.0, 1.0)
    np.testing.assert_array_equal(branch(times), [-1.0, -1.0, 1.0])
    constant = FunctionTrajectory(lambda t: 7.0, 0.0, 1.0)
    np.testing.assert_array_equal(constant(times), [7.0, 7.0, 7.0])
    assert type(constant(0.25)) is float and constant(0.25) == 7.0
