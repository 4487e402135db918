"""The closed loop: the LQ loop is the exact sampled-data Riccati loop, noise is seeded, a
disturbance acts, a plant of the user's replaces the model's, and judo.plot draws the run."""

from __future__ import annotations

import numpy as np
import pytest

import judo
from judo import ModelError
from judo.mpc import Controller, simulate
from tests.mpc import lq


def controller(hold: str = "mean") -> tuple[Controller, dict]:
    dop, v = lq.build()
    return Controller(dop, {v["p"]: v["p0"], v["v"]: v["v0"]}, hold=hold), v


@pytest.mark.parametrize("hold", ["start", "mean"])
def test_the_lq_loop_is_the_sampled_riccati_loop(hold: str) -> None:
    control, _ = controller(hold)
    loop = simulate(control, [1.0, -0.5], steps=12)
    assert control.sample_time == pytest.approx(0.2)
    gain = lq.K if hold == "start" else lq.mean_gain(0.2)
    expected = lq.sampled_closed_loop(np.array([1.0, -0.5]), 0.2, 12, gain)
    assert loop.states == pytest.approx(expected, abs=1e-6)
    assert loop.controls[:, 0] == pytest.approx(-(expected[:-1] @ gain.T)[:, 0], abs=1e-6)
    assert loop.fallbacks == 0 and len(loop.records) == 12


def test_noise_is_seeded() -> None:
    runs = [simulate(controller()[0], [1.0, 0.0], 5, noise=0.05, seed=s) for s in (3, 3, 4)]
    assert runs[0].measured == pytest.approx(runs[1].measured)
    assert not np.allclose(runs[0].measured, runs[2].measured)
    noise = runs[0].measured - runs[0].states[:-1]
    assert 0.0 < np.abs(noise).max() < 0.5


def test_a_disturbance_and_a_plant_of_ones_own() -> None:
    push = simulate(controller()[0], [0.0, 0.0], 5, disturbance=lambda t, x: [0.0, 1.0])
    assert push.states[-1, 1] > 0.0  # pushed from rest, the feedback lags behind
    # A plant of one's own: the double integrator with its velocity's rate halved.
    weak = simulate(controller()[0], [1.0, 0.0], 5, plant=lambda t, x, u: [x[1], 0.5 * u[0]])
    model = simulate(controller()[0], [1.0, 0.0], 5)
    assert weak.states[-1, 0] > model.states[-1, 0]


def test_judo_plot_draws_a_closed_loop() -> None:
    pytest.importorskip("matplotlib")
    control, v = controller()
    loop = simulate(control, [1.0, 0.0], 4)
    figure = judo.plot(loop, [v["p"], v["u"]], labels=["position", "force"])
    assert [axis.get_ylabel() for axis in figure.axes] == ["position", "force"]
    assert loop.dyn_value(v["u"])(0.1) == pytest.approx(loop.controls[0, 0])
    with pytest.raises(ModelError, match="measured state or a control"):
        loop.dyn_value(v["p0"])


def test_bad_arguments_name_the_fix() -> None:
    control, _ = controller()
    with pytest.raises(ModelError, match="2 states"):
        simulate(control, [1.0], 3)
    with pytest.raises(ModelError, match="steps"):
        simulate(control, [1.0, 0.0], 0)
