"""Reference optimum of Bryson & Ho's maximum-radius orbit transfer, independent of judo.

Bryson & Ho (1975), section 2.5, in normalised units (mu = 1): r' = w,
w' = v^2 / r - 1 / r^2 + T sin(phi) / m, v' = -w v / r + T cos(phi) / m, m = 1 - 0.0749 t,
T = 0.1405, t in [0, 3.32], r(0) = 1, w(0) = 0, v(0) = 1, w(tf) = 0, v(tf) = sqrt(1 / r(tf)),
max r(tf) (Bryson & Ho: 1.525). Hand-written LGR(5) collocation (``_collocation.py``),
IPOPT tol 1e-12, on 100 and 200 intervals. ``python benchmarks/references/orbit_transfer.py``
"""

import casadi as ca
from _collocation import Phase, report, solve

TF = 3.32


def optimum(intervals: int) -> float:
    opti = ca.Opti()
    p = Phase(opti, 3, 1, intervals, 5, 0.0, TF)

    def f(x, u, t):
        r, w, v = x[0], x[1], x[2]
        m = 1 - 0.0749 * t
        return [w, v**2 / r - 1 / r**2 + 0.1405 * ca.sin(u[0]) / m,
                -w * v / r + 0.1405 * ca.cos(u[0]) / m]

    p.dynamics(f)
    opti.subject_to(p.x0 == ca.vertcat(1, 0, 1))
    opti.subject_to(p.xf[1] == 0)
    opti.subject_to(p.xf[2] == ca.sqrt(1 / p.xf[0]))
    p.bound_states(0, lower=0.5)
    p.guess([lambda t: 1 + 0.5 * t / TF, 0.0, lambda t: 1 - 0.2 * t / TF],
            [lambda t: 0.5 + 4 * t / TF])
    return solve(opti, p.xf[0], "max")


if __name__ == "__main__":
    report("orbit_transfer", optimum, (100, 200))
