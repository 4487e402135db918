"""Reference optimum of Zermelo's problem in a linearly varying current, independent of judo.

Bryson & Ho (1975), section 2.7 (figure 2.7.3), with V = h = 1: x' = cos(theta) - y,
y' = sin(theta), from (3.66, -1.86) to the origin in least time (Bryson & Ho: tf = 5.46).
Hand-written LGR(5) collocation (``_collocation.py``) with a free final time, IPOPT tol
1e-12, on 100 and 200 intervals. ``python benchmarks/references/zermelo.py``
"""

import casadi as ca
from _collocation import Phase, report, solve


def optimum(intervals: int) -> float:
    opti = ca.Opti()
    tf = opti.variable()
    opti.subject_to(opti.bounded(0.1, tf, 50))
    opti.set_initial(tf, 5.0)
    p = Phase(opti, 2, 1, intervals, 5, 0.0, tf, guess_tf=5.0)
    p.dynamics(lambda x, u, t: [ca.cos(u[0]) - x[1], ca.sin(u[0])])
    opti.subject_to(p.x0 == ca.vertcat(3.66, -1.86))
    opti.subject_to(p.xf == ca.vertcat(0, 0))
    p.guess([lambda t: 3.66 * (1 - t / 5), lambda t: -1.86 * (1 - t / 5)], [2.0])
    return solve(opti, tf)


if __name__ == "__main__":
    report("zermelo", optimum, (100, 200))
