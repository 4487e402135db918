"""The default solve with the Hessian from per-node blocks against the same solve with the
whole graph's derivatives (``graph_derivative_options``), in one process, interleaved solve by
solve: the median of the paired CPU ratios per problem, with the iterations of each arm.

    PYTHONPATH=src python benchmarks/node_pairs.py                      # the five problems
    PYTHONPATH=src python benchmarks/node_pairs.py space_shuttle --pairs 15

CPU times (``time.process_time()``) of the whole ``optimize()`` (the model built anew each
time, so the per-node blocks are built in every solve, as in a user's first); the order of the
two arms alternates from pair to pair. A ratio below 1 is the per-node Hessian's gain.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import Any

from judo import interesso
from judo.interesso.solvers import functions, ipopt

sys.path.insert(0, str(Path(__file__).resolve().parent))

from problems import PROBLEMS, chosen  # noqa: E402

ARMS = {"per-node": functions.derivative_options, "graph": functions.graph_derivative_options}


def solve(name: str, arm: str) -> tuple[float, int]:
    """CPU seconds and IPOPT iterations of one default solve of ``name`` with ``arm``."""
    ipopt.derivative_options = ARMS[arm]  # type: ignore[attr-defined]
    try:
        started = time.process_time()
        dop: Any = PROBLEMS[name].judo_build(interesso.Optimizer())
        dop.optimize()
        return time.process_time() - started, dop.summary().iterations
    finally:
        ipopt.derivative_options = ARMS["per-node"]  # type: ignore[attr-defined]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problems", nargs="*", help=f"of {', '.join(PROBLEMS)} (the five)")
    parser.add_argument("--pairs", type=int, default=9)
    arguments = parser.parse_args()
    print("| problem | per-node ms | graph ms | median ratio | iterations (per-node, graph) |")
    print("|---|---:|---:|---:|---|")
    for name in chosen(parser, arguments.problems):
        solve(name, "per-node"), solve(name, "graph")  # imports and first-call costs
        times: dict[str, list[float]] = {arm: [] for arm in ARMS}
        iterations: dict[str, int] = {}
        for pair in range(arguments.pairs):
            order = list(ARMS) if pair % 2 == 0 else list(reversed(ARMS))
            for arm in order:
                spent, iterations[arm] = solve(name, arm)
                times[arm].append(spent)
        ratios = [a / b for a, b in zip(times["per-node"], times["graph"])]
        print(
            f"| {name} | {1000 * statistics.median(times['per-node']):.1f} "
            f"| {1000 * statistics.median(times['graph']):.1f} | {statistics.median(ratios):.3f} "
            f"| {iterations['per-node']}, {iterations['graph']} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
