"""What a solve measured and went through, as the summary reports it: the accuracy
(:class:`Accuracy`), the errors per interval, the meshes solved on and the refinement's steps.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

__all__ = ["Accuracy", "IntervalErrors", "MeshRecord", "RefinementStep"]


@dataclass(frozen=True)
class Accuracy:
    """The accuracy a solver measured for its solution, and whether it met the tolerance.

    ``max_error`` is the largest of the solver's measures; ``errors`` gives each by name (for
    Interesso: ``dynamics``, the integrated residual relative to each state's scale (with a
    state's overshoot of its bounds); ``integral``, the integrals on a finer rule against the
    NLP's quadrature; ``path``, the path constraints between the nodes; ``objective``, the
    objective's change since the previous mesh); ``worst`` says where the largest is.
    ``objective_estimate`` is the objective with its integrals on the finer rule and
    ``objective_change`` its relative change since the previous mesh (None when unknown);
    ``overshoot`` how far each control leaves its bounds between the nodes, relative to its
    scale (the assessment applies it clipped, so it counts through the errors above).
    "Met" means every error is within the tolerance.

    >>> from judo.interface.records import Accuracy
    >>> print(Accuracy(max_error=3e-7, tolerance=1e-6, worst="x on [0, 0.1]"))
    3.0e-07 (tolerance 1e-06: met), largest for x on [0, 0.1]
    >>> print(Accuracy(2e-3, 1e-6, "integral(u ** 2), interval 3", {"dynamics": 1e-9,
    ...                                                            "integral": 2e-3}))
    2.0e-03 (tolerance 1e-06: NOT met: integral 2.0e-03), largest for integral(u ** 2), interval 3
    """

    max_error: float
    tolerance: float | None = None
    worst: str = ""
    errors: dict[str, float] = field(default_factory=dict)
    objective_estimate: float | None = None
    objective_change: float | None = None
    overshoot: dict[str, float] = field(default_factory=dict)  # control -> between the nodes

    @property
    def met(self) -> bool | None:
        """Whether the tolerance holds (None when no tolerance was asked for)."""
        return None if self.tolerance is None else bool(self.max_error <= self.tolerance)

    @property
    def over(self) -> dict[str, float]:
        """The errors above the tolerance, by name (empty when met or with no tolerance).

        >>> from judo.interface.records import Accuracy
        >>> Accuracy(2e-3, 1e-6, errors={"dynamics": 1e-9, "integral": 2e-3}).over
        {'integral': 0.002}
        """
        if self.tolerance is None:
            return {}
        return {name: value for name, value in self.errors.items() if not value <= self.tolerance}

    def describe_errors(self, over: bool = False) -> str:
        """Each error by name (only those over the tolerance with ``over``), as one line.

        >>> from judo.interface.records import Accuracy
        >>> accuracy = Accuracy(2e-3, 1e-6, errors={"dynamics": 1e-9, "integral": 2e-3})
        >>> accuracy.describe_errors(), accuracy.describe_errors(over=True)
        ('dynamics 1.0e-09, integral 2.0e-03', 'integral 2.0e-03')
        """
        errors = self.over if over else self.errors
        return ", ".join(f"{name} {value:.1e}" for name, value in errors.items())

    def __str__(self) -> str:
        text = f"{self.max_error:.1e}"
        if self.tolerance is not None:
            verdict = "met" if self.met else "NOT met"
            if self.over:
                verdict += ": " + self.describe_errors(over=True)
            text += f" (tolerance {self.tolerance:g}: {verdict})"
        return text + (f", largest for {self.worst}" if self.worst else "")


class MeshRecord(NamedTuple):
    """A phase's mesh, in time: its interval boundaries and the degree of each interval.

    >>> import numpy as np
    >>> from judo.interface.records import MeshRecord
    >>> MeshRecord(np.array([0.0, 0.5, 2.0]), (3, 4)).degrees
    (3, 4)
    """

    boundaries: np.ndarray
    degrees: tuple[int, ...]


class IntervalErrors(NamedTuple):
    """A phase's assessed errors, interval by interval, by what was measured.

    ``names`` are the states, then the integrals and path constraints; ``table`` is
    (intervals x names).

    >>> import numpy as np
    >>> from judo.interface.records import IntervalErrors
    >>> errors = IntervalErrors(np.array([0.0, 1.0, 2.0]), ("x",), np.array([[1e-8], [3e-6]]))
    >>> errors.worst()
    ('x', 1, 3e-06)
    """

    edges: np.ndarray
    names: tuple[str, ...]
    table: np.ndarray

    def worst(self) -> tuple[str, int, float]:
        """What has the largest error, in which interval, and the error."""
        interval, column = np.unravel_index(int(np.argmax(self.table)), self.table.shape)
        return self.names[column], int(interval), float(self.table[interval, column])


@dataclass(frozen=True)
class RefinementStep:
    """One solve of a mesh refinement: the mesh, what the solver did, the error it left.

    >>> from judo.interface.records import RefinementStep
    >>> RefinementStep(1, 10, 31, 2.1e-4, 58.8, 17, 0.05, "LOCALLY_SOLVED").intervals
    10
    """

    iteration: int
    intervals: int
    nodes: int
    max_error: float
    objective: float
    solver_iterations: int
    time: float
    status: str
    meshes: dict[str, MeshRecord] = field(default_factory=dict)  # by phase name

    def row(self) -> str:
        """The step as one aligned line of the refinement table."""
        return (
            f"{self.iteration:>4} {self.intervals:>9} {self.nodes:>7} {self.max_error:>10.2e} "
            f"{self.objective:>16.10g} {self.solver_iterations:>6} {self.time:>8.3f}  {self.status}"
        )
