"""Reading a solved model: statuses, trajectories, values, costates and duals, checks, and
tables and files; the part of :class:`~judo.model.dynmodel.DynModel` used after ``optimize``.

>>> model = DynModel(MockOptimizer); _ = model.variable("p", start=2.0); model.optimize()
>>> model.value(model.variables()[0]), model.termination_status().name
(2.0, 'LOCALLY_SOLVED')
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from judo.interface.errors import (
    ModelError,
    OptimizeNotCalled,
    UnsupportedError,
)
from judo.interface.expressions import (
    ExpressionLike,
    as_expression,
)
from judo.interface.problem import (
    ConstraintKind,
    classify,
)
from judo.interface.solution import Solution, SolveSummary, Trajectory
from judo.interface.status import ResultStatus, TerminationStatus
from judo.model import export
from judo.model.handles import ConstraintRef, Phase, Variable, check_owned
from judo.model.results import ExpressionTrajectory, value_of
from judo.model.verify import Verification, verify

__all__ = ["Results"]


class Results:
    """What a model offers once solved (a base of DynModel; it holds no state of its own).

    >>> issubclass(DynModel, Results)
    True
    """

    # ---- results as tables and files -------------------------------------------------------
    def samples(self, times: ArrayLike | None = None, phase: int = 0) -> dict[str, Any]:
        """The phase's time and variables at ``times`` (default: the solution's nodes).

        >>> model = DynModel(MockOptimizer); _ = model.variable("p", start=2.0); model.optimize()
        >>> model.samples()["p"]
        2.0
        """
        return export.samples(self, None if times is None else np.asarray(times), phase)

    def to_dataframe(self, times: ArrayLike | None = None, phase: int = 0) -> Any:
        """:meth:`samples` as a pandas DataFrame (pandas is optional).

        >>> import pytest; _ = pytest.importorskip("pandas")
        >>> model = DynModel(MockOptimizer); t = model.phase("t")
        >>> _ = model.variable("x", defined_on=t, start=3.0); model.optimize()
        >>> model.to_dataframe(times=[0.0, 0.5])["x"].tolist()
        [3.0, 3.0]
        """
        return export.to_dataframe(self, None if times is None else np.asarray(times), phase)

    def save_solution(self, path: str | Path) -> Path:
        """Save the solution (trajectories at their nodes, statics, phase times) to ``.npz`` or
        ``.json``; :meth:`load_warmstart` reads it back.

        >>> import os, tempfile
        >>> model = DynModel(MockOptimizer); _ = model.variable("p", start=2.0); model.optimize()
        >>> model.save_solution(os.path.join(tempfile.mkdtemp(), "run.npz")).suffix
        '.npz'
        """
        return export.save_solution(self, path)

    def load_warmstart(self, source: str | Path | Mapping[str, Any]) -> list[str]:
        """Warm-start this model from a saved solution, or from samples such as another
        model's :meth:`samples` (matched by names; any mesh).

        >>> import os, tempfile
        >>> model = DynModel(MockOptimizer); _ = model.variable("p", start=2.0); model.optimize()
        >>> path = model.save_solution(os.path.join(tempfile.mkdtemp(), "run.json"))
        >>> other = DynModel(MockOptimizer); p = other.variable("p"); other.load_warmstart(path)
        ['p']
        >>> other.problem.variables[p.index].start
        2.0
        >>> other.load_warmstart(model.samples())
        ['p']
        """
        return export.load_warmstart(self, source)

    # ---- results -------------------------------------------------------------------------
    def termination_status(self) -> TerminationStatus:
        """Why the last solve stopped (``OPTIMIZE_NOT_CALLED`` before any solve).

        >>> from judo.interface.testing import MockOptimizer
        >>> DynModel(MockOptimizer).termination_status().name
        'OPTIMIZE_NOT_CALLED'
        """
        if self._solution is None:
            return TerminationStatus.OPTIMIZE_NOT_CALLED
        return self._solution.termination_status

    def primal_status(self) -> ResultStatus:
        """What the returned point is (feasible, infeasible, none).

        >>> model = DynModel(MockOptimizer); model.optimize()
        >>> model.primal_status().name
        'FEASIBLE_POINT'
        """
        if self._solution is None:
            return ResultStatus.NO_SOLUTION
        return self._solution.primal_status

    def objective_value(self) -> float:
        """The objective at the returned point (raises before a solve).

        >>> model = DynModel(MockOptimizer)
        >>> model.objective_value()
        Traceback (most recent call last):
        ...
        judo.interface.errors.OptimizeNotCalled: no results yet: call model.optimize() ...
        """
        return self.solution.objective_value

    def summary(self) -> SolveSummary:
        """The record of the last solve; print it for a table.

        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer); model.optimize()
        >>> model.summary().solver
        'mock'
        """
        if self._solution is None:
            return SolveSummary(solver=self.optimizer.name)
        return self._solution.summary

    @property
    def solution(self) -> Solution:
        """The solution of the last solve; raises if there is none or the model changed since.

        >>> model = DynModel(MockOptimizer); model.optimize()
        >>> model.solution.termination_status.name
        'LOCALLY_SOLVED'
        """
        if self._solution is None:
            raise OptimizeNotCalled(
                "no results yet: call model.optimize() (or optimize(model)) before reading them"
            )
        if self._solved_version != self._version:
            raise OptimizeNotCalled(
                "the model changed since the last optimize(), so its results are out of date; "
                "call model.optimize() again (trajectories read before the change stay valid)"
            )
        return self._solution

    def dyn_value(self, expression: ExpressionLike) -> Trajectory:
        """The solved trajectory of a dynamic variable or expression, as a callable of time.

        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
        >>> x = model.variable("x", defined_on=t, start=lambda time: 3 * time)
        >>> model.optimize(); model.dyn_value(x)(0.5)
        1.5
        """
        solution = self.solution
        node = as_expression(expression)
        if isinstance(node, Variable) and node.model is self and node.is_dynamic:
            return solution.trajectories[node.index]
        check_owned(node, self, "dyn_value")
        kind, phase = classify(node)
        if kind is not ConstraintKind.PATH or phase is None:
            raise ModelError(
                f"dyn_value(`{node}`): the expression is a number, not a trajectory; "
                "read it with model.value(...)"
            )
        return ExpressionTrajectory(node, solution, phase)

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

        >>> from judo.interesso import Optimizer
        >>> model = DynModel(Optimizer()); t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
        >>> x = model.variable("x", defined_on=t); u = model.variable("u", defined_on=t)
        >>> _ = model.constraint(derivative(x) == u); _ = model.constraint(initial(x) == 1)
        >>> model.objective("min", integral((x**2 + u**2) / 2)); model.optimize()
        >>> round(model.dyn_dual(x)(0.0), 6)  # sinh(1) / cosh(1), in closed form
        0.761594
        """
        solution = self.solution
        if not (isinstance(state, Variable) and state.model is self and state.is_dynamic
                and state.index in self._problem.dynamics):  # fmt: skip
            raise ModelError(
                f"dyn_dual({state!r}): expected a state of this model (a variable with a "
                "dynamic equation)"
            )
        if state.index not in solution.costates:
            raise UnsupportedError(
                f"dyn_dual({state.name}): this solve has no costate estimates (a feasibility "
                "solve has no objective to price the dynamics); solve with "
                "interesso.Optimizer(method=Collocation()) or another integrated residual mode"
            )
        return solution.costates[state.index]

    def dual(self, constraint: ConstraintRef) -> float | Trajectory:
        """The multiplier of a boundary constraint (a number) or of a path constraint (a
        trajectory, its density in time), for the objective as minimised, with IPOPT's sign:
        the optimal objective changes by about ``-dual * delta`` when the constraint's bound
        moves by ``delta`` (integrated over time for a path constraint). Path constraints'
        multipliers come from collocation only: the residual methods impose path constraints at
        their Gauss points as well as at the nodes.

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
        solution = self.solution
        if not isinstance(constraint, ConstraintRef) or constraint.kind not in ("path", "boundary"):
            raise ModelError(
                f"dual({constraint!r}): expected a path or boundary constraint from "
                "model.constraint(...); for a dynamic equation, the costate is dyn_dual(x)"
            )
        if constraint.name not in solution.duals:
            raise UnsupportedError(
                f"dual({constraint.name}): this solve has no multiplier for it (path "
                "constraints' come from collocation only, and a feasibility solve has none); "
                "solve with interesso.Optimizer(method=Collocation())"
            )
        return solution.duals[constraint.name]

    def value(self, expression: ExpressionLike) -> float:
        """The solved value of a static variable or a boundary expression (``final(h)``).

        >>> from judo.interface.testing import MockOptimizer
        >>> model = DynModel(MockOptimizer)
        >>> p = model.variable("p", start=2.0)
        >>> model.optimize(); model.value(3 * p)
        6.0
        """
        node = as_expression(expression)
        check_owned(node, self, "value")
        if classify(node)[0] is ConstraintKind.PATH:
            raise ModelError(
                f"value(`{node}`): the expression is a function of time; read it with "
                "model.dyn_value(...) or evaluate it at a boundary with final(...)"
            )
        return value_of(node, self.solution)

    def phase_initial(self, phase: Phase) -> float:
        """The solved initial value of a phase's independent variable.

        >>> model = DynModel(MockOptimizer)
        >>> t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 1); _ = model.constraint(final(t) == 3)
        >>> model.optimize(); model.phase_initial(t)
        1.0
        """
        return self.solution.phase_initial[self._owned_phase(phase, "phase_initial").index]

    def phase_final(self, phase: Phase) -> float:
        """The solved final value of a phase's independent variable (the final time).

        >>> model = DynModel(MockOptimizer)
        >>> t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 1); _ = model.constraint(final(t) == 3)
        >>> model.optimize(); model.phase_final(t)
        3.0
        """
        return self.solution.phase_final[self._owned_phase(phase, "phase_final").index]

    def verify(
        self,
        rtol: float = 1e-10,
        atol: float = 1e-10,
        method: str = "DOP853",
        samples: int = 200,
    ) -> Verification:
        """Re-simulate the solved model and compare its states: :func:`judo.model.verify.verify`.

        >>> model = DynModel(MockOptimizer)
        >>> t = model.phase("t")
        >>> _ = model.constraint(initial(t) == 0); _ = model.constraint(final(t) == 1)
        >>> x = model.variable("x", defined_on=t, start=lambda time: 2 * time)
        >>> _ = model.constraint(derivative(x) == 2)
        >>> model.optimize(); model.verify().max_relative_deviation < 1e-12
        True
        """
        return verify(self, rtol=rtol, atol=atol, method=method, samples=samples)
