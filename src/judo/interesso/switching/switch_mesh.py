"""Switches put on the mesh: boundaries at them, made free, with the control pinned beside.

:mod:`judo.interesso.switching.switches` finds the switches of a solved mesh; this module makes
the next mesh from them. :func:`mesh_with_switches` puts a boundary at each (moving the
nearest, else splitting); :func:`~judo.interesso.switching.free_boundaries.freed` makes those
boundaries NLP variables with the control held at its bound on the interval either side (the
switch point approach); :func:`~judo.interesso.switching.guards.guarded` holds state bounds
between the nodes where they were overshot; :func:`refine_at_switches` is the refinement step
that places the switches instead of raising or splitting an interval that holds one.

>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.switching.switch_mesh import mesh_with_switches
>>> mesh_with_switches(Mesh.uniform(3, 3), [0.5]).boundaries
(0.0, 0.3333333333333333, 0.5, 0.6666666666666666, 1.0)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from judo.interesso.mesh import Mesh
from judo.interface.switches import Switch, SwitchKind

__all__ = [
    "apart_from_controls",
    "at_free_boundaries",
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
# boundary (the nearest such switch) is the one the boundary was freed for: the NLP put it
# there. The estimate from the solution's polynomials is off by about as much whatever the
# intervals' widths, so that a fraction well below one missed it once the intervals about the
# switch were narrow: on heat_bounded_boundary (30 states) the kink's free boundary came back
# at 0.216912 and its estimate at 0.216437 (0.93 of the narrower interval), and with 0.02 the
# next boundary went to the estimate and the switch's interval was masked again; on four
# refinements the estimate wandered between 0.21644 and 0.21677 (the kink is at about 0.2169)
# and the loop stalled at 6.4e-6 (OTHER_LIMIT). With 1: met (9.6e-7) in 9 solves.
SNAP = 1.0


def at_free_boundaries(
    switches: Sequence[Switch], mesh: Mesh, phase: int, t0: float, tf: float
) -> list[Switch]:
    """``switches`` with the nearest of ``phase`` to each free boundary of ``mesh`` (the mesh
    solved, its free boundaries where the NLP put them) moved onto it, if within ``SNAP`` of
    the narrower interval beside it: the NLP's junction is kept, not the estimate from the
    solution's polynomials (measured on rayleigh_mixed: the estimate of a kink of a path
    constraint, continued from the inactive side, fell 5e-4 to 8e-4 before the free boundary,
    and a boundary cut there and freed again came back, the error alternating between 6.4e-6
    and 1.2e-4 on the same mesh). One switch a boundary and one boundary a switch: another
    switch beside it stays where it was found.

    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.switching.switch_mesh import at_free_boundaries
    >>> from judo.interface.switches import Switch, VariableSource
    >>> mesh = Mesh((0.0, 0.5, 1.0), (3, 3), free=(1,))
    >>> kink = Switch(0.9, VariableSource(0, "u"), "kink", 1.0, 0.9)
    >>> [s.time for s in at_free_boundaries([kink], mesh, 0, 0.0, 2.0)]
    [1.0]
    """
    if not tf > t0 or not mesh.free:
        return list(switches)
    edges = mesh.boundaries
    moved = list(switches)
    taus = [(switch.time - t0) / (tf - t0) for switch in switches]
    taken: set[int] = set()
    for b in mesh.free:
        narrower = min(edges[b] - edges[b - 1], edges[b + 1] - edges[b])
        near = [
            (abs(tau - edges[b]), i)
            for i, (switch, tau) in enumerate(zip(switches, taus))
            if switch.phase == phase and i not in taken and abs(tau - edges[b]) <= SNAP * narrower
        ]
        if near:
            _, i = min(near)
            taken.add(i)
            moved[i] = dataclasses.replace(moved[i], time=t0 + (tf - t0) * edges[b])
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
