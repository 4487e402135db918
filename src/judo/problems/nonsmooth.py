"""Library problems with a non-smooth optimal control: bang-bang and singular arcs.

Each builder makes the model on any optimizer, with a straight-line guess, unsolved:

>>> from judo.problems.nonsmooth import PROBLEMS, double_integrator_min_time
>>> from judo.interface.testing import MockOptimizer
>>> dop = double_integrator_min_time(MockOptimizer)
>>> sorted(problem.name for problem in PROBLEMS)[:2]
['catalyst_mixing', 'double_integrator_irrational_switch']
"""

from __future__ import annotations

import math
from typing import Any

from judo import DynModel, derivative, final, initial, integral
from judo.interface.functions import exp, log, sin
from judo.problems._library import LibraryProblem
from judo.problems.multiphase import GRAVITY, H0, M0, M_FINAL, SIGMA, T_MAX, C

__all__ = [
    "PROBLEMS",
    "double_integrator_min_time",
    "double_integrator_irrational_switch",
    "moon_lander",
    "min_fuel_double_integrator",
    "singular_arc",
    "singular_arc_exponential",
    "catalyst_mixing",
    "singular_tracking",
    "singular_second_order",
    "goddard_single_phase",
    "steep_ramp",
    "triple_integrator_min_time",
    "KNOWN_SWITCHES",
]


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


_RAMP = 0.01  # half the width of steep_ramp's transition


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
    dop.objective("min", integral(0.5 * _RAMP * u**2 - x))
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


_TRACKING_SWITCH = 0.6840366566778294  # benchmarks/references/singular_tracking.py
_ARC = 0.1 ** (1 / 3)  # benchmarks/references/triple_integrator.py

# The switches of the library's non-smooth problems where they are known independently of
# judo: problem name -> ((time, control), ...): a control's jump (bang-bang, a singular arc's
# entry or exit) or kink (a bound, or a state constraint, that starts or stops being active).
KNOWN_SWITCHES: dict[str, tuple[tuple[float, str], ...]] = {
    "double_integrator_min_time": ((1.0, "u"),),
    "double_integrator_irrational_switch": ((math.sqrt(1.5) - 1, "u"),),
    "moon_lander": ((1.682819126833802, "T"),),  # benchmarks/references/moon_lander.py
    "min_fuel_double_integrator": (
        ((3 - math.sqrt(5)) / 2, "up"),
        (3 - (3 - math.sqrt(5)) / 2, "um"),
    ),
    "singular_arc": ((1.0, "u"),),
    "singular_arc_exponential": ((1.0, "u"),),
    # benchmarks/references/catalyst_mixing.py (the switch times as variables; 6 digits)
    "catalyst_mixing": ((0.136299, "u"), (0.725230, "u")),
    "singular_tracking": ((_TRACKING_SWITCH, "u"),),
    "triple_integrator_min_time": ((_ARC, "u"), (5 * _ARC, "u")),
    "goddard_single_phase": ((13.751270, "T"), (21.987363, "T")),  # Betts (2010)
    "steep_ramp": ((0.5 - _RAMP, "u"), (0.5 + _RAMP, "u")),
    # judo.problems.constrained (closed forms in their records)
    "bryson_denham_ninth": ((1 / 3, "u"), (2 / 3, "u")),
    "bryson_denham_sixth": ((0.5, "u"),),
    "speed_limited_transfer": ((0.25, "u"), (0.75, "u")),
    "saturated_min_energy": ((0.5 - math.sqrt(0.15), "u"), (0.5 + math.sqrt(0.15), "u")),
}


PROBLEMS: list[LibraryProblem] = [
    LibraryProblem(
        name="double_integrator_min_time",
        build=double_integrator_min_time,
        optimum=2.0,
        source="Bryson & Ho (1975), section 7.2: minimum-time control of x'' = u, |u| <= 1",
        reference="closed form: u = +1 then -1, switch at t = 1, tf = 2 (rest to rest, unit "
        "distance; derivation in tests/interesso/test_literature.py)",
        features=frozenset({"bang-bang", "free-time", "mayer"}),
        fast=True,
    ),
    LibraryProblem(
        name="double_integrator_irrational_switch",
        build=double_integrator_irrational_switch,
        optimum=2 * math.sqrt(1.5) - 1,
        source="Bryson & Ho (1975), section 7.2, from v(0) = 1",
        reference="closed form: switch speed sqrt(1 + v0^2/2), t_s = sqrt(3/2) - 1, "
        "tf = 2 sqrt(3/2) - 1 = 1.449489742783178",
        features=frozenset({"bang-bang", "free-time", "mayer"}),
        fast=True,
        held_out=True,
    ),
    LibraryProblem(
        name="moon_lander",
        build=moon_lander,
        # Closed-form arcs, the two landing conditions solved by Newton to 1e-15 residual.
        optimum=0.493866776885994,
        source="Meditch (1964), 'On the problem of optimal thrust programming for a lunar soft "
        "landing', IEEE TAC 9(4); here g = 1.5, E = 10, T_max = 3, (h, v, m)(0) = (10, -2, 1)",
        reference="closed form: benchmarks/references/moon_lander.py (free fall, then full "
        "thrust from t_s = 1.682819126833802 to tf = 3.369929870547157)",
        features=frozenset({"bang-bang", "free-time", "mayer", "maximise"}),
        fast=True,
    ),
    LibraryProblem(
        name="min_fuel_double_integrator",
        build=min_fuel_double_integrator,
        optimum=3 - math.sqrt(5),
        source="Athans & Falb (1966), Optimal Control, section 8.4 (fuel-optimal double "
        "integrator, fixed time)",
        reference="closed form: u = 1 on [0, t1], 0, -1 on [3 - t1, 3] with t1 tf - t1^2 = 1, "
        "t1 = (3 - sqrt 5) / 2; J = 2 t1 = 3 - sqrt 5",
        features=frozenset({"bang-bang", "lagrange", "path-constraint"}),
        fast=True,
    ),
    LibraryProblem(
        name="singular_arc",
        build=singular_arc,
        optimum=1 / 3,
        source="a classic singular arc (e.g. Bryson & Ho 1975, section 8.3): x' = u, |u| <= 1, "
        "min int_0^2 x^2, x(0) = 1",
        reference="closed form: x = max(1 - t, 0), J = int_0^1 (1 - t)^2 dt = 1/3",
        features=frozenset({"singular", "lagrange"}),
        fast=True,
    ),
    LibraryProblem(
        name="singular_arc_exponential",
        build=singular_arc_exponential,
        optimum=1 / 3,
        source="singular_arc with y = exp(x): nonlinear dynamics, the same optimum",
        reference="closed form: y = exp(max(1 - t, 0)), J = 1/3",
        features=frozenset({"singular", "lagrange"}),
        fast=True,
        held_out=True,
    ),
    LibraryProblem(
        name="catalyst_mixing",
        build=catalyst_mixing,
        # Three-arc Radau solve with the switch times as variables: 20 x Radau 4 and
        # 40 x Radau 5 agree to 5.4e-12 (-0.048055685860102 and -0.048055685865546).
        optimum=-0.048055685865546,
        source="Dolan, More & Munson (2004), COPS 3.0, problem 14 (catalyst mixing); their "
        "table 14.2 gives -4.8055e-02",
        reference="casadi: benchmarks/references/catalyst_mixing.py (switches at 0.136299, "
        "0.725230; published -4.8055e-02 agrees)",
        features=frozenset({"singular", "bang-bang", "mayer"}),
        fast=True,  # 0.4 s
    ),
    LibraryProblem(
        name="goddard_single_phase",
        build=goddard_single_phase,
        optimum=18550.872,
        source="Goddard rocket, Betts (2010) section 4.14, in one phase with 0 <= T <= T_max "
        "(his optimum h(tf) = 18550.872 ft; arcs ending at 13.751270, 21.987363, 42.887912 s)",
        reference="published: Betts (2010), 18550.872 ft",
        features=frozenset({"singular", "bang-bang", "free-time", "mayer"}),
        fast=False,
        held_out=True,
    ),
    LibraryProblem(
        name="steep_ramp",
        build=steep_ramp,
        optimum=_RAMP / 2 - _RAMP**2 / 3 - 0.25,
        source="a control saturated at both bounds with a steep continuous ramp between them "
        "(eps = 0.01): the pinned-switch trap of the switch point refinement",
        reference="closed form: u = clip((1/2 - t)/eps, -1, 1), J = eps/2 - eps^2/3 - 1/4 "
        "(agrees with a trapezoid rule on 2e5 points to 4e-11)",
        features=frozenset({"bang-bang", "lagrange"}),
        fast=True,
    ),
    LibraryProblem(
        name="singular_second_order",
        build=singular_second_order,
        optimum=0.0,
        source="a second-order singular arc (the tracking problem of singular_tracking with "
        "x'' = u): x(0) = 0, x'(0) = 1/2, |u| <= 1, min int_0^3 (x - sin(t)/2)^2",
        reference="closed form: x = sin(t)/2 is reachable with |u| = |sin(t)|/2 <= 1, so J = 0",
        features=frozenset({"singular", "lagrange"}),
        fast=True,
    ),
    LibraryProblem(
        name="singular_tracking",
        build=singular_tracking,
        optimum=0.22391046527264558,
        source="a first-order singular arc with a time-varying singular control (the "
        "tracking form of Bryson & Ho 1975, section 8.3): x' = u, |u| <= 1, x(0) = 1, "
        "min int_0^3 (x - sin(t)/2)^2",
        reference="closed form: benchmarks/references/singular_tracking.py (u = -1 to the root "
        "t_s = 0.6840366566778294 of 1 - t = sin(t)/2, then x = sin(t)/2; J = int_0^t_s "
        "(1 - t - sin(t)/2)^2 dt, agrees with scipy quad to 6e-17)",
        features=frozenset({"singular", "lagrange"}),
        fast=True,
    ),
    LibraryProblem(
        name="triple_integrator_min_time",
        build=triple_integrator_min_time,
        optimum=6 * _ARC,
        source="minimum-time control of a triple integrator x''' = u, -1 <= u <= 2, rest to "
        "rest over unit distance (Athans & Falb 1966, section 7.3: bang-bang, two switches)",
        reference="closed form: benchmarks/references/triple_integrator.py (u = 2, -1, 2 on "
        "arcs h, 4 h, h with h = 10^(-1/3); tf = 6 h = 2.784953300167667, checked by Newton "
        "on the exact arcs)",
        features=frozenset({"bang-bang", "free-time", "mayer"}),
        fast=True,
    ),
]
