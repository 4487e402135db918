"""Whether the pins of a switch point refinement held: the multipliers of the bounds they
impose have the signs of those bounds.

A pin (``Mesh.pins``, ``Mesh.path_pins``) holds a control, or a path constraint, at a bound
beside a free boundary; if the optimality conditions would take it off the bound there (its
multiplier of the wrong sign), the switch is not a jump between bounds, and the refinement
solves again without its pins.

>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.switching.pins import pins_hold
>>> pins_hold(None, None, [Mesh.uniform(2, 3)])  # no pins: nothing to check
True
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from judo.interesso.mesh import Mesh
from judo.interesso.switching.kinks import (
    ZERO,
    argument_values,
    kink_arguments,
    node_trajectory,
)

__all__ = ["WRONG_SIGN", "pins_hold"]


# A pin's bound multiplier of the wrong sign larger than this times the largest of its
# interval is taken as wrong (IPOPT's are accurate to about its tolerance).
WRONG_SIGN = 1e-3


def pins_hold(problem, solved, meshes: Sequence[Mesh]) -> bool:  # noqa: ANN001
    """Whether every node held at a bound by a pin (``Mesh.pins``) of
    ``meshes`` is held there by the optimality conditions too: its multiplier (``solved.lam_z``,
    positive where an upper bound is active) has the sign of its bound at each node. Of the
    wrong sign, the variable would leave the bound there: the switch is not a jump between
    the bounds (measured: a steep continuous ramp from +1 to -1 over 0.02, taken for a switch
    and pinned, came out 3.3e-5 off its optimum with the tolerance met).

    A path constraint held at its bound (``Mesh.path_pins``) likewise: its multiplier density
    (``solved.solution.duals``, IPOPT's sign) at the interval's nodes, against the largest of
    the constraint's anywhere. A kink's argument held at zero at a boundary
    (``Mesh.kink_pins``) must cross zero there: of one sign on the nodes before it, of the
    other after (else the pin, not the problem, put a zero there).

    Not checked: a node on a free boundary (the switching function is zero there, its sign
    noise), a control pinned beside a state held on its boundary arc (``Mesh.state_pins``, or
    a path pin: the arc junction's), and a control that enters a path constraint (the
    constraint's multiplier shares the bound's, as on min_fuel_double_integrator's
    ``up + um <= 1``).

    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.switching.pins import pins_hold
    >>> pins_hold(None, None, [Mesh.uniform(2, 3)])  # no pins: nothing to check
    True
    """
    if not any(mesh.pins or mesh.path_pins or mesh.state_pins or mesh.kink_pins for mesh in meshes):
        return True
    if solved is None or solved.lam_z is None:
        return True
    for phase, (mesh, phase_map) in enumerate(zip(meshes, solved.transcription.phases)):
        grid = phase_map.grid
        if not _path_pins_hold(problem, solved, grid, phase_map):
            return False
        if not _kink_pins_hold(problem, solved.solution, grid.mesh, phase):
            return False
        in_path = set()
        if phase_map.functions is not None and phase_map.functions.path:
            in_path = set(phase_map.functions.function.sparsity_jac(1, 1).get_col())
        knots = np.array([grid.mesh.boundaries[b] for b in grid.mesh.free])
        rows = len(phase_map.controls)
        # Beside a state (or state constraint) held on its arc, the control's pin shares its
        # multiplier with that equality, whose sign is free: not judged (measured: a speed
        # limit's full thrust before the arc had multipliers of the lower bound's sign).
        arcs = {k for k, _, _ in (*mesh.state_pins, *mesh.path_pins)}
        for k, row, value, part in mesh.pins:
            if part != "nodes" or row in in_path or {k - 1, k + 1} & arcs:
                continue
            first, last = grid.collocation_slices[k]
            columns = [
                c
                for c in range(first, last)
                if not np.any(np.abs(knots - grid.collocation_tau[c]) < 1e-12)
            ]
            values = solved.lam_z[[phase_map.u_slice.start + row + c * rows for c in columns]]
            if not values.size:
                continue
            upper = value == problem.variables[phase_map.controls[row]].upper
            wrong = -values if upper else values
            scale = float(np.max(np.abs(values)))
            if scale > 0 and float(np.max(wrong)) > WRONG_SIGN * scale:
                return False
    return True


def _kink_pins_hold(problem, solution, mesh: Mesh, phase: int) -> bool:  # noqa: ANN001
    """Whether each kink pin of ``mesh`` is at a crossing of its argument on ``solution``."""
    if not mesh.kink_pins or solution is None:
        return True
    arguments = kink_arguments(problem, phase)
    trajectory = node_trajectory(problem, solution, phase)
    if trajectory is None:
        return True
    for b, position in mesh.kink_pins:
        if position >= len(arguments):
            return False
        sides = []
        for k in (b - 1, b):
            times = np.asarray(trajectory.supports[k], dtype=float)
            inner = times[(times > times[0]) & (times < times[-1])]
            values = argument_values(arguments[position].expression, solution, inner)
            if values is None or not values.size:
                return True  # nothing to judge by
            sides.append(values)
        scale = max(float(np.max(np.abs(side))) for side in sides)
        signs = [np.sign(side[np.abs(side) > ZERO * scale]) for side in sides]
        if not all(sign.size for sign in signs):
            return False
        if not (np.all(signs[0] == signs[0][0]) and np.all(signs[1] == -signs[0][0])):
            return False
    return True


def _path_pins_hold(problem, solved, grid, phase_map) -> bool:  # noqa: ANN001
    """Whether each path pin of ``grid``'s mesh has the multiplier of its active bound."""
    duals = getattr(solved.solution, "duals", None) or {}
    path = phase_map.functions.path if phase_map.functions is not None else []
    edges = np.asarray(grid.mesh.boundaries)
    knots = edges[list(grid.mesh.free)]
    for k, row, value in grid.mesh.path_pins:
        if row >= len(path):
            continue
        constraint = problem.constraints[path[row]]
        density = duals.get(constraint.key)
        if density is None or not hasattr(density, "node_values"):
            continue
        largest = max(
            (float(np.max(np.abs(v))) for v in density.node_values if np.size(v)), default=0
        )
        nodes = np.asarray(density.node_values[k], dtype=float)
        taus = (np.asarray(density.supports[k]) - density.edges[0]) / (
            density.edges[-1] - density.edges[0]
        )
        kept = ~np.any(np.abs(taus[:, None] - knots[None, :]) < 1e-9, axis=1)
        wrong = -nodes[kept] if value == constraint.set.bounds()[1] else nodes[kept]
        if wrong.size and largest > 0 and float(np.max(wrong)) > WRONG_SIGN * largest:
            return False
    return True
