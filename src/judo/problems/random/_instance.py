"""A random instance, and the model writer that puts it in any units of time and state.

A model in units is the same problem with each quantity measured in a unit of its own: the
model's variable of a state x of unit s is x / s, its time t / c for the time unit c, so
``derivative(x / s) == (c / s) f(x, u, t)``, the bounds, ends and guesses are divided by s,
a final-time bound by c, and an objective that integrates over time (every family's does:
T = int 1 dt, int L dt) is divided by c.

>>> from judo.problems.random import draw
>>> from judo.interface.testing import MockOptimizer
>>> instance = draw("min_energy", seed=1)
>>> abs(instance.scaled(2).optimum / instance.optimum - 1 / 100) < 1e-15
True
>>> instance.scaled(2).build(MockOptimizer).optimize()
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from judo import DynModel, Phase, derivative, final, initial
from judo.problems._library import LibraryProblem

__all__ = ["RandomInstance", "Units", "Guess", "Quantity", "UnitModel"]

GUESS_STYLES = ("none", "constant", "linear")


@dataclass(frozen=True)
class Units:
    """The unit of time and of each named variable (1 when not named).

    >>> from judo.problems.random import Units
    >>> Units(10.0, {"x": 100.0}).of("x"), Units(10.0, {"x": 100.0}).of("v")
    (100.0, 1.0)
    """

    time: float = 1.0
    variables: Mapping[str, float] = field(default_factory=dict)

    def of(self, name: str) -> float:
        """The unit of the variable ``name``.

        >>> from judo.problems.random import Units
        >>> Units().of("x")
        1.0
        """
        return float(self.variables.get(name, 1.0))


@dataclass(frozen=True)
class Guess:
    """The guess a user gives: the states' shape and a rough final time (physical units).

    ``style`` is ``"none"`` (no state guess), ``"constant"`` (the mean of the two ends) or
    ``"linear"`` (the line between the ends over the known or guessed duration);
    ``final_time`` is None when no final time is guessed.

    >>> from judo.problems.random import Guess
    >>> Guess("linear", 2.0).style
    'linear'
    """

    style: str = "linear"
    final_time: float | None = None


@dataclass(frozen=True)
class Quantity:
    """A model variable measured in ``unit``: its physical value is ``unit * variable``.

    >>> from judo.problems.random import Quantity
    >>> Quantity(5.0, 2.0).value
    10.0
    """

    variable: Any
    unit: float = 1.0

    @property
    def value(self) -> Any:
        """The physical value, the model variable times its unit.

        >>> from judo.problems.random import Quantity
        >>> Quantity(3.0).value
        3.0
        """
        return self.variable if self.unit == 1 else self.unit * self.variable


class UnitModel:
    """A ``DynModel`` written in the given units, from the physical statement of a problem.

    >>> from judo import integral
    >>> from judo.problems.random import UnitModel, Units, Guess
    >>> from judo.interface.testing import MockOptimizer
    >>> m = UnitModel(MockOptimizer, Units(10.0, {"x": 2.0}), Guess("linear"))
    >>> t = m.phase(duration=5.0)
    >>> x, u = m.variable("x", t), m.variable("u", t)
    >>> m.dynamics(x, u.value)
    >>> m.ends(x, 1.0, 3.0)
    >>> m.guess_line(x, 1.0, 3.0, 5.0)
    >>> m.dop.objective("min", integral(u.value**2))
    >>> m.dop.optimize()
    """

    def __init__(self, optimizer: Any, units: Units, guess: Guess) -> None:
        self.dop = DynModel(optimizer)
        self.units = units
        self.guess = guess

    @property
    def time_unit(self) -> float:
        """The time unit c: the model's time is t / c.

        >>> from judo.problems.random import UnitModel, Units, Guess
        >>> from judo.interface.testing import MockOptimizer
        >>> UnitModel(MockOptimizer, Units(0.1), Guess()).time_unit
        0.1
        """
        return self.units.time

    def phase(
        self,
        name: str = "t",
        start: Phase | None = None,
        duration: float | None = None,
        upper: float | None = None,
        lower: float | None = None,
    ) -> Phase:
        """A phase from 0 (or from the end of ``start``) with a fixed ``duration`` or a free
        end time bounded by ``upper`` and ``lower`` (physical times); the rough final-time
        guess, if any, is given to a free end.

        >>> from judo.problems.random import UnitModel, Units, Guess
        >>> from judo.interface.testing import MockOptimizer
        >>> m = UnitModel(MockOptimizer, Units(), Guess("none", 2.0))
        >>> m.phase(upper=10.0).name
        't'
        """
        c = self.time_unit
        t = self.dop.phase(name)
        self.dop.constraint(initial(t) == (0.0 if start is None else final(start)))
        if duration is not None:
            self.dop.constraint(final(t) == duration / c)
            return t
        if upper is not None:
            self.dop.constraint(final(t) <= upper / c)
        if lower is not None:
            self.dop.constraint(final(t) >= lower / c)
        if self.guess.final_time is not None:
            self.dop.warmstart(final(t), self.guess.final_time / c)
        return t

    def time(self, phase: Phase) -> Any:
        """The physical time of ``phase``, the model's time times the unit.

        >>> from judo.problems.random import UnitModel, Units, Guess
        >>> from judo.interface.testing import MockOptimizer
        >>> m = UnitModel(MockOptimizer, Units(), Guess())
        >>> m.time(m.phase(duration=1.0)).name
        't'
        """
        return phase if self.time_unit == 1 else self.time_unit * phase

    def variable(
        self,
        name: str,
        phase: Phase,
        lower: float | None = None,
        upper: float | None = None,
    ) -> Quantity:
        """A variable of ``phase`` in its unit, with physical bounds.

        >>> from judo.problems.random import UnitModel, Units, Guess
        >>> from judo.interface.testing import MockOptimizer
        >>> m = UnitModel(MockOptimizer, Units(1.0, {"x": 10.0}), Guess())
        >>> m.variable("x", m.phase(duration=1.0), upper=5.0).unit
        10.0
        """
        unit = self.units.of(name)
        variable = self.dop.variable(
            name,
            defined_on=phase,
            lower=None if lower is None else lower / unit,
            upper=None if upper is None else upper / unit,
        )
        return Quantity(variable, unit)

    def dynamics(self, state: Quantity, rate: Any) -> None:
        """``d state / dt = rate`` (physical), written in the model's units.

        >>> from judo.problems.random import UnitModel, Units, Guess
        >>> from judo.interface.testing import MockOptimizer
        >>> m = UnitModel(MockOptimizer, Units(2.0), Guess())
        >>> x = m.variable("x", m.phase(duration=1.0))
        >>> m.dynamics(x, -x.value)
        """
        factor = self.time_unit / state.unit
        self.dop.constraint(derivative(state.variable) == (rate if factor == 1 else factor * rate))

    def ends(self, state: Quantity, first: float | None, last: float | None) -> None:
        """Fix the physical value of ``state`` at the start and the end (None: free).

        >>> from judo.problems.random import UnitModel, Units, Guess
        >>> from judo.interface.testing import MockOptimizer
        >>> m = UnitModel(MockOptimizer, Units(), Guess())
        >>> m.ends(m.variable("x", m.phase(duration=1.0)), 0.0, None)
        """
        if first is not None:
            self.dop.constraint(initial(state.variable) == first / state.unit)
        if last is not None:
            self.dop.constraint(final(state.variable) == last / state.unit)

    def guess_line(
        self, state: Quantity, first: float, last: float, duration: float | None = None
    ) -> None:
        """Guess ``state`` as the instance's user would: nothing, the mean of its ends, or the
        line between them over ``duration`` (else the guessed final time; without either,
        the mean), in physical units.

        >>> from judo.problems.random import UnitModel, Units, Guess
        >>> from judo.interface.testing import MockOptimizer
        >>> m = UnitModel(MockOptimizer, Units(), Guess("constant"))
        >>> m.guess_line(m.variable("x", m.phase(duration=1.0)), 0.0, 2.0)
        """
        horizon = duration if duration is not None else self.guess.final_time
        if self.guess.style == "none":
            return
        unit, c = state.unit, self.time_unit
        if self.guess.style == "constant" or horizon is None:
            self.dop.warmstart(state.variable, 0.5 * (first + last) / unit)
            return

        def line(time: float, span: float = horizon / c) -> float:
            share = min(max(time / span, 0.0), 1.0)
            return (first + (last - first) * share) / unit

        self.dop.warmstart(state.variable, line)


@dataclass(frozen=True)
class RandomInstance:
    """One instance of a random family, with its optimum known without judo.

    Attributes:
        family: the family's name.
        seed: the seed it was drawn from (``numpy.random.default_rng(seed)``).
        parameters: the drawn parameters, physical (shown by :meth:`describe`).
        physical_optimum: the optimum in physical units (time unit 1).
        write: ``write(model)`` states the problem on a :class:`UnitModel`.
        states: the names of its states (what :meth:`scaled` rescales).
        reference: how the optimum is known (``"closed form: ..."``).
        features: what it exercises, from ``judo.problems.FEATURES``.
        guess: the user's guess.
        units: its units (the time unit drawn with it, states in unit 1).
        tolerance: the accuracy to solve it to.

    >>> from judo.problems.random import draw
    >>> draw("bryson_denham", seed=3).family
    'bryson_denham'
    """

    family: str
    seed: int
    parameters: Mapping[str, float]
    physical_optimum: float
    write: Callable[[UnitModel], None] = field(compare=False, repr=False)
    states: tuple[str, ...]
    reference: str
    features: frozenset[str]
    guess: Guess = Guess()
    units: Units = Units()
    tolerance: float = 1e-6

    @property
    def name(self) -> str:
        """``family#seed``.

        >>> from judo.problems.random import draw
        >>> draw("min_fuel", seed=7).name
        'min_fuel#7'
        """
        return f"{self.family}#{self.seed}"

    @property
    def optimum(self) -> float:
        """The optimum in the instance's units: every objective integrates over time, so it
        is the physical optimum divided by the time unit.

        >>> from judo.problems.random import draw
        >>> instance = draw("scalar_lq", seed=2)
        >>> instance.optimum == instance.physical_optimum / instance.units.time
        True
        """
        return self.physical_optimum / self.units.time

    def with_units(
        self, time_unit: float | None = None, units: Mapping[str, float] | None = None
    ) -> RandomInstance:
        """The same instance in other units (those not given are kept).

        >>> from judo.problems.random import draw
        >>> draw("min_energy", seed=0).with_units(1e3, {"x": 0.01}).units.of("x")
        0.01
        """
        variables = {**self.units.variables, **(units or {})}
        time = self.units.time if time_unit is None else time_unit
        return replace(self, units=Units(float(time), variables))

    def scaled(self, exponent: int) -> RandomInstance:
        """The instance with its time and each of its states in a unit 10^exponent larger.

        >>> from judo.problems.random import draw
        >>> instance = draw("min_energy", seed=0)
        >>> instance.scaled(-3).units.of("v") == instance.units.of("v") * 1e-3
        True
        """
        factor = 10.0**exponent
        units = {name: self.units.of(name) * factor for name in self.states}
        return self.with_units(self.units.time * factor, units)

    def build(
        self,
        optimizer: Any,
        time_unit: float | None = None,
        units: Mapping[str, float] | None = None,
    ) -> DynModel:
        """The model on ``optimizer`` (a class or an instance), unsolved, in the instance's
        units or those given.

        >>> from judo.problems.random import draw
        >>> from judo.interface.testing import MockOptimizer
        >>> draw("zermelo_current", seed=4).build(MockOptimizer, time_unit=10.0).optimize()
        """
        instance = (
            self if time_unit is None and units is None else self.with_units(time_unit, units)
        )
        model = UnitModel(optimizer, instance.units, instance.guess)
        instance.write(model)
        return model.dop

    def problem(self) -> LibraryProblem:
        """The instance as a :class:`~judo.problems.LibraryProblem`, for the library's runner.

        >>> from judo.problems.random import draw
        >>> draw("min_fuel", seed=7).problem().name
        'min_fuel#7'
        """
        return LibraryProblem(
            name=self.name,
            build=self.build,
            optimum=self.optimum,
            source=f"random family {self.family}: {self.describe()}",
            reference=self.reference,
            features=self.features,
            tolerance=self.tolerance,
        )

    def describe(self) -> str:
        """The parameters, the time unit and the guess, briefly.

        >>> from judo.problems.random import draw
        >>> draw("speed_limited_min_time", seed=0).describe()  # doctest: +ELLIPSIS
        'd=... tu=... guess=...'
        """
        text = [f"{key}={_short(value)}" for key, value in self.parameters.items()]
        text.append(f"tu={_short(self.units.time)}")
        time_guess = "" if self.guess.final_time is None else f",T~{_short(self.guess.final_time)}"
        text.append(f"guess={self.guess.style}{time_guess}")
        return " ".join(text)


def _short(value: float | None) -> str:
    if value is None or (isinstance(value, float) and math.isinf(value)):
        return "-"
    return format(float(value), ".3g")


def log_uniform(rng: np.random.Generator, low: float, high: float) -> float:
    """A number whose logarithm is uniform between those of ``low`` and ``high``.

    >>> import numpy as np
    >>> from judo.problems.random._instance import log_uniform
    >>> 1.0 <= log_uniform(np.random.default_rng(0), 1.0, 1000.0) <= 1000.0
    True
    """
    return float(10 ** rng.uniform(math.log10(low), math.log10(high)))


def draw_time_unit(rng: np.random.Generator) -> float:
    """The unit of time: the model's time is t' = c t for c from 1e-2 to 1e3, i.e. t / (1/c).

    >>> import numpy as np
    >>> from judo.problems.random._instance import draw_time_unit
    >>> 1e-3 <= draw_time_unit(np.random.default_rng(0)) <= 1e2
    True
    """
    return 1.0 / log_uniform(rng, 1e-2, 1e3)


def draw_guess(rng: np.random.Generator, duration: float | None = None) -> Guess:
    """A user's guess: its style, and for a free ``duration`` (its optimum) sometimes a rough
    guess of it (a factor of three either way).

    >>> import numpy as np
    >>> from judo.problems.random._instance import draw_guess
    >>> draw_guess(np.random.default_rng(0)).final_time is None
    True
    """
    style = str(rng.choice(GUESS_STYLES))
    if duration is None or rng.uniform() < 0.3:
        return Guess(style, None)
    return Guess(style, duration * log_uniform(rng, 1 / 3, 3))


def draw_time_bounds(rng: np.random.Generator, duration: float) -> tuple[float, float | None]:
    """One-sided time bounds around an optimal ``duration``: an upper bound 1.5 to 1000 times
    it, and half the time a lower bound 1/1000 to 1/1.5 of it.

    >>> import numpy as np
    >>> from judo.problems.random._instance import draw_time_bounds
    >>> upper, lower = draw_time_bounds(np.random.default_rng(0), 2.0)
    >>> 3.0 <= upper <= 2000.0 and (lower is None or lower <= 2 / 1.5)
    True
    """
    upper = duration * log_uniform(rng, 1.5, 1000.0)
    lower = None if rng.uniform() < 0.5 else duration * log_uniform(rng, 1e-3, 1 / 1.5)
    return upper, lower


def draw_loose(rng: np.random.Generator, magnitude: float) -> float | None:
    """Half the time None, else a bound that cannot bind: 3 to 1000 times ``magnitude``.

    >>> import numpy as np
    >>> from judo.problems.random._instance import draw_loose
    >>> bound = draw_loose(np.random.default_rng(1), 2.0)
    >>> bound is None or bound >= 6.0
    True
    """
    return None if rng.uniform() < 0.5 else magnitude * log_uniform(rng, 3.0, 1000.0)


def make_instance(
    rng: np.random.Generator,
    family: str,
    seed: int,
    parameters: Mapping[str, float],
    optimum: float,
    write: Callable[[UnitModel], None],
    states: tuple[str, ...],
    reference: str,
    features: frozenset[str],
    guess: Guess,
) -> RandomInstance:
    """The instance, in a time unit drawn last from ``rng`` (so that adding a unit draw
    changes no parameter).

    >>> import numpy as np
    >>> from judo.problems.random._instance import make_instance, Guess
    >>> make_instance(np.random.default_rng(0), "f", 0, {}, 1.0, lambda m: None, (),
    ...               "closed form: 1", frozenset({"smooth"}), Guess()).units.time < 1e3
    True
    """
    return RandomInstance(
        family=family,
        seed=seed,
        parameters=dict(parameters),
        physical_optimum=float(optimum),
        write=write,
        states=states,
        reference=reference,
        features=features,
        guess=guess,
        units=Units(draw_time_unit(rng)),
    )
