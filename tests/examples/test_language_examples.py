"""The examples of vector variables and lookup tables, against independent optima.

- attitude_slew: J* = 0.27112453709394, a hand-written Radau collocation of the seven-state
  ODE form in CasADi (benchmarks/references/attitude_slew.py);
- river_crossing: tf* = 1.017592361578, a hand-written Radau collocation with SciPy's spline
  written out in CasADi (benchmarks/references/river_crossing.py).
"""

import math
import re
from pathlib import Path

import numpy as np
import pytest

from judo import TerminationStatus, dyn_value, phase_final
from tests.examples.gallery import run_example
from tests.examples.test_seed_examples import load


def test_the_attitude_slew_reaches_the_reference_with_a_unit_quaternion(tmp_path: Path) -> None:
    example = load("attitude_slew")
    dop, v = example.build()
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert dop.objective_value() == pytest.approx(example.REFERENCE, rel=1e-7)
    q = dyn_value(dop, v["q"])
    times = np.linspace(0.0, example.TF, 101)
    assert q(times).shape == (101, 4)
    np.testing.assert_allclose(np.linalg.norm(q(times), axis=-1), 1.0, atol=1e-6)
    assert 2 * math.degrees(math.acos(q(example.TF)[0])) == pytest.approx(90.0, abs=1e-6)
    np.testing.assert_allclose(dyn_value(dop, v["w"])(example.TF), 0.0, atol=1e-9)
    assert dop.verify().max_relative_deviation < 1e-5
    run = run_example(example, tmp_path)
    assert (tmp_path / "attitude_slew.png").exists()
    (printed,) = re.findall(r"^J = (\S+) ", run.output, re.M)  # what the gallery shows
    assert float(printed) == pytest.approx(example.REFERENCE, rel=1e-7)
    run.keep()  # for the docs gallery (tests/examples/gallery.py)


def test_the_river_crossing_through_a_table_reaches_the_reference(tmp_path: Path) -> None:
    example = load("river_crossing")
    dop, v = example.build()
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert phase_final(v["t"]) == pytest.approx(example.REFERENCE_TF, rel=1e-7)
    assert dop.verify().max_relative_deviation < 1e-6
    run = run_example(example, tmp_path)
    assert (tmp_path / "river_crossing.png").exists()
    (printed,) = re.findall(r"^tf = (\S+) ", run.output, re.M)  # what the gallery shows
    assert float(printed) == pytest.approx(example.REFERENCE_TF, rel=1e-7)
    run.keep()  # for the docs gallery (tests/examples/gallery.py)


def test_the_river_crossing_on_a_linear_table_is_close_but_not_the_spline() -> None:
    # The two tables join the same measurements: the times differ by their shapes only.
    example = load("river_crossing")
    dop, v = example.build(method="linear")
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert phase_final(v["t"]) == pytest.approx(example.REFERENCE_TF, rel=2e-2)
