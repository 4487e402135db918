"""A kink held on a mesh boundary: the control at its bound on the interval before the
boundary, leaving it on the interval after (as a kink's free boundary pins it), is a kink on
that boundary whatever the node labels of :mod:`judo.interesso.switching.switches` say.

A control that leaves its bound gradually stays within the labels' margin of it (1e-3 of the
bounds' range) for a while after the kink, so that the labels put the transition later, and
its estimate there may be typed a jump, which is not placed; :func:`held_boundary` finds the
boundary the NLP put the kink on instead.

>>> from judo.interesso.switching.held import HELD
>>> HELD
1e-06
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from judo.interesso.switching.polynomials import interpolant

__all__ = ["HELD", "held_boundary"]

# A control at its bound to this fraction of the bounds' range is held there (a kink's free
# boundary pins it: find_switches' ``held``).
HELD = 1e-6


def held_boundary(
    edges: np.ndarray,
    supports: Sequence[np.ndarray],
    values: Sequence[np.ndarray],
    bounds: tuple[float, float],
    span: tuple[int, int],
    time: float,
) -> int | None:
    """The boundary between interval ``k - 2`` and the interior arc's interval ``j``
    (``span``) after the last interval whose nodes are all at ``bound`` within ``HELD`` of
    ``spread`` (``bounds``: the bound and the bounds' range), if the next interval's polynomial
    starts there at the bound within the same and the estimate ``time`` lies inside an
    interval beside it, or in the arc's second interval with the control off the bound at
    every node from the boundary on (:func:`_departing`); else None.
    :func:`~judo.interesso.switching.switches.find_switches` (``held``) puts the kink there.
    The estimate must lie inside an interval beside that boundary or on the arc's side of it,
    not on the bound's far end, where a jump's estimate stops when its integral test has no
    root: at 30 states a boundary held at a coarse mesh's estimate and kept against such an
    estimate (0.2; the boundary at 0.2148, the kink at 0.2169) crept one interval a mesh
    towards the kink, 50 iterations instead of 37.

    A kink's free boundary holds the control at its bound on the interval before it and the
    arc's start at the bound (``Mesh.pins``), so that the NLP's junction is that boundary. The
    node labels need not show it: on ``heat_bounded_boundary`` at 100 states the control
    leaves its bound slowly on intervals 1e-4 wide, its first intervals on the arc within the
    labels' margin of the bound, and after a solve with the kink's boundary free the kink was
    estimated 6e-5 later and typed a jump, which is not placed; the next mesh lost the free
    boundary and its error rose from 3.5e-6 to 1.6e-3. The next interval has no node at the
    bound (else it holds the kink inside, the polynomial reaching the bound by its end: on the
    many-state chain of ``benchmarks/references/_many_states.py`` that moved an entering kink
    from 0.824 to a boundary at 0.85, 17 to 39 iterations); so an entering kink, whose arc's
    last node is its boundary, is not kept this way.

    >>> import numpy as np
    >>> from judo.interesso.switching.held import held_boundary
    >>> edges = np.array([0.0, 1.0, 2.0, 3.0])
    >>> supports = [np.array([0.5, 1.0]), np.array([1.5, 2.0]), np.array([2.5, 3.0])]
    >>> values = [np.ones(2), 1.0 - 0.1 * (supports[1] - 1.0), 0.8 * np.ones(2)]
    >>> held_boundary(edges, supports, values, (1.0, 2.0), (1, 2), 1.3)
    1
    """
    (bound, spread), (k, j) = bounds, span
    close = HELD * spread
    for m in range(j - 1, max(k - 3, -1), -1):
        if not np.all(np.abs(np.asarray(values[m], dtype=float) - bound) <= close):
            continue
        arc = np.asarray(values[m + 1], dtype=float)
        if np.any(np.abs(arc - bound) <= close):
            return None  # a node at the bound: the interval holds the kink, not its start
        start = interpolant(supports[m + 1], arc, edges[m + 1])
        inside = edges[m] < time < edges[m + 2] or _departing(
            edges, values, (bound, close), m + 1, time
        )
        return m + 1 if inside and abs(float(start[0]) - bound) <= close else None
    return None


def _departing(
    edges: np.ndarray,
    values: Sequence[np.ndarray],
    bound: tuple[float, float],
    first: int,
    time: float,
) -> bool:
    """Whether ``time`` lies in the interval after interval ``first`` (the arc's first, after
    a held boundary) and the control is off the bound by more than ``close`` at every node of
    both (``bound``: the bound and ``close``): it left the bound at the boundary and did not
    come back, and the estimate is where it left the labels' margin (at 1e-3 of the range).

    On ``heat_bounded_boundary`` at 100 states the kink's free boundary came back at
    0.2067570 on 223 intervals, the arc's first interval 5.8e-5 wide, its nodes 2e-4 to 8e-4
    below the bound and the next interval's 9e-4 to 1.4e-3: the estimate, a jump at 0.206818,
    fell 3e-6 past the arc's first interval, so the kink was not kept on its boundary; the
    next mesh had none (its error 1.3e-6 to 1.1e-2), and the loop ended OTHER_LIMIT at 1.40e-6.
    Kept, met at 9.98e-7 on the tenth mesh. The distance to the bound need not grow node to
    node: it falls back a little at the first node after an interval's last Radau node (1.0e-3
    then 9e-4), IPOPT's complementarity, which is smallest where the node's weight is.

    >>> import numpy as np
    >>> from judo.interesso.switching.held import _departing
    >>> edges = np.array([0.0, 1.0, 2.0, 3.0])
    >>> values = [np.ones(2), np.array([0.99, 0.98]), np.array([0.985, 0.97])]
    >>> bound = (1.0, 1e-6)
    >>> _departing(edges, values, bound, 1, 2.5), _departing(edges, values, bound, 1, 1.5)
    (True, False)
    """
    (level, close), last = bound, int(np.searchsorted(edges, time, side="right")) - 1
    if last != first + 1 or last >= len(values):
        return False
    nodes = np.concatenate([np.asarray(values[m], dtype=float) for m in (first, last)])
    return bool(np.all(np.abs(nodes - level) > close))
