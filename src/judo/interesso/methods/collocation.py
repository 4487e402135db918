"""Collocation: the dynamics hold exactly at the collocation nodes.

>>> from judo.interesso import Collocation, Optimizer, Radau
>>> Optimizer(points=Radau(3), method=Collocation()).method
Collocation()
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi
import numpy as np

from judo.interesso.methods.base import AddConstraint, CostateNodes, Imposed, Method, PhaseDynamics
from judo.interesso.transcription.grid import Grid
from judo.interesso.transcription.matrices import sparse_dm
from judo.interesso.transcription.rows import Label

__all__ = ["Collocation"]


@dataclass(frozen=True)
class Collocation(Method):
    """Collocation at the point family's nodes (Legendre-Gauss-Radau by default).

    The dynamics hold at each interval's collocation nodes (see
    :class:`~judo.interesso.transcription.grid.Grid`
    for the layout of each family).

    >>> from judo.interesso.methods.collocation import Collocation
    >>> Collocation().name
    'collocation'
    """

    name = "collocation"

    def impose(
        self, phase: PhaseDynamics, add_constraint: AddConstraint, data: object = None
    ) -> Imposed:
        # A x = duration * B f, with rows on each interval's reference span [-1, 1] (see
        # Grid.defects), and each state's rows divided by its scale (Zx is x / scale).
        A, B = (sparse_dm(matrix) for matrix in phase.grid.defects)
        inverse = casadi.diag(casadi.DM(1.0 / phase.x_scale))
        rates = -phase.duration * inverse @ phase.dynamics @ B.T
        zeros = np.zeros(rates.numel())
        names = phase.equations or tuple(f"the dynamics of {n}" for n in phase.state_names)
        label = Label(names, phase.grid.defect_tau, phase.phase, True)
        # A x is linear, and couples every node of an interval: apart, its Jacobian is a
        # constant, and that of the rest couples only each node's own values.
        rows = add_constraint(rates, zeros, zeros, label, linear=casadi.mtimes(phase.Zx, A.T))
        return Imposed(casadi.MX(0.0), dynamics_rows=rows)

    @property
    def moves_knots(self) -> bool:
        """The defects scale with the intervals' widths: free boundaries can move."""
        return True

    @property
    def path_duals_at_nodes(self) -> bool:
        """The path constraints are imposed at the collocation nodes only."""
        return True

    def costates(self, grid: Grid, multipliers: np.ndarray, x_scale: np.ndarray) -> CostateNodes:
        """With the defects ``(A x - duration B f) / s`` (see ``Grid.defects``), the objective's
        quadrature ``duration sum W_j g_j`` and IPOPT's Lagrangian ``J + sum Lambda c``,
        stationarity in the controls at collocation node j gives
        ``lambda_i(t_j) = -(B^T Lambda_i)_j / (s_i W_j)``: the costate of ``H = g + lambda^T f``
        for the objective as minimised. For Radau points this is ``-Lambda / (s w)`` of Garg,
        Hager and Rao (2011); a node shared by two intervals (Lobatto) sums its two rows.
        """
        _, B = grid.defects
        values = -(B.T @ multipliers.T).T / (x_scale[:, None] * grid.weights[None, :])
        return CostateNodes(grid.collocation_tau, grid.collocation_slices, values)
