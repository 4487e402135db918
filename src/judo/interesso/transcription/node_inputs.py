"""The calls of a phase's model function over its nodes (:class:`NodeCall`), and the constant
Jacobian of their inputs in the NLP's variables, written down (:class:`NodeInputs`).

The transcription calls the phase's packed function on ``V = [X_c; U; T; P]`` (a column per
collocation node): the states at the collocation nodes, the controls, the node times
``t0 + (tf - t0) tau`` and the statics, each an NLP variable times its scale. ``V`` is affine
in z, and its Jacobian ``dvec(V)/dz`` is what the derivatives from per-node blocks chain
through (:mod:`judo.interesso.solvers.node_derivatives`); NumPy writes its entries here instead
of CasADi differentiating ``V`` on every mesh.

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

import casadi
import numpy as np

__all__ = ["NodeCall", "NodeInputs"]


@dataclass(frozen=True)
class NodeInputs:
    """Where a phase's node inputs come from: ``index``, the state columns at the collocation
    nodes; ``state_count`` their number of columns; the state and control blocks of z with
    their scales; each end time as (its column of z or None when fixed, its scale); the node
    times' fractions ``tau``; the statics' block and scales. See the module's example."""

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
