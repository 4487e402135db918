"""What one evaluation of the NLP's derivatives costs IPOPT, mesh by mesh: the constraint
Jacobian and the Lagrangian's Hessian as judo gives them (``derivative_options``: the MX graph,
the phase function mapped over the nodes), against the same functions expanded to one SX
graph (``Function.expand()``, what an expert's ``expand=True`` evaluates), and what building
and expanding them costs. The meshes are those of one default solve of each problem.

    PYTHONPATH=src python benchmarks/eval_cost.py                   # the five problems
    PYTHONPATH=src python benchmarks/eval_cost.py space_shuttle --batches 15

CPU times (``time.process_time()``): the best of ``--batches`` batches of calls, microseconds
per call; the build and the expansion in milliseconds. The values of both forms agree to
rounding (the largest difference relative to 1 + |value| is printed). The measured figures
are in benchmarks/README.md (issue 28, branch build4).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from judo import interesso
from judo.interesso.solvers.functions import derivative_options
from judo.interesso.solving import meshsolve

sys.path.insert(0, str(Path(__file__).resolve().parent))

from problems import PROBLEMS, chosen  # noqa: E402


def meshes_of(name: str) -> list[Any]:
    """The NLPs of one default solve of the harness problem ``name``, in the order solved."""
    nlps: list[Any] = []
    original = meshsolve.solve_nlp

    def spy(nlp: Any, *args: Any, **kwargs: Any) -> Any:
        nlps.append(nlp)
        return original(nlp, *args, **kwargs)

    meshsolve.solve_nlp = spy
    try:
        PROBLEMS[name].judo_build(interesso.Optimizer()).optimize()
    finally:
        meshsolve.solve_nlp = original
    return nlps


def per_call(function: Callable[..., Any], arguments: list[Any], batches: int) -> float:
    """The best over ``batches`` batches of 10 calls of CPU microseconds per call."""
    function(*arguments)
    best = float("inf")
    for _ in range(batches):
        started = time.process_time()
        for _ in range(10):
            function(*arguments)
        best = min(best, (time.process_time() - started) / 10)
    return 1e6 * best


def _last(value: Any) -> Any:
    """A function's last result (the derivative) when it gives several."""
    return value[-1] if isinstance(value, tuple) else value


def row(nlp: Any, batches: int) -> str:
    """One mesh's line: the build, then per derivative the MX and SX costs and the expansion."""
    started = time.process_time()
    options = derivative_options(nlp)
    built = 1000 * (time.process_time() - started)
    rng = np.random.default_rng(0)
    z = nlp.z0 + 0.1 * rng.normal(size=nlp.z.numel())
    lam_g = rng.normal(size=nlp.g.numel())
    cells = [f"{nlp.z.numel()}", f"{built:.2f}"]
    worst = 0.0
    for key, arguments in (
        ("jac_g", [z, np.zeros(0)]),
        ("hess_lag", [z, np.zeros(0), 0.7, lam_g]),
    ):
        function = options[key]
        started = time.process_time()
        expanded = function.expand()
        expansion = 1000 * (time.process_time() - started)
        ours, theirs = function(*arguments), expanded(*arguments)
        ours, theirs = (
            value[-1] if isinstance(value, tuple) else value for value in (ours, theirs)
        )
        difference = np.abs(ours.full() - theirs.full()) / (1 + np.abs(ours.full()))
        worst = max(worst, float(difference.max(initial=0.0)))
        mx, sx = per_call(function, arguments, batches), per_call(expanded, arguments, batches)
        cells += [f"{mx:.0f}", f"{sx:.0f}", f"{expansion:.1f}"]
    return "| " + " | ".join(cells) + f" | {worst:.0e} |"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problems", nargs="*", help=f"of {', '.join(PROBLEMS)} (the five)")
    parser.add_argument("--batches", type=int, default=10)
    arguments = parser.parse_args()
    names = chosen(parser, arguments.problems)
    print(
        "| problem | variables | derivatives built ms | Jacobian MX us | SX us | expand ms "
        "| Hessian MX us | SX us | expand ms | largest difference |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name in names:
        for nlp in meshes_of(name):
            print(f"| {name} " + row(nlp, arguments.batches))


if __name__ == "__main__":
    main()
