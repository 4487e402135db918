"""Reference optimum of the linear tangent steering problem, independent of judo.

Betts (2010) (also GPOPS-II's example): x1' = x3, x2' = x4, x3' = a cos(u),
x4' = a sin(u), a = 100, x(0) = 0, x2(tf) = 5, x3(tf) = 45, x4(tf) = 0, min tf
(Betts: 0.55457088). Hand-written LGR(5) collocation (``_collocation.py``), IPOPT tol 1e-12,
on 100 and 200 intervals. ``python benchmarks/references/linear_tangent_steering.py``
"""

import casadi as ca
from _collocation import Phase, report, solve


def optimum(intervals: int) -> float:
    opti = ca.Opti()
    tf = opti.variable()
    opti.subject_to(opti.bounded(0.0, tf, 100))
    opti.set_initial(tf, 1.0)
    p = Phase(opti, 4, 1, intervals, 5, 0.0, tf, guess_tf=1.0)
    p.dynamics(lambda x, u, t: [x[2], x[3], 100 * ca.cos(u[0]), 100 * ca.sin(u[0])])
    opti.subject_to(p.x0 == 0)
    opti.subject_to(p.xf[1:] == ca.vertcat(5, 45, 0))
    p.bound_controls(0, -ca.pi / 2, ca.pi / 2)
    p.guess([lambda t: 12 * t, lambda t: 5 * t, lambda t: 45 * t, 0.0], [0.0])
    return solve(opti, tf)


if __name__ == "__main__":
    report("linear_tangent_steering", optimum, (100, 200))
