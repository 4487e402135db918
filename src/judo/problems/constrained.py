"""Library problems with state and path constraints that become active.

Each builder makes the model on any optimizer, with a straight-line guess, unsolved:

>>> from judo.problems.constrained import PROBLEMS, bryson_denham_ninth
>>> from judo.interface.testing import MockOptimizer
>>> dop = bryson_denham_ninth(MockOptimizer)
>>> [problem.name for problem in PROBLEMS][:2]
['bryson_denham_ninth', 'bryson_denham_sixth']
"""

from __future__ import annotations

import math
from typing import Any

from judo import DynModel, derivative, final, initial, integral
from judo.interface.functions import exp
from judo.problems._library import LibraryProblem

__all__ = [
    "PROBLEMS",
    "bryson_denham_ninth",
    "bryson_denham_sixth",
    "speed_limited_transfer",
    "alp_rider",
    "rayleigh_mixed",
    "saturated_min_energy",
]


def _bryson_denham(optimizer: Any, limit: float) -> DynModel:
    """x'' = u, x <= limit, (x, v) from (0, 1) to (0, -1) in unit time, min 1/2 int u^2."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t, upper=limit)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for condition in (initial(x) == 0, initial(v) == 1, final(x) == 0, final(v) == -1):
        dop.constraint(condition)
    dop.objective("min", integral(0.5 * u**2))
    dop.warmstart(v, lambda time: 1.0 - 2.0 * time)
    dop.warmstart(u, -2.0)
    return dop


def bryson_denham_ninth(optimizer: Any) -> DynModel:
    """Bryson-Denham with l = 1/9: a boundary arc x = l on [3 l, 1 - 3 l]; J = 4 / (9 l) = 4.

    >>> from judo.problems.constrained import bryson_denham_ninth
    >>> from judo.interface.testing import MockOptimizer
    >>> bryson_denham_ninth(MockOptimizer).optimize()
    """
    return _bryson_denham(optimizer, 1 / 9)


def bryson_denham_sixth(optimizer: Any) -> DynModel:
    """Bryson-Denham with l = 1/6, where the boundary arc shrinks to a touch point: J = 8/3.

    >>> from judo.problems.constrained import bryson_denham_sixth
    >>> from judo.interface.testing import MockOptimizer
    >>> bryson_denham_sixth(MockOptimizer).optimize()
    """
    return _bryson_denham(optimizer, 1 / 6)


def speed_limited_transfer(optimizer: Any) -> DynModel:
    """Rest to rest over unit distance in unit time, min 1/2 int u^2, with v <= 1.2.

    Unconstrained, v = 6 t (1 - t) peaks at 1.5; the limit makes a boundary arc v = 1.2 on
    [1/4, 3/4] (a first-order state constraint).

    >>> from judo.problems.constrained import speed_limited_transfer
    >>> from judo.interface.testing import MockOptimizer
    >>> speed_limited_transfer(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(v <= 1.2)  # a path constraint, not a bound, as it is usually written
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for condition in (initial(x) == 0, initial(v) == 0, final(x) == 1, final(v) == 0):
        dop.constraint(condition)
    dop.objective("min", integral(0.5 * u**2))
    dop.warmstart(x, lambda time: time)
    dop.warmstart(v, 1.0)
    return dop


def saturated_min_energy(optimizer: Any) -> DynModel:
    """Rest to rest over unit distance in unit time, min 1/2 int u^2, |u| <= 5 (saturates).

    Unconstrained u = 6 - 12 t peaks at 6; the bound clips the linear control at both ends.

    >>> from judo.problems.constrained import saturated_min_energy
    >>> from judo.interface.testing import MockOptimizer
    >>> saturated_min_energy(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-5, upper=5)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for condition in (initial(x) == 0, initial(v) == 0, final(x) == 1, final(v) == 0):
        dop.constraint(condition)
    dop.objective("min", integral(0.5 * u**2))
    dop.warmstart(x, lambda time: time)
    dop.warmstart(v, 1.0)
    return dop


def _bump(t: Any, a: float, b: float) -> Any:
    return exp(-b * (t - a) ** 2)


def alp_rider(optimizer: Any) -> DynModel:
    """Betts' Alp rider: a stable linear system kept above four steep bumps in |y|^2.

    >>> from judo.problems.constrained import alp_rider
    >>> from judo.interface.testing import MockOptimizer
    >>> alp_rider(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 20)
    y = [dop.variable(f"y{i + 1}", defined_on=t) for i in range(4)]
    u1 = dop.variable("u1", defined_on=t)
    u2 = dop.variable("u2", defined_on=t)
    dop.constraint(derivative(y[0]) == -10 * y[0] + u1 + u2)
    dop.constraint(derivative(y[1]) == -2 * y[1] + u1 + 2 * u2)
    dop.constraint(derivative(y[2]) == -3 * y[2] + 5 * y[3] + u1 - u2)
    dop.constraint(derivative(y[3]) == 5 * y[2] - 3 * y[3] + u1 + 3 * u2)
    norm = y[0] ** 2 + y[1] ** 2 + y[2] ** 2 + y[3] ** 2
    floor = (
        3 * _bump(t, 3, 12) + 3 * _bump(t, 6, 10) + 3 * _bump(t, 10, 6) + 8 * _bump(t, 15, 4) + 0.01
    )
    dop.constraint(norm - floor >= 0)
    for state, start, end in zip(y, (2, 1, 2, 1), (2, 3, 1, -2)):
        dop.constraint(initial(state) == start)
        dop.constraint(final(state) == end)
        # Betts' guess: the straight line between the boundary values.
        dop.warmstart(state, lambda time, a=start, b=end: a + (b - a) * time / 20)
    dop.objective("min", integral(100 * norm + 0.01 * (u1**2 + u2**2)))
    return dop


def rayleigh_mixed(optimizer: Any) -> DynModel:
    """The Rayleigh oscillator with the mixed constraint u + x1 / 6 <= 0 (Maurer & Augustin).

    >>> from judo.problems.constrained import rayleigh_mixed
    >>> from judo.interface.testing import MockOptimizer
    >>> rayleigh_mixed(MockOptimizer).optimize()
    """
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 4.5)
    x1 = dop.variable("x1", defined_on=t)
    x2 = dop.variable("x2", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x1) == x2)
    dop.constraint(derivative(x2) == -x1 + x2 * (1.4 - 0.14 * x2**2) + 4 * u)
    dop.constraint(u + x1 / 6 <= 0)
    dop.constraint(initial(x1) == -5)
    dop.constraint(initial(x2) == -5)
    dop.objective("min", integral(u**2 + x1**2))
    dop.warmstart(x1, -5.0)
    dop.warmstart(x2, -5.0)
    return dop


PROBLEMS: list[LibraryProblem] = [
    LibraryProblem(
        name="bryson_denham_ninth",
        build=bryson_denham_ninth,
        optimum=4.0,
        source="Bryson & Ho (1975), Applied Optimal Control, section 3.11, l = 1/9",
        reference="closed form: J = 4 / (9 l) for l <= 1/6",
        features=frozenset({"state-constrained", "lagrange"}),
        fast=True,
    ),
    LibraryProblem(
        name="bryson_denham_sixth",
        build=bryson_denham_sixth,
        optimum=8 / 3,
        source="Bryson & Ho (1975), section 3.11, l = 1/6 (the boundary arc is a touch point)",
        reference="closed form: J = 4 / (9 l) = 8/3; also the touch-point formula of "
        "1/6 <= l <= 1/4 (cubic arcs, u = 8 t - 4 on [0, 1/2]) gives 8/3",
        features=frozenset({"state-constrained", "lagrange"}),
        fast=True,
        held_out=True,
    ),
    LibraryProblem(
        name="speed_limited_transfer",
        build=speed_limited_transfer,
        optimum=7.68,
        source="a first-order state constraint on the rest-to-rest double integrator (after "
        "Bryson & Ho 1975, section 3.11)",
        reference="closed form: linear u on [0, tau] with u(tau) = 0, v(tau) = vmax, boundary "
        "arc, symmetric exit; tau = 3 (1 - 1/vmax) / 2 = 1/4, J = 4 vmax^2 / (3 tau) = 7.68 "
        "(a hand-written Radau(4) check on 40 and 80 intervals gives 7.6799998)",
        features=frozenset({"state-constrained", "path-constraint", "lagrange"}),
        fast=True,
    ),
    LibraryProblem(
        name="alp_rider",
        build=alp_rider,
        # Betts' value has 9 digits (5e-10 relative), enough for the tolerance 1e-6. The
        # hand-written check (Radau 4 with the constraint at the nodes) converges to it
        # slowly from above: 2037.888 on 200 intervals, 2032.149 on 400 (order ~2.4); it
        # confirms the statement and the digits' leading part, not all nine digits.
        optimum=2030.85609,
        source="Betts (2010), Practical Methods for Optimal Control, 2nd ed., pp. 163-165 "
        "(the Alp rider)",
        reference="published: Betts (2010), pp. 163-165, J* = 2030.85609; a hand-written "
        "check is benchmarks/references/alp_rider.py",
        features=frozenset({"path-constraint", "state-constrained", "lagrange", "many-state"}),
        fast=False,
        held_out=True,
    ),
    LibraryProblem(
        name="rayleigh_mixed",
        build=rayleigh_mixed,
        # Radau(4) by hand on 500 and 1000 intervals: 44.804444768669 and 44.804444768573
        # (2.1e-12 apart); the published 44.8044433 is 3e-8 relative below.
        optimum=44.804444768573,
        source="Maurer & Augustin (2001), the Rayleigh problem with the mixed constraint "
        "u + x1/6 <= 0, published J* = 44.8044433",
        reference="casadi: benchmarks/references/rayleigh_mixed.py",
        features=frozenset({"path-constraint", "lagrange"}),
        fast=True,
    ),
    LibraryProblem(
        name="saturated_min_energy",
        build=saturated_min_energy,
        optimum=12.5 - 50 / 3 * math.sqrt(0.15),
        source="the minimum-energy double integrator with a saturating control bound (after "
        "Bryson & Ho 1975, section 3.9)",
        reference="closed form: u = min(5, c s) antisymmetric in s = 1/2 - t; x(1) = 5/4 - "
        "(5/3) s*^2 = 1 gives s* = sqrt(3/20), J = 25/2 - (50/3) s* = 6.045027756320971 "
        "(hand-written Radau(4), 40 and 80 intervals: 6.0450277836, 6.0450277503)",
        features=frozenset({"lagrange"}),
        fast=True,
        held_out=True,
    ),
]
