"""What every policy of the refinement loop reads and does not change: the problem, the NLP
solver, the user's method and refinement strategy; and the one way the loop solves.

>>> from judo.interesso.refinement.context import Loop
>>> [name for name in Loop.__dataclass_fields__][:3]
['problem', 'solver', 'user_method']
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from judo.interesso.mesh import Mesh
from judo.interesso.methods.base import Method
from judo.interesso.methods.scheme import OneSolve
from judo.interesso.points import Points
from judo.interesso.refinement.ph import MANY_STATES, Refinement
from judo.interesso.refinement.state import LoopState
from judo.interesso.solving import progress
from judo.interesso.solving.meshsolve import Built, Cost, MeshSolve, MeshSolver, Pending
from judo.interface.problem import Problem

__all__ = ["Loop", "guarded_intervals"]


@dataclass(frozen=True)
class Loop:
    """The refinement loop's fixed context.

    Attributes:
        problem: the user's problem (with the user's guesses).
        solver: the NLP solves' maker.
        user_method: the optimizer's method, as the user gave it.
        refinement: where a next mesh is split or raised.
        max_refinements: the number of refined solves.
        extension: how many more refined solves it may make while the error falls towards
            the tolerance (:mod:`~judo.interesso.refinement.budget`; the default's 5, none
            where the user gave ``max_refinements``).
        points: the times (normalised) of ``x.at`` terms, by phase: boundaries on every mesh.
        user_points: the user's point family and degree, as the summary names it.
        check: whether a met solve is checked on halved meshes before the loop stops
            (:class:`~judo.interesso.refinement.check.Check`).
        check_reuse: the check's NLP of the last solve, for a re-solve with new parameters.
    """

    problem: Problem
    solver: MeshSolver
    user_method: Method
    refinement: Refinement
    max_refinements: int
    extension: int = 0
    points: Mapping[int, tuple[float, ...]] = field(default_factory=dict)
    user_points: Points | None = None
    check: bool = True
    check_reuse: Built | None = None

    def solve(
        self,
        state: LoopState,
        *,
        meshes: list[Mesh] | tuple[Mesh, ...] | None = None,
        family: type[Points] | None = None,
        start: Problem | None = None,
        warm: bool | None = None,
        options: Mapping[str, Any] | None = None,
        reuse: Built | None = None,
        duals: MeshSolve | None = None,
    ) -> tuple[MeshSolve, Cost]:
        """The method's solve(s) on the state's meshes (or those given), with what they cost;
        ``duals``: a solve whose multipliers start the first, if warm (the check's)."""
        arguments = (meshes, family, start, warm, options, reuse, duals)
        return self._solve(state, False, *arguments)

    def pending(
        self,
        state: LoopState,
        *,
        family: type[Points] | None = None,
        start: Problem | None = None,
        warm: bool | None = None,
        options: Mapping[str, Any] | None = None,
        reuse: Built | None = None,
        duals: MeshSolve | None = None,
    ) -> tuple[Pending, Cost]:
        """As :meth:`solve`, the solve's read-back and assessment left until asked
        (:class:`~judo.interesso.solving.meshsolve.Pending`) where the method makes one plain
        solve a mesh (``OneSolve``); another scheme's solves are read, as it reads them."""
        one = type(state.method.scheme) is OneSolve
        solved, cost = self._solve(state, one, None, family, start, warm, options, reuse, duals)
        return (solved if one else Pending.of(solved)), cost

    def _solve(
        self,
        state: LoopState,
        pending: bool,
        meshes: list[Mesh] | tuple[Mesh, ...] | None,
        family: type[Points] | None,
        start: Problem | None,
        warm: bool | None,
        options: Mapping[str, Any] | None,
        reuse: Built | None,
        duals: MeshSolve | None,
    ) -> tuple[Any, Cost]:
        """The solve(s) of :meth:`solve`, each a Pending one if ``pending``."""
        on = self.solver.on(
            list(state.meshes if meshes is None else meshes),
            state.tolerance,
            state.family if family is None else family,
            reuse,
            options,
            duals,
            pending=pending,
        )
        solved = state.method.solve_on_mesh(
            state.start if start is None else start, on, state.warm if warm is None else warm
        )
        return solved, on.cost

    def near_options(self, state: LoopState) -> dict[str, Any]:
        """The NLP solver's options for a solve of ``state`` that starts near a solution of
        the same NLP on other meshes (its ``near_linear_options``): for a method of one plain
        solve a mesh, not for the residual methods, whose steps' NLPs are not the one solved
        at their start (with them, the alternating method's residual step converged to a final
        time 25 tolerances off, where without them it ended short and its collocation step's
        exact solve stood: tests/interesso/test_costates.py), nor for a problem with a
        many-state phase."""
        if not isinstance(state.method.scheme, OneSolve):
            return {}
        # Nor on a many-state phase, where MUMPS scales rows and columns (solvers/ipopt.py,
        # states_options): there the matching pays (heat_bounded_boundary at 30 states: 8.75 s
        # of CPU with it, 16.1 s without, the check 4.1 s against 10.5 s).
        if self.problem.most_states() >= MANY_STATES:
            return {}
        settings = self.solver.settings
        return settings.nlp_solver.near_linear_options(settings.options)

    def new_guards_options(self, state: LoopState, before: Sequence[Mesh]) -> dict[str, Any]:
        """The NLP solver's options for a warm solve of ``state`` from the carried multipliers
        of a solve on the meshes ``before`` (its ``new_guards_options``), where the state's
        meshes guard more intervals than those (:func:`guarded_intervals`): the new guards'
        rows start violated and without multipliers. The driver asks only after a solve
        within ``FAR`` tolerances (from farther, moon_lander at Lobatto(4) went from PASS to
        OTHER_LIMIT: solvers/ipopt.py, NEW_GUARDS_BARRIER).

        >>> from types import SimpleNamespace
        >>> from judo.interesso.mesh import Mesh
        >>> from judo.interesso.refinement.context import Loop
        >>> from judo.interesso.solving.meshsolve import MeshSolver, SolverSettings
        >>> loop = SimpleNamespace(solver=MeshSolver(SolverSettings()))
        >>> state = SimpleNamespace(meshes=(Mesh((0.0, 0.5, 1.0), (3, 3), guards=(1,)),))
        >>> Loop.new_guards_options(loop, state, [Mesh.uniform(2, 3)])
        {'mu_strategy': 'adaptive', 'mu_oracle': 'probing'}
        >>> Loop.new_guards_options(loop, state, state.meshes)
        {}
        """
        if guarded_intervals(state.meshes) <= guarded_intervals(before):
            return {}
        settings = self.solver.settings
        return settings.nlp_solver.new_guards_options(settings.options)

    def step(self, state: LoopState) -> None:
        """Show the refinement iteration about to be solved on the progress line."""
        intervals = sum(len(mesh.degrees) for mesh in state.meshes)
        progress.step(f"refinement {state.iteration}: {intervals} intervals")


def guarded_intervals(meshes: Sequence[Mesh]) -> int:
    """How many intervals of ``meshes`` hold a state's or a control's bounds between the nodes
    (``Mesh.guards``, ``Mesh.control_guards``), counted once for each.

    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.refinement.context import guarded_intervals
    >>> mesh = Mesh((0.0, 0.5, 1.0), (3, 3), guards=(0, 1), control_guards=(1,))
    >>> guarded_intervals([mesh])
    3
    """
    return sum(len(mesh.guards) + len(mesh.control_guards) for mesh in meshes)
