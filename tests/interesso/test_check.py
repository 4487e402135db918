"""The certificate's checks (issue 32): a met solve's objective confirmed on halved meshes,
and the Hamiltonian of a free-time phase constant.

The references are closed forms: Bryson-Denham's (``judo.problems.random``, checked without
judo in tests/problems/test_random_families.py), the brachistochrone's and the rest-to-rest
cubic's.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from judo import DynModel, TerminationStatus, derivative, final, initial, integral, phase_final
from judo.interesso import Mesh, Optimizer
from judo.interesso.assessment.hamiltonian import deviations
from judo.interesso.assessment.tolerance import Tolerance
from judo.interesso.methods import Collocation
from judo.interesso.points import RadauIIA
from judo.interesso.refinement.check import halved
from judo.interesso.solving.meshsolve import MeshSolver, SolverSettings
from judo.problems import problem
from judo.problems.random import draw
from judo.problems.random._runner import solve_instance


def test_halving_splits_every_interval_and_drops_pins_and_free_boundaries() -> None:
    mesh = Mesh((0.0, 0.2, 1.0), (3, 5), free=(1,), pins=((1, 0, 1.0, "nodes"),))
    split = halved(mesh)
    assert split.boundaries == (0.0, 0.1, 0.2, 0.6, 1.0)
    assert split.degrees == (3, 3, 5, 5)
    assert split.free == () and split.pins == ()


def test_a_coarse_first_mesh_in_small_units_is_not_certified_before_the_check_agrees() -> None:
    # Bryson-Denham with l = 0.07 v0 T in a time unit of 0.036: the first mesh's assessed
    # accuracy was 2.2e-7 with the objective 2.2e-5 below the closed form (a false
    # certificate), until the halved mesh's check (the objective moved by 1.6e-5) refined
    # further. With the state x (at most l = 0.0024) measured against its own bound rather than
    # against 1 (assessment.accuracy.state_floors), the first mesh's error is 4.6e-5 by
    # itself; the check confirms the last solve.
    instance = draw("bryson_denham", 425)
    row = solve_instance(instance, max_wall_time=20.0)
    assert row.verdict == "PASS", row
    dop = instance.problem().build(Optimizer())
    dop.optimize()
    summary = dop.summary()
    assert summary.refinement[0].max_error > 10 * instance.tolerance, summary.refinement[0]
    assert any("the solve stands" in note for note in summary.notes), summary.notes


def test_the_check_confirms_the_reported_solve_and_check_false_skips_it() -> None:
    checked = problem("brachistochrone").build(Optimizer())
    checked.optimize()
    plain = problem("brachistochrone").build(Optimizer(check=False))
    plain.optimize()
    for dop in (checked, plain):
        assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
        assert math.isclose(dop.objective_value(), problem("brachistochrone").optimum, rel_tol=1e-6)
    # The same solve is reported, its objective's move on the halved mesh counted.
    assert checked.summary().refinement[-1].intervals == plain.summary().refinement[-1].intervals
    assert 0.0 <= checked.summary().accuracy.errors["check"] <= 1e-6
    assert "check" not in plain.summary().accuracy.errors
    assert not any(n.startswith("checked on") for n in plain.summary().notes)
    assert any(n.startswith("checked on") for n in checked.summary().notes)


def rest_to_rest(optimizer: Optimizer) -> tuple[DynModel, object]:
    """min int (1 + u^2 / 2), x'' = u, rest at 0 to rest at 1, tf free: T* = 18^(1/4)."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 10)
    x, v = dop.variable("x", defined_on=t), dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for condition in (initial(x) == 0, initial(v) == 0, final(x) == 1, final(v) == 0):
        dop.constraint(condition)
    dop.objective("min", integral(1 + u**2 / 2))
    dop.warmstart(final(t), 2.0)
    return dop, t


def test_a_free_time_phase_is_measured_by_its_hamiltonian() -> None:
    dop, t = rest_to_rest(Optimizer())
    dop.optimize()
    accuracy = dop.summary().accuracy
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert math.isclose(phase_final(t), 18**0.25, rel_tol=1e-6)
    assert "hamiltonian" in accuracy.errors
    assert accuracy.errors["hamiltonian"] <= 1e-6


def free_time_decay(optimizer: Optimizer) -> tuple[DynModel, object]:
    """min int (1 + x^2 + u^2), x' = u, x(0) = 1, x(tf) = 0, tf free: H = 1 + x^2 - u^2 = 0
    gives x' = -sqrt(1 + x^2), so asinh(x) falls at unit rate and tf = asinh(1)."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 10)
    x, u = dop.variable("x", defined_on=t), dop.variable("u", defined_on=t)
    dop.constraint(derivative(x) == u)
    dop.constraint(initial(x) == 1)
    dop.constraint(final(x) == 0)
    dop.objective("min", integral(1 + x**2 + u**2))
    dop.warmstart(final(t), 2.0)
    return dop, t


@pytest.mark.parametrize("intervals, low, high", [(1, 1e-7, 1.0), (20, 0.0, 1e-8)])
def test_the_hamiltonians_deviation_falls_with_the_mesh(intervals, low, high) -> None:
    # One solve on a fixed mesh of degree 3: on 1 interval the costate of the asinh decay is
    # still off; on 20 its Hamiltonian is constant to 1e-6 of its terms (1e-8 counted over 100).
    dop, _ = free_time_decay(Optimizer(tolerance=None))
    on = MeshSolver(SolverSettings()).on([Mesh.uniform(intervals, 3)], Tolerance(None), RadauIIA)
    solved = Collocation().solve_on_mesh(dop._problem, on, False)
    found = deviations(dop._problem, solved)
    assert set(found) == {0}
    assert low <= float(found[0].max()) <= high, found[0].max()


def test_the_free_time_decay_is_met_with_its_hamiltonian_measured() -> None:
    dop, t = free_time_decay(Optimizer())
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert math.isclose(phase_final(t), math.asinh(1.0), rel_tol=1e-6)
    assert dop.summary().accuracy.errors["hamiltonian"] <= 1e-6


def test_a_bang_bang_phase_is_not_measured_by_its_hamiltonian() -> None:
    # Its controls sit at their bounds, where collocation's costates are not accurate to the
    # tolerance (3e-3 on 20 intervals): the check would refine without end.
    dop = problem("double_integrator_min_time").build(Optimizer())
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert "hamiltonian" not in dop.summary().accuracy.errors
    assert np.isfinite(dop.objective_value())


def test_a_check_out_of_its_budget_is_made_on_the_other_point_family(monkeypatch) -> None:
    # On goddard_three_phase at RadauIIA(3) x 50 the halved mesh's NLP took MUMPS minutes to
    # factor (its workspace doubled three times at the first iteration); the check is then
    # made on Gauss points on the solve's own meshes. Here the halved check is given no time.
    import judo.interesso.refinement.check as check

    budgets = iter([{"max_wall_time": 1e-9}])
    monkeypatch.setattr(check, "_budget", lambda loop, solved: next(budgets, {}))
    dop = problem("brachistochrone").build(Optimizer())
    dop.optimize()
    notes = dop.summary().notes
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED, notes
    assert any("TIME_LIMIT; on Gauss points on the solve's meshes instead" in n for n in notes)
    assert any("the solve stands" in note for note in notes), notes
    assert math.isclose(dop.objective_value(), problem("brachistochrone").optimum, rel_tol=1e-6)
