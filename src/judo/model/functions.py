"""The seed's Julia spellings, as functions with the seed's argument order.

A JuDO example translates line by line: ``JuDO.warmstart!(dop, guess, x)`` is
``warmstart(dop, guess, x)``, ``JuDO.optimize!(dop)`` is ``optimize(dop)``, ``dyn_value(dop, x)``
and ``phase_final(t)`` read as in Julia. The model's methods are the primary Python spelling.

>>> from judo import dyn_value, optimize, phase_final, warmstart
>>> from judo import DynModel, initial, final
>>> from judo.interface.testing import MockOptimizer
>>> dop = DynModel(MockOptimizer)
>>> t = dop.phase("t")
>>> _ = dop.constraint(initial(t) == 0); _ = dop.constraint(final(t) == 2)
>>> x = dop.variable("x", defined_on=t)
>>> warmstart(dop, lambda time: 1.0 + time, x)
>>> optimize(dop)
>>> dyn_value(dop, x)(1.0), phase_final(t)
(2.0, 2.0)
"""

from __future__ import annotations

from typing import Any, overload

import numpy as np

from judo.interface.arrays import ExpressionArray
from judo.interface.errors import UnsupportedError  # noqa: F401 (used by the doctest)
from judo.interface.expressions import Expression, ExpressionLike
from judo.interface.trajectory import Trajectory
from judo.model.dynmodel import DynModel
from judo.model.handles import Phase, Variable
from judo.model.vectors import ArrayTrajectory
from judo.model.verify import Verification

__all__ = [
    "dyn_dual",
    "dyn_value",
    "optimize",
    "phase_final",
    "phase_initial",
    "value",
    "verify",
    "warmstart",
]


@overload
def dyn_value(model: DynModel, expression: np.ndarray) -> ArrayTrajectory: ...


@overload
def dyn_value(model: DynModel, expression: ExpressionLike) -> Trajectory: ...


def dyn_value(
    model: DynModel, expression: ExpressionLike | np.ndarray
) -> Trajectory | ArrayTrajectory:
    """The solved trajectory of a dynamic variable or expression: ``model.dyn_value(x)`` (of
    an array, an :class:`~judo.model.vectors.ArrayTrajectory` of values ``(..., *shape)``).

    >>> from judo import dyn_value
    >>> from judo.model.functions import _solved
    >>> import numpy as np
    >>> dop, t, x = _solved()
    >>> dyn_value(dop, x)(1.0), dyn_value(dop, x)(np.array([0.0, 2.0]))
    (2.0, array([1., 3.]))
    """
    return model.dyn_value(expression)


def dyn_dual(model: DynModel, state: Variable) -> Trajectory:
    """The costate estimate of a state: ``model.dyn_dual(x)`` (see there for its sign).

    >>> from judo import UnsupportedError, dyn_dual
    >>> from judo.model.functions import _solved
    >>> from judo.model.operators import derivative
    >>> dop, t, x = _solved(); _ = dop.constraint(derivative(x) == 1); dop.optimize()
    >>> try:
    ...     dyn_dual(dop, x)
    ... except UnsupportedError as error:  # the mock optimizer estimates no costates
    ...     print(str(error)[:40])
    dyn_dual(x): this solve has no costate e
    """
    return model.dyn_dual(state)


def value(model: DynModel, expression: ExpressionLike) -> Any:
    """The solved value of a static variable or boundary expression: ``model.value(p)``.

    >>> from judo import value
    >>> from judo.model.functions import _solved
    >>> from judo import final, initial
    >>> dop, t, x = _solved()
    >>> value(dop, final(x) - initial(x))
    2.0
    """
    return model.value(expression)


def phase_final(phase: Phase) -> float:
    """The solved final value of a phase's independent variable (its final time).

    >>> from judo import phase_final
    >>> from judo.model.functions import _solved
    >>> dop, t, x = _solved()
    >>> phase_final(t)
    2.0
    """
    return phase.model.phase_final(phase)


def phase_initial(phase: Phase) -> float:
    """The solved initial value of a phase's independent variable.

    >>> from judo import phase_initial
    >>> from judo.model.functions import _solved
    >>> dop, t, x = _solved()
    >>> phase_initial(t)
    0.0
    """
    return phase.model.phase_initial(phase)


def warmstart(model: DynModel, guess: object, target: Expression | ExpressionArray) -> None:
    """Give ``target`` a starting guess, in the seed's order: ``model.warmstart(target, guess)``.

    >>> from judo import warmstart
    >>> from judo import DynModel, final
    >>> from judo.interface.testing import MockOptimizer
    >>> dop = DynModel(MockOptimizer)
    >>> t = dop.phase("t")
    >>> x = dop.variable("x", defined_on=t)
    >>> warmstart(dop, lambda time: 2 * time, x)
    >>> warmstart(dop, 10.0, final(t))
    """
    model.warmstart(target, guess)


def optimize(model: DynModel) -> None:
    """Solve the model: ``model.optimize()``.

    >>> from judo import optimize
    >>> from judo import DynModel
    >>> from judo.interface.testing import MockOptimizer
    >>> dop = DynModel(MockOptimizer)
    >>> optimize(dop); dop.termination_status().name
    'LOCALLY_SOLVED'
    """
    model.optimize()


def verify(
    model: DynModel,
    rtol: float = 1e-10,
    atol: float = 1e-10,
    method: str = "DOP853",
    samples: int = 200,
) -> Verification:
    """Re-simulate a solved model and compare its states with the solution: ``model.verify()``
    (the method and its options: :func:`judo.model.verify.resimulate`).

    >>> from judo import verify
    >>> from judo.model.functions import _solved
    >>> from judo.model.operators import derivative
    >>> dop, t, x = _solved(); _ = dop.constraint(derivative(x) == 1); dop.optimize()
    >>> verify(dop).max_relative_deviation < 1e-12
    True
    """
    return model.verify(rtol=rtol, atol=atol, method=method, samples=samples)


def _solved() -> tuple[DynModel, Phase, object]:
    """A model solved by the mock optimizer, for the examples above: x(t) = 1 + t on [0, 2]."""
    from judo.interface.testing import MockOptimizer
    from judo.model.operators import final, initial

    dop = DynModel(MockOptimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 2)
    x = dop.variable("x", defined_on=t, start=lambda time: 1.0 + time)
    dop.optimize()
    return dop, t, x
