"""Whether a default solve's verdict depends on rounding: the fed-batch bioreactor of
``tests/interesso/test_refinement_growth.py`` solved with its model rewritten in forms equal
in exact arithmetic (other rounding in the model's last bits), with IPOPT's Jacobian from the
whole graph (the default) or from per-node blocks (``--per-node``).

    PYTHONPATH=src python benchmarks/rounding_paths.py                  # every rewrite
    PYTHONPATH=src python benchmarks/rounding_paths.py A F --per-node

A line per rewrite: the status, the distance from the independent optimum
(``references/fed_batch_bioreactor.py``), the assessed error, IPOPT's iterations, the meshes,
and the first mesh's objective and iterations (where the paths part). Each solve takes about
a minute of CPU. The measurement is in benchmarks/README.md (issue 28, item 1).
"""

from __future__ import annotations

import argparse
import time
from typing import Any

from judo import DynModel, derivative, exp, final, initial
from judo.interesso import Optimizer
from judo.interesso.solvers import functions, ipopt, node_derivatives

OPTIMUM = 32.695193042
REWRITES = {
    "0": "as in the test",
    "A": "g3 = 21.87 (x4 / ((x4 + 0.4) (x4 + 62.5)))",
    "C": "x3' = g3 x3 - d x3",
    "D": "x4' = d (20 - x4) - 7.3 g3 x3",
    "E": "max x5(tf) x1(tf)",
    "F": "g2 = x4 exp(-5 x4) / (0.1 + x4)",
}


def bioreactor(optimizer: Optimizer, rewrite: str) -> DynModel:
    """The test's model, max x1(15) x5(15) over the feed 0 <= u <= 2, with ``rewrite``."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 15)
    x1, x2, x3 = (dop.variable(name, defined_on=t) for name in ("x1", "x2", "x3"))
    x4 = dop.variable("x4", defined_on=t, lower=0)
    x5 = dop.variable("x5", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=0, upper=2)
    product = (x4 + 0.4) * (x4 + 62.5)
    g3 = 21.87 * (x4 / product) if rewrite == "A" else 21.87 * x4 / product
    g2 = x4 * exp(-5 * x4) / (0.1 + x4) if rewrite == "F" else x4 / (0.1 + x4) * exp(-5 * x4)
    g1 = 4.75 * g3 / (0.12 + g3)
    dilution = u / x5
    dop.constraint(derivative(x1) == g1 * (x2 - x1) - dilution * x1)
    dop.constraint(derivative(x2) == g2 * x3 - dilution * x2)
    x3_rate = g3 * x3 - dilution * x3 if rewrite == "C" else (g3 - dilution) * x3
    dop.constraint(derivative(x3) == x3_rate)
    if rewrite == "D":
        dop.constraint(derivative(x4) == dilution * (20 - x4) - 7.3 * g3 * x3)
    else:
        dop.constraint(derivative(x4) == -7.3 * g3 * x3 + dilution * (20 - x4))
    dop.constraint(derivative(x5) == u)
    for variable, value in ((x1, 0), (x2, 0), (x3, 1), (x4, 5), (x5, 1)):
        dop.constraint(initial(variable) == value)
    objective = final(x5) * final(x1) if rewrite == "E" else final(x1) * final(x5)
    dop.objective("max", objective)
    return dop


def per_node_options(nlp: Any) -> dict:
    """The default derivatives but the Jacobian from per-node blocks too (heavy models)."""
    parts = ("jac_g", "hess_lag")
    heavy = functions._heavy_model(nlp)
    options = node_derivatives.node_derivative_options(nlp, parts) if heavy else None
    return functions.derivative_options(nlp) if options is None else options


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("rewrites", nargs="*", help=f"of {', '.join(REWRITES)} (all)")
    parser.add_argument("--per-node", action="store_true", help="the Jacobian from node blocks")
    arguments = parser.parse_args()
    if arguments.per_node:
        ipopt.derivative_options = per_node_options  # type: ignore[attr-defined]
    arm = "per-node" if arguments.per_node else "graph"
    for rewrite in arguments.rewrites or list(REWRITES):
        cpu = time.process_time()
        dop = bioreactor(Optimizer(), rewrite)
        dop.optimize()
        summary, first = dop.summary(), dop.summary().refinement[0]
        error = dop.solution.accuracy.max_error if dop.solution.accuracy else float("nan")
        print(
            f"{arm} {rewrite} ({REWRITES[rewrite]}): {summary.status.name}, "
            f"{abs(summary.objective - OPTIMUM) / OPTIMUM:.2e} off, error {error:.3e}, "
            f"{summary.iterations} iterations, {len(summary.refinement)} meshes; first mesh "
            f"{first.objective:.6f} in {first.solver_iterations} iterations; "
            f"{time.process_time() - cpu:.0f} s CPU",
            flush=True,
        )


if __name__ == "__main__":
    main()
