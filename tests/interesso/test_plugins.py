"""The NLP plugins other than IPOPT: silenced unless verbose, statuses mapped, a failure inside
the solve an honest status naming the plugin, and the plugins that cannot run refused when the
optimizer is made."""

import pytest

from judo import InvalidOption, TerminationStatus
from judo.interesso import Optimizer
from judo.interesso.solvers.plugins import REFUSED, plugin_options, plugin_status
from tests.examples.test_seed_examples import load


def cart_pole(**options):
    dop, _ = load("cart_pole").build(Optimizer(tolerance=None, intervals=10, **options))
    return dop


@pytest.mark.parametrize("solver", ["fatrop", "bonmin"])
def test_a_plugin_solves_the_cart_pole_silently_unless_verbose(solver, capfd) -> None:
    for verbose in (False, True):
        dop = cart_pole(solver=solver, verbose=verbose)
        capfd.readouterr()
        dop.optimize()
        printed = capfd.readouterr()
        assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
        assert abs(dop.objective_value() - 58.68063409800) < 1e-6  # IPOPT's on this mesh
        assert bool((printed.out + printed.err).strip()) is verbose, (solver, printed)


def test_a_plugin_that_raises_inside_its_solve_is_an_honest_status() -> None:
    # sqpmethod's QP solver raises on the cart-pole's first QP when told to.
    dop = cart_pole(solver="sqpmethod", solver_options={"qpsol_options": {"error_on_fail": True}})
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.OTHER_ERROR
    assert "the sqpmethod plugin raised" in dop.summary().solver_message


@pytest.mark.parametrize("solver", sorted(REFUSED) + ["blocksqp", "knitro", "no_such_solver"])
def test_a_plugin_that_cannot_run_here_is_refused_when_the_optimizer_is_made(solver) -> None:
    with pytest.raises(InvalidOption, match=rf"Optimizer\(solver='{solver}'.*'ipopt'"):
        Optimizer(solver=solver)


def test_an_unknown_option_of_a_plugin_is_named() -> None:
    with pytest.raises(InvalidOption, match="the sqpmethod plugin has no option"):
        Optimizer(solver="sqpmethod", solver_options={"max_itr": 3})


def test_the_unified_status_of_casadi_is_mapped() -> None:
    limited = {"success": False, "unified_return_status": "SOLVER_RET_LIMITED"}
    assert plugin_status("uno", limited) is TerminationStatus.ITERATION_LIMIT
    assert plugin_status("x", {"success": False}) is TerminationStatus.OTHER_ERROR
    assert plugin_status("x", {"return_status": "Maximum_Iterations_Exceeded"}).name == (
        "ITERATION_LIMIT"
    )
    assert plugin_options("qrsqp", {"qpsol_options": {"x": 1}})["qpsol_options"] == {
        "error_on_fail": False,
        "x": 1,
    }


# Every nlpsol plugin CasADi ships (libcasadi_nlpsol_*), whether or not it loads here.
PLUGINS = ["alpaqa", "ampl", "blocksqp", "bonmin", "ccopt", "conopt", "fatrop",
           "feasiblesqpmethod", "ipopt", "knitro", "madnlp", "qrsqp", "scpgen", "sleqp",
           "snopt", "sqpmethod", "uno", "worhp"]  # fmt: skip


@pytest.mark.parametrize("solver", PLUGINS)
def test_every_plugin_is_solved_through_cleanly_or_refused(solver, capfd) -> None:
    from judo import DynModel, JudoError, derivative, final, initial, integral

    try:
        optimizer = Optimizer(solver=solver, tolerance=None, intervals=4)
    except JudoError as error:
        assert isinstance(error, InvalidOption) and f"solver={solver!r}" in str(error)
        return
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-5, upper=5)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == 0)
    dop.constraint(final(x) == 1)
    dop.objective("min", integral(u**2))
    capfd.readouterr()
    dop.optimize()  # never raises: a status
    printed = capfd.readouterr()
    assert not (printed.out + printed.err).strip(), (solver, printed)
    status = dop.termination_status()
    assert status.name != "OPTIMIZE_NOT_CALLED" and dop.summary().solver_message
    if status is TerminationStatus.LOCALLY_SOLVED:
        assert abs(dop.objective_value() - 1.0) < 1e-4, solver  # qrsqp: 9.5e-6, its own tol
