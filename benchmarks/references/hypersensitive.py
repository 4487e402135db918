"""Reference for ``hypersensitive_50``: Rao & Mease (2000), the hyper-sensitive problem.

min 1/2 int_0^50 (x^2 + u^2) dt,  x' = -x^3 + u,  x(0) = 1.5,  x(50) = 1.

Three independent values, none from judo:

1. closed form of the tf -> infinity limit (the two boundary layers' costs, from the
   Hamilton-Jacobi-Bellman equation; derivation in tests/interesso/test_literature.py,
   ``layer_costs``): V(1.5) + W(1) with V, W = (x^2 sqrt(x^4 + 1) + asinh x^2) / 4 -/+ x^4 / 4;
   the finite-horizon correction is O(exp(-tf)) (4.3e-9 at tf = 20), ~1e-22 at tf = 50;
2. scipy's solve_bvp on Pontryagin's conditions;
3. hand-written Radau collocation (``_radau_collocation.py``) on two meshes graded into both layers,
   and on the uniform 20-interval Radau(4) mesh for the iteration count.

    python benchmarks/references/hypersensitive.py
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
from _radau_collocation import agreement, radau_phase, solve, uniform
from scipy.integrate import solve_bvp

TF, X0, XF = 50.0, 1.5, 1.0


def layer_costs(x0: float, xf: float) -> float:
    def common(x: float) -> float:
        return (x * x * math.sqrt(x**4 + 1) + math.asinh(x * x)) / 4

    return (common(x0) - x0**4 / 4) + (common(xf) + xf**4 / 4)


def bvp() -> float:
    def rhs(_t, y):  # noqa: ANN001, ANN202
        x, lam, _ = y
        return np.vstack([-(x**3) - lam, -x + 3 * x**2 * lam, 0.5 * (x**2 + lam**2)])

    def boundary(a, b):  # noqa: ANN001, ANN202
        return np.array([a[0] - X0, b[0] - XF, a[2]])

    times = np.linspace(0, TF, 4001)
    start, end = X0 * np.exp(-times), XF * np.exp(times - TF)
    guess = np.vstack([start + end, start - end, np.zeros_like(times)])
    result = solve_bvp(rhs, boundary, times, guess, tol=1e-10, max_nodes=200_000, bc_tol=1e-12)
    assert result.status == 0, result.message
    return float(result.y[2, -1])


def graded(intervals: int) -> np.ndarray:
    """Geometric grading into both layers (widths from 1e-4 of the phase), symmetric."""
    half = np.geomspace(2e-4, 0.5, intervals // 2)
    left = np.concatenate([[0.0], half])
    left = left / left[-1] * 0.5
    return np.unique(np.concatenate([left, 1.0 - left[::-1]]))


def run(edges: np.ndarray, degree: int) -> dict:
    opti = ca.Opti()
    phase = radau_phase(opti, lambda x, u, t: -(x**3) + u, 1, 1, 0.0, TF, edges, degree,
                        lambda x, u, t: 0.5 * (x**2 + u**2))
    opti.subject_to(phase.x[:, 0] == X0)
    opti.subject_to(phase.x[:, -1] == XF)
    # The straight-line guess a new user would write.
    opti.set_initial(phase.x, ca.DM(np.linspace(X0, XF, phase.x.shape[1])).T)
    opti.minimize(phase.cost)
    return solve(opti)


if __name__ == "__main__":
    closed = layer_costs(X0, XF)
    print(f"closed form (tf -> infinity): {closed:.15f}")
    print(f"solve_bvp:                    {bvp():.15f}")
    coarse, fine = run(graded(100), 4), run(graded(200), 5)
    print(f"Radau 4, 100 graded intervals: {coarse['objective']:.15f}")
    print(f"Radau 5, 200 graded intervals: {fine['objective']:.15f}")
    print("meshes:", agreement(coarse["objective"], fine["objective"]))
    print("fine mesh vs closed form:", agreement(fine["objective"], closed))
    twenty = run(uniform(20), 4)
    print(f"uniform 20 intervals, Radau 4: J = {twenty['objective']:.10f}, "
          f"IPOPT iterations = {twenty['iterations']}")
