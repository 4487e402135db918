"""A phase's dynamics as a compiled CasADi function, evaluated on numpy arrays, for
:func:`judo.verify`.

The re-simulation integrates ``x' = f(t, x, u)`` under the solved controls with SciPy's
``solve_ivp``, which calls the right-hand side thousands of times with small arrays. The
dynamics are compiled with the transcription's own compiler
(:func:`~judo.interesso.compilation.expressions.to_casadi`), the solution's static variables and
boundary values (``initial``, ``final``, ``at``) fixed as numbers, and called through
CasADi's function buffers (measured on a function of six states and two controls, on a loaded
machine: 1.8 microseconds a call, against 68 through ``Function.__call__`` with numpy arrays).

>>> import numpy as np
>>> from judo import DynModel, derivative, final, initial
>>> from judo.interface.testing import MockOptimizer
>>> from judo.interesso.compilation.resimulation import phase_dynamics
>>> model = DynModel(MockOptimizer); t = model.phase("t")
>>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
>>> x = model.variable("x", defined_on=t, start=1.0); _ = model.constraint(derivative(x) == -x)
>>> model.optimize()
>>> f = phase_dynamics(model.problem, model.solution, 0)
>>> f(0.0, np.array([2.0]), np.zeros(0)).tolist()
[-2.0]
"""

from __future__ import annotations

import math

import casadi
import numpy as np

from judo.interesso.compilation.compile import function_name
from judo.interesso.compilation.expressions import to_casadi
from judo.interface.errors import UnsupportedError
from judo.interface.evaluate import evaluate
from judo.interface.expressions import (
    Derivative,
    Expression,
    Integral,
    PhaseTime,
    VariableRef,
    walk,
)
from judo.interface.problem import Problem
from judo.interface.solution import Solution

__all__ = ["PhaseDynamics", "phase_dynamics"]


class _Buffered:
    """A CasADi function of column vectors, called through its buffer: the inputs are written
    into arrays CasADi reads in place, and the outputs read from arrays it writes.

    CasADi stores a matrix by columns, so an input or output of ``rows x columns`` is held as
    a C-ordered numpy array of shape ``(columns, rows)``: column ``j`` (the ``j``-th point of a
    mapped function) is row ``j``.
    """

    def __init__(self, function: casadi.Function) -> None:
        self.inputs = [
            np.zeros((function.size2_in(k), function.size1_in(k))) for k in range(function.n_in())
        ]
        self.outputs = [
            np.zeros((function.size2_out(k), function.size1_out(k)))
            for k in range(function.n_out())
        ]
        self._buffer, self.evaluate = function.buffer()
        # CasADi's stubs ask for a size too, which its wrapper takes from the buffer itself.
        for k, array in enumerate(self.inputs):
            self._buffer.set_arg(k, memoryview(array))  # type: ignore[call-arg, arg-type]
        for k, array in enumerate(self.outputs):
            self._buffer.set_res(k, memoryview(array))  # type: ignore[call-arg, arg-type]


class PhaseDynamics:
    """``f(t, x, u)``, the state derivatives of one phase, and its Jacobian in ``x``.

    The states and controls are in the order of ``problem.states(phase)`` and
    ``problem.controls(phase)``. :meth:`mapped` evaluates many points in one call;
    :meth:`deviation` makes the right-hand side the re-simulation integrates. NaN or infinity
    come back as values, never as exceptions.

    >>> import casadi, numpy as np
    >>> from judo.interesso.compilation.resimulation import PhaseDynamics
    >>> t, x, u = casadi.SX.sym("t"), casadi.SX.sym("x", 1), casadi.SX.sym("u", 1)
    >>> f = PhaseDynamics(casadi.Function("f", [t, x, u], [u - x]))
    >>> f.mapped(np.zeros(2), np.array([[1.0, 2.0]]), np.array([[0.0, 1.0]])).tolist()
    [[-1.0, -1.0]]
    """

    def __init__(self, function: casadi.Function) -> None:
        self.function = function
        self.states, self.controls = function.size1_in(1), function.size1_in(2)

    def __call__(self, t: float, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The derivatives (states) at one time."""
        return self.mapped(np.array([t]), x.reshape(-1, 1), u.reshape(-1, 1))[:, 0]

    def mapped(self, t: np.ndarray, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The derivatives (states x points) at times ``t``, states ``x`` (states x points) and
        controls ``u`` (controls x points)."""
        mapped = _Buffered(self.function.map(t.size))
        for array, value in zip(mapped.inputs, (t.reshape(1, -1), x, u)):
            array[...] = np.asarray(value, dtype=float).T
        mapped.evaluate()
        return mapped.outputs[0].T.copy()

    def deviation(self, pieces: int, degree: int) -> Deviation:
        """The right-hand side of the deviation from a reference on ``pieces`` intervals,
        with references and controls as Chebyshev series of ``degree`` (see :class:`Deviation`).
        """
        return Deviation(self, pieces, degree)


class Deviation:
    """``de/dtau = h f(t, p(tau) + e, u(tau)) - p'(tau)`` on several intervals at once.

    Each interval (a *piece*) is mapped to ``tau`` in [0, 1], ``t = min(start + h tau, end)``;
    ``p`` (the reference), its derivative ``p'`` in ``tau`` and the controls ``u`` are
    Chebyshev series in ``2 tau - 1`` of the given degree, summed inside the compiled function.
    A control that no series reproduces is given by its values instead (:meth:`set_direct`).
    :meth:`set_pieces` fixes the series and the intervals; a call then writes only ``tau`` and
    ``e``. The Jacobian in ``e`` is exact (CasADi's), for the implicit methods.

    >>> import casadi, numpy as np
    >>> from judo.interesso.compilation.resimulation import PhaseDynamics
    >>> t, x, u = casadi.SX.sym("t"), casadi.SX.sym("x", 1), casadi.SX.sym("u", 0)
    >>> deviation = PhaseDynamics(casadi.Function("f", [t, x, u], [-x])).deviation(1, 1)
    >>> # p = 1 - tau (the series 0.5 - 0.5 T_1), p' = -1, on [0, 2]: e' = 2 (-(p + e)) + 1
    >>> deviation.set_pieces(np.array([[0.0, 2.0, 2.0]]), np.array([[[0.5, -0.5]]]),
    ...                      np.array([[[-1.0, 0.0]]]), np.zeros((1, 0, 2)), np.ones((1, 0)))
    >>> deviation(0.5, np.array([[0.25]])).tolist()
    [[-0.5]]
    """

    def __init__(self, dynamics: PhaseDynamics, pieces: int, degree: int) -> None:
        n, m = dynamics.states, dynamics.controls
        self.pieces, self.states, self.controls, self.degree = pieces, n, m, degree
        tau, e = casadi.SX.sym("tau"), casadi.SX.sym("e", n)
        reference = casadi.SX.sym("reference", n * (degree + 1))
        slope = casadi.SX.sym("slope", n * (degree + 1))
        series = casadi.SX.sym("controls", m * (degree + 1))
        direct, exact = casadi.SX.sym("direct", m), casadi.SX.sym("exact", m)
        interval = casadi.SX.sym("interval", 3)  # start, length, the last time inside
        basis = _chebyshev(2 * tau - 1, degree)
        state = casadi.mtimes(casadi.reshape(reference, n, degree + 1), basis) + e
        controls = casadi.mtimes(casadi.reshape(series, m, degree + 1), basis)
        controls = exact * controls + (1 - exact) * direct
        time = casadi.fmin(interval[0] + interval[1] * tau, interval[2])
        rate = interval[1] * dynamics.function(time, state, controls)
        rate = rate - casadi.mtimes(casadi.reshape(slope, n, degree + 1), basis)
        inputs = [tau, e, reference, slope, series, direct, exact, interval]
        # The sum is finite if every value is: one number to test after a call.
        total = casadi.sum1(rate)
        function = casadi.Function("deviation", inputs, [casadi.densify(rate), total])
        jacobian = casadi.Function("jacobian", inputs, [casadi.densify(casadi.jacobian(rate, e))])
        if pieces > 1:
            function, jacobian = function.map(pieces), jacobian.map(pieces)
        self._function = _Buffered(function)
        self._jacobian: _Buffered | None = None
        self._jacobian_function = jacobian
        self._interval = np.zeros((pieces, 3))

    def set_pieces(
        self,
        intervals: np.ndarray,
        references: np.ndarray,
        slopes: np.ndarray,
        controls: np.ndarray,
        exact: np.ndarray,
    ) -> None:
        """Fix each piece's ``(start, length, last time)`` (pieces x 3), its references'
        and slopes' coefficients (pieces x states x (degree + 1)), its controls' (pieces x
        controls x (degree + 1)) and which controls' series are exact (pieces x controls)."""
        self._interval[...] = intervals
        values = (references, slopes, controls, exact, intervals)
        for buffered in self._buffers():
            for array, value in zip(buffered.inputs[2:], values[:3]):
                # A series matrix is stored by columns: coefficient-major per piece.
                array[...] = np.asarray(value).transpose(0, 2, 1).reshape(array.shape)
            buffered.inputs[6][...] = values[3]
            buffered.inputs[7][...] = values[4]

    def set_direct(self, values: np.ndarray) -> None:
        """The values (pieces x controls) of the controls whose series are not exact, at the
        time of the next call; the others' values are not read."""
        for buffered in self._buffers():
            buffered.inputs[5][...] = values

    def times(self, tau: float) -> np.ndarray:
        """Each piece's time at ``tau``."""
        start, length, last = self._interval.T
        return np.minimum(start + length * tau, last)

    def __call__(self, tau: float, e: np.ndarray) -> np.ndarray:
        """``de/dtau`` (pieces x states) at ``tau`` and the deviations ``e`` (pieces x states)."""
        buffered = self._function
        buffered.inputs[0][...] = tau
        buffered.inputs[1][...] = e
        buffered.evaluate()
        return buffered.outputs[0].copy()

    def finite(self) -> bool:
        """Whether every value of the last call was finite (False also when a sum of finite
        values overflowed)."""
        outputs = self._function.outputs
        if self.pieces == 1:  # the sum, computed by CasADi: cheaper than numpy's test
            return math.isfinite(outputs[1][0, 0])
        return bool(np.isfinite(outputs[0]).all())

    def jacobian(self, tau: float, e: np.ndarray) -> np.ndarray:
        """``d(de/dtau)/de`` of each piece: (pieces x states x states)."""
        if self._jacobian is None:
            self._jacobian = _Buffered(self._jacobian_function)
            self._function_inputs_to(self._jacobian)
        buffered = self._jacobian
        buffered.inputs[0][...] = tau
        buffered.inputs[1][...] = e
        buffered.evaluate()
        n = self.states
        return buffered.outputs[0].reshape(self.pieces, n, n).transpose(0, 2, 1).copy()

    def _buffers(self) -> list[_Buffered]:
        return [self._function] + ([] if self._jacobian is None else [self._jacobian])

    def _function_inputs_to(self, other: _Buffered) -> None:
        for target, source in zip(other.inputs[2:], self._function.inputs[2:]):
            target[...] = source


def _chebyshev(s: casadi.SX, degree: int) -> casadi.SX:
    """The Chebyshev polynomials T_0 ... T_degree at ``s``, by their recurrence."""
    values = [casadi.SX(1.0), s]
    while len(values) < degree + 1:
        values.append(2 * s * values[-1] - values[-2])
    return casadi.vertcat(*values[: degree + 1])


def phase_dynamics(problem: Problem, solution: Solution, phase: int) -> PhaseDynamics:
    """The dynamics of ``phase`` with ``solution``'s static variables and boundary values.

    Raises :class:`~judo.interface.errors.UnsupportedError` for dynamics that cannot be
    re-simulated: an ``integral`` or a ``derivative`` inside a right-hand side, or a variable
    of another phase outside a boundary operator.

    >>> import numpy as np
    >>> from judo import DynModel, derivative, final, initial
    >>> from judo.interface.testing import MockOptimizer
    >>> from judo.interesso.compilation.resimulation import phase_dynamics
    >>> model = DynModel(MockOptimizer); t = model.phase("t")
    >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 2)
    >>> p = model.variable("p", start=3.0); x = model.variable("x", defined_on=t, start=1.0)
    >>> _ = model.constraint(derivative(x) == p - x); model.optimize()
    >>> phase_dynamics(model.problem, model.solution, 0)(0.0, np.ones(1), np.zeros(0)).tolist()
    [2.0]
    """
    states, controls = problem.states(phase), problem.controls(phase)
    x = casadi.SX.sym("x", len(states))
    u = casadi.SX.sym("u", len(controls))
    t = casadi.SX.sym("t")
    symbols: dict[int, casadi.SX] = {index: x[k] for k, index in enumerate(states)}
    symbols.update({index: u[k] for k, index in enumerate(controls)})
    for index, value in solution.static_values.items():
        symbols[index] = casadi.SX(float(value))
    name = problem.phases[phase].name
    lookup: dict[int, object] = {**solution.trajectories, **solution.static_values}

    def span(index: int) -> tuple[float, float]:
        return solution.phase_initial[index], solution.phase_final[index]

    def boundary(node: Expression) -> casadi.SX:
        # A boundary value is a number for the integration: the solution's.
        if isinstance(node, (Integral, Derivative)):
            raise UnsupportedError(f"verify: `{node}` cannot be re-simulated")
        return casadi.SX(float(evaluate(node, lookup.__getitem__, None, span)))

    leaves: dict[int, casadi.SX] = {}
    memo: dict[int, casadi.SX] = {}
    derivatives = []
    for index in states:
        expression = problem.dynamics[index].rhs
        for node in walk(expression):
            if isinstance(node, VariableRef) and node.index in symbols:
                leaves[id(node)] = symbols[node.index]
            elif isinstance(node, PhaseTime) and node.index == phase:
                leaves[id(node)] = t
        try:
            derivatives.append(to_casadi(expression, leaves.get, memo, boundary))
        except (ValueError, TypeError) as error:
            raise UnsupportedError(
                f"verify: the dynamics of phase {name!r} cannot be re-simulated: {error}"
            ) from None
    function = casadi.Function(
        function_name("verify", name, phase), [t, x, u], [casadi.vertcat(*derivatives)]
    )
    return PhaseDynamics(function)
