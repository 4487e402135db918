"""The two seed examples, run as tests with judo's default options, against independent values.

- Cart-pole: objective 58.80767 (fine-mesh collocation, agreeing to 7 digits across methods).
- Space Shuttle reentry: theta(tf) = 34.14118 deg and tf = 2008.590 s (Betts 2010 gives
  34.1412 deg and 2008.59 s).
"""

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from judo import TerminationStatus, final, phase_final
from tests.examples.gallery import run_example

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def load(name: str, folder: Path = EXAMPLES):
    """Import ``folder/name.py`` (an example, by default) as the module ``name``."""
    spec = importlib.util.spec_from_file_location(name, folder / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def cart_pole():
    return load("cart_pole")


@pytest.fixture(scope="module")
def space_shuttle():
    return load("space_shuttle")


def test_cart_pole_reaches_the_reference_objective(cart_pole, tmp_path: Path) -> None:
    run = run_example(cart_pole, tmp_path)
    dop, _ = run.result
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    assert math.isclose(dop.objective_value(), 58.80767, rel_tol=1e-5)
    assert (tmp_path / "cart_pole.png").stat().st_size > 10_000
    run.keep()  # for the docs gallery (tests/examples/gallery.py)


def test_cart_pole_meets_its_boundary_conditions(cart_pole) -> None:
    dop, v = cart_pole.build()
    dop.optimize()
    assert abs(dop.value(final(v["theta"])) - np.pi) < 1e-9
    assert abs(dop.dyn_value(v["r"])(2.0) - 1.0) < 1e-9
    u = dop.dyn_value(v["u"])(np.linspace(0, 2, 101))
    assert np.all(np.abs(u) <= 20 + 1e-6)


def test_space_shuttle_reaches_betts_crossrange_and_final_time(
    space_shuttle, tmp_path: Path
) -> None:
    run = run_example(space_shuttle, tmp_path)
    dop, v = run.result
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
    crossrange = np.rad2deg(dop.value(final(v["theta"])))
    assert abs(crossrange - 34.14118) < 1e-4
    assert abs(phase_final(v["t"]) - 2008.590) < 0.05
    for name in ("space_shuttle_trajectory.png", "space_shuttle_states.png"):
        assert (tmp_path / name).stat().st_size > 10_000
    run.keep()  # for the docs gallery (tests/examples/gallery.py)
