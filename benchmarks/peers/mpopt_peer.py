"""mpopt (multi-segment pseudospectral collocation on CasADi, with adaptive segment widths),
written as its documentation (mpopt.readthedocs.io, the getting-started notebook) and examples
write a problem.

mpopt needs Python >= 3.12, so it runs in its own environment (see ``peers/_venv.py``), made with

    /root/.pyenv/versions/3.12.1/bin/python3.12 -m venv benchmarks/.venvs/mpopt
    benchmarks/.venvs/mpopt/bin/pip install mpopt

(mpopt 1.0.2 with CasADi 3.8.2, NumPy 2.0, SciPy 1.18; judo's checkout imports there as it is).

``mp.OCP(n_states, n_controls)``; ``ocp.dynamics[0]``, ``ocp.running_costs[0]`` and
``ocp.terminal_costs[0]`` as functions of CasADi symbols (mpopt minimises);
``ocp.terminal_constraints[0]`` for the fixed final values (each divided by the state's
nominal); ``ocp.x00[0]`` the initial values, which mpopt fixes, and with ``ocp.xf0[0]``,
``ocp.u00[0]``, ``ocp.uf0[0]`` and ``ocp.tf0[0]`` the straight-line guess; ``ocp.lbx``,
``ocp.ubx``, ``ocp.lbu``, ``ocp.ubu``, ``ocp.lbtf``, ``ocp.ubtf`` the bounds; mpopt's scaling
``ocp.scale_x``, ``ocp.scale_u`` and ``ocp.scale_t`` the reciprocals of the problem's nominals
(a fixed final time is scaled by itself, as mpopt's hypersensitive example does).
Legendre-Gauss-Radau collocation (mpopt's default scheme) on ``intervals`` segments of degree 3.

- ``adaptive=False`` (tool ``mpopt``): ``mp.mpopt(ocp, intervals, 3, "LGR")``, equal segments.
- ``adaptive=True`` (tool ``mpopt-h-adaptive``): ``mp.mpopt_h_adaptive``, mpopt's scheme II
  (``method "residual"``, ``sub_method "merge_split"``, as its examples use it): the segment
  widths are moved, up to ``max_iter=10`` solves, until the largest residual of the dynamics
  between the nodes is below ``tol_residual`` (1e-4, as mpopt's examples set it; its default is
  1e-2; 1e-6 was no more accurate on these problems, the loop stops first on its own criteria:
  widths changing by less than 5 %, or the error stalling). It relocates the segments but never
  adds any ("we can increase the number of segments for the method to work with strict
  tolerance", the notebook says), so it too is swept over the number of segments, not run as a
  refinement to a tolerance. (``mp.mpopt_ph_adaptive``, not in mpopt's documentation, which
  also raises the degrees, fails with NumPy 2 at its first refinement: a ragged ``np.array``.)

mpopt's "LGR" segment of degree p holds -1, the p - 1 roots of the Jacobi polynomial
P^(1,0)_(p-1) and +1, and collocates the dynamics at all its nodes but its start, and in the
first segment at t0 as well (its composite differentiation matrix keeps the first row), which
with the initial state fixed leaves only the controls at t0 to meet those n_x extra equations.
That is probably why it converges more slowly than the hand-written Radau collocation of the
same size on the cart-pole and the brachistochrone (1e-2 and 8e-6 at 20 segments, against
8e-5 and 7e-11; see benchmarks/README.md).

IPOPT: mpopt's own options (``print_level 0``, ``sb``, ``max_iter 2000``) with IPOPT's default
``acceptable_tol 1e-6`` restored (mpopt loosens it to 1e-4), ``tol 1e-8`` and
``max_cpu_time = cap`` (per solve). The iterations are counted over all solves of the
h-adaptive loop by wrapping the CasADi solver that mpopt creates.
"""

from __future__ import annotations

import contextlib
import io
import time

from . import _venv
from ._run import Run

VENV = "mpopt"
DEGREE = 3
TOL_RESIDUAL = 1e-4
HOW = ("/root/.pyenv/versions/3.12.1/bin/python3.12 -m venv benchmarks/.venvs/mpopt; "
       "benchmarks/.venvs/mpopt/bin/pip install mpopt")  # fmt: skip


def available() -> str | None:
    """None if mpopt's environment exists, else how to make it."""
    return _venv.missing(VENV, HOW)


def solve(problem, intervals: int, cap: float = 60.0, adaptive: bool = False) -> Run:  # noqa: ANN001
    """Solve ``problem`` with mpopt in its environment (see the module)."""
    return _venv.solve_in(VENV, "mpopt_peer", problem, intervals, cap, adaptive=adaptive)


def solve_here(problem, intervals: int, cap: float = 60.0, adaptive: bool = False) -> Run:  # noqa: ANN001
    """In mpopt's environment: state and solve ``problem`` (see the module)."""
    import casadi as ca
    from mpopt import mp
    from problems import limits

    mp.mpopt._MUTE_ = True
    started = time.perf_counter()
    states, controls = problem.states, problem.controls
    n_x, n_u = len(states), len(controls)
    sign = 1.0 if problem.sense == "min" else -1.0

    def split(x, u) -> tuple[list, list]:  # noqa: ANN001
        return [x[i] for i in range(n_x)], [u[i] for i in range(n_u)]

    ocp = mp.OCP(n_states=n_x, n_controls=n_u, n_phases=1)
    ocp.dynamics[0] = lambda x, u, t: problem.dynamics(*split(x, u), ca)
    if problem.lagrange is not None:
        ocp.running_costs[0] = lambda x, u, t: sign * problem.lagrange(*split(x, u), ca)
    if problem.mayer is not None:
        ocp.terminal_costs[0] = lambda xf, tf, x0, t0: sign * problem.mayer(
            [xf[i] for i in range(n_x)]
        )  # fmt: skip
    finals = [(i, s.final, s.nominal) for i, s in enumerate(states) if s.final is not None]
    if finals:
        ocp.terminal_constraints[0] = lambda xf, tf, x0, t0: [
            (xf[i] - value) / nominal for i, value, nominal in finals
        ]  # fmt: skip

    if any(state.initial is None for state in states):
        raise ValueError("mpopt fixes every initial state (ocp.x00)")
    ocp.x00[0] = [state.initial for state in states]
    ocp.xf0[0] = [float(state.guess_at(1.0)) for state in states]
    ocp.u00[0] = ocp.uf0[0] = [control.guess for control in controls]
    ocp.lbx[0], ocp.ubx[0] = (list(side) for side in zip(*map(limits, states)))
    ocp.lbu[0], ocp.ubu[0] = (list(side) for side in zip(*map(limits, controls)))
    ocp.scale_x = [1.0 / state.nominal for state in states]
    ocp.scale_u = [1.0 / control.nominal for control in controls]
    if problem.free_time:
        ocp.lbtf[0], ocp.ubtf[0] = 0.0, problem.t_final.upper
        ocp.tf0[0] = problem.t_final.guess
        ocp.scale_t = 1.0 / problem.t_final.nominal
    else:
        ocp.lbtf[0] = ocp.ubtf[0] = ocp.tf0[0] = problem.t_final
        ocp.scale_t = 1.0 / problem.t_final
    ocp.validate()

    options = {"ipopt.tol": 1e-8, "ipopt.acceptable_tol": 1e-6, "ipopt.max_cpu_time": cap}
    stats = []
    with contextlib.redirect_stdout(io.StringIO()):
        if adaptive:
            mpo = mp.mpopt_h_adaptive(ocp, intervals, DEGREE, "LGR")
            mpo.tol_residual[0] = TOL_RESIDUAL
        else:
            mpo = mp.mpopt(ocp, intervals, DEGREE, "LGR")
        mpo.create_solver(options=options)
        nlp_solver = mpo.nlp_solver

        def counted(**inputs: object) -> dict:
            result = nlp_solver(**inputs)
            stats.append(nlp_solver.stats())
            return result

        mpo.nlp_solver = counted
        if adaptive:
            mpopt_options = {"method": "residual", "sub_method": "merge_split"}
            solution = mpo.solve(max_iter=10, mpopt_options=mpopt_options)
        else:
            solution = mpo.solve()
    elapsed = time.perf_counter() - started

    last = stats[-1] if stats else {}
    tf_index = mpo._Npoints * (n_x + n_u) + 1  # Z = [X, U, t0, tf, a], scaled
    return Run(
        success=bool(last.get("success", False)),
        status=str(last.get("return_status", "")),
        objective=sign * float(solution["f"]) * problem.report,
        tf=float(solution["x"][tf_index]) / ocp.scale_t,
        iterations=sum(int(s.get("iter_count", 0)) for s in stats) if stats else -1,
        time=elapsed,
    )
