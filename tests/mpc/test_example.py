"""examples/mpc_cart_pole.py: the closed loop swings the pole up, catches the push, and
writes its figure; every step solved, none fell back."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from judo import TerminationStatus
from tests.examples.gallery import run_example
from tests.examples.test_seed_examples import load


def test_the_mpc_example_swings_up_and_catches_the_push(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    example = load("mpc_cart_pole")
    run = run_example(example, tmp_path)
    loop = run.result
    assert (tmp_path / "mpc_cart_pole.png").exists()
    assert loop.fallbacks == 0
    assert {r.status for r in loop.records} == {TerminationStatus.LOCALLY_SOLVED}
    assert loop.controller.builds == 2
    r, nu, theta, omega = loop.states[-1]
    assert theta == pytest.approx(math.pi, abs=0.05) and abs(omega) < 0.2
    assert all(abs(u) <= 20.0 for u in loop.controls[:, 0])
    run.keep()  # for the docs gallery (tests/examples/gallery.py)
