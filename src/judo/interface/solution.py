"""What an optimizer returns: statuses, trajectories, static values and a solve summary.

>>> from judo.interface.solution import Solution, SolveSummary
>>> from judo.interface.status import ResultStatus, TerminationStatus
>>> solution = Solution(TerminationStatus.LOCALLY_SOLVED, ResultStatus.FEASIBLE_POINT, 2.5,
...                     summary=SolveSummary(solver="mock", iterations=7))
>>> print(solution.summary)  # doctest: +NORMALIZE_WHITESPACE
judo solve summary
  solver      mock
  status      LOCALLY_SOLVED
  result      FEASIBLE_POINT
  objective   2.5
  iterations  7
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from judo.interface.records import Accuracy, IntervalErrors, RefinementStep
from judo.interface.status import ResultStatus, TerminationStatus
from judo.interface.switches import (
    Switch,
)
from judo.interface.trajectory import Trajectory

__all__ = ["Solution", "SolveSummary"]


_REFINEMENT_HEADER = (
    f"{'iter':>4} {'intervals':>9} {'nodes':>7} {'error':>10} {'objective':>16} {'NLP it':>6} "
    f"{'time s':>8}  status"
)


@dataclass
class SolveSummary:
    """What a solve did, beside its results: printed as an aligned table.

    The status, the objective and the accuracy are the :class:`Solution`'s own, read from the
    solution this summary belongs to (one copy of each, as JuMP's ``solution_summary``); the
    summary holds the rest: the solver, the phase times, the mesh and the NLP's size, the
    timings, the refinement, notes and the worst violations.

    >>> from judo.interface.solution import SolveSummary
    >>> SolveSummary(solver="ipopt", iterations=12).status.name  # of no solution yet
    'OPTIMIZE_NOT_CALLED'
    """

    solver: str = ""
    phase_times: dict[str, tuple[float, float]] = field(default_factory=dict)
    mesh: dict[str, str] = field(default_factory=dict)
    variables: int = 0
    constraints: int = 0
    iterations: int = 0
    build_time: float = 0.0
    solve_time: float = 0.0
    solver_message: str = ""
    refinement: list[RefinementStep] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    violations: list = field(default_factory=list)  # the worst violated constraints, named
    interval_errors: dict[str, IntervalErrors] = field(default_factory=dict)  # by phase name
    # What each phase's variables are, by phase name: "states x, v; controls u".
    roles: dict[str, str] = field(default_factory=dict)
    # Whether the problem had no objective (a feasibility problem, as JuMP solves one).
    feasibility: bool = False
    solution: Solution | None = field(default=None, repr=False, compare=False)

    def detached(self) -> SolveSummary:
        """A copy that keeps, of its solution, only what it reads (the statuses, objective and
        accuracy): small to send between processes, with no user callables in it.

        >>> from judo import TerminationStatus
        >>> from judo.interface.solution import Solution
        >>> solution = Solution(TerminationStatus.LOCALLY_SOLVED, objective_value=2.0,
        ...                     trajectories={0: lambda t: t})
        >>> copy = solution.summary.detached()
        >>> copy.status.name, copy.objective, copy.solution.trajectories
        ('LOCALLY_SOLVED', 2.0, {})
        """
        copy = dataclasses.replace(self, notes=list(self.notes), solution=None)
        if self.solution is not None:
            Solution(
                self.solution.termination_status,
                self.solution.primal_status,
                self.solution.objective_value,
                accuracy=self.solution.accuracy,
                summary=copy,
            )
        return copy

    @property
    def status(self) -> TerminationStatus:
        """The solution's termination status (``OPTIMIZE_NOT_CALLED`` before a solve)."""
        if self.solution is None:
            return TerminationStatus.OPTIMIZE_NOT_CALLED
        return self.solution.termination_status

    @property
    def primal_status(self) -> ResultStatus:
        """The solution's primal status."""
        return ResultStatus.NO_SOLUTION if self.solution is None else self.solution.primal_status

    @property
    def objective(self) -> float:
        """The solution's objective value (NaN without one)."""
        return math.nan if self.solution is None else self.solution.objective_value

    @property
    def accuracy(self) -> Accuracy | None:
        """The solution's assessed accuracy (None if the solver assessed none)."""
        return None if self.solution is None else self.solution.accuracy

    def rows(self) -> list[tuple[str, str]]:
        """The summary as (label, value) rows, in printing order."""
        rows = [("solver", self.solver), ("status", str(self.status))]
        if self.status is not TerminationStatus.OPTIMIZE_NOT_CALLED and self.solver_message:
            rows.append(("solver says", self.solver_message))
        if self.primal_status is not ResultStatus.NO_SOLUTION:
            rows.append(("result", str(self.primal_status)))
        if self.feasibility:
            rows.append(
                ("objective", "none: a feasibility problem (any point that meets the constraints)")
            )
        elif not math.isnan(self.objective):
            rows.append(("objective", self._objective_text()))
        for name, (t0, tf) in self.phase_times.items():
            rows.append((f"phase {name}", f"[{t0:.10g}, {tf:.10g}]"))
        for name, roles in self.roles.items():
            rows.append((f"variables {name}", roles))
        for name, mesh in self.mesh.items():
            rows.append((f"mesh {name}", mesh))
        if self.variables:
            rows.append(("NLP size", f"{self.variables} variables, {self.constraints} constraints"))
        if self.accuracy is not None:
            rows.append(("accuracy", str(self.accuracy)))
            if len(self.accuracy.errors) > 1:
                rows.append(("errors", self.accuracy.describe_errors()))
            tolerance = self.accuracy.tolerance or 0.0
            beyond = {k: v for k, v in self.accuracy.overshoot.items() if v > tolerance}
            if beyond:
                rows.append(
                    (
                        "overshoot",
                        ", ".join(
                            f"{name} {value:.1e} between the nodes"
                            for name, value in beyond.items()
                        ),
                    )
                )
        if self.iterations:
            rows.append(("iterations", str(self.iterations)))
        if self.build_time or self.solve_time:
            rows.append(("time", f"build {self.build_time:.3f} s, solve {self.solve_time:.3f} s"))
        rows.extend(("violated", str(violation)) for violation in self.violations)
        rows.extend(("note", note) for note in self.notes)
        return rows

    def _objective_text(self) -> str:
        """The objective, and beside it the assessment's estimate of its own error."""
        text = f"{self.objective:.10g}"
        accuracy = self.accuracy
        if accuracy is None:
            return text
        notes = []
        if accuracy.objective_estimate is not None:
            notes.append(f"{accuracy.objective_estimate:.10g} on the finer rule")
        if accuracy.objective_change is not None:
            notes.append(f"changed {accuracy.objective_change:.1e} since the previous mesh")
        return text + (f" ({'; '.join(notes)})" if notes else "")

    def _repr_html_(self) -> str:
        """The summary as an HTML table, which notebooks show.

        >>> from judo.interface.solution import SolveSummary
        >>> html = SolveSummary(solver="mock", iterations=3)._repr_html_()
        >>> html.startswith("<table") and "<td>iterations</td><td>3</td>" in html
        True
        """
        from html import escape

        cells = "".join(
            f"<tr><td>{escape(label)}</td><td>{escape(value)}</td></tr>"
            for label, value in self.rows()
        )
        table = f"<table><caption>judo solve summary</caption>{cells}</table>"
        if self.refinement:
            header = "".join(
                f"<th>{h}</th>"
                for h in (
                    "iteration",
                    "intervals",
                    "nodes",
                    "error",
                    "objective",
                    "NLP iterations",
                    "time s",
                    "status",
                )
            )
            body = "".join(
                "<tr>"
                + "".join(
                    f"<td>{escape(str(v))}</td>"
                    for v in (
                        step.iteration,
                        step.intervals,
                        step.nodes,
                        f"{step.max_error:.2e}",
                        f"{step.objective:.10g}",
                        step.solver_iterations,
                        f"{step.time:.3f}",
                        step.status,
                    )
                )
                + "</tr>"
                for step in self.refinement
            )
            table += f"<table><caption>mesh refinement</caption><tr>{header}</tr>{body}</table>"
        return table

    def __str__(self) -> str:
        rows = self.rows()
        width = max(len(label) for label, _ in rows)
        lines = ["judo solve summary"]
        lines += [f"  {label:<{width}}  {value}" for label, value in rows]
        if self.refinement:
            lines += ["  mesh refinement:", "  " + _REFINEMENT_HEADER]
            lines += ["  " + step.row() for step in self.refinement]
        return "\n".join(lines)


@dataclass
class Solution:
    """The result of a solve: statuses, the objective, phase times, and the primal point.

    ``trajectories`` maps a dynamic variable's index to its :class:`Trajectory`;
    ``static_values`` maps a static variable's index to its value; ``phase_initial`` and
    ``phase_final`` are indexed by phase.

    >>> from judo import TerminationStatus
    >>> from judo.interface.solution import Solution
    >>> Solution(TerminationStatus.INFEASIBLE).primal_status
    <ResultStatus.NO_SOLUTION: 'There is no point to read.'>
    """

    termination_status: TerminationStatus
    primal_status: ResultStatus = ResultStatus.NO_SOLUTION
    objective_value: float = math.nan
    phase_initial: list[float] = field(default_factory=list)
    phase_final: list[float] = field(default_factory=list)
    trajectories: dict[int, Trajectory] = field(default_factory=dict)
    static_values: dict[int, float] = field(default_factory=dict)
    summary: SolveSummary = field(default_factory=SolveSummary)
    accuracy: Accuracy | None = None
    costates: dict[int, Trajectory] = field(default_factory=dict)  # by state index
    # The duals by constraint key (Constraint.key): a number, or a Trajectory for a path one.
    duals: dict[int, Any] = field(default_factory=dict)
    switches: list[Switch] = field(default_factory=list)  # found in the controls, by time
    # dJ*/dp of the objective as the user wrote it, by parameter index (judo.interface.
    # sensitivity), and what differentiates the rest of the solution (a Sensitivities).
    parameter_duals: dict[int, float] = field(default_factory=dict)
    sensitivities: Any = None

    def __post_init__(self) -> None:
        self.summary.solution = self  # the summary reads the statuses and objective from here
