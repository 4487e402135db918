"""A random family whose dynamics kink where the state crosses zero (issue 32, item 5).

``x' = u - k max(x, 0)``: a state that decays only while it is positive, driven from below zero
to above it in a fixed time at least energy, ``min int u^2``. Below zero the costate is constant,
so ``u = a`` and the state crosses zero at ``tc = -x0 / a``; above, ``lambda' = k lambda`` (the
kink's branch), so ``u = a exp(k (t - tc))`` and ``x = (a / k) sinh(k (t - tc))``. The end
condition ``x(T) = xT`` is a root-find in ``a``, and

    J* = a^2 tc + a^2 (exp(2 k (T - tc)) - 1) / (2 k).

The kink is written as users write it: ``fmax(x, 0)``, ``(x + abs(x)) / 2`` or
``if_else(x >= 0, x, 0)``.

>>> from judo.problems.random.kinked import kinked_decay
>>> kinked_decay(0).states
('x',)
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from judo import fmax, if_else, integral
from judo.problems.random._instance import (
    RandomInstance,
    UnitModel,
    draw_guess,
    draw_loose,
    log_uniform,
    make_instance,
)

__all__ = ["kinked_decay", "kinked_decay_cost"]

KINKS = ("fmax", "abs", "if_else")


def kinked_decay_cost(
    x0: float, x_final: float, gain: float, duration: float
) -> tuple[float, float]:
    """``(J*, tc)`` of ``x' = u - gain max(x, 0)`` from ``x0 < 0`` to ``x_final > 0`` in
    ``duration``, ``min int u^2``: the least cost and the time the state crosses zero.

    >>> from judo.problems.random.kinked import kinked_decay_cost
    >>> cost, crossing = kinked_decay_cost(-1.0, 1.0, 2.0, 2.0)
    >>> round(cost, 9), round(crossing, 9)
    (5.003286385, 1.196593011)
    """
    if not (x0 < 0 < x_final and gain > 0 and duration > 0):
        raise ValueError("kinked_decay_cost needs x0 < 0 < x_final, gain > 0 and duration > 0")

    def miss(a: float) -> float:  # x(T) - xT for the constant control a below zero
        return (a / gain) * math.sinh(gain * (duration + x0 / a)) - x_final

    low = -x0 / duration * (1 + 1e-12)  # crosses zero at T: x(T) = 0
    high = 2.0 * low
    while miss(high) < 0:
        high *= 2.0
    a = brentq(miss, low, high, xtol=1e-15, rtol=1e-15)
    crossing = -x0 / a
    rest = duration - crossing
    return a * a * crossing + a * a * math.expm1(2 * gain * rest) / (2 * gain), crossing


def kinked_decay(seed: int) -> RandomInstance:
    """``x' = u - k max(x, 0)`` from below zero to above it in a fixed time, ``min int u^2``.

    >>> from judo.problems.random.kinked import kinked_decay
    >>> kinked_decay(1).features >= {"nonsmooth"}
    True
    """
    rng = np.random.default_rng(seed)
    duration = log_uniform(rng, 0.3, 5.0)
    gain = log_uniform(rng, 0.3, 3.0) / duration  # k T from 0.3 to 3: the kink matters
    x0, x_final = -log_uniform(rng, 0.1, 10.0), log_uniform(rng, 0.1, 10.0)
    kink = str(rng.choice(KINKS))
    cost, crossing = kinked_decay_cost(x0, x_final, gain, duration)
    bound = draw_loose(rng, math.sqrt(cost / duration) * math.exp(gain * duration))
    guess = draw_guess(rng)

    def write(m: UnitModel) -> None:
        t = m.phase(duration=duration)
        x = m.variable("x", t)
        u = m.variable("u", t, None if bound is None else -bound, bound)
        value = x.value
        positive = {
            "fmax": lambda: fmax(value, 0.0),
            "abs": lambda: 0.5 * (value + abs(value)),
            "if_else": lambda: if_else(value >= 0, value, 0.0),
        }[kink]()
        m.dynamics(x, u.value - gain * positive)
        m.ends(x, x0, x_final)
        m.dop.objective("min", integral(u.value**2))
        m.guess_line(x, x0, x_final, duration)

    parameters = {"x0": x0, "xT": x_final, "k": gain, "T": duration, "tc": crossing}
    return make_instance(
        rng,
        "kinked_decay",
        seed,
        parameters if bound is None else {**parameters, "umax": bound},
        cost,
        write,
        ("x",),
        f"closed form: J* = a^2 tc + a^2 (exp(2 k (T - tc)) - 1) / (2 k), a by a root-find "
        f"(the kink written with {kink})",
        frozenset({"nonsmooth", "lagrange"}),
        guess,
    )
