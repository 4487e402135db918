"""A mock optimizer: returns the problem's own guesses as its solution, without numerics.

It lets the modelling layer be tested without CasADi: what a model hands to a solver is
recorded in ``last_problem``, and what comes back is predictable (the warm starts).

>>> from judo.interface.testing import MockOptimizer
>>> from judo.interface.problem import Problem
>>> from judo.interface.sets import EqualTo
>>> problem = Problem()
>>> _ = problem.add_phase("t", EqualTo(0.0), EqualTo(2.0))
>>> _ = problem.add_variable("x", phase=0, start=lambda t: 3 * t)
>>> solution = MockOptimizer().optimize(problem)
>>> solution.trajectories[0](1.0), solution.phase_final
(3.0, [2.0])
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from judo.interface.optimizer import AbstractOptimizer
from judo.interface.problem import PhaseData, Problem
from judo.interface.solution import Solution, SolveSummary
from judo.interface.status import ResultStatus, TerminationStatus
from judo.interface.trajectory import Trajectory

__all__ = ["MockOptimizer", "FunctionTrajectory"]


class FunctionTrajectory(Trajectory):
    """A trajectory given by a function of time on a span.

    >>> from judo.interface.testing import FunctionTrajectory
    >>> FunctionTrajectory(lambda t: t + 1, 0.0, 1.0)(0.5)
    1.5
    """

    def __init__(
        self, function: Callable[[np.ndarray], object], t_initial: float, t_final: float
    ) -> None:
        self.function = function
        self.t_initial = t_initial
        self.t_final = t_final

    def evaluate(self, t: np.ndarray) -> np.ndarray:
        try:
            values = np.asarray(self.function(t), dtype=float)
            if values.shape != t.shape:
                values = np.broadcast_to(values, t.shape)
        except (TypeError, ValueError):
            values = np.array([float(self.function(float(time))) for time in t])  # type: ignore[arg-type]
        return np.array(values, dtype=float)


class MockOptimizer(AbstractOptimizer):
    """An optimizer that solves nothing: it returns the guesses with the status it is given.

    Args:
        status: the termination status to report.

    >>> from judo import TerminationStatus
    >>> from judo.interface.testing import MockOptimizer
    >>> MockOptimizer(TerminationStatus.LOCALLY_INFEASIBLE).status.name
    'LOCALLY_INFEASIBLE'
    """

    name = "mock"

    def __init__(self, status: TerminationStatus = TerminationStatus.LOCALLY_SOLVED) -> None:
        self.status = status
        self.last_problem: Problem | None = None
        self.calls = 0

    def optimize(self, problem: Problem) -> Solution:
        self.last_problem = problem
        self.calls += 1
        spans = [_span(phase) for phase in problem.phases]
        trajectories: dict[int, Trajectory] = {}
        statics: dict[int, float] = {}
        for variable in problem.variables:
            start = variable.start
            if variable.phase is None:
                statics[variable.index] = float(start) if start is not None else 0.0  # type: ignore[arg-type]
                continue
            guess = start if callable(start) else _constant(0.0 if start is None else start)
            t0, tf = spans[variable.phase]
            trajectories[variable.index] = FunctionTrajectory(guess, t0, tf)
        success = self.status.is_success
        return Solution(
            termination_status=self.status,
            primal_status=ResultStatus.FEASIBLE_POINT if success else ResultStatus.INFEASIBLE_POINT,
            objective_value=math.nan,
            phase_initial=[span[0] for span in spans],
            phase_final=[span[1] for span in spans],
            trajectories=trajectories,
            static_values=statics,
            summary=SolveSummary(solver=self.name),
        )


def _constant(value: float) -> Callable[[np.ndarray], np.ndarray]:
    return lambda t: np.full(np.shape(t), float(value))


def _span(phase: PhaseData) -> tuple[float, float]:
    def pick(start: float | None, bounds: tuple[float, float], default: float) -> float:
        if start is not None:
            return start
        lower, upper = bounds
        if lower == upper or math.isfinite(upper):
            return upper
        return lower if math.isfinite(lower) else default

    t0 = pick(phase.initial_start, phase.initial_time.bounds(), 0.0)
    tf = pick(phase.final_start, phase.final_time.bounds(), t0 + 1.0)
    return t0, tf
