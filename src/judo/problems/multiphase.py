"""Library problems in several phases, linked by boundary constraints.

Betts' three-phase Goddard rocket, Schwartz's two-phase problem, a two-phase spline through
a waypoint and the brachistochrone split where the bead crosses x = 1/2 (both closed forms).

>>> from judo.problems.multiphase import PROBLEMS, waypoint_optimum
>>> from judo.interface.testing import MockOptimizer
>>> [problem.name for problem in PROBLEMS]
['goddard_three_phase', 'schwartz_two_phase', 'waypoint_spline', 'brachistochrone_two_phase']
>>> waypoint_optimum()
10.125
"""

from __future__ import annotations

import math

from judo import DynModel, Phase, Variable, derivative, final, initial, integral
from judo.interface.functions import cos, exp, pi, sin
from judo.interface.optimizer import AbstractOptimizer
from judo.problems._library import LibraryProblem

Optimizer = AbstractOptimizer | type[AbstractOptimizer]

__all__ = ["PROBLEMS", "waypoint_optimum"]


def waypoint_optimum() -> float:
    """J* = min int_0^3 u^2 of x'' = u from rest at 0 through x(1) = 1 to rest at 0 at t = 3.

    Each phase is a cubic; on an interval of length h with rise d and end slopes s0, s1,
    int x''^2 = 4 (s0^2 + s0 s1 + s1^2) / h - 12 d (s0 + s1) / h^2 + 12 d^2 / h^3. With the
    slope s at the waypoint, J(s) = (4 s^2 - 12 s + 12) + (2 s^2 + 3 s + 1.5), least at
    s = 3/4: J* = 81/8.

    >>> from judo.problems.multiphase import waypoint_optimum
    >>> waypoint_optimum() == 81 / 8
    True
    """

    def energy(h: float, d: float, s0: float, s1: float) -> float:
        return 4 * (s0**2 + s0 * s1 + s1**2) / h - 12 * d * (s0 + s1) / h**2 + 12 * d**2 / h**3

    slope = 0.75  # dJ/ds = 12 s - 9 = 0
    return energy(1.0, 1.0, 0.0, slope) + energy(2.0, -1.0, slope, 0.0)


# Betts' Goddard data (examples/goddard.py), in feet, seconds, slugs and pounds.
T_MAX, GRAVITY, SIGMA = 193.044, 32.174, 5.49153484923381010e-05
C, H0, M0, M_FINAL = 1580.9425279876559, 23800.0, 3.0, 1.0
ARCS = (
    ("boost", T_MAX, (0.0, 15.0)),
    ("singular", None, (15.0, 30.0)),
    ("coast", 0.0, (30.0, 45.0)),
)


def _line(start: float, end: float, first: float, last: float):  # noqa: ANN202
    return lambda time: first + (last - first) * (time - start) / (end - start)


def _goddard(optimizer: Optimizer) -> DynModel:
    # examples/goddard.py restated (src does not import examples): boost, singular, coast.
    dop = DynModel(optimizer)
    previous: tuple[Phase, Variable, Variable, Variable] | None = None
    thrust: float | Variable | None
    for k, (name, thrust, (start, end)) in enumerate(ARCS):
        t = dop.phase(name)
        dop.warmstart(initial(t), start)
        dop.warmstart(final(t), end)
        h = dop.variable(f"h_{name}", defined_on=t, lower=0.0, upper=20_000.0)
        speed = dop.variable(f"v_{name}", defined_on=t, lower=0.0, upper=10_000.0)
        m = dop.variable(f"m_{name}", defined_on=t, lower=M_FINAL, upper=M0)
        dop.warmstart(h, _line(start, end, 6000.0 * k, 6000.0 * (k + 1)))
        dop.warmstart(speed, 500.0)
        dop.warmstart(m, _line(start, end, M0 - 2 * k / 3, M0 - 2 * (k + 1) / 3))
        drag = dop.expression(f"D_{name}", SIGMA * speed**2 * exp(-h / H0))
        if thrust is None:
            thrust = dop.variable("T", defined_on=t, lower=0.01 * T_MAX, upper=0.99 * T_MAX)
            dop.warmstart(thrust, T_MAX / 2)
            dop.constraint(m * GRAVITY - (1 + speed / C) * drag == 0)  # the singular arc
        dop.constraint(derivative(h) == speed)
        dop.constraint(derivative(speed) == (thrust - drag) / m - GRAVITY)
        dop.constraint(derivative(m) == -thrust / C + 0.0 * m)
        if previous is None:
            dop.constraint(initial(t) == 0)
            for state, value in ((h, 0.0), (speed, 0.0), (m, M0)):
                dop.constraint(initial(state) == value)
        else:
            dop.constraint(final(previous[0]) == initial(t))
            for before, after in zip(previous[1:], (h, speed, m)):
                dop.constraint(final(before) == initial(after))
        previous = (t, h, speed, m)
    assert previous is not None  # ARCS is not empty
    dop.constraint(final(previous[3]) == M_FINAL)
    dop.objective("max", final(previous[1]))
    return dop


def _schwartz(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    states = []
    for name, (start, end), bound in (("one", (0.0, 1.0), 1.0), ("two", (1.0, 2.9), 50.0)):
        t = dop.phase(name)
        dop.constraint(initial(t) == start)
        dop.constraint(final(t) == end)
        x1 = dop.variable(f"x1_{name}", defined_on=t)
        lower = -0.8 if name == "one" else -math.inf  # x2 >= -0.8 in phase one only
        x2 = dop.variable(f"x2_{name}", defined_on=t, lower=lower)
        u = dop.variable(f"u_{name}", defined_on=t, lower=-bound, upper=bound)
        dop.constraint(derivative(x1) == x2)
        dop.constraint(derivative(x2) == u - 0.1 * (1 + 2 * x1**2) * x2)
        dop.warmstart(x1, 1.0)
        dop.warmstart(x2, 1.0)
        if name == "one":
            # Keep out of the ellipse centred at (1, 0.4).
            dop.constraint(1 - 9 * (x1 - 1) ** 2 - ((x2 - 0.4) / 0.3) ** 2 <= 0)
            dop.constraint(initial(x1) == 1)
            dop.constraint(initial(x2) == 1)
        states.append((x1, x2))
    (a1, a2), (b1, b2) = states
    dop.constraint(final(a1) == initial(b1))
    dop.constraint(final(a2) == initial(b2))
    dop.objective("min", 5 * (final(b1) ** 2 + final(b2) ** 2))
    return dop


def _waypoint(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    previous = None
    for name, (start, end), (first, last) in (
        ("out", (0.0, 1.0), (0.0, 1.0)),
        ("back", (1.0, 3.0), (1.0, 0.0)),
    ):
        t = dop.phase(name)
        dop.constraint(initial(t) == start)
        dop.constraint(final(t) == end)
        x = dop.variable(f"x_{name}", defined_on=t)
        v = dop.variable(f"v_{name}", defined_on=t)
        u = dop.variable(f"u_{name}", defined_on=t)
        dop.constraint(derivative(x) == v)
        dop.constraint(derivative(v) == u)
        dop.warmstart(x, _line(start, end, first, last))
        if previous is None:
            dop.constraint(initial(x) == 0)
            dop.constraint(initial(v) == 0)
            dop.constraint(final(x) == 1)  # the waypoint
            energy = integral(u**2)
        else:
            dop.constraint(final(previous[0]) == initial(x))
            dop.constraint(final(previous[1]) == initial(v))
            dop.constraint(final(x) == 0)
            dop.constraint(final(v) == 0)
            energy = energy + integral(u**2)
        previous = (x, v)
    dop.objective("min", energy)
    return dop


def _brachistochrone_two_phase(optimizer: Optimizer) -> DynModel:
    gravity = 9.81
    dop = DynModel(optimizer)
    previous: tuple[Phase, Variable, Variable, Variable] | None = None
    for name, (start, end) in (("upper", (0.0, 0.4)), ("lower", (0.4, 1.0))):
        t = dop.phase(name)
        dop.warmstart(initial(t), start)
        dop.warmstart(final(t), end)
        x = dop.variable(f"x_{name}", defined_on=t)
        y = dop.variable(f"y_{name}", defined_on=t)  # downward
        v = dop.variable(f"v_{name}", defined_on=t)
        theta = dop.variable(f"theta_{name}", defined_on=t, lower=0, upper=pi)
        dop.constraint(derivative(x) == v * cos(theta))
        dop.constraint(derivative(y) == v * sin(theta))
        dop.constraint(derivative(v) == gravity * sin(theta))
        dop.warmstart(x, lambda time: time)
        dop.warmstart(y, lambda time: time)
        dop.warmstart(v, lambda time: math.sqrt(2 * gravity) * time)
        dop.warmstart(theta, 0.8)
        if previous is None:
            dop.constraint(initial(t) == 0)
            for state in (x, y, v):
                dop.constraint(initial(state) == 0)
            dop.constraint(final(x) == 0.5)  # the phases meet where the bead crosses x = 1/2
        else:
            dop.constraint(final(previous[0]) == initial(t))  # a free, linked interior time
            for before, after in zip(previous[1:], (x, y, v)):
                dop.constraint(final(before) == initial(after))
            dop.constraint(final(t) <= 10)
            dop.constraint(final(x) == 1)
            dop.constraint(final(y) == 1)
        previous = (t, x, y, v)
    assert previous is not None
    dop.objective("min", final(previous[0]))
    return dop


PROBLEMS: list[LibraryProblem] = [
    LibraryProblem(
        name="goddard_three_phase",
        build=_goddard,
        # Published to 8 digits (resolution 3e-8 relative), enough for 1e-6.
        optimum=18550.872,
        source="Goddard rocket in three phases, Betts (2010) section 4.14 (examples/goddard.py)",
        reference="published: Betts (2010) section 4.14, h(tf) = 18550.872 ft",
        features=frozenset(
            {"multi-phase", "free-time", "singular", "path-constraint", "mayer", "maximise"}
        ),
    ),
    LibraryProblem(
        name="schwartz_two_phase",
        build=_schwartz,
        # The origin is reachable in phase two: J* = 0. LGR(5) on 100 and 200 intervals per
        # phase: 0 to 1e-21; PSOPT's example prints 4.6e-15.
        optimum=0.0,
        source="Schwartz (1996) two-phase problem, GPOPS-II's example (Patterson & Rao 2014)",
        reference="casadi: benchmarks/references/schwartz.py",
        features=frozenset({"multi-phase", "path-constraint", "state-constrained", "mayer"}),
        held_out=True,
        # 0.7 s and 1.9 s measured on a shared 2-core machine
    ),
    LibraryProblem(
        name="waypoint_spline",
        build=_waypoint,
        optimum=10.125,  # waypoint_optimum() = 81/8
        source="least-energy double integrator through a waypoint, in two phases",
        reference="closed form: two cubics, the waypoint slope 3/4, J* = 81/8 (waypoint_optimum)",
        features=frozenset({"multi-phase", "smooth", "lagrange"}),
    ),
    LibraryProblem(
        name="brachistochrone_two_phase",
        build=_brachistochrone_two_phase,
        # The cycloid to (1, 1) crosses x = 1/2 once, so the split does not bind: the optimum
        # is brachistochrone_time(1, 1) of judo.problems.free_time (g = 9.81).
        optimum=0.582895463155,
        source="Bernoulli's brachistochrone to (1, 1) in two phases linked at x = 1/2",
        reference="closed form: the cycloid's end angle by brentq (brachistochrone_time)",
        features=frozenset({"multi-phase", "free-time", "smooth", "mayer"}),
    ),
]
