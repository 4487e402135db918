"""Trajectories, solve summaries and solutions."""

import math

import numpy as np
import pytest

from judo.interface.solution import Solution, SolveSummary
from judo.interface.status import ResultStatus, TerminationStatus
from judo.interface.trajectory import Trajectory


class Square(Trajectory):
    """t**2 on [1, 3], counting the times it is asked for."""

    t_initial, t_final = 1.0, 3.0

    def __init__(self) -> None:
        self.calls: list[np.ndarray] = []

    def evaluate(self, t: np.ndarray) -> np.ndarray:
        self.calls.append(t.copy())
        return t**2


def test_a_float_gives_a_float():
    value = Square()(2.0)
    assert type(value) is float and value == 4.0


def test_an_array_gives_an_array_of_the_same_shape():
    times = np.array([[1.0, 1.5, 2.0], [2.5, 3.0, 1.25]])
    values = Square()(times)
    assert isinstance(values, np.ndarray) and values.shape == (2, 3)
    np.testing.assert_array_equal(values, times**2)
    assert Square()([1.0, 2.0]).tolist() == [1.0, 4.0]


def test_outside_the_span_is_nan_and_not_evaluated():
    trajectory = Square()
    values = trajectory(np.array([0.0, 2.0, 4.0]))
    assert math.isnan(values[0]) and values[1] == 4.0 and math.isnan(values[2])
    np.testing.assert_array_equal(trajectory.calls[0], [2.0])
    assert math.isnan(trajectory(3.5))
    assert len(trajectory.calls) == 1  # nothing inside, nothing evaluated


def test_end_points_within_rounding_are_inside_and_clipped():
    trajectory = Square()
    assert trajectory(3.0 + 1e-13) == 9.0
    assert trajectory(1.0 - 1e-13) == 1.0
    assert trajectory.calls[0].tolist() == [3.0]
    assert math.isnan(trajectory(3.0 + 1e-9))


def test_summary_prints_only_what_it_knows():
    text = str(SolveSummary(solver="mock"))
    assert text.splitlines() == [
        "judo solve summary",
        "  solver  mock",
        "  status  OPTIMIZE_NOT_CALLED",
    ]


def test_summary_prints_an_aligned_table():
    summary = SolveSummary(
        solver="ipopt",
        phase_times={"t": (0.0, 2.5)},
        mesh={"t": "10 intervals"},
        variables=120,
        constraints=80,
        iterations=12,
        build_time=0.5,
        solve_time=0.25,
        solver_message="Optimal Solution Found.",
        notes=["refined twice"],
    )
    Solution(TerminationStatus.LOCALLY_SOLVED, ResultStatus.FEASIBLE_POINT, 1.25, summary=summary)
    assert summary.rows() == [
        ("solver", "ipopt"),
        ("status", "LOCALLY_SOLVED"),
        ("solver says", "Optimal Solution Found."),
        ("result", "FEASIBLE_POINT"),
        ("objective", "1.25"),
        ("phase t", "[0, 2.5]"),
        ("mesh t", "10 intervals"),
        ("NLP size", "120 variables, 80 constraints"),
        ("iterations", "12"),
        ("time", "build 0.500 s, solve 0.250 s"),
        ("note", "refined twice"),
    ]
    lines = str(summary).splitlines()
    assert lines[0] == "judo solve summary"
    assert lines[1] == "  solver       ipopt"
    assert lines[3] == "  solver says  Optimal Solution Found."
    # Every value starts in the same column, after the longest label and two spaces.
    column = 2 + len("solver says") + 2
    assert all(line[column - 2 : column] == "  " and line[column] != " " for line in lines[1:])


def test_solver_message_is_hidden_before_a_solve():
    summary = SolveSummary(solver="x", solver_message="stale")
    assert ("solver says", "stale") not in summary.rows()


def test_solution_defaults():
    solution = Solution(TerminationStatus.INFEASIBLE)
    assert solution.primal_status is ResultStatus.NO_SOLUTION
    assert math.isnan(solution.objective_value)
    assert solution.trajectories == {} and solution.static_values == {}
    assert solution.phase_initial == [] and solution.phase_final == []
    assert solution.summary.status is TerminationStatus.INFEASIBLE  # read from the solution


def test_trajectory_is_abstract():
    with pytest.raises(TypeError):
        Trajectory()  # type: ignore[abstract]
