"""The switches of a whole solved problem: its controls' (:mod:`judo.interesso.switching.switches`),
the junctions of its path constraints, the arcs of its states on their bounds, and the
crossings of its kinks (:mod:`judo.interesso.switching.kinks`).

A path constraint's junction is where it becomes active or inactive (the controls kink there,
as on a mixed constraint's boundary arc), found from the constraint's own values at the nodes;
a state's arc on a bound is reported by its first and last node on it.

>>> from judo.interesso import Optimizer
>>> from judo.problems import problem
>>> from judo.interesso.switching.junctions import switches_of
>>> dop = problem("min_fuel_double_integrator").build(Optimizer(tolerance=None))
>>> dop.optimize()
>>> sorted({str(switch.kind) for switch in switches_of(dop.problem, dop.solution)})
['bang-bang', 'jump']
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from judo.interesso.assessment.scales import state_floors
from judo.interesso.refinement.ph import MANY_STATES
from judo.interesso.switching.kinks import argument_values, crossings, node_trajectory
from judo.interesso.switching.switches import find_switches
from judo.interface.expressions import VariableRef, walk
from judo.interface.problem import ConstraintKind
from judo.interface.switches import (
    ConstraintSource,
    Switch,
    SwitchKind,
    SwitchSource,
    VariableSource,
)

__all__ = ["ON_BOUND", "on_bound", "switches_of"]


def switches_of(problem, solution) -> list[Switch]:  # noqa: ANN001
    """The switches of every bounded control of a solved problem (a judo ``Problem`` and the
    ``Solution`` of interesso, whose control trajectories are piecewise polynomials).

    >>> from judo.interesso import Optimizer
    >>> from judo.problems import problem
    >>> dop = problem("double_integrator_irrational_switch").build(Optimizer(tolerance=None))
    >>> dop.optimize()
    >>> from judo.interesso.switching.junctions import switches_of
    >>> switches = switches_of(dop.problem, dop.solution)
    >>> [(str(s.kind), str(s.source), round(s.time, 2)) for s in switches]
    [('bang-bang', 'u', 0.22)]
    """
    found: list[Switch] = []
    for phase, variable, trajectory in _on_nodes(problem, solution, problem.controls):
        found.extend(
            find_switches(
                trajectory.edges,
                trajectory.supports,
                trajectory.node_values,
                variable.lower,
                variable.upper,
                VariableSource(variable.index, variable.name),
                phase,
                held=len(problem.states(phase)) >= MANY_STATES,
            )
        )
    found = _at_arcs(problem, solution, found)
    found.extend(_path_junctions(problem, solution))
    found.extend(_state_arcs(problem, solution))
    found.extend(crossings(problem, solution))
    return sorted(found, key=lambda s: (s.phase, s.time))


# A state within this of its bound, relative to its scale (the assessment's, floor + max |x|:
# judo.interesso.assessment.scales; for a path constraint the same, its bound's size at most 1
# for the floor, so that the typing is the same in every unit), at every node of an interval
# beside a control's jump is on a boundary arc there: the jump is the arc's junction. (Looser
# than ON_BOUND: with the junction inside an interval, the discrete arc ripples below the bound,
# the control chattering between the nodes: measured 4e-7 on a speed limit, but 3.6e-5 on the
# first mesh of the random families' speed_limited_min_time #270 and 1.3e-5 after its smoothing
# penalty, where 1e-5 left the jump untyped on every mesh and the penalty's effect above the
# tolerance, an honest failure 5.1e-6 off.)
NEAR_ARC = 1e-4
# The arc is looked for in the interval beside the one holding the jump and in the next: the
# jump's estimate can fall on the boundary before the interval where the state reaches its
# bound, an interval early (speed_limited_min_time #990: its entry at 0.684862, on the
# boundary, the speed reaching its limit in the interval after it: an honest failure 5.7e-6
# off, the jump untyped and the thrust chattering as #270's).
ARC_REACH = 2


def _at_arcs(problem, solution, found: list[Switch]) -> list[Switch]:  # noqa: ANN001
    """``found`` (a control's switches) with each jump from a bound onto a state's boundary
    arc, or off one onto a bound, typed ``"arc junction"``: a state (or a path constraint of
    the states alone) is on its bound at every node of one of the two intervals after the
    interval holding the jump (before, for a jump onto a bound)."""
    typed = []
    for switch in found:
        source = switch.source
        if switch.kind is SwitchKind.JUMP and isinstance(source, VariableSource):
            bounds = (problem.variables[source.index].lower, problem.variables[source.index].upper)
            entry = switch.before in bounds
            arc = None
            if entry or switch.after in bounds:
                arc = _arc_beside(problem, solution, switch, 1 if entry else -1)
            if arc is not None:
                switch = dataclasses.replace(switch, kind=SwitchKind.ARC_JUNCTION, arc=arc)
        typed.append(switch)
    return typed


def _arc_beside(
    problem,  # noqa: ANN001
    solution,  # noqa: ANN001
    switch: Switch,
    side: int,
) -> tuple[VariableSource | ConstraintSource, float] | None:
    """The state, or path constraint of the states alone, of the switch's phase on its bound
    at every node of one of the ``ARC_REACH`` intervals next to the one holding the switch, on
    ``side`` (1: after, -1: before), and the bound; None if there is none."""
    trajectory = node_trajectory(problem, solution, switch.phase)
    if trajectory is None:
        return None
    edges = np.asarray(trajectory.edges)
    k = int(np.clip(np.searchsorted(edges, switch.time, side="right") - 1, 0, edges.size - 2))
    for offset in range(1, ARC_REACH + 1):
        interval = k + side * offset
        if not 0 <= interval < edges.size - 1:
            return None
        arc = _on_arc(problem, solution, switch.phase, interval, trajectory.supports)
        if arc is not None:
            return arc
    return None


def _on_arc(
    problem,  # noqa: ANN001
    solution,  # noqa: ANN001
    phase: int,
    k: int,
    supports,  # noqa: ANN001
) -> tuple[VariableSource | ConstraintSource, float] | None:
    """The state, or path constraint of the states alone, of ``phase`` on its bound (within
    ``NEAR_ARC`` of its scale) at every node of interval ``k``, and the bound; None if none."""
    states = problem.states(phase)
    for index, floor in zip(states, state_floors(problem, states)):
        variable, values = problem.variables[index], solution.trajectories[index]
        if not hasattr(values, "node_values"):
            continue
        scale = floor + float(np.max(np.abs(np.concatenate(values.node_values))))
        nodes = np.asarray(values.node_values[k], dtype=float)
        for bound in (variable.lower, variable.upper):
            if math.isfinite(bound) and np.all(np.abs(nodes - bound) <= NEAR_ARC * scale):
                return VariableSource(index, variable.name), bound
    controls = set(problem.controls(phase))
    for constraint in problem.constraints:
        if constraint.kind is not ConstraintKind.PATH or constraint.phase != phase:
            continue
        leaves = walk(constraint.function)
        if any(isinstance(n, VariableRef) and n.index in controls for n in leaves):
            continue
        values = _constraint_values(constraint, solution, supports)
        if values is None:
            continue
        largest = float(np.max(np.abs(np.concatenate(values))))
        for bound in constraint.set.bounds():
            scale = min(1.0, abs(bound) or 1.0) + largest
            if math.isfinite(bound) and np.all(np.abs(values[k] - bound) <= NEAR_ARC * scale):
                return ConstraintSource(constraint.key, constraint.name), bound
    return None


# A state node is on its bound when within this much of it, relative to 1 + max |x| (IPOPT
# holds an active bound to about 1e-8 of it).
ON_BOUND = 1e-7


def on_bound(values: np.ndarray, bound: float, scale: float) -> np.ndarray:
    """Which of a state's node values are on ``bound`` (within ``ON_BOUND`` of ``scale``).

    >>> import numpy as np
    >>> from judo.interesso.switching.junctions import on_bound
    >>> on_bound(np.array([1.0, 1.0 - 1e-9, 0.9]), 1.0, 2.0).tolist()
    [True, True, False]
    """
    return np.abs(values - bound) <= ON_BOUND * scale


def _state_arcs(problem, solution) -> list[Switch]:  # noqa: ANN001
    """The entries and exits of each state's boundary arcs: a run of nodes on a bound over at
    least one whole interval (a state constraint's junctions, where the control kinks), each
    at its run's first or last node (the free boundary put there finds the junction)."""
    found: list[Switch] = []
    for phase, variable, trajectory in _on_nodes(problem, solution, problem.states):
        supports, node_values = trajectory.supports, trajectory.node_values
        times = np.concatenate([t[:-1] for t in supports] + [supports[-1][-1:]])
        values = np.concatenate([v[:-1] for v in node_values] + [node_values[-1][-1:]])
        scale = 1.0 + float(np.max(np.abs(values)))
        for bound in (variable.lower, variable.upper):
            if not math.isfinite(bound):
                continue
            on = on_bound(values, bound, scale)
            source = VariableSource(variable.index, variable.name)
            found.extend(_arcs(on, times, trajectory.edges, source, bound, phase))
    return found


def _on_nodes(problem, solution, indices):  # noqa: ANN001, ANN202
    """``(phase, variable, trajectory)`` of each variable of ``indices(phase)`` (the phase's
    states or controls) whose trajectory is a polynomial on nodes."""
    for phase in range(len(problem.phases)):
        for index in indices(phase):
            trajectory = solution.trajectories.get(index)
            if trajectory is not None and hasattr(trajectory, "supports"):
                yield phase, problem.variables[index], trajectory


def _arcs(
    on: np.ndarray,
    times: np.ndarray,
    edges: np.ndarray,
    source: SwitchSource,
    bound: float,
    phase: int,
) -> list[Switch]:
    """The interior runs of ``on`` (not at a phase end) that cover a whole interval."""
    found = []
    change = np.flatnonzero(np.diff(on.astype(int)))
    starts = [i + 1 for i in change if not on[i]]
    stops = [i for i in change if on[i]]
    for first in starts:
        last = next((i for i in stops if i >= first), None)
        if last is None:
            continue
        entry, exit_ = float(times[first]), float(times[last])
        edges = np.asarray(edges)
        if not np.any((edges[:-1] >= entry - 1e-12) & (edges[1:] <= exit_ + 1e-12)):
            continue
        width = exit_ - entry
        found.append(Switch(entry, source, SwitchKind.ARC_ENTRY, math.nan, bound, phase, width))
        found.append(Switch(exit_, source, SwitchKind.ARC_EXIT, bound, math.nan, phase, width))
    return found


def _path_junctions(problem, solution) -> list[Switch]:  # noqa: ANN001
    """Where a path constraint becomes active or inactive, from its own values at the nodes
    (on a boundary arc it is at its bound to IPOPT's accuracy; off it, its values, continued
    from the nearest interval wholly off the bound, reach the bound at the junction, where
    the controls kink, as on a mixed constraint's boundary arc), each bound of the constraint
    read as a control's lower bound 0. A constraint is looked at only where its multiplier
    density (``solution.duals``, by the constraint's key) is nonzero somewhere: an inactive
    one has no junctions. A constraint of the states alone is a state constraint: its boundary
    arc's ends are reported as ``"arc entry"`` and ``"arc exit"``, as a state bound's are."""
    found: list[Switch] = []
    duals = getattr(solution, "duals", None) or {}
    controls = {i for phase in range(len(problem.phases)) for i in problem.controls(phase)}
    for constraint in problem.constraints:
        density = duals.get(constraint.key)
        if density is None or not hasattr(density, "node_values"):
            continue
        top = max((float(np.max(np.abs(v))) for v in density.node_values if np.size(v)), default=0)
        if not top > 0 or not np.isfinite(top):
            continue
        phase = constraint.phase if constraint.phase is not None else 0
        mixed = any(
            isinstance(node, VariableRef) and node.index in controls
            for node in walk(constraint.function)
        )
        values = _constraint_values(constraint, solution, density.supports)
        if values is None:
            continue
        if not mixed:
            found.extend(_constraint_arcs(constraint, density, values, phase))
            continue
        for bound, sign in zip(constraint.set.bounds(), (1.0, -1.0)):
            if not math.isfinite(bound):
                continue
            slack = [np.maximum(sign * (v - bound), 0.0) for v in values]
            largest = max((float(s.max()) for s in slack if s.size), default=0.0)
            if not largest > 0:
                continue
            # The upper "bound" twice the largest slack: never taken as reached.
            times = np.concatenate([np.asarray(t, dtype=float) for t in density.supports])
            gaps = np.concatenate(slack)
            source = ConstraintSource(constraint.key, constraint.name)
            for switch in find_switches(
                density.edges, density.supports, slack, 0.0, 2 * largest, source, phase
            ):
                # The constraint's values either side: the bound on the active side, on the
                # other the largest of its three nodes nearest the junction.
                left = gaps[times < switch.time][-3:]
                right = gaps[times > switch.time][:3]
                sides = [float(np.max(side)) if side.size else 0.0 for side in (left, right)]
                sides[int(np.argmin(sides))] = 0.0
                found.append(
                    dataclasses.replace(
                        switch,
                        before=bound + sign * sides[0],
                        after=bound + sign * sides[1],
                    )
                )
    return found


def _constraint_arcs(constraint, density, values, phase: int) -> list[Switch]:  # noqa: ANN001
    """A state constraint's boundary arcs, as a state bound's (:func:`_state_arcs`)."""
    times = np.concatenate([np.asarray(t, dtype=float) for t in density.supports])
    flat = np.concatenate(values)
    scale = 1.0 + float(np.max(np.abs(flat)))
    found: list[Switch] = []
    for bound in constraint.set.bounds():
        if math.isfinite(bound):
            on = on_bound(flat, bound, scale)
            source = ConstraintSource(constraint.key, constraint.name)
            found.extend(_arcs(on, times, density.edges, source, bound, phase))
    return found


def _constraint_values(constraint, solution, supports) -> list[np.ndarray] | None:  # noqa: ANN001
    """A path constraint's function at each interval's nodes, on the solution (None where it
    cannot be evaluated there)."""
    values = [
        argument_values(constraint.function, solution, np.asarray(t, dtype=float)) for t in supports
    ]
    return None if any(v is None for v in values) else values  # type: ignore[return-value]
