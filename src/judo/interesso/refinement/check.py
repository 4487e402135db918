"""The certificate's last check: a met solve's objective, solved again on a mesh that does not
share its structure, must agree with it within the tolerance.

The assessment measures a solve's dynamics, integrals and constraints between its nodes; it is
blind to what the mesh itself decides. A junction of a state constraint that the NLP put on a
free boundary where the control was pinned, or a coarse first mesh whose states are small in
the problem's units, gives a feasible trajectory, accurate on its own mesh and yet off the
optimum by many tolerances (issue 32: a speed limit certified 3e-5 off, Bryson-Denham 2e-5).
So before a solve is reported met, :class:`Check` solves it again, warm-started (primal and
dual: :mod:`judo.interesso.transcription.duals`), on its meshes
with every interval halved, no control pinned and every free boundary fixed where the NLP put
it (but those at a kink's crossing, see :func:`halved`). The solve is met where the two
objectives agree within the tolerance (relative to ``max(1, |J|)``, as the objective's
change between meshes) and its own accuracy meets it, the change counted in its accuracy
(``check``); the solve stays the one reported, with its mesh, its free boundaries and pins.
Where they disagree, the solve is not met and refinement goes on from the check's solve. Only
then is the check's solve read back and assessed (its trajectories, costates and accuracy:
:class:`~judo.interesso.solving.meshsolve.Pending`); where they agree, its status and
objective decide alone.

>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.refinement.check import halved
>>> mesh = halved(Mesh((0.0, 0.5, 1.0), (3, 4), free=(1,), pins=((0, 0, 1.0, "nodes"),)))
>>> mesh.boundaries, mesh.degrees, mesh.free, mesh.pins
((0.0, 0.25, 0.5, 0.75, 1.0), (3, 3, 4, 4), (), ())
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from judo.interesso.assessment.accuracy import with_error, with_objective_change
from judo.interesso.assessment.hamiltonian import KIND, MARGIN, deviations, with_hamiltonian
from judo.interesso.mesh import Mesh
from judo.interesso.points import Gauss, Points, RadauIIA
from judo.interesso.refinement.context import Loop
from judo.interesso.refinement.state import Decision, Entry, LoopState
from judo.interesso.solvers.ipopt import Ipopt
from judo.interesso.solving import progress
from judo.interesso.solving.meshsolve import Cost, MeshSolve, Pending
from judo.interesso.transcription.starts import warm_started
from judo.interface.status import TerminationStatus

__all__ = ["Check", "Hamiltonian", "halved"]


# A check that ends so is not tried again from other starts.
OUT_OF_BUDGET = (TerminationStatus.TIME_LIMIT, TerminationStatus.ITERATION_LIMIT)


def _budget(loop: Loop, solved: MeshSolve) -> dict[str, float]:
    """IPOPT's wall-time limit for a check: ten times what the solve it checks cost, and 10 s
    more (or the user's limit, if smaller). A check's first iteration on goddard_three_phase at
    RadauIIA(3) x 50 took 45 s against 0.2 s for the whole solve it checked; IPOPT stops at
    the first iteration past the limit. Other NLP solvers get no limit."""
    if not isinstance(loop.solver.settings.nlp_solver, Ipopt):
        return {}
    budget = 10.0 * (solved.cost.build + solved.cost.solve) + 10.0
    user = loop.solver.settings.options.get("max_wall_time")
    if isinstance(user, (int, float)):
        budget = min(budget, float(user))
    return {"max_wall_time": budget}


def halved(mesh: Mesh) -> Mesh:
    """``mesh`` with every interval split at its middle (both halves of its degree), without
    pins or free boundaries (see the module's example), except the boundaries at a kink's
    crossing (``Mesh.kink_pins``): they stay free with the argument held at zero, since the
    argument, not the quadrature's profit, places them (fixed, the node there sits on the
    kink, and IPOPT cycled on ``derivative(x) == u - 2 * fmax(x, 0)``).

    >>> from judo.interesso import Mesh
    >>> from judo.interesso.refinement.check import halved
    >>> mesh = halved(Mesh((0.0, 0.4, 1.0), (3, 3), free=(1,), kink_pins=((1, 0),)))
    >>> mesh.boundaries, mesh.free, mesh.kink_pins
    ((0.0, 0.2, 0.4, 0.7, 1.0), (2,), ((2, 0),))
    """
    edges = np.asarray(mesh.boundaries)
    middles = 0.5 * (edges[:-1] + edges[1:])
    split = mesh.unpinned().split_at(middles.tolist())
    if not mesh.kink_pins:
        return split
    pins = tuple((2 * b, i) for b, i in mesh.kink_pins)  # boundary b is the split's 2 b
    return dataclasses.replace(split, free=tuple(b for b, _ in pins), kink_pins=pins)


class Check:
    """Solve a met solve again on halved meshes and stop only where the objectives agree
    (see the module).

    >>> from types import SimpleNamespace
    >>> from judo.interesso.refinement.check import Check
    >>> Check().after(None, SimpleNamespace(tolerance=SimpleNamespace(refines=False)), None)
    """

    def after(
        self, solved: MeshSolve, state: LoopState, loop: Loop, record: Sequence[Entry] = ()
    ) -> Decision | None:
        if not (state.tolerance.refines and loop.check):
            return None
        accuracy = solved.solution.accuracy
        if accuracy is None or accuracy.met is False or not solved.status.is_success:
            return None
        objective = solved.solution.objective_value
        checked = state.replace(
            meshes=tuple(halved(mesh) for mesh in state.meshes),
            start=warm_started(loop.problem, solved.solution),
            warm=True,
        )
        intervals = sum(mesh.intervals for mesh in checked.meshes)
        progress.step(f"refinement {state.iteration} check: {intervals} intervals")
        budget = _budget(loop, solved)
        # Its warm solves start at a met solution: with the options of a near start.
        near = {**loop.near_options(state), **budget}
        again, cost = _check_solve(checked, loop, budget, near, solved)
        kinks = any(mesh.kink_pins for mesh in checked.meshes)
        fixed = "fixed but at kinks" if kinks else "fixed"
        note = (
            f"checked on {intervals} intervals (every interval halved, no pins, the free "
            f"boundaries {fixed}): {again.status}"
        )
        other = None
        if again.status in OUT_OF_BUDGET:
            other, again, spent = _on_other_family(solved, state, loop, near)
            cost += spent
            note += (
                f"; on {other.__name__} points on the solve's meshes instead (no pins, the "
                f"free boundaries fixed): {again.status}"
            )
        change = _objective_change(again, objective)
        note += f", the objective moved by {change:.1e}"
        if again.usable:
            checked = checked.replace(last_objective=again.objective)
        # The change counts in the solve's accuracy.
        solved.solution.accuracy = with_error(
            accuracy, "check", change, "the objective's change on the check's halved mesh"
        )
        if accuracy.tolerance is not None and change <= accuracy.tolerance:
            # The solve stands, confirmed; a re-solve with new parameter values checks on the
            # check's NLP, built once. The objectives decided: the check's solve is not read
            # back nor assessed (its trajectories, costates, accuracy), as it is where it fails.
            note += (
                ": the solve stands (the check's own accuracy not assessed: the objectives decide)"
            )
            confirmed = dataclasses.replace(solved, checked=again.built)
            return Decision(state, confirmed, cost, (note,), proceed=True)
        # Past it, the solve is not met, and refinement goes on from the check's solve (its
        # meshes, its errors).
        if state.checks and change >= state.checks[-1]:
            # Halving moved the objective as much as the halving before, or more: it does not
            # converge as the mesh is refined (a residual bound held on every interval lets
            # the objective drift by the bound's worth per interval), and halving again would
            # only double the NLP.
            note += (
                f": not met, and no nearer than on the check before ({state.checks[-1]:.1e}): "
                "the objective does not converge as the mesh is halved; the refinement stops"
            )
            return Decision(state, cost=cost, notes=(note,), stop=True)
        note += ": not met, the refinement goes on"
        checks = (*state.checks, change)
        if not again.usable or other is not None:  # (not from another family's solve)
            return Decision(state.replace(checks=checks), cost=cost, notes=(note,), proceed=True)
        read = _read(again, objective)
        return Decision(
            checked.replace(checks=checks), read, cost, (note,), append=True, proceed=True
        )


def _check_solve(
    checked: LoopState,
    loop: Loop,
    budget: dict[str, float],
    near: dict[str, Any],
    duals: MeshSolve | None = None,
) -> tuple[Pending, Cost]:
    """The check's solve on the halved meshes, from the solution and the multipliers of the
    solve ``duals``, carried (with the NLP solver's ``near_options`` and ``dual_options``, and
    the options ``near``: the ``budget`` and ``Loop.near_options``); again from other starts,
    with the solver's own options and the ``budget``, if that one fails within it; and what
    they cost. Each is :class:`~judo.interesso.solving.meshsolve.Pending`: not read back."""
    again, cost = loop.pending(checked, reuse=loop.check_reuse, options=near, duals=duals)
    # A warm start at a point that is already optimal can stall IPOPT (SLOW_PROGRESS on a
    # Zermelo problem in a time unit of 4e-3, from the solution's guesses with a small
    # barrier or its own): then from the user's guesses, as the first solve was. Not
    # after a check that ran out of its budget.
    for start, warm in ((None, False), (loop.problem, False)):
        if again.status.is_success or again.status in OUT_OF_BUDGET:
            break
        again, spent = loop.pending(checked, start=start, warm=warm, options=budget)
        cost += spent
    return again, cost


def _objective_change(again: Pending, objective: float | None) -> float:
    """The check's relative change of the objective, as ``with_objective_change`` measures it
    (relative to ``max(1, |J|)`` of the check's ``J``), or inf if it has no usable solution or
    the change is unknown (an objective not finite)."""
    if not again.usable or objective is None:
        return math.inf
    moved = again.objective
    if not (math.isfinite(objective) and math.isfinite(moved)):
        return math.inf
    return abs(moved - objective) / max(1.0, abs(moved))


def _read(again: Pending, objective: float | None) -> MeshSolve:
    """The check's solve read back, to go on from, the objective's change since the solve it
    checked (``objective``) in its accuracy."""
    read = again.read()
    read.solution.accuracy = with_objective_change(read.solution, objective)
    return read


def _on_other_family(
    solved: MeshSolve, state: LoopState, loop: Loop, near: dict[str, Any]
) -> tuple[type[Points], Pending, Cost]:
    """The check made on the other point family, on the solve's own meshes without their
    pins: the family, its solve and what it cost."""
    # The halved mesh's NLP can be one the linear solver cannot factor in time (on
    # goddard_three_phase, RadauIIA(3) x 100 took 3.6 s an IPOPT iteration, x 50 and
    # x 70 milliseconds): the other point family on the solve's own meshes, without
    # its pins, is an independent discretisation too.
    other: type[Points] = Gauss if state.family is not Gauss else RadauIIA
    alternative = state.replace(
        meshes=tuple(mesh.unpinned() for mesh in state.meshes),
        start=warm_started(loop.problem, solved.solution),
        warm=True,
    )
    again, spent = loop.pending(alternative, family=other, options=near)
    return other, again, spent


class Hamiltonian:
    """A met solve with a free time is measured against the free times' first-order
    conditions: its Hamiltonian constant along each autonomous phase
    (:mod:`judo.interesso.assessment.hamiltonian`). Where it varies by more than the tolerance,
    relative to its terms, the solve is not met and refinement goes on where it varies most.

    >>> from types import SimpleNamespace
    >>> from judo.interesso.refinement.check import Hamiltonian
    >>> Hamiltonian().after(None, SimpleNamespace(tolerance=SimpleNamespace(refines=False)), None)
    """

    def after(
        self, solved: MeshSolve, state: LoopState, loop: Loop, record: Sequence[Entry] = ()
    ) -> Decision | None:
        if not (state.tolerance.refines and loop.check) or state.method is not loop.user_method:
            return None
        accuracy = solved.solution.accuracy
        if accuracy is None or accuracy.met is False or not solved.status.is_success:
            return None
        found = deviations(loop.problem, solved)
        if not found:
            return None
        for position, deviation in found.items():
            solved.accuracy[position] = with_hamiltonian(solved.accuracy[position], deviation)
        worst = max(float(deviation.max()) for deviation in found.values())
        solved.solution.accuracy = with_error(accuracy, KIND, worst, "the Hamiltonian's constancy")
        if solved.solution.accuracy.met:
            return None
        note = (
            f"the Hamiltonian varies by {MARGIN * worst:.1e} of its size along a phase with a "
            "free time (it is constant where the phase does not depend on time; counted over "
            f"{MARGIN:g}, the costates' own error): not met, the refinement goes on"
        )
        return Decision(state, notes=(note,), proceed=True)
