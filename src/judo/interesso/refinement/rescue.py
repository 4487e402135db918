"""What an expert tries when the first solve fails from the user's guess.

Or when it lands on a spurious point (controls oscillating between the nodes, which the NLP's
quadrature does not see): another point family, IPOPT's adaptive barrier, a coarser mesh
first; the first that works, and is more accurate, starts the solve on the user's mesh and
family again, always by the user's method. The refinement loop asks :class:`Rescue` after a
first solve that is not :func:`~judo.interesso.meshsolve.usable`, or is
:func:`~judo.interesso.accuracy.spurious`.

>>> from judo.interesso.refinement.rescue import NOT_RESCUED
>>> sorted(status.name for status in NOT_RESCUED)
['INTERRUPTED', 'INVALID_MODEL', 'INVALID_OPTION', 'TIME_LIMIT']
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

from judo.interesso.accuracy import spurious
from judo.interesso.mesh import Mesh
from judo.interesso.meshsolve import Cost, MeshSolve
from judo.interesso.points import Gauss, Points, RadauIIA
from judo.interesso.refinement.context import Loop
from judo.interesso.refinement.state import Decision, Entry, LoopState
from judo.interesso.starts import warm_started
from judo.interface.status import TerminationStatus

__all__ = ["NOT_RESCUED", "Rescue"]

# Statuses that nothing another start or family would change.
NOT_RESCUED = frozenset(
    {
        TerminationStatus.INTERRUPTED,
        TerminationStatus.TIME_LIMIT,
        TerminationStatus.INVALID_MODEL,
        TerminationStatus.INVALID_OPTION,
    }
)


class _Attempt(NamedTuple):
    """One way to rescue a first solve: its name, meshes, family and extra solver options."""

    label: str
    meshes: tuple[Mesh, ...]
    family: type[Points]
    options: dict[str, object]


class Rescue:
    """The policy after the first solve: if it failed (or is spurious), the first attempt that
    solves the user's meshes more accurately, by the user's method, replaces it (with a note
    of what was tried either way). An attempt on the user's mesh in another family that the
    user's family cannot follow moves the rest of the solve to that family.

    A first solve that was interrupted is not rescued:

    >>> from types import SimpleNamespace
    >>> from judo.interesso.refinement.rescue import Rescue
    >>> from judo.interface.status import TerminationStatus
    >>> failed = SimpleNamespace(status=TerminationStatus.INTERRUPTED, usable=False)
    >>> Rescue().after(failed, SimpleNamespace(iteration=0), None) is None
    True
    """

    def after(
        self, solved: MeshSolve, state: LoopState, loop: Loop, record: Sequence[Entry] = ()
    ) -> Decision | None:
        """The rescue's decision, or None where the first solve stands."""
        if state.iteration != 0 or solved.status in NOT_RESCUED:
            return None
        if solved.usable and not spurious(solved.accuracy):
            return None
        return _rescued(solved, state, loop)


def _attempts(state: LoopState, loop: Loop) -> list[_Attempt]:
    """Another family, the NLP solver's adaptive barrier (if it has one) and a coarser first
    mesh."""
    family = state.family
    other = Gauss if family is not Gauss else RadauIIA
    coarse = tuple(Mesh.uniform(max(2, m.intervals // 2), max(m.degrees)) for m in state.meshes)
    nlp_solver = loop.solver.settings.nlp_solver
    attempts = [
        _Attempt(f"{state.method.describe()} on {other.__name__} points", state.meshes, other, {}),
        _Attempt(
            nlp_solver.adaptive_name, state.meshes, family, nlp_solver.options({}, adaptive=True)
        ),
        _Attempt("a coarser first mesh", coarse, family, {}),
    ]
    if not nlp_solver.adaptive_barrier:
        del attempts[1]  # the NLP solver has no adaptive barrier
    return attempts


def _rescued(failed: MeshSolve, state: LoopState, loop: Loop) -> Decision:
    """The rescue of a failed first solve: each attempt from the user's guesses, then the
    user's mesh and family from it."""
    problem = loop.problem
    before = failed.max_error if failed.usable else math.inf
    described = _described(failed)
    tried: list[str] = []
    cost = Cost()
    for attempt in _attempts(state, loop):
        first, spent = loop.solve(
            state,
            meshes=attempt.meshes,
            family=attempt.family,
            start=problem,
            warm=False,
            options=attempt.options,
        )
        cost += spent
        tried.append(f"{attempt.label}: {first.status}")
        if not first.usable:
            continue
        again, spent = loop.solve(state, start=warm_started(problem, first.solution), warm=True)
        cost += spent
        tried[-1] += f", then the given mesh from it: {again.status}"
        same_mesh = attempt.meshes is state.meshes
        rescued = f"the first solve ended {described}; rescued by " + "; ".join(tried)
        if (
            again.usable
            and again.max_error < before
            and not (same_mesh and first.max_error < again.max_error)
        ):
            return Decision(state, again, cost, (rescued,))
        if same_mesh and first.max_error < before:
            # The other family solves the given mesh, and its own family does not (or less
            # accurately, as where controls oscillate between Radau or Lobatto nodes unseen by
            # their quadrature): the refinement goes on in this family.
            note = rescued + f"; the solve continues on {attempt.family.__name__} points"
            return Decision(state.replace(family=attempt.family), first, cost, (note,))
    note = f"the first solve ended {described}; also tried " + "; ".join(tried)
    return Decision(state, None, cost, (note,))


def _described(failed: MeshSolve) -> str:
    """The failed first solve's status, and for a usable one why it was not trusted."""
    if not failed.usable:
        return str(failed.status)
    accuracy = failed.solution.accuracy
    integral = accuracy.errors["integral"] if accuracy is not None else math.nan
    return (
        f"{failed.status} with its integrals {integral:.1e} off a finer rule (controls "
        "oscillating between the nodes?)"
    )
