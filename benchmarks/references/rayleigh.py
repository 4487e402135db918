"""Reference optimum of the Rayleigh problem (unconstrained control), independent of judo.

Maurer & Augustin (2001): x1' = x2, x2' = -x1 + x2 (1.4 - 0.14 x2^2) + 4 u, x(0) = (-5, -5),
t in [0, 4.5], min int (u^2 + x1^2). Hand-written LGR(5) collocation (``_collocation.py``),
IPOPT tol 1e-12, on 200 and 400 intervals. ``python benchmarks/references/rayleigh.py``
"""

import casadi as ca
from _collocation import Phase, report, solve


def optimum(intervals: int) -> float:
    opti = ca.Opti()
    p = Phase(opti, 2, 1, intervals, 5, 0.0, 4.5)
    p.dynamics(lambda x, u, t: [x[1], -x[0] + x[1] * (1.4 - 0.14 * x[1] ** 2) + 4 * u[0]])
    opti.subject_to(p.x0 == ca.vertcat(-5, -5))
    p.guess([lambda t: -5 + 5 * t / 4.5, lambda t: -5 + 5 * t / 4.5], [0.0])
    return solve(opti, p.integral(lambda x, u, t: u[0] ** 2 + x[0] ** 2))


if __name__ == "__main__":
    report("rayleigh", optimum, (200, 400))
