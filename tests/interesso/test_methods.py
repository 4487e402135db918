"""Tests of the transcription methods behind one base: collocation and integrated residuals."""

import math
from types import SimpleNamespace

import pytest

from judo import InvalidOption, TerminationStatus
from judo.interesso import Collocation, IntegratedResiduals, Optimizer
from judo.interesso.methods.scheme import OneSolve
from tests.interesso.test_optimizer import lqr


def test_collocation_is_the_default_method() -> None:
    assert isinstance(Optimizer().method, Collocation)


@pytest.mark.parametrize("mode", ["penalty", "bounded", "alternating"])
def test_integrated_residual_modes_reach_the_lqr_optimum_or_say_they_do_not(mode: str) -> None:
    # A residual bounded (or penalised) on every interval lets the objective drift by about
    # the bound's worth per interval: on the LQR the objective moves by 3.4e-6 (penalty) and
    # 1.4e-5 (bounded, alternating) when the mesh is halved, and more on the next halving, so
    # the check on halved meshes does not certify it (it was reported met 4.5e-6 and 1.8e-5
    # off before the check). Without the check the residual itself is met.
    optimum = math.tanh(1) / 2
    dop, _, _ = lqr(Optimizer(method=IntegratedResiduals(mode), tolerance=1e-6))
    dop.optimize()
    error = abs(dop.objective_value() - optimum) / max(1.0, optimum)
    if dop.termination_status() is TerminationStatus.LOCALLY_SOLVED:
        assert error <= 1e-5
    else:
        assert dop.termination_status() is TerminationStatus.OTHER_LIMIT
        assert any("does not converge as the mesh is halved" in n for n in dop.summary().notes)
    unchecked, _, _ = lqr(Optimizer(method=IntegratedResiduals(mode), tolerance=1e-6, check=False))
    unchecked.optimize()
    assert unchecked.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert unchecked.summary().accuracy.met
    assert math.isclose(unchecked.objective_value(), optimum, rel_tol=1e-4)


def test_feasibility_mode_finds_a_feasible_trajectory() -> None:
    dop, x, _ = lqr(Optimizer(method=IntegratedResiduals("feasibility"), tolerance=1e-6))
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert dop.summary().accuracy.max_error < 1e-6
    # It ignores the objective (it starts from collocation's solution, and stays near it): the
    # objective reported is that of the feasible trajectory found, not below the optimum.
    assert dop.objective_value() > math.tanh(1) / 2 - 1e-6


def test_summary_names_the_method() -> None:
    dop, _, _ = lqr(Optimizer(method=IntegratedResiduals("penalty"), tolerance=None))
    dop.optimize()
    assert "integrated residuals (penalty)" in dop.summary().solver


@pytest.mark.parametrize(
    "arguments, words",
    [({"mode": "other"}, "expected one of"), ({"residual_points": 0}, "residual_points")],
)
def test_invalid_method_options(arguments: dict, words: str) -> None:
    with pytest.raises(InvalidOption, match=words):
        IntegratedResiduals(**arguments)


def test_bounded_mode_needs_a_tolerance() -> None:
    with pytest.raises(InvalidOption, match="tolerance"):
        Optimizer(method=IntegratedResiduals("bounded"), tolerance=None)


def test_alternating_integrated_residuals_solve_the_cart_pole_to_the_tolerance() -> None:
    from tests.examples.test_seed_examples import load

    dop, _ = load("cart_pole").build(
        Optimizer(method=IntegratedResiduals("alternating"), max_refinements=2)
    )
    dop.optimize()
    # The objective step spends the residual budget (tolerance^2 per interval and state) on
    # the objective, which lands below the optimum by about 1e-4 relative; the objective's
    # change between meshes shows it (recorded; counted against the tolerance once over 100
    # tolerances, else the check on halved meshes measures it), and the solve does not claim
    # the tolerance (measured: the dynamics 1.2e-5 over it on the last mesh).
    summary = dop.summary()
    assert math.isclose(dop.objective_value(), 58.80767, rel_tol=2e-4)
    if dop.termination_status() is TerminationStatus.LOCALLY_SOLVED:
        assert summary.accuracy.met and math.isclose(dop.objective_value(), 58.80767, rel_tol=1e-5)
    else:
        assert dop.termination_status() is TerminationStatus.OTHER_LIMIT
        assert not summary.accuracy.met and summary.accuracy.objective_change > 1e-6


def test_the_residual_step_is_more_accurate_than_collocation_on_the_same_mesh() -> None:
    from judo.interesso.mesh import Mesh
    from tests.interesso.test_literature import hypersensitive

    # The claim of the integrated residual literature, measured: on one fixed mesh, the
    # trajectory of least integrated residual (at collocation's objective) has a smaller
    # assessed error than collocation's own (observed about 40x on finer meshes).
    mesh = Mesh.uniform(40, 4)
    errors = {}
    for name, method in (
        ("collocation", Collocation()),
        ("residual", IntegratedResiduals("feasibility")),
    ):
        dop = hypersensitive(Optimizer(mesh=mesh, tolerance=None, method=method), 20.0)[0]
        assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
        errors[name] = dop.summary().accuracy.max_error
    assert errors["residual"] < errors["collocation"] / 2, errors


@pytest.mark.parametrize("mode", ["penalty", "alternating"])
def test_integrated_residuals_keep_control_bounds_where_they_evaluate_the_dynamics(
    mode: str,
) -> None:
    import numpy as np

    from judo import phase_final
    from judo.interesso.mesh import Mesh
    from judo.interesso.transcription.grid import Grid
    from tests.interesso.test_literature import double_integrator

    # The residual evaluates the control polynomial between the nodes, at its Gauss points;
    # there its bounds must hold too, or the dynamics would be driven by a control outside
    # them (observed before: |u| = 1.25 on this mesh).
    mesh, method = Mesh.uniform(7, 4), IntegratedResiduals(mode)
    dop, t, u = double_integrator(Optimizer(method=method, mesh=mesh, tolerance=None))
    assert dop.termination_status().is_success
    rule = Grid(mesh).gauss_rule(method.points)
    samples = dop.dyn_value(u)(phase_final(t) * rule.tau)
    assert np.all(np.abs(samples) <= 1 + 1e-7), np.abs(samples).max()


@pytest.mark.parametrize(
    "status, solves",
    [
        (TerminationStatus.SLOW_PROGRESS, 2),  # solved again with the default barrier
        (TerminationStatus.TIME_LIMIT, 1),  # the time it was given is spent: not again
        (TerminationStatus.INTERRUPTED, 1),
    ],
)
def test_a_failed_warm_solve_is_solved_again_unless_its_time_ran_out(status, solves) -> None:
    calls = []

    def solve(problem, method, warm=False):
        calls.append(warm)
        return SimpleNamespace(status=status if warm else TerminationStatus.LOCALLY_SOLVED)

    OneSolve().solve_on_mesh(None, None, solve, warm=True)
    assert len(calls) == solves, calls
