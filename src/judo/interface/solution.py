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
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum
from typing import Any, NamedTuple, TypeAlias, overload

import numpy as np
from numpy.typing import ArrayLike

from judo.interface.status import ResultStatus, TerminationStatus

__all__ = [
    "Accuracy",
    "IntervalErrors",
    "MeshRecord",
    "RefinementStep",
    "ConstraintSource",
    "KinkSource",
    "Switch",
    "SwitchKind",
    "SwitchSource",
    "VariableSource",
    "Solution",
    "SolveSummary",
    "Trajectory",
]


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
        slack = 1e-12 * max(1.0, abs(self.t_initial), abs(self.t_final))
        inside = (flat >= self.t_initial - slack) & (flat <= self.t_final + slack)
        values = np.full(flat.shape, np.nan)
        if inside.any():
            clipped = np.clip(flat[inside], self.t_initial, self.t_final)
            values[inside] = self.evaluate(clipped)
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

    >>> from judo.interface.solution import Accuracy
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

        >>> from judo.interface.solution import Accuracy
        >>> Accuracy(2e-3, 1e-6, errors={"dynamics": 1e-9, "integral": 2e-3}).over
        {'integral': 0.002}
        """
        if self.tolerance is None:
            return {}
        return {name: value for name, value in self.errors.items() if not value <= self.tolerance}

    def describe_errors(self, over: bool = False) -> str:
        """Each error by name (only those over the tolerance with ``over``), as one line.

        >>> from judo.interface.solution import Accuracy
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
    >>> from judo.interface.solution import MeshRecord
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
    >>> from judo.interface.solution import IntervalErrors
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


class SwitchKind(str, Enum):
    """What happens to a control (or to a path constraint, or a state) at a :class:`Switch`.

    Each member's value is how it prints (``str(kind)``, and in ``"switch ..."`` notes); a
    member equals its value (``SwitchKind.KINK == "kink"``).

    >>> from judo.interface.solution import SwitchKind
    >>> str(SwitchKind.BANG_BANG), SwitchKind("arc entry") is SwitchKind.ARC_ENTRY
    ('bang-bang', True)
    """

    BANG_BANG = "bang-bang"
    """The control jumps from one of its bounds to the other."""

    KINK = "kink"
    """A junction: a bound meets an interior arc (the entry or exit of a singular or
    unconstrained arc) and the control is continuous there, its slope jumps. A path
    constraint's kink is where it becomes active or inactive."""

    JUMP = "jump"
    """A junction at which the control jumps from a bound onto an interior arc (or off it):
    reported, never put on the mesh."""

    ARC_JUNCTION = "arc junction"
    """A junction at which the control jumps from a bound onto a state's (or a state
    constraint's) boundary arc, or off it onto a bound: put on the mesh as a free boundary
    with the control pinned at its bound on the bang side."""

    ARC_ENTRY = "arc entry"
    """The first node of a state's (or a state constraint's) arc on its bound: reported, never
    put on the mesh."""

    ARC_EXIT = "arc exit"
    """The last node of a state's (or a state constraint's) arc on its bound: reported, never
    put on the mesh."""

    CROSSING = "crossing"
    """The argument of a kink of the model's functions (``fmax``, ``fmin``, ``abs``, ``sign``
    or an ``if_else`` condition), a function of the states, crosses zero: the dynamics or an
    integrand kinks (or jumps) there in time. Put on the mesh as a free boundary at which the
    argument is held at zero (a :class:`KinkSource`)."""

    def __str__(self) -> str:
        return str(self.value)

    def __format__(self, spec: str) -> str:
        return format(str(self.value), spec)


@dataclass(frozen=True)
class VariableSource:
    """The variable a :class:`Switch` was found in: a control (its switches and junctions) or a
    state (its arcs on a bound), by its index in ``Problem.variables``; ``name`` is for
    messages.

    >>> from judo.interface.solution import VariableSource
    >>> print(VariableSource(1, "u"))
    u
    """

    index: int
    name: str

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class ConstraintSource:
    """The path constraint a :class:`Switch` was found in (a junction of it), by its key
    (``Constraint.key``); ``name`` is for messages.

    >>> from judo.interface.solution import ConstraintSource
    >>> print(ConstraintSource(3, "c3"))
    constraint c3
    """

    key: int
    name: str

    def __str__(self) -> str:
        return f"constraint {self.name}"


@dataclass(frozen=True)
class KinkSource:
    """The kink a :class:`Switch` of kind ``"crossing"`` was found at: the argument of a kink
    of the model's functions, by its position among its phase's (see
    :func:`judo.interesso.switching.kinks.kink_arguments`); ``argument`` and ``function`` (the
    argument's and the kinked function's text) are for messages.

    >>> from judo.interface.solution import KinkSource
    >>> print(KinkSource(0, "x", "fmax(x, 0.0)"))
    x in fmax(x, 0.0)
    """

    position: int
    argument: str
    function: str

    def __str__(self) -> str:
        return f"{self.argument} in {self.function}"


SwitchSource: TypeAlias = VariableSource | ConstraintSource | KinkSource
"""What a :class:`Switch` was found in."""


@dataclass(frozen=True)
class Switch:
    """A time at which a control jumps or kinks (or a path constraint or a state meets or
    leaves its bound).

    Attributes:
        time: the estimated switch time (physical).
        source: what it was found in: a :class:`VariableSource` (a control, or a state's arc
            on a bound) or a :class:`ConstraintSource` (a path constraint's junction, found on
            its multiplier: reported, and put on the mesh only as a free boundary; measured:
            on min_fuel_double_integrator, ``up + um <= 1`` has junctions at the switches, and
            their estimates, a little off those of the controls, put extra boundaries beside
            them; on rayleigh_mixed the placement did not meet the tolerance either).
        kind: a :class:`SwitchKind` (a string, ``"bang-bang"``, is read as its member).
        before: the control's value just before (a bound, or the interior arc's).
        after: the control's value just after.
        phase: the phase's index.
        width: the length of the span that held the transition (an error bound on ``time``
            before it is iterated).
        chattering: the interior arc's nodes chatter
            (:func:`judo.interesso.switching.switches.chattering`), which makes the estimate
            unreliable: such a switch is reported, not put on the mesh.
        arc: of an ``"arc junction"``, what is on its bound on the arc's side (a state's
            :class:`VariableSource` or a path constraint's :class:`ConstraintSource`) and
            that bound; else None.

    ``control`` (the source as printed) and ``constraint`` (whether the source is a path
    constraint) are read from ``source``.

    >>> from judo.interface.solution import Switch, SwitchKind, VariableSource
    >>> switch = Switch(1.2247, VariableSource(1, "u"), SwitchKind.BANG_BANG, 1.0, -1.0)
    >>> print(switch)
    u: bang-bang 1 -> -1 at t = 1.2247
    >>> switch.control, switch.constraint
    ('u', False)
    >>> print(Switch(0.51, VariableSource(0, "v"), SwitchKind.ARC_ENTRY, float("nan"), -0.5))
    v: arc entry on its bound -0.5 at t = 0.51
    """

    time: float
    source: SwitchSource
    kind: SwitchKind
    before: float
    after: float
    phase: int = 0
    width: float = math.nan
    chattering: bool = False
    arc: tuple[SwitchSource, float] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "kind", SwitchKind(self.kind))

    @property
    def control(self) -> str:
        """The source as printed: a variable's name, or ``"constraint NAME"`` (for messages).

        >>> from judo.interface.solution import ConstraintSource, Switch
        >>> Switch(0.5, ConstraintSource(2, "c"), "kink", 0.0, -1.0).control
        'constraint c'
        """
        return str(self.source)

    @property
    def constraint(self) -> bool:
        """Whether the switch is a path constraint's junction.

        >>> from judo.interface.solution import ConstraintSource, Switch
        >>> Switch(0.5, ConstraintSource(2, "c"), "kink", 0.0, -1.0).constraint
        True
        """
        return isinstance(self.source, ConstraintSource)

    def __str__(self) -> str:
        change = f"{self.before:.4g} -> {self.after:.4g}"
        if self.kind in (SwitchKind.ARC_ENTRY, SwitchKind.ARC_EXIT):
            # A state's arc has a value on one side only (its bound): "nan -> -0.5" read as
            # a number that was not one.
            bound = self.after if self.kind is SwitchKind.ARC_ENTRY else self.before
            change = f"on its bound {bound:.4g}"
        elif self.kind is SwitchKind.CROSSING:
            change = "below 0 -> above 0" if self.after > self.before else "above 0 -> below 0"
        text = f"{self.source}: {self.kind} {change} at t = {self.time:.10g}"
        return text + (" (onto a chattering arc: not placed)" if self.chattering else "")


@dataclass(frozen=True)
class RefinementStep:
    """One solve of a mesh refinement: the mesh, what the solver did, the error it left.

    >>> from judo.interface.solution import RefinementStep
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
