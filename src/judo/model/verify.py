"""Re-simulation: integrate the dynamics under the solved controls, interval by interval.

A solver reports how well its own discretisation meets the dynamics; re-simulation checks the
answer independently of the transcription: each phase is integrated with
:func:`scipy.integrate.solve_ivp` on the mesh intervals of the solution, where the controls may
jump, in two ways:

- the *local* check starts every interval from the solution's own state at the interval's
  start, so it measures the error one interval makes (what the solver's assessment bounds);
- the *drift* simulates the whole phase from the solved initial state, restarting the
  integrator at every mesh boundary with the simulated state carried on, so it measures how
  the interval errors add up (and grow, for an unstable system).

Both are integrated at two tolerances, ``rtol`` and ``1e-2 * rtol``; the deviations are those of
the tighter run and the difference between the runs estimates the integrator's own error.

The right-hand side is compiled by Interesso's CasADi compiler (the transcription's own,
:func:`judo.interesso.compilation.expressions.to_casadi`, checked against judo's numpy evaluator on
every
function by the tests), with the Chebyshev series of the solved references and controls summed
inside the compiled function (:mod:`judo.interesso.compilation.resimulation`); Interesso is
imported only
when a model is verified, so the model layer still imports no CasADi.

>>> import numpy as np
>>> from judo import DynModel, initial, final, derivative
>>> from judo.interface.testing import MockOptimizer
>>> model = DynModel(MockOptimizer)
>>> t = model.phase("t")
>>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 2)
>>> x = model.variable("x", defined_on=t, start=lambda time: np.exp(-time))
>>> _ = model.constraint(derivative(x) == -x)
>>> model.optimize()
>>> model.verify().max_relative_deviation < 1e-9
True
"""

from __future__ import annotations

import math
import numbers

from judo.interface.errors import InvalidOption, NoSolution
from judo.model._verify_phase import _PhaseCheck
from judo.model._verify_report import (
    CONCLUSIVE_MARGIN,
    REFERENCE_FACTOR,
    StateDeviation,
    Verification,
)
from judo.model.reading import Solved

__all__ = ["CONCLUSIVE_MARGIN", "REFERENCE_FACTOR", "StateDeviation", "Verification", "resimulate"]

_METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")


def resimulate(
    solved: Solved,
    rtol: float = 1e-10,
    atol: float = 1e-10,
    method: str = "DOP853",
    samples: int = 200,
) -> Verification:
    """Re-simulate every phase of a solved model and compare the states with the solution
    (what ``model.verify()`` and :func:`judo.verify` do).

    The integration pieces are the mesh intervals of the solution (read from the trajectories'
    ``edges``, as Interesso's piecewise polynomials have them, else from the summary's
    ``interval_errors``; a solution without a mesh is one interval), so that no integration
    step crosses a boundary where the controls may jump. On each, the dynamics are integrated
    with the solved controls and static variables twice: from the solution's state at the
    interval's start (the local check, all intervals at once), and from the simulated state
    carried on from the previous interval (the drift, one interval after another). The states
    are compared with the solution at about ``samples`` times along each phase, evenly spaced
    within each interval and including every interval's end.

    A state's scale is ``1 + max |x(t)|`` of the solved trajectory at those times; deviations
    are relative to it. The integrator follows the deviation from the solved polynomial (see
    :class:`~judo.model._verify_phase._PhaseCheck`), with the absolute tolerance
    ``atol * scale`` per state, so ``atol`` is about the smallest relative deviation it
    resolves. Both checks run at ``(rtol, atol)`` and at 1e-2 of both; the deviations
    reported are the tighter run's, and the largest difference between the runs is the
    integrator's error estimate (an overestimate of the tighter run's error). An integration
    that fails does not raise: the result has ``success`` False, a ``message`` and NaN
    deviations.

    Args:
        solved: the problem and its current solution (``model.verify()`` raises
            :class:`~judo.interface.errors.OptimizeNotCalled` when there is none).
        rtol, atol: the tolerances of :func:`scipy.integrate.solve_ivp` (atol per unit scale);
            the reference run uses 1e-2 of each.
        method: a ``solve_ivp`` method name. DOP853, the default, was the fastest on the seeds
            (LSODA as fast but with a 10-100 times larger error estimate, RK45 twice as slow,
            Radau ten times slower); for stiff dynamics use Radau or BDF, which are given
            CasADi's exact Jacobian (block diagonal over the stacked intervals), or LSODA.
        samples: about the number of comparison times along each phase (at least one per
            interval: its end).

    >>> from judo.model.reading import Solved
    >>> from judo.model.verify import resimulate
    >>> from judo import DynModel, initial, final, derivative
    >>> from judo.interface.testing import MockOptimizer
    >>> model = DynModel(MockOptimizer)
    >>> t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 2)
    >>> x = model.variable("x", defined_on=t, start=lambda time: 1 - time / 2)
    >>> _ = model.constraint(derivative(x) == -x)
    >>> model.optimize()
    >>> check = resimulate(Solved(model.problem, model.solution, model))
    >>> round(check.worst.final_deviation, 6)  # exp(-2) against 0
    0.135335
    """
    _check_options(rtol, atol, method, samples)
    solution, problem = solved.solution, solved.problem
    known = {**solution.trajectories, **solution.static_values}
    missing = [variable.name for variable in problem.variables if variable.index not in known]
    if missing:
        raise NoSolution(
            f"verify: the last solve ({solution.termination_status.name}) returned no value for "
            f"{', '.join(missing)}, so there is nothing to re-simulate"
        )
    rows: list[StateDeviation] = []
    failures: list[tuple[str, float]] = []
    intervals = 0
    for phase in range(len(problem.phases)):
        if not problem.states(phase):
            continue
        check = _PhaseCheck(problem, solution, phase, rtol, atol, method, samples)
        phase_rows, failure = check.run()
        rows.extend(phase_rows)
        intervals += check.intervals
        if failure is not None:
            failures.append(failure)
    message = "; ".join(message for message, _ in failures)
    reached = failures[0][1] if failures else math.nan
    status = solution.termination_status.name
    return Verification(
        tuple(rows), not failures, message, reached, method, rtol, atol, intervals, status
    )


def _check_options(rtol: float, atol: float, method: str, samples: int) -> None:
    for label, tolerance in (("rtol", rtol), ("atol", atol)):
        if not (isinstance(tolerance, (int, float)) and tolerance > 0):
            raise InvalidOption(f"verify: {label} must be a positive number, got {tolerance!r}")
    if method not in _METHODS:
        raise InvalidOption(f"verify: method must be one of {', '.join(_METHODS)}; got {method!r}")
    if not (
        isinstance(samples, numbers.Integral) and not isinstance(samples, bool) and samples > 0
    ):
        raise InvalidOption(f"verify: samples must be a positive integer, got {samples!r}")
