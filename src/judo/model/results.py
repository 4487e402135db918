"""Reading a solution in the user's terms: expressions as trajectories and as numbers.

>>> from judo import DynModel, initial, final
>>> from judo.interface.testing import MockOptimizer
>>> model = DynModel(MockOptimizer)
>>> t = model.phase("t")
>>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 2)
>>> x = model.variable("x", defined_on=t, start=lambda time: time)
>>> model.optimize()
>>> model.dyn_value(x**2 + 1)(2.0), model.value(final(x))
(5.0, 2.0)
"""

from __future__ import annotations

import numpy as np

from judo.interface.evaluate import evaluate
from judo.interface.expressions import Expression
from judo.interface.solution import Solution
from judo.interface.trajectory import Trajectory

__all__ = ["ExpressionTrajectory", "value_of"]


class ExpressionTrajectory(Trajectory):
    """The trajectory of a dynamic expression, evaluated from the solved variables.

    >>> from judo.model.results import ExpressionTrajectory
    >>> from judo import DynModel, final, initial
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
    >>> x = model.variable("x", defined_on=t, start=lambda time: time); model.optimize()
    >>> ExpressionTrajectory(x * t, model.solution, phase=0)(0.5)
    0.25
    """

    def __init__(self, expression: Expression, solution: Solution, phase: int) -> None:
        self.expression = expression
        self.solution = solution
        self.t_initial = solution.phase_initial[phase]
        self.t_final = solution.phase_final[phase]

    def evaluate(self, t: np.ndarray) -> np.ndarray:
        result = evaluate(self.expression, _lookup(self.solution), t, _span(self.solution))
        return np.broadcast_to(np.asarray(result, dtype=float), t.shape).copy()


def value_of(expression: Expression, solution: Solution) -> float:
    """The value of a boundary expression (or of static variables) at a solution.

    >>> from judo.interface.solution import Solution
    >>> from judo.model.results import value_of
    >>> from judo import DynModel, TerminationStatus
    >>> from judo.interface.testing import MockOptimizer
    >>> p = DynModel(MockOptimizer).variable("p")
    >>> value_of(2 * p + 1, Solution(TerminationStatus.LOCALLY_SOLVED, static_values={0: 3.0}))
    7.0
    """
    return float(evaluate(expression, _lookup(solution), None, _span(solution)))


def _lookup(solution: Solution):  # noqa: ANN202
    def variable(index: int) -> object:
        if index in solution.trajectories:
            return solution.trajectories[index]
        return solution.static_values[index]

    return variable


def _span(solution: Solution):  # noqa: ANN202
    return lambda phase: (solution.phase_initial[phase], solution.phase_final[phase])
