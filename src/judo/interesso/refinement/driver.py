"""The refinement loop: solve, ask the policies, move to the state they decide, until one stops.

>>> from judo.interesso.refinement.driver import refine
>>> refine.__name__
'refine'
"""

from __future__ import annotations

import dataclasses
import itertools
import logging
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from judo.interesso.assessment.accuracy import with_objective_change
from judo.interesso.assessment.tolerance import Tolerance
from judo.interesso.mesh import Mesh
from judo.interesso.refinement.budget import further
from judo.interesso.refinement.context import Loop
from judo.interesso.refinement.policies import NEXT, SETTLE, Policy
from judo.interesso.refinement.state import Entry, LoopState
from judo.interesso.solving.meshsolve import Built, Cost, MeshSolve
from judo.interface.records import MeshRecord, RefinementStep

__all__ = ["Record", "refine"]

# Each refinement iteration is logged as one line here: logging.basicConfig(level="INFO").
LOG = logging.getLogger("judo.interesso")


@dataclass(frozen=True)
class Record:
    """What the loop did: every solve in order (:class:`~judo.interesso.refinement.state.
    Entry`), its notes, what all its NLP solves cost, and the state it ended in.

    >>> from judo.interesso.solving.meshsolve import Cost
    >>> from judo.interesso.refinement.driver import Record
    >>> Record((), (), Cost(), None).cost.iterations
    0
    """

    entries: tuple[Entry, ...]
    notes: tuple[str, ...]
    cost: Cost
    state: LoopState | None


def refine(
    loop: Loop,
    state: LoopState,
    reuse: Built | None = None,
    settle: Sequence[Policy] = SETTLE,
    then: Sequence[Policy] = NEXT,
) -> Record:
    """Solve from ``state`` and refine until a policy stops (or the refinements run out:
    :mod:`~judo.interesso.refinement.budget`); ``reuse`` is an NLP built before, for the first
    solve if it is the same."""
    entries: list[Entry] = []
    notes: list[str] = []
    cost = Cost()
    refines = state.tolerance.refines
    limits = (loop.max_refinements, loop.extension) if refines else (0, 0)
    for iteration in itertools.count():
        state = state.replace(iteration=iteration)
        loop.step(state)
        # A warm start carries the multipliers of the solve it starts from, too.
        duals = _start_of(state, entries, loop)
        near = _near_options(state, entries, loop, duals)
        solved, spent = loop.solve(
            state, reuse=reuse if iteration == 0 else None, duals=duals, options=near
        )
        cost += spent
        for policy in settle:
            decision = policy.after(solved, state, loop, entries)
            if decision is None:
                continue
            state, cost = decision.state, cost + decision.cost
            solved = decision.solved or solved
            notes.extend(decision.notes)
        # With the free boundaries where the NLP put them.
        state = state.replace(meshes=tuple(solved.meshes or state.meshes))
        if solved.usable:
            solved = _with_change(solved, state.last_objective, loop.check, state.tolerance)
            state = state.replace(last_objective=solved.solution.objective_value)
        entries.append(Entry(solved, state.method, _step(iteration, state.meshes, solved, cost)))
        _log(entries[-1].step)
        if not solved.usable:
            break
        decision = None
        for policy in then:
            decision = policy.after(solved, state, loop, entries)
            if decision is None:
                continue
            notes.extend(decision.notes)
            state, cost = decision.state, cost + decision.cost
            if decision.solved is not None:
                solved = decision.solved
                entry = Entry(solved, state.method, _step(iteration, state.meshes, solved, cost))
                if decision.append:
                    entries.append(entry)
                    _log(entry.step)
                else:
                    entries[-1] = entry
            if not decision.proceed:
                break
        if decision is None or decision.stop:
            break
        more, extended = further(entries, state.tolerance.value, iteration, limits)
        notes.extend(extended)
        if not more:
            break
    return Record(tuple(entries), tuple(notes), cost, state)


def _start_of(state: LoopState, entries: Sequence[Entry], loop: Loop) -> MeshSolve | None:
    """The solve whose solution is the state's warm start (its trajectories are the start's
    guesses), to carry its multipliers too; None for a cold start, another start, or a
    smoothed problem.

    Smoothed (the chattering remedy's penalty on the control steps), the problem changes
    from solve to solve with the penalty's weight, and its multipliers are the penalised
    problem's: carried, the fed-batch bioreactor of ``tests/interesso/test_refinement_growth.py``
    (a singular feed) went another way through its penalties and ended OTHER_LIMIT.
    """
    if not state.warm or not entries:
        return None
    if state.method is not loop.user_method or entries[-1].method is not state.method:
        return None
    solved = entries[-1].solved
    trajectories = solved.solution.trajectories
    dynamic = [variable for variable in state.start.variables if variable.is_dynamic]
    same = bool(dynamic) and all(
        variable.start is trajectories.get(variable.index) for variable in dynamic
    )
    return solved if same and solved.lam_g is not None else None


def _near_options(
    state: LoopState, entries: Sequence[Entry], loop: Loop, duals: MeshSolve | None
) -> dict[str, Any]:
    """The NLP solver's options for a warm start at a solution near the new mesh's, where the
    solve it starts from was within ``FAR`` tolerances: ``Loop.near_options`` and, from the
    carried multipliers ``duals`` onto meshes with new guards, ``Loop.new_guards_options``
    (the barrier IPOPT chooses, NEW_GUARDS_BARRIER). A far one keeps the solver's own
    (alp_rider's refinements from meshes at errors 1.3 and 1.1 took 163 and 1051 iterations
    with the near options, 82 and 609 without; the new-guards barrier from far starts took
    moon_lander at Lobatto(4) from PASS to OTHER_LIMIT)."""
    if not _near(state, entries):
        return {}
    options = loop.near_options(state)
    if duals is not None:
        options = {**options, **loop.new_guards_options(state, duals.meshes)}
    return options


def _near(state: LoopState, entries: Sequence[Entry]) -> bool:
    """Whether the state is a warm start at the last solve and that solve's assessed error
    was within ``FAR`` tolerances.

    >>> from types import SimpleNamespace
    >>> from judo.interesso.refinement.driver import _near
    >>> def entry(error):
    ...     solution = SimpleNamespace(accuracy=SimpleNamespace(max_error=error, tolerance=1e-6))
    ...     return SimpleNamespace(solved=SimpleNamespace(solution=solution))
    >>> warm = SimpleNamespace(warm=True)
    >>> _near(warm, [entry(2e-5)]), _near(warm, [entry(2e-3)]), _near(warm, [])
    (True, False, False)
    """
    if not state.warm or not entries:
        return False
    accuracy = entries[-1].solved.solution.accuracy
    if accuracy is None or accuracy.tolerance is None:
        return False
    return bool(accuracy.max_error <= FAR * accuracy.tolerance)


# A change of the objective since the mesh before by more than this many tolerances counts
# in the accuracy even with the check on (see _with_change): about what one halving of the
# mesh resolves (the objective's error of collocation at degree N falls like h^(2N - 1):
# 32 times at degree 3, 128 at 4).
FAR = 100.0


def _with_change(
    solved: MeshSolve, last_objective: float | None, check: bool, tolerance: Tolerance
) -> MeshSolve:
    """The solve with the objective's change since the last solve in its accuracy, counted
    against the tolerance or only recorded.

    With the certificate's check on (:mod:`judo.interesso.refinement.check`), a solve whose
    assessed errors meet the tolerance is solved again on its meshes halved, and met only
    where the two objectives agree within the tolerance: a finer mesh than the one before
    measures the objective's error better, so a change since the coarser mesh of up to
    ``FAR`` tolerances is only recorded. Counted too, it made a mesh more of every solve
    whose first mesh was off by more than the tolerance: Bryson-Denham's second mesh met its
    tolerance (1.99e-7) but had moved 1.35e-5 from the first, and was refined once more
    before its check. A larger change still counts: the solve is not yet where one halving
    tells its error (the COPS methanol fit moved by 8.2e-3, from 0.01725 to 0.0090223 on its
    second mesh, another local minimum, and its third mesh was 2e-8 nearer the optimum).
    """
    before = solved.solution.accuracy
    accuracy = with_objective_change(solved.solution, last_objective)
    change, value = accuracy.objective_change, tolerance.value
    near = change is not None and value is not None and change <= FAR * value
    if check and near and before is not None:
        accuracy = dataclasses.replace(before, objective_change=change)  # recorded only
    solved.solution.accuracy = accuracy
    return solved


def _log(step: RefinementStep) -> None:
    LOG.info(
        "refinement %d: %d intervals, error %.2e, objective %.10g, %.3f s, %s",
        step.iteration,
        step.intervals,
        step.max_error,
        step.objective,
        step.time,
        step.status,
    )


def _step(iteration: int, meshes: Sequence[Mesh], solved: MeshSolve, cost: Cost) -> RefinementStep:
    """The solve's row of the summary's refinement table (``cost``: of the loop so far)."""
    solution = solved.solution
    accuracy = solution.accuracy
    return RefinementStep(
        iteration=iteration,
        intervals=sum(mesh.intervals for mesh in meshes),
        nodes=sum(sum(mesh.degrees) + 1 for mesh in meshes),
        max_error=accuracy.max_error if accuracy is not None else float("nan"),
        objective=solution.objective_value,
        solver_iterations=solution.summary.iterations,
        time=cost.build + cost.solve,
        status=str(solution.termination_status),
        meshes={
            name: MeshRecord(t0 + (tf - t0) * np.asarray(mesh.boundaries), mesh.degrees)
            for mesh, (name, (t0, tf)) in zip(meshes, solution.summary.phase_times.items())
        },
    )
