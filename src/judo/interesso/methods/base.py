"""The base of the transcription methods: a discretisation paired with its scheme of solves.

A :class:`Method` is what ``Optimizer(method=...)`` takes: a
:class:`~judo.interesso.methods.discretisation.Discretisation` (how a phase becomes NLP rows,
the transcription's half) whose :attr:`Method.scheme` says which solves it makes on a mesh
(:mod:`judo.interesso.methods.scheme`, the refinement's half).

>>> from judo import DynModel, derivative, final, initial, integral
>>> from judo.interesso import IntegratedResiduals, Optimizer
>>> dop = DynModel(Optimizer(method=IntegratedResiduals("penalty"), tolerance=None))
>>> t = dop.phase("t"); _ = dop.constraint(initial(t) == 0); _ = dop.constraint(final(t) == 1)
>>> x, u = dop.variable("x", defined_on=t), dop.variable("u", defined_on=t)
>>> _ = dop.constraint(derivative(x) == u); _ = dop.constraint(initial(x) == 0)
>>> _ = dop.constraint(final(x) == 1); dop.objective("min", integral(u**2)); dop.optimize()
>>> round(dop.objective_value(), 3)  # u = 1, with the penalty's residual
1.0
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from judo.interesso.methods.discretisation import (
    AddConstraint,
    CostateNodes,
    Discretisation,
    Imposed,
    PhaseDynamics,
    PhaseLimits,
)
from judo.interesso.methods.scheme import OneSolve, Scheme

if TYPE_CHECKING:
    from judo.interesso.methods.scheme import SolveOnMesh
    from judo.interface.problem import Problem

__all__ = [
    "AddConstraint",
    "CostateNodes",
    "Discretisation",
    "Imposed",
    "Method",
    "PhaseDynamics",
    "PhaseLimits",
]


class Method(Discretisation):
    """A transcription method: a discretisation (:meth:`impose` and the rest, see
    :class:`~judo.interesso.methods.discretisation.Discretisation`, whose docstring is the
    contract with a complete example) and the :attr:`scheme` of solves it makes on a mesh
    (one solve by default).

    >>> from judo.interesso.methods import Collocation
    >>> Collocation().scheme
    OneSolve()
    """

    @property
    def scheme(self) -> Scheme:
        """The solves this method makes on one mesh (:class:`~judo.interesso.methods.scheme.
        OneSolve` unless a method needs several)."""
        return OneSolve()

    def solve_on_mesh(self, problem: Problem, solve: SolveOnMesh, warm: bool = False) -> Any:
        """The scheme's solve(s) of this method on one mesh, a
        :class:`~judo.interesso.solving.meshsolve.MeshSolve` (see :attr:`scheme`)."""
        return self.scheme.solve_on_mesh(problem, self, solve, warm)
