"""Re-simulation: integrate the dynamics under the solved controls, interval by interval.

A solver reports how well its own discretisation meets the dynamics; re-simulation checks the
answer independently. The right-hand sides are compiled from the model's expressions into
plain Python and numpy code (not the solver's compiled functions), and each phase is integrated
with :func:`scipy.integrate.solve_ivp` on the mesh intervals of the solution, where the
controls may jump, in two ways:

- the *local* check starts every interval from the solution's own state at the interval's
  start, so it measures the error one interval makes (what the solver's assessment bounds);
- the *drift* simulates the whole phase from the solved initial state, restarting the
  integrator at every mesh boundary with the simulated state carried on, so it measures how
  the interval errors add up (and grow, for an unstable system).

Both are integrated at two tolerances, ``rtol`` and ``1e-2 * rtol``; the deviations are those of
the tighter run and the difference between the runs estimates the integrator's own error.

>>> from judo import DynModel, initial, final, derivative
>>> model = DynModel(MockOptimizer)
>>> t = model.phase("t")
>>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 2)
>>> x = model.variable("x", defined_on=t, start=lambda time: np.exp(-time))
>>> _ = model.constraint(derivative(x) == -x)
>>> model.optimize()
>>> verify(model).max_relative_deviation < 1e-9
True
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from judo.interface.errors import InvalidOption, NoSolution, UnsupportedError
from judo.interface.evaluate import evaluate
from judo.interface.expressions import (
    Binary,
    Constant,
    Expression,
    Final,
    Initial,
    NamedRef,
    PhaseTime,
    Unary,
    VariableRef,
)
from judo.interface.problem import Problem
from judo.interface.solution import Solution, Trajectory

if TYPE_CHECKING:
    from judo.model.dynmodel import DynModel

__all__ = ["StateDeviation", "Verification", "verify"]

_METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
# The reference run is this much tighter than the user's tolerances; the difference between the
# two runs is the integrator's error estimate.
REFERENCE_FACTOR = 1e-2
# A deviation is measured conclusively when the integrator's error is this much smaller.
CONCLUSIVE_MARGIN = 10.0
# The smallest relative tolerance solve_ivp accepts (100 machine epsilons), and a little more.
_SMALLEST_RTOL = 2.3e-14
_HEADER = ("phase", "state", "local max", "at time", "local ends", "max deviation", "at time",
           "final deviation", "relative max", "relative final", "integrator")  # fmt: skip


@dataclass(frozen=True)
class StateDeviation:
    """How far one solved state is from its re-simulations, absolutely and relative to its scale.

    The first fields are the drift, the whole phase simulated from the solved initial state:
    its largest deviation, where, and the deviation at the end of the phase. The ``local_``
    fields are the local check, every mesh interval started from the solution's own state at
    its start: the largest relative deviation within any one interval, where, at the end of the
    last interval, and the largest at an interval's end (what one interval hands on to the
    next; collocation is often far more accurate at the mesh points than between them). The
    scale is ``1 + max |x(t)|`` of the solved trajectory over the comparison times; the
    relative deviations are the absolute ones divided by it. The ``integrator_error`` fields
    estimate the integrator's own relative error in each check: the largest difference between
    the runs at the tolerances asked for and at 1e-2 of them. NaN where not computed.

    >>> row = StateDeviation("t", "x", 2e-3, 1.5, 1e-3, 1e-3, 5e-4, 2.0, local_relative_max=1e-5)
    >>> row.relative_max, row.local_relative_max
    (0.001, 1e-05)
    """

    phase: str
    state: str
    max_deviation: float
    at_time: float
    final_deviation: float
    relative_max: float
    relative_final: float
    scale: float
    local_relative_max: float = math.nan
    local_at_time: float = math.nan
    local_relative_final: float = math.nan
    local_relative_end: float = math.nan
    local_integrator_error: float = math.nan
    integrator_error: float = math.nan

    @property
    def conclusive(self) -> bool:
        """Whether both checks' integrator errors are well below (10x) their deviations.

        >>> row = StateDeviation("t", "x", 1.0, 0.0, 1.0, 1e-6, 1e-6, 1.0, local_relative_max=1e-8,
        ...                      local_integrator_error=1e-12, integrator_error=1e-11)
        >>> from dataclasses import replace
        >>> row.conclusive, replace(row, integrator_error=1e-7).conclusive
        (True, False)
        """
        return _conclusive(self.local_relative_max, self.local_integrator_error) and _conclusive(
            self.relative_max, self.integrator_error
        )


@dataclass(frozen=True)
class Verification:
    """The result of :func:`verify`: one row per state, and whether every integration ran.

    ``success`` is False when an integration stopped early (the solver failed, or a right-hand
    side was NaN or infinite); ``message`` then says why and ``time_reached`` where.
    ``intervals`` counts the integration pieces (mesh intervals) over all phases.

    >>> check = Verification((StateDeviation("t", "x", 2e-3, 1.5, 1e-3, 1e-3, 5e-4, 2.0),))
    >>> check.worst.state, check.max_relative_deviation
    ('x', 0.001)
    """

    rows: tuple[StateDeviation, ...] = ()
    success: bool = True
    message: str = ""
    time_reached: float = math.nan
    method: str = "DOP853"
    rtol: float = 1e-10
    atol: float = 1e-10
    intervals: int = 0

    @property
    def reference_rtol(self) -> float:
        """The tolerance of the tighter run, whose deviations are reported.

        >>> Verification(rtol=1e-10).reference_rtol
        1e-12
        """
        return _reference(self.rtol)

    @property
    def worst(self) -> StateDeviation | None:
        """The row with the largest relative drift (a NaN one first); None with no rows.

        >>> print(Verification().worst)
        None
        """
        if not self.rows:
            return None
        return max(self.rows, key=lambda row: _nan_last(row.relative_max))

    @property
    def worst_local(self) -> StateDeviation | None:
        """The row with the largest relative deviation of one interval; None with no rows.

        >>> print(Verification().worst_local)
        None
        """
        if not self.rows:
            return None
        return max(self.rows, key=lambda row: _nan_last(row.local_relative_max))

    @property
    def max_relative_deviation(self) -> float:
        """The largest relative drift of any state (NaN if one was not computed).

        >>> Verification().max_relative_deviation
        0.0
        """
        worst = self.worst
        return 0.0 if worst is None else worst.relative_max

    @property
    def max_local_deviation(self) -> float:
        """The largest relative deviation any one interval makes (NaN if not computed).

        >>> Verification().max_local_deviation
        0.0
        """
        worst = self.worst_local
        return 0.0 if worst is None else worst.local_relative_max

    @property
    def max_integrator_error(self) -> float:
        """The largest estimate of the integrator's own relative error, in either check.

        >>> Verification().max_integrator_error
        0.0
        """
        errors = [e for row in self.rows for e in (row.local_integrator_error,
                                                   row.integrator_error)]  # fmt: skip
        return max(errors, key=_nan_last, default=0.0)

    @property
    def conclusive(self) -> bool:
        """Whether every deviation reported is well above the integrator's own error.

        >>> Verification().conclusive
        True
        """
        return self.success and all(row.conclusive for row in self.rows)

    def conclusion(self) -> str:
        """The verdict printed under the table.

        >>> Verification().conclusion()
        'no states to verify'
        """
        if not self.success:
            return f"re-simulation failed: {self.message}"
        worst, local = self.worst, self.worst_local
        if worst is None or local is None:
            return "no states to verify"
        local_error, drift_error = _largest(self.rows, "local"), _largest(self.rows, "drift")
        end = max((row.local_relative_end for row in self.rows), key=_nan_last)
        lines = [
            f"largest deviation: {worst.state} {worst.max_deviation:.1e} "
            f"({worst.relative_max:.1e} relative) at {worst.phase} = {worst.at_time:.6g}",
            f"largest in one interval: {local.state} {local.local_relative_max:.1e} relative "
            f"at {local.phase} = {local.local_at_time:.6g}; at an interval's end {end:.1e}",
        ]
        doubtful = [
            f"the {label} is inconclusive below {CONCLUSIVE_MARGIN * error:.1e}"
            for label, deviation, error in (("local check", self.max_local_deviation, local_error),
                                            ("drift", self.max_relative_deviation, drift_error))
            if not _conclusive(deviation, error)
        ]  # fmt: skip
        verdict = "; ".join(doubtful) + " (the integrator's own error is not well below it)" \
            if doubtful else "both checks conclusive"  # fmt: skip
        lines.append(f"integrator error {local_error:.1e} locally, {drift_error:.1e} over the "
                     f"phase: {verdict}")  # fmt: skip
        return "\n".join(lines)

    def __str__(self) -> str:
        cells = [_HEADER] + [_cells(row) for row in self.rows]
        widths = [max(len(line[k]) for line in cells) for k in range(len(_HEADER))]
        title = (
            f"judo re-simulation ({self.method}, rtol {self.rtol:g} and "
            f"{self.reference_rtol:g}, atol {self.atol:g} and {_reference(self.atol):g} per "
            f"unit scale; {self.intervals} intervals)"
        )
        lines = [title]
        for line in cells:
            text = [f"{c:<{w}}" if k < 2 else f"{c:>{w}}" for k, (c, w) in
                    enumerate(zip(line, widths))]  # fmt: skip
            lines.append("  " + "  ".join(text).rstrip())
        lines.append(self.conclusion())
        return "\n".join(lines)


def verify(
    model: DynModel,
    rtol: float = 1e-10,
    atol: float = 1e-10,
    method: str = "DOP853",
    samples: int = 200,
) -> Verification:
    """Re-simulate every phase of a solved model and compare the states with the solution.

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
    :class:`_PhaseCheck`), with the absolute tolerance ``atol * scale`` per state, so ``atol``
    is about the smallest relative deviation it resolves. Both checks run at ``(rtol, atol)``
    and at 1e-2 of both; the deviations reported are the tighter run's, and the largest
    difference between the runs is the integrator's error estimate (an overestimate of the
    tighter run's error). An integration that fails does not raise: the result has
    ``success`` False, a ``message`` and NaN deviations.

    Args:
        model: a solved model (raises :class:`~judo.interface.errors.OptimizeNotCalled`
            otherwise).
        rtol, atol: the tolerances of :func:`scipy.integrate.solve_ivp` (atol per unit scale);
            the reference run uses 1e-2 of each.
        method: a ``solve_ivp`` method name. DOP853, the default, was the fastest on the seeds
            (LSODA as fast but with a 10-100 times larger error estimate, RK45 twice as slow,
            Radau ten times slower); for stiff dynamics use Radau, BDF or LSODA, which are
            given the Jacobian's block structure of the stacked intervals.
        samples: about the number of comparison times along each phase (at least one per
            interval: its end).

    >>> from judo import DynModel, initial, final, derivative
    >>> model = DynModel(MockOptimizer)
    >>> t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 2)
    >>> x = model.variable("x", defined_on=t, start=lambda time: 1 - time / 2)
    >>> _ = model.constraint(derivative(x) == -x)
    >>> model.optimize()
    >>> round(verify(model).worst.final_deviation, 6)  # exp(-2) against 0
    0.135335
    """
    _check_options(rtol, atol, method, samples)
    solution, problem = model.solution, model.problem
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
    return Verification(tuple(rows), not failures, message, reached, method, rtol, atol,
                        intervals)  # fmt: skip


class _NotFinite(Exception):
    """Raised inside the right-hand side to stop the integration at a NaN or infinity."""

    def __init__(self, time: float, state: str) -> None:
        super().__init__(time, state)
        self.time, self.state = time, state


class _PhaseCheck:
    """The local check and the drift of one phase, each at two tolerances.

    Both integrate the deviation ``e = x - p`` from a reference ``p``: on each interval, the
    solution's own state polynomial, re-represented as a Chebyshev series (see
    :class:`_Series`), so that ``e' = f(p + e, u, t) - p'(t)``. The simulated state is
    ``p + e``, the solution of ``x' = f(x, u, t)`` exactly as a direct integration would give
    it, but the integrator follows a quantity as small as the solution's error, whose
    derivative is the residual: it takes fewer steps for the same absolute accuracy, and the
    deviation is not the difference of two nearly equal numbers. Where a state's trajectory is
    not a polynomial the series reproduces, its reference is zero: ``x`` itself is integrated.
    """

    def __init__(self, problem: Problem, solution: Solution, phase: int, rtol: float,
                 atol: float, method: str, samples: int) -> None:  # fmt: skip
        self.name = problem.phases[phase].name
        self.states = problem.states(phase)
        self.names = [problem.variables[index].name for index in self.states]
        self.method, self.rtol, self.atol = method, rtol, atol
        controls = problem.controls(phase)
        t0, tf = solution.phase_initial[phase], solution.phase_final[phase]
        states = [solution.trajectories[index] for index in self.states]
        inputs = [solution.trajectories[index] for index in controls]
        self.edges = _mesh_edges(states + inputs, solution.summary.interval_errors.get(self.name),
                                 t0, tf)  # fmt: skip
        self.intervals = self.edges.size - 1
        # Comparison times, evenly spaced in each interval, the interval's end included.
        per_interval = max(1, math.ceil(samples / max(1, self.intervals)))
        self.tau = np.arange(1, per_interval + 1) / per_interval
        starts = self.edges[:-1]
        self.steps = np.diff(self.edges)
        self.times = starts[:, None] + self.steps[:, None] * self.tau  # intervals x samples
        n = len(states)
        self.solved = np.array([x(self.times) for x in states]).reshape((n,) + self.times.shape)
        at_starts = np.array([x(starts) for x in states]).reshape(n, -1)
        self.initial = np.array([x(t0) for x in states])
        magnitude = np.concatenate([np.abs(self.solved).reshape(n, -1),
                                    np.abs(self.initial)[:, None]], axis=1)  # fmt: skip
        self.scales = 1.0 + np.max(magnitude, axis=1)
        self.references = _Series(states, self.edges)
        self.references.keep_exact()
        self.controls = _Series(inputs, self.edges)
        # The simulated state minus the solved one is e + offset at each comparison time, and
        # an interval starts from e = (simulated minus solved state there) + start offset.
        self.offsets = self.references.values_at(self.tau) - self.solved
        self.start_offsets = at_starts - self.references.values_at(np.zeros(1))[:, :, 0]
        self.rhs = _compile(problem, solution, phase, self.states, controls)

    def run(self) -> tuple[list[StateDeviation], tuple[str, float] | None]:
        """The rows of the phase's states, and ``(message, time reached)`` if it failed."""
        n = len(self.states)
        nan = np.full((n,) + self.times.shape, np.nan)
        runs: dict[tuple[str, float], np.ndarray] = {}
        failures: dict[str, tuple[str, float]] = {}
        for rtol, atol in ((self.rtol, self.atol), (_reference(self.rtol),
                                                    _reference(self.atol))):  # fmt: skip
            scaled = atol * self.scales
            runs["local", rtol] = runs["drift", rtol] = nan
            try:
                if not np.all(np.isfinite(self.initial)):
                    raise _Stopped("the solved initial state is not finite", self.edges[0])
                runs["local", rtol] = self._shoot(
                    np.zeros((1,) + self.start_offsets.shape), rtol, scaled
                )[0]
            except _Stopped as stop:
                failures.setdefault("local", (stop.message, stop.time))
            try:
                if not np.all(np.isfinite(self.initial)):
                    raise _Stopped("the solved initial state is not finite", self.edges[0])
                runs["drift", rtol] = self._drift(rtol, scaled)
            except _Stopped as stop:
                failures.setdefault("drift", (stop.message, stop.time))
        failure = None
        # The drift's failure is the simulation's; the local check's is reported without one.
        for check, label in (("drift", ""), ("local", " (local check)")):
            if check in failures:
                message, time = failures[check]
                failure = (f"phase {self.name!r}{label}: {message} at {self.name} = {time:.6g}",
                           time)  # fmt: skip
                break
        loose, tight = self.rtol, _reference(self.rtol)
        local, drift = runs["local", tight], runs["drift", tight]
        local_error = _relative_max(runs["local", loose] - local, self.scales)
        drift_error = _relative_max(runs["drift", loose] - drift, self.scales)
        flat_times = self.times.reshape(-1)
        rows = []
        for k, state in enumerate(self.names):
            scale = float(self.scales[k])
            drift_k, local_k = np.abs(drift[k]).reshape(-1), np.abs(local[k]).reshape(-1)
            if drift_k.size == 0:  # a phase of zero length: nothing moves
                drift_k = local_k = np.zeros(1)
                flat_times = np.array([self.edges[0]])
            worst, worst_local = int(np.argmax(drift_k)), int(np.argmax(local_k))
            largest, last = float(drift_k[worst]), float(drift_k[-1])
            rows.append(StateDeviation(
                self.name, state, largest, _time(flat_times, worst, largest), last,
                largest / scale, last / scale, scale,
                local_relative_max=float(local_k[worst_local]) / scale,
                local_at_time=_time(flat_times, worst_local, float(local_k[worst_local])),
                local_relative_final=float(local_k[-1]) / scale,
                local_relative_end=float(np.max(np.abs(local[k][:, -1]), initial=0.0)) / scale,
                local_integrator_error=float(local_error[k]),
                integrator_error=float(drift_error[k]),
            ))  # fmt: skip
        return rows, failure

    def _shoot(self, carried: np.ndarray, rtol: float, atol: np.ndarray) -> np.ndarray:
        """The deviations of every interval from given start deviations, all integrated at once.

        ``carried`` is (copies, states, intervals): the simulated minus the solved state at each
        interval's start, for each copy. The intervals (and copies) are independent, so they
        are stacked into one system in the normalised time ``tau`` of [0, 1] and the right-hand
        side is evaluated on arrays, one numpy call per operation for all of them.
        ``solve_ivp``'s steps control the root mean square of the scaled errors, so the
        tolerances are divided by the square root of the number of pieces: then each piece's
        error is controlled as tightly as if it were integrated alone.
        """
        copies, n, intervals = carried.shape
        if intervals == 0:
            return np.empty((copies, n, 0, self.tau.size))
        pieces = copies * intervals
        starts, steps = np.tile(self.edges[:-1], copies), np.tile(self.steps, copies)
        ends = np.tile(np.nextafter(self.edges[1:], -np.inf), copies)
        shrink = math.sqrt(pieces)
        rhs, references, controls = self.rhs, self.references, self.controls

        def f(tau: float, y: np.ndarray) -> np.ndarray:
            # The vector is piece-major (a piece's states are adjacent), so the Jacobian is
            # banded, which LSODA and Radau exploit.
            deviation = y.reshape(pieces, n).T
            basis = references.basis(tau)
            times = np.minimum(starts + steps * tau, ends)
            inputs = np.tile(controls.all_at(basis, times[:intervals]), copies)
            state = np.tile(references.coefficients @ basis, copies) + deviation
            derivative = steps * rhs.vector(times, state, inputs)
            if not np.all(np.isfinite(derivative)):
                k, j = np.argwhere(~np.isfinite(derivative))[0]
                raise _Stopped(f"the right-hand side of derivative({self.names[k]}) is not "
                               "finite", float(times[j]))  # fmt: skip
            slope = np.tile(references.derivatives @ basis, copies)
            return (derivative - slope).T.reshape(-1)

        initial = (carried + self.start_offsets).transpose(0, 2, 1).reshape(-1)
        options = _stiff_options(self.method, n, pieces)
        result, _ = _solve(
            f,
            initial,
            self.tau,
            self.method,
            max(rtol / shrink, _SMALLEST_RTOL),
            np.tile(atol, pieces) / shrink,
            options,
            starts[0],
            steps[0],
        )
        result = result.reshape(copies, intervals, n, self.tau.size).transpose(0, 2, 1, 3)
        return result + self.offsets

    def _drift(self, rtol: float, atol: np.ndarray) -> np.ndarray:
        """The deviations of the phase simulated interval by interval, the state carried on."""
        n = len(self.states)
        out = np.empty((n, self.intervals, self.tau.size))
        # The simulated minus the solved state at the interval's start: zero at the first, as
        # the simulation starts from the solved initial state.
        carried = np.zeros(n)
        first_step: float | None = None
        for k in range(self.intervals):
            start, step = float(self.edges[k]), float(self.steps[k])
            end = float(np.nextafter(self.edges[k + 1], -np.inf))
            f = self.rhs.scalar_in_interval(self.references, self.controls, k, start, step, end,
                                            self.names)  # fmt: skip
            result, largest = _solve(
                f,
                carried + self.start_offsets[:, k],
                self.tau,
                self.method,
                rtol,
                atol,
                {},
                start,
                step,
                first_step,
            )
            out[:, k] = result + self.offsets[:, k]
            carried = out[:, k, -1]
            # The next interval starts with the largest step this one took, in time: neighbouring
            # intervals of a refined mesh are about equally hard.
            if k + 1 < self.intervals:
                first_step = min(1.0, largest * step / float(self.steps[k + 1]))
        return out


class _Stopped(Exception):
    """An integration that could not go on: why, and at which time."""

    def __init__(self, message: str, time: float) -> None:
        super().__init__(message, time)
        self.message, self.time = message, float(time)


def _solve(f: Callable[[float, np.ndarray], np.ndarray], initial: np.ndarray, tau: np.ndarray,
           method: str, rtol: float, atol: np.ndarray, options: dict[str, Any], start: float,
           step: float, first_step: float | None = None) -> tuple[np.ndarray, float]:  # fmt: skip
    """``y`` at the normalised times ``tau`` of one piece (components x times), and its
    largest step.

    This is :func:`scipy.integrate.solve_ivp`'s loop, written out so that a piece can start
    with the step its neighbour ended with: from the default first step, which is small, the
    step can grow only tenfold per step, and several steps per interval went to that growth.
    The dense output is computed only for the steps that hold a comparison time.
    """
    # SciPy is imported here so that importing judo stays light.
    import scipy.integrate

    try:
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            solver = getattr(scipy.integrate, method)(
                f, 0.0, initial, 1.0, rtol=rtol, atol=atol, first_step=first_step, **options
            )
            out = np.empty((initial.size, tau.size))
            done, largest = 0, 0.0
            while solver.status == "running":
                message = solver.step()
                if solver.status == "failed":
                    raise _Stopped(f"the integrator failed ({message})", start + step * solver.t)
                largest = max(largest, solver.step_size)
                upto = int(np.searchsorted(tau, solver.t, side="right"))
                if upto > done:
                    # A comparison time at the step's end needs no interpolation, and an
                    # interpolant costs the higher-order methods extra evaluations.
                    inside = upto - 1 if tau[upto - 1] == solver.t else upto
                    if inside > done:
                        out[:, done:inside] = solver.dense_output()(tau[done:inside])
                    if inside < upto:
                        out[:, upto - 1] = solver.y
                    done = upto
    except _NotFinite as stop:
        raise _Stopped(f"the right-hand side of derivative({stop.state}) is not finite",
                       stop.time) from None  # fmt: skip
    return out, largest


def _stiff_options(method: str, n: int, pieces: int) -> dict[str, Any]:
    """The Jacobian's structure of the stacked pieces, for the implicit methods."""
    if method == "LSODA":
        return {"lband": n - 1, "uband": n - 1}
    if method in ("Radau", "BDF"):
        from scipy.sparse import block_diag

        return {"jac_sparsity": block_diag([np.ones((n, n))] * pieces)}
    return {}


class _Series:
    """Trajectories on each mesh interval as Chebyshev series, sampled once.

    A solved trajectory is a polynomial on each interval (of degree at most 10 in Interesso),
    so its values at 21 Chebyshev points of the interval determine it: the Chebyshev series
    through them reproduces it to rounding, and so does the series' derivative. Inside the
    integration, where calling a trajectory costs more than the right-hand side, the series are
    summed instead, all at once as a matrix product with the Chebyshev polynomials' values. A
    series is *exact* on an interval when it reproduces the trajectory at the points halfway
    between the nodes and its last coefficients are at rounding level; elsewhere a control's
    trajectory is called, and a state's reference is zero.

    >>> from judo.interface.testing.mock import FunctionTrajectory
    >>> cube = _Series([FunctionTrajectory(lambda t: t**3, 0.0, 2.0)], np.array([0, 1, 2.]))
    >>> cube.values_at(np.array([0.5])).round(12).tolist(), bool(cube.exact.all())
    ([[[0.125], [3.375]]], True)
    """

    def __init__(self, trajectories: Sequence[Trajectory], edges: np.ndarray,
                 degree: int = 20) -> None:  # fmt: skip
        from numpy.polynomial import chebyshev

        self.trajectories = list(trajectories)
        self.degree = degree
        self._orders = np.arange(degree + 1, dtype=float)
        self.starts, self.steps = edges[:-1], np.diff(edges)
        # The last time inside an interval: at its end boundary, a trajectory may already give
        # the next interval's value, where the controls jump.
        self.ends = np.nextafter(edges[1:], -np.inf)
        count, intervals = len(self.trajectories), self.starts.size
        x = -np.cos(np.pi * np.arange(degree + 1) / degree)  # in [-1, 1], increasing
        halfway = (x[:-1] + x[1:]) / 2
        self.coefficients = np.zeros((count, intervals, degree + 1))
        self.exact = np.zeros((count, intervals), dtype=bool)
        for c, trajectory in enumerate(self.trajectories):
            if intervals == 0:
                break
            values = np.asarray(trajectory(self._times(x)), dtype=float).reshape(intervals, -1)
            finite = np.isfinite(values).all(axis=1)
            values = np.where(finite[:, None], values, 0.0)
            coefficients = chebyshev.chebfit(x, values.T, degree).T  # intervals x coefficients
            scale = 1.0 + np.max(np.abs(values), axis=1)
            direct = np.asarray(trajectory(self._times(halfway)), dtype=float).reshape(
                intervals, -1)  # fmt: skip
            series = chebyshev.chebval(halfway, coefficients.T)  # intervals x points
            reproduces = np.max(np.abs(series - direct), axis=1) <= 1e-13 * scale
            settled = np.max(np.abs(coefficients[:, -5:]), axis=1) <= 1e-15 * scale
            self.exact[c] = finite & reproduces & settled
            self.coefficients[c] = coefficients
        # The derivatives in the normalised time tau = (x + 1) / 2 of each interval.
        self.derivatives = np.zeros_like(self.coefficients)
        if intervals:
            self.derivatives[:, :, :-1] = 2 * chebyshev.chebder(self.coefficients, axis=2)

    def _times(self, x: np.ndarray) -> np.ndarray:
        """The times of the normalised points ``x`` (in [-1, 1]) of every interval."""
        at = self.starts[:, None] + self.steps[:, None] * (x + 1) / 2
        return np.minimum(at, self.ends[:, None])

    def keep_exact(self) -> None:
        """Make the series zero where it is not exact (a state's reference: integrate x)."""
        self.coefficients[~self.exact] = 0.0
        self.derivatives[~self.exact] = 0.0

    def basis(self, tau: float) -> np.ndarray:
        """The Chebyshev polynomials T_0 ... T_degree at normalised time ``tau``."""
        # T_k(cos theta) = cos(k theta): one numpy call, cheaper than the recurrence in Python.
        return np.cos(self._orders * math.acos(min(max(2.0 * tau - 1.0, -1.0), 1.0)))

    def values_at(self, tau: np.ndarray) -> np.ndarray:
        """The series at normalised times ``tau`` of every interval: (series, intervals, tau)."""
        from numpy.polynomial import chebyshev

        return self.coefficients @ chebyshev.chebvander(2 * tau - 1, self.degree).T

    def all_at(self, basis: np.ndarray, times: np.ndarray) -> np.ndarray:
        """Every series on every interval, given the basis and each interval's time there.

        Where a series is not exact, its trajectory is called at the interval's time.
        """
        out = self.coefficients @ basis
        for c, trajectory in enumerate(self.trajectories):
            inexact = ~self.exact[c]
            if inexact.any():
                out[c, inexact] = trajectory(times[inexact])
        return out

    def scalar(self, k: int, references: _Series) -> Callable[[float, float], tuple]:
        """``(tau, t) -> (state references, their derivatives, controls)`` on interval ``k``.

        ``self`` holds the controls. One matrix product gives all three as float lists.
        """
        n = len(references.trajectories)
        matrix = np.concatenate([references.coefficients[:, k], references.derivatives[:, k],
                                 self.coefficients[:, k]])  # fmt: skip
        inexact = [(c, u) for c, (u, exact) in enumerate(zip(self.trajectories, self.exact[:, k]))
                   if not exact]  # fmt: skip
        basis = references.basis

        def at(tau: float, t: float) -> tuple[list[float], list[float], list[float]]:
            values = (matrix @ basis(tau)).tolist()
            controls = values[2 * n :]
            for c, trajectory in inexact:
                controls[c] = float(trajectory(t))
            return values[:n], values[n : 2 * n], controls

        return at


_MATH = {"neg": "-", "sin": "math.sin", "cos": "math.cos", "tan": "math.tan", "exp": "math.exp",
         "log": "math.log", "sqrt": "math.sqrt", "sinh": "math.sinh", "cosh": "math.cosh",
         "tanh": "math.tanh", "arcsin": "math.asin", "arccos": "math.acos",
         "arctan": "math.atan", "abs": "abs"}  # fmt: skip
_NUMPY = {"neg": "-", "abs": "np.abs", **{name: f"np.{name}" for name in (
    "sin", "cos", "tan", "exp", "log", "sqrt", "sinh", "cosh", "tanh", "arcsin", "arccos",
    "arctan")}}  # fmt: skip


class _RightHandSide:
    """A phase's dynamics compiled to Python source, once for floats and once for arrays.

    Walking the expression trees at every call is what made the re-simulation slow; the
    generated functions compute each node once, in order, with shared subexpressions (named
    expressions) kept in local variables. The float version uses :mod:`math`, which raises
    where numpy returns NaN, so its exceptions mean "not finite".
    """

    def __init__(self, scalar: Callable[..., tuple], vector: Callable[..., tuple]) -> None:
        self._scalar, self._vector = scalar, vector

    def vector(self, t: np.ndarray, states: np.ndarray, controls: np.ndarray) -> np.ndarray:
        """The derivatives (states x intervals) at times ``t`` (one per interval)."""
        with np.errstate(all="ignore"):
            values = self._vector(t, states, controls)
        out = np.empty((len(values),) + t.shape)
        for i, value in enumerate(values):
            out[i] = value  # a constant right-hand side is broadcast
        return out

    def scalar_in_interval(
        self, references: _Series, controls: _Series, k: int, start: float, step: float,
        end: float, names: list[str],
    ) -> Callable[[float, np.ndarray], np.ndarray]:  # fmt: skip
        """``(tau, e) -> de/dtau`` on interval ``k`` of length ``step``, for ``solve_ivp``."""
        scalar, at = self._scalar, controls.scalar(k, references)

        def f(tau: float, e: np.ndarray) -> np.ndarray:
            t = min(start + step * tau, end)
            reference, slope, inputs = at(tau, t)
            state = [p + d for p, d in zip(reference, e.tolist())]
            try:
                values = scalar(t, state, inputs)
                # The sum is finite if every value is (an overflowing sum is checked below).
                finite = math.isfinite(sum(values))
            except (ArithmeticError, ValueError, TypeError):
                finite = False
            if not finite:
                # The array version gives NaN where the float one raised: it says which state.
                values = self.vector(
                    np.array([t]),
                    np.array(state)[:, None],
                    np.array(inputs, dtype=float).reshape(-1, 1),
                )[:, 0]
                bad = [name for name, v in zip(names, values) if not math.isfinite(v)]
                if bad:
                    raise _NotFinite(t, bad[0])
            return np.array([step * v - s for v, s in zip(values, slope)])

        return f


def _compile(problem: Problem, solution: Solution, phase: int, states: list[int],
             controls: list[int]) -> _RightHandSide:  # fmt: skip
    """The right-hand sides of ``states`` as generated functions ``(t, y, u) -> tuple``."""
    position = {index: f"y[{k}]" for k, index in enumerate(states)}
    position.update({index: f"u[{k}]" for k, index in enumerate(controls)})

    def span(index: int) -> tuple[float, float]:
        return solution.phase_initial[index], solution.phase_final[index]

    lookup: dict[int, object] = {**solution.trajectories, **solution.static_values}
    lines: list[str] = []
    names: dict[int, str] = {}
    constants: list[float] = []

    def emit(node: Expression, functions: dict[str, str]) -> str:
        key = id(node)
        if key in names:
            return names[key]
        if isinstance(node, Constant):
            return repr(float(node.value))
        if isinstance(node, VariableRef):
            if not node.is_dynamic:
                return repr(float(solution.static_values[node.index]))
            if node.index not in position:
                raise UnsupportedError(f"verify: `{node}` of another phase in the dynamics of "
                                       f"phase {problem.phases[phase].name!r}")  # fmt: skip
            return position[node.index]
        if isinstance(node, PhaseTime):
            return "t"
        if isinstance(node, (Initial, Final)):
            # A boundary value is a number for the integration: the solution's.
            value = evaluate(node, lookup.__getitem__, None, span)
            constants.append(float(value))  # type: ignore[arg-type]
            text = f"c[{len(constants) - 1}]"
        elif isinstance(node, NamedRef):
            return emit(node.expression, functions)
        elif isinstance(node, Unary):
            argument = emit(node.argument, functions)
            text = f"{functions[node.function]}({argument})"
        elif isinstance(node, Binary):
            left, right = emit(node.left, functions), emit(node.right, functions)
            if node.operator == "**" and functions is _MATH:
                text = f"math.pow({left}, {right})"
            else:
                text = f"({left} {node.operator} {right})"
        else:
            raise UnsupportedError(f"verify: `{node}` cannot be re-simulated")
        name = f"v{len(names)}"
        lines.append(f"    {name} = {text}")
        names[key] = name
        return name

    sources = []
    for functions in (_MATH, _NUMPY):
        lines.clear()
        names.clear()
        constants.clear()
        results = [emit(problem.dynamics[index].rhs, functions) for index in states]
        body = "\n".join(lines)
        sources.append((f"def f(t, y, u):\n{body}\n    return ({', '.join(results)},)\n",
                        list(constants)))  # fmt: skip
    functions = []
    for source, values in sources:
        namespace: dict[str, Any] = {"math": math, "np": np, "c": values}
        exec(compile(source, f"<judo verify {problem.phases[phase].name}>", "exec"), namespace)
        functions.append(namespace["f"])
    return _RightHandSide(*functions)


def _mesh_edges(trajectories: Sequence[Trajectory], recorded: tuple | None, t0: float,
                tf: float) -> np.ndarray:  # fmt: skip
    """The mesh boundaries of a phase: where its trajectories' pieces meet, in time."""
    pieces = [np.asarray(trajectory.edges, dtype=float) for trajectory in
              trajectories if getattr(trajectory, "edges", None) is not None]  # fmt: skip
    if not pieces and recorded is not None:
        pieces = [np.asarray(recorded[0], dtype=float)]
    if tf <= t0:
        return np.array([t0])
    inside = [e[(e > t0) & (e < tf)] for e in pieces]
    edges = np.unique(np.concatenate([[t0, tf], *inside]))
    # Boundaries closer than rounding (the same edge computed twice) are one boundary.
    keep = np.concatenate([[True], np.diff(edges) > 1e-12 * max(1.0, abs(t0), abs(tf))])
    edges = edges[keep]
    edges[-1] = tf
    return edges


def _reference(tolerance: float) -> float:
    return tolerance * REFERENCE_FACTOR


def _relative_max(difference: np.ndarray, scales: np.ndarray) -> np.ndarray:
    flat = np.abs(difference.reshape(difference.shape[0], -1))
    if flat.shape[1] == 0:
        return np.zeros(difference.shape[0])
    return np.max(flat, axis=1) / scales  # the first NaN, if there is one, via np.max


def _time(times: np.ndarray, k: int, deviation: float) -> float:
    return math.nan if math.isnan(deviation) else float(times[k])


def _conclusive(deviation: float, error: float) -> bool:
    # NaN compares false: a deviation that was not computed is not a conclusive one.
    return bool(CONCLUSIVE_MARGIN * error < deviation) or (error == 0.0 and deviation == 0.0)


def _largest(rows: Sequence[StateDeviation], check: str) -> float:
    errors = [row.local_integrator_error if check == "local" else row.integrator_error
              for row in rows]  # fmt: skip
    return max(errors, key=_nan_last, default=0.0)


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


def _cells(row: StateDeviation) -> tuple[str, ...]:
    integrator = max(row.local_integrator_error, row.integrator_error, key=_nan_last)
    numbers = (row.local_relative_max, row.local_at_time, row.local_relative_end,
               row.max_deviation, row.at_time, row.final_deviation, row.relative_max,
               row.relative_final, integrator)  # fmt: skip
    formats = (".2e", ".6g", ".2e", ".2e", ".6g", ".2e", ".2e", ".2e", ".1e")
    return (row.phase, row.state) + tuple(f"{n:{f}}" for n, f in zip(numbers, formats))


def _nan_last(value: float) -> float:
    # A deviation that could not be computed sorts above every number: it is the worst.
    return math.inf if math.isnan(value) else value
