"""pycollo (orthogonal collocation, sympy + CasADi, hp mesh refinement), written as its
examples (``examples/`` of github.com/brocksam/pycollo) write a problem.

It runs in its own environment (see ``peers/_venv.py``), made with

    /root/.pyenv/versions/3.11.7/bin/python3.11 -m venv benchmarks/.venvs/pycollo
    benchmarks/.venvs/pycollo/bin/pip install pycollo casadi==3.8.2

(pycollo 0.1.6, numba 0.68, sympy 1.14; it would not downgrade judo's CasADi, NumPy or SciPy,
but it brings numba, llvmlite, sympy and the ``typing`` backport of Python 3.4, which we keep out
of judo's environment).

The problem is stated with sympy symbols: ``OptimalControlProblem(name=...)``, ``new_phase``,
``phase.state_variables``, ``phase.control_variables``, ``phase.state_equations``,
``phase.integrand_functions`` and ``phase.integral_variables`` for the Lagrange term,
``problem.objective_function`` (pycollo minimises), ``phase.bounds`` and ``phase.guess`` (the
straight lines between the guess values at t = 0 and at the final-time guess). pycollo scales
by the bounds (its ``scaling_method = "bounds"``, the default; a user scaling is not supported),
so every variable needs finite bounds, as its examples give them: where the problem has none,
+-10 times the larger of the nominal and the magnitudes of the variable's given values; the
integral gets +-100 times the larger of 1 and the integral along the guess. (The refined
objectives match the references to 3e-8 or better on four of the problems, so the boxes do not
bind there; Bryson-Denham's optimal control reaches -6, inside its box of +-10.)

Settings: ``derivative_level = 2`` (exact Hessian, the default), ``nlp_tolerance = 1e-8``
(IPOPT's default; pycollo's is 1e-10), ``quadrature_method = "lobatto"`` (the default) with 4
nodes per mesh section (``collocation_points_min``, the default: polynomials of degree 3).

- ``refine=False`` (tool ``pycollo``): ``intervals`` equal sections, one mesh iteration
  (``max_mesh_iterations = 1``).
- ``refine=True`` (tool ``pycollo-refine``): pycollo's default Patterson-Rao hp refinement from
  its default mesh (10 sections of 4 nodes, 4 to 10 nodes per section) to its default
  ``mesh_tolerance = 1e-7`` (the ``mesh_tolerance`` keyword) in at most its default 10 mesh
  iterations.

pycollo passes IPOPT only its own options (tol, max_iter, mumps, adaptive mu); the benchmark adds
``print_level 0``, ``sb`` and ``max_cpu_time = cap`` (per mesh iteration) to them, and counts
IPOPT's iterations over all mesh iterations, by wrapping two methods of its CasADi backend.
"""

from __future__ import annotations

import contextlib
import io
import math
import time
from unittest import mock

import numpy as np

from . import _venv
from ._run import Run

VENV = "pycollo"
MESH_TOLERANCE = 1e-7  # pycollo's default
BOX = 10.0  # unbounded sides: +-BOX times the variable's magnitude
HOW = ("/root/.pyenv/versions/3.11.7/bin/python3.11 -m venv benchmarks/.venvs/pycollo; "
       "benchmarks/.venvs/pycollo/bin/pip install pycollo casadi==3.8.2")  # fmt: skip


def available() -> str | None:
    """None if pycollo's environment exists, else how to make it."""
    return _venv.missing(VENV, HOW)


def solve(problem, intervals: int | None = None, cap: float = 60.0, refine: bool = False,  # noqa: ANN001
          mesh_tolerance: float = MESH_TOLERANCE) -> Run:  # fmt: skip
    """Solve ``problem`` with pycollo in its environment (see the module)."""
    return _venv.solve_in(VENV, "pycollo_peer", problem, intervals, cap, refine=refine,
                          mesh_tolerance=mesh_tolerance)  # fmt: skip


def _box(variable, tf: float) -> list[float]:  # noqa: ANN001
    """Finite bounds of a state or control (see the module)."""
    values = [getattr(variable, "nominal", 1.0)]
    for name in ("initial", "final"):
        if getattr(variable, name, None) is not None:
            values.append(getattr(variable, name))
    guess = getattr(variable, "guess", None)
    values += [guess] if isinstance(guess, float) else list(guess or ())
    size = BOX * max(abs(value) for value in values)
    lower = -size if variable.lower is None else variable.lower
    upper = size if variable.upper is None else variable.upper
    return [float(lower), float(upper)]


def _guess_cost(problem) -> float:  # noqa: ANN001
    """The Lagrange integral along the straight-line guess (trapezoidal, 101 points)."""
    tau = np.linspace(0.0, 1.0, 101)
    x = [state.guess_at(tau) for state in problem.states]
    u = [np.full_like(tau, control.guess) for control in problem.controls]
    values = np.broadcast_to(problem.lagrange(x, u, np), tau.shape)
    return float(np.sum((values[1:] + values[:-1]) / 2) * problem.tf_guess / (len(tau) - 1))


def solve_here(problem, intervals: int | None, cap: float = 60.0, refine: bool = False,  # noqa: ANN001
               mesh_tolerance: float = MESH_TOLERANCE) -> Run:  # fmt: skip
    """In pycollo's environment: state, initialise and solve ``problem`` (see the module)."""
    import pycollo
    import sympy as sym
    from pycollo.backend import Casadi

    started = time.perf_counter()
    x = sym.symbols([f"x_{state.name}" for state in problem.states])
    u = sym.symbols([f"u_{control.name}" for control in problem.controls])
    ocp = pycollo.OptimalControlProblem(name=problem.name)
    phase = ocp.new_phase(name="A")
    phase.state_variables = x
    phase.control_variables = u
    phase.state_equations = dict(zip(x, problem.dynamics(x, u, sym)))

    objective = 0
    if problem.lagrange is not None:
        phase.integrand_functions = [problem.lagrange(x, u, sym)]
        size = 100.0 * max(1.0, abs(_guess_cost(problem)))
        phase.bounds.integral_variables = [[-size, size]]
        phase.guess.integral_variables = np.array([_guess_cost(problem)])
        objective = objective + phase.integral_variables[0]
    if problem.mayer is not None:
        objective = objective + problem.mayer(list(phase.final_state_variables))
    ocp.objective_function = objective if problem.sense == "min" else -objective

    tf = problem.tf_guess
    phase.bounds.initial_time = 0.0
    phase.bounds.final_time = [0.0, problem.t_final.upper] if problem.free_time else tf
    phase.bounds.state_variables = {s: _box(state, tf) for s, state in zip(x, problem.states)}
    phase.bounds.control_variables = {c: _box(control, tf)
                                      for c, control in zip(u, problem.controls)}  # fmt: skip
    phase.bounds.initial_state_constraints = {
        s: state.initial for s, state in zip(x, problem.states) if state.initial is not None
    }
    phase.bounds.final_state_constraints = {
        s: state.final for s, state in zip(x, problem.states) if state.final is not None
    }
    phase.guess.time = np.array([0.0, tf])
    phase.guess.state_variables = np.array([state.guess_at([0.0, 1.0])
                                            for state in problem.states])  # fmt: skip
    phase.guess.control_variables = np.array([[c.guess, c.guess] for c in problem.controls])

    settings = ocp.settings
    settings.derivative_level = 2
    settings.nlp_tolerance = 1e-8
    settings.console_out_progress = False
    settings.display_mesh_refinement_info = False
    settings.display_mesh_result_info = False
    settings.display_mesh_result_graph = False
    settings.mesh_tolerance = mesh_tolerance
    if not refine:
        settings.max_mesh_iterations = 1
        phase.mesh.number_mesh_sections = intervals

    stats = []
    ipopt_options = Casadi.create_nlp_solver_settings
    solve_nlp = Casadi.solve_nlp

    def options(backend: Casadi) -> dict:
        return {**ipopt_options(backend), "print_level": 0, "sb": "yes", "max_cpu_time": cap}

    def counted(backend: Casadi):  # noqa: ANN202
        result = solve_nlp(backend)
        stats.append(backend.nlp_solver.stats())
        return result

    with (
        mock.patch.object(Casadi, "create_nlp_solver_settings", options),
        mock.patch.object(Casadi, "solve_nlp", counted),
        contextlib.redirect_stdout(io.StringIO()),
    ):
        ocp.initialise()
        ocp.solve()
    elapsed = time.perf_counter() - started

    solution = ocp.solution
    last = stats[-1] if stats else {}
    success = bool(last.get("success", False)) and (ocp.mesh_tolerance_met or not refine)
    status = str(last.get("return_status", ""))
    if refine and not ocp.mesh_tolerance_met:
        status = f"mesh tol. not met ({status})"
    value = float(solution.objective) if solution is not None else math.nan
    return Run(
        success=success,
        status=status,
        objective=(value if problem.sense == "min" else -value) * problem.report,
        tf=float(solution.final_time[0]) if solution is not None else math.nan,
        iterations=sum(int(s.get("iter_count", 0)) for s in stats) if stats else -1,
        time=elapsed,
    )
