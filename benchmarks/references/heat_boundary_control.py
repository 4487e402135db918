"""Reference for ``heat_boundary_control``: the 1-D heat equation, 30 states, boundary control.

u_t = u_zz on z in [0, 1], u_z(0, t) = 0 (insulated), u(1, t) = w(t), u(z, 0) = 0, where the
boundary value is driven by an actuator of bounded rate, w' = v, w(0) = 0 (v is the control:
a free boundary value would jump at t = 0 and make the optimum a layer of width 1 / 3600);
finite differences on z_i = i h, h = 1 / 30, i = 0..29 (a ghost node mirrors z_0):

    x_0' = 2 (x_1 - x_0) / h^2,  x_i' = (x_{i-1} - 2 x_i + x_{i+1}) / h^2,  x_29' uses w,

whose stiffest eigenvalue is about -4 / h^2 = -3600 (printed below) and slowest -pi^2 / 4.
Objective, over t in [0, 1]: min int ( h sum_i (x_i - 1)^2 + 0.01 v^2 ) dt, a convex LQ problem
(31 states: the 30 temperatures and w).

Hand-written Radau collocation (``_radau_collocation.py``, imports nothing from judo),
IPOPT tol 1e-12,
on two fine uniform meshes, and on the uniform
20-interval Radau(4) mesh for the iteration count other solvers are compared with.

    python benchmarks/references/heat_boundary_control.py
"""

from __future__ import annotations

import casadi as ca
import numpy as np
from _radau_collocation import agreement, radau_phase, solve, uniform

N = 30
H = 1.0 / N
WEIGHT = 0.01


def rhs(x, v, _t):  # noqa: ANN001, ANN201
    rows = [2 * (x[1] - x[0]) / H**2]
    rows += [(x[i - 1] - 2 * x[i] + x[i + 1]) / H**2 for i in range(1, N - 1)]
    rows += [(x[N - 2] - 2 * x[N - 1] + x[N]) / H**2, v[0]]
    return ca.vertcat(*rows)


def running(x, v, _t):  # noqa: ANN001, ANN201
    return H * ca.sumsqr(x[:N] - 1) + WEIGHT * v[0] ** 2


def run(edges: np.ndarray, degree: int) -> dict:
    opti = ca.Opti()
    phase = radau_phase(opti, rhs, N + 1, 1, 0.0, 1.0, edges, degree, running)
    opti.subject_to(phase.x[:, 0] == 0)
    opti.minimize(phase.cost)
    return solve(opti)


if __name__ == "__main__":
    a = np.zeros((N, N))
    a[0, :2] = [-2, 2]
    for i in range(1, N):
        a[i, i - 1 : i + 2] = [1, -2, 1][: N - i + 1]
    eig = np.linalg.eigvals(a / H**2).real
    print(f"eigenvalues from {eig.min():.1f} to {eig.max():.4f}")
    coarse = run(uniform(100), 4)
    fine = run(uniform(200), 5)
    print(f"J (100 intervals, Radau 4) = {coarse['objective']:.14f}")
    print(f"J (200 intervals, Radau 5) = {fine['objective']:.14f}")
    print(agreement(coarse["objective"], fine["objective"]))
    twenty = run(uniform(20), 4)
    print(f"uniform 20 intervals, Radau 4: J = {twenty['objective']:.10f}, "
          f"IPOPT iterations = {twenty['iterations']}")
