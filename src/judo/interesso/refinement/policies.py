"""The refinement loop's policies: each looks at a solve and the loop's state and decides.

Each is a small object with one method, ``after(solved, state, loop) -> Decision | None``
(None: nothing to do), and holds nothing. The driver asks them in two rounds:

- the solve's own, which may replace it: :class:`~judo.interesso.refinement.rescue.Rescue`
  (a failed first solve) and :class:`Unpin` (a pin at a switch that proved wrong);
- the next solve's, in order: :class:`Unsmooth` (a solve met only with the chattering
  remedy's penalty is solved again without it),
  :class:`~judo.interesso.refinement.check.Check` (a met solve solved again on halved
  meshes, its objective unchanged within the tolerance),
  :class:`~judo.interesso.refinement.check.Hamiltonian` (a met solve with a free time has a
  constant Hamiltonian on its autonomous phases),
  :class:`Met` (stop once the tolerance holds), :class:`Stall` (tighten the NLP's
  tolerance, or stop, where the error stopped falling), and :class:`Refine` (the chattering
  remedy and the next meshes).

>>> from judo.interesso.refinement.policies import NEXT, SETTLE
>>> [type(policy).__name__ for policy in (*SETTLE, *NEXT)]
['Rescue', 'Unpin', 'Unsmooth', 'Check', 'Hamiltonian', 'Met', 'Stall', 'Refine']
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Protocol, runtime_checkable

import numpy as np

from judo.interesso.assessment.accuracy import with_error, with_objective_change
from judo.interesso.assessment.tolerance import Tolerance
from judo.interesso.mesh import Mesh
from judo.interesso.refinement.check import Check, Hamiltonian
from judo.interesso.refinement.context import Loop
from judo.interesso.refinement.meshes import next_meshes
from judo.interesso.refinement.ph import NARROW_MISS, NEAR_CAP, capped_misses, near_cap_raises
from judo.interesso.refinement.rescue import Rescue
from judo.interesso.refinement.state import Decision, Entry, LoopState
from judo.interesso.solving.meshsolve import MeshSolve
from judo.interesso.switching.pins import pins_hold
from judo.interesso.switching.smoothing import Smoothed, remedied
from judo.interesso.transcription.starts import warm_started

__all__ = ["NEXT", "SETTLE", "Met", "Policy", "Refine", "Stall", "Unpin", "floored", "stalled"]


@runtime_checkable
class Policy(Protocol):
    """What the loop asks after a solve (see the module).

    >>> from judo.interesso.refinement.policies import Met, Policy
    >>> isinstance(Met(), Policy)
    True
    """

    def after(
        self, solved: MeshSolve, state: LoopState, loop: Loop, record: Sequence[Entry] = ()
    ) -> Decision | None: ...


class Unpin:
    """Where the mesh pinned controls (or path constraints, states or kinks' arguments) beside
    switches and a pin proved wrong (a multiplier of the wrong sign, an argument that does not
    cross zero) or the solve failed: the switch is not where the control jumps from bound to
    bound (a steep but continuous transition, say).
    Solved again without the pins, and the switch point refinement is not used again.

    >>> from types import SimpleNamespace
    >>> from judo.interesso.refinement.policies import Unpin
    >>> Unpin().after(None, SimpleNamespace(pinning=False, meshes=()), None) is None
    True
    """

    def after(
        self, solved: MeshSolve, state: LoopState, loop: Loop, record: Sequence[Entry] = ()
    ) -> Decision | None:
        pinned = any(
            mesh.pins or mesh.path_pins or mesh.state_pins or mesh.kink_pins
            for mesh in state.meshes
        )
        if not (state.pinning and pinned):
            return None
        if solved.usable and pins_hold(loop.problem, solved, state.meshes):
            return None
        reason = (
            "held a control or a path constraint at a bound it would leave there (a "
            "multiplier of the wrong sign), or a kink's argument at zero where it does not "
            "cross it"
            if solved.usable
            else f"ended {solved.status}"
        )
        note = (
            f"the solve with controls (or path constraints) held at their bounds beside "
            f"switches {reason}: solved again without, and the switch point refinement is not "
            "used for this problem"
        )
        unpinned = state.replace(
            pinning=False, meshes=tuple(mesh.unpinned() for mesh in state.meshes)
        )
        again, cost = loop.solve(unpinned)
        return Decision(unpinned, again, cost, (note,))


class Unsmooth:
    """A solve that met the tolerance with the chattering remedy's penalty in its objective is
    not yet the user's problem solved: it is solved again without the penalty, on the same
    meshes, from itself. That solve stands where its own accuracy, counting the objective's
    move from the penalised solve, meets the tolerance. Else the penalised solve stands only
    where the penalty moved the objective by at most the tolerance (relatively), that move
    counted in its accuracy; past it, its accuracy is not met and refinement goes on.

    >>> from types import SimpleNamespace
    >>> from judo.interesso.refinement.policies import Unsmooth
    >>> method = object()
    >>> state = SimpleNamespace(method=method)
    >>> Unsmooth().after(None, state, SimpleNamespace(user_method=method)) is None
    True
    """

    def after(
        self, solved: MeshSolve, state: LoopState, loop: Loop, record: Sequence[Entry] = ()
    ) -> Decision | None:
        if state.method is loop.user_method:
            return None
        accuracy = solved.solution.accuracy
        if accuracy is None or accuracy.met is False or not solved.status.is_success:
            return None
        penalised = solved.solution.objective_value
        start = warm_started(loop.problem, solved.solution)
        plain = state.replace(method=loop.user_method, start=start, warm=True)
        again, cost = loop.solve(plain)
        shift = math.inf
        if again.usable:
            again.solution.accuracy = with_objective_change(again.solution, penalised)
            change = again.solution.accuracy.objective_change
            shift = math.inf if change is None else change
        note = (
            f"solved again without the penalty on the control steps, on the same mesh: "
            f"{again.status}, the objective moved by {shift:.1e}"
        )
        if again.usable and again.solution.accuracy.met and again.status.is_success:  # type: ignore[union-attr]
            return Decision(plain, again, cost, (note,), append=True, proceed=True)
        # Without the penalty the singular arc may chatter on this mesh, so that the move is
        # the plain discretisation's error rather than the penalty's: the penalty's own effect
        # is then measured as a Tikhonov term's, from a solve with a tenth of its weight,
        # extrapolated to none (J(w) - J(0) is about (10 / 9) (J(w) - J(w / 10))).
        if isinstance(state.method, Smoothed):
            lighter = state.replace(
                method=Smoothed(state.method.method, 0.1 * state.method.weight),
                start=start,
                warm=True,
            )
            light, spent = loop.solve(lighter)
            cost += spent
            if light.usable and light.status.is_success:
                moved = abs(light.solution.objective_value - penalised) / max(1.0, abs(penalised))
                effect = moved / 0.9
                shift = min(shift, effect)
                note += (
                    f"; with a tenth of the penalty's weight it moved by {moved:.1e}, "
                    f"the penalty's effect {effect:.1e}"
                )
        smoothing = with_error(
            accuracy, "smoothing", shift, "the penalty's effect on the objective"
        )
        solved.solution.accuracy = smoothing
        if smoothing.met:
            note += "; the penalised solve stands, that effect counted in its accuracy"
            return Decision(state, solved, cost, (note,), proceed=True)
        note += "; more than the tolerance: the refinement goes on"
        return Decision(state, solved, cost, (note,), proceed=True)


class Met:
    """Stop where there is nothing to refine: no tolerance (one solve), or the tolerance met by
    a LOCALLY_SOLVED point.

    >>> from judo.interesso.refinement.policies import Met
    >>> Met().__class__.__name__
    'Met'
    """

    def after(
        self, solved: MeshSolve, state: LoopState, loop: Loop, record: Sequence[Entry] = ()
    ) -> Decision | None:
        met = solved.solution.accuracy.met is not False  # type: ignore[union-attr]
        if not state.tolerance.refines or (met and solved.status.is_success):
            return Decision(state, stop=True)
        return None


# A stalled error over this many tolerances is the mesh's, not the NLP solver's (Stall).
STALL_REACH = 1e3


def stalled(record: Sequence[Entry]) -> bool:
    """Whether the error failed to fall by 10% in each of the last two refinements.

    >>> from types import SimpleNamespace
    >>> from judo.interesso.refinement.policies import stalled
    >>> entries = [SimpleNamespace(step=SimpleNamespace(max_error=e)) for e in (1.0, 0.95, 0.9)]
    >>> stalled(entries), stalled(entries[:2])
    (True, False)
    """
    if len(record) < 3:
        return False
    errors = [entry.step.max_error for entry in record[-3:]]
    return errors[1] > 0.9 * errors[0] and errors[2] > 0.9 * errors[1]


class Stall:
    """Where the error did not fall in two refinements, the error may be the NLP solver's, not
    the mesh's: with stiff dynamics a defect left at IPOPT's tol is a residual many times
    larger. Solved again on the same mesh with a tighter tol, or, where it cannot be
    tightened, stop; unless the tightest tol left the error where it was on that mesh: then
    the error is the mesh's, and the mesh is refined again where it is (once; a stall on the
    refined mesh stops), rather than the loop settling for an earlier mesh's answer. A stall more
    than :data:`STALL_REACH` tolerances over is not the NLP solver's (its floor is a few
    tolerances): the mesh is refined again where its error is, without a tighter tol. On the
    min-fuel double integrator by Lobatto(3) on 10 intervals the error stalled at 6.7e-2, two
    tightenings (1e-10, 1e-12) left it there and took two of the refinements, and the loop
    ended OTHER_LIMIT at 1.1e-2; refined instead, it met the tolerance in 29 iterations.

    The same floor shows earlier, interval by interval (:func:`floored`): most of the
    intervals over the tolerance were refined by the last refinement and their error did not
    fall. Then the tol is tightened too (if it can be), for the next mesh, refined as it would
    be. On a stiff problem whose layers are still being refined the largest error keeps
    falling, so that the stall above never shows while the smooth middle's intervals are
    refined again and again. Likewise where every interval over the tolerance was raised to
    the degree cap, fell at a smooth rate and misses by at most ``NARROW_MISS`` times
    (:func:`~judo.interesso.refinement.ph.capped_misses`): the next mesh is likely the last,
    and the floor would decide it.

    >>> from judo.interesso.refinement.policies import Stall
    >>> Stall().after(None, None, None, []) is None
    True
    """

    def after(
        self, solved: MeshSolve, state: LoopState, loop: Loop, record: Sequence[Entry] = ()
    ) -> Decision | None:
        if not stalled(record):
            return self._at_floor(solved, state, loop, record)
        tighter = loop.solver.tightened(state.tolerance)
        value = float(state.tolerance.value)  # type: ignore[arg-type]
        if tighter is not None and record[-1].step.max_error > STALL_REACH * value:
            note = (
                f"mesh refinement stalled at error {record[-1].step.max_error:.1e}, more "
                f"than {STALL_REACH:g} tolerances: the mesh is refined again where its error is"
            )
            return Decision(state, notes=(note,), proceed=True)
        if tighter is None and _tightening_failed(record):
            note = (
                f"a tighter {loop.solver.tolerance_name} left the error at "
                f"{record[-1].step.max_error:.1e} on the same mesh: the mesh is refined again "
                "where its error is"
            )
            return Decision(state, notes=(note,), proceed=True)
        if tighter is None:
            note = "mesh refinement stalled: the error did not fall in two refinements"
            return Decision(state, notes=(note,), stop=True)
        note = (
            f"mesh refinement stalled at error {record[-1].step.max_error:.1e}; "
            f"{loop.solver.tolerance_name} tightened to {tighter.nlp_tol():.0e}"
        )
        next_state = state.replace(
            tolerance=tighter, start=warm_started(loop.problem, solved.solution), warm=True
        )
        return Decision(next_state, notes=(note,))

    def _at_floor(
        self, solved: MeshSolve, state: LoopState, loop: Loop, record: Sequence[Entry]
    ) -> Decision | None:
        """The tighter tol where the last refinement met a floor (see the class)."""
        if len(record) < 2 or record[-1].step.nodes == record[-2].step.nodes:
            return None  # the floor is measured after a refinement only
        value = float(state.tolerance.value)  # type: ignore[arg-type]
        counts = [
            floored(mesh, phase.interval_errors, before, errors, value)
            for mesh, phase, (before, errors) in zip(state.meshes, solved.accuracy, state.previous)
        ]
        level, over = sum(count[0] for count in counts), sum(count[1] for count in counts)
        if level >= FLOOR_INTERVALS and 2 * level >= over:
            why = (
                f"{level} of the {over} intervals over the tolerance were refined and their "
                "error did not fall"
            )
        elif capped := _capped_misses(solved, state, loop, value):
            why = (
                f"every interval over the tolerance ({capped}) was raised to the degree cap, "
                f"fell at a smooth rate and misses it by at most {NARROW_MISS:g} times"
            )
        else:
            return None
        tighter = loop.solver.tightened(state.tolerance)
        if tighter is None:
            return None
        note = (
            f"{why}: the error is taken as the NLP solver's, "
            f"{loop.solver.tolerance_name} tightened to {tighter.nlp_tol():.0e} for the next mesh"
        )
        # The mesh is refined too: the largest errors (a stiff problem's layers, say) are
        # often the mesh's while the floor is elsewhere.
        return Decision(state.replace(tolerance=tighter), notes=(note,), proceed=True)


def _capped_misses(solved: MeshSolve, state: LoopState, loop: Loop, tolerance: float) -> int:
    """The number of intervals over the tolerance, summed over the phases, when every one of
    them is a narrow miss of a raise to the degree cap (:func:`~judo.interesso.refinement.ph.
    capped_misses`); else 0. Only then is the next solve likely the last, the NLP solver's
    floor deciding it. Where other intervals still carry the mesh's error, a tighter tol costs
    iterations for nothing: tightened after every solve within 100 tolerances, library --fast
    went from 1481 to 1606 iterations; with this rule it holds on the space shuttle only, every
    row's iterations the same.

    Not while the chattering remedy's penalty is in the problem: its weight changes from solve
    to solve, and the error is then the penalised problem's, not the NLP solver's floor. In
    the sweep (``benchmarks/library.py --fast``) the rule held there on two rows, both singular
    arcs at Lobatto(3) x 20: singular_tracking went from OTHER_LIMIT (194 iterations) to met
    (63), but singular_arc from 4 meshes and 50 iterations to 9 and 123 (the tightened solve
    went to 2.8e-5, then stalled)."""
    if state.method is not loop.user_method:
        return 0
    narrow = over = 0
    for p, (mesh, phase, (before, errors)) in enumerate(
        zip(state.meshes, solved.accuracy, state.previous)
    ):
        refinement = loop.refinement.for_states(len(loop.problem.states(p)))
        counts = capped_misses(refinement, mesh, phase.interval_errors, before, errors, tolerance)
        narrow, over = narrow + counts[0], over + counts[1]
    return narrow if narrow and narrow == over else 0


# A floor is taken as the NLP solver's from this many refined intervals whose error did not
# fall (a switch, a kink or an arc junction leaves a few such intervals, on each side; a floor
# in the dynamics many).
FLOOR_INTERVALS = 8


def floored(
    mesh: Mesh,
    errors: np.ndarray,
    before: Mesh | None,
    errors_before: np.ndarray | None,
    tolerance: float,
) -> tuple[int, int]:
    """How many of a phase's intervals over ``tolerance`` were refined since ``before`` (split
    or raised in degree) with an error above half their parent's, and how many are over it.
    An interval's parent is the interval of ``before`` that holds its midpoint.

    >>> import numpy as np
    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.refinement.policies import floored
    >>> before, mesh = Mesh.uniform(2, 3), Mesh((0.0, 0.25, 0.5, 1.0), (3, 3, 4))
    >>> floored(mesh, np.array([3e-6, 1e-7, 2e-6]), before, np.array([4e-6, 3e-6]), 1e-6)
    (2, 2)
    """
    over = np.flatnonzero(np.asarray(errors) > tolerance)
    if before is None or errors_before is None:
        return 0, int(over.size)
    edges, old_edges = np.asarray(mesh.boundaries), np.asarray(before.boundaries)
    level = 0
    for k in over:
        middle = 0.5 * (edges[k] + edges[k + 1])
        parent = min(int(np.searchsorted(old_edges, middle)) - 1, before.intervals - 1)
        narrower = edges[k + 1] - edges[k] < 0.99 * (old_edges[parent + 1] - old_edges[parent])
        refined = narrower or mesh.degrees[k] > before.degrees[parent]
        level += bool(refined and errors[k] > 0.5 * errors_before[parent])
    return level, int(over.size)


def _tightening_failed(record: Sequence[Entry]) -> bool:
    """Whether the last solve was on the mesh of the one before (a tighter NLP tolerance) and
    its error did not fall by 10%.

    >>> from types import SimpleNamespace
    >>> from judo.interesso.refinement.policies import _tightening_failed
    >>> def entries(*pairs):
    ...     return [SimpleNamespace(step=SimpleNamespace(max_error=e, nodes=n)) for e, n in pairs]
    >>> _tightening_failed(entries((7e-3, 292), (7e-3, 292))), _tightening_failed(
    ...     entries((7e-3, 258), (7e-3, 292)))
    (True, False)
    """
    if len(record) < 2:
        return False
    last, before = record[-1].step, record[-2].step
    return last.nodes == before.nodes and last.max_error > 0.9 * before.max_error


class Refine:
    """The next solve on refined meshes (:func:`~judo.interesso.refinement.meshes.next_meshes`)
    by the method the chattering remedy chooses
    (:func:`~judo.interesso.switching.smoothing.remedied`).
    An ALMOST solve that meets the tolerance is solved again from itself on the same mesh, for
    a point that satisfies the NLP solver's own tolerances. Next meshes that raise every
    interval over the tolerance, some to the degree cap with a predicted error near it, are
    solved at a tighter NLP tolerance (:func:`_near_cap_tolerance`).

    >>> from judo.interesso.refinement.policies import Refine
    >>> Refine().__class__.__name__
    'Refine'
    """

    def after(
        self, solved: MeshSolve, state: LoopState, loop: Loop, record: Sequence[Entry] = ()
    ) -> Decision | None:
        solution = solved.solution
        remedy = remedied(loop.problem, solution, state.method, loop.user_method, state.shares)
        met = solution.accuracy.met is not False  # type: ignore[union-attr]
        meshes = (
            state.meshes
            if met
            else tuple(
                next_meshes(
                    loop,
                    solved,
                    state.meshes,
                    state.previous,
                    state.tolerance,
                    remedy.method,
                    state.pinning,
                )
            )
        )
        errors = [phase.interval_errors for phase in solved.accuracy]
        notes: tuple[str, ...] = () if remedy.note is None else (remedy.note,)
        tolerance = state.tolerance
        if not met and remedy.method is loop.user_method:
            tighter, note = _near_cap_tolerance(solved, state, loop, meshes, record)
            tolerance, notes = tighter or tolerance, notes + note
        next_state = state.replace(
            tolerance=tolerance,
            method=remedy.method,
            shares=(*state.shares, remedy.share),
            meshes=meshes,
            previous=tuple(zip(state.meshes, errors)),
            start=warm_started(loop.problem, solution),
            warm=True,
        )
        return Decision(next_state, notes=notes)


def _near_cap_tolerance(
    solved: MeshSolve,
    state: LoopState,
    loop: Loop,
    meshes: tuple[Mesh, ...],
    record: Sequence[Entry],
) -> tuple[Tolerance | None, tuple[str, ...]]:
    """The tighter NLP tolerance, and its note, for next ``meshes`` that raise every interval
    over the tolerance and some to the degree cap with a predicted error near the tolerance
    (:func:`~judo.interesso.refinement.ph.near_cap_raises`): likely the last mesh, the NLP
    solver's floor deciding it, as :class:`Stall`'s narrow misses at the cap show one mesh
    later. After a refinement only, as :class:`Stall`'s floor, not under the chattering
    remedy's penalty, and once, from the loop's own tol: where it was tightened already
    (:class:`Stall`, in this round or before) it is left, as at robertson_temperature's last
    mesh (its floor tightened the tol to 1e-10, and this rule then to 1e-12: the same
    iterations, the error 2.9e-7 -> 3.1e-7); (None, ()) otherwise."""
    if state.method is not loop.user_method or state.tolerance.tightened or len(record) < 2:
        return None, ()
    if record[-1].step.nodes == record[-2].step.nodes:
        return None, ()
    value = float(state.tolerance.value)  # type: ignore[arg-type]
    near = 0
    for p, (mesh, phase, refined, (before, errors)) in enumerate(
        zip(state.meshes, solved.accuracy, meshes, state.previous)
    ):
        refinement = loop.refinement.for_states(len(loop.problem.states(p)))
        errors_now = np.asarray(phase.interval_errors, dtype=float)
        counted = near_cap_raises(refinement, mesh, errors_now, refined, before, errors, value)
        if not counted and bool(np.any(errors_now > value)):
            return None, ()
        near += counted
    tighter = loop.solver.tightened(state.tolerance) if near else None
    if tighter is None:
        return None, ()
    note = (
        f"the next mesh raises every interval over the tolerance, {near} to the degree cap "
        f"with a predicted error within {NEAR_CAP:g} times under it: "
        f"{loop.solver.tolerance_name} tightened to {tighter.nlp_tol():.0e} for it"
    )
    return tighter, (note,)


SETTLE = (Rescue(), Unpin())
NEXT = (Unsmooth(), Check(), Hamiltonian(), Met(), Stall(), Refine())
