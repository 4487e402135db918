"""Tests of switch detection and placement, and of the chattering remedy."""

import math

import numpy as np
import pytest

from judo.interesso import Optimizer
from judo.interesso.mesh import Mesh
from judo.interesso.methods import Collocation
from judo.interesso.refinement import PHRefinement
from judo.interesso.switching.free_boundaries import freed
from judo.interesso.switching.smoothing import SmoothedCollocation, smoothed
from judo.interesso.switching.switch_mesh import (
    at_free_boundaries,
    mesh_with_switches,
    phase_taus,
    refine_at_switches,
)
from judo.interesso.switching.switches import Switch, chattering, find_switches
from judo.interface.switches import VariableSource
from judo.problems import problem
from judo.problems.nonsmooth import KNOWN_SWITCHES

U = VariableSource(0, "u")  # the control of the hand-made switches


def _gauss_nodes(edges: np.ndarray, count: int) -> list[np.ndarray]:
    x, _ = np.polynomial.legendre.leggauss(count)
    return [a + (b - a) * (x + 1) / 2 for a, b in zip(edges[:-1], edges[1:])]


def _sample(function, edges: np.ndarray, count: int = 4):  # noqa: ANN001, ANN202
    supports = _gauss_nodes(edges, count)
    return supports, [function(s) for s in supports]


def test_bang_bang_switch_inside_an_interval_is_found_by_the_integral() -> None:
    # The interval holding the switch carries a polynomial whose integral is that of the
    # step: the estimate is then exact.
    edges = np.linspace(0.0, 1.0, 6)
    supports = _gauss_nodes(edges, 4)
    values = [np.ones(4), np.ones(4), np.full(4, 0.0), -np.ones(4), -np.ones(4)]
    # Interval 2 ([0.4, 0.6]) averages 0: a step from 1 to -1 at its middle, t = 0.5.
    (switch,) = find_switches(edges, supports, values, -1.0, 1.0, U)
    assert switch.kind == "bang-bang"
    assert switch.time == pytest.approx(0.5, abs=1e-12)
    assert (switch.before, switch.after) == (1.0, -1.0)


def test_a_switch_off_the_middle_is_placed_by_its_share() -> None:
    edges = np.linspace(0.0, 1.0, 6)
    supports = _gauss_nodes(edges, 4)
    share = 0.3  # 30 % of interval 2 at the upper bound 2, the rest at the lower bound -1
    mean = share * 2.0 + (1 - share) * -1.0
    values = [np.full(4, 2.0), np.full(4, 2.0), np.full(4, mean), -np.ones(4), -np.ones(4)]
    (switch,) = find_switches(edges, supports, values, -1.0, 2.0, U)
    assert switch.time == pytest.approx(0.4 + share * 0.2, abs=1e-12)


def test_a_switch_on_a_boundary_stays_there() -> None:
    edges = np.linspace(0.0, 1.0, 5)
    supports = _gauss_nodes(edges, 3)
    values = [np.zeros(3), np.zeros(3), np.ones(3), np.ones(3)]
    (switch,) = find_switches(edges, supports, values, 0.0, 1.0, VariableSource(0, "T"))
    assert switch.time == pytest.approx(0.5, abs=1e-12)


def test_kink_is_the_root_of_the_continued_arc() -> None:
    # u = min(5, 20 (0.6 - t)): the bound is left at t = 0.35, inside interval 2 of 8.
    edges = np.linspace(0.0, 1.0, 9)
    supports, values = _sample(lambda t: np.minimum(5.0, 20 * (0.6 - t)), edges)
    # Keep the later intervals linear and interior (the arc runs to -5 at t = 0.85).
    values = [np.clip(v, -5, 5) for v in values]
    switches = find_switches(edges, supports, values, -5.0, 5.0, U)
    first = switches[0]
    assert first.kind == "kink"
    assert first.time == pytest.approx(0.35, abs=1e-9)
    assert switches[-1].time == pytest.approx(0.85, abs=1e-9)  # back onto the lower bound


def test_a_kink_reports_its_arc_side_off_the_bound_and_a_many_state_phase_frees_it() -> None:
    # u = min(5, 20 (0.6 - t)), sampled so that the arc's value at the kink rounds onto the
    # bound: the arc's side must still read as off it, on both the leaving and the entering
    # kink, so that which side is the arc's is known.
    edges = np.linspace(0.0, 1.0, 9)
    supports, values = _sample(lambda t: np.minimum(5.0, 20 * (0.6 - t)), edges)
    values = [np.clip(v, -5, 5) for v in values]
    leaving, entering = find_switches(edges, supports, values, -5.0, 5.0, U)
    assert leaving.before == 5.0 and leaving.after < 5.0
    assert entering.after == -5.0 and entering.before > -5.0
    # The kink on a boundary: freed on a many-state phase, the bound's side pinned at its
    # nodes and the arc's start held at the bound; on a phase of two states (the arc's value
    # within rounding of the bound), not freed.
    kink = Switch(0.5, U, "kink", 5.0, float(np.nextafter(5.0, 0.0)))
    mesh = Mesh((0.0, 0.25, 0.5, 0.75, 1.0), (3, 3, 3, 3))
    many = {index: index for index in range(1, 31)}
    held = freed(mesh, [kink], 0.0, 1.0, {0: (0, -5.0, 5.0)}, states=many)
    assert held.free == (2,)
    assert sorted(held.pins) == [(1, 0, 5.0, "nodes"), (2, 0, 5.0, "start")]
    few = freed(mesh, [kink], 0.0, 1.0, {0: (0, -5.0, 5.0)}, states={1: 0, 2: 1})
    assert few.free == ()


def test_a_kink_on_a_boundary_where_the_control_was_held_stays_there_when_held() -> None:
    # The control held at 1 on [0, 1] and leaving it from t = 1 so slowly (slope -1e-4) that
    # the next interval's nodes are within the labels' margin of the bound: the kink is found
    # later, off the boundary where the free boundary held it; with ``held`` it is put on it.
    edges = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    supports = _gauss_nodes(edges, 3)
    slow = [np.minimum(1.0, 1.0 - 1e-4 * (s - 1.0)) for s in supports[:2]]
    fast = [1.0 - 1e-4 - 0.05 * (s - 2.0) for s in supports[2:]]
    values = slow + fast
    (loose,) = find_switches(edges, supports, values, 0.0, 1.0, U)
    (held,) = find_switches(edges, supports, values, 0.0, 1.0, U, held=True)
    assert abs(loose.time - 1.0) > 0.5
    assert held.kind == "kink" and held.time == 1.0 and held.after < 1.0


def test_a_kink_left_gradually_stays_on_its_held_boundary_past_the_arcs_first_interval() -> None:
    # The control held at 1 on [0, 1], then leaving it so slowly (slope -4.5e-4) that the arc's
    # first two intervals are within the labels' margin (1e-3), then faster: the estimate is
    # in the arc's second interval, past the one beside the boundary (heat_bounded_boundary at
    # 100 states); the control off the bound at every node from the boundary on, the kink
    # stays on the boundary where the control was held.
    edges = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 5.0])
    supports = _gauss_nodes(edges, 3)
    slow = [1.0 - 4.5e-4 * (s - 1.0) for s in supports[1:3]]
    fast = [1.0 - 9e-4 - 0.05 * (s - 3.0) for s in supports[3:]]
    values = [np.ones(3), *slow, *fast]
    (loose,) = find_switches(edges, supports, values, 0.0, 1.0, U)
    (held,) = find_switches(edges, supports, values, 0.0, 1.0, U, held=True)
    assert 2.0 < loose.time < 3.0
    assert held.kind == "kink" and held.time == 1.0 and held.after < 1.0
    # Back at the bound at a node of the arc's second interval: not held there.
    values[2] = np.array([1.0 - 5e-4, 1.0, 1.0 - 9e-4])
    (back,) = find_switches(edges, supports, values, 0.0, 1.0, U, held=True)
    assert back.time > 2.0


def test_jump_onto_an_interior_arc() -> None:
    # u = -1 up to t = 0.45, then 0 (a singular arc's entry): the transition interval
    # [0.4, 0.6] has its first node at the bound and the others at c, with the step's
    # integral -0.05 (the Gauss rule of its 4 nodes is exact for their polynomial).
    edges = np.linspace(0.0, 1.0, 6)
    supports = _gauss_nodes(edges, 4)
    _, w = np.polynomial.legendre.leggauss(4)
    c = (-0.05 / 0.1 + w[0]) / (2 - w[0])
    values = [-np.ones(4), -np.ones(4), np.array([-1.0, c, c, c]), np.zeros(4), np.zeros(4)]
    (switch,) = find_switches(edges, supports, values, -1.0, 1.0, U)
    assert switch.kind == "jump"
    assert switch.time == pytest.approx(0.45, abs=1e-9)
    assert switch.after == pytest.approx(0.0, abs=1e-12)


def test_a_departure_from_a_bound_and_back_is_no_bang_bang_switch() -> None:
    # At the upper bound, a mixed interval, the upper bound again (catalyst_mixing on Radau(3)
    # x 10 made this, and the estimate divided by zero).
    edges = np.linspace(0.0, 1.0, 4)
    supports = _gauss_nodes(edges, 3)
    values = [np.ones(3), np.array([1.0, 0.6, 1.0]), np.ones(3)]
    assert find_switches(edges, supports, values, 0.0, 1.0, U) == []


def test_no_switch_on_a_smooth_interior_control_or_without_bounds() -> None:
    edges = np.linspace(0.0, 1.0, 5)
    supports, values = _sample(lambda t: 0.5 * np.sin(3 * t), edges)
    assert find_switches(edges, supports, values, -1.0, 1.0, U) == []
    assert find_switches(edges, supports, values, -math.inf, 1.0, U) == []


def test_mesh_moves_a_near_boundary_and_splits_otherwise() -> None:
    mesh = Mesh.uniform(4, 5)
    moved = mesh_with_switches(mesh, [0.26])
    assert moved.boundaries == (0.0, 0.26, 0.5, 0.75, 1.0)
    assert moved.degrees == mesh.degrees
    split = mesh_with_switches(mesh, [0.375])
    assert split.boundaries == (0.0, 0.25, 0.375, 0.5, 0.75, 1.0)
    assert split.degrees == (5,) * 5
    # Two switches near one boundary: it moves to one, the other splits.
    both = mesh_with_switches(mesh, [0.24, 0.26])
    assert 0.24 in both.boundaries and 0.26 in both.boundaries
    # The phase's ends are never moved.
    assert mesh_with_switches(mesh, [1e-9, 0.01]).boundaries[0] == 0.0


def test_the_nearest_switch_within_the_narrower_interval_goes_onto_a_free_boundary() -> None:
    # The free boundary at 0.5 between intervals of widths 0.1 and 0.4 (the NLP put it there).
    mesh = Mesh((0.0, 0.4, 0.5, 0.9, 1.0), (3, 3, 3, 3), free=(2,))

    def kink(tau: float) -> Switch:
        return Switch(tau, U, "kink", 1.0, 0.9)

    # A kink estimated 0.09 before it, most of the narrower interval: the NLP's junction.
    assert [s.time for s in at_free_boundaries([kink(0.41)], mesh, 0, 0.0, 1.0)] == [0.5]
    # Farther than the narrower interval: another switch, left where it was found.
    assert [s.time for s in at_free_boundaries([kink(0.62)], mesh, 0, 0.0, 1.0)] == [0.62]
    # Two estimates beside one free boundary: only the nearer goes onto it.
    moved = at_free_boundaries([kink(0.45), kink(0.52)], mesh, 0, 0.0, 1.0)
    assert [s.time for s in moved] == [0.45, 0.5]
    # Another phase's switch is not this mesh's.
    other = Switch(0.49, U, "kink", 1.0, 0.9, phase=1)
    assert at_free_boundaries([other], mesh, 0, 0.0, 1.0)[0].time == 0.49


def test_refinement_cuts_at_a_switch_instead_of_raising_its_interval() -> None:
    mesh = Mesh.uniform(4, 4)
    errors = np.array([1e-9, 1e-3, 1e-9, 1e-9])  # the switch in interval 1 causes the error

    def ph(m: Mesh, e: np.ndarray) -> Mesh:
        return PHRefinement().refine(m, e, 1e-6)

    refined = refine_at_switches(mesh, errors, [0.3], 1e-6, ph)
    assert refined.boundaries == (0.0, 0.3, 0.5, 0.75, 1.0)
    assert refined.degrees == (4, 4, 4, 4)  # not raised: the boundary mends it
    # A switch whose intervals meet the tolerance is left alone.
    assert refine_at_switches(mesh, np.full(4, 1e-9), [0.3], 1e-6, ph) == mesh


def test_phase_taus_skips_chattering_and_non_bang_bang_when_asked() -> None:
    switches = [
        Switch(1.0, U, "bang-bang", 1, -1),
        Switch(2.0, U, "jump", -1, 0),
        Switch(3.0, U, "kink", 1, 1, chattering=True),
        Switch(3.5, U, "kink", 1, 0),
    ]
    assert phase_taus(switches, 0, 0.0, 4.0) == [0.25, 0.875]  # not the jump, nor chattering
    assert phase_taus(switches, 0, 0.0, 4.0, bang_bang_only=True) == [0.25]
    assert phase_taus(switches, 1, 0.0, 4.0) == []


def test_chattering_pattern() -> None:
    assert chattering(np.array([-0.04, 0.014, -0.011, 0.022, 6e-5, -2e-5, 1.7e-5, -3e-5]),
                      -1.0, 1.0, 4)  # fmt: skip  # singular_arc's nodes after its junction
    assert not chattering(np.cos(np.linspace(0, 3, 8)), -1.0, 1.0, 4)
    assert not chattering(1.0 + 1e-7 * np.array([1, -1, 1, -1, 1, -1, 1, -1]), -1.0, 1.0, 4)


def test_smoothed_applies_to_plain_collocation_only() -> None:
    assert smoothed(Collocation(), 1e-6) == SmoothedCollocation(weight=1e-6)
    assert smoothed(Collocation(), 0.0) == Collocation()


def _solve(name: str):  # noqa: ANN202
    library = problem(name)
    dop = library.build(Optimizer())
    dop.optimize()
    return library, dop


@pytest.mark.parametrize(
    "name",
    [
        "double_integrator_irrational_switch",
        "moon_lander",
        "min_fuel_double_integrator",
        "triple_integrator_min_time",
    ],
)
def test_bang_bang_problems_converge_with_their_switches_found(name: str) -> None:
    library, dop = _solve(name)
    solution = dop.solution
    assert str(solution.termination_status) == "LOCALLY_SOLVED"
    assert solution.accuracy.met
    assert library.relative_error(solution.objective_value) < 1e-6
    found = [switch for switch in solution.switches if not switch.constraint]
    known = KNOWN_SWITCHES[name]
    assert len(found) == len(known)
    for switch, (time, control) in zip(found, known):
        assert switch.control == control
        assert switch.kind == "bang-bang"
        assert switch.time == pytest.approx(time, abs=1e-5)


def test_switch_lands_on_a_mesh_boundary() -> None:
    _, dop = _solve("double_integrator_irrational_switch")
    step = dop.solution.summary.refinement[-1]
    edges = next(iter(step.meshes.values()))[0]
    assert np.min(np.abs(edges - (math.sqrt(1.5) - 1))) < 1e-6


@pytest.mark.parametrize("name", ["singular_arc", "singular_tracking"])
def test_singular_arcs_are_smoothed_and_converge(name: str) -> None:
    library, dop = _solve(name)
    solution = dop.solution
    assert solution.accuracy.met, solution.summary.notes
    assert library.relative_error(solution.objective_value) < 1e-6
    assert any("chattered" in note for note in solution.summary.notes)
    # What is left is a ringing just after the junction, decaying: no chattering pair of
    # intervals from one first-mesh interval past it on (in time: refinement splits the
    # junction's interval into pieces, and the ringing's length is the solution's, not a
    # number of intervals; measured, it dies within 0.07 of singular_tracking's junction).
    index = dop.problem.controls(0)[0]
    trajectory = solution.trajectories[index]
    junction = KNOWN_SWITCHES[name][0][0]
    edges = np.asarray(trajectory.edges)
    width = (edges[-1] - edges[0]) / 20  # the first mesh's (20 equal intervals)
    after = [k for k, edge in enumerate(edges[:-1]) if edge >= junction + width]
    values = trajectory.node_values
    pairs = [chattering(np.concatenate(values[k : k + 2]), -1.0, 1.0, 4) for k in after[:-1]]
    assert after and not any(pairs)


def test_a_penalty_too_weak_for_the_chattering_is_made_stronger() -> None:
    # The one-phase Goddard rocket's thrust still chatters on its singular arc at the first
    # weight (1e-6 |J|) and at ten times it; the weight rises until it stops (measured: 7
    # refinements to 246 intervals with the weight held at 1e-6 |J|). Since the penalty's
    # effect counts in the accuracy (issue 32) this was a strict xfail (a tenth of the weight
    # moved the objective by 3.1e-5); with the isolated intervals split at once (PHRefinement)
    # the solve is met again: 89 intervals, 369 iterations, 3.9e-8 off (measured).
    library, dop = _solve("goddard_single_phase")
    solution = dop.solution
    assert solution.accuracy.met, solution.summary.notes
    assert library.relative_error(solution.objective_value) < 1e-6
    raised = [note for note in solution.summary.notes if "still chattered" in note]
    assert raised and all(note.startswith("T still chattered") for note in raised)
    assert solution.summary.refinement[-1].intervals < 150


def test_smooth_problem_is_not_smoothed() -> None:
    library, dop = _solve("van_der_pol")
    notes = dop.solution.summary.notes
    assert not any("chattered" in note for note in notes)
    assert dop.solution.switches == []


def test_plot_marks_the_switches_of_each_control() -> None:
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import judo

    _, dop = _solve("min_fuel_double_integrator")
    figure = judo.plot(dop)
    dotted = {axis.get_ylabel(): [line.get_xdata()[0] for line in axis.get_lines()
                                  if line.get_linestyle() == ":"]
              for axis in figure.axes}  # fmt: skip
    assert dotted["x"] == [] and dotted["v"] == []
    assert dotted["up"] == [pytest.approx((3 - math.sqrt(5)) / 2, abs=1e-5)]
    assert dotted["um"] == [pytest.approx(3 - (3 - math.sqrt(5)) / 2, abs=1e-5)]
    assert all(
        axis.get_lines()[-1].get_linestyle() != ":" for axis in judo.plot(dop, switches=False).axes
    )


def test_path_constraint_junctions_are_reported_not_placed() -> None:
    _, dop = _solve("min_fuel_double_integrator")
    junctions = [switch for switch in dop.solution.switches if switch.constraint]
    # up + um <= 1 is active while |u| = 1: it becomes inactive and active again at the
    # switches.
    assert len(junctions) == 2
    assert all(s.control.startswith("constraint ") for s in junctions)
    # From the constraint's values, jumps from 1 to 0 there: less precise than from the
    # controls (measured 5.1e-3, 4.3e-3; from its multiplier 1.6e-3, 1.7e-2).
    for junction, (time, _) in zip(junctions, KNOWN_SWITCHES["min_fuel_double_integrator"]):
        assert junction.time == pytest.approx(time, abs=3e-2)
    assert phase_taus(junctions, 0, 0.0, 3.0) == []


def test_a_state_constraint_written_as_a_path_constraint_has_arcs_not_kinks() -> None:
    # v <= 1.2 holds on [1/4, 3/4] (closed form): a constraint of the states alone is a state
    # constraint, its arc reported by its first and last node on the bound, not placed.
    _, dop = _solve("speed_limited_transfer")
    arcs = [(s.kind, s.time) for s in dop.solution.switches if s.constraint]
    assert [kind for kind, _ in arcs] == ["arc entry", "arc exit"]
    assert arcs[0][1] == pytest.approx(0.25, abs=1e-2)
    assert arcs[1][1] == pytest.approx(0.75, abs=1e-2)
