"""Solving a model: the warnings before a solve, the solve by the model's optimizer, and the
solution it keeps with the version of the model it was solved at (a base of
:class:`~judo.model.dynmodel.DynModel`).
"""

from __future__ import annotations

import warnings

from judo.interface._misuse import stacklevel
from judo.interface.errors import (
    JudoWarning,
    OptimizeNotCalled,
)
from judo.interface.optimizer import AbstractOptimizer
from judo.interface.printing import roles
from judo.interface.problem import (
    ObjectiveSense,
    Problem,
    conditioned_controls,
)
from judo.interface.solution import Solution
from judo.interface.status import TerminationStatus
from judo.model._undefined_at_guess import undefined_at_guess

# The statuses after which the model looks for a function undefined at the user's guess.
_NUMERICAL = (TerminationStatus.NUMERICAL_ERROR, TerminationStatus.OTHER_ERROR)


class ModelSolving:
    """``optimize`` and the last solve's ``solution`` (a base of ``DynModel``).

    >>> from judo import DynModel
    >>> from judo.interface.testing import MockOptimizer
    >>> from judo.model._solving import ModelSolving
    >>> isinstance(DynModel(MockOptimizer), ModelSolving)
    True
    """

    optimizer: AbstractOptimizer
    _problem: Problem
    _solution: Solution | None
    _version: int
    _solved_version: int

    def optimize(self) -> None:
        """Solve the model with its optimizer; read its results with the readers.

        A variable with an ``initial(...)`` or ``final(...)`` condition but no dynamic
        equation is a control, often a state whose ``derivative(v) == ...`` was forgotten:
        a :class:`~judo.JudoWarning` names it.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> model.optimize(); model.termination_status().name
        'LOCALLY_SOLVED'
        """
        for index, condition in conditioned_controls(self._problem).items():
            name = self._problem.variables[index].name
            warnings.warn(
                f"variable {name!r} has no dynamic equation, so it is a control (free at every "
                f"time), yet {condition} gives it an initial or final condition; if {name} is "
                f"meant to be a state, add model.constraint(derivative({name}) == ...)",
                JudoWarning,
                stacklevel=stacklevel(),
            )
        feasibility = self._problem.objective.sense is ObjectiveSense.FEASIBILITY
        if feasibility:
            warnings.warn(
                "the model has no objective, so it is solved as a feasibility problem: any "
                "point that meets the constraints is a solution (as in JuMP); set one with "
                "model.objective('min', ...) if you meant to optimise",
                JudoWarning,
                stacklevel=stacklevel(),
            )
        self._solution = self.optimizer.optimize(self._problem)
        self._solution.summary.roles = roles(self._problem)
        self._solution.summary.feasibility = feasibility
        if self._solution.termination_status in _NUMERICAL:
            self._explain_numerical_error()
        self._solved_version = self._version

    def _explain_numerical_error(self) -> None:
        """Name the function that is undefined at the user's guess, if one is (a note of
        the summary, and a warning)."""
        found = undefined_at_guess(self._problem)
        if found is not None:
            self._solution.summary.notes.append(found)  # type: ignore[union-attr]
            status = self._solution.termination_status.name  # type: ignore[union-attr]
            warnings.warn(f"the solve ended {status}: {found}", JudoWarning, stacklevel=3)

    @property
    def solution(self) -> Solution:
        """The solution of the last solve; raises if there is none or the model changed since.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer); model.optimize()
        >>> model.solution.termination_status.name
        'LOCALLY_SOLVED'
        """
        if self._solution is None:
            raise OptimizeNotCalled(
                "no results yet: call model.optimize() (or optimize(model)) before reading them"
            )
        if self._solved_version != self._version:
            raise OptimizeNotCalled(
                "the model changed since the last optimize(), so its results are out of date; "
                "call model.optimize() again (trajectories read before the change stay valid)"
            )
        return self._solution
