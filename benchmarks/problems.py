"""The benchmark problems as statement data, written once and read by every tool.

Each problem is a single phase on t in [0, tf] (tf fixed, or free with a bound and a guess):
states and controls with bounds, fixed boundary values, guesses, nominal magnitudes (for the
tools that scale by hand), dynamics and objective as plain Python functions of arithmetic and of
``ops.sin``, ``ops.cos``, ``ops.exp``, so that the same function serves CasADi (``ops`` =
``casadi``), NumPy, Pyomo (``pyomo.environ``), GEKKO (the model ``m``) and judo. The reference
objective of each is independent of judo, with its source.

The guesses are those of judo's own rule (``judo.interesso.transcription.starts.node_guess``),
which every
tool is given explicitly: a state's straight line where the problem gives one, else the line
between its fixed initial and final values, else its fixed value, else zero, clipped into the
bounds; controls are constant.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))

import cart_pole  # noqa: E402
import space_shuttle  # noqa: E402


@dataclass(frozen=True)
class State:
    """A state: bounds, fixed initial and final values, a straight-line guess, a nominal."""

    name: str
    lower: float | None = None
    upper: float | None = None
    initial: float | None = None
    final: float | None = None
    guess: tuple[float, float] | None = None  # values at tau = 0 and tau = 1
    nominal: float = 1.0

    def guess_at(self, tau: np.ndarray) -> np.ndarray:
        """The guess at normalised times tau in [0, 1] (judo's rule, see the module)."""
        tau = np.asarray(tau, dtype=float)
        if self.guess is not None:
            start, end = self.guess
        elif self.initial is not None and self.final is not None:
            start, end = self.initial, self.final
        else:
            fixed = self.initial if self.initial is not None else self.final
            start = end = 0.0 if fixed is None else fixed
        values = start + (end - start) * tau
        return np.clip(values, *limits(self))


def limits(variable: State | Control) -> tuple[float, float]:
    """A state's or control's bounds, infinite where it has none."""
    lower = -math.inf if variable.lower is None else variable.lower
    upper = math.inf if variable.upper is None else variable.upper
    return lower, upper


@dataclass(frozen=True)
class Control:
    """A control: bounds, a constant guess, a nominal."""

    name: str
    lower: float | None = None
    upper: float | None = None
    guess: float = 0.0
    nominal: float = 1.0


@dataclass(frozen=True)
class FreeTime:
    """A free final time with an upper bound, a guess and a nominal."""

    upper: float
    guess: float
    nominal: float = 1.0


@dataclass(frozen=True)
class Problem:
    """One benchmark problem (see the module docstring).

    ``dynamics(x, u, ops)`` returns the list of state derivatives; ``lagrange(x, u, ops)`` the
    integrand of the objective and ``mayer(x_final)`` its final-value term (either may be
    None); ``sense`` is "min" or "max"; ``report`` converts the objective into the unit of the
    reference (the shuttle's radians into degrees); ``judo_build(optimizer)`` returns the judo
    model of the problem, unsolved, written as judo's documentation writes it.
    """

    name: str
    states: tuple[State, ...]
    controls: tuple[Control, ...]
    dynamics: Callable
    t_final: float | FreeTime
    reference: float
    source: str
    lagrange: Callable | None = None
    mayer: Callable | None = None
    sense: str = "min"
    report: float = 1.0
    published: float | None = None
    judo_build: Callable | None = field(default=None, repr=False)

    @property
    def free_time(self) -> bool:
        return isinstance(self.t_final, FreeTime)

    @property
    def tf_guess(self) -> float:
        return self.t_final.guess if self.free_time else self.t_final

    def relative_error(self, objective: float) -> float:
        """|objective - reference| / |reference|, nan for a missing objective."""
        if objective is None or not math.isfinite(objective):
            return math.nan
        return abs(objective - self.reference) / abs(self.reference)


# ---- Cart-pole swing-up (the first seed; examples/cart_pole.py) -----------------------------


def cart_pole_dynamics(x, u, ops):  # noqa: ANN001, ANN201
    g, l, m1, m2 = cart_pole.g, cart_pole.l, cart_pole.m_1, cart_pole.m_2
    _, nu, theta, omega = x
    s, c = ops.sin(theta), ops.cos(theta)
    den = m1 + m2 * s**2
    return [
        nu,
        (l * m2 * s * omega**2 + u[0] + m2 * g * c * s) / den,
        omega,
        (-l * m2 * c * s * omega**2 - u[0] * c - (m1 + m2) * g * s) / (l * den),
    ]


CART_POLE = Problem(
    name="cart_pole",
    states=(
        State("r", lower=0.0, upper=cart_pole.r_max, initial=0.0, final=1.0, guess=(0.0, 1.0)),
        State("nu", initial=0.0, final=0.0),
        State("theta", initial=0.0, final=math.pi, guess=(0.0, math.pi)),
        State("omega", initial=0.0, final=0.0),
    ),
    controls=(Control("u", lower=-cart_pole.u_max, upper=cart_pole.u_max),),
    dynamics=cart_pole_dynamics,
    t_final=cart_pole.t_f,
    lagrange=lambda x, u, ops: u[0] ** 2,
    # Hand-written Opti Radau(5) (``python benchmarks/peers/opti.py``): 58.8076674590 on 1000
    # intervals, 58.8076674588 on 2000 (3e-12 relative apart). The seed document gives 58.80767.
    reference=58.8076674588,
    published=58.80767,
    source="Opti Radau(5), 2000 intervals; seed document 58.80767",
    judo_build=lambda optimizer: cart_pole.build(optimizer)[0],
)


# ---- Space Shuttle reentry (the second seed; examples/space_shuttle.py, Betts 2010) ---------


def shuttle_dynamics(x, u, ops):  # noqa: ANN001, ANN201
    ss = space_shuttle
    h, theta, _, v, gamma, psi = x
    alpha, beta = u
    r = ss.R_e + h
    g = ss.mu / r**2
    rho = ss.rho_0 * ops.exp(-h / ss.h_r)
    alpha_deg = (180 / math.pi) * alpha
    q = 0.5 * ss.S * rho * v**2
    lift = q * (ss.a_0 + ss.a_1 * alpha_deg)
    drag = q * (ss.b_0 + ss.b_1 * alpha_deg + ss.b_2 * alpha_deg**2)
    return [
        v * ops.sin(gamma),
        v * ops.cos(gamma) * ops.cos(psi) / r,
        v * ops.cos(gamma) * ops.sin(psi) / (r * ops.cos(theta)),
        -drag / ss.m - g * ops.sin(gamma),
        lift * ops.cos(beta) / (ss.m * v) + ops.cos(gamma) * (v / r - g / v),
        lift * ops.sin(beta) / (ss.m * v * ops.cos(gamma))
        + v * ops.cos(gamma) * ops.sin(psi) * ops.sin(theta) / (r * ops.cos(theta)),
    ]


DEG = math.pi / 180
# The guesses are examples/space_shuttle.py's straight lines over [0, 2500] s, the final-time
# guess 2500 s, so they run from the initial values at tau = 0 to the lines' ends at tau = 1.
# Altitude and speed are scaled by their initial values, the final time by 1000 s; the angles
# are of order one in radians (see benchmarks/peers/opti.py on why not their bounds).
SPACE_SHUTTLE = Problem(
    name="space_shuttle",
    states=(
        State("h", lower=0.0, initial=2.6e5, final=0.8e5, guess=(2.6e5, 0.8e5), nominal=2.6e5),
        State("theta", lower=-89 * DEG, upper=89 * DEG, initial=0.0, guess=(0.0, 45 * DEG)),
        State("phi", initial=0.0, guess=(0.0, 50 * DEG)),
        State(
            "v", lower=1e-4, initial=25600.0, final=2500.0, guess=(25600.0, 2500.0), nominal=2.56e4
        ),  # fmt: skip
        State(
            "gamma",
            lower=-89 * DEG,
            upper=89 * DEG,
            initial=-1 * DEG,
            final=-5 * DEG,
            guess=(-1 * DEG, -5 * DEG),
        ),  # fmt: skip
        State("psi", initial=90 * DEG, guess=(90 * DEG, -20 * DEG)),
    ),
    controls=(
        Control("alpha", lower=-90 * DEG, upper=90 * DEG),
        Control("beta", lower=-90 * DEG, upper=1 * DEG),
    ),
    dynamics=shuttle_dynamics,
    t_final=FreeTime(upper=2500.0, guess=2500.0, nominal=1000.0),
    mayer=lambda xf: xf[1],
    sense="max",
    report=180 / math.pi,
    # Betts (2010) publishes 34.1412 deg (tf = 2008.59 s), only 1.5e-6 relative resolution;
    # the reference is the hand-written Opti Radau(5) (``python benchmarks/peers/opti.py``):
    # 34.1411842692 deg on 500 intervals (tf = 2008.595 s), 34.1411838730 on 1000 (1.2e-8
    # relative below: IPOPT's tolerance, not the mesh, is what is left at these sizes).
    reference=34.1411842692,
    published=34.1412,
    source="Opti Radau(5), 500 intervals; Betts (2010) 34.1412 deg",
    judo_build=lambda optimizer: space_shuttle.build(optimizer)[0],
)


# ---- Literature problems with independent optima ----------------------------------------------


def judo_model(problem: Problem, optimizer: object):  # noqa: ANN201
    """A judo model of a statement, written as judo's examples write one (used for the
    literature problems; the seeds use examples/)."""
    import judo
    from judo import DynModel, derivative, final, initial, integral, warmstart

    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    if problem.free_time:
        dop.constraint(final(t) <= problem.t_final.upper)
        dop.warmstart(final(t), problem.t_final.guess)
    else:
        dop.constraint(final(t) == problem.t_final)
    tf = problem.tf_guess
    x = []
    for state in problem.states:
        variable = dop.variable(state.name, defined_on=t, **_bounds(state))
        if state.initial is not None:
            dop.constraint(initial(variable) == state.initial)
        if state.final is not None:
            dop.constraint(final(variable) == state.final)
        if state.guess is not None:
            warmstart(dop, lambda time, s=state: s.guess_at(time / tf), variable)
        x.append(variable)
    u = [dop.variable(c.name, defined_on=t, start=c.guess, **_bounds(c)) for c in problem.controls]
    for variable, rate in zip(x, problem.dynamics(x, u, judo)):
        dop.constraint(derivative(variable) == rate)
    objective = 0
    if problem.lagrange is not None:
        objective = objective + integral(problem.lagrange(x, u, judo))
    if problem.mayer is not None:
        objective = objective + problem.mayer([final(variable) for variable in x])
    dop.objective(problem.sense, objective)
    return dop


def _bounds(variable: State | Control) -> dict:
    """The bounds that a variable has, as keyword arguments (judo takes no None)."""
    bounds = {"lower": variable.lower, "upper": variable.upper}
    return {key: value for key, value in bounds.items() if value is not None}


def _literature(**kwargs) -> Problem:  # noqa: ANN003
    problem = Problem(**kwargs)
    object.__setattr__(problem, "judo_build", lambda optimizer: judo_model(problem, optimizer))
    return problem


BRYSON_DENHAM = _literature(
    # Bryson & Ho (1975), section 3.11: for l <= 1/6, J* = 4 / (9 l) = 4 at l = 1/9.
    name="bryson_denham",
    states=(State("x", upper=1 / 9, initial=0.0, final=0.0), State("v", initial=1.0, final=-1.0)),
    controls=(Control("u"),),
    dynamics=lambda x, u, ops: [x[1], u[0]],
    t_final=1.0,
    lagrange=lambda x, u, ops: 0.5 * u[0] ** 2,
    reference=4.0,
    source="Bryson & Ho (1975) 3.11: J = 4 / (9 l), l = 1/9",
)

HYPERSENSITIVE = _literature(
    # Rao & Mease (2000) with tf = 20: the cost from scipy's solve_bvp on Pontryagin's
    # conditions (tests/interesso/test_literature.py), 4.3e-9 below the closed-form tf -> oo
    # limit.
    name="hypersensitive",
    states=(State("x", initial=1.0, final=1.5),),
    controls=(Control("u"),),
    dynamics=lambda x, u, ops: [-(x[0] ** 3) + u[0]],
    t_final=20.0,
    lagrange=lambda x, u, ops: 0.5 * (x[0] ** 2 + u[0] ** 2),
    reference=3.3620569006655,
    source="Rao & Mease (2000), tf = 20; solve_bvp on the necessary conditions",
)


def brachistochrone_time(x_final: float, y_final: float, gravity: float) -> float:
    """The least time along a cycloid from rest at the origin to (x_final, y_final), y down.

    The cycloid x = R (phi - sin phi), y = R (1 - cos phi) is traversed at phi = t sqrt(g / R);
    its end angle solves (phi - sin phi) / (1 - cos phi) = x_final / y_final.
    """
    ratio = x_final / y_final
    phi = brentq(lambda p: (p - math.sin(p)) / (1 - math.cos(p)) - ratio, 1e-6, 2 * math.pi - 1e-6)
    radius = y_final / (1 - math.cos(phi))
    return phi * math.sqrt(radius / gravity)


GRAVITY = 9.81
BRACHISTOCHRONE = _literature(
    # Bernoulli's problem, y downward: x' = v cos(theta), y' = v sin(theta), v' = g sin(theta),
    # from rest at the origin to (1, 1), least time; the optimum is the cycloid's (closed form).
    name="brachistochrone",
    states=(
        State("x", initial=0.0, final=1.0),
        State("y", initial=0.0, final=1.0),
        State("v", initial=0.0, guess=(0.0, math.sqrt(2 * GRAVITY))),
    ),
    controls=(Control("theta", lower=0.0, upper=math.pi, guess=0.8),),
    dynamics=lambda x, u, ops: [
        x[2] * ops.cos(u[0]),
        x[2] * ops.sin(u[0]),
        GRAVITY * ops.sin(u[0]),
    ],  # fmt: skip
    t_final=FreeTime(upper=10.0, guess=1.0),
    mayer=None,
    lagrange=lambda x, u, ops: 1.0 + 0.0 * x[0],  # the time, as an integral
    reference=brachistochrone_time(1.0, 1.0, GRAVITY),
    source="cycloid, closed form (root of (phi - sin phi) / (1 - cos phi) = 1)",
)

PROBLEMS = {p.name: p for p in (CART_POLE, SPACE_SHUTTLE, BRYSON_DENHAM, HYPERSENSITIVE,
                                BRACHISTOCHRONE)}  # fmt: skip


def chosen(parser: argparse.ArgumentParser, names: list[str]) -> list[str]:
    """The problems ``names`` from the command line, all of :data:`PROBLEMS` if none; an
    unknown name is ``parser``'s error (it exits).

    >>> chosen(argparse.ArgumentParser(), ["cart_pole"])
    ['cart_pole']
    """
    unknown = set(names) - set(PROBLEMS)
    if unknown:
        known = ", ".join(PROBLEMS)
        parser.error(f"no problem {', '.join(sorted(unknown))}; the problems: {known}")
    return names or list(PROBLEMS)
