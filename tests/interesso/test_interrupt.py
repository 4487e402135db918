"""Ctrl-C during a solve: the status is INTERRUPTED, the last iterate is readable, and the
model stays usable."""

import os
import signal
import threading

import numpy as np
import pytest

from judo import TerminationStatus, dyn_value, phase_final
from judo.interesso import Optimizer
from tests.examples.test_seed_examples import load


@pytest.mark.skipif(os.name != "posix", reason="sends SIGINT to this process")
def test_ctrl_c_during_a_solve_returns_interrupted_with_the_last_iterate(monkeypatch) -> None:
    from judo.interesso.solvers import nlp

    # A fine fixed mesh takes seconds to solve; Ctrl-C comes 0.5 s after the solver starts
    # (when judo starts watching for it, just before calling the solver).
    timers = []
    enter = nlp._InterruptWatch.__enter__

    def enter_then_interrupt(watch):  # noqa: ANN001, ANN202
        timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
        timers.append(timer)
        timer.start()
        return enter(watch)

    monkeypatch.setattr(nlp._InterruptWatch, "__enter__", enter_then_interrupt)
    # The handler before the solve: Python's own, or SIG_IGN where this process was started in
    # the background by a shell without job control (SIGINT ignored, and kept so by Python).
    handler = signal.getsignal(signal.SIGINT)
    dop, v = load("space_shuttle").build(Optimizer(intervals=400, tolerance=None))
    try:
        dop.optimize()
    finally:
        for timer in timers:
            timer.cancel()
    monkeypatch.undo()
    assert dop.termination_status() is TerminationStatus.INTERRUPTED
    assert "interrupted" in dop.summary().solver_message
    # The last iterate, readable along its own phase (an early iterate's free final time may
    # end the phase before any fixed time one would pick).
    final_time = phase_final(v["t"])
    assert np.isfinite(final_time) and final_time > 0
    h = dyn_value(dop, v["h"])(np.linspace(0.0, final_time, 5))
    assert np.all(np.isfinite(h))
    # The handler before the solve is back, and the same model solves on a coarse mesh.
    assert signal.getsignal(signal.SIGINT) is handler
    dop.optimizer = Optimizer()
    dop.optimize()
    assert dop.termination_status() is TerminationStatus.LOCALLY_SOLVED
