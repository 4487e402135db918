"""Angle controls: controls that enter the model only through ``sin`` and ``cos``.

Such a control (a thrust direction, a heading) is 2 pi-periodic at every node on its own, so
the NLP may leave each node on any branch: node values 0.4, -5.8, 7.1 are as optimal as 0.4,
0.5, 0.8, but the control polynomial through them swings across several turns between the
nodes, where the assessment, the trajectories and the next mesh's warm start read it. After
each solve such a control's node values are unwrapped along the phase (consecutive nodes less
than pi apart), which changes no value of the model at the nodes.

>>> import numpy as np
>>> from judo.interesso.transcription.periodic import periodic_controls, unwrap
>>> from judo.interface.problem import Problem
>>> from judo.interface.expressions import Unary
>>> problem = Problem(); _ = problem.add_phase("t")
>>> x = problem.add_variable("x", 0); phi = problem.add_variable("phi", 0)
>>> problem.add_dynamics(x, Unary("cos", phi) + Unary("sin", phi + x))
>>> periodic_controls(problem)
{1}
>>> problem.add_dynamics(x, Unary("cos", phi) + phi)  # phi outside sin/cos: not periodic
>>> periodic_controls(problem)
set()
>>> np.round(unwrap(np.array([[0.4, -5.8, 7.1]])), 3)
array([[0.4  , 0.483, 0.817]])
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from judo.interface.expressions import Binary, Expression, NamedRef, Unary, VariableRef
from judo.interface.problem import Problem

if TYPE_CHECKING:
    from judo.interesso.solvers.nlp import NLPResult
    from judo.interesso.transcription.mapping import Transcription

__all__ = ["periodic_controls", "unwrap", "unwrap_angles"]


def periodic_controls(problem: Problem) -> set[int]:
    """The indices of the unbounded controls that appear only as ``sin(u + ...)`` or
    ``cos(u + ...)``, with ``u`` a term of the argument's sum (coefficient 1 or -1)."""
    candidates = {
        index
        for phase in range(len(problem.phases))
        for index in problem.controls(phase)
        if math.isinf(problem.variables[index].lower) and math.isinf(problem.variables[index].upper)
    }
    if not candidates:
        return set()
    roots = [equation.rhs for equation in problem.dynamics.values()]
    roots += [constraint.function for constraint in problem.constraints]
    roots.append(problem.objective.function)
    exposed: set[int] = set()
    seen: set[int] = set()
    stack: list[Expression] = list(roots)
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if isinstance(node, VariableRef):
            exposed.add(node.index)
        elif isinstance(node, Unary) and node.function in ("sin", "cos"):
            # A control that is a term of the argument's sum is periodic there; anything else
            # in the argument is read as usual.
            stack.extend(
                term for term in _terms(node.argument) if not isinstance(term, VariableRef)
            )
        else:
            stack.extend(node.children())
    return candidates - exposed


def _terms(expression: Expression) -> list[Expression]:
    """The terms of a sum or difference (through negations and named expressions)."""
    if isinstance(expression, Binary) and expression.operator in ("+", "-"):
        return _terms(expression.left) + _terms(expression.right)
    if isinstance(expression, Unary) and expression.function == "neg":
        return _terms(expression.argument)
    if isinstance(expression, NamedRef):
        return _terms(expression.expression)
    return [expression]


def unwrap(values: np.ndarray) -> np.ndarray:
    """Node values (controls x nodes, in time order) moved by multiples of 2 pi so that
    consecutive nodes differ by at most pi, the first node kept."""
    return np.unwrap(values, axis=1)


def unwrap_angles(problem: Problem, transcription: Transcription, result: NLPResult) -> None:
    """Move the node values of every angle control (one that enters the model only through
    sin and cos) onto one branch along its phase: the same NLP point for the model, a smooth
    control polynomial for the trajectories, the assessment and the next warm start."""
    angles = periodic_controls(problem)
    if not angles or result.z is None or not np.all(np.isfinite(result.z)):
        return
    z = np.array(result.z, dtype=float)
    for phase_map in transcription.phases:
        rows = [row for row, index in enumerate(phase_map.controls) if index in angles]
        if not rows:
            continue
        values = phase_map.control_values(z)
        values[rows] = unwrap(values[rows])
        block = z[phase_map.u_slice].reshape(values.shape, order="F")
        block[rows] = values[rows] / phase_map.u_scale[rows, None]
        z[phase_map.u_slice] = block.ravel(order="F")
    result.z = z
