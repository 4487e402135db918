"""How the cost of a solve grows with the work (issue 19): one solve on a fixed mesh
(``tolerance=None``), its build (judo's transcription, then CasADi's solver with its
derivatives) and its time per IPOPT iteration (the NLP function evaluations, by CasADi's own
timers, and the rest: IPOPT's and MUMPS' work), against

- the number of intervals, 20 to 5000 x Radau(3), of the cart-pole and the shuttle
  (``examples/``);
- the number of states, 2 to 100, of the heat equation by the method of lines
  (``scaling.heat``: tridiagonal dynamics, a boundary control, a tracking objective) on
  20 x RadauIIA(4).

    PYTHONPATH=src python benchmarks/growth.py                 # both sweeps (about 10 minutes)
    PYTHONPATH=src python benchmarks/growth.py intervals       # the intervals only
    PYTHONPATH=src python benchmarks/growth.py states          # the states only
    PYTHONPATH=src python benchmarks/growth.py intervals --sizes 100 1000
    PYTHONPATH=src python benchmarks/growth.py cause           # why the shuttle's build is not

``cause`` times what CasADi's ``nlpsol`` does for the Hessian of the Lagrangian (its sparsity
and its star colouring) on the cart-pole's and the shuttle's NLPs, and, in plain CasADi, the
build with one free duration in every node's rates against a copy of it per node.

Every solve is capped at ``max_wall_time`` (120 s). Each table ends with the slope of log time
against log size (1 is linear), over every size and over the larger half, where the fixed
costs no longer hide the growth. The tables are in benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import profile as timing  # noqa: E402  (benchmarks/profile.py, not the standard library's)

import scaling  # noqa: E402

from judo import interesso  # noqa: E402
from judo.interesso.transcription.transcribe import transcribe  # noqa: E402

CAP = {"max_wall_time": 120.0}
INTERVALS = (20, 50, 100, 200, 500, 1000, 2000, 5000)
STATES = (2, 5, 10, 20, 50, 100)
CAUSE = (500, 1000, 2000)


@dataclass(frozen=True)
class Row:
    """One solve's measured costs (seconds), by the size swept."""

    size: int
    variables: int
    transcription: float
    solver: float
    iterations: int
    solve: float
    evaluations: float
    rest: float  # of optimize(): reading back the results and assessing their accuracy
    busy: float  # the process's CPU time over the wall time of optimize(): below 1, contended
    objective: float
    status: str

    @property
    def build(self) -> float:
        """The NLP's build: the transcription and CasADi's solver."""
        return self.transcription + self.solver

    @property
    def per_iteration(self) -> float:
        """The solve's time per IPOPT iteration."""
        return self.solve / max(self.iterations, 1)


def measure(size: int, build: Callable, optimizer: interesso.Optimizer) -> Row:
    """One solve of ``build(optimizer)``'s model, timed (see :func:`profile.recording`)."""
    dop = build(optimizer)
    with timing.recording() as solves:
        started, cpu = time.perf_counter(), time.process_time()
        dop.optimize()
        wall, cpu = time.perf_counter() - started, time.process_time() - cpu
    summary = dop.summary()
    solver = sum(result.build_time for _, result, _ in solves)
    evaluations = sum(sum(spent.values()) for _, _, spent in solves)
    try:
        objective = dop.objective_value()
    except Exception:  # noqa: BLE001  (no solution to read)
        objective = math.nan
    return Row(
        size=size,
        variables=summary.variables,
        transcription=summary.build_time - solver,
        solver=solver,
        iterations=summary.iterations,
        solve=summary.solve_time,
        evaluations=evaluations,
        rest=wall - summary.build_time - summary.solve_time,
        busy=cpu / wall,
        objective=objective,
        status=dop.termination_status().name,
    )


def slope(rows: list[Row], cost: Callable[[Row], float]) -> float:
    """The least-squares slope of log cost against log size."""
    sizes = np.log([row.size for row in rows])
    return float(np.polyfit(sizes, np.log([cost(row) for row in rows]), 1)[0])


def table(title: str, unit: str, rows: list[Row]) -> None:
    """The rows as a Markdown table, with the growth's slopes after it."""
    print(f"\n{title}\n")
    print(f"| {unit} | NLP variables | transcription s | solver s | build s "
          f"| build us per {unit} | iterations | solve s | ms per iteration "
          f"| us per iteration per {unit} | evaluations | rest s | CPU/wall "
          "| objective |")  # fmt: skip
    print("|---:" * 13 + "|---|")
    for row in rows:
        share = row.evaluations / row.solve if row.solve > 0 else math.nan
        print(
            f"| {row.size} | {row.variables} | {row.transcription:.3f} | {row.solver:.3f} "
            f"| {row.build:.3f} | {1e6 * row.build / row.size:.0f} | {row.iterations} "
            f"| {row.solve:.2f} | {1e3 * row.per_iteration:.2f} "
            f"| {1e6 * row.per_iteration / row.size:.0f} | {share:.0%} | {row.rest:.3f} "
            f"| {row.busy:.2f} "
            f"| {row.objective:.10g} {'' if row.status == 'LOCALLY_SOLVED' else row.status} |"
        )
    costs = {
        "transcription": lambda row: row.transcription,
        "solver": lambda row: row.solver,
        "build": lambda row: row.build,
        "per iteration": lambda row: row.per_iteration,
        "rest": lambda row: row.rest,
    }
    larger = rows[len(rows) // 2 :]
    for label, part in (("every size", rows), (f"{unit} >= {larger[0].size}", larger)):
        if len(part) > 1:
            fitted = ", ".join(f"{name} {slope(part, cost):.2f}" for name, cost in costs.items())
            print(f"\nlog-log slope, {label}: {fitted}")


def sweep(
    name: str, sizes: tuple[int, ...], case: Callable[[int], tuple[Callable, interesso.Optimizer]]
) -> list[Row]:
    """A row per size: ``case(size)`` gives the model's build and the optimizer (its mesh and
    points), solved once on that mesh; first, untimed, the smallest size (imports, caches)."""

    def run(size: int) -> Row:
        build, optimizer = case(size)
        optimizer.tolerance, optimizer.solver_options = None, dict(CAP)
        return measure(size, build, optimizer)

    run(min(sizes))
    rows = []
    for size in sizes:
        rows.append(run(size))
        print(f"  {name} {size}: {rows[-1]}", file=sys.stderr, flush=True)
    return rows


def intervals(sizes: tuple[int, ...]) -> None:
    """The cart-pole and the shuttle on ``sizes`` x Radau(3)."""
    for name, module in (("cart-pole", timing.cart_pole), ("shuttle", timing.space_shuttle)):

        def model(optimizer: interesso.Optimizer, module=module):  # noqa: ANN001, ANN202
            return module.build(optimizer)[0]

        rows = sweep(
            name,
            sizes,
            lambda size: (model, interesso.Optimizer(intervals=size, points=interesso.Radau(3))),
        )
        table(f"{name}, N x Radau(3)", "N", rows)


def states(sizes: tuple[int, ...]) -> None:
    """The heat equation with ``sizes`` states on 20 x RadauIIA(4)."""

    def case(size: int) -> tuple[Callable, interesso.Optimizer]:
        spec = scaling.heat(size)
        optimizer = interesso.Optimizer(intervals=20, points=interesso.RadauIIA(4))
        return lambda o: scaling.judo_model(spec, o), optimizer

    rows = sweep("heat", sizes, case)
    table("heat equation, n states, 20 x RadauIIA(4)", "n", rows)


def hessian_costs(nlp: object) -> tuple[int, int, float, float]:
    """What CasADi's ``nlpsol`` does to find the Hessian of the Lagrangian's colouring, timed:
    its sparsity (by propagating dependencies through the gradient) and its star colouring.
    Returns the Hessian's nonzeros, its number of colours and the two times."""
    lam = ca.MX.sym("lam", nlp.g.numel())
    gradient = ca.gradient(ca.densify(nlp.f) + ca.dot(lam, nlp.g), nlp.z)
    started = time.perf_counter()
    pattern = ca.jacobian_sparsity(gradient, nlp.z)
    found = time.perf_counter()
    colours = pattern.star_coloring().size2()
    return pattern.nnz(), colours, found - started, time.perf_counter() - found


def duration_copies(nodes: int, copies: bool) -> float:
    """Plain CasADi: the build of ``nlpsol`` for an explicit-Euler transcription on ``nodes``
    nodes of 6 states and 2 controls (the shuttle's sizes, made-up dynamics) whose free duration
    multiplies every node's rates (``copies=False``) or enters each node through a copy of its
    own tied to the previous one by a linear equality (``copies=True``)."""
    x, u = ca.MX.sym("x", 6), ca.MX.sym("u", 2)
    rates = ca.vertcat(
        x[3] * ca.sin(x[4]),
        x[3] * ca.cos(x[4]) * ca.cos(x[5]) / x[0],
        x[3] * ca.sin(x[5]) / ca.cos(x[1]),
        -ca.exp(-x[0]) * x[3] ** 2 * (1 + u[0] ** 2) - ca.sin(x[4]),
        ca.exp(-x[0]) * x[3] * u[0] * ca.cos(u[1]) + ca.cos(x[4]) * x[3] / x[0],
        ca.exp(-x[0]) * x[3] * u[0] * ca.sin(u[1]) / ca.cos(x[4]),
    )
    X, U, tf = ca.MX.sym("X", 6, nodes + 1), ca.MX.sym("U", 2, nodes), ca.MX.sym("tf")
    f = ca.Function("f", [x, u], [rates]).map(nodes, "serial")(X[:, :nodes], U)
    variables, links = [ca.vec(X), ca.vec(U), tf], []
    if copies:
        d = ca.MX.sym("d", 1, nodes)
        variables.append(ca.vec(d))
        links = [d[0] - tf, ca.vec(d[1:] - d[:-1])]
        f = f * ca.repmat(d, 6, 1)
    else:
        f = tf * f
    defects = ca.vec(X[:, 1:] - X[:, :nodes] - f / nodes)
    problem = {"x": ca.vertcat(*variables), "f": X[1, -1], "g": ca.vertcat(defects, *links)}
    started = time.perf_counter()
    ca.nlpsol("s", "ipopt", problem, {"print_time": False, "ipopt": {"print_level": 0}})
    return time.perf_counter() - started


def cause(sizes: tuple[int, ...]) -> None:
    """Why the shuttle's solver build grows faster than its mesh: the Hessian's colouring."""
    print("\n| problem | N | NLP variables | Hessian nonzeros | colours | sparsity s "
          "| star colouring s |")  # fmt: skip
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, module in (("cart-pole", timing.cart_pole), ("shuttle", timing.space_shuttle)):
        for size in sizes:
            dop, _ = module.build(interesso.Optimizer())
            mesh = interesso.Mesh.uniform(size, 3)
            nlp, _ = transcribe(dop._problem, [mesh], family=interesso.Radau)  # noqa: SLF001
            nonzeros, colours, sparsity, colouring = hessian_costs(nlp)
            print(f"| {name} | {size} | {nlp.z.numel()} | {nonzeros} | {colours} "
                  f"| {sparsity:.3f} | {colouring:.3f} |", flush=True)  # fmt: skip
    print("\n| nodes | one duration: nlpsol s | a copy per node: nlpsol s |")
    print("|---:|---:|---:|")
    for size in sizes:
        nodes = 3 * size
        print(f"| {nodes} | {duration_copies(nodes, False):.3f} "
              f"| {duration_copies(nodes, True):.3f} |", flush=True)  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweeps", nargs="*", help="intervals, states (both by default), or cause")
    parser.add_argument("--sizes", nargs="+", type=int, help="instead of the sweep's sizes")
    arguments = parser.parse_args()
    sweeps = arguments.sweeps or ["intervals", "states"]
    if not set(sweeps) <= {"intervals", "states", "cause"}:
        parser.error(f"the sweeps are intervals, states and cause, not {', '.join(sweeps)}")
    if "intervals" in sweeps:
        intervals(tuple(arguments.sizes or INTERVALS))
    if "states" in sweeps:
        states(tuple(arguments.sizes or STATES))
    if "cause" in sweeps:
        cause(tuple(arguments.sizes or CAUSE))


if __name__ == "__main__":
    main()
