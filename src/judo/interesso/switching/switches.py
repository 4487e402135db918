"""Switches of non-smooth controls: found on a solution, and put on mesh boundaries.

An optimal control that jumps (a bang-bang switch, the entry of a singular arc) or kinks (a
bound that starts or stops being active) is not smooth where it does so, and a polynomial
interval holding that time converges slowly however it is refined. This module finds such
times on a solved mesh and moves (or adds) a mesh boundary to each, so that every interval
holds a smooth piece, on which p-refinement converges.

A switch is found per control with finite bounds, from the control's own interval
polynomials (plain arrays, no symbolic model): each node is labelled at the lower bound, at
the upper bound or between (within 1e-3 of the bound's range). A run of nodes at one bound
followed by a run at the other, or by nodes between, is a switch (or a junction), and its
time is estimated in the interval(s) that hold the transition:

- a jump between the bounds (``"bang-bang"``): the time ``t_s`` at which the piecewise-constant
  control ``u_a`` on ``[a, t_s]``, ``u_b`` on ``[t_s, b]`` has the same integral as the
  control's polynomial on ``[a, b]`` (the state increment the dynamics see, exact for a control
  entering linearly); iterated on successive meshes, the boundary at ``t_s`` leaves a smaller
  transition interval each time;
- a bound meeting an interior arc (a junction): where the interior arc's polynomial,
  continued from its nearest interval that is wholly interior, reaches the bound (a
  ``"kink"`` of a continuous control); if it does not reach it there (a ``"jump"``, as into a
  singular arc), the
  same integral match with the continued arc in place of ``u_b``.

>>> from judo.interesso.mesh import Mesh
>>> from judo.interesso.switching.switch_mesh import mesh_with_switches
>>> from judo.interesso.switching.switches import find_switches
>>> import numpy as np
>>> edges = np.array([0.0, 1.0, 2.0, 3.0])
>>> supports = [np.array([0.0, 0.5, 1.0]), np.array([1.0, 1.5, 2.0]), np.array([2.0, 2.5, 3.0])]
>>> values = [np.ones(3), np.array([1.0, 0.0, -1.0]), -np.ones(3)]
>>> from judo.interface.switches import VariableSource
>>> switch, = find_switches(edges, supports, values, -1.0, 1.0, VariableSource(0, "u"))
>>> str(switch.kind), switch.source, round(switch.time, 12)
('bang-bang', VariableSource(index=0, name='u'), 1.5)
>>> mesh_with_switches(Mesh.uniform(3, 3), [switch.time / 3]).boundaries
(0.0, 0.3333333333333333, 0.5, 0.6666666666666666, 1.0)
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from judo.interesso.switching.held import held_boundary
from judo.interesso.switching.polynomials import integral_of, interpolant
from judo.interface.switches import Switch, SwitchKind, SwitchSource

__all__ = ["Switch", "chattering", "find_switches", "total_variation"]

# A node is at a bound when within this fraction of the bounds' range of it.
AT_BOUND = 1e-3
# A junction is a kink (the arc, continued, meets the bound) when the bound then the
# continued arc have the control's integral over the span to this fraction of the range
# times the span; else a jump.
KINK = 1e-3
# The kind of an interval whose nodes do not share one label.
MIXED = 2


def _labels(values: np.ndarray, lower: float, upper: float) -> np.ndarray:
    """-1 at the lower bound, +1 at the upper, 0 between."""
    span = upper - lower
    labels = np.zeros(values.shape, dtype=int)
    labels[values <= lower + AT_BOUND * span] = -1
    labels[values >= upper - AT_BOUND * span] = 1
    return labels


def find_switches(
    edges: np.ndarray,
    supports: Sequence[np.ndarray],
    values: Sequence[np.ndarray],
    lower: float,
    upper: float,
    source: SwitchSource,
    phase: int = 0,
    held: bool = False,
) -> list[Switch]:
    """The switches of one control, from its polynomial on each interval.

    Args:
        edges: the interval boundaries in time.
        supports: per interval, the times of the control's nodes.
        values: per interval, the control's values there.
        lower, upper: the control's bounds (no switch is looked for unless both are finite).
        source: what the values are of (a control, or a path constraint's slack), for the
            record.
        held: a bound left onto an interior arc from a boundary where the control was held
            at it is a kink on that boundary (see
            :func:`~judo.interesso.switching.held.held_boundary`).

    A transition that spans more than two intervals (a bound left gradually) is not a switch
    this looks for.

    >>> import numpy as np
    >>> from judo.interesso.switching.switches import find_switches
    >>> edges = np.array([0.0, 1.0, 2.0])
    >>> supports = [np.array([0.2, 0.8]), np.array([1.2, 1.8])]
    >>> from judo.interface.switches import VariableSource
    >>> u = VariableSource(0, "u")
    >>> round(find_switches(edges, supports, [np.zeros(2), np.ones(2)], 0.0, 1.0, u)[0].time, 12)
    1.0
    """
    if not (math.isfinite(lower) and math.isfinite(upper)) or upper <= lower:
        return []
    intervals = len(supports)
    labels = [_labels(np.asarray(v, dtype=float), lower, upper) for v in values]
    # Each interval's kind: its label if all its nodes share it, else MIXED.
    kinds: list[int] = [
        int(lab[0]) if lab.size and np.all(lab == lab[0]) else MIXED for lab in labels
    ]
    # One interval wholly between the bounds, from one bound to the other, is the
    # transition of a bang-bang switch (a smeared step), not an arc.
    for m in range(1, intervals - 1):
        if kinds[m] == 0 and kinds[m - 1] in (-1, 1) and kinds[m + 1] == -kinds[m - 1]:
            kinds[m] = MIXED
    found: list[Switch] = []
    for k, j in _leaving_bounds(kinds):
        switch = _estimate(
            edges, supports, values, lower, upper, source, phase, k, j, kinds[k], kinds[j], held
        )
        if switch is not None:
            found.append(switch)
    # Transitions from an interior arc onto a bound: the same, read backwards in time.
    for k, j in _leaving_bounds(kinds[::-1], onto_arcs_only=True):
        reversed_switch = _estimate(
            -edges[::-1],
            [-s[::-1] for s in supports[::-1]],
            [v[::-1] for v in values[::-1]],
            lower,
            upper,
            source,
            phase,
            k,
            j,
            kinds[intervals - 1 - k],
            0,
            held,
        )
        if reversed_switch is not None:
            found.append(
                Switch(
                    -reversed_switch.time,
                    source,
                    reversed_switch.kind,
                    reversed_switch.after,
                    reversed_switch.before,
                    phase,
                    reversed_switch.width,
                    reversed_switch.chattering,
                )
            )
    return sorted(found, key=lambda s: s.time)


def _leaving_bounds(kinds: list[int], onto_arcs_only: bool = False) -> list[tuple[int, int]]:
    """The pairs ``(k, j)`` of intervals, in the order of ``kinds`` (each interval's label:
    -1 or 1 at a bound, 0 between, ``MIXED``), where a run at a bound ends at k and, after at
    most two mixed intervals, interval j is at the other bound or between (between only, with
    ``onto_arcs_only``).

    >>> from judo.interesso.switching.switches import MIXED, _leaving_bounds
    >>> _leaving_bounds([1, 1, MIXED, -1, -1, 0])
    [(1, 3), (4, 5)]
    """
    intervals, pairs = len(kinds), []
    k = 0
    while k < intervals:
        if kinds[k] not in (-1, 1):
            k += 1
            continue
        bound = kinds[k]
        # The run of intervals at this bound ends at interval k.
        while k + 1 < intervals and kinds[k + 1] == bound:
            k += 1
        # Mixed intervals after it (at most two), then the next interval of one kind.
        j = k + 1
        while j < intervals and kinds[j] == MIXED and j - k <= 2:
            j += 1
        following = kinds[j] if j < intervals else MIXED
        # No other arc after it, or a brief departure from the bound and back: none.
        if following != MIXED and following != bound and (following == 0 or not onto_arcs_only):
            pairs.append((k, j))
        k = j
    return pairs


def _estimate(
    edges: np.ndarray,
    supports: Sequence[np.ndarray],
    values: Sequence[np.ndarray],
    lower: float,
    upper: float,
    source: SwitchSource,
    phase: int,
    k: int,
    j: int,
    bound: int,
    following: int,
    held: bool = False,
) -> Switch | None:
    """The switch between interval k (wholly at ``bound``) and interval j > k (wholly at
    the other bound, or wholly interior: ``following`` 0), through the mixed intervals
    between them.

    The estimate spans intervals k to j, both included: a switch put on a boundary a little
    off leaves the control within the labels' margin of its bound on the wrong side, and
    the integral over both intervals still sees it (and moves the switch on)."""
    value_a = upper if bound == 1 else lower
    first, last = float(edges[k]), float(edges[j + 1])
    area = sum(integral_of(supports[m], values[m], edges[m], edges[m + 1]) for m in range(k, j + 1))
    if following != 0:
        value_b = upper if following == 1 else lower
        share = (area - value_b * (last - first)) / (value_a - value_b)
        time = first + min(max(share, 0.0), last - first)
        width = float(edges[j] - edges[k + 1])
        return Switch(time, source, SwitchKind.BANG_BANG, value_a, value_b, phase, width)
    # An interior arc follows: continued back over the mixed intervals and interval k, and a
    # little into interval j, by the quadratic through its nodes nearest the junction (a
    # high-degree interval's own polynomial, continued, wanders).
    support, arc = supports[j], np.asarray(values[j], dtype=float)
    start = float(edges[j])
    near = min(support.size, 4)
    order = min(2, near - 1)
    fit = np.polyfit(support[:near], arc[:near], order) if order >= 0 else np.array([value_a])
    ends = (first, start, last)
    time = _kink_time(fit, support, arc, value_a, ends, area, upper - lower)
    kind = SwitchKind.KINK
    if math.isnan(time):
        kind = SwitchKind.JUMP
        time = _jump_time(supports[j : j + 2], values[j : j + 2], value_a, ends, area)
    if held:
        boundary = held_boundary(edges, supports, values, (value_a, upper - lower), (k, j), time)
        if boundary is not None:  # the control was held at the bound up to there
            kind, time = SwitchKind.KINK, float(edges[boundary])
            support, arc = supports[boundary], np.asarray(values[boundary], dtype=float)
    after = min(max(float(interpolant(support, arc, np.array([time]))[0]), lower), upper)
    if kind is SwitchKind.KINK:
        after = _arc_side(after, value_a, lower, upper)
    # Chattering along the arc, past the interval next to the jump (which may ring until the
    # jump is on a boundary).
    later = values[j + 1 : j + 3] if j + 1 < len(values) else values[j : j + 1]
    nodes = np.concatenate([np.asarray(v, dtype=float) for v in later])
    return Switch(
        time,
        source,
        kind,
        value_a,
        after,
        phase,
        float(edges[j] - edges[k + 1]),
        chattering(nodes, lower, upper, 4),
    )


def _arc_side(value: float, bound: float, lower: float, upper: float) -> float:
    """A kink's value on its arc's side: ``value`` (the arc's polynomial at the kink, within
    the bounds), or, where that is the ``bound`` itself, the nearest number inside the bounds.

    At a kink the arc meets the bound, so the arc's value there is the bound but for
    rounding, and which side of a kink is the arc is read from it
    (:mod:`~judo.interesso.switching.free_boundaries` pins the control to the bound on the
    bound's side and holds the arc's end at the bound). Clipped onto the bound, the kink
    read as at the bound on both sides and was not made a free boundary; it came and went
    between meshes as the arc's value rounded to either side (``heat_bounded_boundary``: at
    30 states the kink was freed on one mesh of ten, 42 iterations; freed on every mesh, 37).

    >>> from judo.interesso.switching.switches import _arc_side
    >>> _arc_side(1.5, 1.5, 0.0, 1.5) < 1.5, _arc_side(1.2, 1.5, 0.0, 1.5)
    (True, 1.2)
    """
    if value != bound:
        return value
    return float(np.nextafter(bound, lower if bound == upper else upper))


def _kink_time(
    fit: np.ndarray,
    support: np.ndarray,
    arc: np.ndarray,
    value_a: float,
    ends: tuple[float, float, float],
    area: float,
    spread: float,
) -> float:
    """Where the interior arc (its interval's nodes ``support``, values ``arc``), continued
    back by the polynomial ``fit``, reaches the bound ``value_a`` (the last crossing, the
    nearest to the arc), if the bound then the continued arc have the control's integral
    ``area`` over ``ends`` (the span's first time, the arc's interval's start, the span's last
    time) to ``KINK`` of ``spread`` (the bounds' range) times the span; else NaN: a jump."""
    first, start, last = ends

    def continued_integral(lo: float, hi: float) -> float:
        antiderivative = np.polyint(fit)
        return float(np.polyval(antiderivative, hi) - np.polyval(antiderivative, lo))

    grid = np.linspace(first, start + 0.5 * (last - start), 401)
    continued = np.polyval(fit, grid) - value_a
    crossing = np.nonzero(np.sign(continued[:-1]) != np.sign(continued[1:]))[0]
    if not crossing.size:
        return math.nan
    i = int(crossing[-1])
    lo, hi = grid[i], grid[i + 1]
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if np.sign(np.polyval(fit, mid) - value_a) == np.sign(continued[i]):
            lo = mid
        else:
            hi = mid
    time = 0.5 * (lo + hi)
    # A kink only if the bound, then the continued arc, has the control's integral (a
    # singular arc's entry may have a continuation that bends onto the bound anyway).
    if time < start:
        kinked = (
            value_a * (time - first)
            + continued_integral(time, start)
            + integral_of(support, arc, start, last)
        )
    else:
        kinked = value_a * (time - first) + integral_of(support, arc, time, last)
    if abs(kinked - area) > KINK * spread * (last - first):
        return math.nan
    return float(time)


def _jump_time(
    supports: Sequence[np.ndarray],
    values: Sequence[np.ndarray],
    value_a: float,
    ends: tuple[float, float, float],
    area: float,
) -> float:
    """The time of a jump from the bound ``value_a`` onto the arc, whose first intervals
    (one or two) are ``supports`` and ``values``: the bound, then the arc, have the control's
    integral ``area`` over ``ends`` (as :func:`_kink_time`'s). The arc is continued back by
    the straight line that fits its nodes best (its polynomial continued would wander, and a
    singular arc's nodes may chatter); the fit takes the next interval too: the first one
    after a jump may ring."""
    first, start, last = ends
    support, arc = supports[0], np.asarray(values[0], dtype=float)
    times = np.concatenate([np.asarray(t, dtype=float) for t in supports])
    nodes = np.concatenate([np.asarray(v, dtype=float) for v in values])
    slope, offset = np.polyfit(times, nodes, 1) if times.size > 1 else (0.0, nodes[0])

    def line_integral(lo: float, hi: float) -> float:
        return float(0.5 * slope * (hi**2 - lo**2) + offset * (hi - lo))

    def mismatch(ts: float) -> float:
        if ts >= start:
            return value_a * (ts - first) + integral_of(support, arc, ts, last) - area
        return (
            value_a * (ts - first)
            + line_integral(ts, start)
            + integral_of(support, arc, start, last)
            - area
        )

    lo, hi = first, last
    f_lo, f_hi = mismatch(lo), mismatch(hi)
    if f_lo * f_hi > 0:
        return lo if abs(f_lo) < abs(f_hi) else hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        f_mid = mismatch(mid)
        if f_mid * f_lo > 0:
            lo, f_lo = mid, f_mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def total_variation(values: np.ndarray) -> float:
    """The total variation of a sequence of node values.

    >>> import numpy as np
    >>> from judo.interesso.switching.switches import total_variation
    >>> total_variation(np.array([0.0, 1.0, 0.0]))
    2.0
    """
    return float(np.abs(np.diff(np.asarray(values, dtype=float))).sum())


def chattering(values: np.ndarray, lower: float, upper: float, changes: int = 3) -> bool:
    """Whether the node values of an interval chatter: the node-to-node differences change
    sign at least ``changes`` times while the values stay between the bounds by more than
    1e-3 of the range and vary by more than 1e-3 of it (a smooth arc changes direction at most
    once or twice in an interval).

    >>> import numpy as np
    >>> from judo.interesso.switching.switches import chattering
    >>> chattering(np.array([0.0, 0.1, -0.1, 0.1, -0.1, 0.0]), -1.0, 1.0)
    True
    >>> chattering(np.linspace(-0.5, 0.5, 6), -1.0, 1.0)
    False
    """
    values = np.asarray(values, dtype=float)
    span = (upper - lower) if math.isfinite(upper - lower) else max(1.0, float(np.ptp(values)))
    steps = np.diff(values)
    steps = steps[np.abs(steps) > 1e-6 * span]
    if steps.size < changes + 1 or total_variation(values) < AT_BOUND * span:
        return False
    return int(np.sum(np.sign(steps[1:]) != np.sign(steps[:-1]))) >= changes
