"""Meshes: a phase's normalised span [0, 1] cut into intervals, each with its own degree.

>>> from judo.interesso import Mesh
>>> mesh = Mesh.uniform(4, degree=3)
>>> mesh.intervals, mesh.widths()
(4, array([0.25, 0.25, 0.25, 0.25]))
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from judo.interface.errors import InvalidOption

__all__ = ["Mesh", "PIN_PARTS"]

PIN_PARTS = ("nodes", "start", "end")  # what of an interval's control a pin holds


@dataclass(frozen=True)
class Mesh:
    """Interval boundaries on the normalised span [0, 1] and the degree of each interval.

    Args:
        boundaries: increasing, from 0 to 1 (one more than the intervals).
        degrees: the number of collocation nodes of each interval.
        free: the indices of interior boundaries that the NLP moves (at a switch of the
            control, see :mod:`judo.interesso.switching.switches`): each within 45 % of either
            neighbouring interval of where it is given.
        pins: ``(interval, control, value, part)``: the control (by its position among the
            phase's controls) held at ``value`` on the interval's ``part``: ``"nodes"`` (all
            of them: a bound, beside a free boundary at a switch, so that the boundary is the
            switch), or its polynomial's value at the interval's ``"start"`` or ``"end"`` (the
            bound, where an interior arc leaves it at a kink: the control is continuous).
        path_pins: ``(interval, constraint, value)``: the path constraint (by its position
            among the phase's path constraints) held at ``value``, its active bound, at the
            interval's nodes, beside a free boundary at its junction (so that the boundary is
            the junction, where the controls kink).
        state_pins: ``(interval, state, value)``: the state (by its position among the
            phase's states) held at ``value``, its bound, at every state node of the
            interval: a state's boundary arc beside a free boundary at its junction, the
            control pinned at its bound on the other side (so that the boundary is where the
            state reaches its bound).
        kink_pins: ``(boundary, argument)``: a kink's argument (by its position among the
            phase's, :func:`judo.interesso.switching.kinks.kink_arguments`) held at zero at a free
            boundary, so that the boundary is where the argument crosses zero and each
            interval beside it holds one branch of the kinked function.
        guards: intervals on which the states' bounds hold between the nodes too (at
            degree + 1 Gauss points), where a state met its bound on the previous mesh: else
            the polynomial leaves the bound between nodes that touch it, and the objective
            profits by the bound's multiplier times that overshoot.
        control_guards: intervals on which the controls' bounds hold between the nodes too
            (at degree + 1 Gauss points), where a control's polynomial left its bounds between
            its nodes on the previous mesh (a feed swinging from -1.8 to 3.8 between nodes
            bounded by 0 and 2).

    >>> from judo.interesso import Mesh
    >>> Mesh((0.0, 0.5, 1.0), (3, 5)).degrees
    (3, 5)
    """

    boundaries: tuple[float, ...]
    degrees: tuple[int, ...]
    free: tuple[int, ...] = ()
    pins: tuple[tuple[int, int, float, str], ...] = ()
    guards: tuple[int, ...] = ()
    control_guards: tuple[int, ...] = ()
    path_pins: tuple[tuple[int, int, float], ...] = ()
    state_pins: tuple[tuple[int, int, float], ...] = ()
    kink_pins: tuple[tuple[int, int], ...] = ()

    def __post_init__(self) -> None:
        edges = np.asarray(self.boundaries, dtype=float)
        if edges.ndim != 1 or edges.size < 2 or edges[0] != 0.0 or edges[-1] != 1.0:
            raise InvalidOption(f"Mesh: boundaries must run from 0 to 1, got {self.boundaries}")
        if np.any(np.diff(edges) <= 0):
            raise InvalidOption(f"Mesh: boundaries must increase strictly, got {self.boundaries}")
        if len(self.degrees) != edges.size - 1:
            raise InvalidOption(
                f"Mesh: {edges.size - 1} intervals need as many degrees, got {len(self.degrees)}"
            )
        # Python ints (the usual degrees) are checked at once, other kinds one by one.
        degrees = self.degrees
        plain = set(map(type, degrees)) <= {int} and min(degrees, default=1) >= 1
        if not plain and any(not isinstance(d, (int, np.integer)) or d < 1 for d in degrees):
            raise InvalidOption(f"Mesh: degrees must be integers >= 1, got {self.degrees}")
        object.__setattr__(self, "boundaries", tuple(edges.tolist()))
        degrees = tuple(degrees) if plain else tuple(int(d) for d in degrees)
        object.__setattr__(self, "degrees", degrees)
        free = tuple(sorted({int(b) for b in self.free}))
        if any(not 0 < b < edges.size - 1 for b in free):
            raise InvalidOption(f"Mesh: free boundaries must be interior indices, got {self.free}")
        object.__setattr__(self, "free", free)
        pins = tuple(sorted((int(k), int(i), float(v), str(w)) for k, i, v, w in self.pins))
        if any(not 0 <= k < edges.size - 1 or w not in PIN_PARTS for k, _, _, w in pins):
            raise InvalidOption(
                f"Mesh: pins must name intervals of the mesh and one of {PIN_PARTS}, got "
                f"{self.pins}"
            )
        object.__setattr__(self, "pins", pins)
        path_pins = tuple(sorted((int(k), int(i), float(v)) for k, i, v in self.path_pins))
        if any(not 0 <= k < edges.size - 1 for k, _, _ in path_pins):
            raise InvalidOption(f"Mesh: path_pins must name intervals, got {self.path_pins}")
        object.__setattr__(self, "path_pins", path_pins)
        state_pins = tuple(sorted((int(k), int(i), float(v)) for k, i, v in self.state_pins))
        if any(not 0 <= k < edges.size - 1 for k, _, _ in state_pins):
            raise InvalidOption(f"Mesh: state_pins must name intervals, got {self.state_pins}")
        object.__setattr__(self, "state_pins", state_pins)
        kink_pins = tuple(sorted({(int(b), int(i)) for b, i in self.kink_pins}))
        if any(b not in free for b, _ in kink_pins):
            raise InvalidOption(f"Mesh: kink_pins must name free boundaries, got {self.kink_pins}")
        object.__setattr__(self, "kink_pins", kink_pins)
        guards = tuple(sorted({int(k) for k in self.guards}))
        if any(not 0 <= k < edges.size - 1 for k in guards):
            raise InvalidOption(f"Mesh: guards must name intervals, got {self.guards}")
        object.__setattr__(self, "guards", guards)
        control_guards = tuple(sorted({int(k) for k in self.control_guards}))
        if any(not 0 <= k < edges.size - 1 for k in control_guards):
            raise InvalidOption(
                f"Mesh: control_guards must name intervals, got {self.control_guards}"
            )
        object.__setattr__(self, "control_guards", control_guards)

    def free_window(self, boundary: int) -> tuple[float, float]:
        """Where a free boundary may move: 45 % into either neighbouring interval.

        >>> from judo.interesso import Mesh
        >>> Mesh((0.0, 0.5, 1.0), (3, 3), free=(1,)).free_window(1)
        (0.275, 0.725)
        """
        edges = self.boundaries
        left, right = edges[boundary] - edges[boundary - 1], edges[boundary + 1] - edges[boundary]
        return edges[boundary] - 0.45 * left, edges[boundary] + 0.45 * right

    def unpinned(self) -> Mesh:
        """The mesh with no free boundaries and no pins of controls, path constraints, states
        or kinks (its guards kept).

        >>> from judo.interesso import Mesh
        >>> Mesh((0.0, 0.5, 1.0), (3, 3), free=(1,), pins=((0, 0, 1.0, "nodes"),)).unpinned().free
        ()
        """
        return dataclasses.replace(
            self, free=(), pins=(), path_pins=(), state_pins=(), kink_pins=()
        )

    def split_at(self, points: Sequence[float]) -> Mesh:
        """The mesh with a boundary at each of ``points`` (normalised times): an interval that
        holds one inside is split there, both parts keeping its degree.

        >>> from judo.interesso import Mesh
        >>> Mesh.uniform(2, 3).split_at([0.25, 0.5]).boundaries
        (0.0, 0.25, 0.5, 1.0)
        """
        edges = np.asarray(self.boundaries)
        new = np.sort(np.asarray([float(p) for p in points], dtype=float))
        # A point within 1e-12 of an edge, or of the point kept before it, is no new edge.
        k = np.clip(np.searchsorted(edges, new), 1, edges.size - 1)
        near = np.minimum(np.abs(new - edges[k - 1]), np.abs(new - edges[k])) < 1e-12
        kept: list[float] = []
        for point in new[~near].tolist():
            if not kept or point - kept[-1] >= 1e-12:
                kept.append(point)
        if not kept:
            return self
        merged = np.sort(np.concatenate([edges, kept]))
        # Each interval keeps the degree of the interval of this mesh that holds it.
        within = np.searchsorted(edges, merged[:-1], side="right") - 1
        degrees = np.asarray(self.degrees)[within]
        return Mesh(tuple(merged.tolist()), tuple(int(d) for d in degrees))

    def moved(self, positions: dict[int, float]) -> Mesh:
        """The mesh with its free boundaries at ``positions`` (by boundary index).

        >>> from judo.interesso import Mesh
        >>> Mesh((0.0, 0.5, 1.0), (3, 3), free=(1,)).moved({1: 0.6}).boundaries
        (0.0, 0.6, 1.0)
        """
        edges = list(self.boundaries)
        for boundary, value in positions.items():
            edges[boundary] = float(value)
        return dataclasses.replace(self, boundaries=tuple(edges))

    @classmethod
    def uniform(cls, intervals: int, degree: int) -> Mesh:
        """A mesh of equal intervals of one degree.

        >>> from judo.interesso import Mesh
        >>> Mesh.uniform(2, 4).boundaries
        (0.0, 0.5, 1.0)
        """
        if not isinstance(intervals, (int, np.integer)) or intervals < 1:
            raise InvalidOption(
                f"Mesh.uniform: intervals must be an integer >= 1, got {intervals!r}"
            )
        return cls(tuple(np.linspace(0.0, 1.0, intervals + 1)), (degree,) * intervals)

    @property
    def intervals(self) -> int:
        """The number of intervals.

        >>> from judo.interesso import Mesh
        >>> Mesh.uniform(5, 3).intervals
        5
        """
        return len(self.degrees)

    def widths(self) -> np.ndarray:
        """The width of each interval on [0, 1].

        >>> from judo.interesso import Mesh
        >>> Mesh((0.0, 0.25, 1.0), (3, 3)).widths()
        array([0.25, 0.75])
        """
        return np.diff(self.boundaries)

    def describe(self) -> str:
        """A short description, e.g. ``"50 intervals, degree 3"``.

        >>> from judo.interesso import Mesh
        >>> Mesh((0.0, 0.5, 1.0), (3, 5)).describe()
        '2 intervals, degrees 3-5'
        """
        low, high = min(self.degrees), max(self.degrees)
        degree = f"degree {low}" if low == high else f"degrees {low}-{high}"
        return f"{self.intervals} interval{'s' if self.intervals > 1 else ''}, {degree}"
