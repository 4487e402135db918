"""The Hamiltonian of a solve along its phases, from the costates judo estimates: the
first-order conditions of free times.

On a phase whose functions do not depend on time (an autonomous phase), the Hamiltonian

    H(t) = sum_k w_k g_k(x, u, p) + lambda(t)^T f(x, u, p)

is constant along the optimal trajectory, where ``g_k`` are the phase's integrands, weighted by
the slope of the boundary Lagrangian (the objective as minimised, plus each boundary constraint
times its dual) in their integral, ``f`` the dynamics and ``lambda`` the costates. It stays
constant where a control sits at a bound and across a bang-bang switch, and, with the costates
of direct adjoining (those collocation's multipliers estimate), along a state constraint's
boundary arc and across its junctions, for constraints without explicit time (``mu c`` adds
nothing: ``mu = 0`` off the arc, ``c`` at its bound on it). The NLP's own stationarity in a
free time holds only H's quadrature mean to its value (``-dPhi/dt_f``, or the value on the
other side of a free interior time); H's constancy makes it hold at the time itself. So on
every autonomous phase with a free initial or final time, the solve's H is measured at the
assessment's Gauss points against its mean ``H_arc`` along each arc (:class:`Arcs`), relative
to the size of its terms,

    e_k = max over the points of interval k of |H(t) - H_arc| / max_t (sum |w g| + sum |lambda f|)

divided by ``MARGIN`` (100) and multiplied by ``min(1, |J|)`` (the objective's own measure is
relative to ``max(1, |J|)``, and H off by e of its terms moves J by about e |J|), and a solve
whose e_k exceeds the tolerance is not met. The margin
is the costate estimates' own error: they are the NLP's multipliers divided by the quadrature
weights, so that the NLP solver's error in its duals grows as the mesh is refined (on the Space
Shuttle at a tolerance of 1e-8, H varied by 4.0e-8 of its terms on 78 intervals and 8.8e-8 on
165: measured at the tolerance itself, refinement went on without end). Measured so, a free
interior time that stopped where the objective only has an inflection (issue 32: dJ/dsplit 6e-5
at a split certified LOCALLY_SOLVED, 8 % above the optimum) is seen where its H jumps by more
than 100 tolerances; no discretisation check can see it.

The arcs follow the switches judo finds on the solve
(:func:`judo.interesso.switching.junctions.switches_of`: controls' switches and junctions,
path constraints' junctions, states' arcs on their bounds, kinks' crossings), and the times an
argument of a linear table crosses one of its knots (its slope jumps there). A discrete H
jumps where a switch falls inside an interval, whose polynomials cannot follow it: such an
interval is left out (its error is the dynamics' to measure, and the switch refinement places
it), and the arcs either side are measured apart. A switch on a *free* boundary joins its arcs:
the NLP's stationarity in the boundary is the switch time's first-order condition, H's
continuity, so that a boundary held short of its switch (by the end of its window: T 4.7 %
above T* on a bang-bang minimum time, LOCALLY_SOLVED) is seen where H jumps (3e-3 of its terms,
``tests/interesso/test_check.py``). A switch on a *fixed* boundary cuts its arcs without
comparing their levels: the discrete problem holds no condition for a time it does not move,
and where every control node sits at a bound (bang_bang_min_time #241 of the random families
from 44 intervals on, the switch within 3e-11 of its boundary) the NLP's active constraints
outnumber its variables, its multipliers are not unique, and H's jump there (5e-4 to 1e-3 of
its terms on 44 to 158 intervals, the objective right to 6e-9) is whichever multipliers IPOPT
returned: counted, that right answer ended OTHER_LIMIT. Such a solve's objective stands on the
check of :mod:`judo.interesso.refinement.check` (an independent mesh, no pins), and the switch
refinement frees the boundary where it can. Before the arcs (at 9a573f2), phases at a bound or
with path constraints were left out whole. Phases that depend on time explicitly, phases
solved on Gauss points with a path equality (whose Gauss costates give no constant H where the
solve is right, :func:`_held`) and solves without costates or duals are not measured.

>>> import numpy as np
>>> from judo.interesso.assessment.hamiltonian import per_interval
>>> per_interval(np.array([0.1, 0.3, 0.2]), np.array([0, 0, 1]), 2).tolist()
[0.3, 0.2]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from judo.interesso.assessment.accuracy import PhaseAccuracy
from judo.interesso.assessment.evaluation import (
    PointValues,
    RuleValues,
    evaluate_at,
    polynomials_at,
)
from judo.interesso.points import Gauss
from judo.interesso.solving.meshsolve import MeshSolve
from judo.interesso.switching.junctions import switches_of
from judo.interesso.switching.kinks import argument_values, node_trajectory
from judo.interesso.switching.switch_mesh import NEAR
from judo.interesso.transcription.mapping import PhaseMap, Transcription
from judo.interface.calls import Lookup
from judo.interface.expressions import walk
from judo.interface.problem import ConstraintKind, Problem
from judo.interface.sets import EqualTo
from judo.interface.solution import Solution

__all__ = ["Arcs", "arcs_of", "deviations", "per_interval", "with_hamiltonian"]

KIND = "hamiltonian"
# The deviation of H that counts as an error of 1 (see the module).
MARGIN = 100.0


def per_interval(values: np.ndarray, interval: np.ndarray, count: int) -> np.ndarray:
    """The largest of ``values`` in each of ``count`` intervals (see the module's example)."""
    out = np.zeros(count)
    np.maximum.at(out, interval, values)
    return out


def deviations(problem: Problem, solved: MeshSolve) -> dict[int, np.ndarray]:
    """Each measured phase's deviation of H from its mean along each arc (:func:`arcs_of`,
    at the switches found on the solve), per interval (relative to its terms, over
    ``MARGIN``, times ``min(1, |J|)``; 0 on an interval left out), by the phase's position in
    ``solved.accuracy`` (see the module); empty where nothing is measured."""
    solution = solved.solution
    transcription = solved.transcription
    if not solution.costates:
        return {}
    measured = [
        position
        for position, phase_map in enumerate(transcription.phases)
        if _measured(phase_map, solution.costates) and not _held(problem, solved, position)
    ]
    # Nothing measured (no free time): the slopes (two symbolic Jacobians, made when first
    # read) are not made.
    if not measured or transcription.integral_slopes is None:
        return {}
    weights = _integral_weights(problem, solved)
    if weights is None:
        return {}
    statics = np.array(list(transcription.static_values(solved.z).values()))
    # In the objective's own measure (relative to max(1, |J|)): a deviation of H by e of its
    # terms can move J by about e |J|. Without it, a brachistochrone in a time unit of 1e3
    # (J = 5e-6, its costates held by IPOPT's absolute dual tolerance to 1 % of themselves)
    # was refined 14 times for an H that varied by 1e-2, its objective right to 1e-10.
    objective = abs(float(solution.objective_value))
    size = min(1.0, objective) if np.isfinite(objective) else 1.0
    times = _switch_times(problem, solution)
    found = {}
    for position in measured:
        phase_map = transcription.phases[position]
        mesh = phase_map.grid.mesh
        t0, tf = phase_map.times(solved.z)
        edges = t0 + (tf - t0) * np.asarray(mesh.boundaries, dtype=float)
        knots = _knot_crossings(problem, solution, position, phase_map)
        arcs = arcs_of(edges, mesh.free, [*times.get(position, ()), *knots])
        deviation = _phase_deviation(problem, solved, phase_map, weights, statics, arcs)
        if deviation is not None:
            found[position] = size * deviation
    return found


@dataclass(frozen=True)
class Arcs:
    """A phase's intervals as the arcs along which its Hamiltonian is measured: ``skipped``,
    the intervals that hold a switch inside (not measured), and ``cuts``, the interior
    boundaries at a switch that the NLP does not move (H is not compared across them); a
    switch at a free boundary joins the arcs either side.

    >>> from judo.interesso.assessment.hamiltonian import Arcs
    >>> Arcs(frozenset({1}), frozenset({3})).labels(5)
    [0, -1, 1, 2, 2]
    """

    skipped: frozenset[int] = frozenset()
    cuts: frozenset[int] = frozenset()

    def labels(self, intervals: int) -> list[int]:
        """Each interval's arc (numbered from 0 along the phase), -1 where it is skipped
        (see the class's example)."""
        labels: list[int] = []
        arc = -1
        for k in range(intervals):
            if k in self.skipped:
                labels.append(-1)
                continue
            if arc < 0 or labels[-1] < 0 or k in self.cuts:
                arc += 1
            labels.append(arc)
        return labels


def arcs_of(edges: np.ndarray, free: Sequence[int], times: Sequence[float]) -> Arcs:
    """The arcs of a phase of interval boundaries ``edges`` (in time), of which those at the
    indices ``free`` are the NLP's variables, with switches at ``times``: a switch within
    ``NEAR`` of its interval's width from a boundary is on it (a cut unless the boundary is
    free, nothing at the phase's ends), else its interval is skipped.

    >>> import numpy as np
    >>> from judo.interesso.assessment.hamiltonian import arcs_of
    >>> arcs = arcs_of(np.array([0.0, 1.0, 2.0, 3.0, 4.0]), (2,), [0.5, 2.0, 3.0 + 1e-9])
    >>> sorted(arcs.skipped), sorted(arcs.cuts), arcs.labels(4)
    ([0], [3], [-1, 0, 0, 1])
    """
    edges = np.asarray(edges, dtype=float)
    last = edges.size - 1
    skipped, cuts = set(), set()
    for time in times:
        k = int(np.clip(np.searchsorted(edges, time, side="right") - 1, 0, last - 1))
        width = edges[k + 1] - edges[k]
        nearest = k if time - edges[k] <= edges[k + 1] - time else k + 1
        if abs(time - edges[nearest]) > NEAR * width:
            skipped.add(k)
        elif 0 < nearest < last and nearest not in free:
            cuts.add(nearest)
    return Arcs(frozenset(skipped), frozenset(cuts))


def _switch_times(problem: Problem, solution: Solution) -> dict[int, list[float]]:
    """The times of every switch, junction, arc end and kink crossing found on the
    solution (:func:`judo.interesso.switching.junctions.switches_of`), by phase."""
    times: dict[int, list[float]] = {}
    for switch in switches_of(problem, solution):
        if np.isfinite(switch.time):
            times.setdefault(switch.phase, []).append(float(switch.time))
    return times


def _knot_crossings(
    problem: Problem, solution: Solution, phase: int, phase_map: PhaseMap
) -> list[float]:
    """The times at which an argument of a linear table (``interpolant(..., method="linear")``)
    in the phase's dynamics, path constraints or integrands crosses one of the table's knots,
    between the phase's nodes (linearly interpolated). The table's slope jumps there, and the
    discrete H with it where the crossing falls inside an interval, as at a kink of ``fmax``
    (whose crossings ``switches_of`` finds): on the river crossing through a linear table
    (examples/river_crossing.py), H varied by 1.5e-4 to 3.9e-4 of its terms on every mesh to
    84 intervals, its objective confirmed by the check to 1e-8."""
    trajectory = node_trajectory(problem, solution, phase)
    if trajectory is None or phase_map.functions is None:
        return []
    supports = trajectory.supports
    times = np.unique(np.concatenate([np.asarray(t, dtype=float) for t in supports]))
    sources = [problem.dynamics[index].rhs for index in phase_map.states]
    sources += [problem.constraints[k].function for k in phase_map.functions.path]
    sources += [node.argument for node in phase_map.functions.integrals]
    found: list[float] = []
    for source in sources:
        for node in walk(source):
            if not isinstance(node, Lookup) or getattr(node.table, "method", None) != "linear":
                continue
            for argument, axis in zip(node.arguments, getattr(node.table, "grid", ())):
                values = argument_values(argument, solution, times)
                if values is not None:
                    found += _crossings_of(times, values, np.asarray(axis, dtype=float))
    return found


def _crossings_of(times: np.ndarray, values: np.ndarray, knots: np.ndarray) -> list[float]:
    """Where ``values`` (at ``times``) cross each of ``knots``, linearly interpolated between
    the times (at a time where they equal a knot, that time)."""
    found: list[float] = []
    for knot in knots:
        gap = values - knot
        found += [float(t) for t in times[gap == 0.0]]
        change = np.flatnonzero(gap[:-1] * gap[1:] < 0.0)
        share = gap[change] / (gap[change] - gap[change + 1])
        found += (times[change] + share * (times[change + 1] - times[change])).tolist()
    return found


def with_hamiltonian(phase: PhaseAccuracy, deviation: np.ndarray) -> PhaseAccuracy:
    """``phase`` with the Hamiltonian's deviation per interval as one more measured column.

    >>> import numpy as np
    >>> from judo.interesso.assessment.accuracy import PhaseAccuracy
    >>> from judo.interesso.assessment.hamiltonian import with_hamiltonian
    >>> phase = PhaseAccuracy("t", ("x",), np.array([0.0, 1.0]), np.array([[1e-9]]))
    >>> with_hamiltonian(phase, np.array([3e-6])).by_kind()
    {'dynamics': 1e-09, 'hamiltonian': 3e-06}
    """
    others = phase.other_errors
    column = deviation.reshape(-1, 1)
    table = column if others is None or others.size == 0 else np.hstack([others, column])
    return PhaseAccuracy(
        phase.phase,
        phase.states,
        phase.edges,
        phase.errors,
        phase.scale,
        (*phase.others, "the Hamiltonian's constancy"),
        table,
        (*phase.kinds, KIND),
        phase.integrals,
        phase.overshoot,
    )


def _measured(phase_map: PhaseMap, costates: dict) -> bool:
    """Whether the phase has a free time, states with costates and no explicit time."""
    functions = phase_map.functions
    if functions is None or not phase_map.states or not (phase_map.t0_free or phase_map.tf_free):
        return False
    if any(index not in costates for index in phase_map.states):
        return False
    function = functions.function
    return not any(function.which_depends(function.name_in(2), function.name_out(), 1, False))


def _held(problem: Problem, solved: MeshSolve, position: int) -> bool:
    """Whether the phase at ``position`` was solved on Gauss points with a path equality
    (its states held on a surface, such as goddard_three_phase's singular arc): there the
    Gauss costates do not give a constant H where the solve is right. On that arc, its
    objective 7.3e-9 off, H rippled by 2e-3 of its terms in every interval on 20 intervals of
    Gauss(4) and 8.5e-4 on 50, falling only as the intervals' width, and on Gauss(3) x 10 by
    all of its terms, so that the refinement went on without end (OTHER_LIMIT after 207 and
    905 iterations); RadauIIA's on the same arc stay within 4e-8 of its terms. The check on
    halved meshes still measures such a solve's objective."""
    if solved.family is not Gauss:
        return False
    index = problem.phases[position].index
    return any(
        constraint.kind is ConstraintKind.PATH
        and constraint.phase == index
        and isinstance(constraint.set, EqualTo)
        for constraint in problem.constraints
    )


def _integral_weights(problem: Problem, solved: MeshSolve) -> np.ndarray | None:
    """The slope of the boundary Lagrangian in each integral (in the NLP's order), or None
    where a boundary constraint on an integral has no dual."""
    transcription: Transcription = solved.transcription
    values = {key: value for phase in solved.accuracy for key, value in phase.integrals.items()}
    integrals = np.array([values.get(id(node), 0.0) for node in transcription.integrals])
    parts = [np.asarray(solved.z[b.start : b.stop], dtype=float) for b in transcription.columns]
    objective, constraints = transcription.integral_slopes(*parts, integrals)  # type: ignore[misc]
    weights = np.asarray(objective, dtype=float).reshape(-1)
    positions = transcription.boundary_positions
    slopes = np.asarray(constraints, dtype=float).reshape(len(positions), weights.size)
    for row, position in enumerate(positions):
        if not np.any(slopes[row]):
            continue
        dual = solved.solution.duals.get(problem.constraints[position].key)
        if not isinstance(dual, float):
            return None
        weights = weights + dual * slopes[row]
    return weights


def _phase_deviation(
    problem: Problem,
    solved: MeshSolve,
    phase_map: PhaseMap,
    weights: np.ndarray,
    statics: np.ndarray,
    arcs: Arcs,
) -> np.ndarray | None:
    """H's deviation from its arc's mean on the phase's assessment points, per interval (0 on
    the intervals ``arcs`` skips), relative to the size of its terms on the measured ones."""
    hamiltonian, sizes, rule = _phase_hamiltonian(problem, solved, phase_map, weights, statics)
    intervals = phase_map.grid.mesh.intervals
    arc = np.asarray(arcs.labels(intervals))[rule.interval]
    kept = arc >= 0
    scale = float(np.max(sizes[kept])) if np.any(kept) else 0.0
    if not np.isfinite(scale) or scale == 0.0:
        return None
    deviation = np.zeros(hamiltonian.size)
    for label in np.unique(arc[kept]):
        on = arc == label
        mean = float(np.sum(hamiltonian[on] * rule.weights[on]) / np.sum(rule.weights[on]))
        deviation[on] = np.abs(hamiltonian[on] - mean) / (MARGIN * scale)
    return per_interval(deviation, rule.interval, intervals)


def _phase_hamiltonian(
    problem: Problem,
    solved: MeshSolve,
    phase_map: PhaseMap,
    weights: np.ndarray,
    statics: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, Any]:
    """H and the size of its terms (``sum |w g| + sum |lambda f|``) on the phase's assessment
    points, and their rule."""
    rule = phase_map.grid.assessment()
    times, values = _on_rule(problem, solved, phase_map, rule, statics)
    dynamics, integrands = values.dynamics, values.integrands
    costates = np.array([solved.solution.costates[i](times) for i in phase_map.states])
    order = {id(node): k for k, node in enumerate(solved.transcription.integrals)}
    own = np.array([weights[order[id(node)]] for node in phase_map.functions.integrals])  # type: ignore[union-attr]
    running = own @ integrands if own.size else np.zeros(times.size)
    hamiltonian = running + np.sum(costates * dynamics, axis=0)
    sizes = (np.abs(own) @ np.abs(integrands) if own.size else 0.0) + np.sum(
        np.abs(costates * dynamics), axis=0
    )
    return hamiltonian, np.broadcast_to(sizes, hamiltonian.shape), rule


def _on_rule(
    problem: Problem, solved: MeshSolve, phase_map: PhaseMap, rule: Any, statics: np.ndarray
) -> tuple[np.ndarray, PointValues]:
    """The times of ``rule``'s points and the phase function there, on the solve's point: as
    the assessment evaluated them when it did on this rule and point, else evaluated."""
    for accuracy, assessed in zip(solved.accuracy, solved.transcription.phases):
        evaluated: RuleValues | None = accuracy.evaluated
        if assessed is phase_map and evaluated is not None and evaluated.matches(rule, solved.z):
            return evaluated.times, evaluated.values
    z = solved.z
    t0, tf = phase_map.times(z)
    states, controls = phase_map.state_values(z), phase_map.control_values(z)
    x, _, u = polynomials_at(problem, phase_map, rule, states, controls)
    times = t0 + (tf - t0) * rule.tau
    return times, evaluate_at(phase_map, statics, [(x, u, times)])[0]
