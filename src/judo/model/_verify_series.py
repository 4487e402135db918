"""Solved trajectories as Chebyshev series on each mesh interval, for the re-simulation.

>>> from judo.model._verify_series import _Series
>>> import numpy as np
>>> from judo.interface.testing import FunctionTrajectory
>>> line = _Series([FunctionTrajectory(lambda t: 2 * t, 0.0, 1.0)], np.array([0.0, 1.0]))
>>> line.values_at(np.array([0.5])).round(12).tolist()
[[[1.0]]]
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from judo.interface.trajectory import Trajectory

__all__ = ["_Series"]


class _Series:
    """Trajectories on each mesh interval as Chebyshev series, sampled once.

    A solved trajectory is a polynomial on each interval (of degree at most 10 in Interesso),
    so its values at 21 Chebyshev points of the interval determine it: the Chebyshev series
    through them reproduces it to rounding, and so does the series' derivative. Inside the
    integration, where calling a trajectory costs more than the right-hand side, the series are
    summed instead, all at once as a matrix product with the Chebyshev polynomials' values. A
    series is *exact* on an interval when it reproduces the trajectory at the points halfway
    between the nodes and its last coefficients are at rounding level; elsewhere a control's
    trajectory is called, and a state's reference is zero.

    >>> import numpy as np
    >>> from judo.model._verify_series import _Series
    >>> from judo.interface.testing.mock import FunctionTrajectory
    >>> cube = _Series([FunctionTrajectory(lambda t: t**3, 0.0, 2.0)], np.array([0, 1, 2.]))
    >>> cube.values_at(np.array([0.5])).round(12).tolist(), bool(cube.exact.all())
    ([[[0.125], [3.375]]], True)
    """

    def __init__(
        self, trajectories: Sequence[Trajectory], edges: np.ndarray, degree: int = 20
    ) -> None:
        from numpy.polynomial import chebyshev

        self.trajectories = list(trajectories)
        self.degree = degree
        self.starts, self.steps = edges[:-1], np.diff(edges)
        # The last time inside an interval: at its end boundary, a trajectory may already give
        # the next interval's value, where the controls jump.
        self.ends = np.nextafter(edges[1:], -np.inf)
        count, intervals = len(self.trajectories), self.starts.size
        x = -np.cos(np.pi * np.arange(degree + 1) / degree)  # in [-1, 1], increasing
        halfway = (x[:-1] + x[1:]) / 2
        self.coefficients = np.zeros((count, intervals, degree + 1))
        self.exact = np.zeros((count, intervals), dtype=bool)
        self.scales = np.ones((count, intervals))
        for c, trajectory in enumerate(self.trajectories):
            if intervals == 0:
                break
            values = np.asarray(trajectory(self._times(x)), dtype=float).reshape(intervals, -1)
            finite = np.isfinite(values).all(axis=1)
            values = np.where(finite[:, None], values, 0.0)
            coefficients = chebyshev.chebfit(x, values.T, degree).T  # intervals x coefficients
            scale = 1.0 + np.max(np.abs(values), axis=1)
            direct = np.asarray(trajectory(self._times(halfway)), dtype=float).reshape(
                intervals, -1
            )
            series = chebyshev.chebval(halfway, coefficients.T)  # intervals x points
            reproduces = np.max(np.abs(series - direct), axis=1) <= 1e-13 * scale
            settled = np.max(np.abs(coefficients[:, -5:]), axis=1) <= 1e-15 * scale
            self.exact[c] = finite & reproduces & settled
            self.coefficients[c] = coefficients
            self.scales[c] = scale
        self.derivatives = _derivatives(self.coefficients)

    def _times(self, x: np.ndarray) -> np.ndarray:
        """The times of the normalised points ``x`` (in [-1, 1]) of every interval."""
        at = self.starts[:, None] + self.steps[:, None] * (x + 1) / 2
        return np.minimum(at, self.ends[:, None])

    def keep_exact(self) -> None:
        """Make the series zero where it is not exact (a state's reference: integrate x)."""
        self.coefficients[~self.exact] = 0.0
        self.derivatives[~self.exact] = 0.0

    def used_degree(self) -> int:
        """The highest degree of a coefficient above rounding (1e-15 of the scale) in any
        exact series: a solved polynomial of degree 4 needs 5 terms, not 21."""
        above = np.abs(self.coefficients) > 1e-15 * self.scales[:, :, None]
        above &= self.exact[:, :, None]
        degrees = np.nonzero(above.any(axis=(0, 1)))[0]
        return int(degrees[-1]) if degrees.size else 0

    def truncate(self, degree: int) -> None:
        """Keep the terms up to ``degree``, and differentiate again: the derivative stays the
        exact derivative of the series (what the deviation's equation needs), and the series
        moves by rounding where :meth:`used_degree` chose the degree."""
        self.degree = degree
        self.coefficients = self.coefficients[:, :, : degree + 1].copy()
        self.derivatives = _derivatives(self.coefficients)

    def values_at(self, tau: np.ndarray) -> np.ndarray:
        """The series at normalised times ``tau`` of every interval: (series, intervals, tau)."""
        from numpy.polynomial import chebyshev

        return self.coefficients @ chebyshev.chebvander(2 * tau - 1, self.degree).T

    def inexact_values(
        self, times: np.ndarray, intervals: Sequence[int] | None = None
    ) -> np.ndarray:
        """The trajectories at one time per interval (``times``, for ``intervals``, default
        all), where their series are not exact; zero where they are (series x intervals)."""
        chosen = np.arange(self.starts.size) if intervals is None else np.asarray(intervals)
        out = np.zeros((len(self.trajectories), chosen.size))
        for c, trajectory in enumerate(self.trajectories):
            inexact = ~self.exact[c, chosen]
            if inexact.any():
                out[c, inexact] = trajectory(np.asarray(times)[inexact])
        return out


def _derivatives(coefficients: np.ndarray) -> np.ndarray:
    """The series' derivatives in the normalised time ``tau = (x + 1) / 2`` of each interval,
    with as many coefficients (the last zero)."""
    from numpy.polynomial import chebyshev

    derivatives = np.zeros_like(coefficients)
    if coefficients.shape[1] and coefficients.shape[2] > 1:
        derivatives[:, :, :-1] = 2 * chebyshev.chebder(coefficients, axis=2)
    return derivatives
