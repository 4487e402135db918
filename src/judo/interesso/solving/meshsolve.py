"""One solve on one mesh: transcribe, solve the NLP, read back and assess, as a named result.

:class:`MeshSolver` holds what the solves of one ``optimize`` call share (the NLP solver and its
options) and nothing that changes; :meth:`MeshSolver.on` binds it to one refinement iteration's
meshes, point family and resolved :class:`~judo.interesso.assessment.tolerance.Tolerance`, and a
method's
:class:`~judo.interesso.methods.scheme.Scheme` calls that as often as it needs, each call
returning a :class:`MeshSolve` with its own :class:`Cost`.

>>> from judo.interesso.solving.meshsolve import MeshSolver, SolverSettings
>>> from judo.interface.problem import Objective, ObjectiveSense, Problem
>>> from judo.interface.expressions import Final
>>> from judo.interface.sets import EqualTo
>>> from judo.interesso.methods import Collocation
>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.points import Radau
>>> from judo.interesso.assessment.tolerance import Tolerance
>>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), EqualTo(1.0))
>>> x = problem.add_variable("x", 0); problem.add_dynamics(x, 0.0 * x + 1.0)
>>> problem.objective = Objective(ObjectiveSense.MIN, Final(x * x, 0))
>>> solver = MeshSolver(SolverSettings())
>>> solved = solver.on([Mesh.uniform(2, 2)], Tolerance(1e-6), Radau)(problem, Collocation())
>>> solved.status.name, solved.size, round(solved.max_error, 12)
('LOCALLY_SOLVED', (5, 4), 0.0)

A :class:`Pending` solve is read back when asked, once:

>>> on = solver.on([Mesh.uniform(2, 2)], Tolerance(1e-6), Radau, pending=True)
>>> pending = on(problem, Collocation())
>>> pending.objective == pending.read().solution.objective_value, pending.read() is pending.read()
(True, True)
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from judo.interesso import solvers
from judo.interesso.assessment.accuracy import PhaseAccuracy
from judo.interesso.assessment.tolerance import Tolerance
from judo.interesso.mesh import Mesh
from judo.interesso.points import Points
from judo.interesso.solvers import NLPSolver
from judo.interesso.solvers.nlp import NLPResult, solve_nlp
from judo.interesso.solving._readout import read_out, usable
from judo.interesso.solving.built import Built
from judo.interesso.transcription.duals import start_duals
from judo.interesso.transcription.grid import Grid
from judo.interesso.transcription.periodic import unwrap_angles
from judo.interesso.transcription.readback import objective_at
from judo.interesso.transcription.transcribe import NLP, Transcription, transcribe
from judo.interface.problem import Problem
from judo.interface.solution import Solution
from judo.interface.status import TerminationStatus

if TYPE_CHECKING:
    from judo.interesso.methods.discretisation import Discretisation

__all__ = ["Cost", "MeshSolve", "MeshSolver", "OnMesh", "Pending", "SolverSettings", "usable"]


@dataclass(frozen=True)
class Cost:
    """What NLP solves cost: build and solve seconds, and the solver's iterations.

    >>> from judo.interesso.solving.meshsolve import Cost
    >>> (Cost(1.0, 2.0, 3) + Cost(0.5, 0.5, 1)).iterations
    4
    """

    build: float = 0.0
    solve: float = 0.0
    iterations: int = 0

    def __add__(self, other: Cost) -> Cost:
        return Cost(
            self.build + other.build, self.solve + other.solve, self.iterations + other.iterations
        )


@dataclass(frozen=True)
class MeshSolve:
    """The result of one NLP solve on one mesh.

    Attributes:
        solution: the user's results read back from the NLP's point.
        accuracy: each phase's assessed errors, interval by interval.
        transcription: the inverse mapping of the NLP solved.
        z: the NLP's point.
        size: the NLP's numbers of variables and constraints.
        meshes: each phase's mesh, with its free boundaries where the NLP moved them.
        lam_z: the multipliers of the NLP variables' bounds (positive where an upper bound
            is active), or None.
        lam_g: the multipliers of the NLP's rows, or None.
        built: the NLP and its solver, to solve again with new parameters (a plain solve's).
        cost: what this NLP solve cost.
        family: the point family it was solved on.
        checked: the NLP of the check that confirmed it, kept as ``built`` is.

    See the module's example; what a solve on a mesh returns:

    >>> import dataclasses
    >>> from judo.interesso.solving.meshsolve import MeshSolve
    >>> [field.name for field in dataclasses.fields(MeshSolve)][:3]
    ['solution', 'accuracy', 'transcription']
    """

    solution: Solution
    accuracy: list[PhaseAccuracy]
    transcription: Transcription
    z: np.ndarray
    size: tuple[int, int]
    meshes: list[Mesh] = field(default_factory=list)
    lam_z: np.ndarray | None = None
    built: Built | None = None  # the NLP and its solver, to solve again with new parameters
    cost: Cost = field(default_factory=lambda: Cost())  # of this NLP solve alone
    family: type[Points] | None = None  # the point family it was solved on
    # The NLP of the check that confirmed this solve (refinement.check), to check a re-solve
    # with new parameters without building it again.
    checked: Built | None = None
    lam_g: np.ndarray | None = None

    @property
    def status(self) -> TerminationStatus:
        """The NLP solver's termination status."""
        return self.solution.termination_status

    @property
    def usable(self) -> bool:
        """Whether the point can be assessed and refined from (see :func:`usable`)."""
        return usable(self.status)

    @property
    def max_error(self) -> float:
        """The largest assessed error of any phase (0 for none)."""
        return max((phase.max_error for phase in self.accuracy), default=0.0)


@dataclass
class Pending:
    """A solve on a mesh with its NLP solved and its point not yet read back: the status, the
    objective, the NLP (``built``) and the cost at once; the solution, its assessed accuracy
    and multipliers (the :class:`MeshSolve`) when first :meth:`read`. The certificate's check
    decides on the objective and reads its solve only where refinement goes on from it
    (:mod:`judo.interesso.refinement.check`).

    See the module's example; what a pending solve holds:

    >>> import dataclasses
    >>> from judo.interesso.solving.meshsolve import Pending
    >>> [field.name for field in dataclasses.fields(Pending)]
    ['status', 'objective', 'built', 'cost', 'reading']
    """

    status: TerminationStatus
    objective: float  # the user's objective at the point (nan where the NLP gave none)
    built: Built | None
    cost: Cost
    reading: _Reading | MeshSolve  # the MeshSolve once read

    @classmethod
    def of(cls, solved: MeshSolve) -> Pending:
        """A solve already read, as a Pending."""
        objective = solved.solution.objective_value
        return cls(solved.status, objective, solved.built, solved.cost, solved)

    @property
    def usable(self) -> bool:
        """Whether the point can be assessed and refined from (see :func:`usable`)."""
        return usable(self.status)

    def read(self) -> MeshSolve:
        """The solve read back and assessed (the first call reads it)."""
        if isinstance(self.reading, _Reading):
            self.reading = self.reading.read(self.built, self.cost)
        return self.reading


@dataclass(frozen=True)
class _Reading:
    """What a :class:`Pending` solve is read back from."""

    problem: Problem
    method: Discretisation
    tolerance: Tolerance
    family: type[Points]
    nlp: NLP
    transcription: Transcription
    result: NLPResult
    meshes: list[Mesh]  # as solved

    @property
    def objective(self) -> float:
        """The user's objective at the point, as ``read_solution`` reads it."""
        return float(objective_at(self.transcription, self.result))

    def read(self, built: Built | None, cost: Cost) -> MeshSolve:
        """The :class:`MeshSolve`, with ``built`` and ``cost``."""
        nlp, transcription, result = self.nlp, self.transcription, self.result
        solution, accuracy = read_out(
            self.problem, nlp, transcription, result, self.method, self.tolerance, self.meshes
        )
        size = (nlp.z.numel(), nlp.g.numel())
        lam_z, lam_g = (
            None if m is None else np.asarray(m, float) for m in (result.lam_z, result.lam_g)
        )
        meshes, family = self.meshes, self.family
        return MeshSolve(
            solution, accuracy, transcription, result.z, size, meshes, lam_z, built, cost, family,
            lam_g=lam_g,
        )  # fmt: skip


@dataclass(frozen=True)
class SolverSettings:
    """How every NLP of a solve is built and solved (the ``Optimizer``'s options).

    >>> from judo.interesso.solving.meshsolve import SolverSettings
    >>> SolverSettings(options={"max_iter": 50}).solver
    'ipopt'
    """

    solver: str | NLPSolver = "ipopt"
    options: Mapping[str, Any] = field(default_factory=dict)
    scaling: bool = True
    expand: bool = False
    verbose: bool = False

    @property
    def nlp_solver(self) -> NLPSolver:
        """The NLP solver, by its name or as given (:func:`judo.interesso.solvers.solver`)."""
        return solvers.solver(self.solver)


@dataclass(frozen=True)
class MeshSolver:
    """The one way the NLP solves of an ``optimize`` call are made, from settings that do not
    change during it (the family, tolerance and meshes of each solve are its arguments).

    >>> from judo.interesso.solving.meshsolve import MeshSolver, SolverSettings
    >>> from judo.interesso.assessment.tolerance import Tolerance
    >>> solver = MeshSolver(SolverSettings())
    >>> tighter = solver.tightened(Tolerance(1e-6))
    >>> solver.nlp_options(Tolerance(1e-6))["tol"], solver.nlp_options(tighter)["tol"]
    (1e-08, 1e-10)
    """

    settings: SolverSettings

    def on(
        self,
        meshes: list[Mesh],
        tolerance: Tolerance,
        family: type[Points],
        reuse: Built | None = None,
        options: Mapping[str, Any] | None = None,
        duals: MeshSolve | None = None,
        *,
        pending: bool = False,
    ) -> OnMesh:
        """The solves on ``meshes``, as a method's scheme calls them; ``reuse``: an NLP built
        before, for the first of them if it is the same; ``options``: solver options for
        these solves beyond the optimizer's; ``duals``: a solve whose multipliers start the
        first of them, if warm; ``pending``: each returned as :class:`Pending`, not read."""
        firsts = ([reuse] if reuse else [], [duals] if duals else [])
        options = dict(options or {})
        return OnMesh(self, list(meshes), tolerance, family, options, [], *firsts, pending)

    def nlp_options(self, tolerance: Tolerance) -> dict[str, Any]:
        """The solver options: the user's, over what the NLP solver takes from the tolerance,
        the scaling and verbosity (:meth:`NLPSolver.options
        <judo.interesso.solvers.base.NLPSolver.options>`)."""
        settings = self.settings
        return settings.nlp_solver.options(
            settings.options,
            tolerance.nlp_tol(),
            scaled=settings.scaling,
            verbose=settings.verbose,
        )

    @property
    def tolerance_name(self) -> str:
        """The NLP solver's tolerance as the notes name it (``"IPOPT's tol"``)."""
        return self.settings.nlp_solver.tolerance_name

    def tightened(self, tolerance: Tolerance) -> Tolerance | None:
        """``tolerance`` with the NLP solver's tolerance 100 times tighter, if it is judo's to
        set and not yet at 1e-12; else None."""
        nlp_solver = self.settings.nlp_solver
        if not nlp_solver.takes_tolerance or nlp_solver.tolerance_given(self.settings.options):
            return None
        return tolerance.tighter()

    def _options(
        self, tolerance: Tolerance, extra: Mapping[str, Any] | None, warm: bool, dual: bool
    ) -> dict[str, Any]:
        """A solve's options: the solver's for the tolerance and the user's, ``extra``, a start
        from carried multipliers' (``dual``: ``near_options``, ``dual_options``), a warm one's."""
        nlp_solver = self.settings.nlp_solver
        options = {**self.nlp_options(tolerance), **(extra or {})}
        if dual:
            user = self.settings.options
            near = nlp_solver.near_options(user, tolerance.nlp_tol())
            options = {**options, **near, **nlp_solver.dual_options(user)}
        if warm:
            options = {**nlp_solver.options({}, warm=True), **options}
        return options

    def pending(
        self,
        problem: Problem,
        meshes: list[Mesh],
        method: Discretisation,
        *,
        tolerance: Tolerance,
        family: type[Points],
        data: object = None,
        warm: bool = False,
        extra_options: Mapping[str, Any] | None = None,
        reuse: Built | None = None,
        duals: MeshSolve | None = None,
    ) -> Pending:
        """Transcribe ``problem`` on ``meshes`` with ``method`` and solve: the solve with its
        read-back and assessment pending (:meth:`Pending.read`; :meth:`solve` reads at once).

        ``warm``: the guesses are a solution on an earlier mesh, and a solver with a
        ``warm_barrier`` starts with a small barrier (keeping it near that point instead of
        pushing it to the centre of the feasible set). ``data`` is the method's scheme's, for
        the method alone. ``reuse``: an NLP built before, solved again if it is this one, from
        its last point. ``duals``: a solve on other meshes whose multipliers, carried, start
        a warm solve of a new NLP (:mod:`judo.interesso.transcription.duals`).
        """
        started = time.perf_counter()
        scaling = self.settings.scaling
        plain = data is None  # a step with data (residual bounds) is not solved again
        reused = reuse if reuse is not None and plain else None
        nlp, transcription, function = _nlp_of(
            problem, meshes, method, family, data, reused, scaling
        )
        dual = warm and function is None and self.settings.nlp_solver.warm_duals
        dual = dual and _start_duals(nlp, transcription, duals, method)
        transcribed = time.perf_counter()
        settings = self.settings
        structure = settings.nlp_solver.problem_options(settings.options, problem)
        options = {**structure, **self._options(tolerance, extra_options, warm, dual)}
        result = solve_nlp(
            nlp, settings.solver, options, settings.expand, settings.verbose, function
        )
        solved_meshes = _solved_meshes(transcription, result.z, family)
        unwrap_angles(problem, transcription, result)
        cost = Cost(
            (transcribed - started) + result.build_time, result.solve_time, result.iterations
        )
        built = Built(method, family, list(meshes), nlp, transcription, result.function, result.z)
        read = _Reading(
            problem, method, tolerance, family, nlp, transcription, result, solved_meshes
        )
        return Pending(result.status, read.objective, built if plain else None, cost, read)

    def solve(
        self, problem: Problem, meshes: list[Mesh], method: Discretisation, **arguments: Any
    ) -> MeshSolve:
        """Transcribe ``problem`` on ``meshes`` with ``method``, solve, read back and assess
        (the keyword ``arguments`` are :meth:`pending`'s)."""
        return self.pending(problem, meshes, method, **arguments).read()


def _start_duals(
    nlp: NLP, transcription: Transcription, duals: MeshSolve | None, method: Discretisation
) -> bool:
    """Start ``nlp`` (transcribed with ``method``) from the multipliers of the solve
    ``duals``, as costates where both are collocation's; whether it did (it has some)."""
    from judo.interesso.methods.collocation import Collocation  # (methods import this)

    if duals is None or duals.lam_g is None:
        return False
    before = duals.built.method if duals.built is not None else None
    costates = isinstance(method, Collocation) and isinstance(before, Collocation)
    return start_duals(nlp, transcription, duals.transcription, duals.lam_g, duals.lam_z, costates)


def _nlp_of(
    problem: Problem,
    meshes: list[Mesh],
    method: Discretisation,
    family: type[Points],
    data: object,
    reuse: Built | None,
    scaling: bool,
) -> tuple[NLP, Transcription, Any]:
    """The NLP to solve, its transcription and its built solver function (or None): the one
    ``reuse`` holds, from its last point with the parameters' new values, if it is this one;
    else a new transcription."""
    if reuse is not None and reuse.matches(method, family, meshes):
        nlp, transcription = reuse.nlp, reuse.transcription
        nlp.z0 = np.array(reuse.z, dtype=float)
        nlp.lam_z0 = nlp.lam_g0 = None
        for index, column in transcription.parameter_columns(problem).items():
            value = problem.variables[index].lower
            nlp.lbz[column] = nlp.ubz[column] = nlp.z0[column] = value
        return nlp, transcription, reuse.function
    nlp, transcription = transcribe(problem, meshes, scaling, method, data, family)
    return nlp, transcription, None


def _solved_meshes(transcription: Transcription, z: Any, family: type[Points]) -> list[Mesh]:
    """Each phase's mesh as solved (the NLP may move its free boundaries), its grid renewed
    where it moved."""
    solved_meshes = [phase.solved_mesh(z) for phase in transcription.phases]
    for phase, mesh in zip(transcription.phases, solved_meshes):
        if mesh is not phase.grid.mesh:  # the NLP moved its free boundaries
            phase.grid = Grid(mesh, family)
    return solved_meshes


@dataclass(frozen=True)
class OnMesh:
    """The solves on one refinement iteration's meshes, family and tolerance: what a method's
    scheme calls, once or several times. Each solve's cost is added to ``costs``, which the
    refinement sums; ``reuse`` holds an NLP built before, and ``duals`` a solve to start the
    multipliers from, each offered to the first solve only.

    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.solving.meshsolve import MeshSolver, SolverSettings
    >>> from judo.interesso.points import Radau
    >>> from judo.interesso.assessment.tolerance import Tolerance
    >>> on = MeshSolver(SolverSettings()).on([Mesh.uniform(2, 2)], Tolerance(1e-6), Radau)
    >>> on.tolerance.value, on.meshes[0].intervals
    (1e-06, 2)
    """

    solver: MeshSolver
    meshes: list[Mesh]
    tolerance: Tolerance
    family: type[Points]
    options: Mapping[str, Any] = field(default_factory=dict)
    costs: list[Cost] = field(default_factory=list)
    reuse: list[Built] = field(default_factory=list)
    duals: list[MeshSolve] = field(default_factory=list)
    pending: bool = False  # each solve returned as a Pending, not read back

    @property
    def cost(self) -> Cost:
        """What the solves made so far cost."""
        return sum(self.costs, Cost())

    def __call__(
        self,
        problem: Problem,
        method: Discretisation,
        *,
        data: object = None,
        warm: bool = False,
    ) -> MeshSolve | Pending:
        """One solve of ``problem`` on these meshes (see :meth:`MeshSolver.solve`), a
        :class:`Pending` one if ``pending``."""
        reuse = self.reuse.pop() if self.reuse else None
        duals = self.duals.pop() if self.duals else None
        solve = self.solver.pending if self.pending else self.solver.solve
        solved = solve(
            problem,
            self.meshes,
            method,
            tolerance=self.tolerance,
            family=self.family,
            data=data,
            warm=warm,
            extra_options=self.options,
            reuse=reuse,
            duals=duals,
        )
        self.costs.append(solved.cost)
        return solved
