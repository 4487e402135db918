"""Mesh refinement strategies: where the error is too large, raise the degree or split.

>>> import numpy as np
>>> from judo.interesso.refinement import PHRefinement
>>> from judo.interesso.mesh import Mesh
>>> mesh = Mesh.uniform(2, 3)
>>> PHRefinement().refine(mesh, np.array([1e-9, 1e-4]), tolerance=1e-6).degrees
(3, 8)
"""

from __future__ import annotations

import dataclasses
import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from judo.interesso.mesh import Mesh
from judo.interface.errors import InvalidOption

__all__ = ["MANY_STATES", "Refinement", "PHRefinement", "capped_misses", "near_cap_raises"]

# The number of states from which a phase counts as many-state: its KKT system's dense blocks
# grow like states x degree (see PHRefinement). The one constant for every rule that reads it:
# PHRefinement's degree cap (``many_states``), IPOPT's options on many-state NLPs
# (:func:`judo.interesso.solvers.ipopt.states_options`), the near solves' MUMPS matching
# (``refinement.context.Loop``), and the switch detection's kinks
# (``switching.free_boundaries.freed``, ``switching.junctions``).
MANY_STATES = 8


class Refinement(ABC):
    """A strategy that turns a mesh and its interval errors into a finer mesh.

    >>> from judo.interesso.refinement import PHRefinement, Refinement
    >>> isinstance(PHRefinement(), Refinement)
    True
    """

    @abstractmethod
    def refine(
        self,
        mesh: Mesh,
        errors: np.ndarray,
        tolerance: float,
        previous: Mesh | None = None,
        previous_errors: np.ndarray | None = None,
    ) -> Mesh:
        """The next mesh, given the assessed error of each interval (and the mesh before, with
        its errors)."""

    def for_states(self, states: int) -> Refinement:
        """The strategy for a phase of ``states`` states (itself, unless it chooses degrees
        by the number of states).

        >>> from judo.interesso.refinement import PHRefinement
        >>> PHRefinement().for_states(30).max_degree
        5
        """
        return self


@dataclass(frozen=True)
class PHRefinement(Refinement):
    """The ph method of Patterson, Hager and Rao (2015).

    An interval of degree N whose error e exceeds the tolerance gets its degree raised by
    ``P = ceil(log(e / tolerance) / log(N))`` (the error of a smooth solution falls like
    N^-N). If N + P would exceed ``max_degree``, the interval is split instead into
    ``max(ceil((N + P) / min_degree), 2)`` equal intervals of degree ``min_degree``.

    The prediction assumes a smooth solution. An interval whose degree was raised in the
    previous refinement (``previous``) and that still misses the tolerance is tested with the
    rate its error fell at per degree (``previous_errors``):

    - at least half the predicted rate (``log N`` per degree), and the degree that rate asks
      for over ``max_degree``: the solution is smooth there, the degree capped. The interval
      is halved, at the lowest degree at which that rate, and a half interval's error falling
      like ``2^-degree``, meet the tolerance;
    - at least half the predicted rate, and the degree that rate asks for within
      ``max_degree``: the solution is smooth there, the prediction short by a factor. The
      degree is raised again, by what the measured rate asks (as Liu, Hager and Rao's
      p-refinement goes on where the error falls at a smooth rate). Halved at the earlier
      degree instead, alp_rider's interval beside its state constraint's junction (9.5e-6 at
      degree 3, 1.7e-6 at 6) measured 1.3e-5 in its halves at degree 3, and the tolerance was
      not met in 10 refinements (1.03e-6);
    - otherwise the interval is taken as not smooth (a switch, a kink, a constraint junction,
      or an error at a floor that a higher degree does not lower) and is halved at its
      earlier degree, as in the smoothness test of Liu, Hager and Rao (2015).

    An interval inside the phase whose error is ``ISOLATED`` (100) times each neighbour's is
    taken as not smooth at once, before any raise: a local singularity (a state constraint's
    junction, a kink of the control inside it), the error of the smooth stretches around it
    far lower. It is split at its degree into two to four equal pieces, one more for each
    factor of two its error is over the tolerance. On Bryson-Denham (its state constraint's
    junctions at 1/3 and 2/3 inside intervals of the first mesh) the raise had cost two
    meshes: 4 to 7 lowered the error 1.96e-5 to 1.27e-6, 4 to 6 on the other junction 4.79e-6
    to 4.07e-6.

    With many states, high degrees make dense blocks in the KKT system: an interval's nodes
    are all coupled through the differentiation matrix, and its states through the dynamics
    at each node, so that the linear solver's front grows like states x degree and its work
    per node like its square. Measured on ``heat_bounded_boundary`` (MUMPS, 416 nodes, the
    time of an IPOPT iteration): with 30 states degree 6 costs 2.4 times degree 4 and degree
    10 5.6 times; with 10 states degree 5 costs 1.7 times degree 4, degree 6 2.8 times and
    degree 10 11 times. A phase of at least ``many_states`` states is therefore refined with
    degrees up to ``many_states_degree`` only (:meth:`for_states`), more intervals instead.

    Args:
        min_degree: the degree of intervals made by splitting.
        max_degree: the largest degree an interval may have.
        many_states: the number of states from which a phase counts as many-state.
        many_states_degree: the largest degree on a many-state phase.

    >>> import numpy as np
    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.refinement import PHRefinement
    >>> PHRefinement(min_degree=3, max_degree=6).refine(Mesh.uniform(1, 5), np.array([1e-2]),
    ...                                                 tolerance=1e-8).intervals
    5
    """

    min_degree: int = 3
    max_degree: int = 10
    many_states: int = MANY_STATES
    many_states_degree: int = 5

    def __post_init__(self) -> None:
        numbers = (self.min_degree, self.max_degree, self.many_states, self.many_states_degree)
        if not all(isinstance(number, int) for number in numbers):
            raise InvalidOption(
                "PHRefinement: min_degree, max_degree, many_states and many_states_degree "
                "must be integers"
            )
        if not 1 <= self.min_degree <= self.max_degree:
            raise InvalidOption(
                f"PHRefinement: need 1 <= min_degree <= max_degree, got {self.min_degree} "
                f"and {self.max_degree}"
            )
        if not self.min_degree <= self.many_states_degree:
            raise InvalidOption(
                f"PHRefinement: need min_degree <= many_states_degree, got {self.min_degree} "
                f"and {self.many_states_degree}"
            )

    def for_states(self, states: int) -> PHRefinement:
        """This strategy with ``max_degree`` at most ``many_states_degree`` when ``states``
        is at least ``many_states``.

        >>> from judo.interesso.refinement import PHRefinement
        >>> PHRefinement().for_states(6).max_degree, PHRefinement().for_states(30).max_degree
        (10, 5)
        """
        if states < self.many_states or self.max_degree <= self.many_states_degree:
            return self
        return dataclasses.replace(self, max_degree=self.many_states_degree)

    def refine(
        self,
        mesh: Mesh,
        errors: np.ndarray,
        tolerance: float,
        previous: Mesh | None = None,
        previous_errors: np.ndarray | None = None,
    ) -> Mesh:
        earlier = _by_interval(previous, previous_errors)
        boundaries, degrees = [0.0], []
        for k, degree in enumerate(mesh.degrees):
            start, end = mesh.boundaries[k], mesh.boundaries[k + 1]
            error = float(errors[k])
            if not error > tolerance:
                boundaries.append(end)
                degrees.append(degree)
                continue
            before, error_before = earlier.get((start, end), (None, math.nan))
            if before is None and _isolated(errors, k):
                # A local singularity: split at once (a higher degree would not deliver).
                pieces = _isolated_pieces(error, tolerance)
                boundaries.extend(np.linspace(start, end, pieces + 1)[1:])
                degrees.extend([degree] * pieces)
                continue
            if before is not None and before < degree:
                # Raising the degree did not deliver the predicted accuracy.
                rate = _capped_rate(before, error_before, degree, error, tolerance, self.max_degree)
                again = _smooth_raise(before, error_before, degree, error, tolerance)
                if rate is None and again is not None:
                    # Smooth there, and the degree its rate asks for within the cap.
                    boundaries.append(end)
                    degrees.append(degree + again)
                    continue
                if rate is not None:
                    halves = self._halving_degree(error, degree, rate, tolerance)
                else:
                    halves = max(before, self.min_degree)
                boundaries.extend([(start + end) / 2, end])
                degrees.extend([halves] * 2)
                continue
            raise_by = _raise_by(error, tolerance, math.log(max(degree, 2)))
            if degree + raise_by <= self.max_degree:
                boundaries.append(end)
                degrees.append(degree + raise_by)
                continue
            pieces = max(math.ceil((degree + raise_by) / self.min_degree), 2)
            boundaries.extend(np.linspace(start, end, pieces + 1)[1:])
            degrees.extend([self.min_degree] * pieces)
        boundaries[-1] = 1.0
        return Mesh(tuple(boundaries), tuple(degrees))

    def _halving_degree(self, error: float, degree: int, rate: float, tolerance: float) -> int:
        """The lowest degree at which each half of an interval of ``degree`` and ``error``
        meets ``tolerance``: the error changing by ``exp(-rate)`` per degree, and halving the
        interval dividing it by ``2^degree``."""
        for halves in range(self.min_degree, self.max_degree):
            if error * math.exp(rate * (degree - halves)) * 2.0**-halves <= tolerance:
                return halves
        return self.max_degree


# An interval whose error is this many times each neighbour's holds a local singularity
# (a state constraint's junction, a kink of the control) more likely than a smooth stretch.
ISOLATED = 100.0
# An error beside a masked switch interval from which the interval holds the jump itself (see
# _isolated). Chosen between the cases measured in the sweep: split at once,
# min_fuel_double_integrator on Lobatto(4) x 50 (4.1e-2 beside its switches) ended
# OTHER_LIMIT; never split beside a switch, moon_lander on Lobatto(3) and (4) x 20 (1.6e-4 and
# 3.2e-3) and rayleigh_mixed on Radau(3) x 20 (4e-6 to 1e-5) did. So all four pass. The random
# families (1000, seed 0): 1000 met with it, as without.
SWITCH_SIZED = 1e-2


def _isolated(errors: np.ndarray, k: int) -> bool:
    """Whether interval ``k``, inside the phase, has a finite error ``ISOLATED`` times each
    neighbour's. The switch refinement masks the error of an interval holding a switch as 0:
    beside it, an interval whose error is ``SWITCH_SIZED`` or more holds the jump itself (the
    switch found in the wrong neighbour) and is not isolated; a smaller one is (a junction's
    or a kink's error beside the switch).

    >>> import numpy as np
    >>> from judo.interesso.refinement.ph import _isolated
    >>> errors = np.array([1e-9, 2e-5, 1e-7, 1e-6])
    >>> [_isolated(errors, k) for k in range(4)]
    [False, True, False, False]
    >>> _isolated(np.array([0.0, 3.2e-3, 8e-9]), 1), _isolated(np.array([0.0, 4.1e-2, 3e-11]), 1)
    (True, False)
    """
    if not 0 < k < len(errors) - 1 or not math.isfinite(float(errors[k])):
        return False
    neighbours = [float(errors[j]) for j in (k - 1, k + 1)]
    if min(neighbours) == 0.0 and float(errors[k]) >= SWITCH_SIZED:
        return False
    return all(float(errors[k]) >= ISOLATED * e for e in neighbours)


def _isolated_pieces(error: float, tolerance: float) -> int:
    """Into how many equal pieces an isolated interval (its error finite) is split: one more
    for each factor of two its error is over the tolerance (an interval holding a junction
    lost only a factor 3 to 19 of its error when halved, on Bryson-Denham at degree 4), from
    two to four.

    >>> from judo.interesso.refinement.ph import _isolated_pieces
    >>> [_isolated_pieces(error, 1e-6) for error in (1.96e-5, 4.79e-6, 1.5e-6)]
    [4, 3, 2]
    """
    return min(max(math.ceil(math.log2(error / tolerance)), 2), 4)


# A raise to the degree cap that fell at a smooth rate and still misses the tolerance by at
# most this factor is taken as at the NLP solver's floor (capped_misses).
NARROW_MISS = 10.0


def capped_misses(
    refinement: Refinement,
    mesh: Mesh,
    errors: np.ndarray,
    previous: Mesh | None,
    previous_errors: np.ndarray | None,
    tolerance: float,
) -> tuple[int, int]:
    """How many of a phase's intervals over ``tolerance`` were raised in degree by the last
    refinement, fell at a smooth rate (:meth:`PHRefinement.refine`'s test) and would need a
    degree over ``max_degree`` at that rate, yet miss the tolerance by at most
    ``NARROW_MISS``; and how many are over it. (0, over) for a strategy other than ph.

    Such an interval is where the smooth prediction held but for the last factor: on the
    space shuttle's end (the bank angle barely moves the objective there, so IPOPT's stopping
    test leaves it inexact), the interval raised from degree 3 to 10 measured 2.03e-6 at
    IPOPT's tol 1e-8; the same mesh solved cold 4.1e-6 at 1e-8, 2.2e-8 at 1e-10 and 2.9e-10
    at 1e-12. Halved, it met the tolerance at 9.5e-7 by chance: the same halves solved cold
    1.88e-6 (benchmarks/README.md, branch mesh6).

    >>> import numpy as np
    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.refinement import PHRefinement
    >>> from judo.interesso.refinement.ph import capped_misses
    >>> before, mesh = Mesh.uniform(2, 3), Mesh.uniform(2, 10)
    >>> capped_misses(PHRefinement(), mesh, np.array([1e-8, 2e-6]), before,
    ...               np.array([1e-3, 1.7e-3]), 1e-6)
    (1, 1)
    >>> capped_misses(PHRefinement(), mesh, np.array([1e-8, 2e-5]), before,
    ...               np.array([1e-3, 1.7e-3]), 1e-6)
    (0, 1)
    """
    errors = np.asarray(errors, dtype=float)
    over = int(np.count_nonzero(errors > tolerance))
    if not isinstance(refinement, PHRefinement):
        return 0, over
    earlier = _by_interval(previous, previous_errors)
    narrow = 0
    for k, degree in enumerate(mesh.degrees):
        error = float(errors[k])
        if not tolerance < error <= NARROW_MISS * tolerance:
            continue
        before, error_before = earlier.get((mesh.boundaries[k], mesh.boundaries[k + 1]), (None, 0))
        if before is None or before >= degree:
            continue
        capped = _capped_rate(before, error_before, degree, error, tolerance, refinement.max_degree)
        narrow += capped is not None
    return narrow, over


# A raise to the degree cap whose predicted error is within this factor under the tolerance
# is likely decided by the NLP solver's floor (near_cap_raises).
NEAR_CAP = 10.0


def near_cap_raises(
    refinement: Refinement,
    mesh: Mesh,
    errors: np.ndarray,
    refined: Mesh,
    previous: Mesh | None,
    previous_errors: np.ndarray | None,
    tolerance: float,
) -> int:
    """How many of a phase's intervals over ``tolerance`` the next mesh ``refined`` raises to
    ``max_degree`` with a predicted error over ``tolerance / NEAR_CAP``, where it raises every
    interval over the tolerance (splits or cuts none); else 0, and 0 for a strategy other than
    ph. The prediction is the rule's own: the error falling by ``1 / N`` per degree from
    degree N, or at the rate it fell at in the last raise (``previous``, ``previous_errors``)
    where it was raised then.

    Such a mesh is likely the last but for the NLP solver's part of the error, which at the
    cap is as large as the mesh's: on the space shuttle the end piece raised from degree 3
    (1.7e-3) to 10 was predicted at 7.8e-7 and measured 2.03e-6 at IPOPT's tol 1e-8 (2.2e-8
    at 1e-10 on the same mesh), and the miss cost a mesh.

    >>> import numpy as np
    >>> from judo.interesso.mesh import Mesh
    >>> from judo.interesso.refinement import PHRefinement
    >>> from judo.interesso.refinement.ph import near_cap_raises
    >>> mesh, errors = Mesh.uniform(2, 3), np.array([1e-8, 1.7e-3])
    >>> near_cap_raises(PHRefinement(), mesh, errors, Mesh((0.0, 0.5, 1.0), (3, 10)), None, None,
    ...                 1e-6)
    1
    >>> near_cap_raises(PHRefinement(), mesh, errors, Mesh.uniform(2, 3).split_at((0.75,)),
    ...                 None, None, 1e-6)
    0
    """
    if not isinstance(refinement, PHRefinement):
        return 0
    errors = np.asarray(errors, dtype=float)
    planned = _by_interval(refined, None)
    earlier = _by_interval(previous, previous_errors)
    near = 0
    for k, degree in enumerate(mesh.degrees):
        error = float(errors[k])
        if not error > tolerance:
            continue
        edges = (mesh.boundaries[k], mesh.boundaries[k + 1])
        if edges not in planned or not math.isfinite(error):
            return 0  # split or cut: the next mesh is not likely the last
        raised = planned[edges][0]
        if raised < refinement.max_degree:
            continue
        before, error_before = earlier.get(edges, (None, math.nan))
        rate = math.log(max(degree, 2))
        if before is not None and before < degree:
            rate = _fall_rate(error_before, error, degree - before)
        near += error * math.exp(-rate * (raised - degree)) > tolerance / NEAR_CAP
    return near


def _capped_rate(
    before: int, error_before: float, degree: int, error: float, tolerance: float, cap: int
) -> float | None:
    """The rate per degree at which an interval raised from degree ``before`` (error
    ``error_before``) to ``degree`` (``error``) fell, where it fell at a smooth rate (at least
    half of log(before)) and would need a degree over ``cap`` at that rate to meet
    ``tolerance``; else None."""
    again = _smooth_raise(before, error_before, degree, error, tolerance)
    if again is None or degree + again <= cap:
        return None
    return _fall_rate(error_before, error, degree - before)


def _smooth_raise(
    before: int, error_before: float, degree: int, error: float, tolerance: float
) -> int | None:
    """How many more degrees an interval raised from degree ``before`` (error
    ``error_before``) to ``degree`` (``error``) needs at the rate it fell at, where that rate
    is smooth (at least half of log(before)); else None.

    >>> from judo.interesso.refinement.ph import _smooth_raise
    >>> _smooth_raise(3, 9.5e-6, 6, 1.7e-6, 1e-6), _smooth_raise(4, 1e-3, 10, 1e-4, 1e-6)
    (1, None)
    """
    rate = _fall_rate(error_before, error, degree - before)
    if not rate >= math.log(max(before, 2)) / 2:  # (false for nan)
        return None
    return _raise_by(error, tolerance, rate)


def _raise_by(error: float, tolerance: float, rate: float) -> int:
    """How many degrees bring ``error`` to ``tolerance`` when it falls by ``exp(-rate)`` per
    degree: at least one, and one for a non-finite error."""
    if not math.isfinite(error):
        return 1
    return max(math.ceil(math.log(error / tolerance) / rate), 1)


def _fall_rate(before: float, after: float, degrees: int) -> float:
    """The rate an interval's error fell at per degree, ``log(before / after) / degrees``;
    nan unless both errors are finite and positive.

    >>> from judo.interesso.refinement.ph import _fall_rate
    >>> round(_fall_rate(1e-3, 1e-5, 2), 4), _fall_rate(1e-3, float("inf"), 2)
    (2.3026, nan)
    """
    if not (0 < before < math.inf and 0 < after < math.inf):
        return math.nan
    return math.log(before / after) / degrees


def _by_interval(
    mesh: Mesh | None, errors: np.ndarray | None
) -> dict[tuple[float, float], tuple[int, float]]:
    """The degree and error (nan where unknown) of each interval of a mesh, keyed by its
    (start, end)."""
    if mesh is None:
        return {}
    edges = mesh.boundaries
    known = np.full(mesh.intervals, np.nan) if errors is None else np.asarray(errors, float)
    return {(edges[k], edges[k + 1]): (d, float(known[k])) for k, d in enumerate(mesh.degrees)}
