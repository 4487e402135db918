"""Reference for ``catalyst_mixing``: COPS 3.0 problem 14 (Dolan, More, Munson 2004).

max the yield of the tubular reactor with two catalysts A <-> B -> C mixed by u in [0, 1]:

    x1' = u (10 x2 - x1),  x2' = u (x1 - 10 x2) - (1 - u) x2,  x(0) = (1, 0),
    min -1 + x1(1) + x2(1)      (COPS table 14.2: -4.8055e-02 for nh = 100 ... 800).

The optimal control is bang-singular-bang (u = 1, a singular arc, u = 0). Here the three arcs
are three phases with the two switch times as variables, each collocated by hand (Radau,
``_collocation.py``): u is fixed on the outer arcs, and smooth on the singular one, so the
collocation converges fast; solved on two meshes. A one-phase Radau solve on a fine mesh
is printed as a check of the structure.

    python benchmarks/references/catalyst_mixing.py
"""

from __future__ import annotations

import casadi as ca
from _radau_collocation import agreement, radau_phase, solve, uniform


def rhs(fixed):  # noqa: ANN001, ANN201
    def f(x, u, _t):  # noqa: ANN001, ANN202
        w = fixed if fixed is not None else u[0]
        return ca.vertcat(w * (10 * x[1] - x[0]), w * (x[0] - 10 * x[1]) - (1 - w) * x[1])

    return f


def three_arcs(intervals: int, degree: int) -> dict:
    opti = ca.Opti()
    t1, t2 = opti.variable(), opti.variable()
    opti.subject_to(opti.bounded(0.01, t1, t2 - 0.01))
    opti.subject_to(t2 <= 0.99)
    opti.set_initial(t1, 0.1)
    opti.set_initial(t2, 0.9)
    arcs = []
    for (start, end), fixed in (((0.0, t1), 1.0), ((t1, t2), None), ((t2, 1.0), 0.0)):
        m = 1 if fixed is None else 0
        arcs.append(radau_phase(opti, rhs(fixed), 2, m, start, end, uniform(intervals),
                                degree))
    opti.subject_to(arcs[0].x[:, 0] == ca.DM([1, 0]))
    for before, after in zip(arcs, arcs[1:]):
        opti.subject_to(before.x[:, -1] == after.x[:, 0])
    opti.subject_to(opti.bounded(0, arcs[1].u, 1))
    opti.set_initial(arcs[1].u, 0.2)
    opti.set_initial(arcs[0].x[0, :], 1.0)
    opti.set_initial(arcs[1].x[0, :], 1.0)
    opti.set_initial(arcs[2].x[0, :], 1.0)
    opti.minimize(-1 + arcs[2].x[0, -1] + arcs[2].x[1, -1])
    result = solve(opti)
    result["switches"] = (result["solution"].value(t1), result["solution"].value(t2))
    return result


def one_phase(intervals: int) -> float:
    opti = ca.Opti()
    phase = radau_phase(opti, rhs(None), 2, 1, 0.0, 1.0, uniform(intervals), 3)
    opti.subject_to(phase.x[:, 0] == ca.DM([1, 0]))
    opti.subject_to(opti.bounded(0, phase.u, 1))
    opti.set_initial(phase.x[0, :], 1.0)
    opti.minimize(-1 + phase.x[0, -1] + phase.x[1, -1])
    return solve(opti, tol=1e-10)["objective"]


if __name__ == "__main__":
    coarse, fine = three_arcs(20, 4), three_arcs(40, 5)
    print(f"three arcs, 20 x Radau 4: {coarse['objective']:.15f}, switches {coarse['switches']}")
    print(f"three arcs, 40 x Radau 5: {fine['objective']:.15f}, switches {fine['switches']}")
    print("meshes:", agreement(coarse["objective"], fine["objective"]))
    print(f"one phase, 1000 x Radau 3: {one_phase(1000):.12f}")
