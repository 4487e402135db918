"""What an expert tries when the first solve fails from the user's guess.

Or when it lands on a spurious point (controls oscillating between the nodes, which the NLP's
quadrature does not see): another point family, IPOPT's adaptive barrier, a coarser mesh
first; the first that works, and is more accurate, starts the solve on the user's mesh and
family again. The optimizer calls :func:`rescue` after a first solve that is not
:func:`~judo.interesso.meshsolve.usable`, or is :func:`~judo.interesso.accuracy.spurious`.

>>> from judo.interesso.rescue import NOT_RESCUED
>>> sorted(status.name for status in NOT_RESCUED)
['INTERRUPTED', 'INVALID_MODEL', 'INVALID_OPTION', 'TIME_LIMIT']
"""

from __future__ import annotations

import math
from typing import NamedTuple

from judo.interesso.mesh import Mesh
from judo.interesso.meshsolve import MeshSolve, MeshSolver
from judo.interesso.methods import Collocation, Method
from judo.interesso.points import Gauss, Points, RadauIIA
from judo.interesso.starts import warm_started
from judo.interface.problem import Problem
from judo.interface.status import TerminationStatus

__all__ = ["NOT_RESCUED", "rescue"]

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
    """One way to rescue a first solve: its name, meshes, family and extra NLP solver options."""

    label: str
    meshes: list[Mesh]
    family: type[Points]
    options: dict[str, object]


def rescue(
    problem: Problem,
    meshes: list[Mesh],
    solver: MeshSolver,
    method: Method,
    failed: MeshSolve,
    notes: list[str],
) -> MeshSolve | None:
    """The first attempt that solves the user's meshes more accurately than ``failed``, or
    None (with a note of what was tried either way). An attempt on the user's mesh in another
    family that the user's family cannot follow moves the rest of the solve to that family
    (``solver.family``).

    A first solve that was interrupted is not rescued:

    >>> from types import SimpleNamespace
    >>> from judo.interesso.rescue import rescue
    >>> from judo.interface.status import TerminationStatus
    >>> notes = []
    >>> failed = SimpleNamespace(status=TerminationStatus.INTERRUPTED)
    >>> rescue(None, [], None, None, failed, notes) is None, notes
    (True, [])
    """
    status = failed.status
    if status in NOT_RESCUED:
        return None
    before = failed.max_error if failed.usable else math.inf
    described = _described(failed)
    family = solver.family
    other = Gauss if family is not Gauss else RadauIIA
    coarse = [Mesh.uniform(max(2, m.intervals // 2), max(m.degrees)) for m in meshes]
    nlp_solver = solver.settings.nlp_solver
    attempts = [
        _Attempt(f"collocation on {other.__name__} points", meshes, other, {}),
        _Attempt(nlp_solver.adaptive_name, meshes, family, nlp_solver.options({}, adaptive=True)),
        _Attempt("a coarser first mesh", coarse, family, {}),
    ]
    if not nlp_solver.adaptive_barrier:
        del attempts[1]  # the NLP solver has no adaptive barrier
    tried = []
    for attempt in attempts:
        first = solver.solve(
            problem,
            attempt.meshes,
            Collocation(),
            family=attempt.family,
            extra_options=attempt.options,
        )
        tried.append(f"{attempt.label}: {first.status}")
        if not first.usable:
            continue
        again = method.solve_on_mesh(
            warm_started(problem, first.solution), solver.on(meshes), warm=True
        )
        tried[-1] += f", then the given mesh from it: {again.status}"
        same_mesh = attempt.meshes is meshes
        rescued = f"the first solve ended {described}; rescued by " + "; ".join(tried)
        if (
            again.usable
            and again.max_error < before
            and not (same_mesh and first.max_error < again.max_error)
        ):
            notes.append(rescued)
            return again
        if same_mesh and first.max_error < before:
            # The other family solves the given mesh, and its own family does not (or less
            # accurately, as where controls oscillate between Radau or Lobatto nodes unseen by
            # their quadrature): the refinement goes on in this family.
            solver.family = attempt.family
            notes.append(rescued + f"; the solve continues on {attempt.family.__name__} points")
            return first
    notes.append(f"the first solve ended {described}; also tried " + "; ".join(tried))
    return None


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
