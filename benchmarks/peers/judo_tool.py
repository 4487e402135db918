"""judo itself, as a tool of the benchmarks: its default solve (mesh refinement to the default
tolerance) or one solve on a fixed mesh of a point family, both from the problem's judo model
(examples/ for the seeds)."""

from __future__ import annotations

import math
import time

from judo import interesso

from ._run import Run

POINTS = {"radauiia": interesso.RadauIIA, "radau": interesso.Radau, "lobatto": interesso.Lobatto,
          "gauss": interesso.Gauss}


def available() -> str | None:
    return None


def solve(problem, intervals: int | None = None, points: str = "radau",  # noqa: ANN001
          degree: int = 3, cap: float = 60.0, method: str = "collocation") -> Run:  # fmt: skip
    """judo's default solve (``intervals=None``: ``interesso.Optimizer()`` with only the time
    cap added), or one solve on ``intervals`` intervals of ``points`` of ``degree`` by
    collocation or by an integrated residual mode (``method="alternating"``, ...)."""
    options = {"max_cpu_time": cap}
    started = time.perf_counter()
    if intervals is None:
        optimizer = interesso.Optimizer(solver_options=options)
    else:
        scheme = (interesso.Collocation() if method == "collocation"
                  else interesso.IntegratedResiduals(method))  # fmt: skip
        optimizer = interesso.Optimizer(intervals=intervals, points=POINTS[points](degree),
                                        method=scheme, tolerance=None,
                                        solver_options=options)  # fmt: skip
    dop = problem.judo_build(optimizer)
    dop.optimize()
    elapsed = time.perf_counter() - started
    summary = dop.summary()
    status = dop.termination_status()
    try:
        objective = dop.objective_value() * problem.report
    except Exception:  # noqa: BLE001  (no solution to read)
        objective = math.nan
    return Run(success=status.is_success, status=status.name, objective=objective,
               iterations=summary.iterations, time=elapsed,
               build_time=elapsed - summary.solve_time)  # fmt: skip
