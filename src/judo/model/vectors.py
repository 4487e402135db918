"""Vector and matrix variables: arrays of scalar variables, their bounds, guesses and results.

``model.variable("q", 4, defined_on=t)`` makes the scalar variables ``q[0]`` ... ``q[3]`` and
returns them as an :class:`~judo.interface.arrays.ExpressionArray`; bounds and guesses are
given per element (an array of the variable's shape) or broadcast (one number); comparisons
of arrays make one constraint per element; ``dyn_value(model, q)`` is an
:class:`ArrayTrajectory` whose values have shape ``times.shape + q.shape``.

>>> import numpy as np
>>> from judo import DynModel, derivative, final, initial
>>> from judo.interface.testing import MockOptimizer
>>> model = DynModel(MockOptimizer); t = model.phase("t")
>>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
>>> q = model.variable("q", 2, defined_on=t, upper=[1, 2], start=lambda time: [time, 2 * time])
>>> refs = model.constraint(derivative(q) == np.array([[0, 1], [-1, 0]]) @ q)
>>> model.optimize(); model.dyn_value(q)(np.array([0.5, 1.0]))
array([[0.5, 1. ],
       [1. , 2. ]])
"""

from __future__ import annotations

import numbers
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from judo.interface.arrays import ExpressionArray
from judo.interface.errors import InvalidBound, ModelError, WarmstartError
from judo.interface.trajectory import Trajectory

__all__ = ["ArrayTrajectory", "as_shape", "broadcast_bounds", "element_name", "split_guess"]

Shape = tuple[int, ...]


def as_shape(name: str, shape: object) -> Shape:
    """A variable's shape as a tuple of positive integers, or a :class:`ModelError`.

    >>> from judo.model.vectors import as_shape
    >>> as_shape("q", 4), as_shape("A", (2, 3))
    ((4,), (2, 3))
    """
    from judo.model.handles import Phase

    if isinstance(shape, Phase):
        raise ModelError(
            f"variable {name!r}: the second argument is the shape; give the phase as "
            f"defined_on={shape.name}"
        )
    dims: Any = (shape,) if isinstance(shape, numbers.Integral) else shape
    try:
        result = tuple(int(d) for d in dims)
        valid = all(isinstance(d, numbers.Integral) and int(d) > 0 for d in dims)
    except (TypeError, ValueError):
        valid = False
    if not valid or not result:
        raise ModelError(
            f"variable {name!r}: the shape must be a positive integer (a vector's length) or a "
            f"tuple of them (a matrix's rows and columns), got {shape!r}"
        )
    return result


def element_name(name: str, index: tuple[int, ...]) -> str:
    """The name of one element of an array variable: ``q[2]``, ``A[1,0]``.

    >>> from judo.model.vectors import element_name
    >>> element_name("q", (2,)), element_name("A", (1, 0))
    ('q[2]', 'A[1,0]')
    """
    return f"{name}[{','.join(str(i) for i in index)}]"


def broadcast_bounds(name: str, label: str, value: ArrayLike, shape: Shape) -> np.ndarray:
    """A bound of an array variable, one number per element (a number is broadcast).

    >>> from judo.model.vectors import broadcast_bounds
    >>> broadcast_bounds("q", "lower", 0, (3,))
    array([0., 0., 0.])
    >>> broadcast_bounds("q", "lower", [0, 1], (3,))
    Traceback (most recent call last):
    ...
    judo.interface.errors.InvalidBound: variable 'q': the lower bound has shape (2,), ...
    """
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidBound(
            f"variable {name!r}: the {label} bound must be a number or an array of numbers, "
            f"got {value!r}"
        ) from None
    try:
        return np.broadcast_to(array, shape).copy()
    except ValueError:
        raise InvalidBound(
            f"variable {name!r}: the {label} bound has shape {array.shape}, but the variable "
            f"has shape {shape}; give one number for every element, or an array of shape {shape}"
        ) from None


class _ElementGuess:
    """One element of an array variable's callable guess ``time -> array of its shape``."""

    def __init__(self, guess: Callable[..., Any], index: tuple[int, ...], shape: Shape) -> None:
        self.guess, self.index, self.shape = guess, index, shape

    def __call__(self, time: Any) -> Any:
        values = np.asarray(self.guess(time), dtype=float)
        times = np.shape(time)
        if values.shape == times + self.shape:  # (..., *shape): numpy's convention, judo's own
            key: Any = (Ellipsis, *self.index)
            part = values[key]
        elif values.shape == self.shape + times:  # (*shape, ...): np.array([f(t), g(t)])
            part = values[self.index]
        else:
            part = None
        if part is not None:
            return float(part) if times == () else part
        raise ValueError(
            f"the guess returned shape {values.shape} at times of shape {times}; it must return "
            f"{self.shape} at one time"
        )


def split_guess(guess: object, name: str, shape: Shape, dynamic: bool) -> np.ndarray:
    """An array variable's guess as one guess per element (an object array of ``shape``).

    A guess is a number, an array of the variable's shape (numbers, or callables of time),
    or, for a dynamic variable, one callable of time returning an array of that shape (or an
    :class:`ArrayTrajectory`).

    >>> from judo.model.vectors import split_guess
    >>> [g(2.0) for g in split_guess(lambda t: [t, -t], "q", (2,), dynamic=True)]
    [2.0, -2.0]
    """
    result = np.empty(shape, dtype=object)
    if guess is None or (callable(guess) and not isinstance(guess, np.ndarray)):
        if guess is not None and not dynamic:
            raise WarmstartError(f"warmstart({name}): a static variable's guess is numbers")
        for index in np.ndindex(*shape):
            result[index] = None if guess is None else _ElementGuess(guess, index, shape)
        return result
    source = np.asarray(guess, dtype=object)
    try:
        result[...] = np.broadcast_to(source, shape)
    except ValueError:
        raise WarmstartError(
            f"warmstart({name}): the guess has shape {source.shape}, but {name} has shape "
            f"{shape}; give one number, an array of shape {shape}, or a callable of time "
            f"returning one"
        ) from None
    return result


class ArrayTrajectory:
    """The solved trajectory of an array variable or expression: ``times -> array``.

    Called on a float it returns an array of the variable's shape; on an array of times, an
    array of shape ``times.shape + shape``. Indexing gives an element's
    :class:`~judo.interface.trajectory.Trajectory` (or a smaller array trajectory).

    >>> import numpy as np
    >>> from judo import DynModel, final, initial
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
    >>> q = model.variable("q", 3, defined_on=t, start=[1.0, 2.0, 3.0]); model.optimize()
    >>> q_sol = model.dyn_value(q)
    >>> q_sol(0.5), q_sol(np.zeros(4)).shape, q_sol[2](0.5)
    (array([1., 2., 3.]), (4, 3), 3.0)
    """

    def __init__(self, elements: np.ndarray) -> None:
        self.elements = elements
        self.shape: Shape = elements.shape
        first = elements.flat[0]
        self.t_initial: float = first.t_initial
        self.t_final: float = first.t_final

    def __call__(self, t: ArrayLike) -> np.ndarray:
        """The values at ``t``: an array of shape ``np.shape(t) + self.shape``."""
        times = np.asarray(t, dtype=float)
        out = np.empty(times.shape + self.shape)
        for index, element in np.ndenumerate(self.elements):
            key: Any = (Ellipsis, *index)
            out[key] = element(times)
        return out

    def __getitem__(self, index: Any) -> Trajectory | ArrayTrajectory:
        part = self.elements[index]
        return ArrayTrajectory(part) if isinstance(part, np.ndarray) else part

    def __len__(self) -> int:
        return self.shape[0]

    def __repr__(self) -> str:
        return (
            f"ArrayTrajectory of shape {self.shape} on [{self.t_initial:.6g}, {self.t_final:.6g}]"
        )


def map_elements(function: Callable[[Any], Any], array: np.ndarray) -> np.ndarray:
    """``function`` of each element of ``array``, as an object array of the same shape.

    >>> import numpy as np
    >>> from judo.model.vectors import map_elements
    >>> map_elements(str, np.array([1, 2])).tolist()
    ['1', '2']
    """
    out = np.empty(array.shape, dtype=object)
    for index, element in np.ndenumerate(array):
        out[index] = function(element)
    return out


def is_array(value: object) -> bool:
    """Whether ``value`` is an array (of expressions, comparisons or handles) for the model.

    >>> import numpy as np
    >>> from judo.model.vectors import is_array
    >>> is_array(np.array([1, 2])), is_array(3.0)
    (True, False)
    """
    return isinstance(value, np.ndarray) and value.ndim > 0


def expression_array(array: np.ndarray) -> ExpressionArray:
    """An object array as an :class:`ExpressionArray` (views share the elements).

    >>> import numpy as np
    >>> from judo.model.vectors import expression_array
    >>> type(expression_array(np.array([1.0], dtype=object))).__name__
    'ExpressionArray'
    """
    return np.asarray(array, dtype=object).view(ExpressionArray)
