"""The models of the non-smooth library problems (:mod:`judo.problems.nonsmooth`): bang-bang
and singular arcs, each built on any optimizer with a straight-line guess, unsolved.

>>> from judo.interface.testing import MockOptimizer
>>> from judo.problems._nonsmooth_models import moon_lander
>>> moon_lander(MockOptimizer).__class__.__name__
'DynModel'
"""

from __future__ import annotations

import math
from typing import Any

from judo import DynModel, derivative, final, initial, integral
from judo.interface.functions import exp, log, sin
from judo.problems.multiphase import GRAVITY, H0, M0, M_FINAL, SIGMA, T_MAX, C


def _double_integrator(optimizer: Any, v0: float) -> DynModel:
    """x'' = u, |u| <= 1, from (0, v0) to (1, 0) in least time."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 10)
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for condition in (initial(x) == 0, initial(v) == v0, final(x) == 1, final(v) == 0):
        dop.constraint(condition)
    dop.objective("min", final(t))
    dop.warmstart(final(t), 3.0)
    dop.warmstart(x, lambda time: time / 3.0)
    return dop


def double_integrator_min_time(optimizer: Any) -> DynModel:
    """The minimum-time double integrator, rest to rest: u = +1 then -1, tf = 2.

    >>> from judo.problems.nonsmooth import double_integrator_min_time
    >>> from judo.interface.testing import MockOptimizer
    >>> double_integrator_min_time(MockOptimizer).optimize()
    """
    return _double_integrator(optimizer, 0.0)


def double_integrator_irrational_switch(optimizer: Any) -> DynModel:
    """The same from v(0) = 1: the switch at sqrt(3/2) - 1 is on no bisected mesh.

    >>> from judo.problems.nonsmooth import double_integrator_irrational_switch
    >>> from judo.interface.testing import MockOptimizer
    >>> double_integrator_irrational_switch(MockOptimizer).optimize()
    """
    return _double_integrator(optimizer, 1.0)


# Moon lander data (normalised units), as in benchmarks/references/moon_lander.py.
_G, _EXHAUST, _THRUST = 1.5, 10.0, 3.0


def moon_lander(optimizer: Any) -> DynModel:
    """Meditch's soft landing with least fuel: free fall, then full thrust (max m(tf)).

    >>> from judo.problems.nonsmooth import moon_lander
    >>> from judo.interface.testing import MockOptimizer
    >>> moon_lander(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 20)
    h = dop.variable("h", defined_on=t, lower=0)
    v = dop.variable("v", defined_on=t)
    m = dop.variable("m", defined_on=t, lower=0.2, upper=1)
    thrust = dop.variable("T", defined_on=t, lower=0, upper=_THRUST)
    dop.constraint(derivative(h) == v)
    dop.constraint(derivative(v) == -_G + thrust / m)
    dop.constraint(derivative(m) == -thrust / _EXHAUST)
    for condition in (
        initial(h) == 10,
        initial(v) == -2,
        initial(m) == 1,
        final(h) == 0,
        final(v) == 0,
    ):
        dop.constraint(condition)
    dop.objective("max", final(m))
    # A straight descent over a guessed 4 s, at constant speed, burning at hover thrust.
    dop.warmstart(final(t), 4.0)
    dop.warmstart(h, lambda time: 10.0 - 2.5 * time)
    dop.warmstart(v, -2.5)
    dop.warmstart(m, lambda time: 1.0 - 0.1 * time)
    dop.warmstart(thrust, _G)
    return dop


def min_fuel_double_integrator(optimizer: Any) -> DynModel:
    """min int |u|, x'' = u, |u| <= 1, (0, 0) to (1, 0) in tf = 3: full, coast, full.

    |u| is written u = up - um with up, um >= 0 and the cost int (up + um), as a modeller
    would to keep the problem smooth.

    >>> from judo.problems.nonsmooth import min_fuel_double_integrator
    >>> from judo.interface.testing import MockOptimizer
    >>> min_fuel_double_integrator(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 3)
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t)
    up = dop.variable("up", defined_on=t, lower=0, upper=1)
    um = dop.variable("um", defined_on=t, lower=0, upper=1)
    dop.constraint(up + um <= 1)  # so that |u| <= 1 whatever the split
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == up - um)
    for condition in (initial(x) == 0, initial(v) == 0, final(x) == 1, final(v) == 0):
        dop.constraint(condition)
    dop.objective("min", integral(up + um))
    dop.warmstart(x, lambda time: time / 3.0)
    dop.warmstart(v, 1.0 / 3.0)
    return dop


def singular_arc(optimizer: Any) -> DynModel:
    """min int_0^2 x^2, x' = u, |u| <= 1, x(0) = 1: u = -1 up to t = 1, then singular u = 0.

    >>> from judo.problems.nonsmooth import singular_arc
    >>> from judo.interface.testing import MockOptimizer
    >>> singular_arc(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 2)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == 1)
    dop.objective("min", integral(x**2))
    dop.warmstart(x, lambda time: 1.0 - time / 2.0)
    return dop


def singular_arc_exponential(optimizer: Any) -> DynModel:
    """The singular arc in y = exp(x): y' = y u, y(0) = e, min int (log y)^2 (same J = 1/3).

    >>> from judo.problems.nonsmooth import singular_arc_exponential
    >>> from judo.interface.testing import MockOptimizer
    >>> singular_arc_exponential(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 2)
    y = dop.variable("y", defined_on=t, lower=0.1)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    dop.constraint(derivative(y) == y * u)
    dop.constraint(initial(y) == math.e)
    dop.objective("min", integral(log(y) ** 2))
    dop.warmstart(y, lambda time: math.e - (math.e - 1) * time / 2.0)
    return dop


def catalyst_mixing(optimizer: Any) -> DynModel:
    """COPS 14: the mix u of two catalysts in a tubular reactor; bang-singular-bang.

    >>> from judo.problems.nonsmooth import catalyst_mixing
    >>> from judo.interface.testing import MockOptimizer
    >>> catalyst_mixing(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x1 = dop.variable("x1", defined_on=t)
    x2 = dop.variable("x2", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=0, upper=1)
    dop.constraint(derivative(x1) == u * (10 * x2 - x1))
    dop.constraint(derivative(x2) == u * (x1 - 10 * x2) - (1 - u) * x2)
    dop.constraint(initial(x1) == 1)
    dop.constraint(initial(x2) == 0)
    dop.objective("min", -1 + final(x1) + final(x2))
    # COPS' guess: x1 = 1, x2 = 0, u = 0.
    dop.warmstart(x1, 1.0)
    dop.warmstart(x2, 0.0)
    dop.warmstart(u, 0.0)
    return dop


def singular_tracking(optimizer: Any) -> DynModel:
    """min int_0^3 (x - sin(t) / 2)^2, x' = u, |u| <= 1, x(0) = 1: u = -1, then a singular arc
    that follows the reference, u = cos(t) / 2 (a jump at t_s = 0.684).

    >>> from judo.problems.nonsmooth import singular_tracking
    >>> from judo.interface.testing import MockOptimizer
    >>> singular_tracking(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 3)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == 1)
    dop.objective("min", integral((x - 0.5 * sin(t)) ** 2))
    dop.warmstart(x, lambda time: 1.0 - time / 3.0)
    return dop


def singular_second_order(optimizer: Any) -> DynModel:
    """A second-order singular arc: x'' = u, |u| <= 1, min int_0^3 (x - sin(t)/2)^2 from
    x(0) = 0, x'(0) = 1/2: u = -sin(t)/2 throughout, J = 0.

    The control first appears in the fourth derivative of the switching function (order 2);
    the arc covers the whole horizon, since a junction of an order-2 arc with a bang arc
    chatters (Fuller's phenomenon), which no finite mesh resolves.

    >>> from judo.problems.nonsmooth import singular_second_order
    >>> from judo.interface.testing import MockOptimizer
    >>> singular_second_order(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 3)
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    dop.constraint(initial(x) == 0)
    dop.constraint(initial(v) == 0.5)
    dop.objective("min", integral((x - 0.5 * sin(t)) ** 2))
    return dop


def goddard_single_phase(optimizer: Any) -> DynModel:
    """Betts' Goddard rocket in one phase, the thrust a control in [0, T_max] with no arc
    structure given: full thrust, a singular arc, a coast (examples/goddard.py solves it in
    three phases, the structure imposed).

    >>> from judo.problems.nonsmooth import goddard_single_phase
    >>> from judo.interface.testing import MockOptimizer
    >>> goddard_single_phase(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 100)
    dop.warmstart(final(t), 45.0)
    h = dop.variable("h", defined_on=t, lower=0.0, upper=20_000.0)
    speed = dop.variable("v", defined_on=t, lower=0.0, upper=10_000.0)
    m = dop.variable("m", defined_on=t, lower=M_FINAL, upper=M0)
    thrust = dop.variable("T", defined_on=t, lower=0.0, upper=T_MAX)
    drag = dop.expression("D", SIGMA * speed**2 * exp(-h / H0))
    dop.constraint(derivative(h) == speed)
    dop.constraint(derivative(speed) == (thrust - drag) / m - GRAVITY)
    dop.constraint(derivative(m) == -thrust / C + 0.0 * m)
    for state, value in ((h, 0.0), (speed, 0.0), (m, M0)):
        dop.constraint(initial(state) == value)
    dop.constraint(final(m) == M_FINAL)
    dop.objective("max", final(h))
    dop.warmstart(h, lambda time: 18_000.0 * time / 45.0)
    dop.warmstart(speed, 500.0)
    dop.warmstart(m, lambda time: M0 - (M0 - M_FINAL) * min(time / 30.0, 1.0))
    dop.warmstart(thrust, T_MAX / 2)
    return dop


RAMP = 0.01  # half the width of steep_ramp's transition


def steep_ramp(optimizer: Any) -> DynModel:
    """A steep continuous transition taken for a switch: x' = u, |u| <= 1, x(0) = x(1) = 0,
    min int (eps/2 u^2 - x) with eps = 0.01: u = clip((1/2 - t) / eps, -1, 1), from +1 to -1
    over [0.49, 0.51] with kinks at both ends, J = eps/2 - eps^2/3 - 1/4.

    >>> from judo.problems.nonsmooth import steep_ramp
    >>> from judo.interface.testing import MockOptimizer
    >>> steep_ramp(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == 0)
    dop.constraint(final(x) == 0)
    dop.objective("min", integral(0.5 * RAMP * u**2 - x))
    return dop


def triple_integrator_min_time(optimizer: Any) -> DynModel:
    """x''' = u, -1 <= u <= 2, rest to rest over unit distance in least time: 2, -1, 2.

    >>> from judo.problems.nonsmooth import triple_integrator_min_time
    >>> from judo.interface.testing import MockOptimizer
    >>> triple_integrator_min_time(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 10)
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t)
    a = dop.variable("a", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-1, upper=2)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == a)
    dop.constraint(derivative(a) == u)
    for condition in (
        initial(x) == 0,
        initial(v) == 0,
        initial(a) == 0,
        final(x) == 1,
        final(v) == 0,
        final(a) == 0,
    ):
        dop.constraint(condition)
    dop.objective("min", final(t))
    dop.warmstart(final(t), 3.0)
    dop.warmstart(x, lambda time: time / 3.0)
    return dop
