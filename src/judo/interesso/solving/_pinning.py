"""The constraints ``initial(x) == p`` of a state ``x`` and a parameter ``p`` that a
receding-horizon NLP (:class:`~judo.interesso.solving.receding.FixedMeshNLP`) imposes as the
bounds of ``x``'s first node, set to ``p``'s value at each solve, instead of as rows.

>>> from judo import DynModel, derivative, final, initial, interesso
>>> from judo.interesso.solving.receding import FixedMeshNLP
>>> dop = DynModel(interesso.Optimizer(intervals=2, tolerance=None))
>>> t = dop.phase("t"); _ = dop.constraint(initial(t) == 0); _ = dop.constraint(final(t) == 1)
>>> x, x0 = dop.variable("x", defined_on=t, upper=5), dop.parameter("x0", 1.0)
>>> _ = dop.constraint(derivative(x) == -x); _ = dop.constraint(initial(x) == x0)
>>> [(pin.state, pin.column) for pin in FixedMeshNLP(dop.optimizer, dop.problem).pins]
[('x', 1)]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from judo.interface.expressions import Binary, Initial, VariableRef
from judo.interface.problem import ConstraintKind, Problem
from judo.interface.sets import EqualTo

if TYPE_CHECKING:
    from judo.interesso.transcription.mapping import NLP, PhaseMap, Transcription

__all__ = ["Pin", "pins"]


@dataclass(frozen=True)
class Pin:
    """A state's first node held at a parameter's value by its bounds, in place of the row
    of ``constraint(initial(x) == p)`` (or ``p == initial(x)``, with a constant beside).

    Attributes:
        parameter: the parameter's variable index.
        column: the NLP column of the state's first node.
        offset: the first node's value is ``p + offset`` (in the model's units): ``c`` for
            ``initial(x) - p == c``, ``-c`` for ``p - initial(x) == c``.
        scale: the state's scale (the column holds the value divided by it).
        lower: the column's own bounds (the state's, scaled), which the value must respect.
        upper: see ``lower``.
        state: the state's name, for messages.

    >>> from judo.interesso.solving.receding import Pin
    >>> Pin(4, 0, 0.0, 2.0, 0.0, 1.0, "r").column_value(1.0)  # r(t0) = 1: 1 / 2 scaled
    0.5
    """

    parameter: int
    column: int
    offset: float
    scale: float
    lower: float
    upper: float
    state: str

    def column_value(self, parameter_value: float) -> float:
        """The first node's (scaled) value for the parameter's value."""
        return (parameter_value + self.offset) / self.scale

    def outside(self, value: float) -> bool:
        """Whether the scaled ``value`` misses the state's bounds by more than IPOPT's
        relaxation of bounds (``bound_relax_factor``, 1e-8 relative), which the constraint
        row it replaces would have been allowed."""
        slack = 1e-8
        return value < self.lower - slack * max(1.0, abs(self.lower)) or value > (
            self.upper + slack * max(1.0, abs(self.upper))
        )


def pins(
    problem: Problem, transcription: Transcription, phase: PhaseMap, nlp: NLP
) -> tuple[list[Pin], list[int]]:
    """The constraints ``initial(x) == p`` (state ``x``, parameter ``p``) made bounds of the
    first node, and the NLP rows they were; one pin a state (a second such constraint of
    the same state stays a row)."""
    pins: list[Pin] = []
    rows: list[int] = []
    for constraint in problem.constraints:
        found = _pinned(constraint, problem, phase.states)
        if found is None or constraint.key not in transcription.constraint_rows:
            continue
        state, parameter, sign = found
        place = range(nlp.g.numel())[transcription.constraint_rows[constraint.key].indices()]
        if len(place) != 1:
            continue
        k = phase.states.index(state)
        column = phase.x_slice.start + k  # node 0 of the states x nodes matrix (by columns)
        if any(pin.column == column for pin in pins):
            continue
        offset = sign * float(constraint.set.value)  # type: ignore[attr-defined]
        scale = float(phase.x_scale[k])
        name = problem.variables[state].name
        pins.append(
            Pin(
                parameter,
                column,
                offset,
                scale,
                float(nlp.lbz[column]),
                float(nlp.ubz[column]),
                name,
            )
        )
        rows.append(place[0])
    return pins, rows


def _pinned(constraint: Any, problem: Problem, states: list[int]) -> tuple[int, int, float] | None:
    """``(state, parameter, sign)`` of ``initial(x) - p == c`` (sign 1) or
    ``p - initial(x) == c`` (sign -1) on the first phase, else None."""
    function = constraint.function
    if constraint.kind is not ConstraintKind.BOUNDARY or not isinstance(constraint.set, EqualTo):
        return None
    if not (isinstance(function, Binary) and function.operator == "-"):
        return None
    for end, other, sign in (
        (function.left, function.right, 1.0),
        (function.right, function.left, -1.0),
    ):
        if not (isinstance(end, Initial) and end.phase == 0):
            continue
        argument = end.argument
        if not (isinstance(argument, VariableRef) and argument.index in states):
            continue
        if isinstance(other, VariableRef) and problem.variables[other.index].parameter:
            return argument.index, other.index, sign
    return None
