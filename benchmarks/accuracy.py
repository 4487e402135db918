"""The seed examples refined to 1e-6 and 1e-8: assessed error beside re-simulated deviation.

For each point family and tolerance, the table prints the status, the objective's error against
the reference (cart-pole 58.80767; shuttle crossrange 34.1412 deg, Betts 2010), the mesh, the
assessed error (the integrated residual measure of :mod:`judo.interesso.assessment.accuracy`), and
the
re-simulation by ``verify`` (scipy's DOP853 under the solved controls, interval by interval):
the largest relative deviation one interval makes from its own solved start (local), the
drift of the whole phase simulated piecewise and its value at the end, the integrator's own
error estimate (the larger of the two checks'), and verify's time.

    python benchmarks/accuracy.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import scipy.integrate  # noqa: F401  (imported here, so that verify's first time does not hold it)

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))

import cart_pole  # noqa: E402
import space_shuttle  # noqa: E402

from judo import final  # noqa: E402
from judo.interesso import Gauss, Lobatto, Optimizer, Radau  # noqa: E402

PROBLEMS = {
    "cart-pole": (cart_pole, 58.80767, lambda dop, v: dop.objective_value()),
    "shuttle (deg)": (
        space_shuttle,
        34.1412,
        lambda dop, v: float(np.rad2deg(dop.value(final(v["theta"])))),
    ),
}


def main() -> None:
    header = (f"{'problem':<15}{'points':<12}{'tol':>7}  {'status':<16}{'rel. error':>11}"
              f"{'intervals':>10}{'time s':>8}{'assessed':>10}{'local':>10}{'drift':>10}"
              f"{'drift end':>10}{'integr.':>9}{'verify s':>9}")  # fmt: skip
    print(header)
    print("-" * len(header))
    for problem, (module, reference, read) in PROBLEMS.items():
        for points in (Radau(4), Lobatto(4), Gauss(4)):
            for tolerance in (1e-6, 1e-8):
                started = time.perf_counter()
                dop, v = module.build(Optimizer(points=points, tolerance=tolerance))
                dop.optimize()
                elapsed = time.perf_counter() - started
                summary = dop.summary()
                started = time.perf_counter()
                check = dop.verify()
                verified = time.perf_counter() - started
                final_relative = max(row.relative_final for row in check.rows)
                error = abs(read(dop, v) - reference) / reference
                intervals = summary.mesh["t"].split()[0]
                print(f"{problem:<15}{points!r:<12}{tolerance:7.0e}  {summary.status.name:<16}"
                      f"{error:11.1e}{intervals:>10}{elapsed:8.2f}"
                      f"{summary.accuracy.max_error:10.1e}{check.max_local_deviation:10.1e}"
                      f"{check.max_relative_deviation:10.1e}{final_relative:10.1e}"
                      f"{check.max_integrator_error:9.0e}{verified:9.2f}", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
