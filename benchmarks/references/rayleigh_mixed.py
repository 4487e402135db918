"""Reference for ``rayleigh_mixed``: the Rayleigh problem with a mixed control-state constraint.

Maurer & Augustin (2001), 'Sensitivity analysis and real-time control of parametric optimal
control problems using boundary value methods' (also PSOPT's and ICLOCS' examples):

    x1' = x2,  x2' = -x1 + x2 (1.4 - 0.14 x2^2) + 4 u,  x(0) = (-5, -5),  tf = 4.5,
    u + x1 / 6 <= 0,   min int_0^4.5 (u^2 + x1^2) dt      (published J* = 44.8044433).

Hand-written Radau collocation (``_radau_collocation.py``), IPOPT tol 1e-12, on two uniform meshes.

    python benchmarks/references/rayleigh_mixed.py
"""

from __future__ import annotations

import casadi as ca
from _radau_collocation import agreement, radau_phase, solve, uniform


def run(intervals: int, degree: int) -> dict:
    opti = ca.Opti()
    phase = radau_phase(
        opti, lambda x, u, t: ca.vertcat(x[1], -x[0] + x[1] * (1.4 - 0.14 * x[1] ** 2) + 4 * u[0]),
        2, 1, 0.0, 4.5, uniform(intervals), degree, lambda x, u, t: u[0] ** 2 + x[0] ** 2)
    opti.subject_to(phase.u + phase.x[0, 1:] / 6 <= 0)
    opti.subject_to(phase.x[:, 0] == ca.DM([-5, -5]))
    opti.minimize(phase.cost)
    return solve(opti)


if __name__ == "__main__":
    coarse, fine = run(500, 4), run(1000, 4)
    print(f"Radau 4, 500 intervals:  J = {coarse['objective']:.12f}")
    print(f"Radau 4, 1000 intervals: J = {fine['objective']:.12f}")
    print("meshes:", agreement(coarse["objective"], fine["objective"]))
