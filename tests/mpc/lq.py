"""A linear-quadratic model whose receding-horizon control is known in closed form: the
double integrator with the infinite-horizon Riccati cost as its terminal cost, so that the
optimal control of every horizon is the Riccati feedback u = -K x (scipy's CARE, independent
of judo)."""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm, solve_continuous_are

from judo import DynModel, derivative, final, initial, integral, interesso

A = np.array([[0.0, 1.0], [0.0, 0.0]])
B = np.array([[0.0], [1.0]])
Q = np.diag([1.0, 0.5])
R = np.array([[0.2]])
P = solve_continuous_are(A, B, Q, R)
K = np.linalg.solve(R, B.T @ P)  # u = -K x
HORIZON = 2.0


def build(
    intervals: int = 10, position_upper: float = np.inf, control_bound: float = np.inf
) -> tuple[DynModel, dict]:
    """The LQ model on [0, HORIZON] with its initial state as parameters."""
    dop = DynModel(interesso.Optimizer(intervals=intervals, tolerance=None))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == HORIZON)
    p0, v0 = dop.parameter("p0", 0.0), dop.parameter("v0", 0.0)
    target = dop.parameter("target", 0.0)  # the position to hold (an equilibrium at rest)
    p = dop.variable("p", defined_on=t, upper=position_upper)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-control_bound, upper=control_bound)
    dop.constraint(derivative(p) == v)
    dop.constraint(derivative(v) == u)
    dop.constraint(initial(p) == p0)
    dop.constraint(initial(v) == v0)
    e, e_final = p - target, final(p) - target
    running = Q[0, 0] * e**2 + Q[1, 1] * v**2 + R[0, 0] * u**2
    terminal = P[0, 0] * e_final**2 + 2 * P[0, 1] * e_final * final(v) + P[1, 1] * final(v) ** 2
    dop.objective("min", integral(running) + terminal)
    return dop, {"p": p, "v": v, "u": u, "p0": p0, "v0": v0, "target": target}


def mean_gain(dt: float) -> np.ndarray:
    """The gain of the optimal control's mean over [0, dt]: u(t) = -K exp((A - B K) t) x0, so
    its mean is -K M x0 with M = (1/dt) int_0^dt exp((A - B K) s) ds, from the exponential of
    [[A - B K, I], [0, 0]] dt."""
    n = A.shape[0]
    block = np.zeros((2 * n, 2 * n))
    block[:n, :n], block[:n, n:] = A - B @ K, np.eye(n)
    return K @ expm(block * dt)[:n, n:] / dt


def sampled_closed_loop(
    x0: np.ndarray, dt: float, steps: int, gain: np.ndarray | None = None
) -> np.ndarray:
    """The exact sampled-data closed loop of u_k = -gain x_k (K by default) held over each
    sample: x_{k+1} = (Phi - Gamma gain) x_k, Phi and Gamma from the exponential of
    [[A, B], [0, 0]] dt."""
    gain = K if gain is None else gain
    n, m = B.shape
    block = np.zeros((n + m, n + m))
    block[:n, :n], block[:n, n:] = A, B
    exponential = expm(block * dt)
    phi, gamma = exponential[:n, :n], exponential[:n, n:]
    states = [np.asarray(x0, dtype=float)]
    for _ in range(steps):
        states.append((phi - gamma @ gain) @ states[-1])
    return np.array(states)
