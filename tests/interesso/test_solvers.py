"""The NLP solvers as objects: the registry, the capabilities the refinement asks for, the
status tables, and SciPy's trust-constr as a backend outside CasADi."""

import math

import numpy as np
import pytest
from scipy.optimize import OptimizeResult

from judo import DynModel, InvalidOption, TerminationStatus, derivative, final, initial, integral
from judo.interesso import Optimizer
from judo.interesso.assessment.tolerance import Tolerance
from judo.interesso.mesh import Mesh
from judo.interesso.refinement import PHRefinement
from judo.interesso.refinement.ph import MANY_STATES
from judo.interesso.solvers import (
    IPOPT_STATUS,
    SOLVERS,
    TRUST_CONSTR_STATUS,
    CasadiPlugin,
    Ipopt,
    NLPSolver,
    ScipyTrustConstr,
    register,
    solver,
)
from judo.interesso.solvers.ipopt import MANY_STATES_OBJECTIVE_SCALING, states_options
from judo.interesso.solving import progress
from judo.interesso.solving.meshsolve import MeshSolver, SolverSettings


def model(optimizer: Optimizer) -> DynModel:
    """x' = u, x(0) = 1, x(1) = 0, min the integral of u^2: u = -1 and J* = 1."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-5, upper=5)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == 1)
    dop.constraint(final(x) == 0)
    dop.objective("min", integral(u**2))
    return dop


# The registry.


def test_the_registry_names_the_backends_and_any_other_name_is_a_casadi_plugin() -> None:
    assert isinstance(solver("ipopt"), Ipopt)
    assert isinstance(solver("scipy-trust-constr"), ScipyTrustConstr)
    assert solver("fatrop") == CasadiPlugin("fatrop") and solver("fatrop").name == "fatrop"
    given = ScipyTrustConstr()
    assert solver(given) is given
    assert solver("ipopt") == Ipopt() and solver("ipopt") != CasadiPlugin("ipopt")


def test_a_registered_backend_is_an_optimizer_solver_by_name() -> None:
    register("trust-constr-again", ScipyTrustConstr)
    try:
        dop = model(Optimizer(solver="trust-constr-again", tolerance=None, intervals=4))
        dop.optimize()
        assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    finally:
        del SOLVERS["trust-constr-again"]


def test_the_optimizer_takes_a_solver_object_and_refuses_anything_else() -> None:
    optimizer = Optimizer(solver=ScipyTrustConstr(), tolerance=None, intervals=4)
    dop = model(optimizer)
    dop.optimize()
    assert abs(dop.objective_value() - 1.0) < 1e-6
    assert "scipy-trust-constr" in dop.summary().solver
    with pytest.raises(InvalidOption, match=r"Optimizer\(solver=...\): expected a name such as"):
        Optimizer(solver=3)  # type: ignore[arg-type]


# The capabilities.


def test_the_capabilities_are_the_backends_own() -> None:
    flags = ("takes_tolerance", "warm_barrier", "adaptive_barrier")
    assert [getattr(Ipopt(), flag) for flag in flags] == [True, True, True]
    assert [getattr(CasadiPlugin("sqpmethod"), flag) for flag in flags] == [False] * 3
    assert [getattr(ScipyTrustConstr(), flag) for flag in flags] == [True, False, False]
    assert issubclass(ScipyTrustConstr, NLPSolver)


def test_options_put_judos_settings_under_the_users() -> None:
    ipopt = Ipopt()
    assert ipopt.options({}) == {}
    assert ipopt.options({}, adaptive=True) == {"mu_strategy": "adaptive"}
    assert ipopt.options({}, warm=True) == {"mu_init": 1e-6}
    # at a nearby mesh's solution, MUMPS without its matching; the user's own choice wins
    assert ipopt.near_linear_options({}) == {"mumps_permuting_scaling": 0}
    assert ipopt.near_linear_options({"linear_solver": "ma27"}) == {}
    assert ipopt.near_linear_options({"mumps_permuting_scaling": 7}) == {}
    # near a solution, the barrier starts at a tenth of a tol below 1e-8 (the user's, else
    # judo's), where IPOPT's barrier ends; at 1e-8 or above it stays 1e-9
    assert ipopt.near_options({}, 1e-12)["mu_init"] == 1e-13
    assert ipopt.near_options({"tol": 1e-11}, 1e-8)["mu_init"] == 1e-12
    assert ipopt.near_options({}, 1e-8)["mu_init"] == ipopt.near_options({})["mu_init"] == 1e-9
    assert "mu_init" not in ipopt.near_options({"mu_init": 1e-3}, 1e-12)
    assert ipopt.options({"tol": 1e-5}, 1e-8) == {"tol": 1e-5}
    assert ipopt.options({}, verbose=True)["print_level"] == 5
    plugin = CasadiPlugin("sqpmethod")
    assert plugin.options({"max_iter": 3}, 1e-8, warm=True, adaptive=True, scaled=True) == {
        "max_iter": 3
    }
    scipy = ScipyTrustConstr()
    assert scipy.options({"maxiter": 9}, 1e-9) == {"gtol": 1e-9, "barrier_tol": 1e-9, "maxiter": 9}


def test_ipopt_orders_mumps_pivots_by_qamd_unless_told_otherwise() -> None:
    ipopt = Ipopt()
    assert ipopt.casadi_options({}, False)["ipopt"]["mumps_pivot_order"] == 6
    assert ipopt.casadi_options({"mumps_pivot_order": 7}, False)["ipopt"]["mumps_pivot_order"] == 7
    assert (
        "mumps_pivot_order" not in ipopt.casadi_options({"linear_solver": "ma27"}, False)["ipopt"]
    )


def test_the_mesh_solver_asks_the_solver_whether_to_tighten() -> None:
    tolerance = Tolerance(1e-6)
    for name, tightens in [("ipopt", True), ("sqpmethod", False), ("scipy-trust-constr", True)]:
        mesh_solver = MeshSolver(SolverSettings(solver=name))
        assert (mesh_solver.tightened(tolerance) is not None) is tightens, name
    given = MeshSolver(SolverSettings(options={"tol": 1e-7}))
    assert given.tightened(tolerance) is None and given.nlp_options(tolerance)["tol"] == 1e-7
    scipy = MeshSolver(SolverSettings(solver="scipy-trust-constr"))
    assert scipy.nlp_options(tolerance) == {"gtol": 1e-8, "barrier_tol": 1e-8}
    assert scipy.tolerance_name == "trust-constr's gtol"


# The status tables.


def test_ipopts_table_and_its_unknown_codes() -> None:
    ipopt = Ipopt()
    assert ipopt.status({"return_status": "Diverging_Iterates"}) is TerminationStatus.NORM_LIMIT
    assert ipopt.status({"return_status": "New_Code", "success": True}).is_success
    assert ipopt.status({"return_status": "New_Code"}) is TerminationStatus.OTHER_ERROR
    assert all(ipopt.status({"return_status": code}) is IPOPT_STATUS[code] for code in IPOPT_STATUS)


def test_trust_constrs_table_is_honest() -> None:
    assert [status for status, mapped in TRUST_CONSTR_STATUS.items() if mapped.is_success] == [1]
    scipy = ScipyTrustConstr()

    def status(**fields: object) -> TerminationStatus:
        return scipy.status(OptimizeResult(x=np.zeros(2), fun=0.0, g=np.zeros(1), **fields))

    assert status(status=0) is TerminationStatus.ITERATION_LIMIT
    assert status(status=2) is TerminationStatus.SLOW_PROGRESS
    assert status(status=3) is TerminationStatus.INTERRUPTED
    assert status(status=4) is TerminationStatus.LOCALLY_INFEASIBLE
    assert status(status=-1) is TerminationStatus.OTHER_ERROR
    assert scipy.status(OptimizeResult(x=[math.nan], fun=0.0, status=1)).name == "NUMERICAL_ERROR"


# SciPy's trust-constr, a backend outside CasADi.


@pytest.mark.parametrize("tolerance", [None, 1e-6])
def test_trust_constr_solves_a_judo_model_to_its_closed_form(tolerance) -> None:
    dop = model(Optimizer(solver="scipy-trust-constr", tolerance=tolerance, intervals=5))
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert abs(dop.objective_value() - 1.0) < 1e-6
    assert "gtol" in dop.summary().solver_message and dop.summary().iterations > 0


def test_trust_constrs_multipliers_have_ipopts_sign() -> None:
    duals = []
    for name in ("ipopt", "scipy-trust-constr"):
        dop = DynModel(Optimizer(solver=name, tolerance=None, intervals=5))
        t = dop.phase("t")
        dop.constraint(initial(t) == 0)
        dop.constraint(final(t) == 1)
        x, u = dop.variable("x", defined_on=t), dop.variable("u", defined_on=t)
        dop.constraint(derivative(x) == u)
        dop.constraint(initial(x) == 1)
        end = dop.constraint(final(x) == 0)
        dop.objective("min", integral(u**2))
        dop.optimize()
        duals.append(dop.dual(end))
    assert abs(duals[0] - 2.0) < 1e-6 and abs(duals[1] - duals[0]) < 1e-6


def test_trust_constr_reports_its_iteration_limit() -> None:
    optimizer = Optimizer(
        solver="scipy-trust-constr", tolerance=None, intervals=5, solver_options={"maxiter": 3}
    )
    dop = model(optimizer)
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.ITERATION_LIMIT


def test_trust_constr_interrupted_returns_its_last_iterate(monkeypatch) -> None:
    raised = []

    def interrupt(iteration: int, *args: object, **kwargs: object) -> None:
        if iteration >= 5 and not raised:  # Ctrl-C at the fifth iteration, once
            raised.append(iteration)
            raise KeyboardInterrupt

    monkeypatch.setattr(progress, "report", interrupt)
    dop = model(Optimizer(solver="scipy-trust-constr", tolerance=None, intervals=5))
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.INTERRUPTED
    assert "interrupted" in dop.summary().solver_message


def test_trust_constr_refuses_options_it_does_not_have_when_the_optimizer_is_made() -> None:
    with pytest.raises(InvalidOption, match="trust-constr has no option 'max_iter'"):
        Optimizer(solver="scipy-trust-constr", solver_options={"max_iter": 5})
    with pytest.raises(InvalidOption, match="trust-constr refused it"):
        Optimizer(solver="scipy-trust-constr", solver_options={"maxiter": "many"})


def test_trust_constr_solves_again_with_a_new_parameter_value_without_building() -> None:
    dop = DynModel(Optimizer(solver=ScipyTrustConstr(), tolerance=None, intervals=5))
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    p = dop.parameter("p", 1.0)
    x, u = dop.variable("x", defined_on=t), dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == p)
    dop.constraint(final(x) == 0)
    dop.objective("min", integral(u**2))
    dop.optimize()
    dop.set_value(p, 2.0)
    dop.optimize()  # the NLP and its CasADi functions of the first solve: u = -2
    assert abs(dop.objective_value() - 4.0) < 1e-6


def chain(optimizer: Optimizer, states: int) -> DynModel:
    """``states`` first-order lags driven by one bounded control, the first from rest to 0.5."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = [dop.variable(f"x{i}", defined_on=t) for i in range(states)]
    u = dop.variable("u", defined_on=t, lower=-50, upper=50)
    for i in range(states):
        dop.constraint(derivative(x[i]) == u - (i + 1) * x[i])
        dop.constraint(initial(x[i]) == 0)
    dop.constraint(final(x[0]) == 0.5)
    dop.objective("min", integral(u**2))
    return dop


def test_many_state_phases_get_mumps_row_column_scaling_and_the_adaptive_barrier() -> None:
    both = {
        "mu_strategy": "adaptive",
        "obj_scaling_factor": MANY_STATES_OBJECTIVE_SCALING,
        "mumps_scaling": 8,
        "mumps_pivtol": 1e-4,
    }
    assert states_options({}, 8) == both
    assert states_options({}, 7) == {}
    # What the user sets is the user's; MUMPS' scaling and pivot tolerance only with MUMPS.
    assert states_options({"mumps_scaling": 77}, 30) == {
        key: value for key, value in both.items() if key != "mumps_scaling"
    }
    assert states_options({"mu_strategy": "monotone"}, 30) == {
        key: value for key, value in both.items() if key != "mu_strategy"
    }
    assert states_options({"mumps_pivtol": 1e-6}, 30) == {
        key: value for key, value in both.items() if key != "mumps_pivtol"
    }
    assert states_options({"obj_scaling_factor": 1.0}, 30) == {
        key: value for key, value in both.items() if key != "obj_scaling_factor"
    }
    assert states_options({"linear_solver": "ma27"}, 30) == {
        "mu_strategy": "adaptive",
        "obj_scaling_factor": MANY_STATES_OBJECTIVE_SCALING,
    }
    dop = chain(Optimizer(), 8)
    assert Ipopt().problem_options({}, dop.problem) == both
    assert CasadiPlugin("sqpmethod").problem_options({}, dop.problem) == {}
    assert ScipyTrustConstr().problem_options({}, dop.problem) == {}


def test_many_state_objective_scaling_keeps_a_control_on_its_bound() -> None:
    # heat_bounded_boundary's control is on its upper bound until t = 0.2 or so. On a fine mesh
    # its bound multipliers are tiny (a node's weight times the width), and IPOPT's
    # complementarity test left the nodes up to tol / z below the bound; the objective's
    # scaling multiplies z (measured here: 1.6e-7 below unscaled, on it within IPOPT's bound
    # relaxation scaled).
    from judo.interesso.switching.junctions import _on_nodes
    from judo.problems.stiff import heat_bounded_boundary

    def below(options: dict[str, float]) -> float:
        mesh = Mesh(tuple(np.linspace(0.0, 0.3, 61)) + (0.6, 1.0), (3,) * 62)
        opt = Optimizer(mesh=mesh, tolerance=None, solver_options={"tol": 1e-10, **options})
        dop = heat_bounded_boundary(opt, states=10)
        dop.optimize()
        assert dop.termination_status() == TerminationStatus.LOCALLY_SOLVED
        ((_, _, trajectory),) = list(_on_nodes(dop.problem, dop.solution, dop.problem.controls))
        times = np.concatenate(trajectory.supports)
        values = np.concatenate(trajectory.node_values)
        return float(np.max(1.5 - values[times < 0.1]))

    unscaled = below({"obj_scaling_factor": 1.0})
    assert unscaled > 1e-8
    assert below({}) < 0.1 * unscaled


def test_one_many_states_threshold_for_the_degree_cap_and_the_mumps_scaling() -> None:
    # PHRefinement's degree cap and IPOPT's scaling start at the same number of states.
    assert PHRefinement().many_states == MANY_STATES
    assert PHRefinement().for_states(MANY_STATES).max_degree < PHRefinement().max_degree
    assert PHRefinement().for_states(MANY_STATES - 1).max_degree == PHRefinement().max_degree
    assert states_options({}, MANY_STATES) and not states_options({}, MANY_STATES - 1)


@pytest.mark.parametrize(
    ("states", "user", "expected"), [(8, {}, 8), (7, {}, None), (8, {"mumps_scaling": 77}, 77)]
)
def test_the_solve_of_a_many_state_phase_takes_the_scaling_under_the_users_options(
    solve_options: list[dict], states: int, user: dict, expected: int | None
) -> None:
    dop = chain(Optimizer(intervals=4, tolerance=None, solver_options=user), states)
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert [options.get("mumps_scaling") for options in solve_options] == [expected]
