"""``dop.dual(p)`` of a parameter is dJ*/dp, against closed forms and finite differences of
re-solves (the references are derived by hand in ``problems.py``, never judo's output)."""

from __future__ import annotations

import math

import pytest

from judo import DynModel, derivative, final, initial, integral, interesso
from judo.interface.errors import ModelError, OptimizeNotCalled, UnsupportedError
from tests.examples.test_seed_examples import load
from tests.sensitivity import problems

FIXED = {"tolerance": None, "intervals": 10, "solver_options": {"tol": 1e-12}}


@pytest.mark.parametrize("p", [3.0, -1.5])
def test_the_integrators_dual_is_2p(p: float) -> None:
    dop, v = problems.integrator(p)
    dop.optimize()
    assert dop.objective_value() == pytest.approx(p**2, rel=1e-9)
    assert dop.dual(v["p"]) == pytest.approx(2 * p, rel=1e-7)


def test_a_maximums_dual_is_the_maximums_derivative() -> None:
    dop, v = problems.integrator(2.0, sense="max")  # J* = -p^2
    dop.optimize()
    assert dop.objective_value() == pytest.approx(-4.0, rel=1e-9)
    assert dop.dual(v["p"]) == pytest.approx(-4.0, rel=1e-7)


def test_a_parameter_the_problem_does_not_use_has_dual_zero() -> None:
    dop, v = problems.integrator(2.0)
    dop.optimize()
    assert dop.dual(v["unused"]) == 0.0


@pytest.mark.parametrize("p", [0.5, -1.0])
def test_the_lq_dual_against_the_riccati_closed_form(p: float) -> None:
    dop, v = problems.lq(p)
    dop.optimize()
    value = problems.lq_optimum(p)[0].real
    slope = problems.complex_step(lambda q: problems.lq_optimum(q)[0], p)
    assert dop.objective_value() == pytest.approx(value, rel=1e-8)
    assert dop.dual(v["a"]) == pytest.approx(slope, rel=1e-5)


def test_the_lq_dual_against_central_differences_on_a_fixed_mesh() -> None:
    p, step = 0.5, 1e-4
    dop, v = problems.lq(p, **FIXED)
    dop.optimize()
    ends = []
    for q in (p - step, p + step):
        other, _ = problems.lq(q, **FIXED)
        other.optimize()
        ends.append(other.objective_value())
    difference = (ends[1] - ends[0]) / (2 * step)
    # The central difference's own error: step^2 / 6 |J'''| (J''' of order 1 here) and the
    # solves' 1e-12 over the step.
    assert dop.dual(v["a"]) == pytest.approx(difference, abs=1e-8)


@pytest.mark.parametrize("p", [2.0, 0.5])
def test_the_minimum_times_dual_in_its_control_bound(p: float) -> None:
    dop, v = problems.minimum_time(p)  # tf* = 2 sqrt(d / p)
    dop.optimize()
    assert dop.objective_value() == pytest.approx(2 / math.sqrt(p), rel=1e-7)
    assert dop.dual(v["limit"]) == pytest.approx(-(p**-1.5), rel=1e-5)


def test_a_linkage_parameters_dual_in_two_phases() -> None:
    p = 0.4
    dop, v = problems.two_phases(p)  # J* = (1 + p)^2 / 2
    dop.optimize()
    assert dop.objective_value() == pytest.approx((1 + p) ** 2 / 2, rel=1e-8)
    assert dop.dual(v["jump"]) == pytest.approx(1 + p, rel=1e-7)


@pytest.mark.slow
def test_the_shuttles_crossrange_against_its_initial_altitude() -> None:
    space_shuttle = load("space_shuttle")
    dop, v = space_shuttle.build(altitude_parameter=True)
    dop.optimize()
    dual = dop.dual(v["h0"])
    mesh = dop.summary().mesh
    step, ends = 200.0, []
    for h0 in (2.6e5 - step, 2.6e5 + step):
        dop.set_value(v["h0"], h0)
        dop.optimize()
        assert dop.summary().mesh == mesh  # the same mesh, so the same NLP
        ends.append(dop.objective_value())
    difference = (ends[1] - ends[0]) / (2 * step)
    # Measured: the dual 8.0327563e-8 rad/ft, the difference 8.0327412e-8 (1.9e-6 apart).
    assert dual == pytest.approx(difference, rel=1e-5)


def test_a_variable_that_is_optimised_has_no_dual_here() -> None:
    dop, v = problems.integrator(2.0)
    k = dop.variable("k", lower=0, upper=1)
    dop.optimize()
    with pytest.raises(ModelError, match="not a parameter"):
        dop.dual(k)


def test_a_parameter_of_another_model_is_refused() -> None:
    dop, _ = problems.integrator(2.0)
    _, other = problems.integrator(2.0)
    dop.optimize()
    with pytest.raises(ModelError, match="a parameter of this model"):
        dop.dual(other["p"])


def test_the_dual_before_a_solve_says_to_optimize() -> None:
    dop, v = problems.integrator(2.0)
    with pytest.raises(OptimizeNotCalled):
        dop.dual(v["p"])


def test_a_feasibility_solve_has_no_parameter_duals() -> None:
    dop = DynModel(interesso.Optimizer(method=interesso.IntegratedResiduals("feasibility")))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t)
    p = dop.parameter("p", 2.0)
    dop.constraint(derivative(x) == -x)
    dop.constraint(initial(x) == p)
    dop.objective("min", integral(x**2))
    dop.optimize()
    with pytest.raises(UnsupportedError, match="Collocation"):
        dop.dual(p)


def test_a_failed_solve_has_no_parameter_duals() -> None:
    dop, v = problems.integrator(2.0)
    dop.constraint(v["u"] >= 0)  # x(0) = 2 and x(1) = 0 with x' = u >= 0: infeasible
    dop.optimize()
    status = dop.termination_status().name
    assert status == "LOCALLY_INFEASIBLE"
    with pytest.raises(UnsupportedError, match=status):
        dop.dual(v["p"])
    with pytest.raises(UnsupportedError, match=status):
        dop.sensitivity(v["x"], v["p"])
