"""The scales the assessment measures a state's error against (issue 32: the same in every
unit the user measures the state in).

>>> from judo.interface import Problem
>>> from judo.interesso.assessment.scales import state_floors
>>> problem = Problem(); _ = problem.add_phase("t"); x = problem.add_variable("x", 0, lower=-2.0)
>>> problem.add_dynamics(x, -x)
>>> state_floors(problem, [x.index]).tolist()
[1.0]
"""

from __future__ import annotations

import math

import numpy as np

from judo.interesso.transcription.ends import state_end
from judo.interface.expressions import VariableRef
from judo.interface.problem import Constraint, ConstraintKind, Problem

__all__ = ["state_floors"]


def state_floors(problem: Problem, indices: list[int] | tuple[int, ...]) -> np.ndarray:
    """The magnitude each state's error is measured against, beside its largest value: the
    smallest nonzero magnitude the problem gives the state (its finite bounds, and the values
    that its boundary conditions and its path constraints on itself alone fix or bound), at
    most 1.

    A state's scale is ``floor + max_t |x(t)|``. With the floor 1 (nothing smaller said), that
    is the field's usual ``1 + max |x|`` (GPOPS-II's, PSOPT's). But for a state whose values are
    small, ``1 + max |x|`` is an absolute measure, and the same coarse solution looked up to
    1000 times more accurate with the state in a unit 1000 times larger (issue 32:
    Bryson-Denham certified 1.9e-4 low; a speed limit of 1.4e-4 refined on the wrong
    intervals). A state the user bounds, starts or ends at a small value is measured against
    that value instead, in every unit alike; a state whose values only the solution makes small
    (zero by symmetry, a noise of the NLP's tolerance) keeps the floor 1.

    >>> from judo.interface import Constraint, ConstraintKind, Initial, Problem
    >>> from judo.interface.sets import EqualTo
    >>> from judo.interesso.assessment.scales import state_floors
    >>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), EqualTo(1.0))
    >>> x = problem.add_variable("x", 0, upper=1e-4); v = problem.add_variable("v", 0)
    >>> problem.add_dynamics(x, v); problem.add_dynamics(v, -x)
    >>> start = Constraint(Initial(v, 0), EqualTo(0.0), ConstraintKind.BOUNDARY, None, "c1")
    >>> problem.constraints.append(start)
    >>> state_floors(problem, [x.index, v.index]).tolist()
    [0.0001, 1.0]
    """
    sizes: dict[int, list[float]] = {index: [] for index in indices}
    for index in indices:
        variable = problem.variables[index]
        sizes[index] += [variable.lower, variable.upper]
    for constraint in problem.constraints:
        state = _state_of(constraint, problem)
        if state is not None and state in sizes:
            sizes[state] += list(constraint.set.bounds())
    floors = []
    for index in indices:
        given = [abs(b) for b in sizes[index] if b is not None and math.isfinite(b) and b != 0]
        floors.append(min([1.0, *given]))
    return np.array(floors)


def _state_of(constraint: Constraint, problem: Problem) -> int | None:
    """The state a constraint bounds alone (``initial(x)``, ``final(x)`` in a set, or ``x`` in
    a set along its phase), or None."""
    end = state_end(constraint, problem)
    if end is not None:
        return end[0]
    function = constraint.function
    if constraint.kind is ConstraintKind.PATH and isinstance(function, VariableRef):
        return function.index if function.index in problem.dynamics else None
    return None
