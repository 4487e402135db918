"""A trajectory: a callable, piecewise-polynomial result of a solve, exact to the method's
polynomials inside each interval (see :class:`Trajectory`).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["Trajectory"]


class Trajectory(ABC):
    """A callable trajectory ``t -> value`` of one dynamic variable over its phase.

    Called on a float it returns a float; on an array, an array of the same shape. Outside the
    phase's span ``[t_initial, t_final]`` it returns NaN (a trajectory is not extrapolated).

    >>> from judo import Trajectory
    >>> class Line(Trajectory):
    ...     t_initial, t_final = 0.0, 1.0
    ...     def evaluate(self, t): return 2 * t
    >>> Line()(0.5), Line()(2.0)
    (1.0, nan)
    """

    t_initial: float
    t_final: float

    @abstractmethod
    def evaluate(self, t: np.ndarray) -> np.ndarray:
        """Values at the times ``t`` (a 1-D array inside the span)."""

    @overload
    def __call__(self, t: float) -> float: ...

    @overload
    def __call__(self, t: np.ndarray) -> np.ndarray: ...

    @overload
    def __call__(self, t: ArrayLike) -> float | np.ndarray: ...

    def __call__(self, t: ArrayLike) -> float | np.ndarray:
        """The values at ``t``: a float for a float, an array of ``t``'s shape for an array."""
        times = np.asarray(t, dtype=float)
        flat = times.reshape(-1)
        # A relative slack lets the end points, computed in floating point, be inside.
        low, high = self.t_initial, self.t_final
        slack = 1e-12 * max(1.0, abs(low), abs(high))
        if (
            flat.size
            and np.minimum.reduce(flat) >= low - slack
            and np.maximum.reduce(flat) <= high + slack
        ):
            # Every time inside (none NaN): the common call, without the masks (a tenth of
            # the cost of a trajectory's call on a few points).
            values = np.empty(flat.shape)
            values[:] = self.evaluate(np.minimum(np.maximum(flat, low), high))
        else:
            inside = (flat >= low - slack) & (flat <= high + slack)
            values = np.full(flat.shape, np.nan)
            if inside.any():
                values[inside] = self.evaluate(np.clip(flat[inside], low, high))
        if times.ndim == 0:
            return float(values[0])
        return values.reshape(times.shape)

    def _describe(self) -> str:
        nodes = getattr(self, "nodes", None)
        edges = getattr(self, "edges", None)
        parts = [f"on [{self.t_initial:.6g}, {self.t_final:.6g}]"]
        if edges is not None:
            parts.append(f"{len(edges) - 1} intervals")
        if nodes is not None:
            parts.append(f"{np.size(nodes)} nodes")
        return f"{type(self).__name__} " + ", ".join(parts)

    def __repr__(self) -> str:
        """The trajectory's kind, span and mesh, e.g. ``PiecewisePolynomial on [0, 2], ...``.

        >>> from judo import Trajectory
        >>> class Line(Trajectory):
        ...     t_initial, t_final = 0.0, 1.0
        ...     def evaluate(self, t): return 2 * t
        >>> Line()
        <Line on [0, 1]>
        """
        return f"<{self._describe()}>"

    def _repr_html_(self) -> str:
        """In a notebook: the description, the range of values, and a sparkline.

        >>> from judo import Trajectory
        >>> class Line(Trajectory):
        ...     t_initial, t_final = 0.0, 1.0
        ...     def evaluate(self, t): return 2 * t
        >>> "<svg" in Line()._repr_html_() and "values in [0, 2]" in Line()._repr_html_()
        True
        """
        from html import escape

        from judo.interface._html import sparkline

        times = np.linspace(self.t_initial, self.t_final, 200)
        values = np.asarray(self(times), dtype=float)
        finite = values[np.isfinite(values)]
        extent = f", values in [{finite.min():.6g}, {finite.max():.6g}]" if finite.size else ""
        return f"<div>{escape(self._describe() + extent)}</div>" + sparkline(times, values)

    def plot(
        self,
        ax: Any = None,
        samples: int = 200,
        transform: Callable[[np.ndarray], np.ndarray] | None = None,
        **style: Any,
    ) -> Any:
        """Draw the trajectory on matplotlib axes (new ones if None); return the line.

        ``transform`` maps the values first (e.g. ``np.rad2deg``); ``style`` goes to
        ``ax.plot``.

        >>> from judo import Trajectory
        >>> class Line(Trajectory):
        ...     t_initial, t_final = 0.0, 1.0
        ...     def evaluate(self, t): return 2 * t
        >>> line = Line().plot(samples=11, color="black")
        >>> line.get_xdata().size, float(line.get_ydata()[-1])
        (11, 2.0)
        """
        if ax is None:
            import matplotlib.pyplot as plt

            ax = plt.figure().add_subplot()
        times = np.linspace(self.t_initial, self.t_final, samples)
        values = np.asarray(self(times))
        if transform is not None:
            values = np.asarray(transform(values))
        (line,) = ax.plot(times, values, **style)
        return line
