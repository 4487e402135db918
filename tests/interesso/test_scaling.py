"""The NLP's scaling rule: a scale from the guess, from a bound only when it is near the guess;
free times started inside their bounds; loose bounds solve like tight ones
(benchmarks/scaling.py measures more)."""

import math

import numpy as np
import pytest

from judo import DynModel, TerminationStatus, cos, derivative, final, initial, integral, sin
from judo.interesso import Optimizer
from judo.interesso.transcription.starts import (
    NEAR,
    magnitude,
    phase_time_guess,
    time_scale,
    variable_scale,
)
from judo.interface.problem import PhaseData, VariableData
from judo.interface.sets import EqualTo, GreaterThan, Interval, LessThan

TIMES = np.array([0.0, 1.0, 2.0])


def variable(start=None, lower=-math.inf, upper=math.inf) -> VariableData:
    return VariableData(0, "u", phase=0, lower=lower, upper=upper, start=start)


@pytest.mark.parametrize(
    "data, expected",
    [
        (variable(start=5.0, lower=-1e3, upper=1e3), 5.0),  # loose bounds: the guess
        (variable(start=5.0, lower=-10.0, upper=10.0), 10.0),  # a near bound raises it
        (variable(start=lambda t: 1.0 + t, upper=1e6), 3.0),  # the guess's largest size
        (variable(lower=-1e3, upper=1e3), 1e3),  # no guess: the bounds
        (variable(lower=1e-200), 1.0),  # one tiny bound says nothing
        (variable(upper=250.0), 250.0),
        (variable(start=0.0, lower=-2.0, upper=2.0), 2.0),  # a zero guess is no magnitude
        (variable(), 1.0),
    ],
)
def test_variable_scale_is_the_guess_unless_a_bound_is_near(
    data: VariableData, expected: float
) -> None:
    assert variable_scale(data, TIMES, (0.0, 2.0)) == pytest.approx(expected)


def test_near_is_a_factor_of_the_guess() -> None:
    assert magnitude(1.0, (-NEAR, NEAR)) == NEAR
    assert magnitude(1.0, (-1.01 * NEAR, 1.01 * NEAR)) == 1.0


def test_free_time_scale_is_its_guess_and_at_least_the_duration() -> None:
    assert time_scale(3.0, (0.0, 1e6), (0.0, 3.0)) == 3.0  # not the loose bound
    assert time_scale(3.0, (0.0, 5.0), (0.0, 3.0)) == 5.0  # a near bound
    assert time_scale(0.0, (-1.0, 1.0), (0.0, 100.0)) == 100.0  # a free start of a long phase


@pytest.mark.parametrize(
    "final_time",
    [
        LessThan(2500.0),
        Interval(0.1, 50.0),
        Interval(2.0, 4.0),
        Interval(1.0, 1e6),
        GreaterThan(3.0),
    ],
)
def test_free_final_time_default_guess_is_inside_its_bounds(final_time) -> None:  # noqa: ANN001
    t0, tf = phase_time_guess(PhaseData(0, "t", initial_time=EqualTo(0.0), final_time=final_time))
    lower, upper = final_time.bounds()
    assert t0 == 0.0 and max(lower, t0) <= tf <= upper
    if math.isfinite(upper):
        assert tf < upper  # not on the far bound
    if math.isfinite(upper) and lower > 0:
        assert lower < tf


def double_integrator(upper: float, control: float = 1.0) -> DynModel:
    """Rest to rest in least time, tf guessed 3 (optimum 2)."""
    dop = DynModel(Optimizer(tolerance=None))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= upper)
    x, v = dop.variable("x", defined_on=t), dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-control, upper=control)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for condition in (initial(x) == 0, initial(v) == 0, final(x) == 1, final(v) == 0):
        dop.constraint(condition)
    dop.objective("min", final(t))
    dop.warmstart(final(t), 3.0)
    dop.optimize()
    return dop


def zermelo(upper: float) -> DynModel:
    """A boat crosses a river against a current 2 y (1 - y), heading unbounded, tf guessed 5."""
    dop = DynModel(Optimizer(tolerance=None))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) >= 0.1)
    dop.constraint(final(t) <= upper)
    x, y = dop.variable("x", defined_on=t), dop.variable("y", defined_on=t)
    heading = dop.variable("theta", defined_on=t)
    dop.constraint(derivative(x) == cos(heading) + 2 * y * (1 - y))
    dop.constraint(derivative(y) == sin(heading))
    for condition in (initial(x) == 0, initial(y) == 0, final(x) == 0, final(y) == 1):
        dop.constraint(condition)
    dop.objective("min", final(t))
    dop.warmstart(final(t), 5.0)
    dop.optimize()
    return dop


def bryson_denham(bound: float) -> DynModel:
    """Bryson-Denham (J* = 4) with a control guess of 2 and |u| <= bound (inactive)."""
    dop = DynModel(Optimizer(tolerance=None))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t, upper=1 / 9)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-bound, upper=bound, start=2.0)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for condition in (initial(x) == 0, initial(v) == 1, final(x) == 0, final(v) == -1):
        dop.constraint(condition)
    dop.objective("min", integral(0.5 * u**2))
    dop.optimize()
    return dop


@pytest.mark.parametrize(
    "build, tight, loose",
    [
        # Observed: 17 and 17 iterations, tf 2.00000019 both (the old rule, scaling by the
        # bound: 16 and 31, the loose one stopping at tf 2.00198).
        (double_integrator, 10.0, 1e6),
        # Observed: 31 and 29 (old rule: 15 and 44).
        (zermelo, 50.0, 1e6),
        # Observed: 18 and 15 (old rule: 17 and 13).
        (bryson_denham, 10.0, 1e3),
    ],
)
def test_a_loose_bound_solves_like_a_tight_one(build, tight: float, loose: float) -> None:  # noqa: ANN001
    first, second = build(tight), build(loose)
    counts = [model.summary().iterations for model in (first, second)]
    assert max(counts) <= 1.5 * min(counts), counts
    assert abs(first.objective_value() - second.objective_value()) < 1e-7


def test_a_loose_bound_on_a_free_time_keeps_its_digits() -> None:
    # The tracker's report: tf <= 1e6 left the objective 5.9e-4 off; observed now 1.9e-7
    # above the optimum 2 with either bound (the discretisation's own error).
    assert abs(double_integrator(1e6).objective_value() - 2.0) < 1e-6


def heat_equation(points: object, states: int = 20) -> DynModel:
    """Boundary control of the 1-D heat equation by lines (eigenvalues to -4 (n + 1)^2 = -1764),
    min int (tracking error^2 + 1e-3 u^2): a convex QP, one Newton step for a sound NLP."""
    dop = DynModel(
        Optimizer(tolerance=None, intervals=10, points=points, solver_options={"max_iter": 100})
    )
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = [dop.variable(f"x{i}", defined_on=t) for i in range(states)]
    u = dop.variable("u", defined_on=t)
    dz = 1.0 / (states + 1)
    for i in range(states):
        left = u if i == 0 else x[i - 1]
        right = 0 if i == states - 1 else x[i + 1]
        dop.constraint(derivative(x[i]) == (left - 2 * x[i] + right) / dz**2)
        dop.constraint(initial(x[i]) == 0)
    target = [0.5 * math.sin(math.pi * (i + 1) * dz) for i in range(states)]
    tracking = sum((x[i] - target[i]) ** 2 for i in range(states)) * dz
    dop.objective("min", integral(tracking + 1e-3 * u**2))
    dop.optimize()
    return dop


def test_a_stiff_problem_is_one_newton_step_on_gauss_points() -> None:
    # Observed: 1 iteration, J = 0.0496580 (Lobatto: also 1).
    from judo.interesso.points import Gauss

    dop = heat_equation(Gauss(4))
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert dop.summary().iterations <= 2


def test_a_stiff_problem_is_one_newton_step_on_the_default_points() -> None:
    # The default RadauIIA collocates at each interval's right end: L-stable. Observed: 1
    # iteration, as on Gauss points.
    dop = heat_equation(None)
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert dop.summary().iterations <= 2


@pytest.mark.xfail(
    strict=True,
    reason=(
        "judo's Radau collocates at each interval's left end: its growth factor on x' = lambda x "
        "is unbounded as h lambda -> -inf (R(-176) ~ 40 at degree 4), so the fast modes make the "
        "defect Jacobian numerically singular; no scaling helps (benchmarks/README.md, scaling.py "
        "--diagnose). Observed: 13 iterations, ALMOST_LOCALLY_SOLVED at J = 0.05281."
    ),
)
def test_a_stiff_problem_is_one_newton_step_on_left_radau_points() -> None:
    from judo.interesso.points import Radau

    dop = heat_equation(Radau(4))
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert dop.summary().iterations <= 2
