"""What the derivatives from per-node blocks cost against the whole graph's, mesh by mesh:
the build (``graph_derivative_options`` against the default ``derivative_options``: the
graph's Jacobian, the Hessian from per-node blocks) and one evaluation of hess_lag and of
jac_g each way, on the meshes of one default solve of each of the five harness problems.

    PYTHONPATH=src python benchmarks/node_cost.py                     # the five problems
    PYTHONPATH=src python benchmarks/node_cost.py space_shuttle --batches 15

CPU times (``time.process_time()``): builds in ms, the best of ``--batches`` builds (each on a
fresh NLP's functions, CasADi's caches of the model's derivatives warm); evaluations in us,
the best of ``--batches`` batches of 10 calls. The largest difference of the two forms'
values relative to the matrix's largest entry is printed.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from judo.interesso.solvers.functions import derivative_options, graph_derivative_options
from judo.interesso.solvers.node_derivatives import node_derivative_options

sys.path.insert(0, str(Path(__file__).resolve().parent))

from eval_cost import meshes_of, per_call  # noqa: E402
from problems import PROBLEMS, chosen  # noqa: E402


def best_build(build: Any, nlp: Any, batches: int) -> tuple[float, Any]:
    """The best CPU ms of ``build(nlp)`` over ``batches`` builds, and the last result."""
    best, options = float("inf"), None
    for _ in range(batches):
        started = time.process_time()
        options = build(nlp)
        best = min(best, time.process_time() - started)
    return 1000 * best, options


def row(nlp: Any, batches: int) -> str:
    """One mesh's cells: variables; the builds of the whole graph's derivatives and of the
    default's (the graph's Jacobian, the Hessian from per-node blocks); one evaluation of the
    Hessian each way, and of the per-node Jacobian against the graph's."""
    old_ms, old = best_build(graph_derivative_options, nlp, batches)
    new_ms, default = best_build(derivative_options, nlp, batches)
    new = node_derivative_options(nlp)
    if new is None:
        return f"| {nlp.z.numel()} | {old_ms:.2f} | (not handled) | | | | | |"
    rng = np.random.default_rng(0)
    z = nlp.z0 + 0.1 * rng.normal(size=nlp.z.numel())
    lam_g = rng.normal(size=nlp.g.numel())
    cells = [f"{nlp.z.numel()}", f"{old_ms:.2f}", f"{new_ms:.2f}"]
    worst = 0.0
    for key, arguments in (
        ("hess_lag", [z, np.zeros(0), 0.7, lam_g]),
        ("jac_g", [z, np.zeros(0)]),
    ):
        a, b = old[key](*arguments), new[key](*arguments)
        a, b = (value[-1] if isinstance(value, tuple) else value for value in (a, b))
        scale = max(float(np.abs(a.full()).max(initial=0.0)), 1e-300)
        worst = max(worst, float(np.abs(a.full() - b.full()).max(initial=0.0)) / scale)
        cells += [
            f"{per_call(old[key], arguments, batches):.0f}",
            f"{per_call(new[key], arguments, batches):.0f}",
        ]
    assert default["hess_lag"].name() == new["hess_lag"].name()
    return "| " + " | ".join(cells) + f" | {worst:.0e} |"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problems", nargs="*", help=f"of {', '.join(PROBLEMS)} (the five)")
    parser.add_argument("--batches", type=int, default=10)
    arguments = parser.parse_args()
    names = chosen(parser, arguments.problems)
    print(
        "| problem | variables | build, graph ms | build, default ms | Hessian, graph us "
        "| per-node us | Jacobian, graph us | per-node us (not used) | largest difference |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name in names:
        for nlp in meshes_of(name):
            print(f"| {name} " + row(nlp, arguments.batches), flush=True)


if __name__ == "__main__":
    main()
