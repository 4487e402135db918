"""Kinks of the model's functions of the states: where they cross zero along a solution.

``fmax(a, b)``, ``fmin(a, b)``, ``abs(a)``, ``sign(a)`` and ``if_else(a >= b, ...)`` kink (or
jump) where their argument (``a - b``, or ``a``) is zero. In a dynamic equation, a path
constraint or an integrand, an argument that is a function of the states (and time) crosses
zero at a time the solution decides, and a polynomial cannot follow the kink inside an
interval: the collocation equations at the nodes either side see different branches, and
IPOPT cycles as the nodes near the kink change sides (measured on
``derivative(x) == u - 2 * fmax(x, 0)``: ITERATION_LIMIT on every mesh). The refinement puts a
free boundary at each crossing, with the argument held at zero there (``Mesh.kink_pins``), as
it does for the switches of controls (:mod:`judo.interesso.switching.switch_mesh`): each interval
then
holds one branch, and the NLP is smooth.

An argument that involves a control is not a kink of the states: the control's own switches
are found by :mod:`judo.interesso.switching.switches`.

>>> from judo import DynModel, derivative, fmax
>>> from judo.interesso import Optimizer
>>> from judo.interesso.switching.kinks import kink_arguments
>>> dop = DynModel(Optimizer)
>>> t = dop.phase("t")
>>> x = dop.variable("x", defined_on=t); u = dop.variable("u", defined_on=t)
>>> _ = dop.constraint(derivative(x) == u - 2 * fmax(x, 0))
>>> [(str(a.expression), a.function) for a in kink_arguments(dop.problem, 0)]
[('x', 'fmax(x, 0.0)')]
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from judo.interface.calls import BinaryFunction, IfElse
from judo.interface.evaluate import evaluate
from judo.interface.expressions import Constant, Expression, PhaseTime, Unary, VariableRef, walk
from judo.interface.problem import ConstraintKind, Problem
from judo.interface.switches import KinkSource, Switch, SwitchKind

__all__ = [
    "ZERO",
    "KinkArgument",
    "argument_values",
    "crossings",
    "kink_arguments",
    "node_trajectory",
]


@dataclass(frozen=True)
class KinkArgument:
    """The argument of a kink of a phase's functions, zero at the kink, and the kinked
    function's text (for messages).

    >>> from judo.interesso.switching.kinks import KinkArgument
    >>> from judo.interface.expressions import VariableRef
    >>> KinkArgument(VariableRef(0, "x", phase=0), "abs(x)").function
    'abs(x)'
    """

    expression: Expression
    function: str


def kink_arguments(problem: Problem, phase: int) -> list[KinkArgument]:
    """The distinct arguments of the kinks in a phase's dynamic equations, path constraints
    and integrands that are functions of its states (or its time) and of no control, in the
    order they are met; their positions are the ``KinkSource.position`` of crossings and the
    arguments of ``Mesh.kink_pins``.

    >>> from judo import DynModel, derivative, if_else
    >>> from judo.interesso import Optimizer
    >>> from judo.interesso.switching.kinks import kink_arguments
    >>> dop = DynModel(Optimizer)
    >>> t = dop.phase("t")
    >>> x = dop.variable("x", defined_on=t); u = dop.variable("u", defined_on=t)
    >>> _ = dop.constraint(derivative(x) == if_else(x >= 1, -x, u) + abs(u))  # abs(u): u's
    >>> [str(a.expression) for a in kink_arguments(dop.problem, 0)]
    ['x - 1.0']
    """
    states = set(problem.states(phase))
    controls = set(problem.controls(phase))
    found: dict[str, KinkArgument] = {}
    for source in _sources(problem, phase):
        for node in walk(source):
            argument = _argument(node)
            if argument is None:
                continue
            leaves = list(walk(argument))
            indices = {leaf.index for leaf in leaves if isinstance(leaf, VariableRef)}
            timed = any(isinstance(leaf, PhaseTime) for leaf in leaves)
            if indices & controls or not (indices & states or timed):
                continue
            found.setdefault(str(argument), KinkArgument(argument, str(node)))
    return list(found.values())


def _sources(problem: Problem, phase: int) -> Iterator[Expression]:
    """The phase's dynamic equations' right-hand sides, path constraints and integrands."""
    from judo.interesso.compilation.compile import collect_integrals  # compile imports CasADi

    for index in problem.states(phase):
        yield problem.dynamics[index].rhs
    for constraint in problem.constraints:
        if constraint.kind is ConstraintKind.PATH and constraint.phase == phase:
            yield constraint.function
    for node in collect_integrals(problem):
        if node.phase == phase:
            yield node.argument


def _argument(node: Expression) -> Expression | None:
    """The argument that is zero at ``node``'s kink, or None: not a kinked function."""
    if isinstance(node, BinaryFunction) and node.function in ("fmin", "fmax"):
        return _difference(node.left, node.right)
    if isinstance(node, Unary) and node.function in ("abs", "sign"):
        return node.argument
    if isinstance(node, IfElse):
        return _difference(node.condition.lhs, node.condition.rhs)
    return None


def _difference(left: Expression, right: Expression) -> Expression:
    """``left - right``, or ``left`` where ``right`` is the constant 0."""
    if isinstance(right, Constant) and right.value == 0:
        return left
    return left - right


# A node's argument within this of the largest along the phase is taken as zero: on the kink
# (a pinned boundary, or an arc along it), not on either side.
ZERO = 1e-6


def crossings(problem: Problem, solution) -> list[Switch]:  # noqa: ANN001
    """Where each kink argument of each phase (:func:`kink_arguments`) crosses zero along a
    solved problem's states (interesso's ``Solution``, whose trajectories are polynomials on
    nodes): between two nodes of opposite signs (or at a node at zero between them), at the
    root of the argument on the solution's polynomials. An argument that stays at zero over
    more than one node (an arc along the kink) has no crossing there.

    >>> from judo.interesso.switching.kinks import crossings
    >>> crossings.__name__
    'crossings'
    """
    found: list[Switch] = []
    for phase in range(len(problem.phases)):
        arguments = kink_arguments(problem, phase)
        trajectory = node_trajectory(problem, solution, phase)
        if not arguments or trajectory is None:
            continue
        supports = trajectory.supports
        times = np.concatenate([supports[0]] + [np.asarray(s)[1:] for s in supports[1:]])
        times = np.unique(times)
        t0, tf = solution.phase_initial[phase], solution.phase_final[phase]
        for position, argument in enumerate(arguments):
            values = argument_values(argument.expression, solution, times)
            if values is None:
                continue
            source = KinkSource(position, str(argument.expression), argument.function)
            for time, before, after, width in _roots(argument.expression, solution, times, values):
                if t0 < time < tf:
                    found.append(
                        Switch(time, source, SwitchKind.CROSSING, before, after, phase, width)
                    )
    return found


def _roots(
    expression: Expression,
    solution,
    times: np.ndarray,
    values: np.ndarray,  # noqa: ANN001
) -> Iterator[tuple[float, float, float, float]]:
    """``(time, sign before, sign after, width)`` of each crossing of zero by ``values`` at
    ``times``."""
    scale = float(np.max(np.abs(values)))
    if not scale > 0:
        return
    signs = np.where(np.abs(values) > ZERO * scale, np.sign(values), 0.0)
    significant = np.flatnonzero(signs)
    for i, j in zip(significant, significant[1:]):
        if signs[i] == signs[j] or j - i > 2:
            continue
        if j - i == 2:  # one node at zero between: the kink is there (a pinned boundary)
            time = float(times[i + 1])
        else:
            time = _root(
                lambda t: argument_values(expression, solution, np.array([t])), times[i], times[j]
            )
        if math.isfinite(time):
            yield time, float(signs[i]), float(signs[j]), float(times[j] - times[i])


def _root(function: Callable[[float], np.ndarray | None], left: float, right: float) -> float:
    """The root of ``function`` between ``left`` and ``right`` (of opposite signs), else NaN."""

    def scalar(t: float) -> float:
        value = function(t)
        return math.nan if value is None else float(value[0])

    try:
        return float(brentq(scalar, float(left), float(right), xtol=1e-14, rtol=1e-14))
    except ValueError:
        return math.nan


def node_trajectory(problem: Problem, solution, phase: int):  # noqa: ANN001, ANN201
    """The phase's first state's trajectory, if it is a polynomial on nodes (its ``supports``
    and ``edges`` are the phase's grid), else None.

    >>> from types import SimpleNamespace
    >>> from judo.interesso.switching.kinks import node_trajectory
    >>> node_trajectory(SimpleNamespace(states=lambda phase: []), None, 0) is None
    True
    """
    states = problem.states(phase)
    trajectory = solution.trajectories.get(states[0]) if states else None
    return trajectory if hasattr(trajectory, "supports") else None


def argument_values(expression: Expression, solution, times: np.ndarray) -> np.ndarray | None:  # noqa: ANN001
    """``expression`` (a kink's argument) on a solution at ``times`` (None where it cannot be
    evaluated there).

    >>> import numpy as np
    >>> from types import SimpleNamespace
    >>> from judo.interesso.switching.kinks import argument_values
    >>> from judo.interface.expressions import VariableRef
    >>> solution = SimpleNamespace(trajectories={0: lambda t: t - 1.0}, static_values={},
    ...                            phase_initial=[0.0], phase_final=[2.0])
    >>> argument_values(VariableRef(0, "x", phase=0), solution, np.array([0.5, 1.5])).tolist()
    [-0.5, 0.5]
    """

    def variable(index: int) -> object:
        if index in solution.trajectories:
            return solution.trajectories[index]
        return solution.static_values[index]

    def span(phase: int) -> tuple[float, float]:
        return solution.phase_initial[phase], solution.phase_final[phase]

    try:
        values = np.broadcast_to(
            np.asarray(evaluate(expression, variable, times, span), dtype=float), times.shape
        )
    except (KeyError, IndexError, TypeError, ValueError):
        return None
    return values if np.all(np.isfinite(values)) else None
