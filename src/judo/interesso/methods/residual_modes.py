"""The modes of the integrated residual method, each a class with its own solves on a mesh.

``IntegratedResiduals(mode)`` makes the mode's class (see
:mod:`judo.interesso.methods.integrated_residuals`).

>>> from judo.interesso.methods import Alternating, IntegratedResiduals
>>> type(IntegratedResiduals("alternating")) is Alternating
True
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar, cast

import casadi
import numpy as np

from judo.interesso.methods.integrated_residuals import (
    FromCollocation,
    IntegratedResiduals,
    ResidualData,
)
from judo.interesso.methods.scheme import Scheme
from judo.interesso.transcription.starts import warm_started
from judo.interface.errors import InvalidOption
from judo.interface.problem import ObjectiveSense
from judo.interface.status import TerminationStatus

if TYPE_CHECKING:
    from judo.interesso.assessment.tolerance import Tolerance
    from judo.interesso.methods.discretisation import Discretisation
    from judo.interesso.methods.scheme import SolveOnMesh
    from judo.interesso.solving.meshsolve import MeshSolve
    from judo.interface.problem import Problem

__all__ = ["Alternate", "Alternating", "Bounded", "Feasibility", "Penalty"]


@dataclass(frozen=True, repr=False)
class Feasibility(IntegratedResiduals):
    """The least sum of E_ki subject to the other constraints; the objective is ignored (the
    one reported is that of the feasible trajectory found).

    >>> from judo.interesso.methods import Feasibility
    >>> Feasibility().prices_objective
    False
    """

    mode: str = "feasibility"
    MODE: ClassVar[str] = "feasibility"

    @property
    def prices_objective(self) -> bool:
        """A feasibility solve minimises the residual alone: its multipliers price no
        objective of the user's."""
        return False

    def objective(self, user: casadi.MX, terms: casadi.MX) -> casadi.MX:
        return terms


@dataclass(frozen=True, repr=False)
class Penalty(IntegratedResiduals):
    """The least objective + weight * sum of E_ki.

    >>> from judo.interesso.methods import Penalty
    >>> Penalty(weight=1e4).weight
    10000.0
    """

    mode: str = "penalty"
    MODE: ClassVar[str] = "penalty"

    def objective(self, user: casadi.MX, terms: casadi.MX) -> casadi.MX:
        return user + self.weight * self.residual_scale * terms


@dataclass(frozen=True, repr=False)
class Bounded(IntegratedResiduals):
    """The least objective subject to E_ki <= tolerance^2 for every interval and state
    (infeasible on a mesh too coarse for the tolerance); it needs a tolerance.

    >>> from judo.interesso.methods import Bounded
    >>> from judo.interesso import Optimizer
    >>> Optimizer(method=Bounded(), tolerance=None)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    judo.interface.errors.InvalidOption: Optimizer(method=IntegratedResiduals('bounded')) ...
    """

    mode: str = "bounded"
    MODE: ClassVar[str] = "bounded"

    def check(self, tolerance: Tolerance) -> None:
        if not tolerance.refines:
            raise InvalidOption(
                "Optimizer(method=IntegratedResiduals('bounded')) bounds the residual by the "
                "tolerance: give tolerance=..., or use mode 'alternating' on a fixed mesh"
            )

    def bounds(self, first: MeshSolve, tolerance: Tolerance) -> list[np.ndarray] | None:
        """tolerance^2 for every state and interval of every phase."""
        return [
            np.full((len(phase.states), phase.grid.mesh.intervals), tolerance.residual_bound)
            for phase in first.transcription.phases
        ]


@dataclass(frozen=True, repr=False)
class Alternating(IntegratedResiduals):
    """On every mesh: a collocation solve; then the least sum of E_ki with the objective at
    most collocation's (plus the tolerance, relatively); then the least objective with each
    E_ki at most the larger of tolerance^2 and twice what that reached (after Nie and
    Kerrigan, and ICLOCS2).

    >>> from judo.interesso.methods import Alternating
    >>> Alternating().describe()
    'integrated residuals (alternating)'
    """

    mode: str = "alternating"
    MODE: ClassVar[str] = "alternating"

    @property
    def scheme(self) -> Scheme:
        """Collocation, the residual step, then the objective step (:class:`Alternate`)."""
        return Alternate()


@dataclass(frozen=True, repr=False)
class Alternate(FromCollocation):
    """The alternating method's solves on a mesh: collocation, then the least sum of E_ki with
    the objective at most collocation's, then the least objective with the residuals bounded
    by twice what that reached; a step that fails leaves the results of the one before it,
    with a note.

    >>> from judo.interesso.methods import Alternating
    >>> Alternating().scheme
    Alternate()
    """

    def after_collocation(
        self, problem: Problem, method: Discretisation, first: MeshSolve, solve: SolveOnMesh
    ) -> MeshSolve:
        """The residual step, then the objective step, each from the one before; a step that
        fails leaves the results of the one before it, with a note."""
        residual = cast(IntegratedResiduals, method)
        if not first.status.is_success:
            return first
        sign = -1.0 if problem.objective.sense is ObjectiveSense.MAX else 1.0
        reached = sign * first.solution.objective_value
        # The residual step's sum of E_ki is divided by collocation's, to be of order one.
        feasibility = Feasibility(
            residual_points=residual.residual_points, residual_scale=_mean_residual(first)
        )
        second = solve(
            warm_started(problem, first.solution),
            feasibility,
            data=ResidualData(objective_bound=reached + solve.tolerance.objective_slack(reached)),
            warm=True,
        )
        if second.status is TerminationStatus.INTERRUPTED:
            return second
        if not second.status.is_success:
            first.solution.summary.notes.append(
                f"the residual step of the alternating method ended {second.status} on this "
                "mesh; these are the results of its collocation step"
            )
            return first
        bounds = _relaxed_bounds(feasibility, second, solve.tolerance)
        bounded = Bounded(
            residual_points=residual.residual_points,
            weight=residual.weight,
            residual_scale=residual.residual_scale,
        )
        third = solve(
            warm_started(problem, second.solution), bounded, data=ResidualData(bounds), warm=True
        )
        if third.status.is_success or third.status is TerminationStatus.INTERRUPTED:
            return third
        second.solution.summary.notes.append(
            f"the objective step of the alternating method ended {third.status} on this mesh; "
            "these are the results of its residual step"
        )
        return second


def _mean_residual(solved: MeshSolve) -> float:
    """The mean E_ki (in the transcription's scales) of an assessed solve, at least 1e-30."""
    values = [
        ((accuracy.errors.T * (accuracy.scale / phase_map.x_scale)[:, None]) ** 2).ravel()
        for accuracy, phase_map in zip(solved.accuracy, solved.transcription.phases)
        if accuracy.scale is not None
    ]
    return max(float(np.mean(np.concatenate(values))), 1e-30) if values else 1.0


def _relaxed_bounds(
    method: IntegratedResiduals, solved: MeshSolve, tolerance: Tolerance
) -> list[np.ndarray]:
    """Bounds of the alternating method's objective step: twice the E_ki that the residual
    step reached (by its own quadrature, read from its residual variables), at least
    tolerance^2."""
    bounds = []
    for phase_map in solved.transcription.phases:
        count = len(phase_map.states)
        if not count:
            bounds.append(np.zeros((0, phase_map.grid.mesh.intervals)))
            continue
        reached = method.reached(phase_map.grid, count, solved.z[phase_map.method_variables])
        bounds.append(np.maximum(2.0 * reached, tolerance.residual_floor))
    return bounds
