"""Re-simulation of a seed example solved by Interesso: an independent check of its accuracy."""

import time

from judo import TerminationStatus, interesso
from tests.examples.test_seed_examples import load


def test_cart_pole_swing_up_re_simulates_open_loop() -> None:
    dop, _ = load("cart_pole").build(interesso.Optimizer(intervals=50))
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    start = time.process_time()
    check = dop.verify()
    print(check)
    print(f"verified in {time.process_time() - start:.2f} s of CPU time")
    assert check.success, check.message
    assert [row.state for row in check.rows] == ["r", "nu", "theta", "omega"]
    assert check.intervals == sum(int(word) for word in dop.summary().mesh["t"].split()[:1])
    # What one interval does is bounded by the assessed accuracy, and the integrator resolves it.
    assessed = dop.summary().accuracy.max_error
    assert check.max_local_deviation <= assessed
    assert check.max_integrator_error < check.max_local_deviation / 10
    # The upright pole is unstable open loop, so errors in the solution grow along the
    # re-simulation; a small deviation says the solved controls really produce the solved states.
    assert check.max_relative_deviation < 1e-3


def test_a_coarse_solve_shows_its_assessed_error_locally() -> None:
    # Ten intervals, no refinement: the assessment says 3e-2; an interval's re-simulation from
    # its own start must show an error of that order (not the 1e-10 of a refined solve).
    dop, _ = load("cart_pole").build(interesso.Optimizer(intervals=10, tolerance=None))
    dop.optimize()
    assessed = dop.summary().accuracy.max_error
    check = dop.verify()
    assert check.success and check.conclusive, str(check)
    assert assessed / 30 < check.max_local_deviation < assessed
    # Collocation is much more accurate at the mesh points than between them.
    assert max(row.local_relative_end for row in check.rows) < check.max_local_deviation / 3
