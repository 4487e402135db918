"""Reference optimum of the van der Pol control problem, independent of judo.

Vlassenbroeck & Van Dooren (1988): x1' = x2, x2' = -x1 + (1 - x1^2) x2 + u, x(0) = (1, 0),
t in [0, 5], x2(5) - x1(5) + 1 = 0, min 1/2 int (x1^2 + x2^2 + u^2). Hand-written LGR(5)
collocation (``_collocation.py``), IPOPT tol 1e-12, on 200 and 400 intervals.
``python benchmarks/references/van_der_pol.py``
"""

import casadi as ca
from _collocation import Phase, report, solve


def optimum(intervals: int) -> float:
    opti = ca.Opti()
    p = Phase(opti, 2, 1, intervals, 5, 0.0, 5.0)
    p.dynamics(lambda x, u, t: [x[1], -x[0] + (1 - x[0] ** 2) * x[1] + u[0]])
    opti.subject_to(p.x0 == ca.vertcat(1, 0))
    opti.subject_to(p.xf[1] - p.xf[0] + 1 == 0)
    p.guess([1.0, 0.0], [0.0])
    return solve(opti, p.integral(lambda x, u, t: 0.5 * (x[0] ** 2 + x[1] ** 2 + u[0] ** 2)))


if __name__ == "__main__":
    report("van_der_pol", optimum, (200, 400))
