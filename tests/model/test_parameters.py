"""Parameters: fixed values changed between solves without rebuilding the NLP."""

import math
import pickle

import pytest

from judo import DynModel, ModelError, derivative, final, initial
from judo.interesso import Optimizer
from judo.interesso.solving import meshsolve
from judo.interface.testing import MockOptimizer
from tests.batch.builders import rest_to_rest


@pytest.fixture
def transcriptions(monkeypatch: pytest.MonkeyPatch) -> list:
    """Every transcription made, counted."""
    made: list = []
    original = meshsolve.transcribe

    def counting(*args, **kwargs):  # noqa: ANN002, ANN003, ANN202
        made.append(args[1])
        return original(*args, **kwargs)

    monkeypatch.setattr(meshsolve, "transcribe", counting)
    return made


def test_a_new_value_is_solved_again_without_a_new_transcription(transcriptions: list) -> None:
    dop, m = rest_to_rest()
    dop.optimize()
    assert dop.objective_value() == pytest.approx(12.0, rel=1e-9)
    first = len(transcriptions)
    assert first >= 1
    for mass in (2.0, 0.5):
        dop.set_value(m, mass)
        dop.optimize()
        assert dop.termination_status().name == "LOCALLY_SOLVED"
        assert dop.objective_value() == pytest.approx(12 * mass**2, rel=1e-9)
        assert dop.value(m) == mass
    assert len(transcriptions) == first  # the same NLP and solver, solved again


def test_a_changed_model_is_transcribed_again(transcriptions: list) -> None:
    dop, m = rest_to_rest()
    dop.optimize()
    first = len(transcriptions)
    v = dop.variables()[1]
    dop.constraint(v <= 1.4)  # a new constraint (the speed peaks at 1.5): another NLP
    dop.optimize()
    assert len(transcriptions) > first
    assert dop.termination_status().name == "LOCALLY_SOLVED"


def test_a_minimum_time_parameter_sweep_matches_its_closed_form() -> None:
    # x'' = a u, |u| <= 1, rest to rest over 1: T = 2 / sqrt(a).
    dop = DynModel(Optimizer())
    t = dop.phase("t")
    dop.constraint(initial(t) == 0)
    dop.constraint(final(t) <= 10)
    x = dop.variable("x", defined_on=t)
    v = dop.variable("v", defined_on=t)
    u = dop.variable("u", defined_on=t, lower=-1, upper=1)
    a = dop.parameter("a", 1.0)
    dop.constraint(derivative(x) == v)
    dop.constraint(derivative(v) == a * u)
    for state, start, end in ((x, 0, 1), (v, 0, 0)):
        dop.constraint(initial(state) == start)
        dop.constraint(final(state) == end)
    dop.warmstart(final(t), 3)
    dop.objective("min", final(t))
    for accel in (1.0, 4.0, 2.0):
        dop.set_value(a, accel)
        dop.optimize()
        assert dop.summary().accuracy.met
        assert dop.objective_value() == pytest.approx(2 / math.sqrt(accel), rel=1e-6)


def test_parameter_mistakes_name_the_object_and_the_fix() -> None:
    dop = DynModel(MockOptimizer)
    other = DynModel(MockOptimizer)
    k = dop.variable("k")
    m = dop.parameter("m", 1.0)
    with pytest.raises(ModelError, match="k is a variable, not a parameter"):
        dop.set_value(k, 2.0)
    with pytest.raises(ModelError, match="give a parameter of this model"):
        other.set_value(m, 2.0)
    with pytest.raises(Exception, match="parameter"):
        dop.parameter("g", "heavy")
    assert dop.parameter_value(m) == 1.0


def test_an_optimizer_that_solved_pickles_without_its_solver() -> None:
    optimizer = Optimizer()
    dop, _ = rest_to_rest(optimizer)
    dop.optimize()
    copy = pickle.loads(pickle.dumps(optimizer))
    assert copy._built is None and optimizer._built is not None
