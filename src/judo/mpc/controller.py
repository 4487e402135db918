"""``Controller``: model-predictive control on a model whose initial state is parameters.

Each :meth:`Controller.step` writes the measured state into its parameters, re-solves the
model's NLP on a fixed mesh warm-started primal and dual from the last plan shifted to the
step's time, and returns the plan's controls for the coming sample (their mean over the plan's first
interval, or their value at the step's time: ``hold``). The NLP and its solvers are made
once, by the constructor (:class:`~judo.interesso.solving.receding.FixedMeshNLP`); a step builds
nothing (``builds`` stays 2).

A step whose solve fails (infeasible, time or iteration limit, a solver error; a measured
state outside its own bounds is INFEASIBLE without a solve) never raises:
it applies the **fallback**, the last successful plan's control for the step's time (the
shifted last control), or, before any success, the guess's control at the horizon's start,
and its :class:`StepRecord` says so (``fallback`` True, the solver's ``status`` and
``message``). The next step starts again from that plan.

>>> from judo import DynModel, derivative, final, initial, integral, interesso
>>> from judo.mpc import Controller
>>> dop = DynModel(interesso.Optimizer(intervals=10, tolerance=None))
>>> t = dop.phase("t"); _ = dop.constraint(initial(t) == 0); _ = dop.constraint(final(t) == 1)
>>> x0 = dop.parameter("x0", 0.0)
>>> x = dop.variable("x", defined_on=t); u = dop.variable("u", defined_on=t)
>>> _ = dop.constraint(derivative(x) == u); _ = dop.constraint(initial(x) == x0)
>>> dop.objective("min", integral(x**2 + u**2))
>>> controller = Controller(dop, {x: x0}, hold="start")
>>> u0 = controller.step([1.0], time=0.0)  # -tanh(1) x for this horizon, to 1e-6
>>> round(float(u0[0]), 6), controller.records[-1].status.name, controller.builds
(-0.761594, 'LOCALLY_SOLVED', 2)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from judo.interesso.solving.receding import FixedMeshNLP, Iterate, Resolved
from judo.interface.errors import InvalidOption, ModelError
from judo.interface.problem import Problem
from judo.interface.status import TerminationStatus
from judo.model.dynmodel import DynModel
from judo.model.handles import Variable

__all__ = ["Controller", "StepRecord"]


@dataclass(frozen=True)
class StepRecord:
    """What one controller step did.

    Attributes:
        time: the step's time.
        state: the measured state it was given (in the controller's ``states`` order).
        control: the controls it returned (in the controller's ``controls`` order).
        status: the solver's termination status of the step's solve.
        fallback: True when the solve failed and ``control`` is the fallback (the last
            successful plan's control at ``time``), not this solve's.
        iterations: the solver's iterations.
        seconds: the wall time of the solver call (the NLP solve alone).
        objective: the objective of the step's plan (NaN if the solver raised).
        message: the solver's own return status (e.g. ``Solve_Succeeded``), or why the
            step fell back.

    >>> from judo.interface import TerminationStatus
    >>> from judo.mpc import StepRecord
    >>> record = StepRecord(0.0, (1.0,), (0.5,), TerminationStatus.TIME_LIMIT, True, 9, 0.1,
    ...                     2.0, "Maximum_WallTime_Exceeded")
    >>> print(record)
    t = 0: u = (0.5,) TIME_LIMIT, fallback (the shifted last control), 9 iterations
    """

    time: float
    state: tuple[float, ...]
    control: tuple[float, ...]
    status: TerminationStatus
    fallback: bool
    iterations: int
    seconds: float
    objective: float
    message: str

    def __str__(self) -> str:
        used = ", fallback (the shifted last control)" if self.fallback else ""
        return (
            f"t = {self.time:.6g}: u = {self.control} {self.status.name}{used}, "
            f"{self.iterations} iterations"
        )


class Controller:
    """A receding-horizon controller on ``model``: ``step(state, time) -> controls``.

    Args:
        model: a one-phase model with fixed initial and final times (the horizon is their
            difference, moved to start at each step's time) whose optimizer is an
            ``interesso.Optimizer`` (its mesh is the fixed mesh of every step; it is not
            refined). The model must be time-invariant (refused otherwise): its functions
            of the phase's time would be read on the model's own span, not the step's.
        measured: the model's parameters that hold the measured state, by the state they set
            (``{x: x0, v: v0}`` for ``constraint(initial(x) == x0)``, ...). Its order is the
            order of a state given as an array.
        hold: what a step returns of its plan: ``"mean"`` (the default), each control's mean
            over the plan's first interval, the value a zero-order hold of one interval a
            sample should apply to give the plan's impulse; or ``"start"``, the plan's
            controls at the step's time, for an actuator that follows the plan between
            samples. (Collocation's controls are polynomials in each interval: on the
            cart-pole swing-up of benchmarks/mpc.py, held from the start value they cost
            108 in closed loop, held at the mean 77.)
        iterations: at most this many solver iterations per warm step (None: solve to
            the solver's tolerance). With a limit the controller is a real-time iteration:
            a step that stops at the limit applies its last iterate's control (its record
            says ``ITERATION_LIMIT``, not a fallback) and the next step starts from it. The
            first step (from the model's guess, by the cold solver) is solved to
            convergence.
        time_limit: the longest wall time of one step's solve in seconds (IPOPT's
            ``max_wall_time``); a step that reaches it falls back.
        solver_options: further solver options of the steps' solves (over the model's
            optimizer's).

    See the module's example. ``records`` holds one :class:`StepRecord` per step.
    """

    def __init__(
        self,
        model: DynModel,
        measured: Mapping[Variable, Variable],
        *,
        hold: str = "mean",
        iterations: int | None = None,
        time_limit: float | None = None,
        solver_options: Mapping[str, Any] | None = None,
    ) -> None:
        if not isinstance(model, DynModel):
            raise ModelError(f"Controller(model=...): expected a judo DynModel, got {model!r}")
        from judo.interesso.optimizer import Optimizer

        if not isinstance(model.optimizer, Optimizer):
            raise InvalidOption(
                f"Controller: the model's optimizer is {model.optimizer!r}; make the model with "
                "DynModel(interesso.Optimizer(intervals=..., tolerance=None))"
            )
        self.model = model
        self.states, self.parameters = _checked_measured(model, measured)
        options = dict(solver_options or {})
        warm_options: dict[str, Any] = {}
        if iterations is not None:
            if not (isinstance(iterations, int) and iterations >= 1):
                raise InvalidOption(
                    f"Controller(iterations={iterations!r}): give a whole number >= 1, or None "
                    "to solve every step to the solver's tolerance"
                )
            warm_options["max_iter"] = iterations
        if time_limit is not None:
            if not (isinstance(time_limit, (int, float)) and time_limit > 0):
                raise InvalidOption(
                    f"Controller(time_limit={time_limit!r}): give a positive number of seconds"
                )
            options["max_wall_time"] = float(time_limit)
        if hold not in ("mean", "start"):
            raise InvalidOption(f"Controller(hold={hold!r}): give 'mean' or 'start'")
        self.hold = hold
        self.iterations = iterations
        self.nlp = FixedMeshNLP(model.optimizer, model.problem, options, warm_options=warm_options)
        if self.nlp.time_varying:
            name = model.problem.phases[0].name
            raise ModelError(
                f"Controller: the model's dynamics, path constraints or integrands depend on its "
                f"phase's time {name}, but each step moves the horizon to start at the step's "
                f"time; write the model without {name} (a time-invariant model), or make the "
                "time a state with derivative(...) == 1 and its initial value a measured parameter"
            )
        self._made_for = _fingerprint(model.problem)
        self._checked = -1  # the model's version at the last step's fingerprint (none yet)
        control_indices = model.problem.controls(0)
        by_index = {v.index: v for v in model.variables()}
        self.controls: list[Variable] = [by_index[i] for i in control_indices]
        self.records: list[StepRecord] = []
        # The plan the next step starts from, and the time it starts at; and the last
        # successful plan, the fallback's source.
        self._start: tuple[Iterate, float] | None = None
        self._accepted: tuple[Iterate, float] | None = None

    @property
    def builds(self) -> int:
        """How many CasADi solvers were made (2, by the constructor; a step makes none)."""
        return self.nlp.builds

    @property
    def horizon(self) -> float:
        """The prediction horizon: the model's phase duration."""
        return self.nlp.horizon

    @property
    def sample_time(self) -> float:
        """The width of the mesh's first interval: the natural sample time, for which the
        shift of the last plan is exact on a uniform mesh."""
        boundaries = self.nlp.mesh.boundaries
        return float(boundaries[1] - boundaries[0]) * self.horizon

    def step(self, state: Mapping[Variable, float] | ArrayLike, time: float) -> np.ndarray:
        """The controls to apply at ``time`` for the measured ``state`` (a mapping by state or
        values in the order of ``measured``), from a re-solve; never raises for a failed
        solve (see the module's note on the fallback).

        >>> from judo.mpc import Controller  # see the module's example
        """
        values = self._state_values(state)
        time = float(time)
        # The model's version counts its changes: unchanged since the last step's own
        # set_value calls, it needs no fingerprint (8 us a step on the cart-pole).
        if (
            self.model._version != self._checked
            and _fingerprint(self.model.problem) != self._made_for
        ):
            raise ModelError(
                "Controller.step: the model changed since the controller was made (a variable, "
                "bound, constraint, equation or the objective), and its NLP is the old model's; "
                "make a new Controller(model, ...) (only parameters' values may change)"
            )
        if not np.all(np.isfinite(values)):
            return self._fall_back(values, time, None, "the measured state is not finite")
        # The parameters were checked when the controller was made, and the values are
        # finite floats: set them as set_value does, the model marked changed once.
        problem = self.model.problem
        for parameter, value in zip(self.parameters, values):
            problem.set_parameter(parameter.index, float(value))
        self.model._changed()
        self._checked = self.model._version
        solved = self._solve(time)
        rti = self.iterations is not None and solved.status is TerminationStatus.ITERATION_LIMIT
        if not (solved.usable or (rti and bool(np.all(np.isfinite(solved.iterate.z))))):
            return self._fall_back(values, time, solved, solved.message)
        self._start = (solved.iterate, time)
        if solved.usable:
            self._accepted = (solved.iterate, time)
        control = self.nlp.initial_controls(solved.iterate.z, self.hold == "mean")
        self._record(time, values, control, solved, False, solved.message)
        return control

    def _solve(self, time: float) -> Resolved:
        if self._start is None:  # no plan yet: the cold solver, from the model's guesses
            return self.nlp.solve(self.nlp.cold_start(), warm=False)
        iterate, since = self._start
        return self.nlp.solve(self.nlp.shift(iterate, max(time - since, 0.0)))

    def _fall_back(
        self, values: np.ndarray, time: float, solved: Resolved | None, message: str
    ) -> np.ndarray:
        """The last successful plan's control at ``time`` (the guess's before any), recorded
        as a fallback; the next step starts from that plan."""
        if self._accepted is None:
            plan, since = self.nlp.cold_start(), time
        else:
            plan, since = self._accepted
        shifted = self.nlp.shift(plan, max(time - since, 0.0))
        control = self.nlp.initial_controls(shifted.z, self.hold == "mean")
        self._start = self._accepted
        self._record(time, values, control, solved, True, message)
        return control

    def _record(
        self,
        time: float,
        values: np.ndarray,
        control: np.ndarray,
        solved: Resolved | None,
        fallback: bool,
        message: str,
    ) -> None:
        """Append the step's record; a step that did not solve (``solved`` None) says
        OPTIMIZE_NOT_CALLED."""
        self.records.append(
            StepRecord(
                time,
                tuple(float(v) for v in values),
                tuple(float(c) for c in control),
                TerminationStatus.OPTIMIZE_NOT_CALLED if solved is None else solved.status,
                fallback,
                0 if solved is None else solved.iterations,
                0.0 if solved is None else solved.seconds,
                math.nan if solved is None else solved.objective,
                message,
            )
        )

    def _state_values(self, state: Mapping[Variable, float] | ArrayLike) -> np.ndarray:
        if isinstance(state, Mapping):
            missing = [s.name for s in self.states if s not in state]
            if missing:
                raise ModelError(
                    f"Controller.step(state=...): no value for {', '.join(missing)}; give every "
                    f"measured state ({', '.join(s.name for s in self.states)})"
                )
            return np.array([float(state[s]) for s in self.states])
        values = np.asarray(state, dtype=float).ravel()
        if values.size != len(self.states):
            raise ModelError(
                f"Controller.step(state=...): {values.size} values for {len(self.states)} "
                f"measured states ({', '.join(s.name for s in self.states)}); give one each"
            )
        return values

    def rates(self) -> Callable[[float, np.ndarray, np.ndarray], np.ndarray]:
        """The model's dynamics ``(t, x, u) -> dx/dt``, states in the order of ``states`` (which
        must be all of them) and controls in that of ``controls``, with the parameters' current
        values: the plant :func:`~judo.mpc.simulate` uses by default.

        >>> from judo.mpc import Controller  # see the module's example
        """
        order = self.model.problem.states(0)
        given = [s.index for s in self.states]
        if sorted(given) != sorted(order):
            unmeasured = [self.model.problem.variables[i].name for i in order if i not in given]
            raise ModelError(
                f"Controller.rates: the states {', '.join(unmeasured)} are not measured; a "
                "plant of the model's dynamics needs every state in measured=..., or give "
                "simulate(..., plant=...) a function of your own"
            )
        to_problem = np.array([given.index(i) for i in order])
        to_given = np.argsort(to_problem)
        z = self.nlp.cold_start().z if self._accepted is None else self._accepted[0].z
        rates = self.nlp.rates(z)

        def plant(t: float, x: np.ndarray, u: np.ndarray) -> np.ndarray:
            return rates(t, np.asarray(x)[to_problem], u)[to_given]

        return plant

    def __repr__(self) -> str:
        names = ", ".join(s.name for s in self.states)
        return (
            f"<Controller: states ({names}), horizon {self.horizon:.6g}, "
            f"{self.nlp.mesh.describe()}, {len(self.records)} steps>"
        )


def _checked_measured(
    model: DynModel, measured: Mapping[Variable, Variable]
) -> tuple[list[Variable], list[Variable]]:
    """The measured states and their parameters, each checked to be the model's."""
    if not isinstance(measured, Mapping) or not measured:
        raise ModelError(
            "Controller(measured=...): give the parameters that hold the measured state, by "
            "state, e.g. {x: x0} for dop.constraint(initial(x) == x0) with "
            "x0 = dop.parameter('x0', 0.0)"
        )
    problem = model.problem
    states = set(problem.states(0)) if problem.phases else set()
    for state, parameter in measured.items():
        if not (isinstance(state, Variable) and state.model is model and state.index in states):
            raise ModelError(
                f"Controller(measured=...): {state!r} is not a state of this model (a variable "
                "under derivative(...)); key the mapping by the model's states"
            )
        if not (
            isinstance(parameter, Variable)
            and parameter.model is model
            and problem.variables[parameter.index].parameter
        ):
            raise ModelError(
                f"Controller(measured={{{state.name}: {parameter!r}}}): the value must be a "
                f"parameter of this model, from dop.parameter(name, value), held by "
                f"dop.constraint(initial({state.name}) == parameter)"
            )
    return list(measured), list(measured.values())


def _fingerprint(problem: Problem) -> tuple:
    """What the controller's NLP was made from but the parameters' values, cheaply (by the
    identity of the expressions, which a model never changes in place): a step refuses a
    model changed since (``structure`` would cost a millisecond a step)."""
    return (
        len(problem.phases),
        tuple(
            (v.phase, v.parameter) + (() if v.parameter else (v.lower, v.upper, id(v.start)))
            for v in problem.variables
        ),
        tuple((index, id(equation)) for index, equation in problem.dynamics.items()),
        tuple((id(c.function), id(c.set)) for c in problem.constraints),
        (problem.objective.sense, id(problem.objective.function)),
    )
