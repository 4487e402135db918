"""The COPS methanol estimation, fitted in one phase with ``y.at(tau)``."""

from pathlib import Path

import pytest

from judo import TerminationStatus
from tests.examples.gallery import run_example
from tests.examples.test_seed_examples import load


def test_methanol_fit_reaches_the_cops_objective(tmp_path: Path) -> None:
    example = load("methanol")
    run = run_example(example, tmp_path)  # build() with interesso's defaults, solved, plotted
    dop, variables = run.result
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert dop.summary().accuracy.met
    # COPS 3.0 gives 9.02229e-3 (six digits).
    assert dop.objective_value() == pytest.approx(example.COPS_OBJECTIVE, rel=1e-6)
    assert all(dop.value(parameter) >= 0 for parameter in variables["theta"])
    assert (tmp_path / "methanol.png").stat().st_size > 10_000
    run.keep()  # for the docs gallery (tests/examples/gallery.py)
