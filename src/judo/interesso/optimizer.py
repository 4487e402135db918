"""``interesso.Optimizer``: direct transcription on Legendre points, solved through CasADi.

>>> from judo.interesso import Optimizer, Radau
>>> Optimizer(points=Radau(4), intervals=20).mesh_for(0).describe()
'20 intervals, degree 4'
"""

from __future__ import annotations

import dataclasses
import difflib
import inspect
from collections.abc import Mapping
from typing import Any

from judo.interesso import _checks
from judo.interesso.assessment.tolerance import Tolerance
from judo.interesso.compilation.compile import at_points
from judo.interesso.mesh import Mesh
from judo.interesso.methods.base import Method
from judo.interesso.methods.collocation import Collocation
from judo.interesso.points import Points, RadauIIA
from judo.interesso.refinement.budget import budget
from judo.interesso.refinement.context import Loop
from judo.interesso.refinement.driver import refine
from judo.interesso.refinement.finish import finished
from judo.interesso.refinement.ph import PHRefinement, Refinement
from judo.interesso.refinement.state import LoopState
from judo.interesso.solvers import NLPSolver
from judo.interesso.solvers.nlp import check_solver_options
from judo.interesso.solving import progress
from judo.interesso.solving.meshsolve import Built, MeshSolver, SolverSettings
from judo.interface.errors import InvalidOption
from judo.interface.optimizer import AbstractOptimizer
from judo.interface.problem import Problem, structure
from judo.interface.solution import Solution

__all__ = ["Optimizer"]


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
        solver: the NLP solver: a name (``"ipopt"``, the default; ``"scipy-trust-constr"``; any
            other CasADi nlpsol plugin) or an :class:`~judo.interesso.solvers.NLPSolver`.
        solver_options: options passed through to the solver, e.g. ``{"max_iter": 500}``.
        expand: expand the NLP into CasADi's scalar graph: faster evaluations, but a build
            that costs more than it saves on the meshes of a refinement (off by default).
        tolerance: the accuracy to refine the mesh to (see
            :mod:`judo.interesso.assessment.accuracy`), or None for one solve on the given mesh.
        max_refinements: the number of refined re-solves, a hard limit; by default (None)
            10, and up to 5 more while the error is falling towards the tolerance: each
            only where the last refinement cut the error to 0.7 of the one before or less,
            to within 10 tolerances, and that rate projects it below the tolerance within
            the extension left
            (:mod:`judo.interesso.refinement.budget`). A problem whose error stalls or rises
            stops at 10.
        refinement: the refinement strategy (:class:`~judo.interesso.refinement.PHRefinement`).
        verbose: print IPOPT's own output (silent by default); the refinement iterations are
            logged to the ``judo.interesso`` logger either way.
        progress: show one updating line per mesh while IPOPT runs (its iteration, objective,
            infeasibility and the time elapsed; :mod:`judo.interesso.solving.progress`); None, the
            default, shows it in a notebook and not in scripts.
        method: how the dynamics are imposed: ``Collocation()`` (the default) or
            ``IntegratedResiduals(mode)`` (see :mod:`judo.interesso.methods`).
        check: before a solve is reported met, solve it again on its meshes with every
            interval halved (no pins, free boundaries fixed) and require the objective to
            agree within the tolerance (:mod:`judo.interesso.refinement.check`); the finer
            solve is the one reported. ``False`` saves that solve and trusts the assessment
            of one mesh.

    >>> from judo.interesso.optimizer import Optimizer
    >>> Optimizer(solver_options={"tol": 1e-10}).solver_options
    {'tol': 1e-10}
    """

    name = "interesso"

    def __new__(cls, *args: Any, **options: Any) -> Optimizer:  # noqa: D102
        # A misspelt option is refused with the nearest name, not Python's bare TypeError.
        known = [name for name in inspect.signature(cls.__init__).parameters if name != "self"]
        for option in options:
            if option not in known:
                close = difflib.get_close_matches(option, known, n=1, cutoff=0.6)
                hint = (
                    f"did you mean {close[0]}=...?"
                    if close
                    else f"if it is an IPOPT option, give solver_options={{{option!r}: ...}}"
                )
                raise InvalidOption(
                    f"interesso.Optimizer({option}=...): there is no option {option!r}; "
                    f"{hint} (the options are {', '.join(known)})"
                )
        return super().__new__(cls)

    def __init__(
        self,
        points: Points | None = None,
        intervals: int = 20,
        mesh: Mesh | dict[str, Mesh] | None = None,
        scaling: bool = True,
        solver: str | NLPSolver = "ipopt",
        solver_options: Mapping[str, Any] | None = None,
        expand: bool = False,
        tolerance: float | None = 1e-6,
        max_refinements: int | None = None,
        refinement: Refinement | None = None,
        method: Method | None = None,
        verbose: bool = False,
        progress: bool | None = None,
        check: bool = True,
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
            "Optimizer(solver=...)", solver, (str, NLPSolver), "a name such as 'ipopt'"
        )
        self.solver_options = _checks.mapping(
            "Optimizer(solver_options=...)",
            solver_options,
            "a dict of solver options such as {'max_iter': 500}",
        )
        self.expand = _checks.flag("Optimizer(expand=...)", expand)
        self.tolerance = _checks.fraction("Optimizer(tolerance=...)", tolerance, allow_none=True)
        self.max_refinements = max_refinements  # None: the default budget, which extends
        if max_refinements is not None:
            _checks.at_least("Optimizer(max_refinements=...)", max_refinements, 0)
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
        self.check = _checks.flag("Optimizer(check=...)", check)
        check_solver_options(solver, self.solver_options)  # fails here, not at optimize()
        # The last solve's NLP and solver, and its check's, by (problem, structure,
        # settings): solved again with only the problem's parameters changed, nothing is built.
        self._built: tuple[tuple, Built, Built | None] | None = None

    def __getstate__(self) -> dict:
        # What was built (CasADi solvers) stays in this process: a copy of the optimizer (a
        # batch worker's) builds its own.
        return {**self.__dict__, "_built": None}

    def mesh_for(
        self,
        phase: int,
        name: str | None = None,
        start: tuple[tuple[float, ...], tuple[int, ...]] | None = None,
    ) -> Mesh:
        """The first mesh of a phase (by index, and by name for a dict of meshes): the
        optimizer's ``mesh`` where it has one for the phase, else the restart's ``start``
        (``PhaseData.start_mesh``: the final mesh of the solve a warm start was read from),
        else ``intervals`` equal intervals.

        >>> from judo.interesso.mesh import Mesh
        >>> from judo.interesso.optimizer import Optimizer
        >>> Optimizer(mesh=Mesh((0.0, 0.3, 1.0), (3, 5))).mesh_for(0).describe()
        '2 intervals, degrees 3-5'
        >>> Optimizer(mesh={"burn": Mesh.uniform(4, 3)}).mesh_for(1, "coast").describe()
        '20 intervals, degree 4'
        >>> Optimizer().mesh_for(0, "t", ((0.0, 0.4, 1.0), (3, 6))).describe()  # a restart's
        '2 intervals, degrees 3-6'
        """
        if isinstance(self.mesh, Mesh):
            return self.mesh
        if isinstance(self.mesh, dict) and name in self.mesh:
            return self.mesh[name]
        if start is not None:
            return Mesh(*start)
        return Mesh.uniform(self.intervals, self.points.degree)

    def optimize(self, problem: Problem) -> Solution:
        """Transcribe, solve and read back ``problem``, refining the mesh to the tolerance."""
        with progress.reporting(self.progress):
            return self._optimize(problem)

    def _optimize(self, problem: Problem) -> Solution:
        settings = SolverSettings(
            self.solver, self.solver_options, self.scaling, self.expand, self.verbose
        )
        # The times of x.at(...) terms are mesh boundaries, on every mesh.
        points = at_points(problem)
        refinements, extension = budget(self.max_refinements)
        loop = Loop(
            problem,
            MeshSolver(settings),
            self.method,
            self.refinement,
            refinements,
            extension,
            points,
            self.points,
            self.check,
        )
        meshes = tuple(
            self.mesh_for(k, phase.name, phase.start_mesh).split_at(points.get(k, ()))
            for k, phase in enumerate(problem.phases)
        )
        state = LoopState(
            meshes,
            self.method,
            type(self.points),
            Tolerance(self.tolerance),
            problem,
            previous=((None, None),) * len(meshes),
        )
        # The same model solved again with only its parameters' values changed: its last
        # NLP and solver, from its last point (nothing built).
        key = (id(problem), structure(problem), settings, self.tolerance, self.check)
        cached = self._built if self._built is not None and self._built[0] == key else None
        reusable = None
        if cached is not None:
            reusable = cached[1]
            loop = dataclasses.replace(loop, check_reuse=cached[2])
            state = state.replace(meshes=tuple(reusable.meshes), method=reusable.method, warm=True)
        solution, chosen = finished(loop, refine(loop, state, reusable), self.solver)
        built = chosen.built
        self._built = None if built is None else (key, built, chosen.checked)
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
