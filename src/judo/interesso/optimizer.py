"""``interesso.Optimizer``: direct transcription on Legendre points, solved through CasADi.

>>> from judo.interesso import Optimizer, Radau
>>> Optimizer(points=Radau(4), intervals=20).mesh_for(0).describe()
'20 intervals, degree 4'
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any

import numpy as np

from judo.interesso import _checks, progress
from judo.interesso.accuracy import advice, spurious, with_objective_change
from judo.interesso.compile import at_points
from judo.interesso.junctions import switches_of
from judo.interesso.mesh import Mesh
from judo.interesso.meshsolve import Built, MeshSolve, MeshSolver, SolverSettings, usable
from judo.interesso.methods import Collocation, Method
from judo.interesso.nlp import check_solver_options
from judo.interesso.pins import pins_hold
from judo.interesso.points import Points, RadauIIA
from judo.interesso.refinement import PHRefinement, Refinement
from judo.interesso.rescue import rescue
from judo.interesso.smoothing import remedied
from judo.interesso.starts import warm_started
from judo.interesso.switch_mesh import (
    apart_from_controls,
    at_free_boundaries,
    freed,
    guarded,
    phase_taus,
    placeable,
    refine_at_switches,
)
from judo.interesso.tolerance import Tolerance
from judo.interesso.transcription.mapping import PhaseMap
from judo.interesso.transcription.switch_points import moves_knots
from judo.interface.errors import InvalidOption
from judo.interface.optimizer import AbstractOptimizer
from judo.interface.problem import Problem, structure
from judo.interface.solution import MeshRecord, RefinementStep, Solution
from judo.interface.status import TerminationStatus

__all__ = ["Optimizer"]

# Each refinement iteration is logged as one line here: logging.basicConfig(level="INFO").
LOG = logging.getLogger("judo.interesso")

# A phase's mesh of the solve before, with that solve's error of each interval (None, None
# before the first).
Assessed = tuple[Mesh | None, np.ndarray | None]


class Optimizer(AbstractOptimizer):
    """Interesso: collocation on Legendre points on a mesh of intervals, with IPOPT through CasADi.

    Args:
        points: the point family and the degree of every interval of the first mesh:
            ``RadauIIA(4)`` (the default: L-stable, for stiff dynamics too), ``Radau(n)`` (the
            LGR points of Garg, Hager and Rao, which collocate at each interval's left end),
            ``Lobatto(n)`` (Lobatto IIIA; ``Lobatto(3)`` is
            Hermite-Simpson) or ``Gauss(n)``; refined meshes keep the family.
        intervals: the number of equal intervals of the first mesh (20 by default; ignored if
            ``mesh`` is given).
        mesh: an explicit :class:`~judo.interesso.mesh.Mesh` for every phase, or a dict of
            them by phase name (other phases get ``intervals``), for unequal intervals or
            degrees.
        scaling: scale variables and defects from the bounds and guesses.
        solver: the CasADi NLP solver plugin (``"ipopt"`` by default).
        solver_options: options passed through to the solver, e.g. ``{"max_iter": 500}``.
        expand: expand the NLP into CasADi's scalar graph: faster evaluations, but a build
            that costs more than it saves on the meshes of a refinement (off by default).
        tolerance: the accuracy to refine the mesh to (see :mod:`judo.interesso.accuracy`), or
            None for one solve on the given mesh.
        max_refinements: the largest number of refined re-solves.
        refinement: the refinement strategy (:class:`~judo.interesso.refinement.PHRefinement`).
        verbose: print IPOPT's own output (silent by default); the refinement iterations are
            logged to the ``judo.interesso`` logger either way.
        progress: show one updating line per mesh while IPOPT runs (its iteration, objective,
            infeasibility and the time elapsed; :mod:`judo.interesso.progress`); None, the
            default, shows it in a notebook and not in scripts.
        method: how the dynamics are imposed: ``Collocation()`` (the default) or
            ``IntegratedResiduals(mode)`` (see :mod:`judo.interesso.methods`).

    >>> from judo.interesso.optimizer import Optimizer
    >>> Optimizer(solver_options={"tol": 1e-10}).solver_options
    {'tol': 1e-10}
    """

    name = "interesso"

    def __init__(
        self,
        points: Points | None = None,
        intervals: int = 20,
        mesh: Mesh | dict[str, Mesh] | None = None,
        scaling: bool = True,
        solver: str = "ipopt",
        solver_options: Mapping[str, Any] | None = None,
        expand: bool = False,
        tolerance: float | None = 1e-6,
        max_refinements: int = 10,
        refinement: Refinement | None = None,
        method: Method | None = None,
        verbose: bool = False,
        progress: bool | None = None,
    ) -> None:
        self.points = _checks.instance(
            "Optimizer(points=...)",
            RadauIIA(4) if points is None else points,
            Points,
            "e.g. Radau(3)",
        )
        self.intervals = _checks.positive_int("Optimizer(intervals=...)", intervals)
        self.mesh = _checked_mesh(mesh)
        self.scaling = _checks.flag("Optimizer(scaling=...)", scaling)
        self.solver = _checks.instance(
            "Optimizer(solver=...)", solver, str, "a name such as 'ipopt'"
        )
        self.solver_options = _checks.mapping(
            "Optimizer(solver_options=...)",
            solver_options,
            "a dict of solver options such as {'max_iter': 500}",
        )
        self.expand = _checks.flag("Optimizer(expand=...)", expand)
        self.tolerance = _checks.fraction("Optimizer(tolerance=...)", tolerance, allow_none=True)
        self.max_refinements = _checks.at_least(
            "Optimizer(max_refinements=...)", max_refinements, 0
        )
        self.refinement = _checks.instance(
            "Optimizer(refinement=...)",
            PHRefinement() if refinement is None else refinement,
            Refinement,
            "e.g. PHRefinement()",
        )
        self.method = _checks.instance(
            "Optimizer(method=...)",
            Collocation() if method is None else method,
            Method,
            "Collocation() or IntegratedResiduals(...)",
        )
        self.method.check(Tolerance(self.tolerance))
        self.verbose = _checks.flag("Optimizer(verbose=...)", verbose)
        self.progress = (
            None if progress is None else _checks.flag("Optimizer(progress=...)", progress)
        )
        if self.solver_options or solver != "ipopt":
            check_solver_options(solver, self.solver_options)  # fails here, not at optimize()
        # The last solve's NLP and solver, by (problem, structure, settings): solved again
        # with only the problem's parameters changed, nothing is built.
        self._built: tuple[tuple, Built] | None = None

    def __getstate__(self) -> dict:
        # What was built (CasADi solvers) stays in this process: a copy of the optimizer (a
        # batch worker's) builds its own.
        return {**self.__dict__, "_built": None}

    def mesh_for(self, phase: int, name: str | None = None) -> Mesh:
        """The first mesh of a phase (by index, and by name for a dict of meshes).

        >>> from judo.interesso.mesh import Mesh
        >>> from judo.interesso.optimizer import Optimizer
        >>> Optimizer(mesh=Mesh((0.0, 0.3, 1.0), (3, 5))).mesh_for(0).describe()
        '2 intervals, degrees 3-5'
        >>> Optimizer(mesh={"burn": Mesh.uniform(4, 3)}).mesh_for(1, "coast").describe()
        '20 intervals, degree 4'
        """
        if isinstance(self.mesh, Mesh):
            return self.mesh
        if isinstance(self.mesh, dict) and name in self.mesh:
            return self.mesh[name]
        return Mesh.uniform(self.intervals, self.points.degree)

    def optimize(self, problem: Problem) -> Solution:
        """Transcribe, solve and read back ``problem``, refining the mesh to the tolerance."""
        with progress.reporting(self.progress):
            return self._optimize(problem)

    def _optimize(self, problem: Problem) -> Solution:
        # The times of x.at(...) terms are mesh boundaries, on every mesh.
        points = at_points(problem)
        meshes = [
            self.mesh_for(k, phase.name).split_at(points.get(k, ()))
            for k, phase in enumerate(problem.phases)
        ]
        settings = SolverSettings(
            self.solver, self.solver_options, self.scaling, self.expand, self.verbose
        )
        solver = MeshSolver(settings, Tolerance(self.tolerance), type(self.points))
        method = self.method  # the chattering remedy may smooth it for the later solves
        # The same model solved again with only its parameters' values changed: its last
        # NLP and solver, from its last point (nothing built).
        key = (id(problem), structure(problem), settings, self.tolerance)
        reusable = self._built[1] if self._built is not None and self._built[0] == key else None
        reusing = reusable is not None
        if reusable is not None:
            solver.reusable = reusable
            meshes = list(reusable.meshes)
            method = reusable.method
        builds: dict[int, Built] = {}
        # Each phase's mesh before, with its interval errors (for the smoothness test).
        previous: list[Assessed] = [(None, None)] * len(meshes)
        start = problem
        steps: list[RefinementStep] = []
        best: Solution | None = None
        notes: list[str] = []
        last_objective: float | None = None
        refinements = self.max_refinements if solver.tolerance.refines else 0
        pinning = True  # the switch point refinement, until a pin proves wrong
        # How much of the controls chattered, and the error, solve by solve.
        shares: list[tuple[float, float]] = []
        for iteration in range(refinements + 1):
            progress.step(
                f"refinement {iteration}: {sum(len(mesh.degrees) for mesh in meshes)} intervals"
            )
            warm = iteration > 0 or reusing
            solved = method.solve_on_mesh(start, solver.on(meshes), warm=warm)
            if iteration == 0 and (not solved.usable or spurious(solved.accuracy)):
                solved = rescue(problem, meshes, solver, self.method, solved, notes) or solved
            pinned = any(mesh.pins or mesh.path_pins for mesh in meshes)
            if pinning and pinned and not (solved.usable and pins_hold(problem, solved, meshes)):
                # A control (or state) held at its bound beside a switch would leave it, or
                # the solve with the pins failed: the switch is not where the control jumps
                # from bound to bound (a steep but continuous transition, say). Solved again
                # without the pins, and no more.
                pinning = False
                reason = (
                    "held a control or a path constraint at a bound it would leave there (a "
                    "multiplier of the wrong sign)"
                    if solved.usable
                    else f"ended {solved.status}"
                )
                notes.append(
                    f"the solve with controls (or path constraints) held at their bounds beside "
                    f"switches {reason}: "
                    "solved again without, and the switch point refinement is not used for "
                    "this problem"
                )
                meshes = [mesh.unpinned() for mesh in meshes]
                solved = method.solve_on_mesh(start, solver.on(meshes), warm=warm)
            meshes = solved.meshes or meshes  # with the free boundaries where the NLP put them
            solution = solved.solution
            if solved.built is not None:
                builds[id(solution)] = solved.built
            if solved.usable:
                solution.accuracy = with_objective_change(solution, last_objective)
            steps.append(_step(iteration, meshes, solved, solver))
            LOG.info(
                "refinement %d: %d intervals, error %.2e, objective %.10g, %.3f s, %s",
                iteration,
                steps[-1].intervals,
                steps[-1].max_error,
                steps[-1].objective,
                steps[-1].time,
                steps[-1].status,
            )
            if not solved.usable:
                break
            last_objective = solution.objective_value
            if best is None or _better(solution, best):
                best = solution
            met = solution.accuracy.met is not False  # None: no tolerance, one solve
            if not solver.tolerance.refines or (met and solved.status.is_success):
                break
            if _stalled(steps):
                if not solver.tighten():
                    notes.append(
                        "mesh refinement stalled: the error did not fall in two refinements"
                    )
                    break
                # The error may be the NLP solver's, not the mesh's: with stiff dynamics a
                # defect left at IPOPT's tol is a residual many times larger. Solved again on
                # the same mesh with a tighter tol before the refinement gives up.
                notes.append(
                    f"mesh refinement stalled at error {steps[-1].max_error:.1e}; "
                    f"IPOPT's tol tightened to {solver.nlp_options()['tol']:.0e}"
                )
            else:
                method = remedied(problem, solution, method, self.method, notes, shares)
                # An ALMOST solve that meets the tolerance is solved again from itself on the
                # same mesh, for a point that satisfies IPOPT's own tolerances.
                refined = (
                    meshes
                    if met
                    else self._refined(
                        problem, solved, meshes, previous, solver.tolerance, method, pinning, points
                    )
                )
                errors = [phase.interval_errors for phase in solved.accuracy]
                meshes, previous = refined, list(zip(meshes, errors))
            start = warm_started(problem, solution)
        final = solution if best is None else best
        if final is not solution:
            notes.append(
                f"the last refinement ended {solution.termination_status}; these "
                "results are those of the most accurate earlier solve"
            )
        self._built = (key, builds[id(final)]) if id(final) in builds else None
        final.switches = switches_of(problem, final)
        grids = [phase_map.grid for phase_map in solved.transcription.phases]
        if final is solution and all(moves_knots(method, grid) for grid in grids):
            # A switch at a free boundary is where the NLP put it.
            for p, mesh in enumerate(solved.meshes):
                t0, tf = final.phase_initial[p], final.phase_final[p]
                final.switches = at_free_boundaries(final.switches, mesh, p, t0, tf)
        notes.extend(f"switch {switch}" for switch in final.switches)
        final.summary.notes.extend(notes)
        return self._finish(final, steps, solver)

    def _refined(
        self,
        problem: Problem,
        solved: MeshSolve,
        meshes: list[Mesh],
        previous: list[Assessed],
        tolerance: Tolerance,
        method: Method,
        pinning: bool = True,
        points: dict[int, tuple[float, ...]] | None = None,
    ) -> list[Mesh]:
        """The next mesh of every phase, with a boundary at each switch found
        (:mod:`judo.interesso.switches`; only the bang-bang ones once the chattering remedy
        smooths the controls, which moves their junctions) and at each of ``points`` (the
        times of ``x.at`` terms, by phase)."""
        solution = solved.solution
        found = switches_of(problem, solution)
        points = points or {}
        smoothed_now = method is not self.method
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
            kept = points.get(p, ())
            mesh = self._refine(mesh, phase.interval_errors, before, tolerance, taus, kept)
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
                )
            value = float(tolerance.value)  # type: ignore[arg-type]
            mesh = guarded(mesh, problem, solution, p, t0, tf, meshes[p], value)
            refined.append(mesh)
        return refined

    def _refine(
        self,
        mesh: Mesh,
        errors: np.ndarray,
        before: Assessed,
        tolerance: Tolerance,
        switches: list[float] | None = None,
        kept: tuple[float, ...] = (),
    ) -> Mesh:
        """The next mesh of a phase. Where every interval meets the tolerance but the solve
        does not (the objective still moved since the previous mesh), the intervals above a
        tenth of it are refined; if none is, every interval's degree is raised by one.
        ``switches`` (normalised times): the intervals holding one are cut there instead, no
        boundary at ``kept`` moving."""
        value = float(tolerance.value)  # type: ignore[arg-type]
        if switches:
            return refine_at_switches(
                mesh,
                errors,
                switches,
                value,
                lambda m, e: self._refine(m, e, before, tolerance),
                kept,
            )
        if errors.size and float(np.max(errors)) > value:
            return self.refinement.refine(mesh, errors, value, *before)
        refined = self.refinement.refine(mesh, errors, 0.1 * value, *before)
        if refined != mesh:
            return refined
        return self.refinement.refine(mesh, np.full(mesh.intervals, np.inf), value)

    def _finish(
        self, solution: Solution, steps: list[RefinementStep], solver: MeshSolver
    ) -> Solution:
        summary = solution.summary
        summary.solver = f"interesso ({self.points!r}, {self.method.describe()}, {self.solver})"
        totals = solver.totals
        summary.build_time, summary.solve_time = totals.build, totals.solve
        summary.iterations = totals.iterations
        if solver.tolerance.refines:
            summary.refinement = steps
        accuracy = solution.accuracy
        if accuracy is not None and accuracy.met is False and usable(solution.termination_status):
            # The NLP was solved, but the discretisation is not as accurate as asked: an
            # answer that must not look like a success.
            solution.termination_status = TerminationStatus.OTHER_LIMIT
            over = accuracy.describe_errors(over=True)
            summary.notes.append(
                f"the assessed accuracy {accuracy.max_error:.1e} does not meet the tolerance "
                f"{accuracy.tolerance:g} after {len(steps) - 1} refinements (over: {over}; "
                f"largest for {accuracy.worst}); {advice(accuracy)}"
            )
        return solution

    def __repr__(self) -> str:
        given = isinstance(self.mesh, Mesh)
        mesh = self.mesh.describe() if given else f"{self.intervals} intervals"  # type: ignore[union-attr]
        return (
            f"interesso.Optimizer(points={self.points!r}, {mesh}, tolerance={self.tolerance}, "
            f"solver={self.solver!r})"
        )


def _checked_mesh(mesh: Any) -> Mesh | dict[str, Mesh] | None:
    """The ``mesh`` option: None, a Mesh, or a dict of Meshes by phase name."""
    if mesh is None or isinstance(mesh, Mesh):
        return mesh
    if isinstance(mesh, dict) and all(isinstance(m, Mesh) for m in mesh.values()):
        return mesh
    raise InvalidOption(
        f"Optimizer(mesh=...): expected a Mesh, or a dict of Meshes by phase name, got {mesh!r}"
    )


def _better(solution: Solution, best: Solution) -> bool:
    """Whether a solve is a better result than the best so far: a LOCALLY_SOLVED point before an
    ALMOST one, then the smaller error."""
    rank = solution.termination_status.is_success
    if rank != best.termination_status.is_success:
        return rank
    return solution.accuracy.max_error <= best.accuracy.max_error  # type: ignore[union-attr]


def _step(
    iteration: int, meshes: list[Mesh], solved: MeshSolve, solver: MeshSolver
) -> RefinementStep:
    solution = solved.solution
    accuracy = solution.accuracy
    return RefinementStep(
        iteration=iteration,
        intervals=sum(mesh.intervals for mesh in meshes),
        nodes=sum(sum(mesh.degrees) + 1 for mesh in meshes),
        max_error=accuracy.max_error if accuracy is not None else float("nan"),
        objective=solution.objective_value,
        solver_iterations=solution.summary.iterations,
        time=solver.totals.build + solver.totals.solve,
        status=str(solution.termination_status),
        meshes={
            name: MeshRecord(t0 + (tf - t0) * np.asarray(mesh.boundaries), mesh.degrees)
            for mesh, (name, (t0, tf)) in zip(meshes, solution.summary.phase_times.items())
        },
    )


def _stalled(steps: list[RefinementStep]) -> bool:
    """Whether the error failed to fall by 10% in each of the last two refinements."""
    if len(steps) < 3:
        return False
    errors = [step.max_error for step in steps[-3:]]
    return errors[1] > 0.9 * errors[0] and errors[2] > 0.9 * errors[1]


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
