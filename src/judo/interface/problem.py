"""The solver-independent description of a dynamic optimisation problem, as plain data.

A :class:`Problem` holds phases (each with an independent variable and its initial and final
values), variables (dynamic ones defined on a phase, static ones not), named expressions,
dynamic equations ``derivative(x) == f``, constraints (a function in a set, holding along a
phase or at its boundaries), an objective, and the user's starting guesses. A solver reads a
problem and returns a :class:`~judo.interface.solution.Solution`; it never sees the modelling
layer.

>>> from judo.interface import Constant, Problem
>>> from judo.interface.sets import EqualTo
>>> problem = Problem()
>>> phase = problem.add_phase("t", initial_time=EqualTo(0.0), final_time=EqualTo(1.0))
>>> x = problem.add_variable("x", phase=0)
>>> problem.add_dynamics(x, Constant(1.0))
>>> problem.states(0)
[0]
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from enum import Enum
from typing import Union

from judo.interface.classify import ConstraintKind, classify
from judo.interface.errors import ModelError
from judo.interface.expressions import (
    At,
    Binary,
    Constant,
    Expression,
    Final,
    Initial,
    NamedRef,
    PhaseTime,
    Unary,
    VariableRef,
)
from judo.interface.sets import Interval, Set

__all__ = [
    "at_fraction",
    "structure",
    "Start",
    "PhaseData",
    "VariableData",
    "DynamicEquation",
    "ConstraintKind",
    "Constraint",
    "ObjectiveSense",
    "Objective",
    "Problem",
    "classify",
    "conditioned_controls",
]

# A starting guess: a number, or a callable of the phase's independent variable.
Start = Union[float, Callable[..., object], None]  # noqa: UP007  (a runtime alias on 3.10)


@dataclass
class PhaseData:
    """A phase: its name, the sets its initial and final times lie in, and their guesses.

    >>> from judo.interface import PhaseData
    >>> PhaseData(0, "t").final_time
    Interval(lower=-inf, upper=inf)
    """

    index: int
    name: str
    initial_time: Set = field(default_factory=lambda: Interval(-math.inf, math.inf))
    final_time: Set = field(default_factory=lambda: Interval(-math.inf, math.inf))
    initial_start: float | None = None
    final_start: float | None = None
    # A first mesh to start from (a restart's: the final mesh of the solve a warm start was
    # read from): boundaries on the normalised span [0, 1] and the degree of each interval.
    # An optimizer may use it where the user gave it no mesh of its own.
    start_mesh: tuple[tuple[float, ...], tuple[int, ...]] | None = None


@dataclass
class VariableData:
    """A variable: dynamic (``phase`` is its phase's index) or static (``phase`` is None).

    >>> from judo.interface import VariableData
    >>> VariableData(0, "u", phase=0, lower=-1.0, upper=1.0).is_dynamic
    True
    """

    index: int
    name: str
    phase: int | None
    lower: float = -math.inf
    upper: float = math.inf
    start: Start = None
    parameter: bool = False  # a fixed value (lower == upper), not optimised

    @property
    def is_dynamic(self) -> bool:
        """Whether the variable is defined on a phase.

        >>> from judo.interface import VariableData
        >>> VariableData(0, "p", phase=None).is_dynamic
        False
        """
        return self.phase is not None


@dataclass
class DynamicEquation:
    """A dynamic equation ``derivative(state) == rhs`` of a phase.

    >>> from judo.interface import Constant, DynamicEquation
    >>> DynamicEquation(state=0, phase=0, rhs=Constant(1.0)).state
    0
    """

    state: int
    phase: int
    rhs: Expression


# The keys of constraints made without a model: negative, so that they never meet a model's.
_UNMODELLED_KEYS: Iterator[int] = itertools.count(-2, -1)


@dataclass
class Constraint:
    """A constraint ``function in set``, holding along a phase (path) or at boundaries.

    >>> from judo.interface import Constant, Constraint, ConstraintKind
    >>> from judo.interface.sets import LessThan
    >>> c = Constraint(Constant(0.0), LessThan(1.0), ConstraintKind.BOUNDARY, None, "c1")
    >>> c.set.bounds()
    (-inf, 1.0)

    ``key`` is its identity: the rows, the dual and the junctions of a solve are found by it.
    A model numbers its constraints 1, 2, ... (never reusing a number); a constraint made
    without one is given a negative key of its own, unique in the process.

    >>> other = Constraint(Constant(0.0), LessThan(1.0), ConstraintKind.BOUNDARY, None, "c1")
    >>> c.key < 0 and other.key < 0 and c.key != other.key
    True
    """

    function: Expression
    set: Set
    kind: ConstraintKind
    phase: int | None
    name: str
    key: int = field(default_factory=lambda: next(_UNMODELLED_KEYS))


class ObjectiveSense(Enum):
    """Whether the objective is minimised or maximised.

    >>> from judo.interface import ObjectiveSense
    >>> ObjectiveSense("max") is ObjectiveSense.MAX
    True
    """

    MIN = "min"
    MAX = "max"
    FEASIBILITY = "feasibility"


@dataclass
class Objective:
    """The objective: a sense and a scalar boundary-type function (Mayer, Lagrange or Bolza).

    >>> from judo.interface import Constant, Objective, ObjectiveSense
    >>> Objective(ObjectiveSense.MIN, Constant(0.0)).sense.value
    'min'
    """

    sense: ObjectiveSense
    function: Expression


@dataclass
class Problem:
    """A whole dynamic optimisation problem as plain data, read by any optimizer.

    >>> from judo.interface import Problem
    >>> Problem().phases
    []
    """

    phases: list[PhaseData] = field(default_factory=list)
    variables: list[VariableData] = field(default_factory=list)
    expressions: list[NamedRef] = field(default_factory=list)
    dynamics: dict[int, DynamicEquation] = field(default_factory=dict)
    constraints: list[Constraint] = field(default_factory=list)
    objective: Objective = field(
        default_factory=lambda: Objective(ObjectiveSense.FEASIBILITY, Constant(0.0))
    )

    def add_phase(
        self, name: str, initial_time: Set | None = None, final_time: Set | None = None
    ) -> PhaseTime:
        """Add a phase and return its independent variable.

        >>> from judo.interface import Problem
        >>> Problem().add_phase("t").name
        't'
        """
        phase = PhaseData(len(self.phases), name)
        if initial_time is not None:
            phase.initial_time = initial_time
        if final_time is not None:
            phase.final_time = final_time
        self.phases.append(phase)
        return PhaseTime(phase.index, name)

    def add_variable(
        self,
        name: str,
        phase: int | None = None,
        lower: float = -math.inf,
        upper: float = math.inf,
        start: Start = None,
    ) -> VariableRef:
        """Add a variable (dynamic on ``phase``, or static) and return a reference to it.

        >>> from judo.interface import Problem
        >>> Problem().add_variable("p").is_dynamic
        False
        """
        data = VariableData(len(self.variables), name, phase, lower, upper, start)
        self.variables.append(data)
        return VariableRef(data.index, name, phase)

    def add_parameter(self, name: str, value: float) -> VariableRef:
        """Add a parameter: a static value that is no decision variable, changed between
        solves with :meth:`set_parameter` (a solver may then re-solve without rebuilding).

        >>> from judo.interface import Problem
        >>> problem = Problem(); mass = problem.add_parameter("mass", 2.0)
        >>> problem.parameters(), problem.variables[mass.index].lower
        ([0], 2.0)
        """
        data = VariableData(len(self.variables), name, None, value, value, value, parameter=True)
        self.variables.append(data)
        return VariableRef(data.index, name, None)

    def set_parameter(self, index: int, value: float) -> None:
        """Give the parameter of variable index ``index`` a new value.

        >>> from judo.interface import Problem
        >>> problem = Problem(); mass = problem.add_parameter("mass", 2.0)
        >>> problem.set_parameter(mass.index, 3.0); problem.variables[mass.index].upper
        3.0
        """
        data = self.variables[index]
        data.lower = data.upper = data.start = float(value)

    def parameters(self) -> list[int]:
        """The indices of the parameters (statics with a fixed value, not optimised).

        >>> from judo.interface import Problem
        >>> Problem().parameters()
        []
        """
        return [v.index for v in self.variables if v.parameter]

    def add_dynamics(self, state: VariableRef, rhs: Expression) -> None:
        """Add the dynamic equation ``derivative(state) == rhs``.

        >>> from judo.interface import Constant, Problem
        >>> problem = Problem(); _ = problem.add_phase("t"); x = problem.add_variable("x", 0)
        >>> problem.add_dynamics(x, Constant(0.0)); list(problem.dynamics)
        [0]
        """
        assert state.phase is not None
        self.dynamics[state.index] = DynamicEquation(state.index, state.phase, rhs)

    def states(self, phase: int) -> list[int]:
        """The indices of the states of a phase (variables under ``derivative``), in order.

        >>> from judo.interface import Problem
        >>> Problem().states(0)
        []
        """
        return [v.index for v in self.variables if v.phase == phase and v.index in self.dynamics]

    def most_states(self) -> int:
        """The number of states of the phase that has the most (0 without phases).

        >>> from judo.interface import Problem
        >>> Problem().most_states()
        0
        """
        return max((len(self.states(phase.index)) for phase in self.phases), default=0)

    def controls(self, phase: int) -> list[int]:
        """The indices of the controls of a phase (dynamic variables not under ``derivative``).

        >>> from judo.interface import Problem
        >>> Problem().controls(0)
        []
        """
        return [
            v.index for v in self.variables if v.phase == phase and v.index not in self.dynamics
        ]

    def statics(self) -> list[int]:
        """The indices of the static variables: those optimised and the parameters (see
        :meth:`parameters`), in the order of the compiled functions' ``p``.

        >>> from judo.interface import Problem
        >>> Problem().statics()
        []
        """
        return [v.index for v in self.variables if v.phase is None]


def structure(problem: Problem) -> tuple:
    """What defines ``problem`` but its parameters' values: two problems of equal structure
    transcribe to the same NLP up to the parameters' bounds (a solver may then solve the
    second with what it built for the first). A guess counts by its identity (a new
    ``warmstart`` is a new structure: the user asks for that start).

    >>> from judo.interface import Problem, structure
    >>> problem = Problem(); mass = problem.add_parameter("mass", 1.0)
    >>> before = structure(problem); problem.set_parameter(mass.index, 2.0)
    >>> structure(problem) == before
    True
    """
    return (
        tuple(
            (p.name, repr(p.initial_time), repr(p.final_time), p.initial_start, p.final_start)
            for p in problem.phases
        ),
        tuple(
            (v.name, v.phase, v.parameter)
            + (() if v.parameter else (v.lower, v.upper, _identity(v.start)))
            for v in problem.variables
        ),
        # Expressions by their exact text: str() cuts numbers to 12 digits.
        tuple(sorted((index, _key(equation.rhs)) for index, equation in problem.dynamics.items())),
        tuple(
            (c.name, _key(c.function), repr(c.set), c.kind.value, c.phase)
            for c in problem.constraints
        ),
        (problem.objective.sense.value, _key(problem.objective.function)),
        tuple((named.name, _key(named.expression)) for named in problem.expressions),
    )


def _key(expression: Expression) -> str:
    from judo.interface.text import exact_text

    return exact_text(expression)


def _identity(start: object) -> object:
    """A guess as a key: a number as itself, anything else (a callable, an array) by id."""
    return start if start is None or isinstance(start, (int, float)) else id(start)


def at_fraction(problem: Problem, node: At) -> float:
    """Where an :class:`At` term's time lies on its phase, as a fraction of the phase's span:
    a constant time on a phase whose initial and final times are fixed, or an expression
    ``initial(t) + s * (final(t) - initial(t))`` (any expression equal to it for all initial
    and final times); a clear error otherwise, or outside the phase.

    >>> from judo.interface import At, Constant, Problem, at_fraction
    >>> from judo.interface.sets import EqualTo
    >>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), EqualTo(4.0))
    >>> x = problem.add_variable("x", phase=0)
    >>> at_fraction(problem, At(x, 0, Constant(1.0)))
    0.25
    """
    from judo.interface.evaluate import evaluate

    phase = problem.phases[node.phase]

    def fixed(times: Set) -> float | None:
        low, high = times.bounds()
        return low if low == high and math.isfinite(low) else None

    def unreadable(index: int) -> float:
        raise ModelError(
            f"`{node}`: the time of .at() may not hold the variable "
            f"`{problem.variables[index].name}`; write it as a number or as "
            f"initial({phase.name}) + s * (final({phase.name}) - initial({phase.name}))"
        )

    def time_at(t0: float, tf: float) -> float:
        return float(evaluate(node.time, unreadable, None, lambda _: (t0, tf)))

    t0, tf = fixed(phase.initial_time), fixed(phase.final_time)
    if t0 is not None and tf is not None and tf > t0:
        fraction = (time_at(t0, tf) - t0) / (tf - t0)
    else:
        samples = [(0.0, 1.0), (0.0, 2.0), (1.0, 2.0), (-1.0, 3.0)]
        fractions = [(time_at(a, b) - a) / (b - a) for a, b in samples]
        if max(fractions) - min(fractions) > 1e-12:
            raise ModelError(
                f"`{node}`: phase {phase.name}'s initial or final time is free, so the time "
                f"`{node.time}` does not stay at one fraction of the phase; write it as "
                f"initial({phase.name}) + s * (final({phase.name}) - initial({phase.name})) "
                "with a number s, or fix the phase's times"
            )
        fraction = fractions[0]
    if not 0.0 <= fraction <= 1.0 or not math.isfinite(fraction):
        raise ModelError(
            f"`{node}`: the time `{node.time}` lies outside phase {phase.name} (at {fraction:g} "
            "of its span); .at() takes a time inside the phase"
        )
    return float(fraction)


def conditioned_controls(problem: Problem) -> dict[int, str]:
    """The controls (dynamic variables without a dynamic equation) that a boundary constraint
    fixes or bounds at a phase end, as ``initial(v) == 1`` or ``final(v) == initial(y)`` do
    (``initial(v)`` a term of the sum): often a state whose dynamic equation was forgotten.
    Maps each one's index to the first such constraint, as text.

    >>> from judo.interface import Constraint, ConstraintKind, Final, Problem
    >>> from judo.interface import conditioned_controls
    >>> from judo.interface.sets import EqualTo
    >>> problem = Problem(); _ = problem.add_phase("t"); v = problem.add_variable("v", 0)
    >>> problem.constraints.append(
    ...     Constraint(Final(v, 0), EqualTo(1.0), ConstraintKind.BOUNDARY, None, "c1"))
    >>> conditioned_controls(problem)
    {0: 'c1: final(v) == 1'}
    """
    controls = {index for phase in range(len(problem.phases)) for index in problem.controls(phase)}
    found: dict[int, str] = {}
    for constraint in problem.constraints:
        if constraint.kind is not ConstraintKind.BOUNDARY:
            continue
        for node in _terms(constraint.function):
            if isinstance(node, (Initial, Final)) and isinstance(node.argument, VariableRef):
                index = node.argument.index
                if index in controls and index not in found:
                    found[index] = f"{constraint.name}: {constraint.function} {constraint.set}"
    return found


def _terms(expression: Expression) -> list[Expression]:
    """The terms of a sum (through + and - and negation), each once."""
    terms, stack = [], [expression]
    while stack:
        node = stack.pop()
        if isinstance(node, Binary) and node.operator in ("+", "-"):
            stack.extend((node.left, node.right))
        elif isinstance(node, Unary) and node.function == "neg":
            stack.append(node.argument)
        else:
            terms.append(node)
    return terms
