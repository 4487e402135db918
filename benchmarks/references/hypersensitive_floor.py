"""Reference for ``hypersensitive_floor``: the hyper-sensitive problem above a state floor.

Rao & Mease's problem (see hypersensitive.py), tf = 50, x(0) = 1.5, x(50) = 1, with the path
constraint x >= 0.3: the state can no longer rest at the origin between the layers; it rides
the floor (u = x^3 = 0.027) on a boundary arc of about 46 time units, entering and leaving
at junctions where the control's derivative jumps.

Hand-written Radau collocation (``_radau_collocation.py``) with the floor as a bound at every node,
IPOPT tol 1e-12, on two uniform meshes.

    python benchmarks/references/hypersensitive_floor.py
"""

from __future__ import annotations

import casadi as ca
import numpy as np
from _radau_collocation import agreement, radau_phase, solve, uniform

TF, X0, XF, FLOOR = 50.0, 1.5, 1.0, 0.3


def run(intervals: int, degree: int) -> dict:
    opti = ca.Opti()
    phase = radau_phase(opti, lambda x, u, t: -(x**3) + u, 1, 1, 0.0, TF, uniform(intervals),
                        degree, lambda x, u, t: 0.5 * (x**2 + u**2))
    opti.subject_to(phase.x[:, 0] == X0)
    opti.subject_to(phase.x[:, -1] == XF)
    opti.subject_to(phase.x >= FLOOR)
    opti.set_initial(phase.x, ca.DM(np.linspace(X0, XF, phase.x.shape[1])).T)
    opti.minimize(phase.cost)
    return solve(opti)


if __name__ == "__main__":
    coarse, fine = run(400, 4), run(800, 5)
    print(f"Radau 4, 400 intervals: J = {coarse['objective']:.14f}")
    print(f"Radau 5, 800 intervals: J = {fine['objective']:.14f}")
    print("meshes:", agreement(coarse["objective"], fine["objective"]))
