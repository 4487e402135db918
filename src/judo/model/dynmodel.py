"""``DynModel``: the model a user builds, statement by statement, and solves.

The model owns its state: the problem it builds, its handles, and the solution of its last
solve with the version of the model it was solved at. What a statement means is decided in
:mod:`judo.model.statements`; reading a solution (trajectories, values, duals, verification,
tables and files) is inherited from :class:`~judo.model.solved.SolvedModel`, which reads it
through :meth:`DynModel._solved`.

>>> from judo import DynModel, initial, final, derivative, integral
>>> from judo.interface.testing import MockOptimizer
>>> model = DynModel(MockOptimizer)
>>> t = model.phase("t")
>>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
>>> x = model.variable("x", defined_on=t)
>>> u = model.variable("u", defined_on=t, lower=-1, upper=1)
>>> _ = model.constraint(derivative(x) == u)
>>> model.objective("min", integral(u**2))
>>> model.optimize()
>>> model.termination_status().name
'LOCALLY_SOLVED'
"""

from __future__ import annotations

import math
import warnings
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike

from judo.interface._misuse import stacklevel
from judo.interface.arrays import ExpressionArray
from judo.interface.errors import (
    JudoWarning,
    ModelError,
)
from judo.interface.expressions import (
    Comparison,
    Expression,
    ExpressionLike,
    as_expression,
)
from judo.interface.optimizer import AbstractOptimizer
from judo.interface.printing import describe
from judo.interface.problem import (
    ObjectiveSense,
    Problem,
    classify,
)
from judo.interface.solution import Solution
from judo.model import _array_statements, reading, references, statements
from judo.model._deferred import Deferred
from judo.model._solving import ModelSolving
from judo.model._values import ModelValues
from judo.model.handles import (
    ConstraintRef,
    NamedExpression,
    Phase,
    Variable,
    check_owned,
)
from judo.model.solved import SolvedModel
from judo.model.vectors import is_array

__all__ = ["DynModel"]


class DynModel(ModelSolving, ModelValues, SolvedModel):
    """A dynamic optimisation model, solved by the optimizer it is given.

    Args:
        optimizer: an optimizer class (instantiated with its defaults) or a configured
            instance, e.g. ``interesso.Optimizer`` or ``interesso.Optimizer(points=Radau(4))``.

    >>> from judo import DynModel
    >>> from judo.interface.testing import MockOptimizer
    >>> DynModel(MockOptimizer).optimizer.name
    'mock'
    """

    def __init__(self, optimizer: AbstractOptimizer | type[AbstractOptimizer]) -> None:
        if isinstance(optimizer, type) and issubclass(optimizer, AbstractOptimizer):
            optimizer = optimizer()
        if not isinstance(optimizer, AbstractOptimizer):
            raise ModelError(
                f"DynModel(optimizer): expected an optimizer class or instance such as "
                f"interesso.Optimizer, got {optimizer!r}"
            )
        self.optimizer = optimizer
        self._problem = Problem()
        self._phases: list[Phase] = []
        self._variables: list[Variable] = []
        self._names: set[str] = set()
        self._constraint_count = 0  # every constraint's key: its number, never reused
        self._constraint_names: dict[str, int] = {}  # the names in use, to their keys
        self._solution: Solution | None = None
        # Every change to the model increments the version, so results know when they are stale.
        self._version = 0
        self._solved_version = -1

    # ---- building ------------------------------------------------------------------------
    def phase(self, name: str) -> Phase:
        """Add a phase and return its handle, which is also its independent variable.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> DynModel(MockOptimizer).phase("t").name
        't'
        """
        self._claim_name(name)
        self._problem.add_phase(name)
        handle = Phase(len(self._phases), name, self)
        self._phases.append(handle)
        self._changed()
        return handle

    @overload
    def variable(
        self,
        name: str,
        shape: None = None,
        defined_on: Phase | None = None,
        lower: float | None = -math.inf,
        upper: float | None = math.inf,
        start: object = None,
    ) -> Variable: ...

    @overload
    def variable(
        self,
        name: str,
        shape: int | tuple[int, ...],
        defined_on: Phase | None = None,
        lower: ArrayLike | None = -math.inf,
        upper: ArrayLike | None = math.inf,
        start: object = None,
    ) -> ExpressionArray: ...

    def variable(
        self,
        name: str,
        shape: int | tuple[int, ...] | None = None,
        defined_on: Phase | None = None,
        lower: ArrayLike | None = -math.inf,
        upper: ArrayLike | None = math.inf,
        start: object = None,
    ) -> Variable | ExpressionArray:
        """Add a variable: dynamic when ``defined_on`` a phase, static (a parameter) otherwise.

        Args:
            name: the name judo uses in messages and summaries.
            shape: None for a scalar; a length for a vector, ``(rows, columns)`` for a matrix:
                an array (numpy, of judo variables named ``q[0]``, ``A[1,0]``, ...).
            defined_on: the phase the variable is a function of.
            lower: the lower bound, holding along the whole phase for a dynamic variable (None
                for none, as the default; for an array variable, one number for all elements
                or an array of its shape).
            upper: the upper bound, likewise.
            start: a guess (see :meth:`warmstart`).

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> model.variable("h", defined_on=model.phase("t"), lower=0).is_dynamic
        True
        >>> model.variable("q", 4, lower=[-1, -1, 0, 0]).shape
        (4,)
        """
        if shape is not None:
            return _array_statements.add_variables(
                self, name, shape, defined_on, lower, upper, start
            )
        # Everything is checked before the model changes, so a statement that raises can be
        # corrected and run again.
        self._check_name(name)
        if defined_on is not None and not (
            isinstance(defined_on, Phase) and defined_on.model is self
        ):
            raise ModelError(
                f"variable {name!r}: defined_on must be a phase of this model (from "
                f"model.phase(...)), got {defined_on!r}"
            )
        lower = -math.inf if lower is None else lower
        upper = math.inf if upper is None else upper
        lower, upper = statements.checked_bounds(f"variable {name!r}", lower, upper)
        guess = statements.start_of(start, name, dynamic=defined_on is not None)
        self._claim_name(name)
        phase = None if defined_on is None else defined_on.index
        reference = self._problem.add_variable(name, phase, lower, upper, guess)
        handle = Variable(reference.index, name, phase, self)
        self._variables.append(handle)
        self._changed()
        return handle

    def parameter(self, name: str, value: float) -> Variable:
        """Add a parameter: a fixed value, usable anywhere a static variable is, that is not
        optimised. :meth:`set_value` changes it; the next :meth:`optimize` then solves the
        same NLP again from the last solution (interesso builds nothing).

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> mass = model.parameter("mass", 2.0)
        >>> print(mass * 3, model.parameter_value(mass))
        mass * 3.0 2.0
        """
        self._check_name(name)
        number = statements.as_number(value, f"parameter({name!r}, ...)", "value")
        self._claim_name(name)
        reference = self._problem.add_parameter(name, number)
        handle = Variable(reference.index, name, None, self)
        self._variables.append(handle)
        self._changed()
        return handle

    def expression(self, name: str, expression: ExpressionLike) -> Any:
        """Give an expression a name; the result is usable anywhere a variable is (an array of
        expressions gives an array of named expressions, ``r[0]``, ``r[1]``, ...).

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> h = model.variable("h", defined_on=model.phase("t"))
        >>> print(model.expression("r", 6.4e6 + h) * 2)
        r * 2.0
        """
        if is_array(expression):
            return _array_statements.add_expressions(self, name, expression)  # type: ignore[arg-type]
        self._check_name(name)
        body = as_expression(expression)
        check_owned(body, self, f"expression {name!r}")
        statements.check_constants(body, f"expression {name!r}")
        classify(body)  # raises for a meaningless mix of path and boundary terms
        self._claim_name(name)
        handle = NamedExpression(len(self._problem.expressions), name, body, self)
        self._problem.expressions.append(handle)
        self._changed()
        return handle

    @overload
    def constraint(self, comparison: Comparison, name: str | None = None) -> ConstraintRef: ...

    @overload
    def constraint(self, comparison: np.ndarray, name: str | None = None) -> np.ndarray: ...

    def constraint(
        self, comparison: Comparison | np.ndarray, name: str | None = None
    ) -> ConstraintRef | np.ndarray:
        """Add a constraint: a dynamic equation, a path constraint, or a boundary constraint.

        What it is follows from what it holds: ``derivative(x) == f`` is a dynamic equation;
        a comparison of dynamic expressions holds along the whole phase; one of
        ``initial(...)``, ``final(...)``, ``integral(...)`` and static variables is a boundary
        constraint; ``initial(t)`` / ``final(t)`` against a number bound the phase's times.
        ``name`` is how messages and summaries call it, unique among the model's constraints
        (by default the next free ``c<n>``); the reference returned is the constraint's
        identity for :meth:`dual` and :meth:`delete`.
        A comparison of arrays (``derivative(q) == f``, ``final(q) == q_f``) makes one
        constraint per element, named ``name[i]`` (default ``c<n>[i]``), and returns an array
        of their references; if one element is wrong, none is added.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> t = model.phase("t")
        >>> x = model.variable("x", defined_on=t)
        >>> model.constraint(x**2 <= 4).kind
        'path'
        """
        if is_array(comparison):
            return _array_statements.add_constraints(self, comparison, name)  # type: ignore[arg-type]
        if not isinstance(comparison, Comparison):
            raise ModelError(
                f"constraint({comparison!r}): expected a comparison of judo expressions such as "
                "`derivative(x) == v` or `final(h) >= 0`; a Python bool here usually means both "
                "sides were plain numbers"
            )
        where = Deferred("constraint `{}`", comparison)
        check_owned(comparison.lhs, self, where)
        check_owned(comparison.rhs, self, where)
        for side in (comparison.lhs, comparison.rhs):
            if isinstance(side, Expression):
                statements.check_at_times(self._problem, side, where)
        label = references.constraint_label(
            self._constraint_names, self._constraint_count + 1, name, comparison
        )
        key = self._constraint_count + 1
        kind = statements.add_statement(self._problem, comparison, label, key)
        self._constraint_count = key
        self._constraint_names[label] = key
        self._changed()
        return ConstraintRef(label, kind, self, key)

    def delete(self, constraint: ConstraintRef) -> None:
        """Remove a path or boundary constraint from the model.

        >>> from judo import DynModel, final
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> x = model.variable("x", defined_on=model.phase("t"))
        >>> c = model.constraint(final(x) == 3)
        >>> model.delete(c); len(model.problem.constraints)
        0
        """
        deleted = references.delete_constraint(self._problem, constraint, self)
        self._constraint_names.pop(deleted.name, None)
        self._changed()

    def objective(self, sense: str | ObjectiveSense, expression: ExpressionLike) -> None:
        """Set the objective: ``"min"`` or ``"max"`` of a Mayer, Lagrange or Bolza expression.

        A model has one objective: a second call replaces the first, with a
        :class:`~judo.JudoWarning` that says so.

        >>> from judo import DynModel, final
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> theta = model.variable("theta", defined_on=model.phase("t"))
        >>> model.objective("max", final(theta))
        """
        if isinstance(expression, Comparison):
            raise ModelError(
                f"objective({sense!r}, `{expression}`): that is a comparison (a constraint), not "
                "a value to minimise or maximise; give the objective an expression such as "
                "integral(u**2) or final(x), and the comparison to model.constraint(...)"
            )
        function = as_expression(expression)
        check_owned(function, self, "the objective")
        objective = statements.objective_of(sense, function)
        statements.check_constants(function, "the objective")
        previous = self._problem.objective
        if previous.sense is not ObjectiveSense.FEASIBILITY:
            warnings.warn(
                f"model.objective({objective.sense.value!r}, {function}) replaces the objective "
                f"set before, {previous.sense.value} {previous.function}; a model has one "
                "objective: to optimise both, add them into one expression",
                JudoWarning,
                stacklevel=stacklevel(),
            )
        self._problem.objective = objective
        self._changed()

    def phases(self) -> list[Phase]:
        """The model's phases, in the order they were made.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer); _ = model.phase("t")
        >>> [phase.name for phase in model.phases()]
        ['t']
        """
        return list(self._phases)

    def variables(self) -> list[Variable]:
        """The model's variables, in the order they were made.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> x, p = model.variable("x", defined_on=model.phase("t")), model.variable("p")
        >>> [v.name for v in model.variables()]
        ['x', 'p']
        """
        return list(self._variables)

    @property
    def problem(self) -> Problem:
        """The model as a solver-independent :class:`~judo.interface.problem.Problem`.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> _ = model.variable("x", defined_on=model.phase("t"))
        >>> [variable.name for variable in model.problem.variables]
        ['x']
        """
        return self._problem

    # ---- solving -------------------------------------------------------------------------

    # ---- helpers -------------------------------------------------------------------------
    def _last_solution(self) -> Solution | None:
        """The solution of the last solve, current or not (None before any)."""
        return self._solution

    def _solved(self) -> reading.Solved:
        """The problem and its current solution, for the readers (raises if there is none)."""
        return reading.Solved(self._problem, self.solution, self)

    def _warmstart_target(self) -> DynModel:
        """The model a warm start writes to: this one."""
        return self

    def _changed(self) -> None:
        """Mark the model changed, so that the solution of an earlier solve reads as stale."""
        self._version += 1

    def _check_name(self, name: str) -> None:
        if not isinstance(name, str) or not name:
            raise ModelError(f"a name must be a non-empty string, got {name!r}")
        if name in self._names:
            raise ModelError(f"the name {name!r} is already used in this model; choose another")

    def _claim_name(self, name: str) -> None:
        self._check_name(name)
        self._names.add(name)

    def __str__(self) -> str:
        """The model in mathematical form (``print(model)``), before or after solving.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer); t = model.phase("t")
        >>> _ = model.variable("u", defined_on=t, lower=-1, upper=1)
        >>> print(model)
        DynModel, optimizer mock
        phase t      initial(t) free, final(t) free
          controls   u in [-1, 1]
        objective    none (a feasibility problem)
        """
        return f"DynModel, optimizer {self.optimizer.name}\n" + describe(self._problem)

    def __repr__(self) -> str:
        problem = self._problem
        return (
            f"<DynModel: {len(problem.phases)} phase(s), {len(problem.variables)} variable(s), "
            f"{len(problem.dynamics)} dynamic equation(s), {len(problem.constraints)} "
            f"constraint(s), optimizer {self.optimizer.name}>"
        )
