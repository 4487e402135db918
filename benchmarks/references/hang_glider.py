"""Reference optimum of the COPS hang glider, independent of judo.

Dolan, More & Munson, COPS 3.0 (2004), problem 11 (after Bulirsch et al. 1993): a glider in a
thermal updraft ua(x) = 2.5 (1 - X) exp(-X), X = (x / 100 - 2.5)^2, flies from x = 0, y = 1000
to y = 900 with (vx, vy) = (13.2275675, -1.28750052) at both ends, the lift coefficient
0 <= cL <= 1.4 its control, tf free; max x(tf) (Betts 2010: 1248.031026).
Hand-written LGR(5) collocation (``_collocation.py``) with a free final time, IPOPT tol
1e-12, on 200 and 400 intervals. ``python benchmarks/references/hang_glider.py``
"""

import casadi as ca
from _collocation import Phase, report, solve

U_M, R, C0, K, M, S, RHO, G = 2.5, 100.0, 0.034, 0.069662, 100.0, 14.0, 1.13, 9.80665
V0 = (13.2275675, -1.28750052)


def f(x, u, t):
    X = (x[0] / R - 2.5) ** 2
    vy = x[3] - U_M * (1 - X) * ca.exp(-X)
    vr = ca.sqrt(x[2] ** 2 + vy**2)
    lift = 0.5 * u[0] * RHO * S * vr**2
    drag = 0.5 * (C0 + K * u[0] ** 2) * RHO * S * vr**2
    sin_eta, cos_eta = vy / vr, x[2] / vr
    return [x[2], x[3], (-lift * sin_eta - drag * cos_eta) / M,
            (lift * cos_eta - drag * sin_eta - M * G) / M]


def optimum(intervals: int) -> float:
    opti = ca.Opti()
    tf = opti.variable()
    opti.subject_to(opti.bounded(1.0, tf, 200))
    opti.set_initial(tf, 100.0)
    p = Phase(opti, 4, 1, intervals, 5, 0.0, tf, guess_tf=100.0)
    p.dynamics(f)
    opti.subject_to(p.x0 == ca.vertcat(0, 1000, *V0))
    opti.subject_to(p.xf[1:] == ca.vertcat(900, *V0))
    p.bound_states(0, lower=0)
    p.bound_states(2, lower=0)
    p.bound_controls(0, 0, 1.4)
    p.guess([lambda t: 12.5 * t, lambda t: 1000 - t, V0[0], V0[1]], [1.0])
    return solve(opti, p.xf[0], "max")


if __name__ == "__main__":
    report("hang_glider", optimum, (200, 400))
