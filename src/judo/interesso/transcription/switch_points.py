"""The transcription's part in the switch point refinement: free boundaries, pins, guards.

The refinement (:mod:`judo.interesso.switching.switch_mesh`) marks boundaries of a mesh free, pins a
control (or state) to its bound on intervals beside them, and guards state bounds between the
nodes; these functions turn that into the NLP's expressions: each interval beside a free
boundary has its nodes' times and its width ratio symbolic in the boundary, which scales the
defects' B and the quadrature weights (see ``Grid.defects``).

>>> import casadi
>>> from judo.interesso import Mesh
>>> from judo.interesso.transcription.grid import Grid
>>> from judo.interesso.transcription.switch_points import knot_nodes
>>> grid = Grid(Mesh((0.0, 0.5, 1.0), (2, 2), free=(1,)))
>>> tau, ratio = knot_nodes(grid, casadi.MX.sym("b"))
>>> tau.shape, [columns for columns, _ in ratio]
((1, 4), [slice(0, 2, None), slice(2, 4, None)])
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import casadi
import numpy as np

from judo.interesso.transcription._mx import divide, minus, plus, times
from judo.interesso.transcription.grid import Grid
from judo.interesso.transcription.matrices import sparse_dm
from judo.interesso.transcription.rows import Label

if TYPE_CHECKING:
    from judo.interesso.methods.discretisation import Discretisation as Method

__all__ = [
    "control_joins",
    "guard_name",
    "guard_rows",
    "is_guard_name",
    "knot_nodes",
    "moves_knots",
    "node_pins",
    "scaled_columns",
    "state_node_pins",
]


def moves_knots(method: Method, grid: Grid) -> bool:
    """Whether the mesh's free boundaries move, and its pins hold: for a method that can
    move them, on a grid whose intervals share no collocation node (a node shared by two
    intervals, as Lobatto's, is on both sides of a moving boundary, with two widths; and pins
    beside a boundary that does not move would hold a switch where it is not).

    >>> from judo.interesso import Lobatto, Mesh
    >>> from judo.interesso.transcription.grid import Grid
    >>> from judo.interesso.methods import Collocation
    >>> from judo.interesso.transcription.switch_points import moves_knots
    >>> moves_knots(Collocation(), Grid(Mesh.uniform(2, 3))), moves_knots(
    ...     Collocation(), Grid(Mesh.uniform(2, 3), Lobatto))
    (True, False)
    """
    slices = grid.collocation_slices
    shared = any(a[1] > b[0] for a, b in zip(slices, slices[1:]))
    return method.moves_knots and not shared


def node_pins(grid: Grid) -> list[tuple[int, slice, float]]:
    """The mesh's node pins (``Mesh.pins``) as (control row, collocation columns, value).

    >>> from judo.interesso import Mesh
    >>> from judo.interesso.transcription.grid import Grid
    >>> from judo.interesso.transcription.switch_points import node_pins
    >>> node_pins(Grid(Mesh((0.0, 0.5, 1.0), (2, 2), pins=((1, 0, -1.0, "nodes"),))))
    [(0, slice(2, 4, None), -1.0)]
    """
    return [
        (row, slice(*grid.collocation_slices[k]), value)
        for k, row, value, part in grid.mesh.pins
        if part == "nodes"
    ]


def state_node_pins(grid: Grid) -> list[tuple[int, slice, float]]:
    """The mesh's state pins (``Mesh.state_pins``) as (state row, state node columns, value).

    >>> from judo.interesso import Mesh
    >>> from judo.interesso.transcription.grid import Grid
    >>> from judo.interesso.transcription.switch_points import state_node_pins
    >>> state_node_pins(Grid(Mesh((0.0, 0.5, 1.0), (2, 2), state_pins=((1, 0, 2.0),))))
    [(0, slice(2, 5, None), 2.0)]
    """
    return [(row, slice(*grid.state_slices[k]), value) for k, row, value in grid.mesh.state_pins]


def control_joins(grid: Grid, U: casadi.MX, names: list[str]) -> list[tuple[casadi.MX, Label]]:
    """The mesh's ``"start"``/``"end"`` pins as rows that must be zero: a control's polynomial
    equals the bound at an interval's end (where an interior arc leaves the bound at a kink),
    each row reading the interval's own nodes only.

    >>> import casadi
    >>> from judo.interesso import Mesh
    >>> from judo.interesso.transcription.grid import Grid
    >>> from judo.interesso.transcription.switch_points import control_joins
    >>> grid = Grid(Mesh((0.0, 0.5, 1.0), (2, 2), pins=((1, 0, 1.0, "start"),)))
    >>> (expression, label), = control_joins(grid, casadi.MX.sym("U", 1, 4), ["u"])
    >>> label.names
    ('u continuous at the kink at the start of interval 1',)
    """
    joins = []
    for k, row, value, part in grid.mesh.pins:
        if part == "nodes":
            continue
        columns = slice(*grid.collocation_slices[k])
        at = casadi.DM(grid.control_row(k, 0 if part == "start" else 1)[columns])
        size = max(1.0, abs(value))
        label = Label((f"{names[row]} continuous at the kink at the {part} of interval {k}",))
        joins.append((divide(minus(casadi.mtimes(U[row, columns], at), value), size), label))
    return joins


# A variable's guard rows are named so (:func:`guard_name`); the multipliers carried off them
# find them by it (transcription/guard_duals.py).
_GUARD_PREFIX, _GUARD_SUFFIX = "the bounds of ", " between the nodes"


def guard_name(variable: str) -> str:
    """The name of ``variable``'s guard rows (:func:`guard_rows`): its bounds held between
    the nodes.

    >>> from judo.interesso.transcription.switch_points import guard_name, is_guard_name
    >>> guard_name("x"), is_guard_name(guard_name("x")), is_guard_name("the dynamics of x")
    ('the bounds of x between the nodes', True, False)
    """
    return f"{_GUARD_PREFIX}{variable}{_GUARD_SUFFIX}"


def is_guard_name(name: str) -> bool:
    """Whether ``name`` is a guard row's, as :func:`guard_name` makes it (see its example)."""
    return name.startswith(_GUARD_PREFIX) and name.endswith(_GUARD_SUFFIX)


def guard_rows(
    grid: Grid,
    X: casadi.MX,
    variables: list[Any],
    x_scale: np.ndarray,
    phase: int,
    controls: bool = False,
) -> tuple[casadi.MX, np.ndarray, np.ndarray, Label] | None:
    """The states' bounds at degree + 1 Gauss points of each guarded interval (``Mesh.guards``)
    as ``(values, lower, upper, label)`` in the states' scales, or None without bounds; with
    ``controls``, the controls' (``X`` their node values, ``Mesh.control_guards``).

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso import Mesh
    >>> from judo.interesso.transcription.grid import Grid
    >>> from judo.interface.problem import VariableData
    >>> from judo.interesso.transcription.switch_points import guard_rows
    >>> grid = Grid(Mesh((0.0, 0.5, 1.0), (2, 2), guards=(1,)))
    >>> x = VariableData(0, "x", phase=0, upper=1.0)
    >>> values, lower, upper, label = guard_rows(grid, casadi.MX.sym("X", 1, 5), [x],
    ...                                          np.ones(1), 0)
    >>> values.shape, upper.tolist()
    ((1, 3), [1.0, 1.0, 1.0])
    """
    lower = np.array([v.lower for v in variables])
    upper = np.array([v.upper for v in variables])
    rows = [r for r in range(len(variables)) if np.isfinite(lower[r]) or np.isfinite(upper[r])]
    if not rows:
        return None
    rule = grid.gauss_rule(lambda degree: degree + 1)
    guarded = grid.mesh.control_guards if controls else grid.mesh.guards
    points = np.flatnonzero(np.isin(rule.interval, guarded))
    matrix = rule.control if controls else rule.state
    at = sparse_dm(matrix[points].T)  # nodes x points
    size = x_scale[rows][:, None]
    values = divide(casadi.mtimes(X[rows, :], at), casadi.DM(np.repeat(size, points.size, axis=1)))
    count = points.size
    low = np.repeat((lower[rows][:, None] / size), count, axis=1).ravel(order="F")
    high = np.repeat((upper[rows][:, None] / size), count, axis=1).ravel(order="F")
    names = tuple(guard_name(variables[r].name) for r in rows)
    return values, low, high, Label(names, rule.tau[points], phase, True)


def knot_nodes(grid: Grid, symbol: casadi.MX) -> tuple[casadi.MX, list[tuple[slice, casadi.MX]]]:
    """The collocation nodes' normalised times (a row), with the mesh's free boundaries at
    ``symbol`` (one entry each), and for each interval beside a free boundary its collocation
    columns and its width over its fixed one.

    >>> import casadi
    >>> from judo.interesso import Mesh
    >>> from judo.interesso.transcription.grid import Grid
    >>> from judo.interesso.transcription.switch_points import knot_nodes
    >>> tau, ratio = knot_nodes(Grid(Mesh((0.0, 0.5, 1.0), (2, 2), free=(1,))), casadi.MX(0.6))
    >>> casadi.evalf(tau).full().round(3).tolist()[0][:2], float(casadi.evalf(ratio[0][1]))
    ([0.0, 0.4], 1.2)
    """
    mesh = grid.mesh
    base = casadi.DM(grid.collocation_tau).T
    fixed = np.asarray(mesh.boundaries)
    edges: list[casadi.MX] = [casadi.MX(float(e)) for e in fixed]
    for row, b in enumerate(mesh.free):
        edges[b] = symbol[row]
    widths = mesh.widths()
    ratio: list[tuple[slice, casadi.MX]] = []
    pieces: list[casadi.MX] = []
    at = 0
    for k in sorted({k for b in mesh.free for k in (b - 1, b)}):  # beside a free boundary
        first, last = grid.collocation_slices[k]
        share = divide(minus(edges[k + 1], edges[k]), widths[k])
        if first > at:
            pieces.append(casadi.MX(base[:, at:first]))
        offsets = casadi.DM(grid.collocation_tau[first:last] - fixed[k]).T
        pieces.append(plus(edges[k], times(offsets, share)))
        ratio.append((slice(first, last), share))
        at = last
    if at < base.size2():
        pieces.append(casadi.MX(base[:, at:]))
    return casadi.horzcat(*pieces), ratio


def scaled_columns(matrix: casadi.MX, ratio: list[tuple[slice, casadi.MX]]) -> casadi.MX:
    """``matrix`` with the columns of each interval beside a free boundary scaled by its
    width over its fixed one (``ratio``: columns and ratio, in order, from :func:`knot_nodes`).

    >>> import casadi
    >>> from judo.interesso.transcription.switch_points import scaled_columns
    >>> row = scaled_columns(casadi.MX.ones(1, 4), [(slice(1, 3), casadi.MX(2.0))])
    >>> casadi.evalf(row).full().tolist()
    [[1.0, 2.0, 2.0, 1.0]]
    """
    pieces, at = [], 0
    for columns, share in ratio:
        if columns.start > at:
            pieces.append(matrix[:, at : columns.start])
        pieces.append(times(matrix[:, columns], share))
        at = columns.stop
    if at < matrix.size2():
        pieces.append(matrix[:, at:])
    return casadi.horzcat(*pieces)
