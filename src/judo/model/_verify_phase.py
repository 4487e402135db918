"""The re-simulation of one phase: the local check and the drift, each at two tolerances.

>>> from judo.model._verify_phase import _PhaseCheck
>>> from judo import DynModel, derivative, final, initial
>>> from judo.interface.testing import MockOptimizer
>>> model = DynModel(MockOptimizer); t = model.phase("t")
>>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
>>> x = model.variable("x", defined_on=t, start=lambda s: 1 + s)
>>> _ = model.constraint(derivative(x) == 1); model.optimize()
>>> rows, failure = _PhaseCheck(model.problem, model.solution, 0, 1e-10, 1e-10, "DOP853", 20).run()
>>> rows[0].relative_max < 1e-12, failure
(True, None)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from judo.interface.problem import Problem
from judo.interface.solution import Solution
from judo.interface.trajectory import Trajectory
from judo.model._verify_report import StateDeviation, _reference
from judo.model._verify_series import _Series

if TYPE_CHECKING:
    from judo.interesso.compilation.resimulation import Deviation

__all__ = ["_PhaseCheck"]

# The smallest relative tolerance solve_ivp accepts (100 machine epsilons), and a little more.
_SMALLEST_RTOL = 2.3e-14

# The right-hand side evaluations of one step of solve_ivp's explicit Runge-Kutta methods.
_EVALUATIONS_PER_STEP = {"RK23": 3, "RK45": 6, "DOP853": 12}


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

    def __init__(
        self,
        problem: Problem,
        solution: Solution,
        phase: int,
        rtol: float,
        atol: float,
        method: str,
        samples: int,
    ) -> None:
        self.name = problem.phases[phase].name
        self.states = problem.states(phase)
        self.names = [problem.variables[index].name for index in self.states]
        self.method, self.rtol, self.atol = method, rtol, atol
        controls = problem.controls(phase)
        t0, tf = solution.phase_initial[phase], solution.phase_final[phase]
        states = [solution.trajectories[index] for index in self.states]
        inputs = [solution.trajectories[index] for index in controls]
        self.edges = _mesh_edges(
            states + inputs, solution.summary.interval_errors.get(self.name), t0, tf
        )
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
        magnitude = np.concatenate(
            [np.abs(self.solved).reshape(n, -1), np.abs(self.initial)[:, None]], axis=1
        )
        self.scales = 1.0 + np.max(magnitude, axis=1)
        self.references = _Series(states, self.edges)
        self.references.keep_exact()
        self.controls = _Series(inputs, self.edges)
        degree = max(self.references.used_degree(), self.controls.used_degree())
        self.references.truncate(degree)
        self.controls.truncate(degree)
        # The simulated state minus the solved one is e + offset at each comparison time, and
        # an interval starts from e = (simulated minus solved state there) + start offset.
        self.offsets = self.references.values_at(self.tau) - self.solved
        self.start_offsets = at_starts - self.references.values_at(np.zeros(1))[:, :, 0]
        # Interesso's CasADi compiler makes the right-hand side; imported here, so that
        # importing the model layer imports neither Interesso nor CasADi.
        from judo.interesso.compilation.resimulation import phase_dynamics

        self.rhs = phase_dynamics(problem, solution, phase)

    def run(self) -> tuple[list[StateDeviation], tuple[str, float] | None]:
        """The rows of the phase's states, and ``(message, time reached)`` if it failed."""
        runs, failures = self._runs()
        failure = self._failure(failures)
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
            rows.append(
                StateDeviation(
                    self.name,
                    state,
                    largest,
                    _time(flat_times, worst, largest),
                    last,
                    largest / scale,
                    last / scale,
                    scale,
                    local_relative_max=float(local_k[worst_local]) / scale,
                    local_at_time=_time(flat_times, worst_local, float(local_k[worst_local])),
                    local_relative_final=float(local_k[-1]) / scale,
                    local_relative_end=float(np.max(np.abs(local[k][:, -1]), initial=0.0)) / scale,
                    local_integrator_error=float(local_error[k]),
                    integrator_error=float(drift_error[k]),
                )
            )
        return rows, failure

    def _runs(
        self,
    ) -> tuple[dict[tuple[str, float], np.ndarray], dict[str, tuple[str, float]]]:
        """The local and drift runs at the user's and the reference tolerances, by (check,
        rtol), NaN where one stopped, and each check's first stop (message, time)."""
        n = len(self.states)
        nan = np.full((n,) + self.times.shape, np.nan)
        runs: dict[tuple[str, float], np.ndarray] = {}
        failures: dict[str, tuple[str, float]] = {}
        for rtol, atol in ((self.rtol, self.atol), (_reference(self.rtol), _reference(self.atol))):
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
        return runs, failures

    def _failure(self, failures: dict[str, tuple[str, float]]) -> tuple[str, float] | None:
        """The phase's failure message and time, or None."""
        # The drift's failure is the simulation's; the local check's is reported without one.
        for check, label in (("drift", ""), ("local", " (local check)")):
            if check in failures:
                message, time = failures[check]
                return f"phase {self.name!r}{label}: {message} at {self.name} = {time:.6g}", time
        return None

    def _shoot(self, carried: np.ndarray, rtol: float, atol: np.ndarray) -> np.ndarray:
        """The deviations of every interval from given start deviations, all integrated at once.

        ``carried`` is (copies, states, intervals): the simulated minus the solved state at each
        interval's start, for each copy. The intervals (and copies) are independent, so they
        are stacked into one system in the normalised time ``tau`` of [0, 1] and the right-hand
        side is evaluated for all of them in one call of the mapped CasADi function.
        ``solve_ivp``'s steps control the root mean square of the scaled errors, so the
        tolerances are divided by the square root of the number of pieces: then each piece's
        error is controlled as tightly as if it were integrated alone.
        """
        copies, n, intervals = carried.shape
        if intervals == 0:
            return np.empty((copies, n, 0, self.tau.size))
        pieces = copies * intervals
        deviation = self.rhs.deviation(pieces, self.references.degree)
        self._set_pieces(deviation, np.tile(np.arange(intervals), copies))
        inexact = not self.controls.exact.all()
        shrink = math.sqrt(pieces)

        def f(tau: float, y: np.ndarray) -> np.ndarray:
            # The vector is piece-major (a piece's states are adjacent), so the Jacobian is
            # block diagonal.
            if inexact:
                times = deviation.times(tau)[:intervals]
                deviation.set_direct(np.tile(self.controls.inexact_values(times), copies).T)
            rate = deviation(tau, y.reshape(pieces, n))
            self._check(rate, deviation, tau)
            return rate.reshape(-1)

        def jacobian(tau: float, y: np.ndarray) -> Any:
            from scipy.sparse import bsr_matrix

            blocks = deviation.jacobian(tau, y.reshape(pieces, n))
            diagonal = np.arange(pieces + 1)
            return bsr_matrix((blocks, diagonal[:-1], diagonal), shape=(pieces * n, pieces * n))

        initial = (carried + self.start_offsets).transpose(0, 2, 1).reshape(-1)
        result, _ = _solve(
            f,
            initial,
            self.tau,
            self.method,
            max(rtol / shrink, _SMALLEST_RTOL),
            np.tile(atol, pieces) / shrink,
            (self.edges[0], self.steps[0]),
            _implicit_options(self.method, jacobian, n),
        )
        result = result.reshape(copies, intervals, n, self.tau.size).transpose(0, 2, 1, 3)
        return result + self.offsets

    def _drift(self, rtol: float, atol: np.ndarray) -> np.ndarray:
        """The deviations of the phase simulated interval by interval, the state carried on."""
        n = len(self.states)
        out = np.empty((n, self.intervals, self.tau.size))
        deviation = self.rhs.deviation(1, self.references.degree)
        # The simulated minus the solved state at the interval's start: zero at the first, as
        # the simulation starts from the solved initial state.
        carried = np.zeros(n)
        first_step: float | None = None
        for k in range(self.intervals):
            self._set_pieces(deviation, np.array([k]))
            inexact = not self.controls.exact[:, k].all()

            def f(tau: float, e: np.ndarray, k: int = k, inexact: bool = inexact) -> np.ndarray:
                if inexact:
                    times = deviation.times(tau)
                    deviation.set_direct(self.controls.inexact_values(times, [k]).T)
                rate = deviation(tau, e.reshape(1, n))
                self._check(rate, deviation, tau)
                return rate[0]

            def jacobian(tau: float, e: np.ndarray) -> np.ndarray:
                return deviation.jacobian(tau, e.reshape(1, n))[0]

            options = _implicit_options(self.method, jacobian, None)
            if first_step is not None:
                options["first_step"] = first_step
            result, evaluations = _solve(
                f,
                carried + self.start_offsets[:, k],
                self.tau,
                self.method,
                rtol,
                atol,
                (float(self.edges[k]), float(self.steps[k])),
                options,
            )
            out[:, k] = result + self.offsets[:, k]
            carried = out[:, k, -1]
            first_step = self._next_first_step(k, evaluations)
        return out

    def _next_first_step(self, k: int, evaluations: int) -> float | None:
        """The first step of interval ``k + 1`` (in its ``tau``): the average step interval
        ``k`` took, in time, for the explicit methods; None (``solve_ivp``'s own) otherwise.

        Neighbouring intervals of a refined mesh are about equally hard, and from the default
        first step, which is small, the step can grow only tenfold per step: several steps per
        interval went to that growth. The steps taken are counted from the evaluations.
        """
        per_step = _EVALUATIONS_PER_STEP.get(self.method)
        if per_step is None or k + 1 >= self.intervals:
            return None
        steps = max(1.0, (evaluations - 2) / per_step)
        return min(1.0, float(self.steps[k]) / steps / float(self.steps[k + 1]))

    def _set_pieces(self, deviation: Deviation, intervals: np.ndarray) -> None:
        """Give ``deviation`` the series and the spans of these mesh intervals."""
        starts, steps = self.edges[:-1][intervals], self.steps[intervals]
        # The last time inside an interval: at its end boundary, a trajectory may already give
        # the next interval's value, where the controls jump.
        ends = np.nextafter(self.edges[1:], -np.inf)[intervals]
        references, controls = self.references, self.controls
        deviation.set_pieces(
            np.column_stack([starts, steps, ends]),
            references.coefficients[:, intervals].transpose(1, 0, 2),
            references.derivatives[:, intervals].transpose(1, 0, 2),
            controls.coefficients[:, intervals].transpose(1, 0, 2),
            controls.exact[:, intervals].T.astype(float),
        )

    def _check(self, rate: np.ndarray, deviation: Deviation, tau: float) -> None:
        """Stop at a right-hand side that is not finite, naming its state and the time."""
        # A sum that overflows is checked in full.
        if not deviation.finite() and not np.all(np.isfinite(rate)):
            piece, k = np.argwhere(~np.isfinite(rate))[0]
            raise _Stopped(
                f"the right-hand side of derivative({self.names[k]}) is not finite",
                float(deviation.times(tau)[piece]),
            )


class _Stopped(Exception):
    """An integration that could not go on: why, and at which time."""

    def __init__(self, message: str, time: float) -> None:
        super().__init__(message, time)
        self.message, self.time = message, float(time)


def _solve(
    f: Callable[[float, np.ndarray], np.ndarray],
    initial: np.ndarray,
    tau: np.ndarray,
    method: str,
    rtol: float,
    atol: np.ndarray,
    piece: tuple[float, float],
    options: dict[str, Any],
) -> tuple[np.ndarray, int]:
    """``y`` at the normalised times ``tau`` of one piece (components x times), by
    :func:`scipy.integrate.solve_ivp`, and the number of evaluations it made.

    ``piece`` is the ``(start, length)`` in time of the piece, for the time an integration
    that fails stopped at: the last time the right-hand side was evaluated.
    """
    # SciPy is imported here so that importing judo stays light.
    from scipy.integrate import solve_ivp

    reached = [0.0]

    def tracked(s: float, y: np.ndarray) -> np.ndarray:
        reached[0] = s
        return f(s, y)

    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        result = solve_ivp(
            tracked, (0.0, 1.0), initial, method, t_eval=tau, rtol=rtol, atol=atol, **options
        )
    if result.status != 0:
        start, step = piece
        raise _Stopped(f"the integrator failed ({result.message})", start + step * reached[0])
    return result.y, int(result.nfev)


def _implicit_options(
    method: str, jacobian: Callable[[float, np.ndarray], Any], band: int | None
) -> dict[str, Any]:
    """The Jacobian for the implicit methods: CasADi's, exact. LSODA takes stacked pieces as
    a banded system (``band`` states per piece), whose Jacobian it estimates itself."""
    if method in ("Radau", "BDF"):
        return {"jac": jacobian}
    if method == "LSODA":
        return {"jac": jacobian} if band is None else {"lband": band - 1, "uband": band - 1}
    return {}


def _mesh_edges(
    trajectories: Sequence[Trajectory], recorded: tuple | None, t0: float, tf: float
) -> np.ndarray:
    """The mesh boundaries of a phase: where its trajectories' pieces meet, in time."""
    pieces = [
        np.asarray(trajectory.edges, dtype=float)  # type: ignore[attr-defined, type-var]
        for trajectory in trajectories
        if getattr(trajectory, "edges", None) is not None
    ]
    if not pieces and recorded is not None:
        pieces = [np.asarray(recorded.edges, dtype=float)]  # type: ignore[attr-defined, type-var]
    if tf <= t0:
        return np.array([t0])
    inside = [e[(e > t0) & (e < tf)] for e in pieces]  # type: ignore[operator]
    edges = np.unique(np.concatenate([[t0, tf], *inside]))
    # Boundaries closer than rounding (the same edge computed twice) are one boundary.
    keep = np.concatenate([[True], np.diff(edges) > 1e-12 * max(1.0, abs(t0), abs(tf))])
    edges = edges[keep]
    edges[-1] = tf
    return edges


def _relative_max(difference: np.ndarray, scales: np.ndarray) -> np.ndarray:
    flat = np.abs(difference.reshape(difference.shape[0], -1))
    if flat.shape[1] == 0:
        return np.zeros(difference.shape[0])
    return np.max(flat, axis=1) / scales  # the first NaN, if there is one, via np.max


def _time(times: np.ndarray, k: int, deviation: float) -> float:
    return math.nan if math.isnan(deviation) else float(times[k])
