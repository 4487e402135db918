"""Starting points and scales of the NLP, from the user's guesses, bounds and boundary values.

>>> import numpy as np
>>> from judo.interesso.transcription.starts import node_guess, variable_scale
>>> from judo.interface.problem import VariableData
>>> x = VariableData(0, "x", phase=0, lower=0.0, upper=2.0, start=lambda t: 2 * t)
>>> times = np.array([0.0, 0.5, 1.0])
>>> node_guess(x, times, (0.0, 1.0), np.zeros(3), np.full(3, 2.0))
array([0., 1., 2.])
>>> variable_scale(x, times, (0.0, 1.0))
2.0
"""

from __future__ import annotations

import copy
import dataclasses
import math
from collections.abc import Callable

import numpy as np

from judo.interface.guesses import evaluate_guess, phase_time_guess
from judo.interface.problem import Problem, VariableData
from judo.interface.solution import Solution

__all__ = [
    "DURATION_FLOOR",
    "NEAR",
    "duration_floor",
    "evaluate_guess",
    "magnitude",
    "node_guess",
    "phase_time_guess",
    "time_scale",
    "variable_scale",
    "warm_started",
]


#: What evaluates a variable's guess at times: :func:`evaluate_guess`, or a memo of it.
GuessAt = Callable[[VariableData, np.ndarray], "np.ndarray | None"]


def node_guess(
    variable: VariableData,
    times: np.ndarray | None,
    span: tuple[float, float],
    lower: np.ndarray,
    upper: np.ndarray,
    guess_at: GuessAt = evaluate_guess,
) -> np.ndarray:
    """The starting values of a variable at its nodes, inside its bounds.

    Without a user guess: the straight line between the variable's fixed initial and final
    values where both are fixed (end nodes with equal bounds), a constant where one is, else
    zero; in every case moved into the bounds. ``guess_at`` evaluates the user's guess
    (:func:`evaluate_guess`, or a memo of it).

    >>> import numpy as np
    >>> from judo.interesso.transcription.starts import node_guess
    >>> from judo.interface import VariableData
    >>> x = VariableData(0, "x", phase=0)  # no guess; fixed at 1 initially and 3 finally
    >>> lower, upper = np.array([1.0, -np.inf, 3.0]), np.array([1.0, np.inf, 3.0])
    >>> node_guess(x, np.array([0.0, 0.5, 1.0]), (0.0, 1.0), lower, upper)
    array([1., 2., 3.])
    """
    nodes = np.array([0.0]) if times is None else times
    guess = guess_at(variable, nodes) if times is not None else None
    if guess is None and times is None and variable.start is not None:
        guess = np.array([float(variable.start)])  # type: ignore[arg-type]
    lower = np.broadcast_to(lower, nodes.shape)
    upper = np.broadcast_to(upper, nodes.shape)
    if guess is None:
        fixed_first = lower[0] == upper[0]
        fixed_last = lower[-1] == upper[-1]
        if fixed_first and fixed_last and times is not None:
            fraction = (nodes - span[0]) / (span[1] - span[0]) if span[1] != span[0] else 0 * nodes
            guess = lower[0] + (lower[-1] - lower[0]) * fraction
        elif fixed_first or fixed_last:
            guess = np.full(nodes.shape, lower[0] if fixed_first else lower[-1])
        else:
            guess = np.zeros(nodes.shape)
    return np.clip(guess, lower, upper)


#: A bound sets a scale only when it is within this factor of the guess's magnitude: a loose
#: bound (``tf <= 1e6`` for a tf near 1, ``|u| <= 1e3`` for a u near 5) says that the modeller
#: does not know the magnitude, and scaling by it shrinks the variable to noise in the NLP.
#: Measured (``python benchmarks/scaling.py --near``, iterations on a fixed mesh): the min-time
#: double integrator with ``tf <= 1e6`` took 31 iterations and stopped 2e-3 off with the bound
#: as scale, 17 with the guess (16 with ``tf <= 10``). With a factor of 10, Zermelo's
#: ``tf <= 50`` (guess 5) counts as near: 15 iterations against 29 for ``tf <= 1e6``; with 3
#: both use the guess (31 and 29), so the bound no longer decides. From 30 up, the shuttle's
#: flight path angle (guess within 5 deg, bounds 89 deg) is scaled by its bound: 142
#: iterations instead of 82 on 50 Radau(3) intervals. 1.5 gave the shuttle 66, cart-pole 21.
NEAR = 3.0


def magnitude(guess: float, bounds: tuple[float, float], floor: float = 0.0) -> float:
    """A typical magnitude from a guess's size and the bounds: the guess, raised to a finite
    bound's size where that bound is within :data:`NEAR` times the guess; the bounds alone
    where the guess is zero (no guess); never below ``floor``; 1 where nothing says more.

    >>> from judo.interesso.transcription.starts import magnitude
    >>> magnitude(5.0, (0.1, 12.0)), magnitude(5.0, (0.1, 1e6)), magnitude(0.0, (-1e3, 1e3))
    (12.0, 5.0, 1000.0)
    """
    finite = [abs(b) for b in bounds if math.isfinite(b) and b != 0]
    guess = abs(guess)
    if guess > 0:
        near = [b for b in finite if b <= NEAR * guess]
        scale = max([guess, *near])
    elif len(finite) == 2:
        scale = max(finite)
    else:
        # One small bound and no guess say little of a magnitude (u >= 1e-200 is not tiny).
        scale = max([1.0, *finite])
    scale = max(scale, floor)
    # Scales far below any physical magnitude (|u| <= 1e-200) would underflow in the NLP.
    return max(scale, 1e-20) if scale > 0 else 1.0


def variable_scale(
    variable: VariableData,
    times: np.ndarray | None,
    span: tuple[float, float],
    guess_at: GuessAt = evaluate_guess,
) -> float:
    """A typical magnitude of a variable: its guess's largest size, from a bound only where
    the bound is near it (see :func:`magnitude`) or there is no guess (evaluated by
    ``guess_at``, as in :func:`node_guess`).

    >>> import numpy as np
    >>> from judo.interesso.transcription.starts import variable_scale
    >>> from judo.interface import VariableData
    >>> variable_scale(VariableData(0, "h", phase=0, lower=0.0, start=2.6e5), np.zeros(2), (0, 1))
    260000.0
    >>> loose = VariableData(0, "u", phase=0, lower=-1e3, upper=1e3, start=2.0)
    >>> variable_scale(loose, np.zeros(2), (0, 1))  # the bound is 500 times the guess
    2.0
    """
    guess = guess_at(variable, times) if times is not None else None
    if guess is None and times is None and variable.start is not None:
        guess = np.array([float(variable.start)])  # type: ignore[arg-type]
    size = float(np.max(np.abs(guess))) if guess is not None and guess.size else 0.0
    return magnitude(size, (variable.lower, variable.upper))


def time_scale(guess: float, bounds: tuple[float, float], span: tuple[float, float]) -> float:
    """The scale of a free phase time: its guess's size, at least the guessed duration (a
    time near 0 still moves on the phase's time scale), from a bound only where it is near.

    >>> from judo.interesso.transcription.starts import time_scale
    >>> time_scale(5.0, (0.1, 12.0), (0.0, 5.0)), time_scale(5.0, (0.1, 1e6), (0.0, 5.0))
    (12.0, 5.0)
    >>> time_scale(0.0, (-1.0, 1.0), (0.0, 20.0))  # a free start of a 20 s phase
    20.0
    """
    duration = abs(span[1] - span[0])
    return magnitude(max(abs(guess), duration), bounds, floor=duration)


#: A phase with a free initial or final time lasts at least this fraction of its guessed
#: duration in the NLP. Without it, a free time bounded on one side only collapses: from a
#: start whose states do not fit the dynamics, IPOPT shortens the phase to about 1e-5, where
#: every defect is nearly independent of the controls, and ends LOCALLY_INFEASIBLE (issue 32:
#: the speed-limited double integrator, ``final(t) <= 15`` to ``<= 1000`` with the guess 3 of
#: an optimum 2.27; a user's ``final(t) >= 0.0003`` did not cure it, ``>= 0.003`` did). A
#: floor the solution reaches is lowered by this factor again and the phase solved anew
#: (:mod:`judo.interesso.refinement.rescue`), so that it never decides the answer.
DURATION_FLOOR = 1e-3


def duration_floor(
    span: tuple[float, float], initial: tuple[float, float], final: tuple[float, float]
) -> float:
    """The least duration the NLP allows a phase beyond what the bounds of its ``initial``
    and ``final`` times say: :data:`DURATION_FLOOR` times its guessed ``span``'s length (the
    longest the bounds allow if that is shorter, or if the guess has no length); 0 where the
    bounds keep the phase at least that long already, or where nothing gives a length.

    >>> from judo.interesso.transcription.starts import duration_floor
    >>> inf = float("inf")
    >>> duration_floor((0.0, 3.0), (0.0, 0.0), (-inf, 15.0))  # final(t) <= 15, guessed 3
    0.003
    >>> duration_floor((0.0, 3.0), (0.0, 0.0), (0.1, 15.0))  # final(t) >= 0.1 is more
    0.0
    """
    longest = final[1] - initial[0]
    guessed = span[1] - span[0]
    length = min(guessed, longest) if guessed > 0 else longest
    if not math.isfinite(length) or length <= 0:
        return 0.0
    floor = DURATION_FLOOR * length
    shortest = final[0] - initial[1]  # what the bounds impose, -inf where they do not
    return floor if floor > shortest else 0.0


def warm_started(problem: Problem, solution: Solution) -> Problem:
    """A copy of ``problem`` whose starting guesses are the trajectories of ``solution``."""
    warm = copy.copy(problem)
    warm.variables = [
        dataclasses.replace(
            variable,
            start=solution.trajectories.get(variable.index)
            if variable.is_dynamic
            else solution.static_values.get(variable.index, variable.start),
        )
        for variable in problem.variables
    ]
    warm.phases = [
        dataclasses.replace(phase, initial_start=t0, final_start=tf)
        for phase, t0, tf in zip(problem.phases, solution.phase_initial, solution.phase_final)
    ]
    return warm
