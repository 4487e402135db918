"""Reference for ``alp_rider``: Betts' Alp rider (Betts 2010, example 4.3; PSOPT's example).

min int_0^20 100 |y|^2 + 0.01 |u|^2 dt,  y' = A y + B u with
    y1' = -10 y1 + u1 + u2,  y2' = -2 y2 + u1 + 2 u2,
    y3' = -3 y3 + 5 y4 + u1 - u2,  y4' = 5 y3 - 3 y4 + u1 + 3 u2,
|y|^2 >= 3 p(t, 3, 12) + 3 p(t, 6, 10) + 3 p(t, 10, 6) + 8 p(t, 15, 4) + 0.01,
p(t, a, b) = exp(-b (t - a)^2),  y(0) = (2, 1, 2, 1),  y(20) = (2, 3, 1, -2).
Betts reports J* = 2030.85609 (Betts 2010, pp. 163-165).

Hand-written Radau collocation (``_radau_collocation.py``) with the path constraint at every node,
IPOPT tol 1e-12, on two uniform meshes. Observed: 2037.888137569818 (200 intervals, 301
iterations) and 2032.149474800134 (400 intervals, 884 iterations), converging from above
towards Betts' 2030.85609 at order ~2.4 (the junctions of the state constraint): a check of
the statement, not a replacement of the published digits.

    python benchmarks/references/alp_rider.py
"""

from __future__ import annotations

import sys

import casadi as ca
import numpy as np
from _radau_collocation import agreement, radau_phase, solve, uniform

Y0, YF = [2.0, 1.0, 2.0, 1.0], [2.0, 3.0, 1.0, -2.0]


def rhs(y, u, _t):  # noqa: ANN001, ANN201
    return ca.vertcat(-10 * y[0] + u[0] + u[1], -2 * y[1] + u[0] + 2 * u[1],
                      -3 * y[2] + 5 * y[3] + u[0] - u[1], 5 * y[2] - 3 * y[3] + u[0] + 3 * u[1])


def floor(t):  # noqa: ANN001, ANN201
    def p(a: float, b: float):  # noqa: ANN202
        return np.exp(-b * (t - a) ** 2)

    return 3 * p(3, 12) + 3 * p(6, 10) + 3 * p(10, 6) + 8 * p(15, 4) + 0.01


def run(intervals: int, degree: int) -> dict:
    opti = ca.Opti()
    phase = radau_phase(opti, rhs, 4, 2, 0.0, 20.0, uniform(intervals), degree,
                        lambda y, u, t: 100 * ca.sumsqr(y) + 0.01 * ca.sumsqr(u))
    times = np.array(phase.times).ravel()
    opti.subject_to(ca.sum1(phase.x**2) >= ca.DM(floor(times)).T)
    opti.subject_to(phase.x[:, 0] == ca.DM(Y0))
    opti.subject_to(phase.x[:, -1] == ca.DM(YF))
    line = np.outer(Y0, 1 - times / 20) + np.outer(YF, times / 20)
    opti.set_initial(phase.x, line)
    opti.minimize(phase.cost)
    return solve(opti)


if __name__ == "__main__":
    sizes = [int(s) for s in sys.argv[1:]] or [400, 800]
    results = [run(n, 4) for n in sizes]
    for n, r in zip(sizes, results):
        print(f"Radau 4, {n} intervals: J = {r['objective']:.12f} ({r['iterations']} iterations)")
    print("meshes:", agreement(results[0]["objective"], results[1]["objective"]))
