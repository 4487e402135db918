"""Reference optimum of Schwartz's two-phase problem, independent of judo.

Schwartz (1996), as GPOPS-II's example (Patterson & Rao 2014): in both phases
x1' = x2, x2' = u - 0.1 (1 + 2 x1^2) x2; phase 1 on [0, 1] with |u| <= 1, x2 >= -0.8 and the
ellipse 1 - 9 (x1 - 1)^2 - ((x2 - 0.4) / 0.3)^2 <= 0 kept out; phase 2 on [1, 2.9] with |u| <= 50;
x(0) = (1, 1), the states continuous at t = 1; min 5 (x1(2.9)^2 + x2(2.9)^2).
Hand-written LGR(5) collocation of each phase (``_collocation.py``), IPOPT tol 1e-12, on
100 and 200 intervals per phase: J* = 0, the origin is reachable (PSOPT prints 4.6e-15).
``python benchmarks/references/schwartz.py``
"""

import casadi as ca
from _collocation import Phase, report, solve


def f(x, u, t):
    return [x[1], u[0] - 0.1 * (1 + 2 * x[0] ** 2) * x[1]]


def optimum(intervals: int) -> float:
    opti = ca.Opti()
    one = Phase(opti, 2, 1, intervals, 5, 0.0, 1.0)
    two = Phase(opti, 2, 1, intervals, 5, 1.0, 2.9)
    for phase in (one, two):
        phase.dynamics(f)
        phase.guess([1.0, 1.0], [0.0])
    one.bound_controls(0, -1, 1)
    two.bound_controls(0, -50, 50)
    one.bound_states(1, lower=-0.8)
    one.path(lambda x, u, t: 1 - 9 * (x[0] - 1) ** 2 - ((x[1] - 0.4) / 0.3) ** 2, upper=0)
    opti.subject_to(one.x0 == ca.vertcat(1, 1))
    opti.subject_to(one.xf == two.x0)
    return solve(opti, 5 * (two.xf[0] ** 2 + two.xf[1] ** 2))


if __name__ == "__main__":
    report("schwartz", optimum, (100, 200))
