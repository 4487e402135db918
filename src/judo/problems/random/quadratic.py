"""Random families over a fixed time (one has a free interior time): quadratic and fuel costs.

>>> from judo.problems.random.quadratic import bryson_denham
>>> from judo.interface.testing import MockOptimizer
>>> bryson_denham(0).build(MockOptimizer).optimize()
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from judo import initial, integral
from judo.problems.random._instance import (
    RandomInstance,
    UnitModel,
    draw_guess,
    draw_loose,
    log_uniform,
    make_instance,
)
from judo.problems.random.closed_forms import (
    bryson_denham_cost,
    fixed_end_lq_cost,
    min_energy_control,
    min_energy_cost,
    min_fuel_cost,
    riccati_cost,
    scalar_lq_cost,
    two_phase_cost,
)

__all__ = [
    "scalar_lq",
    "lq_n_state",
    "min_energy",
    "bryson_denham",
    "min_fuel",
    "two_phase_min_energy",
    "hypersensitive_linear",
]


def _signed(rng: np.random.Generator, low: float, high: float) -> float:
    return float(rng.choice([-1.0, 1.0])) * log_uniform(rng, low, high)


def scalar_lq(seed: int) -> RandomInstance:
    """x' = a x + b u, min int_0^T (q x^2 + r u^2), x(0) = x0, x(T) free.

    >>> from judo.problems.random.quadratic import scalar_lq
    >>> scalar_lq(0).states
    ('x',)
    """
    rng = np.random.default_rng(seed)
    duration = log_uniform(rng, 0.1, 10.0)
    a = rng.uniform(-3.0, 3.0) / duration
    b = _signed(rng, 0.1, 10.0)
    q, r = log_uniform(rng, 0.1, 10.0), log_uniform(rng, 0.1, 10.0)
    x0 = _signed(rng, 1e-2, 1e2)
    guess = draw_guess(rng)

    def write(m: UnitModel) -> None:
        t = m.phase(duration=duration)
        x, u = m.variable("x", t), m.variable("u", t)
        m.dynamics(x, a * x.value + b * u.value)
        m.ends(x, x0, None)
        m.dop.objective("min", integral(q * x.value**2 + r * u.value**2))
        m.guess_line(x, x0, 0.0, duration)

    return make_instance(
        rng,
        "scalar_lq",
        seed,
        {"a": a, "b": b, "q": q, "r": r, "x0": x0, "T": duration},
        scalar_lq_cost(a, b, q, r, duration, x0),
        write,
        ("x",),
        "closed form: J* = P(0) x0^2, P = q tanh(beta tau) / (beta - a tanh(beta tau))",
        frozenset({"smooth", "lagrange"}),
        guess,
    )


def lq_n_state(seed: int) -> RandomInstance:
    """x' = A x + B u with 2 to 4 states, min int_0^T (x'Qx + u'Ru), x(T) free.

    >>> from judo.problems.random.quadratic import lq_n_state
    >>> len(lq_n_state(0).states) >= 2
    True
    """
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 5))
    m_inputs = int(rng.integers(1, n + 1))
    duration = log_uniform(rng, 0.5, 5.0)
    a = rng.normal(size=(n, n)) / duration
    b = rng.normal(size=(n, m_inputs))
    root_q, root_r = rng.normal(size=(n, n)), rng.normal(size=(m_inputs, m_inputs))
    q = root_q @ root_q.T + 0.1 * np.eye(n)
    r = root_r @ root_r.T + 0.1 * np.eye(m_inputs)
    x0 = rng.normal(size=n) * log_uniform(rng, 0.1, 10.0)
    guess = draw_guess(rng)
    names = tuple(f"x{i + 1}" for i in range(n))

    def write(m: UnitModel) -> None:
        t = m.phase(duration=duration)
        states = [m.variable(name, t) for name in names]
        controls = [m.variable(f"u{k + 1}", t) for k in range(m_inputs)]
        x = [state.value for state in states]
        u = [control.value for control in controls]
        for i, state in enumerate(states):
            rate = sum(a[i, j] * x[j] for j in range(n)) + sum(
                b[i, k] * u[k] for k in range(m_inputs)
            )
            m.dynamics(state, rate)
            m.ends(state, float(x0[i]), None)
            m.guess_line(state, float(x0[i]), 0.0, duration)
        cost = sum(q[i, j] * x[i] * x[j] for i in range(n) for j in range(n)) + sum(
            r[k, l] * u[k] * u[l] for k in range(m_inputs) for l in range(m_inputs)
        )
        m.dop.objective("min", integral(cost))

    return make_instance(
        rng,
        "lq_n_state",
        seed,
        {"n": n, "m": m_inputs, "T": duration, "|x0|": float(np.linalg.norm(x0))},
        riccati_cost(a, b, q, r, duration, x0),
        write,
        names,
        "closed form: J* = x0' P(0) x0, the Riccati ODE integrated backward at rtol 1e-12",
        frozenset({"smooth", "lagrange", "many-state"}),
        guess,
    )


def min_energy(seed: int) -> RandomInstance:
    """x'' = u between random end states in a fixed time, min w int u^2 (w = 1 or 1/2).

    >>> from judo.problems.random.quadratic import min_energy
    >>> min_energy(0).states
    ('x', 'v')
    """
    rng = np.random.default_rng(seed)
    duration = log_uniform(rng, 0.1, 10.0)
    x0, x_final = float(rng.normal()) * log_uniform(rng, 1e-2, 1e2), _signed(rng, 1e-2, 1e2)
    speed = abs(x_final - x0) / duration
    v0, v_final = (0.0, 0.0) if rng.uniform() < 0.4 else tuple(rng.normal(size=2) * speed)
    weight = float(rng.choice([0.5, 1.0]))
    alpha, beta = min_energy_control(x0, v0, x_final, v_final, duration)
    bound = draw_loose(rng, max(abs(alpha * duration + beta), abs(beta)))  # u is linear in t
    guess = draw_guess(rng)

    def write(m: UnitModel) -> None:
        t = m.phase(duration=duration)
        x, v = m.variable("x", t), m.variable("v", t)
        u = m.variable("u", t, None if bound is None else -bound, bound)
        m.dynamics(x, v.value)
        m.dynamics(v, u.value)
        m.ends(x, x0, x_final)
        m.ends(v, v0, v_final)
        m.dop.objective("min", integral(weight * u.value**2))
        m.guess_line(x, x0, x_final, duration)
        m.guess_line(v, v0, v_final, duration)

    parameters = {"x0": x0, "v0": v0, "xT": x_final, "vT": v_final, "T": duration, "w": weight}
    return make_instance(
        rng,
        "min_energy",
        seed,
        parameters if bound is None else {**parameters, "umax": bound},
        weight * min_energy_cost(x0, v0, x_final, v_final, duration),
        write,
        ("x", "v"),
        "closed form: J* = w (12 e1^2 - 12 T e1 e2 + 4 T^2 e2^2) / T^3",
        frozenset({"smooth", "lagrange"}),
        guess,
    )


def bryson_denham(seed: int) -> RandomInstance:
    """x'' = u, x <= l, (0, v0) to (0, -v0) in T, min 1/2 int u^2, in each of its regimes.

    >>> from judo.problems.random.quadratic import bryson_denham
    >>> bryson_denham(0).features >= {"state-constrained"}
    True
    """
    rng = np.random.default_rng(seed)
    speed, duration = log_uniform(rng, 0.1, 10.0), log_uniform(rng, 0.1, 10.0)
    regime = int(rng.integers(3))  # inactive, touch point, boundary arc
    reduced = (log_uniform(rng, 0.26, 10.0), rng.uniform(1 / 6, 1 / 4), rng.uniform(0.03, 1 / 6))[
        regime
    ]
    limit = reduced * speed * duration
    path = bool(rng.uniform() < 0.5)
    guess = draw_guess(rng)

    def write(m: UnitModel) -> None:
        t = m.phase(duration=duration)
        x = m.variable("x", t, upper=None if path else limit)
        v, u = m.variable("v", t), m.variable("u", t)
        if path:
            m.dop.constraint(x.variable <= limit / x.unit)
        m.dynamics(x, v.value)
        m.dynamics(v, u.value)
        m.ends(x, 0.0, 0.0)
        m.ends(v, speed, -speed)
        m.dop.objective("min", integral(0.5 * u.value**2))
        m.guess_line(v, speed, -speed, duration)

    return make_instance(
        rng,
        "bryson_denham",
        seed,
        {"l/(v0T)": reduced, "v0": speed, "T": duration, "path": float(path)},
        bryson_denham_cost(limit, speed, duration),
        write,
        ("x", "v"),
        "closed form: J = v0^2/T J1(l/(v0 T)), J1 = 2, 8(1 - 6l + 12l^2) or 4/(9l)",
        frozenset({"state-constrained", "lagrange"}),
        guess,
    )


def min_fuel(seed: int) -> RandomInstance:
    """x'' = u, |u| <= umax, rest to rest over d in a fixed T, min int |u| (u = up - um).

    >>> from judo.problems.random.quadratic import min_fuel
    >>> min_fuel(0).features >= {"bang-bang"}
    True
    """
    rng = np.random.default_rng(seed)
    umax, distance = log_uniform(rng, 0.1, 10.0), log_uniform(rng, 1e-2, 1e2)
    duration = 2 * (distance / umax) ** 0.5 * log_uniform(rng, 1.05, 5.0)
    guess = draw_guess(rng)

    def write(m: UnitModel) -> None:
        t = m.phase(duration=duration)
        x, v = m.variable("x", t), m.variable("v", t)
        up = m.variable("up", t, lower=0.0, upper=umax)
        um = m.variable("um", t, lower=0.0, upper=umax)
        m.dop.constraint(up.value + um.value <= umax)  # |u| <= umax whatever the split
        m.dynamics(x, v.value)
        m.dynamics(v, up.value - um.value)
        m.ends(x, 0.0, distance)
        m.ends(v, 0.0, 0.0)
        m.dop.objective("min", integral(up.value + um.value))
        m.guess_line(x, 0.0, distance, duration)
        if guess.style != "none":
            m.dop.warmstart(v.variable, distance / duration / v.unit)

    return make_instance(
        rng,
        "min_fuel",
        seed,
        {"d": distance, "umax": umax, "T": duration},
        min_fuel_cost(distance, umax, duration),
        write,
        ("x", "v"),
        "closed form: bang-off-bang, J* = umax (T - sqrt(T^2 - 4 d / umax))",
        frozenset({"bang-bang", "lagrange"}),
        guess,
    )


def two_phase_min_energy(seed: int) -> RandomInstance:
    """x' = b1 u to a waypoint at a free interior time, then x' = b2 u; min int r u^2.

    >>> from judo.problems.random.quadratic import two_phase_min_energy
    >>> two_phase_min_energy(0).states
    ('x_one', 'x_two')
    """
    rng = np.random.default_rng(seed)
    duration = log_uniform(rng, 0.1, 10.0)
    x0 = float(rng.normal()) * log_uniform(rng, 1e-2, 1e2)
    first, second = _signed(rng, 1e-2, 1e2), _signed(rng, 1e-2, 1e2)
    gains = (_signed(rng, 0.1, 10.0), _signed(rng, 0.1, 10.0))
    weight = log_uniform(rng, 0.1, 10.0)
    cost, switch = two_phase_cost(first, second, gains, duration, weight)
    guess = draw_guess(rng, switch)
    if guess.final_time is not None:  # a rough guess of the switch, but within the horizon
        guess = replace(guess, final_time=min(guess.final_time, 0.9 * duration))
    waypoint, x_final = x0 + first, x0 + first + second

    def write(m: UnitModel) -> None:
        one = m.phase("one", upper=duration)
        two = m.phase("two", start=one, duration=duration)
        # The interior time needs a guess on both sides: the user's, else half the horizon.
        interior = guess.final_time if guess.final_time is not None else duration / 2
        m.dop.warmstart(initial(two), interior / m.time_unit)
        energy = []
        for phase, name, gain, (start, end) in (
            (one, "one", gains[0], (x0, waypoint)),
            (two, "two", gains[1], (waypoint, x_final)),
        ):
            x, u = m.variable(f"x_{name}", phase), m.variable(f"u_{name}", phase)
            m.dynamics(x, gain * u.value)
            m.ends(x, start, end)
            m.guess_line(x, start, end)
            energy.append(integral(weight * u.value**2))
        m.dop.objective("min", energy[0] + energy[1])

    parameters = {"x0": x0, "d1": first, "d2": second, "b1": gains[0], "b2": gains[1]}
    return make_instance(
        rng,
        "two_phase_min_energy",
        seed,
        {**parameters, "r": weight, "T": duration, "t1*": switch},
        cost,
        write,
        ("x_one", "x_two"),
        "closed form: J* = r (|d1/b1| + |d2/b2|)^2 / T, t1* = T c1 / (c1 + c2)",
        frozenset({"multi-phase", "free-time", "lagrange"}),
        guess,
    )


def hypersensitive_linear(seed: int) -> RandomInstance:
    """x' = a x + b u between fixed ends over a long horizon (beta T from 5 to 50),
    min 1/2 int (q x^2 + r u^2): boundary layers at both ends.

    >>> from judo.problems.random.quadratic import hypersensitive_linear
    >>> hypersensitive_linear(0).states
    ('x',)
    """
    rng = np.random.default_rng(seed)
    a, b = _signed(rng, 0.3, 3.0), _signed(rng, 0.3, 3.0)
    q, r = log_uniform(rng, 0.1, 10.0), log_uniform(rng, 0.1, 10.0)
    beta = (a * a + b * b * q / r) ** 0.5
    duration = log_uniform(rng, 5.0, 50.0) / beta
    x0, x_final = _signed(rng, 0.1, 10.0), _signed(rng, 0.1, 10.0)
    guess = draw_guess(rng)

    def write(m: UnitModel) -> None:
        t = m.phase(duration=duration)
        x, u = m.variable("x", t), m.variable("u", t)
        m.dynamics(x, a * x.value + b * u.value)
        m.ends(x, x0, x_final)
        m.dop.objective("min", integral(0.5 * (q * x.value**2 + r * u.value**2)))
        m.guess_line(x, x0, x_final, duration)

    parameters = {"a": a, "b": b, "q": q, "r": r, "T": duration, "x0": x0, "xT": x_final}
    return make_instance(
        rng,
        "hypersensitive_linear",
        seed,
        parameters,
        fixed_end_lq_cost(a, b, q, r, duration, x0, x_final),
        write,
        ("x",),
        "closed form: x = (x0 sinh(beta(T-t)) + xT sinh(beta t)) / sinh(beta T) (closed_forms)",
        frozenset({"smooth", "stiff", "lagrange"}),
        guess,
    )
