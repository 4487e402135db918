"""Reading a solved model: trajectories, values, costates and duals, as functions of an explicit
:class:`Solved` record (the problem, its solution, and the model that owns the handles).

:class:`~judo.model.dynmodel.DynModel` checks that its solution is current, builds the record
and delegates to these functions; its methods are the spelling a user writes.

>>> from judo import DynModel, final, initial
>>> from judo.interface.testing import MockOptimizer
>>> model = DynModel(MockOptimizer)
>>> t = model.phase("t")
>>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 2)
>>> x = model.variable("x", defined_on=t, start=lambda time: 1 + time)
>>> model.optimize()
>>> from judo.model.reading import Solved, dyn_value, phase_final, value
>>> solved = Solved(model.problem, model.solution, model)
>>> value(solved, final(x)), dyn_value(solved, 2 * x)(1.0), phase_final(solved, t)
(3.0, 4.0, 2.0)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from judo.interface.errors import ModelError, UnsupportedError
from judo.interface.expressions import ExpressionLike, Final, Initial, PhaseTime, as_expression
from judo.interface.problem import ConstraintKind, Problem, classify
from judo.interface.sensitivity import SolutionDerivative
from judo.interface.solution import Solution
from judo.interface.trajectory import Trajectory
from judo.model.handles import ConstraintRef, Phase, Variable, check_owned, owned_phase
from judo.model.references import constraint_position
from judo.model.results import ExpressionTrajectory, value_of
from judo.model.vectors import ArrayTrajectory, is_array, map_elements

__all__ = [
    "Solved",
    "dual",
    "dyn_dual",
    "dyn_value",
    "phase_final",
    "phase_initial",
    "sensitivity",
    "value",
    "value_sensitivity",
]


@dataclass(frozen=True)
class Solved:
    """A model's problem and the solution of its last solve, read together.

    ``owner`` is the model the handles must belong to (``handle.model is owner``), so that a
    variable of one model is not read in another's solution.

    >>> from judo import DynModel
    >>> from judo.interface.testing import MockOptimizer
    >>> from judo.model.reading import Solved, value
    >>> model = DynModel(MockOptimizer); p = model.variable("p", start=2.0); model.optimize()
    >>> value(Solved(model.problem, model.solution, model), p + 1)
    3.0
    """

    problem: Problem
    solution: Solution
    owner: Any


def dyn_value(solved: Solved, expression: ExpressionLike | np.ndarray) -> Any:
    """The trajectory of a dynamic variable or expression (see ``DynModel.dyn_value``).

    >>> from judo import DynModel, final, initial
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 2)
    >>> x = model.variable("x", defined_on=t, start=lambda time: 3 * time); model.optimize()
    >>> model.dyn_value(x)(1.0)  # this function, through the model
    3.0
    """
    if is_array(expression):
        return ArrayTrajectory(map_elements(lambda e: dyn_value(solved, e), expression))  # type: ignore[arg-type]
    node = as_expression(expression)
    if isinstance(node, Variable) and node.model is solved.owner and node.is_dynamic:
        return solved.solution.trajectories[node.index]
    check_owned(node, solved.owner, "dyn_value")
    kind, phase = classify(node)
    if kind is not ConstraintKind.PATH or phase is None:
        raise ModelError(
            f"dyn_value(`{node}`): the expression is a number, not a trajectory; "
            "read it with model.value(...)"
        )
    return ExpressionTrajectory(node, solved.solution, phase)


def dyn_dual(solved: Solved, state: Variable) -> Trajectory:
    """The costate estimate of a state (see ``DynModel.dyn_dual`` for its sign and accuracy).

    >>> from judo import DynModel, derivative, final, initial, integral
    >>> from judo.interesso import Optimizer
    >>> model = DynModel(Optimizer()); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
    >>> x = model.variable("x", defined_on=t); u = model.variable("u", defined_on=t)
    >>> _ = model.constraint(derivative(x) == u); _ = model.constraint(initial(x) == 1)
    >>> model.objective("min", integral((x**2 + u**2) / 2)); model.optimize()
    >>> round(model.dyn_dual(x)(0.0), 6)  # sinh(1) / cosh(1), in closed form
    0.761594
    """
    is_state = (
        isinstance(state, Variable)
        and state.model is solved.owner
        and state.is_dynamic
        and state.index in solved.problem.dynamics
    )
    if not is_state:
        raise ModelError(
            f"dyn_dual({state!r}): expected a state of this model (a variable with a "
            "dynamic equation)"
        )
    if state.index not in solved.solution.costates:
        raise UnsupportedError(
            f"dyn_dual({state.name}): this solve has no costate estimates (a feasibility "
            "solve has no objective to price the dynamics); solve with "
            "interesso.Optimizer(method=Collocation()) or another integrated residual mode"
        )
    return solved.solution.costates[state.index]


def dual(solved: Solved, constraint: ConstraintRef | Variable | np.ndarray) -> Any:
    """The multiplier of a path or boundary constraint, or a parameter's dJ*/dp (see
    ``DynModel.dual``).

    >>> from judo import DynModel, derivative, final, initial, integral
    >>> from judo.interesso import Optimizer
    >>> model = DynModel(Optimizer()); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
    >>> x = model.variable("x", defined_on=t); u = model.variable("u", defined_on=t)
    >>> _ = model.constraint(derivative(x) == u); _ = model.constraint(initial(x) == 0)
    >>> target = model.constraint(final(x) == 1)
    >>> model.objective("min", integral(u**2 / 2)); model.optimize()
    >>> round(model.dual(target), 6)  # J*(b) = b^2 / 2, so dJ*/db = 1 = -dual
    -1.0
    """
    if is_array(constraint):
        return map_elements(lambda c: dual(solved, c), constraint)  # type: ignore[arg-type]
    if isinstance(constraint, Variable):
        return parameter_dual(solved, constraint)
    position = constraint_position(solved.problem, constraint, solved.owner, "dual")
    data = solved.problem.constraints[position]  # the solution's duals are by its key
    if data.key not in solved.solution.duals:
        raise UnsupportedError(
            f"dual({data.name}): this solve has no multiplier for it (path "
            "constraints' come from collocation only, and a feasibility solve has none); "
            "solve with interesso.Optimizer(method=Collocation())"
        )
    return solved.solution.duals[data.key]


def value(solved: Solved, expression: ExpressionLike | np.ndarray) -> Any:
    """The value of a static variable or a boundary expression (see ``DynModel.value``); of
    an array of them, an array of floats.

    >>> from judo import DynModel, final, initial
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 2)
    >>> x = model.variable("x", defined_on=t, start=lambda time: 3 * time); model.optimize()
    >>> model.value(final(x))  # this function, through the model
    6.0
    """
    if is_array(expression):
        return map_elements(lambda e: value(solved, e), expression).astype(float)  # type: ignore[arg-type]
    node = as_expression(expression)
    check_owned(node, solved.owner, "value")
    if classify(node)[0] is ConstraintKind.PATH:
        raise ModelError(
            f"value(`{node}`): the expression is a function of time; read it with "
            "model.dyn_value(...) or evaluate it at a boundary with final(...)"
        )
    return value_of(node, solved.solution)


def phase_initial(solved: Solved, phase: Phase) -> float:
    """The solved initial value of a phase's independent variable.

    >>> from judo import DynModel, final, initial
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 2)
    >>> x = model.variable("x", defined_on=t, start=lambda time: 3 * time); model.optimize()
    >>> model.phase_initial(t)  # this function, through the model
    0.0
    """
    return solved.solution.phase_initial[owned_phase(phase, solved.owner, "phase_initial").index]


def phase_final(solved: Solved, phase: Phase) -> float:
    """The solved final value of a phase's independent variable (its final time).

    >>> from judo import DynModel, final, initial
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 2)
    >>> x = model.variable("x", defined_on=t, start=lambda time: 3 * time); model.optimize()
    >>> model.phase_final(t)  # this function, through the model
    2.0
    """
    return solved.solution.phase_final[owned_phase(phase, solved.owner, "phase_final").index]


def _parameter(solved: Solved, parameter: object, where: str) -> Variable:
    """``parameter`` checked to be a parameter of the solved model (else a ModelError)."""
    if not (isinstance(parameter, Variable) and parameter.model is solved.owner):
        raise ModelError(
            f"{where}({parameter!r}): give a parameter of this model, from "
            "model.parameter(name, value)"
        )
    if not solved.problem.variables[parameter.index].parameter:
        raise ModelError(
            f"{where}({parameter.name}): {parameter.name} is a variable the solve optimises, "
            "not a parameter (the objective is stationary in it: its dual is 0); make it with "
            "model.parameter(name, value) to price it"
        )
    return parameter


def parameter_dual(solved: Solved, parameter: Variable) -> float:
    """dJ*/dp of a parameter: the derivative of the optimal objective (see ``DynModel.dual``).

    >>> from judo import DynModel, derivative, final, initial, integral
    >>> from judo.interesso import Optimizer
    >>> model = DynModel(Optimizer()); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
    >>> x = model.variable("x", defined_on=t); u = model.variable("u", defined_on=t)
    >>> p = model.parameter("p", 3.0); _ = model.constraint(initial(x) == p)
    >>> _ = model.constraint(derivative(x) == u); _ = model.constraint(final(x) == 0)
    >>> model.objective("min", integral(u**2)); model.optimize()
    >>> round(model.dual(p), 6)  # J*(p) = p^2, so dJ*/dp = 2 p
    6.0
    """
    parameter = _parameter(solved, parameter, "dual")
    duals = solved.solution.parameter_duals
    if parameter.index not in duals:
        status = solved.solution.termination_status.name
        raise UnsupportedError(
            f"dual({parameter.name}): this solve ({status}) has no multiplier for it: it is "
            "read at a local optimum of your objective alone (not after a failed solve, nor "
            "from a feasibility or penalty method's NLP, or one with judo's smoothing of a "
            "kink); solve with interesso.Optimizer(method=Collocation()) to LOCALLY_SOLVED"
        )
    return duals[parameter.index]


def _derivative(solved: Solved, parameter: Variable) -> SolutionDerivative:
    sensitivities = solved.solution.sensitivities
    if sensitivities is None:
        status = solved.solution.termination_status.name
        raise UnsupportedError(
            f"sensitivity(..., {parameter.name}): this solve ({status}) has no sensitivities: "
            "they are taken at a local optimum of your objective alone (not after a failed "
            "solve, nor from a feasibility or penalty method's NLP, or one with judo's "
            "smoothing of a kink); solve with interesso.Optimizer(method=Collocation()) to "
            "LOCALLY_SOLVED"
        )
    try:
        return sensitivities.derivative(parameter.index)
    except UnsupportedError as error:
        raise UnsupportedError(f"sensitivity(..., {parameter.name}): {error}") from error


def sensitivity(
    solved: Solved, expression: ExpressionLike | np.ndarray, parameter: Variable
) -> Any:
    """How a solved dynamic variable moves with a parameter, a trajectory (see
    ``DynModel.sensitivity``); of an array of them, an ArrayTrajectory.

    >>> from judo import DynModel, derivative, final, initial, integral
    >>> from judo.interesso import Optimizer
    >>> model = DynModel(Optimizer()); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
    >>> x = model.variable("x", defined_on=t); u = model.variable("u", defined_on=t)
    >>> p = model.parameter("p", 3.0); _ = model.constraint(initial(x) == p)
    >>> _ = model.constraint(derivative(x) == u); _ = model.constraint(final(x) == 0)
    >>> model.objective("min", integral(u**2)); model.optimize()
    >>> round(model.sensitivity(x, p)(0.25), 9), round(model.sensitivity(u, p)(0.5), 9)
    (0.75, -1.0)
    """
    derivative = _derivative(solved, _parameter(solved, parameter, "sensitivity"))
    if is_array(expression):
        parts = map_elements(lambda e: _trajectory(solved, derivative, e), expression)  # type: ignore[arg-type]
        return ArrayTrajectory(parts)
    return _trajectory(solved, derivative, expression)


def value_sensitivity(
    solved: Solved, expression: ExpressionLike | np.ndarray, parameter: Variable
) -> Any:
    """How a solved static variable, or the initial or final value of a variable or of a
    phase's time, moves with a parameter: a float (see ``DynModel.value_sensitivity``); of an
    array of them, an array.

    >>> from judo import DynModel, derivative, final, initial, integral
    >>> from judo.interesso import Optimizer
    >>> model = DynModel(Optimizer()); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
    >>> x = model.variable("x", defined_on=t); u = model.variable("u", defined_on=t)
    >>> p = model.parameter("p", 3.0); _ = model.constraint(initial(x) == p)
    >>> _ = model.constraint(derivative(x) == u); _ = model.constraint(final(x) == 0)
    >>> model.objective("min", integral(u**2)); model.optimize()
    >>> round(model.value_sensitivity(initial(x), p), 9), model.value_sensitivity(p, p)
    (1.0, 1.0)
    """
    derivative = _derivative(solved, _parameter(solved, parameter, "value_sensitivity"))
    if is_array(expression):
        parts = map_elements(lambda e: _number(solved, derivative, e), expression)  # type: ignore[arg-type]
        return parts.astype(float)
    return _number(solved, derivative, expression)


def _trajectory(solved: Solved, derivative: SolutionDerivative, expression: Any) -> Trajectory:
    node = as_expression(expression)
    check_owned(node, solved.owner, "sensitivity")
    if isinstance(node, Variable) and node.is_dynamic:
        return derivative.trajectories[node.index]
    if isinstance(node, (Variable, Initial, Final)):
        raise ModelError(
            f"sensitivity(`{node}`, ...): it is a number, not a trajectory; read it with "
            "model.value_sensitivity(...)"
        )
    raise ModelError(
        f"sensitivity(`{node}`, ...): give a dynamic variable; for an expression of "
        "variables, combine their sensitivities by the chain rule"
    )


def _number(solved: Solved, derivative: SolutionDerivative, expression: Any) -> float:
    node = as_expression(expression)
    check_owned(node, solved.owner, "value_sensitivity")
    if isinstance(node, Variable):
        if not node.is_dynamic:
            return derivative.static_values[node.index]
        raise ModelError(
            f"value_sensitivity(`{node}`, ...): {node.name} is a function of time; read it "
            f"with model.sensitivity({node.name}, ...), or at a boundary with final(...)"
        )
    if isinstance(node, (Initial, Final)):
        argument, first = node.argument, isinstance(node, Initial)
        if isinstance(argument, PhaseTime):
            return (derivative.phase_initial if first else derivative.phase_final)[argument.index]
        if isinstance(argument, Variable) and argument.is_dynamic:
            return (derivative.initial if first else derivative.final)[argument.index]
    raise ModelError(
        f"value_sensitivity(`{node}`, ...): give a static variable, or initial(...) or "
        "final(...) of a variable or of a phase; for an expression of them, combine their "
        "sensitivities by the chain rule"
    )
