"""What an expert tries when the first solve fails from the user's guess.

Or when it lands on a spurious point (controls oscillating between the nodes, which the NLP's
quadrature does not see): another point family, IPOPT's adaptive barrier, a finer first mesh,
the free times started elsewhere inside their bounds, a coarser mesh first; the first that
works, and is more accurate, starts the solve on the user's mesh and family again, always by
the user's method. The refinement loop asks :class:`Rescue` after every solve: after a first
solve that is not :func:`~judo.interesso.solving.meshsolve.usable`, or is
:func:`~judo.interesso.assessment.accuracy.spurious`, it rescues; after any solve whose phase ended
on the
floor of its duration (:func:`~judo.interesso.transcription.starts.duration_floor`), it solves
again with the
floor lowered, so that the floor never decides an answer.

>>> from judo.interesso.refinement.rescue import NOT_RESCUED
>>> sorted(status.name for status in NOT_RESCUED)
['INTERRUPTED', 'INVALID_MODEL', 'INVALID_OPTION', 'TIME_LIMIT']
"""

from __future__ import annotations

import copy
import dataclasses
import math
from collections.abc import Sequence
from typing import NamedTuple

from judo.interesso.assessment.accuracy import spurious
from judo.interesso.mesh import Mesh
from judo.interesso.points import Gauss, Points, RadauIIA
from judo.interesso.refinement.context import Loop
from judo.interesso.refinement.state import Decision, Entry, LoopState
from judo.interesso.solving.meshsolve import Cost, MeshSolve
from judo.interesso.switching.free_boundaries import freed
from judo.interesso.switching.kinks import crossings
from judo.interesso.switching.switch_mesh import mesh_with_switches, phase_taus
from judo.interesso.transcription.starts import DURATION_FLOOR, warm_started
from judo.interface.expressions import Constant
from judo.interface.guesses import linked_time_guesses, phase_time_guess
from judo.interface.problem import Objective, ObjectiveSense, Problem
from judo.interface.sets import EqualTo
from judo.interface.status import TerminationStatus

__all__ = ["NOT_RESCUED", "Rescue", "at_guessed_times", "floored", "times_inside"]

# Statuses that nothing another start or family would change.
NOT_RESCUED = frozenset(
    {
        TerminationStatus.INTERRUPTED,
        TerminationStatus.TIME_LIMIT,
        TerminationStatus.INVALID_MODEL,
        TerminationStatus.INVALID_OPTION,
    }
)


# A duration within this factor of its floor is on it (IPOPT stops within its tolerance of an
# active bound, and an optimum so near a floor of 1e-3 of the guess is rare: one more solve).
ON_FLOOR = 1.01

# Solves again with the floor lowered, each by DURATION_FLOOR: a floor of 1e-12 of the guess
# after the last says that the duration tends to zero.
RELAXATIONS = 3

# A floor below this fraction of the user's guessed duration is not lowered again: the
# duration is taken for zero (a phase that vanishes at the optimum), and the later meshes'
# solves are not each made three times.
LEAST_FLOOR = 1e-10


class _Attempt(NamedTuple):
    """One way to rescue a first solve: its name, meshes, family, extra solver options and
    start (None: the user's guesses)."""

    label: str
    meshes: tuple[Mesh, ...]
    family: type[Points]
    options: dict[str, object]
    start: Problem | None = None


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
        """The rescue's decision, or None where the solve stands."""
        if solved.status in NOT_RESCUED:
            return None
        relax = solved.usable and floored(solved, _guessed_durations(loop.problem))
        relaxed = _relaxed(solved, state, loop) if relax else None
        if relaxed is not None:
            solved = relaxed.solved or solved
        if state.iteration != 0 or (solved.usable and not spurious(solved.accuracy)):
            return relaxed
        rescued = _at_kinks(solved, state, loop) or _rescued(solved, state, loop)
        if relaxed is None:
            return rescued
        return Decision(
            rescued.state,
            rescued.solved or relaxed.solved,
            relaxed.cost + rescued.cost,
            relaxed.notes + rescued.notes,
        )


def floored(solved: MeshSolve, guessed: Sequence[float] = ()) -> list[int]:
    """The phases of a solve whose duration ended on its floor (see
    :func:`~judo.interesso.transcription.starts.duration_floor`), which the user's problem does not
    have;
    with the user's ``guessed`` durations, only floors above :data:`LEAST_FLOOR` times them.

    >>> import numpy as np
    >>> from types import SimpleNamespace
    >>> from judo.interesso.refinement.rescue import floored
    >>> phase = SimpleNamespace(floor=0.003, times=lambda z: (0.0, float(z[0])))
    >>> transcription = SimpleNamespace(phases=[phase])
    >>> at = [SimpleNamespace(transcription=transcription, z=np.array([tf])) for tf in (3e-3, 2.3)]
    >>> floored(at[0]), floored(at[1])  # a final time on its floor 0.003, one above it
    ([0], [])
    """
    phases = []
    for p, phase_map in enumerate(solved.transcription.phases):
        least = LEAST_FLOOR * guessed[p] if p < len(guessed) else 0.0
        if phase_map.floor > least:
            t0, tf = phase_map.times(solved.z)
            if tf - t0 <= ON_FLOOR * phase_map.floor:
                phases.append(p)
    return phases


def _guessed_durations(problem: Problem) -> list[float]:
    """Each phase's duration as the user's guesses (or bounds) put it."""
    spans = [phase_time_guess(phase) for phase in linked_time_guesses(problem)]
    return [abs(tf - t0) for t0, tf in spans]


def _relaxed(solved: MeshSolve, state: LoopState, loop: Loop) -> Decision:
    """The solve again from ``solved``, whose durations are on their floors: the floor is a
    fraction of the guessed duration, so from the solution it is that fraction lower."""
    names = ", ".join(repr(loop.problem.phases[p].name) for p in floored(solved))
    cost = Cost()
    tried = []
    guessed = _guessed_durations(loop.problem)
    for _ in range(RELAXATIONS):
        start = warm_started(loop.problem, solved.solution)
        again, spent = loop.solve(state, start=start, warm=True)
        cost += spent
        tried.append(str(again.status))
        if not again.usable:
            break
        solved = again
        if not floored(solved, guessed):
            break
    note = (
        f"the duration of phase {names} ended on its floor ({DURATION_FLOOR:g} of its guess); "
        f"solved again with the floor {DURATION_FLOOR:g} times lower: " + ", ".join(tried)
    )
    if floored(solved):
        note += "; the duration still ends on its floor: it tends to zero"
    return Decision(state, solved, cost, (note,))


def times_inside(problem: Problem) -> Problem | None:
    """The problem with its free final times guessed elsewhere inside their bounds: longer
    where there is room, at the geometric mean of the guessed duration (see
    :func:`~judo.interface.guesses.phase_time_guess`) and the longest the upper bound allows;
    a tenth of that longest where the guess is already near it. None where no phase has a
    free final time with a finite upper bound.

    >>> from judo.interface import Problem
    >>> from judo.interface.sets import EqualTo, LessThan
    >>> from judo.interesso.refinement.rescue import times_inside
    >>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), LessThan(15.0))
    >>> problem.phases[0].final_start = 3.0
    >>> round(times_inside(problem).phases[0].final_start, 3)  # sqrt(3 * 15)
    6.708
    >>> problem.phases[0].final_start = None  # guessed at 9/10 of the way to 15
    >>> times_inside(problem).phases[0].final_start
    1.5
    """
    phases = []
    for phase in linked_time_guesses(problem):
        lower, upper = phase.final_time.bounds()
        t0, tf = phase_time_guess(phase)
        longest = upper - t0
        if lower == upper or not math.isfinite(longest) or longest <= 0:
            phases.append(phase)
            continue
        guessed = tf - t0
        if 0 < guessed < 0.5 * longest:
            start = t0 + math.sqrt(guessed * longest)
        else:
            start = t0 + 0.1 * longest
        phases.append(dataclasses.replace(phase, final_start=max(start, lower)))
    if all(phase.final_start == old.final_start for phase, old in zip(phases, problem.phases)):
        return None
    moved = copy.copy(problem)
    moved.phases = phases
    return moved


def at_guessed_times(problem: Problem) -> Problem | None:
    """The problem of a feasible point at the guessed times: no objective, and every free time
    fixed at its guess (see :func:`~judo.interface.guesses.phase_time_guess`). A minimum time
    whose first solve shortens the phase faster than its states can follow finds a feasible
    trajectory this way, from which the user's problem starts. None without free times.

    >>> from judo.interface import Problem
    >>> from judo.interface.sets import EqualTo, LessThan
    >>> from judo.interesso.refinement.rescue import at_guessed_times
    >>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), LessThan(15.0))
    >>> at_guessed_times(problem).phases[0].final_time  # 9/10 of the way to 15
    EqualTo(value=13.5)
    """
    phases = []
    for phase in linked_time_guesses(problem):
        t0, tf = phase_time_guess(phase)
        phases.append(dataclasses.replace(phase, initial_time=EqualTo(t0), final_time=EqualTo(tf)))
    if all(
        phase.initial_time == old.initial_time and phase.final_time == old.final_time
        for phase, old in zip(phases, problem.phases)
    ):
        return None
    fixed = copy.copy(problem)
    fixed.phases = phases
    fixed.objective = Objective(ObjectiveSense.FEASIBILITY, Constant(0.0))
    return fixed


def _attempts(state: LoopState, loop: Loop) -> list[_Attempt]:
    """Another family, the NLP solver's adaptive barrier (if it has one), a feasible point at
    the guessed times (with free times), a finer first mesh, the free final times started
    elsewhere inside their bounds (if they have any) and a coarser first mesh."""
    family = state.family
    other = Gauss if family is not Gauss else RadauIIA
    fine = tuple(Mesh.uniform(2 * m.intervals, max(m.degrees)) for m in state.meshes)
    coarse = tuple(Mesh.uniform(max(2, m.intervals // 2), max(m.degrees)) for m in state.meshes)
    nlp_solver = loop.solver.settings.nlp_solver
    attempts = [
        _Attempt(f"{state.method.describe()} on {other.__name__} points", state.meshes, other, {}),
        _Attempt(
            nlp_solver.adaptive_name, state.meshes, family, nlp_solver.options({}, adaptive=True)
        ),
        _Attempt("a finer first mesh", fine, family, {}),
    ]
    if not nlp_solver.adaptive_barrier:
        del attempts[1]  # the NLP solver has no adaptive barrier
    fixed = at_guessed_times(loop.problem)
    if fixed is not None:
        label = "a feasible point at the guessed times first"
        attempts.insert(-1, _Attempt(label, state.meshes, family, {}, fixed))
    inside = times_inside(loop.problem)
    fixed = at_guessed_times(inside) if inside is not None else None
    if fixed is not None:
        label = "a feasible point at other final times inside their bounds first"
        attempts.append(_Attempt(label, state.meshes, family, {}, fixed))
    attempts.append(_Attempt("a coarser first mesh", coarse, family, {}))
    return attempts


def _at_kinks(failed: MeshSolve, state: LoopState, loop: Loop) -> Decision | None:
    """A first solve that ran out of iterations where a kink's argument crosses zero inside
    an interval (:mod:`judo.interesso.switching.kinks`): IPOPT cycles as the nodes beside the kink
    change
    branches. Solved again from its last iterate with a free boundary at each crossing, the
    argument held at zero there; the refinement goes on from that mesh (None: no crossing, or
    that solve failed too, and the other rescues are tried)."""
    if failed.status is not TerminationStatus.ITERATION_LIMIT or failed.solution is None:
        return None
    problem, solution = loop.problem, failed.solution
    found = crossings(problem, solution)
    if not found:
        return None
    meshes = []
    for p, mesh in enumerate(state.meshes):
        t0, tf = solution.phase_initial[p], solution.phase_final[p]
        own = [switch for switch in found if switch.phase == p]
        placed = mesh_with_switches(mesh, phase_taus(own, p, t0, tf))
        meshes.append(freed(placed, own, t0, tf, {}))
    kinked = state.replace(meshes=tuple(meshes))
    again, cost = loop.solve(kinked, start=warm_started(problem, solution), warm=True)
    if not again.usable:
        return None
    where = ", ".join(f"t = {switch.time:.6g}" for switch in found)
    note = (
        f"the first solve ended {_described(failed)} with a kink's argument crossing zero "
        f"inside an interval; solved again with a free boundary at each crossing ({where}): "
        f"{again.status}"
    )
    return Decision(kinked, again, cost, (note,))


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
            start=problem if attempt.start is None else attempt.start,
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
        # A start of the user's problem solved on the given mesh, whose solve may go on.
        same_mesh = attempt.meshes is state.meshes and attempt.start is None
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
        finer = attempt.meshes[0].intervals > state.meshes[0].intervals
        if finer and first.max_error < before:
            # The finer mesh solves where the given one does not, and the given mesh does not
            # follow from it: the refinement goes on from the finer mesh.
            note = rescued + "; the solve continues on the finer mesh"
            return Decision(state.replace(meshes=attempt.meshes), first, cost, (note,))
    note = f"the first solve ended {described}; also tried " + "; ".join(tried)
    collapsed = _collapsed(failed, loop.problem)
    return Decision(state, None, cost, (note, collapsed) if collapsed else (note,))


def _collapsed(failed: MeshSolve, problem: Problem) -> str:
    """What the summary says of a failed solve whose phases ended on their durations' floors,
    or nothing."""
    phases = floored(failed)
    if not phases:
        return ""
    described = []
    for p in phases:
        t0, tf = failed.transcription.phases[p].times(failed.z)
        described.append(f"phase {problem.phases[p].name!r} to {tf - t0:.3g}")
    name = problem.phases[phases[0]].name
    return (
        "the duration of " + ", ".join(described) + " collapsed to its floor "
        f"({DURATION_FLOOR:g} of its guess) in the failed solve: a start whose states do not fit "
        f"the dynamics shortens a phase whose time is bounded on one side only; bound it, e.g. "
        f"model.constraint(final({name}) >= ...), or guess the states along the phase"
    )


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
