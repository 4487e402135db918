"""opty (direct collocation from SymPy equations of motion), written as its gallery writes a
problem.

The equations of motion are a SymPy column of implicit ODEs, ``x.diff(t) - f(x, u) = 0``,
over the states (``sm.Function`` of time), the unknown inputs are the controls, the boundary
values are ``instance_constraints`` such as ``x(0*h)`` and ``x((N - 1)*h) - x_f``, and the box
bounds are the ``bounds`` dictionary; ``opty.Problem(obj, obj_grad, eom, states, N, h, ...)``
transcribes them on N = intervals + 1 equally spaced nodes and generates and compiles C code for
the constraints and their Jacobian (its default ``backend='cython'``). The integration method
is ``'backward euler'`` (opty's default, first order) or ``'midpoint'`` (second order); the
controls are node values. A free final time is opty's variable duration: the node interval
``h`` is a SymPy symbol, a free variable with bounds (the gallery's
``plot_pendulum_swing_up_variable_duration.py``). An integral objective is the gallery's
``opty.utils.create_objective_function(sm.Integral(L, t), ...)`` (with a variable duration,
with interval 1, multiplied by h), a final-value term and the sign of a maximisation are
added by hand, with the gradient, as the gallery's hand-written objectives do (``fill_free``,
``extract_values``).

opty has no scaling of its own; as an expert scales by hand, each state and control is
written as nominal times an opty variable, each equation divided by its state's nominal, and
with a free final time the time is measured in units of its nominal. opty gives IPOPT no
Hessian, so cyipopt runs IPOPT with its limited-memory quasi-Newton approximation. IPOPT's
options are its defaults (tol 1e-8) with print level 0 and ``max_cpu_time`` = the cap. The
iteration count is the length of ``Problem.obj_value`` (opty's intermediate callback appends
the objective at every iteration, the initial point included).

opty 1.5.0 requires cyipopt, whose source build fails here (no IPOPT development files);
cyipopt-wheels provides the same ``cyipopt`` module with IPOPT bundled. It runs in its own
environment (``peers/_venv.py``), so that its IPOPT and CasADi's are never loaded in one
process::

    python3 -m venv benchmarks/.venvs/opty
    benchmarks/.venvs/opty/bin/pip install cyipopt-wheels cython sympy numpy scipy casadi==3.8.2
    benchmarks/.venvs/opty/bin/pip install --no-deps opty==1.5.0

A C compiler is needed (gcc); the compilation of each problem is part of the measured time.
"""

from __future__ import annotations

import time

from . import _venv
from ._run import Run, ipopt_status

VENV = "opty"
HOW = ("python3 -m venv benchmarks/.venvs/opty && benchmarks/.venvs/opty/bin/pip install "
       "cyipopt-wheels cython sympy numpy scipy casadi==3.8.2 && "
       "benchmarks/.venvs/opty/bin/pip install --no-deps opty==1.5.0")  # fmt: skip
METHODS = {"backward": "backward euler", "midpoint": "midpoint"}


def available() -> str | None:
    """None if the opty environment exists, else how to make it."""
    return _venv.missing(VENV, HOW)


def solve(problem, intervals: int, cap: float = 60.0, **options: object) -> Run:  # noqa: ANN001
    """Solve ``problem`` with opty on ``intervals`` equal steps, in opty's environment."""
    return _venv.solve_in(VENV, "opty_peer", problem, intervals, cap, **options)


def solve_here(problem, intervals: int, cap: float = 60.0, method: str = "backward") -> Run:  # noqa: ANN001, C901
    """In opty's environment: transcribe and solve ``problem`` on ``intervals`` + 1 nodes by
    ``method`` ("backward" Euler or "midpoint")."""
    import numpy as np
    import sympy as sm
    from opty import Problem
    from opty.utils import create_objective_function
    from problems import limits

    started = time.perf_counter()
    nodes = intervals + 1
    t = sm.symbols("time")
    x = [sm.Function(s.name)(t) for s in problem.states]
    u = [sm.Function(c.name)(t) for c in problem.controls]
    x_nom = [s.nominal for s in problem.states]
    u_nom = [c.nominal for c in problem.controls]
    x_phys = [n * v for n, v in zip(x_nom, x)]
    u_phys = [n * v for n, v in zip(u_nom, u)]

    if problem.free_time:  # time in units of its nominal; h the free node interval
        unit = problem.t_final.nominal
        h = sm.symbols("interval")
        interval_bounds = {h: (0.0, problem.t_final.upper / unit / intervals)}
    else:
        unit = 1.0
        h = problem.t_final / intervals
        interval_bounds = {}
    rates = problem.dynamics(x_phys, u_phys, sm)
    eom = sm.Matrix([v.diff(t) - unit * rate / n for v, rate, n in zip(x, rates, x_nom)])

    start, end = 0 * h, intervals * h
    instance = []
    for v, state, n in zip(x, problem.states, x_nom):
        if state.initial is not None:
            instance.append(v.func(start) - state.initial / n)
        if state.final is not None:
            instance.append(v.func(end) - state.final / n)
    bounds = dict(interval_bounds)
    for v, bounded, n in [*zip(x, problem.states, x_nom), *zip(u, problem.controls, u_nom)]:
        if bounded.lower is not None or bounded.upper is not None:
            lower, upper = limits(bounded)
            bounds[v] = (lower / n, upper / n)

    sign = 1.0 if problem.sense == "min" else -1.0
    integral = None
    if problem.lagrange is not None:  # h sum w_k L_k; with a free h, sum w_k L_k (times h below)
        integral = create_objective_function(
            sm.Integral(unit * problem.lagrange(x_phys, u_phys, sm), t), x, u, (), nodes,
            1.0 if problem.free_time else h, integration_method=METHODS[method], time_symbol=t,
        )  # fmt: skip
    final = mayer_gradient = None
    if problem.mayer is not None:  # a function of the final node's values
        xf = sm.symbols(f"xf0:{len(x)}")
        term = problem.mayer([n * s for n, s in zip(x_nom, xf)])
        final = sm.lambdify([xf], term)
        mayer_gradient = sm.lambdify([xf], [sm.diff(term, s) for s in xf])

    def obj(prob, free):  # noqa: ANN001, ANN202
        value = 0.0
        if integral is not None:
            value = _duration(prob, free) * integral[0](_nodal(free))
        if final is not None:
            value = value + final(_final(prob, free))
        return sign * value

    def obj_grad(prob, free):  # noqa: ANN001, ANN202
        grad = np.zeros_like(free)
        if integral is not None:
            partial = integral[1](_nodal(free))
            grad[: partial.size] += _duration(prob, free) * partial
            if problem.free_time:
                prob.fill_free(grad, integral[0](_nodal(free)), h)
        if final is not None:
            for v, value in zip(x, mayer_gradient(_final(prob, free))):
                column = prob.extract_values(grad, v)
                column[-1] += value
                prob.fill_free(grad, column, v)
        return sign * grad

    def _nodal(free):  # noqa: ANN001, ANN202
        """The node values, without h (create_objective_function knows no free interval)."""
        return free[:-1] if problem.free_time else free

    def _final(prob, free):  # noqa: ANN001, ANN202
        return [prob.extract_values(free, v)[-1] for v in x]

    def _duration(prob, free):  # noqa: ANN001, ANN202
        """The factor of the integral: the free interval h, or 1 (h is in the integral)."""
        return prob.extract_values(free, h)[0] if problem.free_time else 1.0

    prob = Problem(obj, obj_grad, eom, x, nodes, h, instance_constraints=tuple(instance),
                   time_symbol=t, bounds=bounds, integration_method=METHODS[method])  # fmt: skip
    build_time = time.perf_counter() - started  # with the C code's generation and compilation
    prob.add_option("print_level", 0)
    prob.add_option("sb", "yes")
    prob.add_option("max_cpu_time", float(cap))

    guess = np.zeros(prob.num_free)
    tau = np.linspace(0.0, 1.0, nodes)
    for v, state, n in zip(x, problem.states, x_nom):
        prob.fill_free(guess, state.guess_at(tau) / n, v)
    for v, control, n in zip(u, problem.controls, u_nom):
        prob.fill_free(guess, np.full(nodes, control.guess / n), v)
    if problem.free_time:
        prob.fill_free(guess, problem.t_final.guess / unit / intervals, h)
    solution, info = prob.solve(guess)
    value = sign * float(info["obj_val"])
    tf = unit * intervals * (_duration(prob, solution) if problem.free_time else h)
    return Run(
        success=int(info["status"]) in (0, 1),
        status=ipopt_status(info["status"]),
        objective=value * problem.report,
        tf=float(tf),
        iterations=max(len(prob.obj_value) - 1, 0),
        time=time.perf_counter() - started,
        build_time=build_time,
    )
