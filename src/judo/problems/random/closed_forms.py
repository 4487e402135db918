"""The optima of the random families: closed forms, root-finds and Riccati solves.

Nothing here solves a collocation problem; each function states the maths it rests on, and
``tests/problems/test_random_families.py`` checks each one independently (by simulating the
optimal control it implies, or by a brute-force optimisation).

>>> from judo.problems.random.closed_forms import speed_limited_time
>>> round(speed_limited_time(distance=1.0, accel=1.0, vmax=0.6), 12)
2.266666666667
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

__all__ = [
    "speed_limited_time",
    "bang_bang_time",
    "bang_bang_switch",
    "scalar_riccati",
    "scalar_lq_cost",
    "riccati_cost",
    "min_energy_cost",
    "min_energy_control",
    "bryson_denham_cost",
    "min_fuel_cost",
    "free_time_lq",
    "linear_tangent_time",
    "zermelo_time",
    "two_phase_cost",
    "fixed_end_lq_cost",
]


def speed_limited_time(distance: float, accel: float, vmax: float) -> float:
    """Least time of x'' = u, |u| <= accel, v <= vmax, rest to rest over ``distance``.

    With the speed limit reachable (vmax < sqrt(accel distance)) the motion accelerates to
    vmax, cruises and brakes: T* = d / vmax + vmax / a; otherwise it is bang-bang,
    T* = 2 sqrt(d / a).

    >>> from judo.problems.random.closed_forms import speed_limited_time
    >>> speed_limited_time(4.0, 1.0, 10.0), speed_limited_time(4.0, 1.0, 1.0)
    (4.0, 5.0)
    """
    if vmax < math.sqrt(accel * distance):
        return distance / vmax + vmax / accel
    return 2 * math.sqrt(distance / accel)


def bang_bang_switch(x0: float, v0: float, accel: float) -> tuple[float, float, float]:
    """The time-optimal control of x'' = u, |u| <= accel, from (x0, v0) to rest at the
    origin: ``(first control, switch time, final time)``.

    Along u = -a the quantity x + v^2 / (2 a) is constant, and the last arc (u = +a) runs on
    the switching curve x = v^2 / (2 a), v < 0. Above the curve x = -v |v| / (2 a), u = -a
    first, switching at v_s = -sqrt(a x0 + v0^2 / 2), t_s = (v0 - v_s) / a, and
    T = t_s - v_s / a. Below it, the mirror image (x, v, u) -> (-x, -v, -u).

    >>> from judo.problems.random.closed_forms import bang_bang_switch
    >>> bang_bang_switch(1.0, 0.0, 1.0)
    (-1.0, 1.0, 2.0)
    """
    sign = 1.0 if x0 + v0 * abs(v0) / (2 * accel) >= 0 else -1.0
    x, v = sign * x0, sign * v0  # mirrored above the curve
    switch_speed = -math.sqrt(accel * x + v * v / 2)
    switch_time = (v - switch_speed) / accel
    return -sign * accel, switch_time, switch_time - switch_speed / accel


def bang_bang_time(x0: float, v0: float, accel: float) -> float:
    """Least time of x'' = u, |u| <= accel, from (x0, v0) to rest at the origin.

    T = (v0 + 2 sqrt(v0^2 / 2 + a x0)) / a above the switching curve, the mirror image below
    (:func:`bang_bang_switch`).

    >>> from judo.problems.random.closed_forms import bang_bang_time
    >>> bang_bang_time(1.0, 0.0, 1.0), round(bang_bang_time(0.0, 2.0, 2.0), 12)
    (2.0, 2.414213562373)
    """
    return bang_bang_switch(x0, v0, accel)[2]


def scalar_riccati(a: float, b: float, q: float, r: float, time_to_go: float) -> float:
    """P of x' = a x + b u, min int (q x^2 + r u^2), free end, ``time_to_go`` before the end.

    P solves dP/dtau = q + 2 a P - (b^2 / r) P^2, P(0) = 0 (tau the time to go), whose
    solution is P = q tanh(beta tau) / (beta - a tanh(beta tau)), beta = sqrt(a^2 + b^2 q / r).

    >>> from judo.problems.random.closed_forms import scalar_riccati
    >>> round(scalar_riccati(0.0, 1.0, 1.0, 1.0, 50.0), 12)  # tanh(50): the stationary P = 1
    1.0
    """
    beta = math.sqrt(a * a + b * b * q / r)
    tanh = math.tanh(beta * time_to_go)
    return q * tanh / (beta - a * tanh)


def scalar_lq_cost(a: float, b: float, q: float, r: float, duration: float, x0: float) -> float:
    """J* = P(0) x0^2 of x' = a x + b u, x(0) = x0, min int_0^T (q x^2 + r u^2), free x(T).

    >>> from judo.problems.random.closed_forms import scalar_lq_cost
    >>> round(scalar_lq_cost(-1.0, 1.0, 1.0, 1.0, 100.0, 2.0), 12)  # 4 (sqrt(2) - 1)
    1.656854249492
    """
    return scalar_riccati(a, b, q, r, duration) * x0 * x0


def riccati_cost(
    a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray, duration: float, x0: np.ndarray
) -> float:
    """J* = x0' P(0) x0 of x' = A x + B u, min int_0^T (x' Q x + u' R u), free x(T).

    The Riccati equation dP/dtau = A'P + P A + Q - P B R^-1 B' P, P = 0 at the end, is
    integrated backward (tau the time to go) by DOP853 at rtol 1e-12.

    >>> import numpy as np
    >>> from judo.problems.random.closed_forms import riccati_cost
    >>> one = np.ones((1, 1))
    >>> round(riccati_cost(-one, one, one, one, 100.0, np.array([2.0])), 9)
    1.656854249
    """
    from scipy.integrate import solve_ivp

    n = a.shape[0]
    gain = b @ np.linalg.solve(r, b.T)

    def slope(_: float, flat: np.ndarray) -> np.ndarray:
        p = flat.reshape(n, n)
        return (a.T @ p + p @ a + q - p @ gain @ p).ravel()

    solution = solve_ivp(
        slope, (0.0, duration), np.zeros(n * n), method="DOP853", rtol=1e-12, atol=1e-14
    )
    p0 = solution.y[:, -1].reshape(n, n)
    return float(x0 @ (0.5 * (p0 + p0.T)) @ x0)


def min_energy_cost(x0: float, v0: float, x_final: float, v_final: float, duration: float) -> float:
    """min int_0^T u^2 of x'' = u from (x0, v0) to (x_final, v_final) in time T.

    With the misses of the free motion e1 = x_T - x0 - v0 T, e2 = v_T - v0 and the
    controllability Gramian W = [[T^3/3, T^2/2], [T^2/2, T]], J* = e' W^-1 e
    = (12 e1^2 - 12 T e1 e2 + 4 T^2 e2^2) / T^3.

    >>> from judo.problems.random.closed_forms import min_energy_cost
    >>> min_energy_cost(0.0, 0.0, 1.0, 0.0, 1.0)
    12.0
    """
    e1 = x_final - x0 - v0 * duration
    e2 = v_final - v0
    return (12 * e1 * e1 - 12 * duration * e1 * e2 + 4 * duration**2 * e2 * e2) / duration**3


def min_energy_control(
    x0: float, v0: float, x_final: float, v_final: float, duration: float
) -> tuple[float, float]:
    """``(alpha, beta)`` of the least-energy control u(t) = alpha (T - t) + beta of
    :func:`min_energy_cost`: u = B' exp(A' (T - t)) W^-1 e, with B' exp(A' s) = (s, 1).

    >>> from judo.problems.random.closed_forms import min_energy_control
    >>> min_energy_control(0.0, 0.0, 1.0, 0.0, 1.0)  # u = 6 - 12 t
    (12.0, -6.0)
    """
    e1 = x_final - x0 - v0 * duration
    e2 = v_final - v0
    scale = 12 / duration**4
    alpha = scale * (duration * e1 - duration**2 * e2 / 2)
    beta = scale * (-(duration**2) * e1 / 2 + duration**3 * e2 / 3)
    return alpha, beta


def bryson_denham_cost(limit: float, speed: float = 1.0, duration: float = 1.0) -> float:
    """min 1/2 int u^2 of x'' = u, x <= limit, from (0, speed) to (0, -speed) in ``duration``.

    In units where speed = duration = 1 (x = v0 T X(t / T), J = v0^2 / T J1(l / (v0 T))):
    l >= 1/4 leaves the constraint inactive, J1 = 2; for 1/6 <= l <= 1/4 it is touched at
    t = 1/2, each half the least-energy cubic from (0, 1) to (l, 0) in 1/2,
    J1 = 8 (1 - 6 l + 12 l^2); for l <= 1/6 a boundary arc x = l covers [3 l, 1 - 3 l],
    J1 = 4 / (9 l).

    >>> from judo.problems.random.closed_forms import bryson_denham_cost
    >>> bryson_denham_cost(0.3), bryson_denham_cost(0.25), round(bryson_denham_cost(1 / 9), 12)
    (2.0, 2.0, 4.0)
    """
    scaled = limit / (speed * duration)
    if scaled >= 0.25:
        reduced = 2.0
    elif scaled >= 1 / 6:
        reduced = 8 * (1 - 6 * scaled + 12 * scaled * scaled)
    else:
        reduced = 4 / (9 * scaled)
    return speed * speed / duration * reduced


def min_fuel_cost(distance: float, umax: float, duration: float) -> float:
    """min int |u| of x'' = u, |u| <= umax, rest to rest over ``distance`` in ``duration``.

    Full thrust for t1, a coast, full braking for t1, with umax t1 (T - t1) = d:
    J* = 2 umax t1 = umax (T - sqrt(T^2 - 4 d / umax)), written without the cancellation.
    (Any motion of peak speed V covers at most V (T - V / umax) and spends at least 2 V.)

    >>> from judo.problems.random.closed_forms import min_fuel_cost
    >>> min_fuel_cost(2.0, 1.0, 3.0)
    2.0
    """
    return 4 * distance / (duration + math.sqrt(duration * duration - 4 * distance / umax))


def free_time_lq(delta: float, time_weight: float, control_weight: float) -> tuple[float, float]:
    """``(T*, J*)`` of x' = u moving by ``delta``, min c T + int r u^2, T free.

    For a given T the least int r u^2 is r delta^2 / T (u constant), so J(T) = c T + r delta^2 / T
    is least at T* = |delta| sqrt(r / c), J* = 2 |delta| sqrt(r c).

    >>> from judo.problems.random.closed_forms import free_time_lq
    >>> free_time_lq(-3.0, 1.0, 1.0)
    (3.0, 6.0)
    """
    return abs(delta) * math.sqrt(control_weight / time_weight), 2 * abs(delta) * math.sqrt(
        control_weight * time_weight
    )


def linear_tangent_time(accel: float, height: float, speed: float) -> tuple[float, float]:
    """``(T*, p)`` of linear tangent steering: x'' = a cos u, y'' = a sin u from rest at the
    origin to y = h, x' = V, y' = 0 in least time (x(T) free).

    x free makes the x-costate zero, so tan u is linear in t; y'(0) = y'(T) = 0 makes it odd
    about T/2: tan u = p (1 - 2 t / T). Integrating, V = a T asinh(p) / p and
    h = a T^2 (p sqrt(1 + p^2) - asinh p) / (4 p^2); p solves
    (p sqrt(1 + p^2) - asinh p) / asinh(p)^2 = 4 a h / V^2 (brentq).

    >>> from judo.problems.random.closed_forms import linear_tangent_time
    >>> round(linear_tangent_time(100.0, 5.0, 45.0)[0], 9)  # the library's 0.554570878335
    0.554570878
    """
    from scipy.optimize import brentq

    target = 4 * accel * height / (speed * speed)

    def miss(p: float) -> float:
        return (p * math.sqrt(1 + p * p) - math.asinh(p)) / math.asinh(p) ** 2 - target

    upper = 1.0
    while miss(upper) < 0:
        upper *= 4
    p = brentq(miss, 1e-9, upper, xtol=1e-15, rtol=1e-15)
    return speed * p / (accel * math.asinh(p)), p


def zermelo_time(
    x0: float, y0: float, speed: float, current: Sequence[float] = (0.0, 0.0)
) -> tuple[float, float]:
    """``(T*, heading)`` of x' = V cos h + w_x, y' = V sin h + w_y from (x0, y0) to the origin
    in least time, with a uniform current |w| < V.

    The costates are constant, so is the heading; |p + w T| = V T gives
    (V^2 - |w|^2) T^2 - 2 (p.w) T - |p|^2 = 0, T* its positive root.

    >>> from judo.problems.random.closed_forms import zermelo_time
    >>> zermelo_time(3.0, 4.0, 1.0)[0]
    5.0
    """
    wx, wy = current
    along = x0 * wx + y0 * wy
    spare = speed * speed - wx * wx - wy * wy
    duration = (along + math.sqrt(along * along + spare * (x0 * x0 + y0 * y0))) / spare
    return duration, math.atan2(-y0 - wy * duration, -x0 - wx * duration)


def two_phase_cost(
    first: float, second: float, gains: tuple[float, float], duration: float, weight: float = 1.0
) -> tuple[float, float]:
    """``(J*, t1*)``: x' = b1 u until x has moved by ``first`` at a free time t1, then
    x' = b2 u moving by ``second`` until T; min int_0^T r u^2.

    Phase i costs r c_i^2 / tau_i with c_i = |d_i / b_i|; the least sum under tau1 + tau2 = T
    is at tau_i = T c_i / (c1 + c2) (where the Hamiltonian -r u^2 is continuous),
    J* = r (c1 + c2)^2 / T.

    >>> from judo.problems.random.closed_forms import two_phase_cost
    >>> two_phase_cost(1.0, 1.0, (1.0, 0.5), 3.0)
    (3.0, 1.0)
    """
    c1, c2 = abs(first / gains[0]), abs(second / gains[1])
    return weight * (c1 + c2) ** 2 / duration, duration * c1 / (c1 + c2)


def fixed_end_lq_cost(
    a: float, b: float, q: float, r: float, duration: float, x0: float, x_final: float
) -> float:
    """min 1/2 int_0^T (q x^2 + r u^2) of x' = a x + b u from x0 to x_final (both fixed).

    The Euler-Lagrange equation is x'' = beta^2 x, beta^2 = a^2 + b^2 q / r, so
    x = (x0 sinh(beta (T - t)) + x_T sinh(beta t)) / sinh(beta T); with the costate
    lambda = -(r / b^2) (x' - a x), d(lambda x)/dt = -(q x^2 + r u^2) gives
    J* = r / (2 b^2) (beta ((x0^2 + x_T^2) coth(beta T) - 2 x0 x_T csch(beta T))
    - a (x_T^2 - x0^2)).

    >>> from judo.problems.random.closed_forms import fixed_end_lq_cost
    >>> round(fixed_end_lq_cost(-1.0, 1.0, 1.0, 1.0, 1000.0, 1.0, 1.0), 12)  # sqrt(2)
    1.414213562373
    """
    beta = math.sqrt(a * a + b * b * q / r)
    decay = math.exp(-beta * duration)
    coth = 1 / math.tanh(beta * duration)
    csch = 2 * decay / (1 - decay * decay)
    ends = beta * ((x0 * x0 + x_final * x_final) * coth - 2 * x0 * x_final * csch)
    return r / (2 * b * b) * (ends - a * (x_final * x_final - x0 * x0))
