"""Compile judo expression trees into CasADi functions, once per model function.

A phase's dynamics, path constraints and integrands become one CasADi ``Function`` of the
node values ``(x, u, t, p)``, which the transcription maps over all nodes; the objective and the
boundary constraints become one ``Function`` of the phases' boundary values, the static
variables and the integrals. Named expressions are compiled once and shared.

One expression tree becomes a CasADi expression by
:func:`~judo.interesso.compilation.expressions.to_casadi`.

>>> from judo.interesso.compilation.compile import function_name
>>> function_name("phase", "stage 1", 1)
'phase_1'
"""

from __future__ import annotations

import dataclasses
import threading
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeVar

import casadi

from judo.interesso.compilation.expressions import to_casadi
from judo.interface.expressions import (
    At,
    Expression,
    Final,
    Initial,
    Integral,
    PhaseTime,
    VariableRef,
    walk,
)
from judo.interface.problem import ConstraintKind, Problem, at_fraction

__all__ = [
    "BoundaryFunctions",
    "PhaseFunctions",
    "at_points",
    "compile_boundary",
    "compile_kinks",
    "compile_phase",
    "function_name",
]


class _Leaves:
    """Symbols for the leaves of a phase: variable references and the phase's time."""

    def __init__(
        self, problem: Problem, phase: int, x: casadi.SX, u: casadi.SX, t: casadi.SX, p: casadi.SX
    ) -> None:
        self.by_variable: dict[int, casadi.SX] = {}
        for row, index in enumerate(problem.states(phase)):
            self.by_variable[index] = x[row]
        for row, index in enumerate(problem.controls(phase)):
            self.by_variable[index] = u[row]
        for row, index in enumerate(problem.statics()):
            self.by_variable[index] = p[row]
        self.phase = phase
        self.time = t
        self.ids: dict[int, casadi.SX] = {}

    def register(self, expression: Expression) -> None:
        """Map every leaf of ``expression`` (outside boundary operators) to its symbol."""
        for node in walk(expression):
            if isinstance(node, VariableRef) and node.index in self.by_variable:
                self.ids[id(node)] = self.by_variable[node.index]
            elif isinstance(node, PhaseTime) and node.index == self.phase:
                self.ids[id(node)] = self.time


@dataclass
class PhaseFunctions:
    """The compiled functions of one phase, all in one CasADi function of ``(x, u, t, p)``.

    ``function`` returns ``(dynamics, path, integrands)``: the state derivatives in the order of
    ``problem.states(phase)``, the path constraint functions in the order of ``path``, and the
    integrands of the problem's integrals over this phase in the order of ``integrals``.

    >>> from judo.interesso.compilation.compile import compile_phase
    >>> from judo.interface import Problem
    >>> problem = Problem(); _ = problem.add_phase("t"); x = problem.add_variable("x", phase=0)
    >>> problem.add_dynamics(x, -x); functions = compile_phase(problem, 0, [])
    >>> functions.function.name(), functions.function.name_out(), functions.path
    ('phase_t', ['dynamics', 'path', 'integrands'], [])
    """

    function: casadi.Function
    path: list[int]
    integrals: list[Integral]
    packed: casadi.Function | None = None

    def mapped(self, nodes: int) -> casadi.Function:
        """``function`` mapped over ``nodes`` nodes, on the packed signature: one input, the
        rows ``(x, u, t, p)`` stacked, and one output, the rows ``(dynamics, path,
        integrands)`` stacked (a column per node).

        The same expressions as ``function``'s; with one input and one output, CasADi's
        derivatives of the NLP graph create calls of far fewer arguments (a forward derivative
        in k directions takes ``2 + k`` of them instead of ``7 + 4 k``), and their creation
        checks each argument against the others.

        >>> import numpy as np
        >>> from judo.interesso.compilation.compile import compile_phase
        >>> from judo.interface import Problem
        >>> problem = Problem(); _ = problem.add_phase("t"); x = problem.add_variable("x", 0)
        >>> problem.add_dynamics(x, -x); functions = compile_phase(problem, 0, [])
        >>> print(functions.mapped(2)(np.array([[1.0, 2.0], [0.0, 0.5]])))  # rows x and t
        [[-1, -2]]
        """
        return self.packed_function().map(nodes, "serial")

    def packed_function(self) -> casadi.Function:
        """``function`` on the packed signature (see :meth:`mapped`), one node's.

        >>> from judo.interesso.compilation.compile import compile_phase
        >>> from judo.interface import Problem
        >>> problem = Problem(); _ = problem.add_phase("t"); x = problem.add_variable("x", 0)
        >>> problem.add_dynamics(x, -x); functions = compile_phase(problem, 0, [])
        >>> print(functions.packed_function()([2.0, 0.0]))
        -2
        """
        return self.packed if self.packed is not None else _packed(self.function)


def _symbols(problem: Problem, phase: int) -> tuple[casadi.SX, ...]:
    x = casadi.SX.sym("x", len(problem.states(phase)))
    u = casadi.SX.sym("u", len(problem.controls(phase)))
    t = casadi.SX.sym("t")
    p = casadi.SX.sym("p", len(problem.statics()))
    return x, u, t, p


def compile_phase(problem: Problem, phase: int, integrals: list[Integral]) -> PhaseFunctions:
    """Compile the dynamics, path constraints and integrands of one phase.

    A refinement transcribes the same problem on every mesh; the functions compiled from the
    same expressions are kept and given again (see :data:`_PHASES`).

    >>> from judo.interesso.compilation.compile import compile_phase
    >>> from judo.interface import Problem
    >>> problem = Problem(); _ = problem.add_phase("t"); x = problem.add_variable("x", phase=0)
    >>> problem.add_dynamics(x, -x); functions = compile_phase(problem, 0, [])
    >>> float(functions.function(2.0, [], 0.0, [])[0])  # dx/dt = -x at x = 2
    -2.0
    >>> compile_phase(problem, 0, []).function is functions.function  # compiled once
    True
    """
    states, controls = problem.states(phase), problem.controls(phase)
    path = [
        position
        for position, constraint in enumerate(problem.constraints)
        if constraint.kind is ConstraintKind.PATH and constraint.phase == phase
    ]
    own = [node for node in integrals if node.phase == phase]
    sources = (
        *(problem.dynamics[index].rhs for index in states),
        *(problem.constraints[position].function for position in path),
        *own,
    )
    key = (
        phase,
        problem.phases[phase].name,
        tuple(states),
        tuple(controls),
        tuple(problem.statics()),
        tuple(path),
        len(own),
        tuple(id(source) for source in sources),
    )

    def make() -> tuple[tuple[Any, ...], casadi.Function, casadi.Function]:
        function = _phase_function(problem, phase, sources, len(states), own)
        return sources, function, _packed(function)

    kept = _kept(_PHASES, key, make)
    return PhaseFunctions(kept[1], path, own, kept[2])


def _phase_function(
    problem: Problem, phase: int, sources: tuple[Any, ...], states: int, own: list[Integral]
) -> casadi.Function:
    """The phase's function of ``(x, u, t, p)``: ``sources`` are its ``states`` dynamic
    equations' right-hand sides, its path constraints' functions and its integrals ``own``."""
    x, u, t, p = _symbols(problem, phase)
    leaves = _Leaves(problem, phase, x, u, t, p)
    memo: dict[int, casadi.SX] = {}

    def compiled(expression: Expression) -> casadi.SX:
        leaves.register(expression)
        return to_casadi(expression, leaves.ids.get, memo)

    dynamics = [compiled(expression) for expression in sources[:states]]
    path = [compiled(function) for function in sources[states : len(sources) - len(own)]]
    integrands = [compiled(node.argument) for node in own]
    return casadi.Function(
        function_name("phase", problem.phases[phase].name, phase),
        [x, u, t, p],
        [casadi.vertcat(*dynamics), casadi.vertcat(*path), casadi.vertcat(*integrands)],
        ["x", "u", "t", "p"],
        ["dynamics", "path", "integrands"],
    )


def _packed(function: casadi.Function) -> casadi.Function:
    """``function`` on one input, its inputs stacked, and one output, its outputs stacked (see
    :meth:`PhaseFunctions.mapped`); the same SX expressions."""
    stacked = casadi.SX.sym("v", sum(function.numel_in(k) for k in range(function.n_in())))
    parts, start = [], 0
    for k in range(function.n_in()):
        parts.append(stacked[start : start + function.numel_in(k)])
        start += function.numel_in(k)
    outputs = function.call(parts)
    return casadi.Function(f"{function.name()}_packed", [stacked], [casadi.vertcat(*outputs)])


def compile_kinks(problem: Problem, phase: int, arguments: list[Expression]) -> casadi.Function:
    """The kink arguments of a phase (:func:`judo.interesso.switching.kinks.kink_arguments`) as one
    CasADi function of ``(x, t, p)``, the arguments in their order.

    >>> from judo.interesso.compilation.compile import compile_kinks
    >>> from judo.interface import Problem
    >>> problem = Problem(); _ = problem.add_phase("t"); x = problem.add_variable("x", phase=0)
    >>> problem.add_dynamics(x, -x)  # x is a state
    >>> float(compile_kinks(problem, 0, [x - 1])(3.0, 0.0, []))
    2.0
    """
    x, u, t, p = _symbols(problem, phase)
    leaves = _Leaves(problem, phase, x, u, t, p)
    memo: dict[int, casadi.SX] = {}
    values = []
    for expression in arguments:
        leaves.register(expression)
        values.append(to_casadi(expression, leaves.ids.get, memo))
    return casadi.Function(
        function_name("kinks", problem.phases[phase].name, phase),
        [x, t, p],
        [casadi.vertcat(*values)],
        ["x", "t", "p"],
        ["arguments"],
    )


# The phase functions compiled last, by what they were compiled from: the phase, its
# variables' indices, its path constraints' positions and the identities of its expressions
# (judo's expression trees are immutable). Each entry keeps those expressions alive, so that
# no identity in a key is reused by another object. Measured (issue 28): compiling was about
# a third of a transcription of the shuttle, which a refinement repeats on every mesh.
_PHASES: OrderedDict[tuple[Any, ...], tuple[tuple[Any, ...], casadi.Function, casadi.Function]] = (
    OrderedDict()
)
_PHASES_KEPT = 16
# The boundary functions kept, in the same way: by the phases' variables, the boundary
# constraints' positions, the integrals' count, the x.at(...) terms' fractions and the
# identities of the expressions (kept alive with the entry).
_BOUNDARIES: OrderedDict[tuple[Any, ...], tuple[tuple[Any, ...], casadi.Function]] = OrderedDict()
_PHASES_LOCK = threading.Lock()  # solves may run in threads (judo.batch)


_Kept = TypeVar("_Kept")


def _kept(
    cache: OrderedDict[tuple[Any, ...], _Kept], key: tuple[Any, ...], make: Callable[[], _Kept]
) -> _Kept:
    """``cache[key]``, made by ``make()`` if absent; the ``_PHASES_KEPT`` most recently used
    entries are kept (``_PHASES`` and ``_BOUNDARIES``)."""
    with _PHASES_LOCK:
        kept = cache.get(key)
        if kept is not None:
            cache.move_to_end(key)
            return kept
    kept = make()  # outside the lock: building a CasADi function takes a while
    with _PHASES_LOCK:
        cache[key] = kept
        while len(cache) > _PHASES_KEPT:
            cache.popitem(last=False)
    return kept


def function_name(prefix: str, name: str, index: int) -> str:
    """A CasADi function name for the user's object ``name`` (``index`` of its kind).

    CasADi accepts only a letter followed by letters, digits and single underscores; a user's
    name may be any string (``"stage 1"``, ``"τ"``, ``"t__1"``), so a name CasADi would refuse
    is replaced by the object's index. Messages and summaries keep the user's name.

    >>> from judo.interesso.compilation.compile import function_name
    >>> function_name("phase", "burn", 0), function_name("phase", "stage 1", 1)
    ('phase_burn', 'phase_1')
    """
    candidate = f"{prefix}_{name}"
    # The words between single underscores, each ASCII letters and digits, the first starting
    # with a letter: the pattern [A-Za-z][A-Za-z0-9]*(_[A-Za-z0-9]+)*, read without compiling a
    # regular expression (its compilation was 0.27 ms of a process's first solve).
    words = candidate.split("_")
    if candidate.isascii() and candidate[:1].isalpha() and all(w.isalnum() for w in words):
        return candidate
    return f"{prefix}_{index}"


@dataclass
class BoundaryFunctions:
    """The objective and boundary constraints, as one CasADi function.

    Its inputs are, for each phase in order, ``x0, xf, u0, uf, t0, tf``, then for each of the
    phase's times of ``x.at(...)`` terms (``points[phase]``, fractions of the phase's span, in
    order) the states, controls and time there, then the static variables ``p`` and the
    integrals ``I`` (in the order of ``integrals``); its outputs the objective and the
    boundary constraint functions (in the order of ``constraints``).

    >>> from judo.interesso.compilation.compile import compile_boundary
    >>> from judo.interface import Problem
    >>> problem = Problem(); _ = problem.add_phase("t"); _ = problem.add_variable("x", phase=0)
    >>> compile_boundary(problem, []).function.name_in()
    ['x0_0', 'xf_0', 'u0_0', 'uf_0', 't0_0', 'tf_0', 'p', 'I']
    """

    function: casadi.Function
    constraints: list[int]
    integrals: list[Integral]
    points: dict[int, tuple[float, ...]] = dataclasses.field(default_factory=dict)


def collect_integrals(problem: Problem) -> list[Integral]:
    """Every distinct ``integral(...)`` node of the objective and the boundary constraints.

    >>> from judo.interesso.compilation.compile import collect_integrals
    >>> from judo.interface import Integral, Problem
    >>> from judo.interface.problem import Objective, ObjectiveSense
    >>> problem = Problem(); _ = problem.add_phase("t"); x = problem.add_variable("x", phase=0)
    >>> problem.objective = Objective(ObjectiveSense.MIN, Integral(x * x, 0))
    >>> collect_integrals(problem)
    [<judo expression integral(x * x)>]
    """
    roots = [problem.objective.function] + [
        c.function for c in problem.constraints if c.kind is ConstraintKind.BOUNDARY
    ]
    found: dict[int, Integral] = {}
    for root in roots:
        for node in walk(root):
            if isinstance(node, Integral):
                found.setdefault(id(node), node)
    return list(found.values())


def at_points(problem: Problem) -> dict[int, tuple[float, ...]]:
    """The times of the ``x.at(...)`` terms of the objective and the boundary constraints, by
    phase: sorted fractions of each phase's span (:func:`~judo.interface.at_fraction`).

    >>> from judo.interesso.compilation.compile import at_points
    >>> from judo.interface import At, Constant, Problem
    >>> from judo.interface.problem import Objective, ObjectiveSense
    >>> from judo.interface.sets import EqualTo
    >>> problem = Problem(); _ = problem.add_phase("t", EqualTo(0.0), EqualTo(2.0))
    >>> x = problem.add_variable("x", phase=0)
    >>> problem.objective = Objective(ObjectiveSense.MIN, At(x, 0, Constant(0.5)) ** 2)
    >>> at_points(problem)
    {0: (0.25,)}
    """
    return _points_of(_at_fractions(problem))


def _points_of(fractions: dict[int, tuple[int, float]]) -> dict[int, tuple[float, ...]]:
    """The distinct fractions of :func:`_at_fractions`, sorted, by phase."""
    points: dict[int, set[float]] = {}
    for phase, fraction in fractions.values():
        points.setdefault(phase, set()).add(fraction)
    return {phase: tuple(sorted(found)) for phase, found in sorted(points.items())}


def _at_fractions(problem: Problem) -> dict[int, tuple[int, float]]:
    """Each ``x.at(...)`` node of the objective and the boundary constraints, by id: its phase
    and the fraction of the phase's span its time is at."""
    roots = [problem.objective.function] + [
        c.function for c in problem.constraints if c.kind is ConstraintKind.BOUNDARY
    ]
    return {
        id(node): (node.phase, at_fraction(problem, node))
        for root in roots
        for node in walk(root)
        if isinstance(node, At)
    }


def compile_boundary(problem: Problem, integrals: list[Integral]) -> BoundaryFunctions:
    """Compile the objective and the boundary constraints.

    >>> from judo.interesso.compilation.compile import collect_integrals, compile_boundary
    >>> from judo.interface import Final, Integral, Problem
    >>> from judo.interface.problem import Objective, ObjectiveSense
    >>> problem = Problem(); _ = problem.add_phase("t"); x = problem.add_variable("x", phase=0)
    >>> problem.objective = Objective(ObjectiveSense.MIN, Integral(x * x, 0) + Final(x, 0))
    >>> compile_boundary(problem, collect_integrals(problem)).function.name_out()
    ['objective', 'constraints']

    A refinement transcribes the same problem on every mesh; the function compiled from the
    same expressions is kept and given again (see :data:`_BOUNDARIES`).
    """
    fractions = _at_fractions(problem)
    positions = [k for k, c in enumerate(problem.constraints) if c.kind is ConstraintKind.BOUNDARY]
    sources = (
        problem.objective.function,
        *(problem.constraints[k].function for k in positions),
        *integrals,
    )
    key = (
        tuple(
            (tuple(problem.states(k)), tuple(problem.controls(k)))
            for k in range(len(problem.phases))
        ),
        tuple(problem.statics()),
        tuple(positions),
        len(integrals),
        tuple(sorted(fractions.items())),
        tuple(id(source) for source in sources),
    )
    kept = _kept(
        _BOUNDARIES,
        key,
        lambda: (sources, _boundary_function(problem, integrals, fractions, positions)),
    )
    return BoundaryFunctions(kept[1], positions, list(integrals), _points_of(fractions))


def _boundary_function(
    problem: Problem,
    integrals: list[Integral],
    fractions: dict[int, tuple[int, float]],
    positions: list[int],
) -> casadi.Function:
    """The function of :func:`compile_boundary`: the objective and the boundary constraints
    at ``positions``, of the phases' boundary values, the statics and the ``integrals``."""
    p = casadi.SX.sym("p", len(problem.statics()))
    integral_symbols = casadi.SX.sym("I", len(integrals))
    integral_by_id = {id(node): integral_symbols[k] for k, node in enumerate(integrals)}
    inputs: list[casadi.SX] = []
    names: list[str] = []
    ends: dict[tuple[int, object], tuple[_Leaves, dict[int, casadi.SX]]] = {}
    points = _points_of(fractions)
    for phase in range(len(problem.phases)):
        x0, u0, t0, _ = _symbols(problem, phase)
        xf, uf, tf, _ = _symbols(problem, phase)
        inputs += [x0, xf, u0, uf, t0, tf]
        names += [f"{label}_{phase}" for label in ("x0", "xf", "u0", "uf", "t0", "tf")]
        ends[(phase, "initial")] = (_Leaves(problem, phase, x0, u0, t0, p), {})
        ends[(phase, "final")] = (_Leaves(problem, phase, xf, uf, tf, p), {})
        for k, fraction in enumerate(points.get(phase, ())):
            xs, us, ts, _ = _symbols(problem, phase)
            inputs += [xs, us, ts]
            names += [f"{label}{k}_{phase}" for label in ("xa", "ua", "ta")]
            ends[(phase, fraction)] = (_Leaves(problem, phase, xs, us, ts, p), {})
    static_leaves = _Leaves(problem, -1, casadi.SX(), casadi.SX(), casadi.SX(), p)
    memo: dict[int, casadi.SX] = {}

    def boundary(node: Expression) -> casadi.SX:
        if isinstance(node, Integral):
            return integral_by_id[id(node)]
        if isinstance(node, At):
            leaves, end_memo = ends[fractions[id(node)]]
        else:
            assert isinstance(node, (Initial, Final))
            end = "initial" if isinstance(node, Initial) else "final"
            leaves, end_memo = ends[(node.phase, end)]
        leaves.register(node.argument)
        return to_casadi(node.argument, leaves.ids.get, end_memo)

    def compiled(expression: Expression) -> casadi.SX:
        static_leaves.register(expression)
        return to_casadi(expression, static_leaves.ids.get, memo, boundary)

    objective = compiled(problem.objective.function)
    values = [compiled(problem.constraints[k].function) for k in positions]
    return casadi.Function(
        "boundary",
        [*inputs, p, integral_symbols],
        [objective, casadi.vertcat(*values)],
        [*names, "p", "I"],
        ["objective", "constraints"],
    )
