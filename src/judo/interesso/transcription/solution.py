"""Trajectories as the method's own piecewise polynomials, evaluated by barycentric formulas.

>>> from judo.interesso.transcription.solution import PiecewisePolynomial
>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.transcription.grid import Grid
>>> grid = Grid(Mesh.uniform(2, 3))
>>> values = grid.state_tau**3  # a cubic is exact on degree-3 intervals
>>> trajectory = PiecewisePolynomial.for_state(grid, values, 0.0, 2.0)
>>> round(trajectory(1.0), 12)  # tau = 0.5
0.125
"""

from __future__ import annotations

import numpy as np

from judo.interesso.transcription.grid import Grid
from judo.interface.trajectory import Trajectory

__all__ = ["PiecewisePolynomial", "barycentric_weights_rows"]


class PiecewisePolynomial(Trajectory):
    """A polynomial on each mesh interval, through its values at the interval's nodes.

    Args:
        edges: interval boundaries in physical time.
        supports: per interval, its support nodes in physical time.
        values: per interval, the values at those nodes.

    >>> import numpy as np
    >>> from judo.interesso.transcription.solution import PiecewisePolynomial
    >>> p = PiecewisePolynomial([0.0, 1.0], [np.array([0.0, 1.0])], [np.array([1.0, 3.0])])
    >>> p(0.25), p.nodes
    (1.5, array([0., 1.]))
    """

    def __init__(
        self,
        edges: list[float] | np.ndarray,
        supports: list[np.ndarray],
        values: list[np.ndarray],
        layout: _Layout | None = None,
    ) -> None:
        supports = [np.asarray(s, dtype=float) for s in supports]
        self._made(edges, supports, [np.asarray(v, dtype=float) for v in values], layout)

    def _made(
        self,
        edges: list[float] | np.ndarray,
        supports: list[np.ndarray],
        values: list[np.ndarray],
        layout: _Layout | None,
        flat: np.ndarray | None = None,
    ) -> None:
        """Set the attributes from float arrays (``flat``: the node values, of which
        ``values`` are the layout's slices, if made by :meth:`on_nodes`)."""
        self.edges = np.asarray(edges, dtype=float)
        self.supports = supports
        self.node_values = values
        # The intervals grouped by number of nodes, with their barycentric weights: made at
        # the first evaluation (see _groups), or shared by the trajectories on the same nodes
        # (``layout``, from on_nodes).
        self._layout = layout
        self._flat = flat
        self._grouped: list[tuple[np.ndarray, ...]] | None = None
        self.t_initial = float(self.edges[0])
        self.t_final = float(self.edges[-1])

    @classmethod
    def for_state(cls, grid: Grid, values: np.ndarray, t0: float, tf: float) -> PiecewisePolynomial:
        """A state's trajectory from its values at the grid's state nodes.

        >>> from judo.interesso.transcription.grid import Grid
        >>> from judo.interesso.transcription.solution import PiecewisePolynomial
        >>> from judo.interesso.mesh import Mesh
        >>> grid = Grid(Mesh.uniform(2, 3))
        >>> x = PiecewisePolynomial.for_state(grid, 1 + grid.state_tau, 0.0, 2.0)
        >>> round(x(1.0), 12), x.nodes.size
        (1.5, 7)
        """
        return cls.on_nodes(grid, grid.state_tau, grid.state_slices, values, t0, tf)

    @classmethod
    def for_control(
        cls, grid: Grid, values: np.ndarray, t0: float, tf: float
    ) -> PiecewisePolynomial:
        """A control's trajectory from its values at the grid's collocation nodes.

        >>> import numpy as np
        >>> from judo.interesso.transcription.grid import Grid
        >>> from judo.interesso.transcription.solution import PiecewisePolynomial
        >>> from judo.interesso.mesh import Mesh
        >>> grid = Grid(Mesh.uniform(2, 3))
        >>> u = PiecewisePolynomial.for_control(grid, np.full(6, 4.0), 0.0, 2.0)
        >>> round(u(2.0), 12), u.nodes.size  # the last interval extrapolated to t = 2
        (4.0, 6)
        """
        return cls.on_nodes(grid, grid.collocation_tau, grid.collocation_slices, values, t0, tf)

    @classmethod
    def on_nodes(
        cls,
        grid: Grid,
        tau: np.ndarray,
        slices: list[tuple[int, int]],
        values: np.ndarray,
        t0: float,
        tf: float,
    ) -> PiecewisePolynomial:
        """The polynomials through ``values`` at the nodes ``tau`` (normalised time), interval
        by interval: interval k's nodes are ``tau[a:b]`` for ``(a, b) = slices[k]``.

        >>> import numpy as np
        >>> from judo.interesso.transcription.grid import Grid
        >>> from judo.interesso.transcription.solution import PiecewisePolynomial
        >>> from judo.interesso.mesh import Mesh
        >>> grid = Grid(Mesh.uniform(1, 2))
        >>> p = PiecewisePolynomial.on_nodes(grid, np.array([0.25, 0.75]), [(0, 2)],
        ...                                  np.array([1.0, 2.0]), 0.0, 2.0)
        >>> round(p(1.0), 12)
        1.5
        """
        # The variables of a phase share their nodes: their times, grouping and barycentric
        # weights are made once per grid, node kind and time span.
        layouts = grid.__dict__.setdefault("_trajectory_layouts", {})
        # (A layout holds its tau and slices, so that no other object takes their ids while
        # it is kept; the grid's slices are its own lists, made once.)
        key = (id(tau), id(slices), float(t0), float(tf))
        layout = layouts.get(key)
        if layout is None:
            times = t0 + (tf - t0) * tau
            edges = t0 + (tf - t0) * np.asarray(grid.mesh.boundaries)
            layout = _Layout(tau, edges, [times[a:b] for a, b in slices], slices)
            layouts[key] = layout
        # The values made float once, and sliced (the same arrays as the constructor's).
        flat = np.asarray(values, dtype=float)
        trajectory = cls.__new__(cls)
        node_values = [flat[a:b] for a, b in slices]
        trajectory._made(layout.edges, list(layout.supports), node_values, layout, flat)
        return trajectory

    @property
    def nodes(self) -> np.ndarray:
        """The distinct node times of the trajectory, increasing.

        >>> import numpy as np
        >>> from judo.interesso.transcription.solution import PiecewisePolynomial
        >>> supports = [np.array([0.0, 1.0]), np.array([1.0, 2.0])]
        >>> PiecewisePolynomial([0.0, 1.0, 2.0], supports, [np.zeros(2), np.ones(2)]).nodes
        array([0., 1., 2.])
        """
        return np.unique(np.concatenate(self.supports))

    def evaluate(self, t: np.ndarray) -> np.ndarray:
        if self._layout is not None and self._flat is not None:
            # The trajectories of one layout are evaluated at the same times (a phase's
            # states at the next mesh's nodes): what the times alone decide, once.
            return self._layout.plan(t).apply(self._flat)
        last = len(self.supports) - 1
        interval = np.minimum(np.maximum(np.searchsorted(self.edges, t, side="right") - 1, 0), last)
        groups = self._groups()
        if len(groups) == 1:  # every interval of one degree: its rows are the intervals
            _, supports, weights, values = groups[0]
            return _barycentric_rows(supports[interval], weights[interval], values[interval], t)
        result = np.empty(t.shape)
        # The intervals with as many nodes as each other at once, as arrays (one row each).
        for rows, supports, weights, values in groups:
            mask = rows[interval] >= 0
            if not mask.any():
                continue
            row = rows[interval[mask]]
            result[mask] = _barycentric_rows(supports[row], weights[row], values[row], t[mask])
        return result

    def _groups(self) -> list[tuple[np.ndarray, ...]]:
        """Per number of nodes: each interval's row in the arrays (-1 if it has another
        number), and the arrays of those intervals' nodes, barycentric weights and values."""
        if self._grouped is None:
            if self._layout is not None and self._flat is not None:
                # The values of each group's intervals by one index of the flat values.
                flat, layout = self._flat, self._layout
                self._grouped = [
                    (rows, supports, weights, flat[index])
                    for (_, rows, supports, weights), index in zip(layout.groups(), layout.index())
                ]
                return self._grouped
            shared = self._layout.groups() if self._layout is not None else _group(self.supports)
            self._grouped = [
                (rows, supports, weights, np.array([self.node_values[k] for k in members]))
                for members, rows, supports, weights in shared
            ]
        return self._grouped


class _Layout:
    """The nodes that the trajectories of one phase's states (or controls) share: their
    normalised times ``tau``, the interval edges and each interval's nodes in physical time,
    and their grouping with barycentric weights (made when first needed)."""

    def __init__(
        self,
        tau: np.ndarray,
        edges: np.ndarray,
        supports: list[np.ndarray],
        slices: list[tuple[int, int]],
    ) -> None:
        self.tau = tau
        self.edges = edges
        self.supports = supports
        self.slices = slices
        self._groups: list[tuple[np.ndarray, ...]] | None = None
        self._index: list[np.ndarray] | None = None
        self._plans: dict[tuple[str, bytes], _Plan] = {}

    def plan(self, t: np.ndarray) -> _Plan:
        """The :class:`_Plan` of an evaluation at the times ``t`` (kept for a few arrays of
        times, by their bytes)."""
        key = (t.dtype.str, t.tobytes())
        found = self._plans.get(key)
        if found is None:
            if len(self._plans) >= _PLANS_KEPT:
                self._plans.clear()
            found = self._plans[key] = _Plan(self, t)
        return found

    def groups(self) -> list[tuple[np.ndarray, ...]]:
        """:func:`_group` of the supports, once."""
        if self._groups is None:
            self._groups = _group(self.supports)
        return self._groups

    def index(self) -> list[np.ndarray]:
        """Per group, the positions of its intervals' nodes in the values (a row each), once."""
        if self._index is None:
            starts = np.array([first for first, _ in self.slices])
            self._index = [
                starts[members][:, None] + np.arange(stacked.shape[1])[None, :]
                for members, _, stacked, _ in self.groups()
            ]
        return self._index


# Plans kept per layout: the arrays of times its trajectories are evaluated at (the next
# mesh's state and collocation nodes, the guards' samples).
_PLANS_KEPT = 8


class _Plan:
    """An evaluation at the times ``t`` of any trajectory on ``layout``, less its values: per
    group of intervals of one size, the times' mask (None: every time, one group), the
    positions of their intervals' values in the flat node values, and the second barycentric
    formula's terms, their sums and the exact hits (``_barycentric_rows``' arithmetic, so
    that :meth:`apply` gives its results to the bit)."""

    def __init__(self, layout: _Layout, t: np.ndarray) -> None:
        last = len(layout.supports) - 1
        interval = np.minimum(
            np.maximum(np.searchsorted(layout.edges, t, side="right") - 1, 0), last
        )
        groups = layout.groups()
        self.size = t.shape
        self.steps: list[tuple[np.ndarray | None, np.ndarray, tuple[np.ndarray, ...] | None]] = []
        for (_, rows, supports, weights), index in zip(groups, layout.index()):
            mask, times = None, t
            row = interval
            if len(groups) > 1:
                mask = rows[interval] >= 0
                if not mask.any():
                    continue
                row, times = rows[interval[mask]], t[mask]
            positions = index[row]
            if supports.shape[1] == 1:
                self.steps.append((mask, positions[:, 0], None))
                continue
            difference = times[:, None] - supports[row]
            with np.errstate(divide="ignore", invalid="ignore"):
                terms = weights[row] / difference
            hit_rows, hit_cols = np.nonzero(difference == 0.0)
            formula = (terms, np.add.reduce(terms, axis=1), hit_rows, positions[hit_rows, hit_cols])
            self.steps.append((mask, positions, formula))

    def apply(self, flat: np.ndarray) -> np.ndarray:
        """The values at the plan's times of the trajectory with node values ``flat``."""
        result = np.empty(self.size)
        for mask, positions, formula in self.steps:
            if formula is None:
                part = flat[positions]
            else:
                terms, sums, hit_rows, hits = formula
                with np.errstate(divide="ignore", invalid="ignore"):
                    part = np.add.reduce(terms * flat[positions], axis=1) / sums
                part[hit_rows] = flat[hits]
            if mask is None:
                return part
            result[mask] = part
        return result


def _group(supports: list[np.ndarray]) -> list[tuple[np.ndarray, ...]]:
    """Per number of nodes: the intervals that have it, each interval's row in the arrays (-1
    if it has another number), and those intervals' nodes and barycentric weights."""
    sizes = np.array([s.size for s in supports])
    groups: list[tuple[np.ndarray, ...]] = []
    for size in np.unique(sizes):
        members = np.flatnonzero(sizes == size)
        rows = np.full(sizes.size, -1)
        rows[members] = np.arange(members.size)
        stacked = np.array([supports[k] for k in members])
        weights = barycentric_weights_rows(stacked) if size > 1 else np.ones((members.size, 1))
        groups.append((members, rows, stacked, weights))
    return groups


def _barycentric_rows(
    supports: np.ndarray, weights: np.ndarray, values: np.ndarray, t: np.ndarray
) -> np.ndarray:
    """The second barycentric formula at each t[i] on its own row of nodes, weights and values
    (``supports[i]`` and so on), exact at the nodes."""
    if supports.shape[1] == 1:
        return values[:, 0].copy()
    difference = t[:, None] - supports
    exact = difference == 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = weights / difference
        # (np.add.reduce is what .sum calls, without its Python layers.)
        result = np.add.reduce(terms * values, axis=1) / np.add.reduce(terms, axis=1)
    hit_rows, hit_cols = np.nonzero(exact)
    result[hit_rows] = values[hit_rows, hit_cols]
    return result


def barycentric_weights_rows(supports: np.ndarray) -> np.ndarray:
    """:func:`~judo.interesso.points.barycentric_weights` of each row of ``supports`` (rows
    of at least two distinct points), at once: the same arithmetic, so the same weights to
    the bit.

    >>> import numpy as np
    >>> from judo.interesso.points import barycentric_weights
    >>> from judo.interesso.transcription.solution import barycentric_weights_rows
    >>> supports = np.array([[-1.0, 0.0, 1.0], [0.0, 1.0, 3.0]])
    >>> rows = barycentric_weights_rows(supports); print(rows[0])
    [ 0.5 -1.   0.5]
    >>> bool((rows[1] == barycentric_weights(supports[1])).all())
    True
    """
    supports = np.asarray(supports, dtype=np.float64)
    if supports.ndim != 2 or supports.shape[1] < 2:
        raise ValueError("supports must be a 2-D array of rows of at least two points")
    span = np.ptp(supports, axis=1)
    if not np.all(span > 0):
        raise ValueError("support points must be distinct")
    count = supports.shape[1]
    differences = (supports[:, :, None] - supports[:, None, :]) * (4.0 / span)[:, None, None]
    diagonal = np.arange(count)
    differences[:, diagonal, diagonal] = 1.0
    if np.any(differences == 0.0):
        raise ValueError("support points must be distinct")
    weights = 1.0 / np.prod(differences, axis=2)
    return weights / np.max(np.abs(weights), axis=1, keepdims=True)
