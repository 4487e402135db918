"""The final :class:`~judo.interface.solution.Solution` of a refinement, built once from the
solve the loop chose and its record: statuses, switches, notes and totals.

>>> from judo.interesso.refinement.finish import finished
>>> finished.__name__
'finished'
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

from judo.interesso.assessment.accuracy import advice, with_error
from judo.interesso.refinement.context import Loop
from judo.interesso.refinement.driver import Record
from judo.interesso.refinement.state import Entry
from judo.interesso.solving.meshsolve import MeshSolve, usable
from judo.interesso.switching.junctions import switches_of
from judo.interesso.switching.switch_mesh import at_free_boundaries
from judo.interesso.transcription.switch_points import moves_knots
from judo.interface.solution import Solution
from judo.interface.status import TerminationStatus

__all__ = ["best", "finished"]


def best(entries: Sequence[Entry]) -> Entry | None:
    """The best usable solve of a record: a LOCALLY_SOLVED point before an ALMOST one, then
    the smaller error (the later of equals); None if none is usable.

    >>> from judo.interesso.refinement.finish import best
    >>> best([]) is None
    True
    """
    chosen: Entry | None = None
    for entry in entries:
        if entry.solved.usable and (chosen is None or _better(entry, chosen)):
            chosen = entry
    return chosen


def _met(entry: Entry) -> bool:
    accuracy = entry.solved.solution.accuracy
    return bool(
        entry.solved.usable
        and entry.solved.solution.termination_status.is_success
        and accuracy is not None
        and accuracy.met
    )


def _unconfirmed(loop: Loop, record: Record, entry: Entry) -> bool:
    """Whether ``entry`` met the tolerance on its own accuracy while the loop checks met
    solves on halved meshes, and no such check was counted in it."""
    accuracy = entry.solved.solution.accuracy
    refines = record.state is not None and record.state.tolerance.refines
    return bool(
        loop.check
        and refines
        and _met(entry)
        and accuracy is not None
        and "check" not in accuracy.errors
    )


def _better(entry: Entry, other: Entry) -> bool:
    solution, best_solution = entry.solved.solution, other.solved.solution
    rank = solution.termination_status.is_success
    if rank != best_solution.termination_status.is_success:
        return rank
    return solution.accuracy.max_error <= best_solution.accuracy.max_error  # type: ignore[union-attr]


def finished(loop: Loop, record: Record, solver: str) -> tuple[Solution, MeshSolve]:
    """The final solution, and the solve it was read from (whose NLPs, ``built`` and
    ``checked``, solve again with new parameter values): the best solve of the record, named
    by the family and method that solved it (``solver``: the NLP solver's name), its status
    OTHER_LIMIT where the NLP was solved but the tolerance not met."""
    last = record.entries[-1]
    # A met last solve is the one the loop stopped on (the check's, finer than the solve it
    # confirmed); otherwise the best of the record.
    chosen = last if _met(last) else best(record.entries) or last
    notes = list(record.notes)
    solution = chosen.solved.solution
    if chosen is not last:
        notes.append(
            f"the last refinement ended {last.solved.solution.termination_status}; these "
            "results are those of the most accurate earlier solve"
        )
        if _unconfirmed(loop, record, chosen):
            # Met on its own mesh, but the loop went on from it before a check on halved
            # meshes confirmed it (a penalised solve, solved again without its penalty,
            # whose check then disagreed): measured certified 7.5e-6 off a speed limit's
            # optimum in a state unit of 100.
            solution = dataclasses.replace(
                solution,
                accuracy=with_error(
                    solution.accuracy,  # type: ignore[arg-type]
                    "check",
                    math.inf,
                    "no check on halved meshes confirmed it",
                ),
            )
            notes.append(
                "that solve met the tolerance on its own mesh, but no check on halved "
                "meshes confirmed it: not met"
            )
    switches = switches_of(loop.problem, solution)
    grids = [phase_map.grid for phase_map in last.solved.transcription.phases]
    if chosen is last and all(moves_knots(last.method, grid) for grid in grids):
        # A switch at a free boundary is where the NLP put it.
        for p, mesh in enumerate(last.solved.meshes):
            t0, tf = solution.phase_initial[p], solution.phase_final[p]
            switches = at_free_boundaries(switches, mesh, p, t0, tf)
    notes.extend(f"switch {switch}" for switch in switches)
    status = solution.termination_status
    accuracy = solution.accuracy
    steps = [entry.step for entry in record.entries]
    if accuracy is not None and accuracy.met is False and usable(status):
        # The NLP was solved, but the discretisation is not as accurate as asked: an
        # answer that must not look like a success.
        status = TerminationStatus.OTHER_LIMIT
        over = accuracy.describe_errors(over=True)
        notes.append(
            f"the assessed accuracy {accuracy.max_error:.1e} does not meet the tolerance "
            f"{accuracy.tolerance:g} after {len(steps) - 1} refinements (over: {over}; "
            f"largest for {accuracy.worst}); {advice(accuracy)}"
        )
    summary = dataclasses.replace(
        solution.summary,
        solver=f"interesso ({_points(loop, chosen)}, {chosen.method.describe()}, {solver})",
        build_time=record.cost.build,
        solve_time=record.cost.solve,
        iterations=record.cost.iterations,
        refinement=steps if record.state is not None and record.state.tolerance.refines else [],
        notes=[*solution.summary.notes, *notes],
    )
    final = dataclasses.replace(
        solution, termination_status=status, switches=switches, summary=summary
    )
    return final, chosen.solved


def _points(loop: Loop, entry: Entry) -> str:
    """The point family and degree the entry was solved on, as the user writes them."""
    user, family = loop.user_points, entry.solved.family
    if user is None or family is None or family is type(user):
        return repr(user)
    return repr(family(user.degree))
