"""A phase's dynamics compiled to plain Python and numpy code, for the re-simulation.

>>> import numpy as np
>>> from judo.model._verify_compile import _compile
>>> from judo import DynModel, derivative, final, initial
>>> from judo.interface.testing import MockOptimizer
>>> model = DynModel(MockOptimizer); t = model.phase("t")
>>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
>>> x = model.variable("x", defined_on=t, start=1.0); _ = model.constraint(derivative(x) == -x)
>>> model.optimize()
>>> rhs = _compile(model.problem, model.solution, 0, [x.index], [])
>>> float(rhs.vector(np.zeros(1), np.full((1, 1), 2.0), np.zeros((0, 1)))[0, 0])
-2.0
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from judo.interface.calls import BinaryFunction, IfElse, Lookup
from judo.interface.elementary import FUNCTIONS, OPERATORS
from judo.interface.errors import UnsupportedError
from judo.interface.evaluate import evaluate
from judo.interface.expressions import (
    At,
    Binary,
    Constant,
    Derivative,
    Expression,
    Final,
    Initial,
    Integral,
    NamedRef,
    PhaseTime,
    Unary,
    VariableRef,
)
from judo.interface.fold import Handler, fold
from judo.interface.problem import Problem
from judo.interface.solution import Solution

if TYPE_CHECKING:
    from judo.model._verify_series import _Series

__all__ = ["_NotFinite", "_RightHandSide", "_compile"]


class _NotFinite(Exception):
    """Raised inside the right-hand side to stop the integration at a NaN or infinity."""

    def __init__(self, time: float, state: str) -> None:
        super().__init__(time, state)
        self.time, self.state = time, state


class _RightHandSide:
    """A phase's dynamics compiled to Python source, once for floats and once for arrays.

    Walking the expression trees at every call is what made the re-simulation slow; the
    generated functions compute each node once, in order, with shared subexpressions (named
    expressions) kept in local variables. The float version uses :mod:`math`, which raises
    where numpy returns NaN, so its exceptions mean "not finite".
    """

    def __init__(self, scalar: Callable[..., tuple], vector: Callable[..., tuple]) -> None:
        self._scalar, self._vector = scalar, vector

    def vector(self, t: np.ndarray, states: np.ndarray, controls: np.ndarray) -> np.ndarray:
        """The derivatives (states x intervals) at times ``t`` (one per interval)."""
        with np.errstate(all="ignore"):
            values = self._vector(t, states, controls)
        out = np.empty((len(values),) + t.shape)
        for i, value in enumerate(values):
            out[i] = value  # a constant right-hand side is broadcast
        return out

    def scalar_in_interval(
        self,
        references: _Series,
        controls: _Series,
        k: int,
        start: float,
        step: float,
        end: float,
        names: list[str],
    ) -> Callable[[float, np.ndarray], np.ndarray]:
        """``(tau, e) -> de/dtau`` on interval ``k`` of length ``step``, for ``solve_ivp``."""
        scalar, at = self._scalar, controls.scalar(k, references)

        def f(tau: float, e: np.ndarray) -> np.ndarray:
            t = min(start + step * tau, end)
            reference, slope, inputs = at(tau, t)
            state = [p + d for p, d in zip(reference, e.tolist())]
            try:
                values = scalar(t, state, inputs)
                # The sum is finite if every value is (an overflowing sum is checked below).
                finite = math.isfinite(sum(values))
            except (ArithmeticError, ValueError, TypeError):
                finite = False
            if not finite:
                # The array version gives NaN where the float one raised: it says which state.
                values = self.vector(  # type: ignore[assignment]
                    np.array([t]),
                    np.array(state)[:, None],
                    np.array(inputs, dtype=float).reshape(-1, 1),
                )[:, 0]
                bad = [name for name, v in zip(names, values) if not math.isfinite(v)]
                if bad:
                    raise _NotFinite(t, bad[0])
            return np.array([step * v - s for v, s in zip(values, slope)])

        return f


def _compile(
    problem: Problem, solution: Solution, phase: int, states: list[int], controls: list[int]
) -> _RightHandSide:
    """The right-hand sides of ``states`` as generated functions ``(t, y, u) -> tuple``."""
    functions = []
    for scalar in (True, False):
        source = _Source(problem, solution, phase, states, controls, scalar)
        results = [
            fold(problem.dynamics[index].rhs, source.handlers, source.memo, _STOP)
            for index in states
        ]
        body = "\n".join(source.lines)
        text = f"def f(t, y, u):\n{body}\n    return ({', '.join(results)},)\n"
        namespace = source.namespace()
        exec(compile(text, f"<judo verify {problem.phases[phase].name}>", "exec"), namespace)
        functions.append(namespace["f"])
    return _RightHandSide(*functions)


# A boundary value is a number for the integration: the solution's, read by the evaluator.
_STOP = (Initial, Final, At, Integral, Derivative)


class _Source:
    """The lines of one generated function (``scalar``: floats through :mod:`math`, else numpy
    arrays), each node once, as a fold over the right-hand sides (see ``handlers``)."""

    def __init__(
        self,
        problem: Problem,
        solution: Solution,
        phase: int,
        states: list[int],
        controls: list[int],
        scalar: bool,
    ) -> None:
        self.problem, self.solution, self.phase, self.scalar = problem, solution, phase, scalar
        self.position = {index: f"y[{k}]" for k, index in enumerate(states)}
        self.position.update({index: f"u[{k}]" for k, index in enumerate(controls)})
        self.prefix = "m" if scalar else "n"
        self.lines: list[str] = []
        self.memo: dict[int, str] = {}
        self.constants: list[float] = []
        self.tables: list[Callable[..., Any]] = []
        self.handlers: dict[type, Handler] = {
            Constant: lambda node, _: repr(float(node.value)),
            VariableRef: self._variable,
            PhaseTime: lambda node, _: "t",
            NamedRef: lambda node, values: values[0],
            Unary: lambda node, values: self._line(self._unary(node.function, values[0])),
            Binary: lambda node, values: self._line(self._binary(node.operator, *values)),
            BinaryFunction: lambda node, values: self._line(
                f"{self.prefix}_{node.function}({values[0]}, {values[1]})"
            ),
            IfElse: lambda node, values: self._line(_if_else_text(node, values, scalar)),
            Lookup: self._lookup,
            Initial: self._boundary_value,
            Final: self._boundary_value,
            At: self._boundary_value,
            Integral: self._refused,
            Derivative: self._refused,
        }

    def namespace(self) -> dict[str, Any]:
        """The globals of the generated function: the registry's functions, by prefix."""
        implementation = "math" if self.scalar else "numpy"
        namespace: dict[str, Any] = {"np": np, "c": self.constants, "tables": self.tables}
        for name, function in FUNCTIONS.items():
            namespace[f"{self.prefix}_{name}"] = getattr(function, implementation)
        for operator in OPERATORS.values():
            namespace[f"{self.prefix}_{operator.casadi}"] = operator.math or operator.numpy
        return namespace

    def _line(self, text: str) -> str:
        name = f"v{len(self.lines)}"
        self.lines.append(f"    {name} = {text}")
        return name

    def _unary(self, function: str, argument: str) -> str:
        prefix = FUNCTIONS[function].prefix
        return f"{prefix}({argument})" if prefix else f"{self.prefix}_{function}({argument})"

    def _binary(self, operator: str, left: str, right: str) -> str:
        spec = OPERATORS[operator]
        if self.scalar and spec.math is not None:  # math.pow raises where ** gives a complex
            return f"m_{spec.casadi}({left}, {right})"
        return f"({left} {operator} {right})"

    def _variable(self, node: VariableRef, _: tuple[()]) -> str:
        if not node.is_dynamic:
            return repr(float(self.solution.static_values[node.index]))
        if node.index not in self.position:
            raise UnsupportedError(
                f"verify: `{node}` of another phase in the dynamics of "
                f"phase {self.problem.phases[self.phase].name!r}"
            )
        return self.position[node.index]

    def _lookup(self, node: Lookup, values: tuple[str, ...]) -> str:
        self.tables.append(node.table.evaluate)
        return self._line(f"tables[{len(self.tables) - 1}]({', '.join(values)})")

    def _boundary_value(self, node: Expression, _: tuple[()]) -> str:
        solution = self.solution
        lookup: dict[int, object] = {**solution.trajectories, **solution.static_values}

        def span(index: int) -> tuple[float, float]:
            return solution.phase_initial[index], solution.phase_final[index]

        self.constants.append(float(evaluate(node, lookup.__getitem__, None, span)))
        return self._line(f"c[{len(self.constants) - 1}]")

    def _refused(self, node: Expression, _: tuple[()]) -> str:
        raise UnsupportedError(f"verify: `{node}` cannot be re-simulated")


def _if_else_text(node: IfElse, values: tuple[str, ...], scalar: bool) -> str:
    """The source of an ``if_else``: its condition tested as ``lhs - rhs >= 0`` (or ``<= 0``),
    as the numpy evaluator and CasADi test it."""
    lhs, rhs, if_true, if_false = values
    holds = f"({lhs} - {rhs}) {node.condition.sense} 0"
    if scalar:
        return f"({if_true} if {holds} else {if_false})"
    return f"np.where({holds}, {if_true}, {if_false})"
