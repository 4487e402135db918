"""Several phases: linkage in the same language, per-phase meshes, and a literature example."""

import math

import numpy as np
import pytest

from judo import DynModel, TerminationStatus, derivative, final, initial, integral
from judo.interesso import Mesh, Optimizer
from tests.examples.gallery import run_example
from tests.examples.test_seed_examples import load


def two_phase_lqr(optimizer: Optimizer, split: float = 0.4) -> DynModel:
    """min 1/2 int_0^1 (x^2 + u^2), x' = u, x(0) = 1, split at t = split into two phases."""
    dop = DynModel(optimizer)
    first, second = dop.phase("first"), dop.phase("second")
    dop.constraint(initial(first) == 0)
    dop.constraint(final(first) == split)
    dop.constraint(final(first) == initial(second))  # a linkage of times (guessed through it)
    dop.constraint(final(second) == 1)
    x1, u1 = dop.variable("x1", defined_on=first), dop.variable("u1", defined_on=first)
    x2, u2 = dop.variable("x2", defined_on=second), dop.variable("u2", defined_on=second)
    dop.constraint(derivative(x1) == u1)
    dop.constraint(derivative(x2) == u2)
    dop.constraint(initial(x1) == 1)
    dop.constraint(final(x1) == initial(x2))  # a linkage of states
    dop.objective("min", integral((x1**2 + u1**2) / 2) + integral((x2**2 + u2**2) / 2))
    dop.optimize()
    return dop


def test_a_problem_split_into_two_linked_phases_has_the_same_optimum() -> None:
    dop = two_phase_lqr(Optimizer())
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert math.isclose(dop.objective_value(), math.tanh(1) / 2, rel_tol=1e-9)
    summary = dop.summary()
    assert set(summary.phase_times) == {"first", "second"}
    assert math.isclose(summary.phase_times["second"][0], 0.4, abs_tol=1e-12)


def test_each_phase_can_have_its_own_mesh() -> None:
    meshes = {"first": Mesh.uniform(3, 5), "second": Mesh.uniform(7, 3)}
    dop = two_phase_lqr(Optimizer(mesh=meshes, tolerance=None))
    assert dop.summary().mesh == {
        "first": "3 intervals, degree 5",
        "second": "7 intervals, degree 3",
    }
    assert math.isclose(dop.objective_value(), math.tanh(1) / 2, rel_tol=1e-7)


def test_a_staging_mass_drop_links_phases_through_a_static_variable() -> None:
    # Two coasting phases of a mass that drops a static amount d between them; the second
    # phase's mass must end at 0.5, so d = 0.5, and the objective (d^2) is 0.25.
    dop = DynModel(Optimizer())
    a, b = dop.phase("a"), dop.phase("b")
    for phase, (start, end) in ((a, (0, 1)), (b, (1, 2))):
        dop.constraint(initial(phase) == start)
        dop.constraint(final(phase) == end)
    m1, m2 = dop.variable("m1", defined_on=a), dop.variable("m2", defined_on=b)
    drop = dop.variable("drop", lower=0, upper=1)
    dop.constraint(derivative(m1) == 0.0 * m1)
    dop.constraint(derivative(m2) == 0.0 * m2)
    dop.constraint(initial(m1) == 1)
    dop.constraint(initial(m2) == final(m1) - drop)
    dop.constraint(final(m2) == 0.5)
    dop.objective("min", drop**2)
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert math.isclose(dop.value(drop), 0.5, rel_tol=1e-9)


@pytest.fixture(scope="module")
def goddard():
    return load("goddard")


def test_the_three_phase_goddard_rocket_reaches_betts_altitude(goddard, tmp_path) -> None:
    run = run_example(goddard, tmp_path)
    dop, v = run.result
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert dop.summary().accuracy.met
    # Betts (2010), section 4.14: h(tf) = 18550.872 ft, boost and singular arcs ending at
    # 13.751270 s and 21.987363 s (observed 18550.87186, 13.7512702, 21.9873626).
    assert abs(dop.objective_value() - 18550.872) < 5e-4
    assert abs(dop.value(final(v["boost"])) - 13.751270) < 5e-7
    assert abs(dop.value(final(v["singular"])) - 21.987363) < 5e-7
    # The altitude is stationary at the apogee, so the coast's end is known only to about the
    # square root of the objective's accuracy: Betts' 42.887912 s to 1e-3 s, and v(tf) >= 0.
    assert abs(dop.value(final(v["coast"])) - 42.887912) < 1e-3
    assert 0 <= dop.value(final(v["v_coast"])) < 0.05
    # The singular arc's condition holds along the phase, and its thrust is inside the bounds.
    thrust = dop.dyn_value(v["T"])
    times = np.linspace(dop.value(initial(v["singular"])), dop.value(final(v["singular"])), 50)
    assert np.all((thrust(times) > 0.01 * goddard.T_MAX) & (thrust(times) < 0.99 * goddard.T_MAX))
    assert (tmp_path / "goddard.png").stat().st_size > 10_000
    run.keep()  # for the docs gallery (tests/examples/gallery.py)


def test_the_four_phase_delta_iii_launch_reaches_betts_delivered_mass(tmp_path) -> None:
    launch = load("launch")
    run = run_example(launch, tmp_path)
    dop, v = run.result
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert dop.summary().accuracy.met
    # Betts (2010), the Delta III launch: m(tf) = 7529.712412 kg after 924.139 s of burn (observed
    # 7529.712296 kg and 924.13920 s; yapss publishes 7529.712287 kg for the same problem).
    assert abs(dop.objective_value() - 7529.712412) < 5e-4
    assert abs(dop.value(final(v["second"])) - 924.139) < 5e-4
    # The spent boosters' dry mass is dropped at the first staging, through the linkage.
    dropped = dop.value(final(v["m_boosters6"])) - dop.value(initial(v["m_boosters3"]))
    assert math.isclose(dropped, 6 * launch.dry(launch.BOOSTER), rel_tol=1e-9)
    # The thrust direction is a unit vector along the flight.
    times = np.linspace(261.0, dop.value(final(v["second"])), 30)
    size = np.linalg.norm([dop.dyn_value(u)(times) for u in v["u_second"]], axis=0)
    assert np.abs(size - 1).max() < 1e-6
    assert (tmp_path / "launch.png").stat().st_size > 10_000
    run.keep()  # for the docs gallery (tests/examples/gallery.py)
