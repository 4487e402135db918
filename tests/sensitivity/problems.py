"""The problems the sensitivity tests solve, each with its optimum in closed form.

Every builder returns the model and its handles; the closed forms below are derived by hand
(each function says how), never from judo's output.
"""

from __future__ import annotations

import cmath
from typing import Any

import numpy as np

from judo import DynModel, derivative, final, initial, integral, interesso


def integrator(p: float, sense: str = "min", **options: Any) -> tuple[DynModel, dict[str, Any]]:
    """x' = u, x(0) = p, x(1) = 0, min int u^2: u* = -p, x*(t) = p (1 - t), J* = p^2 (for
    "max", the objective is -int u^2 and J* = -p^2)."""
    dop = DynModel(interesso.Optimizer(**options))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t)
    start = dop.parameter("p", p)
    unused = dop.parameter("unused", 5.0)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == start)
    dop.constraint(final(x) == 0)
    if sense == "min":
        dop.objective("min", integral(u**2))
    else:
        dop.objective("max", -integral(u**2))
    return dop, {"t": t, "x": x, "u": u, "p": start, "unused": unused}


def lq(p: float, **options: Any) -> tuple[DynModel, dict[str, Any]]:
    """x' = p x + u, x(0) = 1, t in [0, 1], min int (x^2 + u^2) / 2 (see :func:`lq_optimum`)."""
    dop = DynModel(interesso.Optimizer(**options))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t)
    a = dop.parameter("a", p)
    dop.constraint(derivative(x) == a * x + u)
    dop.constraint(initial(x) == 1)
    dop.objective("min", integral((x**2 + u**2) / 2))
    return dop, {"t": t, "x": x, "u": u, "a": a}


def bounded_lq(p: float, **options: Any) -> tuple[DynModel, dict[str, Any]]:
    """:func:`lq` with bounds on x and u that its optimum does not reach (x* falls from 1
    to 0.35, u* rises from -0.84 to 0): the same optimum, and an interior point solver's
    barrier terms beside it."""
    dop = DynModel(interesso.Optimizer(**options))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t, lower=-0.5, upper=3)
    u = dop.variable("u", defined_on=t, lower=-2, upper=1)
    a = dop.parameter("a", p)
    dop.constraint(derivative(x) == a * x + u)
    dop.constraint(initial(x) == 1)
    dop.objective("min", integral((x**2 + u**2) / 2))
    return dop, {"t": t, "x": x, "u": u, "a": a}


def lq_optimum(p: complex, t: np.ndarray | float = 0.0) -> tuple[Any, Any, Any]:
    """(J*, x*(t), u*(t)) of :func:`lq`: the Riccati equation -P' = 2 p P + 1 - P^2,
    P(1) = 0, has P(t) = sinh(s r) / (s cosh(s r) - p sinh(s r)), r = 1 - t, s = sqrt(p^2+1);
    J* = P(0) / 2, and the closed loop x' = (p - P) x from x(0) = 1 gives
    x*(t) = (s cosh(s r) - p sinh(s r)) / (s cosh(s) - p sinh(s)), u* = -P x*. Complex
    arguments are allowed, for derivatives by the complex step."""
    s = cmath.sqrt(p * p + 1)
    r = 1 - np.asarray(t, dtype=complex)
    den = s * np.cosh(s) - p * np.sinh(s)
    value = np.sinh(s) / den / 2
    state = (s * np.cosh(s * r) - p * np.sinh(s * r)) / den
    control = -np.sinh(s * r) / den
    return value, state, control


def complex_step(function: Any, p: float) -> Any:
    """d function / dp at p, by the complex step (exact to rounding for analytic functions)."""
    step = 1e-30
    return np.imag(function(p + 1j * step)) / step


def minimum_time(
    p: float, distance: float = 1.0, **options: Any
) -> tuple[DynModel, dict[str, Any]]:
    """Rest to rest over ``distance`` with x'' = u, |u| <= p, min tf: bang-bang, u* = p then
    -p, switching at tf/2, tf* = 2 sqrt(d / p), and x*(t) = p t^2 / 2 before the switch."""
    dop = DynModel(interesso.Optimizer(**options))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 10)
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t)
    limit = dop.parameter("limit", p)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    dop.constraint(u <= limit)
    dop.constraint(u >= -limit)
    for variable, start, end in ((x, 0, distance), (v, 0, 0)):
        dop.constraint(initial(variable) == start)
        dop.constraint(final(variable) == end)
    dop.objective("min", final(t))
    dop.warmstart(x, lambda time: distance * time / 2)
    return dop, {"t": t, "x": x, "v": v, "u": u, "limit": limit}


def two_phases(p: float, **options: Any) -> tuple[DynModel, dict[str, Any]]:
    """Two phases of x' = u on [0, 1] and [1, 2], x(0) = 1, x(2) = 0, and a jump p at the
    link: x2(1) = x1(1) + p. min int u^2 over both: u* = -(1 + p) / 2 throughout, and
    J* = (1 + p)^2 / 2."""
    dop = DynModel(interesso.Optimizer(**options))
    t1, t2 = dop.phase("t1"), dop.phase("t2")
    dop.constraint(initial(t1) == 0)
    dop.constraint(final(t1) == 1)
    dop.constraint(initial(t2) == 1)
    dop.constraint(final(t2) == 2)
    x1, u1 = dop.variable("x1", defined_on=t1), dop.variable("u1", defined_on=t1)
    x2, u2 = dop.variable("x2", defined_on=t2), dop.variable("u2", defined_on=t2)
    jump = dop.parameter("jump", p)
    dop.constraint(derivative(x1) == u1)
    dop.constraint(derivative(x2) == u2)
    dop.constraint(initial(x1) == 1)
    dop.constraint(final(x2) == 0)
    dop.constraint(initial(x2) == final(x1) + jump)
    dop.objective("min", integral(u1**2) + integral(u2**2))
    return dop, {"x1": x1, "u1": u1, "x2": x2, "u2": u2, "jump": jump}


def bang_bang(p: float, unit: float = 1.0, **options: Any) -> tuple[DynModel, dict[str, Any]]:
    """x'' = u, |u| <= 1, from rest to x(tf) = p with v(tf) = 1/2, min tf: u* = 1 until
    t1 = sqrt(p + 1/8), then -1 (the refinement puts the switch on a free mesh boundary);
    tf* = 2 t1 - 1/2, and after the switch x*(t) = p - (tf - t) / 2 - (tf - t)^2 / 2.
    ``unit``: x is measured in units of 1 / unit (x' = unit v, x(tf) = unit p), the same
    problem in other numbers."""
    dop = DynModel(interesso.Optimizer(**options))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 10)
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    distance = dop.parameter("distance", p)
    dop.constraint(derivative(x) == unit * v)
    dop.constraint(derivative(v) == u)
    dop.constraint(initial(x) == 0)
    dop.constraint(initial(v) == 0)
    dop.constraint(final(x) == unit * distance)
    dop.constraint(final(v) == 0.5)
    dop.objective("min", final(t))
    dop.warmstart(x, lambda time: unit * time / 2)
    return dop, {"t": t, "x": x, "v": v, "u": u, "distance": distance}


def exact_solves(dop: DynModel, tol: float = 1e-13) -> None:
    """Make the re-solves of ``dop`` references for its last solve's derivatives: one solve
    each on that solve's final meshes (no refinement, so the same NLP), to IPOPT's ``tol``.

    At its default tolerance (1e-8), IPOPT stops at the solution of its barrier problem for
    a barrier parameter of about 5e-10, whose multipliers of the inactive bounds move the point
    off the NLP's solution: measured on the shuttle, the bank angle's derivative at the last
    interval from central differences of such re-solves was 3.5 % off the one of re-solves at
    1e-13 (within 3e-7 of 1e-12's, itself 5e-6 off 1e-13's: the error falls with the barrier
    parameter)."""
    sensitivities = dop.solution.sensitivities
    meshes = {
        phase.name: phase_map.grid.mesh
        for phase, phase_map in zip(dop.problem.phases, sensitivities.transcription.phases)
    }
    dop.optimizer = interesso.Optimizer(mesh=meshes, tolerance=None, solver_options={"tol": tol})
