"""Kinks of the states' functions as mesh boundaries (issue 32, item 5).

The reference is the closed form of ``x' = u - k max(x, 0)`` from below zero to above it,
``min int u^2`` (``judo.problems.random.kinked``): u is constant until x crosses zero at tc,
then grows as exp(k (t - tc)); the end condition is a root-find. It is checked here without
judo, by integrating its control.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from judo import DynModel, TerminationStatus, derivative, final, fmax, if_else, initial, integral
from judo.interesso import Mesh, Optimizer
from judo.interesso.switching.kinks import crossings, kink_arguments
from judo.interesso.switching.pins import _kink_pins_hold
from judo.interface.errors import InvalidOption
from judo.interface.switches import KinkSource, SwitchKind
from judo.problems.random import draw
from judo.problems.random._runner import solve_instance
from judo.problems.random.kinked import kinked_decay_cost

X0, XT, GAIN, T = -1.0, 1.0, 2.0, 2.0


def test_the_closed_form_control_reaches_the_end_at_its_cost() -> None:
    cost, crossing = kinked_decay_cost(X0, XT, GAIN, T)
    a = -X0 / crossing

    def control(t: float) -> float:
        return a if t < crossing else a * math.exp(GAIN * (t - crossing))

    def rate(t: float, y: np.ndarray) -> list[float]:
        return [control(t) - GAIN * max(y[0], 0.0), control(t) ** 2]

    end = solve_ivp(rate, (0, T), [X0, 0.0], rtol=1e-12, atol=1e-12, max_step=1e-3).y[:, -1]
    assert end[0] == pytest.approx(XT, abs=1e-8)
    assert end[1] == pytest.approx(cost, rel=1e-8)


def _model(kink: str, optimizer: object = Optimizer) -> tuple[DynModel, object]:
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == T)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(initial(x) == X0)
    dop.constraint(final(x) == XT)
    positive = {
        "fmax": fmax(x, 0),
        "abs": 0.5 * (x + abs(x)),
        "if_else": if_else(x >= 0, x, 0),
    }[kink]
    dop.constraint(derivative(x) == u - GAIN * positive)
    dop.objective("min", integral(u**2))
    return dop, x


@pytest.mark.parametrize("kink", ["fmax", "abs", "if_else"])
def test_a_kink_where_the_state_crosses_zero_is_a_free_boundary(kink: str) -> None:
    # Before: IPOPT cycled to ITERATION_LIMIT on the first mesh and on every rescue (the
    # nodes beside the kink changing branches), ending OTHER_LIMIT 2.7e-6 off after 23 s.
    cost, crossing = kinked_decay_cost(X0, XT, GAIN, T)
    dop, _ = _model(kink)
    dop.optimize()
    summary = dop.summary()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED, summary
    assert summary.accuracy.met, summary
    assert dop.objective_value() == pytest.approx(cost, rel=1e-7)
    switches = dop.solution.switches
    found = [s for s in switches if s.kind is SwitchKind.CROSSING]
    assert len(found) == 1 and isinstance(found[0].source, KinkSource), switches
    assert found[0].time == pytest.approx(crossing, abs=1e-6)


def test_kink_arguments_are_the_states_not_the_controls() -> None:
    dop = DynModel(Optimizer)
    t = dop.phase("t")
    x = dop.variable("x", defined_on=t)
    y = dop.variable("y", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == fmax(x, y) + abs(u) + fmax(x, y))  # the same kink twice
    dop.constraint(derivative(y) == if_else(t >= 1, -y, u))  # a kink in time
    dop.constraint(abs(x - u) <= 3)  # a path constraint's kink in a control: not the states'
    dop.objective("min", integral(u**2 + abs(y)))  # an integrand's
    arguments = [str(a.expression) for a in kink_arguments(dop.problem, 0)]
    assert arguments == ["x - y", "t - 1.0", "y"]


def _solution(values: dict[str, float]) -> SimpleNamespace:
    """A solution of one state x whose polynomial is linear, on two intervals of [0, 2]."""
    slope, offset = values["slope"], values["offset"]

    class Line:
        supports = [np.array([0.0, 0.5, 1.0]), np.array([1.0, 1.5, 2.0])]

        def __call__(self, t: np.ndarray) -> np.ndarray:
            return slope * np.asarray(t) + offset

    return SimpleNamespace(
        trajectories={0: Line()}, static_values={}, phase_initial=[0.0], phase_final=[2.0]
    )


def _kinked_problem():  # noqa: ANN202
    dop = DynModel(Optimizer)
    t = dop.phase("t")
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == u - fmax(x, 0))
    dop.objective("min", integral(u**2))
    return dop.problem


def test_crossings_are_the_roots_of_the_argument_between_nodes_of_opposite_signs() -> None:
    problem = _kinked_problem()
    (switch,) = crossings(problem, _solution({"slope": 1.0, "offset": -0.7}))
    assert switch.kind is SwitchKind.CROSSING and switch.time == pytest.approx(0.7, abs=1e-12)
    assert (switch.before, switch.after) == (-1.0, 1.0)
    assert crossings(problem, _solution({"slope": 1.0, "offset": 0.5})) == []  # never zero


def test_a_kink_pin_holds_only_where_its_argument_changes_sign() -> None:
    problem = _kinked_problem()
    mesh = Mesh((0.0, 0.5, 1.0), (2, 2), free=(1,), kink_pins=((1, 0),))
    assert _kink_pins_hold(problem, _solution({"slope": 1.0, "offset": -1.0}), mesh, 0)
    assert not _kink_pins_hold(problem, _solution({"slope": 1.0, "offset": 0.5}), mesh, 0)


def test_a_kink_pin_must_be_at_a_free_boundary() -> None:
    with pytest.raises(InvalidOption, match="kink_pins must name free boundaries"):
        Mesh((0.0, 0.5, 1.0), (2, 2), kink_pins=((1, 0),))


@pytest.mark.parametrize("seed", [7, 19])
def test_random_kinked_instances_pass_in_their_units(seed: int) -> None:
    # Before kinks were boundaries, both ended OTHER_LIMIT (1.8e-5 and 3.0e-5 off).
    for exponent in (0, -2, 2):
        instance = draw("kinked_decay", seed).scaled(exponent)
        row = solve_instance(instance, max_wall_time=20.0)
        assert row.verdict == "PASS", (instance.describe(), row)
