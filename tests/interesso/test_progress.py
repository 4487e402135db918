"""Live progress: silent by default in scripts, one line per mesh with progress=True."""

import pytest

from judo import DynModel, InvalidOption, derivative, final, initial, integral, interesso
from judo.interesso.solving import progress


def _model(optimizer):
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == -x + u)
    dop.constraint(initial(x) == 1)
    dop.objective("min", integral(x**2 + u**2))
    return dop


def test_a_script_is_silent_by_default(capsys):
    dop = _model(interesso.Optimizer())
    dop.optimize()
    captured = capsys.readouterr()
    assert captured.err == "" and captured.out == ""
    assert not progress.in_notebook()


def test_progress_shows_each_mesh_with_iteration_objective_infeasibility_and_time(capsys):
    dop = _model(interesso.Optimizer(progress=True, intervals=4, points=interesso.RadauIIA(3)))
    dop.optimize()
    lines = capsys.readouterr().err.strip().splitlines()
    steps = len(dop.summary().refinement)
    labels = {line.split("  iter")[0] for line in lines}
    checks = {label for label in labels if " check: " in label}
    assert len(labels - checks) == steps  # one line (label) per mesh solved
    assert len(checks) == 1  # and one for the check on halved meshes
    assert all(line.startswith("judo refinement ") for line in lines)
    last = [line for line in lines if " check: " not in line][-1]  # the last mesh's own
    iterations = dop.summary().refinement[-1].solver_iterations
    assert f"iter {iterations:4d}" in last and "objective" in last and "infeasibility" in last
    assert last.endswith(" s")


@pytest.mark.parametrize("solver", ["ipopt", "scipy-trust-constr"])
def test_progress_shows_a_maximised_objective_with_its_sign(capsys, solver):
    # max x(1) with x' = u, |u| <= 1, x(0) = 0: the optimum is x(1) = 1 (u = 1 throughout).
    optimizer = interesso.Optimizer(
        progress=True, intervals=4, points=interesso.RadauIIA(3), solver=solver, tolerance=None
    )
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) == 1)
    x = dop.variable("x", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == 0)
    dop.objective("max", final(x))
    dop.optimize()
    last = capsys.readouterr().err.strip().splitlines()[-1]
    shown = float(last.split("objective")[1].split()[0])
    assert shown == pytest.approx(1.0, abs=1e-5)  # not -1: the NLP minimises -x(1)


def test_progress_leaves_the_solution_unchanged():
    quiet, shown = _model(interesso.Optimizer()), _model(interesso.Optimizer(progress=True))
    quiet.optimize()
    shown.optimize()
    assert quiet.objective_value() == shown.objective_value()


def test_progress_is_checked_when_the_optimizer_is_made():
    with pytest.raises(InvalidOption, match="progress"):
        interesso.Optimizer(progress="yes")
