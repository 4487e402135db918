"""Re-simulation: the mock optimizer returns the warm starts, so the solution is what we give."""

import math

import numpy as np
import pytest

from judo import DynModel, Verification, derivative, final, initial, verify
from judo.interface.errors import InvalidOption, NoSolution, OptimizeNotCalled
from judo.interface.optimizer import AbstractOptimizer
from judo.interface.solution import Solution
from judo.interface.status import ResultStatus, TerminationStatus
from judo.interface.testing import FunctionTrajectory, MockOptimizer
from judo.model.verify import StateDeviation


def phase_model(t_final: float = 2.0):  # noqa: ANN201
    """A mock-solved model with one phase on [0, t_final]."""
    model = DynModel(MockOptimizer)
    t = model.phase("t")
    model.constraint(initial(t) == 0)
    model.constraint(final(t) == t_final)
    return model, t


def decay(guess):  # noqa: ANN001, ANN201
    """x' = -x on [0, 2], solved (by the mock) as ``guess``."""
    model, t = phase_model()
    x = model.variable("x", defined_on=t, start=guess)
    model.constraint(derivative(x) == -x)
    model.optimize()
    return model


def test_exact_decay_agrees() -> None:
    check = verify(decay(lambda time: np.exp(-time)))
    assert check.success and check.message == ""
    (row,) = check.rows
    assert (row.phase, row.state) == ("t", "x")
    assert row.max_deviation < 1e-9 and row.final_deviation < 1e-9
    assert row.scale == pytest.approx(2.0)  # 1 + max |exp(-t)|


def test_wrong_decay_shows_the_known_difference() -> None:
    # Both start at 1; the simulation is exp(-t), the "solution" 1 - t/2, which is 0 at t = 2.
    check = verify(decay(lambda time: 1 - time / 2))
    row = check.worst
    assert row.final_deviation == pytest.approx(math.exp(-2), rel=1e-9)
    assert row.relative_final == pytest.approx(math.exp(-2) / 2, rel=1e-9)
    # |exp(-t) - 1 + t/2| is largest at its minimum, t = ln 2, sampled every 0.01.
    assert abs(row.at_time - math.log(2)) <= 0.005
    assert row.max_deviation == pytest.approx(0.5 - math.log(2) / 2, rel=1e-4)


def controlled(guess):  # noqa: ANN001, ANN201
    """x' = u with u = cos(t) on [0, 3], x solved (by the mock) as ``guess``."""
    model, t = phase_model(3.0)
    x = model.variable("x", defined_on=t, start=guess)
    u = model.variable("u", defined_on=t, start=np.cos)
    model.constraint(derivative(x) == u)
    model.optimize()
    return model


def test_controls_are_taken_from_the_solution() -> None:
    assert controlled(np.sin).verify().max_relative_deviation < 1e-9


def test_the_time_of_the_worst_deviation_is_reported() -> None:
    # The simulation is sin(t); against sin(t) + t (3 - t) the deviation peaks at t = 1.5.
    check = controlled(lambda time: np.sin(time) + time * (3 - time)).verify(samples=300)
    assert check.worst.at_time == pytest.approx(1.5)
    assert check.worst.max_deviation == pytest.approx(2.25, rel=1e-8)
    assert check.worst.final_deviation < 1e-8


def test_static_variables_enter_the_dynamics() -> None:
    model, t = phase_model()
    p = model.variable("p", start=0.5)
    x = model.variable("x", defined_on=t, start=lambda time: np.exp(0.5 * time))
    model.constraint(derivative(x) == p * x)
    model.optimize()
    assert model.verify().max_relative_deviation < 1e-9
    model.warmstart(p, 0.4)  # now the solution does not meet x' = p x
    model.optimize()
    expected = math.exp(1.0) - math.exp(0.8)
    assert model.verify().worst.final_deviation == pytest.approx(expected, rel=1e-8)


def test_non_autonomous_dynamics() -> None:
    model, t = phase_model()
    x = model.variable("x", defined_on=t, start=lambda time: 1 + time**2 / 2)
    model.constraint(derivative(x) == t)
    model.optimize()
    assert model.verify().max_relative_deviation < 1e-12


def test_states_of_very_different_scales_are_both_accurate() -> None:
    model, t = phase_model(10.0)
    h = model.variable("h", defined_on=t, start=lambda time: 1e5 * np.exp(-0.1 * time))
    gamma = model.variable("gamma", defined_on=t, start=lambda time: 0.1 * np.sin(time))
    model.constraint(derivative(h) == -0.1 * h)
    model.constraint(derivative(gamma) == 0.1 * np.cos(t))
    model.optimize()
    check = model.verify()
    rows = {row.state: row for row in check.rows}
    assert rows["h"].scale == pytest.approx(1e5 + 1)
    assert rows["gamma"].scale == pytest.approx(1.1, rel=1e-3)
    assert rows["h"].relative_max < 1e-8 and rows["gamma"].relative_max < 1e-8
    assert rows["gamma"].max_deviation < 1e-8  # absolute, not swamped by h's tolerance


def test_the_table_names_the_states_and_concludes() -> None:
    model, t = phase_model()
    altitude = model.variable("altitude", defined_on=t, start=lambda time: 1 - time / 2)
    speed = model.variable("speed", defined_on=t, start=lambda time: 3 + 0 * time)
    model.constraint(derivative(altitude) == -altitude)
    model.constraint(derivative(speed) == 0)
    model.optimize()
    text = str(model.verify())
    lines = text.splitlines()
    assert lines[0].startswith("judo re-simulation (DOP853, rtol 1e-10 and 1e-12, atol 1e-10")
    assert "local max" in lines[1] and "max deviation" in lines[1] and "relative final" in lines[1]
    assert any(line.split()[:2] == ["t", "altitude"] for line in lines)
    assert any(line.split()[:2] == ["t", "speed"] for line in lines)
    # One interval (the mock has no mesh), so the local check and the drift agree.
    assert lines[-3] == "largest deviation: altitude 1.5e-01 (7.7e-02 relative) at t = 0.69"
    assert lines[-2].startswith("largest in one interval: altitude 7.7e-02 relative at t = 0.69")
    assert lines[-1].endswith("both checks conclusive")
    assert len({len(line) for line in lines[1:-3]}) == 1  # the table's rows are aligned


def test_reading_before_optimize_raises() -> None:
    model, t = phase_model()
    x = model.variable("x", defined_on=t)
    model.constraint(derivative(x) == -x)
    with pytest.raises(OptimizeNotCalled):
        verify(model)
    model.optimize()
    model.constraint(final(x) == 0)  # the model changed, so the solution is stale
    with pytest.raises(OptimizeNotCalled):
        model.verify()


class Failing(AbstractOptimizer):
    """An optimizer whose solve breaks down and returns no point."""

    def optimize(self, problem):  # noqa: ANN001, ANN201
        return Solution(TerminationStatus.NUMERICAL_ERROR, phase_initial=[0.0], phase_final=[1.0])


def test_a_solve_without_a_point_raises_no_solution() -> None:
    model = DynModel(Failing)
    x = model.variable("x", defined_on=model.phase("t"))
    model.constraint(derivative(x) == -x)
    model.optimize()
    with pytest.raises(NoSolution, match=r"\(NUMERICAL_ERROR\) returned no value for x"):
        model.verify()


def test_a_blow_up_is_reported_not_raised() -> None:
    # x' = x^2 from x(0) = 1 is 1 / (1 - t), which is infinite at t = 1.
    model, t = phase_model()
    x = model.variable("x", defined_on=t, start=1.0)
    model.constraint(derivative(x) == x**2)
    model.optimize()
    check = model.verify()
    assert not check.success
    assert "phase 't'" in check.message
    assert 0.99 < check.time_reached <= 1.0 + 1e-6
    assert math.isnan(check.rows[0].max_deviation)
    assert math.isnan(check.max_relative_deviation)
    assert str(check).splitlines()[-1].startswith("re-simulation failed: phase 't'")


def test_a_nan_right_hand_side_is_reported_not_raised() -> None:
    model, t = phase_model()
    x = model.variable("x", defined_on=t, start=lambda time: 1 - time)
    model.constraint(derivative(x) == -np.sqrt(t - 1))  # NaN before t = 1
    model.optimize()
    check = model.verify()
    assert not check.success and check.time_reached == 0.0
    assert "derivative(x) is not finite" in check.message


def test_a_failing_phase_does_not_hide_the_others() -> None:
    model, t = phase_model()
    s = model.phase("s")
    model.constraint(initial(s) == 0)
    model.constraint(final(s) == 1)
    x = model.variable("x", defined_on=t, start=1.0)
    y = model.variable("y", defined_on=s, start=lambda time: 2 * time)
    model.constraint(derivative(x) == x**2)
    model.constraint(derivative(y) == 2)
    model.optimize()
    check = model.verify()
    rows = {row.state: row for row in check.rows}
    assert not check.success and "phase 's'" not in check.message
    assert rows["y"].max_deviation < 1e-12 and math.isnan(rows["x"].max_deviation)


def test_a_model_without_states_verifies_trivially() -> None:
    model, t = phase_model()
    model.variable("u", defined_on=t, start=1.0)
    model.optimize()
    check = model.verify()
    assert check == Verification(solve_status="LOCALLY_SOLVED") and check.success
    assert check.worst is None
    assert check.max_relative_deviation == 0.0
    assert str(check).splitlines()[-1] == "no states to verify"


def test_worst_is_the_largest_relative_deviation() -> None:
    rows = (
        StateDeviation("t", "big", 10.0, 1.0, 10.0, 1e-4, 1e-4, 1e5),
        StateDeviation("t", "small", 0.1, 2.0, 0.1, 1e-1, 1e-1, 1.0),
    )
    assert Verification(rows).worst.state == "small"


@pytest.mark.parametrize(
    "options",
    [{"rtol": 0.0}, {"atol": math.nan}, {"method": "Euler"}, {"samples": 0}, {"samples": 2.5}],
)
def test_invalid_options_are_rejected(options) -> None:  # noqa: ANN001
    with pytest.raises(InvalidOption, match="verify: "):
        decay(np.exp).verify(**options)


class Piecewise(FunctionTrajectory):
    """A trajectory made of pieces on a mesh, which says where its pieces meet (``edges``)."""

    def __init__(self, edges, pieces) -> None:  # noqa: ANN001
        self.edges = np.asarray(edges, dtype=float)
        self.pieces = pieces  # one function of time per interval

        def value(t):  # noqa: ANN001, ANN202
            # Right-continuous, as Interesso's are: at a boundary, the later interval's value.
            k = np.clip(np.searchsorted(self.edges, t, side="right") - 1, 0, len(pieces) - 1)
            return np.choose(k, [np.broadcast_to(piece(t), np.shape(t)) for piece in pieces])

        super().__init__(value, float(self.edges[0]), float(self.edges[-1]))


class Given(AbstractOptimizer):
    """An optimizer that returns the trajectories it is given, by variable name."""

    def __init__(self, trajectories: dict) -> None:
        self.trajectories = trajectories

    def optimize(self, problem):  # noqa: ANN001, ANN201
        found = {v.index: self.trajectories[v.name] for v in problem.variables}
        return Solution(
            TerminationStatus.LOCALLY_SOLVED,
            ResultStatus.FEASIBLE_POINT,
            phase_initial=[0.0],
            phase_final=[2.0],
            trajectories=found,
        )


EDGES = [0.0, 0.3, 1.0, 1.2, 2.0]


def given(trajectories: dict, rhs):  # noqa: ANN001, ANN201
    """A model x' = rhs(x, u) on [0, 2] 'solved' as the given trajectories."""
    model = DynModel(Given(trajectories))
    t = model.phase("t")
    model.constraint(initial(t) == 0)
    model.constraint(final(t) == 2)
    x = model.variable("x", defined_on=t)
    u = model.variable("u", defined_on=t)
    model.constraint(derivative(x) == rhs(x, u))
    model.optimize()
    return model


def test_controls_that_jump_at_the_mesh_edges_verify_to_rounding() -> None:
    # x' = u, u piecewise constant, x its exact integral: the solution is exact, and an
    # integration across the jumps would not see that (one solve_ivp call reported 2.7e-7).
    levels = [1.0, -2.0, 3.0, 0.5]
    starts = np.concatenate([[0.0], np.cumsum(np.diff(EDGES) * levels)])
    u = Piecewise(EDGES, [lambda t, c=c: c + 0 * t for c in levels])
    x = Piecewise(EDGES, [lambda t, k=k: starts[k] + levels[k] * (t - EDGES[k])
                          for k in range(4)])  # fmt: skip
    check = given({"x": x, "u": u}, lambda x, u: u).verify()
    assert check.success and check.intervals == 4
    assert check.max_local_deviation < 1e-13
    assert check.max_relative_deviation < 1e-13


def test_the_drift_adds_up_what_the_local_check_sees_interval_by_interval() -> None:
    # x' = 1 "solved" as t + 0.1 k on interval k: each interval is exact from its own start,
    # but every boundary jumps by 0.1. The local check sees one jump (at an interval's end);
    # the simulation carries on without the jumps, so the drift is the sum of all of them.
    x = Piecewise(EDGES, [lambda t, k=k: t + 0.1 * k for k in range(4)])
    u = Piecewise(EDGES, [lambda t: 0 * t] * 4)
    check = given({"x": x, "u": u}, lambda x, u: 1 + u).verify()
    (row,) = check.rows
    scale = 1 + 2.0 + 0.3
    assert row.scale == pytest.approx(scale)
    assert row.local_relative_max == pytest.approx(0.1 / scale, rel=1e-9)
    assert row.local_relative_end == pytest.approx(0.1 / scale, rel=1e-9)
    assert row.local_relative_final < 1e-12  # the last interval has no jump after it
    assert row.max_deviation == pytest.approx(0.3, rel=1e-9)
    assert row.final_deviation == pytest.approx(0.3, rel=1e-9)
    assert row.at_time >= 1.2  # the third jump is seen from the third boundary on


def test_the_integrators_own_error_is_measured() -> None:
    # Off exp(-t) by 1e-6 sin(20 t) exp(-t): at most 9.2e-7 (near t = pi / 40), on the scale 2.
    model = decay(lambda time: np.exp(-time) * (1 + 1e-6 * np.sin(20 * time)))
    tight, loose = model.verify(), model.verify(rtol=1e-4, atol=1e-4)
    expected = 1e-6 * math.exp(-math.pi / 40) / 2
    assert tight.max_local_deviation == pytest.approx(expected, rel=0.01)
    assert 0 < tight.max_integrator_error < 1e-9 and tight.conclusive
    assert tight.conclusion().endswith("both checks conclusive")
    # At 1e-4 the integrator's own error is as large as the deviation: the check says so.
    assert loose.max_integrator_error > loose.max_local_deviation / 10
    assert not loose.conclusive
    assert "the local check is inconclusive below" in loose.conclusion()


def test_a_stiff_problem_is_verified_by_an_implicit_method() -> None:
    # x' = -1000 (x - cos t): the solution follows cos t closely; DOP853 would need
    # thousands of steps for stability, Radau a few.
    model, t = phase_model()
    x = model.variable("x", defined_on=t, start=lambda time: np.cos(time))
    model.constraint(derivative(x) == -1000 * (x - np.cos(t)))
    model.optimize()
    check = model.verify(method="Radau")
    assert check.success
    # x = cos t is off by the lag sin(t) / 1000 once the fast mode has decayed: 1e-3 at pi / 2.
    assert check.max_relative_deviation == pytest.approx(1e-3 / 2, rel=0.01)


@pytest.mark.parametrize("method", ["Radau", "BDF", "LSODA"])
def test_every_implicit_method_gives_the_stiff_lag(method: str) -> None:
    # As above; Radau and BDF get CasADi's exact Jacobian, LSODA estimates its own.
    model, t = phase_model()
    x = model.variable("x", defined_on=t, start=lambda time: np.cos(time))
    model.constraint(derivative(x) == -1000 * (x - np.cos(t)))
    model.optimize()
    check = model.verify(method=method, rtol=1e-8, atol=1e-8)
    assert check.success and check.method == method
    assert check.max_relative_deviation == pytest.approx(1e-3 / 2, rel=0.01)


def test_a_control_no_polynomial_reproduces_is_called_at_each_time() -> None:
    # x' = u with u = |t - 1|: no series of degree 20 reproduces the kink, so u is evaluated
    # at the integrator's times (and x, not a polynomial either, is integrated directly).
    def exact(time):  # noqa: ANN001, ANN202
        return np.where(time < 1, time - time**2 / 2, 0.5 + (time - 1) ** 2 / 2)

    model, t = phase_model()
    x = model.variable("x", defined_on=t, start=exact)
    u = model.variable("u", defined_on=t, start=lambda time: np.abs(time - 1))
    model.constraint(derivative(x) == u)
    model.optimize()
    check = model.verify()
    assert check.success
    assert check.max_relative_deviation < 1e-8 and check.max_local_deviation < 1e-8
    model.warmstart(u, lambda time: np.abs(time - 1) + 0.1)  # now x misses 0.1 t
    model.optimize()
    assert model.verify().worst.final_deviation == pytest.approx(0.2, rel=1e-7)
