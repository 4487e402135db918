"""Tests of the NLP layer: IPOPT's statuses to MathOptInterface's, and a direct solve."""

import casadi
import numpy as np

from judo.interesso.solvers.nlp import IPOPT_STATUS, solve_nlp
from judo.interesso.transcription.transcribe import NLP
from judo.interface.status import ResultStatus, TerminationStatus


def test_status_table_maps_ipopt_return_codes() -> None:
    assert IPOPT_STATUS["Solve_Succeeded"] is TerminationStatus.LOCALLY_SOLVED
    assert IPOPT_STATUS["Infeasible_Problem_Detected"] is TerminationStatus.LOCALLY_INFEASIBLE
    assert IPOPT_STATUS["Maximum_Iterations_Exceeded"] is TerminationStatus.ITERATION_LIMIT
    assert IPOPT_STATUS["Maximum_CpuTime_Exceeded"] is TerminationStatus.TIME_LIMIT
    assert IPOPT_STATUS["Invalid_Number_Detected"] is TerminationStatus.NUMERICAL_ERROR
    assert IPOPT_STATUS["User_Requested_Stop"] is TerminationStatus.INTERRUPTED
    # No IPOPT code other than success is reported as a success.
    successes = [code for code, status in IPOPT_STATUS.items() if status.is_success]
    assert sorted(successes) == ["Feasible_Point_Found", "Solve_Succeeded"]


def _rosenbrock(lower_g: float) -> NLP:
    z = casadi.MX.sym("z", 2)
    f = (1 - z[0]) ** 2 + 100 * (z[1] - z[0] ** 2) ** 2
    return NLP(
        z,
        f,
        z[0] + z[1],
        np.full(2, -5.0),
        np.full(2, 5.0),
        np.array([lower_g]),
        np.array([np.inf]),
        np.zeros(2),
    )


def test_solve_reaches_the_rosenbrock_minimum() -> None:
    result = solve_nlp(_rosenbrock(-10.0), "ipopt", {}, expand=True)
    assert result.status is TerminationStatus.LOCALLY_SOLVED
    assert result.primal_status is ResultStatus.FEASIBLE_POINT
    assert np.allclose(result.z, [1.0, 1.0], atol=1e-6)
    assert result.iterations > 0 and result.solve_time >= 0.0


def test_infeasible_nlp_reports_an_infeasible_point() -> None:
    # z0 + z1 >= 20 with both in [-5, 5] is impossible.
    result = solve_nlp(_rosenbrock(20.0), "ipopt", {}, expand=False)
    assert result.status is TerminationStatus.LOCALLY_INFEASIBLE
    assert result.primal_status is ResultStatus.INFEASIBLE_POINT


def test_ipopts_solver_builds_no_lagrangian_gradient_and_solves_as_with_it(monkeypatch) -> None:
    # nlpsol's nlp_grad serves lam_p only (judo's NLPs have no parameters): IPOPT's solver
    # goes without it, its iterates and multipliers the same to the bit.
    from judo.interesso.solvers import nlpsol

    nlp = _rosenbrock(1.5)
    lean = solve_nlp(nlp, "ipopt", {}, expand=False)
    assert "nlp_grad" not in lean.function.get_function()
    monkeypatch.setattr(nlpsol.CasadiNlpsol, "oracle_options", {})
    whole = solve_nlp(nlp, "ipopt", {}, expand=False)
    assert "nlp_grad" in whole.function.get_function()
    assert lean.status is whole.status is TerminationStatus.LOCALLY_SOLVED
    assert lean.iterations == whole.iterations
    for field in ("z", "lam_g", "lam_z"):
        assert np.array_equal(getattr(lean, field), getattr(whole, field)), field


def _fixed_rosenbrock() -> NLP:
    # z2 fixed at 0.5 (lbz == ubz): IPOPT makes it a parameter and recovers its bound
    # multiplier from the objective's gradient whenever it is asked for the iterate.
    z = casadi.MX.sym("z", 3)
    f = (1 - z[0]) ** 2 + 100 * (z[1] - z[0] ** 2) ** 2 + z[2] * z[0]
    return NLP(
        z,
        f,
        z[0] + z[1],
        np.array([-5.0, -5.0, 0.5]),
        np.array([5.0, 5.0, 0.5]),
        np.array([1.5]),
        np.array([np.inf]),
        np.array([-1.0, 2.0, 0.5]),
    )


def test_an_unwatched_ipopt_solve_evaluates_the_gradient_once_an_iteration() -> None:
    # Without live progress CasADi's per-iteration callback is skipped, and with it IPOPT's
    # recovery of the fixed variable's multiplier from a gradient evaluation: the same
    # iterates, multipliers and status.
    from judo.interesso.solvers.ipopt import Ipopt

    nlp = _fixed_rosenbrock()
    unwatched = solve_nlp(nlp, "ipopt", {}, expand=False)

    class Watched(Ipopt):
        unwatched_options = {}

    watched = solve_nlp(nlp, Watched(), {}, expand=False)
    assert unwatched.status is watched.status is TerminationStatus.LOCALLY_SOLVED
    assert unwatched.iterations == watched.iterations > 3
    for field in ("z", "lam_g", "lam_z", "g"):
        assert np.array_equal(getattr(unwatched, field), getattr(watched, field)), field
    assert unwatched.lam_z[2] != 0.0  # the fixed variable's multiplier, recovered at the end
    calls = unwatched.stats["n_call_nlp_grad_f"], watched.stats["n_call_nlp_grad_f"]
    assert calls[1] - calls[0] == unwatched.iterations, calls  # one an iteration after the 0th


def test_the_users_objective_is_read_by_the_solvers_own_function_to_the_bit() -> None:
    # Where the NLP's objective is the user's expression the solver's nlp_f evaluates it; a
    # function made of it (the rule where the two differ) gives the same number.
    from judo.interesso.solvers.base import user_objective_at

    nlp = _fixed_rosenbrock()
    result = solve_nlp(nlp, "ipopt", {}, expand=False)
    nlp.user_objective = nlp.f
    made = casadi.Function("objective", [nlp.z], [nlp.f])
    point = result.z + np.array([1e-3, -2e-3, 0.0])
    assert user_objective_at(nlp, point, result.function) == float(made(point))
    nlp.user_objective = 2 * nlp.f  # another expression: its own function
    assert user_objective_at(nlp, point, result.function) == 2 * float(made(point))
