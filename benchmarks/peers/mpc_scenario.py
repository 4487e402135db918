"""The closed-loop scenario every MPC tool of benchmarks/mpc.py runs: the cart-pole swing-up
(examples/cart_pole.py) as a receding-horizon problem, and one plant, in plain numpy.

Horizon 2 s on 20 intervals (sample 0.1 s = one interval); each step fixes the initial state
at the measurement and keeps the swing-up's terminal state (r, nu, theta, omega) = (1, 0, pi,
0) at the horizon's end; the cost is the integral of u^2, |u| <= 20 N, 0 <= r <= 2 m. The
plant starts hanging at rest, is integrated by RK4 with 20 steps a sample under the held
control, and at t = 2.5 s is pushed: omega jumps by PUSH rad/s. Imports nothing of judo (it
also runs in rockit's own environment).
"""

from __future__ import annotations

import math

import numpy as np

G, L, M1, M2 = 9.81, 0.5, 1.0, 0.3
U_MAX, R_MAX = 20.0, 2.0
HORIZON, INTERVALS = 2.0, 20
SAMPLE = HORIZON / INTERVALS
STEPS = 40
PUSH_STEP, PUSH = 25, 1.5  # at t = 2.5 s, omega += 1.5 rad/s
FINAL = (1.0, 0.0, math.pi, 0.0)
START = (0.0, 0.0, 0.0, 0.0)


def rates(x: np.ndarray, u: float, sin=np.sin, cos=np.cos) -> list:  # noqa: ANN001
    """The cart-pole's dx/dt (the seed's equations), for numpy or CasADi (sin, cos)."""
    _, nu, theta, omega = x[0], x[1], x[2], x[3]
    s, c = sin(theta), cos(theta)
    den = M1 + M2 * s**2
    return [
        nu,
        (L * M2 * s * omega**2 + u + M2 * G * c * s) / den,
        omega,
        (-L * M2 * c * s * omega**2 - u * c - (M1 + M2) * G * s) / (L * den),
    ]


def plant(x: np.ndarray, u: float, substeps: int = 20) -> np.ndarray:
    """The state one sample later under the control ``u`` held (RK4)."""
    h = SAMPLE / substeps
    x = np.asarray(x, dtype=float)
    f = lambda y: np.array(rates(y, u))  # noqa: E731
    for _ in range(substeps):
        k1 = f(x)
        k2 = f(x + h / 2 * k1)
        k3 = f(x + h / 2 * k2)
        k4 = f(x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


def run(step, steps: int = STEPS) -> dict:  # noqa: ANN001
    """The closed loop of ``step(state, time) -> (control, solver_iterations, status)``: the
    wall time of every step call (the controller's whole work: parameters, shift, solve,
    read-back), the controls, states, iterations and statuses."""
    import time

    x = np.array(START, dtype=float)
    states, controls, seconds, iterations, statuses = [x.tolist()], [], [], [], []
    for k in range(steps):
        started = time.perf_counter()
        u, its, status = step(x, k * SAMPLE)
        seconds.append(time.perf_counter() - started)
        x = plant(x, float(u))
        if k + 1 == PUSH_STEP:
            x[3] += PUSH
        states.append(x.tolist())
        controls.append(float(u))
        iterations.append(int(its))
        statuses.append(str(status))
    cost = SAMPLE * float(np.sum(np.square(controls)))  # the integral of u^2 applied
    return dict(seconds=seconds, controls=controls, states=states, iterations=iterations,
                statuses=statuses, cost=cost)  # fmt: skip
