"""Hand-written Radau collocation on CasADi Opti, shared by the reference scripts.

Nothing here imports judo: the references must be independent of the library they check.
One phase is transcribed by Legendre-Gauss-Radau collocation of a chosen degree on given mesh
edges (fractions of the phase, so a free final time scales them); the states are continuous,
the controls live at the collocation points, and a running cost is integrated by the
Radau quadrature of each interval.

    >>> import casadi as ca
    >>> opti = ca.Opti()
    >>> phase = radau_phase(opti, lambda x, u, t: u, 1, 1, 0.0, 1.0, uniform(4), 3,
    ...                     lambda x, u, t: u**2)
    >>> opti.subject_to(phase.x[:, 0] == 0); opti.subject_to(phase.x[:, -1] == 1)
    >>> opti.minimize(phase.cost)
    >>> round(solve(opti)["objective"], 9)    # x from 0 to 1 in unit time: J = 1
    1.0
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np


def uniform(intervals: int) -> np.ndarray:
    """Edges of a uniform mesh of the unit interval.

    >>> uniform(2).tolist()
    [0.0, 0.5, 1.0]
    """
    return np.linspace(0.0, 1.0, intervals + 1)


@dataclass
class Phase:
    """A transcribed phase: states at every node, controls at the collocation points."""

    x: Any  # (n, intervals * degree + 1) Opti variable
    u: Any  # (m, intervals * degree) Opti variable
    times: Any  # (1, intervals * degree + 1) node times (expressions if the times are free)
    cost: Any  # the running cost's integral
    t0: Any
    tf: Any


def radau_phase(
    opti: ca.Opti,
    f: Callable[[Any, Any, Any], Any],
    n: int,
    m: int,
    t0: Any,
    tf: Any,
    edges: np.ndarray,
    degree: int,
    running: Callable[[Any, Any, Any], Any] | None = None,
) -> Phase:
    """Collocate x' = f(x, u, t) (column vectors; f may be mapped over columns) on the edges.

    ``t0`` and ``tf`` are numbers or Opti expressions; ``edges`` are fractions of [t0, tf].
    """
    tau = ca.collocation_points(degree, "radau")
    c_matrix, _, b_weights = ca.collocation_coeff(tau)
    c_matrix, b_weights = np.array(c_matrix), np.array(b_weights).ravel()
    intervals = len(edges) - 1
    x = opti.variable(n, intervals * degree + 1)
    u = opti.variable(m, intervals * degree) if m else ca.MX(0, intervals * degree)
    duration = tf - t0
    # The node times: interval starts and the Radau points of each interval.
    fractions = [edges[0]]
    for k in range(intervals):
        fractions += [edges[k] + (edges[k + 1] - edges[k]) * s for s in tau]
    fractions = np.array(fractions)
    times = t0 + duration * ca.DM(fractions).T
    xi = ca.MX.sym("x", n)
    ui = ca.MX.sym("u", m)
    ti = ca.MX.sym("t")
    fun = ca.Function("f", [xi, ui, ti], [f(xi, ui, ti)])
    count = intervals * degree
    colloc_times = times[:, 1:]
    fx = fun.map(count)(x[:, 1:], u, colloc_times)
    cost = 0
    if running is not None:
        lfun = ca.Function("l", [xi, ui, ti], [running(xi, ui, ti)])
        lx = lfun.map(count)(x[:, 1:], u, colloc_times)
    for k in range(intervals):
        h = duration * (edges[k + 1] - edges[k])
        z = x[:, k * degree : (k + 1) * degree + 1]
        cols = slice(k * degree, (k + 1) * degree)
        # Divided by h, so that the rows keep the scale of f on intervals of any width.
        opti.subject_to(z @ c_matrix / h == fx[:, cols])
        if running is not None:
            cost = cost + h * (lx[:, cols] @ b_weights)
    return Phase(x, u, times, cost, t0, tf)


def solve(opti: ca.Opti, tol: float = 1e-12, max_iter: int = 3000, **options: Any) -> dict:
    """IPOPT on the expanded problem; the objective, the iteration count and the solution."""
    opti.solver(
        "ipopt",
        {"expand": True, "print_time": False},
        {"tol": tol, "max_iter": max_iter, "print_level": 0, "sb": "yes", **options},
    )
    solution = opti.solve()
    return {
        "objective": float(solution.value(opti.f)),
        "iterations": int(opti.stats()["iter_count"]),
        "solution": solution,
    }


def agreement(a: float, b: float) -> str:
    """How many significant digits two values agree to, in words.

    >>> agreement(1.0000001, 1.0000002)
    'relative difference 1.0e-07 (7 digits)'
    """
    difference = abs(a - b) / max(1.0, abs(a))
    digits = int(np.floor(-np.log10(difference))) if difference > 0 else 16
    return f"relative difference {difference:.1e} ({digits} digits)"
