"""Library problems with a free final time.

The brachistochrone, Zermelo's problem (with tight and with loose time bounds), linear tangent
steering, a minimum-time transfer on an energy budget with the final time bounded only by
1e6, the COPS hang glider and the Space Shuttle seed.

>>> from judo.problems.free_time import PROBLEMS, brachistochrone_time
>>> from judo.interface.testing import MockOptimizer
>>> [problem.name for problem in PROBLEMS][:2]
['brachistochrone', 'zermelo']
>>> round(brachistochrone_time(1.0, 1.0), 12)
0.582895463155
"""

from __future__ import annotations

import math

from judo import DynModel, derivative, final, initial, integral
from judo.interface.functions import cos, exp, pi, sin, sqrt
from judo.interface.optimizer import AbstractOptimizer
from judo.problems._library import LibraryProblem

Optimizer = AbstractOptimizer | type[AbstractOptimizer]

__all__ = ["PROBLEMS", "brachistochrone_time", "energy_limited_time"]

GRAVITY = 9.81


def brachistochrone_time(x_final: float, y_final: float, gravity: float = GRAVITY) -> float:
    """The least time along a cycloid from rest at the origin to (x_final, y_final), y down.

    The cycloid x = R (phi - sin phi), y = R (1 - cos phi) is run at phi = t sqrt(g / R); its
    end angle solves (phi - sin phi) / (1 - cos phi) = x_final / y_final.

    >>> from judo.problems.free_time import brachistochrone_time
    >>> round(brachistochrone_time(1.0, 1.0, 9.81), 6)
    0.582895
    """
    from scipy.optimize import brentq

    ratio = x_final / y_final
    angle = brentq(
        lambda p: (p - math.sin(p)) / (1 - math.cos(p)) - ratio,
        1e-6,
        2 * math.pi - 1e-6,
        xtol=1e-15,
    )
    radius = y_final / (1 - math.cos(angle))
    return angle * math.sqrt(radius / gravity)


def energy_limited_time(energy: float = 1.5, distance: float = 1.0) -> float:
    """The least time of a rest-to-rest double integrator over ``distance`` with
    int u^2 <= ``energy``: in time T the least energy is 12 d^2 / T^3, so T* = (12 d^2 / E)^(1/3).

    >>> from judo.problems.free_time import energy_limited_time
    >>> energy_limited_time()
    2.0
    """
    return round((12 * distance**2 / energy) ** (1 / 3), 15)


def _brachistochrone(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 10)
    x = dop.variable("x", defined_on=t)
    y = dop.variable("y", defined_on=t)  # downward
    v = dop.variable("v", defined_on=t)
    theta = dop.variable("theta", defined_on=t, lower=0, upper=pi)
    dop.constraint(derivative(x) == v * cos(theta))
    dop.constraint(derivative(y) == v * sin(theta))
    dop.constraint(derivative(v) == GRAVITY * sin(theta))
    for condition in (
        initial(x) == 0,
        initial(y) == 0,
        initial(v) == 0,
        final(x) == 1,
        final(y) == 1,
    ):
        dop.constraint(condition)
    dop.objective("min", final(t))
    dop.warmstart(final(t), 1.0)
    dop.warmstart(x, lambda time: time)
    dop.warmstart(y, lambda time: time)
    dop.warmstart(v, lambda time: math.sqrt(2 * GRAVITY) * time)
    dop.warmstart(theta, 0.8)
    return dop


def _zermelo(optimizer: Optimizer, loose: bool = False) -> DynModel:
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    if loose:
        # What a new user may write: a time bracket far wider than the answer.
        dop.constraint(final(t) >= 0.1)
        dop.constraint(final(t) <= 50)
        heading = dop.variable("theta", defined_on=t)
    else:
        dop.constraint(final(t) <= 10)
        heading = dop.variable("theta", defined_on=t, lower=0, upper=2 * pi)
    x = dop.variable("x", defined_on=t)
    y = dop.variable("y", defined_on=t)
    dop.constraint(derivative(x) == cos(heading) - y)  # the current -y, of unit shear
    dop.constraint(derivative(y) == sin(heading))
    for condition in (initial(x) == 3.66, initial(y) == -1.86, final(x) == 0, final(y) == 0):
        dop.constraint(condition)
    dop.objective("min", final(t))
    dop.warmstart(final(t), 5.0)
    dop.warmstart(x, lambda time: 3.66 * (1 - time / 5))
    dop.warmstart(y, lambda time: -1.86 * (1 - time / 5))
    dop.warmstart(heading, 2.0)
    return dop


def _linear_tangent_steering(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 100)
    x1, x2, x3, x4 = (dop.variable(f"x{i}", defined_on=t) for i in range(1, 5))
    u = dop.variable("u", defined_on=t, lower=-pi / 2, upper=pi / 2)
    dop.constraint(derivative(x1) == x3)
    dop.constraint(derivative(x2) == x4)
    dop.constraint(derivative(x3) == 100 * cos(u))
    dop.constraint(derivative(x4) == 100 * sin(u))
    for x in (x1, x2, x3, x4):
        dop.constraint(initial(x) == 0)
    for condition in (final(x2) == 5, final(x3) == 45, final(x4) == 0):
        dop.constraint(condition)
    dop.objective("min", final(t))
    dop.warmstart(final(t), 1.0)
    dop.warmstart(x1, lambda time: 12 * time)
    dop.warmstart(x2, lambda time: 5 * time)
    dop.warmstart(x3, lambda time: 45 * time)
    return dop


def _energy_limited(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 1e6)  # a bound only in name
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for condition in (initial(x) == 0, initial(v) == 0, final(x) == 1, final(v) == 0):
        dop.constraint(condition)
    dop.constraint(integral(u**2) <= 1.5)  # the energy budget
    dop.objective("min", final(t))
    dop.warmstart(final(t), 5.0)
    dop.warmstart(x, lambda time: time / 5)
    return dop


# COPS hang glider data (Dolan, More & Munson 2004, problem 11).
U_M, R_THERMAL = 2.5, 100.0  # the updraft's peak speed and radius
C0, K_DRAG = 0.034, 0.069662  # the drag polar
MASS, AREA, RHO, G0 = 100.0, 14.0, 1.13, 9.80665
GLIDE = (13.2275675, -1.28750052)  # the speed at both ends (vx, vy)


def _hang_glider(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 200)
    x = dop.variable("x", defined_on=t, lower=0)
    y = dop.variable("y", defined_on=t)
    vx = dop.variable("vx", defined_on=t, lower=0)
    vy = dop.variable("vy", defined_on=t)
    lift_coefficient = dop.variable("cL", defined_on=t, lower=0, upper=1.4)
    updraft = dop.expression(
        "ua", U_M * (1 - (x / R_THERMAL - 2.5) ** 2) * exp(-((x / R_THERMAL - 2.5) ** 2))
    )
    relative_vy = dop.expression("Vy", vy - updraft)
    airspeed = dop.expression("vr", sqrt(vx**2 + relative_vy**2))
    lift = dop.expression("L", 0.5 * lift_coefficient * RHO * AREA * airspeed**2)
    drag = dop.expression("D", 0.5 * (C0 + K_DRAG * lift_coefficient**2) * RHO * AREA * airspeed**2)
    dop.constraint(derivative(x) == vx)
    dop.constraint(derivative(y) == vy)
    dop.constraint(derivative(vx) == (-lift * relative_vy - drag * vx) / (MASS * airspeed))
    dop.constraint(derivative(vy) == (lift * vx - drag * relative_vy) / (MASS * airspeed) - G0)
    for condition in (
        initial(x) == 0,
        initial(y) == 1000,
        final(y) == 900,
        initial(vx) == GLIDE[0],
        final(vx) == GLIDE[0],
        initial(vy) == GLIDE[1],
        final(vy) == GLIDE[1],
    ):
        dop.constraint(condition)
    dop.objective("max", final(x))
    # COPS's guess: straight lines, the end speeds held, cL = 1 (tf guessed at 100 s).
    dop.warmstart(final(t), 100.0)
    dop.warmstart(x, lambda time: 12.5 * time)
    dop.warmstart(y, lambda time: 1000 - time)
    dop.warmstart(vx, GLIDE[0])
    dop.warmstart(vy, GLIDE[1])
    dop.warmstart(lift_coefficient, 1.0)
    return dop


def _space_shuttle(optimizer: Optimizer) -> DynModel:
    # examples/space_shuttle.py, the second seed, restated (src does not import examples).
    m = 203000 / 32.174
    rho_0, h_r, r_e, mu = 0.002378, 23800.0, 20902900.0, 0.14076539e17
    a_0, a_1, b_0, b_1, b_2, s = -0.20704, 0.029244, 0.07854, -0.61592e-2, 0.621408e-3, 2690
    deg = pi / 180
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 2500)
    h = dop.variable("h", defined_on=t, lower=0)
    theta = dop.variable("theta", defined_on=t, lower=-89 * deg, upper=89 * deg)
    phi = dop.variable("phi", defined_on=t)
    v = dop.variable("v", defined_on=t, lower=1e-4)
    gamma = dop.variable("gamma", defined_on=t, lower=-89 * deg, upper=89 * deg)
    psi = dop.variable("psi", defined_on=t)
    alpha = dop.variable("alpha", defined_on=t, lower=-90 * deg, upper=90 * deg)
    beta = dop.variable("beta", defined_on=t, lower=-90 * deg, upper=1 * deg)
    for condition in (
        initial(h) == 2.6e5,
        final(h) == 0.8e5,
        initial(theta) == 0,
        initial(phi) == 0,
        initial(v) == 25600,
        final(v) == 2500,
        initial(gamma) == -1 * deg,
        final(gamma) == -5 * deg,
        initial(psi) == 90 * deg,
    ):
        dop.constraint(condition)
    r = dop.expression("r", r_e + h)
    g = dop.expression("g", mu / r**2)
    rho = dop.expression("rho", rho_0 * exp(-h / h_r))
    alpha_deg = dop.expression("alpha_deg", (180 / pi) * alpha)
    lift = dop.expression("L", 0.5 * s * rho * v**2 * (a_0 + a_1 * alpha_deg))
    drag = dop.expression("D", 0.5 * s * rho * v**2 * (b_0 + b_1 * alpha_deg + b_2 * alpha_deg**2))
    dop.constraint(derivative(h) == v * sin(gamma))
    dop.constraint(derivative(theta) == v * cos(gamma) * cos(psi) / r)
    dop.constraint(derivative(phi) == v * cos(gamma) * sin(psi) / (r * cos(theta)))
    dop.constraint(derivative(v) == -drag / m - g * sin(gamma))
    dop.constraint(derivative(gamma) == lift * cos(beta) / (m * v) + cos(gamma) * (v / r - g / v))
    dop.constraint(
        derivative(psi)
        == lift * sin(beta) / (m * v * cos(gamma))
        + v * cos(gamma) * sin(psi) * sin(theta) / (r * cos(theta))
    )
    for variable, start, end in (
        (h, 2.6e5, 0.8e5),
        (theta, 0.0, 45 * deg),
        (phi, 0.0, 50 * deg),
        (v, 25600.0, 2500.0),
        (gamma, -1 * deg, -5 * deg),
        (psi, 90 * deg, -20 * deg),
    ):
        dop.warmstart(variable, lambda time, a=start, b=end: a + time * (b - a) / 2500)
    dop.objective("max", final(theta))
    return dop


PROBLEMS: list[LibraryProblem] = [
    LibraryProblem(
        name="brachistochrone",
        build=_brachistochrone,
        optimum=0.582895463155,  # brachistochrone_time(1, 1), to 12 digits
        source="Bernoulli's brachistochrone, from rest at the origin to (1, 1), y down, g = 9.81",
        reference="closed form: the cycloid's end angle by brentq (brachistochrone_time)",
        features=frozenset({"smooth", "free-time", "mayer"}),
    ),
    LibraryProblem(
        name="zermelo",
        build=_zermelo,
        # LGR(5) on 100 and 200 intervals: 5.457865263560 both (15 digits agree); Bryson &
        # Ho's figure 2.7.3 gives tf = 5.46.
        optimum=5.457865263560,
        source="Zermelo's problem, linear current: Bryson & Ho (1975) section 2.7, fig. 2.7.3",
        reference="casadi: benchmarks/references/zermelo.py",
        features=frozenset({"smooth", "free-time", "mayer"}),
    ),
    LibraryProblem(
        name="zermelo_loose",
        build=lambda optimizer: _zermelo(optimizer, loose=True),
        optimum=5.457865263560,  # as zermelo: the loose bounds do not bind
        source="Zermelo's problem as zermelo, with 0.1 <= tf <= 50 and the heading unbounded",
        reference="casadi: benchmarks/references/zermelo.py",
        features=frozenset({"smooth", "free-time", "mayer"}),
        held_out=False,  # named by the accuracy issue: known while tuning
        fast=True,  # 0.2 s since angle controls are unwrapped (95 s, ITERATION_LIMIT, before)
    ),
    LibraryProblem(
        name="linear_tangent_steering",
        build=_linear_tangent_steering,
        # LGR(5) on 100 and 200 intervals: 0.554570878335 both (16 digits agree); Betts
        # (2010) gives 0.55457088.
        optimum=0.554570878335,
        source="linear tangent steering, Betts (2010) (also GPOPS-II's example)",
        reference="casadi: benchmarks/references/linear_tangent_steering.py",
        features=frozenset({"smooth", "free-time", "mayer"}),
    ),
    LibraryProblem(
        name="energy_limited_min_time",
        build=_energy_limited,
        optimum=2.0,  # energy_limited_time(): (12 / 1.5)^(1/3)
        source="rest-to-rest double integrator in least time on int u^2 <= 1.5, tf <= 1e6",
        reference="closed form: T* = (12 d^2 / E)^(1/3) = 2 (energy_limited_time)",
        features=frozenset({"smooth", "free-time", "integral-constraint", "mayer"}),
        held_out=False,  # named by the accuracy issue: known while tuning
    ),
    LibraryProblem(
        name="hang_glider",
        build=_hang_glider,
        # LGR(5) on 200 and 400 intervals: 1248.031027406, 1248.031027530 (1.0e-10 relative
        # apart, 10 digits); Betts (2010) gives 1248.031026.
        optimum=1248.03102753,
        source="COPS 3.0 (Dolan, More & Munson 2004) problem 11, the hang glider",
        reference="casadi: benchmarks/references/hang_glider.py",
        features=frozenset({"smooth", "free-time", "mayer", "maximise"}),
        fast=False,  # 17 s with today's default solver
        held_out=True,
    ),
    LibraryProblem(
        name="space_shuttle",
        build=_space_shuttle,
        # In radians: 34.1411842692 deg (hand-written Opti Radau(5) of
        # benchmarks/peers/opti.py, 500 intervals, via benchmarks/problems.py; 34.1411838730
        # on 1000, 1.2e-8 apart) times pi / 180. Betts (2010): 34.1412 deg.
        optimum=34.1411842692 * math.pi / 180,
        source="Space Shuttle reentry, max crossrange: Betts (2010) section 6.1, the JuDO seed",
        reference="casadi: benchmarks/peers/opti.py",
        features=frozenset({"free-time", "mayer", "maximise", "many-state", "state-constrained"}),
        # 0.7 s and 2.1 s measured on a shared 2-core machine
    ),
]
