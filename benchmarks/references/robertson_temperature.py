"""Reference for ``robertson_temperature``: Robertson's kinetics with a temperature control.

Robertson's (1966) stiff reactions A -> B (k1), B + B -> C + B (k2), B + C -> A + C (k3) with
k1 = 0.04, k2 = 3e7, k3 = 1e4 at the nominal temperature; the slow first step is made
Arrhenius in a dimensionless temperature theta in [0.8, 1.5]:

    k1(theta) = 0.04 exp(10 (1 - 1 / theta)),
    a' = -k1 a + k3 b c,  b' = k1 a - k3 b c - k2 b^2,  c' = k2 b^2,  (a, b, c)(0) = (1, 0, 0),

the rates spanning 9 orders of magnitude (the Jacobian's fast eigenvalue is about -1e4 once
b is at its quasi-steady 3.6e-5, faster near t = 0). B is carried scaled, s = 1e4 b, as a
modeller would. Objective on [0, 10]: min -c(10) + 5 int (theta - 1)^2 dt (heating
pays, but costs).

Hand-written Radau collocation (``_radau_collocation.py``), IPOPT tol 1e-12, on two meshes graded
towards t = 0 (b's initial layer is ~1e-4 wide), and on the uniform 20-interval Radau(4)
mesh for the iteration count.

    python benchmarks/references/robertson_temperature.py
"""

from __future__ import annotations

import casadi as ca
import numpy as np
from _radau_collocation import agreement, radau_phase, solve, uniform

TF, WEIGHT, SCALE = 10.0, 5.0, 1e4


def rhs(x, u, _t):  # noqa: ANN001, ANN201
    a, s, c = x[0], x[1], x[2]
    b = s / SCALE
    k1 = 0.04 * ca.exp(10 * (1 - 1 / u[0]))
    return ca.vertcat(-k1 * a + 1e4 * b * c, SCALE * (k1 * a - 1e4 * b * c - 3e7 * b**2),
                      3e7 * b**2)


def graded(intervals: int) -> np.ndarray:
    first = np.geomspace(1e-6, 0.02, intervals // 2)
    rest = np.linspace(0.02, 1.0, intervals - intervals // 2 + 1)[1:]
    return np.concatenate([[0.0], first, rest])


def run(edges: np.ndarray, degree: int) -> dict:
    opti = ca.Opti()
    phase = radau_phase(opti, rhs, 3, 1, 0.0, TF, edges, degree,
                        lambda x, u, t: WEIGHT * (u[0] - 1) ** 2)
    opti.subject_to(phase.x[:, 0] == ca.DM([1, 0, 0]))
    opti.subject_to(opti.bounded(0.8, phase.u, 1.5))
    opti.set_initial(phase.u, 1.0)
    # A guess a chemist would write: A decays at the nominal k1, B at its quasi-steady level.
    times = np.array(phase.times).ravel()
    decay = np.exp(-0.04 * times)
    opti.set_initial(phase.x, ca.DM(np.vstack([decay, 0.36 + 0 * times, 1 - decay])))
    opti.minimize(-phase.x[2, -1] + phase.cost)
    result = solve(opti)
    result["theta"] = result["solution"].value(phase.u)
    return result


if __name__ == "__main__":
    coarse, fine = run(graded(100), 4), run(graded(200), 5)
    print(f"Radau 4, 100 graded intervals: {coarse['objective']:.15f}")
    print(f"Radau 5, 200 graded intervals: {fine['objective']:.15f}")
    print("meshes:", agreement(coarse["objective"], fine["objective"]))
    print(f"theta from {fine['theta'].min():.4f} to {fine['theta'].max():.4f}")
    twenty = run(uniform(20), 4)
    print(f"uniform 20 intervals, Radau 4: J = {twenty['objective']:.10f}, "
          f"IPOPT iterations = {twenty['iterations']}")
