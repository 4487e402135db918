"""Tests of the switch point refinement: free mesh boundaries, pins and guards."""

import math

import numpy as np
import pytest

from judo import InvalidOption
from judo.interesso import Optimizer
from judo.interesso.mesh import Mesh
from judo.interesso.switching.free_boundaries import freed
from judo.interesso.switching.guards import guarded
from judo.interesso.switching.switches import Switch
from judo.interface.switches import ConstraintSource, VariableSource
from judo.problems import problem

U = VariableSource(0, "u")  # the control of the hand-made switches
C = ConstraintSource(7, "c")  # the path constraint of the hand-made junctions


def test_a_free_boundary_moves_to_an_irrational_switch() -> None:
    # x'' = u from v(0) = 1 to rest at the origin in least time: u = -1 until
    # sqrt(3/2) - 1, then +1 (no mesh of bisections has a boundary there).
    dop = problem("double_integrator_irrational_switch").build(Optimizer())
    dop.optimize()
    summary = dop.summary()
    assert dop.termination_status().name == "LOCALLY_SOLVED"
    assert len(summary.refinement) <= 3
    switch = math.sqrt(1.5) - 1
    (record,) = summary.refinement[-1].meshes.values()
    assert np.min(np.abs(record.boundaries - switch)) < 1e-7
    assert [s.time for s in dop.solution.switches] == [pytest.approx(switch, abs=1e-7)]
    assert dop.objective_value() == pytest.approx(
        problem("double_integrator_irrational_switch").optimum, rel=1e-7
    )


def test_a_kink_is_found_by_the_arc_meeting_the_bound() -> None:
    # saturated_min_energy: the control is at its bound on a middle arc, with kinks at
    # 1/2 -+ sqrt(0.15); the free boundaries and the continuity rows find them to 1e-6.
    dop = problem("saturated_min_energy").build(Optimizer())
    dop.optimize()
    assert dop.termination_status().name == "LOCALLY_SOLVED"
    times = sorted(s.time for s in dop.solution.switches)
    assert times == pytest.approx([0.5 - math.sqrt(0.15), 0.5 + math.sqrt(0.15)], abs=1e-6)
    assert len(dop.summary().refinement) <= 4


def test_state_bounds_are_held_between_the_nodes_where_they_were_left() -> None:
    # Bryson-Denham with l = 1/9: without guards the polynomial x overshoots l between the
    # nodes that touch it, and the objective came out 3.1e-6 below the optimum 4.
    dop = problem("bryson_denham_ninth").build(Optimizer())
    dop.optimize()
    assert dop.termination_status().name == "LOCALLY_SOLVED"
    assert abs(dop.objective_value() - 4.0) / 4.0 < 1e-6
    x = dop.variables()[0]
    times = np.linspace(0.0, 1.0, 4001)
    assert np.max(dop.dyn_value(x)(times)) - 1 / 9 < 1e-6


def test_freed_pins_both_sides_of_a_bang_bang_switch_and_one_of_a_kink() -> None:
    mesh = Mesh((0.0, 0.25, 0.5, 0.75, 1.0), (3, 3, 3, 3))
    rows = {0: (0, -1.0, 1.0)}  # by the control's index
    bang = freed(mesh, [Switch(0.5, U, "bang-bang", 1.0, -1.0)], 0.0, 1.0, rows)
    assert bang.free == (2,) and bang.pins == ((1, 0, 1.0, "nodes"), (2, 0, -1.0, "nodes"))
    kink = freed(mesh, [Switch(0.5, U, "kink", 1.0, 0.8)], 0.0, 1.0, rows)
    assert kink.free == (2,) and kink.pins == ((1, 0, 1.0, "nodes"), (2, 0, 1.0, "start"))
    # Off a boundary, or with another switch inside a pinned interval: nothing.
    assert freed(mesh, [Switch(0.4, U, "bang-bang", 1.0, -1.0)], 0.0, 1.0, rows) == mesh
    two = [Switch(0.5, U, "bang-bang", 1.0, -1.0), Switch(0.6, U, "bang-bang", -1.0, 1.0)]
    assert freed(mesh, two, 0.0, 1.0, rows).free == ()


def test_freed_holds_a_path_constraint_active_beside_its_kink() -> None:
    mesh = Mesh((0.0, 0.25, 0.5, 0.75, 1.0), (3, 3, 3, 3))
    paths = {7: (1, -math.inf, 0.0)}  # by the constraint's key
    # Active (at its upper bound 0) before the junction, inactive after.
    exit_ = Switch(0.5, C, "kink", 0.0, -0.3)
    held = freed(mesh, [exit_], 0.0, 1.0, {}, paths)
    assert held.free == (2,) and held.path_pins == ((1, 1, 0.0),) and held.pins == ()
    entry = Switch(0.5, C, "kink", -0.3, 0.0)
    assert freed(mesh, [entry], 0.0, 1.0, {}, paths).path_pins == ((2, 1, 0.0),)
    # A jump of the constraint (a bang-bang switch of its controls) is not held; nor is a
    # constraint the phase does not list.
    jump = Switch(0.5, C, "jump", 0.0, -1.0)
    assert freed(mesh, [jump], 0.0, 1.0, {}, paths) == mesh
    assert freed(mesh, [exit_], 0.0, 1.0, {}, {}) == mesh
    assert held.unpinned().path_pins == ()


def test_a_path_pin_makes_the_constraint_an_equality_at_the_interval_nodes() -> None:
    from judo.interesso.transcription.transcribe import transcribe
    from judo.interface import Constraint, ConstraintKind, Problem
    from judo.interface.sets import EqualTo, LessThan

    problem_ = Problem()
    problem_.add_phase("t", EqualTo(0), EqualTo(1))
    x = problem_.add_variable("x", 0)
    u = problem_.add_variable("u", 0)
    problem_.add_dynamics(x, u)
    problem_.constraints.append(Constraint(u + x, LessThan(2.0), ConstraintKind.PATH, 0, "c"))
    mesh = Mesh((0.0, 0.5, 1.0), (2, 2), free=(1,), path_pins=((0, 0, 2.0),))
    nlp, _ = transcribe(problem_, [mesh])
    lower, upper = np.asarray(nlp.lbg).ravel(), np.asarray(nlp.ubg).ravel()
    # The rows are divided by the bound 2 (in units of the bound).
    equal_at_two = np.flatnonzero((lower == 1.0) & (upper == 1.0))
    below_two = np.flatnonzero(np.isinf(lower) & (upper == 1.0))
    assert equal_at_two.size == 2 and below_two.size == 2  # interval 0's nodes, interval 1's


def test_a_mixed_constraint_junction_is_found_by_a_free_boundary() -> None:
    # Rayleigh with u + x1/6 <= 0: the control kinks where the constraint becomes active or
    # inactive; the junctions' boundaries are made free with the constraint held active
    # beside them (measured: ten refinements, error stalled at 9.3e-5 on the path constraint
    # between the nodes, with the junctions reported only).
    library = problem("rayleigh_mixed")
    dop = library.build(Optimizer())
    dop.optimize()
    solution = dop.solution
    assert solution.accuracy.met, solution.summary.notes
    assert library.relative_error(solution.objective_value) < 1e-6
    assert len(solution.summary.refinement) <= 5
    junctions = [s for s in solution.switches if s.constraint and s.kind == "kink"]
    (record,) = solution.summary.refinement[-1].meshes.values()
    assert any(np.min(np.abs(record.boundaries - s.time)) < 1e-9 for s in junctions)


def test_a_path_constraint_held_where_it_is_inactive_is_let_go() -> None:
    # rayleigh_mixed's u + x1/6 <= 0 is inactive on [1.8, 2.025]; held at 0 there, its
    # multiplier has the sign of a lower bound: the pins' check ends the switch point
    # refinement, and the solve goes on without the pin.
    library = problem("rayleigh_mixed")
    mesh = Mesh(tuple(np.linspace(0.0, 1.0, 21)), (4,) * 20, path_pins=((8, 0, 0.0),))
    dop = library.build(Optimizer(mesh=mesh))
    dop.optimize()
    notes = dop.summary().notes
    assert any("a multiplier of the wrong sign" in note for note in notes), notes
    met = dop.solution.accuracy is not None and dop.solution.accuracy.met
    assert not met or library.relative_error(dop.objective_value()) < 1e-6


def test_a_free_boundary_stays_within_its_window() -> None:
    mesh = Mesh((0.0, 0.2, 1.0), (3, 3), free=(1,))
    assert mesh.free_window(1) == pytest.approx((0.11, 0.56))
    assert mesh.moved({1: 0.3}).boundaries == (0.0, 0.3, 1.0)


@pytest.mark.parametrize(
    "options, words",
    [
        ({"free": (0,)}, "free boundaries must be interior"),
        ({"free": (2,)}, "free boundaries must be interior"),
        ({"pins": ((5, 0, 1.0, "nodes"),)}, "pins must name intervals"),
        ({"pins": ((0, 0, 1.0, "middle"),)}, "pins must name intervals"),
        ({"guards": (4,)}, "guards must name intervals"),
        ({"path_pins": ((2, 0, 0.0),)}, "path_pins must name intervals"),
    ],
)
def test_bad_switch_point_meshes_are_refused(options: dict, words: str) -> None:
    with pytest.raises(InvalidOption, match=words):
        Mesh((0.0, 0.5, 1.0), (3, 3), **options)


def test_guarded_keeps_the_guards_of_the_mesh_solved() -> None:
    # A guard placed on [0.5, 1] of the mesh solved covers the intervals of the next mesh
    # inside that span, whatever the new solution does.
    before = Mesh((0.0, 0.5, 1.0), (3, 3), guards=(1,))
    after = Mesh((0.0, 0.25, 0.5, 0.75, 1.0), (3, 3, 3, 3))

    class Nothing:
        trajectories: dict = {}

    class NoStates:
        def states(self, phase: int) -> list:
            return []

        def controls(self, phase: int) -> list:
            return []

    assert guarded(after, NoStates(), Nothing(), 0, 0.0, 2.0, before).guards == (2, 3)


def test_a_steep_ramp_taken_for_a_switch_is_not_pinned_into_a_wrong_answer() -> None:
    # u goes from +1 to -1 continuously over [0.49, 0.51]: detected as a bang-bang switch on
    # a coarse mesh, and pinned, it came out 3.3e-5 off with the tolerance met. The pins'
    # multipliers show the control would leave its bound, and the refinement goes on without.
    library = problem("steep_ramp")
    dop = library.build(Optimizer())
    dop.optimize()
    assert dop.termination_status().name == "LOCALLY_SOLVED"
    assert library.relative_error(dop.objective_value()) < 1e-6
    assert any("a multiplier of the wrong sign" in note for note in dop.summary().notes)
