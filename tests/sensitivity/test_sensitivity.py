"""``dop.sensitivity(x, p)``: the solution's derivative from the KKT system, against closed
forms and central differences of re-solves on the same mesh."""

from __future__ import annotations

import math

import numpy as np
import pytest

from judo import final, initial, interesso
from judo.interface.errors import ModelError, UnsupportedError
from judo.model.vectors import ArrayTrajectory
from tests.examples.test_seed_examples import load
from tests.sensitivity import problems

FIXED = {"tolerance": None, "intervals": 10, "solver_options": {"tol": 1e-12}}


def test_the_integrators_states_and_controls_move_as_in_closed_form() -> None:
    dop, v = problems.integrator(3.0)  # x* = p (1 - t), u* = -p
    dop.optimize()
    times = np.linspace(0, 1, 7)
    assert dop.sensitivity(v["x"], v["p"])(times) == pytest.approx(1 - times, abs=1e-9)
    assert dop.sensitivity(v["u"], v["p"])(times) == pytest.approx(-np.ones(7), abs=1e-9)
    assert dop.value_sensitivity(initial(v["x"]), v["p"]) == pytest.approx(1.0, abs=1e-9)
    assert dop.value_sensitivity(final(v["x"]), v["p"]) == pytest.approx(0.0, abs=1e-9)
    assert dop.value_sensitivity(v["p"], v["p"]) == 1.0
    assert dop.value_sensitivity(v["unused"], v["p"]) == 0.0
    assert dop.value_sensitivity(final(v["t"]), v["p"]) == 0.0


@pytest.mark.parametrize("p", [0.5, -1.0])
def test_the_lq_trajectories_against_the_closed_forms_derivative(p: float) -> None:
    dop, v = problems.lq(p)
    dop.optimize()
    times = np.linspace(0, 1, 11)
    state = problems.complex_step(lambda q: problems.lq_optimum(q, times)[1], p)
    control = problems.complex_step(lambda q: problems.lq_optimum(q, times)[2], p)
    # The solve's own accuracy (tolerance 1e-6) bounds how close the discrete problem's
    # derivative is to the continuous one's.
    assert dop.sensitivity(v["x"], v["a"])(times) == pytest.approx(state, abs=1e-6)
    assert dop.sensitivity(v["u"], v["a"])(times) == pytest.approx(control, abs=1e-6)


def test_the_lq_trajectories_against_central_differences_on_a_fixed_mesh() -> None:
    p, step = 0.5, 1e-4
    dop, v = problems.lq(p, **FIXED)
    dop.optimize()
    times = np.linspace(0, 1, 13)
    ends = []
    for q in (p - step, p + step):
        other, w = problems.lq(q, **FIXED)
        other.optimize()
        ends.append((other.dyn_value(w["x"])(times), other.dyn_value(w["u"])(times)))
    for k, name in enumerate(("x", "u")):
        difference = (ends[1][k] - ends[0][k]) / (2 * step)
        # Within the central difference's own error (step^2 times a third derivative of
        # order one, and 1e-12 / step from the solves).
        assert dop.sensitivity(v[name], v["a"])(times) == pytest.approx(difference, abs=1e-7)


def test_a_loose_solve_is_differentiated_at_the_nlps_own_solution() -> None:
    # IPOPT at tol 1e-4 stops at its barrier problem's solution, which the inactive bounds'
    # multipliers hold off the NLP's; the derivative taken there was 8e-5 off (measured),
    # and is taken at the NLP's solution polished from it (judo.interesso.sensitivity.polish).
    p, step, loose = 0.5, 1e-4, {**FIXED, "solver_options": {"tol": 1e-4}}
    dop, v = problems.bounded_lq(p, **loose)
    dop.optimize()
    times = np.linspace(0, 1, 13)
    ends = []
    for q in (p - step, p + step):
        other, w = problems.bounded_lq(q, **FIXED)  # the references: solves to tol 1e-12
        other.optimize()
        ends.append((other.dyn_value(w["x"])(times), other.dyn_value(w["u"])(times)))
    for k, name in enumerate(("x", "u")):
        difference = (ends[1][k] - ends[0][k]) / (2 * step)
        # Measured: within 7.4e-10, the central difference's own error (step^2).
        assert dop.sensitivity(v[name], v["a"])(times) == pytest.approx(difference, abs=1e-8)


def test_an_active_control_bound_moves_the_arcs_and_the_final_time() -> None:
    p = 2.0
    dop, v = problems.minimum_time(p)  # u* = p then -p, switching at tf/2 = 1 / sqrt(p)
    dop.optimize()
    limit = v["limit"]
    assert dop.value_sensitivity(final(v["t"]), limit) == pytest.approx(-(p**-1.5), rel=1e-6)
    switch = 1 / math.sqrt(p)
    before = np.linspace(0, 0.9 * switch, 8)
    after = np.linspace(1.1 * switch, 1.9 * switch, 8)
    # On the arcs, the control rides its bound: du/dp = +1, then -1 at a fixed time (to
    # 2e-6 in the interval beside the switch, whose nodes IPOPT left 1.5e-5 off the bound).
    assert dop.sensitivity(v["u"], limit)(before) == pytest.approx(np.ones(8), abs=1e-5)
    assert dop.sensitivity(v["u"], limit)(after) == pytest.approx(-np.ones(8), abs=1e-5)
    # x* = p t^2 / 2 before the switch; after it, x* = d - p (tf - t)^2 / 2, so
    # dx*/dp = -(tf - t)^2 / 2 - p (tf - t) dtf/dp.
    tf, dtf = 2 / math.sqrt(p), -(p**-1.5)
    moved = -((tf - after) ** 2) / 2 - p * (tf - after) * dtf
    assert dop.sensitivity(v["x"], limit)(before) == pytest.approx(before**2 / 2, abs=1e-6)
    assert dop.sensitivity(v["x"], limit)(after) == pytest.approx(moved, abs=1e-6)
    # The end conditions hold: the final values do not move.
    assert dop.value_sensitivity(final(v["x"]), limit) == pytest.approx(0.0, abs=1e-9)
    assert dop.value_sensitivity(final(v["v"]), limit) == pytest.approx(0.0, abs=1e-9)


def test_two_phases_move_together() -> None:
    p = 0.4
    dop, v = problems.two_phases(p)  # u* = -(1 + p) / 2; x1* = 1 - (1 + p) t / 2
    dop.optimize()
    jump = v["jump"]
    assert dop.sensitivity(v["u1"], jump)(0.5) == pytest.approx(-0.5, abs=1e-8)
    assert dop.sensitivity(v["u2"], jump)(1.5) == pytest.approx(-0.5, abs=1e-8)
    assert dop.sensitivity(v["x1"], jump)(0.5) == pytest.approx(-0.25, abs=1e-8)
    assert dop.value_sensitivity(final(v["x1"]), jump) == pytest.approx(-0.5, abs=1e-8)
    assert dop.value_sensitivity(initial(v["x2"]), jump) == pytest.approx(0.5, abs=1e-8)


def test_an_array_of_variables_gives_an_array() -> None:
    dop, v = problems.integrator(3.0)
    dop.optimize()
    both = dop.sensitivity(np.array([v["x"], v["u"]]), v["p"])
    assert isinstance(both, ArrayTrajectory)
    assert both(0.5) == pytest.approx([0.5, -1.0], abs=1e-9)
    ends = dop.value_sensitivity(np.array([initial(v["x"]), final(v["x"])]), v["p"])
    assert ends == pytest.approx([1.0, 0.0], abs=1e-9)


@pytest.mark.slow
def test_the_shuttles_trajectory_against_central_differences() -> None:
    space_shuttle = load("space_shuttle")
    dop, v = space_shuttle.build(altitude_parameter=True)
    dop.optimize()
    h0 = v["h0"]
    # At the intervals' midpoints: the controls are discontinuous at the mesh boundaries,
    # which move with the final time, so a difference across one measures the jump.
    edges = dop.dyn_value(v["alpha"]).edges
    times = (edges[:-1] + edges[1:]) / 2
    names = ("h", "theta", "v", "gamma", "psi", "alpha", "beta")
    sensitivity = {name: dop.sensitivity(v[name], h0)(times) for name in names}
    sensitivity["theta(tf)"] = dop.value_sensitivity(final(v["theta"]), h0)
    sensitivity["tf"] = dop.value_sensitivity(final(v["t"]), h0)
    # The dual is IPOPT's multiplier at its own point (tol 1e-8): 2.7e-6 off (measured).
    assert sensitivity["theta(tf)"] == pytest.approx(dop.dual(h0), rel=1e-5)
    problems.exact_solves(dop)  # the references: re-solves on this mesh, to IPOPT's tol 1e-13

    def solved(value: float) -> dict[str, np.ndarray]:
        dop.set_value(h0, value)
        dop.optimize()
        values = {name: dop.dyn_value(v[name])(times) for name in names}
        values["theta(tf)"] = np.array(dop.value(final(v["theta"])))
        values["tf"] = np.array(dop.phase_final(v["t"]))
        return values

    def central(step: float) -> dict[str, np.ndarray]:
        low, high = solved(2.6e5 - step), solved(2.6e5 + step)
        return {name: (high[name] - low[name]) / (2 * step) for name in names + ("theta(tf)", "tf")}

    # Richardson's extrapolation of two central differences (error step^4): the one of
    # 100 ft alone is off by its step^2 term, up to 1e-5 of gamma's largest (measured).
    near, far = central(100.0), central(200.0)
    for name, derivative in sensitivity.items():
        reference = (4 * near[name] - far[name]) / 3
        scale = float(np.max(np.abs(reference)))
        # Measured: within 4.5e-9 of each state's largest, 3.5e-7 of beta's (at the last
        # interval, where the objective hardly depends on it; 3.5e-2 before the solver's
        # point was polished into the NLP's solution, judo.interesso.sensitivity.polish).
        assert derivative == pytest.approx(reference, abs=1e-5 * scale), name


def test_an_expression_is_refused_with_the_chain_rule_named() -> None:
    dop, v = problems.integrator(3.0)
    dop.optimize()
    with pytest.raises(ModelError, match="chain rule"):
        dop.sensitivity(v["x"] + v["u"], v["p"])


def test_a_number_and_a_trajectory_are_read_by_their_own_methods() -> None:
    dop, v = problems.integrator(3.0)
    dop.optimize()
    with pytest.raises(ModelError, match="value_sensitivity"):
        dop.sensitivity(final(v["x"]), v["p"])
    with pytest.raises(ModelError, match="value_sensitivity"):
        dop.sensitivity(v["p"], v["p"])
    with pytest.raises(ModelError, match="function of time"):
        dop.value_sensitivity(v["x"], v["p"])
    with pytest.raises(ModelError, match="chain rule"):
        dop.value_sensitivity(final(v["x"]) * 2, v["p"])


def test_a_variable_is_not_a_parameter_to_differentiate_by() -> None:
    dop, v = problems.integrator(3.0)
    dop.optimize()
    with pytest.raises(ModelError, match="not a parameter"):
        dop.sensitivity(v["x"], v["u"])


def test_a_singular_kkt_matrix_is_an_error_that_says_so() -> None:
    from judo import DynModel, derivative, integral, interesso

    dop = DynModel(interesso.Optimizer())
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t)
    w = dop.variable("w", defined_on=t, lower=-1, upper=1)  # free: priced by nothing
    p = dop.parameter("p", 1.0)
    dop.constraint(derivative(x) == u + 0 * w)
    dop.constraint(initial(x) == p)
    dop.objective("min", integral(u**2))
    dop.optimize()
    with pytest.raises(UnsupportedError, match="singular"):
        dop.sensitivity(x, p)


def _touching(p: float):  # noqa: ANN202
    from judo import DynModel, derivative, integral, interesso

    # min int (u - p)^2 with u <= 0: u* = min(p, 0), x* = u* t.
    dop = DynModel(interesso.Optimizer())
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t, upper=0)
    target = dop.parameter("target", p)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == 0)
    dop.objective("min", integral((u - target) ** 2))
    dop.optimize()
    return dop, x, u, target


# Within 1e-3 of the change, IPOPT's point is about as far from its bound as from the change
# (4e-4, the root of its barrier parameter): at 1e-3 the slope at its point was -0.25.
@pytest.mark.parametrize(
    "p, slope", [(-1.0, 1.0), (-0.01, 1.0), (-1e-3, 1.0), (1e-3, 0.0), (0.01, 0.0), (1.0, 0.0)]
)
def test_a_control_bound_held_or_not_by_the_parameter(p: float, slope: float) -> None:
    dop, x, u, target = _touching(p)
    times = np.linspace(0, 1, 5)
    assert dop.sensitivity(u, target)(times) == pytest.approx(np.full(5, slope), abs=1e-6)
    assert dop.sensitivity(x, target)(times) == pytest.approx(slope * times, abs=1e-6)


def test_where_the_active_set_changes_the_derivative_is_right_sided() -> None:
    # At p = 0 the bound is active with a zero multiplier (IPOPT's point sits 4e-4 inside it,
    # the root of its barrier parameter): for p > 0, u* = 0, so the right-sided slope is 0
    # (the solver's point gave the left-sided 1).
    dop, x, u, target = _touching(0.0)
    times = np.linspace(0, 1, 5)
    assert dop.sensitivity(u, target)(times) == pytest.approx(np.zeros(5), abs=1e-6)
    assert dop.sensitivity(x, target)(times) == pytest.approx(np.zeros(5), abs=1e-6)


def test_a_switch_on_a_free_mesh_boundary_moves_with_the_parameter() -> None:
    p = 1.0
    dop, v = problems.bang_bang(p)
    dop.optimize()
    distance = v["distance"]
    switch = math.sqrt(p + 0.125)
    tf, dtf = 2 * switch - 0.5, 1 / switch  # tf* = 2 sqrt(p + 1/8) - 1/2
    assert dop.dual(distance) == pytest.approx(dtf, rel=1e-6)
    assert dop.value_sensitivity(final(v["t"]), distance) == pytest.approx(dtf, rel=1e-6)
    before = np.linspace(0.05, 0.9, 6) * switch
    after = switch + np.linspace(0.1, 0.95, 6) * (tf - switch)
    # x* = t^2 / 2 before the switch; after it, dx*/dp = 1 - dtf / 2 - (tf - t) dtf.
    assert dop.sensitivity(v["x"], distance)(before) == pytest.approx(np.zeros(6), abs=1e-6)
    moved = 1 - dtf / 2 - (tf - after) * dtf
    assert dop.sensitivity(v["x"], distance)(after) == pytest.approx(moved, abs=1e-6)


@pytest.mark.parametrize(
    "unit, options",
    [(1.0, {"scaling": False}), (1e3, {}), (1e-3, {}), (1e3, {"scaling": False})],
    ids=["unscaled", "x in 1e-3", "x in 1e3", "x in 1e-3 unscaled"],
)
def test_the_active_bounds_do_not_depend_on_the_nlps_scaling(unit: float, options: dict) -> None:
    # The same bang-bang problem with the NLP's variables and rows scaled otherwise: without
    # scaling, or its position in other units (which judo's scaling follows). Its final
    # time's derivative was 0.9428 scaled and 0.9567 unscaled when the weak bounds beside
    # the switch were chosen by thresholds on IPOPT's multipliers, which scale with the NLP.
    p = 1.0
    switch = math.sqrt(p + 0.125)
    tf, dtf = 2 * switch - 0.5, 1 / switch
    after = switch + np.linspace(0.1, 0.95, 6) * (tf - switch)
    finals = []
    for scale, settings in ((1.0, {}), (unit, options)):
        dop, v = problems.bang_bang(p, unit=scale, **settings)
        dop.optimize()
        distance = v["distance"]
        finals.append(dop.value_sensitivity(final(v["t"]), distance))
        moved = 1 - dtf / 2 - (tf - after) * dtf  # dx*/dp after the switch (in units of 1)
        assert dop.sensitivity(v["x"], distance)(after) / scale == pytest.approx(moved, abs=1e-6)
    # Measured: each within 7e-14 of the closed form's (0.9428090415820635); before, 0.9567
    # unscaled and with x in 1e-3.
    assert finals == pytest.approx([dtf, dtf], rel=1e-9)


@pytest.mark.parametrize(
    "options",
    [
        {"points": interesso.Gauss(4)},
        {"points": interesso.Lobatto(4)},
        {"points": interesso.Radau(3)},
        {"expand": True},
        {"solver": "sqpmethod"},
    ],
    ids=["Gauss", "Lobatto", "Radau", "expand", "sqpmethod"],
)
def test_every_point_family_and_backend_gives_the_lq_derivative(options: dict) -> None:
    p = 0.5
    dop, v = problems.lq(p, **options)
    dop.optimize()
    times = np.linspace(0, 1, 11)
    state = problems.complex_step(lambda q: problems.lq_optimum(q, times)[1], p)
    control = problems.complex_step(lambda q: problems.lq_optimum(q, times)[2], p)
    slope = problems.complex_step(lambda q: problems.lq_optimum(q)[0], p)
    # Measured: the dual within 2e-11, the state within 1.4e-8, the control within 7.1e-6
    # (Radau(3)'s control polynomial extrapolated to t = 1).
    assert dop.dual(v["a"]) == pytest.approx(slope, abs=1e-9)
    assert dop.sensitivity(v["x"], v["a"])(times) == pytest.approx(state, abs=1e-6)
    assert dop.sensitivity(v["u"], v["a"])(times) == pytest.approx(control, abs=2e-5)


def test_an_optimised_static_moves_with_the_parameter() -> None:
    from judo import DynModel, derivative, integral

    # min int u^2 + (k - 2 p)^2 with x' = u, x(0) = 0, x(1) = k: u* = k, J = k^2 + (k - 2p)^2
    # is least at k* = p, so dk*/dp = 1, and x*(t) = p t.
    dop = DynModel(interesso.Optimizer())
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t)
    k = dop.variable("k")
    p = dop.parameter("p", 0.7)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == 0)
    dop.constraint(final(x) == k)
    dop.objective("min", integral(u**2) + (k - 2 * p) ** 2)
    dop.optimize()
    assert dop.value(k) == pytest.approx(0.7, rel=1e-8)
    assert dop.value_sensitivity(k, p) == pytest.approx(1.0, rel=1e-8)
    assert dop.sensitivity(x, p)(0.5) == pytest.approx(0.5, rel=1e-8)
    assert dop.dual(p) == pytest.approx(-4 * (0.7 - 1.4), rel=1e-7)  # dJ/dp = -4 (k - 2p)
