"""The certificate's checks (issue 32): a met solve's objective confirmed on halved meshes,
and the Hamiltonian of a free-time phase constant.

The references are closed forms: Bryson-Denham's (``judo.problems.random``, checked without
judo in tests/problems/test_random_families.py), the brachistochrone's and the rest-to-rest
cubic's.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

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


def test_a_bang_bang_phase_is_measured_by_its_hamiltonian_along_its_arcs() -> None:
    # Its control sits at its bounds; H is constant along each bang arc and continuous across
    # the switch the NLP places on a free boundary.
    dop = problem("double_integrator_min_time").build(Optimizer())
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert 0.0 <= dop.summary().accuracy.errors["hamiltonian"] <= 1e-6
    optimum = problem("double_integrator_min_time").optimum
    assert math.isclose(dop.objective_value(), optimum, rel_tol=1e-6)


def bang_bang(optimizer: Optimizer) -> DynModel:
    """min tf, x'' = u, |u| <= 1, from (1, 0) to rest at 0: u = -1 then +1, the switch at
    t = 1, T* = 2."""
    dop = DynModel(optimizer)
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 10)
    x, v = dop.variable("x", defined_on=t), dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == u)
    for condition in (initial(x) == 1, initial(v) == 0, final(x) == 0, final(v) == 0):
        dop.constraint(condition)
    dop.objective("min", final(t))
    dop.warmstart(final(t), 3.0)
    return dop


def _solved_on(mesh: Mesh, options: dict | None = None):  # noqa: ANN202
    dop = bang_bang(Optimizer(tolerance=None))
    on = MeshSolver(SolverSettings(options=options or {})).on([mesh], Tolerance(None), RadauIIA)
    return dop._problem, Collocation().solve_on_mesh(dop._problem, on, False)


@pytest.mark.parametrize("iterations, low, high", [(8, 1e-4, 1.0), (None, 0.0, 1e-8)])
def test_a_bang_bang_solve_stopped_short_varies_its_hamiltonian(iterations, low, high) -> None:
    # Stopped by IPOPT's iteration limit at T = 2.037 (T* = 2), H varies by 1e-3 (counted)
    # along the bang arcs; converged, by 2.5e-9, the switch on a mesh boundary.
    options = {} if iterations is None else {"max_iter": iterations}
    user, solved = _solved_on(Mesh.uniform(4, 4), options)
    found = deviations(user, solved)
    assert set(found) == {0}
    assert low <= float(found[0].max()) <= high, found[0]


@pytest.mark.parametrize("boundaries", [(0.0, 0.3, 0.6, 1.0), (0.0, 0.2, 0.45, 1.0)])
def test_a_free_boundary_held_short_of_its_switch_is_caught_by_the_hamiltonian(boundaries) -> None:
    # The control pinned at -1 before the free boundary and at +1 after it: the NLP moves
    # the boundary to the end of its window, short of the switch at tau = 1/2, and the solve is
    # LOCALLY_SOLVED with T 4.7 % and 14 % above T* = 2. H, continuous across a switch the NLP
    # places, jumps there by 3e-3 to 6e-3 of its terms (counted): not met.
    mesh = Mesh(
        boundaries, (4, 4, 4), free=(1,), pins=((0, 0, -1.0, "nodes"), (1, 0, 1.0, "nodes"))
    )
    user, solved = _solved_on(mesh)
    assert solved.status is TerminationStatus.LOCALLY_SOLVED
    assert solved.solution.objective_value > 2.0 * (1 + 1e-2)
    assert float(deviations(user, solved)[0].max()) > 1e-3


def test_an_interval_holding_an_unplaced_switch_is_left_out_of_the_hamiltonian() -> None:
    # On 5 intervals the switch (tau = 1/2) falls inside the third: the discrete H jumps there
    # (6.3e-4, counted, measured over the whole phase), a mesh error the dynamics' own
    # measure refines. Along the bang arcs either side it is constant to 1e-9.
    user, solved = _solved_on(Mesh.uniform(5, 4))
    deviation = deviations(user, solved)[0]
    assert deviation[2] == 0.0
    assert float(deviation.max()) <= 1e-8, deviation


def test_a_switch_on_a_fixed_boundary_does_not_fail_a_right_answer() -> None:
    # bang_bang_min_time #241 of the random families: the switch point refinement's free
    # boundary is rejected (a pin's multiplier of the wrong sign), so the switch sits on a fixed
    # boundary. With every control node at a bound (from 44 intervals on, when H's jump was
    # counted) the NLP's active constraints outnumber its variables and its multipliers are not
    # unique: H's jump across the switch (5e-4 to 1e-3 of its terms on 44 to 158 intervals) is
    # no first-order condition of the discrete problem. Counted, this right answer (6e-9 off)
    # ended OTHER_LIMIT; measured along the arcs either side, it is met on 20 intervals.
    instance = draw("bang_bang_min_time", 241)
    dop = instance.problem().build(Optimizer())
    dop.optimize()
    summary = dop.summary()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED, summary.notes
    assert summary.accuracy.met and summary.accuracy.errors["hamiltonian"] <= 1e-6
    assert math.isclose(dop.objective_value(), instance.optimum, rel_tol=1e-6)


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


def test_a_start_near_a_solution_runs_mumps_without_its_matching_for_plain_solves() -> None:
    from judo.interesso import Collocation, IntegratedResiduals
    from judo.interesso.refinement.context import Loop
    from judo.interesso.solvers.ipopt import Ipopt

    def near(method, options=None, states=2):
        settings = SimpleNamespace(nlp_solver=Ipopt(), options=options or {})
        problem = SimpleNamespace(most_states=lambda: states)
        loop = SimpleNamespace(solver=SimpleNamespace(settings=settings), problem=problem)
        return Loop.near_options(loop, SimpleNamespace(method=method))

    assert near(Collocation()) == {"mumps_permuting_scaling": 0}
    assert near(IntegratedResiduals("alternating")) == {}  # its residual step is another NLP
    assert near(Collocation(), {"mumps_permuting_scaling": 7}) == {}  # the user's choice
    assert near(Collocation(), states=8) == {}  # many states: MUMPS' row and column scaling


def test_gauss_costates_do_not_measure_h_on_a_phase_held_by_a_path_equality() -> None:
    # goddard_three_phase's singular arc holds its states on the singular surface by a path
    # equality. On Gauss(3) x 10 its Gauss costates gave an H that varied by all of its terms
    # where the solve was right (7.6e-9 off Betts' 18550.872), and the refinement went on to
    # OTHER_LIMIT; RadauIIA's give a constant H there (within 4e-8 of its terms).
    from judo.problems import problem
    from judo.problems._runner import solve_row

    row = solve_row(problem("goddard_three_phase"), "gauss", 3, 10)
    assert row.verdict == "PASS" and row.status == "LOCALLY_SOLVED", row


def _split_one_by_one(mesh: Mesh, points) -> Mesh:  # noqa: ANN001
    """Mesh.split_at as it was written first: each point inserted in turn, skipped within
    1e-12 of an edge or of a point inserted before (quadratic in the intervals)."""
    edges, degrees = list(mesh.boundaries), list(mesh.degrees)
    for point in sorted(float(p) for p in points):
        if min(abs(e - point) for e in edges) < 1e-12:
            continue
        k = int(np.searchsorted(edges, point)) - 1
        edges.insert(k + 1, point)
        degrees.insert(k + 1, degrees[k])
    return mesh if len(edges) == len(mesh.boundaries) else Mesh(tuple(edges), tuple(degrees))


def test_split_at_and_halving_equal_inserting_the_points_one_by_one() -> None:
    # Mesh.split_at places its points at once (halved() on 100 intervals 1.3 -> 0.3 ms): the
    # same mesh as one by one, points near an edge or near each other included.
    rng = np.random.default_rng(5)
    for count in (1, 2, 7, 40):
        cuts = np.sort(rng.random(count - 1))
        edges = np.concatenate(([0.0], cuts, [1.0]))
        degrees = tuple(int(d) for d in rng.integers(1, 8, count))
        mesh = Mesh(tuple(edges.tolist()), degrees, guards=(0,))
        middles = 0.5 * (edges[:-1] + edges[1:])
        assert halved(mesh) == _split_one_by_one(mesh.unpinned(), middles.tolist())
        points = [*rng.random(5), edges[-2] + 4e-13, 0.3, 0.3 + 6e-13, 0.3 + 1.2e-12]
        split = mesh.split_at(points)
        assert split == _split_one_by_one(mesh, points)
        assert all(type(b) is float for b in split.boundaries)
        assert all(type(d) is int for d in split.degrees)
    assert mesh.split_at([]) is mesh and mesh.split_at([edges[3] + 1e-13]) is mesh
    narrow = Mesh((0.0, 1e-12, 1.0), (3, 3))  # an interval too narrow to split
    assert halved(narrow) == _split_one_by_one(narrow, [0.5e-12, 0.5 + 0.5e-12])


@pytest.mark.parametrize("free", [False, True])
def test_the_hamiltonians_slopes_are_made_only_where_a_time_is_free(free) -> None:
    # The integrals' slopes are two symbolic Jacobians (1 ms of a Bryson-Denham solve): a
    # phase of fixed times has no Hamiltonian measured, and nothing is made for it.
    dop, t = free_time_decay(Optimizer(tolerance=None))
    if not free:
        dop.constraint(final(t) == 2.0)
    on = MeshSolver(SolverSettings()).on([Mesh.uniform(4, 3)], Tolerance(None), RadauIIA)
    solved = Collocation().solve_on_mesh(dop._problem, on, False)
    made = []
    maker = solved.transcription._slopes_maker
    assert maker is not None
    solved.transcription.make_integral_slopes(lambda: made.append(1) or maker())
    found = deviations(dop._problem, solved)
    assert bool(found) is free and len(made) == int(free)


def _spy_checks(monkeypatch) -> tuple[list, list]:
    """Each check's decision, and each trajectory read back while a check runs."""
    import judo.interesso.refinement.check as check
    from judo.interesso.transcription.solution import PiecewisePolynomial

    decisions, reads, inside = [], [], []
    after, for_state = check.Check.after, PiecewisePolynomial.for_state

    def spied_after(self, *arguments, **keywords):
        inside.append(True)
        try:
            decisions.append(after(self, *arguments, **keywords))
        finally:
            inside.pop()
        return decisions[-1]

    def spied_for_state(*arguments, **keywords):
        reads.append(bool(inside))
        return for_state(*arguments, **keywords)

    monkeypatch.setattr(check.Check, "after", spied_after)
    monkeypatch.setattr(PiecewisePolynomial, "for_state", staticmethod(spied_for_state))
    return decisions, reads


def test_a_passing_check_reads_nothing_back_from_its_solve(monkeypatch) -> None:
    # Where the objectives agree, the check's status and objective decide: its trajectories,
    # costates and accuracy are not read (issue 28: the check's cost), and the solve stands.
    decisions, reads = _spy_checks(monkeypatch)
    dop = problem("brachistochrone").build(Optimizer())
    dop.optimize()
    checks = [decision for decision in decisions if decision is not None]
    assert len(checks) == 1 and checks[0].solved.checked is not None  # the check's NLP kept
    assert any(reads) is False and reads  # the solves' trajectories, not the check's
    notes = dop.summary().notes
    assert any("the solve stands (the check's own accuracy not assessed" in n for n in notes)
    assert 0.0 <= dop.summary().accuracy.errors["check"] <= 1e-6


def test_a_failing_check_goes_on_from_its_solve_read_back_with_the_change(monkeypatch) -> None:
    # The brachistochrone's check made to fail (its change counted 1 larger): the refinement
    # goes on from the check's solve, read back and assessed, the objective's change on the
    # halved mesh in its accuracy exactly as the check measured it (here 3e-13: met, that
    # solve is reported).
    import judo.interesso.refinement.check as check

    decisions, reads = _spy_checks(monkeypatch)
    measured, changes = check._objective_change, []

    def moved(again, objective):
        changes.append(measured(again, objective))
        return changes[-1] + (1.0 if len(changes) == 1 else 0.0)

    monkeypatch.setattr(check, "_objective_change", moved)
    dop = problem("brachistochrone").build(Optimizer())
    dop.optimize()
    failed = [decision for decision in decisions if decision is not None and decision.append]
    assert len(failed) == 1 and any(reads) and len(changes) == 1
    accuracy = failed[0].solved.solution.accuracy
    assert accuracy.objective_change == accuracy.errors["objective"] == changes[0] < 1e-6
    assert failed[0].solved.solution.trajectories and failed[0].solved.accuracy
    assert failed[0].state.checks == (changes[0] + 1.0,)
    summary = dop.summary()
    assert any("not met, the refinement goes on" in note for note in summary.notes)
    assert summary.refinement[-1].intervals == 40 and summary.accuracy.met  # the check's solve
    assert math.isclose(dop.objective_value(), problem("brachistochrone").optimum, rel_tol=1e-6)
