"""Switches made free: the boundaries at switches made NLP variables, with the control (or a
path constraint, a kink's argument, an arc's state) pinned beside them, the switch point
approach (Ross's knotting; Aghaee and Hager). The boundaries were put at the switches by
:mod:`~judo.interesso.switching.switch_mesh`.

>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.switching.free_boundaries import freed
>>> freed(Mesh.uniform(2, 3), [], 0.0, 1.0, {}).free
()
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from judo.interesso.mesh import Mesh
from judo.interesso.refinement.ph import MANY_STATES
from judo.interesso.switching.switch_mesh import NEAR
from judo.interface.switches import ConstraintSource, KinkSource, Switch, SwitchKind, VariableSource

__all__ = ["freed"]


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

    A kink's arc meets the bound, so that its value on the arc's side is the bound but for
    rounding (:func:`~judo.interesso.switching.switches.find_switches` reports it one rounding
    step inside). On a phase of ``MANY_STATES`` states or more (``states``) that side is read
    as the arc's, and the kink is always freed; on a smaller phase a value within rounding of
    the bound reads as at the bound on both sides, and the kink is not freed (see
    :func:`_at_bound`).

    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.switching.free_boundaries import freed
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
    exact = len(states or {}) >= MANY_STATES
    for switch, tau in zip(switches, taus):
        b = _boundary_at(edges, tau, kept)
        if b is None:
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
            pin = _path_pin(switch, sides, paths.get(source.key), path_pins, exact)
            if pin is not None:
                free.add(b)
                path_pins[pin[0]] = pin[1]
            continue
        if not isinstance(source, VariableSource) or source.index not in controls:
            continue
        arcs = (states or {}, paths)
        decided = _control_pins(
            switch, sides, controls[source.index], arcs, (state_pins, path_pins), exact
        )
        if decided is None:
            continue
        held, arc = decided
        if any(pins.get(pin[:2], pin[2:]) != pin[2:] for pin in held):
            continue
        free.add(b)
        pins.update({pin[:2]: pin[2:] for pin in held})
        if arc is not None:
            kind, key, value = arc
            (state_pins if kind == "state" else path_pins)[key] = value
    if free == set(mesh.free):
        return mesh
    return _with_pins(mesh, free, pins, path_pins, state_pins, kink_pins)


def _with_pins(
    mesh: Mesh,
    free: set[int],
    pins: dict[tuple[int, int], tuple[float, str]],
    path_pins: dict[tuple[int, int], float],
    state_pins: dict[tuple[int, int], float],
    kink_pins: set[tuple[int, int]],
) -> Mesh:
    """The mesh with these free boundaries and pins (kept by interval and row)."""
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


def _boundary_at(edges: np.ndarray, tau: float, kept: Sequence[float]) -> int | None:
    """The inner boundary a switch at ``tau`` is on (within ``NEAR`` of the narrower interval
    beside it), or None: none, or one of ``kept``."""
    b = int(np.argmin(np.abs(edges - tau)))
    if not 0 < b < edges.size - 1 or any(abs(edges[b] - k) < 1e-12 for k in kept):
        return None
    narrower = min(edges[b] - edges[b - 1], edges[b + 1] - edges[b])
    if abs(edges[b] - tau) > NEAR * narrower:
        return None
    return b


def _control_pins(
    switch: Switch,
    sides: list[tuple[int, float, str]],
    rows: tuple[int, float, float],
    arcs: tuple[dict[int, int], dict[int, tuple[int, float, float]]],
    held: tuple[dict[tuple[int, int], float], dict[tuple[int, int], float]],
    exact: bool = False,
) -> tuple[list[tuple[int, int, float, str]], tuple[str, tuple[int, int], float] | None] | None:
    """The pins ``(interval, row, value, part)`` that hold a control at its switch (``rows``:
    its row among the phase's controls and its bounds), with an arc junction's pin of its state
    or state constraint (see :func:`_arc_pin`; ``arcs``: the phase's states and path
    constraints by index and key), or None where this switch is not pinned: a bang-bang
    switch with both sides at a bound, an arc junction with one side at its bound, or a kink
    with one side at its bound (``exact``: see :func:`_at_bound`). ``held``: the state and
    path pins so far."""
    row, lower, upper = rows
    bounds = (lower, upper)
    state_pins, path_pins = held
    at_bound = [(k, v) for k, v, _ in sides if v in bounds]
    if switch.kind is SwitchKind.KINK:
        at_bound = _sides_at_bound(sides, bounds, exact)
    if switch.kind is SwitchKind.BANG_BANG and len(at_bound) == 2:
        return [(k, row, v, "nodes") for k, v in at_bound], None
    if switch.kind is SwitchKind.ARC_JUNCTION and len(at_bound) == 1:
        # The bang side held at its bound, the arc's side on the state's.
        arc_side = sides[1][0] if at_bound[0][0] == sides[0][0] else sides[0][0]
        states, paths = arcs
        arc = _arc_pin(switch, arc_side, states, paths, state_pins, path_pins)
        if arc is None:
            return None
        return [(k, row, v, "nodes") for k, v in at_bound], arc
    if switch.kind is SwitchKind.KINK and len(at_bound) == 1:
        side, bound = at_bound[0]
        return [
            (k, row, bound, "nodes") if k == side else (k, row, bound, part) for k, _, part in sides
        ], None
    return None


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
    exact: bool = False,
) -> tuple[tuple[int, int], float] | None:
    """The path pin ``((interval, row), value)`` that holds a path constraint at its bound on
    the active side of its kink (``rows``: its row among the phase's path constraints and its
    bounds), or None: not a kink, not a constraint of the phase, not one side active, or that
    interval already held at another value."""
    if switch.kind is not SwitchKind.KINK or rows is None:
        return None
    row, lower, upper = rows
    active = _sides_at_bound(sides, (lower, upper), exact)
    if len(active) != 1 or path_pins.get((active[0][0], row), active[0][1]) != active[0][1]:
        return None
    return (active[0][0], row), active[0][1]


def _sides_at_bound(
    sides: list[tuple[int, float, str]], bounds: tuple[float, float], exact: bool
) -> list[tuple[int, float]]:
    """The sides ``(interval, value, part)`` of a kink at one of ``bounds``, as ``(interval,
    bound)`` (see :func:`_at_bound`)."""
    found = [(k, _at_bound(v, bounds, exact)) for k, v, _ in sides]
    return [(k, bound) for k, bound in found if bound is not None]


def _at_bound(value: float, bounds: tuple[float, float], exact: bool) -> float | None:
    """The bound a kink's side ``value`` is at, or None: equal to it, or (unless ``exact``)
    one rounding step from it, as the arc's side of a kink is reported where the arc's value
    rounds to the bound.

    Exact on a many-state phase: ``heat_bounded_boundary``'s kink was freed only on the meshes
    where the arc's value rounded below the bound (at 30 states one of ten meshes, 42
    iterations; freed on every mesh 37, 10 states 37 to 32); on hang_glider (4 states) freeing
    every kink took 66 iterations instead of 56, on saturated_min_energy 18 instead of 24, so
    that a smaller phase keeps the rounding's choice.

    >>> import numpy as np
    >>> from judo.interesso.switching.free_boundaries import _at_bound
    >>> inside = float(np.nextafter(1.5, 0.0))
    >>> _at_bound(inside, (0.0, 1.5), True), _at_bound(inside, (0.0, 1.5), False)
    (None, 1.5)
    """
    for bound in bounds:
        if value == bound or (not exact and value == np.nextafter(bound, value)):
            return bound
    return None


def _alone(edges: np.ndarray, k: int, taus: Sequence[float]) -> bool:
    """Whether interval k holds no switch inside it (away from its ends)."""
    width = edges[k + 1] - edges[k]
    return not any(edges[k] + NEAR * width < tau < edges[k + 1] - NEAR * width for tau in taus)
