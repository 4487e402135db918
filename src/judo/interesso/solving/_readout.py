"""What a solve on a mesh reads from its NLP's point once the NLP is solved: the solution
(trajectories, costates, duals, sensitivities), its assessed accuracy and its summary
(:func:`read_out`); :class:`~judo.interesso.solving.meshsolve.Pending` defers it until asked.

>>> from judo import TerminationStatus
>>> from judo.interesso.solving._readout import usable
>>> usable(TerminationStatus.LOCALLY_SOLVED)
True
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from judo.interesso.assessment.accuracy import PhaseAccuracy, assess_phase, summarise
from judo.interesso.assessment.diagnose import non_finite, worst_violations
from judo.interesso.assessment.tolerance import Tolerance
from judo.interesso.mesh import Mesh
from judo.interesso.sensitivity import trajectories as sensitivity
from judo.interesso.solvers.nlp import NLPResult
from judo.interesso.transcription.readback import (
    read_costates,
    read_duals,
    read_parameter_duals,
    read_solution,
)
from judo.interesso.transcription.transcribe import NLP, Transcription
from judo.interface.problem import Problem
from judo.interface.records import IntervalErrors
from judo.interface.solution import Solution
from judo.interface.status import TerminationStatus

if TYPE_CHECKING:
    from judo.interesso.methods.discretisation import Discretisation

__all__ = ["read_out", "usable"]


def usable(status: TerminationStatus) -> bool:
    """Whether a solve's point can be assessed and refined from: a local optimum, or one to
    IPOPT's relaxed ('acceptable') tolerances.

    >>> from judo import TerminationStatus
    >>> from judo.interesso.solving.meshsolve import usable
    >>> usable(TerminationStatus.ALMOST_LOCALLY_SOLVED), usable(TerminationStatus.INFEASIBLE)
    (True, False)
    """
    return status.is_success or status is TerminationStatus.ALMOST_LOCALLY_SOLVED


def read_out(
    problem: Problem,
    nlp: NLP,
    transcription: Transcription,
    result: NLPResult,
    method: Discretisation,
    tolerance: Tolerance,
    solved_meshes: list[Mesh],
) -> tuple[Solution, list[PhaseAccuracy]]:
    """The solution read back from the NLP's point ``result`` (with its costates, duals,
    sensitivities and assessed accuracy; its summary naming the meshes solved on, and the
    diagnosis after a failed solve), and each phase's assessed errors."""
    solution, accuracy = _read(problem, transcription, result, method, tolerance)
    _read_sensitivities(solution, problem, nlp, transcription, result, method)
    _describe(solution, problem, nlp, transcription, result, solved_meshes)
    return solution, accuracy


def _describe(
    solution: Solution,
    problem: Problem,
    nlp: NLP,
    transcription: Transcription,
    result: NLPResult,
    solved_meshes: list[Mesh],
) -> None:
    """Write the mesh solved on and the NLP's size into the solution's summary, and, after a
    failed or only almost successful solve, the diagnosis."""
    summary = solution.summary
    summary.mesh = {data.name: mesh.describe() for data, mesh in zip(problem.phases, solved_meshes)}
    summary.variables, summary.constraints = nlp.z.numel(), nlp.g.numel()
    if not result.status.is_success or result.status is TerminationStatus.ALMOST_LOCALLY_SOLVED:
        _diagnose(solution, nlp, transcription, result)


def _read(
    problem: Problem,
    transcription: Transcription,
    result: NLPResult,
    method: Discretisation,
    tolerance: Tolerance,
) -> tuple[Solution, list[PhaseAccuracy]]:
    """The results read back from the NLP's point, with their costates, duals and assessed
    accuracy, and each phase's assessed errors."""
    solution = read_solution(problem, transcription, result)
    solution.costates = read_costates(transcription, result, method)
    solution.duals = read_duals(problem, transcription, result, method)
    accuracy = _assess(problem, transcription, result.z, method)
    solution.summary.interval_errors = {
        phase.phase: IntervalErrors(phase.edges, phase.names, phase.table) for phase in accuracy
    }
    estimate = transcription.objective_with(
        result.z, {key: value for phase in accuracy for key, value in phase.integrals.items()}
    )
    solution.accuracy = summarise(accuracy, tolerance.value, estimate)
    return solution, accuracy


def _read_sensitivities(
    solution: Solution,
    problem: Problem,
    nlp: NLP,
    transcription: Transcription,
    result: NLPResult,
    method: Discretisation,
) -> None:
    """The parameters' duals, and what computes the solution's sensitivities when asked
    (:mod:`judo.interesso.sensitivity.trajectories`): at a local optimum of the user's objective
    only."""
    priced = method.prices_objective and sensitivity.objective_is_users(nlp)
    if priced and usable(result.status):
        solution.parameter_duals = read_parameter_duals(problem, transcription, result, True)
        columns = transcription.parameter_columns(problem)
        solution.sensitivities = sensitivity.attach(nlp, transcription, result, columns)


def _assess(
    problem: Problem, transcription: Transcription, z: np.ndarray, method: Discretisation
) -> list[PhaseAccuracy]:
    """Each phase's errors on the method's finer Gauss rule, against its own quadrature."""
    statics = np.array(list(transcription.static_values(z).values()))
    quadrature = method.quadrature_points if method.quadrature_points(3) is not None else None
    return [
        assess_phase(problem, phase, z, statics, method.assessment_points, quadrature)  # type: ignore[arg-type]
        for phase in transcription.phases
    ]


def _diagnose(
    solution: Solution, nlp: NLP, transcription: Transcription, result: NLPResult
) -> None:
    """Name, in the summary, the worst violated constraints and any function not finite."""
    summary = solution.summary
    if result.g is not None and result.status is not TerminationStatus.INTERRUPTED:
        summary.violations = worst_violations(transcription, nlp, result.z, result.g)
    if result.status is TerminationStatus.NUMERICAL_ERROR:
        found = non_finite(nlp, transcription, nlp.z0, "at the start point")
        found = found or non_finite(nlp, transcription, result.z, "at the last iterate")
        summary.notes.extend(found)
