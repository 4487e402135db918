"""Switches put on the mesh: boundaries at them, made free, with the control pinned beside.

:mod:`judo.interesso.switching.switches` finds the switches of a solved mesh; this module makes the
next
mesh from them. :func:`mesh_with_switches` puts a boundary at each (moving the nearest, else
splitting); :func:`freed` makes those boundaries NLP variables with the control held at its
bound on the interval either side (the switch point approach); :func:`guarded` holds state
bounds between the nodes where they were overshot; :func:`refine_at_switches` is the
refinement step that does all this instead of raising or splitting an interval that holds a
switch.

>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.switching.switch_mesh import mesh_with_switches
>>> mesh_with_switches(Mesh.uniform(3, 3), [0.5]).boundaries
(0.0, 0.3333333333333333, 0.5, 0.6666666666666666, 1.0)
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np

from judo.interesso.mesh import Mesh
from judo.interesso.switching.junctions import on_bound
from judo.interface.switches import ConstraintSource, KinkSource, Switch, SwitchKind, VariableSource

__all__ = [
    "apart_from_controls",
    "at_free_boundaries",
    "freed",
    "guarded",
    "mesh_with_switches",
    "phase_taus",
    "placeable",
    "refine_at_switches",
]

# A switch nearer a boundary than this fraction of its interval is taken as on it: the
# boundary is moved, and the intervals either side are refined as smooth ones.
NEAR = 1e-3
# A boundary nearer a switch than this fraction of its interval is moved to it (else the
# interval is split there).
MOVE = 0.35


def mesh_with_switches(
    mesh: Mesh,
    taus: Sequence[float],
    degree: int | None = None,
    smallest: float = 1e-6,
    kept: Sequence[float] = (),
) -> Mesh:
    """The mesh with a boundary at each of ``taus`` (normalised times in (0, 1)).

    The nearest boundary is moved to a switch when it is within ``MOVE`` of the interval's
    width on that side (and is not the phase's end, nor a boundary already placed at another
    switch); otherwise the interval that holds it is split there. The intervals either side of
    a split keep the interval's degree (or take ``degree``). A switch within ``smallest`` of a
    boundary (or of the ends) changes nothing. A boundary at one of ``kept`` (the times of
    ``x.at(...)`` terms) never moves.

    >>> from judo.interesso.switching.switch_mesh import mesh_with_switches
    >>> from judo.interesso.mesh import Mesh
    >>> mesh_with_switches(Mesh.uniform(4, 3), [0.26, 0.6]).boundaries
    (0.0, 0.26, 0.5, 0.6, 0.75, 1.0)
    """
    edges = list(mesh.boundaries)
    degrees = list(mesh.degrees)
    # Indices of boundaries put at switches, or kept where they are.
    placed = {i for i, edge in enumerate(edges) if any(abs(edge - k) < 1e-12 for k in kept)}
    for tau in sorted(float(t) for t in taus):
        if not smallest < tau < 1.0 - smallest:
            continue
        k = _interval_of(edges, tau)
        left, right = edges[k], edges[k + 1]
        if min(tau - left, right - tau) <= smallest:
            near = k if tau - left <= right - tau else k + 1
            if 0 < near < len(edges) - 1 and near not in placed:
                edges[near] = tau  # a small move: the switch time's last digits
            placed.add(near)
            continue
        width = right - left
        candidates = []
        if k != 0 and k not in placed and tau - left < MOVE * width:
            # Moving boundary k right must leave interval k - 1 at least as wide as before.
            candidates.append((tau - left, k))
        if k + 1 != len(edges) - 1 and k + 1 not in placed and right - tau < MOVE * width:
            candidates.append((right - tau, k + 1))
        if candidates:
            _, index = min(candidates)
            edges[index] = tau
            placed.add(index)
            continue
        edges.insert(k + 1, tau)
        degrees.insert(k + 1, degrees[k] if degree is None else degree)
        if degree is not None:
            degrees[k] = degree
        placed = {i + 1 if i > k else i for i in placed} | {k + 1}
    edges[0], edges[-1] = 0.0, 1.0
    return Mesh(tuple(edges), tuple(degrees))


def freed(
    mesh: Mesh,
    switches: Sequence[Switch],
    t0: float,
    tf: float,
    controls: dict[int, tuple[int, float, float]],
    paths: dict[int, tuple[int, float, float]] | None = None,
    kept: Sequence[float] = (),
    states: dict[int, int] | None = None,
) -> Mesh:
    """The mesh with a free boundary at each switch already on a boundary, and the control
    pinned to its bound on the interval either side where it is at one: the switch point
    approach (Ross's knotting; Aghaee and Hager), in which the NLP moves the boundary to the
    switch. A boundary held fixed, by contrast, holds the control's jump or kink at itself
    wherever the true switch is; and a boundary made free without the pins lets the NLP put
    the jump between two nodes inside an interval and the boundary where the quadrature
    profits. ``controls`` gives, by variable index (a :class:`VariableSource`'s ``index``), each
    control's row among the phase's controls and its bounds; ``paths``, by constraint key (a
    :class:`ConstraintSource`'s ``key``), each path constraint's row among the phase's and its
    bounds: at a path constraint's kink, the constraint is held
    at its bound at the nodes of the active side (``Mesh.path_pins``); at a crossing of a kink's
    argument (a :class:`KinkSource`), the argument is held at zero at the boundary
    (``Mesh.kink_pins``); at an arc junction, the control is held at its bound on the bang
    side and the state (``states``: by variable index, its row among the phase's states;
    ``Mesh.state_pins``) or the state constraint (``Mesh.path_pins``) at its bound on the
    arc's side, so that the boundary is where the state reaches it. An interval that holds
    another switch is not pinned, and a boundary at one of ``kept`` is not freed.

    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.switching.switch_mesh import freed
    >>> from judo.interface.switches import Switch, VariableSource
    >>> switch = Switch(0.6, VariableSource(4, "u"), "bang-bang", 1.0, -1.0)
    >>> mesh = freed(Mesh((0.0, 0.3, 1.0), (3, 3)), [switch], 0.0, 2.0, {4: (0, -1.0, 1.0)})
    >>> mesh.free, mesh.pins
    ((1,), ((0, 0, 1.0, 'nodes'), (1, 0, -1.0, 'nodes')))
    """
    if not tf > t0:
        return mesh
    edges = np.asarray(mesh.boundaries)
    taus = [(s.time - t0) / (tf - t0) for s in switches]
    paths = paths or {}
    free = set(mesh.free)
    pins = {(k, i): (v, part) for k, i, v, part in mesh.pins}
    path_pins = {(k, i): v for k, i, v in mesh.path_pins}
    kink_pins = set(mesh.kink_pins)
    state_pins = {(k, i): v for k, i, v in mesh.state_pins}
    for switch, tau in zip(switches, taus):
        b = int(np.argmin(np.abs(edges - tau)))
        if not 0 < b < edges.size - 1 or any(abs(edges[b] - k) < 1e-12 for k in kept):
            continue
        narrower = min(edges[b] - edges[b - 1], edges[b + 1] - edges[b])
        if abs(edges[b] - tau) > NEAR * narrower:
            continue
        sides = [(b - 1, switch.before, "end"), (b, switch.after, "start")]
        if not all(_alone(edges, k, taus) for k, _, _ in sides):
            continue
        source = switch.source
        if isinstance(source, KinkSource):
            if not any(pin[0] == b for pin in kink_pins):
                free.add(b)
                kink_pins.add((b, source.position))
            continue
        if isinstance(source, ConstraintSource):
            pin = _path_pin(switch, sides, paths.get(source.key), path_pins)
            if pin is not None:
                free.add(b)
                path_pins[pin[0]] = pin[1]
            continue
        if not isinstance(source, VariableSource) or source.index not in controls:
            continue
        row, lower, upper = controls[source.index]
        bounds = (lower, upper)
        at_bound = [(k, v) for k, v, _ in sides if v in bounds]
        arc = None
        if switch.kind is SwitchKind.BANG_BANG and len(at_bound) == 2:
            held = [(k, row, v, "nodes") for k, v in at_bound]
        elif switch.kind is SwitchKind.ARC_JUNCTION and len(at_bound) == 1:
            # The bang side held at its bound, the arc's side on the state's.
            arc_side = sides[1][0] if at_bound[0][0] == sides[0][0] else sides[0][0]
            arc = _arc_pin(switch, arc_side, states or {}, paths, state_pins, path_pins)
            if arc is None:
                continue
            held = [(k, row, v, "nodes") for k, v in at_bound]
        elif switch.kind is SwitchKind.KINK and len(at_bound) == 1:
            bound = at_bound[0][1]
            held = [
                (k, row, v, "nodes") if v in bounds else (k, row, bound, part)
                for k, v, part in sides
            ]
        else:
            continue
        if any(pins.get(pin[:2], pin[2:]) != pin[2:] for pin in held):
            continue
        free.add(b)
        pins.update({pin[:2]: pin[2:] for pin in held})
        if arc is not None:
            kind, key, value = arc
            (state_pins if kind == "state" else path_pins)[key] = value
    if free == set(mesh.free):
        return mesh
    flat = tuple((k, i, v, part) for (k, i), (v, part) in pins.items())
    path_held = tuple((k, i, v) for (k, i), v in path_pins.items())
    state_held = tuple((k, i, v) for (k, i), v in state_pins.items())
    return dataclasses.replace(
        mesh,
        free=tuple(free),
        pins=flat,
        path_pins=path_held,
        state_pins=state_held,
        kink_pins=tuple(kink_pins),
    )


def _arc_pin(
    switch: Switch,
    interval: int,
    states: dict[int, int],
    paths: dict[int, tuple[int, float, float]],
    state_pins: dict[tuple[int, int], float],
    path_pins: dict[tuple[int, int], float],
) -> tuple[str, tuple[int, int], float] | None:
    """The pin ``(kind, (interval, row), bound)`` that holds an arc junction's state
    (``"state"``) or state constraint (``"path"``) at its bound on the arc's ``interval``, or
    None: no arc, not a state or path constraint of the phase, or the interval already held
    at another value."""
    if switch.arc is None:
        return None
    source, bound = switch.arc
    if isinstance(source, VariableSource) and source.index in states:
        key, held, kind = (interval, states[source.index]), state_pins, "state"
    elif isinstance(source, ConstraintSource) and source.key in paths:
        key, held, kind = (interval, paths[source.key][0]), path_pins, "path"
    else:
        return None
    if held.get(key, bound) != bound:
        return None
    return kind, key, bound


def _path_pin(
    switch: Switch,
    sides: list[tuple[int, float, str]],
    rows: tuple[int, float, float] | None,
    path_pins: dict[tuple[int, int], float],
) -> tuple[tuple[int, int], float] | None:
    """The path pin ``((interval, row), value)`` that holds a path constraint at its bound on
    the active side of its kink (``rows``: its row among the phase's path constraints and its
    bounds), or None: not a kink, not a constraint of the phase, not one side active, or that
    interval already held at another value."""
    if switch.kind is not SwitchKind.KINK or rows is None:
        return None
    row, lower, upper = rows
    active = [(k, v) for k, v, _ in sides if v in (lower, upper)]
    if len(active) != 1 or path_pins.get((active[0][0], row), active[0][1]) != active[0][1]:
        return None
    return (active[0][0], row), active[0][1]


def guarded(
    mesh: Mesh,
    problem,  # noqa: ANN001
    solution,  # noqa: ANN001
    phase: int,
    t0: float,
    tf: float,
    before: Mesh | None = None,
    tolerance: float = 1e-6,
    switches: Sequence[float] = (),
) -> Mesh:
    """The mesh with guards (``Mesh.guards``) where a state's polynomial left its bound
    between the nodes in ``solution`` by more than ``OVERSHOOT`` times the tolerance (an
    interval with a node on the bound, and its neighbours), and where ``before`` (the mesh
    solved) had them, so that a guard that worked is kept. The objective profits from an
    overshoot by about the bound's multiplier times it (on Bryson-Denham with l = 1/9, 9
    times it, relatively), so that an overshoot of a hundredth of the tolerance is left.
    (The same for path constraints, where their multipliers are not zero, was measured worse
    on rayleigh_mixed: its error rose from 6e-5 to 8e-4 and stalled.)

    >>> from judo.interesso.switching.switch_mesh import guarded
    >>> from judo.interesso.mesh import Mesh
    >>> guarded(Mesh.uniform(2, 3), None, None, 0, 0.0, 1.0).guards  # nothing solved: none
    ()
    """
    if solution is None or not tf > t0:
        return mesh
    edges = np.asarray(mesh.boundaries)
    touched: set[int] = set()
    if before is not None and before.guards:
        old = np.asarray(before.boundaries)
        for k in before.guards:  # each old guarded interval, as the new intervals it spans
            inside = (edges[:-1] < old[k + 1] - 1e-12) & (edges[1:] > old[k] + 1e-12)
            touched |= set(np.flatnonzero(inside).tolist())
    for index in problem.states(phase):
        variable = problem.variables[index]
        trajectory = solution.trajectories.get(index)
        if trajectory is None or not hasattr(trajectory, "supports"):
            continue
        scale = 1.0 + float(np.max(np.abs(np.concatenate(trajectory.node_values))))
        for support, values in zip(trajectory.supports, trajectory.node_values):
            for bound in (variable.lower, variable.upper):
                if not math.isfinite(bound) or not np.any(on_bound(values, bound, scale)):
                    continue
                between = trajectory(np.linspace(support[0], support[-1], 4 * support.size + 1))
                side = 1.0 if bound == variable.upper else -1.0
                if float(np.max(side * (between - bound))) > OVERSHOOT * tolerance * scale:
                    touched |= _around(edges, support, t0, tf)
    guards = {k for k in touched if 0 <= k < mesh.intervals}
    control_guards = _control_overshoots(mesh, problem, solution, phase, t0, tf, before, switches)
    if not guards and not control_guards:
        return mesh
    return dataclasses.replace(mesh, guards=tuple(guards), control_guards=tuple(control_guards))


def _control_overshoots(
    mesh: Mesh,
    problem,  # noqa: ANN001
    solution,  # noqa: ANN001
    phase: int,
    t0: float,
    tf: float,
    before: Mesh | None,
    switches: Sequence[float],
) -> set[int]:
    """The intervals of ``mesh`` (and their neighbours) where a control's polynomial left its
    bounds between its nodes in ``solution`` by more than ``CONTROL_OVERSHOOT`` of its range,
    and those ``before`` guarded: its overshoot is applied clipped, as an actuator would, and
    a polynomial free to swing between its nodes (a fed-batch feed from -1.8 to 3.8 between
    nodes bounded by 0 and 2) keeps the dynamics' error at 0.1 however the interval is split.
    Not an interval that holds one of ``switches`` (the times put on the mesh), or is next to
    one: the jump's own overshoot and ringing, which the boundary placed there removes (guarded
    too, the triple integrator's bang-bang solve took 112 IPOPT iterations instead of 47, the
    guards taking their share of the pins' multipliers)."""
    edges = np.asarray(mesh.boundaries)
    touched: set[int] = set()
    if before is not None and before.control_guards:
        old = np.asarray(before.boundaries)
        for k in before.control_guards:
            inside = (edges[:-1] < old[k + 1] - 1e-12) & (edges[1:] > old[k] + 1e-12)
            touched |= set(np.flatnonzero(inside).tolist())
    for index in problem.controls(phase):
        variable = problem.variables[index]
        trajectory = solution.trajectories.get(index)
        lower, upper = variable.lower, variable.upper
        if trajectory is None or not hasattr(trajectory, "supports"):
            continue
        if not (math.isfinite(lower) and math.isfinite(upper)):
            continue
        for support in trajectory.supports:
            width = support[-1] - support[0]
            if any(support[0] - width <= time <= support[-1] + width for time in switches):
                continue
            between = trajectory(np.linspace(support[0], support[-1], 4 * support.size + 1))
            excess = float(np.max(np.maximum(between - upper, lower - between)))
            if excess > CONTROL_OVERSHOOT * (upper - lower):
                touched |= _around(edges, np.array([0.5 * (support[0] + support[-1])]), t0, tf)
    return {k for k in touched if 0 <= k < mesh.intervals}


# A control's polynomial that leaves its bounds between the nodes by more than this fraction
# of its range is guarded on the next mesh.
CONTROL_OVERSHOOT = 0.1


# A state's polynomial that leaves its bound between the nodes by more than this times the
# tolerance, relative to 1 + max |x|, is guarded on the next mesh.
OVERSHOOT = 1e-2


def _around(edges: np.ndarray, times: np.ndarray, t0: float, tf: float) -> set[int]:
    """The intervals (on normalised ``edges``) that hold ``times``, and their neighbours."""
    found: set[int] = set()
    for time in times:
        k = int(np.clip(np.searchsorted(edges, (time - t0) / (tf - t0)) - 1, 0, edges.size - 2))
        found |= {k - 1, k, k + 1}
    return found


def _alone(edges: np.ndarray, k: int, taus: Sequence[float]) -> bool:
    """Whether interval k holds no switch inside it (away from its ends)."""
    width = edges[k + 1] - edges[k]
    return not any(edges[k] + NEAR * width < tau < edges[k + 1] - NEAR * width for tau in taus)


def phase_taus(
    switches: Sequence[Switch],
    phase: int,
    t0: float,
    tf: float,
    bang_bang_only: bool = False,
    junctions: bool = False,
) -> list[float]:
    """The switches of one phase to put on its mesh, as normalised times on its [0, 1]: not
    those onto a chattering arc, not the jumps onto an interior arc (a singular arc's entry:
    a boundary there attracts the discrete jump, and the estimate then follows the boundary,
    measured drifting 2e-4 per refinement through the true junction on singular_tracking and
    3e-4 per refinement on singular_arc; on hang_glider early coarse-mesh estimates of its
    kinks were typed jumps, 1.5 s off), and only the bang-bang ones with ``bang_bang_only``
    (once the chattering remedy smooths the controls, which moves their junctions); a path
    constraint's kinks with ``junctions`` (see :func:`placeable`).

    >>> from judo.interesso.switching.switch_mesh import phase_taus
    >>> from judo.interface.switches import Switch, VariableSource
    >>> phase_taus([Switch(1.5, VariableSource(0, "u"), "bang-bang", 1.0, -1.0)], 0, 1.0, 3.0)
    [0.25]
    """
    if not tf > t0:
        return []
    placed = placeable(switches, phase, bang_bang_only, junctions)
    return [(s.time - t0) / (tf - t0) for s in placed]


# A switch found within this fraction of the narrower neighbouring interval of a free
# boundary is the one the boundary was freed for: the NLP put it there.
SNAP = 0.02


def at_free_boundaries(
    switches: Sequence[Switch], mesh: Mesh, phase: int, t0: float, tf: float
) -> list[Switch]:
    """``switches`` with each of ``phase`` near a free boundary of ``mesh`` (the mesh solved,
    its free boundaries where the NLP put them) moved onto it: the NLP's junction is kept, not
    the estimate from the solution's polynomials (measured on rayleigh_mixed: the estimate of
    a kink of a path constraint, continued from the inactive side, fell 5e-4 to 8e-4 before
    the free boundary, and a boundary cut there and freed again came back, the error
    alternating between 6.4e-6 and 1.2e-4 on the same mesh).

    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.switching.switch_mesh import at_free_boundaries
    >>> from judo.interface.switches import Switch, VariableSource
    >>> mesh = Mesh((0.0, 0.5, 1.0), (3, 3), free=(1,))
    >>> kink = Switch(0.998, VariableSource(0, "u"), "kink", 1.0, 0.9)
    >>> [s.time for s in at_free_boundaries([kink], mesh, 0, 0.0, 2.0)]
    [1.0]
    """
    if not tf > t0 or not mesh.free:
        return list(switches)
    edges = mesh.boundaries
    moved = []
    for switch in switches:
        tau = (switch.time - t0) / (tf - t0)
        for b in mesh.free if switch.phase == phase else ():
            narrower = min(edges[b] - edges[b - 1], edges[b + 1] - edges[b])
            if abs(tau - edges[b]) <= SNAP * narrower:
                switch = dataclasses.replace(switch, time=t0 + (tf - t0) * edges[b])
                break
        moved.append(switch)
    return moved


def apart_from_controls(
    switches: Sequence[Switch], mesh: Mesh, t0: float, tf: float
) -> list[Switch]:
    """``switches`` without a path constraint's junction in an interval that holds, or is
    next to one that holds, a switch of a control: the constraint's junction is then the
    control's switch (measured on min_fuel_double_integrator, whose ``up + um <= 1`` becomes
    active where ``up`` or ``um`` switches: both placed, the switches crowded each other's
    pins and Radau(3) x 10 ended at error 4.3e-6 where it passed without).

    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.switching.switch_mesh import apart_from_controls
    >>> from judo.interface.switches import ConstraintSource, Switch, VariableSource
    >>> switches = [Switch(0.51, VariableSource(0, "u"), "bang-bang", 1.0, 0.0),
    ...             Switch(0.52, ConstraintSource(1, "c"), "kink", 0.0, -1.0)]
    >>> [s.control for s in apart_from_controls(switches, Mesh.uniform(4, 3), 0.0, 1.0)]
    ['u']
    """
    if not tf > t0:
        return list(switches)
    edges = mesh.boundaries

    def interval(switch: Switch) -> int:
        return _interval_of(edges, (switch.time - t0) / (tf - t0))

    held = {interval(s) for s in switches if not s.constraint}
    near = {k + step for k in held for step in (-1, 0, 1)}
    return [s for s in switches if not s.constraint or interval(s) not in near]


def placeable(
    switches: Sequence[Switch], phase: int, bang_bang_only: bool = False, junctions: bool = False
) -> list[Switch]:
    """The switches of one phase that are put on its mesh (see :func:`phase_taus`). A state
    arc's entry and exit are reported, not placed: estimated at the arc's first and last node
    on the bound, a boundary there holds the junction at itself, and with the guards of the
    state bound the objective converged 4.4e-5 off hypersensitive_floor's optimum with the
    tolerance met (RadauIIA(3) x 10); pinning the state on the arc did not hold either. A path
    constraint's kinks are placed only with ``junctions`` (the switch point refinement, which
    makes their boundaries free with the constraint held active beside them): a fixed boundary
    at the estimate (the constraint's values, continued from the inactive side to its bound)
    holds the discrete junction near itself, and the estimate with it; on rayleigh_mixed the
    error then wandered between 2.6e-5 and 4e-4 over ten refinements (unplaced: 9.3e-5).

    >>> from judo.interesso.switching.switch_mesh import placeable
    >>> from judo.interface.switches import Switch, VariableSource
    >>> u = VariableSource(0, "u")
    >>> switches = [Switch(1.5, u, "jump", 1.0, 0.2), Switch(2.0, u, "kink", 1.0, 0.8)]
    >>> [str(switch.kind) for switch in placeable(switches, 0)]  # a jump is reported, not placed
    ['kink']
    """
    return [
        s
        for s in switches
        if s.phase == phase
        and (not s.chattering or s.kind is SwitchKind.ARC_JUNCTION)
        and (not s.constraint or (junctions and s.kind is SwitchKind.KINK))
        and s.kind not in (SwitchKind.JUMP, SwitchKind.ARC_ENTRY, SwitchKind.ARC_EXIT)
        and (
            s.kind in (SwitchKind.BANG_BANG, SwitchKind.ARC_JUNCTION, SwitchKind.CROSSING)
            or not bang_bang_only
        )
    ]


def refine_at_switches(
    mesh: Mesh,
    errors: np.ndarray,
    taus: Sequence[float],
    tolerance: float,
    refine,  # noqa: ANN001
    kept: Sequence[float] = (),
) -> Mesh:
    """The next mesh: the smooth refinement ``refine(mesh, errors)`` of the intervals that hold
    no switch, then a boundary at each switch (:func:`mesh_with_switches`).

    An interval with a switch inside (farther than ``NEAR`` of its width from its ends) is not
    raised or split for its error (a polynomial cannot converge there); the boundary put at
    the switch replaces that. When no other interval misses the tolerance, the mesh is only
    re-cut at the switches. A switch whose interval and its neighbours meet the tolerance is
    left where it is (the mesh resolves it already). A switch nearer a boundary than that
    moves it, and the intervals either side are refined for their errors as any other.

    >>> from judo.interesso.switching.switch_mesh import refine_at_switches
    >>> import numpy as np
    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.refinement import PHRefinement
    >>> mesh = Mesh.uniform(2, 4)
    >>> ph = lambda m, e: PHRefinement().refine(m, e, 1e-6)
    >>> refine_at_switches(mesh, np.array([1e-9, 1e-3]), [0.7], 1e-6, ph).boundaries
    (0.0, 0.5, 0.7, 1.0)
    """
    edges = np.asarray(mesh.boundaries)
    masked = np.array(errors, dtype=float, copy=True)
    inside = False
    needed = []
    for tau in taus:
        k = _interval_of(edges, tau)
        width = edges[k + 1] - edges[k]
        around = errors[max(k - 1, 0) : k + 2]
        if not (around.size and float(np.max(around)) > tolerance):
            continue  # the intervals about it meet the tolerance: nothing to mend there
        needed.append(tau)
        if min(tau - edges[k], edges[k + 1] - tau) > NEAR * width:
            masked[k] = 0.0
            inside = True
    if inside and not (masked.size and float(np.max(masked)) > tolerance):
        refined = mesh
    else:
        refined = refine(mesh, masked)
    return mesh_with_switches(refined, needed, kept=kept)


def _interval_of(edges: Sequence[float] | np.ndarray, tau: float) -> int:
    """The interval of the boundaries ``edges`` that holds ``tau`` (the last for its end)."""
    return int(np.clip(np.searchsorted(edges, tau, side="right") - 1, 0, len(edges) - 2))
