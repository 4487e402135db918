"""YAPSS (Yet Another PseudoSpectral Solver), written as its examples write a problem.

``Problem(name, nx=[...], nu=[...], nq=[...])`` with ``functions.objective`` and
``functions.continuous`` callbacks (the dynamics into ``arg.phase[0].dynamics``, a Lagrange
integrand into ``arg.phase[0].integrand``, the objective from ``arg.phase[0].integral`` and
``arg.phase[0].final_state``), bounds in ``bounds.phase[0]`` (``state``, ``control``,
``initial_state``, ``final_state``, ``initial_time``, ``final_time``), straight-line guesses in
``guess.phase[0]`` as (start, end) pairs over ``(0, tf guess)``, and the options of its Goddard
example: ``derivatives.method = "auto"`` (CasADi's algorithmic differentiation),
``derivatives.order = "second"`` (the exact Hessian), scaling by the nominals
(``scale.phase[0].state = scale.phase[0].dynamics = nominals``, ``control``, and ``time`` for a
free final time). The spectral method is ``"lgr"`` (YAPSS's default is LGL) on N equal segments
of ``points`` LGR points each (3 by default, the degree of the other Radau peers; YAPSS
recommends 4 or more per segment). YAPSS has no mesh refinement: its mesh is fixed, so the
harness sweeps it. IPOPT options: IPOPT's defaults as for every peer (tol 1e-8, and
``mu_strategy = "monotone"``, which YAPSS changes to ``"adaptive"`` by default: with adaptive the
shuttle ends at worse local optima, 18.26, 21.96, 33.98 and 34.097 deg on 10, 20, 40 and 80
segments, against 31.65, 29.61, 34.141177 and 34.141184 with monotone), print level 0,
``max_cpu_time`` = the cap.

yapss 0.2.3 pins ``casadi<=3.7.2`` (judo uses 3.8), so it runs in its own environment, through
``peers/_venv.py``::

    python3 -m venv benchmarks/.venvs/yapss
    benchmarks/.venvs/yapss/bin/pip install yapss==0.2.3

which brings CasADi 3.7.2, numpy, scipy, mpmath and matplotlib; judo's checkout imports under
CasADi 3.7.2, which ``problems.py`` needs. Outside a Conda environment YAPSS calls the IPOPT
that CasADi bundles through its own ctypes interface (``yapss._private.mseipopt``) and refuses
to load a second IPOPT, so cyipopt is not needed (and is better not installed there).

YAPSS does not hand back IPOPT's iteration count; a subclass of ``Problem`` reads it from the
intermediate callback YAPSS installs (``_intermediate_cb``, the one private name used here).
"""

from __future__ import annotations

import math
import time
import warnings

from . import _venv
from ._run import Run, ipopt_status

VENV = "yapss"
HOW = ("python3 -m venv benchmarks/.venvs/yapss && "
       "benchmarks/.venvs/yapss/bin/pip install yapss==0.2.3")  # fmt: skip


def available() -> str | None:
    """None if the yapss environment exists, else how to make it."""
    return _venv.missing(VENV, HOW)


def solve(problem, intervals: int, cap: float = 60.0, **options: object) -> Run:  # noqa: ANN001
    """Solve ``problem`` with YAPSS on ``intervals`` segments, in YAPSS's environment."""
    return _venv.solve_in(VENV, "yapss_peer", problem, intervals, cap, **options)


def solve_here(problem, intervals: int, cap: float = 60.0, points: int = 3) -> Run:  # noqa: ANN001
    """In YAPSS's environment: transcribe and solve ``problem`` on ``intervals`` LGR segments
    of ``points`` collocation points each."""
    import numpy as np
    import yapss
    from problems import limits
    from yapss import math as ymath

    class Counted(yapss.Problem):
        """YAPSS's problem, with the last IPOPT iteration number of the solve kept."""

        iterations = -1

        def _intermediate_cb(self, *args: object) -> bool:
            Counted.iterations = int(args[1])
            return super()._intermediate_cb(*args)

    started = time.perf_counter()
    states, controls = problem.states, problem.controls
    nq = 0 if problem.lagrange is None else 1
    ocp = Counted(name=problem.name, nx=[len(states)], nu=[len(controls)], nq=[nq])

    def objective(arg: yapss.ObjectiveArg) -> None:
        phase = arg.phase[0]
        value = phase.integral[0] if nq else 0.0
        if problem.mayer is not None:
            value = value + problem.mayer(list(phase.final_state))
        arg.objective = value

    def continuous(arg: yapss.ContinuousArg) -> None:
        phase = arg.phase[0]
        x, u = list(phase.state), list(phase.control)
        phase.dynamics[:] = tuple(problem.dynamics(x, u, ymath))
        if nq:
            phase.integrand[:] = (problem.lagrange(x, u, ymath),)

    ocp.functions.objective = objective
    ocp.functions.continuous = continuous
    ocp.sense = "maximize" if problem.sense == "max" else "minimize"

    bounds = ocp.bounds.phase[0]
    bounds.initial_time.lower = bounds.initial_time.upper = 0.0
    if problem.free_time:
        bounds.final_time.lower, bounds.final_time.upper = 0.0, problem.t_final.upper
    else:
        bounds.final_time.lower = bounds.final_time.upper = problem.t_final
    for i, state in enumerate(states):
        bounds.state.lower[i], bounds.state.upper[i] = limits(state)
        if state.initial is not None:
            bounds.initial_state.lower[i] = bounds.initial_state.upper[i] = state.initial
        if state.final is not None:
            bounds.final_state.lower[i] = bounds.final_state.upper[i] = state.final
    for i, control in enumerate(controls):
        bounds.control.lower[i], bounds.control.upper[i] = limits(control)

    guess = ocp.guess.phase[0]
    guess.time = (0.0, problem.tf_guess)
    guess.state = tuple(tuple(float(v) for v in s.guess_at([0.0, 1.0])) for s in states)
    guess.control = tuple((c.guess, c.guess) for c in controls)

    scale = ocp.scale.phase[0]
    scale.state = scale.dynamics = np.array([s.nominal for s in states], dtype=float)
    scale.control = np.array([c.nominal for c in controls], dtype=float)
    if problem.free_time:
        scale.time = problem.t_final.nominal

    mesh = ocp.mesh.phase[0]
    mesh.collocation_points = intervals * [points]
    mesh.fraction = intervals * [1 / intervals]
    ocp.spectral_method = "lgr"
    ocp.derivatives.method = "auto"
    ocp.derivatives.order = "second"
    ocp.ipopt_options.print_level = 0
    ocp.ipopt_options.sb = "yes"
    ocp.ipopt_options.max_cpu_time = float(cap)
    ocp.ipopt_options.tol = 1e-8
    ocp.ipopt_options.mu_strategy = "monotone"

    with warnings.catch_warnings():  # the not-converged warning: the status says it
        warnings.simplefilter("ignore", yapss.IpoptConvergenceWarning)
        solution = ocp.solve()
    info = solution.nlp_info
    value = float(solution.objective)
    return Run(
        success=int(info.ipopt_status) in (0, 1),
        status=ipopt_status(info.ipopt_status),
        objective=value * problem.report if math.isfinite(value) else math.nan,
        tf=float(solution.phase[0].final_time),
        iterations=Counted.iterations,
        time=time.perf_counter() - started,
    )


