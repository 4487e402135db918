"""judo.problems.random: the closed forms checked independently (no collocation), the draws
reproducible, every family built on the mock optimizer, and a CI sample solved and judged.

The closed-form checks simulate the optimal control a formula implies with
``scipy.integrate.solve_ivp`` at rtol 1e-12 (it must reach the end conditions, and its cost
must equal the formula), or compare with a brute-force optimisation; none uses judo.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.linalg import expm
from scipy.optimize import brentq, minimize_scalar

from judo.interface.testing import MockOptimizer
from judo.problems import FEATURES
from judo.problems.free_time import brachistochrone_time, energy_limited_time
from judo.problems.random import FAMILIES, Guess, draw, draw_many
from judo.problems.random import closed_forms as cf
from judo.problems.random._runner import format_totals, run, solve_instance
from judo.problems.random.kinked import kinked_decay_cost
from judo.problems.random.minimum_time import speed_limited_instance

TIGHT = {"rtol": 1e-12, "atol": 1e-12, "method": "DOP853"}


def _simulate(rate, state0, duration, events=()):
    """Integrate ``rate(t, y)`` over [0, duration] at rtol 1e-12 (stopping at each switch)."""
    times = [0.0, *sorted(events), duration]
    y = np.asarray(state0, float)
    for start, end in zip(times[:-1], times[1:]):
        if end > start:
            y = solve_ivp(rate, (start, end), y, **TIGHT).y[:, -1]
    return y


def _double_integrator(control):
    # y = (x, v, int |u|, int u^2)
    def rate(t, y):
        u = control(t)
        return [y[1], u, abs(u), u * u]

    return rate


# --- the closed forms, each against a simulation or a brute-force optimisation -------------


@pytest.mark.parametrize(
    "distance, accel, vmax", [(1.0, 1.0, 0.6), (3.0, 0.5, 0.4), (2.0, 2.0, 5.0)]
)
def test_speed_limited_time_is_reached_by_bang_cruise_bang(distance, accel, vmax):
    duration = cf.speed_limited_time(distance, accel, vmax)
    peak = min(vmax, math.sqrt(accel * distance))
    ramp = peak / accel

    def control(t):
        return accel if t < ramp else (-accel if t > duration - ramp else 0.0)

    y = _simulate(_double_integrator(control), [0, 0, 0, 0], duration, (ramp, duration - ramp))
    assert y[0] == pytest.approx(distance, abs=1e-10) and abs(y[1]) < 1e-10
    assert peak <= vmax * (1 + 1e-15)
    # The issue's case: 2.266667, not judo's 2.266737.
    if (distance, accel, vmax) == (1.0, 1.0, 0.6):
        assert duration == pytest.approx(1 / 0.6 + 0.6, rel=1e-15)


def _cases(seed: int, count: int, draw_case):
    rng = np.random.default_rng(seed)
    return [draw_case(rng) for _ in range(count)]


BANG_BANG = _cases(1, 12, lambda g: (g.normal() * 10, g.normal() * 3, 10 ** g.uniform(-1, 1)))


@pytest.mark.parametrize("x0, v0, accel", BANG_BANG)
def test_bang_bang_time_is_reached_and_no_other_two_arc_control_is_shorter(x0, v0, accel):
    first, switch, duration = cf.bang_bang_switch(x0, v0, accel)

    def control(t):
        return first if t < switch else -first

    y = _simulate(_double_integrator(control), [x0, v0, 0, 0], duration, (switch,))
    scale = max(1.0, abs(x0), abs(v0))
    assert abs(y[0]) < 1e-9 * scale and abs(y[1]) < 1e-9 * scale
    # The other sign first: u = a for s1, then -a for s2 with v0 + a (s1 - s2) = 0, and
    # x(T) = 0 a quadratic in s2; any nonnegative pair of arcs takes at least as long.
    a = -first
    shift = -v0 / a
    roots = np.roots([a, 2 * v0 + 2 * a * shift, x0 + v0 * shift + a * shift**2 / 2])
    for s2 in roots[np.isreal(roots)].real:
        if s2 + shift >= -1e-12 and s2 >= -1e-12:
            assert 2 * s2 + shift >= duration - 1e-9 * scale


SCALAR_LQ = _cases(
    2,
    8,
    lambda g: (g.uniform(-2, 2), g.uniform(0.2, 3), 10 ** g.uniform(-1, 1), 10 ** g.uniform(-1, 1)),
)


@pytest.mark.parametrize("a, b, q, r", SCALAR_LQ)
def test_scalar_riccati_matches_its_ode_and_the_feedback_cost(a, b, q, r):
    duration, x0 = 2.0, 1.5

    def riccati(_, p):
        return q + 2 * a * p - b * b / r * p * p

    ode = solve_ivp(riccati, (0, duration), [0.0], **TIGHT)
    assert cf.scalar_riccati(a, b, q, r, duration) == pytest.approx(ode.y[0, -1], rel=1e-10)

    def closed_loop(t, y):
        u = -b * cf.scalar_riccati(a, b, q, r, duration - t) / r * y[0]
        return [a * y[0] + b * u, q * y[0] ** 2 + r * u * u]

    cost = solve_ivp(closed_loop, (0, duration), [x0, 0.0], **TIGHT).y[1, -1]
    assert cf.scalar_lq_cost(a, b, q, r, duration, x0) == pytest.approx(cost, rel=1e-9)


@pytest.mark.parametrize("n, m", [(2, 1), (3, 2), (4, 4)])
def test_riccati_cost_matches_the_hamiltonian_shooting(n, m):
    rng = np.random.default_rng(3 + n)
    a, b = rng.normal(size=(n, n)), rng.normal(size=(n, m))
    root_q, root_r = rng.normal(size=(n, n)), rng.normal(size=(m, m))
    q, r = root_q @ root_q.T + 0.1 * np.eye(n), root_r @ root_r.T + 0.1 * np.eye(m)
    x0, duration = rng.normal(size=n), 1.5
    # [x; lam]' = H [x; lam] with u = -R^-1 B' lam / 2 and lam(T) = 0: lam(0) exactly.
    hamiltonian = np.block([[a, -b @ np.linalg.solve(r, b.T) / 2], [-2 * q, -a.T]])
    phi = expm(hamiltonian * duration)
    lam0 = -np.linalg.solve(phi[n:, n:], phi[n:, :n] @ x0)

    def rate(_, y):
        x, lam = y[:n], y[n : 2 * n]
        u = -np.linalg.solve(r, b.T @ lam) / 2
        return [*(a @ x + b @ u), *(-2 * q @ x - a.T @ lam), x @ q @ x + u @ r @ u]

    end = solve_ivp(rate, (0, duration), [*x0, *lam0, 0.0], **TIGHT).y[:, -1]
    assert np.abs(end[n : 2 * n]).max() < 1e-8
    assert cf.riccati_cost(a, b, q, r, duration, x0) == pytest.approx(end[-1], rel=1e-9)


MIN_ENERGY = _cases(4, 8, lambda g: (*(g.normal(size=4) * 5), 10 ** g.uniform(-1, 1)))


@pytest.mark.parametrize("x0, v0, xf, vf, duration", MIN_ENERGY)
def test_min_energy_control_reaches_the_ends_at_the_closed_form_cost(x0, v0, xf, vf, duration):
    alpha, beta = cf.min_energy_control(x0, v0, xf, vf, duration)

    def control(t):
        return alpha * (duration - t) + beta

    y = _simulate(_double_integrator(control), [x0, v0, 0, 0], duration)
    assert y[0] == pytest.approx(xf, abs=1e-9 * max(1, abs(xf)))
    assert y[1] == pytest.approx(vf, abs=1e-9 * max(1, abs(vf)))
    assert cf.min_energy_cost(x0, v0, xf, vf, duration) == pytest.approx(y[3], rel=1e-10)


def _bryson_denham_by_junction(limit: float) -> float:
    """min over the junction time tau of the symmetric piecewise-cubic form: the least-energy
    cubic from (0, 1) to (l, 0) in tau, x = l on [tau, 1/2], mirrored; x <= l enforced."""

    def cost(tau: float) -> float:
        alpha, beta = cf.min_energy_control(0.0, 1.0, limit, 0.0, tau)
        times = np.linspace(0, tau, 2001)
        # v(t) = 1 + int_0^t u, u = alpha (tau - s) + beta
        speed = 1 + alpha * (tau * times - times**2 / 2) + beta * times
        infeasible = max(0.0, -speed.min())  # v < 0 before tau means x overshoots l
        # 1/2 int u^2 over both halves = int u^2 over one half (the arc costs nothing).
        energy = quad(lambda s: (alpha * (tau - s) + beta) ** 2, 0, tau, epsabs=1e-14)[0]
        return energy + 1e6 * infeasible

    best = minimize_scalar(cost, bounds=(1e-3, 0.5), method="bounded", options={"xatol": 1e-12})
    return min(best.fun, cost(0.5))


@pytest.mark.parametrize("limit", [0.3, 0.24, 0.2, 0.17, 1 / 6, 0.15, 1 / 9, 0.05])
def test_bryson_denham_cost_matches_the_best_junction_time(limit):
    # x = t - t^2 peaks at 1/4: for l >= 1/4 the constraint is inactive.
    expected = 2.0 if limit >= 0.25 else _bryson_denham_by_junction(limit)
    assert cf.bryson_denham_cost(limit) == pytest.approx(expected, rel=1e-8)
    # J = v0^2 / T J1(l / (v0 T)): the scaling x = v0 T X(t / T).
    assert cf.bryson_denham_cost(limit * 6.0, 2.0, 3.0) == pytest.approx(
        4 / 3 * cf.bryson_denham_cost(limit), rel=1e-12
    )


MIN_FUEL = _cases(
    5, 8, lambda g: (10 ** g.uniform(-1, 1), 10 ** g.uniform(-1, 1), 10 ** g.uniform(0.02, 0.7))
)


@pytest.mark.parametrize("distance, umax, slack", MIN_FUEL)
def test_min_fuel_bang_off_bang_and_its_lower_bound(distance, umax, slack):
    duration = 2 * math.sqrt(distance / umax) * slack
    fuel = cf.min_fuel_cost(distance, umax, duration)
    burn = fuel / (2 * umax)

    def control(t):
        return umax if t < burn else (-umax if t > duration - burn else 0.0)

    y = _simulate(_double_integrator(control), [0, 0, 0, 0], duration, (burn, duration - burn))
    assert y[0] == pytest.approx(distance, rel=1e-10) and abs(y[1]) < 1e-10
    assert y[2] == pytest.approx(fuel, rel=1e-10)

    # A peak speed V covers at most V (T - V / umax) and costs at least 2 V: the least V.
    def reach(speed):
        return speed * (duration - speed / umax) - distance

    peak = brentq(reach, 0, umax * duration / 2, xtol=1e-15)
    assert 2 * peak == pytest.approx(fuel, rel=1e-10)


@pytest.mark.parametrize("x_final, y_final, gravity", [(1, 1, 9.81), (4, 0.8, 3), (0.3, 2, 20)])
def test_brachistochrone_cycloid_reaches_the_end_point(x_final, y_final, gravity):
    duration = brachistochrone_time(x_final, y_final, gravity)

    # x = R (phi - sin phi), y = R (1 - cos phi), phi = omega t: the end angle, then R.
    def shape(p):
        return (p - math.sin(p)) / (1 - math.cos(p)) - x_final / y_final

    angle = brentq(shape, 1e-6, 2 * math.pi - 1e-6, xtol=1e-15)
    omega = math.sqrt(gravity * (1 - math.cos(angle)) / y_final)

    def rate(t, y):
        theta = math.pi / 2 - omega * t / 2  # the path's angle below the horizontal
        return [y[2] * math.cos(theta), y[2] * math.sin(theta), gravity * math.sin(theta)]

    end = solve_ivp(rate, (0, duration), [0.0, 0.0, 0.0], **TIGHT).y[:, -1]
    assert end[0] == pytest.approx(x_final, rel=1e-9)
    assert end[1] == pytest.approx(y_final, rel=1e-9)


@pytest.mark.parametrize("delta, c, r", [(3.0, 1.0, 1.0), (-0.2, 5.0, 0.3), (40.0, 0.1, 7.0)])
def test_free_time_lq_is_the_least_of_the_fixed_time_costs(delta, c, r):
    duration, cost = cf.free_time_lq(delta, c, r)

    def total(horizon):  # for a fixed T, the least int r u^2 is r delta^2 / T (u constant)
        return c * horizon + r * delta**2 / horizon

    best = minimize_scalar(total, bounds=(1e-6, 1e4), method="bounded", options={"xatol": 1e-12})
    assert best.x == pytest.approx(duration, rel=1e-6)
    assert best.fun == pytest.approx(cost, rel=1e-10)


@pytest.mark.parametrize("accel, height, speed", [(100, 5, 45), (3, 20, 4), (50, 0.1, 30)])
def test_linear_tangent_law_reaches_the_targets(accel, height, speed):
    duration, p = cf.linear_tangent_time(accel, height, speed)

    def rate(t, y):
        u = math.atan(p * (1 - 2 * t / duration))
        return [y[2], y[3], accel * math.cos(u), accel * math.sin(u)]

    end = solve_ivp(rate, (0, duration), [0.0] * 4, **TIGHT).y[:, -1]
    assert end[1] == pytest.approx(height, rel=1e-9)
    assert end[2] == pytest.approx(speed, rel=1e-9) and abs(end[3]) < 1e-9 * speed


def test_linear_tangent_time_agrees_with_the_library_reference():
    # benchmarks/references/linear_tangent_steering.py: 0.554570878335 (CasADi, 16 digits).
    assert cf.linear_tangent_time(100.0, 5.0, 45.0)[0] == pytest.approx(0.554570878335, rel=1e-11)


ZERMELO = _cases(
    6,
    8,
    lambda g: (*(g.normal(size=2) * 10), 10 ** g.uniform(-1, 1), g.normal(size=2), g.uniform()),
)


@pytest.mark.parametrize("x0, y0, speed, direction, share", ZERMELO)
def test_zermelo_constant_heading_reaches_the_origin(x0, y0, speed, direction, share):
    current = 0.8 * speed * share * direction / np.linalg.norm(direction)
    duration, heading = cf.zermelo_time(x0, y0, speed, tuple(current))
    x = x0 + (speed * math.cos(heading) + current[0]) * duration
    y = y0 + (speed * math.sin(heading) + current[1]) * duration
    assert abs(x) < 1e-9 * max(1, abs(x0)) and abs(y) < 1e-9 * max(1, abs(y0))


@pytest.mark.parametrize("distance, energy", [(1.0, 1.5), (0.0111, 7.16e-5), (30.0, 2.0)])
def test_energy_limited_time_spends_exactly_the_budget(distance, energy):
    duration = energy_limited_time(energy, distance)
    alpha, beta = cf.min_energy_control(0, 0, distance, 0, duration)

    def control(t):
        return alpha * (duration - t) + beta

    y = _simulate(_double_integrator(control), [0, 0, 0, 0], duration)
    assert y[0] == pytest.approx(distance, rel=1e-10) and abs(y[1]) < 1e-10 * distance
    # Exactly the budget: in less time the least energy 12 d^2 / T^3 would exceed it.
    assert y[3] == pytest.approx(energy, rel=1e-10)


@pytest.mark.parametrize(
    "first, second, gains, duration, weight",
    [(1.0, 1.0, (1.0, 0.5), 3.0, 1.0), (-17.9, 1.56, (0.218, 1.28), 0.962, 0.225)],
)
def test_two_phase_cost_is_the_best_split(first, second, gains, duration, weight):
    cost, switch = cf.two_phase_cost(first, second, gains, duration, weight)

    def split(t1):  # each phase at its constant least-energy control
        one = first**2 / (gains[0] ** 2 * t1)
        return weight * (one + second**2 / (gains[1] ** 2 * (duration - t1)))

    best = minimize_scalar(
        split, bounds=(1e-9, duration - 1e-9), method="bounded", options={"xatol": 1e-13}
    )
    assert best.fun == pytest.approx(cost, rel=1e-9) and best.x == pytest.approx(switch, rel=1e-6)


@pytest.mark.parametrize(
    "a, b, q, r, duration, x0, xf",
    [(-1.0, 1.0, 1.0, 1.0, 3.0, 1.0, -2.0), (0.7, -2.0, 0.5, 3.0, 2.0, 4.0, 1.0)],
)
def test_fixed_end_lq_cost_matches_shooting(a, b, q, r, duration, x0, xf):
    # x' = a x - (b^2 / r) lam, lam' = -q x - a lam (u = -b lam / r): shoot lam(0) linearly.
    phi = expm(np.array([[a, -b * b / r], [-q, -a]]) * duration)
    lam0 = (xf - phi[0, 0] * x0) / phi[0, 1]

    def rate(_, y):
        u = -b * y[1] / r
        return [a * y[0] + b * u, -q * y[0] - a * y[1], 0.5 * (q * y[0] ** 2 + r * u * u)]

    end = solve_ivp(rate, (0, duration), [x0, lam0, 0.0], **TIGHT).y[:, -1]
    assert end[0] == pytest.approx(xf, abs=1e-8)
    assert cf.fixed_end_lq_cost(a, b, q, r, duration, x0, xf) == pytest.approx(end[2], rel=1e-9)


@pytest.mark.parametrize(
    "x0, xf, gain, duration", [(-1.0, 1.0, 2.0, 2.0), (-0.2, 5.0, 0.3, 4.0), (-8.0, 0.1, 3.0, 0.7)]
)
def test_kinked_decay_control_reaches_the_end_and_no_other_crossing_is_cheaper(
    x0, xf, gain, duration
):
    # u = a until x crosses zero at tc = -x0 / a, then a exp(k (t - tc)): integrated here with
    # max(x, 0) as written, and against every other constant-then-exponential control that
    # reaches xT (a shooting in the crossing time).
    cost, crossing = kinked_decay_cost(x0, xf, gain, duration)

    def simulate(a, tc):
        def rate(t, y):
            u = a if t < tc else a * math.exp(gain * (t - tc))
            return [u - gain * max(y[0], 0.0), u * u]

        return solve_ivp(rate, (0, duration), [x0, 0.0], **TIGHT, max_step=duration / 500).y[:, -1]

    end = simulate(-x0 / crossing, crossing)
    assert end[0] == pytest.approx(xf, abs=1e-7 * max(1, xf))
    assert end[1] == pytest.approx(cost, rel=1e-7)
    for tc in (0.9 * crossing, 0.5 * (crossing + duration)):  # another crossing: dearer
        # the exponential's amplitude that reaches xT from zero at tc
        b = xf * gain / math.sinh(gain * (duration - tc))
        other = (-x0 / tc) ** 2 * tc + b * b * math.expm1(2 * gain * (duration - tc)) / (2 * gain)
        assert other > cost


# --- the draws ---------------------------------------------------------------------------


def test_at_least_twelve_families_with_valid_records():
    assert len(FAMILIES) >= 12
    for instance in draw_many(3 * len(FAMILIES), seed=11):
        assert instance.features and instance.features <= FEATURES
        assert instance.reference.startswith("closed form: ")
        assert math.isfinite(instance.optimum) and instance.optimum > 0


def test_same_seed_same_instances():
    first, second = draw_many(40, seed=7), draw_many(40, seed=7)
    assert first == second
    assert [i.describe() for i in first] == [i.describe() for i in second]
    assert draw_many(10, seed=7) == first[:10]  # a longer run extends a shorter one
    assert draw_many(10, seed=8) != first[:10]


@pytest.mark.parametrize("family", list(FAMILIES))
def test_every_family_builds_on_the_mock_optimizer_in_any_units(family):
    for seed in range(4):
        instance = draw(family, seed)
        for variant in (instance, instance.scaled(-3), instance.scaled(3)):
            dop = variant.build(MockOptimizer)
            dop.optimize()  # the mock returns the guesses: every name and expression resolves
            assert dop.termination_status().name == "LOCALLY_SOLVED"
        units = {name: 10.0 ** (k - 1) for k, name in enumerate(instance.states)}
        instance.build(MockOptimizer, time_unit=100.0, units=units).optimize()


def test_units_rescale_the_optimum_by_the_time_unit_only():
    instance = draw("min_energy", 3)
    assert instance.scaled(2).optimum == pytest.approx(instance.optimum / 100, rel=1e-15)
    assert instance.with_units(units={"x": 1e3}).optimum == instance.optimum
    assert instance.scaled(2).scaled(-2).units.of("x") == pytest.approx(1.0)


# --- solved by interesso: the CI sample --------------------------------------------------

CI_SEED, CI_COUNT, WALL = 0, 5 * len(FAMILIES), 10.0
CI_SAMPLE = draw_many(CI_COUNT, seed=CI_SEED)
# The exact cases where judo certifies a wrong optimum today (issue 32), kept as they are.
KNOWN_FALSE: dict[str, str] = {}


def _marked(instance):
    reason = KNOWN_FALSE.get(instance.name)
    marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
    return pytest.param(instance, id=instance.name, marks=marks)


@pytest.mark.parametrize("instance", [_marked(i) for i in CI_SAMPLE])
def test_ci_sample_has_no_false_certificate_and_no_error(instance):
    row = solve_instance(instance, max_wall_time=WALL)
    assert row.verdict not in ("FALSE CERTIFICATE", "ERROR"), (instance.describe(), row)


# Certified wrong while boundary rows were held to IPOPT's absolute tolerance (issue 32): an
# energy budget of 7e-5 to 4e-4 violated by up to 6e-4 of itself, the objective 2e-5 to 2e-4
# low. Each row is now divided by its bound.
@pytest.mark.parametrize("seed", [53, 319, 403])
def test_small_integral_budgets_are_held_relative_to_themselves(seed):
    row = solve_instance(draw("energy_limited_min_time", seed), max_wall_time=WALL)
    assert row.verdict == "PASS", row
    assert row.error < 1e-7, row


# Certified wrong when an unguessed control started at the middle of its box (branch first7,
# reverted): theta in [-pi/2, pi] from pi/4 instead of 0 took IPOPT to a path of twice the
# cycloid's time (44.42 against 20.77, and 3.114 against 1.727), and the check agreed with it.
@pytest.mark.parametrize("seed", [667, 682])
def test_an_unguessed_brachistochrone_finds_the_cycloid(seed):
    row = solve_instance(draw("brachistochrone", seed), max_wall_time=WALL)
    assert row.verdict == "PASS", row


UNIT_SAMPLE = [
    i
    for i in CI_SAMPLE[1:15]
    if i.family in {"bang_bang_min_time", "lq_n_state", "bryson_denham", "brachistochrone"}
]


@pytest.mark.parametrize("exponent", [-3, 3])
@pytest.mark.parametrize("instance", UNIT_SAMPLE, ids=lambda i: i.name)
def test_units_change_no_verdict_and_scale_the_objective(instance, exponent):
    row = solve_instance(instance, max_wall_time=WALL)
    scaled = instance.scaled(exponent)
    scaled_row = solve_instance(scaled, max_wall_time=WALL)
    assert scaled_row.verdict == row.verdict == "PASS", (instance.describe(), scaled_row)
    # The same physical objective, within both runs' allowances (10 tolerances relative to
    # max(1, |J*|) in each run's units).
    allowance = sum(
        10 * i.tolerance * max(1.0, abs(i.optimum)) * i.units.time for i in (instance, scaled)
    )
    physical = (scaled_row.objective * scaled.units.time, row.objective * instance.units.time)
    assert abs(physical[0] - physical[1]) <= allowance


# Instances that passed in their own units and were certified wrong in others (found by
# `python -m judo.problems --random 100 --seed 0 --units`): certified wrong before the
# chattering remedy's effect counted in the accuracy (the two speed limits), and before the
# check on halved meshes (Bryson-Denham's state bound x <= l at 7e-6 in units 10^3, J 1.4e-3
# low on its first mesh; now 1e-8 off). Honest (or right) since.
FIXED_UNIT_FALSE = [
    ("speed_limited_min_time", 14, 1),
    ("speed_limited_min_time", 98, -2),
    ("bryson_denham", 75, 3),
]


@pytest.mark.parametrize(
    "family, seed, exponent",
    FIXED_UNIT_FALSE,
    ids=[f"{f}#{s}@10^{k}" for f, s, k in FIXED_UNIT_FALSE],
)
def test_formerly_false_certificates_in_other_units(family, seed, exponent):
    row = solve_instance(draw(family, seed).scaled(exponent), max_wall_time=WALL)
    assert row.verdict not in ("FALSE CERTIFICATE", "ERROR"), row


# Met in their own units and honestly not met in one other (`random_families.py 75 0 --units`,
# 17c4bcf): small states measured absolutely (`1 + max |x|`; the speed limits, Bryson-Denham,
# the kink), a speed limit's path constraint measured against 1, and a brachistochrone whose
# states had no guess and so no scale (IPOPT's NUMERICAL_ERROR after 4000 iterations).
UNIT_VERDICTS = [
    ("speed_limited_min_time", 0, 3),
    ("speed_limited_min_time", 30, 2),
    ("bryson_denham", 35, 1),
    ("brachistochrone", 52, -3),
]


@pytest.mark.parametrize(
    "family, seed, exponent",
    UNIT_VERDICTS,
    ids=[f"{f}#{s}@10^{k}" for f, s, k in UNIT_VERDICTS],
)
def test_met_in_their_own_units_and_in_others(family, seed, exponent):
    row = solve_instance(draw(family, seed).scaled(exponent), max_wall_time=3 * WALL)
    assert row.verdict == "PASS", row


def test_totals_table_counts_every_instance():
    start = time.perf_counter()
    outcomes = run(CI_SAMPLE[2:4], max_wall_time=WALL)
    table = format_totals(outcomes)
    assert "| all | 2 |" in table and time.perf_counter() - start < 60


def test_the_issue_case():
    instance = speed_limited_instance(1.0, 1.0, 0.6, 10.0, guess=Guess("none", 3.0))
    assert instance.optimum == pytest.approx(1 / 0.6 + 0.6, rel=1e-15)
    row = solve_instance(instance, max_wall_time=WALL)
    assert row.verdict != "FALSE CERTIFICATE", row
