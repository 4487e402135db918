"""Hand-written Legendre-Gauss-Radau collocation on CasADi Opti, for the library's references.

It imports nothing from judo: the nodes, weights and differentiation matrix are computed here
with numpy, and each reference script (``benchmarks/references/<name>.py``) states its problem
with this small helper, solves it on two fine meshes with IPOPT at tol 1e-12 and prints both
optima and the number of digits they agree to.

Each phase has ``N`` equal intervals of ``d`` LGR points (normalised time tau in [0, 1],
t = t0 + (tf - t0) tau); the states are continuous on the ``N d + 1`` nodes, the controls live
on the ``N d`` collocation nodes, and the integrals use the LGR quadrature.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import casadi as ca
import numpy as np
from numpy.polynomial import legendre


def lgr(d: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """LGR nodes (d,), weights (d,) and the d x (d + 1) differentiation matrix on [-1, 1].

    The nodes are -1 and the roots of P_{d-1} + P_d; the matrix differentiates the Lagrange
    polynomial through the nodes and +1, evaluated at the d nodes.
    """
    coeffs = np.zeros(d + 1)
    coeffs[d - 1:] = 1.0
    x = np.sort(np.real(legendre.legroots(coeffs)))
    x[0] = -1.0
    p_dm1 = legendre.legval(x, np.eye(d)[d - 1])
    w = (1.0 - x) / (d * p_dm1) ** 2
    w[0] = 2.0 / d**2
    pts = np.append(x, 1.0)
    diff = pts[:, None] - pts[None, :]
    np.fill_diagonal(diff, 1.0)
    bary = 1.0 / np.prod(diff, axis=1)
    full = (bary[None, :] / bary[:, None]) / diff
    np.fill_diagonal(full, 0.0)
    np.fill_diagonal(full, -full.sum(axis=1))
    return x, w, full[:d, :]


class Phase:
    """One phase's variables on ``opti``: ``X`` (nx, N d + 1), ``U`` (nu, N d), times t0, tf.

    ``t0`` and ``tf`` are numbers or Opti expressions (free times); ``guess_tf`` is the time
    the guesses are evaluated on when they are free.
    """

    def __init__(self, opti: ca.Opti, nx: int, nu: int, N: int, d: int, t0, tf,
                 guess_t0: float | None = None, guess_tf: float | None = None) -> None:
        self.opti, self.nx, self.nu, self.N, self.d = opti, nx, nu, N, d
        self.t0, self.tf = t0, tf
        nodes, self.weights, self.D = lgr(d)
        tau = [(k + (nodes[j] + 1) / 2) / N for k in range(N) for j in range(d)]
        self.tau_c = np.array(tau)                     # collocation nodes
        self.tau_x = np.append(self.tau_c, 1.0)        # state nodes
        self.X = opti.variable(nx, N * d + 1)
        self.U = opti.variable(nu, N * d) if nu else ca.MX(0, N * d)
        g0 = float(t0) if guess_t0 is None else guess_t0
        gf = float(tf) if guess_tf is None else guess_tf
        self.guess_times = (g0, gf)
        self.times_c = t0 + (tf - t0) * ca.DM(self.tau_c).T   # (1, N d), MX if free

    def _map(self, function: Callable, out: int) -> ca.MX:
        """``function(x, u, t)`` (column symbols) evaluated at every collocation node."""
        x, u, t = ca.SX.sym("x", self.nx), ca.SX.sym("u", self.nu), ca.SX.sym("t")
        value = function(x, u, t)
        value = ca.vertcat(*value) if isinstance(value, (list, tuple)) else value
        f = ca.Function("f", [x, u, t], [value]).expand().map(self.N * self.d)
        return f(self.X[:, :-1], self.U, self.times_c)

    def dynamics(self, f: Callable) -> None:
        """Collocation defects X_k D^T = (tf - t0) / (2 N) f at the nodes of each interval."""
        values = self._map(f, self.nx)
        h = (self.tf - self.t0) / (2 * self.N)
        D = ca.DM(self.D)
        for k in range(self.N):
            block = self.X[:, k * self.d:(k + 1) * self.d + 1]
            rates = values[:, k * self.d:(k + 1) * self.d]
            self.opti.subject_to(ca.mtimes(block, D.T) == h * rates)

    def integral(self, integrand: Callable) -> ca.MX:
        """The LGR quadrature of ``integrand(x, u, t)`` over the phase."""
        values = self._map(integrand, 1)
        weights = ca.DM(np.tile(self.weights, self.N))
        return (self.tf - self.t0) / (2 * self.N) * ca.mtimes(values, weights)

    def path(self, g: Callable, lower: float = -ca.inf, upper: float = ca.inf) -> None:
        """lower <= g(x, u, t) <= upper at every collocation node."""
        values = self._map(g, 1)
        self.opti.subject_to(self.opti.bounded(lower, values, upper))

    def bound_states(self, i: int, lower: float = -ca.inf, upper: float = ca.inf) -> None:
        self.opti.subject_to(self.opti.bounded(lower, self.X[i, :], upper))

    def bound_controls(self, i: int, lower: float = -ca.inf, upper: float = ca.inf) -> None:
        self.opti.subject_to(self.opti.bounded(lower, self.U[i, :], upper))

    def guess(self, states: Sequence[Callable | float], controls: Sequence[Callable | float] = ()
              ) -> None:
        """Guesses as functions of time (on the guessed times) or numbers."""
        g0, gf = self.guess_times
        pairs = ((self.X, (states, self.tau_x)), (self.U, (controls, self.tau_c)))
        for row, (values, tau) in pairs:
            for i, value in enumerate(values):
                times = g0 + (gf - g0) * tau
                data = value(times) if callable(value) else value * np.ones_like(times)
                self.opti.set_initial(row[i, :], np.broadcast_to(data, times.shape))

    @property
    def x0(self) -> ca.MX:
        return self.X[:, 0]

    @property
    def xf(self) -> ca.MX:
        return self.X[:, -1]


def solve(opti: ca.Opti, objective: ca.MX, sense: str = "min", max_iter: int = 3000) -> float:
    """Solve with IPOPT at tol 1e-12 (expanded to SX) and return the objective's value."""
    opti.minimize(objective if sense == "min" else -objective)
    opti.solver("ipopt", {"expand": True, "print_time": False},
                {"tol": 1e-12, "print_level": 0, "max_iter": max_iter, "sb": "yes"})
    solution = opti.solve()
    return float(solution.value(objective))


def report(name: str, solve_on: Callable[[int], float], meshes: Sequence[int]) -> None:
    """Solve on each mesh, print the optima and the digits the last two agree to."""
    values = []
    for intervals in meshes:
        values.append(solve_on(intervals))
        print(f"{name}: {intervals} intervals: J = {values[-1]:.12f}")
    a, b = values[-2], values[-1]
    relative = abs(a - b) / max(1.0, abs(b))
    digits = math.inf if relative == 0 else -math.log10(relative)
    print(f"{name}: the last two agree to {relative:.1e} relative (~{digits:.1f} digits)")
