"""Guards: the bounds of states and controls held between the nodes, on the intervals of the
next mesh where the solved polynomials overshot them (:func:`guarded`).

>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.switching.guards import guarded
>>> guarded(Mesh.uniform(2, 3), None, None, 0, 0.0, 1.0).guards
()
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence

import numpy as np

from judo.interesso.mesh import Mesh
from judo.interesso.switching.junctions import on_bound

__all__ = ["guarded"]


def guarded(
    mesh: Mesh,
    problem,  # noqa: ANN001
    solution,  # noqa: ANN001
    phase: int,
    t0: float,
    tf: float,
    before: Mesh | None = None,
    tolerance: float = 1e-6,
    switches: Sequence[float] = (),
) -> Mesh:
    """The mesh with guards (``Mesh.guards``) where a state's polynomial left its bound
    between the nodes in ``solution`` by more than ``OVERSHOOT`` times the tolerance (an
    interval with a node on the bound, and its neighbours), and where ``before`` (the mesh
    solved) had them, so that a guard that worked is kept. The objective profits from an
    overshoot by about the bound's multiplier times it (on Bryson-Denham with l = 1/9, 9
    times it, relatively), so that an overshoot of a hundredth of the tolerance is left.
    (The same for path constraints, where their multipliers are not zero, was measured worse
    on rayleigh_mixed: its error rose from 6e-5 to 8e-4 and stalled.)

    >>> from judo.interesso.switching.guards import guarded
    >>> from judo.interesso.mesh import Mesh
    >>> guarded(Mesh.uniform(2, 3), None, None, 0, 0.0, 1.0).guards  # nothing solved: none
    ()
    """
    if solution is None or not tf > t0:
        return mesh
    edges = np.asarray(mesh.boundaries)
    touched: set[int] = set()
    if before is not None:
        touched |= _carried(edges, before, before.guards)
    for index in problem.states(phase):
        variable = problem.variables[index]
        trajectory = solution.trajectories.get(index)
        if trajectory is None or not hasattr(trajectory, "supports"):
            continue
        nodes = np.concatenate(trajectory.node_values)
        scale = 1.0 + float(np.max(np.abs(nodes)))
        sizes = [values.size for values in trajectory.node_values]
        firsts = np.concatenate(([0], np.cumsum(sizes[:-1]))).astype(int)
        for bound in (variable.lower, variable.upper):
            if not math.isfinite(bound):
                continue
            # The intervals with a node on the bound, sampled in one call of the trajectory.
            near = np.logical_or.reduceat(on_bound(nodes, bound, scale), firsts)
            side = 1.0 if bound == variable.upper else -1.0
            intervals = np.flatnonzero(near)
            excess = _largest(
                trajectory,
                intervals,
                lambda between: side * (between - bound),  # noqa: B023 (called at once)
            )
            for k in intervals[excess > OVERSHOOT * tolerance * scale]:
                touched |= _around(edges, trajectory.supports[k], t0, tf)
    guards = {k for k in touched if 0 <= k < mesh.intervals}
    control_guards = _control_overshoots(mesh, problem, solution, phase, t0, tf, before, switches)
    if not guards and not control_guards:
        return mesh
    return dataclasses.replace(mesh, guards=tuple(guards), control_guards=tuple(control_guards))


def _carried(edges: np.ndarray, before: Mesh, guarded: tuple[int, ...]) -> set[int]:
    """The intervals of the mesh ``edges`` inside the ``guarded`` intervals of ``before``
    (each old guarded interval, as the new intervals it spans), so that a guard that worked is
    kept."""
    old = np.asarray(before.boundaries)
    found: set[int] = set()
    for k in guarded:
        inside = (edges[:-1] < old[k + 1] - 1e-12) & (edges[1:] > old[k] + 1e-12)
        found |= set(np.flatnonzero(inside).tolist())
    return found


def _control_overshoots(
    mesh: Mesh,
    problem,  # noqa: ANN001
    solution,  # noqa: ANN001
    phase: int,
    t0: float,
    tf: float,
    before: Mesh | None,
    switches: Sequence[float],
) -> set[int]:
    """The intervals of ``mesh`` (and their neighbours) where a control's polynomial left its
    bounds between its nodes in ``solution`` by more than ``CONTROL_OVERSHOOT`` of its range,
    and those ``before`` guarded: its overshoot is applied clipped, as an actuator would, and
    a polynomial free to swing between its nodes (a fed-batch feed from -1.8 to 3.8 between
    nodes bounded by 0 and 2) keeps the dynamics' error at 0.1 however the interval is split.
    Not an interval that holds one of ``switches`` (the times put on the mesh), or is next to
    one: the jump's own overshoot and ringing, which the boundary placed there removes (guarded
    too, the triple integrator's bang-bang solve took 112 IPOPT iterations instead of 47, the
    guards taking their share of the pins' multipliers)."""
    edges = np.asarray(mesh.boundaries)
    touched: set[int] = set()
    if before is not None:
        touched |= _carried(edges, before, before.control_guards)
    for index in problem.controls(phase):
        variable = problem.variables[index]
        trajectory = solution.trajectories.get(index)
        lower, upper = variable.lower, variable.upper
        if trajectory is None or not hasattr(trajectory, "supports"):
            continue
        if not (math.isfinite(lower) and math.isfinite(upper)):
            continue
        supports = trajectory.supports
        firsts = np.array([support[0] for support in supports])
        lasts = np.array([support[-1] for support in supports])
        width = lasts - firsts
        near = np.zeros(len(supports), dtype=bool)
        for time in switches:
            near |= (firsts - width <= time) & (time <= lasts + width)
        intervals = np.flatnonzero(~near)
        excess = _largest(
            trajectory,
            intervals,
            lambda between: np.maximum(between - upper, lower - between),  # noqa: B023
        )
        for k in intervals[excess > CONTROL_OVERSHOOT * (upper - lower)]:
            middle = np.array([0.5 * (supports[k][0] + supports[k][-1])])
            touched |= _around(edges, middle, t0, tf)
    return {k for k in touched if 0 <= k < mesh.intervals}


# A control's polynomial that leaves its bounds between the nodes by more than this fraction
# of its range is guarded on the next mesh.
CONTROL_OVERSHOOT = 0.1


# A state's polynomial that leaves its bound between the nodes by more than this times the
# tolerance, relative to 1 + max |x|, is guarded on the next mesh.
OVERSHOOT = 1e-2


def _largest(
    trajectory,  # noqa: ANN001
    intervals: np.ndarray,
    excess: Callable[[np.ndarray], np.ndarray],
) -> np.ndarray:
    """The largest ``excess`` of ``trajectory``'s values at ``4 n + 1`` even times over each
    of its ``intervals`` (from its first support node to its last, n of them), the trajectory
    called once on them all (it was called once per interval: a sixth of the shuttle's
    solves' read-back). The times are ``np.linspace``'s, to the bit.

    >>> import numpy as np
    >>> from judo.interesso.switching.guards import _largest
    >>> from judo.interesso.transcription.solution import PiecewisePolynomial
    >>> line = PiecewisePolynomial([0.0, 1.0, 2.0], [np.array([0.0, 1.0]), np.array([1.0, 2.0])],
    ...                            [np.array([0.0, 1.0]), np.array([1.0, 4.0])])
    >>> _largest(line, np.array([0, 1]), lambda values: values).tolist()
    [1.0, 4.0]
    """
    supports = trajectory.supports
    counts = np.array([4 * supports[k].size + 1 for k in intervals], dtype=int)
    if not intervals.size:
        return np.zeros(0)
    firsts = np.array([supports[k][0] for k in intervals])
    lasts = np.array([supports[k][-1] for k in intervals])
    # np.linspace's arithmetic, row by row: start + i * ((stop - start) / (num - 1)), the last
    # time the stop.
    offsets = np.concatenate(([0], np.cumsum(counts)))
    steps = np.arange(offsets[-1]) - np.repeat(offsets[:-1], counts)
    deltas = lasts - firsts
    step = np.repeat(deltas / (counts - 1), counts)
    times = steps * step
    # (Where a step is zero, np.linspace scales the counts by the span instead: the same but
    # for a span too small to divide.)
    zero = step == 0.0
    times[zero] = (
        steps[zero] / np.repeat(counts - 1, counts)[zero] * np.repeat(deltas, counts)[zero]
    )
    times += np.repeat(firsts, counts)
    times[offsets[1:] - 1] = lasts
    return np.maximum.reduceat(excess(trajectory(times)), offsets[:-1])


def _around(edges: np.ndarray, times: np.ndarray, t0: float, tf: float) -> set[int]:
    """The intervals (on normalised ``edges``) that hold ``times``, and their neighbours."""
    found: set[int] = set()
    for time in times:
        k = int(np.clip(np.searchsorted(edges, (time - t0) / (tf - t0)) - 1, 0, edges.size - 2))
        found |= {k - 1, k, k + 1}
    return found
