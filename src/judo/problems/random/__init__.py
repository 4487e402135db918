"""Random families of problems whose optimum is known without collocation.

Each family draws an instance from a seed (``numpy.random.default_rng(seed)``): its
parameters, its bounds (tight, loose over orders of magnitude, one-sided times), its time
unit and the guesses a user would give. The optimum is a closed form, a root-find or a
Riccati solve (:mod:`judo.problems.random.closed_forms`). An instance builds on any optimizer,
in its own units or others (:meth:`RandomInstance.build`, :meth:`RandomInstance.scaled`);
``python -m judo.problems --random N --seed S`` solves N of them.

>>> from judo.problems.random import FAMILIES, draw, draw_many
>>> len(FAMILIES) >= 12
True
>>> [instance.family for instance in draw_many(3, seed=0)] == list(FAMILIES)[:3]
True
>>> draw("scalar_lq", 5) == draw("scalar_lq", 5)
True
"""

from __future__ import annotations

from collections.abc import Callable

from judo.problems.random import kinked, minimum_time, quadratic
from judo.problems.random._instance import Guess, Quantity, RandomInstance, UnitModel, Units

__all__ = [
    "FAMILIES",
    "draw",
    "draw_many",
    "RandomInstance",
    "Units",
    "Guess",
    "Quantity",
    "UnitModel",
]

FAMILIES: dict[str, Callable[[int], RandomInstance]] = {
    "speed_limited_min_time": minimum_time.speed_limited_min_time,
    "bang_bang_min_time": minimum_time.bang_bang_min_time,
    "scalar_lq": quadratic.scalar_lq,
    "lq_n_state": quadratic.lq_n_state,
    "min_energy": quadratic.min_energy,
    "bryson_denham": quadratic.bryson_denham,
    "min_fuel": quadratic.min_fuel,
    "brachistochrone": minimum_time.brachistochrone,
    "free_time_lq": minimum_time.free_time_lq_family,
    "linear_tangent_steering": minimum_time.linear_tangent_steering,
    "zermelo_current": minimum_time.zermelo_current,
    "energy_limited_min_time": minimum_time.energy_limited_min_time,
    "two_phase_min_energy": quadratic.two_phase_min_energy,
    "hypersensitive_linear": quadratic.hypersensitive_linear,
    "kinked_decay": kinked.kinked_decay,
}


def draw(family: str, seed: int) -> RandomInstance:
    """The instance of ``family`` drawn from ``seed``.

    >>> from judo.problems.random import draw
    >>> draw("min_fuel", 3).seed
    3
    >>> draw("no such family", 0)
    Traceback (most recent call last):
    ...
    KeyError: "no random family 'no such family'; the names are in judo.problems.random.FAMILIES"
    """
    if family not in FAMILIES:
        raise KeyError(
            f"no random family {family!r}; the names are in judo.problems.random.FAMILIES"
        )
    return FAMILIES[family](seed)


def draw_many(count: int, seed: int = 0) -> list[RandomInstance]:
    """``count`` instances spread over the families in turn; the i-th has the seed
    ``seed * 1_000_003 + i`` whatever ``count`` is (a longer run extends a shorter one).

    >>> from judo.problems.random import draw_many
    >>> [instance.seed for instance in draw_many(2, seed=1)]
    [1000003, 1000004]
    """
    names = list(FAMILIES)
    return [draw(names[i % len(names)], seed * 1_000_003 + i) for i in range(count)]
