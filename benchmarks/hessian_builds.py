"""What building the whole graph's Hessian of the Lagrangian costs, three ways, by mesh size:
``block_hessian`` (judo's, the globals apart), one ``casadi.hessian`` of the whole, and the
Hessian CasADi's ``nlpsol`` makes itself when IPOPT is given no ``hess_lag`` (its creation
without one, less its creation with one). The NLP is the first of
``interesso.Optimizer(intervals=N)`` on a harness problem (``problems.py``) or a library
problem (``judo.problems``).

    PYTHONPATH=src python benchmarks/hessian_builds.py brachistochrone 20 50 100 200 400
    PYTHONPATH=src python benchmarks/hessian_builds.py goddard_three_phase 10 50 100

CPU milliseconds (``time.process_time()``), the best of ``--batches`` builds. The measured
figures are in benchmarks/README.md (issue 28, branch deriv7).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import casadi

from judo import interesso
from judo.interesso.solvers import functions
from judo.interesso.solving import meshsolve

sys.path.insert(0, str(Path(__file__).resolve().parent))

from problems import PROBLEMS  # noqa: E402


class _Stop(Exception):
    """Raised by the spy once it has the first NLP."""


def first_nlp(name: str, intervals: int) -> Any:
    """The first NLP of a default solve of ``name`` on ``intervals`` intervals (not solved)."""
    if name in PROBLEMS:
        build = PROBLEMS[name].judo_build
    else:
        from judo.problems import PROBLEMS as LIBRARY

        build = {entry.name: entry.build for entry in LIBRARY}[name]
    got: list[Any] = []
    original = meshsolve.solve_nlp

    def spy(nlp: Any, *args: Any, **kwargs: Any) -> Any:
        got.append(nlp)
        raise _Stop

    meshsolve.solve_nlp = spy
    try:
        build(interesso.Optimizer(intervals=intervals, max_refinements=0)).optimize()
    except _Stop:
        pass
    finally:
        meshsolve.solve_nlp = original
    return got[0]


def best(build: Callable[[], Any], batches: int) -> float:
    """The best CPU milliseconds of ``build()`` over ``batches`` calls."""
    spent = float("inf")
    for _ in range(batches):
        started = time.process_time()
        build()
        spent = min(spent, time.process_time() - started)
    return 1000 * spent


def row(nlp: Any, batches: int) -> str:
    """One NLP's cells: variables, globals, the three builds."""
    z, p = nlp.z, casadi.MX.sym("p", 0, 1)
    lam_f, lam_g = casadi.MX.sym("lam_f"), casadi.MX.sym("lam_g", nlp.g.numel())
    lagrangian = lam_f * casadi.densify(nlp.f) + casadi.dot(lam_g, nlp.linear[1])
    names = (["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])

    def hessian(matrix: Callable[[], casadi.MX]) -> Callable[[], casadi.Function]:
        inputs = [z, p, lam_f, lam_g]
        return lambda: casadi.Function("h", inputs, [casadi.triu(matrix())], *names)

    blocks = best(hessian(lambda: functions.block_hessian(lagrangian, z, nlp.blocks)), batches)
    whole_hessian = hessian(lambda: casadi.hessian(lagrangian, z)[0])
    whole = best(whole_hessian, batches)
    options = {"expand": False, "print_time": False, "ipopt": {"print_level": 0, "sb": "yes"}}
    problem = {"x": z, "f": casadi.densify(nlp.f), "g": nlp.g}
    jacobian = {"jac_g": functions.graph_derivative_options(nlp)["jac_g"]}
    given = {**jacobian, "hess_lag": whole_hessian()}
    without = best(lambda: casadi.nlpsol("s", "ipopt", problem, {**options, **jacobian}), batches)
    with_one = best(lambda: casadi.nlpsol("s", "ipopt", problem, {**options, **given}), batches)
    globals_ = sum(symbol.numel() for symbol, local in nlp.blocks or [] if not local)
    return f"| {z.numel()} | {globals_} | {blocks:.1f} | {whole:.1f} | {without - with_one:.1f} |"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problem", help="a harness or library problem's name")
    parser.add_argument("intervals", type=int, nargs="+", help="first meshes' intervals")
    parser.add_argument("--batches", type=int, default=3)
    arguments = parser.parse_args()
    header = "| problem | intervals | variables | globals | block_hessian ms | whole ms"
    print(header + " | nlpsol's own ms |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for intervals in arguments.intervals:
        nlp = first_nlp(arguments.problem, intervals)
        print(f"| {arguments.problem} | {intervals} " + row(nlp, arguments.batches), flush=True)


if __name__ == "__main__":
    main()
