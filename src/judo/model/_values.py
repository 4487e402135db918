"""The numbers of a built model: its variables' bounds, its parameters' values and the guesses
of its variables and phase times (a base of :class:`~judo.model.dynmodel.DynModel`).
"""

from __future__ import annotations

import math
from typing import Any

from numpy.typing import ArrayLike

from judo.interface.arrays import ExpressionArray
from judo.interface.errors import (
    ModelError,
    WarmstartError,
)
from judo.interface.expressions import (
    Expression,
    Final,
    Initial,
    PhaseTime,
)
from judo.interface.problem import (
    Problem,
)
from judo.model import _array_statements, statements
from judo.model.handles import (
    Variable,
    owned_phase,
)
from judo.model.statements import KEEP, Keep
from judo.model.vectors import is_array


class ModelValues:
    """The statements that change a model's numbers, not its structure (a base of ``DynModel``).

    >>> from judo import DynModel
    >>> from judo.interface.testing import MockOptimizer
    >>> from judo.model._values import ModelValues
    >>> isinstance(DynModel(MockOptimizer), ModelValues)
    True
    """

    _problem: Problem

    def _changed(self) -> None:
        """Mark the model changed (``DynModel._changed``)."""
        raise NotImplementedError

    def set_value(self, parameter: Variable, value: float) -> None:
        """Give a parameter (from :meth:`parameter`) a new value.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> mass = model.parameter("mass", 2.0); model.set_value(mass, 3.5)
        >>> model.parameter_value(mass)
        3.5
        """
        index = self._parameter_index(parameter, "set_value")
        number = statements.as_number(value, f"set_value({parameter.name}, ...)", "value")
        self._problem.set_parameter(index, number)
        self._changed()

    def parameter_value(self, parameter: Variable) -> float:
        """A parameter's value (the one the next solve uses).

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> model.parameter_value(model.parameter("g", 9.81))
        9.81
        """
        return float(self._problem.variables[self._parameter_index(parameter, "value")].lower)

    def _parameter_index(self, parameter: object, where: str) -> int:
        if not (isinstance(parameter, Variable) and parameter.model is self):
            raise ModelError(
                f"{where}({parameter!r}, ...): give a parameter of this model, from "
                "model.parameter(name, value)"
            )
        if not self._problem.variables[parameter.index].parameter:
            raise ModelError(
                f"{where}({parameter.name}, ...): {parameter.name} is a variable, not a "
                "parameter; make it with model.parameter(name, value) to give it values"
            )
        return parameter.index

    def set_bounds(
        self,
        variable: Variable,
        lower: ArrayLike | None | Keep = KEEP,
        upper: ArrayLike | None | Keep = KEEP,
    ) -> None:
        """Change a variable's bounds, e.g. after a failed solve: a bound not given stays, and
        ``None`` removes it (no bound, as wherever a bound is given); an array variable's take
        one number or an array of its shape.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> u = model.variable("u", defined_on=model.phase("t"), lower=-1, upper=1)
        >>> model.set_bounds(u, upper=4.0)
        >>> model.problem.variables[u.index].lower, model.problem.variables[u.index].upper
        (-1.0, 4.0)
        >>> model.set_bounds(u, lower=None)  # no lower bound
        >>> model.problem.variables[u.index].lower
        -inf
        """
        if is_array(variable):
            _array_statements.set_bounds(self, variable, lower, upper)  # type: ignore[arg-type]
            return
        if not (isinstance(variable, Variable) and variable.model is self):
            raise ModelError(
                f"set_bounds({variable!r}): expected a variable of this model, from "
                "model.variable(...)"
            )
        data = self._problem.variables[variable.index]
        if data.parameter:
            raise ModelError(
                f"set_bounds({variable.name}, ...): {variable.name} is a parameter, fixed at "
                f"its value; change it with model.set_value({variable.name}, value), or make "
                "it a variable with bounds to optimise it"
            )
        new_lower: Any = data.lower if lower is KEEP else -math.inf if lower is None else lower
        new_upper: Any = data.upper if upper is KEEP else math.inf if upper is None else upper
        where = f"variable {variable.name!r}"
        data.lower, data.upper = statements.checked_bounds(where, new_lower, new_upper)
        self._changed()

    def warmstart(self, target: Expression | ExpressionArray, guess: object) -> None:
        """Give a starting guess for a variable, or for a phase's initial or final time.

        A dynamic variable's guess is a callable of time (scalar or vectorised), a number, a
        ``(times, values)`` pair (its piecewise-linear interpolant), or a trajectory returned
        by judo; a static variable's or a time's guess is a number. An array variable's guess
        is one for all elements, an array of its shape, or a callable of time returning an
        array of its shape.

        >>> from judo import DynModel, final
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> t = model.phase("t")
        >>> h = model.variable("h", defined_on=t)
        >>> model.warmstart(h, lambda time: 2.6e5 - 72.0 * time)
        >>> model.warmstart(final(t), 2000.0)
        """
        if isinstance(target, ExpressionArray) or is_array(target):
            _array_statements.warmstart(self, target, guess)  # type: ignore[arg-type]
            return
        if isinstance(target, (Initial, Final)) and isinstance(target.argument, PhaseTime):
            phase = owned_phase(target.argument, self, "warmstart")
            end = "initial" if isinstance(target, Initial) else "final"
            self._guess_phase_time(
                phase.index, end, statements.as_number(guess, f"warmstart({target})")
            )
            return
        if not (isinstance(target, Variable) and target.model is self):
            raise WarmstartError(
                f"warmstart({target!r}): the target must be a variable of this model, or "
                "initial(t) / final(t) of one of its phases"
            )
        data = self._problem.variables[target.index]
        if data.parameter:
            raise WarmstartError(
                f"warmstart({target.name}, ...): {target.name} is a parameter, not optimised, so "
                f"it takes no guess; change its value with model.set_value({target.name}, value)"
            )
        if target.is_dynamic:
            data.start = statements.checked_guess(
                self._problem, data, statements.dynamic_guess(guess, target.name)
            )
        else:
            data.start = statements.as_number(guess, f"warmstart({target.name})")
        self._changed()

    def _guess_phase_time(self, phase: int, end: str, value: float) -> None:
        """Set the guess of a phase's ``"initial"`` or ``"final"`` time (a finite number)."""
        data = self._problem.phases[phase]
        if end == "initial":
            data.initial_start = value
        else:
            data.final_start = value
        self._changed()
