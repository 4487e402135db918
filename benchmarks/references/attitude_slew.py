"""Reference for ``attitude_slew``: a rest-to-rest quaternion slew of a rigid body, 7 states.

q = (q0, q1, q2, q3) (scalar first), q' = 1/2 q (x) (0, w);  J w' = tau - w x (J w),
J = diag(1, 1.5, 2), |tau_i| <= 0.4 (active on some arcs), tf = 5.
From q = (1, 0, 0, 0), w = 0 to a rotation of
90 degrees about (1, 1, 1) / sqrt 3 at rest: the vector part (q1, q2, q3)(tf) = sin(pi/4) /
sqrt 3 (1, 1, 1) (q0(tf) follows from |q| = 1, which the dynamics keep; fixing all four
would make a redundant constraint). min 1/2 int |tau|^2 dt.

Hand-written Radau collocation (``_radau_collocation.py``), IPOPT tol 1e-12, on two uniform meshes.

    python benchmarks/references/attitude_slew.py
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
from _radau_collocation import agreement, radau_phase, solve, uniform

INERTIA = (1.0, 1.5, 2.0)
TF, TORQUE = 5.0, 0.4
TARGET = math.sin(math.pi / 4) / math.sqrt(3)


def rhs(x, tau, _t):  # noqa: ANN001, ANN201
    q0, q1, q2, q3, w1, w2, w3 = (x[i] for i in range(7))
    j1, j2, j3 = INERTIA
    return ca.vertcat(
        -0.5 * (w1 * q1 + w2 * q2 + w3 * q3),
        0.5 * (w1 * q0 + w3 * q2 - w2 * q3),
        0.5 * (w2 * q0 - w3 * q1 + w1 * q3),
        0.5 * (w3 * q0 + w2 * q1 - w1 * q2),
        (tau[0] - (j3 - j2) * w2 * w3) / j1,
        (tau[1] - (j1 - j3) * w3 * w1) / j2,
        (tau[2] - (j2 - j1) * w1 * w2) / j3,
    )


def run(intervals: int, degree: int) -> dict:
    opti = ca.Opti()
    phase = radau_phase(opti, rhs, 7, 3, 0.0, TF, uniform(intervals), degree,
                        lambda x, u, t: 0.5 * ca.sumsqr(u))
    opti.subject_to(phase.x[:, 0] == ca.DM([1, 0, 0, 0, 0, 0, 0]))
    opti.subject_to(phase.x[1:, -1] == ca.DM([TARGET] * 3 + [0, 0, 0]))
    opti.subject_to(opti.bounded(-TORQUE, phase.u, TORQUE))
    s = np.array(phase.times).ravel() / TF
    opti.set_initial(phase.x[0, :], 1 - s * (1 - math.cos(math.pi / 4)))
    for i in (1, 2, 3):
        opti.set_initial(phase.x[i, :], s * TARGET)
    opti.minimize(phase.cost)
    result = solve(opti)
    result["peak"] = float(np.max(np.abs(result["solution"].value(phase.u))))
    return result


if __name__ == "__main__":
    coarse, fine = run(100, 4), run(200, 5)
    print(f"Radau 4, 100 intervals: J = {coarse['objective']:.14f} (|tau| max {coarse['peak']})")
    print(f"Radau 5, 200 intervals: J = {fine['objective']:.14f}")
    print("meshes:", agreement(coarse["objective"], fine["objective"]))
