"""Does fatrop pay on judo's kind of NLP? (issue 19, item 3: the lever measured before it is built)

fatrop solves an NLP only with the stage-wise structure of an optimal control problem: the
variables ordered stage by stage (x_0, u_0, x_1, u_1, ..., x_N), each stage's constraints next
to it, and the stages joined by explicit gap equations ``x_{k+1} = F(x_k, u_k)``, given to
CasADi's interface stage by stage (``structure_detection="manual"``: each stage's numbers of
states, controls and constraints; ``"auto"`` takes the collocation equations, linear in a node
value, for gaps, and refuses this NLP). judo's transcription
(all states, then all controls) has none of it, so ``Optimizer(solver="fatrop")`` runs
unstructured. Before judo is given a stage-wise transcription, this measures what it would buy:
judo's own scheme, Radau collocation on a mesh of intervals (the cart-pole and the Bryson-Denham
problem of ``benchmarks/problems.py``), written stage-wise in plain CasADi, one stage per
interval:

- the stage's state x_k: the state at the interval's start;
- its controls: the state at the interval's other nodes (its end among them) and the control at
  its collocation nodes;
- its constraints: the collocation equations and the control bounds;
- the gap: x_{k+1} equals the interval's end node (linear, explicit).

The same NLP, built once, is solved by fatrop (``structure_detection="manual"``) and by IPOPT
(the options an expert sets: ``expand``, ``detect_simple_bounds``; MUMPS), from the same
straight-line start, to the same tolerance (1e-8), five times each; the medians are printed.

    python benchmarks/experiments/fatrop_stagewise.py
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import casadi as ca
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from problems import PROBLEMS, Problem, limits  # noqa: E402

from judo.interesso.points import Radau  # noqa: E402


def stagewise(problem: Problem, intervals: int, degree: int) -> tuple[dict, dict, list[int]]:
    """The problem as a stage-wise NLP (``{"x", "f", "g"}``, its bounds and start, and each
    stage's number of variables)."""
    points = Radau(degree)
    D = np.asarray(points.differentiation())  # (degree) x (degree + 1), on [-1, 1]
    weights = np.asarray(points.quadrature_weights())
    nx, nu = len(problem.states), len(problem.controls)
    h = problem.t_final / intervals
    x = ca.SX.sym("x", nx)
    u = ca.SX.sym("u", nu)
    rates = ca.Function("f", [x, u], [ca.vertcat(*problem.dynamics(list(ca.vertsplit(x)),
                                                                   list(ca.vertsplit(u)), ca))])
    cost = ca.Function("l", [x, u], [problem.lagrange(list(ca.vertsplit(x)),
                                                      list(ca.vertsplit(u)), ca)])
    z, lbz, ubz, z0, g, lbg, ubg, sizes = [], [], [], [], [], [], [], []
    objective = 0
    state_bounds = [limits(s) for s in problem.states]
    control_bounds = [limits(c) for c in problem.controls]

    def guess(tau: float) -> list[float]:
        return [float(s.guess_at(np.array([tau]))[0]) for s in problem.states]

    def add(symbol, lower, upper, start) -> None:  # noqa: ANN001
        z.append(symbol)
        lbz.extend(lower)
        ubz.extend(upper)
        z0.extend(start)

    start = ca.MX.sym("x_0", nx)
    first = [s.initial if s.initial is not None else b[0] for s, b in zip(problem.states,
                                                                             state_bounds)]
    first_upper = [s.initial if s.initial is not None else b[1]
                   for s, b in zip(problem.states, state_bounds)]  # fmt: skip
    add(start, first, first_upper, guess(0.0))
    for k in range(intervals):
        nodes = ca.MX.sym(f"X_{k}", nx, degree)  # the nodes after the first, the end the last
        controls = ca.MX.sym(f"U_{k}", nu, degree)
        taus = (k + (np.asarray(points.state_nodes()[1:]) + 1) / 2) / intervals
        add(ca.vec(nodes), [b[0] for _ in range(degree) for b in state_bounds],
            [b[1] for _ in range(degree) for b in state_bounds],
            [v for tau in taus for v in guess(tau)])  # fmt: skip
        add(ca.vec(controls), [b[0] for _ in range(degree) for b in control_bounds],
            [b[1] for _ in range(degree) for b in control_bounds],
            [c.guess for _ in range(degree) for c in problem.controls])  # fmt: skip
        sizes.append(nx + nx * degree + nu * degree)
        X = ca.horzcat(start, nodes)
        collocated = X[:, :degree]  # Radau: the collocation nodes are the first `degree`
        f = rates.map(degree)(collocated, controls)
        objective += h / 2 * ca.sum2(cost.map(degree)(collocated, controls) * weights[None, :])
        following = ca.MX.sym(f"x_{k + 1}", nx)
        # Stage by stage, as fatrop's manual structure reads them: the gap, explicit in
        # x_{k+1}, then the stage's own constraints (the collocation equations).
        g.append(following - nodes[:, -1])
        g.append(ca.vec(X @ D.T - h / 2 * f))
        lbg.extend([0.0] * nx * (degree + 1))
        ubg.extend([0.0] * nx * (degree + 1))
        last = k + 1 == intervals
        lower = [s.final if last and s.final is not None else b[0]
                 for s, b in zip(problem.states, state_bounds)]  # fmt: skip
        upper = [s.final if last and s.final is not None else b[1]
                 for s, b in zip(problem.states, state_bounds)]  # fmt: skip
        add(following, lower, upper, guess((k + 1) / intervals))
        start = following
    sizes.append(nx)
    nlp = {"x": ca.vertcat(*z), "f": objective, "g": ca.vertcat(*g)}
    data = {"lbx": lbz, "ubx": ubz, "x0": z0, "lbg": lbg, "ubg": ubg}
    return nlp, data, sizes


def timed(solver: ca.Function, data: dict, repeat: int = 5) -> tuple[float, float, int, str]:
    """Median solve time, objective, iterations and status over ``repeat`` solves."""
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        result = solver(**data)
        times.append(time.perf_counter() - started)
    stats = solver.stats()
    return (statistics.median(times), float(result["f"]), int(stats.get("iter_count", -1)),
            str(stats.get("return_status", stats.get("success"))))  # fmt: skip


def main() -> None:
    print("| problem | mesh | NLP variables | solver | build s | solve s | iterations | "
          "objective | status |")  # fmt: skip
    print("|---|---|---:|---|---:|---:|---:|---|---|")
    cases = (("cart_pole", 40, 4), ("cart_pole", 160, 4), ("bryson_denham", 40, 4),
             ("bryson_denham", 160, 4))  # fmt: skip
    for name, intervals, degree in cases:
        problem = PROBLEMS[name]
        nlp, data, sizes = stagewise(problem, intervals, degree)
        nx = len(problem.states)
        for solver, options in (
            ("ipopt", {"expand": True, "detect_simple_bounds": True, "print_time": False,
                       "ipopt": {"print_level": 0, "sb": "yes", "tol": 1e-8}}),
            ("fatrop", {"expand": True, "structure_detection": "manual", "print_time": False,
                        "N": intervals, "nx": [nx] * (intervals + 1),
                        "nu": [s - nx for s in sizes[:-1]] + [0],
                        "ng": [nx * degree] * intervals + [0],
                        "fatrop": {"print_level": 0, "tol": 1e-8}}),
        ):  # fmt: skip
            started = time.perf_counter()
            function = ca.nlpsol(solver, solver, nlp, options)
            built = time.perf_counter() - started
            solve, objective, iterations, status = timed(function, data)
            print(f"| {name} | {intervals} x Radau({degree}) | {nlp['x'].numel()} | {solver} | "
                  f"{built:.3f} | {solve:.3f} | {iterations} | {objective:.10g} | {status} |")


if __name__ == "__main__":
    main()
