"""The inverse half of the transcription: an NLP point read back as the user's results.

``transcribe`` maps a problem to an NLP and a :class:`~judo.interesso.transcription.mapping.
Transcription`; these functions map the NLP solver's result back through it, as cvxpy's
``invert`` does: the trajectories and statuses (:func:`read_solution`), the costates from the
multipliers of the method's dynamics rows (:func:`read_costates`) and the duals of the user's
constraints (:func:`read_duals`, by each constraint's key: its rows are
``Transcription.constraint_rows[key]``).

>>> from judo.interesso.transcription.readback import read_solution
>>> from judo.interface.problem import Problem
>>> from judo.interesso.solvers.nlp import solve_nlp
>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.transcription.transcribe import transcribe
>>> from judo.interface.problem import Objective, ObjectiveSense
>>> from judo.interface.expressions import Final
>>> from judo.interface.sets import EqualTo
>>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), EqualTo(1.0))
>>> x = problem.add_variable("x", 0); problem.add_dynamics(x, 0.0 * x + 1.0)
>>> problem.objective = Objective(ObjectiveSense.MIN, Final(x * x, 0))  # x(1) = 0 is best
>>> nlp, transcription = transcribe(problem, [Mesh.uniform(2, 2)])
>>> result = solve_nlp(nlp, "ipopt", {}, expand=True)
>>> solution = read_solution(problem, transcription, result)
>>> str(solution.termination_status), abs(round(solution.trajectories[0](1.0), 9))
('LOCALLY_SOLVED', 0.0)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from judo.interesso.methods.discretisation import Discretisation as Method
from judo.interesso.solvers.nlp import NLPResult
from judo.interesso.transcription.ends import state_end
from judo.interesso.transcription.solution import PiecewisePolynomial
from judo.interesso.transcription.transcribe import Transcription
from judo.interface.problem import Constraint, ConstraintKind, ObjectiveSense, Problem
from judo.interface.solution import Solution, SolveSummary
from judo.interface.status import ResultStatus
from judo.interface.trajectory import Trajectory

__all__ = ["objective_at", "read_costates", "read_duals", "read_parameter_duals", "read_solution"]


def read_solution(problem: Problem, transcription: Transcription, result: NLPResult) -> Solution:
    z = result.z
    trajectories: dict[int, Trajectory] = {}
    initial, final = [], []
    for phase_map in transcription.phases:
        t0, tf = phase_map.times(z)
        initial.append(t0)
        final.append(tf)
        states, controls = phase_map.state_values(z), phase_map.control_values(z)
        for row, index in enumerate(phase_map.states):
            trajectories[index] = PiecewisePolynomial.for_state(phase_map.grid, states[row], t0, tf)
        for row, index in enumerate(phase_map.controls):
            trajectories[index] = PiecewisePolynomial.for_control(
                phase_map.grid, controls[row], t0, tf
            )
    summary = SolveSummary(
        phase_times={p.name: (a, b) for p, a, b in zip(problem.phases, initial, final)},
        iterations=result.iterations,
        solver_message=result.message,
    )
    return Solution(
        termination_status=result.status,
        primal_status=result.primal_status,
        objective_value=objective_at(transcription, result),
        phase_initial=initial,
        phase_final=final,
        trajectories=trajectories,
        static_values=transcription.static_values(z),
        summary=summary,
    )


def objective_at(transcription: Transcription, result: NLPResult) -> float:
    """The user's objective (in the user's sense) at the NLP's point ``result``, nan where the
    NLP gave no point: what :func:`read_solution` reads, and a solve pending its read-back
    decides on (``solving.meshsolve.Pending``).

    >>> from types import SimpleNamespace
    >>> from judo.interesso.transcription.readback import objective_at
    >>> from judo.interface.status import ResultStatus
    >>> maximised = SimpleNamespace(objective=lambda f: -f)  # the NLP minimises -J
    >>> objective_at(maximised, SimpleNamespace(primal_status=ResultStatus.FEASIBLE_POINT, f=-2.0))
    2.0
    """
    if result.primal_status is ResultStatus.NO_SOLUTION:
        return float("nan")
    return transcription.objective(result.f)


def read_costates(
    transcription: Transcription, result: NLPResult, method: Method
) -> dict[int, Trajectory]:
    """Costate estimates from the multipliers of the method's dynamics rows (the collocation
    defects, or the lifted residuals): see each method's ``costates``."""
    costates: dict[int, Trajectory] = {}
    for phase_map in transcription.phases:
        if not phase_map.states:
            continue
        multipliers = result.lam_g[phase_map.defect_rows].reshape(
            (len(phase_map.states), -1), order="F"
        )
        nodes = method.costates(phase_map.grid, multipliers, phase_map.x_scale)
        if nodes is None:
            continue
        t0, tf = phase_map.times(result.z)
        for row, index in enumerate(phase_map.states):
            costates[index] = PiecewisePolynomial.on_nodes(
                phase_map.grid, nodes.tau, nodes.slices, nodes.values[row], t0, tf
            )
    return costates


def read_duals(
    problem: Problem, transcription: Transcription, result: NLPResult, method: Method
) -> dict[int, Any]:
    """The multipliers of the user's constraints, by key (``Constraint.key``), for the
    objective as minimised (IPOPT's sign: ``L = J + mu g``, so that ``dJ*/d(bound) = -mu``).

    A boundary constraint's is a number; a path constraint's a trajectory, the density
    ``nu(t_j) = mu_j / (h_k w_j / 2)`` of its node multipliers (``H = L + lambda f + nu c``),
    after collocation only: the residual methods impose path constraints at their Gauss points
    too, where the multipliers share the constraint with the nodes'. A feasibility solve
    minimises no objective of the user's, so it has no duals. Each constraint's rows are
    ``transcription.constraint_rows[key]``; a boundary condition of a state's end node is a
    bound of that node, whose multiplier is the variable's.
    """
    duals: dict[int, Any] = {}
    if not method.prices_objective:
        return duals
    spans = transcription.spans(result.z)
    for constraint in problem.constraints:
        if constraint.kind is ConstraintKind.PATH:
            if method.path_duals_at_nodes:
                density = _path_dual(constraint, transcription, result, spans)
                if density is not None:
                    duals[constraint.key] = density
            continue
        end = state_end(constraint, problem)
        if end is not None:
            value = _end_dual(end, transcription, result)
            if value is not None:
                duals[constraint.key] = value
            continue
        rows = transcription.constraint_rows.get(constraint.key)
        if rows is not None and rows.block.taus is None:
            duals[constraint.key] = float(result.lam_g[rows.indices().start]) / rows.scale
    return duals


def _path_dual(
    constraint: Constraint,
    transcription: Transcription,
    result: NLPResult,
    spans: dict[int, tuple[float, float]],
) -> PiecewisePolynomial | None:
    """A path constraint's multiplier density on its phase's collocation nodes (None if it has
    no rows at more than one node)."""
    rows = transcription.constraint_rows.get(constraint.key)
    if rows is None or rows.block.taus is None or rows.block.taus.size < 2:
        return None
    grid = transcription.phases[constraint.phase].grid  # type: ignore[index]
    mu = result.lam_g[rows.indices()] / rows.scale  # the row is the function over its scale
    t0, tf = spans[constraint.phase]  # type: ignore[index]
    density = mu / ((tf - t0) * grid.weights)
    return PiecewisePolynomial.for_control(grid, density, t0, tf)


def _end_dual(
    end: tuple[int, int], transcription: Transcription, result: NLPResult
) -> float | None:
    """The multiplier of the bound of a state's end node ``(state index, node)``."""
    index, node = end
    value = None
    for phase_map in transcription.phases:
        if index in phase_map.states:
            row = phase_map.states.index(index)
            nodes = np.arange(phase_map.x_slice.start, phase_map.x_slice.stop)
            columns = nodes.reshape((len(phase_map.states), -1), order="F")[row]
            value = float(result.lam_z[columns[node]] / phase_map.x_scale[row])
    return value


def read_parameter_duals(
    problem: Problem, transcription: Transcription, result: NLPResult, priced: bool
) -> dict[int, float]:
    """dJ*/dp for each parameter, by variable index, of the objective as the user wrote it
    (of the maximum, for a maximisation): the multiplier of the bounds that hold the
    parameter's NLP column at its value.

    CasADi's multipliers make ``f + lam_g . g + lam_z . z`` stationary, so that, by the
    envelope theorem, the NLP's optimal objective moves by ``-lam_z`` per unit of a fixed
    column; the column is the parameter itself (unscaled), and the NLP minimises the
    objective times -1 for a maximisation. ``priced``: whether the NLP's objective is the
    user's (not a feasibility solve's or a penalty's); otherwise there are none.
    """
    if not priced or result.lam_z is None:
        return {}
    sign = -1.0 if problem.objective.sense is ObjectiveSense.MAX else 1.0
    columns = transcription.parameter_columns(problem)
    return {index: -sign * float(result.lam_z[column]) for index, column in columns.items()}
