"""Random families with a free final time: least time under bounds, and time against energy.

Each family is a function of a seed that returns a :class:`RandomInstance`:

>>> from judo.problems.random.minimum_time import speed_limited_min_time
>>> from judo.interface.testing import MockOptimizer
>>> instance = speed_limited_min_time(0)
>>> instance.family, instance.states
('speed_limited_min_time', ('x', 'v'))
>>> instance.build(MockOptimizer).optimize()
"""

from __future__ import annotations

import math

import numpy as np

from judo import cos, final, integral, pi, sin
from judo.problems.free_time import brachistochrone_time, energy_limited_time
from judo.problems.random._instance import (
    Guess,
    RandomInstance,
    UnitModel,
    draw_guess,
    draw_loose,
    draw_time_bounds,
    log_uniform,
    make_instance,
)
from judo.problems.random.closed_forms import (
    bang_bang_time,
    free_time_lq,
    linear_tangent_time,
    speed_limited_time,
    zermelo_time,
)

__all__ = [
    "speed_limited_min_time",
    "speed_limited_instance",
    "bang_bang_min_time",
    "brachistochrone",
    "linear_tangent_steering",
    "zermelo_current",
    "energy_limited_min_time",
    "free_time_lq_family",
]

TIME_FEATURES = frozenset({"free-time", "mayer"})


def speed_limited_instance(
    distance: float,
    accel: float,
    vmax: float,
    upper: float,
    lower: float | None = None,
    guess: Guess | None = None,
    path: bool = False,
    seed: int = -1,
    rng: np.random.Generator | None = None,
) -> RandomInstance:
    """x' = v, v' = u, |u| <= accel, v <= vmax (a bound, or a path constraint if ``path``),
    rest to rest over ``distance``, min final(t) <= upper (>= lower): the instance of given
    parameters (time unit 1 without ``rng``; no guess without ``guess``).

    The case of issue 32, which judo certified at T = 2.266737 against 2.266667:

    >>> from judo.problems.random import Guess
    >>> from judo.problems.random.minimum_time import speed_limited_instance
    >>> round(speed_limited_instance(1.0, 1.0, 0.6, 10.0, None, Guess("none", 3.0)).optimum, 9)
    2.266666667
    """
    duration = speed_limited_time(distance, accel, vmax)

    def write(m: UnitModel) -> None:
        t = m.phase(upper=upper, lower=lower)
        x = m.variable("x", t)
        v = m.variable("v", t, upper=None if path else vmax)
        u = m.variable("u", t, lower=-accel, upper=accel)
        if path:
            m.dop.constraint(v.variable <= vmax / v.unit)
        m.dynamics(x, v.value)
        m.dynamics(v, u.value)
        m.ends(x, 0.0, distance)
        m.ends(v, 0.0, 0.0)
        m.dop.objective("min", final(t))
        m.guess_line(x, 0.0, distance)

    parameters = {"d": distance, "a": accel, "vmax": vmax, "B": upper, "L": lower}
    instance = make_instance(
        rng or np.random.default_rng(0),
        "speed_limited_min_time",
        seed,
        {key: value for key, value in parameters.items() if value is not None},
        duration,
        write,
        ("x", "v"),
        "closed form: T* = d/vmax + vmax/a if vmax < sqrt(a d), else 2 sqrt(d/a)",
        TIME_FEATURES | {"state-constrained", "bang-bang"},
        guess or Guess("none"),
    )
    return instance if rng is not None else instance.with_units(1.0)


def speed_limited_min_time(seed: int) -> RandomInstance:
    """The double integrator in least time under a speed limit, which binds or not.

    >>> from judo.problems.random.minimum_time import speed_limited_min_time
    >>> speed_limited_min_time(1).optimum > 0
    True
    """
    rng = np.random.default_rng(seed)
    distance, accel = log_uniform(rng, 1e-2, 1e2), log_uniform(rng, 1e-2, 1e2)
    vmax = math.sqrt(accel * distance) * log_uniform(rng, 0.2, 1.5)
    duration = speed_limited_time(distance, accel, vmax)
    upper, lower = draw_time_bounds(rng, duration)
    path = bool(rng.uniform() < 0.5)
    guess = draw_guess(rng, duration)
    return speed_limited_instance(distance, accel, vmax, upper, lower, guess, path, seed, rng)


def bang_bang_min_time(seed: int) -> RandomInstance:
    """x'' = u, |u| <= a, from a random state to rest at the origin in least time.

    >>> from judo.problems.random.minimum_time import bang_bang_min_time
    >>> bang_bang_min_time(0).states
    ('x', 'v')
    """
    rng = np.random.default_rng(seed)
    accel = 1.0 if rng.uniform() < 0.5 else log_uniform(rng, 0.1, 10.0)
    x0 = float(rng.choice([-1.0, 1.0])) * log_uniform(rng, 1e-2, 1e2)
    speed = math.sqrt(accel * abs(x0))
    v0 = (
        0.0
        if rng.uniform() < 0.2
        else float(rng.choice([-1.0, 1.0])) * speed * log_uniform(rng, 0.1, 3.0)
    )
    duration = bang_bang_time(x0, v0, accel)
    upper, lower = draw_time_bounds(rng, duration)
    guess = draw_guess(rng, duration)

    def write(m: UnitModel) -> None:
        t = m.phase(upper=upper, lower=lower)
        x, v = m.variable("x", t), m.variable("v", t)
        u = m.variable("u", t, lower=-accel, upper=accel)
        m.dynamics(x, v.value)
        m.dynamics(v, u.value)
        m.ends(x, x0, 0.0)
        m.ends(v, v0, 0.0)
        m.dop.objective("min", final(t))
        m.guess_line(x, x0, 0.0)
        m.guess_line(v, v0, 0.0)

    parameters = {"x0": x0, "v0": v0, "a": accel, "B": upper, "L": lower}
    return make_instance(
        rng,
        "bang_bang_min_time",
        seed,
        {key: value for key, value in parameters.items() if value is not None},
        duration,
        write,
        ("x", "v"),
        "closed form: the switching curve x = -v|v|/(2a) (closed_forms.bang_bang_time)",
        TIME_FEATURES | {"bang-bang"},
        guess,
    )


def brachistochrone(seed: int) -> RandomInstance:
    """The brachistochrone from rest at the origin to a random point below, y down.

    >>> from judo.problems.random.minimum_time import brachistochrone
    >>> brachistochrone(0).states
    ('x', 'y', 'v')
    """
    rng = np.random.default_rng(seed)
    gravity = 9.81 if rng.uniform() < 0.5 else log_uniform(rng, 1.0, 30.0)
    y_final = log_uniform(rng, 0.1, 100.0)
    x_final = y_final * log_uniform(rng, 0.2, 5.0)
    duration = brachistochrone_time(x_final, y_final, gravity)
    upper, lower = draw_time_bounds(rng, duration)
    guess = draw_guess(rng, duration)

    def write(m: UnitModel) -> None:
        t = m.phase(upper=upper, lower=lower)
        x, y, v = m.variable("x", t), m.variable("y", t), m.variable("v", t)
        # The path's angle below the horizontal runs from pi/2 down to pi/2 - phi_f/2, below
        # zero when the end is far enough to dip under it (phi_f > pi).
        theta = m.variable("theta", t, lower=-math.pi / 2, upper=math.pi)
        m.dynamics(x, v.value * cos(theta.value))
        m.dynamics(y, v.value * sin(theta.value))
        m.dynamics(v, gravity * sin(theta.value))
        m.ends(x, 0.0, x_final)
        m.ends(y, 0.0, y_final)
        m.ends(v, 0.0, None)
        m.dop.objective("min", final(t))
        m.guess_line(x, 0.0, x_final)
        m.guess_line(y, 0.0, y_final)
        m.guess_line(v, 0.0, math.sqrt(2 * gravity * y_final))
        if guess.style != "none":
            m.dop.warmstart(theta.variable, math.atan2(y_final, x_final))

    return make_instance(
        rng,
        "brachistochrone",
        seed,
        {"xf": x_final, "yf": y_final, "g": gravity, "B": upper, **_lower(lower)},
        duration,
        write,
        ("x", "y", "v"),
        "closed form: the cycloid's end angle by brentq (free_time.brachistochrone_time)",
        TIME_FEATURES | {"smooth"},
        guess,
    )


def linear_tangent_steering(seed: int) -> RandomInstance:
    """x'' = a cos u, y'' = a sin u from rest to height h, speed (V, 0), in least time.

    >>> from judo.problems.random.minimum_time import linear_tangent_steering
    >>> linear_tangent_steering(0).states
    ('x', 'y', 'vx', 'vy')
    """
    rng = np.random.default_rng(seed)
    accel, speed = log_uniform(rng, 1.0, 100.0), log_uniform(rng, 1.0, 100.0)
    height = log_uniform(rng, 0.1, 10.0) * speed * speed / (4 * accel)
    duration = linear_tangent_time(accel, height, speed)[0]
    upper, lower = draw_time_bounds(rng, duration)
    guess = draw_guess(rng, duration)

    def write(m: UnitModel) -> None:
        t = m.phase(upper=upper, lower=lower)
        x, y = m.variable("x", t), m.variable("y", t)
        vx, vy = m.variable("vx", t), m.variable("vy", t)
        steer = m.variable("u", t, lower=-pi / 2, upper=pi / 2)
        m.dynamics(x, vx.value)
        m.dynamics(y, vy.value)
        m.dynamics(vx, accel * cos(steer.value))
        m.dynamics(vy, accel * sin(steer.value))
        for state, last in ((x, None), (y, height), (vx, speed), (vy, 0.0)):
            m.ends(state, 0.0, last)
        m.dop.objective("min", final(t))
        m.guess_line(y, 0.0, height)
        m.guess_line(vx, 0.0, speed)

    return make_instance(
        rng,
        "linear_tangent_steering",
        seed,
        {"a": accel, "h": height, "V": speed, "B": upper, **_lower(lower)},
        duration,
        write,
        ("x", "y", "vx", "vy"),
        "closed form: tan u = p (1 - 2t/T), p by brentq (closed_forms.linear_tangent_time)",
        TIME_FEATURES | {"smooth"},
        guess,
    )


def zermelo_current(seed: int) -> RandomInstance:
    """Zermelo's problem in a uniform current: to the origin in least time, any heading.

    >>> from judo.problems.random.minimum_time import zermelo_current
    >>> zermelo_current(0).states
    ('x', 'y')
    """
    rng = np.random.default_rng(seed)
    speed = log_uniform(rng, 0.1, 10.0)
    drift, direction = speed * rng.uniform(0.0, 0.8), rng.uniform(-math.pi, math.pi)
    current = (drift * math.cos(direction), drift * math.sin(direction))
    radius, bearing = log_uniform(rng, 0.1, 100.0), rng.uniform(-math.pi, math.pi)
    x0, y0 = radius * math.cos(bearing), radius * math.sin(bearing)
    duration = zermelo_time(x0, y0, speed, current)[0]
    upper, lower = draw_time_bounds(rng, duration)
    guess = draw_guess(rng, duration)

    def write(m: UnitModel) -> None:
        t = m.phase(upper=upper, lower=lower)
        x, y = m.variable("x", t), m.variable("y", t)
        heading = m.variable("theta", t)
        m.dynamics(x, speed * cos(heading.value) + current[0])
        m.dynamics(y, speed * sin(heading.value) + current[1])
        m.ends(x, x0, 0.0)
        m.ends(y, y0, 0.0)
        m.dop.objective("min", final(t))
        m.guess_line(x, x0, 0.0)
        m.guess_line(y, y0, 0.0)
        if guess.style != "none":  # straight at the target, the current ignored
            m.dop.warmstart(heading.variable, math.atan2(-y0, -x0))

    parameters = {"x0": x0, "y0": y0, "V": speed, "wx": current[0], "wy": current[1]}
    return make_instance(
        rng,
        "zermelo_current",
        seed,
        {**parameters, "B": upper, **_lower(lower)},
        duration,
        write,
        ("x", "y"),
        "closed form: constant heading, T* the root of |p + w T| = V T (closed_forms)",
        TIME_FEATURES | {"smooth"},
        guess,
    )


def energy_limited_min_time(seed: int) -> RandomInstance:
    """Rest to rest over d in least time on an energy budget int u^2 <= E.

    >>> from judo.problems.random.minimum_time import energy_limited_min_time
    >>> energy_limited_min_time(0).features >= {"integral-constraint"}
    True
    """
    rng = np.random.default_rng(seed)
    distance, target = log_uniform(rng, 1e-2, 1e2), log_uniform(rng, 0.1, 10.0)
    energy = 12 * distance**2 / target**3
    duration = energy_limited_time(energy, distance)
    upper, lower = draw_time_bounds(rng, duration)
    guess = draw_guess(rng, duration)
    control_bound = draw_loose(rng, 6 * distance / duration**2)  # max |u*| = 6 d / T^2

    def write(m: UnitModel) -> None:
        t = m.phase(upper=upper, lower=lower)
        x, v = m.variable("x", t), m.variable("v", t)
        bound = control_bound
        u = m.variable("u", t, None if bound is None else -bound, bound)
        m.dynamics(x, v.value)
        m.dynamics(v, u.value)
        m.ends(x, 0.0, distance)
        m.ends(v, 0.0, 0.0)
        # The budget in the model's time: int u^2 dt = c int u^2 dt'.
        m.dop.constraint(integral(u.value**2) <= energy / m.time_unit)
        m.dop.objective("min", final(t))
        m.guess_line(x, 0.0, distance)

    parameters = {"d": distance, "E": energy, "B": upper, **_lower(lower)}
    if control_bound is not None:
        parameters["umax"] = control_bound
    return make_instance(
        rng,
        "energy_limited_min_time",
        seed,
        parameters,
        duration,
        write,
        ("x", "v"),
        "closed form: T* = (12 d^2 / E)^(1/3) (free_time.energy_limited_time)",
        TIME_FEATURES | {"integral-constraint"},
        guess,
    )


def free_time_lq_family(seed: int) -> RandomInstance:
    """x' = u from x0 to xf, min c T + int r u^2 with T free under a one-sided bound.

    >>> from judo.problems.random.minimum_time import free_time_lq_family
    >>> free_time_lq_family(0).family
    'free_time_lq'
    """
    rng = np.random.default_rng(seed)
    x0 = float(rng.normal()) * log_uniform(rng, 1e-2, 1e2)
    delta = float(rng.choice([-1.0, 1.0])) * log_uniform(rng, 1e-2, 1e2)
    time_weight, control_weight = log_uniform(rng, 0.1, 10.0), log_uniform(rng, 0.1, 10.0)
    duration, cost = free_time_lq(delta, time_weight, control_weight)
    upper, lower = draw_time_bounds(rng, duration)
    guess = draw_guess(rng, duration)

    def write(m: UnitModel) -> None:
        t = m.phase(upper=upper, lower=lower)
        x, u = m.variable("x", t), m.variable("u", t)
        m.dynamics(x, u.value)
        m.ends(x, x0, x0 + delta)
        m.dop.objective("min", time_weight * final(t) + integral(control_weight * u.value**2))
        m.guess_line(x, x0, x0 + delta)

    parameters = {"x0": x0, "dx": delta, "c": time_weight, "r": control_weight, "B": upper}
    return make_instance(
        rng,
        "free_time_lq",
        seed,
        {**parameters, **_lower(lower)},
        cost,
        write,
        ("x",),
        "closed form: T* = |dx| sqrt(r/c), J* = 2 |dx| sqrt(r c)",
        frozenset({"free-time", "bolza", "smooth"}),
        guess,
    )


def _lower(lower: float | None) -> dict[str, float]:
    return {} if lower is None else {"L": lower}
