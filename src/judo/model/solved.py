"""``SolvedModel``: what a model offers once solved, reading the solution of its last solve.

The readers here know nothing of the model's state: they ask for the problem and its current
solution through one abstract method, :meth:`SolvedModel._solved`, and delegate to the
functions of :mod:`judo.model.reading`, :mod:`judo.model.export` and :mod:`judo.model.verify`.
:meth:`SolvedModel.load_warmstart` writes to the model it is given by
:meth:`SolvedModel._warmstart_target`. :class:`~judo.model.dynmodel.DynModel` is the subclass;
this module does not import it.

>>> from judo import DynModel
>>> from judo.interface.testing import MockOptimizer
>>> model = DynModel(MockOptimizer); p = model.variable("p", start=2.0); model.optimize()
>>> model.value(p), model.samples()["p"]
(2.0, 2.0)
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from pathlib import Path
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike

from judo.interface.errors import ModelError
from judo.interface.expressions import ExpressionLike
from judo.interface.solution import Solution, SolveSummary
from judo.interface.status import ResultStatus, TerminationStatus
from judo.interface.trajectory import Trajectory
from judo.model import export, reading
from judo.model.handles import ConstraintRef, Phase, Variable
from judo.model.vectors import ArrayTrajectory
from judo.model.verify import Verification, resimulate

__all__ = ["SolvedModel"]


class SolvedModel(ABC):
    """The reading methods of a solved model (a base of ``DynModel``; it holds no state).

    A subclass provides :meth:`_solved` (its problem and current solution) and
    :meth:`_warmstart_target` (the model a warm start writes to).

    >>> from judo import DynModel
    >>> from judo.interface.testing import MockOptimizer
    >>> from judo.model.solved import SolvedModel
    >>> isinstance(DynModel(MockOptimizer), SolvedModel)
    True
    """

    @abstractmethod
    def _solved(self) -> reading.Solved:
        """The problem, the solution of the last solve and the model owning the handles.

        It raises :class:`~judo.interface.errors.OptimizeNotCalled` when there is no solution,
        or when the model changed since it was solved; every reader below calls it first.
        """

    @abstractmethod
    def _last_solution(self) -> Solution | None:
        """The solution of the last solve, current or not (None before any solve)."""

    @abstractmethod
    def _warmstart_target(self) -> export._Startable:
        """The model :meth:`load_warmstart` writes its guesses to (for a DynModel, itself)."""

    # ---- the last solve's statuses --------------------------------------------------------
    def termination_status(self) -> TerminationStatus:
        """Why the last solve stopped (``OPTIMIZE_NOT_CALLED`` before any solve).

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> DynModel(MockOptimizer).termination_status().name
        'OPTIMIZE_NOT_CALLED'
        """
        solution = self._last_solution()
        if solution is None:
            return TerminationStatus.OPTIMIZE_NOT_CALLED
        return solution.termination_status

    def primal_status(self) -> ResultStatus:
        """What the returned point is (feasible, infeasible, none).

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer); model.optimize()
        >>> model.primal_status().name
        'FEASIBLE_POINT'
        """
        solution = self._last_solution()
        if solution is None:
            return ResultStatus.NO_SOLUTION
        return solution.primal_status

    def summary(self) -> SolveSummary:
        """The record of the last solve; print it for a table.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer); model.optimize()
        >>> model.summary().solver
        'mock'
        """
        solution = self._last_solution()
        if solution is None:
            return SolveSummary(solver=getattr(getattr(self, "optimizer", None), "name", ""))
        return solution.summary

    def objective_value(self) -> float:
        """The objective at the returned point (raises before a solve).

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> DynModel(MockOptimizer).objective_value()
        Traceback (most recent call last):
        ...
        judo.interface.errors.OptimizeNotCalled: no results yet: call model.optimize() ...
        """
        return self._solved().solution.objective_value

    # ---- reading the solution ------------------------------------------------------------
    @overload
    def dyn_value(self, expression: np.ndarray) -> ArrayTrajectory: ...

    @overload
    def dyn_value(self, expression: ExpressionLike) -> Trajectory: ...

    def dyn_value(self, expression: ExpressionLike | np.ndarray) -> Trajectory | ArrayTrajectory:
        """The solved trajectory of a dynamic variable or expression, as a callable of time (of
        an array variable or expression, an :class:`~judo.model.vectors.ArrayTrajectory`).

        >>> from judo import DynModel, final, initial
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
        >>> x = model.variable("x", defined_on=t, start=lambda time: 3 * time)
        >>> model.optimize(); model.dyn_value(x)(0.5), model.dyn_value(2 * x)(0.5)
        (1.5, 3.0)
        """
        return reading.dyn_value(self._solved(), expression)

    def dyn_dual(self, state: Variable) -> Trajectory:
        """The costate estimate of a state, as a callable of time.

        It is the costate of the Hamiltonian ``H = L + lambda^T f`` for the objective as
        minimised (a maximisation's objective negated), from the multipliers of the transcribed
        dynamics with the method's own scaling: the collocation defects (for Radau points, the
        mapping of Garg, Hager and Rao 2011), or an integrated residual method's lifted
        residuals (at its Gauss points); at a phase end that is not a node it is extrapolated.
        Measured on a linear-quadratic problem with degree 3: collocation's errors fall like h^3
        with Radau and Gauss points, like h^2 with Lobatto; the residual methods' are about the
        tolerance (7e-6 refined to 1e-6, where Radau collocation's are 5e-9). A feasibility solve
        minimises no objective of the user's, so it has no costates.

        >>> from judo import DynModel, derivative, final, initial, integral
        >>> from judo.interesso import Optimizer
        >>> model = DynModel(Optimizer()); t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
        >>> x = model.variable("x", defined_on=t); u = model.variable("u", defined_on=t)
        >>> _ = model.constraint(derivative(x) == u); _ = model.constraint(initial(x) == 1)
        >>> model.objective("min", integral((x**2 + u**2) / 2)); model.optimize()
        >>> round(model.dyn_dual(x)(0.0), 6)  # sinh(1) / cosh(1), in closed form
        0.761594
        """
        return reading.dyn_dual(self._solved(), state)

    @overload
    def dual(self, constraint: ConstraintRef) -> float | Trajectory: ...

    @overload
    def dual(self, constraint: Variable) -> float: ...

    @overload
    def dual(self, constraint: np.ndarray) -> np.ndarray: ...

    def dual(
        self, constraint: ConstraintRef | Variable | np.ndarray
    ) -> float | Trajectory | np.ndarray:
        """The multiplier of a boundary constraint (a float) or of a path constraint (a
        :class:`~judo.interface.trajectory.Trajectory`, its density in time; the reference's
        ``kind`` says which), for an array of constraints an array of them, for the
        objective as minimised, with IPOPT's sign:
        the optimal objective changes by about ``-dual * delta`` when the constraint's bound
        moves by ``delta`` (integrated over time for a path constraint). Path constraints'
        multipliers come from collocation only: the residual methods impose path constraints at
        their Gauss points as well as at the nodes.

        Of a parameter (:meth:`~judo.model.dynmodel.DynModel.parameter`), it is ``dJ*/dp``,
        the derivative of the optimal objective itself as you wrote it (of the maximum, for a
        maximisation; no sign to mind), read from the multiplier of the bounds that hold the
        parameter at its value: no further solve. It is the derivative of the transcribed
        problem on the solve's final mesh, so it agrees with the continuous problem's to
        about the solve's accuracy. A parameter the problem does not use has dual 0. Where an
        active set changes at the parameter's value (a bound that is just touched) it is the
        derivative on one side; ``docs/guide/sensitivity.md`` says more, and
        :meth:`sensitivity` and :meth:`value_sensitivity` give how the solution moves.

        >>> from judo import DynModel, derivative, final, initial, integral
        >>> from judo.interesso import Optimizer
        >>> model = DynModel(Optimizer()); t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
        >>> x = model.variable("x", defined_on=t); u = model.variable("u", defined_on=t)
        >>> p = model.parameter("p", 3.0); _ = model.constraint(initial(x) == p)
        >>> _ = model.constraint(derivative(x) == u); _ = model.constraint(final(x) == 0)
        >>> model.objective("min", integral(u**2)); model.optimize()
        >>> round(model.dual(p), 6)  # J*(p) = p^2, so dJ*/dp = 2 p
        6.0

        Of a constraint:

        >>> from judo import DynModel, derivative, final, initial, integral
        >>> from judo.interesso import Optimizer
        >>> model = DynModel(Optimizer()); t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
        >>> x = model.variable("x", defined_on=t); u = model.variable("u", defined_on=t)
        >>> _ = model.constraint(derivative(x) == u); _ = model.constraint(initial(x) == 0)
        >>> target = model.constraint(final(x) == 1)
        >>> model.objective("min", integral(u**2 / 2)); model.optimize()
        >>> round(model.dual(target), 6)  # J*(b) = b^2 / 2, so dJ*/db = 1 = -dual
        -1.0
        """
        return reading.dual(self._solved(), constraint)

    @overload
    def sensitivity(self, expression: np.ndarray, parameter: Variable) -> ArrayTrajectory: ...

    @overload
    def sensitivity(self, expression: ExpressionLike, parameter: Variable) -> Trajectory: ...

    def sensitivity(
        self, expression: ExpressionLike | np.ndarray, parameter: Variable
    ) -> Trajectory | ArrayTrajectory:
        """How the solution moves with a parameter: ``dx*(t)/dp`` of a dynamic variable (a
        state or a control), a callable of time like :meth:`dyn_value` (of an array of them,
        an :class:`~judo.model.vectors.ArrayTrajectory`); :meth:`value_sensitivity` gives the
        numbers (statics, ``final(x)``, ``final(t)``) and :meth:`dual` ``dJ*/dp``.

        It comes from the solve's KKT system at the solution, factorised once (on the first
        call) and solved once per parameter: no further solve of the problem. It is taken at
        a fixed time, inside the solved phase's span (NaN outside it, as a trajectory is).
        It is the derivative of the transcribed problem on the solve's final mesh, with the
        solution's active set held: a control that rides a bound stays on it (its
        derivative is the bound's), a switch that the refinement put on the mesh moves with
        the parameter, and one between fixed nodes stays at its node. A bound active with a
        vanishing multiplier is held or released as an increasing parameter needs; where the
        active set changes at exactly this value, the solver's point lies within about the
        root of its barrier parameter of the change, and the derivative is the one-sided
        derivative of the side it lies on (``docs/guide/sensitivity.md``). A singular KKT
        matrix (a singular arc, a control the objective does not price) is an
        :class:`~judo.interface.errors.UnsupportedError` that says so. An expression of
        variables is not taken: combine their sensitivities by the chain rule.

        >>> from judo import DynModel, derivative, final, initial, integral
        >>> from judo.interesso import Optimizer
        >>> model = DynModel(Optimizer()); t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
        >>> x = model.variable("x", defined_on=t); u = model.variable("u", defined_on=t)
        >>> p = model.parameter("p", 3.0); _ = model.constraint(initial(x) == p)
        >>> _ = model.constraint(derivative(x) == u); _ = model.constraint(final(x) == 0)
        >>> model.objective("min", integral(u**2)); model.optimize()
        >>> dx = model.sensitivity(x, p)  # x*(t) = p (1 - t), so dx*/dp = 1 - t
        >>> round(dx(0.25), 9), round(model.sensitivity(u, p)(0.5), 9)
        (0.75, -1.0)
        """
        return reading.sensitivity(self._solved(), expression, parameter)

    @overload
    def value_sensitivity(self, expression: np.ndarray, parameter: Variable) -> np.ndarray: ...

    @overload
    def value_sensitivity(self, expression: ExpressionLike, parameter: Variable) -> float: ...

    def value_sensitivity(
        self, expression: ExpressionLike | np.ndarray, parameter: Variable
    ) -> float | np.ndarray:
        """How a number of the solution moves with a parameter, as :meth:`value` reads it:
        ``ds*/dp`` of a static variable (1 for the parameter itself, 0 for another), ``d
        t_f*/dp`` of ``final(t)`` for a phase ``t`` (``initial(t)`` alike), and ``d
        x*(t_f*)/dp`` of ``final(x)``, which moves with the final time too:
        ``value_sensitivity(final(x), p) = sensitivity(x, p)(t_f) + x'(t_f)
        value_sensitivity(final(t), p)``; of an array of them, an array. Computed as
        :meth:`sensitivity` is (from the same factorisation).

        >>> from judo import DynModel, derivative, final, initial, integral
        >>> from judo.interesso import Optimizer
        >>> model = DynModel(Optimizer()); t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) <= 4)
        >>> x = model.variable("x", defined_on=t); u = model.variable("u", defined_on=t)
        >>> p = model.parameter("p", 3.0); _ = model.constraint(initial(x) == p)
        >>> _ = model.constraint(derivative(x) == u); _ = model.constraint(final(x) == 0)
        >>> model.objective("min", integral(u**2) + final(t))  # tf* = p, J* = 2 p
        >>> model.optimize()
        >>> round(model.value_sensitivity(final(t), p), 6), round(model.dual(p), 6)
        (1.0, 2.0)
        """
        return reading.value_sensitivity(self._solved(), expression, parameter)

    @overload
    def value(self, expression: np.ndarray) -> np.ndarray: ...

    @overload
    def value(self, expression: ExpressionLike) -> float: ...

    def value(self, expression: ExpressionLike | np.ndarray) -> float | np.ndarray:
        """The solved value of a static variable or a boundary expression (``final(h)``); of an
        array of them, an array.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> p = model.variable("p", start=2.0)
        >>> model.optimize(); model.value(3 * p)
        6.0
        """
        return reading.value(self._solved(), expression)

    def phase_initial(self, phase: Phase) -> float:
        """The solved initial value of a phase's independent variable.

        >>> from judo import DynModel, final, initial
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 1); _ = model.constraint(final(t) == 3)
        >>> model.optimize(); model.phase_initial(t)
        1.0
        """
        return reading.phase_initial(self._solved(), phase)

    def phase_final(self, phase: Phase) -> float:
        """The solved final value of a phase's independent variable (the final time).

        >>> from judo import DynModel, final, initial
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 1); _ = model.constraint(final(t) == 3)
        >>> model.optimize(); model.phase_final(t)
        3.0
        """
        return reading.phase_final(self._solved(), phase)

    def verify(
        self,
        rtol: float = 1e-10,
        atol: float = 1e-10,
        method: str = "DOP853",
        samples: int = 200,
    ) -> Verification:
        """Re-simulate the solved model and compare its states: :func:`judo.verify`.

        >>> from judo import DynModel, derivative, final, initial
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
        >>> x = model.variable("x", defined_on=t, start=lambda time: 2 * time)
        >>> _ = model.constraint(derivative(x) == 2)
        >>> model.optimize(); model.verify().max_relative_deviation < 1e-12
        True
        """
        return resimulate(self._solved(), rtol=rtol, atol=atol, method=method, samples=samples)

    # ---- the solution as tables and files ------------------------------------------------
    def samples(self, times: ArrayLike | None = None, phase: int | Phase = 0) -> dict[str, Any]:
        """The phase's time and variables at ``times`` (default: the solution's nodes); the
        phase is its handle or its index.

        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer); _ = model.variable("p", start=2.0); model.optimize()
        >>> model.samples()["p"]
        2.0
        """
        solved = self._solved()
        return export.samples(
            solved, _as_times(times), export.phase_index(solved, phase, "samples")
        )

    def to_dataframe(self, times: ArrayLike | None = None, phase: int | Phase = 0) -> Any:
        """:meth:`samples` as a pandas DataFrame (pandas is optional); the phase is its handle
        or its index.

        >>> import pytest; _ = pytest.importorskip("pandas")
        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer); t = model.phase("t")
        >>> _ = model.variable("x", defined_on=t, start=3.0); model.optimize()
        >>> model.to_dataframe(times=[0.0, 0.5])["x"].tolist()
        [3.0, 3.0]
        >>> model.to_dataframe(times=[0.0], phase=t).columns.tolist()
        ['t', 'x']
        """
        solved = self._solved()
        index = export.phase_index(solved, phase, "to_dataframe")
        return export.to_dataframe(solved, _as_times(times), index)

    def save_solution(self, path: str | Path) -> Path:
        """Save the solution (trajectories at their nodes, statics, phase times) to ``.npz`` or
        ``.json``; :meth:`load_warmstart` reads it back.

        >>> import os, tempfile
        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer); _ = model.variable("p", start=2.0); model.optimize()
        >>> model.save_solution(os.path.join(tempfile.mkdtemp(), "run.npz")).suffix
        '.npz'
        """
        return export.save_solution(self._solved(), path)

    def load_warmstart(
        self, source: str | Path | Mapping[str, Any] | SolvedModel, mesh: bool = True
    ) -> list[str]:
        """Warm-start this model from a saved solution, from another solved model, or from
        samples such as another model's :meth:`samples` (matched by names; any mesh).

        A file or a solved model also gives each phase of the same name its final mesh: the
        next solve's refinement starts from it (not from the optimizer's ``intervals``),
        unless ``mesh=False`` or the optimizer was given a ``mesh`` of its own.

        >>> import os, tempfile
        >>> from judo import DynModel
        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer); _ = model.variable("p", start=2.0); model.optimize()
        >>> path = model.save_solution(os.path.join(tempfile.mkdtemp(), "run.json"))
        >>> other = DynModel(MockOptimizer); p = other.variable("p"); other.load_warmstart(path)
        ['p']
        >>> other.problem.variables[p.index].start
        2.0
        >>> other.load_warmstart(model.samples())
        ['p']
        """
        if isinstance(source, SolvedModel):
            return export.load_warmstart(self._warmstart_target(), source._solved(), mesh)
        return export.load_warmstart(self._warmstart_target(), source, mesh)


def _as_times(times: ArrayLike | None) -> np.ndarray | None:
    if times is None:
        return None
    array = np.asarray(times)
    if array.dtype.kind not in "biuf":
        raise ModelError(
            f"times={times!r}: give the times as numbers (a float or an array of them), or "
            "None for the solution's nodes"
        )
    return array
