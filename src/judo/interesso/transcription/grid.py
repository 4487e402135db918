"""The geometry of a phase's transcription: nodes, differentiation and quadrature on a mesh.

Everything here is on the normalised span tau in [0, 1] and pure numpy: it depends on the
mesh and the point family only, not on the model.

>>> from judo.interesso import Radau
>>> from judo.interesso.transcription.grid import Grid
>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.points import Gauss, Lobatto
>>> [Grid(Mesh.uniform(2, 3), family).state_count for family in (Radau, Lobatto, Gauss)]
[7, 7, 9]
>>> grid = Grid(Mesh.uniform(2, 3))
>>> grid.state_tau.size, grid.collocation_tau.size, float(round(grid.weights.sum(), 12))
(7, 6, 1.0)
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache, cached_property
from typing import NamedTuple

import numpy as np
import scipy.sparse as sparse

from judo.interesso.mesh import Mesh
from judo.interesso.points import (
    Gauss,
    Lobatto,
    Points,
    Radau,
    RadauIIA,
    differentiation_matrix,
    interpolation_matrix,
    legendre_gauss,
)
from judo.interface.errors import InvalidOption

__all__ = ["FAMILIES", "GaussRule", "Grid"]

FAMILIES: tuple[type[Points], ...] = (Radau, RadauIIA, Lobatto, Gauss)


class GaussRule(NamedTuple):
    """Gauss points inside every interval, and the matrices that evaluate the solution there.

    ``state`` and ``derivative`` map state node values to the state polynomials and their
    d/dtau at the points; ``control`` maps control node values to the control polynomials.
    ``weights`` integrate over tau in [0, 1]; ``interval`` gives each point's interval.

    >>> from judo.interesso import Mesh
    >>> from judo.interesso.transcription.grid import Grid
    >>> rule = Grid(Mesh.uniform(2, 3)).gauss_rule(lambda n: n + 2)  # 5 points per interval
    >>> rule.tau.size, rule.state.shape, rule.interval.tolist()
    (10, (10, 7), [0, 0, 0, 0, 0, 1, 1, 1, 1, 1])
    """

    tau: np.ndarray
    weights: np.ndarray
    interval: np.ndarray
    state: sparse.csr_matrix
    derivative: sparse.csr_matrix
    control: sparse.csr_matrix


class Grid:
    """The nodes of a point family on a mesh, with states continuous across intervals.

    Each interval of degree n takes its layout from ``family(n)``: the state is a polynomial
    of degree n through the family's state nodes, and the dynamics are collocated at its n
    collocation nodes (see :class:`~judo.interesso.points.Points` and its subclasses). Where
    the state nodes hold both ends, an interval's last state node is the next one's first;
    otherwise (``Gauss``) the polynomial extrapolated to the right end must equal the next
    interval's first node (or, after the last interval, a final node): one continuity row per
    interval. Where the collocation nodes hold both ends (``Lobatto``), neighbouring intervals
    share that node and its control.

    Controls are polynomials of degree n - 1 through each interval's collocation nodes.

    Args:
        mesh: the intervals and their degrees.
        family: the point family: ``Radau``, ``RadauIIA``, ``Lobatto`` or ``Gauss``.

    >>> from judo.interesso import Gauss, Mesh
    >>> from judo.interesso.transcription.grid import Grid
    >>> Grid(Mesh.uniform(3, 2)).state_slices
    [(0, 3), (2, 5), (4, 7)]
    >>> Grid(Mesh.uniform(2, 2), Gauss).state_slices  # and a final node, 6
    [(0, 3), (3, 6)]
    """

    def __init__(self, mesh: Mesh, family: type[Points] = Radau) -> None:
        if family not in FAMILIES:
            raise InvalidOption(
                f"Grid: family must be Radau, RadauIIA, Lobatto or Gauss, got {family!r}"
            )
        minimum = family.minimum_degree
        if min(mesh.degrees) < minimum:
            raise InvalidOption(
                f"Grid: {family.__name__} needs degrees >= {minimum}, got the mesh {mesh.degrees}"
            )
        self.mesh = mesh
        self.family = family
        edges = np.asarray(mesh.boundaries)
        # Each interval's point family at its degree (one object per degree, immutable): its
        # nodes, weights and differentiation.
        own = {degree: family(degree) for degree in set(mesh.degrees)}
        self.intervals = [own[degree] for degree in mesh.degrees]
        # The last state node is the next one's first (all but Gauss).
        self._shared_state = self.intervals[0].shares_state_ends
        # The last collocation node is the next one's first (Lobatto).
        shared_control = self.intervals[0].shares_control_ends
        # Every interval's nodes at once, in the intervals' order (a loop over the intervals
        # cost 8 us each).
        support = [own[degree].state_nodes() for degree in mesh.degrees]
        positions = [own[degree].collocation_positions() for degree in mesh.degrees]
        sizes = np.array([nodes.size for nodes in support])
        counts = np.array([nodes.size for nodes in positions])
        state_first = _firsts(sizes - self._shared_state)
        control_first = _firsts(counts - shared_control)
        self.state_slices = list(zip(state_first.tolist(), (state_first + sizes).tolist()))
        self.collocation_slices = list(
            zip(control_first.tolist(), (control_first + counts).tolist())
        )
        # tau = a + (b - a) (x + 1) / 2 on each interval [a, b], one interval's arithmetic.
        owner = np.repeat(np.arange(sizes.size), sizes)
        widths = (edges[1:] - edges[:-1])[owner]
        tau = edges[owner] + widths * (np.concatenate(support) + 1.0) / 2.0
        position = np.concatenate(positions)
        node_owner = np.repeat(np.arange(sizes.size), counts)
        # Each interval's collocation nodes' tau (a Gauss grid's defect rows add its end).
        self._collocation_all = tau[_firsts(sizes)[node_owner] + position]
        self.state_tau = tau[_once(tau.size, _firsts(sizes), self._shared_state)]
        if not self._shared_state:
            self.state_tau = np.concatenate((self.state_tau, [1.0]))  # a Gauss grid's last node
        once = _once(position.size, _firsts(counts), shared_control)
        self.collocation_tau = self._collocation_all[once]
        self.collocation_index = (state_first[node_owner] + position)[once]
        self._counts = counts  # each interval's collocation nodes (and differentiation rows)
        self._control_first = control_first

    @property
    def state_count(self) -> int:
        """The number of state nodes.

        >>> from judo.interesso import Mesh
        >>> from judo.interesso.transcription.grid import Grid
        >>> Grid(Mesh.uniform(2, 3)).state_count
        7
        """
        return self.state_tau.size

    @property
    def collocation_count(self) -> int:
        """The number of distinct collocation nodes, where controls and the dynamics live.

        >>> from judo.interesso import Lobatto, Mesh
        >>> from judo.interesso.transcription.grid import Grid
        >>> mesh = Mesh.uniform(2, 3)
        >>> Grid(mesh).collocation_count, Grid(mesh, Lobatto).collocation_count  # 3 + 3 - 1
        (6, 5)
        """
        return self.collocation_tau.size

    @cached_property
    def differentiation(self) -> sparse.csr_matrix:
        """d/dtau of the state polynomials at each interval's collocation nodes, one row each.

        A node shared by two intervals (Lobatto) has a row for each.

        >>> import numpy as np
        >>> from judo.interesso import Mesh
        >>> from judo.interesso.transcription.grid import Grid
        >>> grid = Grid(Mesh.uniform(2, 3)); D = grid.differentiation
        >>> D.shape, bool(np.allclose(D @ grid.state_tau, 1.0))  # d/dtau of tau is 1
        ((6, 7), True)
        """
        widths, degrees = self.mesh.widths(), np.asarray(self.mesh.degrees)
        rows, state_first = _firsts(self._counts), np.array(self.state_slices)[:, 0]
        parts = []
        for degree in sorted(set(self.mesh.degrees)):  # the intervals of one degree at once
            members = np.flatnonzero(degrees == degree)
            derivative = self.family(degree).differentiation()
            scaled = derivative[None, :, :] * (2.0 / widths[members])[:, None, None]
            block_rows = rows[members][:, None] + np.arange(derivative.shape[0])[None, :]
            parts.append((scaled, block_rows, state_first[members]))
        return _block_rows(parts, (int(self._counts.sum()), self.state_count))

    @cached_property
    def defects(self) -> tuple[sparse.csr_matrix, sparse.csr_matrix]:
        """Matrices ``(A, B)``: the dynamics hold where ``A @ x = duration * B @ f``.

        ``x`` holds a state's node values and ``f`` its dynamics at the collocation nodes.
        Each collocation row is written on its interval's reference span [-1, 1] (d/dtau
        times half the interval's width), so that its size does not grow as the mesh is
        refined. A Gauss grid adds one continuity row per interval (with B zero): the next
        node minus the interval's polynomial extrapolated to its right end.

        >>> from judo.interesso import Gauss, Mesh
        >>> from judo.interesso.transcription.grid import Grid
        >>> A, B = Grid(Mesh.uniform(2, 2), Gauss).defects
        >>> A.shape, B.shape  # 2 x 2 collocation rows and 2 continuity rows
        ((6, 7), (6, 4))
        """
        widths, degrees = self.mesh.widths(), np.asarray(self.mesh.degrees)
        counts = self._counts
        continuity = 0 if self._shared_state else 1
        rows = np.concatenate(([0], np.cumsum(counts + continuity)))
        state_first = np.array([first for first, _ in self.state_slices])
        control_first = np.array([first for first, _ in self.collocation_slices])
        state: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        dynamics: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        # The intervals of one degree at once: their blocks are the degree's, placed.
        for degree in sorted(set(self.mesh.degrees)):
            members = np.flatnonzero(degrees == degree)
            derivative, end = _reference_defects(self.family, degree)
            count = derivative.shape[0]
            block_rows = rows[members][:, None] + np.arange(count)[None, :]
            state.append((derivative, block_rows, state_first[members]))
            diagonal = np.eye(count)[None, :, :] * (widths[members] / 2.0)[:, None, None]
            dynamics.append((diagonal, block_rows, control_first[members]))
            if continuity:  # the next interval's first node is the column after the block
                last = rows[members][:, None] + count
                state.append((np.hstack((-end, np.ones((1, 1)))), last, state_first[members]))
        shape = int(rows[-1])
        return (
            _block_rows(state, (shape, self.state_count)),
            _block_rows(dynamics, (shape, self.collocation_count)),
        )

    @cached_property
    def defect_tau(self) -> np.ndarray:
        """The normalised time of each row of :attr:`defects` (a continuity row: its end).

        >>> from judo.interesso import Gauss, Mesh
        >>> from judo.interesso.transcription.grid import Grid
        >>> Grid(Mesh.uniform(1, 2), Gauss).defect_tau.round(3)
        array([0.211, 0.789, 1.   ])
        """
        if self._shared_state:
            return self._collocation_all
        ends = np.cumsum(self._counts)
        return np.insert(self._collocation_all, ends, np.asarray(self.mesh.boundaries)[1:])

    @cached_property
    def weights(self) -> np.ndarray:
        """Quadrature weights at the collocation nodes for integrals over tau in [0, 1].

        >>> from judo.interesso import Mesh
        >>> from judo.interesso.transcription.grid import Grid
        >>> grid = Grid(Mesh.uniform(2, 3))
        >>> round(float(grid.weights @ grid.collocation_tau**2), 12)  # the integral of tau^2
        0.333333333333
        """
        counts = self._counts
        rule = np.concatenate([points.quadrature_weights() for points in self.intervals])
        positions = np.arange(rule.size) - np.repeat(_firsts(counts) - self._control_first, counts)
        weights = np.zeros(self.collocation_count)
        # Interval by interval: a node shared by two (Lobatto) sums theirs in that order.
        np.add.at(weights, positions, rule * np.repeat(self.mesh.widths(), counts) / 2.0)
        return weights

    def control_end_rows(self) -> tuple[np.ndarray, np.ndarray]:
        """Rows that give a control's value at tau = 0 and tau = 1 from its nodes.

        A control is a polynomial through its interval's collocation nodes, evaluated (or
        extrapolated, where the end is not a node) at the ends of the first and last intervals.

        >>> from judo.interesso import Mesh
        >>> from judo.interesso.transcription.grid import Grid
        >>> grid = Grid(Mesh.uniform(2, 3))
        >>> first, last = grid.control_end_rows()
        >>> float(first @ grid.collocation_tau), round(float(last @ grid.collocation_tau), 12)
        (0.0, 1.0)
        """
        rows = []
        for k, end in ((0, 0.0), (self.mesh.intervals - 1, 1.0)):
            part = slice(*self.collocation_slices[k])
            row = np.zeros(self.collocation_count)
            row[part] = interpolation_matrix(self.collocation_tau[part], np.array([end]))[0]
            rows.append(row)
        return rows[0], rows[1]

    def control_row(self, interval: int, end: int) -> np.ndarray:
        """The row that gives a control's value at an interval's start (``end`` 0) or end (1)
        from its nodes (extrapolated where that end is not a node).

        >>> from judo.interesso import Mesh
        >>> from judo.interesso.transcription.grid import Grid
        >>> grid = Grid(Mesh.uniform(2, 3))
        >>> round(float(grid.control_row(1, 0) @ grid.collocation_tau), 12)
        0.5
        """
        part = slice(*self.collocation_slices[interval])
        at = self.mesh.boundaries[interval + end]
        row = np.zeros(self.collocation_count)
        row[part] = interpolation_matrix(self.collocation_tau[part], np.array([at]))[0]
        return row

    def assessment(self, extra: int = 3) -> GaussRule:
        """Gauss points finer than the collocation: ``2 n + extra`` in an interval of degree n.

        >>> from judo.interesso.transcription.grid import Grid
        >>> from judo.interesso.mesh import Mesh
        >>> rule = Grid(Mesh.uniform(2, 3)).assessment()
        >>> rule.tau.size, float(round(rule.weights.sum(), 12))
        (18, 1.0)

        Made once per grid and ``extra`` (the accuracy assessment and the check's Hamiltonian
        both read it); its arrays are shared: do not change them.
        """
        return self.gauss_rule(lambda degree: 2 * degree + extra)

    def gauss_rule(self, points: Callable[[int], int]) -> GaussRule:
        """``points(n)`` Gauss points in each interval of degree n, and the matrices there.

        >>> from judo.interesso.transcription.grid import Grid
        >>> from judo.interesso.mesh import Mesh
        >>> Grid(Mesh.uniform(2, 3)).gauss_rule(lambda n: n + 2).tau.size
        10

        Made once per grid and count of points per degree: a method's residual rule, the
        accuracy assessment's and the check's Hamiltonian's read the same one. Its arrays are
        shared (read-only): do not change them.
        """
        counts = tuple((degree, points(degree)) for degree in sorted(set(self.mesh.degrees)))
        rules = self.__dict__.setdefault("_gauss_rules", {})
        if counts not in rules:
            rules[counts] = self._gauss_rule(dict(counts))
        return rules[counts]

    def _gauss_rule(self, points: dict[int, int]) -> GaussRule:
        """The Gauss rule of ``points[n]`` points in each interval of degree n."""
        edges, widths = np.asarray(self.mesh.boundaries), self.mesh.widths()
        degrees = np.asarray(self.mesh.degrees)
        # The matrices are those of the reference interval [-1, 1], one set per degree: the
        # Lagrange basis is invariant under the affine map onto an interval, and d/dtau is
        # d/dx times 2 / width. The intervals of one degree are placed at once.
        rules = {
            degree: _reference_rule(self.family, degree, count) for degree, count in points.items()
        }
        counts = np.array([rules[degree][0].size for degree in self.mesh.degrees])
        offsets = np.concatenate(([0], np.cumsum(counts)))
        tau, weights = np.empty(offsets[-1]), np.empty(offsets[-1])
        starts = {
            "state": np.array([first for first, _ in self.state_slices]),
            "control": np.array([first for first, _ in self.collocation_slices]),
        }
        entries: dict[str, list[tuple[np.ndarray, np.ndarray, np.ndarray]]] = {
            "state": [],
            "derivative": [],
            "control": [],
        }
        for degree, (nodes, rule, state, derivative, control) in rules.items():
            members = np.flatnonzero(degrees == degree)
            rows = offsets[members][:, None] + np.arange(nodes.size)[None, :]
            width = widths[members][:, None]
            tau[rows] = edges[members][:, None] + width * (nodes[None, :] + 1.0) / 2.0
            weights[rows] = rule[None, :] * width / 2.0
            scaled = derivative[None, :, :] * (2.0 / widths[members])[:, None, None]
            for name, values, first in (
                ("state", state, starts["state"][members]),
                ("derivative", scaled, starts["state"][members]),
                ("control", control, starts["control"][members]),
            ):
                entries[name].append((values, rows, first))
        shapes = {
            "state": self.state_count,
            "derivative": self.state_count,
            "control": self.collocation_count,
        }
        matrices = {
            name: _block_rows(parts, (tau.size, shapes[name])) for name, parts in entries.items()
        }
        owners = np.repeat(np.arange(self.mesh.intervals), counts)
        for array in (tau, weights, owners, *(m.data for m in matrices.values())):
            array.flags.writeable = False  # shared by every reader of this grid's rule
        return GaussRule(tau, weights, owners, **matrices)


def _firsts(sizes: np.ndarray) -> np.ndarray:
    """The first index of each of consecutive runs of ``sizes`` elements."""
    return np.cumsum(sizes) - sizes


def _once(size: int, firsts: np.ndarray, shared: bool) -> np.ndarray:
    """A mask of ``size`` nodes in runs starting at ``firsts``: all, or (``shared``: each run's
    first node is the previous one's last) all but the first of every run after the first."""
    keep = np.ones(size, dtype=bool)
    keep[firsts[1:]] = not shared
    return keep


def _block_rows(
    blocks: list[tuple[np.ndarray, np.ndarray, np.ndarray]], shape: tuple[int, int]
) -> sparse.csr_matrix:
    """The CSR matrix of blocks that each fill rows of their own, every row one block's:
    per part, the blocks' values (one block, or one per interval), their rows (intervals x
    block rows) and first columns. Placed row by row at once; zeros dropped: CasADi takes a
    stored zero for a structural nonzero, and with them each defect depended on every input
    of f at its node (the shuttle's Jacobian on 40 x Radau(3) had 12156 nonzeros, not 6434).

    >>> import numpy as np
    >>> from judo.interesso.transcription.grid import _block_rows
    >>> part = (np.array([[1.0, 0.0], [2.0, 3.0]]), np.array([[2, 0]]), np.array([1]))
    >>> _block_rows([part], (3, 3)).toarray().tolist()  # the zero dropped
    [[0.0, 2.0, 3.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    """
    widths = np.zeros(shape[0], dtype=np.int64)
    for values, rows, _ in blocks:
        widths[rows] = values.shape[-1]
    pointers = np.concatenate(([0], np.cumsum(widths)))
    data, col = np.empty(pointers[-1]), np.empty(pointers[-1], dtype=np.int32)
    for values, rows, first in blocks:
        step = np.arange(values.shape[-1])
        at = pointers[rows][:, :, None] + step
        data[at] = values
        col[at] = (first[:, None] + step)[:, None, :]
    kept = data != 0.0
    if not kept.all():
        pointers = np.concatenate(([0], np.cumsum(kept)))[pointers]
        data, col = data[kept], col[kept]
    return sparse.csr_matrix((data, col, pointers.astype(np.int32)), shape=shape)


@cache
def _reference_defects(family: type[Points], degree: int) -> tuple[np.ndarray, np.ndarray]:
    """One interval's defect blocks of ``family(degree)`` on [-1, 1]: the state polynomial's
    d/dx at the collocation nodes, and its value at the right end (a Gauss grid's continuity).

    >>> from judo.interesso.transcription.grid import _reference_defects
    >>> from judo.interesso.points import Radau
    >>> [array.shape for array in _reference_defects(Radau, 3)]
    [(3, 4), (1, 4)]
    """
    points = family(degree)
    end = interpolation_matrix(points.state_nodes(), np.array([1.0]))
    end.flags.writeable = False
    return points.differentiation(), end


@cache
def _reference_rule(family: type[Points], degree: int, count: int) -> tuple[np.ndarray, ...]:
    """``count`` Gauss nodes and weights on [-1, 1], and at them the state interpolation,
    its d/dx and the control interpolation of one interval of ``family(degree)``.

    >>> from judo.interesso.transcription.grid import _reference_rule
    >>> from judo.interesso.points import Radau
    >>> [array.shape for array in _reference_rule(Radau, 3, 5)]
    [(5,), (5,), (5, 4), (5, 4), (5, 3)]
    """
    points = family(degree)
    nodes, weights = legendre_gauss(count)
    support = points.state_nodes()
    control = support[points.collocation_positions()]
    arrays = (
        nodes,
        weights,
        interpolation_matrix(support, nodes),
        differentiation_matrix(support, nodes),
        interpolation_matrix(control, nodes),
    )
    for array in arrays:
        array.flags.writeable = False
    return arrays
