"""The controller: the receding-horizon control of an LQ problem is the Riccati feedback, a
step builds nothing, a failed step falls back to the shifted last control and says so."""

from __future__ import annotations

import casadi
import numpy as np
import pytest

from judo import InvalidOption, ModelError, TerminationStatus, interesso
from judo.interesso.solving import receding
from judo.mpc import Controller, simulate
from tests.mpc import lq


@pytest.mark.parametrize("hold", ["start", "mean"])
def test_step_is_the_riccati_feedback(hold: str) -> None:
    # At the step's time, u = -K x; its mean over the first interval (0.2), -K M x.
    dop, v = lq.build()
    controller = Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]}, hold=hold)
    gain = lq.K if hold == "start" else lq.mean_gain(0.2)
    for k, state in enumerate([(1.0, 0.0), (0.7, -0.4), (-0.3, 0.9)]):
        control = controller.step(state, time=0.2 * k)
        assert control == pytest.approx(-gain @ np.array(state), abs=1e-6)
        assert controller.records[-1].status is TerminationStatus.LOCALLY_SOLVED
    assert not np.allclose(lq.mean_gain(0.2), lq.K, atol=1e-3)  # the two differ


def test_a_mapping_state_gives_the_same_control() -> None:
    dop, v = lq.build()
    controller = Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]}, hold="start")
    first = controller.step({v["v"]: -0.4, v["p"]: 0.7}, time=0.0)
    assert first == pytest.approx(-lq.K @ np.array([0.7, -0.4]), abs=1e-6)


def test_steps_build_nothing(monkeypatch: pytest.MonkeyPatch) -> None:
    dop, v = lq.build()
    controller = Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]})
    assert controller.builds == 2

    def refused(*args: object, **kwargs: object) -> None:
        raise AssertionError("a step built an NLP or a solver")

    monkeypatch.setattr(receding, "transcribe", refused)
    monkeypatch.setattr(casadi, "nlpsol", refused)
    state = np.array([1.0, 0.0])
    for k in range(6):
        state = 0.8 * state
        controller.step(state, time=0.2 * k)
    assert controller.builds == 2
    assert all(record.status.is_success for record in controller.records)


def test_warm_steps_take_fewer_iterations_than_the_cold_one() -> None:
    dop, v = lq.build(control_bound=0.5)  # the bound is active: an interior point has work
    controller = Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]})
    loop = simulate(controller, [1.0, 0.0], steps=6, sample_time=0.2)
    cold, *warm = [record.iterations for record in loop.records]
    assert max(warm) < cold
    assert np.all(np.abs(loop.controls) <= 0.5 + 1e-7)


def test_an_infeasible_step_falls_back_to_the_shifted_last_control() -> None:
    dop, v = lq.build(position_upper=5.0)
    controller = Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]}, hold="start")
    controller.step([1.0, 0.0], time=0.0)
    plan = controller.nlp.solve(controller.nlp.cold_start(), warm=False).iterate.z
    # The first plan's control at t = 0.2 (the second interval's start), read off its nodes.
    grid = controller.nlp.phase.grid
    expected = controller.nlp.phase.control_values(plan) @ grid.control_row(1, 0)
    control = controller.step([10.0, 0.0], time=0.2)  # above p <= 5: no feasible plan
    record = controller.records[-1]
    assert record.fallback and not record.status.is_success
    assert control == pytest.approx(expected, abs=1e-6)
    recovered = controller.step([1.0, 0.0], time=0.4)  # the loop goes on
    assert not controller.records[-1].fallback
    assert recovered == pytest.approx(-lq.K @ np.array([1.0, 0.0]), abs=1e-6)


def test_a_time_limit_falls_back_without_raising() -> None:
    dop, v = lq.build()
    controller = Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]}, time_limit=1e-9)
    for k in range(3):
        controller.step([1.0, 0.0], time=0.2 * k)
    assert [r.status for r in controller.records] == [TerminationStatus.TIME_LIMIT] * 3
    assert all(r.fallback for r in controller.records)
    assert "fallback" in str(controller.records[0])


def test_a_state_not_finite_falls_back() -> None:
    dop, v = lq.build()
    controller = Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]})
    controller.step([1.0, 0.0], time=0.0)
    controller.step([np.nan, 0.0], time=0.2)
    record = controller.records[-1]
    assert record.fallback and record.status is TerminationStatus.OPTIMIZE_NOT_CALLED
    assert "not finite" in record.message


def test_real_time_iterations_stop_at_their_limit_and_still_control() -> None:
    dop, v = lq.build()
    controller = Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]}, iterations=2)
    state = np.array([1.0, 0.0])
    for k in range(15):
        controller.step(state, time=0.2 * k)
        state = 0.9 * state
    assert not any(r.fallback for r in controller.records[1:])
    assert all(r.iterations <= 2 for r in controller.records)


def test_bad_arguments_name_the_fix() -> None:
    dop, v = lq.build()
    with pytest.raises(ModelError, match="not a state of this model"):
        Controller(dop, {v["u"]: v["p0"]})
    with pytest.raises(ModelError, match="must be a parameter"):
        Controller(dop, {v["p"]: v["v"]})
    with pytest.raises(InvalidOption, match="iterations"):
        Controller(dop, {v["p"]: v["p0"]}, iterations=0)
    with pytest.raises(InvalidOption, match="'mean' or 'start'"):
        Controller(dop, {v["p"]: v["p0"]}, hold="end")
    controller = Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]})
    with pytest.raises(ModelError, match="2 measured states"):
        controller.step([1.0], time=0.0)


def test_a_model_of_its_phase_time_is_refused() -> None:
    dop, v = lq.build()
    t = dop.phases()[0]
    dop.constraint(v["v"] <= 10 + t)  # a path constraint of the time
    with pytest.raises(ModelError, match="time-invariant"):
        Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]})


SQP = {
    "qpsol": "qrqp",
    "qpsol_options": {"print_iter": False, "print_header": False, "error_on_fail": False},
    "print_header": False,
    "print_iteration": False,
    "print_status": False,
    "print_time": False,
}


def test_one_sqp_iteration_a_step_is_exact_on_an_lq_problem() -> None:
    # A QP is solved by one SQP step from any point: the real-time iterations' closed loop
    # is the sampled Riccati loop.
    dop, v = lq.build()
    dop.optimizer = interesso.Optimizer(
        intervals=10, tolerance=None, solver="sqpmethod", solver_options=SQP
    )
    controller = Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]}, iterations=1)
    loop = simulate(controller, [1.0, -0.5], steps=8)
    expected = lq.sampled_closed_loop(np.array([1.0, -0.5]), 0.2, 8, lq.mean_gain(0.2))
    assert loop.states == pytest.approx(expected, abs=1e-6)
    assert all(record.iterations <= 1 for record in loop.records[1:])
    assert loop.fallbacks == 0


def test_a_step_on_a_changed_model_is_refused() -> None:
    dop, v = lq.build()
    controller = Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]})
    controller.step([1.0, 0.0], time=0.0)
    dop.set_value(v["p0"], 3.0)  # a parameter's value may change
    controller.step([1.0, 0.0], time=0.2)
    dop.constraint(v["u"] <= 0.1)
    with pytest.raises(ModelError, match="make a new Controller"):
        controller.step([1.0, 0.0], time=0.4)


def test_another_parameter_set_between_steps_is_used() -> None:
    # A target position: the feedback is -K (x - (target, 0)).
    dop, v = lq.build()
    controller = Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]}, hold="start")
    controller.step([1.0, 0.0], time=0.0)
    dop.set_value(v["target"], 0.5)
    control = controller.step([1.0, 0.0], time=0.2)
    assert control == pytest.approx(-lq.K @ np.array([0.5, 0.0]), abs=1e-6)
