"""An NLP transcribed once on a fixed mesh and solved again and again, warm-started primal and
dual: the low-level handle a receding-horizon controller (:mod:`judo.mpc`) drives.

Nothing is built after the constructor: every :meth:`FixedMeshNLP.solve` sets the
parameters' columns from the problem's current values and calls the CasADi solver made
once (``builds`` counts the solvers made: 2, a cold one and a warm one). The warm solver
has IPOPT's warm-start options (:data:`WARM_IPOPT`), so that it starts from the given
multipliers near the given point instead of moving to the centre of the feasible set.

Two things make the NLP the one an expert writes by hand for repeated solves. A constraint
``initial(x) == p`` of a state ``x`` and a parameter ``p`` (the measured state of a
controller) is no row: it is the bounds of ``x``'s first node, set to ``p``'s value at every
solve (a :class:`Pin`; the multiplier of those bounds is the row's). And the expanded NLP is
one scalar graph with its common subexpressions merged (``casadi.cse``: the model's
``sin(theta)`` written four times is computed once), from which CasADi takes the Jacobian
and the Hessian (on the cart-pole of ``benchmarks/mpc.py``, 10535 instructions of the
Hessian against 14555, the hand-written peer's 10392). The solvers are called through
CasADi's ``FunctionBuffer`` on arrays made once, so a solve converts no array.

>>> from judo import DynModel, derivative, final, initial, integral, interesso
>>> from judo.interesso.solving.receding import FixedMeshNLP
>>> dop = DynModel(interesso.Optimizer(intervals=4, tolerance=None))
>>> t = dop.phase("t"); _ = dop.constraint(initial(t) == 0); _ = dop.constraint(final(t) == 1)
>>> x0 = dop.parameter("x0", 1.0)
>>> x, u = dop.variable("x", defined_on=t), dop.variable("u", defined_on=t)
>>> _ = dop.constraint(derivative(x) == u); _ = dop.constraint(initial(x) == x0)
>>> _ = dop.constraint(final(x) == 0); dop.objective("min", integral(u**2))
>>> nlp = FixedMeshNLP(dop.optimizer, dop.problem)
>>> solved = nlp.solve(nlp.cold_start(), warm=False)
>>> solved.status.name, round(float(nlp.initial_controls(solved.iterate.z)[0]), 6)
('LOCALLY_SOLVED', -1.0)
>>> dop.set_value(x0, 2.0); again = nlp.solve(solved.iterate)
>>> round(float(nlp.initial_controls(again.iterate.z)[0]), 6), nlp.builds
(-2.0, 2)
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import casadi
import numpy as np

from judo.interesso import solvers
from judo.interesso.assessment.tolerance import Tolerance
from judo.interesso.compilation.compile import at_points
from judo.interesso.methods.collocation import Collocation
from judo.interesso.solvers.nlpsol import CasadiNlpsol, quiet
from judo.interesso.solving._pinning import Pin, pins
from judo.interesso.solving.meshsolve import MeshSolver, SolverSettings
from judo.interesso.transcription.transcribe import transcribe
from judo.interface.errors import InvalidOption, ModelError
from judo.interface.problem import Problem
from judo.interface.status import TerminationStatus

if TYPE_CHECKING:
    from judo.interesso.optimizer import Optimizer
    from judo.interesso.transcription.rows import RowBlock

__all__ = ["WARM_IPOPT", "FixedMeshNLP", "Iterate", "Pin", "Resolved"]

# IPOPT's options for a solve from a warm start: start from the given multipliers, push the
# point and the multipliers off their bounds by little, and start the barrier small (a
# large barrier would move the start to the centre of the feasible set and lose it).
WARM_IPOPT: dict[str, Any] = {
    "warm_start_init_point": "yes",
    "warm_start_bound_push": 1e-9,
    "warm_start_bound_frac": 1e-9,
    "warm_start_slack_bound_push": 1e-9,
    "warm_start_slack_bound_frac": 1e-9,
    "warm_start_mult_bound_push": 1e-9,
    "mu_init": 1e-6,
}


@dataclass(frozen=True)
class Iterate:
    """An NLP point with its multipliers: of the variables' bounds and of the constraints.

    >>> import numpy as np
    >>> from judo.interesso.solving.receding import Iterate
    >>> Iterate(np.ones(2), np.zeros(2), np.zeros(1)).z.tolist()
    [1.0, 1.0]
    """

    z: np.ndarray
    lam_x: np.ndarray
    lam_g: np.ndarray


@dataclass(frozen=True)
class Resolved:
    """One solve of a :class:`FixedMeshNLP`: the point reached, the status and its cost.

    >>> import numpy as np
    >>> from judo.interesso.solving.receding import Iterate, Resolved
    >>> from judo.interface import TerminationStatus
    >>> point = Iterate(np.ones(1), np.zeros(1), np.zeros(0))
    >>> Resolved(point, TerminationStatus.LOCALLY_SOLVED, "Solve_Succeeded", 3, 0.01, 2.0).usable
    True
    """

    iterate: Iterate
    status: TerminationStatus
    message: str  # the solver's own return status, or the error it raised
    iterations: int
    seconds: float  # wall time of the solver call
    objective: float  # the user's objective (in its sense) at the point

    @property
    def usable(self) -> bool:
        """Whether the point is a local optimum (to the solver's tolerance or its relaxed
        'acceptable' one)."""
        return self.status.is_success or self.status is TerminationStatus.ALMOST_LOCALLY_SOLVED


class FixedMeshNLP:
    """The NLP of ``problem`` on the ``optimizer``'s first mesh, with its solvers made once.

    Args:
        optimizer: an ``interesso.Optimizer`` with collocation; its mesh (``intervals``,
            ``points`` or ``mesh``), solver, options, scaling and tolerance are used, and no
            refinement.
        problem: a one-phase problem with fixed initial and final times.
        options: solver options over the optimizer's, for both solvers (e.g.
            ``max_wall_time``).
        warm_options: solver options for the warm solver alone (e.g. ``max_iter`` for
            real-time iterations, while a cold solve goes to convergence).
        expand: expand the NLP into CasADi's scalar graph (built once, evaluated at every
            solve: on by default).

    See the module's example.
    """

    def __init__(
        self,
        optimizer: Optimizer,
        problem: Problem,
        options: Mapping[str, Any] | None = None,
        expand: bool = True,
        warm_options: Mapping[str, Any] | None = None,
    ) -> None:
        _check_problem(problem, optimizer)
        solver = solvers.solver(optimizer.solver)
        if not isinstance(solver, CasadiNlpsol):
            raise InvalidOption(
                f"FixedMeshNLP: the solver {optimizer.solver!r} is not a CasADi nlpsol plugin; "
                "give the model an interesso.Optimizer(solver='ipopt')"
            )
        self.problem = problem
        self.solver = solver
        points = at_points(problem).get(0, ())
        phase = problem.phases[0]
        self.mesh = optimizer.mesh_for(0, phase.name).split_at(points)
        family = type(optimizer.points)
        self.nlp, self.transcription = transcribe(
            problem, [self.mesh], optimizer.scaling, optimizer.method, None, family
        )
        self.phase = self.transcription.phases[0]
        if self.phase.t0_free or self.phase.tf_free:
            name = phase.name
            raise ModelError(
                f"a receding-horizon NLP needs fixed times: give constraint(initial({name}) == "
                f"...) and constraint(final({name}) == ...) (the horizon is the phase's duration)"
            )
        self.parameter_columns = self.transcription.parameter_columns(problem)
        self.pins, pinned_rows = pins(problem, self.transcription, self.phase, self.nlp)
        rows = np.arange(self.nlp.g.numel())
        self._rows = rows[~np.isin(rows, pinned_rows)]  # the NLP rows the solvers have
        # The solvers' bounds, set in place at each solve (the solver calls read these arrays).
        self._bounds = (_floats(self.nlp.lbz), _floats(self.nlp.ubz))
        self._row_bounds = (_floats(self.nlp.lbg[self._rows]), _floats(self.nlp.ubg[self._rows]))
        self.builds = 0
        settings = SolverSettings(
            optimizer.solver, optimizer.solver_options, optimizer.scaling, expand, optimizer.verbose
        )
        base = {
            **MeshSolver(settings).nlp_options(Tolerance(optimizer.tolerance)),
            **(options or {}),
        }
        warm = {**WARM_IPOPT, **base} if solver.name == "ipopt" else base
        warm = {**warm, **(warm_options or {})}
        self.verbose = optimizer.verbose
        self._problem, self._derivatives = self._solver_problem(expand)
        self._cold = self._create(base, expand)
        self._warm = self._create(warm, expand)
        self._cold_call = _Call(self._cold, self._bounds, self._row_bounds)
        self._warm_call = _Call(self._warm, self._bounds, self._row_bounds)
        self._first_control, self._mean_control = _first_interval_rows(self.phase.grid)
        controls = [problem.variables[i] for i in self.phase.controls]
        self._control_lower = np.array([c.lower for c in controls], dtype=float)
        self._control_upper = np.array([c.upper for c in controls], dtype=float)
        self._shifts: dict[float, tuple[np.ndarray, np.ndarray]] = {}

    def _solver_problem(self, expand: bool) -> tuple[dict[str, Any], dict[str, Any]]:
        """The NLP the solvers are made of (without the pinned rows) and the derivative
        functions for them: expanded, one SX graph with its common subexpressions merged
        (CasADi differentiates it itself); else the MX graph and the solver's derivatives."""
        nlp, rows = self.nlp, self._rows.tolist()
        f, g = casadi.densify(nlp.f), nlp.g[rows]
        if not expand:
            linear = None if nlp.linear is None else (nlp.linear[0][rows], nlp.linear[1][rows])
            kept = dataclasses.replace(nlp, g=g, linear=linear)
            return {"x": nlp.z, "f": f, "g": g}, self.solver.derivatives(kept, expand)
        scalar = casadi.Function("nlp", [nlp.z], [f, g]).expand()
        z = casadi.SX.sym("z", nlp.z.numel())
        f_sx, g_sx = casadi.cse(scalar(z))
        return {"x": z, "f": f_sx, "g": g_sx}, {}

    def _create(self, options: Mapping[str, Any], expand: bool) -> Any:
        made = {**self.solver.casadi_options(options, expand), **self._derivatives}
        self.builds += 1
        return self.solver.create(self._problem, made, options)

    @property
    def horizon(self) -> float:
        """The phase's duration (its fixed final time less its initial time)."""
        t0, tf = self.phase.times(self.nlp.z0)
        return tf - t0

    @property
    def time_varying(self) -> bool:
        """Whether the phase's dynamics, path constraints or integrands depend on its time."""
        functions = self.phase.functions
        if functions is None:  # pragma: no cover - collocation always compiles them
            return False
        function = functions.function
        return any(function.which_depends("t", function.name_out(), 1, False))

    def cold_start(self) -> Iterate:
        """The transcription's start (the problem's guesses) with zero multipliers."""
        nlp = self.nlp
        return Iterate(
            np.array(nlp.z0, dtype=float), np.zeros(nlp.z.numel()), np.zeros(self._rows.size)
        )

    def solve(self, start: Iterate, warm: bool = True) -> Resolved:
        """Solve from ``start`` with the problem's current parameter values, by the warm
        solver (or the cold one); a solver that raises gives OTHER_ERROR and the start back.
        A pinned state whose parameter's value is outside the state's bounds gives
        INFEASIBLE and the start back, without a solve (``x(t0) == p`` cannot hold)."""
        call = self._warm_call if warm else self._cold_call
        z0 = call.start(start)
        lower, upper = self._bounds
        variables = self.problem.variables
        for index, column in self.parameter_columns.items():
            lower[column] = upper[column] = z0[column] = variables[index].lower
        for pin in self.pins:
            value = pin.column_value(variables[pin.parameter].lower)
            if pin.outside(value):
                return self._refused(start, pin, value)
            lower[pin.column] = upper[pin.column] = z0[pin.column] = value
        started = time.perf_counter()
        try:
            if self.solver.captures_output and not self.verbose:
                with quiet(True):
                    iterate, f, stats = call()
            else:
                iterate, f, stats = call()
        except RuntimeError as error:  # the plugin raised inside its solve
            seconds = time.perf_counter() - started
            message = str(error).strip().splitlines()[-1] if str(error).strip() else "an error"
            back = Iterate(z0.copy(), start.lam_x, start.lam_g)
            return Resolved(back, TerminationStatus.OTHER_ERROR, message, 0, seconds, math.nan)
        seconds = time.perf_counter() - started
        status = self.solver.status(stats)
        message = str(stats.get("return_status", "unknown"))
        iterations = int(stats.get("iter_count", 0))
        objective = self.transcription.objective(f)
        return Resolved(iterate, status, message, iterations, seconds, objective)

    def _refused(self, start: Iterate, pin: Pin, value: float) -> Resolved:
        """INFEASIBLE without a solve: the parameter puts the pinned state outside its
        bounds at the phase's start."""
        bounds = f"[{pin.lower * pin.scale:g}, {pin.upper * pin.scale:g}]"
        message = (
            f"initial({pin.state}) == {value * pin.scale:g} is outside {pin.state}'s bounds "
            f"{bounds}: no plan can start there"
        )
        return Resolved(start, TerminationStatus.INFEASIBLE, message, 0, 0.0, math.nan)

    def initial_controls(self, z: np.ndarray, mean: bool = False) -> np.ndarray:
        """The controls at the phase's initial time at the point ``z``: each control's
        polynomial on the first interval, extrapolated where that time is not a node
        (RadauIIA's), or with ``mean`` its mean over the first interval (exact: the
        interval's quadrature); clipped to the control's bounds (which hold at the nodes
        only)."""
        # (A sum over the first interval's nodes alone, in another order, saved 5 us a step
        # but moved the control by 1e-13, which flipped the cart-pole's one-SQP-iteration
        # loop of benchmarks/mpc.py at the push from -9.67 N to -0.06 N and lost it: that
        # mode is that fragile there; this arithmetic is the one it was measured with.)
        row = self._mean_control if mean else self._first_control
        values = self.phase.control_values(z) @ row
        return np.clip(values, self._control_lower, self._control_upper)

    def shift(self, iterate: Iterate, seconds: float) -> Iterate:
        """``iterate`` moved ``seconds`` earlier in time: each node's values (and their
        multipliers) taken from the node ``seconds`` later, or the nearest one; the nodes
        past the end keep the last node's. Exact when ``seconds`` is a whole number of
        intervals of a uniform mesh.

        >>> from judo import DynModel, derivative, final, initial, interesso
        >>> from judo.interesso.solving.receding import FixedMeshNLP
        >>> dop = DynModel(interesso.Optimizer(intervals=2, tolerance=None))
        >>> t = dop.phase("t"); _ = dop.constraint(initial(t) == 0)
        >>> _ = dop.constraint(final(t) == 1); x = dop.variable("x", defined_on=t)
        >>> _ = dop.constraint(derivative(x) == 1); dop.warmstart(x, lambda time: time)
        >>> nlp = FixedMeshNLP(dop.optimizer, dop.problem)
        >>> nlp.shift(nlp.cold_start(), 0.5).z.round(3).tolist()  # x = t at t + 0.5, then held
        [0.5, 0.544, 0.705, 0.894, 1.0, 1.0, 1.0, 1.0, 1.0]
        """
        columns, rows = self._shift_indices(seconds)
        return Iterate(iterate.z[columns], iterate.lam_x[columns], iterate.lam_g[rows])

    def _shift_indices(self, seconds: float) -> tuple[np.ndarray, np.ndarray]:
        delta = round(seconds / self.horizon, 12)
        if delta not in self._shifts:
            rows = _shifted(self.transcription.rows, self.nlp.g.numel(), delta)
            # The map in the solvers' rows (without the pinned ones, which have no times and
            # so take their values from themselves).
            kept = np.full(self.nlp.g.numel(), -1)
            kept[self._rows] = np.arange(self._rows.size)
            self._shifts[delta] = (
                _shifted(self.transcription.columns, self.nlp.z.numel(), delta),
                kept[rows[self._rows]],
            )
        return self._shifts[delta]

    def rates(self, z: np.ndarray) -> Callable[[float, np.ndarray, np.ndarray], np.ndarray]:
        """The phase's dynamics ``(t, x, u) -> dx/dt`` (states and controls in the problem's
        order), with the static variables at their values at ``z`` and the parameters at
        their current values."""
        functions = self.phase.functions
        if functions is None:  # pragma: no cover - collocation always compiles them
            raise ModelError("FixedMeshNLP.rates: the phase has no compiled dynamics")
        statics = self.transcription.static_values(z)
        for index in self.parameter_columns:
            statics[index] = self.problem.variables[index].lower
        p = np.array([statics[i] for i in self.problem.statics()], dtype=float)
        dynamics = functions.function
        if not all(dynamics.sparsity_in(i).is_dense() for i in range(4)) or not (
            dynamics.sparsity_out(0).is_dense()
        ):  # pragma: no cover - the compiled functions are dense

            def converted(t: float, x: np.ndarray, u: np.ndarray) -> np.ndarray:
                return np.asarray(dynamics(x, u, t, p)[0], dtype=float).ravel()

            return converted
        # Through CasADi's FunctionBuffer, on arrays made once: a plant is evaluated thousands
        # of times a closed loop, and the keyword call's conversions cost more than the rates.
        inputs = [np.zeros(dynamics.nnz_in(i)) for i in range(dynamics.n_in())]
        outputs = [np.zeros(dynamics.nnz_out(i)) for i in range(dynamics.n_out())]
        x_in, u_in, t_in, p_in = inputs
        p_in[:] = p
        buffer: Any
        buffer, trigger = dynamics.buffer()
        for i, array in enumerate(inputs):
            buffer.set_arg(i, array.data)
        for i, array in enumerate(outputs):
            buffer.set_res(i, array.data)

        def rates(t: float, x: np.ndarray, u: np.ndarray) -> np.ndarray:
            x_in[:], u_in[:], t_in[0] = x, u, t
            trigger()
            return outputs[0].copy()

        rates.buffer = buffer  # type: ignore[attr-defined]  # kept alive with its arrays
        return rates


class _Call:
    """A solver called through CasADi's ``FunctionBuffer``: its inputs and outputs are numpy
    arrays made once, which the solver reads and writes in place, so that a call converts
    nothing (the keyword call converts seven arrays to DM and six back: measured 0.4 ms of a
    cart-pole step of 3 to 9 ms on this machine). The bounds are the given arrays themselves.

    >>> import casadi
    >>> import numpy as np
    >>> from judo.interesso.solving.receding import Iterate, _Call
    >>> z = casadi.SX.sym("z", 2)
    >>> solver = casadi.nlpsol("s", "ipopt", {"x": z, "f": casadi.sumsqr(z - 1), "g": z[0]},
    ...                        {"print_time": False, "ipopt": {"print_level": 0, "sb": "yes"}})
    >>> bounds = np.full(2, -np.inf), np.full(2, np.inf)
    >>> call = _Call(solver, bounds, (np.zeros(1), np.zeros(1)))  # z[0] == 0
    >>> _ = call.start(Iterate(np.zeros(2), np.zeros(2), np.zeros(1)))
    >>> iterate, f, stats = call()
    >>> iterate.z.round(6).tolist(), round(f, 6), stats["return_status"]
    ([0.0, 1.0], 1.0, 'Solve_Succeeded')
    """

    def __init__(
        self,
        function: Any,
        bounds: tuple[np.ndarray, np.ndarray],
        row_bounds: tuple[np.ndarray, np.ndarray],
    ) -> None:
        names_in, names_out = function.name_in(), function.name_out()
        self.inputs = {n: np.zeros(function.nnz_in(i)) for i, n in enumerate(names_in)}
        self.inputs.update(lbx=bounds[0], ubx=bounds[1], lbg=row_bounds[0], ubg=row_bounds[1])
        self.outputs = {n: np.zeros(function.nnz_out(i)) for i, n in enumerate(names_out)}
        self.buffer, self.trigger = function.buffer()
        for i, name in enumerate(names_in):
            self.buffer.set_arg(i, self.inputs[name].data)
        for i, name in enumerate(names_out):
            self.buffer.set_res(i, self.outputs[name].data)

    def start(self, start: Iterate) -> np.ndarray:
        """Copy ``start`` into the inputs; the start point's array, to set columns in."""
        np.copyto(self.inputs["lam_x0"], start.lam_x)
        np.copyto(self.inputs["lam_g0"], start.lam_g)
        z0 = self.inputs["x0"]
        np.copyto(z0, start.z)
        return z0

    def __call__(self) -> tuple[Iterate, float, dict[str, Any]]:
        """Solve; the point reached (copied out), the NLP objective and the solver's stats."""
        self.trigger()
        code = self.buffer.ret()
        if code != 0:
            raise RuntimeError(f"the solver's call failed (CasADi's return code {code})")
        out = self.outputs
        iterate = Iterate(out["x"].copy(), out["lam_x"].copy(), out["lam_g"].copy())
        return iterate, float(out["f"][0]), self.buffer.stats()


def _first_interval_rows(grid: Any) -> tuple[np.ndarray, np.ndarray]:
    """Rows over the collocation nodes that give a control's value at the phase's start and
    its mean over the first interval (that interval's quadrature weights on [-1, 1],
    halved)."""
    mean = np.zeros(grid.collocation_count)
    first = slice(*grid.collocation_slices[0])
    mean[first] = grid.intervals[0].quadrature_weights() / 2.0
    return grid.control_end_rows()[0], mean


def _floats(values: np.ndarray) -> np.ndarray:
    """A contiguous float copy (a buffer the solver reads)."""
    return np.array(values, dtype=float)


def _shifted(blocks: list[RowBlock], size: int, delta: float) -> np.ndarray:
    """The index map of a shift by ``delta`` in tau: for each index, the one it takes its
    value from (itself where a block has no times)."""
    source = np.arange(size)
    for block in blocks:
        if block.taus is None or block.phase != 0 or not block.names:
            continue
        names, taus = len(block.names), np.asarray(block.taus, dtype=float)
        columns = (block.stop - block.start) // names
        if columns != taus.size or np.any(np.diff(taus) < 0):
            continue
        nearest = np.abs(taus[None, :] - (taus[:, None] + delta)).argmin(axis=1)
        nearest[taus + delta > taus[-1]] = taus.size - 1
        offsets = block.start + np.arange(columns * names).reshape(columns, names)
        source[offsets] = offsets[nearest]
    return source


def _check_problem(problem: Problem, optimizer: Any) -> None:
    """Refuse what a fixed-mesh re-solve cannot do, naming the fix."""
    if len(problem.phases) != 1:
        raise ModelError(
            f"a receding-horizon NLP needs a model of one phase; this one has "
            f"{len(problem.phases)} ({', '.join(p.name for p in problem.phases)})"
        )
    if not isinstance(getattr(optimizer, "method", None), Collocation):
        raise InvalidOption(
            "a receding-horizon NLP is solved by collocation: give the model an "
            "interesso.Optimizer(method=Collocation()) (the default)"
        )
