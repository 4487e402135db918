"""The receding-horizon NLP: ``initial(x) == p`` of a parameter is the bounds of x's first
node (no row), whose multiplier is the objective's sensitivity; the expanded and the MX graphs
give the same plan; a measured state outside its bounds is INFEASIBLE without a solve."""

from __future__ import annotations

import numpy as np
import pytest

from judo import DynModel, TerminationStatus, derivative, final, initial, integral, interesso
from judo.interesso.solving.receding import FixedMeshNLP
from tests.mpc import lq


def _transfer(reverse: bool = False, upper: float = np.inf) -> tuple[DynModel, dict]:
    """x' = u, x(0) = p, x(1) = 0, min the integral of u^2: u = -p, J* = p^2, dJ*/dp = 2p."""
    dop = DynModel(interesso.Optimizer(intervals=4, tolerance=None))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    p = dop.parameter("p", 1.5)
    x, u = dop.variable("x", defined_on=t, upper=upper), dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == u)
    dop.constraint(p == initial(x) if reverse else initial(x) == p)
    dop.constraint(final(x) == 0)
    dop.objective("min", integral(u**2))
    return dop, {"p": p, "x": x}


@pytest.mark.parametrize("reverse", [False, True])
def test_an_initial_state_of_a_parameter_is_a_bound_whose_multiplier_is_dJ_dp(
    reverse: bool,
) -> None:
    dop, v = _transfer(reverse)
    nlp = FixedMeshNLP(dop.optimizer, dop.problem)
    (pin,) = nlp.pins
    assert pin.state == "x"
    assert nlp.cold_start().lam_g.size == nlp.nlp.g.numel() - 1  # the row is gone
    solved = nlp.solve(nlp.cold_start(), warm=False)
    assert solved.status is TerminationStatus.LOCALLY_SOLVED
    assert solved.objective == pytest.approx(1.5**2, rel=1e-8)
    assert nlp.phase.state_values(solved.iterate.z)[0, 0] == pytest.approx(1.5, abs=1e-12)
    # The bound's multiplier, in the model's units, is -dJ*/dp (CasADi's sign: f + lam_x x).
    assert -solved.iterate.lam_x[pin.column] / pin.scale == pytest.approx(2 * 1.5, rel=1e-6)


def test_the_expanded_and_the_mx_graphs_give_the_same_plan() -> None:
    dop, v = lq.build(control_bound=0.5)
    dop.set_value(v["p0"], 1.0)
    plans = []
    for expand in (True, False):
        nlp = FixedMeshNLP(dop.optimizer, dop.problem, expand=expand)
        assert len(nlp.pins) == 2
        solved = nlp.solve(nlp.cold_start(), warm=False)
        assert solved.status is TerminationStatus.LOCALLY_SOLVED
        plans.append(solved.iterate.z)
    assert plans[0] == pytest.approx(plans[1], abs=1e-7)


def test_a_measured_state_outside_its_bounds_is_infeasible_without_a_solve() -> None:
    dop, v = _transfer(upper=2.0)
    nlp = FixedMeshNLP(dop.optimizer, dop.problem)
    dop.set_value(v["p"], 2.5)
    refused = nlp.solve(nlp.cold_start(), warm=False)
    assert refused.status is TerminationStatus.INFEASIBLE and refused.iterations == 0
    assert "initial(x) == 2.5 is outside x's bounds [-inf, 2]" in refused.message
    dop.set_value(v["p"], 2.0)  # on the bound: a plan starts there
    assert nlp.solve(nlp.cold_start(), warm=False).objective == pytest.approx(4.0, rel=1e-8)


def test_the_plant_rates_are_the_model_s_dynamics_call_after_call() -> None:
    # The double integrator: (p, v)' = (v, u); each call's array is its own.
    dop, v = lq.build()
    nlp = FixedMeshNLP(dop.optimizer, dop.problem)
    rates = nlp.rates(nlp.cold_start().z)
    first = rates(0.0, np.array([1.0, -2.0]), np.array([0.5]))
    second = rates(0.3, np.array([4.0, 3.0]), np.array([-7.0]))
    assert first.tolist() == [-2.0, 0.5] and second.tolist() == [3.0, -7.0]
