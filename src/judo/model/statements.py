"""What a model statement means: the checks of bounds and guesses, and the classification of a
comparison into a dynamic equation, a bound on a phase's time, or a path or boundary constraint.

The functions take the :class:`~judo.interface.problem.Problem` they add to explicitly; a
:class:`~judo.model.dynmodel.DynModel` checks ownership and names first, then calls them.

>>> from judo.model.statements import add_statement
>>> from judo import DynModel, derivative, final, initial
>>> from judo.interface.testing import MockOptimizer
>>> model = DynModel(MockOptimizer)
>>> t = model.phase("t")
>>> x = model.variable("x", defined_on=t)
>>> [add_statement(model.problem, comparison, "c")
...  for comparison in (derivative(x) == -x, final(t) <= 3, initial(x) == 1, x <= 2)]
['dynamics', 'time', 'boundary', 'path']
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Callable
from enum import Enum
from typing import Any

import numpy as np

from judo.interface.errors import (
    InvalidBound,
    InvalidModel,
    ModelError,
    WarmstartError,
)
from judo.interface.expressions import (
    At,
    Comparison,
    Constant,
    Derivative,
    Expression,
    Final,
    Initial,
    PhaseTime,
    VariableRef,
    walk,
)
from judo.interface.guesses import evaluate_guess, phase_time_guess
from judo.interface.problem import (
    Constraint,
    ConstraintKind,
    Objective,
    ObjectiveSense,
    Problem,
    Start,
    VariableData,
    classify,
)
from judo.interface.sets import EqualTo, GreaterThan, LessThan, Set, set_from_bounds
from judo.model._deferred import Deferred

__all__ = [
    "add_statement",
    "as_number",
    "check_constants",
    "checked_bounds",
    "checked_guess",
    "dynamic_guess",
    "objective_of",
    "start_of",
]

_FLIPPED = {"==": "==", "<=": ">=", ">=": "<="}
_SETS: dict[str, Callable[[float], Set]] = {"==": EqualTo, "<=": LessThan, ">=": GreaterThan}


def add_statement(problem: Problem, comparison: Comparison, name: str, key: int = -1) -> str:
    """Add a comparison to ``problem`` as what it means, and return its kind: ``"dynamics"``,
    ``"time"`` (a bound on a phase's initial or final time), ``"path"`` or ``"boundary"``.

    A path or boundary constraint is named ``name`` and identified by ``key``. Nothing is
    added when it raises.

    >>> from judo.model.statements import add_statement
    >>> from judo import DynModel, derivative
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer)
    >>> x = model.variable("x", defined_on=model.phase("t"))
    >>> add_statement(model.problem, -x == derivative(x), "c1")  # the sides may be either way
    'dynamics'
    """
    lhs, sense, rhs = comparison.lhs, comparison.sense, comparison.rhs
    if isinstance(rhs, Derivative) and not isinstance(lhs, Derivative):
        lhs, sense, rhs = rhs, _FLIPPED[sense], lhs
    if isinstance(lhs, Derivative):
        _add_dynamics(problem, lhs, sense, rhs, comparison)
        return "dynamics"
    if _is_time_bound(lhs, rhs) or _is_time_bound(rhs, lhs):
        _add_time_bound(problem, lhs, sense, rhs)
        return "time"
    return _add_constraint(problem, lhs, sense, rhs, name, comparison, key).kind.value


HUGE_BOUND = 1e19
"""Bounds this large are refused: IPOPT takes any bound beyond 1e19 as none
(``nlp_upper_bound_inf``), and a variable scaled by a bound of 1e300 cannot be solved."""


class Keep(Enum):
    """The default of a bound that :meth:`~judo.DynModel.set_bounds` leaves as it is
    (``None`` removes the bound instead).

    >>> from judo.model.statements import KEEP
    >>> KEEP.name
    'KEEP'
    """

    KEEP = "keep"


KEEP = Keep.KEEP


def checked_bounds(
    what: object, lower: object, upper: object, allow_nan: bool = False
) -> tuple[float, float]:
    """``(lower, upper)`` as floats, or an :class:`InvalidBound` that names ``what`` and the fix.

    >>> from judo.model.statements import checked_bounds
    >>> checked_bounds("variable 'u'", -1, 1)
    (-1.0, 1.0)
    >>> checked_bounds("variable 'u'", 1, -1)
    Traceback (most recent call last):
    ...
    judo.interface.errors.InvalidBound: variable 'u': the lower bound 1 is greater than ...
    """
    checked: list[float] = []
    for label, value in (("lower", _scalar(lower)), ("upper", _scalar(upper))):
        if isinstance(value, numbers.Complex) and not isinstance(value, numbers.Real):
            raise InvalidBound(
                f"{what}: the {label} bound {value!r} is complex; bounds are real numbers"
            )
        if isinstance(value, Expression):
            raise InvalidBound(
                f"{what}: the {label} bound `{value}` is an expression, and a bound is a "
                f"number; to bound by an expression (a parameter, say), write a constraint: "
                f"model.constraint(... {'>=' if label == 'lower' else '<='} {value})"
            )
        if not isinstance(value, numbers.Real) or isinstance(value, bool):
            raise InvalidBound(f"{what}: the {label} bound must be a number, got {value!r}")
        if math.isnan(value) and not allow_nan:
            raise InvalidBound(f"{what}: the {label} bound is NaN; give a number or leave it out")
        if math.isfinite(value) and abs(float(value)) >= HUGE_BOUND:
            raise InvalidBound(
                f"{what}: the {label} bound {value:g} is beyond ±{HUGE_BOUND:g}, which solvers "
                f"take as no bound at all, yet judo would scale the variable by it; give None "
                f"(or leave the {label} bound out) for no bound, or a bound of the size the "
                "variable can reach"
            )
        checked.append(float(value))
    low, high = checked
    if low == math.inf or high == -math.inf:
        raise InvalidBound(
            f"{what}: the bounds [{low}, {high}] admit no finite value; a lower bound "
            "cannot be +inf nor an upper bound -inf"
        )
    if low > high:
        raise InvalidBound(
            f"{what}: the lower bound {low:g} is greater than the upper bound {high:g}; "
            "swap them or correct one"
        )
    return low, high


def _scalar(value: object) -> object:
    """A 0-d numpy array as its number (as expressions take it); anything else as it is."""
    if isinstance(value, np.ndarray) and value.shape == ():
        return value.item()
    return value


def as_number(guess: object, where: str, what: str = "guess") -> float:
    """A guess that must be a finite number, as a float.

    >>> from judo.model.statements import as_number
    >>> as_number(2, "warmstart(p)")
    2.0
    """
    guess = _scalar(guess)
    if isinstance(guess, numbers.Real) and not isinstance(guess, bool) and math.isfinite(guess):
        return float(guess)
    if isinstance(guess, numbers.Complex) and not isinstance(guess, numbers.Real):
        raise WarmstartError(
            f"{where}: the guess {guess!r} is complex; judo's variables are real, give a real "
            "number"
        )
    raise WarmstartError(f"{where}: the {what} must be a finite number, got {guess!r}")


def dynamic_guess(guess: object, name: str) -> float | Callable[..., Any]:
    """A dynamic variable's guess: a callable of time, kept as it is, a ``(times, values)``
    pair, as the piecewise-linear interpolant through it, or a finite number.

    >>> from judo.model.statements import dynamic_guess
    >>> dynamic_guess(3, "x"), callable(dynamic_guess(lambda t: t, "x"))
    (3.0, True)
    >>> float(dynamic_guess(([0.0, 2.0], [1.0, 3.0]), "x")(1.0))
    2.0
    """
    if callable(guess):
        return guess
    if isinstance(guess, (list, tuple, np.ndarray)) and np.ndim(guess) > 0:
        return _sampled_guess(guess, name)
    return as_number(guess, f"warmstart({name})")


def _sampled_guess(guess: Any, name: str) -> Callable[..., Any]:
    """A ``(times, values)`` pair as the piecewise-linear guess through it; a bare sequence
    of values is refused, since judo cannot know at which times they hold."""
    where = f"warmstart({name}, ...)"
    pair = (
        isinstance(guess, (list, tuple))
        and len(guess) == 2
        and all(np.ndim(part) == 1 for part in guess)
    )
    if not pair:
        raise WarmstartError(
            f"{where}: a sequence of {len(guess)} values needs the times they hold at; give a "
            f"(times, values) pair, e.g. warmstart({name}, (np.linspace(t0, tf, {len(guess)}), "
            "values)), or a callable of time, or a number"
        )
    times, values = (np.asarray(part) for part in guess)
    if np.iscomplexobj(times) or np.iscomplexobj(values):
        raise WarmstartError(f"{where}: the times and values must be real, not complex")
    try:
        times, values = times.astype(float), values.astype(float)
    except (TypeError, ValueError) as error:
        raise WarmstartError(f"{where}: the times and values must be numbers ({error})") from None
    if times.shape != values.shape or times.size < 1:
        raise WarmstartError(
            f"{where}: {times.size} times and {values.size} values; give one value per time"
        )
    if not (np.all(np.isfinite(times)) and np.all(np.isfinite(values))):
        raise WarmstartError(f"{where}: the times and values must be finite")
    order = np.argsort(times, kind="stable")
    times, values = times[order], values[order]

    def sampled(t: Any) -> Any:
        return np.interp(t, times, values)

    return sampled


def _add_dynamics(
    problem: Problem, lhs: Derivative, sense: str, rhs: Expression, text: object
) -> None:
    state = lhs.variable
    if sense != "==":
        raise ModelError(
            f"`{text}`: a derivative can only be equated (`derivative({state.name}) == f`)"
        )
    if state.index in problem.dynamics:
        raise ModelError(
            f"`{text}`: {state.name} already has a dynamic equation, "
            f"derivative({state.name}) == {problem.dynamics[state.index].rhs}; "
            "a state has one"
        )
    kind, phase = classify(rhs)
    if kind is ConstraintKind.BOUNDARY:
        raise ModelError(
            f"`{text}`: the right-hand side holds initial/final/integral terms; the "
            "dynamics must be a function of the phase's variables and static variables"
        )
    if kind is ConstraintKind.PATH and phase != state.phase:
        other = problem.phases[phase].name  # type: ignore[index]
        own = problem.phases[state.phase].name  # type: ignore[index]
        names = sorted(
            {
                node.name
                for node in walk(rhs)
                if isinstance(node, (VariableRef, PhaseTime)) and node.phase == phase
            }
        )
        raise ModelError(
            f"`{text}`: the right-hand side uses {', '.join(names)} of phase {other!r}, but "
            f"{state.name} is on phase {own!r}; a variable lives on one phase: make one "
            f"variable per phase (model.variable(..., defined_on={own})) and link them with "
            f"a boundary constraint such as final(...) == initial(...) if they must agree"
        )
    check_constants(rhs, Deferred("`{}`", text))
    problem.add_dynamics(state, rhs)


def _is_time_bound(side: Expression, other: Expression) -> bool:
    return (
        isinstance(side, (Initial, Final))
        and isinstance(side.argument, PhaseTime)
        and isinstance(other, Constant)
    )


def _add_time_bound(problem: Problem, lhs: Expression, sense: str, rhs: Expression) -> None:
    if not _is_time_bound(lhs, rhs):
        lhs, sense, rhs = rhs, _FLIPPED[sense], lhs
    assert isinstance(lhs, (Initial, Final)) and isinstance(rhs, Constant)
    phase = problem.phases[lhs.phase]
    attribute = "initial_time" if isinstance(lhs, Initial) else "final_time"
    # A NaN would vanish in the intersection below (max and min ignore it), so check it here.
    if math.isnan(rhs.value):
        raise InvalidBound(f"`{lhs} {sense} {rhs}`: the bound is NaN; give a number")
    current = getattr(phase, attribute)
    lower, upper = _intersect(current, _SETS[sense](rhs.value))
    if lower > upper:
        fixed = current.bounds()[0] == current.bounds()[1]
        already = f"fixed: {lhs} {current}" if fixed else f"bounded: {lhs} {current}"
        raise InvalidBound(
            f"`{lhs} {sense} {rhs}`: {lhs} was already {already}, so it cannot also be "
            f"{sense} {rhs.value:g}; the two statements contradict each other: keep one of them "
            "(the first stays in force)"
        )
    lower, upper = checked_bounds(Deferred("{}", lhs), lower, upper, allow_nan=False)
    bounds = {"initial_time": phase.initial_time, "final_time": phase.final_time}
    bounds[attribute] = set_from_bounds(lower, upper)
    t0_lower, _ = bounds["initial_time"].bounds()
    _, tf_upper = bounds["final_time"].bounds()
    if tf_upper < t0_lower:
        raise InvalidBound(
            f"phase {phase.name!r}: the final time (at most {tf_upper:g}) would be before the "
            f"initial time (at least {t0_lower:g}); check initial({phase.name}) and "
            f"final({phase.name})"
        )
    setattr(phase, attribute, bounds[attribute])


def _add_constraint(
    problem: Problem,
    lhs: Expression,
    sense: str,
    rhs: Expression,
    name: str,
    text: object,
    key: int,
) -> Constraint:
    if isinstance(lhs, Constant) and not isinstance(rhs, Constant):
        lhs, sense, rhs = rhs, _FLIPPED[sense], lhs
    if isinstance(rhs, Constant):
        function, value = lhs, rhs.value
    else:
        function, value = lhs - rhs, 0.0
    where = Deferred("constraint `{}`", text)
    checked_bounds(where, value, value)
    check_constants(function, where)
    kind, phase = classify(function)
    if kind is None:
        # The model has checked that every variable here is its own.
        if not any(isinstance(node, VariableRef) for node in walk(function)):
            raise ModelError(
                f"constraint `{text}` holds no variable: it is always true or always false"
            )
        kind = ConstraintKind.BOUNDARY
    constraint = Constraint(function, _SETS[sense](value), kind, phase, name, key)
    problem.constraints.append(constraint)
    return constraint


def _intersect(current: Set, new: Set) -> tuple[float, float]:
    lower_a, upper_a = current.bounds()
    lower_b, upper_b = new.bounds()
    return max(lower_a, lower_b), min(upper_a, upper_b)


def start_of(guess: object, name: str, dynamic: bool) -> float | Callable[..., Any] | None:
    """A variable's guess as the problem keeps it: None, a callable of time (a dynamic
    variable's), or a finite number.

    >>> from judo.model.statements import start_of
    >>> start_of(None, "p", dynamic=False), start_of(2, "p", dynamic=False)
    (None, 2.0)
    """
    if guess is None:
        return None
    return dynamic_guess(guess, name) if dynamic else as_number(guess, f"warmstart({name})")


def objective_of(sense: object, function: Expression) -> Objective:
    """The objective ``"min"`` or ``"max"`` of ``function``, which must be a number (a Mayer,
    Lagrange or Bolza expression), not a function of time.

    >>> from judo.model.statements import objective_of
    >>> from judo import DynModel, final
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer); x = model.variable("x", defined_on=model.phase("t"))
    >>> objective_of("MAX", final(x)).sense.name
    'MAX'
    """
    try:
        objective_sense = ObjectiveSense(sense.lower() if isinstance(sense, str) else sense)
    except ValueError:
        raise ModelError(f'objective sense must be "min" or "max", got {sense!r}') from None
    kind, _ = classify(function)
    if kind is ConstraintKind.PATH:
        raise ModelError(
            f"the objective `{function}` is a function of time, not a number; wrap it in "
            f"integral(...) for a Lagrange term or final(...) / initial(...) for a Mayer term"
        )
    return Objective(objective_sense, function)


def checked_guess(problem: Problem, variable: VariableData, start: Start) -> Start:
    """A dynamic variable's guess, evaluated over its phase's span now if the span is known,
    so that a guess that raises, is not finite or has the wrong shape fails at its line.

    >>> from judo.model.statements import checked_guess
    >>> from judo.interface.problem import Problem
    >>> from judo.interface.sets import EqualTo
    >>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), EqualTo(1.0))
    >>> x = problem.add_variable("x", 0)
    >>> checked_guess(problem, problem.variables[0], lambda t: 1 / 0)
    Traceback (most recent call last):
    ...
    judo.interface.errors.WarmstartError: ...
    """
    if not callable(start):
        return start
    try:
        t0, tf = phase_time_guess(problem.phases[variable.phase])  # type: ignore[index]
    except InvalidModel:
        return start  # the span is not known yet: the guess is checked when solving
    evaluate_guess(dataclasses.replace(variable, start=start), np.linspace(t0, tf, 11))
    return start


def check_at_times(problem: Problem, expression: Expression, where: object) -> None:
    """Raise a :class:`ModelError` naming ``where`` if ``expression`` reads a variable
    ``.at(time)`` a constant time outside its phase, when the phase's times are fixed (so
    that it is wrong at this line, not only at the solve).

    >>> from judo import DynModel, final, initial
    >>> from judo.interface.testing import MockOptimizer
    >>> from judo.model.statements import check_at_times
    >>> model = DynModel(MockOptimizer); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
    >>> x = model.variable("x", defined_on=t)
    >>> check_at_times(model.problem, x.at(2.0), "constraint c3")
    Traceback (most recent call last):
    ...
    judo.interface.errors.ModelError: constraint c3: `x.at(2.0)` reads x at t = 2, outside ...
    """
    for node in walk(expression):
        if not (isinstance(node, At) and isinstance(node.time, Constant)):
            continue
        phase = problem.phases[node.phase]
        (t0, t0_), (tf, tf_) = phase.initial_time.bounds(), phase.final_time.bounds()
        time = node.time.value  # NaN is check_constants' to refuse
        if t0 == t0_ and tf == tf_ and not math.isnan(time) and not t0 <= time <= tf:
            raise ModelError(
                f"{where}: `{node}` reads {node.argument} at {phase.name} = "
                f"{node.time.value:g}, outside phase {phase.name}, which is fixed to "
                f"[{t0:g}, {tf:g}]; give .at() a time inside it"
            )


def check_constants(expression: Expression, where: object) -> None:
    """Raise a :class:`ModelError` naming ``where`` if a constant of ``expression`` is NaN (a
    coefficient computed from missing data, say), which no solve could give a meaning to.

    >>> import math
    >>> from judo.model.statements import check_constants
    >>> from judo.interface.expressions import VariableRef
    >>> check_constants(math.nan * VariableRef(0, "x", phase=0), "constraint c1")
    Traceback (most recent call last):
    ...
    judo.interface.errors.ModelError: constraint c1: `nan * x` holds a NaN constant ...
    """
    for node in walk(expression):
        if any(
            isinstance(child, Constant) and math.isnan(child.value) for child in node.children()
        ) or (node is expression and isinstance(node, Constant) and math.isnan(node.value)):
            raise ModelError(
                f"{where}: `{node}` holds a NaN constant (not a number), so it has no value "
                "anywhere; check how that coefficient was computed (a 0 / 0, or a NaN read "
                "from data)"
            )
