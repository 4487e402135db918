"""Tests of starting points and scales: guesses at nodes, defaults, phase times."""

import math

import numpy as np
import pytest

from judo.interesso.transcription.starts import (
    evaluate_guess,
    node_guess,
    phase_time_guess,
    variable_scale,
)
from judo.interface.errors import InvalidModel, WarmstartError
from judo.interface.problem import PhaseData, VariableData
from judo.interface.sets import EqualTo, GreaterThan, Interval, LessThan

TIMES = np.array([0.0, 1.0, 2.0])


def variable(start=None, lower=-math.inf, upper=math.inf) -> VariableData:
    return VariableData(0, "x", phase=0, lower=lower, upper=upper, start=start)


def test_vectorised_callable_is_called_once_on_the_array() -> None:
    calls = []

    def guess(t):
        calls.append(np.shape(t))
        return 2 * np.asarray(t)

    assert np.array_equal(evaluate_guess(variable(guess), TIMES), [0.0, 2.0, 4.0])
    assert calls == [(3,)]


def test_scalar_only_callable_is_called_per_time() -> None:
    def guess(t: float) -> float:
        if not isinstance(t, float):
            raise TypeError("scalar only")
        return t + 1

    assert np.array_equal(evaluate_guess(variable(guess), TIMES), [1.0, 2.0, 3.0])


def test_callable_reducing_the_array_to_a_number_is_called_per_time() -> None:
    # A callable that uses math (or returns a number for any input) is not vectorised.
    assert np.array_equal(evaluate_guess(variable(lambda t: 5.0), TIMES), [5.0, 5.0, 5.0])


def test_constant_guess() -> None:
    assert np.array_equal(evaluate_guess(variable(3.0), TIMES), [3.0, 3.0, 3.0])


def test_guess_that_raises_names_the_variable_and_the_time() -> None:
    def guess(t: float) -> float:
        raise ValueError("boom")

    with pytest.raises(WarmstartError, match=r"'x'.*t = 0.*boom"):
        evaluate_guess(variable(guess), TIMES)


def test_guess_with_nan_is_rejected() -> None:
    with pytest.raises(WarmstartError, match=r"not finite at t = 1"):
        evaluate_guess(variable(lambda t: np.where(t == 1.0, np.nan, t)), TIMES)


def test_default_guess_is_the_line_between_fixed_end_values() -> None:
    lower = np.array([1.0, -math.inf, 3.0])
    upper = np.array([1.0, math.inf, 3.0])
    assert np.array_equal(node_guess(variable(), TIMES, (0.0, 2.0), lower, upper), [1.0, 2.0, 3.0])


def test_default_guess_is_clipped_into_the_bounds() -> None:
    guess = node_guess(
        variable(lower=2.0, upper=5.0), TIMES, (0.0, 2.0), np.full(3, 2.0), np.full(3, 5.0)
    )
    assert np.array_equal(guess, [2.0, 2.0, 2.0])


def test_phase_time_guesses() -> None:
    phase = PhaseData(0, "t", initial_time=EqualTo(0.0), final_time=LessThan(2500.0))
    assert phase_time_guess(phase) == (0.0, 2250.0)  # inside the bound, not on it
    phase.final_start = 2000.0
    assert phase_time_guess(phase) == (0.0, 2000.0)


def test_phase_without_final_time_information_is_an_invalid_model() -> None:
    phase = PhaseData(0, "t", initial_time=EqualTo(0.0), final_time=GreaterThan(-math.inf))
    with pytest.raises(InvalidModel, match=r"phase 't'.*final time.*warmstart\(final\(t\)"):
        phase_time_guess(phase)


def test_final_time_guess_before_initial_time_is_an_invalid_model() -> None:
    phase = PhaseData(0, "t", initial_time=EqualTo(5.0), final_time=Interval(0.0, 10.0))
    phase.final_start = 1.0
    with pytest.raises(InvalidModel, match="not after the initial time"):
        phase_time_guess(phase)


@pytest.mark.parametrize(
    "data, expected",
    [
        (variable(lower=-20.0, upper=20.0), 20.0),
        (variable(start=lambda t: 2.6e5 - t, lower=0.0), 2.6e5),
        (variable(lower=1e-4, start=25600.0), 25600.0),
        (variable(), 1.0),
    ],
)
def test_scales_come_from_bounds_or_guesses(data: VariableData, expected: float) -> None:
    assert variable_scale(data, TIMES, (0.0, 2.0)) == expected
