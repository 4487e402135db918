"""The user's guesses, read as numbers: of a dynamic variable at times, and of a phase's span.

Solver-independent (numpy only): the modelling layer checks a warm start with these when it is
given, and solvers read the guesses with them.

>>> import numpy as np
>>> from judo.interface.guesses import evaluate_guess
>>> from judo.interface.problem import VariableData
>>> evaluate_guess(VariableData(0, "x", phase=0, start=lambda t: 2 * t), np.array([0.0, 1.0]))
array([0., 2.])
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
from typing import Any

import numpy as np

from judo.interface.errors import InvalidModel, WarmstartError
from judo.interface.expressions import Binary, Final, Initial, PhaseTime
from judo.interface.problem import ConstraintKind, PhaseData, Problem, VariableData

__all__ = ["evaluate_guess", "linked_time_guesses", "phase_time_guess"]


def evaluate_guess(variable: VariableData, times: np.ndarray) -> np.ndarray | None:
    """The user's guess of a dynamic variable at ``times``, or None if there is none.

    A callable guess is first called on the whole array; if that fails or gives the wrong
    shape, it is called on each time (the seed's interpolants take one number at a time).

    >>> import numpy as np
    >>> from judo.interface import VariableData
    >>> from judo.interface.guesses import evaluate_guess
    >>> evaluate_guess(VariableData(0, "x", phase=0, start=lambda t: t**2), np.array([0.0, 2.0]))
    array([0., 4.])
    >>> evaluate_guess(VariableData(0, "x", phase=0), np.array([0.0, 2.0])) is None
    True
    """
    start = variable.start
    if start is None:
        return None
    if not callable(start):
        return np.full(times.shape, float(start))
    values: np.ndarray | None = None
    raw: Any = None
    returned: Any = None
    vectorised = False
    # Any failure means: try one time at a time, below.
    with contextlib.suppress(Exception):
        returned, vectorised = start(times), True
    if vectorised:
        _check_returned(returned, variable.name, start, times[0])
        try:
            raw = np.asarray(returned)
            candidate = np.asarray(raw, dtype=float) if not np.iscomplexobj(raw) else raw
            if candidate.shape == times.shape:
                values = candidate
            # (a callable that reduced the array to a number is not vectorised)
        except Exception:  # noqa: BLE001  (any failure means: try one time at a time)
            values = None
    if values is not None:
        _refuse_complex(values, variable.name, times[0])
    if values is None:
        values = np.empty(times.shape)
        for k, time in enumerate(times):
            try:
                returned = start(float(time))
                _check_returned(returned, variable.name, start, time)
                value = np.asarray(returned)
                _refuse_complex(value, variable.name, time)
                value = np.asarray(value, dtype=float)
            except WarmstartError:
                raise
            except Exception as error:
                raise WarmstartError(
                    f"the warm start of {variable.name!r} failed at t = {time:g}: "
                    f"{type(error).__name__}: {error}; it must map a time to a number"
                ) from error
            if value.size != 1:
                raise WarmstartError(
                    f"the warm start of {variable.name!r} returned an array of shape "
                    f"{value.shape} at t = {time:g}; it must map a time to one number"
                )
            values[k] = float(value.reshape(()))
    if not np.all(np.isfinite(values)):
        bad = times[~np.isfinite(values)][0]
        raise WarmstartError(
            f"the warm start of {variable.name!r} is not finite at t = {bad:g}; give a guess "
            "with finite values over the whole phase"
        )
    return values


def _check_returned(returned: Any, name: str, function: Any, time: float) -> None:
    """Refuse what a guess function returns that is not a number: None (a function that
    forgot its ``return``) and text (``"0.5"`` is not read as 0.5, as bounds are not)."""
    if returned is None:
        label = _label(function)
        raise WarmstartError(
            f"the warm start of {name!r}, {label}, returned None at t = {time:g}; does it "
            f"end with `return ...`? It must map a time to a number"
        )
    kind = np.asarray(returned).dtype.kind if not isinstance(returned, (str, bytes)) else "U"
    if kind in "USO" and (
        kind != "O" or any(v is None or isinstance(v, (str, bytes)) for v in np.ravel(returned))
    ):
        label = _label(function)
        raise WarmstartError(
            f"the warm start of {name!r}, {label}, returned {_short(returned)} at t = {time:g}, "
            "not a number; return a number (e.g. float(text) of a value read as text)"
        )


def _label(function: Any) -> str:
    """A guess function's name for a message (made only for one: a trajectory's ``repr``, a
    warm start's, cost a tenth of reading it)."""
    return getattr(function, "__qualname__", None) or repr(function)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _refuse_complex(values: np.ndarray, name: str, time: float) -> None:
    if np.iscomplexobj(values):
        raise WarmstartError(
            f"the warm start of {name!r} returned complex values (at t = {time:g}); judo's "
            "variables are real: return a real number, e.g. the real part with np.real(...)"
        )


def phase_time_guess(phase: PhaseData) -> tuple[float, float]:
    """Guesses of a phase's initial and final times: fixed values, user guesses, or a point
    inside the bounds.

    A free final time without a guess is put inside its bounds, never on the far one (a
    loose ``final(t) <= 1e6`` would start every solve a million seconds long): nine tenths of
    the way to an upper bound when the duration may be as short as zero (measured on the
    shuttle, tf <= 2500 from 0: 83 iterations against 246 from the midpoint), the geometric
    mean of the durations when a positive lower bound is more than 10 times below the upper
    one, else the middle.

    >>> from judo.interface import PhaseData
    >>> from judo.interface.guesses import phase_time_guess
    >>> from judo.interface.sets import EqualTo, Interval, LessThan
    >>> phase_time_guess(PhaseData(0, "t", initial_time=EqualTo(0.0), final_time=LessThan(10.0)))
    (0.0, 9.0)
    >>> phase_time_guess(PhaseData(0, "t", initial_time=EqualTo(0.0), final_time=Interval(1, 100)))
    (0.0, 10.0)
    """

    def pick(start: float | None, bounds: tuple[float, float]) -> float | None:
        lower, upper = bounds
        if lower == upper:
            return lower
        if start is not None:
            return start
        if math.isfinite(upper):
            return upper
        return lower if math.isfinite(lower) else None

    def inside(t0: float, bounds: tuple[float, float]) -> float | None:
        lower, upper = bounds
        if not math.isfinite(upper):
            return lower if math.isfinite(lower) else None
        shortest, longest = max(lower - t0, 0.0), upper - t0
        if longest <= 0:
            return upper  # reported below: no room after the initial time
        if shortest == 0:
            return t0 + 0.9 * longest
        if longest > 10 * shortest:
            return t0 + math.sqrt(shortest * longest)
        return t0 + (shortest + longest) / 2

    t0 = pick(phase.initial_start, phase.initial_time.bounds())
    bounds = phase.final_time.bounds()
    if bounds[0] == bounds[1] or phase.final_start is not None or t0 is None:
        tf = pick(phase.final_start, bounds)
    else:
        tf = inside(t0, bounds)
    name = phase.name
    if t0 is None:
        raise InvalidModel(
            f"phase {name!r} has a free initial time with no bound or guess; fix it with "
            f"model.constraint(initial({name}) == 0) or guess it with "
            f"model.warmstart(initial({name}), 0.0)"
        )
    if tf is None:
        raise InvalidModel(
            f"phase {name!r} has a free final time with no bound or guess; fix or bound it, "
            f"e.g. model.constraint(final({name}) <= 10.0), or guess it with "
            f"model.warmstart(final({name}), 10.0)"
        )
    if tf <= t0:
        raise InvalidModel(
            f"phase {name!r}: the final time {tf:g} (fixed, bounded or guessed) is not after the "
            f"initial time {t0:g}; fix the time bounds or guess a later final time"
        )
    return float(t0), float(tf)


def linked_time_guesses(problem: Problem) -> list[PhaseData]:
    """The phases with guesses for free times that are linked to known ones.

    A time is known when it is fixed or guessed; a linkage ``final(t1) == initial(t2)`` (a
    boundary constraint between two phase times) passes a known value to the other side, so
    that a chain of phases needs guesses only where the chain starts. Other phases are returned
    unchanged.

    >>> from judo.interface import ConstraintKind, Final, Initial, PhaseTime, Problem
    >>> from judo.interface.guesses import linked_time_guesses
    >>> from judo.interface.problem import Constraint
    >>> from judo.interface.sets import EqualTo
    >>> problem = Problem()
    >>> _ = problem.add_phase("a", EqualTo(0), EqualTo(1)); _ = problem.add_phase("b")
    >>> link = Final(PhaseTime(0, "a"), 0) - Initial(PhaseTime(1, "b"), 1)
    >>> problem.constraints.append(Constraint(link, EqualTo(0), ConstraintKind.BOUNDARY, None, "c"))
    >>> linked_time_guesses(problem)[1].initial_start
    1.0
    """

    def end(node: object) -> tuple[int, str] | None:
        if isinstance(node, (Initial, Final)) and isinstance(node.argument, PhaseTime):
            return node.argument.index, "initial" if isinstance(node, Initial) else "final"
        return None

    links = []
    for constraint in problem.constraints:
        function = constraint.function
        if (
            constraint.kind is ConstraintKind.BOUNDARY
            and constraint.set.bounds() == (0.0, 0.0)
            and isinstance(function, Binary)
            and function.operator == "-"
        ):
            left, right = end(function.left), end(function.right)
            if left is not None and right is not None:
                links.append((left, right))
    known: dict[tuple[int, str], float] = {}
    for phase in problem.phases:
        for side, time_set, start in (
            ("initial", phase.initial_time, phase.initial_start),
            ("final", phase.final_time, phase.final_start),
        ):
            lower, upper = time_set.bounds()
            if lower == upper:
                known[(phase.index, side)] = float(lower)
            elif start is not None:
                known[(phase.index, side)] = float(start)
    changed = True
    while changed:
        changed = False
        for a, b in links:
            for source, target in ((a, b), (b, a)):
                if source in known and target not in known:
                    known[target] = known[source]
                    changed = True
    phases = []
    for phase in problem.phases:
        updates: dict[str, Any] = {}
        if phase.initial_start is None and (phase.index, "initial") in known:
            updates["initial_start"] = known[(phase.index, "initial")]
        if phase.final_start is None and (phase.index, "final") in known:
            updates["final_start"] = known[(phase.index, "final")]
        phases.append(dataclasses.replace(phase, **updates) if updates else phase)
    return phases
