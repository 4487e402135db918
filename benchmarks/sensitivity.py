"""What a parameter's sensitivities cost against one re-solve, and how close they are to
central differences of re-solves.

For each problem, one solve, then ``REPEATS`` interleaved rounds of:

- ``dop.dual(p)``: the parameter's dJ*/dp (a multiplier read at the solve, nothing computed);
- ``dop.sensitivity(x, p)`` from nothing cached: the Hessian of the Lagrangian and the
  Jacobian evaluated, the solver's point polished into the NLP's solution
  (``judo.interesso.sensitivity.polish``), the KKT matrix factorised, one solve, and the
  trajectory made (what the first call of a solve costs);
- the same with the polish skipped (the derivative at the solver's point, as before it);
- the same for a second variable of the same parameter (cached: the trajectory only);
- one re-solve at ``p + step`` after ``dop.set_value`` (the same NLP and CasADi solver,
  warm-started from the last solution: the cheapest re-solve judo has), and one back at
  ``p``.

Printed: the medians over the rounds, the ratio of the re-solve to the sensitivity (per round,
then its median), and the largest difference between the sensitivity and two references,
relative to the largest value of the derivative, at the final mesh's interval midpoints:

- the central difference of two such re-solves at ``p - step`` and ``p + step`` (IPOPT's
  default tolerance, whose barrier parameter holds each re-solve off the NLP's solution);
- Richardson's extrapolation of the central differences of ``step`` and ``2 step`` of
  re-solves on the final mesh to IPOPT's ``tol`` 1e-13 (the NLP's solution, to its error
  ``step^4``).

    PYTHONPATH=src python benchmarks/sensitivity.py

The measured table is in benchmarks/README.md.
"""

from __future__ import annotations

import contextlib
import statistics
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

import parameters  # noqa: E402  (the cart-pole with its pole mass a parameter)
import space_shuttle  # noqa: E402

from judo import DynModel  # noqa: E402
from judo.interesso import Optimizer  # noqa: E402
from judo.interesso.sensitivity import trajectories  # noqa: E402

REPEATS = 5


def shuttle() -> tuple[DynModel, Any, Any, Any, float]:
    """The shuttle with its initial altitude a parameter: (model, p, x, second x, step)."""
    dop, v = space_shuttle.build(altitude_parameter=True)
    return dop, v["h0"], v["h"], v["beta"], 100.0


def shuttle_fine() -> tuple[DynModel, Any, Any, Any, float]:
    """The shuttle refined to a tolerance of 1e-8: a larger NLP."""
    dop, v = space_shuttle.build(Optimizer(tolerance=1e-8), altitude_parameter=True)
    return dop, v["h0"], v["h"], v["beta"], 100.0


def cart_pole() -> tuple[DynModel, Any, Any, Any, float]:
    """The cart-pole with its pole mass a parameter."""
    dop, m2 = parameters.build(0.3)
    variables = {variable.name: variable for variable in _variables(dop)}
    return dop, m2, variables["theta"], variables["u"], 1e-4


def _variables(dop: DynModel) -> list[Any]:
    from judo.model.handles import Variable

    return [
        Variable(data.index, data.name, data.phase, dop)
        for data in dop.problem.variables
        if data.phase is not None
    ]


def _fresh_sensitivities(dop: DynModel) -> None:
    """Forget what the solution's sensitivities computed, so the next call starts over."""
    sensitivities = dop.solution.sensitivities
    sensitivities._kkt = None
    sensitivities._derivatives = {}


@contextlib.contextmanager
def _at_the_solvers_point() -> Iterator[None]:
    """Skip the polish: the sensitivities taken at the solver's point, as before it."""
    polish = trajectories.polish
    trajectories.polish = lambda *arguments: None
    try:
        yield
    finally:
        trajectories.polish = polish


def _final_meshes(dop: DynModel) -> dict[str, Any]:
    """The last solve's final mesh of each phase, by phase name."""
    phases = dop.solution.sensitivities.transcription.phases
    return {phase.name: phase_map.grid.mesh for phase, phase_map in zip(dop.problem.phases, phases)}


def _exact_difference(
    dop: DynModel, p: Any, x: Any, samples: np.ndarray, step: float, meshes: dict[str, Any]
) -> Any:
    """Richardson's extrapolation of central differences of re-solves on ``meshes`` to
    IPOPT's tol 1e-13, about the parameter's value (the model keeps that optimizer)."""
    value = dop.parameter_value(p)
    dop.optimizer = Optimizer(mesh=meshes, tolerance=None, solver_options={"tol": 1e-13})
    differences = []
    for h in (step, 2 * step):
        ends = []
        for moved in (value - h, value + h):
            dop.set_value(p, moved)
            dop.optimize()
            ends.append(dop.dyn_value(x)(samples))
        differences.append((ends[1] - ends[0]) / (2 * h))
    return (4 * differences[0] - differences[1]) / 3


def _timed(action: Callable[[], Any]) -> tuple[float, Any]:
    started = time.perf_counter()
    result = action()
    return time.perf_counter() - started, result


def measure(name: str, make: Callable[[], tuple[DynModel, Any, Any, Any, float]]) -> None:
    dop, p, x, second, step = make()
    dop.optimize()
    value = dop.parameter_value(p)
    size = dop.summary().variables
    times: dict[str, list[float]] = {
        "dual": [],
        "first": [],
        "unpolished": [],
        "second": [],
        "resolve": [],
    }
    for _ in range(REPEATS):
        times["dual"].append(_timed(lambda: dop.dual(p))[0])
        _fresh_sensitivities(dop)
        with _at_the_solvers_point():
            times["unpolished"].append(_timed(lambda: dop.sensitivity(x, p))[0])
        _fresh_sensitivities(dop)
        times["first"].append(_timed(lambda: dop.sensitivity(x, p))[0])
        times["second"].append(_timed(lambda: dop.sensitivity(second, p))[0])
        dop.set_value(p, value + step)
        times["resolve"].append(_timed(dop.optimize)[0])
        dop.set_value(p, value)
        dop.optimize()
    edges = dop.dyn_value(x).edges
    samples = (edges[:-1] + edges[1:]) / 2  # interval midpoints, away from the boundaries
    derivative = dop.sensitivity(x, p)(samples)
    meshes = _final_meshes(dop)
    ends = []
    for moved in (value - step, value + step):
        dop.set_value(p, moved)
        dop.optimize()
        ends.append(dop.dyn_value(x)(samples))
    difference = (ends[1] - ends[0]) / (2 * step)
    error = float(np.max(np.abs(derivative - difference)) / np.max(np.abs(difference)))
    dop.set_value(p, value)
    exact = _exact_difference(dop, p, x, samples, step, meshes)
    exact_error = float(np.max(np.abs(derivative - exact)) / np.max(np.abs(exact)))
    ratios = [r / s for r, s in zip(times["resolve"], times["first"])]
    median = {key: statistics.median(values) for key, values in times.items()}
    print(
        f"| {name} | {size} | {median['dual'] * 1e6:.1f} | {median['first']:.4f} "
        f"| {median['unpolished']:.4f} | {median['second']:.5f} | {median['resolve']:.4f} "
        f"| {statistics.median(ratios):.1f} | {error:.1e} | {exact_error:.1e} |",
        flush=True,
    )


def main() -> None:
    print(
        "| problem | NLP variables | dual us | sensitivity, first s | at the solver's point s "
        "| another variable s | one re-solve s | re-solve / sensitivity "
        "| against the central difference | against exact re-solves |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    measure("cart-pole, dtheta/dm2", cart_pole)
    measure("shuttle, dh/dh0", shuttle)
    measure("shuttle at tolerance 1e-8, dh/dh0", shuttle_fine)


if __name__ == "__main__":
    main()
