"""The refinement loop's policies: the floor of the NLP solver's error, found interval by
interval, tightens IPOPT's tol before the error stalls."""

from __future__ import annotations

import math

import numpy as np

from judo import TerminationStatus
from judo.interesso import Optimizer
from judo.interesso.mesh import Mesh
from judo.interesso.refinement.policies import floored
from judo.problems import problem
from judo.problems._runner import optimizer_options
from judo.problems.stiff import heat_bounded_boundary
from tests.examples.test_seed_examples import load

# The 10-state optimum of hand-written Hermite-Simpson collocation converged on graded meshes
# (benchmarks/references/_heat_expert.py, 200 and 400 intervals 1.4e-9 apart, IPOPT tol
# 1e-10; benchmarks/README.md, heat_growth.py).
HEAT_10_STATES = 0.121126533308
# The shuttle's maximal crossrange in rad: 34.1411842692 degrees, hand-written Opti Radau(5)
# on 500 intervals (benchmarks/problems.py; Betts (2010), example 6.1, publishes 34.1412).
SHUTTLE_CROSSRANGE = math.radians(34.1411842692)


def test_the_stiff_many_state_problem_meets_its_tolerance_with_the_defaults() -> None:
    # IPOPT's adaptive barrier and MUMPS' row and column scaling on its 10-state phase.
    dop = heat_bounded_boundary(Optimizer(), states=10)
    dop.optimize()
    summary = dop.summary()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED, str(summary)
    assert summary.accuracy is not None and summary.accuracy.met, str(summary)
    assert abs(dop.objective_value() - HEAT_10_STATES) < 1e-6 * HEAT_10_STATES


def test_refined_intervals_whose_error_did_not_fall_are_counted() -> None:
    before = Mesh.uniform(4, 3)
    mesh = Mesh((0.0, 0.125, 0.25, 0.5, 0.75, 1.0), (3, 3, 4, 3, 3))
    errors_before = np.array([1e-3, 4e-6, 3e-6, 2e-6])
    # Halves of the first interval: one fell 100-fold, one did not (the halves count as
    # refined); the second raised 3 -> 4 and did not fall; the last two untouched.
    errors = np.array([1e-5, 8e-4, 3.5e-6, 2.5e-6, 1e-7])
    assert floored(mesh, errors, before, errors_before, 1e-6) == (2, 4)


def test_nothing_is_floored_before_a_first_refinement() -> None:
    mesh = Mesh.uniform(3, 3)
    assert floored(mesh, np.array([1e-3, 1e-3, 1e-9]), None, None, 1e-6) == (0, 2)


def test_a_stiff_problem_tightens_the_tol_at_its_floor_and_meets_the_tolerance() -> None:
    # Observed: 23 of 32 intervals over the tolerance floored on the fourth mesh (79
    # intervals), tol 1e-10 from the fifth solve on, 9.3e-7 met after 6 solves and 60
    # iterations, J 1.8e-8 off. Before, the error stalled at 3e-6 to 6e-6 for three more
    # meshes, then Stall tightened the tol: 9 solves, 101 iterations. Under IPOPT's monotone
    # barrier and the objective unscaled: the default's adaptive barrier on a phase of 10
    # states met the tolerance at tol 1e-8 (40 iterations) without the floor showing, and so
    # does the default's objective scaling (the floor was the control's distance from its
    # bound that IPOPT's complementarity test leaves, solvers/ipopt.py).
    options = {"mu_strategy": "monotone", "obj_scaling_factor": 1.0}
    optimizer = Optimizer(solver_options=options)
    dop = heat_bounded_boundary(optimizer, states=10)
    dop.optimize()
    summary = dop.summary()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED, str(summary)
    assert summary.accuracy is not None and summary.accuracy.met
    assert any("did not fall" in note for note in summary.notes), str(summary)
    assert abs(dop.objective_value() - HEAT_10_STATES) < 1e-6 * HEAT_10_STATES


def test_the_shuttles_last_mesh_is_solved_below_the_nlp_solvers_floor() -> None:
    # At IPOPT's tol 1e-8 the interval at the shuttle's end, raised from degree 3 to 10,
    # measured 2.03e-6; the same mesh solved cold, 4.1e-6 at tol 1e-8 and 2.2e-8 at 1e-10
    # (the bank angle barely moves the objective there; benchmarks/README.md, branch mesh6).
    # Its halves solved at 1e-8 met the tolerance at 9.5e-7 by that floor's chance (cold:
    # 1.88e-6, benchmarks/predictions.py --floor); at 1e-10 the error is the mesh's own.
    # The raise to the cap is predicted at 7.8e-7, near the tolerance: its mesh is solved at
    # 1e-10 at once (Refine, ph.near_cap_raises), 3 meshes where the miss seen first took 4.
    space_shuttle = load("space_shuttle")
    dop, _ = space_shuttle.build(Optimizer())
    dop.optimize()
    summary = dop.summary()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED, str(summary)
    assert any("predicted error within" in note for note in summary.notes), str(summary)
    assert len(summary.refinement) == 3, str(summary)
    assert summary.accuracy is not None and summary.accuracy.max_error < 5e-7, str(summary)
    assert abs(dop.objective_value() - SHUTTLE_CROSSRANGE) < 1e-6 * SHUTTLE_CROSSRANGE


# The min-fuel double integrator's optimum in closed form, 3 - sqrt(5): a bang-off-bang control
# switching at (3 - sqrt(5)) / 2 and its mirror (judo/problems/nonsmooth.py).
MIN_FUEL = 3.0 - math.sqrt(5.0)


def test_a_stall_far_over_the_tolerance_refines_the_mesh_and_meets_it() -> None:
    # Lobatto(3) on 10 intervals: the error stalled at 6.7e-2, and two tighter tols (1e-10,
    # 1e-12) left it there, taking two refinements; the loop ended OTHER_LIMIT at 1.1e-2.
    case = problem("min_fuel_double_integrator")
    dop = case.build(Optimizer(**optimizer_options(case, "lobatto", 3, 10, None, None)))
    dop.optimize()
    summary = dop.summary()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED, str(summary)
    assert summary.accuracy is not None and summary.accuracy.met, str(summary)
    assert not any("tightened" in note for note in summary.notes), str(summary)
    assert abs(dop.objective_value() - MIN_FUEL) < 1e-6 * MIN_FUEL
