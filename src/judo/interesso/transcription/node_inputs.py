"""The calls of a phase's model function over its nodes (:class:`NodeCall`), and the constant
Jacobian of their inputs in the NLP's variables, written down (:class:`NodeInputs`).

The transcription calls the phase's packed function on ``V = [X_c; U; T; P]`` (a column per
collocation node): the states at the collocation nodes, the controls, the node times
``t0 + (tf - t0) tau`` and the statics, each an NLP variable times its scale. ``V`` is affine
in z (on a mesh with free boundaries b, ``tau(b)`` is affine in b, and so is ``V`` where both
ends are fixed: :func:`phase_inputs`), and its Jacobian ``dvec(V)/dz`` is what the
derivatives from per-node blocks chain through
(:mod:`judo.interesso.solvers.node_derivatives`); NumPy writes its entries here instead of
CasADi differentiating ``V`` on every mesh.

>>> import numpy as np
>>> from judo.interesso.transcription.node_inputs import NodeInputs
>>> inputs = NodeInputs(np.array([1, 2]), 3, slice(0, 3), np.ones(1), slice(3, 3), np.ones(0),
...                     (None, 1.0), (6, 2.0), np.array([0.5, 1.0]), slice(7, 7), np.ones(0))
>>> rows, columns, values = inputs.triplets()
>>> list(zip(rows.tolist(), columns.tolist(), values.tolist()))  # x at nodes 1, 2; T = 2 z6 tau
[(0, 1, 1.0), (2, 2, 1.0), (1, 6, 1.0), (3, 6, 2.0)]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import casadi
import numpy as np

if TYPE_CHECKING:
    from judo.interesso.transcription.grid import Grid

__all__ = ["NodeCall", "NodeInputs", "knot_slopes", "phase_inputs"]


@dataclass(frozen=True)
class NodeInputs:
    """Where a phase's node inputs come from: ``index``, the state columns at the collocation
    nodes; ``state_count`` their number of columns; the state and control blocks of z with
    their scales; each end time as (its column of z or None when fixed, its scale); the node
    times' fractions ``tau``; the statics' block and scales; and, on a mesh with free
    boundaries and both end times fixed, the node times' slopes in the boundaries
    (:func:`knot_slopes`: node, column of z, slope). See the module's example."""

    index: np.ndarray
    state_count: int
    x_slice: slice
    x_scale: np.ndarray
    u_slice: slice
    u_scale: np.ndarray
    t0: tuple[int | None, float]
    tf: tuple[int | None, float]
    tau: np.ndarray
    p_slice: slice
    p_scale: np.ndarray
    knots: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    def triplets(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The nonzeros of ``dvec(V)/dz`` as (rows, columns, values), vec in column order."""
        nx, nu, n_p = self.x_scale.size, self.u_scale.size, self.p_scale.size
        size = nx + nu + 1 + n_p
        nodes = self.tau.size
        node = np.arange(nodes)
        parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        if nx:
            r = np.arange(nx)
            parts.append(
                (
                    (node[:, None] * size + r).ravel(),
                    (self.x_slice.start + self.index[:, None] * nx + r).ravel(),
                    np.tile(self.x_scale, nodes),
                )
            )
        if nu:
            r = np.arange(nu)
            parts.append(
                (
                    (node[:, None] * size + nx + r).ravel(),
                    (self.u_slice.start + node[:, None] * nu + r).ravel(),
                    np.tile(self.u_scale, nodes),
                )
            )
        time_rows = node * size + nx + nu
        for (column, scale), slope in ((self.t0, 1.0 - self.tau), (self.tf, self.tau)):
            if column is not None:
                parts.append((time_rows, np.full(nodes, column), scale * slope))
        if self.knots is not None:
            node_of, columns, slopes = self.knots
            parts.append((time_rows[node_of], columns, slopes))
        if n_p:
            r = np.arange(n_p)
            parts.append(
                (
                    (node[:, None] * size + nx + nu + 1 + r).ravel(),
                    np.tile(self.p_slice.start + r, nodes),
                    np.tile(self.p_scale, nodes),
                )
            )
        if not parts:
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int), np.zeros(0)
        rows, columns, values = (np.concatenate(arrays) for arrays in zip(*parts))
        return rows, columns, values


@dataclass(frozen=True)
class NodeCall:
    """One call of a packed node function in the NLP: ``outputs = function.map(n)(inputs)``,
    ``inputs`` a matrix of node inputs (a column per node) and ``outputs`` the call's result
    as the transcription uses it (the same MX object); ``sources``, where the transcription
    wrote down the inputs' Jacobian in z (else CasADi's is taken, and checked constant).

    >>> import casadi
    >>> from judo.interesso.transcription.node_inputs import NodeCall
    >>> v = casadi.SX.sym("v"); F = casadi.Function("F", [v], [v**2])
    >>> V = casadi.MX.sym("V", 1, 4); call = NodeCall(V, F.map(4)(V), F)
    >>> call.outputs.shape
    (1, 4)
    """

    inputs: casadi.MX
    outputs: casadi.MX
    function: casadi.Function
    sources: NodeInputs | None = None


def knot_slopes(
    grid: Grid, first: int, duration: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The slopes of the collocation nodes' times in the mesh's free boundaries, as (node,
    column of z, slope): the boundaries are z's columns from ``first`` on (one each, on
    normalised time, unscaled), and the phase lasts ``duration`` (both ends fixed). A node of
    an interval beside a free boundary is at ``e_k + (tau - f_k) / w_k (e_k+1 - e_k)`` (its
    edges e, fixed edge f and width w: ``switch_points.knot_nodes``), affine in the edges.

    >>> from judo.interesso import Mesh
    >>> from judo.interesso.transcription.grid import Grid
    >>> from judo.interesso.transcription.node_inputs import knot_slopes
    >>> grid = Grid(Mesh((0.0, 0.5, 1.0), (2, 2), free=(1,)))
    >>> node, column, slope = knot_slopes(grid, 7, 2.0)  # nodes at 0, 1/3, 1/2, 5/6
    >>> node.tolist(), column.tolist(), slope.round(4).tolist()
    ([0, 1, 2, 3], [7, 7, 7, 7], [0.0, 1.3333, 2.0, 0.6667])
    """
    mesh = grid.mesh
    row = {b: k for k, b in enumerate(mesh.free)}
    fixed, widths = np.asarray(mesh.boundaries), mesh.widths()
    parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    for k in sorted({k for b in mesh.free for k in (b - 1, b)}):
        start, stop = grid.collocation_slices[k]
        nodes = np.arange(start, stop)
        share = (grid.collocation_tau[start:stop] - fixed[k]) / widths[k]
        for edge, slope in ((k, 1.0 - share), (k + 1, share)):
            if edge in row:
                parts.append((nodes, np.full(nodes.size, first + row[edge]), duration * slope))
    if not parts:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int), np.zeros(0)
    node_of, columns, slopes = (np.concatenate(arrays) for arrays in zip(*parts))
    return node_of, columns, slopes


End = tuple[float, bool, float]


def phase_inputs(
    grid: Grid,
    columns: tuple[slice, np.ndarray, slice, np.ndarray],
    statics: tuple[slice, np.ndarray],
    times: tuple[End, End],
    knots: slice | None,
) -> NodeInputs | None:
    """Where a phase's node inputs come from: ``columns``, the state and control blocks of z
    with their scales; ``statics``, the statics' block and scales; ``times``, each end's
    (value when fixed, else its column of z; free; scale); ``knots``, the block of the mesh's
    free boundaries (None without). None where the inputs are not affine in z: with free
    boundaries and a free end, a node time ``t0 + (tf - t0) tau(b)`` is bilinear.

    >>> import numpy as np
    >>> from judo.interesso import Mesh
    >>> from judo.interesso.transcription.grid import Grid
    >>> from judo.interesso.transcription.node_inputs import phase_inputs
    >>> grid = Grid(Mesh((0.0, 0.5, 1.0), (2, 2), free=(1,)))
    >>> blocks = (slice(0, 5), np.ones(1), slice(5, 9), np.ones(1))
    >>> statics = (slice(9, 9), np.ones(0))
    >>> fixed = ((0.0, False, 1.0), (2.0, False, 1.0))
    >>> phase_inputs(grid, blocks, statics, fixed, slice(9, 10)).knots[1].tolist()
    [9, 9, 9, 9]
    >>> phase_inputs(grid, blocks, statics, (fixed[0], (9, True, 1.0)), slice(10, 11)) is None
    True
    """
    (t0, t0_free, t0_scale), (tf, tf_free, tf_scale) = times
    if knots is not None and (t0_free or tf_free):
        return None
    slopes = None if knots is None else knot_slopes(grid, knots.start, tf - t0)
    return NodeInputs(
        grid.collocation_index, grid.state_count, *columns,
        (int(t0) if t0_free else None, t0_scale), (int(tf) if tf_free else None, tf_scale),
        grid.collocation_tau, *statics, slopes,
    )  # fmt: skip
