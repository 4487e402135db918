"""Crossing a river in least time, its current known only as a table of measurements.

A boat of speed V = 1 (in still water) crosses a river of unit width to a landing 0.3
downstream of its start, steering by its heading theta; the current c(y) was measured at eleven
points across the river (zero at the banks, 0.7 near the middle, faster towards the far
bank). This is Zermelo's problem (Bryson & Ho 1975, section 2.7) with the current from data:

    x' = V cos(theta) + c(y),  y' = V sin(theta),
    (x, y)(0) = (0, 0),  (x, y)(tf) = (0.3, 1),  min tf,

where c is `judo.interpolant("current", y_grid, measured, method="bspline")`, the cubic
spline through the measurements (not-a-knot ends), twice continuously differentiable as
IPOPT wants it; `method="linear"` would join them by straight lines, whose kinks at the
grid points slow the solver's convergence.

The optimum, tf = 1.017592361578, comes from an independent
hand-written Radau collocation in CasADi with the spline written out piece by piece from
SciPy's not-a-knot `CubicSpline` (`benchmarks/references/river_crossing.py`, 100 and 200
intervals agreeing to 4.6e-13): neither judo nor CasADi's interpolant is used there.

    python examples/river_crossing.py [output folder]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from judo import (
    DynModel,
    cos,
    derivative,
    dyn_value,
    final,
    initial,
    interesso,
    interpolant,
    phase_final,
    sin,
)
from judo.interface import OptimizerLike

SPEED = 1.0
LANDING = 0.3  # downstream of the start, on the far bank
ACROSS = np.linspace(0.0, 1.0, 11)  # where the current was measured
MEASURED = np.array([0.0, 0.21, 0.40, 0.55, 0.65, 0.70, 0.71, 0.66, 0.54, 0.33, 0.0])
REFERENCE_TF = 1.017592361578  # benchmarks/references/river_crossing.py


def build(
    optimizer: OptimizerLike = interesso.Optimizer,
    method: str = "bspline",
) -> tuple[DynModel, dict[str, Any]]:
    """The crossing; returns the model and its phase, variables and current table."""
    current = interpolant("current", ACROSS, MEASURED, method=method)
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 10)
    dop.warmstart(final(t), 1.5)
    x = dop.variable("x", defined_on=t)
    y = dop.variable("y", defined_on=t, lower=0, upper=1)
    theta = dop.variable("theta", defined_on=t, lower=-math.pi, upper=math.pi)
    dop.constraint(derivative(x) == SPEED * cos(theta) + current(y))
    dop.constraint(derivative(y) == SPEED * sin(theta))
    for variable, start, end in ((x, 0, LANDING), (y, 0, 1)):
        dop.constraint(initial(variable) == start)
        dop.constraint(final(variable) == end)
    dop.objective("min", final(t))
    dop.warmstart(y, lambda time: time / 1.5)
    dop.warmstart(theta, 2.0)  # heading upstream of straight across
    return dop, {"t": t, "x": x, "y": y, "theta": theta, "current": current}


def main(output: Path) -> None:
    dop, v = build()
    dop.optimize()
    print(dop.summary())
    tf = phase_final(v["t"])
    print(f"tf = {tf:.11f} (reference {REFERENCE_TF:.11f})")
    print(f"re-simulated: {dop.verify().max_relative_deviation:.1e} largest relative deviation")

    import matplotlib.pyplot as plt

    times = np.linspace(0.0, tf, 201)
    figure, (path, table) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
    path.plot(dyn_value(dop, v["x"])(times), dyn_value(dop, v["y"])(times))
    path.set_xlabel("x (downstream)")
    path.set_ylabel("y (across)")
    path.set_title(f"least-time crossing, tf = {tf:.4f}")
    fine = np.linspace(0.0, 1.0, 201)
    table.plot(fine, v["current"](fine), label="spline (method='bspline')")
    table.plot(ACROSS, MEASURED, "o", label="measured")
    table.set_xlabel("y (across)")
    table.set_ylabel("current c(y)")
    table.legend()
    figure.savefig(output / "river_crossing.png", dpi=120)
    print(f"wrote {output / 'river_crossing.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("."))
