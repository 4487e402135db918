"""The next mesh of every phase after a solve: switches placed as boundaries, the rest split or
raised where the error is (the loop's :class:`~judo.interesso.refinement.ph.Refinement`).

>>> from judo.interesso.refinement.meshes import next_meshes
>>> next_meshes.__name__
'next_meshes'
"""

from __future__ import annotations

import numpy as np

from judo.interesso.assessment.tolerance import Tolerance
from judo.interesso.mesh import Mesh
from judo.interesso.methods.base import Method
from judo.interesso.refinement.context import Loop
from judo.interesso.refinement.ph import Refinement
from judo.interesso.refinement.state import Assessed
from judo.interesso.solving.meshsolve import MeshSolve
from judo.interesso.switching.free_boundaries import freed
from judo.interesso.switching.guards import guarded
from judo.interesso.switching.junctions import switches_of
from judo.interesso.switching.switch_mesh import (
    apart_from_controls,
    at_free_boundaries,
    phase_taus,
    placeable,
    refine_at_switches,
)
from judo.interesso.transcription.mapping import PhaseMap
from judo.interesso.transcription.switch_points import moves_knots
from judo.interface.problem import Problem

__all__ = ["next_meshes", "refine_phase"]


def next_meshes(
    loop: Loop,
    solved: MeshSolve,
    meshes: tuple[Mesh, ...],
    previous: tuple[Assessed, ...],
    tolerance: Tolerance,
    method: Method,
    pinning: bool = True,
) -> list[Mesh]:
    """The next mesh of every phase, with a boundary at each switch found
    (:mod:`judo.interesso.switching.switches`; only the bang-bang ones once the chattering remedy
    smooths the controls, which moves their junctions) and at each of the loop's ``points``
    (the times of ``x.at`` terms, by phase)."""
    problem, solution = loop.problem, solved.solution
    found = switches_of(problem, solution)
    smoothed_now = method is not loop.user_method
    value = float(tolerance.value)  # type: ignore[arg-type]
    refined = []
    for p, (mesh, phase, before) in enumerate(zip(meshes, solved.accuracy, previous)):
        t0, tf = solution.phase_initial[p], solution.phase_final[p]
        phase_map = solved.transcription.phases[p]
        # A path constraint's kinks go on the mesh only as free boundaries.
        moving = pinning and moves_knots(method, phase_map.grid)
        placed = placeable(found, p, smoothed_now, junctions=moving)
        if moving:
            placed = at_free_boundaries(placed, mesh, p, t0, tf)
            placed = apart_from_controls(placed, mesh, t0, tf)
        taus = phase_taus(placed, p, t0, tf, junctions=moving)
        kept = loop.points.get(p, ())
        # Many states: degrees that keep the KKT system's dense blocks small (PHRefinement).
        refinement = loop.refinement.for_states(len(problem.states(p)))
        mesh = refine_phase(refinement, mesh, phase.interval_errors, before, value, taus, kept)
        mesh = mesh.split_at(kept)
        # The boundaries at switches become NLP variables, with the control (or the path
        # constraint) pinned beside them; state bounds are held between the nodes where
        # they were overshot.
        if pinning:
            mesh = freed(
                mesh,
                placed,
                t0,
                tf,
                _control_rows(problem, p),
                _path_rows(problem, phase_map),
                kept,
                {index: row for row, index in enumerate(problem.states(p))},
            )
        times = [switch.time for switch in placed]
        mesh = guarded(mesh, problem, solution, p, t0, tf, meshes[p], value, times)
        refined.append(mesh)
    return refined


def refine_phase(
    refinement: Refinement,
    mesh: Mesh,
    errors: np.ndarray,
    before: Assessed,
    tolerance: float,
    switches: list[float] | None = None,
    kept: tuple[float, ...] = (),
) -> Mesh:
    """The next mesh of a phase. Where every interval meets the tolerance but the solve
    does not (the objective still moved since the previous mesh), the intervals above a
    tenth of it are refined; if none is, every interval's degree is raised by one.
    ``switches`` (normalised times): the intervals holding one are cut there instead, no
    boundary at ``kept`` moving.

    >>> import numpy as np
    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.refinement import PHRefinement
    >>> from judo.interesso.refinement.meshes import refine_phase
    >>> mesh = Mesh.uniform(2, 3)
    >>> refine_phase(PHRefinement(), mesh, np.array([1e-9, 1e-9]), (None, None), 1e-6).degrees
    (4, 4)
    """
    if switches:
        return refine_at_switches(
            mesh,
            errors,
            switches,
            tolerance,
            lambda m, e: refine_phase(refinement, m, e, before, tolerance),
            kept,
        )
    if errors.size and float(np.max(errors)) > tolerance:
        return refinement.refine(mesh, errors, tolerance, *before)
    refined = refinement.refine(mesh, errors, 0.1 * tolerance, *before)
    if refined != mesh:
        return refined
    return refinement.refine(mesh, np.full(mesh.intervals, np.inf), tolerance)


def _path_rows(problem: Problem, phase_map: PhaseMap) -> dict[int, tuple[int, float, float]]:
    """Each path constraint of a transcribed phase, by its key (a junction's
    ``ConstraintSource.key``): its row among the phase's path constraints and its bounds."""
    path = phase_map.functions.path if phase_map.functions is not None else []
    constraints = [problem.constraints[position] for position in path]
    return {c.key: (row, *c.set.bounds()) for row, c in enumerate(constraints)}


def _control_rows(problem: Problem, phase: int) -> dict[int, tuple[int, float, float]]:
    """Each control of a phase, by its index (a switch's ``VariableSource.index``): its row
    among the phase's controls and its bounds."""
    variables = problem.variables
    return {
        index: (row, variables[index].lower, variables[index].upper)
        for row, index in enumerate(problem.controls(phase))
    }
