"""Library problems with smooth optimal solutions on a fixed horizon.

Linear-quadratic problems with Riccati answers, the minimum-energy double integrator, the
Rayleigh and van der Pol control problems, Bryson and Ho's maximum-radius orbit transfer, a
parameter fit, two integral-constraint problems (the COPS hanging chain and Dido's problem) and
the cart-pole seed.

>>> from judo.problems.smooth import PROBLEMS
>>> from judo.interface.testing import MockOptimizer
>>> [problem.name for problem in PROBLEMS][:3]
['lqr_scalar', 'lqr_bolza', 'min_energy_double_integrator']
>>> problem = PROBLEMS[0]
>>> problem.build(MockOptimizer).optimize()
"""

from __future__ import annotations

import math

from judo import DynModel, derivative, final, initial, integral
from judo.interface.functions import cos, pi, sin, sqrt
from judo.interface.optimizer import AbstractOptimizer
from judo.problems._library import LibraryProblem

Optimizer = AbstractOptimizer | type[AbstractOptimizer]

__all__ = [
    "PROBLEMS",
    "lqr_optimum",
    "bolza_optimum",
    "catenary_optimum",
    "dido_optimum",
    "fit_optimum",
]


# ---- closed forms ----------------------------------------------------------------------------


def lqr_optimum() -> float:
    """J* of x' = x + u, x(0) = 1, min 1/2 int_0^1 (x^2 + u^2): 1/2 P(0) from the Riccati ODE.

    -P' = 2 P + 1 - P^2 with P(1) = 0; with z = P - 1, z' = z^2 - 2, so
    z = -sqrt2 tanh(sqrt2 (t - c)) and z(1) = -1 gives 1 - c = atanh(1 / sqrt2) / sqrt2.

    >>> from judo.problems.smooth import lqr_optimum
    >>> round(lqr_optimum(), 12)
    0.844749195797
    """
    root2 = math.sqrt(2.0)
    c = 1 - math.atanh(1 / root2) / root2
    return 0.5 * (1 + root2 * math.tanh(root2 * c))


def bolza_optimum(weight: float = 2.0, horizon: float = 1.0) -> float:
    """J* of x' = u, x(0) = 1, min 1/2 s x(T)^2 + 1/2 int_0^T (x^2 + u^2), for s > 1.

    -P' = 1 - P^2 with P(T) = s: P = coth(T - t + acoth(s)), J* = 1/2 P(0).

    >>> from judo.problems.smooth import bolza_optimum
    >>> round(bolza_optimum(), 12)
    0.547242974874
    """
    phase = 0.5 * math.log((weight + 1) / (weight - 1))  # acoth(s)
    return 0.5 / math.tanh(horizon + phase)


def catenary_optimum(length: float = 4.0) -> float:
    """J* of the COPS hanging chain of ``length`` between heights 1 and 3 on [0, 1].

    The optimum is a catenary x = a cosh((t - b) / a) + c; its three constants solve the two
    end heights and the length (scipy's fsolve), and the potential energy
    int x sqrt(1 + x'^2) dt = a^2 [s / 2 + sinh(2 s) / 4] + a c [sinh s] over s = (t - b) / a.

    >>> from judo.problems.smooth import catenary_optimum
    >>> round(catenary_optimum(), 9)
    5.068480111
    """
    from scipy.optimize import fsolve

    def conditions(v: list[float]) -> list[float]:
        a, b, c = v
        return [
            a * math.cosh(-b / a) + c - 1,
            a * math.cosh((1 - b) / a) + c - 3,
            a * (math.sinh((1 - b) / a) - math.sinh(-b / a)) - length,
        ]

    a, b, c = (float(v) for v in fsolve(conditions, [0.3, 0.3, -1.0], xtol=1e-12))
    s0, s1 = -b / a, (1 - b) / a

    def energy(s: float) -> float:
        return a * a * (s / 2 + math.sinh(2 * s) / 4) + a * c * math.sinh(s)

    return energy(s1) - energy(s0)


def dido_optimum(length: float = 1.2) -> float:
    """The largest area between [0, 1] and a curve of ``length`` joining its ends: a circular
    segment, of half-angle alpha with alpha / sin(alpha) = length and radius 1 / (2 sin alpha),
    area R^2 (alpha - sin(alpha) cos(alpha)).

    >>> from judo.problems.smooth import dido_optimum
    >>> round(dido_optimum(), 12)
    0.199385075454
    """
    from scipy.optimize import brentq

    alpha = brentq(lambda a: a / math.sin(a) - length, 1e-3, math.pi - 1e-3, xtol=1e-15)
    radius = 0.5 / math.sin(alpha)
    return radius**2 * (alpha - math.sin(alpha) * math.cos(alpha))


def fit_optimum() -> float:
    """J* of the fit of x' = -p x, x(0) = 1 to the line 1 - t: min over p of
    int_0^1 (exp(-p t) - 1 + t)^2 dt, in closed form in p and minimised by scipy.

    >>> from judo.problems.smooth import fit_optimum
    >>> round(fit_optimum(), 12)
    0.006581794351
    """
    from scipy.optimize import minimize_scalar

    def cost(p: float) -> float:
        e1, e2 = math.exp(-p), math.exp(-2 * p)
        square = (1 - e2) / (2 * p)  # int exp(-2 p t)
        first = (1 - e1) / p  # int exp(-p t)
        moment = (1 - e1 * (1 + p)) / p**2  # int t exp(-p t)
        return square + 1 / 3 - 2 * (first - moment)

    return float(
        minimize_scalar(cost, bounds=(0.1, 10.0), method="bounded", options={"xatol": 1e-12}).fun
    )


# ---- builders --------------------------------------------------------------------------------


def _fixed_phase(dop: DynModel, tf: float):  # noqa: ANN202
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == tf)
    return t


def _lqr(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    t = _fixed_phase(dop, 1.0)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == x + u)
    dop.constraint(initial(x) == 1)
    dop.objective("min", integral(0.5 * (x**2 + u**2)))
    dop.warmstart(x, 1.0)
    return dop


def _lqr_bolza(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    t = _fixed_phase(dop, 1.0)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == 1)
    dop.objective("min", 0.5 * 2.0 * final(x) ** 2 + integral(0.5 * (x**2 + u**2)))
    dop.warmstart(x, 1.0)
    return dop


def _min_energy(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    t = _fixed_phase(dop, 1.0)
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for condition in (initial(x) == 0, initial(v) == 0, final(x) == 1, final(v) == 0):
        dop.constraint(condition)
    dop.objective("min", integral(u**2))
    dop.warmstart(x, lambda time: time)
    return dop


def _rayleigh(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    t = _fixed_phase(dop, 4.5)
    x1 = dop.variable("x1", defined_on=t)
    x2 = dop.variable("x2", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x1) == x2)
    dop.constraint(derivative(x2) == -x1 + x2 * (1.4 - 0.14 * x2**2) + 4 * u)
    dop.constraint(initial(x1) == -5)
    dop.constraint(initial(x2) == -5)
    dop.objective("min", integral(u**2 + x1**2))
    for x in (x1, x2):
        dop.warmstart(x, lambda time: -5 + 5 * time / 4.5)
    return dop


def _van_der_pol(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    t = _fixed_phase(dop, 5.0)
    x1 = dop.variable("x1", defined_on=t)
    x2 = dop.variable("x2", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x1) == x2)
    dop.constraint(derivative(x2) == -x1 + (1 - x1**2) * x2 + u)
    dop.constraint(initial(x1) == 1)
    dop.constraint(initial(x2) == 0)
    dop.constraint(final(x2) - final(x1) + 1 == 0)
    dop.objective("min", integral(0.5 * (x1**2 + x2**2 + u**2)))
    dop.warmstart(x1, 1.0)
    return dop


ORBIT_TF = 3.32


def _orbit_transfer(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    t = _fixed_phase(dop, ORBIT_TF)
    r = dop.variable("r", defined_on=t, lower=0.5)  # radius (Earth's orbit = 1)
    w = dop.variable("w", defined_on=t)  # radial speed
    v = dop.variable("v", defined_on=t)  # tangential speed
    phi = dop.variable("phi", defined_on=t)  # thrust direction, unbounded
    mass = dop.expression("m", 1 - 0.0749 * t)
    dop.constraint(derivative(r) == w)
    dop.constraint(derivative(w) == v**2 / r - 1 / r**2 + 0.1405 * sin(phi) / mass)
    dop.constraint(derivative(v) == -w * v / r + 0.1405 * cos(phi) / mass)
    for condition in (initial(r) == 1, initial(w) == 0, initial(v) == 1, final(w) == 0):
        dop.constraint(condition)
    dop.constraint(final(v) == sqrt(1 / final(r)))  # a circular final orbit
    dop.objective("max", final(r))
    # Straight lines: out to r = 1.5, slowing down, the thrust turning through outward.
    dop.warmstart(r, lambda time: 1 + 0.5 * time / ORBIT_TF)
    dop.warmstart(v, lambda time: 1 - 0.2 * time / ORBIT_TF)
    dop.warmstart(phi, lambda time: 0.5 + 4 * time / ORBIT_TF)
    return dop


def _parameter_fit(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    t = _fixed_phase(dop, 1.0)
    x = dop.variable("x", defined_on=t)
    p = dop.variable("p", lower=0.1, upper=10.0)  # the decay rate: a static parameter
    dop.constraint(derivative(x) == -p * x)
    dop.constraint(initial(x) == 1)
    dop.objective("min", integral((x - (1 - t)) ** 2))
    dop.warmstart(p, 1.0)
    dop.warmstart(x, lambda time: 1 - time)
    return dop


def _hanging_chain(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    t = _fixed_phase(dop, 1.0)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == 1)
    dop.constraint(final(x) == 3)
    dop.constraint(integral(sqrt(1 + u**2)) == 4)  # the chain's length
    dop.objective("min", integral(x * sqrt(1 + u**2)))  # its potential energy
    # COPS's guess: a parabola through both ends, and its slope.
    dop.warmstart(x, lambda time: 4 * time**2 - 2 * time + 1)
    dop.warmstart(u, lambda time: 8 * (time - 0.25))
    return dop


def _dido(optimizer: Optimizer) -> DynModel:
    dop = DynModel(optimizer)
    t = _fixed_phase(dop, 1.0)  # t is the abscissa along the chord
    y = dop.variable("y", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(y) == u)
    dop.constraint(initial(y) == 0)
    dop.constraint(final(y) == 0)
    dop.constraint(integral(sqrt(1 + u**2)) == 1.2)  # the curve's length
    dop.objective("max", integral(y))
    dop.warmstart(y, lambda time: time * (1 - time))
    dop.warmstart(u, lambda time: 1 - 2 * time)
    return dop


def _cart_pole(optimizer: Optimizer) -> DynModel:
    # examples/cart_pole.py, the first seed, restated here (src does not import examples).
    g, l, m1, m2 = 9.81, 0.5, 1.0, 0.3
    dop = DynModel(optimizer)
    t = _fixed_phase(dop, 2.0)
    r = dop.variable("r", defined_on=t, lower=0, upper=2)
    nu = dop.variable("nu", defined_on=t)
    theta = dop.variable("theta", defined_on=t)
    omega = dop.variable("omega", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-20, upper=20)
    for x, x0, xf in ((r, 0, 1), (nu, 0, 0), (theta, 0, pi), (omega, 0, 0)):
        dop.constraint(initial(x) == x0)
        dop.constraint(final(x) == xf)
    den = m1 + m2 * sin(theta) ** 2
    dop.constraint(derivative(r) == nu)
    dop.constraint(
        derivative(nu)
        == (l * m2 * sin(theta) * omega**2 + u + m2 * g * cos(theta) * sin(theta)) / den
    )
    dop.constraint(derivative(theta) == omega)
    dop.constraint(
        derivative(omega)
        == (
            -l * m2 * cos(theta) * sin(theta) * omega**2
            - u * cos(theta)
            - (m1 + m2) * g * sin(theta)
        )
        / (l * den)
    )
    dop.objective("min", integral(u**2))
    dop.warmstart(r, lambda time: time / 2)
    dop.warmstart(theta, lambda time: pi * time / 2)
    return dop


# ---- the problems ----------------------------------------------------------------------------

PROBLEMS: list[LibraryProblem] = [
    LibraryProblem(
        name="lqr_scalar",
        build=_lqr,
        optimum=0.844749195797,  # lqr_optimum(), to 12 digits
        source="scalar LQR (e.g. Bryson & Ho 1975, ch. 5): x' = x + u, min 1/2 int (x^2 + u^2)",
        reference="closed form: Riccati ODE solved analytically (smooth.lqr_optimum)",
        features=frozenset({"smooth", "lagrange"}),
    ),
    LibraryProblem(
        name="lqr_bolza",
        build=_lqr_bolza,
        optimum=0.547242974874,  # bolza_optimum(), to 12 digits
        source="scalar LQR with a terminal weight s = 2 (Bryson & Ho 1975, ch. 5)",
        reference="closed form: P = coth(T - t + acoth s) (smooth.bolza_optimum)",
        features=frozenset({"smooth", "bolza"}),
        held_out=True,
    ),
    LibraryProblem(
        name="min_energy_double_integrator",
        build=_min_energy,
        optimum=12.0,  # u = 6 - 12 t
        source="rest-to-rest double integrator, unit distance in unit time, min int u^2",
        reference="closed form: u = 6 - 12 t, J* = 12",
        features=frozenset({"smooth", "lagrange"}),
    ),
    LibraryProblem(
        name="rayleigh",
        build=_rayleigh,
        # LGR(5) on 200 and 400 intervals: 29.748931340120 both (14 digits agree).
        optimum=29.748931340120,
        source="Rayleigh problem without control bounds (Maurer & Augustin 2001), tf = 4.5",
        reference="casadi: benchmarks/references/rayleigh.py",
        features=frozenset({"smooth", "lagrange"}),
        held_out=True,
    ),
    LibraryProblem(
        name="van_der_pol",
        build=_van_der_pol,
        # LGR(5) on 200 and 400 intervals: 1.839477326411 both (14 digits agree).
        optimum=1.839477326411,
        source="van der Pol control, Vlassenbroeck & Van Dooren (1988), IEEE TAC 33(4)",
        reference="casadi: benchmarks/references/van_der_pol.py",
        features=frozenset({"smooth", "lagrange"}),
        held_out=True,
    ),
    LibraryProblem(
        name="orbit_transfer",
        build=_orbit_transfer,
        # LGR(5) on 100 and 200 intervals: 1.525277700649 both (13 digits agree); Bryson & Ho
        # give 1.525.
        optimum=1.525277700649,
        source="Bryson & Ho (1975) section 2.5: maximum-radius orbit transfer, tf = 3.32",
        reference="casadi: benchmarks/references/orbit_transfer.py",
        features=frozenset({"smooth", "mayer", "maximise"}),
        fast=True,  # 0.4 s since angle controls are unwrapped (303 s, ITERATION_LIMIT, before)
    ),
    LibraryProblem(
        name="parameter_fit",
        build=_parameter_fit,
        optimum=0.006581794351,  # fit_optimum(), to 12 digits
        source="least-squares fit of a decay rate p: x' = -p x to the line 1 - t on [0, 1]",
        reference="closed form: the cost in closed form in p, minimised (smooth.fit_optimum)",
        features=frozenset({"smooth", "parameter", "lagrange"}),
    ),
    LibraryProblem(
        name="hanging_chain",
        build=_hanging_chain,
        # catenary_optimum(): 5.0684801110 (COPS: 5.06848). A hand-written LGR(5) collocation
        # with IPOPT does not confirm it: from COPS's guess it diverges, from a straight line it
        # stops at a spurious 4.5879 on 50 intervals (the quadrature of the length lets u
        # oscillate between the nodes), so only the closed form is the reference.
        optimum=5.068480111,
        source="COPS 3.0 (Dolan, More & Munson 2004) problem 4, the hanging chain, L = 4",
        reference="closed form: the catenary's constants by fsolve (smooth.catenary_optimum)",
        features=frozenset({"smooth", "integral-constraint", "lagrange"}),
        fast=True,  # 1.3 s, rescued onto Gauss points (4.9 s to ITERATION_LIMIT before)
    ),
    LibraryProblem(
        name="dido",
        build=_dido,
        optimum=0.199385075454,  # dido_optimum(), to 12 digits
        source="Dido's isoperimetric problem over a chord of 1, curve length 1.2",
        reference="closed form: a circular segment (smooth.dido_optimum)",
        features=frozenset({"smooth", "integral-constraint", "maximise", "lagrange"}),
        held_out=True,
    ),
    LibraryProblem(
        name="cart_pole",
        build=_cart_pole,
        # Hand-written Opti Radau(5) (benchmarks/peers/opti.py, via benchmarks/problems.py):
        # 58.8076674590 on 1000 intervals, 58.8076674588 on 2000 (3e-12 apart); the seed
        # document gives 58.80767.
        optimum=58.8076674588,
        source="cart-pole swing-up, the JuDO seed (examples/cart_pole.py)",
        reference="casadi: benchmarks/peers/opti.py",
        features=frozenset({"smooth", "lagrange", "state-constrained"}),
    ),
]
