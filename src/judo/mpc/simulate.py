"""``simulate``: a controller in closed loop with a plant, disturbances and measurement noise.

At each sample time ``t_k = t_0 + k dt`` the controller is given the plant's state plus
Gaussian noise (seeded) and returns controls, which are held over ``[t_k, t_k + dt]`` (a
zero-order hold) while the plant ``dx/dt = f(t, x, u) + d(t, x)`` is integrated by SciPy's
``solve_ivp`` (RK45, rtol 1e-9). The plant is the model's own dynamics unless one is given.
The result is a :class:`ClosedLoop`, whose trajectories ``judo.plot`` draws.

>>> from judo import DynModel, derivative, final, initial, integral, interesso
>>> from judo.mpc import Controller, simulate
>>> dop = DynModel(interesso.Optimizer(intervals=10, tolerance=None))
>>> t = dop.phase("t"); _ = dop.constraint(initial(t) == 0); _ = dop.constraint(final(t) == 1)
>>> x0 = dop.parameter("x0", 0.0)
>>> x = dop.variable("x", defined_on=t); u = dop.variable("u", defined_on=t)
>>> _ = dop.constraint(derivative(x) == u); _ = dop.constraint(initial(x) == x0)
>>> dop.objective("min", integral(x**2 + u**2))
>>> loop = simulate(Controller(dop, {x: x0}, hold="start"), [1.0], steps=20)
>>> loop.states.shape, loop.fallbacks, round(float(loop.dyn_value(x)(2.0)), 4)
((21, 1), 0, 0.2051)

(Each step applies u = -tanh(1) x, the Riccati feedback of this horizon, held for 0.1: so
x(2) = (1 - 0.1 tanh(1))^20 = 0.2051.)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike
from scipy.integrate import solve_ivp

from judo.interface.errors import ModelError
from judo.interface.problem import Problem
from judo.interface.trajectory import Trajectory
from judo.model.handles import Variable
from judo.mpc.controller import Controller, StepRecord

__all__ = ["ClosedLoop", "SampledTrajectory", "simulate"]

Plant = Callable[[float, np.ndarray, np.ndarray], ArrayLike]
Disturbance = Callable[[float, np.ndarray], ArrayLike]


class SampledTrajectory(Trajectory):
    """A closed-loop trajectory through samples: linear between them (a state) or held from
    each sample to the next (a control, ``hold=True``).

    >>> import numpy as np
    >>> from judo.mpc import SampledTrajectory
    >>> line = SampledTrajectory(np.array([0.0, 1.0, 2.0]), np.array([0.0, 2.0, 0.0]))
    >>> line(0.5), SampledTrajectory(line.times, line.values, hold=True)(0.5)
    (1.0, 0.0)
    """

    def __init__(self, times: np.ndarray, values: np.ndarray, hold: bool = False) -> None:
        self.times = np.asarray(times, dtype=float)
        self.values = np.asarray(values, dtype=float)
        self.hold = hold
        self.t_initial, self.t_final = float(self.times[0]), float(self.times[-1])

    def evaluate(self, t: np.ndarray) -> np.ndarray:
        """The values at ``t`` (inside the span)."""
        if not self.hold:
            return np.interp(t, self.times, self.values)
        index = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, self.values.size - 1)
        return self.values[index]


@dataclass
class ClosedLoop:
    """A closed-loop run: the plant's states at the samples (and between them), what was
    measured, the controls applied and each step's record.

    Attributes:
        controller: the controller that ran (its ``states`` and ``controls`` give the
            columns' order).
        times: the sample times ``t_0 .. t_0 + steps dt`` (steps + 1).
        states: the plant's state at each sample time (steps + 1, states).
        measured: what the controller was given at each step (steps, states).
        controls: the controls applied over each sample (steps, controls).
        records: the controller's record of each step.
        dense_times, dense_states: the plant's state at ``dense`` points per sample too.

    See the module's example; ``judo.plot(loop, [x, u])`` draws it.
    """

    controller: Controller
    times: np.ndarray
    states: np.ndarray
    measured: np.ndarray
    controls: np.ndarray
    records: list[StepRecord] = field(default_factory=list)
    dense_times: np.ndarray = field(default_factory=lambda: np.zeros(0))
    dense_states: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))

    is_closed_loop = True  # what judo.plot looks for

    @property
    def fallbacks(self) -> int:
        """How many steps applied the fallback (a failed solve)."""
        return sum(record.fallback for record in self.records)

    @property
    def problem(self) -> Problem:
        """The controller's model's problem (for ``judo.plot``'s bounds)."""
        return self.controller.model.problem

    def variables(self) -> list[Variable]:
        """The states and controls, in the order of ``states`` and ``controls``."""
        return [*self.controller.states, *self.controller.controls]

    def dyn_value(self, variable: Variable) -> SampledTrajectory:
        """The closed-loop trajectory of a state (through the dense samples) or a control (held
        over each sample)."""
        # By index: == between judo variables builds a constraint.
        index = getattr(variable, "index", None)
        states = [s.index for s in self.controller.states]
        controls = [c.index for c in self.controller.controls]
        if index in states:
            column = states.index(index)
            return SampledTrajectory(self.dense_times, self.dense_states[:, column])
        if index in controls:
            column = controls.index(index)
            values = np.append(self.controls[:, column], self.controls[-1, column])
            return SampledTrajectory(self.times, values, hold=True)
        raise ModelError(
            f"ClosedLoop.dyn_value({variable!r}): give a measured state or a control of the "
            f"controller ({', '.join(v.name for v in self.variables())})"
        )

    def failure_title(self) -> str | None:
        """A figure's title when some steps fell back (None when none did)."""
        if not self.fallbacks:
            return None
        return (
            f"{self.fallbacks} of {len(self.records)} steps fell back to the shifted last control"
        )


def simulate(
    controller: Controller,
    initial_state: ArrayLike,
    steps: int,
    *,
    sample_time: float | None = None,
    start_time: float = 0.0,
    plant: Plant | None = None,
    disturbance: Disturbance | None = None,
    noise: float | Sequence[float] = 0.0,
    seed: int = 0,
    dense: int = 10,
) -> ClosedLoop:
    """Run ``controller`` in closed loop with ``plant`` for ``steps`` samples.

    Args:
        controller: the controller, stepped once per sample.
        initial_state: the plant's state at ``start_time``, in the order of
            ``controller.states``.
        steps: the number of samples.
        sample_time: the time between samples (the controller's ``sample_time``, the
            width of its mesh's first interval, by default).
        start_time: the first sample's time.
        plant: ``f(t, x, u) -> dx/dt`` (states and controls in the controller's orders); the
            model's own dynamics by default.
        disturbance: ``d(t, x) -> rates`` added to the plant's (e.g. a push: a force over a
            short time).
        noise: the standard deviation of the Gaussian noise added to each measured state (one
            number, or one per state).
        seed: the noise's seed (the same seed, the same run).
        dense: the plant's states recorded at this many points per sample (for the plots).

    See the module's example.
    """
    x = np.asarray(initial_state, dtype=float).ravel()
    if x.size != len(controller.states):
        raise ModelError(
            f"simulate(initial_state=...): {x.size} values for {len(controller.states)} states "
            f"({', '.join(s.name for s in controller.states)})"
        )
    if not (isinstance(steps, int) and steps >= 1):
        raise ModelError(f"simulate(steps={steps!r}): give a whole number of samples >= 1")
    dt = controller.sample_time if sample_time is None else float(sample_time)
    if not dt > 0:
        raise ModelError(f"simulate(sample_time={sample_time!r}): give a positive time")
    rates = controller.rates() if plant is None else plant
    spread = np.broadcast_to(np.asarray(noise, dtype=float), x.shape)
    rng = np.random.default_rng(seed)
    times = start_time + dt * np.arange(steps + 1)
    states, measured, controls = [x], [], []
    dense_times, dense_states = [np.array([times[0]])], [x[None, :]]
    first = len(controller.records)
    for k in range(steps):
        seen = x + spread * rng.standard_normal(x.size)
        control = np.asarray(controller.step(seen, float(times[k])), dtype=float)
        samples, x = _advance(rates, disturbance, x, control, times[k], times[k + 1], dense)
        measured.append(seen)
        controls.append(control)
        states.append(x)
        dense_times.append(samples[0])
        dense_states.append(samples[1])
    return ClosedLoop(
        controller,
        times,
        np.array(states),
        np.array(measured),
        np.array(controls),
        controller.records[first:],
        np.concatenate(dense_times),
        np.concatenate(dense_states),
    )


def _advance(
    rates: Plant,
    disturbance: Disturbance | None,
    x: np.ndarray,
    control: np.ndarray,
    start: float,
    stop: float,
    dense: int,
) -> tuple[tuple[np.ndarray, np.ndarray], np.ndarray]:
    """The plant from ``start`` to ``stop`` with the controls held; its states at ``dense``
    points after ``start`` and at ``stop``. A plant that cannot be integrated (it left its
    domain) stays where it stopped, as NaN, so that the run ends without raising."""

    def f(t: float, state: np.ndarray) -> np.ndarray:
        rate = np.asarray(rates(t, state, control), dtype=float)
        if disturbance is not None:
            rate = rate + np.asarray(disturbance(t, state), dtype=float)
        return rate

    points = np.linspace(start, stop, dense + 1)[1:]
    if not np.all(np.isfinite(x)):
        nan = np.full((points.size, x.size), np.nan)
        return (points, nan), nan[-1]
    result = solve_ivp(f, (start, stop), x, t_eval=points, rtol=1e-9, atol=1e-11)
    if not result.success or result.y.shape[1] != points.size:
        nan = np.full((points.size, x.size), np.nan)
        return (points, nan), nan[-1]
    return (points, result.y.T), result.y[:, -1]
